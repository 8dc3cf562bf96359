/* Decimation of a mesh for viewing: vertex clustering on a uniform grid, part by part.
 *
 * The view needs a light mesh that looks like the exact one; the clearance keeps the exact
 * mesh, and only what is written to the glTF file is decimated. Vertex clustering (Rossignac
 * and Borrel 1993) was chosen over edge collapse with quadric errors (Garland and Heckbert
 * 1997): it is a few dozen lines, linear in the mesh, deterministic without any tie-breaking
 * rule, and it gives geometric bounds the tests can check: every vertex written is the mean of
 * vertices of one cell, so it lies inside the part's box and within a cell's diagonal of them,
 * and as long as the cells at the box's sides keep a triangle (all but the coarsest budgets, a
 * handful of triangles a part) each side of the box moves inwards by less than one cell. Quadrics
 * keep flat regions better for the same count, which a review picture does not need. Its known
 * weakness, thin features folded onto each other, is limited by clustering each part on its own
 * grid: a fuselage never merges with the rotor above it, and no part vanishes.
 *
 * The cell size per part is the smallest that meets the part's share of the triangle budget,
 * found by bisection of log h between a cell of 2^-20 of the part's extent and one cell holding
 * the whole part (no triangle left). The count is not strictly monotonic in h, so the bisection
 * keeps the invariant count(hi) <= share and returns hi: the budget always holds.
 *
 * A cell's vertex is the mean of the part's vertices in it (summed in vertex order: the same
 * bits every time). Triangles with two corners in one cell are dropped, as are repeats of a
 * triangle over the same three cells (the first one's winding is kept). Both lookups are open
 * addressing hash tables keyed by the integer cell coordinates and by the sorted cell triple;
 * output order is first use, so nothing depends on the hash's layout. */
#include "output/gltf_impl.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { MIN_SHARE = 4, BISECT_STEPS_MAX = 60 };
#define H_LO_FRACTION (1.0 / 1048576.0) /* 2^-20: cell coordinates fit in 21 bits */
#define H_RATIO_STOP 1.01               /* the cell size to 1 % */

/* ---- one part's vertices --------------------------------------------------------------------- */

typedef struct part_geom {
    int n_v, n_t;
    double *xyz;    /* 3 n_v, the part's vertices in first-use order (mesh axes) */
    int *tri;       /* 3 n_t, local indices */
    jt_vec3 lo, hi; /* box */
} part_geom;

static void part_geom_free(part_geom *g)
{
    free(g->xyz);
    free(g->tri);
    memset(g, 0, sizeof *g);
}

/* The triangles of part p, with their vertices renumbered by first use. */
static jt_status part_geom_make(const jt_mesh *m, int p, part_geom *g, jt_error *err)
{
    memset(g, 0, sizeof *g);
    int nt_mesh = jt_mesh_triangle_count(m), nv_mesh = jt_mesh_vertex_count(m);
    const int *tri = jt_mesh_triangles(m);
    const double *v = jt_mesh_vertices(m);
    int *local = malloc(((size_t)nv_mesh + 1) * sizeof *local);
    g->tri = malloc(((size_t)nt_mesh + 1) * 3 * sizeof *g->tri);
    g->xyz = malloc(((size_t)nv_mesh + 1) * 3 * sizeof *g->xyz);
    if (local == NULL || g->tri == NULL || g->xyz == NULL) {
        free(local);
        part_geom_free(g);
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for a mesh of %d triangles",
                       nt_mesh);
    }
    memset(local, 0xff, (size_t)nv_mesh * sizeof *local); /* all -1 */
    g->lo = (jt_vec3){INFINITY, INFINITY, INFINITY};
    g->hi = (jt_vec3){-INFINITY, -INFINITY, -INFINITY};
    for (int t = 0; t < nt_mesh; t++) {
        if (jt_mesh_triangle_part(m, t) != p) {
            continue;
        }
        for (int c = 0; c < 3; c++) {
            int mv = tri[3 * t + c];
            if (local[mv] < 0) {
                local[mv] = g->n_v;
                memcpy(g->xyz + 3 * g->n_v, v + 3 * mv, 3 * sizeof *v);
                g->lo = (jt_vec3){fmin(g->lo.x, v[3 * mv]), fmin(g->lo.y, v[3 * mv + 1]),
                                  fmin(g->lo.z, v[3 * mv + 2])};
                g->hi = (jt_vec3){fmax(g->hi.x, v[3 * mv]), fmax(g->hi.y, v[3 * mv + 1]),
                                  fmax(g->hi.z, v[3 * mv + 2])};
                g->n_v++;
            }
            g->tri[3 * g->n_t + c] = local[mv];
        }
        g->n_t++;
    }
    free(local);
    return JT_OK;
}

