/* The blade-element rotor (src/helicopter/rotor.c) against a brute-force integration of its own
 * equations, written here from their definitions (docs/helicopter.md, Padfield §3.2.1) without
 * the rotor's shortcuts: rotor.c solves the flapping and the inflow from the affine form of the
 * flap residual and the thrust in (beta, lambda0, lambda0 k1c), one sweep of 16 x 4 sections;
 * this test integrates the section loads on 720 azimuths and 400 Simpson intervals of the radius
 * at the flapping and the inflow rotor_eval_rates returned.
 *
 * Oracles: (1) the quasi-steady flap equation
 *   beta'' + lambda_beta^2 beta + 2 (w x t).n - (gamma / 2) int r (u_t^2 theta + u_t u_p) dr = 0
 * holds for every first harmonic (mean, cos, sin) to 1e-9; (2) the thrust coefficient is
 * a0 (s / 2) times the disc mean of int (u_t^2 theta + u_t u_p) dr, to 1e-9 of itself; (3) the
 * inflow lambda0 is the inflow relation's value at that thrust (inflow_at_thrust: momentum
 * theory, or the empirical curve in the vortex-ring box), to 1e-10. Main rotors of both data sets
 * in hover, forward flight, sideslip, descent and with body rates p, q, r; the Puma's with the
 * Pitt-Peters gradient switched on as well. */
#include "jt_test.h"

#include "helicopter/heli_impl.h"
#include "jettison/helicopter.h"

#include <math.h>

enum { BRUTE_PSI = 720, BRUTE_R = 400 };

typedef struct brute_state {
    const jt_rotor *r;
    jt_vec3 mu, w, wind; /* hub velocity / (Omega R), body rates / Omega, unit in-plane mu */
    double th0, th1s, th1c, lambda0, k1c;
    const double *beta;
} brute_state;

/* u_t^2 theta + u_t u_p at (psi, r), and the blade's flap direction terms for the residual. */
static double integrand(const brute_state *b, double psi, double r)
{
    int d = b->r->direction;
    double c = cos(psi), s = sin(psi);
    jt_vec3 rd = {-c, d * s, 0}, t = {s, d * c, 0};
    double beta = b->beta[0] + b->beta[1] * c + b->beta[2] * s;
    double dbeta = -b->beta[1] * s + b->beta[2] * c;
    jt_vec3 vr = jt_vec3_scale(jt_vec3_cross(b->w, rd), r);
    double ut = r + jt_vec3_dot(b->mu, t) + jt_vec3_dot(vr, t);
    double lambda = b->lambda0 * (1 - b->k1c * r * jt_vec3_dot(rd, b->wind));
    double up = b->mu.z - lambda - r * dbeta + beta * jt_vec3_dot(b->mu, rd) + vr.z;
    double theta = b->th0 + b->r->twist * r + b->th1s * s + b->th1c * c;
    return ut * ut * theta + ut * up;
}

/* Simpson over r in [0, 1] of r^power times the integrand. */
static double radial(const brute_state *b, double psi, int power)
{
    double h = 1.0 / BRUTE_R, sum = 0;
    for (int i = 0; i <= BRUTE_R; i++) {
        double r = i * h, wgt = (i == 0 || i == BRUTE_R) ? 1 : (i % 2 ? 4 : 2);
        sum += wgt * (power ? r : 1) * integrand(b, psi, r);
    }
    return sum * h / 3;
}

