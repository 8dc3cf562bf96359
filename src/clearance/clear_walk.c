/* Every checked part walked on its own by conservative advancement (docs/clearance.md, "Along a
 * trajectory").
 *
 * Between two checks at t and t + dt no point of B moves, relative to A, farther than U dt (U
 * from the interpolant's Bezier bounds and B's farthest vertex), so a part's distance d at t
 * stays above a level L for dt = (d - L) / U, and below a level above it likewise. The levels
 * of a part are 0 (contact) and its margin rule: held to the margin (until it is first
 * crossed), or, for a part that started within its margin, its starting distance less
 * distance_tol below and the margin above (reaching it ends the receding). Each part steps on
 * its own bound, so a far part costs a few queries; the parts advance in time order, the
 * earliest next check first, so the first contact of any part ends them all. A check lands on
 * t_s (the interface's start, where the minimum after separation begins) and on the end.
 *
 * A step needs a lower bound of the distance, not the distance: each check asks its query to a
 * tolerance of a quarter of the part's last gap to its level (an exact distance of a far part
 * costs as much as a near one; a toleranced one opens far fewer pairs), steps on the lower end
 * and asks again exactly only where a decision (contact, a margin crossed, the margin reached)
 * falls within that band. The steps are at most a quarter shorter; near a level the band shrinks
 * with the gap. */
#include "clearance/clear_traj_impl.h"

#include "core/util.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { MODE_CONTACT_ONLY, MODE_HELD, MODE_RECEDING };

jt_clear_event clear_event_of(const jt_clear_result *r, double t)
{
    return (jt_clear_event){t, r->distance, r->point_a, r->point_b, r->normal,
                            r->part_a, r->part_b, r->tri_a, r->tri_b};
}

/* The options of a query of part p alone (w->checks counts it). */
static jt_clear_opts part_opts(clear_walker *w, int p)
{
    jt_clear_opts q = jt_clear_opts_default();
    q.skip_a = w->masks + (size_t)p * (size_t)w->a->n_parts;
    w->checks++;
    return q;
}

jt_status clear_query_part(clear_walker *w, int p, double t, int *seed_a, int *seed_b,
                           double tol_abs, double tol_rel, jt_clear_result *out, jt_error *err)
{
    jt_pose pose = jt_clear_motion_pose(w->motion, w->o->store.cg_body, t);
    jt_clear_opts q = part_opts(w, p);
    q.seed_tri_a = *seed_a;
    q.seed_tri_b = *seed_b;
    q.tolerance = tol_abs;
    q.rel_tolerance = tol_rel;
    jt_status st = jt_clear_query(w->a, w->b, &pose, &q, out, err);
    if (st == JT_OK && out->tri_a >= 0) {
        *seed_a = out->tri_a;
        *seed_b = out->tri_b;
    }
    return st;
}

jt_status clear_query_tracked(clear_walker *w, jt_clear_tracker *tracker, int p, double t,
                              jt_clear_result *out, jt_error *err)
{
    jt_pose pose = jt_clear_motion_pose(w->motion, w->o->store.cg_body, t);
    jt_clear_opts q = part_opts(w, p);
    return jt_clear_tracker_query(tracker, &pose, &q, out, err);
}

/* The sample interval holding t: k with s[k].t <= t < s[k + 1].t (the last one at the end). */
static int segment_of(const clear_walker *w, double t)
{
    const jt_rel_sample *s = w->motion->samples;
    int lo = 0, hi = w->motion->n - 1;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        *(s[mid].t <= t ? &lo : &hi) = mid;
    }
    return lo;
}

double clear_speed_bound(const clear_walker *w, double t0, double t1)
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

