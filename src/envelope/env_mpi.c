/* Envelope runs across MPI ranks (docs/envelope.md, "MPI"). Rank 0 owns the database: it makes
 * the work lists, hands out chunks of states on request, stores the results in state order in
 * the same batches as a threaded run, and writes the outputs; the other ranks compute (each on
 * -j threads, one by default). Every rank loads the case itself. Messages are byte buffers of
 * the record structs: ranks run the same binary on the same kind of machine, as MPI jobs do.
 * Rank 0 polls for messages with a short sleep, so that on an oversubscribed machine it does
 * not take a core from the ranks that compute. */
#define _POSIX_C_SOURCE 200809L
#include "envelope/env_run.h"
#include "envelope/env_trims.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

bool jt_mpi_launched(void)
{
    static const char *const vars[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"};
    for (size_t i = 0; i < sizeof vars / sizeof vars[0]; i++) {
        const char *v = getenv(vars[i]);
        if (v != NULL && atoi(v) > 1) {
            return true;
        }
    }
    const char *slurm = getenv("SLURM_NTASKS");
    return getenv("SLURM_STEP_ID") != NULL && slurm != NULL && atoi(slurm) > 1;
}

#ifndef JT_HAVE_MPI

jt_status jt_run_execute_mpi(const jt_envelope *e, const char *dir, const jt_run_opts *opts,
                             jt_run_stats *stats, int *rank, jt_error *err)
{
    (void)e, (void)dir, (void)opts, (void)stats;
    *rank = 0;
    return jt_fail(err, JT_ERR_USAGE, "", 0, "", "this jettison was built without MPI: "
                   "rebuild with Open MPI (libopenmpi-dev) installed, or run on threads (-j)");
}

#else

#include <mpi.h>
#include <time.h>

enum { TAG_REQUEST = 1, TAG_WORK = 2, TAG_RESULT = 3, TAG_ERROR = 4 };

/* ---- byte buffers -------------------------------------------------------------------------- */

typedef struct buf {
    unsigned char *p;
    size_t len, cap, pos;
    bool bad;
} buf;

/* Room for n more bytes. */
static bool reserve(buf *b, size_t n)
{
    if (b->bad) {
        return false;
    }
    if (b->len + n > b->cap) {
        size_t cap = b->cap > 0 ? b->cap : 4096;
        while (cap < b->len + n) {
            cap *= 2;
        }
        unsigned char *q = realloc(b->p, cap);
        if (q == NULL) {
            b->bad = true;
            return false;
        }
        b->p = q;
        b->cap = cap;
    }
    return true;
}

static void put(buf *b, const void *data, size_t n)
{
    if (n > 0 && reserve(b, n)) {
        memcpy(b->p + b->len, data, n);
        b->len += n;
    }
}

static bool get(buf *b, void *data, size_t n)
{
    if (b->pos + n > b->len) {
        b->bad = true;
        return false;
    }
    memcpy(data, b->p + b->pos, n);
    b->pos += n;
    return true;
}

/* A copy of n bytes of b (malloc'ed; NULL when n is 0 or on failure). */
static unsigned char *get_blob(buf *b, size_t n)
{
    unsigned char *q = n > 0 ? malloc(n) : NULL;
    if (n > 0 && (q == NULL || !get(b, q, n))) {
        free(q);
        b->bad = true;
        return NULL;
    }
    return q;
}

static int send_buf(const buf *b, int to, int tag)
{
    return MPI_Send(b->p, (int)b->len, MPI_BYTE, to, tag, MPI_COMM_WORLD);
}

/* Receives the next message from anyone (from: MPI_ANY_SOURCE) into b; polls and sleeps a
 * little between polls on rank 0. */
static int recv_buf(buf *b, int from, bool poll, MPI_Status *status)
{
    int flag = 0;
    while (poll && !flag) {
        MPI_Iprobe(from, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, status);
        if (!flag) {
            nanosleep(&(struct timespec){.tv_nsec = 200000}, NULL);
        }
    }
    if (!poll) {
        MPI_Probe(from, MPI_ANY_TAG, MPI_COMM_WORLD, status);
    }
    int n = 0;
    MPI_Get_count(status, MPI_BYTE, &n);
    b->len = b->pos = 0;
    b->bad = false;
    if (!reserve(b, (size_t)n + 1)) {
        return MPI_ERR_NO_MEM;
    }
    b->len = (size_t)n;
    return MPI_Recv(b->p, n, MPI_BYTE, status->MPI_SOURCE, status->MPI_TAG, MPI_COMM_WORLD,
                    MPI_STATUS_IGNORE);
}

/* ---- items and records on the wire -------------------------------------------------------- */

typedef struct wire_item {
    long i;
    int series, index, sample, n_samples;
    double t_sep;
    char traj[65], setup[65];
    size_t blob_size;
} wire_item;

static void put_item(buf *b, long i, const env_item *it)
{
    wire_item h = {.i = i, .series = it->series, .index = it->index, .sample = it->sample,
                   .n_samples = it->n_samples, .t_sep = it->t_sep, .blob_size = it->blob_size};
    memcpy(h.traj, it->traj, 65);
    memcpy(h.setup, it->setup, 65);
    put(b, &h, sizeof h);
    put(b, it->blob, it->blob_size);
}

static bool get_item(buf *b, long *i, env_item *it)
{
    wire_item h;
    if (!get(b, &h, sizeof h)) {
        return false;
    }
    *it = (env_item){.series = h.series, .index = h.index, .sample = h.sample,
                     .n_samples = h.n_samples,
                     .t_sep = h.t_sep, .blob_size = h.blob_size};
    *i = h.i;
    memcpy(it->traj, h.traj, 65);
    memcpy(it->setup, h.setup, 65);
    it->blob = get_blob(b, h.blob_size);
    return !b->bad;
}

static void put_result(buf *b, int phase, long i, const env_item *it)
{
    put(b, &i, sizeof i);
    if (phase == JT_PHASE_SIMULATE) {
        put(b, &it->traj_rec, sizeof it->traj_rec);
        put(b, it->traj_rec.data, it->traj_rec.size);
    } else {
        put(b, &it->clear_rec, sizeof it->clear_rec);
        put(b, it->clear_rec.history, it->clear_rec.history_size);
    }
}

static bool get_result(buf *b, int phase, env_work *w, long *index)
{
    long i;
    if (!get(b, &i, sizeof i) || i < 0 || i >= w->n) {
        return false;
    }
    *index = i;
    env_item *it = &w->items[i];
    if (phase == JT_PHASE_SIMULATE) {
        if (!get(b, &it->traj_rec, sizeof it->traj_rec)) {
            return false;
        }
        it->traj_rec.data = get_blob(b, it->traj_rec.size);
    } else {
        if (!get(b, &it->clear_rec, sizeof it->clear_rec)) {
            return false;
        }
        it->clear_rec.history = get_blob(b, it->clear_rec.history_size);
    }
    return !b->bad;
}

/* ---- rank 0 --------------------------------------------------------------------------------- */

typedef struct master {
    env_work *w;
    unsigned char *done;
    long next, committed;
    int batch;
    jt_status status;
    jt_error err;
} master;

static void master_fail(master *m, jt_status st, const jt_error *e)
{
    if (m->status == JT_OK) {
        m->status = st;
        m->err = *e;
    }
}

/* Whole batches of finished items, in order, as the thread scheduler commits them. */
static void commit_ready(master *m)
{
    env_work *w = m->w;
    while (m->status == JT_OK && m->committed < w->n) {
        long end = m->committed + m->batch < w->n ? m->committed + m->batch : w->n;
        for (long k = m->committed; k < end; k++) {
            if (!m->done[k]) {
                return;
            }
        }
        jt_error e = {0};
        jt_status st = env_commit(w, m->committed, end - m->committed, &e);
        if (st != JT_OK) {
            master_fail(m, st, &e);
        }
        m->committed = end;
    }
}

static void hand_out(master *m, buf *b, int to, int wanted, int *active)
{
    env_work *w = m->w;
    long count = m->status == JT_OK ? w->n - m->next : 0;
    count = count < wanted ? count : wanted;
    b->len = 0;
    b->bad = false;
    put(b, &count, sizeof count);
    for (long k = 0; k < count && m->status == JT_OK; k++) {
        jt_error e = {0};
        env_item *it = &w->items[m->next + k];
        jt_status st = w->phase == JT_PHASE_CLEAR ? env_fetch_traj(w, m->next + k, &e) : JT_OK;
        if (st != JT_OK) {
            master_fail(m, st, &e);
            break;
        }
        put_item(b, m->next + k, it);
        free(it->blob); /* sent; the worker has its copy */
        it->blob = NULL;
    }
    if (m->status != JT_OK || b->bad) { /* tell the worker to stop instead */
        count = 0;
        b->len = 0;
        put(b, &count, sizeof count);
    }
    m->next += count;
    *active -= count == 0;
    send_buf(b, to, TAG_WORK);
}

static void master_message(master *m, buf *b, const MPI_Status *s, int *active)
{
    if (s->MPI_TAG == TAG_RESULT) {
        long n = 0;
        get(b, &n, sizeof n);
        for (long k = 0; k < n; k++) {
            long i = 0;
            if (!get_result(b, m->w->phase, m->w, &i)) {
                jt_error e = {0};
                jt_fail(&e, JT_ERR_INTERNAL, "", 0, "", "a malformed result from rank %d",
                        s->MPI_SOURCE);
                master_fail(m, JT_ERR_INTERNAL, &e);
                return;
            }
            m->done[i] = 1;
        }
        commit_ready(m);
    } else if (s->MPI_TAG == TAG_ERROR) {
        jt_error e = {0};
        get(b, &e, sizeof e);
        master_fail(m, e.status != JT_OK ? e.status : JT_ERR_INTERNAL, &e);
    } else if (s->MPI_TAG == TAG_REQUEST) {
        int wanted = 1;
        get(b, &wanted, sizeof wanted);
        hand_out(m, b, s->MPI_SOURCE, wanted, active);
    }
}

static jt_status master_phase(env_work *w, int ranks, int batch, jt_error *err)
{
    master m = {.w = w, .batch = batch, .done = calloc((size_t)(w->n > 0 ? w->n : 1), 1)};
    if (m.done == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory");
    }
    buf b = {0};
    int active = ranks - 1;
    while (active > 0) {
        MPI_Status s;
        if (recv_buf(&b, MPI_ANY_SOURCE, true, &s) != MPI_SUCCESS) {
            jt_error e = {0};
            jt_fail(&e, JT_ERR_INTERNAL, "", 0, "", "MPI receive failed");
            master_fail(&m, JT_ERR_INTERNAL, &e);
            break;
        }
        master_message(&m, &b, &s, &active);
    }
    free(b.p);
    free(m.done);
    if (m.status == JT_OK && m.committed < w->n) {
        jt_fail(&m.err, JT_ERR_INTERNAL, "", 0, "", "%ld states were never returned",
                w->n - m.committed);
        m.status = JT_ERR_INTERNAL;
    }
    if (m.status != JT_OK) {
        *err = m.err;
    }
    return m.status;
}

/* ---- the other ranks -------------------------------------------------------------------------- */

static jt_status compute_chunk(env_work *w, int threads, jt_error *err)
{
    jt_status st = JT_OK;
    long n = w->n;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads) default(none) \
    shared(w, st, err, n)
    for (long k = 0; k < n; k++) {
        jt_error e = {0};
        jt_status s = env_compute_item(w, k, &e);
        if (s != JT_OK) {
#pragma omp critical(jt_mpi_worker_error)
            if (st == JT_OK) {
                st = s;
                *err = e;
            }
        }
    }
    return st;
}

