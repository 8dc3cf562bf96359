/* Clearance along a trajectory (docs/clearance.md, "Along a trajectory"): the set-up, the
 * separation and the danger volume, the carriage distance, the per-part walks (clear_walk.c),
 * the minimum after separation, the closest pass (clear_pass.c), the collision energies and the
 * verdict.
 *
 * Definitions, chosen to be conservative: the interface (the mount part) is exempt only until
 * t_s, the end of the constrained phase; every other part is checked from t = 0. A part that is
 * within its margin when its check starts must recede: its distance may not drop below its
 * starting value (less distance_tol) until it first reaches its margin. The check ends once the
 * store has left the danger volume (the box of every part grown by the largest margin, moving
 * away from it); a motion that ends before is undetermined, never clear. */
#include "jettison/clearance.h"

#include "clearance/clear_traj_impl.h"
#include "core/util.h"

#include <stdlib.h>
#include <string.h>

static const jt_clear_event no_event = {NAN, INFINITY, {NAN, NAN, NAN}, {NAN, NAN, NAN},
                                        {0, 0, 0}, -1, -1, -1, -1};

const char *jt_clear_verdict_name(jt_clear_verdict v)
{
    static const char *const names[] = {"hang-up", "collision", "margin", "undetermined",
                                        "clear"};
    return (int)v >= 0 && (int)v < 5 ? names[v] : "?";
}

jt_clear_traj_opts jt_clear_traj_opts_default(void)
{
    return (jt_clear_traj_opts){.time_tol = 1e-4, .distance_tol = 1e-3, .mount_part = -1,
                                .series_dt = 0.01, .pass_range = 2.0};
}

static const char *bad_margins(const jt_mesh *a, const jt_clear_traj_opts *o)
{
    if (!(o->margin >= 0) || !isfinite(o->margin)) {
        return "margin: expected a finite distance >= 0 m";
    }
    for (int p = 0; o->part_margin != NULL && p < a->n_parts; p++) {
        if (!isfinite(o->part_margin[p]) && !(o->part_margin[p] < 0)) {
            return "margins: expected finite distances";
        }
    }
    return NULL;
}

static jt_status check_opts(const jt_mesh *a, const jt_rel_motion *m, const jt_clear_traj_opts *o,
                            jt_error *err)
{
    const char *bad = bad_margins(a, o);
    if (bad != NULL) {
    } else if (m == NULL || m->n < 1 || m->samples == NULL) {
        bad = "motion: expected at least one sample";
    } else if (!(o->time_tol > 0) || !isfinite(o->time_tol)) {
        bad = "time_tolerance: expected a time > 0 s";
    } else if (!(o->distance_tol > 0) || !isfinite(o->distance_tol)) {
        bad = "distance_tolerance: expected a distance > 0 m";
    } else if (o->mount_part < -1 || o->mount_part >= a->n_parts) {
        bad = "mount: the part index is not a part of the helicopter's mesh";
    } else if (!(o->t_separation >= 0)) {
        bad = "separation: expected a time >= 0 s (INFINITY: a hang-up)";
    } else if (!(o->series_dt > 0) || !isfinite(o->series_dt)) {
        bad = "series: expected an interval > 0 s";
    } else if (!(o->pass_range >= 0) || !isfinite(o->pass_range)) {
        bad = "pass_range: expected a distance >= 0 m";
    } else if (!(o->history_tol >= 0) || !isfinite(o->history_tol) ||
               !(o->history_rel_tol >= 0 && o->history_rel_tol < 1)) {
        bad = "history: expected a tolerance >= 0 m and a relative one in [0, 1)";
    } else if (!(o->store.mass > 0) || !isfinite(o->store.mass)) {
        bad = "store mass: expected a mass > 0 kg";
    }
    return bad != NULL ? jt_fail(err, JT_ERR_INPUT, "", 0, "clearance", "%s", bad) : JT_OK;
}