double clear_next_time_to(const clear_walker *w, double t, double gap)
{
    const jt_rel_sample *s = w->motion->samples;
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

/* The level a part's distance must not fall through: its margin while held to it, its floor
 * while receding, else contact. */
static double level_below(const clear_part_walk *pw, const jt_clear_part_result *res)
{
    return pw->mode == MODE_HELD ? res->margin_distance
           : pw->mode == MODE_RECEDING ? pw->floor
                                       : 0.0;
}

/* The next check of a part from its last: the nearest of its levels cannot be reached before;
 * a part checked from 0 lands on t_s; every part lands on the end. */
static double next_time(const clear_walker *w, const clear_part_walk *pw,
                        const jt_clear_part_result *res)
{
    double gap = fmax(pw->lo - level_below(pw, res), 0.0);
    if (pw->mode == MODE_RECEDING) {
        gap = fmin(gap, res->margin_distance - pw->hi);
    }
    double t = clear_next_time_to(w, pw->t, gap);
    if (!res->interface && pw->t < w->t_s && t > w->t_s) {
        t = w->t_s;
    }
    return pw->t >= w->t_end ? INFINITY : fmin(t, w->t_end);
}

/* Is the distance in [lo, hi] surely below (1), surely not (0) or either (-1) of level? */
static int below(double lo, double hi, double level)
{
    return hi < level ? 1 : lo >= level ? 0 : -1;
}

/* Does the check decide its part's margin rule, or must it be asked again exactly? */
static bool undecided(const clear_part_walk *pw, const jt_clear_part_result *res, double lo,
                      double hi)
{
    double m = res->margin_distance;
    return (pw->mode == MODE_HELD && below(lo, hi, m) < 0) ||
           (pw->mode == MODE_RECEDING && (below(lo, hi, pw->floor) < 0 || below(lo, hi, m) < 0));
}

/* The margin rule at a check: a violation ends it (only contact is then stepped to). */
static void hold_margin(clear_part_walk *pw, jt_clear_part_result *res, const jt_clear_result *q,
                        double t, double lo, double hi)
{
    bool violated = (pw->mode == MODE_HELD && below(lo, hi, res->margin_distance) == 1) ||
                    (pw->mode == MODE_RECEDING && below(lo, hi, pw->floor) == 1);
    if (violated) {
        res->margin_violated = true;
        res->margin = clear_event_of(q, t);
        pw->mode = MODE_CONTACT_ONLY;
    } else if (pw->mode == MODE_RECEDING && below(lo, hi, res->margin_distance) == 0) {
        res->t_reached = t;
        pw->mode = MODE_HELD;
    }
}

/* A part's first check, at its start (exact within its margin, else to FIRST_REL_TOL): its
 * distance then decides how its margin is held. */
static void start_part(const clear_walker *w, clear_part_walk *pw, jt_clear_part_result *res,
                       double d)
{
    res->d_start = d;
    pw->mode = MODE_CONTACT_ONLY;
    if (res->margin_distance > 0 && d >= res->margin_distance) {
        pw->mode = MODE_HELD;
    } else if (res->margin_distance > 0) {
        pw->mode = MODE_RECEDING;
        res->receding = true;
        pw->floor = d - w->o->distance_tol;
    }
}

/* Found in contact at t after the check at pw->t: halve down to time_tol, for the time and a
 * touching pair just before it. */
static jt_status bisect_contact(clear_walker *w, clear_part_walk *pw, jt_clear_result *hit,
                                double *t, jt_error *err)
{
    double lo = pw->t, hi = *t;
    while (hi - lo > w->o->time_tol) {
        double mid = 0.5 * (lo + hi);
        jt_clear_result q;
        jt_status st = clear_query_part(w, pw->part, mid, &pw->seed_a, &pw->seed_b, 0, 0, &q, err);
        if (st != JT_OK) {
            return st;
        }
        if (q.colliding) {
            hi = mid, *hit = q;
        } else {
            lo = mid, pw->last = clear_event_of(&q, mid);
        }
    }
    *t = hi;
    return JT_OK;
}

/* The contact: its time from the first check in contact; its geometry from the check before
 * when that was one tolerance step earlier (then the closest pair is the touching pair, with a
 * well-defined normal), else from the contact itself (B arrived exactly touching). */
static void record_contact(const clear_walker *w, const clear_part_walk *pw,
                           jt_clear_part_result *res, const jt_clear_result *hit, double t)
{
    /* m: closest points this far apart give their direction to ~1e-10 rad */
    const double touch_resolved = 1e-6;
    res->collision = true;
    res->contact = clear_event_of(hit, t);
    const jt_clear_event *before = &pw->last;
    if (pw->n_checks > 0 && t - before->t <= 1.5 * w->o->time_tol && before->tri_a >= 0) {
        jt_clear_event g = *before;
        g.t = t;
        g.distance = 0.0;
        /* the normal of a pair a hair apart is rounding: the touching pair's face normal */
        g.normal = before->distance > touch_resolved ? before->normal : hit->normal;
        res->contact = g;
    }
    res->contact.part_a = pw->part;
}

static jt_status keep_check(clear_part_walk *pw, clear_check c, jt_error *err)
{
    if (jt_grow((void **)&pw->checks, &pw->cap, pw->n_checks + 1, sizeof *pw->checks, err) !=
        JT_OK) {
        return JT_ERR_NOMEM;
    }
    pw->checks[pw->n_checks++] = c;
    return JT_OK;
}

/* Does a part's first check, in [lo, hi], leave its start undecided? Within its margin it
 * recedes from its exact start (less distance_tol); beyond it the mode is the exact one's. */
static bool start_undecided(const jt_clear_part_result *res, double lo)
{
    return res->margin_distance > 0 && lo < res->margin_distance;
}

/* The first check's tolerance, relative to its distance (at least distance_tol): it decides
 * only the part's margin mode (asked again exactly when it leaves that open) and the first
 * step. bench_envelope phase B per state with 0.05, 0.1, 0.2, 0.3: alike, and with the part
 * order of clear_pass.c 14 % below distance_tol alone, whose start of a curved part 0.4 m off
 * opened every leaf pair within 1 mm. */
#define FIRST_REL_TOL 0.1

/* The query of a check: to a quarter of the last gap (the first to FIRST_REL_TOL), again
 * exactly when the band leaves a contact, the start or the margin rule undecided. */
static jt_status check_query(clear_walker *w, clear_part_walk *pw,
                             const jt_clear_part_result *res, double t, jt_clear_result *q,
                             double *lo, jt_error *err)
{
    bool first = pw->n_checks == 0;
    double tol = first ? w->o->distance_tol : 0.25 * fmax(pw->lo - level_below(pw, res), 0.0);
    double rel = first ? FIRST_REL_TOL : 0.0;
    jt_status st = clear_query_part(w, pw->part, t, &pw->seed_a, &pw->seed_b, tol, rel, q, err);
    *lo = q->colliding ? 0.0 : q->distance - fmax(tol, rel * q->distance);
    bool open = first ? start_undecided(res, *lo) : undecided(pw, res, *lo, q->distance);
    bool again = tol > 0 && !q->colliding && (*lo <= 0.0 || open);
    if (st == JT_OK && again) {
        st = clear_query_part(w, pw->part, t, &pw->seed_a, &pw->seed_b, 0, 0, q, err);
        *lo = q->colliding ? 0.0 : q->distance;
    }
    return st;
}

/* One check of a part at its next time. */
static jt_status step_part(clear_walker *w, clear_part_walk *pw, jt_clear_part_result *res,
                           jt_error *err)
{
    double t = pw->t_next, lo = 0.0;
    jt_clear_result q;
    jt_status st = check_query(w, pw, res, t, &q, &lo, err);
    if (st == JT_OK && q.colliding) {
        st = pw->n_checks > 0 ? bisect_contact(w, pw, &q, &t, err) : JT_OK;
        record_contact(w, pw, res, &q, t);
        w->t_end = fmin(w->t_end, t);
        pw->t_next = INFINITY;
        return st;
    }
    st = st == JT_OK ? keep_check(pw, (clear_check){t, lo, q.distance}, err) : st;
    if (st != JT_OK) {
        return st;
    }
    if (pw->n_checks == 1) {
        start_part(w, pw, res, q.distance);
    } else {
        hold_margin(pw, res, &q, t, lo, q.distance);
    }
    if (t >= w->t_s && q.distance < res->min.distance) {
        res->min = clear_event_of(&q, t);
    }
    pw->t = t;
    pw->lo = lo;
    pw->hi = q.distance;
    pw->last = clear_event_of(&q, t);
    pw->t_next = next_time(w, pw, res);
    return JT_OK;
}

/* The walk whose next check is earliest (ties: the lower part), or -1 when all are done. */
static int earliest(const clear_walker *w, const clear_part_walk *pw, int n)
{
    int best = -1;
    for (int p = 0; p < n; p++) {
        if (pw[p].t_next <= w->t_end && (best < 0 || pw[p].t_next < pw[best].t_next)) {
            best = p;
        }
    }
    return best;
}

jt_status clear_walk_parts(clear_walker *w, clear_part_walk *pw, jt_clear_traj_result *r,
                           jt_error *err)
{
    int n = w->a->n_parts;
    for (int p = 0; p < n; p++) {
        const jt_clear_part_result *res = &r->parts[p];
        pw[p] = (clear_part_walk){.part = p, .t_next = INFINITY, .seed_a = -1, .seed_b = -1,
                                  .last = {.tri_a = -1}};
        if (res->checked && res->t_start <= w->t_end) {
            pw[p].t_next = res->t_start;
        }
    }
    jt_status st = JT_OK;
    for (int p = earliest(w, pw, n); p >= 0 && st == JT_OK; p = earliest(w, pw, n)) {
        st = step_part(w, &pw[p], &r->parts[p], err);
    }
    return st;
}

/* ---- the minimum after separation ---------------------------------------------------------- */

/* Between checks (t0, d0) and (t1, d1) the distance is at least max(d0 - U s, d1 - U (t1 - t0 -
 * s)), whose smallest value is this (with the checks' lower ends). */
static double interval_bound(const clear_walker *w, clear_check c0, clear_check c1)
{
    double u = clear_speed_bound(w, c0.t, c1.t);
    double lb = fmin(0.5 * (c0.lo + c1.lo - u * (c1.t - c0.t)), fmin(c0.lo, c1.lo));
    return lb > 0 ? lb : 0.0;
}

typedef struct refining {
    clear_walker *w;
    clear_part_walk *pw;
    jt_clear_part_result *res;
    jt_clear_traj_result *r;
} refining;

/* An exact check at t; the part's and the overall minimum kept. */
static jt_status exact_check(refining *x, double t, clear_check *out, jt_error *err)
{
    jt_clear_result q;
    jt_status st = clear_query_part(x->w, x->pw->part, t, &x->pw->seed_a, &x->pw->seed_b, 0, 0,
                                    &q, err);
    if (st != JT_OK) {
        return st;
    }
    if (q.distance < x->res->min.distance) {
        x->res->min = clear_event_of(&q, t);
    }
    if (q.distance < x->r->min.distance) {
        x->r->min = clear_event_of(&q, t);
    }
    *out = (clear_check){t, q.distance, q.distance};
    return JT_OK;
}

static bool low(const refining *x, double lb)
{
    return lb < x->r->min.distance - x->w->o->distance_tol;
}

/* Splits the interval between two checks until its bound is within distance_tol of the
 * smallest distance found (or it is time_tol short); a toleranced end whose band keeps the
 * bound down is asked again exactly first. Returns the bound over it. */
static jt_status refine(refining *x, clear_check *c0, clear_check *c1, int depth, double *bound,
                        jt_error *err)
{
    const jt_clear_traj_opts *o = x->w->o;
    jt_status st = JT_OK;
    for (int e = 0; e < 2 && st == JT_OK && low(x, interval_bound(x->w, *c0, *c1)); e++) {
        clear_check *c = e == 0 ? c0 : c1;
        st = c->lo < c->hi ? exact_check(x, c->t, c, err) : JT_OK;
    }
    double lb = interval_bound(x->w, *c0, *c1);
    if (st != JT_OK || !low(x, lb) || c1->t - c0->t <= o->time_tol || depth >= 64) {
        *bound = lb;
        return st;
    }
    double b0 = INFINITY, b1 = INFINITY;
    clear_check cm;
    st = exact_check(x, 0.5 * (c0->t + c1->t), &cm, err);
    st = st == JT_OK ? refine(x, c0, &cm, depth + 1, &b0, err) : st;
    st = st == JT_OK ? refine(x, &cm, c1, depth + 1, &b1, err) : st;
    *bound = fmin(b0, b1);
    return st;
}

jt_status clear_refine_minimum(clear_walker *w, clear_part_walk *pw, jt_clear_traj_result *r,
                               jt_error *err)
{
    int n = w->a->n_parts;
    for (int p = 0; p < n; p++) { /* the smallest checked, first: it bounds every refinement */
        if (r->parts[p].min.distance < r->min.distance) {
            r->min = r->parts[p].min;
        }
    }
    r->min_bound = r->min.distance;
    jt_status st = JT_OK;
    for (int p = 0; p < n && st == JT_OK; p++) {
        refining x = {w, &pw[p], &r->parts[p], r};
        for (int i = 0; i + 1 < pw[p].n_checks && st == JT_OK; i++) {
            if (pw[p].checks[i].t < w->t_s) {
                continue;
            }
            /* a bound judged against a larger minimum than the final one still bounds */
            double b = INFINITY;
            st = refine(&x, &pw[p].checks[i], &pw[p].checks[i + 1], 0, &b, err);
            r->min_bound = fmin(r->min_bound, b);
        }
    }
    r->min_bound = fmin(r->min_bound, r->min.distance);
    return st;
}
