/* jettison view: one flight state of a run folder as an animated binary glTF file (docs/gltf.md).
 * Parsing, the default output path and printing only; jt_view_gltf does the work. */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include "jettison/envelope.h"
#include "jettison/gltf.h"
#include "jettison/run_data.h"

#include <errno.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static const char view_help[] =
    "Usage: jettison view RUN --state N [--series NAME] [-o OUT.glb]\n"
    "                     [--frame helicopter|ground] [--max-triangles N]\n"
    "                     [--max-store-triangles N] [--exact] [--sample J|worst]\n"
    "                     [--helicopter MESH|CASE.yaml [--name SET]]\n"
    "\n"
    "Writes flight state N of the run folder RUN (by `jettison run`) as one animated glTF 2.0\n"
    "binary file: the helicopter's and the store's meshes, the store moving along its stored\n"
    "trajectory at the stored sample times, the closest-point segment at the minimum\n"
    "distance (shown from its time) and, when the state collided, a marker at the contact\n"
    "(shown from the contact). Opens in Blender (File > Import > glTF 2.0), three.js and any\n"
    "glTF viewer; axes are glTF's, +Y up (docs/gltf.md).\n"
    "\n"
    "  --state    the state, numbered from 0 within its series as in the summaries\n"
    "  --series   the series, by name (needed when the run has several)\n"
    "  -o         the output file (default RUN/views/SERIES-state-N.glb; written to a\n"
    "             temporary file, then renamed)\n"
    "  --frame    helicopter (default): the helicopter fixed, the store moving relative to\n"
    "             it, as the clearance checked it; ground: both moving over the ground\n"
    "  --max-triangles        the helicopter's triangles written, at most (default 60000):\n"
    "                         the mesh is decimated for viewing, the clearance used the exact\n"
    "                         one; 0 keeps every triangle\n"
    "  --max-store-triangles  the same for the store (default 8000)\n"
    "  --exact                keep every triangle of both meshes\n"
    "  --sample   a sample of the state's uncertainty instead of the nominal: its index (the\n"
    "             samples file's `sample`) or `worst` (the summary's worst_sample); default\n"
    "             output RUN/views/SERIES-state-N-sample-J.glb (docs/uncertainty.md)\n"
    "  --helicopter, --name   the other helicopter geometry of a result set (as `jettison\n"
    "                         clear --helicopter`): its mesh and its results; default output\n"
    "                         RUN/SET/views/...\n";

typedef struct view_args {
    const char *run, *state, *series, *output, *frame, *max_heli, *max_store, *helicopter, *name;
    const char *sample;
    bool exact;
} view_args;

static int parse_args(int argc, char **argv, view_args *c)
{
    cli_args a = {.argc = argc, .i = 1, .argv = argv, .command = "view"};
    const char *arg;
    *c = (view_args){0};
    while (cli_next(&a, &arg)) {
        if (cli_is_help(arg)) {
            fputs(view_help, stdout);
            return -1;
        }
        if (strcmp(arg, "--exact") == 0) {
            c->exact = true;
            continue;
        }
        int r = cli_option(&a, arg, "--state", &c->state);
        r = r == 0 ? cli_option(&a, arg, "--series", &c->series) : r;
        r = r == 0 ? cli_option(&a, arg, "-o", &c->output) : r;
        r = r == 0 ? cli_option(&a, arg, "--frame", &c->frame) : r;
        r = r == 0 ? cli_option(&a, arg, "--max-triangles", &c->max_heli) : r;
        r = r == 0 ? cli_option(&a, arg, "--max-store-triangles", &c->max_store) : r;
        r = r == 0 ? cli_option(&a, arg, "--helicopter", &c->helicopter) : r;
        r = r == 0 ? cli_option(&a, arg, "--name", &c->name) : r;
        r = r == 0 ? cli_option(&a, arg, "--sample", &c->sample) : r;
        if (r == -1) {
            return cli_usage_error("view", "option %s needs a value", arg);
        }
        if (r == 0 && cli_positional(&a, arg, &c->run) != EXIT_OK) {
            return EXIT_USAGE;
        }
    }
    if (c->run == NULL || c->state == NULL) {
        return cli_usage_error("view", "expected RUN and --state N");
    }
    if (c->name != NULL && c->helicopter == NULL) {
        return cli_usage_error("view", "--name names the result set of --helicopter: give both");
    }
    return EXIT_OK;
}

/* A whole non-negative decimal integer. */
static int parse_count(const char *option, const char *text, int *out)
{
    char *end = NULL;
    errno = 0;
    long v = strtol(text, &end, 10);
    if (end == text || *end != '\0' || errno != 0 || v < 0 || v > INT_MAX) {
        return cli_usage_error("view", "%s %s: expected a whole number, 0 or more", option, text);
    }
    *out = (int)v;
    return EXIT_OK;
}

static int parse_opts(const view_args *c, int *state, jt_gltf_opts *o)
{
    *o = jt_gltf_opts_default();
    int rc = parse_count("--state", c->state, state);
    if (rc == EXIT_OK && c->frame != NULL) {
        if (strcmp(c->frame, "helicopter") == 0) {
            o->frame = JT_GLTF_FRAME_HELICOPTER;
        } else if (strcmp(c->frame, "ground") == 0) {
            o->frame = JT_GLTF_FRAME_GROUND;
        } else {
            rc = cli_usage_error("view", "--frame %s: expected helicopter or ground", c->frame);
        }
    }
    if (rc == EXIT_OK && c->sample != NULL && strcmp(c->sample, "worst") != 0) {
        rc = parse_count("--sample", c->sample, &o->sample);
    }
    if (rc == EXIT_OK && c->max_heli != NULL) {
        rc = parse_count("--max-triangles", c->max_heli, &o->max_triangles_heli);
    }
    if (rc == EXIT_OK && c->max_store != NULL) {
        rc = parse_count("--max-store-triangles", c->max_store, &o->max_triangles_store);
    }
    if (c->exact) {
        o->max_triangles_heli = 0;
        o->max_triangles_store = 0;
    }
    return rc;
}

