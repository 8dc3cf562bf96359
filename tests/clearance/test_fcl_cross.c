/* jt_clear_query against FCL 0.7 (tests/clearance/fcl_ref.cpp: OBBRSS trees, exact distance) on
 * generated meshes (a UV sphere, a subdivided box, a torus, a bumpy open sheet) at a few hundred
 * random poses per pair of meshes, from far apart to overlapping, from a fixed-seed generator.
 * Containment is off (FCL tests surfaces only). Asserted per pose:
 * - collision flags equal (Jettison's DISTANCE and COLLIDE modes, FCL's collide and distance);
 * - apart: the distances equal to 1e-9 m; each side's points |pa - pb| = distance apart, each on
 *   the triangle it names; the points of the two equal when the minimum is unique (decided
 *   by brute force: every triangle pair within 1e-7 m of the minimum has the same closest
 *   points), else counted as a tie;
 * - the coherence seed (a random pair, and FCL's answer) changes no distance;
 * - WITHIN's flag equals (FCL distance < margin), its witness closer than the margin.
 * Then near-contact poses (gaps and sinkings of 1e-6 .. 1e-3 m) and structured contacts of
 * cubes (face, edge, vertex; touching exactly, overlapping) under the same checks.
 * The counts per category are printed, and each must be non-zero. Also: FCL's conventions
 * (nearest points in the world frame, triangle ids the input order) on two boxes placed apart.
 * Skipped (77) when FCL was absent at configure time, unless JT_REQUIRE_FCL=1. */
#include "jt_test.h"

#include "clearance/tri_dist.h"
#include "jettison/clearance.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#ifdef JT_HAVE_FCL
#include "fcl_ref.h"

/* ---- a fixed-seed generator (splitmix64) ----------------------------------------------------- */

static uint64_t rng_state = 0x243f6a8885a308d3u;

static uint64_t rng_next(void)
{
    uint64_t z = (rng_state += 0x9e3779b97f4a7c15u);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
    return z ^ (z >> 31);
}

static double rng_uniform(void) /* [0, 1) */
{
    return (double)(rng_next() >> 11) * 0x1.0p-53;
}

static double rng_normal(void)
{
    double u = rng_uniform(), v = rng_uniform();
    return sqrt(-2.0 * log(1.0 - u)) * cos(2.0 * JT_PI * v);
}

static jt_vec3 rng_dir(void)
{
    jt_vec3 d = {rng_normal(), rng_normal(), rng_normal()};
    return jt_vec3_normalize(d);
}

static jt_mat3 rng_rotation(void)
{
    jt_quat q = {rng_normal(), rng_normal(), rng_normal(), rng_normal()};
    return jt_quat_to_mat3(jt_quat_normalize(q));
}

/* ---- generated meshes ------------------------------------------------------------------------ */

typedef struct gen_mesh {
    const char *name;
    double *xyz;
    int *tri;
    int nv, nt;
    double radius; /* of a sphere about the origin holding it */
    jt_mesh *jt;
    fcl_ref_model *fcl;
} gen_mesh;

static void gen_alloc(gen_mesh *g, int nv, int nt)
{
    g->xyz = calloc((size_t)nv * 3, sizeof *g->xyz);
    g->tri = calloc((size_t)nt * 3, sizeof *g->tri);
    assert_non_null(g->xyz);
    assert_non_null(g->tri);
}

static void gen_v(gen_mesh *g, double x, double y, double z)
{
    g->xyz[3 * g->nv] = x;
    g->xyz[3 * g->nv + 1] = y;
    g->xyz[3 * g->nv + 2] = z;
    g->nv++;
}

static void gen_t(gen_mesh *g, int a, int b, int c)
{
    g->tri[3 * g->nt] = a;
    g->tri[3 * g->nt + 1] = b;
    g->tri[3 * g->nt + 2] = c;
    g->nt++;
}

static void gen_quad(gen_mesh *g, int a, int b, int c, int d) /* a b c d counter-clockwise */
{
    gen_t(g, a, b, c);
    gen_t(g, a, c, d);
}

