/* The `clearance:` section of a case file: the helicopter's and the store's meshes, the margin,
 * the mount's exemption, the exempt parts and the tolerances (docs/clearance.md, "Case file").
 * Relative paths resolve against the folder of the case file (jt_cfg_path: for values an
 * override merged into it too), or of the other helicopter's case file that names them. */
#include "jettison/clearance.h"

#include "core/util.h"
#include "jettison/config.h"
#include "jettison/units.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_SOURCES 64
#define MAX_PATTERNS 512 /* over all the sources of one list */

struct jt_clear_case {
    char path[512];
    jt_mesh *helicopter, *store;
    jt_clear_traj_opts opts;
    bool *skip; /* per helicopter part */
    double *margins; /* per helicopter part: clearance.margins, or -1 for the default */
    double mount_gap; /* m: the carriage pose within this of the mount part */
    bool history;
    jt_clear_rotor rotor; /* clearance.main_rotor */
    bool override; /* the helicopter's meshes are not the case's own */
    jt_sink sink;  /* warnings while loading */
};

/* The path strings and patterns live in the jt_cfg; names are copied. */
typedef struct source_list {
    jt_mesh_source src[MAX_SOURCES];
    const jt_cfg_node *entry[MAX_SOURCES]; /* where each was read: its errors are placed there */
    char paths[MAX_SOURCES][512];
    const char *patterns[MAX_PATTERNS];
    int n, n_patterns;
} source_list;

/* include: / exclude: [glob, ...]: a list of non-empty patterns, borrowed from the cfg. */
static jt_status read_patterns(const jt_cfg_node *n, const char *key, source_list *l,
                               const char *const **out, int *count, jt_error *err)
{
    const jt_cfg_node *v = jt_cfg_get(n, key);
    if (v == NULL) {
        return JT_OK;
    }
    if (jt_cfg_node_kind(v) != JT_CFG_SEQ || jt_cfg_size(v) == 0) {
        return jt_cfg_fail(v, err, "expected a list of part-name patterns, e.g. [\"fuselage*\", "
                           "\"*_door\"] (quoted: YAML reads a leading * as an alias)%s",
                           jt_cfg_node_kind(v) == JT_CFG_SEQ ? "; leave the key out for every "
                                                               "part" : "");
    }
    if (l->n_patterns + jt_cfg_size(v) > MAX_PATTERNS) {
        return jt_cfg_fail(v, err, "more than %d patterns in all", MAX_PATTERNS);
    }
    *out = l->patterns + l->n_patterns;
    *count = jt_cfg_size(v);
    for (int i = 0; i < *count; i++) {
        const char *p = jt_cfg_node_scalar(jt_cfg_at(v, i));
        if (p == NULL || p[0] == '\0') {
            return jt_cfg_fail(jt_cfg_at(v, i), err, "expected a pattern (fnmatch: *, ?, [...]) "
                               "of part names");
        }
        l->patterns[l->n_patterns++] = p;
    }
    return JT_OK;
}

static jt_status read_source(const jt_cfg_node *n, const char *dir, const jt_units *u,
                             const jt_sink *sink, source_list *l, jt_error *err)
{
    static const char *const keys[] = {"file",     "name", "scale",   "units",   "origin",
                                       "attitude", "axes", "include", "exclude", NULL};
    if (l->n == MAX_SOURCES) {
        return jt_cfg_fail(n, err, "more than %d mesh files", MAX_SOURCES);
    }
    jt_mesh_source *s = &l->src[l->n];
    const char *file = NULL;
    *s = (jt_mesh_source){.scale = 1.0, .frame_from_file = jt_mat3_identity(),
                          .field = jt_cfg_node_field(n)};
    l->entry[l->n] = n;
    jt_status st = JT_OK;
    if (jt_cfg_node_kind(n) == JT_CFG_SCALAR) {
        file = jt_cfg_node_scalar(n);
    } else {
        st = jt_cfg_check_keys(n, keys, err);
        st = st == JT_OK ? jt_cfg_string(n, "file", true, &file, err) : st;
        st = st == JT_OK ? jt_cfg_string(n, "name", false, &s->name, err) : st;
        st = st == JT_OK ? jt_mesh_entry_frame(n, u, sink, s, err) : st;
        st = st == JT_OK ? read_patterns(n, "include", l, &s->include, &s->n_include, err) : st;
        st = st == JT_OK ? read_patterns(n, "exclude", l, &s->exclude, &s->n_exclude, err) : st;
    }
    st = st == JT_OK ? jt_path_join(dir, file, l->paths[l->n], sizeof l->paths[0], err) : st;
    s->path = l->paths[l->n];
    l->n += st == JT_OK;
    return st;
}

