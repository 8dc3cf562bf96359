/* The statistics of the samples (docs/uncertainty.md): Clopper-Pearson bounds through the
 * regularized incomplete beta function, and Spearman's rank correlation. */
#include "envelope/uq_impl.h"

#include <float.h>
#include <stdlib.h>

/* log Gamma(x), x > 0: Lanczos' series with g = 7 and 9 terms (C. Lanczos, SIAM J. Numer.
 * Anal. B 1, 1964; the coefficients as tabulated by P. Godfrey), relative error near 1e-15.
 * libm's lgamma writes the global signgam, which a reentrant library cannot. */
static double log_gamma(double x)
{
    static const double c[] = {0.99999999999980993,     676.5203681218851,
                               -1259.1392167224028,     771.32342877765313,
                               -176.61502916214059,     12.507343278686905,
                               -0.13857109526572012,    9.9843695780195716e-6,
                               1.5056327351493116e-7};
    if (x < 0.5) {
        return log_gamma(x + 1.0) - log(x); /* Gamma(x) = Gamma(x + 1) / x */
    }
    x -= 1.0;
    double a = c[0];
    for (int i = 1; i < 9; i++) {
        a += c[i] / (x + i);
    }
    double t = x + 7.5;
    return 0.91893853320467274178 + (x + 0.5) * log(t) - t + log(a);
}

/* The continued fraction of I_x(a, b) (Abramowitz and Stegun 26.5.8) by the modified Lentz
 * method (W. J. Lentz, Appl. Opt. 15, 1976; Thompson and Barnett, J. Comput. Phys. 64, 1986);
 * it converges fast for x < (a + 1) / (a + b + 2). */
static double beta_cf(double a, double b, double x)
{
    const double tiny = 1e-300;
    double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
    d = 1.0 / (fabs(d) < tiny ? tiny : d);
    double h = d;
    for (int m = 1; m <= 100000; m++) {
        for (int half = 0; half < 2; half++) {
            double aa = half == 0 ? m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m))
                                  : -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1));
            d = 1.0 + aa * d;
            d = 1.0 / (fabs(d) < tiny ? tiny : d);
            c = 1.0 + aa / c;
            c = fabs(c) < tiny ? tiny : c;
            h *= d * c;
            if (half == 1 && fabs(d * c - 1.0) < DBL_EPSILON) {
                return h;
            }
        }
    }
    return h;
}

double jt_uq_beta_inc(double a, double b, double x)
{
    if (!(a > 0.0 && b > 0.0 && x >= 0.0 && x <= 1.0) || !isfinite(a) || !isfinite(b)) {
        return NAN;
    }
    if (x == 0.0 || x == 1.0) {
        return x;
    }
    double lfront = log_gamma(a + b) - log_gamma(a) - log_gamma(b) + a * log(x) +
                    b * log1p(-x);
    if (x < (a + 1.0) / (a + b + 2.0)) {
        return exp(lfront) * beta_cf(a, b, x) / a;
    }
    return 1.0 - exp(lfront) * beta_cf(b, a, 1.0 - x) / b; /* I_x(a,b) = 1 - I_1-x(b,a) */
}

double jt_uq_beta_inc_inv(double a, double b, double p)
{
    if (!(p >= 0.0 && p <= 1.0) || isnan(jt_uq_beta_inc(a, b, 0.5))) {
        return NAN;
    }
    if (p == 0.0 || p == 1.0) {
        return p;
    }
    /* bisection to adjacent doubles: I_x is monotone, and a thousand steps cost nothing here */
    double lo = 0.0, hi = 1.0;
    for (;;) {
        double mid = lo + 0.5 * (hi - lo);
        if (mid <= lo || mid >= hi) {
            break;
        }
        if (jt_uq_beta_inc(a, b, mid) < p) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return hi;
}

jt_status jt_uq_clopper_pearson(int k, int n, double conf, double *low, double *high,
                                jt_error *err)
{
    if (n < 1 || k < 0 || k > n || !(conf > 0.0 && conf < 1.0)) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "", "Clopper-Pearson needs 0 <= k <= n, "
                       "n >= 1 and a confidence in (0, 1): k = %d, n = %d, %g", k, n, conf);
    }
    /* one-sided: P(X >= k | p_low) = 1 - conf and P(X <= k | p_high) = 1 - conf */
    *low = k == 0 ? 0.0 : jt_uq_beta_inc_inv(k, n - k + 1, 1.0 - conf);
    *high = k == n ? 1.0 : jt_uq_beta_inc_inv(k + 1, n - k, conf);
    return JT_OK;
}

/* ---- Spearman ---------------------------------------------------------------------------- */

typedef struct ranked {
    double v;
    int i;
} ranked;

static int by_value(const void *pa, const void *pb)
{
    const ranked *a = pa, *b = pb;
    if (a->v != b->v) {
        return a->v < b->v ? -1 : 1;
    }
    return (a->i > b->i) - (a->i < b->i);
}

/* Ranks 1..n of x into r, ties given the mean of the ranks they span. */
static void rank(const double *x, int n, ranked *w, double *r)
{
    for (int i = 0; i < n; i++) {
        w[i] = (ranked){x[i], i};
    }
    qsort(w, (size_t)n, sizeof *w, by_value);
    for (int i = 0; i < n;) {
        int e = i + 1;
        while (e < n && w[e].v == w[i].v) {
            e++;
        }
        double mean = 0.5 * ((i + 1) + e); /* ranks i+1 .. e */
        for (int k = i; k < e; k++) {
            r[w[k].i] = mean;
        }
        i = e;
    }
}

static double pearson(const double *x, const double *y, int n)
{
    double mx = 0.0, my = 0.0, sxy = 0.0, sxx = 0.0, syy = 0.0;
    for (int i = 0; i < n; i++) {
        mx += x[i];
        my += y[i];
    }
    mx /= n;
    my /= n;
    for (int i = 0; i < n; i++) {
        sxy += (x[i] - mx) * (y[i] - my);
        sxx += (x[i] - mx) * (x[i] - mx);
        syy += (y[i] - my) * (y[i] - my);
    }
    return sxx > 0.0 && syy > 0.0 ? sxy / sqrt(sxx * syy) : NAN;
}

jt_status jt_uq_spearman(const double *x, const double *y, int n, double *rho, jt_error *err)
{
    for (int i = 0; i < n; i++) {
        if (!isfinite(x[i]) || !isfinite(y[i])) {
            return jt_fail(err, JT_ERR_USAGE, "", 0, "", "Spearman: value %d is not finite",
                           i);
        }
    }
    if (n < 2) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "", "Spearman needs 2 values or more, not %d",
                       n);
    }
    ranked *w = malloc((size_t)n * sizeof *w);
    double *r = malloc(2 * (size_t)n * sizeof *r);
    if (w == NULL || r == NULL) {
        free(w);
        free(r);
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %d ranks", n);
    }
    rank(x, n, w, r);
    rank(y, n, w, r + n);
    *rho = pearson(r, r + n, n);
    free(w);
    free(r);
    return JT_OK;
}