/* UV sphere: nu around, nv rings between the poles, fans at the poles (no degenerate quads). */
static void gen_sphere(gen_mesh *g, double r, int nu, int nvr)
{
    gen_alloc(g, 2 + nu * (nvr - 1), 2 * nu * (nvr - 1));
    gen_v(g, 0, 0, r);
    for (int i = 1; i < nvr; i++) {
        double th = JT_PI * i / nvr;
        for (int j = 0; j < nu; j++) {
            double ph = 2.0 * JT_PI * j / nu;
            gen_v(g, r * sin(th) * cos(ph), r * sin(th) * sin(ph), r * cos(th));
        }
    }
    gen_v(g, 0, 0, -r);
    int south = g->nv - 1;
    for (int j = 0; j < nu; j++) {
        int j1 = (j + 1) % nu;
        gen_t(g, 0, 1 + j, 1 + j1);
        for (int i = 1; i < nvr - 1; i++) {
            int a = 1 + (i - 1) * nu;
            int b = 1 + i * nu;
            gen_quad(g, a + j, b + j, b + j1, a + j1);
        }
        int last = 1 + (nvr - 2) * nu;
        gen_t(g, last + j, south, last + j1);
    }
}

/* A box of half-sides h, each face an n x n grid (its vertices welded by jt_mesh). */
static void gen_box(gen_mesh *g, jt_vec3 h, int n)
{
    gen_alloc(g, 6 * (n + 1) * (n + 1), 12 * n * n);
    for (int axis = 0; axis < 3; axis++) {
        for (int side = -1; side <= 1; side += 2) {
            int base = g->nv;
            int u = (axis + 1) % 3, v = (axis + 2) % 3;
            for (int i = 0; i <= n; i++) {
                for (int j = 0; j <= n; j++) {
                    double c[3];
                    c[axis] = side;
                    c[u] = -1.0 + 2.0 * i / n;
                    c[v] = -1.0 + 2.0 * j / n;
                    gen_v(g, c[0] * h.x, c[1] * h.y, c[2] * h.z);
                }
            }
            for (int i = 0; i < n; i++) {
                for (int j = 0; j < n; j++) {
                    int a = base + i * (n + 1) + j, b = a + n + 1;
                    if (side > 0) {
                        gen_quad(g, a, b, b + 1, a + 1);
                    } else {
                        gen_quad(g, a, a + 1, b + 1, b);
                    }
                }
            }
        }
    }
}

static void gen_torus(gen_mesh *g, double big, double small, int nu, int nvr)
{
    gen_alloc(g, nu * nvr, 2 * nu * nvr);
    for (int i = 0; i < nu; i++) {
        double a = 2.0 * JT_PI * i / nu;
        for (int j = 0; j < nvr; j++) {
            double b = 2.0 * JT_PI * j / nvr;
            double rr = big + small * cos(b);
            gen_v(g, rr * cos(a), rr * sin(a), small * sin(b));
        }
    }
    for (int i = 0; i < nu; i++) {
        for (int j = 0; j < nvr; j++) {
            int i1 = (i + 1) % nu, j1 = (j + 1) % nvr;
            gen_quad(g, i * nvr + j, i1 * nvr + j, i1 * nvr + j1, i * nvr + j1);
        }
    }
}

/* An open sheet z = a sin(3x) cos(2y) + a/2 sin(7 x y) over [-s, s]^2, n x n cells. */
static void gen_sheet(gen_mesh *g, double s, double amp, int n)
{
    gen_alloc(g, (n + 1) * (n + 1), 2 * n * n);
    for (int i = 0; i <= n; i++) {
        for (int j = 0; j <= n; j++) {
            double x = -s + 2.0 * s * i / n, y = -s + 2.0 * s * j / n;
            gen_v(g, x, y, amp * sin(3.0 * x) * cos(2.0 * y) + 0.5 * amp * sin(7.0 * x * y));
        }
    }
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++) {
            int a = i * (n + 1) + j, b = a + n + 1;
            if ((i + j) % 2 == 0) {
                gen_quad(g, a, b, b + 1, a + 1);
            } else {
                gen_t(g, a, b, a + 1);
                gen_t(g, b, b + 1, a + 1);
            }
        }
    }
}

