/* Jorgensen's body-of-revolution estimate (src/estimate/jorgensen*.c, store_file.c).
 *
 * Oracles: closed-form integrals of cone-cylinder bodies; slender-body theory at small angles
 * (C_N slope 2 A_b/A_r per rad, Munk moment 2 (V - A_b (l - x_m))/(A_r l_r)); Simpson
 * quadrature of the method's loading (dS/dx and 2r dC_dn along the body) on a radius written
 * here independently; the roll symmetry of a body of revolution (rotating the inflow about the
 * axis rotates force and moment with it); the example tank's model in tests/cli/test_cli.c
 * (another hand's implementation of the same formulas); Jorgensen's eta table as given in the
 * methods README. No published coefficient values of TR R-474 were at hand to compare with.
 * End to end: the CLI's samples CSV, built into a polar and looked up at a sample direction,
 * gives the library's coefficients back. */
#define _XOPEN_SOURCE 700
#include "jt_test.h"

#include "jettison/estimate.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double pi = 3.14159265358979323846;
static const char *cli = JT_CLI_PATH;

/* Cone nose, cylinder, flat full base: the classic slender-body case. */
static jt_body_shape cone_cylinder(void)
{
    return (jt_body_shape){.length = 2.0,
                           .diameter = 0.2,
                           .nose_length = 0.6,
                           .nose_shape = JT_END_CONE,
                           .tail_length = 0,
                           .base_diameter = 0.2};
}

/* The tank: 3 m x 0.5 m, tangent-ogive nose, cylinder, ogive boattail to 0.1 m. */
static jt_body_shape tank(void)
{
    return (jt_body_shape){.length = 3.0,
                           .diameter = 0.5,
                           .nose_length = 0.9,
                           .nose_shape = JT_END_OGIVE,
                           .tail_length = 0.6,
                           .tail_shape = JT_END_OGIVE,
                           .base_diameter = 0.1};
}

static jt_store_estimate resolved(const jt_body_shape *s, double cdn, double x_m)
{
    jt_store_estimate e = jt_store_estimate_default(), r;
    assert_int_equal(jt_body_props_from_shape(s, &e.body, NULL), JT_OK);
    e.regime = JT_CDN_GIVEN;
    e.cdn = cdn;
    e.moment_x = x_m;
    e.ca0 = 0.15;
    e.ca180 = 0.25;
    assert_int_equal(jt_store_estimate_resolve(&e, &r, NULL), JT_OK);
    return r;
}

/* The tank's radius, written from the geometry (circle centres), not from the library. */
static double tank_radius(double x)
{
    const double big_r = 0.25, ln = 0.9, lt = 0.6, rb = 0.05, l = 3.0;
    if (x <= ln) { /* arc centre at (ln, R - rho), through the tip (0, 0) */
        double rho = (ln * ln + big_r * big_r) / (2 * big_r), dx = ln - x;
        return sqrt(rho * rho - dx * dx) - (rho - big_r);
    }
    if (x >= l - lt) { /* arc centre at (l - lt, R - rho), through (l, rb) */
        double h = big_r - rb, rho = (lt * lt + h * h) / (2 * h), dx = x - (l - lt);
        return sqrt(rho * rho - dx * dx) - (rho - big_r);
    }
    return big_r;
}

/* Simpson over [a, b] with n (even) intervals of f(x) * g(x) where g picks the integrand. */
typedef double (*integrand)(double x, double x_m);
static double simpson(integrand f, double a, double b, int n, double x_m)
{
    double h = (b - a) / n, sum = f(a, x_m) + f(b, x_m);
    for (int i = 1; i < n; i++) {
        sum += (i % 2 ? 4 : 2) * f(a + i * h, x_m);
    }
    return sum * h / 3;
}
static double area_of(double x)
{
    return pi * tank_radius(x) * tank_radius(x);
}
static double f_volume(double x, double x_m)
{
    (void)x_m;
    return area_of(x);
}
static double f_plan(double x, double x_m)
{
    (void)x_m;
    return 2 * tank_radius(x);
}
static double f_plan_x(double x, double x_m)
{
    (void)x_m;
    return 2 * tank_radius(x) * x;
}
/* slender-body loading: dN/dx ~ dS/dx, its moment about x_m nose up ~ (x_m - x) dS/dx */
static double f_dsdx(double x, double x_m)
{
    const double h = 1e-6;
    (void)x_m;
    return (area_of(x + h) - area_of(x - h)) / (2 * h);
}
static double f_dsdx_moment(double x, double x_m)
{
    const double h = 1e-6;
    return (x_m - x) * (area_of(x + h) - area_of(x - h)) / (2 * h);
}
static double f_plan_moment(double x, double x_m)
{
    return 2 * tank_radius(x) * (x_m - x);
}

