/* The uncertainty through a run (docs/uncertainty.md, "The run" and "Results").
 *
 * The toy: a store without aerodynamics falls past the bottom edge of a wall of the helicopter,
 * on its right. Nothing turns it and the helicopter flies straight and unaccelerated, so the
 * store's path relative to the helicopter is a straight line (a constant acceleration from
 * rest: gravity, tilted by the trim's attitude towards the wall), and the closest pass is that
 * line's distance from the wall's edge. Moving the store mesh's origin by dy across the line
 * (clearance.store.origin, which changes neither the trim nor the flight) moves the line, so
 * d_pass = d0 - c dy exactly, c the cosine of the line's tilt; with dy ~ N(0, sigma) the
 * probability of a collision is Phi(-d0 / (c sigma)). (The mount's position would not do: the
 * carried store's weight moves the helicopter's c.g., so its trimmed roll, and the fall's
 * tilt.) Checked: that line sample by sample, the Clopper-Pearson bounds of the run holding
 * the probability, the bounds' coverage over many seeds, zero-width distributions giving the
 * nominal's verdict (and reusing its results), a sample replayed as a plain override giving
 * its verdict and d_pass bit for bit, and the outputs byte-identical on 1 and 2 threads and
 * after a run interrupted between its phases. */
#define _POSIX_C_SOURCE 200809L
#include "jt_test.h"

#include "jettison/envelope.h"
#include "jettison/gltf.h"
#include "jettison/polar.h"
#include "jettison/run.h"
#include "jettison/run_data.h"
#include "jettison/uncertainty.h"
#include "jettison/units.h"

#include "output/env_plot.h"

#include <cairo.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifndef JT_TEST_HAVE_MPI
#define JT_TEST_HAVE_MPI 0
#endif

static char dir[512];
static jt_units *units;

#define D0 0.4    /* m: the store's side to the wall's face at the nominal mount */
#define SIGMA 0.2 /* m: the mount's lateral scatter; P = Phi(-2) */
#define MOUNT_Y 1.6
/* the closest pass is found to this (clearance.distance_tolerance): d_pass is exact to it */
#define DIST_TOL_TEXT "0.01 mm"
#define DIST_TOL 1e-5

