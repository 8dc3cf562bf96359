/* jettison estimate SUBCOMMAND ...: aerodynamic estimates without CFD (docs/estimate.md).
 *
 * A table of subcommands (store, fuselage), each with its help and its runner. The store's
 * YAML (jt_store_estimate_load) and the method are libjettison's (include/jettison/estimate.h). */
#include "cli.h"

#include "jettison/estimate.h"
#include "jettison/polar.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char estimate_help[] =
    "Usage: jettison estimate SUBCOMMAND ...\n"
    "\n"
    "Aerodynamic estimates without CFD, written as the polar stage's input (docs/estimate.md):\n"
    "  store   CONFIG.yaml -o SAMPLES.csv [--step DEG]   a body of revolution by Jorgensen's\n"
    "          method (NASA TR R-474) over the whole sphere of inflow directions\n"
    "  fuselage MESH.stl --mount X,Y,Z -o SAMPLES.csv [--step DEG]   the fuselage's\n"
    "          difference vector at the mount by a source panel method (Hess-Smith)\n"
    "\n"
    "Run 'jettison estimate SUBCOMMAND --help' for details.\n";

static const char store_help[] =
    "Usage: jettison estimate store CONFIG.yaml -o SAMPLES.csv [--step DEG] [--quiet]\n"
    "\n"
    "Estimates CX CY CZ Cl Cm Cn of a body of revolution (store axes about the moment point,\n"
    "on the reference area and length) by Jorgensen's method at every direction of a DEG grid\n"
    "(default 15; it must divide 90) and writes them as the samples CSV that\n"
    "'jettison polar build --samples SAMPLES.csv' reads. CONFIG.yaml:\n"
    "  store:      length, diameter, nose {shape: ogive|cone|ellipse, length},\n"
    "              tail {shape, length, base_diameter}  (or profile: [[x, r], ...] in m)\n"
    "  reference:  area (default the cross-section), length (default the body length),\n"
    "              moment_point (behind the nose tip; default half the length)\n"
    "  aero:       axial_force (C_A0, required), axial_force_base_first (default C_A0),\n"
    "              cross_flow_drag: subcritical (1.2) | supercritical (0.5) | a number,\n"
    "              eta: auto | a number\n"
    "Lengths take units (0.5 m, 20 in); a bare number is metres.\n";

typedef struct store_args {
    const char *config, *output, *step;
    bool quiet;
} store_args;

static int parse_store_args(int argc, char **argv, store_args *c)
{
    cli_args a = {.argc = argc, .i = 1, .argv = argv, .command = "estimate store"};
    const char *arg;
    *c = (store_args){.step = "15"};
    while (cli_next(&a, &arg)) {
        int r = 0;
        if (cli_is_help(arg)) {
            fputs(store_help, stdout);
            return -1;
        }
        if ((r = cli_option(&a, arg, "-o", &c->output)) == 0 &&
            (r = cli_option(&a, arg, "--output", &c->output)) == 0) {
            r = cli_option(&a, arg, "--step", &c->step);
        }
        if (r == -1) {
            return cli_usage_error(a.command, "option %s needs a value", arg);
        }
        if (r == 0 && (strcmp(arg, "--quiet") == 0 || strcmp(arg, "-q") == 0)) {
            c->quiet = true;
        } else if (r == 0 && cli_positional(&a, arg, &c->config) != EXIT_OK) {
            return EXIT_USAGE;
        }
    }
    if (c->config == NULL || c->output == NULL) {
        return cli_usage_error(a.command, "expected CONFIG.yaml and -o SAMPLES.csv");
    }
    return EXIT_OK;
}

