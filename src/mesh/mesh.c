/* Meshes: the triangle soup an importer produces becomes an immutable indexed mesh.
 *
 * Design. Vertices are welded by exact position (equality, not a tolerance: two vertices a CAD
 * exporter wrote apart stay apart, and the result does not depend on a threshold), and only to
 * count edges: an edge used by one triangle is open, by more than two non-manifold, and two
 * triangles running an edge the same way are inconsistently oriented. Counting is per part, so
 * two parts touching along a seam stay two closed shells. Degenerate triangles are dropped as
 * they arrive, each kept triangle carrying its facet index in the file, so results can name the
 * facet a user finds in their CAD tool. Welding hashes the exact coordinates and numbers vertices
 * in order of first use; edges are bucketed by their lower vertex: both O(n) and deterministic
 * (no seed, no dependence on a sort's tie order). Sorting corners and edges, the obvious
 * alternative, is O(n log n) and measured three quarters of a 200k-triangle STL's load time. */
#include "mesh/mesh_internal.h"

#include "core/util.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* ---- welding ---- */

static uint64_t hash3(const double *p)
{
    uint64_t h = 0x9e3779b97f4a7c15u;
    for (int k = 0; k < 3; k++) {
        uint64_t b;
        memcpy(&b, &p[k], sizeof b);
        h = (h ^ b) * 0xff51afd7ed558ccdu;
        h ^= h >> 32;
    }
    return h;
}

static bool same3(const double *a, const double *b)
{
    return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
}

/* Open addressing on the exact coordinates; vertices are numbered in order of first use, so
 * the result depends on the file alone (no seed, no sort order). */
static jt_status weld(const mesh_soup *s, jt_mesh *m, jt_error *err)
{
    size_t nc = 3 * (size_t)s->n, size = 16;
    while (size < 2 * nc) {
        size *= 2;
    }
    int *slot = malloc(size * sizeof *slot);
    m->vertices = malloc(nc * 3 * sizeof(double));
    m->triangles = malloc(nc * sizeof(int));
    if (slot == NULL || m->vertices == NULL || m->triangles == NULL) {
        free(slot);
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %d triangles", s->n);
    }
    memset(slot, -1, size * sizeof *slot);
    int nv = 0;
    for (size_t c = 0; c < nc; c++) {
        const double *p = s->xyz + 3 * c;
        size_t h = (size_t)hash3(p) & (size - 1);
        while (slot[h] >= 0 && !same3(m->vertices + 3 * slot[h], p)) {
            h = (h + 1) & (size - 1);
        }
        if (slot[h] < 0) {
            memcpy(m->vertices + 3 * nv, p, 3 * sizeof(double));
            slot[h] = nv++;
        }
        m->triangles[c] = slot[h];
    }
    free(slot);
    m->n_vertices = nv;
    return JT_OK;
}

/* ---- edges ---- */

typedef struct edge_key {
    int part, hi, forward; /* forward: the triangle runs lo -> hi */
} edge_key;

static bool edge_less(const edge_key *x, const edge_key *y)
{
    /* NOLINTNEXTLINE(clang-analyzer-core.UndefinedBinaryOperatorResult): count_edges compares only keys already inserted below fill[lo]; the analyser cannot follow the bucket offsets */
    return x->part != y->part ? x->part < y->part
           : x->hi != y->hi   ? x->hi < y->hi
                              : x->forward < y->forward;
}

/* Classifies the edges from one vertex lo (sorted by part and far end hi). */
static void classify(const edge_key *e, int n, jt_mesh_part *parts)
{
    for (int i = 0; i < n;) {
        int j = i + 1;
        while (j < n && e[j].part == e[i].part && e[j].hi == e[i].hi) {
            j++;
        }
        jt_mesh_part *p = &parts[e[i].part];
        if (j - i == 1) {
            p->open_edges++;
        } else if (j - i > 2) {
            p->nonmanifold_edges++;
        } else if (e[i].forward == e[i + 1].forward) {
            p->misoriented_edges++;
        }
        i = j;
    }
}

/* Buckets the edges by their lower vertex (a counting sort: O(n)); a bucket holds the few
 * edges of one vertex, sorted by insertion. */
