/* Private to src/envelope: the uncertainty's outputs of a run (env_uq_out.c), written beside
 * the summaries from the database alone. */
#ifndef JT_ENV_UQ_OUT_H
#define JT_ENV_UQ_OUT_H

#include "envelope/env_run.h"

#include <stdio.h>

#define ENV_UQ_CONFIDENCE 0.95 /* of each one-sided Clopper-Pearson bound */

/* The summary's extra columns, after reason, when a series has samples. */
extern const char *const ENV_UQ_HEADER;

typedef struct env_uq_sample {
    char result[16]; /* the sample's verdict, as a state's */
    double d_pass, min_distance, energy; /* m, m, J (energy_normal); NaN: none */
} env_uq_sample;

/* One state's figures. p_*: the estimate, the lower and the upper bound. */
typedef struct env_uq_row {
    int n, undecided, pending;
    double p_collision[3], p_unsafe[3];
    double q[3]; /* d_pass at 5, 50, 95 % (m; a collision counts 0 m) */
    int worst;   /* -1: none */
} env_uq_row;

typedef struct env_uq_rank {
    double sum, max_abs; /* of rho over the states where it is defined */
    int states;
} env_uq_rank;

typedef struct env_uq_order {
    int index;
    double key;
} env_uq_order;

typedef struct env_uq_ctx {
    env_db *db;
    const jt_envelope *e;
    int series, n; /* n: samples per state, 0 for none (then every call does nothing) */
    char dir[4096];
    sqlite3_stmt *q;
    env_uq_sample *sample;
    double *pass, *x, *y; /* scratch: 2n, n, n */
    env_uq_rank *rank_pass, *rank_collision; /* per parameter */
    int states, pending;
} env_uq_ctx;

jt_status env_uq_begin(jt_run *r, int s, env_uq_ctx *c, jt_error *err);
/* State i's columns into the summary's row (after its reason) and its samples file. */
jt_status env_uq_state(env_uq_ctx *c, int i, FILE *summary, jt_error *err);
/* The series' sensitivity file; frees c. */
jt_status env_uq_finish(env_uq_ctx *c, jt_error *err);
void env_uq_end(env_uq_ctx *c);
/* State i's figures alone (series s without samples: row->n 0), for the readers of a run. */
jt_status env_uq_stats(env_db *db, const jt_envelope *e, int s, int i, env_uq_row *row,
                       jt_error *err);

#endif
