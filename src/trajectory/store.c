/* The store's aerodynamic and ejector forces (include/jettison/store.h).
 *
 * The polar gives the coefficients for the direction of the store's motion through the air,
 * d = v_air / |v_air| (docs/frames.md), so the store's own rotation enters through the damping
 * derivatives only; the moment is moved from the polar's reference point to the c.g. with
 * M_cg = M_ref + (r_ref - r_cg) x F. */
#include "jettison/store.h"
#include "jettison/polar.h"

#include <math.h>

void jt_store_aero_forces(const jt_store_aero *a, jt_vec3 v_air_store, jt_vec3 omega_store,
                          double rho, jt_vec3 *force_store, jt_vec3 *moment_store)
{
    double v = jt_vec3_norm(v_air_store);
    double floor_v = a->v_floor > 0 ? a->v_floor : 1.0;
    double v_ref = v > floor_v ? v : floor_v;
    double q = 0.5 * rho * v * v, qs = q * a->area, qsl = qs * a->length;
    jt_vec3 f = {0, 0, 0}, m = {0, 0, 0};
    if (v > 0) {
        jt_coeffs c = jt_polar_lookup_dir(a->polar, jt_vec3_scale(v_air_store, 1.0 / v));
        for (int i = 0; a->scaled && i < JT_NCOEF; i++) {
            c.c[i] *= a->scale[i];
        }
        f = (jt_vec3){qs * c.c[JT_CX], qs * c.c[JT_CY], qs * c.c[JT_CZ]};
        m = (jt_vec3){qsl * c.c[JT_CL], qsl * c.c[JT_CM], qsl * c.c[JT_CN]};
        m = jt_vec3_add(m, jt_vec3_cross(a->ref_offset_store, f));
    }
    /* damping: q S l C_xx (rate l / 2V), with the dynamic pressure of the real speed, so the
       moment vanishes with the airspeed while the non-dimensional rate stays bounded */
    double k = qsl * a->length / (2.0 * v_ref);
    m.x += k * a->clp * omega_store.x;
    m.y += k * a->cmq * omega_store.y;
    m.z += k * a->cnr * omega_store.z;
    *force_store = f;
    *moment_store = m;
}

/* ---- the strip correction ---- */

int jt_store_strip_count(const jt_store_strips *s)
{
    return s != NULL && s->n >= 2 ? 2 * s->n - 1 : 0;
}

double jt_store_strip_x(const jt_store_strips *s, int j)
{
    int i = j / 2;
    return j % 2 == 0 ? s->x[i] : 0.5 * (s->x[i] + s->x[i + 1]);
}

jt_vec3 jt_store_strip_point(const jt_store_strips *s, int j)
{
    return jt_vec3_add(s->origin_store, (jt_vec3){jt_store_strip_x(s, j), 0, 0});
}

static double strip_radius(const jt_store_strips *s, int j)
{
    int i = j / 2;
    return j % 2 == 0 ? s->radius[i] : 0.5 * (s->radius[i] + s->radius[i + 1]);
}

/* Station j's cross-flow difference: its velocity through the air minus the c.g.'s, (y, z) */
static jt_vec3 strip_crossflow(const jt_store_strips *s, jt_vec3 omega, const jt_vec3 *dwind, int j)
{
    jt_vec3 rot = jt_vec3_cross(omega, jt_store_strip_point(s, j));
    jt_vec3 u = jt_vec3_sub(rot, dwind[j]);
    u.x = 0.0;
    return u;
}

/* The rotation the strips take: pitch and yaw unless store.damping replaces them; a roll rate
 * moves no station (on the axis) across the flow */
static jt_vec3 strip_omega(const jt_store_strips *s, jt_vec3 omega_store)
{
    return (jt_vec3){0, s->pitch_rate ? omega_store.y : 0.0, s->yaw_rate ? omega_store.z : 0.0};
}

/* The integrals the loads need, Simpson's rule over each cone: exact, as S is quadratic and
 * u linear there (x S u cubic at most). */
typedef struct strip_sums {
    double s, xs; /* int S dx, int x S dx */
    jt_vec3 su;   /* int S u dx */
    bool any;     /* some u is not zero */
} strip_sums;

static strip_sums strip_integrals(const jt_store_strips *s, jt_vec3 omega, const jt_vec3 *dwind)
{
    const double pi = 3.14159265358979323846;
    strip_sums z = {0, 0, {0, 0, 0}, false};
    for (int j = 0; j + 2 < 2 * s->n; j += 2) {
        double h = (s->x[j / 2 + 1] - s->x[j / 2]) / 6.0;
        for (int k = 0; k < 3; k++) {
            double w = h * (k == 1 ? 4.0 : 1.0), r = strip_radius(s, j + k);
            double area = pi * r * r, x = jt_store_strip_x(s, j + k);
            jt_vec3 u = strip_crossflow(s, omega, dwind, j + k);
            z.any = z.any || u.y != 0.0 || u.z != 0.0;
            z.s += w * area;
            z.xs += w * x * area;
            z.su = jt_vec3_add(z.su, jt_vec3_scale(u, w * area));
        }
    }
    return z;
}

