/* Bounding-volume trees of oriented boxes, one per part, built top-down.
 *
 * Design. A node's box is fitted to its triangles' vertices along the principal axes of their
 * covariance (Gottschalk, Lin and Manocha's OBBTree): for the surface patches of a fuselage the
 * box is flat and tight, where an axis-aligned box of a tilted patch is not. The set is split
 * across the box axis along which the triangle centroids spread the most, at their mean, which
 * isolates a small detail far from the rest; when the mean leaves a side empty, or the tree
 * grows deeper than DEPTH_MEDIAN, at the median instead, so no tree is deeper than
 * DEPTH_MEDIAN + log2(n). Ties in the median sort break on the triangle's index: the tree does
 * not depend on qsort's order. Triangles are copied in leaf order next to each other, so a
 * leaf's triangles are one read.
 *
 * Threads. The parts' trees, and the two subtrees of a node of at least TASK_MIN triangles, are
 * OpenMP tasks. The trees are bit-identical whatever the thread count and the scheduling: a
 * subtree reads and reorders only its own items[lo, hi) and writes only the node range reserved
 * for it by its size (build_node), so nothing it computes depends on another task; compact then
 * numbers the nodes in the serial build's order (children pairs depth-first, left first). */
#define _DEFAULT_SOURCE /* madvise */
#include "mesh/bvh.h"

#include "mesh/mesh_internal.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#if defined(__linux__)
#include <sys/mman.h>
#endif

#define DEPTH_MEDIAN 48
/* Subtrees this large are tasks (about a millisecond of work against a microsecond's task). */
#define TASK_MIN 1024
/* Meshes this small are built on the calling thread alone. */
#define PARALLEL_MIN 8192

typedef struct item {
    jt_vec3 centroid;
    int tri;
    double key; /* projection on the split axis */
} item;

typedef struct builder {
    const double *xyz;
    const int *tris;
    item *items;
    bvh *out;
    double pad; /* the part's: see fit_box */
    int depth;  /* the part's tree's */
} builder;

/* malloc, asking for transparent huge pages on large arrays where the system offers them on
 * request (Linux): the build writes every byte of its arrays once, and a page fault per 4 KiB
 * cost a sixth of it. Only a hint: without it, or refused, the pages are small. */
static void *big_alloc(size_t bytes)
{
    void *p = malloc(bytes);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    const uintptr_t huge = (uintptr_t)2 << 20;
    if (p != NULL && bytes >= 2 * huge) {
        uintptr_t a = ((uintptr_t)p + huge - 1) & ~(huge - 1);
        uintptr_t e = ((uintptr_t)p + bytes) & ~(huge - 1);
        (void)madvise((void *)a, e - a, MADV_HUGEPAGE);
    }
#endif
    return p;
}

static jt_vec3 vertex(const builder *b, int tri, int k)
{
    const double *p = b->xyz + 3 * b->tris[3 * tri + k];
    return jt_vec3_make(p[0], p[1], p[2]);
}

/* Principal axes of the vertices of items[lo, hi) (rows of the result). */
static jt_mat3 principal_axes(const builder *b, int lo, int hi)
{
    double mean[3] = {0, 0, 0}, cov[3][3] = {{0}};
    int n = 3 * (hi - lo);
    for (int i = lo; i < hi; i++) {
        for (int k = 0; k < 3; k++) {
            jt_vec3 p = vertex(b, b->items[i].tri, k);
            mean[0] += p.x, mean[1] += p.y, mean[2] += p.z;
        }
    }
    for (int r = 0; r < 3; r++) {
        mean[r] /= n;
    }
    for (int i = lo; i < hi; i++) {
        for (int k = 0; k < 3; k++) {
            jt_vec3 p = vertex(b, b->items[i].tri, k);
            double d[3] = {p.x - mean[0], p.y - mean[1], p.z - mean[2]};
            for (int r = 0; r < 3; r++) {
                for (int c = 0; c < 3; c++) {
                    cov[r][c] += d[r] * d[c];
                }
            }
        }
    }
    double eval[3], evec[3][3];
    mesh_sym3_eigen(cov, eval, evec);
    jt_mat3 axes;
    for (int r = 0; r < 3; r++) { /* largest variance first */
        for (int c = 0; c < 3; c++) {
            axes.m[r][c] = evec[c][2 - r];
        }
    }
    jt_vec3 a0 = {axes.m[0][0], axes.m[0][1], axes.m[0][2]};
    jt_vec3 a1 = {axes.m[1][0], axes.m[1][1], axes.m[1][2]};
    jt_vec3 a2 = jt_vec3_cross(a0, a1); /* right-handed after the reordering */
    axes.m[2][0] = a2.x, axes.m[2][1] = a2.y, axes.m[2][2] = a2.z;
    return axes;
}

