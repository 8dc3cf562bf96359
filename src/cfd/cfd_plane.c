/* A 2D mesh's plane (docs/cfd.md, "2D meshes"). OpenFOAM runs a 2D case on a mesh one cell
 * thick whose front and back are `empty` patches: the flow has no component along their
 * normal, so an angle pair whose freestream has one cannot be run on it (OpenFOAM would drop
 * that component, and the polar would hold a flow that was never computed).
 *
 * The normal is told from the points: a mesh extruded along a CFD axis has all its points on
 * two planes normal to it. The points file is read as OpenFOAM writes it, ASCII or binary,
 * plain or gzip-compressed (zlib's gz functions read both). */
#define _XOPEN_SOURCE 700 /* PATH_MAX */
#include "cfd/cfd_impl.h"
#include "cfd/foam_dict.h"
#include "cfd/foam_source.h"

#include "core/util.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The points file's whole text (points, else points.gz), malloc'd into *out. */
static jt_status read_points_file(const char *mesh_dir, char *path, size_t size, char **out,
                                  size_t *len, jt_error *err)
{
    jt_pathf(path, size, "%s/constant/polyMesh/points", mesh_dir);
    if (!jt_path_is_file(path)) {
        jt_pathf(path, size, "%s/constant/polyMesh/points.gz", mesh_dir);
    }
    return jt_foam_read_any(path, out, len, err);
}

/* Per CFD axis, the points' least and largest coordinates and whether every point lies within
 * tol of one or the other, from the list after the header: "N ( (x y z) ... )" in ASCII, or
 * N x 3 doubles after "N (" in binary. */
typedef struct point_planes {
    double lo[3], hi[3];
    bool two_planes[3];
} point_planes;

/* The header's end and whether it says "format binary" (the header holds no braces). */
static const char *header_end(const char *text, bool *binary)
{
    const char *h = strstr(text, "FoamFile"), *close = h != NULL ? strchr(h, '}') : NULL;
    const char *f = h != NULL ? strstr(h, "format") : NULL;
    const char *b = f != NULL ? strstr(f, "binary") : NULL;
    *binary = close != NULL && b != NULL && b < close;
    return close != NULL ? close + 1 : text;
}

/* The list's coordinates: ASCII "(x y z)" groups or raw doubles, into xyz[3 n]. */
static jt_status read_coordinates(const char *path, const char *open, const char *text_end,
                                  bool binary, long n, double *xyz, jt_error *err)
{
    if (binary) {
        if ((size_t)(text_end - (open + 1)) < (size_t)n * 24 || open[1 + n * 24] != ')') {
            return jt_fail(err, JT_ERR_FORMAT, path, 0, "", "%ld binary points announced: "
                           "expected %ld doubles and ')'", n, 3 * n);
        }
        memcpy(xyz, open + 1, (size_t)n * 24); /* OpenFOAM writes the machine's doubles */
        return JT_OK;
    }
    const char *q = open + 1;
    for (long i = 0; i < 3 * n; i++) {
        while (*q == ' ' || *q == '\t' || *q == '\n' || *q == '\r' || *q == '(' || *q == ')') {
            q++;
        }
        char *end;
        xyz[i] = strtod(q, &end);
        if (end == q || !isfinite(xyz[i])) {
            return jt_fail(err, JT_ERR_FORMAT, path, 0, "", "point %ld: expected (x y z)", i / 3);
        }
        q = end;
    }
    return JT_OK;
}

static jt_status scan_points(const char *path, const char *text, size_t len, point_planes *pp,
                             jt_error *err)
{
    bool binary = false;
    const char *p = header_end(text, &binary);
    while (*p != '\0' && !(*p >= '0' && *p <= '9')) { /* past the comments to the count */
        p += *p == '/' && p[1] == '/' ? strcspn(p, "\n") : 1;
    }
    char *end;
    long n = strtol(p, &end, 10);
    const char *open = end != p ? strchr(end, '(') : NULL;
    if (open == NULL || n < 1 || n > LONG_MAX / 24) {
        return jt_fail(err, JT_ERR_FORMAT, path, 0, "",
                       "expected the point count and a list '( ... )'");
    }
    double *xyz = calloc(3 * (size_t)n, sizeof *xyz); /* zeroed: clang-tidy's analyser */
    if (xyz == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, path, 0, "", "out of memory for %ld points", n);
    }
    jt_status st = read_coordinates(path, open, text + len, binary, n, xyz, err);
    if (st != JT_OK) {
        free(xyz);
        return st;
    }
    for (int a = 0; a < 3; a++) {
        pp->lo[a] = INFINITY, pp->hi[a] = -INFINITY;
        for (long i = 0; i < n; i++) {
            pp->lo[a] = fmin(pp->lo[a], xyz[3 * i + a]);
            pp->hi[a] = fmax(pp->hi[a], xyz[3 * i + a]);
        }
    }
    double extent = 0.0;
    for (int a = 0; a < 3; a++) {
        extent = fmax(extent, pp->hi[a] - pp->lo[a]);
    }
    double tol = 1e-6 * extent; /* ASCII points have six significant digits */
    for (int a = 0; a < 3; a++) {
        bool two = pp->hi[a] - pp->lo[a] > tol;
        for (long i = 0; two && i < n; i++) {
            double x = xyz[3 * i + a];
            two = fabs(x - pp->lo[a]) <= tol || fabs(x - pp->hi[a]) <= tol;
        }
        pp->two_planes[a] = two;
    }
    free(xyz);
    return JT_OK;
}

static jt_status refuse_pair(const jt_cfd_case_def *c, char axis, jt_error *err)
{
    return jt_fail(err, JT_ERR_INPUT, c->where, c->line, "cfd.angles",
                   "alpha %g, beta %g deg gives the freestream a component along CFD %c, "
                   "normal to the 2D mesh's plane (its empty patches): OpenFOAM would drop it; "
                   "only pairs whose flow lies in the plane can be run on this mesh",
                   c->alpha_deg, c->beta_deg, axis);
}

jt_status jt_cfd_check_plane(const jt_cfd_job *job, const jt_foam_patch *p, int n,
                             jt_error *err)
{
    bool two_d = false;
    for (int i = 0; i < n; i++) {
        two_d = two_d || strcmp(p[i].type, "empty") == 0;
    }
    if (!two_d) {
        return JT_OK;
    }
    char path[PATH_MAX], *text = NULL;
    size_t len = 0;
    point_planes pp;
    jt_status st = read_points_file(job->mesh_dir, path, sizeof path, &text, &len, err);
    st = st == JT_OK ? scan_points(path, text, len, &pp, err) : st;
    free(text);
    if (st != JT_OK) {
        return st;
    }
    if (!pp.two_planes[0] && !pp.two_planes[1] && !pp.two_planes[2]) {
        return jt_fail(err, JT_ERR_INPUT, path, 0, "", "the mesh has empty patches (2D) but its "
                       "points do not lie on two planes normal to a CFD axis: Jettison cannot "
                       "tell which angle pairs lie in its plane; extrude the mesh along x, y or z");
    }
    for (int i = 0; i < job->n_cases; i++) {
        const jt_cfd_case_def *c = &job->cases[i];
        const double u[3] = {c->u_cfd.x, c->u_cfd.y, c->u_cfd.z};
        for (int a = 0; a < 3; a++) {
            if (pp.two_planes[a] && fabs(u[a]) > 1e-9 * job->speed) {
                return refuse_pair(c, (char)('x' + a), err);
            }
        }
    }
    return JT_OK;
}
