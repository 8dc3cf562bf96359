/* The trim: force and moment balance of the whole helicopter in steady straight flight
 * (Padfield §4.2, Helisim's Level-1 components) and its Newton solution.
 *
 * Newton with a forward-difference Jacobian and LAPACKE's dgesv is enough for 6 unknowns whose
 * residuals are smooth; a backtracking line search on the scaled residual norm and a cap on the
 * step keep it from leaving the physical branch. Continuation (jt_trim_sweep, and the fallback
 * of jt_trim_solve) walks from hover to the speed asked, because a hover start is far from a
 * 150 kt trim. KINSOL was the alternative: another dependency for a 6x6 system. */
#include "helicopter/heli_impl.h"

#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

static const char *const residual_names[6] = {"longitudinal force (X)", "lateral force (Y)",
                                              "vertical force (Z)",     "rolling moment",
                                              "pitching moment",        "yawing moment"};

/* ned_from_heli = Rz(psi) Ry(theta) Rx(phi) (docs/frames.md) */
static jt_mat3 ned_from_heli(double psi, double theta, double phi)
{
    return jt_quat_to_mat3(jt_quat_from_euler321(psi, theta, phi));
}

/* Heading that gives sideslip S at attitudes (theta, phi) for the air velocity (V, 0, R) in
 * ground axes: solves A cos psi + B sin psi = C for v_heli = |v| sin S (the root near -S). */
static double heading_for_sideslip(double V, double R, double S, double theta, double phi)
{
    if (!(V > 0)) {
        return 0; /* vertical flight: the heading does not matter */
    }
    double a = V * sin(phi) * sin(theta), b = -V * cos(phi);
    double c = sin(S) * hypot(V, R) - R * sin(phi) * cos(theta);
    double m = hypot(a, b), base = atan2(b, a);
    double q = acos(fmax(-1.0, fmin(1.0, c / m)));
    double p1 = remainder(base + q, 2 * JT_PI), p2 = remainder(base - q, 2 * JT_PI);
    return fabs(remainder(p1 + S, 2 * JT_PI)) < fabs(remainder(p2 + S, 2 * JT_PI)) ? p1 : p2;
}

jt_vec3 heli_air_velocity(double V, double R, double S, double theta, double phi, double *psi)
{
    *psi = heading_for_sideslip(V, R, S, theta, phi);
    jt_mat3 heli_from_ned = jt_mat3_transpose(ned_from_heli(*psi, theta, phi));
    return jt_mat3_apply(heli_from_ned, jt_vec3_make(V, 0, R));
}

static double poly3(const double c[4], double x)
{
    return c[0] + x * (c[1] + x * (c[2] + x * c[3]));
}
static double clamp(double x, double lim)
{
    return fmax(-lim, fmin(lim, x));
}

static unsigned bit(jt_validity_id id)
{
    return 1u << (unsigned)id;
}

/* The lift coefficient at incidence alpha, held beyond alpha_max (then *flags gets flag). */
static double surface_cl(const jt_surface *s, double alpha, unsigned flag, unsigned *flags)
{
    if (fabs(alpha) > s->alpha_max) {
        *flags |= flag;
    }
    double a = clamp(alpha, s->alpha_max);
    return s->a1 * a + s->a3 * a * a * a;
}

/* Fuselage fits (Padfield's Helisim polynomials), scaled with rho V^2; alpha and beta held at
 * the fits' range beyond it (flagged in *flags). Returns the force; *m the moment about the
 * c.g. */
