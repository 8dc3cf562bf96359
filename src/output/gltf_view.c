/* jt_view_gltf: one flight state of an envelope run as one animated binary glTF file.
 *
 * What a reviewer needs to see is what the clearance checked: the store moving relative to the
 * fixed helicopter along the stored trajectory, the closest approach and, when there was one,
 * the contact. So the file holds both meshes (decimated for viewing by decimate.c; the exact
 * meshes stay with the clearance), one node per body animated at exactly the stored sample
 * times, and two markers that appear at their moments (a scale animation from 0 to 1 with STEP
 * interpolation: glTF has no visibility channel, and KHR_animation_pointer is not widely read).
 *
 * Keyframes are the stored samples themselves, not a resampling: glTF's LINEAR interpolation
 * between them (lerp for translation, slerp for rotation) is not the quintic/cubic Hermite
 * motion the clearance used between samples, but at 100 Hz the difference is far below a mesh
 * triangle, and the tests can compare the file with `jettison export` sample by sample. The
 * store's translation is its mesh origin, the reference point (r_ref = r_cg - R cg_store),
 * because the mesh hangs there; the c.g. would shift the store by its c.g. offset. Quaternions
 * keep one hemisphere along the track (q and -q are the same attitude, but slerp between
 * neighbours of opposite sign takes the long way round).
 *
 * The closest points are computed again from the exact meshes at the closest pass (else the
 * minimum after separation) against the part the summary names (jt_run_data_closest): the
 * summary keeps the distance, not the points. The
 * contact point is the same query at t_contact, where the bodies touch.
 *
 * All geometry is converted to glTF's axes once, here and in decimate.c (gltf_impl.h): the file
 * has no root rotation node, so its coordinates read directly as glTF's.
 *
 * Rotor parts are translucent (BLEND): seen from above, an opaque main-rotor disc hides the
 * store. A file may also hold one body only (jt_gltf_content): a report shows many states of a
 * series over one helicopter file, each state's store file loaded beside it. Both are in the
 * helicopter frame, where the helicopter node has the identity transform, so the markers, the
 * helicopter's children in a whole file, sit at the store file's root at the same coordinates. */
#include "output/gltf_impl.h"

#include "core/util.h"

#include <assert.h>
#include <ctype.h>
#include <stdlib.h>
#include <string.h>

enum { EXTRA_ACCESSORS = 24 };

static const float HELI_PALETTE[][3] = {
    {0.62f, 0.65f, 0.68f}, {0.42f, 0.50f, 0.60f}, {0.70f, 0.67f, 0.58f},
    {0.48f, 0.57f, 0.48f}, {0.58f, 0.50f, 0.62f}, {0.38f, 0.42f, 0.46f},
};
enum { N_PALETTE = sizeof HELI_PALETTE / sizeof HELI_PALETTE[0] };
static const float STORE_RGB[3] = {1.0f, 0.42f, 0.0f};
static const float SEGMENT_RGB[3] = {0.95f, 0.05f, 0.05f};
static const float CONTACT_RGB[3] = {1.0f, 0.0f, 0.85f};
/* a rotor's opacity: enough to see the disc, little enough to see the store through it */
static const float ROTOR_ALPHA = 0.3f;

/* An octahedron of 6 vertices and 8 outward triangles (a marker that needs no normals). */
enum { OCT_V = 6, OCT_T = 8 };
static const uint32_t OCT_TRI[3 * OCT_T] = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4,
                                            2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};

typedef struct view {
    const jt_run_data *d;
    int series, state;
    jt_gltf_opts o;
    jt_state_record rec;
    jt_run_traj tr;
    jt_mesh *own_heli; /* the state's helicopter when its rotor is flapped (owned), else NULL */
    int main_rotor;    /* the helicopter's part of clearance.main_rotor; -1: none */
    /* empty (no parts) for a body the content leaves out */
    jt_gltf_shape heli, store;
    int n;                    /* samples */
    float *times;             /* n */
    float *store_t, *store_r; /* 3 n, 4 n (x y z w) */
    float *heli_t, *heli_r;   /* ground frame only */
    bool closest, contact;
    double closest_t;                        /* s: the closest pass, else the minimum */
    jt_vec3 closest_a, closest_b, contact_p; /* glTF axes */
    float marker_r;                          /* m */
    float seg_xyz[6], ends_xyz[3 * 2 * OCT_V], contact_xyz[3 * OCT_V];
    uint32_t ends_tri[3 * 2 * OCT_T];
    float closest_keys[2], closest_scale[6], contact_keys[2], contact_scale[6];
    int closest_n, contact_n; /* keys */
    jt_gltf_accessor *acc;
    jt_gltf_array *arr;
    int n_acc, cap_acc;
    jt_gltf_json js;
    size_t bytes;
} view;

