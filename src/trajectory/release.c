/* The release's physics (docs/flight-mechanics.md, "Store forces and release"): the store's
 * loads on the mount and after it (its polar in the local air, damping, the ejectors' push), the
 * end of the constrained phase t_s in its motion relative to the helicopter, and a hang-up when
 * that end is never reached. */
#include "jettison/atmosphere.h"
#include "jettison/store.h"

#include "trajectory/drop_impl.h"

#include <math.h>

jt_status jt_drop_loads(void *ctx, double t_run, const jt_rb_state *s, jt_loads *out,
                        jt_error *err)
{
    const drop_ctx *x = ctx;
    const jt_drop_case *c = x->c;
    double t = t_run + x->t_offset;
    if (t < c->delay) { /* on the mount: with the helicopter, which does not accelerate */
        double g = jt_gravity_eval(&c->gravity, x->origin_z - s->pos_ned.z);
        out->force_ned = (jt_vec3){0, 0, -c->mass.mass * g};
        return JT_OK;
    }
    jt_vec3 p_heli;
    jt_mat3 heli_from_store;
    jt_vec3 v_air_store = jt_drop_store_air_velocity(x, t, s->pos_ned, s->vel_ned,
                                                     s->q_ned_from_body, &p_heli,
                                                     &heli_from_store);
    jt_air air;
    jt_status st = jt_atmosphere(x->altitude - s->pos_ned.z, x->dt, &air, err);
    if (st != JT_OK) {
        return st;
    }
    jt_vec3 f, m;
    jt_store_aero_forces(&c->aero, v_air_store, s->omega_body, air.density, &f, &m);
    jt_ejector_loads ej;
    jt_ejector_loads_at(c->ejectors, c->n_ejectors, p_heli, heli_from_store, &ej);
    out->force_body = jt_vec3_add(f, ej.force_store);
    out->moment_body = jt_vec3_add(m, ej.moment_store);
    return JT_OK;
}

/* The store's velocity and rates at t_s, flown there from the sample before it: the samples'
 * interpolant rounds off the ejectors' force steps (about 1 % of the pitch rate at 100 Hz), the
 * integrator does not. */
jt_status jt_drop_refine_separation(const jt_drop_case *c, drop_ctx *x, jt_drop_result *out,
                                    jt_error *err)
{
    const jt_traj *tr = &out->store;
    double t_s = out->separation.t;
    int k = 0;
    while (k + 1 < tr->n && tr->samples[k + 1].t <= t_s) {
        k++;
    }
    const jt_traj_sample *a = &tr->samples[k];
    jt_traj_sample at_s = *a;
    if (t_s > a->t) {
        jt_rigid_body body = {.mass = c->mass, .gravity = c->gravity,
                              .origin_altitude = x->origin_z, .force = jt_drop_loads,
                              .force_ctx = x};
        jt_rb_state s0 = {a->pos_ned, a->vel_ned, a->q_ned_from_body, a->omega_body};
        jt_traj_opts o = c->opts;
        o.duration = o.sample_dt = t_s - a->t;
        o.first_step = o.max_step = 0.0;
        jt_traj piece = {0};
        x->t_offset = a->t;
        jt_status st = jt_traj_run(&body, &s0, &o, &piece, err);
        x->t_offset = 0.0;
        if (st != JT_OK) {
            return st;
        }
        at_s = piece.samples[piece.n - 1];
        at_s.t = t_s;
        jt_traj_free(&piece);
    }
    jt_rel_sample rel = jt_drop_relative_state(c, out, &at_s);
    out->separation.vel_heli = rel.vel_heli;
    out->separation.omega_store = rel.omega_store;
    return JT_OK;
}

/* ---- the ejectors' reaction on the 6DoF helicopter ---- */

