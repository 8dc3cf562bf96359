/* Loading an envelope: the case, its series, and each series' drop and clearance cases built
 * from the case merged with the series' overrides. Series whose relevant sections hash alike
 * share one loaded case, so a 200k-triangle helicopter is read and its trees built once. */
#define _XOPEN_SOURCE 700 /* realpath */
#include "envelope/env_case.h"
#include "envelope/env_compute.h"

#include "jettison/config.h"

#include "core/util.h"

#include <errno.h>
#include <limits.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const CLEAR_SECTIONS[] = {"clearance", "store", "simulation"};

static jt_status merge_override(jt_envelope *e, env_series *s, jt_error *err)
{
    static const char *const skip[] = {"envelope", NULL};
    if (s->override == NULL) {
        return JT_OK;
    }
    if (jt_cfg_node_kind(s->override) != JT_CFG_MAP) {
        return jt_cfg_fail(s->override, err, "expected a map of case settings to override");
    }
    if (jt_cfg_get(s->override, "envelope") != NULL) {
        return jt_cfg_fail(jt_cfg_get(s->override, "envelope"), err,
                           "a series cannot override the envelope itself");
    }
    return jt_cfg_merge(e->cfg, s->override, skip, &s->cfg, err);
}

/* The first earlier series whose hash (at offset within env_series) matches, or -1. */
static int same_as_earlier(const jt_envelope *e, int s, size_t offset)
{
    const char *mine = (const char *)&e->series[s] + offset;
    for (int j = 0; j < s; j++) {
        if (strcmp((const char *)&e->series[j] + offset, mine) == 0) {
            return j;
        }
    }
    return -1;
}

/* The other helicopter's file hash ("" for the case's own). */
static jt_status other_hash(jt_envelope *e, char hex[65], jt_error *err)
{
    hex[0] = '\0';
    return e->helicopter[0] != '\0' ? env_path_hash(&e->inputs, e->helicopter, hex, err) : JT_OK;
}

static jt_status load_drop(jt_envelope *e, int i, const jt_units *u, jt_error *err)
{
    env_series *s = &e->series[i];
    jt_status st = env_sim_hash(&e->inputs, env_series_cfg(e, i), s->drop_hash, err);
    int j = st == JT_OK ? same_as_earlier(e, i, offsetof(env_series, drop_hash)) : -1;
    if (st != JT_OK || j >= 0) {
        s->drop = j >= 0 ? e->series[j].drop : NULL;
        return st;
    }
    s->own_drop = true;
    return jt_drop_case_load_cfg(env_series_cfg(e, i), u, &s->drop, err);
}

static jt_status load_clear(jt_envelope *e, int i, const jt_envelope_opts *o, const jt_units *u,
                            jt_error *err)
{
    env_series *s = &e->series[i];
    char extra[65];
    jt_status st = other_hash(e, extra, err);
    s->needs_danger = jt_cfg_get(jt_cfg_root(env_series_cfg(e, i)), "clearance") != NULL;
    st = st == JT_OK ? env_sections_hash(&e->inputs, env_series_cfg(e, i), CLEAR_SECTIONS, 3,
                                         extra, s->clear_hash, err)
                     : st;
    int j = st == JT_OK ? same_as_earlier(e, i, offsetof(env_series, clear_hash)) : -1;
    if (st != JT_OK || !o->load_clearance) {
        return st;
    }
    if (j >= 0) {
        s->clear = e->series[j].clear;
        return JT_OK;
    }
    s->own_clear = true;
    st = jt_clear_case_load_cfg(env_series_cfg(e, i), o->helicopter, u, o->sink, &s->clear, err);
    /* a mesh file that cannot be read: said at the entry of clearance: that names it */
    return st == JT_OK ? st : jt_cfg_locate_file(env_series_cfg(e, i), err);
}

/* With another helicopter the trajectories are still the case's own (so that they are reused):
 * its own helicopter's danger volume, from an earlier series of the same clearance, or its
 * meshes loaded for it. */
