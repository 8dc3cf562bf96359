/* The rotors' uniform inflow in every axial state (src/helicopter/inflow.c), through an
 * isolated rotor (rotor_eval) and the inflow function itself.
 *
 * Oracles: (1) momentum theory's closed forms for an actuator disc in axial flight at the
 * rotor's own thrust, v_h = sqrt(T / (2 rho A)), x = V_c / v_h: the normal working state
 * v_i / v_h = -x/2 + sqrt(x^2/4 + 1) in climb and hover, the windmill-brake state
 * v_i / v_h = -x/2 - sqrt(x^2/4 - 1) for x <= -2 (flow up through the disc, v_i still down);
 * (2) Glauert's relation lambda0 = CT / (2 sqrt(mu^2 + (lambda0 - mu_z)^2)) itself, to
 * round-off, wherever the state is outside the vortex-ring box (forward flight, fast descent
 * in forward flight); (3) Leishman's published fit to measured axial descents (Principles of
 * Helicopter Aerodynamics, 2nd ed., §2.14: kappa 1.15, k1..k4 -1.125, -1.372, -1.718, -0.655,
 * -2 <= x <= 0), recomputed here from its coefficients, over kappa: within the 2.3 % the model
 * moves it to meet the windmill root at x = -2; in slow descent (x > -0.5) within 5 % of the
 * normal-state root, with its slope 1/2 at hover; (4) continuity: no jump across the box's
 * sides, the fold of Glauert's roots inside it, or anywhere on a fine sweep; (5) mirror
 * symmetry of a rotor without twist: reversed pitch and axial velocity reverse lambda0. */
#include "jt_test.h"

#include "helicopter/heli_impl.h"
#include "jettison/helicopter.h"
#include "jettison/units.h"

#include <math.h>
#include <stdio.h>

static const double rho0 = 1.225;

/* The Bo105 main rotor in axial flight at hub velocity w (m/s, down the shaft: > 0 descent)
 * with collective theta0; *x the climb ratio V_c / v_h at its own thrust, returns v_i / v_h. */
static double axial(const jt_rotor *r, double theta0, double w, double *x, rotor_out *o)
{
    rotor_eval(r, rho0, jt_vec3_make(0, 0, w), theta0, 0, 0, true, o);
    double lh = sqrt(o->ct / 2);
    *x = -o->mu_z / lh;
    return o->lambda0 / lh;
}

static double leishman(double x)
{
    return 1.15 + x * (-1.125 + x * (-1.372 + x * (-1.718 + x * -0.655)));
}

static void test_axial_climb_and_hover(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("bo105");
    int n = 0;
    double worst = 0;
    for (double w = 0; w >= -16; w -= 1) { /* climb at up to 16 m/s: x up to 2.9 */
        double x;
        rotor_out o;
        double v = axial(&h.main, 14 * JT_DEG, w, &x, &o);
        assert_close(v, -x / 2 + sqrt(x * x / 4 + 1), 1e-12);
        worst = fmax(worst, fabs(v - (-x / 2 + sqrt(x * x / 4 + 1))));
        assert_true(o.lambda0 - o.mu_z > 0); /* down through the disc */
        assert_int_equal(o.state, JT_INFLOW_NORMAL);
        n += x > 2;
    }
    assert_true(n > 0);
    printf("climb: largest |v_i / v_h - closed form| %.1e\n", worst);
}

/* Low collective and fast descent put the disc deep in the windmill-brake state (its thrust
 * comes from the air coming up). */
static void test_axial_windmill(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("bo105");
    double xmin = 0, xmax = -HUGE_VAL, worst = 0;
    for (double th = 1; th <= 4; th += 1.5) {
        for (double w = 10; w <= 80; w += 0.5) {
            double x;
            rotor_out o;
            rotor_eval(&h.main, rho0, jt_vec3_make(0, 0, w), th * JT_DEG, 0, 0, true, &o);
            if (!(o.ct > 0)) {
                continue;
            }
            double v = axial(&h.main, th * JT_DEG, w, &x, &o);
            if (x > -2) {
                continue; /* in the vortex-ring box at this thrust */
            }
            xmin = fmin(xmin, x);
            xmax = fmax(xmax, x);
            assert_close(v, -x / 2 - sqrt(x * x / 4 - 1), 1e-11);
            worst = fmax(worst, fabs(v - (-x / 2 - sqrt(x * x / 4 - 1))));
            assert_true(o.lambda0 > 0);          /* the induced velocity stays down the shaft */
            assert_true(o.lambda0 - o.mu_z < 0); /* while the air goes up through the disc */
            assert_int_equal(o.state, JT_INFLOW_WINDMILL);
        }
    }
    assert_true(xmin < -6 && xmax > -2.1);
    printf("windmill, x %.2f to %.2f: largest |v_i / v_h - closed form| %.1e\n", xmax, xmin, worst);
}

/* Between hover and the windmill state: Leishman's measured curve (over kappa) within the
 * model's 2.3 % adjustment, and momentum theory's normal root in slow descent. */