/* A pattern the mesh refused (field "ENTRY.include[k]"): placed at the pattern's own line, the
 * mesh file named in the message, since the case file is now the one at fault. */
static void place_pattern_error(const source_list *l, jt_error *err)
{
    for (int i = 0; i < l->n; i++) {
        const char *f = l->src[i].field;
        size_t len = strlen(f);
        const char *rest = err->field + len;
        if (strncmp(err->field, f, len) != 0 || rest[0] != '.' ||
            (strncmp(rest + 1, "include", 7) != 0 && strncmp(rest + 1, "exclude", 7) != 0)) {
            continue;
        }
        char key[8] = {0}, message[sizeof err->message];
        memcpy(key, rest + 1, 7);
        const jt_cfg_node *list = jt_cfg_get(l->entry[i], key), *at = list;
        if (rest[8] == '[') {
            at = jt_cfg_at(list, atoi(rest + 9));
        }
        snprintf(message, sizeof message, "%s", err->message);
        jt_cfg_fail(at != NULL ? at : l->entry[i], err, "%s: %s", l->src[i].path, message);
        return;
    }
}

/* The parts that have no inside, said once each as the case loads them: a flat or open part is
 * checked for distance and contact but holds nothing (docs/clearance.md, "Thin shells"). */
static void warn_thin_shells(const jt_mesh *m, const jt_sink *sink)
{
    for (int i = 0; i < jt_mesh_part_count(m); i++) {
        const jt_mesh_part *p = jt_mesh_get_part(m, i);
        if (!p->thin_shell) {
            continue;
        }
        char why[96];
        if (p->flat) {
            snprintf(why, sizeof why, "flat (its vertices within %.3g m of a plane)",
                     p->thickness);
        } else {
            snprintf(why, sizeof why, "open (%d open edges)", p->open_edges);
        }
        jt_warn(sink, p->path, 0, p->name, "a thin shell, %s: it has no inside, so it is "
                "checked for distance and contact but never contains anything", why);
    }
}

/* A mesh from one entry (a file name or a map) or a list of them. */
static jt_status load_meshes(const jt_cfg_node *n, const char *dir, const jt_units *u,
                             const jt_sink *sink, jt_mesh **out, jt_error *err)
{
    source_list *l = calloc(1, sizeof *l);
    if (l == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory");
    }
    jt_status st = JT_OK;
    if (jt_cfg_node_kind(n) == JT_CFG_SEQ) {
        for (int i = 0; st == JT_OK && i < jt_cfg_size(n); i++) {
            st = read_source(jt_cfg_at(n, i), dir, u, sink, l, err);
        }
        if (st == JT_OK && l->n == 0) {
            st = jt_cfg_fail(n, err, "an empty list: expected at least one mesh file");
        }
    } else {
        st = read_source(n, dir, u, sink, l, err);
    }
    jt_mesh_opts o = jt_mesh_opts_default();
    if (sink != NULL) {
        o.sink = *sink;
    }
    if (st == JT_OK) {
        st = jt_mesh_load_sources(l->src, l->n, &o, out, err);
        if (st == JT_ERR_INPUT && err != NULL) {
            place_pattern_error(l, err);
        }
    }
    if (st == JT_OK) {
        warn_thin_shells(*out, sink);
    }
    free(l);
    return st;
}

static int find_part(const jt_mesh *m, const char *name)
{
    for (int i = 0; i < jt_mesh_part_count(m); i++) {
        if (strcmp(jt_mesh_get_part(m, i)->name, name) == 0) {
            return i;
        }
    }
    return -1;
}