jt_gltf_opts jt_gltf_opts_default(void)
{
    return (jt_gltf_opts){.frame = JT_GLTF_FRAME_HELICOPTER,
                          .content = JT_GLTF_CONTENT_ALL,
                          .max_triangles_heli = 60000,
                          .max_triangles_store = 8000,
                          .sample = -1};
}

static bool has_heli(const view *v)
{
    return v->o.content != JT_GLTF_CONTENT_STORE;
}

static bool has_store(const view *v)
{
    return v->o.content != JT_GLTF_CONTENT_HELICOPTER;
}

/* ---- the animation tracks -------------------------------------------------------------------- */

static void put_vec(float *o, jt_vec3 v)
{
    o[0] = (float)v.x;
    o[1] = (float)v.y;
    o[2] = (float)v.z;
}

/* q in glTF's component order (x y z w), in the hemisphere of the previous key *prev */
static void put_quat(float *o, jt_quat q, jt_quat *prev, bool first)
{
    q = jt_quat_normalize(jt_gltf_quat_from_heli(q));
    if (!first && q.w * prev->w + q.x * prev->x + q.y * prev->y + q.z * prev->z < 0.0) {
        q = (jt_quat){-q.w, -q.x, -q.y, -q.z};
    }
    *prev = q;
    o[0] = (float)q.x;
    o[1] = (float)q.y;
    o[2] = (float)q.z;
    o[3] = (float)q.w;
}

/* Where the store's mesh origin is when its c.g. is at cg_pos with attitude q. */
static jt_vec3 mesh_origin(jt_vec3 cg_pos, jt_quat q, jt_vec3 cg_store)
{
    return jt_vec3_sub(cg_pos, jt_quat_rotate(q, cg_store));
}

static jt_status alloc_tracks(view *v, jt_error *err)
{
    size_t n = (size_t)v->n;
    v->times = malloc(n * sizeof *v->times);
    v->store_t = malloc(3 * n * sizeof *v->store_t);
    v->store_r = malloc(4 * n * sizeof *v->store_r);
    if (v->o.frame == JT_GLTF_FRAME_GROUND) {
        v->heli_t = malloc(3 * n * sizeof *v->heli_t);
        v->heli_r = malloc(4 * n * sizeof *v->heli_r);
    }
    bool ground_ok = v->o.frame != JT_GLTF_FRAME_GROUND || (v->heli_t != NULL && v->heli_r != NULL);
    if (v->times == NULL || v->store_t == NULL || v->store_r == NULL || !ground_ok) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %d samples", v->n);
    }
    return JT_OK;
}

static jt_status make_tracks(view *v, jt_error *err)
{
    const jt_run_traj *tr = &v->tr;
    v->n = tr->n;
    if (tr->rel.n != tr->n || tr->n < 1) {
        return jt_fail(err, JT_ERR_FORMAT, jt_run_data_dir(v->d), 0, "trajectories",
                       "series %d state %d: %d samples and %d relative ones", v->series, v->state,
                       tr->n, tr->rel.n);
    }
    jt_status st = alloc_tracks(v, err);
    if (st != JT_OK) {
        return st;
    }
    jt_vec3 cg = jt_run_data_store_cg(v->d, v->series);
    bool ground = v->o.frame == JT_GLTF_FRAME_GROUND;
    jt_quat prev_s = {1, 0, 0, 0}, prev_h = {1, 0, 0, 0};
    for (int k = 0; k < v->n; k++) {
        v->times[k] = (float)tr->t[k];
        if (k > 0 && !(v->times[k] > v->times[k - 1])) {
            return jt_fail(err, JT_ERR_INPUT, jt_run_data_dir(v->d), 0, "time",
                           "samples %d and %d at %.17g s and %.17g s are not increasing in "
                           "single precision (glTF's times are floats)",
                           k - 1, k, tr->t[k - 1], tr->t[k]);
        }
        jt_vec3 pos = ground ? tr->store_pos_ned[k] : tr->rel.samples[k].pos_heli;
        jt_quat q = ground ? tr->store_q_ned[k] : tr->rel.samples[k].q_heli_from_store;
        put_vec(v->store_t + 3 * k, jt_gltf_from_heli(mesh_origin(pos, q, cg)));
        put_quat(v->store_r + 4 * k, q, &prev_s, k == 0);
        if (ground) {
            put_vec(v->heli_t + 3 * k, jt_gltf_from_heli(tr->heli_pos_ned[k]));
            put_quat(v->heli_r + 4 * k, tr->heli_q_ned[k], &prev_h, k == 0);
        }
    }
    return JT_OK;
}

/* ---- markers --------------------------------------------------------------------------------- */