/* Simpson piecewise over nose, cylinder and tail (the radius has kinks of curvature there). */
static double integrate(integrand f, double x_m)
{
    return simpson(f, 0, 0.9, 20000, x_m) + simpson(f, 0.9, 2.4, 200, x_m) +
           simpson(f, 2.4, 3.0, 20000, x_m);
}

static void test_cone_cylinder_integrals(void **state)
{
    (void)state;
    jt_body_shape s = cone_cylinder();
    jt_body_props p;
    assert_int_equal(jt_body_props_from_shape(&s, &p, NULL), JT_OK);
    double r = 0.1, ln = 0.6, lc = 1.4;
    assert_close(p.volume, pi * r * r * (ln / 3 + lc), 1e-12);
    assert_close(p.base_area, pi * r * r, 1e-15);
    assert_close(p.planform_area, r * ln + 2 * r * lc, 1e-12);
    double x_p = (r * ln * (2 * ln / 3) + 2 * r * lc * (ln + lc / 2)) / (r * ln + 2 * r * lc);
    assert_close(p.planform_x, x_p, 1e-12);
    assert_close(p.diameter, 0.2, 1e-15);
}

static void test_tank_integrals_by_quadrature(void **state)
{
    (void)state;
    jt_body_shape s = tank();
    jt_body_props p;
    assert_int_equal(jt_body_props_from_shape(&s, &p, NULL), JT_OK);
    for (double x = 0; x <= 3.0; x += 0.05) {
        assert_close(jt_body_shape_radius(&s, x), tank_radius(x), 1e-12);
    }
    double vol = integrate(f_volume, 0), plan = integrate(f_plan, 0);
    assert_close(p.volume, vol, 1e-6 * vol);
    assert_close(p.planform_area, plan, 1e-6 * plan);
    assert_close(p.planform_x, integrate(f_plan_x, 0) / plan, 1e-6);
    assert_close(p.base_area, pi * 0.05 * 0.05, 1e-12);
}

/* Slender-body theory: C_N = 2 (A_b/A_r) alpha, C_m = 2 (V - A_b (l - x_m))/(A_r l_r) alpha,
 * to O(alpha^2); the cross-flow term is O(alpha^2) and does not change the slope. */
static void test_slender_body_limit(void **state)
{
    (void)state;
    jt_body_shape s = cone_cylinder();
    double r = 0.1, volume = pi * r * r * (0.6 / 3 + 1.4), a_b = pi * r * r, x_m = 0.9;
    double a_deg = 0.01, a = a_deg * pi / 180, c[6];
    for (int visc = 0; visc < 2; visc++) {
        jt_store_estimate e = resolved(&s, visc ? 1.2 : 0.0, x_m);
        assert_close(e.ref_area, a_b, 1e-15);
        assert_close(e.ref_length, 2.0, 0);
        jt_estimate_body_coeffs(&e, a_deg, 0, c);
        double munk = 2 * (volume - a_b * (2.0 - x_m)) / (a_b * 2.0);
        assert_close(-c[2] / a, 2.0, visc ? 2e-3 : 1e-6); /* CZ = -C_N: lift from below */
        assert_close(c[4] / a, munk, 1e-3 * fabs(munk) + (visc ? 2e-3 : 1e-9));
        assert_close(c[1], 0, 1e-15);
        assert_close(c[3], 0, 0);
        assert_close(c[5], 0, 1e-15);
        assert_close(c[0], -0.15 * cos(a) * cos(a), 1e-15);
    }
}

/* A closed body (A_b = 0) at 90 deg: only the cross-flow drag, eta C_dn A_p/A_r; between, it
 * scales with sin^2 alpha and the Munk moment V/(A_r l_r) sin 2a cos(a/2) remains. */
static void test_cross_flow_term(void **state)
{
    (void)state;
    jt_body_shape s = {.length = 2.0,
                       .diameter = 0.2,
                       .nose_length = 0.5,
                       .nose_shape = JT_END_CONE,
                       .tail_length = 0.5,
                       .tail_shape = JT_END_CONE};
    double r = 0.1, a_p = r * 0.5 + 2 * r * 1.0 + r * 0.5, a_r = pi * r * r;
    double volume = pi * r * r * (1.0 + 2 * 0.5 / 3), eta = jt_estimate_eta(10), c[6];
    jt_store_estimate e = resolved(&s, 1.2, 1.0); /* x_m at the planform centroid */
    assert_close(e.body.base_area, 0, 0);
    assert_close(e.body.planform_x, 1.0, 1e-12);
    assert_close(e.eta, eta, 1e-15);
    jt_estimate_body_coeffs(&e, 90, 0, c);
    assert_close(-c[2], eta * 1.2 * a_p / a_r, 1e-12);
    assert_close(c[4], 0, 1e-12);
    assert_close(c[0], 0, 1e-15);
    double a = 40 * pi / 180;
    jt_estimate_body_coeffs(&e, 40, 0, c);
    assert_close(-c[2], eta * 1.2 * (a_p / a_r) * sin(a) * sin(a), 1e-12);
    assert_close(c[4], volume / (a_r * 2.0) * sin(2 * a) * cos(a / 2), 1e-12);
    /* the centroid 0.3 m behind x_m: a nose-down (stable) cross-flow moment at 90 deg */
    e.moment_x = 0.7;
    jt_estimate_body_coeffs(&e, 90, 0, c);
    assert_close(c[4], eta * 1.2 * (a_p / a_r) * (0.7 - 1.0) / 2.0, 1e-12);
}

