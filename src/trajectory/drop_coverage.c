/* How well the CFD samples behind the polars cover the inflow a flight meets
 * (include/jettison/drop.h, jt_drop_coverage), and the warnings when they do not. */
#include "jettison/polar.h"

#include "trajectory/drop_impl.h"

#include <math.h>

static void store_coverage(const jt_drop_case *c, const jt_drop_result *r, const drop_ctx *x,
                           jt_drop_coverage *out)
{
    const jt_polar_info info = jt_polar_get_info(c->polar);
    double v_min = c->aero.v_floor > 0 ? c->aero.v_floor : 1.0;
    for (int k = 0; k < r->store.n; k++) {
        const jt_traj_sample *s = &r->store.samples[k];
        if (s->t < c->delay) { /* on the mount: the polar is not used */
            continue;
        }
        jt_drop_inflow in = jt_drop_inflow_of(x, s);
        int near = -1;
        double gap = in.airspeed >= v_min
                         ? jt_polar_nearest_sample(c->polar, in.v_air_store, &near)
                         : NAN;
        if (near >= 0 && gap > out->gap_deg) {
            out->gap_deg = gap;
            out->t = in.t;
            out->alpha_deg = in.alpha_deg;
            out->beta_deg = in.beta_deg;
            out->airspeed = in.airspeed;
            out->nearest = info.samples[near].name;
            out->nearest_alpha_deg = info.samples[near].alpha_deg;
            out->nearest_beta_deg = info.samples[near].beta_deg;
        }
    }
}

/* The difference-vector polar is looked up once per state, at the helicopter's inflow
 * direction at the mount (jt_fuselage_gust). */
static void dv_coverage(const jt_drop_case *c, const jt_drop_result *r, const drop_ctx *x,
                        jt_drop_coverage *out)
{
    jt_vec3 d = jt_vec3_scale(jt_drop_air_at_mount_heli(c, &r->trim, x), -1.0);
    int near = -1;
    double gap = jt_polar_nearest_sample(c->dv_polar, d, &near);
    if (near >= 0) {
        out->dv_gap_deg = gap;
        jt_dir_to_angles_deg(d, &out->dv_alpha_deg, &out->dv_beta_deg);
        out->dv_nearest = jt_polar_get_info(c->dv_polar).samples[near].name;
    }
}

void jt_drop_coverage_check(const jt_drop_case *c, const jt_drop_result *r,
                            jt_drop_coverage *out)
{
    *out = (jt_drop_coverage){.limit_deg = c->polar_cov.limit_deg, .gap_deg = -1.0,
                              .t = NAN, .alpha_deg = NAN, .beta_deg = NAN, .airspeed = NAN,
                              .nearest = "", .nearest_alpha_deg = NAN, .nearest_beta_deg = NAN,
                              .has_dv = c->dv_polar != NULL,
                              .dv_limit_deg = c->dv_cov.limit_deg, .dv_gap_deg = -1.0,
                              .dv_alpha_deg = NAN, .dv_beta_deg = NAN, .dv_nearest = ""};
    drop_ctx x;
    jt_drop_airflow_of(c, r, &x);
    store_coverage(c, r, &x, out);
    if (out->has_dv) {
        dv_coverage(c, r, &x, out);
    }
}

void jt_drop_coverage_limits(const jt_drop_case *c, double *store_deg, double *dv_deg)
{
    *store_deg = c->polar_cov.limit_deg;
    *dv_deg = c->dv_polar != NULL ? c->dv_cov.limit_deg : NAN;
}

int jt_drop_coverage_warn(const jt_drop_case *c, const jt_drop_coverage *cov, const char *what,
                          const jt_sink *sink)
{
    const char *sep = what[0] != '\0' ? ": " : "";
    int n = 0;
    if (cov->gap_deg > cov->limit_deg) {
        n++;
        jt_warn(sink, c->polar_cov.file, c->polar_cov.line, c->polar_cov.field,
                "%s%sthe store meets the inflow alpha %.1f, beta %.1f deg (t = %.3g s, %.3g m/s), "
                "%.1f deg from the nearest CFD sample of its polar ('%s', alpha %g, beta %g deg; "
                "store.polar_coverage_warning is %g deg): its forces there are interpolated far "
                "from the data; add CFD cases near that direction",
                what, sep, cov->alpha_deg, cov->beta_deg, cov->t, cov->airspeed, cov->gap_deg,
                cov->nearest, cov->nearest_alpha_deg, cov->nearest_beta_deg, cov->limit_deg);
    }
    if (cov->has_dv && cov->dv_gap_deg > cov->dv_limit_deg) {
        n++;
        jt_warn(sink, c->dv_cov.file, c->dv_cov.line, c->dv_cov.field,
                "%s%sthe helicopter's inflow at the mount, alpha %.1f, beta %.1f deg, is %.1f deg "
                "from the nearest CFD sample of the difference-vector polar ('%s'; "
                "difference_vector.coverage_warning is %g deg): the fuselage's gust there is "
                "interpolated far from the data; add CFD cases near that direction",
                what, sep, cov->dv_alpha_deg, cov->dv_beta_deg, cov->dv_gap_deg, cov->dv_nearest,
                cov->dv_limit_deg);
    }
    return n;
}

double jt_drop_strip_angle(const jt_drop_case *c, const jt_drop_result *r, double *t_at)
{
    double worst = 0.0, at = NAN;
    if (jt_store_strip_count(&c->strips) == 0) {
        return t_at != NULL ? (*t_at = at, 0.0) : 0.0;
    }
    drop_ctx x;
    jt_drop_airflow_of(c, r, &x);
    jt_vec3 dwind[2 * JT_STRIP_PROFILE_MAX], p_heli;
    jt_mat3 heli_from_store;
    for (int k = 0; k < r->store.n; k++) {
        const jt_traj_sample *s = &r->store.samples[k];
        if (s->t < c->delay) { /* on the mount: no air loads */
            continue;
        }
        jt_vec3 v = jt_drop_store_air_velocity(&x, s->t, s->pos_ned, s->vel_ned, s->q_ned_from_body,
                                               &p_heli, &heli_from_store);
        jt_drop_strip_winds(&x, s->t, p_heli, heli_from_store, dwind);
        double a = jt_store_strip_angle(&c->strips, jt_vec3_norm(v), s->omega_body, dwind) / JT_DEG;
        if (a > worst) {
            worst = a;
            at = s->t;
        }
    }
    if (t_at != NULL) {
        *t_at = at;
    }
    return worst;
}