static void octahedron(float *xyz, jt_vec3 c, float r)
{
    static const float dir[OCT_V][3] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                        {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
    for (int i = 0; i < OCT_V; i++) {
        xyz[3 * i] = (float)c.x + r * dir[i][0];
        xyz[3 * i + 1] = (float)c.y + r * dir[i][1];
        xyz[3 * i + 2] = (float)c.z + r * dir[i][2];
    }
}

/* A marker shown from time t: scale 0 before, 1 from t (one key when t is the first sample). */
static int step_keys(const view *v, double t, float keys[2], float scale[6])
{
    float tf = (float)t;
    memset(scale, 0, 6 * sizeof *scale);
    if (!(tf > v->times[0])) {
        keys[0] = v->times[0];
        scale[0] = scale[1] = scale[2] = 1.0f;
        return 1;
    }
    keys[0] = v->times[0];
    keys[1] = tf;
    scale[3] = scale[4] = scale[5] = 1.0f;
    return 2;
}

static const char *part_or_null(const char *name)
{
    return name[0] != '\0' ? name : NULL;
}

static double store_extent(const view *v)
{
    const jt_mesh_report *r = jt_mesh_get_report(jt_run_data_store(v->d, v->series));
    return r->largest_extent;
}

static jt_status find_markers(view *v, jt_error *err)
{
    const jt_state_record *r = &v->rec;
    bool checked = jt_verdict_checked(r->verdict);
    v->marker_r = (float)fmin(0.25, fmax(0.01, 0.02 * store_extent(v)));
    jt_clear_result res;
    /* the closest pass, else the minimum after separation; in a collision both are 0 at the
       contact: the contact marker shows it */
    bool pass = isfinite(r->t_pass) && r->d_pass > 0.0;
    double t_mark = pass ? r->t_pass : r->t_min;
    const char *part = pass ? r->pass_part : r->min_part_heli;
    if (checked && isfinite(t_mark) && (pass || r->min_distance > 0.0)) {
        jt_status st = jt_run_data_closest(v->d, v->series, &v->tr, t_mark, part_or_null(part),
                                           &res, err);
        if (st != JT_OK) {
            return st;
        }
        v->closest = isfinite(res.point_a.x) && isfinite(res.point_b.x);
        v->closest_t = t_mark;
        v->closest_a = jt_gltf_from_heli(res.point_a);
        v->closest_b = jt_gltf_from_heli(res.point_b);
    }
    if (checked && isfinite(r->t_contact)) { /* a collision, or a hung-up store that struck */
        jt_status st = jt_run_data_closest(v->d, v->series, &v->tr, r->t_contact,
                                           part_or_null(r->contact_part_heli), &res, err);
        if (st != JT_OK) {
            return st;
        }
        v->contact = isfinite(res.point_a.x);
        v->contact_p = jt_gltf_from_heli(res.point_a);
    }
    return JT_OK;
}

static void marker_geometry(view *v)
{
    if (v->closest) {
        jt_vec3 ab = jt_vec3_sub(v->closest_b, v->closest_a); /* relative to the node at a */
        memset(v->seg_xyz, 0, sizeof v->seg_xyz);
        put_vec(v->seg_xyz + 3, ab);
        octahedron(v->ends_xyz, (jt_vec3){0, 0, 0}, 0.5f * v->marker_r);
        octahedron(v->ends_xyz + 3 * OCT_V, ab, 0.5f * v->marker_r);
        for (int i = 0; i < 3 * OCT_T; i++) {
            v->ends_tri[i] = OCT_TRI[i];
            v->ends_tri[3 * OCT_T + i] = OCT_TRI[i] + OCT_V;
        }
        v->closest_n = step_keys(v, v->closest_t, v->closest_keys, v->closest_scale);
    }
    if (v->contact) {
        octahedron(v->contact_xyz, (jt_vec3){0, 0, 0}, v->marker_r);
        v->contact_n = step_keys(v, v->rec.t_contact, v->contact_keys, v->contact_scale);
    }
}

/* ---- accessors ------------------------------------------------------------------------------- */

static int add_array(view *v, int comps, const float *f, const uint32_t *u, size_t count,
                     int target, bool minmax)
{
    int k = v->n_acc++;
    assert(k < v->cap_acc); /* EXTRA_ACCESSORS counts the markers and tracks */
    v->arr[k] = (jt_gltf_array){.f = f, .u = u, .comps = comps};
    v->acc[k] =
        (jt_gltf_accessor){.comps = comps,
                           .component_type = f != NULL ? JT_GLTF_FLOAT : JT_GLTF_UNSIGNED_INT,
                           .target = target,
                           .count = count,
                           .get = jt_gltf_get_array,
                           .ctx = &v->arr[k],
                           .want_minmax = minmax};
    return k;
}

static jt_status alloc_accessors(view *v, jt_error *err)
{
    v->cap_acc = 2 * (v->heli.n_parts + v->store.n_parts) + EXTRA_ACCESSORS;
    v->acc = calloc((size_t)v->cap_acc, sizeof *v->acc);
    v->arr = calloc((size_t)v->cap_acc, sizeof *v->arr);
    if (v->acc == NULL || v->arr == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for the accessors");
    }
    return JT_OK;
}

/* ---- the JSON document ----------------------------------------------------------------------- */

/* Node and mesh numbering, fixed by the order below; a body left out has no parts. */
typedef struct layout {
    int heli_node, store_node, closest_node, contact_node; /* -1: none */
    int store_mesh, closest_mesh, contact_mesh;
    int store_material, segment_material, contact_material;
} layout;

static layout make_layout(const view *v)
{
    layout l;
    int ph = v->heli.n_parts, ps = v->store.n_parts, next = 0;
    l.heli_node = has_heli(v) ? next : -1;
    next += has_heli(v) ? 1 + ph : 0;
    l.store_node = has_store(v) ? next : -1;
    next += has_store(v) ? 1 + ps : 0;
    l.closest_node = v->closest ? next++ : -1;
    l.contact_node = v->contact ? next : -1;
    l.store_mesh = ph;
    l.closest_mesh = ph + ps;
    l.contact_mesh = l.closest_mesh + (v->closest ? 1 : 0);
    l.store_material = ph;
    l.segment_material = ph + 1;                        /* only when there is a segment */
    l.contact_material = ph + 1 + (v->closest ? 1 : 0); /* only with a contact */
    return l;
}

static void json_floats(jt_gltf_json *j, const char *key, const float *f, int n)
{
    jt_gltf_json_printf(j, ",\"%s\":[", key);
    for (int i = 0; i < n; i++) {
        jt_gltf_json_printf(j, "%s", i > 0 ? "," : "");
        jt_gltf_json_float(j, f[i]);
    }
    jt_gltf_json_printf(j, "]");
}

static void json_finite(jt_gltf_json *j, const char *key, double x)
{
    if (isfinite(x)) {
        jt_gltf_json_printf(j, ",\"%s\":%.17g", key, x);
    }
}

/* The state's figures from the summary, for the scene's extras (JSON has no NaN: a figure
 * that does not exist is left out). */
static void json_figures(view *v)
{
    jt_gltf_json *j = &v->js;
    json_finite(j, "t_separation_s", v->rec.t_separation);
    json_finite(j, "d_pass_m", v->rec.d_pass);
    json_finite(j, "t_pass_s", v->rec.t_pass);
    json_finite(j, "min_distance_m", v->rec.min_distance);
    json_finite(j, "t_min_s", v->rec.t_min);
    json_finite(j, "t_clear_s", v->rec.t_clear);
    json_finite(j, "t_contact_s", v->rec.t_contact);
    if (isfinite(v->rec.t_contact)) {
        jt_gltf_json_printf(j, ",\"recontact\":%s", v->rec.recontact ? "true" : "false");
    }
    if (v->rec.pass_part[0] != '\0') {
        jt_gltf_json_printf(j, ",\"pass_part\":");
        jt_gltf_json_string(j, v->rec.pass_part);
    }
    json_finite(j, "inflow_gap_deg", v->rec.inflow_gap_deg);
    if (v->rec.n_samples > 0) {
        jt_gltf_json_printf(j, ",\"polar_coverage\":\"%s\"",
                            v->rec.extrapolated ? "extrapolated" : "covered");
    }
    if (v->rec.min_part_heli[0] != '\0') {
        jt_gltf_json_printf(j, ",\"min_part_helicopter\":");
        jt_gltf_json_string(j, v->rec.min_part_heli);
    }
}

/* The scene's root nodes: the bodies written, and in a store file the markers too (a whole
 * file has them under the helicopter). */
static void json_roots(view *v, const layout *l)
{
    int roots[4] = {l->heli_node, l->store_node, -1, -1}, n = 0;
    if (l->heli_node < 0) {
        roots[2] = l->closest_node;
        roots[3] = l->contact_node;
    }
    jt_gltf_json_printf(&v->js, ",\"nodes\":[");
    for (int k = 0; k < 4; k++) {
        if (roots[k] >= 0) {
            jt_gltf_json_printf(&v->js, "%s%d", n++ > 0 ? "," : "", roots[k]);
        }
    }
    jt_gltf_json_printf(&v->js, "]");
}

/* A helicopter file is shared by the states of its series: it holds no state's verdict or
 * figures, only where it comes from. */
static void json_scene(view *v, const layout *l)
{
    jt_gltf_json *j = &v->js;
    const jt_envelope *e = jt_run_data_envelope(v->d);
    jt_gltf_json_printf(j, "\"asset\":{\"version\":\"2.0\",\"generator\":");
    char gen[160];
    snprintf(gen, sizeof gen, "jettison %s (jettison view)", jt_version());
    jt_gltf_json_string(j, gen);
    jt_gltf_json_printf(j, "},\"scene\":0,\"scenes\":[{\"name\":");
    char name[200];
    snprintf(name, sizeof name, "%s %s %d", jt_envelope_series_name(e, v->series),
             has_store(v) ? "state" : "helicopter of state", v->state);
    jt_gltf_json_string(j, name);
    json_roots(v, l);
    jt_gltf_json_printf(j, ",\"extras\":{\"series\":");
    jt_gltf_json_string(j, jt_envelope_series_name(e, v->series));
    jt_gltf_json_printf(j, ",\"state\":%d", v->state);
    if (has_store(v)) {
        jt_gltf_json_printf(j, ",\"verdict\":\"%s\"", jt_verdict_name(v->rec.verdict));
    }
    jt_gltf_json_printf(j, ",\"frame\":\"%s\"",
                        v->o.frame == JT_GLTF_FRAME_GROUND ? "ground" : "helicopter");
    if (has_store(v)) {
        json_figures(v);
    }
    jt_gltf_json_printf(j, "}}]");
}

static void json_body_node(view *v, const char *name, const jt_gltf_shape *s, int first_child,
                           const float *t, const float *r, int extra1, int extra2)
{
    jt_gltf_json *j = &v->js;
    jt_gltf_json_printf(j, "{\"name\":\"%s\",\"children\":[", name);
    for (int p = 0; p < s->n_parts; p++) {
        jt_gltf_json_printf(j, "%s%d", p > 0 ? "," : "", first_child + p);
    }
    if (extra1 >= 0) {
        jt_gltf_json_printf(j, ",%d", extra1);
    }
    if (extra2 >= 0) {
        jt_gltf_json_printf(j, ",%d", extra2);
    }
    jt_gltf_json_printf(j, "]");
    if (t != NULL) {
        json_floats(j, "translation", t, 3);
        json_floats(j, "rotation", r, 4);
    }
    jt_gltf_json_printf(j, "}");
}

static void json_part_nodes(view *v, const jt_gltf_shape *s, int first_mesh)
{
    for (int p = 0; p < s->n_parts; p++) {
        jt_gltf_json_printf(&v->js, ",{\"name\":");
        jt_gltf_json_string(&v->js, s->parts[p].name);
        jt_gltf_json_printf(&v->js, ",\"mesh\":%d}", first_mesh + p);
    }
}

static void json_marker_node(view *v, const char *name, int mesh, jt_vec3 at, const float *scale0)
{
    float t[3];
    put_vec(t, at);
    jt_gltf_json_printf(&v->js, ",{\"name\":\"%s\",\"mesh\":%d", name, mesh);
    json_floats(&v->js, "translation", t, 3);
    json_floats(&v->js, "scale", scale0, 3);
    jt_gltf_json_printf(&v->js, "}");
}

static void json_nodes(view *v, const layout *l)
{
    bool ground = v->o.frame == JT_GLTF_FRAME_GROUND;
    jt_gltf_json_printf(&v->js, ",\"nodes\":[");
    if (has_heli(v)) { /* in a whole file the markers are the helicopter's children */
        bool markers = has_store(v);
        json_body_node(v, "helicopter", &v->heli, l->heli_node + 1, ground ? v->heli_t : NULL,
                       ground ? v->heli_r : NULL, markers ? l->closest_node : -1,
                       markers ? l->contact_node : -1);
        json_part_nodes(v, &v->heli, 0);
    }
    if (has_store(v)) {
        jt_gltf_json_printf(&v->js, "%s", has_heli(v) ? "," : "");
        json_body_node(v, "store", &v->store, l->store_node + 1, v->store_t, v->store_r, -1, -1);
        json_part_nodes(v, &v->store, l->store_mesh);
    }
    if (v->closest) {
        json_marker_node(v, "closest-points", l->closest_mesh, v->closest_a, v->closest_scale);
    }
    if (v->contact) {
        json_marker_node(v, "contact", l->contact_mesh, v->contact_p, v->contact_scale);
    }
    jt_gltf_json_printf(&v->js, "]");
}

static void json_primitive(view *v, int pos, int idx, int material, int mode)
{
    jt_gltf_json_printf(&v->js, "{\"attributes\":{\"POSITION\":%d}", pos);
    if (idx >= 0) {
        jt_gltf_json_printf(&v->js, ",\"indices\":%d", idx);
    }
    jt_gltf_json_printf(&v->js, ",\"material\":%d,\"mode\":%d}", material, mode);
}

static void json_part_meshes(view *v, const jt_gltf_shape *s, int material0, bool one_material,
                             bool *first)
{
    for (int p = 0; p < s->n_parts; p++) {
        const jt_gltf_part *part = &s->parts[p];
        int pos =
            add_array(v, 3, part->xyz, NULL, (size_t)part->n_vertices, JT_GLTF_ARRAY_BUFFER, true);
        int idx = add_array(v, 1, NULL, part->tri, 3 * (size_t)part->n_triangles,
                            JT_GLTF_ELEMENT_ARRAY_BUFFER, false);
        jt_gltf_json_printf(&v->js, "%s{\"name\":", *first ? "" : ",");
        *first = false;
        jt_gltf_json_string(&v->js, part->name);
        jt_gltf_json_printf(&v->js, ",\"primitives\":[");
        json_primitive(v, pos, idx, one_material ? material0 : material0 + p, 4);
        jt_gltf_json_printf(&v->js, "]}");
    }
}

static void json_meshes(view *v, const layout *l)
{
    bool first = true;
    jt_gltf_json_printf(&v->js, ",\"meshes\":[");
    json_part_meshes(v, &v->heli, 0, false, &first);
    json_part_meshes(v, &v->store, l->store_material, true, &first); /* none: no store */
    if (v->closest) {
        int seg = add_array(v, 3, v->seg_xyz, NULL, 2, JT_GLTF_ARRAY_BUFFER, true);
        int ends = add_array(v, 3, v->ends_xyz, NULL, 2 * OCT_V, JT_GLTF_ARRAY_BUFFER, true);
        int tri =
            add_array(v, 1, NULL, v->ends_tri, 3 * 2 * OCT_T, JT_GLTF_ELEMENT_ARRAY_BUFFER, false);
        jt_gltf_json_printf(&v->js, ",{\"name\":\"closest-points\",\"primitives\":[");
        json_primitive(v, seg, -1, l->segment_material, 1); /* LINES */
        jt_gltf_json_printf(&v->js, ",");
        json_primitive(v, ends, tri, l->segment_material, 4);
        jt_gltf_json_printf(&v->js, "]}");
    }
    if (v->contact) {
        int pos = add_array(v, 3, v->contact_xyz, NULL, OCT_V, JT_GLTF_ARRAY_BUFFER, true);
        int idx = add_array(v, 1, NULL, OCT_TRI, 3 * OCT_T, JT_GLTF_ELEMENT_ARRAY_BUFFER, false);
        jt_gltf_json_printf(&v->js, ",{\"name\":\"contact\",\"primitives\":[");
        json_primitive(v, pos, idx, l->contact_material, 4);
        jt_gltf_json_printf(&v->js, "]}");
    }
    jt_gltf_json_printf(&v->js, "]");
}

typedef enum material_kind {
    MATERIAL_OPAQUE,
    MATERIAL_ROTOR, /* translucent: the store shows through the disc */
    MATERIAL_MARKER /* emissive in its own colour: bright in any lighting */
} material_kind;

static void json_material(view *v, const char *name, const float rgb[3], material_kind kind,
                          bool first)
{
    jt_gltf_json_printf(&v->js, "%s{\"name\":", first ? "" : ",");
    jt_gltf_json_string(&v->js, name);
    float c[4] = {rgb[0], rgb[1], rgb[2], kind == MATERIAL_ROTOR ? ROTOR_ALPHA : 1.0f};
    if (kind == MATERIAL_ROTOR) {
        jt_gltf_json_printf(&v->js, ",\"alphaMode\":\"BLEND\"");
    }
    /* doubleSided: the meshes need not be closed, and clustering can turn a thin wall over */
    jt_gltf_json_printf(&v->js, ",\"doubleSided\":true,\"pbrMetallicRoughness\":{"
                                "\"metallicFactor\":0,\"roughnessFactor\":0.8");
    json_floats(&v->js, "baseColorFactor", c, 4);
    jt_gltf_json_printf(&v->js, "}");
    if (kind == MATERIAL_MARKER) {
        json_floats(&v->js, "emissiveFactor", rgb, 3);
    }
    jt_gltf_json_printf(&v->js, "}");
}

/* The series' main rotor, and any part whose name holds "rotor" in any case (main_rotor,
 * "Tail Rotor"): a mesh's rotor parts need not be the one clearance.main_rotor flaps. */
static bool is_rotor(const view *v, int part)
{
    static const char word[] = "rotor";
    if (part == v->main_rotor) {
        return true;
    }
    for (const char *p = v->heli.parts[part].name; *p != '\0'; p++) {
        size_t k = 0;
        while (word[k] != '\0' && tolower((unsigned char)p[k]) == word[k]) {
            k++;
        }
        if (word[k] == '\0') {
            return true;
        }
    }
    return false;
}

static void json_materials(view *v)
{
    jt_gltf_json_printf(&v->js, ",\"materials\":[");
    for (int p = 0; p < v->heli.n_parts; p++) {
        json_material(v, v->heli.parts[p].name, HELI_PALETTE[p % N_PALETTE],
                      is_rotor(v, p) ? MATERIAL_ROTOR : MATERIAL_OPAQUE, p == 0);
    }
    if (has_store(v)) {
        json_material(v, "store", STORE_RGB, MATERIAL_OPAQUE, v->heli.n_parts == 0);
    }
    if (v->closest) {
        json_material(v, "closest-points", SEGMENT_RGB, MATERIAL_MARKER, false);
    }
    if (v->contact) {
        json_material(v, "contact", CONTACT_RGB, MATERIAL_MARKER, false);
    }
    jt_gltf_json_printf(&v->js, "]");
}

/* ---- the animation --------------------------------------------------------------------------- */

typedef struct anim {
    int n;
    int input[8], output[8], node[8];
    const char *path[8], *interp[8];
} anim;

static void anim_add(anim *a, int input, int output, int node, const char *path, const char *interp)
{
    int k = a->n++;
    a->input[k] = input;
    a->output[k] = output;
    a->node[k] = node;
    a->path[k] = path;
    a->interp[k] = interp;
}

static void json_animation(view *v, const layout *l)
{
    anim a = {0};
    size_t n = (size_t)v->n;
    int times = add_array(v, 1, v->times, NULL, n, 0, true);
    anim_add(&a, times, add_array(v, 3, v->store_t, NULL, n, 0, false), l->store_node,
             "translation", "LINEAR");
    anim_add(&a, times, add_array(v, 4, v->store_r, NULL, n, 0, false), l->store_node, "rotation",
             "LINEAR");
    if (v->o.frame == JT_GLTF_FRAME_GROUND) {
        anim_add(&a, times, add_array(v, 3, v->heli_t, NULL, n, 0, false), l->heli_node,
                 "translation", "LINEAR");
        anim_add(&a, times, add_array(v, 4, v->heli_r, NULL, n, 0, false), l->heli_node, "rotation",
                 "LINEAR");
    }
    if (v->closest) {
        int in = add_array(v, 1, v->closest_keys, NULL, (size_t)v->closest_n, 0, true);
        int out = add_array(v, 3, v->closest_scale, NULL, (size_t)v->closest_n, 0, false);
        anim_add(&a, in, out, l->closest_node, "scale", "STEP");
    }
    if (v->contact) {
        int in = add_array(v, 1, v->contact_keys, NULL, (size_t)v->contact_n, 0, true);
        int out = add_array(v, 3, v->contact_scale, NULL, (size_t)v->contact_n, 0, false);
        anim_add(&a, in, out, l->contact_node, "scale", "STEP");
    }
    jt_gltf_json_printf(&v->js, ",\"animations\":[{\"name\":\"release\",\"channels\":[");
    for (int k = 0; k < a.n; k++) {
        jt_gltf_json_printf(&v->js, "%s{\"sampler\":%d,\"target\":{\"node\":%d,\"path\":\"%s\"}}",
                            k > 0 ? "," : "", k, a.node[k], a.path[k]);
    }
    jt_gltf_json_printf(&v->js, "],\"samplers\":[");
    for (int k = 0; k < a.n; k++) {
        jt_gltf_json_printf(&v->js, "%s{\"input\":%d,\"output\":%d,\"interpolation\":\"%s\"}",
                            k > 0 ? "," : "", a.input[k], a.output[k], a.interp[k]);
    }
    jt_gltf_json_printf(&v->js, "]}]");
}

/* ---- the whole ------------------------------------------------------------------------------- */

static jt_status check_inputs(const view *v, const char *path, jt_error *err)
{
    if (path == NULL || path[0] == '\0') {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "path", "no output file given");
    }
    if (v->o.frame != JT_GLTF_FRAME_HELICOPTER && v->o.frame != JT_GLTF_FRAME_GROUND) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "frame",
                       "frame %d: expected helicopter or "
                       "ground",
                       (int)v->o.frame);
    }
    if (v->o.content != JT_GLTF_CONTENT_ALL && v->o.content != JT_GLTF_CONTENT_HELICOPTER &&
        v->o.content != JT_GLTF_CONTENT_STORE) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "content",
                       "content %d: expected all, helicopter or store", (int)v->o.content);
    }
    /* over the ground both bodies move: a helicopter file could not serve the store files */
    if (v->o.content != JT_GLTF_CONTENT_ALL && v->o.frame == JT_GLTF_FRAME_GROUND) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "content",
                       "a %s-only file needs the helicopter frame, where the helicopter stands "
                       "still: the ground frame writes only whole files",
                       v->o.content == JT_GLTF_CONTENT_STORE ? "store" : "helicopter");
    }
    if (v->o.max_triangles_heli < 0 || v->o.max_triangles_store < 0) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "max_triangles",
                       "a negative triangle budget (%d, %d): 0 keeps every triangle",
                       v->o.max_triangles_heli, v->o.max_triangles_store);
    }
    if (jt_run_data_helicopter(v->d, v->series) == NULL ||
        jt_run_data_store(v->d, v->series) == NULL) {
        return jt_fail(err, JT_ERR_USAGE, jt_run_data_dir(v->d), 0, "",
                       "the run folder was opened without its meshes (load_meshes)");
    }
    return JT_OK;
}