static jt_status count_edges(jt_mesh *m, jt_error *err)
{
    int ne = 3 * m->n_triangles, nv = m->n_vertices;
    edge_key *e = malloc((size_t)ne * sizeof *e);
    int *start = calloc((size_t)nv + 1, sizeof *start), *fill = malloc((size_t)nv * sizeof *fill);
    if (e == NULL || start == NULL || fill == NULL) {
        free(e);
        free(start);
        free(fill);
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %d edges", ne);
    }
    for (int c = 0; c < ne; c++) {
        /* NOLINTNEXTLINE(clang-analyzer-core.uninitialized.Assign): weld fills all 3 n corners; the analyser, since the soup moved to mesh_soup.c, follows a weld loop that stops inside a triangle */
        int a = m->triangles[c], b = m->triangles[c - c % 3 + (c + 1) % 3];
        start[(a < b ? a : b) + 1]++;
    }
    for (int v = 0; v < nv; v++) {
        start[v + 1] += start[v];
        fill[v] = start[v];
    }
    for (int c = 0; c < ne; c++) {
        int a = m->triangles[c], b = m->triangles[c - c % 3 + (c + 1) % 3];
        edge_key k = {m->tri_part[c / 3], a < b ? b : a, a < b};
        int lo = a < b ? a : b, i = fill[lo]++;
        while (i > start[lo] && edge_less(&k, &e[i - 1])) {
            e[i] = e[i - 1];
            i--;
        }
        e[i] = k;
    }
    for (int v = 0; v < nv; v++) {
        classify(e + start[v], start[v + 1] - start[v], m->parts);
    }
    free(e);
    free(start);
    free(fill);
    return JT_OK;
}

/* ---- the report ---- */

static void grow_box(jt_vec3 *lo, jt_vec3 *hi, const double *p)
{
    *lo = (jt_vec3){fmin(lo->x, p[0]), fmin(lo->y, p[1]), fmin(lo->z, p[2])};
    *hi = (jt_vec3){fmax(hi->x, p[0]), fmax(hi->y, p[1]), fmax(hi->z, p[2])};
}

/* ---- thin shells ---- */

typedef struct plane_fit {
    double c[3];     /* the surface's first moments, about the part's box centre */
    double s[3][3];  /* its second moments */
    double n[3];     /* the direction it spreads least along */
    double lo, hi;   /* its extent along n */
    double area;
} plane_fit;

static const double *corner(const jt_mesh *m, int t, int k)
{
    return m->vertices + 3 * m->triangles[3 * t + k];
}

static jt_vec3 box_centre(const jt_mesh_part *p)
{
    return jt_vec3_scale(jt_vec3_add(p->bbox_min, p->bbox_max), 0.5);
}

/* The first pass: moments of each part's surface (area-weighted, so that neither the
 * tessellation nor a vertex's count of triangles tilts the fit) about its box centre (no
 * cancellation): int x dA = A s / 3, int x x^T dA = A / 12 (sum_k v_k v_k^T + s s^T), s the
 * corners' sum. */
static void fit_moments(const jt_mesh *m, plane_fit *f)
{
    for (int t = 0; t < m->n_triangles; t++) {
        plane_fit *pf = &f[m->tri_part[t]];
        jt_vec3 o = box_centre(&m->parts[m->tri_part[t]]);
        double v[3][3], s[3] = {0, 0, 0};
        for (int k = 0; k < 3; k++) {
            const double *p = corner(m, t, k);
            v[k][0] = p[0] - o.x;
            v[k][1] = p[1] - o.y;
            v[k][2] = p[2] - o.z;
            for (int i = 0; i < 3; i++) {
                s[i] += v[k][i];
            }
        }
        jt_vec3 e1 = {v[1][0] - v[0][0], v[1][1] - v[0][1], v[1][2] - v[0][2]};
        jt_vec3 e2 = {v[2][0] - v[0][0], v[2][1] - v[0][1], v[2][2] - v[0][2]};
        double area = 0.5 * jt_vec3_norm(jt_vec3_cross(e1, e2));
        pf->area += area;
        for (int i = 0; i < 3; i++) {
            pf->c[i] += area * s[i] / 3.0;
            for (int j = 0; j < 3; j++) {
                double q = v[0][i] * v[0][j] + v[1][i] * v[1][j] + v[2][i] * v[2][j];
                pf->s[i][j] += area * (q + s[i] * s[j]) / 12.0;
            }
        }
    }
}

