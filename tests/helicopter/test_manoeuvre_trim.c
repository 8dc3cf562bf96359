/* The trim in Padfield's steady manoeuvres (Helicopter Flight Dynamics, 2nd ed., §4.2.2):
 * a level turn at turn rate Omega and a pull-up or push-over at load factor n.
 *
 * Oracles: (1) the kinematics of a turn about the vertical: the body rates are
 * p = -Omega sin(theta), q = Omega sin(phi) cos(theta), r = Omega cos(phi) cos(theta) at the
 * trim's attitudes; (2) Newton's law for the steady circle: the aerodynamic and rotor loads
 * (jt_heli_loads, with the rates) are m (0, Omega V, -g) in the ground frame, so their
 * magnitude is the coordinated turn's load factor 1/cos(phi_c) with tan(phi_c) = Omega V / g,
 * and the moment about the c.g. is omega x I omega; (3) the bank the trim solves is the
 * coordinated one, tan(phi_c) = Omega V / g, less the level trim's own bank (the tail rotor's
 * side force) to within a degree; (4) a pull-up at the bottom of the manoeuvre: q = (n - 1) g / V
 * about the horizontal and the loads m (0, 0, -n g), a push-over the same with n < 1; (5) bad
 * manoeuvres fail as input errors naming the field: n <= 0, a pull-up in hover or in a turn, a
 * bank at or beyond 90 deg, a bank in hover; (6) the 6DoF helicopter flown from a turn's trim
 * (frozen controls, nothing released) starts with the trim's rates and the circle's centripetal
 * acceleration omega x v (the balance the trim holds), and keeps its rates for the first 0.2 s
 * to a percent. */
#include "jt_test.h"

#include "jettison/helicopter.h"

#include <math.h>
#include <string.h>

static const double kt = 1852.0 / 3600, rho0 = 1.225;

static jt_trim trim(const jt_heli *h, double V, double turn_rate, double delta_n)
{
    jt_flight f = {.V = V, .density = rho0, .turn_rate = turn_rate, .delta_n = delta_n};
    jt_trim t;
    jt_error err = {0};
    jt_status st = jt_trim_solve(h, &f, NULL, &t, &err);
    if (st != JT_OK) {
        fail_msg("%s", err.message);
    }
    return t;
}

/* The model's loads at the trim (with its rates), in the ground frame of the trim. */
static jt_vec3 loads_ned(const jt_heli *h, const jt_trim *t, jt_vec3 *moment_heli)
{
    jt_vec3 f;
    jt_heli_loads(h, &t->x, t->v_heli, t->omega_heli, rho0, &f, moment_heli);
    jt_quat q = jt_quat_from_euler321(t->psi, t->x.theta, t->x.phi);
    return jt_quat_rotate(q, f);
}

static void test_level_turn(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("puma");
    double m = h.mass, g = h.gravity, w = m * g;
    double V = 80 * kt, level_phi = trim(&h, V, 0, 0).x.phi;
    const double banks[] = {15, 30, 45, -30};
    for (size_t i = 0; i < sizeof banks / sizeof banks[0]; i++) {
        double omega;
        assert_int_equal(jt_bank_turn_rate(banks[i] * JT_DEG, V, &omega, NULL), JT_OK);
        assert_close(tan(banks[i] * JT_DEG), omega * V / 9.80665, 1e-12);
        jt_trim t = trim(&h, V, omega, 0);
        double th = t.x.theta, ph = t.x.phi;
        assert_close(t.omega_heli.x, -omega * sin(th), 1e-12);
        assert_close(t.omega_heli.y, omega * sin(ph) * cos(th), 1e-12);
        assert_close(t.omega_heli.z, omega * cos(ph) * cos(th), 1e-12);
        jt_vec3 mo, f = loads_ned(&h, &t, &mo);
        assert_close(f.x, 0, 2e-6 * w);
        assert_close(f.y, m * omega * V, 2e-6 * w);
        assert_close(f.z, -w, 2e-6 * w);
        double phi_c = atan(omega * V / g);
        assert_close(jt_vec3_norm(f) / w, 1 / cos(phi_c), 2e-6);
        jt_vec3 iw = {h.ixx * t.omega_heli.x - h.ixz * t.omega_heli.z, h.iyy * t.omega_heli.y,
                      h.izz * t.omega_heli.z - h.ixz * t.omega_heli.x};
        jt_vec3 gyro = jt_vec3_cross(t.omega_heli, iw);
        assert_close(mo.x, gyro.x, 2e-6 * w * h.main.radius);
        assert_close(mo.y, gyro.y, 2e-6 * w * h.main.radius);
        assert_close(mo.z, gyro.z, 2e-6 * w * h.main.radius);
        assert_close(t.x.phi - level_phi, phi_c, 1.0 * JT_DEG);
    }
}

