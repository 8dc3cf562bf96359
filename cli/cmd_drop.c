/* jettison drop: trim at one flight state, release the store, fly it; print or write the
 * trajectory. */
#include "cli.h"

#include "jettison/clearance.h"
#include "jettison/config.h"
#include "jettison/drop.h"
#include "jettison/mesh.h"
#include "jettison/units.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char drop_help[] =
    "Usage: jettison drop CASE.yaml --V SPEED [--R RATE] [--S ANGLE] [--T TEMP] [--A ALT]\n"
    "                     [--H HEIGHT] [--turn-rate RATE | --bank ANGLE] [--n LOAD]\n"
    "                     [-o TRAJ.csv|TRAJ.h5]\n"
    "\n"
    "Trims the case's helicopter at the flight state, releases the store from its mount and\n"
    "flies it in six degrees of freedom through the rotor downwash and the fuselage's\n"
    "difference vector (docs/flight-mechanics.md). With a clearance: section the flight ends\n"
    "once the store has left the helicopter's danger volume (docs/clearance.md). Prints a\n"
    "summary and the separation; -o writes the trajectory as CSV, or as HDF5 when the name\n"
    "ends in .h5.\n"
    "\n"
    "  --V  horizontal airspeed        (e.g. 80kt, 41 m/s; a bare number is kt)\n"
    "  --R  rate of descent, + down    (e.g. 500ft/min; bare: ft/min; default 0)\n"
    "  --S  sideslip, + wind from the right (e.g. 5deg; bare: deg; default 0)\n"
    "  --T  temperature: ISA, ISA+15, 288.15 K, 15 degC (bare: degC; default ISA)\n"
    "  --A  geopotential altitude      (e.g. 5000ft; bare: ft; default 0)\n"
    "  --H  height of the c.g. above the ground (e.g. 20ft, 6 m; bare: ft; default: no\n"
    "       ground): the main rotor in ground effect, the flight ends when the store\n"
    "       reaches the ground\n"
    "  --turn-rate RATE | --bank ANGLE, --n LOAD: release in a steady turn or a pull-up or\n"
    "       push-over, as for 'jettison trim'\n";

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

static void print_separation(const jt_drop_result *r)
{
    const jt_drop_separation *s = &r->separation;
    const double deg = 180.0 / 3.14159265358979323846;
    if (!s->reached) {
        printf("hang-up: the constrained phase never ended (the hooks did not open, or an "
               "ejector's foot never reached the end of its stroke)\n");
        return;
    }
    printf("separation at %.4f s: the store moves at (%.3f, %.3f, %.3f) m/s relative to the "
           "helicopter (its axes), rates (%.2f, %.2f, %.2f) deg/s\n",
           s->t, s->vel_heli.x, s->vel_heli.y, s->vel_heli.z, s->omega_store.x * deg,
           s->omega_store.y * deg, s->omega_store.z * deg);
}

/* "0.54 m ahead", "0.54 m behind": the distance with the word of its sign, so that no printed
 * figure is negative and no word contradicts its number. */
static const char *sided(char *buf, size_t size, double v, const char *plus, const char *minus)
{
    bool neg = v <= -0.005; /* what %.2f prints as negative */
    snprintf(buf, size, "%.2f m %s", neg ? -v : fabs(v), neg ? minus : plus);
    return buf;
}

static void print_summary(const drop_args *c, const jt_drop_case *dc, const jt_drop_result *r)
{
    const double deg = 180.0 / 3.14159265358979323846;
    const jt_traj_sample *last = &r->store.samples[r->store.n - 1];
    printf("%s: trim pitch %.2f deg, roll %.2f deg, collective %.2f deg, v_i %.2f m/s, "
           "chi %.1f deg\n",
           c->path, r->trim.x.theta * deg, r->trim.x.phi * deg, r->trim.x.theta0 * deg, r->trim.v_i,
           r->trim.chi * deg);
    jt_vec3 heli_ned; /* where the helicopter is then: trimmed, or flown (6dof) */
    jt_quat q_heli;
    jt_drop_heli_pose(dc, r, last->t, &heli_ned, &q_heli);
    jt_vec3 rel = jt_vec3_sub(last->pos_ned, heli_ned);
    char x[48], y[48], z[48];
    /* ground axes (docs/frames.md): x along the helicopter's track, y to its right, z down */
    printf("store after %.2f s%s: %s, %s, %s of the helicopter's c.g. (ground axes, x along its "
           "track); %ld steps, %ld rejected, %ld evaluations\n",
           last->t, r->left ? " (it had left the danger volume)" : "",
           sided(z, sizeof z, rel.z, "below", "above"),
           sided(x, sizeof x, rel.x, "ahead", "behind"),
           sided(y, sizeof y, rel.y, "right", "left"), r->store.steps, r->store.rejected,
           r->store.evals);
    if (r->landed) {
        printf("landed %.3f s after the release command, %s and %s of the release point, %s it\n",
               r->t_ground, sided(x, sizeof x, r->ground_pos_ned.x, "ahead", "behind"),
               sided(y, sizeof y, r->ground_pos_ned.y, "right", "left"),
               sided(z, sizeof z, r->ground_z_ned, "below", "above"));
    }
    print_separation(r);
}

