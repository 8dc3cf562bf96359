/* The closest pass (docs/clearance.md, "The closest pass"): the smallest interior local minimum,
 * after t_s, of the distance to any one part, found on distance series every series_dt to the
 * history's tolerance and refined by Brent's search on the exact distance.
 *
 * A dip counts when the distance rises on both sides of it by more than the series' own
 * tolerance and distance_tol (shallower dips are the series' noise). The search is cheap where
 * it can be: each part is sampled on its own only where its walk's checks allow it below the
 * best pass so far, within pass_range (their speed bound says where), so a far part, or one
 * receding from the start, costs nothing; parts that seem to pass something go first, a part's
 * series skips what its speed bound keeps above the best pass, and a window that coarser
 * queries show to rise or fall throughout is not sampled. The search reads nothing of the
 * history (the series of the distance held to, from t = 0, made only when it is kept), so a
 * check finds the same pass with it and without it. */
#include "clearance/clear_query_impl.h"
#include "clearance/clear_traj_impl.h"

#include "core/util.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The series' times: every series_dt from `from` to the end, with t_s and the end themselves
 * (*n of them, in out of cap). */
static jt_status series_times(const clear_walker *w, double from, double t_stop, double **out,
                              int *n, jt_error *err)
{
    double dt = w->o->series_dt;
    long cap = (long)floor((t_stop - from) / dt) + 4;
    if (cap > 10000000L) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "series_dt", "%ld distances: expected an "
                       "interval of at least (duration / 1e7)", cap);
    }
    double *t = malloc(sizeof *t * (size_t)cap);
    if (t == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %ld times", cap);
    }
    int k = 0;
    t[k++] = from;
    for (long i = (long)ceil(from / dt + 1e-9); (double)i * dt < t_stop * (1 - 1e-12); i++) {
        double ti = (double)i * dt;
        if (t[k - 1] < w->t_s && ti > w->t_s) {
            t[k++] = w->t_s;
        }
        if (ti > t[k - 1]) {
            t[k++] = ti;
        }
    }
    if (t[k - 1] < w->t_s && w->t_s < t_stop) {
        t[k++] = w->t_s;
    }
    if (t_stop > t[k - 1]) {
        t[k++] = t_stop;
    }
    *out = t;
    *n = k;
    return JT_OK;
}

static double tol_at(const clear_walker *w, double d)
{
    return fmax(w->o->history_tol, w->o->history_rel_tol * d);
}

/* A distance series: times, toleranced distances and the pairs behind them. */
typedef struct series {
    int n;
    double *t, *d;
    jt_clear_event *ev;
} series;

static void series_free(series *s)
{
    free(s->t);
    free(s->d);
    free(s->ev);
    *s = (series){0};
}

static jt_status series_alloc(series *s, int n, jt_error *err)
{
    s->n = n;
    s->d = malloc(sizeof *s->d * (size_t)(n > 0 ? n : 1));
    s->ev = malloc(sizeof *s->ev * (size_t)(n > 0 ? n : 1));
    return s->d != NULL && s->ev != NULL
               ? JT_OK
               : jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %d distances", n);
}

