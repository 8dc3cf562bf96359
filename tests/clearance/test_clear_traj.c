/* Clearance along a trajectory (src/clearance/clear_traj.c): conservative advancement over the
 * interpolated motion. Oracles: closed-form contact, margin and minimum-distance times of boxes
 * and a pyramid in uniform motion, the inelastic-impact energy computed here from its
 * definition, the checks at the samples alone (which miss what the walk must find), and the
 * interpolant sampled densely (for the speed bounds). */
#include "jt_test.h"

#include "jettison/clearance.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* an axis-aligned box, 12 outward triangles */
static void box_arrays(jt_vec3 lo, jt_vec3 hi, double xyz[24], int tri[36])
{
    for (int i = 0; i < 8; i++) {
        xyz[3 * i] = (i & 1) ? hi.x : lo.x;
        xyz[3 * i + 1] = (i & 2) ? hi.y : lo.y;
        xyz[3 * i + 2] = (i & 4) ? hi.z : lo.z;
    }
    static const int t[36] = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
                              2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
    for (int i = 0; i < 36; i++) {
        tri[i] = t[i];
    }
}

static jt_mesh *box_mesh(jt_vec3 lo, jt_vec3 hi)
{
    double xyz[24];
    int tri[36];
    box_arrays(lo, hi, xyz, tri);
    jt_mesh *m = NULL;
    jt_error err = {0};
    assert_int_equal(jt_mesh_from_arrays(xyz, 8, tri, 12, NULL, NULL, 1, NULL, &m, &err), JT_OK);
    return m;
}

/* A square pyramid, apex (ax, ay, top) over a base at z = base (half side s). */
static jt_mesh *pyramid_mesh(double ax, double ay, double top, double base, double s)
{
    double xyz[15] = {-s, -s, base, s, -s, base, s, s, base, -s, s, base, ax, ay, top};
    int tri[18] = {0, 2, 1, 0, 3, 2, 0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4};
    jt_mesh *m = NULL;
    jt_error err = {0};
    assert_int_equal(jt_mesh_from_arrays(xyz, 5, tri, 6, NULL, NULL, 1, NULL, &m, &err), JT_OK);
    return m;
}

/* Uniform straight motion of B's c.g. from p0 with velocity v, n samples over duration. */
static jt_rel_motion straight(jt_vec3 p0, jt_vec3 v, double duration, int n)
{
    jt_rel_motion tr = {.n = n, .samples = calloc((size_t)n, sizeof(jt_rel_sample))};
    assert_non_null(tr.samples);
    for (int k = 0; k < n; k++) {
        double t = duration * k / (n - 1);
        tr.samples[k] = (jt_rel_sample){.t = t, .pos_heli = jt_vec3_add(p0, jt_vec3_scale(v, t)),
                                        .vel_heli = v, .q_heli_from_store = {1, 0, 0, 0}};
    }
    return tr;
}

static jt_clear_traj_opts opts_for(double mass, double ixx, double iyy, double izz)
{
    jt_clear_traj_opts o = jt_clear_traj_opts_default();
    o.store.mass = mass;
    o.store.inertia_body = (jt_mat3){{{ixx, 0, 0}, {0, iyy, 0}, {0, 0, izz}}};
    return o;
}

/* A pyramid flies up through a thin plate between two samples 1 m either side of it. */
static void test_tunnelling_caught(void **state)
{
    (void)state;
    jt_mesh *plate = box_mesh(jt_vec3_make(-1, -1, -0.001), jt_vec3_make(1, 1, 0.001));
    jt_mesh *pyr = pyramid_mesh(0, 0, -0.2, 0.1, 0.1); /* apex up (-z), c.g. at the origin */
    jt_rel_motion tr = straight(jt_vec3_make(0, 0, 1), jt_vec3_make(0, 0, -2), 1.0, 2);
    jt_error err = {0};
    /* the two samples alone: both a metre clear */
    for (int k = 0; k < 2; k++) {
        jt_pose p = jt_clear_motion_pose(&tr, jt_vec3_make(0, 0, 0), tr.samples[k].t);
        jt_clear_result r;
        assert_int_equal(jt_clear_query(plate, pyr, &p, NULL, &r, &err), JT_OK);
        assert_false(r.colliding);
        assert_true(r.distance > 0.7);
    }
    jt_clear_traj_opts o = opts_for(100, 2, 3, 4);
    jt_clear_traj_result res;
    assert_int_equal(jt_clear_trajectory(plate, pyr, &tr, &o, &res, &err), JT_OK);
    assert_true(res.collision);
    /* the apex (0.2 above the c.g.) meets the plate's underside (z = 0.001) */
    double t_true = (1.0 - 0.2 - 0.001) / 2.0;
    assert_true(res.contact.t >= t_true - 1e-12);
    assert_true(res.contact.t <= t_true + o.time_tol);
    assert_close(res.contact.point_b.x, 0.0, 1e-9);
    assert_close(res.contact.point_b.y, 0.0, 1e-9);
    /* r along n: all the approach is absorbed, both energies are m v^2 / 2 */
    assert_close(res.energy_seed, 0.5 * 100 * 4, 1e-9);
    assert_close(res.energy_normal, 0.5 * 100 * 4, 1e-6);
    assert_close(res.normal_speed, 2.0, 1e-9);
    printf("tunnelling: contact at %.6f s (true %.6f), %ld checks\n", res.contact.t, t_true,
           res.checks);
    jt_clear_traj_result_free(&res);
    jt_rel_motion_free(&tr);
    jt_mesh_destroy(plate);
    jt_mesh_destroy(pyr);
}

