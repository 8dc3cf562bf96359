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
 * Loads are linear in the flapping and in lambda0, so the flapping is one 3x3 solve and the
 * thrust a straight line in lambda0, which leaves a scalar inflow equation for lambda0. */
#include "helicopter/heli_impl.h"

#include <math.h>

enum { NPSI = 16, NR = 4 };

/* Gauss-Legendre nodes and weights on [0, 1] */
static const double gl_r[NR] = {0.069431844202973713, 0.33000947820757187, 0.66999052179242813,
                                0.93056815579702629};
static const double gl_w[NR] = {0.17392742256872693, 0.32607257743127307, 0.32607257743127307,
                                0.17392742256872693};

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
} rotor_in;

/* Blade direction and direction of motion at azimuth psi (from the tail, along the rotation):
 * d = +1 anticlockwise seen from above, -1 clockwise. */
static jt_vec3 blade_dir(double psi, int d)
{
    return jt_vec3_make(-cos(psi), d * sin(psi), 0);
}
static jt_vec3 blade_motion(double psi, int d)
{
    return jt_vec3_make(sin(psi), d * cos(psi), 0);
}

/* Section velocities (per Omega R): u_t against the blade's motion, u_p up through it. */
static void section(const rotor_in *in, double psi, double r, double *u_t, double *u_p,
                    double *theta, double *beta)
{
    int d = in->r->direction;
    double c = cos(psi), s = sin(psi);
    double b = in->beta[0] + in->beta[1] * c + in->beta[2] * s;
    double db = -in->beta[1] * s + in->beta[2] * c; /* d beta / d psi */
    jt_vec3 rd = blade_dir(psi, d);
    /* the section's own velocity from the body rates, r (omega x r_blade): along the motion (yaw
     * rate) and down the shaft (Padfield's r (p sin psi + q cos psi) for d = +1) */
    jt_vec3 vr = jt_vec3_scale(jt_vec3_cross(in->rate, rd), r);
    *u_t = r + jt_vec3_dot(in->mu, blade_motion(psi, d)) + jt_vec3_dot(vr, blade_motion(psi, d));
    /* the hub's axial velocity (down) and the induced flow; the flapping velocity; the radial
     * flow seen by a coned blade (Padfield's mu_z - lambda0 - r beta' - mu beta cos psi for mu_y =
     * 0) */
    *u_p = in->mu.z - in->lambda0 - r * db + b * jt_vec3_dot(in->mu, rd) + vr.z;
    /* inflow growing towards the back of the disc: lambda0 (1 + k1c r cos psi_wind) */
    *u_p += in->lambda0 * in->k1c * r * jt_vec3_dot(rd, in->wind);
    *theta = in->th0 + in->r->twist * r + in->th1s * s + in->th1c * c;
    *beta = b;
}

/* Harmonics (mean, 2 mean cos, 2 mean sin) of the flap equation's residual
 * beta'' + lambda_beta^2 beta + 2 (w x t).n - (gamma / 2) int r (u_t^2 theta + u_t u_p) dr,
 * w the body rates / Omega, t the blade's motion, n = -z - beta r_blade its flap direction: the
 * Coriolis (gyroscopic) term of a blade in a rotating hub, 2 (d p cos psi - q sin psi) on the
 * right for a rigid hub (Padfield §3.2.1); the rates' derivatives are left out (quasi-steady). */
