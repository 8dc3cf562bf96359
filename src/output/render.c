/* `jettison render`: camera-matched wireframe images of one state of a run, optionally over a
 * flight-test photograph (docs/render.md).
 *
 * Design: everything that can fail for a reason the user can fix is checked before any pixel is
 * drawn (the state and its trajectory, the times, the background, the output names), so a bad
 * request costs nothing and leaves nothing. Each image is then drawn on a cairo image surface
 * and written to its own temporary file; only when every image is written are they all renamed
 * into place, so a failure part way (a full disk) leaves none of them, never a half set that
 * could be mistaken for a complete one. The helicopter is fixed in its own axes, the camera is
 * fixed on it, and the store is placed by the run's stored relative motion
 * (jt_run_data_store_pose), which is exactly what the clearance check used. The background is
 * read with cairo's own PNG reader; other formats (JPEG above all, the usual output of a
 * camera) are named and refused rather than guessed at. */
#define _POSIX_C_SOURCE 200809L
#include "output/render_impl.h"

#include "core/util.h"

#include <cairo.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

enum { MAX_TIMES = 1000, DEFAULT_TIMES = 5 };

/* ---- PNG files ---------------------------------------------------------------------------- */

/* What the first bytes of a file say it is: NULL for a PNG. */
static const char *not_png(const unsigned char *b, size_t n)
{
    static const unsigned char png[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (n >= 8 && memcmp(b, png, 8) == 0) {
        return NULL;
    }
    if (n >= 3 && b[0] == 0xff && b[1] == 0xd8 && b[2] == 0xff) {
        return "a JPEG image: only PNG backgrounds are read (convert it first, e.g. "
               "`convert photo.jpg photo.png`)";
    }
    return "not a PNG image: only PNG backgrounds are read";
}

/* The PNG at path as an ARGB32 surface of its own size. */
static jt_status load_png(const char *path, cairo_surface_t **out, jt_error *err)
{
    *out = NULL;
    if (jt_path_is_dir(path)) {
        return jt_fail(err, JT_ERR_IO, path, 0, "", "is a folder, expected a PNG image");
    }
    FILE *fp = fopen(path, "rb");
    if (fp == NULL) {
        return jt_fail(err, JT_ERR_IO, path, 0, "", "cannot open: %s", JT_ERRNO_TEXT(errno));
    }
    unsigned char head[8];
    size_t n = fread(head, 1, sizeof head, fp);
    fclose(fp);
    const char *why = not_png(head, n);
    if (why != NULL) {
        return jt_fail(err, JT_ERR_INPUT, path, 0, "", "%s", why);
    }
    cairo_surface_t *png = cairo_image_surface_create_from_png(path);
    cairo_status_t cs = cairo_surface_status(png);
    if (cs != CAIRO_STATUS_SUCCESS) {
        cairo_surface_destroy(png);
        return jt_fail(err, cs == CAIRO_STATUS_NO_MEMORY ? JT_ERR_NOMEM : JT_ERR_INPUT, path, 0, "",
                       "cannot read the PNG image: %s", cairo_status_to_string(cs));
    }
    /* whatever the file's pixel format (grey, palette, RGB), draw on ARGB32 */
    int w = cairo_image_surface_get_width(png), h = cairo_image_surface_get_height(png);
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
    cairo_t *cr = cairo_create(s);
    cairo_set_source_surface(cr, png, 0, 0);
    cairo_paint(cr);
    cs = cairo_status(cr);
    cairo_destroy(cr);
    cairo_surface_destroy(png);
    if (cs != CAIRO_STATUS_SUCCESS) {
        cairo_surface_destroy(s);
        return jt_fail(err, JT_ERR_NOMEM, path, 0, "", "cannot hold the image: %s",
                       cairo_status_to_string(cs));
    }
    *out = s;
    return JT_OK;
}

/* Writes s as PNG to a fresh temporary file beside path; its name into tmp. */
static jt_status write_temp_png(cairo_surface_t *s, const char *path, char *tmp, size_t size,
                                jt_error *err)
{
    jt_status st = jt_atomic_temp_name(path, tmp, size, err);
    if (st != JT_OK) {
        tmp[0] = '\0';
        return st;
    }
    cairo_surface_flush(s);
    cairo_status_t cs = cairo_surface_status(s);
    cs = cs == CAIRO_STATUS_SUCCESS ? cairo_surface_write_to_png(s, tmp) : cs;
    if (cs != CAIRO_STATUS_SUCCESS) {
        remove(tmp);
        tmp[0] = '\0';
        return jt_fail(err, JT_ERR_IO, path, 0, "", "cannot write the PNG image: %s",
                       cairo_status_to_string(cs));
    }
    return JT_OK;
}

jt_status jt_render_png_read(const char *path, int *width, int *height, uint32_t **pixels,
                             jt_error *err)
{
    cairo_surface_t *s = NULL;
    *pixels = NULL;
    jt_status st = load_png(path, &s, err);
    if (st != JT_OK) {
        return st;
    }
    cairo_surface_flush(s);
    int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
    int stride = cairo_image_surface_get_stride(s);
    const unsigned char *data = cairo_image_surface_get_data(s);
    uint32_t *p = malloc((size_t)w * (size_t)h * sizeof *p + 1);
    if (p == NULL) {
        cairo_surface_destroy(s);
        return jt_fail(err, JT_ERR_NOMEM, path, 0, "", "no memory for a %d x %d image", w, h);
    }
    for (int j = 0; j < h; j++) {
        memcpy(p + (size_t)j * (size_t)w, data + (size_t)j * (size_t)stride, 4 * (size_t)w);
    }
    cairo_surface_destroy(s);
    *width = w;
    *height = h;
    *pixels = p;
    return JT_OK;
}

jt_status jt_render_png_write(const char *path, int width, int height, const uint32_t *pixels,
                              jt_error *err)
{
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
    if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
        cairo_surface_flush(s);
        unsigned char *data = cairo_image_surface_get_data(s);
        int stride = cairo_image_surface_get_stride(s);
        for (int j = 0; j < height; j++) {
            memcpy(data + (size_t)j * (size_t)stride, pixels + (size_t)j * (size_t)width,
                   4 * (size_t)width);
        }
        cairo_surface_mark_dirty(s);
    }
    char tmp[1100];
    jt_status st = write_temp_png(s, path, tmp, sizeof tmp, err);
    cairo_surface_destroy(s);
    return st == JT_OK ? jt_atomic_rename(tmp, path, err) : st;
}

