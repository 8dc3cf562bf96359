/* Vectors, quaternions, matrices and the inflow-direction map.
 * Oracles: exact identities (rotation by 90 deg about z maps x to y; q q* = 1; R R^T = I),
 * round trips (matrix <-> quaternion, angles <-> direction), and the definition
 * d(a, b) = (cos a cos b, sin b, sin a cos b) with its edge conditions (docs/frames.md). */
#include "jt_test.h"

#include "jettison/jettison.h" /* the umbrella header compiles on its own */

#include <math.h>

static void test_quat_rotation(void **state)
{
    (void)state;
    jt_quat q = jt_quat_from_axis_angle((jt_vec3){0, 0, 1}, JT_PI / 2);
    jt_vec3 v = jt_quat_rotate(q, (jt_vec3){1, 0, 0});
    assert_close(v.x, 0, 1e-15);
    assert_close(v.y, 1, 1e-15);
    assert_close(v.z, 0, 1e-15);
    /* composition: two 90 deg turns about x make 180 deg: y -> -y */
    jt_quat qx = jt_quat_from_axis_angle((jt_vec3){1, 0, 0}, JT_PI / 2);
    jt_vec3 w = jt_quat_rotate(jt_quat_mul(qx, qx), (jt_vec3){0, 1, 0});
    assert_close(w.y, -1, 1e-15);
    /* inverse */
    jt_vec3 a = {0.3, -1.2, 2.5};
    jt_quat r = jt_quat_normalize((jt_quat){0.7, -0.2, 0.4, 0.1});
    jt_vec3 b = jt_quat_rotate(jt_quat_conj(r), jt_quat_rotate(r, a));
    assert_close(b.x, a.x, 1e-14);
    assert_close(b.y, a.y, 1e-14);
    assert_close(b.z, a.z, 1e-14);
}

static void test_matrix_quaternion_round_trip(void **state)
{
    (void)state;
    for (int i = 0; i < 50; i++) {
        jt_quat q = jt_quat_normalize((jt_quat){cos(i * 0.7), sin(i * 1.3), cos(i * 2.1) - 0.3,
                                                sin(i * 0.4) + 0.2});
        if (q.w < 0) {
            q = (jt_quat){-q.w, -q.x, -q.y, -q.z};
        }
        jt_mat3 m = jt_quat_to_mat3(q);
        assert_true(jt_mat3_is_rotation(m, 1e-12));
        jt_quat p = jt_quat_from_mat3(m);
        assert_close(p.w, q.w, 1e-12);
        assert_close(p.x, q.x, 1e-12);
        assert_close(p.y, q.y, 1e-12);
        assert_close(p.z, q.z, 1e-12);
        jt_vec3 v = {1.5, -0.5, 2.0};
        jt_vec3 by_m = jt_mat3_apply(m, v), by_q = jt_quat_rotate(q, v);
        assert_close(by_m.x, by_q.x, 1e-13);
        assert_close(by_m.y, by_q.y, 1e-13);
        assert_close(by_m.z, by_q.z, 1e-13);
    }
    jt_mat3 reflect = {{{1, 0, 0}, {0, -1, 0}, {0, 0, 1}}};
    assert_false(jt_mat3_is_rotation(reflect, 1e-9));
}

static void test_euler_321(void **state)
{
    (void)state;
    /* pitch up 30 deg: the body x axis points up (negative z in NED) */
    jt_quat q = jt_quat_from_euler321(0, 30 * JT_DEG, 0);
    jt_vec3 x = jt_quat_rotate(q, (jt_vec3){1, 0, 0});
    assert_close(x.x, cos(30 * JT_DEG), 1e-15);
    assert_close(x.z, -sin(30 * JT_DEG), 1e-15);
    /* yaw 90 deg: body x points east */
    jt_vec3 e = jt_quat_rotate(jt_quat_from_euler321(JT_PI / 2, 0, 0), (jt_vec3){1, 0, 0});
    assert_close(e.y, 1, 1e-15);
}

