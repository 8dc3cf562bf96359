/* One state's work, pure functions of their inputs (safe on any thread or rank): phase A flies
 * the drop and packs its columns; phase B checks the meshes along the stored relative motion. */
#define _POSIX_C_SOURCE 200809L
#include "envelope/env_compute.h"
#include "jettison/store.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void failure(char *reason, size_t size, const jt_error *e)
{
    if (e->field[0] != '\0') {
        snprintf(reason, size, "%.100s: %.400s", e->field, e->message);
    } else {
        snprintf(reason, size, "%s", e->message);
    }
}

/* A failure of the state itself (no trim, a diverging flight) is its result; running out of
 * memory is the run's. */
static bool fatal(jt_status st) { return st == JT_ERR_NOMEM || st == JT_ERR_INTERNAL; }

static void put3(double *col, int n, int k, int first, jt_vec3 v)
{
    col[(size_t)first * n + k] = v.x;
    col[(size_t)(first + 1) * n + k] = v.y;
    col[(size_t)(first + 2) * n + k] = v.z;
}

static void put4(double *col, int n, int k, int first, jt_quat q)
{
    col[(size_t)first * n + k] = q.w;
    col[(size_t)(first + 1) * n + k] = q.x;
    col[(size_t)(first + 2) * n + k] = q.y;
    col[(size_t)(first + 3) * n + k] = q.z;
}

static void put_sample(double *col, int n, int k, int first, const jt_traj_sample *s)
{
    put3(col, n, k, first, s->pos_ned);
    put3(col, n, k, first + 3, s->vel_ned);
    put3(col, n, k, first + 6, s->acc_ned);
    put4(col, n, k, first + 9, s->q_ned_from_body);
    put3(col, n, k, first + 13, s->omega_body);
    put3(col, n, k, first + 16, s->omega_dot_body);
}

/* The relative motion's sample in the same layout (ENV_REL_*). */
static void put_rel_sample(double *col, int n, int k, const jt_rel_sample *s)
{
    put3(col, n, k, ENV_REL_POS, s->pos_heli);
    put3(col, n, k, ENV_REL_VEL, s->vel_heli);
    put3(col, n, k, ENV_REL_ACC, s->acc_heli);
    put4(col, n, k, ENV_REL_Q, s->q_heli_from_store);
    put3(col, n, k, ENV_REL_OMEGA, s->omega_store);
    put3(col, n, k, ENV_REL_OMEGA_DOT, s->omega_dot_store);
}

static jt_status pack_columns(const jt_drop_case *c, const jt_drop_result *r,
                              const jt_rel_motion *rel, env_traj_rec *rec, jt_error *err)
{
    int n = r->store.n;
    double *col = malloc(sizeof *col * (size_t)n * ENV_COLUMNS);
    if (col == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %d samples", n);
    }
    for (int k = 0; k < n; k++) {
        const jt_traj_sample *s = &r->store.samples[k];
        jt_vec3 heli_pos;
        jt_quat heli_q;
        jt_drop_heli_pose(c, r, s->t, &heli_pos, &heli_q);
        col[(size_t)ENV_TIME * n + k] = s->t;
        put_sample(col, n, k, ENV_STORE_POS, s);
        put3(col, n, k, ENV_HELI_POS, heli_pos);
        put4(col, n, k, ENV_HELI_Q, heli_q);
        double beta[3];
        jt_drop_flapping(c, r, s->t, beta);
        for (int i = 0; i < 3; i++) {
            col[(size_t)(ENV_HELI_FLAP + i) * n + k] = beta[i];
        }
        put_rel_sample(col, n, k, &rel->samples[k]);
    }
    jt_status st = jt_env_pack(col, (size_t)n * ENV_COLUMNS, &rec->data, &rec->size, err);
    free(col);
    rec->n = n;
    return st;
}

static void put_trim(env_traj_rec *rec, const jt_trim *t)
{
    const double v[ENV_TRIM_VALUES] = {t->x.theta,   t->x.phi,     t->x.theta0, t->x.theta1s,
                                       t->x.theta1c, t->x.theta0t, t->psi};
    memcpy(rec->trim, v, sizeof v);
}

