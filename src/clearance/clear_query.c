/* Mesh-mesh queries: exact distance, "within margin" and collision, with a containment test.
 *
 * Design. The pairs of A's and B's trees are walked against a bound: the best distance so far
 * (DISTANCE), the margin (WITHIN) or zero (COLLIDE). A pair of boxes is dropped as soon as a
 * lower bound of the distance between them reaches the bound. DISTANCE walks best first (a
 * min-heap on the lower bounds), each popped pair followed straight down its nearer child pair
 * while that stays the least pair in the heap (the farther child goes to the heap): the pairs
 * opened are exactly those whose bound is below the answer, with half the heap operations.
 * WITHIN and COLLIDE walk depth first, the nearer child first, and stop at the first pair.
 * A pair's children split the box whose extent along the line of the centres is the larger
 * (B's unless A's is SPLIT_BIAS^-1 times B's): that extent is what the bound loses to the box,
 * so splitting it tightens the bound most. Splitting the larger sphere instead keeps a thick
 * store node against thin fuselage panels and opens twice the pairs on the envelope's
 * fuselage queries (bench_clear's random poses 25% more, its near-contact drop the same).
 *
 * The lower bound of a box pair is the largest of gaps each of which bounds the distance: the
 * two spheres; the gap along the line of the centres (the boxes' extents along it subtracted:
 * nearly exact for boxes small against their distance); the distance of A's box to the box
 * along A's axes that holds B (the three face gaps in quadrature; B's faces the same when B's
 * box is the larger); the gap along the line from the point of A's box nearest B's centre to
 * that centre (a flat patch with a box off to its side). They go in three stages, cheapest
 * first, the test stopping at the first that prunes. The nine edge axes rarely beat these gaps
 * and cost as much as all of them (about 30% more work per query with them), so only COLLIDE,
 * where they decide overlaps, uses them. B's boxes are placed in A's frame once per walk step,
 * not once per test. A leaf of a few large triangles (a 12-triangle pylon) is much larger than
 * they are, so against a smaller box its triangles' own gaps bound the pair (jt_tri_box_gap).
 * Leaf pairs go to the exact triangle primitives (tri_dist.h), whose own cheap bounds drop most
 * far pairs. With a seed pair (the previous answer along a trajectory) the
 * bound is tight from the first test. The distance is exact because pruning only ever drops
 * pairs proven no closer than a pair already found (every bound is padded against rounding).
 * Containment (no touching triangles, one body inside a closed part of the other) is decided
 * by ray parity from one vertex per part. */
#include "clearance/clear_query_impl.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* |C_ij| is padded by this against the rounding of the box axes' products */
#define AXIS_EPS 1e-12
/* the stack lives on the C stack up to this many pairs */
#define STACK_LOCAL 256
/* a pair splits A's box when A's extent along the line of the centres is at least 1 / SPLIT_BIAS
 * times B's (0.35, 0.5, 0.7 and 1 measured on bench_clear and the envelope's queries: 0.5; then
 * with bench_clear --dense, box tests per exact query against 0.5's: 0.7 on the dense slide -5 %,
 * its random poses -1 %, the ROBIN drop -4 % (its first 0.5 m +2.5 %), ROBIN's random poses
 * -3.5 %, the envelope's phase B -1.5 % in time; 1 gave -9 % on the dense slide but +3 % near
 * the ROBIN pylon and +3 % on the envelope: 0.7) */
#define SPLIT_BIAS 0.7
/* a leaf's triangles bound a pair when the leaf's sphere is at least this many times the other
 * box's (1, 1.5, 2, 3, 4 and 6 measured: 2; smaller costs fine meshes more than it saves) */
#define LEAF_RATIO 2.0

cq_placed cq_place(const cq_query *q, int b)
{
    const bvh_node *nb = &q->tb->nodes[b];
    return (cq_placed){jt_vec3_add(jt_mat3_apply(q->r, nb->centre), q->t), {{0, 0, 0}}, nb, b,
                       false};
}

static void place_axes(const cq_query *q, cq_placed *p)
{
    for (int j = 0; j < 3; j++) {
        p->axes[j] = jt_mat3_apply(q->r, jt_vec3_make(p->n->axes.m[j][0], p->n->axes.m[j][1],
                                                      p->n->axes.m[j][2]));
    }
    p->placed_axes = true;
}

/* Lower bound of the distance of A's box na and B's box pb, exact enough to prune: it stops at
 * the first group of bounds that prunes (the value returned then prunes too, nothing more).
 * *split_a: should the pair's children split A's box? The box whose extent along the line of
 * the centres is the larger loosens the bound more (a thick store node facing a thin fuselage
 * panel: the store's), so it is split, B's unless A's extent is SPLIT_BIAS^-1 times B's; both
 * extents are the bound's own terms. Unrolled by hand: this is the inner loop of every query. */
