/* Private to src/trajectory: the loaded drop case and the flight's context, shared by the files
 * of the drop: the case file's reader (drop_case.c), the flight (drop.c), the release's loads and
 * t_s (release.c), the air the store meets (drop_air.c), the polars' coverage
 * (drop_coverage.c), the files (drop_io.c) and the motion relative to the helicopter
 * (drop_relative.c). */
#ifndef JT_DROP_IMPL_H
#define JT_DROP_IMPL_H

#include "jettison/airflow.h"
#include "jettison/drop.h"
#include "jettison/panel.h"
#include "jettison/store.h"

enum { MAX_EJECTORS = 8 };

/* Where a polar was named, and how far its CFD samples may lie from the inflow met. */
typedef struct coverage_rule {
    char file[512];
    int line;
    const char *field; /* the polar's key, for messages */
    double limit_deg;
} coverage_rule;

struct jt_drop_case {
    char path[512];
    jt_heli_case heli;
    int released_store; /* the case's store in heli.heli.stores: the built-in trim carries
                           it with the other stores of helicopter.stores (-1: a trim
                           table, whose trims are the loaded helicopter's already) */
    jt_mass_props mass;
    jt_drop_inertia_source inertia_src; /* store.inertia: from_mesh, what it found */
    jt_polar *polar, *dv_polar; /* dv_polar may be NULL */
    coverage_rule polar_cov, dv_cov;
    jt_store_aero aero;
    jt_store_strips strips;     /* the strip correction; n = 0: off */
    jt_vec3 mount_heli;         /* the store's c.g. on the mount, heli axes (m) */
    char mount_file[512];       /* where store.mount.position is written */
    int mount_line, mount_column;
    jt_mat3 heli_from_mount; /* store axes on the mount, in heli axes */
    double delay;            /* s: the hooks open */
    double lug_travel;       /* m: without ejectors, the store is free of its hooks once its
                                c.g. has moved this far from its carriage position */
    int n_ejectors;
    jt_ejector ejectors[MAX_EJECTORS];
    bool downwash;
    bool has_rotor;         /* the main rotor's disc for the downwash: from the data set, or */
    jt_vec3 rotor_hub_heli; /* interaction.rotor (a trim table has none) */
    double rotor_radius, rotor_tilt;
    jt_fade_law fade;
    double fade_length; /* m */
    double downwash_scale, dv_scale; /* factors on the store's downwash and the fuselage's gust
                                        (interaction.downwash_scale, .difference_vector.scale;
                                        1: the models' own, exactly) */
    /* interaction.difference_vector.field: panel (else both NULL): the fuselage's panels and
       their lattice, built once per loaded case, read by every flight */
    jt_panel *panels;
    jt_panel_field *field;     /* fine, around the mount (interaction...lattice) */
    jt_panel_field *field_far; /* coarse, around the whole body: where a store goes along the
                                  fuselage, off the fine lattice */
    jt_traj_opts opts;
    jt_gravity gravity;
    bool heli_6dof; /* the helicopter flies in 6DoF after the release (frozen
                       controls, lighter by the store) instead of its trim */
};

/* What the store's flight needs besides the case: the helicopter's motion and the airflow set
 * up from the trim. */
typedef struct drop_ctx {
    const jt_drop_case *c;
    const jt_drop_result *r; /* the helicopter's motion */
    jt_mat3 ned_from_heli;   /* at the trim */
    jt_vec3 heli_vel_ned;
    jt_vec3 heli_omega_ned; /* the manoeuvre's rates (rad/s, ground frame; 0: straight) */
    jt_rotor_wake wake;
    bool has_wake;
    jt_vec3 gust_at_mount_heli; /* the unfaded fuselage gust */
    jt_vec3 u_mount_heli;       /* field: panel: the air's velocity at the mount (heli axes),
                                   whose disturbance W(p) u the field gives at p */
    double altitude, dt;        /* geopotential altitude of the release (m), ISA offset (K) */
    double t_offset;            /* s: the flight's time at the integrator's 0 (a re-flight of
                                   a piece of it starts later) */
    double origin_z;            /* geometric altitude of the NED origin (m) */
    double stroke_end[MAX_EJECTORS]; /* s: when each ejector's foot reached the end of its
                                        stroke in the store's last (or current) flight, where
                                        its integrator threw the switch (NaN: not yet, never) */
    const jt_vec3 *points;      /* the store's lowest-point candidates, store axes from its c.g.
                                   (m); n_points 0: the c.g. itself */
    int n_points;
} drop_ctx;

/* ---- the helicopter's motion (drop_heli.c) ---- */

/* The trimmed steady motion at t (s from the release command): the reference point, attitude
 * and velocity; straight (r->heli_omega_ned zero) or turning at r->heli_omega_ned. */
void jt_drop_heli_steady(const jt_drop_result *r, double t, jt_vec3 *pos_ned,
                         jt_quat *q_ned_from_heli, jt_vec3 *vel_ned);
/* Where the 6DoF flight's own frame (its NED origin at the reference point at the release, its
 * axes those of the trim) lies in the drop's: the steady motion's position at the delay, and the
 * rotation of the manoeuvre over the delay (identity when straight). */
void jt_drop_heli_6dof_frame(const jt_drop_case *c, const jt_drop_result *r, jt_vec3 *origin_ned,
                             jt_quat *ned_from_flight);

/* ---- the flight (drop.c) ---- */

