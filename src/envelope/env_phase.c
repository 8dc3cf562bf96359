/* The two phases over a work list: computing an item, reading phase B's input and committing
 * results (one transaction per batch), and jt_run_execute, which runs them on threads. */
#define _POSIX_C_SOURCE 200809L
#include "envelope/env_run.h"

#include "envelope/env_sched.h"
#include "envelope/env_trims.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

env_item_case env_case_of(const env_series *s, int sample)
{
    if (sample < 0) {
        return (env_item_case){.drop = s->drop, .clear = s->clear,
                               .danger = s->has_danger ? &s->danger : NULL,
                               .clear_hash = s->clear_hash};
    }
    const env_sample *x = &s->samples[sample];
    return (env_item_case){.drop = x->drop, .clear = x->clear,
                           .danger = x->has_danger ? &x->danger : NULL,
                           .clear_hash = x->clear_hash};
}

/* A sample's flight is stored as its figures only (docs/uncertainty.md, "The run"): the
 * same pure function flies it again, bit for bit, where its samples are needed. */
static jt_status refly(const env_series *s, const env_item_case *c, env_item *it, jt_error *err)
{
    env_traj_rec rec = {0};
    jt_status st = env_compute_traj(c->drop, c->danger, c->clear, &s->states[it->index], &rec,
                                    err);
    if (st == JT_OK && (rec.status != 0 || rec.data == NULL)) {
        st = jt_fail(err, JT_ERR_INTERNAL, "", 0, "", "a stored flight failed when flown again "
                     "(%s): its inputs changed under the same key", rec.reason);
    }
    if (st == JT_OK) {
        it->blob = rec.data;
        it->blob_size = rec.size;
        it->n_samples = rec.n;
        rec.data = NULL;
    }
    env_traj_rec_free(&rec);
    return st;
}

jt_status env_compute_item(env_work *w, long i, jt_error *err)
{
    env_item *it = &w->items[i];
    const env_series *s = &w->run->e->series[it->series];
    env_item_case c = env_case_of(s, it->sample);
    if (w->phase == JT_PHASE_SIMULATE) {
        jt_trim t;
        bool shared = w->trims != NULL && (it->sample < 0 || s->samples[it->sample].same_trim) &&
                      env_trims_get(w->trims, it->series, it->index, c.drop,
                                    &s->states[it->index], &t);
        if (w->trims != NULL && !shared) {
            env_trims_own(w->trims);
        }
        jt_status st = env_compute_traj_trimmed(c.drop, shared ? &t : NULL, c.danger, c.clear,
                                                &s->states[it->index], &it->traj_rec, err);
        if (it->sample >= 0) { /* its figures only: phase B and the views fly it again */
            env_traj_rec_free(&it->traj_rec);
            it->traj_rec.size = 0;
        }
        return st;
    }
    jt_status st = it->blob == NULL ? refly(s, &c, it, err) : JT_OK;
    st = st == JT_OK ? env_compute_clear(c.drop, c.clear, it->blob, it->blob_size,
                                         it->n_samples, it->t_sep, it->sample < 0, &it->clear_rec,
                                         err)
                     : st;
    free(it->blob);
    it->blob = NULL;
    return st;
}

jt_status env_fetch_traj(env_work *w, long i, jt_error *err)
{
    env_db *d = &w->run->db;
    env_item *it = &w->items[i];
    sqlite3_stmt *q = NULL;
    jt_status st = env_db_prepare(d, "SELECT n, data, t_sep FROM trajectories WHERE hash = ?",
                                  &q, err);
    if (st != JT_OK) {
        return st;
    }
    sqlite3_bind_text(q, 1, it->traj, 64, SQLITE_STATIC);
    int rc = sqlite3_step(q);
    bool stored = false;
    if (rc == SQLITE_ROW) {
        it->n_samples = sqlite3_column_int(q, 0);
        it->t_sep = sqlite3_column_type(q, 2) == SQLITE_NULL ? INFINITY
                                                             : sqlite3_column_double(q, 2);
        stored = sqlite3_column_type(q, 1) != SQLITE_NULL; /* NULL: a sample's, flown again */
        it->blob_size = stored ? (size_t)sqlite3_column_bytes(q, 1) : 0;
        it->blob = stored ? malloc(it->blob_size > 0 ? it->blob_size : 1) : NULL;
        if (it->blob != NULL && it->blob_size > 0) {
            memcpy(it->blob, sqlite3_column_blob(q, 1), it->blob_size);
        }
    }
    st = rc != SQLITE_ROW ? env_db_fail(d->db, d->path, err, "reading a stored trajectory")
         : stored && it->blob == NULL ? jt_fail(err, JT_ERR_NOMEM, d->path, 0, "", "no memory")
                                      : JT_OK;
    sqlite3_finalize(q);
    return st;
}

