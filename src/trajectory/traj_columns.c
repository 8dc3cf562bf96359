/* The trajectory's HDF5 datasets (traj_columns.h): each name says its frame, as the sample's
 * field does. */
#include "trajectory/traj_columns.h"

const jt_traj_column jt_traj_store_columns[JT_TRAJ_STORE_COLUMNS] = {
    {"time", "s", 1, offsetof(jt_traj_sample, t)},
    {"pos_ned", "m", 3, offsetof(jt_traj_sample, pos_ned)},
    {"vel_ned", "m/s", 3, offsetof(jt_traj_sample, vel_ned)},
    {"acc_ned", "m/s2", 3, offsetof(jt_traj_sample, acc_ned)},
    {"q_ned_from_body", "1", 4, offsetof(jt_traj_sample, q_ned_from_body)},
    {"omega_body", "rad/s", 3, offsetof(jt_traj_sample, omega_body)},
    {"omega_dot_body", "rad/s2", 3, offsetof(jt_traj_sample, omega_dot_body)}};

const jt_traj_column jt_traj_heli_columns[JT_TRAJ_HELI_COLUMNS] = {
    {"pos_ned", "m", 3, offsetof(jt_heli_sample, pos_ned)},
    {"q_ned_from_heli", "1", 4, offsetof(jt_heli_sample, q_ned_from_heli)},
    {"flapping", "rad", 3, offsetof(jt_heli_sample, flapping)}};

const jt_traj_column jt_traj_rel_columns[JT_TRAJ_REL_COLUMNS] = {
    {"time", "s", 1, offsetof(jt_rel_sample, t)},
    {"pos_heli", "m", 3, offsetof(jt_rel_sample, pos_heli)},
    {"vel_heli", "m/s", 3, offsetof(jt_rel_sample, vel_heli)},
    {"acc_heli", "m/s2", 3, offsetof(jt_rel_sample, acc_heli)},
    {"q_heli_from_store", "1", 4, offsetof(jt_rel_sample, q_heli_from_store)},
    {"omega_store", "rad/s", 3, offsetof(jt_rel_sample, omega_store)},
    {"omega_dot_store", "rad/s2", 3, offsetof(jt_rel_sample, omega_dot_store)}};
