/* One flight state's drop against closed forms: on the mount the store moves with the
 * helicopter; with no aerodynamic coefficients it falls as g t^2 / 2 relative to the
 * (unaccelerated) helicopter; the ejectors add the velocity of a constant push over their
 * stroke. Plus determinism and the case file's errors. */
#define _POSIX_C_SOURCE 200809L
#include "jt_test.h"

#include "jettison/atmosphere.h"
#include "jettison/config.h"
#include "jettison/drop.h"
#include "jettison/polar.h"
#include "jettison/units.h"

#include <hdf5.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static char dir[512];
static const double g0 = 9.80665; /* the default constant gravity */

static void save_polar(const char *name, jt_polar_kind kind, const double c[6])
{
    jt_polar *p = jt_test_constant_polar(kind, c, 0.2, 2.5);
    char path[1024];
    jt_error err = {0};
    snprintf(path, sizeof path, "%s/%s.h5", dir, name);
    assert_int_equal(jt_polar_save(p, path, &err), JT_OK);
    jt_polar_destroy(p);
}

static void save_constant_polar(const char *name, jt_polar_kind kind, double value)
{
    const double c[6] = {value};
    save_polar(name, kind, c);
}

static int group_setup(void **state)
{
    (void)state;
    jt_test_mkdtemp(dir, sizeof dir);
    save_constant_polar("zero", JT_KIND_AERO, 0.0);
    save_constant_polar("dv", JT_KIND_FLOW, 0.1);
    const double down[6] = {0, 0, 0.1}; /* a gust down, across the store */
    save_polar("dv_down", JT_KIND_FLOW, down);
    return 0;
}

static int group_teardown(void **state)
{
    (void)state;
    jt_test_rmtree(dir);
    return 0;
}

/* A case file: the Puma (with extra helicopter keys), a 300 kg store on a pylon, with extra
 * store keys and sections. */
static void write_case_carrying(const char *heli_extra, const char *store_extra, const char *rest)
{
    char text[4096];
    snprintf(text, sizeof text,
             "helicopter:\n  data: %s/../data/helicopters/puma.yaml\n%s"
             "store:\n  mass: 300 kg\n  inertia: {ixx: 9.4, iyy: 161, izz: 161}\n"
             "  polar: zero.h5\n  mount: {position: [0.5, 1.6, 1.2]}\n%s%s",
             JT_EXAMPLES_DIR, heli_extra, store_extra, rest);
    jt_test_write_in(dir, "case.yaml", text, NULL, NULL, 0);
}

static void write_case(const char *store_extra, const char *rest)
{
    write_case_carrying("", store_extra, rest);
}

static jt_status load(jt_drop_case **c, jt_error *err)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/case.yaml", dir);
    jt_units *u = NULL;
    jt_status st = jt_units_create(&u, err);
    st = st == JT_OK ? jt_drop_case_load(path, u, c, err) : st;
    jt_units_destroy(u);
    return st;
}

static void fly(jt_drop_result *r, const jt_trim_query *q)
{
    jt_drop_case *c = NULL;
    jt_error err = {0};
    assert_int_equal(load(&c, &err), JT_OK);
    if (jt_drop_run(c, q, r, &err) != JT_OK) {
        fail_msg("%s", err.message);
    }
    jt_drop_case_destroy(c);
}

/* The store's c.g. relative to the helicopter's, NED. */
static jt_vec3 relative(const jt_drop_result *r, const jt_traj_sample *s)
{
    return jt_vec3_sub(s->pos_ned, jt_vec3_scale(r->heli_vel_ned, s->t));
}

static void test_free_fall_after_delay(void **state)
{
    (void)state;
    write_case("  release: {delay: 0.1 s}\n", "simulation: {duration: 1.5 s, rate: 100 Hz}\n");
    jt_drop_result r;
    jt_trim_query q = {.V = 41.16, .R = 2.54, .S = 0, .dt = 0, .altitude = 300};
    fly(&r, &q);
    jt_vec3 start = relative(&r, &r.store.samples[0]);
    for (int i = 0; i < r.store.n; i++) {
        const jt_traj_sample *s = &r.store.samples[i];
        jt_vec3 d = jt_vec3_sub(relative(&r, s), start);
        double tau = s->t > 0.1 ? s->t - 0.1 : 0;
        assert_close(d.x, 0, 1e-9);
        assert_close(d.y, 0, 1e-9);
        assert_close(d.z, 0.5 * g0 * tau * tau, 1e-6);
        assert_close(jt_vec3_norm(s->omega_body), 0, 1e-12);
    }
    jt_drop_result_free(&r);
}

/* Inverse-square gravity at 3 km: the fall follows g(h) of that model, not g0. */
static void test_inverse_square_gravity(void **state)
{
    (void)state;
    write_case("", "simulation: {duration: 1 s, gravity: inverse-square}\n");
    jt_drop_result r;
    jt_trim_query q = {.V = 30, .R = 0, .S = 0, .dt = 0, .altitude = 3000};
    fly(&r, &q);
    jt_gravity g = jt_gravity_default();
    g.kind = JT_GRAVITY_INVERSE_SQUARE;
    double gh = jt_gravity_eval(&g, jt_geometric_altitude(3000.0));
    jt_vec3 d = jt_vec3_sub(relative(&r, &r.store.samples[r.store.n - 1]),
                            relative(&r, &r.store.samples[0]));
    assert_close(d.z, 0.5 * gh, 2e-5); /* g varies by 1.5e-6 over the 5 m fallen */
    assert_true(fabs(d.z - 0.5 * g0) > 1e-3);
    jt_drop_result_free(&r);
}

/* Two symmetric 10 kN ejectors over 0.1 m: constant acceleration a + g along z until the
 * stroke is spent, then g. */
static void test_ejectors(void **state)
{
    (void)state;
    write_case("  release:\n    ejectors:\n"
               "      - {point: [0.4, 0, -0.25], axis: [0, 0, 1], force: 10 kN, stroke: 0.1}\n"
               "      - {point: [-0.4, 0, -0.25], axis: [0, 0, 1], force: 10 kN, "
               "stroke: 0.1}\n",
               "simulation: {duration: 1 s, rate: 100 Hz}\n");
    jt_drop_result r;
    jt_trim_query q = {.V = 0.5, .R = 0, .S = 0, .dt = 0, .altitude = 0};
    fly(&r, &q);
    /* in hover the helicopter is level to a few degrees: compare along its z axis */
    const jt_traj_sample *last = &r.store.samples[r.store.n - 1];
    jt_mat3 heli_from_ned = jt_mat3_transpose(jt_quat_to_mat3(r.heli_q_ned_from_heli));
    jt_vec3 v_rel = jt_mat3_apply(heli_from_ned, jt_vec3_sub(last->vel_ned, r.heli_vel_ned));
    jt_vec3 g_heli = jt_mat3_apply(heli_from_ned, (jt_vec3){0, 0, g0});
    /* the stroke is spent when the push and gravity's share along it have moved it 0.1 m */
    double a = 20000.0 / 300.0, ts = sqrt(2 * 0.1 / (a + g_heli.z));
    /* the push is along heli z; gravity along ned z: v = a ts e_z + g t */
    assert_close(v_rel.z, a * ts + g_heli.z * 1.0, 1e-5);
    assert_close(v_rel.x, g_heli.x * 1.0, 1e-5);
    assert_close(jt_vec3_norm(last->omega_body), 0, 1e-9); /* no net moment */
    jt_drop_result_free(&r);
}

/* x = A^-1 b by Cramer's rule (the test's own, independent of the library's). */
static jt_vec3 solve3(jt_mat3 a, jt_vec3 b)
{
    double(*m)[3] = a.m;
    double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                 m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                 m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    double v[3] = {b.x, b.y, b.z}, x[3];
    for (int k = 0; k < 3; k++) {
        double c[3][3];
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                c[i][j] = j == k ? v[i] : m[i][j];
            }
        }
        x[k] = (c[0][0] * (c[1][1] * c[2][2] - c[1][2] * c[2][1]) -
                c[0][1] * (c[1][0] * c[2][2] - c[1][2] * c[2][0]) +
                c[0][2] * (c[1][0] * c[2][1] - c[1][1] * c[2][0])) /
               det;
    }
    return (jt_vec3){x[0], x[1], x[2]};
}

/* The ejectors push the 6DoF helicopter too: over the stroke the store and the racks part at
 * a_rel = F/m_s + g_z - a_rack, where the rack point accelerates by F_h/m + (I^-1 M_h) x r_rack
 * under F_h = -F z - m_s g (the reaction, and the lost store's weight that the loaded trim
 * carried) and its moment M_h about the c.g. So the stroke ends at v_rel = sqrt(2 s a_rel), a
 * few per cent faster than against a rack that does not recoil. The closed form leaves out the
 * rotor's damping over the 50 ms stroke and the rotation's own terms (omega x r): 1 %. */
