/* Private drawing entry points of the envelope and state plots (env_plot*.c). */
#ifndef JETTISON_ENV_PLOT_H
#define JETTISON_ENV_PLOT_H

#include "output/plot_draw.h"

/* The V-R map of one slice on a width x height page (env_plot_vr.c). */
void jt_plot_vr_draw(cairo_t *cr, const jt_plot_vr_map *m, int width, int height);

/* The rasters of a view, made once for both formats (env_plot_raster.c): the helicopter's
 * silhouette and its parts' edges, the store's outlines filled and their edges; w x h 8-bit
 * coverage masks (stride w; heli NULL without a helicopter mesh). */
typedef struct jt_plot_layers {
    int w, h;
    unsigned char *heli, *heli_edge, *store, *store_edge;
} jt_plot_layers;
jt_status jt_plot_layers_make(const jt_plot_state_data *s, int view, int w, int h,
                              jt_plot_layers *out, jt_error *err);
void jt_plot_layers_free(jt_plot_layers *l);

/* The distance over time and the two views of one state (env_plot_state.c). */
void jt_plot_distance_draw(cairo_t *cr, const jt_plot_state_data *s, int width, int height);
void jt_plot_view_draw(cairo_t *cr, const jt_plot_state_data *s, int view,
                       const jt_plot_layers *l, int width, int height);

/* An 8-bit coverage mask of the silhouette of a mesh in a view (env_plot_raster.c): the
 * projections through a of the triangles of one part (-1: all), placed by pose (NULL: the
 * mesh's own frame), scan-converted
 * at 4 samples per pixel into a w x h image (stride w). Linear in the triangles and the pixels
 * they cover, so the 226k triangles of a helicopter take milliseconds. NULL without memory. */
unsigned char *jt_plot_silhouette(const jt_mesh *m, int part, const jt_pose *pose, int view,
                                  const jt_plot_axes *a, int w, int h);
/* The mask's edge (its coverage grown by r pixels, less itself), merged into edge by maximum. */
void jt_plot_mask_edge(const unsigned char *mask, int w, int h, int r, unsigned char *edge);
/* Paints colour through the mask at the image origin. */
void jt_plot_paint_mask(cairo_t *cr, const unsigned char *mask, int w, int h, jt_plot_rgb colour,
                        double alpha);

#endif
