/* The helicopter after a release: its loads in any state, its carried stores, and its 6DoF
 * flight with frozen controls and the mass, c.g. and inertia left once a store has gone
 * (helicopter.h).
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

/* ---- mass properties after the release ------------------------------------------------- */

/* m (|d|^2 E - d d^T): what a point mass m at d adds to an inertia tensor about the origin. */
static jt_mat3 point_inertia(double m, jt_vec3 d)
{
    double v[3] = {d.x, d.y, d.z}, dd = jt_vec3_dot(d, d);
    jt_mat3 out;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            out.m[i][j] = m * ((i == j ? dd : 0) - v[i] * v[j]);
        }
    }
    return out;
}

static jt_mat3 mat3_axpy(jt_mat3 a, double s, jt_mat3 b)
{
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            a.m[i][j] += s * b.m[i][j];
        }
    }
    return a;
}

static bool mat3_finite(jt_mat3 a)
{
    bool ok = true;
    for (int i = 0; i < 9; i++) {
        ok = ok && isfinite(a.m[i / 3][i % 3]);
    }
    return ok;
}

static bool vec3_finite(jt_vec3 v)
{
    return isfinite(v.x) && isfinite(v.y) && isfinite(v.z);
}

jt_status jt_heli_add_store(jt_heli *h, const jt_heli_store *store, jt_error *err)
{
    if (h->n_stores >= JT_HELI_MAX_STORES) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "stores",
                       "expected at most %d carried stores", JT_HELI_MAX_STORES);
    }
    if (!(store->mass > 0) || !isfinite(store->mass)) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "mass",
                       "expected a carried store's mass > 0 kg, found %g kg", store->mass);
    }
    jt_vec3 r = store->cg_heli;
    if (!vec3_finite(r)) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "position",
                       "expected a finite c.g. of the carried store, found (%g, %g, %g) m", r.x,
                       r.y, r.z);
    }
    if (!mat3_finite(store->inertia_heli)) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "inertia",
                       "expected a finite inertia of the carried store");
    }
    h->stores[h->n_stores++] = *store;
    return JT_OK;
}

jt_status jt_heli_check_limits(const jt_heli *h, jt_error *err)
{
    jt_mass_props mp;
    jt_status st = jt_heli_mass_props(h, -1, &mp, err);
    if (st != JT_OK) {
        return st;
    }
    jt_vec3 c = mp.cg_body;
    if (h->max_mass > 0 && mp.mass > h->max_mass) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "max_mass",
                       "the helicopter with its stores weighs %.1f kg, above the data set's "
                       "max_mass %.1f kg",
                       mp.mass, h->max_mass);
    }
    if (h->has_cg_x && !(c.x >= h->cg_x[0] && c.x <= h->cg_x[1])) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "cg_limits.x",
                       "the helicopter with its stores has its c.g. at x = %.4f m, outside the "
                       "data set's cg_limits.x [%g, %g] m",
                       c.x, h->cg_x[0], h->cg_x[1]);
    }
    if (h->has_cg_y && !(c.y >= h->cg_y[0] && c.y <= h->cg_y[1])) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "cg_limits.y",
                       "the helicopter with its stores has its c.g. at y = %.4f m, outside the "
                       "data set's cg_limits.y [%g, %g] m",
                       c.y, h->cg_y[0], h->cg_y[1]);
    }
    return JT_OK;
}

jt_status jt_heli_mass_props(const jt_heli *h, int released, jt_mass_props *out, jt_error *err)
{
    if (released < -1 || released >= h->n_stores) {
        return h->n_stores == 0
                   ? jt_fail(err, JT_ERR_INPUT, "", 0, "release",
                             "the helicopter carries no store to release (store %d): expected "
                             "-1, nothing released",
                             released)
                   : jt_fail(err, JT_ERR_INPUT, "", 0, "release",
                             "expected a released store from 0 to %d of those carried (or -1: "
                             "none), found %d",
                             h->n_stores - 1, released);
    }
    /* the data set's tensor about its c.g. (the reference point); ixz is the product integral */
    jt_mat3 i_ref = {{{h->ixx, 0, -h->ixz}, {0, h->iyy, 0}, {-h->ixz, 0, h->izz}}};
    double m = h->mass;
    jt_vec3 moment = {0, 0, 0}; /* sum m_i r_i */
    for (int i = 0; i < h->n_stores; i++) {
        const jt_heli_store *s = &h->stores[i];
        if (i != released) {
            m += s->mass;
            moment = jt_vec3_add(moment, jt_vec3_scale(s->cg_heli, s->mass));
            i_ref = mat3_axpy(mat3_axpy(i_ref, 1, s->inertia_heli), 1,
                              point_inertia(s->mass, s->cg_heli));
        }
    }
    jt_vec3 cg = jt_vec3_scale(moment, 1.0 / m); /* exactly 0 with nothing carried */
    *out = (jt_mass_props){
        .mass = m, .cg_body = cg, .inertia_body = mat3_axpy(i_ref, -1, point_inertia(m, cg))};
    jt_error why = {0};
    if (jt_mass_props_check(out, &why) != JT_OK) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "release",
                       "the helicopter with its stores is no rigid body (%s: %s)", why.field,
                       why.message);
    }
    return JT_OK;
}

/* ---- the flight ------------------------------------------------------------------------- */

typedef struct fly_ctx {
    const jt_heli *h;
    const jt_heli_push *push; /* may be NULL */
    jt_trim_x controls;
    jt_vec3 cg_heli;        /* the flown c.g. from the reference point */
    double origin_altitude; /* m, geometric, of the NED origin */
    double dt;              /* K, ISA offset */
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
    jt_vec3 f, m;
    jt_heli_loads(x->h, &x->controls, v_heli, s->omega_body, air.density, &f, &m);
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

/* The trim must be the steady motion of (V, R): its body velocity is heli_from_ned (V, 0, R). */
static jt_status check_trim(const jt_trim *tr, const jt_trim_query *q, jt_mat3 ned_from_heli,
                            jt_error *err)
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
    st = st == JT_OK ? check_trim(trim, state, ned_from_heli, err) : st;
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
                 .dt = state->dt};
    jt_rigid_body body = {.mass = out->mass,
                          .gravity = jt_gravity_default(),
                          .origin_altitude = x.origin_altitude,
                          .force = fly_loads,
                          .force_ctx = &x};
    body.gravity.g0 = h->gravity; /* the trim's weight */
    /* no rates in the trim: every point moves with (V, 0, R) */
    jt_rb_state s0 = {.pos_ned = jt_mat3_apply(ned_from_heli, out->mass.cg_body),
                      .vel_ned = {state->V, 0, state->R},
                      .q_ned_from_body = q0,
                      .omega_body = {0, 0, 0}};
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
