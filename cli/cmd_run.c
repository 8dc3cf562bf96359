/* jettison run / simulate / clear CASE.yaml / plan: the envelope over its run folder
 * (docs/envelope.md). */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include "jettison/envelope.h"
#include "jettison/run.h"
#include "jettison/uncertainty.h"
#include "jettison/units.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char run_help[] =
    "Usage: jettison run      CASE.yaml [-o RUNDIR] [-j N] [-q] [--batch N]\n"
    "       jettison simulate CASE.yaml [-o RUNDIR] [-j N] [-q] [--batch N]\n"
    "       jettison clear    CASE.yaml [-o RUNDIR] [-j N] [-q] [--batch N]\n"
    "                                   [--helicopter MESH|CASE.yaml [--name SET]]\n"
    "       jettison plan     CASE.yaml [--states] [--helicopter MESH|CASE.yaml]\n"
    "\n"
    "The whole envelope of the case file's envelope: section (docs/envelope.md). simulate\n"
    "trims and flies every flight state and stores the trajectories (phase A); clear checks\n"
    "the meshes along the stored trajectories (phase B); run does both. Results go to a\n"
    "crash-safe database in RUNDIR (default: results/ beside the case file): a run that was\n"
    "stopped or killed continues where it stopped, and a changed input recomputes exactly\n"
    "what depends on it. Then RUNDIR gets summary-<series>.csv per series and run.json.\n"
    "plan prints the envelope's units (envelope.units: the summaries' and those of bare\n"
    "numbers in envelope:), each series' state count and the store's inertia when it is\n"
    "from_mesh, loads and checks every input and flies the corners of each series'\n"
    "envelope, without writing anything; with --states it lists every state (its index,\n"
    "V, R, S, T, A in those units).\n"
    "\n"
    "  -o            the run folder\n"
    "  -j            threads (default: all cores; under MPI: per rank, default 1)\n"
    "  -q            no progress line (it is shown only on a terminal anyway)\n"
    "  --batch       states per database transaction (default 32)\n"
    "  --states      plan: list every state of every series\n"
    "  --helicopter  clear against another helicopter geometry (a mesh file, or a case file\n"
    "                whose clearance.helicopter is used): the same trajectories, a separate\n"
    "                result set in RUNDIR/SET/ (SET: --name, default the file's base name)\n"
    "\n"
    "Under mpirun or srun the states are spread over the ranks; rank 0 writes the database\n"
    "and the results are those of a single process. Exit status 0 whatever the verdicts\n"
    "(failed states are recorded in the summary); see docs/cli.md.\n";

typedef struct run_args {
    const char *verb, *case_path, *dir, *helicopter, *name;
    int threads, batch;
    bool quiet, states;
} run_args;

static int parse_int_option(const char *verb, const char *name, const char *v, int *out)
{
    double x;
    if (!cli_parse_number(v, &x) || x < 1 || x > 100000 || x != floor(x)) {
        return cli_usage_error(verb, "%s expects a whole number from 1 to 100000, not '%s'",
                               name, v);
    }
    *out = (int)x;
    return EXIT_OK;
}

static int parse_option(cli_args *a, const char *arg, run_args *c)
{
    const char *v = NULL;
    int r;
    if ((r = cli_option(a, arg, "-o", &c->dir)) != 0 ||
        (r = cli_option(a, arg, "--helicopter", &c->helicopter)) != 0 ||
        (r = cli_option(a, arg, "--name", &c->name)) != 0) {
        return r == 1 ? EXIT_OK : cli_usage_error(c->verb, "option %s needs a value", arg);
    }
    if ((r = cli_option(a, arg, "-j", &v)) != 0) {
        return r == 1 ? parse_int_option(c->verb, "-j", v, &c->threads)
                      : cli_usage_error(c->verb, "option -j needs a value");
    }
    if ((r = cli_option(a, arg, "--batch", &v)) != 0) {
        return r == 1 ? parse_int_option(c->verb, "--batch", v, &c->batch)
                      : cli_usage_error(c->verb, "option --batch needs a value");
    }
    return cli_positional(a, arg, &c->case_path);
}