static void send_results(const env_work *w, const long *ids, buf *b, int phase)
{
    b->len = 0;
    b->bad = false;
    put(b, &w->n, sizeof w->n);
    for (long k = 0; k < w->n; k++) {
        put_result(b, phase, ids[k], &w->items[k]);
    }
    send_buf(b, 0, TAG_RESULT);
}

/* Asks for work until told there is none; computes each chunk on threads and sends it back. */
static void worker_phase(jt_run *local, const jt_run_opts *o, int phase, int threads)
{
    buf b = {0};
    long *ids = NULL;
    for (;;) {
        b.len = 0;
        put(&b, &threads, sizeof threads);
        send_buf(&b, 0, TAG_REQUEST);
        MPI_Status s;
        recv_buf(&b, 0, false, &s);
        long count = 0;
        get(&b, &count, sizeof count);
        if (count <= 0) {
            break;
        }
        env_work w = {.phase = phase, .opts = o, .run = local, .n = count,
                      .items = calloc((size_t)count, sizeof(env_item))};
        if (phase == JT_PHASE_SIMULATE) { /* a chunk holds a state's samples together */
            jt_error ignored = {0};
            (void)env_trims_create(local->e, &w.trims, &ignored); /* none: each trims itself */
        }
        long *q = realloc(ids, sizeof *ids * (size_t)count);
        ids = q != NULL ? q : ids;
        if (q != NULL) {
            memset(q, 0, sizeof *q * (size_t)count); /* every id is read from the message */
        }
        jt_error e = {0};
        jt_status st = w.items == NULL || q == NULL
                           ? jt_fail(&e, JT_ERR_NOMEM, "", 0, "", "no memory on a rank")
                           : JT_OK;
        for (long k = 0; k < count && st == JT_OK; k++) {
            if (!get_item(&b, &ids[k], &w.items[k])) {
                st = jt_fail(&e, JT_ERR_INTERNAL, "", 0, "", "a malformed work message");
            }
        }
        st = st == JT_OK ? compute_chunk(&w, threads, &e) : st;
        if (st == JT_OK) {
            send_results(&w, ids, &b, phase);
        } else {
            b.len = 0;
            put(&b, &e, sizeof e);
            send_buf(&b, 0, TAG_ERROR);
        }
        w.cap = w.n;
        env_work_free(&w);
    }
    free(ids);
    free(b.p);
}

