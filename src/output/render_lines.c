/* Hidden-line wireframes of posed meshes through a pinhole camera with distortion.
 *
 * Design: a wireframe of every triangle of a 226k-triangle helicopter is a grey blot, so only
 * the edges that carry shape are drawn: creases (faces turning by more than the feature angle),
 * open boundaries, non-manifold edges, and the silhouettes of the view (one face towards the
 * camera, the other away). Hidden lines are removed with a depth buffer, the robust and simple
 * choice at image resolution (an analytic hidden-line algorithm on 226k triangles is neither):
 * all triangles of all bodies are rasterised into a buffer of view depth z_cam, then each edge
 * is cut into pieces about a pixel long in 3D and a piece is drawn when it is no deeper than
 * the buffer, allowing a small tolerance, at its pixel or one of its 8 neighbours (a sample
 * lies on its own faces, and at a silhouette or on a steep face the pixel next to it holds the
 * farther surface). Depth is interpolated as 1/z, which is linear in the image of a pinhole.
 * The buffer is of the undistorted (ideal) pinhole image, since lens distortion only moves
 * pixels without changing what is in front of what; it covers what the distorted image shows.
 * Near-plane clipping: triangles and edges are cut at z_cam = near before projecting, so
 * geometry behind the camera never wraps around through infinity. Faces turned away from the
 * camera are left out of the buffer for closed, consistently oriented parts: they are hidden
 * anyway when the camera is outside, and when it is inside (a flight-test camera in a fairing
 * that is part of the mesh) they must not blind it; parts that are open or badly oriented are
 * two-sided, since which side is out is not known. */
#include "output/render_impl.h"

#include <cairo.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

const jt_render_rgb jt_render_heli_colour = {0.0, 0.85, 1.0};  /* cyan */
const jt_render_rgb jt_render_store_colour = {1.0, 0.45, 0.0}; /* orange */
const double jt_render_heli_width = 1.4, jt_render_store_width = 2.0;
const double jt_render_feature_angle = 30.0 * JT_DEG;

/* ---- edges ---------------------------------------------------------------------------------- */

typedef struct half_edge {
    int a, b; /* a < b */
    int tri;
    bool forward; /* the triangle runs a -> b */
} half_edge;

static int cmp_half(const void *pa, const void *pb)
{
    const half_edge *x = pa, *y = pb;
    if (x->a != y->a) {
        return x->a < y->a ? -1 : 1;
    }
    if (x->b != y->b) {
        return x->b < y->b ? -1 : 1;
    }
    return (x->tri > y->tri) - (x->tri < y->tri); /* deterministic whatever qsort does */
}

static jt_vec3 tri_normal(const double *xyz, const int *t)
{
    jt_vec3 p[3];
    for (int k = 0; k < 3; k++) {
        p[k] = jt_vec3_make(xyz[3 * t[k]], xyz[3 * t[k] + 1], xyz[3 * t[k] + 2]);
    }
    return jt_vec3_normalize(jt_vec3_cross(jt_vec3_sub(p[1], p[0]), jt_vec3_sub(p[2], p[0])));
}

/* Fills edge k from the run h[0..count) of half-edges sharing one vertex pair. */
static void make_edge(jt_render_edges *e, int k, const half_edge *h, int count, const double *xyz,
                      const int *tri, double cos_feature)
{
    e->v[k][0] = h[0].a;
    e->v[k][1] = h[0].b;
    e->nrm[k][0] = tri_normal(xyz, tri + 3 * h[0].tri);
    e->nrm[k][1] = jt_vec3_make(0, 0, 0);
    if (count != 2) {
        e->always[k] = true; /* open or non-manifold */
        return;
    }
    jt_vec3 n1 = tri_normal(xyz, tri + 3 * h[1].tri);
    /* consistent winding runs the shared edge in opposite directions; when both faces run it
     * the same way one of them is inside out: flip it so the pair agrees */
    e->nrm[k][1] = h[0].forward != h[1].forward ? n1 : jt_vec3_scale(n1, -1.0);
    e->always[k] = jt_vec3_dot(e->nrm[k][0], e->nrm[k][1]) < cos_feature;
}

/* One-sided parts: closed and consistently oriented, outward or inside out by the sign of the
 * volume they enclose (the divergence theorem: sum of p0 . (p1 x p2) / 6 over the faces). */
