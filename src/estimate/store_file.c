/* The store-estimate file of `jettison estimate store` (docs/estimate.md): the body of
 * revolution (length, diameter, nose and tail, or a profile), its reference values and its
 * axial force and cross-flow settings, read with jt_cfg (every key checked, every length with
 * its unit) into a jt_store_estimate. A file format, so the library's, beside the method. */
#include "jettison/config.h"
#include "jettison/estimate.h"
#include "jettison/units.h"

#include "core/util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const end_names[] = {"ogive", "cone", "ellipse", NULL};

static jt_status read_end(const jt_cfg_node *map, const char *key, const jt_units *u,
                          jt_end_shape *shape, double *length, double *base, jt_error *err)
{
    static const char *const keys[] = {"shape", "length", "base_diameter", NULL};
    const jt_cfg_node *n = jt_cfg_get(map, key);
    if (n == NULL) {
        return JT_OK; /* defaults kept: the caller set them */
    }
    int s = JT_END_OGIVE;
    jt_status st = jt_cfg_check_keys(n, keys, err);
    st = st == JT_OK ? jt_cfg_enum(n, "shape", false, end_names, &s, err) : st;
    st = st == JT_OK ? jt_cfg_quantity(n, "length", true, u, "m", "m", length, err) : st;
    if (st == JT_OK && base != NULL) {
        st = jt_cfg_quantity(n, "base_diameter", false, u, "m", "m", base, err);
    } else if (st == JT_OK && jt_cfg_get(n, "base_diameter") != NULL) {
        st = jt_cfg_fail(jt_cfg_get(n, "base_diameter"), err,
                         "a nose is pointed: "
                         "base_diameter goes with the tail");
    }
    *shape = (jt_end_shape)s;
    return st;
}

/* One profile point [x, r]: two numbers, each with an optional length unit. */
static jt_status read_point(const jt_cfg_node *p, const jt_units *u, double *x, double *r,
                            jt_error *err)
{
    const char *sx = jt_cfg_node_scalar(jt_cfg_at(p, 0)), *sr = jt_cfg_node_scalar(jt_cfg_at(p, 1));
    if (jt_cfg_node_kind(p) != JT_CFG_SEQ || jt_cfg_size(p) != 2 || sx == NULL || sr == NULL) {
        return jt_cfg_fail(p, err, "expected a point [x, r] (metres behind the nose tip, radius)");
    }
    jt_status st = jt_units_parse(u, sx, "m", "m", x, err);
    st = st == JT_OK ? jt_units_parse(u, sr, "m", "m", r, err) : st;
    if (st != JT_OK) {
        jt_error_locate(err, jt_cfg_node_file(p), jt_cfg_node_line(p), jt_cfg_node_field(p));
    }
    return st;
}

/* ---- where the method leaves its range: said once each, never refused ---- */

/* Jorgensen's formulas (NASA TR R-474) are for slender bodies of revolution with a pointed
 * nose: the slender-body terms take the radius to grow slowly from a point, and his cross-flow
 * factor eta is fitted over fineness ratios 3 to 40. A blunt end or a stubby body still gives
 * numbers, which the polar would carry without a trace; so they are said where they are
 * written. */
#define JORGENSEN_RANGE                                                                    \
    "Jorgensen's method (NASA TR R-474) is for slender bodies with pointed noses"
enum { JORGENSEN_MIN_FINENESS = 3 };

static void warn_end(const jt_cfg_node *store, const char *key, jt_end_shape shape,
                     const jt_sink *sink)
{
    const jt_cfg_node *at = jt_cfg_get(jt_cfg_get(store, key), "shape");
    if (shape != JT_END_ELLIPSE || at == NULL) {
        return;
    }
    bool nose = strcmp(key, "nose") == 0;
    jt_warn(sink, jt_cfg_node_file(at), jt_cfg_node_line(at), jt_cfg_node_field(at),
            "ellipse: a blunt (rounded) %s; " JORGENSEN_RANGE " (ogive, cone) %s: its "
            "coefficients here are outside the method's range, so compare them with CFD or a "
            "wind-tunnel polar before a clearance rests on them", key,
            nose ? "and a slowly growing radius, which a rounded nose is not"
                 : "and a slowly varying radius along the body; a rounded tail's closure and "
                   "its separation are not in it");
}

static void warn_fineness(const jt_cfg_node *at, const jt_body_props *b, const jt_sink *sink)
{
    double f = b->diameter > 0 ? b->length / b->diameter : 0;
    if (f >= JORGENSEN_MIN_FINENESS) {
        return;
    }
    jt_warn(sink, jt_cfg_node_file(at), jt_cfg_node_line(at), jt_cfg_node_field(at),
            "a fineness ratio l/d of %.3g, below %d: " JORGENSEN_RANGE ", its cross-flow factor "
            "eta fitted for l/d 3 to 40: a stubby body is outside the method's range",
            f, JORGENSEN_MIN_FINENESS);
}

