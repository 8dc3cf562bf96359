/* Oracle: closed-form statistics of a ramp and a sine.
 *
 * Ramp y = a + b t on n rows t_k = t_0 + k (unit step), k = 0 .. n-1:
 *   mean  = a + b t_mid, t_mid = (t_first + t_last) / 2 (the mean of an arithmetic sequence);
 *   drift = b (t_last - t_first) (the least-squares line through points on a line is that line);
 *   std   = |b| sqrt(n (n + 1) / 12): the k have sum n(n-1)/2 and sum of squares
 *           (n-1)n(2n-1)/6, so sum (k - kbar)^2 = (n-1)n(2n-1)/6 - n(n-1)^2/4 = n(n^2 - 1)/12,
 *           and divided by n - 1 this is n(n + 1)/12.
 * Sine y = A sin(2 pi m k / N), k = 0 .. N-1, m whole periods (0 < 2m < N): sum y = 0 (a sum of
 * N-th roots of unity), sum y^2 = A^2 N / 2, so mean 0 and std = A sqrt(N / (2 (N - 1))). */
#include "jt_test.h"
#include "jettison/polar.h"

#include <stdlib.h>
#include <string.h>

/* rows t_k = t0 + k dt, y filled by the caller */
static jt_history make_history(int n, double t0, double dt)
{
    jt_history h;
    memset(&h, 0, sizeof h);
    h.n = n;
    h.t = calloc((size_t)n, sizeof *h.t);
    h.y = calloc((size_t)n, sizeof *h.y);
    assert_non_null(h.t);
    assert_non_null(h.y);
    for (int i = 0; i < n; i++) {
        h.t[i] = t0 + i * dt;
    }
    h.coeffs = true;
    h.n_files = 1;
    h.files = calloc(1, sizeof *h.files);
    assert_non_null(h.files);
    h.files[0] = malloc(64);
    assert_non_null(h.files[0]);
    strcpy(h.files[0], "runs/a10_b20/postProcessing/forces/0/force.dat");
    return h;
}


static const double ramp_a[6] = {0.5, -1.0, 2.0, 0.0, 3.0, -0.25};
static const double ramp_b[6] = {1e-3, -2e-3, 0.0, 5e-4, -1e-4, 3e-3};

static void fill_ramp(jt_history *h)
{
    for (int i = 0; i < h->n; i++) {
        for (int k = 0; k < 6; k++) {
            h->y[i][k] = ramp_a[k] + ramp_b[k] * h->t[i];
        }
    }
}

static void assert_ramp_stats(const jt_case_stats *s, int n, double t_first, double t_last)
{
    assert_int_equal(s->n, n);
    assert_close(s->t_first, t_first, 0.0);
    assert_close(s->t_last, t_last, 0.0);
    double t_mid = 0.5 * (t_first + t_last);
    for (int k = 0; k < 6; k++) {
        assert_close(s->mean[k], ramp_a[k] + ramp_b[k] * t_mid, 1e-12);
        assert_close(s->drift[k], ramp_b[k] * (t_last - t_first), 1e-12);
        assert_close(s->std[k], fabs(ramp_b[k]) * sqrt(n * (n + 1) / 12.0), 1e-12);
    }
}

/* 150 rows at t = 10 .. 159, the last 100 averaged: t 60 .. 159. */
static void test_ramp(void **state)
{
    (void)state;
    jt_history h = make_history(150, 10.0, 1.0);
    fill_ramp(&h);
    jt_average_opts o = jt_average_opts_default();
    jt_case_stats s;
    jt_error err;
    assert_int_equal(jt_history_average(&h, &o, &s, &err), JT_OK);
    assert_ramp_stats(&s, 100, 60.0, 159.0);
    /* Cn: mean -0.25 + 0.003 * 109.5 = 0.0785, drift 0.003 * 99 = 0.297, 189 times its tolerance
     * 0.02 * 0.0785; the next worst, Cl, is at 45 times */
    assert_false(s.converged);
    assert_int_equal(s.worst, JT_CN);
    jt_history_free(&h);
}

/* Times near 1e6 and a mean near 1e4 with a 1e-8 slope: a one-pass sum of squares would lose all
 * digits; the two-pass result still matches the closed form. */
static void test_ramp_large_offsets(void **state)
{
    (void)state;
    jt_history h = make_history(200, 1e6, 1.0);
    for (int i = 0; i < h.n; i++) {
        for (int k = 0; k < 6; k++) {
            h.y[i][k] = 1e4 + 1e-8 * (h.t[i] - 1e6);
        }
    }
    jt_case_stats s;
    assert_int_equal(jt_history_average(&h, NULL, &s, NULL), JT_OK);
    for (int k = 0; k < 6; k++) {
        assert_close(s.std[k], 1e-8 * sqrt(100 * 101 / 12.0), 1e-11);
        assert_close(s.drift[k], 1e-8 * 99.0, 1e-10);
    }
    assert_true(s.converged);
    jt_history_free(&h);
}

