/* Power-off flight: jt_trim_autorotation and `jettison trim --autorotation`.
 *
 * Oracles: (1) the definition: at the rate of descent found the trim converges and the rotors'
 * total shaft power is zero (0 to 1e-4 of the ideal hover power W v_h, on the powered side, so
 * not negative-power), and changes sign across it; a fresh trim at that rate gives the same
 * power; (2) the energy method (a steady descent at R gives the rotors W R: the
 * weight's power replaces the engine's): R = P_level / W within 8 % at 40 to 100 kt, where the
 * descent's small change of induced and fuselage power is all that differs; (3) published
 * autorotative descent rates of medium helicopters, 1500-2500 ft/min at their best-glide speeds:
 * the Puma's at 60 and 80 kt in that range (the model has no accessory or transmission losses, so
 * the low end); (4) vertical autorotation in the turbulent-wake state, 1.6-2.0 v_h (Leishman's fit
 * over kappa reaches ideal autorotation, v_i = V_d, at 1.73 v_h; profile power adds to it), flagged
 * vortex-ring; (5) no root when the power cannot reach zero within -v_h..4 v_h (a rotor with 12.5
 * times the profile drag): the error names the powers at the ends. */
#include "jt_test.h"

#include "jettison/helicopter.h"
#include "jettison/units.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double kt = 1852.0 / 3600, fpm = 0.00508, rho0 = 1.225;
static char puma_path[1024];

static double power_at(const jt_heli *h, double V, double R)
{
    return jt_test_trim(h, V, R, 0, rho0, 0).power;
}

static double autorotation(const jt_heli *h, double V, jt_trim *t)
{
    jt_flight f = {.V = V, .R = 0, .S = 0, .density = rho0};
    jt_error err = {0};
    double R = NAN;
    if (jt_trim_autorotation(h, &f, NULL, &R, t, &err) != JT_OK) {
        fail_msg("%s", err.message);
    }
    return R;
}

static void test_definition_and_energy(void **state)
{
    (void)state;
    const char *names[] = {"puma", "bo105"};
    for (int k = 0; k < 2; k++) {
        jt_heli h = jt_test_load_heli(names[k]);
        double w = h.mass * h.gravity;
        double vh = sqrt(w / (2 * rho0 * JT_PI * h.main.radius * h.main.radius));
        double p_hover = power_at(&h, 0, 0);
        for (double v = 40; v <= 120; v += 20) {
            jt_trim t;
            double R = autorotation(&h, v * kt, &t);
            double p_level = power_at(&h, v * kt, 0);
            printf("%s %3.0f kt: R %.3f m/s (%4.0f ft/min), P_level / W %.3f m/s, power %.1f W "
                   "(%.1e of hover), main %.1f kW\n",
                   h.name, v, R, R / fpm, p_level / w, t.power, t.power / p_hover,
                   t.power_main / 1e3);
            assert_true(t.power >= 0 && t.power <= 1e-4 * w * vh);
            assert_true(t.power <= 1e-3 * p_hover);
            assert_true(t.power_main < 0); /* it drives the tail rotor */
            assert_false(t.validity & (1u << JT_VALIDITY_NEGATIVE_POWER));
            assert_true(t.force_residual <= 1e-6 * w);
            assert_true(t.moment_residual <= 1e-6 * w * h.main.radius);
            /* the trim is of that state: its vertical speed is R */
            jt_mat3 ned_from_heli =
                jt_quat_to_mat3(jt_quat_from_euler321(t.psi, t.x.theta, t.x.phi));
            assert_close(jt_mat3_apply(ned_from_heli, t.v_heli).z, R, 1e-9);
            /* a sign change across it, and a fresh trim there agrees */
            assert_true(power_at(&h, v * kt, R - 0.05) > 0);
            assert_true(power_at(&h, v * kt, R + 0.05) < 0);
            assert_close(power_at(&h, v * kt, R), t.power, 1e-4 * w * vh);
            if (v <= 100) {
                assert_close(R, p_level / w, 0.08 * R); /* measured: 0.4 to 5.8 % */
            }
        }
    }
}

