/* The helicopter after a release: its loads in any state and its 6DoF flight with frozen
 * controls and the mass, c.g. and inertia left once a store has gone (heli_mass.c;
 * helicopter.h).
 *
 * The loads are the trim's own (heli_loads_eval), about the data set's c.g. The flown body is
 * what remains, whose c.g. is elsewhere: the integrator tracks that c.g., so each evaluation
 * moves the state to the reference point for the loads and the moment back to the c.g. */
#include "helicopter/heli_impl.h"
#include "jettison/atmosphere.h"
#include "jettison/dynamics.h"

#include <math.h>
#include <string.h>

void jt_heli_loads(const jt_heli *h, const jt_trim_x *controls, jt_vec3 v_air_heli,
                   jt_vec3 omega_heli, double density, jt_vec3 *force_heli, jt_vec3 *moment_heli)
{
    heli_loads_out lo;
    heli_loads_eval(h, controls, v_air_heli, omega_heli, density, &lo);
    *force_heli = lo.force_heli;
    *moment_heli = lo.moment_heli;
}

void jt_heli_flapping(const jt_heli *h, const jt_trim_x *controls, jt_vec3 v_air_heli,
                      jt_vec3 omega_heli, double density, double beta[3])
{
    heli_loads_out lo;
    heli_loads_eval(h, controls, v_air_heli, omega_heli, density, &lo);
    memcpy(beta, lo.main.beta, sizeof lo.main.beta);
}

void jt_heli_flapping_ground(const jt_heli *h, const jt_trim_x *controls, jt_vec3 v_air_heli,
                             jt_vec3 omega_heli, double density, double height,
                             jt_quat q_ned_from_heli, double beta[3])
{
    double hub_height =
        height > 0 ? heli_hub_height(h, height, jt_quat_to_mat3(q_ned_from_heli)) : 0;
    heli_loads_out lo;
    heli_loads_eval_ground(h, controls, v_air_heli, omega_heli, density, hub_height, &lo);
    memcpy(beta, lo.main.beta, sizeof lo.main.beta);
}

/* ---- the flight ------------------------------------------------------------------------- */

typedef struct fly_ctx {
    const jt_heli *h;
    const jt_heli_push *push; /* may be NULL */
    jt_trim_x controls;
    jt_vec3 cg_heli;        /* the flown c.g. from the reference point */
    double origin_altitude; /* m, geometric, of the NED origin */
    double dt;              /* K, ISA offset */
    double height;          /* m, the reference point's above the ground at t = 0; 0: none */
} fly_ctx;

static jt_status fly_loads(void *ctx, double t, const jt_rb_state *s, jt_loads *out, jt_error *err)
{
    const fly_ctx *x = ctx;
    jt_mat3 ned_from_heli = jt_quat_to_mat3(s->q_ned_from_body);
    jt_vec3 ref_from_cg = jt_vec3_scale(x->cg_heli, -1.0);
    /* the air at the reference point, where the loads are referred */
    double z_ref = s->pos_ned.z - jt_mat3_apply(ned_from_heli, x->cg_heli).z;
    jt_air air;
    jt_status st =
        jt_atmosphere(jt_geopotential_altitude(x->origin_altitude - z_ref), x->dt, &air, err);
    if (st != JT_OK) {
        return st;
    }
    jt_vec3 v_heli = jt_vec3_add(jt_mat3_apply(jt_mat3_transpose(ned_from_heli), s->vel_ned),
                                 jt_vec3_cross(s->omega_body, ref_from_cg));
    /* the ground stays where it was at the release: the hub's height changes as it flies */
    double hub_height = x->height > 0 ? heli_hub_height(x->h, x->height - z_ref, ned_from_heli) : 0;
    heli_loads_out lo;
    heli_loads_eval_ground(x->h, &x->controls, v_heli, s->omega_body, air.density, hub_height, &lo);
    jt_vec3 f = lo.force_heli, m = lo.moment_heli;
    if (x->push != NULL) {
        jt_vec3 fp = {0, 0, 0}, mp = {0, 0, 0};
        jt_vec3 ref_ned = jt_vec3_add(s->pos_ned, jt_mat3_apply(ned_from_heli, ref_from_cg));
        x->push->fn(x->push->ctx, t, ref_ned, s->q_ned_from_body, &fp, &mp);
        f = jt_vec3_add(f, fp);
        m = jt_vec3_add(m, mp);
    }
    out->force_body = f;
    out->moment_body = jt_vec3_add(m, jt_vec3_cross(ref_from_cg, f));
    return JT_OK;
}