/* The box of items[lo, hi) along axes, padded by rounding of the projections. Returns the
 * node's axis along which the centroids spread the most, from the same pass over the items.
 * Not the box's longest side: slivers spanning a fan or a wheel's cap all reach across the
 * box's length, and split along it they pair the outer two of every four (0.1 m apart on the
 * example's wheels, a box twice as wide and a bound a centimetre short). */
static int fit_box(const builder *b, int lo, int hi, bvh_node *node)
{
    jt_mat3 axes = principal_axes(b, lo, hi);
    double mn[3] = {INFINITY, INFINITY, INFINITY}, mx[3] = {-INFINITY, -INFINITY, -INFINITY};
    double cmn[3] = {INFINITY, INFINITY, INFINITY}, cmx[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int i = lo; i < hi; i++) {
        for (int k = 0; k < 3; k++) {
            jt_vec3 q = jt_mat3_apply(axes, vertex(b, b->items[i].tri, k));
            double c[3] = {q.x, q.y, q.z};
            for (int r = 0; r < 3; r++) {
                mn[r] = c[r] < mn[r] ? c[r] : mn[r];
                mx[r] = c[r] > mx[r] ? c[r] : mx[r];
            }
        }
        jt_vec3 q = jt_mat3_apply(axes, b->items[i].centroid);
        double c[3] = {q.x, q.y, q.z};
        for (int r = 0; r < 3; r++) {
            cmn[r] = c[r] < cmn[r] ? c[r] : cmn[r];
            cmx[r] = c[r] > cmx[r] ? c[r] : cmx[r];
        }
    }
    /* axes orthonormal to ~1e-16 and projections rounded: a generous pad keeps every vertex
     * inside the box as the queries compute it (it only loosens pruning, never a distance).
     * 1e-13 of the part's largest |coordinate|, found once per part (group_by_part): at least
     * the node's own, so at least as generous as a pad per node */
    double pad = b->pad;
    jt_vec3 mid_local = {0.5 * (mn[0] + mx[0]), 0.5 * (mn[1] + mx[1]), 0.5 * (mn[2] + mx[2])};
    node->axes = axes;
    node->centre = jt_mat3_apply(jt_mat3_transpose(axes), mid_local);
    node->half = jt_vec3_make(0.5 * (mx[0] - mn[0]) + pad, 0.5 * (mx[1] - mn[1]) + pad,
                              0.5 * (mx[2] - mn[2]) + pad);
    node->radius = jt_vec3_norm(node->half) * (1.0 + 1e-15);
    int ax = 0;
    for (int r = 1; r < 3; r++) {
        ax = cmx[r] - cmn[r] > cmx[ax] - cmn[ax] ? r : ax;
    }
    return ax;
}

static int by_key(const void *x, const void *y)
{
    const item *a = x, *b = y;
    if (a->key != b->key) {
        return a->key < b->key ? -1 : 1;
    }
    return (a->tri > b->tri) - (a->tri < b->tri);
}

/* Splits items[lo, hi) across the node's axis ax (fit_box's); returns the first index of the
 * second half. */