static void print_summary(const store_args *c, const jt_store_estimate *r, int n)
{
    const jt_body_props *b = &r->body;
    printf("store estimate (Jorgensen): l = %g m, d = %g m, V = %.6g m3, A_b = %.6g m2, "
           "A_p = %.6g m2, x_p = %.6g m\n",
           b->length, b->diameter, b->volume, b->base_area, b->planform_area, b->planform_x);
    printf("  A_r = %.6g m2, l_r = %g m, x_m = %g m, eta = %.4g, C_dn = %g, C_A0 = %g, "
           "C_A180 = %g\n",
           r->ref_area, r->ref_length, r->moment_x, r->eta, r->cdn, r->ca0, r->ca180);
    jt_store_damping dmp = jt_estimate_store_damping(r);
    printf("  damping (slender body, for store.damping): clp %.6g, cmq %.6g, cnr %.6g per rad "
           "of rate l_r / 2V%s\n",
           dmp.clp + 0.0, dmp.cmq + 0.0, dmp.cnr + 0.0, /* + 0.0: never "-0" */
           b->base_area > 0 ? "" : " (a closed body: none; docs/case.md, store.damping)");
    printf("wrote %d directions (%s deg grid) to %s\n", n, c->step, c->output);
}

static int cmd_store(int argc, char **argv)
{
    store_args c;
    int rc = parse_store_args(argc, argv, &c);
    double step = 0;
    if (rc != EXIT_OK) {
        return rc < 0 ? EXIT_OK : rc;
    }
    if (!cli_parse_sphere_step(c.step, &step)) {
        return cli_usage_error("estimate store",
                               "--step expects degrees >= 0.1 that divide 90, "
                               "found '%s'",
                               c.step);
    }
    jt_error err = {0};
    jt_store_estimate e, r = {0};
    double(*dirs)[2] = NULL, (*coef)[6] = NULL;
    int n = 0;
    jt_sink sink = cli_warning_sink();
    jt_status st = jt_store_estimate_read(c.config, &sink, &e, &err);
    if (st == JT_OK) {
        cli_warn_outside(c.config);
    }
    st = st == JT_OK ? jt_store_estimate_resolve(&e, &r, &err) : st;
    st = st == JT_OK ? jt_estimate_sphere_grid(step, &dirs, &n, &err) : st;
    if (st == JT_OK && (coef = malloc((size_t)n * sizeof *coef)) == NULL) {
        st = jt_fail(&err, JT_ERR_NOMEM, "", 0, "", "no memory for %d directions", n);
    }
    st = st == JT_OK ? jt_estimate_store_samples(&r, (const double(*)[2])dirs, n, coef, &err) : st;
    /* the prose for a person, then the lines polar build --samples reads (docs/estimate.md) */
    char note[1536], lines[512] = "";
    jt_samples_reference ref;
    jt_estimate_store_reference(&r, &ref);
    st = st == JT_OK ? jt_samples_reference_format(&ref, lines, sizeof lines, &err) : st;
    snprintf(note, sizeof note,
             "jettison estimate store %.400s: Jorgensen (NASA TR R-474), store axes about x_m = "
             "%g m behind the nose tip\nreference area %.17g m2, length %.17g m; the "
             "moment point in store axes from the nose tip (x forward) is (-x_m, 0, 0)\n%s",
             c.config, r.moment_x, r.ref_area, r.ref_length, lines);
    st = st == JT_OK ? jt_estimate_write_samples(c.output, note, JT_KIND_AERO,
                                                 (const double(*)[2])dirs, &coef[0][0], n, &err)
                     : st;
    if (st == JT_OK && !c.quiet) {
        print_summary(&c, &r, n);
    }
    free(dirs);
    free(coef);
    return st == JT_OK ? EXIT_OK : cli_report(&err);
}

typedef struct subcommand {
    const char *name;
    int (*run)(int argc, char **argv); /* argv[0] is the subcommand */
} subcommand;

static const subcommand subcommands[] = {
    {"store", cmd_store},
    {"fuselage", cli_estimate_fuselage}, /* cli/cmd_estimate_fuselage.c: the panel method */
};

int cmd_estimate(int argc, char **argv)
{
    if (argc < 2 || cli_is_help(argv[1])) {
        fputs(estimate_help, argc < 2 ? stderr : stdout);
        return argc < 2 ? EXIT_USAGE : EXIT_OK;
    }
    for (size_t i = 0; i < sizeof subcommands / sizeof subcommands[0]; i++) {
        if (strcmp(argv[1], subcommands[i].name) == 0) {
            return subcommands[i].run(argc - 1, argv + 1);
        }
    }
    fprintf(stderr, "jettison estimate: unknown subcommand '%s'\nTry 'jettison estimate --help'.\n",
            argv[1]);
    return EXIT_USAGE;
}
