/* Oracle: hand-computed statics. A force F applied at a point A has moment (A - X) x F about any
 * point X; coefficients are F / (q S) and M / (q S l); a 180 deg turn about y maps (x, y, z) to
 * (-x, y, -z). Every expected number below is worked out in the comment beside it. */
#include "jt_test.h"
#include "jettison/polar.h"

#include <stdlib.h>
#include <string.h>

/* A history of n copies of one row (forces or coefficients), one file name. */
static jt_history make_history(int n, const double row[6], bool coeffs)
{
    jt_history h;
    memset(&h, 0, sizeof h);
    h.n = n;
    h.t = calloc((size_t)n, sizeof *h.t);
    h.y = calloc((size_t)n, sizeof *h.y);
    assert_non_null(h.t);
    assert_non_null(h.y);
    for (int i = 0; i < n; i++) {
        h.t[i] = i;
        memcpy(h.y[i], row, sizeof h.y[i]);
    }
    h.coeffs = coeffs;
    h.n_files = 1;
    h.files = calloc(1, sizeof *h.files);
    assert_non_null(h.files);
    h.files[0] = malloc(32);
    assert_non_null(h.files[0]);
    strcpy(h.files[0], "case7/force.dat");
    return h;
}


static void assert_row(const jt_history *h, const double want[6], double tol)
{
    for (int i = 0; i < h->n; i++) {
        for (int k = 0; k < 6; k++) {
            assert_close(h->y[i][k], want[k], tol);
        }
    }
}

/* F = (0, 0, -10) N applied at A = (3, 0, 0) m; the CFD reports moments about its origin O:
 * M_O = A x F = (0*-10 - 0*0, 0*0 - 3*-10, 3*0 - 0*0) = (0, 30, 0) N m.
 * About P = (1, 0, 0): M_P = (A - P) x F = (2, 0, 0) x (0, 0, -10) = (0, 20, 0) N m.
 * q = 2 Pa, S = 0.5 m2 -> q S = 1 N: C_F = (0, 0, -10); l = 2 m -> q S l = 2 N m: C_M = (0, 10, 0). */
static void test_force_at_offset(void **state)
{
    (void)state;
    double row[6] = {0, 0, -10, 0, 30, 0};
    jt_history h = make_history(3, row, false);
    jt_transform tr = jt_transform_default();
    tr.ref_point_cfd = jt_vec3_make(1, 0, 0);
    tr.dynamic_pressure = 2.0;
    tr.area = 0.5;
    tr.length = 2.0;
    jt_error err;
    assert_int_equal(jt_history_to_coefficients(&h, &tr, &err), JT_OK);
    double want[6] = {0, 0, -10, 0, 10, 0};
    assert_row(&h, want, 1e-14);
    assert_true(h.coeffs);
    assert_true(h.has_cofr);
    assert_close(h.cofr_cfd.x, 1.0, 0.0);
    assert_close(h.cfd_area, 0.5, 0.0);
    assert_close(h.cfd_length, 2.0, 0.0);
    jt_history_free(&h);
}

/* The same statics from the file's cofr and from the transform's override, at general points:
 * F = (1, 2, 3) N at A = (0.5, -1, 2). The file says O = (1, 1, 1): M_O = (A - O) x F with
 * A - O = (-0.5, -2, 1): (-2*3 - 1*2, 1*1 - (-0.5)*3, -0.5*2 - (-2)*1) = (-8, 2.5, 1).
 * P = (0.2, 0.3, -0.1): A - P = (0.3, -1.3, 2.1),
 * M_P = (-1.3*3 - 2.1*2, 2.1*1 - 0.3*3, 0.3*2 - (-1.3)*1) = (-8.1, 1.2, 1.9).
 * q = S = l = 1, so coefficients equal the forces and moments. */
