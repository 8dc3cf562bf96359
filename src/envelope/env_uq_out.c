/* What a run writes of its uncertainty (docs/uncertainty.md, "Results"), from the database
 * alone like the summaries: per state the probabilities and quantiles in the summary's last
 * columns and the samples file RUNDIR/uncertainty/<series>-state-<N>.csv, and per series the
 * parameters ranked by their rank correlation with d_pass and with a collision. */
#define _POSIX_C_SOURCE 200809L
#include "envelope/env_uq_out.h"

#include "core/util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static const char SQL_SAMPLES[] =
    "SELECT j.sample, t.status, c.status, c.result, c.d_pass, c.min_distance, c.energy_normal"
    " FROM samples j LEFT JOIN trajectories t ON t.hash = j.traj"
    " LEFT JOIN clearance c ON c.traj = j.traj AND c.setup = j.setup"
    " WHERE j.series = ? AND j.idx = ? ORDER BY j.sample";

const char *const ENV_UQ_HEADER =
    "p_collision,p_collision_low,p_collision_high,p_unsafe,p_unsafe_low,p_unsafe_high,"
    "d_pass_q05_m,d_pass_q50_m,d_pass_q95_m,worst_sample,samples,samples_undecided";

static double column_or_nan(sqlite3_stmt *q, int col)
{
    return sqlite3_column_type(q, col) == SQLITE_NULL ? NAN : sqlite3_column_double(q, col);
}

/* A sample's verdict as the summary gives a state's: pending until flown and checked. */
static void sample_result(sqlite3_stmt *q, char out[16])
{
    const char *r = sqlite3_column_type(q, 1) == SQLITE_NULL   ? "pending"
                    : sqlite3_column_int(q, 1) != 0             ? "failed"
                    : sqlite3_column_type(q, 2) == SQLITE_NULL ? "pending"
                                                                : (const char *)
                                                                      sqlite3_column_text(q, 3);
    snprintf(out, 16, "%s", r != NULL ? r : "failed");
}

static jt_status read_samples(env_uq_ctx *c, int i, jt_error *err)
{
    sqlite3_bind_int(c->q, 1, c->series + 1);
    sqlite3_bind_int(c->q, 2, i);
    int rc, n = 0;
    while ((rc = sqlite3_step(c->q)) == SQLITE_ROW && n < c->n) {
        env_uq_sample *x = &c->sample[n++];
        sample_result(c->q, x->result);
        x->d_pass = column_or_nan(c->q, 4);
        x->min_distance = column_or_nan(c->q, 5);
        x->energy = column_or_nan(c->q, 6);
    }
    sqlite3_reset(c->q);
    if (rc != SQLITE_DONE && rc != SQLITE_ROW) {
        return env_db_fail(c->db->db, c->db->path, err, "reading the samples");
    }
    if (n != c->n) {
        return jt_fail(err, JT_ERR_INPUT, c->db->path, 0, "samples",
                       "state %d of series %s has %d uncertainty samples in the run, but its "
                       "case asks for %d: the case changed since the run; run it again "
                       "(jettison run)", i, c->e->series[c->series].name, n, c->n);
    }
    return JT_OK;
}

static bool is(const env_uq_sample *x, const char *r) { return strcmp(x->result, r) == 0; }

/* Could not be judged: counted as a collision and as unsafe (docs/uncertainty.md). */
static bool undecided(const env_uq_sample *x)
{
    return is(x, "failed") || is(x, "undetermined") || is(x, "pending");
}

