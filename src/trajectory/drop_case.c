/* Reading a drop case (include/jettison/drop.h): the store, its mount, ejectors and polars,
 * the interaction and the simulation settings from the case file's YAML, checked and located at
 * the file, line and field; and the loaded case's accessors. Every key's unit and default:
 * docs/case.md. The ejectors are optional (none: a gravity release); the inertia may come from
 * the store's clearance mesh (store.inertia: from_mesh). */
#define _POSIX_C_SOURCE 200809L
#include "jettison/drop.h"
#include "jettison/config.h"
#include "jettison/mesh.h"
#include "jettison/panel.h"
#include "jettison/polar.h"
#include "jettison/store.h"
#include "jettison/units.h"

#include "core/util.h"
#include "trajectory/drop_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void jt_drop_case_destroy(jt_drop_case *c)
{
    if (c != NULL) {
        jt_heli_case_free(&c->heli);
        jt_polar_destroy(c->polar);
        jt_polar_destroy(c->dv_polar);
        jt_panel_field_destroy(c->field);
        jt_panel_field_destroy(c->field_far);
        jt_panel_destroy(c->panels);
        free(c);
    }
}

/* ---- reading the case ---- */

static jt_status get_vec(const jt_cfg_node *map, const char *key, bool required,
                         const jt_units *u, const char *unit, jt_vec3 *out, jt_error *err)
{
    double v[3] = {out->x, out->y, out->z};
    jt_status st = jt_cfg_quantity_array(map, key, required, u, unit, unit, v, 3, err);
    *out = (jt_vec3){v[0], v[1], v[2]};
    return st;
}

/* ---- store.inertia: from_mesh ---- */

enum { MAX_STORE_MESHES = 16, MAX_STORE_PATTERNS = 64 };

/* clearance.store's files as the clearance loads them, and the entries that name them. */
typedef struct store_meshes {
    jt_mesh_source src[MAX_STORE_MESHES];
    char path[MAX_STORE_MESHES][512];
    const jt_cfg_node *at[MAX_STORE_MESHES];
    const char *patterns[MAX_STORE_PATTERNS]; /* include / exclude, borrowed from the cfg */
    int n, n_patterns;
} store_meshes;

/* include: / exclude: the parts of the file that make the body. */
static jt_status entry_patterns(const jt_cfg_node *e, const char *key, store_meshes *l,
                                const char *const **out, int *count, jt_error *err)
{
    const jt_cfg_node *v = jt_cfg_get(e, key);
    int n = jt_cfg_size(v);
    if (v == NULL) {
        return JT_OK;
    }
    if (jt_cfg_node_kind(v) != JT_CFG_SEQ || n == 0 || l->n_patterns + n > MAX_STORE_PATTERNS) {
        return jt_cfg_fail(v, err, "expected a list of part-name patterns (at most %d in all)",
                           MAX_STORE_PATTERNS);
    }
    *out = l->patterns + l->n_patterns;
    *count = n;
    for (int i = 0; i < n; i++) {
        const char *p = jt_cfg_node_scalar(jt_cfg_at(v, i));
        if (p == NULL || p[0] == '\0') {
            return jt_cfg_fail(jt_cfg_at(v, i), err, "expected a pattern of part names");
        }
        l->patterns[l->n_patterns++] = p;
    }
    return JT_OK;
}

/* One entry (a file name, or a map of file, name, scale or units, origin, attitude or axes,
 * include, exclude) read as clear_case.c reads it, whose loader checks it in full; at is
 * store.inertia, where a failure here is said. */
static jt_status store_source(const jt_cfg_node *e, const jt_cfg_node *at, const char *base,
                              const jt_units *u, store_meshes *l, jt_error *err)
{
    static const char *const keys[] = {"file",     "name", "scale",   "units",   "origin",
                                       "attitude", "axes", "include", "exclude", NULL};
    if (l->n == MAX_STORE_MESHES) {
        return jt_cfg_fail(at, err, "from_mesh reads at most %d store mesh files",
                           MAX_STORE_MESHES);
    }
    jt_mesh_source *s = &l->src[l->n];
    *s = (jt_mesh_source){.scale = 1.0, .frame_from_file = jt_mat3_identity(),
                          .field = jt_cfg_node_field(e)};
    const char *file = jt_cfg_node_scalar(e);
    l->at[l->n] = e;
    jt_status st = JT_OK;
    if (file == NULL) {
        st = jt_cfg_check_keys(e, keys, err);
        st = st == JT_OK ? jt_cfg_string(e, "file", true, &file, err) : st;
        st = st == JT_OK ? jt_cfg_string(e, "name", false, &s->name, err) : st;
        /* the reflection is warned of where the clearance loads the same entry */
        st = st == JT_OK ? jt_mesh_entry_frame(e, u, NULL, s, err) : st;
        st = st == JT_OK ? entry_patterns(e, "include", l, &s->include, &s->n_include, err) : st;
        st = st == JT_OK ? entry_patterns(e, "exclude", l, &s->exclude, &s->n_exclude, err) : st;
        l->at[l->n] = jt_cfg_get(e, "file");
    }
    st = st == JT_OK ? jt_path_join(base, file, l->path[l->n], sizeof l->path[0], err) : st;
    s->path = l->path[l->n];
    l->n += st == JT_OK;
    return st;
}

/* The inertia of the store's mesh (clearance.store, store axes from the store's reference
 * point) at the uniform density store.mass / its volume, about its volume centroid, as `jettison
 * mesh info --mass` gives it. The store loader reads the clearance's entry itself: the drop
 * case is loaded (and the loaded helicopter trimmed with this inertia) before, and without, the
 * clearance case. */
