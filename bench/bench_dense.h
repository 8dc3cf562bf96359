/* bench_clear's dense case (bench_clear --dense 300k | 1M): a smooth, multi-part helicopter
 * tessellated finely enough that its edges are a few centimetres, a 20k-triangle tank, the tank's
 * slide along the fuselage (each pose placed with jt_clear_query), and the independent count of
 * "near pairs" (triangle pairs within 1 mm of the exact distance) by a uniform hash grid.
 * Header-only, static functions, as bench_common.h; included by bench_clear.c after its gmesh
 * helpers (gmesh, gm_part, gm_tube, gm_caps, ellipsoid_ring, fin), which it uses.
 *
 * The helicopter (x aft from the nose, y right, z up, metres): a fuselage of super-ellipse
 * sections varying smoothly along x (half-width and half-height sqrt(sin(pi u^0.7)) of the
 * station u = x / 9 m, exponent 2 at the tips to 3.5 mid-cabin, the centre line rising aft), a
 * tapered tail boom (a tube 0.28 m to 0.10 m in radius with rounded ends), two skids and four
 * cross tubes (tubes with hemispherical ends). Every body is a tube of rings: its stations
 * sqrt(3)/2 a apart in arc length along its meridian (the largest step of 16 meridians), each
 * ring's points a apart in arc length around it, every other ring turned by half a step and each
 * quad split along its shorter diagonal (nearly equilateral triangles, edges about a), the ends
 * closed by fans to the tips. The spacing `a` (m) sets the triangle count, about
 * 4 area / (sqrt(3) a^2). */
#ifndef JETTISON_BENCH_DENSE_H
#define JETTISON_BENCH_DENSE_H

#include "clearance/tri_dist.h"
#include "jettison/clearance.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

/* ---- dense helicopter ------------------------------------------------------------------------ */

#define DENSE_FUS_LEN 9.0 /* m */
#define DENSE_FUS_W 0.95  /* fuselage's largest half-width */
#define DENSE_FUS_H 1.05  /* and half-height */

typedef enum { DB_FUSELAGE, DB_TUBE } dense_kind;

/* A body along the axis p0 + x ex, x in [0, len]; sections in the (e1, e2) plane. */
typedef struct dense_body {
    const char *name;
    dense_kind kind;
    double p0[3], ex[3], e1[3], e2[3], len;
    double r0, r1; /* DB_TUBE: radius at x = 0 and x = len, ends rounded by hemispheres */
} dense_body;

/* The fuselage's section at station x: half-width w, half-height h, centre offset c (along e2)
 * and super-ellipse exponent n. */
static void dense_section(const dense_body *b, double x, double *w, double *h, double *c, double *n)
{
    double u = fmin(fmax(x / b->len, 0.0), 1.0);
    if (b->kind == DB_FUSELAGE) {
        double s = sin(JT_PI * pow(u, 0.7)), su = sin(JT_PI * u);
        double f = s > 0 ? sqrt(s) : 0.0;
        *w = DENSE_FUS_W * f;
        *h = DENSE_FUS_H * f;
        *c = -0.15 + 0.45 * u * u;
        *n = 2.0 + 1.5 * su * su;
        return;
    }
    double r = b->r0 + (b->r1 - b->r0) * u;
    if (x < b->r0) {
        double t = (b->r0 - x) / b->r0;
        r *= sqrt(fmax(0.0, 1.0 - t * t));
    } else if (x > b->len - b->r1) {
        double t = (x - (b->len - b->r1)) / b->r1;
        r *= sqrt(fmax(0.0, 1.0 - t * t));
    }
    *w = *h = r;
    *c = 0.0;
    *n = 2.0;
}

/* The surface point at station x and polar angle th (from e2 towards e1). */
static void dense_point(const dense_body *b, double x, double th, double p[3])
{
    double w, h, c, n;
    dense_section(b, x, &w, &h, &c, &n);
    double s = sin(th), co = cos(th), r = 0.0;
    if (w > 0 && h > 0) {
        r = pow(pow(fabs(s) / w, n) + pow(fabs(co) / h, n), -1.0 / n);
    }
    for (int i = 0; i < 3; i++) {
        p[i] = b->p0[i] + x * b->ex[i] + (c + r * co) * b->e2[i] + r * s * b->e1[i];
    }
}

