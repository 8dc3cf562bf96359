/* The helicopter after a release: jt_heli_loads, jt_heli_mass_props and jt_heli_fly.
 *
 * Oracles: (1) the trim itself: at a trimmed state the loads plus the weight are the trim's
 * residuals, so they balance, and jt_heli_flapping there is the trim's flapping; (2) the
 * closed-form hover flapping response to body rates of a rigid blade with a centre spring
 * (the flap equation's first harmonics with u_T = r, solved by hand: docs/helicopter.md);
 * (3) damping signs: roll, pitch and yaw rates are opposed;
 * (4) equilibrium: with nothing released the 6DoF helicopter holds its steady path;
 * (5) the loaded mass properties against their closed forms (sums and parallel axes);
 * (6) Newton at the release of a carried store: the c.g. left accelerates up by m_s g / m' and
 * the moment of the lost weight rolls and pitches it, I' w' = r_s x (-m_s g). */
#include "jt_test.h"

#include "helicopter/heli_impl.h"
#include "jettison/helicopter.h"
#include "jettison/dynamics.h"
#include "jettison/units.h"

#include <math.h>
#include <string.h>

static const double kt = 1852.0 / 3600, fpm = 0.00508;

static double density_at(const jt_trim_query *q)
{
    jt_air air;
    jt_error err = {0};
    assert_int_equal(jt_atmosphere(q->altitude, q->dt, &air, &err), JT_OK);
    return air.density;
}

/* Trim in the ISA, as jt_heli_case_trim would; tol: force tolerance / weight. */
static jt_trim trim_at(const jt_heli *h, const jt_trim_query *q, double tol)
{
    return jt_test_trim(h, q->V, q->R, q->S, density_at(q), tol);
}

static void check_balance(const char *name, const jt_trim_query *q)
{
    jt_heli h = jt_test_load_heli(name);
    jt_trim t = trim_at(&h, q, 1e-6);
    double w = h.mass * h.gravity, wr = w * h.main.radius, res[6];
    jt_trim scratch;
    jt_flight f = {.V = q->V, .R = q->R, .S = q->S, .density = density_at(q)};
    jt_trim_eval(&h, &f, &t.x, res, &scratch);
    jt_vec3 fo, mo;
    jt_heli_loads(&h, &t.x, t.v_heli, jt_vec3_make(0, 0, 0), f.density, &fo, &mo);
    jt_mat3 heli_from_ned =
        jt_mat3_transpose(jt_quat_to_mat3(jt_quat_from_euler321(t.psi, t.x.theta, t.x.phi)));
    jt_vec3 g = jt_mat3_apply(heli_from_ned, jt_vec3_make(0, 0, w));
    double sum[6] = {fo.x + g.x, fo.y + g.y, fo.z + g.z, mo.x, mo.y, mo.z};
    double worst = 0;
    for (int i = 0; i < 6; i++) {
        double scale = i < 3 ? w : wr;
        worst = fmax(worst, fabs(sum[i] - res[i]) / scale);
        assert_close(sum[i] / scale, res[i] / scale, 1e-9);
        assert_true(fabs(sum[i]) <= 1e-6 * scale); /* and they balance */
    }
    /* the flapping those loads are solved with is the trim's (what the rotor's disc is coned
     * and tilted by, docs/clearance.md) */
    double beta[3];
    jt_heli_flapping(&h, &t.x, t.v_heli, jt_vec3_make(0, 0, 0), f.density, beta);
    assert_close(beta[0], t.beta0, 1e-12);
    assert_close(beta[1], t.beta1c, 1e-12);
    assert_close(beta[2], t.beta1s, 1e-12);
    printf("# %s V %.0f kt R %.2f m/s S %.0f deg: |loads + weight - residual| <= %.1e W\n", name,
           q->V / kt, q->R, q->S / JT_DEG, worst);
}