/* A profile starts at a point (its reader makes sure), but a first segment steeper than 45 deg
 * is a blunt nose all the same. */
static void warn_profile_nose(const jt_cfg_node *seq, const double *x, const double *r,
                              const jt_sink *sink)
{
    if (!(r[1] - r[0] > x[1] - x[0])) {
        return;
    }
    const jt_cfg_node *at = jt_cfg_at(seq, 1);
    jt_warn(sink, jt_cfg_node_file(at), jt_cfg_node_line(at), jt_cfg_node_field(at),
            "a blunt nose (the profile's first segment rises steeper than 45 deg); "
            JORGENSEN_RANGE " (ogive, cone): its coefficients here are outside the method's "
            "range, so compare them with CFD or a wind-tunnel polar");
}

static jt_status read_profile(const jt_cfg_node *seq, const jt_units *u, const jt_sink *sink,
                              jt_body_props *b, jt_error *err)
{
    int n = jt_cfg_size(seq);
    if (jt_cfg_node_kind(seq) != JT_CFG_SEQ || n < 2) {
        return jt_cfg_fail(seq, err, "expected a list of at least 2 points [x, r]");
    }
    double *x = calloc(2 * (size_t)n, sizeof *x); /* zeroed: the analyser sees no garbage */
    if (x == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %d profile points", n);
    }
    jt_status st = JT_OK;
    for (int i = 0; st == JT_OK && i < n; i++) {
        st = read_point(jt_cfg_at(seq, i), u, &x[i], &x[n + i], err);
    }
    st = st == JT_OK ? jt_body_props_from_profile(x, x + n, n, b, err) : st;
    if (st == JT_OK) {
        warn_profile_nose(seq, x, x + n, sink);
        warn_fineness(seq, b, sink);
    }
    free(x);
    return st;
}

/* The node the library's field "store.a.b" names (its deepest present part), for the line. */
static const jt_cfg_node *field_node(const jt_cfg_node *store, const char *field)
{
    const jt_cfg_node *n = store;
    char part[64];
    const char *p = strncmp(field, "store.", 6) == 0 ? field + 6 : "";
    while (*p != '\0') {
        size_t len = strcspn(p, ".");
        snprintf(part, sizeof part, "%.*s", (int)len, p);
        const jt_cfg_node *next = jt_cfg_get(n, part);
        if (next == NULL) {
            break;
        }
        n = next;
        p += len + (p[len] == '.');
    }
    return n;
}

static jt_status read_body(const jt_cfg_node *store, const jt_units *u, const jt_sink *sink,
                           jt_body_props *b, jt_error *err)
{
    static const char *const keys[] = {"length", "diameter", "nose", "tail", "profile", NULL};
    jt_status st = jt_cfg_check_keys(store, keys, err);
    const jt_cfg_node *profile = jt_cfg_get(store, "profile");
    if (st == JT_OK && profile != NULL) {
        if (jt_cfg_size(store) != 1) {
            return jt_cfg_fail(store, err,
                               "give either a profile or length, diameter, nose "
                               "and tail, not both");
        }
        return read_profile(profile, u, sink, b, err);
    }
    jt_body_shape s = {.nose_shape = JT_END_OGIVE, .tail_shape = JT_END_OGIVE};
    st = st == JT_OK ? jt_cfg_quantity(store, "length", true, u, "m", "m", &s.length, err) : st;
    st = st == JT_OK ? jt_cfg_quantity(store, "diameter", true, u, "m", "m", &s.diameter, err) : st;
    s.nose_length = s.diameter; /* a 1-calibre ogive unless said otherwise */
    s.base_diameter = 0;
    st = st == JT_OK ? read_end(store, "nose", u, &s.nose_shape, &s.nose_length, NULL, err) : st;
    s.tail_length = s.diameter;
    st = st == JT_OK
             ? read_end(store, "tail", u, &s.tail_shape, &s.tail_length, &s.base_diameter, err)
             : st;
    st = st == JT_OK ? jt_body_props_from_shape(&s, b, err) : st;
    if (st != JT_OK) {
        const jt_cfg_node *at = field_node(store, err->field);
        jt_error_locate(err, jt_cfg_node_file(at), jt_cfg_node_line(at), "store");
        return st;
    }
    warn_end(store, "nose", s.nose_shape, sink);
    warn_end(store, "tail", s.tail_shape, sink);
    warn_fineness(jt_cfg_get(store, "length"), b, sink);
    return st;
}