/* The whole method against strip integrals of its loading on the tank (with its 0.1 m base). */
static void test_tank_against_strip_quadrature(void **state)
{
    (void)state;
    jt_body_shape s = tank();
    double x_m = 1.4, a_r = pi * 0.25 * 0.25, l_r = 3.0, cdn = 0.8, c[6];
    jt_store_estimate e = resolved(&s, cdn, x_m);
    double eta = jt_estimate_eta(6.0);
    double pot_n = integrate(f_dsdx, 0) / a_r;
    double pot_m = integrate(f_dsdx_moment, x_m) / (a_r * l_r);
    double visc_n = eta * cdn * integrate(f_plan, 0) / a_r;
    double visc_m = eta * cdn * integrate(f_plan_moment, x_m) / (a_r * l_r);
    static const double dirs[][2] = {{10, 0}, {35, 20}, {-60, 150}, {0, -120}, {80, 45}};
    for (size_t i = 0; i < sizeof dirs / sizeof dirs[0]; i++) {
        jt_vec3 d = jt_dir_from_angles_deg(dirs[i][0], dirs[i][1]);
        double ac = acos(d.x), k = sin(2 * ac) * cos(ac / 2), s2 = sin(ac) * sin(ac);
        double cn = pot_n * k + visc_n * s2, cm = pot_m * k + visc_m * s2;
        double ny = d.y / sin(ac), nz = d.z / sin(ac);
        jt_estimate_body_coeffs(&e, dirs[i][0], dirs[i][1], c);
        assert_close(c[1], -cn * ny, 2e-6);
        assert_close(c[2], -cn * nz, 2e-6);
        assert_close(c[4], cm * nz, 2e-6);
        assert_close(c[5], -cm * ny, 2e-6);
        assert_close(c[0], (d.x >= 0 ? -0.15 : 0.25) * d.x * d.x, 1e-14);
    }
}

/* the apparent-mass loading of a body pitching at q about x_m (slender-body theory), per
   rho V q: the steady rotation's d/dx [S (x - x_m)] and the incidence rate's S (alpha_dot = q in
   straight flight), their moment about x_m nose up */
static double f_rotation_moment(double x, double x_m)
{
    const double h = 1e-6;
    return (x_m - x) * (area_of(x + h) * (x + h - x_m) - area_of(x - h) * (x - h - x_m)) / (2 * h);
}
static double f_rate_moment(double x, double x_m)
{
    return (x_m - x) * area_of(x);
}

/* The damping by strip quadrature of those loadings on the tank (its 0.1 m base): Cmq +
 * Cmalpha_dot = 4 M / (rho V q A_r l_r^2), the same for yaw; no roll damping. A pointed body
 * (the cone-cylinder-cone) has none in pitch either. */
static void test_damping_against_strip_quadrature(void **state)
{
    (void)state;
    jt_body_shape s = tank();
    const double x_m = 1.4, a_r = pi * 0.25 * 0.25, l_r = 3.0;
    jt_store_estimate e = resolved(&s, 0.8, x_m);
    double m = integrate(f_rotation_moment, x_m) + integrate(f_rate_moment, x_m);
    jt_store_damping d = jt_estimate_store_damping(&e);
    assert_close(d.cmq, 4 * m / (a_r * l_r * l_r), 1e-5);
    assert_close(d.cnr, d.cmq, 0);
    assert_close(d.clp, 0, 0);
    assert_true(d.cmq < 0); /* it damps */
    jt_body_shape pointed = {.length = 2.0, .diameter = 0.2, .nose_length = 0.5,
                             .nose_shape = JT_END_CONE, .tail_length = 0.5,
                             .tail_shape = JT_END_CONE};
    e = resolved(&pointed, 1.2, 0.8);
    assert_close(jt_estimate_store_damping(&e).cmq, 0, 0);
}