static void test_loads_balance_at_trim(void **state)
{
    (void)state;
    const jt_trim_query puma[] = {
        {.V = 0, .R = 0, .S = 0, .dt = 0, .altitude = 0},
        {.V = 40 * kt, .R = 0, .S = 0, .dt = 0, .altitude = 0},
        {.V = 80 * kt, .R = 500 * fpm, .S = 0, .dt = 0, .altitude = 0},
        {.V = 80 * kt, .R = 0, .S = 10 * JT_DEG, .dt = 15, .altitude = 300},
        {.V = 120 * kt, .R = -500 * fpm, .S = -5 * JT_DEG, .dt = 0, .altitude = 0}};
    const jt_trim_query bo105[] = {
        {.V = 0, .R = 2, .S = 0, .dt = 0, .altitude = 0},
        {.V = 50 * kt, .R = 0, .S = -10 * JT_DEG, .dt = 0, .altitude = 0},
        {.V = 100 * kt, .R = 0, .S = 5 * JT_DEG, .dt = -10, .altitude = 1000}};
    for (size_t i = 0; i < sizeof puma / sizeof puma[0]; i++) {
        check_balance("puma", &puma[i]);
    }
    for (size_t i = 0; i < sizeof bo105 / sizeof bo105[0]; i++) {
        check_balance("bo105", &bo105[i]);
    }
}

/* Hover, u_T = r, no cyclic: the first harmonics of the flap equation with rates p, q are
 *   (lb2 - 1) b1c = (g/8)(q - b1s) + 2 d p,   (lb2 - 1) b1s = (g/8)(b1c + d p) - 2 q
 * (rates / Omega; g = gamma). The quadrature is exact, so they hold to round-off. */
static void test_hover_flapping_rates(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("bo105");
    const double rho = 1.225, rates[3][2] = {{0.3, 0}, {0, 0.3}, {-0.2, 0.25}};
    for (int d = -1; d <= 1; d += 2) {
        jt_rotor r = h.main;
        r.direction = d;
        r.shaft_tilt = 0;
        double lb2 = 1 + r.hub_stiffness / (r.flap_inertia * r.omega * r.omega);
        double g8 = rho * r.lift_slope * r.chord * pow(r.radius, 4) / r.flap_inertia / 8;
        rotor_out o0;
        rotor_eval(&r, rho, jt_vec3_make(0, 0, 0), 0.2, 0, 0, true, &o0);
        for (int k = 0; k < 3; k++) {
            double p = rates[k][0] / r.omega, q = rates[k][1] / r.omega;
            rotor_out o;
            rotor_eval_rates(&r, rho, jt_vec3_make(0, 0, 0),
                             jt_vec3_make(rates[k][0], rates[k][1], 0), 0.2, 0, 0, true, &o);
            double a = lb2 - 1, b1 = g8 * q + 2 * d * p, b2 = g8 * d * p - 2 * q;
            double det = a * a + g8 * g8;
            assert_close(o.beta[1], (a * b1 - g8 * b2) / det, 1e-12);
            assert_close(o.beta[2], (a * b2 + g8 * b1) / det, 1e-12);
            assert_close(o.beta[0], o0.beta[0], 1e-12);
        }
    }
}

/* Rates are damped: dL/dp, dM/dq, dN/dr < 0 at 80 kt (rotor, tailplane, fin, tail rotor). */
static void test_rate_damping(void **state)
{
    (void)state;
    const char *names[2] = {"puma", "bo105"};
    for (int n = 0; n < 2; n++) {
        jt_heli h = jt_test_load_heli(names[n]);
        jt_trim_query q = {.V = 80 * kt, .R = 0, .S = 0, .dt = 0, .altitude = 0};
        jt_trim t = trim_at(&h, &q, 1e-6);
        double rho = density_at(&q), d[3];
        for (int k = 0; k < 3; k++) {
            double w[3] = {0, 0, 0};
            w[k] = 0.01;
            jt_vec3 fp, mp, fm, mm;
            jt_heli_loads(&h, &t.x, t.v_heli, jt_vec3_make(w[0], w[1], w[2]), rho, &fp, &mp);
            jt_heli_loads(&h, &t.x, t.v_heli, jt_vec3_make(-w[0], -w[1], -w[2]), rho, &fm, &mm);
            d[k] = (jt_vec3_get(mp, k) - jt_vec3_get(mm, k)) / 0.02;
            assert_true(d[k] < 0);
        }
        printf("# %s 80 kt: L_p %.3g, M_q %.3g, N_r %.3g N m s\n", names[n], d[0], d[1], d[2]);
    }
}

/* Largest position (m) and attitude (rad) departure of the reference point from the steady
 * motion over the trajectory. */
