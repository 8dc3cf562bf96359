#define _POSIX_C_SOURCE 200809L
#define _DEFAULT_SOURCE /* setgroups */
#include "jt_test.h"

#include "jettison/run_data.h"

#include "jettison/helicopter.h"
#include "jettison/polar.h"
#include "jettison/units.h"

#include <errno.h>
#include <fcntl.h>
#include <grp.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

void jt_test_assert_close(double a, double b, double tol, const char *ea, const char *eb,
                          const char *file, int line)
{
    if (!(fabs(a - b) <= tol)) {
        fail_msg("%s:%d: %s = %.17g and %s = %.17g differ by %.3g > %.3g", file, line, ea, a, eb, b,
                 fabs(a - b), tol);
    }
}

void jt_test_mkdtemp(char *out, size_t size)
{
    const char *base = getenv("TMPDIR");
    snprintf(out, size, "%s/jettison-test-XXXXXX", base != NULL && base[0] ? base : "/tmp");
    if (mkdtemp(out) == NULL) {
        fail_msg("mkdtemp(%s): %s", out, strerror(errno));
    }
}

void jt_test_rmtree(const char *path)
{
    if (path == NULL || strncmp(path, "/", 1) != 0 || strstr(path, "jettison-test-") == NULL) {
        return; /* only ever remove our own temp folders */
    }
    pid_t pid = fork();
    if (pid == 0) {
        execlp("rm", "rm", "-rf", "--", path, (char *)NULL);
        _exit(127);
    }
    if (pid > 0) {
        int status;
        waitpid(pid, &status, 0);
    }
}

void jt_test_write_file(const char *path, const char *text)
{
    jt_test_write_concat(path, text, "", "");
}

void jt_test_write_concat(const char *path, const char *a, const char *between, const char *b)
{
    FILE *fp = fopen(path, "wb");
    if (fp == NULL) {
        fail_msg("cannot write %s: %s", path, strerror(errno));
    }
    fputs(a, fp);
    fputs(between, fp);
    fputs(b, fp);
    fclose(fp);
}

void jt_test_write_in(const char *dir, const char *name, const char *a, const char *b, char *path,
                      size_t size)
{
    char own[1024];
    if (path == NULL) {
        path = own;
        size = sizeof own;
    }
    int n = snprintf(path, size, "%s/%s", dir, name);
    if (n < 0 || (size_t)n >= size) {
        fail_msg("the path %s/%s does not fit in %zu bytes", dir, name, size);
        return;
    }
    jt_test_write_concat(path, a, "", b != NULL ? b : "");
}

char *jt_test_read_file(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (fp == NULL) {
        return NULL;
    }
    size_t cap = 4096, len = 0;
    char *buf = malloc(cap);
    size_t got;
    while (buf != NULL && (got = fread(buf + len, 1, cap - len - 1, fp)) > 0) {
        len += got;
        if (len + 1 >= cap) {
            char *g = realloc(buf, cap * 2);
            if (g == NULL) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = g;
            cap *= 2;
        }
    }
    fclose(fp);
    if (buf != NULL) {
        buf[len] = '\0';
    }
    return buf;
}

static char *slurp_fd(int fd)
{
    size_t cap = 4096, len = 0;
    char *buf = malloc(cap);
    ssize_t got;
    while (buf != NULL && (got = read(fd, buf + len, cap - len - 1)) > 0) {
        len += (size_t)got;
        if (len + 1 >= cap) {
            char *g = realloc(buf, cap * 2);
            if (g == NULL) {
                free(buf);
                return NULL;
            }
            buf = g;
            cap *= 2;
        }
    }
    if (buf != NULL) {
        buf[len] = '\0';
    }
    return buf;
}

/* In the valgrind pass the CLI smoke tests (tests/CMakeLists.txt, JT_MEMCHECK_CLI) run each
 * jettison they start under memcheck: an error there exits 99, which no test expects.
 * JT_TEST_CLI_VALGRIND is 1, or "origins" to track where uninitialised values came from. */
