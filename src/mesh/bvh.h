/* The bounding-volume hierarchy of a mesh (private to src/clearance/): one binary tree of
 * oriented boxes per part, built once when the mesh is loaded (docs/clearance.md, "Bounding
 * volumes"). Immutable after the build; read by any number of query threads. */
#ifndef JETTISON_CLEARANCE_BVH_H
#define JETTISON_CLEARANCE_BVH_H

#include "jettison/core.h"

/* Leaves hold at most this many triangles (bench/bench_clear measured 1, 2, 4 and 8). */
#define BVH_LEAF_MAX 2

/* An oriented box that holds its triangles, with the sphere about its centre that holds the box
 * (sphere tests are cheaper and rotation-free; the box is tighter). */
typedef struct bvh_node {
    jt_vec3 centre;  /* m, the mesh's frame */
    jt_mat3 axes;    /* rows: the box's unit axes in the mesh's frame (right-handed) */
    jt_vec3 half;    /* m, half-extents along the axes (padded for rounding) */
    double radius;   /* m, |half| */
    int child;       /* first child (the second is child + 1), or -1 for a leaf */
    int first, count; /* leaves: triangles first .. first + count - 1 of bvh.tri */
} bvh_node;

typedef struct bvh_tri {
    jt_vec3 v[3]; /* m, the mesh's frame */
} bvh_tri;

typedef struct bvh {
    bvh_node *nodes;
    int n_nodes;
    bvh_tri *tri;   /* the mesh's triangles in leaf order */
    int *tri_index; /* tri[k] is the mesh's triangle tri_index[k] */
    int *tri_slot;  /* inverse: mesh triangle i is tri[tri_slot[i]] */
    int *root;      /* per part: its tree's root node */
    int n_parts;
    int depth;      /* the deepest tree's depth (a root alone: 1) */
} bvh;

/* Builds the trees of a mesh's triangles (xyz of the vertices, 3 indices per triangle, the part
 * of each). JT_ERR_NOMEM on failure (then *out is empty). */
jt_status bvh_build(const double *xyz, const int *tris, const int *tri_part, int n_triangles,
                    int n_parts, bvh *out, jt_error *err);
void bvh_free(bvh *b);
/* The trees of a, with part's replaced by b's only tree: the mesh's triangle i of a becomes
 * keep[i] (-1: a triangle of part, gone), triangle j of b becomes n_keep + j. O(size) copies,
 * no rebuild; a's old tree of part stays in the arrays, unreachable. */
jt_status bvh_splice(const bvh *a, const bvh *b, int part, const int *keep, int n_keep, int n_a,
                     int n_b, bvh *out, jt_error *err);

#endif