/* Off-centre apex: the impact turns the store, E_n < m v^2 / 2, from its definition. */
static void test_energy_off_centre(void **state)
{
    (void)state;
    const double e = 0.3, h = 0.2, m = 50, ixx = 2, iyy = 5, izz = 6, v = 3;
    jt_mesh *plate = box_mesh(jt_vec3_make(-2, -2, -0.001), jt_vec3_make(2, 2, 0.001));
    jt_mesh *pyr = pyramid_mesh(e, 0, -h, 0.1, 0.1);
    jt_rel_motion tr = straight(jt_vec3_make(0, 0, 1), jt_vec3_make(0, 0, -v), 1.0, 3);
    jt_clear_traj_opts o = opts_for(m, ixx, iyy, izz);
    jt_clear_traj_result res;
    jt_error err = {0};
    assert_int_equal(jt_clear_trajectory(plate, pyr, &tr, &o, &res, &err), JT_OK);
    assert_true(res.collision);
    /* contact point r = (e, 0, -h) from the c.g., normal n = (0, 0, 1) from the plate towards
     * the store below it: r x n = (0 * 1 - (-h) * 0, (-h) * 0 - e * 1, 0) = (0, -e, 0) */
    double k = 1.0 / m + e * e / iyy;
    assert_close(res.energy_normal, 0.5 * v * v / k, 1e-6 * 0.5 * v * v / k);
    assert_close(res.energy_seed, 0.5 * m * v * v, 1e-9);
    assert_close(res.contact.normal.z, 1.0, 1e-9);
    jt_clear_traj_result_free(&res);
    jt_rel_motion_free(&tr);
    jt_mesh_destroy(plate);
    jt_mesh_destroy(pyr);
}

/* A small cube passes a big box 0.5 m to its side, samples only at both ends: the minimum
 * distance, its time and the first margin crossing, in closed form. */
static void test_min_and_margin(void **state)
{
    (void)state;
    jt_mesh *big = box_mesh(jt_vec3_make(-1, -1, -1), jt_vec3_make(1, 1, 1));
    jt_mesh *cube = box_mesh(jt_vec3_make(-0.1, -0.1, -0.1), jt_vec3_make(0.1, 0.1, 0.1));
    jt_rel_motion tr = straight(jt_vec3_make(-3, 1.6, 0), jt_vec3_make(6, 0, 0), 1.0, 2);
    jt_clear_traj_opts o = opts_for(10, 1, 1, 1);
    o.margin = 0.6;
    o.keep_history = true;
    jt_clear_traj_result res;
    jt_error err = {0};
    assert_int_equal(jt_clear_trajectory(big, cube, &tr, &o, &res, &err), JT_OK);
    assert_false(res.collision);
    assert_true(res.min.distance - 0.5 <= o.distance_tol + 1e-12);
    assert_true(res.min.distance >= 0.5 - 1e-12);
    assert_true(res.min_bound <= 0.5 + 1e-12);
    assert_true(res.min.t > (1.9 / 6) - 1e-9 && res.min.t < (4.1 / 6) + 1e-9);
    /* the margin: sqrt(gx^2 + 0.5^2) = 0.6 at gx = sqrt(0.11), x = -1.1 - gx = -3 + 6 t */
    double t_margin = (3.0 - 1.1 - sqrt(0.11)) / 6.0;
    assert_true(res.margin_violated);
    assert_true(res.margin.t >= t_margin - 1e-12 && res.margin.t <= t_margin + o.time_tol);
    /* history: 101 points, each the closed-form distance */
    assert_int_equal(res.n_history, 101);
    for (int i = 0; i < res.n_history; i++) {
        double x = -3 + 6 * res.history_t[i];
        double gx = fmax(0.0, fabs(x) - 1.1);
        assert_close(res.history_d[i], sqrt(gx * gx + 0.25), 1e-12);
    }
    printf("pass-by: min %.6f at %.4f s (bound %.6f), margin at %.6f (true %.6f), %ld checks\n",
           res.min.distance, res.min.t, res.min_bound, res.margin.t, t_margin, res.checks);
    jt_clear_traj_result_free(&res);
    /* the history to a plot's tolerance: never below the exact distance, never above it by
     * more than max(1 mm, 2 % of it); the walk's answers unchanged */
    o.history_tol = 1e-3;
    o.history_rel_tol = 0.02;
    jt_clear_traj_result tol;
    assert_int_equal(jt_clear_trajectory(big, cube, &tr, &o, &tol, &err), JT_OK);
    assert_int_equal(tol.n_history, 101);
    for (int i = 0; i < tol.n_history; i++) {
        double x = -3 + 6 * tol.history_t[i];
        double gx = fmax(0.0, fabs(x) - 1.1), exact = sqrt(gx * gx + 0.25);
        assert_true(tol.history_d[i] >= exact - 1e-12);
        assert_true(tol.history_d[i] <= exact + fmax(1e-3, 0.02 * tol.history_d[i]) + 1e-12);
    }
    assert_true(tol.min.distance == res.min.distance && tol.min.t == res.min.t);
    jt_clear_traj_result_free(&tol);
    o.history_rel_tol = 1.0;
    assert_int_equal(jt_clear_trajectory(big, cube, &tr, &o, &tol, &err), JT_ERR_INPUT);
    assert_non_null(strstr(err.message, "relative"));
    jt_rel_motion_free(&tr);
    jt_mesh_destroy(big);
    jt_mesh_destroy(cube);
}

/* ---- several parts: a scene built part by part ----------------------------------------- */

enum { SCENE_MAX_V = 20000, SCENE_MAX_T = 40000, SCENE_MAX_P = 8 };

typedef struct scene {
    double xyz[3 * SCENE_MAX_V];
    int tri[3 * SCENE_MAX_T], part[SCENE_MAX_T];
    int nv, nt, np;
    const char *names[SCENE_MAX_P];
} scene;