/* The distances on s's times against the parts of skip(t) (part >= 0: that part alone). */
static jt_status sample(clear_walker *w, int part, const jt_clear_traj_result *r, series *s,
                        jt_error *err)
{
    int np = w->a->n_parts, sa = -1, sb = -1;
    bool *skip = malloc(sizeof *skip * (size_t)(np > 0 ? np : 1));
    if (skip == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory");
    }
    jt_status st = JT_OK;
    for (int k = 0; k < s->n && st == JT_OK; k++) {
        bool any = false;
        for (int p = 0; p < np; p++) { /* each part from its start (the interface's: t_s) */
            const jt_clear_part_result *q = &r->parts[p];
            skip[p] = (part >= 0 && p != part) || !q->checked || s->t[k] < q->t_start;
            any = any || !skip[p];
        }
        jt_clear_result q;
        jt_clear_opts o = jt_clear_opts_default();
        jt_pose pose = jt_clear_motion_pose(w->motion, w->o->store.cg_body, s->t[k]);
        o.skip_a = skip;
        o.seed_tri_a = sa, o.seed_tri_b = sb;
        o.tolerance = w->o->history_tol;
        o.rel_tolerance = w->o->history_rel_tol;
        st = any ? jt_clear_query(w->a, w->b, &pose, &o, &q, err) : JT_OK;
        w->checks += any;
        if (st == JT_OK && any && q.tri_a >= 0) {
            sa = q.tri_a, sb = q.tri_b;
        }
        s->d[k] = !any ? NAN : q.colliding ? 0.0 : q.distance;
        s->ev[k] = any ? clear_event_of(&q, s->t[k]) : (jt_clear_event){.part_a = -1};
    }
    free(skip);
    return st;
}

/* The smallest interior local minimum of d over [i0, n) below `below` that rises on both sides
 * by more than the series' tolerance and distance_tol; -1 if none. */
static int candidate(const clear_walker *w, const series *s, int i0, double below)
{
    double left = -INFINITY, dip = w->o->distance_tol;
    int best = -1;
    for (int k = i0; k < s->n; k++) {
        const double *d = s->d;
        bool interior = k > i0 && k < s->n - 1 && d[k] <= d[k - 1] && d[k] < d[k + 1] &&
                        d[k] < below;
        double right = -INFINITY;
        for (int j = k + 1; interior && j < s->n; j++) {
            right = fmax(right, d[j]);
        }
        if (interior && left - tol_at(w, left) - d[k] > dip && right - tol_at(w, right) - d[k] > dip &&
            (best < 0 || d[k] < d[best])) {
            best = k;
        }
        left = fmax(left, d[k]);
    }
    return best;
}

/* Brent's search for a minimum (R. P. Brent, Algorithms for Minimization without Derivatives,
 * 1973, ch. 5): a parabola through the three best points so far where its step is trusted
 * (inside the bracket, and less than half the step before last, so that it converges), a
 * golden-section step into the larger side otherwise. A smooth minimum takes a few parabolic
 * steps where golden sections alone take log(width / tol) / log(1.618). */
typedef struct brent {
    double a, b;      /* the bracket */
    double x, w, v;   /* the best point, the second best, the one before it */
    double fx, fw, fv;
    double step, before; /* the last step, the one before */
} brent;

/* The next point to ask, at least tol from x; false once the minimum is within 2 tol of x. */
static bool brent_next(brent *s, double tol, double *u)
{
    const double c = 0.5 * (3.0 - sqrt(5.0));
    double m = 0.5 * (s->a + s->b);
    if (fabs(s->x - m) <= 2.0 * tol - 0.5 * (s->b - s->a)) {
        return false;
    }
    double p = 0.0, q = 0.0, e = s->before;
    if (fabs(e) > tol) { /* the parabola through (x, w, v): its vertex at x + p / q */
        double r = (s->x - s->w) * (s->fx - s->fv);
        q = (s->x - s->v) * (s->fx - s->fw);
        p = (s->x - s->v) * q - (s->x - s->w) * r;
        q = 2.0 * (q - r);
        p = q > 0.0 ? -p : p;
        q = fabs(q);
        s->before = s->step;
    }
    if (fabs(p) < fabs(0.5 * q * e) && p > q * (s->a - s->x) && p < q * (s->b - s->x)) {
        s->step = p / q;
        double to = s->x + s->step;
        if (to - s->a < 2.0 * tol || s->b - to < 2.0 * tol) { /* not onto the bracket's ends */
            s->step = s->x < m ? tol : -tol;
        }
    } else {
        s->before = (s->x < m ? s->b : s->a) - s->x;
        s->step = c * s->before;
    }
    *u = s->x + (fabs(s->step) >= tol ? s->step : s->step > 0.0 ? tol : -tol);
    return true;
}

