/* Clearance queries: a ~10k-triangle fuel tank with fins against a ~200k-triangle helicopter,
 * Jettison (jt_clear_query) beside FCL 0.7 (tests/clearance/fcl_ref.cpp: OBBRSS trees, exact
 * distance) on the same meshes and poses in the same run, when FCL was found at configure time.
 *
 * The helicopter, in ROBIN's axes scaled to a 14 m body (x aft from the nose, y right, z up,
 * metres): the ROBIN fuselage and engine pylon (super-ellipse sections, the corrected
 * coefficients of Hillier, Stock & Gharakhani, AIAA J. 59(10), 2021, as in
 * tests/data/robin/robin_coefficients_corrected_HSG2021.csv, written out below), a tail fin,
 * two stub wings with a store pylon under each, skids on cross tubes.
 * The store: an ellipsoidal tank (2.8 m x 0.6 m) with four fins in an X, hanging 3 cm below the
 * right store pylon.
 *
 * Pose sets: 3000 poses of a 3 s drop (1 ms apart) falling and drifting aft from the pylon,
 * pitching and yawing slowly (and its first poses alone, while within 0.5 m); 1000 random close
 * poses (the tank's nearest point 0.05 m inside to 0.5 m outside a random point of the helicopter's
 * surface, random orientation). Timed, each the median of 3 repeats: distance (no seed), distance
 * seeded with the previous pose's triangle pair (the trajectory), within 0.1 m, collide; Jettison
 * with containment off (as FCL) unless said. Distances of the two are compared (max |difference|),
 * and the WITHIN and COLLIDE flags.
 *
 * bench_clear --dense 300k | 1M | COUNT [--quick]: the dense, smooth case instead (bench_dense.h).
 * A helicopter of smooth parts (super-ellipse fuselage, tapered tail boom, skids on cross tubes)
 * tessellated to nearly equilateral triangles at the spacing that gives about COUNT triangles
 * (its count, parts and longest edge printed), and a 20k-triangle tank (make_tank's at 100
 * stations of 85 points). Pose sets: 2000 poses of the tank sliding aft along the fuselage's
 * right side, its gap growing smoothly from 3 mm to 1 m while it yaws, pitches and rolls slowly
 * (each pose placed along y with jt_clear_query so that its distance is the gap wanted); 500
 * random close poses (make_random). Kinds: distance, distance seeded (the slide), within 0.1 m,
 * collide, and distance to history_tol (tolerance 1e-3 m, rel_tolerance 0.005; its FCL ratio
 * against FCL's exact distance). Each: us per query, the FCL ratio (FCL time / Jettison time),
 * bv and tri tests per query, and on up to 20 poses with 0 < d < 0.05 m the tri tests beside the
 * near pairs (triangle pairs within 1 mm of the exact distance, counted by a hash grid and
 * jt_tri_tri_distance, not by the engine). Build time per 1M triangles and heap bytes per
 * triangle (mallinfo2) of the Jettison mesh and of the FCL model. --quick: 200 and 100 poses,
 * 1 repeat (a smoke run). */
#define _POSIX_C_SOURCE 200809L
#include "bench_common.h"

#include "jettison/clearance.h"
#include "mesh/bvh.h"

#include <malloc.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#ifdef JT_HAVE_FCL
#include "fcl_ref.h"
#endif

enum { N_TRAJ = 3000, N_RAND = 1000, REPEATS = 3 };
#define MARGIN 0.1     /* m */
#define SCALE 7.0      /* ROBIN's body is 2 units long: 14 m */
#define START_GAP 0.03 /* m, tank top to store pylon bottom */
#define HISTORY_TOL 1e-3      /* m, jt_clear_opts.tolerance of the history_tol kind */
#define HISTORY_REL_TOL 0.005 /* and its rel_tolerance */

/* ---- a growing triangle mesh with parts ------------------------------------------------------ */

typedef struct gmesh {
    double *xyz;
    int *tri, *part;
    int nv, nt, cap_v, cap_t, n_parts;
    const char *names[16];
} gmesh;

static int gm_v(gmesh *g, double x, double y, double z)
{
    if (g->nv == g->cap_v) {
        g->cap_v = g->cap_v ? 2 * g->cap_v : 4096;
        g->xyz = realloc(g->xyz, sizeof *g->xyz * 3 * (size_t)g->cap_v);
        if (g->xyz == NULL) {
            exit(1);
        }
    }
    g->xyz[3 * g->nv] = x;
    g->xyz[3 * g->nv + 1] = y;
    g->xyz[3 * g->nv + 2] = z;
    return g->nv++;
}

static void gm_t(gmesh *g, int a, int b, int c)
{
    if (g->nt == g->cap_t) {
        g->cap_t = g->cap_t ? 2 * g->cap_t : 4096;
        g->tri = realloc(g->tri, sizeof *g->tri * 3 * (size_t)g->cap_t);
        g->part = realloc(g->part, sizeof *g->part * (size_t)g->cap_t);
        if (g->tri == NULL || g->part == NULL) {
            exit(1);
        }
    }
    g->tri[3 * g->nt] = a;
    g->tri[3 * g->nt + 1] = b;
    g->tri[3 * g->nt + 2] = c;
    g->part[g->nt] = g->n_parts - 1;
    g->nt++;
}

static int gm_part(gmesh *g, const char *name)
{
    g->names[g->n_parts++] = name;
    return g->nt;
}

/* Makes the triangles from `first` on face outwards (positive enclosed volume). */
static void gm_orient(gmesh *g, int first)
{
    double vol = 0;
    for (int i = first; i < g->nt; i++) {
        const double *a = g->xyz + 3 * g->tri[3 * i], *b = g->xyz + 3 * g->tri[3 * i + 1],
                     *c = g->xyz + 3 * g->tri[3 * i + 2];
        vol += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
               a[2] * (b[0] * c[1] - b[1] * c[0]);
    }
    if (vol < 0) {
        for (int i = first; i < g->nt; i++) {
            int t = g->tri[3 * i + 1];
            g->tri[3 * i + 1] = g->tri[3 * i + 2];
            g->tri[3 * i + 2] = t;
        }
    }
}

/* Closes the tube of n_st stations of n_ar points from vertex `base` by fans to the points cap0
 * (before its first station) and cap1 (after its last). */
static void gm_caps(gmesh *g, int base, int n_st, int n_ar, const double cap0[3],
                    const double cap1[3])
{
    int c0 = gm_v(g, cap0[0], cap0[1], cap0[2]), c1 = gm_v(g, cap1[0], cap1[1], cap1[2]);
    for (int k = 0; k < n_ar; k++) {
        int k1 = (k + 1) % n_ar;
        gm_t(g, c0, base + k1, base + k);
        gm_t(g, c1, base + (n_st - 1) * n_ar + k, base + (n_st - 1) * n_ar + k1);
    }
}