/* Cleared in place: a compound literal of a megabyte on the stack looks to valgrind like a
 * stack switch. */
static void scene_clear(scene *s)
{
    memset(s, 0, sizeof *s);
}

static int scene_part(scene *s, const char *name)
{
    s->names[s->np] = name;
    return s->np++;
}

static void scene_box(scene *s, int part, jt_vec3 lo, jt_vec3 hi)
{
    double xyz[24];
    int tri[36];
    box_arrays(lo, hi, xyz, tri);
    memcpy(s->xyz + 3 * s->nv, xyz, sizeof xyz);
    for (int i = 0; i < 12; i++) {
        for (int k = 0; k < 3; k++) {
            s->tri[3 * s->nt + k] = s->nv + tri[3 * i + k];
        }
        s->part[s->nt++] = part;
    }
    s->nv += 8;
}

/* An open quad (two triangles) of four corners. */
static void scene_quad(scene *s, int part, const jt_vec3 c[4])
{
    for (int i = 0; i < 4; i++) {
        s->xyz[3 * (s->nv + i)] = c[i].x;
        s->xyz[3 * (s->nv + i) + 1] = c[i].y;
        s->xyz[3 * (s->nv + i) + 2] = c[i].z;
    }
    const int t[6] = {0, 1, 2, 0, 2, 3};
    for (int i = 0; i < 2; i++) {
        for (int k = 0; k < 3; k++) {
            s->tri[3 * s->nt + k] = s->nv + t[3 * i + k];
        }
        s->part[s->nt++] = part;
    }
    s->nv += 4;
}

/* A UV sphere about the origin: n bands, 2n sectors (a vertex on the equator at -x). */
static void scene_sphere(scene *s, int part, double r, int n)
{
    int base = s->nv;
    for (int i = 0; i <= n; i++) {
        double th = JT_PI * i / n;
        for (int j = 0; j < 2 * n; j++) {
            double ph = JT_PI * j / n;
            s->xyz[3 * s->nv] = -r * sin(th) * cos(ph);
            s->xyz[3 * s->nv + 1] = -r * sin(th) * sin(ph);
            s->xyz[3 * s->nv + 2] = r * cos(th);
            s->nv++;
        }
    }
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < 2 * n; j++) {
            int a = base + i * 2 * n + j, b = base + i * 2 * n + (j + 1) % (2 * n);
            int c = a + 2 * n, d = b + 2 * n;
            const int q[6] = {a, c, b, b, c, d};
            for (int k = 0; k < 2; k++) {
                if ((i == 0 && k == 0) || (i == n - 1 && k == 1)) {
                    continue; /* the poles' degenerate halves */
                }
                memcpy(&s->tri[3 * s->nt], &q[3 * k], sizeof(int[3]));
                s->part[s->nt++] = part;
            }
        }
    }
}

static jt_mesh *scene_mesh(const scene *s)
{
    jt_mesh *m = NULL;
    jt_error err = {0};
    if (jt_mesh_from_arrays(s->xyz, s->nv, s->tri, s->nt, s->part, s->names, s->np, NULL, &m,
                            &err) != JT_OK) {
        fail_msg("%s", err.message);
    }
    return m;
}

/* A motion of B's c.g. in A's frame, from a profile: p(t), p'(t), p''(t), no rotation. */
typedef void (*profile_fn)(double t, jt_vec3 *p, jt_vec3 *v, jt_vec3 *a);

static jt_rel_motion sampled(profile_fn f, double duration, int n)
{
    jt_rel_motion tr = {.n = n, .samples = calloc((size_t)n, sizeof(jt_rel_sample))};
    assert_non_null(tr.samples);
    for (int k = 0; k < n; k++) {
        jt_rel_sample *s = &tr.samples[k];
        s->t = duration * k / (n - 1);
        s->q_heli_from_store = (jt_quat){1, 0, 0, 0};
        f(s->t, &s->pos_heli, &s->vel_heli, &s->acc_heli);
    }
    return tr;
}

/* The pylon [-0.2, 0.2]^2 x [-0.5, -0.1] and a fuselage box beside it; the store a 1 x 0.2 x
 * 0.2 box whose top is at its c.g. - 0.1. */
static const double PYLON_BOTTOM = -0.1;

static jt_mesh *pylon_and_fuselage(void)
{
    static scene s;
    scene_clear(&s);
    int pylon = scene_part(&s, "pylon"), fuselage = scene_part(&s, "fuselage");
    scene_box(&s, pylon, jt_vec3_make(-0.2, -0.2, -0.5), jt_vec3_make(0.2, 0.2, PYLON_BOTTOM));
    scene_box(&s, fuselage, jt_vec3_make(-3, 2, -3), jt_vec3_make(3, 3, 3));
    return scene_mesh(&s);
}

/* Falls from touching its pylon (top at the pylon's bottom) at 2 m/s. */
static void fall(double t, jt_vec3 *p, jt_vec3 *v, jt_vec3 *a)
{
    *p = jt_vec3_make(0, 0, 2 * t);
    *v = jt_vec3_make(0, 0, 2);
    *a = jt_vec3_make(0, 0, 0);
}

/* The interface (the mount part) is exempt until t_s, the rest is checked from 0. The store
 * starts on its pylon (touching): without an interface that is a collision at once. */
