/* One flight state's drop: trim, the helicopter's motion, the store's initial state on the
 * mount and its 6DoF flight under the loads of release.c (include/jettison/drop.h).
 *
 * The local air at the store is the still air plus the rotor's downwash plus the fuselage's
 * gust, both computed in helicopter axes from the store's position relative to the helicopter,
 * which keeps its trimmed steady motion. Until the release delay has passed the loads cancel
 * gravity: the store then moves exactly with the (unaccelerated) helicopter, and the whole
 * history is one pure function of time and state, as the integrator needs. */
#include "jettison/drop.h"
#include "jettison/atmosphere.h"

#include "trajectory/drop_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void jt_drop_result_free_helicopter(jt_drop_result *r)
{
    if (r->heli_6dof) {
        jt_heli_motion_free(&r->heli);
        r->heli_6dof = false;
    }
}

void jt_drop_result_free(jt_drop_result *r)
{
    if (r != NULL) {
        jt_traj_free(&r->store);
        jt_drop_result_free_helicopter(r);
    }
}

/* ---- flying ---- */

/* The helicopter's steady motion: heading psi from the trim, flight path along x_ned, turning
 * at the trim's rates in a manoeuvre. */
static void heli_motion(const jt_trim *tr, const jt_trim_query *q, drop_ctx *x)
{
    x->ned_from_heli = jt_quat_to_mat3(jt_quat_from_euler321(tr->psi, tr->x.theta, tr->x.phi));
    x->heli_vel_ned = (jt_vec3){q->V, 0, q->R};
    x->heli_omega_ned = jt_mat3_apply(x->ned_from_heli, tr->omega_heli);
}

/* The store on its mount at the release command: its c.g. moves with the helicopter's point
 * there (v + omega x r) and turns at the helicopter's rates (in its own axes). */
static jt_rb_state store_on_mount(const jt_drop_case *c, const drop_ctx *x, const jt_trim *tr)
{
    jt_mat3 ned_from_store = jt_mat3_mul(x->ned_from_heli, c->heli_from_mount);
    jt_vec3 r_ned = jt_mat3_apply(x->ned_from_heli, c->mount_heli);
    jt_rb_state s0 = {.pos_ned = r_ned,
                      .vel_ned = x->heli_vel_ned,
                      .q_ned_from_body = jt_quat_from_mat3(ned_from_store),
                      .omega_body = {0, 0, 0}};
    if (jt_vec3_norm(x->heli_omega_ned) > 0) {
        s0.vel_ned = jt_vec3_add(s0.vel_ned, jt_vec3_cross(x->heli_omega_ned, r_ned));
        s0.omega_body = jt_mat3_apply(jt_mat3_transpose(c->heli_from_mount), tr->omega_heli);
    }
    return s0;
}

/* The store leaves the helicopter at the end of the delay: fly the lighter helicopter from
 * there (its own time starts at the release) for `duration`, pushed by the ejectors' reaction
 * when `store` (a flight of the store, whose strokes ended at x's stroke_end) is given: the
 * reaction steps down there, so the integrator ends a step on each. */
static jt_status fly_helicopter(const jt_drop_case *c, const jt_trim_query *state,
                                const drop_ctx *x, const jt_traj *store, double duration,
                                jt_drop_result *out, jt_error *err)
{
    jt_traj_opts o = c->opts;
    o.duration = duration;
    double ends[MAX_EJECTORS];
    o.n_breaks = 0;
    for (int i = 0; store != NULL && i < c->n_ejectors; i++) {
        double t = x->stroke_end[i] - c->delay; /* the helicopter's time */
        int j = t > 0 ? o.n_breaks++ : -1;
        for (; j > 0 && ends[j - 1] > t; j--) {
            ends[j] = ends[j - 1];
        }
        if (j >= 0) {
            ends[j] = t;
        }
    }
    o.breaks = ends;
    jt_drop_reaction reaction = {c, store, out, x->stroke_end};
    jt_heli_push push = {jt_drop_reaction_push, &reaction};
    jt_heli_motion m;
    jt_status st = jt_heli_fly(&c->heli.heli, &out->trim, state, c->released_store,
                               store != NULL ? &push : NULL, &o, &m, err);
    if (st == JT_OK) {
        jt_drop_result_free_helicopter(out);
        out->heli = m;
        out->heli_6dof = true;
    }
    return st;
}

