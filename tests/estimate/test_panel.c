/* The fuselage panel method (src/estimate/panel*.c). Oracles: one triangle's exact influence
 * against a fine quadrature and its own limits (+-1/2 normal velocity on its two faces); Lamb's
 * closed-form potential flow around a prolate spheroid, itself checked first (zero normal
 * velocity on the surface, the freestream far away, Lamb's added-mass coefficients k1, k2 for
 * a:b = 4); the issue's ~1 % at 0.2 body lengths for axial, cross and oblique flow; a closed
 * body's zero net source; exact linearity in the freestream; and the samples CSV read back by
 * the polar stage. bench/bench_panel.c times builds of 2k-10k panels. */
#define _POSIX_C_SOURCE 200809L /* setenv-free getenv, clock */

#include "jt_test.h"
#include "jt_spheroid.h"

#include "estimate/panel_impl.h"
#include "jettison/example.h"
#include "jettison/estimate.h"
#include "jettison/panel.h"
#include "jettison/polar.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double pi = 3.14159265358979323846;

static void test_lamb_formula(void **state)
{
    (void)state;
    lamb s = lamb_make(4, 1);
    /* Lamb's table of the spheroid's inertia coefficients: a/b = 3.99, k1 = 0.082, k2 = 0.860 */
    assert_close(s.alpha0 / (2 - s.alpha0), 0.082, 1.5e-3);
    assert_close(s.beta0 / (2 - s.beta0), 0.860, 1.5e-3);
    jt_vec3 V = jt_vec3_normalize(jt_vec3_make(0.8, -0.3, 0.5));
    for (int i = 1; i < 12; i++) {
        for (int k = 0; k < 7; k++) {
            double th = pi * i / 12, ph = 0.9 * k;
            /* just outside the surface: lambda = 0 is the body */
            jt_vec3 n = spheroid_normal(4, 1, th, ph);
            jt_vec3 p = jt_vec3_add(spheroid_point(4, 1, th, ph), jt_vec3_scale(n, 1e-9));
            assert_close(jt_vec3_dot(lamb_velocity(&s, V, p), n), 0, 1e-6);
        }
    }
    jt_vec3 far = lamb_velocity(&s, V, jt_vec3_make(300, 200, -100));
    assert_close(jt_vec3_dist(far, V), 0, 1e-5);
    /* the equator's speed in axial flow is 1 + k1, in cross flow (at 90 deg to it) 1 + k2 */
    jt_vec3 eq = jt_vec3_make(0, 1 + 1e-9, 0);
    assert_close(lamb_velocity(&s, jt_vec3_make(1, 0, 0), eq).x, 2 / (2 - s.alpha0), 1e-6);
    assert_close(lamb_velocity(&s, jt_vec3_make(0, 0, 1), eq).z, 2 / (2 - s.beta0), 1e-6);
}

/* ---- one triangle -------------------------------------------------------------------------- */

static jt_tri_panel sample_triangle(void)
{
    jt_tri_panel t = {.q = {{0.1, -0.2, 0.05}, {1.3, 0.1, -0.1}, {0.4, 0.9, 0.3}}};
    jt_tri_panel_init(&t);
    return t;
}

/* Midpoint rule on 4^depth similar sub-triangles: an independent, slowly converging oracle. */
static jt_vec3 quadrature(jt_vec3 q0, jt_vec3 q1, jt_vec3 q2, jt_vec3 p, int depth)
{
    if (depth == 0) {
        jt_tri_panel t = {.q = {q0, q1, q2}};
        jt_tri_panel_init(&t);
        double om;
        return jt_tri_source_far(&t, p, &om);
    }
    jt_vec3 m01 = jt_vec3_scale(jt_vec3_add(q0, q1), 0.5),
            m12 = jt_vec3_scale(jt_vec3_add(q1, q2), 0.5);
    jt_vec3 m20 = jt_vec3_scale(jt_vec3_add(q2, q0), 0.5);
    jt_vec3 v = quadrature(q0, m01, m20, p, depth - 1);
    v = jt_vec3_add(v, quadrature(m01, q1, m12, p, depth - 1));
    v = jt_vec3_add(v, quadrature(m20, m12, q2, p, depth - 1));
    return jt_vec3_add(v, quadrature(m01, m12, m20, p, depth - 1));
}