static void put_cover(env_traj_rec *rec, const jt_drop_coverage *c)
{
    bool met = c->gap_deg >= 0, dv = c->has_dv && c->dv_gap_deg >= 0;
    const double v[ENV_COVER_VALUES] = {met ? c->gap_deg : NAN,     met ? c->t : NAN,
                                        met ? c->alpha_deg : NAN,   met ? c->beta_deg : NAN,
                                        dv ? c->dv_gap_deg : NAN,   dv ? c->dv_alpha_deg : NAN,
                                        dv ? c->dv_beta_deg : NAN};
    memcpy(rec->cover, v, sizeof v);
}

static void put_separation(env_traj_rec *rec, const jt_drop_result *r)
{
    const jt_drop_separation *s = &r->separation;
    const double nan = NAN;
    const double v[ENV_SEP_VALUES] = {s->reached ? s->t : nan, s->vel_heli.x, s->vel_heli.y,
                                      s->vel_heli.z, s->omega_store.x, s->omega_store.y,
                                      s->omega_store.z};
    for (int i = 0; i < ENV_SEP_VALUES; i++) {
        rec->sep[i] = s->reached ? v[i] : nan;
    }
    rec->left = r->left;
}

/* The strip correction's slender-body range, after the trim's reasons */
static void put_strip_validity(env_traj_rec *rec, const jt_drop_case *c, const jt_drop_result *r)
{
    if (jt_drop_strip_angle(c, r, NULL) > JT_STRIP_SLENDER_DEG) {
        size_t k = strlen(rec->validity);
        snprintf(rec->validity + k, sizeof rec->validity - k, "%s%s", k > 0 ? ", " : "",
                 JT_DROP_VALIDITY_STRIPS);
    }
}

/* The store mesh's vertices as points (store axes, from its reference point); NULL and 0
 * without a clearance case (the c.g. stands for the lowest point). */