/* Ends the flight once the store, separated, has left the danger volume: tested at the sample
 * before the last, whose relative motion is then final (jt_drop_relative_at), so the clearance
 * check finds it left at the same sample. A store still on its rack never ends the flight, even
 * outside the volume (a mount far off the helicopter): it is a hang-up flown to the end. */
typedef struct horizon_ctx {
    const jt_drop_case *c;
    jt_drop_result *r;
    const jt_danger_volume *v; /* NULL: the flight does not end there */
    const drop_ctx *x;         /* the store's lowest-point candidates */
    bool separated;            /* at some sample so far, so t_s is at or before this one */
    bool left;
} horizon_ctx;

/* The store's lowest point (largest z_ned) at sample s, over x's points (its c.g. without). */
static jt_vec3 lowest_point(const drop_ctx *x, const jt_traj_sample *s)
{
    jt_vec3 low = s->pos_ned;
    for (int i = 0; i < x->n_points; i++) {
        jt_vec3 p = jt_vec3_add(s->pos_ned, jt_quat_rotate(s->q_ned_from_body, x->points[i]));
        low = i == 0 || p.z > low.z ? p : low;
    }
    return low;
}

/* Ends the flight at the first sample whose lowest point is at or below the ground, where the
 * landing is interpolated from the sample before. */
static bool landed(horizon_ctx *h, const jt_traj *so_far)
{
    jt_drop_result *r = h->r;
    int n = so_far->n;
    if (!r->ground || n < 1) {
        return false;
    }
    jt_vec3 b = lowest_point(h->x, &so_far->samples[n - 1]);
    if (!(b.z >= r->ground_z_ned)) {
        return false;
    }
    jt_vec3 a = n > 1 ? lowest_point(h->x, &so_far->samples[n - 2]) : b;
    double ta = so_far->samples[n > 1 ? n - 2 : 0].t, tb = so_far->samples[n - 1].t;
    double u = b.z > a.z ? (r->ground_z_ned - a.z) / (b.z - a.z) : 1.0;
    u = fmin(1.0, fmax(0.0, u));
    r->landed = true;
    r->t_ground = ta + u * (tb - ta);
    r->ground_pos_ned = jt_vec3_add(a, jt_vec3_scale(jt_vec3_sub(b, a), u));
    r->ground_pos_ned.z = r->ground_z_ned;
    return true;
}

static bool left_danger(void *ctx, const jt_traj *so_far)
{
    horizon_ctx *h = ctx;
    int n = so_far->n;
    if (landed(h, so_far)) {
        return true;
    }
    if (n < 2 || h->v == NULL) {
        return false;
    }
    jt_rel_sample rel = jt_drop_relative_at(h->c, h->r, so_far->samples, n, n - 2);
    h->separated = h->separated || jt_drop_separated(h->c, &rel);
    h->left = h->separated && jt_danger_volume_left(h->v, &rel);
    return h->left;
}

/* Switch i of the store's flight: ejector i's stroke less its length once the hooks are open
 * (before, -1: the store is held on its mount). */
static double stroke_switch(void *ctx, int i, double t_run, const jt_rb_state *s)
{
    const drop_ctx *x = ctx;
    const jt_drop_case *c = x->c;
    double t = t_run + x->t_offset;
    if (t < c->delay) {
        return -1.0;
    }
    jt_vec3 heli_pos_ned;
    jt_quat heli_q;
    jt_drop_heli_pose(c, x->r, t, &heli_pos_ned, &heli_q);
    jt_mat3 heli_from_ned = jt_mat3_transpose(jt_quat_to_mat3(heli_q));
    jt_vec3 cg_heli = jt_mat3_apply(heli_from_ned, jt_vec3_sub(s->pos_ned, heli_pos_ned));
    jt_mat3 heli_from_store = jt_mat3_mul(heli_from_ned, jt_quat_to_mat3(s->q_ned_from_body));
    const jt_ejector *e = &c->ejectors[i];
    return jt_ejector_stroke(e, cg_heli, heli_from_store) - e->stroke;
}

static void stroke_ended(void *ctx, int i, double t_run)
{
    drop_ctx *x = ctx;
    x->stroke_end[i] = t_run + x->t_offset;
}

/* The store from its mount for `duration`: t_s and whether it left come from its motion relative
 * to the helicopter. Each ejector pushes until its integrator's switch finds its stroke at its
 * end, which ends a step (x's stroke_end, where the reaction on the helicopter ends too). */
