/* Benchmark of one flight state's drop (step 2): the Puma trimmed at 80 kt, 500 ft/min down,
 * releasing the example fuel tank (its kriging polar built from examples/tank) through the
 * rotor downwash; a 3 s trajectory sampled at 100 Hz. Times the trim alone, and trim + flight,
 * with DOPRI5 (rtol = atol = 1e-8), with RK4 at 1 ms, and with the helicopter flown in 6DoF
 * after the release, median and minimum of N runs, with the store integrator's work counters;
 * and the fuselage's gust by the panel method along the flight (difference_vector.field:
 * panel, the example's fuselage at resolution 0.15, ~3.7k panels): the case's build (panels and
 * lattice), one W directly and from the lattice, and the drops. A program, not a test: nothing
 * here asserts. */
#define _DEFAULT_SOURCE /* sysconf, uname, mkdtemp */
#include "bench_common.h"
#include "jettison/drop.h"
#include "jettison/example.h"
#include "jettison/panel.h"
#include "jettison/polar_job.h"
#include "jettison/units.h"

#include <string.h>

enum { RUNS = 15 };

static void fail(const jt_error *err)
{
    char buf[1024];
    fprintf(stderr, "bench_drop: %s\n", jt_error_format(err, buf, sizeof buf));
    exit(1);
}

/* The tank polar and a case file in a temporary folder. */
static void prepare(char *dir, size_t size, const jt_units *u, int *n_samples)
{
    bench_mkdtemp(dir, size);
    jt_error err = {0};
    jt_polar_job *job = NULL;
    jt_polar *p = NULL;
    char path[1024];
    snprintf(path, sizeof path, "%s/examples/tank/polar.yaml", JT_SOURCE_DIR);
    if (jt_polar_job_load(path, NULL, u, &job, &err) != JT_OK ||
        jt_polar_job_build(job, NULL, &p, &err) != JT_OK) {
        fail(&err);
    }
    snprintf(path, sizeof path, "%s/tank.h5", dir);
    if (jt_polar_save(p, path, &err) != JT_OK) {
        fail(&err);
    }
    *n_samples = jt_polar_get_info(p).n_samples;
    jt_polar_destroy(p);
    jt_polar_job_destroy(job);
}

/* The case file in dir, with the given simulation section and extra store keys. */
static void write_case(const char *dir, const char *simulation, const char *store_extra)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/case.yaml", dir);
    FILE *fp = fopen(path, "w");
    if (fp == NULL) {
        exit(1);
    }
    fprintf(fp, "helicopter: {data: %s/data/helicopters/puma.yaml}\n"
                "store:\n  mass: 300 kg\n  inertia: {ixx: 9.4, iyy: 161, izz: 161}\n"
                "  polar: tank.h5\n  damping: {clp: -0.5, cmq: -30, cnr: -30}\n"
                "  mount: {position: [0.5, 1.6, 1.2]}\n  release:\n    delay: 0.05 s\n"
                "    ejectors:\n"
                "      - {point: [0.4, 0, -0.25], axis: [0, 0, 1], force: 10 kN, "
                "stroke: 0.1}\n"
                "      - {point: [-0.4, 0, -0.25], axis: [0, 0, 1], force: 10 kN, "
                "stroke: 0.1}\n%s"
                "simulation: %s\n",
            JT_SOURCE_DIR, store_extra, simulation);
    fclose(fp);
}

/* The tank's profile for the strip correction: 2.5 m x 0.5 m, its c.g. 1.2 m behind the nose,
 * ogive ends of 0.5 m drawn as two cones each */
static const char strips[] = "  strips:\n    x: [-1.3, -1.05, -0.8, 0.7, 0.95, 1.2]\n"
                             "    radius: [0, 0.1875, 0.25, 0.25, 0.1875, 0]\n";

static jt_drop_case *load_case_with(const char *dir, const char *simulation,
                                    const char *store_extra, const jt_units *u)
{
    write_case(dir, simulation, store_extra);
    char path[1024];
    snprintf(path, sizeof path, "%s/case.yaml", dir);
    jt_drop_case *c = NULL;
    jt_error err = {0};
    if (jt_drop_case_load(path, u, &c, &err) != JT_OK) {
        fail(&err);
    }
    return c;
}

static jt_drop_case *load_case(const char *dir, const char *simulation, const jt_units *u)
{
    return load_case_with(dir, simulation, "", u);
}

/* `bench_drop TEXT` runs only the flights whose label contains TEXT (to profile one) */
static const char *only;

/* A flight over the whole duration (v NULL), or until the store has left the danger volume v,
 * as a run flies it. */