static jt_status inertia_from_mesh(jt_drop_case *c, const jt_cfg *cfg, const jt_cfg_node *at,
                                   const jt_units *u, jt_error *err)
{
    const jt_cfg_node *store = jt_cfg_get(jt_cfg_get(jt_cfg_root(cfg), "clearance"), "store");
    if (store == NULL) {
        return jt_cfg_fail(at, err, "from_mesh takes the inertia from the store's mesh, "
                           "clearance.store, which the case does not give: add it, or give "
                           "{ixx, iyy, izz[, ixy, ixz, iyz]}");
    }
    if (!(c->mass.mass > 0) || !isfinite(c->mass.mass)) {
        return JT_OK; /* the mass's own check says what is wrong */
    }
    char base[512];
    jt_path_dirname(jt_cfg_path(cfg), base, sizeof base);
    store_meshes *l = calloc(1, sizeof *l);
    if (l == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, c->path, 0, "", "out of memory");
    }
    jt_status st = JT_OK;
    bool list = jt_cfg_node_kind(store) == JT_CFG_SEQ;
    for (int i = 0; st == JT_OK && i < (list ? jt_cfg_size(store) : 1); i++) {
        st = store_source(list ? jt_cfg_at(store, i) : store, at, base, u, l, err);
    }
    jt_mesh *m = NULL;
    jt_mesh_opts o = jt_mesh_opts_default(); /* its warnings are the clearance loader's to give */
    if (st == JT_OK && jt_mesh_load_sources(l->src, l->n, &o, &m, err) != JT_OK) {
        int k = 0;
        while (k + 1 < l->n && strcmp(l->path[k], err->path) != 0) {
            k++;
        }
        st = jt_cfg_nest(l->at[k], err);
    }
    jt_solid_props p;
    if (st == JT_OK && jt_mesh_mass_props(m, c->mass.mass, 0, NULL, &p, err) != JT_OK) {
        st = jt_cfg_nest(at, err); /* an open part: no volume, so no density */
    }
    if (st == JT_OK) {
        c->mass.inertia_body = p.inertia; /* products with their minus sign, as the case's */
        c->inertia_src = (jt_drop_inertia_source){.from_mesh = true, .volume = p.volume,
                                                  .density = p.density, .centroid = p.centroid};
    }
    jt_mesh_destroy(m);
    free(l);
    return st;
}

/* store.inertia: {ixx, iyy, izz[, ixy, ixz, iyz]} (kg m2, about the c.g., store axes), or
 * from_mesh. */
static jt_status read_inertia(jt_drop_case *c, const jt_cfg *cfg, const jt_cfg_node *n,
                              const jt_units *u, jt_error *err)
{
    static const char *const keys[] = {"ixx", "iyy", "izz", "ixy", "ixz", "iyz", NULL};
    double v[6] = {0};
    const char *word = jt_cfg_node_scalar(n);
    if (word != NULL && strcmp(word, "from_mesh") == 0) {
        return inertia_from_mesh(c, cfg, n, u, err);
    }
    if (word != NULL) {
        return jt_cfg_fail(n, err, "expected {ixx, iyy, izz[, ixy, ixz, iyz]} (kg m2, about the "
                           "c.g., store axes) or from_mesh, found '%s'", word);
    }
    jt_status st = n != NULL ? jt_cfg_check_keys(n, keys, err) : JT_OK;
    if (n == NULL) {
        return jt_fail(err, JT_ERR_INPUT, c->path, 0, "store.inertia",
                       "missing key 'inertia' {ixx, iyy, izz[, ixy, ixz, iyz]} (kg m2, about "
                       "the c.g., store axes), or from_mesh");
    }
    for (int i = 0; st == JT_OK && i < 6; i++) {
        st = jt_cfg_quantity(n, keys[i], i < 3, u, "kg m2", "kg m2", &v[i], err);
    }
    /* products of inertia as the integrals; the tensor holds their negatives */
    c->mass.inertia_body = (jt_mat3){{{v[0], -v[3], -v[4]}, {-v[3], v[1], -v[5]},
                                      {-v[4], -v[5], v[2]}}};
    return st;
}

/* The largest angle allowed from the inflow met to the nearest CFD sample (default 30 deg, the
 * polar build's own coverage warning). */
static jt_status read_coverage(const jt_cfg_node *map, const char *key, const jt_units *u,
                               coverage_rule *rule, jt_error *err)
{
    double limit = 30.0 * JT_DEG;
    jt_status st = jt_cfg_quantity(map, key, false, u, "rad", "deg", &limit, err);
    if (st == JT_OK && !(limit > 0 && limit <= 180.0 * JT_DEG)) {
        st = jt_cfg_fail(jt_cfg_get(map, key), err, "expected an angle above 0 and at most 180 "
                                                    "deg");
    }
    rule->limit_deg = limit / JT_DEG;
    return st;
}

static jt_status load_polar(const jt_cfg_node *map, const char *key, const char *base,
                            jt_polar_kind want, jt_polar **out, coverage_rule *where,
                            jt_error *err)
{
    const jt_cfg_node *at = jt_cfg_get(map, key);
    if (at != NULL) {
        snprintf(where->file, sizeof where->file, "%s", jt_cfg_node_file(at));
        where->line = jt_cfg_node_line(at);
    }
    const char *rel = NULL;
    char path[1024];
    jt_status st = jt_cfg_string(map, key, true, &rel, err);
    if (st == JT_OK) {
        st = jt_path_join(base, rel, path, sizeof path, err);
    }
    if (st == JT_OK && jt_polar_load(path, out, err) != JT_OK) {
        return jt_cfg_nest(at, err); /* missing, unreadable, not a polar: where it is named */
    }
    if (st == JT_OK && jt_polar_get_info(*out).kind != want) {
        st = jt_cfg_fail(jt_cfg_get(map, key), err, "'%s' is a polar of kind %s, expected %s",
                         path, jt_kind_name(jt_polar_get_info(*out).kind), jt_kind_name(want));
    }
    return st;
}

/* force: a constant (10 kN), or {stroke: [0 mm, 40 mm, 100 mm], force: [12 kN, 10 kN, 4 kN]}
 * linear in between: strokes from 0, increasing, reaching the ejector's stroke; forces >= 0. */
static jt_status read_force_table(const jt_cfg_node *e, const jt_units *u, jt_ejector *ej,
                                  jt_error *err)
{
    static const char *const keys[] = {"stroke", "force", NULL};
    const jt_cfg_node *t = jt_cfg_get(e, "force");
    const jt_cfg_node *xs = jt_cfg_get(t, "stroke"), *fs = jt_cfg_get(t, "force");
    jt_status st = jt_cfg_check_keys(t, keys, err);
    int n = jt_cfg_size(xs);
    if (st == JT_OK && (xs == NULL || fs == NULL || jt_cfg_node_kind(xs) != JT_CFG_SEQ ||
                        jt_cfg_node_kind(fs) != JT_CFG_SEQ || jt_cfg_size(fs) != n || n < 2 ||
                        n > JT_EJECTOR_TABLE_MAX)) {
        return jt_cfg_fail(t, err, "expected a force-stroke table {stroke: [...], force: [...]}: "
                           "two lists of the same length, 2 to %d entries", JT_EJECTOR_TABLE_MAX);
    }
    st = st == JT_OK ? jt_cfg_quantity_array(t, "stroke", true, u, "m", "m", ej->table_stroke,
                                             n, err)
                     : st;
    st = st == JT_OK ? jt_cfg_quantity_array(t, "force", true, u, "N", "N", ej->table_force, n,
                                             err)
                     : st;
    for (int i = 0; st == JT_OK && i < n; i++) {
        bool up = i == 0 ? ej->table_stroke[0] == 0.0
                         : ej->table_stroke[i] > ej->table_stroke[i - 1];
        if (!up) {
            return jt_cfg_fail(jt_cfg_at(xs, i), err, "%s: the table's strokes must start at 0 "
                               "and increase (monotone in stroke)", i == 0 ? "entry 0" : "this "
                               "entry");
        }
        if (!(ej->table_force[i] >= 0) || !isfinite(ej->table_force[i])) {
            return jt_cfg_fail(jt_cfg_at(fs, i), err, "expected a force >= 0");
        }
    }
    ej->n_table = st == JT_OK ? n : 0;
    ej->force = st == JT_OK ? ej->table_force[0] : 0.0;
    return st;
}