static void test_ejectors_recoil(void **state)
{
    (void)state;
    write_case("  release:\n    ejectors:\n"
               "      - {point: [0.4, 0, -0.25], axis: [0, 0, 1], force: 10 kN, stroke: 0.1}\n"
               "      - {point: [-0.4, 0, -0.25], axis: [0, 0, 1], force: 10 kN, "
               "stroke: 0.1}\n",
               "simulation: {duration: 1 s, rate: 100 Hz, helicopter: 6dof}\n");
    jt_drop_result r;
    jt_trim_query q = {.V = 0.5, .R = 0, .S = 0, .dt = 0, .altitude = 0};
    fly(&r, &q);
    assert_true(r.separation.reached);
    jt_mat3 heli_from_ned = jt_mat3_transpose(jt_quat_to_mat3(r.heli_q_ned_from_heli));
    jt_vec3 g = jt_mat3_apply(heli_from_ned, (jt_vec3){0, 0, g0});
    const double ms = 300, f = 20000, stroke = 0.1, m = r.heli.mass.mass;
    jt_vec3 rack = {0.5, 1.6, 1.2 - 0.25}, store = {0.5, 1.6, 1.2}, z = {0, 0, 1};
    jt_vec3 fh = jt_vec3_add(jt_vec3_scale(z, -f), jt_vec3_scale(g, -ms));
    jt_vec3 mh = jt_vec3_add(jt_vec3_cross(rack, jt_vec3_scale(z, -f)),
                             jt_vec3_cross(store, jt_vec3_scale(g, -ms)));
    jt_vec3 alpha = solve3(r.heli.mass.inertia_body, mh);
    double a_rack = jt_vec3_add(jt_vec3_scale(fh, 1 / m), jt_vec3_cross(alpha, rack)).z;
    double a_rel = f / ms + g.z - a_rack, a_fixed = f / ms + g.z + ms * g.z / m;
    double v = sqrt(2 * stroke * a_rel), v_fixed = sqrt(2 * stroke * a_fixed);
    printf("# ejectors against the 6DoF Puma: v_rel at t_s %.4f m/s, closed form %.4f m/s "
           "(a rack that does not recoil: %.4f m/s); t_s %.4f s (%.4f s)\n",
           r.separation.vel_heli.z, v, v_fixed, r.separation.t, sqrt(2 * stroke / a_rel));
    assert_close(r.separation.vel_heli.z, v, 0.01 * v);
    assert_close(r.separation.t, sqrt(2 * stroke / a_rel), 0.01 * r.separation.t);
    assert_true(fabs(v - v_fixed) > 0.03 * v); /* the recoil is what the test sees */
    jt_drop_result_free(&r);
}

/* Two unequal ejectors under a box-shaped store, their feet level with its c.g. (so the pitch
 * moment is -x F cos(theta), no lever from the push's tilt in store axes): while both push, the
 * store translates at a = (F1 + F2)/m + g_z and pitches at alpha = -(x1 F1 + x2 F2)/Iyy; each
 * foot's stroke is (a - x alpha) t^2 / 2 along the rack's axis, so the fore one (pushing
 * harder, it pitches the nose down and so moves its own foot down faster) is spent first;
 * then the other pushes alone. Impulse-momentum over the two phases gives the end-of-stroke
 * velocity and pitch rate; the drop's separation (t_s: both feet at their strokes' end) must
 * match them to the small-angle terms (theta ~ 1 deg: 2e-4). */
static void test_unequal_ejectors(void **state)
{
    (void)state;
    const double m = 100, lx = 2.0, lz = 0.4, iyy = m * (lx * lx + lz * lz) / 12;
    const double f1 = 4000, x1 = 0.5, f2 = 2000, x2 = -0.5, stroke = 0.05;
    char store[1024];
    snprintf(store, sizeof store,
             "  release:\n    ejectors:\n"
             "      - {point: [%g m, 0 m, 0 m], axis: [0, 0, 1], force: %g N, stroke: %g m}\n"
             "      - {point: [%g m, 0 m, 0 m], axis: [0, 0, 1], force: %g N, stroke: %g m}\n",
             x1, f1, stroke, x2, f2, stroke);
    char text[4096], path[1024];
    snprintf(text, sizeof text,
             "helicopter:\n  data: %s/../data/helicopters/puma.yaml\n"
             "store:\n  mass: %g kg\n  inertia: {ixx: 2.67, iyy: %.17g, izz: %.17g}\n"
             "  polar: zero.h5\n  mount: {position: [0.5, 1.6, 1.2]}\n%s"
             "simulation: {duration: 0.3 s, rate: 200 Hz}\n",
             JT_EXAMPLES_DIR, m, iyy, iyy, store);
    snprintf(path, sizeof path, "%s/case.yaml", dir);
    jt_test_write_file(path, text);
    jt_drop_result r;
    jt_trim_query q = {.V = 0.5, .R = 0, .S = 0, .dt = 0, .altitude = 0};
    fly(&r, &q);
    jt_mat3 heli_from_ned = jt_mat3_transpose(jt_quat_to_mat3(r.heli_q_ned_from_heli));
    jt_vec3 g = jt_mat3_apply(heli_from_ned, (jt_vec3){0, 0, g0});
    /* phase 1: both push until the fore foot (x1, the larger push's) is spent */
    double a = (f1 + f2) / m + g.z, alpha = -(x1 * f1 + x2 * f2) / iyy;
    double t1 = sqrt(2 * stroke / (a - x1 * alpha));
    double v1 = a * t1, q1 = alpha * t1, s2 = 0.5 * (a - x2 * alpha) * t1 * t1;
    assert_true(s2 < stroke); /* the aft foot is not spent yet */
    /* phase 2: the aft one alone, its foot's speed v1 - x2 q1 and acceleration a2 - x2 alpha2 */
    double a2 = f2 / m + g.z, alpha2 = -x2 * f2 / iyy;
    double b = v1 - x2 * q1, c2 = 0.5 * (a2 - x2 * alpha2);
    double tau = (-b + sqrt(b * b + 4 * c2 * (stroke - s2))) / (2 * c2);
    double t_s = t1 + tau, v_s = v1 + a2 * tau, q_s = q1 + alpha2 * tau;
    const jt_drop_separation *sep = &r.separation;
    assert_true(sep->reached);
    printf("unequal ejectors: t_s %.6f s (closed form %.6f), w %.6f m/s (%.6f), q %.5f rad/s "
           "(%.5f)\n", sep->t, t_s, sep->vel_heli.z, v_s, sep->omega_store.y, q_s);
    assert_close(sep->t, t_s, 2e-4 * t_s);
    assert_close(sep->vel_heli.z, v_s, 2e-4 * v_s);
    assert_close(sep->omega_store.y, q_s, 2e-4 * fabs(q_s));
    assert_close(sep->vel_heli.x, g.x * t_s, 1e-4);
    jt_drop_result_free(&r);
}

/* Without ejectors the store is free of its hooks once its c.g. has fallen lug_travel (25 mm by
 * default): t_s = delay + sqrt(2 lug / g). A delay beyond the flight is a hang-up. */
static void test_separation_and_hang_up(void **state)
{
    (void)state;
    write_case("  release: {delay: 0.1 s}\n", "simulation: {duration: 0.5 s, rate: 100 Hz}\n");
    jt_drop_result r;
    jt_trim_query q = {.V = 41.16, .R = 2.54, .S = 0, .dt = 0, .altitude = 300};
    fly(&r, &q);
    assert_true(r.separation.reached);
    assert_close(r.separation.t, 0.1 + sqrt(2 * 0.025 / g0), 1e-6);
    assert_close(jt_vec3_norm(r.separation.vel_heli), sqrt(2 * 0.025 * g0), 1e-5);
    assert_false(r.left); /* no danger volume: the whole duration */
    assert_close(r.store.samples[r.store.n - 1].t, 0.5, 1e-12);
    jt_drop_result_free(&r);
    write_case("  release: {delay: 0.1 s, lug_travel: 60 mm}\n",
               "simulation: {duration: 0.5 s, rate: 100 Hz}\n");
    fly(&r, &q);
    assert_close(r.separation.t, 0.1 + sqrt(2 * 0.06 / g0), 1e-6);
    jt_drop_result_free(&r);
    /* a hook that does not open, with the trimmed and with the flown helicopter: a hang-up,
       not an error */
    write_case("  release: {delay: 2 s}\n", "simulation: {duration: 1 s}\n");
    fly(&r, &q);
    assert_false(r.separation.reached);
    assert_true(isnan(r.separation.t));
    jt_drop_result_free(&r);
    write_case("  release: {delay: 2 s}\n", "simulation: {duration: 1 s, helicopter: 6dof}\n");
    fly(&r, &q);
    assert_false(r.separation.reached);
    assert_close(r.store.samples[r.store.n - 1].t, 1.0, 1e-12);
    jt_drop_result_free(&r);
}

