/* One flight state of a run as an animated glTF file: jettison view (docs/gltf.md). The run is
 * read through jt_run_data (run_data.h). */
#ifndef JETTISON_GLTF_H
#define JETTISON_GLTF_H

#include "jettison/core.h"
#include "jettison/run_data.h"

/* Which body stands still in the file (docs/gltf.md). */
typedef enum jt_gltf_frame {
    JT_GLTF_FRAME_HELICOPTER, /* the helicopter fixed, the store moving relative to it: what
                                 the clearance checked */
    JT_GLTF_FRAME_GROUND      /* both moving in the ground frame (NED at the release) */
} jt_gltf_frame;

/* What a file holds (docs/gltf.md, "Partial files"): a report that shows many states of one
 * series writes the helicopter once and a store file per state, both placed in the helicopter
 * frame, so that a viewer can load them into one scene. */
typedef enum jt_gltf_content {
    JT_GLTF_CONTENT_ALL,        /* default: both meshes, the animation, the markers */
    JT_GLTF_CONTENT_HELICOPTER, /* the helicopter's meshes only: no store, no animation, no
                                   markers */
    JT_GLTF_CONTENT_STORE       /* the store with its animation and the markers, no helicopter */
} jt_gltf_content;

typedef struct jt_gltf_opts {
    jt_gltf_frame frame;     /* default JT_GLTF_FRAME_HELICOPTER */
    jt_gltf_content content; /* default JT_GLTF_CONTENT_ALL; the other two need
                                JT_GLTF_FRAME_HELICOPTER */
    int max_triangles_heli;  /* the helicopter's triangles written, at most: its mesh is
                                decimated (vertex clustering per part) to fit; 0: every
                                triangle, exact; else at least 4 a part; default 60000 */
    int max_triangles_store; /* the same for the store; default 8000 */
    int sample;              /* the state's uncertainty sample (docs/uncertainty.md) written
                                instead of the nominal; default -1: the nominal */
} jt_gltf_opts;
JT_API jt_gltf_opts jt_gltf_opts_default(void);

/* What a written file holds (all but bytes also when writing failed after the reading). */
typedef struct jt_gltf_info {
    int samples; /* animation keyframes: the stored samples (0: a helicopter-only file) */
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
 * from t_contact. The main rotor (clearance.main_rotor) and every part whose name holds
 * "rotor" (any case) are translucent. opts->content may write the helicopter alone (the
 * state's mesh, its main rotor flapped; the state still needs its trajectory) or the store and
 * the markers alone. Axes: glTF's (+Y up, +Z forward, -X right): (X, Y, Z) = (-y, -z, x) of
 * helicopter or ground axes. d must be opened with load_meshes, and is used by one thread at
 * a time (as every jt_run_data). Written through a temporary file renamed over path: a failure
 * leaves nothing. The same inputs give the same bytes. info may be NULL. Errors: JT_ERR_USAGE
 * for a series or state out of range, a budget below 4 triangles a part, or a partial content
 * in JT_GLTF_FRAME_GROUND; JT_ERR_INPUT for a state without a trajectory (pending, failed);
 * JT_ERR_IO naming path when it cannot be written. */
JT_API jt_status jt_view_gltf(const jt_run_data *d, int series, int state, const char *path,
                              const jt_gltf_opts *opts, jt_gltf_info *info, jt_error *err);

#endif