static jt_status fly_store(const jt_drop_case *c, drop_ctx *x, const jt_danger_volume *horizon,
                           double duration, jt_drop_result *out, jt_error *err)
{
    jt_rigid_body body = {.mass = c->mass,
                          .gravity = c->gravity,
                          .origin_altitude = x->origin_z,
                          .force = jt_drop_loads,
                          .force_ctx = x};
    jt_rb_state s0 = store_on_mount(c, x, &out->trim);
    jt_traj_opts o = c->opts;
    o.duration = duration;
    o.breaks = &c->delay; /* the hooks open: the rack's hold ends, the ejectors push */
    o.n_breaks = 1;
    o.n_switches = c->n_ejectors;
    o.switch_value = stroke_switch;
    o.on_switch = stroke_ended;
    o.switch_ctx = x;
    for (int i = 0; i < MAX_EJECTORS; i++) {
        x->stroke_end[i] = NAN;
    }
    horizon_ctx h = {c, out, horizon, x, false, false};
    out->landed = false;
    out->t_ground = NAN;
    out->ground_pos_ned = (jt_vec3){NAN, NAN, NAN};
    if (horizon != NULL || out->ground) {
        o.stop = left_danger;
        o.stop_ctx = &h;
    }
    jt_traj_free(&out->store);
    jt_status st = jt_traj_run(&body, &s0, &o, &out->store, err);
    out->left = h.left;
    jt_rel_motion rel = {0};
    st = st == JT_OK ? jt_drop_relative_motion(c, out, &rel, err) : st;
    if (st == JT_OK) {
        jt_drop_find_separation(c, &rel, &out->separation);
    }
    jt_rel_motion_free(&rel);
    return st == JT_OK && out->separation.reached ? jt_drop_refine_separation(c, x, out, err) : st;
}

/* The largest change of the store's position (m) or attitude (rad) between two flights of it,
 * over the samples both have. */
static double flight_change(const jt_traj *a, const jt_traj *b)
{
    double worst = 0.0;
    for (int i = 0; i < a->n && i < b->n; i++) {
        const jt_traj_sample *p = &a->samples[i], *q = &b->samples[i];
        jt_quat e = jt_quat_mul(jt_quat_conj(p->q_ned_from_body), q->q_ned_from_body);
        double angle = 2 * atan2(sqrt(e.x * e.x + e.y * e.y + e.z * e.z), fabs(e.w));
        worst = fmax(worst, fmax(jt_vec3_dist(p->pos_ned, q->pos_ned), angle));
    }
    return worst;
}

/* Flies the store and the helicopter in turn over the first `window` s after the release until
 * the store's flight changes by less than JT_DROP_COUPLING_TOL; *prev holds the store's flight
 * the passes start from and, after them, the last. */
static jt_status couple_passes(const jt_drop_case *c, const jt_trim_query *state, drop_ctx *x,
                               double window, jt_traj *prev, jt_drop_result *out, jt_error *err)
{
    double change = INFINITY;
    jt_status st = JT_OK;
    int pass = 0;
    for (; st == JT_OK && pass < JT_DROP_COUPLING_PASSES && !(change < JT_DROP_COUPLING_TOL);
         pass++) {
        st = fly_helicopter(c, state, x, prev, window, out, err);
        st = st == JT_OK ? fly_store(c, x, NULL, c->delay + window, out, err) : st;
        change = st == JT_OK ? flight_change(prev, &out->store) : change;
        jt_traj_free(prev);
        *prev = out->store;
        out->store = (jt_traj){0};
    }
    if (st == JT_OK && !(change < JT_DROP_COUPLING_TOL)) {
        st = jt_fail(err, JT_ERR_NUMERIC, c->path, 0, "store.release.ejectors",
                     "the store and the 6DoF helicopter pushed apart by the ejectors still "
                     "differ by %.3g (m or rad) between flights after %d passes: expected "
                     "below %g",
                     change, pass, JT_DROP_COUPLING_TOL);
    }
    return st;
}

/* The ejectors push the store and the 6DoF helicopter apart (docs/flight-mechanics.md, "The
 * ejectors' reaction"). The store is flown first against the trimmed helicopter for its t_s;
 * then the two in turn over the stroke (a window to t_s and a margin: a rack that recoils ends
 * the stroke sooner), the helicopter pushed by the reaction of the store's previous flight,
 * until they agree; then the helicopter once over the whole flight and the store against it.
 * A stroke that outlasts the window (or never ends) is coupled over the whole flight, which
 * lasts `full` s from the release. `flown`: out holds that first flight already. */