static void departure(const jt_heli_motion *m, const jt_trim *t, const jt_trim_query *q,
                      double *dpos, double *datt)
{
    jt_quat q0 = jt_quat_from_euler321(t->psi, t->x.theta, t->x.phi);
    *dpos = *datt = 0;
    for (int i = 0; i < m->traj.n; i++) {
        double ti = m->traj.samples[i].t;
        jt_traj_pose p = jt_heli_motion_pose(m, ti);
        jt_vec3 steady = {q->V * ti, 0, q->R * ti};
        *dpos = fmax(*dpos, jt_vec3_dist(p.pos_ned, steady));
        jt_quat e = jt_quat_mul(jt_quat_conj(q0), p.q_ned_from_body);
        *datt = fmax(*datt, 2 * atan2(sqrt(e.x * e.x + e.y * e.y + e.z * e.z), fabs(e.w)));
    }
}

static jt_heli_motion fly(const jt_heli *h, const jt_trim *t, const jt_trim_query *q, int released,
                          double duration)
{
    jt_traj_opts o = jt_traj_opts_default();
    o.duration = duration;
    jt_heli_motion m;
    jt_error err = {0};
    if (jt_heli_fly(h, t, q, released, NULL, &o, &m, &err) != JT_OK) {
        fail_msg("%s", err.message);
    }
    return m;
}

/* Nothing released: the helicopter starts in equilibrium (to the trim's tolerance) and holds
 * its path for 2 s with frozen controls; it is unstable, so it departs slowly. */
static void test_zero_release_holds_path(void **state)
{
    (void)state;
    const char *names[2] = {"puma", "bo105"};
    const jt_trim_query qs[3] = {
        {.V = 80 * kt}, {.V = 0}, {.V = 60 * kt, .S = 5 * JT_DEG, .dt = 10, .altitude = 500}};
    for (int n = 0; n < 2; n++) {
        jt_heli h = jt_test_load_heli(names[n]);
        for (int k = 0; k < 3; k++) {
            double tol[2] = {1e-6, 1e-10}, dpos[2], datt[2];
            for (int j = 0; j < 2; j++) {
                jt_trim t = trim_at(&h, &qs[k], tol[j]);
                jt_heli_motion m = fly(&h, &t, &qs[k], -1, 2.0);
                departure(&m, &t, &qs[k], &dpos[j], &datt[j]);
                jt_heli_motion_free(&m);
            }
            printf("# %s V %.0f kt S %.0f deg, 2 s, nothing released: %.2e m, %.2e rad (trim "
                   "to 1e-6 W); %.2e m, %.2e rad (1e-10 W)\n",
                   names[n], qs[k].V / kt, qs[k].S / JT_DEG, dpos[0], datt[0], dpos[1], datt[1]);
            assert_true(dpos[0] < 1e-3 && datt[0] < 1e-4);
            assert_true(dpos[1] < 1e-6 && datt[1] < 1e-7);
        }
    }
}

/* In a descent the path is not steady: the air thickens as the helicopter sinks (the density
 * is taken at its altitude), about 1e-4 per metre at sea level, so the thrust grows and the
 * helicopter departs by ~g 1e-4 R t^3 / 6 (a few mm in 2 s at 500 ft/min). */
static void test_descent_sees_denser_air(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("puma");
    jt_trim_query q = {.V = 60 * kt, .R = 500 * fpm, .S = 0, .dt = 0, .altitude = 0};
    jt_trim t = trim_at(&h, &q, 1e-10);
    jt_heli_motion m = fly(&h, &t, &q, -1, 2.0);
    double dpos, datt;
    departure(&m, &t, &q, &dpos, &datt);
    jt_traj_pose p = jt_heli_motion_pose(&m, 2.0);
    double dz = p.pos_ned.z - q.R * 2.0;
    printf("# puma 60 kt 500 ft/min, 2 s: %.2e m (dz %.2e m), %.2e rad; estimate %.2e m\n", dpos,
           dz, datt, h.gravity * 9.6e-5 * q.R * 8 / 6);
    assert_true(dz < 0 && dpos < 5e-3 && dpos > 1e-4); /* pushed up, by mm */
    jt_heli_motion_free(&m);
}

/* Entry by entry, to tol. */
static void assert_tensor(jt_mat3 got, jt_mat3 want, double tol)
{
    for (int i = 0; i < 9; i++) {
        assert_close(got.m[i / 3][i % 3], want.m[i / 3][i % 3], tol);
    }
}

/* sum over bodies of (own inertia about the reference point): the tensor of the whole about the
 * reference point, by brute force over the bodies' parallel-axis terms */
