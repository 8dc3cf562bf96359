/* The case's `uncertainty:` section, read and checked against the case (docs/uncertainty.md).
 * Each parameter's key is a path into the case document; its nominal is the value found there
 * (or the default table's, for keys that may be absent), kept in the unit the case wrote it in
 * so that an override gives it back exactly. */
#include "envelope/uq_impl.h"

#include "core/util.h"

#include <lapacke.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Keys that may be absent from a case, and their nominal then (unitless factors): the scale
 * factors of the polar and the interaction, 1 unless the case says otherwise. */
static const struct {
    const char *key;
    double nominal;
} defaultable[] = {
    {"store.polar_scale.CX", 1.0}, {"store.polar_scale.CY", 1.0},
    {"store.polar_scale.CZ", 1.0}, {"store.polar_scale.Cl", 1.0},
    {"store.polar_scale.Cm", 1.0}, {"store.polar_scale.Cn", 1.0},
    {"interaction.downwash_scale", 1.0}, {"interaction.difference_vector.scale", 1.0},
};

/* ---- paths --------------------------------------------------------------------------------- */

static bool name_char(char c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           c == '_' || c == '-';
}

/* An index "[12]" at *s; advances past it. */
static bool parse_index(const char **s, int *index)
{
    const char *c = *s + 1;
    long v = 0;
    if (*c < '0' || *c > '9') {
        return false;
    }
    while (*c >= '0' && *c <= '9' && v < 100000) {
        v = 10 * v + (*c++ - '0');
    }
    if (*c != ']' || v >= 100000) {
        return false;
    }
    *index = (int)v;
    *s = c + 1;
    return true;
}

static bool parse_name(const char **s, uq_step *step)
{
    size_t n = 0;
    while (name_char((*s)[n])) {
        n++;
    }
    if (n == 0 || n >= sizeof step->name) {
        return false;
    }
    memcpy(step->name, *s, n);
    step->name[n] = '\0';
    step->index = -1;
    *s += n;
    return true;
}

bool uq_path_parse(const char *text, uq_step *path, int *depth)
{
    const char *s = text;
    int d = 0;
    while (d < UQ_MAX_DEPTH) {
        if (!parse_name(&s, &path[d++])) {
            return false;
        }
        while (*s == '[' && d < UQ_MAX_DEPTH) {
            path[d].name[0] = '\0';
            if (!parse_index(&s, &path[d++].index)) {
                return false;
            }
        }
        if (*s == '\0') {
            *depth = d;
            return true;
        }
        if (*s++ != '.') {
            return false;
        }
    }
    return false;
}

void uq_path_format(const uq_step *path, int depth, char *out, size_t size)
{
    size_t len = 0;
    out[0] = '\0';
    for (int i = 0; i < depth && len < size; i++) {
        int w = path[i].index >= 0 ? snprintf(out + len, size - len, "[%d]", path[i].index)
                                   : snprintf(out + len, size - len, "%s%s", i > 0 ? "." : "",
                                              path[i].name);
        len += w > 0 ? (size_t)w : 0;
    }
}

/* ---- numbers ------------------------------------------------------------------------------- */

/* "300 kg", "10kN", "9.4": the number and its unit ("" when bare). False when text is not a
 * finite number with an optional unit udunits2 knows. */
static bool split_quantity(const jt_units *u, const char *text, double *v, char *unit,
                           size_t size)
{
    char buf[128];
    if (text == NULL || strlen(text) >= sizeof buf) {
        return false;
    }
    char *end = NULL;
    (void)jt_strtod_c(text, &end);
    size_t n = (size_t)(end - text);
    memcpy(buf, text, n);
    buf[n] = '\0';
    if (n == 0 || !jt_parse_number(jt_str_trim(buf), v) || !isfinite(*v)) {
        return false;
    }
    snprintf(buf, sizeof buf, "%s", end);
    const char *rest = jt_str_trim(buf);
    if (strlen(rest) >= size) {
        return false;
    }
    snprintf(unit, size, "%s", rest);
    double one = 0.0;
    return rest[0] == '\0' || jt_units_convert(u, 1.0, rest, rest, &one, NULL) == JT_OK;
}