static double bv_lower_bound(cq_query *q, const bvh_node *na, cq_placed *pb, bool *split_a)
{
    q->bv_tests++;
    const bvh_node *nb = pb->n;
    *split_a = na->radius >= nb->radius; /* coincident centres: the larger sphere */
    const double dx = pb->centre.x - na->centre.x, dy = pb->centre.y - na->centre.y,
                 dz = pb->centre.z - na->centre.z;
    /* the spheres: |d| - ra - rb, compared squared while it prunes (no root) */
    const double rs = na->radius + nb->radius, dd = dx * dx + dy * dy + dz * dz;
    const double cut = q->mode == JT_QUERY_COLLIDE ? 0.0 : q->cut; /* prune lb >= cut */
    const double reach = cut + rs;
    if (q->mode != JT_QUERY_COLLIDE && dd >= reach * reach) {
        /* |d| - ra - rb >= cut (to rounding, as every bound here) */
        return q->true_bounds ? sqrt(dd) - rs : cut;
    }
    const double dn = sqrt(dd);
    double lb = dn - rs;
    if (cq_prunes(q, lb)) {
        return lb;
    }
    const jt_mat3 *A = &na->axes;
    if (!pb->placed_axes) {
        place_axes(q, pb);
    }
    const jt_vec3 *bw = pb->axes;
    const double ha0 = na->half.x, ha1 = na->half.y, ha2 = na->half.z;
    const double hb0 = nb->half.x, hb1 = nb->half.y, hb2 = nb->half.z;
    /* d in A's axes (t) and in B's (u) */
    const double t0 = A->m[0][0] * dx + A->m[0][1] * dy + A->m[0][2] * dz;
    const double t1 = A->m[1][0] * dx + A->m[1][1] * dy + A->m[1][2] * dz;
    const double t2 = A->m[2][0] * dx + A->m[2][1] * dy + A->m[2][2] * dz;
    const double u0 = bw[0].x * dx + bw[0].y * dy + bw[0].z * dz;
    const double u1 = bw[1].x * dx + bw[1].y * dy + bw[1].z * dz;
    const double u2 = bw[2].x * dx + bw[2].y * dy + bw[2].z * dz;
    /* the axis through the centres: |d| less the boxes' extents along it (near-optimal for
     * boxes small against their distance, where the face axes are not) */
    if (dn > 0.0) {
        double ea = ha0 * fabs(t0) + ha1 * fabs(t1) + ha2 * fabs(t2);
        double eb = hb0 * fabs(u0) + hb1 * fabs(u1) + hb2 * fabs(u2);
        *split_a = SPLIT_BIAS * ea >= eb;
        double g = dn - (ea + eb) * (1.0 + 1e-12) / dn;
        lb = g > lb ? g : lb;
        if (cq_prunes(q, lb)) {
            return lb;
        }
    }
#define DOT(x0, x1, x2, v) ((x0) * (v).x + (x1) * (v).y + (x2) * (v).z)
    const double c00 = DOT(A->m[0][0], A->m[0][1], A->m[0][2], bw[0]);
    const double c01 = DOT(A->m[0][0], A->m[0][1], A->m[0][2], bw[1]);
    const double c02 = DOT(A->m[0][0], A->m[0][1], A->m[0][2], bw[2]);
    const double c10 = DOT(A->m[1][0], A->m[1][1], A->m[1][2], bw[0]);
    const double c11 = DOT(A->m[1][0], A->m[1][1], A->m[1][2], bw[1]);
    const double c12 = DOT(A->m[1][0], A->m[1][1], A->m[1][2], bw[2]);
    const double c20 = DOT(A->m[2][0], A->m[2][1], A->m[2][2], bw[0]);
    const double c21 = DOT(A->m[2][0], A->m[2][1], A->m[2][2], bw[1]);
    const double c22 = DOT(A->m[2][0], A->m[2][1], A->m[2][2], bw[2]);
#undef DOT
    /* |C_ij| padded against the rounding of the axes' products */
    const double a00 = fabs(c00) + AXIS_EPS, a01 = fabs(c01) + AXIS_EPS, a02 = fabs(c02) + AXIS_EPS;
    const double a10 = fabs(c10) + AXIS_EPS, a11 = fabs(c11) + AXIS_EPS, a12 = fabs(c12) + AXIS_EPS;
    const double a20 = fabs(c20) + AXIS_EPS, a21 = fabs(c21) + AXIS_EPS, a22 = fabs(c22) + AXIS_EPS;
    /* B lies in the box along A's axes of half-sides sum_j hb_j |C_ij| about its centre: the
     * distance of two such aligned boxes, the gaps along the three axes in quadrature, bounds
     * the boxes' distance (tighter than the largest single gap when B is off to the side) */
    double g0 = fabs(t0) - ha0 - (hb0 * a00 + hb1 * a01 + hb2 * a02);
    double g1 = fabs(t1) - ha1 - (hb0 * a10 + hb1 * a11 + hb2 * a12);
    double g2 = fabs(t2) - ha2 - (hb0 * a20 + hb1 * a21 + hb2 * a22);
    g0 = g0 > 0.0 ? g0 : 0.0, g1 = g1 > 0.0 ? g1 : 0.0, g2 = g2 > 0.0 ? g2 : 0.0;
    double gg = g0 * g0 + g1 * g1 + g2 * g2;
    if (nb->radius > na->radius) { /* B's faces, the same in B's axes, when B is the larger
                                      box (the walk mostly keeps it the smaller) */
        double h0 = fabs(u0) - hb0 - (ha0 * a00 + ha1 * a10 + ha2 * a20);
        double h1 = fabs(u1) - hb1 - (ha0 * a01 + ha1 * a11 + ha2 * a21);
        double h2 = fabs(u2) - hb2 - (ha0 * a02 + ha1 * a12 + ha2 * a22);
        h0 = h0 > 0.0 ? h0 : 0.0, h1 = h1 > 0.0 ? h1 : 0.0, h2 = h2 > 0.0 ? h2 : 0.0;
        double hh = h0 * h0 + h1 * h1 + h2 * h2;
        gg = gg > hh ? gg : hh;
    }
    if (lb < 0.0 || gg > lb * lb) {
        lb = sqrt(gg);
    }
    /* the axis from the point of A's box nearest B's centre to that centre (A's frame): the
     * separating direction of a flat patch and a box off to its side */
    {
        double e0 = t0 - (t0 > ha0 ? ha0 : (t0 < -ha0 ? -ha0 : t0));
        double e1 = t1 - (t1 > ha1 ? ha1 : (t1 < -ha1 ? -ha1 : t1));
        double e2 = t2 - (t2 > ha2 ? ha2 : (t2 < -ha2 ? -ha2 : t2));
        double ee = e0 * e0 + e1 * e1 + e2 * e2;
        if (ee > 0.0) {
            double en = sqrt(ee);
            double ra = ha0 * fabs(e0) + ha1 * fabs(e1) + ha2 * fabs(e2);
            double rb = hb0 * fabs(e0 * c00 + e1 * c10 + e2 * c20) +
                        hb1 * fabs(e0 * c01 + e1 * c11 + e2 * c21) +
                        hb2 * fabs(e0 * c02 + e1 * c12 + e2 * c22);
            double g = (e0 * t0 + e1 * t1 + e2 * t2 - (ra + rb) * (1.0 + 1e-12)) / en;
            lb = g > lb ? g : lb;
        }
    }
    if (cq_prunes(q, lb)) {
        return lb;
    }
    if (q->mode != JT_QUERY_COLLIDE) {
        return lb; /* the edge axes rarely beat the axes above on a gap; they decide overlaps */
    }
    /* edge-edge axes a_i x b_j, unit after dividing by |.| = sqrt(1 - C_ij^2): compared
     * squared, the root taken only when the axis beats the bound so far */
    const double c[3][3] = {{c00, c01, c02}, {c10, c11, c12}, {c20, c21, c22}};
    const double ac[3][3] = {{a00, a01, a02}, {a10, a11, a12}, {a20, a21, a22}};
    const double ta[3] = {t0, t1, t2}, ha[3] = {ha0, ha1, ha2}, hb[3] = {hb0, hb1, hb2};
    const double lb2 = lb > 0.0 ? lb * lb : 0.0;
    double best = lb2, best_s2 = 1.0;
    for (int i = 0; i < 3; i++) {
        int i1 = i == 2 ? 0 : i + 1, i2 = i == 0 ? 2 : i - 1;
        for (int j = 0; j < 3; j++) {
            int j1 = j == 2 ? 0 : j + 1, j2 = j == 0 ? 2 : j - 1;
            double s2 = 1.0 - c[i][j] * c[i][j];
            if (s2 < 1e-10) {
                continue; /* nearly parallel axes: the face axes bound this direction */
            }
            double tl = ta[i2] * c[i1][j] - ta[i1] * c[i2][j];
            double ra = ha[i1] * ac[i2][j] + ha[i2] * ac[i1][j];
            double rb = hb[j1] * ac[i][j2] + hb[j2] * ac[i][j1];
            double g = fabs(tl) - ra - rb;
            /* g / sqrt(s2) beats sqrt(best / best_s2)? */
            if (g > 0.0 && g * g * best_s2 > best * s2) {
                best = g * g, best_s2 = s2;
            }
        }
    }
    if (best != lb2) {
        double g = sqrt(best / best_s2);
        lb = g > lb ? g : lb;
    }
    return lb;
}

