/* The ground against the helicopter's mesh (include/jettison/clearance.h, jt_clear_ground_check):
 * no part of the helicopter may start below the ground (docs/frames.md, "The ground"). */
#include "jettison/clearance.h"
#include "jettison/mesh.h"

jt_status jt_clear_ground_check(const jt_mesh *heli, jt_quat q_ned_from_heli, double height,
                                jt_error *err)
{
    int n = jt_mesh_vertex_count(heli), low = -1;
    double depth = 0; /* the lowest vertex's z_ned: below the reference point */
    for (int i = 0; i < n; i++) {
        double z = jt_quat_rotate(q_ned_from_heli, jt_mesh_vertex(heli, i)).z;
        if (low < 0 || z > depth) {
            low = i;
            depth = z;
        }
    }
    if (low >= 0 && !(height > depth)) {
        jt_vec3 v = jt_mesh_vertex(heli, low);
        return jt_fail(err, JT_ERR_INPUT, "", 0, "H",
                       "expected the ground below the helicopter's lowest point: the ground is "
                       "%.3g m below the reference point, its mesh's lowest vertex (%.3g, %.3g, "
                       "%.3g) m in helicopter axes %.3g m at the trimmed attitude",
                       height, v.x, v.y, v.z, depth);
    }
    return JT_OK;
}