static void test_interface(void **state)
{
    (void)state;
    jt_mesh *heli = pylon_and_fuselage();
    jt_mesh *store = box_mesh(jt_vec3_make(-0.5, -0.1, -0.1), jt_vec3_make(0.5, 0.1, 0.1));
    jt_rel_motion tr = sampled(fall, 4.0, 401);
    jt_clear_traj_opts o = opts_for(10, 1, 1, 1);
    jt_clear_traj_result res;
    jt_error err = {0};
    assert_int_equal(jt_clear_trajectory(heli, store, &tr, &o, &res, &err), JT_OK);
    assert_int_equal(res.verdict, JT_CLEAR_COLLISION);
    assert_close(res.contact.t, 0.0, 0.0);
    assert_false(res.recontact);
    jt_clear_traj_result_free(&res);
    o.mount_part = 0;
    o.t_separation = 0.05;
    assert_int_equal(jt_clear_trajectory(heli, store, &tr, &o, &res, &err), JT_OK);
    assert_int_equal(res.verdict, JT_CLEAR_CLEAR);
    /* the pylon counts from t_s: 0.1 m below it then, the minimum after separation */
    assert_true(res.parts[0].interface && res.parts[0].checked);
    assert_close(res.parts[0].t_start, 0.05, 0.0);
    assert_close(res.parts[0].d_start, 0.1, 1e-12);
    assert_int_equal(res.min.part_a, 0);
    assert_close(res.min.distance, 0.1, 1e-12);
    assert_close(res.min.t, 0.05, 1e-15);
    /* on the carriage the nearest part but the interface: the fuselage, 1.9 m beside */
    assert_int_equal(res.carriage.part_a, 1);
    assert_close(res.carriage.distance, 1.9, 1e-12);
    assert_close(res.carriage.t, 0.0, 0.0);
    assert_false(res.passed); /* it only recedes from both */
    /* it left the danger volume (the parts' box) once clear of it by its radius, moving away */
    double r = sqrt(0.25 + 0.01 + 0.01);
    assert_true(res.left);
    assert_close(res.t_clear, ceil((3 + r) / 2 * 100 - 1e-9) / 100, 1e-12);
    assert_close(res.t_end, res.t_clear, 0.0);
    /* a store still on its rack has not left, even outside the box: with t_s later than that
       the check ends at the first sample from t_s on */
    double t_left = res.t_clear;
    jt_clear_traj_result_free(&res);
    o.t_separation = t_left + 0.105;
    assert_int_equal(jt_clear_trajectory(heli, store, &tr, &o, &res, &err), JT_OK);
    assert_true(res.left);
    assert_close(res.t_clear, ceil(o.t_separation * 100) / 100, 1e-12);
    jt_clear_traj_result_free(&res);
    o.t_separation = 0.05;
    /* bad options name the field */
    o.margin = -1;
    assert_int_equal(jt_clear_trajectory(heli, store, &tr, &o, &res, &err), JT_ERR_INPUT);
    assert_non_null(strstr(err.message, "margin"));
    jt_rel_motion_free(&tr);
    jt_mesh_destroy(heli);
    jt_mesh_destroy(store);
}

/* A hook that does not open: t_s not reached is a hang-up, whatever else; the interface is never
 * checked. Too short a motion, the store still in the danger volume, is undetermined. */
static void test_hang_up_and_undetermined(void **state)
{
    (void)state;
    jt_mesh *heli = pylon_and_fuselage();
    jt_mesh *store = box_mesh(jt_vec3_make(-0.5, -0.1, -0.1), jt_vec3_make(0.5, 0.1, 0.1));
    jt_rel_motion held = straight(jt_vec3_make(0, 0, 0), jt_vec3_make(0, 0, 0), 3.0, 31);
    jt_clear_traj_opts o = opts_for(10, 1, 1, 1);
    o.mount_part = 0;
    o.margin = 0.15;
    o.t_separation = INFINITY;
    jt_clear_traj_result res;
    jt_error err = {0};
    assert_int_equal(jt_clear_trajectory(heli, store, &held, &o, &res, &err), JT_OK);
    assert_int_equal(res.verdict, JT_CLEAR_HANG_UP);
    assert_string_equal(jt_clear_verdict_name(res.verdict), "hang-up");
    assert_false(res.parts[0].checked);
    assert_false(res.collision);
    assert_false(res.left);
    assert_false(res.passed);
    assert_true(isnan(res.min.t));
    jt_clear_traj_result_free(&res);
    /* separated, but the motion ends 0.5 m below: the box of the parts reaches 3 m down */
    jt_rel_motion short_fall = sampled(fall, 0.25, 26);
    o.t_separation = 0.05;
    assert_int_equal(jt_clear_trajectory(heli, store, &short_fall, &o, &res, &err), JT_OK);
    assert_int_equal(res.verdict, JT_CLEAR_UNDETERMINED);
    assert_false(res.left);
    assert_close(res.t_end, 0.25, 1e-15);
    jt_clear_traj_result_free(&res);
    jt_rel_motion_free(&held);
    jt_rel_motion_free(&short_fall);
    jt_mesh_destroy(heli);
    jt_mesh_destroy(store);
}

/* Down 0.05 m and back up into the pylon: z = w t - g t^2 / 2 from touching. */
static void bounce(double t, jt_vec3 *p, jt_vec3 *v, jt_vec3 *a)
{
    const double w = 1.0, g = 10.0;
    *p = jt_vec3_make(0, 0, w * t - 0.5 * g * t * t);
    *v = jt_vec3_make(0, 0, w - g * t);
    *a = jt_vec3_make(0, 0, -g);
}

/* Down 50 mm and back to 10 mm under the pylon (d = 0.01 + 0.05 sin^2(pi t / 0.2)), then away
 * under 10 m/s^2. */
static void return_near(double t, jt_vec3 *p, jt_vec3 *v, jt_vec3 *a)
{
    const double T = 0.2, k = JT_PI / T;
    if (t <= T) {
        *p = jt_vec3_make(0, 0, 0.01 + 0.05 * sin(k * t) * sin(k * t));
        *v = jt_vec3_make(0, 0, 0.05 * k * sin(2 * k * t));
        *a = jt_vec3_make(0, 0, 0.1 * k * k * cos(2 * k * t));
    } else {
        *p = jt_vec3_make(0, 0, 0.01 + 5.0 * (t - T) * (t - T));
        *v = jt_vec3_make(0, 0, 10.0 * (t - T));
        *a = jt_vec3_make(0, 0, 10.0);
    }
}