static void test_cofr_from_file_and_override(void **state)
{
    (void)state;
    double row[6] = {1, 2, 3, -8, 2.5, 1};
    double want[6] = {1, 2, 3, -8.1, 1.2, 1.9};
    jt_transform tr = jt_transform_default();
    tr.ref_point_cfd = jt_vec3_make(0.2, 0.3, -0.1);
    tr.dynamic_pressure = tr.area = tr.length = 1.0;
    jt_error err;

    jt_history h = make_history(2, row, false);
    h.has_cofr = true;
    h.cofr_cfd = jt_vec3_make(1, 1, 1);
    assert_int_equal(jt_history_to_coefficients(&h, &tr, &err), JT_OK);
    assert_row(&h, want, 1e-13);
    jt_history_free(&h);

    /* the file claims the origin, the transform says (1, 1, 1): the transform wins */
    h = make_history(2, row, false);
    h.has_cofr = true;
    h.cofr_cfd = jt_vec3_make(0, 0, 0);
    tr.cofr_given = true;
    tr.cofr_cfd = jt_vec3_make(1, 1, 1);
    assert_int_equal(jt_history_to_coefficients(&h, &tr, &err), JT_OK);
    assert_row(&h, want, 1e-13);
    assert_close(h.cofr_cfd.z, -0.1, 0.0);
    jt_history_free(&h);
}

/* F = (100, -50, 200) N, M = (30, -60, 90) N m about P itself; q = 1000 Pa, S = 0.05 m2:
 * q S = 50 N -> C_F = (2, -1, 4); l = 0.3 m -> q S l = 15 N m -> C_M = (2, -4, 6). */
static void test_force_to_coefficients(void **state)
{
    (void)state;
    double row[6] = {100, -50, 200, 30, -60, 90};
    jt_history h = make_history(4, row, false);
    jt_transform tr = jt_transform_default();
    tr.dynamic_pressure = 1000.0;
    tr.area = 0.05;
    tr.length = 0.3;
    assert_int_equal(jt_history_to_coefficients(&h, &tr, NULL), JT_OK);
    double want[6] = {2, -1, 4, 2, -4, 6};
    assert_row(&h, want, 1e-13);
    jt_history_free(&h);
}

/* CFD axes x aft, y right, z up; store axes x fwd, y right, z down: a 180 deg turn about y,
 * store_from_cfd = diag(-1, 1, -1) (det +1). C = (1, 2, 3 | 4, 5, 6) -> (-1, 2, -3 | -4, 5, -6).
 * With a moment transfer first, in CFD axes: P = (0, 0, 1) (1 m up), O = 0, l = 2 (coefficient
 * input with lRef 2 and S 1 kept): lever (O - P) / l = (0, 0, -0.5);
 * (0, 0, -0.5) x (1, 2, 3) = (0*3 - (-0.5)*2, -0.5*1 - 0*3, 0) = (1, -0.5, 0), so
 * C_M(cfd) = (5, 4.5, 6) -> store (-5, 4.5, -6). */
static void test_rotation_about_y(void **state)
{
    (void)state;
    double row[6] = {1, 2, 3, 4, 5, 6};
    jt_transform tr = jt_transform_default();
    tr.store_from_cfd = (jt_mat3){{{-1, 0, 0}, {0, 1, 0}, {0, 0, -1}}};
    jt_history h = make_history(2, row, true);
    assert_int_equal(jt_history_to_coefficients(&h, &tr, NULL), JT_OK);
    double want[6] = {-1, 2, -3, -4, 5, -6};
    assert_row(&h, want, 0.0);
    jt_history_free(&h);

    h = make_history(2, row, true);
    h.cfd_area = 1.0;
    h.cfd_length = 2.0;
    tr.ref_point_cfd = jt_vec3_make(0, 0, 1);
    assert_int_equal(jt_history_to_coefficients(&h, &tr, NULL), JT_OK);
    double want2[6] = {-1, 2, -3, -5, 4.5, -6};
    assert_row(&h, want2, 1e-15);
    jt_history_free(&h);
}

/* CFD coefficients with S_cfd = 2 m2, l_cfd = 3 m; polar S = 4, l = 6:
 * forces x S_cfd / S = 0.5, moments x S_cfd l_cfd / (S l) = 6 / 24 = 0.25.
 * (1, 2, 3 | 4, 8, 12) -> (0.5, 1, 1.5 | 1, 2, 3). Polar S and l unset: unchanged, the CFD's kept.
 * Only S = 4 given: forces 0.5, moments 0.5 (l stays 3). */