/* ---- output names ------------------------------------------------------------------------- */

/* pattern with {series}, {state} and {t} replaced. */
static bool expand(const char *pattern, const char *series, int state, const char *t, char *out,
                   size_t size)
{
    size_t n = 0;
    for (const char *p = pattern; *p != '\0';) {
        const char *with = NULL;
        char num[32];
        size_t skip = 1;
        if (strncmp(p, "{series}", 8) == 0) {
            with = series;
            skip = 8;
        } else if (strncmp(p, "{state}", 7) == 0) {
            snprintf(num, sizeof num, "%d", state);
            with = num;
            skip = 7;
        } else if (strncmp(p, "{t}", 3) == 0) {
            with = t;
            skip = 3;
        }
        size_t len = with != NULL ? strlen(with) : 1;
        if (n + len + 1 > size) {
            return false;
        }
        memcpy(out + n, with != NULL ? with : p, len);
        n += len;
        p += skip;
    }
    out[n] = '\0';
    return true;
}

static jt_status make_dir(const char *dir, jt_error *err)
{
    if (jt_path_is_dir(dir)) {
        return JT_OK;
    }
    if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
        return jt_fail(err, JT_ERR_IO, dir, 0, "", "cannot make the folder: %s",
                       JT_ERRNO_TEXT(errno));
    }
    return JT_OK;
}

