/* Clearance along a trajectory: conservative advancement over the interpolated motion.
 *
 * Design. Between two checks at t and t + dt no point of B moves, relative to A, farther than
 * U dt, with U = v_max + omega_max r_max bounded over the sample interval from the interpolant's
 * Bezier form (jt_traj_segment_bounds) and r_max the farthest vertex of B from its c.g. So if
 * the exact distance at t is d, the distance stays above a level L for dt = (d - L) / U. The
 * levels that matter are 0 (contact), the margin until it is first crossed, and the smallest
 * distance so far less distance_tol (so the reported minimum is within distance_tol of the true
 * one). The step is the one that keeps the highest of these below d; far from A the steps are
 * long and the check costs a few queries, and no contact between checks can be missed.
 * Approaching a level the steps shrink geometrically; below time_tol they are taken as time_tol,
 * which is the resolution promised for the first contact and margin times (a touch shorter than
 * time_tol, deeper than U time_tol, cannot hide in such a step). Each query starts from the
 * previous closest pair (coherence). */
#include "jettison/clearance.h"

#include "clearance/mesh_internal.h"
#include "core/util.h"

#include <stdlib.h>
#include <string.h>

/* m: closest points this far apart give their direction to ~1e-10 rad (float-rounded meshes
 * place vertices to ~1e-7 m; the pair's points are exact to ~1e-16 m) */
#define TOUCH_RESOLVED 1e-6

typedef struct walker {
    const jt_mesh *a, *b;
    const jt_traj *motion;
    const jt_clear_traj_opts *o;
    double r_max;      /* m: B's farthest vertex from its c.g. */
    double *u_seg;     /* m/s: per sample interval, the speed bound of any point of B */
    bool *skip;        /* per part of A: the opts' exemptions, and the mount while exempt */
    double t_mount_clear; /* s: when the store is first exempt_distance from the mount */
    int seed_a, seed_b;
    double tol_abs, tol_rel; /* the queries' tolerance: 0 for the walk, the history's for it */
    long checks;
} walker;

jt_clear_traj_opts jt_clear_traj_opts_default(void)
{
    return (jt_clear_traj_opts){.time_tol = 1e-4, .distance_tol = 1e-3, .mount_part = -1};
}

jt_pose jt_clear_motion_pose(const jt_traj *motion, jt_vec3 cg_b, double t)
{
    jt_traj_pose p = jt_traj_pose_at(motion, t);
    jt_pose out = jt_pose_make(p.pos_ned, p.q_ned_from_body);
    out.pos = jt_vec3_sub(out.pos, jt_mat3_apply(out.rot, cg_b));
    return out;
}

