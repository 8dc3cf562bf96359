/* jt_run_data: a run folder opened read-only for the views (glTF, plots, renders).
 *
 * A view shows what the summary says: the states as the run database lists them, each state's
 * trajectory by its stored key, and its clearance result under the setup hash of the case as it
 * is now (so a changed mesh shows as `unchecked` here exactly as in the summary). The case file
 * is the one the database was created for (meta case_path); it is loaded again for its units,
 * series and, when asked, its meshes. The database is opened read-only: a view can never damage
 * a run, and it can look at one that is still running (each query is one consistent snapshot). */
#define _POSIX_C_SOURCE 200809L
#include "envelope/env_case.h"
#include "envelope/env_compute.h"
#include "envelope/env_db.h"
#include "envelope/env_uq_out.h"

#include "jettison/atmosphere.h"
#include "jettison/units.h"

#include "core/util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct jt_run_data {
    char dir[4096];
    env_db db;
    jt_units *units;
    jt_envelope *e;
    /* The last state's helicopter with its rotor flapped, by series and flapping: building it
     * (a mesh and its trees) costs far more than the queries a view asks of it. A cache, not
     * state a caller sees: a jt_run_data is used by one thread at a time. */
    struct {
        int series, n;
        double (*flapping)[3];
        jt_mesh *mesh;
    } heli_cache;
};

static const char *const VERDICT_NAMES[] = {"pending", "unchecked", "failed",  "clear",
                                            "margin",  "collision", "hang-up", "undetermined"};

const char *jt_verdict_name(jt_verdict v)
{
    return v >= JT_VERDICT_PENDING && v <= JT_VERDICT_UNDETERMINED ? VERDICT_NAMES[v] : "?";
}

bool jt_verdict_checked(jt_verdict v)
{
    return v >= JT_VERDICT_CLEAR;
}

const char *jt_envelope_unit(const jt_envelope *e, int k)
{
    const env_units *u = &e->units;
    return k >= 0 && k < ENV_AXES ? u->name[k] : k == 5 ? u->turn_rate : k == 6 ? u->H : "";
}

double jt_envelope_display_value(const jt_envelope *e, const jt_env_state *s, int k,
                                 const char **unit)
{
    const env_units *u = &e->units;
    const double si[ENV_AXES] = {s->q.V, s->q.R, s->q.S, s->q.dt, s->q.altitude};
    *unit = jt_envelope_unit(e, k);
    if (k == 5) {
        return s->q.turn_rate / u->turn_rate_si_per_unit;
    }
    if (k == 6) {
        return s->q.ground ? s->q.height / u->H_si_per_unit : NAN;
    }
    if (k < 0 || k >= ENV_AXES) {
        return NAN;
    }
    if (k != ENV_T) {
        return si[k] / u->si_per_unit[k];
    }
    if (strcmp(u->name[ENV_T], "ISA") == 0) {
        return s->q.dt;
    }
    double T = s->q.dt + jt_atmosphere_std_temperature(s->q.altitude);
    return strcmp(u->name[ENV_T], "degC") == 0 ? T - 273.15 : T;
}

/* ---- opening ------------------------------------------------------------------------------- */

static jt_status load_case(jt_run_data *d, const jt_run_data_opts *o, jt_error *err)
{
    char case_path[4096];
    jt_status st = env_db_get_meta(&d->db, "case_path", case_path, sizeof case_path, err);
    if (st == JT_OK && case_path[0] == '\0') {
        st = jt_fail(err, JT_ERR_FORMAT, d->db.path, 0, "case_path",
                     "the run database names no case file: a damaged run database");
    }
    st = st == JT_OK ? jt_units_create(&d->units, err) : st;
    if (st != JT_OK) {
        return st;
    }
    jt_envelope_opts eo = {.load_clearance = o->load_meshes,
                           .helicopter = o->helicopter,
                           .result_set = o->result_set,
                           .sink = o->sink};
    jt_error e = {0};
    st = jt_envelope_load(case_path, d->units, &eo, &d->e, &e);
    if (st != JT_OK) {
        /* say why a view reads that file: the user gave a run folder, not the case */
        *err = e;
        size_t n = strlen(err->message);
        snprintf(err->message + n, sizeof err->message - n, " (the case file of run folder %s)",
                 d->dir);
    }
    return st;
}

/* The database's series must be the case's, in the same order: the summary pairs them by
 * position, and a view must show what the summary shows. */
