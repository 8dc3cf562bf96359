/* The release's physics (docs/flight-mechanics.md, "Store forces and release"): the store's
 * loads on the mount and after it (its polar in the local air, damping, the ejectors' push), the
 * end of the constrained phase t_s in its motion relative to the helicopter, and a hang-up when
 * that end is never reached. */
#include "jettison/atmosphere.h"
#include "jettison/store.h"

#include "trajectory/drop_impl.h"

#include <math.h>

/* The strip correction on top of the polar's loads at the c.g.'s inflow; nothing is added in
 * uniform air (the sums stay the polar's bit for bit). */
static void add_strip_loads(const drop_ctx *x, double t, jt_vec3 v_air_store, jt_vec3 omega_store,
                            double rho, jt_vec3 p_heli, jt_mat3 heli_from_store, jt_vec3 *f,
                            jt_vec3 *m)
{
    const jt_store_strips *s = &x->c->strips;
    if (jt_store_strip_count(s) == 0) {
        return;
    }
    jt_vec3 dwind[2 * JT_STRIP_PROFILE_MAX], fs, ms;
    jt_drop_strip_winds(x, t, p_heli, heli_from_store, dwind);
    if (jt_store_strip_loads(s, jt_vec3_norm(v_air_store), rho, omega_store, dwind, &fs, &ms)) {
        *f = jt_vec3_add(*f, fs);
        *m = jt_vec3_add(*m, ms);
    }
}

/* What holds the store on its mount in a manoeuvre besides its weight: the force of the mount
 * point's centripetal acceleration omega x v_mount (the steady motion's velocity there, turned
 * with the helicopter) and the moment omega_s x I omega_s that keeps it turning at the
 * helicopter's rates, omega_s in its own axes (Euler's equations with no angular
 * acceleration). */
static void on_mount_in_manoeuvre(const drop_ctx *x, double t, const jt_rb_state *s, jt_loads *out)
{
    const jt_drop_case *c = x->c;
    jt_vec3 w = x->heli_omega_ned;
    jt_vec3 v_mount0 = jt_vec3_add(
        x->heli_vel_ned, jt_vec3_cross(w, jt_mat3_apply(x->ned_from_heli, c->mount_heli)));
    double a = jt_vec3_norm(w) * t;
    jt_vec3 v_mount = jt_quat_rotate(jt_quat_from_axis_angle(jt_vec3_normalize(w), a), v_mount0);
    out->force_ned =
        jt_vec3_add(out->force_ned, jt_vec3_scale(jt_vec3_cross(w, v_mount), c->mass.mass));
    jt_vec3 ws = s->omega_body;
    out->moment_body = jt_vec3_cross(ws, jt_mat3_apply(c->mass.inertia_body, ws));
}

jt_status jt_drop_loads(void *ctx, double t_run, const jt_rb_state *s, jt_loads *out,
                        jt_error *err)
{
    const drop_ctx *x = ctx;
    const jt_drop_case *c = x->c;
    double t = t_run + x->t_offset;
    if (t < c->delay) { /* on the mount: with the helicopter */
        double g = jt_gravity_eval(&c->gravity, x->origin_z - s->pos_ned.z);
        out->force_ned = (jt_vec3){0, 0, -c->mass.mass * g};
        if (jt_vec3_norm(x->heli_omega_ned) > 0) {
            on_mount_in_manoeuvre(x, t, s, out);
        }
        return JT_OK;
    }
    jt_vec3 p_heli;
    jt_mat3 heli_from_store;
    jt_vec3 v_air_store = jt_drop_store_air_velocity(x, t, s->pos_ned, s->vel_ned,
                                                     s->q_ned_from_body, &p_heli, &heli_from_store);
    jt_air air;
    jt_status st = jt_atmosphere(x->altitude - s->pos_ned.z, x->dt, &air, err);
    if (st != JT_OK) {
        return st;
    }
    jt_vec3 f, m;
    jt_store_aero_forces(&c->aero, v_air_store, s->omega_body, air.density, &f, &m);
    add_strip_loads(x, t, v_air_store, s->omega_body, air.density, p_heli, heli_from_store, &f,
                    &m);
    jt_ejector_loads ej;
    bool pushing[MAX_EJECTORS];
    for (int i = 0; i < c->n_ejectors; i++) {
        pushing[i] = !(t >= x->stroke_end[i]);
    }
    jt_ejector_loads_held(c->ejectors, c->n_ejectors, p_heli, heli_from_store, pushing, &ej);
    out->force_body = jt_vec3_add(f, ej.force_store);
    out->moment_body = jt_vec3_add(m, ej.moment_store);
    return JT_OK;
}