static void brute(const brute_state *b, double rho, double e[3], double *ct)
{
    const jt_rotor *r = b->r;
    double lb2 = 1 + r->hub_stiffness / (r->flap_inertia * r->omega * r->omega);
    double gamma = rho * r->lift_slope * r->chord * pow(r->radius, 4) / r->flap_inertia;
    double lift = 0;
    e[0] = e[1] = e[2] = 0;
    for (int k = 0; k < BRUTE_PSI; k++) {
        double psi = 2 * JT_PI * k / BRUTE_PSI, c = cos(psi), s = sin(psi);
        int d = r->direction;
        jt_vec3 rd = {-c, d * s, 0}, t = {s, d * c, 0};
        double beta = b->beta[0] + b->beta[1] * c + b->beta[2] * s;
        double ddbeta = -b->beta[1] * c - b->beta[2] * s;
        jt_vec3 n = jt_vec3_sub((jt_vec3){0, 0, -1}, jt_vec3_scale(rd, beta));
        double res = ddbeta + lb2 * beta + 2 * jt_vec3_dot(jt_vec3_cross(b->w, t), n) -
                     0.5 * gamma * radial(b, psi, 1);
        e[0] += res / BRUTE_PSI;
        e[1] += 2 * res * c / BRUTE_PSI;
        e[2] += 2 * res * s / BRUTE_PSI;
        lift += radial(b, psi, 0) / BRUTE_PSI;
    }
    *ct = r->lift_slope * lift * (r->blades * r->chord / (JT_PI * r->radius)) / 2;
}

static void check_rotor(const jt_rotor *r, jt_vec3 v_shaft, jt_vec3 omega_shaft, const double th[3])
{
    const double rho = 1.225;
    rotor_out o;
    rotor_eval_rates(r, rho, v_shaft, omega_shaft, th[0], th[1], th[2], true, &o);
    double vtip = r->omega * r->radius;
    brute_state b = {.r = r,
                     .mu = jt_vec3_scale(v_shaft, 1 / vtip),
                     .w = jt_vec3_scale(omega_shaft, 1 / r->omega),
                     .th0 = th[0],
                     .th1s = th[1],
                     .th1c = th[2],
                     .lambda0 = o.lambda0,
                     .beta = o.beta};
    double mu = hypot(b.mu.x, b.mu.y);
    if (mu > 0) {
        b.wind = jt_vec3_make(b.mu.x / mu, b.mu.y / mu, 0);
    }
    if (r->inflow_gradient) {
        double chi = fmin(atan2(mu, o.lambda0 - b.mu.z), JT_PI / 2);
        b.k1c = (15 * JT_PI / 32) * tan(chi / 2);
    }
    double e[3], ct;
    brute(&b, rho, e, &ct);
    for (int i = 0; i < 3; i++) {
        assert_close(e[i], 0, 1e-9);
    }
    assert_close(o.ct, ct, 1e-9 * fabs(ct));
    assert_close(o.lambda0, inflow_at_thrust(ct, mu, b.mu.z, NULL), 1e-10);
}

static void sweep(jt_rotor r)
{
    const double kt = 1852.0 / 3600;
    /* hub velocity (shaft axes), body rates (shaft axes), collective and cyclic */
    const struct {
        jt_vec3 v, w;
        double th[3];
    } cases[] = {
        {{0, 0, 0}, {0, 0, 0}, {0.15, 0, 0}},
        {{80 * kt, 0, 2}, {0, 0, 0}, {0.16, -0.05, 0.02}},
        {{140 * kt, 0, 6}, {0, 0, 0}, {0.2, -0.1, 0.03}},
        {{50 * kt, 12, -3}, {0, 0, 0}, {0.14, -0.03, 0.01}},
        {{60 * kt, 0, -8}, {0.3, -0.2, 0.1}, {0.12, -0.04, 0.02}},
        {{0, 0, -4}, {0, 0.25, -0.3}, {0.13, 0.01, -0.02}},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        check_rotor(&r, cases[i].v, cases[i].w, cases[i].th);
    }
}

static void test_main_rotors(void **state)
{
    (void)state;
    const char *names[] = {"puma", "bo105"};
    for (int k = 0; k < 2; k++) {
        jt_heli h = jt_test_load_heli(names[k]);
        sweep(h.main);
        h.main.inflow_gradient = !h.main.inflow_gradient;
        sweep(h.main);
        h.main.direction = -h.main.direction; /* a clockwise rotor */
        sweep(h.main);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_main_rotors)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