/* tests/cli/test_cli.c's example tank model: another implementation of the same formulas,
 * fed the same body integrals. */
static void test_matches_example_tank_model(void **state)
{
    (void)state;
    const double length = 2.5, diam = 0.5, a_ref = pi * diam * diam / 4;
    jt_store_estimate e = jt_store_estimate_default(), r;
    e.body = (jt_body_props){.length = length,
                             .diameter = diam,
                             .volume = 0.9 * a_ref * length,
                             .base_area = 0,
                             .planform_area = 0.9 * diam * length,
                             .planform_x = 1.25};
    e.moment_x = 1.2;
    e.eta = 0.62;
    e.regime = JT_CDN_GIVEN;
    e.cdn = 0.8;
    e.ca0 = 0.12;
    assert_int_equal(jt_store_estimate_resolve(&e, &r, NULL), JT_OK);
    static const double dirs[][2] = {{10, 0}, {-30, 45}, {60, 170}, {0, 90}, {-85, -100}};
    for (size_t i = 0; i < sizeof dirs / sizeof dirs[0]; i++) {
        double a = dirs[i][0] * pi / 180, b = dirs[i][1] * pi / 180;
        double d[3] = {cos(a) * cos(b), sin(b), sin(a) * cos(b)};
        double ac = acos(fmax(-1.0, fmin(1.0, d[0]))), cross = hypot(d[1], d[2]);
        double n[3] = {0, d[1] / cross, d[2] / cross};
        double cn = 0.62 * 0.8 * 0.9 * diam * length / a_ref * sin(ac) * sin(ac);
        double cm = 0.9 * sin(2 * ac) * cos(ac / 2) + 0.62 * 0.8 * (0.9 * diam * length / a_ref) *
                                                          ((1.2 - 1.25) / length) * sin(ac) *
                                                          sin(ac);
        double want[6] = {
            -0.12 * d[0] * fabs(d[0]), -cn * n[1], -cn * n[2], 0, cm * n[2], -cm * n[1]};
        double c[6];
        jt_estimate_body_coeffs(&r, dirs[i][0], dirs[i][1], c);
        for (int k = 0; k < 6; k++) {
            assert_close(c[k], want[k], 1e-12);
        }
    }
}

/* η against fineness ratio as read from Jorgensen's figure (NASA TR R-474, 1977);
 * the fit through these points (docs/estimate.md) is not a published one. */
static void test_eta_table(void **state)
{
    (void)state;
    static const double table[][2] = {{3, 0.59},  {5, 0.62},  {6, 0.64}, {8, 0.66},
                                      {10, 0.68}, {20, 0.75}, {40, 0.82}};
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++) {
        assert_close(jt_estimate_eta(table[i][0]), table[i][1], 0.006);
    }
    for (double f = 1; f < 60; f += 0.5) { /* longer bodies are closer to 2D */
        assert_true(jt_estimate_eta(f + 0.5) > jt_estimate_eta(f));
    }
}

static jt_vec3 rot_x(jt_vec3 v, double phi)
{
    return (jt_vec3){v.x, cos(phi) * v.y - sin(phi) * v.z, sin(phi) * v.y + cos(phi) * v.z};
}

/* Rolling the inflow about the body axis rolls force and moment with it; in particular
 * CY(0, t) = CZ(t, 0) and Cn(0, t) = -Cm(t, 0) (a -90 deg roll takes z to y). */
static void test_roll_symmetry(void **state)
{
    (void)state;
    jt_body_shape s = tank();
    jt_store_estimate e = resolved(&s, 1.2, 1.3);
    uint64_t seed = 7;
    for (int i = 0; i < 200; i++) {
        double a = -89 + 178 * jt_test_uniform(&seed), b = -180 + 360 * jt_test_uniform(&seed);
        double phi = 2 * pi * jt_test_uniform(&seed), c0[6], c1[6], a1, b1;
        jt_dir_to_angles_deg(rot_x(jt_dir_from_angles_deg(a, b), phi), &a1, &b1);
        jt_estimate_body_coeffs(&e, a, b, c0);
        jt_estimate_body_coeffs(&e, a1, b1, c1);
        jt_vec3 f = rot_x((jt_vec3){c0[0], c0[1], c0[2]}, phi);
        jt_vec3 m = rot_x((jt_vec3){c0[3], c0[4], c0[5]}, phi);
        double want[6] = {f.x, f.y, f.z, m.x, m.y, m.z};
        for (int k = 0; k < 6; k++) {
            assert_close(c1[k], want[k], 1e-12);
        }
    }
    for (double t = -85; t <= 85; t += 17) {
        double cy[6], cz[6];
        jt_estimate_body_coeffs(&e, 0, t, cy);
        jt_estimate_body_coeffs(&e, t, 0, cz);
        assert_close(cy[1], cz[2], 1e-13);
        assert_close(cy[5], -cz[4], 1e-13);
        assert_close(cy[0], cz[0], 1e-13);
    }
}

