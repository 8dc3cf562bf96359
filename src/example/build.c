/* A builder of closed triangle shells for generated geometry. Generators push vertices and
 * triangles; mb_end_shell fixes each shell's orientation from the sign of its volume, so the
 * generators need not reason about which way a ring runs in which frame. */
#include "example/example_impl.h"

#include "core/util.h"

#include <stdlib.h>
#include <string.h>

void mb_init(mesh_builder *b, jt_error *err)
{
    memset(b, 0, sizeof *b);
    b->err = err;
    b->n_parts = 0;
}

void mb_free(mesh_builder *b)
{
    free(b->xyz);
    free(b->tri);
    free(b->tri_part);
    memset(b, 0, sizeof *b);
}

void mb_part(mesh_builder *b, const char *name)
{
    if (b->status != JT_OK) {
        return;
    }
    if (b->n_parts >= (int)(sizeof b->names / sizeof b->names[0])) {
        b->status = jt_fail(b->err, JT_ERR_INTERNAL, "", 0, name, "more than %d parts",
                            (int)(sizeof b->names / sizeof b->names[0]));
        return;
    }
    b->names[b->n_parts++] = name;
    b->shell_first_tri = b->n_triangles;
}

int mb_vertex(mesh_builder *b, jt_vec3 p)
{
    if (b->status == JT_OK && b->n_vertices == b->cap_vertices) {
        int cap = 3 * b->cap_vertices;
        b->status = jt_grow((void **)&b->xyz, &cap, 3 * (b->n_vertices + 1), sizeof(double),
                            b->err);
        b->cap_vertices = cap / 3;
    }
    if (b->status != JT_OK) {
        return 0;
    }
    double *v = b->xyz + 3 * b->n_vertices;
    v[0] = p.x;
    v[1] = p.y;
    v[2] = p.z;
    return b->n_vertices++;
}

void mb_triangle(mesh_builder *b, int a, int c, int d)
{
    if (b->status == JT_OK && b->n_triangles == b->cap_triangles) {
        int cap3 = 3 * b->cap_triangles, cap1 = b->cap_triangles;
        b->status = jt_grow((void **)&b->tri, &cap3, 3 * (b->n_triangles + 1), sizeof(int),
                            b->err);
        if (b->status == JT_OK) {
            b->status = jt_grow((void **)&b->tri_part, &cap1, b->n_triangles + 1, sizeof(int),
                                b->err);
        }
        b->cap_triangles = cap3 / 3 < cap1 ? cap3 / 3 : cap1;
    }
    if (b->status != JT_OK) {
        return;
    }
    int *t = b->tri + 3 * b->n_triangles;
    t[0] = a;
    t[1] = c;
    t[2] = d;
    b->tri_part[b->n_triangles++] = b->n_parts - 1;
}

void mb_end_shell(mesh_builder *b)
{
    if (b->status != JT_OK || b->shell_first_tri == b->n_triangles) {
        return;
    }
    const double *o = b->xyz + 3 * b->tri[3 * b->shell_first_tri];
    double vol = 0.0;
    for (int i = b->shell_first_tri; i < b->n_triangles; i++) {
        const int *t = b->tri + 3 * i;
        jt_vec3 p[3];
        for (int k = 0; k < 3; k++) {
            const double *v = b->xyz + 3 * t[k];
            p[k] = jt_vec3_make(v[0] - o[0], v[1] - o[1], v[2] - o[2]);
        }
        vol += jt_vec3_dot(p[0], jt_vec3_cross(p[1], p[2]));
    }
    if (vol < 0.0) {
        for (int i = b->shell_first_tri; i < b->n_triangles; i++) {
            int *t = b->tri + 3 * i;
            int s = t[1];
            t[1] = t[2];
            t[2] = s;
        }
    }
    b->shell_first_tri = b->n_triangles;
}

void mb_nomem(mesh_builder *b, const char *what)
{
    if (b->status == JT_OK) {
        b->status = jt_fail(b->err, JT_ERR_NOMEM, "", 0, "", "no memory for %s", what);
    }
}

/* Closes a ring with a fan to an extra vertex (the apex, or the ring's centroid). */
static void close_end(mesh_builder *b, int first, int m, const jt_vec3 *tip, bool flip)
{
    if (b->status != JT_OK) { /* the ring may not be there */
        return;
    }
    jt_vec3 c = {0, 0, 0};
    if (tip != NULL) {
        c = *tip;
    } else {
        for (int i = 0; i < m; i++) {
            const double *v = b->xyz + 3 * (first + i);
            c = jt_vec3_add(c, jt_vec3_make(v[0], v[1], v[2]));
        }
        c = jt_vec3_scale(c, 1.0 / m);
    }
    int ci = mb_vertex(b, c);
    for (int i = 0; i < m; i++) {
        int j = (i + 1) % m;
        if (flip) {
            mb_triangle(b, ci, first + j, first + i);
        } else {
            mb_triangle(b, ci, first + i, first + j);
        }
    }
}

