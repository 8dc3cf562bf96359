/* The pair walk of the mesh-mesh queries (private to src/clearance/): its state and the steps
 * that clear_query.c (one query from the roots) and clear_track.c (a query kept across the poses
 * of a trajectory) share. See clear_query.c's header comment for the design. */
#ifndef JETTISON_CLEARANCE_QUERY_IMPL_H
#define JETTISON_CLEARANCE_QUERY_IMPL_H

#include "jettison/clearance.h"

#include "mesh/mesh_internal.h"
#include "clearance/tri_dist.h"

/* 16 bytes: the heap moves them */
typedef struct cq_pair {
    int a;                        /* A's node */
    unsigned b : 31, split_a : 1; /* B's node; do its children split A's node (else B's)? */
    double lb;                    /* lower bound of their distance, m */
} cq_pair;

typedef struct cq_query {
    const bvh *ta, *tb;
    jt_mat3 r; /* B's frame to A's */
    jt_vec3 t;
    jt_query_mode mode;
    double bound;   /* the best distance so far (WITHIN: the margin; COLLIDE: 0) */
    double cut;     /* prune pairs no closer than this: bound, less the tolerance */
    double tol_abs, tol_rel; /* DISTANCE: the answer may exceed the exact one by this much */
    bool true_bounds; /* return every bound's own value, not the cut when the spheres prune (the
                       * tracker keeps bounds across poses: a larger one lasts longer) */
    jt_tri_dist best;
    int best_a, best_b; /* slots in ta->tri, tb->tri; -1 none */
    bool done;      /* the answer is known: stop */
    long bv_tests, tri_tests;
    cq_pair *stack;
    int sp, cap;
} cq_query;

/* B's box placed in A's frame (what every test of that box against A's boxes needs): the
 * centre at once, the axes when a test first needs them (the spheres drop many pairs first). */
typedef struct cq_placed {
    jt_vec3 centre;  /* in A's frame */
    jt_vec3 axes[3]; /* B's unit axes in A's frame, once `placed_axes` */
    const bvh_node *n;
    int b; /* n's index */
    bool placed_axes;
} cq_placed;

/* Is a pair whose distance is at least lb of no use to the query? */
static inline bool cq_prunes(const cq_query *q, double lb)
{
    return q->mode == JT_QUERY_COLLIDE ? lb > 0.0 : lb >= q->cut;
}

cq_placed cq_place(const cq_query *q, int b);
/* Node a of A and B's placed box as a pair, with a lower bound of their distance. */
cq_pair cq_pair_bound(cq_query *q, int a, cq_placed *pb);
/* Two pairs' bounds at once, (a0, pb0) into *c0 and (a1, pb1) into *c1: cq_pair_bound's, to the
 * bit (pb0 and pb1 may be the same box). */
void cq_pair_bound2(cq_query *q, int a0, cq_placed *pb0, int a1, cq_placed *pb1, cq_pair *c0,
                    cq_pair *c1);
/* Tests triangle slots sa (A) and sb (B), keeps the pair when it beats the bound, and returns a
 * lower bound of its distance (the bound it was tested against when it does not beat it). */
double cq_triangle_pair(cq_query *q, int sa, int sb);
/* Every triangle pair of two leaves: the least of their lower bounds. */
double cq_leaf_pair(cq_query *q, const bvh_node *na, const bvh_node *nb);
/* The child pairs of pair p: a leaf is never split, else as the pair's bound chose. */
void cq_children(const cq_query *q, const cq_pair *p, int *a0, int *b0, int *a1, int *b1);
/* jt_clear_query's checks of its arguments. */
jt_status cq_check_query(const jt_mesh *a, const jt_mesh *b, const jt_pose *pose,
                         const jt_clear_opts *o, jt_error *err);
/* clear_track.c: tracker t restarts its front on the jump, skip-list, age and size rules only,
 * not when a query costs more than half a fresh walk. For queries that stay about one pose
 * (a search within a bracket), where a kept query costs less than a fresh one however much it
 * retests; not for a store moving on, whose kept front grows behind it. */
void cq_tracker_hold_front(jt_clear_tracker *t);
/* The result of a finished walk, with the containment test unless opted out. */
void cq_finish(const cq_query *q, const jt_mesh *a, const jt_mesh *b, const jt_pose *b_in_a,
               const jt_clear_opts *o, jt_clear_result *out);

#endif