static double part_extent(const part_geom *g)
{
    return fmax(g->hi.x - g->lo.x, fmax(g->hi.y - g->lo.y, g->hi.z - g->lo.z));
}

/* ---- clustering ------------------------------------------------------------------------------ */

static uint64_t mix64(uint64_t x) /* splitmix64's finaliser: a good spread for table slots */
{
    x ^= x >> 30;
    x *= 0xbf58476d1ce4e5b9ULL;
    x ^= x >> 27;
    x *= 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

static size_t table_size(int n) /* a power of two, at least twice n */
{
    size_t s = 16;
    while (s < 2 * (size_t)n) {
        s *= 2;
    }
    return s;
}

/* The scratch of one clustering: vertex -> cell, the cells' keys, the kept triangles. */
typedef struct cluster {
    int *cell_of;   /* n_v: the vertex's cell */
    uint64_t *keys; /* table: a cell's key + 1 (0: empty) */
    int *key_cell;  /* table: its cell */
    int *tri_slot;  /* triangle table: index into kept + 1 (0: empty) */
    int *kept;      /* 3 n_kept cells */
    int n_cells, n_kept;
    size_t vsize, tsize;
} cluster;

static void cluster_free(cluster *c)
{
    free(c->cell_of);
    free(c->keys);
    free(c->key_cell);
    free(c->tri_slot);
    free(c->kept);
    memset(c, 0, sizeof *c);
}

static jt_status cluster_alloc(const part_geom *g, cluster *c, jt_error *err)
{
    memset(c, 0, sizeof *c);
    c->vsize = table_size(g->n_v);
    c->tsize = table_size(g->n_t);
    c->cell_of = malloc(((size_t)g->n_v + 1) * sizeof *c->cell_of);
    c->keys = malloc(c->vsize * sizeof *c->keys);
    c->key_cell = malloc(c->vsize * sizeof *c->key_cell);
    c->tri_slot = malloc(c->tsize * sizeof *c->tri_slot);
    c->kept = malloc(((size_t)g->n_t + 1) * 3 * sizeof *c->kept);
    if (c->cell_of == NULL || c->keys == NULL || c->key_cell == NULL || c->tri_slot == NULL ||
        c->kept == NULL) {
        cluster_free(c);
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "",
                       "no memory to decimate a part of %d "
                       "triangles",
                       g->n_t);
    }
    return JT_OK;
}

static uint64_t cell_key(const part_geom *g, int v, double h)
{
    if (h <= 0.0) {
        return (uint64_t)v; /* exact: every vertex its own cell */
    }
    const double *p = g->xyz + 3 * v;
    uint64_t ix = (uint64_t)floor((p[0] - g->lo.x) / h);
    uint64_t iy = (uint64_t)floor((p[1] - g->lo.y) / h);
    uint64_t iz = (uint64_t)floor((p[2] - g->lo.z) / h);
    return ix | (iy << 21) | (iz << 42);
}

static void assign_cells(const part_geom *g, double h, cluster *c)
{
    memset(c->keys, 0, c->vsize * sizeof *c->keys);
    c->n_cells = 0;
    for (int v = 0; v < g->n_v; v++) {
        uint64_t k = cell_key(g, v, h) + 1;
        size_t s = mix64(k) & (c->vsize - 1);
        while (c->keys[s] != 0 && c->keys[s] != k) {
            s = (s + 1) & (c->vsize - 1);
        }
        if (c->keys[s] == 0) {
            c->keys[s] = k;
            c->key_cell[s] = c->n_cells++;
        }
        c->cell_of[v] = c->key_cell[s];
    }
}

static void order(int *a, int *b)
{
    if (*a > *b) {
        int t = *a;
        *a = *b;
        *b = t;
    }
}

static void sort3(int a[3])
{
    order(&a[0], &a[1]);
    order(&a[1], &a[2]);
    order(&a[0], &a[1]);
}

static bool same_cells(const int *kept, int slot, const int s[3])
{
    int k[3] = {kept[3 * slot], kept[3 * slot + 1], kept[3 * slot + 2]};
    sort3(k);
    return k[0] == s[0] && k[1] == s[1] && k[2] == s[2];
}