/* What a clearance section adds to the flight: the danger volume that ends it, as in a run
 * (the store must hang on its mount), and, over a ground, the check that the helicopter's mesh
 * is above it at the trimmed attitude and the store mesh's vertices for its lowest point. */
typedef struct drop_extent {
    bool has_v;
    jt_danger_volume v;
    jt_vec3 *points; /* store mesh vertices (store axes, from its reference point); NULL: none */
    int n_points;
} drop_extent;

static jt_status ground_extent(const jt_drop_case *dc, const jt_trim_query *q,
                               const jt_clear_case *cc, drop_extent *x, jt_error *err)
{
    jt_trim t;
    jt_status st = jt_heli_case_trim(jt_drop_helicopter(dc), q, NULL, &t, err);
    jt_quat q_ned = jt_quat_from_euler321(t.psi, t.x.theta, t.x.phi);
    st = st == JT_OK ? jt_clear_ground_check(jt_clear_case_helicopter(cc), q_ned, q->height, err)
                     : st;
    if (st == JT_ERR_INPUT) { /* the option's value is at fault, not the case */
        err->status = st = JT_ERR_USAGE;
        snprintf(err->field, sizeof err->field, "--H");
    }
    const jt_mesh *store = jt_clear_case_store(cc);
    int n = jt_mesh_vertex_count(store);
    x->points = st == JT_OK && n > 0 ? malloc((size_t)n * sizeof *x->points) : NULL;
    if (st == JT_OK && n > 0 && x->points == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %d store vertices", n);
    }
    for (int i = 0; x->points != NULL && i < n; i++) {
        x->points[i] = jt_mesh_vertex(store, i);
    }
    x->n_points = x->points != NULL ? n : 0;
    return st;
}

static jt_status horizon(const char *path, const jt_units *u, const jt_drop_case *dc,
                         const jt_trim_query *q, drop_extent *x, jt_error *err)
{
    jt_cfg *cfg = NULL;
    *x = (drop_extent){0};
    jt_status st = jt_cfg_load(path, &cfg, err);
    if (st != JT_OK || jt_cfg_get(jt_cfg_root(cfg), "clearance") == NULL) {
        jt_cfg_destroy(cfg);
        return st;
    }
    jt_clear_case *cc = NULL;
    jt_sink sink = cli_warning_sink();
    st = jt_clear_case_load_cfg(cfg, NULL, u, &sink, &cc, err);
    st = st == JT_OK ? st : jt_cfg_locate_file(cfg, err); /* where an unreadable mesh is named */
    st = st == JT_OK ? cli_check_carriage(dc, cc, err) : st;
    if (st == JT_OK) {
        jt_mass_props m = jt_drop_store_mass(dc);
        jt_clear_traj_opts o = jt_clear_case_opts(cc, &m, 0, INFINITY);
        jt_clear_danger_volume(jt_clear_case_helicopter(cc), jt_clear_case_store(cc), &o, &x->v);
        x->has_v = true;
    }
    st = st == JT_OK && q->ground ? ground_extent(dc, q, cc, x, err) : st;
    jt_clear_case_destroy(cc);
    jt_cfg_destroy(cfg);
    return st;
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
    drop_extent x = {0};
    st = st == JT_OK ? horizon(c.path, u, dc, &q, &x, &err) : st;
    st = st == JT_OK
             ? jt_drop_run_ground(dc, &q, x.has_v ? &x.v : NULL, x.points, x.n_points, &r, &err)
             : st;
    free(x.points);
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
        print_summary(&c, dc, &r);
        print_coverage(&cov);
    }
    jt_drop_result_free(&r);
    jt_drop_case_destroy(dc);
    jt_units_destroy(u);
    return st == JT_OK ? EXIT_OK : cli_report(&err);
}