/* ---- commits ------------------------------------------------------------------------------ */

static void bind_real(sqlite3_stmt *q, int col, double v)
{
    if (isfinite(v)) {
        sqlite3_bind_double(q, col, v);
    } else {
        sqlite3_bind_null(q, col); /* NaN has no SQL value; "not applicable" is NULL */
    }
}

static jt_status put_traj(env_db *d, sqlite3_stmt *q, const env_item *it, jt_error *err)
{
    const env_traj_rec *t = &it->traj_rec;
    sqlite3_bind_text(q, 1, it->traj, 64, SQLITE_STATIC);
    sqlite3_bind_int(q, 2, t->status);
    sqlite3_bind_text(q, 3, t->reason, -1, SQLITE_STATIC);
    for (int k = 0; k < ENV_TRIM_VALUES; k++) {
        bind_real(q, 4 + k, t->trim[k]);
    }
    sqlite3_bind_int(q, 11, t->status == 0 ? t->n : 0);
    if (t->data != NULL) {
        sqlite3_bind_blob(q, 12, t->data, (int)t->size, SQLITE_STATIC);
    } else {
        sqlite3_bind_null(q, 12);
    }
    for (int k = 0; k < ENV_COVER_VALUES; k++) {
        bind_real(q, 13 + k, t->cover[k]);
    }
    for (int k = 0; k < ENV_SEP_VALUES; k++) {
        bind_real(q, 13 + ENV_COVER_VALUES + k, t->sep[k]);
    }
    sqlite3_bind_int(q, 13 + ENV_COVER_VALUES + ENV_SEP_VALUES, t->left);
    sqlite3_bind_text(q, 14 + ENV_COVER_VALUES + ENV_SEP_VALUES, t->validity, -1, SQLITE_STATIC);
    for (int k = 0; k < 3; k++) {
        bind_real(q, 15 + ENV_COVER_VALUES + ENV_SEP_VALUES + k, t->ground[k]);
    }
    return env_db_step_done(d, q, err);
}

static void bind_text_or_null(sqlite3_stmt *q, int col, const char *s)
{
    if (s[0] != '\0') {
        sqlite3_bind_text(q, col, s, -1, SQLITE_STATIC);
    } else {
        sqlite3_bind_null(q, col);
    }
}

static void bind_text_ok(sqlite3_stmt *q, int col, bool ok, const char *s)
{
    bind_text_or_null(q, col, ok ? s : "");
}

