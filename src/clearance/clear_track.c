/* Queries kept from pose to pose: a tracker (docs/clearance.md, "Coherence").
 *
 * Design. A walk from the roots ends on a front: the pairs it pruned and the leaf pairs it
 * tested, which together cover every pair of triangles. The tracker keeps that front, each pair
 * with the lower bound lb of its distance and the tracker's travel T_at when lb was found. The
 * travel sums the motion bounds of the pose changes: no point of B moves relative to A farther
 * than |dR c + dt| + |dR|_F r between two poses (c, r: a sphere about B's vertices; dR, dt: the
 * change of rotation and translation), so no distance between a part of A and a part of B
 * shrinks by more. Hence at travel T a pair's distance is at least lb - (T - T_at), the pair's
 * stale bound. Pairs whose stale bound still prunes are not looked at: the walk pops pairs from
 * a min-heap on lb + T_at (the stale bound plus T, the same order), until the least one prunes.
 * A popped pair is tested again at this pose; if it still prunes it is settled (set aside until
 * the walk ends), else it is split and its children go the same way, down to the leaf pairs,
 * whose triangles are tested. Every pair left in the heap or settled is proven no closer than
 * the cut, so the answer is that of a walk from the roots.
 *
 * Coarsening. The front only ever splits; once the store has moved on, the split pairs behind
 * it are tested more often than their parents would be. The tracker starts afresh (a walk from
 * the roots, which leaves a front just as fine as this pose needs) when a query costs more than
 * half the last fresh walk, every FRESH_EVERY queries, when the front has grown to four times
 * that walk's, when the pose jumps farther than B's radius, or when the skip lists change; a
 * held tracker (cq_tracker_hold_front) skips the first rule.
 * WITHIN queries are answered from the roots and leave the front as it was.
 *
 * Rounding. The travel is padded against the rounding of the motion bound, and a stale bound
 * against that of lb + T_at; a pair tested at this pose (T_at = T) keeps its own bound. */
#include "clearance/clear_query_impl.h"

#include <float.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>

/* a fresh walk at least every this many queries (a front kept longer drifts from what the pose
 * needs) */
#define FRESH_EVERY 32

/* a front entry: 32 bytes */
typedef struct front_pair {
    double key; /* lb + at: the heap's order */
    double lb;  /* m, a lower bound of the pair's distance at travel `at` */
    double at;  /* m, the tracker's travel when lb was found */
    int a;      /* A's node */
    unsigned b : 31, split_a : 1; /* B's node; as cq_pair */
} front_pair;

typedef struct front {
    front_pair *p;
    int n, cap;
} front;

struct jt_clear_tracker {
    const jt_mesh *a, *b;
    front heap;    /* the front's pairs not settled, a min-heap on key */
    front settled; /* during a query: the pairs tested at this pose that prune */
    bool *skip;    /* the skip lists of the front (A's parts, then B's) */
    bool started;  /* there is a front */
    jt_pose prev;  /* the pose of the last query */
    double travel; /* m, the motion bounds' sum since the front was started */
    jt_vec3 b_centre; /* B's frame: a sphere about B's vertices */
    double b_radius;
    int seed_a, seed_b;    /* the last answer's triangle slots, -1 none */
    long fresh_work;       /* pairs tested by the last fresh walk */
    int fresh_size;        /* the front it left */
    int since_fresh;       /* queries since */
    bool restart;          /* the next query starts afresh */
    bool hold;             /* no restart on a query's cost (cq_tracker_hold_front) */
};

static bool front_reserve(front *f, int extra)
{
    if (f->n + extra <= f->cap) {
        return true;
    }
    int cap = f->cap > 0 ? f->cap : 256;
    while (cap < f->n + extra) {
        cap *= 2;
    }
    front_pair *p = realloc(f->p, (size_t)cap * sizeof *p);
    if (p == NULL) {
        return false;
    }
    f->p = p;
    f->cap = cap;
    return true;
}

/* Heap order: the key, then the nodes (a total order: the walk is deterministic). */
static bool before(const front_pair *x, const front_pair *y)
{
    if (x->key != y->key) {
        return x->key < y->key;
    }
    return x->a != y->a ? x->a < y->a : x->b < y->b;
}

static void sift_up(front *h, int i)
{
    front_pair in = h->p[i];
    while (i > 0 && before(&in, &h->p[(i - 1) / 2])) {
        h->p[i] = h->p[(i - 1) / 2];
        i = (i - 1) / 2;
    }
    h->p[i] = in;
}

