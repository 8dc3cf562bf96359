/* Step 2 for one flight state: trim the helicopter, release the store from its mount and fly
 * it in six degrees of freedom through the rotor's downwash and the fuselage's flow field
 * (docs/flight-mechanics.md, "Store forces and release").
 *
 * The ground frame's origin is the helicopter's c.g. at t = 0, x_ned along the helicopter's
 * horizontal flight path (no wind: the flight state is relative to the air). After release the
 * helicopter keeps its trimmed steady motion, or (simulation.helicopter: 6dof) flies with frozen
 * controls, lighter by the store. The store hangs on the mount, moving with the helicopter,
 * until the release delay has passed; then the ejectors push it off and it flies. */
#ifndef JETTISON_DROP_H
#define JETTISON_DROP_H

#include "jettison/helicopter.h"
#include "jettison/store.h"
#include "jettison/trajectory.h"

/* s: simulation.duration when the case gives none; a run ends each flight once the store has
 * left the helicopter's danger volume (jt_drop_run_until) */
#define JT_DROP_DEFAULT_DURATION 10.0

typedef struct jt_units jt_units;
typedef struct jt_cfg jt_cfg;
typedef struct jt_drop_case jt_drop_case; /* immutable once loaded; safe from many threads */

/* Reads a case file: `helicopter:` (jt_heli_case_load), `store:`, `interaction:` and
 * `simulation:` (schema in docs/flight-mechanics.md, every key with its unit and default in
 * docs/case.md); polars are loaded here. store.release.ejectors may be left out (a gravity
 * release: free once the c.g. has moved release.lug_travel); store.inertia may be from_mesh
 * (jt_drop_store_inertia_source: clearance.store's mesh is loaded for it). Unknown keys, bad
 * units, non-physical mass or inertia and a mount inside the rotor disc fail with the file,
 * line and field; a file the case names that cannot be read, at the key naming it. */
JT_API jt_status jt_drop_case_load(const char *path, const jt_units *u, jt_drop_case **out,
                                   jt_error *err);
/* The same from a loaded document (borrowed, and not kept: it may be destroyed once this
 * returns; it may be a jt_cfg_merge result). Relative files resolve against the folder of
 * jt_cfg_path(cfg); errors in overridden values name the override's file, line and field. */
JT_API jt_status jt_drop_case_load_cfg(const jt_cfg *cfg, const jt_units *u, jt_drop_case **out,
                                       jt_error *err);
JT_API void jt_drop_case_destroy(jt_drop_case *c);
/* Only the case's helicopter, as jt_drop_case_load_cfg builds it (jt_drop_helicopter): the
 * helicopter section carrying the store's mass and inertia at its mount, without reading the
 * polars or the release (what `jettison trim` needs). Free *out with jt_heli_case_free. */
JT_API jt_status jt_drop_case_load_helicopter(const jt_cfg *cfg, const jt_units *u,
                                              jt_heli_case *out, jt_error *err);

/* The end of the constrained phase, t_s (docs/clearance.md, "Release and separation"): the
 * hooks are open (release.delay) and every ejector's foot has reached the end of its stroke;
 * without ejectors, the hooks are open and the store's c.g. has moved release.lug_travel from
 * its carriage position. What a rack's specification prescribes: the store's velocity and rates
 * relative to the helicopter then. */
typedef struct jt_drop_separation {
    bool reached;        /* false: a hang-up, t_s is not reached within the flight */
    double t;            /* s: t_s (NaN when not reached) */
    jt_vec3 vel_heli;    /* m/s: the store's c.g. relative to the helicopter, helicopter axes */
    jt_vec3 omega_store; /* rad/s: the store's rates relative to the helicopter, store axes */
} jt_drop_separation;

