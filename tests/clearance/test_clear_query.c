/* Mesh-mesh queries (jt_clear_query, jt_mesh_point_inside). Oracles, all independent of the BVH:
 * - brute force over every triangle pair with the exact primitive jt_tri_tri_distance (itself
 *   checked against a long-double reference in test_tri_dist.c), on generated spheres, boxes,
 *   tori and random triangle soups at random poses from a fixed-seed generator;
 * - containment and point-in-solid by the generalised winding number (the sum of the solid
 *   angles of the triangles seen from the point, Van Oosterom & Strackee 1983), not by ray
 *   parity as the engine does;
 * - analytic configurations: parallel faces and crossed edges at known gaps, touching and
 *   coplanar faces, nested boxes (closed and open), tessellated spheres bounded by the sphere
 *   and by their inscribed ball, 1e5 m offsets;
 * - convex polyhedra (a box, a UV sphere): a point is inside iff it is behind every face plane. */
#include "jt_test.h"

#include "mesh/mesh_internal.h"
#include "clearance/tri_dist.h"
#include "clearance/clear_query_impl.h"
#include "jettison/clearance.h"

#include <math.h>
#include <omp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static const double pi = 3.14159265358979323846;

/* ---- random numbers (splitmix64: explicit, seeded state) ---------------------------------- */

static double rnd(uint64_t *s)
{
    return jt_test_uniform(s);
}

static double rrange(uint64_t *s, double lo, double hi)
{
    return lo + (hi - lo) * rnd(s);
}

static jt_vec3 rvec(uint64_t *s, double lo, double hi)
{
    return (jt_vec3){rrange(s, lo, hi), rrange(s, lo, hi), rrange(s, lo, hi)};
}

/* A uniformly random rotation (a unit quaternion by rejection in the 4-ball). */
static jt_quat rquat(uint64_t *s)
{
    for (;;) {
        jt_quat q = {rrange(s, -1, 1), rrange(s, -1, 1), rrange(s, -1, 1), rrange(s, -1, 1)};
        double n2 = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
        if (n2 > 0.01 && n2 <= 1) {
            return jt_quat_normalize(q);
        }
    }
}

static jt_pose rpose(uint64_t *s, double reach)
{
    return jt_pose_make(rvec(s, -reach, reach), rquat(s));
}

/* ---- generated geometry -------------------------------------------------------------------- */

typedef struct geom {
    double *xyz;
    int nv, capv;
    int *tri, *part;
    int nt, capt;
    int nparts;
} geom;

static int gv(geom *g, jt_vec3 p)
{
    if (g->nv == g->capv) {
        g->capv = g->capv ? 2 * g->capv : 64;
        g->xyz = realloc(g->xyz, (size_t)g->capv * 3 * sizeof(double));
        assert_non_null(g->xyz);
    }
    g->xyz[3 * g->nv] = p.x;
    g->xyz[3 * g->nv + 1] = p.y;
    g->xyz[3 * g->nv + 2] = p.z;
    return g->nv++;
}

static void gt(geom *g, int a, int b, int c, int part)
{
    if (g->nt == g->capt) {
        g->capt = g->capt ? 2 * g->capt : 64;
        g->tri = realloc(g->tri, (size_t)g->capt * 3 * sizeof(int));
        g->part = realloc(g->part, (size_t)g->capt * sizeof(int));
        assert_non_null(g->tri);
        assert_non_null(g->part);
    }
    g->tri[3 * g->nt] = a;
    g->tri[3 * g->nt + 1] = b;
    g->tri[3 * g->nt + 2] = c;
    g->part[g->nt++] = part;
    if (part + 1 > g->nparts) {
        g->nparts = part + 1;
    }
}

static void gfree(geom *g)
{
    free(g->xyz);
    free(g->tri);
    free(g->part);
    memset(g, 0, sizeof *g);
}

/* Box centre c, half extents h, outward; face `open_face` (0..5: -x +x -y +y -z +z) left out
 * when >= 0. Each face is two triangles split along a diagonal. */