static double farthest_vertex(const jt_mesh *b, jt_vec3 cg)
{
    double r2 = 0.0;
    for (int i = 0; i < b->n_vertices; i++) {
        jt_vec3 d = jt_vec3_sub(jt_mesh_vertex(b, i), cg);
        r2 = fmax(r2, jt_vec3_dot(d, d));
    }
    return sqrt(r2) * (1.0 + 1e-12);
}

static double part_margin(const jt_clear_traj_opts *o, int p)
{
    return o->part_margin != NULL && o->part_margin[p] >= 0 ? o->part_margin[p] : o->margin;
}

void jt_clear_danger_volume(const jt_mesh *a, const jt_mesh *b, const jt_clear_traj_opts *o,
                            jt_danger_volume *out)
{
    double grow = 0.0;
    jt_vec3 lo = {INFINITY, INFINITY, INFINITY}, hi = {-INFINITY, -INFINITY, -INFINITY};
    for (int p = 0; p < a->n_parts; p++) {
        const jt_mesh_part *q = jt_mesh_get_part(a, p);
        grow = fmax(grow, part_margin(o, p));
        lo = (jt_vec3){fmin(lo.x, q->bbox_min.x), fmin(lo.y, q->bbox_min.y),
                       fmin(lo.z, q->bbox_min.z)};
        hi = (jt_vec3){fmax(hi.x, q->bbox_max.x), fmax(hi.y, q->bbox_max.y),
                       fmax(hi.z, q->bbox_max.z)};
    }
    jt_vec3 g = {grow, grow, grow};
    *out = (jt_danger_volume){jt_vec3_sub(lo, g), jt_vec3_add(hi, g),
                              farthest_vertex(b, o->store.cg_body)};
}

static jt_status segment_bounds(clear_walker *w, jt_error *err)
{
    int n = w->motion->n;
    w->u_seg = malloc((size_t)(n > 1 ? n - 1 : 1) * sizeof *w->u_seg);
    if (w->u_seg == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %d intervals", n);
    }
    for (int k = 0; k + 1 < n; k++) {
        double v, om;
        jt_rel_segment_bounds(&w->motion->samples[k], &w->motion->samples[k + 1], &v, &om);
        w->u_seg[k] = v + om * w->r_max;
    }
    return JT_OK;
}

/* Per part p, the mask of a query of p alone. */
static jt_status part_masks(clear_walker *w, jt_error *err)
{
    size_t n = (size_t)w->a->n_parts;
    w->masks = malloc(n * n * sizeof *w->masks + 1);
    if (w->masks == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %zu parts", n);
    }
    for (size_t p = 0; p < n; p++) {
        for (size_t q = 0; q < n; q++) {
            w->masks[p * n + q] = p != q;
        }
    }
    return JT_OK;
}

/* When the store has left the danger volume: the first sample that has (the test a flight
 * stops on, jt_drop_run_until, so the same sample). */
static void find_exit(const clear_walker *w, jt_clear_traj_result *r)
{
    const jt_rel_motion *m = w->motion;
    r->t_end = m->samples[m->n - 1].t;
    r->t_clear = NAN;
    for (int k = 0; k < m->n; k++) {
        /* only a separated store can leave: one still on its rack is a hang-up to the end */
        if (m->samples[k].t >= w->t_s && jt_danger_volume_left(&r->danger, &m->samples[k])) {
            r->left = true;
            r->t_clear = r->t_end = m->samples[k].t;
            return;
        }
    }
}

static jt_status init_parts(const clear_walker *w, jt_clear_traj_result *r, jt_error *err)
{
    const jt_clear_traj_opts *o = w->o;
    r->n_parts = w->a->n_parts;
    r->parts = calloc((size_t)(r->n_parts > 0 ? r->n_parts : 1), sizeof *r->parts);
    if (r->parts == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %d parts", r->n_parts);
    }
    double t0 = w->motion->samples[0].t;
    for (int p = 0; p < r->n_parts; p++) {
        jt_clear_part_result *q = &r->parts[p];
        q->interface = p == o->mount_part;
        q->checked = !(o->skip_a != NULL && o->skip_a[p]) && !(q->interface && !isfinite(w->t_s));
        q->margin_distance = part_margin(o, p);
        q->t_start = q->interface ? fmax(w->t_s, t0) : t0;
        q->d_start = q->t_reached = NAN;
        q->contact = q->margin = q->min = q->pass = no_event;
    }
    return JT_OK;
}