/* ---- the key and its nominal ------------------------------------------------------------- */

static const jt_cfg_node *step_into(const jt_cfg_node *n, const uq_step *s)
{
    return s->index >= 0 ? jt_cfg_at(n, s->index) : jt_cfg_get(n, s->name);
}

/* The node at p's path, or NULL when a map lacks a key on it; a path through a value of the
 * wrong kind, or past a list's end, is refused at key. */
static jt_status walk(const jt_cfg_node *root, const uq_param *p, const jt_cfg_node *key,
                      const jt_cfg_node **out, jt_error *err)
{
    const jt_cfg_node *n = root;
    for (int i = 0; i < p->depth && n != NULL; i++) {
        bool list = p->path[i].index >= 0;
        char here[UQ_KEY_SIZE];
        uq_path_format(p->path, i, here, sizeof here);
        if (jt_cfg_node_kind(n) != (list ? JT_CFG_SEQ : JT_CFG_MAP)) {
            return jt_cfg_fail(key, err, "'%s' in the case is not a %s: expected a path to a "
                               "number (names and [i] list indices joined by dots)",
                               here, list ? "list" : "map");
        }
        if (list && p->path[i].index >= jt_cfg_size(n)) {
            return jt_cfg_fail(key, err, "'%s' in the case has %d entries: index %d is beyond "
                               "it (indices start at 0)", here, jt_cfg_size(n),
                               p->path[i].index);
        }
        n = step_into(n, &p->path[i]);
    }
    *out = n;
    return JT_OK;
}

static jt_status set_nominal(const jt_units *u, const jt_cfg_node *n, const jt_cfg_node *key,
                             uq_param *p, jt_error *err)
{
    if (n == NULL) {
        for (size_t i = 0; i < sizeof defaultable / sizeof defaultable[0]; i++) {
            if (strcmp(defaultable[i].key, p->key) == 0) {
                p->nominal = defaultable[i].nominal;
                p->defaulted = true;
                return JT_OK;
            }
        }
        return jt_cfg_fail(key, err, "the case has no '%s' (nor is it a key with a default): "
                           "expected the path of a numeric case key", p->key);
    }
    const char *text = jt_cfg_node_scalar(n);
    if (text == NULL || !split_quantity(u, text, &p->nominal, p->unit, sizeof p->unit)) {
        return jt_cfg_fail(key, err, "'%s' is %s%s%s in the case (line %d): expected a key "
                           "whose value is a number or a quantity (300 kg, 10 kN, 9.4)",
                           p->key, text == NULL ? "a " : "'", text == NULL ?
                           (jt_cfg_node_kind(n) == JT_CFG_MAP ? "map" : "list") : text,
                           text == NULL ? "" : "'", jt_cfg_node_line(n));
    }
    return JT_OK;
}

static jt_status read_key(const jt_cfg_node *pn, const jt_cfg_node *root, const jt_units *u,
                          uq_param *p, jt_error *err)
{
    const char *text = NULL;
    jt_status st = jt_cfg_string(pn, "key", true, &text, err);
    const jt_cfg_node *key = jt_cfg_get(pn, "key");
    if (st == JT_OK && !uq_path_parse(text, p->path, &p->depth)) {
        return jt_cfg_fail(key, err, "'%s' is not a key's path: expected names and [i] list "
                           "indices joined by dots (store.release.ejectors[0].force)", text);
    }
    if (st == JT_OK && (strcmp(p->path[0].name, "envelope") == 0 ||
                        strcmp(p->path[0].name, "uncertainty") == 0)) {
        return jt_cfg_fail(key, err, "the uncertainty perturbs the case, not its '%s' section",
                           p->path[0].name);
    }
    if (st == JT_OK) {
        uq_path_format(p->path, p->depth, p->key, sizeof p->key);
    }
    const jt_cfg_node *n = NULL;
    st = st == JT_OK ? walk(root, p, key, &n, err) : st;
    return st == JT_OK ? set_nominal(u, n, key, p, err) : st;
}

/* ---- the distributions ------------------------------------------------------------------- */

