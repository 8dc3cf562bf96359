/* A release in a steady manoeuvre against closed-form kinematics (docs/flight-mechanics.md,
 * "Release in a manoeuvre"). The store has no aerodynamic coefficients and the downwash is off,
 * so once free it flies a parabola under g from the mount's velocity v + omega x r, while the
 * trimmed helicopter follows its manoeuvre with constant body rates.
 *
 * Oracles: (1) a push-over or pull-up at load factor n: the helicopter's reference point moves
 * on the circle p = C + Ry(q t) (-C), C = (0, 0, -V / q), q = (n - 1) g / V, its axes turned by
 * Ry(q t); the store's position relative to it in helicopter axes is the parabola's seen from
 * there, to the integrator's accuracy, and its fall along the helicopter's z is n g t^2 / 2 to
 * first order (the rest is O(t^3)); (2) a level turn at Omega: the circle
 * p = (V / Omega)(sin Omega t, 1 - cos Omega t, 0) with axes turned by Rz(Omega t); on the
 * mount (the release delay) the store stays at its carriage position in helicopter axes and
 * turns at the helicopter's rates; (3) straight flight (no manoeuvre) is unchanged: the
 * helicopter's angular velocity is zero and its motion uniform; (4) validity: pull-up-arc is set
 * exactly when the arc's path turns by more than 5 deg over the flight, |q| t_end, never in a
 * turn. */
#define _POSIX_C_SOURCE 200809L
#include "jt_test.h"

#include "jettison/drop.h"
#include "jettison/polar.h"
#include "jettison/units.h"

#include <math.h>
#include <string.h>

static char dir[512];
static const double g0 = 9.80665; /* the default constant gravity */
static const jt_vec3 mount = {0.5, 1.6, 1.2};

static int group_setup(void **state)
{
    (void)state;
    jt_test_mkdtemp(dir, sizeof dir);
    const double c[6] = {0};
    jt_polar *p = jt_test_constant_polar(JT_KIND_AERO, c, 0.2, 2.5);
    char path[1024];
    snprintf(path, sizeof path, "%s/zero.h5", dir);
    assert_int_equal(jt_polar_save(p, path, NULL), JT_OK);
    jt_polar_destroy(p);
    return 0;
}

static int group_teardown(void **state)
{
    (void)state;
    jt_test_rmtree(dir);
    return 0;
}

static void fly(const char *release, const jt_trim_query *q, jt_drop_result *r)
{
    char text[2048];
    snprintf(text, sizeof text,
             "helicopter:\n  data: %s/../data/helicopters/puma.yaml\n"
             "store:\n  mass: 300 kg\n  inertia: {ixx: 9.4, iyy: 161, izz: 161}\n"
             "  polar: zero.h5\n  mount: {position: [%g, %g, %g]}\n  release: %s\n"
             "interaction: {downwash: false}\n"
             "simulation: {duration: 1.2 s, rate: 100 Hz}\n",
             JT_EXAMPLES_DIR, mount.x, mount.y, mount.z, release);
    char path[1024];
    jt_test_write_in(dir, "case.yaml", text, NULL, path, sizeof path);
    jt_units *u = NULL;
    jt_drop_case *c = NULL;
    jt_error err = {0};
    jt_status st = jt_units_create(&u, &err);
    st = st == JT_OK ? jt_drop_case_load(path, u, &c, &err) : st;
    st = st == JT_OK ? jt_drop_run(c, q, r, &err) : st;
    if (st != JT_OK) {
        fail_msg("%s", err.message);
    }
    jt_drop_case_destroy(c);
    jt_units_destroy(u);
}

static jt_mat3 rot_y(double a)
{
    return (jt_mat3){{{cos(a), 0, sin(a)}, {0, 1, 0}, {-sin(a), 0, cos(a)}}};
}

static jt_mat3 rot_z(double a)
{
    return (jt_mat3){{{cos(a), -sin(a), 0}, {sin(a), cos(a), 0}, {0, 0, 1}}};
}

/* The free store's position in the axes of the helicopter at (p_h, ned_from_heli). */
static jt_vec3 in_heli(jt_vec3 p_store, jt_vec3 p_h, jt_mat3 ned_from_heli)
{
    return jt_mat3_apply(jt_mat3_transpose(ned_from_heli), jt_vec3_sub(p_store, p_h));
}

/* The parabola from the mount's state at t = 0 (no delay). */
static jt_vec3 parabola(jt_vec3 p0, jt_vec3 v0, double t)
{
    return jt_vec3_add(jt_vec3_add(p0, jt_vec3_scale(v0, t)), jt_vec3_make(0, 0, 0.5 * g0 * t * t));
}