static jt_status put_clear(env_db *d, sqlite3_stmt *q, const env_item *it, jt_error *err)
{
    const env_clear_rec *c = &it->clear_rec;
    int k = 1;
    sqlite3_bind_text(q, k++, it->traj, 64, SQLITE_STATIC);
    sqlite3_bind_text(q, k++, it->setup, 64, SQLITE_STATIC);
    sqlite3_bind_int(q, k++, c->status);
    sqlite3_bind_text(q, k++, c->reason, -1, SQLITE_STATIC);
    sqlite3_bind_text(q, k++, c->result, -1, SQLITE_STATIC);
    const bool ok = c->status == 0;
    const double reals[] = {c->t_separation, c->t_clear, c->min_distance, c->t_min};
    for (size_t j = 0; j < sizeof reals / sizeof reals[0]; j++) {
        bind_real(q, k++, ok ? reals[j] : NAN);
    }
    bind_text_ok(q, k++, ok, c->min_part_heli);
    bind_text_ok(q, k++, ok, c->min_part_store);
    bind_real(q, k++, ok ? c->min_bound : NAN);
    bind_real(q, k++, ok ? c->d_pass : NAN);
    bind_real(q, k++, ok ? c->t_pass : NAN);
    bind_text_ok(q, k++, ok, c->pass_part_heli);
    bind_text_ok(q, k++, ok, c->pass_part_store);
    bind_real(q, k++, ok ? c->carriage_distance : NAN);
    bind_text_ok(q, k++, ok, c->carriage_part);
    bind_real(q, k++, ok ? c->t_margin : NAN);
    bind_text_ok(q, k++, ok, c->margin_part);
    bind_real(q, k++, ok ? c->t_contact : NAN);
    sqlite3_bind_int(q, k++, ok ? c->recontact : 0);
    bind_text_ok(q, k++, ok, c->contact_part_heli);
    bind_text_ok(q, k++, ok, c->contact_part_store);
    bind_real(q, k++, ok ? c->energy_seed : NAN);
    bind_real(q, k++, ok ? c->energy_normal : NAN);
    bind_real(q, k++, ok ? c->normal_speed : NAN);
    for (int j = 0; j < 9; j++) {
        bind_real(q, k++, ok ? c->contact_state[j] : NAN);
    }
    sqlite3_bind_int64(q, k++, ok ? c->checks : 0);
    sqlite3_bind_int(q, k++, ok ? c->n_history : 0);
    sqlite3_bind_int(q, k++, ok ? c->n_history_parts : 0);
    if (ok && c->history != NULL) {
        sqlite3_bind_blob(q, k, c->history, (int)c->history_size, SQLITE_STATIC);
    } else {
        sqlite3_bind_null(q, k);
    }
    return env_db_step_done(d, q, err);
}

/* ?, repeated: the placeholders of a table's columns */
#define P5 "?,?,?,?,?,"
#define P10 P5 P5
static const char SQL_PUT_TRAJ[] = "INSERT OR REPLACE INTO trajectories VALUES(" P10 P10 P10
                                   "?)";
static const char SQL_PUT_CLEAR[] = "INSERT OR REPLACE INTO clearance VALUES(" P10 P10 P10
                                    "?,?,?,?,?,?,?,?,?,?)";

static void count_item(env_work *w, const env_item *it)
{
    w->done++;
    if (w->phase == JT_PHASE_SIMULATE) {
        w->failed += it->traj_rec.status != 0;
    } else {
        w->failed += it->clear_rec.status != 0;
        w->collisions += strcmp(it->clear_rec.result, "collision") == 0;
    }
}

static void report(const env_work *w)
{
    if (w->opts->progress == NULL) {
        return;
    }
    jt_run_progress p = {.phase = w->phase, .done = w->done, .total = w->n,
                         .skipped = w->skipped, .failed = w->failed,
                         .collisions = w->collisions, .elapsed = env_now() - w->t_start};
    w->opts->progress(w->opts->progress_ctx, &p);
}

jt_status env_commit(env_work *w, long first, long count, jt_error *err)
{
    env_db *d = &w->run->db;
    sqlite3_stmt *q = NULL;
    bool sim = w->phase == JT_PHASE_SIMULATE;
    jt_status st = env_db_exec(d, "BEGIN IMMEDIATE", err);
    st = st == JT_OK ? env_db_prepare(d, sim ? SQL_PUT_TRAJ : SQL_PUT_CLEAR, &q, err) : st;
    for (long k = first; k < first + count && st == JT_OK; k++) {
        st = sim ? put_traj(d, q, &w->items[k], err) : put_clear(d, q, &w->items[k], err);
    }
    sqlite3_finalize(q);
    st = st == JT_OK ? env_db_exec(d, "COMMIT", err) : st;
    if (st != JT_OK) {
        sqlite3_exec(d->db, "ROLLBACK", NULL, NULL, NULL);
        return st;
    }
    for (long k = first; k < first + count; k++) {
        count_item(w, &w->items[k]);
        env_traj_rec_free(&w->items[k].traj_rec);
        env_clear_rec_free(&w->items[k].clear_rec);
    }
    report(w);
    return JT_OK;
}