/* CX depends on alpha_c only (even in it); flow from behind (alpha_c -> 180 - alpha_c): the
 * axial force turns and scales by ca180/ca0, the cross-flow terms are symmetric about 90 deg,
 * the slender-body terms scale by -tan(alpha_c / 2) (Jorgensen's cos(alpha_c / 2) factor). */
static void test_axial_and_reverse_flow(void **state)
{
    (void)state;
    jt_body_shape s = tank();
    jt_store_estimate e = resolved(&s, 0.0, 1.3), ev = resolved(&s, 1.2, 1.3);
    for (double ac = 5; ac < 90; ac += 10) {
        double fwd[6], back[6], mix[6], other[6], ab, bb;
        double a = ac * pi / 180;
        jt_estimate_body_coeffs(&e, ac, 0, fwd);
        jt_estimate_body_coeffs(&e, -ac, 0, other);
        assert_close(fwd[0], other[0], 1e-15);
        /* the same alpha_c through both angles: cos ac = cos a cos b */
        jt_estimate_body_coeffs(&e, 0.5 * ac, acos(cos(a) / cos(0.5 * a)) * 180 / pi, mix);
        assert_close(mix[0], fwd[0], 1e-13);
        /* base first in the pitch plane: d = (-cos ac, 0, sin ac) */
        jt_dir_to_angles_deg((jt_vec3){-cos(a), 0, sin(a)}, &ab, &bb);
        jt_estimate_body_coeffs(&e, ab, bb, back);
        assert_close(back[0], -fwd[0] * 0.25 / 0.15, 1e-13);
        assert_close(back[2], -tan(a / 2) * fwd[2], 1e-12);
        assert_close(back[4], -tan(a / 2) * fwd[4], 1e-12);
        double vf[6], vb[6], pf[6], pb[6];
        jt_estimate_body_coeffs(&ev, ac, 0, vf);
        jt_estimate_body_coeffs(&ev, ab, bb, vb);
        jt_estimate_body_coeffs(&e, ac, 0, pf);
        jt_estimate_body_coeffs(&e, ab, bb, pb);
        assert_close(vb[2] - pb[2], vf[2] - pf[2], 1e-12); /* cross-flow part symmetric */
    }
    double c[6];
    jt_estimate_body_coeffs(&ev, 0, 180, c); /* straight from behind: only the base-first C_A */
    assert_close(c[0], 0.25, 1e-15);
    for (int k = 1; k < 6; k++) {
        assert_close(c[k], 0, 1e-15);
    }
}

/* The index of the grid direction within 1e-9 of d, -1 when none. */
static int find_direction(const double (*g)[2], int n, jt_vec3 d)
{
    for (int i = 0; i < n; i++) {
        if (jt_vec3_dist(jt_dir_from_angles_deg(g[i][0], g[i][1]), d) < 1e-9) {
            return i;
        }
    }
    return -1;
}

/* The grid against brute force: every point of the full (alpha, beta) lattice, alpha in
 * [-90, 90] and beta in [-180, 180], is a direction of the grid, and no two grid rows are the
 * same direction. */
static void check_grid(double step)
{
    double(*g)[2] = NULL;
    int n = 0, m = (int)round(90 / step);
    assert_int_equal(jt_estimate_sphere_grid(step, &g, &n, NULL), JT_OK);
    assert_int_equal(n, 8 * m * m - 4 * m + 2);
    for (int i = 0; i < n; i++) {
        jt_vec3 di = jt_dir_from_angles_deg(g[i][0], g[i][1]);
        for (int j = 0; j < i; j++) {
            assert_true(jt_vec3_dist(di, jt_dir_from_angles_deg(g[j][0], g[j][1])) > 1e-6);
        }
    }
    for (int i = -m; i <= m; i++) {
        for (int j = -2 * m; j <= 2 * m; j++) {
            jt_vec3 d = jt_dir_from_angles_deg(i * step, j * step);
            if (find_direction((const double(*)[2])g, n, d) < 0) {
                fail_msg("step %g: the direction (%g, %g) deg is not in the grid", step, i * step,
                         j * step);
            }
        }
    }
    free(g);
}