/* An axis-aligned box as ASCII STL (12 triangles, outward normals). */
static void write_box(const char *name, const double lo[3], const double hi[3])
{
    static const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                    {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    char path[1024], text[8192];
    size_t k = (size_t)snprintf(text, sizeof text, "solid %s\n", name);
    double v[8][3];
    for (int c = 0; c < 8; c++) {
        for (int a = 0; a < 3; a++) {
            v[c][a] = (c >> a) & 1 ? hi[a] : lo[a];
        }
    }
    for (int f = 0; f < 6; f++) {
        const int tri[2][3] = {{faces[f][0], faces[f][1], faces[f][2]},
                               {faces[f][0], faces[f][2], faces[f][3]}};
        for (int t = 0; t < 2; t++) {
            k += (size_t)snprintf(text + k, sizeof text - k, " facet normal 0 0 0\n  outer loop\n");
            for (int i = 0; i < 3; i++) {
                const double *p = v[tri[t][i]];
                k += (size_t)snprintf(text + k, sizeof text - k, "   vertex %.9g %.9g %.9g\n",
                                      p[0], p[1], p[2]);
            }
            k += (size_t)snprintf(text + k, sizeof text - k, "  endloop\n endfacet\n");
        }
    }
    snprintf(text + k, sizeof text - k, "endsolid %s\n", name);
    snprintf(path, sizeof path, "%s/%s.stl", dir, name);
    jt_test_write_file(path, text);
}

static int group_setup(void **state)
{
    (void)state;
    jt_test_mkdtemp(dir, sizeof dir);
    const double zero[6] = {0};
    jt_polar *p = jt_test_constant_polar(JT_KIND_AERO, zero, 0.2, 2.5);
    char path[1024];
    jt_error err = {0};
    snprintf(path, sizeof path, "%s/zero.h5", dir);
    assert_int_equal(jt_polar_save(p, path, &err), JT_OK);
    jt_polar_destroy(p);
    /* the store: 1 m x 0.3 m x 0.3 m about its c.g.; the wall's face D0 beyond its right side,
       from 1 m above the store to 3 m below it (helicopter axes: z down) */
    write_box("store", (const double[3]){-0.5, -0.15, -0.15}, (const double[3]){0.5, 0.15, 0.15});
    const double face = MOUNT_Y + 0.15 + D0;
    write_box("wall", (const double[3]){-3, face, 0.2}, (const double[3]){3, face + 0.1, 4.2});
    assert_int_equal(jt_units_create(&units, &err), JT_OK);
    return 0;
}

static int group_teardown(void **state)
{
    (void)state;
    jt_units_destroy(units);
    jt_test_rmtree(dir);
    return 0;
}

/* The toy's case with the mount's lateral position and the store mesh's origin as given, and
 * the extra sections. */
static const char *write_case(const char *name, const char *mount_y, const char *origin_y,
                              const char *extra)
{
    static char path[4][1024];
    static int slot;
    char *p = path[slot++ % 4], text[4096];
    snprintf(text, sizeof text,
             "helicopter:\n  data: %s/../data/helicopters/puma.yaml\n"
             "store:\n  mass: 300 kg\n  inertia: {ixx: 9.4, iyy: 161, izz: 161}\n"
             "  polar: zero.h5\n  mount: {position: [500 mm, %s, 1200 mm]}\n"
             "  release: {delay: 0.05 s}\n"
             "simulation: {duration: 2 s, rate: 100 Hz}\n"
             "clearance:\n  helicopter:\n    - {file: wall.stl, name: wall}\n"
             "  store: {file: store.stl, origin: [0 mm, %s, 0 mm]}\n  margin: 0.05 m\n"
             "  distance_tolerance: " DIST_TOL_TEXT "\n"
             "  history: true\n" /* the nominal's, which a sample leaves out: the same d_pass */
             "%s"
             "envelope:\n  series:\n    - name: toy\n      V: [30 m/s]\n      R: [0]\n"
             "      S: [0]\n      T: [ISA]\n      A: [300 m]\n",
             JT_EXAMPLES_DIR, mount_y, origin_y, extra);
    snprintf(p, 1024, "%s/%s.yaml", dir, name);
    jt_test_write_file(p, text);
    return p;
}

static void run_case(const char *path, const char *run, int threads, unsigned phases,
                     jt_run_stats *stats)
{
    jt_envelope_opts eo = {.load_clearance = true};
    jt_envelope *e = NULL;
    jt_run *r = NULL;
    jt_error err = {0};
    char out[1024];
    snprintf(out, sizeof out, "%s/%s", dir, run);
    jt_run_opts o = {.phases = phases, .threads = threads, .batch = 7};
    jt_run_stats s;
    if (jt_envelope_load(path, units, &eo, &e, &err) != JT_OK ||
        jt_run_open(e, out, &r, &err) != JT_OK || jt_run_execute(r, &o, &s, &err) != JT_OK) {
        fail_msg("%s:%d: %s: %s", err.path, err.line, err.field, err.message);
    }
    if (stats != NULL) {
        *stats = s;
    }
    jt_run_close(r);
    jt_envelope_destroy(e);
}

static const unsigned BOTH = JT_PHASE_SIMULATE | JT_PHASE_CLEAR;

/* ---- reading the outputs ------------------------------------------------------------------- */

typedef struct csv {
    int rows, cols;
    char *cell[512][16];
    char *text;
} csv;

static void csv_read(const char *path, csv *c)
{
    *c = (csv){.text = jt_test_read_file(path)};
    assert_non_null(c->text);
    char *line = c->text;
    while (line != NULL && *line != '\0' && c->rows < 512) {
        char *next = strchr(line, '\n');
        if (next != NULL) {
            *next++ = '\0';
        }
        int k = 0;
        for (char *f = line; f != NULL && k < 16; k++) {
            c->cell[c->rows][k] = f;
            f = strchr(f, ',');
            if (f != NULL) {
                *f++ = '\0';
            }
        }
        c->cols = k > c->cols ? k : c->cols;
        c->rows++;
        line = next;
    }
}

static int csv_col(const csv *c, const char *name)
{
    for (int k = 0; k < 16 && c->cell[0][k] != NULL; k++) {
        if (strcmp(c->cell[0][k], name) == 0) {
            return k;
        }
    }
    fail_msg("no column %s", name);
    return -1;
}

/* The summary's one row, column name. */
static double summary_value(const char *run, const char *name)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s/summary-toy.csv", dir, run);
    char *text = jt_test_read_file(path);
    assert_non_null(text);
    char *body = strchr(text, '\n') + 1;
    int col = -1, k = 0;
    for (char *h = text; h < body; k++) {
        size_t n = strcspn(h, ",\n");
        if (strlen(name) == n && strncmp(h, name, n) == 0) {
            col = k;
        }
        h += n + 1;
    }
    assert_true(col >= 0);
    char *f = body;
    for (int i = 0; i < col; i++) {
        f = strchr(f, ',') + 1;
    }
    double v = f[0] == ',' ? NAN : strtod(f, NULL);
    free(text);
    return v;
}

