/* The Level-1 trim against its references.
 *
 * Oracles: (1) Padfield's flight-test and Helisim figures and an independent uniform-inflow
 * trim of the same Bo105 data, read from tests/data/helicopter-data/README.md
 * ("Verification targets"); (2) momentum theory, v_i = sqrt(T / (2 rho A)) in hover;
 * (3) Padfield's closed-form thrust coefficient (§3.2.1, hub axes, no rates), which
 * the numerical blade-element integration must reproduce to round-off; (4) mirror symmetry: a
 * clockwise copy of the Bo105 with its lateral data mirrored trims to the mirror image;
 * (5) the residual itself: every trim is re-evaluated and its forces and moments must vanish. */
#include "jt_test.h"

#include "helicopter/heli_impl.h"
#include "jettison/helicopter.h"
#include "jettison/units.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double kt = 1852.0 / 3600, fpm = 0.00508, rho0 = 1.225;

/* strtod that also reads the typographic minus U+2212 of the README */
static double read_number(const char *p, char **end)
{
    while (*p == ' ') {
        p++;
    }
    if (strncmp(p, "\xe2\x88\x92", 3) == 0) {
        return -strtod(p + 3, end);
    }
    return strtod(p, end);
}

/* Parses "x → y, x → y, ..." after the row label of a README table line into pairs. */
static int readme_points(const char *label, double *x, double *y, int max)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/helicopter-data/README.md", JT_TEST_DATA_DIR);
    char *text = jt_test_read_file(path);
    assert_non_null(text);
    char *p = strstr(text, label);
    if (p == NULL) {
        fail_msg("README has no row '%s'", label);
    }
    p += strlen(label);
    char *eol = strchr(p, '\n');
    int n = 0;
    while (n < max && p < eol) {
        char *end;
        x[n] = read_number(p, &end);
        char *arrow = strstr(end, "\xe2\x86\x92"); /* U+2192 RIGHTWARDS ARROW */
        if (end == p || arrow == NULL || arrow > eol) {
            break;
        }
        y[n] = read_number(arrow + 3, &end);
        n++;
        p = strchr(end, ',');
        if (p == NULL || p > eol) {
            break;
        }
        p++;
    }
    free(text);
    return n;
}

/* README "Verification targets", Bo105 rows "collective θ0" and "pitch attitude Θ" (Padfield
 * Figs 4.6a, 4.10, flight test). Pitch attitude is met within 1 deg everywhere; collective within
 * 0.5 deg up to 60 kt. Above, uniform inflow with these data gives 0.8 deg (81 kt) and 1.5 deg
 * (100 kt) too little collective, as does the README's independent trim (13.02 deg at 100 kt):
 * a known gap of the model (docs/helicopter.md), asserted at its size so a change shows. */
static void test_bo105_flight_test(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("bo105");
    double x[16], y[16];
    int n = readme_points("| collective θ0 |", x, y, 16);
    assert_int_equal(n, 7);
    for (int i = 0; i < n; i++) {
        jt_trim t = jt_test_trim(&h, x[i] * kt, 0, 0, rho0, 0);
        double tol = x[i] <= 60 ? 0.5 : 1.6;
        assert_close(t.x.theta0 / JT_DEG, y[i], tol);
    }
    n = readme_points("| pitch attitude Θ |", x, y, 16);
    assert_int_equal(n, 4);
    for (int i = 0; i < n; i++) {
        jt_trim t = jt_test_trim(&h, x[i] * kt, 0, 0, rho0, 0);
        assert_close(t.x.theta / JT_DEG, y[i], 1.0);
    }
}

/* README, "An independent uniform-inflow trim of the Bo105 with the data above ... gave: 0 kt
 * θ0 14.19°, Θ 2.1°, v_i 10.78 m/s; 40 kt 12.26°, 1.1°, 5.40 m/s; 80 kt 12.22°, −1.8°, 2.78 m/s;
 * 100 kt 13.02°, −4.0°, 2.25 m/s": the same model class on the same data, so tight. */
