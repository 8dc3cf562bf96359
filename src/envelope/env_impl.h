/* Private to src/envelope: the run database's schema, the stored trajectory's columns and the
 * records passed between the workers and the writer (docs/envelope.md, "Database"). */
#ifndef JT_ENV_IMPL_H
#define JT_ENV_IMPL_H

#include "jettison/run.h"
#include "jettison/run_data.h"

#include <stddef.h>
#include <stdint.h>

/* 6: the uncertainty's samples (table samples); 3: separation, per-part checks, the closest pass; 4: the trim's validity; 5: the states'
 * manoeuvre (turn_rate, n) and height above ground (H), the main rotor's flapping per sample
 * (ENV_HELI_FLAP) and the store's landing (t_ground, ground_x, ground_y) */
enum { JT_ENV_FORMAT_VERSION = 6 };

/* The schema, created once in a new database. Hashes are SHA-256 in hex.
 * - meta: format_version, case_path (the case file's real path), program_version.
 * - series / states: the envelope as last run (states in SI; traj is the state's phase A hash;
 *   turn_rate rad/s and n the load factor, 0 and 1 in straight 1 g flight; H m, the c.g.'s
 *   height above ground, NULL without ground).
 * - trajectories: phase A results, keyed by their hash; status 0 ok, 1 failed (reason says
 *   why); the trim; n samples; data: the columns below (jt_env_pack); how far the inflow met
 *   lies from the CFD samples of the store's polar (inflow_*: the largest angle, when, the
 *   direction; deg, s) and of the difference-vector polar at the mount (mount_*), NULL where
 *   there is none (jt_drop_coverage). The limits are not stored: the summary judges the gaps
 *   with the case's. The separation (jt_drop_separation): t_sep (s, NULL: a hang-up), the
 *   store's velocity relative to the helicopter then (sep_u, sep_v, sep_w: m/s, helicopter
 *   axes) and rates (sep_p, sep_q, sep_r: rad/s, store axes); left_danger: 1 when the flight ended
 *   once the store had left the danger volume; validity: the trim's reasons to doubt a model
 *   (jt_validity_format's names, "" for none); t_ground (s), ground_x, ground_y (m, ground frame
 *   from the release point): where the store's lowest point reached the ground, NULL when it
 *   did not (no ground, or the flight ended first).
 * - result_sets: the clearance setup hash of each (result set, series).
 * - clearance: phase B results (jt_clear_traj_result), keyed by (trajectory hash, setup hash):
 *   the verdict (result), the times of separation and of leaving the danger volume, the
 *   minimum after separation, the closest pass, the carriage distance, the first margin
 *   violation, the first contact; history: jt_env_pack of t, the distance held to, then each of
 *   n_history_parts parts' distance (n_history each).
 * - samples: the uncertainty's samples of each state as last run (docs/uncertainty.md): the
 *   trajectory key (traj) and clearance setup (setup) of sample j of the state, whose results
 *   are rows of trajectories and clearance like the nominal's. */