static jt_vec3 fuselage(const jt_heli *h, double rho, jt_vec3 v, jt_vec3 *m, unsigned *flags)
{
    double vv = jt_vec3_norm(v);
    if (!(vv > 0)) {
        *m = jt_vec3_make(0, 0, 0);
        return *m;
    }
    double k = (rho / h->fus_ref_density) * (vv / h->fus_ref_speed) * (vv / h->fus_ref_speed);
    double alpha = atan2(v.z, v.x), beta = asin(v.y / vv);
    if (fabs(alpha) > h->fus_alpha_max) {
        *flags |= bit(JT_VALIDITY_FUSELAGE_ALPHA);
    }
    if (fabs(beta) > h->fus_alpha_max) {
        *flags |= bit(JT_VALIDITY_FUSELAGE_BETA);
    }
    alpha = clamp(alpha, h->fus_alpha_max);
    beta = clamp(beta, h->fus_alpha_max);
    *m = jt_vec3_make(0, k * poly3(h->fus_m, alpha), k * poly3(h->fus_n, beta));
    return jt_vec3_make(k * poly3(h->fus_x, alpha), k * poly3(h->fus_y, beta),
                        k * poly3(h->fus_z, alpha));
}

/* Tailplane: lift normal to the flow in the x-z plane; no drag, no rotor wake. */
static jt_vec3 tailplane(const jt_surface *s, double rho, jt_vec3 v, unsigned *flags)
{
    double q = 0.5 * rho * (v.x * v.x + v.z * v.z), a = atan2(v.z, v.x);
    unsigned f = 0;
    double l = q * s->area * surface_cl(s, a + s->incidence, bit(JT_VALIDITY_TAILPLANE), &f);
    *flags |= q > 0 ? f : 0; /* no flow: no lift to hold */
    return jt_vec3_make(l * sin(a), 0, -l * cos(a));
}

/* Fin: the same in the x-y plane; its incidence pushes towards the tail-rotor thrust (side d). */
static jt_vec3 fin(const jt_surface *s, int d, double rho, jt_vec3 v, unsigned *flags)
{
    double q = 0.5 * rho * (v.x * v.x + v.y * v.y), b = atan2(v.y, v.x);
    unsigned f = 0;
    double l = q * s->area * surface_cl(s, b - d * s->incidence, bit(JT_VALIDITY_FIN), &f);
    *flags |= q > 0 ? f : 0;
    return jt_vec3_make(l * sin(b), -l * cos(b), 0);
}

/* Accumulates force f at point p (from the c.g.) and moment m. */
static void add_load(jt_vec3 *ft, jt_vec3 *mt, jt_vec3 p, jt_vec3 f, jt_vec3 m)
{
    *ft = jt_vec3_add(*ft, f);
    *mt = jt_vec3_add(*mt, jt_vec3_add(m, jt_vec3_cross(p, f)));
}

/* Tail rotor: thrust along d y (d = main rotor direction: anticlockwise needs thrust to the
 * right). Its own axes: x forward, z = -(thrust direction). Only thrust and power are kept. */
static void tail_rotor(const jt_heli *h, double rho, jt_vec3 v_heli, double theta0t, rotor_out *o)
{
    int d = h->main.direction;
    jt_vec3 v_tr = jt_vec3_make(v_heli.x, v_heli.z * d, -v_heli.y * d); /* y_r = z_r x x_r */
    jt_rotor tr = h->tail;
    tr.direction = 1;
    rotor_eval(&tr, rho, v_tr, theta0t, 0, 0, false, o);
}

/* Air-relative velocity of the point p (from the c.g.) of the rotating body. */
static jt_vec3 at_point(jt_vec3 v, jt_vec3 omega, jt_vec3 p)
{
    return jt_vec3_add(v, jt_vec3_cross(omega, p));
}

void heli_loads_eval(const jt_heli *h, const jt_trim_x *x, jt_vec3 v, jt_vec3 omega, double rho,
                     heli_loads_out *out)
{
    heli_loads_eval_ground(h, x, v, omega, rho, 0, out);
}

double heli_hub_height(const jt_heli *h, double height, jt_mat3 ned_from_heli)
{
    return height - jt_mat3_apply(ned_from_heli, h->main.hub_heli).z; /* z_ned is down */
}