static jt_status part_index(const jt_clear_case *c, const jt_cfg_node *n, const char *name,
                            int *out, jt_error *err)
{
    *out = find_part(c->helicopter, name);
    if (*out >= 0) {
        return JT_OK;
    }
    if (c->override) { /* another geometry need not have the case's mount or exempt parts */
        jt_warn(&c->sink, jt_cfg_node_file(n), jt_cfg_node_line(n), jt_cfg_node_field(n),
                "no part '%s' in the other helicopter's mesh: ignored", name);
        return JT_OK;
    }
    char list[400] = "";
    for (int i = 0; i < jt_mesh_part_count(c->helicopter); i++) {
        size_t len = strlen(list);
        snprintf(list + len, sizeof list - len, "%s%s", i ? ", " : "",
                 jt_mesh_get_part(c->helicopter, i)->name);
    }
    return jt_cfg_fail(n, err, "no part '%s' in the helicopter's mesh; its parts: %s", name,
                       list);
}

static jt_status read_mount(jt_clear_case *c, const jt_cfg_node *n, const jt_units *u,
                            jt_error *err)
{
    static const char *const keys[] = {"part", "gap", NULL};
    const jt_cfg_node *old = jt_cfg_get(n, "exempt_time") != NULL ? jt_cfg_get(n, "exempt_time")
                                                                   : jt_cfg_get(n, "exempt_distance");
    if (old != NULL) {
        return jt_cfg_fail(old, err, "the mount part (the interface) is exempt until the end of "
                           "the constrained phase, t_s (the hooks open and the ejectors' "
                           "strokes spent: store.release), and checked from then on; remove "
                           "exempt_time and exempt_distance (docs/clearance.md)");
    }
    const char *name = NULL;
    jt_status st = jt_cfg_check_keys(n, keys, err);
    st = st == JT_OK ? jt_cfg_string(n, "part", true, &name, err) : st;
    st = st == JT_OK ? part_index(c, jt_cfg_get(n, "part"), name, &c->opts.mount_part, err) : st;
    st = st == JT_OK ? jt_cfg_quantity(n, "gap", false, u, "m", "m", &c->mount_gap, err) : st;
    if (st == JT_OK && (!(c->mount_gap > 0) || !isfinite(c->mount_gap))) {
        st = jt_cfg_fail(jt_cfg_get(n, "gap"), err, "expected a gap > 0 m");
    }
    return st;
}

/* margins: {main_rotor: 0.5 m, ...}: each part's own margin, over clearance.margin. */
static jt_status read_margins(jt_clear_case *c, const jt_cfg_node *n, const jt_units *u,
                              jt_error *err)
{
    if (jt_cfg_node_kind(n) != JT_CFG_MAP) {
        return jt_cfg_fail(n, err, "expected a map of part names to margins, e.g. {main_rotor: "
                           "0.5 m}");
    }
    jt_status st = JT_OK;
    for (int i = 0; st == JT_OK && i < jt_cfg_size(n); i++) {
        const char *name = jt_cfg_key_at(n, i);
        int k = -1;
        double m = 0;
        st = part_index(c, jt_cfg_at(n, i), name, &k, err);
        st = st == JT_OK ? jt_cfg_quantity(n, name, true, u, "m", "m", &m, err) : st;
        if (st == JT_OK && (!(m >= 0) || !isfinite(m))) {
            st = jt_cfg_fail(jt_cfg_at(n, i), err, "expected a margin >= 0 m for '%s'", name);
        }
        if (st == JT_OK && k >= 0) {
            c->margins[k] = m;
        }
    }
    return st;
}

/* main_rotor: {part: NAME, generate: false, thickness: L, hinge_offset: L}: the part the trim's
 * flapping cones and tilts per state (docs/clearance.md, "The main rotor's disc"). */
