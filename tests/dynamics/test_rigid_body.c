/* The rigid-body core and its integrator. Oracles: conservation laws (energy, angular momentum
 * in NED), closed forms (free fall, a uniform spin), the integrator itself at a finer output
 * rate (interpolation), RK4's fourth order (error ratio on halving the step), a hold released
 * at a break (free fall from it, exact, no rejected step), and hand-built
 * bad inputs whose messages must name the field. */
#include "jt_test.h"

#include "jettison/dynamics.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A brick-like body with products of inertia, so the full tensor is exercised. */
static jt_rigid_body tumbler(void)
{
    jt_rigid_body b;
    memset(&b, 0, sizeof b);
    b.mass.mass = 120.0;
    b.mass.inertia_body = (jt_mat3){{{4.0, -0.3, 0.2}, {-0.3, 11.0, -0.1}, {0.2, -0.1, 12.5}}};
    b.gravity = jt_gravity_default();
    b.origin_altitude = 1000.0;
    return b;
}

static jt_rb_state tumbling_start(void)
{
    return (jt_rb_state){
        {0, 0, 0}, {30.0, 0.0, 0.0}, jt_quat_from_euler321(0.3, -0.2, 0.1), {2.0, -3.0, 4.0}};
}

static jt_traj run_ok(const jt_rigid_body *b, const jt_rb_state *s0, const jt_traj_opts *o)
{
    jt_traj tr;
    jt_error err = {0};
    char buf[1024];
    if (jt_traj_run(b, s0, o, &tr, &err) != JT_OK) {
        fail_msg("%s", jt_error_format(&err, buf, sizeof buf));
    }
    return tr;
}

static double quat_angle(jt_quat a, jt_quat b)
{
    jt_quat d = jt_quat_mul(jt_quat_conj(a), b);
    double s = sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
    return 2.0 * atan2(s, fabs(d.w));
}

/* ---- mass properties ---- */

static void expect_bad(jt_mass_props m, const char *field, const char *words)
{
    jt_error err = {0};
    assert_int_equal(jt_mass_props_check(&m, &err), JT_ERR_INPUT);
    assert_string_equal(err.field, field);
    if (strstr(err.message, words) == NULL) {
        fail_msg("'%s' does not say '%s'", err.message, words);
    }
}

static void test_mass_props_checks(void **state)
{
    /* Oracle: tensors built by hand to break one rule each */
    (void)state;
    jt_mass_props ok = tumbler().mass;
    jt_error err = {0};
    assert_int_equal(jt_mass_props_check(&ok, &err), JT_OK);
    jt_mass_props m = ok;
    m.mass = -1.0;
    expect_bad(m, "mass", "positive mass");
    m = ok;
    m.inertia_body.m[1][1] = 0.0;
    expect_bad(m, "inertia.iyy", "positive moment");
    m = ok;
    m.inertia_body.m[0][2] = 0.25;
    expect_bad(m, "inertia.ixz", "not symmetric");
    m = ok; /* large products: symmetric, positive diagonal, but indefinite */
    m.inertia_body.m[0][1] = m.inertia_body.m[1][0] = -8.0;
    expect_bad(m, "inertia", "not positive definite");
    m = ok; /* a rod thinner than possible: Izz > Ixx + Iyy */
    m.inertia_body = (jt_mat3){{{1, 0, 0}, {0, 2, 0}, {0, 0, 3.5}}};
    expect_bad(m, "inertia", "triangle inequality");
    m.inertia_body.m[2][2] = 3.0; /* a flat plate is the limit and is allowed */
    assert_int_equal(jt_mass_props_check(&m, &err), JT_OK);
}

/* ---- equations of motion ---- */

