/* The helicopter's pose during a drop, which the airflow, the relative motion and the drop file
 * all read: the trimmed steady motion, or the 6DoF flight after the release. Its own file, below
 * drop.c, so that those files do not call back into the flight.
 *
 * The steady motion of a manoeuvre turns at a constant angular velocity omega: fixed in the
 * ground frame, since it is fixed in body axes and the body turns about it. So every vector of
 * the helicopter's (its velocity, its attitude) turns by Rot(omega t), and the reference point
 * moves along the integral of Rot(omega s) v0: a circle about the vertical in a turn, an arc in
 * the vertical plane in a pull-up or push-over (docs/flight-mechanics.md, "Release in a
 * manoeuvre"). */
#include "trajectory/drop_impl.h"

#include "jettison/atmosphere.h"

#include <math.h>

/* Rot(omega t) as a quaternion. */
static jt_quat turned(jt_vec3 omega_ned, double t)
{
    double w = jt_vec3_norm(omega_ned);
    return jt_quat_from_axis_angle(jt_vec3_scale(omega_ned, 1.0 / w), w * t);
}

void jt_drop_heli_steady(const jt_drop_result *r, double t, jt_vec3 *pos_ned,
                         jt_quat *q_ned_from_heli, jt_vec3 *vel_ned)
{
    jt_vec3 omega = r->heli_omega_ned, v0 = r->heli_vel_ned;
    double w = jt_vec3_norm(omega);
    if (w == 0) { /* straight: exactly the uniform motion */
        *pos_ned = jt_vec3_scale(v0, t);
        *q_ned_from_heli = r->heli_q_ned_from_heli;
        *vel_ned = v0;
        return;
    }
    /* Rodrigues: with k = omega / w and a = w t, the integral of Rot(k, w s) v0 over [0, t] is
       v_par t + v_perp sin(a) / w + (k x v0)(1 - cos a) / w */
    jt_vec3 k = jt_vec3_scale(omega, 1.0 / w), par = jt_vec3_scale(k, jt_vec3_dot(k, v0));
    jt_vec3 perp = jt_vec3_sub(v0, par);
    double a = w * t;
    *pos_ned = jt_vec3_add(jt_vec3_add(jt_vec3_scale(par, t), jt_vec3_scale(perp, sin(a) / w)),
                           jt_vec3_scale(jt_vec3_cross(k, v0), (1 - cos(a)) / w));
    jt_quat rot = turned(omega, t);
    *q_ned_from_heli = jt_quat_normalize(jt_quat_mul(rot, r->heli_q_ned_from_heli));
    *vel_ned = jt_quat_rotate(rot, v0);
}

void jt_drop_heli_6dof_frame(const jt_drop_case *c, const jt_drop_result *r, jt_vec3 *origin_ned,
                             jt_quat *ned_from_flight)
{
    jt_vec3 v;
    jt_quat q;
    jt_drop_heli_steady(r, c->delay, origin_ned, &q, &v);
    double w = jt_vec3_norm(r->heli_omega_ned);
    *ned_from_flight = w == 0 ? jt_quat_identity() : turned(r->heli_omega_ned, c->delay);
}

void jt_drop_heli_pose(const jt_drop_case *c, const jt_drop_result *r, double t, jt_vec3 *pos_ned,
                       jt_quat *q_ned_from_heli)
{
    jt_vec3 vel;
    if (!r->heli_6dof || t <= c->delay) { /* the trimmed motion, also before the release */
        jt_drop_heli_steady(r, t, pos_ned, q_ned_from_heli, &vel);
        return;
    }
    jt_traj_pose p = jt_heli_motion_pose(&r->heli, t - c->delay);
    jt_vec3 o;
    jt_quat f;
    jt_drop_heli_6dof_frame(c, r, &o, &f);
    if (jt_vec3_norm(r->heli_omega_ned) == 0) { /* straight: the flight's frame is the drop's */
        *pos_ned = jt_vec3_add(o, p.pos_ned);
        *q_ned_from_heli = p.q_ned_from_body;
        return;
    }
    *pos_ned = jt_vec3_add(o, jt_quat_rotate(f, p.pos_ned));
    *q_ned_from_heli = jt_quat_normalize(jt_quat_mul(f, p.q_ned_from_body));
}

void jt_drop_flapping(const jt_drop_case *c, const jt_drop_result *r, double t, double beta[3])
{
    beta[0] = r->trim.beta0;
    beta[1] = r->trim.beta1c;
    beta[2] = r->trim.beta1s;
    if (!r->heli_6dof || t <= c->delay || c->heli.is_table) {
        return;
    }
    jt_traj_pose p = jt_heli_motion_pose(&r->heli, t - c->delay);
    /* the reference point's velocity (no wind), where the loads are referred */
    jt_vec3 v_heli = jt_vec3_add(jt_quat_rotate(jt_quat_conj(p.q_ned_from_body), p.vel_ned),
                                 jt_vec3_cross(p.omega_body,
                                               jt_vec3_scale(r->heli.mass.cg_body, -1.0)));
    jt_vec3 ref_ned;
    jt_quat q;
    jt_drop_heli_pose(c, r, t, &ref_ned, &q);
    double z = ref_ned.z;
    jt_air air;
    jt_error e = {0};
    double h = jt_geopotential_altitude(jt_geometric_altitude(r->state.altitude) - z);
    if (jt_atmosphere(h, r->state.dt, &air, &e) == JT_OK) { /* the flight was flown in it */
        double height = r->ground ? r->ground_z_ned - z : 0; /* the ground effect flown */
        jt_heli_flapping_ground(&c->heli.heli, &r->trim.x, v_heli, p.omega_body, air.density,
                                height, q, beta);
    }
}