void mb_loft(mesh_builder *b, const jt_vec3 *pts, int n_rings, int m, const jt_vec3 *tip0,
             const jt_vec3 *tip1)
{
    int first = b->n_vertices;
    for (int k = 0; k < n_rings * m; k++) {
        mb_vertex(b, pts[k]);
    }
    for (int k = 0; k + 1 < n_rings; k++) {
        int r0 = first + k * m, r1 = r0 + m;
        for (int i = 0; i < m; i++) {
            int j = (i + 1) % m;
            mb_triangle(b, r0 + i, r0 + j, r1 + i);
            mb_triangle(b, r0 + j, r1 + j, r1 + i);
        }
    }
    /* the two ends wind opposite ways to agree with the quads between them */
    close_end(b, first, m, tip0, true);
    close_end(b, first + (n_rings - 1) * m, m, tip1, false);
    mb_end_shell(b);
}

/* Two unit vectors completing the unit axis a to an orthonormal set. */
static void perpendiculars(jt_vec3 a, jt_vec3 *u, jt_vec3 *v)
{
    jt_vec3 t = fabs(a.x) < 0.9 ? jt_vec3_make(1, 0, 0) : jt_vec3_make(0, 1, 0);
    *u = jt_vec3_normalize(jt_vec3_cross(a, t));
    *v = jt_vec3_cross(a, *u);
}

void mb_cylinder(mesh_builder *b, jt_vec3 p0, jt_vec3 p1, double r, int m)
{
    jt_vec3 a = jt_vec3_normalize(jt_vec3_sub(p1, p0)), u, v;
    perpendiculars(a, &u, &v);
    jt_vec3 *pts = malloc(2 * (size_t)m * sizeof *pts);
    if (pts == NULL) {
        mb_nomem(b, "a cylinder");
        return;
    }
    for (int k = 0; k < 2; k++) {
        for (int i = 0; i < m; i++) {
            double t = 2.0 * JT_PI * i / m;
            jt_vec3 off = jt_vec3_add(jt_vec3_scale(u, r * cos(t)), jt_vec3_scale(v, r * sin(t)));
            pts[k * m + i] = jt_vec3_add(k == 0 ? p0 : p1, off);
        }
    }
    mb_loft(b, pts, 2, m, NULL, NULL);
    free(pts);
}

void mb_box(mesh_builder *b, jt_vec3 lo, jt_vec3 hi)
{
    int v[8];
    for (int k = 0; k < 8; k++) {
        v[k] = mb_vertex(b, jt_vec3_make(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y,
                                         k & 4 ? hi.z : lo.z));
    }
    /* each face's corners in a cycle; mb_end_shell settles the direction */
    static const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                    {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (int f = 0; f < 6; f++) {
        mb_triangle(b, v[faces[f][0]], v[faces[f][1]], v[faces[f][2]]);
        mb_triangle(b, v[faces[f][0]], v[faces[f][2]], v[faces[f][3]]);
    }
    mb_end_shell(b);
}

jt_status mb_finish(mesh_builder *b, jt_mesh **out)
{
    jt_status st = b->status;
    if (st == JT_OK) {
        st = jt_mesh_from_arrays(b->xyz, b->n_vertices, b->tri, b->n_triangles, b->tri_part,
                                 b->names, b->n_parts, NULL, out, b->err);
    }
    mb_free(b);
    return st;
}

int example_count(int base, double factor, int lo, int mult)
{
    int n = (int)lround(base * factor);
    n = mult * (int)lround((double)n / mult);
    return n < lo ? lo : n;
}

jt_example_opts jt_example_opts_default(void)
{
    return (jt_example_opts){.resolution = 1.0, .store_resolution = 1.0, .shell_density = 12.0,
                             .fuel_density = 800.0};
}

/* A refinement factor: 0 takes the default; beyond 8 the helicopter passes 14 million triangles,
 * more than any clearance run needs. */
static jt_status check_factor(double *v, double dflt, const char *field, jt_error *err)
{
    if (*v == 0.0) {
        *v = dflt;
    } else if (!(*v > 0.0 && *v <= 8.0)) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, field, "expected a factor in (0, 8] (0 for the "
                       "default %g), found %g", dflt, *v);
    }
    return JT_OK;
}

static jt_status check_density(double *v, double dflt, const char *field, const char *unit,
                               jt_error *err)
{
    if (*v == 0.0) {
        *v = dflt;
    } else if (!(*v > 0.0 && isfinite(*v))) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, field, "expected a finite density > 0 %s (0 "
                       "for the default %g), found %g", unit, dflt, *v);
    }
    return JT_OK;
}

jt_status example_opts(const jt_example_opts *opts, jt_example_opts *out, jt_error *err)
{
    jt_example_opts d = jt_example_opts_default();
    *out = opts != NULL ? *opts : d;
    /* zero fields take their defaults, as in jt_mesh_source */
    jt_status st = check_factor(&out->resolution, d.resolution, "resolution", err);
    if (st == JT_OK) {
        st = check_factor(&out->store_resolution, d.store_resolution, "store_resolution", err);
    }
    if (st == JT_OK) {
        st = check_density(&out->shell_density, d.shell_density, "shell_density", "kg/m2", err);
    }
    if (st == JT_OK) {
        st = check_density(&out->fuel_density, d.fuel_density, "fuel_density", "kg/m3", err);
    }
    if (st == JT_OK && (out->side < JT_EXAMPLE_RIGHT || out->side > JT_EXAMPLE_BOTH)) {
        st = jt_fail(err, JT_ERR_INPUT, "", 0, "side", "expected JT_EXAMPLE_RIGHT, _LEFT or "
                     "_BOTH, found %d", (int)out->side);
    }
    return st;
}