static jt_status own_danger(jt_envelope *e, int i, const jt_units *u, jt_error *err)
{
    env_series *s = &e->series[i];
    jt_status st = env_sections_hash(&e->inputs, env_series_cfg(e, i), CLEAR_SECTIONS, 3, NULL,
                                     s->own_clear_hash, err);
    for (int j = 0; j < i && st == JT_OK; j++) {
        if (e->series[j].has_danger && strcmp(e->series[j].own_clear_hash, s->own_clear_hash) == 0) {
            s->danger = e->series[j].danger;
            return JT_OK;
        }
    }
    jt_clear_case *own = NULL;
    st = st == JT_OK ? jt_clear_case_load_cfg(env_series_cfg(e, i), NULL, u, NULL, &own, err) : st;
    st = st == JT_OK ? st : jt_cfg_locate_file(env_series_cfg(e, i), err);
    st = st == JT_OK ? env_danger_of(s->drop, own, &s->danger, err) : st;
    jt_clear_case_destroy(own);
    return st;
}

/* The danger volume that ends the series' flights, from its meshes and margins and its store's
 * c.g. (the drop case's), and the key of its trajectories. Without the meshes loaded (a reader
 * of a run) the key is not known: the states' stored keys are used. */
static jt_status set_danger(jt_envelope *e, int i, const jt_units *u, jt_error *err)
{
    env_series *s = &e->series[i];
    jt_status st = JT_OK;
    if (s->clear != NULL && e->helicopter[0] == '\0') {
        st = env_danger_of(s->drop, s->clear, &s->danger, err);
    } else if (s->clear != NULL) {
        st = own_danger(e, i, u, err);
    }
    s->has_danger = s->clear != NULL && st == JT_OK;
    env_traj_setup_hash(s->drop_hash, s->has_danger ? &s->danger : NULL, s->sim_hash);
    env_ground_hash(st == JT_OK ? s->clear : NULL, s->ground_hash);
    return st;
}

/* "main", or the other helicopter's own name: its file's base name without extension. */
static jt_status set_result_set(jt_envelope *e, const jt_envelope_opts *o, jt_error *err)
{
    const char *name = o->result_set;
    char stem[ENV_NAME_MAX] = "main";
    if (name == NULL && o->helicopter != NULL) {
        const char *b = strrchr(o->helicopter, '/');
        b = b != NULL ? b + 1 : o->helicopter;
        snprintf(stem, sizeof stem, "%.*s", (int)strcspn(b, "."), b);
        for (char *p = stem; *p != '\0'; p++) {
            bool ok = (*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') ||
                      (*p >= '0' && *p <= '9') || *p == '-' || *p == '_';
            *p = ok ? *p : '_';
        }
        name = stem[0] != '\0' ? stem : "other";
    }
    name = name != NULL ? name : "main";
    if (name[0] == '\0' || strlen(name) >= ENV_NAME_MAX || strchr(name, '/') != NULL ||
        name[0] == '.') {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "result set",
                       "'%s': expected a name of 1 to %d characters without '/'", name,
                       ENV_NAME_MAX - 1);
    }
    if (o->helicopter != NULL && strcmp(name, "main") == 0) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "result set",
                       "another helicopter's results cannot be named 'main' (the case's own)");
    }
    snprintf(e->result_set, sizeof e->result_set, "%s", name);
    return JT_OK;
}

/* The store on its mount, before the release, must not touch or lie inside a part that is
 * checked (a mount position in the wrong frame or units, a mesh in mm): every state would be a
 * collision at the release. The mount part and exempt parts are left out. For the case's own
 * helicopter an error at store.mount.position; for another geometry a warning. */
