/* The air the store meets (include/jettison/drop.h, jt_drop_inflow): the still air, the main
 * rotor's downwash and the fuselage's fading gust, in helicopter axes from the store's position
 * relative to the helicopter; what its forces, the polars' coverage and the outputs look up. */
#include "jettison/airflow.h"

#include "trajectory/drop_impl.h"

#include <math.h>

/* The wake with its hub's height above the ground for the helicopter at heli_pos_ned with
 * attitude ned_from_heli: the ground stays where it was at the release, the helicopter moves. */
static jt_rotor_wake wake_over_ground(const drop_ctx *x, jt_vec3 heli_pos_ned,
                                      jt_mat3 ned_from_heli)
{
    jt_rotor_wake w = x->wake;
    if (x->r->ground) {
        jt_vec3 hub_ned = jt_vec3_add(heli_pos_ned, jt_mat3_apply(ned_from_heli, w.hub_heli));
        w.hub_height = x->r->ground_z_ned - hub_ned.z;
        w.hub_height = w.hub_height > 0 ? w.hub_height : 1e-9; /* the hub at the ground: all of
                                                                 the wake is below it */
    }
    return w;
}

/* The downwash of wake and the fuselage's gust at p_heli (heli axes), a point of the store
 * carried at carried_heli: the polar's gust fades as that point moves away from where it was
 * carried (for the c.g. the mount); the panel method's is its field at p_heli for the air met at
 * the mount. */
static jt_vec3 local_wind_heli(const drop_ctx *x, const jt_rotor_wake *wake, jt_vec3 p_heli,
                               jt_vec3 carried_heli)
{
    jt_vec3 w = {0, 0, 0};
    if (x->has_wake) {
        w = jt_rotor_wake_velocity(wake, p_heli);
    }
    if (x->c->field != NULL) {
        jt_mat3 dist; /* 0 inside the body: jt_drop_field_defined marks such a flight */
        (void)jt_drop_field_at(x->c, p_heli, &dist);
        return jt_vec3_add(w, jt_vec3_scale(jt_mat3_apply(dist, x->u_mount_heli), x->c->dv_scale));
    }
    double s = jt_vec3_dist(p_heli, carried_heli);
    double fade = jt_fade(x->c->fade, x->c->fade_length, s) * x->c->dv_scale;
    return jt_vec3_add(w, jt_vec3_scale(x->gust_at_mount_heli, fade));
}

static jt_vec3 local_wind_ned(const drop_ctx *x, jt_vec3 heli_pos_ned, jt_mat3 ned_from_heli,
                              jt_vec3 p_heli)
{
    jt_rotor_wake wake = wake_over_ground(x, heli_pos_ned, ned_from_heli);
    return jt_mat3_apply(ned_from_heli, local_wind_heli(x, &wake, p_heli, x->c->mount_heli));
}

/* The air's velocity at each strip station minus at the c.g. (store axes): the wind field
 * moves with the helicopter, so only where the stations are in it matters; the fuselage's gust
 * is as even along the store on its mount as the polar's single value says, and fades at each
 * station with how far that station has moved. */
void jt_drop_strip_winds(const drop_ctx *x, double t, jt_vec3 p_heli, jt_mat3 heli_from_store,
                         jt_vec3 *dwind_store)
{
    const jt_drop_case *c = x->c;
    const jt_store_strips *s = &c->strips;
    jt_mat3 store_from_heli = jt_mat3_transpose(heli_from_store);
    jt_rotor_wake wake = x->wake;
    if (x->r->ground) { /* the helicopter's height above the ground at t */
        jt_vec3 heli_pos_ned;
        jt_quat heli_q;
        jt_drop_heli_pose(c, x->r, t, &heli_pos_ned, &heli_q);
        wake = wake_over_ground(x, heli_pos_ned, jt_quat_to_mat3(heli_q));
    }
    jt_vec3 w_cg = local_wind_heli(x, &wake, p_heli, c->mount_heli);
    for (int j = 0; j < jt_store_strip_count(s); j++) {
        jt_vec3 r = jt_store_strip_point(s, j);
        jt_vec3 at = jt_vec3_add(p_heli, jt_mat3_apply(heli_from_store, r));
        jt_vec3 carried = jt_vec3_add(c->mount_heli, jt_mat3_apply(c->heli_from_mount, r));
        jt_vec3 w = local_wind_heli(x, &wake, at, carried);
        dwind_store[j] = jt_mat3_apply(store_from_heli, jt_vec3_sub(w, w_cg));
    }
}

/* The store's velocity relative to the local air (store axes) at time t, and where it is in
 * helicopter axes (p_heli): what its polar is looked up at. */