typedef struct jt_drop_result {
    jt_trim trim;
    jt_quat heli_q_ned_from_heli; /* the helicopter's trimmed attitude */
    jt_vec3 heli_vel_ned;         /* its trimmed velocity (m/s) at the release command */
    jt_vec3 heli_omega_ned;       /* the manoeuvre's angular velocity (rad/s, ground frame,
                                     constant): zero when straight, where the reference point
                                     (the data set's c.g.) is at heli_vel_ned t; else a turn's
                                     circle or a pull-up's arc (docs/flight-mechanics.md) */
    bool heli_6dof;               /* simulation.helicopter: 6dof: after the release it flies */
    jt_heli_motion heli;          /* that flight, its own t = 0 at the release (the delay) */
    jt_traj store;                /* the store's c.g. and attitude, t = 0 at the release command */
    jt_drop_separation separation;
    bool left;                    /* the flight ended when the store had left the danger volume
                                     it was flown with (jt_drop_run_until), not at the duration */
    /* The ground (state->ground): the plane z_ned = ground_z_ned, the state's height below the
     * helicopter's reference point at the release command (docs/frames.md, "The ground").
     * landed: the flight ended at the first sample where the store's lowest point had reached
     * it (jt_drop_run_ground); t_ground (s from the release command) and ground_pos_ned (m, that
     * point at the ground, x and y from the release point) are interpolated linearly between
     * that sample and the one before; NaN when it did not land. */
    bool ground;
    double ground_z_ned;
    bool landed;
    double t_ground;
    jt_vec3 ground_pos_ned;
    jt_trim_query state;          /* the flight state it was run at */
} jt_drop_result;

/* The helicopter's reference point (NED, m) and attitude at time t (from the release command):
 * its trimmed steady motion, or with 6DoF that until the delay and its flight after. What the
 * helicopter's mesh hangs on. */
JT_API void jt_drop_heli_pose(const jt_drop_case *c, const jt_drop_result *r, double t,
                              jt_vec3 *pos_ned, jt_quat *q_ned_from_heli);

/* The main rotor's flapping at time t (beta0, beta1c, beta1s: rad, shaft axes): the trim's,
 * or with 6DoF after the delay the flight's own, quasi-steady (jt_heli_flapping at the
 * helicopter's state, in the air at its altitude). NaN from a trim table, which has none. */
JT_API void jt_drop_flapping(const jt_drop_case *c, const jt_drop_result *r, double t,
                             double beta[3]);

/* The store's motion relative to the helicopter, what the clearance check flies the meshes
 * through (jt_rel_motion), at the store's sample times. out is owned by the caller
 * (jt_rel_motion_free). */
JT_API jt_status jt_drop_relative_motion(const jt_drop_case *c, const jt_drop_result *r,
                                         jt_rel_motion *out, jt_error *err);
/* Reads the relative motion and the separation back from a file of jt_drop_write_h5 (what
 * `jettison clear` evaluates). JT_ERR_IO / JT_ERR_FORMAT name the file and the dataset at
 * fault. */
JT_API jt_status jt_drop_read_motion(const char *path, jt_rel_motion *out, jt_drop_separation *sep,
                                     jt_error *err);
/* The main rotor's flapping at each sample of a drop file (/helicopter/flapping: beta0, beta1c,
 * beta1s, rad; what the clearance check cones and tilts the rotor by): *beta malloc'ed, n rows,
 * the caller frees it. A file without it is JT_ERR_FORMAT naming the dataset. */
JT_API jt_status jt_drop_read_flapping(const char *path, double (**beta)[3], int *n,
                                       jt_error *err);
/* The store's mass, c.g. (from its reference point, where its mesh hangs) and inertia. */
JT_API jt_mass_props jt_drop_store_mass(const jt_drop_case *c);
/* Where the store's inertia came from. With store.inertia: from_mesh it is the inertia of the
 * store's mesh (clearance.store: store axes, from the store's reference point) at a uniform
 * density, store.mass over the mesh's volume, about the mesh's volume centroid (as `jettison
 * mesh info --mass` computes it); else from_mesh is false and the rest 0. */
typedef struct jt_drop_inertia_source {
    bool from_mesh;
    double volume;    /* m3: the mesh's */
    double density;   /* kg/m3: the uniform density assumed, store.mass / volume */
    jt_vec3 centroid; /* m: the volume centroid, store axes, from the mesh's origin (which the
                         clearance places at the store's c.g.) */
} jt_drop_inertia_source;
JT_API jt_drop_inertia_source jt_drop_store_inertia_source(const jt_drop_case *c);
/* The case's helicopter, carrying the case's store (and its helicopter.stores) until the
 * release: what the drop trims (docs/helicopter.md, "The loaded helicopter"). Borrowed. */