static jt_status fly_coupled(const jt_drop_case *c, const jt_trim_query *state, drop_ctx *x,
                             const jt_danger_volume *horizon, double full, bool flown,
                             jt_drop_result *out, jt_error *err)
{
    double margin = fmax(0.05, 5 * c->opts.sample_dt);
    jt_status st = flown ? JT_OK : fly_store(c, x, horizon, c->opts.duration, out, err);
    double window = full;
    if (st == JT_OK && out->separation.reached) {
        window = fmin(full, out->separation.t - c->delay + margin);
    }
    jt_traj prev = out->store;
    out->store = (jt_traj){0};
    st = st == JT_OK ? couple_passes(c, state, x, window, &prev, out, err) : st;
    if (st == JT_OK && window < full &&
        !(out->separation.reached && out->separation.t <= c->delay + window - margin / 2)) {
        window = full;
        st = couple_passes(c, state, x, window, &prev, out, err);
    }
    st = st == JT_OK ? fly_helicopter(c, state, x, &prev, full, out, err) : st;
    jt_traj_free(&prev);
    return st == JT_OK ? fly_store(c, x, horizon, c->delay + full, out, err) : st;
}

/* The store and a 6DoF helicopter for `span` s from the release; `flown` as fly_coupled's. */
static jt_status fly_6dof(const jt_drop_case *c, const jt_trim_query *state, drop_ctx *x,
                          const jt_danger_volume *horizon, double span, bool flown,
                          jt_drop_result *out, jt_error *err)
{
    if (c->n_ejectors > 0) {
        return fly_coupled(c, state, x, horizon, span, flown, out, err);
    }
    jt_status st = fly_helicopter(c, state, x, NULL, span, out, err);
    return st == JT_OK ? fly_store(c, x, horizon, c->delay + span, out, err) : st;
}

/* How far to fly the 6DoF helicopter first: twice as long as the store takes to leave the
 * danger volume beside the trimmed helicopter (and a tenth of a second), or JT_DROP_HELI_SPAN
 * when it does not leave that way. That flight stays in out (*flown) for the ejectors' coupled
 * passes, which start from it. */
static double first_span(const jt_drop_case *c, drop_ctx *x, const jt_danger_volume *horizon,
                         bool *flown, jt_drop_result *out, jt_error *err)
{
    jt_status st = fly_store(c, x, horizon, c->opts.duration, out, err);
    double t_left = out->store.n > 0 ? out->store.samples[out->store.n - 1].t - c->delay : 0;
    bool left = st == JT_OK && out->left;
    *flown = st == JT_OK;
    out->left = false;
    return left ? 2 * t_left + 0.1 : JT_DROP_HELI_SPAN;
}

/* The 6DoF helicopter is flown as far as the store's flight needs it: a flight that ends when
 * the store has left the danger volume (about a second) needs the helicopter for that long,
 * not for the whole duration (10 s by default), so both are flown over a first span (twice the
 * time the store takes to leave beside the trimmed helicopter), and again over twice that while
 * the store has not left, up to the duration. The store's flight over the span it needs is the
 * same whatever span was flown beyond it. */
static jt_status fly_with_helicopter(const jt_drop_case *c, const jt_trim_query *state, drop_ctx *x,
                                     const jt_danger_volume *horizon, jt_drop_result *out,
                                     jt_error *err)
{
    double full = c->opts.duration - c->delay;
    bool flown = false;
    double span = horizon != NULL ? fmin(full, first_span(c, x, horizon, &flown, out, err)) : full;
    for (;;) {
        jt_status st = fly_6dof(c, state, x, horizon, span, flown, out, err);
        flown = false;
        if (st != JT_OK || out->left || out->landed || span >= full) {
            return st;
        }
        span = fmin(full, 2 * span);
    }
}

/* The store's mesh vertices from its c.g. (store axes), what lowest_point takes. */
static jt_vec3 *points_from_cg(const jt_drop_case *c, const jt_vec3 *points, int n)
{
    jt_vec3 *out = n > 0 && points != NULL ? malloc((size_t)n * sizeof *out) : NULL;
    for (int i = 0; out != NULL && i < n; i++) {
        out[i] = jt_vec3_sub(points[i], c->mass.cg_body);
    }
    return out;
}

/* pull-up-arc when the path of a pull-up or push-over turns by more than the limit over the
 * flight (its rate about the horizontal normal to the path, the ground frame's y). */
static unsigned arc_validity(const jt_drop_result *r, double t_end)
{
    bool beyond = fabs(r->heli_omega_ned.y) * t_end > JT_PULL_UP_ARC_LIMIT;
    return beyond ? 1u << (unsigned)JT_VALIDITY_PULL_UP_ARC : 0u;
}