/* ---- all ranks ------------------------------------------------------------------------------ */

/* Rank 0's status (and error) to every rank; returns it. */
static jt_status share_status(jt_status st, jt_error *err)
{
    jt_error e = *err;
    e.status = st;
    MPI_Bcast(&e, (int)sizeof e, MPI_BYTE, 0, MPI_COMM_WORLD);
    *err = e;
    return e.status;
}

static jt_status master_run(jt_run *r, const jt_run_opts *o, int ranks, jt_run_stats *z,
                            jt_error *err)
{
    jt_status st = JT_OK;
    for (int phase = JT_PHASE_SIMULATE; phase <= JT_PHASE_CLEAR; phase *= 2) {
        if (!(o->phases & (unsigned)phase)) {
            continue;
        }
        env_work w = {.phase = phase, .opts = o, .run = r, .t_start = env_now()};
        st = st == JT_OK ? (phase == JT_PHASE_SIMULATE ? env_list_simulate(r, &w, err)
                                                       : env_list_clear(r, &w, err))
                         : st;
        if (share_status(st, err) != JT_OK) {
            env_work_free(&w);
            return err->status;
        }
        st = master_phase(&w, ranks, env_batch(o), err);
        bool sim = phase == JT_PHASE_SIMULATE;
        *(sim ? &z->simulated : &z->cleared) = w.done;
        *(sim ? &z->skipped_simulate : &z->skipped_clear) = w.skipped;
        *(sim ? &z->wall_simulate : &z->wall_clear) = env_now() - w.t_start;
        env_work_free(&w);
    }
    return st;
}