/* The bracket and the three best points after f(u) = fu. */
static void brent_take(brent *s, double u, double fu)
{
    if (fu <= s->fx) {
        *(u < s->x ? &s->b : &s->a) = s->x;
        s->v = s->w, s->fv = s->fw;
        s->w = s->x, s->fw = s->fx;
        s->x = u, s->fx = fu;
        return;
    }
    *(u < s->x ? &s->a : &s->b) = u;
    if (fu <= s->fw || s->w == s->x) {
        s->v = s->w, s->fv = s->fw;
        s->w = u, s->fw = fu;
    } else if (fu <= s->fv || s->v == s->x || s->v == s->w) {
        s->v = u, s->fv = fu;
    }
}

/* Part p's exact distance at t into *f; *best kept the least. */
static jt_status pass_distance(clear_walker *w, jt_clear_tracker *tracker, int p, double t,
                               double *f, jt_clear_event *best, jt_error *err)
{
    jt_clear_result q;
    jt_status st = clear_query_tracked(w, tracker, p, t, &q, err);
    if (st == JT_OK) {
        *f = q.distance;
        *best = q.distance < best->distance ? clear_event_of(&q, t) : *best;
    }
    return st;
}

/* Part p's exact distance searched over [a, b] from t0 (its series' dip), to time_tol: the
 * minimum ends within time_tol / 2 of the best time asked. One tracker follows the search
 * (exact answers do not depend on it; on the example these queries take 10 % less), its front
 * held: the poses stay in the bracket, where a query from the first one's front retests 60 % of
 * a fresh walk's pairs, and restarting on that cost (the rule for a store moving on) made every
 * other query a fresh one (bench_envelope: the search's later queries 20-25 % less held). */
static jt_status refine_pass(clear_walker *w, int p, double a, double b, double t0,
                             jt_clear_event *best, jt_error *err)
{
    jt_clear_tracker *tracker = NULL;
    jt_status st = jt_clear_tracker_create(w->a, w->b, &tracker, err);
    if (st == JT_OK) {
        cq_tracker_hold_front(tracker);
    }
    brent s = {.a = a, .b = b, .x = t0, .w = t0, .v = t0};
    st = st == JT_OK ? pass_distance(w, tracker, p, t0, &s.fx, best, err) : st;
    s.fw = s.fv = s.fx;
    double u = t0, fu = 0.0;
    while (st == JT_OK && brent_next(&s, 0.25 * w->o->time_tol, &u)) {
        st = pass_distance(w, tracker, p, u, &fu, best, err);
        brent_take(&s, u, fu);
    }
    jt_clear_tracker_destroy(tracker);
    return st;
}

/* A candidate at s's sample j of part p, refined; the part's and the overall pass updated. */
static jt_status take_candidate(clear_walker *w, int p, const series *s, int j,
                                jt_clear_traj_result *r, jt_error *err)
{
    jt_clear_part_result *q = &r->parts[p];
    jt_clear_event best = s->ev[j];
    jt_status st = refine_pass(w, p, s->t[j - 1], s->t[j + 1], s->t[j], &best, err);
    if (st == JT_OK && (!q->passed || best.distance < q->pass.distance)) {
        q->passed = true;
        q->pass = best;
    }
    if (st == JT_OK && (!r->passed || best.distance < r->pass.distance)) {
        r->passed = true;
        r->pass = best;
    }
    return st;
}

/* Where part p's distance may be below `below` after t_s: from its walk's checks and the
 * speed bound, each interval's lower envelope max(d0 - U s, d1 - U (h - s)). */
