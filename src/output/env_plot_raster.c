/* Silhouettes of meshes in the side and top views.
 *
 * A mesh's silhouette in a parallel projection is the union of its projected triangles. Filling
 * 226k triangles as cairo paths costs seconds (each fill is tessellated) and makes an SVG of
 * tens of megabytes; the union as a polygon would need a robust polygon clipper. Instead the
 * triangles are scan-converted here into a coverage mask at 2 x 2 samples per pixel (edge
 * functions, every sample centre inside or on an edge counts, so triangles sharing an edge
 * leave no gap), and the mask is painted once: linear in the triangles and the pixels they
 * cover, antialiased, and the same pixels in PNG and SVG (where the mask is an embedded
 * image). Orientation does not matter: a triangle's samples are taken whichever way it winds. */
#include "output/env_plot.h"

#include <stdlib.h>
#include <string.h>

enum { SS = 2 }; /* samples per pixel along each axis */

typedef struct pt2 {
    double x, y; /* sample space: pixel coordinates times SS */
} pt2;

/* The box of samples set so far, in sample space. */
typedef struct ink_box {
    int x0, y0, x1, y1; /* x0 > x1: empty */
} ink_box;

static void ink_add(ink_box *b, int x0, int y0, int x1, int y1)
{
    b->x0 = x0 < b->x0 ? x0 : b->x0;
    b->y0 = y0 < b->y0 ? y0 : b->y0;
    b->x1 = x1 > b->x1 ? x1 : b->x1;
    b->y1 = y1 > b->y1 ? y1 : b->y1;
}

static double edge(pt2 a, pt2 b, double x, double y)
{
    return (b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x);
}

static void fill_triangle(unsigned char *s, int sw, int sh, pt2 a, pt2 b, pt2 c, ink_box *ink)
{
    /* NOLINTNEXTLINE(clang-analyzer-core.CallAndMessage): the analyser does not know that every triangle index is below the vertex count project() filled */
    double area = edge(a, b, c.x, c.y);
    if (area == 0.0 || !isfinite(area)) {
        return; /* edge-on: its neighbours cover the line it projects to */
    }
    if (area < 0.0) { /* one winding for the inside tests */
        pt2 t = b;
        b = c;
        c = t;
    }
    int x0 = (int)floor(fmin(a.x, fmin(b.x, c.x))), x1 = (int)ceil(fmax(a.x, fmax(b.x, c.x)));
    int y0 = (int)floor(fmin(a.y, fmin(b.y, c.y))), y1 = (int)ceil(fmax(a.y, fmax(b.y, c.y)));
    x0 = x0 < 0 ? 0 : x0;
    y0 = y0 < 0 ? 0 : y0;
    x1 = x1 > sw ? sw : x1;
    y1 = y1 > sh ? sh : y1;
    if (x0 < x1 && y0 < y1) {
        ink_add(ink, x0, y0, x1, y1);
    }
    for (int y = y0; y < y1; y++) {
        double py = y + 0.5;
        for (int x = x0; x < x1; x++) {
            double px = x + 0.5;
            if (edge(a, b, px, py) >= 0.0 && edge(b, c, px, py) >= 0.0 &&
                edge(c, a, px, py) >= 0.0) {
                s[(size_t)y * (size_t)sw + (size_t)x] = 1;
            }
        }
    }
}

/* The projected vertices of the mesh, in sample space. */
static pt2 *project(const jt_mesh *m, const jt_pose *pose, int view, const jt_plot_axes *a)
{
    int n = jt_mesh_vertex_count(m);
    const double *xyz = jt_mesh_vertices(m);
    pt2 *p = malloc((size_t)(n > 0 ? n : 1) * sizeof *p);
    if (p == NULL) {
        return NULL;
    }
    for (int i = 0; i < n; i++) {
        jt_vec3 v = jt_vec3_make(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
        if (pose != NULL) {
            v = jt_vec3_add(jt_mat3_apply(pose->rot, v), pose->pos);
        }
        double u, w, x, y;
        jt_plot_view_uv(view, v, &u, &w);
        jt_plot_axes_xy(a, u, w, &x, &y);
        p[i] = (pt2){SS * x, SS * y};
    }
    return p;
}

unsigned char *jt_plot_silhouette(const jt_mesh *m, int part, const jt_pose *pose, int view,
                                  const jt_plot_axes *a, int w, int h)
{
    int sw = SS * w, sh = SS * h;
    unsigned char *s = calloc((size_t)sw * (size_t)sh, 1);
    unsigned char *mask = calloc((size_t)w * (size_t)h, 1);
    pt2 *p = project(m, pose, view, a);
    if (s == NULL || mask == NULL || p == NULL) {
        free(s);
        free(mask);
        free(p);
        return NULL;
    }
    const int *tri = jt_mesh_triangles(m);
    ink_box ink = {sw, sh, 0, 0};
    for (int t = 0; t < jt_mesh_triangle_count(m); t++) {
        if (part >= 0 && jt_mesh_triangle_part(m, t) != part) {
            continue;
        }
        fill_triangle(s, sw, sh, p[tri[3 * t]], p[tri[3 * t + 1]], p[tri[3 * t + 2]], &ink);
    }
    /* only the pixels the triangles reached: a part or a store covers a small share */
    for (int y = ink.y0 / SS; y < (ink.y1 + SS - 1) / SS; y++) {
        for (int x = ink.x0 / SS; x < (ink.x1 + SS - 1) / SS; x++) {
            int c = 0;
            for (int j = 0; j < SS; j++) {
                for (int i = 0; i < SS; i++) {
                    c += s[(size_t)(SS * y + j) * (size_t)sw + (size_t)(SS * x + i)];
                }
            }
            mask[(size_t)y * (size_t)w + (size_t)x] = (unsigned char)(255 * c / (SS * SS));
        }
    }
    free(s);
    free(p);
    return mask;
}

/* The box of the mask's nonzero pixels grown by r; false when the mask is empty. */
static bool mask_box(const unsigned char *mask, int w, int h, int r, int box[4])
{
    box[0] = w;
    box[1] = h;
    box[2] = box[3] = -1;
    for (int y = 0; y < h; y++) {
        for (int x = 0; x < w; x++) {
            if (mask[(size_t)y * (size_t)w + (size_t)x] != 0) {
                box[0] = x < box[0] ? x : box[0];
                box[2] = x > box[2] ? x : box[2];
                box[1] = y < box[1] ? y : box[1];
                box[3] = y;
            }
        }
    }
    box[0] = box[0] - r < 0 ? 0 : box[0] - r;
    box[1] = box[1] - r < 0 ? 0 : box[1] - r;
    box[2] = box[2] + r >= w ? w - 1 : box[2] + r;
    box[3] = box[3] + r >= h ? h - 1 : box[3] + r;
    return box[2] >= box[0];
}

void jt_plot_mask_edge(const unsigned char *mask, int w, int h, int r, unsigned char *edge)
{
    int box[4];
    if (!mask_box(mask, w, h, r, box)) {
        return;
    }
    for (int y = box[1]; y <= box[3]; y++) {
        for (int x = box[0]; x <= box[2]; x++) {
            int grown = 0;
            for (int j = -r; j <= r; j++) {
                for (int i = -r; i <= r; i++) {
                    int xx = x + i, yy = y + j;
                    if (xx >= 0 && yy >= 0 && xx < w && yy < h && i * i + j * j <= r * r + r) {
                        int v = mask[(size_t)yy * (size_t)w + (size_t)xx];
                        grown = v > grown ? v : grown;
                    }
                }
            }
            int d = grown - mask[(size_t)y * (size_t)w + (size_t)x];
            unsigned char *e = &edge[(size_t)y * (size_t)w + (size_t)x];
            *e = d > *e ? (unsigned char)d : *e;
        }
    }
}

static void mask_max(unsigned char *dst, const unsigned char *src, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        dst[i] = src[i] > dst[i] ? src[i] : dst[i];
    }
}