/* A closed tube: n_st stations of n_ar points each (ring(ctx, st, k, p) gives point k of
 * station st), the first and last stations closed by fans to the points cap0 and cap1 (the
 * tips of a body whose end sections shrink to a point, or the centres of flat ends). */
typedef void ring_fn(const void *ctx, int st, int k, double p[3]);

static void gm_tube(gmesh *g, const void *ctx, ring_fn *ring, int n_st, int n_ar,
                    const double cap0[3], const double cap1[3])
{
    int first = g->nt;
    int base = g->nv;
    for (int s = 0; s < n_st; s++) {
        for (int k = 0; k < n_ar; k++) {
            double p[3];
            ring(ctx, s, k, p);
            gm_v(g, p[0], p[1], p[2]);
        }
    }
    for (int s = 0; s + 1 < n_st; s++) {
        for (int k = 0; k < n_ar; k++) {
            int k1 = (k + 1) % n_ar;
            int a = base + s * n_ar + k, b = base + (s + 1) * n_ar + k;
            int c = base + (s + 1) * n_ar + k1, d = base + s * n_ar + k1;
            gm_t(g, a, b, c);
            gm_t(g, a, c, d);
        }
    }
    gm_caps(g, base, n_st, n_ar, cap0, cap1);
    gm_orient(g, first);
}

/* ---- ROBIN (Hillier, Stock & Gharakhani 2021, corrected set) --------------------------------- */

typedef struct robin_row {
    double x0, x1, c[8];
} robin_row;

/* [function H, W, Z0, N][section] for the fuselage (4 sections) and the pylon (2). */
static const robin_row fus[4][4] = {
    {{0.0, 0.4, {1.0, -1.0, -0.4, -0.4, 1.8, 0.0, 0.25, 1.8}},
     {0.4, 0.8, {0.0, 0.0, 0.0, 1.0, 0.0, 0.25, 0.0, 1.0}},
     {0.8, 1.9, {1.0, -1.0, -0.8, 1.1, 1.5, 0.05, 0.2, 0.6}},
     {1.9, 2.0, {1.0, -1.0, -1.9, 0.1, 2.0, 0.0, 0.05, 2.0}}},
    {{0.0, 0.4, {1.0, -1.0, -0.4, -0.4, 2.0, 0.0, 0.25, 2.0}},
     {0.4, 0.8, {0.0, 0.0, 0.0, 1.0, 0.0, 0.25, 0.0, 1.0}},
     {0.8, 1.9, {1.0, -1.0, -0.8, 1.1, 1.5, 0.05, 0.2, 0.6}},
     {1.9, 2.0, {1.0, -1.0, -1.9, 0.1, 2.0, 0.0, 0.05, 2.0}}},
    {{0.0, 0.4, {1.0, -1.0, -0.4, -0.4, 1.8, -0.08, 0.08, 1.8}},
     {0.4, 0.8, {0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0}},
     {0.8, 1.9, {1.0, -1.0, -0.8, 1.1, 1.5, 0.04, -0.04, 0.6}},
     {1.9, 2.0, {0.0, 0.0, 0.0, 1.0, 0.0, 0.04, 0.0, 1.0}}},
    {{0.0, 0.4, {2.0, 3.0, 0.0, 0.4, 1.0, 0.0, 1.0, 1.0}},
     {0.4, 0.8, {0.0, 0.0, 0.0, 1.0, 0.0, 5.0, 0.0, 1.0}},
     {0.8, 1.9, {5.0, -3.0, -0.8, 1.1, 1.0, 0.0, 1.0, 1.0}},
     {1.9, 2.0, {0.0, 0.0, 0.0, 1.0, 0.0, 2.0, 0.0, 1.0}}},
};
static const robin_row pyl[4][2] = {
    {{0.4, 0.8, {1.0, -1.0, -0.8, -0.4, 3.0, 0.0, 0.145, 3.0}},
     {0.8, 1.018, {1.0, -1.0, -0.8, 0.218, 2.0, 0.0, 0.145, 2.0}}},
    {{0.4, 0.8, {1.0, -1.0, -0.8, -0.4, 3.0, 0.0, 0.166, 3.0}},
     {0.8, 1.018, {1.0, -1.0, -0.8, 0.218, 2.0, 0.0, 0.166, 2.0}}},
    {{0.4, 0.8, {0.0, 0.0, 0.0, 1.0, 0.0, 0.125, 0.0, 1.0}},
     {0.8, 1.018, {1.0, -1.0, -0.8, 1.1, 1.5, 0.065, 0.06, 0.6}}},
    {{0.4, 0.8, {0.0, 0.0, 0.0, 1.0, 0.0, 5.0, 0.0, 1.0}},
     {0.8, 1.018, {0.0, 0.0, 0.0, 1.0, 0.0, 5.0, 0.0, 1.0}}},
};

static double robin_f(const robin_row *rows, int n, double x)
{
    int i = 0;
    while (i + 1 < n && x >= rows[i].x1) {
        i++;
    }
    const double *c = rows[i].c;
    double u = (x + c[2]) / c[3];
    double br = c[0] + c[1] * pow(u > 0 ? u : 0.0, c[4]);
    return c[5] + c[6] * pow(br > 0 ? br : 0.0, 1.0 / c[7]);
}

typedef struct robin_ctx {
    const robin_row (*rows)[4];
    const robin_row (*prow)[2];
    double x0, x1;
    int n_st, n_ar;
} robin_ctx;

static void robin_section(const robin_ctx *r, double x, double *h, double *w, double *z0,
                          double *en)
{
    double v[4];
    for (int f = 0; f < 4; f++) {
        v[f] = r->rows != NULL ? robin_f(r->rows[f], 4, x) : robin_f(r->prow[f], 2, x);
    }
    *h = v[0];
    *w = v[1];
    *z0 = v[2];
    *en = v[3];
}

/* Station st of n_st strictly inside (x0, x1) (the tips are the caps), cosine-spaced. */
static double robin_x(const robin_ctx *r, int st)
{
    double u = (st + 1.0) / (r->n_st + 1.0);
    return r->x0 + (r->x1 - r->x0) * 0.5 * (1.0 - cos(JT_PI * u));
}

static void robin_ring(const void *ctx, int st, int k, double p[3])
{
    const robin_ctx *r = ctx;
    double x = robin_x(r, st), h, w, z0, en;
    robin_section(r, x, &h, &w, &z0, &en);
    double th = 2.0 * JT_PI * k / r->n_ar;
    double s = fabs(0.5 * h * sin(th)), c = fabs(0.5 * w * cos(th));
    double rad = h * w > 0 ? pow(pow(0.25 * h * w, en) / (pow(s, en) + pow(c, en)), 1.0 / en) : 0;
    p[0] = SCALE * x;
    p[1] = SCALE * rad * sin(th);
    p[2] = SCALE * (rad * cos(th) + z0);
}