/* The mount's attitude in bare numbers is in degrees, as every other attitude in a case file. */
static void test_mount_attitude_degrees(void **state)
{
    (void)state;
    jt_mat3 m[2];
    const char *att[2] = {"[0, 3, 0]", "[0 deg, 3 deg, 0 deg]"};
    for (int k = 0; k < 2; k++) {
        char text[4096], path[1024];
        snprintf(text, sizeof text,
                 "helicopter:\n  data: %s/../data/helicopters/puma.yaml\n"
                 "store:\n  mass: 300 kg\n  inertia: {ixx: 9.4, iyy: 161, izz: 161}\n"
                 "  polar: zero.h5\n  mount: {position: [0.5, 1.6, 1.2], attitude: %s}\n",
                 JT_EXAMPLES_DIR, att[k]);
        snprintf(path, sizeof path, "%s/case.yaml", dir);
        jt_test_write_file(path, text);
        jt_drop_case *c = NULL;
        jt_error err = {0};
        assert_int_equal(load(&c, &err), JT_OK);
        jt_vec3 cg;
        jt_drop_store_mount(c, &cg, &m[k]);
        jt_drop_case_destroy(c);
    }
    /* nose up 3 deg: the store's x axis rises, -sin 3 deg along the helicopter's z */
    assert_close(m[0].m[2][0], -sin(3 * acos(-1.0) / 180), 1e-15);
    assert_memory_equal(&m[0], &m[1], sizeof m[0]);
}

/* With a danger volume the flight ends at the sample after the first whose relative motion has
 * left it (sphere clear of the box, moving away, not pulled back), and is otherwise the same
 * flight, sample for sample. */
static void test_horizon(void **state)
{
    (void)state;
    write_case("  release: {delay: 0.05 s}\n", "simulation: {duration: 3 s, rate: 100 Hz}\n");
    jt_drop_case *c = NULL;
    jt_error err = {0};
    assert_int_equal(load(&c, &err), JT_OK);
    jt_trim_query q = {.V = 30, .R = 0, .S = 0, .dt = 0, .altitude = 0};
    jt_danger_volume v = {.lo = {-8, -3, -3}, .hi = {8, 3, 2}, .radius = 1.5};
    jt_drop_result full, cut;
    assert_int_equal(jt_drop_run(c, &q, &full, &err), JT_OK);
    assert_int_equal(jt_drop_run_until(c, &q, &v, &cut, &err), JT_OK);
    assert_true(cut.left);
    assert_false(full.left);
    assert_true(cut.store.n < full.store.n);
    assert_memory_equal(cut.store.samples, full.store.samples,
                        sizeof *cut.store.samples * (size_t)cut.store.n);
    jt_rel_motion rel;
    assert_int_equal(jt_drop_relative_motion(c, &full, &rel, &err), JT_OK);
    int k = cut.store.n - 2;
    assert_true(jt_danger_volume_left(&v, &rel.samples[k]));
    assert_false(jt_danger_volume_left(&v, &rel.samples[k - 1]));
    /* the c.g. is 1.5 m below the box's floor then: a fall of 2 + 1.5 - 1.2 m from the mount */
    assert_true(rel.samples[k].pos_heli.z > 2 + 1.5 && rel.samples[k - 1].pos_heli.z <= 2 + 1.5);
    jt_rel_motion_free(&rel);
    jt_drop_result_free(&full);
    jt_drop_result_free(&cut);
    /* a store that starts outside the volume (a box above its mount: a mount far off the
       helicopter) has not left while still on its rack: the flight runs on to t_s and ends at the
       first sample after it, not at once as a hang-up */
    jt_danger_volume above = {.lo = {-8, -3, -3}, .hi = {8, 3, -1}, .radius = 0.5};
    assert_int_equal(jt_drop_run_until(c, &q, &above, &cut, &err), JT_OK);
    assert_true(cut.separation.reached);
    assert_true(cut.left);
    int n = cut.store.n;
    printf("outside from the start: t_s %.4f s, flight ends at %.4f s\n", cut.separation.t,
           cut.store.samples[n - 1].t);
    assert_true(cut.store.samples[n - 2].t >= cut.separation.t);
    assert_true(cut.store.samples[n - 3].t < cut.separation.t);
    jt_drop_result_free(&cut);
    jt_drop_case_destroy(c);
}

/* The ground ends the flight: a store without aerodynamics falls as z0 + g (t - delay)^2 / 2 from
 * its mount; its lowest point (the c.g. without points; else the lowest of them, fixed in store
 * axes since nothing turns it) reaches the plane H below the release point at the root of that
 * quadratic, interpolated between samples (to g dt^2 / 8 over the fall speed); the flight ends at
 * the first sample at or past it, and the point where it lands moves with the helicopter's
 * speed. A state without ground flies on. */
static void test_ground_ends_flight(void **state)
{
    (void)state;
    write_case("  release: {delay: 0.1 s}\n", "simulation: {duration: 5 s, rate: 100 Hz}\n");
    jt_drop_case *c = NULL;
    jt_error err = {0};
    assert_int_equal(load(&c, &err), JT_OK);
    const double H = 20;
    jt_trim_query q = {.V = 30, .altitude = 300, .ground = true, .height = H};
    jt_vec3 cg = jt_drop_store_mass(c).cg_body;
    jt_vec3 points[2] = {jt_vec3_add(cg, (jt_vec3){1, 0, -0.2}),
                         jt_vec3_add(cg, (jt_vec3){-0.5, 0.2, 0.4})};
    for (int with_points = 0; with_points < 2; with_points++) {
        jt_drop_result r;
        assert_int_equal(jt_drop_run_ground(c, &q, NULL, with_points ? points : NULL,
                                            with_points ? 2 : 0, &r, &err),
                         JT_OK);
        const jt_traj_sample *s0 = &r.store.samples[0];
        jt_vec3 low = {0, 0, 0};
        if (with_points) {
            low = jt_quat_rotate(s0->q_ned_from_body, jt_vec3_sub(points[1], cg));
        }
        double fall = H - (s0->pos_ned.z + low.z); /* R = 0: the store falls from rest in z */
        double t = 0.1 + sqrt(2 * fall / g0);
        printf("ground %g m below: lands at %.5f s (closed form %.5f s) at (%.3f, %.3f) m, "
               "flight ends at %.3f s\n",
               H, r.t_ground, t, r.ground_pos_ned.x, r.ground_pos_ned.y,
               r.store.samples[r.store.n - 1].t);
        assert_true(r.landed);
        assert_close(r.t_ground, t, 2e-4);
        assert_close(r.ground_pos_ned.x, s0->pos_ned.x + low.x + q.V * t, 30 * 2e-4);
        assert_close(r.ground_pos_ned.y, s0->pos_ned.y + low.y, 1e-9);
        assert_close(r.ground_pos_ned.z, H, 0);
        assert_true(r.store.samples[r.store.n - 1].t >= r.t_ground);
        assert_true(r.store.samples[r.store.n - 2].t < r.t_ground);
        jt_drop_result_free(&r);
    }
    q.ground = false;
    jt_drop_result r;
    assert_int_equal(jt_drop_run_ground(c, &q, NULL, points, 2, &r, &err), JT_OK);
    assert_false(r.landed);
    assert_true(isnan(r.t_ground));
    assert_close(r.store.samples[r.store.n - 1].t, 5, 1e-9);
    jt_drop_result_free(&r);
    jt_drop_case_destroy(c);
}

/* Leaving a box: clear of it by the radius, moving away, not accelerated back. */
/* With the 6DoF helicopter, a flight that ends at the danger volume flies the helicopter first
 * only twice as long as the store takes to leave beside the trimmed helicopter, plus 0.1 s,
 * instead of the whole 10 s: the store's flight is the one of a helicopter flown over the whole
 * duration, sample for sample, and a store that has not left by then (a volume too large to
 * leave at once) gets the helicopter flown further. */
