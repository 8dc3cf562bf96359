/* The trim's validity list (jt_trim.validity, jt_validity_format, `jettison trim`'s
 * "validity"): the reasons a state lies outside a model's range.
 *
 * Oracles: each flag's own definition evaluated from the trim's outputs, independently of the
 * code that sets it: negative-power from the sum of the rotors' powers; vortex-ring from the
 * hub's velocity in shaft axes against the hover induced velocity at the trimmed thrust
 * (0.2 < V_z / v_h < 2, V_x / v_h < 1); fuselage-fit-clamped from the body velocity's incidence
 * and sideslip against the data set's fuselage alpha_max; and the issue's own cases: the Puma at
 * 60 kt and 3000 ft/min "trims" with about -396 kW (-415 kW at the main rotor), now flagged;
 * level flight from hover to 160 kt, inside every model, has an empty list;
 * ground-effect-fit:height from the hub's height above the ground (from the trim's attitude)
 * against half a radius. */
#include "jt_test.h"

#include "helicopter/heli_impl.h"
#include "jettison/helicopter.h"
#include "jettison/units.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double kt = 1852.0 / 3600, fpm = 0.00508, rho0 = 1.225;

static char puma_path[1024];

static bool has(const jt_trim *t, jt_validity_id id)
{
    return (t->validity & (1u << (unsigned)id)) != 0;
}

/* The vortex-ring box from the trim's own numbers: V_z, V_x of the hub in shaft axes over
 * v_h = sqrt(T / (2 rho A)). */
static bool in_vrs_box(const jt_heli *h, const jt_trim *t)
{
    double vt = h->main.omega * h->main.radius;
    double vh = sqrt(t->thrust / (2 * rho0 * JT_PI * h->main.radius * h->main.radius));
    double z = t->mu_z * vt / vh, x = t->mu * vt / vh;
    return x < 1 && z > 0.2 && z < 2;
}

/* The same for the tail rotor: its hub velocity in its own axes (x forward, z against its
 * thrust, which points to d y for main-rotor direction d) over its v_h. */
static bool tail_in_vrs_box(const jt_heli *h, const jt_trim *t)
{
    int d = h->main.direction;
    jt_vec3 v = t->v_heli; /* no rates: every point moves with the c.g. */
    double s = t->thrust_tail > 0 ? 1 : -1;
    double vh = sqrt(fabs(t->thrust_tail) / (2 * rho0 * JT_PI * h->tail.radius * h->tail.radius));
    double z = s * (-v.y * d) / vh, x = hypot(v.x, v.z) / vh;
    return x < 1 && z > 0.2 && z < 2;
}

/* A trim over a ground with the main rotor's hub near z_over_r radii above it: the flag's own
 * definition, the hub's height from the trim's attitude below half a radius. */
static jt_trim check_ground(const jt_heli *h, double V, double z_over_r)
{
    double H = z_over_r * h->main.radius + h->main.hub_heli.z;
    jt_flight f = {.V = V, .density = rho0, .ground = true, .height = H};
    jt_trim t;
    jt_error err = {0};
    assert_int_equal(jt_trim_solve(h, &f, NULL, &t, &err), JT_OK);
    jt_quat q = jt_quat_from_euler321(t.psi, t.x.theta, t.x.phi);
    double z = H - jt_quat_rotate(q, h->main.hub_heli).z;
    assert_int_equal(has(&t, JT_VALIDITY_GROUND_EFFECT), z < 0.5 * h->main.radius);
    return t;
}