/* One ejector: its foot on the store (store axes, from the c.g.), its rack's axis (helicopter
 * axes), its force and its stroke; the foot's start is its place on the mount. */
static jt_status read_ejector(jt_drop_case *c, const jt_cfg_node *e, const jt_units *u,
                              jt_ejector *ej, jt_error *err)
{
    static const char *const keys[] = {"point", "axis", "force", "stroke", NULL};
    *ej = (jt_ejector){.axis_heli = {0, 0, 1}};
    if (jt_cfg_get(e, "direction") != NULL) {
        return jt_cfg_fail(jt_cfg_get(e, "direction"), err,
                           "an ejector pushes along its rack's axis, fixed in the helicopter: "
                           "give 'axis' in helicopter axes (down is [0, 0, 1]) instead of "
                           "'direction' (docs/flight-mechanics.md)");
    }
    jt_status st = jt_cfg_check_keys(e, keys, err);
    st = st == JT_OK ? get_vec(e, "point", true, u, "m", &ej->foot_store, err) : st;
    st = st == JT_OK ? get_vec(e, "axis", false, u, "1", &ej->axis_heli, err) : st;
    const jt_cfg_node *f = jt_cfg_get(e, "force");
    if (st == JT_OK && f != NULL && jt_cfg_node_kind(f) == JT_CFG_MAP) {
        st = read_force_table(e, u, ej, err);
    } else if (st == JT_OK) {
        st = jt_cfg_quantity(e, "force", true, u, "N", "N", &ej->force, err);
    }
    if (st == JT_OK && jt_cfg_get(e, "stroke") == NULL) {
        return jt_cfg_fail(e, err, "missing 'stroke': the length it pushes over, measured at the "
                           "foot along the rack's axis (e.g. stroke: 0.1 m)");
    }
    st = st == JT_OK ? jt_cfg_quantity(e, "stroke", true, u, "m", "m", &ej->stroke, err) : st;
    double len = jt_vec3_norm(ej->axis_heli);
    if (st == JT_OK && !(len > 0 && isfinite(len))) {
        return jt_cfg_fail(jt_cfg_get(e, "axis"), err, "expected a non-zero axis");
    }
    if (st == JT_OK && (!(ej->force >= 0) || !isfinite(ej->force))) {
        return jt_cfg_fail(f, err, "expected a force >= 0");
    }
    if (st == JT_OK && (!(ej->stroke > 0) || !isfinite(ej->stroke))) {
        return jt_cfg_fail(jt_cfg_get(e, "stroke"), err, "expected a stroke > 0");
    }
    if (st == JT_OK && ej->n_table > 0 && ej->table_stroke[ej->n_table - 1] < ej->stroke) {
        return jt_cfg_fail(jt_cfg_get(f, "stroke"), err, "the table ends at a stroke of %g m, "
                           "short of the ejector's stroke %g m: extend it to the stroke's end",
                           ej->table_stroke[ej->n_table - 1], ej->stroke);
    }
    ej->axis_heli = jt_vec3_scale(ej->axis_heli, 1.0 / len);
    ej->start_heli = jt_vec3_add(c->mount_heli, jt_mat3_apply(c->heli_from_mount, ej->foot_store));
    return st;
}

/* A store polar without a reference area and length gives no force at all: refused, since a
 * store that feels no air would fall as in a vacuum and nothing would say so. */
static jt_status check_reference(const jt_polar *p, const jt_cfg_node *at, jt_error *err)
{
    if (jt_polar_has_reference(p)) {
        return JT_OK;
    }
    jt_polar_info in = jt_polar_get_info(p);
    return jt_cfg_fail(at, err, "the polar has no reference (area %g m2, length %g m): a store "
                       "flying with it would feel no aerodynamic force; build it with "
                       "reference.area and reference.length (polar build --samples: --area "
                       "and --length)", in.area, in.length);
}

static jt_status read_ejectors(jt_drop_case *c, const jt_cfg_node *n, const jt_units *u,
                               jt_error *err)
{
    if (jt_cfg_node_kind(n) != JT_CFG_SEQ || jt_cfg_size(n) > MAX_EJECTORS) {
        return jt_cfg_fail(n, err, "expected a list of up to %d ejectors", MAX_EJECTORS);
    }
    jt_status st = JT_OK;
    for (int i = 0; st == JT_OK && i < jt_cfg_size(n); i++) {
        st = read_ejector(c, jt_cfg_at(n, i), u, &c->ejectors[i], err);
        c->n_ejectors = st == JT_OK ? i + 1 : c->n_ejectors;
    }
    return st;
}

static jt_status read_mount(jt_drop_case *c, const jt_cfg_node *n, const jt_units *u,
                            jt_error *err)
{
    static const char *const keys[] = {"position", "attitude", NULL};
    jt_vec3 att = {0, 0, 0};
    jt_status st = n != NULL ? jt_cfg_check_keys(n, keys, err)
                             : jt_fail(err, JT_ERR_INPUT, c->path, 0, "store.mount",
                                       "missing key 'mount' {position, attitude}");
    st = st == JT_OK ? get_vec(n, "position", true, u, "m", &c->mount_heli, err) : st;
    const jt_cfg_node *at = jt_cfg_get(n, "position");
    snprintf(c->mount_file, sizeof c->mount_file, "%s",
             jt_cfg_node_file(at)[0] != '\0' ? jt_cfg_node_file(at) : c->path);
    c->mount_line = jt_cfg_node_line(at);
    c->mount_column = jt_cfg_node_column(at);
    /* bare numbers in degrees, as every other attitude in a case file (clearance, camera) */
    double a[3] = {0, 0, 0};
    st = st == JT_OK ? jt_cfg_quantity_array(n, "attitude", false, u, "rad", "deg", a, 3, err)
                     : st;
    att = (jt_vec3){a[0], a[1], a[2]};
    /* roll, pitch, yaw of the store's axes from the helicopter's (3-2-1) */
    c->heli_from_mount = jt_quat_to_mat3(jt_quat_from_euler321(att.z, att.y, att.x));
    return st;
}

