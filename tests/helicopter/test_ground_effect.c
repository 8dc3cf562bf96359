/* The main rotor in ground effect: the trim with a ground (jt_flight.ground, height) and the
 * helicopter flown from it.
 *
 * Oracles: (1) Cheeseman & Bennett (ARC R&M 3021, 1957), in hover: at the trimmed thrust the
 * inflow is k sqrt(CT / 2) with k = 1 - (R / 4z)^2, z the hub's height from the trim's own
 * attitude (momentum theory's hover inflow times the image-source factor); the induced power
 * T v_i is all the main rotor's power that changes at equal thrust and profile drag, so the power
 * saved is T_oge v_oge - T_ige v_ige; (2) Padfield's forward-flight form (eq. 3.218): the inflow
 * is k(mu / lambda0) times the free rotor's inflow at the same thrust and hub velocity
 * (inflow_at_thrust), a fixed point; (3) far above the ground the free rotor's trim is
 * recovered; (4) equilibrium: the 6DoF helicopter flown from its in-ground-effect trim over the
 * same ground starts unaccelerated (the flight's hub height is the trim's); flown from the free
 * trim over the ground it climbs (more thrust at the same collective); (5) the height is checked:
 * a ground with height <= 0 is refused. (6) jt_heli_flapping_ground at the trim over a ground
 * is the trim's flapping. */
#include "jt_test.h"

#include "helicopter/heli_impl.h"
#include "jettison/helicopter.h"

#include <math.h>
#include <string.h>

static const double kt = 1852.0 / 3600, rho0 = 1.225;

static jt_trim trim_over(const jt_heli *h, double V, bool ground, double height)
{
    jt_flight f = {.V = V, .density = rho0, .ground = ground, .height = height};
    jt_trim t;
    jt_error err = {0};
    jt_trim_opts o = jt_trim_opts_default();
    o.tol_force = 1e-9 * h->mass * h->gravity;
    o.tol_moment = o.tol_force * h->main.radius;
    if (jt_trim_solve(h, &f, &o, &t, &err) != JT_OK) {
        char b[1024];
        fail_msg("%s", jt_error_format(&err, b, sizeof b));
    }
    return t;
}

/* The hub's height above the ground for the reference point at height, from the trim's attitude. */
static double hub_height(const jt_heli *h, const jt_trim *t, double height)
{
    jt_quat q = jt_quat_from_euler321(t->psi, t->x.theta, t->x.phi);
    return height - jt_quat_rotate(q, h->main.hub_heli).z;
}

static void test_hover_cheeseman_bennett(void **state)
{
    (void)state;
    const char *names[] = {"puma", "bo105"};
    for (int n = 0; n < 2; n++) {
        jt_heli h = jt_test_load_heli(names[n]);
        jt_trim free = trim_over(&h, 0, false, 0);
        double R = h.main.radius;
        const double z_over_r[] = {0.6, 1.0, 2.0};
        for (int i = 0; i < 3; i++) {
            /* the reference point's height that puts the hub near z/R (the attitude moves it) */
            double H = z_over_r[i] * R + h.main.hub_heli.z;
            jt_trim t = trim_over(&h, 0, true, H);
            double z = hub_height(&h, &t, H), q = R / (4 * z), k = 1 - q * q;
            assert_close(t.lambda0, k * sqrt(t.ct / 2), 1e-12);
            double saved = free.power_main - t.power_main;
            double induced = free.thrust * free.v_i - t.thrust * t.v_i;
            printf("%s hover, hub z/R %.3f: k %.4f, main power %.1f kW (free %.1f), saved %.2f "
                   "kW, induced power saved %.2f kW\n",
                   names[n], z / R, k, t.power_main / 1e3, free.power_main / 1e3, saved / 1e3,
                   induced / 1e3);
            assert_close(saved / induced, 1, 1e-3);
            assert_true(t.power < free.power);
            assert_int_equal((t.validity >> JT_VALIDITY_GROUND_EFFECT) & 1u, z < 0.5 * R);
            /* the flapping the loads are solved with over that ground is the trim's, and it
               differs from the free rotor's at the same controls (less inflow, more coning) */
            double beta[3], beta_free[3];
            jt_quat att = jt_quat_from_euler321(t.psi, t.x.theta, t.x.phi);
            jt_vec3 rest = jt_vec3_make(0, 0, 0);
            jt_heli_flapping_ground(&h, &t.x, t.v_heli, rest, rho0, H, att, beta);
            jt_heli_flapping(&h, &t.x, t.v_heli, rest, rho0, beta_free);
            assert_close(beta[0], t.beta0, 1e-12);
            assert_close(beta[1], t.beta1c, 1e-12);
            assert_close(beta[2], t.beta1s, 1e-12);
            assert_true(beta[0] > beta_free[0] + 1e-5);
        }
    }
}