static int split(const builder *b, const bvh_node *node, int ax, int lo, int hi, int depth)
{
    jt_vec3 dir = {node->axes.m[ax][0], node->axes.m[ax][1], node->axes.m[ax][2]};
    double mean = 0.0;
    for (int i = lo; i < hi; i++) {
        b->items[i].key = jt_vec3_dot(b->items[i].centroid, dir);
        mean += b->items[i].key;
    }
    mean /= hi - lo;
    int mid = lo;
    if (depth < DEPTH_MEDIAN) {
        for (int i = lo; i < hi; i++) {
            if (b->items[i].key < mean) {
                item t = b->items[i];
                b->items[i] = b->items[mid];
                b->items[mid++] = t;
            }
        }
    }
    if (mid == lo || mid == hi) {
        qsort(b->items + lo, (size_t)(hi - lo), sizeof *b->items, by_key);
        mid = lo + (hi - lo) / 2;
    }
    return mid;
}

/* Builds the subtree of items[lo, hi) into node index `at`, its descendants from *next on (the
 * children, then the first child's subtree, then the second's); returns its depth. */
static int build_serial(const builder *b, int at, int *next, int lo, int hi, int depth)
{
    bvh_node *node = &b->out->nodes[at];
    int ax = fit_box(b, lo, hi, node);
    node->first = lo;
    node->count = hi - lo;
    if (hi - lo <= BVH_LEAF_MAX) {
        node->child = -1;
        return 1;
    }
    int mid = split(b, node, ax, lo, hi, depth);
    int child = *next;
    *next += 2;
    node->child = child;
    int d0 = build_serial(b, child, next, lo, mid, depth + 1);
    int d1 = build_serial(b, child + 1, next, mid, hi, depth + 1);
    return 1 + (d0 > d1 ? d0 : d1);
}

/* Builds the subtree of items[lo, hi) into node index `at` and its descendants into
 * nodes[base, base + 2 (hi - lo) - 2): a binary tree of m triangles, each leaf holding at least
 * one, has at most 2 m - 1 nodes, so the children take base and base + 1, the first child's
 * subtree of mid - lo triangles the next 2 (mid - lo) - 2 and the second's the rest; below
 * TASK_MIN, one thread fills its range from the front (build_serial), so the range's unused
 * tail is never touched (no page faults for it). Returns its depth. */
static int build_node(const builder *b, int at, int base, int lo, int hi, int depth)
{
    if (hi - lo < TASK_MIN) {
        return build_serial(b, at, &base, lo, hi, depth);
    }
    bvh_node *node = &b->out->nodes[at];
    int ax = fit_box(b, lo, hi, node);
    node->first = lo;
    node->count = hi - lo;
    int mid = split(b, node, ax, lo, hi, depth);
    node->child = base;
    int d0, d1;
#pragma omp task default(none) shared(d0) firstprivate(b, base, lo, mid, depth)
    d0 = build_node(b, base, base + 2, lo, mid, depth + 1);
    d1 = build_node(b, base + 1, base + 2 * (mid - lo), mid, hi, depth + 1);
#pragma omp taskwait
    return 1 + (d0 > d1 ? d0 : d1);
}

/* Moves the children of node `at` (already in place) to nodes[next], next + 1, then their
 * subtrees after them, depth-first; returns the next free index. In place: both numberings
 * list the nodes in the same order and this one has no gaps, so a node moves only down, onto
 * a slot whose node has already moved. */
static int compact(bvh_node *nodes, int at, int next)
{
    int c = nodes[at].child;
    if (c < 0) {
        return next;
    }
    nodes[next] = nodes[c];
    nodes[next + 1] = nodes[c + 1];
    nodes[at].child = next;
    int first = next;
    next = compact(nodes, first, next + 2);
    return compact(nodes, first + 1, next);
}

void bvh_free(bvh *b)
{
    free(b->nodes);
    free(b->tri);
    free(b->tri_index);
    free(b->tri_slot);
    free(b->root);
    memset(b, 0, sizeof *b);
}

