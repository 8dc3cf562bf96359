/* The integrator: Dormand-Prince 5(4) with error control, or classical RK4 with a fixed step,
 * over the 13 numbers of a jt_rb_state (position, velocity, quaternion, body rates).
 *
 * Why our own Dormand-Prince rather than ARKODE: the state is 13 doubles and the right-hand side
 * a few hundred flops, so an ops-table vector library and its allocations would cost more than
 * the physics; DOPRI5 (Hairer, Norsett & Wanner, Solving ODEs I, sec. II.5 and its code DOPRI5)
 * is 60 lines, first-same-as-last (6 evaluations a step), and its last stage is the derivative
 * at the step's end, which is exactly what a sample needs for Hermite interpolation.
 * Output: steps are shortened to land on every sample time, so samples are integrator states,
 * not interpolants; the step-size controller keeps its own proposal across the shortening.
 * The quaternion is renormalised after each accepted step (its drift is of the order of the
 * local error); the stored q_dot is rescaled with it, which is exact since q_dot is linear in q.
 * Breaks (opts->breaks, a release): a step ends on each, evaluating its stages there at the
 * instant before, and the next starts from the derivative at it, so no trial step straddles a
 * force jump (the controller would creep up on it, rejecting one step after another).
 * Switches (opts->switch_value, an ejector's stroke running out) are breaks whose time the
 * state decides: the model keeps its forces smooth through a switch until it is thrown, an
 * accepted step that crosses one is retaken shorter (Illinois regula falsi on the step size)
 * until it ends within switch_tol past the crossing, and the switch is thrown there.
 * Every loop is bounded by max_steps: a stiff or broken model fails, never hangs. */
#include "jettison/dynamics.h"

#include <stdlib.h>
#include <string.h>

enum { NY = 13 };

jt_traj_opts jt_traj_opts_default(void)
{
    return (jt_traj_opts){.method = JT_INTEG_DOPRI5,
                          .duration = 3.0,
                          .sample_dt = 0.01,
                          .rtol = 1e-9,
                          .atol = 1e-9,
                          .first_step = 0.0,
                          .min_step = 1e-9,
                          .max_step = 0.0,
                          .rk4_step = 1e-3,
                          .max_steps = 10000000,
                          .switch_tol = 1e-10};
}

static void pack(const jt_rb_state *s, double y[NY])
{
    const double v[NY] = {s->pos_ned.x,         s->pos_ned.y,         s->pos_ned.z,
                          s->vel_ned.x,         s->vel_ned.y,         s->vel_ned.z,
                          s->q_ned_from_body.w, s->q_ned_from_body.x, s->q_ned_from_body.y,
                          s->q_ned_from_body.z, s->omega_body.x,      s->omega_body.y,
                          s->omega_body.z};
    memcpy(y, v, sizeof v);
}

static jt_rb_state unpack(const double y[NY])
{
    return (jt_rb_state){
        {y[0], y[1], y[2]}, {y[3], y[4], y[5]}, {y[6], y[7], y[8], y[9]}, {y[10], y[11], y[12]}};
}

typedef struct run {
    jt_rb_model model;
    const jt_traj_opts *o;
    jt_traj *out;
    int cap;
    jt_error *err;
    bool thrown[JT_TRAJ_MAX_SWITCHES];
    double g[JT_TRAJ_MAX_SWITCHES]; /* each switch's value at the last accepted state */
} run;

static jt_status rhs(run *r, double t, const double y[NY], double dy[NY])
{
    jt_rb_state s = unpack(y);
    jt_rb_deriv d;
    r->out->evals++;
    jt_status st = jt_rb_deriv_eval(&r->model, t, &s, &d, r->err);
    if (st != JT_OK) {
        return st;
    }
    const double v[NY] = {d.vel_ned.x,       d.vel_ned.y, d.vel_ned.z,        d.acc_ned.x,
                          d.acc_ned.y,       d.acc_ned.z, d.q_dot.w,          d.q_dot.x,
                          d.q_dot.y,         d.q_dot.z,   d.omega_dot_body.x, d.omega_dot_body.y,
                          d.omega_dot_body.z};
    for (int i = 0; i < NY; i++) {
        if (!isfinite(v[i]) || !isfinite(y[i])) {
            return jt_fail(r->err, JT_ERR_NUMERIC, "", 0, "state",
                           "the state became non-finite at t = %.9g s", t);
        }
    }
    memcpy(dy, v, sizeof v);
    return JT_OK;
}

