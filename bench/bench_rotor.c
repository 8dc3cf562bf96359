/* Benchmark of one evaluation of the helicopter's loads (jt_heli_loads: the blade-element main
 * rotor with its flapping and inflow solved, the tail rotor, fuselage and surfaces), the unit of
 * cost of the trim's Newton steps and of every step of the 6DoF helicopter after a release, and
 * of one trim. Puma and Bo105 data sets at 0, 80 and 140 kt, sea level, with body rates (as the
 * 6DoF flight sees them). Prints machine, compiler, build type, the median and minimum of RUNS
 * runs of BATCH evaluations each. A program, not a test: nothing here asserts. */
#define _DEFAULT_SOURCE /* clock_gettime, mkdtemp (bench_common.h) */
#include "bench_common.h"
#include "jettison/helicopter.h"
#include "jettison/units.h"

enum { RUNS = 31, BATCH = 2000 };

static jt_heli load(const char *name)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/data/helicopters/%s.yaml", JT_SOURCE_DIR, name);
    jt_units *u = NULL;
    jt_error err = {0};
    jt_heli h;
    if (jt_units_create(&u, &err) != JT_OK || jt_heli_load(path, u, &h, &err) != JT_OK) {
        char b[1024];
        fprintf(stderr, "bench_rotor: %s\n", jt_error_format(&err, b, sizeof b));
        exit(1);
    }
    jt_units_destroy(u);
    return h;
}

static void bench_state(const jt_heli *h, double kt)
{
    jt_flight f = {.V = kt * 1852.0 / 3600, .R = 0, .S = 0, .density = 1.225};
    jt_trim t;
    jt_error err = {0};
    double times[RUNS], trims[RUNS], sink = 0;
    for (int run = 0; run < RUNS; run++) {
        double t0 = bench_now();
        if (jt_trim_solve(h, &f, NULL, &t, &err) != JT_OK) {
            fprintf(stderr, "bench_rotor: %s\n", err.message);
            exit(1);
        }
        double t1 = bench_now();
        for (int i = 0; i < BATCH; i++) {
            jt_vec3 force, moment, omega = {0.05 * (i % 3), -0.03, 0.02};
            jt_heli_loads(h, &t.x, t.v_heli, omega, 1.225, &force, &moment);
            sink += force.z;
        }
        times[run] = (bench_now() - t1) / BATCH;
        trims[run] = t1 - t0;
    }
    double med, min, tmed, tmin;
    bench_stats(times, RUNS, &med, &min);
    bench_stats(trims, RUNS, &tmed, &tmin);
    printf("%-6s %3.0f kt  loads %7.2f us (min %7.2f)   trim %7.3f ms (min %7.3f)%s\n", h->name, kt,
           1e6 * med, 1e6 * min, 1e3 * tmed, 1e3 * tmin, sink == 0 ? " (no load?)" : "");
}

int main(void)
{
    bench_print_machine();
    printf("jt_heli_loads at the trim with body rates, sea level; %d runs of %d (median, min)\n",
           RUNS, BATCH);
    const char *names[] = {"puma", "bo105"};
    for (int k = 0; k < 2; k++) {
        jt_heli h = load(names[k]);
        for (int v = 0; v <= 140; v += 70) {
            bench_state(&h, v == 70 ? 80 : v);
        }
    }
    return 0;
}