static void test_horizon_6dof_span(void **state)
{
    (void)state;
    write_case("  release: {delay: 0.05 s}\n",
               "simulation: {duration: 10 s, rate: 100 Hz, helicopter: 6dof}\n");
    jt_drop_case *c = NULL;
    jt_error err = {0};
    assert_int_equal(load(&c, &err), JT_OK);
    jt_trim_query q = {.V = 30, .R = 0, .S = 0, .dt = 0, .altitude = 0};
    jt_danger_volume v = {.lo = {-8, -3, -3}, .hi = {8, 3, 2}, .radius = 1.5};
    jt_drop_result full, cut;
    assert_int_equal(jt_drop_run(c, &q, &full, &err), JT_OK);
    assert_int_equal(jt_drop_run_until(c, &q, &v, &cut, &err), JT_OK);
    assert_true(cut.left && cut.store.n < full.store.n);
    double t_heli = cut.heli.traj.samples[cut.heli.traj.n - 1].t;
    /* the same store beside the trimmed helicopter */
    write_case("  release: {delay: 0.05 s}\n", "simulation: {duration: 10 s, rate: 100 Hz}\n");
    jt_drop_case *steady = NULL;
    assert_int_equal(load(&steady, &err), JT_OK);
    jt_drop_result beside;
    assert_int_equal(jt_drop_run_until(steady, &q, &v, &beside, &err), JT_OK);
    assert_true(beside.left);
    double t_beside = beside.store.samples[beside.store.n - 1].t - 0.05;
    jt_drop_result_free(&beside);
    jt_drop_case_destroy(steady);
    printf("# 6DoF, left at %.2f s: helicopter flown %.2f s of %.2f s\n",
           cut.store.samples[cut.store.n - 1].t, t_heli,
           full.heli.traj.samples[full.heli.traj.n - 1].t);
    assert_close(t_heli, 2 * t_beside + 0.1, 1e-9);
    assert_true(t_heli < 9.95 - 1);
    double worst = 0;
    for (int i = 0; i < cut.store.n; i++) {
        worst = fmax(worst, jt_vec3_dist(cut.store.samples[i].pos_ned, full.store.samples[i].pos_ned));
    }
    printf("# store's largest difference from the whole-duration helicopter's: %.3g m\n", worst);
    assert_memory_equal(cut.store.samples, full.store.samples,
                        sizeof *cut.store.samples * (size_t)cut.store.n);
    jt_drop_result_free(&cut);
    /* a volume it leaves after 2 s: the first span is as long as that takes */
    jt_danger_volume big = {.lo = {-8, -3, -3}, .hi = {8, 3, 25}, .radius = 1.5};
    assert_int_equal(jt_drop_run_until(c, &q, &big, &cut, &err), JT_OK);
    double t_left = cut.store.samples[cut.store.n - 1].t;
    t_heli = cut.heli.traj.samples[cut.heli.traj.n - 1].t;
    printf("# left at %.2f s: helicopter flown %.2f s\n", t_left, t_heli);
    assert_true(cut.left && t_left > 2.05 && t_heli >= t_left - 0.05 && t_heli <= 8.0 + 1e-9);
    jt_drop_result_free(&cut);
    /* one it never leaves: 2 s (JT_DROP_HELI_SPAN) first, then twice as far until the
       duration, and the store's flight is the whole-duration helicopter's */
    jt_danger_volume never = {.lo = {-1e4, -1e4, -3}, .hi = {1e4, 1e4, 1e4}, .radius = 1.5};
    assert_int_equal(jt_drop_run_until(c, &q, &never, &cut, &err), JT_OK);
    assert_false(cut.left);
    assert_close(cut.heli.traj.samples[cut.heli.traj.n - 1].t, 9.95, 1e-9);
    assert_int_equal(cut.store.n, full.store.n);
    assert_memory_equal(cut.store.samples, full.store.samples,
                        sizeof *cut.store.samples * (size_t)cut.store.n);
    jt_drop_result_free(&cut);
    jt_drop_result_free(&full);
    jt_drop_case_destroy(c);
    /* the same with ejectors, whose flights are coupled to the helicopter's: each span's passes
       converge on the same fixed point, the instants the strokes end (located by the store's
       integrator, to 1e-10 s), so the doublings end where one whole flight does, to the passes'
       convergence rather than to the bit */
    write_case("  release:\n    delay: 0.05 s\n    ejectors:\n"
               "      - {point: [0.4, 0, -0.25], axis: [0, 0, 1], force: 10 kN, stroke: 0.1}\n"
               "      - {point: [-0.4, 0, -0.25], axis: [0, 0, 1], force: 10 kN, stroke: 0.1}\n",
               "simulation: {duration: 10 s, rate: 100 Hz, helicopter: 6dof}\n");
    assert_int_equal(load(&c, &err), JT_OK);
    assert_int_equal(jt_drop_run(c, &q, &full, &err), JT_OK);
    assert_int_equal(jt_drop_run_until(c, &q, &never, &cut, &err), JT_OK);
    assert_false(cut.left);
    assert_int_equal(cut.store.n, full.store.n);
    worst = 0;
    for (int i = 0; i < cut.store.n; i++) {
        worst = fmax(worst, jt_vec3_dist(cut.store.samples[i].pos_ned, full.store.samples[i].pos_ned));
    }
    printf("# with ejectors: %.3g m\n", worst);
    assert_true(worst < 1e-9);
    jt_drop_result_free(&cut);
    jt_drop_result_free(&full);
    jt_drop_case_destroy(c);
}

static void test_danger_volume_left(void **state)
{
    (void)state;
    jt_danger_volume v = {.lo = {-1, -1, -1}, .hi = {1, 1, 1}, .radius = 0.5};
    jt_rel_sample s = {.pos_heli = {0, 0, 1.6}, .vel_heli = {0, 0, 1}, .acc_heli = {0, 0, 9.8}};
    assert_true(jt_danger_volume_left(&v, &s));
    s.pos_heli.z = 1.4; /* its sphere still reaches the box */
    assert_false(jt_danger_volume_left(&v, &s));
    s.pos_heli.z = 1.6;
    s.vel_heli.z = -0.1; /* coming back */
    assert_false(jt_danger_volume_left(&v, &s));
    s.vel_heli.z = 1;
    s.acc_heli.z = -2; /* lofted: moving away, but pulled back */
    assert_false(jt_danger_volume_left(&v, &s));
    /* past a corner the direction is from the corner */
    s = (jt_rel_sample){.pos_heli = {1.5, 0, 1.5}, .vel_heli = {-1, 0, 2}, .acc_heli = {0, 0, 1}};
    assert_true(jt_danger_volume_left(&v, &s));
    s.vel_heli = (jt_vec3){-2, 0, 1};
    assert_false(jt_danger_volume_left(&v, &s));
}

/* Flies the case with rest and returns the flight (the caller frees it). */
static jt_drop_result fly_with(const char *rest, const jt_trim_query *q)
{
    write_case("  damping: {clp: -0.5, cmq: -30, cnr: -30}\n", rest);
    jt_drop_result r;
    fly(&r, q);
    return r;
}

/* The scale factors an uncertainty perturbs (docs/uncertainty.md). Oracle: a downwash scaled by
 * 0 is no downwash and a gust scaled by 0 no gust, bit for bit; scales of 1 change nothing, bit
 * for bit; a gust scaled by 2 doubles the air the gust adds at the store on its mount. */
static void test_interaction_scales(void **state)
{
    (void)state;
    const jt_trim_query q = {.V = 30, .R = -2, .S = 0.1, .dt = 15, .altitude = 500};
    const char *dv = "difference_vector: {polar: dv.h5, fade: cosine, distance: 2 m";
    char text[512];
    const char *const pairs[][2] = {
        {"interaction: {downwash: false}\n", "interaction: {downwash_scale: 0}\n"},
        {"interaction: {downwash: true}\n", "interaction: {downwash_scale: 1}\n"},
    };
    for (int k = 0; k < 2; k++) {
        jt_drop_result a = fly_with(pairs[k][0], &q), b = fly_with(pairs[k][1], &q);
        assert_int_equal(a.store.n, b.store.n);
        assert_memory_equal(a.store.samples, b.store.samples,
                            sizeof *a.store.samples * (size_t)a.store.n);
        jt_drop_result_free(&a);
        jt_drop_result_free(&b);
    }
    /* the air the store meets on its mount: the freestream and the gust, scaled */
    jt_vec3 v_air[3];
    for (int k = 0; k < 3; k++) {
        snprintf(text, sizeof text, "interaction: {downwash: false, %s, scale: %d}}\n", dv, k);
        write_case("", text);
        jt_drop_case *c = NULL;
        jt_error err = {0};
        jt_drop_result r;
        assert_int_equal(load(&c, &err), JT_OK);
        assert_int_equal(jt_drop_run(c, &q, &r, &err), JT_OK);
        v_air[k] = jt_drop_inflow_at(c, &r, 0).v_air_store;
        jt_drop_result_free(&r);
        jt_drop_case_destroy(c);
    }
    double d1 = jt_vec3_dist(v_air[1], v_air[0]), d2 = jt_vec3_dist(v_air[2], v_air[0]);
    printf("# the gust on the mount: %.6f m/s at scale 1, %.6f at 2\n", d1, d2);
    assert_true(d1 > 0.1); /* the dv polar's 0.1 of 30 m/s in each axis */
    assert_close(d2, 2 * d1, 1e-9 * d1);
}