void heli_loads_eval_ground(const jt_heli *h, const jt_trim_x *x, jt_vec3 v, jt_vec3 omega,
                            double rho, double hub_height, heli_loads_out *out)
{
    jt_vec3 ft = jt_vec3_make(0, 0, 0), mt = ft;
    jt_mat3 hs = heli_from_main_shaft(&h->main), sh = jt_mat3_transpose(hs);
    rotor_out *mr = &out->main, *tr = &out->tail;
    rotor_eval_ground(&h->main, rho, jt_mat3_apply(sh, at_point(v, omega, h->main.hub_heli)),
                      jt_mat3_apply(sh, omega), x->theta0, x->theta1s, x->theta1c, true, hub_height,
                      mr);
    add_load(&ft, &mt, h->main.hub_heli, jt_mat3_apply(hs, mr->force_shaft),
             jt_mat3_apply(hs, mr->moment_shaft));

    /* the tail rotor's own disc rotation is left out: its blades do not flap */
    tail_rotor(h, rho, at_point(v, omega, h->tail.hub_heli), x->theta0t, tr);
    add_load(&ft, &mt, h->tail.hub_heli, jt_vec3_make(0, h->main.direction * tr->thrust, 0),
             jt_vec3_make(0, 0, 0));

    unsigned flags = 0;
    jt_vec3 mf;
    jt_vec3 ff = fuselage(h, rho, v, &mf, &flags);
    add_load(&ft, &mt, jt_vec3_make(0, 0, 0), ff, mf);
    const jt_surface *tp = &h->tailplane, *fn = &h->fin;
    add_load(&ft, &mt, tp->pos_heli, tailplane(tp, rho, at_point(v, omega, tp->pos_heli), &flags),
             jt_vec3_make(0, 0, 0));
    add_load(&ft, &mt, fn->pos_heli,
             fin(fn, h->main.direction, rho, at_point(v, omega, fn->pos_heli), &flags),
             jt_vec3_make(0, 0, 0));
    if (mr->state == JT_INFLOW_VORTEX_RING) {
        flags |= bit(JT_VALIDITY_VORTEX_RING);
    }
    if (tr->state == JT_INFLOW_VORTEX_RING) {
        flags |= bit(JT_VALIDITY_TAIL_VORTEX_RING);
    }
    if (hub_height > 0 && hub_height < 0.5 * h->main.radius) {
        flags |= bit(JT_VALIDITY_GROUND_EFFECT);
    }
    out->force_heli = ft;
    out->moment_heli = mt;
    out->validity = flags;
}

double heli_total_mass(const jt_heli *h)
{
    double m = h->mass;
    for (int i = 0; i < h->n_stores; i++) {
        m += h->stores[i].mass;
    }
    return m;
}

jt_vec3 heli_manoeuvre_rates_ned(const jt_flight *f, double gravity)
{
    double speed = hypot(f->V, f->R);
    double q = f->delta_n != 0 && speed > 0 ? f->delta_n * gravity / speed : 0;
    return jt_vec3_make(0, q, f->turn_rate);
}

/* The steady manoeuvre's inertial loads (Padfield §4.2.2): with the velocity and the rates
 * constant in body axes, the c.g. accelerates at omega x v_cg and the angular momentum about
 * it turns at omega x I omega; *m_in is about the reference point. Zero without rates. */
static void inertial_loads(const jt_heli *h, jt_vec3 v, jt_vec3 omega, jt_vec3 *f_in, jt_vec3 *m_in)
{
    *f_in = *m_in = jt_vec3_make(0, 0, 0);
    jt_mass_props mp;
    if (jt_vec3_norm(omega) == 0 || jt_heli_mass_props(h, -1, &mp, NULL) != JT_OK) {
        return; /* a bad mass is reported by the checks of the loaded helicopter */
    }
    jt_vec3 v_cg = jt_vec3_add(v, jt_vec3_cross(omega, mp.cg_body));
    *f_in = jt_vec3_scale(jt_vec3_cross(omega, v_cg), mp.mass);
    jt_vec3 h_cg = jt_mat3_apply(mp.inertia_body, omega);
    *m_in = jt_vec3_add(jt_vec3_cross(omega, h_cg), jt_vec3_cross(mp.cg_body, *f_in));
}

