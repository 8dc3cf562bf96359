/* Benchmark of a whole flight envelope (steps 2 and 3, jettison run): the example tank-drop case
 * (examples/tank-drop/case.yaml: the Puma, the 300 kg fuel tank with its kriging polar built from
 * examples/tank, released from the right pylon through the rotor downwash, 3 s at 100 Hz) over
 * 13 V x 5 R x 5 S x 2 T x 2 A = 1300 states, its clearance checked with the distance history at
 * 100 Hz against a helicopter of ~261k triangles (tools/make_example_meshes.py --resolution 3)
 * and the 10k-triangle tank.
 *
 * Prints: the meshes (jettison mesh info), the time to load the envelope (the case, then the
 * meshes and their trees), then the envelope run from scratch on 1 thread and on 2 threads, each
 * in its own run folder: wall time, phase A (simulate) and phase B (clear), states/s, and the
 * speed-up; a resumed run on the finished folder; what explains phase B's cost (distance checks
 * per state, from the run database) and the verdicts (clear / margin / collision / failed, per
 * airspeed), so a reader sees the envelope is physically sensible. A program, not a test.
 *
 * Environment: JT_BENCH_STATES=small runs 100 states (5 V x 5 R x 2 S x 2 T x 1 A) for quick
 * checks; JT_BENCH_THREADS="2" (a list) runs only those thread counts (e.g. under perf);
 * JT_BENCH_RESOLUTION=F the helicopter mesh factor (default 3); JT_BENCH_HISTORY=0 turns the
 * distance history off (to see its cost); JT_BENCH_PROGRESS=1 shows progress on stderr;
 * JT_BENCH_MARKS=1 prints each run's phase start times (CLOCK_MONOTONIC, for perf report --time);
 * JT_KEEP=1 keeps the temporary folder (its path is printed). */
#define _DEFAULT_SOURCE /* sysconf, uname, mkdtemp, popen */
#include "bench_common.h"
#include "jettison/envelope.h"
#include "jettison/mesh.h"
#include "jettison/polar_job.h"
#include "jettison/report.h"
#include "jettison/run.h"
#include "jettison/units.h"

#include <math.h>
#include <sqlite3.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/resource.h>

#ifndef JT_CLI_PATH
#error "JT_CLI_PATH: the jettison program (bench/CMakeLists.txt)"
#endif
#ifndef JT_PYTHON
#define JT_PYTHON "python3"
#endif

void openblas_set_num_threads(int); /* as the jettison program does (cli/main.c) */

static const char ENVELOPE_FULL[] =
    "envelope:\n"
    "  series:\n"
    "    - name: bench\n"
    "      V: {from: 0 kt, to: 120 kt, step: 10 kt}\n"
    "      R: [-1000, -500, 0, 500, 1000]\n"
    "      S: [-10 deg, -5 deg, 0 deg, 5 deg, 10 deg]\n"
    "      T: [ISA, ISA+20]\n"
    "      A: [0 ft, 3000 ft]\n";

static const char ENVELOPE_SMALL[] =
    "envelope:\n"
    "  series:\n"
    "    - name: bench\n"
    "      V: {from: 0 kt, to: 120 kt, step: 30 kt}\n"
    "      R: [-1000, -500, 0, 500, 1000]\n"
    "      S: [-5 deg, 5 deg]\n"
    "      T: [ISA, ISA+20]\n"
    "      A: [0 ft]\n";

/* --samples N: the uncertainty of docs/uncertainty.md on the tank (issue 21's example), N
 * samples per state, each a flight and a check beside the nominal's */
static const char UNCERTAINTY[] =
    "uncertainty:\n"
    "  samples: %d\n"
    "  seed: 1\n"
    "  parameters:\n"
    "    - {key: store.mass, distribution: normal, sigma: 3 %%}\n"
    "    - {key: store.release.delay, distribution: uniform, from: 0.03 s, to: 0.08 s}\n"
    "    - {key: \"store.mount.position[0]\", distribution: normal, sigma: 20 mm}\n"
    "    - {key: \"store.release.ejectors[0].force\", distribution: normal, sigma: 5 %%,"
    " truncate: 3, group: cartridge}\n"
    "    - {key: \"store.release.ejectors[1].force\", distribution: normal, sigma: 5 %%,"
    " truncate: 3, group: cartridge}\n"
    "    - {key: store.polar_scale.CZ, distribution: normal, sigma: 10 %%, truncate: 3}\n";

