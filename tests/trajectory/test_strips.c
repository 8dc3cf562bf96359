/* The strip correction (jt_store_strip_loads, docs/flight-mechanics.md "Strip correction")
 * against closed forms of slender-body theory, f(x) = rho V [d(S u)/dx + S du_rot/dx]:
 *  - uniform air, no rotation: no load at all, and "nothing added" (the drop stays bit for bit);
 *  - a linear downwash gradient w(x) = w0 + k x on a cylinder with a flat base and a conical
 *    nose: N = rho V k a S_b (the base's term) and, about the c.g.,
 *    M = -rho V k (S_b a^2 + int x S dx) with int x S dx integrated by hand for the cone and
 *    the cylinder; the same moment as a brute-force sum of -x f over 20000 strips of the loading
 *    differenced numerically (so the integration by parts is checked too);
 *  - pitch (and yaw) damping from the rotation's cross-flow q x: M = -rho V q S_b a^2, i.e.
 *    Cmq = Cnr = -4 (A_b / A_r) ((l - x_m) / l_r)^2, the slender-body value of
 *    jt_estimate_store_damping for the same body (docs/estimate.md "Damping"); zero moment for a
 *    closed (pointed) body; nothing when store.damping's cmq / cnr replaces the strips';
 *  - the profile's origin (the polar's reference point) e ahead of the c.g.: the same loads as
 *    the profile moved by e with its origin at the c.g. (a rigid shift of the body). */
#include "jt_test.h"

#include "jettison/estimate.h"
#include "jettison/store.h"

#include <math.h>

static const double pi = 3.14159265358979323846;
/* the body: flat base (radius R) at x = a, cylinder to x = c, cone to the tip at x = d */
static const double a = -1.2, c = 0.6, d = 1.4, R = 0.25;
static const double rho = 1.1, V = 40.0;

static jt_store_strips based_body(void)
{
    jt_store_strips s = {
        .n = 3, .x = {a, c, d}, .radius = {R, R, 0}, .pitch_rate = true, .yaw_rate = true};
    return s;
}

/* int x S dx: the cylinder pi R^2 (c^2 - a^2) / 2, the nose cone r = R (d - x) / L of length
 * L = d - c: pi R^2 L (d / 3 - L / 4) */
static double first_moment(void)
{
    double L = d - c;
    return pi * R * R * (c * c - a * a) / 2.0 + pi * R * R * L * (d / 3.0 - L / 4.0);
}

static void downwash_gradient(const jt_store_strips *s, double w0, double k, jt_vec3 *dw)
{
    for (int j = 0; j < jt_store_strip_count(s); j++) {
        double x = jt_store_strip_x(s, j);
        dw[j] = (jt_vec3){0, 0, (w0 + k * x) - w0}; /* the air's velocity minus the c.g.'s */
    }
}

static void test_uniform_is_nothing(void **state)
{
    (void)state;
    jt_store_strips s = based_body();
    jt_vec3 dw[2 * JT_STRIP_PROFILE_MAX] = {{0, 0, 0}}, f = {1, 1, 1}, m = {1, 1, 1};
    /* a roll rate moves no station across the flow: still nothing */
    assert_false(jt_store_strip_loads(&s, V, rho, (jt_vec3){3, 0, 0}, dw, &f, &m));
    assert_true(f.x == 0 && f.y == 0 && f.z == 0 && m.x == 0 && m.y == 0 && m.z == 0);
    jt_store_strips none = {0};
    assert_int_equal(jt_store_strip_count(&none), 0);
    assert_false(jt_store_strip_loads(&none, V, rho, (jt_vec3){0, 1, 1}, dw, &f, &m));
}

/* -int x f dx by the midpoint rule over n strips, f = rho V d(S u)/dx differenced: independent
 * of the code's integration by parts */
static double brute_moment(double k, int n)
{
    double h = (d - a) / n, sum = 0;
    for (int i = 0; i < n; i++) {
        double x0 = a + i * h, x1 = x0 + h, xm = x0 + 0.5 * h;
        double r0 = x0 <= c ? R : R * (d - x0) / (d - c), r1 = x1 <= c ? R : R * (d - x1) / (d - c);
        double su0 = pi * r0 * r0 * (-k * x0), su1 = pi * r1 * r1 * (-k * x1);
        sum += -xm * rho * V * (su1 - su0);
    }
    return sum; /* from the base to the tip: the wake behind the base does not close */
}

static void test_linear_downwash_gradient(void **state)
{
    (void)state;
    jt_store_strips s = based_body();
    jt_vec3 dw[2 * JT_STRIP_PROFILE_MAX], f, m;
    double k = 0.8; /* 1/s: the downwash grows 0.8 m/s per metre towards the nose */
    downwash_gradient(&s, 5.0, k, dw);
    assert_true(jt_store_strip_loads(&s, V, rho, (jt_vec3){0, 0, 0}, dw, &f, &m));
    double sb = pi * R * R;
    double n_expect = rho * V * k * a * sb;                         /* the base's term */
    double m_expect = -rho * V * k * (sb * a * a + first_moment()); /* nose down: < 0 */
    assert_close(f.z, n_expect, 1e-12 * fabs(n_expect));
    assert_close(m.y, m_expect, 1e-12 * fabs(m_expect));
    assert_true(m.y < 0);
    assert_close(m.y, brute_moment(k, 20000), 1e-6 * fabs(m_expect));
    assert_close(f.x, 0, 0);
    assert_close(f.y, 0, 0);
    assert_close(m.x, 0, 0);
    assert_close(m.z, 0, 0);
}