JT_API const jt_heli_case *jt_drop_helicopter(const jt_drop_case *c);
/* Where the store hangs before the release (store.mount): its c.g. in helicopter axes (m) and
 * the rotation from its axes to the helicopter's. */
JT_API void jt_drop_store_mount(const jt_drop_case *c, jt_vec3 *cg_heli, jt_mat3 *heli_from_store);
/* Where store.mount.position is written (file, line, column), for messages about the carriage
 * pose. */
JT_API void jt_drop_store_mount_where(const jt_drop_case *c, const char **file, int *line,
                                      int *column);
/* The release's settings: the delay (s), the lug travel (m) and the ejectors (*n of them, the
 * array borrowed from the case). */
JT_API const jt_ejector *jt_drop_release(const jt_drop_case *c, double *delay, double *lug_travel,
                                         int *n);

/* Trims at the flight state and flies the store for simulation.duration. */
JT_API jt_status jt_drop_run(const jt_drop_case *c, const jt_trim_query *state, jt_drop_result *out,
                             jt_error *err);
/* The same, but the flight ends once the store has left the danger volume (its motion relative
 * to the helicopter, jt_danger_volume_left; the clearance case's jt_clear_danger_volume), at
 * the sample after the one where it had: what a clearance check needs and no more. horizon NULL:
 * jt_drop_run. */
JT_API jt_status jt_drop_run_until(const jt_drop_case *c, const jt_trim_query *state,
                                   const jt_danger_volume *horizon, jt_drop_result *out,
                                   jt_error *err);
/* The same, with the store's shape for the ground: the flight also ends once the store's lowest
 * point reaches the ground of a state with ground true (jt_drop_result.landed). points: the
 * store mesh's vertices (m, store axes, from the store's reference point, where its mesh hangs),
 * n of them; NULL or n = 0: its c.g. stands for its lowest point, which flies the store at most
 * its own size further (the later end, so the clearance check sees more of the flight, not
 * less). jt_drop_run_until is this without points. */
JT_API jt_status jt_drop_run_ground(const jt_drop_case *c, const jt_trim_query *state,
                                    const jt_danger_volume *horizon, const jt_vec3 *points, int n,
                                    jt_drop_result *out, jt_error *err);
/* The same from a trim made already: trim is jt_heli_case_trim(jt_drop_helicopter(c), state,
 * jt_trim_opts_default()) of this case or of one whose helicopter case is the same (NULL: made
 * here). What a run's uncertainty shares between the samples of a state that change nothing
 * the trim depends on; the flight is bit for bit the one that trims itself. */
JT_API jt_status jt_drop_run_trimmed(const jt_drop_case *c, const jt_trim_query *state,
                                     const jt_trim *trim, const jt_danger_volume *horizon,
                                     const jt_vec3 *points, int n, jt_drop_result *out,
                                     jt_error *err);
JT_API void jt_drop_result_free(jt_drop_result *r);

/* ---- the air the store meets, and how well its polars cover it ---- */

/* The store's inflow at sample k of its flight: its velocity relative to the local air
 * (freestream, rotor downwash and the fading difference-vector gust: what its polar is looked
 * up at), in store axes. Before the release (t < delay) it is the air at the mount, which the
 * store's forces do not use. */
typedef struct jt_drop_inflow {
    double t;                   /* s */
    jt_vec3 v_air_store;        /* m/s */
    double airspeed;            /* m/s */
    double alpha_deg, beta_deg; /* the direction's inflow angles (docs/frames.md) */
} jt_drop_inflow;

JT_API jt_drop_inflow jt_drop_inflow_at(const jt_drop_case *c, const jt_drop_result *r, int k);

/* Whether the CFD samples behind the polars cover the directions a flight meets. A polar
 * answers for every direction, but far from its samples it is an interpolation over tens of
 * degrees: there the forces are a guess. The check takes every sample after the release whose
 * airspeed is at least the store's damping.min_airspeed (slower, the direction means little and
 * the forces vanish) and finds its angle to the nearest CFD sample of the store's polar
 * (jt_polar_nearest_sample); and, with a difference-vector polar, the helicopter's inflow at
 * the mount (one direction per flight state) against that polar's samples. */