static int parse_args(int argc, char **argv, run_args *c)
{
    cli_args a = {.argc = argc, .i = 1, .argv = argv, .command = c->verb};
    const char *arg;
    while (cli_next(&a, &arg)) {
        int rc = EXIT_OK;
        if (cli_is_help(arg)) {
            fputs(run_help, stdout);
            return -1;
        }
        if (strcmp(arg, "-q") == 0 || strcmp(arg, "--quiet") == 0) {
            c->quiet = true;
        } else if (strcmp(arg, "--states") == 0) {
            c->states = true;
        } else {
            rc = parse_option(&a, arg, c);
        }
        if (rc != EXIT_OK) {
            return rc;
        }
    }
    if (c->case_path == NULL) {
        return cli_usage_error(c->verb, "expected CASE.yaml");
    }
    bool clear = strcmp(c->verb, "clear") == 0, plan = strcmp(c->verb, "plan") == 0;
    if (c->helicopter != NULL && !clear && !plan) {
        return cli_usage_error(c->verb, "--helicopter is for clear (and plan): the trajectories "
                                        "do not depend on the helicopter's geometry");
    }
    if (c->states && !plan) {
        return cli_usage_error(c->verb, "--states is for plan: it lists the states without "
                                        "running them");
    }
    if (c->name != NULL && c->helicopter == NULL) {
        return cli_usage_error(c->verb, "--name names another helicopter's result set: give "
                                        "--helicopter too");
    }
    return EXIT_OK;
}

/* ---- progress on a terminal -------------------------------------------------------------------- */

typedef struct progress {
    bool on;
    double last;
} progress;

static void show_progress(void *ctx, const jt_run_progress *p)
{
    progress *g = ctx;
    bool end = p->done == p->total;
    if (!g->on || (!end && p->elapsed - g->last < 0.25)) {
        return;
    }
    g->last = p->elapsed;
    double rate = p->elapsed > 0 ? (double)p->done / p->elapsed : 0.0;
    double eta = rate > 0 ? (double)(p->total - p->done) / rate : 0.0;
    fprintf(stderr, "\r%-8s %ld/%ld states (%ld found done)  %.1f/s  ETA %.0f s  failed %ld",
            p->phase == JT_PHASE_SIMULATE ? "simulate" : "clear", p->done, p->total, p->skipped,
            rate, eta, p->failed);
    if (p->phase == JT_PHASE_CLEAR) {
        fprintf(stderr, "  collisions %ld", p->collisions);
    }
    fprintf(stderr, "\033[K%s", end ? "\n" : "");
}

/* ---- the commands -------------------------------------------------------------------------- */

static void default_dir(const char *case_path, char *out, size_t size)
{
    const char *slash = strrchr(case_path, '/');
    if (slash == NULL) {
        snprintf(out, size, "results");
    } else {
        snprintf(out, size, "%.*s/results", (int)(slash - case_path), case_path);
    }
}

/* What a series' samples are and what their number can show (docs/uncertainty.md). */
static void print_sampling(const jt_envelope *e, int i)
{
    const jt_uq_spec *q = jt_envelope_uncertainty(e, i);
    if (q == NULL) {
        return;
    }
    int n = jt_uq_samples(q);
    double low, high;
    jt_uq_clopper_pearson(0, n, 0.95, &low, &high, NULL);
    printf("  uncertainty: %d sample%s per state of %d parameter%s (%ld flights and checks); "
           "none of %d colliding shows P(collision) < %.3g %% at 95 %% confidence\n",
           n, n == 1 ? "" : "s", jt_uq_parameters(q), jt_uq_parameters(q) == 1 ? "" : "s",
           (long)n * jt_envelope_state_count(e, i), n, 100.0 * high);
}

