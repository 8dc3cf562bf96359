/* Rotor model of Padfield's Level 1 (Helicopter Flight Dynamics, 2nd ed., §3.2.1): rigid blades
 * with a centre spring (flap frequency lambda_beta^2 = 1 + K_beta / (I_beta Omega^2)), linear
 * lift a0 alpha with small angles, linear twist, profile drag delta0 + delta2 CT^2, uniform
 * inflow from Glauert's momentum relation (with an empirical curve where it has no physical
 * root, inflow.c) and quasi-steady first-harmonic flapping.
 *
 * Padfield integrates the blade loads in closed form in hub-wind axes. Here the same section
 * loads are integrated numerically in shaft axes: Gauss-Legendre over the radius and a uniform
 * rule over the azimuth. The integrands are polynomials in r (degree <= 5) and trigonometric
 * polynomials in psi (order <= 5), so 4 radial and 16 azimuthal points are exact: the numbers
 * are Padfield's expressions without their truncated higher-order terms, sideslip needs no
 * hub-wind rotation, and a clockwise rotor is the same code with the blade's direction mirrored.
 * The flap residual and the thrust are affine in the flapping, lambda0 and lambda0 k1c, so one
 * sweep of the sections gives their coefficients; the flapping is then one 3x3 solve and the
 * thrust a straight line in lambda0, which leaves a scalar inflow equation for lambda0; a second
 * sweep gives the loads (with profile drag, quadratic in u_p) at the solution. Two sweeps per
 * evaluation instead of one per trial flapping and inflow: the 6DoF helicopter's cost (tests:
 * test_rotor_sections checks the result against a brute-force integration). */
#include "helicopter/heli_impl.h"

#include <math.h>

enum { NPSI = 16, NR = 4 };

/* Gauss-Legendre nodes and weights on [0, 1] */
static const double gl_r[NR] = {0.069431844202973713, 0.33000947820757187, 0.66999052179242813,
                                0.93056815579702629};
static const double gl_w[NR] = {0.17392742256872693, 0.32607257743127307, 0.32607257743127307,
                                0.17392742256872693};

/* The azimuth rule's points, psi_k = 2 pi k / 16, from cos 22.5, 45 and 67.5 deg: symmetric,
 * with exact zeros and ones */
static const double cos_psi[NPSI] = {
    1,  0.92387953251128674,  0.70710678118654752,  0.38268343236508977,
    0,  -0.38268343236508977, -0.70710678118654752, -0.92387953251128674,
    -1, -0.92387953251128674, -0.70710678118654752, -0.38268343236508977,
    0,  0.38268343236508977,  0.70710678118654752,  0.92387953251128674};
static const double sin_psi[NPSI] = {
    0,  0.38268343236508977,  0.70710678118654752,  0.92387953251128674,
    1,  0.92387953251128674,  0.70710678118654752,  0.38268343236508977,
    0,  -0.38268343236508977, -0.70710678118654752, -0.92387953251128674,
    -1, -0.92387953251128674, -0.70710678118654752, -0.38268343236508977};

typedef struct rotor_in {
    const jt_rotor *r;
    jt_vec3 mu;     /* hub velocity / (Omega R), shaft axes */
    double lambda0; /* induced inflow ratio, down the shaft */
    double k1c;     /* Pitt-Peters: lambda1c / lambda0 (0: uniform) */
    jt_vec3 wind;   /* unit in-plane hub velocity (0 in hover) */
    jt_vec3 rate;   /* body rates / Omega, shaft axes (0 in the trim) */
    double th0, th1s, th1c;
    double beta[3];    /* beta0, beta1c, beta1s */
    double hub_height; /* m above the ground; <= 0: out of ground effect */
    double lb2, gamma; /* flap frequency squared, Lock number */
} rotor_in;

/* Blade direction and direction of motion at azimuth psi (cos c, sin s; from the tail, along the
 * rotation): d = +1 anticlockwise seen from above, -1 clockwise. */
static jt_vec3 blade_dir(double c, double s, int d)
{
    return jt_vec3_make(-c, d * s, 0);
}
static jt_vec3 blade_motion(double c, double s, int d)
{
    return jt_vec3_make(s, d * c, 0);
}