static void gen_finish(gen_mesh *g, const char *name)
{
    g->name = name;
    g->radius = 0;
    for (int i = 0; i < g->nv; i++) {
        jt_vec3 p = {g->xyz[3 * i], g->xyz[3 * i + 1], g->xyz[3 * i + 2]};
        g->radius = fmax(g->radius, jt_vec3_norm(p));
    }
    jt_error err;
    assert_int_equal(
        jt_mesh_from_arrays(g->xyz, g->nv, g->tri, g->nt, NULL, NULL, 1, NULL, &g->jt, &err),
        JT_OK);
    /* nothing dropped: Jettison's triangle i is the arrays' triangle i (FCL's b1/b2) */
    assert_int_equal(jt_mesh_triangle_count(g->jt), g->nt);
    for (int i = 0; i < g->nt; i++) {
        assert_int_equal(jt_mesh_triangle_facet(g->jt, i), i);
    }
    g->fcl = fcl_ref_model_new(g->xyz, g->nv, g->tri, g->nt);
    assert_non_null(g->fcl);
}

static void gen_free(gen_mesh *g)
{
    jt_mesh_destroy(g->jt);
    fcl_ref_model_free(g->fcl);
    free(g->xyz);
    free(g->tri);
}

static void tri_of(const gen_mesh *g, int t, jt_vec3 out[3])
{
    for (int k = 0; k < 3; k++) {
        const double *p = g->xyz + 3 * g->tri[3 * t + k];
        out[k] = (jt_vec3){p[0], p[1], p[2]};
    }
}

static void flat_pose(const jt_pose *p, double rot[9], double pos[3])
{
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            rot[3 * i + j] = p->rot.m[i][j];
        }
    }
    pos[0] = p->pos.x;
    pos[1] = p->pos.y;
    pos[2] = p->pos.z;
}

/* ---- checks ---------------------------------------------------------------------------------- */

#define DIST_TOL 1e-9  /* m: distances of the two */
#define ON_TOL 1e-9    /* m: a point on the triangle it names */
#define TIE_GAP 1e-7   /* m: triangle pairs this close to the minimum are candidates for it */
#define POINT_TOL 1e-6 /* m: the points of the two, for a unique minimum */

/* Distance of point p (A's frame) to triangle t of g placed by pose (NULL: A itself). */
static double dist_to_tri(const gen_mesh *g, int t, const jt_pose *pose, jt_vec3 p)
{
    jt_vec3 v[3], w[3];
    assert_true(t >= 0 && t < g->nt);
    tri_of(g, t, v);
    if (pose != NULL) {
        jt_tri_transform(pose->rot, pose->pos, v, w);
    } else {
        memcpy(w, v, sizeof w);
    }
    return sqrt(jt_point_tri_closest(p, w).dist2);
}

static void check_points(const gen_mesh *a, const gen_mesh *b, const jt_pose *pose, double d,
                         jt_vec3 pa, jt_vec3 pb, int ta, int tb, const char *who)
{
    if (fabs(jt_vec3_dist(pa, pb) - d) > DIST_TOL) {
        fail_msg("%s: |pa - pb| = %.17g but distance %.17g", who, jt_vec3_dist(pa, pb), d);
    }
    double da = dist_to_tri(a, ta, NULL, pa), db = dist_to_tri(b, tb, pose, pb);
    if (da > ON_TOL || db > ON_TOL) {
        fail_msg("%s: point a %.3g m off triangle %d, point b %.3g m off triangle %d", who, da, ta,
                 db, tb);
    }
}

/* Is the minimum unique? Every triangle pair within TIE_GAP of d (brute force, pruned by
 * bounding spheres) must have its closest points within POINT_TOL of (pa, pb). */