static void flap_residual(const rotor_in *in, double lb2, double gamma, double e[3])
{
    e[0] = e[1] = e[2] = 0;
    for (int k = 0; k < NPSI; k++) {
        double psi = 2 * JT_PI * k / NPSI, c = cos(psi), s = sin(psi);
        double aero = 0, b = 0;
        for (int j = 0; j < NR; j++) {
            double ut, up, th;
            section(in, psi, gl_r[j], &ut, &up, &th, &b);
            aero += gl_w[j] * gl_r[j] * (ut * ut * th + ut * up);
        }
        double ddb = -in->beta[1] * c - in->beta[2] * s;
        int d = in->r->direction;
        jt_vec3 n = jt_vec3_sub(jt_vec3_make(0, 0, -1), jt_vec3_scale(blade_dir(psi, d), b));
        double gyro = 2 * jt_vec3_dot(jt_vec3_cross(in->rate, blade_motion(psi, d)), n);
        double res = ddb + lb2 * b + gyro - 0.5 * gamma * aero;
        e[0] += res / NPSI;
        e[1] += 2 * res * c / NPSI;
        e[2] += 2 * res * s / NPSI;
    }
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

/* Quasi-steady flapping at in->lambda0 (the residual is linear in beta). */
static void solve_flapping(rotor_in *in, double rho)
{
    const jt_rotor *r = in->r;
    double lb2 = 1 + r->hub_stiffness / (r->flap_inertia * r->omega * r->omega);
    double gamma = rho * r->lift_slope * r->chord * pow(r->radius, 4) / r->flap_inertia;
    double e0[3], a[3][3];
    in->beta[0] = in->beta[1] = in->beta[2] = 0;
    flap_residual(in, lb2, gamma, e0);
    for (int k = 0; k < 3; k++) {
        double ek[3];
        in->beta[k] = 1;
        flap_residual(in, lb2, gamma, ek);
        in->beta[k] = 0;
        for (int i = 0; i < 3; i++) {
            a[i][k] = ek[i] - e0[i];
        }
    }
    double rhs[3] = {-e0[0], -e0[1], -e0[2]};
    solve3(a, rhs, in->beta);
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
        double psi = 2 * JT_PI * k / NPSI;
        jt_vec3 rd = blade_dir(psi, d), t = blade_motion(psi, d);
        double b = 0;
        for (int j = 0; j < NR; j++) {
            double ut, up, th, w = gl_w[j] / NPSI;
            section(in, psi, gl_r[j], &ut, &up, &th, &b);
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

static double thrust_coeff(const rotor_in *in)
{
    jt_vec3 f, s;
    double rft;
    loads(in, 0, &f, &rft, &s);
    const jt_rotor *r = in->r;
    /* (rho/2) c (OR)^2 R Nb / (rho pi R^2 (OR)^2) = s / 2 with s = Nb c / (pi R) */
    double sol = r->blades * r->chord / (JT_PI * r->radius);
    return -f.z * sol / 2;
}

/* Thrust at lambda0 (with flapping solved there when flapping is on). */
static double ct_at(rotor_in *in, double rho, bool flapping, double lambda0)
{
    in->lambda0 = lambda0;
    if (flapping) {
        solve_flapping(in, rho);
    }
    return thrust_coeff(in);
}

/* lambda0 for the current controls. Uniform inflow: one solve of the inflow relation
 * (inflow.c: Glauert's momentum theory, or the empirical curve in the vortex-ring state). With the
 * Pitt-Peters gradient lambda1c = lambda0 (15 pi / 32) tan(chi / 2) (README, Padfield §3.2.1 form),
 * chi depends on lambda0, so the gradient is iterated to a fixed point (a few passes: it changes
 * lambda0 only through the flapping). */
static double solve_inflow_oge(rotor_in *in, double rho, bool flapping, double mu2, double k)
{
    const double probe = 0.05;
    double lam = 0;
    for (int pass = 0; pass < 50; pass++) {
        double c0 = ct_at(in, rho, flapping, 0);
        double c1 = (ct_at(in, rho, flapping, probe) - c0) / probe;
        /* lambda = k g(c0 + c1 lambda) is lambda' = g(c0 + c1 k lambda') with lambda = k lambda' */
        double next = k * inflow_solve(c0, c1 * k, sqrt(mu2), in->mu.z);
        bool done = fabs(next - lam) < 1e-14 || !in->r->inflow_gradient;
        lam = next;
        if (done) {
            break;
        }
        double chi = fmin(atan2(sqrt(mu2), lam - in->mu.z), JT_PI / 2);
        in->k1c = (15 * JT_PI / 32) * tan(chi / 2);
    }
    return lam;
}

/* In ground effect the induced velocity is k_G times the free one at the same thrust
 * (jt_ground_effect_factor); k_G depends on mu / lambda0, so it is iterated to a fixed point
 * (constant in hover: one pass; it changes by a fraction of a percent per pass in forward
 * flight). */
static double solve_inflow(rotor_in *in, double rho, bool flapping, double mu2)
{
    double radius = in->r->radius, mu = sqrt(mu2);
    double k = jt_ground_effect_factor(radius, in->hub_height, 0);
    double lam = solve_inflow_oge(in, rho, flapping, mu2, k);
    for (int pass = 0; pass < 50 && k != 1.0; pass++) {
        double next_k = jt_ground_effect_factor(radius, in->hub_height, lam != 0 ? mu / lam : 1e9);
        if (fabs(next_k - k) < 1e-15) {
            break;
        }
        k = next_k;
        lam = solve_inflow_oge(in, rho, flapping, mu2, k);
    }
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
    double mu2 = in.mu.x * in.mu.x + in.mu.y * in.mu.y;
    if (mu2 > 0) {
        in.wind = jt_vec3_normalize(jt_vec3_make(in.mu.x, in.mu.y, 0));
    }
    double lam = solve_inflow(&in, rho, flapping, mu2);
    double ct = ct_at(&in, rho, flapping, lam);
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