static char scratch[256]; /* the temporary folder, kept on a failure for a look */

static void fail(const char *what, const jt_error *err)
{
    char buf[1024];
    fprintf(stderr, "bench_envelope: %s: %s\n", what, jt_error_format(err, buf, sizeof buf));
    fprintf(stderr, "bench_envelope: the scratch folder is kept: %s\n", scratch);
    exit(1);
}

static void die(const char *what)
{
    fprintf(stderr, "bench_envelope: %s\n", what);
    fprintf(stderr, "bench_envelope: the scratch folder is kept: %s\n", scratch);
    exit(1);
}

static char *read_text(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (fp == NULL) {
        die("cannot read examples/tank-drop/case.yaml");
    }
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    char *s = malloc((size_t)n + 1);
    if (s == NULL || fread(s, 1, (size_t)n, fp) != (size_t)n) {
        die("cannot read the example case");
    }
    s[n] = '\0';
    fclose(fp);
    return s;
}

/* The example case with its data path fixed, clearance.history set, and the bench's envelope
 * in place of the example's own (any top-level `envelope:` section of it is left out). */
static void write_case(const char *path, const char *envelope, bool history_on)
{
    char src[1024], data[1024];
    snprintf(src, sizeof src, "%s/examples/tank-drop/case.yaml", JT_SOURCE_DIR);
    snprintf(data, sizeof data, "%s/data/", JT_SOURCE_DIR);
    char *text = read_text(src);
    FILE *fp = fopen(path, "w");
    if (fp == NULL) {
        die("cannot write the case file");
    }
    int fixed = 0, history = 0;
    char section[64] = "";
    for (const char *p = text; *p != '\0';) {
        const char *eol = strchr(p, '\n');
        size_t len = eol != NULL ? (size_t)(eol - p) + 1 : strlen(p);
        const char *line = p;
        p += len;
        if (line[0] != ' ' && line[0] != '#' && line[0] != '\n' && line[0] != '\r') {
            size_t k = strcspn(line, ":\n");
            snprintf(section, sizeof section, "%.*s", (int)(k < 63 ? k : 63), line);
        }
        if (strcmp(section, "envelope") == 0 ||
            (strcmp(section, "clearance") == 0 && strncmp(line, "  history:", 10) == 0)) {
            continue;
        }
        const char *hit = strstr(line, "../../data/");
        if (hit != NULL && hit < line + len) {
            fwrite(line, 1, (size_t)(hit - line), fp);
            fputs(data, fp);
            fwrite(hit + 11, 1, len - (size_t)(hit + 11 - line), fp);
            fixed++;
        } else {
            fwrite(line, 1, len, fp);
        }
        if (len >= 10 && strncmp(line, "clearance:", 10) == 0) {
            fputs(history_on ? "  history: true                  # the distance at the output rate\n"
                             : "  history: false\n",
                  fp);
            history++;
        }
    }
    fputs("\n", fp);
    fputs(envelope, fp);
    fclose(fp);
    free(text);
    if (fixed != 1 || history != 1) {
        die("the example case changed: its data path or clearance section was not found");
    }
}

static void build_polar(const char *path, const jt_units *u)
{
    jt_error err = {0};
    jt_polar_job *job = NULL;
    jt_polar *p = NULL;
    char yaml[1024];
    snprintf(yaml, sizeof yaml, "%s/examples/tank/polar.yaml", JT_SOURCE_DIR);
    if (jt_polar_job_load(yaml, NULL, u, &job, &err) != JT_OK ||
        jt_polar_job_build(job, NULL, &p, &err) != JT_OK) {
        fail("polar build", &err);
    }
    if (jt_polar_save(p, path, &err) != JT_OK) {
        fail("polar save", &err);
    }
    jt_polar_destroy(p);
    jt_polar_job_destroy(job);
}

static void run_cmd(const char *cmd)
{
    int rc = system(cmd);
    if (rc != 0) {
        fprintf(stderr, "bench_envelope: '%s' failed (%d)\n", cmd, rc);
        exit(1);
    }
}

