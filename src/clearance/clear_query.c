/* Mesh-mesh queries: exact distance, "within margin" and collision, with a containment test.
 *
 * Design. The pairs of A's and B's trees are walked depth first (a bounding-volume test tree),
 * the nearer child pair first, against a bound: the best distance so far (DISTANCE), the margin
 * (WITHIN) or zero (COLLIDE). A pair of boxes is dropped as soon as a lower bound of the
 * distance between them reaches the bound: first the two spheres (no rotation needed), then the
 * boxes' separating axes, each of which gives the gap along it, a lower bound of the distance;
 * the test stops at the first axis that clears the bound. Leaf pairs go to the exact triangle
 * primitives (tri_dist.h), whose own cheap bounds drop most far pairs. With a seed pair (the
 * previous answer along a trajectory) the bound is tight from the first test and the walk only
 * visits the pairs that could beat it. The distance is exact because pruning only ever drops
 * pairs proven no closer than a pair already found. Containment (no touching triangles, one
 * body inside a closed part of the other) is decided by ray parity from one vertex per part. */
#include "jettison/clearance.h"

#include "clearance/mesh_internal.h"
#include "clearance/tri_dist.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#define NO_EDGE 1

/* |C_ij| is padded by this against the rounding of the box axes' products */
#define AXIS_EPS 1e-12
/* the stack lives on the C stack up to this many pairs */
#define STACK_LOCAL 256

typedef struct pair {
    int a, b;  /* nodes */
    double lb; /* lower bound of their distance, m */
} pair;

typedef struct query {
    const bvh *ta, *tb;
    jt_mat3 r; /* B's frame to A's */
    jt_vec3 t;
    jt_query_mode mode;
    double bound;   /* prune pairs no closer than this (COLLIDE: farther than 0) */
    jt_tri_dist best;
    int best_a, best_b; /* slots in ta->tri, tb->tri; -1 none */
    bool done;      /* the answer is known: stop */
    long bv_tests, tri_tests;
    pair *stack;
    int sp, cap;
} query;

/* fmax is a library call without -ffinite-math-only; bounds here are never NaN */
static double max2(double a, double b)
{
    return a > b ? a : b;
}

static bool prunes(const query *q, double lb)
{
    return q->mode == JT_QUERY_COLLIDE ? lb > 0.0 : lb >= q->bound;
}

/* B's box placed in A's frame (what every test of that box against A's boxes needs). */
typedef struct placed {
    jt_vec3 centre;  /* in A's frame */
    jt_vec3 axes[3]; /* B's unit axes in A's frame */
    const bvh_node *n;
} placed;

static placed place(const query *q, const bvh_node *nb)
{
    placed p = {jt_vec3_add(jt_mat3_apply(q->r, nb->centre), q->t), {{0, 0, 0}}, nb};
    for (int j = 0; j < 3; j++) {
        p.axes[j] = jt_mat3_apply(q->r, jt_vec3_make(nb->axes.m[j][0], nb->axes.m[j][1],
                                                     nb->axes.m[j][2]));
    }
    return p;
}

/* Lower bound of the distance of A's box na and B's box pb, exact enough to prune: it stops at
 * the first bound that prunes. */
