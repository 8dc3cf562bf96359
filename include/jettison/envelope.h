/* Steps 2 and 3 over a whole flight envelope (docs/envelope.md): the envelope file and its
 * states. Running it is run.h; reading a run's records back, run_data.h.
 *
 * A case file's `envelope:` section holds one or more calculation series: lists of airspeed V,
 * rate of descent R, sideslip S, temperature T and altitude A combined full-factorially (or an
 * explicit list of states), each series optionally overriding any other setting of the case.
 * jt_envelope_load reads the case and builds, per series, the drop case (step 2) and the
 * clearance case (step 3) from the case merged with the series' overrides. */
#ifndef JETTISON_ENVELOPE_H
#define JETTISON_ENVELOPE_H

#include "jettison/clearance.h"
#include "jettison/drop.h"

typedef struct jt_envelope jt_envelope; /* a loaded case; immutable, safe from many threads */

typedef struct jt_env_state {
    int series;      /* index of its series */
    int index;       /* the summary's `state`: 0-based within the series */
    jt_trim_query q; /* SI: V, R (m/s, + down), S (rad), dt (K from ISA), altitude (m) */
} jt_env_state;

typedef struct jt_envelope_opts {
    bool load_clearance;      /* load the meshes (their danger volume bounds every flight) */
    const char *helicopter;   /* NULL, or the helicopter geometry replacing clearance.helicopter
                                 (a mesh file or a case file): a separate result set */
    const char *result_set;   /* its name (NULL: the file's base name; "main" without one) */
    const jt_sink *sink;      /* warnings (may be NULL) */
} jt_envelope_opts;

/* Reads the case file, expands the series and loads each series' cases. Errors (an empty list,
 * duplicate states, an unknown override key, any bad input of the case) name the file, line
 * and field. u borrowed. */
JT_API jt_status jt_envelope_load(const char *case_path, const jt_units *u,
                                  const jt_envelope_opts *opts, jt_envelope **out,
                                  jt_error *err);
JT_API void jt_envelope_destroy(jt_envelope *e);

JT_API const char *jt_envelope_path(const jt_envelope *e);
JT_API int jt_envelope_series_count(const jt_envelope *e);
JT_API const char *jt_envelope_series_name(const jt_envelope *e, int series);
JT_API int jt_envelope_state_count(const jt_envelope *e, int series);
JT_API jt_env_state jt_envelope_state(const jt_envelope *e, int series, int index);
JT_API const jt_drop_case *jt_envelope_drop_case(const jt_envelope *e, int series);
/* NULL unless loaded with load_clearance. */
JT_API const jt_clear_case *jt_envelope_clear_case(const jt_envelope *e, int series);
/* The series' uncertainty (docs/uncertainty.md), read against its case; NULL without one. */
JT_API const struct jt_uq_spec *jt_envelope_uncertainty(const jt_envelope *e, int series);
/* The result set the clearance results go to ("main" unless another helicopter is given). */
JT_API const char *jt_envelope_result_set(const jt_envelope *e);

/* What `jettison plan` found at the corners. */
typedef struct jt_corner_report {
    int corners;           /* flown */
    int failed;            /* whose trim or flight failed */
    int uncovered;         /* (corner, polar) pairs whose inflow is further from the polar's CFD
                              samples than its coverage warning (jt_drop_coverage) */
    int coverage_warnings; /* warnings about that: at most one per series and polar */
} jt_corner_report;

/* The checks of `jettison plan`: trims and flies the corners of every series' box of states
 * (each distinct extreme of V, R, S, T, A). Each failing corner is reported through sink as a
 * warning. For each series and polar (the store's, the difference vector's) one warning names
 * the corners whose inflow the polar's CFD samples do not cover and the worst of them.
 * Returns JT_OK unless something could not be evaluated at all. */
JT_API jt_status jt_envelope_check_corners(const jt_envelope *e, const jt_sink *sink,
                                           jt_corner_report *out, jt_error *err);

/* The value of axis k (0 V, 1 R, 2 S, 3 T, 4 A; 5 the turn rate, 6 H, the height above the
 * ground, NaN without one) of a state in the summary's units (envelope.units), and the unit's
 * name ("kt", "ft/min", "deg", "ISA" (T as the offset, K), "K", "degC", "ft"; "deg/s", "ft"). */
JT_API double jt_envelope_display_value(const jt_envelope *e, const jt_env_state *s, int k,
                                        const char **unit);
/* The name of axis k's unit (as above): the summary's, and the one a bare number of that axis
 * is read in (T excepted: a bare temperature is degC). "" for another k. */
JT_API const char *jt_envelope_unit(const jt_envelope *e, int k);

/* ---- one flight's clearance with the main rotor's real disc (docs/clearance.md) ---- */

/* The case's main-rotor part (clearance.main_rotor) flapped over a flight's n >= 1 flapping
 * states beta[k] = {beta0, beta1c, beta1s} (rad, the first the release's; what a drop file's
 * /helicopter/flapping holds), as a mesh of its own (jt_rotor_part_mesh); *out NULL without
 * clearance.main_rotor. JT_ERR_INPUT for a trim table's helicopter (it gives no flapping). */
JT_API jt_status jt_envelope_rotor_mesh(const jt_drop_case *dc, const jt_clear_case *cc,
                                        const double (*beta)[3], int n, jt_mesh **out,
                                        jt_error *err);
/* jt_clear_trajectory of the case's helicopter and store along motion, the main-rotor part
 * replaced by rotor (jt_envelope_rotor_mesh's; NULL: the part as meshed): the rotor checked on
 * its own with its margin and folded in as its part, as `jettison run` does. opts as
 * jt_clear_case_opts gives them. */
JT_API jt_status jt_envelope_clear_motion(const jt_clear_case *cc, const jt_mesh *rotor,
                                          const jt_rel_motion *motion,
                                          const jt_clear_traj_opts *opts,
                                          jt_clear_traj_result *r, jt_error *err);

#endif