static void robin_body(gmesh *g, const robin_ctx *r)
{
    double h, w, z0, en;
    robin_section(r, r->x0, &h, &w, &z0, &en);
    double cap0[3] = {SCALE * r->x0, 0, SCALE * z0};
    robin_section(r, r->x1, &h, &w, &z0, &en);
    double cap1[3] = {SCALE * r->x1, 0, SCALE * z0};
    gm_tube(g, r, robin_ring, r->n_st, r->n_ar, cap0, cap1);
}

/* ---- simple parts ---------------------------------------------------------------------------- */

/* A tube along an axis: station positions from p0 to p1, an elliptic section of semi-axes (a, b)
 * along unit vectors e1, e2 (normal to the axis). */
typedef struct tube_ctx {
    double p0[3], p1[3], e1[3], e2[3], a, b;
    int n_st, n_ar;
} tube_ctx;

static void tube_ring(const void *ctx, int st, int k, double p[3])
{
    const tube_ctx *t = ctx;
    double u = (double)st / (t->n_st - 1), th = 2.0 * JT_PI * k / t->n_ar;
    for (int i = 0; i < 3; i++) {
        p[i] = t->p0[i] + u * (t->p1[i] - t->p0[i]) + t->a * cos(th) * t->e1[i] +
               t->b * sin(th) * t->e2[i];
    }
}

#define V3(x, y, z) ((const double[3]){(x), (y), (z)})

static void tube(gmesh *g, const char *name, const double p0[3], const double p1[3],
                 const double e1[3], const double e2[3], double a, double b, int n_st, int n_ar)
{
    tube_ctx t = {{p0[0], p0[1], p0[2]},
                  {p1[0], p1[1], p1[2]},
                  {e1[0], e1[1], e1[2]},
                  {e2[0], e2[1], e2[2]},
                  a,
                  b,
                  n_st,
                  n_ar};
    gm_part(g, name);
    gm_tube(g, &t, tube_ring, t.n_st, t.n_ar, t.p0, t.p1);
}

/* The ellipsoid x^2/a^2 + (y^2 + z^2)/c^2 = 1 (stations along x, tips as caps). */
typedef struct ellipsoid_ctx {
    double a, c;
    int n_st, n_ar;
} ellipsoid_ctx;

static void ellipsoid_ring(const void *ctx, int st, int k, double p[3])
{
    const ellipsoid_ctx *e = ctx;
    double th = JT_PI * (st + 1.0) / (e->n_st + 1.0), ph = 2.0 * JT_PI * k / e->n_ar;
    p[0] = -e->a * cos(th);
    p[1] = e->c * sin(th) * cos(ph);
    p[2] = e->c * sin(th) * sin(ph);
}

/* A thin box fin, radial at angle phi about the x axis: x in [xa, xb], radius [r0, r1], half
 * thickness t; each face an n x n grid. */
static void fin(gmesh *g, double xa, double xb, double r0, double r1, double t, double phi, int n)
{
    int first = g->nt;
    double er[3] = {0, cos(phi), sin(phi)}, et[3] = {0, -sin(phi), cos(phi)};
    double lo[3] = {xa, r0, -t}, hi[3] = {xb, r1, t};
    for (int axis = 0; axis < 3; axis++) {
        for (int side = 0; side < 2; side++) {
            int base = g->nv, u = (axis + 1) % 3, v = (axis + 2) % 3;
            for (int i = 0; i <= n; i++) {
                for (int j = 0; j <= n; j++) {
                    double c[3];
                    c[axis] = side ? hi[axis] : lo[axis];
                    c[u] = lo[u] + (hi[u] - lo[u]) * i / n;
                    c[v] = lo[v] + (hi[v] - lo[v]) * j / n;
                    gm_v(g, c[0], c[1] * er[1] + c[2] * et[1], c[1] * er[2] + c[2] * et[2]);
                }
            }
            for (int i = 0; i < n; i++) {
                for (int j = 0; j < n; j++) {
                    int a = base + i * (n + 1) + j, b = a + n + 1;
                    gm_t(g, a, b, b + 1);
                    gm_t(g, a, b + 1, a + 1);
                }
            }
        }
    }
    /* each face of a box is its own planar patch: orient face by face from the box centre */
    double cx = 0.5 * (xa + xb), cr = 0.5 * (r0 + r1);
    double ctr[3] = {cx, cr * er[1], cr * er[2]};
    for (int i = first; i < g->nt; i++) {
        const double *a = g->xyz + 3 * g->tri[3 * i], *b = g->xyz + 3 * g->tri[3 * i + 1],
                     *c = g->xyz + 3 * g->tri[3 * i + 2];
        double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        double e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        double nn[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                        e1[0] * e2[1] - e1[1] * e2[0]};
        double out = nn[0] * (a[0] - ctr[0]) + nn[1] * (a[1] - ctr[1]) + nn[2] * (a[2] - ctr[2]);
        if (out < 0) {
            int t2 = g->tri[3 * i + 1];
            g->tri[3 * i + 1] = g->tri[3 * i + 2];
            g->tri[3 * i + 2] = t2;
        }
    }
}

/* Geometry of the mount (m, ROBIN axes scaled). */
#define WING_X 4.2     /* stub wing and store pylon centre, x */
#define WING_Z (-0.35) /* stub wing centre line, z */
#define WING_T 0.08    /* stub wing half thickness */
#define PYLON_Y 2.0    /* store pylon, y */
#define PYLON_H 0.22   /* store pylon height below the wing's lower surface */
#define TANK_A 1.4     /* tank semi-length */
#define TANK_C 0.3     /* tank radius */

static double pylon_bottom(void)
{
    return WING_Z - WING_T - PYLON_H;
}