/* ---- two pairs at once ------------------------------------------------------------------ */

/* Two lanes of doubles (GCC and clang vector extensions: SSE2 on x86-64, NEON on arm64, plain
 * code elsewhere). Each lane does bv_lower_bound's operations in its order, and -ffp-contract=off
 * keeps them unfused, so a lane's bound is the scalar one to the bit. */
typedef double v2 __attribute__((vector_size(16)));
typedef long long m2 __attribute__((vector_size(16))); /* a lane's comparison: all ones or 0 */

static inline v2 v2_sel(m2 m, v2 a, v2 b) /* m ? a : b, per lane */
{
    return (v2)(((m2)a & m) | ((m2)b & ~m));
}

static inline v2 v2_abs(v2 x)
{
    return (v2)((m2)x & (m2){INT64_MAX, INT64_MAX});
}

static inline v2 v2_sqrt(v2 x)
{
    return (v2){sqrt(x[0]), sqrt(x[1])};
}

static inline v2 v2_pos(v2 x) /* x > 0 ? x : 0 */
{
    return v2_sel(x > 0.0, x, (v2){0.0, 0.0});
}

/* A box's frame, lane k from node n[k] (rows: its axes) or from a placed box p[k]. */
typedef struct v2_frame {
    v2 m[3][3], h[3];
} v2_frame;

static v2_frame frame_of_nodes(const bvh_node *const n[2])
{
    v2_frame f;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            f.m[i][j] = (v2){n[0]->axes.m[i][j], n[1]->axes.m[i][j]};
        }
    }
    f.h[0] = (v2){n[0]->half.x, n[1]->half.x};
    f.h[1] = (v2){n[0]->half.y, n[1]->half.y};
    f.h[2] = (v2){n[0]->half.z, n[1]->half.z};
    return f;
}

static v2_frame frame_of_placed(cq_placed *const p[2])
{
    v2_frame f;
    for (int i = 0; i < 3; i++) {
        f.m[i][0] = (v2){p[0]->axes[i].x, p[1]->axes[i].x};
        f.m[i][1] = (v2){p[0]->axes[i].y, p[1]->axes[i].y};
        f.m[i][2] = (v2){p[0]->axes[i].z, p[1]->axes[i].z};
    }
    f.h[0] = (v2){p[0]->n->half.x, p[1]->n->half.x};
    f.h[1] = (v2){p[0]->n->half.y, p[1]->n->half.y};
    f.h[2] = (v2){p[0]->n->half.z, p[1]->n->half.z};
    return f;
}

/* sum_j h[j] |C_ij| (row i of C) or sum_i h[i] |C_ij| (column j): a box's reach along the
 * other box's axis, as bv_lower_bound adds it */
#define V2_ROW(h, a, i) ((h)[0] * (a)[i][0] + (h)[1] * (a)[i][1] + (h)[2] * (a)[i][2])
#define V2_COL(h, a, j) ((h)[0] * (a)[0][j] + (h)[1] * (a)[1][j] + (h)[2] * (a)[2][j])

/* The face gaps in quadrature and the nearest-point axis (bv_lower_bound's last stage) on top
 * of lb, per lane. */
static v2 v2_face_bound(const v2_frame *A, const v2_frame *B, const v2 t[3], const v2 u[3],
                        v2 ra, v2 rb, v2 lb)
{
    v2 c[3][3], a[3][3];
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            c[i][j] = A->m[i][0] * B->m[j][0] + A->m[i][1] * B->m[j][1] + A->m[i][2] * B->m[j][2];
            a[i][j] = v2_abs(c[i][j]) + AXIS_EPS;
        }
    }
    v2 g0 = v2_pos(v2_abs(t[0]) - A->h[0] - V2_ROW(B->h, a, 0));
    v2 g1 = v2_pos(v2_abs(t[1]) - A->h[1] - V2_ROW(B->h, a, 1));
    v2 g2 = v2_pos(v2_abs(t[2]) - A->h[2] - V2_ROW(B->h, a, 2));
    v2 gg = g0 * g0 + g1 * g1 + g2 * g2;
    v2 h0 = v2_pos(v2_abs(u[0]) - B->h[0] - V2_COL(A->h, a, 0));
    v2 h1 = v2_pos(v2_abs(u[1]) - B->h[1] - V2_COL(A->h, a, 1));
    v2 h2 = v2_pos(v2_abs(u[2]) - B->h[2] - V2_COL(A->h, a, 2));
    v2 hh = h0 * h0 + h1 * h1 + h2 * h2;
    gg = v2_sel(rb > ra, v2_sel(gg > hh, gg, hh), gg);
    lb = v2_sel((lb < 0.0) | (gg > lb * lb), v2_sqrt(gg), lb);
    v2 e[3];
    for (int i = 0; i < 3; i++) {
        e[i] = t[i] - v2_sel(t[i] > A->h[i], A->h[i], v2_sel(t[i] < -A->h[i], -A->h[i], t[i]));
    }
    v2 ee = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
    v2 ea = A->h[0] * v2_abs(e[0]) + A->h[1] * v2_abs(e[1]) + A->h[2] * v2_abs(e[2]);
    v2 eb = B->h[0] * v2_abs(e[0] * c[0][0] + e[1] * c[1][0] + e[2] * c[2][0]) +
            B->h[1] * v2_abs(e[0] * c[0][1] + e[1] * c[1][1] + e[2] * c[2][1]) +
            B->h[2] * v2_abs(e[0] * c[0][2] + e[1] * c[1][2] + e[2] * c[2][2]);
    v2 g = (e[0] * t[0] + e[1] * t[1] + e[2] * t[2] - (ea + eb) * (1.0 + 1e-12)) / v2_sqrt(ee);
    return v2_sel(ee > 0.0, v2_sel(g > lb, g, lb), lb);
}

