/* jettison clear: step 3 on stored trajectories - the helicopter's and the store's meshes along
 * the store's motion relative to the helicopter, from `jettison drop -o X.h5` files. */
#include "cli.h"

#include "jettison/clearance.h"
#include "jettison/config.h"
#include "jettison/drop.h"
#include "jettison/envelope.h"
#include "jettison/units.h"


#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char clear_help[] =
    "Usage: jettison clear CASE.yaml DROP.h5 [DROP.h5 ...] [--helicopter MESH|CASE.yaml]\n"
    "                      [--history FILE.csv] [--json]\n"
    "       jettison clear CASE.yaml [-o RUNDIR] ...   (an envelope run: see jettison run -h)\n"
    "\n"
    "Checks the store's mesh against the helicopter's along each trajectory written by\n"
    "`jettison drop CASE.yaml ... -o DROP.h5`: exact distances per part, no tunnelling between\n"
    "samples (conservative advancement), the verdict (clear, margin, collision, hang-up,\n"
    "undetermined), the separation, the closest pass, the first contact and both collision\n"
    "energies, the minimum after separation, each part's margin (docs/clearance.md). The case\n"
    "file's clearance: section names the meshes; its store: section the mass and inertia.\n"
    "\n"
    "  --helicopter  another helicopter geometry: a mesh file, or a case file whose\n"
    "                clearance.helicopter is used (the same trajectories re-evaluated)\n"
    "  --history     the distance at the trajectories' output rate, as CSV\n"
    "  --json        one JSON object per trajectory (17 significant digits, SI)\n"
    "\n"
    "Exit status 0 whatever the verdicts; see docs/cli.md.\n";

typedef struct clear_args {
    const char *case_path, *helicopter, *history;
    const char **trajectories;
    int n;
    bool json;
} clear_args;

static int parse_args(int argc, char **argv, clear_args *c)
{
    cli_args a = {.argc = argc, .i = 1, .argv = argv, .command = "clear"};
    const char *arg;
    while (cli_next(&a, &arg)) {
        int r = 0;
        if (cli_is_help(arg)) {
            fputs(clear_help, stdout);
            return -1;
        }
        if (strcmp(arg, "--json") == 0) {
            c->json = true;
            continue;
        }
        r = cli_option(&a, arg, "--helicopter", &c->helicopter);
        r = r == 0 ? cli_option(&a, arg, "--history", &c->history) : r;
        if (r == -1) {
            return cli_usage_error("clear", "option %s needs a value", arg);
        }
        if (r == 1) {
            continue;
        }
        if (arg[0] == '-' && arg[1] != '\0') {
            return cli_usage_error("clear", "unknown option %s", arg);
        }
        if (c->case_path == NULL) {
            c->case_path = arg;
        } else {
            c->trajectories[c->n++] = arg;
        }
    }
    if (c->case_path == NULL) {
        return cli_usage_error("clear", "expected CASE.yaml and DROP.h5 files, or CASE.yaml "
                                        "alone for an envelope run");
    }
    return EXIT_OK;
}

static const char *part_name(const jt_mesh *m, int part)
{
    return part >= 0 ? jt_mesh_get_part(m, part)->name : "-";
}

static int facet(const jt_mesh *m, int tri)
{
    return tri >= 0 ? jt_mesh_triangle_facet(m, tri) : -1;
}

static void print_separation(const jt_clear_traj_result *r, const jt_drop_separation *sep)
{
    if (!sep->reached) {
        printf("; hang-up: the constrained phase never ended");
        return;
    }
    printf("; separated at %.4f s (%.3g m/s down, pitch %.3g deg/s)", r->t_separation,
           sep->vel_heli.z, sep->omega_store.y / JT_DEG);
}