bool jt_store_strip_loads(const jt_store_strips *s, double v, double rho, jt_vec3 omega_store,
                          const jt_vec3 *dwind_store, jt_vec3 *force_store, jt_vec3 *moment_store)
{
    const double pi = 3.14159265358979323846;
    *force_store = *moment_store = (jt_vec3){0, 0, 0};
    if (jt_store_strip_count(s) == 0) {
        return false;
    }
    jt_vec3 omega = strip_omega(s, omega_store);
    strip_sums z = strip_integrals(s, omega, dwind_store);
    if (!z.any) {
        return false;
    }
    int last = 2 * s->n - 2;
    double x0 = s->x[0], x1 = s->x[s->n - 1];
    double s0 = pi * s->radius[0] * s->radius[0],
           s1 = pi * s->radius[s->n - 1] * s->radius[s->n - 1];
    jt_vec3 u0 = strip_crossflow(s, omega, dwind_store, 0);
    jt_vec3 u1 = strip_crossflow(s, omega, dwind_store, last);
    jt_vec3 g = {0, omega.z, -omega.y}; /* du_rot / dx */
    double k = rho * v;
    /* int f dx = rho v ([S u] + g int S); int x f dx = rho v ([x S u] - int S u + g int x S) */
    jt_vec3 f = jt_vec3_add(jt_vec3_sub(jt_vec3_scale(u1, s1), jt_vec3_scale(u0, s0)),
                            jt_vec3_scale(g, z.s));
    jt_vec3 xf =
        jt_vec3_sub(jt_vec3_sub(jt_vec3_scale(u1, x1 * s1), jt_vec3_scale(u0, x0 * s0)), z.su);
    xf = jt_vec3_add(xf, jt_vec3_scale(g, z.xs));
    *force_store = jt_vec3_scale(f, k);
    /* about the origin, r x f with r = (x, 0, 0): (0, -x f_z, x f_y); then to the c.g. */
    jt_vec3 m_origin = {0, -k * xf.z, k * xf.y};
    *moment_store = jt_vec3_add(m_origin, jt_vec3_cross(s->origin_store, *force_store));
    return true;
}

double jt_store_strip_angle(const jt_store_strips *s, double v, jt_vec3 omega_store,
                            const jt_vec3 *dwind_store)
{
    double worst = 0.0;
    jt_vec3 omega = strip_omega(s, omega_store);
    for (int j = 0; j < jt_store_strip_count(s); j++) {
        double a = atan2(jt_vec3_norm(strip_crossflow(s, omega, dwind_store, j)), v);
        worst = a > worst ? a : worst;
    }
    return worst;
}

double jt_ejector_stroke(const jt_ejector *e, jt_vec3 cg_heli, jt_mat3 heli_from_store)
{
    jt_vec3 foot = jt_vec3_add(cg_heli, jt_mat3_apply(heli_from_store, e->foot_store));
    return jt_vec3_dot(e->axis_heli, jt_vec3_sub(foot, e->start_heli));
}

double jt_ejector_push(const jt_ejector *e, double s)
{
    if (!(s < e->stroke)) {
        return 0.0;
    }
    if (e->n_table < 2) {
        return e->force;
    }
    const double *x = e->table_stroke, *f = e->table_force;
    if (s <= x[0]) {
        return f[0];
    }
    int k = 1;
    while (k < e->n_table - 1 && x[k] < s) {
        k++;
    }
    double u = (s - x[k - 1]) / (x[k] - x[k - 1]);
    return f[k - 1] + u * (f[k] - f[k - 1]);
}

/* The loads; pushing NULL: each ejector by its stroke, else pushing[i] says whether it does. */
static void ejector_loads(const jt_ejector *e, int n, jt_vec3 cg_heli, jt_mat3 heli_from_store,
                          const bool *pushing, jt_ejector_loads *out)
{
    const jt_vec3 zero = {0, 0, 0};
    *out = (jt_ejector_loads){zero, zero, zero, zero, true};
    jt_mat3 store_from_heli = jt_mat3_transpose(heli_from_store);
    for (int i = 0; i < n; i++) {
        double s = jt_ejector_stroke(&e[i], cg_heli, heli_from_store);
        out->spent = out->spent && s >= e[i].stroke;
        /* held: the stroke short of its end until the switch is thrown, so the push is a smooth
           function of the pose until then */
        double push = pushing == NULL ? jt_ejector_push(&e[i], s)
                      : pushing[i]    ? jt_ejector_push(&e[i], fmin(s, nextafter(e[i].stroke, 0)))
                                      : 0.0;
        if (push == 0.0) {
            continue;
        }
        jt_vec3 f_heli = jt_vec3_scale(e[i].axis_heli, push);
        jt_vec3 f_store = jt_mat3_apply(store_from_heli, f_heli);
        out->force_store = jt_vec3_add(out->force_store, f_store);
        out->moment_store = jt_vec3_add(out->moment_store,
                                        jt_vec3_cross(e[i].foot_store, f_store));
        /* the rack takes -F on the axis's line through the foot's start */
        out->force_heli = jt_vec3_sub(out->force_heli, f_heli);
        out->moment_heli = jt_vec3_sub(out->moment_heli, jt_vec3_cross(e[i].start_heli, f_heli));
    }
}

void jt_ejector_loads_at(const jt_ejector *e, int n, jt_vec3 cg_heli, jt_mat3 heli_from_store,
                         jt_ejector_loads *out)
{
    ejector_loads(e, n, cg_heli, heli_from_store, NULL, out);
}

void jt_ejector_loads_held(const jt_ejector *e, int n, jt_vec3 cg_heli, jt_mat3 heli_from_store,
                           const bool *pushing, jt_ejector_loads *out)
{
    ejector_loads(e, n, cg_heli, heli_from_store, pushing, out);
}