static bool unique_minimum(const gen_mesh *a, const gen_mesh *b, const jt_pose *pose, double d,
                           jt_vec3 pa, jt_vec3 pb)
{
    static jt_vec3 cb[8192][4]; /* B's triangles in A's frame near A: vertices, then centre */
    static double rb[8192];
    assert_true(b->nt <= 8192);
    double bound = d + TIE_GAP;
    int nb = 0;
    for (int j = 0; j < b->nt; j++) {
        jt_vec3 v[3];
        tri_of(b, j, v);
        jt_tri_transform(pose->rot, pose->pos, v, cb[nb]);
        cb[nb][3] =
            jt_vec3_scale(jt_vec3_add(cb[nb][0], jt_vec3_add(cb[nb][1], cb[nb][2])), 1.0 / 3);
        rb[nb] = 0;
        for (int k = 0; k < 3; k++) {
            rb[nb] = fmax(rb[nb], jt_vec3_dist(cb[nb][k], cb[nb][3]));
        }
        /* only triangles that can come within the bound of A's sphere about its origin */
        if (jt_vec3_norm(cb[nb][3]) - rb[nb] - a->radius <= bound) {
            nb++;
        }
    }
    for (int i = 0; i < a->nt; i++) {
        jt_vec3 v[3];
        tri_of(a, i, v);
        jt_vec3 c = jt_vec3_scale(jt_vec3_add(v[0], jt_vec3_add(v[1], v[2])), 1.0 / 3);
        double r = fmax(jt_vec3_dist(v[0], c), fmax(jt_vec3_dist(v[1], c), jt_vec3_dist(v[2], c)));
        if (jt_vec3_dist(c, pose->pos) - r - b->radius > bound) {
            continue; /* beyond B's sphere */
        }
        for (int j = 0; j < nb; j++) {
            if (jt_vec3_dist(c, cb[j][3]) - r - rb[j] > bound) {
                continue;
            }
            jt_tri_dist t = jt_tri_tri_distance(v, cb[j]);
            if (t.dist <= bound &&
                (jt_vec3_dist(t.p_a, pa) > POINT_TOL || jt_vec3_dist(t.p_b, pb) > POINT_TOL)) {
                return false;
            }
        }
    }
    return true;
}

typedef struct counts {
    int cases, colliding, apart, within, beyond, far, unique, ties, seeded;
} counts;