static void test_triangle_influence(void **state)
{
    (void)state;
    jt_tri_panel t = sample_triangle();
    double om;
    /* a source sheet's normal velocity jumps by sigma: +1/2 on the outer face, -1/2 inside */
    jt_vec3 out = jt_tri_source_exact(&t, jt_vec3_add(t.c, jt_vec3_scale(t.n, 1e-10)), &om);
    assert_close(jt_vec3_dot(out, t.n), 0.5, 1e-9);
    assert_close(om, 2 * pi, 1e-8);
    jt_vec3 in = jt_vec3_sub(t.c, jt_vec3_scale(t.n, 1e-10));
    assert_close(jt_vec3_dot(jt_tri_source_exact(&t, in, &om), t.n), -0.5, 1e-9);
    assert_close(jt_tri_source_exact(&t, t.c, &om).x, out.x, 1e-8); /* in-plane: outer limit */
    assert_close(om, 2 * pi, 1e-12);
    /* near (half a diameter off the plane, off-centre) against the quadrature */
    jt_vec3 near = jt_vec3_add(jt_vec3_make(1.0, 0.6, 0.1), jt_vec3_scale(t.n, 0.3));
    jt_vec3 ve = jt_tri_source_exact(&t, near, &om);
    /* the midpoint rule's error is O(h^2): Richardson on 4^6 and 4^7 sub-triangles */
    jt_vec3 q6 = quadrature(t.q[0], t.q[1], t.q[2], near, 6);
    jt_vec3 q7 = quadrature(t.q[0], t.q[1], t.q[2], near, 7);
    jt_vec3 vq = jt_vec3_scale(jt_vec3_sub(jt_vec3_scale(q7, 4), q6), 1.0 / 3.0);
    printf("near-field: exact (%.10f %.10f %.10f), quadrature (%.10f %.10f %.10f)\n", ve.x, ve.y,
           ve.z, vq.x, vq.y, vq.z);
    assert_true(jt_vec3_dist(ve, vq) < 1e-8 * jt_vec3_norm(ve));
    /* far away the point source: its quadrupole error falls as 1/distance^2, ~2e-3 of the
     * panel's own velocity at 6 longest sides, 6e-4 at 10 (the default switch) */
    for (int k = 0; k < 6; k++) {
        jt_vec3 dir = jt_vec3_normalize(jt_vec3_make(cos(k), sin(2.0 * k), 0.5 - 0.2 * k));
        for (int r = 6; r <= 10; r += 4) {
            jt_vec3 p = jt_vec3_add(t.c, jt_vec3_scale(dir, r * t.diameter));
            double of;
            jt_vec3 vx = jt_tri_source_exact(&t, p, &om), vf = jt_tri_source_far(&t, p, &of);
            double rel = jt_vec3_dist(vx, vf) / jt_vec3_norm(vx);
            printf("point source at %2d longest sides: relative error %.2e\n", r, rel);
            assert_true(rel < 0.1 / (r * r));
            double scale = t.area / (r * r * t.diameter * t.diameter); /* the largest |om| */
            assert_close(om, of, 0.1 / (r * r) * scale);
        }
    }
}

/* ---- the spheroid --------------------------------------------------------------------------- */

typedef struct probe {
    const char *name;
    jt_vec3 p;
} probe;

/* Points d from the surface of the a:b spheroid: ahead, aft, beside, above, and off-axis. */
static int probes_at(double a, double b, double d, probe out[6])
{
    double th = pi / 3, ph = pi / 4;
    jt_vec3 off =
        jt_vec3_add(spheroid_point(a, b, th, ph), jt_vec3_scale(spheroid_normal(a, b, th, ph), d));
    probe p[] = {{"ahead", {a + d, 0, 0}},  {"aft", {-a - d, 0, 0}},
                 {"beside", {0, b + d, 0}}, {"above", {0, 0, -(b + d)}},
                 {"off-axis", off},         {"nose-side", {0.9 * a, 0, 0}}};
    /* the last: level with the nose, d from the surface point nearest it, sideways */
    double th2 = acos(0.9);
    jt_vec3 s = spheroid_point(a, b, th2, -pi / 2);
    p[5].p = jt_vec3_add(s, jt_vec3_scale(spheroid_normal(a, b, th2, -pi / 2), d));
    memcpy(out, p, sizeof p);
    return 6;
}

