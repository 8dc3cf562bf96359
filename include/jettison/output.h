/* The output stage: pictures of what the pipeline computed, for review and reports.
 *
 * Images are written with cairo, as PNG and/or SVG. Each file is written to a temporary name
 * beside its target and renamed over it, so a failed run never leaves a half-written picture. */
#ifndef JETTISON_OUTPUT_H
#define JETTISON_OUTPUT_H

#include "jettison/core.h"
#include "jettison/polar.h"
#include "jettison/envelope.h"

typedef struct jt_plot_opts {
    bool png;          /* write .png files; default true */
    bool svg;          /* write .svg files; default true */
    int width, height; /* size of the map and Mollweide images, pixels (SVG: points);
                          default 960 x 540; at least 320 x 200, at most 8000 x 8000 */
    bool cross_validation; /* also write <name>_cv: refits the model once per sample, which
                              for kriging on hundreds of samples takes a while; default true */
} jt_plot_opts;
JT_API jt_plot_opts jt_plot_opts_default(void);

/* Writes into the existing folder dir, for each component k of the polar's kind (coefficients
 * CX CY CZ Cl Cm Cn, or a difference vector's dvx dvy dvz):
 *   <name>_<k>_map.png/.svg        alpha (vertical, -90..90 deg) x beta (horizontal, -180..180
 *                                  deg) colour map of the grid, colour bar, CFD samples marked
 *                                  (filled circles; mirrored samples hollow)
 *   <name>_<k>_mollweide.png/.svg  the same on an equal-area Mollweide view of the sphere of
 *                                  inflow directions (longitude beta, latitude alpha)
 * and <name>_cv.png/.svg: leave-one-out cross-validation, the model refitted without each
 * sample (from the samples and options the polar keeps) against the held-out value.
 * <name> is the polar's name with characters other than letters, digits, '-', '_' and '.'
 * replaced by '_'. Colours are a diverging blue-white-red scale, symmetric about 0 when the
 * values have both signs. Errors: JT_ERR_IO naming dir when it is not a folder, or naming the
 * file that could not be written; JT_ERR_INPUT for options out of range. Not thread-safe
 * against other writers of the same files; otherwise safe from many threads. */
JT_API jt_status jt_polar_plot(const jt_polar *p, const char *dir, const jt_plot_opts *opts,
                               jt_error *err);

/* ---- views of an envelope run (docs/gltf.md, docs/plots.md, docs/render.md) --------------- */
/* Each reads a run folder through jt_run_data (envelope.h). */

/* -- glTF: jettison view -- */

/* Which body stands still in the file (docs/gltf.md). */
typedef enum jt_gltf_frame {
    JT_GLTF_FRAME_HELICOPTER, /* the helicopter fixed, the store moving relative to it: what
                                 the clearance checked */
    JT_GLTF_FRAME_GROUND      /* both moving in the ground frame (NED at the release) */
} jt_gltf_frame;

typedef struct jt_gltf_opts {
    jt_gltf_frame frame;     /* default JT_GLTF_FRAME_HELICOPTER */
    int max_triangles_heli;  /* the helicopter's triangles written, at most: its mesh is
                                decimated (vertex clustering per part) to fit; 0: every
                                triangle, exact; else at least 4 a part; default 60000 */
    int max_triangles_store; /* the same for the store; default 8000 */
} jt_gltf_opts;
JT_API jt_gltf_opts jt_gltf_opts_default(void);

/* What a written file holds (all but bytes also when writing failed after the reading). */
typedef struct jt_gltf_info {
    int samples;                               /* animation keyframes: the stored samples */
    int triangles_heli, source_triangles_heli; /* written, and in the exact mesh */
    int triangles_store, source_triangles_store;
    double cell_heli, cell_store;     /* m: the largest clustering cell of a part (0: exact) */
    bool closest;                     /* the closest-point segment is in the file */
    double closest_t, closest_length; /* s, m: its time (t_min) and its exact length */
    bool contact;                     /* the contact marker is in the file */
    double contact_t;                 /* s: t_contact */
    size_t bytes;                     /* the file's size */
} jt_gltf_info;