/* Section velocities (per Omega R) at azimuth point k: u_t against the blade's motion, u_p up
 * through it. */
static void section(const rotor_in *in, int k, double r, double *u_t, double *u_p, double *theta,
                    double *beta)
{
    int d = in->r->direction;
    double c = cos_psi[k], s = sin_psi[k];
    double b = in->beta[0] + in->beta[1] * c + in->beta[2] * s;
    double db = -in->beta[1] * s + in->beta[2] * c; /* d beta / d psi */
    jt_vec3 rd = blade_dir(c, s, d), t = blade_motion(c, s, d);
    /* the section's own velocity from the body rates, r (omega x r_blade): along the motion (yaw
     * rate) and down the shaft (Padfield's r (p sin psi + q cos psi) for d = +1) */
    jt_vec3 vr = jt_vec3_scale(jt_vec3_cross(in->rate, rd), r);
    *u_t = r + jt_vec3_dot(in->mu, t) + jt_vec3_dot(vr, t);
    /* the hub's axial velocity (down) and the induced flow; the flapping velocity; the radial
     * flow seen by a coned blade (Padfield's mu_z - lambda0 - r beta' - mu beta cos psi for mu_y =
     * 0) */
    *u_p = in->mu.z - in->lambda0 - r * db + b * jt_vec3_dot(in->mu, rd) + vr.z;
    /* inflow growing towards the back of the disc: lambda0 (1 + k1c r cos psi_wind) */
    *u_p += in->lambda0 * in->k1c * r * jt_vec3_dot(rd, in->wind);
    *theta = in->th0 + in->r->twist * r + in->th1s * s + in->th1c * c;
    *beta = b;
}

/* Solves a 3x3 system by Cramer's rule; the flap matrix is well conditioned (diagonally
 * dominated by lambda_beta^2 - 1 and gamma/8). */
static void solve3(double a[3][3], const double b[3], double x[3])
{
    double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                 a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                 a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    for (int i = 0; i < 3; i++) {
        double m[3][3];
        for (int r = 0; r < 3; r++) {
            for (int c = 0; c < 3; c++) {
                m[r][c] = c == i ? b[r] : a[r][c];
            }
        }
        x[i] = (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])) /
               det;
    }
}

/* The flap equation's residual, harmonics (mean, 2 mean cos, 2 mean sin) of
 * beta'' + lambda_beta^2 beta + 2 (w x t).n - (gamma / 2) int r (u_t^2 theta + u_t u_p) dr,
 * w the body rates / Omega, t the blade's motion, n = -z - beta r_blade its flap direction (the
 * Coriolis term of a blade in a rotating hub, 2 (d p cos psi - q sin psi) on the right for a
 * rigid hub, Padfield §3.2.1; the rates' derivatives left out: quasi-steady), and the thrust
 * coefficient (the lift along -z: the blade's motion has no z) are affine in (beta, lambda0,
 * lambda0 k1c), as u_p is (section()) and u_t depends on none of them:
 * e = e00 + A beta + lambda0 (ga + k1c gb), ct = t00 + tb.beta + lambda0 (ta + k1c tk).
 * One sweep of the sections gives every coefficient; the inflow's fixed point and the flapping
 * are then 3x3 algebra. */
typedef struct rotor_affine {
    double a[3][3], e00[3], ga[3], gb[3];
    double t00, tb[3], ta, tk;
} rotor_affine;

/* One section's integrand u_t^2 theta + u_t u_p as coefficients: [0] constant, [1..3] per
 * beta0, beta1c, beta1s, [4] per lambda0, [5] per lambda0 k1c. */
