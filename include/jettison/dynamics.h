/* Step 2's lowest layer: one rigid body in six degrees of freedom over a flat, non-rotating
 * earth, and the integrator that flies it. Knows no helicopter and no store: helicopter.h flies
 * the helicopter with it, drop.h the store.
 *
 * The ground frame (_ned, docs/frames.md) is inertial. The state is the motion of the body's
 * centre of gravity: position and velocity in NED, the attitude quaternion ned_from_body and the
 * body rates relative to NED (= inertial), in body axes. Loads come from a caller's callback
 * (store aerodynamics, ejectors) plus a built-in gravity model; a built-in aero model with
 * constant coefficients and damping derivatives serves the NASA check cases. The integrator is
 * Dormand-Prince 5(4) with error control, or classical RK4 with a fixed step; samples at a fixed
 * rate keep what cubic/quintic Hermite interpolation of the pose needs.
 * Equations and sources: docs/flight-mechanics.md. Everything here is reentrant: no global
 * state; a callback is only called from the thread that called jt_traj_run. */
#ifndef JETTISON_DYNAMICS_H
#define JETTISON_DYNAMICS_H

#include "jettison/atmosphere.h"
#include "jettison/core.h"
#include "jettison/units.h"

/* ---- mass properties ---------------------------------------------------------------------- */

typedef struct jt_mass_props {
    double mass;          /* kg, > 0 */
    jt_vec3 cg_body;      /* m: the c.g. from the body's reference point, body axes */
    jt_mat3 inertia_body; /* kg m2: the full inertia tensor about the c.g., body axes; the
                             off-diagonal entries are the negated products, -Ixy = -int(xy dm) */
} jt_mass_props;

/* Checks mass > 0 and finite, and that the tensor is symmetric (to 1e-9 of its trace), positive
 * definite and physically realisable (each principal moment at most the sum of the other two,
 * to 1e-9 of the trace). JT_ERR_INPUT naming the field: "mass", "inertia.ixy", "inertia", ... */
JT_API jt_status jt_mass_props_check(const jt_mass_props *m, jt_error *err);

/* ---- state and loads ---------------------------------------------------------------------- */

typedef struct jt_rb_state {
    jt_vec3 pos_ned;         /* m: c.g. position from the NED origin */
    jt_vec3 vel_ned;         /* m/s: c.g. velocity over ground (inertial) */
    jt_quat q_ned_from_body; /* unit; sign kept continuous along a trajectory */
    jt_vec3 omega_body;      /* rad/s: body rates w.r.t. NED (inertial), body axes */
} jt_rb_state;

/* What a force callback adds; jt_traj_run zeroes it before each call. Both forces act at the
 * c.g. and are summed; the moment is about the c.g. */
typedef struct jt_loads {
    jt_vec3 force_body;  /* N, body axes */
    jt_vec3 force_ned;   /* N, NED axes */
    jt_vec3 moment_body; /* N m, body axes */
} jt_loads;

/* A force model: adds its loads at time t (s) and state s to *out. Must be a pure function of
 * (ctx, t, s) for the error control and the dense sampling to make sense (no hidden state that
 * changes from call to call: the integrator also calls it for rejected steps). A non-JT_OK
 * return stops the run with that status and err. */
typedef jt_status (*jt_force_fn)(void *ctx, double t, const jt_rb_state *s, jt_loads *out,
                                 jt_error *err);

/* ---- gravity ------------------------------------------------------------------------------ */

typedef enum jt_gravity_kind {
    JT_GRAVITY_NONE,           /* no gravity */
    JT_GRAVITY_CONSTANT,       /* g = g0 */
    JT_GRAVITY_INVERSE_SQUARE, /* g = mu / (radius + h)^2 */
    JT_GRAVITY_EQUATORIAL      /* g = mu/r^2 (1 + 1.5 J2 (radius/r)^2) - omega^2 r, r = radius + h:
                                  J2 gravitation plus the centrifugal term on the equator */
} jt_gravity_kind;

typedef struct jt_gravity {
    jt_gravity_kind kind;
    double g0;     /* m/s2 (constant); default 9.80665 */
    double mu;     /* m3/s2; default 3.986004418e14 (WGS-84) */
    double radius; /* m; default 6371007.1809 */
    double j2;     /* default 0 */
    double omega;  /* rad/s, earth rate; default 0 */
} jt_gravity;