static jt_status check_mount(const jt_envelope *e, int i, const jt_envelope_opts *o,
                             jt_error *err)
{
    const env_series *s = &e->series[i];
    const jt_mesh *h = jt_clear_case_helicopter(s->clear), *b = jt_clear_case_store(s->clear);
    jt_mass_props m = jt_drop_store_mass(s->drop);
    jt_clear_traj_opts to = jt_clear_case_opts(s->clear, &m, 0, INFINITY);
    int np = jt_mesh_part_count(h);
    bool *skip = calloc((size_t)(np > 0 ? np : 1), sizeof *skip);
    if (skip == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, e->path, 0, "", "no memory");
    }
    for (int k = 0; k < np; k++) {
        skip[k] = (to.skip_a != NULL && to.skip_a[k]) || k == to.mount_part;
    }
    jt_vec3 cg;
    jt_pose pose;
    jt_drop_store_mount(s->drop, &cg, &pose.rot);
    pose.pos = jt_vec3_sub(cg, jt_mat3_apply(pose.rot, m.cg_body));
    jt_clear_opts q = jt_clear_opts_default();
    q.mode = JT_QUERY_COLLIDE;
    q.skip_a = skip;
    jt_clear_result r;
    jt_status st = jt_clear_query(h, b, &pose, &q, &r, err);
    free(skip);
    const jt_cfg_node *at = jt_cfg_get(
        jt_cfg_get(jt_cfg_get(jt_cfg_root(env_series_cfg(e, i)), "store"), "mount"), "position");
    if (st == JT_OK && !r.colliding) { /* on its mount, within the gap */
        return jt_clear_case_check_carriage(s->clear, &pose,
                                            jt_cfg_node_file(at)[0] ? jt_cfg_node_file(at)
                                                                    : e->path,
                                            jt_cfg_node_line(at), jt_cfg_node_column(at),
                                            o->sink, err);
    }
    if (st != JT_OK) {
        return st;
    }
    const jt_mesh_part *part = r.part_a >= 0 ? jt_mesh_get_part(h, r.part_a) : NULL;
    char rel[256], what[512];
    if (part == NULL) { /* contained the other way: the store's mesh holds the helicopter */
        snprintf(rel, sizeof rel, "encloses the helicopter's meshes");
    } else {
        snprintf(rel, sizeof rel, "%s the helicopter's part '%.100s', which is not the "
                 "clearance's mount part", r.contained ? "lies inside" : "touches or crosses",
                 part->name);
    }
    snprintf(what, sizeof what,
             "series %.64s: the store on its mount %s: check the mount position and attitude, "
             "the meshes' frames and units (a mesh in mm is 1000 times too large)",
             s->name, rel);
    if (o->helicopter != NULL) {
        jt_warn(o->sink, jt_cfg_node_file(at), jt_cfg_node_line(at), "store.mount.position", "%s",
                what);
        return JT_OK;
    }
    return jt_fail_col(err, JT_ERR_INPUT, jt_cfg_node_file(at)[0] ? jt_cfg_node_file(at) : e->path,
                       jt_cfg_node_line(at), jt_cfg_node_column(at), "store.mount.position", "%s",
                       what);
}

static jt_status load_all(jt_envelope *e, const jt_units *u, const jt_envelope_opts *o,
                          jt_error *err)
{
    jt_status st = set_result_set(e, o, err);
    if (st == JT_OK && o->helicopter != NULL &&
        jt_str_copy(e->helicopter, sizeof e->helicopter, o->helicopter, err) != JT_OK) {
        return JT_ERR_USAGE;
    }
    st = st == JT_OK ? jt_cfg_load(e->path, &e->cfg, err) : st;
    st = st == JT_OK ? env_parse_envelope(e, u, err) : st;
    for (int i = 0; i < e->n_series && st == JT_OK; i++) {
        st = merge_override(e, &e->series[i], err);
        st = st == JT_OK ? load_drop(e, i, u, err) : st;
        st = st == JT_OK ? load_clear(e, i, o, u, err) : st;
        st = st == JT_OK && e->series[i].clear != NULL ? check_mount(e, i, o, err) : st;
        st = st == JT_OK ? set_danger(e, i, u, err) : st;
        st = st == JT_OK ? env_samples_load(e, i, u, o->sink, err) : st;
    }
    return st;
}

jt_status jt_envelope_load(const char *case_path, const jt_units *u, const jt_envelope_opts *opts,
                           jt_envelope **out, jt_error *err)
{
    *out = NULL;
    jt_envelope_opts o = opts != NULL ? *opts : (jt_envelope_opts){.load_clearance = true};
    jt_envelope *e = calloc(1, sizeof *e);
    if (e == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, case_path, 0, "", "no memory");
    }
    jt_status st = jt_str_copy(e->path, sizeof e->path, case_path, err);
    if (st == JT_OK && realpath(case_path, e->real_path) == NULL) {
        st = jt_fail(err, JT_ERR_IO, case_path, 0, "", "cannot open the case file: %s",
                     JT_ERRNO_TEXT(errno));
    }
    if (st == JT_OK) {
        jt_path_dirname(e->real_path, e->inputs.case_dir, sizeof e->inputs.case_dir);
        e->inputs.sink = o.sink;
    }
    st = st == JT_OK ? load_all(e, u, &o, err) : st;
    if (st != JT_OK) {
        jt_envelope_destroy(e);
        return st;
    }
    *out = e;
    return JT_OK;
}