static jt_status read_rotor(jt_clear_case *c, const jt_cfg_node *n, const jt_units *u,
                            jt_error *err)
{
    static const char *const keys[] = {"part", "generate", "thickness", "hinge_offset", NULL};
    const char *name = NULL;
    jt_clear_rotor *r = &c->rotor;
    jt_status st = jt_cfg_check_keys(n, keys, err);
    st = st == JT_OK ? jt_cfg_string(n, "part", true, &name, err) : st;
    st = st == JT_OK ? part_index(c, jt_cfg_get(n, "part"), name, &r->part, err) : st;
    st = st == JT_OK ? jt_cfg_bool(n, "generate", false, &r->generate, err) : st;
    st = st == JT_OK ? jt_cfg_quantity(n, "thickness", false, u, "m", "m", &r->thickness, err) : st;
    const jt_cfg_node *t = jt_cfg_get(n, "thickness");
    if (st == JT_OK && r->generate && t == NULL) {
        st = jt_cfg_fail(n, err,
                         "generate: true builds the disc from the data set's radius and "
                         "the blades' thickness: add thickness (e.g. 0.12 m)");
    }
    if (st == JT_OK && t != NULL && (!(r->thickness > 0) || !isfinite(r->thickness))) {
        st = jt_cfg_fail(t, err, "expected a blade thickness > 0 m");
    }
    st = st == JT_OK ? jt_cfg_quantity(n, "hinge_offset", false, u, "m", "m", &r->hinge_offset, err)
                     : st;
    if (st == JT_OK && (!(r->hinge_offset >= 0) || !isfinite(r->hinge_offset))) {
        st = jt_cfg_fail(jt_cfg_get(n, "hinge_offset"), err,
                         "expected a hinge offset >= 0 m (0: the centre-spring model's)");
    }
    return st;
}

static jt_status read_exempt(jt_clear_case *c, const jt_cfg_node *n, jt_error *err)
{
    if (jt_cfg_node_kind(n) != JT_CFG_SEQ) {
        return jt_cfg_fail(n, err, "expected a list of part names");
    }
    jt_status st = JT_OK;
    for (int i = 0; st == JT_OK && i < jt_cfg_size(n); i++) {
        const jt_cfg_node *e = jt_cfg_at(n, i);
        int k = -1;
        if (jt_cfg_node_kind(e) != JT_CFG_SCALAR) {
            return jt_cfg_fail(e, err, "expected a part name");
        }
        st = part_index(c, e, jt_cfg_node_scalar(e), &k, err);
        if (st == JT_OK && k >= 0) {
            c->skip[k] = true;
        }
    }
    return st;
}

/* An optional quantity that must be > 0 (or >= 0 when zero_ok); the error names its line. */
static jt_status read_positive(const jt_cfg_node *n, const char *key, const jt_units *u,
                               const char *unit, bool zero_ok, double *out, jt_error *err)
{
    jt_status st = jt_cfg_quantity(n, key, false, u, unit, unit, out, err);
    if (st == JT_OK && !(zero_ok ? *out >= 0 : *out > 0)) {
        st = jt_cfg_fail(jt_cfg_get(n, key), err, "expected %s %s 0 %s", key,
                         zero_ok ? ">=" : ">", unit);
    }
    return st;
}

static jt_status read_settings(jt_clear_case *c, const jt_cfg_node *n, const jt_units *u,
                               jt_error *err)
{
    jt_clear_traj_opts *o = &c->opts;
    jt_status st = read_positive(n, "margin", u, "m", true, &o->margin, err);
    st = st == JT_OK ? read_positive(n, "time_tolerance", u, "s", false, &o->time_tol, err) : st;
    st = st == JT_OK ? read_positive(n, "distance_tolerance", u, "m", false, &o->distance_tol,
                                     err)
                     : st;
    st = st == JT_OK ? jt_cfg_bool(n, "history", false, &c->history, err) : st;
    /* the history is for plots: to the distance tolerance or 0.5 % of the distance, which
     * makes its far-field queries several times cheaper (docs/clearance.md) */
    o->history_tol = o->distance_tol;
    o->history_rel_tol = 0.005;
    st = st == JT_OK ? jt_cfg_double(n, "history_relative_tolerance", false, &o->history_rel_tol,
                                     err)
                     : st;
    if (st == JT_OK && !(o->history_rel_tol >= 0 && o->history_rel_tol < 0.1)) {
        st = jt_cfg_fail(jt_cfg_get(n, "history_relative_tolerance"), err,
                         "expected a fraction from 0 (exact) to below 0.1, got %g",
                         o->history_rel_tol);
    }
    const jt_cfg_node *m = jt_cfg_get(n, "mount"), *e = jt_cfg_get(n, "exempt");
    const jt_cfg_node *ms = jt_cfg_get(n, "margins"), *mr = jt_cfg_get(n, "main_rotor");
    st = st == JT_OK && m != NULL ? read_mount(c, m, u, err) : st;
    st = st == JT_OK && mr != NULL ? read_rotor(c, mr, u, err) : st;
    st = st == JT_OK && ms != NULL ? read_margins(c, ms, u, err) : st;
    return st == JT_OK && e != NULL ? read_exempt(c, e, err) : st;
}

