/* The loaded helicopter's mass: its carried stores, its limits, and its mass properties with
 * or without a released store (helicopter.h, docs/helicopter.md "The loaded helicopter"). Its own
 * file, below the trim (which balances a manoeuvre's inertial loads with them) and the flight. */
#include "helicopter/heli_impl.h"
#include "jettison/dynamics.h"

#include <math.h>
#include <string.h>

/* ---- mass properties after the release ------------------------------------------------- */

/* m (|d|^2 E - d d^T): what a point mass m at d adds to an inertia tensor about the origin. */
static jt_mat3 point_inertia(double m, jt_vec3 d)
{
    double v[3] = {d.x, d.y, d.z}, dd = jt_vec3_dot(d, d);
    jt_mat3 out;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            out.m[i][j] = m * ((i == j ? dd : 0) - v[i] * v[j]);
        }
    }
    return out;
}

static jt_mat3 mat3_axpy(jt_mat3 a, double s, jt_mat3 b)
{
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            a.m[i][j] += s * b.m[i][j];
        }
    }
    return a;
}

static bool mat3_finite(jt_mat3 a)
{
    bool ok = true;
    for (int i = 0; i < 9; i++) {
        ok = ok && isfinite(a.m[i / 3][i % 3]);
    }
    return ok;
}

static bool vec3_finite(jt_vec3 v)
{
    return isfinite(v.x) && isfinite(v.y) && isfinite(v.z);
}

jt_status jt_heli_add_store(jt_heli *h, const jt_heli_store *store, jt_error *err)
{
    if (h->n_stores >= JT_HELI_MAX_STORES) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "stores", "expected at most %d carried stores",
                       JT_HELI_MAX_STORES);
    }
    if (!(store->mass > 0) || !isfinite(store->mass)) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "mass",
                       "expected a carried store's mass > 0 kg, found %g kg", store->mass);
    }
    jt_vec3 r = store->cg_heli;
    if (!vec3_finite(r)) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "position",
                       "expected a finite c.g. of the carried store, found (%g, %g, %g) m", r.x,
                       r.y, r.z);
    }
    if (!mat3_finite(store->inertia_heli)) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "inertia",
                       "expected a finite inertia of the carried store");
    }
    h->stores[h->n_stores++] = *store;
    return JT_OK;
}

jt_status jt_heli_check_limits(const jt_heli *h, jt_error *err)
{
    jt_mass_props mp;
    jt_status st = jt_heli_mass_props(h, -1, &mp, err);
    if (st != JT_OK) {
        return st;
    }
    jt_vec3 c = mp.cg_body;
    if (h->max_mass > 0 && mp.mass > h->max_mass) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "max_mass",
                       "the helicopter with its stores weighs %.1f kg, above the data set's "
                       "max_mass %.1f kg",
                       mp.mass, h->max_mass);
    }
    if (h->has_cg_x && !(c.x >= h->cg_x[0] && c.x <= h->cg_x[1])) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "cg_limits.x",
                       "the helicopter with its stores has its c.g. at x = %.4f m, outside the "
                       "data set's cg_limits.x [%g, %g] m",
                       c.x, h->cg_x[0], h->cg_x[1]);
    }
    if (h->has_cg_y && !(c.y >= h->cg_y[0] && c.y <= h->cg_y[1])) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "cg_limits.y",
                       "the helicopter with its stores has its c.g. at y = %.4f m, outside the "
                       "data set's cg_limits.y [%g, %g] m",
                       c.y, h->cg_y[0], h->cg_y[1]);
    }
    return JT_OK;
}

jt_status jt_heli_mass_props(const jt_heli *h, int released, jt_mass_props *out, jt_error *err)
{
    if (released < -1 || released >= h->n_stores) {
        return h->n_stores == 0
                   ? jt_fail(err, JT_ERR_INPUT, "", 0, "release",
                             "the helicopter carries no store to release (store %d): expected "
                             "-1, nothing released",
                             released)
                   : jt_fail(err, JT_ERR_INPUT, "", 0, "release",
                             "expected a released store from 0 to %d of those carried (or -1: "
                             "none), found %d",
                             h->n_stores - 1, released);
    }
    /* the data set's tensor about its c.g. (the reference point); ixz is the product integral */
    jt_mat3 i_ref = {{{h->ixx, 0, -h->ixz}, {0, h->iyy, 0}, {-h->ixz, 0, h->izz}}};
    double m = h->mass;
    jt_vec3 moment = {0, 0, 0}; /* sum m_i r_i */
    for (int i = 0; i < h->n_stores; i++) {
        const jt_heli_store *s = &h->stores[i];
        if (i != released) {
            m += s->mass;
            moment = jt_vec3_add(moment, jt_vec3_scale(s->cg_heli, s->mass));
            i_ref = mat3_axpy(mat3_axpy(i_ref, 1, s->inertia_heli), 1,
                              point_inertia(s->mass, s->cg_heli));
        }
    }
    jt_vec3 cg = jt_vec3_scale(moment, 1.0 / m); /* exactly 0 with nothing carried */
    *out = (jt_mass_props){
        .mass = m, .cg_body = cg, .inertia_body = mat3_axpy(i_ref, -1, point_inertia(m, cg))};
    jt_error why = {0};
    if (jt_mass_props_check(out, &why) != JT_OK) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "release",
                       "the helicopter with its stores is no rigid body (%s: %s)", why.field,
                       why.message);
    }
    return JT_OK;
}
