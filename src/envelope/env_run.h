/* Private to src/envelope: an open run, its work lists and the phases' commits (shared by the
 * thread scheduler and the MPI driver). */
#ifndef JT_ENV_RUN_H
#define JT_ENV_RUN_H

#include "envelope/env_case.h"
#include "envelope/env_compute.h"
#include "envelope/env_db.h"

struct jt_run {
    const jt_envelope *e;
    char dir[4096];
    env_db db;
    char (**traj_hash)[65]; /* [series][state]: the state's trajectory key */
    char (**sample_hash)[65]; /* [series][sample * n_states + state]: a sample's (none: NULL) */
    double t_open;
};

/* One state to compute: its first occurrence (states of equal key are computed once). */
typedef struct env_item {
    int series, index;
    int sample; /* the uncertainty's sample, -1 for the nominal case */
    char traj[65], setup[65];
    env_traj_rec traj_rec;   /* phase A's result */
    unsigned char *blob;     /* phase B's input: the stored trajectory; NULL when only its
                                figures are stored (a sample's): phase B flies it again */
    size_t blob_size;
    int n_samples;
    double t_sep;            /* phase B's input: t_s (INFINITY: a hang-up) */
    env_clear_rec clear_rec; /* phase B's result */
} env_item;

typedef struct env_work {
    long n, cap;
    env_item *items;
    long skipped;            /* found finished */
    long done, failed, collisions;
    int phase;
    double t_start;
    const jt_run_opts *opts;
    jt_run *run;
    struct env_trims *trims; /* phase A: the states' trims shared by their samples (NULL:
                                each flight trims itself) */
    long trims_made;
} env_work;

/* One series' verdicts, as the summary counts them. */
typedef struct env_counts {
    long clear, margin, collisions, hang_ups, undetermined, failed, pending;
    long extrapolated; /* flown states whose inflow lies beyond a polar's coverage warning */
} env_counts;

double env_now(void);
/* The trajectory key of sample j of state i of series s. */
const char *env_sample_hash(const jt_run *r, int s, int i, int j);
int env_threads(const jt_run_opts *o);
int env_batch(const jt_run_opts *o);
/* summary-<series>.csv of every series; per_series[s] counts its verdicts. */
jt_status env_write_summaries(jt_run *r, env_counts *per_series, jt_error *err);
jt_status env_list_simulate(jt_run *r, env_work *w, jt_error *err);
jt_status env_list_clear(jt_run *r, env_work *w, jt_error *err);
void env_work_free(env_work *w);
jt_status env_exists(env_db *d, sqlite3_stmt *q, const char *a, const char *b, bool *yes,
                     jt_error *err);

/* What item it is computed with: its series' cases, or its sample's. */
typedef struct env_item_case {
    const jt_drop_case *drop;
    const jt_clear_case *clear;
    const jt_danger_volume *danger; /* NULL: none */
    const char *clear_hash;
} env_item_case;
env_item_case env_case_of(const env_series *s, int sample);

/* Phase B's input of item i, read from the database. */
jt_status env_fetch_traj(env_work *w, long i, jt_error *err);
/* Stores items first .. first + count - 1 of the phase in one transaction, frees their
 * results, reports progress. */
jt_status env_commit(env_work *w, long first, long count, jt_error *err);
/* Computes item i of the phase. */
jt_status env_compute_item(env_work *w, long i, jt_error *err);

#endif