/* A quantity in p's unit (a difference when delta: sigma); a bare value needs a bare nominal,
 * a value with a unit a nominal with a convertible one. */
static jt_status read_in_unit(const jt_cfg_node *pn, const char *field, const jt_units *u,
                              const uq_param *p, bool delta, double *out, jt_error *err)
{
    const jt_cfg_node *n = jt_cfg_get(pn, field);
    const char *text = jt_cfg_node_scalar(n);
    double v = 0.0;
    char unit[32];
    if (text == NULL || !split_quantity(u, text, &v, unit, sizeof unit)) {
        return jt_cfg_fail(n, err, "expected a number with a unit like the nominal's (%s%s)%s",
                           p->unit[0] != '\0' ? "" : "bare", p->unit,
                           delta ? ", or N % of the nominal" : "");
    }
    if (unit[0] == '\0' && p->unit[0] == '\0') {
        *out = v;
        return JT_OK;
    }
    if (p->unit[0] == '\0') {
        return jt_cfg_fail(n, err, "'%s' has a unit but the nominal of %s is a bare number: "
                           "give the nominal a unit", text, p->key);
    }
    if (unit[0] == '\0') {
        return jt_cfg_fail(n, err, "'%s' has no unit: give it one convertible to %s (the "
                           "nominal's)%s", text, p->unit, delta ? ", or N %" : "");
    }
    double zero = 0.0;
    jt_status st = jt_units_convert(u, v, unit, p->unit, out, NULL);
    st = st == JT_OK && delta ? jt_units_convert(u, 0.0, unit, p->unit, &zero, NULL) : st;
    if (st != JT_OK) {
        return jt_cfg_fail(n, err, "'%s' cannot be converted to %s, the nominal's unit", text,
                           p->unit);
    }
    *out -= zero;
    return JT_OK;
}

static jt_status read_sigma(const jt_cfg_node *pn, const jt_units *u, uq_param *p,
                            jt_error *err)
{
    const jt_cfg_node *n = jt_cfg_get(pn, "sigma");
    const char *text = jt_cfg_node_scalar(n);
    if (n == NULL) {
        return jt_cfg_fail(pn, err, "a normal distribution needs 'sigma' (a quantity, or N %% "
                           "of the nominal)");
    }
    size_t len = text != NULL ? strlen(text) : 0;
    jt_status st = JT_OK;
    if (len > 0 && text[len - 1] == '%') {
        char buf[64];
        double pct = 0.0;
        snprintf(buf, sizeof buf, "%.*s", (int)(len - 1), text);
        if (!jt_parse_number(jt_str_trim(buf), &pct) || !isfinite(pct)) {
            return jt_cfg_fail(n, err, "expected N %% of the nominal, found '%s'", text);
        }
        p->sigma = pct / 100.0 * fabs(p->nominal);
    } else {
        st = read_in_unit(pn, "sigma", u, p, true, &p->sigma, err);
    }
    if (st == JT_OK && !(p->sigma >= 0.0)) {
        return jt_cfg_fail(n, err, "expected a sigma >= 0, found '%s'", text);
    }
    return st;
}

static jt_status refuse(const jt_cfg_node *pn, const char *key, const char *why, jt_error *err)
{
    const jt_cfg_node *n = jt_cfg_get(pn, key);
    return n != NULL ? jt_cfg_fail(n, err, "%s", why) : JT_OK;
}

static jt_status read_normal(const jt_cfg_node *pn, const jt_units *u, uq_param *p,
                             jt_error *err)
{
    static const char why[] = "a normal distribution takes sigma (and truncate), not from/to";
    jt_status st = refuse(pn, "from", why, err);
    st = st == JT_OK ? refuse(pn, "to", why, err) : st;
    st = st == JT_OK ? read_sigma(pn, u, p, err) : st;
    st = st == JT_OK ? jt_cfg_double(pn, "truncate", false, &p->truncate, err) : st;
    if (st == JT_OK && jt_cfg_get(pn, "truncate") != NULL &&
        !(p->truncate > 0.0 && isfinite(p->truncate))) {
        return jt_cfg_fail(jt_cfg_get(pn, "truncate"), err,
                           "expected a truncation > 0, in sigmas (truncate: 3)");
    }
    return st;
}