static void one_case(const gen_mesh *a, const gen_mesh *b, const jt_pose *pose, double margin,
                     counts *n)
{
    double rot[9], pos[3];
    flat_pose(pose, rot, pos);
    jt_error err;
    jt_clear_opts o = jt_clear_opts_default();
    o.no_containment = true;
    jt_clear_result jd, jw, jc, js;
    assert_int_equal(jt_clear_query(a->jt, b->jt, pose, &o, &jd, &err), JT_OK);
    fcl_ref_result fd, fc, fw, fs;
    assert_int_equal(fcl_ref_distance(a->fcl, b->fcl, rot, pos, &fd), 0);
    assert_int_equal(fcl_ref_collide(a->fcl, b->fcl, rot, pos, &fc), 0);
    n->cases++;
    char who[640]; /* a reproducer: the meshes and the pose */
    snprintf(who, sizeof who,
             "%s vs %s at pos (%.17g, %.17g, %.17g) rot [%.17g %.17g %.17g; %.17g %.17g %.17g; "
             "%.17g %.17g %.17g]",
             a->name, b->name, pos[0], pos[1], pos[2], rot[0], rot[1], rot[2], rot[3], rot[4],
             rot[5], rot[6], rot[7], rot[8]);

    o.mode = JT_QUERY_COLLIDE;
    assert_int_equal(jt_clear_query(a->jt, b->jt, pose, &o, &jc, &err), JT_OK);
    if (jd.colliding != fc.colliding || jc.colliding != fc.colliding ||
        fd.colliding != fc.colliding) {
        fail_msg("%s: colliding: jettison distance %d collide %d, fcl collide %d distance %d "
                 "(%.17g)",
                 who, jd.colliding, jc.colliding, fc.colliding, fd.colliding, fd.distance);
    }
    assert_false(jd.contained);

    o.mode = JT_QUERY_WITHIN;
    o.margin = margin;
    assert_int_equal(jt_clear_query(a->jt, b->jt, pose, &o, &jw, &err), JT_OK);
    assert_int_equal(fcl_ref_within(a->fcl, b->fcl, rot, pos, margin, &fw), 0);
    if (fabs(fd.distance - margin) > DIST_TOL) {
        bool want = fd.distance < margin;
        if (jw.within != want || fw.within != want) {
            fail_msg("%s: within %g: jettison %d, fcl within %d, fcl distance %.17g", who, margin,
                     jw.within, fw.within, fd.distance);
        }
    }
    if (jw.within && !jw.colliding) {
        assert_true(jw.distance < margin);
        assert_true(jw.distance >= fd.distance - DIST_TOL);
        check_points(a, b, pose, jw.distance, jw.point_a, jw.point_b, jw.tri_a, jw.tri_b,
                     "jettison within");
    }
    if (fw.within && !fw.colliding) {
        assert_close(fw.distance, fd.distance, DIST_TOL);
    }

    if (fc.colliding) {
        n->colliding++;
        assert_true(jd.distance == 0.0 && fd.distance == 0.0);
        /* the touching pairs each names must touch */
        jt_vec3 ta[3], tb[3], tbb[3];
        tri_of(a, jc.tri_a, ta);
        tri_of(b, jc.tri_b, tbb);
        jt_tri_transform(pose->rot, pose->pos, tbb, tb);
        assert_true(jt_tri_tri_intersect(ta, tb, NULL));
        tri_of(a, fc.tri_a, ta);
        tri_of(b, fc.tri_b, tbb);
        jt_tri_transform(pose->rot, pose->pos, tbb, tb);
        assert_true(jt_tri_tri_intersect(ta, tb, NULL));
        return;
    }
    n->apart++;
    if (fd.distance < margin) {
        n->within++;
    } else {
        n->beyond++;
    }
    if (fd.distance > 1.0) {
        n->far++;
    }
    if (fabs(jd.distance - fd.distance) > DIST_TOL) {
        fail_msg("%s: distance jettison %.17g, fcl %.17g (difference %.3g)", who, jd.distance,
                 fd.distance, jd.distance - fd.distance);
    }
    jt_vec3 fpa = {fd.pa[0], fd.pa[1], fd.pa[2]}, fpb = {fd.pb[0], fd.pb[1], fd.pb[2]};
    check_points(a, b, pose, jd.distance, jd.point_a, jd.point_b, jd.tri_a, jd.tri_b, "jettison");
    check_points(a, b, pose, fd.distance, fpa, fpb, fd.tri_a, fd.tri_b, "fcl");
    if (unique_minimum(a, b, pose, fd.distance, fpa, fpb)) {
        n->unique++;
        if (jt_vec3_dist(jd.point_a, fpa) > POINT_TOL ||
            jt_vec3_dist(jd.point_b, fpb) > POINT_TOL) {
            fail_msg("%s: unique minimum %.17g, but jettison's points (%.17g %.17g %.17g) (%.17g "
                     "%.17g %.17g) and fcl's (%.17g %.17g %.17g) (%.17g %.17g %.17g) differ",
                     who, fd.distance, jd.point_a.x, jd.point_a.y, jd.point_a.z, jd.point_b.x,
                     jd.point_b.y, jd.point_b.z, fpa.x, fpa.y, fpa.z, fpb.x, fpb.y, fpb.z);
        }
    } else {
        n->ties++;
    }

    /* coherence seeds change nothing: FCL's pair, a random pair */
    for (int s = 0; s < 2; s++) {
        o = jt_clear_opts_default();
        o.no_containment = true;
        o.seed_tri_a = s == 0 ? fd.tri_a : (int)(rng_next() % (uint64_t)a->nt);
        o.seed_tri_b = s == 0 ? fd.tri_b : (int)(rng_next() % (uint64_t)b->nt);
        assert_int_equal(jt_clear_query(a->jt, b->jt, pose, &o, &js, &err), JT_OK);
        assert_close(js.distance, fd.distance, DIST_TOL);
        assert_int_equal(
            fcl_ref_distance_seeded(a->fcl, b->fcl, rot, pos, o.seed_tri_a, o.seed_tri_b, &fs), 0);
        assert_close(fs.distance, fd.distance, DIST_TOL);
        n->seeded++;
    }
}

