/* The envelope map of one slice of a series: the V-R plane at one sideslip, temperature and
 * altitude, one cell per flight state.
 *
 * Design: a cell shows two things that must both read at a glance, so each gets its own visual
 * channel. The closest pass (d_pass) is the fill, on a one-hue sequential scale (dark = close),
 * with a colour bar, grey where there is none; the verdict is a thick ring in a categorical
 * colour (green, amber, red, purple, brown, grey)
 * that the fill scale never uses. The cells sit on the distinct V and R values as columns and
 * rows of equal size (categorical axes): a full-factorial series fills the grid, an explicit
 * `states:` list leaves the missing combinations empty, and a list with uneven values stays
 * legible instead of crowding cells where values are close. Cells are whole pixels and rings
 * whole pixel widths, without antialiasing, so a cell's pixels are exactly its colours: the
 * tests read them back through jt_plot_vr_cell. */
#include "output/env_plot.h"

#include "core/util.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- colours ------------------------------------------------------------------------------ */

/* ColorBrewer's "Blues" (Brewer, colorbrewer2.org), reversed so that near is dark: distance is
 * a magnitude (sequential, not diverging) and one hue stays apart from the verdict colours. */
enum { N_DSTOPS = 7 };
static const double dstops[N_DSTOPS][3] = {
    {0.031, 0.188, 0.420}, {0.129, 0.443, 0.710}, {0.259, 0.573, 0.776}, {0.420, 0.682, 0.839},
    {0.620, 0.792, 0.882}, {0.776, 0.859, 0.937}, {0.937, 0.953, 1.000},
};

jt_plot_rgb jt_plot_distance_colour(double t) { return jt_plot_ramp(dstops, N_DSTOPS, t, 0.0); }

jt_plot_rgb jt_plot_verdict_colour(jt_verdict v)
{
    switch (v) {
    case JT_VERDICT_CLEAR:
        return (jt_plot_rgb){0.102, 0.596, 0.314};
    case JT_VERDICT_MARGIN:
        return (jt_plot_rgb){0.961, 0.620, 0.043};
    case JT_VERDICT_COLLISION:
        return (jt_plot_rgb){0.843, 0.098, 0.110};
    case JT_VERDICT_FAILED:
        return (jt_plot_rgb){0.333, 0.333, 0.333};
    case JT_VERDICT_HANG_UP:
        return (jt_plot_rgb){0.580, 0.000, 0.545};
    case JT_VERDICT_UNDETERMINED:
        return (jt_plot_rgb){0.545, 0.353, 0.169};
    case JT_VERDICT_PENDING:
    case JT_VERDICT_UNCHECKED:
        break;
    }
    return (jt_plot_rgb){0.690, 0.690, 0.690};
}

jt_plot_rgb jt_plot_no_distance_colour(void) { return (jt_plot_rgb){0.925, 0.925, 0.925}; }

/* ---- the map's data ----------------------------------------------------------------------- */

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* Sorts v[0..n) and drops repeats; returns the count left. */
static int sort_unique(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    int k = 0;
    for (int i = 0; i < n; i++) {
        if (k == 0 || v[i] != v[k - 1]) {
            v[k++] = v[i];
        }
    }
    return k;
}

jt_status jt_plot_vr_map_init(jt_plot_vr_map *m, const jt_plot_cell *cells, int n, jt_error *err)
{
    size_t count = (size_t)(n > 0 ? n : 1);
    m->cells = malloc(count * sizeof *m->cells);
    m->vs = malloc(count * sizeof *m->vs);
    m->rs = malloc(count * sizeof *m->rs);
    if (m->cells == NULL || m->vs == NULL || m->rs == NULL) {
        jt_plot_vr_map_free(m);
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for a map of %d states", n);
    }
    for (int i = 0; i < n; i++) {
        m->cells[i] = cells[i];
        m->vs[i] = cells[i].v;
        m->rs[i] = cells[i].r;
    }
    m->n = n;
    m->nv = sort_unique(m->vs, n);
    m->nr = sort_unique(m->rs, n);
    return JT_OK;
}