static int windows(const clear_walker *w, const clear_part_walk *pw, double below, double *lo,
                   double *hi, int cap)
{
    int n = 0;
    for (int i = 0; i + 1 < pw->n_checks; i++) {
        clear_check c0 = pw->checks[i], c1 = pw->checks[i + 1];
        if (c0.t < w->t_s) {
            continue;
        }
        double u = clear_speed_bound(w, c0.t, c1.t);
        double a = c0.lo < below ? c0.t : u > 0 ? c0.t + (c0.lo - below) / u : INFINITY;
        double b = c1.lo < below ? c1.t : u > 0 ? c1.t - (c1.lo - below) / u : -INFINITY;
        if (!(a < b)) {
            continue;
        }
        if (n > 0 && a <= hi[n - 1]) {
            hi[n - 1] = fmax(hi[n - 1], b);
        } else if (n < cap) {
            lo[n] = a, hi[n] = b, n++;
        } else {
            hi[n - 1] = b; /* more windows than room: one wider */
        }
    }
    return n;
}

/* The series times within [lo - dt, hi + dt] (the window's edges included) after t_s. */
static jt_status window_times(const clear_walker *w, const series *all, double lo, double hi,
                              series *s, jt_error *err)
{
    double dt = w->o->series_dt, a = fmax(lo - dt, w->t_s), b = fmin(hi + dt, all->t[all->n - 1]);
    int n = 0;
    s->t = malloc(sizeof *s->t * (size_t)(all->n + 2));
    if (s->t == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory");
    }
    s->t[n++] = a;
    for (int k = 0; k < all->n; k++) {
        if (all->t[k] > a && all->t[k] < b) {
            s->t[n++] = all->t[k];
        }
    }
    if (b > a) {
        s->t[n++] = b;
    }
    return series_alloc(s, n, err);
}

/* ---- a part that surely only recedes or closes ------------------------------------------- */

/* The coarse queries of a no-dip proof: this many times the series' tolerance (bench_envelope's
 * phase B per state with 2, 4 and 8: 22.8, 21.7 and 25.4 ms; looser bands prove less) */
#define COARSE_FACTOR 4.0

/* The most a series value can be, for a distance at most hi: a query to max(tol, rel s)
 * answers s <= d + max(tol, rel s) (clear_query.c prunes below s - max(tol, rel s)). */
static double series_high(const clear_walker *w, double hi)
{
    return fmax(hi + w->o->history_tol, hi / (1.0 - w->o->history_rel_tol));
}

/* Part p's distance at t in [*lo, *hi], to COARSE_FACTOR times the series' tolerance. */
static jt_status coarse_band(clear_walker *w, int p, double t, int *sa, int *sb, double *lo,
                             double *hi, jt_error *err)
{
    double tol = COARSE_FACTOR * w->o->history_tol, rel = COARSE_FACTOR * w->o->history_rel_tol;
    jt_clear_result q;
    jt_status st = clear_query_part(w, p, t, sa, sb, tol, rel, &q, err);
    if (st != JT_OK) {
        return st;
    }
    double d = q.colliding ? 0.0 : q.distance;
    *hi = d;
    *lo = d - fmax(tol, rel * d);
    return JT_OK;
}

/* The least a series value d may be without rising above a sample that reads x by more than
 * candidate()'s margin (x - tol_at(x) - distance_tol: it grows with x, so the most x bounds
 * it); a hair higher, for the bounds' rounding. */
static double rise_floor(const clear_walker *w, double x)
{
    return x - tol_at(w, x) - w->o->distance_tol + 1e-9 * fabs(x);
}

/* Can no interior sample of s be a candidate of part p's series, wherever its toleranced
 * values land and whichever samples it skips? A candidate lies below the most an earlier
 * sample reads and below the most a later one reads, each by more than that one's tolerance and
 * distance_tol (candidate()). From bands [lo, hi] of coarser queries, the series reads at least
 * lo and at most series_high(hi); so sample k is none when lo_k is above the rise floor of the
 * most an earlier sample can read (it does not dip from the left: a rise, a plateau, a slow
 * fall), or else of the most any later one can. The left is told as the samples come; a sample
 * it leaves open waits for the later ones, and the first later sample above its floor ends the
 * proof (a part that may dip is then sampled as before). Only interior samples can be
 * candidates: the last sample is asked only when one waits. */