static jt_status read_uniform(const jt_cfg_node *pn, const jt_units *u, uq_param *p,
                              jt_error *err)
{
    static const char why[] = "a uniform distribution takes from/to, not sigma or truncate";
    jt_status st = refuse(pn, "sigma", why, err);
    st = st == JT_OK ? refuse(pn, "truncate", why, err) : st;
    for (int i = 0; st == JT_OK && i < 2; i++) {
        const char *k = i == 0 ? "from" : "to";
        st = jt_cfg_get(pn, k) != NULL
                 ? read_in_unit(pn, k, u, p, false, i == 0 ? &p->from : &p->to, err)
                 : jt_cfg_fail(pn, err, "a uniform distribution needs 'from' and 'to' "
                               "(absolute values, from < to)");
    }
    if (st == JT_OK && !(p->from < p->to)) {
        return jt_cfg_fail(jt_cfg_get(pn, "to"), err, "expected to > from: from is '%s', "
                           "to is '%s'", jt_cfg_node_scalar(jt_cfg_get(pn, "from")),
                           jt_cfg_node_scalar(jt_cfg_get(pn, "to")));
    }
    return st;
}

static jt_status read_param(const jt_cfg_node *pn, const jt_cfg_node *root, const jt_units *u,
                            uq_param *p, jt_error *err)
{
    static const char *const keys[] = {"key", "distribution", "sigma", "truncate", "from",
                                       "to", "group", NULL};
    static const char *const dists[] = {"normal", "uniform", NULL};
    int d = 0;
    jt_status st = jt_cfg_check_keys(pn, keys, err);
    st = st == JT_OK ? read_key(pn, root, u, p, err) : st;
    st = st == JT_OK ? jt_cfg_enum(pn, "distribution", true, dists, &d, err) : st;
    p->dist = d == 0 ? UQ_NORMAL : UQ_UNIFORM;
    if (st == JT_OK) {
        st = p->dist == UQ_NORMAL ? read_normal(pn, u, p, err) : read_uniform(pn, u, p, err);
    }
    return st;
}

/* ---- groups and the correlation ---------------------------------------------------------- */

/* Each parameter's dimension: one per group, one per parameter outside groups. */
static jt_status assign_dims(jt_uq_spec *s, const jt_cfg_node *list, jt_error *err)
{
    const char *names[UQ_MAX_PARAMS];
    s->dims = 0;
    for (int i = 0; i < s->n; i++) {
        const jt_cfg_node *pn = jt_cfg_at(list, i);
        const char *g = NULL;
        jt_status st = jt_cfg_string(pn, "group", false, &g, err);
        if (st != JT_OK) {
            return st;
        }
        if (g != NULL && s->correlated) {
            return jt_cfg_fail(jt_cfg_get(pn, "group"), err, "give either a correlation "
                               "matrix or groups, not both (a group is a correlation of 1)");
        }
        s->p[i].dim = -1;
        for (int j = 0; g != NULL && j < i; j++) {
            s->p[i].dim = names[j] != NULL && strcmp(names[j], g) == 0 ? s->p[j].dim
                                                                        : s->p[i].dim;
        }
        names[i] = g;
        s->p[i].dim = s->p[i].dim >= 0 ? s->p[i].dim : s->dims++;
    }
    return JT_OK;
}

static jt_status read_row(const jt_cfg_node *row, int n, double *r, jt_error *err)
{
    if (jt_cfg_node_kind(row) != JT_CFG_SEQ || jt_cfg_size(row) != n) {
        return jt_cfg_fail(row, err, "expected a row of %d numbers, one per parameter", n);
    }
    for (int j = 0; j < n; j++) {
        const jt_cfg_node *e = jt_cfg_at(row, j);
        if (!jt_parse_number(jt_cfg_node_scalar(e), &r[j]) || !(fabs(r[j]) <= 1.0)) {
            return jt_cfg_fail(e, err, "expected a correlation coefficient in [-1, 1]");
        }
    }
    return JT_OK;
}