/* mkdir that accepts an existing folder */
static jt_status make_dir(const char *dir, jt_error *err)
{
    if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
        return jt_fail(err, JT_ERR_IO, dir, 0, "", "cannot create the folder: %s",
                       strerror(errno));
    }
    return JT_OK;
}

/* RUN/views/SERIES-state-N.glb, or RUN/SET/views/... for another helicopter's result set (whose
 * summaries are in RUN/SET/ too); the folders are made when missing. */
static jt_status default_output(const jt_run_data *d, int series, int state, int sample,
                                char *out, size_t size, jt_error *err)
{
    const jt_envelope *e = jt_run_data_envelope(d);
    const char *run = jt_run_data_dir(d), *set = jt_envelope_result_set(e);
    bool main_set = set == NULL || strcmp(set, "main") == 0;
    char set_dir[4096], views[4200], tail[32] = "";
    if (sample >= 0) {
        snprintf(tail, sizeof tail, "-sample-%d", sample);
    }
    bool fits =
        cli_pathf(set_dir, sizeof set_dir, "%s/%s", run, main_set ? "" : set) &&
        cli_pathf(views, sizeof views, "%s/views", main_set ? run : set_dir) &&
        cli_pathf(out, size, "%s/%s-state-%d%s.glb", views, jt_envelope_series_name(e, series),
                  state, tail);
    if (!fits) {
        return jt_fail(err, JT_ERR_USAGE, run, 0, "", "the output path is too long: give -o");
    }
    jt_status st = main_set ? JT_OK : make_dir(set_dir, err);
    return st == JT_OK ? make_dir(views, err) : st;
}

static void print_info(const char *path, const jt_gltf_info *in)
{
    printf("wrote %s (%zu bytes): %d samples\n", path, in->bytes, in->samples);
    printf("  helicopter: %d of %d triangles", in->triangles_heli, in->source_triangles_heli);
    printf(in->cell_heli > 0.0 ? " (clustered, cells up to %.3g m)\n" : " (exact)\n",
           in->cell_heli);
    printf("  store: %d of %d triangles", in->triangles_store, in->source_triangles_store);
    printf(in->cell_store > 0.0 ? " (clustered, cells up to %.3g m)\n" : " (exact)\n",
           in->cell_store);
    if (in->closest) {
        printf("  closest points: %.9g m at t = %.9g s\n", in->closest_length, in->closest_t);
    }
    if (in->contact) {
        printf("  contact at t = %.9g s\n", in->contact_t);
    }
}

/* --sample worst: the state's worst sample, as the summary names it. */
static jt_status worst_sample(const jt_run_data *d, int series, int state, int *sample,
                              jt_error *err)
{
    jt_state_uq q;
    jt_status st = jt_run_data_state_uq(d, series, state, &q, err);
    if (st == JT_OK && q.samples == 0) {
        return jt_fail(err, JT_ERR_USAGE, jt_run_data_dir(d), 0, "sample",
                       "--sample worst: series '%s' has no uncertainty",
                       jt_envelope_series_name(jt_run_data_envelope(d), series));
    }
    if (st == JT_OK && q.worst < 0) {
        return jt_fail(err, JT_ERR_INPUT, jt_run_data_dir(d), 0, "sample",
                       "--sample worst: state %d has no sample with a closest pass or a "
                       "collision yet (pending, failed or undetermined)", state);
    }
    *sample = q.worst;
    return st;
}

static jt_status run_view(const view_args *c, int state, const jt_gltf_opts *opts, jt_error *err)
{
    jt_gltf_opts own = *opts;
    const jt_gltf_opts *o = &own;
    jt_sink sink = cli_warning_sink();
    jt_run_data_opts ro = {
        .load_meshes = true, .helicopter = c->helicopter, .result_set = c->name, .sink = &sink};
    jt_run_data *d = NULL;
    jt_status st = jt_run_data_open(c->run, &ro, &d, err);
    int series = -1;
    st = st == JT_OK ? jt_run_data_find_series(d, c->series, &series, err) : st;
    if (st == JT_OK && c->sample != NULL && strcmp(c->sample, "worst") == 0) {
        st = worst_sample(d, series, state, &own.sample, err);
    }
    char out[4096];
    if (st == JT_OK && c->output == NULL) {
        st = default_output(d, series, state, o->sample, out, sizeof out, err);
    } else if (st == JT_OK) {
        st = cli_copy(out, sizeof out, c->output, err);
    }
    jt_gltf_info info;
    st = st == JT_OK ? jt_view_gltf(d, series, state, out, o, &info, err) : st;
    if (st == JT_OK) {
        if (o->sample >= 0) {
            printf("sample %d of state %d\n", o->sample, state);
        }
        print_info(out, &info);
    }
    jt_run_data_close(d);
    return st;
}

int cmd_view(int argc, char **argv)
{
    view_args c;
    int rc = parse_args(argc, argv, &c);
    if (rc != EXIT_OK) {
        return rc < 0 ? EXIT_OK : rc;
    }
    int state = 0;
    jt_gltf_opts o;
    rc = parse_opts(&c, &state, &o);
    if (rc != EXIT_OK) {
        return rc;
    }
    jt_error err = {0};
    return run_view(&c, state, &o, &err) == JT_OK ? EXIT_OK : cli_report(&err);
}