/* Writes one flight state of a run as one animated binary glTF 2.0 file (GLB) at path: both
 * meshes (decimated for viewing as opts says; one material colour per part, the store's
 * distinct), the store's node animated over the whole stored sequence at the stored sample
 * times (LINEAR translation of its mesh origin, the reference point, and LINEAR rotation), the
 * helicopter's too in JT_GLTF_FRAME_GROUND; the closest-point segment at the minimum distance
 * between the exact meshes (against the summary's min_part_heli), shown from t_min; or, when
 * the state collided (its minimum is 0 at the contact), a marker at the contact point, shown
 * from t_contact. Axes: glTF's (+Y up, +Z forward, -X right): (X, Y, Z) = (-y, -z, x) of
 * helicopter or ground axes. d must be opened with load_meshes, and is used by one thread at
 * a time (as every jt_run_data). Written through a temporary file renamed over path: a failure leaves
 * nothing. The same inputs give the same bytes. info may be NULL. Errors: JT_ERR_USAGE for a
 * series or state out of range, or a budget below 4 triangles a part; JT_ERR_INPUT for a state
 * without a trajectory (pending, failed); JT_ERR_IO naming path when it cannot be written. */
JT_API jt_status jt_view_gltf(const jt_run_data *d, int series, int state, const char *path,
                              const jt_gltf_opts *opts, jt_gltf_info *info, jt_error *err);

/* -- envelope and state plots: jettison plot -- */

/* Called with the path of each file written (may be NULL). */
typedef void (*jt_plot_file_fn)(void *ctx, const char *path);

/* Writes into the existing folder dir the envelope maps of a run (docs/plots.md): for series
 * `series` (every series when < 0) and each of its slices (the distinct sideslip, temperature
 * and altitude of its states) <series>_vr_S<s>_T<t>_A<a>.png/.svg, the V-R plane in the
 * summary's units with one cell per state: the minimum distance as the fill (one colour scale
 * per series, with a colour bar), the verdict as the cell's border (green clear, amber margin,
 * red collision, grey failed, light grey pending or unchecked) and the state's index. <series>
 * is the name with characters other than letters, digits, '-', '_' and '.' as '_'; s, t, a are
 * the slice's values in the summary's units. opts: png, svg, width and height (NULL:
 * defaults). Errors: JT_ERR_IO naming dir when it is not a folder or the file that could not be
 * written; JT_ERR_INPUT for options out of range; JT_ERR_USAGE for a series out of range. */
JT_API jt_status jt_plot_envelope(const jt_run_data *d, int series, const char *dir,
                                  const jt_plot_opts *opts, jt_plot_file_fn written, void *ctx,
                                  jt_error *err);
/* Writes into dir the plots of one state (its index in the series, as in the summary):
 *   <series>_state<N>_distance  the distance between the meshes over time (the stored history,
 *                               else computed at the trajectory's samples), the margin, the
 *                               minimum and the first contact marked
 *   <series>_state<N>_side      the store's path relative to the helicopter seen from the
 *   <series>_state<N>_top       right (x-z, z down) and from above (x-y, y down), one scale, m:
 *                               the helicopter's silhouette, the store's outline at a few times,
 *                               the closest points at the minimum
 * The run must be opened with load_meshes (JT_ERR_USAGE otherwise, before any file is written).
 * JT_ERR_USAGE for a series or state out of range, JT_ERR_INPUT for a state without a stored
 * trajectory (pending or failed: the message says which); the rest as jt_plot_envelope. Both
 * use d from the calling thread only, as every jt_run_data call. */
JT_API jt_status jt_plot_state(const jt_run_data *d, int series, int state, const char *dir,
                               const jt_plot_opts *opts, jt_plot_file_fn written, void *ctx,
                               jt_error *err);

/* -- camera-matched renders: jettison render -- */

/* A pinhole camera fixed on the helicopter, with radial distortion (docs/render.md; the axes
 * are defined in docs/frames.md, "Camera"). Camera axes (_cam): origin at the projection
 * centre, x to the image's right, y to the image's bottom, z along the optical axis (the
 * viewing direction). Pixel coordinates (u, v) run from the image's top-left corner, u right
 * and v down; pixel (i, j) covers [i, i+1) x [j, j+1), so the image centre is (w/2, h/2).
 * Projection of p_cam = heli_from_cam^T (p_heli - pos_heli) with z_cam > near:
 *   x = x_cam / z_cam, y = y_cam / z_cam, r2 = x^2 + y^2, s = 1 + k1 r2 + k2 r2^2,
 *   u = cx + fx s x,  v = cy + fy s y.
 * Plain data: copy it freely. */