static void sift_down(front *h, int i)
{
    front_pair in = h->p[i];
    for (;;) {
        int c = 2 * i + 1;
        if (c >= h->n) {
            break;
        }
        if (c + 1 < h->n && before(&h->p[c + 1], &h->p[c])) {
            c++;
        }
        if (!before(&h->p[c], &in)) {
            break;
        }
        h->p[i] = h->p[c];
        i = c;
    }
    h->p[i] = in;
}

static front_pair heap_pop(front *h)
{
    front_pair top = h->p[0];
    h->p[0] = h->p[--h->n];
    if (h->n > 0) {
        sift_down(h, 0);
    }
    return top;
}

static bool heap_push(front *h, front_pair e)
{
    if (!front_reserve(h, 1)) {
        return false;
    }
    h->p[h->n] = e;
    sift_up(h, h->n++);
    return true;
}

static front_pair entry(cq_pair p, double travel)
{
    return (front_pair){p.lb + travel, p.lb, travel, p.a, p.b, p.split_a};
}

/* The pair's distance now is at least this (to rounding, padded). */
static double stale_bound(const front_pair *e, double travel)
{
    if (e->at == travel) {
        return e->lb;
    }
    return e->key - travel - 4.0 * DBL_EPSILON * (fabs(e->key) + travel);
}

/* Lower bound of the heap's every pair now: the least key's stale bound, padded by the most
 * any pair's rounding can take from a larger key's (the stale bound is increasing in the key). */
static double heap_floor(const front *h, double travel)
{
    const front_pair *e = &h->p[0];
    return stale_bound(e, travel) - 4.0 * DBL_EPSILON * (fabs(e->key) + travel);
}

/* How far any point of B moves, relative to A, from pose p0 to p1 (padded for rounding). */
static double motion_bound(const jt_clear_tracker *t, const jt_pose *p0, const jt_pose *p1)
{
    jt_vec3 c0 = jt_mat3_apply(p0->rot, t->b_centre), c1 = jt_mat3_apply(p1->rot, t->b_centre);
    jt_vec3 dc = jt_vec3_add(jt_vec3_sub(c1, c0), jt_vec3_sub(p1->pos, p0->pos));
    double dr2 = 0.0; /* |R1 - R0|_F^2, at least the spectral norm's square */
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            double d = p1->rot.m[i][j] - p0->rot.m[i][j];
            dr2 += d * d;
        }
    }
    double move = jt_vec3_norm(dc) + sqrt(dr2) * t->b_radius;
    double scale = jt_vec3_norm(p0->pos) + jt_vec3_norm(p1->pos) + 2.0 * jt_vec3_norm(t->b_centre) +
                   2.0 * t->b_radius;
    return move * (1.0 + 1e-12) + 1e-14 * scale;
}

jt_status jt_clear_tracker_create(const jt_mesh *a, const jt_mesh *b, jt_clear_tracker **out,
                                  jt_error *err)
{
    *out = NULL;
    if (a == NULL || b == NULL) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "", "expected two meshes");
    }
    jt_clear_tracker *t = calloc(1, sizeof *t);
    bool *skip = calloc((size_t)(a->n_parts + b->n_parts) + 1, sizeof *skip);
    if (t == NULL || skip == NULL) {
        free(t);
        free(skip);
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for a clearance tracker");
    }
    t->a = a, t->b = b, t->skip = skip, t->seed_a = t->seed_b = -1;
    jt_vec3 lo = {INFINITY, INFINITY, INFINITY}, hi = {-INFINITY, -INFINITY, -INFINITY};
    for (int i = 0; i < b->n_vertices; i++) {
        const double *v = b->vertices + 3 * i;
        lo = (jt_vec3){fmin(lo.x, v[0]), fmin(lo.y, v[1]), fmin(lo.z, v[2])};
        hi = (jt_vec3){fmax(hi.x, v[0]), fmax(hi.y, v[1]), fmax(hi.z, v[2])};
    }
    t->b_centre = b->n_vertices > 0 ? jt_vec3_scale(jt_vec3_add(lo, hi), 0.5) : (jt_vec3){0, 0, 0};
    for (int i = 0; i < b->n_vertices; i++) {
        const double *v = b->vertices + 3 * i;
        jt_vec3 d = jt_vec3_sub(jt_vec3_make(v[0], v[1], v[2]), t->b_centre);
        t->b_radius = fmax(t->b_radius, jt_vec3_norm(d));
    }
    *out = t;
    return JT_OK;
}