static void test_axial_descent_empirical(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("bo105");
    double vrs_max = 0, fit_dev = 0, normal_dev = 0;
    for (double w = 0.25; w < 25; w += 0.25) {
        double x;
        rotor_out o;
        double v = axial(&h.main, 8 * JT_DEG, w, &x, &o);
        if (x <= -2) {
            break;
        }
        double fit = leishman(x) / 1.15, normal = -x / 2 + sqrt(x * x / 4 + 1);
        assert_true(fabs(v / fit - 1) <= 0.0226 * (-x / 2) + 1e-12 || x > -0.5);
        if (x > -0.5) {
            assert_true(fabs(v / normal - 1) < 0.05);
        }
        /* the vortex-ring state from 0.2 v_h (Johnson 2005's onset) */
        assert_int_equal(o.state, x < -0.2 ? JT_INFLOW_VORTEX_RING : JT_INFLOW_NORMAL);
        vrs_max = fmax(vrs_max, v);
        fit_dev = fmax(fit_dev, x < -0.5 ? fabs(v / fit - 1) : 0);
        normal_dev = fmax(normal_dev, x > -0.5 ? fabs(v / normal - 1) : 0);
    }
    printf("descent: peak v_i / v_h %.3f, largest departure from the fit %.2f %% (x < -0.5), "
           "from the normal root %.2f %% (x > -0.5)\n",
           vrs_max, 100 * fit_dev, 100 * normal_dev);
    /* the measured peak, about 1.9 v_h near V_d = 1.5 v_h (the fit: 2.23 / 1.15 = 1.94) */
    assert_true(vrs_max > 1.85 && vrs_max < 1.95);
    /* hover: momentum theory's own slope dv/dx = -1/2, kept across x = 0 */
    double z1 = 1e-4, z2 = -1e-4;
    double a = inflow_at_thrust(2, 0, z1, NULL), b = inflow_at_thrust(2, 0, z2, NULL);
    assert_close((a - b) / (z1 - z2), 0.5, 1e-3);
}

/* Glauert's relation at the lambda0 found, for states outside the box: forward flight, climb,
 * and descent with the flow up through the disc (the Puma at 60 kt and 3000 ft/min has
 * mu 0.158, mu_z 0.063). */
static void test_glauert_forward_flight(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("puma");
    const jt_rotor *r = &h.main;
    double vt = r->omega * r->radius;
    const double cases[][3] = {{0.1, -0.02, 0.15},  {0.158, 0.063, 0.09}, {0.2, 0.1, 0.05},
                               {0.3, 0.02, 0.2},    {0.06, 0.01, 0.16},   {0.05, -0.05, 0.2},
                               {0.35, -0.01, 0.22}, {0.15, 0.2, 0.02}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        rotor_out o;
        rotor_eval(r, rho0, jt_vec3_make(cases[i][0] * vt, 0, cases[i][1] * vt), cases[i][2], -0.02,
                   0.01, true, &o);
        if (o.state == JT_INFLOW_VORTEX_RING) {
            fail_msg("case %zu is in the vortex-ring box (x %g, z %g)", i, o.x_h, o.z_h);
        }
        double g = o.ct / (2 * sqrt(o.mu * o.mu + pow(o.lambda0 - o.mu_z, 2)));
        assert_close(o.lambda0, g, 1e-12);
        assert_int_equal(o.state, o.lambda0 < o.mu_z ? JT_INFLOW_WINDMILL : JT_INFLOW_NORMAL);
    }
}

/* The largest jump of the hover-normalised inflow (thrust CT = 2: lambda_h = 1, so x = mu,
 * z = mu_z) between neighbours a step h apart along a line. */
static double max_jump(double x0, double z0, double dx, double dz, int n, double h)
{
    double worst = 0, prev = inflow_at_thrust(2, x0, z0, NULL);
    for (int i = 1; i <= n; i++) {
        double v = inflow_at_thrust(2, x0 + i * h * dx, z0 + i * h * dz, NULL);
        worst = fmax(worst, fabs(v - prev));
        prev = v;
    }
    return worst;
}

/* No jumps: across z = 0, z = 2 (into the windmill root) and the fold of Glauert's roots
 * (about z 1.75..2 for x < 0.62, where the smallest root jumps by about 1 v_h), and across
 * x = 1. A jump would be >= 0.05; the steepest slopes here (the windmill root near z = 2 has
 * an infinite one on the axis, dv ~ sqrt(dz)) give at most 0.02 on steps of 1e-4. */