static bool is_yaml(const char *path)
{
    size_t n = strlen(path);
    return (n > 5 && strcmp(path + n - 5, ".yaml") == 0) ||
           (n > 4 && strcmp(path + n - 4, ".yml") == 0);
}

/* The helicopter's mesh: the case's clearance.helicopter, or the override (a mesh file, or
 * another case file's clearance.helicopter). */
static jt_status load_helicopter(jt_clear_case *c, const jt_cfg_node *sec, const char *dir,
                                 const char *override, const jt_units *u, const jt_sink *sink,
                                 jt_error *err)
{
    if (override == NULL) {
        const jt_cfg_node *h = jt_cfg_get(sec, "helicopter");
        if (h == NULL) {
            return jt_cfg_fail(sec, err, "missing key 'helicopter' (its mesh files)");
        }
        return load_meshes(h, dir, u, sink, &c->helicopter, err);
    }
    if (!is_yaml(override)) {
        jt_mesh_opts o = jt_mesh_opts_default();
        if (sink != NULL) {
            o.sink = *sink;
        }
        jt_status st = jt_mesh_load(override, &o, &c->helicopter, err);
        if (st == JT_OK) {
            warn_thin_shells(c->helicopter, sink);
        }
        return st;
    }
    jt_cfg *other = NULL;
    jt_status st = jt_cfg_load(override, &other, err);
    const jt_cfg_node *h = NULL;
    if (st == JT_OK) {
        h = jt_cfg_get(jt_cfg_get(jt_cfg_root(other), "clearance"), "helicopter");
        if (h == NULL) {
            st = jt_fail(err, JT_ERR_INPUT, override, 0, "clearance.helicopter",
                         "missing: expected the helicopter's mesh files");
        }
    }
    char odir[512];
    jt_path_dirname(override, odir, sizeof odir);
    st = st == JT_OK ? load_meshes(h, odir, u, sink, &c->helicopter, err) : st;
    jt_cfg_destroy(other);
    return st;
}

static jt_status read_case(jt_clear_case *c, const jt_cfg *cfg, const char *override,
                           const jt_units *u, const jt_sink *sink, jt_error *err)
{
    static const char *const keys[] = {"helicopter",     "store",
                                       "margin",         "margins",
                                       "mount",          "exempt",
                                       "time_tolerance", "distance_tolerance",
                                       "history",        "history_relative_tolerance",
                                       "main_rotor",     NULL};
    const jt_cfg_node *sec = jt_cfg_get(jt_cfg_root(cfg), "clearance");
    if (sec == NULL) {
        return jt_fail(err, JT_ERR_INPUT, c->path, 0, "clearance", "missing section "
                       "'clearance:' (the meshes and the margin: docs/clearance.md)");
    }
    char dir[512];
    jt_path_dirname(c->path, dir, sizeof dir);
    jt_status st = jt_cfg_check_keys(sec, keys, err);
    st = st == JT_OK ? load_helicopter(c, sec, dir, override, u, sink, err) : st;
    const jt_cfg_node *s = jt_cfg_get(sec, "store");
    if (st == JT_OK && s == NULL) {
        st = jt_cfg_fail(sec, err, "missing key 'store' (its mesh file)");
    }
    st = st == JT_OK ? load_meshes(s, dir, u, sink, &c->store, err) : st;
    if (st == JT_OK) {
        int np = jt_mesh_part_count(c->helicopter);
        c->skip = calloc((size_t)np, sizeof *c->skip);
        c->margins = malloc(sizeof *c->margins * (size_t)np);
        st = c->skip != NULL && c->margins != NULL
                 ? JT_OK
                 : jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory");
        for (int p = 0; st == JT_OK && p < np; p++) {
            c->margins[p] = -1.0;
        }
    }
    return st == JT_OK ? read_settings(c, sec, u, err) : st;
}