static void make_helicopter(gmesh *g)
{
    robin_ctx f = {fus, NULL, 0.0, 2.0, 398, 210};
    gm_part(g, "fuselage");
    robin_body(g, &f);
    robin_ctx p = {NULL, pyl, 0.4, 1.018, 98, 64};
    gm_part(g, "engine pylon");
    robin_body(g, &p);
    tube(g, "tail fin", V3(13.0, 0, 0.1), V3(13.6, 0, 1.6), V3(1, 0, 0), V3(0, 1, 0), 0.4, 0.05, 24,
         32);
    for (int side = -1; side <= 1; side += 2) {
        double s = side;
        tube(g, side > 0 ? "stub wing right" : "stub wing left", V3(WING_X, 0.5 * s, WING_Z),
             V3(WING_X, 2.8 * s, WING_Z), V3(1, 0, 0), V3(0, 0, 1), 0.6, WING_T, 40, 48);
        /* the store pylon: from inside the wing down to its flat bottom */
        tube(g, side > 0 ? "store pylon right" : "store pylon left",
             V3(WING_X, PYLON_Y * s, WING_Z), V3(WING_X, PYLON_Y * s, pylon_bottom()), V3(1, 0, 0),
             V3(0, 1, 0), 0.35, 0.06, 20, 40);
        tube(g, side > 0 ? "skid right" : "skid left", V3(2.5, 1.3 * s, -1.6),
             V3(7.0, 1.3 * s, -1.6), V3(0, 1, 0), V3(0, 0, 1), 0.05, 0.05, 120, 16);
        for (int c = 0; c < 2; c++) {
            static const char *names[2][2] = {{"cross tube front left", "cross tube aft left"},
                                              {"cross tube front right", "cross tube aft right"}};
            /* from the skid up and in to the cabin floor; e2 normal to the tube in y-z */
            double x = c == 0 ? 3.3 : 6.0, dy = -0.7 * s, dz = 0.95, n = sqrt(dy * dy + dz * dz);
            tube(g, names[side > 0][c], V3(x, 1.3 * s, -1.6), V3(x, 0.6 * s, -0.65), V3(1, 0, 0),
                 V3(0, -dz / n, dy / n), 0.04, 0.04, 12, 16);
        }
    }
}

/* The tank (2.8 m x 0.6 m ellipsoid) at n_st stations of n_ar points, with four fins in an X. */
static void make_tank_at(gmesh *g, int n_st, int n_ar)
{
    ellipsoid_ctx e = {TANK_A, TANK_C, n_st, n_ar};
    gm_part(g, "tank");
    double cap0[3] = {-TANK_A, 0, 0}, cap1[3] = {TANK_A, 0, 0};
    gm_tube(g, &e, ellipsoid_ring, e.n_st, e.n_ar, cap0, cap1);
    gm_part(g, "fins");
    for (int k = 0; k < 4; k++) {
        fin(g, 1.0, 1.45, 0.12, 0.38, 0.006, JT_PI / 4 + k * JT_PI / 2, 8);
    }
}

static void make_tank(gmesh *g)
{
    make_tank_at(g, 50, 72);
}

#include "bench_dense.h" /* the dense case's geometry: uses the helpers above */

/* ---- poses ----------------------------------------------------------------------------------- */

static uint64_t rng_state = 0x9e3779b97f4a7c15u;