jt_vec3 jt_drop_store_air_velocity(const drop_ctx *x, double t, jt_vec3 pos_ned, jt_vec3 vel_ned,
                                   jt_quat q_ned_from_store, jt_vec3 *p_heli,
                                   jt_mat3 *heli_from_store)
{
    jt_vec3 heli_pos_ned;
    jt_quat heli_q;
    jt_drop_heli_pose(x->c, x->r, t, &heli_pos_ned, &heli_q);
    jt_mat3 ned_from_heli = jt_quat_to_mat3(heli_q),
            heli_from_ned = jt_mat3_transpose(ned_from_heli);
    *p_heli = jt_mat3_apply(heli_from_ned, jt_vec3_sub(pos_ned, heli_pos_ned));
    jt_mat3 ned_from_store = jt_quat_to_mat3(q_ned_from_store);
    *heli_from_store = jt_mat3_mul(heli_from_ned, ned_from_store);
    jt_mat3 store_from_ned = jt_mat3_transpose(ned_from_store);
    jt_vec3 v_air_ned =
        jt_vec3_sub(vel_ned, local_wind_ned(x, heli_pos_ned, ned_from_heli, *p_heli));
    return jt_mat3_apply(store_from_ned, v_air_ned);
}

/* The air's velocity relative to the helicopter at the mount (heli axes): the freestream and
 * the downwash, what the difference-vector polar is looked up at. */
jt_vec3 jt_drop_air_at_mount_heli(const jt_drop_case *c, const jt_trim *tr, const drop_ctx *x)
{
    /* the mount's own motion in a manoeuvre: v + omega x r */
    jt_vec3 v_mount = jt_vec3_add(tr->v_heli, jt_vec3_cross(tr->omega_heli, c->mount_heli));
    jt_vec3 u = jt_vec3_scale(v_mount, -1.0);
    if (!x->has_wake) {
        return u;
    }
    jt_mat3 ned_from_heli = jt_quat_to_mat3(jt_quat_from_euler321(tr->psi, tr->x.theta, tr->x.phi));
    jt_rotor_wake wake = wake_over_ground(x, (jt_vec3){0, 0, 0}, ned_from_heli);
    return jt_vec3_add(u, jt_rotor_wake_velocity(&wake, c->mount_heli));
}

void jt_drop_airflow_setup(const jt_drop_case *c, const jt_trim *tr, drop_ctx *x)
{
    jt_vec3 u_air_heli = jt_vec3_scale(tr->v_heli, -1.0);
    x->has_wake = c->downwash && c->has_rotor && tr->v_i > 0;
    if (x->has_wake) {
        jt_vec3 normal = {sin(c->rotor_tilt), 0, -cos(c->rotor_tilt)};
        x->wake = jt_rotor_wake_make(c->rotor_hub_heli, normal, c->rotor_radius,
                                     tr->v_i * c->downwash_scale, tr->chi, u_air_heli);
    }
    if (c->dv_polar != NULL) {
        x->gust_at_mount_heli =
            jt_fuselage_gust(c->dv_polar, jt_drop_air_at_mount_heli(c, tr, x), 1.0);
    }
    if (c->field != NULL) {
        x->u_mount_heli = jt_drop_air_at_mount_heli(c, tr, x);
    }
}

bool jt_drop_field_at(const jt_drop_case *c, jt_vec3 p_heli, jt_mat3 *w)
{
    if (jt_panel_field_tabulated(c->field, p_heli)) {
        return jt_panel_field_at(c->field, p_heli, w);
    }
    return jt_panel_field_at(c->field_far, p_heli, w); /* its table, or the direct sum */
}

bool jt_drop_field_defined(const drop_ctx *x, const jt_traj_sample *s)
{
    if (x->c->field == NULL) {
        return true;
    }
    jt_vec3 p_heli;
    jt_mat3 heli_from_store, w;
    (void)jt_drop_store_air_velocity(x, s->t, s->pos_ned, s->vel_ned, s->q_ned_from_body, &p_heli,
                                     &heli_from_store);
    bool ok = jt_drop_field_at(x->c, p_heli, &w);
    const jt_store_strips *st = &x->c->strips;
    for (int j = 0; ok && j < jt_store_strip_count(st); j++) {
        jt_vec3 r = jt_store_strip_point(st, j);
        jt_vec3 at = jt_vec3_add(p_heli, jt_mat3_apply(heli_from_store, r));
        ok = jt_drop_field_at(x->c, at, &w);
    }
    return ok;
}

/* ---- the inflow met ---- */

/* The airflow of a flown result: what jt_drop_run set up for its forces, from the trim. */
void jt_drop_airflow_of(const jt_drop_case *c, const jt_drop_result *r, drop_ctx *x)
{
    *x = (drop_ctx){.c = c, .r = r};
    jt_drop_airflow_setup(c, &r->trim, x);
}

jt_drop_inflow jt_drop_inflow_of(const drop_ctx *x, const jt_traj_sample *s)
{
    jt_vec3 p_heli;
    jt_drop_inflow in = {.t = s->t};
    jt_mat3 heli_from_store;
    in.v_air_store = jt_drop_store_air_velocity(x, s->t, s->pos_ned, s->vel_ned, s->q_ned_from_body,
                                                &p_heli, &heli_from_store);
    in.airspeed = jt_vec3_norm(in.v_air_store);
    jt_dir_to_angles_deg(in.v_air_store, &in.alpha_deg, &in.beta_deg);
    return in;
}

jt_drop_inflow jt_drop_inflow_at(const jt_drop_case *c, const jt_drop_result *r, int k)
{
    drop_ctx x;
    jt_drop_airflow_of(c, r, &x);
    return jt_drop_inflow_of(&x, &r->store.samples[k]);
}