typedef struct jt_camera {
    jt_vec3 pos_heli;      /* m: the projection centre, helicopter axes from the reference point */
    jt_mat3 heli_from_cam; /* columns: the camera's x, y, z axes in helicopter axes */
    int width, height;     /* px: the image the intrinsics below are for */
    double fov;            /* rad: horizontal field of view of the undistorted pinhole */
    double fx, fy;         /* px: focal length, fx = fy = (width / 2) / tan(fov / 2) */
    double cx, cy;         /* px: principal point, from the top-left corner */
    double k1, k2;         /* radial distortion of the normalised coordinates (0: none) */
    double r2_max;         /* the largest r2 projected: beyond it s r grows no more with r (the
                              polynomial folds back), so such points are not drawn; inf if none */
    double near;           /* m: points with z_cam <= near are not drawn; default 0.05 m */
    bool size_given;       /* width and height came from the file; else 1280 x 720 until
                              jt_camera_resize sets the background photograph's size */
} jt_camera;

/* Reads a camera file (YAML, keys in docs/render.md): position, attitude [roll, pitch, yaw]
 * (3-2-1 from helicopter axes, of the camera's viewing frame: x the optical axis, y the image's
 * right, z its bottom) or look_at (a point, with an optional roll), fov or focal_length with
 * sensor_width, width and height, principal_offset, distortion {k1, k2}, near. Values carry unit
 * strings (bare: m, deg, mm, px). Errors (JT_ERR_IO: the file; JT_ERR_INPUT: an unknown or
 * missing key, a bad unit, a field of view outside 1..170 deg, ...) name the file, line and
 * field. u borrowed. */
JT_API jt_status jt_camera_load(const char *path, const jt_units *u, jt_camera *out,
                                jt_error *err);
/* The same from a loaded document's root (or any map node). */
JT_API jt_status jt_camera_from_cfg(const jt_cfg_node *map, const jt_units *u, jt_camera *out,
                                    jt_error *err);
/* Sets the image size to width x height: with size_given, the aspect ratio must match to 1 %
 * (JT_ERR_INPUT otherwise) and every pixel quantity scales by width / cam->width (the camera was
 * calibrated at another resolution); without it, fx, fy, cx, cy follow from fov at the new
 * size. */
JT_API jt_status jt_camera_resize(jt_camera *cam, int width, int height, jt_error *err);
/* The pixel (u, v) of a point in helicopter axes (the formulas above). False, with u and v set
 * to NaN, when the point is not drawn: at or behind the near plane, or beyond r2_max. u, v may
 * lie outside the image. */
JT_API bool jt_camera_project(const jt_camera *cam, jt_vec3 p_heli, double *u, double *v);

/* Wireframe images of state `state` of series `series` of a run opened with load_meshes, one
 * PNG per time (s from the release command; NULL times or n = 0: five times evenly from 0 to the
 * trajectory's end): feature edges (dihedral angle above 30 deg, open boundaries, non-manifold
 * edges) and the silhouettes of the helicopter's and the store's meshes seen from cam, hidden
 * parts removed by a depth buffer (closed, consistently oriented parts one-sided: a camera
 * inside a fairing sees out), the helicopter in cyan and the store in orange, a label with
 * series, state, flight state and time. background (NULL: none) is a PNG photograph drawn
 * beneath at its own size (the camera resized to it). out_pattern (NULL: RUN/renders/, made when
 * missing) is a folder (existing, or ending in '/') getting <series>-state-<N>-t<time>.png,
 * or a file name in which {series}, {state} and {t} are replaced ({t} required with several
 * times). Every image is rendered to a temporary file first and all are renamed at the end: on
 * failure none is written. Errors: JT_ERR_USAGE (state or time out of range, two times with one
 * name), JT_ERR_INPUT (the state has no trajectory, no meshes loaded, a JPEG or other non-PNG
 * background), JT_ERR_IO (the background or an output cannot be read or written). d is used
 * by the calling thread only, as jt_run_data requires; cam is copied. */
JT_API jt_status jt_render_state(const jt_run_data *d, int series, int state, const jt_camera *cam,
                                 const double *times, int n, const char *background,
                                 const char *out_pattern, jt_error *err);

#endif