/* ---- tests ----------------------------------------------------------------------------------- */

enum { N_MESH = 4 };
static gen_mesh meshes[N_MESH];

static int group_setup(void **state)
{
    (void)state;
    memset(meshes, 0, sizeof meshes);
    gen_sphere(&meshes[0], 0.5, 32, 16);
    gen_finish(&meshes[0], "sphere");
    gen_box(&meshes[1], (jt_vec3){0.6, 0.35, 0.2}, 8);
    gen_finish(&meshes[1], "box");
    gen_torus(&meshes[2], 0.6, 0.18, 48, 20);
    gen_finish(&meshes[2], "torus");
    gen_sheet(&meshes[3], 0.7, 0.12, 30);
    gen_finish(&meshes[3], "sheet");
    for (int i = 0; i < N_MESH; i++) {
        printf("mesh %-6s %5d triangles, radius %.3f m\n", meshes[i].name, meshes[i].nt,
               meshes[i].radius);
    }
    return 0;
}

static int group_teardown(void **state)
{
    (void)state;
    for (int i = 0; i < N_MESH; i++) {
        gen_free(&meshes[i]);
    }
    return 0;
}

static void test_random_poses(void **state)
{
    (void)state;
    counts n = {0};
    const int per_pair = 24;
    for (int ia = 0; ia < N_MESH; ia++) {
        for (int ib = 0; ib < N_MESH; ib++) {
            const gen_mesh *a = &meshes[ia], *b = &meshes[ib];
            double reach = a->radius + b->radius;
            for (int k = 0; k < per_pair; k++) {
                /* a quarter far (1.2-3 reaches), the rest from deep overlap to just apart */
                double s = k % 4 == 0 ? 1.2 + 1.8 * rng_uniform() : 1.15 * rng_uniform();
                jt_pose pose = {rng_rotation(), jt_vec3_scale(rng_dir(), s * reach)};
                double margin = k % 2 == 0 ? 0.1 : 0.01 + 0.3 * rng_uniform();
                one_case(a, b, &pose, margin, &n);
            }
        }
    }
    printf("cases %d: colliding %d, apart %d (within margin %d, beyond %d, farther than 1 m %d); "
           "unique minimum (points compared) %d, ties %d; seeded queries %d\n",
           n.cases, n.colliding, n.apart, n.within, n.beyond, n.far, n.unique, n.ties, n.seeded);
    assert_true(n.colliding > 0);
    assert_true(n.within > 0);
    assert_true(n.beyond > 0);
    assert_true(n.far > 0);
    assert_true(n.unique > 0);
    assert_true(n.seeded > 0);
}

/* Near-touching: B brought to 1e-6 .. 1e-3 m of A along the closest direction, or sunk into it
 * by as much, where the flags and the margin test are most delicate. */