/* Constant standard gravity, with the defaults above for the other fields. */
JT_API jt_gravity jt_gravity_default(void);
/* Gravitational acceleration (m/s2, positive down) at geometric altitude h (m). */
JT_API double jt_gravity_eval(const jt_gravity *g, double h);
/* Potential per unit mass (J/kg) at altitude h, zero at h = 0, consistent with jt_gravity_eval
 * (for energy checks). */
JT_API double jt_gravity_potential(const jt_gravity *g, double h);

/* ---- built-in aerodynamics: constant coefficients and damping derivatives ----------------- */

/* Forces: drag -q S CD along the air-relative velocity, plus q S (CX, CY, CZ) in body axes.
 * Moments about the c.g.: q S b (Cl + Clp p' + Clr r'), q S c (Cm + Cmq q'), q S b (Cn + Cnp p' +
 * Cnr r') with p' = p b / 2V, q' = q c / 2V, r' = r b / 2V, V = max(airspeed, min_airspeed).
 * Air from jt_atmosphere at the body's geopotential altitude; wind linear in altitude. */
typedef struct jt_aero_const {
    double area, span, chord; /* m2, m (b, lateral), m (c, longitudinal) */
    double cd, cx, cy, cz, cl, cm, cn;
    double clp, clr, cmq, cnp, cnr; /* per radian */
    double min_airspeed;            /* m/s, floor on V in the rate terms; default 0.1524 */
    double temperature_offset;      /* K, for jt_atmosphere */
    double origin_altitude;         /* m, geometric altitude of the NED origin */
    jt_vec3 wind_ned;               /* m/s, air velocity over ground at altitude 0 */
    jt_vec3 wind_shear_ned;         /* 1/s: d(wind_ned)/d(altitude) */
    jt_vec3 air_rotation_ned;       /* rad/s: the air mass's own rotation; damping acts on
                                       omega_body - ned_from_body^T air_rotation_ned (0 = damp
                                       the inertial rate) */
} jt_aero_const;

/* All zero except min_airspeed. */
JT_API jt_aero_const jt_aero_const_default(void);

/* What the model sees and gives at one state (also for output columns). */
typedef struct jt_aero_eval {
    jt_air air;
    double altitude;    /* m, geometric */
    jt_vec3 wind_ned;   /* m/s */
    jt_vec3 v_air_body; /* m/s, body velocity relative to the air, body axes */
    double airspeed;    /* m/s */
    double qbar;        /* Pa */
    jt_loads loads;
} jt_aero_eval;

JT_API jt_status jt_aero_const_eval(const jt_aero_const *a, const jt_rb_state *s, jt_aero_eval *out,
                                    jt_error *err);
/* A jt_force_fn over jt_aero_const_eval; ctx is a const jt_aero_const *. */
JT_API jt_status jt_aero_const_loads(void *ctx, double t, const jt_rb_state *s, jt_loads *out,
                                     jt_error *err);

/* ---- the body and its equations of motion ------------------------------------------------- */

typedef struct jt_rigid_body {
    jt_mass_props mass;
    jt_gravity gravity;
    double origin_altitude; /* m, geometric altitude of the NED origin (gravity uses h) */
    jt_force_fn force;      /* may be NULL: gravity only */
    void *force_ctx;        /* borrowed; must outlive the run */
} jt_rigid_body;

/* Time derivative of the state (for tests and for the integrator). */
typedef struct jt_rb_deriv {
    jt_vec3 vel_ned, acc_ned; /* m/s, m/s2 */
    jt_quat q_dot;            /* 1/s: q (0, omega) / 2 */
    jt_vec3 omega_dot_body;   /* rad/s2 */
} jt_rb_deriv;

/* The prepared body: the checked mass properties and the inverse inertia. Plain data; build
 * with jt_rb_prepare, no destroy needed. */
typedef struct jt_rb_model {
    jt_rigid_body body;
    jt_mat3 inv_inertia_body;
} jt_rb_model;

