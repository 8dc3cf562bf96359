/* Fixtures shared by the interpolation tests: Fibonacci-sphere sample sets filled directly into a
 * jt_samples (plain struct) and analytic fields on the sphere. Header-only (static inline functions), so
 * each test program stays its own main. */
#ifndef JETTISON_TEST_INTERP_FIXTURES_H
#define JETTISON_TEST_INTERP_FIXTURES_H

#include "jettison/polar.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void (*field_fn)(jt_vec3 u, double c[JT_NCOEF]);

/* Real spherical harmonics of degree <= 3 (unnormalised) and sums of them. */
static inline void field_harmonics(jt_vec3 u, double c[JT_NCOEF])
{
    double x = u.x, y = u.y, z = u.z;
    c[0] = z;                                           /* Y_1^0 */
    c[1] = x * z;                                       /* Y_2^1 */
    c[2] = x * y * z;                                   /* Y_3^-2 */
    c[3] = 0.3 + 0.5 * x - 0.2 * y + 0.8 * (3 * z * z - 1); /* Y_0 + Y_1 + Y_2^0 */
    c[4] = x * x - y * y + 0.5 * z * (5 * z * z - 3);   /* Y_2^2 + Y_3^0 */
    c[5] = y * (3 * x * x - y * y) - 0.4 * x * y;       /* Y_3^-3 + Y_2^-2 */
}

/* A smooth field that is not a polynomial, with structure at several scales. */
static inline void field_smooth(jt_vec3 u, double c[JT_NCOEF])
{
    double x = u.x, y = u.y, z = u.z;
    c[0] = -0.3 - 0.2 * x * x + 0.1 * exp(x);
    c[1] = 0.8 * y * x + 0.2 * sin(2.0 * y);
    c[2] = 1.2 * z * x + 0.3 * exp(-3.0 * ((x - 0.5) * (x - 0.5) + z * z));
    c[3] = 0.05 * y * z + 0.02 * cos(3.0 * x);
    c[4] = -0.4 * z + 0.1 * exp(2.0 * y) * x;
    c[5] = 0.3 * y + 0.2 * tanh(2.0 * (z + x));
}

/* n points of the Fibonacci sphere, optionally only those with z > zmin, as samples named
 * "fib<i>" with their values from f evaluated at jt_dir_from_angles_deg of their angles. */
static inline jt_samples fib_samples(int n, double zmin, field_fn f)
{
    jt_samples s;
    memset(&s, 0, sizeof s);
    s.v = calloc((size_t)n, sizeof *s.v);
    const double golden = 3.14159265358979323846 * (3.0 - sqrt(5.0));
    for (int i = 0; i < n; i++) {
        double z = 1.0 - (2.0 * i + 1.0) / n, r = sqrt(1.0 - z * z), ph = golden * i;
        jt_vec3 u = {r * cos(ph), r * sin(ph), z};
        if (z <= zmin) {
            continue;
        }
        jt_sample *v = &s.v[s.n];
        jt_dir_to_angles_deg(u, &v->alpha_deg, &v->beta_deg);
        snprintf(v->name, sizeof v->name, "fib%d", i);
        f(jt_dir_from_angles_deg(v->alpha_deg, v->beta_deg), v->c);
        v->converged = true;
        s.n++;
    }
    s.cap = n;
    return s;
}

/* The samples without sample i (a fresh copy). */
static inline jt_samples samples_without(const jt_samples *s, int skip)
{
    jt_samples r;
    memset(&r, 0, sizeof r);
    r.v = calloc((size_t)s->n, sizeof *r.v);
    for (int i = 0; i < s->n; i++) {
        if (i != skip) {
            r.v[r.n++] = s->v[i];
        }
    }
    r.cap = s->n;
    return r;
}

static inline void samples_release(jt_samples *s)
{
    free(s->v);
    memset(s, 0, sizeof *s);
}

#endif