static void test_rescale_coefficients(void **state)
{
    (void)state;
    double row[6] = {1, 2, 3, 4, 8, 12};
    jt_transform tr = jt_transform_default();
    tr.area = 4.0;
    tr.length = 6.0;
    jt_history h = make_history(2, row, true);
    h.cfd_area = 2.0;
    h.cfd_length = 3.0;
    assert_int_equal(jt_history_to_coefficients(&h, &tr, NULL), JT_OK);
    double want[6] = {0.5, 1, 1.5, 1, 2, 3};
    assert_row(&h, want, 1e-15);
    assert_close(h.cfd_area, 4.0, 0.0);
    assert_close(h.cfd_length, 6.0, 0.0);
    jt_history_free(&h);

    tr = jt_transform_default();
    h = make_history(2, row, true);
    h.cfd_area = 2.0;
    h.cfd_length = 3.0;
    assert_int_equal(jt_history_to_coefficients(&h, &tr, NULL), JT_OK);
    assert_row(&h, row, 0.0);
    assert_close(h.cfd_area, 2.0, 0.0);
    assert_close(h.cfd_length, 3.0, 0.0);
    jt_history_free(&h);

    tr.area = 4.0;
    h = make_history(2, row, true);
    h.cfd_area = 2.0;
    h.cfd_length = 3.0;
    assert_int_equal(jt_history_to_coefficients(&h, &tr, NULL), JT_OK);
    double want3[6] = {0.5, 1, 1.5, 2, 4, 6};
    assert_row(&h, want3, 1e-15);
    jt_history_free(&h);
}

static void test_rejects_bad_input(void **state)
{
    (void)state;
    double row[6] = {1, 2, 3, 4, 5, 6};
    jt_error err;
    jt_transform tr = jt_transform_default();
    tr.dynamic_pressure = tr.area = tr.length = 1.0;

    /* a reflection (z flipped only): det -1 */
    tr.store_from_cfd = (jt_mat3){{{1, 0, 0}, {0, 1, 0}, {0, 0, -1}}};
    jt_history h = make_history(2, row, false);
    assert_int_equal(jt_history_to_coefficients(&h, &tr, &err), JT_ERR_INPUT);
    assert_non_null(strstr(err.message, "cfd axes: not a rotation (det -1"));
    assert_row(&h, row, 0.0); /* untouched */
    assert_false(h.coeffs);

    /* not orthonormal */
    tr.store_from_cfd = (jt_mat3){{{2, 0, 0}, {0, 1, 0}, {0, 0, 0.5}}};
    assert_int_equal(jt_history_to_coefficients(&h, &tr, &err), JT_ERR_INPUT);
    assert_non_null(strstr(err.message, "not a rotation"));

    /* force input without q, then without S, then without l */
    tr.store_from_cfd = jt_mat3_identity();
    tr.dynamic_pressure = 0.0;
    assert_int_equal(jt_history_to_coefficients(&h, &tr, &err), JT_ERR_INPUT);
    assert_non_null(strstr(err.message, "dynamic pressure"));
    assert_non_null(strstr(err.message, "case7/force.dat"));
    tr.dynamic_pressure = 1.0;
    tr.area = -1.0;
    assert_int_equal(jt_history_to_coefficients(&h, &tr, &err), JT_ERR_INPUT);
    assert_non_null(strstr(err.message, "reference area"));
    tr.area = 1.0;
    tr.length = NAN;
    assert_int_equal(jt_history_to_coefficients(&h, &tr, &err), JT_ERR_INPUT);
    assert_non_null(strstr(err.message, "reference length"));
    assert_row(&h, row, 0.0);
    jt_history_free(&h);

    /* coefficients to move with no length known anywhere */
    tr = jt_transform_default();
    tr.ref_point_cfd = jt_vec3_make(1, 0, 0);
    h = make_history(2, row, true);
    assert_int_equal(jt_history_to_coefficients(&h, &tr, &err), JT_ERR_INPUT);
    assert_non_null(strstr(err.message, "reference length"));
    jt_history_free(&h);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_force_at_offset),
        cmocka_unit_test(test_cofr_from_file_and_override),
        cmocka_unit_test(test_force_to_coefficients),
        cmocka_unit_test(test_rotation_about_y),
        cmocka_unit_test(test_rescale_coefficients),
        cmocka_unit_test(test_rejects_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