static jt_status read_reference(const jt_cfg_node *ref, const jt_units *u, jt_store_estimate *e,
                                jt_error *err)
{
    static const char *const keys[] = {"area", "length", "moment_point", NULL};
    if (ref == NULL) {
        return JT_OK;
    }
    jt_status st = jt_cfg_check_keys(ref, keys, err);
    st = st == JT_OK ? jt_cfg_quantity(ref, "area", false, u, "m2", "m2", &e->ref_area, err) : st;
    st = st == JT_OK ? jt_cfg_quantity(ref, "length", false, u, "m", "m", &e->ref_length, err) : st;
    return st == JT_OK ? jt_cfg_quantity(ref, "moment_point", false, u, "m", "m", &e->moment_x, err)
                       : st;
}

/* "word" from names, or a number; *value stays NaN for a word, *index -1 for a number. */
static jt_status word_or_number(const jt_cfg_node *map, const char *key, const char *const *names,
                                int *index, double *value, jt_error *err)
{
    const jt_cfg_node *n = jt_cfg_get(map, key);
    const char *text = jt_cfg_node_scalar(n);
    if (n == NULL) {
        return JT_OK;
    }
    for (int i = 0; text != NULL && names[i] != NULL; i++) {
        if (strcmp(text, names[i]) == 0) {
            *index = i;
            return JT_OK;
        }
    }
    char *end = NULL;
    double v = text != NULL ? jt_strtod_c(text, &end) : NAN;
    if (text == NULL || end == text || *end != '\0' || !isfinite(v)) {
        return jt_cfg_fail(n, err, "expected %s%s or a number, got '%s'", names[0],
                           names[1] != NULL ? ", supercritical" : "", text ? text : "a list");
    }
    *index = -1;
    *value = v;
    return JT_OK;
}

static jt_status read_aero(const jt_cfg_node *aero, jt_store_estimate *e, jt_error *err)
{
    static const char *const keys[] = {"axial_force", "axial_force_base_first", "cross_flow_drag",
                                       "eta", NULL};
    static const char *const regimes[] = {"subcritical", "supercritical", NULL};
    static const char *const autos[] = {"auto", NULL};
    if (aero == NULL) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "aero",
                       "missing section 'aero:' with at least axial_force (C_A0)");
    }
    int regime = JT_CDN_SUBCRITICAL, eta_auto = 0;
    jt_status st = jt_cfg_check_keys(aero, keys, err);
    st = st == JT_OK ? jt_cfg_double(aero, "axial_force", true, &e->ca0, err) : st;
    st = st == JT_OK ? jt_cfg_double(aero, "axial_force_base_first", false, &e->ca180, err) : st;
    st = st == JT_OK ? word_or_number(aero, "cross_flow_drag", regimes, &regime, &e->cdn, err) : st;
    st = st == JT_OK ? word_or_number(aero, "eta", autos, &eta_auto, &e->eta, err) : st;
    e->regime = regime < 0 ? JT_CDN_GIVEN : (jt_cdn_regime)regime;
    return st;
}

jt_status jt_store_estimate_load(const char *path, jt_store_estimate *e, jt_error *err)
{
    return jt_store_estimate_read(path, NULL, e, err);
}

jt_status jt_store_estimate_read(const char *path, const jt_sink *sink, jt_store_estimate *e,
                                 jt_error *err)
{
    static const char *const keys[] = {"store", "reference", "aero", NULL};
    jt_cfg *cfg = NULL;
    jt_units *u = NULL;
    *e = jt_store_estimate_default();
    jt_status st = jt_units_create(&u, err);
    st = st == JT_OK ? jt_cfg_load(path, &cfg, err) : st;
    const jt_cfg_node *root = st == JT_OK ? jt_cfg_root(cfg) : NULL;
    st = st == JT_OK ? jt_cfg_check_keys(root, keys, err) : st;
    if (st == JT_OK && jt_cfg_get(root, "store") == NULL) {
        st = jt_fail(err, JT_ERR_INPUT, path, 0, "store", "missing section 'store:'");
    }
    st = st == JT_OK ? read_body(jt_cfg_get(root, "store"), u, sink, &e->body, err) : st;
    st = st == JT_OK ? read_reference(jt_cfg_get(root, "reference"), u, e, err) : st;
    st = st == JT_OK ? read_aero(jt_cfg_get(root, "aero"), e, err) : st;
    jt_store_estimate r;
    st = st == JT_OK ? jt_store_estimate_resolve(e, &r, err) : st;
    if (st != JT_OK) {
        jt_error_locate(err, path, 0, NULL);
    }
    jt_cfg_destroy(cfg);
    jt_units_destroy(u);
    return st;
}