static jt_status worker_run(const jt_envelope *e, const jt_run_opts *o, jt_error *err)
{
    jt_run local = {.e = e};
    int threads = o->threads > 0 ? o->threads : 1;
    for (int phase = JT_PHASE_SIMULATE; phase <= JT_PHASE_CLEAR; phase *= 2) {
        if (!(o->phases & (unsigned)phase)) {
            continue;
        }
        if (share_status(JT_OK, err) != JT_OK) {
            return err->status;
        }
        worker_phase(&local, o, phase, threads);
    }
    return JT_OK;
}

static jt_status run_ranks(const jt_envelope *e, const char *dir, const jt_run_opts *o,
                           jt_run_stats *z, int rank, int ranks, jt_error *err)
{
    jt_run *r = NULL;
    double t0 = env_now();
    jt_status st = rank == 0 ? jt_run_open(e, dir, &r, err) : JT_OK;
    if (share_status(st, err) != JT_OK) {
        return err->status;
    }
    st = rank == 0 ? master_run(r, o, ranks, z, err) : worker_run(e, o, err);
    z->wall_total = env_now() - t0;
    z->ranks = ranks;
    z->threads = o->threads > 0 ? o->threads : 1;
    if (rank == 0 && st == JT_OK) {
        st = jt_run_write_outputs(r, z, err);
    }
    jt_run_close(r);
    return share_status(st, err);
}

jt_status jt_run_execute_mpi(const jt_envelope *e, const char *dir, const jt_run_opts *opts,
                             jt_run_stats *stats, int *rank, jt_error *err)
{
    int inited = 0, provided = 0, ranks = 1;
    MPI_Initialized(&inited);
    if (!inited && MPI_Init_thread(NULL, NULL, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
        return jt_fail(err, JT_ERR_INTERNAL, "", 0, "", "MPI_Init failed");
    }
    MPI_Comm_rank(MPI_COMM_WORLD, rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    jt_run_stats z = {0};
    jt_status st;
    if (ranks < 2) { /* one rank: the threaded run */
        jt_run *r = NULL;
        st = jt_run_open(e, dir, &r, err);
        st = st == JT_OK ? jt_run_execute(r, opts, &z, err) : st;
        jt_run_close(r);
    } else {
        st = run_ranks(e, dir, opts, &z, *rank, ranks, err);
    }
    *stats = z;
    if (!inited) {
        MPI_Finalize();
    }
    return st;
}

#endif