/* `jettison mesh info` of every mesh: the triangle counts and that each part is closed. */
static void mesh_info(const char *dir)
{
    static const char *const files[] = {"fuselage", "tailboom", "sponson", "pylon", "gear",
                                        "tank"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        char cmd[2048], line[1024];
        snprintf(cmd, sizeof cmd, "'%s' mesh info '%s/meshes/%s.stl'", JT_CLI_PATH, dir, files[i]);
        FILE *p = popen(cmd, "r");
        if (p == NULL) {
            die("cannot run jettison mesh info");
        }
        while (fgets(line, sizeof line, p) != NULL) {
            const char *part = strstr(line, "  part ");
            if (part == line) { /* the part lines: triangles and edges, "(closed)" */
                printf("  %s", line + 7);
            }
        }
        if (pclose(p) != 0) {
            die("jettison mesh info failed");
        }
    }
}

/* ---- a run ------------------------------------------------------------------------------ */

/* The process's CPU time (user + system, all threads), s. */
static double cpu_now(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
           (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
}

/* The 1-minute load average: the machine is shared; a load above the threads asked for means
 * other work took cores from the run (then cpu/wall below the threads says by how much). */
static double load_now(void)
{
    double l = -1;
    FILE *fp = fopen("/proc/loadavg", "r");
    if (fp != NULL) {
        if (fscanf(fp, "%lf", &l) != 1) {
            l = -1;
        }
        fclose(fp);
    }
    return l;
}

/* CLOCK_MONOTONIC when each phase of the last run started (for `perf report --time` with
 * `perf record -k CLOCK_MONOTONIC`: JT_BENCH_MARKS=1 prints them). */
static double mark_a = -1, mark_b = -1, cpu_b = -1;
static double cpu_now(void);

static void progress(void *ctx, const jt_run_progress *p)
{
    double *mark = p->phase == JT_PHASE_SIMULATE ? &mark_a : &mark_b;
    if (*mark < 0) {
        *mark = bench_now();
        if (p->phase == JT_PHASE_CLEAR) {
            cpu_b = cpu_now();
        }
    }
    if (ctx == NULL) {
        return;
    }
    fprintf(stderr, "\r  phase %s: %ld/%ld (%ld failed, %ld collisions) %.1f s   ",
            p->phase == JT_PHASE_SIMULATE ? "A" : "B", p->done, p->total, p->failed,
            p->collisions, p->elapsed);
    if (p->done == p->total) {
        fputc('\n', stderr);
    }
}

static double run_cpu, run_cpu_a, run_cpu_b, run_load0, run_load1;

static jt_run_stats run_envelope(const jt_envelope *e, const char *dir, int threads,
                                 double *open_s, double *all_s)
{
    run_load0 = load_now();
    double c0 = cpu_now();
    jt_error err = {0};
    jt_run *r = NULL;
    bool show = getenv("JT_BENCH_PROGRESS") != NULL;
    double t0 = bench_now();
    if (jt_run_open(e, dir, &r, &err) != JT_OK) {
        fail("run open", &err);
    }
    *open_s = bench_now() - t0;
    mark_a = mark_b = cpu_b = -1;
    jt_run_opts o = {.phases = JT_PHASE_SIMULATE | JT_PHASE_CLEAR, .threads = threads,
                     .progress = progress, .progress_ctx = show ? (void *)dir : NULL};
    jt_run_stats s = {0};
    if (jt_run_execute(r, &o, &s, &err) != JT_OK) {
        fail("run", &err);
    }
    jt_run_close(r);
    *all_s = bench_now() - t0;
    double c1 = cpu_now();
    run_cpu = c1 - c0;
    run_cpu_a = cpu_b >= 0 ? cpu_b - c0 : run_cpu;
    run_cpu_b = cpu_b >= 0 ? c1 - cpu_b : 0.0;
    run_load1 = load_now();
    if (getenv("JT_BENCH_MARKS") != NULL) {
        printf("           marks (CLOCK_MONOTONIC): phase A %.3f, phase B %.3f, end %.3f\n",
               mark_a, mark_b, t0 + *all_s);
    }
    return s;
}

static void print_run(const char *label, const jt_run_stats *s, double open_s, double all_s)
{
    double n = (double)s->states;
    printf("%-10s wall %8.2f s (open %.2f s, run %.2f s, close/outputs %.2f s) %7.1f states/s\n",
           label, all_s, open_s, s->wall_total, all_s - open_s - s->wall_total,
           s->wall_total > 0 ? n / s->wall_total : 0.0);
    printf("           phase A (simulate) %8.2f s  %4ld states  %7.1f states/s  %7.2f ms/state "
           "per thread\n",
           s->wall_simulate, s->simulated,
           s->wall_simulate > 0 ? (double)s->simulated / s->wall_simulate : 0.0,
           s->simulated > 0 ? 1e3 * s->wall_simulate * s->threads / (double)s->simulated : 0.0);
    printf("           phase B (clear)    %8.2f s  %4ld states  %7.1f states/s  %7.2f ms/state "
           "per thread\n",
           s->wall_clear, s->cleared,
           s->wall_clear > 0 ? (double)s->cleared / s->wall_clear : 0.0,
           s->cleared > 0 ? 1e3 * s->wall_clear * s->threads / (double)s->cleared : 0.0);
    printf("           threads %d; skipped %ld (A) %ld (B); failed %ld, collisions %ld, margin "
           "violations %ld\n",
           s->threads, s->skipped_simulate, s->skipped_clear, s->failed, s->collisions,
           s->margin_violations);
    printf("           cpu %.2f s = %.2f x wall; load average %.2f before, %.2f after (shared "
           "machine)\n",
           run_cpu, all_s > 0 ? run_cpu / all_s : 0.0, run_load0, run_load1);
    if (s->simulated > 0 || s->cleared > 0) {
        printf("           cpu per state: phase A %.2f ms (open + A), phase B %.2f ms (B + "
               "outputs): what contention does not change\n",
               s->simulated > 0 ? 1e3 * run_cpu_a / (double)s->simulated : 0.0,
               s->cleared > 0 ? 1e3 * run_cpu_b / (double)s->cleared : 0.0);
    }
}

/* ---- what the database says ---------------------------------------------------------------- */

static sqlite3 *open_db(const char *dir)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/jettison.db", dir);
    sqlite3 *db = NULL;
    if (sqlite3_open_v2(path, &db, SQLITE_OPEN_READONLY, NULL) != SQLITE_OK) {
        die("cannot open the run database");
    }
    return db;
}