static double bv_lower_bound(query *q, const bvh_node *na, const placed *pb)
{
    q->bv_tests++;
    const bvh_node *nb = pb->n;
    jt_vec3 d = jt_vec3_sub(pb->centre, na->centre);
    double lb = jt_vec3_norm(d) - na->radius - nb->radius;
    if (prunes(q, lb)) {
        return lb;
    }
    double ta[3], ha[3] = {na->half.x, na->half.y, na->half.z};
    double hb[3] = {nb->half.x, nb->half.y, nb->half.z};
    double c[3][3], ac[3][3];
    const jt_vec3 *bw = pb->axes;
    for (int i = 0; i < 3; i++) {
        jt_vec3 ai = {na->axes.m[i][0], na->axes.m[i][1], na->axes.m[i][2]};
        ta[i] = jt_vec3_dot(ai, d);
        for (int j = 0; j < 3; j++) {
            c[i][j] = jt_vec3_dot(ai, bw[j]);
            ac[i][j] = fabs(c[i][j]) + AXIS_EPS;
        }
    }
    /* B lies in the box along A's axes of half-sides sum_j hb_j |C_ij| about its centre: the
     * distance of two such aligned boxes, the gaps along the three axes in quadrature, bounds
     * the boxes' distance (tighter than the largest single gap when B is off to the side) */
    double g2 = 0.0;
    for (int i = 0; i < 3; i++) { /* A's faces */
        double g = fabs(ta[i]) - ha[i] - (hb[0] * ac[i][0] + hb[1] * ac[i][1] + hb[2] * ac[i][2]);
        g2 += g > 0.0 ? g * g : 0.0;
    }
    lb = max2(lb, sqrt(g2));
    if (prunes(q, lb)) {
        return lb;
    }
    g2 = 0.0;
    for (int j = 0; j < 3; j++) { /* B's faces: the same in B's axes */
        double tb = ta[0] * c[0][j] + ta[1] * c[1][j] + ta[2] * c[2][j];
        double g = fabs(tb) - hb[j] - (ha[0] * ac[0][j] + ha[1] * ac[1][j] + ha[2] * ac[2][j]);
        g2 += g > 0.0 ? g * g : 0.0;
    }
    lb = max2(lb, sqrt(g2));
    if (prunes(q, lb)) {
        return lb;
    }
#ifndef NO_EDGE
    for (int i = 0; i < 3; i++) { /* edge-edge axes a_i x b_j, unit after dividing by |.| */
        int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
        for (int j = 0; j < 3; j++) {
            int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
            double s2 = 1.0 - c[i][j] * c[i][j];
            if (s2 < 1e-10) {
                continue; /* nearly parallel axes: the face axes bound this direction */
            }
            double tl = ta[i2] * c[i1][j] - ta[i1] * c[i2][j];
            double ra = ha[i1] * ac[i2][j] + ha[i2] * ac[i1][j];
            double rb = hb[j1] * ac[i][j2] + hb[j2] * ac[i][j1];
            double g = (fabs(tl) - ra - rb) / sqrt(s2);
            lb = g > lb ? g : lb;
            if (prunes(q, lb)) {
                return lb;
            }
        }
    }
#endif
    return lb;
}

/* Heap order: the lower bound, then the nodes (a total order: the walk is deterministic). */
static bool less(double lb, int a, int b, const pair *p)
{
    if (lb != p->lb) {
        return lb < p->lb;
    }
    return a != p->a ? a < p->a : b < p->b;
}