static jt_status check_matrix(const jt_cfg_node *c, const double *r, int n, jt_error *err)
{
    for (int i = 0; i < n; i++) {
        const jt_cfg_node *row = jt_cfg_at(c, i);
        if (r[i * n + i] != 1.0) {
            return jt_cfg_fail(jt_cfg_at(row, i), err, "a correlation matrix has 1 on its "
                               "diagonal: found %g at [%d][%d]", r[i * n + i], i, i);
        }
        for (int j = 0; j < i; j++) {
            if (r[i * n + j] != r[j * n + i]) {
                return jt_cfg_fail(jt_cfg_at(row, j), err, "the matrix is not symmetric: "
                                   "[%d][%d] = %g but [%d][%d] = %g", i, j,
                                   r[i * n + j], j, i, r[j * n + i]);
            }
        }
    }
    return JT_OK;
}

static jt_status read_correlation(const jt_cfg_node *c, jt_uq_spec *s, jt_error *err)
{
    int n = s->n;
    if (jt_cfg_node_kind(c) != JT_CFG_SEQ || jt_cfg_size(c) != n) {
        return jt_cfg_fail(c, err, "expected a %d x %d correlation matrix (a list of %d rows, "
                           "in the parameters' order)", n, n, n);
    }
    double *r = calloc((size_t)n * (size_t)n * 2, sizeof *r);
    if (r == NULL) {
        return jt_cfg_fail(c, err, "no memory");
    }
    jt_status st = JT_OK;
    for (int i = 0; st == JT_OK && i < n; i++) {
        st = read_row(jt_cfg_at(c, i), n, &r[i * n], err);
    }
    st = st == JT_OK ? check_matrix(c, r, n, err) : st;
    double *a = r + (size_t)n * (size_t)n;
    if (st == JT_OK) {
        memcpy(a, r, (size_t)n * (size_t)n * sizeof *a);
        lapack_int info = LAPACKE_dpotrf(LAPACK_ROW_MAJOR, 'L', n, a, n);
        /* LAPACK says whether it is definite; the factor used is our own, the same bits on
         * every machine (OpenBLAS picks its kernels by processor) */
        if (info != 0 || !uq_cholesky(r, n, s->chol)) {
            st = jt_cfg_fail(c, err, "the correlation matrix is not positive definite "
                             "(leading minor %d): the coefficients contradict each other",
                             info > 0 ? (int)info : n);
        }
    }
    free(r);
    s->correlated = st == JT_OK;
    return st;
}

/* ---- the section ------------------------------------------------------------------------- */

static jt_status read_params(const jt_cfg_node *list, const jt_cfg_node *root,
                             const jt_units *u, jt_uq_spec *s, jt_error *err)
{
    if (list == NULL || jt_cfg_node_kind(list) != JT_CFG_SEQ || jt_cfg_size(list) < 1 ||
        jt_cfg_size(list) > UQ_MAX_PARAMS) {
        return jt_cfg_fail(list, err, "expected a list of 1 to %d parameters, each {key, "
                           "distribution, ...}", UQ_MAX_PARAMS);
    }
    s->n = jt_cfg_size(list);
    for (int i = 0; i < s->n; i++) {
        const jt_cfg_node *pn = jt_cfg_at(list, i);
        jt_status st = read_param(pn, root, u, &s->p[i], err);
        for (int j = 0; st == JT_OK && j < i; j++) {
            if (strcmp(s->p[j].key, s->p[i].key) == 0) {
                const jt_cfg_node *first = jt_cfg_get(jt_cfg_at(list, j), "key");
                st = jt_cfg_fail(jt_cfg_get(pn, "key"), err, "'%s' is named twice (first at "
                                 "line %d): give each key once", s->p[i].key,
                                 jt_cfg_node_line(first));
            }
        }
        if (st != JT_OK) {
            return st;
        }
    }
    return JT_OK;
}