static void print_outcome(const run_args *c, const char *dir, const jt_envelope *e,
                          const jt_run_stats *s)
{
    printf("%s: %ld states in %d series; simulated %ld (%ld found done), cleared %ld (%ld found "
           "done) on %d thread%s x %d rank%s in %.2f s\n",
           c->verb, s->states, jt_envelope_series_count(e), s->simulated, s->skipped_simulate,
           s->cleared, s->skipped_clear, s->threads, s->threads == 1 ? "" : "s", s->ranks,
           s->ranks == 1 ? "" : "s", s->wall_total);
    printf("verdicts: %ld clear, %ld margin, %ld collision, %ld hang-up, %ld undetermined, "
           "%ld failed\n", s->clear, s->margin_violations, s->collisions, s->hang_ups,
           s->undetermined, s->failed);
    if (s->pending > 0) {
        fprintf(stderr, "warning: %ld state%s not checked yet%s\n", s->pending,
                s->pending == 1 ? " is" : "s are",
                strcmp(c->verb, "clear") == 0 ? ": they have no trajectory (jettison simulate)"
                                              : " (jettison clear, or run)");
    }
    if (s->extrapolated > 0) {
        fprintf(stderr, "warning: %ld state%s met inflow further from the CFD samples of a polar "
                "than its coverage warning: their forces are interpolated far from the data "
                "(polar_coverage 'extrapolated' in the summary; jettison plan names the worst "
                "corners)\n", s->extrapolated, s->extrapolated == 1 ? "" : "s");
    }
    const char *set = jt_envelope_result_set(e);
    bool main_set = strcmp(set, "main") == 0;
    for (int i = 0; i < jt_envelope_series_count(e); i++) {
        printf("summary: %s/%s%ssummary-%s.csv\n", dir, main_set ? "" : set, main_set ? "" : "/",
               jt_envelope_series_name(e, i));
        if (jt_envelope_uncertainty(e, i) != NULL) {
            print_sampling(e, i);
            printf("  samples: %s/%s%suncertainty/%s-state-N.csv; parameters ranked: "
                   "sensitivity-%s.csv there\n", dir, main_set ? "" : set, main_set ? "" : "/",
                   jt_envelope_series_name(e, i), jt_envelope_series_name(e, i));
        }
    }
}

static unsigned phases_of(const char *verb)
{
    return strcmp(verb, "simulate") == 0 ? JT_PHASE_SIMULATE
           : strcmp(verb, "clear") == 0  ? JT_PHASE_CLEAR
                                         : JT_PHASE_SIMULATE | JT_PHASE_CLEAR;
}

static jt_status execute(const run_args *c, const jt_envelope *e, const char *dir, int *rank,
                         jt_run_stats *s, jt_error *err)
{
    progress g = {.on = !c->quiet && isatty(STDERR_FILENO)};
    jt_run_opts o = {.phases = phases_of(c->verb), .threads = c->threads, .batch = c->batch,
                     .progress = show_progress, .progress_ctx = &g};
    *rank = 0;
    if (jt_mpi_launched()) {
        jt_status st = jt_run_execute_mpi(e, dir, &o, s, rank, err);
        return st;
    }
    jt_run *r = NULL;
    jt_status st = jt_run_open(e, dir, &r, err);
    st = st == JT_OK ? jt_run_execute(r, &o, s, err) : st;
    jt_run_close(r);
    return st;
}