static void test_deterministic(void **state)
{
    (void)state;
    write_case("  damping: {clp: -0.5, cmq: -30, cnr: -30}\n",
               "interaction: {downwash: true, difference_vector: {polar: dv.h5, fade: cosine, "
               "distance: 2 m}}\nsimulation: {duration: 1 s}\n");
    jt_drop_result a, b;
    jt_trim_query q = {.V = 30, .R = -2, .S = 0.1, .dt = 15, .altitude = 500};
    fly(&a, &q);
    fly(&b, &q);
    assert_int_equal(a.store.n, b.store.n);
    assert_memory_equal(a.store.samples, b.store.samples,
                        sizeof *a.store.samples * (size_t)a.store.n);
    jt_drop_result_free(&a);
    jt_drop_result_free(&b);
}

/* The strip correction (store.strips) adds the difference of each station's cross-flow from the
 * c.g.'s: in uniform air (no downwash, no fuselage gust) with store.damping's cmq and cnr given
 * (which replace the strips' rotation) there is none, and the flight is the one without strips
 * bit for bit; in the fuselage's gust, which fades along the store away from the mount, it is
 * not once the store pitches and its stations have moved apart. The stations' cross-flow angle
 * (jt_drop_strip_angle, the validity's slender-body range) is 0 in uniform air and, in the
 * gust, below the angle of the whole gust across the flow. */
static void test_strips_uniform_air(void **state)
{
    (void)state;
    /* one ejector ahead of the c.g. pitches the store nose down: its stations move apart */
    const char *damp = "  damping: {clp: -0.5, cmq: -30, cnr: -30}\n  release:\n    ejectors:\n"
                       "      - {point: [0.6, 0, -0.25], axis: [0, 0, 1], force: 10 kN, "
                       "stroke: 0.1 m}\n";
    char with[512];
    snprintf(with, sizeof with, "%s  strips: {x: [-1.25 m, -0.8 m, 0.8 m, 1.25 m], radius: [0, "
             "0.25, 0.25, 0]}\n", damp);
    const char *uniform = "interaction: {downwash: false}\nsimulation: {duration: 1 s}\n";
    const char *gust = "interaction: {downwash: false, difference_vector: {polar: dv_down.h5, "
                       "fade: cosine, distance: 2 m}}\nsimulation: {duration: 1 s}\n";
    jt_trim_query q = {.V = 30, .R = -2, .S = 0.1, .dt = 15, .altitude = 500};
    jt_drop_result r[4];
    const char *store[4] = {damp, with, damp, with}, *rest[4] = {uniform, uniform, gust, gust};
    double angle[4];
    for (int i = 0; i < 4; i++) {
        write_case(store[i], rest[i]);
        jt_drop_case *c = NULL;
        jt_error err = {0};
        assert_int_equal(load(&c, &err), JT_OK);
        assert_int_equal(jt_drop_run(c, &q, &r[i], &err), JT_OK);
        angle[i] = jt_drop_strip_angle(c, &r[i], NULL);
        jt_drop_case_destroy(c);
    }
    assert_int_equal(r[0].store.n, r[1].store.n);
    assert_memory_equal(r[0].store.samples, r[1].store.samples,
                        sizeof *r[0].store.samples * (size_t)r[0].store.n);
    assert_int_equal(r[2].store.n, r[3].store.n);
    assert_true(memcmp(r[2].store.samples, r[3].store.samples,
                       sizeof *r[2].store.samples * (size_t)r[2].store.n) != 0);
    assert_true(angle[0] == 0 && angle[1] == 0 && angle[2] == 0);
    /* the gust is 0.1 of the inflow speed, down: a station's difference from the c.g.'s is
       a fraction of it, its angle below atan(0.1) (the airspeed stays near the inflow's) */
    assert_true(angle[3] > 0.1 && angle[3] < atan(0.1) / JT_DEG);
    print_message("# strips in the fading gust: stations' cross-flow angle up to %.3f deg\n",
                  angle[3]);
    for (int i = 0; i < 4; i++) {
        jt_drop_result_free(&r[i]);
    }
}

/* With the 6DoF helicopter, losing 300 kg on its right side makes it rise and roll left
 * (its c.g. moves left of the rotor's thrust line); before the release it is on its trim. */
static void test_helicopter_responds(void **state)
{
    (void)state;
    write_case("  release: {delay: 0.1 s}\n",
               "simulation: {duration: 1.5 s, helicopter: 6dof}\n");
    jt_drop_result r;
    jt_trim_query q = {.V = 41.16, .R = 0, .S = 0, .dt = 0, .altitude = 0};
    fly(&r, &q);
    assert_true(r.heli_6dof);
    jt_drop_case *c = NULL;
    jt_error err = {0};
    assert_int_equal(load(&c, &err), JT_OK);
    jt_vec3 p0, p1;
    jt_quat q0, q1;
    jt_drop_heli_pose(c, &r, 0.05, &p0, &q0);
    assert_close(p0.z, 0.05 * r.heli_vel_ned.z, 1e-12);
    jt_drop_heli_pose(c, &r, 1.5, &p1, &q1);
    double psi, theta, phi, psi0, theta0, phi0;
    jt_quat_to_euler321(q1, &psi, &theta, &phi);
    jt_quat_to_euler321(r.heli_q_ned_from_heli, &psi0, &theta0, &phi0);
    assert_true(p1.z < 1.5 * r.heli_vel_ned.z - 0.1); /* up: z is down */
    assert_true(phi < phi0 - 0.05);                    /* left wing down */
    /* the store still leaves the mount as before: the first samples hang on it */
    jt_vec3 heli_pos;
    jt_quat heli_q;
    jt_drop_heli_pose(c, &r, r.store.samples[5].t, &heli_pos, &heli_q);
    jt_vec3 rel = jt_mat3_apply(jt_mat3_transpose(jt_quat_to_mat3(heli_q)),
                                jt_vec3_sub(r.store.samples[5].pos_ned, heli_pos));
    assert_close(rel.y, 1.6, 1e-9);
    assert_close(rel.z, 1.2, 1e-9);
    jt_drop_case_destroy(c);
    jt_drop_result_free(&r);
}

/* The HDF5 file holds the samples bit for bit and the flight state (read back with the HDF5 C
 * API). */
static void test_h5_output(void **state)
{
    (void)state;
    write_case("", "simulation: {duration: 0.5 s, rate: 50 Hz}\n");
    jt_drop_case *c = NULL;
    jt_error err = {0};
    assert_int_equal(load(&c, &err), JT_OK);
    jt_drop_result r;
    jt_trim_query q = {.V = 30, .R = 0, .S = 0, .dt = 0, .altitude = 0};
    assert_int_equal(jt_drop_run(c, &q, &r, &err), JT_OK);
    char path[1024];
    snprintf(path, sizeof path, "%s/drop.h5", dir);
    assert_int_equal(jt_drop_write_h5(c, &r, path, &err), JT_OK);
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    assert_true(f >= 0);
    hid_t d = H5Dopen2(f, "/store/pos_ned", H5P_DEFAULT), sp = H5Dget_space(d);
    hsize_t dims[2] = {0, 0};
    assert_int_equal(H5Sget_simple_extent_dims(sp, dims, NULL), 2);
    assert_int_equal((int)dims[0], r.store.n);
    assert_int_equal((int)dims[1], 3);
    double *v = malloc(sizeof *v * dims[0] * 3);
    assert_true(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) >= 0);
    for (int i = 0; i < r.store.n; i++) {
        assert_true(v[3 * i + 2] == r.store.samples[i].pos_ned.z);
    }
    free(v);
    H5Sclose(sp);
    H5Dclose(d);
    /* the flight state: V as run, straight and level (n 1), no ground (NaN) */
    const char *names[] = {"/state/V", "/state/n", "/state/H", "/state/t_ground"};
    double want[] = {30, 1, NAN, NAN};
    for (int k = 0; k < 4; k++) {
        double x = 0;
        d = H5Dopen2(f, names[k], H5P_DEFAULT);
        assert_true(d >= 0);
        assert_true(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &x) >= 0);
        H5Dclose(d);
        assert_true(isnan(want[k]) ? isnan(x) : x == want[k]);
    }
    H5Fclose(f);
    jt_drop_result_free(&r);
    jt_drop_case_destroy(c);
}

