/* The helicopter's pose during a drop, which the airflow, the relative motion and the drop file
 * all read: the trimmed steady motion, or the 6DoF flight after the release. Its own file, below
 * drop.c, so that those files do not call back into the flight. */
#include "trajectory/drop_impl.h"

#include "jettison/atmosphere.h"

void jt_drop_heli_pose(const jt_drop_case *c, const jt_drop_result *r, double t,
                       jt_vec3 *pos_ned, jt_quat *q_ned_from_heli)
{
    if (!r->heli_6dof || t <= c->delay) { /* the trimmed motion, also before the release */
        *pos_ned = jt_vec3_scale(r->heli_vel_ned, t);
        *q_ned_from_heli = r->heli_q_ned_from_heli;
        return;
    }
    jt_traj_pose p = jt_heli_motion_pose(&r->heli, t - c->delay);
    *pos_ned = jt_vec3_add(jt_vec3_scale(r->heli_vel_ned, c->delay), p.pos_ned);
    *q_ned_from_heli = p.q_ned_from_body;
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
    jt_vec3 v_heli = jt_quat_rotate(jt_quat_conj(p.q_ned_from_body), p.vel_ned); /* no wind */
    double z = r->heli_vel_ned.z * c->delay + p.pos_ned.z;
    jt_air air;
    jt_error e = {0};
    double h = jt_geopotential_altitude(jt_geometric_altitude(r->state.altitude) - z);
    if (jt_atmosphere(h, r->state.dt, &air, &e) == JT_OK) { /* the flight was flown in it */
        jt_heli_flapping(&c->heli.heli, &r->trim.x, v_heli, p.omega_body, air.density, beta);
    }
}
