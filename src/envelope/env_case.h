/* Private to src/envelope: the loaded envelope (series, states, per-series cases) and the
 * content hashes of its inputs (env_hash.c). */
#ifndef JT_ENV_CASE_H
#define JT_ENV_CASE_H

#include "jettison/envelope.h"
#include "jettison/uncertainty.h"

#include <pthread.h>

typedef struct jt_cfg jt_cfg;
typedef struct jt_cfg_node jt_cfg_node;

enum { ENV_V, ENV_R, ENV_S, ENV_T, ENV_A, ENV_AXES };
enum { ENV_NAME_MAX = 64, ENV_MAX_INPUTS = 256 };

/* The units of the summary's V, R, S, T, A columns (and of bare numbers in the lists); T is
 * "ISA" (the offset, K), "K" or "degC" (absolute at the state's altitude). */
typedef struct env_units {
    char name[ENV_AXES][16];
    double si_per_unit[ENV_AXES]; /* V, R, S, A: one unit in SI (T: unused) */
    char turn_rate[16];           /* the summary's turn_rate column and bare turn rates */
    double turn_rate_si_per_unit; /* rad/s in one of them (default deg/s) */
    char H[16];                   /* the summary's H column and bare heights above ground */
    double H_si_per_unit;         /* m in one of them (default ft) */
} env_units;

/* Every input file read, with its SHA-256: hashed once, listed in run.json. */
typedef struct env_inputs {
    int n;
    struct {
        char path[1024];
        char hash[65];
        bool outside; /* resolves out of the case file's folder (run.json and a warning say so) */
    } file[ENV_MAX_INPUTS];
    char case_dir[4096]; /* the case file's folder, resolved; "" before the case is loaded */
    const jt_sink *sink; /* where an input outside it is reported (may be NULL) */
} env_inputs;

/* One sample of a series' uncertainty (docs/uncertainty.md, "The run"): the series' case with
 * the sample's override merged, and what its results are keyed by. */
typedef struct env_sample {
    jt_cfg *cfg;
    jt_drop_case *drop;   /* the series' own when the sample changes none of its sections */
    jt_clear_case *clear; /* the series' own unless a key is in the clearance section */
    bool own_drop, own_clear;
    bool has_danger;
    jt_danger_volume danger;
    bool same_trim; /* its helicopter case is the series' (no trim input sampled): it flies
                       from the state's trim */
    char drop_hash[65], sim_hash[65], ground_hash[65], clear_hash[65];
} env_sample;

typedef struct env_series {
    char name[ENV_NAME_MAX];
    const jt_cfg_node *node, *override; /* in the envelope's document */
    int n_states;
    jt_trim_query *states;
    jt_cfg *cfg;          /* the case merged with override; NULL: the case itself */
    jt_drop_case *drop;   /* shared with an earlier series when own_drop is false */
    jt_clear_case *clear; /* NULL unless clearance loaded; shared likewise */
    bool own_drop, own_clear;
    bool needs_danger; /* the case has a clearance section: a flight ends once the
                          store has left the helicopter's danger volume */
    bool has_danger;   /* and the meshes are loaded: */
    jt_danger_volume danger;
    char drop_hash[65];      /* what its drop case depends on (its sections) */
    char sim_hash[65];       /* what its trajectories depend on: that and the danger volume */
    char ground_hash[65];    /* and, with a ground, the meshes (their vertices' exact bits: the
                                store's lowest point, the helicopter's above the ground) */
    char clear_hash[65];     /* what its clearance results depend on, besides a trajectory */
    char own_clear_hash[65]; /* the same for the case's own helicopter (with another's) */
    jt_uq_spec *uq;          /* the case's uncertainty, read against this series' case (NULL:
                                none) */
    int n_samples;           /* jt_uq_samples(uq), 0 without */
    env_sample *samples;     /* [n_samples] */
    double *sample_values;   /* [n_samples][jt_uq_parameters], each in its parameter's unit */
    double *sample_si;       /* the same in SI (the samples files') */
    char (*si_unit)[24];     /* each parameter's SI unit ("" for a bare number) */
} env_series;

struct jt_envelope {
    char path[1024];      /* the case file as given */
    char real_path[4096]; /* and resolved: the database's identity */
    jt_cfg *cfg;
    env_units units;
    int n_series;
    env_series *series;
    char result_set[ENV_NAME_MAX];
    char helicopter[1024]; /* the other helicopter geometry, "" for the case's */
    env_inputs inputs;
};

jt_status env_parse_envelope(jt_envelope *e, const jt_units *u, jt_error *err);
void env_series_free(env_series *s);

/* env_hash.c */
jt_status env_inputs_file_hash(env_inputs *in, const char *path, char hex[65], jt_error *err);
jt_status env_sections_hash(env_inputs *in, const jt_cfg *cfg, const char *const *sections,
                            int n_sections, const char *extra, char hex[65], jt_error *err);
/* What a series' drop case depends on: its simulation's sections and the files they name. */
jt_status env_sim_hash(env_inputs *in, const jt_cfg *cfg, char hex[65], jt_error *err);
/* What its trajectories depend on: the drop case and the danger volume that ends each flight
 * (NULL: none, without a clearance section), by its exact numbers, so that a mesh changed
 * within the same box (or only in its bytes) keeps the trajectories. */
void env_traj_setup_hash(const char drop_hash[65], const jt_danger_volume *v, char hex[65]);
/* A file's hash with the files it names, when it is YAML (another helicopter geometry). */
jt_status env_path_hash(env_inputs *in, const char *path, char hex[65], jt_error *err);
/* The vertices of the clearance case's helicopter and store meshes (cc NULL: none). */
void env_ground_hash(const jt_clear_case *cc, char hex[65]);
void env_state_hash(const char sim_hash[65], const char ground_hash[65], const jt_trim_query *q,
                    char hex[65]);

/* env_uq.c: the samples of series i (none without an uncertainty section), after its own
 * drop and clearance cases and danger volume. */
jt_status env_samples_load(jt_envelope *e, int i, const jt_units *u, const jt_sink *sink,
                           jt_error *err);
void env_samples_free(env_series *s);
/* env_danger.c: the danger volume that ends a flight of drop case d beside clearance case c;
 * env_danger_in with the helicopter's mesh bound (its main rotor swept over the flapping the
 * flights allow for, env_rotor_bound: NULL when it has none) made already. */
jt_status env_danger_of(const jt_drop_case *d, const jt_clear_case *c, jt_danger_volume *v,
                        jt_error *err);
jt_status env_rotor_bound(const jt_drop_case *d, const jt_clear_case *c, jt_mesh **out,
                          jt_error *err);
void env_danger_in(const jt_drop_case *d, const jt_clear_case *c, const jt_mesh *bound,
                   jt_danger_volume *v);

/* The series' document: its own merged one, or the case's. */
const jt_cfg *env_series_cfg(const jt_envelope *e, int s);

#endif