static double nominal_d_pass(const char *run)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, run);
    jt_run_data *d = jt_test_open_run(path, false);
    jt_state_record rec;
    jt_error err = {0};
    assert_int_equal(jt_run_data_state(d, 0, 0, &rec, &err), JT_OK);
    jt_run_data_close(d);
    return rec.d_pass;
}

static double phi(double z) { return 0.5 * erfc(-z / sqrt(2.0)); }

/* ---- the tests ----------------------------------------------------------------------------- */

static const char UQ_ORIGIN[] = "uncertainty:\n  samples: 200\n  seed: 7\n  parameters:\n"
                                "    - {key: \"clearance.store.origin[1]\", distribution: normal,"
                                " sigma: 200 mm}\n";

static void test_linear_gaussian_toy(void **state)
{
    (void)state;
    run_case(write_case("nominal", "1600 mm", "0 mm", ""), "nominal", 2, BOTH, NULL);
    const double d0 = nominal_d_pass("nominal");
    printf("nominal d_pass %.9f m (the wall's face %.3f m from the store's side)\n", d0, D0);
    assert_true(d0 > 0.1 && d0 < D0); /* the fall tilts towards the wall */
    jt_run_stats s;
    run_case(write_case("toy", "1600 mm", "0 mm", UQ_ORIGIN), "toy", 2, BOTH, &s);
    assert_int_equal(s.trims, 1); /* the mesh's origin is no trim input: one trim, shared */
    char path[1024];
    snprintf(path, sizeof path, "%s/toy/uncertainty/toy-state-0.csv", dir);
    csv c;
    csv_read(path, &c);
    assert_int_equal(c.rows, 201);
    int cy = csv_col(&c, "clearance.store.origin[1]"), cr = csv_col(&c, "result"),
        cd = csv_col(&c, "d_pass_m");
    /* the line d_pass = d0 - c dy through the nominal, c by least squares */
    double sxy = 0, sxx = 0, dy[200], d[200];
    bool hit[200];
    int k = 0;
    for (int j = 1; j <= 200; j++) {
        dy[j - 1] = strtod(c.cell[j][cy], NULL);
        hit[j - 1] = strcmp(c.cell[j][cr], "collision") == 0;
        d[j - 1] = hit[j - 1] ? NAN : strtod(c.cell[j][cd], NULL);
        k += hit[j - 1];
        if (!hit[j - 1]) {
            sxy += dy[j - 1] * (d0 - d[j - 1]);
            sxx += dy[j - 1] * dy[j - 1];
        }
    }
    double slope = sxy / sxx, worst_line = 0;
    for (int j = 0; j < 200; j++) {
        if (!hit[j]) {
            worst_line = fmax(worst_line, fabs(d[j] - (d0 - slope * dy[j])));
        } else { /* a collision exactly where the line reaches the edge */
            assert_true(d0 - slope * dy[j] < DIST_TOL);
        }
    }
    double p = phi(-d0 / (slope * SIGMA)), lo = summary_value("toy", "p_collision_low"),
           hi = summary_value("toy", "p_collision_high");
    printf("%d of 200 collide; bounds [%.5f, %.5f] (95 %% one-sided each); "
           "Phi(-d0/(c sigma)) = %.5f, c = %.6f; d_pass off the line by %.2e m at most\n", k,
           lo, hi, p, slope, worst_line);
    assert_true(slope > 0.99 && slope <= 1);
    assert_true(worst_line <= DIST_TOL);
    assert_close(summary_value("toy", "p_collision"), k / 200.0, 1e-9);
    double l2, h2;
    jt_error err = {0};
    assert_int_equal(jt_uq_clopper_pearson(k, 200, 0.95, &l2, &h2, &err), JT_OK);
    assert_close(lo, l2, 1e-8);
    assert_close(hi, h2, 1e-8);
    assert_true(lo <= p && p <= hi);
    free(c.text);
}