/* Published medium-helicopter autorotation: 1500-2500 ft/min at best glide. */
static void test_puma_plausible(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("puma");
    jt_trim t;
    double r60 = autorotation(&h, 60 * kt, &t) / fpm, r80 = autorotation(&h, 80 * kt, &t) / fpm;
    assert_true(r60 > 1500 && r60 < 2500);
    assert_true(r80 > 1500 && r80 < 2500);
    assert_int_equal(t.validity, 0); /* inside every model at 80 kt */
    double r0 = autorotation(&h, 0, &t);
    double vh = sqrt(h.mass * h.gravity / (2 * rho0 * JT_PI * h.main.radius * h.main.radius));
    printf("Puma: 60 kt %.0f, 80 kt %.0f ft/min; vertical %.3f m/s = %.3f v_h\n", r60, r80, r0,
           r0 / vh);
    assert_true(r0 / vh > 1.6 && r0 / vh < 2.0);
    assert_true(t.validity & (1u << JT_VALIDITY_VORTEX_RING));
    assert_int_equal(t.inflow, JT_INFLOW_VORTEX_RING);
}

static void test_errors(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("puma");
    h.main.delta0 *= 12.5; /* 0.1: profile power beyond what a 4 v_h descent gives back */
    jt_flight f = {.V = 60 * kt, .R = 0, .S = 0, .density = rho0};
    jt_trim t;
    double R = 0;
    jt_error err = {0};
    jt_status st = jt_trim_autorotation(&h, &f, NULL, &R, &t, &err);
    jt_test_assert_error(
        st, &err, .status = JT_ERR_NUMERIC,
        .message = {"no power-off rate of descent", "kW at R 0 m/s", "-v_h to 4 v_h"});
    f.density = 0;
    st = jt_trim_autorotation(&h, &f, NULL, &R, &t, &err);
    jt_test_assert_error(st, &err, .status = JT_ERR_INPUT, .message = {"density"});
}

static void test_cli(void **state)
{
    (void)state;
    jt_test_output r =
        jt_test_cli("trim", puma_path, "--V", "60kt", "--autorotation", "--json", NULL);
    assert_int_equal(r.code, 0);
    jt_heli h = jt_test_load_heli("puma");
    jt_flight f = {
        .V = 60 * kt, .R = 0, .S = 0, .density = jt_test_json_number(r.out, "density")}; /* ISA's */
    jt_trim t;
    jt_error err = {0};
    double R = NAN;
    assert_int_equal(jt_trim_autorotation(&h, &f, NULL, &R, &t, &err), JT_OK);
    assert_close(jt_test_json_number(r.out, "R"), R, 1e-12);
    assert_close(jt_test_json_number(r.out, "power"), t.power, 1e-9);
    assert_non_null(strstr(r.out, "\"autorotation\": true"));
    assert_non_null(strstr(r.out, "\"validity\": []"));
    jt_test_output_free(&r);
    r = jt_test_cli("trim", puma_path, "--V", "60kt", "--autorotation", NULL);
    assert_int_equal(r.code, 0);
    assert_non_null(strstr(r.out, "autorot.   R 8.0"));
    jt_test_output_free(&r);
    /* --R and --autorotation contradict each other */
    r = jt_test_cli("trim", puma_path, "--V", "60kt", "--R", "500", "--autorotation", NULL);
    assert_int_equal(r.code, 2);
    assert_non_null(strstr(r.err, "give no --R"));
    jt_test_output_free(&r);
    /* a trim table gives no power */
    char dir[512], table[1024], path[1024];
    jt_test_mkdtemp(dir, sizeof dir);
    jt_test_write_in(dir, "t.csv", "V,R,S,dT,A,theta,phi,vi,chi\n0,0,0,0,0,0.05,0,10,0\n", NULL,
                     table, sizeof table);
    jt_test_write_in(dir, "case.yaml", "helicopter: {trim_table: t.csv}\n", NULL, path,
                     sizeof path);
    r = jt_test_cli("trim", path, "--V", "0", "--autorotation", NULL);
    assert_int_equal(r.code, 2);
    assert_non_null(strstr(r.err, "t.csv"));
    assert_non_null(strstr(r.err, "gives no power"));
    jt_test_output_free(&r);
    jt_test_rmtree(dir);
}

int main(void)
{
    snprintf(puma_path, sizeof puma_path, "%s/../data/helicopters/puma.yaml", JT_TESTS_DIR);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_definition_and_energy),
        cmocka_unit_test(test_puma_plausible),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_cli),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