void cq_tracker_hold_front(jt_clear_tracker *t)
{
    t->hold = true;
}

void jt_clear_tracker_destroy(jt_clear_tracker *t)
{
    if (t == NULL) {
        return;
    }
    free(t->heap.p);
    free(t->settled.p);
    free(t->skip);
    free(t);
}

static bool skip_of(const bool *skip, int part)
{
    return skip != NULL && skip[part];
}

/* Do opts' skip lists equal the front's? Copies them when not. */
static bool same_skips(jt_clear_tracker *t, const jt_clear_opts *o)
{
    bool same = true;
    int na = t->a->n_parts, nb = t->b->n_parts;
    for (int i = 0; i < na + nb; i++) {
        bool s = i < na ? skip_of(o->skip_a, i) : skip_of(o->skip_b, i - na);
        same = same && t->skip[i] == s;
        t->skip[i] = s;
    }
    return same;
}

/* A fresh front: the root pairs of the parts not skipped, untested (at travel -inf). */
static bool start_front(jt_clear_tracker *t)
{
    t->heap.n = 0;
    t->travel = 0.0;
    const bvh *ta = &t->a->tree, *tb = &t->b->tree;
    for (int pa = 0; pa < ta->n_parts; pa++) {
        for (int pb = 0; pb < tb->n_parts; pb++) {
            if (ta->root[pa] < 0 || tb->root[pb] < 0 || t->skip[pa] ||
                t->skip[t->a->n_parts + pb]) {
                continue;
            }
            front_pair e = {-INFINITY, -INFINITY, -INFINITY, ta->root[pa],
                            (unsigned)tb->root[pb], 0};
            if (!heap_push(&t->heap, e)) {
                return false;
            }
        }
    }
    return true;
}

static bool settle(jt_clear_tracker *t, front_pair e)
{
    if (!front_reserve(&t->settled, 1)) {
        return false;
    }
    t->settled.p[t->settled.n++] = e;
    return true;
}

/* Tests pair e at this pose; a pair that prunes (or a leaf pair, its triangles tested) is
 * settled, one that does not goes back to the heap to be split. */
static bool test_pair(jt_clear_tracker *t, cq_query *q, front_pair e)
{
    const bvh_node *na = &q->ta->nodes[e.a], *nb = &q->tb->nodes[e.b];
    if (e.at != t->travel) {
        cq_placed pb = cq_place(q, (int)e.b);
        e = entry(cq_pair_bound(q, e.a, &pb), t->travel);
        if (cq_prunes(q, e.lb)) {
            return settle(t, e);
        }
    }
    if (na->child < 0 && nb->child < 0) {
        e.lb = fmax(e.lb, cq_leaf_pair(q, na, nb));
        e.key = e.lb + e.at;
        return settle(t, e);
    }
    return heap_push(&t->heap, e);
}

/* Splits pair e, tested at this pose and not pruned, into its children, tested. */
static bool split_pair(jt_clear_tracker *t, cq_query *q, front_pair e)
{
    cq_pair p = {e.a, e.b, e.split_a, e.lb};
    int a0, b0, a1, b1;
    cq_children(q, &p, &a0, &b0, &a1, &b1);
    cq_placed p0 = cq_place(q, b0), p1 = b1 != b0 ? cq_place(q, b1) : p0;
    cq_pair q0, q1;
    cq_pair_bound2(q, a0, &p0, a1, b1 != b0 ? &p1 : &p0, &q0, &q1);
    front_pair c0 = entry(q0, t->travel), c1 = entry(q1, t->travel);
    const front_pair *c[2] = {&c0, &c1};
    for (int k = 0; k < 2; k++) {
        bool ok = cq_prunes(q, c[k]->lb) ? settle(t, *c[k]) : test_pair(t, q, *c[k]);
        if (!ok) {
            return false;
        }
    }
    return true;
}

/* The walk over the front at this pose (the query's cut set by any seed already). */
static bool walk_front(jt_clear_tracker *t, cq_query *q)
{
    while (t->heap.n > 0 && !q->done && !cq_prunes(q, heap_floor(&t->heap, t->travel))) {
        front_pair e = heap_pop(&t->heap);
        bool ok;
        if (e.at == t->travel) { /* tested at this pose and not pruned then */
            ok = cq_prunes(q, e.lb) ? settle(t, e) : split_pair(t, q, e);
        } else {
            ok = test_pair(t, q, e);
        }
        if (!ok) {
            return false;
        }
    }
    if (!front_reserve(&t->heap, t->settled.n)) {
        return false;
    }
    for (int i = 0; i < t->settled.n; i++) {
        t->heap.p[t->heap.n] = t->settled.p[i];
        sift_up(&t->heap, t->heap.n++);
    }
    t->settled.n = 0;
    return true;
}