/* The least-spread direction: the covariance's eigenvector of the smallest eigenvalue. */
static void fit_normals(int n_parts, plane_fit *f)
{
    for (int p = 0; p < n_parts; p++) {
        double cov[3][3], eval[3], evec[3][3];
        double w = f[p].area > 0 ? 1.0 / f[p].area : 0.0;
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                cov[i][j] = f[p].s[i][j] * w - f[p].c[i] * w * f[p].c[j] * w;
            }
        }
        mesh_sym3_eigen(cov, eval, evec);
        for (int i = 0; i < 3; i++) {
            f[p].n[i] = evec[i][0];
        }
        f[p].lo = INFINITY;
        f[p].hi = -INFINITY;
    }
}

/* Each part's thickness, and whether it is flat: within 1e-6 of the larger of its size and its
 * distance from the origin of a plane. The floor is float rounding (assimp reads coordinates as
 * float: 6e-8 of their size) with room for node transforms; no solid a clearance check meets is
 * a millionth as thick as it is long (a 10 m helicopter: 10 um). An open part is a thin shell
 * whatever its shape: it bounds no volume. */
static jt_status mark_thin_shells(jt_mesh *m)
{
    plane_fit *f = calloc((size_t)m->n_parts, sizeof *f);
    if (f == NULL) {
        return JT_ERR_NOMEM;
    }
    fit_moments(m, f);
    fit_normals(m->n_parts, f);
    for (int t = 0; t < m->n_triangles; t++) {
        plane_fit *pf = &f[m->tri_part[t]];
        for (int k = 0; k < 3; k++) {
            const double *v = corner(m, t, k);
            double h = pf->n[0] * v[0] + pf->n[1] * v[1] + pf->n[2] * v[2];
            pf->lo = fmin(pf->lo, h);
            pf->hi = fmax(pf->hi, h);
        }
    }
    for (int p = 0; p < m->n_parts; p++) {
        jt_mesh_part *mp = &m->parts[p];
        jt_vec3 d = jt_vec3_sub(mp->bbox_max, mp->bbox_min);
        double size = fmax(d.x, fmax(d.y, d.z));
        double far = fmax(jt_vec3_norm(mp->bbox_min), jt_vec3_norm(mp->bbox_max));
        mp->thickness = mp->triangles > 0 ? fmax(f[p].hi - f[p].lo, 0.0) : 0.0;
        mp->flat = mp->triangles > 0 && mp->thickness <= 1e-6 * fmax(size, far);
        mp->thin_shell = mp->flat || mp->open_edges > 0;
    }
    free(f);
    return JT_OK;
}

void mesh_fill_report(jt_mesh *m, const jt_mesh_opts *opts)
{
    jt_mesh_report *r = &m->report;
    const jt_vec3 empty_lo = {INFINITY, INFINITY, INFINITY}, empty_hi = {-INFINITY, -INFINITY, -INFINITY};
    r->bbox_min = empty_lo;
    r->bbox_max = empty_hi;
    for (int i = 0; i < m->n_parts; i++) {
        m->parts[i].bbox_min = empty_lo;
        m->parts[i].bbox_max = empty_hi;
    }
    for (int t = 0; t < m->n_triangles; t++) {
        jt_mesh_part *p = &m->parts[m->tri_part[t]];
        for (int k = 0; k < 3; k++) {
            grow_box(&p->bbox_min, &p->bbox_max, m->vertices + 3 * m->triangles[3 * t + k]);
        }
    }
    for (int i = 0; i < m->n_parts; i++) {
        if (m->parts[i].triangles == 0) { /* all dropped: a box of nothing, not of infinities */
            m->parts[i].bbox_min = m->parts[i].bbox_max = (jt_vec3){0, 0, 0};
        }
    }
    r->triangles = m->n_triangles;
    r->vertices = m->n_vertices;
    r->parts = m->n_parts;
    for (int i = 0; i < m->n_parts; i++) {
        const jt_mesh_part *p = &m->parts[i];
        bool new_file = true;
        for (int j = 0; j < i; j++) {
            new_file = new_file && strcmp(m->parts[j].path, p->path) != 0;
        }
        r->files += new_file;
        r->degenerate += p->degenerate;
        r->ignored += p->ignored;
        r->open_edges += p->open_edges;
        r->nonmanifold_edges += p->nonmanifold_edges;
        r->misoriented_edges += p->misoriented_edges;
        if (p->triangles > 0) {
            grow_box(&r->bbox_min, &r->bbox_max, (const double[3]){p->bbox_min.x, p->bbox_min.y, p->bbox_min.z});
            grow_box(&r->bbox_min, &r->bbox_max, (const double[3]){p->bbox_max.x, p->bbox_max.y, p->bbox_max.z});
        }
    }
    jt_vec3 d = jt_vec3_sub(r->bbox_max, r->bbox_min);
    r->largest_extent = fmax(d.x, fmax(d.y, d.z));
    r->units_suspect = !(r->largest_extent >= 0.1 && r->largest_extent <= 100.0);
    const char *path = m->parts[0].path;
    if (r->units_suspect) {
        jt_warn(&opts->sink, path, 0, "", "the mesh is %.6g m across: outside 0.1-100 m, so its "
                "units are likely wrong (a 15 m helicopter given in mm is 15000 m); set the scale",
                r->largest_extent);
    }
    for (int i = 0; i < m->n_parts; i++) {
        const jt_mesh_part *p = &m->parts[i];
        if (p->degenerate > 0) {
            jt_warn(&opts->sink, p->path, 0, p->name, "%d degenerate triangles dropped",
                    p->degenerate);
        }
        if (p->nonmanifold_edges > 0 || p->misoriented_edges > 0) {
            jt_warn(&opts->sink, p->path, 0, p->name,
                    "%d non-manifold and %d inconsistently oriented edges", p->nonmanifold_edges,
                    p->misoriented_edges);
        }
    }
}