jt_status jt_clear_case_load_cfg(const jt_cfg *cfg, const char *helicopter, const jt_units *u,
                                 const jt_sink *sink, jt_clear_case **out, jt_error *err)
{
    *out = NULL;
    jt_clear_case *c = calloc(1, sizeof *c);
    if (c == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, jt_cfg_path(cfg), 0, "", "no memory");
    }
    snprintf(c->path, sizeof c->path, "%s", jt_cfg_path(cfg));
    c->opts = jt_clear_traj_opts_default();
    c->mount_gap = 0.1;
    c->rotor = (jt_clear_rotor){.part = -1};
    c->override = helicopter != NULL;
    if (sink != NULL) {
        c->sink = *sink;
    }
    jt_status st = read_case(c, cfg, helicopter, u, sink, err);
    if (st != JT_OK) {
        jt_clear_case_destroy(c);
        return st;
    }
    c->opts.skip_a = c->skip;
    c->opts.part_margin = c->margins;
    *out = c;
    return JT_OK;
}

jt_status jt_clear_case_load(const char *path, const char *helicopter, const jt_units *u,
                             const jt_sink *sink, jt_clear_case **out, jt_error *err)
{
    *out = NULL;
    jt_cfg *cfg = NULL;
    jt_status st = jt_cfg_load(path, &cfg, err);
    st = st == JT_OK ? jt_clear_case_load_cfg(cfg, helicopter, u, sink, out, err) : st;
    jt_cfg_destroy(cfg);
    return st;
}

void jt_clear_case_destroy(jt_clear_case *c)
{
    if (c != NULL) {
        jt_mesh_destroy(c->helicopter);
        jt_mesh_destroy(c->store);
        free(c->skip);
        free(c->margins);
        free(c);
    }
}

const jt_mesh *jt_clear_case_helicopter(const jt_clear_case *c) { return c->helicopter; }
const jt_mesh *jt_clear_case_store(const jt_clear_case *c) { return c->store; }
bool jt_clear_case_history(const jt_clear_case *c) { return c->history; }

jt_clear_traj_opts jt_clear_case_opts(const jt_clear_case *c, const jt_mass_props *store,
                                      double series_dt, double t_separation)
{
    jt_clear_traj_opts o = c->opts;
    o.store = *store;
    o.series_dt = series_dt > 0 ? series_dt : o.series_dt;
    o.keep_history = c->history;
    o.t_separation = t_separation;
    return o;
}

double jt_clear_case_mount_gap(const jt_clear_case *c) { return c->mount_gap; }

const jt_clear_rotor *jt_clear_case_rotor(const jt_clear_case *c)
{
    return c->rotor.part >= 0 ? &c->rotor : NULL;
}

/* A CSV field: quoted when it holds a comma, a quote or a line break, quotes doubled. */
static void csv_quote(const char *in, char *out, size_t size)
{
    bool plain = strpbrk(in, ",\"\r\n") == NULL;
    size_t k = 0;
    if (!plain && k + 1 < size) {
        out[k++] = '"';
    }
    for (; *in != '\0' && k + 3 < size; in++) {
        if (*in == '"') {
            out[k++] = '"';
        }
        out[k++] = *in;
    }
    if (!plain) {
        out[k++] = '"';
    }
    out[k] = '\0';
}