/* The coupled flight of the store and a 6DoF helicopter under the ejectors (drop.c): passes at
 * most, and the change between two flights of the store (m, rad) below which they agree. */
#define JT_DROP_COUPLING_PASSES 12
#define JT_DROP_COUPLING_TOL 1e-6
/* s: how far the 6DoF helicopter is flown first when the flight may end as the store leaves the
 * danger volume (drop.c, fly_with_helicopter); doubled while it has not */
#define JT_DROP_HELI_SPAN 2.0
/* Frees the helicopter's flight of r, if it has one, and marks it as none. */
void jt_drop_result_free_helicopter(jt_drop_result *r);

/* ---- the ejectors' reaction (release.c) ---- */

/* The reaction of the ejectors on a 6DoF helicopter (a jt_heli_push): their loads with the store
 * where a flight `store` (t = 0 at the release command) has it, relative to the helicopter as it
 * is being flown; zero after the store's last sample. */
typedef struct jt_drop_reaction {
    const jt_drop_case *c;
    const jt_traj *store;
    const jt_drop_result *r; /* its steady motion carries the helicopter to the release */
    const double *stroke_end; /* per ejector, when its stroke ended in that flight of the store
                                 (NaN: it did not; NULL: none known), drop_ctx's */
} jt_drop_reaction;
void jt_drop_reaction_push(void *ctx, double t_heli, jt_vec3 pos_ned, jt_quat q_ned_from_heli,
                           jt_vec3 *force_heli, jt_vec3 *moment_heli);

/* ---- the air the store meets (drop_air.c) ---- */

/* The downwash and the fuselage's gust at the trim tr. */
void jt_drop_airflow_setup(const jt_drop_case *c, const jt_trim *tr, drop_ctx *x);
/* The air's velocity relative to the helicopter at the mount (heli axes): the freestream and
 * the downwash, what the difference-vector polar is looked up at. */
jt_vec3 jt_drop_air_at_mount_heli(const jt_drop_case *c, const jt_trim *tr, const drop_ctx *x);
/* The airflow of a flown result: what jt_drop_run set up for its forces, from the trim. */
void jt_drop_airflow_of(const jt_drop_case *c, const jt_drop_result *r, drop_ctx *x);
/* The store's velocity relative to the local air (store axes) at time t, and where it is in
 * helicopter axes (p_heli): what its polar is looked up at. */
jt_vec3 jt_drop_store_air_velocity(const drop_ctx *x, double t, jt_vec3 pos_ned, jt_vec3 vel_ned,
                                   jt_quat q_ned_from_store, jt_vec3 *p_heli,
                                   jt_mat3 *heli_from_store);
/* The air's velocity at each of the strip stations of the case's store.strips minus at the
 * c.g. at p_heli (store axes), for the strip correction (jt_store_strip_loads). */
void jt_drop_strip_winds(const drop_ctx *x, double t, jt_vec3 p_heli, jt_mat3 heli_from_store,
                         jt_vec3 *dwind_store);
/* W at p_heli (field: panel): from the fine lattice where it is tabulated, else the coarse
 * one's (which sums directly where it is not tabulated); false and 0 inside the body. */
bool jt_drop_field_at(const jt_drop_case *c, jt_vec3 p_heli, jt_mat3 *w);
/* Whether the panel method's field is defined at the store's c.g. and every strip station at
 * sample s (true without field: panel): false when one is inside the panelled fuselage. */
bool jt_drop_field_defined(const drop_ctx *x, const jt_traj_sample *s);
/* The inflow at the store's sample s (jt_drop_inflow_at). */
jt_drop_inflow jt_drop_inflow_of(const drop_ctx *x, const jt_traj_sample *s);

/* ---- the release (release.c) ---- */

/* The store's loads: a jt_force_fn, ctx a drop_ctx. */
jt_status jt_drop_loads(void *ctx, double t_run, const jt_rb_state *s, jt_loads *out,
                        jt_error *err);
/* The store's velocity and rates at out->separation.t, flown there from the sample before it,
 * into out->separation. */
jt_status jt_drop_refine_separation(const jt_drop_case *c, drop_ctx *x, jt_drop_result *out,
                                    jt_error *err);

/* ---- the motion relative to the helicopter (drop_relative.c) ---- */

/* The store's motion relative to the helicopter at sample k of the n samples s of its flight
 * (jt_drop_relative_motion's sample k): for a flying helicopter its rates' derivatives come from
 * the neighbouring samples, so k's value is final once sample k + 1 exists. */
jt_rel_sample jt_drop_relative_at(const jt_drop_case *c, const jt_drop_result *r,
                                  const jt_traj_sample *s, int n, int k);
/* The store's state s (ground frame, at s->t) relative to the helicopter: position, velocity
 * and attitude in helicopter axes, rates relative to it (the derivatives are not differenced). */
jt_rel_sample jt_drop_relative_state(const jt_drop_case *c, const jt_drop_result *r,
                                     const jt_traj_sample *s);
/* Has the constrained phase ended at the relative sample rel (hooks open, store free of the
 * rack)? */
bool jt_drop_separated(const jt_drop_case *c, const jt_rel_sample *rel);
/* The end of the constrained phase in the relative motion rel (jt_drop_separation): its time to
 * 1e-7 s on the interpolated motion, the velocity and rates there from the interpolant. */
void jt_drop_find_separation(const jt_drop_case *c, const jt_rel_motion *rel,
                             jt_drop_separation *out);

#endif
