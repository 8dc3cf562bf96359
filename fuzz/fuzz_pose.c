/* Fuzz target: the POSES file of `jettison distance` (docs/cli.md): one pose a line, 7 numbers
 * (x y z and a unit quaternion) or 12 (x y z and a rotation matrix), '#' comments. The parser is
 * static in cli/cmd_distance.c, so that file is compiled into this target (its command function
 * is left unused) and read_poses is called on the input written as poses.txt. */
#include "fuzz_util.h"

#include "../cli/cmd_distance.c"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[512];
    fz_write("poses.txt", data, size, path);
    pose_list l = {NULL, 0, 0};
    jt_error err;
    jt_status st = read_poses(path, &l, &err);
    fz_check(st, &err);
    for (int i = 0; i < l.n; i++) {
        /* every pose accepted is made an exact rotation with a finite translation */
        const jt_pose *p = &l.p[i].pose;
        if (!jt_mat3_is_rotation(p->rot, 1e-9) || !isfinite(p->pos.x + p->pos.y + p->pos.z)) {
            abort();
        }
    }
    free(l.p);
    return 0;
}