void jt_envelope_destroy(jt_envelope *e)
{
    if (e == NULL) {
        return;
    }
    for (int i = 0; i < e->n_series; i++) {
        env_samples_free(&e->series[i]);
        env_series_free(&e->series[i]);
    }
    free(e->series);
    jt_cfg_destroy(e->cfg);
    free(e);
}

const char *jt_envelope_path(const jt_envelope *e) { return e->path; }
int jt_envelope_series_count(const jt_envelope *e) { return e->n_series; }
const char *jt_envelope_series_name(const jt_envelope *e, int s) { return e->series[s].name; }
int jt_envelope_state_count(const jt_envelope *e, int s) { return e->series[s].n_states; }
const char *jt_envelope_result_set(const jt_envelope *e) { return e->result_set; }

jt_env_state jt_envelope_state(const jt_envelope *e, int s, int i)
{
    return (jt_env_state){.series = s, .index = i, .q = e->series[s].states[i]};
}

const jt_drop_case *jt_envelope_drop_case(const jt_envelope *e, int s)
{
    return e->series[s].drop;
}

const jt_clear_case *jt_envelope_clear_case(const jt_envelope *e, int s)
{
    return e->series[s].clear;
}

const jt_uq_spec *jt_envelope_uncertainty(const jt_envelope *e, int s)
{
    return e->series[s].uq;
}

/* ---- plan: trims (and flights) at the corners of each series' box ---------------------------- */

static void series_box(const env_series *s, double lo[5], double hi[5])
{
    for (int i = 0; i < s->n_states; i++) {
        const double v[5] = {s->states[i].V, s->states[i].R, s->states[i].S, s->states[i].dt,
                             s->states[i].altitude};
        for (int a = 0; a < 5; a++) {
            lo[a] = i == 0 || v[a] < lo[a] ? v[a] : lo[a];
            hi[a] = i == 0 || v[a] > hi[a] ? v[a] : hi[a];
        }
    }
}

/* The worst corner of a series for one polar's coverage, and how many corners exceed its limit. */
typedef struct corner_worst {
    int beyond;
    double gap;
    jt_trim_query q;
    jt_drop_coverage cov;
} corner_worst;

static void keep_worst(corner_worst *w, double gap, double limit, const jt_trim_query *q,
                       const jt_drop_coverage *cov)
{
    if (!(gap > limit)) {
        return;
    }
    w->beyond++;
    if (gap > w->gap) {
        w->gap = gap;
        w->q = *q;
        w->cov = *cov;
    }
}

/* The series' lowest ground (the smallest H; false without one). */
static bool lowest_ground(const env_series *s, double *height)
{
    bool any = false;
    for (int i = 0; i < s->n_states; i++) {
        if (s->states[i].ground && (!any || s->states[i].height < *height)) {
            *height = s->states[i].height;
            any = true;
        }
    }
    return any;
}

/* A corner's ground above the helicopter's mesh at its trimmed attitude is the case's error,
 * at the series' H (or its states'): no state of it could be flown. */
static jt_status check_corner_ground(const env_series *s, const jt_trim_query *q,
                                     const jt_drop_result *r, jt_error *err)
{
    const jt_mesh *heli = s->clear != NULL ? jt_clear_case_helicopter(s->clear) : NULL;
    if (!q->ground || heli == NULL) {
        return JT_OK;
    }
    jt_vec3 pos;
    jt_quat att;
    jt_error e = {0};
    jt_drop_heli_pose(s->drop, r, 0.0, &pos, &att);
    if (jt_clear_ground_check(heli, att, q->height, &e) == JT_OK) {
        return JT_OK;
    }
    const jt_cfg_node *at = jt_cfg_get(s->node, "H");
    at = at != NULL ? at : jt_cfg_get(s->node, "states");
    return jt_cfg_fail(at != NULL ? at : s->node, err,
                       "H of series %s at the corner V %.6g m/s, R %.6g m/s, S %.6g rad, dT %.6g "
                       "K, A %.6g m: %s",
                       s->name, q->V, q->R, q->S, q->dt, q->altitude, e.message);
}