/* bv_lower_bound of na[k] and pb[k] for k = 0, 1 in the two lanes, for the modes without edge
 * axes (DISTANCE, WITHIN). Every stage is computed in both lanes and each lane's result is
 * chosen as bv_lower_bound's early returns choose it: the same bounds and splits to the bit,
 * without the branches that go one way for one pair and the other for the next. */
static void bv_lower_bound2(cq_query *q, const bvh_node *const na[2], cq_placed *const pb[2],
                            double lb_out[2], bool split_out[2])
{
    q->bv_tests += 2;
    for (int k = 0; k < 2; k++) {
        if (!pb[k]->placed_axes) {
            place_axes(q, pb[k]);
        }
    }
    const v2 ra = {na[0]->radius, na[1]->radius}, rb = {pb[0]->n->radius, pb[1]->n->radius};
    const v2 dx = {pb[0]->centre.x - na[0]->centre.x, pb[1]->centre.x - na[1]->centre.x};
    const v2 dy = {pb[0]->centre.y - na[0]->centre.y, pb[1]->centre.y - na[1]->centre.y};
    const v2 dz = {pb[0]->centre.z - na[0]->centre.z, pb[1]->centre.z - na[1]->centre.z};
    const double cut = q->cut;
    const v2 rs = ra + rb, dd = dx * dx + dy * dy + dz * dz, reach = cut + rs;
    const m2 far = dd >= reach * reach, split_r = ra >= rb;
    const v2 dn = v2_sqrt(dd), lb1 = dn - rs;
    const v2 lb0 = q->true_bounds ? lb1 : (v2){cut, cut};
    const m2 prune1 = far | (lb1 >= cut);
    const v2_frame A = frame_of_nodes(na), B = frame_of_placed(pb);
    v2 t[3], u[3];
    for (int i = 0; i < 3; i++) {
        t[i] = A.m[i][0] * dx + A.m[i][1] * dy + A.m[i][2] * dz;
        u[i] = B.m[i][0] * dx + B.m[i][1] * dy + B.m[i][2] * dz;
    }
    const v2 ea = A.h[0] * v2_abs(t[0]) + A.h[1] * v2_abs(t[1]) + A.h[2] * v2_abs(t[2]);
    const v2 eb = B.h[0] * v2_abs(u[0]) + B.h[1] * v2_abs(u[1]) + B.h[2] * v2_abs(u[2]);
    const m2 apart = dn > 0.0;
    const v2 g = dn - (ea + eb) * (1.0 + 1e-12) / dn;
    const v2 lb2 = v2_sel(apart & (g > lb1), g, lb1);
    const m2 split2 = (m2)v2_sel(apart, (v2)(SPLIT_BIAS * ea >= eb), (v2)split_r);
    const m2 prune2 = lb2 >= cut;
    const v2 lb3 = v2_face_bound(&A, &B, t, u, ra, rb, lb2);
    const v2 lb = v2_sel(far, lb0, v2_sel(prune1, lb1, v2_sel(prune2, lb2, lb3)));
    const m2 split = (m2)v2_sel(prune1, (v2)split_r, (v2)split2);
    for (int k = 0; k < 2; k++) {
        lb_out[k] = lb[k];
        split_out[k] = split[k] != 0;
    }
}

/* A leaf's triangles against the other node's box: the least of their gaps (jt_tri_box_gap; A's
 * leaf against B's placed box, or B's leaf, placed in A's frame, against A's box). */
static double leaf_gap_a(const cq_query *q, const bvh_node *na, const cq_placed *pb)
{
    double g = INFINITY;
    for (int i = na->first; i < na->first + na->count; i++) {
        g = fmin(g, jt_tri_box_gap(q->ta->tri[i].v, pb->centre, pb->axes, pb->n->half));
    }
    return g;
}

static double leaf_gap_b(const cq_query *q, const bvh_node *na, const cq_placed *pb)
{
    const jt_vec3 ax[3] = {{na->axes.m[0][0], na->axes.m[0][1], na->axes.m[0][2]},
                           {na->axes.m[1][0], na->axes.m[1][1], na->axes.m[1][2]},
                           {na->axes.m[2][0], na->axes.m[2][1], na->axes.m[2][2]}};
    double g = INFINITY;
    for (int j = pb->n->first; j < pb->n->first + pb->n->count; j++) {
        jt_vec3 t[3];
        jt_tri_transform(q->r, q->t, q->tb->tri[j].v, t);
        g = fmin(g, jt_tri_box_gap(t, na->centre, ax, na->half));
    }
    return g;
}

/* Node a of A and B's placed box as a pair, with its lower bound: the boxes' (bv_lower_bound),
 * then, when that does not prune and one node is a leaf LEAF_RATIO times the other's size, the
 * leaf's triangles against the other box. The box of a few large triangles is much larger than
 * they are (twice a triangle's area; about two faces of a box mesh at an angle, their hull: 0.1
 * m short at 2 m under the example's 12-triangle pylon, and every store node within 0.1 m of
 * the answer opened). Leaves of a fine mesh are not (their triangles fill their flat boxes),
 * and two leaves go to the triangle tests, which have their own cheap bounds. */
/* The pair of node a and B's placed box with its boxes' bound lb: tightened by a leaf's
 * triangles where one node is a leaf much larger than the other (see cq_pair_bound). */