/* The trim must be the steady motion of (V, R): its body velocity is heli_from_ned (V, 0, R),
 * and its rates those of the state's manoeuvre. */
static jt_status check_trim(const jt_trim *tr, const jt_trim_query *q, jt_mat3 ned_from_heli,
                            double g, jt_error *err)
{
    jt_vec3 v_ned = {q->V, 0, q->R};
    jt_vec3 v = jt_mat3_apply(jt_mat3_transpose(ned_from_heli), v_ned);
    double miss = jt_vec3_dist(v, tr->v_heli);
    if (!(miss <= 1e-6 * (1 + jt_vec3_norm(v_ned)))) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "trim",
                       "the trim is not the steady flight at V %g m/s, R %g m/s: its body "
                       "velocity (%g, %g, %g) m/s differs by %g m/s",
                       q->V, q->R, tr->v_heli.x, tr->v_heli.y, tr->v_heli.z, miss);
    }
    jt_flight f = {.V = q->V, .R = q->R, .S = q->S, .density = 1, .turn_rate = q->turn_rate,
                   .delta_n = q->delta_n};
    jt_vec3 w = jt_mat3_apply(ned_from_heli, tr->omega_heli);
    double w_miss = jt_vec3_dist(w, heli_manoeuvre_rates_ned(&f, g));
    if (!(w_miss <= 1e-9 * (1 + jt_vec3_norm(w)))) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "trim",
                       "the trim's body rates are not the manoeuvre's (turn rate %g deg/s, n "
                       "%g): they differ by %g rad/s",
                       q->turn_rate / JT_DEG, 1 + q->delta_n, w_miss);
    }
    return JT_OK;
}

jt_status jt_heli_fly(const jt_heli *h, const jt_trim *trim, const jt_trim_query *state,
                      int released, const jt_heli_push *push, const jt_traj_opts *opts,
                      jt_heli_motion *out, jt_error *err)
{
    memset(out, 0, sizeof *out);
    jt_quat q0 = jt_quat_from_euler321(trim->psi, trim->x.theta, trim->x.phi);
    jt_mat3 ned_from_heli = jt_quat_to_mat3(q0);
    jt_status st = jt_heli_mass_props(h, released, &out->mass, err);
    st = st == JT_OK ? check_trim(trim, state, ned_from_heli, h->gravity, err) : st;
    jt_air air;
    st = st == JT_OK ? jt_atmosphere(state->altitude, state->dt, &air, err) : st;
    if (st != JT_OK) {
        return st;
    }
    fly_ctx x = {.h = h,
                 .push = push,
                 .controls = trim->x,
                 .cg_heli = out->mass.cg_body,
                 .origin_altitude = jt_geometric_altitude(state->altitude),
                 .dt = state->dt,
                 .height = state->ground ? state->height : 0};
    jt_rigid_body body = {.mass = out->mass,
                          .gravity = jt_gravity_default(),
                          .origin_altitude = x.origin_altitude,
                          .force = fly_loads,
                          .force_ctx = &x};
    body.gravity.g0 = h->gravity; /* the trim's weight */
    /* the reference point moves with (V, 0, R); the flown c.g. with the manoeuvre's rates too */
    jt_vec3 v_cg = jt_vec3_add(
        jt_vec3_make(state->V, 0, state->R),
        jt_mat3_apply(ned_from_heli, jt_vec3_cross(trim->omega_heli, out->mass.cg_body)));
    jt_rb_state s0 = {.pos_ned = jt_mat3_apply(ned_from_heli, out->mass.cg_body),
                      .vel_ned = v_cg,
                      .q_ned_from_body = q0,
                      .omega_body = trim->omega_heli};
    jt_traj_opts o = opts != NULL ? *opts : jt_traj_opts_default();
    return jt_traj_run(&body, &s0, &o, &out->traj, err);
}

void jt_heli_motion_free(jt_heli_motion *m)
{
    if (m != NULL) {
        jt_traj_free(&m->traj);
    }
}

jt_traj_pose jt_heli_motion_pose(const jt_heli_motion *m, double t)
{
    jt_traj_pose p = jt_traj_pose_at(&m->traj, t);
    jt_vec3 ref_from_cg = jt_vec3_scale(m->mass.cg_body, -1.0);
    p.vel_ned = jt_vec3_add(
        p.vel_ned, jt_quat_rotate(p.q_ned_from_body, jt_vec3_cross(p.omega_body, ref_from_cg)));
    p.pos_ned = jt_traj_pose_ref_point(&p, m->mass.cg_body);
    return p;
}
