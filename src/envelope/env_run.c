/* A run: the envelope against its database. Opening records the envelope as it is now (series,
 * states, each state's trajectory key); phase A flies the states whose trajectory is missing,
 * phase B checks those whose clearance result is missing, both through the scheduler
 * (env_sched.h) and committed in state order. */
#define _POSIX_C_SOURCE 200809L
#include "envelope/env_run.h"

#include "envelope/env_sched.h"
#include "envelope/env_trims.h"

#include "core/util.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

double env_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- opening: the envelope as it is now --------------------------------------------------------
 */

/* Sample j of state i: keyed like the nominal, by the sample's own case. */
static jt_status alloc_sample_hashes(jt_run *r, int s, jt_error *err)
{
    const env_series *ser = &r->e->series[s];
    if (ser->n_samples == 0) {
        return JT_OK;
    }
    size_t n = (size_t)ser->n_samples * (size_t)ser->n_states;
    r->sample_hash[s] = malloc(sizeof **r->sample_hash * n);
    if (r->sample_hash[s] == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for the samples' keys");
    }
    for (int j = 0; j < ser->n_samples; j++) {
        const env_sample *x = &ser->samples[j];
        for (int i = 0; i < ser->n_states; i++) {
            env_state_hash(x->sim_hash, x->ground_hash, &ser->states[i],
                           r->sample_hash[s][(size_t)j * (size_t)ser->n_states + (size_t)i]);
        }
    }
    return JT_OK;
}

static jt_status alloc_hashes(jt_run *r, jt_error *err)
{
    const jt_envelope *e = r->e;
    r->traj_hash = calloc((size_t)e->n_series, sizeof *r->traj_hash);
    r->sample_hash = calloc((size_t)e->n_series, sizeof *r->sample_hash);
    if (r->traj_hash == NULL || r->sample_hash == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory");
    }
    for (int s = 0; s < e->n_series; s++) {
        const env_series *ser = &e->series[s];
        r->traj_hash[s] = malloc(sizeof **r->traj_hash * (size_t)ser->n_states);
        if (r->traj_hash[s] == NULL) {
            return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory");
        }
        for (int i = 0; i < ser->n_states; i++) {
            env_state_hash(ser->sim_hash, ser->ground_hash, &ser->states[i], r->traj_hash[s][i]);
        }
        jt_status st = alloc_sample_hashes(r, s, err);
        if (st != JT_OK) {
            return st;
        }
    }
    return JT_OK;
}

const char *env_sample_hash(const jt_run *r, int s, int i, int j)
{
    const env_series *ser = &r->e->series[s];
    return r->sample_hash[s][(size_t)j * (size_t)ser->n_states + (size_t)i];
}

static jt_status insert_series(jt_run *r, sqlite3_stmt *q, int s, jt_error *err)
{
    const env_series *ser = &r->e->series[s];
    char units[192];
    const env_units *u = &r->e->units;
    snprintf(units, sizeof units,
             "{\"V\":\"%s\",\"R\":\"%s\",\"S\":\"%s\",\"T\":\"%s\",\"A\":\"%s\","
             "\"turn_rate\":\"%s\",\"H\":\"%s\"}",
             u->name[0], u->name[1], u->name[2], u->name[3], u->name[4], u->turn_rate, u->H);
    sqlite3_bind_int(q, 1, s + 1);
    sqlite3_bind_text(q, 2, ser->name, -1, SQLITE_STATIC);
    sqlite3_bind_int(q, 3, ser->n_states);
    sqlite3_bind_text(q, 4, units, -1, SQLITE_TRANSIENT);
    return env_db_step_done(&r->db, q, err);
}

static jt_status insert_states(jt_run *r, sqlite3_stmt *q, int s, jt_error *err)
{
    const env_series *ser = &r->e->series[s];
    jt_status st = JT_OK;
    for (int i = 0; i < ser->n_states && st == JT_OK; i++) {
        const jt_trim_query *x = &ser->states[i];
        sqlite3_bind_int(q, 1, s + 1);
        sqlite3_bind_int(q, 2, i);
        sqlite3_bind_double(q, 3, x->V);
        sqlite3_bind_double(q, 4, x->R);
        sqlite3_bind_double(q, 5, x->S);
        sqlite3_bind_double(q, 6, x->dt);
        sqlite3_bind_double(q, 7, x->altitude);
        sqlite3_bind_text(q, 8, r->traj_hash[s][i], 64, SQLITE_STATIC);
        sqlite3_bind_double(q, 9, x->turn_rate);
        sqlite3_bind_double(q, 10, 1 + x->delta_n);
        if (x->ground) {
            sqlite3_bind_double(q, 11, x->height);
        } else {
            sqlite3_bind_null(q, 11); /* no ground */
        }
        st = env_db_step_done(&r->db, q, err);
    }
    return st;
}