static void exec_cli(const char *const *argv)
{
    const char *vg = getenv("JT_TEST_CLI_VALGRIND");
    bool origins = vg != NULL && strcmp(vg, "origins") == 0;
    if (vg != NULL && (origins || strcmp(vg, "1") == 0) && strcmp(argv[0], JT_CLI_PATH) == 0) {
        enum { PREFIX = 6, MAX_ARGS = 250 };
        const char *args[PREFIX + MAX_ARGS + 1] = {
            "valgrind", "--error-exitcode=99", "--leak-check=no", "-q",
            origins ? "--track-origins=yes" : "--track-origins=no", "--"};
        int n = 0;
        while (argv[n] != NULL && n < MAX_ARGS) {
            args[PREFIX + n] = argv[n];
            n++;
        }
        args[PREFIX + n] = NULL;
        execvp(args[0], (char *const *)args);
        _exit(127);
    }
    execv(argv[0], (char *const *)argv);
}

/* The child's side of a spawn: redirected, its environment set, as another user when uid >= 0
 * (after its output files are open: the user may not be able to make them). */
static long spawn_as(const char *const *argv, const char *out_path, const char *err_path,
                     const char *env_set, long uid)
{
    pid_t pid = fork();
    if (pid == 0) {
        int fo = open(out_path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
        int fe = open(err_path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
        int fi = open("/dev/null", O_RDONLY);
        if (fo < 0 || fe < 0 || fi < 0) {
            _exit(126);
        }
        dup2(fi, 0);
        dup2(fo, 1);
        dup2(fe, 2);
        const char *eq = env_set != NULL ? strchr(env_set, '=') : NULL;
        if (eq != NULL) {
            char name[256];
            snprintf(name, sizeof name, "%.*s", (int)(eq - env_set), env_set);
            setenv(name, eq + 1, 1);
        }
        if (uid >= 0 &&
            (setgroups(0, NULL) != 0 || setgid((gid_t)uid) != 0 || setuid((uid_t)uid) != 0 ||
             access(argv[0], X_OK) != 0 || access(".", R_OK | X_OK) != 0)) {
            _exit(JT_TEST_SPAWN_UNREACHABLE);
        }
        exec_cli(argv);
        _exit(127);
    }
    return (long)pid;
}

long jt_test_spawn(const char *const *argv, const char *out_path, const char *err_path,
                   const char *env_set)
{
    return spawn_as(argv, out_path, err_path, env_set, -1);
}

long jt_test_spawn_as(const char *const *argv, const char *out_path, const char *err_path,
                      const char *env_set, long uid)
{
    return spawn_as(argv, out_path, err_path, env_set, uid);
}

void jt_test_run_ok(const char *const *argv)
{
    jt_test_output r = jt_test_run_output(argv);
    char msg[2048];
    snprintf(msg, sizeof msg, "%s %s: exit %d: %s", argv[0], argv[1] != NULL ? argv[1] : "", r.code,
             r.err != NULL ? r.err : "");
    int code = r.code;
    jt_test_output_free(&r);
    if (code != 0) {
        fail_msg("%s", msg);
    }
}

void jt_test_strip_envelope(char *text)
{
    char *start = strstr(text, "\nenvelope:");
    if (start == NULL) {
        return;
    }
    start++;
    char *end = strchr(start, '\n');
    while (end != NULL && (end[1] == ' ' || end[1] == '#' || end[1] == '\n')) {
        end = strchr(end + 1, '\n');
    }
    if (end == NULL) {
        *start = '\0';
    } else {
        memmove(start, end + 1, strlen(end + 1) + 1);
    }
}

void jt_test_make_example_run(const char *envelope, const char *duration, const char *run_name,
                              char *case_path, size_t case_size, char *run_dir, size_t run_size)
{
    char polar[512], meshes[512];
    jt_test_tmpdir_path(polar, sizeof polar, "tank.h5");
    jt_test_tmpdir_path(meshes, sizeof meshes, "meshes");
    jt_test_tmpdir_path(case_path, case_size, "case.yaml");
    jt_test_tmpdir_path(run_dir, run_size, run_name);
    jt_test_run_ok((const char *const[]){JT_CLI_PATH, "polar", "build",
                                         JT_EXAMPLES_DIR "/tank/polar.yaml", "-o", polar, "--quiet",
                                         NULL});
    jt_test_run_ok((const char *const[]){
        JT_PYTHON, JT_EXAMPLES_DIR "/../tools/make_example_meshes.py", meshes, NULL});
    char *text = jt_test_read_file(JT_EXAMPLES_DIR "/tank-drop/case.yaml");
    assert_non_null(text);
    char *fixed = jt_test_replace_all(text, "../../data/", JT_EXAMPLES_DIR "/../data/");
    assert_non_null(strstr(fixed, "  duration: 3 s\n"));
    char line[64];
    snprintf(line, sizeof line, "  duration: %s\n", duration);
    char *flight = jt_test_replace_all(fixed, "  duration: 3 s\n", line);
    jt_test_strip_envelope(flight);
    /* the views plot the distance over time: keep the check's history */
    char *with_history = jt_test_replace_all(flight, "  distance_tolerance: 1 mm\n",
                                             "  distance_tolerance: 1 mm\n  history: true\n");
    assert_non_null(strstr(with_history, "  history: true\n"));
    free(flight);
    flight = with_history;
    jt_test_write_concat(case_path, flight, "\n", envelope);
    free(flight);
    free(fixed);
    free(text);
    jt_test_run_ok((const char *const[]){JT_CLI_PATH, "run", case_path, "-o", run_dir, "-q", NULL});
}

struct jt_run_data *jt_test_open_run(const char *run_dir, bool meshes)
{
    jt_run_data_opts o = {.load_meshes = meshes};
    jt_run_data *d = NULL;
    jt_error err = {0};
    if (jt_run_data_open(run_dir, &o, &d, &err) != JT_OK) {
        fail_msg("jt_run_data_open(%s): %s: %s", run_dir, err.path, err.message);
    }
    return d;
}

char *jt_test_replace_all(const char *text, const char *from, const char *to)
{
    size_t nf = strlen(from), nt = strlen(to), n = 0;
    for (const char *p = strstr(text, from); p != NULL; p = strstr(p + nf, from)) {
        n++;
    }
    char *out = malloc(strlen(text) + n * nt + 1), *o = out;
    assert_non_null(out);
    for (const char *p = text;;) {
        const char *q = strstr(p, from);
        if (q == NULL) {
            strcpy(o, p);
            break;
        }
        memcpy(o, p, (size_t)(q - p));
        o += q - p;
        memcpy(o, to, nt);
        o += nt;
        p = q + nf;
    }
    return out;
}

int jt_test_run(const char *const *argv, char **out, char **err)
{
    char dir[256];
    jt_test_mkdtemp(dir, sizeof dir);
    char out_path[300], err_path[300];
    snprintf(out_path, sizeof out_path, "%s/out", dir);
    snprintf(err_path, sizeof err_path, "%s/err", dir);
    pid_t pid = jt_test_spawn(argv, out_path, err_path, NULL);
    int status = 0;
    if (pid < 0 || waitpid(pid, &status, 0) < 0) {
        jt_test_rmtree(dir);
        return -1;
    }
    if (out != NULL) {
        int fd = open(out_path, O_RDONLY);
        *out = fd >= 0 ? slurp_fd(fd) : NULL;
        if (fd >= 0) {
            close(fd);
        }
    }
    if (err != NULL) {
        int fd = open(err_path, O_RDONLY);
        *err = fd >= 0 ? slurp_fd(fd) : NULL;
        if (fd >= 0) {
            close(fd);
        }
    }
    jt_test_rmtree(dir);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

double jt_test_json_number(const char *json, const char *key)
{
    char pattern[64];
    snprintf(pattern, sizeof pattern, "\"%s\": ", key);
    const char *p = strstr(json, pattern);
    if (p == NULL) {
        fail_msg("no key %s in %s", key, json);
    }
    return strtod(p + strlen(pattern), NULL);
}

jt_polar *jt_test_constant_polar(int kind, const double c[6], double area, double length)
{
    const double dirs[6][2] = {{0, 0}, {0, 180}, {0, 90}, {0, -90}, {90, 0}, {-90, 0}};
    jt_samples *s = jt_test_samples(kind);
    jt_error err = {0};
    for (int i = 0; i < 6; i++) {
        jt_sample x = {0};
        snprintf(x.name, sizeof x.name, "axis%d", i);
        x.alpha_deg = dirs[i][0];
        x.beta_deg = dirs[i][1];
        for (int k = 0; k < jt_kind_components(jt_samples_kind(s)); k++) {
            x.c[k] = c[k];
        }
        x.converged = true;
        assert_int_equal(jt_samples_push(s, &x, &err), JT_OK);
    }
    jt_polar_opts o = jt_polar_opts_default();
    jt_polar_meta meta = {
        .name = "constant", .area = area, .length = length, .store_from_cfd = jt_mat3_identity()};
    jt_polar *p = NULL;
    assert_int_equal(jt_polar_build(s, &o, &meta, &p, &err), JT_OK);
    jt_samples_destroy(s);
    return p;
}

jt_samples *jt_test_samples(int kind)
{
    jt_samples *s = NULL;
    jt_error err = {0};
    if (jt_samples_create((jt_polar_kind)kind, &s, &err) != JT_OK) {
        fail_msg("jt_samples_create: %s", err.message);
    }
    return s;
}

/* the one temporary folder of a test program using the group fixture */
static char tmpdir_path[512];

int jt_test_tmpdir_setup(void **state)
{
    (void)state;
    jt_test_mkdtemp(tmpdir_path, sizeof tmpdir_path);
    return 0;
}

int jt_test_tmpdir_teardown(void **state)
{
    (void)state;
    if (getenv("JT_KEEP") == NULL) {
        jt_test_rmtree(tmpdir_path);
    }
    return 0;
}

const char *jt_test_tmpdir(void)
{
    return tmpdir_path;
}

void jt_test_tmpdir_path(char *out, size_t size, const char *name)
{
    snprintf(out, size, "%s/%s", tmpdir_path, name);
}

unsigned char *jt_test_read_bytes(const char *path, size_t *len)
{
    FILE *fp = fopen(path, "rb");
    assert_non_null(fp);
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    unsigned char *buf = malloc((size_t)n + 1);
    assert_non_null(buf);
    assert_int_equal(fread(buf, 1, (size_t)n, fp), (size_t)n);
    fclose(fp);
    buf[n] = 0;
    *len = (size_t)n;
    return buf;
}

jt_test_output jt_test_run_output(const char *const *argv)
{
    jt_test_output r = {0};
    r.code = jt_test_run(argv, &r.out, &r.err);
    assert_non_null(r.out);
    assert_non_null(r.err);
    return r;
}

jt_test_output jt_test_cli(const char *arg, ...)
{
    const char *argv[JT_TEST_CLI_ARGS + 2] = {JT_CLI_PATH};
    int n = 1;
    va_list ap;
    va_start(ap, arg);
    for (const char *a = arg; a != NULL; a = va_arg(ap, const char *)) {
        if (n > JT_TEST_CLI_ARGS) {
            va_end(ap);
            fail_msg("jt_test_cli: more than %d arguments", JT_TEST_CLI_ARGS);
            return (jt_test_output){.code = -1};
        }
        argv[n++] = a;
    }
    va_end(ap);
    argv[n] = NULL;
    return jt_test_run_output(argv);
}

void jt_test_output_free(jt_test_output *r)
{
    free(r->out);
    free(r->err);
}

double jt_test_uniform(uint64_t *state)
{
    uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return (double)(z >> 11) * 0x1.0p-53;
}

static void keep_last_warning(void *ctx, const char *path, int line, const char *field,
                              const char *message)
{
    (void)path, (void)line, (void)field;
    jt_test_warnings *w = ctx;
    w->n++;
    snprintf(w->last, sizeof w->last, "%s", message);
}

jt_sink jt_test_warning_sink(jt_test_warnings *w)
{
    return (jt_sink){keep_last_warning, w};
}

/* Appends to buf (size bytes, NUL-terminated) what printf would write, cut at the end. */
static void append(char *buf, size_t size, const char *fmt, ...) JT_PRINTF(3, 4);
static void append(char *buf, size_t size, const char *fmt, ...)
{
    size_t used = strlen(buf);
    if (used + 1 >= size) {
        return;
    }
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf + used, size - used, fmt, ap);
    va_end(ap);
}

/* Appends " name" to wrong when the check did not hold. */
static void check(bool held, char *wrong, size_t size, const char *name)
{
    if (!held) {
        append(wrong, size, " %s", name);
    }
}

/* Every word of a list (up to the first NULL) is in text. */
static bool holds_all(const char *text, const char *const words[JT_TEST_ERROR_WORDS])
{
    for (int k = 0; k < JT_TEST_ERROR_WORDS && words[k] != NULL; k++) {
        if (strstr(text, words[k]) == NULL) {
            return false;
        }
    }
    return true;
}

static void append_words(char *buf, size_t size, const char *what,
                         const char *const words[JT_TEST_ERROR_WORDS])
{
    for (int k = 0; k < JT_TEST_ERROR_WORDS && words[k] != NULL; k++) {
        if (k == 0) {
            append(buf, size, ", %s '%s'", what, words[k]);
        } else {
            append(buf, size, " and '%s'", words[k]);
        }
    }
}

void jt_test_assert_error_at(const char *file, int line, jt_status got, const jt_error *err,
                             const jt_test_expected_error *want)
{
    char text[2048];
    jt_error_format(err, text, sizeof text);
    char wrong[256] = "";
    check(want->status == JT_OK ? got != JT_OK : got == want->status, wrong, sizeof wrong,
          "status");
    check(want->path == NULL || strcmp(err->path, want->path) == 0, wrong, sizeof wrong, "path");
    check(want->line == 0 || err->line == want->line, wrong, sizeof wrong, "line");
    check(want->column == 0 || err->column == want->column, wrong, sizeof wrong, "column");
    check(want->field == NULL || strcmp(err->field, want->field) == 0, wrong, sizeof wrong,
          "field");
    check(holds_all(err->message, want->message), wrong, sizeof wrong, "message");
    check(holds_all(text, want->text), wrong, sizeof wrong, "text");
    if (wrong[0] == '\0') {
        return;
    }
    char expected[2048] = "";
    if (want->status == JT_OK) {
        append(expected, sizeof expected, "status any failure");
    } else {
        append(expected, sizeof expected, "status %s", jt_status_name(want->status));
    }
    if (want->path != NULL) {
        append(expected, sizeof expected, ", path %s", want->path);
    }
    if (want->line != 0) {
        append(expected, sizeof expected, ", line %d", want->line);
    }
    if (want->column != 0) {
        append(expected, sizeof expected, ", column %d", want->column);
    }
    if (want->field != NULL) {
        append(expected, sizeof expected, ", field '%s'", want->field);
    }
    append_words(expected, sizeof expected, "message with", want->message);
    append_words(expected, sizeof expected, "text with", want->text);
    fail_msg("%s:%d: not the expected error (wrong:%s)\n"
             "  got:      status %s, %s:%d:%d, field '%s', message '%s'\n"
             "  text:     %s\n"
             "  expected: %s",
             file, line, wrong, jt_status_name(got), err->path, err->line, err->column, err->field,
             err->message, text, expected);
}

void jt_test_polar_lookup(const char *polar, const char *alpha, const char *beta, double c[6])
{
    const char *argv[] = {JT_CLI_PATH, "polar",  "lookup", polar,    "--alpha",
                          alpha,       "--beta", beta,     "--json", NULL};
    jt_test_output r = jt_test_run_output(argv);
    assert_int_equal(r.code, 0);
    static const char *const names[] = {"CX", "CY", "CZ", "Cl", "Cm", "Cn"};
    for (int k = 0; k < 6; k++) {
        c[k] = jt_test_json_number(r.out, names[k]);
    }
    jt_test_output_free(&r);
}

long jt_test_spawn_fsize_limit(const char *const *argv, const char *out_path, const char *err_path,
                               const char *env_set, long max_bytes)
{
    pid_t pid = fork();
    if (pid == 0) {
        /* the limit and the ignored signal are inherited by the command jt_test_spawn starts */
        struct rlimit rl = {(rlim_t)max_bytes, (rlim_t)max_bytes};
        signal(SIGXFSZ, SIG_IGN);
        if (setrlimit(RLIMIT_FSIZE, &rl) != 0) {
            _exit(126);
        }
        long child = jt_test_spawn(argv, out_path, err_path, env_set);
        int status = 0;
        if (child < 0 || waitpid((pid_t)child, &status, 0) < 0) {
            _exit(126);
        }
        _exit(WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status));
    }
    return (long)pid;
}

jt_heli jt_test_load_heli(const char *name)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/../data/helicopters/%s.yaml", JT_EXAMPLES_DIR, name);
    jt_units *u = NULL;
    jt_error err = {0};
    jt_heli h;
    assert_int_equal(jt_units_create(&u, &err), JT_OK);
    jt_status st = jt_heli_load(path, u, &h, &err);
    jt_units_destroy(u);
    if (st != JT_OK) {
        char b[1024];
        fail_msg("%s", jt_error_format(&err, b, sizeof b));
    }
    return h;
}

