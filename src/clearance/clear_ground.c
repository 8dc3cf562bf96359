/* The ground against the helicopter's mesh (include/jettison/clearance.h, jt_clear_ground_check):
 * no part of the helicopter may start below the ground (docs/frames.md, "The ground"). */
#include "jettison/clearance.h"
#include "jettison/mesh.h"

#include <math.h>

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

/* The lowest point (largest z_ned, from the reference point) of the mesh's box at attitude q:
 * no vertex lies lower. */
static double box_low(const jt_mesh_report *rep, jt_quat q)
{
    double low = 0;
    for (int i = 0; i < 8; i++) {
        jt_vec3 c = {(i & 1) ? rep->bbox_max.x : rep->bbox_min.x,
                     (i & 2) ? rep->bbox_max.y : rep->bbox_min.y,
                     (i & 4) ? rep->bbox_max.z : rep->bbox_min.z};
        double z = jt_quat_rotate(q, c).z;
        low = i == 0 || z > low ? z : low;
    }
    return low;
}

/* The lowest vertex's z_ned (from the reference point) at attitude q, exactly: *vertex is it. */
static double vertex_low(const jt_mesh *heli, jt_quat q, int *vertex)
{
    double low = 0;
    *vertex = -1;
    for (int i = 0; i < jt_mesh_vertex_count(heli); i++) {
        double z = jt_quat_rotate(q, jt_mesh_vertex(heli, i)).z;
        if (*vertex < 0 || z > low) {
            *vertex = i;
            low = z;
        }
    }
    return low;
}

/* The farthest the box's corners are from the reference point: a bound on how far a vertex moves
 * per radian of turn. */
static double box_reach(const jt_mesh_report *rep)
{
    double r = 0;
    for (int i = 0; i < 8; i++) {
        jt_vec3 c = {(i & 1) ? rep->bbox_max.x : rep->bbox_min.x,
                     (i & 2) ? rep->bbox_max.y : rep->bbox_min.y,
                     (i & 4) ? rep->bbox_max.z : rep->bbox_min.z};
        r = fmax(r, jt_vec3_norm(c));
    }
    return r;
}

static double turn_angle(jt_quat a, jt_quat b)
{
    jt_quat e = jt_quat_mul(jt_quat_conj(a), b);
    return 2 * atan2(sqrt(e.x * e.x + e.y * e.y + e.z * e.z), fabs(e.w));
}

jt_status jt_clear_ground_track(const jt_mesh *heli, int n, const double *t,
                                const jt_vec3 *pos_ned, const jt_quat *q_ned_from_heli,
                                double ground_z_ned, jt_error *err)
{
    if (jt_mesh_vertex_count(heli) == 0) {
        return JT_OK;
    }
    const jt_mesh_report *rep = jt_mesh_get_report(heli);
    double reach = box_reach(rep);
    for (int k = 0; k < n; k++) {
        /* between pose k and the next no vertex moves down by more than the reference point's
           vertical travel and the turn times the reach */
        int next = k + 1 < n ? k + 1 : k;
        double slack = fabs(pos_ned[next].z - pos_ned[k].z) +
                       turn_angle(q_ned_from_heli[k], q_ned_from_heli[next]) * reach;
        if (pos_ned[k].z + box_low(rep, q_ned_from_heli[k]) + slack < ground_z_ned &&
            pos_ned[next].z + box_low(rep, q_ned_from_heli[next]) + slack < ground_z_ned) {
            continue; /* even the box stays clear: most poses */
        }
        int va, vb;
        double za = pos_ned[k].z + vertex_low(heli, q_ned_from_heli[k], &va);
        double zb = pos_ned[next].z + vertex_low(heli, q_ned_from_heli[next], &vb);
        if (fmax(za, zb) + slack >= ground_z_ned) {
            jt_vec3 v = jt_mesh_vertex(heli, za >= zb ? va : vb);
            return jt_fail(err, JT_ERR_INPUT, "", 0, "H",
                           "expected the ground below the helicopter's lowest point over the "
                           "flight: its mesh's vertex (%.3g, %.3g, %.3g) m in helicopter axes "
                           "comes within %.3g m of the ground (the most it can move between "
                           "two samples) between t = %.4g s and %.4g s",
                           v.x, v.y, v.z, slack, t[k], t[next]);
        }
    }
    return JT_OK;
}