static jt_status insert_samples(jt_run *r, sqlite3_stmt *q, int s, jt_error *err)
{
    const env_series *ser = &r->e->series[s];
    jt_status st = JT_OK;
    for (int i = 0; i < ser->n_states && st == JT_OK; i++) {
        for (int j = 0; j < ser->n_samples && st == JT_OK; j++) {
            sqlite3_bind_int(q, 1, s + 1);
            sqlite3_bind_int(q, 2, i);
            sqlite3_bind_int(q, 3, j);
            sqlite3_bind_text(q, 4, env_sample_hash(r, s, i, j), 64, SQLITE_STATIC);
            sqlite3_bind_text(q, 5, ser->samples[j].clear_hash, 64, SQLITE_STATIC);
            st = env_db_step_done(&r->db, q, err);
        }
    }
    return st;
}

static jt_status insert_setup(jt_run *r, sqlite3_stmt *q, int s, jt_error *err)
{
    sqlite3_bind_text(q, 1, r->e->result_set, -1, SQLITE_STATIC);
    sqlite3_bind_text(q, 2, r->e->series[s].name, -1, SQLITE_STATIC);
    sqlite3_bind_text(q, 3, r->e->series[s].clear_hash, 64, SQLITE_STATIC);
    return env_db_step_done(&r->db, q, err);
}

/* Replaces the envelope tables in one transaction: a crash leaves the old or the new. */
static jt_status record_envelope(jt_run *r, jt_error *err)
{
    sqlite3_stmt *qs = NULL, *qx = NULL, *qr = NULL, *qj = NULL;
    jt_status st = env_db_exec(
        &r->db, "BEGIN IMMEDIATE; DELETE FROM series; DELETE FROM states; DELETE FROM samples;",
        err);
    st = st == JT_OK ? env_db_prepare(&r->db, "INSERT INTO series VALUES(?,?,?,?)", &qs, err) : st;
    st = st == JT_OK
             ? env_db_prepare(&r->db, "INSERT INTO states VALUES(?,?,?,?,?,?,?,?,?,?,?)", &qx, err)
             : st;
    st = st == JT_OK
             ? env_db_prepare(&r->db, "INSERT OR REPLACE INTO result_sets VALUES(?,?,?)", &qr, err)
             : st;
    st = st == JT_OK ? env_db_prepare(&r->db, "INSERT INTO samples VALUES(?,?,?,?,?)", &qj, err)
                     : st;
    for (int s = 0; s < r->e->n_series && st == JT_OK; s++) {
        st = insert_series(r, qs, s, err);
        st = st == JT_OK ? insert_states(r, qx, s, err) : st;
        st = st == JT_OK ? insert_setup(r, qr, s, err) : st;
        st = st == JT_OK ? insert_samples(r, qj, s, err) : st;
    }
    sqlite3_finalize(qj);
    sqlite3_finalize(qs);
    sqlite3_finalize(qx);
    sqlite3_finalize(qr);
    st = st == JT_OK ? env_db_exec(&r->db, "COMMIT", err) : st;
    if (st != JT_OK) {
        sqlite3_exec(r->db.db, "ROLLBACK", NULL, NULL, NULL);
    }
    return st;
}

jt_status jt_run_open(const jt_envelope *e, const char *dir, jt_run **out, jt_error *err)
{
    *out = NULL;
    jt_run *r = calloc(1, sizeof *r);
    if (r == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, dir, 0, "", "no memory");
    }
    r->e = e;
    r->t_open = env_now();
    jt_status st = JT_OK;
    for (int s = 0; s < e->n_series && st == JT_OK; s++) {
        if (e->series[s].needs_danger && !e->series[s].has_danger) {
            st = jt_fail(err, JT_ERR_USAGE, e->path, 0, "clearance",
                         "a run keys its trajectories by the helicopter's danger volume, which "
                         "needs the meshes: load the envelope with load_clearance");
        }
    }
    st = st == JT_OK ? jt_str_copy(r->dir, sizeof r->dir, dir, err) : st;
    st = st == JT_OK ? env_db_open(&r->db, dir, e->real_path, err) : st;
    st = st == JT_OK ? alloc_hashes(r, err) : st;
    st = st == JT_OK ? record_envelope(r, err) : st;
    if (st != JT_OK) {
        jt_run_close(r);
        return st;
    }
    *out = r;
    return JT_OK;
}

void jt_run_close(jt_run *r)
{
    if (r == NULL) {
        return;
    }
    for (int s = 0; r->traj_hash != NULL && s < r->e->n_series; s++) {
        free(r->traj_hash[s]);
    }
    for (int s = 0; r->sample_hash != NULL && s < r->e->n_series; s++) {
        free(r->sample_hash[s]);
    }
    free(r->traj_hash);
    free(r->sample_hash);
    env_db_close(&r->db);
    free(r);
}

/* ---- the work lists ------------------------------------------------------------------------- */