static jt_mat3 about_ref(jt_mat3 own, double m, jt_vec3 d)
{
    double v[3] = {d.x, d.y, d.z}, dd = jt_vec3_dot(d, d);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            own.m[i][j] += m * ((i == j ? dd : 0) - v[i] * v[j]);
        }
    }
    return own;
}

static jt_mat3 add3(jt_mat3 a, jt_mat3 b)
{
    for (int i = 0; i < 9; i++) {
        a.m[i / 3][i % 3] += b.m[i / 3][i % 3];
    }
    return a;
}

/* The loaded helicopter's mass properties against the closed forms: M = m + sum m_i, c.g.
 * sum m_i r_i / M, and the tensor about the reference point is the sum of each body's own plus
 * its parallel-axis term. Releasing a store leaves the rest; releasing the only store leaves the
 * data set exactly. */
static void test_mass_props(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("puma");
    const jt_mat3 i0 = {{{h.ixx, 0, -h.ixz}, {0, h.iyy, 0}, {-h.ixz, 0, h.izz}}};
    jt_heli_store a = {300, {0.5, 1.6, 1.2}, {{{10, -1, 0}, {-1, 160, 0}, {0, 0, 160}}}};
    jt_heli_store b = {120, {-0.4, -1.5, 1.0}, {{{0}}}};
    jt_error err = {0};
    jt_mass_props mp;
    assert_int_equal(jt_heli_add_store(&h, &a, &err), JT_OK);
    assert_int_equal(jt_heli_mass_props(&h, 0, &mp, &err), JT_OK);
    assert_true(mp.mass == h.mass);
    assert_true(mp.cg_body.x == 0 && mp.cg_body.y == 0 && mp.cg_body.z == 0);
    assert_tensor(mp.inertia_body, i0, 1e-9);

    assert_int_equal(jt_heli_add_store(&h, &b, &err), JT_OK);
    const double m = h.mass + 420;
    assert_int_equal(jt_heli_mass_props(&h, -1, &mp, &err), JT_OK);
    assert_close(mp.mass, m, 1e-12);
    jt_vec3 cg = jt_vec3_scale(
        jt_vec3_add(jt_vec3_scale(a.cg_heli, 300), jt_vec3_scale(b.cg_heli, 120)), 1 / m);
    assert_close(jt_vec3_dist(mp.cg_body, cg), 0, 1e-15);
    jt_mat3 whole = add3(add3(i0, about_ref(a.inertia_heli, 300, a.cg_heli)),
                         about_ref(b.inertia_heli, 120, b.cg_heli));
    assert_tensor(about_ref(mp.inertia_body, m, mp.cg_body), whole, 1e-9);

    /* a released, b stays: the data set plus b */
    assert_int_equal(jt_heli_mass_props(&h, 0, &mp, &err), JT_OK);
    assert_close(mp.mass, h.mass + 120, 1e-12);
    assert_close(jt_vec3_dist(mp.cg_body, jt_vec3_scale(b.cg_heli, 120 / (h.mass + 120))), 0,
                 1e-15);
    assert_tensor(about_ref(mp.inertia_body, mp.mass, mp.cg_body),
                  add3(i0, about_ref(b.inertia_heli, 120, b.cg_heli)), 1e-9);
}

/* A 300 kg store on the right (0.5, 1.6, 1.2) m leaves a Puma at 80 kt: it heaves up and rolls
 * left (and pitches up: the store was ahead of the c.g.). */