static jt_status check_series(jt_run_data *d, jt_error *err)
{
    sqlite3_stmt *q = NULL;
    jt_status st = env_db_prepare(&d->db, "SELECT id, name FROM series ORDER BY id", &q, err);
    int n = 0, rc = SQLITE_DONE;
    while (st == JT_OK && (rc = sqlite3_step(q)) == SQLITE_ROW) {
        const char *name = (const char *)sqlite3_column_text(q, 1);
        bool same = n < d->e->n_series && sqlite3_column_int(q, 0) == n + 1 && name != NULL &&
                    strcmp(name, d->e->series[n].name) == 0;
        if (!same) {
            st = jt_fail(err, JT_ERR_INPUT, d->db.path, 0, "series",
                         "the run's series %d is '%s', the case file %s now has %s: the case "
                         "changed since the run; run it again (jettison run) to view it",
                         n + 1, name != NULL ? name : "", d->e->path,
                         n < d->e->n_series ? d->e->series[n].name : "fewer series");
        }
        n++;
    }
    sqlite3_finalize(q);
    if (st == JT_OK && rc != SQLITE_DONE) {
        st = env_db_fail(d->db.db, d->db.path, err, "reading the series");
    }
    if (st == JT_OK && n != d->e->n_series) {
        st = jt_fail(err, JT_ERR_INPUT, d->db.path, 0, "series",
                     "the run has %d series, the case file %s has %d: the case changed since "
                     "the run (or it has not run yet); run it (jettison run) to view it",
                     n, d->e->path, d->e->n_series);
    }
    return st;
}

jt_status jt_run_data_open(const char *dir, const jt_run_data_opts *opts, jt_run_data **out,
                           jt_error *err)
{
    *out = NULL;
    const jt_run_data_opts none = {0};
    const jt_run_data_opts *o = opts != NULL ? opts : &none;
    jt_run_data *d = calloc(1, sizeof *d);
    if (d == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, dir, 0, "", "no memory for the run folder");
    }
    jt_status st = jt_str_copy(d->dir, sizeof d->dir, dir, err);
    st = st == JT_OK ? env_db_open_readonly(&d->db, dir, err) : st;
    st = st == JT_OK ? load_case(d, o, err) : st;
    st = st == JT_OK ? check_series(d, err) : st;
    if (st != JT_OK) {
        jt_run_data_close(d);
        return st;
    }
    *out = d;
    return JT_OK;
}

void jt_run_data_close(jt_run_data *d)
{
    if (d == NULL) {
        return;
    }
    jt_envelope_destroy(d->e);
    jt_units_destroy(d->units);
    env_db_close(&d->db);
    jt_mesh_destroy(d->heli_cache.mesh);
    free(d->heli_cache.flapping);
    free(d);
}

const char *jt_run_data_dir(const jt_run_data *d)
{
    return d->dir;
}

const jt_envelope *jt_run_data_envelope(const jt_run_data *d)
{
    return d->e;
}

static void list_series(const jt_envelope *e, char *out, size_t size)
{
    out[0] = '\0';
    for (int s = 0; s < e->n_series; s++) {
        size_t used = strlen(out);
        int n = e->series[s].n_states;
        snprintf(out + used, size - used, "%s%s (%d state%s)", s > 0 ? ", " : "", e->series[s].name,
                 n, n == 1 ? "" : "s");
    }
}

jt_status jt_run_data_find_series(const jt_run_data *d, const char *name, int *series,
                                  jt_error *err)
{
    *series = -1;
    for (int s = 0; name != NULL && s < d->e->n_series; s++) {
        if (strcmp(d->e->series[s].name, name) == 0) {
            *series = s;
            return JT_OK;
        }
    }
    if (name == NULL && d->e->n_series == 1) {
        *series = 0;
        return JT_OK;
    }
    char list[1024];
    list_series(d->e, list, sizeof list);
    if (name == NULL) {
        return jt_fail(err, JT_ERR_USAGE, d->dir, 0, "series",
                       "the run has %d series: give one with --series (%s)", d->e->n_series, list);
    }
    return jt_fail(err, JT_ERR_USAGE, d->dir, 0, "series", "no series '%s' in this run; it has: %s",
                   name, list);
}

/* ---- one state ----------------------------------------------------------------------------- */

static jt_status check_index(const jt_run_data *d, int series, int index, jt_error *err)
{
    if (series < 0 || series >= d->e->n_series) {
        return jt_fail(err, JT_ERR_USAGE, d->dir, 0, "series", "series %d out of range (0 to %d)",
                       series, d->e->n_series - 1);
    }
    int n = d->e->series[series].n_states;
    if (index < 0 || index >= n) {
        return jt_fail(err, JT_ERR_USAGE, d->dir, 0, "state",
                       "state %d is out of range: series '%s' has states 0 to %d (the summary's "
                       "`state` column)",
                       index, d->e->series[series].name, n - 1);
    }
    return JT_OK;
}

/* A state's row, or its uncertainty's sample ?4 (-1: the nominal, which no sample row has):
 * the sample's trajectory and clearance setup in place of the state's. */