/* The file of every time, or an error before anything is drawn. */
static jt_status output_paths(const jt_run_data *d, const char *series, int state,
                              const double *times, int n, const char *pattern, char (*paths)[1024],
                              jt_error *err)
{
    char dir[1024] = "", fmt[1100];
    bool folder = pattern == NULL || jt_str_ends_with(pattern, "/") || jt_path_is_dir(pattern);
    if (pattern == NULL && !jt_pathf(dir, sizeof dir, "%s/renders", jt_run_data_dir(d))) {
        return jt_fail(err, JT_ERR_INPUT, jt_run_data_dir(d), 0, "", "path too long");
    }
    if (pattern != NULL && folder) {
        jt_str_copy(dir, sizeof dir, pattern, NULL);
    }
    if (folder) {
        size_t len = strlen(dir);
        while (len > 1 && dir[len - 1] == '/') {
            dir[--len] = '\0';
        }
        jt_status st = make_dir(dir, err);
        if (st != JT_OK) {
            return st;
        }
        snprintf(fmt, sizeof fmt, "%s/{series}-state-{state}-t{t}.png", dir);
    } else {
        if (n > 1 && strstr(pattern, "{t}") == NULL) {
            return jt_fail(err, JT_ERR_USAGE, pattern, 0, "",
                           "%d times but no {t} in the "
                           "output name: each image would overwrite the last",
                           n);
        }
        snprintf(fmt, sizeof fmt, "%s", pattern);
    }
    for (int i = 0; i < n; i++) {
        char t[32];
        snprintf(t, sizeof t, "%.6g", times[i]);
        if (!expand(fmt, series, state, t, paths[i], sizeof paths[i])) {
            return jt_fail(err, JT_ERR_INPUT, fmt, 0, "", "output path too long");
        }
        for (int k = 0; k < i; k++) {
            if (strcmp(paths[k], paths[i]) == 0) {
                return jt_fail(err, JT_ERR_USAGE, paths[i], 0, "",
                               "times %.17g and %.17g s "
                               "give the same file name: give times that differ in their first "
                               "6 digits",
                               times[k], times[i]);
            }
        }
    }
    return JT_OK;
}

/* ---- one frame ---------------------------------------------------------------------------- */

typedef struct frame_ctx {
    const jt_run_data *d;
    const jt_envelope *e;
    int series, state;
    jt_state_record rec;
    jt_run_traj traj;
    jt_camera cam;
    cairo_surface_t *background;
    jt_render_edges edges[2];
    jt_mesh *own_heli; /* the state's helicopter when its rotor is flapped (owned), else NULL */
} frame_ctx;

/* The helicopter as the state's check saw it. */
static const jt_mesh *state_heli(const frame_ctx *c)
{
    return c->own_heli != NULL ? c->own_heli : jt_run_data_helicopter(c->d, c->series);
}

static double font_size(int width)
{
    return fmax(11.0, fmin(22.0, width / 60.0));
}

/* "V 80 kt, R 500 ft/min, S 0 deg, T ISA+15, A 1000 ft" in the summary's units. */
static void describe_state(const frame_ctx *c, char *out, size_t size)
{
    static const char names[5] = {'V', 'R', 'S', 'T', 'A'};
    size_t n = 0;
    out[0] = '\0';
    for (int k = 0; k < 5 && n < size; k++) {
        const char *unit = "";
        double v = jt_envelope_display_value(c->e, &c->rec.state, k, &unit);
        int w = strcmp(unit, "ISA") == 0
                    ? (v == 0 ? snprintf(out + n, size - n, "%sT ISA", k ? ", " : "")
                              : snprintf(out + n, size - n, "%sT ISA%+g", k ? ", " : "", v))
                    : snprintf(out + n, size - n, "%s%c %g %s", k ? ", " : "", names[k], v, unit);
        n += w > 0 ? (size_t)w : 0;
    }
}

/* A line of text on a translucent dark band, top left of (x, y). Returns the band's height. */
static double text_band(cairo_t *cr, double x, double y, const char *s, double fs)
{
    cairo_text_extents_t te;
    cairo_text_extents(cr, s, &te);
    double pad = 0.35 * fs, h = 1.45 * fs;
    cairo_set_source_rgba(cr, 0.0, 0.0, 0.0, 0.6);
    cairo_rectangle(cr, x, y, te.x_advance + 2 * pad, h);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
    cairo_move_to(cr, x + pad, y + 1.05 * fs);
    cairo_show_text(cr, s);
    return h;
}

/* A legend entry: a stroke of the body's colour and its name, on a dark band whose right end is
 * at x; returns the band's left end. */
static double legend_item(cairo_t *cr, double x, double y, double fs, jt_render_rgb c, double lw,
                          const char *name)
{
    cairo_text_extents_t te;
    cairo_text_extents(cr, name, &te);
    double w = 2.6 * fs + te.x_advance + 0.35 * fs, x0 = x - w;
    cairo_set_source_rgba(cr, 0.0, 0.0, 0.0, 0.6);
    cairo_rectangle(cr, x0, y, w, 1.45 * fs);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_set_line_width(cr, lw);
    cairo_move_to(cr, x0 + 0.35 * fs, y + 0.7 * fs);
    cairo_line_to(cr, x0 + 2.2 * fs, y + 0.7 * fs);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
    cairo_move_to(cr, x0 + 2.6 * fs, y + 1.05 * fs);
    cairo_show_text(cr, name);
    return x0;
}