static jt_status surely_no_dip(clear_walker *w, int p, const series *s, bool *yes,
                               jt_error *err)
{
    int sa = -1, sb = -1, n = s->n;
    double most_left = -INFINITY, open_lo = INFINITY; /* the least lo of the waiting samples */
    *yes = n <= 2; /* no interior sample */
    if (n <= 2 || COARSE_FACTOR * w->o->history_rel_tol >= 1.0) {
        return JT_OK; /* (else the coarse tolerance would be no tolerance) */
    }
    for (int k = 0; k < n; k++) {
        double lo, hi;
        jt_status st = coarse_band(w, p, s->t[k], &sa, &sb, &lo, &hi, err);
        if (st != JT_OK) {
            return st;
        }
        double most = series_high(w, hi);
        if (!(open_lo > rise_floor(w, most))) {
            return JT_OK; /* a waiting sample may lie below this one too: no proof */
        }
        if (k > 0 && k < n - 1 && !(lo > rise_floor(w, most_left))) {
            open_lo = fmin(open_lo, lo);
        }
        most_left = fmax(most_left, most);
        if (k == n - 2 && isinf(open_lo)) {
            break; /* none waits: the last sample need not be asked */
        }
    }
    *yes = true;
    return JT_OK;
}

/* Part p's distances on s's times, but not where the speed bound keeps it above `below` from
 * the last sample: no pass below it can be there (a dip in [below - distance_tol, below) may be
 * missed: within the pass's tolerance). The sample that starts a skip stays, as the series' wall
 * there; s is left with the sampled times only. */
static jt_status sample_part(clear_walker *w, int p, double below, series *s, jt_error *err)
{
    int sa = -1, sb = -1, n = 0;
    double skip_until = -INFINITY, t_last = s->t[s->n - 1];
    jt_status st = JT_OK;
    for (int k = 0; k < s->n && st == JT_OK; k++) {
        if (s->t[k] < skip_until) {
            continue;
        }
        jt_clear_result q;
        st = clear_query_part(w, p, s->t[k], &sa, &sb, w->o->history_tol, w->o->history_rel_tol,
                              &q, err);
        double d = q.colliding ? 0.0 : q.distance;
        double lo = d - tol_at(w, d);
        s->t[n] = s->t[k];
        s->d[n] = d;
        s->ev[n++] = clear_event_of(&q, s->t[k]);
        double u = clear_speed_bound(w, s->t[k], t_last);
        skip_until = !(lo > below) ? -INFINITY : u > 0.0 ? s->t[k] + (lo - below) / u : INFINITY;
    }
    s->n = n;
    return st;
}

/* A part's likely closest pass: the order its search takes, and where it is first looked for. */
typedef struct pass_hint {
    double key;        /* m: searched first below this (INFINITY: no likely pass) */
    bool try_proof; /* no dip shown: its windows first tried for a no-dip proof */
} pass_hint;

/* The lowest check of part p's walk that lies below an earlier and a later one (on their
 * toleranced values, by more than distance_tol), INFINITY if none. */
static double shown_dip(const clear_walker *w, const clear_part_walk *pw)
{
    double best = INFINITY, left = -INFINITY, dip = w->o->distance_tol;
    for (int j = 0; j < pw->n_checks; j++) {
        const clear_check *c = &pw->checks[j];
        if (c->t < w->t_s) {
            continue;
        }
        double right = -INFINITY;
        for (int k = j + 1; k < pw->n_checks; k++) {
            right = fmax(right, pw->checks[k].hi);
        }
        if (left > c->hi + dip && right > c->hi + dip) {
            best = fmin(best, c->hi);
        }
        left = fmax(left, c->hi);
    }
    return best;
}