static cq_pair pair_of(cq_query *q, int a, cq_placed *pb, double lb, bool split_a)
{
    const bvh_node *na = &q->ta->nodes[a], *nb = pb->n;
    cq_pair p = {a, (unsigned)pb->b, split_a, lb};
    if (cq_prunes(q, p.lb) || (na->child < 0) == (nb->child < 0)) {
        return p;
    }
    if (na->child < 0 && na->radius >= LEAF_RATIO * nb->radius) {
        if (!pb->placed_axes) {
            place_axes(q, pb);
        }
        p.lb = fmax(p.lb, leaf_gap_a(q, na, pb));
    } else if (nb->child < 0 && nb->radius >= LEAF_RATIO * na->radius) {
        p.lb = fmax(p.lb, leaf_gap_b(q, na, pb));
    }
    return p;
}

cq_pair cq_pair_bound(cq_query *q, int a, cq_placed *pb)
{
    bool split_a;
    double lb = bv_lower_bound(q, &q->ta->nodes[a], pb, &split_a);
    return pair_of(q, a, pb, lb, split_a);
}

void cq_pair_bound2(cq_query *q, int a0, cq_placed *pb0, int a1, cq_placed *pb1, cq_pair *c0,
                    cq_pair *c1)
{
    if (q->mode == JT_QUERY_COLLIDE) { /* the edge axes: one pair at a time */
        *c0 = cq_pair_bound(q, a0, pb0);
        *c1 = cq_pair_bound(q, a1, pb1);
        return;
    }
    const bvh_node *na[2] = {&q->ta->nodes[a0], &q->ta->nodes[a1]};
    cq_placed *pb[2] = {pb0, pb1};
    double lb[2];
    bool split[2];
    bv_lower_bound2(q, na, pb, lb, split);
    *c0 = pair_of(q, a0, pb0, lb[0], split[0]);
    *c1 = pair_of(q, a1, pb1, lb[1], split[1]);
}

/* Heap order: the lower bound, then the nodes (a total order: the walk is deterministic). */
static bool less(double lb, int a, int b, const cq_pair *p)
{
    if (lb != p->lb) {
        return lb < p->lb;
    }
    return a != p->a ? a < p->a : b < p->b;
}

static bool push(cq_query *q, cq_pair in)
{
    if (q->sp == q->cap) {
        int cap = 2 * q->cap;
        cq_pair *s = q->cap == STACK_LOCAL ? malloc((size_t)cap * sizeof *s)
                                        : realloc(q->stack, (size_t)cap * sizeof *s);
        if (s == NULL) {
            return false;
        }
        if (q->cap == STACK_LOCAL) {
            memcpy(s, q->stack, (size_t)q->sp * sizeof *s);
        }
        q->stack = s;
        q->cap = cap;
    }
    cq_pair *h = q->stack;
    int i = q->sp++;
    if (q->mode != JT_QUERY_DISTANCE) { /* a stack: depth first, any pair within ends it */
        h[i] = in;
        return true;
    }
    /* a min-heap on the lower bound: best first, so only pairs that could beat the final
     * distance are ever opened (depth first commits to a branch on bounds that are loose
     * near the roots) */
    while (i > 0 && less(in.lb, in.a, in.b, &h[(i - 1) / 2])) {
        h[i] = h[(i - 1) / 2];
        i = (i - 1) / 2;
    }
    h[i] = in;
    return true;
}

/* Puts `in` at the root of the n-entry heap h and sifts it down to its place. */
static void sift_down(cq_pair *h, int n, cq_pair in)
{
    int i = 0;
    for (;;) {
        int c = 2 * i + 1;
        if (c >= n) {
            break;
        }
        if (c + 1 < n && less(h[c + 1].lb, h[c + 1].a, h[c + 1].b, &h[c])) {
            c++;
        }
        if (!less(h[c].lb, h[c].a, h[c].b, &in)) {
            break;
        }
        h[i] = h[c];
        i = c;
    }
    h[i] = in;
}

static cq_pair pop(cq_query *q)
{
    cq_pair *h = q->stack;
    cq_pair top = h[0];
    if (q->mode != JT_QUERY_DISTANCE) {
        return h[--q->sp];
    }
    q->sp--;
    sift_down(h, q->sp, h[q->sp]);
    return top;
}

/* DISTANCE: pushes `in` and pops the least pair in one sift down (the top is less than in). */
static cq_pair push_pop(cq_query *q, cq_pair in)
{
    cq_pair top = q->stack[0];
    sift_down(q->stack, q->sp, in);
    return top;
}

double cq_triangle_pair(cq_query *q, int sa, int sb)
{
    jt_vec3 b_in_a[3];
    jt_tri_transform(q->r, q->t, q->tb->tri[sb].v, b_in_a);
    const jt_vec3 *ta = q->ta->tri[sa].v;
    q->tri_tests++;
    jt_tri_dist r;
    if (q->mode == JT_QUERY_COLLIDE) {
        jt_vec3 p;
        if (!jt_tri_tri_intersect(ta, b_in_a, &p)) {
            return 0.0; /* apart, by how much not asked */
        }
        r = (jt_tri_dist){0.0, p, p, jt_vec3_make(0, 0, 0), true};
    } else if (jt_tri_tri_within(ta, b_in_a, q->bound, &r) == JT_TRI_SEPARATED) {
        return q->bound;
    }
    q->best = r;
    q->best_a = sa;
    q->best_b = sb;
    q->bound = r.dist;
    q->cut = r.dist - fmax(q->tol_abs, q->tol_rel * r.dist);
    q->done = r.intersecting || q->mode != JT_QUERY_DISTANCE;
    return r.dist;
}

double cq_leaf_pair(cq_query *q, const bvh_node *na, const bvh_node *nb)
{
    double lb = INFINITY;
    for (int i = na->first; i < na->first + na->count && !q->done; i++) {
        for (int j = nb->first; j < nb->first + nb->count && !q->done; j++) {
            lb = fmin(lb, cq_triangle_pair(q, i, j));
        }
    }
    return q->done ? 0.0 : lb; /* done: pairs left untested */
}