static void test_sphere_grid(void **state)
{
    (void)state;
    check_grid(90); /* +-x, +-y, +-z */
    check_grid(30);
    check_grid(5);
    /* the x = 0 great circle: reached only at alpha = +-90, which a grid of alpha in (-90, 90)
       plus the two poles misses (a store's cross flow from above with sideslip) */
    double(*g)[2] = NULL;
    int n = 0;
    assert_int_equal(jt_estimate_sphere_grid(30, &g, &n, NULL), JT_OK);
    assert_true(find_direction((const double(*)[2])g, n, (jt_vec3){0, 0.5, sqrt(0.75)}) >= 0);
    free(g);
    jt_error err = {0};
    assert_int_equal(jt_estimate_sphere_grid(7, &g, &n, &err), JT_ERR_INPUT);
    assert_non_null(strstr(err.message, "divides 90"));
    assert_null(g);
}

static void test_bad_inputs(void **state)
{
    (void)state;
    jt_body_shape s = tank();
    jt_body_props p;
    jt_error err = {0};
    s.nose_length = 0.1; /* shorter than the radius: no tangent ogive */
    assert_int_equal(jt_body_props_from_shape(&s, &p, &err), JT_ERR_INPUT);
    assert_string_equal(err.field, "store.nose.length");
    jt_store_estimate e = jt_store_estimate_default(), r;
    s = tank();
    assert_int_equal(jt_body_props_from_shape(&s, &e.body, NULL), JT_OK);
    assert_int_equal(jt_store_estimate_resolve(&e, &r, &err), JT_ERR_INPUT);
    assert_string_equal(err.field, "aero.axial_force");
    double x[] = {0, 1, 0.5}, rr[] = {0, 0.1, 0.1};
    assert_int_equal(jt_body_props_from_profile(x, rr, 3, &p, &err), JT_ERR_INPUT);
    assert_non_null(strstr(err.message, "point 3"));
}

static const char tank_yaml[] = "# the issue-7 tank\n"
                                "store:\n"
                                "  length: 3 m\n"
                                "  diameter: 50 cm\n"
                                "  nose: {shape: ogive, length: 0.9 m}\n"
                                "  tail: {shape: ogive, length: 0.6, base_diameter: 0.1 m}\n"
                                "reference:\n"
                                "  moment_point: 1.4 m\n"
                                "aero:\n"
                                "  axial_force: 0.15\n"
                                "  axial_force_base_first: 0.25\n"
                                "  cross_flow_drag: 0.8\n";


static void test_cli_to_polar(void **state)
{
    (void)state;
    char yaml[512], csv[512], h5[512];
    jt_test_tmpdir_path(yaml, sizeof yaml, "tank.yaml");
    jt_test_tmpdir_path(csv, sizeof csv, "tank_samples.csv");
    jt_test_tmpdir_path(h5, sizeof h5, "tank.h5");
    jt_test_write_file(yaml, tank_yaml);
    const char *est[] = {cli, "estimate", "store", yaml, "-o", csv, "--step", "30", NULL};
    jt_test_run_ok(est);
    char *text = jt_test_read_file(csv);
    assert_non_null(text);
    assert_non_null(strstr(text, "\ncase,alpha_deg,beta_deg,CX,CY,CZ,Cl,Cm,Cn\n"));
    int rows = 0;
    for (const char *p = text; (p = strchr(p, '\n')) != NULL; p++) {
        rows += p[1] == 'a';
    }
    assert_int_equal(rows, 62); /* 8 m^2 - 4 m + 2, m = 3 */
    free(text);
    const char *build[] = {cli, "polar", "build", "--samples", csv, "-o", h5, "--quiet", NULL};
    jt_test_run_ok(build);

    jt_store_estimate e = jt_store_estimate_default(), r;
    jt_body_shape s = tank();
    assert_int_equal(jt_body_props_from_shape(&s, &e.body, NULL), JT_OK);
    e.moment_x = 1.4;
    e.ca0 = 0.15;
    e.ca180 = 0.25;
    e.regime = JT_CDN_GIVEN;
    e.cdn = 0.8;
    assert_int_equal(jt_store_estimate_resolve(&e, &r, NULL), JT_OK);
    /* (90, 30): on the x = 0 circle, a sample the polar must reproduce, not interpolate */
    static const char *const at[][2] = {{"30", "60"}, {"-60", "150"}, {"0", "-90"}, {"90", "30"}};
    for (int i = 0; i < 4; i++) {
        double got[6], want[6];
        jt_test_polar_lookup(h5, at[i][0], at[i][1], got);
        jt_estimate_body_coeffs(&r, atof(at[i][0]), atof(at[i][1]), want);
        for (int k = 0; k < 6; k++) {
            assert_close(got[k], want[k], 1e-6 + 1e-6 * fabs(want[k]));
        }
    }
}