static void run(const char *label, const jt_drop_case *c, const jt_trim_query *q,
                const jt_danger_volume *v)
{
    if (only != NULL && strstr(label, only) == NULL) {
        return;
    }
    double t[RUNS], median, min;
    jt_drop_result r;
    jt_error err = {0};
    for (int i = 0; i < RUNS; i++) {
        double t0 = bench_now();
        if (jt_drop_run_until(c, q, v, &r, &err) != JT_OK) {
            fail(&err);
        }
        t[i] = bench_now() - t0;
        if (i < RUNS - 1) {
            jt_drop_result_free(&r);
        }
    }
    bench_stats(t, RUNS, &median, &min);
    printf("%-34s %8.3f ms (min %8.3f)  %ld steps, %ld rejected, %ld force evaluations, %d "
           "samples\n",
           label, 1e3 * median, 1e3 * min, r.store.steps, r.store.rejected, r.store.evals,
           r.store.n);
    jt_drop_result_free(&r);
}

static void run_trim(const jt_drop_case *c, const jt_units *u, const jt_trim_query *q)
{
    (void)c;
    jt_heli_case h;
    jt_error err = {0};
    char path[1024];
    snprintf(path, sizeof path, "%s/data/helicopters/puma.yaml", JT_SOURCE_DIR);
    if (jt_heli_case_load(path, u, &h, &err) != JT_OK) {
        fail(&err);
    }
    double t[RUNS], median, min;
    jt_trim tr;
    jt_trim_opts o = jt_trim_opts_default();
    for (int i = 0; i < RUNS; i++) {
        double t0 = bench_now();
        if (jt_heli_case_trim(&h, q, &o, &tr, &err) != JT_OK) {
            fail(&err);
        }
        t[i] = bench_now() - t0;
    }
    bench_stats(t, RUNS, &median, &min);
    printf("%-34s %8.3f ms (min %8.3f)  %d Newton iterations\n", "trim alone", 1e3 * median,
           1e3 * min, tr.iterations);
    jt_heli_case_free(&h);
}

/* The coverage check every flight of an envelope now makes: the inflow at each of the 301
 * samples against every CFD sample of the polar. */
static void run_coverage(const jt_drop_case *c, const jt_trim_query *q, int n_samples)
{
    jt_drop_result r;
    jt_error err = {0};
    if (jt_drop_run(c, q, &r, &err) != JT_OK) {
        fail(&err);
    }
    double t[RUNS], median, min;
    jt_drop_coverage cov;
    for (int i = 0; i < RUNS; i++) {
        double t0 = bench_now();
        jt_drop_coverage_check(c, &r, &cov);
        t[i] = bench_now() - t0;
    }
    bench_stats(t, RUNS, &median, &min);
    printf("%-34s %8.3f ms (min %8.3f)  %d polar samples, largest gap %.1f deg\n",
           "coverage check", 1e3 * median, 1e3 * min,
           n_samples, cov.gap_deg);
    jt_drop_result_free(&r);
}

/* The example's fuselage, coarse as its mount.h5 is built (resolution 0.15), as dir/fuselage.stl;
 * and a direct and a tabulated W at the mount's side (per call, median of RUNS x 1000). */
static void prepare_panel(const char *dir)
{
    jt_example_opts go = jt_example_opts_default();
    go.resolution = 0.15;
    jt_mesh *m = NULL;
    jt_error err = {0};
    char path[1024];
    snprintf(path, sizeof path, "%s/fuselage.stl", dir);
    if (jt_example_helicopter(&go, &m, &err) != JT_OK ||
        jt_example_write_stl(m, 0, path, &err) != JT_OK) {
        fail(&err);
    }
    jt_mesh_destroy(m);
}

static void run_field_points(const jt_drop_case *c, const char *dir)
{
    (void)c;
    jt_mesh *m = NULL;
    jt_panel *p = NULL;
    jt_panel_field *f = NULL;
    jt_error err = {0};
    char path[1024];
    snprintf(path, sizeof path, "%s/fuselage.stl", dir);
    jt_panel_field_opts fo = jt_panel_field_opts_default();
    fo.lo = (jt_vec3){-2.0, 0.1, 0.2}; /* the drop's default box about the mount */
    fo.hi = (jt_vec3){3.0, 3.1, 4.7};
    double t0 = bench_now();
    if (jt_mesh_load(path, NULL, &m, &err) != JT_OK || jt_panel_build(m, NULL, &p, &err) != JT_OK) {
        fail(&err);
    }
    double t1 = bench_now();
    if (jt_panel_field_build(p, &fo, &f, &err) != JT_OK) {
        fail(&err);
    }
    double t2 = bench_now();
    const jt_panel_field_report *r = jt_panel_field_get_report(f);
    printf("%-34s %8.3f s panels (%d), %.3f s lattice (%d x %d x %d, %ld of %ld cells "
           "tabulated)\n", "field: panel, build", t1 - t0, jt_panel_get_report(p)->panels,
           t2 - t1, r->nodes[0], r->nodes[1], r->nodes[2], r->tabulated, r->cells);
    const jt_vec3 far = {0.5, 2.6, 2.2}; /* 1 m outboard of and below the mount */
    double td[RUNS], tl[RUNS], median_d, median_l, min;
    jt_mat3 w;
    for (int i = 0; i < RUNS; i++) {
        double a = bench_now();
        for (int k = 0; k < 20; k++) {
            (void)jt_panel_disturbance(p, far, &w, &err);
        }
        double b = bench_now();
        for (int k = 0; k < 1000; k++) {
            (void)jt_panel_field_at(f, far, &w);
        }
        td[i] = (b - a) / 20;
        tl[i] = (bench_now() - b) / 1000;
    }
    bench_stats(td, RUNS, &median_d, &min);
    bench_stats(tl, RUNS, &median_l, &min);
    printf("%-34s %8.3f us direct, %.3f us from the lattice (tabulated: %s)\n", "  one W",
           1e6 * median_d, 1e6 * median_l, jt_panel_field_tabulated(f, far) ? "yes" : "no");
    jt_panel_field_destroy(f);
    jt_panel_destroy(p);
    jt_mesh_destroy(m);
}

