/* Running an envelope (docs/envelope.md): phase A (simulate) and phase B (clear) into the run
 * folder's database, on threads or across MPI ranks, the summaries and run.json, and the export
 * of stored trajectories.
 *
 * A run keeps its results in a crash-safe SQLite database in the run folder. Phase A
 * (simulate) trims and flies every state and stores the trajectories; phase B (clear) checks
 * the meshes along the stored trajectories. Every result is keyed by the content hash of what
 * it depends on, so a resumed run recomputes nothing that is finished and a changed input
 * invalidates exactly the results that depend on it. Results are written in state order in
 * fixed batches, whatever the number of threads or MPI ranks: summaries are bit-identical. */
#ifndef JETTISON_RUN_H
#define JETTISON_RUN_H

#include "jettison/envelope.h"

/* ---- runs ---------------------------------------------------------------------------------- */

enum { JT_PHASE_SIMULATE = 1, JT_PHASE_CLEAR = 2 };

typedef struct jt_run_progress {
    int phase;          /* JT_PHASE_SIMULATE or JT_PHASE_CLEAR */
    long done, total;   /* states of this phase computed in this run / to compute */
    long skipped;       /* found finished in the database */
    long failed;        /* states that failed (recorded, not fatal) */
    long collisions;    /* so far, in this phase (clear) */
    double elapsed;     /* s, wall time of this phase */
} jt_run_progress;

typedef struct jt_run_opts {
    unsigned phases; /* JT_PHASE_SIMULATE | JT_PHASE_CLEAR */
    int threads;     /* 0: all cores */
    int batch;       /* states per database transaction (0: 32) */
    void (*progress)(void *ctx, const jt_run_progress *p); /* may be NULL; called from the
                                                              writing thread, in order */
    void *progress_ctx;
} jt_run_opts;

typedef struct jt_run_stats {
    long states;               /* in the envelope */
    long simulated, cleared;   /* computed in this run */
    long skipped_simulate, skipped_clear; /* found finished */
    long failed, collisions, margin_violations; /* over the whole envelope, from the database */
    long hang_ups, undetermined, clear;
    long pending;              /* states without a trajectory, or without a clearance result */
    long extrapolated;         /* flown states that met inflow further from a polar's CFD
                                  samples than its coverage warning (jt_drop_coverage) */
    double wall_simulate, wall_clear, wall_total; /* s */
    int threads, ranks;
    long trims; /* with an uncertainty: the trims this process made in phase A, a state's one
                   shared by its nominal flight and the samples that change no trim input, plus
                   one per sample that does (0 without an uncertainty, and for the other MPI
                   ranks' work) */
} jt_run_stats;

typedef struct jt_run jt_run; /* an open run folder: its database; one thread at a time */

/* Opens (or creates) dir and its database for the envelope. A database written for another case
 * file, or by an incompatible version, is refused with a message that says which. */
JT_API jt_status jt_run_open(const jt_envelope *e, const char *dir, jt_run **out, jt_error *err);
JT_API void jt_run_close(jt_run *r);
/* A run holds its folder's writer's lock (an flock of dir) from jt_run_open to jt_run_close;
 * the system drops it when the process ends, however it ends. JT_ERR_IO, naming the process,
 * while some process holds it: its results may still change. JT_OK when none does. */
JT_API jt_status jt_run_check_idle(const char *dir, jt_error *err);
/* The phases asked for, on threads; a failed state is recorded with its reason and the run goes
 * on. Then writes the summaries and run.json (jt_run_write_outputs). */
JT_API jt_status jt_run_execute(jt_run *r, const jt_run_opts *opts, jt_run_stats *stats,
                                jt_error *err);
/* summary-<series>.csv for every series (in <dir>/<result set>/ for a result set other than
 * "main") and run.json; each written to a temporary file and renamed. Fills the counts of
 * stats (failed, collisions, margin violations) from the database. */
JT_API jt_status jt_run_write_outputs(jt_run *r, jt_run_stats *stats, jt_error *err);

/* Under an MPI launcher (mpirun, srun): true when this process is one of several ranks. */
JT_API bool jt_mpi_launched(void);
/* The same as jt_run_open + jt_run_execute across MPI ranks: rank 0 schedules the states and
 * writes the database, the other ranks compute. Results are identical to a single-process run.
 * *rank is set to this process's rank. JT_ERR_USAGE when built without MPI. */
JT_API jt_status jt_run_execute_mpi(const jt_envelope *e, const char *dir,
                                    const jt_run_opts *opts, jt_run_stats *stats, int *rank,
                                    jt_error *err);

/* ---- export -------------------------------------------------------------------------------- */

typedef enum jt_export_format { JT_EXPORT_CSV, JT_EXPORT_HDF5 } jt_export_format;

/* Writes stored trajectories of a run folder (both bodies' states, SI) to out: one series or all
 * (series NULL), one state or all (state < 0). CSV: one file, a row per sample with the series
 * and state; HDF5: /<series>/state_<N>/{time, store/..., helicopter/..., relative/...}. */
JT_API jt_status jt_run_export(const char *dir, jt_export_format format, const char *series,
                               int state, const char *out, jt_error *err);

#endif