/* The label bottom left, the legend bottom right: the pylon, where the interest is, is usually
 * near the top of a flight-test frame. */
static void draw_label(cairo_t *cr, const frame_ctx *c, double t)
{
    double fs = font_size(c->cam.width), m = 0.5 * fs, band = 1.45 * fs;
    double y = c->cam.height - m - 2.0 * band;
    char line[600], state[300];
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, fs);
    describe_state(c, state, sizeof state);
    snprintf(line, sizeof line, "%s, state %d: %s", jt_envelope_series_name(c->e, c->series),
             c->state, state);
    text_band(cr, m, y, line, fs);
    int len = snprintf(line, sizeof line, "t = %.3f s after release   %s", t,
                       jt_verdict_name(c->rec.verdict));
    if (len > 0 && isfinite(c->rec.t_contact)) {
        snprintf(line + len, sizeof line - (size_t)len, " at %.3f s (%s)", c->rec.t_contact,
                 c->rec.contact_part_heli);
    } else if (len > 0 && isfinite(c->rec.d_pass)) {
        snprintf(line + len, sizeof line - (size_t)len, ", closest pass %.3f m at %.3f s",
                 c->rec.d_pass, c->rec.t_pass);
    } else if (len > 0 && isfinite(c->rec.min_distance)) {
        snprintf(line + len, sizeof line - (size_t)len, ", minimum %.3f m at %.3f s",
                 c->rec.min_distance, c->rec.t_min);
    }
    text_band(cr, m, y + band, line, fs);
    double x = c->cam.width - m;
    x = legend_item(cr, x, y + band, fs, jt_render_store_colour, jt_render_store_width * 1.5,
                    "store");
    legend_item(cr, x - m, y + band, fs, jt_render_heli_colour, jt_render_heli_width * 1.5,
                "helicopter");
}

static jt_status draw_frame(const frame_ctx *c, double t, cairo_surface_t *s, jt_error *err)
{
    cairo_t *cr = cairo_create(s);
    if (c->background != NULL) {
        cairo_set_source_surface(cr, c->background, 0, 0);
    } else {
        cairo_set_source_rgb(cr, 0.11, 0.12, 0.14); /* dark: the same colours read on both */
    }
    cairo_paint(cr);
    cairo_destroy(cr);
    jt_render_body bodies[2] = {
        {state_heli(c),
         &c->edges[0],
         {jt_mat3_identity(), jt_vec3_make(0, 0, 0)},
         jt_render_heli_colour,
         jt_render_heli_width},
        {jt_run_data_store(c->d, c->series), &c->edges[1],
         jt_run_data_store_pose(c->d, c->series, &c->traj, t), jt_render_store_colour,
         jt_render_store_width},
    };
    jt_status st = jt_render_draw(&c->cam, bodies, 2, s, err);
    if (st == JT_OK) {
        cr = cairo_create(s);
        draw_label(cr, c, t);
        cairo_destroy(cr);
    }
    return st;
}

/* ---- the state ---------------------------------------------------------------------------- */

static jt_status check_request(frame_ctx *c, const double *times, int n, jt_error *err)
{
    int ns = jt_envelope_series_count(c->e);
    if (c->series < 0 || c->series >= ns) {
        return jt_fail(err, JT_ERR_USAGE, jt_run_data_dir(c->d), 0, "",
                       "series %d: the run "
                       "has %d series",
                       c->series, ns);
    }
    if (jt_run_data_helicopter(c->d, c->series) == NULL ||
        jt_run_data_store(c->d, c->series) == NULL) {
        return jt_fail(err, JT_ERR_INPUT, jt_run_data_dir(c->d), 0, "",
                       "the run was opened "
                       "without its meshes (jt_run_data_opts.load_meshes)");
    }
    if (n < 0 || n > MAX_TIMES) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "", "%d times: expected 1 to %d", n, MAX_TIMES);
    }
    jt_status st = jt_run_data_state(c->d, c->series, c->state, &c->rec, err);
    st = st == JT_OK ? jt_run_data_trajectory(c->d, c->series, c->state, &c->traj, err) : st;
    st = st == JT_OK ? jt_run_data_state_helicopter(c->d, c->series, &c->traj, &c->own_heli, err)
                     : st;
    if (st != JT_OK) {
        return st;
    }
    if (c->traj.n < 1) {
        return jt_fail(err, JT_ERR_INPUT, jt_run_data_dir(c->d), 0, "",
                       "state %d has an empty "
                       "trajectory",
                       c->state);
    }
    double t0 = c->traj.t[0], t1 = c->traj.t[c->traj.n - 1];
    for (int i = 0; i < n; i++) {
        if (!(times[i] >= t0 - 1e-9 && times[i] <= t1 + 1e-9)) {
            return jt_fail(err, JT_ERR_USAGE, "", 0, "",
                           "time %g s is outside state %d's "
                           "trajectory, %g to %g s after the release",
                           times[i], c->state, t0, t1);
        }
    }
    return JT_OK;
}