static void test_free_fall_exact(void **state)
{
    /* Oracle: z = z0 + w0 t + g t^2 / 2; DOPRI5 is exact on quadratics */
    (void)state;
    jt_rigid_body b = tumbler();
    jt_rb_state s0 = {{0, 0, -5}, {3, 0, -2}, jt_quat_identity(), {0, 0, 0}};
    jt_traj_opts o = jt_traj_opts_default();
    o.duration = 2.0;
    jt_traj tr = run_ok(&b, &s0, &o);
    assert_int_equal(tr.n, 201);
    const jt_traj_sample *e = &tr.samples[tr.n - 1];
    assert_close(e->t, 2.0, 0.0);
    assert_close(e->pos_ned.z, -5.0 - 2.0 * 2.0 + 0.5 * 9.80665 * 4.0, 1e-12);
    assert_close(e->pos_ned.x, 6.0, 1e-12);
    assert_close(e->acc_ned.z, 9.80665, 1e-12);
    jt_traj_free(&tr);
    /* a duration that is not a whole number of intervals ends with a sample at the duration */
    o.duration = 0.25;
    o.sample_dt = 0.1;
    tr = run_ok(&b, &s0, &o);
    assert_int_equal(tr.n, 4);
    assert_close(tr.samples[2].t, 0.2, 1e-15);
    assert_close(tr.samples[3].t, 0.25, 0.0);
    jt_traj_pose p = jt_traj_pose_at(&tr, 0.23);
    assert_close(p.pos_ned.z, -5.0 - 2.0 * 0.23 + 0.5 * 9.80665 * 0.23 * 0.23, 1e-12);
    assert_close(p.vel_ned.z, -2.0 + 9.80665 * 0.23, 1e-12);
    jt_traj_free(&tr);
}

static void test_energy_and_momentum(void **state)
{
    /* Oracle: with no aero, energy and the angular momentum in NED are conserved; brief: energy
     * to 1e-9 relative over 30 s. The potential is zero at the start, so the figure is relative
     * to the kinetic energy at release, not flattered by a large m g h. */
    (void)state;
    const jt_gravity_kind kinds[2] = {JT_GRAVITY_CONSTANT, JT_GRAVITY_INVERSE_SQUARE};
    for (int k = 0; k < 2; k++) {
        jt_rigid_body b = tumbler();
        b.gravity.kind = kinds[k];
        b.origin_altitude = 0.0;
        jt_rb_state s0 = tumbling_start();
        jt_traj_opts o = jt_traj_opts_default();
        o.duration = 30.0;
        o.sample_dt = 0.1;
        o.rtol = o.atol = 1e-11;
        jt_traj tr = run_ok(&b, &s0, &o);
        jt_rb_model m;
        assert_int_equal(jt_rb_prepare(&b, &m, NULL), JT_OK);
        double e0 = jt_rb_energy(&m, &s0), de = 0.0, dh = 0.0, dq = 0.0;
        jt_vec3 h0 =
            jt_quat_rotate(s0.q_ned_from_body, jt_mat3_apply(b.mass.inertia_body, s0.omega_body));
        for (int i = 0; i < tr.n; i++) {
            const jt_traj_sample *p = &tr.samples[i];
            jt_rb_state s = {p->pos_ned, p->vel_ned, p->q_ned_from_body, p->omega_body};
            de = fmax(de, fabs(jt_rb_energy(&m, &s) - e0) / fabs(e0));
            jt_vec3 h = jt_quat_rotate(p->q_ned_from_body,
                                       jt_mat3_apply(b.mass.inertia_body, p->omega_body));
            dh = fmax(dh, jt_vec3_dist(h, h0) / jt_vec3_norm(h0));
            jt_quat q = p->q_ned_from_body;
            dq = fmax(dq, fabs(sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z) - 1.0));
        }
        printf("  gravity %d: energy %.2e relative, |H_ned| drift %.2e, |q| - 1 %.1e, %ld steps\n",
               k, de, dh, dq, tr.steps);
        assert_true(de < 1e-9);
        assert_true(dh < 1e-9);
        assert_true(dq < 1e-14);
        jt_traj_free(&tr);
    }
}

static void test_uniform_spin(void **state)
{
    /* Oracle: a spin about a principal axis stays one, and the attitude is q0 * exp(w t) */
    (void)state;
    jt_rigid_body b = tumbler();
    b.mass.inertia_body = (jt_mat3){{{4, 0, 0}, {0, 11, 0}, {0, 0, 12.5}}};
    b.gravity.kind = JT_GRAVITY_NONE;
    jt_rb_state s0 = {{0, 0, 0}, {0, 0, 0}, jt_quat_identity(), {0, 0, 5.0}};
    jt_traj_opts o = jt_traj_opts_default();
    o.duration = 10.0;
    jt_traj tr = run_ok(&b, &s0, &o);
    const jt_traj_sample *e = &tr.samples[tr.n - 1];
    jt_quat q = jt_quat_from_axis_angle((jt_vec3){0, 0, 1}, 50.0);
    assert_true(quat_angle(q, e->q_ned_from_body) < 1e-8);
    assert_true(q.w * e->q_ned_from_body.w + q.z * e->q_ned_from_body.z > 0); /* sign continuous */
    jt_traj_free(&tr);
}

/* ---- integrators ---- */