void jt_plot_vr_map_free(jt_plot_vr_map *m)
{
    free(m->cells);
    free(m->vs);
    free(m->rs);
    m->cells = NULL;
    m->vs = m->rs = NULL;
    m->n = m->nv = m->nr = 0;
}

/* A round number (1, 2 or 5 times a power of ten) at or above x > 0. */
static double nice_ceil(double x)
{
    double p = pow(10.0, floor(log10(x)));
    for (int k = 0; k < 4; k++) {
        const double steps[] = {1.0, 2.0, 5.0, 10.0};
        if (steps[k] * p >= x * (1.0 - 1e-12)) {
            return steps[k] * p;
        }
    }
    return 10.0 * p;
}

jt_plot_range jt_plot_distance_range(const jt_plot_cell *cells, int n, double margin)
{
    double hi = isfinite(margin) && margin > 0.0 ? margin : 0.0;
    for (int i = 0; i < n; i++) {
        hi = isfinite(cells[i].d_pass) ? fmax(hi, cells[i].d_pass) : hi;
    }
    return (jt_plot_range){0.0, hi > 0.0 ? nice_ceil(hi) : 1.0};
}

/* ---- geometry ----------------------------------------------------------------------------- */

enum { VR_LEFT = 92, VR_RIGHT = 200, VR_TOP = 56, VR_BOTTOM = 92, VR_GAP = 3 };

jt_plot_frame jt_plot_vr_frame(const jt_plot_vr_map *m, int width, int height)
{
    int aw = width - VR_LEFT - VR_RIGHT, ah = height - VR_TOP - VR_BOTTOM;
    int nv = m->nv > 0 ? m->nv : 1, nr = m->nr > 0 ? m->nr : 1;
    /* whole-pixel cells, no wider than 2.5 times their height nor taller than wide: a map
     * of few states stays a grid of cells rather than a few long bars */
    int cw = aw / nv, ch = ah / nr;
    cw = cw > 5 * ch / 2 ? 5 * ch / 2 : cw;
    ch = ch > cw ? cw : ch;
    int w = cw * nv, h = ch * nr;
    return (jt_plot_frame){VR_LEFT + (aw - w) / 2, VR_TOP + (ah - h) / 2, w, h};
}

static int index_of(const double *v, int n, double x)
{
    for (int i = 0; i < n; i++) {
        if (v[i] == x) {
            return i;
        }
    }
    return 0;
}

jt_plot_frame jt_plot_vr_cell(const jt_plot_vr_map *m, const jt_plot_frame *f, int k)
{
    int cw = f->w / (m->nv > 0 ? m->nv : 1), ch = f->h / (m->nr > 0 ? m->nr : 1);
    int iv = index_of(m->vs, m->nv, m->cells[k].v), ir = index_of(m->rs, m->nr, m->cells[k].r);
    /* R grows upwards: the highest rate of descent on the top row */
    int x0 = f->x0 + iv * cw, y0 = f->y0 + (m->nr - 1 - ir) * ch;
    return (jt_plot_frame){x0 + VR_GAP / 2 + 1, y0 + VR_GAP / 2 + 1, cw - VR_GAP, ch - VR_GAP};
}

int jt_plot_vr_ring(const jt_plot_frame *cell)
{
    int s = cell->w < cell->h ? cell->w : cell->h;
    int r = s / 7;
    return r < 2 ? 2 : (r > 7 ? 7 : r);
}

/* ---- drawing ------------------------------------------------------------------------------ */

static double vr_font(int width) { return fmax(9.0, fmin(15.0, width / 72.0)); }

static void fill_rect(cairo_t *cr, double x, double y, double w, double h, jt_plot_rgb c)
{
    jt_plot_set_rgb(cr, c);
    cairo_rectangle(cr, x, y, w, h);
    cairo_fill(cr);
}

/* Black or white text, whichever stands out from the fill. */
static jt_plot_rgb ink_on(jt_plot_rgb fill)
{
    double lum = 0.2126 * fill.r + 0.7152 * fill.g + 0.0722 * fill.b;
    return lum < 0.45 ? (jt_plot_rgb){1.0, 1.0, 1.0} : (jt_plot_rgb){0.0, 0.0, 0.0};
}