/* Scales the quaternion of y (and of its derivative dy) to unit length. */
static void normalise(double y[NY], double dy[NY])
{
    double n = sqrt(y[6] * y[6] + y[7] * y[7] + y[8] * y[8] + y[9] * y[9]);
    for (int i = 6; i < 10; i++) {
        y[i] /= n;
        dy[i] /= n;
    }
}

static jt_status push_sample(run *r, double t, const double y[NY], const double dy[NY])
{
    jt_traj *tr = r->out;
    if (tr->n == r->cap) {
        int cap = r->cap ? 2 * r->cap : 64;
        jt_traj_sample *p = realloc(tr->samples, (size_t)cap * sizeof *p);
        if (p == NULL) {
            return jt_fail(r->err, JT_ERR_NOMEM, "", 0, "", "out of memory for %d samples", cap);
        }
        tr->samples = p;
        r->cap = cap;
    }
    tr->samples[tr->n++] = (jt_traj_sample){t,
                                            {y[0], y[1], y[2]},
                                            {y[3], y[4], y[5]},
                                            {dy[3], dy[4], dy[5]},
                                            {y[6], y[7], y[8], y[9]},
                                            {y[10], y[11], y[12]},
                                            {dy[10], dy[11], dy[12]}};
    return JT_OK;
}

static int sample_count(const jt_traj_opts *o)
{
    return (int)ceil(o->duration / o->sample_dt - 1e-9) + 1;
}

static double sample_time(const jt_traj_opts *o, int k)
{
    double t = k * o->sample_dt;
    return t > o->duration ? o->duration : t;
}

static jt_status too_many_steps(run *r, double t)
{
    return jt_fail(r->err, JT_ERR_NUMERIC, "", 0, "integrator.max_steps",
                   "more than %ld steps, stopped at t = %.9g s of %.9g s: the model may be stiff "
                   "or its forces discontinuous; raise max_steps or loosen the tolerances",
                   r->o->max_steps, t, r->o->duration);
}

/* ---- switches ---- */

static double switch_at(const run *r, int i, double t, const double y[NY])
{
    jt_rb_state s = unpack(y);
    return r->o->switch_value(r->o->switch_ctx, i, t, &s);
}

/* Throws every switch not yet thrown whose value at (t, y) is >= 0 and records the others'
 * values there; true when one was thrown (the forces changed: the caller re-evaluates). */
static bool throw_switches(run *r, double t, const double y[NY])
{
    bool any = false;
    for (int i = 0; i < r->o->n_switches; i++) {
        if (r->thrown[i]) {
            continue;
        }
        r->g[i] = switch_at(r, i, t, y);
        if (r->g[i] >= 0) {
            r->thrown[i] = true;
            any = true;
            if (r->o->on_switch != NULL) {
                r->o->on_switch(r->o->switch_ctx, i, t);
            }
        }
    }
    return any;
}

/* The switch not yet thrown that the step of size h to (t1, y1) crosses first, by a linear
 * estimate of each one's value between the step's ends, with its value at the end; -1: none. */
static int first_crossing(const run *r, double t1, const double y1[NY], double h, double *g1_out)
{
    int first = -1;
    double first_h = 0.0;
    for (int i = 0; i < r->o->n_switches; i++) {
        double g1 = r->thrown[i] ? -1.0 : switch_at(r, i, t1, y1);
        if (!(g1 >= 0)) {
            continue;
        }
        double at = r->g[i] < g1 ? h * -r->g[i] / (g1 - r->g[i]) : h;
        if (first < 0 || at < first_h) {
            first = i;
            first_h = at;
            *g1_out = g1;
        }
    }
    return first;
}

/* ---- Dormand-Prince 5(4) ---- */

static const double C[7] = {0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1, 1};
static const double A[7][6] = {
    {0},
    {1.0 / 5},
    {3.0 / 40, 9.0 / 40},
    {44.0 / 45, -56.0 / 15, 32.0 / 9},
    {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729},
    {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656},
    {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84}};
/* fifth- minus fourth-order weights */
static const double E[7] = {71.0 / 57600,      0,          -71.0 / 16695, 71.0 / 1920,
                            -17253.0 / 339200, 22.0 / 525, -1.0 / 40};

/* One trial step of size h from (t, y) with k[0] = f(t, y). Fills ynew, k[6] = f(t+h, ynew) and
 * the scaled error norm. A step that ends on a break (before: the break's time, else NaN)
 * evaluates its stages there just before it: the forces' left limit, so the jump is not in the
 * step. */