static void section_affine(const rotor_in *in, int k, double r, double out[6])
{
    int d = in->r->direction;
    double c = cos_psi[k], s = sin_psi[k];
    jt_vec3 rd = blade_dir(c, s, d), t = blade_motion(c, s, d);
    jt_vec3 vr = jt_vec3_scale(jt_vec3_cross(in->rate, rd), r);
    double ut = r + jt_vec3_dot(in->mu, t) + jt_vec3_dot(vr, t);
    double th = in->th0 + in->r->twist * r + in->th1s * s + in->th1c * c;
    double murd = jt_vec3_dot(in->mu, rd);
    out[0] = ut * ut * th + ut * (in->mu.z + vr.z);
    out[1] = ut * murd;
    out[2] = ut * (r * s + c * murd);
    out[3] = ut * (-r * c + s * murd);
    out[4] = -ut;
    out[5] = ut * r * jt_vec3_dot(rd, in->wind);
}

/* Adds azimuth point k's flap residual and lift (coefficients as section_affine's) to m. */
static void affine_add_azimuth(const rotor_in *in, int k, rotor_affine *m)
{
    int d = in->r->direction;
    double c = cos_psi[k], s = sin_psi[k];
    double aero[6] = {0}, lift[6] = {0};
    for (int j = 0; j < NR; j++) {
        double f[6];
        section_affine(in, k, gl_r[j], f);
        for (int i = 0; i < 6; i++) {
            aero[i] += gl_w[j] * gl_r[j] * f[i];
            lift[i] += gl_w[j] * f[i];
        }
    }
    jt_vec3 w_t = jt_vec3_cross(in->rate, blade_motion(c, s, d));
    double gyro_b = -2 * jt_vec3_dot(w_t, blade_dir(c, s, d)); /* per unit beta(psi) */
    const double bc[3] = {1, c, s};    /* beta(psi) per beta0, beta1c, beta1s */
    const double ddb[3] = {0, -c, -s}; /* beta''(psi) likewise */
    const double h[3] = {1.0 / NPSI, 2 * c / NPSI, 2 * s / NPSI};
    double res[6];
    res[0] = -2 * w_t.z - 0.5 * in->gamma * aero[0];
    for (int i = 0; i < 3; i++) {
        res[1 + i] = ddb[i] + (in->lb2 + gyro_b) * bc[i] - 0.5 * in->gamma * aero[1 + i];
    }
    res[4] = -0.5 * in->gamma * aero[4];
    res[5] = -0.5 * in->gamma * aero[5];
    for (int e = 0; e < 3; e++) {
        m->e00[e] += h[e] * res[0];
        for (int i = 0; i < 3; i++) {
            m->a[e][i] += h[e] * res[1 + i];
        }
        m->ga[e] += h[e] * res[4];
        m->gb[e] += h[e] * res[5];
    }
    m->t00 += lift[0];
    for (int i = 0; i < 3; i++) {
        m->tb[i] += lift[1 + i];
    }
    m->ta += lift[4];
    m->tk += lift[5];
}

static void affine_build(const rotor_in *in, rotor_affine *m)
{
    *m = (rotor_affine){0};
    for (int k = 0; k < NPSI; k++) {
        affine_add_azimuth(in, k, m);
    }
    /* the lift sums to ct: a0 / NPSI, and (rho/2) c (OR)^2 R Nb / (rho pi R^2 (OR)^2) = s / 2
       with s = Nb c / (pi R) */
    const jt_rotor *r = in->r;
    double k = r->lift_slope / NPSI * (r->blades * r->chord / (JT_PI * r->radius)) / 2;
    m->t00 *= k;
    m->ta *= k;
    m->tk *= k;
    for (int i = 0; i < 3; i++) {
        m->tb[i] *= k;
    }
}

/* Quasi-steady flapping (when flapping is on; else none) and the thrust at lambda0, k1c. */
static double affine_ct(const rotor_affine *m, bool flapping, double lambda0, double k1c,
                        double beta[3])
{
    beta[0] = beta[1] = beta[2] = 0;
    if (flapping) {
        double a[3][3], rhs[3];
        for (int i = 0; i < 3; i++) {
            rhs[i] = -(m->e00[i] + lambda0 * (m->ga[i] + k1c * m->gb[i]));
            for (int k = 0; k < 3; k++) {
                a[i][k] = m->a[i][k];
            }
        }
        solve3(a, rhs, beta);
    }
    return m->t00 + m->tb[0] * beta[0] + m->tb[1] * beta[1] + m->tb[2] * beta[2] +
           lambda0 * (m->ta + k1c * m->tk);
}