static jt_status store_points(const jt_clear_case *cc, jt_vec3 **out, int *n, jt_error *err)
{
    const jt_mesh *m = cc != NULL ? jt_clear_case_store(cc) : NULL;
    *out = NULL;
    *n = m != NULL ? jt_mesh_vertex_count(m) : 0;
    if (*n == 0) {
        return JT_OK;
    }
    const double *xyz = jt_mesh_vertices(m);
    *out = malloc(sizeof **out * (size_t)*n);
    if (*out == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %d store vertices", *n);
    }
    for (int i = 0; i < *n; i++) {
        (*out)[i] = (jt_vec3){xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
    }
    return JT_OK;
}

/* The helicopter over the store's flight, at its samples, never at the ground (a descent near
 * it can reach it before the store is clear). */
static jt_status ground_along_flight(const jt_drop_case *c, const jt_clear_case *cc,
                                     const jt_drop_result *r, jt_error *e)
{
    int n = r->store.n;
    double *t = malloc(sizeof *t * (size_t)(n > 0 ? n : 1));
    jt_vec3 *pos = malloc(sizeof *pos * (size_t)(n > 0 ? n : 1));
    jt_quat *att = malloc(sizeof *att * (size_t)(n > 0 ? n : 1));
    jt_status st = t != NULL && pos != NULL && att != NULL
                       ? JT_OK
                       : jt_fail(e, JT_ERR_NOMEM, "", 0, "", "no memory for %d poses", n);
    for (int k = 0; st == JT_OK && k < n; k++) {
        t[k] = r->store.samples[k].t;
        jt_drop_heli_pose(c, r, t[k], &pos[k], &att[k]);
    }
    st = st == JT_OK ? jt_clear_ground_track(jt_clear_case_helicopter(cc), n, t, pos, att,
                                             r->ground_z_ned, e)
                     : st;
    free(t);
    free(pos);
    free(att);
    return st;
}

/* The landing (NaN when it did not) and, with the helicopter's mesh, the ground below it at
 * the trimmed attitude and along the flight: a ground it reaches is the state's input error. */
static jt_status put_ground(env_traj_rec *rec, const jt_drop_case *c, const jt_clear_case *cc,
                            const jt_trim_query *q, const jt_drop_result *r, jt_error *e)
{
    bool landed = q->ground && r->landed;
    rec->ground[0] = landed ? r->t_ground : NAN;
    rec->ground[1] = landed ? r->ground_pos_ned.x : NAN;
    rec->ground[2] = landed ? r->ground_pos_ned.y : NAN;
    if (!q->ground || cc == NULL || jt_clear_case_helicopter(cc) == NULL) {
        return JT_OK;
    }
    jt_vec3 pos;
    jt_quat att;
    jt_drop_heli_pose(c, r, 0.0, &pos, &att);
    jt_status st = jt_clear_ground_check(jt_clear_case_helicopter(cc), att, q->height, e);
    return st == JT_OK ? ground_along_flight(c, cc, r, e) : st;
}

jt_status env_compute_traj(const jt_drop_case *c, const jt_danger_volume *horizon,
                           const jt_clear_case *cc, const jt_trim_query *q, env_traj_rec *rec,
                           jt_error *err)
{
    return env_compute_traj_trimmed(c, NULL, horizon, cc, q, rec, err);
}

jt_status env_compute_traj_trimmed(const jt_drop_case *c, const jt_trim *trim,
                                   const jt_danger_volume *horizon, const jt_clear_case *cc,
                                   const jt_trim_query *q, env_traj_rec *rec, jt_error *err)
{
    jt_drop_result r;
    jt_rel_motion rel = {0};
    jt_error e = {0};
    jt_vec3 *points = NULL;
    int n_points = 0;
    jt_status st = q->ground ? store_points(cc, &points, &n_points, &e) : JT_OK;
    st = st == JT_OK ? jt_drop_run_trimmed(c, q, trim, horizon, points, n_points, &r, &e) : st;
    free(points);
    rec->validity[0] = '\0';
    for (int k = 0; k < 3; k++) {
        rec->ground[k] = NAN;
    }
    if (st == JT_OK && (st = put_ground(rec, c, cc, q, &r, &e)) != JT_OK) {
        jt_drop_result_free(&r);
    } else if (st == JT_OK) {
        put_trim(rec, &r.trim);
        (void)jt_validity_format(r.trim.validity, rec->validity, sizeof rec->validity);
        put_strip_validity(rec, c, &r);
        put_separation(rec, &r);
        jt_drop_coverage cov;
        jt_drop_coverage_check(c, &r, &cov);
        put_cover(rec, &cov);
        st = jt_drop_relative_motion(c, &r, &rel, &e);
        st = st == JT_OK ? pack_columns(c, &r, &rel, rec, &e) : st;
        jt_rel_motion_free(&rel);
        jt_drop_result_free(&r);
    }
    if (st != JT_OK && fatal(st)) {
        *err = e;
        return st;
    }
    rec->status = st == JT_OK ? 0 : 1;
    if (st != JT_OK) {
        for (int i = 0; i < ENV_TRIM_VALUES; i++) {
            rec->trim[i] = NAN;
        }
        for (int i = 0; i < ENV_COVER_VALUES; i++) {
            rec->cover[i] = NAN;
        }
        for (int i = 0; i < ENV_SEP_VALUES; i++) {
            rec->sep[i] = NAN;
        }
        failure(rec->reason, sizeof rec->reason, &e);
    }
    return JT_OK;
}

void env_traj_rec_free(env_traj_rec *rec)
{
    free(rec->data);
    rec->data = NULL;
}

/* ---- phase B ------------------------------------------------------------------------------- */

static jt_vec3 get3(const double *col, int n, int k, int first)
{
    return (jt_vec3){col[(size_t)first * n + k], col[(size_t)(first + 1) * n + k],
                     col[(size_t)(first + 2) * n + k]};
}

static jt_quat get4(const double *col, int n, int k, int first)
{
    return (jt_quat){col[(size_t)first * n + k], col[(size_t)(first + 1) * n + k],
                     col[(size_t)(first + 2) * n + k], col[(size_t)(first + 3) * n + k]};
}

jt_status env_columns_to_rel(const double *col, int n, jt_rel_motion *out, jt_error *err)
{
    *out = (jt_rel_motion){0};
    out->samples = calloc((size_t)(n > 0 ? n : 1), sizeof *out->samples);
    if (out->samples == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %d samples", n);
    }
    out->n = n;
    for (int k = 0; k < n; k++) {
        out->samples[k] = (jt_rel_sample){
            .t = col[(size_t)ENV_TIME * n + k],
            .pos_heli = get3(col, n, k, ENV_REL_POS),
            .vel_heli = get3(col, n, k, ENV_REL_VEL),
            .acc_heli = get3(col, n, k, ENV_REL_ACC),
            .q_heli_from_store = get4(col, n, k, ENV_REL_Q),
            .omega_store = get3(col, n, k, ENV_REL_OMEGA),
            .omega_dot_store = get3(col, n, k, ENV_REL_OMEGA_DOT),
        };
    }
    return JT_OK;
}

static void part_name(const jt_mesh *m, int part, char *out, size_t size)
{
    const jt_mesh_part *p = part >= 0 && part < jt_mesh_part_count(m) ? jt_mesh_get_part(m, part)
                                                                      : NULL;
    snprintf(out, size, "%s", p != NULL ? p->name : "");
}

static void fill_contact(const jt_mesh *h, const jt_mesh *s, const jt_clear_traj_result *r,
                         const jt_rel_motion *motion, env_clear_rec *rec)
{
    rec->t_contact = r->contact.t;
    rec->recontact = r->recontact;
    rec->energy_seed = r->energy_seed;
    rec->energy_normal = r->energy_normal;
    rec->normal_speed = r->normal_speed;
    part_name(h, r->contact.part_a, rec->contact_part_heli, sizeof rec->contact_part_heli);
    part_name(s, r->contact.part_b, rec->contact_part_store, sizeof rec->contact_part_store);
    jt_pose p = jt_clear_motion_pose(motion, (jt_vec3){0, 0, 0}, r->contact.t); /* the c.g. */
    const double v[9] = {p.pos.x, p.pos.y, p.pos.z,
                         r->contact_vel_rel.x, r->contact_vel_rel.y, r->contact_vel_rel.z,
                         r->contact_omega_rel.x, r->contact_omega_rel.y, r->contact_omega_rel.z};
    memcpy(rec->contact_state, v, sizeof v);
}

static double finite_or_nan(double v) { return isfinite(v) ? v : NAN; }

static void fill_clear(const jt_clear_case *cc, const jt_clear_traj_result *r,
                       const jt_rel_motion *motion, env_clear_rec *rec)
{
    const jt_mesh *h = jt_clear_case_helicopter(cc), *s = jt_clear_case_store(cc);
    snprintf(rec->result, sizeof rec->result, "%s", jt_clear_verdict_name(r->verdict));
    rec->t_separation = finite_or_nan(r->t_separation);
    rec->t_clear = r->left ? r->t_clear : NAN;
    rec->min_distance = finite_or_nan(r->min.distance);
    rec->t_min = r->min.t;
    rec->min_bound = finite_or_nan(r->min_bound);
    part_name(h, r->min.part_a, rec->min_part_heli, sizeof rec->min_part_heli);
    part_name(s, r->min.part_b, rec->min_part_store, sizeof rec->min_part_store);
    rec->d_pass = r->passed ? r->pass.distance : NAN;
    rec->t_pass = r->passed ? r->pass.t : NAN;
    part_name(h, r->passed ? r->pass.part_a : -1, rec->pass_part_heli, sizeof rec->pass_part_heli);
    part_name(s, r->passed ? r->pass.part_b : -1, rec->pass_part_store,
              sizeof rec->pass_part_store);
    rec->carriage_distance = finite_or_nan(r->carriage.distance);
    part_name(h, r->carriage.part_a, rec->carriage_part, sizeof rec->carriage_part);
    rec->t_margin = r->margin_violated ? r->margin.t : NAN;
    part_name(h, r->margin_violated ? r->margin.part_a : -1, rec->margin_part,
              sizeof rec->margin_part);
    rec->t_contact = rec->energy_seed = rec->energy_normal = rec->normal_speed = NAN;
    for (int i = 0; i < 9; i++) {
        rec->contact_state[i] = NAN;
    }
    rec->checks = r->checks;
    if (r->collision) {
        fill_contact(h, s, r, motion, rec);
    }
}

/* t, the distance held to, then each part's when kept: (2 + parts) x n. */
static jt_status pack_history(const jt_clear_traj_result *r, env_clear_rec *rec, jt_error *err)
{
    rec->n_history = r->n_history;
    rec->n_history_parts = r->history_part_d != NULL ? r->n_parts : 0;
    if (r->n_history == 0) {
        return JT_OK;
    }
    size_t n = (size_t)r->n_history, k = 2 + (size_t)rec->n_history_parts;
    double *v = malloc(sizeof *v * k * n);
    if (v == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for the distance history");
    }
    memcpy(v, r->history_t, sizeof *v * n);
    memcpy(v + n, r->history_d, sizeof *v * n);
    if (rec->n_history_parts > 0) {
        memcpy(v + 2 * n, r->history_part_d, sizeof *v * n * (size_t)rec->n_history_parts);
    }
    jt_status st = jt_env_pack(v, k * n, &rec->history, &rec->history_size, err);
    free(v);
    return st;
}

static double sample_interval(const jt_rel_motion *m)
{
    return m->n > 1 ? (m->samples[m->n - 1].t - m->samples[0].t) / (m->n - 1) : 0.0;
}

static jt_status check_motion(const jt_drop_case *dc, const jt_clear_case *cc, const jt_mesh *rotor,
                              const jt_rel_motion *motion, double t_separation, bool history,
                              env_clear_rec *rec, jt_error *e)
{
    jt_mass_props store = jt_drop_store_mass(dc);
    jt_clear_traj_opts o = jt_clear_case_opts(cc, &store, sample_interval(motion), t_separation);
    o.keep_history = o.keep_history && history;
    o.keep_part_history = o.keep_part_history && history;
    jt_clear_traj_result r = {0};
    jt_status st = jt_envelope_clear_motion(cc, rotor, motion, &o, &r, e);
    if (st == JT_OK) {
        fill_clear(cc, &r, motion, rec);
        st = pack_history(&r, rec, e);
    }
    jt_clear_traj_result_free(&r);
    return st;
}

/* The main rotor part (clearance.main_rotor) of one state, flapped as the stored flight's
 * flapping says over all its samples, as a mesh of its own; *own NULL without one. */
static jt_status state_mesh(const jt_drop_case *dc, const jt_clear_case *cc, const double *col,
                            int n, jt_mesh **own, jt_error *e)
{
    *own = NULL;
    if (jt_clear_case_rotor(cc) == NULL) {
        return JT_OK;
    }
    double(*beta)[3] = malloc(sizeof *beta * (size_t)(n > 0 ? n : 1));
    if (beta == NULL) {
        return jt_fail(e, JT_ERR_NOMEM, "", 0, "", "no memory for %d samples", n);
    }
    for (int k = 0; k < n; k++) {
        for (int i = 0; i < 3; i++) {
            beta[k][i] = col[(size_t)(ENV_HELI_FLAP + i) * n + k];
        }
    }
    jt_status st = jt_envelope_rotor_mesh(dc, cc, (const double(*)[3])beta, n, own, e);
    free(beta);
    return st;
}


jt_status env_compute_clear(const jt_drop_case *dc, const jt_clear_case *cc,
                            const unsigned char *blob, size_t size, int n, double t_separation,
                            bool history, env_clear_rec *rec, jt_error *err)
{
    double *col = NULL;
    size_t count = 0;
    jt_rel_motion motion = {0};
    jt_error e = {0};
    jt_mesh *heli = NULL;
    jt_status st = jt_env_unpack(blob, size, (size_t)n * ENV_COLUMNS, &col, &count, &e);
    st = st == JT_OK ? env_columns_to_rel(col, n, &motion, &e) : st;
    st = st == JT_OK ? state_mesh(dc, cc, col, n, &heli, &e) : st;
    free(col);
    st = st == JT_OK ? check_motion(dc, cc, heli, &motion, t_separation, history, rec, &e) : st;
    jt_mesh_destroy(heli);
    jt_rel_motion_free(&motion);
    if (st != JT_OK && fatal(st)) {
        *err = e;
        return st;
    }
    rec->status = st == JT_OK ? 0 : 1;
    if (st != JT_OK) {
        snprintf(rec->result, sizeof rec->result, "failed");
        failure(rec->reason, sizeof rec->reason, &e);
    }
    return JT_OK;
}

void env_clear_rec_free(env_clear_rec *rec)
{
    free(rec->history);
    rec->history = NULL;
}