/* A trim table has no rotor: the downwash needs interaction.rotor, or is switched off. */
static void test_trim_table_case(void **state)
{
    (void)state;
    char path[1024], text[1024];
    snprintf(path, sizeof path, "%s/trims.csv", dir);
    jt_test_write_file(path, "V,R,S,dT,A,theta,phi,vi,chi\n0,0,0,0,0,0.05,0.02,10,0\n"
                             "50,0,0,0,0,-0.02,0.01,3,1.4\n");
    snprintf(path, sizeof path, "%s/case.yaml", dir);
    const char *store = "store:\n  mass: 300 kg\n  inertia: {ixx: 9.4, iyy: 161, izz: 161}\n"
                        "  polar: zero.h5\n  mount: {position: [0.5, 1.6, 1.2]}\n";
    snprintf(text, sizeof text, "helicopter: {trim_table: trims.csv}\n%s", store);
    jt_test_write_file(path, text);
    jt_drop_case *c = NULL;
    jt_error err = {0};
    assert_int_equal(load(&c, &err), JT_ERR_INPUT);
    assert_string_equal(err.field, "interaction.rotor");
    snprintf(text, sizeof text,
             "helicopter: {trim_table: trims.csv}\n%sinteraction:\n"
             "  rotor: {hub: [0, 0, -2.16], radius: 7.5 m, shaft_tilt: 5 deg}\n"
             "simulation: {duration: 0.5 s}\n",
             store);
    jt_test_write_file(path, text);
    assert_int_equal(load(&c, &err), JT_OK);
    jt_drop_result r;
    jt_trim_query q = {.V = 25, .R = 0, .S = 0, .dt = 0, .altitude = 0};
    assert_int_equal(jt_drop_run(c, &q, &r, &err), JT_OK);
    assert_close(r.trim.v_i, 6.5, 1e-12); /* halfway between the rows */
    /* with no aerodynamic coefficients the downwash moves no store: free fall */
    const jt_traj_sample *last = &r.store.samples[r.store.n - 1];
    jt_vec3 rel = relative(&r, last), rel0 = relative(&r, &r.store.samples[0]);
    assert_close(rel.z - rel0.z, 0.5 * g0 * 0.25, 1e-6);
    jt_drop_result_free(&r);
    jt_drop_case_destroy(c);
}

static void expect_error(const char *store_extra, const char *rest, const char *what)
{
    write_case(store_extra, rest);
    jt_drop_case *c = NULL;
    jt_error err = {0};
    jt_status st = load(&c, &err);
    jt_test_assert_error(st, &err, .status = JT_ERR_INPUT, .text = {what, "case.yaml"});
}

static void test_bad_cases(void **state)
{
    (void)state;
    expect_error("", "interaction: {difference_vector: {polar: zero.h5}}\n", "kind aero");
    expect_error("  damping: {cmq: -30, cmr: 1}\n", "", "cmr");
    expect_error("  polar_scale: {CZ: -1}\n", "", "a factor >= 0 on CZ");
    expect_error("  polar_scale: {CL: 1.1}\n", "", "CL");
    expect_error("", "interaction: {downwash_scale: -1}\n", "a factor >= 0");
    expect_error("", "interaction: {difference_vector: {polar: dv.h5, scale: -2}}\n",
                 "a factor >= 0");
    expect_error("", "simulation: {duration: 0 s}\n", "duration > 0");
    expect_error("  release: {lug_travel: 0 mm}\n", "", "lug travel > 0");
    expect_error("  release: {delay: -1 s}\n", "", "delay >= 0");
    expect_error("  release:\n    ejectors:\n      - {point: [0, 0, -0.25], force: 10 kN}\n", "",
                 "missing 'stroke'");
    expect_error("  release:\n    ejectors:\n      - {point: [0, 0, -0.25], force: 10 kN, "
                 "stroke: 0 m}\n", "", "stroke > 0");
    expect_error("  release:\n    ejectors:\n      - {point: [0, 0, -0.25], direction: [0, 0, 1], "
                 "force: 10 kN, stroke: 0.1 m}\n", "", "give 'axis' in helicopter axes");
    expect_error("  release:\n    ejectors:\n      - {point: [0, 0, -0.25], stroke: 0.1 m,\n"
                 "         force: {stroke: [0 mm, 60 mm, 40 mm, 100 mm], force: [9 kN, 8 kN, "
                 "6 kN, 1 kN]}}\n", "", "monotone in stroke");
    expect_error("  release:\n    ejectors:\n      - {point: [0, 0, -0.25], stroke: 0.1 m,\n"
                 "         force: {stroke: [0 mm, 50 mm], force: [9 kN, 8 kN]}}\n", "",
                 "short of the ejector's stroke");
    expect_error("  release:\n    ejectors:\n      - {point: [0, 0, -0.25], stroke: 0.1 m,\n"
                 "         force: {stroke: [0 mm, 100 mm], force: [9 kN]}}\n", "",
                 "two lists of the same length");
    expect_error("  strips: {x: [1 m, -1 m], radius: [0.2 m, 0.2 m]}\n", "", "must increase");
    expect_error("  strips: {x: [-1 m, 1 m], radius: [0.2 m, -0.1 m]}\n", "", "radius >= 0");
    expect_error("  strips: {x: [-1 m, 0 m, 1 m], radius: [0.2 m, 0.2 m]}\n", "",
                 "the body's profile");
    expect_error("  strips: {x: [-1 m, 1 m], radius: [0.2 m, 0.2 m], on: true}\n", "", "on");
    /* a mount above the fuselage, in the disc: z is down */
    char path[1024], text[2048];
    snprintf(path, sizeof path, "%s/case.yaml", dir);
    snprintf(text, sizeof text,
             "helicopter:\n  data: %s/../data/helicopters/puma.yaml\n"
             "store:\n  mass: 300 kg\n  inertia: {ixx: 9.4, iyy: 161, izz: 161}\n"
             "  polar: zero.h5\n  mount: {position: [0.5, 1.6, -2.2]}\n",
             JT_EXAMPLES_DIR);
    jt_test_write_file(path, text);
    jt_drop_case *c = NULL;
    jt_error err = {0};
    assert_int_equal(load(&c, &err), JT_ERR_INPUT);
    assert_non_null(strstr(err.message, "main rotor's disc"));
    assert_string_equal(err.field, "store.mount.position");
    /* an inertia no body can have: Izz > Ixx + Iyy */
    snprintf(text, sizeof text,
             "helicopter:\n  data: %s/../data/helicopters/puma.yaml\n"
             "store:\n  mass: 300 kg\n  inertia: {ixx: 9.4, iyy: 10, izz: 161}\n"
             "  polar: zero.h5\n  mount: {position: [0.5, 1.6, 1.2]}\n",
             JT_EXAMPLES_DIR);
    jt_test_write_file(path, text);
    assert_int_equal(load(&c, &err), JT_ERR_INPUT);
    assert_non_null(strstr(err.field, "inertia"));
}

/* The case merged with an envelope series' override (in another folder, as jt_envelope would
 * merge it) and loaded from the merged document. Oracle: the override's text, lines counted by
 * hand; relative paths still resolve against the case file's folder (zero.h5 is only there). */
static jt_status load_merged(const char *override_text, jt_drop_case **c, jt_error *err)
{
    static const char *const skip[] = {"envelope", NULL};
    char path[1024], sub[1024];
    snprintf(sub, sizeof sub, "%s/series", dir);
    mkdir(sub, 0755);
    snprintf(path, sizeof path, "%s/env.yaml", sub);
    jt_test_write_file(path, override_text);
    snprintf(path, sizeof path, "%s/case.yaml", dir);
    jt_cfg *base = NULL, *over = NULL, *merged = NULL;
    jt_units *u = NULL;
    jt_status st = jt_units_create(&u, err);
    st = st == JT_OK ? jt_cfg_load(path, &base, err) : st;
    snprintf(path, sizeof path, "%s/env.yaml", sub);
    st = st == JT_OK ? jt_cfg_load(path, &over, err) : st;
    const jt_cfg_node *series = jt_cfg_get(jt_cfg_get(jt_cfg_root(over), "envelope"), "series");
    st = st == JT_OK ? jt_cfg_merge(base, jt_cfg_get(jt_cfg_at(series, 0), "override"), skip,
                                    &merged, err)
                     : st;
    jt_cfg_destroy(over); /* the merged document needs neither input */
    jt_cfg_destroy(base);
    st = st == JT_OK ? jt_drop_case_load_cfg(merged, u, c, err) : st;
    jt_cfg_destroy(merged);
    jt_units_destroy(u);
    return st;
}

