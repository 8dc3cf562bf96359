/* Step 2: the helicopter in trim.
 *
 * A Padfield Level-1 (Helisim-type) model: one rigid main rotor (centre-spring flapping, uniform
 * Glauert inflow, linear twist, forward shaft tilt, profile drag delta0 + delta2 CT^2), a tail
 * rotor (uniform inflow, no flapping), fuselage polynomial fits, tailplane and fin. Steady,
 * straight flight: 6 force and moment balances in body axes about the c.g. for collective,
 * both cyclics, tail-rotor collective, pitch and roll attitude. The alternative is a table of
 * trims from the user's own tool (jt_trim_table). After a release the same loads fly the
 * helicopter in 6DoF with frozen controls (jt_heli_fly). Equations, sources and signs:
 * docs/helicopter.md; frames: docs/frames.md (_heli: x forward, y right, z down, origin c.g.).
 * Everything is SI and radians. Built objects are immutable and safe from many threads. */
#ifndef JETTISON_HELICOPTER_H
#define JETTISON_HELICOPTER_H

#include "jettison/config.h"
#include "jettison/core.h"
#include "jettison/dynamics.h"

/* A rotor disc: what the trim needs, and what the downwash model needs (hub, tilt, radius). */
typedef struct jt_rotor {
    double radius; /* m */
    double omega;  /* rad/s, > 0 */
    int blades;
    double chord;          /* m */
    double lift_slope;     /* a0, 1/rad */
    double twist;          /* linear, root to tip, rad (negative: washout) */
    double flap_inertia;   /* I_beta, kg m2 (main rotor only) */
    double hub_stiffness;  /* K_beta, N m/rad (main rotor only; 0: articulated, no offset) */
    double delta0, delta2; /* profile drag delta = delta0 + delta2 CT^2 */
    double shaft_tilt;     /* main rotor: forward tilt of the shaft, rad */
    jt_vec3 hub_heli;      /* hub position from the c.g., body axes, m */
    int direction;         /* +1: anticlockwise seen from above (advancing blade on the right);
                              -1: clockwise (mirror image). Tail rotor: unused */
    bool inflow_gradient;  /* main rotor: add Pitt-Peters' lambda1c = lambda0 (15 pi/32)
                              tan(chi/2) to the uniform inflow; false (default): uniform */
} jt_rotor;

/* A lifting surface (tailplane or fin): lift coefficient a1 alpha + a3 alpha^3 with alpha the
 * local incidence, held at its extreme beyond alpha_max. */
typedef struct jt_surface {
    double area;      /* m2 */
    double incidence; /* rad; tailplane: nose-up; fin: towards the tail-rotor thrust side */
    double a1, a3;    /* 1/rad, 1/rad^3 */
    double alpha_max; /* rad */
    jt_vec3 pos_heli; /* aerodynamic centre from the c.g., m */
} jt_surface;

/* A store the helicopter carries: its mass, c.g. and own inertia. */
typedef struct jt_heli_store {
    double mass;          /* kg, > 0 */
    jt_vec3 cg_heli;      /* m, its c.g. from the reference point, body axes */
    jt_mat3 inertia_heli; /* kg m2, its own inertia about its c.g., body axes, in the tensor form
                             of jt_mass_props (negated products); all zero: a point mass */
} jt_heli_store;
enum { JT_HELI_MAX_STORES = 8 };