/* The bodies the content holds; the helicopter as the state's check saw it (its main rotor
 * flapped by the state's flapping, jt_run_data_state_helicopter). */
static jt_status decimate_bodies(view *v, jt_error *err)
{
    jt_status st = JT_OK;
    if (has_heli(v)) {
        const jt_clear_case *cc = jt_envelope_clear_case(jt_run_data_envelope(v->d), v->series);
        const jt_clear_rotor *cr = jt_clear_case_rotor(cc);
        v->main_rotor = cr != NULL ? cr->part : -1; /* a flapped part keeps its place */
        st = jt_run_data_state_helicopter(v->d, v->series, &v->tr, &v->own_heli, err);
        const jt_mesh *h =
            v->own_heli != NULL ? v->own_heli : jt_run_data_helicopter(v->d, v->series);
        st = st == JT_OK
                 ? jt_gltf_decimate(h, v->o.max_triangles_heli, "max_triangles_heli", &v->heli, err)
                 : st;
    }
    if (st == JT_OK && has_store(v)) {
        st = jt_gltf_decimate(jt_run_data_store(v->d, v->series), v->o.max_triangles_store,
                              "max_triangles_store", &v->store, err);
    }
    return st;
}

static double largest_cell(const jt_gltf_shape *s)
{
    double h = 0.0;
    for (int p = 0; p < s->n_parts; p++) {
        h = fmax(h, s->parts[p].cell);
    }
    return h;
}