/* fuselage-field:inside when the store's c.g. or a strip station was inside the panelled
 * fuselage at a sample (judged on the samples: a trial step the integrator rejected is not the
 * flight). */
static unsigned field_validity(const drop_ctx *x, const jt_drop_result *r)
{
    for (int k = 0; x->c->field != NULL && k < r->store.n; k++) {
        if (!jt_drop_field_defined(x, &r->store.samples[k])) {
            return 1u << (unsigned)JT_VALIDITY_FIELD_INSIDE;
        }
    }
    return 0u;
}

jt_status jt_drop_run_until(const jt_drop_case *c, const jt_trim_query *state,
                            const jt_danger_volume *horizon, jt_drop_result *out, jt_error *err)
{
    return jt_drop_run_ground(c, state, horizon, NULL, 0, out, err);
}

static jt_status run_flight(const jt_drop_case *c, const jt_trim_query *state,
                            const jt_trim *trim, const jt_danger_volume *horizon,
                            const jt_vec3 *points, int n, jt_drop_result *out, jt_error *err);

jt_status jt_drop_run_ground(const jt_drop_case *c, const jt_trim_query *state,
                             const jt_danger_volume *horizon, const jt_vec3 *points, int n,
                             jt_drop_result *out, jt_error *err)
{
    return jt_drop_run_trimmed(c, state, NULL, horizon, points, n, out, err);
}

jt_status jt_drop_run_trimmed(const jt_drop_case *c, const jt_trim_query *state,
                              const jt_trim *trim, const jt_danger_volume *horizon,
                              const jt_vec3 *points, int n, jt_drop_result *out, jt_error *err)
{
    memset(out, 0, sizeof *out);
    jt_vec3 *from_cg = state->ground ? points_from_cg(c, points, n) : NULL;
    if (state->ground && n > 0 && points != NULL && from_cg == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, c->path, 0, "store", "out of memory");
    }
    jt_status st =
        run_flight(c, state, trim, horizon, from_cg, from_cg != NULL ? n : 0, out, err);
    free(from_cg);
    return st;
}

static jt_status run_flight(const jt_drop_case *c, const jt_trim_query *state,
                            const jt_trim *trim, const jt_danger_volume *horizon,
                            const jt_vec3 *points, int n, jt_drop_result *out, jt_error *err)
{
    out->state = *state;
    out->ground = state->ground;
    out->ground_z_ned = state->ground ? state->height : NAN;
    out->t_ground = NAN;
    out->ground_pos_ned = (jt_vec3){NAN, NAN, NAN};
    jt_trim_opts to = jt_trim_opts_default();
    jt_status st = JT_OK;
    if (trim != NULL) {
        out->trim = *trim;
    } else {
        st = jt_heli_case_trim(&c->heli, state, &to, &out->trim, err);
    }
    if (st != JT_OK) {
        return st;
    }
    drop_ctx x = {.c = c,
                  .r = out,
                  .altitude = state->altitude,
                  .dt = state->dt,
                  .points = points,
                  .n_points = n};
    heli_motion(&out->trim, state, &x);
    out->heli_q_ned_from_heli = jt_quat_from_mat3(x.ned_from_heli);
    out->heli_vel_ned = x.heli_vel_ned;
    out->heli_omega_ned = x.heli_omega_ned;
    /* a delay at or beyond the duration: the hooks never open, the store stays on the trimmed
       helicopter, a hang-up, as with the trimmed helicopter */
    bool fly_heli = c->heli_6dof && c->opts.duration - c->delay > 0;
    jt_drop_airflow_setup(c, &out->trim, &x);
    x.origin_z = jt_geometric_altitude(state->altitude);
    st = fly_heli ? fly_with_helicopter(c, state, &x, horizon, out, err)
                  : fly_store(c, &x, horizon, c->opts.duration, out, err);
    if (st == JT_OK && out->store.n > 0) {
        out->trim.validity |= arc_validity(out, out->store.samples[out->store.n - 1].t);
        out->trim.validity |= field_validity(&x, out);
    }
    if (st != JT_OK) {
        jt_drop_result_free(out);
    }
    return st;
}

jt_status jt_drop_run(const jt_drop_case *c, const jt_trim_query *state, jt_drop_result *out,
                      jt_error *err)
{
    return jt_drop_run_until(c, state, NULL, out, err);
}