/* Each flag against its definition over a grid of speeds, descent rates and sideslips. */
static void check_definitions(const jt_heli *h, const jt_trim *t)
{
    assert_int_equal(has(t, JT_VALIDITY_NEGATIVE_POWER), t->power_main + t->power_tail < 0);
    assert_int_equal(has(t, JT_VALIDITY_VORTEX_RING), in_vrs_box(h, t));
    assert_int_equal(has(t, JT_VALIDITY_TAIL_VORTEX_RING), tail_in_vrs_box(h, t));
    assert_int_equal(has(t, JT_VALIDITY_VORTEX_RING), t->inflow == JT_INFLOW_VORTEX_RING);
    double vv = jt_vec3_norm(t->v_heli);
    if (vv > 0) {
        double alpha = atan2(t->v_heli.z, t->v_heli.x), beta = asin(t->v_heli.y / vv);
        assert_int_equal(has(t, JT_VALIDITY_FUSELAGE_ALPHA), fabs(alpha) > h->fus_alpha_max);
        assert_int_equal(has(t, JT_VALIDITY_FUSELAGE_BETA), fabs(beta) > h->fus_alpha_max);
    }
}

static void test_flags_by_definition(void **state)
{
    (void)state;
    const char *names[] = {"puma", "bo105"};
    int seen[JT_VALIDITY_COUNT] = {0};
    for (int k = 0; k < 2; k++) {
        jt_heli h = jt_test_load_heli(names[k]);
        for (double v = 0; v <= 120; v += 30) {
            for (double r = -2000; r <= 4000; r += 1500) {
                for (double s = 0; s <= 24; s += 12) {
                    jt_trim t = jt_test_trim(&h, v * kt, r * fpm, s * JT_DEG, rho0, 0);
                    check_definitions(&h, &t);
                    for (int id = 0; id < JT_VALIDITY_COUNT; id++) {
                        seen[id] += has(&t, (jt_validity_id)id);
                    }
                }
            }
        }
        for (double v = 0; v <= 40; v += 20) {
            for (double z = 0.4; z < 1.6; z += 0.2) {
                if (z * h.main.radius + h.main.hub_heli.z < 0.2) {
                    continue; /* the c.g. would be at or below the ground */
                }
                jt_trim t = check_ground(&h, v * kt, z);
                check_definitions(&h, &t);
                for (int id = 0; id < JT_VALIDITY_COUNT; id++) {
                    seen[id] += has(&t, (jt_validity_id)id);
                }
            }
        }
        /* wind into the tail rotor's wake side at low speed: the tail rotor's vortex ring
         * (right sideslip for the clockwise Puma, left for the Bo105) */
        jt_trim t = jt_test_trim(&h, 15 * kt, 0, -h.main.direction * 45 * JT_DEG, rho0, 0);
        check_definitions(&h, &t);
        assert_true(has(&t, JT_VALIDITY_TAIL_VORTEX_RING));
        seen[JT_VALIDITY_TAIL_VORTEX_RING]++;
    }
    for (int id = 0; id < JT_VALIDITY_COUNT; id++) {
        /* pull-up-arc and fuselage-field:inside are the drop's, over a flight
           (test_drop_manoeuvre, test_drop_panel), never a trim's */
        bool drops = id == JT_VALIDITY_PULL_UP_ARC || id == JT_VALIDITY_FIELD_INSIDE;
        assert_true(!drops || seen[id] == 0);
        if (seen[id] == 0 && !drops) {
            fail_msg("no state on the grid raised %s", jt_validity_name(id));
        }
    }
}

/* The issue's case: the Puma at 60 kt and 3000 ft/min needs -396 kW (-415 kW at the main
 * rotor): beyond autorotation, flagged; the flow goes up through the disc while v_i stays
 * down, the wake leaving above the disc (chi > 90 deg). */