static sqlite3_stmt *prepare(sqlite3 *db, const char *sql)
{
    sqlite3_stmt *q = NULL;
    if (sqlite3_prepare_v2(db, sql, -1, &q, NULL) != SQLITE_OK) {
        fprintf(stderr, "bench_envelope: %s: %s\n", sql, sqlite3_errmsg(db));
        exit(1);
    }
    return q;
}

static void print_database(const char *dir, double wall_clear, int threads)
{
    sqlite3 *db = open_db(dir);
    sqlite3_stmt *q = prepare(db, "SELECT count(*), avg(n), min(n), max(n), sum(status != 0), "
                                  "sum(length(data)) FROM trajectories");
    if (sqlite3_step(q) == SQLITE_ROW) {
        printf("trajectories: %d stored, %.1f samples each (%d-%d), %d failed, %.1f MB of "
               "trajectories\n",
               sqlite3_column_int(q, 0), sqlite3_column_double(q, 1), sqlite3_column_int(q, 2),
               sqlite3_column_int(q, 3), sqlite3_column_int(q, 4),
               sqlite3_column_double(q, 5) / 1e6);
    }
    sqlite3_finalize(q);
    q = prepare(db, "SELECT count(*), sum(checks), avg(checks), min(checks), max(checks), "
                    "avg(n_history), sum(length(history)) FROM clearance WHERE status = 0");
    if (sqlite3_step(q) == SQLITE_ROW) {
        long n = sqlite3_column_int64(q, 0);
        double total = sqlite3_column_double(q, 1);
        printf("clearance: %ld checked, distance checks per state mean %.1f (min %d, max %d), "
               "%.2f M in all; history %.1f points per state (%.1f MB)\n",
               n, sqlite3_column_double(q, 2), sqlite3_column_int(q, 3),
               sqlite3_column_int(q, 4), total / 1e6, sqlite3_column_double(q, 5),
               sqlite3_column_double(q, 6) / 1e6);
        if (total > 0) {
            printf("           phase B: %.1f us of thread time per distance check (all of phase "
                   "B / checks)\n",
                   1e6 * wall_clear * threads / total);
        }
    }
    sqlite3_finalize(q);
    /* the minimum after t_s is often the interface's at t_s (the stroke): the closest pass
     * says how near the store came on its way past */
    q = prepare(db, "SELECT result, count(*), avg(checks), avg(min_distance), min(min_distance), "
                    "count(d_pass), avg(d_pass), min(d_pass) FROM clearance GROUP BY result "
                    "ORDER BY result");
    printf("verdicts:  result     states  checks/state  mean min distance  least (m)  with a "
           "pass  mean pass  least pass (m)\n");
    while (sqlite3_step(q) == SQLITE_ROW) {
        printf("           %-10s %6d  %12.1f  %17.3f  %9.3f  %11d  %9.3f  %14.3f\n",
               sqlite3_column_text(q, 0), sqlite3_column_int(q, 1),
               sqlite3_column_double(q, 2), sqlite3_column_double(q, 3),
               sqlite3_column_double(q, 4), sqlite3_column_int(q, 5),
               sqlite3_column_double(q, 6), sqlite3_column_double(q, 7));
    }
    sqlite3_finalize(q);
    /* per airspeed: the states table gives V (SI) and the trajectory key of each state */
    q = prepare(db,
                "SELECT round(s.V * 3600.0 / 1852.0), count(*),"
                " sum(c.result = 'clear'), sum(c.result = 'margin'),"
                " sum(c.result = 'collision'), sum(c.result = 'failed' OR c.result IS NULL),"
                " avg(c.checks), min(c.min_distance),"
                " group_concat(DISTINCT c.min_part_heli), group_concat(DISTINCT c.contact_part_heli)"
                " FROM states s LEFT JOIN clearance c ON c.traj = s.traj"
                " GROUP BY s.V ORDER BY s.V");
    printf("per V:     V (kt)  states  clear  margin  collision  failed  checks/state  "
           "least (m)  nearest part / hit\n");
    while (sqlite3_step(q) == SQLITE_ROW) {
        const unsigned char *near = sqlite3_column_text(q, 8), *hit = sqlite3_column_text(q, 9);
        printf("           %6.0f  %6d  %5d  %6d  %9d  %6d  %12.1f  %9.3f  %s / %s\n",
               sqlite3_column_double(q, 0), sqlite3_column_int(q, 1), sqlite3_column_int(q, 2),
               sqlite3_column_int(q, 3), sqlite3_column_int(q, 4), sqlite3_column_int(q, 5),
               sqlite3_column_double(q, 6), sqlite3_column_double(q, 7),
               near != NULL ? (const char *)near : "-", hit != NULL ? (const char *)hit : "-");
    }
    sqlite3_finalize(q);
    q = prepare(db, "SELECT reason, count(*) FROM (SELECT reason FROM trajectories WHERE status "
                    "!= 0 UNION ALL SELECT reason FROM clearance WHERE status != 0) GROUP BY "
                    "reason ORDER BY 2 DESC LIMIT 5");
    while (sqlite3_step(q) == SQLITE_ROW) {
        printf("failed:    %d x %s\n", sqlite3_column_int(q, 1), sqlite3_column_text(q, 0));
    }
    sqlite3_finalize(q);
    sqlite3_close(db);
}