/* A state outside a model's range (the summary's validity: beyond autorotation, in the vortex
 * ring, a fit held at its end, a polar extrapolated): a black triangle in the fill's top right
 * corner (x, y), where the index and the distance never go. */
static void validity_mark(cairo_t *cr, double x, double y, double cell)
{
    double s = fmax(6.0, fmin(14.0, 0.22 * cell));
    jt_plot_set_rgb(cr, (jt_plot_rgb){0.0, 0.0, 0.0});
    cairo_move_to(cr, x, y);
    cairo_line_to(cr, x - s, y);
    cairo_line_to(cr, x, y + s);
    cairo_close_path(cr);
    cairo_fill(cr);
}

/* A probability's place on the map's log scale: 0 at 0.1 % and below, 1 at 100 %. */
double jt_plot_probability_t(double p)
{
    return fmin(1.0, fmax(0.0, (log10(fmax(p, 1e-3)) + 3.0) / 3.0));
}

static jt_plot_rgb cell_fill(const jt_plot_vr_map *m, const jt_plot_cell *c)
{
    if (m->probability) { /* dark = likely, as dark = close on the distance map */
        return isfinite(c->p_high) ? jt_plot_distance_colour(1.0 - jt_plot_probability_t(c->p_high))
                                   : jt_plot_no_distance_colour();
    }
    return isfinite(c->d_pass) ? jt_plot_distance_colour(jt_plot_range_t(m->dist, c->d_pass))
                               : jt_plot_no_distance_colour();
}

static void cell_value(const jt_plot_vr_map *m, const jt_plot_cell *c, char *buf, size_t size)
{
    if (m->probability) {
        snprintf(buf, size, "<%.2g%%", 100.0 * c->p_high);
    } else {
        snprintf(buf, size, "%.3f m", c->d_pass);
    }
}

static void draw_cell(cairo_t *cr, const jt_plot_vr_map *m, const jt_plot_frame *f, int k,
                      double page_font)
{
    const jt_plot_cell *c = &m->cells[k];
    jt_plot_frame r = jt_plot_vr_cell(m, f, k);
    int ring = jt_plot_vr_ring(&r);
    /* the cell's text grows with a large cell, within reason */
    double font = fmin(1.4 * page_font, fmax(page_font, fmin(r.w, r.h) / 6.0));
    bool has_d = isfinite(m->probability ? c->p_high : c->d_pass);
    jt_plot_rgb fill = cell_fill(m, c);
    fill_rect(cr, r.x0, r.y0, r.w, r.h, jt_plot_verdict_colour(c->verdict));
    fill_rect(cr, r.x0 + ring, r.y0 + ring, r.w - 2 * ring, r.h - 2 * ring, fill);
    if (c->verdict == JT_VERDICT_FAILED) { /* no number to show: a cross says "no result" */
        cairo_save(cr);
        cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
        jt_plot_set_rgb(cr, jt_plot_verdict_colour(c->verdict));
        cairo_set_line_width(cr, 1.5);
        cairo_move_to(cr, r.x0 + ring, r.y0 + ring);
        cairo_line_to(cr, r.x0 + r.w - ring, r.y0 + r.h - ring);
        cairo_move_to(cr, r.x0 + r.w - ring, r.y0 + ring);
        cairo_line_to(cr, r.x0 + ring, r.y0 + r.h - ring);
        cairo_stroke(cr);
        cairo_restore(cr);
    }
    if (c->outside_model) {
        validity_mark(cr, r.x0 + r.w - ring, r.y0 + ring, fmin(r.w, r.h));
    }
    /* the index, and the distance when the cell is tall enough for a second line */
    char buf[32];
    double cx = r.x0 + 0.5 * r.w, cy = r.y0 + 0.5 * r.h;
    bool two = has_d && r.h - 2 * ring > 2.6 * font && r.w - 2 * ring > 3.2 * font;
    cairo_set_font_size(cr, font * 0.8);
    snprintf(buf, sizeof buf, "%d", c->state);
    if (r.w - 2 * ring > 1.4 * font && r.h - 2 * ring > font) {
        if (c->verdict == JT_VERDICT_FAILED) { /* the index on a patch of fill, over the cross */
            cairo_text_extents_t e;
            cairo_text_extents(cr, buf, &e);
            fill_rect(cr, cx - 0.5 * e.width - 3.0, cy - 0.5 * e.height - 3.0, e.width + 6.0,
                      e.height + 6.0, fill);
        }
        jt_plot_set_rgb(cr, ink_on(fill));
        jt_plot_text_at(cr, cx, two ? cy - 0.15 * font : cy, 0.5, two ? 1.0 : 0.5, buf);
    }
    if (two) {
        cell_value(m, c, buf, sizeof buf);
        jt_plot_text_at(cr, cx, cy + 0.25 * font, 0.5, 0.0, buf);
    }
    cairo_set_font_size(cr, page_font);
}