/* What the helicopter carries of the store: its mass, inertia and mount (its c.g.). */
static jt_status read_store_mass(jt_drop_case *c, const jt_cfg *cfg, const jt_cfg_node *n,
                                 const jt_units *u, jt_error *err)
{
    static const char *const keys[] = {"mass",    "cg_offset", "inertia",
                                       "polar",   "damping",   "mount",
                                       "release", "polar_coverage_warning", "strips",
                                       "polar_scale", NULL};
    if (n == NULL) {
        return jt_fail(err, JT_ERR_INPUT, c->path, 0, "store", "missing section 'store:'");
    }
    jt_status st = jt_cfg_check_keys(n, keys, err);
    st = st == JT_OK ? jt_cfg_quantity(n, "mass", true, u, "kg", "kg", &c->mass.mass, err) : st;
    st = st == JT_OK ? read_inertia(c, cfg, jt_cfg_get(n, "inertia"), u, err) : st;
    if (st == JT_OK && (st = jt_mass_props_check(&c->mass, err)) != JT_OK && err != NULL) {
        /* the check names the entry ("mass", "inertia", "inertia.ixy"): place it in the file */
        const jt_cfg_node *at = jt_cfg_get(n, strncmp(err->field, "inertia", 7) == 0 ? "inertia"
                                                                                      : "mass");
        char field[sizeof err->field];
        snprintf(field, sizeof field, "%s", err->field);
        snprintf(err->field, sizeof err->field, "store.%.100s", field);
        (void)jt_error_locate(err, jt_cfg_node_file(at != NULL ? at : n),
                              jt_cfg_node_line(at != NULL ? at : n), "");
    }
    if (st != JT_OK) {
        return jt_error_locate(err, jt_cfg_node_file(n), jt_cfg_node_line(n), "store");
    }
    return read_mount(c, jt_cfg_get(n, "mount"), u, err);
}

/* strips: {x: [...], radius: [...], enabled: true}: the body's radius profile along the store's
 * x axis (from the polar's reference point, tail first), on unless enabled is false. */
static jt_status read_strips(jt_drop_case *c, const jt_cfg_node *n, const jt_units *u,
                             jt_error *err)
{
    static const char *const keys[] = {"x", "radius", "enabled", NULL};
    jt_store_strips *s = &c->strips;
    bool on = true;
    const jt_cfg_node *xs = jt_cfg_get(n, "x"), *rs = jt_cfg_get(n, "radius");
    jt_status st = jt_cfg_check_keys(n, keys, err);
    st = st == JT_OK ? jt_cfg_bool(n, "enabled", false, &on, err) : st;
    int k = jt_cfg_size(xs);
    if (st == JT_OK && (xs == NULL || rs == NULL || jt_cfg_node_kind(xs) != JT_CFG_SEQ ||
                        jt_cfg_node_kind(rs) != JT_CFG_SEQ || jt_cfg_size(rs) != k || k < 2 ||
                        k > JT_STRIP_PROFILE_MAX)) {
        return jt_cfg_fail(n, err, "expected the body's profile {x: [...], radius: [...]}: two "
                           "lists of the same length, 2 to %d entries, x along the store's axis "
                           "from the polar's reference point (forward +), tail first",
                           JT_STRIP_PROFILE_MAX);
    }
    st = st == JT_OK ? jt_cfg_quantity_array(n, "x", true, u, "m", "m", s->x, k, err) : st;
    st = st == JT_OK ? jt_cfg_quantity_array(n, "radius", true, u, "m", "m", s->radius, k, err)
                     : st;
    for (int i = 0; st == JT_OK && i < k; i++) {
        if (i > 0 && !(s->x[i] > s->x[i - 1])) {
            return jt_cfg_fail(jt_cfg_at(xs, i), err, "the profile's x must increase (tail "
                               "first, forward +)");
        }
        if (!(s->radius[i] >= 0) || !isfinite(s->radius[i])) {
            return jt_cfg_fail(jt_cfg_at(rs, i), err, "expected a radius >= 0");
        }
    }
    s->n = st == JT_OK && on ? k : 0;
    return st;
}

/* polar_scale: {CX: 1, ..., Cn: 1}: factors on the polar's coefficients (what an uncertainty
 * on the CFD perturbs, docs/flight-mechanics.md "Loads on the store"); each >= 0, 1 by default.
 * Only a scale other than 1 is applied, so a case without one (or with all 1) is unchanged. */
static jt_status read_polar_scale(jt_drop_case *c, const jt_cfg_node *n, jt_error *err)
{
    static const char *const keys[] = {"CX", "CY", "CZ", "Cl", "Cm", "Cn", NULL};
    jt_status st = jt_cfg_check_keys(n, keys, err);
    for (int i = 0; i < JT_NCOEF; i++) {
        c->aero.scale[i] = 1.0;
        st = st == JT_OK ? jt_cfg_double(n, keys[i], false, &c->aero.scale[i], err) : st;
        if (st == JT_OK && (!(c->aero.scale[i] >= 0) || !isfinite(c->aero.scale[i]))) {
            return jt_cfg_fail(jt_cfg_get(n, keys[i]), err, "expected a factor >= 0 on %s",
                               keys[i]);
        }
        c->aero.scaled = c->aero.scaled || (st == JT_OK && c->aero.scale[i] != 1.0);
    }
    return st;
}