static bool push(query *q, int a, int b, double lb)
{
    if (q->sp == q->cap) {
        int cap = 2 * q->cap;
        pair *s = q->cap == STACK_LOCAL ? malloc((size_t)cap * sizeof *s)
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
    pair *h = q->stack;
    int i = q->sp++;
    if (q->mode != JT_QUERY_DISTANCE) { /* a stack: depth first, any pair within ends it */
        h[i] = (pair){a, b, lb};
        return true;
    }
    /* a min-heap on the lower bound: best first, so only pairs that could beat the final
     * distance are ever opened (depth first commits to a branch on bounds that are loose
     * near the roots) */
    while (i > 0 && less(lb, a, b, &h[(i - 1) / 2])) {
        h[i] = h[(i - 1) / 2];
        i = (i - 1) / 2;
    }
    h[i] = (pair){a, b, lb};
    return true;
}

static pair pop(query *q)
{
    pair *h = q->stack;
    pair top = h[0];
    if (q->mode != JT_QUERY_DISTANCE) {
        return h[--q->sp];
    }
    pair last = h[--q->sp];
    int i = 0, n = q->sp;
    for (;;) {
        int c = 2 * i + 1;
        if (c >= n) {
            break;
        }
        if (c + 1 < n && less(h[c + 1].lb, h[c + 1].a, h[c + 1].b, &h[c])) {
            c++;
        }
        if (!less(h[c].lb, h[c].a, h[c].b, &last)) {
            break;
        }
        h[i] = h[c];
        i = c;
    }
    h[i] = last;
    return top;
}

/* Tests triangle slots sa (A) and sb (B) and keeps the pair when it beats the bound. */
static void triangle_pair(query *q, int sa, int sb)
{
    jt_vec3 b_in_a[3];
    jt_tri_transform(q->r, q->t, q->tb->tri[sb].v, b_in_a);
    const jt_vec3 *ta = q->ta->tri[sa].v;
    q->tri_tests++;
    jt_tri_dist r;
    if (q->mode == JT_QUERY_COLLIDE) {
        jt_vec3 p;
        if (!jt_tri_tri_intersect(ta, b_in_a, &p)) {
            return;
        }
        r = (jt_tri_dist){0.0, p, p, jt_vec3_make(0, 0, 0), true};
    } else if (jt_tri_tri_within(ta, b_in_a, q->bound, &r) == JT_TRI_SEPARATED) {
        return;
    }
#ifdef JT_DEBUG_WALK
    fprintf(stderr, "improve %.6f after %ld tri %ld bv\n", r.dist, q->tri_tests, q->bv_tests);
#endif
    q->best = r;
    q->best_a = sa;
    q->best_b = sb;
    q->bound = r.dist;
    q->done = r.intersecting || q->mode != JT_QUERY_DISTANCE;
}

static void leaf_pair(query *q, const bvh_node *na, const bvh_node *nb)
{
    for (int i = na->first; i < na->first + na->count && !q->done; i++) {
        for (int j = nb->first; j < nb->first + nb->count && !q->done; j++) {
            triangle_pair(q, i, j);
        }
    }
}

/* Tests the child pairs (a0, b0) and (a1, b1) and pushes the survivors, the nearer on top. */
static bool descend(query *q, int a0, int b0, int a1, int b1)
{
    placed p0 = place(q, &q->tb->nodes[b0]);
    placed p1 = b1 == b0 ? p0 : place(q, &q->tb->nodes[b1]);
    double l0 = bv_lower_bound(q, &q->ta->nodes[a0], &p0);
    double l1 = bv_lower_bound(q, &q->ta->nodes[a1], &p1);
    bool ok = true;
    if (l0 < l1) {
        ok = (prunes(q, l1) || push(q, a1, b1, l1)) && (prunes(q, l0) || push(q, a0, b0, l0));
    } else {
        ok = (prunes(q, l0) || push(q, a0, b0, l0)) && (prunes(q, l1) || push(q, a1, b1, l1));
    }
    return ok;
}

/* The child pairs of pair p (split the node with children and the larger sphere). */
static void children(const query *q, const pair *p, int *a0, int *b0, int *a1, int *b1)
{
    const bvh_node *na = &q->ta->nodes[p->a], *nb = &q->tb->nodes[p->b];
    if (na->child >= 0 && (nb->child < 0 || na->radius >= nb->radius)) {
        *a0 = na->child, *a1 = na->child + 1, *b0 = *b1 = p->b;
    } else {
        *a0 = *a1 = p->a, *b0 = nb->child, *b1 = nb->child + 1;
    }
}

/* DISTANCE: best first from the heap, but each popped pair is followed down its nearer child
 * pair at once (the farther one goes to the heap): half the heap operations, and the first
 * leaf pair, which sets the bound, is reached after one descent. */
static bool walk_distance(query *q)
{
    while (q->sp > 0 && !q->done) {
        pair p = pop(q);
        if (prunes(q, p.lb)) {
            break; /* best first: every pair left is farther still */
        }
        placed pb = place(q, &q->tb->nodes[p.b]);
        for (;;) {
            const bvh_node *na = &q->ta->nodes[p.a], *nb = pb.n;
            if (na->child < 0 && nb->child < 0) {
                leaf_pair(q, na, nb);
                break;
            }
            int a0, b0, a1, b1;
            double l0, l1;
            placed p1;
            children(q, &p, &a0, &b0, &a1, &b1);
            if (b0 == b1) { /* A split: B's placed box serves both */
                l0 = bv_lower_bound(q, &q->ta->nodes[a0], &pb);
                l1 = bv_lower_bound(q, &q->ta->nodes[a1], &pb);
                p1 = pb;
            } else {
                pb = place(q, &q->tb->nodes[b0]);
                p1 = place(q, &q->tb->nodes[b1]);
                l0 = bv_lower_bound(q, &q->ta->nodes[a0], &pb);
                l1 = bv_lower_bound(q, &q->ta->nodes[a1], &p1);
            }
            if (l1 < l0) {
                double lt = l0;
                int at = a0, bt = b0;
                l0 = l1, a0 = a1, b0 = b1;
                l1 = lt, a1 = at, b1 = bt;
                placed pt = pb;
                pb = p1;
                p1 = pt;
            }
            if (prunes(q, l0)) {
                break; /* both */
            }
            if (!prunes(q, l1) && !push(q, a1, b1, l1)) {
                return false;
            }
            if (q->sp > 0 && less(q->stack[0].lb, q->stack[0].a, q->stack[0].b,
                                  &(pair){a0, b0, l0})) {
                if (!push(q, a0, b0, l0)) { /* a pair in the heap is nearer: strictly best first */
                    return false;
                }
                break;
            }
            p = (pair){a0, b0, l0};
        }
    }
    return true;
}

static bool walk(query *q)
{
    if (q->mode == JT_QUERY_DISTANCE) {
        return walk_distance(q);
    }
    while (q->sp > 0 && !q->done) {
        pair p = pop(q);
        if (prunes(q, p.lb)) {
            continue;
        }
        const bvh_node *na = &q->ta->nodes[p.a], *nb = &q->tb->nodes[p.b];
        bool leaf_a = na->child < 0, leaf_b = nb->child < 0;
        if (leaf_a && leaf_b) {
            leaf_pair(q, na, nb);
        } else if (!leaf_a && (leaf_b || na->radius >= nb->radius)) {
            if (!descend(q, na->child, p.b, na->child + 1, p.b)) {
                return false;
            }
        } else if (!descend(q, p.a, nb->child, p.a, nb->child + 1)) {
            return false;
        }
    }
    return true;
}

static int cmp_lb_desc(const void *x, const void *y)
{
    const pair *a = x, *b = y;
    if (a->lb != b->lb) {
        return a->lb > b->lb ? -1 : 1;
    }
    return a->a != b->a ? (a->a > b->a) - (a->a < b->a) : (a->b > b->b) - (a->b < b->b);
}

/* Pushes the root pairs of the parts not skipped, the nearest last (on top). */
static bool push_roots(query *q, const jt_clear_opts *o)
{
    int first = q->sp;
    for (int pa = 0; pa < q->ta->n_parts; pa++) {
        for (int pb = 0; pb < q->tb->n_parts; pb++) {
            int ra = q->ta->root[pa], rb = q->tb->root[pb];
            if (ra < 0 || rb < 0 || (o->skip_a != NULL && o->skip_a[pa]) ||
                (o->skip_b != NULL && o->skip_b[pb])) {
                continue;
            }
            placed pr = place(q, &q->tb->nodes[rb]);
            double lb = bv_lower_bound(q, &q->ta->nodes[ra], &pr);
            if (!prunes(q, lb) && !push(q, ra, rb, lb)) {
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
    if (mp->open_edges > 0 || m->tree.root[part] < 0 || p.x < mp->bbox_min.x ||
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

static jt_status check_query(const jt_mesh *a, const jt_mesh *b, const jt_pose *pose,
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
    if ((o->seed_tri_a >= 0) != (o->seed_tri_b >= 0) || o->seed_tri_a >= a->n_triangles ||
        o->seed_tri_b >= b->n_triangles) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "seed", "seed triangles %d, %d: expected both "
                       "-1 or both below %d and %d", o->seed_tri_a, o->seed_tri_b,
                       a->n_triangles, b->n_triangles);
    }
    return JT_OK;
}

/* Starts the walk from the seed pair's distance at this pose (when its parts take part). */
static void apply_seed(query *q, const jt_mesh *a, const jt_mesh *b, const jt_clear_opts *o)
{
    int ta = o->seed_tri_a, tb = o->seed_tri_b;
    if (ta < 0 || q->mode != JT_QUERY_DISTANCE || skipped(o->skip_a, a->tri_part[ta]) ||
        skipped(o->skip_b, b->tri_part[tb])) {
        return;
    }
    triangle_pair(q, a->tree.tri_slot[ta], b->tree.tri_slot[tb]);
}

static void fill_result(const query *q, const jt_mesh *a, const jt_mesh *b, jt_clear_result *out)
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

jt_status jt_clear_query(const jt_mesh *a, const jt_mesh *b, const jt_pose *b_in_a,
                         const jt_clear_opts *opts, jt_clear_result *out, jt_error *err)
{
    jt_clear_opts def = jt_clear_opts_default();
    const jt_clear_opts *o = opts != NULL ? opts : &def;
    jt_status st = check_query(a, b, b_in_a, o, err);
    if (st != JT_OK) {
        return st;
    }
    pair local[STACK_LOCAL];
    query q = {.ta = &a->tree, .tb = &b->tree, .r = b_in_a->rot, .t = b_in_a->pos,
               .mode = o->mode, .best_a = -1, .best_b = -1, .stack = local, .cap = STACK_LOCAL};
    q.bound = o->mode == JT_QUERY_WITHIN ? o->margin : (o->mode == JT_QUERY_COLLIDE ? 0.0
                                                                                    : INFINITY);
    apply_seed(&q, a, b, o);
    bool ok = q.done || (push_roots(&q, o) && walk(&q));
    if (q.stack != local) {
        free(q.stack);
    }
    if (!ok) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for the query's pair stack");
    }
    fill_result(&q, a, b, out);
    if (!out->colliding && !o->no_containment) {
        containment(a, b, b_in_a, o, out);
    }
    return JT_OK;
}