void jt_trim_eval(const jt_heli *h, const jt_flight *f, const jt_trim_x *x, double res[6],
                  jt_trim *t)
{
    memset(t, 0, sizeof *t);
    t->x = *x;
    jt_vec3 v = heli_air_velocity(f->V, f->R, f->S, x->theta, x->phi, &t->psi);
    jt_mat3 ned_heli = ned_from_heli(t->psi, x->theta, x->phi);
    jt_mat3 heli_from_ned = jt_mat3_transpose(ned_heli);
    t->v_heli = v;
    t->omega_heli = jt_mat3_apply(heli_from_ned, heli_manoeuvre_rates_ned(f, h->gravity));
    t->alpha_fus = atan2(v.z, v.x);
    heli_loads_out lo;
    double hub_height = f->ground ? heli_hub_height(h, f->height, ned_heli) : 0;
    heli_loads_eval_ground(h, x, v, t->omega_heli, f->density, hub_height, &lo);
    jt_vec3 g_heli = jt_mat3_apply(heli_from_ned, jt_vec3_make(0, 0, h->gravity));
    jt_vec3 f_in, m_in;
    inertial_loads(h, v, t->omega_heli, &f_in, &m_in);
    jt_vec3 ft = jt_vec3_sub(jt_vec3_add(jt_vec3_scale(g_heli, h->mass), lo.force_heli), f_in);
    jt_vec3 mt = jt_vec3_sub(lo.moment_heli, m_in);
    /* each carried store's weight at its own c.g.: a bare data set's sums are untouched */
    for (int i = 0; i < h->n_stores; i++) {
        const jt_heli_store *s = &h->stores[i];
        jt_vec3 w = jt_vec3_scale(g_heli, s->mass);
        ft = jt_vec3_add(ft, w);
        mt = jt_vec3_add(mt, jt_vec3_cross(s->cg_heli, w));
    }

    double vals[6] = {ft.x, ft.y, ft.z, mt.x, mt.y, mt.z};
    memcpy(res, vals, sizeof vals);
    const rotor_out *mr = &lo.main, *tr = &lo.tail;
    double vtip = h->main.omega * h->main.radius;
    t->lambda0 = mr->lambda0;
    t->v_i = mr->lambda0 * vtip;
    t->mu = mr->mu;
    t->mu_z = mr->mu_z;
    t->chi = atan2(mr->mu, mr->lambda0 - mr->mu_z);
    t->v_flow = (mr->lambda0 - mr->mu_z) * vtip;
    t->inflow = mr->state;
    t->beta0 = mr->beta[0];
    t->beta1c = mr->beta[1];
    t->beta1s = mr->beta[2];
    t->thrust = mr->thrust;
    t->ct = mr->ct;
    t->thrust_tail = tr->thrust;
    t->v_i_tail = tr->lambda0 * h->tail.omega * h->tail.radius;
    t->power_main = mr->power;
    t->power_tail = tr->power;
    t->power = mr->power + tr->power;
    t->validity = lo.validity | (t->power < 0 ? bit(JT_VALIDITY_NEGATIVE_POWER) : 0);
}

jt_trim_opts jt_trim_opts_default(void)
{
    return (jt_trim_opts){.max_iterations = 60, .tol_force = -1, .tol_moment = -1, .guess = NULL};
}

/* ---- Newton ---------------------------------------------------------------------------- */

typedef struct solver {
    const jt_heli *h;
    const jt_flight *f;
    const jt_flight *target; /* the state asked for, when f is a continuation step */
    double scale[6];         /* m g for forces, m g R for moments */
} solver;