static void test_forward_flight_form(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("puma");
    double R = h.main.radius, H = R + h.main.hub_heli.z;
    const double speeds[] = {10 * kt, 20 * kt, 40 * kt};
    for (int i = 0; i < 3; i++) {
        jt_trim t = trim_over(&h, speeds[i], true, H), free = trim_over(&h, speeds[i], false, 0);
        double k = jt_ground_effect_factor(R, hub_height(&h, &t, H), t.mu / t.lambda0);
        assert_close(t.lambda0, k * inflow_at_thrust(t.ct, t.mu, t.mu_z, NULL), 1e-12);
        printf("puma %.0f kt, hub z/R %.3f: k %.4f, power %.1f kW (free %.1f)\n", speeds[i] / kt,
               hub_height(&h, &t, H) / R, k, t.power / 1e3, free.power / 1e3);
        assert_true(k > 1 - (R / (4 * hub_height(&h, &t, H))) * (R / (4 * hub_height(&h, &t, H))));
    }
}

static void test_far_above(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("puma");
    jt_trim free = trim_over(&h, 30 * kt, false, 0), far = trim_over(&h, 30 * kt, true, 1e4);
    /* k - 1 = (R / 4z)^2 / (1 + (mu/lambda)^2) < 4e-8 */
    assert_close(far.power / free.power, 1, 1e-7);
    assert_close(far.x.theta0, free.x.theta0, 1e-7);
    assert_int_equal(far.validity, free.validity);
}

static double start_acceleration(const jt_heli *h, const jt_trim *t, double height)
{
    jt_trim_query q = {.V = 0, .ground = true, .height = height};
    jt_traj_opts o = jt_traj_opts_default();
    o.duration = 0.05;
    jt_heli_motion m;
    jt_error err = {0};
    assert_int_equal(jt_heli_fly(h, t, &q, -1, NULL, &o, &m, &err), JT_OK);
    double a = -m.traj.samples[0].acc_ned.z; /* up */
    jt_heli_motion_free(&m);
    return a;
}

static void test_flight_over_ground(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("puma");
    double H = h.main.radius;
    jt_trim t = trim_over(&h, 0, true, H), free = trim_over(&h, 0, false, 0);
    double a_ige = start_acceleration(&h, &t, H), a_free = start_acceleration(&h, &free, H);
    printf("puma hover at H %.2f m: start acceleration up %.2e m/s2 from its own trim, %.3f m/s2 "
           "from the free trim\n",
           H, a_ige, a_free);
    assert_true(fabs(a_ige) < 1e-6 * h.gravity);
    assert_true(a_free > 0.01 * h.gravity); /* 0.276 m/s2 when written */
}

static void test_bad_height(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("puma");
    jt_flight f = {.V = 0, .density = rho0, .ground = true, .height = -1};
    jt_trim t;
    jt_error err = {0};
    assert_int_equal(jt_trim_solve(&h, &f, NULL, &t, &err), JT_ERR_INPUT);
    assert_non_null(strstr(err.message, "height above the ground"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hover_cheeseman_bennett),
        cmocka_unit_test(test_forward_flight_form),
        cmocka_unit_test(test_far_above),
        cmocka_unit_test(test_flight_over_ground),
        cmocka_unit_test(test_bad_height),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