static void test_pull_up_and_push_over(void **state)
{
    (void)state;
    const char *names[2] = {"puma", "bo105"};
    for (int k = 0; k < 2; k++) {
        jt_heli h = jt_test_load_heli(names[k]);
        double w = h.mass * h.gravity, V = 100 * kt;
        const double ns[] = {0.5, 1.5, 2.0};
        for (size_t i = 0; i < sizeof ns / sizeof ns[0]; i++) {
            jt_trim t = trim(&h, V, 0, ns[i] - 1);
            jt_quat q = jt_quat_from_euler321(t.psi, t.x.theta, t.x.phi);
            jt_vec3 w_ned = jt_quat_rotate(q, t.omega_heli);
            assert_close(w_ned.x, 0, 1e-12);
            assert_close(w_ned.y, (ns[i] - 1) * h.gravity / V, 1e-12);
            assert_close(w_ned.z, 0, 1e-12);
            jt_vec3 mo, f = loads_ned(&h, &t, &mo);
            assert_close(f.x, 0, 2e-6 * w);
            assert_close(f.y, 0, 2e-6 * w);
            assert_close(f.z, -ns[i] * w, 2e-6 * w);
        }
    }
}

/* A pull-up needs more collective and a push-over less than the level trim (the rotor carries
 * n times the weight); the pirouette in hover trims (a turn rate at V = 0 is allowed). */
static void test_trends(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("puma");
    double V = 100 * kt;
    jt_trim lo = trim(&h, V, 0, -0.5), lv = trim(&h, V, 0, 0), hi = trim(&h, V, 0, 0.5);
    assert_true(lo.x.theta0 < lv.x.theta0 && lv.x.theta0 < hi.x.theta0);
    assert_true(lo.thrust < lv.thrust && lv.thrust < hi.thrust);
    jt_trim pir = trim(&h, 0, 10 * JT_DEG, 0);
    assert_close(jt_vec3_norm(pir.omega_heli), 10 * JT_DEG, 1e-12);
}

static void expect_input_error(const jt_heli *h, double V, double turn_rate, double delta_n)
{
    jt_flight f = {.V = V, .density = rho0, .turn_rate = turn_rate, .delta_n = delta_n};
    jt_trim t;
    jt_error err = {0};
    assert_int_equal(jt_trim_solve(h, &f, NULL, &t, &err), JT_ERR_INPUT);
    assert_string_equal(err.field, "n");
}

static void test_bad_manoeuvres(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("puma");
    expect_input_error(&h, 40, 0, -1);    /* n = 0 */
    expect_input_error(&h, 40, 0, -1.5);  /* n < 0 */
    expect_input_error(&h, 0, 0, 0.5);    /* a pull-up in hover */
    expect_input_error(&h, 40, 0.1, 0.5); /* a pull-up in a turn */
    expect_input_error(&h, 40, NAN, 0);   /* no turn rate */
    double r = 1;
    jt_error err = {0};
    assert_int_equal(jt_bank_turn_rate(90 * JT_DEG, 40, &r, &err), JT_ERR_INPUT);
    assert_string_equal(err.field, "bank");
    assert_int_equal(jt_bank_turn_rate(-95 * JT_DEG, 40, &r, NULL), JT_ERR_INPUT);
    assert_int_equal(jt_bank_turn_rate(10 * JT_DEG, 0, &r, NULL), JT_ERR_INPUT);
    assert_int_equal(jt_bank_turn_rate(0, 0, &r, NULL), JT_OK);
    assert_true(r == 0);
}

static void test_6dof_starts_in_the_turn(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("puma");
    double V = 80 * kt, omega;
    assert_int_equal(jt_bank_turn_rate(30 * JT_DEG, V, &omega, NULL), JT_OK);
    jt_trim_query q = {.V = V, .turn_rate = omega};
    jt_trim t;
    jt_error err = {0};
    assert_int_equal(jt_heli_case_trim(&(jt_heli_case){.heli = h}, &q, NULL, &t, &err), JT_OK);
    jt_traj_opts o = jt_traj_opts_default();
    o.duration = 0.2;
    jt_heli_motion m;
    assert_int_equal(jt_heli_fly(&h, &t, &q, -1, NULL, &o, &m, &err), JT_OK);
    const jt_traj_sample *s0 = &m.traj.samples[0], *s1 = &m.traj.samples[m.traj.n - 1];
    assert_close(jt_vec3_dist(s0->omega_body, t.omega_heli), 0, 1e-12);
    jt_vec3 a = jt_vec3_cross((jt_vec3){0, 0, omega}, (jt_vec3){V, 0, 0});
    assert_close(s0->acc_ned.x, a.x, 1e-4);
    assert_close(s0->acc_ned.y, a.y, 1e-4);
    assert_close(s0->acc_ned.z, a.z, 1e-4);
    assert_close(jt_vec3_dist(s1->omega_body, t.omega_heli), 0, 0.01 * omega);
    jt_heli_motion_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_level_turn),
        cmocka_unit_test(test_pull_up_and_push_over),
        cmocka_unit_test(test_trends),
        cmocka_unit_test(test_bad_manoeuvres),
        cmocka_unit_test(test_6dof_starts_in_the_turn),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