static void to_array(const jt_trim_x *x, double a[6])
{
    double v[6] = {x->theta0, x->theta1s, x->theta1c, x->theta0t, x->theta, x->phi};
    memcpy(a, v, sizeof v);
}

static jt_trim_x from_array(const double a[6])
{
    return (jt_trim_x){a[0], a[1], a[2], a[3], a[4], a[5]};
}

/* Scaled residuals at a; returns their 2-norm. */
static double residual(const solver *s, const double a[6], double r[6], jt_trim *t)
{
    jt_trim_x x = from_array(a);
    jt_trim_eval(s->h, s->f, &x, r, t);
    double n = 0;
    for (int i = 0; i < 6; i++) {
        r[i] /= s->scale[i];
        n += r[i] * r[i];
    }
    return isfinite(n) ? sqrt(n) : HUGE_VAL;
}

/* One damped Newton step from a (residual r, norm *norm); false when the Jacobian is
 * singular. */
static bool newton_step(const solver *s, double a[6], double r[6], double *norm, jt_trim *t)
{
    double jac[36], dx[6];
    for (int k = 0; k < 6; k++) {
        double ak[6], rk[6];
        memcpy(ak, a, sizeof ak);
        const double step = 1e-7;
        ak[k] += step;
        residual(s, ak, rk, t);
        for (int i = 0; i < 6; i++) {
            jac[i * 6 + k] = (rk[i] - r[i]) / step;
        }
    }
    lapack_int piv[6];
    for (int i = 0; i < 6; i++) {
        dx[i] = -r[i];
    }
    if (LAPACKE_dgesv(LAPACK_ROW_MAJOR, 6, 1, jac, 6, piv, dx, 1) != 0) {
        return false;
    }
    /* no control or attitude moves by more than 0.2 rad (11 deg) in one step */
    double big = 0;
    for (int i = 0; i < 6; i++) {
        big = fmax(big, fabs(dx[i]));
    }
    double lam = big > 0.2 ? 0.2 / big : 1;
    for (int ls = 0; ls < 12; ls++, lam *= 0.5) {
        double at[6], rt[6];
        for (int i = 0; i < 6; i++) {
            at[i] = a[i] + lam * dx[i];
        }
        double nt = residual(s, at, rt, t);
        if (nt < (1 - 1e-4 * lam) * *norm || ls == 11) {
            memcpy(a, at, sizeof at);
            memcpy(r, rt, sizeof rt);
            *norm = nt;
            return true;
        }
    }
    return true;
}

static bool converged(const solver *s, const double r[6], double tol_f, double tol_m)
{
    for (int i = 0; i < 6; i++) {
        double v = fabs(r[i] * s->scale[i]);
        if (!(v <= (i < 3 ? tol_f : tol_m))) {
            return false;
        }
    }
    return true;
}

/* A start for hover: collective from blade-element momentum theory at CT = m g / (rho A
 * (Omega R)^2), the fuselage level with the shaft upright. */
static jt_trim_x hover_guess(const jt_heli *h, double rho)
{
    const jt_rotor *m = &h->main;
    double vtip = m->omega * m->radius, area = JT_PI * m->radius * m->radius;
    double ct = heli_total_mass(h) * h->gravity / (rho * area * vtip * vtip);
    double sol = m->blades * m->chord / (JT_PI * m->radius);
    double th0 = 6 * ct / (sol * m->lift_slope) + 1.5 * sqrt(ct / 2) - 0.75 * m->twist;
    return (jt_trim_x){th0, 0, 0, 0.1, m->shaft_tilt, 0};
}

/* The hover start, banked into a turn as a coordinated one: tan phi = Omega V / g. */
static jt_trim_x start_guess(const jt_heli *h, const jt_flight *f)
{
    jt_trim_x x = hover_guess(h, f->density);
    x.phi = atan(f->turn_rate * f->V / h->gravity);
    return x;
}

