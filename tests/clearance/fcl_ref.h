/* A C-callable reference over FCL 0.7 (C++, libfcl-dev) for the clearance cross-check test and
 * benchmark only: libjettison never links FCL. Built into the target jt_fcl_ref when CMake
 * finds FCL (then JT_HAVE_FCL is defined for the test and the benchmark).
 *
 * Meshes become fcl::BVHModel<fcl::OBBRSSd> with FCL's default build (mean split). Pose: A at
 * the identity, B placed in A's frame by p_A = rot p_B + pos, rot row-major (rot[3 i + j] is
 * row i, column j, as jt_mat3). Every point returned is in A's frame (= FCL's world frame here).
 *
 * What the test established about FCL 0.7 (tests/clearance/test_fcl_cross.c):
 * - DistanceResult::nearest_points are in the world frame (distancePostprocessOrientedNode maps
 *   them with tf1), not in each object's local frame.
 * - DistanceResult::b1/b2 and Contact::b1/b2 are 0-based indices into the triangle arrays given
 *   to addSubModel (the BVH build permutes its own primitive list, not the triangles).
 * - A mesh-mesh distance between intersecting meshes is 0 (not signed: FCL computes a signed
 *   distance for primitive shapes only); FCL has no inside/outside test for meshes. */
#ifndef JETTISON_TESTS_FCL_REF_H
#define JETTISON_TESTS_FCL_REF_H

#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct fcl_ref_model fcl_ref_model;

typedef struct fcl_ref_result {
    bool colliding;      /* collide: touching; distance queries: distance == 0 */
    bool within;         /* fcl_ref_within: distance < margin */
    double distance;     /* m; INFINITY when not computed (collide, or within found none) */
    double pa[3], pb[3]; /* nearest points in A's frame, NaN when none */
    int tri_a, tri_b;    /* 0-based triangle indices in the arrays given, -1 when none */
} fcl_ref_result;

/* xyz[3 nv] metres, tri[3 nt] 0-based. NULL on failure (bad sizes, FCL refused). */
fcl_ref_model *fcl_ref_model_new(const double *xyz, int nv, const int *tri, int nt);
void fcl_ref_model_free(fcl_ref_model *m);

/* Exact distance (DistanceRequest: enable_nearest_points, rel_err = abs_err = 0). */
int fcl_ref_distance(const fcl_ref_model *a, const fcl_ref_model *b, const double rot[9],
                     const double pos[3], fcl_ref_result *out);
/* The same, with the search bounded from the start by the distance of triangle pair
 * (seed_a, seed_b) at this pose (the previous answer along a trajectory): the DistanceResult is
 * pre-filled with that pair, which FCL's traversal does not reset (it only seeds with pair 0, 0
 * itself). This is the coherence an FCL user can have without FCL's private traversal API. */
int fcl_ref_distance_seeded(const fcl_ref_model *a, const fcl_ref_model *b, const double rot[9],
                            const double pos[3], int seed_a, int seed_b, fcl_ref_result *out);
/* Is the distance below margin? FCL 0.7 has no margin query for meshes (CollisionRequest has no
 * security margin; DistanceRequest's abs_err/rel_err make the distance approximate, so a
 * threshold on it is not exact). What an FCL user does for an exact check: a distance query
 * whose DistanceResult starts at min_distance = margin (the constructor's argument), so every
 * bounding-volume pair farther than the margin is pruned from the start; FCL then finds the true
 * minimum among the closer pairs (no early stop at the first one). distance: that minimum when
 * below the margin, else INFINITY. */
int fcl_ref_within(const fcl_ref_model *a, const fcl_ref_model *b, const double rot[9],
                   const double pos[3], double margin, fcl_ref_result *out);
/* Boolean collision (CollisionRequest: num_max_contacts = 1, no contact points): stops at the
 * first intersecting triangle pair, whose indices it gives. */
int fcl_ref_collide(const fcl_ref_model *a, const fcl_ref_model *b, const double rot[9],
                    const double pos[3], fcl_ref_result *out);

/* General placement of both (A at (rot_a, pos_a) too), only to check FCL's frame conventions. */
int fcl_ref_distance_placed(const fcl_ref_model *a, const double rot_a[9], const double pos_a[3],
                            const fcl_ref_model *b, const double rot_b[9], const double pos_b[3],
                            fcl_ref_result *out);

const char *fcl_ref_version(void);

#ifdef __cplusplus
}
#endif

#endif