void jt_plot_layers_free(jt_plot_layers *l)
{
    free(l->heli);
    free(l->heli_edge);
    free(l->store);
    free(l->store_edge);
    memset(l, 0, sizeof *l);
}

/* The helicopter's whole silhouette, and each part's own edge: in the top view the rotor disc
 * covers the fuselage, whose outline must still show. */
static bool heli_layers(const jt_plot_state_data *s, int view, const jt_plot_axes *a,
                        jt_plot_layers *l)
{
    l->heli = jt_plot_silhouette(s->heli, -1, NULL, view, a, l->w, l->h);
    bool ok = l->heli != NULL;
    for (int p = 0; p < jt_mesh_part_count(s->heli) && ok; p++) {
        unsigned char *m = jt_plot_silhouette(s->heli, p, NULL, view, a, l->w, l->h);
        ok = m != NULL;
        if (ok) {
            jt_plot_mask_edge(m, l->w, l->h, 1, l->heli_edge);
        }
        free(m);
    }
    return ok;
}

static bool store_layers(const jt_plot_state_data *s, int view, const jt_plot_axes *a,
                         jt_plot_layers *l)
{
    bool ok = true;
    for (int i = 0; i < s->n_outlines && ok; i++) {
        unsigned char *m = jt_plot_silhouette(s->store, -1, &s->outline_pose[i], view, a, l->w,
                                              l->h);
        ok = m != NULL;
        if (ok) {
            jt_plot_mask_edge(m, l->w, l->h, 1, l->store_edge);
            mask_max(l->store, m, (size_t)l->w * (size_t)l->h);
        }
        free(m);
    }
    return ok;
}

jt_status jt_plot_layers_make(const jt_plot_state_data *s, int view, int w, int h,
                              jt_plot_layers *out, jt_error *err)
{
    memset(out, 0, sizeof *out);
    out->w = w;
    out->h = h;
    size_t n = (size_t)w * (size_t)h;
    out->heli_edge = calloc(n, 1);
    out->store = calloc(n, 1);
    out->store_edge = calloc(n, 1);
    jt_plot_axes a = jt_plot_view_axes(s, view, w, h);
    bool ok = out->heli_edge != NULL && out->store != NULL && out->store_edge != NULL;
    ok = ok && (s->heli == NULL || heli_layers(s, view, &a, out));
    ok = ok && (s->store == NULL || store_layers(s, view, &a, out));
    if (!ok) {
        jt_plot_layers_free(out);
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for the %d x %d view", w, h);
    }
    return JT_OK;
}

void jt_plot_paint_mask(cairo_t *cr, const unsigned char *mask, int w, int h, jt_plot_rgb colour,
                        double alpha)
{
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_A8, w, h);
    if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
        cairo_surface_flush(s);
        unsigned char *data = cairo_image_surface_get_data(s);
        int stride = cairo_image_surface_get_stride(s);
        for (int y = 0; y < h; y++) {
            memcpy(data + (size_t)y * (size_t)stride, mask + (size_t)y * (size_t)w, (size_t)w);
        }
        cairo_surface_mark_dirty(s);
    }
    /* a surface in error puts cr in error: reported when the file is committed */
    cairo_set_source_rgba(cr, colour.r, colour.g, colour.b, alpha);
    cairo_mask_surface(cr, s, 0.0, 0.0);
    cairo_surface_destroy(s);
}