/* The bounds' coverage over 400 seeds, for the same linear d_pass (its linearity is the toy's
 * check above): the share of seeds whose bounds hold Phi(-d0/sigma) should be at least the
 * nominal 90 % of the two one-sided 95 % bounds together. A Latin hypercube stratifies the one
 * parameter, so the count of collisions scatters less than a binomial's and the coverage is
 * higher than nominal: the bounds are conservative for it. */
static void test_bounds_coverage(void **state)
{
    (void)state;
    const double d0 = 0.27, p = phi(-d0 / SIGMA); /* about the toy's */
    int covered = 0, seeds = 400;
    for (int seed = 1; seed <= seeds; seed++) {
        char text[512];
        snprintf(text, sizeof text, "uncertainty:\n  samples: 200\n  seed: %d\n  parameters:\n"
                 "    - {key: y, distribution: normal, sigma: 0.2}\ny: 0\n", seed);
        jt_cfg *cfg = NULL;
        jt_uq_spec *s = NULL;
        jt_error err = {0};
        assert_int_equal(jt_cfg_parse(text, strlen(text), "coverage", &cfg, &err), JT_OK);
        assert_int_equal(jt_uq_parse(jt_cfg_get(jt_cfg_root(cfg), "uncertainty"),
                                     jt_cfg_root(cfg), units, &s, &err),
                         JT_OK);
        int k = 0;
        for (int j = 0; j < 200; j++) {
            double dy;
            assert_int_equal(jt_uq_sample(s, j, &dy, &err), JT_OK);
            k += d0 - dy < 0;
        }
        double lo, hi;
        assert_int_equal(jt_uq_clopper_pearson(k, 200, 0.95, &lo, &hi, &err), JT_OK);
        covered += lo <= p && p <= hi;
        jt_uq_destroy(s);
        jt_cfg_destroy(cfg);
    }
    printf("coverage of P = %.5f over %d seeds: %.1f %%\n", p, seeds, 100.0 * covered / seeds);
    assert_true(covered >= 0.9 * seeds);
}

/* sigma 0: every sample is the nominal case, keyed alike: its results are the nominal's,
 * flown once. */
static void test_zero_width(void **state)
{
    (void)state;
    const char *zero = "uncertainty:\n  samples: 20\n  parameters:\n"
                       "    - {key: \"store.mount.position[1]\", distribution: normal,"
                       " sigma: 0 mm}\n    - {key: store.mass, distribution: normal, sigma: 0 %}\n";
    jt_run_stats s;
    run_case(write_case("zero", "1600 mm", "0 mm", zero), "zero", 2, BOTH, &s);
    assert_int_equal(s.simulated, 1);
    assert_int_equal(s.cleared, 1);
    char path[1024];
    snprintf(path, sizeof path, "%s/zero/uncertainty/toy-state-0.csv", dir);
    csv c;
    csv_read(path, &c);
    double d0 = nominal_d_pass("zero");
    for (int j = 1; j <= 20; j++) {
        assert_string_equal(c.cell[j][csv_col(&c, "result")], "clear");
        assert_true(strtod(c.cell[j][csv_col(&c, "d_pass_m")], NULL) == d0);
    }
    assert_true(summary_value("zero", "p_collision") == 0);
    assert_true(summary_value("zero", "d_pass_q05_m") == summary_value("zero", "d_pass_q95_m"));
    free(c.text);
}

/* A sample's flight is stored as its figures only and flown again when asked for: bit for
 * bit the replayed case's stored flight. */
static void same_flight(const char *run, int sample, const char *replay)
{
    char a[1024], b[1024];
    snprintf(a, sizeof a, "%s/%s", dir, run);
    snprintf(b, sizeof b, "%s/%s", dir, replay);
    jt_run_data *da = jt_test_open_run(a, true), *db = jt_test_open_run(b, true);
    jt_run_traj ta, tb;
    jt_error err = {0};
    assert_int_equal(jt_run_data_sample_trajectory(da, 0, 0, sample, &ta, &err), JT_OK);
    assert_int_equal(jt_run_data_trajectory(db, 0, 0, &tb, &err), JT_OK);
    assert_int_equal(ta.n, tb.n);
    assert_memory_equal(ta.rel.samples, tb.rel.samples, sizeof *ta.rel.samples * (size_t)ta.n);
    assert_memory_equal(ta.store_pos_ned, tb.store_pos_ned, sizeof *ta.store_pos_ned * (size_t)ta.n);
    jt_run_traj_free(&ta);
    jt_run_traj_free(&tb);
    jt_run_data_close(da);
    jt_run_data_close(db);
}