/* After t_s the interface is a part like any other: back into it is a re-contact (a collision,
 * recontact true), at the analytic time; back inside its starting distance without touching
 * is a margin violation (it must recede until it is its margin away). */
static void test_recontact(void **state)
{
    (void)state;
    jt_mesh *heli = pylon_and_fuselage();
    jt_mesh *store = box_mesh(jt_vec3_make(-0.5, -0.1, -0.1), jt_vec3_make(0.5, 0.1, 0.1));
    jt_rel_motion up = sampled(bounce, 0.4, 41);
    jt_clear_traj_opts o = opts_for(10, 1, 1, 1);
    o.mount_part = 0;
    o.margin = 0.15;
    o.t_separation = 0.05;
    jt_clear_traj_result res;
    jt_error err = {0};
    assert_int_equal(jt_clear_trajectory(heli, store, &up, &o, &res, &err), JT_OK);
    assert_int_equal(res.verdict, JT_CLEAR_COLLISION);
    assert_true(res.recontact);
    assert_int_equal(res.contact.part_a, 0);
    /* back at the pylon (z = 0) at t = 2 w / g = 0.2 s */
    assert_true(res.contact.t >= 0.2 - 1e-9 && res.contact.t <= 0.2 + o.time_tol);
    /* the pylon within its margin when its check began, and it came closer: a violation */
    assert_true(res.parts[0].receding);
    assert_true(res.margin_violated);
    assert_close(res.parts[0].d_start, 0.05 - 0.5 * 10 * 0.05 * 0.05, 1e-9);
    jt_clear_traj_result_free(&res);
    jt_rel_motion_free(&up);

    jt_rel_motion near = sampled(return_near, 1.2, 121);
    o.t_separation = 0.05; /* then 10 + 50 sin^2(pi / 4) = 35 mm under the pylon */
    assert_int_equal(jt_clear_trajectory(heli, store, &near, &o, &res, &err), JT_OK);
    assert_int_equal(res.verdict, JT_CLEAR_MARGIN);
    assert_false(res.collision);
    assert_int_equal(res.margin.part_a, 0);
    double d_s = 0.01 + 0.05 * 0.5;
    assert_close(res.parts[0].d_start, d_s, 1e-9);
    /* first below d_s - distance_tol on the way back: sin^2(pi t / 0.2) = (d_s - 1 mm - 0.01)
       / 0.05 after the top at 0.1 s */
    double x = (d_s - o.distance_tol - 0.01) / 0.05, t_v = 0.2 - asin(sqrt(x)) / (JT_PI / 0.2);
    assert_true(res.margin.t >= t_v - 1e-9 && res.margin.t <= t_v + o.time_tol);
    /* the closest pass: the 10 mm it came back to, at 0.2 s */
    assert_true(res.passed);
    assert_int_equal(res.pass.part_a, 0);
    assert_close(res.pass.distance, 0.01, o.distance_tol);
    assert_true(res.left);
    jt_clear_traj_result_free(&res);
    /* a store that hangs on a little longer and leaves at once recedes: clear */
    o.t_separation = 0.2;
    assert_int_equal(jt_clear_trajectory(heli, store, &near, &o, &res, &err), JT_OK);
    assert_int_equal(res.verdict, JT_CLEAR_CLEAR);
    assert_true(res.parts[0].receding && isfinite(res.parts[0].t_reached));
    jt_clear_traj_result_free(&res);
    jt_rel_motion_free(&near);
    jt_mesh_destroy(heli);
    jt_mesh_destroy(store);
}

/* The pass-by of a sphere at a plate's corner (test_closest_pass) */
static const double PASS_B = 0.6, PASS_R = 0.1, PASS_V = 2.0, PASS_T = 0.2, PASS_GAP = 0.05;

static void pass_by(double t, jt_vec3 *p, jt_vec3 *v, jt_vec3 *a)
{
    *p = jt_vec3_make(PASS_V * (t - PASS_T), -PASS_B, 0);
    *v = jt_vec3_make(PASS_V, 0, 0);
    *a = jt_vec3_make(0, 0, 0);
}

/* A sphere (radius r) flies at v along y = -b past the corner of a square plate turned 45 deg
 * (its corner at the origin, the plate in the wedge y >= |x|): near the corner its distance is
 * sqrt((v (t - t*))^2 + b^2) - r, a pass of b - r at t*. All the while a "pylon" box it recedes
 * from is nearer (0.45 m at t*): the nearest part's distance only grows, so the pass is
 * found on the plate's own distance. The faceted sphere (64 bands) is inside the true one by at
 * most r (1 - cos(pi / 64)); a minimum's time is defined only to sqrt(2 b dd) / v for a
 * distance known to dd. */