/* Does part p surely recede from t_s: its second check after t_s above the first's band? */
static bool recedes_from_t_s(const clear_walker *w, const clear_part_walk *pw)
{
    int j = 0;
    while (j < pw->n_checks && pw->checks[j].t < w->t_s) {
        j++;
    }
    return j + 1 >= pw->n_checks || pw->checks[j + 1].lo > pw->checks[j].hi;
}

/* Its smallest check after t_s (the upper ends). */
static double lowest_check(const clear_walker *w, const clear_part_walk *pw)
{
    double m = INFINITY;
    for (int j = 0; j < pw->n_checks; j++) {
        m = pw->checks[j].t >= w->t_s ? fmin(m, pw->checks[j].hi) : m;
    }
    return m;
}

/* How likely part p is to pass the store, and how low: a part whose walk shows a dip, at it; one
 * that does not surely recede from t_s (its bands overlap, a quarter of its gap wide, and may
 * hide a dip: the main gear a tank falls past, three checks there), at its lowest check, its
 * window still first tried for a no-dip proof; else not (INFINITY, tried for the proof). The
 * likely are searched first, at first only below their key, so that their pass prunes the
 * others' search. Only an order: what is found does not depend on it beyond distance_tol
 * (sample_part). */
static pass_hint likely_pass(const clear_walker *w, const clear_part_walk *pw)
{
    double dip = shown_dip(w, pw);
    if (isfinite(dip)) {
        return (pass_hint){dip, false};
    }
    return (pass_hint){recedes_from_t_s(w, pw) ? INFINITY : lowest_check(w, pw), true};
}

/* The parts in the order of their hints' keys, the others after them in index order. */
static jt_status part_order(const clear_walker *w, const clear_part_walk *pw, int **order,
                            pass_hint **hint, jt_error *err)
{
    int np = w->a->n_parts;
    /* zeroed: clang-tidy cannot follow the insertion below filling every slot */
    int *o = calloc((size_t)(np > 0 ? np : 1), sizeof *o);
    pass_hint *h = malloc(sizeof *h * (size_t)(np > 0 ? np : 1));
    if (o == NULL || h == NULL) {
        free(o);
        free(h);
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory");
    }
    for (int p = 0; p < np; p++) { /* insertion: a handful of parts, stable */
        h[p] = likely_pass(w, &pw[p]);
        int i = p;
        while (i > 0 && h[o[i - 1]].key > h[p].key) {
            o[i] = o[i - 1];
            i--;
        }
        o[i] = p;
    }
    *order = o;
    *hint = h;
    return JT_OK;
}

/* What a part's pass must beat: the best pass so far, within pass_range. */
static double pass_bound(const clear_walker *w, const jt_clear_traj_result *r)
{
    return fmin(r->passed ? r->pass.distance : INFINITY, w->o->pass_range);
}

/* Part p searched where it may pass below min(pass_bound, cap); *found when it did. A part
 * whose walk shows no dip (prove) is first tried for a proof that a window holds none. */
static jt_status search_part(clear_walker *w, const clear_part_walk *pw, const series *all,
                             jt_clear_traj_result *r, int p, double cap, bool prove,
                             bool *found, jt_error *err)
{
    enum { MAX_WINDOWS = 64 };
    double lo[MAX_WINDOWS], hi[MAX_WINDOWS], below = fmin(pass_bound(w, r), cap);
    int nw = windows(w, &pw[p], below, lo, hi, MAX_WINDOWS);
    jt_status st = JT_OK;
    *found = false;
    for (int k = 0; k < nw && st == JT_OK; k++) {
        series s = {0};
        bool none = false;
        st = window_times(w, all, lo[k], hi[k], &s, err);
        st = st == JT_OK && prove ? surely_no_dip(w, p, &s, &none, err) : st;
        st = st == JT_OK && !none ? sample_part(w, p, below, &s, err) : st;
        int j = st == JT_OK && !none ? candidate(w, &s, 0, below) : -1;
        st = j >= 0 ? take_candidate(w, p, &s, j, r, err) : st;
        *found = *found || j >= 0;
        below = fmin(pass_bound(w, r), cap);
        series_free(&s);
    }
    return st;
}