static void fill_info(const view *v, jt_gltf_info *info)
{
    memset(info, 0, sizeof *info);
    info->samples = v->n;
    info->triangles_heli = v->heli.triangles;
    info->source_triangles_heli = v->heli.source_triangles;
    info->triangles_store = v->store.triangles;
    info->source_triangles_store = v->store.source_triangles;
    info->cell_heli = largest_cell(&v->heli);
    info->cell_store = largest_cell(&v->store);
    info->closest = v->closest;
    info->closest_t = v->closest ? v->closest_t : NAN;
    info->closest_length = v->closest ? jt_vec3_dist(v->closest_a, v->closest_b) : NAN;
    info->contact = v->contact;
    info->contact_t = v->contact ? v->rec.t_contact : NAN;
    info->bytes = v->bytes;
}

static void view_free(view *v)
{
    jt_run_traj_free(&v->tr);
    jt_mesh_destroy(v->own_heli);
    jt_gltf_shape_free(&v->heli);
    jt_gltf_shape_free(&v->store);
    free(v->times);
    free(v->store_t);
    free(v->store_r);
    free(v->heli_t);
    free(v->heli_r);
    free(v->acc);
    free(v->arr);
    jt_gltf_json_free(&v->js);
}

static jt_status compose_and_write(view *v, const char *path, jt_error *err)
{
    jt_status st = alloc_accessors(v, err);
    if (st != JT_OK) {
        return st;
    }
    marker_geometry(v);
    layout l = make_layout(v);
    json_scene(v, &l);
    json_nodes(v, &l);
    json_meshes(v, &l);
    json_materials(v);
    if (has_store(v)) {
        json_animation(v, &l);
    }
    return jt_gltf_write_glb(path, &v->js, v->acc, v->n_acc, &v->bytes, err);
}