static void test_bo105_independent_trim(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("bo105");
    static const double ref[4][4] = {{0, 14.19, 2.1, 10.78},
                                     {40, 12.26, 1.1, 5.40},
                                     {80, 12.22, -1.8, 2.78},
                                     {100, 13.02, -4.0, 2.25}};
    for (int i = 0; i < 4; i++) {
        jt_trim t = jt_test_trim(&h, ref[i][0] * kt, 0, 0, rho0, 0);
        assert_close(t.x.theta0 / JT_DEG, ref[i][1], 0.05);
        assert_close(t.x.theta / JT_DEG, ref[i][2], 0.1);
        assert_close(t.v_i, ref[i][3], 0.02);
    }
}

/* README: "Uniform inflow leaves lateral cyclic near 0.1°; a Pitt–Peters longitudinal inflow
 * gradient λ1c = λ0 (15π/32) tan(χ/2) restores most of its hump" (flight test, README row
 * "lateral cyclic θ1c": 25 kt 2.85, 40 kt 2.35, 61 kt 1.71, 100 kt 1.15 deg). */
static void test_bo105_inflow_gradient(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("bo105"), g = h;
    g.main.inflow_gradient = true;
    const double v[4] = {25, 40, 61, 100}, ft[4] = {2.85, 2.35, 1.71, 1.15};
    for (int i = 0; i < 4; i++) {
        jt_trim a = jt_test_trim(&h, v[i] * kt, 0, 0, rho0, 0),
                b = jt_test_trim(&g, v[i] * kt, 0, 0, rho0, 0);
        assert_true(fabs(a.x.theta1c / JT_DEG) < 0.2);
        assert_true(b.x.theta1c / JT_DEG > 0.5 * ft[i]); /* most of the hump */
        assert_true(b.x.theta1c / JT_DEG < ft[i]);
        assert_close(b.x.theta0, a.x.theta0, 0.05 * JT_DEG); /* the rest is unchanged */
        assert_close(b.x.theta, a.x.theta, 0.05 * JT_DEG);
    }
    jt_trim hover = jt_test_trim(&g, 0, 0, 0, rho0, 0); /* no gradient in hover (chi = 0) */
    assert_close(hover.x.theta1c, jt_test_trim(&h, 0, 0, 0, rho0, 0).x.theta1c, 1e-9);
}

/* README: "Puma longitudinal flapping β1c (Padfield Fig 4.7): −3.30° at 3 kt, −3.25° at 40 kt,
 * −3.15° at 86 kt, ..." and "Puma hover: β1c −3.30°, v_i 11.45 m/s". Above 100 kt the model
 * departs (−2.4 deg at 123 kt against −2.76; docs/helicopter.md). */
static void test_puma_flapping(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("puma");
    jt_trim t = jt_test_trim(&h, 0, 0, 0, rho0, 0);
    assert_close(t.beta1c / JT_DEG, -3.30, 0.05);
    assert_close(t.v_i, 11.45, 0.02);
    static const double fig[3][2] = {{3, -3.30}, {40, -3.25}, {86, -3.15}};
    for (int i = 0; i < 3; i++) {
        t = jt_test_trim(&h, fig[i][0] * kt, 0, 0, rho0, 0);
        assert_close(t.beta1c / JT_DEG, fig[i][1], 0.15);
    }
}

/* Momentum theory in hover: v_i = sqrt(T / (2 rho A)) exactly for uniform inflow. */
static void test_hover_momentum(void **state)
{
    (void)state;
    const char *names[] = {"bo105", "puma"};
    for (int k = 0; k < 2; k++) {
        jt_heli h = jt_test_load_heli(names[k]);
        for (double rho = 0.8; rho <= 1.3; rho += 0.2125) {
            jt_trim t = jt_test_trim(&h, 0, 0, 0, rho, 0);
            double area = JT_PI * h.main.radius * h.main.radius;
            assert_close(t.v_i, sqrt(t.thrust / (2 * rho * area)), 1e-9 * t.v_i);
            assert_close(t.chi, 0, 1e-12);
            /* the thrust carries the weight less the (small) tail-rotor and tilt terms */
            assert_close(t.thrust, h.mass * h.gravity, 0.01 * h.mass * h.gravity);
        }
    }
}