void jt_drop_reaction_push(void *ctx, double t_heli, jt_vec3 pos_ned, jt_quat q_ned_from_heli,
                           jt_vec3 *force_heli, jt_vec3 *moment_heli)
{
    const jt_drop_reaction *r = ctx;
    double t = t_heli + r->c->delay;
    const jt_traj *s = r->store;
    if (r->c->n_ejectors == 0 || s->n == 0 || t > s->samples[s->n - 1].t) {
        return;
    }
    /* the store where the previous pass flew it, seen from the helicopter flown now; the
       helicopter's flight has its NED origin where it was at the release */
    jt_traj_pose p = jt_traj_pose_at(s, t);
    jt_vec3 ref_ned = jt_vec3_add(pos_ned, jt_vec3_scale(r->heli_vel_ned, r->c->delay));
    jt_mat3 heli_from_ned = jt_mat3_transpose(jt_quat_to_mat3(q_ned_from_heli));
    jt_vec3 cg_heli = jt_mat3_apply(heli_from_ned, jt_vec3_sub(p.pos_ned, ref_ned));
    jt_mat3 heli_from_store = jt_mat3_mul(heli_from_ned, jt_quat_to_mat3(p.q_ned_from_body));
    jt_ejector_loads ej;
    jt_ejector_loads_at(r->c->ejectors, r->c->n_ejectors, cg_heli, heli_from_store, &ej);
    *force_heli = jt_vec3_add(*force_heli, ej.force_heli);
    *moment_heli = jt_vec3_add(*moment_heli, ej.moment_heli);
}

/* ---- the end of the constrained phase ---- */

/* At time t with the store's c.g. at cg_heli and its axes at heli_from_store: are the hooks
 * open and the store free of the rack (every foot at the end of its stroke, or without
 * ejectors its c.g. lug_travel from its carriage position)? */
static bool separated(const jt_drop_case *c, double t, jt_vec3 cg_heli, jt_quat q_heli_from_store)
{
    if (t < c->delay) {
        return false;
    }
    if (c->n_ejectors == 0) {
        return jt_vec3_dist(cg_heli, c->mount_heli) >= c->lug_travel;
    }
    jt_mat3 heli_from_store = jt_quat_to_mat3(q_heli_from_store);
    for (int i = 0; i < c->n_ejectors; i++) {
        const jt_ejector *e = &c->ejectors[i];
        if (jt_ejector_stroke(e, cg_heli, heli_from_store) < e->stroke) {
            return false;
        }
    }
    return true;
}

static bool separated_at(const jt_drop_case *c, const jt_rel_motion *rel, double t)
{
    jt_rel_pose p = jt_rel_pose_at(rel, t);
    return separated(c, t, p.pos_heli, p.q_heli_from_store);
}

bool jt_drop_separated(const jt_drop_case *c, const jt_rel_sample *rel)
{
    return separated(c, rel->t, rel->pos_heli, rel->q_heli_from_store);
}

void jt_drop_find_separation(const jt_drop_case *c, const jt_rel_motion *rel,
                             jt_drop_separation *out)
{
    const double nan = NAN;
    *out = (jt_drop_separation){false, nan, {nan, nan, nan}, {nan, nan, nan}};
    int k = 0;
    while (k < rel->n && !separated(c, rel->samples[k].t, rel->samples[k].pos_heli,
                                    rel->samples[k].q_heli_from_store)) {
        k++;
    }
    if (k == rel->n) {
        return; /* a hang-up */
    }
    /* the first moment it holds, between the samples either side, on the interpolated motion
       the clearance check also flies: to 0.1 microsecond */
    double lo = k > 0 ? rel->samples[k - 1].t : rel->samples[0].t, hi = rel->samples[k].t;
    while (hi - lo > 1e-7) {
        double mid = 0.5 * (lo + hi);
        *(separated_at(c, rel, mid) ? &hi : &lo) = mid;
    }
    jt_rel_pose p = jt_rel_pose_at(rel, hi);
    *out = (jt_drop_separation){true, hi, p.vel_heli, p.omega_store};
}