static bool same_file(const char *a, const char *b)
{
    FILE *fa = fopen(a, "rb"), *fb = fopen(b, "rb");
    bool same = fa != NULL && fb != NULL;
    while (same) {
        int ca = fgetc(fa), cb = fgetc(fb);
        same = ca == cb;
        if (ca == EOF || cb == EOF) {
            break;
        }
    }
    if (fa != NULL) {
        fclose(fa);
    }
    if (fb != NULL) {
        fclose(fb);
    }
    return same;
}

/* ---- main -------------------------------------------------------------------------------- */

static int samples_arg(int argc, char **argv)
{
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--samples") == 0 && i + 1 < argc && atoi(argv[i + 1]) > 0) {
            return atoi(argv[i + 1]);
        }
        fprintf(stderr, "usage: bench_envelope [--samples N]\n");
        exit(2);
    }
    return 0;
}

/* The database's size on disk (with SQLite's write-ahead log). */
/* Issue 23: the report of the whole envelope with its default pages in <= 60 s, <= 100 MB. */
static void print_report(const char *run_dir, long n_states)
{
    jt_report_opts o = jt_report_opts_default();
    jt_report_info info;
    jt_error err = {0};
    double t0 = bench_now();
    if (jt_report_write(run_dir, &o, &info, &err) != JT_OK) {
        fail("jettison report", &err);
    }
    double t = bench_now() - t0;
    double mb = (double)info.bytes / 1e6;
    printf("report:    %.2f s for %ld states, %d state pages (worst:10 and every state not "
           "clear)%s, %.1f MB; target <= 60 s and <= 100 MB: %s\n",
           t, n_states, info.pages, info.viewer_3d ? " with 3D views" : "", mb,
           t <= 60.0 && mb <= 100.0 ? "met" : "NOT met");
}