JT_API jt_status jt_rb_prepare(const jt_rigid_body *b, jt_rb_model *out, jt_error *err);
/* Newton and Euler (full tensor): a = F/m + g, I w' = M - w x I w, q' = q (0, w) / 2. */
JT_API jt_status jt_rb_deriv_eval(const jt_rb_model *m, double t, const jt_rb_state *s,
                                  jt_rb_deriv *d, jt_error *err);
/* Kinetic (translation + rotation) plus gravitational potential energy (J). */
JT_API double jt_rb_energy(const jt_rb_model *m, const jt_rb_state *s);

/* ---- integration -------------------------------------------------------------------------- */

typedef enum jt_integrator { JT_INTEG_DOPRI5, JT_INTEG_RK4 } jt_integrator;

typedef struct jt_traj jt_traj;

typedef struct jt_traj_opts {
    jt_integrator method; /* default JT_INTEG_DOPRI5 */
    double duration;      /* s, > 0; default 3 */
    double sample_dt;     /* s, output interval, > 0; default 0.01 (100 Hz) */
    double rtol, atol;    /* DOPRI5 error control; defaults 1e-9 and 1e-9 (per component, in
                             SI units of the state: m, m/s, 1, rad/s) */
    double first_step;    /* s; 0: chosen automatically (DOPRI5) */
    double min_step;      /* s; DOPRI5 fails below it; default 1e-9 */
    double max_step;      /* s; DOPRI5 never steps further; default 0 = sample_dt */
    double rk4_step;      /* s; RK4 step (shortened to land on each sample); default 1e-3 */
    long max_steps;       /* attempted steps before failing; default 10000000 */
    bool (*stop)(void *ctx, const jt_traj *so_far); /* NULL, or asked after every sample: true
                                                       ends the run there (the flight has done
                                                       what it was for, before duration) */
    void *stop_ctx;
    const double *breaks; /* s, in order (may be NULL with n_breaks 0): times at which the
                             forces jump (a release). DOPRI5 ends a step on each, that step
                             sees the forces just before it, the next starts with those at it;
                             so no step straddles the jump (RK4: not used) */
    int n_breaks;
    /* State switches (an ejector's stroke running out), up to JT_TRAJ_MAX_SWITCHES: switch i
       is thrown once switch_value(switch_ctx, i, t, s) is >= 0 (below 0 before). Until it is
       thrown the forces must stay smooth through it (the model holds its old mode, whatever the
       value); DOPRI5 locates where the value crosses 0 to switch_tol, ends a step just past it,
       calls on_switch(switch_ctx, i, t) and restarts from the derivative there, so no trial
       step straddles the jump. RK4 throws it at the end of the step it crossed in. */
    int n_switches;
    double (*switch_value)(void *ctx, int i, double t, const jt_rb_state *s);
    void (*on_switch)(void *ctx, int i, double t);
    void *switch_ctx;
    double switch_tol; /* s; default 1e-10 */
} jt_traj_opts;

#define JT_TRAJ_MAX_SWITCHES 16

JT_API jt_traj_opts jt_traj_opts_default(void);

/* One output sample: enough for quintic Hermite on position and cubic Hermite on attitude. */
typedef struct jt_traj_sample {
    double t;        /* s */
    jt_vec3 pos_ned; /* m, c.g. */
    jt_vec3 vel_ned; /* m/s */
    jt_vec3 acc_ned; /* m/s2 */
    jt_quat q_ned_from_body;
    jt_vec3 omega_body;     /* rad/s */
    jt_vec3 omega_dot_body; /* rad/s2 */
} jt_traj_sample;

/* A flown trajectory; plain data owned by the caller, released with jt_traj_free. */
struct jt_traj {
    int n; /* samples, at t = k sample_dt, k = 0 .. n-1, the last at duration (or where the
              stop callback ended the run) */
    jt_traj_sample *samples;
    long steps, rejected; /* accepted and rejected integrator steps */
    long evals;           /* derivative (force callback) evaluations */
};

/* Flies the body from s0 at t = 0 for opts->duration. JT_ERR_INPUT for bad mass properties or
 * options (field named), JT_ERR_NUMERIC for a non-finite state or derivative, a step below
 * min_step or more than max_steps steps (the message says the time reached); a callback's
 * failure is passed through. *out is empty on failure. */