/* The store's aerodynamics and release; read_store_mass has read the rest. */
static jt_status read_store(jt_drop_case *c, const jt_cfg_node *n, const char *base,
                            const jt_units *u, jt_error *err)
{
    static const char *const damp_keys[] = {"clp", "cmq", "cnr", "min_airspeed", NULL};
    static const char *const rel_keys[] = {"delay", "lug_travel", "ejectors", NULL};
    jt_status st = JT_OK;
    c->polar_cov.field = "store.polar";
    st = load_polar(n, "polar", base, JT_KIND_AERO, &c->polar, &c->polar_cov, err);
    st = st == JT_OK ? check_reference(c->polar, jt_cfg_get(n, "polar"), err) : st;
    st = st == JT_OK ? read_coverage(n, "polar_coverage_warning", u, &c->polar_cov, err) : st;
    jt_vec3 offset = {0, 0, 0};
    st = st == JT_OK ? get_vec(n, "cg_offset", false, u, "m", &offset, err) : st;
    const jt_cfg_node *d = jt_cfg_get(n, "damping");
    c->aero.v_floor = 1.0;
    c->lug_travel = 0.025;
    if (st == JT_OK && d != NULL) {
        st = jt_cfg_check_keys(d, damp_keys, err);
        st = st == JT_OK ? jt_cfg_double(d, "clp", false, &c->aero.clp, err) : st;
        st = st == JT_OK ? jt_cfg_double(d, "cmq", false, &c->aero.cmq, err) : st;
        st = st == JT_OK ? jt_cfg_double(d, "cnr", false, &c->aero.cnr, err) : st;
        st = st == JT_OK ? jt_cfg_quantity(d, "min_airspeed", false, u, "m/s", "m/s",
                                           &c->aero.v_floor, err)
                         : st;
    }
    /* a damping derivative the case gives replaces the strips' own (docs/flight-mechanics.md) */
    c->strips.pitch_rate = jt_cfg_get(d, "cmq") == NULL;
    c->strips.yaw_rate = jt_cfg_get(d, "cnr") == NULL;
    if (st == JT_OK && jt_cfg_get(n, "strips") != NULL) {
        st = read_strips(c, jt_cfg_get(n, "strips"), u, err);
    }
    if (st == JT_OK && jt_cfg_get(n, "polar_scale") != NULL) {
        st = read_polar_scale(c, jt_cfg_get(n, "polar_scale"), err);
    }
    const jt_cfg_node *r = jt_cfg_get(n, "release");
    if (st == JT_OK && r != NULL) {
        st = jt_cfg_check_keys(r, rel_keys, err);
        st = st == JT_OK ? jt_cfg_quantity(r, "delay", false, u, "s", "s", &c->delay, err) : st;
        st = st == JT_OK ? jt_cfg_quantity(r, "lug_travel", false, u, "m", "m", &c->lug_travel,
                                           err)
                         : st;
        if (st == JT_OK && (!(c->delay >= 0) || !isfinite(c->delay))) {
            st = jt_cfg_fail(jt_cfg_get(r, "delay"), err, "expected a delay >= 0 s (a hook that "
                             "does not open: a delay longer than the simulation)");
        }
        if (st == JT_OK && (!(c->lug_travel > 0) || !isfinite(c->lug_travel))) {
            st = jt_cfg_fail(jt_cfg_get(r, "lug_travel"), err, "expected a lug travel > 0 m: "
                             "how far the store moves from its carriage pose before its lugs "
                             "are free of the hooks");
        }
        if (st == JT_OK && jt_cfg_get(r, "ejectors") != NULL) {
            st = read_ejectors(c, jt_cfg_get(r, "ejectors"), u, err);
        }
    }
    if (st == JT_OK) {
        jt_polar_info in = jt_polar_get_info(c->polar);
        c->aero.polar = c->polar;
        c->aero.area = in.area;
        c->aero.length = in.length;
        c->aero.ref_offset_store = offset; /* cg_offset: the polar's reference point - c.g. */
        c->strips.origin_store = offset; /* the profile is the body's: from the same point */
    }
    return st;
}

/* The disc the downwash leaves: interaction.rotor, else the data set's main rotor. */
static jt_status read_rotor(jt_drop_case *c, const jt_cfg_node *n, const jt_units *u,
                            jt_error *err)
{
    static const char *const keys[] = {"hub", "radius", "shaft_tilt", NULL};
    if (n == NULL) {
        c->has_rotor = !c->heli.is_table;
        if (c->has_rotor) {
            c->rotor_hub_heli = c->heli.heli.main.hub_heli;
            c->rotor_radius = c->heli.heli.main.radius;
            c->rotor_tilt = c->heli.heli.main.shaft_tilt;
        }
        return JT_OK;
    }
    jt_status st = jt_cfg_check_keys(n, keys, err);
    st = st == JT_OK ? get_vec(n, "hub", true, u, "m", &c->rotor_hub_heli, err) : st;
    st = st == JT_OK ? jt_cfg_quantity(n, "radius", true, u, "m", "m", &c->rotor_radius, err)
                     : st;
    st = st == JT_OK ? jt_cfg_quantity(n, "shaft_tilt", false, u, "rad", "deg", &c->rotor_tilt,
                                       err)
                     : st;
    if (st == JT_OK && !(c->rotor_radius > 0)) {
        st = jt_cfg_fail(jt_cfg_get(n, "radius"), err, "expected a rotor radius > 0");
    }
    c->has_rotor = st == JT_OK;
    return st;
}

/* ---- the fuselage's field by the panel method (difference_vector.field: panel) ---- */

/* parts: [names] of the mesh's parts to panel, into idx (at most max); absent: every part. */
static jt_status read_parts(const jt_cfg_node *dv, const jt_mesh *m, int *idx, int max, int *n,
                            jt_error *err)
{
    const jt_cfg_node *list = jt_cfg_get(dv, "parts");
    *n = 0;
    if (list == NULL) {
        return JT_OK;
    }
    if (jt_cfg_node_kind(list) != JT_CFG_SEQ || jt_cfg_size(list) < 1 ||
        jt_cfg_size(list) > max) {
        return jt_cfg_fail(list, err, "expected a list of 1 to %d part names of the mesh", max);
    }
    for (int i = 0; i < jt_cfg_size(list); i++) {
        const char *name = jt_cfg_node_scalar(jt_cfg_at(list, i));
        int k = -1;
        for (int j = 0; name != NULL && j < jt_mesh_part_count(m) && k < 0; j++) {
            k = strcmp(jt_mesh_get_part(m, j)->name, name) == 0 ? j : -1;
        }
        if (k < 0) {
            return jt_cfg_fail(jt_cfg_at(list, i), err, "no part '%s' in the mesh (its first "
                               "part is '%s')", name != NULL ? name : "",
                               jt_mesh_get_part(m, 0)->name);
        }
        idx[(*n)++] = k;
    }
    return JT_OK;
}

/* The lattice's box (heli axes): lattice.min/max, default the mount from 2.5 m ahead to 2.5 m
 * aft, 1.5 m to either side, 1 m above to 3.5 m below (where a store separating from it and its
 * strip stations fly; beyond, the field is summed directly), and its spacing (default 0.15 m:
 * interpolated from 0.26 m off the surface, a pylon's distance). */
