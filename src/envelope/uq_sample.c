/* The samples (docs/uncertainty.md): a Latin hypercube whose permutations and jitter are
 * hashes of (seed, dimension, index), so sample j is a pure function of (spec, j) with no
 * state and no table: any thread or rank draws any sample alone, with the same bits. */
#include "envelope/uq_impl.h"

#include <string.h>

/* splitmix64's finaliser (Steele, Lea and Flood, "Fast splittable pseudorandom number
 * generators", OOPSLA 2014): a bijective 64-bit mix. */
static uint64_t mix64(uint64_t z)
{
    z += 0x9E3779B97F4A7C15u;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
    return z ^ (z >> 31);
}

/* A hash of four words; the stream tag keeps the permutation and the jitter apart. */
static uint64_t hash4(uint64_t seed, uint64_t tag, uint64_t a, uint64_t b)
{
    return mix64(mix64(mix64(mix64(seed) ^ tag) ^ a) ^ b);
}

/* A permutation of [0, n), pure in (seed, dim): a 4-round Feistel network over the smallest
 * even bit width covering n, walked along its cycle until it lands inside [0, n) (Black and
 * Rogaway's cycle walking), so each i has one image and no table is kept. */
static uint32_t permute(uint64_t seed, int dim, uint32_t i, uint32_t n)
{
    int half = 1;
    while ((1u << (2 * half)) < n) {
        half++;
    }
    uint32_t mask = (1u << half) - 1u;
    uint32_t x = i;
    do {
        uint32_t l = x >> half, r = x & mask;
        for (uint64_t round = 0; round < 4; round++) {
            uint32_t f = (uint32_t)hash4(seed, 1 + round, (uint64_t)dim, r) & mask;
            uint32_t t = l ^ f;
            l = r;
            r = t;
        }
        x = (l << half) | r;
    } while (x >= n);
    return x;
}

/* Sample j's point in dimension d, in (0, 1): stratum permute(j) of n, a 24-bit jitter within
 * it (stratum + jitter is exact below 2^24 strata, so floor(u n) is the stratum). */
static double lhs_point(const jt_uq_spec *s, int d, int j)
{
    uint32_t n = (uint32_t)s->samples;
    uint32_t k = permute(s->seed, d, (uint32_t)j, n);
    uint64_t h = hash4(s->seed, 7, (uint64_t)d, (uint64_t)j);
    double jitter = ((double)(h >> 40) + 0.5) * 0x1p-24;
    return ((double)k + jitter) / (double)n;
}

/* ---- the normal distribution ------------------------------------------------------------- */

double uq_norm_cdf(double z) { return 0.5 * erfc(-z / 1.41421356237309504880); }

/* Acklam's rational approximation of the inverse normal CDF (P. J. Acklam, "An algorithm for
 * computing the inverse normal cumulative distribution function", 2003; relative error
 * 1.15e-9), then one Halley step on the CDF (erfc), which brings it to double precision. */
static double acklam(double p)
{
    static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                               -2.759285104469687e+02, 1.383577518672690e+02,
                               -3.066479806614716e+01, 2.506628277459239e+00};
    static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                               -1.556989798598866e+02, 6.680131188771972e+01,
                               -1.328068155288572e+01};
    static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                               -2.400758277161838e+00, -2.549732539343734e+00,
                               4.374664141464968e+00, 2.938163982698783e+00};
    static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                               2.445134137142996e+00, 3.754408661907416e+00};
    const double p_low = 0.02425;
    if (p < p_low || p > 1.0 - p_low) {
        double q = sqrt(-2.0 * log(p < p_low ? p : 1.0 - p));
        double x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
                   ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
        return p < p_low ? x : -x;
    }
    double q = p - 0.5, r = q * q;
    return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
           (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
}

double uq_norm_inv(double p)
{
    if (!(p > 0.0 && p < 1.0)) {
        return p == 0.0 ? -INFINITY : (p == 1.0 ? INFINITY : NAN);
    }
    double x = acklam(p);
    /* Phi(x) - p; above 1/2 through the upper tail, where 1 - p is exact (Sterbenz) */
    double e = p <= 0.5 ? uq_norm_cdf(x) - p : (1.0 - p) - 0.5 * erfc(x / 1.41421356237309504880);
    double v = e * 2.50662827463100050242 * exp(0.5 * x * x); /* e / pdf(x) */
    return x - v / (1.0 + 0.5 * x * v);
}

bool uq_cholesky(const double *a, int n, double *l)
{
    memset(l, 0, (size_t)n * (size_t)n * sizeof *l);
    for (int i = 0; i < n; i++) {
        for (int j = 0; j <= i; j++) {
            double sum = a[i * n + j];
            for (int k = 0; k < j; k++) {
                sum -= l[i * n + k] * l[j * n + k];
            }
            if (i == j && !(sum > 0.0)) {
                return false;
            }
            l[i * n + j] = i == j ? sqrt(sum) : sum / l[j * n + j];
        }
    }
    return true;
}

/* ---- one sample ---------------------------------------------------------------------------- */

static double draw(const uq_param *p, double u, double z)
{
    if (p->dist == UQ_UNIFORM) {
        return p->from + u * (p->to - p->from);
    }
    if (p->sigma == 0.0) {
        return p->nominal; /* exactly, whatever the draw */
    }
    if (p->truncate > 0.0) {
        /* the inverse CDF on [-t, t]: u mapped onto [Phi(-t), Phi(t)] */
        double lo = uq_norm_cdf(-p->truncate), hi = uq_norm_cdf(p->truncate);
        z = uq_norm_inv(lo + u * (hi - lo));
        z = fmin(fmax(z, -p->truncate), p->truncate);
    }
    return p->nominal + p->sigma * z;
}

jt_status jt_uq_sample(const jt_uq_spec *s, int j, double *values, jt_error *err)
{
    if (s == NULL || j < 0 || j >= s->samples) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "uncertainty", "sample %d of %d does not "
                       "exist", j, s != NULL ? s->samples : 0);
    }
    double u[UQ_MAX_PARAMS], z[UQ_MAX_PARAMS];
    for (int d = 0; d < s->dims; d++) {
        u[d] = lhs_point(s, d, j);
        z[d] = uq_norm_inv(u[d]);
    }
    if (s->correlated) {
        /* the Gaussian copula: correlated normals L z, back to uniforms through Phi */
        double zc[UQ_MAX_PARAMS];
        for (int i = 0; i < s->dims; i++) {
            zc[i] = 0.0;
            for (int k = 0; k <= i; k++) {
                zc[i] += s->chol[i * s->n + k] * z[k];
            }
        }
        for (int i = 0; i < s->dims; i++) {
            z[i] = zc[i];
            u[i] = uq_norm_cdf(zc[i]);
        }
    }
    for (int i = 0; i < s->n; i++) {
        values[i] = draw(&s->p[i], u[s->p[i].dim], z[s->p[i].dim]);
    }
    return JT_OK;
}
