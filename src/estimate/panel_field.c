/* The panel method's disturbance matrix W tabulated on a lattice (include/jettison/panel.h,
 * docs/estimate-panel.md "The field along a flight"): built once, then a trilinear lookup of the
 * nine entries where the cell is far enough from the surface, the direct sum elsewhere.
 *
 * Build: (1) every node's distance to the surface (to the nearest panel); (2) a cell is a
 * candidate when that distance at one of its nodes, less half the cell's diagonal, leaves its
 * centre more than near_cells diagonals from the surface; (3) W at the candidates' nodes, each
 * node on its own (the same sum whatever the thread count); (4) a candidate with a node inside
 * the body (then all of it is inside: it does not reach the surface) is not tabulated. */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */

#include "jettison/panel.h"

#include "core/util.h"
#include "estimate/panel_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

enum { CELL_DIRECT = 0, CELL_TABLE = 1, CELL_INSIDE = 2 };

struct jt_panel_field {
    const jt_panel *p;
    jt_vec3 lo, h; /* the box's low corner and the nodes' spacing per axis (m) */
    int n[3];
    double *w;             /* 9 per node, row-major W */
    unsigned char *inside; /* per node */
    unsigned char *tab;    /* per cell: CELL_DIRECT, CELL_TABLE or CELL_INSIDE */
    jt_panel_field_report rep;
};

jt_panel_field_opts jt_panel_field_opts_default(void)
{
    return (jt_panel_field_opts){.spacing = 0.15, .near_cells = 2.0, .max_nodes = 2000000};
}

static double wall_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static long node_index(const jt_panel_field *f, int i, int j, int k)
{
    return ((long)k * f->n[1] + j) * f->n[0] + i;
}

static long cell_index(const jt_panel_field *f, int i, int j, int k)
{
    return ((long)k * (f->n[1] - 1) + j) * (f->n[0] - 1) + i;
}

static jt_vec3 node_point(const jt_panel_field *f, long id)
{
    int i = (int)(id % f->n[0]), j = (int)(id / f->n[0] % f->n[1]),
        k = (int)(id / ((long)f->n[0] * f->n[1]));
    return (jt_vec3){f->lo.x + i * f->h.x, f->lo.y + j * f->h.y, f->lo.z + k * f->h.z};
}

static double segment_distance(jt_vec3 x, jt_vec3 a, jt_vec3 b)
{
    jt_vec3 ab = jt_vec3_sub(b, a);
    double t = jt_vec3_dot(jt_vec3_sub(x, a), ab) / jt_vec3_dot(ab, ab);
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    return jt_vec3_dist(x, jt_vec3_add(a, jt_vec3_scale(ab, t)));
}

/* The distance from x to the flat triangle t: to its plane where x projects inside it, else to
 * the nearest of its edges. */
static double triangle_distance(const jt_tri_panel *t, jt_vec3 x)
{
    double h = jt_vec3_dot(jt_vec3_sub(x, t->q[0]), t->n);
    jt_vec3 p = jt_vec3_sub(x, jt_vec3_scale(t->n, h));
    bool inside = true;
    for (int e = 0; e < 3; e++) { /* p left of each edge, seen along n (counter-clockwise) */
        jt_vec3 a = t->q[e], b = t->q[(e + 1) % 3];
        inside = inside && jt_vec3_dot(jt_vec3_cross(jt_vec3_sub(b, a), jt_vec3_sub(p, a)),
                                       t->n) >= 0;
    }
    if (inside) {
        return fabs(h);
    }
    return fmin(segment_distance(x, t->q[0], t->q[1]),
                fmin(segment_distance(x, t->q[1], t->q[2]), segment_distance(x, t->q[2], t->q[0])));
}

/* The distance from x to the surface: the nearest centroid bounds it from above, so only the
 * panels whose centroid distance less their circumradius is below that bound can be nearer. */
static double surface_distance(const jt_panel *p, const double *radius, jt_vec3 x)
{
    double upper = INFINITY, d = INFINITY;
    for (int j = 0; j < p->n; j++) {
        upper = fmin(upper, jt_vec3_dist(x, p->t[j].c));
    }
    for (int j = 0; j < p->n; j++) {
        if (jt_vec3_dist(x, p->t[j].c) - radius[j] <= upper) {
            d = fmin(d, triangle_distance(&p->t[j], x));
        }
    }
    return d;
}

