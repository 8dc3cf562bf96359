/* Imported trim tables.
 *
 * Oracle: a table whose outputs are multilinear functions of the inputs, which multilinear
 * interpolation must reproduce exactly everywhere inside (and at the nodes in any case); unit
 * conversion of the header against hand-converted values; damaged tables each with the error
 * they must give. */
#include "jt_test.h"

#include "jettison/helicopter.h"
#include "jettison/units.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double kt = 1852.0 / 3600, deg = JT_PI / 180;

/* multilinear in (V, R, A): exact under multilinear interpolation */
static double f_theta(double v, double r, double a)
{
    return 0.01 + 0.002 * v - 0.003 * r + 1e-5 * a + 1e-4 * v * r;
}
static double f_vi(double v, double r, double a)
{
    return 10 - 0.1 * v + 0.2 * r - 1e-4 * a * v / 40;
}

static char dir[512];

static int setup(void **state)
{
    (void)state;
    jt_test_mkdtemp(dir, sizeof dir);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    jt_test_rmtree(dir);
    return 0;
}

/* V in kt in the header, theta and phi in degrees, chi in radians (no unit) */
static void write_table(const char *path, bool drop_row)
{
    const double vs[3] = {0, 40, 80}, rs[2] = {-5, 5}, as[2] = {0, 1000};
    size_t cap = 1 << 16;
    char *text = malloc(cap);
    size_t n = (size_t)snprintf(text, cap,
                                "# from our tool\nV [kt],R,S [deg],dT,A [m],"
                                "theta [deg],phi [deg],vi,chi,theta0 [deg]\n");
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 2; j++) {
            for (int k = 0; k < 2; k++) {
                if (drop_row && i == 1 && j == 1 && k == 0) {
                    continue;
                }
                double v = vs[i] * kt, r = rs[j], a = as[k];
                n += (size_t)snprintf(text + n, cap - n,
                                      "%.17g,%.17g,0,0,%.17g,%.17g,%.17g,%.17g,"
                                      "%.17g,%.17g\n",
                                      vs[i], r, a, f_theta(v, r, a) / deg, -f_theta(v, r, a) / deg,
                                      f_vi(v, r, a), 0.1 * v, 12.0 + v / 10);
            }
        }
    }
    jt_test_write_file(path, text);
    free(text);
}

static jt_trim_table *load(const char *path, jt_error *err, jt_status want)
{
    jt_units *u = NULL;
    assert_int_equal(jt_units_create(&u, err), JT_OK);
    jt_trim_table *t = NULL;
    jt_status st = jt_trim_table_load(path, u, &t, err);
    jt_units_destroy(u);
    if (st != want) {
        fail_msg("status %d, expected %d: %s", st, want, err->message);
    }
    return t;
}

static void test_nodes_and_between(void **state)
{
    (void)state;
    char path[600];
    snprintf(path, sizeof path, "%s/trims.csv", dir);
    write_table(path, false);
    jt_error err = {0};
    jt_trim_table *t = load(path, &err, JT_OK);
    const double qs[5][3] = {{0, -5, 0},
                             {80 * kt, 5, 1000},
                             {40 * kt, -5, 1000},
                             {13 * kt, 1.7, 250},
                             {71.5 * kt, -4.9, 999}};
    for (int i = 0; i < 5; i++) {
        jt_trim_query q = {.V = qs[i][0], .R = qs[i][1], .S = 0, .dt = 0, .altitude = qs[i][2]};
        jt_trim o;
        assert_int_equal(jt_trim_table_lookup(t, &q, &o, &err), JT_OK);
        double v = q.V, r = q.R, a = q.altitude;
        assert_close(o.x.theta, f_theta(v, r, a), 1e-12);
        assert_close(o.x.phi, -f_theta(v, r, a), 1e-12);
        assert_close(o.v_i, f_vi(v, r, a), 1e-12);
        assert_close(o.chi, 0.1 * v, 1e-12);
        assert_close(o.x.theta0, (12.0 + v / 10) * deg, 1e-12);
        assert_true(isnan(o.x.theta1s) && isnan(o.power)); /* not in the table */
        assert_close(jt_vec3_norm(o.v_heli), hypot(v, r), 1e-9);
    }
    jt_trim_table_destroy(t);
}

static void test_out_of_range(void **state)
{
    (void)state;
    char path[600];
    snprintf(path, sizeof path, "%s/trims.csv", dir);
    write_table(path, false);
    jt_error err = {0};
    jt_trim_table *t = load(path, &err, JT_OK);
    jt_trim o;
    jt_trim_query q = {.V = 90 * kt, .R = 0, .S = 0, .dt = 0, .altitude = 0};
    assert_int_equal(jt_trim_table_lookup(t, &q, &o, &err), JT_ERR_INPUT);
    assert_string_equal(err.field, "V");
    assert_non_null(strstr(err.message, "outside the table's range [0, 41.15"));
    q = (jt_trim_query){
        .V = 10, .R = 0, .S = 2 * deg, .dt = 0, .altitude = 0}; /* S is constant in the table */
    assert_int_equal(jt_trim_table_lookup(t, &q, &o, &err), JT_ERR_INPUT);
    assert_string_equal(err.field, "S");
    q = (jt_trim_query){.V = 10, .R = -6, .S = 0, .dt = 0, .altitude = 0};
    assert_int_equal(jt_trim_table_lookup(t, &q, &o, &err), JT_ERR_INPUT);
    assert_string_equal(err.field, "R");
    jt_trim_table_destroy(t);
}

static void expect_bad(const char *text, const char *msg, int line)
{
    char path[600];
    snprintf(path, sizeof path, "%s/bad.csv", dir);
    jt_test_write_file(path, text);
    jt_error err = {0};
    jt_trim_table *t = load(path, &err, JT_ERR_FORMAT);
    assert_null(t);
    if (strstr(err.message, msg) == NULL) {
        fail_msg("'%s' does not say '%s'", err.message, msg);
    }
    assert_int_equal(err.line, line);
}

static void test_bad_tables(void **state)
{
    (void)state;
    char path[600];
    snprintf(path, sizeof path, "%s/gap.csv", dir);
    write_table(path, true);
    jt_error err = {0};
    assert_null(load(path, &err, JT_ERR_FORMAT));
    assert_non_null(strstr(err.message, "not a full-factorial grid"));
    expect_bad("V,R,S,dT,A,theta,phi,vi,chi,colour\n", "unknown column", 1);
    expect_bad("V,R,S,dT,A,theta,phi,vi\n0,0,0,0,0,0,0,1\n", "needs the columns", 1);
    expect_bad("V,R,S,dT,A,theta,phi,vi,chi\n0,0,0,0,0,0,0,1,x\n", "expected a number", 2);
    expect_bad("V,R,S,dT,A,theta,phi,vi,chi\n0,0,0,0,0,0,0,1\n", "expected 9 values", 2);
    expect_bad("V,R,S,dT,A,theta,phi,vi,chi\n0,0,0,0,0,0,0,1,0\n0,1,0,0,0,0,0,1,0\n"
               "1,0,0,0,0,0,0,1,0\n0,0,0,0,0,1,0,1,0\n",
               "a second trim", 5);
    expect_bad("V,R,S,dT [degF],A,theta,phi,vi,chi\n", "dT is in K", 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nodes_and_between),
        cmocka_unit_test(test_out_of_range),
        cmocka_unit_test(test_bad_tables),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
