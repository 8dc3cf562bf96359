/* jettison drop: trim at one flight state, release the store, fly it; print or write the
 * trajectory. */
#include "cli.h"

#include "jettison/drop.h"
#include "jettison/units.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const char drop_help[] =
    "Usage: jettison drop CASE.yaml --V SPEED [--R RATE] [--S ANGLE] [--T TEMP] [--A ALT]\n"
    "                     [-o TRAJ.csv|TRAJ.h5]\n"
    "\n"
    "Trims the case's helicopter at the flight state, releases the store from its mount and\n"
    "flies it in six degrees of freedom through the rotor downwash and the fuselage's\n"
    "difference vector (docs/flight-mechanics.md). Prints a summary; -o writes the\n"
    "trajectory as CSV, or as HDF5 when the name ends in .h5.\n"
    "\n"
    "  --V  horizontal airspeed        (e.g. 80kt, 41 m/s; a bare number is kt)\n"
    "  --R  rate of descent, + down    (e.g. 500ft/min; bare: ft/min; default 0)\n"
    "  --S  sideslip, + wind from the right (e.g. 5deg; bare: deg; default 0)\n"
    "  --T  temperature: ISA, ISA+15, 288.15 K, 15 degC (bare: degC; default ISA)\n"
    "  --A  geopotential altitude      (e.g. 5000ft; bare: ft; default 0)\n";

typedef struct drop_args {
    const char *path, *output;
    cli_flight flight;
} drop_args;

static int parse_args(int argc, char **argv, drop_args *c)
{
    cli_args a = {.argc = argc, .i = 1, .argv = argv, .command = "drop"};
    const char *arg;
    *c = (drop_args){.flight = cli_flight_defaults()};
    while (cli_next(&a, &arg)) {
        if (cli_is_help(arg)) {
            fputs(drop_help, stdout);
            return -1;
        }
        int r = cli_flight_option(&a, arg, &c->flight);
        if (r == 0) {
            r = cli_option(&a, arg, "-o", &c->output);
        }
        if (r == -1) {
            return cli_usage_error("drop", "option %s needs a value", arg);
        }
        if (r == 0 && cli_positional(&a, arg, &c->path) != EXIT_OK) {
            return EXIT_USAGE;
        }
    }
    if (c->path == NULL || c->flight.v == NULL) {
        return cli_usage_error("drop", "expected CASE.yaml and --V SPEED");
    }
    return EXIT_OK;
}

static void print_coverage(const jt_drop_coverage *cov)
{
    if (cov->gap_deg >= 0) {
        printf("inflow met after the release: at most %.1f deg from a CFD sample of the store's "
               "polar (alpha %.1f, beta %.1f deg at t = %.3g s; nearest '%s')\n",
               cov->gap_deg, cov->alpha_deg, cov->beta_deg, cov->t, cov->nearest);
    } else {
        printf("inflow met after the release: none above the store's min_airspeed\n");
    }
    if (cov->has_dv && cov->dv_gap_deg >= 0) {
        printf("helicopter's inflow at the mount: alpha %.1f, beta %.1f deg, %.1f deg from a CFD "
               "sample of the difference-vector polar (nearest '%s')\n",
               cov->dv_alpha_deg, cov->dv_beta_deg, cov->dv_gap_deg, cov->dv_nearest);
    }
}

static void print_summary(const drop_args *c, const jt_drop_result *r)
{
    const double deg = 180.0 / 3.14159265358979323846;
    const jt_traj_sample *last = &r->store.samples[r->store.n - 1];
    printf("%s: trim pitch %.2f deg, roll %.2f deg, collective %.2f deg, v_i %.2f m/s, "
           "chi %.1f deg\n",
           c->path, r->trim.x.theta * deg, r->trim.x.phi * deg, r->trim.x.theta0 * deg,
           r->trim.v_i, r->trim.chi * deg);
    jt_vec3 rel = jt_vec3_sub(last->pos_ned, jt_vec3_scale(r->heli_vel_ned, last->t));
    printf("store after %.2f s: %.2f m below, %.2f m behind, %.2f m beside the helicopter's "
           "c.g. (NED); %ld steps, %ld rejected, %ld evaluations\n",
           last->t, rel.z, -rel.x, rel.y, r->store.steps, r->store.rejected, r->store.evals);
}

int cmd_drop(int argc, char **argv)
{
    drop_args c;
    int rc = parse_args(argc, argv, &c);
    if (rc != EXIT_OK) {
        return rc < 0 ? EXIT_OK : rc;
    }
    jt_error err = {0};
    jt_units *u = NULL;
    jt_drop_case *dc = NULL;
    jt_drop_result r = {0};
    jt_trim_query q = {0};
    jt_status st = jt_units_create(&u, &err);
    st = st == JT_OK ? cli_flight_state(u, &c.flight, &q, &err) : st;
    st = st == JT_OK ? jt_drop_case_load(c.path, u, &dc, &err) : st;
    if (st == JT_OK) {
        cli_warn_outside(c.path);
    }
    st = st == JT_OK ? jt_drop_run(dc, &q, &r, &err) : st;
    if (st == JT_OK && c.output != NULL) {
        size_t n = strlen(c.output);
        bool h5 = n > 3 && strcmp(c.output + n - 3, ".h5") == 0;
        st = h5 ? jt_drop_write_h5(dc, &r, c.output, &err)
                : jt_drop_write_csv(dc, &r, c.output, &err);
    }
    if (st == JT_OK) {
        jt_drop_coverage cov;
        jt_drop_coverage_check(dc, &r, &cov);
        jt_sink sink = cli_warning_sink();
        jt_drop_coverage_warn(dc, &cov, "", &sink);
        print_summary(&c, &r);
        print_coverage(&cov);
    }
    jt_drop_result_free(&r);
    jt_drop_case_destroy(dc);
    jt_units_destroy(u);
    return st == JT_OK ? EXIT_OK : cli_report(&err);
}