static jt_status check_opts(const jt_panel_field_opts *o, int n[3], jt_error *err)
{
    double lo[3] = {o->lo.x, o->lo.y, o->lo.z}, hi[3] = {o->hi.x, o->hi.y, o->hi.z};
    if (!(o->spacing > 0) || !isfinite(o->spacing) || !(o->near_cells >= 0)) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "spacing",
                       "expected a lattice spacing > 0 (got %g m) and near_cells >= 0 (got %g)",
                       o->spacing, o->near_cells);
    }
    double count = 1;
    for (int a = 0; a < 3; a++) {
        if (!(hi[a] > lo[a]) || !isfinite(hi[a] - lo[a])) {
            return jt_fail(err, JT_ERR_INPUT, "", 0, "box",
                           "expected the lattice's box min < max along each axis (axis %d: "
                           "%g to %g m)", a, lo[a], hi[a]);
        }
        double cells = ceil((hi[a] - lo[a]) / o->spacing - 1e-9);
        count *= cells + 1;
        n[a] = count <= o->max_nodes ? (int)cells + 1 : 0;
    }
    if (count > o->max_nodes) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "spacing",
                       "the lattice would have %.3g nodes at %g m: expected at most %d "
                       "(a larger spacing or a smaller box)", count, o->spacing, o->max_nodes);
    }
    return JT_OK;
}

static jt_status alloc_field(jt_panel_field *f, long nodes, long cells, jt_error *err)
{
    f->w = jt_alloc_doubles(9 * (size_t)nodes);
    f->inside = calloc((size_t)nodes, 1);
    f->tab = calloc((size_t)cells, 1);
    if (f->w == NULL || f->inside == NULL || f->tab == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "out of memory for a lattice of %ld nodes",
                       nodes);
    }
    return JT_OK;
}

/* Steps (1) and (2): which cells are far enough from the surface to be interpolated. */
static void mark_candidates(jt_panel_field *f, const double *radius, double near_cells,
                            double *dist)
{
    long nodes = (long)f->n[0] * f->n[1] * f->n[2];
#pragma omp parallel for schedule(static)
    for (long id = 0; id < nodes; id++) {
        dist[id] = surface_distance(f->p, radius, node_point(f, id));
    }
    double diag = jt_vec3_norm(f->h);
    for (int k = 0; k + 1 < f->n[2]; k++) {
        for (int j = 0; j + 1 < f->n[1]; j++) {
            for (int i = 0; i + 1 < f->n[0]; i++) {
                double best = -INFINITY;
                for (int c = 0; c < 8; c++) {
                    best = fmax(best, dist[node_index(f, i + (c & 1), j + ((c >> 1) & 1),
                                                      k + (c >> 2))]);
                }
                f->tab[cell_index(f, i, j, k)] = best - 0.5 * diag > near_cells * diag;
            }
        }
    }
}

/* Whether node (i, j, k) is a corner of a candidate cell. */
static bool node_needed(const jt_panel_field *f, int i, int j, int k)
{
    for (int c = 0; c < 8; c++) {
        int ci = i - (c & 1), cj = j - ((c >> 1) & 1), ck = k - (c >> 2);
        if (ci >= 0 && cj >= 0 && ck >= 0 && ci + 1 < f->n[0] && cj + 1 < f->n[1] &&
            ck + 1 < f->n[2] && f->tab[cell_index(f, ci, cj, ck)]) {
            return true;
        }
    }
    return false;
}

/* Steps (3) and (4); and the cells wholly inside the body: every node inside and none within a
 * diagonal of the surface (so the cell does not reach it), marked CELL_INSIDE. */
static void tabulate(jt_panel_field *f, const double *dist)
{
    double diag = jt_vec3_norm(f->h);
    long nodes = (long)f->n[0] * f->n[1] * f->n[2];
#pragma omp parallel for schedule(dynamic, 64)
    for (long id = 0; id < nodes; id++) {
        int i = (int)(id % f->n[0]), j = (int)(id / f->n[0] % f->n[1]),
            k = (int)(id / ((long)f->n[0] * f->n[1]));
        double om = 0;
        jt_mat3 w = {{{0}}};
        /* a node off every candidate but at a cell's depth inside the body: only its solid
           angle is wanted (a cell wholly inside answers 0 without a sum) */
        if (node_needed(f, i, j, k) || dist[id] > diag) {
            w = jt_panel_induced(f->p, node_point(f, id), &om);
        }
        f->inside[id] = om < -2.0 * JT_PI;
        memcpy(f->w + 9 * id, w.m, sizeof w.m);
    }
    for (int k = 0; k + 1 < f->n[2]; k++) {
        for (int j = 0; j + 1 < f->n[1]; j++) {
            for (int i = 0; i + 1 < f->n[0]; i++) {
                unsigned char *t = &f->tab[cell_index(f, i, j, k)];
                bool all_in = true, deep = true;
                for (int c = 0; c < 8; c++) {
                    long id = node_index(f, i + (c & 1), j + ((c >> 1) & 1), k + (c >> 2));
                    *t = *t && !f->inside[id];
                    all_in = all_in && f->inside[id];
                    deep = deep && dist[id] > diag;
                }
                *t = all_in && deep ? CELL_INSIDE : *t;
                f->rep.tabulated += *t == CELL_TABLE;
            }
        }
    }
}