static void test_closest_pass(void **state)
{
    (void)state;
    static scene h, b;
    scene_clear(&h);
    scene_clear(&b);
    int plate = scene_part(&h, "plate"), pylon = scene_part(&h, "pylon");
    const double L = 0.5;
    const jt_vec3 corners[4] = {{0, 0, 0}, {L / sqrt(2), L / sqrt(2), 0}, {0, L * sqrt(2), 0},
                                {-L / sqrt(2), L / sqrt(2), 0}};
    scene_quad(&h, plate, corners);
    double face = -PASS_V * PASS_T - PASS_R - PASS_GAP; /* the pylon's +x face */
    scene_box(&h, pylon, jt_vec3_make(face - 0.1, -PASS_B - 0.05, -0.05),
              jt_vec3_make(face, -PASS_B + 0.05, 0.05));
    scene_sphere(&b, scene_part(&b, "sphere"), PASS_R, 64);
    jt_mesh *heli = scene_mesh(&h), *store = scene_mesh(&b);
    jt_rel_motion tr = sampled(pass_by, 0.6, 61);
    jt_clear_traj_opts o = opts_for(5, 0.02, 0.02, 0.02);
    o.history_tol = 1e-3;
    o.history_rel_tol = 0.005;
    o.keep_history = true;
    jt_clear_traj_result res;
    jt_error err = {0};
    assert_int_equal(jt_clear_trajectory(heli, store, &tr, &o, &res, &err), JT_OK);
    assert_int_equal(res.verdict, JT_CLEAR_CLEAR);
    double facet = PASS_R * (1 - cos(JT_PI / 64)), d = PASS_B - PASS_R;
    assert_true(res.passed);
    assert_int_equal(res.pass.part_a, plate);
    assert_true(res.pass.distance >= d - 1e-12 && res.pass.distance <= d + facet + o.distance_tol);
    double dt = sqrt(2 * PASS_B * (facet + o.distance_tol)) / PASS_V;
    assert_close(res.pass.t, PASS_T, dt);
    printf("pass: %.6f m at %.5f s (analytic %.6f at %.5f; faceting %.2g m, time to %.2g s), "
           "%ld checks\n", res.pass.distance, res.pass.t, d, PASS_T, facet, dt, res.checks);
    /* the search finds the plate's least exact distance over a grid of 2001 times around t*
     * to its time_tol / 2 (d'' = v^2 / b there: 1.7e-8 m at 5e-5 s) */
    jt_clear_opts plate_only = jt_clear_opts_default();
    bool skip_pylon[2] = {false, true};
    plate_only.skip_a = skip_pylon;
    double grid_min = INFINITY;
    for (int i = 0; i <= 2000; i++) {
        jt_pose pose = jt_clear_motion_pose(&tr, o.store.cg_body, PASS_T - 0.01 + 1e-5 * i);
        jt_clear_result q;
        assert_int_equal(jt_clear_query(heli, store, &pose, &plate_only, &q, &err), JT_OK);
        grid_min = fmin(grid_min, q.distance);
    }
    assert_true(res.pass.distance <= grid_min + 2e-8);
    /* without the history the same pass, to the bit (the search does not read it) */
    o.keep_history = false;
    jt_clear_traj_result bare;
    assert_int_equal(jt_clear_trajectory(heli, store, &tr, &o, &bare, &err), JT_OK);
    assert_true(bare.passed && bare.pass.distance == res.pass.distance &&
                bare.pass.t == res.pass.t && bare.pass.part_a == res.pass.part_a);
    assert_int_equal(bare.n_history, 0);
    jt_clear_traj_result_free(&bare);
    o.keep_history = true;
    /* the pylon, nearer then, has none; the history follows the nearest part */
    assert_false(res.parts[pylon].passed);
    int k = (int)lround(PASS_T / o.series_dt);
    assert_close(res.history_t[k], PASS_T, 1e-12);
    assert_close(res.history_d[k], PASS_GAP + PASS_V * PASS_T, 1e-3 + 0.005 * 0.5);
    jt_clear_traj_result_free(&res);
    /* beyond the pass range no pass is looked for */
    o.pass_range = 0.4;
    assert_int_equal(jt_clear_trajectory(heli, store, &tr, &o, &res, &err), JT_OK);
    assert_false(res.passed);
    jt_clear_traj_result_free(&res);
    jt_rel_motion_free(&tr);
    jt_mesh_destroy(heli);
    jt_mesh_destroy(store);
}

/* Shallow passes, where a part's series is first tried for a proof that it holds no dip
 * (clear_pass.c, surely_no_dip): the sphere at v = 0.5 m/s past the plate's corner at
 * b, the trajectory only as long as gives a dip `depth` deep on either side, the receding
 * pylon nearer all along (so the history shows no dip). The plate's walk makes a check or two
 * (its gap / speed is longer than the flight) and shows no dip, so the proof is tried, and near
 * the corner the distance changes by less than the coarse bands: the proof must fail there and
 * the series find the pass (the pylon's proof holds: it has none). */
static void test_shallow_pass(void **state)
{
    (void)state;
    static scene h, b;
    const double v = 0.5, r = 0.1, depths[4] = {0.008, 0.012, 0.02, 0.05}, dists[2] = {0.4, 0.6};
    for (int i = 0; i < 8; i++) {
        double dist = dists[i / 4], depth = depths[i % 4];
        double half = sqrt((dist + depth) * (dist + depth) - dist * dist) / v; /* s to t* */
        scene_clear(&h);
        scene_clear(&b);
        int plate = scene_part(&h, "plate"), pylon = scene_part(&h, "pylon");
        const jt_vec3 corners[4] = {{0, 0, 0}, {0.5, 0.5, 0}, {0, 1, 0}, {-0.5, 0.5, 0}};
        scene_quad(&h, plate, corners);
        double face = -v * half - r - 0.05; /* the pylon's +x face, 5 cm from the sphere */
        scene_box(&h, pylon, jt_vec3_make(face - 0.1, -dist - 0.05, -0.05),
                  jt_vec3_make(face, -dist + 0.05, 0.05));
        scene_sphere(&b, scene_part(&b, "sphere"), r, 64);
        jt_mesh *heli = scene_mesh(&h), *store = scene_mesh(&b);
        int n = (int)ceil(2 * half / 0.01) + 1;
        jt_rel_motion tr = straight(jt_vec3_make(-v * half, -dist, 0), jt_vec3_make(v, 0, 0),
                                    2 * half, n);
        jt_clear_traj_opts o = opts_for(5, 0.02, 0.02, 0.02);
        o.history_tol = 1e-3;
        o.history_rel_tol = 0.005;
        jt_clear_traj_result res;
        jt_error err = {0};
        assert_int_equal(jt_clear_trajectory(heli, store, &tr, &o, &res, &err), JT_OK);
        double facet = r * (1 - cos(JT_PI / 64)), d = dist - r;
        assert_true(res.passed);
        assert_int_equal(res.pass.part_a, plate);
        assert_true(res.pass.distance >= d - 1e-12 &&
                    res.pass.distance <= d + facet + o.distance_tol);
        assert_false(res.parts[pylon].passed);
        printf("pass %.3f m, %.0f mm deep: found %.6f m, %ld checks\n", d, 1e3 * depth,
               res.pass.distance, res.checks);
        jt_clear_traj_result_free(&res);
        jt_rel_motion_free(&tr);
        jt_mesh_destroy(heli);
        jt_mesh_destroy(store);
    }
}