/* key: the sampled key beside the release delay (its samples file's column), given in mm; a
 * trim input (the mount's position: each sample trims itself) or not (the mesh's origin:
 * every sample flies from the nominal's trim). trims: how many phase A made. */
static void replay_key(const char *name, const char *key, bool mount, long trims)
{
    char uq[512];
    snprintf(uq, sizeof uq, "uncertainty:\n  samples: 6\n  seed: 3\n  parameters:\n"
             "    - {key: \"%s\", distribution: normal, sigma: 200 mm}\n"
             "    - {key: store.release.delay, distribution: uniform, from: 0.01 s,"
             " to: 0.2 s}\n", key);
    jt_run_stats s;
    run_case(write_case(name, "1600 mm", "0 mm", uq), name, 2, BOTH, &s);
    printf("%s: %ld trims for 7 flights\n", key, s.trims);
    assert_int_equal(s.trims, trims);
    char path[1024];
    snprintf(path, sizeof path, "%s/%s/uncertainty/toy-state-0.csv", dir, name);
    csv c;
    csv_read(path, &c);
    for (int j = 1; j <= 6; j += 2) {
        char y[64], run[64];
        snprintf(y, sizeof y, "%s m", c.cell[j][csv_col(&c, key)]);
        snprintf(run, sizeof run, "%s-%d", name, j - 1);
        const char *p = write_case(run, mount ? y : "1600 mm", mount ? "0 mm" : y, "");
        /* the delay: the case's is replaced by the row's */
        char *text = jt_test_read_file(p);
        char delay[96];
        snprintf(delay, sizeof delay, "release: {delay: %s s}",
                 c.cell[j][csv_col(&c, "store.release.delay")]);
        char *replaced = jt_test_replace_all(text, "release: {delay: 0.05 s}", delay);
        jt_test_write_file(p, replaced);
        free(text);
        free(replaced);
        run_case(p, run, 1, BOTH, NULL);
        double d = nominal_d_pass(run);
        same_flight(name, j - 1, run);
        const char *want = c.cell[j][csv_col(&c, "d_pass_m")];
        printf("sample %d: d_pass %s m, replayed %.17g m\n", j - 1, want, d);
        assert_true(want[0] == '\0' ? isnan(d) : d == strtod(want, NULL));
        snprintf(path, sizeof path, "%s/%s/summary-toy.csv", dir, run);
        char *sum = jt_test_read_file(path);
        char verdict[40];
        snprintf(verdict, sizeof verdict, ",%s,", c.cell[j][csv_col(&c, "result")]);
        assert_non_null(strstr(sum, verdict));
        free(sum);
    }
    free(c.text);
}

/* A sample's row put back into the case as plain values (SI, as the file gives them) flies and
 * checks the same: the same verdict and d_pass to the bit, and the same flight, whether the
 * sample trimmed itself or flew from the state's shared trim. The key is given in mm, so the
 * row's metres are a conversion the replay must reproduce exactly. */
static void test_replay(void **state)
{
    (void)state;
    replay_key("replay-mount", "store.mount.position[1]", true, 7);
    replay_key("replay-origin", "clearance.store.origin[1]", false, 1);
}

static void assert_same_file(const char *a, const char *b, const char *name)
{
    char pa[1024], pb[1024];
    snprintf(pa, sizeof pa, "%s/%s/%s", dir, a, name);
    snprintf(pb, sizeof pb, "%s/%s/%s", dir, b, name);
    size_t na = 0, nb = 0;
    unsigned char *x = jt_test_read_bytes(pa, &na), *y = jt_test_read_bytes(pb, &nb);
    assert_non_null(x);
    assert_non_null(y);
    assert_int_equal(na, nb);
    assert_memory_equal(x, y, na);
    free(x);
    free(y);
}

