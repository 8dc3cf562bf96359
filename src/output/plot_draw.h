/* Private cairo helpers shared by the plot files (polar_plot.c, env_plot*.c): text placement and
 * the atomic writing of one figure as PNG or SVG. Kept apart from plot_impl.h, which the tests
 * include without cairo's headers. */
#ifndef JETTISON_PLOT_DRAW_H
#define JETTISON_PLOT_DRAW_H

#include "output/plot_impl.h"

#include <cairo.h>

/* Draws one figure on cr; ctx is the caller's data. */
typedef void (*jt_plot_draw_fn)(cairo_t *cr, const void *ctx);

/* Text with its ink box anchored at (x, y): ax, ay = 0 left/top, 0.5 centre, 1 right/bottom. */
void jt_plot_text_at(cairo_t *cr, double x, double y, double ax, double ay, const char *s);
/* The same turned by 90 degrees (reading upwards), centred on (x, y). */
void jt_plot_text_vertical(cairo_t *cr, double x, double y, const char *s);
/* An opaque ARGB32 pixel of a colour (cairo's native-endian layout). */
uint32_t jt_plot_pixel_of(jt_plot_rgb col);
static inline void jt_plot_set_rgb(cairo_t *cr, jt_plot_rgb c)
{
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
}
/* White page, the sans-serif font at size pt. */
void jt_plot_page(cairo_t *cr, double size);

/* Draws a w x h figure into a temporary file beside path and renames it over path; cairo's
 * sticky error status is read once, at the end. JT_ERR_IO naming path on failure (no file is
 * left behind). */
jt_status jt_plot_write_figure(const char *path, bool svg, int w, int h, jt_plot_draw_fn draw,
                               const void *ctx, jt_error *err);

#endif