jt_status jt_clear_history_write(const char *path, const jt_mesh *helicopter,
                                 const jt_clear_traj_result *r, int n,
                                 const char *const *labels, jt_error *err)
{
    jt_atomic_file f;
    jt_status st = jt_atomic_open(&f, path, err);
    if (st != JT_OK) {
        return st;
    }
    int np = jt_mesh_part_count(helicopter);
    fprintf(f.fp, "trajectory,time_s,distance_m");
    for (int p = 0; p < np; p++) {
        char name[300];
        csv_quote(jt_mesh_get_part(helicopter, p)->name, name, sizeof name);
        fprintf(f.fp, ",%s", name);
    }
    fputc('\n', f.fp);
    for (int k = 0; k < n; k++) {
        char label[600];
        csv_quote(labels[k], label, sizeof label);
        for (int i = 0; i < r[k].n_history; i++) {
            fprintf(f.fp, "%s,%.9g,%.17g", label, r[k].history_t[i], r[k].history_d[i]);
            for (int p = 0; p < np; p++) { /* empty without per-part histories */
                const double *part_d = r[k].history_part_d;
                double d = part_d != NULL && p < r[k].n_parts
                               ? part_d[(size_t)p * (size_t)r[k].n_history + (size_t)i]
                               : NAN;
                if (isnan(d)) {
                    fputc(',', f.fp);
                } else {
                    fprintf(f.fp, ",%.17g", d);
                }
            }
            fputc('\n', f.fp);
        }
    }
    return jt_atomic_commit(&f, err);
}

/* ---- the store on its carriage ---- */

static void part_list(const jt_mesh *m, char *out, size_t size)
{
    out[0] = '\0';
    for (int i = 0; i < jt_mesh_part_count(m); i++) {
        size_t len = strlen(out);
        snprintf(out + len, size - len, "%s%s", i ? ", " : "", jt_mesh_get_part(m, i)->name);
    }
}

/* The store's mesh at pose against the parts of mask (true: left out). */
static jt_status distance_to(const jt_clear_case *c, const jt_pose *pose, const bool *skip,
                             jt_clear_result *out, jt_error *err)
{
    jt_clear_opts q = jt_clear_opts_default();
    q.skip_a = skip;
    return jt_clear_query(c->helicopter, c->store, pose, &q, out, err);
}

/* The store's distance on its carriage to the mount part (*on; every checked part without one)
 * and to the other checked parts (*other, others false if there are none). */
static jt_status carriage_distances(const jt_clear_case *c, const jt_pose *store_in_heli,
                                    jt_clear_result *on, jt_clear_result *other, bool *others,
                                    jt_error *err)
{
    int np = jt_mesh_part_count(c->helicopter), mount = c->opts.mount_part;
    bool *skip = calloc((size_t)(np > 0 ? np : 1), sizeof *skip);
    if (skip == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory");
    }
    for (int p = 0; p < np; p++) {
        skip[p] = mount >= 0 ? p != mount : c->skip[p];
    }
    jt_status st = distance_to(c, store_in_heli, skip, on, err);
    *others = false;
    for (int p = 0; p < np; p++) {
        skip[p] = c->skip[p] || p == mount;
        *others = *others || (mount >= 0 && !skip[p]);
    }
    st = st == JT_OK && *others ? distance_to(c, store_in_heli, skip, other, err) : st;
    free(skip);
    return st;
}

/* Does the store's box, on its carriage, miss the helicopter's box grown by the store's largest
 * extent? Farther than its own size from everything, no rack that is not meshed carries it. */