#define SQL_STATE_FROM                                                                            \
    " FROM states s LEFT JOIN samples j ON j.series = s.series AND j.idx = s.idx"                \
    " AND j.sample = ?4"                                                                           \
    " LEFT JOIN trajectories t ON t.hash = COALESCE(j.traj, s.traj)"                               \
    " LEFT JOIN clearance c ON c.traj = COALESCE(j.traj, s.traj)"                                  \
    " AND c.setup = COALESCE(j.setup, ?1)"

static const char SQL_STATE[] =
    "SELECT s.V, s.R, s.S, s.dT, s.A,"                                                /* 0-4 */
    " t.status, t.reason, t.theta, t.phi, t.theta0, t.theta1s, t.theta1c, t.theta0t," /* 5-12 */
    " t.psi, t.n,"                                                                    /* 13-14 */
    " c.status, c.reason, c.result, c.min_distance, c.t_min, c.min_part_heli,"        /* 15-20 */
    " c.min_part_store, c.t_margin, c.t_contact, c.contact_part_heli,"                /* 21-24 */
    " c.contact_part_store, c.energy_seed, c.energy_normal, c.normal_speed,"          /* 25-28 */
    " t.inflow_gap, t.mount_gap,"                                                     /* 29-30 */
    " t.t_sep, t.sep_u, t.sep_v, t.sep_w, t.sep_p, t.sep_q, t.sep_r,"                 /* 31-37 */
    " c.d_pass, c.t_pass, c.pass_part_heli, c.carriage_distance, c.carriage_part,"    /* 38-42 */
    " c.t_clear, c.margin_part, c.recontact,"                                         /* 43-45 */
    " t.validity, s.turn_rate, s.n,"                                                  /* 46-48 */
    " s.H, t.t_ground, t.ground_x, t.ground_y"                                        /* 49-52 */
    SQL_STATE_FROM
    " WHERE s.series = ?2 AND s.idx = ?3";

static double real_or_nan(sqlite3_stmt *q, int col)
{
    return sqlite3_column_type(q, col) == SQLITE_NULL ? NAN : sqlite3_column_double(q, col);
}

static void text_into(sqlite3_stmt *q, int col, char *out, size_t size)
{
    const char *s = (const char *)sqlite3_column_text(q, col);
    snprintf(out, size, "%s", s != NULL ? s : "");
}

static jt_verdict verdict_of(sqlite3_stmt *q)
{
    if (sqlite3_column_type(q, 5) == SQLITE_NULL) {
        return JT_VERDICT_PENDING;
    }
    if (sqlite3_column_int(q, 5) != 0) {
        return JT_VERDICT_FAILED;
    }
    if (sqlite3_column_type(q, 15) == SQLITE_NULL) {
        return JT_VERDICT_UNCHECKED;
    }
    const char *r = (const char *)sqlite3_column_text(q, 17);
    for (int v = JT_VERDICT_FAILED; r != NULL && v <= JT_VERDICT_UNDETERMINED; v++) {
        if (strcmp(r, VERDICT_NAMES[v]) == 0) {
            return (jt_verdict)v;
        }
    }
    return JT_VERDICT_FAILED;
}

/* limit: the case's coverage warnings (the store polar's, the difference vector's), what the
 * stored gaps are judged by, as the summary does. */