/* The boundary between verdicts: a black bar in the gap between two neighbouring cells (in V
 * or in R) of different verdicts, so the envelope's edge reads at a glance. The bar fills the
 * gap exactly and no cell pixel. */
static void draw_boundaries(cairo_t *cr, const jt_plot_vr_map *m, const jt_plot_frame *f)
{
    int nv = m->nv > 0 ? m->nv : 1, nr = m->nr > 0 ? m->nr : 1;
    int cw = f->w / nv, ch = f->h / nr;
    const jt_plot_rgb black = {0.0, 0.0, 0.0};
    for (int a = 0; a < m->n; a++) {
        int va = index_of(m->vs, m->nv, m->cells[a].v), ra = index_of(m->rs, m->nr, m->cells[a].r);
        for (int b = 0; b < m->n; b++) {
            int vb = index_of(m->vs, m->nv, m->cells[b].v);
            int rb = index_of(m->rs, m->nr, m->cells[b].r);
            if (m->cells[a].verdict == m->cells[b].verdict) {
                continue;
            }
            int x = f->x0 + va * cw, y = f->y0 + (m->nr - 1 - ra) * ch; /* a's cell corner */
            if (vb == va + 1 && rb == ra) { /* b right of a */
                /* the gap's pixels, and its junctions above and below: corners close */
                fill_rect(cr, x + cw - 1, y - 1, VR_GAP, ch + VR_GAP, black);
            } else if (rb == ra + 1 && vb == va) { /* b above a */
                fill_rect(cr, x, y - 1, cw, VR_GAP, black);
            }
        }
    }
}

static void fmt_value(char *buf, size_t size, double v)
{
    snprintf(buf, size, "%.4g", fabs(v) < 1e-9 ? 0.0 : v);
}

static void vr_axes(cairo_t *cr, const jt_plot_vr_map *m, const jt_plot_frame *f, double font)
{
    char buf[64];
    jt_plot_set_rgb(cr, (jt_plot_rgb){0.0, 0.0, 0.0});
    int cw = f->w / (m->nv > 0 ? m->nv : 1), ch = f->h / (m->nr > 0 ? m->nr : 1);
    /* labels every k-th column when the numbers would overlap */
    int step = 1;
    while (step < m->nv && cw * step < 3.5 * font) {
        step++;
    }
    for (int i = 0; i < m->nv; i += step) {
        fmt_value(buf, sizeof buf, m->vs[i]);
        jt_plot_text_at(cr, f->x0 + (i + 0.5) * cw, f->y0 + f->h + 6.0, 0.5, 0.0, buf);
    }
    int rstep = 1;
    while (rstep < m->nr && ch * rstep < 1.6 * font) {
        rstep++;
    }
    for (int i = 0; i < m->nr; i += rstep) {
        fmt_value(buf, sizeof buf, m->rs[i]);
        jt_plot_text_at(cr, f->x0 - 8.0, f->y0 + (m->nr - 0.5 - i) * ch, 1.0, 0.5, buf);
    }
    snprintf(buf, sizeof buf, "airspeed V (%s)", m->v_unit);
    jt_plot_text_at(cr, f->x0 + 0.5 * f->w, f->y0 + f->h + 12.0 + 1.4 * font, 0.5, 0.0, buf);
    snprintf(buf, sizeof buf, "rate of descent R (%s, + down)", m->r_unit);
    jt_plot_text_vertical(cr, 0.8 * font + 6.0, f->y0 + 0.5 * f->h, buf);
}

