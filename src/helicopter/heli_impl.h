/* Private to src/helicopter: the rotor model and the load sum shared by the trim, the flight
 * after a release (heli_flight.c) and their tests. */
#ifndef JETTISON_HELI_IMPL_H
#define JETTISON_HELI_IMPL_H

#include "jettison/helicopter.h"

/* One rotor at one state, in its own shaft axes (x forward, y right, z down the shaft; the
 * rotor thrusts towards -z). */
typedef struct rotor_out {
    jt_vec3 force_shaft;  /* aerodynamic force on the rotor, N */
    jt_vec3 moment_shaft; /* moment on the hub (spring + torque), N m */
    double lambda0, mu, mu_z, ct, thrust, power;
    double beta[3];        /* beta0, beta1c, beta1s (rad) */
    double x_h, z_h;       /* mu and mu_z over the hover inflow at this thrust, sqrt(|CT|/2) */
    jt_inflow_state state; /* which branch the inflow is on (inflow.c) */
} rotor_out;

/* ---- the uniform inflow in every axial state (inflow.c, docs/helicopter.md) ------------- */

typedef struct inflow_info {
    double x, z;           /* mu / lambda_h, mu_z / lambda_h (z: the thrust's side is up) */
    jt_inflow_state state; /* JT_INFLOW_VORTEX_RING inside the empirical box */
} inflow_info;
/* lambda0 at thrust coefficient ct for advance ratio mu and axial ratio mu_z (down the shaft,
 * descent > 0): momentum theory, or the empirical box where it has no physical root;
 * continuous in (ct, mu, mu_z). info (may be NULL) says where the state lies. */
double inflow_at_thrust(double ct, double mu, double mu_z, inflow_info *info);
/* The lambda0 that solves lambda0 = inflow_at_thrust(c0 + c1 lambda0, mu, mu_z): the rotor's
 * thrust is linear in lambda0, CT = c0 + c1 lambda0 (Brent's method on a bracket). */
double inflow_solve(double c0, double c1, double mu, double mu_z);
/* The smallest positive root of Glauert's relation v sqrt(x^2 + (v - z)^2) = 1 (hover-
 * normalised: v = lambda0 / lambda_h, x = mu / lambda_h, z = mu_z / lambda_h). */
double inflow_momentum_root(double x, double z);
/* The axial curve in the empirical box (0 < z < 2, x = 0): Leishman's fit over its kappa,
 * taken to exactly 1 at z = 0 and z = 2. */
double inflow_axial_fit(double z);

/* Blade-element integration of one rotor: v_shaft is the hub's velocity relative to the air
 * in shaft axes (m/s); flapping false for the tail rotor (blades rigid in flap). */
void rotor_eval(const jt_rotor *r, double rho, jt_vec3 v_shaft, double theta0, double theta1s,
                double theta1c, bool flapping, rotor_out *out);

/* The same with the body rates omega_shaft (rad/s, shaft axes): they move each blade section
 * (r omega x r_blade) and add the blades' gyroscopic flapping moment; quasi-steady (no rate
 * derivatives, no hub acceleration). rotor_eval is this with zero rates. */
void rotor_eval_rates(const jt_rotor *r, double rho, jt_vec3 v_shaft, jt_vec3 omega_shaft,
                      double theta0, double theta1s, double theta1c, bool flapping, rotor_out *out);
/* The same with the hub hub_height (m) above a ground parallel to the disc: the induced
 * velocity takes the ground effect (jt_ground_effect_factor); hub_height <= 0: none
 * (rotor_eval_rates). */
void rotor_eval_ground(const jt_rotor *r, double rho, jt_vec3 v_shaft, jt_vec3 omega_shaft,
                       double theta0, double theta1s, double theta1c, bool flapping,
                       double hub_height, rotor_out *out);

/* The helicopter's aerodynamic and rotor loads (no gravity), body axes about the c.g. (the data
 * set's reference point), for the c.g.'s air-relative velocity v_heli and body rates omega_heli,
 * with the controls of x (its theta, phi unused). Each surface sees v + omega x r at its own
 * point; the rotors' states are kept in *main and *tail. The trim's balance and
 * jt_heli_loads share it. */
typedef struct heli_loads_out {
    jt_vec3 force_heli, moment_heli; /* N, N m */
    rotor_out main, tail;
    unsigned validity; /* the loads' JT_TRIM_VALIDITY_LIST bits: the rotors' vortex-ring
                          states, the fits held at their ends (not the power's) */
} heli_loads_out;
void heli_loads_eval(const jt_heli *h, const jt_trim_x *x, jt_vec3 v_heli, jt_vec3 omega_heli,
                     double rho, heli_loads_out *out);
/* The same with the main rotor's hub hub_height (m) above the ground (<= 0: no ground): its
 * inflow in ground effect, and JT_VALIDITY_GROUND_EFFECT below half a radius. The tail rotor
 * and the fuselage do not see the ground. */
void heli_loads_eval_ground(const jt_heli *h, const jt_trim_x *x, jt_vec3 v_heli,
                            jt_vec3 omega_heli, double rho, double hub_height, heli_loads_out *out);
/* The main rotor hub's height above the ground (m) for the reference point height above it and
 * the attitude ned_from_heli. */
double heli_hub_height(const jt_heli *h, double height, jt_mat3 ned_from_heli);

/* The manoeuvre's angular velocity in the trim's ground axes (x along the horizontal flight
 * path): (0, delta_n g / |(V, R)|, turn_rate), rad/s (docs/helicopter.md, "Manoeuvres"). */
jt_vec3 heli_manoeuvre_rates_ned(const jt_flight *f, double gravity);
/* JT_ERR_INPUT (field "n") for a manoeuvre the trim cannot hold: n <= 0, a non-finite rate, a
 * pull-up or push-over without forward speed, or one in a turn. */
jt_status heli_check_manoeuvre(double V, double turn_rate, double delta_n, jt_error *err);

/* The data set's mass plus every carried store's (kg). */
double heli_total_mass(const jt_heli *h);

/* The main rotor's shaft axes in body axes: heli_from_shaft. */
jt_mat3 heli_from_main_shaft(const jt_rotor *r);

/* The c.g.'s velocity relative to the air in body axes for horizontal airspeed V, rate of
 * descent R and sideslip S at attitudes (theta, phi); *psi the heading that gives S (relative
 * to the air's horizontal direction). */
jt_vec3 heli_air_velocity(double V, double R, double S, double theta, double phi, double *psi);

#endif