/* Clusters at h: c->kept holds the surviving triangles' cells; returns their count. */
static int cluster_run(const part_geom *g, double h, cluster *c)
{
    assign_cells(g, h, c);
    memset(c->tri_slot, 0, c->tsize * sizeof *c->tri_slot);
    c->n_kept = 0;
    for (int t = 0; t < g->n_t; t++) {
        int cells[3] = {c->cell_of[g->tri[3 * t]], c->cell_of[g->tri[3 * t + 1]],
                        c->cell_of[g->tri[3 * t + 2]]};
        int s[3] = {cells[0], cells[1], cells[2]};
        sort3(s);
        if (s[0] == s[1] || s[1] == s[2]) {
            continue; /* collapsed to an edge or a point */
        }
        uint64_t hk = mix64(((uint64_t)s[0] * 0x9e3779b97f4a7c15ULL) ^ mix64((uint64_t)s[1] << 1) ^
                            mix64((uint64_t)s[2] << 33));
        size_t slot = hk & (c->tsize - 1);
        bool seen = false;
        while (c->tri_slot[slot] != 0) {
            if (same_cells(c->kept, c->tri_slot[slot] - 1, s)) {
                seen = true;
                break;
            }
            slot = (slot + 1) & (c->tsize - 1);
        }
        if (!seen) {
            memcpy(c->kept + 3 * c->n_kept, cells, sizeof cells);
            c->tri_slot[slot] = ++c->n_kept;
        }
    }
    return c->n_kept;
}

/* The kept triangles with their used cells renumbered by first use, each cell at the mean of
 * its vertices, converted to glTF axes. */
static jt_status emit_part(const part_geom *g, cluster *c, int max_tri, double h, jt_gltf_part *out,
                           jt_error *err)
{
    int n_t = c->n_kept < max_tri ? c->n_kept : max_tri;
    double *sum = calloc((size_t)c->n_cells * 4 + 4, sizeof *sum);
    int *index = malloc(((size_t)c->n_cells + 1) * sizeof *index);
    out->xyz = malloc(((size_t)c->n_cells + 1) * 3 * sizeof *out->xyz);
    out->tri = malloc((size_t)(n_t > 0 ? n_t : 1) * 3 * sizeof *out->tri);
    if (sum == NULL || index == NULL || out->xyz == NULL || out->tri == NULL) {
        free(sum);
        free(index);
        free(out->xyz);
        free(out->tri);
        out->xyz = NULL;
        out->tri = NULL;
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for a decimated part");
    }
    for (int v = 0; v < g->n_v; v++) {
        double *s = sum + 4 * c->cell_of[v];
        s[0] += g->xyz[3 * v];
        s[1] += g->xyz[3 * v + 1];
        s[2] += g->xyz[3 * v + 2];
        s[3] += 1.0;
    }
    memset(index, 0xff, (size_t)c->n_cells * sizeof *index);
    out->n_vertices = 0;
    for (int t = 0; t < n_t; t++) {
        for (int k = 0; k < 3; k++) {
            int cell = c->kept[3 * t + k];
            if (index[cell] < 0) {
                const double *s = sum + 4 * cell;
                jt_vec3 p = jt_gltf_from_heli((jt_vec3){s[0] / s[3], s[1] / s[3], s[2] / s[3]});
                float *o = out->xyz + 3 * out->n_vertices;
                o[0] = (float)p.x;
                o[1] = (float)p.y;
                o[2] = (float)p.z;
                index[cell] = out->n_vertices++;
            }
            out->tri[3 * t + k] = (uint32_t)index[cell];
        }
    }
    out->n_triangles = n_t;
    out->cell = h;
    free(sum);
    free(index);
    return JT_OK;
}

static jt_status part_start(const jt_mesh *m, int part, jt_gltf_part *out, part_geom *g, cluster *c,
                            jt_error *err)
{
    memset(out, 0, sizeof *out);
    snprintf(out->name, sizeof out->name, "%s", jt_mesh_get_part(m, part)->name);
    jt_status st = part_geom_make(m, part, g, err);
    if (st == JT_OK && (st = cluster_alloc(g, c, err)) != JT_OK) {
        part_geom_free(g);
    }
    out->source_triangles = g->n_t;
    return st;
}


/* The smallest cell size (to 1 %) whose clustering keeps at most share triangles: leaves that
 * clustering in c. The exact mesh when it fits. */
static double fit_share(const part_geom *g, int share, cluster *c)
{
    if (cluster_run(g, 0.0, c) <= share) {
        return 0.0;
    }
    double ext = part_extent(g);
    double lo = ext * H_LO_FRACTION, hi = ext * 1.0001 + 1e-300; /* hi: one cell, nothing left */
    if (cluster_run(g, lo, c) <= share) {
        return lo;
    }
    double best = -1.0; /* the smallest h seen with 1 .. share triangles */
    for (int i = 0; i < BISECT_STEPS_MAX && hi > lo * H_RATIO_STOP; i++) {
        double mid = sqrt(lo * hi);
        int n = cluster_run(g, mid, c);
        if (n <= share) {
            hi = mid;
            if (n > 0) {
                best = mid;
            }
        } else {
            lo = mid;
        }
    }
    /* a count that jumped from above the share to nothing: the finest clustering under it, or,
     * never seen in practice, the first `share` triangles of the finest one above it */
    double h = best > 0.0 ? best : lo;
    cluster_run(g, h, c);
    return h;
}