static const jt_vec3 flows[] = {{1, 0, 0}, {0, 0, 1}, {0, 1, 0}, {0.8, -0.36, 0.48}};
static const char *const flow_names[] = {"axial", "cross z", "cross y", "oblique"};

/* Largest |U_panel - U_lamb| / |U_inf| over the probes at distance d and the four flows. */
static double max_error(const jt_panel *p, double a, double b, double d, bool print)
{
    lamb s = lamb_make(a, b);
    probe pr[6];
    int n = probes_at(a, b, d, pr);
    double worst = 0;
    for (int f = 0; f < 4; f++) {
        for (int i = 0; i < n; i++) {
            jt_vec3 v;
            jt_error err;
            assert_int_equal(jt_panel_velocity(p, flows[f], pr[i].p, &v, &err), JT_OK);
            jt_vec3 ref = lamb_velocity(&s, flows[f], pr[i].p);
            double e = jt_vec3_dist(v, ref);
            worst = fmax(worst, e);
            if (print) {
                printf("  %-8s %-9s |U-U_inf| lamb %.5f  panel error %.2e\n", flow_names[f],
                       pr[i].name, jt_vec3_dist(ref, flows[f]), e);
            }
        }
    }
    return worst;
}

static jt_panel *build(const jt_mesh *m, const jt_panel_opts *o)
{
    jt_panel *p = NULL;
    jt_error err;
    jt_status st = jt_panel_build(m, o, &p, &err);
    if (st != JT_OK) {
        char buf[1024];
        fail_msg("%s", jt_error_format(&err, buf, sizeof buf));
    }
    return p;
}

static void test_spheroid_accuracy(void **state)
{
    (void)state;
    jt_mesh *m = spheroid_mesh(4, 1, 64, 32, false, 0);
    jt_panel *p = build(m, NULL);
    const jt_panel_report *r = jt_panel_get_report(p);
    printf("4:1 spheroid, %d panels, assembly %.2f s, LU + solve %.2f s\n", r->panels,
           r->seconds_assemble, r->seconds_factor);
    assert_int_equal(r->flipped_parts, 0);
    assert_close(r->volume, 4.0 / 3.0 * pi * 4, 0.01 * 4.0 / 3.0 * pi * 4);
    /* the criterion: 0.2 body lengths (L = 2a) from the surface */
    double e = max_error(p, 4, 1, 0.2 * 8, true);
    printf("max error at 0.2 L: %.2e |U_inf|\n", e);
    assert_true(e < 0.01);
    /* closer in the flat panels' first-order error shows more (printed, not asserted) */
    printf("max error at 0.05 L: %.2e |U_inf|\n", max_error(p, 4, 1, 0.05 * 8, false));
    for (int k = 0; k < 3; k++) {
        printf("net source %c %.2e, max normal velocity %.2e\n", "xyz"[k], r -> net_source[k],
               r -> max_normal[k]);
        assert_true(fabs(r->net_source[k]) < 1e-3);
        assert_true(r->max_normal[k] < 1e-9);
    }
    jt_panel_destroy(p);
    jt_mesh_destroy(m);
}

/* Just outside every 7th centroid, through the public API: no flow through the surface. */
static void test_spheroid_no_through_flow(void **state)
{
    (void)state;
    jt_mesh *m = spheroid_mesh(4, 1, 40, 24, false, 0);
    jt_panel *p = build(m, NULL);
    const double *xyz = jt_mesh_vertices(m);
    const int *tri = jt_mesh_triangles(m);
    double worst = 0;
    for (int i = 0; i < jt_mesh_triangle_count(m); i += 7) {
        jt_tri_panel t;
        for (int c = 0; c < 3; c++) {
            memcpy(&t.q[c], xyz + 3 * tri[3 * i + c], sizeof t.q[c]);
        }
        jt_tri_panel_init(&t);
        jt_vec3 x = jt_vec3_add(t.c, jt_vec3_scale(t.n, 1e-7 * t.diameter));
        for (int f = 0; f < 4; f++) {
            jt_vec3 v;
            jt_error err;
            assert_int_equal(jt_panel_velocity(p, flows[f], x, &v, &err), JT_OK);
            worst = fmax(worst, fabs(jt_vec3_dot(v, t.n)));
        }
    }
    printf("max |U.n| just outside the centroids: %.2e\n", worst);
    assert_true(worst < 1e-5);
    jt_panel_destroy(p);
    jt_mesh_destroy(m);
}