/* A profile in the YAML (with units) gives the cone-cylinder's closed-form coefficients. */
static void test_cli_profile(void **state)
{
    (void)state;
    char yaml[512], csv[512];
    jt_test_tmpdir_path(yaml, sizeof yaml, "profile.yaml");
    jt_test_tmpdir_path(csv, sizeof csv, "profile.csv");
    jt_test_write_file(yaml, "store:\n"
                             "  profile: [[0, 0], [60 cm, 0.1 m], [2 m, 0.1]]\n"
                             "reference: {moment_point: 0.9 m}\n"
                             "aero: {axial_force: 0.2, cross_flow_drag: 0, eta: auto}\n");
    const char *argv[] = {cli, "estimate", "store", yaml, "-o", csv, "--step", "45", NULL};
    jt_test_run_ok(argv);
    char *text = jt_test_read_file(csv);
    assert_non_null(text);
    const char *row = strstr(text, "\na+45_b+0,");
    assert_non_null(row);
    double v[8];
    assert_int_equal(sscanf(row + 10, "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3],
                            &v[4], &v[5], &v[6], &v[7]),
                     8);
    free(text);
    double a = pi / 4, k = sin(2 * a) * cos(a / 2), r = 0.1, a_b = pi * r * r;
    double volume = pi * r * r * (0.6 / 3 + 1.4);
    assert_close(v[2], -0.2 * cos(a) * cos(a), 1e-14);
    assert_close(v[4], -k, 1e-14); /* C_N = (A_b/A_r) k with A_r = A_b */
    assert_close(v[6], (volume - a_b * 1.1) / (a_b * 2.0) * k, 1e-12);
}

/* Every warning as "path:line: field: message\n", in the order given. */
typedef struct warn_log {
    int n;
    char text[8192];
} warn_log;

static void log_warning(void *ctx, const char *path, int line, const char *field,
                        const char *message)
{
    warn_log *w = ctx;
    size_t used = strlen(w->text);
    snprintf(w->text + used, sizeof w->text - used, "%s:%d: %s: %s\n", path, line, field,
             message);
    w->n++;
}

static const char pod_yaml[] = "# a cargo pod with hemispherical ends, l/d 2.5\n"
                               "store:\n"
                               "  length: 2 m\n"
                               "  diameter: 0.8 m\n"
                               "  nose: {shape: ellipse, length: 0.4 m}\n"
                               "  tail: {shape: ellipse, length: 0.4 m}\n"
                               "aero:\n"
                               "  axial_force: 0.2\n";

/* Jorgensen's method is for slender bodies with pointed noses: each place a body leaves that
 * range is one warning at its key (the estimate is made all the same); a pointed tank none. */
static void test_range_warnings(void **state)
{
    (void)state;
    char yaml[512], want[4096];
    jt_test_tmpdir_path(yaml, sizeof yaml, "pod.yaml");
    warn_log w = {0};
    jt_sink sink = {log_warning, &w};
    jt_store_estimate e;
    jt_error err = {0};
    jt_test_write_file(yaml, tank_yaml);
    assert_int_equal(jt_store_estimate_read(yaml, &sink, &e, &err), JT_OK);
    assert_int_equal(w.n, 0);
    jt_test_write_file(yaml, pod_yaml);
    assert_int_equal(jt_store_estimate_read(yaml, &sink, &e, &err), JT_OK);
    snprintf(want, sizeof want,
             "%s:5: store.nose.shape: ellipse: a blunt (rounded) nose; Jorgensen's method (NASA TR "
             "R-474) is for slender bodies with pointed noses (ogive, cone) and a slowly growing "
             "radius, which a rounded nose is not: its coefficients here are outside the "
             "method's range, so compare them with CFD or a wind-tunnel polar before a clearance "
             "rests on them\n"
             "%s:6: store.tail.shape: ellipse: a blunt (rounded) tail; Jorgensen's method (NASA TR "
             "R-474) is for slender bodies with pointed noses (ogive, cone) and a slowly varying "
             "radius along the body; a rounded tail's closure and its separation are not in it: "
             "its coefficients here are outside the method's range, so compare them with CFD or "
             "a wind-tunnel polar before a clearance rests on them\n"
             "%s:3: store.length: a fineness ratio l/d of 2.5, below 3: Jorgensen's method (NASA "
             "TR R-474) is for slender bodies with pointed noses, its cross-flow factor eta "
             "fitted for l/d 3 to 40: a stubby body is outside the method's range\n",
             yaml, yaml, yaml);
    assert_string_equal(w.text, want);
    assert_int_equal(w.n, 3);
    /* the rounded ends close the body exactly: no base, so no slender-body damping at all */
    assert_true(e.body.base_area == 0.0);
    jt_store_estimate r;
    assert_int_equal(jt_store_estimate_resolve(&e, &r, &err), JT_OK);
    assert_true(jt_estimate_store_damping(&r).cmq == 0.0);
    /* a profile whose nose rises at 60 deg: blunt, though it starts at a point */
    w = (warn_log){0};
    jt_test_write_file(yaml, "store:\n  profile:\n    - [0, 0]\n    - [0.1, 0.17320508]\n"
                             "    - [3, 0.17320508]\n    - [3.5, 0]\n"
                             "aero: {axial_force: 0.2}\n");
    assert_int_equal(jt_store_estimate_read(yaml, &sink, &e, &err), JT_OK);
    snprintf(want, sizeof want,
             "%s:4: store.profile[1]: a blunt nose (the profile's first segment rises steeper "
             "than 45 deg); Jorgensen's method (NASA TR R-474) is for slender bodies with pointed "
             "noses (ogive, cone): its coefficients here are outside the method's range, so "
             "compare them with CFD or a wind-tunnel polar\n", yaml);
    assert_string_equal(w.text, want);
    /* the CLI says them once each, through its warning sink, and writes the samples */
    char csv[512];
    jt_test_tmpdir_path(csv, sizeof csv, "pod.csv");
    jt_test_write_file(yaml, pod_yaml);
    const char *argv[] = {cli, "estimate", "store", yaml, "-o", csv, NULL};
    jt_test_output o = jt_test_run_output(argv);
    assert_int_equal(o.code, 0);
    const char *p = strstr(o.err, "warning: ");
    int count = 0;
    for (; p != NULL; p = strstr(p + 1, "warning: ")) {
        count++;
    }
    assert_int_equal(count, 3);
    assert_non_null(strstr(o.err, "pod.yaml:5: store.nose.shape: ellipse: a blunt (rounded) "
                                  "nose;"));
    assert_non_null(strstr(o.out, "cmq 0, cnr 0 per rad of rate l_r / 2V (a closed body: none; "
                                  "docs/case.md, store.damping)\n"));
    jt_test_output_free(&o);
}