static void test_release_heaves_and_rolls(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("puma");
    jt_heli_store rel = {.mass = 300, .cg_heli = {0.5, 1.6, 1.2}};
    assert_int_equal(jt_heli_add_store(&h, &rel, NULL), JT_OK);
    jt_trim_query q = {.V = 80 * kt, .R = 0, .S = 0, .dt = 0, .altitude = 0};
    jt_trim t = trim_at(&h, &q, 1e-6);
    jt_heli_motion m = fly(&h, &t, &q, 0, 2.0);
    double mr = h.mass, g = h.gravity; /* the data set's, once the store has gone */

    const jt_traj_sample *s0 = &m.traj.samples[0];
    double az = -rel.mass * g / mr;
    assert_close(s0->acc_ned.z / az, 1, 1e-4);
    assert_close(s0->acc_ned.x, 0, 1e-5 * fabs(az));

    /* I' w' = M about the c.g. left (the reference point) = r_s x (-m_s g): the trimmed loads
       balanced the store's weight there */
    assert_true(m.mass.cg_body.x == 0 && m.mass.cg_body.y == 0 && m.mass.cg_body.z == 0);
    jt_mat3 heli_from_ned =
        jt_mat3_transpose(jt_quat_to_mat3(jt_quat_from_euler321(t.psi, t.x.theta, t.x.phi)));
    jt_vec3 f = jt_mat3_apply(heli_from_ned, jt_vec3_make(0, 0, -rel.mass * g));
    jt_vec3 mom = jt_vec3_cross(rel.cg_heli, f);
    jt_vec3 iw = jt_mat3_apply(m.mass.inertia_body, s0->omega_dot_body);
    assert_close(iw.x, mom.x, 1e-4 * jt_vec3_norm(mom));
    assert_close(iw.y, mom.y, 1e-4 * jt_vec3_norm(mom));
    assert_close(iw.z, mom.z, 1e-4 * jt_vec3_norm(mom));
    assert_true(s0->omega_dot_body.x < 0 && s0->omega_dot_body.y > 0);

    printf("# Puma 80 kt, 300 kg released at (0.5, 1.6, 1.2) m: a_z %.4f m/s2 (m_s g / m' = "
           "%.4f), p' %.4f q' %.4f r' %.4f rad/s2\n",
           s0->acc_ned.z, -az, s0->omega_dot_body.x, s0->omega_dot_body.y, s0->omega_dot_body.z);
    const double times[4] = {0.1, 0.5, 1.0, 2.0};
    for (int k = 0; k < 4; k++) {
        jt_traj_pose p = jt_heli_motion_pose(&m, times[k]);
        double psi, theta, phi;
        jt_quat_to_euler321(p.q_ned_from_body, &psi, &theta, &phi);
        double dz = p.pos_ned.z - q.R * times[k];
        printf("#   t %.1f s: dz %.4f m, dphi %.3f deg, dtheta %.3f deg, dpsi %.3f deg\n", times[k],
               dz, (phi - t.x.phi) / JT_DEG, (theta - t.x.theta) / JT_DEG, (psi - t.psi) / JT_DEG);
        if (times[k] <= 1.0) {
            assert_true(dz < 0);            /* up */
            assert_true(phi < t.x.phi);     /* left */
            assert_true(theta > t.x.theta); /* nose up */
        }
    }
    /* the reference point starts at the origin with the steady velocity */
    jt_traj_pose p0 = jt_heli_motion_pose(&m, 0);
    assert_close(jt_vec3_norm(p0.pos_ned), 0, 1e-12);
    assert_close(jt_vec3_dist(p0.vel_ned, jt_vec3_make(q.V, 0, q.R)), 0, 1e-12);
    jt_heli_motion_free(&m);
}

/* A push of force f at point r (helicopter axes) for t < duration. */
typedef struct pulse {
    jt_vec3 f, r;
    double duration;
} pulse;

static void pulse_push(void *ctx, double t, jt_vec3 pos_ned, jt_quat q, jt_vec3 *force,
                       jt_vec3 *moment)
{
    (void)pos_ned;
    (void)q;
    const pulse *p = ctx;
    if (t < p->duration) {
        *force = jt_vec3_add(*force, p->f);
        *moment = jt_vec3_add(*moment, jt_vec3_cross(p->r, p->f));
    }
}

/* Impulse-momentum: an ejector-like pulse J = F tau at a rack r of the trimmed Puma (nothing
 * released, so it starts in equilibrium) changes its momentum by J and its angular momentum
 * about the c.g. by r x J: dv = J / m, I dw = r x J. Over a pulse of 5 ms the rotor's damping
 * (L_p = -1.3e4 N m s against I_xx ~ 1e4 kg m2, a time constant of ~0.7 s) takes about 1 %. */