/* Integrated loads per (rho/2) c (Omega R)^2 R Nb: force in shaft axes; the mean of r times the
 * in-plane force along the blade's motion (torque); the spring moment's mean direction. */
static void loads(const rotor_in *in, double delta, jt_vec3 *f, double *rft, jt_vec3 *spring)
{
    int d = in->r->direction;
    double a0 = in->r->lift_slope;
    *f = jt_vec3_make(0, 0, 0);
    *spring = jt_vec3_make(0, 0, 0);
    *rft = 0;
    for (int k = 0; k < NPSI; k++) {
        double c = cos_psi[k], s = sin_psi[k];
        jt_vec3 rd = blade_dir(c, s, d), t = blade_motion(c, s, d);
        double b = 0;
        for (int j = 0; j < NR; j++) {
            double ut, up, th, w = gl_w[j] / NPSI;
            section(in, k, gl_r[j], &ut, &up, &th, &b);
            double lift = a0 * (ut * ut * th + ut * up);
            double inplane = a0 * (ut * th * up + up * up) - delta * ut * ut;
            /* the lift acts along the flapped blade's normal -z - beta r (small angles) */
            jt_vec3 n = jt_vec3_sub(jt_vec3_make(0, 0, -1), jt_vec3_scale(rd, b));
            *f = jt_vec3_add(
                *f,
                jt_vec3_scale(jt_vec3_add(jt_vec3_scale(n, lift), jt_vec3_scale(t, inplane)), w));
            *rft += w * gl_r[j] * inplane;
        }
        /* the spring pulls the hub about z x r_blade by K_beta beta */
        *spring =
            jt_vec3_add(*spring, jt_vec3_scale(jt_vec3_cross(jt_vec3_make(0, 0, 1), rd), b / NPSI));
    }
}

/* lambda0 for the current controls with the induced flow k times the free rotor's (ground
 * effect), k1c and beta at it into *k1c, beta, and the thrust there. Uniform inflow: one solve
 * of the inflow relation (inflow.c: Glauert's momentum theory, or the empirical curve in the
 * vortex-ring state) for the thrust line ct = c0 + c1 lambda0. With the Pitt-Peters gradient
 * lambda1c = lambda0 (15 pi / 32) tan(chi / 2) (README, Padfield §3.2.1 form), chi depends on
 * lambda0, so the gradient is iterated to a fixed point (a few passes: it changes lambda0 only
 * through the flapping). */
static double solve_inflow_oge(const rotor_in *in, const rotor_affine *m, bool flapping, double mu2,
                               double k, double *k1c, double beta[3], double *ct)
{
    double lam = 0;
    *k1c = 0;
    for (int pass = 0; pass < 50; pass++) {
        double c0 = affine_ct(m, flapping, 0, *k1c, beta);
        double c1 = affine_ct(m, flapping, 1, *k1c, beta) - c0;
        /* lambda = k g(c0 + c1 lambda) is lambda' = g(c0 + c1 k lambda') with lambda = k lambda' */
        double next = k * inflow_solve(c0, c1 * k, sqrt(mu2), in->mu.z);
        bool done = fabs(next - lam) < 1e-14 || !in->r->inflow_gradient;
        lam = next;
        if (done) {
            break;
        }
        double chi = fmin(atan2(sqrt(mu2), lam - in->mu.z), JT_PI / 2);
        *k1c = (15 * JT_PI / 32) * tan(chi / 2);
    }
    *ct = affine_ct(m, flapping, lam, *k1c, beta);
    return lam;
}

/* In ground effect the induced velocity is k_G times the free one at the same thrust
 * (jt_ground_effect_factor); k_G depends on mu / lambda0, so it is iterated to a fixed point
 * (constant in hover: one pass; it changes by a fraction of a percent per pass in forward
 * flight). Sets in->lambda0, k1c and beta at the solution. */