static void fill_record(sqlite3_stmt *q, const double limit[2], jt_state_record *r)
{
    r->state.q.V = sqlite3_column_double(q, 0);
    r->state.q.R = sqlite3_column_double(q, 1);
    r->state.q.S = sqlite3_column_double(q, 2);
    r->state.q.dt = sqlite3_column_double(q, 3);
    r->state.q.altitude = sqlite3_column_double(q, 4);
    r->state.q.turn_rate = sqlite3_column_double(q, 47);
    r->state.q.delta_n = sqlite3_column_double(q, 48) - 1;
    r->state.q.ground = sqlite3_column_type(q, 49) != SQLITE_NULL; /* NULL: no ground */
    r->state.q.height = r->state.q.ground ? sqlite3_column_double(q, 49) : 0;
    r->verdict = verdict_of(q);
    for (int k = 0; k < 7; k++) {
        r->trim[k] = real_or_nan(q, 7 + k);
    }
    r->n_samples = r->verdict == JT_VERDICT_PENDING || r->verdict == JT_VERDICT_FAILED
                       ? 0
                       : sqlite3_column_int(q, 14);
    r->min_distance = r->t_min = r->t_margin = r->t_contact = NAN;
    r->energy_seed = r->energy_normal = r->normal_speed = NAN;
    r->d_pass = r->t_pass = r->carriage_distance = r->t_clear = NAN;
    bool flown = r->n_samples > 0;
    r->t_separation = flown ? real_or_nan(q, 31) : NAN;
    for (int k = 0; k < 3; k++) {
        r->sep_vel_heli[k] = flown ? real_or_nan(q, 32 + k) : NAN;
        r->sep_omega_store[k] = flown ? real_or_nan(q, 35 + k) : NAN;
    }
    r->t_ground = flown ? real_or_nan(q, 50) : NAN;
    for (int k = 0; k < 2; k++) {
        r->ground_pos_ned[k] = flown ? real_or_nan(q, 51 + k) : NAN;
    }
    r->inflow_gap_deg = flown ? real_or_nan(q, 29) : NAN;
    r->mount_inflow_gap_deg = flown ? real_or_nan(q, 30) : NAN;
    r->extrapolated =
        r->inflow_gap_deg > limit[0] || r->mount_inflow_gap_deg > limit[1]; /* NaN compares false */
    r->validity[0] = '\0';
    if (flown) {
        text_into(q, 46, r->validity, sizeof r->validity);
    }
    if (r->verdict == JT_VERDICT_FAILED) {
        text_into(q, sqlite3_column_int(q, 5) != 0 ? 6 : 16, r->reason, sizeof r->reason);
    }
    if (!jt_verdict_checked(r->verdict)) {
        return;
    }
    r->d_pass = real_or_nan(q, 38);
    r->t_pass = real_or_nan(q, 39);
    text_into(q, 40, r->pass_part, sizeof r->pass_part);
    r->carriage_distance = real_or_nan(q, 41);
    text_into(q, 42, r->carriage_part, sizeof r->carriage_part);
    r->t_clear = real_or_nan(q, 43);
    text_into(q, 44, r->margin_part, sizeof r->margin_part);
    r->recontact = sqlite3_column_int(q, 45) != 0;
    r->min_distance = real_or_nan(q, 18);
    r->t_min = real_or_nan(q, 19);
    text_into(q, 20, r->min_part_heli, sizeof r->min_part_heli);
    text_into(q, 21, r->min_part_store, sizeof r->min_part_store);
    r->t_margin = real_or_nan(q, 22);
    r->t_contact = real_or_nan(q, 23);
    text_into(q, 24, r->contact_part_heli, sizeof r->contact_part_heli);
    text_into(q, 25, r->contact_part_store, sizeof r->contact_part_store);
    r->energy_seed = real_or_nan(q, 26);
    r->energy_normal = real_or_nan(q, 27);
    r->normal_speed = real_or_nan(q, 28);
}

/* The row of state `index` of a series: sql with ?1 the series' clearance setup, ?2 the
 * series' id, ?3 the state's index, ?4 the sample (-1: the nominal); *rc is the first step's
 * answer. */
static jt_status query_state(const jt_run_data *d, const char *sql, int series, int index,
                             int sample, sqlite3_stmt **q, int *rc, jt_error *err)
{
    env_db *db = (env_db *)&d->db; /* sqlite3 statements need a non-const handle */
    jt_status st = env_db_prepare(db, sql, q, err);
    if (st != JT_OK) {
        return st;
    }
    sqlite3_bind_text(*q, 1, d->e->series[series].clear_hash, 64, SQLITE_STATIC);
    sqlite3_bind_int(*q, 2, series + 1);
    sqlite3_bind_int(*q, 3, index);
    sqlite3_bind_int(*q, 4, sample);
    *rc = sqlite3_step(*q);
    return JT_OK;
}

/* A sample index of the series' uncertainty, or -1 for the nominal. */
static jt_status check_sample(const jt_run_data *d, int series, int sample, jt_error *err)
{
    int n = d->e->series[series].n_samples;
    if (sample < -1 || sample >= n) {
        return n == 0 ? jt_fail(err, JT_ERR_USAGE, d->dir, 0, "sample",
                                "sample %d: series '%s' has no uncertainty", sample,
                                d->e->series[series].name)
                      : jt_fail(err, JT_ERR_USAGE, d->dir, 0, "sample",
                                "sample %d is out of range: series '%s' has samples 0 to %d per "
                                "state", sample, d->e->series[series].name, n - 1);
    }
    return JT_OK;
}

jt_status jt_run_data_state(const jt_run_data *d, int series, int index, jt_state_record *out,
                            jt_error *err)
{
    return jt_run_data_sample_state(d, series, index, -1, out, err);
}

jt_status jt_run_data_state_uq(const jt_run_data *d, int series, int index, jt_state_uq *out,
                               jt_error *err)
{
    *out = (jt_state_uq){.worst = -1};
    jt_status st = check_index(d, series, index, err);
    env_uq_row row;
    st = st == JT_OK ? env_uq_stats((env_db *)&d->db, d->e, series, index, &row, err) : st;
    if (st == JT_OK && row.n > 0) {
        *out = (jt_state_uq){.samples = row.n, .undecided = row.undecided,
                             .pending = row.pending, .worst = row.worst};
        for (int k = 0; k < 3; k++) {
            out->p_collision[k] = row.pending > 0 ? NAN : row.p_collision[k];
            out->p_unsafe[k] = row.pending > 0 ? NAN : row.p_unsafe[k];
            out->d_pass_q[k] = row.q[k];
        }
    }
    return st;
}