typedef struct jt_heli {
    char name[64];
    double mass;               /* kg, without the stores below */
    double ixx, iyy, izz, ixz; /* kg m2, body axes about the c.g. (the reference point), without
                                  the stores */
    /* The stores it carries (jt_heli_add_store); a data set carries none. The trim balances
     * their weight at their c.g.s; jt_heli_fly releases one of them. */
    int n_stores;
    jt_heli_store stores[JT_HELI_MAX_STORES];
    /* The data set's limits on the loaded helicopter (optional keys max_mass and cg_limits:
     * {x: [min, max], y: [min, max]}, m from the reference point, body axes): what
     * jt_heli_check_limits holds the helicopter with its stores to. 0 / false: not given. */
    double max_mass;
    bool has_cg_x, has_cg_y;
    double cg_x[2], cg_y[2];
    jt_rotor main, tail;
    jt_surface tailplane, fin;
    /* Fuselage fits at ref_speed and ref_density: X, Z, M cubic in alpha, Y, N cubic in beta
     * (coefficients of 1, a, a^2, a^3; N and N m), body axes about the c.g. */
    double fus_x[4], fus_z[4], fus_m[4], fus_y[4], fus_n[4];
    double fus_ref_speed, fus_ref_density, fus_alpha_max; /* m/s, kg/m3, rad */
    double gravity;                                       /* m/s2 */
} jt_heli;

/* Reads a helicopter data set: the map under `helicopter:` of a YAML file (the file's only top
 * key). Unknown keys, missing values and non-physical numbers fail naming file, line and field.
 * u: a unit system from jt_units_create (borrowed). */
JT_API jt_status jt_heli_load(const char *path, const jt_units *u, jt_heli *out, jt_error *err);
/* The same from an already loaded map (node borrowed from its jt_cfg). */
JT_API jt_status jt_heli_read(const jt_cfg_node *map, const jt_units *u, jt_heli *out,
                              jt_error *err);

/* A steady flight state. V is the horizontal airspeed (m/s), R the rate of descent (m/s,
 * positive down: climb is negative), S the sideslip angle (rad, docs/frames.md: positive with
 * the wind from the right; ignored when V = 0), density the air's (kg/m3). Without wind
 * (air-relative = ground-relative). The trailing members, zero for straight flight with zero
 * body rates out of ground effect, make it one of Padfield's steady manoeuvres
 * (docs/helicopter.md, "Manoeuvres"): turn_rate the heading rate about the vertical (rad/s,
 * + right turn; in hover a pirouette), delta_n the load factor less one of a pull-up (> 0) or
 * push-over (< 0, n = 1 + delta_n > 0): the flight path turns about the horizontal normal to it
 * at delta_n g / |(V, R)|, which needs V > 0. One or the other, not both: a pull-up in a turn is
 * no steady manoeuvre. With ground true the main rotor is in ground effect (docs/helicopter.md,
 * "Ground effect"): height is the reference point's (the c.g.'s) height above a flat,
 * horizontal ground (m, > 0); ground false: out of ground effect, height unused. */
typedef struct jt_flight {
    double V, R, S;
    double density;
    double turn_rate; /* rad/s */
    double delta_n;   /* n - 1 */
    bool ground;
    double height;
} jt_flight;

/* The turn rate of a coordinated level turn at bank angle bank (rad) and airspeed V (m/s):
 * tan(bank) = turn_rate V / g with standard gravity g = 9.80665 m/s2 (the envelope's and the
 * CLI's conversion; the trim then solves its own bank at that rate). JT_ERR_INPUT (field
 * "bank") for |bank| >= 90 deg or a non-finite bank, and for a bank in hover (V = 0), where no
 * turn rate gives a bank: a pirouette is given as a turn rate. */
JT_API jt_status jt_bank_turn_rate(double bank, double V, double *turn_rate, jt_error *err);

/* The controls and attitudes the trim solves for (rad). Blade pitch at azimuth psi (from the
 * tail, in the direction of rotation) and radius r/R: theta0 + twist r/R + theta1s sin psi +
 * theta1c cos psi. */
typedef struct jt_trim_x {
    double theta0, theta1s, theta1c, theta0t, theta, phi;
} jt_trim_x;

/* The lists below each come from one X(id, name) list: the enum and the names the output
 * prints, so they cannot drift apart. */
#define JT_HELI_LIST_ID(id, name) id,
/* NOLINTNEXTLINE(bugprone-macro-parentheses): a term of a sum, "0 +1 +1", not an expression */
#define JT_HELI_LIST_ONE(id, name) +1