static jt_status part_culling(const jt_mesh *m, jt_render_edges *e, jt_error *err)
{
    int np = jt_mesh_part_count(m), nt = jt_mesh_triangle_count(m);
    double *vol = calloc((size_t)np + 1, sizeof *vol);
    e->cull = calloc((size_t)np + 1, sizeof *e->cull);
    if (vol == NULL || e->cull == NULL) {
        free(vol);
        jt_render_edges_free(e);
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %d parts", np);
    }
    e->n_parts = np;
    const int *tri = jt_mesh_triangles(m);
    for (int i = 0; i < nt; i++) {
        jt_vec3 p0 = jt_mesh_vertex(m, tri[3 * i]), p1 = jt_mesh_vertex(m, tri[3 * i + 1]);
        jt_vec3 p2 = jt_mesh_vertex(m, tri[3 * i + 2]);
        vol[jt_mesh_triangle_part(m, i)] += jt_vec3_dot(p0, jt_vec3_cross(p1, p2)) / 6.0;
    }
    for (int k = 0; k < np; k++) {
        const jt_mesh_part *p = jt_mesh_get_part(m, k);
        bool closed = p->open_edges == 0 && p->nonmanifold_edges == 0 && p->misoriented_edges == 0;
        e->cull[k] = !closed || vol[k] == 0.0 ? 0 : (vol[k] > 0.0 ? 1 : -1);
    }
    free(vol);
    return JT_OK;
}

jt_status jt_render_edges_build(const jt_mesh *m, double feature_angle, jt_render_edges *out,
                                jt_error *err)
{
    *out = (jt_render_edges){0};
    int nt = jt_mesh_triangle_count(m);
    const int *tri = jt_mesh_triangles(m);
    const double *xyz = jt_mesh_vertices(m);
    half_edge *h = malloc(3 * (size_t)nt * sizeof *h + 1);
    if (h == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %d triangles' edges", nt);
    }
    for (int i = 0; i < nt; i++) {
        for (int k = 0; k < 3; k++) {
            int a = tri[3 * i + k], b = tri[3 * i + (k + 1) % 3];
            h[3 * i + k] = (half_edge){a < b ? a : b, a < b ? b : a, i, a < b};
        }
    }
    size_t nh = 3 * (size_t)nt;
    qsort(h, nh, sizeof *h, cmp_half);
    int ne = 0;
    for (size_t i = 0; i < nh; i++) {
        ne += i == 0 || h[i].a != h[i - 1].a || h[i].b != h[i - 1].b;
    }
    out->v = malloc((size_t)ne * sizeof *out->v + 1);
    out->nrm = malloc((size_t)ne * sizeof *out->nrm + 1);
    out->always = malloc((size_t)ne * sizeof *out->always + 1);
    if (out->v == NULL || out->nrm == NULL || out->always == NULL) {
        free(h);
        jt_render_edges_free(out);
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %d edges", ne);
    }
    double cos_feature = cos(feature_angle);
    for (size_t i = 0, k = 0; i < nh; k++) {
        size_t j = i + 1;
        while (j < nh && h[j].a == h[i].a && h[j].b == h[i].b) {
            j++;
        }
        make_edge(out, (int)k, h + i, (int)(j - i), xyz, tri, cos_feature);
        i = j;
    }
    out->n = ne;
    free(h);
    return part_culling(m, out, err);
}

void jt_render_edges_free(jt_render_edges *e)
{
    free(e->v);
    free(e->nrm);
    free(e->always);
    free(e->cull);
    *e = (jt_render_edges){0};
}

/* ---- the depth buffer --------------------------------------------------------------------- */

typedef struct zbuf {
    int w, h;
    double ox, oy; /* ideal pixel coordinates of the buffer's corner */
    float *z;      /* view depth, m; FLT_MAX where nothing is */
} zbuf;

/* The undistorted normalised radius whose distorted radius is rd (bisection on the monotonic
 * part of the polynomial; rd beyond its reach gives the fold radius). */
static double undistort_radius(const jt_camera *c, double rd)
{
    double hi = isinf(c->r2_max) ? fmax(1.0, 2.0 * rd) : sqrt(c->r2_max), lo = 0.0;
    while (isinf(c->r2_max) && hi * (1.0 + c->k1 * hi * hi + c->k2 * hi * hi * hi * hi) < rd) {
        hi *= 2.0; /* k1, k2 >= 0 here: grows without bound */
    }
    for (int it = 0; it < 60; it++) {
        double r = 0.5 * (lo + hi), r2 = r * r;
        if (r * (1.0 + c->k1 * r2 + c->k2 * r2 * r2) < rd) {
            lo = r;
        } else {
            hi = r;
        }
    }
    return 0.5 * (lo + hi);
}