static void print_text(const char *label, const jt_mesh *h, const jt_mesh *s,
                       const jt_drop_separation *sep, const jt_clear_traj_result *r)
{
    printf("%s: %s", label, jt_clear_verdict_name(r->verdict));
    print_separation(r, sep);
    if (r->collision) {
        printf("; %s at %.4f s: store facet %d hits %s facet %d, %.3g m/s normal; energy %.4g J "
               "(seed), %.4g J (normal)",
               r->recontact ? "re-contact" : "contact", r->contact.t,
               facet(s, r->contact.tri_b), part_name(h, r->contact.part_a),
               facet(h, r->contact.tri_a), r->normal_speed, r->energy_seed, r->energy_normal);
    } else if (isfinite(r->t_separation)) {
        if (r->passed) {
            printf("; closest pass %.4f m at %.4f s (%s)", r->pass.distance, r->pass.t,
                   part_name(h, r->pass.part_a));
        } else {
            printf("; no part passed");
        }
        printf("; minimum after separation %.4f m at %.4f s (%s facet %d, store facet %d)",
               r->min.distance, r->min.t, part_name(h, r->min.part_a), facet(h, r->min.tri_a),
               facet(s, r->min.tri_b));
    }
    if (r->margin_violated) {
        printf("; within %s's margin from %.4f s", part_name(h, r->margin.part_a), r->margin.t);
    }
    if (isfinite(r->carriage.distance)) {
        printf("; on the carriage %.4f m from %s", r->carriage.distance,
               part_name(h, r->carriage.part_a));
    }
    if (r->left) {
        printf("; left the danger volume at %.4f s", r->t_clear);
    } else if (!r->collision) {
        printf("; still in the danger volume at the end (%.4f s)", r->t_end);
    }
    printf("; %ld checks\n", r->checks);
}

static void json_event(const char *key, const jt_mesh *h, const jt_mesh *s,
                       const jt_clear_event *e)
{
    printf(", \"%s\": {\"t_s\": %.17g, \"distance_m\": %.17g, \"part\": ", key, e->t,
           e->distance);
    cli_json_string(part_name(h, e->part_a));
    printf(", \"facet_helicopter\": %d, \"facet_store\": %d, \"point_heli_m\": [%.17g, "
           "%.17g, %.17g]}",
           facet(h, e->tri_a), facet(s, e->tri_b), e->point_a.x, e->point_a.y, e->point_a.z);
}

/* A number, or null (JSON has no NaN or infinity). */
static void json_number(const char *key, double v)
{
    if (isfinite(v)) {
        printf(", \"%s\": %.17g", key, v);
    } else {
        printf(", \"%s\": null", key);
    }
}

/* Three numbers, or null if any is not finite (the separation of a hang-up). */
static void json_vec3(const char *key, jt_vec3 v)
{
    if (isfinite(v.x) && isfinite(v.y) && isfinite(v.z)) {
        printf(", \"%s\": [%.17g, %.17g, %.17g]", key, v.x, v.y, v.z);
    } else {
        printf(", \"%s\": null", key);
    }
}

static void json_parts(const jt_mesh *h, const jt_clear_traj_result *r)
{
    printf(", \"parts\": [");
    for (int p = 0; p < r->n_parts; p++) {
        const jt_clear_part_result *q = &r->parts[p];
        printf("%s{\"part\": ", p ? ", " : "");
        cli_json_string(part_name(h, p));
        printf(", \"checked\": %s, \"interface\": %s, \"receding\": %s",
               q->checked ? "true" : "false", q->interface ? "true" : "false",
               q->receding ? "true" : "false");
        json_number("margin_m", q->margin_distance);
        json_number("t_start_s", q->checked ? q->t_start : NAN);
        json_number("d_start_m", q->d_start);
        json_number("min_distance_m", q->min.distance);
        json_number("t_min_s", q->min.t);
        json_number("d_pass_m", q->passed ? q->pass.distance : NAN);
        json_number("t_pass_s", q->passed ? q->pass.t : NAN);
        json_number("t_margin_s", q->margin_violated ? q->margin.t : NAN);
        json_number("t_contact_s", q->collision ? q->contact.t : NAN);
        printf("}");
    }
    printf("]");
}