jt_status mesh_from_soup(mesh_soup *s, const jt_mesh_opts *opts, jt_mesh **out, jt_error *err)
{
    *out = NULL;
    if (s->n == 0) {
        const char *path = s->n_parts > 0 ? s->parts[0].path : "";
        int dropped = s->n_parts > 0 ? s->parts[0].degenerate : 0;
        mesh_soup_free(s);
        return jt_fail(err, JT_ERR_INPUT, path, 0, "", "the mesh has no triangles (%d degenerate "
                       "dropped)", dropped);
    }
    jt_mesh *m = calloc(1, sizeof *m);
    if (m == NULL) {
        mesh_soup_free(s);
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for a mesh");
    }
    m->n_triangles = s->n;
    m->n_parts = s->n_parts;
    m->parts = s->parts;
    m->tri_part = s->part;
    m->tri_facet = s->facet;
    s->parts = NULL;
    s->part = s->facet = NULL;
    jt_status st = weld(s, m, err);
    mesh_soup_free(s);
    if (st == JT_OK) {
        st = count_edges(m, err);
    }
    if (st == JT_OK) {
        st = bvh_build(m->vertices, m->triangles, m->tri_part, m->n_triangles, m->n_parts,
                       &m->tree, err);
    }
    if (st == JT_OK) {
        mesh_fill_report(m, opts);
        st = mark_thin_shells(m) == JT_OK ? JT_OK : jt_fail(err, JT_ERR_NOMEM, "", 0, "",
                                                            "no memory for %d parts", m->n_parts);
    }
    if (st != JT_OK) {
        jt_mesh_destroy(m);
        return st;
    }
    *out = m;
    return JT_OK;
}

/* ---- public ---- */

jt_mesh_opts jt_mesh_opts_default(void) { return (jt_mesh_opts){.scale = 1.0}; }

jt_status jt_mesh_load_sources(const jt_mesh_source *src, int n, const jt_mesh_opts *opts,
                               jt_mesh **out, jt_error *err)
{
    jt_mesh_opts def = jt_mesh_opts_default();
    opts = opts != NULL ? opts : &def;
    *out = NULL;
    if (n <= 0 || !(opts->scale > 0) || !isfinite(opts->scale)) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "", "expected at least one file and a positive "
                       "scale, got %d files, scale %g", n, opts->scale);
    }
    mesh_soup s = {0};
    for (int i = 0; i < n; i++) {
        double scale = src[i].scale > 0 ? src[i].scale : opts->scale;
        int before = s.n, dropped = 0;
        jt_status st = mesh_import(&src[i], scale, &s, err);
        for (int k = 0; k < s.n_parts; k++) {
            dropped += strcmp(s.parts[k].path, src[i].path) == 0 ? s.parts[k].degenerate : 0;
        }
        if (st == JT_OK && s.n == before) {
            st = jt_fail(err, JT_ERR_INPUT, src[i].path, 0, "", "the mesh has no triangles (%d "
                         "degenerate dropped)", dropped);
        }
        if (st != JT_OK) {
            mesh_soup_free(&s);
            return st;
        }
    }
    return mesh_from_soup(&s, opts, out, err);
}

