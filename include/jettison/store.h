/* Step 2: the released store's own forces: aerodynamics from its polar at the local inflow,
 * rotational damping, and the ejectors that push it off the mount (docs/flight-mechanics.md).
 * Pure functions of the state they are given, safe from many threads. Vectors say their frame:
 * _store (store body axes, docs/frames.md). */
#ifndef JETTISON_STORE_H
#define JETTISON_STORE_H

#include "jettison/core.h"

typedef struct jt_polar jt_polar;

typedef struct jt_store_aero {
    const jt_polar *polar;    /* kind aero, about ref_point; borrowed */
    double area, length;      /* S_ref, l_ref (m2, m): the polar's */
    jt_vec3 ref_offset_store; /* the polar's moment reference point minus the store's c.g.,
                                 store axes (m): 0 when the polar is about the c.g. */
    double clp, cmq, cnr;     /* damping derivatives per rad of p l / 2V etc. (negative damps) */
    double v_floor;           /* the V in l / 2V never drops below this (m/s); default 1 */
    bool scaled;              /* scale the polar's coefficients (store.polar_scale) */
    double scale[6];          /* CX CY CZ Cl Cm Cn's factors (when scaled; the polar's 1) */
} jt_store_aero;

/* Force and moment about the c.g. (store axes) for the store moving at v_air_store relative to
 * the local air (its velocity minus the wind, store axes, m/s), rotating at omega_store (rad/s,
 * relative to the air mass), in air of density rho. Zero force and the damping moment only at
 * zero airspeed. */
JT_API void jt_store_aero_forces(const jt_store_aero *a, jt_vec3 v_air_store, jt_vec3 omega_store,
                                 double rho, jt_vec3 *force_store, jt_vec3 *moment_store);

/* The strip correction for a non-uniform inflow along the store (docs/flight-mechanics.md,
 * "Strip correction"): the polar gives the loads at the c.g.'s inflow; each station of the
 * body then adds the slender-body (Munk) normal force of the difference between its own
 * cross-flow and the c.g.'s. The body is a profile of radii along the store's x axis, joined
 * by straight lines (cones); the stations are its points and the midpoints between them. */
enum { JT_STRIP_PROFILE_MAX = 64 };
typedef struct jt_store_strips {
    int n;                               /* profile points, 2 .. JT_STRIP_PROFILE_MAX; 0: none */
    double x[JT_STRIP_PROFILE_MAX];      /* m, along the store's x axis (forward) from the
                                            profile's origin, increasing: tail first */
    double radius[JT_STRIP_PROFILE_MAX]; /* m, >= 0 */
    jt_vec3 origin_store;                /* the profile's origin minus the c.g., store axes (m):
                                            the polar's reference point (store.cg_offset) */
    bool pitch_rate, yaw_rate;           /* the rotation's cross-flow (omega x r) enters the
                                            strips in pitch / in yaw: false where store.damping
                                            gives cmq / cnr, which then replaces it */
} jt_store_strips;

/* Station j's position from the c.g. (store axes, m): origin_store + (x_j, 0, 0). */
JT_API jt_vec3 jt_store_strip_point(const jt_store_strips *s, int j);
/* The strip stations: 2 n - 1 (0 for no profile); station j's x (m, from the profile's origin):
 * profile point j / 2 for even j, the midpoint after it for odd j. */
JT_API int jt_store_strip_count(const jt_store_strips *s);
JT_API double jt_store_strip_x(const jt_store_strips *s, int j);

/* The strips' force and moment about the c.g. (store axes) added to the polar's: the store
 * flies at airspeed v (m/s, the c.g.'s) in air of density rho, rotating at omega_store (rad/s),
 * and dwind_store[j] is the air's velocity at station j minus at the c.g. (store axes, m/s).
 * Per unit length, with u(x) the cross-flow (y, z) of the station's velocity through the air
 * minus the c.g.'s, u = (omega x r) - dwind (r from the c.g.), and u_rot its rotation part:
 *     f(x) = rho v [d(S u)/dx + S du_rot/dx],  S = pi r^2
 * (the second term is the incidence-rate part that store.damping's estimate lumps with the
 * rate, docs/estimate.md "Damping"), the moment taken about the origin and moved to the c.g.
 * as the polar's is. Integrated exactly for the conical profile and a u linear over each
 * cone. Returns false, and zero loads, when every u is exactly zero (uniform air and no
 * rotation the strips take): the caller then adds nothing, so uniform flow is unchanged bit for
 * bit. */
