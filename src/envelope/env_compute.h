/* Private to src/envelope: the records one state's work produces, what the writer stores and
 * what MPI ranks send (plain structs of fixed size plus one blob each). */
#ifndef JT_ENV_COMPUTE_H
#define JT_ENV_COMPUTE_H

#include "envelope/env_impl.h"

enum { ENV_TRIM_VALUES = 7, ENV_COVER_VALUES = 7, ENV_SEP_VALUES = 7, ENV_REASON_MAX = 512, ENV_VALIDITY_MAX = 256,
       ENV_PART_MAX = 128 };

typedef struct env_traj_rec {
    int status;                   /* 0 flown, 1 failed (reason) */
    char reason[ENV_REASON_MAX];
    double trim[ENV_TRIM_VALUES]; /* theta, phi, theta0, theta1s, theta1c, theta0t, psi (rad) */
    double cover[ENV_COVER_VALUES]; /* jt_drop_coverage: the store polar's gap, t, alpha, beta;
                                       the difference vector's gap, alpha, beta (deg, s); NaN
                                       where there is none */
    double sep[ENV_SEP_VALUES];   /* jt_drop_separation: t_s (s), the store's velocity (m/s,
                                     helicopter axes) and rates (rad/s, store axes) relative to
                                     the helicopter then; NaN for a hang-up */
    int left;                     /* 1: the flight ended once the store had left the danger
                                     volume */
    char validity[ENV_VALIDITY_MAX]; /* the trim's reasons to doubt its models
                                        (jt_validity_format: "a, b"; "" none) */
    double ground[3];             /* the landing: t_ground (s), x, y (m, ground frame from the
                                     release point); NaN when it did not land */
    int n;                        /* samples */
    unsigned char *data;          /* jt_env_pack of ENV_COLUMNS x n */
    size_t size;
} env_traj_rec;

typedef struct env_clear_rec {
    int status;                   /* 0 checked, 1 failed (reason) */
    char reason[ENV_REASON_MAX];
    char result[16];              /* hang-up | collision | margin | undetermined | clear | failed */
    double t_separation, t_clear; /* s; NaN: a hang-up, not left */
    double min_distance, t_min, min_bound; /* over t >= t_s */
    char min_part_heli[ENV_PART_MAX], min_part_store[ENV_PART_MAX];
    double d_pass, t_pass;        /* the closest pass (NaN: none) */
    char pass_part_heli[ENV_PART_MAX], pass_part_store[ENV_PART_MAX];
    double carriage_distance;     /* t = 0, to the nearest part but the interface */
    char carriage_part[ENV_PART_MAX];
    double t_margin;
    char margin_part[ENV_PART_MAX];
    double t_contact;
    int recontact;                /* the contact is with the interface */
    double energy_seed, energy_normal, normal_speed;
    double contact_state[9];      /* store c.g. (heli axes), its velocity and rates relative */
    char contact_part_heli[ENV_PART_MAX], contact_part_store[ENV_PART_MAX];
    long checks;
    int n_history, n_history_parts;
    unsigned char *history;       /* jt_env_pack of t, the distance held to, then each part's
                                     (n_history_parts), n_history each */
    size_t history_size;
} env_clear_rec;

/* Phase A for one state: horizon (may be NULL) ends its flight once the store has left it. With
 * q->ground the flight also ends when the store lands, cc (NULL without a clearance section)
 * giving the store mesh's vertices for its lowest point and the helicopter mesh that must be
 * above the ground at the trimmed attitude. A failing state fills rec (status 1, reason) and
 * returns JT_OK; only out of memory is returned as an error. */
jt_status env_compute_traj(const jt_drop_case *c, const jt_danger_volume *horizon,
                           const jt_clear_case *cc, const jt_trim_query *q, env_traj_rec *rec,
                           jt_error *err);
/* The same from a trim made already (jt_drop_run_trimmed; NULL: made here). */
jt_status env_compute_traj_trimmed(const jt_drop_case *c, const jt_trim *trim,
                                   const jt_danger_volume *horizon, const jt_clear_case *cc,
                                   const jt_trim_query *q, env_traj_rec *rec, jt_error *err);
void env_traj_rec_free(env_traj_rec *rec);
/* Phase B for one stored trajectory (blob of n samples, t_s from phase A, INFINITY for a
 * hang-up), likewise; the distance history only when history and the case asks for it (an
 * uncertainty's sample keeps its figures, not its history). */
jt_status env_compute_clear(const jt_drop_case *dc, const jt_clear_case *cc,
                            const unsigned char *blob, size_t size, int n, double t_separation,
                            bool history, env_clear_rec *rec, jt_error *err);
void env_clear_rec_free(env_clear_rec *rec);
/* The main rotor's geometry of a clearance.main_rotor on helicopter h (its data set). */
void env_rotor_geom(const jt_heli *h, const jt_clear_rotor *cr, jt_rotor_geom *g);
/* The relative motion of the columns ENV_REL_*. */
jt_status env_columns_to_rel(const double *col, int n, jt_rel_motion *out, jt_error *err);

#endif