static jt_aero_const drag_model(void)
{
    jt_aero_const a = jt_aero_const_default();
    a.area = 0.2;
    a.span = 0.5;
    a.chord = 1.5;
    a.cd = 0.4;
    a.cy = 0.05;
    a.cm = 0.02;
    a.clp = -0.5;
    a.cmq = -3.0;
    a.cnr = -2.0;
    a.origin_altitude = 1000.0;
    return a;
}

static void test_rk4_order_and_agreement(void **state)
{
    /* Oracle: RK4's global error falls 16-fold when the step halves; DOPRI5 at 1e-12 as truth */
    (void)state;
    jt_rigid_body b = tumbler();
    jt_aero_const a = drag_model();
    b.force = jt_aero_const_loads;
    b.force_ctx = &a;
    jt_rb_state s0 = tumbling_start();
    jt_traj_opts o = jt_traj_opts_default();
    o.duration = 1.0;
    o.sample_dt = 0.1;
    o.rtol = o.atol = 1e-12;
    jt_traj ref = run_ok(&b, &s0, &o);
    double err[2];
    for (int k = 0; k < 2; k++) {
        o.method = JT_INTEG_RK4;
        o.rk4_step = k == 0 ? 0.01 : 0.005;
        jt_traj tr = run_ok(&b, &s0, &o);
        assert_int_equal(tr.n, ref.n);
        const jt_traj_sample *p = &tr.samples[tr.n - 1], *q = &ref.samples[ref.n - 1];
        err[k] = jt_vec3_dist(p->omega_body, q->omega_body);
        jt_traj_free(&tr);
    }
    printf("  RK4 rate error at 1 s: %.3e (h = 10 ms), %.3e (5 ms), ratio %.2f\n", err[0], err[1],
           err[0] / err[1]);
    assert_true(err[0] / err[1] > 12.0 && err[0] / err[1] < 20.0);
    assert_true(err[0] < 1e-5);
    jt_traj_free(&ref);
}

static void test_interpolation_error(void **state)
{
    /* Oracle: the integrator sampled at 2 kHz; poses interpolated from 100 Hz samples of a body
     * tumbling at 30 m/s with drag. Brief: < 1e-4 m and < 1e-5 rad. */
    (void)state;
    jt_rigid_body b = tumbler();
    jt_aero_const a = drag_model();
    b.force = jt_aero_const_loads;
    b.force_ctx = &a;
    jt_rb_state s0 = tumbling_start();
    jt_traj_opts o = jt_traj_opts_default();
    o.duration = 3.0;
    o.rtol = o.atol = 1e-12;
    jt_traj coarse = run_ok(&b, &s0, &o);
    o.sample_dt = 0.0005;
    o.max_step = 0.0005;
    jt_traj fine = run_ok(&b, &s0, &o);
    double dp = 0.0, da = 0.0, dw = 0.0;
    for (int i = 0; i < fine.n; i++) {
        const jt_traj_sample *f = &fine.samples[i];
        jt_traj_pose p = jt_traj_pose_at(&coarse, f->t);
        dp = fmax(dp, jt_vec3_dist(p.pos_ned, f->pos_ned));
        da = fmax(da, quat_angle(p.q_ned_from_body, f->q_ned_from_body));
        dw = fmax(dw, jt_vec3_dist(p.omega_body, f->omega_body));
    }
    printf("  interpolation at 100 Hz, |omega| = %.2f rad/s: position %.2e m, attitude %.2e rad, "
           "rates %.2e rad/s\n",
           jt_vec3_norm(s0.omega_body), dp, da, dw);
    assert_true(dp < 1e-4);
    assert_true(da < 1e-5);
    jt_traj_free(&coarse);
    jt_traj_free(&fine);
}

/* ---- failures ---- */

static jt_status nan_force(void *ctx, double t, const jt_rb_state *s, jt_loads *out, jt_error *err)
{
    (void)ctx;
    (void)s;
    (void)err;
    out->force_body.x = t > 0.5 ? NAN : 0.0;
    return JT_OK;
}

static jt_status failing_force(void *ctx, double t, const jt_rb_state *s, jt_loads *out,
                               jt_error *err)
{
    (void)ctx;
    (void)s;
    (void)out;
    return t > 0.25 ? jt_fail(err, JT_ERR_INPUT, "", 0, "polar", "outside the table") : JT_OK;
}

/* A hold released at t_b: the force balances gravity until t_b (a store on its hooks), then
 * nothing: free fall from t_b, z = g (t - t_b)^2 / 2 after it, 0 before. */
