/* Private to src/clearance: the check along a trajectory, in three files. clear_traj.c sets it
 * up and decides the verdict; clear_walk.c walks every checked part by conservative advancement
 * (contact, margins, the minimum); clear_pass.c samples every part's distance and finds the
 * closest pass (docs/clearance.md, "Along a trajectory"). */
#ifndef JT_CLEAR_TRAJ_IMPL_H
#define JT_CLEAR_TRAJ_IMPL_H

#include "jettison/clearance.h"

#include "mesh/mesh_internal.h"

/* A check of one part: its time and its distance, which lies in [lo, hi] (hi the distance of
 * the pair found; lo = hi less the query's tolerance, lo = hi when exact). */
typedef struct clear_check {
    double t, lo, hi;
} clear_check;

/* What every part's walk shares: the meshes, the motion and its speed bounds. */
typedef struct clear_walker {
    const jt_mesh *a, *b;
    const jt_rel_motion *motion;
    const jt_clear_traj_opts *o;
    double r_max;       /* m: B's farthest vertex from its c.g. */
    double *u_seg;      /* m/s: per sample interval, the speed bound of any point of B */
    bool *masks;        /* [n_parts][n_parts]: mask p skips every part but p */
    double t_s;         /* s: the end of the constrained phase (INFINITY: a hang-up) */
    double t_end;       /* s: where the check ends (lowered to the first contact) */
    long checks;
} clear_walker;

/* The per-part walk of one part. */
typedef struct clear_part_walk {
    int part;
    int mode;           /* how its margin is held (clear_walk.c) */
    double floor;       /* m: receding, its distance may not drop below this */
    double t, lo, hi;   /* its last check, the distance in [lo, hi] */
    double t_next;      /* its next check (INFINITY: done) */
    int seed_a, seed_b;
    jt_clear_event last; /* its last check's pair (the contact's geometry) */
    clear_check *checks; /* every check, in time order */
    int n_checks, cap;
} clear_part_walk;

/* An exact distance query of part p at t through a tracker (the poses of a search, near one
 * another: the pairs they pruned stay pruned). */
jt_status clear_query_tracked(clear_walker *w, jt_clear_tracker *tracker, int p, double t,
                              jt_clear_result *out, jt_error *err);
/* One exact (tol 0, 0) or toleranced distance query of part p at t; seeds updated. */
jt_status clear_query_part(clear_walker *w, int p, double t, int *seed_a, int *seed_b,
                           double tol_abs, double tol_rel, jt_clear_result *out, jt_error *err);
/* The earliest time after t at which a gap (m) can have closed: gap / U over every sample
 * interval the step spans; at least time_tol, at most the motion's end. */
double clear_next_time_to(const clear_walker *w, double t, double gap);
/* The speed bound of any point of B over [t0, t1]. */
double clear_speed_bound(const clear_walker *w, double t0, double t1);
jt_clear_event clear_event_of(const jt_clear_result *r, double t);

/* Walks every checked part from its start to w->t_end (lowered to the first contact), filling
 * r->parts and the walks' checks. */
jt_status clear_walk_parts(clear_walker *w, clear_part_walk *pw, jt_clear_traj_result *r,
                           jt_error *err);
/* The smallest distance over t >= t_s across parts, refined until within distance_tol, and its
 * bound (r->min, r->min_bound, each part's min). */
jt_status clear_refine_minimum(clear_walker *w, clear_part_walk *pw, jt_clear_traj_result *r,
                               jt_error *err);
/* The closest pass (r->pass, each part's r->parts[p].pass) from the distance series, where the
 * walks' checks pw allow one below the best so far; the history when asked for. */
jt_status clear_find_passes(clear_walker *w, const clear_part_walk *pw, jt_clear_traj_result *r,
                            jt_error *err);

#endif