#define JT_ENV_SCHEMA                                                                              \
    "CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);"                                \
    "CREATE TABLE series(id INTEGER PRIMARY KEY, name TEXT UNIQUE NOT NULL,"                       \
    " n_states INTEGER NOT NULL, units TEXT NOT NULL);"                                            \
    "CREATE TABLE states(series INTEGER NOT NULL, idx INTEGER NOT NULL, V REAL NOT NULL,"          \
    " R REAL NOT NULL, S REAL NOT NULL, dT REAL NOT NULL, A REAL NOT NULL,"                        \
    " traj TEXT NOT NULL, turn_rate REAL NOT NULL, n REAL NOT NULL, H REAL,"                       \
    " PRIMARY KEY(series, idx));"                                                                  \
    "CREATE TABLE trajectories(hash TEXT PRIMARY KEY, status INTEGER NOT NULL,"                    \
    " reason TEXT NOT NULL, theta REAL, phi REAL, theta0 REAL, theta1s REAL, theta1c REAL,"        \
    " theta0t REAL, psi REAL, n INTEGER NOT NULL, data BLOB, inflow_gap REAL, inflow_t REAL,"      \
    " inflow_alpha REAL, inflow_beta REAL, mount_gap REAL, mount_alpha REAL,"                      \
    " mount_beta REAL, t_sep REAL, sep_u REAL, sep_v REAL, sep_w REAL, sep_p REAL,"                \
    "  sep_q REAL, sep_r REAL, left_danger INTEGER, validity TEXT, t_ground REAL,"                 \
    " ground_x REAL, ground_y REAL);"                                                              \
    "CREATE TABLE result_sets(name TEXT NOT NULL, series TEXT NOT NULL,"                           \
    " setup TEXT NOT NULL, PRIMARY KEY(name, series));"                                            \
    "CREATE TABLE clearance(traj TEXT NOT NULL, setup TEXT NOT NULL, status INTEGER NOT NULL,"     \
    " reason TEXT NOT NULL, result TEXT NOT NULL, t_separation REAL, t_clear REAL,"                \
    " min_distance REAL, t_min REAL, min_part_heli TEXT, min_part_store TEXT, min_bound REAL,"     \
    " d_pass REAL, t_pass REAL, pass_part_heli TEXT, pass_part_store TEXT,"                        \
    " carriage_distance REAL, carriage_part TEXT, t_margin REAL, margin_part TEXT,"                \
    " t_contact REAL, recontact INTEGER, contact_part_heli TEXT, contact_part_store TEXT,"         \
    " energy_seed REAL, energy_normal REAL, normal_speed REAL, contact_x REAL,"                    \
    " contact_y REAL, contact_z REAL, contact_u REAL, contact_v REAL, contact_w REAL,"             \
    " contact_p REAL, contact_q REAL, contact_r REAL, checks INTEGER,"                             \
    " n_history INTEGER NOT NULL, n_history_parts INTEGER NOT NULL, history BLOB,"                 \
    " PRIMARY KEY(traj, setup));"                                                                  \
    "CREATE TABLE samples(series INTEGER NOT NULL, idx INTEGER NOT NULL, sample INTEGER NOT NULL," \
    " traj TEXT NOT NULL, setup TEXT NOT NULL, PRIMARY KEY(series, idx, sample));"

/* The stored trajectory: ENV_COLUMNS columns of n samples each, column-major, SI. store_*: the
 * store's c.g. in the ground frame (NED) and its attitude and rates (store axes); heli_*: the
 * helicopter's reference point and attitude (jt_drop_heli_pose); rel_*: the store relative to
 * the helicopter (jt_drop_relative_motion), what phase B checks; heli_flap: the main rotor's
 * flapping, what phase B cones and tilts its disc by. Quaternions w, x, y, z. */
enum {
    ENV_TIME = 0,
    ENV_STORE_POS = 1, /* x, y, z */
    ENV_STORE_VEL = 4,
    ENV_STORE_ACC = 7,
    ENV_STORE_Q = 10, /* w, x, y, z */
    ENV_STORE_OMEGA = 14,
    ENV_STORE_OMEGA_DOT = 17,
    ENV_HELI_POS = 20,
    ENV_HELI_Q = 23,
    ENV_REL_POS = 27,
    ENV_REL_VEL = 30,
    ENV_REL_ACC = 33,
    ENV_REL_Q = 36,
    ENV_REL_OMEGA = 40,
    ENV_REL_OMEGA_DOT = 43,
    ENV_HELI_FLAP = 46,       /* beta0, beta1c, beta1s (rad, jt_drop_flapping) */
    ENV_COLUMNS = 49
};

/* Packs count doubles (little-endian IEEE 754) as "JTZ1", the count (uint64 LE), then the
 * bytes shuffled (all first bytes, all second bytes, ...) and deflated (zlib, level 1).
 * Deterministic. *out malloc'ed. */
jt_status jt_env_pack(const double *values, size_t count, unsigned char **out, size_t *size,
                      jt_error *err);
/* The inverse; JT_ERR_FORMAT for a blob that is not one, or whose count is not want (when want
 * is not 0). *values malloc'ed. */
jt_status jt_env_unpack(const unsigned char *blob, size_t size, size_t want, double **values,
                        size_t *count, jt_error *err);

#endif
