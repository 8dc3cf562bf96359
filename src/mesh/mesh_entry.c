/* A case's mesh entry's frame keys (docs/clearance.md, "Axes and units of a mesh entry"): the
 * file's length unit, its origin and its axes, read once for every reader of an entry (the
 * clearance's meshes, store.inertia: from_mesh, `jettison mesh info --axes --units`), so that
 * each sees the file in the same frame and refuses the same keys alike. */
#include "jettison/mesh.h"

#include "jettison/config.h"
#include "jettison/units.h"

#include <math.h>
#include <string.h>

/* scale: 1 mm (a length per file unit), or units: mm (the unit's name); not both. */
static jt_status read_scale(const jt_cfg_node *n, const jt_units *u, jt_mesh_source *s,
                            jt_error *err)
{
    const jt_cfg_node *un = jt_cfg_get(n, "units");
    jt_status st = jt_cfg_quantity(n, "scale", false, u, "m", "m", &s->scale, err);
    if (st == JT_OK && !(s->scale > 0)) {
        st = jt_cfg_fail(jt_cfg_get(n, "scale"), err, "expected a length > 0 per file unit");
    }
    if (st != JT_OK || un == NULL) {
        return st;
    }
    const char *text = jt_cfg_node_scalar(un);
    if (jt_cfg_get(n, "scale") != NULL) {
        return jt_cfg_fail(un, err,
                           "give scale (a length per file unit) or units (its name), "
                           "not both");
    }
    jt_error local = {0};
    /* a name, not a quantity: "2 mm" per unit is a scale, said as one */
    if (text == NULL || text[0] == '\0' || strchr("0123456789+-.", text[0]) != NULL ||
        jt_units_convert(u, 1.0, text, "m", &s->scale, &local) != JT_OK || !(s->scale > 0)) {
        return jt_cfg_fail(un, err,
                           "expected the name of the file's length unit (mm, cm, m, "
                           "in, ft), found '%s'%s%s",
                           text != NULL ? text : "a list or map", local.message[0] ? ": " : "",
                           local.message);
    }
    return JT_OK;
}

/* Where the words say a right-handed file's third axis points, for the reflection's warning. */
static const char *third_axis(jt_mat3 m)
{
    static const char *const words[] = {"forward", "aft", "right", "left", "down", "up"};
    jt_vec3 x = {m.m[0][0], m.m[1][0], m.m[2][0]}, y = {m.m[0][1], m.m[1][1], m.m[2][1]};
    jt_vec3 z = jt_vec3_cross(x, y);
    double c[3] = {z.x, z.y, z.z};
    for (int k = 0; k < 3; k++) {
        if (fabs(c[k]) > 0.5) {
            return words[2 * k + (c[k] < 0)];
        }
    }
    return "along x cross y";
}

/* attitude: [roll, pitch, yaw] of the file's axes, or axes: [aft, up, left] (the cfd_axes
 * words), not both; origin. A reflection is allowed and said: mirroring a part is a choice (a
 * left pylon from a right one), but the same words written for a right-handed file by mistake
 * would mirror the whole helicopter without a sign. */
static jt_status read_frame(const jt_cfg_node *n, const jt_units *u, const jt_sink *sink,
                            jt_mesh_source *s, jt_error *err)
{
    double att[3] = {0, 0, 0}, org[3] = {0, 0, 0};
    const jt_cfg_node *ax = jt_cfg_get(n, "axes");
    jt_status st = jt_cfg_quantity_array(n, "origin", false, u, "m", "m", org, 3, err);
    st = st == JT_OK ? jt_cfg_quantity_array(n, "attitude", false, u, "rad", "deg", att, 3, err)
                     : st;
    s->transform = true;
    s->origin = jt_vec3_make(org[0], org[1], org[2]);
    s->frame_from_file = jt_quat_to_mat3(jt_quat_from_euler321(att[2], att[1], att[0]));
    if (st != JT_OK || ax == NULL) {
        return st;
    }
    if (jt_cfg_get(n, "attitude") != NULL) {
        return jt_cfg_fail(ax, err,
                           "give attitude (the file's axes turned) or axes (where they "
                           "point), not both");
    }
    bool reflect = false;
    st = jt_cfg_mesh_axes(ax, &s->frame_from_file, &reflect, err);
    if (st == JT_OK && reflect && sink != NULL) {
        jt_warn(sink, jt_cfg_node_file(ax), jt_cfg_node_line(ax), jt_cfg_node_field(ax),
                "the axes are a reflection (det -1): the mesh is loaded mirrored, its winding "
                "reversed; a right-handed file (as OBJ, glTF and AC3D are) with these x and y "
                "has z %s",
                third_axis(s->frame_from_file));
    }
    return st;
}

jt_status jt_mesh_entry_frame(const jt_cfg_node *entry, const jt_units *u, const jt_sink *sink,
                              jt_mesh_source *s, jt_error *err)
{
    jt_status st = read_scale(entry, u, s, err);
    return st == JT_OK ? read_frame(entry, u, sink, s, err) : st;
}
