/* The store relative to the helicopter, what the clearance check flies the meshes through
 * (jt_drop_relative_motion), and the moments of the release it defines: the end of the
 * constrained phase (jt_drop_separation) and, for jt_drop_run_until, the store's leaving the
 * danger volume (docs/clearance.md). */
#include "trajectory/drop_impl.h"

#include "core/util.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct heli_state {
    jt_vec3 pos_ned, vel_ned; /* the reference point */
    jt_quat q_ned_from_heli;
    jt_vec3 omega_heli; /* rad/s, helicopter axes */
    bool steady;        /* unaccelerated: the trimmed motion */
} heli_state;

static heli_state heli_state_at(const jt_drop_case *c, const jt_drop_result *r, double t)
{
    /* a manoeuvre's frame turns: its relative accelerations are differenced as a flight's */
    bool straight = jt_vec3_norm(r->heli_omega_ned) == 0;
    heli_state h = {.omega_heli = r->trim.omega_heli, .steady = straight};
    jt_quat q;
    jt_drop_heli_steady(r, t, &h.pos_ned, &q, &h.vel_ned);
    jt_drop_heli_pose(c, r, t, &h.pos_ned, &h.q_ned_from_heli);
    if (r->heli_6dof && t > c->delay) {
        jt_traj_pose p = jt_heli_motion_pose(&r->heli, t - c->delay);
        jt_vec3 o;
        jt_quat frame;
        jt_drop_heli_6dof_frame(c, r, &o, &frame);
        h.vel_ned = straight ? p.vel_ned : jt_quat_rotate(frame, p.vel_ned);
        h.omega_heli = p.omega_body;
        h.steady = false;
    }
    return h;
}

static jt_rel_sample relative_sample(const jt_traj_sample *s, const heli_state *h)
{
    jt_mat3 heli_from_ned = jt_mat3_transpose(jt_quat_to_mat3(h->q_ned_from_heli));
    jt_rel_sample o = {.t = s->t};
    o.pos_heli = jt_mat3_apply(heli_from_ned, jt_vec3_sub(s->pos_ned, h->pos_ned));
    o.vel_heli = jt_vec3_sub(jt_mat3_apply(heli_from_ned, jt_vec3_sub(s->vel_ned, h->vel_ned)),
                             jt_vec3_cross(h->omega_heli, o.pos_heli));
    o.q_heli_from_store = jt_quat_mul(jt_quat_conj(h->q_ned_from_heli), s->q_ned_from_body);
    jt_mat3 store_from_heli = jt_mat3_transpose(jt_quat_to_mat3(o.q_heli_from_store));
    o.omega_store = jt_vec3_sub(s->omega_body, jt_mat3_apply(store_from_heli, h->omega_heli));
    o.acc_heli = jt_mat3_apply(heli_from_ned, s->acc_ned); /* exact for the steady helicopter */
    o.omega_dot_store = s->omega_dot_body;
    return o;
}

jt_rel_sample jt_drop_relative_state(const jt_drop_case *c, const jt_drop_result *r,
                                     const jt_traj_sample *s)
{
    heli_state h = heli_state_at(c, r, s->t);
    return relative_sample(s, &h);
}

/* Sample k of the relative motion. A flying helicopter's frame accelerates and turns: then
 * the relative rates' derivatives are the differences of the neighbouring samples (the
 * interpolant stays C1 through the samples), one-sided at the ends. */
jt_rel_sample jt_drop_relative_at(const jt_drop_case *c, const jt_drop_result *r,
                                  const jt_traj_sample *s, int n, int k)
{
    heli_state h = heli_state_at(c, r, s[k].t);
    jt_rel_sample o = relative_sample(&s[k], &h);
    if (h.steady || n < 2) {
        return o;
    }
    int a = k > 0 ? k - 1 : k, b = k < n - 1 ? k + 1 : k;
    heli_state ha = heli_state_at(c, r, s[a].t), hb = heli_state_at(c, r, s[b].t);
    jt_rel_sample oa = relative_sample(&s[a], &ha), ob = relative_sample(&s[b], &hb);
    double dt = ob.t - oa.t;
    o.acc_heli = jt_vec3_scale(jt_vec3_sub(ob.vel_heli, oa.vel_heli), 1.0 / dt);
    o.omega_dot_store = jt_vec3_scale(jt_vec3_sub(ob.omega_store, oa.omega_store), 1.0 / dt);
    return o;
}

jt_status jt_drop_relative_motion(const jt_drop_case *c, const jt_drop_result *r,
                                  jt_rel_motion *out, jt_error *err)
{
    memset(out, 0, sizeof *out);
    int n = r->store.n;
    out->samples = calloc((size_t)(n > 0 ? n : 1), sizeof *out->samples);
    if (out->samples == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, c->path, 0, "", "no memory for %d samples", n);
    }
    for (int k = 0; k < n; k++) {
        out->samples[k] = jt_drop_relative_at(c, r, r->store.samples, n, k);
    }
    out->n = n;
    return JT_OK;
}