static jt_status read_lattice(const jt_drop_case *c, const jt_cfg_node *dv, const jt_units *u,
                              jt_panel_field_opts *o, jt_error *err)
{
    static const char *const keys[] = {"min", "max", "spacing", NULL};
    const jt_cfg_node *l = jt_cfg_get(dv, "lattice");
    *o = jt_panel_field_opts_default();
    o->lo = jt_vec3_add(c->mount_heli, (jt_vec3){-2.5, -1.5, -1});
    o->hi = jt_vec3_add(c->mount_heli, (jt_vec3){2.5, 1.5, 3.5});
    jt_status st = l != NULL ? jt_cfg_check_keys(l, keys, err) : JT_OK;
    st = st == JT_OK && l != NULL ? get_vec(l, "min", false, u, "m", &o->lo, err) : st;
    st = st == JT_OK && l != NULL ? get_vec(l, "max", false, u, "m", &o->hi, err) : st;
    st = st == JT_OK && l != NULL
             ? jt_cfg_quantity(l, "spacing", false, u, "m", "m", &o->spacing, err)
             : st;
    bool ordered = o->lo.x < o->hi.x && o->lo.y < o->hi.y && o->lo.z < o->hi.z;
    if (st == JT_OK && !ordered) {
        return jt_cfg_fail(l, err, "expected min < max along each axis (heli axes, m)");
    }
    if (st == JT_OK && !(o->spacing > 0)) {
        return jt_cfg_fail(jt_cfg_get(l, "spacing"), err, "expected a lattice spacing > 0");
    }
    return st;
}

/* The coarse lattice around the whole panelled body: its box grown by FAR_MARGIN, every
 * FAR_SPACING (where a store beside the fuselage flies along it, beyond the fine lattice). */
#define FAR_MARGIN 2.0  /* m */
#define FAR_SPACING 0.4 /* m */
static jt_panel_field_opts far_lattice(const jt_mesh *m, const int *parts, int n_parts)
{
    jt_panel_field_opts o = jt_panel_field_opts_default();
    o.spacing = FAR_SPACING;
    o.near_cells = 1.5;
    o.lo = (jt_vec3){INFINITY, INFINITY, INFINITY};
    o.hi = (jt_vec3){-INFINITY, -INFINITY, -INFINITY};
    for (int i = 0; i < (n_parts > 0 ? n_parts : jt_mesh_part_count(m)); i++) {
        const jt_mesh_part *p = jt_mesh_get_part(m, n_parts > 0 ? parts[i] : i);
        o.lo = (jt_vec3){fmin(o.lo.x, p->bbox_min.x), fmin(o.lo.y, p->bbox_min.y),
                         fmin(o.lo.z, p->bbox_min.z)};
        o.hi = (jt_vec3){fmax(o.hi.x, p->bbox_max.x), fmax(o.hi.y, p->bbox_max.y),
                         fmax(o.hi.z, p->bbox_max.z)};
    }
    o.lo = jt_vec3_sub(o.lo, (jt_vec3){FAR_MARGIN, FAR_MARGIN, FAR_MARGIN});
    o.hi = jt_vec3_add(o.hi, (jt_vec3){FAR_MARGIN, FAR_MARGIN, FAR_MARGIN});
    return o;
}

/* The panels of the mesh's parts and their lattices; any failure at the mesh's line. */
static jt_status build_field(jt_drop_case *c, const jt_cfg_node *dv, const jt_mesh *m,
                             const char *path, const jt_units *u, jt_error *err)
{
    int parts[64], n_parts = 0;
    jt_panel_field_opts fo;
    jt_status st = read_parts(dv, m, parts, 64, &n_parts, err);
    st = st == JT_OK ? read_lattice(c, dv, u, &fo, err) : st;
    if (st != JT_OK) {
        return st;
    }
    jt_panel_opts po = jt_panel_opts_default();
    po.far_ratio = 5; /* half the cost of 10, the same error against Lamb's spheroid
                         (test_panel_field) */
    po.parts = n_parts > 0 ? parts : NULL;
    po.n_parts = n_parts;
    jt_error inner;
    if (jt_panel_build(m, &po, &c->panels, &inner) != JT_OK) {
        return jt_cfg_fail(jt_cfg_get(dv, "mesh"), err, "'%s': %s", path, inner.message);
    }
    if (jt_panel_field_build(c->panels, &fo, &c->field, &inner) != JT_OK) {
        const jt_cfg_node *l = jt_cfg_get(dv, "lattice");
        return jt_cfg_fail(l != NULL ? l : dv, err, "the lattice: %s", inner.message);
    }
    jt_panel_field_opts far = far_lattice(m, parts, n_parts);
    if (jt_panel_field_build(c->panels, &far, &c->field_far, &inner) != JT_OK) {
        return jt_cfg_fail(jt_cfg_get(dv, "mesh"), err, "the body's lattice: %s", inner.message);
    }
    jt_mat3 w;
    if (!jt_panel_field_at(c->field, c->mount_heli, &w)) {
        return jt_cfg_fail(jt_cfg_get(dv, "mesh"), err, "the store's c.g. on the mount (%g, %g, "
                           "%g) m is inside the panelled body of '%s': expected the fuselage's "
                           "surface in helicopter axes (m), the mount outside it",
                           c->mount_heli.x, c->mount_heli.y, c->mount_heli.z, path);
    }
    return JT_OK;
}

/* field: panel: the keys the polar's gust takes make no sense here (nor the reverse). */
static jt_status check_field_keys(const jt_cfg_node *dv, bool panel, jt_error *err)
{
    static const char *const polar_only[] = {"polar", "fade", "distance", "coverage_warning",
                                             NULL};
    static const char *const panel_only[] = {"mesh", "parts", "lattice", NULL};
    const char *const *wrong = panel ? polar_only : panel_only;
    for (int i = 0; wrong[i] != NULL; i++) {
        if (jt_cfg_get(dv, wrong[i]) != NULL) {
            return jt_cfg_fail(jt_cfg_get(dv, wrong[i]), err,
                               "'%s' belongs to field: %s; with field: %s give %s", wrong[i],
                               panel ? "polar" : "panel", panel ? "panel" : "polar",
                               panel ? "mesh, parts, lattice" : "polar, fade, distance, "
                                                                "coverage_warning");
        }
    }
    return JT_OK;
}

static jt_status read_panel_field(jt_drop_case *c, const jt_cfg_node *dv, const char *base,
                                  const jt_units *u, jt_error *err)
{
    const char *rel = NULL;
    char path[1024];
    jt_status st = jt_cfg_string(dv, "mesh", false, &rel, err);
    if (st == JT_OK && rel == NULL) {
        return jt_cfg_fail(dv, err, "field: panel needs 'mesh': the fuselage's closed surface "
                           "(helicopter axes, m), coarse (a few thousand triangles)");
    }
    st = st == JT_OK ? jt_path_join(base, rel, path, sizeof path, err) : st;
    jt_mesh *m = NULL;
    if (st == JT_OK && jt_mesh_load(path, NULL, &m, err) != JT_OK) {
        st = jt_cfg_nest(jt_cfg_get(dv, "mesh"), err); /* the file's own status: 3 missing */
    }
    st = st == JT_OK ? build_field(c, dv, m, path, u, err) : st;
    jt_mesh_destroy(m);
    return st;
}

