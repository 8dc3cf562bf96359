/* The fuselage's potential flow by constant-strength source panels (Hess & Smith), and its
 * difference vector at a point (docs/estimate-panel.md).
 *
 * Build: the panels from the mesh's closed parts, the influence matrix A_ij = n_i . v_j(c_i)
 * (A_ii = 1/2, the limit from outside), one LU (dgetrf) and one solve (dgetrs) for the three
 * unit freestreams; only the three source vectors are kept, the matrix is freed. A query sums
 * the panels' velocities at the point, weighted by the three solutions: a 3x3 matrix W, so the
 * disturbance of any freestream u is W u, exactly linear. */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */

#include "jettison/panel.h"

#include "core/util.h"
#include "estimate/panel_impl.h"

#include <lapacke.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

jt_panel_opts jt_panel_opts_default(void)
{
    return (jt_panel_opts){.parts = NULL, .n_parts = 0, .max_panels = 12000, .far_ratio = 10.0};
}

static double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Whether part `part` is selected by opts. */
static bool selected(const jt_panel_opts *o, int part)
{
    if (o->parts == NULL) {
        return true;
    }
    for (int i = 0; i < o->n_parts; i++) {
        if (o->parts[i] == part) {
            return true;
        }
    }
    return false;
}

/* A panel method needs a closed, manifold, consistently oriented surface: an open edge lets the
 * flow through, a misoriented one puts sources on the wrong side. */
static jt_status check_part(const jt_mesh_part *p, jt_error *err)
{
    if (p->open_edges > 0 || p->nonmanifold_edges > 0 || p->misoriented_edges > 0) {
        return jt_fail(err, JT_ERR_INPUT, p->path, 0, p->name,
                       "part '%s' has %d open, %d non-manifold and %d misoriented edges: the "
                       "panel method needs a closed, consistently oriented surface (0, 0, 0)",
                       p->name, p->open_edges, p->nonmanifold_edges, p->misoriented_edges);
    }
    return JT_OK;
}

static jt_status check_parts(const jt_mesh *m, const jt_panel_opts *o, int *count, jt_error *err)
{
    int parts = jt_mesh_part_count(m);
    for (int i = 0; i < o->n_parts && o->parts != NULL; i++) {
        if (o->parts[i] < 0 || o->parts[i] >= parts) {
            return jt_fail(err, JT_ERR_USAGE, "", 0, "parts", "part index %d: expected 0 to %d",
                           o->parts[i], parts - 1);
        }
    }
    *count = 0;
    for (int i = 0; i < parts; i++) {
        if (selected(o, i)) {
            jt_status st = check_part(jt_mesh_get_part(m, i), err);
            if (st != JT_OK) {
                return st;
            }
        }
    }
    int nt = jt_mesh_triangle_count(m);
    for (int i = 0; i < nt; i++) {
        *count += selected(o, jt_mesh_triangle_part(m, i));
    }
    return JT_OK;
}

/* Copies the selected triangles; flips every part whose signed volume is negative. */
static jt_status collect_panels(const jt_mesh *m, const jt_panel_opts *o, jt_panel *p,
                                jt_error *err)
{
    int parts = jt_mesh_part_count(m), nt = jt_mesh_triangle_count(m), k = 0;
    const int *tri = jt_mesh_triangles(m);
    double *vol = calloc((size_t)parts, sizeof *vol);
    if (vol == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "out of memory");
    }
    for (int i = 0; i < nt; i++) {
        int part = jt_mesh_triangle_part(m, i);
        if (!selected(o, part)) {
            continue;
        }
        jt_tri_panel *t = &p->t[k++];
        for (int c = 0; c < 3; c++) {
            t->q[c] = jt_mesh_vertex(m, tri[3 * i + c]);
        }
        vol[part] += jt_vec3_dot(t->q[0], jt_vec3_cross(t->q[1], t->q[2])) / 6.0;
    }
    for (int i = 0, j = 0; i < nt; i++) {
        int part = jt_mesh_triangle_part(m, i);
        if (!selected(o, part)) {
            continue;
        }
        jt_tri_panel *t = &p->t[j++];
        if (vol[part] < 0) {
            jt_vec3 s = t->q[1];
            t->q[1] = t->q[2];
            t->q[2] = s;
        }
        jt_tri_panel_init(t);
    }
    for (int i = 0; i < parts; i++) {
        if (selected(o, i) && vol[i] < 0) {
            const jt_mesh_part *mp = jt_mesh_get_part(m, i);
            jt_warn(&o->sink, mp->path, 0, mp->name,
                    "part '%s' is inside out (volume %.6g m3): its normals were flipped", mp->name,
                    vol[i]);
            p->rep.flipped_parts++;
        }
        p->rep.volume += selected(o, i) ? fabs(vol[i]) : 0.0;
    }
    free(vol);
    return JT_OK;
}