jt_status jt_run_data_sample_state(const jt_run_data *d, int series, int index, int sample,
                                   jt_state_record *out, jt_error *err)
{
    memset(out, 0, sizeof *out);
    jt_status st = check_index(d, series, index, err);
    st = st == JT_OK ? check_sample(d, series, sample, err) : st;
    if (st != JT_OK) {
        return st;
    }
    const env_db *db = &d->db;
    sqlite3_stmt *q = NULL;
    int rc = SQLITE_DONE;
    st = query_state(d, SQL_STATE, series, index, sample, &q, &rc, err);
    if (st != JT_OK) {
        return st;
    }
    if (rc == SQLITE_ROW) {
        double limit[2];
        jt_drop_coverage_limits(d->e->series[series].drop, &limit[0], &limit[1]);
        fill_record(q, limit, out);
        out->state.series = series;
        out->state.index = index;
    } else if (rc == SQLITE_DONE) {
        st = jt_fail(err, JT_ERR_INPUT, db->path, 0, "states",
                     "series '%s' state %d is not in the run database: the case changed since "
                     "the run; run it again (jettison run)",
                     d->e->series[series].name, index);
    } else {
        st = env_db_fail(db->db, db->path, err, "reading a state");
    }
    sqlite3_finalize(q);
    return st;
}

/* ---- one trajectory ------------------------------------------------------------------------ */

static const char SQL_TRAJ[] =
    "SELECT t.status, t.reason, t.n, t.data, c.n_history, c.history, COALESCE(j.traj, s.traj),"
    " c.n_history_parts"
    SQL_STATE_FROM " AND c.status = 0"
    " WHERE s.series = ?2 AND s.idx = ?3";

static jt_status no_trajectory(const jt_run_data *d, sqlite3_stmt *q, int series, int index,
                               jt_error *err)
{
    const char *name = d->e->series[series].name;
    if (sqlite3_column_type(q, 0) == SQLITE_NULL) {
        return jt_fail(err, JT_ERR_INPUT, d->db.path, 0, "state",
                       "series '%s' state %d has no trajectory yet (pending: run `jettison run` "
                       "or `jettison simulate`)",
                       name, index);
    }
    const char *why = (const char *)sqlite3_column_text(q, 1);
    return jt_fail(err, JT_ERR_INPUT, d->db.path, 0, "state",
                   "series '%s' state %d has no trajectory: its simulation failed (%s)", name,
                   index, why != NULL ? why : "");
}

static jt_status alloc_traj(jt_run_traj *t, int n, jt_error *err)
{
    t->n = n;
    t->t = malloc(sizeof *t->t * (size_t)n);
    t->store_pos_ned = malloc(sizeof *t->store_pos_ned * (size_t)n);
    t->store_q_ned = malloc(sizeof *t->store_q_ned * (size_t)n);
    t->heli_pos_ned = malloc(sizeof *t->heli_pos_ned * (size_t)n);
    t->heli_q_ned = malloc(sizeof *t->heli_q_ned * (size_t)n);
    t->flapping = malloc(sizeof *t->flapping * (size_t)n);
    if (t->t == NULL || t->store_pos_ned == NULL || t->store_q_ned == NULL ||
        t->heli_pos_ned == NULL || t->heli_q_ned == NULL || t->flapping == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for a trajectory of %d samples", n);
    }
    return JT_OK;
}

static jt_vec3 vec_at(const double *col, int n, int first, int i)
{
    return (jt_vec3){col[(size_t)first * n + i], col[(size_t)(first + 1) * n + i],
                     col[(size_t)(first + 2) * n + i]};
}

static jt_quat quat_at(const double *col, int n, int first, int i)
{
    return (jt_quat){col[(size_t)first * n + i], col[(size_t)(first + 1) * n + i],
                     col[(size_t)(first + 2) * n + i], col[(size_t)(first + 3) * n + i]};
}

static jt_status unpack_blob(const jt_run_data *d, const char *hash, sqlite3_int64 n,
                             const void *blob, int size, jt_run_traj *t, jt_error *err)
{
    if (n < 2 || n > INT32_MAX / ENV_COLUMNS || blob == NULL) {
        return jt_fail(err, JT_ERR_FORMAT, d->db.path, 0, "trajectories",
                       "trajectory %.16s: %lld samples and %d bytes of data: a damaged run "
                       "database",
                       hash != NULL ? hash : "?", (long long)n, size);
    }
    double *col = NULL;
    size_t count = 0;
    jt_status st = jt_env_unpack(blob, (size_t)size, (size_t)n * ENV_COLUMNS, &col, &count, err);
    st = st == JT_OK ? alloc_traj(t, (int)n, err) : st;
    for (int i = 0; st == JT_OK && i < (int)n; i++) {
        t->t[i] = col[(size_t)ENV_TIME * n + i];
        t->store_pos_ned[i] = vec_at(col, (int)n, ENV_STORE_POS, i);
        t->store_q_ned[i] = quat_at(col, (int)n, ENV_STORE_Q, i);
        t->heli_pos_ned[i] = vec_at(col, (int)n, ENV_HELI_POS, i);
        t->heli_q_ned[i] = quat_at(col, (int)n, ENV_HELI_Q, i);
        for (int k = 0; k < 3; k++) {
            t->flapping[i][k] = col[(size_t)(ENV_HELI_FLAP + k) * n + i];
        }
    }
    st = st == JT_OK ? env_columns_to_rel(col, (int)n, &t->rel, err) : st;
    free(col);
    return st;
}