typedef struct jt_drop_coverage {
    double limit_deg; /* store.polar_coverage_warning (default 30 deg) */
    double gap_deg;   /* the largest angle met; -1 when no sample qualified */
    double t, alpha_deg, beta_deg, airspeed; /* the first sample with that angle */
    const char *nearest; /* the nearest CFD sample's name (borrowed from the polar) */
    double nearest_alpha_deg, nearest_beta_deg;
    bool has_dv;                      /* the case has a difference-vector polar: */
    double dv_limit_deg;              /* interaction.difference_vector.coverage_warning (30 deg) */
    double dv_gap_deg;                /* -1 in still air */
    double dv_alpha_deg, dv_beta_deg; /* the helicopter's inflow angles at the mount */
    const char *dv_nearest;
} jt_drop_coverage;

JT_API void jt_drop_coverage_check(const jt_drop_case *c, const jt_drop_result *r,
                                   jt_drop_coverage *out);

/* The strip correction's range (store.strips, docs/flight-mechanics.md "Strip correction"): the
 * largest angle (deg) between a station's velocity through the air and the c.g.'s, seen across
 * the flow (jt_store_strip_angle), over the samples of the free flight from the hooks' opening;
 * *t_at (may be NULL) its time, NaN when none. 0 without strips. Beyond JT_STRIP_SLENDER_DEG
 * the summary's validity says JT_DROP_VALIDITY_STRIPS. */
#define JT_DROP_VALIDITY_STRIPS "strips-beyond-slender-body"
JT_API double jt_drop_strip_angle(const jt_drop_case *c, const jt_drop_result *r, double *t_at);
/* The case's two limits (deg): the store polar's, and the difference vector's (NaN without
 * one). Whether a stored gap is beyond them is judged with these when a summary is written. */
JT_API void jt_drop_coverage_limits(const jt_drop_case *c, double *store_deg, double *dv_deg);
/* Warns through sink, at the case's store.polar (or difference_vector.polar) line, for each
 * polar whose gap exceeds its limit; what names the flight state in the message (may be "").
 * Returns the number of warnings (0, 1 or 2). */
JT_API int jt_drop_coverage_warn(const jt_drop_case *c, const jt_drop_coverage *cov,
                                 const char *what, const jt_sink *sink);

/* The trajectory as CSV (SI; angles in degrees): time, the store's NED position, Euler angles,
 * velocity and rates, its c.g. in helicopter axes and its distance from the mount, the
 * helicopter's position and attitude, the store's airspeed and inflow angles; written
 * through a temporary file renamed over path. */
JT_API jt_status jt_drop_write_csv(const jt_drop_case *c, const jt_drop_result *r, const char *path,
                                   jt_error *err);

/* The same as HDF5 (readable by h5py, MATLAB): /store/time [n], /store/pos_ned, vel_ned,
 * acc_ned, omega_body, omega_dot_body [n][3], /store/q_ned_from_body [n][4] (w, x, y, z: what
 * Hermite interpolation between samples needs), /store/mount_heli [3]; /helicopter/pos_ned
 * [n][3] and /helicopter/q_ned_from_heli [n][4] at the same times (jt_drop_heli_pose),
 * /store/v_air_store [n][3] (jt_drop_inflow_at),
 * /helicopter/trim_vel_ned [3], /helicopter/trim_q_ned_from_heli [4]; and the motion relative
 * to the helicopter (jt_drop_relative_motion) as /relative/time [n], pos_heli, vel_heli,
 * acc_heli, omega_store, omega_dot_store [n][3], q_heli_from_store [n][4]; the separation as
 * /release/t_separation (NaN: a hang-up), /release/vel_heli [3], /release/omega_store [3] and
 * /release/left (1 when the flight ended once the store had left the danger volume); SI
 * throughout (format_version 3). */
JT_API jt_status jt_drop_write_h5(const jt_drop_case *c, const jt_drop_result *r, const char *path,
                                  jt_error *err);

#endif