/* An optional factor >= 0 (default 1): what an uncertainty perturbs (docs/uncertainty.md). */
static jt_status read_factor(const jt_cfg_node *n, const char *key, double *out, jt_error *err)
{
    jt_status st = jt_cfg_double(n, key, false, out, err);
    if (st == JT_OK && (!(*out >= 0) || !isfinite(*out))) {
        st = jt_cfg_fail(jt_cfg_get(n, key), err, "expected a factor >= 0");
    }
    return st;
}

static jt_status read_interaction(jt_drop_case *c, const jt_cfg_node *n, const char *base,
                                  const jt_units *u, jt_error *err)
{
    static const char *const keys[] = {"downwash", "rotor", "difference_vector",
                                       "downwash_scale", NULL};
    static const char *const dv_keys[] = {"field", "polar",   "fade",    "distance",
                                          "coverage_warning", "mesh", "parts", "lattice",
                                          "scale", NULL};
    static const char *const fades[] = {"linear", "cosine", "exponential", NULL};
    c->downwash = true;
    c->fade = JT_FADE_COSINE;
    c->fade_length = 2.0;
    c->downwash_scale = c->dv_scale = 1.0;
    jt_status st = n != NULL ? jt_cfg_check_keys(n, keys, err) : JT_OK;
    st = st == JT_OK && n != NULL ? jt_cfg_bool(n, "downwash", false, &c->downwash, err) : st;
    st = st == JT_OK && n != NULL ? read_factor(n, "downwash_scale", &c->downwash_scale, err) : st;
    st = st == JT_OK ? read_rotor(c, n != NULL ? jt_cfg_get(n, "rotor") : NULL, u, err) : st;
    if (st == JT_OK && c->downwash && !c->has_rotor) {
        return jt_fail(err, JT_ERR_INPUT, n != NULL ? jt_cfg_node_file(n) : c->path,
                       n != NULL ? jt_cfg_node_line(n) : 0, "interaction.rotor",
                       "a trim table has no rotor geometry for the downwash: give "
                       "interaction.rotor {hub, radius, shaft_tilt} or downwash: false");
    }
    if (n == NULL) {
        return st;
    }
    const jt_cfg_node *dv = jt_cfg_get(n, "difference_vector");
    if (st != JT_OK || dv == NULL) {
        return st;
    }
    static const char *const fields[] = {"polar", "panel", NULL};
    int field = 0, fade = (int)c->fade;
    st = jt_cfg_check_keys(dv, dv_keys, err);
    st = st == JT_OK ? read_factor(dv, "scale", &c->dv_scale, err) : st;
    st = st == JT_OK ? jt_cfg_enum(dv, "field", false, fields, &field, err) : st;
    st = st == JT_OK ? check_field_keys(dv, field == 1, err) : st;
    if (st != JT_OK || field == 1) {
        return st == JT_OK ? read_panel_field(c, dv, base, u, err) : st;
    }
    c->dv_cov.field = "interaction.difference_vector.polar";
    st = st == JT_OK ? load_polar(dv, "polar", base, JT_KIND_FLOW, &c->dv_polar, &c->dv_cov, err)
                     : st;
    st = st == JT_OK ? read_coverage(dv, "coverage_warning", u, &c->dv_cov, err) : st;
    st = st == JT_OK ? jt_cfg_enum(dv, "fade", false, fades, &fade, err) : st;
    st = st == JT_OK ? jt_cfg_quantity(dv, "distance", false, u, "m", "m", &c->fade_length, err)
                     : st;
    c->fade = (jt_fade_law)fade;
    if (st == JT_OK && !(c->fade_length > 0)) {
        st = jt_cfg_fail(jt_cfg_get(dv, "distance"), err, "expected a fade distance > 0");
    }
    return st;
}

static jt_status read_simulation(jt_drop_case *c, const jt_cfg_node *n, const jt_units *u,
                                 jt_error *err)
{
    static const char *const keys[] = {"duration", "rate", "integrator", "rtol", "atol",
                                       "step", "gravity", "helicopter", NULL};
    static const char *const motions[] = {"steady", "6dof", NULL};
    static const char *const methods[] = {"dopri5", "rk4", NULL};
    static const char *const gravities[] = {"constant", "inverse-square", NULL};
    c->opts = jt_traj_opts_default();
    c->opts.rtol = c->opts.atol = 1e-8;
    /* the longest flight: long enough for the store to leave a Puma-size helicopter's danger
       volume (a run ends each flight there, docs/clearance.md, "The check horizon") */
    c->opts.duration = JT_DROP_DEFAULT_DURATION;
    c->gravity = jt_gravity_default();
    if (n == NULL) {
        return JT_OK;
    }
    double rate = 1.0 / c->opts.sample_dt;
    int method = (int)c->opts.method, gravity = 0;
    jt_status st = jt_cfg_check_keys(n, keys, err);
    st = st == JT_OK ? jt_cfg_enum(n, "gravity", false, gravities, &gravity, err) : st;
    int motion = 0;
    st = st == JT_OK ? jt_cfg_enum(n, "helicopter", false, motions, &motion, err) : st;
    c->heli_6dof = motion == 1;
    if (st == JT_OK && c->heli_6dof && c->heli.is_table) {
        st = jt_cfg_fail(jt_cfg_get(n, "helicopter"), err,
                         "a trim table has no model to fly the helicopter in 6DoF: use steady");
    }
    c->gravity.kind = gravity == 0 ? JT_GRAVITY_CONSTANT : JT_GRAVITY_INVERSE_SQUARE;
    st = st == JT_OK ? jt_cfg_quantity(n, "duration", false, u, "s", "s", &c->opts.duration, err)
                     : st;
    st = st == JT_OK ? jt_cfg_quantity(n, "rate", false, u, "Hz", "Hz", &rate, err) : st;
    st = st == JT_OK ? jt_cfg_enum(n, "integrator", false, methods, &method, err) : st;
    st = st == JT_OK ? jt_cfg_double(n, "rtol", false, &c->opts.rtol, err) : st;
    st = st == JT_OK ? jt_cfg_double(n, "atol", false, &c->opts.atol, err) : st;
    st = st == JT_OK ? jt_cfg_quantity(n, "step", false, u, "s", "s", &c->opts.rk4_step, err)
                     : st;
    if (st == JT_OK && !(rate > 0 && c->opts.duration > 0)) {
        st = jt_cfg_fail(n, err, "expected duration > 0 and rate > 0");
    }
    c->opts.sample_dt = 1.0 / rate;
    c->opts.method = (jt_integrator)method;
    return st;
}

/* The helicopter carries the case's store until the release: the trim balances its weight at
 * the mount, and the 6DoF helicopter loses it (docs/helicopter.md, "The loaded helicopter"). */