static jt_status unpack_traj(const jt_run_data *d, sqlite3_stmt *q, jt_run_traj *t, jt_error *err)
{
    return unpack_blob(d, (const char *)sqlite3_column_text(q, 6), sqlite3_column_int64(q, 2),
                       sqlite3_column_blob(q, 3), sqlite3_column_bytes(q, 3), t, err);
}

/* A sample's flight, stored as its figures only, flown again from its case: the same bits as
 * the run's, provided its key (column 6) is still what the case gives. */
static jt_status refly_sample(const jt_run_data *d, sqlite3_stmt *q, int series, int index,
                              int sample, jt_run_traj *t, jt_error *err)
{
    const env_series *s = &d->e->series[series];
    const env_sample *x = &s->samples[sample];
    if (s->needs_danger && !x->has_danger) {
        return jt_fail(err, JT_ERR_USAGE, d->dir, 0, "sample",
                       "a sample's flight is flown again from its case, which needs the meshes "
                       "(its danger volume): open the run with load_meshes");
    }
    char key[65];
    const char *stored = (const char *)sqlite3_column_text(q, 6);
    env_state_hash(x->sim_hash, x->ground_hash, &s->states[index], key);
    if (stored == NULL || strcmp(key, stored) != 0) {
        return jt_fail(err, JT_ERR_INPUT, d->db.path, 0, "samples",
                       "series '%s' state %d sample %d: the case has changed since the run (its "
                       "key is not the stored one): run it again (jettison run)", s->name,
                       index, sample);
    }
    env_traj_rec rec = {0};
    jt_status st = env_compute_traj(x->drop, x->has_danger ? &x->danger : NULL, x->clear,
                                    &s->states[index], &rec, err);
    if (st == JT_OK && rec.status != 0) {
        st = jt_fail(err, JT_ERR_INPUT, d->db.path, 0, "samples",
                     "series '%s' state %d sample %d failed when flown again: %s", s->name,
                     index, sample, rec.reason);
    }
    st = st == JT_OK ? unpack_blob(d, key, rec.n, rec.data, (int)rec.size, t, err) : st;
    env_traj_rec_free(&rec);
    return st;
}

static jt_status unpack_history(const jt_run_data *d, sqlite3_stmt *q, jt_run_traj *t,
                                jt_error *err)
{
    if (sqlite3_column_type(q, 5) == SQLITE_NULL) {
        return JT_OK; /* not checked yet, or checked without a history */
    }
    sqlite3_int64 n = sqlite3_column_int64(q, 4), parts = sqlite3_column_int64(q, 7);
    const void *blob = sqlite3_column_blob(q, 5);
    int size = sqlite3_column_bytes(q, 5);
    if (n < 1 || parts < 0 || parts > 100000 || n > INT32_MAX / (2 + parts) || blob == NULL) {
        return jt_fail(err, JT_ERR_FORMAT, d->db.path, 0, "clearance.history",
                       "a distance history of %lld points and %lld parts in %d bytes: a "
                       "damaged run database",
                       (long long)n, (long long)parts, size);
    }
    double *v = NULL;
    size_t count = 0, m = (size_t)n;
    jt_status st = jt_env_unpack(blob, (size_t)size, (2 + (size_t)parts) * m, &v, &count, err);
    if (st != JT_OK) {
        return st;
    }
    t->n_history = (int)n;
    t->n_history_parts = (int)parts;
    t->history_t = v; /* t: the first n values of v */
    t->history_d = malloc(sizeof *t->history_d * m);
    t->history_part_d = malloc(sizeof *t->history_part_d * (m * (size_t)parts + 1));
    if (t->history_d == NULL || t->history_part_d == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for a distance history");
    }
    memcpy(t->history_d, v + m, sizeof *v * m);
    memcpy(t->history_part_d, v + 2 * m, sizeof *v * m * (size_t)parts);
    return JT_OK;
}

jt_status jt_run_data_trajectory(const jt_run_data *d, int series, int index, jt_run_traj *out,
                                 jt_error *err)
{
    return jt_run_data_sample_trajectory(d, series, index, -1, out, err);
}