static void test_pulse_impulse_momentum(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("puma");
    jt_trim_query q = {.V = 80 * kt, .R = 0, .S = 0, .dt = 0, .altitude = 0};
    jt_trim t = trim_at(&h, &q, 1e-10);
    const double tau = 0.005, dt = 0.01;
    pulse p = {{0, 0, -2e5}, {0.5, 1.6, 1.0}, tau}; /* 1000 N s up at the right pylon */
    jt_heli_push push = {pulse_push, &p};
    jt_traj_opts o = jt_traj_opts_default();
    o.duration = 0.1;
    o.sample_dt = dt;
    o.max_step = tau; /* lands on the pulse's end */
    jt_heli_motion m;
    jt_error err = {0};
    assert_int_equal(jt_heli_fly(&h, &t, &q, -1, &push, &o, &m, &err), JT_OK);
    const jt_traj_sample *a = &m.traj.samples[0], *b = &m.traj.samples[1];
    jt_vec3 j = jt_vec3_scale(p.f, tau);
    jt_mat3 ned_from_heli = jt_quat_to_mat3(a->q_ned_from_body);
    jt_vec3 dv =
        jt_mat3_apply(jt_mat3_transpose(ned_from_heli), jt_vec3_sub(b->vel_ned, a->vel_ned));
    jt_vec3 want_dv = jt_vec3_scale(j, 1 / h.mass);
    jt_vec3 dh = jt_mat3_apply(m.mass.inertia_body, jt_vec3_sub(b->omega_body, a->omega_body));
    jt_vec3 want_dh = jt_vec3_cross(p.r, j);
    printf("# a 1000 N s pulse at (0.5, 1.6, 1.0) m, 80 kt: dw %.5f m/s (J/m %.5f), I dp %.2f "
           "I dq %.2f I dr %.2f N m s (r x J: %.2f %.2f %.2f) after %g s\n",
           dv.z, want_dv.z, dh.x, dh.y, dh.z, want_dh.x, want_dh.y, want_dh.z, b->t);
    assert_close(dv.z, want_dv.z, 0.02 * fabs(want_dv.z));
    assert_close(dh.x, want_dh.x, 0.02 * fabs(want_dh.x));
    assert_close(dh.y, want_dh.y, 0.03 * fabs(want_dh.y));
    assert_true(dh.x < 0); /* pushed up on the right: rolls left */
    jt_heli_motion_free(&m);
}

static void expect_bad_fly(const jt_heli *h, const jt_trim *t, const jt_trim_query *q, int released,
                           const char *field)
{
    jt_heli_motion m;
    jt_error err = {0};
    assert_int_equal(jt_heli_fly(h, t, q, released, NULL, NULL, &m, &err), JT_ERR_INPUT);
    assert_string_equal(err.field, field);
    assert_int_equal(m.traj.n, 0);
    printf("# %s\n", err.message);
}

static void expect_bad_store(jt_heli *h, jt_heli_store s, const char *field)
{
    int n = h->n_stores;
    jt_error err = {0};
    assert_int_equal(jt_heli_add_store(h, &s, &err), JT_ERR_INPUT);
    assert_string_equal(err.field, field);
    assert_int_equal(h->n_stores, n);
    printf("# %s\n", err.message);
}

static void test_bad_input(void **state)
{
    (void)state;
    jt_heli h = jt_test_load_heli("puma");
    jt_trim_query q = {.V = 80 * kt, .R = 0, .S = 0, .dt = 0, .altitude = 0};
    jt_trim t = trim_at(&h, &q, 1e-6);
    expect_bad_store(&h, (jt_heli_store){.mass = 0}, "mass");
    expect_bad_store(&h, (jt_heli_store){.mass = -1}, "mass");
    expect_bad_store(&h, (jt_heli_store){.mass = NAN}, "mass");
    expect_bad_store(&h, (jt_heli_store){.mass = 300, .cg_heli = {0, NAN, 0}}, "position");
    expect_bad_store(&h, (jt_heli_store){.mass = 300, .inertia_heli = {{{INFINITY}}}}, "inertia");
    for (int i = 0; i < JT_HELI_MAX_STORES; i++) {
        assert_int_equal(jt_heli_add_store(&h, &(jt_heli_store){.mass = 1}, NULL), JT_OK);
    }
    expect_bad_store(&h, (jt_heli_store){.mass = 1}, "stores");
    h.n_stores = 0;
    expect_bad_fly(&h, &t, &q, 0, "release"); /* no store to release */
    expect_bad_fly(&h, &t, &q, -2, "release");
    jt_trim_query other = q;
    other.V = 60 * kt;
    expect_bad_fly(&h, &t, &other, -1, "trim");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_loads_balance_at_trim),
        cmocka_unit_test(test_hover_flapping_rates),
        cmocka_unit_test(test_rate_damping),
        cmocka_unit_test(test_zero_release_holds_path),
        cmocka_unit_test(test_descent_sees_denser_air),
        cmocka_unit_test(test_mass_props),
        cmocka_unit_test(test_release_heaves_and_rolls),
        cmocka_unit_test(test_pulse_impulse_momentum),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
