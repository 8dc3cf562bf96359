/* Private geometry and colours of the plots (polar_plot.c, env_plot*.c), shared with the tests
 * so they can find the pixel of a direction, a state's cell or a point and the colour of a value
 * without re-deriving them. */
#ifndef JETTISON_PLOT_IMPL_H
#define JETTISON_PLOT_IMPL_H

#include "jettison/plots.h"

#include <stdint.h>

typedef struct jt_plot_rgb {
    double r, g, b; /* 0..1 */
} jt_plot_rgb;

/* The colour of t in [0, 1] (clamped) on the ramp through n evenly spaced stops (RGB, 0..1);
 * NaN gives nan_t's colour. */
jt_plot_rgb jt_plot_ramp(const double (*stops)[3], int n, double t, double nan_t);
/* The colour of t in [0, 1] (clamped): dark blue (0) - white (0.5) - dark red (1). */
jt_plot_rgb jt_plot_colormap(double t);
/* name (fallback when NULL or empty) for a file name: letters, digits, '-', '_' and '.' kept,
 * anything else as '_'. */
void jt_plot_safe_name(const char *name, const char *fallback, char *out, size_t size);
/* The output options in range: a format, 320..8000 x 200..8000 pixels (JT_ERR_INPUT). */
jt_status jt_plot_check_opts(const jt_plot_opts *o, jt_error *err);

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

/* ---- PNG read-back, for the tests (no cairo headers needed) -------------------------------- */

typedef struct jt_plot_image {
    int w, h;
    uint32_t *px; /* w h pixels, row by row, 0xAARRGGBB */
} jt_plot_image;
jt_status jt_plot_image_read(const char *path, jt_plot_image *out, jt_error *err);
/* The colour of pixel (x, y); NaN outside the image. */
jt_plot_rgb jt_plot_image_at(const jt_plot_image *im, int x, int y);
void jt_plot_image_free(jt_plot_image *im);

/* ---- envelope maps: the V-R plane of one slice (env_plot_vr.c) ----------------------------- */

/* The minimum distance's sequential scale, t in [0, 1] (clamped; NaN as 0): dark blue (0, the
 * meshes touch) to near-white (1, far apart). One hue, so it never reads as a verdict colour. */
jt_plot_rgb jt_plot_distance_colour(double t);
/* The verdict colours: green clear, amber margin, red collision, dark grey failed, light grey
 * pending and unchecked. */
jt_plot_rgb jt_plot_verdict_colour(jt_verdict v);
/* The fill of a cell without a distance (failed, pending, unchecked). */
jt_plot_rgb jt_plot_no_distance_colour(void);

typedef struct jt_plot_cell { /* one state on the map */
    int state;           /* its index in the series (the summary's `state`) */
    double v, r;         /* V and R in the summary's units */
    jt_verdict verdict;
    double d_pass;       /* m: the closest pass, the figure the map is filled by (0 for a
                            collision); NaN when the store passes no part */
    bool outside_model;  /* the state lies outside a model's range (marked): the summary's
                            validity, the polar extrapolated included */
    double p_high;       /* the one-sided 95 % upper bound on P(collision) over the state's
                            uncertainty samples, what a probability map is filled by; NaN
                            without an uncertainty or while a sample is pending */
} jt_plot_cell;

typedef struct jt_plot_vr_map { /* the states of one (S, T, A) slice of a series */
    char series[128];
    char tag[128];      /* "S<s>_T<t>_A<a>", the slice in the file name */
    char slice[192];    /* "S 0 deg, T ISA+15, A 1000 ft", for the title */
    char v_unit[16], r_unit[16];
    double margin;      /* m, the clearance margin (NaN when not known) */
    jt_plot_range dist; /* m: the colour range of the distances, the same for a series' slices */
    bool probability;   /* filled by the cells' p_high (a log scale, 0.1 % to 100 %) instead of
                           their d_pass */
    int samples;        /* per state, for the probability map's key */
    int n;
    jt_plot_cell *cells;
    int nv, nr;         /* distinct V and R values, ascending: the columns and rows */
    double *vs, *rs;
} jt_plot_vr_map;

typedef struct jt_plot_vr_maps {
    int n;
    jt_plot_vr_map *maps; /* in order of each slice's first state */
} jt_plot_vr_maps;

/* Fills m from n cells (copied): the distinct V and R values; series, tag, slice, units, margin
 * and dist are the caller's. */
jt_status jt_plot_vr_map_init(jt_plot_vr_map *m, const jt_plot_cell *cells, int n,
                              jt_error *err);
void jt_plot_vr_map_free(jt_plot_vr_map *m);
/* The slices of a series of a run, from its summary rows (jt_run_data_state). */
jt_status jt_plot_vr_maps_build(const jt_run_data *d, int series, jt_plot_vr_maps *out,
                                jt_error *err);
void jt_plot_vr_maps_free(jt_plot_vr_maps *m);
/* The distance colour range of a series: 0 to a round value at or above its largest distance
 * and its margin. */
