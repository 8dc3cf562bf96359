/* The loaded trim: the helicopter carries its stores' weight at their c.g.s.
 *
 * Oracles: (1) the closed form of the loads: for any controls and attitudes the loaded
 * residuals are the bare ones plus each store's weight m_i g_heli and its moment
 * r_i x m_i g_heli, to rounding; (2) a store at the reference point trims as a data set that
 * is that much heavier; (3) the bare data set trims exactly as it does without the store code
 * (no store: the sums are untouched, bit for bit); (4) the moment balance of the example's tank
 * (389 kg, 1.45 m right of the c.g. on a 5805 kg Puma): at most W_s y_s / (W h) of roll, a
 * degree or so, to the tank's side down (the helicopter hangs from its hub like a pendulum, the
 * c.g. below it), and more collective for the heavier helicopter. */
#include "jt_test.h"

#include "jettison/example.h"
#include "jettison/helicopter.h"
#include "jettison/units.h"

#include <math.h>
#include <string.h>

static const double kt = 1852.0 / 3600;

static void test_residuals_closed_form(void **state)
{
    (void)state;
    jt_heli bare = jt_test_load_heli("puma"), loaded = bare;
    const jt_heli_store s[2] = {{389, {0.3, 1.45, 1.1}, {{{0}}}},
                                {120, {-0.4, -1.5, 0.9}, {{{0}}}}};
    for (int i = 0; i < 2; i++) {
        assert_int_equal(jt_heli_add_store(&loaded, &s[i], NULL), JT_OK);
    }
    const jt_trim_x xs[2] = {{0.15, -0.05, 0.02, 0.1, 0.03, -0.04},
                             {0.25, 0.08, -0.03, -0.05, -0.2, 0.3}};
    for (int k = 0; k < 2; k++) {
        jt_flight f = {.V = 40 * kt, .R = 2.0, .S = 0.1, .density = 1.1};
        double rb[6], rl[6];
        jt_trim tb, tl;
        jt_trim_eval(&bare, &f, &xs[k], rb, &tb);
        jt_trim_eval(&loaded, &f, &xs[k], rl, &tl);
        /* the weight in body axes: heli_from_ned (0, 0, g), ned_from_heli = R(psi, theta, phi) */
        jt_mat3 ned_from_heli =
            jt_quat_to_mat3(jt_quat_from_euler321(tb.psi, xs[k].theta, xs[k].phi));
        jt_vec3 g = jt_mat3_apply(jt_mat3_transpose(ned_from_heli), (jt_vec3){0, 0, bare.gravity});
        jt_vec3 df = {0, 0, 0}, dm = {0, 0, 0};
        for (int i = 0; i < 2; i++) {
            jt_vec3 w = jt_vec3_scale(g, s[i].mass);
            df = jt_vec3_add(df, w);
            dm = jt_vec3_add(dm, jt_vec3_cross(s[i].cg_heli, w));
        }
        const double want[6] = {df.x, df.y, df.z, dm.x, dm.y, dm.z};
        for (int i = 0; i < 6; i++) {
            assert_close(rl[i] - rb[i], want[i], 1e-9 * bare.mass * bare.gravity);
        }
    }
}

static void test_store_at_reference_point(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("puma"), heavy = h;
    jt_heli_store s = {389, {0, 0, 0}, {{{0}}}};
    assert_int_equal(jt_heli_add_store(&h, &s, NULL), JT_OK);
    heavy.mass += 389;
    for (int k = 0; k < 2; k++) {
        jt_trim a = jt_test_trim(&h, k * 80 * kt, 0, 0, 1.225, 1e-10),
                b = jt_test_trim(&heavy, k * 80 * kt, 0, 0, 1.225, 1e-10);
        assert_close(a.x.theta0, b.x.theta0, 1e-9);
        assert_close(a.x.theta1c, b.x.theta1c, 1e-9);
        assert_close(a.x.theta1s, b.x.theta1s, 1e-9);
        assert_close(a.x.theta, b.x.theta, 1e-9);
        assert_close(a.x.phi, b.x.phi, 1e-9);
        assert_close(a.power, b.power, 1e-6 * b.power);
    }
}

static void test_bare_unchanged(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("puma");
    jt_heli_store s = {389, {0.3, 1.45, 1.1}, {{{0}}}};
    jt_heli with = h;
    assert_int_equal(jt_heli_add_store(&with, &s, NULL), JT_OK);
    with.n_stores = 0; /* carries nothing again */
    jt_trim a = jt_test_trim(&h, 80 * kt, 0, 0, 1.225, 1e-6),
            b = jt_test_trim(&with, 80 * kt, 0, 0, 1.225, 1e-6);
    assert_memory_equal(&a, &b, sizeof a);
}

/* A moment balance in roll about the reference point: the store's weight moment m_s g y_s is
 * taken by the thrust W, near vertical, tilting by dphi relative to the fuselage at the hub h
 * above (W h dphi) and by the hub springs (Nb K_beta / 2) dphi (docs/helicopter.md), so
 * dphi = m_s g y_s / (W h + Nb K_beta / 2); the tail rotor's and fuselage's side forces change
 * only to second order. Without a spring (an articulated rotor without offset) the helicopter
 * would hang from its hub like a pendulum, atan(y_s m_s / (M h)): an upper bound. */
static void test_example_tank_rolls(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("puma");
    jt_vec3 mount = jt_example_mount_position_heli();
    const double ms = 389;
    jt_heli loaded = h;
    assert_int_equal(jt_heli_add_store(&loaded, &(jt_heli_store){ms, mount, {{{0}}}}, NULL), JT_OK);
    for (int k = 0; k < 2; k++) {
        double V = (k == 0 ? 0 : 80) * kt;
        jt_trim a = jt_test_trim(&h, V, 0, 0, 1.225, 1e-8),
                b = jt_test_trim(&loaded, V, 0, 0, 1.225, 1e-8);
        double dphi = (b.x.phi - a.x.phi) / JT_DEG, dth0 = (b.x.theta0 - a.x.theta0) / JT_DEG;
        double arm = -h.main.hub_heli.z; /* hub above the c.g. */
        double upper = atan(ms * mount.y / ((h.mass + ms) * arm)) / JT_DEG;
        double w = (h.mass + ms) * h.gravity, spring = h.main.blades * h.main.hub_stiffness / 2;
        double closed = ms * h.gravity * mount.y / (w * arm + spring) / JT_DEG;
        printf("# Puma %.0f kt, %g kg at (%.2f, %.2f, %.2f) m: dphi %.3f deg (moment balance "
               "%.3f deg, no-spring bound %.3f deg), dtheta0 %.3f deg, dtheta1c %.3f deg, power "
               "%.0f -> %.0f kW\n",
               V / kt, ms, mount.x, mount.y, mount.z, dphi, closed, upper, dth0,
               (b.x.theta1c - a.x.theta1c) / JT_DEG, a.power / 1e3, b.power / 1e3);
        /* a store on the right (y > 0) rolls the helicopter right (phi > 0), within the bound */
        assert_true(mount.y > 0);
        assert_true(dphi > 0 && dphi < upper);
        assert_close(dphi / closed, 1, 0.05);
        assert_true(dth0 > 0);
        assert_true(b.power > a.power);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_residuals_closed_form),
        cmocka_unit_test(test_store_at_reference_point),
        cmocka_unit_test(test_bare_unchanged),
        cmocka_unit_test(test_example_tank_rolls),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