/* The camera at the background's size (or its own). */
static jt_status prepare(frame_ctx *c, const jt_camera *cam, const char *background, jt_error *err)
{
    c->cam = *cam;
    jt_status st = background != NULL ? load_png(background, &c->background, err) : JT_OK;
    if (st == JT_OK && c->background != NULL) {
        st = jt_camera_resize(&c->cam, cairo_image_surface_get_width(c->background),
                              cairo_image_surface_get_height(c->background), err);
        if (st != JT_OK && err != NULL && err->path[0] == '\0') {
            jt_str_copy(err->path, sizeof err->path, background, NULL);
        }
    }
    return st;
}

static jt_status build_edges(frame_ctx *c, jt_error *err)
{
    jt_status st = jt_render_edges_build(state_heli(c), jt_render_feature_angle, &c->edges[0],
                                         err);
    return st == JT_OK ? jt_render_edges_build(jt_run_data_store(c->d, c->series),
                                               jt_render_feature_angle, &c->edges[1], err)
                       : st;
}

/* Renders every time into its temporary file (tmp[i], "" when none). */
static jt_status render_all(const frame_ctx *c, const double *times, int n, char (*paths)[1024],
                            char (*tmp)[1100], jt_error *err)
{
    jt_status st = JT_OK;
    for (int i = 0; i < n && st == JT_OK; i++) {
        cairo_surface_t *s =
            cairo_image_surface_create(CAIRO_FORMAT_ARGB32, c->cam.width, c->cam.height);
        st = draw_frame(c, times[i], s, err);
        st = st == JT_OK ? write_temp_png(s, paths[i], tmp[i], sizeof tmp[i], err) : st;
        cairo_surface_destroy(s);
    }
    return st;
}

jt_status jt_render_state(const jt_run_data *d, int series, int state, const jt_camera *cam,
                          const double *times, int n, const char *background,
                          const char *out_pattern, jt_error *err)
{
    frame_ctx c = {.d = d, .e = jt_run_data_envelope(d), .series = series, .state = state};
    double even[DEFAULT_TIMES];
    char(*paths)[1024] = NULL;
    char(*tmp)[1100] = NULL;
    jt_status st = check_request(&c, times, n, err);
    if (st == JT_OK && (times == NULL || n == 0)) {
        for (int i = 0; i < DEFAULT_TIMES; i++) {
            even[i] = c.traj.t[c.traj.n - 1] * i / (DEFAULT_TIMES - 1.0);
        }
        times = even;
        n = DEFAULT_TIMES;
    }
    if (st == JT_OK) {
        paths = calloc((size_t)n, sizeof *paths);
        tmp = calloc((size_t)n, sizeof *tmp);
        st = paths == NULL || tmp == NULL ? jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory")
                                          : JT_OK;
    }
    const char *sname = st == JT_OK ? jt_envelope_series_name(c.e, series) : "";
    st = st == JT_OK ? prepare(&c, cam, background, err) : st;
    st = st == JT_OK ? output_paths(d, sname, state, times, n, out_pattern, paths, err) : st;
    st = st == JT_OK ? build_edges(&c, err) : st;
    st = st == JT_OK ? render_all(&c, times, n, paths, tmp, err) : st;
    for (int i = 0; tmp != NULL && i < n; i++) {
        if (tmp[i][0] == '\0') {
            continue;
        }
        if (st == JT_OK) {
            st = jt_atomic_rename(tmp[i], paths[i], err);
        } else {
            remove(tmp[i]);
        }
    }
    jt_render_edges_free(&c.edges[0]);
    jt_render_edges_free(&c.edges[1]);
    if (c.background != NULL) {
        cairo_surface_destroy(c.background);
    }
    jt_run_traj_free(&c.traj);
    jt_mesh_destroy(c.own_heli);
    free(paths);
    free(tmp);
    return st;
}
