/* Oracle: an analytic field that is bilinear in (alpha, beta) inside every grid cell (a product
 * of piecewise-linear "hat" sums evaluated by brute force), so bilinear lookup must reproduce it
 * to round-off; angle normalisation checked against the direction formula d(alpha, beta). */
#include "jt_test.h"
#include "polar/polar_impl.h"

#include <math.h>
#include <stdlib.h>

/* Piecewise linear in x with kinks only at multiples of step: linear interpolation of the
 * node values g(x_i) = sin(0.3 x_i) + 0.01 x_i computed directly from the two nodes around x. */
static double node_g(double x, int k)
{
    return sin(0.03 * x * (k + 1)) + 0.001 * x * (k - 2);
}

static double hat(double x, double x0, double step, int n, int k)
{
    double f = floor((x - x0) / step);
    int i = f < 0 ? 0 : (f > n - 2 ? n - 2 : (int)f);
    double t = (x - (x0 + i * step)) / step;
    return (1 - t) * node_g(x0 + i * step, k) + t * node_g(x0 + (i + 1) * step, k);
}

/* f_k(alpha, beta) = A_k(alpha) * B_k(beta) + A_k(alpha) + 2 B_k(beta): bilinear in each cell */
static double field(double a, double b, double step, int k)
{
    int na = (int)lround(180 / step) + 1, nb = (int)lround(360 / step) + 1;
    double A = hat(a, -90, step, na, k), B = hat(b, -180, step, nb, k);
    return A * B + A + 2 * B;
}

static jt_polar *make_polar(double step)
{
    jt_polar *p = NULL;
    jt_error err;
    assert_int_equal(jt_polar_alloc(step, &p, &err), JT_OK);
    for (int i = 0; i < p->n_alpha; i++) {
        for (int j = 0; j < p->n_beta; j++) {
            for (int k = 0; k < JT_NCOEF; k++) {
                p->values[k][i * p->n_beta + j] = field(p->alpha_deg[i], p->beta_deg[j], step, k);
            }
        }
    }
    return p;
}

static void check_at(const jt_polar *p, double a, double b, double a_ref, double b_ref)
{
    jt_coeffs c = jt_polar_lookup(p, a, b);
    for (int k = 0; k < JT_NCOEF; k++) {
        assert_close(c.c[k], field(a_ref, b_ref, p->step_deg, k), 1e-12);
    }
}

static void test_grid_axes(void **state)
{
    (void)state;
    jt_polar *p = make_polar(2.5);
    assert_int_equal(p->n_alpha, 73);
    assert_int_equal(p->n_beta, 145);
    assert_true(p->alpha_deg[0] == -90.0 && p->alpha_deg[36] == 0.0 && p->alpha_deg[72] == 90.0);
    assert_true(p->beta_deg[0] == -180.0 && p->beta_deg[36] == -90.0 && p->beta_deg[144] == 180.0);
    jt_polar_destroy(p);
}

static void test_bad_steps(void **state)
{
    (void)state;
    const double bad[] = {0.0, -5.0, 7.0, 4.0, 100.0, NAN, INFINITY, 0.001};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        jt_polar *p = NULL;
        jt_error err;
        assert_int_equal(jt_polar_alloc(bad[i], &p, &err), JT_ERR_INPUT);
        assert_null(p);
        assert_string_equal(err.field, "polar.grid_step");
    }
    const double good[] = {0.5, 1, 2.5, 5, 10, 15, 30, 90};
    for (size_t i = 0; i < sizeof good / sizeof good[0]; i++) {
        jt_polar *p = NULL;
        assert_int_equal(jt_polar_alloc(good[i], &p, NULL), JT_OK);
        assert_true(p->step_deg == good[i]);
        jt_polar_destroy(p);
    }
}

static void test_nodes_exact(void **state)
{
    (void)state;
    jt_polar *p = make_polar(5);
    for (int i = 0; i < p->n_alpha; i += 3) {
        for (int j = 0; j < p->n_beta; j += 5) {
            jt_coeffs c = jt_polar_lookup(p, p->alpha_deg[i], p->beta_deg[j]);
            jt_coeffs n = jt_polar_node(p, i, j);
            for (int k = 0; k < JT_NCOEF; k++) {
                assert_true(c.c[k] == n.c[k]); /* canonical angles: no round trip, exact */
            }
        }
    }
    jt_coeffs bad = jt_polar_node(p, -1, 0);
    assert_true(isnan(bad.c[0]));
    bad = jt_polar_node(p, 0, p->n_beta);
    assert_true(isnan(bad.c[0]));
    jt_polar_destroy(p);
}

static void test_off_node(void **state)
{
    (void)state;
    jt_polar *p = make_polar(5);
    check_at(p, 12.3, -47.9, 12.3, -47.9);
    check_at(p, -89.9, 179.99, -89.9, 179.99);
    check_at(p, 89.99, -179.99, 89.99, -179.99);
    check_at(p, 0.001, 0.001, 0.001, 0.001);
    check_at(p, 90, 180, 90, 180); /* the last cell, clamped */
    check_at(p, -90, -180, -90, -180);
    jt_polar_destroy(p);
}