/* Tests the tracker's seed and the caller's first (when their parts take part). */
static void apply_seeds(const jt_clear_tracker *t, cq_query *q, const jt_clear_opts *o)
{
    const jt_mesh *a = t->a, *b = t->b;
    int sa[2] = {t->seed_a, o->seed_tri_a >= 0 ? a->tree.tri_slot[o->seed_tri_a] : -1};
    int sb[2] = {t->seed_b, o->seed_tri_b >= 0 ? b->tree.tri_slot[o->seed_tri_b] : -1};
    for (int k = 0; k < 2 && !q->done; k++) {
        if (sa[k] < 0 || skip_of(o->skip_a, a->tri_part[a->tree.tri_index[sa[k]]]) ||
            skip_of(o->skip_b, b->tri_part[b->tree.tri_index[sb[k]]])) {
            continue;
        }
        cq_triangle_pair(q, sa[k], sb[k]);
    }
}

/* Whether the next query starts afresh (see the header comment: coarsening). A fresh walk that
 * stopped at the first pair within (WITHIN, COLLIDE) says nothing of what a whole one costs. */
static void plan_restart(jt_clear_tracker *t, bool fresh, bool stopped, long work)
{
    if (fresh) {
        t->fresh_work = stopped ? LONG_MAX / 2 : work;
        t->fresh_size = t->heap.n;
        t->restart = false;
        t->since_fresh = 0;
        return;
    }
    t->since_fresh++;
    t->restart = (!t->hold && 2 * work > t->fresh_work) || t->since_fresh >= FRESH_EVERY ||
                 t->heap.n > 4 * (t->fresh_size > 64 ? t->fresh_size : 64);
}

jt_status jt_clear_tracker_query(jt_clear_tracker *t, const jt_pose *b_in_a,
                                 const jt_clear_opts *opts, jt_clear_result *out, jt_error *err)
{
    jt_clear_opts def = jt_clear_opts_default();
    const jt_clear_opts *o = opts != NULL ? opts : &def;
    if (t == NULL) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "", "expected a tracker");
    }
    if (o->mode == JT_QUERY_WITHIN) {
        /* from the roots: depth first, it stops at the first pair within or proves the margin
         * in a few dozen tests, fewer than the front's heap costs (bench_clear --dense: 2.4 us
         * a query from the roots, 18 us kept); the front stays as it was */
        return jt_clear_query(t->a, t->b, b_in_a, o, out, err);
    }
    jt_status st = cq_check_query(t->a, t->b, b_in_a, o, err);
    if (st != JT_OK) {
        return st;
    }
    bool same = same_skips(t, o);
    double move = t->started ? motion_bound(t, &t->prev, b_in_a) : INFINITY;
    bool fresh = !t->started || !same || t->restart || !(move < t->b_radius);
    if (fresh) {
        if (!start_front(t)) {
            t->started = false;
            return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for the tracker's front");
        }
    } else {
        t->travel += move;
    }
    t->prev = *b_in_a;
    t->started = true;
    cq_query q = {.ta = &t->a->tree, .tb = &t->b->tree, .r = b_in_a->rot, .t = b_in_a->pos,
                  .mode = o->mode, .best_a = -1, .best_b = -1, .true_bounds = true};
    q.bound = o->mode == JT_QUERY_WITHIN ? o->margin
                                         : (o->mode == JT_QUERY_COLLIDE ? 0.0 : INFINITY);
    q.cut = q.bound;
    if (o->mode == JT_QUERY_DISTANCE) {
        q.tol_abs = o->tolerance;
        q.tol_rel = o->rel_tolerance;
    }
    if (fresh) {
        apply_seeds(t, &q, o);
    }
    if (!walk_front(t, &q)) {
        t->started = false; /* the front lost pairs: never reuse it */
        t->settled.n = 0;
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for the tracker's front");
    }
    plan_restart(t, fresh, q.done && o->mode != JT_QUERY_DISTANCE, q.bv_tests + q.tri_tests);
    if (q.best_a >= 0) {
        t->seed_a = q.best_a, t->seed_b = q.best_b;
    }
    cq_finish(&q, t->a, t->b, b_in_a, o, out);
    return JT_OK;
}