static void test_merged_override(void **state)
{
    (void)state;
    write_case("", "simulation: {duration: 1.5 s, rate: 100 Hz}\n");
    jt_drop_case *c = NULL;
    jt_error err = {0};
    const char *good = "envelope:\n"                                     /* 1 */
                       "  series:\n"                                     /* 2 */
                       "    - override:\n"                               /* 3 */
                       "        store: {mass: 150 kg, polar: zero.h5}\n" /* 4 */
                       "        simulation: {duration: 0.5 s}\n";        /* 5 */
    if (load_merged(good, &c, &err) != JT_OK) {
        fail_msg("%s:%d: %s: %s", err.path, err.line, err.field, err.message);
    }
    assert_close(jt_drop_store_mass(c).mass, 150.0, 0.0);
    jt_drop_result r;
    jt_trim_query q = {.V = 41.16, .R = 2.54, .S = 0, .dt = 0, .altitude = 300};
    assert_int_equal(jt_drop_run(c, &q, &r, &err), JT_OK);
    assert_close(r.store.samples[r.store.n - 1].t, 0.5, 1e-9); /* at base's rate, 100 Hz */
    assert_close(r.store.samples[1].t - r.store.samples[0].t, 0.01, 1e-12);
    jt_drop_result_free(&r);
    jt_drop_case_destroy(c);

    const char *bad = "envelope:\n"                /* 1 */
                      "  series:\n"                /* 2 */
                      "    - override:\n"          /* 3 */
                      "        store:\n"           /* 4 */
                      "          masss: 150 kg\n"; /* 5 */
    memset(&err, 0, sizeof err);
    c = NULL;
    assert_int_equal(load_merged(bad, &c, &err), JT_ERR_INPUT);
    assert_null(c);
    assert_non_null(strstr(err.path, "series/env.yaml"));
    assert_int_equal(err.line, 5);
    assert_int_equal(err.column, 11);
    assert_string_equal(err.field, "envelope.series[0].override.store.masss");
    assert_non_null(strstr(err.message, "unknown key 'masss'"));
    assert_non_null(strstr(err.message, "did you mean 'mass'?"));
}

/* ---- the loaded helicopter ---- */

/* The Puma's trimmed roll carrying the store s (mass 0: nothing). */
static double roll_carrying(const jt_trim_query *q, jt_heli_store s)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/../data/helicopters/puma.yaml", JT_EXAMPLES_DIR);
    jt_heli_case h;
    jt_units *u = NULL;
    jt_error err = {0};
    jt_trim t;
    assert_int_equal(jt_units_create(&u, &err), JT_OK);
    assert_int_equal(jt_heli_case_load(path, u, &h, &err), JT_OK);
    if (s.mass > 0) {
        assert_int_equal(jt_heli_add_store(&h.heli, &s, &err), JT_OK);
    }
    assert_int_equal(jt_heli_case_trim(&h, q, NULL, &t, &err), JT_OK);
    jt_heli_case_free(&h);
    jt_units_destroy(u);
    return t.x.phi;
}

/* A series' store mass changes its trim: the roll towards the store grows with its weight as the
 * moment balance m_s g y_s / (W h + Nb K / 2) says (docs/helicopter.md), a 150 kg store about
 * half a 300 kg one's; the 6DoF helicopter after the release is the data set exactly. */
static void test_series_trims_loaded(void **state)
{
    (void)state;
    write_case("  release: {delay: 0.1 s}\n", "simulation: {duration: 0.5 s, helicopter: 6dof}\n");
    jt_trim_query q = {.V = 41.16, .R = 0, .S = 0, .dt = 0, .altitude = 0};
    jt_drop_result full;
    fly(&full, &q);
    jt_drop_case *c = NULL;
    jt_error err = {0};
    const char *half = "envelope:\n  series:\n    - override:\n        store: {mass: 150 kg}\n";
    assert_int_equal(load_merged(half, &c, &err), JT_OK);
    jt_drop_result light;
    assert_int_equal(jt_drop_run(c, &q, &light, &err), JT_OK);
    const jt_heli *h = &jt_drop_helicopter(c)->heli;
    double bare = roll_carrying(&q, (jt_heli_store){0});
    double d300 = full.trim.x.phi - bare, d150 = light.trim.x.phi - bare;
    double arm = -h->main.hub_heli.z, k = h->main.blades * h->main.hub_stiffness / 2;
    double w = h->mass * h->gravity;
    double want = 2 * (w * arm + 150 * h->gravity * arm + k) / (w * arm + 300 * h->gravity * arm + k);
    printf("# roll from the store: 300 kg %.4f deg, 150 kg %.4f deg, ratio %.4f (balance %.4f)\n",
           d300 / JT_DEG, d150 / JT_DEG, d300 / d150, want);
    assert_true(d150 > 0 && d300 > d150);
    assert_close(d300 / d150, want, 0.02 * want);
    assert_true(full.heli.mass.mass == h->mass && light.heli.mass.mass == h->mass);
    assert_true(jt_vec3_norm(full.heli.mass.cg_body) == 0);
    jt_drop_result_free(&light);
    jt_drop_result_free(&full);
    jt_drop_case_destroy(c);
}

/* A second, symmetric store on the other side stays on: the pair trims as one store of their
 * mass at their common c.g. (the weights' force and moment are the same sums), and after the
 * release the helicopter keeps the other store's mass at its c.g. */
static void test_other_store_stays(void **state)
{
    (void)state;
    write_case_carrying("  stores:\n    - {name: left, mass: 300 kg, position: [0.5, -1.6, 1.2]}\n",
                        "  release: {delay: 0.1 s}\n",
                        "simulation: {duration: 0.5 s, helicopter: 6dof}\n");
    jt_trim_query q = {.V = 41.16, .R = 0, .S = 0, .dt = 0, .altitude = 0};
    jt_drop_result r;
    fly(&r, &q);
    double one = roll_carrying(&q, (jt_heli_store){600, {0.5, 0, 1.2}, {{{0}}}});
    printf("# two 300 kg stores, one each side: roll %.6f deg (600 kg on the centre line %.6f "
           "deg, bare %.4f deg)\n",
           r.trim.x.phi / JT_DEG, one / JT_DEG, roll_carrying(&q, (jt_heli_store){0}) / JT_DEG);
    assert_close(r.trim.x.phi, one, 1e-6);
    jt_drop_case *c = NULL;
    jt_error err = {0};
    assert_int_equal(load(&c, &err), JT_OK);
    const jt_heli *h = &jt_drop_helicopter(c)->heli;
    assert_int_equal(h->n_stores, 2);
    assert_close(r.heli.mass.mass, h->mass + 300, 1e-9);
    assert_close(r.heli.mass.cg_body.y, -1.6 * 300 / (h->mass + 300), 1e-12);
    jt_drop_case_destroy(c);
    jt_drop_result_free(&r);

    /* bad carried stores, at their line */
    const struct {
        const char *text, *words;
        int line;
    } bad[] = {
        {"  stores:\n    - {mass: 0 kg, position: [0, 1, 1]}\n", "mass > 0", 4},
        {"  stores:\n    - {mass: 10 kg}\n", "position", 4},
        {"  stores:\n    - {mass: 10 kg, position: [0, 1, 1], colour: red}\n", "colour", 4},
        {"  stores: {mass: 10 kg}\n", "a list of at most", 3},
    };
    for (int i = 0; i < 4; i++) {
        write_case_carrying(bad[i].text, "", "");
        c = NULL;
        jt_status st = load(&c, &err);
        jt_test_assert_error(st, &err, .status = JT_ERR_INPUT, .line = bad[i].line,
                             .text = {bad[i].words});
        assert_null(c);
    }
}

/* The Puma's data set with limits on the loaded helicopter (inserted after its mass line), and a
 * case carrying the usual 300 kg store 1.6 m right: loaded c.g. y = 300 1.6 / 6105 = 0.0786 m. */
static jt_status load_with_limits(const char *limits, jt_drop_case **c, jt_error *err)
{
    char src[1024], data[1024], text[2048];
    snprintf(src, sizeof src, "%s/../data/helicopters/puma.yaml", JT_EXAMPLES_DIR);
    char *puma = jt_test_read_file(src);
    assert_non_null(puma);
    char *with = jt_test_replace_all(puma, "  mass: 5805 kg", limits);
    jt_test_write_in(dir, "puma_limits.yaml", with, NULL, data, sizeof data);
    free(with);
    free(puma);
    snprintf(text, sizeof text,
             "helicopter:\n  data: %s\n"
             "store:\n  mass: 300 kg\n  inertia: {ixx: 9.4, iyy: 161, izz: 161}\n"
             "  polar: zero.h5\n  mount: {position: [0.5, 1.6, 1.2]}\n",
             data);
    jt_test_write_in(dir, "case.yaml", text, NULL, NULL, 0);
    return load(c, err);
}

/* A store that takes the loaded helicopter beyond its data set's max_mass or cg_limits is
 * refused at the store's mount, the data set named; within them it loads; bad limits in the
 * data set are refused at their line there. */