/* angles outside the canonical ranges name the direction d(alpha, beta) */
static void test_normalisation(void **state)
{
    (void)state;
    jt_polar *p = make_polar(5);
    /* d(100, b) = d(-80, 180 - b), as f(90, b) = f(-90, 180 - b) */
    check_at(p, 100, 30, -80, 150);
    check_at(p, 100, -30, -80, -150);
    /* beta 270 = beta -90 (a pole); beta -190 = beta 170 */
    check_at(p, 20, -190, 20, 170);
    check_at(p, 20, 190, 20, -170);
    check_at(p, 33, 370, 33, 10);
    /* d(-100, b) = d(80, 180 - b); d(200, b) = d(20, 180 - b) */
    check_at(p, -100, 10, 80, 170);
    check_at(p, 200, 40, 20, 140);
    jt_polar_destroy(p);
}

/* Fills a polar from a field that does not depend on alpha at the poles. */
static void test_poles(void **state)
{
    (void)state;
    jt_polar *p = NULL;
    assert_int_equal(jt_polar_alloc(10, &p, NULL), JT_OK);
    for (int i = 0; i < p->n_alpha; i++) {
        for (int j = 0; j < p->n_beta; j++) {
            jt_vec3 u = jt_dir_from_angles_deg(p->alpha_deg[i], p->beta_deg[j]);
            for (int k = 0; k < JT_NCOEF; k++) {
                p->values[k][i * p->n_beta + j] = u.y * (k + 1) + 0.5;
            }
        }
    }
    /* beta 270 is the south pole (u.y = -1) whatever alpha */
    const double alphas[] = {-90, -37, 0, 12.5, 90, 140};
    for (size_t a = 0; a < sizeof alphas / sizeof alphas[0]; a++) {
        jt_coeffs s = jt_polar_lookup(p, alphas[a], 270);
        jt_coeffs n = jt_polar_lookup(p, alphas[a], 90);
        for (int k = 0; k < JT_NCOEF; k++) {
            assert_close(s.c[k], -(k + 1) + 0.5, 1e-12);
            assert_close(n.c[k], (k + 1) + 0.5, 1e-12);
        }
    }
    jt_coeffs d = jt_polar_lookup_dir(p, jt_vec3_make(0, -2, 0)); /* any length */
    assert_close(d.c[0], -0.5, 1e-12);
    jt_polar_destroy(p);
}

static void test_nonfinite(void **state)
{
    (void)state;
    jt_polar *p = make_polar(15);
    assert_true(isnan(jt_polar_lookup(p, NAN, 0).c[0]));
    assert_true(isnan(jt_polar_lookup(p, 0, INFINITY).c[3]));
    assert_true(isnan(jt_polar_lookup_dir(p, jt_vec3_make(NAN, 0, 1)).c[5]));
    jt_polar_destroy(p);
}

/* xorshift64*: a seeded local generator (no rand()) */
static double uniform(uint64_t *s)
{
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return (double)((*s * 2685821657736338717ULL) >> 11) / 9007199254740992.0;
}

static void test_random_points(void **state)
{
    (void)state;
    jt_polar *p = make_polar(5);
    uint64_t seed = 0x9E3779B97F4A7C15ULL;
    for (int n = 0; n < 1000; n++) {
        double a = -90 + 180 * uniform(&seed), b = -180 + 360 * uniform(&seed);
        check_at(p, a, b, a, b);
        /* the same direction through lookup_dir: round-off only */
        jt_coeffs c = jt_polar_lookup_dir(p, jt_dir_from_angles_deg(a, b));
        for (int k = 0; k < JT_NCOEF; k++) {
            assert_close(c.c[k], field(a, b, 5, k), 1e-9);
        }
    }
    jt_polar_destroy(p);
}

static void test_coef_names(void **state)
{
    (void)state;
    const char *want[JT_NCOEF] = {"CX", "CY", "CZ", "Cl", "Cm", "Cn"};
    for (int k = 0; k < JT_NCOEF; k++) {
        assert_string_equal(jt_coef_name(k), want[k]);
    }
    jt_polar_opts o = jt_polar_opts_default();
    assert_true(o.grid_step_deg == 5.0 && o.coverage_warn_deg == 30.0);
    assert_int_equal(o.interp.method, jt_interp_opts_default().method);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_grid_axes),     cmocka_unit_test(test_bad_steps),
        cmocka_unit_test(test_nodes_exact),   cmocka_unit_test(test_off_node),
        cmocka_unit_test(test_normalisation), cmocka_unit_test(test_poles),
        cmocka_unit_test(test_nonfinite),     cmocka_unit_test(test_random_points),
        cmocka_unit_test(test_coef_names),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