JT_API jt_status jt_traj_run(const jt_rigid_body *b, const jt_rb_state *s0,
                             const jt_traj_opts *opts, jt_traj *out, jt_error *err);
JT_API void jt_traj_free(jt_traj *t);

/* ---- poses between samples ---------------------------------------------------------------- */

typedef struct jt_traj_pose {
    jt_vec3 pos_ned; /* m, c.g. */
    jt_vec3 vel_ned; /* m/s */
    jt_quat q_ned_from_body;
    jt_vec3 omega_body; /* rad/s */
} jt_traj_pose;

/* The pose at time t between two samples a, b (a->t <= t <= b->t): quintic Hermite on position
 * (pos, vel, acc), cubic Hermite on the rotation vector of b relative to a, in a's body axes,
 * with its end slopes from the body rates (docs/flight-mechanics.md). Pure. */
JT_API jt_traj_pose jt_traj_sample_interp(const jt_traj_sample *a, const jt_traj_sample *b,
                                          double t);
/* Bounds of the interpolated motion between samples a and b: at every t in [a->t, b->t],
 * |vel_ned| <= *v_max (m/s) and |omega_body| <= *omega_max (rad/s) for the poses of
 * jt_traj_sample_interp (from the Bezier form of its polynomials; docs/clearance.md,
 * "Continuous motion"). What conservative advancement needs to step without tunnelling. */
JT_API void jt_traj_segment_bounds(const jt_traj_sample *a, const jt_traj_sample *b,
                                   double *v_max, double *omega_max);
/* The same on a trajectory; t is clamped to [0, last sample]. */
JT_API jt_traj_pose jt_traj_pose_at(const jt_traj *tr, double t);

/* The interval [i, i + 1] of n > 1 samples that holds t, for any sample type: first_t points at
 * the first sample's time, stride is the sample's size (times increasing, nearly uniform, as the
 * integrator writes them). t before the first or after the last sample is the caller's case. */
JT_API int jt_sample_interval(const double *first_t, size_t stride, int n, double t);

/* The body reference point's position (m, NED) at a pose: r_ref = r_cg - C(q) cg_body (the
 * c.g. of jt_mass_props). Meshes hang on the reference point, not on the c.g. */
JT_API jt_vec3 jt_traj_pose_ref_point(const jt_traj_pose *p, jt_vec3 cg_body);

/* ---- helpers ------------------------------------------------------------------------------ */

/* 3-2-1 Euler angles (rad) of a ned_from_body quaternion: psi, theta in [-pi/2, pi/2], phi. */
JT_API void jt_quat_to_euler321(jt_quat q, double *psi, double *theta, double *phi);

/* ---- a free flight from a file (jettison fly; the NASA check cases) ----------------------- */

/* A free rigid body with the built-in gravity and aero models, read from a YAML body file
 * (docs/flight-mechanics.md, "Body files"). Plain data; no destroy needed. */
typedef struct jt_fly_case {
    char name[128];
    jt_rigid_body body; /* body.force and force_ctx are set by jt_fly_run */
    bool has_aero;      /* false: gravity only (the atmosphere is still reported) */
    jt_aero_const aero; /* also holds the atmosphere and wind settings */
    jt_rb_state initial;
    jt_traj_opts opts;
} jt_fly_case;

/* Reads a body file; unknown keys, missing required keys, bad units and non-physical mass
 * properties are JT_ERR_INPUT located at the file's line and field. u: a unit system, or NULL
 * to load one for this call. */
JT_API jt_status jt_fly_case_load(const char *path, const jt_units *u, jt_fly_case *out,
                                  jt_error *err);
/* Flies it (see jt_traj_run). */
JT_API jt_status jt_fly_run(const jt_fly_case *c, jt_traj *out, jt_error *err);
/* Writes the samples as CSV with the NASA check cases' column names and US units (time,
 * altitudeMsl_ft, feVelocity_ft_s_X/Y/Z, eulerAngle_deg_Yaw/Pitch/Roll,
 * bodyAngularRateWrtEi_deg_s_Roll/Pitch/Yaw, ..., plus nedPosition_ft_X/Y/Z), through a
 * temporary file renamed over path. */
JT_API jt_status jt_fly_write_csv(const jt_fly_case *c, const jt_traj *tr, const char *path,
                                  jt_error *err);

#endif