/* Column j of A: panel j's normal velocity at every centroid (columns are contiguous). */
static void assemble(const jt_panel *p, double *A)
{
    int n = p->n;
    double far = p->far_ratio;
#pragma omp parallel for schedule(static)
    for (int j = 0; j < n; j++) {
        double *col = A + (size_t)j * (size_t)n;
        for (int i = 0; i < n; i++) {
            double om;
            col[i] =
                i == j ? 0.5 : jt_vec3_dot(p->t[i].n, jt_tri_source(&p->t[j], p->t[i].c, far, &om));
        }
    }
}

static jt_status solve(jt_panel *p, double *A, jt_error *err)
{
    int n = p->n;
    lapack_int *ipiv = malloc((size_t)n * sizeof *ipiv);
    if (ipiv == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "out of memory for %d pivots", n);
    }
    for (int j = 0; j < n; j++) {
        p->sigma[j] = -p->t[j].n.x;
        p->sigma[(size_t)n + j] = -p->t[j].n.y;
        p->sigma[2 * (size_t)n + j] = -p->t[j].n.z;
    }
    double t0 = now_seconds();
    lapack_int info = LAPACKE_dgetrf(LAPACK_COL_MAJOR, n, n, A, n, ipiv);
    if (info == 0) {
        info = LAPACKE_dgetrs(LAPACK_COL_MAJOR, 'N', n, 3, A, n, ipiv, p->sigma, n);
    }
    p->rep.seconds_factor = now_seconds() - t0;
    free(ipiv);
    if (info != 0) {
        return jt_fail(err, JT_ERR_NUMERIC, "", 0, "",
                       "the influence matrix of %d panels is "
                       "singular (LAPACK info %d): coincident or overlapping panels?",
                       n, (int)info);
    }
    return JT_OK;
}

/* The velocity the three unit solutions induce at point x: column k of *w; *omega the solid
 * angle of the whole surface (0 outside, -4 pi inside). skip: a panel to treat as the one x
 * lies on (normal part 1/2), or -1. */
static jt_mat3 induced(const jt_panel *p, jt_vec3 x, int skip, double *omega)
{
    double w[3][3] = {{0}}, om_sum = 0;
    for (int j = 0; j < p->n; j++) {
        double om;
        jt_vec3 v = jt_tri_source(&p->t[j], x, j == skip ? 0.0 : p->far_ratio, &om);
        om_sum += om;
        for (int k = 0; k < 3; k++) {
            double s = p->sigma[(size_t)k * (size_t)p->n + j];
            w[0][k] += s * v.x;
            w[1][k] += s * v.y;
            w[2][k] += s * v.z;
        }
    }
    *omega = om_sum;
    jt_mat3 m;
    memcpy(m.m, w, sizeof w);
    return m;
}

/* The checks of the report: net source and, at up to 256 centroids spread over the surface,
 * the normal velocity left by the solve. */
static void check_solution(jt_panel *p)
{
    int n = p->n, stride = n > 256 ? n / 256 : 1;
    for (int k = 0; k < 3; k++) {
        double q = 0;
        for (int j = 0; j < n; j++) {
            q += p->sigma[(size_t)k * (size_t)n + j] * p->t[j].area;
        }
        p->rep.net_source[k] = q / p->rep.area;
    }
    for (int i = 0; i < n; i += stride) {
        double om;
        jt_mat3 w = induced(p, p->t[i].c, i, &om);
        for (int k = 0; k < 3; k++) {
            jt_vec3 u = {k == 0, k == 1, k == 2};
            jt_vec3 v = jt_vec3_add(u, (jt_vec3){w.m[0][k], w.m[1][k], w.m[2][k]});
            p->rep.max_normal[k] = fmax(p->rep.max_normal[k], fabs(jt_vec3_dot(v, p->t[i].n)));
        }
    }
}

