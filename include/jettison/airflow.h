/* Step 2: the air the released store flies through, besides the freestream: the main rotor's
 * downwash and the fuselage's difference vector (docs/flight-mechanics.md).
 *
 * Downwash: a skewed wake cylinder of the rotor's radius leaves the disc along the wake axis,
 * tilted from the disc normal by the wake skew angle chi towards the way the freestream
 * carries it. Inside, the air moves along the axis at the actuator-disc law
 *     v(s) = v_i (1 + s / sqrt(s^2 + R^2))
 * of the distance s from the disc along the axis: 0 far above, v_i at the disc, 2 v_i far below
 * (momentum theory's fully developed wake). Below the disc the wake contracts as continuity
 * asks, R_w(s) = R sqrt(v_i / v(s)), to R / sqrt(2) far below. The edge is smoothed over a band
 * of the wake's radius. The induced velocity at the disc is the trim's, which holds the ground
 * effect when the trim had a ground (jt_ground_effect_factor); within a rotor radius of the
 * ground the flow towards it stagnates and turns outward (jt_rotor_wake_velocity).
 *
 * Difference vector: the fuselage bends the local flow at the store's mount; a polar of kind
 * difference-vector gives dv per inflow direction; scaled by the inflow speed it is a gust on
 * the store that fades as the store leaves the mount.
 * All pure functions, safe from many threads; vectors in helicopter body axes (_heli). */
#ifndef JETTISON_AIRFLOW_H
#define JETTISON_AIRFLOW_H

#include "jettison/core.h"

typedef struct jt_polar jt_polar;

typedef struct jt_rotor_wake {
    jt_vec3 hub_heli;    /* rotor hub (m) */
    jt_vec3 normal_heli; /* unit disc normal along the thrust (up the shaft; -z for no tilt) */
    jt_vec3 skew_heli;   /* unit vector in the disc plane the wake is swept towards (aft in
                            forward flight); any in-plane unit vector when chi = 0 */
    double radius;       /* m */
    double v_induced;    /* induced velocity at the disc (m/s, >= 0) */
    double chi;          /* wake skew angle from the normal (rad, [0, pi]): above pi/2 the flow
                            through the disc goes up (windmill-brake) and the wake with it */
    double edge;         /* half-width of the smoothed edge, fraction of the radius; 0.1 */
    double hub_height;   /* hub height above the ground (m), which is taken parallel to the
                            disc; <= 0 or inf: no ground */
} jt_rotor_wake;

/* A wake from the trim: the skew direction is the in-plane part of the air's velocity relative
 * to the helicopter, u_air_heli (m/s; in hover any in-plane direction). */
JT_API jt_rotor_wake jt_rotor_wake_make(jt_vec3 hub_heli, jt_vec3 normal_heli, double radius,
                                        double v_induced, double chi, jt_vec3 u_air_heli);

/* The downwash at a point: the air's velocity (m/s, heli axes) that the wake adds there, along
 * the wake axis (away from the disc); zero outside the cylinder and below the ground. Within
 * one rotor radius delta of the ground (hub_height > 0) its component towards the ground, w,
 * is w zeta (2 - zeta) at zeta = height above the ground / delta (0 at the ground), and the
 * flux lost turns outward: rho w (1 - zeta) / delta for the point's offset rho, parallel to
 * the ground, from where the wake axis meets it (an axisymmetric stagnation flow). */
JT_API jt_vec3 jt_rotor_wake_velocity(const jt_rotor_wake *w, jt_vec3 p_heli);

typedef enum jt_fade_law {
    JT_FADE_LINEAR,      /* 1 - s / L, 0 beyond L */
    JT_FADE_COSINE,      /* (1 + cos(pi s / L)) / 2, 0 beyond L: smooth at both ends */
    JT_FADE_EXPONENTIAL  /* exp(-s / L) */
} jt_fade_law;
/* "linear", "cosine", "exponential" */
JT_API const char *jt_fade_law_name(jt_fade_law f);

/* The fraction of the difference-vector gust left at distance s (m) from the mount. */
JT_API double jt_fade(jt_fade_law law, double length, double s);

/* The fuselage's gust at the mount for a local inflow u_air_heli (the air's velocity relative
 * to the helicopter at the mount, m/s): |u| dv(alpha, beta) from the difference-vector polar,
 * with (alpha, beta) the helicopter's inflow angles of that flow, times fade. Zero for still
 * air. */
JT_API jt_vec3 jt_fuselage_gust(const jt_polar *dv_polar, jt_vec3 u_air_heli, double fade);

#endif