/* Where the main rotor's uniform inflow lies (docs/helicopter.md, "Inflow in descent"), with
 * v_h the hover induced velocity at the same thrust, V_x the hub's edgewise and V_z its axial
 * (descent) speed through the air:
 *   normal          momentum theory, the flow goes down through the disc (climb, hover,
 *                   slow descent, forward flight);
 *   vortex-ring     0.2 v_h < V_z < 2 v_h with V_x < v_h: momentum theory has no physical
 *                   root; an empirical curve is used (the vortex-ring and turbulent-wake
 *                   states; from V_z = 0, within 2 % of momentum theory below 0.2 v_h);
 *   windmill-brake  momentum theory, the flow goes up through the disc (lambda0 < mu_z: fast
 *                   descent, and autorotation in forward flight). */
#define JT_INFLOW_STATE_LIST(X)                                                                    \
    X(JT_INFLOW_NORMAL, "normal")                                                                  \
    X(JT_INFLOW_VORTEX_RING, "vortex-ring")                                                        \
    X(JT_INFLOW_WINDMILL, "windmill-brake")
typedef enum jt_inflow_state { JT_INFLOW_STATE_LIST(JT_HELI_LIST_ID) } jt_inflow_state;
/* "normal", "vortex-ring", "windmill-brake"; "unknown" for another value */
JT_API const char *jt_inflow_state_name(jt_inflow_state s);

/* Why a trim lies outside a model's range: bit (1u << id) of jt_trim.validity, 0 when the
 * state is within every model (docs/helicopter.md, "Validity"). A flagged trim is still a
 * trim: the models run on (held fits, the empirical inflow). The names are the interface (the
 * bits are not): other stages add their own reasons to this list.
 *   negative-power              total shaft power (main + tail) < 0: beyond autorotation, the
 *                               air drives the rotors and the rotor speed cannot be held
 *   vortex-ring                 the main rotor in the vortex-ring box (jt_inflow_state)
 *   tail-rotor-vortex-ring      the tail rotor there
 *   fuselage-fit-clamped:alpha  |fuselage incidence| > fuselage alpha_max: the X, Z and M fits
 *                               are held at their end
 *   fuselage-fit-clamped:beta   |sideslip at the fuselage| > alpha_max: the Y and N fits held
 *   tailplane-lift-clamped      |tailplane incidence| > its alpha_max: its lift curve held
 *   fin-lift-clamped            |fin incidence| > its alpha_max
 *   ground-effect-fit:height    the main rotor's hub is less than half a radius above the
 *                               ground: below the range of Cheeseman-Bennett's formula
 *                               (jt_ground_effect_factor; its floor of 0.5 is near)
 *   pull-up-arc                 (the drop's) a pull-up or push-over is trimmed at one instant;
 *                               the steady helicopter flies its arc with that trim, and over
 *                               the store's flight the path turned by more than
 *                               JT_PULL_UP_ARC_LIMIT: the weight's direction in body axes has
 *                               moved by as much, which the trim does not balance
 *   fuselage-field:inside       (the drop's, interaction.difference_vector.field: panel) the
 *                               store's c.g. or a strip station was inside the panelled
 *                               fuselage at a sample: the panel method's field is not defined
 *                               there and its gust was taken as 0 (the store is in the
 *                               fuselage: a collision the clearance step finds) */
#define JT_TRIM_VALIDITY_LIST(X)                                                                   \
    X(JT_VALIDITY_NEGATIVE_POWER, "negative-power")                                                \
    X(JT_VALIDITY_VORTEX_RING, "vortex-ring")                                                      \
    X(JT_VALIDITY_TAIL_VORTEX_RING, "tail-rotor-vortex-ring")                                      \
    X(JT_VALIDITY_FUSELAGE_ALPHA, "fuselage-fit-clamped:alpha")                                    \
    X(JT_VALIDITY_FUSELAGE_BETA, "fuselage-fit-clamped:beta")                                      \
    X(JT_VALIDITY_TAILPLANE, "tailplane-lift-clamped")                                             \
    X(JT_VALIDITY_FIN, "fin-lift-clamped")                                                         \
    X(JT_VALIDITY_GROUND_EFFECT, "ground-effect-fit:height")                                       \
    X(JT_VALIDITY_PULL_UP_ARC, "pull-up-arc")                                                      \
    X(JT_VALIDITY_FIELD_INSIDE, "fuselage-field:inside")