jt_status env_exists(env_db *d, sqlite3_stmt *q, const char *a, const char *b, bool *yes,
                     jt_error *err)
{
    sqlite3_bind_text(q, 1, a, 64, SQLITE_STATIC);
    if (b != NULL) {
        sqlite3_bind_text(q, 2, b, 64, SQLITE_STATIC);
    }
    int rc = sqlite3_step(q);
    *yes = rc == SQLITE_ROW;
    sqlite3_reset(q);
    sqlite3_clear_bindings(q);
    if (rc != SQLITE_ROW && rc != SQLITE_DONE) {
        return env_db_fail(d->db, d->path, err, "database read");
    }
    return JT_OK;
}

static bool listed_before(const env_item *items, long n, const char *traj, const char *setup)
{
    for (long k = n - 1; k >= 0 && k >= n - 64; k--) { /* duplicates sit close: same series */
        if (strcmp(items[k].traj, traj) == 0 &&
            (setup == NULL || strcmp(items[k].setup, setup) == 0)) {
            return true;
        }
    }
    return false;
}

static jt_status push_item(env_work *w, int s, int i, int sample, const char *traj,
                           const char *setup, jt_error *err)
{
    if (w->n == w->cap) {
        long cap = w->cap > 0 ? 2 * w->cap : 256;
        env_item *p = realloc(w->items, sizeof *p * (size_t)cap);
        if (p == NULL) {
            return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for the work list");
        }
        w->items = p;
        w->cap = cap;
    }
    env_item *it = &w->items[w->n++];
    memset(it, 0, sizeof *it);
    it->series = s;
    it->index = i;
    it->sample = sample;
    memcpy(it->traj, traj, 65);
    if (setup != NULL) {
        memcpy(it->setup, setup, 65);
    }
    return JT_OK;
}

/* Phase A: every state whose trajectory is not stored (each distinct key once). */
jt_status env_list_simulate(jt_run *r, env_work *w, jt_error *err)
{
    sqlite3_stmt *q = NULL;
    jt_status st =
        env_db_prepare(&r->db, "SELECT status FROM trajectories WHERE hash = ?", &q, err);
    for (int s = 0; s < r->e->n_series && st == JT_OK; s++) {
        for (int i = 0; i < r->e->series[s].n_states && st == JT_OK; i++) {
            for (int j = -1; j < r->e->series[s].n_samples && st == JT_OK; j++) {
                bool have = false;
                const char *h = j < 0 ? r->traj_hash[s][i] : env_sample_hash(r, s, i, j);
                st = env_exists(&r->db, q, h, NULL, &have, err);
                if (st == JT_OK && !have && !listed_before(w->items, w->n, h, NULL)) {
                    st = push_item(w, s, i, j, h, NULL, err);
                } else if (st == JT_OK && have) {
                    w->skipped++;
                }
            }
        }
    }
    sqlite3_finalize(q);
    return st;
}

/* Phase B: every state with a flown trajectory and no result for its series' setup. */
jt_status env_list_clear(jt_run *r, env_work *w, jt_error *err)
{
    sqlite3_stmt *qc = NULL;
    jt_status st = env_db_prepare(
        &r->db, "SELECT status FROM clearance WHERE traj = ? AND setup = ?", &qc, err);
    sqlite3_stmt *qs = NULL;
    st = st == JT_OK ? env_db_prepare(&r->db,
                                      "SELECT status FROM trajectories WHERE hash = ? "
                                      "AND status = 0",
                                      &qs, err)
                     : st;
    for (int s = 0; s < r->e->n_series && st == JT_OK; s++) {
        const env_series *ser = &r->e->series[s];
        for (int i = 0; i < ser->n_states && st == JT_OK; i++) {
            for (int j = -1; j < ser->n_samples && st == JT_OK; j++) {
                const char *h = j < 0 ? r->traj_hash[s][i] : env_sample_hash(r, s, i, j);
                const char *setup = j < 0 ? ser->clear_hash : ser->samples[j].clear_hash;
                bool flown = false, done = false;
                st = env_exists(&r->db, qs, h, NULL, &flown, err);
                st = st == JT_OK && flown ? env_exists(&r->db, qc, h, setup, &done, err) : st;
                if (st == JT_OK && flown && !done && !listed_before(w->items, w->n, h, setup)) {
                    st = push_item(w, s, i, j, h, setup, err);
                } else if (st == JT_OK && done) {
                    w->skipped++;
                }
            }
        }
    }
    sqlite3_finalize(qc);
    sqlite3_finalize(qs);
    return st;
}

void env_work_free(env_work *w)
{
    for (long k = 0; k < w->n; k++) {
        env_traj_rec_free(&w->items[k].traj_rec);
        env_clear_rec_free(&w->items[k].clear_rec);
        free(w->items[k].blob);
    }
    free(w->items);
    env_trims_destroy(w->trims);
    *w = (env_work){0};
}