/* N = 100 rows over m = 3 whole periods, amplitude 0.2 about 0 (and about 1 for CX). */
static void test_sine_whole_periods(void **state)
{
    (void)state;
    const int n = 100;
    jt_history h = make_history(n, 0.0, 0.01);
    for (int i = 0; i < n; i++) {
        double y = 0.2 * sin(2.0 * JT_PI * 3.0 * i / n);
        for (int k = 0; k < 6; k++) {
            h.y[i][k] = (k == 0 ? 1.0 : 0.0) + y;
        }
    }
    jt_case_stats s;
    assert_int_equal(jt_history_average(&h, NULL, &s, NULL), JT_OK);
    assert_close(s.mean[0], 1.0, 1e-14);
    for (int k = 1; k < 6; k++) {
        assert_close(s.mean[k], 0.0, 1e-14);
    }
    for (int k = 0; k < 6; k++) {
        assert_close(s.std[k], 0.2 * sqrt(n / (2.0 * (n - 1))), 1e-13);
    }
    /* std 0.142 > 0.05 * max(|mean|, 0.01) everywhere: unconverged; CX (scale 1) is 2.8 times
     * its tolerance, the others (scale = floor 0.01) 284 times */
    assert_false(s.converged);
    assert_int_not_equal(s.worst, JT_CX);
    jt_history_free(&h);
}

static void test_converged_constant(void **state)
{
    (void)state;
    jt_history h = make_history(120, 0.0, 1.0);
    for (int i = 0; i < h.n; i++) {
        for (int k = 0; k < 6; k++) {
            /* alternating +-1e-4 noise: std ~1e-4 <= 0.05 * 0.01 = 5e-4; drift tiny */
            h.y[i][k] = ramp_a[k] + (i % 2 ? 1e-4 : -1e-4);
        }
    }
    jt_case_stats s;
    assert_int_equal(jt_history_average(&h, NULL, &s, NULL), JT_OK);
    assert_true(s.converged);
    jt_history_free(&h);
}

/* t = 0 .. 199; window 49.5 keeps t >= 149.5, i.e. 150 .. 199: the same 50 rows as last_n 50. */
static void test_window_vs_last_n(void **state)
{
    (void)state;
    jt_history h = make_history(200, 0.0, 1.0);
    fill_ramp(&h);
    jt_average_opts o = jt_average_opts_default();
    o.last_n = 0;
    o.window = 49.5;
    jt_case_stats a, b;
    assert_int_equal(jt_history_average(&h, &o, &a, NULL), JT_OK);
    assert_ramp_stats(&a, 50, 150.0, 199.0);
    o.last_n = 50;
    assert_int_equal(jt_history_average(&h, &o, &b, NULL), JT_OK);
    assert_ramp_stats(&b, 50, 150.0, 199.0);
    /* a window of exactly 49 includes t = 150 (t >= t_end - window) */
    o.last_n = 0;
    o.window = 49.0;
    assert_int_equal(jt_history_average(&h, &o, &a, NULL), JT_OK);
    assert_int_equal(a.n, 50);
    jt_history_free(&h);
}

static void test_too_few_rows(void **state)
{
    (void)state;
    jt_history h = make_history(30, 0.0, 1.0);
    fill_ramp(&h);
    jt_case_stats s;
    jt_error err;
    /* default last_n 100 > 30 rows: an error even though 30 rows could be averaged */
    assert_int_equal(jt_history_average(&h, NULL, &s, &err), JT_ERR_INPUT);
    assert_string_equal(err.path, "runs/a10_b20/postProcessing/forces/0/force.dat");
    assert_non_null(strstr(err.message, "30 rows"));
    assert_non_null(strstr(err.message, "100"));
    jt_average_opts o = jt_average_opts_default();
    o.last_n = 31;
    assert_int_equal(jt_history_average(&h, &o, &s, &err), JT_ERR_INPUT);
    o.last_n = 30;
    assert_int_equal(jt_history_average(&h, &o, &s, &err), JT_OK);
    o.last_n = 1;
    assert_int_equal(jt_history_average(&h, &o, &s, &err), JT_ERR_INPUT);
    /* a window holding one row */
    o.last_n = 0;
    o.window = 0.5;
    assert_int_equal(jt_history_average(&h, &o, &s, &err), JT_ERR_INPUT);
    assert_non_null(strstr(err.message, "1 of 30 rows"));
    o.window = 0.0;
    assert_int_equal(jt_history_average(&h, &o, &s, &err), JT_ERR_INPUT);
    jt_history_free(&h);
}

static void test_non_finite(void **state)
{
    (void)state;
    jt_history h = make_history(120, 0.0, 0.5);
    fill_ramp(&h);
    h.y[110][3] = NAN;
    jt_case_stats s;
    jt_error err;
    assert_int_equal(jt_history_average(&h, NULL, &s, &err), JT_ERR_INPUT);
    assert_string_equal(err.path, "runs/a10_b20/postProcessing/forces/0/force.dat");
    assert_non_null(strstr(err.message, "t = 55"));
    /* outside the window (rows 20 .. 119) a NaN does not matter */
    h.y[110][3] = 0.0;
    h.y[5][2] = INFINITY;
    assert_int_equal(jt_history_average(&h, NULL, &s, &err), JT_OK);
    h.t[119] = NAN;
    assert_int_equal(jt_history_average(&h, NULL, &s, &err), JT_ERR_INPUT);
    jt_history_free(&h);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ramp),
        cmocka_unit_test(test_ramp_large_offsets),
        cmocka_unit_test(test_sine_whole_periods),
        cmocka_unit_test(test_converged_constant),
        cmocka_unit_test(test_window_vs_last_n),
        cmocka_unit_test(test_too_few_rows),
        cmocka_unit_test(test_non_finite),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