static double check_pitch_manoeuvre(double n)
{
    const double V = 40;
    jt_trim_query q = {.V = V, .altitude = 0, .delta_n = n - 1};
    jt_drop_result r;
    fly("{delay: 0 s}", &q, &r);
    double qr = (n - 1) * g0 / V; /* the Puma's data set has g0 too */
    assert_close(r.heli_omega_ned.x, 0, 1e-12);
    assert_close(r.heli_omega_ned.y, qr, 1e-12);
    assert_close(r.heli_omega_ned.z, 0, 1e-12);
    jt_mat3 r0 = jt_quat_to_mat3(r.heli_q_ned_from_heli);
    jt_vec3 m0 = jt_mat3_apply(r0, mount);
    jt_vec3 v_m0 = jt_vec3_add(r.heli_vel_ned, jt_vec3_cross(r.heli_omega_ned, m0));
    jt_vec3 centre = {0, 0, -V / qr};
    for (int i = 0; i < r.store.n; i++) {
        const jt_traj_sample *s = &r.store.samples[i];
        double t = s->t;
        jt_vec3 p_h = jt_vec3_add(centre, jt_mat3_apply(rot_y(qr * t), jt_vec3_scale(centre, -1)));
        jt_mat3 ned_from_heli = jt_mat3_mul(rot_y(qr * t), r0);
        jt_vec3 want = in_heli(parabola(m0, v_m0, t), p_h, ned_from_heli);
        jt_vec3 got = in_heli(s->pos_ned, p_h, ned_from_heli);
        assert_close(got.x, want.x, 1e-6);
        assert_close(got.y, want.y, 1e-6);
        assert_close(got.z, want.z, 1e-6);
        jt_vec3 pos, d;
        jt_quat qh;
        jt_drop_heli_pose(NULL, &r, t, &pos, &qh);
        d = jt_vec3_sub(pos, p_h);
        assert_close(jt_vec3_norm(d), 0, 1e-9 * (1 + V * t));
        /* first order: the fall along the helicopter's z is n g t^2 / 2; the rest grows as t^3
           (the mount's rotation at q, the axes' turn), bounded here by 2 (g |q| + V q^2) t^3 */
        jt_vec3 rel = jt_vec3_sub(got, mount);
        double bound = 2 * (g0 * fabs(qr) + V * qr * qr + g0 * qr * qr) * t * t * t;
        assert_close(rel.z, 0.5 * n * g0 * t * t, bound + 1e-6);
    }
    /* the arc turns by |q| t_end: beyond 5 deg the trim of its first instant is flagged */
    double arc = fabs(qr) * r.store.samples[r.store.n - 1].t;
    bool flagged = (r.trim.validity & (1u << (unsigned)JT_VALIDITY_PULL_UP_ARC)) != 0;
    assert_true(flagged == (arc > 5 * JT_DEG));
    jt_drop_result_free(&r);
    return arc;
}

static void test_push_over_and_pull_up(void **state)
{
    (void)state;
    assert_true(check_pitch_manoeuvre(0.5) > 5 * JT_DEG); /* 8.4 deg over 1.2 s: flagged */
    check_pitch_manoeuvre(0.2);
    check_pitch_manoeuvre(1.8);
    assert_true(check_pitch_manoeuvre(0.95) < 5 * JT_DEG); /* 0.84 deg: not */
}

static void test_level_turn(void **state)
{
    (void)state;
    const double V = 40, delay = 0.3;
    double w;
    assert_int_equal(jt_bank_turn_rate(30 * JT_DEG, V, &w, NULL), JT_OK);
    jt_trim_query q = {.V = V, .turn_rate = w};
    jt_drop_result r;
    fly("{delay: 0.3 s}", &q, &r);
    assert_close(r.heli_omega_ned.z, w, 1e-12);
    jt_mat3 r0 = jt_quat_to_mat3(r.heli_q_ned_from_heli);
    jt_vec3 omega = {0, 0, w};
    /* the mount's state at the end of the delay */
    jt_mat3 rd = jt_mat3_mul(rot_z(w * delay), r0);
    jt_vec3 ph_d = {V / w * sin(w * delay), V / w * (1 - cos(w * delay)), 0};
    jt_vec3 m_d = jt_vec3_add(ph_d, jt_mat3_apply(rd, mount));
    jt_vec3 v_d = jt_vec3_add(jt_mat3_apply(rot_z(w * delay), r.heli_vel_ned),
                              jt_vec3_cross(omega, jt_mat3_apply(rd, mount)));
    for (int i = 0; i < r.store.n; i++) {
        const jt_traj_sample *s = &r.store.samples[i];
        double t = s->t;
        jt_vec3 p_h = {V / w * sin(w * t), V / w * (1 - cos(w * t)), 0};
        jt_mat3 ned_from_heli = jt_mat3_mul(rot_z(w * t), r0);
        jt_vec3 got = in_heli(s->pos_ned, p_h, ned_from_heli);
        jt_vec3 want =
            t <= delay ? mount : in_heli(parabola(m_d, v_d, t - delay), p_h, ned_from_heli);
        assert_close(got.x, want.x, 1e-6);
        assert_close(got.y, want.y, 1e-6);
        assert_close(got.z, want.z, 1e-6);
        if (t <= delay) { /* on the mount it turns with the helicopter (the mount's axes are the
                             helicopter's: no mount attitude given) */
            assert_close(s->omega_body.x, r.trim.omega_heli.x, 1e-9);
            assert_close(s->omega_body.y, r.trim.omega_heli.y, 1e-9);
            assert_close(s->omega_body.z, r.trim.omega_heli.z, 1e-9);
        }
    }
    assert_int_equal(r.trim.validity & (1u << (unsigned)JT_VALIDITY_PULL_UP_ARC), 0);
    jt_drop_result_free(&r);
}

static void test_straight_is_uniform(void **state)
{
    (void)state;
    jt_trim_query q = {.V = 40};
    jt_drop_result r;
    fly("{delay: 0 s}", &q, &r);
    assert_true(jt_vec3_norm(r.heli_omega_ned) == 0);
    jt_vec3 pos;
    jt_quat qh;
    jt_drop_heli_pose(NULL, &r, 0.7, &pos, &qh);
    assert_true(pos.x == 40 * 0.7 && pos.y == 0 && pos.z == 0);
    jt_drop_result_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_push_over_and_pull_up),
        cmocka_unit_test(test_level_turn),
        cmocka_unit_test(test_straight_is_uniform),
    };
    return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