static void print_json(const char *label, const jt_mesh *h, const jt_mesh *s,
                       const jt_drop_separation *sep, const jt_clear_traj_result *r)
{
    printf("{\"trajectory\": ");
    cli_json_string(label);
    printf(", \"result\": \"%s\"", jt_clear_verdict_name(r->verdict));
    json_number("t_separation_s", r->t_separation);
    json_vec3("sep_vel_heli_m_s", sep->vel_heli);
    json_vec3("sep_omega_store_rad_s", sep->omega_store);
    json_number("d_pass_m", r->passed ? r->pass.distance : NAN);
    json_number("t_pass_s", r->passed ? r->pass.t : NAN);
    json_number("min_distance_m", r->min.distance);
    json_number("min_distance_bound_m", r->min_bound);
    json_number("t_min_distance_s", r->min.t);
    json_number("carriage_distance_m", r->carriage.distance);
    json_number("t_clear_s", r->left ? r->t_clear : NAN);
    json_number("t_end_s", r->t_end);
    if (isfinite(r->min.distance)) {
        json_event("min", h, s, &r->min);
    }
    if (r->passed) {
        json_event("pass", h, s, &r->pass);
    }
    if (isfinite(r->carriage.distance)) {
        json_event("carriage", h, s, &r->carriage);
    }
    if (r->margin_violated) {
        json_event("margin", h, s, &r->margin);
    }
    if (r->collision) {
        printf(", \"recontact\": %s", r->recontact ? "true" : "false");
        json_number("t_first_contact_s", r->contact.t);
        json_number("energy_seed_J", r->energy_seed);
        json_number("energy_normal_J", r->energy_normal);
        json_number("normal_speed_m_s", r->normal_speed);
        json_event("contact", h, s, &r->contact);
    }
    json_parts(h, r);
    printf(", \"checks\": %ld}\n", r->checks);
}

static double sample_interval(const jt_rel_motion *m)
{
    return m->n > 1 ? (m->samples[m->n - 1].t - m->samples[0].t) / (m->n - 1) : 0.0;
}

/* With clearance.main_rotor, the rotor part flapped as the drop file's helicopter flapped
 * (docs/clearance.md, "The main rotor's disc"); NULL without. */
static jt_status flapped_rotor(const jt_drop_case *dc, const jt_clear_case *cc, const char *path,
                               jt_mesh **rotor, jt_error *err)
{
    *rotor = NULL;
    if (jt_clear_case_rotor(cc) == NULL) {
        return JT_OK;
    }
    double(*beta)[3] = NULL;
    int n = 0;
    jt_status st = jt_drop_read_flapping(path, &beta, &n, err);
    st = st == JT_OK ? jt_envelope_rotor_mesh(dc, cc, (const double(*)[3])beta, n, rotor, err)
                     : st;
    free(beta);
    return st;
}

/* One trajectory file: read, checked, printed. */
static jt_status check_one(const clear_args *c, const jt_drop_case *dc, const jt_clear_case *cc,
                           int k, jt_clear_traj_result *result, jt_error *err)
{
    jt_rel_motion motion;
    jt_drop_separation sep;
    jt_mass_props store = jt_drop_store_mass(dc);
    jt_status st = jt_drop_read_motion(c->trajectories[k], &motion, &sep, err);
    if (st != JT_OK) {
        return st;
    }
    jt_clear_traj_opts o = jt_clear_case_opts(cc, &store, sample_interval(&motion),
                                              sep.reached ? sep.t : INFINITY);
    o.keep_history = o.keep_history || c->history != NULL;
    o.keep_part_history = c->history != NULL;
    const jt_mesh *h = jt_clear_case_helicopter(cc), *s = jt_clear_case_store(cc);
    jt_mesh *rotor = NULL;
    st = flapped_rotor(dc, cc, c->trajectories[k], &rotor, err);
    st = st == JT_OK ? jt_envelope_clear_motion(cc, rotor, &motion, &o, result, err) : st;
    jt_mesh_destroy(rotor);
    jt_rel_motion_free(&motion);
    if (st == JT_OK && c->json) {
        print_json(c->trajectories[k], h, s, &sep, result);
    } else if (st == JT_OK) {
        print_text(c->trajectories[k], h, s, &sep, result);
    }
    return st;
}