/* The distance a quantile is taken of: 0 for a collision, none (NaN) without a pass. */
static double pass_of(const env_uq_sample *x)
{
    return is(x, "collision") ? 0.0 : undecided(x) ? NAN : x->d_pass;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Quantile p of sorted v[n] by linear interpolation between order statistics (Hyndman and
 * Fan's type 7, NumPy's default). */
static double quantile(const double *v, int n, double p)
{
    double h = (n - 1) * p;
    int lo = (int)floor(h);
    int hi = lo + 1 < n ? lo + 1 : lo;
    return v[lo] + (h - lo) * (v[hi] - v[lo]);
}

/* The worst sample: the collision of the most normal energy, else the closest pass; the lowest
 * index among equals. */
static int worst_of(const env_uq_sample *s, int n)
{
    int w = -1;
    for (int j = 0; j < n; j++) {
        if (is(&s[j], "collision")) {
            double e = isfinite(s[j].energy) ? s[j].energy : 0.0;
            double we = w >= 0 && isfinite(s[w].energy) ? s[w].energy : 0.0;
            if (w < 0 || !is(&s[w], "collision") || e > we) {
                w = j;
            }
        } else if (isfinite(pass_of(&s[j])) && (w < 0 || (!is(&s[w], "collision") &&
                                                          pass_of(&s[j]) < pass_of(&s[w])))) {
            w = j;
        }
    }
    return w;
}

static void stats_of(env_uq_ctx *c, env_uq_row *row, jt_error *err)
{
    int n = c->n, m = 0, k_col = 0, k_unsafe = 0;
    *row = (env_uq_row){.n = n, .worst = worst_of(c->sample, n)};
    for (int j = 0; j < n; j++) {
        const env_uq_sample *x = &c->sample[j];
        row->undecided += undecided(x);
        row->pending += is(x, "pending");
        k_col += is(x, "collision") || undecided(x);
        k_unsafe += !is(x, "clear");
        double d = pass_of(x);
        if (isfinite(d)) {
            c->pass[m++] = d;
        }
    }
    qsort(c->pass, (size_t)m, sizeof *c->pass, cmp_double);
    const double p[3] = {0.05, 0.5, 0.95};
    for (int k = 0; k < 3; k++) {
        row->q[k] = m > 0 ? quantile(c->pass, m, p[k]) : NAN;
    }
    row->p_collision[0] = (double)k_col / n;
    row->p_unsafe[0] = (double)k_unsafe / n;
    jt_uq_clopper_pearson(k_col, n, ENV_UQ_CONFIDENCE, &row->p_collision[1],
                          &row->p_collision[2], err);
    jt_uq_clopper_pearson(k_unsafe, n, ENV_UQ_CONFIDENCE, &row->p_unsafe[1], &row->p_unsafe[2],
                          err);
}

static void put_num(FILE *fp, double v)
{
    if (isfinite(v)) {
        fprintf(fp, ",%.9g", v);
    } else {
        fputc(',', fp);
    }
}

/* The summary's uncertainty columns of a state; empty probabilities while a sample is
 * pending (a probability of what was not all flown would be no probability). */
static void put_row(FILE *fp, const env_uq_row *row)
{
    bool done = row->pending == 0;
    for (int k = 0; k < 3; k++) {
        put_num(fp, done ? row->p_collision[k] : NAN);
    }
    for (int k = 0; k < 3; k++) {
        put_num(fp, done ? row->p_unsafe[k] : NAN);
    }
    for (int k = 0; k < 3; k++) {
        put_num(fp, row->q[k]);
    }
    if (row->worst >= 0) {
        fprintf(fp, ",%d", row->worst);
    } else {
        fputc(',', fp);
    }
    fprintf(fp, ",%d,%d", row->n, row->undecided);
}

static void put_exact(FILE *fp, double v)
{
    char t[40];
    if (isfinite(v)) {
        fprintf(fp, ",%s", jt_format_exact_plain(v, t, sizeof t));
    } else {
        fputc(',', fp);
    }
}

/* The samples file of state i: each sample's values (SI, exact: a row put back into the case
 * replays the sample bit for bit), verdict and distances. */
static jt_status write_samples_file(const env_uq_ctx *c, int i, jt_error *err)
{
    const env_series *s = &c->e->series[c->series];
    int np = jt_uq_parameters(s->uq);
    char path[4096];
    if (!jt_pathf(path, sizeof path, "%s/%s-state-%d.csv", c->dir, s->name, i)) {
        return jt_fail(err, JT_ERR_USAGE, c->dir, 0, "", "run folder path too long");
    }
    jt_atomic_file f;
    jt_status st = jt_atomic_open(&f, path, err);
    if (st != JT_OK) {
        return st;
    }
    fprintf(f.fp, "sample");
    for (int k = 0; k < np; k++) {
        fprintf(f.fp, ",%s", jt_uq_key(s->uq, k));
    }
    fprintf(f.fp, ",result,d_pass_m,min_distance_m\n");
    for (int j = 0; j < c->n; j++) {
        fprintf(f.fp, "%d", j);
        for (int k = 0; k < np; k++) {
            put_exact(f.fp, s->sample_si[(size_t)j * (size_t)np + (size_t)k]);
        }
        const env_uq_sample *x = &c->sample[j];
        fprintf(f.fp, ",%s", x->result);
        put_exact(f.fp, x->d_pass);
        put_exact(f.fp, x->min_distance);
        fputc('\n', f.fp);
    }
    return jt_atomic_commit(&f, err);
}

/* Spearman's rho of parameter k with y over the samples where y is finite; NaN where it
 * varies too little to rank (fewer than 3 such samples, or y constant). */
static double state_rho(env_uq_ctx *c, const double *y, int k)
{
    const env_series *s = &c->e->series[c->series];
    int np = jt_uq_parameters(s->uq), m = 0;
    for (int j = 0; j < c->n; j++) {
        if (isfinite(y[j])) {
            c->x[m] = s->sample_si[(size_t)j * (size_t)np + (size_t)k];
            c->y[m++] = y[j];
        }
    }
    double rho = NAN;
    jt_error ignored = {0};
    if (m < 3 || jt_uq_spearman(c->x, c->y, m, &rho, &ignored) != JT_OK) {
        return NAN;
    }
    return rho;
}

static void accumulate(env_uq_rank *acc, double rho)
{
    if (isfinite(rho)) {
        acc->sum += rho;
        acc->states++;
        acc->max_abs = fmax(acc->max_abs, fabs(rho));
    }
}

/* The state's rho of each parameter with d_pass and with a collision: into the series' sums,
 * and with `sensitivity: states` into the state's own file. */
static jt_status add_sensitivity(env_uq_ctx *c, int i, jt_error *err)
{
    const env_series *s = &c->e->series[c->series];
    int np = jt_uq_parameters(s->uq);
    double *d = c->pass; /* free again: the quantiles are taken */
    double *hit = d + c->n;
    for (int j = 0; j < c->n; j++) {
        d[j] = pass_of(&c->sample[j]);
        hit[j] = is(&c->sample[j], "collision") || undecided(&c->sample[j]) ? 1.0 : 0.0;
    }
    bool own = jt_uq_per_state_sensitivity(s->uq);
    char path[4096];
    jt_atomic_file f;
    jt_status st = JT_OK;
    if (own && !jt_pathf(path, sizeof path, "%s/%s-state-%d-sensitivity.csv", c->dir, s->name,
                         i)) {
        return jt_fail(err, JT_ERR_USAGE, c->dir, 0, "", "run folder path too long");
    }
    st = own ? jt_atomic_open(&f, path, err) : st;
    if (st != JT_OK) {
        return st;
    }
    if (own) {
        fprintf(f.fp, "parameter,rho_d_pass,rho_collision\n");
    }
    for (int k = 0; k < np; k++) {
        double rd = state_rho(c, d, k), rc = state_rho(c, hit, k);
        accumulate(&c->rank_pass[k], rd);
        accumulate(&c->rank_collision[k], rc);
        if (own) {
            fprintf(f.fp, "%s", jt_uq_key(s->uq, k));
            put_num(f.fp, rd);
            put_num(f.fp, rc);
            fputc('\n', f.fp);
        }
    }
    return own ? jt_atomic_commit(&f, err) : JT_OK;
}

static jt_status alloc_ctx(env_db *db, const jt_envelope *e, int s, env_uq_ctx *c,
                           jt_error *err)
{
    const env_series *ser = &e->series[s];
    *c = (env_uq_ctx){.db = db, .e = e, .series = s, .n = ser->n_samples};
    if (c->n == 0) {
        return JT_OK;
    }
    int np = jt_uq_parameters(ser->uq);
    c->sample = calloc((size_t)c->n, sizeof *c->sample);
    c->pass = malloc(sizeof(double) * 2 * (size_t)c->n);
    c->x = malloc(sizeof(double) * (size_t)c->n);
    c->y = malloc(sizeof(double) * (size_t)c->n);
    c->rank_pass = calloc((size_t)(np > 0 ? np : 1), sizeof *c->rank_pass);
    c->rank_collision = calloc((size_t)(np > 0 ? np : 1), sizeof *c->rank_collision);
    if (c->sample == NULL || c->pass == NULL || c->x == NULL || c->y == NULL ||
        c->rank_pass == NULL || c->rank_collision == NULL) {
        env_uq_end(c);
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %d samples", c->n);
    }
    jt_status st = env_db_prepare(db, SQL_SAMPLES, &c->q, err);
    if (st != JT_OK) {
        env_uq_end(c);
    }
    return st;
}

jt_status env_uq_begin(jt_run *r, int s, env_uq_ctx *c, jt_error *err)
{
    jt_status st = alloc_ctx(&r->db, r->e, s, c, err);
    if (st != JT_OK || c->n == 0) {
        return st;
    }
    bool main_set = strcmp(r->e->result_set, "main") == 0;
    if (!(main_set ? jt_pathf(c->dir, sizeof c->dir, "%s/uncertainty", r->dir)
                   : jt_pathf(c->dir, sizeof c->dir, "%s/%s/uncertainty", r->dir,
                              r->e->result_set))) {
        env_uq_end(c);
        return jt_fail(err, JT_ERR_USAGE, r->dir, 0, "", "run folder path too long");
    }
    mkdir(c->dir, 0777); /* exists already, or the first file's open names the failure */
    return JT_OK;
}

jt_status env_uq_stats(env_db *db, const jt_envelope *e, int s, int i, env_uq_row *row,
                       jt_error *err)
{
    env_uq_ctx c;
    *row = (env_uq_row){.worst = -1};
    jt_status st = alloc_ctx(db, e, s, &c, err);
    if (st != JT_OK || c.n == 0) {
        return st;
    }
    st = read_samples(&c, i, err);
    if (st == JT_OK) {
        stats_of(&c, row, err);
    }
    env_uq_end(&c);
    return st;
}

jt_status env_uq_state(env_uq_ctx *c, int i, FILE *summary, jt_error *err)
{
    if (c->n == 0) {
        return JT_OK;
    }
    jt_status st = read_samples(c, i, err);
    env_uq_row row;
    if (st == JT_OK) {
        stats_of(c, &row, err);
        put_row(summary, &row);
        c->states++;
        c->pending += row.pending > 0;
        st = row.pending == 0 ? add_sensitivity(c, i, err) : st;
    }
    return st == JT_OK ? write_samples_file(c, i, err) : st;
}

static int by_effect(const void *a, const void *b)
{
    const env_uq_order *x = a, *y = b;
    if (x->key != y->key) {
        return (x->key < y->key) - (x->key > y->key); /* larger |mean rho| first */
    }
    return (x->index > y->index) - (x->index < y->index);
}

static double mean_abs(const env_uq_rank *r)
{
    return r->states > 0 ? fabs(r->sum / r->states) : 0.0;
}

/* sensitivity-<series>.csv: the parameters by the mean over the states of Spearman's rho with
 * d_pass, the largest first; then the same with the collision. */
static jt_status write_sensitivity(const env_uq_ctx *c, jt_error *err)
{
    const env_series *s = &c->e->series[c->series];
    int np = jt_uq_parameters(s->uq);
    env_uq_order *o = malloc(sizeof *o * (size_t)(np > 0 ? np : 1));
    char path[4096];
    if (o == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory");
    }
    for (int k = 0; k < np; k++) {
        o[k] = (env_uq_order){.index = k, .key = mean_abs(&c->rank_pass[k])};
    }
    qsort(o, (size_t)np, sizeof *o, by_effect);
    jt_status st = jt_pathf(path, sizeof path, "%s/sensitivity-%s.csv", c->dir, s->name)
                       ? JT_OK
                       : jt_fail(err, JT_ERR_USAGE, c->dir, 0, "", "run folder path too long");
    jt_atomic_file f;
    st = st == JT_OK ? jt_atomic_open(&f, path, err) : st;
    if (st != JT_OK) {
        free(o);
        return st;
    }
    fprintf(f.fp, "rank,parameter,rho_d_pass_mean,rho_d_pass_max_abs,states_d_pass,"
                  "rho_collision_mean,rho_collision_max_abs,states_collision\n");
    for (int r = 0; r < np; r++) {
        const env_uq_rank *a = &c->rank_pass[o[r].index], *b = &c->rank_collision[o[r].index];
        fprintf(f.fp, "%d,%s", r + 1, jt_uq_key(s->uq, o[r].index));
        put_num(f.fp, a->states > 0 ? a->sum / a->states : NAN);
        put_num(f.fp, a->states > 0 ? a->max_abs : NAN);
        fprintf(f.fp, ",%d", a->states);
        put_num(f.fp, b->states > 0 ? b->sum / b->states : NAN);
        put_num(f.fp, b->states > 0 ? b->max_abs : NAN);
        fprintf(f.fp, ",%d\n", b->states);
    }
    free(o);
    return jt_atomic_commit(&f, err);
}

jt_status env_uq_finish(env_uq_ctx *c, jt_error *err)
{
    jt_status st = c->n > 0 ? write_sensitivity(c, err) : JT_OK;
    env_uq_end(c);
    return st;
}

void env_uq_end(env_uq_ctx *c)
{
    sqlite3_finalize(c->q);
    free(c->sample);
    free(c->pass);
    free(c->x);
    free(c->y);
    free(c->rank_pass);
    free(c->rank_collision);
    c->q = NULL;
    c->sample = NULL;
    c->pass = c->x = c->y = NULL;
    c->rank_pass = c->rank_collision = NULL;
}