static void test_sind_cosd_exact(void **state)
{
    (void)state;
    for (int k = -8; k <= 8; k++) {
        double deg = 90.0 * k;
        double s = jt_sind(deg), c = jt_cosd(deg);
        assert_true(s == 0.0 || s == 1.0 || s == -1.0);
        assert_true(c == 0.0 || c == 1.0 || c == -1.0);
        assert_close(s, sin(deg * JT_DEG), 1e-15);
        assert_close(c, cos(deg * JT_DEG), 1e-15);
    }
    for (double d = -725; d <= 725; d += 2.5) {
        assert_close(jt_sind(d), sin(d * JT_DEG), 2e-15);
        assert_close(jt_cosd(d), cos(d * JT_DEG), 2e-15);
    }
}

static void test_direction_edges_bitwise(void **state)
{
    (void)state;
    for (double b = -180; b <= 180; b += 5) {
        jt_vec3 top = jt_dir_from_angles_deg(90, b), bottom = jt_dir_from_angles_deg(-90, 180 - b);
        assert_true(top.x == bottom.x && top.y == bottom.y && top.z == bottom.z);
    }
    for (double a = -90; a <= 90; a += 5) {
        jt_vec3 l = jt_dir_from_angles_deg(a, -180), r = jt_dir_from_angles_deg(a, 180);
        assert_true(l.x == r.x && l.y == r.y && l.z == r.z);
        jt_vec3 pole = jt_dir_from_angles_deg(a, 90);
        assert_true(pole.x == 0 && pole.y == 1 && pole.z == 0);
    }
}

static void test_direction_round_trip(void **state)
{
    (void)state;
    for (double a = -89; a <= 89; a += 7) {
        for (double b = -179; b <= 179; b += 11) {
            if (fabs(fabs(b) - 90) < 1e-9) {
                continue;
            }
            double a2, b2;
            jt_dir_to_angles_deg(jt_dir_from_angles_deg(a, b), &a2, &b2);
            assert_close(a2, a, 1e-10);
            assert_close(b2, b, 1e-10);
        }
    }
    double a, b;
    jt_dir_to_angles_deg((jt_vec3){0, -1, 0}, &a, &b);
    assert_close(a, 0, 0);
    assert_close(b, -90, 1e-12);
    jt_dir_to_angles_deg((jt_vec3){-1, 0, 0}, &a, &b);
    assert_close(a, 0, 1e-12);
    assert_close(fabs(b), 180, 1e-12);
    /* non-unit vectors name the same direction */
    jt_dir_to_angles_deg((jt_vec3){0, 0, 5}, &a, &b);
    assert_close(a, 90, 1e-12);
    assert_close(b, 0, 1e-12);
}

static void test_error_format(void **state)
{
    (void)state;
    jt_error err = {0};
    jt_status st = jt_fail_col(&err, JT_ERR_INPUT, "case.yaml", 42, 7, "store.inertia.ixx",
                               "expected a positive moment of inertia, got %g kg m2", -3.1);
    assert_int_equal(st, JT_ERR_INPUT);
    char buf[1024];
    assert_string_equal(jt_error_format(&err, buf, sizeof buf),
                        "case.yaml:42:7: store.inertia.ixx: expected a positive moment of "
                        "inertia, got -3.1 kg m2");
    assert_non_null(err.origin);
    jt_error inner = {0};
    jt_fail(&inner, JT_ERR_FORMAT, "", 0, "", "bad number");
    jt_error_locate(&inner, "force.dat", 12, "Fx");
    assert_string_equal(jt_error_format(&inner, buf, sizeof buf), "force.dat:12: Fx: bad number");
    assert_string_equal(jt_status_name(JT_ERR_NUMERIC), "numerical failure");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_quat_rotation),
        cmocka_unit_test(test_matrix_quaternion_round_trip),
        cmocka_unit_test(test_euler_321),
        cmocka_unit_test(test_sind_cosd_exact),
        cmocka_unit_test(test_direction_edges_bitwise),
        cmocka_unit_test(test_direction_round_trip),
        cmocka_unit_test(test_error_format),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
