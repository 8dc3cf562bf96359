/* The thread scheduler (env_sched.h): OpenMP threads take the next item from a shared counter
 * (a slow state delays nobody); whoever finishes an item commits every finished item in front of
 * the commit point, a full batch at a time, under one lock. */
#include "envelope/env_sched.h"

#include <omp.h>
#include <stdbool.h>
#include <stdlib.h>

typedef struct sched_run {
    const env_sched *s;
    omp_lock_t lock;   /* the writer's: fetch, commit and the fields below */
    unsigned char *done;
    long next_commit;  /* items before it are committed */
    jt_status status;  /* the first failure, JT_OK until then */
    jt_error err;
} sched_run;

/* Under the lock: commits whole batches of finished items from next_commit on, and the rest
 * once every item is finished. */
static void commit_ready(sched_run *r)
{
    const env_sched *s = r->s;
    while (r->status == JT_OK && r->next_commit < s->n) {
        long end = r->next_commit + s->batch < s->n ? r->next_commit + s->batch : s->n;
        long k = r->next_commit;
        while (k < end && r->done[k]) {
            k++;
        }
        if (k < end) {
            return;
        }
        r->status = s->commit(s->ctx, r->next_commit, end - r->next_commit, &r->err);
        r->next_commit = end;
    }
}

static void fail(sched_run *r, jt_status st, const jt_error *e)
{
    omp_set_lock(&r->lock);
    if (r->status == JT_OK) {
        r->status = st;
        r->err = *e;
    }
    omp_unset_lock(&r->lock);
}

static void worker(sched_run *r, long *next)
{
    const env_sched *s = r->s;
    for (;;) {
        long i;
#pragma omp atomic capture
        i = (*next)++;
        jt_error e = {0};
        jt_status st = JT_OK;
        omp_set_lock(&r->lock);
        bool stop = i >= s->n || r->status != JT_OK;
        if (!stop && s->fetch != NULL) {
            st = s->fetch(s->ctx, i, &e);
        }
        omp_unset_lock(&r->lock);
        if (stop) {
            return;
        }
        st = st == JT_OK ? s->compute(s->ctx, i, &e) : st;
        if (st != JT_OK) {
            fail(r, st, &e);
            return;
        }
        omp_set_lock(&r->lock);
        r->done[i] = 1;
        commit_ready(r);
        omp_unset_lock(&r->lock);
    }
}

jt_status env_sched_run(const env_sched *s, jt_error *err)
{
    if (s->n <= 0) {
        return JT_OK;
    }
    sched_run r = {.s = s, .done = calloc((size_t)s->n, 1)};
    if (r.done == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %ld states", s->n);
    }
    omp_init_lock(&r.lock);
    long next = 0;
    /* NOLINTNEXTLINE(clang-analyzer-deadcode.DeadStores): read by the OpenMP clause below, which the analyser does not model */
    int threads = s->threads < s->n ? s->threads : (int)s->n;
#pragma omp parallel num_threads(threads) default(none) shared(r, next)
    worker(&r, &next);
    omp_destroy_lock(&r.lock);
    free(r.done);
    if (r.status != JT_OK) {
        *err = r.err;
    }
    return r.status;
}