jt_status jt_mesh_from_arrays(const double *xyz, int n_vertices, const int *tri, int n_triangles,
                              const int *tri_part, const char *const *part_names, int n_parts,
                              const jt_mesh_opts *opts, jt_mesh **out, jt_error *err)
{
    jt_mesh_opts def = jt_mesh_opts_default();
    opts = opts != NULL ? opts : &def;
    *out = NULL;
    if (xyz == NULL || tri == NULL || n_vertices <= 0 || n_triangles <= 0 || n_parts < 1 ||
        (n_parts > 1 && tri_part == NULL)) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "", "expected vertices, triangles and at least "
                       "one part, got %d vertices, %d triangles, %d parts", n_vertices,
                       n_triangles, n_parts);
    }
    mesh_soup s = {0};
    jt_status st = JT_OK;
    for (int i = 0; i < n_parts && st == JT_OK; i++) {
        char name[32];
        snprintf(name, sizeof name, "part%d", i);
        if (mesh_soup_part(&s, part_names != NULL ? part_names[i] : name, "(arrays)") != i) {
            st = jt_fail(err, JT_ERR_INPUT, "", 0, "parts", "part %d: no memory or a repeated "
                         "name", i);
        }
    }
    for (int i = 0; i < n_triangles && st == JT_OK; i++) {
        int part = tri_part != NULL ? tri_part[i] : 0;
        jt_vec3 p[3];
        for (int k = 0; k < 3 && st == JT_OK; k++) {
            int v = tri[3 * i + k];
            if (v < 0 || v >= n_vertices || part < 0 || part >= n_parts) {
                st = jt_fail(err, JT_ERR_INPUT, "", 0, "triangles", "triangle %d: vertex %d of "
                             "%d or part %d of %d is out of range", i, v, n_vertices, part,
                             n_parts);
                break;
            }
            p[k] = jt_vec3_make(xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2]);
            if (!isfinite(p[k].x) || !isfinite(p[k].y) || !isfinite(p[k].z) ||
                fmax(fabs(p[k].x), fmax(fabs(p[k].y), fabs(p[k].z))) > 1e6) {
                st = jt_fail(err, JT_ERR_INPUT, "", 0, "vertices", "vertex %d: (%g, %g, %g) is "
                             "not finite or beyond 1e6 m", v, p[k].x, p[k].y, p[k].z);
            }
        }
        if (st == JT_OK) {
            st = mesh_soup_add(&s, part, i, p, err);
        }
    }
    if (st != JT_OK) {
        mesh_soup_free(&s);
        return st;
    }
    return mesh_from_soup(&s, opts, out, err);
}

jt_status jt_mesh_load(const char *path, const jt_mesh_opts *opts, jt_mesh **out, jt_error *err)
{
    jt_mesh_source src = {.path = path};
    return jt_mesh_load_sources(&src, 1, opts, out, err);
}

/* ---- a part replaced ---- */

/* The new mesh's arrays: base's vertices, then piece's; base's triangles but part's (keep[i]
 * their new index, -1 gone), then piece's. */