static void test_puma_steep_descent(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("puma");
    jt_trim t = jt_test_trim(&h, 60 * kt, 3000 * fpm, 0, rho0, 0);
    printf("Puma 60 kt 3000 ft/min: power %.1f kW (main %.1f), v_i %.3f m/s, flow through the "
           "disc %.3f m/s, chi %.2f deg, %s\n",
           t.power / 1e3, t.power_main / 1e3, t.v_i, t.v_flow, t.chi / JT_DEG,
           jt_inflow_state_name(t.inflow));
    assert_close(t.power / 1e3, -396, 2);
    assert_close(t.power_main / 1e3, -415, 2);
    assert_true(has(&t, JT_VALIDITY_NEGATIVE_POWER));
    assert_int_equal(t.inflow, JT_INFLOW_WINDMILL);
    assert_true(t.v_i > 0 && t.v_flow < 0 && t.chi > JT_PI / 2);
    double vt = h.main.omega * h.main.radius;
    assert_close(t.v_flow, (t.lambda0 - t.mu_z) * vt, 1e-12);
    assert_false(has(&t, JT_VALIDITY_VORTEX_RING)); /* 60 kt: V_x = 2.7 v_h */
}

/* A hover descent at 1500 ft/min (7.6 m/s, 0.67 v_h for the Puma) is deep in the vortex-ring
 * state; so is 10 kt at 2500 ft/min. */
static void test_vortex_ring_states(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("puma");
    const double cases[][2] = {{0, 1500}, {10, 2500}, {5, 3500}};
    for (int i = 0; i < 3; i++) {
        jt_trim t = jt_test_trim(&h, cases[i][0] * kt, cases[i][1] * fpm, 0, rho0, 0);
        assert_true(has(&t, JT_VALIDITY_VORTEX_RING));
        assert_int_equal(t.inflow, JT_INFLOW_VORTEX_RING);
        assert_true(t.iterations < 20);
    }
    /* slow descent, 300 ft/min (0.13 v_h): before the onset */
    jt_trim t = jt_test_trim(&h, 0, 300 * fpm, 0, rho0, 0);
    assert_false(has(&t, JT_VALIDITY_VORTEX_RING));
    assert_int_equal(t.inflow, JT_INFLOW_NORMAL);
}

/* Level flight inside every model's range: an empty list, hover to 160 kt, both data sets. */
static void test_level_flight_empty(void **state)
{
    (void)state;
    const char *names[] = {"puma", "bo105"};
    for (int k = 0; k < 2; k++) {
        jt_heli h = jt_test_load_heli(names[k]);
        for (double v = 0; v <= 160; v += 20) {
            jt_trim t = jt_test_trim(&h, v * kt, 0, 0, rho0, 0);
            if (t.validity != 0) {
                char b[256];
                jt_validity_format(t.validity, b, sizeof b);
                fail_msg("%s at %g kt: %s", names[k], v, b);
            }
        }
        jt_trim t = jt_test_trim(&h, 80 * kt, 0, 0, rho0, 0);
        assert_int_equal(t.validity, 0);
        assert_int_equal(t.inflow, JT_INFLOW_NORMAL);
    }
}

/* Sideslip beyond the fits' 20 deg holds the Y and N fits (and the fin's lift curve); a
 * 4000 ft/min descent at 40 kt (flight path 44 deg) the X, Z, M fits and the tailplane. */
static void test_clamped_fits(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("puma");
    jt_trim t = jt_test_trim(&h, 60 * kt, 0, 25 * JT_DEG, rho0, 0);
    assert_true(has(&t, JT_VALIDITY_FUSELAGE_BETA));
    assert_false(has(&t, JT_VALIDITY_FUSELAGE_ALPHA));
    assert_true(has(&t, JT_VALIDITY_FIN));
    t = jt_test_trim(&h, 40 * kt, 4000 * fpm, 0, rho0, 0);
    assert_true(has(&t, JT_VALIDITY_FUSELAGE_ALPHA));
    assert_true(has(&t, JT_VALIDITY_TAILPLANE));
    assert_false(has(&t, JT_VALIDITY_FUSELAGE_BETA));
    /* a state beyond a fit still trims: the residual is the trim's */
    assert_true(t.force_residual <= 1e-6 * h.mass * h.gravity);
}