jt_status jt_view_gltf(const jt_run_data *d, int series, int state, const char *path,
                       const jt_gltf_opts *opts, jt_gltf_info *info, jt_error *err)
{
    view v = {.d = d, .series = series, .state = state, .main_rotor = -1};
    v.o = opts != NULL ? *opts : jt_gltf_opts_default();
    jt_status st = JT_OK;
    if (d == NULL || series < 0 || series >= jt_envelope_series_count(jt_run_data_envelope(d))) {
        st = jt_fail(err, JT_ERR_USAGE, d != NULL ? jt_run_data_dir(d) : "", 0, "series",
                     "series %d: not one of the run's", series);
    }
    st = st == JT_OK ? check_inputs(&v, path, err) : st;
    st = st == JT_OK ? jt_run_data_sample_state(d, series, state, v.o.sample, &v.rec, err) : st;
    st = st == JT_OK ? jt_run_data_sample_trajectory(d, series, state, v.o.sample, &v.tr, err)
                     : st;
    /* a helicopter file needs the trajectory only for its rotor's flapping */
    st = st == JT_OK && has_store(&v) ? make_tracks(&v, err) : st;
    st = st == JT_OK ? decimate_bodies(&v, err) : st;
    st = st == JT_OK && has_store(&v) ? find_markers(&v, err) : st;
    st = st == JT_OK ? compose_and_write(&v, path, err) : st;
    if (info != NULL) {
        fill_info(&v, info);
    }
    view_free(&v);
    return st;
}
