/* jettison distance A B POSES: the exact distance, margin or collision answer between two meshes
 * at each pose of B in A's frame listed in a text file, one output line per pose.
 *
 * The whole poses file is parsed and validated, and every query run, before anything is
 * printed: a bad line (or a failed query) leaves stdout empty, never half a table. Poses are
 * kept in memory (a few hundred bytes each), which bounds nothing a user would list by hand
 * or by script. The queries go through one tracker in the file's order: the poses of a
 * trajectory are each answered from the front the previous one left (the same answers). */
#include "cli.h"

#include "jettison/clearance.h"
#include "jettison/units.h"

#include <stdlib.h>
#include <string.h>

static const char distance_help[] =
    "Usage: jettison distance A B POSES [--margin M | --collide-only] [--scale S]\n"
    "\n"
    "Loads meshes A and B (STL, OBJ, PLY, glTF, ...) and, for each pose of B in A's frame\n"
    "listed in the text file POSES (p_A = R p_B + t), prints one line to stdout:\n"
    "  collides distance ax ay az bx by bz triA triB\n"
    "the exact minimum distance (m; 0 when the surfaces touch or one body is inside a closed\n"
    "part of the other), the closest points on A and on B (A's frame, m) and the triangles\n"
    "they lie on as 0-based facet indices in their files (-1: none). Numbers have 17\n"
    "significant digits; collides is 0 or 1.\n"
    "\n"
    "POSES holds one pose a line, 7 or 12 numbers separated by blanks:\n"
    "  x y z qw qx qy qz                        unit quaternion (scalar first, to 1e-6)\n"
    "  x y z r00 r01 r02 r10 r11 r12 r20 r21 r22  row-major rotation (to 1e-6)\n"
    "'#' starts a comment; blank lines are skipped.\n"
    "\n"
    "  --margin M      (m, or with a unit: 50mm) prefix each line with 'within' (0 or 1): is\n"
    "                  the distance below M? Beyond M the line is\n"
    "                  '0 0 inf nan nan nan nan nan nan -1 -1'\n"
    "  --collide-only  print 'collides triA triB' only (stops at the first touching pair)\n"
    "  --scale S       the files' unit: a length (mm, in, 0.001) in metres; default m\n"
    "\n"
    "Exit codes: 2 bad command line, 3 a file cannot be read, 4 a mesh or POSES is malformed\n"
    "(the message names POSES:LINE:COLUMN); nothing is printed to stdout on error.\n";

typedef struct distance_args {
    const char *a, *b, *poses, *margin, *scale;
    bool collide_only;
} distance_args;

typedef enum out_kind { OUT_DISTANCE, OUT_WITHIN, OUT_COLLIDE } out_kind;

/* One pose's answer, as printed. */
typedef struct answer {
    bool within;
    jt_clear_result r;
} answer;

static int parse_args(int argc, char **argv, distance_args *d)
{
    cli_args a = {.argc = argc, .i = 1, .argv = argv, .command = "distance"};
    const char *arg, *v = NULL;
    const char *pos[4] = {NULL, NULL, NULL, NULL};
    int n_pos = 0;
    while (cli_next(&a, &arg)) {
        int r = 0;
        if (cli_is_help(arg)) {
            fputs(distance_help, stdout);
            return -1;
        }
        if ((r = cli_option(&a, arg, "--margin", &v)) > 0) {
            d->margin = v;
        } else if (r == 0 && (r = cli_option(&a, arg, "--scale", &v)) > 0) {
            d->scale = v;
        } else if (r < 0) {
            return cli_usage_error("distance", "%s needs a value", arg);
        } else if (strcmp(arg, "--collide-only") == 0) {
            d->collide_only = true;
        } else if (arg[0] == '-' && arg[1] != '\0') {
            return cli_usage_error("distance", "unknown option '%s'", arg);
        } else if (n_pos == 3) {
            return cli_usage_error("distance", "unexpected argument '%s'", arg);
        } else {
            pos[n_pos++] = arg;
        }
    }
    if (n_pos < 3) {
        return cli_usage_error("distance", "expected two mesh files A B and a POSES file");
    }
    d->a = pos[0];
    d->b = pos[1];
    d->poses = pos[2];
    if (d->margin != NULL && d->collide_only) {
        return cli_usage_error("distance", "give --margin or --collide-only, not both");
    }
    return EXIT_OK;
}

/* A scale is a bare number (metres per unit) or a length unit's name (as mesh info). */
static jt_status parse_scale(const jt_units *u, const char *text, double *out, jt_error *err)
{
    if (cli_parse_number(text, out)) {
        return *out > 0 ? JT_OK
                        : jt_fail(err, JT_ERR_USAGE, "", 0, "--scale",
                                  "expected a positive scale, got %s", text);
    }
    jt_status st = jt_units_convert(u, 1.0, text, "m", out, err);
    if (st != JT_OK) {
        err->status = JT_ERR_USAGE;
        jt_error_locate(err, "", 0, "--scale");
    }
    return st != JT_OK ? JT_ERR_USAGE : JT_OK;
}

static jt_status parse_margin(const jt_units *u, const char *text, double *out, jt_error *err)
{
    jt_status st = jt_units_parse(u, text, "m", "m", out, err);
    if (st != JT_OK) {
        err->status = JT_ERR_USAGE;
        jt_error_locate(err, "", 0, "--margin");
        return JT_ERR_USAGE;
    }
    if (!isfinite(*out) || *out <= 0) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "--margin",
                       "expected a positive finite length, got %s", text);
    }
    return JT_OK;
}

/* ---- queries and printing ---- */