static jt_status check_corner(const env_series *s, const jt_trim_query *q, const jt_sink *sink,
                              const char *path, int *failed, corner_worst worst[2],
                              jt_error *err)
{
    jt_drop_result r;
    jt_error e = {0};
    if (jt_drop_run(s->drop, q, &r, &e) != JT_OK) {
        (*failed)++;
        jt_warn(sink, path, jt_cfg_node_line(s->node), s->name,
                "corner V %.6g m/s, R %.6g m/s, S %.6g rad, dT %.6g K, A %.6g m fails: %s",
                q->V, q->R, q->S, q->dt, q->altitude, e.message);
        return JT_OK;
    }
    jt_status st = check_corner_ground(s, q, &r, err);
    if (st != JT_OK) {
        jt_drop_result_free(&r);
        return st;
    }
    jt_drop_coverage cov;
    jt_drop_coverage_check(s->drop, &r, &cov);
    keep_worst(&worst[0], cov.gap_deg, cov.limit_deg, q, &cov);
    if (cov.has_dv) {
        keep_worst(&worst[1], cov.dv_gap_deg, cov.dv_limit_deg, q, &cov);
    }
    jt_drop_result_free(&r);
    return JT_OK;
}

/* One warning per series and polar: how many corners meet inflow the CFD samples do not
 * cover, and the worst of them. */
static int warn_coverage(const env_series *s, int corners, corner_worst worst[2],
                         const jt_sink *sink)
{
    int n = 0;
    for (int k = 0; k < 2; k++) {
        if (worst[k].beyond == 0) {
            continue;
        }
        jt_drop_coverage cov = worst[k].cov; /* only the polar this warning is about */
        cov.gap_deg = k == 0 ? cov.gap_deg : -1.0;
        cov.has_dv = k == 1;
        const jt_trim_query *q = &worst[k].q;
        char what[512];
        snprintf(what, sizeof what,
                 "series %s, %d of %d corners; the worst, V %.6g m/s, R %.6g m/s, S %.6g rad, "
                 "dT %.6g K, A %.6g m", s->name, worst[k].beyond, corners, q->V, q->R, q->S,
                 q->dt, q->altitude);
        n += jt_drop_coverage_warn(s->drop, &cov, what, sink);
    }
    return n;
}

jt_status jt_envelope_check_corners(const jt_envelope *e, const jt_sink *sink,
                                    jt_corner_report *out, jt_error *err)
{
    *out = (jt_corner_report){0};
    jt_status st = JT_OK;
    for (int si = 0; si < e->n_series && st == JT_OK; si++) {
        const env_series *s = &e->series[si];
        double lo[5] = {0}, hi[5] = {0}, height = 0;
        corner_worst worst[2] = {{.gap = -1.0}, {.gap = -1.0}};
        int corners = 0;
        bool ground = lowest_ground(s, &height); /* the corners fly over the lowest ground */
        series_box(s, lo, hi);
        for (int mask = 0; mask < 32 && st == JT_OK; mask++) {
            double v[5];
            bool repeat = false; /* an axis with one value has one corner, not two */
            for (int a = 0; a < 5; a++) {
                v[a] = (mask >> a) & 1 ? hi[a] : lo[a];
                repeat = repeat || ((mask >> a) & 1 && hi[a] == lo[a]);
            }
            if (!repeat) {
                jt_trim_query q = {.V = v[0], .R = v[1], .S = v[2], .dt = v[3],
                                   .altitude = v[4], .ground = ground, .height = height};
                st = check_corner(s, &q, sink, e->path, &out->failed, worst, err);
                corners++;
            }
        }
        out->corners += corners;
        out->uncovered += worst[0].beyond + worst[1].beyond;
        out->coverage_warnings += st == JT_OK ? warn_coverage(s, corners, worst, sink) : 0;
    }
    return st;
}