static void fill_norms(const solver *s, const double r[6], jt_trim *t, int it)
{
    t->force_residual = t->moment_residual = 0;
    for (int i = 0; i < 6; i++) {
        double v = fabs(r[i] * s->scale[i]);
        if (i < 3) {
            t->force_residual = fmax(t->force_residual, v);
        } else {
            t->moment_residual = fmax(t->moment_residual, v);
        }
    }
    t->iterations = it;
}

static jt_status fail_residual(const solver *s, const double r[6], int it, jt_error *err)
{
    int worst = 0;
    for (int i = 1; i < 6; i++) {
        if (!(fabs(r[i]) <= fabs(r[worst]))) {
            worst = i;
        }
    }
    const jt_flight *f = s->target;
    char step[160] = "";
    int k = 0;
    if (f->turn_rate != 0 || f->delta_n != 0) {
        k = snprintf(step, sizeof step, ", turn rate %.4g deg/s, n %.4g", f->turn_rate / JT_DEG,
                     1 + f->delta_n);
    }
    if (s->f->V != f->V) {
        snprintf(step + k, sizeof step - (size_t)k,
                 " (continuation from hover stopped at V %.4g m/s)", s->f->V);
    }
    return jt_fail(err, JT_ERR_NUMERIC, "", 0, "trim",
                   "%s: no trim after %d iterations: %s residual %.3g %s at V %.4g m/s "
                   "(%.4g kt), R %.4g m/s, S %.4g deg, density %.4g kg/m3%s",
                   s->h->name, it, residual_names[worst], r[worst] * s->scale[worst],
                   worst < 3 ? "N" : "N m", f->V, f->V * 3600 / 1852, f->R, f->S / JT_DEG,
                   f->density, step);
}

/* Newton from *x; on success *x is the solution. */
static jt_status newton(const solver *s, const jt_trim_opts *o, jt_trim_x *x, jt_trim *out,
                        jt_error *err)
{
    double tol_f = o->tol_force > 0 ? o->tol_force : 1e-6 * s->scale[0];
    double tol_m = o->tol_moment > 0 ? o->tol_moment : 1e-6 * s->scale[3];
    double a[6], r[6];
    to_array(x, a);
    double norm = residual(s, a, r, out);
    int it = 0;
    for (; it < o->max_iterations && !converged(s, r, tol_f, tol_m); it++) {
        bool sane = isfinite(norm);
        for (int i = 0; i < 6; i++) {
            sane = sane && fabs(a[i]) < 1.4; /* 80 deg: far off the physical branch */
        }
        if (!sane || !newton_step(s, a, r, &norm, out)) {
            break;
        }
    }
    if (!converged(s, r, tol_f, tol_m)) {
        return fail_residual(s, r, it, err);
    }
    residual(s, a, r, out); /* out describes the solution itself */
    fill_norms(s, r, out, it);
    *x = from_array(a);
    return JT_OK;
}

static jt_status check_flight(const jt_flight *f, jt_error *err)
{
    if (!(f->V >= 0) || !isfinite(f->V) || !isfinite(f->R) || !isfinite(f->S) ||
        !(fabs(f->S) < JT_PI / 2)) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "trim",
                       "expected airspeed V >= 0, a finite rate of descent and |sideslip| < 90 "
                       "deg, found V %g m/s, R %g m/s, S %g deg",
                       f->V, f->R, f->S / JT_DEG);
    }
    if (!(f->density > 0) || !isfinite(f->density)) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "trim", "expected air density > 0, found %g",
                       f->density);
    }
    if (f->ground && (!(f->height > 0) || !isfinite(f->height))) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "trim",
                       "expected a height above the ground > 0 m, found %g m", f->height);
    }
    return heli_check_manoeuvre(f->V, f->turn_rate, f->delta_n, err);
}