static jt_status query_pose(jt_clear_tracker *t, const jt_pose *p, out_kind kind, double margin,
                            answer *ans, jt_error *err)
{
    jt_clear_opts o = jt_clear_opts_default();
    if (kind == OUT_COLLIDE) {
        o.mode = JT_QUERY_COLLIDE;
        return jt_clear_tracker_query(t, p, &o, &ans->r, err);
    }
    if (kind == OUT_WITHIN) {
        o.mode = JT_QUERY_WITHIN;
        o.margin = margin;
        jt_status st = jt_clear_tracker_query(t, p, &o, &ans->r, err);
        ans->within = st == JT_OK && ans->r.within;
        if (st != JT_OK || !ans->within) {
            return st;
        }
        /* within: the exact answer, its search bounded from the start by the witness pair */
        jt_clear_opts d = jt_clear_opts_default();
        if (ans->r.tri_a >= 0 && ans->r.tri_b >= 0) {
            d.seed_tri_a = ans->r.tri_a;
            d.seed_tri_b = ans->r.tri_b;
        }
        return jt_clear_tracker_query(t, p, &d, &ans->r, err);
    }
    return jt_clear_tracker_query(t, p, &o, &ans->r, err);
}

/* %.17g, with NaN always "nan" (printf may say "-nan") and infinities "inf"/"-inf". */
static void print_number(double x)
{
    if (isnan(x)) {
        fputs(" nan", stdout);
    } else {
        printf(" %.17g", x);
    }
}

static int facet_of(const jt_mesh *m, int tri)
{
    return tri >= 0 ? jt_mesh_triangle_facet(m, tri) : -1;
}

static void print_answer(const jt_mesh *a, const jt_mesh *b, const answer *ans, out_kind kind)
{
    const jt_clear_result *r = &ans->r;
    if (kind == OUT_COLLIDE) {
        printf("%d %d %d\n", r->colliding ? 1 : 0, facet_of(a, r->tri_a), facet_of(b, r->tri_b));
        return;
    }
    if (kind == OUT_WITHIN) {
        if (!ans->within) {
            fputs("0 0 inf nan nan nan nan nan nan -1 -1\n", stdout);
            return;
        }
        fputs("1 ", stdout);
    }
    printf("%d", r->colliding ? 1 : 0);
    print_number(r->distance);
    const jt_vec3 pts[2] = {r->point_a, r->point_b};
    for (int k = 0; k < 2; k++) {
        print_number(pts[k].x);
        print_number(pts[k].y);
        print_number(pts[k].z);
    }
    printf(" %d %d\n", facet_of(a, r->tri_a), facet_of(b, r->tri_b));
}

static jt_status run_distance(const distance_args *d, jt_error *err)
{
    jt_units *u = NULL;
    jt_mesh *a = NULL, *b = NULL;
    jt_poses poses = {0};
    jt_clear_tracker *tracker = NULL;
    answer *ans = NULL;
    jt_mesh_opts opts = jt_mesh_opts_default();
    opts.sink = cli_warning_sink();
    double margin = 0;
    out_kind kind = d->collide_only ? OUT_COLLIDE : (d->margin != NULL ? OUT_WITHIN : OUT_DISTANCE);
    jt_status st = JT_OK;
    if (d->scale != NULL || d->margin != NULL) {
        st = jt_units_create(&u, err);
    }
    if (st == JT_OK && d->scale != NULL) {
        st = parse_scale(u, d->scale, &opts.scale, err);
    }
    if (st == JT_OK && d->margin != NULL) {
        st = parse_margin(u, d->margin, &margin, err);
    }
    if (st == JT_OK) {
        st = jt_poses_load(d->poses, &poses, err);
    }
    if (st == JT_OK) {
        st = jt_mesh_load(d->a, &opts, &a, err);
    }
    if (st == JT_OK) {
        st = jt_mesh_load(d->b, &opts, &b, err);
    }
    if (st == JT_OK) {
        st = jt_clear_tracker_create(a, b, &tracker, err);
    }
    if (st == JT_OK) {
        ans = calloc((size_t)poses.n, sizeof *ans);
        if (ans == NULL) {
            st = jt_fail(err, JT_ERR_NOMEM, "", 0, "", "out of memory for %d answers", poses.n);
        }
    }
    for (int i = 0; st == JT_OK && i < poses.n; i++) {
        st = query_pose(tracker, &poses.p[i].pose, kind, margin, &ans[i], err);
        if (st != JT_OK) {
            jt_error_locate(err, d->poses, poses.p[i].line, "pose");
        }
    }
    if (st == JT_OK) {
        for (int i = 0; i < poses.n; i++) {
            print_answer(a, b, &ans[i], kind);
        }
        if (fflush(stdout) != 0 || ferror(stdout)) {
            st = jt_fail(err, JT_ERR_IO, "", 0, "", "cannot write the results to stdout");
        }
    }
    free(ans);
    jt_clear_tracker_destroy(tracker);
    jt_poses_free(&poses);
    jt_mesh_destroy(b);
    jt_mesh_destroy(a);
    jt_units_destroy(u);
    return st;
}

int cmd_distance(int argc, char **argv)
{
    if (argc < 2) {
        fputs(distance_help, stderr);
        return EXIT_USAGE;
    }
    distance_args d = {0};
    int rc = parse_args(argc, argv, &d);
    if (rc != EXIT_OK) {
        return rc < 0 ? EXIT_OK : rc;
    }
    jt_error err = {0};
    jt_status st = run_distance(&d, &err);
    return st == JT_OK ? EXIT_OK : cli_report(&err);
}