/* A part's first check is asked to max(distance_tol, 10 %), but a part that starts within its
 * margin recedes from its exact start: a start whose band holds the margin is asked again
 * exactly. The sphere (64 bands) starts over a plate at an attitude where a query to
 * distance_tol lands above the margin and the exact distance below it: the mode taken from a
 * toleranced answer would hold the margin (a violation at once, or none at all) instead of
 * receding. */
static void test_start_near_margin(void **state)
{
    (void)state;
    static scene h, b;
    scene_clear(&h);
    scene_clear(&b);
    const jt_vec3 plate[4] = {{-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, 2, 0}};
    scene_quad(&h, scene_part(&h, "plate"), plate);
    scene_sphere(&b, scene_part(&b, "sphere"), 0.1, 64);
    jt_mesh *heli = scene_mesh(&h), *store = scene_mesh(&b);
    jt_rel_motion tr = straight(jt_vec3_make(0, 0, -0.2), jt_vec3_make(0, 0, -1), 0.5, 51);
    jt_clear_traj_opts o = opts_for(5, 0.02, 0.02, 0.02);
    jt_error err = {0};
    double exact = 0, toleranced = 0;
    for (int k = 0; k < 200 && !(toleranced > exact + 1e-5); k++) { /* an attitude that shows it */
        double a = 0.0137 * k;
        jt_quat q = {cos(a), sin(a) * 0.6, sin(a) * 0.8, 0};
        for (int i = 0; i < tr.n; i++) {
            tr.samples[i].q_heli_from_store = q;
        }
        jt_pose pose = jt_clear_motion_pose(&tr, o.store.cg_body, 0);
        jt_clear_opts qo = jt_clear_opts_default();
        jt_clear_result r;
        assert_int_equal(jt_clear_query(heli, store, &pose, &qo, &r, &err), JT_OK);
        exact = r.distance;
        qo.tolerance = o.distance_tol;
        assert_int_equal(jt_clear_query(heli, store, &pose, &qo, &r, &err), JT_OK);
        toleranced = r.distance;
    }
    assert_true(toleranced > exact + 1e-5);
    o.margin = 0.5 * (exact + toleranced);
    jt_clear_traj_result res;
    assert_int_equal(jt_clear_trajectory(heli, store, &tr, &o, &res, &err), JT_OK);
    assert_true(res.parts[0].receding);
    assert_true(res.parts[0].d_start == exact);
    assert_int_equal(res.verdict, JT_CLEAR_CLEAR); /* it rises away: never below its floor */
    assert_false(res.margin_violated);
    jt_clear_traj_result_free(&res);
    /* beyond the margin by 2 mm: the first check's band (10 %, 10 mm here) holds the margin, so
       it is asked again exactly: held, d_start exact */
    o.margin = exact - 2 * o.distance_tol;
    assert_int_equal(jt_clear_trajectory(heli, store, &tr, &o, &res, &err), JT_OK);
    assert_false(res.parts[0].receding);
    assert_true(res.parts[0].d_start == exact);
    jt_clear_traj_result_free(&res);
    /* beyond it by half the distance: held on the first check alone, d_start within its band
       (d >= s - 0.1 s) */
    o.margin = 0.5 * exact;
    assert_int_equal(jt_clear_trajectory(heli, store, &tr, &o, &res, &err), JT_OK);
    assert_false(res.parts[0].receding);
    double d0 = res.parts[0].d_start;
    assert_true(d0 >= exact && d0 <= fmax(exact + o.distance_tol, exact / 0.9));
    printf("start %.9f m exact, %.9f to 1 mm; held from %.9f m\n", exact, toleranced, d0);
    jt_clear_traj_result_free(&res);
    jt_rel_motion_free(&tr);
    jt_mesh_destroy(heli);
    jt_mesh_destroy(store);
}

/* Per-part margins: a rotor disc held to 0.5 m, the rest to 0.15 m. Rising to 0.3 m under the
 * disc (z = 0.4 - w t + g t^2 / 2, its top 0.1 m above its c.g.) violates the disc's margin,
 * not the fuselage's, 0.2 m beside it all along; the danger volume grows by the largest
 * margin. */
static const double RISE_W = 2.8284271247461903, RISE_G = 10.0;

static void pass_under(double t, jt_vec3 *p, jt_vec3 *v, jt_vec3 *a)
{
    *p = jt_vec3_make(-1.5 + 6 * t, 0, 0.4 - RISE_W * t + 0.5 * RISE_G * t * t);
    *v = jt_vec3_make(6, 0, -RISE_W + RISE_G * t);
    *a = jt_vec3_make(0, 0, RISE_G);
}