static void test_linearity(void **state)
{
    (void)state;
    jt_mesh *m = spheroid_mesh(3, 1, 24, 16, false, 0);
    jt_panel *p = build(m, NULL);
    jt_vec3 x = {1.1, 0.7, -1.3}, e[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, ve[3];
    jt_error err;
    for (int k = 0; k < 3; k++) {
        assert_int_equal(jt_panel_velocity(p, e[k], x, &ve[k], &err), JT_OK);
    }
    uint64_t seed = 7;
    for (int i = 0; i < 20; i++) {
        jt_vec3 u = {40 * (jt_test_uniform(&seed) - 0.5), 40 * (jt_test_uniform(&seed) - 0.5),
                     40 * (jt_test_uniform(&seed) - 0.5)};
        jt_vec3 v, sum = u;
        assert_int_equal(jt_panel_velocity(p, u, x, &v, &err), JT_OK);
        for (int k = 0; k < 3; k++) {
            sum = jt_vec3_add(sum, jt_vec3_scale(jt_vec3_sub(ve[k], e[k]), jt_vec3_get(u, k)));
        }
        assert_true(jt_vec3_dist(v, sum) < 1e-13 * jt_vec3_norm(u));
        /* the difference vector is the same thing for U_inf = -d */
        double al = 180 * jt_test_uniform(&seed) - 90, be = 360 * jt_test_uniform(&seed) - 180;
        jt_vec3 d = jt_dir_from_angles_deg(al, be), dv, vd;
        assert_int_equal(jt_panel_difference_vector(p, x, al, be, &dv, &err), JT_OK);
        assert_int_equal(jt_panel_velocity(p, jt_vec3_scale(d, -1), x, &vd, &err), JT_OK);
        assert_true(jt_vec3_dist(dv, jt_vec3_add(vd, d)) < 1e-14);
    }
    jt_panel_destroy(p);
    jt_mesh_destroy(m);
}

/* The sphere: Phi = V.x (1 + R^3 / (2 r^3)), U = V + R^3/(2 r^3) (V - 3 (V.e) e), e = x / r.
 * Flat panels converge to about first order (measured: the error roughly halves, not quarters,
 * as the panel size halves), so the assertion is that it falls, and where it ends. */
static void test_sphere(void **state)
{
    (void)state;
    const int res[][2] = {{12, 24}, {24, 48}, {40, 80}};
    double last = 1;
    for (int i = 0; i < 3; i++) {
        jt_mesh *m = spheroid_mesh(1, 1, res[i][0], res[i][1], false, 0);
        jt_panel *p = build(m, NULL);
        double worst = 0;
        for (int k = 0; k < 20; k++) {
            double th = pi * (k + 0.5) / 20, ph = 0.7 * k;
            jt_vec3 e = spheroid_point(1, 1, th, ph), x = jt_vec3_scale(e, 1.4), v;
            jt_vec3 V = flows[k % 4];
            jt_vec3 dip = jt_vec3_sub(V, jt_vec3_scale(e, 3 * jt_vec3_dot(V, e)));
            jt_vec3 ref = jt_vec3_add(V, jt_vec3_scale(dip, 0.5 / (1.4 * 1.4 * 1.4)));
            jt_error err;
            assert_int_equal(jt_panel_velocity(p, V, x, &v, &err), JT_OK);
            worst = fmax(worst, jt_vec3_dist(v, ref));
        }
        printf("sphere, %5d panels: max error at 0.2 D %.2e |U_inf|\n",
               jt_panel_get_report(p)->panels, worst);
        assert_true(worst < 0.85 * last);
        last = worst;
        jt_panel_destroy(p);
        jt_mesh_destroy(m);
    }
    assert_true(last < 0.006);
}

/* Convergence with the panel count, 4:1 and 6:1 (printed; the finest must meet 1 %). */
static void test_convergence(void **state)
{
    (void)state;
    const int res[][2] = {{12, 8}, {20, 12}, {32, 16}, {48, 24}};
    const double ratio[] = {4, 6};
    for (int q = 0; q < 2; q++) {
        double a = ratio[q], e = 1;
        printf("%g:1 spheroid: panels, max error / |U_inf| at 0.2 L and 0.05 L\n", a);
        for (int i = 0; i < 4 - q; i++) { /* 6:1 at 4560 panels: bench_panel's job */
            jt_mesh *m = spheroid_mesh(a, 1, res[i][0] * (q + 1), res[i][1], false, 0);
            jt_panel *p = build(m, NULL);
            e = max_error(p, a, 1, 0.4 * a, false);
            printf("  %6d  %.2e  %.2e\n", jt_panel_get_report(p)->panels, e,
                   max_error(p, a, 1, 0.1 * a, false));
            jt_panel_destroy(p);
            jt_mesh_destroy(m);
        }
        assert_true(e < 0.01);
    }
}

static void test_far_field_switch(void **state)
{
    (void)state;
    jt_mesh *m = spheroid_mesh(4, 1, 40, 20, false, 0);
    jt_panel_opts o = jt_panel_opts_default();
    jt_panel *lumped = build(m, &o);
    o.far_ratio = 0;
    jt_panel *exact = build(m, &o);
    probe pr[6];
    int n = probes_at(4, 1, 1.6, pr);
    for (int i = 0; i < n; i++) {
        jt_vec3 v1, v2;
        jt_error err;
        assert_int_equal(jt_panel_velocity(lumped, flows[3], pr[i].p, &v1, &err), JT_OK);
        assert_int_equal(jt_panel_velocity(exact, flows[3], pr[i].p, &v2, &err), JT_OK);
        assert_true(jt_vec3_dist(v1, v2) < 1e-4);
    }
    jt_panel_destroy(lumped);
    jt_panel_destroy(exact);
    jt_mesh_destroy(m);
}

/* ---- refusals ------------------------------------------------------------------------------- */


static void test_refusals(void **state)
{
    (void)state;
    jt_panel *p = NULL;
    jt_error err;
    jt_mesh *open = spheroid_mesh(4, 1, 16, 8, false, 1);
    assert_int_equal(jt_panel_build(open, NULL, &p, &err), JT_ERR_INPUT);
    assert_null(p);
    assert_string_equal(err.field, "fuselage");
    assert_non_null(strstr(err.message, "3 open"));
    jt_mesh_destroy(open);

    jt_mesh *m = spheroid_mesh(4, 1, 16, 8, false, 0);
    jt_panel_opts o = jt_panel_opts_default();
    o.max_panels = 100;
    assert_int_equal(jt_panel_build(m, &o, &p, &err), JT_ERR_INPUT);
    assert_non_null(strstr(err.message, "coarser mesh"));
    o = jt_panel_opts_default();
    o.parts = (const int[]){3};
    o.n_parts = 1;
    assert_int_equal(jt_panel_build(m, &o, &p, &err), JT_ERR_USAGE);

    p = build(m, NULL);
    jt_vec3 v;
    assert_int_equal(jt_panel_velocity(p, flows[0], jt_vec3_make(1, 0.1, 0), &v, &err),
                     JT_ERR_INPUT);
    assert_non_null(strstr(err.message, "inside the body"));

    /* inside out: flipped with a warning, the same flow */
    jt_test_warnings w = {0};
    o = jt_panel_opts_default();
    o.sink = jt_test_warning_sink(&w);
    jt_mesh *inv = spheroid_mesh(4, 1, 16, 8, true, 0);
    jt_panel *q = build(inv, &o);
    assert_int_equal(w.n, 1);
    assert_non_null(strstr(w.last, "inside out"));
    assert_int_equal(jt_panel_get_report(q)->flipped_parts, 1);
    jt_vec3 x = {4.5, 0.3, 0.2}, v1, v2;
    assert_int_equal(jt_panel_velocity(p, flows[3], x, &v1, &err), JT_OK);
    assert_int_equal(jt_panel_velocity(q, flows[3], x, &v2, &err), JT_OK);
    assert_true(jt_vec3_dist(v1, v2) < 1e-12);
    jt_panel_destroy(q);
    jt_mesh_destroy(inv);
    jt_panel_destroy(p);
    jt_mesh_destroy(m);
}

/* ---- directions and the samples CSV ---------------------------------------------------------- */

static void test_samples_csv(void **state)
{
    (void)state;
    jt_mesh *m = spheroid_mesh(4, 1, 24, 16, false, 0);
    jt_panel *p = build(m, NULL);
    double(*dirs)[2];
    int n;
    jt_error err;
    assert_int_equal(jt_estimate_sphere_grid(15, &dirs, &n, &err), JT_OK);
    char path[600];
    jt_test_tmpdir_path(path, sizeof path, "dv.csv");
    jt_vec3 mount = {4.8, 0, 0}; /* ahead of the nose */
    assert_int_equal(
        jt_panel_difference_vector_samples(p, mount, (const double(*)[2])dirs, n, path, &err),
        JT_OK);
    jt_samples *s = jt_test_samples(JT_KIND_FLOW);
    jt_transform tr = jt_transform_default();
    if (jt_samples_read_csv(path, &tr, s, &err) != JT_OK) {
        char buf[1024];
        fail_msg("%s", jt_error_format(&err, buf, sizeof buf));
    }
    assert_int_equal(jt_samples_count(s), n);
    const jt_sample *v = jt_samples_data(s);
    for (int i = 0; i < n; i++) {
        jt_vec3 dv;
        assert_int_equal(
            jt_panel_difference_vector(p, mount, v[i].alpha_deg, v[i].beta_deg, &dv, &err), JT_OK);
        assert_close(v[i].c[0], dv.x, 1e-15);
        assert_close(v[i].c[1], dv.y, 1e-15);
        assert_close(v[i].c[2], dv.z, 1e-15);
        if (v[i].alpha_deg == 0 && v[i].beta_deg == 0) {
            /* flying nose first: the air ahead of the nose is slowed, dvx > 0 (docs/frames.md) */
            assert_true(dv.x > 0.02);
            assert_close(dv.y, 0, 1e-9);
        }
    }
    jt_samples_destroy(s);
    free(dirs);
    jt_panel_destroy(p);
    jt_mesh_destroy(m);
}

/* The example helicopter's fuselage (src/example), coarse: closed, and the difference vector
 * at the example's mount settles as the panels refine (printed for the report). */
static void test_example_fuselage(void **state)
{
    (void)state;
    const double res[] = {0.1, 0.15}; /* 0.2 (6400 panels): the same to 1e-3 */
    jt_vec3 mount = jt_example_mount_position_heli(), prev = {0, 0, 0};
    for (int i = 0; i < 2; i++) {
        jt_example_opts eo = jt_example_opts_default();
        eo.resolution = res[i];
        jt_mesh *m = NULL;
        jt_error err;
        assert_int_equal(jt_example_helicopter(&eo, &m, &err), JT_OK);
        jt_panel_opts o = jt_panel_opts_default();
        o.parts = (const int[]){0}; /* the fuselage */
        o.n_parts = 1;
        jt_panel *p = build(m, &o);
        jt_vec3 dv, dv10;
        assert_int_equal(jt_panel_difference_vector(p, mount, 0, 0, &dv, &err), JT_OK);
        assert_int_equal(jt_panel_difference_vector(p, mount, 10, 0, &dv10, &err), JT_OK);
        const jt_panel_report *r = jt_panel_get_report(p);
        printf("example fuselage, resolution %.2f: %5d panels (%.1f + %.1f s), mount (%.3f %.3f "
               "%.3f): dv(0, 0) = (%.4f %.4f %.4f), dv(10, 0) = (%.4f %.4f %.4f)\n",
               res[i], r->panels, r->seconds_assemble, r->seconds_factor, mount.x, mount.y, mount.z,
               dv.x, dv.y, dv.z, dv10.x, dv10.y, dv10.z);
        assert_true(jt_vec3_norm(dv) < 0.5);
        if (i > 0) {
            assert_true(jt_vec3_dist(dv, prev) < 0.02);
        }
        prev = dv;
        jt_panel_destroy(p);
        jt_mesh_destroy(m);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lamb_formula),
        cmocka_unit_test(test_triangle_influence),
        cmocka_unit_test(test_spheroid_accuracy),
        cmocka_unit_test(test_spheroid_no_through_flow),
        cmocka_unit_test(test_linearity),
        cmocka_unit_test(test_sphere),
        cmocka_unit_test(test_convergence),
        cmocka_unit_test(test_far_field_switch),
        cmocka_unit_test(test_refusals),
        cmocka_unit_test(test_samples_csv),
        cmocka_unit_test(test_example_fuselage),
    };
    return cmocka_run_group_tests_name("estimate.panel", tests, jt_test_tmpdir_setup,
                                       jt_test_tmpdir_teardown);
}