/* The breaks of a piece of the store's flight from t0 to t1, in its own time: the hooks opening
 * and the ends of the strokes in between, in order. */
static int piece_breaks(const jt_drop_case *c, const drop_ctx *x, double t0, double t1,
                        double *breaks)
{
    int n = 0;
    if (c->delay > t0) {
        breaks[n++] = c->delay - t0;
    }
    for (int i = 0; i < c->n_ejectors; i++) {
        double b = x->stroke_end[i] - t0;
        if (b > 0 && x->stroke_end[i] < t1) {
            int j = n++;
            for (; j > 0 && breaks[j - 1] > b; j--) {
                breaks[j] = breaks[j - 1];
            }
            breaks[j] = b;
        }
    }
    return n;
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
        jt_rigid_body body = {.mass = c->mass,
                              .gravity = c->gravity,
                              .origin_altitude = x->origin_z,
                              .force = jt_drop_loads,
                              .force_ctx = x};
        jt_rb_state s0 = {a->pos_ned, a->vel_ned, a->q_ned_from_body, a->omega_body};
        jt_traj_opts o = c->opts;
        o.duration = o.sample_dt = t_s - a->t;
        o.first_step = o.max_step = 0.0;
        double breaks[1 + MAX_EJECTORS];
        o.breaks = breaks;
        o.n_breaks = piece_breaks(c, x, a->t, t_s, breaks);
        o.n_switches = 0; /* the strokes end where the flight found they did */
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

/* Ejector i's push on the store at the helicopter's time t_heli and stroke s. While the store's
 * last flight says the stroke lasts (t_heli before its end there, in the helicopter's time as
 * its integrator's break is, to the bit), it pushes with the stroke held short of the
 * end: action and reaction end at the same instant, a step the helicopter's integrator lands
 * on, rather than where the stroke measured from this flight's pose runs out, a switch that
 * moves within each step (the passes make the two agree). Without an end (never reached in that
 * flight) the stroke decides. */
static double reaction_push(const jt_drop_reaction *r, int i, double t_heli, double s)
{
    const jt_ejector *e = &r->c->ejectors[i];
    double end = r->stroke_end != NULL ? r->stroke_end[i] : NAN;
    if (isnan(end)) {
        return jt_ejector_push(e, s);
    }
    return t_heli < end - r->c->delay ? jt_ejector_push(e, fmin(s, nextafter(e->stroke, 0))) : 0.0;
}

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
    jt_vec3 origin;
    jt_quat frame;
    jt_drop_heli_6dof_frame(r->c, r->r, &origin, &frame);
    bool straight = jt_vec3_norm(r->r->heli_omega_ned) == 0;
    jt_vec3 ref_ned = jt_vec3_add(origin, straight ? pos_ned : jt_quat_rotate(frame, pos_ned));
    jt_quat q_drop = straight ? q_ned_from_heli : jt_quat_mul(frame, q_ned_from_heli);
    jt_mat3 heli_from_ned = jt_mat3_transpose(jt_quat_to_mat3(q_drop));
    jt_vec3 cg_heli = jt_mat3_apply(heli_from_ned, jt_vec3_sub(p.pos_ned, ref_ned));
    jt_mat3 heli_from_store = jt_mat3_mul(heli_from_ned, jt_quat_to_mat3(p.q_ned_from_body));
    for (int i = 0; i < r->c->n_ejectors; i++) {
        const jt_ejector *e = &r->c->ejectors[i];
        double push = reaction_push(r, i, t_heli, jt_ejector_stroke(e, cg_heli, heli_from_store));
        /* the rack takes -F on the axis's line through the foot's start */
        jt_vec3 f_heli = jt_vec3_scale(e->axis_heli, push);
        *force_heli = jt_vec3_sub(*force_heli, f_heli);
        *moment_heli = jt_vec3_sub(*moment_heli, jt_vec3_cross(e->start_heli, f_heli));
    }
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