jt_status jt_run_data_sample_trajectory(const jt_run_data *d, int series, int index, int sample,
                                        jt_run_traj *out, jt_error *err)
{
    memset(out, 0, sizeof *out);
    jt_status st = check_index(d, series, index, err);
    st = st == JT_OK ? check_sample(d, series, sample, err) : st;
    const env_db *db = &d->db;
    sqlite3_stmt *q = NULL;
    int rc = SQLITE_DONE;
    st = st == JT_OK ? query_state(d, SQL_TRAJ, series, index, sample, &q, &rc, err) : st;
    if (st != JT_OK) {
        return st;
    }
    if (rc == SQLITE_ROW) {
        bool flown = sqlite3_column_type(q, 0) != SQLITE_NULL && sqlite3_column_int(q, 0) == 0;
        bool figures_only = flown && sample >= 0 && sqlite3_column_type(q, 3) == SQLITE_NULL;
        st = figures_only ? refly_sample(d, q, series, index, sample, out, err)
             : flown      ? unpack_traj(d, q, out, err)
                          : no_trajectory(d, q, series, index, err);
        st = st == JT_OK ? unpack_history(d, q, out, err) : st;
    } else {
        st = rc == SQLITE_DONE ? jt_fail(err, JT_ERR_INPUT, db->path, 0, "states",
                                         "series '%s' state %d is not in the run database: run "
                                         "the case again (jettison run)",
                                         d->e->series[series].name, index)
                               : env_db_fail(db->db, db->path, err, "reading a trajectory");
    }
    sqlite3_finalize(q);
    if (st != JT_OK) {
        jt_run_traj_free(out);
    }
    return st;
}

void jt_run_traj_free(jt_run_traj *t)
{
    free(t->t);
    free(t->store_pos_ned);
    free(t->store_q_ned);
    free(t->heli_pos_ned);
    free(t->heli_q_ned);
    free(t->flapping);
    jt_rel_motion_free(&t->rel);
    free(t->history_t);
    free(t->history_d);
    free(t->history_part_d);
    memset(t, 0, sizeof *t);
}

/* ---- meshes and poses ---------------------------------------------------------------------- */

const jt_mesh *jt_run_data_helicopter(const jt_run_data *d, int series)
{
    const jt_clear_case *c = jt_envelope_clear_case(d->e, series);
    return c != NULL ? jt_clear_case_helicopter(c) : NULL;
}

const jt_mesh *jt_run_data_store(const jt_run_data *d, int series)
{
    const jt_clear_case *c = jt_envelope_clear_case(d->e, series);
    return c != NULL ? jt_clear_case_store(c) : NULL;
}

jt_vec3 jt_run_data_store_cg(const jt_run_data *d, int series)
{
    return jt_drop_store_mass(jt_envelope_drop_case(d->e, series)).cg_body;
}

jt_pose jt_run_data_store_pose(const jt_run_data *d, int series, const jt_run_traj *tr, double t)
{
    return jt_clear_motion_pose(&tr->rel, jt_run_data_store_cg(d, series), t);
}

jt_status jt_run_data_state_helicopter(const jt_run_data *d, int series, const jt_run_traj *tr,
                                       jt_mesh **out, jt_error *err)
{
    *out = NULL;
    const jt_clear_case *cc = jt_envelope_clear_case(d->e, series);
    const jt_mesh *h = jt_run_data_helicopter(d, series);
    if (h == NULL || cc == NULL) {
        return jt_fail(err, JT_ERR_USAGE, d->dir, 0, "",
                       "the run folder was opened without its meshes (load_meshes)");
    }
    const jt_clear_rotor *cr = jt_clear_case_rotor(cc);
    if (cr == NULL) {
        return JT_OK;
    }
    jt_mesh *rotor = NULL;
    jt_status st = jt_envelope_rotor_mesh(jt_envelope_drop_case(d->e, series), cc,
                                          (const double(*)[3])tr->flapping, tr->n, &rotor, err);
    st = st == JT_OK ? jt_mesh_replace_part(h, cr->part, rotor, out, err) : st;
    jt_mesh_destroy(rotor);
    return st;
}