static jt_status dopri_step(run *r, double t, double h, const double y[NY], double k[7][NY],
                            double ynew[NY], double *enorm, double before)
{
    double yt[NY];
    for (int s = 1; s < 7; s++) {
        for (int i = 0; i < NY; i++) {
            double acc = 0.0;
            for (int j = 0; j < s; j++) {
                acc += A[s][j] * k[j][i];
            }
            yt[i] = y[i] + h * acc;
        }
        if (s == 6) {
            memcpy(ynew, yt, sizeof yt);
        }
        double ts = t + C[s] * h;
        ts = ts >= before ? nextafter(before, -INFINITY) : ts;
        jt_status st = rhs(r, ts, yt, k[s]);
        if (st != JT_OK) {
            return st;
        }
    }
    double sum = 0.0;
    for (int i = 0; i < NY; i++) {
        double e = 0.0;
        for (int j = 0; j < 7; j++) {
            e += E[j] * k[j][i];
        }
        double sc = r->o->atol + r->o->rtol * fmax(fabs(y[i]), fabs(ynew[i]));
        sum += (h * e / sc) * (h * e / sc);
    }
    *enorm = sqrt(sum / NY);
    return JT_OK;
}

/* Switch i's crossing within the accepted step of size h from (t, y): the step is retaken with
 * sizes in (0, h] (Illinois regula falsi on its value, g_hi >= 0 at h) until it ends within
 * switch_tol past the crossing. Returns that step's size; ynew and k[6] hold its end. */
static jt_status locate_switch(run *r, int i, double t, double h, double g_hi, const double y[NY],
                               double k[7][NY], double ynew[NY], double *h_out)
{
    double lo = 0.0, g_lo = r->g[i], hi = h, y_hi[NY], k_hi[NY], yt[NY], en;
    memcpy(y_hi, ynew, sizeof y_hi);
    memcpy(k_hi, k[6], sizeof k_hi);
    int side = 0;
    jt_status st = JT_OK;
    for (int it = 0; st == JT_OK && it < 100 && hi - lo > r->o->switch_tol; it++) {
        double hs = hi - g_hi * (hi - lo) / (g_hi - g_lo);
        hs = hs > lo && hs < hi ? hs : 0.5 * (lo + hi);
        st = dopri_step(r, t, hs, y, k, yt, &en, NAN);
        double g = st == JT_OK ? switch_at(r, i, t + hs, yt) : 0.0;
        if (st == JT_OK && g >= 0) {
            hi = hs;
            g_hi = g;
            memcpy(y_hi, yt, sizeof y_hi);
            memcpy(k_hi, k[6], sizeof k_hi);
            g_lo = side == 1 ? 0.5 * g_lo : g_lo; /* Illinois: the stale end's weight halved */
            side = 1;
        } else if (st == JT_OK) {
            lo = hs;
            g_lo = g;
            g_hi = side == -1 ? 0.5 * g_hi : g_hi;
            side = -1;
        }
    }
    memcpy(ynew, y_hi, sizeof y_hi);
    memcpy(k[6], k_hi, sizeof k_hi);
    *h_out = hi;
    return st;
}

/* The caller's stop condition, after each sample. */
static bool stopped(const run *r)
{
    return r->o->stop != NULL && r->o->stop(r->o->stop_ctx, r->out);
}

/* The step's end: the next sample ts, or a break before it (*at_break, breaks[*next]). */
static double step_target(const jt_traj_opts *o, double t, double ts, int *next, bool *at_break)
{
    while (*next < o->n_breaks && o->breaks[*next] <= t) {
        (*next)++;
    }
    *at_break = *next < o->n_breaks && o->breaks[*next] <= ts;
    return *at_break ? o->breaks[*next] : ts;
}