/* One part clustered: to at most share triangles (the cell size found), or with share <= 0 at
 * the cell size h (0: exact). */
static jt_status decimate_part_at(const jt_mesh *m, int part, int share, double h,
                                  jt_gltf_part *out, jt_error *err)
{
    part_geom g;
    cluster c;
    jt_status st = part_start(m, part, out, &g, &c, err);
    if (st != JT_OK) {
        return st;
    }
    h = h > 0.0 ? h : 0.0;
    int keep = 0;
    if (share > 0) {
        h = fit_share(&g, share, &c);
        keep = share;
    } else {
        keep = cluster_run(&g, h, &c);
    }
    st = emit_part(&g, &c, keep, h, out, err);
    cluster_free(&c);
    part_geom_free(&g);
    return st;
}

static jt_status decimate_part(const jt_mesh *m, int part, int share, jt_gltf_part *out,
                               jt_error *err)
{
    return decimate_part_at(m, part, share, 0.0, out, err);
}

jt_status jt_gltf_cluster_part(const jt_mesh *m, int part, double h, jt_gltf_part *out,
                               jt_error *err)
{
    return decimate_part_at(m, part, 0, h, out, err);
}

/* ---- the budget ------------------------------------------------------------------------------ */

/* Each part's share of max_triangles (0: exact). Water-filling: a part no larger than an equal
 * share of what is left (left / open parts) is kept whole, which never takes more than that
 * equal share, so the rest stays feasible; repeated until no part is that small. The large
 * parts then share what is left in proportion to their triangle counts, MIN_SHARE each at
 * least, so small parts (a mount, a fin) keep their shape and the shares sum to at most
 * max_triangles. */
static void share_budget(const jt_mesh *m, int max_triangles, int *share)
{
    int np = jt_mesh_part_count(m), n_open = np;
    long left = max_triangles, open_total = 0;
    for (int p = 0; p < np; p++) {
        share[p] = -1; /* open */
        open_total += jt_mesh_get_part(m, p)->triangles;
    }
    for (bool changed = true; changed && n_open > 0;) {
        changed = false;
        long equal = left / n_open;
        for (int p = 0; p < np; p++) {
            long n = jt_mesh_get_part(m, p)->triangles;
            if (share[p] < 0 && n <= equal) {
                share[p] = 0;
                left -= n;
                open_total -= n;
                n_open--;
                changed = true;
            }
        }
    }
    long spare = left - (long)MIN_SHARE * n_open;
    for (int p = 0; p < np; p++) {
        if (share[p] < 0) {
            double n = jt_mesh_get_part(m, p)->triangles;
            share[p] = MIN_SHARE + (int)floor((double)spare * n / (double)open_total);
        }
    }
}

jt_status jt_gltf_decimate(const jt_mesh *m, int max_triangles, const char *field,
                           jt_gltf_shape *out, jt_error *err)
{
    memset(out, 0, sizeof *out);
    int np = jt_mesh_part_count(m);
    if (max_triangles < 0 || (max_triangles > 0 && max_triangles < MIN_SHARE * np)) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, field,
                       "a budget of %d triangles for a mesh of %d parts: give 0 (exact) or at "
                       "least %d (%d a part)",
                       max_triangles, np, MIN_SHARE * np, MIN_SHARE);
    }
    int *share = malloc((size_t)np * sizeof *share);
    out->parts = calloc((size_t)np, sizeof *out->parts);
    if (share == NULL || out->parts == NULL) {
        free(share);
        free(out->parts);
        out->parts = NULL;
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %d parts", np);
    }
    if (max_triangles > 0) {
        share_budget(m, max_triangles, share);
    } else {
        memset(share, 0, (size_t)np * sizeof *share);
    }
    jt_status st = JT_OK;
    for (int p = 0; p < np && st == JT_OK; p++) {
        /* NOLINTNEXTLINE(clang-analyzer-core.CallAndMessage): share_budget fills every one of the np parts; the analyser does not know that jt_mesh_part_count gives np again */
        st = decimate_part(m, p, share[p], &out->parts[p], err);
        out->n_parts = p + 1;
        out->triangles += out->parts[p].n_triangles;
        out->source_triangles += out->parts[p].source_triangles;
    }
    free(share);
    if (st != JT_OK) {
        jt_gltf_shape_free(out);
    }
    return st;
}

void jt_gltf_shape_free(jt_gltf_shape *s)
{
    if (s == NULL) {
        return;
    }
    for (int p = 0; p < s->n_parts; p++) {
        free(s->parts[p].xyz);
        free(s->parts[p].tri);
    }
    free(s->parts);
    memset(s, 0, sizeof *s);
}