/* Tests the child pairs (a0, b0) and (a1, b1) and pushes the survivors, the nearer on top. */
static bool descend(cq_query *q, int a0, int b0, int a1, int b1)
{
    cq_placed p0 = cq_place(q, b0), p1 = p0;
    if (b1 != b0) {
        p1 = cq_place(q, b1);
    }
    cq_pair c0, c1;
    cq_pair_bound2(q, a0, &p0, a1, b1 != b0 ? &p1 : &p0, &c0, &c1);
    if (c0.lb < c1.lb) {
        cq_pair t = c0;
        c0 = c1, c1 = t;
    }
    return (cq_prunes(q, c0.lb) || push(q, c0)) && (cq_prunes(q, c1.lb) || push(q, c1));
}

/* The child pairs of pair p: a leaf is never split, else as the pair's bound chose. */
void cq_children(const cq_query *q, const cq_pair *p, int *a0, int *b0, int *a1, int *b1)
{
    const bvh_node *na = &q->ta->nodes[p->a], *nb = &q->tb->nodes[p->b];
    if (na->child >= 0 && (nb->child < 0 || p->split_a)) {
        *a0 = na->child, *a1 = na->child + 1, *b0 = *b1 = p->b;
    } else {
        *a0 = *a1 = p->a, *b0 = nb->child, *b1 = nb->child + 1;
    }
}

/* DISTANCE: best first from the heap, but each popped pair is followed down its nearer child
 * pair at once (the farther one goes to the heap): half the heap operations, and the first
 * leaf pair, which sets the bound, is reached after one descent. */
static bool walk_distance(cq_query *q)
{
    if (q->sp == 0) {
        return true;
    }
    cq_pair p = pop(q);
    cq_placed pb = {{0, 0, 0}, {{0, 0, 0}}, NULL, -1, false}; /* p's B box, kept while p's B node is */
    while (!cq_prunes(q, p.lb)) { /* best first: once p prunes, every pair left does */
        const bvh_node *na = &q->ta->nodes[p.a], *nb = &q->tb->nodes[p.b];
        if (na->child < 0 && nb->child < 0) {
            cq_leaf_pair(q, na, nb);
            if (q->done || q->sp == 0) {
                break;
            }
            p = pop(q);
            continue;
        }
        int a0, b0, a1, b1;
        cq_children(q, &p, &a0, &b0, &a1, &b1);
        cq_pair c0, c1;
        cq_placed p1;
        if (b0 == b1) { /* A split: B's placed box serves both */
            if (pb.n != nb) {
                pb = cq_place(q, (int)p.b);
            }
            cq_pair_bound2(q, a0, &pb, a1, &pb, &c0, &c1);
            p1 = pb;
        } else {
            pb = cq_place(q, b0);
            p1 = cq_place(q, b1);
            cq_pair_bound2(q, a0, &pb, a1, &p1, &c0, &c1);
        }
        if (c1.lb < c0.lb) {
            cq_pair ct = c0;
            c0 = c1, c1 = ct;
            cq_placed pt = pb;
            pb = p1;
            p1 = pt;
        }
        if (cq_prunes(q, c0.lb)) { /* both */
            if (q->sp == 0) {
                break;
            }
            p = pop(q);
            continue;
        }
        if (!cq_prunes(q, c1.lb) && !push(q, c1)) {
            return false;
        }
        p = c0;
        if (q->sp > 0 && less(q->stack[0].lb, q->stack[0].a, q->stack[0].b, &p)) {
            p = push_pop(q, p); /* a pair in the heap is nearer: strictly best first */
        }
    }
    return true;
}

static bool walk(cq_query *q)
{
    if (q->mode == JT_QUERY_DISTANCE) {
        return walk_distance(q);
    }
    while (q->sp > 0 && !q->done) {
        cq_pair p = pop(q);
        if (cq_prunes(q, p.lb)) {
            continue;
        }
        const bvh_node *na = &q->ta->nodes[p.a], *nb = &q->tb->nodes[p.b];
        if (na->child < 0 && nb->child < 0) {
            cq_leaf_pair(q, na, nb);
            continue;
        }
        int a0, b0, a1, b1;
        cq_children(q, &p, &a0, &b0, &a1, &b1);
        if (!descend(q, a0, b0, a1, b1)) {
            return false;
        }
    }
    return true;
}

static int cmp_lb_desc(const void *x, const void *y)
{
    const cq_pair *a = x, *b = y;
    if (a->lb != b->lb) {
        return a->lb > b->lb ? -1 : 1;
    }
    return a->a != b->a ? (a->a > b->a) - (a->a < b->a) : (a->b > b->b) - (a->b < b->b);
}

/* Pushes the root pairs of the parts not skipped, the nearest last (on top). */
static bool push_roots(cq_query *q, const jt_clear_opts *o)
{
    int first = q->sp;
    for (int pa = 0; pa < q->ta->n_parts; pa++) {
        for (int pb = 0; pb < q->tb->n_parts; pb++) {
            int ra = q->ta->root[pa], rb = q->tb->root[pb];
            if (ra < 0 || rb < 0 || (o->skip_a != NULL && o->skip_a[pa]) ||
                (o->skip_b != NULL && o->skip_b[pb])) {
                continue;
            }
            cq_placed pr = cq_place(q, rb);
            cq_pair p = cq_pair_bound(q, ra, &pr);
            if (!cq_prunes(q, p.lb) && !push(q, p)) {
                return false;
            }
        }
    }
    if (q->mode != JT_QUERY_DISTANCE) {
        qsort(q->stack + first, (size_t)(q->sp - first), sizeof *q->stack, cmp_lb_desc);
    }
    return true;
}

/* ---- containment: ray parity ---------------------------------------------------------------- */

typedef enum ray_hit { RAY_MISS, RAY_HIT, RAY_AMBIGUOUS } ray_hit;

/* Does the ray o + s d (s > 0) cross triangle t? AMBIGUOUS when it grazes an edge or a vertex,
 * runs in the triangle's plane, or starts on it: parity cannot be trusted, try another ray. */
static ray_hit ray_triangle(jt_vec3 o, jt_vec3 d, const jt_vec3 t[3])
{
    const double eps = 1e-9;
    jt_vec3 e1 = jt_vec3_sub(t[1], t[0]), e2 = jt_vec3_sub(t[2], t[0]);
    jt_vec3 pv = jt_vec3_cross(d, e2);
    double det = jt_vec3_dot(e1, pv);
    double size = jt_vec3_norm(e1) * jt_vec3_norm(e2);
    if (fabs(det) <= 1e-9 * size) {
        return RAY_AMBIGUOUS; /* nearly in the plane: only reached when the ray meets its box */
    }
    jt_vec3 s = jt_vec3_sub(o, t[0]);
    double u = jt_vec3_dot(s, pv) / det;
    jt_vec3 qv = jt_vec3_cross(s, e1);
    double v = jt_vec3_dot(d, qv) / det, w = 1.0 - u - v;
    double dist = jt_vec3_dot(e2, qv) / det;
    double len = sqrt(size);
    if (u < -eps || v < -eps || w < -eps || dist < -eps * len) {
        return RAY_MISS;
    }
    if (u <= eps || v <= eps || w <= eps || dist <= eps * len) {
        return RAY_AMBIGUOUS;
    }
    return RAY_HIT;
}