static jt_status run_dopri(run *r, double y[NY])
{
    const jt_traj_opts *o = r->o;
    double k[7][NY];
    double t = 0.0, hmax = o->max_step > 0.0 ? o->max_step : o->sample_dt;
    double h = o->first_step > 0.0 ? o->first_step : fmin(hmax, 1e-3);
    throw_switches(r, t, y);
    jt_status st = rhs(r, t, y, k[0]);
    if (st == JT_OK) {
        st = push_sample(r, t, y, k[0]);
    }
    int nsamp = sample_count(o), next_break = 0;
    long attempts = 0;
    for (int ks = 1; ks < nsamp && st == JT_OK; ks++) {
        double ts = sample_time(o, ks);
        while (st == JT_OK && t < ts) {
            if (++attempts > o->max_steps) {
                return too_many_steps(r, t);
            }
            bool at_break;
            double te = step_target(o, t, ts, &next_break, &at_break);
            bool lands = t + h >= te * (1.0 - 1e-15);
            double hu = lands ? te - t : h, en = 0.0, ynew[NY];
            st = dopri_step(r, t, hu, y, k, ynew, &en, lands && at_break ? te : NAN);
            if (st != JT_OK) {
                break;
            }
            /* Hairer's controller: safety 0.9, growth within [0.2, 10] */
            double fac = en > 0.0 ? 0.9 * pow(en, -0.2) : 10.0;
            fac = !isfinite(en) ? 0.2 : fmin(10.0, fmax(0.2, fac));
            if (en <= 1.0) {
                double g1 = 0.0, hs = hu;
                int sw = first_crossing(r, t + hu, ynew, hu, &g1);
                st = sw >= 0 ? locate_switch(r, sw, t, hu, g1, y, k, ynew, &hs) : JT_OK;
                bool at_end = lands && hs == hu;
                t = at_end ? te : t + hs;
                normalise(ynew, k[6]);
                memcpy(y, ynew, sizeof ynew);
                memcpy(k[0], k[6], sizeof k[0]);
                r->out->steps++;
                h = fmin(hmax, lands ? fmax(h, hu * fac) : hu * fac);
                /* past a break or a thrown switch the forces are the new ones: the derivative
                   there again */
                bool thrown = st == JT_OK && throw_switches(r, t, y);
                st = st == JT_OK && (thrown || (at_end && at_break)) ? rhs(r, t, y, k[0]) : st;
            } else {
                r->out->rejected++;
                h = hu * fmin(1.0, fac);
                if (h < o->min_step) {
                    return jt_fail(r->err, JT_ERR_NUMERIC, "", 0, "integrator.min_step",
                                   "the step fell below %g s at t = %.9g s (error estimate "
                                   "%.3g times the tolerance)",
                                   o->min_step, t, en);
                }
            }
        }
        if (st == JT_OK) {
            st = push_sample(r, t, y, k[0]);
        }
        if (st == JT_OK && stopped(r)) {
            break;
        }
    }
    return st;
}

/* ---- classical RK4 ---- */