typedef enum jt_validity_id { JT_TRIM_VALIDITY_LIST(JT_HELI_LIST_ID) } jt_validity_id;
/* rad: how far a pull-up's or push-over's path may turn over a flight before pull-up-arc */
#define JT_PULL_UP_ARC_LIMIT (5.0 * JT_DEG)
enum { JT_VALIDITY_COUNT = 0 JT_TRIM_VALIDITY_LIST(JT_HELI_LIST_ONE) };
/* The name of reason id (e.g. "negative-power"); NULL outside [0, JT_VALIDITY_COUNT). */
JT_API const char *jt_validity_name(int id);
/* The names of the bits set in flags, in list order, separated by ", " ("" for none), into buf
 * (truncated to size). Returns the length the whole list needs, as snprintf. */
JT_API size_t jt_validity_format(unsigned flags, char *buf, size_t size);

typedef struct jt_trim {
    jt_trim_x x;
    double psi;             /* heading relative to the horizontal air velocity (rad) */
    jt_vec3 v_heli;         /* velocity of the c.g. relative to the air, body axes, m/s */
    jt_vec3 omega_heli;     /* body rates of the manoeuvre (jt_flight.turn_rate, delta_n), rad/s,
                               body axes: 0 in straight flight */
    double alpha_fus;       /* fuselage angle of attack, rad */
    double lambda0;         /* main rotor uniform induced inflow ratio, v_i / (Omega R) */
    double v_i;             /* main rotor induced velocity at the disc, m/s (down the shaft) */
    double mu, mu_z;        /* advance ratio and axial hub velocity ratio (shaft axes, +down) */
    double chi;             /* wake skew angle atan2(mu, lambda0 - mu_z), rad: 0 in hover, above
                               pi/2 when the flow goes up through the disc (windmill-brake) */
    double v_flow;          /* the air's velocity through the disc, down the shaft, relative to the
                               rotor: (lambda0 - mu_z) Omega R, m/s; < 0 (up) in the windmill-brake
                               state, where the wake leaves above the disc while v_i stays down */
    jt_inflow_state inflow; /* the main rotor's inflow state */
    double beta0, beta1c, beta1s;         /* flapping in shaft axes (Padfield): beta = beta0 +
                                             beta1c cos psi + beta1s sin psi; a0 = beta0,
                                             a1s = -beta1c (disc tilted back), b1s = -beta1s */
    double thrust;                        /* main rotor thrust along the shaft, N */
    double ct;                            /* its coefficient T / (rho pi R^2 (Omega R)^2) */
    double thrust_tail;                   /* tail rotor thrust, N */
    double v_i_tail;                      /* tail rotor induced velocity, m/s */
    double power_main, power_tail, power; /* W */
    unsigned validity;                    /* JT_TRIM_VALIDITY_LIST bits; 0: within every model
                                             (a trim table's: always 0, not known) */
    double force_residual;                /* largest |force| left, N */
    double moment_residual;               /* largest |moment| left, N m */
    int iterations;
} jt_trim;

/* Cheeseman & Bennett (ARC R&M 3021, 1957) in Padfield's form (Helicopter Flight Dynamics, eq.
 * 3.218): the main rotor's induced velocity in ground effect over that out of it at the same
 * thrust, 1 - (R / 4z)^2 / (1 + (mu / lambda)^2) for a hub height z above the ground, floored at
 * 0.5 (the formula is meant for z / R above about 0.5); 1 out of ground effect (z <= 0 or not
 * finite). In hover this is the ratio of induced powers, the inverse of T / T_inf at equal
 * power. */
JT_API double jt_ground_effect_factor(double radius, double hub_height, double mu_over_lambda);