static void test_cli_errors(void **state)
{
    (void)state;
    char yaml[512], csv[512];
    jt_test_tmpdir_path(yaml, sizeof yaml, "bad.yaml");
    jt_test_tmpdir_path(csv, sizeof csv, "bad.csv");
    char *bad = jt_test_replace_all(tank_yaml, "  axial_force: 0.15\n", "  axial_forse: 0.15\n");
    jt_test_write_file(yaml, bad);
    free(bad);
    const char *argv[] = {cli, "estimate", "store", yaml, "-o", csv, NULL};
    jt_test_output r = jt_test_run_output(argv);
    assert_int_equal(r.code, 4);
    assert_non_null(strstr(r.err, "bad.yaml:10"));
    assert_non_null(strstr(r.err, "axial_forse"));
    jt_test_output_free(&r);
    /* a library check on the shape points at the key it names */
    bad = jt_test_replace_all(tank_yaml, "length: 0.9 m}", "length: 0.1 m}");
    jt_test_write_file(yaml, bad);
    free(bad);
    r = jt_test_run_output(argv);
    assert_int_equal(r.code, 4);
    assert_non_null(strstr(r.err, "bad.yaml:5:"));
    assert_non_null(strstr(r.err, "store.nose.length"));
    jt_test_output_free(&r);
    r = jt_test_cli("estimate", "fuselage", NULL);
    assert_int_equal(r.code, 2);
    jt_test_output_free(&r);
    const char *step[] = {cli, "estimate", "store", yaml, "-o", csv, "--step", "7", NULL};
    jt_test_write_file(yaml, tank_yaml);
    r = jt_test_run_output(step);
    assert_int_equal(r.code, 2);
    assert_non_null(strstr(r.err, "divide 90"));
    jt_test_output_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cone_cylinder_integrals),
        cmocka_unit_test(test_tank_integrals_by_quadrature),
        cmocka_unit_test(test_slender_body_limit),
        cmocka_unit_test(test_cross_flow_term),
        cmocka_unit_test(test_tank_against_strip_quadrature),
        cmocka_unit_test(test_damping_against_strip_quadrature),
        cmocka_unit_test(test_matches_example_tank_model),
        cmocka_unit_test(test_eta_table),
        cmocka_unit_test(test_roll_symmetry),
        cmocka_unit_test(test_axial_and_reverse_flow),
        cmocka_unit_test(test_sphere_grid),
        cmocka_unit_test(test_bad_inputs),
        cmocka_unit_test(test_cli_to_polar),
        cmocka_unit_test(test_cli_profile),
        cmocka_unit_test(test_cli_errors),
        cmocka_unit_test(test_range_warnings),
    };
    return cmocka_run_group_tests(tests, jt_test_tmpdir_setup, jt_test_tmpdir_teardown);
}