static bool outside_helicopter(const jt_clear_case *c, const jt_pose *store_in_heli)
{
    const jt_mesh_report *h = jt_mesh_get_report(c->helicopter), *s = jt_mesh_get_report(c->store);
    jt_vec3 lo = {INFINITY, INFINITY, INFINITY}, hi = {-INFINITY, -INFINITY, -INFINITY};
    for (int k = 0; k < 8; k++) {
        jt_vec3 corner = {k & 1 ? s->bbox_max.x : s->bbox_min.x,
                          k & 2 ? s->bbox_max.y : s->bbox_min.y,
                          k & 4 ? s->bbox_max.z : s->bbox_min.z};
        jt_vec3 p = jt_vec3_add(store_in_heli->pos, jt_mat3_apply(store_in_heli->rot, corner));
        lo = (jt_vec3){fmin(lo.x, p.x), fmin(lo.y, p.y), fmin(lo.z, p.z)};
        hi = (jt_vec3){fmax(hi.x, p.x), fmax(hi.y, p.y), fmax(hi.z, p.z)};
    }
    double g = s->largest_extent;
    return lo.x > h->bbox_max.x + g || hi.x < h->bbox_min.x - g || lo.y > h->bbox_max.y + g ||
           hi.y < h->bbox_min.y - g || lo.z > h->bbox_max.z + g || hi.z < h->bbox_min.z - g;
}

static double gap_of(const jt_clear_result *r)
{
    return r->colliding ? 0.0 : r->distance;
}

jt_status jt_clear_case_check_carriage(const jt_clear_case *c, const jt_pose *store_in_heli,
                                       const char *file, int line, int column,
                                       const jt_sink *sink, jt_error *err)
{
    const jt_mesh *h = c->helicopter;
    int mount = c->opts.mount_part;
    jt_clear_result on, other;
    bool others;
    jt_status st = carriage_distances(c, store_in_heli, &on, &other, &others, err);
    if (st != JT_OK) {
        return jt_error_locate(err, file, line, "store.mount.position");
    }
    double d = gap_of(&on);
    const char *mount_name = on.part_a >= 0 ? jt_mesh_get_part(h, on.part_a)->name : "?";
    /* the part it hangs beside: the clue to a sign slip or the wrong mount part */
    bool other_nearer = others && gap_of(&other) < d;
    const char *near = other_nearer ? jt_mesh_get_part(h, other.part_a)->name : mount_name;
    double d_near = other_nearer ? gap_of(&other) : d;
    if (!(d <= c->mount_gap)) {
        char parts[400];
        part_list(h, parts, sizeof parts);
        if (mount < 0 && !c->override && outside_helicopter(c, store_in_heli)) {
            return jt_fail_col(err, JT_ERR_INPUT, file, line, column, "store.mount.position",
                               "the store on its carriage is %.4g m from the helicopter "
                               "(nearest: '%s'), farther than the store's own size (%.4g m) from "
                               "its bounding box: no rack carries it there. Is the position in the right units (m) and frame "
                               "(helicopter axes, x forward, y right, z down)?", d, near,
                               jt_mesh_get_report(c->store)->largest_extent);
        }
        if (mount < 0) { /* the rack may not be meshed: said, not refused */
            jt_warn(sink, file, line, "store.mount.position", "the store on its carriage is "
                    "%.4g m from every part of the helicopter (nearest: '%s'), beyond "
                    "clearance.mount.gap %g m: check the position's units (m) and frame "
                    "(helicopter axes), or name the part it hangs on (clearance.mount.part)",
                    d, near, c->mount_gap);
            return JT_OK;
        }
        if (c->override) {
            jt_warn(sink, file, line, "store.mount.position", "the store on its carriage is "
                    "%.4g m from its mount part '%s' (nearest: '%s', %.4g m), beyond "
                    "clearance.mount.gap %g m: check the other helicopter's geometry", d,
                    mount_name, near, d_near, c->mount_gap);
            return JT_OK;
        }
        return jt_fail_col(err, JT_ERR_INPUT, file, line, column, "store.mount.position",
                           "the store on its carriage is %.4g m from its mount part '%s' "
                           "(nearest: '%s', %.4g m), expected at most clearance.mount.gap "
                           "(%g m): is the position in the right units (m) and frame "
                           "(helicopter axes, x forward, y right, z down), on the right side? "
                           "parts: %s", d, mount_name, near, d_near, c->mount_gap, parts);
    }
    if (other_nearer) {
        jt_warn(sink, file, line, "store.mount.position", "on its carriage the store is nearer "
                "'%s' (%.4g m) than its mount part '%s' (%.4g m): is clearance.mount.part the "
                "part it hangs on?", near, d_near, mount_name, d);
    }
    return JT_OK;
}