static void test_continuous(void **state)
{
    (void)state;
    const double h = 1e-4;
    double worst = 0;
    const double xs[] = {0, 0.02, 0.1, 0.3, 0.5, 0.6204, 0.7, 0.9, 0.999, 1, 1.3};
    for (size_t i = 0; i < sizeof xs / sizeof xs[0]; i++) {
        double j = max_jump(xs[i], -0.5, 0, 1, 35000, h); /* z from -0.5 to 3 */
        worst = fmax(worst, j);
        if (!(j < 0.025)) {
            fail_msg("jump %g along z at x %g", j, xs[i]);
        }
    }
    const double zs[] = {0.01, 0.3, 1.0, 1.5, 1.76, 1.85, 1.95, 1.999, 2.0, 2.2};
    for (size_t i = 0; i < sizeof zs / sizeof zs[0]; i++) {
        double j = max_jump(0, zs[i], 1, 0, 15000, h); /* x from 0 to 1.5 */
        worst = fmax(worst, j);
        if (!(j < 0.025)) {
            fail_msg("jump %g along x at z %g", j, zs[i]);
        }
    }
    printf("largest step of v_i / v_h on steps of 1e-4: %.4f\n", worst);
    /* where the momentum root itself jumps: on the fold, at x = 0.3 */
    double jump_g = 0;
    for (double z = 1.7; z < 2; z += h) {
        jump_g =
            fmax(jump_g, fabs(inflow_momentum_root(0.3, z + h) - inflow_momentum_root(0.3, z)));
    }
    assert_true(jump_g > 0.5); /* what the box is there for */
}

/* lambda_h g(mu / lambda_h, mu_z / lambda_h) grows with lambda_h (g - x g_x - z g_z > 0):
 * then lambda0 = inflow(c0 + c1 lambda0) has one root whenever c1 <= 0, as the rotor's thrust
 * has, and the trim's finite differences see a continuous lambda0. */
static void test_unique_coupled_root(void **state)
{
    (void)state;
    double worst = HUGE_VAL;
    const double e = 1e-6;
    for (double x = 0; x <= 1.6; x += 0.02) {
        for (double z = -1; z <= 3.2; z += 0.02) {
            double g = inflow_at_thrust(2, x, z, NULL);
            double gx = (inflow_at_thrust(2, x + e, z, NULL) -
                         inflow_at_thrust(2, fmax(x - e, 0), z, NULL)) /
                        (x + e - fmax(x - e, 0));
            double gz =
                (inflow_at_thrust(2, x, z + e, NULL) - inflow_at_thrust(2, x, z - e, NULL)) /
                (2 * e);
            worst = fmin(worst, g - x * gx - z * gz);
        }
    }
    printf("min of g - x g_x - z g_z: %.3f\n", worst);
    assert_true(worst > 0.5);
}

/* The rotor's lambda0 along a fine sweep of the descent rate, from climb through the box into
 * the windmill state, in hover and at low speed: continuous, and it stays positive. */
static void test_rotor_sweep_continuous(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("bo105");
    double vt = h.main.omega * h.main.radius;
    const double us[] = {0, 3, 8, 15};
    for (size_t k = 0; k < sizeof us / sizeof us[0]; k++) {
        rotor_out o;
        rotor_eval(&h.main, rho0, jt_vec3_make(us[k], 0, -5), 8 * JT_DEG, 0, 0, true, &o);
        double prev = o.lambda0, worst = 0;
        bool box = false, windmill = false;
        for (double w = -5; w <= 45; w += 0.01) {
            rotor_eval(&h.main, rho0, jt_vec3_make(us[k], 0, w), 8 * JT_DEG, 0, 0, true, &o);
            worst = fmax(worst, fabs(o.lambda0 - prev));
            prev = o.lambda0;
            assert_true(o.lambda0 > 0);
            box = box || o.state == JT_INFLOW_VORTEX_RING;
            windmill = windmill || o.state == JT_INFLOW_WINDMILL;
        }
        /* lambda0 ~ 0.05; a branch jump would be ~0.03; slopes give < 1e-3 per 1 cm/s */
        if (!(worst < 1e-3)) {
            fail_msg("u %g m/s: lambda0 jumps by %g", us[k], worst);
        }
        assert_true(box && windmill);
        (void)vt;
    }
}

/* An untwisted rotor without flapping (the tail rotor's model) is odd in (theta0, w): the
 * negative thrust branch is the mirror image. */
static void test_negative_thrust_mirror(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("puma");
    jt_rotor r = h.tail;
    r.twist = 0;
    const double ws[] = {-10, 0, 3, 8, 14, 30};
    for (size_t i = 0; i < sizeof ws / sizeof ws[0]; i++) {
        rotor_out a, b;
        rotor_eval(&r, rho0, jt_vec3_make(5, 0, ws[i]), 0.12, 0, 0, false, &a);
        rotor_eval(&r, rho0, jt_vec3_make(5, 0, -ws[i]), -0.12, 0, 0, false, &b);
        assert_close(b.lambda0, -a.lambda0, 1e-14);
        assert_close(b.ct, -a.ct, 1e-14);
        assert_int_equal(b.state, a.state);
    }
    assert_close(inflow_at_thrust(0, 0.1, 0.05, NULL), 0, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_axial_climb_and_hover),
        cmocka_unit_test(test_axial_windmill),
        cmocka_unit_test(test_axial_descent_empirical),
        cmocka_unit_test(test_glauert_forward_flight),
        cmocka_unit_test(test_continuous),
        cmocka_unit_test(test_unique_coupled_root),
        cmocka_unit_test(test_rotor_sweep_continuous),
        cmocka_unit_test(test_negative_thrust_mirror),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
