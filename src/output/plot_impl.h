/* Private geometry and colours of the polar plots (polar_plot.c), shared with the tests so they
 * can find the pixel of a direction and the colour of a value without re-deriving them. */
#ifndef JETTISON_PLOT_IMPL_H
#define JETTISON_PLOT_IMPL_H

#include "jettison/output.h"

typedef struct jt_plot_rgb {
    double r, g, b; /* 0..1 */
} jt_plot_rgb;

/* The colour of t in [0, 1] (clamped): dark blue (0) - white (0.5) - dark red (1). */
jt_plot_rgb jt_plot_colormap(double t);

typedef struct jt_plot_range {
    double lo, hi; /* lo < hi */
} jt_plot_range;

/* The colour range of coefficient k of a polar: its grid values, widened to +-max|v| when they
 * have both signs (so white is 0), and to a non-empty interval when they are all equal. */
jt_plot_range jt_plot_coef_range(const jt_polar *p, int k);
/* v's position in the range, 0..1 (clamped). */
double jt_plot_range_t(jt_plot_range r, double v);

typedef struct jt_plot_frame { /* the plotting area in an image, whole pixels */
    int x0, y0, w, h;
} jt_plot_frame;

/* The plotting area of a width x height map or Mollweide image: 2:1, leaving room for the
 * title, axis labels and colour bar. */
jt_plot_frame jt_plot_data_frame(int width, int height);

/* Image coordinates (pixels from the top left) of a direction on the alpha-beta map. */
void jt_plot_map_xy(const jt_plot_frame *f, double alpha_deg, double beta_deg, double *x,
                    double *y);
/* The direction at image point (x, y) of the map; false outside the frame. */
bool jt_plot_map_angles(const jt_plot_frame *f, double x, double y, double *alpha_deg,
                        double *beta_deg);

/* Mollweide auxiliary angle theta of latitude phi (rad): 2 theta + sin 2 theta = pi sin phi,
 * solved by Newton's method (Snyder, Map Projections - A Working Manual, eq. 31-4). */
double jt_plot_mollweide_theta(double phi);
/* Image coordinates of a direction on the Mollweide view (the ellipse fills the frame). */
void jt_plot_mollweide_xy(const jt_plot_frame *f, double alpha_deg, double beta_deg, double *x,
                          double *y);
/* The inverse (Snyder eq. 31-6..8); false outside the ellipse. */
bool jt_plot_mollweide_angles(const jt_plot_frame *f, double x, double y, double *alpha_deg,
                              double *beta_deg);

#endif