/* t = 0: the store on its carriage, against every checked part but the interface. */
static jt_status carriage_distance(clear_walker *w, jt_clear_traj_result *r, jt_error *err)
{
    int n = w->a->n_parts;
    bool *skip = calloc((size_t)(n > 0 ? n : 1), sizeof *skip), any = false;
    if (skip == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory");
    }
    for (int p = 0; p < n; p++) {
        skip[p] = !r->parts[p].checked || r->parts[p].interface;
        any = any || !skip[p];
    }
    double t0 = w->motion->samples[0].t;
    jt_pose pose = jt_clear_motion_pose(w->motion, w->o->store.cg_body, t0);
    jt_clear_opts q = jt_clear_opts_default();
    q.skip_a = skip;
    jt_clear_result res;
    jt_status st = any ? jt_clear_query(w->a, w->b, &pose, &q, &res, err) : JT_OK;
    w->checks += any;
    if (st == JT_OK && any) {
        r->carriage = clear_event_of(&res, t0);
    }
    free(skip);
    return st;
}

/* 3x3 inverse by cofactors (the inertia tensor: symmetric positive definite). */
static jt_mat3 inverse(jt_mat3 m)
{
    double a[3][3];
    memcpy(a, m.m, sizeof a);
    jt_mat3 c;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
            c.m[j][i] = a[i1][j1] * a[i2][j2] - a[i1][j2] * a[i2][j1];
        }
    }
    double det = a[0][0] * c.m[0][0] + a[0][1] * c.m[1][0] + a[0][2] * c.m[2][0];
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            c.m[i][j] /= det;
        }
    }
    return c;
}

/* Both collision energies at the contact (A, the helicopter, taken as infinitely heavy). */
static void contact_energy(const clear_walker *w, jt_clear_traj_result *r)
{
    const jt_mass_props *s = &w->o->store;
    jt_rel_pose p = jt_rel_pose_at(w->motion, r->contact.t);
    jt_mat3 a_from_b = jt_quat_to_mat3(p.q_heli_from_store), b_from_a = jt_mat3_transpose(a_from_b);
    r->contact_vel_rel = p.vel_heli;
    r->contact_omega_rel = p.omega_store;
    double i_max = 0.0;
    for (int i = 0; i < 9; i++) {
        i_max = fmax(i_max, fabs(s->inertia_body.m[i / 3][i % 3]));
    }
    r->energy_seed = 0.5 * s->mass * jt_vec3_dot(p.vel_heli, p.vel_heli) +
                     0.5 * i_max * jt_vec3_dot(p.omega_store, p.omega_store);
    if (!isfinite(r->contact.point_b.x) || jt_vec3_norm(r->contact.normal) == 0.0) {
        r->energy_normal = r->energy_seed; /* no contact geometry (contained): the bound */
        return;
    }
    jt_vec3 n_b = jt_mat3_apply(b_from_a, r->contact.normal);
    jt_vec3 r_b = jt_mat3_apply(b_from_a, jt_vec3_sub(r->contact.point_b, p.pos_heli));
    jt_vec3 v_point = jt_vec3_add(p.vel_heli, jt_mat3_apply(a_from_b,
                                                            jt_vec3_cross(p.omega_store, r_b)));
    r->normal_speed = -jt_vec3_dot(v_point, r->contact.normal);
    jt_vec3 rn = jt_vec3_cross(r_b, n_b);
    double k = 1.0 / s->mass + jt_vec3_dot(rn, jt_mat3_apply(inverse(s->inertia_body), rn));
    double vn = r->normal_speed > 0 ? r->normal_speed : 0.0;
    r->energy_normal = 0.5 * vn * vn / k;
}