/* Residual forces and moments at x: body axes about the c.g., N and N m (F then M). Fills the
 * derived quantities of *t (everything but the residual norms and iterations). Pure. */
JT_API void jt_trim_eval(const jt_heli *h, const jt_flight *f, const jt_trim_x *x,
                         double residual[6], jt_trim *t);

typedef struct jt_trim_opts {
    int max_iterations;     /* Newton iterations per speed; default 60 */
    double tol_force;       /* N, every force component; <= 0 (the default): 1e-6 m g */
    double tol_moment;      /* N m, every moment component; <= 0 (default): 1e-6 m g R */
    const jt_trim_x *guess; /* start here (borrowed); NULL: hover-like defaults + continuation */
} jt_trim_opts;
JT_API jt_trim_opts jt_trim_opts_default(void);

/* Trims h at f. JT_ERR_NUMERIC when Newton does not converge: the message names the largest
 * residual (e.g. "pitching moment residual 1.3e+03 N m") and the flight state. JT_ERR_INPUT for
 * a flight state outside the model (V < 0, density <= 0). */
JT_API jt_status jt_trim_solve(const jt_heli *h, const jt_flight *f, const jt_trim_opts *opts,
                               jt_trim *out, jt_error *err);

/* Trims n states in order, each from the previous solution (continuation in speed: list the
 * speeds in order). out has n entries; stops at the first failure. */
JT_API jt_status jt_trim_sweep(const jt_heli *h, const jt_flight *f, int n,
                               const jt_trim_opts *opts, jt_trim *out, jt_error *err);

/* Power-off flight: the rate of descent R at which the rotors' total shaft power (main +
 * tail; the main rotor drives the tail rotor) is zero, at f's V, S and density (f->R is where
 * the search starts, e.g. 0). A 1-D root find on R over trims, each continued from the last:
 * steps of the power over the weight until the power changes sign, then the Illinois method
 * until 0 <= power <= 1e-4 W v_h (W the weight, v_h = sqrt(W / (2 rho A)); W v_h is the ideal
 * hover power); the trim returned is on the powered side, so it is not negative-power. opts as
 * jt_trim_solve's (its guess starts the first trim; NULL: defaults). The search stays within
 * -v_h <= R <= 4 v_h: JT_ERR_NUMERIC without a root there, naming the powers at the ends
 * reached; a trim that fails on the way as jt_trim_solve; JT_ERR_INPUT for a bad f. */
JT_API jt_status jt_trim_autorotation(const jt_heli *h, const jt_flight *f,
                                      const jt_trim_opts *opts, double *rate_of_descent,
                                      jt_trim *out, jt_error *err);

/* ---- trims imported from the user's own tool -------------------------------------------- */

typedef struct jt_trim_table jt_trim_table; /* opaque, immutable */

/* Inputs of a table lookup. dt is the temperature offset from ISA (K), altitude geopotential
 * (m); V, R, S as in jt_flight. ground and height as jt_flight's: false (the zero value) flies
 * out of ground effect; a trim table has no such input and ignores them. */
typedef struct jt_trim_query {
    double V, R, S, dt, altitude;
    double turn_rate; /* rad/s, the ground-frame heading rate, + = right turn, 0 = straight */
    double delta_n;   /* load factor less one, n - 1, from a pull-up/push-over; 0 = 1 g */
    bool ground;      /* false: no ground */
    double height;    /* m, the reference point's (c.g.'s) height above the ground, with ground */
} jt_trim_query;

/* Reads a CSV table with a header row. Input columns V, R, S, dT, A; output columns theta, phi,
 * theta0, theta1s, theta1c, theta0t, vi, chi (theta, phi, vi, chi required). A column name may
 * carry a unit in brackets, "V [kt]", "theta [deg]" (udunits2 spelling; without one it is SI).
 * The rows must form a full-factorial grid of the inputs (any order; an input may be constant).
 * Errors name the file, line and column. u borrowed. */