static jt_status hold_until(void *ctx, double t, const jt_rb_state *s, jt_loads *out, jt_error *err)
{
    (void)s;
    (void)err;
    const double *t_b = ctx;
    if (t < *t_b) {
        out->force_ned.z -= 120.0 * 9.80665;
    }
    return JT_OK;
}

static void test_breaks(void **state)
{
    /* Oracle: the closed form above at every sample. A break at t_b (not a sample time) ends a
       step there: no step straddles the jump, so nothing is rejected and DOPRI5 is exact on
       the quadratic; without it the controller creeps up on the jump, rejecting steps. */
    (void)state;
    jt_rigid_body b = tumbler();
    b.gravity.kind = JT_GRAVITY_CONSTANT;
    double t_b = 0.0537;
    b.force = hold_until;
    b.force_ctx = &t_b;
    jt_rb_state s0 = {{0, 0, 0}, {0, 0, 0}, jt_quat_identity(), {0, 0, 0}};
    jt_traj_opts o = jt_traj_opts_default();
    o.duration = 0.5;
    jt_traj plain = run_ok(&b, &s0, &o);
    o.breaks = &t_b;
    o.n_breaks = 1;
    jt_traj broken = run_ok(&b, &s0, &o);
    printf("rejected steps: %ld without the break, %ld with it\n", plain.rejected, broken.rejected);
    assert_true(plain.rejected > 5);
    assert_int_equal(broken.rejected, 0);
    for (int i = 0; i < broken.n; i++) {
        double t = broken.samples[i].t, fall = t > t_b ? t - t_b : 0;
        assert_close(broken.samples[i].pos_ned.z, 0.5 * 9.80665 * fall * fall, 1e-12);
    }
    jt_traj_free(&plain);
    jt_traj_free(&broken);
    /* a break at a sample time: the sample holds the derivative after it */
    t_b = 0.05;
    broken = run_ok(&b, &s0, &o);
    assert_int_equal(broken.rejected, 0);
    assert_close(broken.samples[5].acc_ned.z, 9.80665, 1e-12);
    assert_close(broken.samples[4].acc_ned.z, 0, 1e-12);
    jt_traj_free(&broken);
    /* breaks out of order are refused, by name */
    double bad[2] = {0.2, 0.1};
    o.breaks = bad;
    o.n_breaks = 2;
    jt_traj tr;
    jt_error err = {0};
    assert_int_equal(jt_traj_run(&b, &s0, &o, &tr, &err), JT_ERR_INPUT);
    assert_string_equal(err.field, "breaks");
}

/* A piston: the body (120 kg, no gravity) is pushed along x by 2 kN until it has moved a stroke
 * of 0.1 m, then coasts. Closed form: the stroke ends at t* = sqrt(2 m L / F), x = F t^2 / (2 m)
 * before, L + v* (t - t*) after with v* = F t* / m. `thrown` < 0 while the switch is not thrown
 * (the model keeps pushing, whatever x is); by_state: the force decided by x itself. */
typedef struct piston {
    double thrown; /* s; -1: not yet */
    bool by_state;
    int calls;     /* of on_switch */
} piston;

static jt_status piston_force(void *ctx, double t, const jt_rb_state *s, jt_loads *out,
                              jt_error *err)
{
    (void)t;
    (void)err;
    const piston *p = ctx;
    bool pushing = p->by_state ? s->pos_ned.x < 0.1 : p->thrown < 0;
    out->force_ned.x += pushing ? 2000.0 : 0.0;
    return JT_OK;
}

static double piston_switch(void *ctx, int i, double t, const jt_rb_state *s)
{
    (void)ctx;
    (void)i;
    (void)t;
    return s->pos_ned.x - 0.1;
}

static void piston_thrown(void *ctx, int i, double t)
{
    piston *p = ctx;
    assert_int_equal(i, 0);
    p->thrown = t;
    p->calls++;
}