static void test_near_contact(void **state)
{
    (void)state;
    counts n = {0};
    for (int ia = 0; ia < N_MESH; ia++) {
        for (int ib = 0; ib < N_MESH; ib++) {
            const gen_mesh *a = &meshes[ia], *b = &meshes[ib];
            for (int k = 0; k < 6; k++) {
                jt_pose pose = {rng_rotation(),
                                jt_vec3_scale(rng_dir(), 1.1 * (a->radius + b->radius))};
                double rot[9], pos[3];
                flat_pose(&pose, rot, pos);
                fcl_ref_result f;
                assert_int_equal(fcl_ref_distance(a->fcl, b->fcl, rot, pos, &f), 0);
                if (f.colliding) {
                    continue;
                }
                /* move B along the closest direction to leave a gap g, or to sink by -g */
                double g = pow(10.0, -6.0 + 3.0 * rng_uniform()) * (k % 2 == 0 ? 1.0 : -1.0);
                jt_vec3 dir = jt_vec3_normalize(jt_vec3_sub((jt_vec3){f.pb[0], f.pb[1], f.pb[2]},
                                                            (jt_vec3){f.pa[0], f.pa[1], f.pa[2]}));
                pose.pos = jt_vec3_sub(pose.pos, jt_vec3_scale(dir, f.distance - g));
                one_case(a, b, &pose, 2.0 * fabs(g), &n);
            }
        }
    }
    printf("near contact: cases %d, colliding %d, apart %d (within margin %d), ties %d\n", n.cases,
           n.colliding, n.apart, n.within, n.ties);
    assert_true(n.apart > 0);
    assert_true(n.colliding > 0);
}

/* Structured contacts of a cube (edge 1, 4 x 4 per face) with itself and with a small sphere:
 * face to face (aligned and shifted), edge to edge, vertex to vertex, a sphere's vertex on a
 * face, at gaps from 1 cm to touching exactly and overlapping. Gaps of 1e-9 m and more, zero and
 * negative must agree; a gap of 1e-15 m is below Jettison's touching tolerance (64 eps times the
 * extent, docs/clearance.md), where the two may differ: printed, not asserted. Containment:
 * a sphere inside the cube touches no triangle, so FCL (and Jettison with no_containment) says
 * apart; Jettison with containment says contained. */
static void test_structured_contacts(void **state)
{
    (void)state;
    gen_mesh c = {0}, sm = {0};
    gen_box(&c, (jt_vec3){0.5, 0.5, 0.5}, 4);
    gen_finish(&c, "cube");
    gen_sphere(&sm, 0.1, 16, 8);
    gen_finish(&sm, "small sphere");
    const jt_mat3 id = jt_mat3_identity();
    const double gaps[] = {0.01, 1e-9, 1e-15, 0.0, -1e-15, -1e-9, -0.01};
    counts n = {0};
    for (int i = 0; i < 7; i++) {
        double g = gaps[i];
        const jt_pose poses[5] = {{id, {1.0 + g, 0, 0}},
                                  {id, {1.0 + g, 0.3, 0.2}},
                                  {id, {1.0 + g, 1.0 + g, 0}},
                                  {id, {1.0 + g, 1.0 + g, 1.0 + g}},
                                  {id, {0.6 + g, 0.05, 0.05}}};
        for (int k = 0; k < 5; k++) {
            const gen_mesh *b = k == 4 ? &sm : &c;
            if (g != 1e-15) {
                one_case(&c, b, &poses[k], 0.02, &n);
                continue;
            }
            double rot[9], pos[3];
            flat_pose(&poses[k], rot, pos);
            jt_clear_opts o = jt_clear_opts_default();
            o.no_containment = true;
            jt_clear_result j;
            jt_error err;
            fcl_ref_result f;
            assert_int_equal(jt_clear_query(c.jt, b->jt, &poses[k], &o, &j, &err), JT_OK);
            assert_int_equal(fcl_ref_distance(c.fcl, b->fcl, rot, pos, &f), 0);
            printf("gap 1e-15, %s at (%.17g, %.17g, %.17g): jettison colliding %d distance "
                   "%.3g, fcl colliding %d distance %.3g\n",
                   b->name, pos[0], pos[1], pos[2], j.colliding, j.distance, f.colliding,
                   f.distance);
            assert_true(fabs(j.distance - f.distance) < 1e-14);
        }
    }
    printf("structured: cases %d, colliding %d, apart %d, ties %d\n", n.cases, n.colliding, n.apart,
           n.ties);
    assert_true(n.colliding > 0 && n.ties > 0);
    jt_pose inside = {id, {0.1, 0.1, 0}};
    double rot[9], pos[3];
    flat_pose(&inside, rot, pos);
    fcl_ref_result f;
    jt_clear_result j;
    jt_error err;
    assert_int_equal(fcl_ref_collide(c.fcl, sm.fcl, rot, pos, &f), 0);
    assert_false(f.colliding);
    assert_int_equal(jt_clear_query(c.jt, sm.jt, &inside, NULL, &j, &err), JT_OK);
    assert_true(j.colliding && j.contained);
    gen_free(&c);
    gen_free(&sm);
}