JT_API jt_status jt_trim_table_load(const char *path, const jt_units *u, jt_trim_table **out,
                                    jt_error *err);
JT_API void jt_trim_table_destroy(jt_trim_table *t);
/* Multilinear interpolation; fields absent from the table are NaN. JT_ERR_INPUT naming the
 * value and the table's range when q is outside it. */
JT_API jt_status jt_trim_table_lookup(const jt_trim_table *t, const jt_trim_query *q, jt_trim *out,
                                      jt_error *err);

/* ---- the helicopter of a case ---------------------------------------------------------- */

/* What a case's `helicopter:` section names: the built-in model with a data set, or a table. */
typedef struct jt_heli_case {
    bool is_table;
    jt_heli heli;         /* is_table false */
    jt_trim_table *table; /* is_table true; owned, released by jt_heli_case_free */
    char source[512];     /* the data file or table it was read from */
} jt_heli_case;

/* path is a case file whose `helicopter:` section is {data: FILE.yaml} or {trim_table:
 * FILE.csv} (relative to the case file), or a helicopter data file itself. Other top-level
 * keys of a case file belong to other stages and are not checked here. */
JT_API jt_status jt_heli_case_load(const char *path, const jt_units *u, jt_heli_case *out,
                                   jt_error *err);
/* The same from a loaded document (borrowed; it may be a jt_cfg_merge result): relative files
 * resolve against the folder of jt_cfg_path(cfg), and a case that is a data file itself is read
 * from cfg's own tree, overrides included. */
JT_API jt_status jt_heli_case_load_cfg(const jt_cfg *cfg, const jt_units *u, jt_heli_case *out,
                                       jt_error *err);
JT_API void jt_heli_case_free(jt_heli_case *c);
/* The trim at q: solved (air from jt_atmosphere at q->altitude, q->dt) or looked up. */
JT_API jt_status jt_heli_case_trim(const jt_heli_case *c, const jt_trim_query *q,
                                   const jt_trim_opts *opts, jt_trim *out, jt_error *err);

/* ---- the helicopter after a release: loads and its own 6DoF flight ---------------------- */

/* The aerodynamic and rotor loads of the model (no gravity), out of ground effect, in body axes
 * about the data set's c.g. (the reference point, origin of _heli), for an arbitrary state:
 * v_air_heli the reference point's velocity relative to the air (m/s, body axes), omega_heli the
 * body rates (rad/s), density (kg/m3), and the controls theta0, theta1s, theta1c, theta0t of
 * *controls (its theta and phi are not used). Quasi-steady: the main rotor's inflow and flapping
 * are solved for this instant as in the trim. Every surface sees v + omega x r at its own point;
 * the main rotor's blades also see the rates themselves (docs/helicopter.md, "After the release").
 * At a trim's state with zero rates, these loads plus the weight are jt_trim_eval's residuals.
 * Pure. */
JT_API void jt_heli_loads(const jt_heli *h, const jt_trim_x *controls, jt_vec3 v_air_heli,
                          jt_vec3 omega_heli, double density, jt_vec3 *force_heli,
                          jt_vec3 *moment_heli);

/* The main rotor's flapping (beta0, beta1c, beta1s: rad, shaft axes, jt_trim's convention) in
 * the state of jt_heli_loads: the quasi-steady flapping its loads are solved with. At a trim's
 * state with zero rates, the trim's flapping. Pure. */
JT_API void jt_heli_flapping(const jt_heli *h, const jt_trim_x *controls, jt_vec3 v_air_heli,
                             jt_vec3 omega_heli, double density, double beta[3]);
/* The same in ground effect: the reference point height (m, > 0; <= 0: no ground) above a
 * flat ground with the helicopter at attitude q_ned_from_heli, as jt_heli_fly flies it. */
JT_API void jt_heli_flapping_ground(const jt_heli *h, const jt_trim_x *controls,
                                    jt_vec3 v_air_heli, jt_vec3 omega_heli, double density,
                                    double height, jt_quat q_ned_from_heli, double beta[3]);