/* ---- on threads ----------------------------------------------------------------------------- */

static jt_status sched_fetch(void *ctx, long i, jt_error *err)
{
    return env_fetch_traj(ctx, i, err);
}

static jt_status sched_compute(void *ctx, long i, jt_error *err)
{
    return env_compute_item(ctx, i, err);
}

static jt_status sched_commit(void *ctx, long first, long count, jt_error *err)
{
    return env_commit(ctx, first, count, err);
}

int env_threads(const jt_run_opts *o)
{
    return o->threads > 0 ? o->threads : omp_get_num_procs();
}

int env_batch(const jt_run_opts *o) { return o->batch > 0 ? o->batch : 32; }

static jt_status run_phase(jt_run *r, const jt_run_opts *o, int phase, env_work *w,
                           jt_error *err)
{
    *w = (env_work){.phase = phase, .opts = o, .run = r, .t_start = env_now()};
    jt_status st = phase == JT_PHASE_SIMULATE ? env_list_simulate(r, w, err)
                                              : env_list_clear(r, w, err);
    st = st == JT_OK && phase == JT_PHASE_SIMULATE ? env_trims_create(r->e, &w->trims, err) : st;
    if (st != JT_OK) {
        return st;
    }
    report(w);
    env_sched s = {.n = w->n, .threads = env_threads(o), .batch = env_batch(o), .ctx = w,
                   .fetch = phase == JT_PHASE_CLEAR ? sched_fetch : NULL,
                   .compute = sched_compute, .commit = sched_commit};
    st = env_sched_run(&s, err);
    w->trims_made = w->trims != NULL ? w->trims->made + w->trims->own : 0;
    env_trims_destroy(w->trims);
    w->trims = NULL;
    return st;
}

static jt_status check_phases(const jt_run *r, const jt_run_opts *o, jt_error *err)
{
    if ((o->phases & (JT_PHASE_SIMULATE | JT_PHASE_CLEAR)) == 0) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "phases", "no phase asked for");
    }
    for (int s = 0; (o->phases & JT_PHASE_SIMULATE) && s < r->e->n_series; s++) {
        if (r->e->series[s].needs_danger && !r->e->series[s].has_danger) {
            return jt_fail(err, JT_ERR_USAGE, r->e->path, 0, "clearance",
                           "the simulation phase ends each flight at the helicopter's danger "
                           "volume, which needs the meshes: load the envelope with "
                           "load_clearance");
        }
    }
    for (int s = 0; (o->phases & JT_PHASE_CLEAR) && s < r->e->n_series; s++) {
        if (r->e->series[s].clear == NULL) {
            return jt_fail(err, JT_ERR_USAGE, r->e->path, 0, "clearance",
                           "the clearance phase needs the meshes: load the envelope with "
                           "load_clearance");
        }
    }
    return JT_OK;
}

jt_status jt_run_execute(jt_run *r, const jt_run_opts *opts, jt_run_stats *stats, jt_error *err)
{
    jt_run_stats z = {.threads = env_threads(opts), .ranks = 1};
    jt_status st = check_phases(r, opts, err);
    double t0 = env_now();
    for (int phase = JT_PHASE_SIMULATE; phase <= JT_PHASE_CLEAR && st == JT_OK; phase *= 2) {
        if (!(opts->phases & (unsigned)phase)) {
            continue;
        }
        env_work w;
        double t = env_now();
        st = run_phase(r, opts, phase, &w, err);
        bool sim = phase == JT_PHASE_SIMULATE;
        *(sim ? &z.simulated : &z.cleared) = w.done;
        *(sim ? &z.skipped_simulate : &z.skipped_clear) = w.skipped;
        *(sim ? &z.wall_simulate : &z.wall_clear) = env_now() - t;
        z.trims += sim ? w.trims_made : 0;
        env_work_free(&w);
    }
    z.wall_total = env_now() - t0;
    *stats = z;
    return st == JT_OK ? jt_run_write_outputs(r, stats, err) : st;
}