/* The case's clearance section; a mesh that cannot be read is said at the entry naming it. */
static jt_status load_clearance(const clear_args *c, const jt_units *u, const jt_sink *sink,
                                jt_clear_case **cc, jt_error *err)
{
    jt_cfg *cfg = NULL;
    jt_status st = jt_cfg_load(c->case_path, &cfg, err);
    st = st == JT_OK ? jt_clear_case_load_cfg(cfg, c->helicopter, u, sink, cc, err) : st;
    st = st == JT_OK || cfg == NULL ? st : jt_cfg_locate_file(cfg, err);
    jt_cfg_destroy(cfg);
    return st;
}

/* Loads the inputs and checks every trajectory; results[k] for trajectories[k]. */
static jt_status run(const clear_args *c, jt_units *u, jt_clear_traj_result *results,
                     jt_error *err)
{
    jt_drop_case *dc = NULL;
    jt_clear_case *cc = NULL;
    jt_sink sink = cli_warning_sink();
    jt_status st = jt_drop_case_load(c->case_path, u, &dc, err);
    st = st == JT_OK ? load_clearance(c, u, &sink, &cc, err) : st;
    if (st == JT_OK) {
        cli_warn_outside(c->case_path);
    }
    st = st == JT_OK ? cli_check_carriage(dc, cc, err) : st;
    for (int k = 0; st == JT_OK && k < c->n; k++) {
        st = check_one(c, dc, cc, k, &results[k], err);
    }
    if (st == JT_OK && c->history != NULL) {
        st = jt_clear_history_write(c->history, jt_clear_case_helicopter(cc), results, c->n,
                                    (const char *const *)c->trajectories, err);
    }
    jt_clear_case_destroy(cc);
    jt_drop_case_destroy(dc);
    return st;
}

/* Without trajectory files (no argument ending in .h5), phase B of an envelope run. */
static bool envelope_mode(int argc, char **argv)
{
    for (int i = 1; i < argc; i++) {
        if (cli_ends_with(argv[i], ".h5") || cli_ends_with(argv[i], ".hdf5") ||
            cli_is_help(argv[i])) {
            return false;
        }
    }
    return true;
}

int cmd_clear(int argc, char **argv)
{
    if (envelope_mode(argc, argv)) {
        return cmd_envelope(argc, argv, "clear");
    }
    clear_args c = {.trajectories = calloc((size_t)argc, sizeof(char *))};
    jt_clear_traj_result *results = calloc((size_t)argc, sizeof *results);
    if (c.trajectories == NULL || results == NULL) {
        free(c.trajectories);
        free(results);
        fprintf(stderr, "jettison: clear: out of memory\n");
        return EXIT_INTERNAL;
    }
    int rc = parse_args(argc, argv, &c);
    jt_error err = {0};
    jt_units *u = NULL;
    jt_status st = JT_OK;
    if (rc == EXIT_OK) {
        st = jt_units_create(&u, &err);
        st = st == JT_OK ? run(&c, u, results, &err) : st;
        rc = st == JT_OK ? EXIT_OK : cli_report(&err);
    }
    for (int k = 0; k < argc; k++) {
        jt_clear_traj_result_free(&results[k]);
    }
    jt_units_destroy(u);
    free(results);
    free(c.trajectories);
    return rc < 0 ? EXIT_OK : rc;
}