/* The verdict colours as small rings, top left at (x, y). */
static void verdict_legend(cairo_t *cr, double x, double y, double font)
{
    const jt_verdict order[] = {JT_VERDICT_CLEAR,   JT_VERDICT_MARGIN,       JT_VERDICT_COLLISION,
                                JT_VERDICT_HANG_UP, JT_VERDICT_UNDETERMINED, JT_VERDICT_FAILED,
                                JT_VERDICT_PENDING};
    const char *names[] = {"clear",        "margin", "collision",        "hang-up",
                           "undetermined", "failed", "pending/unchecked"};
    double s = font;
    jt_plot_set_rgb(cr, (jt_plot_rgb){0.0, 0.0, 0.0});
    jt_plot_text_at(cr, x - 8.0, y, 0.0, 0.5, "verdict (cell border)");
    for (int i = 0; i < 7; i++) {
        y += 1.6 * font;
        fill_rect(cr, x, y - 0.5 * s, s, s, jt_plot_verdict_colour(order[i]));
        fill_rect(cr, x + 3.0, y - 0.5 * s + 3.0, s - 6.0, s - 6.0, jt_plot_no_distance_colour());
        jt_plot_set_rgb(cr, (jt_plot_rgb){0.0, 0.0, 0.0});
        jt_plot_text_at(cr, x + s + 8.0, y, 0.0, 0.5, names[i]);
    }
    y += 1.6 * font;
    fill_rect(cr, x, y - 0.5 * s, s, s, jt_plot_no_distance_colour());
    validity_mark(cr, x + s, y - 0.5 * s, 2.0 * s);
    jt_plot_set_rgb(cr, (jt_plot_rgb){0.0, 0.0, 0.0});
    jt_plot_text_at(cr, x + s + 8.0, y, 0.0, 0.5, "outside a model");
    y += 1.6 * font;
    fill_rect(cr, x, y - 1.5, s, 3.0, (jt_plot_rgb){0.0, 0.0, 0.0});
    jt_plot_text_at(cr, x + s + 8.0, y, 0.0, 0.5, "verdict boundary");
}

/* The distance colour bar, the margin marked on it, and the verdict legend below it. */
static void vr_legend(cairo_t *cr, const jt_plot_vr_map *m, int width, int height, double font)
{
    double x = width - VR_RIGHT + 30.0, w = 18.0, top = VR_TOP + 4.0;
    double bottom = top + fmax(60.0, 0.5 * (height - VR_TOP - VR_BOTTOM));
    cairo_pattern_t *g = cairo_pattern_create_linear(0.0, bottom, 0.0, top);
    for (int i = 0; i < N_DSTOPS; i++) {
        cairo_pattern_add_color_stop_rgb(g, (double)i / (N_DSTOPS - 1), dstops[i][0],
                                         dstops[i][1], dstops[i][2]);
    }
    cairo_rectangle(cr, x, top, w, bottom - top);
    cairo_set_source(cr, g);
    cairo_fill_preserve(cr);
    cairo_pattern_destroy(g);
    jt_plot_set_rgb(cr, (jt_plot_rgb){0.0, 0.0, 0.0});
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
    char buf[64];
    for (int i = 0; i <= (m->probability ? 3 : 4); i++) {
        double v = m->dist.lo + i * (m->dist.hi - m->dist.lo) / 4.0;
        double y = bottom - i * (bottom - top) / 4.0;
        snprintf(buf, sizeof buf, "%.3g", v);
        if (m->probability) { /* 100 % at the dark bottom, 0.1 % at the light top */
            y = bottom - i * (bottom - top) / 3.0;
            snprintf(buf, sizeof buf, "%g %%", 100.0 * pow(10.0, -i));
        }
        cairo_move_to(cr, x + w, y);
        cairo_line_to(cr, x + w + 4.0, y);
        cairo_stroke(cr);
        jt_plot_text_at(cr, x + w + 7.0, y, 0.0, 0.5, buf);
    }
    jt_plot_text_at(cr, x - 8.0, top - 10.0, 0.0, 1.0,
                    m->probability ? "P(collision) <= (95 %)" : "closest pass (m)");
    if (!m->probability && isfinite(m->margin) && m->margin > 0.0 && m->margin <= m->dist.hi) {
        double y = bottom - (bottom - top) * jt_plot_range_t(m->dist, m->margin);
        jt_plot_set_rgb(cr, jt_plot_verdict_colour(JT_VERDICT_MARGIN));
        cairo_set_line_width(cr, 2.5);
        cairo_move_to(cr, x - 5.0, y);
        cairo_line_to(cr, x + w, y);
        cairo_stroke(cr);
        jt_plot_text_at(cr, x - 8.0, y, 1.0, 0.5, "margin");
    }
    verdict_legend(cr, x, bottom + 1.2 * font + 8.0, font);
}