static int run_envelope(const run_args *c, jt_units *u)
{
    jt_sink sink = cli_warning_sink();
    /* simulate too: each flight ends at the helicopter's danger volume, from its meshes */
    jt_envelope_opts eo = {.load_clearance = true, .helicopter = c->helicopter,
                           .result_set = c->name, .sink = &sink};
    jt_envelope *e = NULL;
    jt_error err = {0};
    char dir[4096];
    if (c->dir != NULL) {
        snprintf(dir, sizeof dir, "%s", c->dir);
    } else {
        default_dir(c->case_path, dir, sizeof dir);
    }
    jt_status st = jt_envelope_load(c->case_path, u, &eo, &e, &err);
    jt_run_stats s = {0};
    int rank = 0;
    st = st == JT_OK ? execute(c, e, dir, &rank, &s, &err) : st;
    int rc = EXIT_OK;
    if (rank == 0) {
        rc = st == JT_OK ? EXIT_OK : cli_report(&err);
        if (st == JT_OK) {
            print_outcome(c, dir, e, &s);
        }
    } else {
        rc = st == JT_OK ? EXIT_OK : cli_exit_code(st);
    }
    jt_envelope_destroy(e);
    return rc;
}

/* The units every state below, the summaries and the bare numbers of envelope: are in. */
static void print_units(const jt_envelope *e)
{
    printf("envelope units (the states, the summaries' columns and bare numbers in envelope:): "
           "V %s, R %s (+ down), S %s, T %s%s, A %s, turn_rate %s, H %s\n",
           jt_envelope_unit(e, 0), jt_envelope_unit(e, 1), jt_envelope_unit(e, 2),
           jt_envelope_unit(e, 3),
           strcmp(jt_envelope_unit(e, 3), "ISA") == 0 ? " (the offset, K; a bare number is degC)"
                                                      : " (a bare number is degC)",
           jt_envelope_unit(e, 4), jt_envelope_unit(e, 5), jt_envelope_unit(e, 6));
}

/* x, or 0 when it is rounding next to scale (a symmetric mesh's product of inertia, its
 * centroid's offset): printed as 0, never as 1e-17 or -0. */
static double shown(double x, double scale)
{
    return fabs(x) <= 1e-12 * scale ? 0.0 : x;
}

/* store.inertia: from_mesh: what it derived, since no number in the case shows it. */
static void print_inertia(const jt_envelope *e, int i)
{
    const jt_drop_case *dc = jt_envelope_drop_case(e, i);
    jt_drop_inertia_source src = jt_drop_store_inertia_source(dc);
    if (!src.from_mesh) {
        return;
    }
    jt_mass_props m = jt_drop_store_mass(dc);
    double (*I)[3] = m.inertia_body.m;
    double tr = I[0][0] + I[1][1] + I[2][2], size = cbrt(src.volume);
    printf("  store.inertia from_mesh: %.6g kg over the mesh's %.6g m3, a uniform %.6g kg/m3: "
           "ixx %.6g, iyy %.6g, izz %.6g, ixy %.6g, ixz %.6g, iyz %.6g kg m2 (store axes, about "
           "the mesh's centroid (%.4g, %.4g, %.4g) m from its origin)\n",
           m.mass, src.volume, src.density, I[0][0], I[1][1], I[2][2], shown(-I[0][1], tr),
           shown(-I[0][2], tr), shown(-I[1][2], tr), shown(src.centroid.x, size),
           shown(src.centroid.y, size), shown(src.centroid.z, size));
}

/* Which optional dimensions a series has: a turn, a load factor, a ground. */
static void series_dims(const jt_envelope *e, int i, bool *turn, bool *n, bool *ground)
{
    *turn = *n = *ground = false;
    for (int k = 0; k < jt_envelope_state_count(e, i); k++) {
        jt_env_state s = jt_envelope_state(e, i, k);
        *turn = *turn || s.q.turn_rate != 0;
        *n = *n || s.q.delta_n != 0;
        *ground = *ground || s.q.ground;
    }
}

/* plan --states: one row per state, in the envelope's units; the turn rate, the load factor
 * and the height above the ground only for a series that has them. */