/* Adds a carried store to h (docs/helicopter.md, "The loaded helicopter"). JT_ERR_INPUT naming
 * the field ("mass", "position", "inertia", "stores") for a mass that is not > 0 and finite, a
 * non-finite c.g. or inertia, or more than JT_HELI_MAX_STORES stores; h is then unchanged. */
JT_API jt_status jt_heli_add_store(jt_heli *h, const jt_heli_store *store, jt_error *err);

/* JT_ERR_INPUT when h with all its stores is heavier than the data set's max_mass or has its
 * c.g. outside the data set's cg_limits, naming the limit ("max_mass", "cg_limits.x",
 * "cg_limits.y") and the values; JT_OK when within them or none are given. */
JT_API jt_status jt_heli_check_limits(const jt_heli *h, jt_error *err);

/* The mass properties of h with its stores, less store `released` (an index into h->stores; -1:
 * none), relative to the reference point: mass m + sum m_i, c.g. cg_body = sum m_i r_i / mass
 * (exactly 0 when nothing is carried), inertia about that c.g. by parallel axes. JT_ERR_INPUT
 * for an index out of range or a result that is no physical rigid body. */
JT_API jt_status jt_heli_mass_props(const jt_heli *h, int released, jt_mass_props *out,
                                    jt_error *err);

/* The helicopter's flight after the release. */
typedef struct jt_heli_motion {
    jt_mass_props mass; /* after the release; mass.cg_body: the flown c.g. from the reference
                           point (for jt_traj_pose_ref_point) */
    jt_traj traj;       /* the motion of that c.g. (not of the reference point), t = 0 at the
                           release; owned, released by jt_heli_motion_free */
} jt_heli_motion;

/* A load on the helicopter from outside its model, such as the ejectors' reaction at their
 * racks: fn adds a force and a moment about the reference point (helicopter axes; both start at
 * zero) at time t (s from the release) with the reference point at pos_ned and the helicopter's
 * attitude q_ned_from_heli. It must be a pure function of its arguments, as jt_force_fn. */
typedef struct jt_heli_push {
    void (*fn)(void *ctx, double t, jt_vec3 pos_ned, jt_quat q_ned_from_heli, jt_vec3 *force_heli,
               jt_vec3 *moment_heli);
    void *ctx;
} jt_heli_push;

/* Flies the helicopter in 6DoF with the controls of *trim frozen, from its trimmed steady
 * motion at state (V, R; the air from jt_atmosphere at state->altitude, state->dt: the air the
 * trim must have been solved in), with store `released` (index into h->stores, -1: none)
 * leaving at t = 0: the body flown is jt_heli_mass_props(h, released), pushed by push (NULL:
 * nothing else). The frame is drop.h's: the NED
 * origin at the reference point at t = 0, x_ned along the horizontal flight path, attitude
 * Rz(psi) Ry(theta) Rx(phi) of the trim, velocity (V, 0, R); no wind. Loads: jt_heli_loads at
 * the reference point plus the data set's gravity; with state->ground, the main rotor in ground
 * effect at its hub's height above the ground, which lies state->height below the reference
 * point at t = 0 (the trim must then have been solved with the same ground). opts NULL:
 * jt_traj_opts_default(). JT_ERR_INPUT for a bad release (jt_heli_mass_props), a trim that does not
 * belong to (V, R), a state outside the atmosphere; integrator failures as jt_traj_run. */
JT_API jt_status jt_heli_fly(const jt_heli *h, const jt_trim *trim, const jt_trim_query *state,
                             int released, const jt_heli_push *push, const jt_traj_opts *opts,
                             jt_heli_motion *out, jt_error *err);
JT_API void jt_heli_motion_free(jt_heli_motion *m);

/* The reference point's pose at time t (clamped to the trajectory): its position and velocity
 * (v_cg + omega x r) in NED, the attitude and the body rates. This is the pose that the
 * helicopter's axes and mesh hang on. */
JT_API jt_traj_pose jt_heli_motion_pose(const jt_heli_motion *m, double t);

#endif