/* The fuselage's field by the panel method (interaction.difference_vector.field: panel). */
static void run_panel(const char *dir, const jt_units *u, const jt_trim_query *q,
                      const jt_danger_volume *puma)
{
    prepare_panel(dir);
    double t0 = bench_now();
    jt_drop_case *c = load_case_with(dir, "{}", "interaction: {difference_vector: {field: panel, mesh: "
                       "fuselage.stl}}\n", u);
    printf("%-34s %8.3f s (the mesh, the panels and the lattice)\n", "field: panel, case load",
           bench_now() - t0);
    run_field_points(c, dir);
    run("trim + drop, field: panel", c, q, NULL);
    run("  ... panel, to the danger volume", c, q, puma);
    jt_drop_case_destroy(c);
    char both[512];
    snprintf(both, sizeof both, "%sinteraction: {difference_vector: {field: panel, mesh: "
             "fuselage.stl}}\n", strips);
    c = load_case_with(dir, "{}", both, u);
    run("trim + drop, panel + strips", c, q, NULL);
    run("  ... panel + strips, to the volume", c, q, puma);
    jt_drop_case_destroy(c);
}

int main(int argc, char **argv)
{
    only = argc > 1 ? argv[1] : NULL;
    bench_print_machine();
    jt_units *u = NULL;
    jt_error err = {0};
    if (jt_units_create(&u, &err) != JT_OK) {
        fail(&err);
    }
    char dir[256], path[512];
    int n_samples = 0;
    prepare(dir, sizeof dir, u, &n_samples);
    jt_trim_query q = {.V = 80 * 0.514444, .R = 500 * 0.00508, .S = 0, .dt = 0, .altitude = 0};
    printf("Puma, 80 kt, 500 ft/min down, ISA, sea level; 3 s at 100 Hz; %d runs each "
           "(median, min)\n", RUNS);
    jt_drop_case *c = load_case(dir, "{}", u);
    run_trim(c, u, &q);
    /* a Puma-size danger volume: its box (m, helicopter axes) grown by 1.5 m */
    const jt_danger_volume puma = {.lo = {-8, -3, -3}, .hi = {8, 3, 2}, .radius = 1.5};
    run("trim + drop, dopri5 1e-8", c, &q, NULL);
    run("  ... to the danger volume", c, &q, &puma);
    run_coverage(c, &q, n_samples);
    jt_drop_case_destroy(c);
    c = load_case_with(dir, "{}", strips, u);
    run("trim + drop, strips", c, &q, NULL);
    jt_drop_case_destroy(c);
    c = load_case(dir, "{integrator: rk4, step: 1 ms}", u);
    run("trim + drop, rk4 1 ms", c, &q, NULL);
    jt_drop_case_destroy(c);
    c = load_case(dir, "{helicopter: 6dof}", u);
    run("trim + 6dof heli + drop", c, &q, NULL);
    run("  ... 6dof, to the danger volume", c, &q, &puma);
    jt_drop_case_destroy(c);
    c = load_case_with(dir, "{helicopter: 6dof}", strips, u);
    run("trim + 6dof + drop, strips", c, &q, NULL);
    run("  ... 6dof, strips, to the volume", c, &q, &puma);
    jt_drop_case_destroy(c);
    if (only == NULL || strstr(only, "panel") != NULL) {
        run_panel(dir, u, &q, &puma);
    }
    jt_units_destroy(u);
    snprintf(path, sizeof path, "%s/fuselage.stl", dir);
    remove(path);
    snprintf(path, sizeof path, "%s/tank.h5", dir);
    remove(path);
    snprintf(path, sizeof path, "%s/case.yaml", dir);
    remove(path);
    rmdir(dir);
    return 0;
}