jt_status bvh_splice(const bvh *a, const bvh *b, int part, const int *keep, int n_keep, int n_a,
                     int n_b, bvh *out, jt_error *err)
{
    int nn = a->n_nodes + b->n_nodes, ns = n_a + n_b;
    *out = (bvh){
        .n_nodes = nn, .n_parts = a->n_parts, .depth = a->depth > b->depth ? a->depth : b->depth};
    out->nodes = malloc(sizeof *out->nodes * (size_t)nn);
    out->tri = malloc(sizeof *out->tri * (size_t)ns);
    out->tri_index = malloc(sizeof *out->tri_index * (size_t)ns);
    out->tri_slot = malloc(sizeof *out->tri_slot * (size_t)(n_keep + n_b));
    out->root = malloc(sizeof *out->root * (size_t)a->n_parts);
    if (!out->nodes || !out->tri || !out->tri_index || !out->tri_slot || !out->root) {
        bvh_free(out);
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for the bounding volumes");
    }
    memcpy(out->nodes, a->nodes, sizeof *a->nodes * (size_t)a->n_nodes);
    for (int k = 0; k < b->n_nodes; k++) { /* b's nodes after a's, its triangles after a's */
        bvh_node n = b->nodes[k];
        n.child = n.child >= 0 ? n.child + a->n_nodes : -1;
        n.first += n_a;
        out->nodes[a->n_nodes + k] = n;
    }
    memcpy(out->tri, a->tri, sizeof *a->tri * (size_t)n_a);
    memcpy(out->tri + n_a, b->tri, sizeof *b->tri * (size_t)n_b);
    for (int k = 0; k < n_a; k++) {
        out->tri_index[k] = keep[a->tri_index[k]];
    }
    for (int k = 0; k < n_b; k++) {
        out->tri_index[n_a + k] = n_keep + b->tri_index[k];
    }
    for (int i = 0; i < n_a; i++) {
        if (keep[i] >= 0) {
            out->tri_slot[keep[i]] = a->tri_slot[i];
        }
    }
    for (int j = 0; j < n_b; j++) {
        out->tri_slot[n_keep + j] = n_a + b->tri_slot[j];
    }
    memcpy(out->root, a->root, sizeof *a->root * (size_t)a->n_parts);
    out->root[part] = b->root[0] >= 0 ? b->root[0] + a->n_nodes : -1;
    return JT_OK;
}

/* Items grouped by part (a counting sort: stable, so each part keeps the file's order); pad[p]
 * 1e-13 of part p's largest |coordinate| (fit_box). */
static void group_by_part(const builder *b, const int *tri_part, int n, int n_parts, int *start,
                          double *pad)
{
    memset(start, 0, (size_t)(n_parts + 1) * sizeof *start);
    for (int i = 0; i < n; i++) {
        start[tri_part[i] + 1]++;
    }
    for (int p = 0; p < n_parts; p++) {
        start[p + 1] += start[p];
    }
    int *fill = malloc((size_t)n_parts * sizeof *fill);
    if (fill == NULL) {
        return;
    }
    memcpy(fill, start, (size_t)n_parts * sizeof *fill);
    for (int p = 0; p < n_parts; p++) {
        pad[p] = 0.0;
    }
    for (int i = 0; i < n; i++) {
        item *it = &b->items[fill[tri_part[i]]++];
        jt_vec3 v0 = vertex(b, i, 0), v1 = vertex(b, i, 1), v2 = vertex(b, i, 2);
        it->tri = i;
        it->centroid = jt_vec3_scale(jt_vec3_add(jt_vec3_add(v0, v1), v2), 1.0 / 3);
        double c[9] = {v0.x, v0.y, v0.z, v1.x, v1.y, v1.z, v2.x, v2.y, v2.z};
        double *s = &pad[tri_part[i]];
        for (int r = 0; r < 9; r++) {
            *s = fabs(c[r]) > *s ? fabs(c[r]) : *s;
        }
    }
    for (int p = 0; p < n_parts; p++) {
        pad[p] = 1e-13 * pad[p] + 1e-300;
    }
    free(fill);
}