static double rng_uniform(void)
{
    uint64_t z = (rng_state += 0x9e3779b97f4a7c15u);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
    return (double)((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
}

static double rng_normal(void)
{
    double u = rng_uniform(), v = rng_uniform();
    return sqrt(-2.0 * log(1.0 - u)) * cos(2.0 * JT_PI * v);
}

static void make_trajectory(jt_pose *p)
{
    jt_vec3 c0 = {WING_X, PYLON_Y, pylon_bottom() - START_GAP - TANK_C};
    for (int k = 0; k < N_TRAJ; k++) {
        double t = 3.0 * k / (N_TRAJ - 1);
        /* falls (g), drifts aft (drag), pitches nose down 12 deg/s, yaws 4 deg/s, rolls 2 */
        jt_vec3 c = {c0.x + 0.5 * 1.5 * t * t, c0.y + 0.05 * t, c0.z - 0.5 * 9.80665 * t * t};
        jt_quat q = jt_quat_mul(
            jt_quat_from_axis_angle((jt_vec3){0, 0, 1}, 4.0 * JT_PI / 180 * t),
            jt_quat_mul(jt_quat_from_axis_angle((jt_vec3){0, 1, 0}, -12.0 * JT_PI / 180 * t),
                        jt_quat_from_axis_angle((jt_vec3){1, 0, 0}, 2.0 * JT_PI / 180 * t)));
        p[k] = jt_pose_make(c, q);
    }
}

/* The tank's support point towards the surface lands at `u` outside a random point of the
 * helicopter (area-weighted), along that triangle's outward normal. */
static void make_random(const gmesh *h, const gmesh *s, jt_pose *p, int n_poses)
{
    double *cum = malloc(sizeof *cum * (size_t)h->nt);
    double total = 0;
    for (int i = 0; i < h->nt; i++) {
        const double *a = h->xyz + 3 * h->tri[3 * i], *b = h->xyz + 3 * h->tri[3 * i + 1],
                     *c = h->xyz + 3 * h->tri[3 * i + 2];
        jt_vec3 e1 = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        jt_vec3 e2 = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        total += 0.5 * jt_vec3_norm(jt_vec3_cross(e1, e2));
        cum[i] = total;
    }
    for (int k = 0; k < n_poses; k++) {
        double x = rng_uniform() * total;
        int lo = 0, hi = h->nt - 1;
        while (lo < hi) {
            int mid = (lo + hi) / 2;
            if (cum[mid] < x) {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        const double *a = h->xyz + 3 * h->tri[3 * lo], *b = h->xyz + 3 * h->tri[3 * lo + 1],
                     *c = h->xyz + 3 * h->tri[3 * lo + 2];
        double r1 = rng_uniform(), r2 = rng_uniform();
        if (r1 + r2 > 1) {
            r1 = 1 - r1;
            r2 = 1 - r2;
        }
        jt_vec3 va = {a[0], a[1], a[2]}, vb = {b[0], b[1], b[2]}, vc = {c[0], c[1], c[2]};
        jt_vec3 pt = jt_vec3_add(va, jt_vec3_add(jt_vec3_scale(jt_vec3_sub(vb, va), r1),
                                                 jt_vec3_scale(jt_vec3_sub(vc, va), r2)));
        jt_vec3 n = jt_vec3_normalize(jt_vec3_cross(jt_vec3_sub(vb, va), jt_vec3_sub(vc, va)));
        jt_quat q =
            jt_quat_normalize((jt_quat){rng_normal(), rng_normal(), rng_normal(), rng_normal()});
        jt_mat3 r = jt_quat_to_mat3(q);
        /* the store's vertex farthest along -n once rotated */
        double best = INFINITY;
        jt_vec3 sup = {0, 0, 0};
        for (int i = 0; i < s->nv; i++) {
            jt_vec3 v =
                jt_mat3_apply(r, (jt_vec3){s->xyz[3 * i], s->xyz[3 * i + 1], s->xyz[3 * i + 2]});
            double d = jt_vec3_dot(v, n);
            if (d < best) {
                best = d;
                sup = v;
            }
        }
        double u = -0.05 + 0.55 * rng_uniform();
        p[k] = (jt_pose){r, jt_vec3_sub(jt_vec3_add(pt, jt_vec3_scale(n, u)), sup)};
    }
    free(cum);
}

/* ---- timing ---------------------------------------------------------------------------------- */

/* Q_HISTORY: a distance to jt_clear_traj_opts' history_tol (dense case only). Q_T*: the same
 * queries through one jt_clear_tracker kept along the pose set (trajectories only); FCL's
 * counterpart is its seeded distance for the distances (its coherence), its own query else. */
typedef enum {
    Q_DIST, Q_SEEDED, Q_WITHIN, Q_COLLIDE, Q_HISTORY, Q_TDIST, Q_TWITHIN, Q_TCOLLIDE, Q_THISTORY
} qkind;

/* The untracked kind a tracked one asks. */
static qkind base_kind(qkind k)
{
    return k == Q_TDIST ? Q_DIST : k == Q_TWITHIN ? Q_WITHIN : k == Q_TCOLLIDE ? Q_COLLIDE
                                                  : k == Q_THISTORY ? Q_HISTORY : k;
}

static bool tracked(qkind k)
{
    return k >= Q_TDIST;
}

typedef struct answer {
    double distance;
    bool flag; /* within or colliding */
    long bv, tri; /* Jettison's work on this pose */
} answer;

typedef struct run {
    double secs;
    long bv, tri;
} run;

static jt_mesh *jh, *js;

static run run_jt(qkind kind_asked, const jt_pose *poses, int n, bool containment, answer *ans)
{
    qkind kind = base_kind(kind_asked);
    jt_clear_tracker *tr = NULL;
    jt_error err;
    if (tracked(kind_asked) && jt_clear_tracker_create(jh, js, &tr, &err) != JT_OK) {
        fprintf(stderr, "bench_clear: jt_clear_tracker_create failed: %s\n", err.message);
        exit(1);
    }
    jt_clear_opts o = jt_clear_opts_default();
    o.no_containment = !containment;
    o.mode = kind == Q_WITHIN    ? JT_QUERY_WITHIN
             : kind == Q_COLLIDE ? JT_QUERY_COLLIDE
                                 : JT_QUERY_DISTANCE;
    o.margin = MARGIN;
    if (kind == Q_HISTORY) {
        o.tolerance = HISTORY_TOL;
        o.rel_tolerance = HISTORY_REL_TOL;
    }
    run r = {0, 0, 0};
    jt_clear_result res;
    double t0 = bench_now();
    for (int k = 0; k < n; k++) {
        jt_status st = tr != NULL ? jt_clear_tracker_query(tr, &poses[k], &o, &res, &err)
                                  : jt_clear_query(jh, js, &poses[k], &o, &res, &err);
        if (st != JT_OK) {
            fprintf(stderr, "bench_clear: jt_clear_query failed: %s\n", err.message);
            exit(1);
        }
        if (kind == Q_SEEDED) {
            o.seed_tri_a = res.tri_a;
            o.seed_tri_b = res.tri_b;
        }
        ans[k].distance = res.distance;
        ans[k].flag = kind == Q_WITHIN ? res.within : res.colliding;
        ans[k].bv = res.bv_tests;
        ans[k].tri = res.tri_tests;
        r.bv += res.bv_tests;
        r.tri += res.tri_tests;
    }
    r.secs = bench_now() - t0;
    jt_clear_tracker_destroy(tr);
    return r;
}

#ifdef JT_HAVE_FCL
static fcl_ref_model *fh, *fs;

static run run_fcl(qkind kind_asked, const jt_pose *poses, int n, answer *ans)
{
    qkind kind = kind_asked == Q_TDIST || kind_asked == Q_THISTORY ? Q_SEEDED
                                                                   : base_kind(kind_asked);
    run r = {0, 0, 0};
    fcl_ref_result res;
    int sa = -1, sb = -1;
    double t0 = bench_now();
    for (int k = 0; k < n; k++) {
        double rot[9], pos[3] = {poses[k].pos.x, poses[k].pos.y, poses[k].pos.z};
        for (int i = 0; i < 9; i++) {
            rot[i] = poses[k].rot.m[i / 3][i % 3];
        }
        switch (kind) {
        case Q_DIST:
        case Q_HISTORY: fcl_ref_distance(fh, fs, rot, pos, &res); break; /* FCL's exact */
        case Q_SEEDED:
            fcl_ref_distance_seeded(fh, fs, rot, pos, sa, sb, &res);
            sa = res.tri_a;
            sb = res.tri_b;
            break;
        case Q_WITHIN: fcl_ref_within(fh, fs, rot, pos, MARGIN, &res); break;
        case Q_COLLIDE: fcl_ref_collide(fh, fs, rot, pos, &res); break;
        default: exit(1); /* base_kind leaves no other */
        }
        ans[k].distance = res.distance;
        ans[k].flag = kind == Q_WITHIN ? res.within : res.colliding;
    }
    r.secs = bench_now() - t0;
    return r;
}
#endif

static const char *kind_name[] = {"distance",         "distance seeded",  "within 0.1 m",
                                  "collide",          "distance history_tol", "distance tracked",
                                  "within tracked",   "collide tracked",  "history_tol tracked"};

/* The median-time repeat of REPEATS, with Jettison and FCL interleaved (FCL not with
 * containment, which it does not test). */
static void measure(const char *set, qkind kind, const jt_pose *poses, int n, answer *ja,
                    answer *fa, bool containment)
{
    double tj[REPEATS], med_j, min_j;
    run rj = {0, 0, 0};
#ifdef JT_HAVE_FCL
    double tf[REPEATS], med_f, min_f;
#else
    (void)fa;
#endif
    for (int r = 0; r < REPEATS; r++) {
        rj = run_jt(kind, poses, n, containment, ja);
        tj[r] = rj.secs;
#ifdef JT_HAVE_FCL
        tf[r] = containment ? 0 : run_fcl(kind, poses, n, fa).secs;
#endif
    }
    bench_stats(tj, REPEATS, &med_j, &min_j);
    char label[64];
    snprintf(label, sizeof label, "%s%s", kind_name[kind], containment ? " +containment" : "");
    printf("  %-10s %-27s jettison %9.0f q/s (%6.1f us)", set, label, n / med_j, 1e6 * med_j / n);
#ifdef JT_HAVE_FCL
    if (!containment) {
        bench_stats(tf, REPEATS, &med_f, &min_f);
        printf("  fcl %8.0f q/s (%6.1f us)  ratio %5.2f", n / med_f, 1e6 * med_f / n,
               med_f / med_j);
    }
#endif
    printf("  [bv %.0f tri %.0f per query]\n", (double)rj.bv / n, (double)rj.tri / n);
}

#ifdef JT_HAVE_FCL
static void compare(const char *set, qkind kind, const answer *ja, const answer *fa, int n,
                    const answer *exact)
{
    double maxd = 0;
    int flags = 0, count = 0;
    bool exact_distance = kind == Q_DIST || kind == Q_SEEDED || kind == Q_TDIST;
    bool within = base_kind(kind) == Q_WITHIN;
    for (int k = 0; k < n; k++) {
        if (exact_distance) {
            maxd = fmax(maxd, fabs(ja[k].distance - fa[k].distance));
        }
        if (within) {
            bool want = exact[k].distance < MARGIN;
            flags += (ja[k].flag != want) + (fa[k].flag != want);
        } else {
            flags += ja[k].flag != fa[k].flag;
        }
        count += fa[k].flag;
    }
    char dist[64] = "";
    if (exact_distance) {
        snprintf(dist, sizeof dist, "max |d_jettison - d_fcl| %.3g m, ", maxd);
    }
    printf("  %-10s %-27s agree: %sflag mismatches %d (%d of %d %s)\n", set, kind_name[kind], dist,
           flags, count, n, within ? "within" : "colliding");
}
#endif

static void pose_set(const char *set, const jt_pose *poses, int n, bool seeded)
{
    answer *ja = calloc((size_t)n, sizeof *ja), *fa = calloc((size_t)n, sizeof *fa);
    answer *exact = calloc((size_t)n, sizeof *exact);
    double dmin = INFINITY, dmax = 0;
    int hits = 0;
    for (int kind = Q_DIST; kind <= Q_TCOLLIDE; kind++) {
        if ((kind == Q_SEEDED || tracked((qkind)kind)) && !seeded) {
            continue;
        }
        if (kind == Q_HISTORY) {
            continue; /* the dense case's */
        }
        measure(set, (qkind)kind, poses, n, ja, fa, false);
        if (kind == Q_DIST) {
            memcpy(exact, ja, sizeof *ja * (size_t)n);
            for (int k = 0; k < n; k++) {
                dmin = fmin(dmin, ja[k].distance);
                dmax = fmax(dmax, ja[k].distance);
                hits += ja[k].flag;
            }
        }
#ifdef JT_HAVE_FCL
        compare(set, (qkind)kind, ja, fa, n, exact);
#endif
    }
    measure(set, Q_DIST, poses, n, ja, fa, true);
    printf("  %-10s %d poses: distance %.4f .. %.3f m, %d colliding\n", set, n, dmin, dmax, hits);
    free(ja);
    free(fa);
    free(exact);
}

/* Frees both meshes, their Jettison and FCL models and the generated arrays. */
static void teardown(gmesh *h, gmesh *s)
{
    jt_mesh_destroy(jh);
    jt_mesh_destroy(js);
#ifdef JT_HAVE_FCL
    fcl_ref_model_free(fh);
    fcl_ref_model_free(fs);
#endif
    gm_free(h);
    gm_free(s);
}

/* ---- the dense case (bench_dense.h) ---------------------------------------------------------- */

enum { N_DTRAJ = 2000, N_DRAND = 500, N_SUB = 20 };
#define SUB_MAX_D 0.05 /* m: near pairs are counted on poses closer than this */

/* Bytes of the heap in use (glibc: small blocks and mmapped ones). */
static size_t heap_in_use(void)
{
    struct mallinfo2 mi = mallinfo2();
    return mi.uordblks + mi.hblkhd;
}

/* jt_mesh_from_arrays on g `repeats` times: the last mesh, the median time (s) and the heap the
 * last one keeps (bytes); exits on failure. */
static jt_mesh *build_timed(const gmesh *g, const char *what, int repeats, double *secs,
                            long long *bytes)
{
    double tb[REPEATS], mn;
    jt_mesh *m = NULL;
    for (int r = 0; r < repeats; r++) {
        jt_mesh_destroy(m);
        size_t m0 = heap_in_use();
        double t1 = bench_now();
        jt_error err;
        if (jt_mesh_from_arrays(g->xyz, g->nv, g->tri, g->nt, g->part, g->names, g->n_parts, NULL,
                                &m, &err) != JT_OK) {
            fprintf(stderr, "bench_clear: %s mesh: %s\n", what, err.message);
            exit(1);
        }
        tb[r] = bench_now() - t1;
        *bytes = (long long)heap_in_use() - (long long)m0;
    }
    bench_stats(tb, repeats, secs, &mn);
    return m;
}

#ifdef JT_HAVE_FCL
/* FCL's model of g, built `repeats` times, as build_timed. */
static fcl_ref_model *fcl_timed(const gmesh *g, int repeats, double *secs, long long *bytes)
{
    double tb[REPEATS], mn;
    fcl_ref_model *m = NULL;
    for (int r = 0; r < repeats; r++) {
        fcl_ref_model_free(m);
        size_t m0 = heap_in_use();
        double t1 = bench_now();
        m = fcl_ref_model_new(g->xyz, g->nv, g->tri, g->nt);
        tb[r] = bench_now() - t1;
        *bytes = (long long)heap_in_use() - (long long)m0;
        if (m == NULL) {
            fprintf(stderr, "bench_clear: FCL refused the helicopter\n");
            exit(1);
        }
    }
    bench_stats(tb, repeats, secs, &mn);
    return m;
}
#endif

/* Timing of one kind: the median of `repeats`, Jettison and FCL interleaved (FCL's exact
 * distance stands for FCL in Q_HISTORY: the caller passes its time). */
static void dense_time(qkind kind, const jt_pose *poses, int n, int repeats, answer *ja, answer *fa,
                       double *med_j, double *med_f)
{
    double tj[REPEATS], tf[REPEATS], mn;
    for (int r = 0; r < repeats; r++) {
        tj[r] = run_jt(kind, poses, n, false, ja).secs;
#ifdef JT_HAVE_FCL
        tf[r] = kind == Q_HISTORY ? 0 : run_fcl(kind, poses, n, fa).secs;
#else
        (void)fa;
        tf[r] = 0;
#endif
    }
    bench_stats(tj, repeats, med_j, &mn);
    if (kind != Q_HISTORY) {
        bench_stats(tf, repeats, med_f, &mn);
    }
}

typedef struct dense_geo {
    const gmesh *h, *s;
    const tri_grid *grid;
    int *stamp, stamp_id;
} dense_geo;

static void dense_set(const char *set, const jt_pose *poses, int n, bool seeded, int repeats,
                      dense_geo *geo)
{
    enum { NK = Q_THISTORY + 1 };
    answer *ja[NK], *fa[NK];
    double mj[NK] = {0}, mf[NK] = {0};
    bool on[NK];
    for (int k = 0; k < NK; k++) {
        on[k] = (k != Q_SEEDED && !tracked((qkind)k)) || seeded;
        ja[k] = calloc((size_t)n, sizeof *ja[k]);
        fa[k] = calloc((size_t)n, sizeof *fa[k]);
        if (ja[k] == NULL || fa[k] == NULL) {
            exit(1);
        }
        if (on[k]) {
            dense_time((qkind)k, poses, n, repeats, ja[k], fa[k], &mj[k], &mf[k]);
        }
    }
    mf[Q_HISTORY] = mf[Q_DIST];
    const answer *exact = ja[Q_DIST];
    /* the subsample: up to N_SUB poses spread over those with 0 < d < SUB_MAX_D */
    int *cand = malloc(sizeof *cand * (size_t)n), nc = 0, sub[N_SUB], ns = 0;
    double dmin = INFINITY, dmax = 0;
    int hits = 0;
    for (int k = 0; k < n; k++) {
        dmin = fmin(dmin, exact[k].distance);
        dmax = fmax(dmax, exact[k].distance);
        hits += exact[k].flag;
        if (exact[k].distance > 0 && exact[k].distance < SUB_MAX_D) {
            cand[nc++] = k;
        }
    }
    for (ns = 0; ns < N_SUB && ns < nc; ns++) {
        sub[ns] = cand[(long)ns * nc / (nc < N_SUB ? nc : N_SUB)];
    }
    double near = 0, grid_err = 0;
    long near_min = 0, near_max = 0;
    for (int i = 0; i < ns; i++) {
        double gmin;
        long c = grid_near_pairs(geo->grid, geo->h, geo->s, &poses[sub[i]], exact[sub[i]].distance,
                                 geo->stamp, &geo->stamp_id, &gmin);
        near += (double)c / ns;
        near_min = i == 0 ? c : (c < near_min ? c : near_min);
        near_max = c > near_max ? c : near_max;
        grid_err = fmax(grid_err, fabs(gmin - exact[sub[i]].distance));
    }
    printf("  %-10s %d poses: distance %.4f .. %.3f m, %d colliding; subsample %d of the %d with "
           "0 < d < %.2f m\n",
           set, n, dmin, dmax, hits, ns, nc, SUB_MAX_D);
    printf("  %-10s %-21s %11s %9s %6s %9s %9s | %11s %10s\n", set, "kind", "jettison us", "fcl us",
           "ratio", "bv/query", "tri/query", "sub tri/q", "near pairs");
    for (int k = 0; k < NK; k++) {
        if (!on[k]) {
            continue;
        }
        double bv = 0, tri = 0, stri = 0;
        for (int i = 0; i < n; i++) {
            bv += (double)ja[k][i].bv / n;
            tri += (double)ja[k][i].tri / n;
        }
        for (int i = 0; i < ns; i++) {
            stri += (double)ja[k][sub[i]].tri / ns;
        }
        printf("  %-10s %-21s %11.1f", set, kind_name[k], 1e6 * mj[k] / n);
#ifdef JT_HAVE_FCL
        printf(" %9.1f %6.2f", 1e6 * mf[k] / n, mf[k] / mj[k]);
#else
        printf(" %9s %6s", "-", "-");
#endif
        printf(" %9.0f %9.0f | %11.1f %10.1f\n", bv, tri, stri, near);
    }
#ifdef JT_HAVE_FCL
    if (on[Q_THISTORY]) {
        printf("  %-10s %-21s against FCL's exact (unseeded) distance, as the issue's target "
               "reads: ratio %.2f\n",
               set, kind_name[Q_THISTORY], mf[Q_DIST] / mj[Q_THISTORY]);
    }
#endif
    printf("  %-10s near pairs (pairs within 1 mm of the exact distance, hash grid + "
           "jt_tri_tri_distance) on the %d poses: mean %.1f, min %ld, max %ld; grid's least "
           "distance vs exact: max |diff| %.3g m\n",
           set, ns, near, near_min, near_max, grid_err);
#ifdef JT_HAVE_FCL
    for (int k = Q_DIST; k <= Q_TCOLLIDE; k++) {
        if (on[k] && k != Q_HISTORY) {
            compare(set, (qkind)k, ja[k], fa[k], n, exact);
        }
    }
    /* history_tol against FCL's exact distance: within its tolerance above, never below */
    for (int h = Q_HISTORY; h <= Q_THISTORY; h += Q_THISTORY - Q_HISTORY) {
        if (!on[h]) {
            continue;
        }
        double maxd = 0;
        int outside = 0, flags = 0, count = 0;
        for (int k = 0; k < n; k++) {
            double dj = ja[h][k].distance, df = fa[Q_DIST][k].distance;
            maxd = fmax(maxd, fabs(dj - df));
            outside += dj > df + fmax(HISTORY_TOL, HISTORY_REL_TOL * df) + 1e-9 || dj < df - 1e-9;
            flags += ja[h][k].flag != fa[Q_DIST][k].flag;
            count += fa[Q_DIST][k].flag;
        }
        printf("  %-10s %-27s agree: max |d_jettison - d_fcl exact| %.3g m, %d outside "
               "[d, d + max(%g, %g d)], flag mismatches %d (%d of %d colliding)\n",
               set, kind_name[h], maxd, outside, HISTORY_TOL, HISTORY_REL_TOL, flags, count, n);
    }
#endif
    for (int k = 0; k < NK; k++) {
        free(ja[k]);
        free(fa[k]);
    }
    free(cand);
}

static int dense_main(int target, bool quick)
{
    bench_print_machine();
    int repeats = quick ? 1 : REPEATS, n_traj = quick ? 200 : N_DTRAJ,
        n_rand = quick ? 100 : N_DRAND;
    gmesh h = {0}, s = {0};
    double t0 = bench_now(), a = dense_helicopter(&h, target), tgen = bench_now() - t0;
    dense_tank(&s);
    double emax, emean, smax, smean;
    gm_edges(&h, &emax, &emean);
    gm_edges(&s, &smax, &smean);
    printf("dense helicopter (smooth: super-ellipse fuselage, tapered tail boom, skids on cross "
           "tubes) for %d triangles: %d triangles, %d vertices, spacing %.4f m, max edge %.4f m, "
           "mean edge %.4f m (generated in %.2f s)\n",
           target, h.nt, h.nv, a, emax, emean, tgen);
    printf("  parts:");
    for (int p = 0; p < h.n_parts; p++) {
        int c = 0;
        for (int i = 0; i < h.nt; i++) {
            c += h.part[i] == p;
        }
        printf("%s %s %d", p ? "," : "", h.names[p], c);
    }
    printf("\nstore (tank + fins) %d triangles, max edge %.4f m\n", s.nt, smax);
    jt_error err;
    double tb[REPEATS], med, unused;
    long long bytes = 0;
    jh = build_timed(&h, "helicopter", repeats, &med, &bytes);
    long long store_bytes;
    js = build_timed(&s, "store", 1, &unused, &store_bytes);
    const jt_mesh_report *rh = jt_mesh_get_report(jh), *rs = jt_mesh_get_report(js);
    printf("meshes: helicopter %d triangles kept, %d parts, %d open edges; store %d triangles, "
           "%d parts\n",
           rh->triangles, rh->parts, rh->open_edges, rs->triangles, rs->parts);
    printf("%d repeat%s, median; us per query; ratio = fcl time / jettison time (history_tol: "
           "against FCL's exact distance); jettison with containment off (as FCL)\n",
           repeats, repeats > 1 ? "s" : "");
    printf("  build helicopter  jettison %8.1f ms (%.2f s per 1M triangles), %.1f bytes per "
           "triangle (mallinfo2, jt_mesh_from_arrays)\n",
           1e3 * med, med * 1e6 / h.nt, (double)bytes / h.nt);
    /* the trees alone (bvh_build, which jt_mesh_from_arrays runs after welding and checking) */
    for (int r = 0; r < repeats; r++) {
        bvh tree;
        double t1 = bench_now();
        if (bvh_build(h.xyz, h.tri, h.part, h.nt, h.n_parts, &tree, &err) != JT_OK) {
            fprintf(stderr, "bench_clear: bvh_build: %s\n", err.message);
            return 1;
        }
        tb[r] = bench_now() - t1;
        bytes = (long long)tree.n_nodes * (long long)sizeof *tree.nodes +
                (long long)h.nt * (long long)(sizeof *tree.tri + 2 * sizeof(int));
        if (r + 1 == repeats) {
            printf("  build trees       jettison %8.1f ms (%.2f s per 1M triangles), %.1f bytes "
                   "per triangle (bvh_build alone: %d nodes of %zu bytes, triangles in leaf "
                   "order and their indices), depth %d\n",
                   1e3 * tb[r], tb[r] * 1e6 / h.nt, (double)bytes / h.nt, tree.n_nodes,
                   sizeof *tree.nodes, tree.depth);
        }
        bvh_free(&tree);
    }
#ifdef JT_HAVE_FCL
    fh = fcl_timed(&h, repeats, &med, &bytes);
    printf("  build helicopter  fcl      %8.1f ms (%.2f s per 1M triangles), %.1f bytes per "
           "triangle (mallinfo2, BVHModel<OBBRSS>)\n",
           1e3 * med, med * 1e6 / h.nt, (double)bytes / h.nt);
    fs = fcl_ref_model_new(s.xyz, s.nv, s.tri, s.nt);
    printf("  FCL %s\n", fcl_ref_version());
#else
    printf("  FCL was not found at configure time: Jettison alone\n");
#endif
    jt_pose *traj = malloc(sizeof *traj * (size_t)n_traj),
            *rnd = malloc(sizeof *rnd * (size_t)n_rand);
    if (traj == NULL || rnd == NULL) {
        return 1;
    }
    double d_first, worst = make_slide(jh, js, traj, n_traj, &d_first);
    printf("  slide: %d poses along the fuselage's right side, first distance %.5f m (wanted "
           "%.3f), gap growing to %.2f m, max |distance - wanted| %.2g m\n",
           n_traj, d_first, DENSE_START_GAP, DENSE_END_GAP, worst);
    make_random(&h, &s, rnd, n_rand);
    tri_grid grid;
    t0 = bench_now();
    grid_build(&grid, &h, 0.04);
    printf("  near-pair grid: 4 cm cells, %d entries, built in %.2f s\n", grid.start[grid.mask + 1],
           bench_now() - t0);
    dense_geo geo = {&h, &s, &grid, calloc((size_t)h.nt, sizeof(int)), 0};
    if (geo.stamp == NULL) {
        return 1;
    }
    dense_set("slide", traj, n_traj, true, repeats, &geo);
    dense_set("random", rnd, n_rand, false, repeats, &geo);
    free(geo.stamp);
    grid_free(&grid);
    free(traj);
    free(rnd);
    teardown(&h, &s);
    return 0;
}

int main(int argc, char **argv)
{
    int target = 0;
    bool quick = false;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--dense") == 0 && i + 1 < argc &&
            (target = parse_count(argv[i + 1])) > 0) {
            i++;
        } else if (strcmp(argv[i], "--quick") == 0) {
            quick = true;
        } else {
            fprintf(stderr, "usage: bench_clear [--dense 300k|1M|COUNT] [--quick]\n");
            return 2;
        }
    }
    if (target > 0) {
        return dense_main(target, quick);
    }
    if (quick) {
        fprintf(stderr, "bench_clear: --quick goes with --dense\n");
        return 2;
    }
    bench_print_machine();
    gmesh h = {0}, s = {0};
    make_helicopter(&h);
    make_tank(&s);
    jt_error err;
    double med, unused;
    long long bytes;
    jh = build_timed(&h, "helicopter", REPEATS, &med, &bytes);
    js = build_timed(&s, "store", 1, &unused, &bytes);
    const jt_mesh_report *rh = jt_mesh_get_report(jh), *rs = jt_mesh_get_report(js);
    printf("helicopter (ROBIN x %.0f + pylons, wings, skids) %d triangles, %d parts, %d open "
           "edges; store (tank + fins) %d triangles, %d parts\n",
           SCALE, rh->triangles, rh->parts, rh->open_edges, rs->triangles, rs->parts);
    printf("%d repeats, median; queries/s and us per query; ratio = jettison q/s / fcl q/s; "
           "jettison with containment off unless +containment\n",
           REPEATS);
    printf("  build helicopter          jettison %8.1f ms (jt_mesh_from_arrays: weld, checks, BVH)",
           1e3 * med);
#ifdef JT_HAVE_FCL
    fh = fcl_timed(&h, REPEATS, &med, &bytes);
    printf("  fcl %8.1f ms (BVHModel<OBBRSS>)", 1e3 * med);
    fs = fcl_ref_model_new(s.xyz, s.nv, s.tri, s.nt);
    printf("\n  FCL %s\n", fcl_ref_version());
#else
    printf("\n  FCL was not found at configure time: Jettison alone\n");
#endif
    jt_pose *traj = malloc(sizeof *traj * N_TRAJ), *rnd = malloc(sizeof *rnd * N_RAND);
    make_trajectory(traj);
    make_random(&h, &s, rnd, N_RAND);
    pose_set("trajectory", traj, N_TRAJ, true);
    /* the start of the drop alone, while the tank is within 0.5 m of the helicopter */
    int n_near = 0;
    {
        jt_clear_opts o = jt_clear_opts_default();
        o.no_containment = true;
        jt_clear_result res;
        while (n_near < N_TRAJ && jt_clear_query(jh, js, &traj[n_near], &o, &res, &err) == JT_OK &&
               res.distance < 0.5) {
            n_near++;
        }
    }
    if (n_near > 0) {
        pose_set("traj<0.5m", traj, n_near, true);
    }
    pose_set("random", rnd, N_RAND, false);
    free(traj);
    free(rnd);
    teardown(&h, &s);
    return 0;
}