static void test_names_and_format(void **state)
{
    (void)state;
    assert_string_equal(jt_validity_name(JT_VALIDITY_NEGATIVE_POWER), "negative-power");
    assert_string_equal(jt_validity_name(JT_VALIDITY_VORTEX_RING), "vortex-ring");
    assert_string_equal(jt_validity_name(JT_VALIDITY_FUSELAGE_ALPHA), "fuselage-fit-clamped:alpha");
    assert_string_equal(jt_validity_name(JT_VALIDITY_FUSELAGE_BETA), "fuselage-fit-clamped:beta");
    assert_null(jt_validity_name(-1));
    assert_null(jt_validity_name(JT_VALIDITY_COUNT));
    assert_string_equal(jt_inflow_state_name(JT_INFLOW_WINDMILL), "windmill-brake");
    assert_string_equal(jt_inflow_state_name((jt_inflow_state)7), "unknown");
    char b[128];
    assert_int_equal(jt_validity_format(0, b, sizeof b), 0);
    assert_string_equal(b, "");
    unsigned f = (1u << JT_VALIDITY_NEGATIVE_POWER) | (1u << JT_VALIDITY_FUSELAGE_ALPHA);
    size_t n = jt_validity_format(f, b, sizeof b);
    assert_string_equal(b, "negative-power, fuselage-fit-clamped:alpha");
    assert_int_equal(n, strlen(b));
    char small[10];
    assert_int_equal(jt_validity_format(f, small, sizeof small), n); /* as snprintf */
    assert_string_equal(small, "negative-");
    assert_int_equal(jt_validity_format(f, NULL, 0), n);
    /* every name once, in list order */
    size_t all = jt_validity_format(~0u, NULL, 0);
    char *every = malloc(all + 1);
    assert_non_null(every);
    jt_validity_format(~0u, every, all + 1);
    for (int id = 0; id < JT_VALIDITY_COUNT; id++) {
        assert_non_null(strstr(every, jt_validity_name(id)));
    }
    free(every);
}

/* `jettison trim --json` carries "validity" (a list of names) and "inflow"; the text a line. */
static void test_cli(void **state)
{
    (void)state;
    jt_test_output r = jt_test_cli("trim", puma_path, "--V", "60kt", "--R", "3000", "--json", NULL);
    assert_int_equal(r.code, 0); /* a flagged trim is still a trim */
    assert_non_null(strstr(r.out, "\"validity\": [\"negative-power\", "));
    assert_non_null(strstr(r.out, "\"inflow\": \"windmill-brake\""));
    assert_true(jt_test_json_number(r.out, "v_flow") < 0);
    jt_test_output_free(&r);
    r = jt_test_cli("trim", puma_path, "--V", "80kt", "--json", NULL);
    assert_int_equal(r.code, 0);
    assert_non_null(strstr(r.out, "\"validity\": []"));
    assert_non_null(strstr(r.out, "\"inflow\": \"normal\""));
    jt_test_output_free(&r);
    r = jt_test_cli("trim", puma_path, "--V", "0", "--R", "1500", NULL);
    assert_int_equal(r.code, 0);
    assert_non_null(strstr(r.out, "validity   vortex-ring, "));
    jt_test_output_free(&r);
    r = jt_test_cli("trim", puma_path, "--V", "80kt", NULL);
    assert_non_null(strstr(r.out, "validity   within every model's range"));
    jt_test_output_free(&r);
}

int main(void)
{
    snprintf(puma_path, sizeof puma_path, "%s/../data/helicopters/puma.yaml", JT_TESTS_DIR);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_flags_by_definition),
        cmocka_unit_test(test_puma_steep_descent),
        cmocka_unit_test(test_vortex_ring_states),
        cmocka_unit_test(test_level_flight_empty),
        cmocka_unit_test(test_clamped_fits),
        cmocka_unit_test(test_names_and_format),
        cmocka_unit_test(test_cli),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