static jt_status rk4_step(run *r, double t, double h, double y[NY], double k1[NY])
{
    double k2[NY], k3[NY], k4[NY], yt[NY];
    for (int i = 0; i < NY; i++) {
        yt[i] = y[i] + 0.5 * h * k1[i];
    }
    jt_status st = rhs(r, t + 0.5 * h, yt, k2);
    for (int i = 0; st == JT_OK && i < NY; i++) {
        yt[i] = y[i] + 0.5 * h * k2[i];
    }
    if (st == JT_OK) {
        st = rhs(r, t + 0.5 * h, yt, k3);
    }
    for (int i = 0; st == JT_OK && i < NY; i++) {
        yt[i] = y[i] + h * k3[i];
    }
    if (st == JT_OK) {
        st = rhs(r, t + h, yt, k4);
    }
    for (int i = 0; st == JT_OK && i < NY; i++) {
        /* cppcheck-suppress uninitvar ; only when st == JT_OK: rhs wrote k1..k4 */
        y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    return st;
}

static jt_status run_rk4(run *r, double y[NY])
{
    const jt_traj_opts *o = r->o;
    double k1[NY];
    throw_switches(r, 0.0, y);
    jt_status st = rhs(r, 0.0, y, k1);
    if (st == JT_OK) {
        st = push_sample(r, 0.0, y, k1);
    }
    int nsamp = sample_count(o);
    long steps = 0;
    for (int ks = 1; ks < nsamp && st == JT_OK; ks++) {
        double t0 = sample_time(o, ks - 1), t1 = sample_time(o, ks);
        long nsub = (long)ceil((t1 - t0) / o->rk4_step - 1e-9);
        nsub = nsub < 1 ? 1 : nsub;
        double h = (t1 - t0) / (double)nsub;
        for (long j = 0; j < nsub && st == JT_OK; j++) {
            if (++steps > o->max_steps) {
                return too_many_steps(r, t0 + (double)j * h);
            }
            st = rk4_step(r, t0 + (double)j * h, h, y, k1);
            r->out->steps++;
            if (st == JT_OK) {
                double t = j + 1 == nsub ? t1 : t0 + (double)(j + 1) * h;
                throw_switches(r, t, y); /* at the end of the step it crossed in */
                st = rhs(r, t, y, k1);
                normalise(y, k1);
            }
        }
        if (st == JT_OK) {
            st = push_sample(r, t1, y, k1);
        }
        if (st == JT_OK && stopped(r)) {
            break;
        }
    }
    return st;
}

/* ---- driver ---- */

/* Finite and in order (none is fine). */
static bool breaks_ok(const jt_traj_opts *o)
{
    if (o->n_breaks < 0 || (o->n_breaks > 0 && o->breaks == NULL)) {
        return false;
    }
    for (int i = 0; i < o->n_breaks; i++) {
        if (!isfinite(o->breaks[i]) || (i > 0 && o->breaks[i] < o->breaks[i - 1])) {
            return false;
        }
    }
    return true;
}

static jt_status check_opts(const jt_traj_opts *o, jt_error *err)
{
    const char *bad = NULL;
    if (!(o->duration > 0.0) || !isfinite(o->duration)) {
        bad = "duration";
    } else if (!(o->sample_dt > 0.0) || o->duration / o->sample_dt > 1e8) {
        bad = "sample_dt";
    } else if (o->method == JT_INTEG_DOPRI5 &&
               (!(o->rtol > 0.0) || !(o->atol > 0.0) || o->rtol < 1e-15)) {
        bad = "rtol";
    } else if (o->method == JT_INTEG_DOPRI5 && !(o->min_step > 0.0)) {
        bad = "min_step";
    } else if (!(o->max_step >= 0.0) || !(o->first_step >= 0.0)) {
        bad = "max_step";
    } else if (o->method == JT_INTEG_RK4 && !(o->rk4_step > 0.0)) {
        bad = "rk4_step";
    } else if (o->max_steps < 1) {
        bad = "max_steps";
    } else if (o->method != JT_INTEG_DOPRI5 && o->method != JT_INTEG_RK4) {
        bad = "method";
    } else if (!breaks_ok(o)) {
        bad = "breaks";
    } else if (o->n_switches < 0 || o->n_switches > JT_TRAJ_MAX_SWITCHES ||
               (o->n_switches > 0 && (o->switch_value == NULL || !(o->switch_tol > 0.0)))) {
        bad = "switches";
    }
    if (bad != NULL) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, bad,
                       strcmp(bad, "breaks") == 0 ? "expected finite times in increasing order"
                       : strcmp(bad, "switches") == 0
                           ? "expected at most 16 switches, a switch_value function and "
                             "switch_tol > 0"
                           : "expected a positive, finite value (rtol >= 1e-15, at most 1e8 "
                             "samples)");
    }
    return JT_OK;
}

static jt_status check_state(const jt_rb_state *s, jt_error *err)
{
    double y[NY];
    pack(s, y);
    for (int i = 0; i < NY; i++) {
        if (!isfinite(y[i])) {
            return jt_fail(err, JT_ERR_INPUT, "", 0, "initial", "expected a finite initial state");
        }
    }
    double n = sqrt(y[6] * y[6] + y[7] * y[7] + y[8] * y[8] + y[9] * y[9]);
    if (fabs(n - 1.0) > 1e-6) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "initial.attitude",
                       "expected a unit quaternion, |q| = %.9g", n);
    }
    return JT_OK;
}

jt_status jt_traj_run(const jt_rigid_body *b, const jt_rb_state *s0, const jt_traj_opts *opts,
                      jt_traj *out, jt_error *err)
{
    memset(out, 0, sizeof *out);
    run r = {.o = opts, .out = out, .err = err};
    jt_status st = check_opts(opts, err);
    if (st == JT_OK) {
        st = check_state(s0, err);
    }
    if (st == JT_OK) {
        st = jt_rb_prepare(b, &r.model, err);
    }
    if (st == JT_OK) {
        double y[NY];
        pack(s0, y);
        normalise(y, (double[NY]){0});
        st = opts->method == JT_INTEG_RK4 ? run_rk4(&r, y) : run_dopri(&r, y);
    }
    if (st != JT_OK) {
        jt_traj_free(out);
    }
    return st;
}

void jt_traj_free(jt_traj *t)
{
    if (t != NULL) {
        free(t->samples);
        memset(t, 0, sizeof *t);
    }
}