/* The same body's slender-body damping by the estimate: profile from the nose tip, x aft */
static jt_store_damping estimate_damping(double ref_area, double ref_length)
{
    const double xs[3] = {0, d - c, d - a}, rs[3] = {0, R, R};
    jt_store_estimate e = jt_store_estimate_default();
    jt_error err = {0};
    assert_int_equal(jt_body_props_from_profile(xs, rs, 3, &e.body, &err), JT_OK);
    e.ref_area = ref_area;
    e.ref_length = ref_length;
    e.moment_x = d; /* the c.g. is at x = 0, d behind the tip */
    e.ca0 = 0.1;
    jt_store_estimate r;
    assert_int_equal(jt_store_estimate_resolve(&e, &r, &err), JT_OK);
    return jt_estimate_store_damping(&r);
}

static void test_pitch_damping(void **state)
{
    (void)state;
    jt_store_strips s = based_body();
    jt_vec3 dw[2 * JT_STRIP_PROFILE_MAX] = {{0, 0, 0}}, f, m;
    double q = 0.7, r = -0.4, sb = pi * R * R;
    assert_true(jt_store_strip_loads(&s, V, rho, (jt_vec3){0, q, r}, dw, &f, &m));
    assert_close(m.y, -rho * V * q * sb * a * a, 1e-12 * rho * V * sb * a * a);
    assert_close(m.z, -rho * V * r * sb * a * a, 1e-12 * rho * V * sb * a * a);
    /* as a derivative on A_r, l_r: the estimate's Cmq (= Cnr) */
    double ar = 0.2, lr = 2.6, qsl = 0.5 * rho * V * V * ar * lr;
    jt_store_damping est = estimate_damping(ar, lr);
    double cmq = m.y / (qsl * q * lr / (2 * V)), cnr = m.z / (qsl * r * lr / (2 * V));
    assert_true(est.cmq < 0);
    assert_close(cmq, est.cmq, 1e-12 * fabs(est.cmq));
    assert_close(cnr, est.cnr, 1e-12 * fabs(est.cnr));
    /* the lumped normal force: rho V q (S_b a - volume) (z), and the yaw's mirror image (y) */
    double vol = sb * (c - a) + sb * (d - c) / 3.0;
    assert_close(f.z, rho * V * q * (sb * a - vol), 1e-12 * rho * V * vol);
    assert_close(f.y, -rho * V * r * (sb * a - vol), 1e-12 * rho * V * vol);
}

/* A pointed body (cones at both ends) has no slender-body rate damping, wherever the c.g. is */
static void test_closed_body_no_damping(void **state)
{
    (void)state;
    jt_store_strips s = {.n = 4,
                         .x = {-1.3, -0.8, 0.9, 1.5},
                         .radius = {0, 0.25, 0.25, 0},
                         .pitch_rate = true,
                         .yaw_rate = true};
    jt_vec3 dw[2 * JT_STRIP_PROFILE_MAX] = {{0, 0, 0}}, f, m;
    assert_true(jt_store_strip_loads(&s, V, rho, (jt_vec3){0, 0.9, 0.5}, dw, &f, &m));
    double scale = rho * V * 0.9 * pi * 0.25 * 0.25 * 2.8 * 1.5; /* rho V q S l x */
    assert_close(m.y, 0, 1e-13 * scale);
    assert_close(m.z, 0, 1e-13 * scale);
}

/* store.damping's cmq / cnr replace the strips' rotation: then a rate alone adds nothing, and in
 * a downwash gradient the loads are the gradient's only */
static void test_damping_override(void **state)
{
    (void)state;
    jt_store_strips s = based_body();
    s.pitch_rate = s.yaw_rate = false;
    jt_vec3 dw[2 * JT_STRIP_PROFILE_MAX] = {{0, 0, 0}}, f, m, f0, m0;
    assert_false(jt_store_strip_loads(&s, V, rho, (jt_vec3){0, 0.7, -0.4}, dw, &f, &m));
    downwash_gradient(&s, 0.0, 0.8, dw);
    assert_true(jt_store_strip_loads(&s, V, rho, (jt_vec3){0, 0.7, -0.4}, dw, &f, &m));
    assert_true(jt_store_strip_loads(&s, V, rho, (jt_vec3){0, 0, 0}, dw, &f0, &m0));
    assert_memory_equal(&f, &f0, sizeof f);
    assert_memory_equal(&m, &m0, sizeof m);
}

static void test_origin_shift(void **state)
{
    (void)state;
    const double e = 0.3;
    jt_store_strips s = based_body(), moved = based_body();
    s.origin_store = (jt_vec3){e, 0, 0};
    for (int i = 0; i < moved.n; i++) {
        moved.x[i] += e;
    }
    jt_vec3 dw[2 * JT_STRIP_PROFILE_MAX], f, m, f2, m2;
    downwash_gradient(&s, 0.0, 0.8, dw); /* k x with x from the profile's origin: */
    for (int j = 0; j < jt_store_strip_count(&s); j++) {
        dw[j].z += 0.8 * e; /* from the c.g. */
    }
    jt_vec3 omega = {0.2, 0.7, -0.4};
    assert_true(jt_store_strip_loads(&s, V, rho, omega, dw, &f, &m));
    assert_true(jt_store_strip_loads(&moved, V, rho, omega, dw, &f2, &m2));
    double scale = jt_vec3_norm(m) + jt_vec3_norm(f);
    assert_true(jt_vec3_dist(f, f2) < 1e-12 * scale && jt_vec3_dist(m, m2) < 1e-12 * scale);
    assert_close(jt_store_strip_point(&s, 0).x, a + e, 1e-15);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_uniform_is_nothing), cmocka_unit_test(test_linear_downwash_gradient),
        cmocka_unit_test(test_pitch_damping),      cmocka_unit_test(test_closed_body_no_damping),
        cmocka_unit_test(test_damping_override),
        cmocka_unit_test(test_origin_shift),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