static void add_box(geom *g, jt_vec3 c, jt_vec3 h, int part, int open_face)
{
    int v[8];
    for (int i = 0; i < 8; i++) {
        v[i] = gv(g, (jt_vec3){c.x + ((i & 4) ? h.x : -h.x), c.y + ((i & 2) ? h.y : -h.y),
                               c.z + ((i & 1) ? h.z : -h.z)});
    }
    static const int q[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                                {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
    for (int f = 0; f < 6; f++) {
        if (f == open_face) {
            continue;
        }
        gt(g, v[q[f][0]], v[q[f][1]], v[q[f][2]], part);
        gt(g, v[q[f][0]], v[q[f][2]], v[q[f][3]], part);
    }
}

/* UV sphere: n bands, 2n sectors, shared vertices (closed), outward; 4n(n-1) triangles. */
static void add_sphere(geom *g, jt_vec3 c, double r, int n, int part)
{
    int north = gv(g, (jt_vec3){c.x, c.y, c.z + r});
    int first = g->nv;
    for (int i = 1; i < n; i++) {
        for (int j = 0; j < 2 * n; j++) {
            double th = pi * i / n, ph = pi * j / n;
            gv(g, (jt_vec3){c.x + r * sin(th) * cos(ph), c.y + r * sin(th) * sin(ph),
                            c.z + r * cos(th)});
        }
    }
    int south = gv(g, (jt_vec3){c.x, c.y, c.z - r});
#define RING(i, j) (first + ((i)-1) * 2 * n + ((j) % (2 * n)))
    for (int j = 0; j < 2 * n; j++) {
        gt(g, north, RING(1, j), RING(1, j + 1), part);
        gt(g, south, RING(n - 1, j + 1), RING(n - 1, j), part);
        for (int i = 1; i < n - 1; i++) {
            gt(g, RING(i, j), RING(i + 1, j), RING(i + 1, j + 1), part);
            gt(g, RING(i, j), RING(i + 1, j + 1), RING(i, j + 1), part);
        }
    }
#undef RING
}

/* Torus about z: tube radius r at R, nu x nv quads, closed, outward; 2 nu nv triangles. */
static void add_torus(geom *g, double big_r, double r, int nu, int nv, int part)
{
    int first = g->nv;
    for (int i = 0; i < nu; i++) {
        for (int j = 0; j < nv; j++) {
            double u = 2 * pi * i / nu, w = 2 * pi * j / nv;
            double rr = big_r + r * cos(w);
            gv(g, (jt_vec3){rr * cos(u), rr * sin(u), r * sin(w)});
        }
    }
#define TV(i, j) (first + ((i) % nu) * nv + ((j) % nv))
    for (int i = 0; i < nu; i++) {
        for (int j = 0; j < nv; j++) {
            gt(g, TV(i, j), TV(i + 1, j), TV(i + 1, j + 1), part);
            gt(g, TV(i, j), TV(i + 1, j + 1), TV(i, j + 1), part);
        }
    }
#undef TV
}

/* n random triangles (edges 0.05-0.6) in a cube of half side `half`, parts 0..nparts-1. */
static void add_soup(geom *g, uint64_t *s, int n, double half, int nparts)
{
    for (int k = 0; k < n; k++) {
        jt_vec3 c = rvec(s, -half, half);
        int a = gv(g, jt_vec3_add(c, rvec(s, -0.3, 0.3)));
        int b = gv(g, jt_vec3_add(c, rvec(s, -0.3, 0.3)));
        int d = gv(g, jt_vec3_add(c, rvec(s, -0.3, 0.3)));
        gt(g, a, b, d, k % nparts);
    }
}

static jt_mesh *gmesh(const geom *g)
{
    jt_mesh *m = NULL;
    jt_error err = {0};
    jt_status st =
        jt_mesh_from_arrays(g->xyz, g->nv, g->tri, g->nt, g->part, NULL, g->nparts, NULL, &m, &err);
    if (st != JT_OK) {
        fail_msg("jt_mesh_from_arrays: %s", err.message);
    }
    return m;
}

/* ---- reading meshes back and the brute-force oracle ------------------------------------------ */

static void tri_of(const jt_mesh *m, int t, jt_vec3 out[3])
{
    const int *tri = jt_mesh_triangles(m);
    for (int k = 0; k < 3; k++) {
        out[k] = jt_mesh_vertex(m, tri[3 * t + k]);
    }
}

/* Triangle t of B at pose p, in A's frame. */
static void tri_at(const jt_mesh *b, int t, const jt_pose *p, jt_vec3 out[3])
{
    jt_vec3 tb[3];
    tri_of(b, t, tb);
    jt_tri_transform(p->rot, p->pos, tb, out);
}

static jt_tri_dist pair_dist(const jt_mesh *a, const jt_mesh *b, const jt_pose *p, int ta, int tb)
{
    jt_vec3 x[3], y[3];
    tri_of(a, ta, x);
    tri_at(b, tb, p, y);
    return jt_tri_tri_distance(x, y);
}

typedef struct brute {
    double dist; /* INFINITY when every pair is skipped */
    bool intersecting;
    int tri_a, tri_b;
} brute;

/* Every pair of triangles; a pair whose boxes are already farther apart than the best
 * distance found is passed over (the box gap is a lower bound of its distance, and such a pair
 * cannot intersect), which changes the cost, not the answer. */
static brute brute_force(const jt_mesh *a, const jt_mesh *b, const jt_pose *p, const bool *skip_a,
                         const bool *skip_b)
{
    int na = jt_mesh_triangle_count(a), nb = jt_mesh_triangle_count(b);
    jt_vec3(*ta)[3] = malloc((size_t)na * sizeof *ta);
    jt_vec3(*tb)[3] = malloc((size_t)nb * sizeof *tb);
    double(*ba)[6] = malloc((size_t)na * sizeof *ba);
    double(*bb)[6] = malloc((size_t)nb * sizeof *bb);
    assert_true(ta && tb && ba && bb);
    for (int i = 0; i < na + nb; i++) {
        bool is_a = i < na;
        int t = is_a ? i : i - na;
        jt_vec3 *v = is_a ? ta[t] : tb[t];
        double *box = is_a ? ba[t] : bb[t];
        if (is_a) {
            tri_of(a, t, v);
        } else {
            tri_at(b, t, p, v);
        }
        for (int k = 0; k < 3; k++) {
            box[k] = fmin(fmin(jt_vec3_get(v[0], k), jt_vec3_get(v[1], k)), jt_vec3_get(v[2], k));
            box[3 + k] =
                fmax(fmax(jt_vec3_get(v[0], k), jt_vec3_get(v[1], k)), jt_vec3_get(v[2], k));
        }
    }
    brute r = {INFINITY, false, -1, -1};
    for (int i = 0; i < na; i++) {
        if (skip_a != NULL && skip_a[jt_mesh_triangle_part(a, i)]) {
            continue;
        }
        for (int j = 0; j < nb; j++) {
            if (skip_b != NULL && skip_b[jt_mesh_triangle_part(b, j)]) {
                continue;
            }
            double g2 = 0;
            for (int k = 0; k < 3; k++) {
                double gap = fmax(ba[i][k] - bb[j][3 + k], bb[j][k] - ba[i][3 + k]);
                g2 += gap > 0 ? gap * gap : 0;
            }
            /* boxes farther than the best (with a margin for the box rounding) */
            if (g2 > 0 && sqrt(g2) > r.dist * (1 + 1e-9) + 1e-12) {
                continue;
            }
            jt_tri_dist d = jt_tri_tri_distance(ta[i], tb[j]);
            if (d.intersecting) {
                r.intersecting = true;
            }
            if (d.dist < r.dist) {
                r.dist = d.dist;
                r.tri_a = i;
                r.tri_b = j;
            }
        }
    }
    free(ta);
    free(tb);
    free(ba);
    free(bb);
    return r;
}

/* Winding number of a closed part of m about x (m's frame): +-1 inside, 0 outside. */
static double winding(const jt_mesh *m, int part, jt_vec3 x)
{
    double sum = 0;
    for (int t = 0; t < jt_mesh_triangle_count(m); t++) {
        if (jt_mesh_triangle_part(m, t) != part) {
            continue;
        }
        jt_vec3 v[3];
        tri_of(m, t, v);
        jt_vec3 a = jt_vec3_sub(v[0], x), b = jt_vec3_sub(v[1], x), c = jt_vec3_sub(v[2], x);
        double la = jt_vec3_norm(a), lb = jt_vec3_norm(b), lc = jt_vec3_norm(c);
        double num = jt_vec3_dot(a, jt_vec3_cross(b, c));
        double den =
            la * lb * lc + jt_vec3_dot(a, b) * lc + jt_vec3_dot(a, c) * lb + jt_vec3_dot(b, c) * la;
        sum += 2 * atan2(num, den);
    }
    return sum / (4 * pi);
}

static bool part_closed(const jt_mesh *m, int part)
{
    return jt_mesh_get_part(m, part)->open_edges == 0;
}

/* Distance from x to the surface of part `part` of m (m's frame). */
static double surface_dist(const jt_mesh *m, int part, jt_vec3 x)
{
    double best = INFINITY;
    for (int t = 0; t < jt_mesh_triangle_count(m); t++) {
        if (part >= 0 && jt_mesh_triangle_part(m, t) != part) {
            continue;
        }
        jt_vec3 v[3];
        tri_of(m, t, v);
        best = fmin(best, sqrt(jt_point_tri_closest(x, v).dist2));
    }
    return best;
}

/* Is one body inside a closed part of the other (the surfaces not touching)? 1 when every
 * vertex of the other body is inside such a part by the winding number, 0 when none is inside
 * any, -1 when it is mixed (a body of several pieces partly inside: the engine judges by one
 * vertex, and the answer depends on which) or a vertex is too near the surface to tell. */
static int inside_count(const jt_mesh *holder, int part, const jt_mesh *body,
                        const jt_pose *body_to_holder)
{
    const jt_mesh_part *hp = jt_mesh_get_part(holder, part);
    int in = 0, n = jt_mesh_vertex_count(body);
    for (int v = 0; v < n; v++) {
        jt_vec3 x = jt_vec3_add(jt_mat3_apply(body_to_holder->rot, jt_mesh_vertex(body, v)),
                                body_to_holder->pos);
        /* outside the part's box is outside the part (and the winding number's cost spared) */
        if (x.x < hp->bbox_min.x || x.y < hp->bbox_min.y || x.z < hp->bbox_min.z ||
            x.x > hp->bbox_max.x || x.y > hp->bbox_max.y || x.z > hp->bbox_max.z) {
            continue;
        }
        double w = fabs(winding(holder, part, x));
        if (w > 0.25 && w < 0.75) {
            return -1;
        }
        in += w >= 0.75;
    }
    return in == 0 ? 0 : (in == n ? 1 : -1);
}

static int oracle_contained(const jt_mesh *a, const jt_mesh *b, const jt_pose *p)
{
    jt_mat3 rt = jt_mat3_transpose(p->rot);
    jt_pose inv = {rt, jt_vec3_scale(jt_mat3_apply(rt, p->pos), -1)};
    int verdict = 0;
    for (int pa = 0; pa < jt_mesh_part_count(a); pa++) {
        if (part_closed(a, pa)) {
            int c = inside_count(a, pa, b, p);
            if (c == 1) {
                return 1;
            }
            verdict = c < 0 ? -1 : verdict;
        }
    }
    for (int pb = 0; pb < jt_mesh_part_count(b); pb++) {
        if (part_closed(b, pb)) {
            int c = inside_count(b, pb, a, &inv);
            if (c == 1) {
                return 1;
            }
            verdict = c < 0 ? -1 : verdict;
        }
    }
    return verdict;
}

/* ---- running queries ---------------------------------------------------------------------------
 */

static jt_clear_result query(const jt_mesh *a, const jt_mesh *b, const jt_pose *p,
                             const jt_clear_opts *o)
{
    jt_clear_result r;
    jt_error err = {0};
    jt_status st = jt_clear_query(a, b, p, o, &r, &err);
    if (st != JT_OK) {
        fail_msg("jt_clear_query: %s (%s)", err.message, jt_status_name(st));
    }
    return r;
}

static jt_clear_opts opts_mode(jt_query_mode mode, double margin, bool no_containment)
{
    jt_clear_opts o = jt_clear_opts_default();
    o.mode = mode;
    o.margin = margin;
    o.no_containment = no_containment;
    return o;
}

static bool dist_equal(double got, double want)
{
    if (isinf(want)) {
        return isinf(got);
    }
    return fabs(got - want) <= 1e-9 + 1e-12 * fabs(want);
}

/* Distance from x to a triangle, by another route than jt_point_tri_closest (whose Voronoi-region
 * arithmetic loses ~3e-9 m on slivers): the plane's distance with the normal e1 x e2 when the
 * projection's barycentric coordinates (signed areas against that normal) are all >= 0, else
 * the nearest edge. Double precision only, so it holds under valgrind, which runs long double
 * at double precision. */
static double seg_dist(jt_vec3 x, jt_vec3 a, jt_vec3 b)
{
    jt_vec3 d = jt_vec3_sub(b, a), r = jt_vec3_sub(x, a);
    double dd = jt_vec3_dot(d, d), t = dd > 0 ? jt_vec3_dot(r, d) / dd : 0;
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    return jt_vec3_norm(jt_vec3_sub(r, jt_vec3_scale(d, t)));
}

static double off_tri(jt_vec3 x, const jt_vec3 t[3])
{
    double best =
        fmin(seg_dist(x, t[0], t[1]), fmin(seg_dist(x, t[1], t[2]), seg_dist(x, t[2], t[0])));
    jt_vec3 n = jt_vec3_cross(jt_vec3_sub(t[1], t[0]), jt_vec3_sub(t[2], t[0]));
    double nn = jt_vec3_dot(n, n);
    if (nn > 0) {
        double h = jt_vec3_dot(n, jt_vec3_sub(x, t[0])) / nn;
        jt_vec3 p = jt_vec3_sub(x, jt_vec3_scale(n, h));
        bool inside = true;
        for (int i = 0; i < 3; i++) {
            jt_vec3 u = jt_vec3_sub(t[(i + 1) % 3], p), v = jt_vec3_sub(t[(i + 2) % 3], p);
            inside = inside && jt_vec3_dot(n, jt_vec3_cross(u, v)) >= 0;
        }
        if (inside) {
            best = fmin(best, fabs(h) * sqrt(nn));
        }
    }
    return best;
}

/* The reported pair exists, lies on its parts, and its points on its triangles; its distance at
 * this pose is the reported one. */
static void check_pair(const jt_mesh *a, const jt_mesh *b, const jt_pose *p,
                       const jt_clear_result *r)
{
    assert_true(r->tri_a >= 0 && r->tri_a < jt_mesh_triangle_count(a));
    assert_true(r->tri_b >= 0 && r->tri_b < jt_mesh_triangle_count(b));
    assert_int_equal(r->part_a, jt_mesh_triangle_part(a, r->tri_a));
    assert_int_equal(r->part_b, jt_mesh_triangle_part(b, r->tri_b));
    jt_tri_dist d = pair_dist(a, b, p, r->tri_a, r->tri_b);
    if (!dist_equal(r->distance, d.dist)) {
        fail_msg("pair (%d, %d): reported distance %.17g, the pair's %.17g", r->tri_a, r->tri_b,
                 r->distance, d.dist);
    }
    jt_vec3 x[3], y[3];
    tri_of(a, r->tri_a, x);
    tri_at(b, r->tri_b, p, y);
    double scale = 1e-9 * (1 + jt_vec3_norm(p->pos));
    if (off_tri(r->point_a, x) > scale || off_tri(r->point_b, y) > scale) {
        fail_msg("pair (%d, %d) at distance %.17g (colliding %d): point_a %.3g from its "
                 "triangle, point_b %.3g (the pair's own points: %.3g, %.3g)",
                 r->tri_a, r->tri_b, r->distance, r->colliding, off_tri(r->point_a, x),
                 off_tri(r->point_b, y), off_tri(d.p_a, x), off_tri(d.p_b, y));
    }
    assert_true(fabs(jt_vec3_dist(r->point_a, r->point_b) - r->distance) <= scale);
    if (r->colliding) {
        assert_true(d.intersecting);
    }
}

typedef struct stats {
    int poses, colliding, contained, ambiguous, within, beyond;
} stats;

/* Every mode at pose p against the brute force; margin for WITHIN. */
static void check_pose(const jt_mesh *a, const jt_mesh *b, const jt_pose *p, double margin,
                       stats *s)
{
    brute bf = brute_force(a, b, p, NULL, NULL);
    s->poses++;
    /* surfaces only: exactly the brute force */
    jt_clear_opts o = opts_mode(JT_QUERY_DISTANCE, 0, true);
    jt_clear_result r = query(a, b, p, &o);
    if (!dist_equal(r.distance, bf.dist)) {
        fail_msg("distance %.17g, brute force %.17g (pair %d %d vs %d %d)", r.distance, bf.dist,
                 r.tri_a, r.tri_b, bf.tri_a, bf.tri_b);
    }
    assert_int_equal(r.colliding, bf.intersecting);
    assert_false(r.contained);
    check_pair(a, b, p, &r);
    /* with a tolerance: a real pair's distance, at most max(tol, rel d) above the exact one */
    o.tolerance = 0.01;
    o.rel_tolerance = 0.05;
    jt_clear_result rt = query(a, b, p, &o);
    if (!(rt.distance >= bf.dist - 1e-12 &&
          rt.distance <= bf.dist + fmax(0.01, 0.05 * rt.distance) + 1e-12)) {
        fail_msg("distance with tolerance %.17g, brute force %.17g", rt.distance, bf.dist);
    }
    check_pair(a, b, p, &rt);
    assert_true(!rt.colliding || bf.intersecting); /* a contact may hide within the tolerance */
    o.tolerance = o.rel_tolerance = 0.0;
    assert_true(r.tri_tests >= 1 && r.bv_tests >= 1);
    s->colliding += bf.intersecting;

    /* with containment: the surfaces' answer, or contained by the winding number */
    o.no_containment = false;
    jt_clear_result rc = query(a, b, p, &o);
    int verdict = bf.intersecting ? 0 : oracle_contained(a, b, p);
    bool contained = verdict == 1;
    if (verdict >= 0) {
        assert_int_equal(rc.colliding, bf.intersecting || contained);
        assert_int_equal(rc.contained, contained);
        s->contained += contained;
        if (contained) {
            assert_true(rc.distance == 0);
        } else {
            assert_true(dist_equal(rc.distance, bf.dist));
        }
    } else {
        s->ambiguous++;
        assert_true(rc.contained ? rc.distance == 0 : dist_equal(rc.distance, bf.dist));
    }

    /* COLLIDE */
    jt_clear_opts oc = opts_mode(JT_QUERY_COLLIDE, 0, true);
    jt_clear_result c = query(a, b, p, &oc);
    assert_int_equal(c.colliding, bf.intersecting);
    if (c.colliding) {
        assert_true(c.distance == 0);
        assert_true(c.tri_a >= 0 && c.tri_b >= 0);
        assert_true(pair_dist(a, b, p, c.tri_a, c.tri_b).intersecting);
        assert_int_equal(c.part_a, jt_mesh_triangle_part(a, c.tri_a));
        assert_int_equal(c.part_b, jt_mesh_triangle_part(b, c.tri_b));
    } else {
        assert_true(isinf(c.distance));
    }
    oc.no_containment = false;
    if (verdict >= 0) {
        assert_int_equal(query(a, b, p, &oc).colliding, bf.intersecting || contained);
    }

    /* WITHIN, surfaces only; the boundary itself is not resolvable to rounding */
    if (fabs(bf.dist - margin) > 1e-9) {
        jt_clear_opts ow = opts_mode(JT_QUERY_WITHIN, margin, true);
        jt_clear_result w = query(a, b, p, &ow);
        bool want = bf.dist < margin;
        assert_int_equal(w.within, want);
        if (want) {
            s->within++;
            assert_true(w.distance < margin);
            assert_true(w.distance >= bf.dist - 1e-9);
            assert_int_equal(w.colliding, w.distance == 0);
            assert_true(!w.colliding || bf.intersecting);
            check_pair(a, b, p, &w);
        } else {
            s->beyond++;
            assert_false(w.colliding);
            assert_true(isinf(w.distance));
        }
    }
}

/* A few hundred random poses of b against a, margins about the brute-force distance. */
static void random_poses(const jt_mesh *a, const jt_mesh *b, int n, double reach, uint64_t seed,
                         const char *what)
{
    uint64_t s = seed;
    stats st = {0};
    for (int i = 0; i < n; i++) {
        jt_pose p = rpose(&s, reach);
        double margin = rrange(&s, 0.02, 1.2);
        check_pose(a, b, &p, margin, &st);
    }
    print_message("%s: %d poses, %d colliding, %d contained (%d partly inside, not judged), "
                  "%d within, %d beyond the margin\n",
                  what, st.poses, st.colliding, st.contained, st.ambiguous, st.within, st.beyond);
    /* the poses sample every answer */
    assert_true(st.colliding > 0 && st.within > 0 && st.beyond > 0);
}

/* ---- the brute-force suites ------------------------------------------------------------------ */

static void test_sphere_box_brute(void **state)
{
    (void)state;
    geom ga = {0}, gb = {0};
    add_sphere(&ga, (jt_vec3){0, 0, 0}, 1.0, 8, 0); /* 224 triangles */
    add_box(&gb, (jt_vec3){0.1, 0, 0}, (jt_vec3){0.4, 0.3, 0.2}, 0, -1);
    jt_mesh *a = gmesh(&ga), *b = gmesh(&gb);
    random_poses(a, b, 300, 1.8, 1, "sphere-box");
    random_poses(b, a, 100, 1.8, 2, "box-sphere");
    /* a small box about the sphere's surface: often wholly inside, either way round */
    geom gc = {0};
    add_box(&gc, (jt_vec3){0, 0, 0}, (jt_vec3){0.15, 0.1, 0.05}, 0, -1);
    jt_mesh *c = gmesh(&gc);
    random_poses(a, c, 150, 0.9, 3, "sphere holding a small box");
    random_poses(c, a, 150, 0.9, 4, "small box held by the sphere");
    jt_mesh_destroy(c);
    gfree(&gc);
    jt_mesh_destroy(a);
    jt_mesh_destroy(b);
    gfree(&ga);
    gfree(&gb);
}

static void test_torus_sphere_brute(void **state)
{
    (void)state;
    geom ga = {0}, gb = {0};
    add_torus(&ga, 1.0, 0.35, 16, 8, 0);            /* 256 */
    add_sphere(&gb, (jt_vec3){0, 0, 0}, 0.3, 6, 0); /* 120 */
    jt_mesh *a = gmesh(&ga), *b = gmesh(&gb);
    random_poses(a, b, 250, 1.6, 3, "torus-sphere");
    jt_mesh_destroy(a);
    jt_mesh_destroy(b);
    gfree(&ga);
    gfree(&gb);
}

static void test_soups_brute(void **state)
{
    (void)state;
    uint64_t s = 42;
    geom ga = {0}, gb = {0}, gc = {0};
    add_soup(&ga, &s, 300, 1.0, 3);
    add_soup(&gb, &s, 50, 0.5, 2);
    add_torus(&gc, 0.8, 0.25, 12, 8, 0);
    jt_mesh *a = gmesh(&ga), *b = gmesh(&gb), *c = gmesh(&gc);
    random_poses(a, b, 250, 2.0, 4, "soup300-soup50");
    random_poses(c, a, 150, 2.5, 5, "torus-soup300");
    jt_mesh_destroy(a);
    jt_mesh_destroy(b);
    jt_mesh_destroy(c);
    gfree(&ga);
    gfree(&gb);
    gfree(&gc);
}

/* Several parts: two boxes and a sphere as A, a box and a soup as B. */
static void test_multipart_brute(void **state)
{
    (void)state;
    uint64_t s = 7;
    geom ga = {0}, gb = {0};
    add_box(&ga, (jt_vec3){-1, 0, 0}, (jt_vec3){0.5, 0.5, 0.5}, 0, -1);
    add_box(&ga, (jt_vec3){1, 0, 0}, (jt_vec3){0.3, 0.6, 0.2}, 1, -1);
    add_sphere(&ga, (jt_vec3){0, 1.2, 0}, 0.5, 10, 2); /* 360 */
    add_box(&gb, (jt_vec3){0, 0, 0}, (jt_vec3){0.3, 0.1, 0.2}, 0, -1);
    add_soup(&gb, &s, 40, 0.4, 1);
    for (int t = gb.nt - 40; t < gb.nt; t++) {
        gb.part[t] = 1;
    }
    gb.nparts = 2;
    jt_mesh *a = gmesh(&ga), *b = gmesh(&gb);
    assert_int_equal(jt_mesh_part_count(a), 3);
    assert_int_equal(jt_mesh_part_count(b), 2);
    random_poses(a, b, 250, 2.0, 8, "parts");
    jt_mesh_destroy(a);
    jt_mesh_destroy(b);
    gfree(&ga);
    gfree(&gb);
}

/* The largest: an 800-triangle sphere against a torus, fewer poses. */
static void test_large_brute(void **state)
{
    (void)state;
    geom ga = {0}, gb = {0};
    add_sphere(&ga, (jt_vec3){0, 0, 0}, 1.0, 14, 0); /* 728 */
    add_torus(&gb, 0.6, 0.2, 12, 6, 0);              /* 144 */
    jt_mesh *a = gmesh(&ga), *b = gmesh(&gb);
    assert_true(jt_mesh_triangle_count(a) >= 700);
    random_poses(a, b, 60, 2.0, 9, "sphere728-torus");
    jt_mesh_destroy(a);
    jt_mesh_destroy(b);
    gfree(&ga);
    gfree(&gb);
}

/* A fan of 96 slivers (a wheel's cap, 0.35 m): split along the box's longest side, which every
 * sliver spans, the leaves paired the outer two of every four; split across the centroids'
 * spread they pair neighbours, whose box is one wedge wide. */
static void test_fan_leaves(void **state)
{
    (void)state;
    enum { N = 96 };
    geom g = {0};
    int c = gv(&g, (jt_vec3){0, 0, 0});
    for (int i = 0; i < N; i++) {
        gv(&g, (jt_vec3){0.35 * cos(2 * pi * i / N), 0, 0.35 * sin(2 * pi * i / N)});
    }
    for (int i = 0; i < N; i++) {
        gt(&g, c, 1 + i, 1 + (i + 1) % N, 0);
    }
    jt_mesh *m = gmesh(&g);
    const bvh *t = &m->tree;
    int pairs = 0;
    for (int k = 0; k < t->n_nodes; k++) {
        const bvh_node *n = &t->nodes[k];
        if (n->child < 0 && n->count == 2) {
            int d = abs(t->tri_index[n->first] - t->tri_index[n->first + 1]);
            assert_true(d == 1 || d == N - 1);
            pairs++;
        }
    }
    assert_true(pairs > N / 4);
    jt_mesh_destroy(m);
    gfree(&g);
}

/* The trees of three parts (20k triangles, built by threads: bvh.c) 1e6 m from the origin:
 * bit-identical whatever the thread count, and every vertex of a node's triangles inside its
 * box as the queries compute it (clear_query.c: the axes times the vertex less the centre). */
static void test_bvh_threads(void **state)
{
    (void)state;
    geom g = {0};
    jt_vec3 o = {1e6, -2e6, 5e5};
    add_sphere(&g, o, 2.0, 64, 0);                                           /* 16128 */
    add_sphere(&g, jt_vec3_add(o, (jt_vec3){3.0, 0, 0}), 0.5, 24, 1);        /* 2208 */
    add_sphere(&g, jt_vec3_add(o, (jt_vec3){0, 2.5, 0.1}), 0.3, 20, 2);      /* 1520 */
    int threads = omp_get_max_threads();
    bvh t[3];
    for (int k = 0; k < 3; k++) {
        jt_error err = {0};
        omp_set_num_threads(k + 1);
        assert_int_equal(bvh_build(g.xyz, g.tri, g.part, g.nt, g.nparts, &t[k], &err), JT_OK);
    }
    omp_set_num_threads(threads);
    for (int k = 1; k < 3; k++) {
        assert_int_equal(t[k].n_nodes, t[0].n_nodes);
        assert_int_equal(t[k].depth, t[0].depth);
        assert_memory_equal(t[k].nodes, t[0].nodes, sizeof *t[0].nodes * (size_t)t[0].n_nodes);
        assert_memory_equal(t[k].tri_index, t[0].tri_index, sizeof(int) * (size_t)g.nt);
        assert_memory_equal(t[k].root, t[0].root, sizeof(int) * (size_t)g.nparts);
    }
    long outside = 0;
    for (int k = 0; k < t[0].n_nodes; k++) {
        const bvh_node *n = &t[0].nodes[k];
        for (int i = n->first; i < n->first + n->count; i++) {
            for (int c = 0; c < 3; c++) {
                jt_vec3 q = jt_mat3_apply(n->axes, jt_vec3_sub(t[0].tri[i].v[c], n->centre));
                outside += fabs(q.x) > n->half.x || fabs(q.y) > n->half.y ||
                           fabs(q.z) > n->half.z;
            }
        }
    }
    assert_int_equal(outside, 0);
    for (int k = 0; k < 3; k++) {
        bvh_free(&t[k]);
    }
    gfree(&g);
}

/* A 12-triangle box (a store pylon, 0.8 x 0.16 x 0.2 m) over a fine sphere (a store's nose,
 * 2208 triangles): each leaf of the box holds two large triangles, often of two faces, and its
 * box is much larger than they are, so their own gaps bound it (clear_query.c, pair_bound).
 * Under the bottom face at known gaps the answer is the gap, and with the envelope's tolerance
 * the sphere's nodes farther than it are not opened: about 450 box tests and 6 triangle pairs
 * (2000-2600 and 2700-3600 with the box bound alone); at random poses about the box every mode
 * agrees with the brute force. */
static void test_large_faces_over_fine_mesh(void **state)
{
    (void)state;
    geom ga = {0}, gb = {0};
    add_box(&ga, (jt_vec3){0, 0, 0.1}, (jt_vec3){0.4, 0.08, 0.1}, 0, -1); /* bottom at z = 0 */
    add_sphere(&gb, (jt_vec3){0, 0, 0}, 0.25, 24, 0);
    jt_mesh *a = gmesh(&ga), *b = gmesh(&gb);
    static const double gaps[] = {2.0, 0.5, 0.05, 1e-4};
    for (size_t i = 0; i < sizeof gaps / sizeof gaps[0]; i++) {
        double g = gaps[i];
        /* the sphere's pole vertex under the face, g below it */
        jt_pose p = jt_pose_make((jt_vec3){0.1, 0.02, -0.25 - g}, jt_quat_identity());
        jt_clear_result r = query(a, b, &p, NULL);
        assert_false(r.colliding);
        assert_close(r.distance, g, 1e-15 + 1e-12 * g);
        check_pair(a, b, &p, &r);
        jt_clear_opts o = jt_clear_opts_default(); /* the envelope's history tolerance */
        o.tolerance = 1e-3;
        o.rel_tolerance = 0.005;
        jt_clear_result rt = query(a, b, &p, &o);
        assert_true(rt.distance >= g - 1e-15 &&
                    rt.distance <= g + fmax(1e-3, 0.005 * rt.distance) + 1e-15);
        print_message("box over sphere at %g m: exact %ld box tests, %ld triangle pairs; with "
                      "the tolerance %ld, %ld\n",
                      g, r.bv_tests, r.tri_tests, rt.bv_tests, rt.tri_tests);
        assert_true(rt.bv_tests < 800 && rt.tri_tests < 50);
    }
    random_poses(a, b, 80, 0.9, 31, "box12-sphere2208");
    jt_mesh_destroy(a);
    jt_mesh_destroy(b);
    gfree(&ga);
    gfree(&gb);
}

/* Duplicate vertices (every triangle with its own copies, welded by the loader), near-degenerate
 * slivers (kept) and truly degenerate ones (dropped, facets renumbered as the file's). */
static void test_duplicates_and_slivers(void **state)
{
    (void)state;
    uint64_t s = 11;
    geom box = {0}, g = {0};
    add_box(&box, (jt_vec3){0, 0, 0}, (jt_vec3){0.5, 0.4, 0.3}, 0, -1);
    for (int t = 0; t < box.nt; t++) {
        int v[3];
        for (int k = 0; k < 3; k++) {
            const double *x = box.xyz + 3 * box.tri[3 * t + k];
            v[k] = gv(&g, (jt_vec3){x[0], x[1], x[2]});
        }
        gt(&g, v[0], v[1], v[2], 0);
    }
    for (int k = 0; k < 30; k++) {
        jt_vec3 c = rvec(&s, -0.6, 0.6), e = rvec(&s, -0.5, 0.5);
        jt_vec3 n = jt_vec3_normalize(jt_vec3_cross(e, rvec(&s, -1, 1)));
        double w = k % 3 == 0 ? 0 : 1e-5 * jt_vec3_norm(e); /* 0: collinear, dropped */
        int a = gv(&g, c), b = gv(&g, jt_vec3_add(c, e));
        int d = gv(&g, jt_vec3_add(c, jt_vec3_add(jt_vec3_scale(e, 0.5), jt_vec3_scale(n, w))));
        gt(&g, a, b, d, 1); /* part 1: the welded box stays a closed part 0 */
    }
    jt_mesh *a = gmesh(&g);
    assert_int_equal(jt_mesh_get_part(a, 0)->open_edges, 0);
    const jt_mesh_report *rep = jt_mesh_get_report(a);
    assert_int_equal(rep->degenerate, 10);
    assert_int_equal(rep->triangles, 12 + 20);
    geom gb = {0};
    add_sphere(&gb, (jt_vec3){0, 0, 0}, 0.25, 6, 0);
    jt_mesh *b = gmesh(&gb);
    random_poses(a, b, 200, 1.0, 12, "duplicates+slivers");
    random_poses(b, a, 100, 1.0, 13, "sphere vs slivers");
    /* A against itself */
    random_poses(a, a, 60, 2.0, 14, "slivers-slivers");
    jt_mesh_destroy(a);
    jt_mesh_destroy(b);
    gfree(&box);
    gfree(&g);
    gfree(&gb);
}

/* ---- analytic cases ----------------------------------------------------------------------------
 */

static jt_mesh *box_mesh(jt_vec3 c, jt_vec3 h, int open_face)
{
    geom g = {0};
    add_box(&g, c, h, 0, open_face);
    jt_mesh *m = gmesh(&g);
    gfree(&g);
    return m;
}

static void test_boxes_face_to_face(void **state)
{
    (void)state;
    jt_mesh *a = box_mesh((jt_vec3){0, 0, 0}, (jt_vec3){1, 1, 1}, -1);
    jt_mesh *b = box_mesh((jt_vec3){0, 0, 0}, (jt_vec3){0.5, 0.5, 0.5}, -1);
    uint64_t s = 21;
    static const double gaps[] = {1.0, 0.125, 1e-3, 1e-6, 1e-9};
    for (size_t i = 0; i < sizeof gaps / sizeof gaps[0]; i++) {
        for (int k = 0; k < 6; k++) {
            jt_vec3 off = {rrange(&s, -0.4, 0.4), rrange(&s, -0.4, 0.4), 0};
            jt_pose p = jt_pose_make((jt_vec3){1.5 + gaps[i], off.x, off.y}, jt_quat_identity());
            jt_clear_result r = query(a, b, &p, NULL);
            assert_false(r.colliding);
            assert_close(r.distance, gaps[i], 1e-15 + 1e-12 * gaps[i]);
            assert_close(r.point_a.x, 1.0, 1e-15);
            assert_close(r.point_b.x, 1.0 + gaps[i], 1e-15);
            assert_close(r.normal.x, 1.0, 1e-12);
            check_pair(a, b, &p, &r);
            jt_clear_opts w = opts_mode(JT_QUERY_WITHIN, 2 * gaps[i], false);
            assert_true(query(a, b, &p, &w).within);
            w.margin = 0.5 * gaps[i];
            assert_false(query(a, b, &p, &w).within);
        }
    }
    jt_mesh_destroy(a);
    jt_mesh_destroy(b);
}

/* A's vertical edge (a box turned 45 deg about z) and B's horizontal edge (a box turned 45 deg
 * about y) cross at right angles, gap apart along x. */
static void test_crossed_edges(void **state)
{
    (void)state;
    const double r2 = sqrt(2.0);
    geom g = {0};
    add_box(&g, (jt_vec3){0, 0, 0}, (jt_vec3){1, 1, 1}, 0, -1);
    jt_mat3 rz = jt_quat_to_mat3(jt_quat_from_axis_angle((jt_vec3){0, 0, 1}, pi / 4));
    for (int v = 0; v < g.nv; v++) {
        jt_vec3 x = jt_mat3_apply(rz, (jt_vec3){g.xyz[3 * v], g.xyz[3 * v + 1], g.xyz[3 * v + 2]});
        g.xyz[3 * v] = x.x;
        g.xyz[3 * v + 1] = x.y;
        g.xyz[3 * v + 2] = x.z;
    }
    jt_mesh *a = gmesh(&g);
    jt_mesh *b = box_mesh((jt_vec3){0, 0, 0}, (jt_vec3){0.5, 0.5, 0.5}, -1);
    jt_quat qy = jt_quat_from_axis_angle((jt_vec3){0, 1, 0}, pi / 4);
    static const double gaps[] = {0.5, 1e-3, 1e-7};
    for (size_t i = 0; i < sizeof gaps / sizeof gaps[0]; i++) {
        jt_pose p = jt_pose_make((jt_vec3){r2 + gaps[i] + 0.5 * r2, 0, 0}, qy);
        jt_clear_result r = query(a, b, &p, NULL);
        assert_false(r.colliding);
        assert_close(r.distance, gaps[i], 1e-12);
        assert_close(r.point_a.x, r2, 1e-12);
        assert_close(r.point_a.y, 0, 1e-12);
        assert_close(r.point_a.z, 0, 1e-12);
        assert_close(r.point_b.x, r2 + gaps[i], 1e-12);
        assert_close(r.point_b.y, 0, 1e-12);
        assert_close(r.point_b.z, 0, 1e-12);
        check_pair(a, b, &p, &r);
        /* the same pose crossing by the gap collides */
        jt_pose q = jt_pose_make((jt_vec3){r2 - gaps[i] + 0.5 * r2, 0, 0}, qy);
        jt_clear_result c = query(a, b, &q, NULL);
        assert_true(c.colliding);
        assert_false(c.contained);
        assert_true(c.distance == 0);
    }
    jt_mesh_destroy(a);
    jt_mesh_destroy(b);
    gfree(&g);
}

/* Touching faces, coplanar: distance 0 and colliding in every mode. */
static void test_touching_coplanar(void **state)
{
    (void)state;
    jt_mesh *a = box_mesh((jt_vec3){0, 0, 0}, (jt_vec3){1, 1, 1}, -1);
    jt_mesh *b = box_mesh((jt_vec3){0, 0, 0}, (jt_vec3){0.5, 0.5, 0.5}, -1);
    jt_pose p = jt_pose_make((jt_vec3){1.5, 0.2, -0.3}, jt_quat_identity());
    jt_clear_result r = query(a, b, &p, NULL);
    assert_true(r.colliding);
    assert_false(r.contained);
    assert_true(r.distance == 0);
    check_pair(a, b, &p, &r);
    jt_clear_opts c = opts_mode(JT_QUERY_COLLIDE, 0, false);
    assert_true(query(a, b, &p, &c).colliding);
    jt_clear_opts w = opts_mode(JT_QUERY_WITHIN, 1e-3, false);
    jt_clear_result rw = query(a, b, &p, &w);
    assert_true(rw.within && rw.colliding && rw.distance == 0);

    /* two single coplanar triangles overlapping in their plane, and meeting at a vertex */
    const double xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const int tri[] = {0, 1, 2};
    jt_mesh *t = NULL;
    jt_error err = {0};
    assert_int_equal(jt_mesh_from_arrays(xyz, 3, tri, 1, NULL, NULL, 1, NULL, &t, &err), JT_OK);
    jt_pose over = jt_pose_make((jt_vec3){0.3, 0.3, 0}, jt_quat_identity());
    r = query(t, t, &over, NULL);
    assert_true(r.colliding && r.distance == 0);
    assert_int_equal(r.tri_a, 0);
    assert_int_equal(r.tri_b, 0);
    jt_pose corner = jt_pose_make((jt_vec3){1, 0, 0}, jt_quat_identity());
    r = query(t, t, &corner, NULL);
    assert_true(r.colliding && r.distance == 0);
    jt_pose apart = jt_pose_make((jt_vec3){1.25, 0, 0}, jt_quat_identity());
    r = query(t, t, &apart, NULL);
    assert_false(r.colliding);
    assert_close(r.distance, 0.25, 1e-15);
    jt_mesh_destroy(t);
    jt_mesh_destroy(a);
    jt_mesh_destroy(b);
}

/* A small box wholly inside a big closed box: contained (both ways round), and with
 * no_containment the gap to the nearest wall. Inside an open box (one face removed) nothing
 * contains it: the open part bounds no solid (docs/clearance.md). */
static void test_containment(void **state)
{
    (void)state;
    jt_mesh *big = box_mesh((jt_vec3){0, 0, 0}, (jt_vec3){2, 2, 2}, -1);
    jt_mesh *open = box_mesh((jt_vec3){0, 0, 0}, (jt_vec3){2, 2, 2}, 1); /* +x face removed */
    jt_mesh *small = box_mesh((jt_vec3){0, 0, 0}, (jt_vec3){0.5, 0.5, 0.5}, -1);
    uint64_t s = 31;
    for (int i = 0; i < 20; i++) {
        /* anywhere inside, turned: its corners are within 0.5 sqrt 3 of its centre */
        jt_pose p = jt_pose_make(rvec(&s, -1.1, 1.1), rquat(&s));
        brute bf = brute_force(big, small, &p, NULL, NULL);
        assert_false(bf.intersecting);
        for (int mode = 0; mode < 3; mode++) {
            jt_clear_opts o = opts_mode((jt_query_mode)mode, 0.01, false);
            jt_clear_result r = query(big, small, &p, &o);
            assert_true(r.colliding);
            assert_true(r.contained);
            assert_true(r.distance == 0);
            if (mode == JT_QUERY_WITHIN) {
                assert_true(r.within);
            }
            if (mode == JT_QUERY_DISTANCE) {
                /* both points the contained body's vertex, inside the holder */
                assert_true(jt_vec3_dist(r.point_a, r.point_b) == 0);
                assert_true(winding(big, 0, r.point_a) > 0.5);
                assert_int_equal(r.part_a, 0);
                assert_int_equal(r.part_b, -1);
            }
            o.no_containment = true;
            r = query(big, small, &p, &o);
            assert_false(r.colliding);
            assert_false(r.contained);
            if (mode == JT_QUERY_DISTANCE) {
                assert_true(dist_equal(r.distance, bf.dist));
            }
            /* the open box: never contained, the wall's distance */
            o.no_containment = false;
            r = query(open, small, &p, &o);
            assert_false(r.colliding);
            assert_false(r.contained);
            if (mode == JT_QUERY_DISTANCE) {
                assert_true(dist_equal(r.distance, brute_force(open, small, &p, NULL, NULL).dist));
            }
        }
        /* the other way round: B's closed box holds A */
        jt_pose inv = {jt_mat3_transpose(p.rot),
                       jt_vec3_scale(jt_mat3_apply(jt_mat3_transpose(p.rot), p.pos), -1)};
        jt_clear_result r = query(small, big, &inv, NULL);
        assert_true(r.colliding && r.contained && r.distance == 0);
        assert_int_equal(r.part_a, -1);
        assert_int_equal(r.part_b, 0);
        jt_clear_opts c = opts_mode(JT_QUERY_COLLIDE, 0, false);
        assert_true(query(small, big, &inv, &c).colliding);
        c.no_containment = true;
        assert_false(query(small, big, &inv, &c).colliding);
    }
    /* just outside the closed box: neither */
    jt_pose out = jt_pose_make((jt_vec3){3, 0, 0}, jt_quat_identity());
    jt_clear_result r = query(big, small, &out, NULL);
    assert_false(r.colliding || r.contained);
    assert_close(r.distance, 0.5, 1e-15);
    jt_mesh_destroy(big);
    jt_mesh_destroy(open);
    jt_mesh_destroy(small);
}

/* Two unit spheres, finely tessellated, centres D apart: the polyhedra lie inside the spheres
 * and contain their inscribed balls, so D - 2 <= distance <= D - 2 r_in; and the brute force
 * gives it exactly. */
static void test_spheres_analytic(void **state)
{
    (void)state;
    geom g = {0};
    add_sphere(&g, (jt_vec3){0, 0, 0}, 1.0, 16, 0); /* 960 */
    jt_mesh *m = gmesh(&g);
    /* the inscribed radius: the nearest face plane */
    double r_in = INFINITY;
    for (int t = 0; t < jt_mesh_triangle_count(m); t++) {
        jt_vec3 v[3];
        tri_of(m, t, v);
        jt_vec3 n =
            jt_vec3_normalize(jt_vec3_cross(jt_vec3_sub(v[1], v[0]), jt_vec3_sub(v[2], v[0])));
        r_in = fmin(r_in, fabs(jt_vec3_dot(n, v[0])));
    }
    assert_true(r_in > 0.95 && r_in < 1);
    uint64_t s = 41;
    for (int i = 0; i < 6; i++) {
        double d = rrange(&s, 2.05, 4);
        jt_vec3 dir = jt_vec3_normalize(rvec(&s, -1, 1));
        jt_pose p = jt_pose_make(jt_vec3_scale(dir, d), rquat(&s));
        jt_clear_result r = query(m, m, &p, NULL);
        assert_false(r.colliding);
        assert_true(r.distance >= d - 2 - 1e-12);
        assert_true(r.distance <= d - 2 * r_in + 1e-12);
        check_pair(m, m, &p, &r);
        if (i < 2) {
            assert_true(dist_equal(r.distance, brute_force(m, m, &p, NULL, NULL).dist));
        }
        /* overlapping spheres collide */
        jt_pose q = jt_pose_make(jt_vec3_scale(dir, rrange(&s, 0.5, 1.9)), rquat(&s));
        assert_true(query(m, m, &q, NULL).colliding);
    }
    jt_mesh_destroy(m);
    gfree(&g);
}

/* 1e5 m apart: the distance keeps its digits (1e-12 relative) and matches the brute force. */
static void test_huge_translation(void **state)
{
    (void)state;
    jt_mesh *a = box_mesh((jt_vec3){0, 0, 0}, (jt_vec3){1, 1, 1}, -1);
    jt_mesh *b = box_mesh((jt_vec3){0, 0, 0}, (jt_vec3){1, 1, 1}, -1);
    jt_pose p = jt_pose_make((jt_vec3){1e5, 0.25, -0.5}, jt_quat_identity());
    jt_clear_result r = query(a, b, &p, NULL);
    assert_close(r.distance, 1e5 - 2, 1e-12 * 1e5);
    assert_false(r.colliding);
    uint64_t s = 51;
    geom g = {0};
    add_torus(&g, 1.0, 0.3, 12, 6, 0);
    jt_mesh *t = gmesh(&g);
    for (int i = 0; i < 10; i++) {
        jt_vec3 far = jt_vec3_scale(jt_vec3_normalize(rvec(&s, -1, 1)), 1e5);
        jt_pose q = jt_pose_make(jt_vec3_add(far, rvec(&s, -1, 1)), rquat(&s));
        brute bf = brute_force(a, t, &q, NULL, NULL);
        jt_clear_result rq = query(a, t, &q, NULL);
        assert_true(dist_equal(rq.distance, bf.dist));
        assert_true(fabs(rq.distance - bf.dist) <= 1e-12 * bf.dist);
        check_pair(a, t, &q, &rq);
        /* two boxes 1e-3 m apart, both 1e5 m from the origin */
        jt_mesh *a2 = box_mesh(far, (jt_vec3){1, 1, 1}, -1);
        jt_pose near =
            jt_pose_make(jt_vec3_add(far, (jt_vec3){2 + 1e-3, 0.1, 0.2}), jt_quat_identity());
        jt_clear_result rn = query(a2, b, &near, NULL);
        assert_close(rn.distance, 1e-3, 1e-9);
        jt_mesh_destroy(a2);
    }
    jt_mesh_destroy(t);
    jt_mesh_destroy(a);
    jt_mesh_destroy(b);
    gfree(&g);
}

/* A pose that is not a rotation or not finite, a bad margin or seed: JT_ERR_INPUT, and the
 * result untouched. */
static void test_bad_input(void **state)
{
    (void)state;
    jt_mesh *a = box_mesh((jt_vec3){0, 0, 0}, (jt_vec3){1, 1, 1}, -1);
    jt_mesh *b = box_mesh((jt_vec3){0, 0, 0}, (jt_vec3){0.5, 0.5, 0.5}, -1);
    jt_pose good = jt_pose_make((jt_vec3){3, 0, 0}, jt_quat_identity());
    jt_pose bad[6];
    for (int i = 0; i < 6; i++) {
        bad[i] = good;
    }
    bad[0].rot.m[0][0] = 2;  /* a stretch */
    bad[1].rot.m[2][2] = -1; /* a reflection (det -1) */
    bad[2].pos.y = NAN;
    bad[3].rot.m[1][0] = NAN;
    bad[4].pos.x = INFINITY;
    bad[5].rot.m[0][1] = 1e-3; /* a shear */
    for (int i = 0; i < 6; i++) {
        for (int mode = 0; mode < 3; mode++) {
            jt_clear_opts o = opts_mode((jt_query_mode)mode, 0.1, false);
            jt_clear_result r, before;
            memset(&r, 0xA5, sizeof r);
            memcpy(&before, &r, sizeof r);
            jt_error err = {0};
            assert_int_equal(jt_clear_query(a, b, &bad[i], &o, &r, &err), JT_ERR_INPUT);
            assert_int_equal(err.status, JT_ERR_INPUT);
            assert_true(err.message[0] != '\0');
            assert_memory_equal(&r, &before, sizeof r);
        }
    }
    /* margins in WITHIN mode */
    const double margins[] = {0, -1, NAN, INFINITY};
    for (int i = 0; i < 4; i++) {
        jt_clear_opts o = opts_mode(JT_QUERY_WITHIN, margins[i], false);
        jt_clear_result r, before;
        memset(&r, 0x5A, sizeof r);
        memcpy(&before, &r, sizeof r);
        assert_int_equal(jt_clear_query(a, b, &good, &o, &r, NULL), JT_ERR_INPUT);
        assert_memory_equal(&r, &before, sizeof r);
    }
    /* seeds out of range */
    const int seeds[][2] = {{12, 0}, {0, 12}, {-2, 0}, {0, -5}, {1000, 1000}};
    for (int i = 0; i < 5; i++) {
        jt_clear_opts o = jt_clear_opts_default();
        o.seed_tri_a = seeds[i][0];
        o.seed_tri_b = seeds[i][1];
        jt_clear_result r, before;
        memset(&r, 0x3C, sizeof r);
        memcpy(&before, &r, sizeof r);
        assert_int_equal(jt_clear_query(a, b, &good, &o, &r, NULL), JT_ERR_INPUT);
        assert_memory_equal(&r, &before, sizeof r);
    }
    /* a valid seed and NULL options are fine */
    jt_clear_opts o = jt_clear_opts_default();
    assert_int_equal(o.mode, JT_QUERY_DISTANCE);
    assert_int_equal(o.seed_tri_a, -1);
    assert_int_equal(o.seed_tri_b, -1);
    o.seed_tri_a = 11;
    o.seed_tri_b = 0;
    jt_clear_result r;
    assert_int_equal(jt_clear_query(a, b, &good, &o, &r, NULL), JT_OK);
    assert_close(r.distance, 1.5, 1e-15);
    jt_mesh_destroy(a);
    jt_mesh_destroy(b);
}

/* Skipping the closest part gives the next part's distance. */
static void test_skip_parts(void **state)
{
    (void)state;
    geom ga = {0}, gb = {0};
    add_box(&ga, (jt_vec3){0, 0, 0}, (jt_vec3){1, 1, 1}, 0, -1); /* the near part */
    add_box(&ga, (jt_vec3){0, 5, 0}, (jt_vec3){1, 1, 1}, 1, -1); /* the far part */
    add_box(&gb, (jt_vec3){0, 0, 0}, (jt_vec3){0.5, 0.5, 0.5}, 0, -1);
    add_box(&gb, (jt_vec3){0, 2, 0}, (jt_vec3){0.5, 0.5, 0.5}, 1, -1);
    jt_mesh *a = gmesh(&ga), *b = gmesh(&gb);
    /* B at x = 2: its part 0 box spans x 1.5..2.5 -> 0.5 from A's part 0; B's part 1 at y 2 */
    jt_pose p = jt_pose_make((jt_vec3){2, 0, 0}, jt_quat_identity());
    jt_clear_result r = query(a, b, &p, NULL);
    assert_close(r.distance, 0.5, 1e-15);
    assert_int_equal(r.part_a, 0);
    assert_int_equal(r.part_b, 0);
    bool skip_a[2] = {true, false}, skip_b[2] = {true, false};
    jt_clear_opts o = jt_clear_opts_default();
    o.skip_a = skip_a;
    r = query(a, b, &p, &o);
    brute bf = brute_force(a, b, &p, skip_a, NULL);
    assert_true(dist_equal(r.distance, bf.dist));
    assert_int_equal(r.part_a, 1);
    assert_int_equal(jt_mesh_triangle_part(a, r.tri_a), 1);
    o.skip_a = NULL;
    o.skip_b = skip_b;
    r = query(a, b, &p, &o);
    assert_true(dist_equal(r.distance, brute_force(a, b, &p, NULL, skip_b).dist));
    assert_int_equal(r.part_b, 1);
    /* skipping the touching part removes the collision */
    jt_pose t = jt_pose_make((jt_vec3){1.2, 0, 0}, jt_quat_identity());
    assert_true(query(a, b, &t, NULL).colliding);
    o.skip_b = NULL;
    o.skip_a = skip_a;
    r = query(a, b, &t, &o);
    assert_false(r.colliding);
    assert_true(dist_equal(r.distance, brute_force(a, b, &t, skip_a, NULL).dist));
    o.mode = JT_QUERY_COLLIDE;
    assert_false(query(a, b, &t, &o).colliding);
    /* random poses, random masks */
    uint64_t s = 61;
    for (int i = 0; i < 100; i++) {
        jt_pose q = rpose(&s, 4);
        bool ma[2] = {rnd(&s) < 0.5, false}, mb[2] = {false, rnd(&s) < 0.5};
        if (rnd(&s) < 0.5) {
            ma[0] = false;
            ma[1] = true;
        }
        jt_clear_opts oq = jt_clear_opts_default();
        oq.skip_a = ma;
        oq.skip_b = mb;
        oq.no_containment = true;
        jt_clear_result rq = query(a, b, &q, &oq);
        brute bq = brute_force(a, b, &q, ma, mb);
        assert_true(dist_equal(rq.distance, bq.dist));
        assert_int_equal(rq.colliding, bq.intersecting);
        assert_false(ma[rq.part_a]);
        assert_false(mb[rq.part_b]);
    }
    jt_mesh_destroy(a);
    jt_mesh_destroy(b);
    gfree(&ga);
    gfree(&gb);
}

/* Along a smooth motion, a query seeded with the previous pose's pair equals the unseeded one;
 * seeded with the answer's own pair, it tests no more bounding volumes than without. */
static void test_seed(void **state)
{
    (void)state;
    geom ga = {0}, gb = {0};
    add_torus(&ga, 1.0, 0.3, 24, 12, 0);            /* 576 */
    add_sphere(&gb, (jt_vec3){0, 0, 0}, 0.3, 8, 0); /* 224 */
    jt_mesh *a = gmesh(&ga), *b = gmesh(&gb);
    uint64_t s = 71;
    int prev_a = -1, prev_b = -1;
    long seeded_bv = 0, plain_bv = 0;
    int fewer = 0;
    for (int i = 0; i < 100; i++) {
        double t = 0.06 * i;
        jt_vec3 pos = {1.6 * cos(t), 1.6 * sin(t), 0.5 * sin(3 * t) + 0.2};
        jt_pose p = jt_pose_make(pos, jt_quat_from_axis_angle((jt_vec3){0.3, 0.4, 0.866}, t));
        jt_clear_result plain = query(a, b, &p, NULL);
        jt_clear_opts o = jt_clear_opts_default();
        o.seed_tri_a = prev_a;
        o.seed_tri_b = prev_b;
        jt_clear_result seeded = query(a, b, &p, &o);
        assert_true(dist_equal(seeded.distance, plain.distance));
        assert_int_equal(seeded.colliding, plain.colliding);
        if (!plain.colliding) {
            check_pair(a, b, &p, &seeded);
        }
        /* the best seed there is */
        if (plain.tri_a >= 0) {
            o.seed_tri_a = plain.tri_a;
            o.seed_tri_b = plain.tri_b;
            jt_clear_result good = query(a, b, &p, &o);
            assert_true(dist_equal(good.distance, plain.distance));
            assert_true(good.bv_tests <= plain.bv_tests);
            seeded_bv += good.bv_tests;
            plain_bv += plain.bv_tests;
            fewer += good.bv_tests < plain.bv_tests;
        }
        /* a random seed never changes the answer */
        o.seed_tri_a = (int)(rnd(&s) * jt_mesh_triangle_count(a));
        o.seed_tri_b = (int)(rnd(&s) * jt_mesh_triangle_count(b));
        assert_true(dist_equal(query(a, b, &p, &o).distance, plain.distance));
        prev_a = plain.tri_a;
        prev_b = plain.tri_b;
    }
    print_message("seed: %ld bounding-volume tests with the answer's pair as seed, %ld without "
                  "(fewer at %d of 100 poses)\n",
                  seeded_bv, plain_bv, fewer);
    jt_mesh_destroy(a);
    jt_mesh_destroy(b);
    gfree(&ga);
    gfree(&gb);
}

/* ---- point in solid ----------------------------------------------------------------------------
 */

/* Signed distance to the farthest face plane of a convex part: < 0 inside. */
static double convex_side(const jt_mesh *m, jt_vec3 x)
{
    double worst = -INFINITY;
    for (int t = 0; t < jt_mesh_triangle_count(m); t++) {
        jt_vec3 v[3];
        tri_of(m, t, v);
        jt_vec3 n =
            jt_vec3_normalize(jt_vec3_cross(jt_vec3_sub(v[1], v[0]), jt_vec3_sub(v[2], v[0])));
        worst = fmax(worst, jt_vec3_dot(n, jt_vec3_sub(x, v[0])));
    }
    return worst;
}

static void check_inside(const jt_mesh *m, jt_vec3 x, bool convex, int *n_in, int *n_out)
{
    bool want;
    if (convex) {
        /* inside: the nearest face plane is the surface's distance; outside: the farthest
         * plane's distance is a lower bound of it */
        double side = convex_side(m, x);
        if (fabs(side) < 1e-6) {
            return;
        }
        want = side < 0;
    } else {
        if (surface_dist(m, 0, x) < 1e-6) {
            return;
        }
        want = fabs(winding(m, 0, x)) > 0.5;
    }
    bool got = jt_mesh_point_inside(m, 0, x);
    if (got != want) {
        fail_msg("point (%.17g, %.17g, %.17g): inside %d, expected %d", x.x, x.y, x.z, got, want);
    }
    *(want ? n_in : n_out) += 1;
}

static void test_point_inside(void **state)
{
    (void)state;
    geom gs = {0}, gbx = {0}, gt_ = {0};
    add_sphere(&gs, (jt_vec3){0, 0, 0}, 1.0, 10, 0);
    add_box(&gbx, (jt_vec3){0, 0, 0}, (jt_vec3){1, 1, 1}, 0, -1);
    add_torus(&gt_, 1.0, 0.4, 16, 8, 0);
    jt_mesh *sph = gmesh(&gs), *box = gmesh(&gbx), *tor = gmesh(&gt_);
    jt_mesh *meshes[3] = {sph, box, tor};
    const bool convex[3] = {true, true, false};
    uint64_t s = 81;
    for (int k = 0; k < 3; k++) {
        const jt_mesh *m = meshes[k];
        int n_in = 0, n_out = 0;
        /* random points */
        for (int i = 0; i < 2000; i++) {
            check_inside(m, rvec(&s, -1.6, 1.6), convex[k], &n_in, &n_out);
        }
        /* on the lines through the vertices and the edge midpoints from the centre and off
         * it along the axes: rays along any axis or towards a vertex graze edges and vertices */
        const int *tri = jt_mesh_triangles(m);
        for (int t = 0; t < jt_mesh_triangle_count(m); t++) {
            jt_vec3 v0 = jt_mesh_vertex(m, tri[3 * t]), v1 = jt_mesh_vertex(m, tri[3 * t + 1]);
            jt_vec3 mid = jt_vec3_scale(jt_vec3_add(v0, v1), 0.5);
            const double f[] = {0.0, 0.25, 0.5, 0.9, 1.1, 1.5};
            for (int j = 0; j < 6; j++) {
                check_inside(m, jt_vec3_scale(v0, f[j]), convex[k], &n_in, &n_out);
                check_inside(m, jt_vec3_scale(mid, f[j]), convex[k], &n_in, &n_out);
                /* a vertex's coordinates shifted along one axis only */
                check_inside(m, (jt_vec3){v0.x * f[j], v0.y, v0.z}, convex[k], &n_in, &n_out);
                check_inside(m, (jt_vec3){v0.x, v0.y * f[j], v0.z}, convex[k], &n_in, &n_out);
                check_inside(m, (jt_vec3){v0.x, v0.y, v0.z * f[j]}, convex[k], &n_in, &n_out);
                check_inside(m, (jt_vec3){mid.x * f[j], mid.y, mid.z}, convex[k], &n_in, &n_out);
            }
        }
        /* the box's centre: every axis ray hits a face's diagonal at its middle */
        check_inside(m, (jt_vec3){0, 0, 0}, convex[k], &n_in, &n_out);
        print_message("point inside, mesh %d: %d inside, %d outside\n", k, n_in, n_out);
        assert_true(n_in > 100 && n_out > 100);
    }
    /* an open part bounds no solid */
    jt_mesh *open = box_mesh((jt_vec3){0, 0, 0}, (jt_vec3){1, 1, 1}, 3);
    assert_false(jt_mesh_point_inside(open, 0, (jt_vec3){0, 0, 0}));
    assert_false(jt_mesh_point_inside(open, 0, (jt_vec3){0.1, -0.2, 0.3}));
    /* a second part: each part answers for itself */
    geom g2 = {0};
    add_box(&g2, (jt_vec3){0, 0, 0}, (jt_vec3){1, 1, 1}, 0, -1);
    add_box(&g2, (jt_vec3){5, 0, 0}, (jt_vec3){1, 1, 1}, 1, -1);
    jt_mesh *two = gmesh(&g2);
    assert_true(jt_mesh_point_inside(two, 0, (jt_vec3){0, 0, 0}));
    assert_false(jt_mesh_point_inside(two, 1, (jt_vec3){0, 0, 0}));
    assert_true(jt_mesh_point_inside(two, 1, (jt_vec3){5, 0, 0}));
    assert_false(jt_mesh_point_inside(two, 0, (jt_vec3){5, 0, 0}));
    jt_mesh_destroy(two);
    jt_mesh_destroy(open);
    jt_mesh_destroy(sph);
    jt_mesh_destroy(box);
    jt_mesh_destroy(tor);
    gfree(&gs);
    gfree(&gbx);
    gfree(&gt_);
    gfree(&g2);
}

/* ---- the tracker: queries kept from pose to pose ------------------------------------------- */

/* The cylinder of radius r about the x axis, angles phi0..phi1, x 0..len, nu x nv quads (two
 * triangles each, open), placed at off. */
static void add_cyl_patch(geom *g, jt_vec3 off, double r, double phi0, double phi1, double len,
                          int nu, int nv, int part)
{
    int first = g->nv;
    for (int i = 0; i <= nu; i++) {
        for (int j = 0; j <= nv; j++) {
            double x = len * i / nu, ph = phi0 + (phi1 - phi0) * j / nv;
            gv(g, jt_vec3_add(off, (jt_vec3){x, r * cos(ph), r * sin(ph)}));
        }
    }
#define CV(i, j) (first + (i) * (nv + 1) + (j))
    for (int i = 0; i < nu; i++) {
        for (int j = 0; j < nv; j++) {
            gt(g, CV(i, j), CV(i + 1, j), CV(i + 1, j + 1), part);
            gt(g, CV(i, j), CV(i + 1, j + 1), CV(i, j + 1), part);
        }
    }
#undef CV
}

static jt_clear_result tquery(jt_clear_tracker *t, const jt_pose *p, const jt_clear_opts *o)
{
    jt_clear_result r;
    jt_error err = {0};
    jt_status st = jt_clear_tracker_query(t, p, o, &r, &err);
    if (st != JT_OK) {
        fail_msg("jt_clear_tracker_query: %s (%s)", err.message, jt_status_name(st));
    }
    return r;
}

/* A path of B: from p0 to p1 while turning by `angle` about `axis`, s in [0, 1]. */
typedef struct path {
    jt_vec3 p0, p1, axis;
    double angle;
} path;

static jt_pose path_at(const path *w, double s)
{
    jt_vec3 pos = jt_vec3_add(w->p0, jt_vec3_scale(jt_vec3_sub(w->p1, w->p0), s));
    return jt_pose_make(pos, jt_quat_from_axis_angle(w->axis, w->angle * s));
}

typedef struct track_work {
    long tracked, plain; /* bounding-volume and triangle tests of the exact distance queries */
    int poses, colliding, within;
} track_work;

/* n poses along a path, each against the brute force: one tracker asked the exact distance
 * alone, and one asked every mode in turn (exact, to a tolerance, within the margin, collide),
 * both with A's parts skip_a skipped from pose `skip_from` on. */
static void check_track(const jt_mesh *a, const jt_mesh *b, const path *w, int n, double margin,
                        const bool *skip_a, int skip_from, track_work *tw)
{
    jt_clear_tracker *t1 = NULL, *t2 = NULL;
    jt_error err = {0};
    assert_int_equal(jt_clear_tracker_create(a, b, &t1, &err), JT_OK);
    assert_int_equal(jt_clear_tracker_create(a, b, &t2, &err), JT_OK);
    for (int k = 0; k < n; k++) {
        jt_pose p = path_at(w, (double)k / (n - 1));
        const bool *skip = k >= skip_from ? skip_a : NULL;
        brute bf = brute_force(a, b, &p, skip, NULL);
        jt_clear_opts o = opts_mode(JT_QUERY_DISTANCE, 0, true);
        o.skip_a = skip;
        jt_clear_result r = tquery(t1, &p, &o), plain = query(a, b, &p, &o);
        if (!dist_equal(r.distance, bf.dist)) {
            fail_msg("pose %d: tracked distance %.17g, brute force %.17g", k, r.distance, bf.dist);
        }
        assert_int_equal(r.colliding, bf.intersecting);
        check_pair(a, b, &p, &r);
        tw->tracked += r.bv_tests + r.tri_tests;
        tw->plain += plain.bv_tests + plain.tri_tests;
        tw->poses++;
        tw->colliding += bf.intersecting;
        tw->within += bf.dist < margin;
        switch (k % 4) {
        case 0: {
            jt_clear_result e = tquery(t2, &p, &o);
            assert_true(dist_equal(e.distance, bf.dist));
            break;
        }
        case 1: {
            o.tolerance = 0.01;
            o.rel_tolerance = 0.05;
            jt_clear_result e = tquery(t2, &p, &o);
            assert_true(e.distance >= bf.dist - 1e-12 &&
                        e.distance <= bf.dist + fmax(0.01, 0.05 * e.distance) + 1e-12);
            check_pair(a, b, &p, &e);
            break;
        }
        case 2:
            if (fabs(bf.dist - margin) > 1e-9) {
                jt_clear_opts ow = opts_mode(JT_QUERY_WITHIN, margin, true);
                ow.skip_a = skip;
                assert_int_equal(tquery(t2, &p, &ow).within, bf.dist < margin);
            }
            break;
        default: {
            jt_clear_opts oc = opts_mode(JT_QUERY_COLLIDE, 0, true);
            oc.skip_a = skip;
            assert_int_equal(tquery(t2, &p, &oc).colliding, bf.intersecting);
        }
        }
    }
    jt_clear_tracker_destroy(t1);
    jt_clear_tracker_destroy(t2);
}

/* Paths through contact and out again, slivers, parts skipped midway, and jumps: the tracker's
 * answers are the brute force's at every pose. */
static void test_track_brute(void **state)
{
    (void)state;
    geom gs = {0}, gx = {0}, gt_ = {0}, gu = {0}, gm = {0};
    add_sphere(&gs, (jt_vec3){0, 0, 0}, 1.0, 8, 0);
    add_box(&gx, (jt_vec3){0.1, 0, 0}, (jt_vec3){0.4, 0.3, 0.2}, 0, -1);
    add_torus(&gt_, 1.0, 0.35, 16, 8, 0);
    uint64_t s = 81;
    add_soup(&gu, &s, 200, 1.0, 3);
    add_box(&gm, (jt_vec3){-1, 0, 0}, (jt_vec3){0.5, 0.5, 0.5}, 0, -1);
    add_sphere(&gm, (jt_vec3){0, 1.2, 0}, 0.5, 8, 1);
    add_box(&gm, (jt_vec3){1.2, 0, 0}, (jt_vec3){0.3, 0.6, 0.2}, 2, -1);
    jt_mesh *sph = gmesh(&gs), *box = gmesh(&gx), *tor = gmesh(&gt_), *soup = gmesh(&gu),
            *multi = gmesh(&gm);
    track_work tw = {0};
    const path through = {{-2.5, 0.3, 0.1}, {2.5, -0.2, 0.3}, {0.3, 0.4, 0.866}, 2.0};
    check_track(sph, box, &through, 150, 0.2, NULL, 1 << 30, &tw);
    const path ring = {{0, 0, 1.3}, {0.4, 0.2, -1.3}, {1, 0, 0}, 1.5};
    check_track(tor, sph, &ring, 120, 0.1, NULL, 1 << 30, &tw);
    const path sliver = {{-2, 0, 0}, {2, 0.5, 0}, {0, 0, 1}, 3.0};
    check_track(soup, box, &sliver, 120, 0.15, NULL, 1 << 30, &tw);
    bool skip[3] = {true, false, true};
    const path multi_path = {{-1.5, -1.2, 0}, {1.5, 1.5, 0.2}, {0, 1, 0}, 1.0};
    check_track(multi, box, &multi_path, 120, 0.3, skip, 60, &tw);
    print_message("tracker: %d poses (%d colliding, %d within the margin), %ld tests tracked, "
                  "%ld from the roots\n",
                  tw.poses, tw.colliding, tw.within, tw.tracked, tw.plain);
    assert_true(tw.colliding > 0 && tw.within > tw.colliding && tw.within < tw.poses);
    /* jumps: every pose far from the last */
    jt_clear_tracker *t = NULL;
    jt_error err = {0};
    assert_int_equal(jt_clear_tracker_create(tor, soup, &t, &err), JT_OK);
    for (int i = 0; i < 60; i++) {
        jt_pose p = rpose(&s, 2.0);
        jt_clear_opts o = opts_mode(JT_QUERY_DISTANCE, 0, i % 2 == 0);
        jt_clear_result r = tquery(t, &p, &o), q = query(tor, soup, &p, &o);
        assert_true(dist_equal(r.distance, q.distance));
        assert_int_equal(r.colliding, q.colliding);
        assert_int_equal(r.contained, q.contained);
    }
    jt_clear_tracker_destroy(t);
    jt_mesh *meshes[] = {sph, box, tor, soup, multi};
    geom *geoms[] = {&gs, &gx, &gt_, &gu, &gm};
    for (int i = 0; i < 5; i++) {
        jt_mesh_destroy(meshes[i]);
        gfree(geoms[i]);
    }
}

/* Near-parallel smooth surfaces, where every leaf pair near the answer is within a fraction of
 * a millimetre of it: a fine cylindrical patch B sliding 1 mm to 3 cm outside a fine cylinder
 * A, and two flat grids 1e-6 m apart; the same 1e6 m from the origin. Exact at every pose, and
 * the tracker does less work than walks from the roots. */
static void check_near_parallel(jt_vec3 origin, track_work *tw)
{
    geom ga = {0}, gb = {0}, gc = {0}, gd = {0};
    add_cyl_patch(&ga, origin, 1.0, -0.6, 0.6, 1.5, 40, 24, 0);           /* 1920 */
    add_cyl_patch(&gb, (jt_vec3){0, 0, 0}, 1.001, -0.2, 0.2, 0.4, 12, 8, 0); /* 192 */
    jt_mesh *a = gmesh(&ga), *b = gmesh(&gb);
    const path slide = {jt_vec3_add(origin, (jt_vec3){0.1, 0, 0}),
                        jt_vec3_add(origin, (jt_vec3){1.0, 0.03, 0.0}), {1, 0, 0}, 0.3};
    check_track(a, b, &slide, 80, 0.01, NULL, 1 << 30, tw);
    /* flat grids: A in z = 0 (origin), B 1e-6 above, sliding and turning about z */
    for (int i = 0; i <= 20; i++) {
        for (int j = 0; j <= 20; j++) {
            gv(&gc, jt_vec3_add(origin, (jt_vec3){0.05 * i, 0.05 * j, 0}));
            gv(&gd, (jt_vec3){0.02 * i, 0.02 * j, 0});
        }
    }
    for (int i = 0; i < 20; i++) {
        for (int j = 0; j < 20; j++) {
            int v = i * 21 + j;
            gt(&gc, v, v + 21, v + 22, 0);
            gt(&gc, v, v + 22, v + 1, 0);
            gt(&gd, v, v + 21, v + 22, 0);
            gt(&gd, v, v + 22, v + 1, 0);
        }
    }
    jt_mesh *c = gmesh(&gc), *d = gmesh(&gd);
    const path glide = {jt_vec3_add(origin, (jt_vec3){0.1, 0.1, 1e-6}),
                        jt_vec3_add(origin, (jt_vec3){0.5, 0.4, 1e-6}), {0, 0, 1}, 0.2};
    check_track(c, d, &glide, 60, 1e-3, NULL, 1 << 30, tw);
    jt_mesh_destroy(a);
    jt_mesh_destroy(b);
    jt_mesh_destroy(c);
    jt_mesh_destroy(d);
    gfree(&ga);
    gfree(&gb);
    gfree(&gc);
    gfree(&gd);
}

static void test_track_near_parallel(void **state)
{
    (void)state;
    track_work near = {0}, far = {0};
    check_near_parallel((jt_vec3){0, 0, 0}, &near);
    check_near_parallel((jt_vec3){6e5, -6e5, 6e5}, &far); /* 1.04e6 m out */
    print_message("near-parallel: %ld tests tracked, %ld from the roots; 1e6 m out: %ld, %ld\n",
                  near.tracked, near.plain, far.tracked, far.plain);
    assert_true(near.tracked < near.plain && far.tracked < far.plain);
}

/* A search within a bracket, as the closest pass's Brent search asks it: poses about one point
 * of a path, jumping from side to side and closing in (a golden-section order). Held
 * (cq_tracker_hold_front), the front is not restarted on a query's cost: every answer is still
 * the brute force's, and the search costs fewer tests than with the cost rule, which restarts
 * whenever a query retests more than half a fresh walk. */
static long held_search(const jt_mesh *a, const jt_mesh *b, const path *w, bool hold)
{
    jt_clear_tracker *t = NULL;
    jt_error err = {0};
    assert_int_equal(jt_clear_tracker_create(a, b, &t, &err), JT_OK);
    if (hold) {
        cq_tracker_hold_front(t);
    }
    long work = 0;
    double lo = 0.3, hi = 0.7, g = 0.381966011250105;
    for (int k = 0; k < 24; k++) {
        double s = k == 0 ? 0.5 : k % 2 == 1 ? lo + g * (hi - lo) : hi - g * (hi - lo);
        if (k % 2 == 0 && k > 0) {
            lo += 0.5 * g * (hi - lo), hi -= 0.5 * g * (hi - lo);
        }
        jt_pose p = path_at(w, s);
        jt_clear_opts o = opts_mode(JT_QUERY_DISTANCE, 0, true);
        jt_clear_result r = tquery(t, &p, &o);
        brute bf = brute_force(a, b, &p, NULL, NULL);
        if (!dist_equal(r.distance, bf.dist)) {
            fail_msg("search pose %d (s %.6f, held %d): tracked %.17g, brute force %.17g", k, s,
                     hold, r.distance, bf.dist);
        }
        check_pair(a, b, &p, &r);
        work += r.bv_tests + r.tri_tests;
    }
    jt_clear_tracker_destroy(t);
    return work;
}

static void test_track_held_search(void **state)
{
    (void)state;
    geom ga = {0}, gb = {0}, gt_ = {0}, gu = {0};
    add_cyl_patch(&ga, (jt_vec3){0, 0, 0}, 1.0, -0.6, 0.6, 1.5, 40, 24, 0);
    add_cyl_patch(&gb, (jt_vec3){0, 0, 0}, 1.001, -0.2, 0.2, 0.4, 12, 8, 0);
    add_torus(&gt_, 1.0, 0.35, 16, 8, 0);
    uint64_t seed = 97;
    add_soup(&gu, &seed, 200, 1.0, 3);
    jt_mesh *a = gmesh(&ga), *b = gmesh(&gb), *tor = gmesh(&gt_), *soup = gmesh(&gu);
    const path past = {{0.1, -0.1, 0}, {0.2, 0.1, 0.02}, {1, 0, 0}, 0.05};
    const path ring = {{0, 0, 1.6}, {0.4, 0.2, -1.6}, {1, 0, 0}, 1.5};
    long held = held_search(a, b, &past, true), kept = held_search(a, b, &past, false);
    long held2 = held_search(tor, soup, &ring, true), kept2 = held_search(tor, soup, &ring, false);
    print_message("bracketed search: %ld tests held, %ld with the cost rule; torus/soup %ld, %ld\n",
                  held, kept, held2, kept2);
    assert_true(held <= kept && held2 <= kept2);
    jt_mesh_destroy(a);
    jt_mesh_destroy(b);
    jt_mesh_destroy(tor);
    jt_mesh_destroy(soup);
    gfree(&ga);
    gfree(&gb);
    gfree(&gt_);
    gfree(&gu);
}

/* A tracker refuses what jt_clear_query refuses, and goes on after it. */
static void test_track_bad_input(void **state)
{
    (void)state;
    jt_mesh *a = box_mesh((jt_vec3){0, 0, 0}, (jt_vec3){1, 1, 1}, -1);
    jt_mesh *b = box_mesh((jt_vec3){0, 0, 0}, (jt_vec3){0.5, 0.5, 0.5}, -1);
    jt_clear_tracker *t = NULL;
    jt_error err = {0};
    assert_int_equal(jt_clear_tracker_create(NULL, b, &t, &err), JT_ERR_USAGE);
    assert_null(t);
    assert_int_equal(jt_clear_tracker_create(a, b, &t, &err), JT_OK);
    jt_pose bad = jt_pose_make((jt_vec3){3, 0, 0}, jt_quat_identity());
    bad.rot.m[0][0] = 2;
    jt_clear_result r;
    assert_int_equal(jt_clear_tracker_query(t, &bad, NULL, &r, &err), JT_ERR_INPUT);
    assert_int_equal(jt_clear_tracker_query(NULL, &bad, NULL, &r, &err), JT_ERR_USAGE);
    jt_pose p = jt_pose_make((jt_vec3){3, 0, 0}, jt_quat_identity());
    assert_int_equal(jt_clear_tracker_query(t, &p, NULL, &r, &err), JT_OK);
    assert_close(r.distance, 1.5, 1e-15);
    jt_clear_tracker_destroy(t);
    jt_clear_tracker_destroy(NULL);
    jt_mesh_destroy(a);
    jt_mesh_destroy(b);
}

/* ---- two pairs' bounds at once ------------------------------------------------------------- */

static void same_pair(const cq_pair *x, const cq_pair *y)
{
    assert_int_equal(x->a, y->a);
    assert_int_equal(x->b, y->b);
    assert_int_equal(x->split_a, y->split_a);
    assert_memory_equal(&x->lb, &y->lb, sizeof x->lb); /* to the bit */
}

/* One random pair of pairs (an A split, a B split, or unrelated nodes) of q's trees, each bound
 * alone (cq_pair_bound) and both together (cq_pair_bound2, the two-lane walk's). */
static void check_two_lanes(cq_query *q, uint64_t *s)
{
    const bvh *ta = q->ta, *tb = q->tb;
    int a0 = (int)(jt_test_uniform(s) * ta->n_nodes), b0 = (int)(jt_test_uniform(s) * tb->n_nodes);
    int a1 = (int)(jt_test_uniform(s) * ta->n_nodes), b1 = (int)(jt_test_uniform(s) * tb->n_nodes);
    double kind = jt_test_uniform(s);
    if (kind < 0.4) {
        b1 = b0; /* an A split: one placed B box for both */
    } else if (kind < 0.8) {
        a1 = a0;
    }
    cq_placed p0 = cq_place(q, b0), p1 = cq_place(q, b1);
    cq_placed s0 = p0, s1 = p1;
    cq_pair want0 = cq_pair_bound(q, a0, &s0);
    cq_pair want1 = cq_pair_bound(q, a1, b1 == b0 ? &s0 : &s1);
    cq_pair got0, got1;
    cq_pair_bound2(q, a0, &p0, a1, b1 == b0 ? &p0 : &p1, &got0, &got1);
    same_pair(&want0, &got0);
    same_pair(&want1, &got1);
}

/* Every early return of the box bound (the spheres squared and not, the line of the centres,
 * the faces), coincident centres (a mesh against itself), slivers, true bounds and the cut's
 * kinds, 1e6 m from the origin: the two-lane bounds equal the scalar ones to the bit. */
static void test_two_lane_bounds_exact(void **state)
{
    (void)state;
    uint64_t s = 77;
    geom ga = {0}, gb = {0};
    add_soup(&ga, &s, 600, 1.0, 2);
    add_sphere(&ga, (jt_vec3){2.0, 0, 0}, 0.5, 12, 1);
    add_torus(&gb, 0.6, 0.1, 24, 12, 0);
    for (int k = 0; k < 40; k++) { /* slivers: a needle and a flat triangle in each */
        jt_vec3 c = rvec(&s, -1, 1);
        gt(&gb, gv(&gb, c), gv(&gb, jt_vec3_add(c, (jt_vec3){0.3, 1e-9, 0})),
           gv(&gb, jt_vec3_add(c, (jt_vec3){0.6, 0, 1e-12})), 0);
    }
    gb.nparts = 1;
    jt_mesh *a = gmesh(&ga), *b = gmesh(&gb);
    const jt_mesh *pairs[4][2] = {{a, b}, {b, a}, {a, a}, {b, b}};
    const jt_query_mode modes[2] = {JT_QUERY_DISTANCE, JT_QUERY_WITHIN};
    for (int m = 0; m < 4; m++) {
        for (int trial = 0; trial < 400; trial++) {
            jt_pose pose = m >= 2 && trial % 4 == 0
                               ? jt_pose_make((jt_vec3){0, 0, 0}, jt_quat_identity())
                               : rpose(&s, 2.5);
            if (trial % 7 == 0) {
                pose.pos = jt_vec3_add(pose.pos, (jt_vec3){1e6, -1e6, 1e6});
            }
            cq_query q = {.ta = &pairs[m][0]->tree, .tb = &pairs[m][1]->tree, .r = pose.rot,
                          .t = pose.pos, .mode = modes[trial % 2], .true_bounds = trial % 3 == 0,
                          .best_a = -1, .best_b = -1};
            double cuts[4] = {INFINITY, 0.0, 0.05, jt_test_uniform(&s) * 3.0};
            q.bound = q.cut = cuts[trial % 4];
            for (int k = 0; k < 50; k++) {
                check_two_lanes(&q, &s);
            }
        }
    }
    jt_mesh_destroy(a);
    jt_mesh_destroy(b);
    gfree(&ga);
    gfree(&gb);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_boxes_face_to_face),
        cmocka_unit_test(test_crossed_edges),
        cmocka_unit_test(test_touching_coplanar),
        cmocka_unit_test(test_containment),
        cmocka_unit_test(test_spheres_analytic),
        cmocka_unit_test(test_huge_translation),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_skip_parts),
        cmocka_unit_test(test_seed),
        cmocka_unit_test(test_point_inside),
        cmocka_unit_test(test_sphere_box_brute),
        cmocka_unit_test(test_torus_sphere_brute),
        cmocka_unit_test(test_soups_brute),
        cmocka_unit_test(test_multipart_brute),
        cmocka_unit_test(test_duplicates_and_slivers),
        cmocka_unit_test(test_large_brute),
        cmocka_unit_test(test_fan_leaves),
        cmocka_unit_test(test_bvh_threads),
        cmocka_unit_test(test_large_faces_over_fine_mesh),
        cmocka_unit_test(test_track_bad_input),
        cmocka_unit_test(test_track_brute),
        cmocka_unit_test(test_track_near_parallel),
        cmocka_unit_test(test_track_held_search),
        cmocka_unit_test(test_two_lane_bounds_exact),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