jt_plot_range jt_plot_distance_range(const jt_plot_cell *cells, int n, double margin);

/* The area of the cells in a width x height map image. */
jt_plot_frame jt_plot_vr_frame(const jt_plot_vr_map *m, int width, int height);
/* Cell k's rectangle (whole pixels): the verdict ring is its outer jt_plot_vr_ring pixels, the
 * rest is filled with the distance colour, the state index written in its middle. */
jt_plot_frame jt_plot_vr_cell(const jt_plot_vr_map *m, const jt_plot_frame *f, int k);
int jt_plot_vr_ring(const jt_plot_frame *cell);
/* A probability's place on the probability map's scale (log10, 0 at 0.1 %, 1 at 100 %); the
 * cell's fill is jt_plot_distance_colour(1 - t). */
double jt_plot_probability_t(double p);

/* ---- state plots: distance over time, side and top views (env_plot_state.c) ---------------- */

typedef struct jt_plot_axes { /* a map of data (u, v) into a frame, linear in u */
    jt_plot_frame f;
    double u_lo, u_hi, v_lo, v_hi;
    bool v_down; /* v grows downwards (the views: z and y); else upwards */
    bool v_log;  /* v on a log scale (0 < v_lo < v_hi; smaller v drawn at v_lo) */
} jt_plot_axes;
void jt_plot_axes_xy(const jt_plot_axes *a, double u, double v, double *x, double *y);
/* The plot frame of a state plot of width x height pixels (env_plot_view.c): margins in pixels
 * (the titles sit in the top one). */
enum { ST_LEFT = 78, ST_RIGHT = 28, ST_TOP = 56, ST_BOTTOM = 62 };
jt_plot_frame jt_plot_state_frame(int width, int height);

enum { JT_PLOT_SIDE = 0, JT_PLOT_TOP = 1, JT_PLOT_OUTLINES = 8 };

typedef struct jt_plot_state_data { /* what the plots of one state draw; pointers borrowed */
    char series[128];
    int state;
    char title[512];           /* series, state, V R S T A and the verdict */
    jt_state_record rec;
    double margin;             /* m; NaN when not known */
    const jt_run_traj *tr;
    const jt_mesh *heli, *store; /* helicopter axes and store mesh frame; NULL: no views */
    jt_mesh *own_heli;           /* heli when the state's rotor is flapped (owned), else NULL */
    int n_outlines;            /* store outlines drawn, at these times and poses */
    double outline_t[JT_PLOT_OUTLINES];
    jt_pose outline_pose[JT_PLOT_OUTLINES];
    int n_hist;                /* the distance over time drawn: the stored history, or ... */
    const double *hist_t, *hist_d; /* s, m */
    bool hist_computed;        /* ... without one (and with the meshes) computed here at the
                                  trajectory's samples, the mount exempt as in the check */
    double *own_hist;          /* that computed history's storage (t then d) */
    bool has_closest;          /* the closest points at the minimum (helicopter axes) */
    jt_vec3 closest_heli, closest_store;
} jt_plot_state_data;

/* Gathers what the plots of a state draw: its summary row, its stored trajectory (owned by s),
 * the margin and, when the run was opened with load_meshes, the meshes and the store's poses
 * at the outline times. JT_ERR_USAGE for a series or state out of range; JT_ERR_INPUT for a
 * state without a trajectory. Free with jt_plot_state_free. */
jt_status jt_plot_state_load(const jt_run_data *d, int series, int state, jt_plot_state_data *s,
                             jt_error *err);
void jt_plot_state_free(jt_plot_state_data *s);
/* The outline times of a state: evenly spaced from the release to the contact, or to when the
 * store leaves the views' zoom box (the helicopter's box grown by a quarter of its largest
 * side; heli NULL: the end), with the time of the minimum distance. Returns their count. */
int jt_plot_outline_times(const jt_run_traj *tr, const jt_state_record *rec, const jt_mesh *heli,
                          double t[JT_PLOT_OUTLINES]);
/* The distance plot's axes: time horizontal, distance (m) upwards on a log scale (from 1 mm at
 * most, the distances' tolerance, so an approach to contact and a separation of metres both
 * read). */
jt_plot_axes jt_plot_distance_axes(const jt_plot_state_data *s, int width, int height);
/* A view's axes, equal scales: side x right and z down, top x right and y down (metres,
 * helicopter axes); u, v are those coordinates. They frame the helicopter, the store's outlines
 * and its path until it leaves the zoom box (jt_plot_outline_times). */
jt_plot_axes jt_plot_view_axes(const jt_plot_state_data *s, int view, int width, int height);
/* The view coordinates (u, v) of a point in helicopter axes. */
void jt_plot_view_uv(int view, jt_vec3 p_heli, double *u, double *v);
/* The views' colours: the helicopter's silhouette and its edge, the store's path. */
jt_plot_rgb jt_plot_heli_colour(void);
jt_plot_rgb jt_plot_heli_edge_colour(void);
jt_plot_rgb jt_plot_path_colour(void);

#endif