jt_trim jt_test_trim(const jt_heli *h, double V, double R, double S, double rho, double tol)
{
    jt_flight f = {.V = V, .R = R, .S = S, .density = rho};
    jt_trim_opts o = jt_trim_opts_default();
    if (tol > 0) {
        double w = h->mass * h->gravity;
        o.tol_force = tol * w;
        o.tol_moment = tol * w * h->main.radius;
    }
    jt_trim t;
    jt_error err = {0};
    if (jt_trim_solve(h, &f, &o, &t, &err) != JT_OK) {
        char b[1024];
        fail_msg("%s", jt_error_format(&err, b, sizeof b));
    }
    return t;
}

bool jt_test_on_path(const char *prog)
{
    const char *path = getenv("PATH");
    char buf[4096], full[4200];
    snprintf(buf, sizeof buf, "%s", path != NULL ? path : "/usr/bin:/bin");
    char *save = NULL;
    for (char *dir = strtok_r(buf, ":", &save); dir != NULL; dir = strtok_r(NULL, ":", &save)) {
        snprintf(full, sizeof full, "%s/%s", dir, prog);
        if (access(full, X_OK) == 0) {
            return true;
        }
    }
    return false;
}

/* ---- CSV tables -------------------------------------------------------------------------- */

static int table_count(const char *line, char sep)
{
    int n = 1;
    for (const char *p = line; *p != '\0'; p++) {
        n += *p == sep;
    }
    return n;
}