static void test_loaded_limits(void **state)
{
    (void)state;
    jt_drop_case *c = NULL;
    jt_error err = {0};
    const char *ok = "  mass: 5805 kg\n  max_mass: 7000 kg\n"
                     "  cg_limits: {x: [-0.2 m, 0.3 m], y: [-0.1 m, 0.1 m]}";
    assert_int_equal(load_with_limits(ok, &c, &err), JT_OK);
    jt_drop_case_destroy(c);
    c = NULL;
    const char *lateral = "  mass: 5805 kg\n  cg_limits: {y: [-0.05 m, 0.05 m]}";
    jt_test_assert_error(load_with_limits(lateral, &c, &err), &err, .status = JT_ERR_INPUT,
                         .line = 7, .field = "store.mount.position",
                         .message = {"y = 0.0786 m", "cg_limits.y [-0.05, 0.05]",
                                     "puma_limits.yaml"});
    assert_null(c);
    const char *heavy = "  mass: 5805 kg\n  max_mass: 6000 kg";
    jt_test_assert_error(load_with_limits(heavy, &c, &err), &err, .status = JT_ERR_INPUT,
                         .line = 7, .message = {"6105.0 kg", "max_mass 6000.0 kg"});
    const char *reversed = "  mass: 5805 kg\n  cg_limits: {x: [0.3 m, -0.2 m]}";
    jt_test_assert_error(load_with_limits(reversed, &c, &err), &err, .status = JT_ERR_INPUT,
                         .line = 11, .message = {"min < max"}, .text = {"puma_limits.yaml"});
    const char *light = "  mass: 5805 kg\n  max_mass: 5000 kg";
    jt_test_assert_error(load_with_limits(light, &c, &err), &err, .status = JT_ERR_INPUT,
                         .line = 11, .message = {"at least the data set's 5805 kg"});
}

/* ---- the inflow met and the polars' coverage of it ---- */

typedef struct seen_warning {
    int n;
    char path[512], field[128], message[1024];
    int line;
} seen_warning;

static void keep_warning(void *ctx, const char *path, int line, const char *field,
                         const char *message)
{
    seen_warning *w = ctx;
    w->n++;
    snprintf(w->path, sizeof w->path, "%s", path);
    snprintf(w->field, sizeof w->field, "%s", field);
    snprintf(w->message, sizeof w->message, "%s", message);
    w->line = line;
}

/* The angle (deg) from d to the nearest of the zero polar's six axis samples, by acos. */
static double axis_gap_deg(jt_vec3 d)
{
    const jt_vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    double u = jt_vec3_norm(d), best = 180.0;
    for (int k = 0; k < 6; k++) {
        double c = jt_vec3_dot(d, axes[k]) / u;
        double a = acos(c > 1 ? 1 : c < -1 ? -1 : c) * 180.0 / 3.14159265358979323846;
        best = a < best ? a : best;
    }
    return best;
}

static jt_drop_case *load_ok(void)
{
    jt_drop_case *c = NULL;
    jt_error err = {0};
    if (load(&c, &err) != JT_OK) {
        fail_msg("%s:%d: %s: %s", err.path, err.line, err.field, err.message);
    }
    return c;
}

/* No downwash and no aerodynamic forces: the store falls through still air, so the air meets it
 * at its velocity over ground, (V, 0, R + g tau) in NED, seen in the trimmed helicopter's axes
 * (the mount's attitude is zero and nothing turns the store). The gap to the nearest of the
 * polar's six axis samples is brute-forced with acos. The difference vector is looked up at the
 * helicopter's own inflow, v_heli. */
static void test_inflow_and_coverage(void **state)
{
    (void)state;
    write_case("  release: {delay: 0.1 s}\n  polar_coverage_warning: 10 deg\n",
               "interaction: {downwash: false, difference_vector: {polar: dv.h5}}\n"
               "simulation: {duration: 1.5 s, rate: 100 Hz}\n");
    jt_drop_case *c = load_ok();
    jt_trim_query q = {.V = 41.16, .R = 2.54, .S = 0, .dt = 0, .altitude = 300};
    jt_drop_result r;
    jt_error err = {0};
    assert_int_equal(jt_drop_run(c, &q, &r, &err), JT_OK);
    jt_mat3 heli_from_ned = jt_mat3_transpose(jt_quat_to_mat3(r.heli_q_ned_from_heli));
    double want_gap = -1, want_t = NAN;
    for (int k = 0; k < r.store.n; k++) {
        double t = r.store.samples[k].t, tau = t > 0.1 ? t - 0.1 : 0;
        jt_vec3 v = jt_mat3_apply(heli_from_ned, (jt_vec3){q.V, 0, q.R + g0 * tau});
        /* less the fuselage's gust, dv = (0.1, 0, 0) times the speed at the mount, faded
           (cosine over the default 2 m) as the store falls 0.5 g tau^2 from the mount */
        double fall = 0.5 * g0 * tau * tau, fade = fall < 2 ? 0.5 * (1 + cos(3.14159265358979323846 * fall / 2)) : 0;
        v.x -= 0.1 * jt_vec3_norm((jt_vec3){q.V, 0, q.R}) * fade;
        jt_drop_inflow in = jt_drop_inflow_at(c, &r, k);
        assert_close(in.t, t, 0);
        assert_close(in.v_air_store.x, v.x, 1e-6);
        assert_close(in.v_air_store.y, v.y, 1e-6);
        assert_close(in.v_air_store.z, v.z, 1e-6);
        assert_close(in.airspeed, jt_vec3_norm(v), 1e-6);
        jt_vec3 d = jt_dir_from_angles_deg(in.alpha_deg, in.beta_deg);
        assert_close(d.x, in.v_air_store.x / in.airspeed, 1e-12);
        assert_close(d.z, in.v_air_store.z / in.airspeed, 1e-12);
        double gap = axis_gap_deg(v);
        if (t >= 0.1 && gap > want_gap + 1e-9) {
            want_gap = gap;
            want_t = t;
        }
    }
    jt_drop_coverage cov;
    jt_drop_coverage_check(c, &r, &cov);
    assert_true(want_gap > 15 && want_gap < 30); /* the fall tilts the inflow by ~20 deg */
    assert_close(cov.gap_deg, want_gap, 1e-6);
    assert_close(cov.t, want_t, 1e-12);
    assert_close(cov.limit_deg, 10, 1e-12);
    assert_string_equal(cov.nearest, "axis0");
    assert_true(cov.has_dv);
    jt_vec3 v_heli = jt_mat3_apply(heli_from_ned, (jt_vec3){q.V, 0, q.R});
    assert_close(cov.dv_gap_deg, axis_gap_deg(v_heli), 1e-6);
    assert_close(cov.dv_limit_deg, 30, 1e-12);

    seen_warning w = {0};
    jt_sink sink = {.fn = keep_warning, .ctx = &w};
    assert_int_equal(jt_drop_coverage_warn(c, &cov, "state 3", &sink), 1);
    assert_non_null(strstr(w.path, "case.yaml"));
    assert_int_equal(w.line, 6); /* polar: zero.h5 */
    assert_string_equal(w.field, "store.polar");
    assert_non_null(strstr(w.message, "state 3: the store meets the inflow"));
    assert_non_null(strstr(w.message, "nearest CFD sample of its polar ('axis0'"));
    jt_drop_result_free(&r);
    jt_drop_case_destroy(c);

    /* the default limit, 30 deg, covers the same flight */
    write_case("  release: {delay: 0.1 s}\n", "interaction: {downwash: false}\n"
                                             "simulation: {duration: 1.5 s, rate: 100 Hz}\n");
    c = load_ok();
    assert_int_equal(jt_drop_run(c, &q, &r, &err), JT_OK);
    jt_drop_coverage_check(c, &r, &cov);
    assert_close(cov.gap_deg, want_gap, 1e-6);
    assert_false(cov.has_dv);
    assert_int_equal(jt_drop_coverage_warn(c, &cov, "", &sink), 0);
    jt_drop_result_free(&r);
    jt_drop_case_destroy(c);

    /* a limit that is no angle in (0, 180] deg is refused at its line */
    write_case("  polar_coverage_warning: 0 deg\n", "");
    assert_int_equal(load(&c, &err), JT_ERR_INPUT);
    assert_int_equal(err.line, 8);
    assert_string_equal(err.field, "store.polar_coverage_warning");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_free_fall_after_delay),
        cmocka_unit_test(test_ejectors),
        cmocka_unit_test(test_unequal_ejectors),
        cmocka_unit_test(test_ejectors_recoil),
        cmocka_unit_test(test_separation_and_hang_up),
        cmocka_unit_test(test_mount_attitude_degrees),
        cmocka_unit_test(test_horizon),
        cmocka_unit_test(test_ground_ends_flight),
        cmocka_unit_test(test_danger_volume_left),
        cmocka_unit_test(test_horizon_6dof_span),
        cmocka_unit_test(test_inverse_square_gravity),
        cmocka_unit_test(test_deterministic),
        cmocka_unit_test(test_interaction_scales),
        cmocka_unit_test(test_strips_uniform_air),
        cmocka_unit_test(test_h5_output),
        cmocka_unit_test(test_helicopter_responds),
        cmocka_unit_test(test_trim_table_case),
        cmocka_unit_test(test_bad_cases),
        cmocka_unit_test(test_merged_override),
        cmocka_unit_test(test_series_trims_loaded),
        cmocka_unit_test(test_other_store_stays),
        cmocka_unit_test(test_loaded_limits),
        cmocka_unit_test(test_inflow_and_coverage),
    };
    return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