/* The same case across 2 MPI ranks (jettison run under mpirun), when Open MPI is here. */
static void run_mpi(const char *case_path, const char *run)
{
    if (access("/usr/bin/mpirun", X_OK) != 0 || !JT_TEST_HAVE_MPI) {
        printf("MPI: not here (no /usr/bin/mpirun, or libjettison without MPI): not run\n");
        return;
    }
    char out[1024];
    snprintf(out, sizeof out, "%s/%s", dir, run);
#if defined(__SANITIZE_ADDRESS__)
    setenv("ASAN_OPTIONS", "detect_leaks=0", 1); /* Open MPI's own initialisation leaks */
#endif
    const char *const argv[] = {"/usr/bin/mpirun", "--oversubscribe", "--allow-run-as-root",
                                "-n", "2", JT_CLI_PATH, "run", case_path, "-o", out, "-q",
                                NULL};
    char *o = NULL, *e = NULL;
    int code = jt_test_run(argv, &o, &e);
    if (code != 0) {
        fail_msg("mpirun -n 2 jettison run: exit %d: %s", code, e != NULL ? e : "");
    }
    free(o);
    free(e);
}

/* 1 and 2 threads, 2 MPI ranks, and a run stopped after its flights and resumed, write the
 * same bytes. */
static void test_deterministic(void **state)
{
    (void)state;
    const char *uq = "uncertainty:\n  samples: 24\n  seed: 11\n  parameters:\n"
                     "    - {key: \"clearance.store.origin[1]\", distribution: normal,"
                     " sigma: 200 mm}\n"
                     "    - {key: store.mass, distribution: normal, sigma: 5 %}\n";
    const char *p = write_case("det", "1600 mm", "0 mm", uq);
    run_case(p, "det-1", 1, BOTH, NULL);
    run_case(p, "det-2", 2, BOTH, NULL);
    run_case(p, "det-resumed", 2, JT_PHASE_SIMULATE, NULL);
    jt_run_stats s;
    run_case(p, "det-resumed", 2, BOTH, &s);
    assert_int_equal(s.simulated, 0);
    assert_int_equal(s.skipped_simulate, 25);
    run_mpi(p, "det-mpi");
    char mpi_summary[1024];
    snprintf(mpi_summary, sizeof mpi_summary, "%s/det-mpi/summary-toy.csv", dir);
    bool mpi = access(mpi_summary, F_OK) == 0;
    const char *files[] = {"summary-toy.csv", "uncertainty/toy-state-0.csv",
                           "uncertainty/sensitivity-toy.csv"};
    for (int k = 0; k < 3; k++) {
        assert_same_file("det-1", "det-2", files[k]);
        assert_same_file("det-1", "det-resumed", files[k]);
        if (mpi) {
            assert_same_file("det-1", "det-mpi", files[k]);
        }
    }
    /* the mesh's offset moves d_pass one for one; the mass a little (through the trim) */
    char path[1024];
    snprintf(path, sizeof path, "%s/det-1/uncertainty/sensitivity-toy.csv", dir);
    char *text = jt_test_read_file(path);
    printf("%s", text);
    const char *first = strstr(text, "\n1,clearance.store.origin[1],");
    assert_non_null(first);
    assert_true(strtod(first + strlen("\n1,clearance.store.origin[1],"), NULL) < -0.99);
    free(text);
}

/* The fill of the probability map's cell of state 0, read back from the drawn map. */
static jt_plot_rgb p_map_fill(const jt_run_data *d, double *p_high)
{
    jt_plot_vr_maps maps;
    jt_error err = {0};
    assert_int_equal(jt_plot_vr_maps_build(d, 0, &maps, &err), JT_OK);
    jt_plot_vr_map *m = &maps.maps[0];
    m->probability = true;
    m->samples = 30;
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 960, 540);
    cairo_t *cr = cairo_create(s);
    jt_plot_vr_draw(cr, m, 960, 540);
    cairo_destroy(cr);
    cairo_surface_flush(s);
    jt_plot_frame f = jt_plot_vr_frame(m, 960, 540);
    jt_plot_frame c = jt_plot_vr_cell(m, &f, 0);
    int x = c.x0 + jt_plot_vr_ring(&c) + 2, y = c.y0 + c.h / 2;
    const unsigned char *px = cairo_image_surface_get_data(s) +
                              (size_t)y * (size_t)cairo_image_surface_get_stride(s) + 4 * (size_t)x;
    uint32_t v = *(const uint32_t *)(const void *)px;
    jt_plot_rgb got = {((v >> 16) & 255) / 255.0, ((v >> 8) & 255) / 255.0, (v & 255) / 255.0};
    *p_high = m->cells[0].p_high;
    cairo_surface_destroy(s);
    jt_plot_vr_maps_free(&maps);
    return got;
}