jt_status jt_run_data_state_mesh(const jt_run_data *cd, int series, const jt_run_traj *tr,
                                 const jt_mesh **out, jt_error *err)
{
    jt_run_data *d = (jt_run_data *)cd; /* its cache only (see struct jt_run_data) */
    *out = jt_run_data_helicopter(d, series);
    const jt_clear_case *cc = jt_envelope_clear_case(d->e, series);
    if (*out == NULL || cc == NULL || jt_clear_case_rotor(cc) == NULL) {
        return JT_OK; /* the series' mesh is the state's (or the error comes from the caller) */
    }
    size_t bytes = (size_t)tr->n * sizeof *tr->flapping;
    if (d->heli_cache.mesh != NULL && d->heli_cache.series == series &&
        d->heli_cache.n == tr->n && memcmp(d->heli_cache.flapping, tr->flapping, bytes) == 0) {
        *out = d->heli_cache.mesh;
        return JT_OK;
    }
    jt_mesh *m = NULL;
    double(*copy)[3] = malloc(bytes > 0 ? bytes : 1);
    jt_status st = copy != NULL ? jt_run_data_state_helicopter(d, series, tr, &m, err)
                                : jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory");
    if (st != JT_OK) {
        free(copy);
        return st;
    }
    memcpy(copy, tr->flapping, bytes);
    jt_mesh_destroy(d->heli_cache.mesh);
    free(d->heli_cache.flapping);
    d->heli_cache.series = series;
    d->heli_cache.n = tr->n;
    d->heli_cache.flapping = copy;
    d->heli_cache.mesh = m;
    *out = m != NULL ? m : jt_run_data_helicopter(d, series);
    return JT_OK;
}

/* jt_run_data_closest against the helicopter's mesh h. */
static jt_status closest_on(const jt_run_data *d, int series, const jt_mesh *h,
                            const jt_run_traj *tr, double t, const char *heli_part,
                            jt_clear_result *out, jt_error *err)
{
    const jt_mesh *s = jt_run_data_store(d, series);
    if (h == NULL || s == NULL) {
        return jt_fail(err, JT_ERR_USAGE, d->dir, 0, "",
                       "the run folder was opened without its meshes (load_meshes)");
    }
    int n = jt_mesh_part_count(h), found = -1;
    bool *skip = calloc((size_t)n, sizeof *skip);
    if (skip == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %d parts", n);
    }
    for (int i = 0; heli_part != NULL && i < n; i++) {
        skip[i] = strcmp(jt_mesh_get_part(h, i)->name, heli_part) != 0;
        found = skip[i] ? found : i;
    }
    jt_status st = JT_OK;
    if (heli_part != NULL && found < 0) {
        st = jt_fail(err, JT_ERR_INPUT, d->e->path, 0, "clearance.helicopter",
                     "no helicopter part '%s' (the case's meshes changed since the run?)",
                     heli_part);
    } else {
        jt_clear_opts o = jt_clear_opts_default();
        o.skip_a = skip;
        jt_pose pose = jt_run_data_store_pose(d, series, tr, t);
        st = jt_clear_query(h, s, &pose, &o, out, err);
    }
    free(skip);
    return st;
}

jt_status jt_run_data_closest(const jt_run_data *d, int series, const jt_run_traj *tr, double t,
                              const char *heli_part, jt_clear_result *out, jt_error *err)
{
    const jt_mesh *h = NULL;
    jt_status st = jt_run_data_state_mesh(d, series, tr, &h, err);
    return st == JT_OK ? closest_on(d, series, h, tr, t, heli_part, out, err) : st;
}


/* One part's distances at n times, each query seeded with the pair the previous one found
 * (the poses are close, so the seed bounds the search from the start). */
static jt_status part_series(const jt_run_data *d, int series, const jt_mesh *h, int part,
                             const jt_run_traj *tr, const double *t, int n, double tol,
                             double *out, jt_error *err)
{
    int np = jt_mesh_part_count(h);
    bool *skip = malloc((size_t)np * sizeof *skip);
    if (skip == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %d parts", np);
    }
    for (int i = 0; i < np; i++) {
        skip[i] = i != part;
    }
    jt_clear_opts o = jt_clear_opts_default();
    o.skip_a = skip;
    o.tolerance = tol;
    jt_status st = JT_OK;
    for (int k = 0; k < n && st == JT_OK; k++) {
        jt_pose pose = jt_run_data_store_pose(d, series, tr, t[k]);
        jt_clear_result r;
        st = jt_clear_query(h, jt_run_data_store(d, series), &pose, &o, &r, err);
        out[k] = r.distance;
        bool seed = st == JT_OK && r.tri_a >= 0 && r.tri_b >= 0;
        o.seed_tri_a = seed ? r.tri_a : -1;
        o.seed_tri_b = seed ? r.tri_b : -1;
    }
    free(skip);
    return st;
}

jt_status jt_run_data_part_distances(const jt_run_data *d, int series, const jt_run_traj *tr,
                                     const double *t, int n, double tolerance, double *out,
                                     jt_error *err)
{
    if (jt_run_data_helicopter(d, series) == NULL || jt_run_data_store(d, series) == NULL) {
        return jt_fail(err, JT_ERR_USAGE, d->dir, 0, "",
                       "the run folder was opened without its meshes (load_meshes)");
    }
    const jt_mesh *h = NULL;
    jt_status st = jt_run_data_state_mesh(d, series, tr, &h, err);
    for (int p = 0; st == JT_OK && p < jt_mesh_part_count(h); p++) {
        st = part_series(d, series, h, p, tr, t, n, tolerance, out + (size_t)p * (size_t)n,
                         err);
    }
    return st;
}