static double db_megabytes(const char *run_dir)
{
    const char *ext[] = {"", "-wal"};
    double mb = 0;
    for (int k = 0; k < 2; k++) {
        char path[1024];
        struct stat st;
        snprintf(path, sizeof path, "%s/jettison.db%s", run_dir, ext[k]);
        mb += stat(path, &st) == 0 ? (double)st.st_size / 1e6 : 0.0;
    }
    return mb;
}

int main(int argc, char **argv)
{
    int samples = samples_arg(argc, argv);
    setvbuf(stdout, NULL, _IOLBF, 0); /* figures as they come, also into a file */
    openblas_set_num_threads(1);
    bench_print_machine();
    printf("load average at start: %.2f\n", load_now());
    const char *states_env = getenv("JT_BENCH_STATES");
    bool small = states_env != NULL && strcmp(states_env, "small") == 0;
    const char *res_env = getenv("JT_BENCH_RESOLUTION");
    double resolution = res_env != NULL ? atof(res_env) : 3.0;
    const char *threads_env = getenv("JT_BENCH_THREADS");
    int threads[8], n_threads = 0;
    for (const char *p = threads_env != NULL ? threads_env : "1 2"; *p != '\0' && n_threads < 8;) {
        char *end;
        long t = strtol(p, &end, 10);
        if (end == p) {
            p++;
            continue;
        }
        threads[n_threads++] = (int)t;
        p = end;
    }

    jt_units *u = NULL;
    jt_error err = {0};
    if (jt_units_create(&u, &err) != JT_OK) {
        fail("units", &err);
    }
    char dir[256], path[1024], cmd[2048];
    bench_mkdtemp(dir, sizeof dir);
    snprintf(scratch, sizeof scratch, "%s", dir);
    const char *hist_env0 = getenv("JT_BENCH_HISTORY");
    printf("envelope: examples/tank-drop (Puma, 300 kg tank, downwash), %s, 3 s at 100 Hz, "
           "clearance %s\n",
           small ? "JT_BENCH_STATES=small: 5 V x 5 R x 2 S x 2 T x 1 A"
                 : "13 V x 5 R x 5 S x 2 T x 2 A",
           hist_env0 != NULL && strcmp(hist_env0, "0") == 0
               ? "WITHOUT the distance history (JT_BENCH_HISTORY=0)"
               : "with the distance history at 100 Hz");

    double t0 = bench_now();
    snprintf(path, sizeof path, "%s/tank.h5", dir);
    build_polar(path, u);
    double t_polar = bench_now() - t0;
    t0 = bench_now();
    snprintf(cmd, sizeof cmd, "'%s' '%s/tools/make_example_meshes.py' '%s/meshes' --resolution %g",
             JT_PYTHON, JT_SOURCE_DIR, dir, resolution);
    run_cmd(cmd);
    double t_meshes = bench_now() - t0;
    char case_path[1024];
    snprintf(case_path, sizeof case_path, "%s/case.yaml", dir);
    const char *hist_env = getenv("JT_BENCH_HISTORY");
    bool history_on = hist_env == NULL || strcmp(hist_env, "0") != 0;
    char envelope[2048];
    int k0 = samples > 0 ? snprintf(envelope, sizeof envelope, UNCERTAINTY, samples) : 0;
    snprintf(envelope + k0, sizeof envelope - (size_t)k0, "%s",
             small ? ENVELOPE_SMALL : ENVELOPE_FULL);
    write_case(case_path, envelope, history_on);
    if (samples > 0) {
        printf("uncertainty: %d samples per state (mass, delay, mount x, both ejectors' force "
               "as one cartridge, the polar's CZ): each a flight and a check, figures only\n",
               samples);
    }
    printf("setup: polar built in %.2f s, meshes written in %.2f s (make_example_meshes.py "
           "--resolution %g)\n", t_polar, t_meshes, resolution);
    printf("meshes (jettison mesh info):\n");
    mesh_info(dir);

    /* the envelope: the case alone, then with the meshes and their trees */
    t0 = bench_now();
    jt_envelope *e = NULL;
    jt_envelope_opts eo = {.load_clearance = false};
    if (jt_envelope_load(case_path, u, &eo, &e, &err) != JT_OK) {
        fail("envelope load", &err);
    }
    double t_case = bench_now() - t0;
    jt_envelope_destroy(e);
    t0 = bench_now();
    eo.load_clearance = true;
    if (jt_envelope_load(case_path, u, &eo, &e, &err) != JT_OK) {
        fail("envelope load", &err);
    }
    double t_load = bench_now() - t0;
    const jt_clear_case *cc = jt_envelope_clear_case(e, 0);
    const jt_mesh *heli = jt_clear_case_helicopter(cc), *store = jt_clear_case_store(cc);
    long n_states = jt_envelope_state_count(e, 0);
    printf("jt_envelope_load: %.3f s with the meshes and trees (%.3f s without: the meshes and "
           "trees %.3f s); helicopter %d triangles in %d parts, store %d triangles; %ld states\n",
           t_load, t_case, t_load - t_case, jt_mesh_triangle_count(heli),
           jt_mesh_part_count(heli), jt_mesh_triangle_count(store), n_states);

    double wall[8] = {0}, wall_a[8] = {0}, wall_b[8] = {0};
    char first_dir[512] = "", run_dir[512] = "";
    for (int k = 0; k < n_threads; k++) {
        snprintf(run_dir, sizeof run_dir, "%s/run-%dthread", dir, threads[k]);
        double open_s, all_s;
        jt_run_stats s = run_envelope(e, run_dir, threads[k], &open_s, &all_s);
        char label[32];
        snprintf(label, sizeof label, "%d thread%s", threads[k], threads[k] > 1 ? "s" : "");
        print_run(label, &s, open_s, all_s);
        wall[k] = s.wall_total;
        wall_a[k] = s.wall_simulate;
        wall_b[k] = s.wall_clear;
        if (k == 0) {
            snprintf(first_dir, sizeof first_dir, "%s", run_dir);
        } else {
            char a[1024], b[1024];
            snprintf(a, sizeof a, "%s/summary-bench.csv", first_dir);
            snprintf(b, sizeof b, "%s/summary-bench.csv", run_dir);
            printf("           summary-bench.csv %s the %d-thread run's\n",
                   same_file(a, b) ? "byte-identical to" : "DIFFERS from", threads[0]);
        }
        if (k == n_threads - 1) {
            print_database(run_dir, s.wall_clear, s.threads);
            printf("database:  %.1f MB (jettison.db with its log) for %ld states x %d "
                   "samples\n", db_megabytes(run_dir), n_states, samples + 1);
        }
    }
    for (int k = 1; k < n_threads; k++) {
        printf("speed-up %d -> %d threads: total %.2f x, phase A %.2f x, phase B %.2f x\n",
               threads[0], threads[k], wall[0] / wall[k], wall_a[0] / wall_a[k],
               wall_b[0] / wall_b[k]);
    }
    if (n_threads > 0) {
        double open_s, all_s;
        jt_run_stats s = run_envelope(e, run_dir, threads[n_threads - 1], &open_s, &all_s);
        print_run("resume", &s, open_s, all_s);
    }
    double target = 30.0 * (double)n_states / 1300.0;
    if (n_threads > 0 && samples > 0) { /* issue 21: 1300 x 100 samples in <= 10 minutes */
        target = 600.0 * (double)n_states * samples / (1300.0 * 100.0);
        printf("target: %ld states x %d samples in <= %.1f s (10 min for 1300 x 100): %s "
               "(%.2f s on %d threads; %.2f ms of wall per sample)\n",
               n_states, samples, target, wall[n_threads - 1] <= target ? "met" : "NOT met",
               wall[n_threads - 1], threads[n_threads - 1],
               1e3 * wall[n_threads - 1] / ((double)n_states * (samples + 1)));
    } else if (n_threads > 0) {
        printf("target: the whole envelope in <= 30 s (%.1f s for %ld states): %s (%.2f s on "
               "%d threads)\n",
               target, n_states, wall[n_threads - 1] <= target ? "met" : "NOT met",
               wall[n_threads - 1], threads[n_threads - 1]);
    }

    if (n_threads > 0) {
        print_report(run_dir, n_states);
    }
    jt_envelope_destroy(e);
    jt_units_destroy(u);
    if (getenv("JT_KEEP") != NULL) {
        printf("kept: %s\n", dir);
    } else {
        snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
        run_cmd(cmd);
    }
    return 0;
}