static jt_status alloc_panels(jt_panel *p, int n, jt_error *err)
{
    p->n = n;
    p->t = calloc((size_t)n, sizeof *p->t);
    p->sigma = jt_alloc_doubles(3 * (size_t)n);
    if (p->t == NULL || p->sigma == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "out of memory for %d panels", n);
    }
    return JT_OK;
}

static void fill_geometry_report(jt_panel *p)
{
    p->rep.panels = p->n;
    for (int j = 0; j < p->n; j++) {
        p->rep.area += p->t[j].area;
        p->rep.max_diameter = fmax(p->rep.max_diameter, p->t[j].diameter);
    }
}

static jt_status build_solution(jt_panel *p, jt_error *err)
{
    double *A = jt_alloc_doubles((size_t)p->n * (size_t)p->n);
    if (A == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "",
                       "out of memory for the %d x %d influence "
                       "matrix (%.3g GB)",
                       p->n, p->n, 8e-9 * (double)p->n * (double)p->n);
    }
    double t0 = now_seconds();
    assemble(p, A);
    p->rep.seconds_assemble = now_seconds() - t0;
    jt_status st = solve(p, A, err);
    free(A);
    if (st == JT_OK) {
        check_solution(p);
    }
    return st;
}

jt_status jt_panel_build(const jt_mesh *m, const jt_panel_opts *opts, jt_panel **out, jt_error *err)
{
    *out = NULL;
    jt_panel_opts o = opts != NULL ? *opts : jt_panel_opts_default();
    int n = 0;
    jt_status st = check_parts(m, &o, &n, err);
    if (st != JT_OK) {
        return st;
    }
    if (n == 0 || n > o.max_panels) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "max_panels",
                       "%d panels: expected 1 to %d "
                       "(a dense influence matrix of %.3g GB); give the panel method a coarser "
                       "mesh of the same surface",
                       n, o.max_panels, 8e-9 * (double)n * (double)n);
    }
    jt_panel *p = calloc(1, sizeof *p);
    if (p == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "out of memory");
    }
    p->far_ratio = o.far_ratio;
    st = alloc_panels(p, n, err);
    if (st == JT_OK) {
        st = collect_panels(m, &o, p, err);
    }
    if (st == JT_OK) {
        fill_geometry_report(p);
        st = build_solution(p, err);
    }
    if (st != JT_OK) {
        jt_panel_destroy(p);
        return st;
    }
    *out = p;
    return JT_OK;
}

void jt_panel_destroy(jt_panel *p)
{
    if (p != NULL) {
        free(p->t);
        free(p->sigma);
        free(p);
    }
}

const jt_panel_report *jt_panel_get_report(const jt_panel *p)
{
    return &p->rep;
}

jt_mat3 jt_panel_induced(const jt_panel *p, jt_vec3 x, double *omega)
{
    return induced(p, x, -1, omega);
}

jt_status jt_panel_disturbance(const jt_panel *p, jt_vec3 point, jt_mat3 *w, jt_error *err)
{
    double om;
    *w = induced(p, point, -1, &om);
    /* the surface seen from inside subtends -4 pi (the side its normals point away from) */
    if (om < -2.0 * JT_PI) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "point",
                       "(%g, %g, %g) m is inside the body "
                       "(the surface subtends %.3g sr there: expected 0 outside)",
                       point.x, point.y, point.z, om);
    }
    return JT_OK;
}

jt_status jt_panel_velocity(const jt_panel *p, jt_vec3 inflow_body, jt_vec3 point, jt_vec3 *v,
                            jt_error *err)
{
    jt_mat3 w;
    jt_status st = jt_panel_disturbance(p, point, &w, err);
    *v = jt_vec3_add(inflow_body, jt_mat3_apply(w, inflow_body));
    return st;
}

jt_status jt_panel_difference_vector(const jt_panel *p, jt_vec3 point, double alpha_deg,
                                     double beta_deg, jt_vec3 *dv, jt_error *err)
{
    jt_mat3 w;
    jt_status st = jt_panel_disturbance(p, point, &w, err);
    *dv = jt_vec3_scale(jt_mat3_apply(w, jt_dir_from_angles_deg(alpha_deg, beta_deg)), -1.0);
    return st;
}