static void print_states(const jt_envelope *e, int i)
{
    enum { N_COL = 7 }; /* jt_envelope_display_value's axes 0-6, and the load factor as 7 */
    static const char *const names[N_COL + 1] = {"V", "R", "S", "T", "A", "turn_rate", "H", "n"};
    bool turn, n, ground;
    series_dims(e, i, &turn, &n, &ground);
    int cols[N_COL + 1], nc = 0;
    for (int a = 0; a < 5; a++) {
        cols[nc++] = a;
    }
    if (turn) {
        cols[nc++] = 5;
    }
    if (n) {
        cols[nc++] = N_COL;
    }
    if (ground) {
        cols[nc++] = 6;
    }
    printf("  %6s", "state");
    for (int k = 0; k < nc; k++) {
        printf(" %10s", names[cols[k]]);
    }
    printf("\n  %6s", "");
    for (int k = 0; k < nc; k++) {
        printf(" %10s", cols[k] == N_COL ? "1" : jt_envelope_unit(e, cols[k]));
    }
    printf("\n");
    for (int j = 0; j < jt_envelope_state_count(e, i); j++) {
        jt_env_state s = jt_envelope_state(e, i, j);
        const char *unit;
        printf("  %6d", j);
        for (int k = 0; k < nc; k++) {
            double v = cols[k] == N_COL ? 1 + s.q.delta_n
                                        : jt_envelope_display_value(e, &s, cols[k], &unit);
            printf(" %10.6g", v);
        }
        printf("\n");
    }
}

static int plan(const run_args *c, jt_units *u)
{
    jt_sink sink = cli_warning_sink();
    jt_envelope_opts eo = {.load_clearance = true, .helicopter = c->helicopter,
                           .result_set = c->name, .sink = &sink};
    jt_envelope *e = NULL;
    jt_error err = {0};
    jt_status st = jt_envelope_load(c->case_path, u, &eo, &e, &err);
    if (st != JT_OK) {
        return cli_report(&err);
    }
    long total = 0;
    print_units(e);
    for (int i = 0; i < jt_envelope_series_count(e); i++) {
        int n = jt_envelope_state_count(e, i);
        total += n;
        printf("series %s: %d states\n", jt_envelope_series_name(e, i), n);
        print_sampling(e, i);
        print_inertia(e, i);
        if (c->states) {
            print_states(e, i);
        }
    }
    jt_corner_report cr;
    st = jt_envelope_check_corners(e, &sink, &cr, &err);
    int rc = st == JT_OK ? EXIT_OK : cli_report(&err);
    if (st == JT_OK) {
        printf("%ld states in %d series; inputs read and checked; %d corner state%s flown, %d "
               "failed%s\n", total, jt_envelope_series_count(e), cr.corners,
               cr.corners == 1 ? "" : "s", cr.failed,
               cr.failed > 0 ? " (see the warnings: those states will be recorded as failed)"
                             : "");
        if (cr.uncovered > 0) {
            printf("%d corner flight%s met inflow far from the polars' CFD samples (see the "
                   "warnings)\n", cr.uncovered, cr.uncovered == 1 ? "" : "s");
        }
    }
    jt_envelope_destroy(e);
    return rc;
}

int cmd_envelope(int argc, char **argv, const char *verb)
{
    run_args c = {.verb = verb};
    int rc = parse_args(argc, argv, &c);
    if (rc != EXIT_OK) {
        return rc < 0 ? EXIT_OK : rc;
    }
    jt_units *u = NULL;
    jt_error err = {0};
    if (jt_units_create(&u, &err) != JT_OK) {
        return cli_report(&err);
    }
    rc = strcmp(verb, "plan") == 0 ? plan(&c, u) : run_envelope(&c, u);
    jt_units_destroy(u);
    return rc;
}

int cmd_run(int argc, char **argv) { return cmd_envelope(argc, argv, "run"); }
int cmd_simulate(int argc, char **argv) { return cmd_envelope(argc, argv, "simulate"); }
int cmd_plan(int argc, char **argv) { return cmd_envelope(argc, argv, "plan"); }