static double dense_d3(const double a[3], const double b[3])
{
    double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    return sqrt(dx * dx + dy * dy + dz * dz);
}

/* gm_tube over rings given as a table xyz[n_st][n_ar][3], each quad split along its shorter
 * diagonal: with every other ring turned by half a step, the triangles are nearly equilateral
 * (edges about a for the count that a square grid of diagonal 1.41 a would have). */
static void dense_tube_mesh(gmesh *g, const double *xyz, int n_st, int n_ar, const double cap0[3],
                            const double cap1[3])
{
    int first = g->nt, base = g->nv;
    for (size_t i = 0; i < (size_t)n_st * (size_t)n_ar; i++) {
        gm_v(g, xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    }
    for (int s = 0; s + 1 < n_st; s++) {
        for (int k = 0; k < n_ar; k++) {
            int k1 = (k + 1) % n_ar;
            int a = base + s * n_ar + k, b = base + (s + 1) * n_ar + k;
            int c = base + (s + 1) * n_ar + k1, d = base + s * n_ar + k1;
            if (dense_d3(g->xyz + 3 * a, g->xyz + 3 * c) <=
                dense_d3(g->xyz + 3 * b, g->xyz + 3 * d)) {
                gm_t(g, a, b, c);
                gm_t(g, a, c, d);
            } else {
                gm_t(g, a, b, d);
                gm_t(g, b, c, d);
            }
        }
    }
    gm_caps(g, base, n_st, n_ar, cap0, cap1);
    gm_orient(g, first);
}

/* Adds body b as its own part, spacing a (m) along and around it. */
static void dense_build(gmesh *g, const dense_body *b, double a)
{
    enum { M = 20000, Q = 2048, K = 16 };
    double *sx = malloc(sizeof *sx * (M + 1)), *sl = malloc(sizeof *sl * (M + 1));
    double *ang = malloc(sizeof *ang * (Q + 1)), *al = malloc(sizeof *al * (Q + 1));
    if (sx == NULL || sl == NULL || ang == NULL || al == NULL) {
        exit(1);
    }
    /* the meridians' length, cosine-spaced samples (the tips are where the sections change
     * fastest) */
    double prev[K][3];
    for (int i = 0; i <= M; i++) {
        sx[i] = b->len * 0.5 * (1.0 - cos(JT_PI * i / M));
        double step = 0;
        for (int j = 0; j < K; j++) {
            double p[3];
            dense_point(b, sx[i], 2.0 * JT_PI * j / K, p);
            if (i > 0) {
                step = fmax(step, dense_d3(p, prev[j]));
            }
            prev[j][0] = p[0];
            prev[j][1] = p[1];
            prev[j][2] = p[2];
        }
        sl[i] = i > 0 ? sl[i - 1] + step : 0.0;
    }
    /* rings sqrt(3)/2 a apart, their points a apart, every other ring turned by a / 2 */
    int n_st = (int)ceil(sl[M] / (0.5 * sqrt(3.0) * a)) - 1;
    if (n_st < 2) {
        n_st = 2;
    }
    double *xs = malloc(sizeof *xs * (size_t)n_st);
    if (xs == NULL) {
        exit(1);
    }
    for (int s = 0, i = 0; s < n_st; s++) {
        double target = sl[M] * (s + 1.0) / (n_st + 1.0);
        while (i + 1 < M && sl[i + 1] < target) {
            i++;
        }
        double f = sl[i + 1] > sl[i] ? (target - sl[i]) / (sl[i + 1] - sl[i]) : 0.0;
        xs[s] = sx[i] + f * (sx[i + 1] - sx[i]);
    }
    /* one count of points per ring: the longest ring's perimeter over a */
    double maxp = 0;
    for (int s = 0; s < n_st; s++) {
        double p0[3], p[3], per = 0;
        dense_point(b, xs[s], 0.0, p0);
        for (int j = 1; j <= Q; j++) {
            dense_point(b, xs[s], 2.0 * JT_PI * j / Q, p);
            per += dense_d3(p, p0);
            p0[0] = p[0];
            p0[1] = p[1];
            p0[2] = p[2];
        }
        maxp = fmax(maxp, per);
    }
    int n_ar = (int)ceil(maxp / a);
    if (n_ar < 8) {
        n_ar = 8;
    }
    double *xyz = malloc(sizeof *xyz * 3 * (size_t)n_st * (size_t)n_ar);
    if (xyz == NULL) {
        exit(1);
    }
    for (int s = 0; s < n_st; s++) {
        double p0[3], p[3];
        dense_point(b, xs[s], 0.0, p0);
        ang[0] = 0;
        al[0] = 0;
        for (int j = 1; j <= Q; j++) {
            ang[j] = 2.0 * JT_PI * j / Q;
            dense_point(b, xs[s], ang[j], p);
            al[j] = al[j - 1] + dense_d3(p, p0);
            p0[0] = p[0];
            p0[1] = p[1];
            p0[2] = p[2];
        }
        /* point k at arc length (k + 1/2 on odd rings) / n_ar of the perimeter from th = 0 (the
         * e2 side) */
        for (int k = 0, j = 0; k < n_ar; k++) {
            double target = al[Q] * (k + 0.5 * (s & 1)) / n_ar;
            while (j + 1 < Q && al[j + 1] < target) {
                j++;
            }
            double f = al[j + 1] > al[j] ? (target - al[j]) / (al[j + 1] - al[j]) : 0.0;
            dense_point(b, xs[s], ang[j] + f * (ang[j + 1] - ang[j]),
                        xyz + 3 * ((size_t)s * (size_t)n_ar + (size_t)k));
        }
    }
    double cap0[3], cap1[3];
    dense_point(b, 0.0, 0.0, cap0);
    dense_point(b, b->len, 0.0, cap1);
    gm_part(g, b->name);
    dense_tube_mesh(g, xyz, n_st, n_ar, cap0, cap1);
    free(xyz);
    free(xs);
    free(sx);
    free(sl);
    free(ang);
    free(al);
}

/* A tube from p to q of radii r0 (at p) and r1 (at q), e2 in the plane of the axis and `up`. */
static dense_body dense_tube(const char *name, const double p[3], const double q[3], double r0,
                             double r1, const double up[3])
{
    dense_body b = {name, DB_TUBE, {p[0], p[1], p[2]}, {0}, {0}, {0}, 0, r0, r1};
    b.len = dense_d3(p, q);
    for (int i = 0; i < 3; i++) {
        b.ex[i] = (q[i] - p[i]) / b.len;
    }
    /* e1 = up x ex (normalised), e2 = ex x e1 */
    double e1[3] = {up[1] * b.ex[2] - up[2] * b.ex[1], up[2] * b.ex[0] - up[0] * b.ex[2],
                    up[0] * b.ex[1] - up[1] * b.ex[0]};
    double n = sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
    for (int i = 0; i < 3; i++) {
        b.e1[i] = e1[i] / n;
    }
    b.e2[0] = b.ex[1] * b.e1[2] - b.ex[2] * b.e1[1];
    b.e2[1] = b.ex[2] * b.e1[0] - b.ex[0] * b.e1[2];
    b.e2[2] = b.ex[0] * b.e1[1] - b.ex[1] * b.e1[0];
    return b;
}

/* The dense helicopter at spacing a (m): fuselage, tail boom, skids, cross tubes. */
static void dense_helicopter_at(gmesh *g, double a)
{
    static const double up[3] = {0, 0, 1}, fwd[3] = {-1, 0, 0};
    dense_body fuse = {.name = "fuselage",
                       .kind = DB_FUSELAGE,
                       .ex = {1, 0, 0},
                       .e1 = {0, 1, 0},
                       .e2 = {0, 0, 1},
                       .len = DENSE_FUS_LEN};
    dense_build(g, &fuse, a);
    dense_body boom = dense_tube("tail boom", V3(7.6, 0, 0.35), V3(15.0, 0, 0.6), 0.28, 0.10, up);
    dense_build(g, &boom, a);
    for (int side = -1; side <= 1; side += 2) {
        double s = side;
        dense_body skid =
            dense_tube(side > 0 ? "skid right" : "skid left", V3(1.8, 1.25 * s, -1.75),
                       V3(7.0, 1.25 * s, -1.75), 0.045, 0.045, up);
        dense_build(g, &skid, a);
        for (int c = 0; c < 2; c++) {
            static const char *names[2][2] = {{"cross tube front left", "cross tube aft left"},
                                              {"cross tube front right", "cross tube aft right"}};
            double x = c == 0 ? 2.8 : 5.5;
            dense_body ct = dense_tube(names[side > 0][c], V3(x, 1.25 * s, -1.75),
                                       V3(x, 0.5 * s, -0.75), 0.04, 0.04, fwd);
            dense_build(g, &ct, a);
        }
    }
}

static void gm_free(gmesh *g)
{
    free(g->xyz);
    free(g->tri);
    free(g->part);
    *g = (gmesh){0};
}

/* The dense helicopter with about `target` triangles: the spacing found from a first guess by
 * a ~ sqrt(count); gives the spacing. */
static double dense_helicopter(gmesh *g, int target)
{
    double a = 0.02;
    for (int it = 0; it < 3; it++) {
        gm_free(g);
        dense_helicopter_at(g, a);
        if (it < 2) {
            a *= sqrt((double)g->nt / target);
        }
    }
    return a;
}

/* The longest and mean edge of the mesh (m). */
static void gm_edges(const gmesh *g, double *max_edge, double *mean_edge)
{
    double mx = 0, sum = 0;
    for (int i = 0; i < g->nt; i++) {
        for (int e = 0; e < 3; e++) {
            double l =
                dense_d3(g->xyz + 3 * g->tri[3 * i + e], g->xyz + 3 * g->tri[3 * i + (e + 1) % 3]);
            mx = fmax(mx, l);
            sum += l;
        }
    }
    *max_edge = mx;
    *mean_edge = g->nt > 0 ? sum / (3.0 * g->nt) : 0;
}

/* The 20k-triangle tank: make_tank's ellipsoid (2.8 m x 0.6 m) at 100 stations of 85 points,
 * its four fins at 8 x 8 per face. */
static void dense_tank(gmesh *g)
{
    make_tank_at(g, 100, 85);
}

/* ---- the slide ------------------------------------------------------------------------------ */

#define DENSE_START_GAP 0.003 /* m, the slide's first closest-point distance */
#define DENSE_END_GAP 1.0     /* m, and its last */

/* The gap wanted at step s in [0, 1] of the slide: 3 mm growing smoothly to 1 m. */
static double slide_gap(double s)
{
    return DENSE_START_GAP + (DENSE_END_GAP - DENSE_START_GAP) * s * s * (3.0 - 2.0 * s);
}

/* Moves the store s at *p along y (out from the fuselage's right side), its rotation, x and z
 * kept, until jt_clear_query measures `gap` (to 1e-4 of it); gives the last distance measured. */
static double slide_place(const jt_mesh *h, const jt_mesh *s, jt_pose *p, double gap)
{
    jt_clear_opts o = jt_clear_opts_default();
    o.no_containment = true;
    jt_clear_result res;
    jt_error err;
    double d = 0;
    for (int it = 0; it < 30; it++) {
        if (jt_clear_query(h, s, p, &o, &res, &err) != JT_OK) {
            fprintf(stderr, "bench_clear: jt_clear_query failed: %s\n", err.message);
            exit(1);
        }
        d = res.distance;
        if (res.colliding) {
            p->pos.y += 0.05;
            continue;
        }
        if (fabs(gap - d) <= 1e-4 * gap) {
            break;
        }
        p->pos.y += (gap - d) / fmax(res.normal.y, 0.3);
    }
    return d;
}

/* n poses of the tank sliding aft along the fuselage's right side, x 2.6 m to 5.6 m, slowly
 * yawing (4 deg), pitching (2 deg) and rolling (25 deg), its gap growing from 3 mm to 1 m
 * (each pose placed by slide_place). Gives the largest |distance - wanted gap|. */
static double make_slide(const jt_mesh *h, const jt_mesh *s, jt_pose *p, int n, double *d_first)
{
    double y = DENSE_FUS_W + TANK_C + DENSE_START_GAP + 0.05, worst = 0;
    for (int k = 0; k < n; k++) {
        double u = n > 1 ? (double)k / (n - 1) : 0.0, gap = slide_gap(u);
        jt_quat q = jt_quat_mul(
            jt_quat_from_axis_angle((jt_vec3){0, 0, 1}, -4.0 * JT_PI / 180 * u),
            jt_quat_mul(jt_quat_from_axis_angle((jt_vec3){0, 1, 0}, 2.0 * JT_PI / 180 * u),
                        jt_quat_from_axis_angle((jt_vec3){1, 0, 0}, 25.0 * JT_PI / 180 * u)));
        p[k] = jt_pose_make((jt_vec3){2.6 + 3.0 * u, y, -0.1 + 0.1 * u}, q);
        double d = slide_place(h, s, &p[k], gap);
        if (k == 0) {
            *d_first = d;
        }
        worst = fmax(worst, fabs(d - gap));
        y = p[k].pos.y;
    }
    return worst;
}

/* "300k", "1M", "250000": a triangle count. */
static int parse_count(const char *s)
{
    char *end;
    double v = strtod(s, &end);
    if (*end == 'k' || *end == 'K') {
        v *= 1e3;
        end++;
    } else if (*end == 'm' || *end == 'M') {
        v *= 1e6;
        end++;
    }
    return *end == '\0' && v >= 1e4 && v <= 2e7 ? (int)v : 0;
}

/* ---- near pairs: a uniform hash grid over the helicopter's triangles ------------------------- */

typedef struct tri_grid {
    double cell;        /* m */
    uint64_t mask;      /* buckets - 1 (a power of two) */
    int *start, *items; /* bucket b holds items[start[b] .. start[b + 1]) */
    double *box;        /* per triangle: min xyz, max xyz */
} tri_grid;

static uint64_t grid_hash(int64_t i, int64_t j, int64_t k)
{
    return ((uint64_t)i * 73856093u) ^ ((uint64_t)j * 19349663u) ^ ((uint64_t)k * 83492791u);
}

static int64_t grid_cell(double v, double cell)
{
    return (int64_t)floor(v / cell);
}

/* Every triangle of h goes in the buckets of the cells its box overlaps. */
static void grid_build(tri_grid *gr, const gmesh *h, double cell)
{
    gr->cell = cell;
    gr->box = malloc(sizeof *gr->box * 6 * (size_t)h->nt);
    if (gr->box == NULL) {
        exit(1);
    }
    size_t entries = 0;
    for (int t = 0; t < h->nt; t++) {
        double *bx = gr->box + 6 * (size_t)t;
        for (int c = 0; c < 3; c++) {
            bx[c] = INFINITY;
            bx[3 + c] = -INFINITY;
        }
        for (int v = 0; v < 3; v++) {
            const double *p = h->xyz + 3 * h->tri[3 * t + v];
            for (int c = 0; c < 3; c++) {
                bx[c] = fmin(bx[c], p[c]);
                bx[3 + c] = fmax(bx[3 + c], p[c]);
            }
        }
        entries += (size_t)((grid_cell(bx[3], cell) - grid_cell(bx[0], cell) + 1) *
                            (grid_cell(bx[4], cell) - grid_cell(bx[1], cell) + 1) *
                            (grid_cell(bx[5], cell) - grid_cell(bx[2], cell) + 1));
    }
    uint64_t nb = 1;
    while (nb < 2 * entries) {
        nb *= 2;
    }
    gr->mask = nb - 1;
    gr->start = calloc(nb + 1, sizeof *gr->start);
    gr->items = malloc(sizeof *gr->items * entries);
    if (gr->start == NULL || gr->items == NULL) {
        exit(1);
    }
    for (int pass = 0; pass < 2; pass++) {
        for (int t = 0; t < h->nt; t++) {
            const double *bx = gr->box + 6 * (size_t)t;
            for (int64_t i = grid_cell(bx[0], cell); i <= grid_cell(bx[3], cell); i++) {
                for (int64_t j = grid_cell(bx[1], cell); j <= grid_cell(bx[4], cell); j++) {
                    for (int64_t k = grid_cell(bx[2], cell); k <= grid_cell(bx[5], cell); k++) {
                        uint64_t b = grid_hash(i, j, k) & gr->mask;
                        if (pass == 0) {
                            gr->start[b + 1]++;
                        } else {
                            gr->items[gr->start[b]++] = t;
                        }
                    }
                }
            }
        }
        if (pass == 0) {
            for (uint64_t b = 0; b < nb; b++) {
                gr->start[b + 1] += gr->start[b];
            }
        } else {
            /* the fill advanced each start to the next bucket's: shift back */
            for (uint64_t b = nb; b > 0; b--) {
                gr->start[b] = gr->start[b - 1];
            }
            gr->start[0] = 0;
        }
    }
}

static void grid_free(tri_grid *gr)
{
    free(gr->start);
    free(gr->items);
    free(gr->box);
}

static jt_vec3 gm_vec(const gmesh *g, int v)
{
    return (jt_vec3){g->xyz[3 * v], g->xyz[3 * v + 1], g->xyz[3 * v + 2]};
}

/* The triangle pairs of h and of s at pose p whose exact distance (jt_tri_tri_distance) is at
 * most d + 1 mm; *dmin the least distance of the pairs looked at (INFINITY if none). stamp:
 * h->nt ints, zero on the first call, keep between calls (*stamp_id too). */
static long grid_near_pairs(const tri_grid *gr, const gmesh *h, const gmesh *s, const jt_pose *p,
                            double d, int *stamp, int *stamp_id, double *dmin)
{
    double r = d + 1e-3;
    long pairs = 0;
    *dmin = INFINITY;
    for (int t = 0; t < s->nt; t++) {
        jt_vec3 tb[3], ta[3];
        for (int v = 0; v < 3; v++) {
            tb[v] = gm_vec(s, s->tri[3 * t + v]);
        }
        jt_tri_transform(p->rot, p->pos, tb, ta);
        double lo[3], hi[3];
        for (int c = 0; c < 3; c++) {
            lo[c] =
                fmin(fmin(jt_vec3_get(ta[0], c), jt_vec3_get(ta[1], c)), jt_vec3_get(ta[2], c)) - r;
            hi[c] =
                fmax(fmax(jt_vec3_get(ta[0], c), jt_vec3_get(ta[1], c)), jt_vec3_get(ta[2], c)) + r;
        }
        int id = ++*stamp_id;
        for (int64_t i = grid_cell(lo[0], gr->cell); i <= grid_cell(hi[0], gr->cell); i++) {
            for (int64_t j = grid_cell(lo[1], gr->cell); j <= grid_cell(hi[1], gr->cell); j++) {
                for (int64_t k = grid_cell(lo[2], gr->cell); k <= grid_cell(hi[2], gr->cell); k++) {
                    uint64_t b = grid_hash(i, j, k) & gr->mask;
                    for (int e = gr->start[b]; e < gr->start[b + 1]; e++) {
                        int u = gr->items[e];
                        if (stamp[u] == id) {
                            continue;
                        }
                        stamp[u] = id;
                        const double *bx = gr->box + 6 * (size_t)u;
                        if (bx[0] > hi[0] || bx[3] < lo[0] || bx[1] > hi[1] || bx[4] < lo[1] ||
                            bx[2] > hi[2] || bx[5] < lo[2]) {
                            continue;
                        }
                        jt_vec3 th[3] = {gm_vec(h, h->tri[3 * u]), gm_vec(h, h->tri[3 * u + 1]),
                                         gm_vec(h, h->tri[3 * u + 2])};
                        jt_tri_dist td = jt_tri_tri_distance(th, ta);
                        *dmin = fmin(*dmin, td.dist);
                        pairs += td.dist <= r;
                    }
                }
            }
        }
    }
    return pairs;
}

#endif