/* What the readers of a run give of its samples: the state's figures as the summary's, a
 * sample's record as its row of the samples file, the worst sample as a 3D view, and the
 * probability map's fill by the upper bound. */
static void test_readers(void **state)
{
    (void)state;
    char path[1024];
    const char *uq = "uncertainty:\n  samples: 30\n  seed: 5\n  sensitivity: states\n"
                     "  parameters:\n"
                     "    - {key: \"clearance.store.origin[1]\", distribution: normal,"
                     " sigma: 300 mm}\n";
    run_case(write_case("readers", "1600 mm", "0 mm", uq), "readers", 2, BOTH, NULL);
    /* one state: its own ranking is the envelope's */
    char *own = NULL, *all = NULL;
    snprintf(path, sizeof path, "%s/readers/uncertainty/toy-state-0-sensitivity.csv", dir);
    own = jt_test_read_file(path);
    snprintf(path, sizeof path, "%s/readers/uncertainty/sensitivity-toy.csv", dir);
    all = jt_test_read_file(path);
    assert_non_null(own);
    assert_non_null(all);
    const char *rho = strstr(own, "clearance.store.origin[1],") + 26;
    assert_true(strtod(rho, NULL) < -0.99);
    char mean[64];
    snprintf(mean, sizeof mean, ",%.*s,", (int)strcspn(rho, ","), rho);
    assert_non_null(strstr(all, mean));
    free(own);
    free(all);
    snprintf(path, sizeof path, "%s/readers", dir);
    jt_run_data *d = jt_test_open_run(path, true);
    jt_state_uq q;
    jt_error err = {0};
    assert_int_equal(jt_run_data_state_uq(d, 0, 0, &q, &err), JT_OK);
    assert_int_equal(q.samples, 30);
    assert_close(q.p_collision[2], summary_value("readers", "p_collision_high"), 1e-8);
    assert_int_equal(q.worst, (int)summary_value("readers", "worst_sample"));
    printf("%d samples: p_collision %.4f [%.4f, %.4f], worst sample %d\n", q.samples,
           q.p_collision[0], q.p_collision[1], q.p_collision[2], q.worst);
    snprintf(path, sizeof path, "%s/readers/uncertainty/toy-state-0.csv", dir);
    csv c;
    csv_read(path, &c);
    jt_state_record rec;
    for (int j = 0; j < 30; j += 7) {
        assert_int_equal(jt_run_data_sample_state(d, 0, 0, j, &rec, &err), JT_OK);
        assert_string_equal(jt_verdict_name(rec.verdict), c.cell[j + 1][csv_col(&c, "result")]);
        const char *want = c.cell[j + 1][csv_col(&c, "min_distance_m")];
        assert_true(want[0] == '\0' ? isnan(rec.min_distance)
                                     : rec.min_distance == strtod(want, NULL));
    }
    free(c.text);
    assert_int_equal(jt_run_data_sample_state(d, 0, 0, 30, &rec, &err), JT_ERR_USAGE);
    /* the worst sample as a 3D view: its own trajectory, its own closest pass */
    jt_gltf_opts o = jt_gltf_opts_default();
    o.sample = q.worst;
    jt_gltf_info info;
    snprintf(path, sizeof path, "%s/worst.glb", dir);
    assert_int_equal(jt_view_gltf(d, 0, 0, path, &o, &info, &err), JT_OK);
    assert_int_equal(jt_run_data_sample_state(d, 0, 0, q.worst, &rec, &err), JT_OK);
    assert_true(info.samples > 10);
    assert_true(info.contact == isfinite(rec.t_contact));
    double p_high;
    jt_plot_rgb got = p_map_fill(d, &p_high);
    jt_plot_rgb want = jt_plot_distance_colour(1.0 - jt_plot_probability_t(p_high));
    assert_true(p_high == q.p_collision[2]);
    assert_true(fabs(got.r - want.r) + fabs(got.g - want.g) + fabs(got.b - want.b) < 0.02);
    jt_run_data_close(d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_linear_gaussian_toy), cmocka_unit_test(test_bounds_coverage),
        cmocka_unit_test(test_zero_width), cmocka_unit_test(test_replay),
        cmocka_unit_test(test_deterministic), cmocka_unit_test(test_readers),
    };
    return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