/* Padfield's closed-form CT in hub axes with zero rates:
 * CT = (a0 s / 2) [theta0 (1/3 + mu^2/2) + mu theta1s / 2 + (mu_z - lambda0) / 2 +
 *                  theta_tw (1 + mu^2) / 4], independent of the flapping. */
static void test_thrust_closed_form(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("bo105");
    const jt_rotor *r = &h.main;
    double s = r->blades * r->chord / (JT_PI * r->radius), vt = r->omega * r->radius;
    const double cases[4][5] = {{0, 0, 0.2, 0, 0},
                                {0.1, 0.01, 0.21, -0.02, 0.01},
                                {0.3, -0.02, 0.25, -0.05, 0.03},
                                {0.45, 0.03, 0.3, -0.1, -0.02}};
    for (int d = -1; d <= 1; d += 2) {
        jt_rotor rr = *r;
        rr.direction = d;
        for (int i = 0; i < 4; i++) {
            double mu = cases[i][0], muz = cases[i][1];
            rotor_out o;
            rotor_eval(&rr, rho0, jt_vec3_make(mu * vt, 0, muz * vt), cases[i][2], cases[i][3],
                       cases[i][4], true, &o);
            double ct = 0.5 * r->lift_slope * s *
                        (cases[i][2] * (1.0 / 3 + mu * mu / 2) + mu * cases[i][3] / 2 +
                         (muz - o.lambda0) / 2 + r->twist * (1 + mu * mu) / 4);
            assert_close(o.ct, ct, 1e-12);
            /* Glauert's relation holds at the lambda0 found */
            assert_close(o.lambda0, o.ct / (2 * sqrt(mu * mu + pow(o.lambda0 - muz, 2))), 1e-12);
        }
    }
}

static void check_trimmed(const jt_heli *h, const jt_trim *t, double V, double S)
{
    double w = h->mass * h->gravity;
    assert_true(t->force_residual <= 1e-6 * w);
    assert_true(t->moment_residual <= 1e-6 * w * h->main.radius);
    double v = jt_vec3_norm(t->v_heli);
    if (V > 0) { /* sideslip has no meaning in vertical flight */
        assert_close(asin(t->v_heli.y / v), S, 1e-9);
    }
}

/* Hover to V_max (Bo105 150 kt, Puma 160 kt: beyond their VNE) in level flight, climb and
 * descent at 1000 ft/min and sideslip +-10 deg, each speed continued from the previous. */
static void test_envelope_converges(void **state)
{
    (void)state;
    const char *names[] = {"bo105", "puma"};
    const double vmax[] = {150, 160};
    const double rs[5][2] = {{0, 0}, {1000, 0}, {-1000, 0}, {0, 10}, {0, -10}};
    for (int k = 0; k < 2; k++) {
        jt_heli h = jt_test_load_heli(names[k]);
        for (int c = 0; c < 5; c++) {
            jt_flight f[17];
            int n = 0;
            for (double v = 0; v <= vmax[k] + 1e-9; v += 10) {
                f[n++] = (jt_flight){
                    .V = v * kt, .R = rs[c][0] * fpm, .S = rs[c][1] * JT_DEG, .density = rho0};
            }
            jt_trim t[17];
            jt_error err = {0};
            jt_status st = jt_trim_sweep(&h, f, n, NULL, t, &err);
            if (st != JT_OK) {
                fail_msg("%s", err.message);
            }
            for (int i = 0; i < n; i++) {
                check_trimmed(&h, &t[i], f[i].V, f[i].S);
                assert_true(t[i].iterations < 20);
            }
        }
    }
}