static jt_status carry_store(jt_drop_case *c, const jt_cfg_node *store, jt_error *err)
{
    c->released_store = -1;
    if (c->heli.is_table) {
        return JT_OK;
    }
    jt_mat3 m = c->heli_from_mount;
    jt_heli_store s = {.mass = c->mass.mass, .cg_heli = c->mount_heli,
                       .inertia_heli = jt_mat3_mul(jt_mat3_mul(m, c->mass.inertia_body),
                                                   jt_mat3_transpose(m))};
    c->released_store = c->heli.heli.n_stores;
    jt_status st = jt_heli_add_store(&c->heli.heli, &s, err);
    if (st != JT_OK && err != NULL) {
        const jt_cfg_node *at = jt_cfg_get(store, "mass");
        snprintf(err->field, sizeof err->field, "store");
        (void)jt_error_locate(err, jt_cfg_node_file(at), jt_cfg_node_line(at), "");
        return st;
    }
    /* a loaded helicopter outside its data set's limits: placed at the store that loads it,
       the data set named in the message */
    jt_error why = {0};
    st = jt_heli_check_limits(&c->heli.heli, &why);
    if (st != JT_OK) {
        return jt_fail_col(err, st, c->mount_file, c->mount_line, c->mount_column,
                           "store.mount.position", "%.300s (%.180s)", why.message,
                           c->heli.source);
    }
    return st;
}

/* The store must hang clear of the main rotor's disc (a mount within a disc's thickness of it
 * is a data error, typically a sign slip in z). */
static jt_status check_mount(const jt_drop_case *c, jt_error *err)
{
    if (!c->has_rotor) {
        return JT_OK;
    }
    jt_vec3 n = {sin(c->rotor_tilt), 0, -cos(c->rotor_tilt)};
    jt_vec3 rel = jt_vec3_sub(c->mount_heli, c->rotor_hub_heli);
    double depth = -jt_vec3_dot(rel, n);
    double radial = jt_vec3_norm(jt_vec3_add(rel, jt_vec3_scale(n, depth)));
    if (depth < 0.3 && radial < c->rotor_radius) {
        return jt_fail(err, JT_ERR_INPUT, c->path, 0, "store.mount.position",
                       "the mount (%g, %g, %g) m is %s the main rotor's disc (%.2f m below its "
                       "plane, %.2f m from its axis): expected a point below the fuselage's "
                       "roof; z is down (docs/frames.md)",
                       c->mount_heli.x, c->mount_heli.y, c->mount_heli.z,
                       depth < 0 ? "above" : "in", depth, radial);
    }
    return JT_OK;
}

jt_status jt_drop_case_load_cfg(const jt_cfg *cfg, const jt_units *u, jt_drop_case **out,
                                jt_error *err)
{
    *out = NULL;
    const char *path = jt_cfg_path(cfg);
    jt_drop_case *c = calloc(1, sizeof *c);
    if (c == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, path, 0, "", "out of memory");
    }
    snprintf(c->path, sizeof c->path, "%s", path);
    char base[512];
    jt_path_dirname(path, base, sizeof base);
    const jt_cfg_node *root = jt_cfg_root(cfg);
    /* every stage's sections: a misspelt one (simulaton:) would silently mean the defaults */
    static const char *const sections[] = {"helicopter", "store",    "interaction", "simulation",
                                           "clearance",  "envelope", "cfd",         "polar",
                                           "polars",     "uncertainty", NULL};
    jt_status st = jt_cfg_check_keys(root, sections, err);
    st = st == JT_OK ? jt_heli_case_load_cfg(cfg, u, &c->heli, err) : st;
    st = st == JT_OK ? read_store_mass(c, cfg, jt_cfg_get(root, "store"), u, err) : st;
    st = st == JT_OK ? carry_store(c, jt_cfg_get(root, "store"), err) : st;
    st = st == JT_OK ? read_store(c, jt_cfg_get(root, "store"), base, u, err) : st;
    st = st == JT_OK ? read_interaction(c, jt_cfg_get(root, "interaction"), base, u, err) : st;
    st = st == JT_OK ? read_simulation(c, jt_cfg_get(root, "simulation"), u, err) : st;
    st = st == JT_OK ? check_mount(c, err) : st;
    if (st != JT_OK) {
        jt_drop_case_destroy(c);
        return st;
    }
    *out = c;
    return JT_OK;
}

jt_status jt_drop_case_load_helicopter(const jt_cfg *cfg, const jt_units *u, jt_heli_case *out,
                                       jt_error *err)
{
    memset(out, 0, sizeof *out);
    jt_drop_case *c = calloc(1, sizeof *c);
    if (c == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, jt_cfg_path(cfg), 0, "", "out of memory");
    }
    snprintf(c->path, sizeof c->path, "%s", jt_cfg_path(cfg));
    const jt_cfg_node *store = jt_cfg_get(jt_cfg_root(cfg), "store");
    jt_status st = jt_heli_case_load_cfg(cfg, u, &c->heli, err);
    st = st == JT_OK ? read_store_mass(c, cfg, store, u, err) : st;
    st = st == JT_OK ? carry_store(c, store, err) : st;
    if (st == JT_OK) {
        *out = c->heli; /* the table, if any, moves to *out */
        c->heli = (jt_heli_case){0};
    }
    jt_drop_case_destroy(c);
    return st;
}

jt_status jt_drop_case_load(const char *path, const jt_units *u, jt_drop_case **out,
                            jt_error *err)
{
    *out = NULL;
    jt_cfg *cfg = NULL;
    jt_status st = jt_cfg_load(path, &cfg, err);
    st = st == JT_OK ? jt_drop_case_load_cfg(cfg, u, out, err) : st;
    jt_cfg_destroy(cfg);
    return st;
}

jt_mass_props jt_drop_store_mass(const jt_drop_case *c)
{
    return c->mass;
}

jt_drop_inertia_source jt_drop_store_inertia_source(const jt_drop_case *c)
{
    return c->inertia_src;
}

const jt_heli_case *jt_drop_helicopter(const jt_drop_case *c)
{
    return &c->heli;
}

void jt_drop_store_mount(const jt_drop_case *c, jt_vec3 *cg_heli, jt_mat3 *heli_from_store)
{
    *cg_heli = c->mount_heli;
    *heli_from_store = c->heli_from_mount;
}

void jt_drop_store_mount_where(const jt_drop_case *c, const char **file, int *line, int *column)
{
    *file = c->mount_file;
    *line = c->mount_line;
    *column = c->mount_column;
}

const jt_ejector *jt_drop_release(const jt_drop_case *c, double *delay, double *lug_travel,
                                  int *n)
{
    *delay = c->delay;
    *lug_travel = c->lug_travel;
    *n = c->n_ejectors;
    return c->ejectors;
}