static int count_outside_model(const jt_plot_vr_map *m)
{
    int n = 0;
    for (int i = 0; i < m->n; i++) {
        n += m->cells[i].outside_model;
    }
    return n;
}

static int count_verdict(const jt_plot_vr_map *m, jt_verdict v)
{
    int n = 0;
    for (int i = 0; i < m->n; i++) {
        n += m->cells[i].verdict == v;
    }
    return n;
}

void jt_plot_vr_draw(cairo_t *cr, const jt_plot_vr_map *m, int width, int height)
{
    double font = vr_font(width);
    jt_plot_page(cr, font);
    jt_plot_frame f = jt_plot_vr_frame(m, width, height);
    cairo_save(cr);
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE); /* exact cell pixels */
    for (int k = 0; k < m->n; k++) {
        draw_cell(cr, m, &f, k, font);
    }
    draw_boundaries(cr, m, &f);
    cairo_restore(cr);
    vr_axes(cr, m, &f, font);
    vr_legend(cr, m, width, height, font);
    char buf[512];
    snprintf(buf, sizeof buf, "%s: %senvelope at %s", m->series,
             m->probability ? "probability of a collision over the " : "", m->slice);
    jt_plot_set_rgb(cr, (jt_plot_rgb){0.0, 0.0, 0.0});
    cairo_set_font_size(cr, font * 1.15);
    jt_plot_text_at(cr, 0.5 * width, 0.5 * VR_TOP - 6.0, 0.5, 0.5, buf);
    cairo_set_font_size(cr, font * 0.85);
    /* two lines: the counts, then the key (one would not fit a page's width) */
    snprintf(buf, sizeof buf,
             "%d states: %d clear, %d margin, %d collision, %d hang-up, %d undetermined, %d "
             "failed, %d pending or unchecked; %d outside a model's range",
             m->n, count_verdict(m, JT_VERDICT_CLEAR), count_verdict(m, JT_VERDICT_MARGIN),
             count_verdict(m, JT_VERDICT_COLLISION), count_verdict(m, JT_VERDICT_HANG_UP),
             count_verdict(m, JT_VERDICT_UNDETERMINED), count_verdict(m, JT_VERDICT_FAILED),
             count_verdict(m, JT_VERDICT_PENDING) + count_verdict(m, JT_VERDICT_UNCHECKED),
             count_outside_model(m));
    jt_plot_text_at(cr, 0.5 * width, height - 8.0 - 1.3 * font, 0.5, 1.0, buf);
    if (m->probability) {
        snprintf(buf, sizeof buf,
                 "Fill: the one-sided 95 %% upper bound on P(collision) from %d samples a state "
                 "(grey: pending); number: the state", m->samples);
    } else {
        snprintf(buf, sizeof buf, "Fill: the closest pass (grey: none); number: the state (the "
                 "summary's `state`)");
    }
    jt_plot_text_at(cr, 0.5 * width, height - 8.0, 0.5, 1.0, buf);
}