/* A clockwise mirror image of the Bo105 (lateral fits mirrored: Y(b) -> -Y(-b), N likewise)
 * trims at -S to the same controls, pitch and flapping, with roll, heading and sideslip
 * mirrored. */
static void test_rotation_mirror(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("bo105"), m = h;
    m.main.direction = -1;
    for (int i = 0; i < 4; i += 2) {
        m.fus_y[i] = -h.fus_y[i];
        m.fus_n[i] = -h.fus_n[i];
    }
    const double speeds[3] = {0, 60, 120}, slips[2] = {0, 8};
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 2; j++) {
            jt_trim a = jt_test_trim(&h, speeds[i] * kt, 2, slips[j] * JT_DEG, rho0, 0);
            jt_trim b = jt_test_trim(&m, speeds[i] * kt, 2, -slips[j] * JT_DEG, rho0, 0);
            assert_close(b.x.theta0, a.x.theta0, 1e-7);
            assert_close(b.x.theta1s, a.x.theta1s, 1e-7);
            assert_close(b.x.theta1c, a.x.theta1c, 1e-7);
            assert_close(b.x.theta0t, a.x.theta0t, 1e-7);
            assert_close(b.x.theta, a.x.theta, 1e-7);
            assert_close(b.x.phi, -a.x.phi, 1e-7);
            assert_close(b.psi, -a.psi, 1e-7);
            assert_close(b.beta1c, a.beta1c, 1e-7);
            assert_close(b.beta1s, a.beta1s, 1e-7);
            assert_close(b.v_heli.y, -a.v_heli.y, 1e-6);
        }
    }
}

/* 300 kt is far beyond any trim of the Bo105: the error is numeric and names the residual,
 * its size and the flight state. */
static void test_no_trim_names_residual(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("bo105");
    jt_flight f = {.V = 300 * kt, .R = 0, .S = 0, .density = rho0};
    jt_trim t;
    jt_error err = {0};
    assert_int_equal(jt_trim_solve(&h, &f, NULL, &t, &err), JT_ERR_NUMERIC);
    assert_non_null(strstr(err.message, "residual"));
    assert_true(strstr(err.message, " N ") != NULL || strstr(err.message, " N m ") != NULL);
    assert_non_null(strstr(err.message, "300 kt"));
    /* and a bad state is an input error */
    f.density = -1;
    assert_int_equal(jt_trim_solve(&h, &f, NULL, &t, &err), JT_ERR_INPUT);
}

/* The c.g. velocity follows the flight state: |v| = sqrt(V^2 + R^2) and the descent rate is
 * the ground-axis vertical component. */
static void test_velocity_state(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("puma");
    jt_trim t = jt_test_trim(&h, 70 * kt, 3, 5 * JT_DEG, 1.0, 0);
    assert_close(jt_vec3_norm(t.v_heli), hypot(70 * kt, 3), 1e-9);
    jt_mat3 ned_from_heli = jt_quat_to_mat3(jt_quat_from_euler321(t.psi, t.x.theta, t.x.phi));
    jt_vec3 v_ned = jt_mat3_apply(ned_from_heli, t.v_heli);
    assert_close(v_ned.x, 70 * kt, 1e-9);
    assert_close(v_ned.y, 0, 1e-9);
    assert_close(v_ned.z, 3, 1e-9);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bo105_flight_test),  cmocka_unit_test(test_bo105_independent_trim),
        cmocka_unit_test(test_puma_flapping),      cmocka_unit_test(test_hover_momentum),
        cmocka_unit_test(test_thrust_closed_form), cmocka_unit_test(test_envelope_converges),
        cmocka_unit_test(test_rotation_mirror),    cmocka_unit_test(test_no_trim_names_residual),
        cmocka_unit_test(test_velocity_state),     cmocka_unit_test(test_bo105_inflow_gradient),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