static jt_status replace_arrays(const jt_mesh *a, int part, const jt_mesh *b, int *keep, jt_mesh *m,
                                jt_error *err)
{
    int n_keep = 0;
    for (int i = 0; i < a->n_triangles; i++) {
        keep[i] = a->tri_part[i] == part ? -1 : n_keep++;
    }
    m->n_vertices = a->n_vertices + b->n_vertices;
    m->n_triangles = n_keep + b->n_triangles;
    m->n_parts = a->n_parts;
    m->vertices = malloc(sizeof *m->vertices * 3 * (size_t)m->n_vertices);
    m->triangles = malloc(sizeof *m->triangles * 3 * (size_t)m->n_triangles);
    m->tri_part = malloc(sizeof *m->tri_part * (size_t)m->n_triangles);
    m->tri_facet = malloc(sizeof *m->tri_facet * (size_t)m->n_triangles);
    m->parts = malloc(sizeof *m->parts * (size_t)m->n_parts);
    if (!m->vertices || !m->triangles || !m->tri_part || !m->tri_facet || !m->parts) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for a mesh");
    }
    memcpy(m->vertices, a->vertices, sizeof *a->vertices * 3 * (size_t)a->n_vertices);
    memcpy(m->vertices + 3 * (size_t)a->n_vertices, b->vertices,
           sizeof *b->vertices * 3 * (size_t)b->n_vertices);
    for (int i = 0; i < a->n_triangles; i++) {
        if (keep[i] >= 0) {
            memcpy(m->triangles + 3 * (size_t)keep[i], a->triangles + 3 * (size_t)i,
                   3 * sizeof(int));
            m->tri_part[keep[i]] = a->tri_part[i];
            m->tri_facet[keep[i]] = a->tri_facet[i];
        }
    }
    for (int j = 0; j < b->n_triangles; j++) {
        for (int c = 0; c < 3; c++) {
            m->triangles[3 * (size_t)(n_keep + j) + c] = a->n_vertices + b->triangles[3 * j + c];
        }
        m->tri_part[n_keep + j] = part;
        m->tri_facet[n_keep + j] = b->tri_facet[j];
    }
    memcpy(m->parts, a->parts, sizeof *a->parts * (size_t)a->n_parts);
    jt_mesh_part p = b->parts[0];
    memcpy(p.name, a->parts[part].name, sizeof p.name);
    m->parts[part] = p;
    return JT_OK;
}

jt_status jt_mesh_replace_part(const jt_mesh *base, int part, const jt_mesh *piece, jt_mesh **out,
                               jt_error *err)
{
    *out = NULL;
    if (part < 0 || part >= base->n_parts || piece->n_parts != 1) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "",
                       "expected a part of the mesh (0 to %d) and a "
                       "piece of one part, got part %d and %d parts",
                       base->n_parts - 1, part, piece->n_parts);
    }
    jt_mesh *m = calloc(1, sizeof *m);
    int *keep = malloc(sizeof *keep * (size_t)(base->n_triangles > 0 ? base->n_triangles : 1));
    jt_status st = m != NULL && keep != NULL
                       ? replace_arrays(base, part, piece, keep, m, err)
                       : jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for a mesh");
    st = st == JT_OK ? bvh_splice(&base->tree, &piece->tree, part, keep,
                                  m->n_triangles - piece->n_triangles, base->n_triangles,
                                  piece->n_triangles, &m->tree, err)
                     : st;
    free(keep);
    if (st != JT_OK) {
        jt_mesh_destroy(m);
        return st;
    }
    /* base's and piece's warnings were given; the parts' shells are theirs, copied */
    jt_mesh_opts quiet = jt_mesh_opts_default();
    mesh_fill_report(m, &quiet);
    *out = m;
    return JT_OK;
}

void jt_mesh_destroy(jt_mesh *m)
{
    if (m == NULL) {
        return;
    }
    free(m->vertices);
    free(m->triangles);
    free(m->tri_part);
    free(m->tri_facet);
    free(m->parts);
    bvh_free(&m->tree);
    free(m);
}

const jt_mesh_report *jt_mesh_get_report(const jt_mesh *m) { return &m->report; }
int jt_mesh_part_count(const jt_mesh *m) { return m->n_parts; }
const jt_mesh_part *jt_mesh_get_part(const jt_mesh *m, int i)
{
    return i >= 0 && i < m->n_parts ? &m->parts[i] : NULL;
}
int jt_mesh_vertex_count(const jt_mesh *m) { return m->n_vertices; }
const double *jt_mesh_vertices(const jt_mesh *m) { return m->vertices; }
int jt_mesh_triangle_count(const jt_mesh *m) { return m->n_triangles; }
const int *jt_mesh_triangles(const jt_mesh *m) { return m->triangles; }
int jt_mesh_triangle_part(const jt_mesh *m, int i) { return m->tri_part[i]; }
int jt_mesh_triangle_facet(const jt_mesh *m, int i) { return m->tri_facet[i]; }
jt_vec3 jt_mesh_vertex(const jt_mesh *m, int v)
{
    const double *p = m->vertices + 3 * v;
    return (jt_vec3){p[0], p[1], p[2]};
}