/* Does the ray meet the box (slabs in the box's axes)? */
static bool ray_box(jt_vec3 o, jt_vec3 d, const bvh_node *n)
{
    jt_vec3 lo = jt_mat3_apply(n->axes, jt_vec3_sub(o, n->centre));
    jt_vec3 ld = jt_mat3_apply(n->axes, d);
    double o3[3] = {lo.x, lo.y, lo.z}, d3[3] = {ld.x, ld.y, ld.z};
    double h[3] = {n->half.x, n->half.y, n->half.z}, s0 = 0.0, s1 = INFINITY;
    for (int k = 0; k < 3; k++) {
        double pad = 1e-9 * (h[k] + fabs(o3[k])); /* conservative: a grazed box is entered */
        if (fabs(d3[k]) < 1e-300) {
            if (fabs(o3[k]) > h[k] + pad) {
                return false;
            }
            continue;
        }
        double a = (-h[k] - pad - o3[k]) / d3[k], b = (h[k] + pad - o3[k]) / d3[k];
        s0 = fmax(s0, fmin(a, b));
        s1 = fmin(s1, fmax(a, b));
        if (s0 > s1) {
            return false;
        }
    }
    return true;
}

/* Crossings of the ray with the tree under root; -1 when a crossing is ambiguous. */
static int ray_crossings(const bvh *t, int root, jt_vec3 o, jt_vec3 d)
{
    int stack_local[STACK_LOCAL], *stack = stack_local, sp = 0, crossings = 0;
    stack[sp++] = root;
    while (sp > 0) {
        const bvh_node *n = &t->nodes[stack[--sp]];
        if (!ray_box(o, d, n)) {
            continue;
        }
        if (n->child >= 0) {
            if (sp + 2 > STACK_LOCAL) {
                return -1; /* deeper than any tree the builder makes */
            }
            stack[sp++] = n->child;
            stack[sp++] = n->child + 1;
            continue;
        }
        for (int i = n->first; i < n->first + n->count; i++) {
            ray_hit h = ray_triangle(o, d, t->tri[i].v);
            if (h == RAY_AMBIGUOUS) {
                return -1;
            }
            crossings += h == RAY_HIT;
        }
    }
    return crossings;
}

static bool point_inside(const jt_mesh *m, int part, jt_vec3 p)
{
    /* directions with no simple relation to a CAD model's axes or facets */
    static const double dirs[][3] = {{0.5773, 0.6331, 0.5160}, {-0.4409, 0.7712, -0.4594},
                                     {0.8105, -0.3119, 0.4958}, {-0.2671, -0.5383, 0.7992},
                                     {0.6983, 0.1517, -0.6995}, {-0.9017, 0.2743, 0.3343},
                                     {0.1213, -0.9402, -0.3183}, {0.3907, 0.4451, -0.8057}};
    const jt_mesh_part *mp = &m->parts[part];
    /* a thin shell (open, or flat) has no inside: a point near a shadow plane or a rotor disc
     * drawn as one polygon is never in it, whatever the rays' parity says */
    if (mp->thin_shell || m->tree.root[part] < 0 || p.x < mp->bbox_min.x ||
        p.y < mp->bbox_min.y || p.z < mp->bbox_min.z || p.x > mp->bbox_max.x ||
        p.y > mp->bbox_max.y || p.z > mp->bbox_max.z) {
        return false;
    }
    for (size_t k = 0; k < sizeof dirs / sizeof dirs[0]; k++) {
        jt_vec3 d = jt_vec3_normalize(jt_vec3_make(dirs[k][0], dirs[k][1], dirs[k][2]));
        int n = ray_crossings(&m->tree, m->tree.root[part], p, d);
        if (n >= 0) {
            return n % 2 == 1;
        }
    }
    return false; /* every ray grazed: p is on the surface, where the surface tests decide */
}

bool jt_mesh_point_inside(const jt_mesh *a, int part, jt_vec3 p)
{
    if (a == NULL || part < 0 || part >= a->n_parts || !isfinite(p.x) || !isfinite(p.y) ||
        !isfinite(p.z)) {
        return false;
    }
    return point_inside(a, part, p);
}

/* A vertex of a part: the first of its tree's first leaf. */
static jt_vec3 part_vertex(const bvh *t, int part)
{
    return t->tri[t->nodes[t->root[part]].first].v[0];
}

static bool skipped(const bool *skip, int part)
{
    return skip != NULL && skip[part];
}

/* Is a part of `inner` (placed in outer's frame by r, t) inside a closed part of `outer`? */
static bool contained_in(const jt_mesh *outer, const bool *skip_outer, const jt_mesh *inner,
                         const bool *skip_inner, jt_mat3 r, jt_vec3 t, int *part_outer,
                         jt_vec3 *point)
{
    for (int pi = 0; pi < inner->n_parts; pi++) {
        if (skipped(skip_inner, pi) || inner->tree.root[pi] < 0) {
            continue;
        }
        jt_vec3 p = jt_vec3_add(jt_mat3_apply(r, part_vertex(&inner->tree, pi)), t);
        for (int po = 0; po < outer->n_parts; po++) {
            if (!skipped(skip_outer, po) && point_inside(outer, po, p)) {
                *part_outer = po;
                *point = p;
                return true;
            }
        }
    }
    return false;
}

/* ---- the query ---------------------------------------------------------------------------- */

jt_pose jt_pose_make(jt_vec3 pos, jt_quat q)
{
    return (jt_pose){jt_quat_to_mat3(jt_quat_normalize(q)), pos};
}

jt_clear_opts jt_clear_opts_default(void)
{
    return (jt_clear_opts){.mode = JT_QUERY_DISTANCE, .seed_tri_a = -1, .seed_tri_b = -1};
}