/* FCL's conventions, which the wrapper relies on: nearest points in the world frame, b1/b2 the
 * input triangle order. Two unit cubes (12 triangles each), A rotated 90 degrees about z and moved
 * to (10, 0, 0); B at (10, 0, 3): face to face across z = 0.5 .. 2.5, a gap of 2. */
static void test_fcl_conventions(void **state)
{
    (void)state;
    gen_mesh c = {0};
    gen_box(&c, (jt_vec3){0.5, 0.5, 0.5}, 1);
    fcl_ref_model *m = fcl_ref_model_new(c.xyz, c.nv, c.tri, c.nt);
    assert_non_null(m);
    const double rz[9] = {0, -1, 0, 1, 0, 0, 0, 0, 1}, id[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    const double pa[3] = {10, 0, 0}, pb[3] = {10.2, 0.1, 3};
    fcl_ref_result r;
    assert_int_equal(fcl_ref_distance_placed(m, rz, pa, m, id, pb, &r), 0);
    assert_close(r.distance, 2.0, 1e-12);
    /* world frame: z of A's top face 0.5, of B's bottom face 2.5, x near 10 (not near 0) */
    assert_close(r.pa[2], 0.5, 1e-12);
    assert_close(r.pb[2], 2.5, 1e-12);
    assert_true(fabs(r.pa[0] - 10.0) <= 0.5 + 1e-12 && fabs(r.pb[0] - 10.2) <= 0.5 + 1e-12);
    /* b1, b2 index the arrays given: the world points lie on those triangles placed by their
     * objects' poses (a face-to-face tie, so any triangle touching the faces may be named) */
    jt_mat3 ra = {{{0, -1, 0}, {1, 0, 0}, {0, 0, 1}}};
    jt_pose place_a = {ra, {10, 0, 0}}, place_b = {jt_mat3_identity(), {10.2, 0.1, 3}};
    jt_vec3 wa = {r.pa[0], r.pa[1], r.pa[2]}, wb = {r.pb[0], r.pb[1], r.pb[2]};
    assert_true(dist_to_tri(&c, r.tri_a, &place_a, wa) < 1e-12);
    assert_true(dist_to_tri(&c, r.tri_b, &place_b, wb) < 1e-12);
    printf("FCL %s: nearest points in the world frame, b1/b2 input triangle indices\n",
           fcl_ref_version());
    fcl_ref_model_free(m);
    free(c.xyz);
    free(c.tri);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fcl_conventions),
        cmocka_unit_test(test_random_poses),
        cmocka_unit_test(test_near_contact),
        cmocka_unit_test(test_structured_contacts),
    };
    return cmocka_run_group_tests(tests, group_setup, group_teardown);
}

#else /* no FCL at configure time */

int main(void)
{
    const char *req = getenv("JT_REQUIRE_FCL");
    if (req != NULL && strcmp(req, "1") == 0) {
        fprintf(stderr, "FCL is required here (JT_REQUIRE_FCL=1) but CMake did not find it "
                        "(pkg-config fcl) or a C++ compiler at configure time: install Debian's "
                        "libfcl-dev and g++, then configure again\n");
        return 1;
    }
    printf("SKIPPED: FCL (Debian package libfcl-dev) was not found at configure time; "
           "jt_clear_query is not cross-checked against it\n");
    return 77; /* CTest's SKIP_RETURN_CODE */
}

#endif