static jt_status read_counts(const jt_cfg_node *sec, jt_uq_spec *s, jt_error *err)
{
    int seed = 1;
    jt_status st = jt_cfg_int(sec, "samples", true, &s->samples, err);
    if (st == JT_OK && (s->samples < 1 || s->samples > (1 << 24))) {
        return jt_cfg_fail(jt_cfg_get(sec, "samples"), err, "expected 1 to %d samples per "
                           "flight state, found %d", 1 << 24, s->samples);
    }
    st = st == JT_OK ? jt_cfg_int(sec, "seed", false, &seed, err) : st;
    if (st == JT_OK && seed < 0) {
        return jt_cfg_fail(jt_cfg_get(sec, "seed"), err, "expected a seed >= 0");
    }
    s->seed = (uint64_t)seed;
    static const char *const where[] = {"envelope", "states", NULL};
    int k = 0;
    st = st == JT_OK ? jt_cfg_enum(sec, "sensitivity", false, where, &k, err) : st;
    s->per_state_sensitivity = k == 1;
    return st;
}

jt_status jt_uq_parse(const jt_cfg_node *section, const jt_cfg_node *root, const jt_units *u,
                      jt_uq_spec **out, jt_error *err)
{
    static const char *const keys[] = {"samples",     "seed",        "parameters",
                                       "correlation", "sensitivity", NULL};
    *out = NULL;
    if (section == NULL) {
        return JT_OK;
    }
    jt_uq_spec *s = calloc(1, sizeof *s);
    if (s == NULL) {
        return jt_cfg_fail(section, err, "no memory");
    }
    jt_status st = jt_cfg_check_keys(section, keys, err);
    st = st == JT_OK ? read_counts(section, s, err) : st;
    const jt_cfg_node *list = jt_cfg_get(section, "parameters");
    if (st == JT_OK && list == NULL) {
        st = jt_cfg_fail(section, err, "missing 'parameters': the list of {key, "
                         "distribution, ...} to vary");
    }
    st = st == JT_OK ? read_params(list, root, u, s, err) : st;
    const jt_cfg_node *c = jt_cfg_get(section, "correlation");
    st = st == JT_OK && c != NULL ? read_correlation(c, s, err) : st;
    st = st == JT_OK ? assign_dims(s, list, err) : st;
    if (st != JT_OK) {
        free(s);
        return st;
    }
    *out = s;
    return JT_OK;
}

void jt_uq_destroy(jt_uq_spec *s) { free(s); }

int jt_uq_samples(const jt_uq_spec *s) { return s != NULL ? s->samples : 0; }
int jt_uq_parameters(const jt_uq_spec *s) { return s != NULL ? s->n : 0; }

const char *jt_uq_key(const jt_uq_spec *s, int i)
{
    return s != NULL && i >= 0 && i < s->n ? s->p[i].key : NULL;
}

const char *jt_uq_unit(const jt_uq_spec *s, int i)
{
    return s != NULL && i >= 0 && i < s->n ? s->p[i].unit : NULL;
}

double jt_uq_nominal(const jt_uq_spec *s, int i)
{
    return s != NULL && i >= 0 && i < s->n ? s->p[i].nominal : NAN;
}

uint64_t jt_uq_seed(const jt_uq_spec *s) { return s != NULL ? s->seed : 0; }

bool jt_uq_per_state_sensitivity(const jt_uq_spec *s)
{
    return s != NULL && s->per_state_sensitivity;
}

/* One line of JSON: what parameter i's draws are, in its unit. */
void jt_uq_describe(const jt_uq_spec *s, int i, char *out, size_t size)
{
    if (s == NULL || i < 0 || i >= s->n) {
        snprintf(out, size, "{}");
        return;
    }
    const uq_param *p = &s->p[i];
    char a[40], b[40], t[40];
    if (p->dist == UQ_UNIFORM) {
        snprintf(out, size, "{\"distribution\": \"uniform\", \"from\": %s, \"to\": %s}",
                 jt_format_exact(p->from, a, sizeof a), jt_format_exact(p->to, b, sizeof b));
        return;
    }
    snprintf(out, size, "{\"distribution\": \"normal\", \"sigma\": %s, \"truncate\": %s}",
             jt_format_exact(p->sigma, a, sizeof a),
             p->truncate > 0 ? jt_format_exact(p->truncate, t, sizeof t) : "null");
    (void)b;
}