/* The buffer covers the ideal image of every pixel of the distorted one: the undistorted
 * positions of border points, with 2 pixels to spare, at most 3 image sizes each way. */
static jt_status zbuf_make(const jt_camera *c, zbuf *b, jt_error *err)
{
    double x0 = 0, x1 = c->width, y0 = 0, y1 = c->height;
    for (int i = 0; i <= 16; i++) {
        for (int side = 0; side < 4; side++) {
            double f = i / 16.0;
            double u = side < 2 ? f * c->width : (side == 2 ? 0 : c->width);
            double v = side < 2 ? (side == 0 ? 0 : c->height) : f * c->height;
            double xd = (u - c->cx) / c->fx, yd = (v - c->cy) / c->fy, rd = hypot(xd, yd);
            double k = rd > 0 ? undistort_radius(c, rd) / rd : 1.0;
            x0 = fmin(x0, c->cx + c->fx * k * xd);
            x1 = fmax(x1, c->cx + c->fx * k * xd);
            y0 = fmin(y0, c->cy + c->fy * k * yd);
            y1 = fmax(y1, c->cy + c->fy * k * yd);
        }
    }
    x0 = fmax(x0, -1.0 * c->width) - 2;
    y0 = fmax(y0, -1.0 * c->height) - 2;
    x1 = fmin(x1, 2.0 * c->width) + 2;
    y1 = fmin(y1, 2.0 * c->height) + 2;
    b->ox = floor(x0);
    b->oy = floor(y0);
    b->w = (int)ceil(x1 - b->ox);
    b->h = (int)ceil(y1 - b->oy);
    size_t n = (size_t)b->w * (size_t)b->h;
    b->z = malloc(n * sizeof *b->z);
    if (b->z == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for a %d x %d depth buffer", b->w,
                       b->h);
    }
    for (size_t i = 0; i < n; i++) {
        b->z[i] = FLT_MAX;
    }
    return JT_OK;
}

/* A point in camera axes on the buffer: x, y its buffer pixel coordinates, w = 1 / z. */
typedef struct screen_pt {
    double x, y, w;
} screen_pt;

static screen_pt to_screen(const jt_camera *c, const zbuf *b, jt_vec3 p)
{
    double w = 1.0 / p.z;
    return (screen_pt){c->cx + c->fx * p.x * w - b->ox, c->cy + c->fy * p.y * w - b->oy, w};
}

static double edge_fn(screen_pt a, screen_pt b, double x, double y)
{
    return (b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x);
}

static void raster_tri(zbuf *b, screen_pt p0, screen_pt p1, screen_pt p2)
{
    double area = edge_fn(p0, p1, p2.x, p2.y);
    if (!(fabs(area) > 1e-12)) {
        return; /* edge-on: its edges are sampled anyway */
    }
    int i0 = (int)fmax(0.0, floor(fmin(p0.x, fmin(p1.x, p2.x))));
    int i1 = (int)fmin(b->w - 1.0, ceil(fmax(p0.x, fmax(p1.x, p2.x))));
    int j0 = (int)fmax(0.0, floor(fmin(p0.y, fmin(p1.y, p2.y))));
    int j1 = (int)fmin(b->h - 1.0, ceil(fmax(p0.y, fmax(p1.y, p2.y))));
    for (int j = j0; j <= j1; j++) {
        double y = j + 0.5;
        for (int i = i0; i <= i1; i++) {
            double x = i + 0.5;
            double l0 = edge_fn(p1, p2, x, y) / area, l1 = edge_fn(p2, p0, x, y) / area;
            double l2 = 1.0 - l0 - l1;
            if (l0 < 0 || l1 < 0 || l2 < 0) {
                continue;
            }
            float z = (float)(1.0 / (l0 * p0.w + l1 * p1.w + l2 * p2.w));
            float *d = &b->z[(size_t)j * (size_t)b->w + (size_t)i];
            *d = z < *d ? z : *d;
        }
    }
}

static jt_vec3 lerp(jt_vec3 a, jt_vec3 b, double t)
{
    return jt_vec3_add(a, jt_vec3_scale(jt_vec3_sub(b, a), t));
}

/* Cuts the triangle at z = near (a triangle becomes none, one or a quadrilateral: two) and
 * rasterises what is in front. */