jt_status bvh_build(const double *xyz, const int *tris, const int *tri_part, int n_triangles,
                    int n_parts, bvh *out, jt_error *err)
{
    memset(out, 0, sizeof *out);
    size_t n = (size_t)n_triangles;
    builder b = {xyz, tris, big_alloc(n * sizeof(item)), out, 0.0, 0};
    int *start = malloc((size_t)(n_parts + 1) * sizeof *start);
    double *pad = malloc((size_t)(n_parts + 1) * sizeof *pad);
    out->nodes = big_alloc(2 * n * sizeof *out->nodes);
    out->tri = big_alloc(n * sizeof *out->tri);
    out->tri_index = malloc(n * sizeof *out->tri_index);
    out->tri_slot = malloc(n * sizeof *out->tri_slot);
    out->root = malloc((size_t)n_parts * sizeof *out->root);
    out->n_parts = n_parts;
    jt_status st = JT_OK;
    if (b.items == NULL || start == NULL || pad == NULL || out->nodes == NULL || out->tri == NULL ||
        out->tri_index == NULL || out->tri_slot == NULL || out->root == NULL) {
        st = jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for the bounding volumes of %d "
                     "triangles", n_triangles);
    }
    if (st == JT_OK) {
        b.items[0].tri = -1;
        group_by_part(&b, tri_part, n_triangles, n_parts, start, pad);
        if (b.items[0].tri < 0) {
            st = jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory to group %d parts", n_parts);
        }
    }
    builder *pb = st == JT_OK ? malloc((size_t)n_parts * sizeof *pb) : NULL;
    if (st == JT_OK && pb == NULL) {
        st = jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %d parts' trees", n_parts);
    }
    if (st == JT_OK) { /* part p's tree in nodes[2 start[p], 2 start[p + 1] - 1) */
#pragma omp parallel if (n_triangles >= PARALLEL_MIN) default(none) \
    shared(b, pb, pad, start, n_parts)
#pragma omp single
        for (int p = 0; p < n_parts; p++) {
            pb[p] = b;
            pb[p].pad = pad[p];
            if (start[p + 1] > start[p]) {
#pragma omp task default(none) shared(pb, start) firstprivate(p)
                pb[p].depth =
                    build_node(&pb[p], 2 * start[p], 2 * start[p] + 1, start[p], start[p + 1], 1);
            }
        }
        for (int p = 0; p < n_parts; p++) {
            out->root[p] = -1;
            if (start[p + 1] > start[p]) {
                out->root[p] = out->n_nodes;
                out->nodes[out->n_nodes] = out->nodes[2 * start[p]];
                out->n_nodes = compact(out->nodes, out->n_nodes, out->n_nodes + 1);
                out->depth = pb[p].depth > out->depth ? pb[p].depth : out->depth;
            }
        }
    }
    free(pb);
    if (st == JT_OK) { /* element by element: the same whatever the thread count */
#pragma omp parallel for if (n_triangles >= PARALLEL_MIN) schedule(static) default(none) \
    shared(b, out, n_triangles)
        for (int k = 0; k < n_triangles; k++) {
            int i = b.items[k].tri;
            out->tri_index[k] = i;
            out->tri_slot[i] = k;
            for (int c = 0; c < 3; c++) {
                out->tri[k].v[c] = vertex(&b, i, c);
            }
        }
    }
    free(b.items);
    free(start);
    free(pad);
    if (st == JT_OK) { /* give back the nodes a tree of several triangles per leaf left unused */
        bvh_node *fit = realloc(out->nodes, (size_t)out->n_nodes * sizeof *fit);
        if (fit != NULL) {
            out->nodes = fit;
        }
    }
    if (st != JT_OK) {
        bvh_free(out);
    }
    return st;
}