JT_API bool jt_store_strip_loads(const jt_store_strips *s, double v, double rho,
                                 jt_vec3 omega_store, const jt_vec3 *dwind_store,
                                 jt_vec3 *force_store, jt_vec3 *moment_store);

/* The slender-body range of the strips: linear in each station's incidence difference, the
 * theory's sin 2a / 2 drawn as a is 4.5 % high at 15 deg (docs/flight-mechanics.md). */
#define JT_STRIP_SLENDER_DEG 15.0
/* The largest angle (rad) between a station's velocity through the air and the c.g.'s, seen
 * across the flow: atan(|u| / v) over the stations (the arguments of jt_store_strip_loads); 0
 * without strips, pi / 2 for a u != 0 at v = 0. */
JT_API double jt_store_strip_angle(const jt_store_strips *s, double v, jt_vec3 omega_store,
                                   const jt_vec3 *dwind_store);

enum { JT_EJECTOR_TABLE_MAX = 32 };

/* An ejector: a piston in its rack, which is fixed in the helicopter, pushing along the rack's
 * axis on its foot, a point of the store. It pushes while the foot has moved less than the
 * stroke along the axis from where it started, measured at the foot and relative to the rack,
 * so unequal forces or feet pitch and roll the store. The force is a constant, or a table over
 * the stroke. Its reaction at the rack (jt_ejector_loads) pushes a 6DoF helicopter
 * (docs/flight-mechanics.md, "The ejectors' reaction"). */
typedef struct jt_ejector {
    jt_vec3 foot_store;  /* the foot: from the store's c.g., store axes (m) */
    jt_vec3 axis_heli;   /* unit, the rack's axis: the push, helicopter axes (down: +z) */
    jt_vec3 start_heli;  /* the foot at carriage: helicopter axes, from its reference point (m) */
    double stroke;       /* m, > 0 */
    double force;        /* N, >= 0: the push when n_table is 0 */
    int n_table;         /* 0, or 2 .. JT_EJECTOR_TABLE_MAX points of the force over the stroke: */
    double table_stroke[JT_EJECTOR_TABLE_MAX]; /* m: from 0, increasing, the last >= stroke */
    double table_force[JT_EJECTOR_TABLE_MAX];  /* N, >= 0; linear in between */
} jt_ejector;

/* The foot's stroke (m): its displacement along the rack's axis from its start, for the store's
 * c.g. at cg_heli (helicopter axes) with its axes at heli_from_store. */
JT_API double jt_ejector_stroke(const jt_ejector *e, jt_vec3 cg_heli, jt_mat3 heli_from_store);
/* The push (N) at stroke s: the constant, or the table's value (below 0 its first); 0 from the
 * end of the stroke on. */
JT_API double jt_ejector_push(const jt_ejector *e, double s);

/* The ejectors' loads on the store at one pose, and their reaction on the helicopter. */
typedef struct jt_ejector_loads {
    jt_vec3 force_store, moment_store; /* on the store: store axes, the moment about its c.g. */
    jt_vec3 force_heli, moment_heli;   /* the reaction at the racks: helicopter axes, the moment
                                          about the helicopter's reference point */
    bool spent;                        /* every foot has reached the end of its stroke */
} jt_ejector_loads;

/* The n ejectors' loads for the store's c.g. at cg_heli with its axes at heli_from_store. */
JT_API void jt_ejector_loads_at(const jt_ejector *e, int n, jt_vec3 cg_heli,
                                jt_mat3 heli_from_store, jt_ejector_loads *out);
/* The same with the stroke's end decided by the caller (an integrator's switch): ejector i
 * pushes while pushing[i], its stroke held short of its end, and not at all after. */
JT_API void jt_ejector_loads_held(const jt_ejector *e, int n, jt_vec3 cg_heli,
                                  jt_mat3 heli_from_store, const bool *pushing,
                                  jt_ejector_loads *out);

#endif