static double solve_inflow(rotor_in *in, bool flapping, double mu2, double *ct)
{
    rotor_affine m;
    affine_build(in, &m);
    double radius = in->r->radius, mu = sqrt(mu2);
    double k = jt_ground_effect_factor(radius, in->hub_height, 0);
    double lam = solve_inflow_oge(in, &m, flapping, mu2, k, &in->k1c, in->beta, ct);
    for (int pass = 0; pass < 50 && k != 1.0; pass++) {
        double next_k = jt_ground_effect_factor(radius, in->hub_height, lam != 0 ? mu / lam : 1e9);
        if (fabs(next_k - k) < 1e-15) {
            break;
        }
        k = next_k;
        lam = solve_inflow_oge(in, &m, flapping, mu2, k, &in->k1c, in->beta, ct);
    }
    in->lambda0 = lam;
    return lam;
}

jt_mat3 heli_from_main_shaft(const jt_rotor *r)
{
    double c = cos(r->shaft_tilt), s = sin(r->shaft_tilt);
    /* columns: shaft x, y, z in body axes; the shaft's top leans forward by shaft_tilt */
    return (jt_mat3){{{c, 0, -s}, {0, 1, 0}, {s, 0, c}}};
}

void rotor_eval(const jt_rotor *r, double rho, jt_vec3 v_shaft, double theta0, double theta1s,
                double theta1c, bool flapping, rotor_out *out)
{
    rotor_eval_rates(r, rho, v_shaft, jt_vec3_make(0, 0, 0), theta0, theta1s, theta1c, flapping,
                     out);
}

void rotor_eval_rates(const jt_rotor *r, double rho, jt_vec3 v_shaft, jt_vec3 omega_shaft,
                      double theta0, double theta1s, double theta1c, bool flapping, rotor_out *out)
{
    rotor_eval_ground(r, rho, v_shaft, omega_shaft, theta0, theta1s, theta1c, flapping, 0, out);
}

void rotor_eval_ground(const jt_rotor *r, double rho, jt_vec3 v_shaft, jt_vec3 omega_shaft,
                       double theta0, double theta1s, double theta1c, bool flapping,
                       double hub_height, rotor_out *out)
{
    double vtip = r->omega * r->radius;
    rotor_in in = {.r = r,
                   .hub_height = hub_height,
                   .mu = jt_vec3_scale(v_shaft, 1 / vtip),
                   .rate = jt_vec3_scale(omega_shaft, 1 / r->omega),
                   .th0 = theta0,
                   .th1s = theta1s,
                   .th1c = theta1c};
    in.lb2 = 1 + r->hub_stiffness / (r->flap_inertia * r->omega * r->omega);
    in.gamma = rho * r->lift_slope * r->chord * pow(r->radius, 4) / r->flap_inertia;
    double mu2 = in.mu.x * in.mu.x + in.mu.y * in.mu.y;
    if (mu2 > 0) {
        in.wind = jt_vec3_normalize(jt_vec3_make(in.mu.x, in.mu.y, 0));
    }
    double ct, lam = solve_inflow(&in, flapping, mu2, &ct);
    jt_vec3 f, spring;
    double rft;
    loads(&in, r->delta0 + r->delta2 * ct * ct, &f, &rft, &spring);
    double k = 0.5 * rho * r->chord * vtip * vtip * r->radius * r->blades;
    double torque = -k * r->radius * rft; /* aerodynamic torque resisting the rotation */
    out->force_shaft = jt_vec3_scale(f, k);
    /* on the hub: the springs, and the torque about -d z (the rotation axis is -d z) */
    out->moment_shaft = jt_vec3_add(jt_vec3_scale(spring, r->hub_stiffness * r->blades),
                                    jt_vec3_make(0, 0, r->direction * torque));
    out->lambda0 = lam;
    inflow_info info;
    (void)inflow_at_thrust(ct, sqrt(mu2), in.mu.z, &info);
    out->x_h = info.x;
    out->z_h = info.z;
    out->state = info.state;
    out->mu = sqrt(mu2);
    out->mu_z = in.mu.z;
    out->ct = ct;
    out->thrust = -out->force_shaft.z;
    out->power = torque * r->omega;
    for (int i = 0; i < 3; i++) {
        out->beta[i] = in.beta[i];
    }
}