static jt_status fill(jt_panel_field *f, const jt_panel_field_opts *o, jt_error *err)
{
    long nodes = (long)f->n[0] * f->n[1] * f->n[2];
    f->rep.cells = (long)(f->n[0] - 1) * (f->n[1] - 1) * (f->n[2] - 1);
    jt_status st = alloc_field(f, nodes, f->rep.cells, err);
    double *radius = st == JT_OK ? jt_alloc_doubles((size_t)f->p->n) : NULL;
    double *dist = st == JT_OK ? jt_alloc_doubles((size_t)nodes) : NULL;
    if (st == JT_OK && (radius == NULL || dist == NULL)) {
        st = jt_fail(err, JT_ERR_NOMEM, "", 0, "", "out of memory for a lattice of %ld nodes",
                     nodes);
    }
    for (int j = 0; st == JT_OK && j < f->p->n; j++) {
        const jt_tri_panel *t = &f->p->t[j];
        radius[j] = fmax(jt_vec3_dist(t->q[0], t->c),
                         fmax(jt_vec3_dist(t->q[1], t->c), jt_vec3_dist(t->q[2], t->c)));
    }
    if (st == JT_OK) {
        mark_candidates(f, radius, o->near_cells, dist);
        tabulate(f, dist);
    }
    for (long id = 0; st == JT_OK && id < nodes; id++) {
        f->rep.nodes_inside += f->inside[id];
    }
    free(radius);
    free(dist);
    return st;
}

jt_status jt_panel_field_build(const jt_panel *p, const jt_panel_field_opts *opts,
                               jt_panel_field **out, jt_error *err)
{
    *out = NULL;
    jt_panel_field_opts o = opts != NULL ? *opts : jt_panel_field_opts_default();
    int n[3];
    jt_status st = check_opts(&o, n, err);
    if (st != JT_OK) {
        return st;
    }
    jt_panel_field *f = calloc(1, sizeof *f);
    if (f == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "out of memory");
    }
    double t0 = wall_seconds();
    *f = (jt_panel_field){.p = p, .lo = o.lo, .n = {n[0], n[1], n[2]}};
    f->h = (jt_vec3){(o.hi.x - o.lo.x) / (n[0] - 1), (o.hi.y - o.lo.y) / (n[1] - 1),
                     (o.hi.z - o.lo.z) / (n[2] - 1)};
    memcpy(f->rep.nodes, n, sizeof f->rep.nodes);
    st = fill(f, &o, err);
    f->rep.seconds = wall_seconds() - t0;
    if (st != JT_OK) {
        jt_panel_field_destroy(f);
        return st;
    }
    *out = f;
    return JT_OK;
}

void jt_panel_field_destroy(jt_panel_field *f)
{
    if (f != NULL) {
        free(f->w);
        free(f->inside);
        free(f->tab);
        free(f);
    }
}

const jt_panel_field_report *jt_panel_field_get_report(const jt_panel_field *f)
{
    return &f->rep;
}

/* The cell of x and x's place in it (0 to 1 per axis); false outside the box. */
static bool locate(const jt_panel_field *f, jt_vec3 x, int c[3], double u[3])
{
    double r[3] = {(x.x - f->lo.x) / f->h.x, (x.y - f->lo.y) / f->h.y, (x.z - f->lo.z) / f->h.z};
    for (int a = 0; a < 3; a++) {
        if (!(r[a] >= 0 && r[a] <= f->n[a] - 1)) {
            return false;
        }
        c[a] = (int)fmin(floor(r[a]), f->n[a] - 2); /* the far face belongs to the last cell */
        u[a] = r[a] - c[a];
    }
    return true;
}

bool jt_panel_field_tabulated(const jt_panel_field *f, jt_vec3 point)
{
    int c[3];
    double u[3];
    return locate(f, point, c, u) && f->tab[cell_index(f, c[0], c[1], c[2])] != CELL_DIRECT;
}

static void interpolate(const jt_panel_field *f, const int c[3], const double u[3], jt_mat3 *w)
{
    double acc[9] = {0};
    for (int corner = 0; corner < 8; corner++) {
        int di = corner & 1, dj = (corner >> 1) & 1, dk = corner >> 2;
        double wt = (di ? u[0] : 1 - u[0]) * (dj ? u[1] : 1 - u[1]) * (dk ? u[2] : 1 - u[2]);
        const double *node = f->w + 9 * node_index(f, c[0] + di, c[1] + dj, c[2] + dk);
        for (int e = 0; e < 9; e++) {
            acc[e] += wt * node[e];
        }
    }
    memcpy(w->m, acc, sizeof acc);
}

bool jt_panel_field_at(const jt_panel_field *f, jt_vec3 point, jt_mat3 *w)
{
    int c[3];
    double u[3];
    unsigned char t = locate(f, point, c, u) ? f->tab[cell_index(f, c[0], c[1], c[2])] : 0;
    if (t == CELL_TABLE) {
        interpolate(f, c, u, w);
        return true;
    }
    if (t == CELL_INSIDE) {
        *w = (jt_mat3){{{0}}};
        return false;
    }
    double om;
    *w = jt_panel_induced(f->p, point, &om);
    if (om < -2.0 * JT_PI) {
        *w = (jt_mat3){{{0}}};
        return false;
    }
    return true;
}
