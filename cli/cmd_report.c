/* jettison report: a run's clearance report, one static HTML folder (docs/report.md). */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include "jettison/report.h"
#include "jettison/units.h"

#include <errno.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>

static const char report_help[] =
    "Usage: jettison report RUN [-o DIR] [--states worst:N|all|LIST] [--title TEXT]\n"
    "                       [--camera CAMERA.yaml] [--pdf]\n"
    "\n"
    "The clearance report of the run folder RUN (by `jettison run`; docs/report.md): a static\n"
    "HTML folder that opens from disk with no server and no network. Its front page holds the\n"
    "case, every input with its SHA-256, the definitions and margins, the validity flags, the\n"
    "counts per verdict, the envelope maps and a sortable table of every state; each picked\n"
    "state has a page with its figures, the distance to each part over time, the side and\n"
    "top views and an interactive 3D view.\n"
    "\n"
    "  -o        the report's folder (default RUN/report); an existing one must be an\n"
    "            earlier report, which is replaced only once the new one is complete\n"
    "  --states  which states get a page: worst:N (default worst:10): the N of the smallest\n"
    "            closest pass over all series, and every state that is not clear; all; or a\n"
    "            list SERIES:N,SERIES:N (N,N with one series)\n"
    "  --title   the front page's title (default: the case file's name)\n"
    "  --camera  a camera fixed on the helicopter (docs/render.md): each state page gets its\n"
    "            wireframe frames at five times\n"
    "  --pdf     also print the report (print.html: the front page and every state page) to\n"
    "            DIR/report.pdf with headless Chromium (JETTISON_CHROMIUM, default chromium)\n"
    "\n"
    "Refused while the run is still running. Prints the folder, its pages and its size.\n";

typedef struct report_args {
    const char *run, *output, *states, *title, *camera;
    bool pdf;
} report_args;

static int parse_args(int argc, char **argv, report_args *c)
{
    cli_args a = {.argc = argc, .i = 1, .argv = argv, .command = "report"};
    const char *arg;
    *c = (report_args){0};
    while (cli_next(&a, &arg)) {
        if (cli_is_help(arg)) {
            fputs(report_help, stdout);
            return -1;
        }
        if (strcmp(arg, "--pdf") == 0) {
            c->pdf = true;
            continue;
        }
        int r = cli_option(&a, arg, "-o", &c->output);
        r = r == 0 ? cli_option(&a, arg, "--states", &c->states) : r;
        r = r == 0 ? cli_option(&a, arg, "--title", &c->title) : r;
        r = r == 0 ? cli_option(&a, arg, "--camera", &c->camera) : r;
        if (r == -1) {
            return cli_usage_error("report", "option %s needs a value", arg);
        }
        if (r == 0 && cli_positional(&a, arg, &c->run) != EXIT_OK) {
            return EXIT_USAGE;
        }
    }
    if (c->run == NULL) {
        return cli_usage_error("report", "expected the run folder RUN");
    }
    return EXIT_OK;
}

static int parse_states(const char *s, jt_report_opts *o)
{
    if (s == NULL) {
        return EXIT_OK;
    }
    if (strcmp(s, "all") == 0) {
        o->pick = JT_REPORT_ALL;
        return EXIT_OK;
    }
    if (strncmp(s, "worst:", 6) == 0) {
        char *end = NULL;
        errno = 0;
        long n = strtol(s + 6, &end, 10);
        if (end == s + 6 || *end != '\0' || errno != 0 || n < 0 || n > 1000000) {
            return cli_usage_error("report",
                                   "--states %s: expected worst:N, N from 0 to "
                                   "1000000",
                                   s);
        }
        o->pick = JT_REPORT_WORST;
        o->worst = (int)n;
        return EXIT_OK;
    }
    o->pick = JT_REPORT_LIST;
    o->list = s;
    return EXIT_OK;
}

/* --camera's file into *cam (its units as every case file's). */
static int load_camera(const char *path, jt_camera *cam)
{
    jt_units *u = NULL;
    jt_error err = {0};
    jt_status st = jt_units_create(&u, &err);
    st = st == JT_OK ? jt_camera_load(path, u, cam, &err) : st;
    jt_units_destroy(u);
    return st == JT_OK ? EXIT_OK : cli_report(&err);
}

int cmd_report(int argc, char **argv)
{
    report_args c;
    int rc = parse_args(argc, argv, &c);
    if (rc != EXIT_OK) {
        return rc < 0 ? EXIT_OK : rc;
    }
    jt_report_opts o = jt_report_opts_default();
    rc = parse_states(c.states, &o);
    if (rc != EXIT_OK) {
        return rc;
    }
    jt_camera cam;
    if (c.camera != NULL) {
        rc = load_camera(c.camera, &cam);
        if (rc != EXIT_OK) {
            return rc;
        }
        o.camera = &cam;
    }
    jt_sink sink = cli_warning_sink();
    o.output = c.output;
    o.title = c.title;
    o.sink = &sink;
    o.three_dir = getenv("JETTISON_THREE_DIR"); /* NULL: the build's */
    jt_report_info info;
    jt_error err = {0};
    if (jt_report_write(c.run, &o, &info, &err) != JT_OK) {
        return cli_report(&err);
    }
    printf("wrote %s/index.html: %d states, %d state pages%s, %.1f MB\n", info.dir, info.states,
           info.pages, info.viewer_3d ? " with 3D views" : "", (double)info.bytes / 1e6);
    if (c.pdf) {
        if (jt_report_print_pdf(info.dir, getenv("JETTISON_CHROMIUM"), 600.0, &err) != JT_OK) {
            return cli_report(&err);
        }
        printf("wrote %s/report.pdf\n", info.dir);
    }
    return EXIT_OK;
}
