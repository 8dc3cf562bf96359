/* Reading a run's records (docs/envelope.md): a run folder opened read-only with its case, each
 * state's summary row, its stored trajectory and its meshes; what the views (plots.h, gltf.h,
 * render.h) draw from. */
#ifndef JETTISON_RUN_DATA_H
#define JETTISON_RUN_DATA_H

#include "jettison/clearance.h"
#include "jettison/envelope.h"

/* ---- reading a run folder (the views: glTF, plots, renders) -------------------------------- */

typedef struct jt_run_data jt_run_data; /* a run folder opened read-only with its case; one
                                           thread at a time (open one per thread) */

typedef struct jt_run_data_opts {
    bool load_meshes;       /* load the clearance meshes (glTF, renders, side and top views) */
    const char *helicopter; /* NULL, or the other helicopter of a result set (as jettison clear
                               --helicopter): its results and its mesh */
    const char *result_set; /* that set's name (NULL: as jt_envelope_opts) */
    const jt_sink *sink;    /* warnings (may be NULL) */
} jt_run_data_opts;

/* Opens dir's database read-only (a run may still be writing it) and loads the case file it was
 * run for (the database's case_path). Errors: no run folder or database, not a run database,
 * another format, the case file gone or broken (named with its line and field). */
JT_API jt_status jt_run_data_open(const char *dir, const jt_run_data_opts *opts,
                                  jt_run_data **out, jt_error *err);
JT_API void jt_run_data_close(jt_run_data *d);
JT_API const char *jt_run_data_dir(const jt_run_data *d);
/* The loaded case: series, states, units, the drop and clearance cases. */
JT_API const jt_envelope *jt_run_data_envelope(const jt_run_data *d);
/* The series called name; NULL: the only series (JT_ERR_USAGE listing them when there are
 * several, or naming the ones there are when name is not one). */
JT_API jt_status jt_run_data_find_series(const jt_run_data *d, const char *name, int *series,
                                         jt_error *err);

/* A state's verdict, as the summary's `result` column says it. */
typedef enum jt_verdict {
    JT_VERDICT_PENDING,      /* not simulated yet */
    JT_VERDICT_UNCHECKED,    /* simulated, not checked yet */
    JT_VERDICT_FAILED,       /* trim, flight or check failed: reason says why */
    JT_VERDICT_CLEAR,        /* the store left the danger volume, every part held to its margin */
    JT_VERDICT_MARGIN,       /* a part came within its margin (or did not recede), no contact */
    JT_VERDICT_COLLISION,    /* contact (recontact: with the interface, after separation) */
    JT_VERDICT_HANG_UP,      /* the constrained phase never ended */
    JT_VERDICT_UNDETERMINED  /* the store was still in the danger volume when the flight ended */
} jt_verdict;
/* "pending", "unchecked", "failed", "clear", "margin", "collision", "hang-up", "undetermined" */
JT_API const char *jt_verdict_name(jt_verdict v);
/* A checked verdict: clear, margin, collision, hang-up or undetermined. */
JT_API bool jt_verdict_checked(jt_verdict v);

/* One row of the summary, in SI (NaN where the summary's field is empty). */
typedef struct jt_state_record {
    jt_env_state state;
    jt_verdict verdict;
    char reason[512];
    double trim[7];             /* rad: theta, phi, theta0, theta1s, theta1c, theta0t, psi */
    double t_separation;        /* s: t_s, the end of the constrained phase (NaN: a hang-up) */
    double sep_vel_heli[3];     /* m/s: the store's velocity relative to the helicopter then */
    double sep_omega_store[3];  /* rad/s: its rates relative to the helicopter then */
    double d_pass, t_pass;      /* m, s: the closest pass (NaN: none) */
    char pass_part[128];
    double min_distance, t_min; /* m, s: the smallest distance after t_s and its time */
    char min_part_heli[128], min_part_store[128];
    double carriage_distance;   /* m: on the carriage, to the nearest part but the mount */
    char carriage_part[128];
    double t_clear;             /* s: the store left the danger volume (NaN: not) */
    double t_margin;            /* s: first within a part's margin */
    char margin_part[128];
    double t_contact;           /* s: first contact */
    bool recontact;             /* that contact is with the mount part, after t_s */
    char contact_part_heli[128], contact_part_store[128];
    double energy_seed, energy_normal, normal_speed; /* J, J, m/s at contact */
    int n_samples;              /* stored trajectory samples (0: none) */
    double inflow_gap_deg;      /* the polars' coverage of the inflow met (jt_drop_coverage;
                                   NaN without a flight): the store polar's gap, */
    double mount_inflow_gap_deg; /* the difference vector's (NaN without one), */
    bool extrapolated;          /* and whether either exceeds its limit (the summary's
                                   polar_coverage) */
    char validity[256];         /* the trim's reasons to doubt a model, jt_validity_format's
                                   "a, b" ("" none or not flown); the summary's validity is this
                                   and polar-extrapolated */
    double t_ground;            /* s: when the store's lowest point reached the ground (NaN: it
                                   did not, or no ground) */
    double ground_pos_ned[2];   /* m: there, x and y from the release point (ground frame) */
} jt_state_record;

/* The summary's row of state `index` of a series. JT_ERR_USAGE for an index out of range. */
JT_API jt_status jt_run_data_state(const jt_run_data *d, int series, int index,
                                   jt_state_record *out, jt_error *err);