jt_status cq_check_query(const jt_mesh *a, const jt_mesh *b, const jt_pose *pose,
                             const jt_clear_opts *o, jt_error *err)
{
    if (a == NULL || b == NULL || pose == NULL) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "", "expected two meshes and a pose");
    }
    if (!isfinite(pose->pos.x) || !isfinite(pose->pos.y) || !isfinite(pose->pos.z) ||
        !jt_mat3_is_rotation(pose->rot, 1e-6)) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "pose", "expected a finite translation and a "
                       "proper rotation (R R^T = I, det R = 1 to 1e-6)");
    }
    if (o->mode == JT_QUERY_WITHIN && !(o->margin > 0.0 && isfinite(o->margin))) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "margin", "expected a finite margin > 0 m, got "
                       "%g", o->margin);
    }
    if (!(o->tolerance >= 0.0 && isfinite(o->tolerance)) ||
        !(o->rel_tolerance >= 0.0 && o->rel_tolerance < 1.0)) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "tolerance", "expected a finite tolerance >= 0 "
                       "m and a relative one in [0, 1), got %g and %g", o->tolerance,
                       o->rel_tolerance);
    }
    if ((o->seed_tri_a >= 0) != (o->seed_tri_b >= 0) || o->seed_tri_a >= a->n_triangles ||
        o->seed_tri_b >= b->n_triangles) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "seed", "seed triangles %d, %d: expected both "
                       "-1 or both below %d and %d", o->seed_tri_a, o->seed_tri_b,
                       a->n_triangles, b->n_triangles);
    }
    return JT_OK;
}

/* Starts the walk from the seed pair's distance at this pose (when its parts take part). */
static void apply_seed(cq_query *q, const jt_mesh *a, const jt_mesh *b, const jt_clear_opts *o)
{
    int ta = o->seed_tri_a, tb = o->seed_tri_b;
    if (ta < 0 || q->mode != JT_QUERY_DISTANCE || skipped(o->skip_a, a->tri_part[ta]) ||
        skipped(o->skip_b, b->tri_part[tb])) {
        return;
    }
    cq_triangle_pair(q, a->tree.tri_slot[ta], b->tree.tri_slot[tb]);
}

static void fill_result(const cq_query *q, const jt_mesh *a, const jt_mesh *b, jt_clear_result *out)
{
    const double nan = NAN;
    *out = (jt_clear_result){.distance = INFINITY, .point_a = {nan, nan, nan},
                             .point_b = {nan, nan, nan}, .tri_a = -1, .tri_b = -1,
                             .part_a = -1, .part_b = -1, .bv_tests = q->bv_tests,
                             .tri_tests = q->tri_tests};
    if (q->best_a < 0) {
        return;
    }
    out->distance = q->best.intersecting ? 0.0 : q->best.dist;
    out->colliding = q->best.intersecting;
    out->within = q->mode == JT_QUERY_WITHIN;
    out->point_a = q->best.p_a;
    out->point_b = q->best.p_b;
    out->normal = q->best.normal;
    out->tri_a = q->ta->tri_index[q->best_a];
    out->tri_b = q->tb->tri_index[q->best_b];
    out->part_a = a->tri_part[out->tri_a];
    out->part_b = b->tri_part[out->tri_b];
}

/* After a walk that found no touching pair: is one body inside the other? */
static void containment(const jt_mesh *a, const jt_mesh *b, const jt_pose *pose,
                        const jt_clear_opts *o, jt_clear_result *out)
{
    int part = -1;
    jt_vec3 p;
    jt_mat3 rt = jt_mat3_transpose(pose->rot);
    jt_vec3 t_b = jt_vec3_scale(jt_mat3_apply(rt, pose->pos), -1.0); /* A's frame to B's */
    bool b_in_a = contained_in(a, o->skip_a, b, o->skip_b, pose->rot, pose->pos, &part, &p);
    bool a_in_b = !b_in_a && contained_in(b, o->skip_b, a, o->skip_a, rt, t_b, &part, &p);
    if (!b_in_a && !a_in_b) {
        return;
    }
    if (a_in_b) {
        p = jt_vec3_add(jt_mat3_apply(pose->rot, p), pose->pos); /* back to A's frame */
    }
    long bv = out->bv_tests, tri = out->tri_tests;
    *out = (jt_clear_result){.colliding = true, .contained = true, .within = true,
                             .distance = 0.0, .point_a = p, .point_b = p, .tri_a = -1,
                             .tri_b = -1, .part_a = b_in_a ? part : -1,
                             .part_b = a_in_b ? part : -1, .bv_tests = bv, .tri_tests = tri};
}

void cq_finish(const cq_query *q, const jt_mesh *a, const jt_mesh *b, const jt_pose *b_in_a,
               const jt_clear_opts *o, jt_clear_result *out)
{
    fill_result(q, a, b, out);
    if (!out->colliding && !o->no_containment) {
        containment(a, b, b_in_a, o, out);
    }
}

jt_status jt_clear_query(const jt_mesh *a, const jt_mesh *b, const jt_pose *b_in_a,
                         const jt_clear_opts *opts, jt_clear_result *out, jt_error *err)
{
    jt_clear_opts def = jt_clear_opts_default();
    const jt_clear_opts *o = opts != NULL ? opts : &def;
    jt_status st = cq_check_query(a, b, b_in_a, o, err);
    if (st != JT_OK) {
        return st;
    }
    cq_pair local[STACK_LOCAL];
    cq_query q = {.ta = &a->tree, .tb = &b->tree, .r = b_in_a->rot, .t = b_in_a->pos,
               .mode = o->mode, .best_a = -1, .best_b = -1, .stack = local, .cap = STACK_LOCAL};
    q.bound = o->mode == JT_QUERY_WITHIN ? o->margin : (o->mode == JT_QUERY_COLLIDE ? 0.0
                                                                                    : INFINITY);
    q.cut = q.bound;
    if (o->mode == JT_QUERY_DISTANCE) {
        q.tol_abs = o->tolerance;
        q.tol_rel = o->rel_tolerance;
    }
    apply_seed(&q, a, b, o);
    bool ok = q.done || (push_roots(&q, o) && walk(&q));
    if (q.stack != local) {
        free(q.stack);
    }
    if (!ok) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for the query's cq_pair stack");
    }
    cq_finish(&q, a, b, b_in_a, o, out);
    return JT_OK;
}