static void test_part_margins(void **state)
{
    (void)state;
    static scene h;
    scene_clear(&h);
    int rotor = scene_part(&h, "rotor"), fuselage = scene_part(&h, "fuselage");
    const jt_vec3 disc[4] = {{-2, -2, -0.4}, {2, -2, -0.4}, {2, 2, -0.4}, {-2, 2, -0.4}};
    scene_quad(&h, rotor, disc);
    scene_box(&h, fuselage, jt_vec3_make(-4, 0.3, -1), jt_vec3_make(4, 1, 1));
    jt_mesh *heli = scene_mesh(&h);
    jt_mesh *store = box_mesh(jt_vec3_make(-0.1, -0.1, -0.1), jt_vec3_make(0.1, 0.1, 0.1));
    jt_rel_motion tr = sampled(pass_under, 2.0, 201);
    double margins[2] = {0.5, -1}; /* the fuselage: the default */
    jt_clear_traj_opts o = opts_for(10, 1, 1, 1);
    o.margin = 0.15;
    o.part_margin = margins;
    jt_clear_traj_result res;
    jt_error err = {0};
    assert_int_equal(jt_clear_trajectory(heli, store, &tr, &o, &res, &err), JT_OK);
    assert_close(res.parts[rotor].margin_distance, 0.5, 0.0);
    assert_close(res.parts[fuselage].margin_distance, 0.15, 0.0);
    assert_int_equal(res.verdict, JT_CLEAR_MARGIN);
    assert_int_equal(res.margin.part_a, rotor);
    assert_false(res.parts[fuselage].margin_violated);
    assert_close(res.parts[rotor].d_start, 0.7, 1e-12);
    assert_close(res.parts[fuselage].d_start, 0.2, 1e-12);
    /* the disc's margin first crossed on the way up: 0.4 - 0.1 - z = 0.5 - 0.4 */
    double t_m = (RISE_W - sqrt(RISE_W * RISE_W - 2 * RISE_G * 0.2)) / RISE_G;
    assert_true(res.margin.t >= t_m - 1e-9 && res.margin.t <= t_m + o.time_tol);
    /* the closest pass: 0.3 m under the disc at the top of the rise, w / g */
    assert_true(res.passed);
    assert_int_equal(res.pass.part_a, rotor);
    assert_close(res.pass.distance, 0.3, o.distance_tol);
    assert_close(res.danger.lo.z, -1 - 0.5, 1e-12);
    assert_close(res.danger.hi.y, 2 + 0.5, 1e-12);
    jt_clear_traj_result_free(&res);
    margins[0] = 0.25;
    assert_int_equal(jt_clear_trajectory(heli, store, &tr, &o, &res, &err), JT_OK);
    assert_int_equal(res.verdict, JT_CLEAR_CLEAR);
    assert_true(res.left);
    jt_clear_traj_result_free(&res);
    jt_rel_motion_free(&tr);
    jt_mesh_destroy(heli);
    jt_mesh_destroy(store);
}

static double urand(uint64_t *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*s >> 11) / 9007199254740992.0;
}

static jt_vec3 rvec(uint64_t *s, double k)
{
    return jt_vec3_make(k * (2 * urand(s) - 1), k * (2 * urand(s) - 1), k * (2 * urand(s) - 1));
}

/* The interpolant's speed and rate never exceed jt_traj_segment_bounds, which is not loose by
 * more than the hull of its control points allows. */
static void test_segment_bounds(void **state)
{
    (void)state;
    uint64_t seed = 12345;
    for (int trial = 0; trial < 200; trial++) {
        jt_traj_sample a = {.t = 0.0, .pos_ned = rvec(&seed, 1), .vel_ned = rvec(&seed, 20),
                            .acc_ned = rvec(&seed, 50), .omega_body = rvec(&seed, 3)};
        jt_traj_sample b = a;
        b.t = 0.01 + 0.05 * urand(&seed);
        b.pos_ned = jt_vec3_add(a.pos_ned, jt_vec3_scale(a.vel_ned, b.t));
        b.vel_ned = jt_vec3_add(a.vel_ned, rvec(&seed, 2));
        b.acc_ned = rvec(&seed, 50);
        a.q_ned_from_body = jt_quat_normalize((jt_quat){1, 0.2, -0.1, 0.3});
        b.q_ned_from_body = jt_quat_mul(a.q_ned_from_body,
                                        jt_quat_from_axis_angle(a.omega_body, b.t *
                                                                jt_vec3_norm(a.omega_body)));
        b.omega_body = jt_vec3_add(a.omega_body, rvec(&seed, 0.5));
        double vmax, wmax, vseen = 0, wseen = 0;
        jt_traj_segment_bounds(&a, &b, &vmax, &wmax);
        for (int i = 0; i <= 1000; i++) {
            jt_traj_pose p = jt_traj_sample_interp(&a, &b, b.t * i / 1000.0);
            vseen = fmax(vseen, jt_vec3_norm(p.vel_ned));
            wseen = fmax(wseen, jt_vec3_norm(p.omega_body));
        }
        assert_true(vseen <= vmax * (1 + 1e-12));
        assert_true(wseen <= wmax * (1 + 1e-12));
        assert_true(vmax <= 1.5 * vseen); /* useful: not a gross overestimate */
        assert_true(wmax <= 1.5 * wseen);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tunnelling_caught),
        cmocka_unit_test(test_energy_off_centre),
        cmocka_unit_test(test_min_and_margin),
        cmocka_unit_test(test_interface),
        cmocka_unit_test(test_hang_up_and_undetermined),
        cmocka_unit_test(test_recontact),
        cmocka_unit_test(test_closest_pass),
        cmocka_unit_test(test_shallow_pass),
        cmocka_unit_test(test_start_near_margin),
        cmocka_unit_test(test_part_margins),
        cmocka_unit_test(test_segment_bounds),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