/* The same for sample `sample` of the series' uncertainty (docs/uncertainty.md; -1: the
 * nominal, as jt_run_data_state). JT_ERR_USAGE for a sample out of range. */
JT_API jt_status jt_run_data_sample_state(const jt_run_data *d, int series, int index,
                                          int sample, jt_state_record *out, jt_error *err);

/* A state's uncertainty, as the summary's last columns give it (docs/uncertainty.md). */
typedef struct jt_state_uq {
    int samples;         /* per state; 0: the series has no uncertainty (the rest is unset) */
    int undecided;       /* failed, undetermined or pending samples: counted as collisions */
    int pending;         /* not yet flown and checked: the probabilities are NaN */
    double p_collision[3]; /* the estimate, its one-sided 95 % lower and upper bounds */
    double p_unsafe[3];  /* the same for any verdict but clear */
    double d_pass_q[3];  /* m: d_pass at 5, 50 and 95 % (a collision counts 0 m; NaN: none) */
    int worst;           /* the worst sample (the collision of the most normal energy, else the
                            closest pass); -1: none */
} jt_state_uq;
JT_API jt_status jt_run_data_state_uq(const jt_run_data *d, int series, int index,
                                      jt_state_uq *out, jt_error *err);
/* A stored trajectory of both bodies, and the distance history of its check. */
typedef struct jt_run_traj {
    int n;                  /* samples */
    double *t;              /* s */
    jt_vec3 *store_pos_ned; /* the store's c.g., ground frame (NED), m */
    jt_quat *store_q_ned;   /* q_ned_from_store */
    jt_vec3 *heli_pos_ned;  /* the helicopter's reference point, NED, m */
    jt_quat *heli_q_ned;    /* q_ned_from_heli */
    double (*flapping)[3];  /* the main rotor's: beta0, beta1c, beta1s (rad; NaN: a trim table) */
    jt_rel_motion rel;      /* the store's c.g. relative to the helicopter, in helicopter axes:
                               what phase B checked; jt_clear_motion_pose places the store mesh
                               at any time */
    int n_history;          /* the check's distance history (0: none stored) */
    double *history_t, *history_d; /* s, m: the distance held to (jt_clear_traj_result) */
    int n_history_parts;    /* the helicopter's parts, with */
    double *history_part_d; /* [n_history_parts][n_history] m: each one's (NaN: not checked) */
} jt_run_traj;

/* The stored trajectory of a state. JT_ERR_INPUT when the state has none (pending or failed:
 * the message says which). Free with jt_run_traj_free. */
JT_API jt_status jt_run_data_trajectory(const jt_run_data *d, int series, int index,
                                        jt_run_traj *out, jt_error *err);
/* The same for a sample of the series' uncertainty (-1: the nominal). A sample's check keeps
 * no distance history (n_history 0). */
JT_API jt_status jt_run_data_sample_trajectory(const jt_run_data *d, int series, int index,
                                               int sample, jt_run_traj *out, jt_error *err);
JT_API void jt_run_traj_free(jt_run_traj *t);

/* The meshes of a series (NULL unless opened with load_meshes) and the store's c.g. in its mesh
 * frame (the store mesh's origin is its reference point). */
JT_API const jt_mesh *jt_run_data_helicopter(const jt_run_data *d, int series);
JT_API const jt_mesh *jt_run_data_store(const jt_run_data *d, int series);
JT_API jt_vec3 jt_run_data_store_cg(const jt_run_data *d, int series);
/* The helicopter's mesh of a state as its check saw it: with clearance.main_rotor, the rotor
 * part flapped over the trajectory's flapping (jt_envelope_rotor_mesh), in *out (free with
 * jt_mesh_destroy); *out NULL without one (the series' mesh is the state's). JT_ERR_USAGE when
 * the run was opened without its meshes. */
JT_API jt_status jt_run_data_state_helicopter(const jt_run_data *d, int series,
                                              const jt_run_traj *tr, jt_mesh **out,
                                              jt_error *err);
/* The same mesh borrowed from d (the series' own mesh without clearance.main_rotor): valid
 * until the next call for another state, or jt_run_data_close. d keeps the last one built, so
 * a view that asks several times for one state builds it once. */
JT_API jt_status jt_run_data_state_mesh(const jt_run_data *d, int series, const jt_run_traj *tr,
                                        const jt_mesh **out, jt_error *err);
/* The store mesh's pose in helicopter axes at time t of a trajectory. */
JT_API jt_pose jt_run_data_store_pose(const jt_run_data *d, int series, const jt_run_traj *tr,
                                      double t);
/* The exact closest points of the meshes at time t (helicopter axes; the state's helicopter,
 * its rotor flapped), against the helicopter's
 * part named heli_part only (the summary's pass_part or min_part_helicopter: the interface is
 * not checked before t_s, so the whole mesh could give another answer), or all parts (NULL). */
JT_API jt_status jt_run_data_closest(const jt_run_data *d, int series, const jt_run_traj *tr,
                                     double t, const char *heli_part, jt_clear_result *out,
                                     jt_error *err);
/* The distance between the store and each part of the state's helicopter (its rotor flapped)
 * at n times t (s), each to `tolerance` (m; 0: exact): out[part * n + k], for every part, the
 * exempt ones and the interface included (what the check did with each is the clearance
 * case's business). What the report's distance plot draws. */
JT_API jt_status jt_run_data_part_distances(const jt_run_data *d, int series, const jt_run_traj *tr,
                                            const double *t, int n, double tolerance,
                                            double *out, jt_error *err);

#endif