/* The first contact over the parts; margin violations after it are not the store's (it hit). */
static void gather_contact(const clear_walker *w, jt_clear_traj_result *r)
{
    int first = -1;
    for (int p = 0; p < r->n_parts; p++) {
        if (r->parts[p].collision && (first < 0 || r->parts[p].contact.t <
                                                       r->parts[first].contact.t)) {
            first = p;
        }
    }
    if (first >= 0) {
        r->collision = true;
        r->recontact = r->parts[first].interface;
        r->contact = r->parts[first].contact;
        contact_energy(w, r);
    }
    for (int p = 0; p < r->n_parts; p++) {
        jt_clear_part_result *q = &r->parts[p];
        if (q->margin_violated && r->collision && q->margin.t > r->contact.t) {
            q->margin_violated = false;
            q->margin = no_event;
        }
        if (q->margin_violated && (!r->margin_violated || q->margin.t < r->margin.t)) {
            r->margin_violated = true;
            r->margin = q->margin;
        }
    }
}

static void verdict(jt_clear_traj_result *r)
{
    r->verdict = !isfinite(r->t_separation) ? JT_CLEAR_HANG_UP
                 : r->collision             ? JT_CLEAR_COLLISION
                 : r->margin_violated       ? JT_CLEAR_MARGIN
                 : !r->left                 ? JT_CLEAR_UNDETERMINED
                                            : JT_CLEAR_CLEAR;
    if (r->collision) {
        r->min = r->pass = r->contact;
        r->passed = true;
        r->min_bound = 0.0;
    }
}

void jt_clear_traj_result_free(jt_clear_traj_result *r)
{
    if (r != NULL) {
        free(r->parts);
        free(r->history_t);
        free(r->history_d);
        free(r->history_part_d);
        r->parts = NULL;
        r->history_t = r->history_d = r->history_part_d = NULL;
        r->n_parts = r->n_history = 0;
    }
}

static jt_status walk(clear_walker *w, jt_clear_traj_result *r, jt_error *err)
{
    clear_part_walk *pw = calloc((size_t)(w->a->n_parts > 0 ? w->a->n_parts : 1), sizeof *pw);
    if (pw == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory");
    }
    jt_status st = carriage_distance(w, r, err);
    st = st == JT_OK ? clear_walk_parts(w, pw, r, err) : st;
    if (st == JT_OK) {
        r->t_end = w->t_end;
        gather_contact(w, r);
    }
    st = st == JT_OK && !r->collision && isfinite(w->t_s) ? clear_refine_minimum(w, pw, r, err)
                                                          : st;
    st = st == JT_OK ? clear_find_passes(w, pw, r, err) : st;
    for (int p = 0; p < w->a->n_parts; p++) {
        free(pw[p].checks);
    }
    free(pw);
    return st;
}

jt_status jt_clear_trajectory(const jt_mesh *a, const jt_mesh *b, const jt_rel_motion *motion,
                              const jt_clear_traj_opts *opts, jt_clear_traj_result *out,
                              jt_error *err)
{
    memset(out, 0, sizeof *out);
    out->contact = out->margin = out->min = out->pass = out->carriage = no_event;
    out->min_bound = NAN;
    if (a == NULL || b == NULL || opts == NULL) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "", "expected two meshes and options");
    }
    jt_status st = check_opts(a, motion, opts, err);
    if (st != JT_OK) {
        return st;
    }
    out->t_separation = isfinite(opts->t_separation) ? opts->t_separation : INFINITY;
    clear_walker w = {.a = a, .b = b, .motion = motion, .o = opts,
                      .r_max = farthest_vertex(b, opts->store.cg_body),
                      .t_s = out->t_separation};
    jt_clear_danger_volume(a, b, opts, &out->danger);
    find_exit(&w, out);
    w.t_end = out->t_end;
    st = segment_bounds(&w, err);
    st = st == JT_OK ? part_masks(&w, err) : st;
    st = st == JT_OK ? init_parts(&w, out, err) : st;
    st = st == JT_OK ? walk(&w, out, err) : st;
    if (st == JT_OK) {
        verdict(out);
    }
    out->checks = w.checks;
    free(w.masks);
    free(w.u_seg);
    if (st != JT_OK) {
        jt_clear_traj_result_free(out);
    }
    return st;
}