jt_test_table jt_test_read_table(const char *path)
{
    jt_test_table t = {jt_test_read_file(path), NULL, 0, 0};
    if (t.text == NULL) {
        fail_msg("cannot read %s", path);
    }
    int lines = table_count(t.text, '\n');
    char *save = NULL, *line = strtok_r(t.text, "\n", &save);
    if (line == NULL) {
        fail_msg("%s: no header", path);
    }
    t.n_cols = table_count(line, ',');
    t.field = calloc((size_t)lines * (size_t)t.n_cols, sizeof *t.field);
    assert_non_null(t.field);
    for (int r = 0; line != NULL; r++, line = strtok_r(NULL, "\n", &save)) {
        char **f = t.field + (size_t)r * (size_t)t.n_cols, *rest = line;
        for (int c = 0; c < t.n_cols; c++) {
            char *comma = rest != NULL ? strchr(rest, ',') : NULL;
            f[c] = rest != NULL ? rest : "";
            rest = comma != NULL ? (*comma = '\0', comma + 1) : NULL;
        }
        t.n_rows = r;
    }
    return t;
}

const char *jt_test_table_field(const jt_test_table *t, int row, const char *column)
{
    for (int c = 0; c < t->n_cols; c++) {
        if (strcmp(t->field[c], column) == 0) {
            if (row < 0 || row >= t->n_rows) {
                fail_msg("no row %d (%d rows)", row, t->n_rows);
            }
            return t->field[(size_t)(row + 1) * (size_t)t->n_cols + (size_t)c];
        }
    }
    fail_msg("no column %s", column);
    return "";
}

void jt_test_table_free(jt_test_table *t)
{
    free(t->field);
    free(t->text);
    *t = (jt_test_table){0};
}