static jt_status check_opts(const jt_mesh *a, const jt_traj *m, const jt_clear_traj_opts *o,
                            jt_error *err)
{
    const char *bad = NULL;
    if (m == NULL || m->n < 1 || m->samples == NULL) {
        bad = "motion: expected at least one sample";
    } else if (!(o->margin >= 0) || !isfinite(o->margin)) {
        bad = "margin: expected a finite distance >= 0 m";
    } else if (!(o->time_tol > 0) || !isfinite(o->time_tol)) {
        bad = "time_tolerance: expected a time > 0 s";
    } else if (!(o->distance_tol > 0) || !isfinite(o->distance_tol)) {
        bad = "distance_tolerance: expected a distance > 0 m";
    } else if (o->mount_part < -1 || o->mount_part >= a->n_parts) {
        bad = "mount: the part index is not a part of the helicopter's mesh";
    } else if (!(o->mount_exempt_time >= 0) || !(o->mount_exempt_distance >= 0)) {
        bad = "mount: expected an exemption time and distance >= 0";
    } else if (!(o->history_dt >= 0) || !isfinite(o->history_dt)) {
        bad = "history: expected an interval >= 0 s";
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

static jt_clear_event event_of(const jt_clear_result *r, double t)
{
    return (jt_clear_event){t, r->distance, r->point_a, r->point_b, r->normal,
                            r->part_a, r->part_b, r->tri_a, r->tri_b};
}

/* One exact distance query at t, against A less the exempt parts. */
static jt_status query_at(walker *w, double t, const bool *skip, jt_clear_result *res,
                          jt_error *err)
{
    jt_pose pose = jt_clear_motion_pose(w->motion, w->o->store.cg_body, t);
    jt_clear_opts q = jt_clear_opts_default();
    q.skip_a = skip;
    q.seed_tri_a = w->seed_a;
    q.seed_tri_b = w->seed_b;
    q.tolerance = w->tol_abs;
    q.rel_tolerance = w->tol_rel;
    w->checks++;
    jt_status st = jt_clear_query(w->a, w->b, &pose, &q, res, err);
    if (st == JT_OK && res->tri_a >= 0) {
        w->seed_a = res->tri_a;
        w->seed_b = res->tri_b;
    }
    return st;
}

/* Is the mount checked at t? From the exemption time, once the store has been exempt_distance
 * from it (t_mount_clear, found before the walk). */
static void update_mount(walker *w, double t)
{
    int m = w->o->mount_part;
    if (m >= 0 && !(w->o->skip_a != NULL && w->o->skip_a[m])) {
        w->skip[m] = !(t >= w->t_mount_clear && t >= w->o->mount_exempt_time);
    }
}

/* A check at t: the mount's status, then the distance query. */
static jt_status check_at(walker *w, double t, jt_clear_result *q, jt_error *err)
{
    update_mount(w, t);
    return query_at(w, t, w->skip, q, err);
}

/* The sample interval holding t: k with s[k].t <= t < s[k + 1].t (the last one at the end). */
static int segment_of(const walker *w, double t)
{
    const jt_traj_sample *s = w->motion->samples;
    int lo = 0, hi = w->motion->n - 1; /* s[lo].t <= t < s[hi].t */
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (s[mid].t <= t) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return lo;
}

/* The speed bound of any point of B over [t0, t1]: the largest of the intervals it spans. */
static double speed_bound(const walker *w, double t0, double t1)
{
    if (w->motion->n < 2) {
        return 0.0;
    }
    double u = 0.0;
    for (int k = segment_of(w, t0); k < w->motion->n - 1; k++) {
        u = fmax(u, w->u_seg[k]);
        if (w->motion->samples[k + 1].t >= t1) {
            break;
        }
    }
    return u;
}

static jt_status segment_bounds(walker *w, jt_error *err)
{
    int n = w->motion->n;
    w->u_seg = malloc((size_t)(n > 1 ? n - 1 : 1) * sizeof *w->u_seg);
    if (w->u_seg == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %d intervals", n);
    }
    for (int k = 0; k + 1 < n; k++) {
        double v, om;
        jt_traj_segment_bounds(&w->motion->samples[k], &w->motion->samples[k + 1], &v, &om);
        w->u_seg[k] = v + om * w->r_max;
    }
    return JT_OK;
}

/* The earliest time after t at which a gap (m) can have closed: gap / U with U bounding the
 * speed over every sample interval the step spans; at least time_tol, at most the end. */
static double next_time_to(const walker *w, double t, double gap)
{
    const jt_traj_sample *s = w->motion->samples;
    int n = w->motion->n, k = segment_of(w, t);
    double t_end = s[n - 1].t, u = n > 1 ? w->u_seg[k] : 0.0, t_next = t_end;
    for (; n > 1; k++) { /* widen the step interval by interval while the bound allows */
        t_next = u > 0 ? t + fmax(gap / u, w->o->time_tol) : t_end;
        if (k + 1 >= n - 1 || t_next <= s[k + 1].t) {
            break;
        }
        u = fmax(u, w->u_seg[k + 1]);
    }
    return fmin(t_next, t_end);
}

/* The next check from t at distance d: the higher of 0 (contact) and the margin (until it is
 * crossed) cannot be reached before; nor is the mount's inclusion stepped over. */
static double next_time(const walker *w, const jt_clear_traj_result *r, double t, double d)
{
    double level = 0.0;
    if (w->o->margin > 0 && !r->margin_violated && w->o->margin < d) {
        level = w->o->margin;
    }
    double t_next = next_time_to(w, t, d - level);
    double t_mount = fmax(w->t_mount_clear, w->o->mount_exempt_time);
    if (w->o->mount_part >= 0 && t < t_mount) {
        t_next = fmin(t_next, t_mount);
    }
    return t_next;
}

/* The distance to the mount alone at t. */
static jt_status mount_distance(walker *w, double t, double *d, jt_error *err)
{
    bool *only = w->skip;
    for (int p = 0; p < w->a->n_parts; p++) {
        only[p] = p != w->o->mount_part;
    }
    jt_clear_result r;
    int sa = w->seed_a, sb = w->seed_b;
    w->seed_a = w->seed_b = -1;
    jt_status st = query_at(w, t, only, &r, err);
    w->seed_a = sa, w->seed_b = sb;
    for (int p = 0; p < w->a->n_parts; p++) {
        only[p] = w->o->skip_a != NULL && w->o->skip_a[p];
    }
    *d = r.colliding ? 0.0 : r.distance;
    return st;
}

/* When does the store first get exempt_distance from the mount? Rising towards a level, the
 * distance cannot reach it before (level - d) / U: step so, then halve the last step down to
 * time_tol. The result depends on the motion and the meshes only, not on the walk's checks. */
static jt_status find_mount_clear(walker *w, jt_error *err)
{
    const jt_clear_traj_opts *o = w->o;
    int m = o->mount_part;
    w->t_mount_clear = -INFINITY;
    if (m < 0 || (o->skip_a != NULL && o->skip_a[m]) || o->mount_exempt_distance <= 0) {
        return JT_OK;
    }
    const jt_traj_sample *s = w->motion->samples;
    double t = s[0].t, t_end = s[w->motion->n - 1].t, t_prev = t, d = 0.0;
    for (;;) {
        jt_status st = mount_distance(w, t, &d, err);
        if (st != JT_OK || d >= o->mount_exempt_distance) {
            break;
        }
        if (t >= t_end) {
            w->t_mount_clear = INFINITY; /* never leaves it: exempt throughout */
            return st;
        }
        t_prev = t;
        t = next_time_to(w, t, o->mount_exempt_distance - d);
    }
    double lo = t_prev, hi = t;
    while (hi - lo > o->time_tol && hi > s[0].t) {
        double mid = 0.5 * (lo + hi);
        jt_status st = mount_distance(w, mid, &d, err);
        if (st != JT_OK) {
            return st;
        }
        *(d >= o->mount_exempt_distance ? &hi : &lo) = mid;
    }
    w->t_mount_clear = hi;
    return JT_OK;
}

/* Between checks (t0, d0) and (t1, d1) of one sample interval the distance is at least
 * max(d0 - U s, d1 - U (t1 - t0 - s)), whose smallest value is this. */
static double interval_bound(const walker *w, double t0, double d0, double t1, double d1)
{
    double u = speed_bound(w, t0, t1);
    double lb = fmin(0.5 * (d0 + d1 - u * (t1 - t0)), fmin(d0, d1));
    return lb > 0 ? lb : 0.0;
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
static void contact_energy(const walker *w, jt_clear_traj_result *r)
{
    const jt_mass_props *s = &w->o->store;
    jt_traj_pose p = jt_traj_pose_at(w->motion, r->contact.t);
    jt_mat3 a_from_b = jt_quat_to_mat3(p.q_ned_from_body), b_from_a = jt_mat3_transpose(a_from_b);
    r->contact_vel_rel = p.vel_ned;
    r->contact_omega_rel = p.omega_body;
    double i_max = 0.0;
    for (int i = 0; i < 9; i++) {
        i_max = fmax(i_max, fabs(s->inertia_body.m[i / 3][i % 3]));
    }
    r->energy_seed = 0.5 * s->mass * jt_vec3_dot(p.vel_ned, p.vel_ned) +
                     0.5 * i_max * jt_vec3_dot(p.omega_body, p.omega_body);
    if (!isfinite(r->contact.point_b.x) || jt_vec3_norm(r->contact.normal) == 0.0) {
        r->energy_normal = r->energy_seed; /* no contact geometry (contained): the bound */
        return;
    }
    jt_vec3 n_b = jt_mat3_apply(b_from_a, r->contact.normal);
    jt_vec3 r_b = jt_mat3_apply(b_from_a, jt_vec3_sub(r->contact.point_b, p.pos_ned));
    jt_vec3 v_point = jt_vec3_add(p.vel_ned, jt_mat3_apply(a_from_b,
                                                           jt_vec3_cross(p.omega_body, r_b)));
    r->normal_speed = -jt_vec3_dot(v_point, r->contact.normal);
    jt_vec3 rn = jt_vec3_cross(r_b, n_b);
    double k = 1.0 / s->mass + jt_vec3_dot(rn, jt_mat3_apply(inverse(s->inertia_body), rn));
    double vn = r->normal_speed > 0 ? r->normal_speed : 0.0;
    r->energy_normal = 0.5 * vn * vn / k;
}

/* The contact: its time from the first check in contact; its geometry from the check before
 * when that was one tolerance step earlier (then the closest pair is the touching pair, with a
 * well-defined normal), else from the contact itself (B arrived exactly touching). */
static void record_contact(const walker *w, jt_clear_traj_result *r, const jt_clear_result *hit,
                           double t, const jt_clear_event *before)
{
    r->collision = true;
    r->contact = event_of(hit, t);
    if (before != NULL && t - before->t <= 1.5 * w->o->time_tol && before->tri_a >= 0) {
        jt_clear_event g = *before;
        g.t = t;
        g.distance = 0.0;
        /* the normal of a pair a hair apart is rounding: the touching pair's face normal */
        g.normal = before->distance > TOUCH_RESOLVED ? before->normal : hit->normal;
        r->contact = g;
    }
    contact_energy(w, r);
}

static void update_records(const walker *w, jt_clear_traj_result *r, const jt_clear_result *q,
                           double t)
{
    if (q->distance < r->min.distance) {
        r->min = event_of(q, t);
    }
    if (w->o->margin > 0 && !r->margin_violated && q->distance < w->o->margin) {
        r->margin_violated = true;
        r->margin = event_of(q, t);
    }
}

typedef struct check {
    double t, d;
} check;

/* The contact was found at t after a step from (before) that did not end at time_tol: halve
 * the gap down to time_tol, for the time and a touching pair just before the contact. */
static jt_status bisect_contact(walker *w, jt_clear_event *before, jt_clear_result *hit, double *t,
                                jt_error *err)
{
    double lo = before->t, hi = *t;
    while (hi - lo > w->o->time_tol) {
        double mid = 0.5 * (lo + hi);
        jt_clear_result q;
        jt_status st = check_at(w, mid, &q, err);
        if (st != JT_OK) {
            return st;
        }
        if (q.colliding) {
            hi = mid, *hit = q;
        } else {
            lo = mid, *before = event_of(&q, mid);
        }
    }
    *t = hi;
    return JT_OK;
}

/* Walks the motion check by check until the end or the first contact; keeps the checks. */
static jt_status advance(walker *w, jt_clear_traj_result *r, check **checks, int *n, int *cap,
                         jt_error *err)
{
    const jt_traj_sample *s = w->motion->samples;
    double t = s[0].t, t_end = s[w->motion->n - 1].t;
    jt_clear_event before = {.tri_a = -1};
    for (;;) {
        jt_clear_result q;
        jt_status st = check_at(w, t, &q, err);
        if (st != JT_OK) {
            return st;
        }
        if (q.colliding) {
            bool have_before = *n > 0;
            st = have_before ? bisect_contact(w, &before, &q, &t, err) : JT_OK;
            record_contact(w, r, &q, t, have_before ? &before : NULL);
            r->min = r->contact;
            return st;
        }
        if (jt_grow((void **)checks, cap, *n + 1, sizeof **checks, err) != JT_OK) {
            return JT_ERR_NOMEM;
        }
        (*checks)[(*n)++] = (check){t, q.distance};
        update_records(w, r, &q, t);
        before = event_of(&q, t);
        if (t >= t_end) {
            return JT_OK;
        }
        t = next_time(w, r, t, q.distance);
    }
}

/* Splits the interval between two checks until its bound is within distance_tol of the
 * smallest distance found (or it is time_tol short); returns the bound over it. */
static jt_status refine(walker *w, jt_clear_traj_result *r, check c0, check c1, int depth,
                        double *bound, jt_error *err)
{
    double lb = interval_bound(w, c0.t, c0.d, c1.t, c1.d);
    if (lb >= r->min.distance - w->o->distance_tol || c1.t - c0.t <= w->o->time_tol ||
        depth >= 64) {
        *bound = lb;
        return JT_OK;
    }
    double tm = 0.5 * (c0.t + c1.t), b0 = INFINITY, b1 = INFINITY; /* set unless refine fails */
    jt_clear_result q;
    jt_status st = check_at(w, tm, &q, err);
    if (st != JT_OK) {
        return st;
    }
    update_records(w, r, &q, tm);
    check cm = {tm, q.distance};
    st = refine(w, r, c0, cm, depth + 1, &b0, err);
    st = st == JT_OK ? refine(w, r, cm, c1, depth + 1, &b1, err) : st;
    *bound = fmin(b0, b1);
    return st;
}

/* The bound over all intervals, refined where it is not within distance_tol of the minimum. */
static jt_status refine_minimum(walker *w, jt_clear_traj_result *r, const check *c, int n,
                                jt_error *err)
{
    r->min_bound = n > 0 ? c[0].d : r->min.distance;
    for (int i = 0; i + 1 < n; i++) {
        double b = INFINITY;
        jt_status st = refine(w, r, c[i], c[i + 1], 0, &b, err);
        if (st != JT_OK) {
            return st;
        }
        r->min_bound = fmin(r->min_bound, b);
    }
    r->min_bound = fmin(r->min_bound, r->min.distance);
    return JT_OK;
}

/* The distance every history_dt until the end, or the contact. */
static jt_status record_history(walker *w, jt_clear_traj_result *r, jt_error *err)
{
    const jt_traj_sample *s = w->motion->samples;
    double t0 = s[0].t, t_end = r->collision ? r->contact.t : s[w->motion->n - 1].t;
    long n = (long)floor((t_end - t0) / w->o->history_dt * (1 + 1e-12)) + 1;
    if (n > 100000000L) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "clearance.history", "%ld history points: "
                       "expected an interval of at least (duration / 1e8)", n);
    }
    r->history_t = malloc((size_t)n * sizeof *r->history_t);
    r->history_d = malloc((size_t)n * sizeof *r->history_d);
    if (r->history_t == NULL || r->history_d == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %ld history points", n);
    }
    w->seed_a = w->seed_b = -1;
    w->tol_abs = w->o->history_tol;
    w->tol_rel = w->o->history_rel_tol;
    for (long i = 0; i < n; i++) {
        double t = t0 + (double)i * w->o->history_dt;
        jt_clear_result q;
        jt_status st = check_at(w, t, &q, err);
        if (st != JT_OK) {
            return st;
        }
        r->history_t[i] = t;
        r->history_d[i] = q.distance;
        r->n_history = (int)(i + 1);
    }
    return JT_OK;
}

void jt_clear_traj_result_free(jt_clear_traj_result *r)
{
    if (r != NULL) {
        free(r->history_t);
        free(r->history_d);
        r->history_t = r->history_d = NULL;
        r->n_history = 0;
    }
}

jt_status jt_clear_trajectory(const jt_mesh *a, const jt_mesh *b, const jt_traj *motion,
                              const jt_clear_traj_opts *opts, jt_clear_traj_result *out,
                              jt_error *err)
{
    const double nan = NAN;
    const jt_clear_event none = {nan, INFINITY, {nan, nan, nan}, {nan, nan, nan}, {0, 0, 0},
                                 -1, -1, -1, -1};
    memset(out, 0, sizeof *out);
    out->contact = out->margin = out->min = none;
    out->min_bound = INFINITY;
    if (a == NULL || b == NULL || opts == NULL) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "", "expected two meshes and options");
    }
    jt_status st = check_opts(a, motion, opts, err);
    if (st != JT_OK) {
        return st;
    }
    walker w = {a, b, motion, opts, farthest_vertex(b, opts->store.cg_body),
                NULL, calloc((size_t)a->n_parts, sizeof(bool)), INFINITY, -1, -1, 0, 0, 0};
    if (w.skip == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %d parts", a->n_parts);
    }
    for (int p = 0; p < a->n_parts; p++) {
        w.skip[p] = opts->skip_a != NULL && opts->skip_a[p];
    }
    check *checks = NULL;
    int n = 0, cap = 0;
    st = segment_bounds(&w, err);
    st = st == JT_OK ? find_mount_clear(&w, err) : st;
    st = st == JT_OK ? advance(&w, out, &checks, &n, &cap, err) : st;
    if (st == JT_OK && !out->collision) {
        st = refine_minimum(&w, out, checks, n, err);
    } else if (st == JT_OK) {
        out->min_bound = 0.0;
    }
    free(checks);
    if (st == JT_OK && opts->history_dt > 0) {
        st = record_history(&w, out, err);
    }
    out->checks = w.checks;
    free(w.skip);
    free(w.u_seg);
    if (st != JT_OK) {
        jt_clear_traj_result_free(out);
    }
    return st;
}