jt_status jt_bank_turn_rate(double bank, double V, double *turn_rate, jt_error *err)
{
    *turn_rate = 0;
    if (!(fabs(bank) < JT_PI / 2)) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "bank",
                       "expected |bank| < 90 deg, found %g deg: no level turn", bank / JT_DEG);
    }
    if (bank != 0 && !(V > 0)) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "bank",
                       "a bank of %g deg in hover (V %g m/s) gives no turn rate: expected bank 0, "
                       "or a turn rate for a pirouette",
                       bank / JT_DEG, V);
    }
    *turn_rate = bank != 0 ? 9.80665 * tan(bank) / V : 0;
    return JT_OK;
}

jt_status heli_check_manoeuvre(double V, double turn_rate, double delta_n, jt_error *err)
{
    if (!isfinite(turn_rate) || !(delta_n > -1) || !isfinite(delta_n)) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "n",
                       "expected a finite turn rate and a load factor n > 0, found turn rate %g "
                       "deg/s, n %g",
                       turn_rate / JT_DEG, 1 + delta_n);
    }
    if (delta_n != 0 && !(V > 0)) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "n",
                       "a pull-up or push-over (n %g) needs forward speed: at V %g m/s the "
                       "flight path has no direction to turn; expected n = 1",
                       1 + delta_n, V);
    }
    if (delta_n != 0 && turn_rate != 0) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "n",
                       "a pull-up or push-over (n %g) in a turn (%g deg/s) is no steady "
                       "manoeuvre: expected one of them (a level turn's load factor is "
                       "1/cos(bank))",
                       1 + delta_n, turn_rate / JT_DEG);
    }
    return JT_OK;
}

static solver make_solver(const jt_heli *h, const jt_flight *f, const jt_flight *target)
{
    double w = heli_total_mass(h) * h->gravity, wr = w * h->main.radius;
    return (solver){h, f, target, {w, w, w, wr, wr, wr}};
}

/* Continuation from hover to f->V in steps of at most 10 m/s, holding R, S and density. */
static jt_status continuation(const jt_heli *h, const jt_flight *f, const jt_trim_opts *o,
                              jt_trim_x *x, jt_trim *out, jt_error *err)
{
    int n = (int)ceil(f->V / 10.0);
    jt_status st = JT_OK;
    for (int i = 0; i <= n && st == JT_OK; i++) {
        jt_flight fi = *f;
        fi.V = n > 0 ? f->V * i / n : f->V;
        solver s = make_solver(h, &fi, f);
        st = newton(&s, o, x, out, err);
    }
    return st;
}

jt_status jt_trim_solve(const jt_heli *h, const jt_flight *f, const jt_trim_opts *opts,
                        jt_trim *out, jt_error *err)
{
    jt_trim_opts o = opts != NULL ? *opts : jt_trim_opts_default();
    jt_status st = check_flight(f, err);
    if (st != JT_OK) {
        return st;
    }
    solver s = make_solver(h, f, f);
    jt_trim_x x = o.guess != NULL ? *o.guess : start_guess(h, f);
    if (o.guess != NULL || f->V <= 10) {
        return newton(&s, &o, &x, out, err);
    }
    st = newton(&s, &o, &x, out, NULL);
    if (st != JT_OK) {
        x = start_guess(h, f);
        st = continuation(h, f, &o, &x, out, err);
    }
    return st;
}

jt_status jt_trim_sweep(const jt_heli *h, const jt_flight *f, int n, const jt_trim_opts *opts,
                        jt_trim *out, jt_error *err)
{
    jt_trim_opts o = opts != NULL ? *opts : jt_trim_opts_default();
    jt_trim_x x;
    for (int i = 0; i < n; i++) {
        if (i > 0) {
            x = out[i - 1].x;
            o.guess = &x;
        }
        jt_status st = jt_trim_solve(h, &f[i], &o, &out[i], err);
        if (st == JT_ERR_NUMERIC && i > 0) {
            /* too far from the previous state: start afresh (hover, then continuation) */
            o.guess = NULL;
            st = jt_trim_solve(h, &f[i], &o, &out[i], err);
        }
        if (st != JT_OK) {
            return st;
        }
    }
    return JT_OK;
}
