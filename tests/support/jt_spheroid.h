/* A prolate spheroid's mesh and Lamb's closed-form potential flow about it (Lamb,
 * Hydrodynamics, the ellipsoid in translation; docs/estimate-panel.md): the oracle the panel
 * method's tests share (tests/estimate/test_panel.c, test_panel_field.c,
 * tests/trajectory/test_drop_panel.c). Include after jt_test.h (cmocka). */
#ifndef JT_SPHEROID_H
#define JT_SPHEROID_H

#include "jettison/mesh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define JT_SPHEROID_PI 3.14159265358979323846

/* ---- a prolate spheroid mesh --------------------------------------------------------------- */

/* Surface point at polar angle th (from the nose, +x) and azimuth ph. */
static inline jt_vec3 spheroid_point(double a, double b, double th, double ph)
{
    return jt_vec3_make(a * cos(th), b * sin(th) * cos(ph), b * sin(th) * sin(ph));
}

/* Outward unit normal there: the gradient of x^2/a^2 + r^2/b^2. */
static inline jt_vec3 spheroid_normal(double a, double b, double th, double ph)
{
    jt_vec3 p = spheroid_point(a, b, th, ph);
    return jt_vec3_normalize(jt_vec3_make(p.x / (a * a), p.y / (b * b), p.z / (b * b)));
}

/* nt rings evenly spaced in the polar angle (so panels crowd where the nose curves), np
 * around, a fan at each pole; outward winding. 2 np (nt - 1) triangles. flip: inside out. */
static inline jt_mesh *spheroid_mesh(double a, double b, int nt, int np, bool flip, int drop)
{
    int nv = 2 + (nt - 1) * np, ntri = 2 * np * (nt - 1);
    double *xyz = malloc(3 * (size_t)nv * sizeof *xyz);
    int *tri = malloc(3 * (size_t)ntri * sizeof *tri);
    assert_non_null(xyz);
    assert_non_null(tri);
    jt_vec3 nose = {a, 0, 0}, tail = {-a, 0, 0};
    memcpy(xyz, &nose, sizeof nose);
    memcpy(xyz + 3 * (nv - 1), &tail, sizeof tail);
    for (int i = 1; i < nt; i++) {
        for (int k = 0; k < np; k++) {
            jt_vec3 p =
                spheroid_point(a, b, JT_SPHEROID_PI * i / nt, 2 * JT_SPHEROID_PI * k / np);
            memcpy(xyz + 3 * (1 + (i - 1) * np + k), &p, sizeof p);
        }
    }
#define RING(i, k) (1 + ((i)-1) * np + ((k) % np))
    int m = 0;
    for (int k = 0; k < np; k++) {
        int t[][3] = {{0, RING(1, k), RING(1, k + 1)},
                      {nv - 1, RING(nt - 1, k + 1), RING(nt - 1, k)}};
        memcpy(tri + 3 * m++, t[0], sizeof t[0]);
        memcpy(tri + 3 * m++, t[1], sizeof t[1]);
        for (int i = 1; i + 1 < nt; i++) {
            /* the diagonals alternate: one direction everywhere would twist the panels */
            int q[][3] = {{RING(i, k), RING(i + 1, k), RING(i + 1, k + 1)},
                          {RING(i, k), RING(i + 1, k + 1), RING(i, k + 1)}};
            int r[][3] = {{RING(i, k), RING(i + 1, k), RING(i, k + 1)},
                          {RING(i + 1, k), RING(i + 1, k + 1), RING(i, k + 1)}};
            if ((i + k) % 2 == 1) {
                memcpy(q, r, sizeof q);
            }
            memcpy(tri + 3 * m++, q[0], sizeof q[0]);
            memcpy(tri + 3 * m++, q[1], sizeof q[1]);
        }
    }
#undef RING
    for (int j = 0; flip && j < ntri; j++) {
        int s = tri[3 * j + 1];
        tri[3 * j + 1] = tri[3 * j + 2];
        tri[3 * j + 2] = s;
    }
    jt_mesh *mesh = NULL;
    jt_error err;
    const char *names[] = {"fuselage"};
    assert_int_equal(
        jt_mesh_from_arrays(xyz, nv, tri, ntri - drop, NULL, names, 1, NULL, &mesh, &err), JT_OK);
    free(xyz);
    free(tri);
    return mesh;
}

/* ---- Lamb's closed form (docs/estimate-panel.md; Lamb, Hydrodynamics, ellipsoid) -------- */

typedef struct lamb {
    double a, b, h, alpha0, beta0, kx, ky;
} lamb;

static inline lamb lamb_make(double a, double b)
{
    lamb s = {.a = a, .b = b, .h = sqrt(a * a - b * b)};
    double e = s.h / a, L = log((1 + e) / (1 - e));
    s.alpha0 = 2 * (1 - e * e) / (e * e * e) * (0.5 * L - e);
    s.beta0 = 1 / (e * e) - (1 - e * e) / (2 * e * e * e) * L;
    s.kx = a * b * b / (2 - s.alpha0);
    s.ky = a * b * b / (2 - s.beta0);
    return s;
}

/* grad Phi, Phi = Vx x (1 + Kx Jx(lambda)) + (Vy y + Vz z)(1 + Ky Jy(lambda)). */
static inline jt_vec3 lamb_velocity(const lamb *s, jt_vec3 V, jt_vec3 p)
{
    double a2 = s->a * s->a, b2 = s->b * s->b, h = s->h, rho2 = p.y * p.y + p.z * p.z;
    double B = a2 + b2 - p.x * p.x - rho2, C = a2 * b2 - b2 * p.x * p.x - a2 * rho2;
    double lam = 0.5 * (-B + sqrt(B * B - 4 * C));
    double u0 = sqrt(a2 + lam), L = log((u0 + h) / (u0 - h));
    double jx = 2 / (h * h) * (L / (2 * h) - 1 / u0);
    double jy = u0 / (h * h * (u0 * u0 - h * h)) - L / (2 * h * h * h);
    double djx = -1 / (pow(a2 + lam, 1.5) * (b2 + lam));
    double djy = -1 / (sqrt(a2 + lam) * (b2 + lam) * (b2 + lam));
    double D = p.x * p.x / ((a2 + lam) * (a2 + lam)) + rho2 / ((b2 + lam) * (b2 + lam));
    jt_vec3 glam =
        jt_vec3_scale(jt_vec3_make(p.x / (a2 + lam), p.y / (b2 + lam), p.z / (b2 + lam)), 2 / D);
    double cross = V.y * p.y + V.z * p.z;
    jt_vec3 u = {V.x * (1 + s->kx * jx), V.y * (1 + s->ky * jy), V.z * (1 + s->ky * jy)};
    return jt_vec3_add(u, jt_vec3_scale(glam, V.x * p.x * s->kx * djx + cross * s->ky * djy));
}

#endif