static void raster_clipped(const jt_camera *c, zbuf *b, const jt_vec3 p[3])
{
    jt_vec3 poly[4];
    int n = 0;
    for (int k = 0; k < 3; k++) {
        jt_vec3 a = p[k], q = p[(k + 1) % 3];
        bool ina = a.z > c->near, inq = q.z > c->near;
        if (ina) {
            poly[n++] = a;
        }
        if (ina != inq) {
            poly[n++] = lerp(a, q, (c->near - a.z) / (q.z - a.z));
        }
    }
    for (int k = 0; k < n; k++) {
        poly[k].z = fmax(poly[k].z, c->near); /* the cut points: exactly on the plane */
    }
    for (int k = 1; k + 1 < n; k++) {
        raster_tri(b, to_screen(c, b, poly[0]), to_screen(c, b, poly[k]),
                   to_screen(c, b, poly[k + 1]));
    }
}

/* ---- camera-space geometry ---------------------------------------------------------------- */

/* cam_from_mesh: the mesh's vertices in camera axes. */
static jt_vec3 *camera_vertices(const jt_camera *c, const jt_render_body *bd)
{
    int nv = jt_mesh_vertex_count(bd->mesh);
    const double *xyz = jt_mesh_vertices(bd->mesh);
    jt_vec3 *out = malloc((size_t)nv * sizeof *out + 1);
    if (out == NULL) {
        return NULL;
    }
    jt_mat3 cam_from_heli = jt_mat3_transpose(c->heli_from_cam);
    jt_mat3 r = jt_mat3_mul(cam_from_heli, bd->pose.rot);
    jt_vec3 t = jt_mat3_apply(cam_from_heli, jt_vec3_sub(bd->pose.pos, c->pos_heli));
    for (int i = 0; i < nv; i++) {
        jt_vec3 p = jt_vec3_make(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
        out[i] = jt_vec3_add(jt_mat3_apply(r, p), t);
    }
    return out;
}

static void raster_body(const jt_camera *c, zbuf *b, const jt_render_body *bd, const jt_vec3 *pc)
{
    int nt = jt_mesh_triangle_count(bd->mesh);
    const int *tri = jt_mesh_triangles(bd->mesh);
    for (int i = 0; i < nt; i++) {
        jt_vec3 p[3] = {pc[tri[3 * i]], pc[tri[3 * i + 1]], pc[tri[3 * i + 2]]};
        if (p[0].z <= c->near && p[1].z <= c->near && p[2].z <= c->near) {
            continue;
        }
        /* the camera is at the origin: a face turned away has its normal along p0 */
        /* NOLINTNEXTLINE(bugprone-signed-char-misuse): cull is a sign, -1, 0 or +1, not a character */
        int cull = bd->edges->cull[jt_mesh_triangle_part(bd->mesh, i)];
        jt_vec3 n = jt_vec3_cross(jt_vec3_sub(p[1], p[0]), jt_vec3_sub(p[2], p[0]));
        if (cull != 0 && cull * jt_vec3_dot(n, p[0]) > 0.0) {
            continue;
        }
        raster_clipped(c, b, p);
    }
}

/* ---- edges drawn -------------------------------------------------------------------------- */

/* No triangle in front of a point at depth z at buffer position (x, y): the farthest of the 3 x 3
 * pixels around it, with 2 mm + 0.2 % of the depth to spare. Outside the buffer nothing is
 * known, and nothing is shown there either. */
static bool visible(const zbuf *b, double x, double y, double z)
{
    int i = (int)floor(x), j = (int)floor(y);
    if (i < 0 || j < 0 || i >= b->w || j >= b->h) {
        return true;
    }
    float zmax = 0.0f;
    for (int dj = -1; dj <= 1; dj++) {
        for (int di = -1; di <= 1; di++) {
            int ii = i + di, jj = j + dj;
            if (ii >= 0 && jj >= 0 && ii < b->w && jj < b->h) {
                float v = b->z[(size_t)jj * (size_t)b->w + (size_t)ii];
                zmax = v > zmax ? v : zmax;
            }
        }
    }
    return z <= (double)zmax * 1.002 + 0.002;
}

/* The distorted pixel of a camera-space point in front of the near plane; false beyond the
 * distortion's fold (jt_camera_project's rule). */
static bool distort(const jt_camera *c, jt_vec3 p, double *u, double *v)
{
    double x = p.x / p.z, y = p.y / p.z, r2 = x * x + y * y;
    if (!(r2 <= c->r2_max)) {
        return false;
    }
    double s = 1.0 + c->k1 * r2 + c->k2 * r2 * r2;
    *u = c->cx + c->fx * s * x;
    *v = c->cy + c->fy * s * y;
    return true;
}

/* Samples the edge a-b (camera axes) at about a pixel's spacing and adds its visible runs to
 * cr's path. */
static void trace_edge(cairo_t *cr, const jt_camera *c, const zbuf *b, jt_vec3 a, jt_vec3 q)
{
    double near = c->near * (1.0 + 1e-9);
    if (a.z < near && q.z < near) {
        return;
    }
    if (a.z < near) {
        a = lerp(q, a, (q.z - near) / (q.z - a.z));
    } else if (q.z < near) {
        q = lerp(a, q, (a.z - near) / (a.z - q.z));
    }
    screen_pt sa = to_screen(c, b, a), sq = to_screen(c, b, q);
    double len = hypot(sq.x - sa.x, sq.y - sa.y);
    bool off = (sa.x < 0 && sq.x < 0) || (sa.y < 0 && sq.y < 0) || (sa.x > b->w && sq.x > b->w) ||
               (sa.y > b->h && sq.y > b->h);
    if (off || !isfinite(len)) {
        return; /* wholly outside what the image shows */
    }
    int n = (int)fmin(8192.0, ceil(len)) + 1;
    bool drawing = false;
    for (int k = 0; k <= n; k++) {
        jt_vec3 p = lerp(a, q, (double)k / n);
        screen_pt s = to_screen(c, b, p);
        double u, v;
        bool on = visible(b, s.x, s.y, p.z) && distort(c, p, &u, &v);
        if (on) {
            if (drawing) {
                cairo_line_to(cr, u, v);
            } else {
                cairo_move_to(cr, u, v);
            }
        }
        drawing = on;
    }
}

static void draw_body(cairo_t *cr, const jt_camera *c, const zbuf *b, const jt_render_body *bd,
                      const jt_vec3 *pc)
{
    /* the camera in the mesh's frame, for the silhouette test */
    jt_vec3 eye =
        jt_mat3_apply(jt_mat3_transpose(bd->pose.rot), jt_vec3_sub(c->pos_heli, bd->pose.pos));
    const jt_render_edges *e = bd->edges;
    cairo_new_path(cr);
    for (int k = 0; k < e->n; k++) {
        int i0 = e->v[k][0], i1 = e->v[k][1];
        if (!e->always[k]) {
            jt_vec3 to_eye = jt_vec3_sub(eye, jt_mesh_vertex(bd->mesh, i0));
            bool f0 = jt_vec3_dot(to_eye, e->nrm[k][0]) > 0;
            bool f1 = jt_vec3_dot(to_eye, e->nrm[k][1]) > 0;
            if (f0 == f1) {
                continue;
            }
        }
        trace_edge(cr, c, b, pc[i0], pc[i1]);
    }
    cairo_set_source_rgb(cr, bd->colour.r, bd->colour.g, bd->colour.b);
    cairo_set_line_width(cr, bd->line_width);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_stroke(cr);
}

jt_status jt_render_draw(const jt_camera *cam, const jt_render_body *bodies, int n, void *surface,
                         jt_error *err)
{
    zbuf b = {0};
    jt_vec3 **pc = calloc((size_t)n + 1, sizeof *pc);
    if (pc == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory");
    }
    jt_status st = zbuf_make(cam, &b, err);
    for (int i = 0; st == JT_OK && i < n; i++) {
        pc[i] = camera_vertices(cam, &bodies[i]);
        if (pc[i] == NULL) {
            st = jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for a mesh's vertices");
        }
    }
    for (int i = 0; st == JT_OK && i < n; i++) {
        raster_body(cam, &b, &bodies[i], pc[i]);
    }
    if (st == JT_OK) {
        cairo_t *cr = cairo_create(surface);
        for (int i = 0; i < n; i++) {
            draw_body(cr, cam, &b, &bodies[i], pc[i]);
        }
        cairo_destroy(cr); /* errors are sticky in the surface: the writer reports them */
    }
    for (int i = 0; i < n; i++) {
        free(pc[i]);
    }
    free(pc);
    free(b.z);
    return st;
}

jt_status jt_render_draw_pixels(const jt_camera *cam, const jt_render_body *bodies, int n,
                                uint32_t *pixels, jt_error *err)
{
    cairo_surface_t *s = cairo_image_surface_create_for_data(
        (unsigned char *)pixels, CAIRO_FORMAT_ARGB32, cam->width, cam->height, 4 * cam->width);
    cairo_status_t cs = cairo_surface_status(s);
    jt_status st = cs == CAIRO_STATUS_SUCCESS
                       ? jt_render_draw(cam, bodies, n, s, err)
                       : jt_fail(err, JT_ERR_NOMEM, "", 0, "", "%s", cairo_status_to_string(cs));
    cairo_surface_finish(s);
    cairo_surface_destroy(s);
    return st;
}
