/* Private to libjettison: the one table of a trajectory's HDF5 datasets, per sample, shared by
 * the drop's file (src/trajectory/drop_io.c: /store, /helicopter, /relative) and the run's
 * export (src/envelope/env_export.c: the same under each state's group). Names are relative to
 * their group; the order is the files' order. */
#ifndef JT_TRAJ_COLUMNS_H
#define JT_TRAJ_COLUMNS_H

#include "jettison/trajectory.h"

#include <stddef.h>

typedef struct jt_traj_column {
    const char *name; /* the dataset in its group */
    const char *unit; /* SI */
    int k;            /* doubles per sample: 1, or a vector's 3, a quaternion's 4 (w, x, y, z) */
    size_t off;       /* byte offset of those doubles in the group's sample type */
} jt_traj_column;

/* The helicopter's reference point and attitude at a sample's time (jt_drop_heli_pose). */
typedef struct jt_heli_sample {
    jt_vec3 pos_ned;
    jt_quat q_ned_from_heli;
    double flapping[3]; /* the main rotor's beta0, beta1c, beta1s (rad, jt_drop_flapping) */
} jt_heli_sample;

enum { JT_TRAJ_STORE_COLUMNS = 7, JT_TRAJ_HELI_COLUMNS = 3, JT_TRAJ_REL_COLUMNS = 7 };

/* /store: the store in the ground frame, of jt_traj_sample; [0] is the time */
extern const jt_traj_column jt_traj_store_columns[JT_TRAJ_STORE_COLUMNS];
/* /helicopter, of jt_heli_sample */
extern const jt_traj_column jt_traj_heli_columns[JT_TRAJ_HELI_COLUMNS];
/* /relative: the store relative to the helicopter, of jt_rel_sample; [0] is the time */
extern const jt_traj_column jt_traj_rel_columns[JT_TRAJ_REL_COLUMNS];

#endif