/* Each part on its own where it may pass below min(best, pass_range). A part likely to pass
 * (likely_pass) is first searched only below its key (with the series' tolerance): what it
 * finds there is its pass, as a full search would have it; only if it finds none is it
 * searched in full. */
static jt_status part_passes(clear_walker *w, const clear_part_walk *pw, const series *all,
                             jt_clear_traj_result *r, jt_error *err)
{
    int *order = NULL;
    pass_hint *hint = NULL;
    jt_status st = part_order(w, pw, &order, &hint, err);
    for (int i = 0; i < w->a->n_parts && st == JT_OK; i++) {
        int p = order[i];
        bool found = false;
        double key = hint[p].key, cap = isfinite(key) ? key + tol_at(w, key) : INFINITY;
        if (!r->parts[p].checked) {
            continue;
        }
        st = search_part(w, pw, all, r, p, cap, hint[p].try_proof, &found, err);
        if (st == JT_OK && !found && cap < pass_bound(w, r)) {
            st = search_part(w, pw, all, r, p, INFINITY, false, &found, err);
        }
    }
    free(order);
    free(hint);
    return st;
}

/* Each part's own series over the history's times (jettison clear --history). */
static jt_status part_histories(clear_walker *w, const series *all, jt_clear_traj_result *r,
                                jt_error *err)
{
    size_t n = (size_t)all->n;
    r->history_part_d = malloc(sizeof *r->history_part_d * n * (size_t)w->a->n_parts + 1);
    if (r->history_part_d == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for the parts' histories");
    }
    jt_status st = JT_OK;
    for (int p = 0; p < w->a->n_parts && st == JT_OK; p++) {
        double *d = r->history_part_d + (size_t)p * n;
        series s = {.n = all->n, .t = all->t, .d = d};
        s.ev = malloc(sizeof *s.ev * n);
        st = s.ev != NULL ? JT_OK : jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory");
        if (st == JT_OK && r->parts[p].checked) {
            st = sample(w, p, r, &s, err);
        }
        for (size_t k = 0; st == JT_OK && k < n; k++) { /* empty where it is not checked */
            if (!r->parts[p].checked || all->t[k] < r->parts[p].t_start) {
                d[k] = NAN;
            }
        }
        free(s.ev);
    }
    return st;
}

static jt_status keep_history(clear_walker *w, series *all, jt_clear_traj_result *r,
                              jt_error *err)
{
    jt_status st = w->o->keep_part_history ? part_histories(w, all, r, err) : JT_OK;
    r->n_history = all->n;
    r->history_t = all->t;
    r->history_d = all->d;
    all->t = all->d = NULL;
    return st;
}

jt_status clear_find_passes(clear_walker *w, const clear_part_walk *pw, jt_clear_traj_result *r,
                            jt_error *err)
{
    const jt_clear_traj_opts *o = w->o;
    bool search = isfinite(w->t_s) && !r->collision;
    if (!search && !o->keep_history) {
        return JT_OK;
    }
    /* the times: from 0 for the history, else from t_s (the same after t_s) */
    series all = {0};
    double from = o->keep_history ? 0.0 : fmin(w->t_s, r->t_end);
    jt_status st = series_times(w, from, r->t_end, &all.t, &all.n, err);
    st = st == JT_OK && o->keep_history ? series_alloc(&all, all.n, err) : st;
    st = st == JT_OK && o->keep_history ? sample(w, -1, r, &all, err) : st;
    st = st == JT_OK && search ? part_passes(w, pw, &all, r, err) : st;
    if (st == JT_OK && r->passed && r->pass.distance < r->min.distance) {
        r->min = r->pass; /* an exact distance after t_s the minimum's walk did not meet */
    }
    st = st == JT_OK && o->keep_history ? keep_history(w, &all, r, err) : st;
    series_free(&all);
    return st;
}