static void test_switches(void **state)
{
    /* Oracle: the closed form above at every sample. The switch's instant is located to its
       tolerance and a step ends there, so nothing is rejected; the force decided by the state
       instead (the switch moving within each trial step) makes the controller reject steps. */
    (void)state;
    jt_rigid_body b = tumbler();
    b.gravity.kind = JT_GRAVITY_CONSTANT;
    b.gravity.g0 = 0.0;
    piston p = {.thrown = -1, .by_state = true};
    b.force = piston_force;
    b.force_ctx = &p;
    jt_rb_state s0 = {{0, 0, 0}, {0, 0, 0}, jt_quat_identity(), {0, 0, 0}};
    jt_traj_opts o = jt_traj_opts_default();
    o.duration = 0.5;
    jt_traj by_state = run_ok(&b, &s0, &o);
    p.by_state = false;
    o.n_switches = 1;
    o.switch_value = piston_switch;
    o.on_switch = piston_thrown;
    o.switch_ctx = &p;
    jt_traj switched = run_ok(&b, &s0, &o);
    const double m = 120, f = 2000, l = 0.1, t_star = sqrt(2 * m * l / f), v_star = f * t_star / m;
    printf("rejected steps: %ld by the state, %ld with the switch; thrown at %.12f s (closed "
           "form %.12f s)\n",
           by_state.rejected, switched.rejected, p.thrown, t_star);
    assert_true(by_state.rejected > 5);
    assert_int_equal(switched.rejected, 0);
    assert_int_equal(p.calls, 1);
    assert_close(p.thrown, t_star, 2e-10);
    for (int i = 0; i < switched.n; i++) {
        double t = switched.samples[i].t;
        double x = t < t_star ? 0.5 * f / m * t * t : l + v_star * (t - t_star);
        assert_close(switched.samples[i].pos_ned.x, x, 1e-9);
        assert_close(switched.samples[i].vel_ned.x, t < t_star ? f / m * t : v_star, 1e-8);
    }
    jt_traj_free(&by_state);
    jt_traj_free(&switched);
    /* RK4 throws it at the end of the step it crossed in: within one step of the instant */
    p = (piston){.thrown = -1};
    o.method = JT_INTEG_RK4;
    jt_traj rk4 = run_ok(&b, &s0, &o);
    assert_true(p.thrown >= t_star && p.thrown < t_star + o.rk4_step + 1e-12);
    jt_traj_free(&rk4);
    /* more switches than the integrator keeps are refused, by name */
    o.n_switches = JT_TRAJ_MAX_SWITCHES + 1;
    jt_traj tr;
    jt_error err = {0};
    assert_int_equal(jt_traj_run(&b, &s0, &o, &tr, &err), JT_ERR_INPUT);
    assert_string_equal(err.field, "switches");
}

static void test_failures_are_clean(void **state)
{
    (void)state;
    jt_rigid_body b = tumbler();
    jt_rb_state s0 = tumbling_start();
    jt_traj_opts o = jt_traj_opts_default();
    jt_traj tr;
    jt_error err = {0};
    o.max_steps = 20;
    assert_int_equal(jt_traj_run(&b, &s0, &o, &tr, &err), JT_ERR_NUMERIC);
    assert_string_equal(err.field, "integrator.max_steps");
    assert_null(tr.samples);
    assert_int_equal(tr.n, 0);
    o = jt_traj_opts_default();
    o.method = JT_INTEG_RK4;
    o.max_steps = 20;
    assert_int_equal(jt_traj_run(&b, &s0, &o, &tr, &err), JT_ERR_NUMERIC);
    o = jt_traj_opts_default();
    b.force = nan_force;
    assert_int_equal(jt_traj_run(&b, &s0, &o, &tr, &err), JT_ERR_NUMERIC);
    assert_string_equal(err.field, "force");
    b.force = failing_force;
    assert_int_equal(jt_traj_run(&b, &s0, &o, &tr, &err), JT_ERR_INPUT);
    assert_string_equal(err.field, "polar");
    b.force = NULL;
    o.sample_dt = 0.0;
    assert_int_equal(jt_traj_run(&b, &s0, &o, &tr, &err), JT_ERR_INPUT);
    assert_string_equal(err.field, "sample_dt");
    o = jt_traj_opts_default();
    s0.q_ned_from_body.w = 2.0;
    assert_int_equal(jt_traj_run(&b, &s0, &o, &tr, &err), JT_ERR_INPUT);
    assert_string_equal(err.field, "initial.attitude");
    s0 = tumbling_start();
    b.mass.mass = 0.0;
    assert_int_equal(jt_traj_run(&b, &s0, &o, &tr, &err), JT_ERR_INPUT);
    assert_string_equal(err.field, "mass");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mass_props_checks),       cmocka_unit_test(test_free_fall_exact),
        cmocka_unit_test(test_energy_and_momentum),     cmocka_unit_test(test_uniform_spin),
        cmocka_unit_test(test_rk4_order_and_agreement), cmocka_unit_test(test_interpolation_error),
        cmocka_unit_test(test_failures_are_clean),      cmocka_unit_test(test_breaks),
        cmocka_unit_test(test_switches),
    };
    return cmocka_run_group_tests_name("trajectory_rigid_body", tests, NULL, NULL);
}
