/* Reader of SU2 history*.csv files.
 *
 * Design: the header names the columns (quoted, padded: split at ',' and trim spaces and
 * quotes); rows are matched to it by count. Body-axis coefficients CFx CFy CFz CMx CMy CMz are
 * taken as written. Otherwise the wind-axis CD, CSF, CL are turned back into body axes with
 * SU2's own relations (CSolver/CFlowOutput in the SU2 source), whose 3x3 matrix R with rows
 *   D = ( cos a cos b,  sin b,  sin a cos b)
 *   S = (-sin b cos a,  cos b, -sin b sin a)
 *   L = (-sin a,        0,      cos a)
 * is a rotation, so CF = R^T (CD, CSF, CL). The angles come from AOA / SIDESLIP_ANGLE columns
 * when the history has them, else from the case's *.cfg (AOA= required there; SIDESLIP_ANGLE=
 * defaults to 0 as in SU2). CMx CMy CMz are body-axis in SU2 in both cases. The first *.cfg
 * of the case folder (by name) also gives REF_AREA, REF_LENGTH and REF_ORIGIN_MOMENT_X/Y/Z, the
 * reference values the coefficients were made with, so that they can be rescaled to the
 * polar's and their moments moved to the store's reference point. */
#define _POSIX_C_SOURCE 200809L
#include "polar/history_impl.h"

#include "core/util.h"

#include <dirent.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_COLS = JT_MAX_COLUMNS, MAX_CFG = 32 };
enum { C_TIME, C_FX, C_FY, C_FZ, C_MX, C_MY, C_MZ, C_CD, C_CSF, C_CL, C_AOA, C_BETA, N_WANT };
static const char *const want_name[N_WANT] = {"", "CFx", "CFy", "CFz", "CMx", "CMy",
                                             "CMz", "CD", "CSF", "CL", "AOA", "SIDESLIP_ANGLE"};

typedef struct su2_layout {
    char *names[MAX_COLS];
    int n_names;
    int col[N_WANT]; /* -1 when absent */
    bool body;       /* CFx CFy CFz present */
    bool fixed_angles;
    double aoa, beta; /* deg, when fixed_angles */
} su2_layout;

static int find_col(const su2_layout *l, const char *name)
{
    for (int i = 0; i < l->n_names; i++) {
        if (strcmp(l->names[i], name) == 0) {
            return i;
        }
    }
    return -1;
}

static jt_status su2_header(char *line, su2_layout *l, const char *path, int ln, jt_error *err)
{
    l->n_names = jt_csv_split(line, l->names, MAX_COLS);
    if (l->n_names < 0) {
        return jt_fail(err, JT_ERR_FORMAT, path, ln, "", "more than %d columns", MAX_COLS);
    }
    static const char *const time_names[3] = {"Time_Iter", "Inner_Iter", "Outer_Iter"};
    l->col[C_TIME] = -1;
    for (int i = 0; i < 3 && l->col[C_TIME] < 0; i++) {
        l->col[C_TIME] = find_col(l, time_names[i]);
    }
    for (int k = 1; k < N_WANT; k++) {
        l->col[k] = find_col(l, want_name[k]);
    }
    if (l->col[C_TIME] < 0) {
        return jt_fail(err, JT_ERR_FORMAT, path, ln, "Inner_Iter",
                       "header has no Time_Iter, Inner_Iter or Outer_Iter column");
    }
    l->body = l->col[C_FX] >= 0 && l->col[C_FY] >= 0 && l->col[C_FZ] >= 0;
    if (!l->body && (l->col[C_CD] < 0 || l->col[C_CL] < 0 || l->col[C_CSF] < 0)) {
        return jt_fail(err, JT_ERR_FORMAT, path, ln, "CFx",
                       "header has neither CFx, CFy, CFz nor CD, CL, CSF columns");
    }
    return JT_OK;
}

/* ---- angles from the case's .cfg --------------------------------------------------------- */

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* What Jettison takes from a case's SU2 configuration. */
typedef struct su2_cfg {
    char path[1024];  /* the .cfg read; "" when the case has none */
    bool has_aoa;
    double aoa, beta; /* deg; SIDESLIP_ANGLE defaults to 0 as in SU2 */
    double area, length; /* REF_AREA, REF_LENGTH; 0 = not given (SU2: 0 area = computed) */
    bool has_origin;
    jt_vec3 origin;   /* REF_ORIGIN_MOMENT_X/Y/Z: the moment reference point (grid axes, m) */
} su2_cfg;

static double *cfg_slot(su2_cfg *c, const char *key, bool *is_origin)
{
    static const char *const origin_keys[3] = {"REF_ORIGIN_MOMENT_X", "REF_ORIGIN_MOMENT_Y",
                                               "REF_ORIGIN_MOMENT_Z"};
    *is_origin = false;
    for (int k = 0; k < 3; k++) {
        if (strcmp(key, origin_keys[k]) == 0) {
            *is_origin = true;
            return k == 0 ? &c->origin.x : (k == 1 ? &c->origin.y : &c->origin.z);
        }
    }
    return strcmp(key, "AOA") == 0              ? &c->aoa
           : strcmp(key, "SIDESLIP_ANGLE") == 0 ? &c->beta
           : strcmp(key, "REF_AREA") == 0       ? &c->area
           : strcmp(key, "REF_LENGTH") == 0     ? &c->length
                                                : NULL;
}

/* The keys above from one cfg file ('%' starts a comment, KEY= VALUE lines). */
static jt_status cfg_read(const char *path, su2_cfg *c, jt_error *err)
{
    jt_text t;
    jt_status st = jt_text_read(path, 0, &t, err);
    char *line;
    snprintf(c->path, sizeof c->path, "%s", path);
    while (st == JT_OK && (line = jt_text_next_line(&t, NULL)) != NULL) {
        char *pct = strchr(line, '%'), *eq = strchr(line, '=');
        if (pct != NULL) {
            *pct = '\0';
        }
        if (eq == NULL || (pct != NULL && eq > pct)) {
            continue;
        }
        *eq = '\0';
        char *key = jt_str_trim(line), *val = jt_str_trim(eq + 1);
        bool is_origin;
        double *dst = cfg_slot(c, key, &is_origin);
        if (dst != NULL && (!jt_parse_double(val, dst) || !isfinite(*dst))) {
            st = jt_fail(err, JT_ERR_FORMAT, path, t.line, key,
                         "expected a finite number, found '%.40s'", val);
        }
        c->has_aoa = c->has_aoa || dst == &c->aoa;
        c->has_origin = c->has_origin || is_origin;
    }
    jt_text_free(&t);
    return st;
}

/* Lists *.cfg of dir (sorted) into names (malloc'd); returns the count. */
static int cfg_list(const char *dir, char **names)
{
    DIR *d = opendir(dir);
    int n = 0;
    if (d == NULL) {
        return 0;
    }
    struct dirent *e;
    while (n < MAX_CFG && (e = readdir(d)) != NULL) {
        if (jt_str_ends_with(e->d_name, ".cfg") && e->d_name[0] != '.') {
            size_t len = strlen(e->d_name) + 1;
            names[n] = malloc(len);
            if (names[n] != NULL) {
                memcpy(names[n++], e->d_name, len);
            }
        }
    }
    closedir(d);
    qsort(names, (size_t)n, sizeof *names, cmp_str);
    return n;
}

/* The first *.cfg (by name) beside the history, if any. */
static jt_status cfg_find(const char *hist_path, su2_cfg *c, int *n_found, jt_error *err)
{
    char dir[512], *names[MAX_CFG];
    jt_path_dirname(hist_path, dir, sizeof dir);
    int n = cfg_list(dir, names);
    jt_status st = JT_OK;
    memset(c, 0, sizeof *c);
    for (int i = 0; i < n; i++) {
        char path[1024];
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        if (st == JT_OK && i == 0) {
            st = cfg_read(path, c, err);
        }
        free(names[i]);
    }
    *n_found = n;
    return st;
}

/* ---- rows ------------------------------------------------------------------------------------- */

/* Wind-axis (CD, CSF, CL) into body axes: R^T applied (see the note atop). */
static jt_vec3 wind_to_body(double cd, double csf, double cl, double a_deg, double b_deg)
{
    double ca = jt_cosd(a_deg), sa = jt_sind(a_deg), cb = jt_cosd(b_deg), sb = jt_sind(b_deg);
    return jt_vec3_make(ca * cb * cd - sb * ca * csf - sa * cl, sb * cd + cb * csf,
                        sa * cb * cd - sb * sa * csf + ca * cl);
}

/* The value of wanted column k, or 0 when absent. */
static jt_status field(char **tok, const su2_layout *l, int k, double *v, const char *path,
                       int ln, jt_error *err)
{
    int c = l->col[k];
    *v = 0.0;
    if (c < 0) {
        return JT_OK;
    }
    if (!jt_parse_double(tok[c], v)) {
        return jt_fail_col(err, JT_ERR_FORMAT, path, ln, c + 1, l->names[c],
                           "'%.40s' is not a number", tok[c]);
    }
    if (!isfinite(*v)) {
        return jt_fail_col(err, JT_ERR_INPUT, path, ln, c + 1, l->names[c],
                           "value is %s: expected a finite number (diverged run?)", tok[c]);
    }
    return JT_OK;
}

static jt_status su2_row(char *line, const su2_layout *l, jt_history *out, int *cap,
                         const char *path, int ln, jt_error *err)
{
    char *tok[MAX_COLS];
    double v[N_WANT];
    int n = jt_csv_split(line, tok, MAX_COLS);
    if (n != l->n_names) {
        return jt_fail(err, JT_ERR_FORMAT, path, ln, "",
                       "expected %d comma-separated columns as in the header, found %d",
                       l->n_names, n);
    }
    jt_status st = JT_OK;
    for (int k = 0; st == JT_OK && k < N_WANT; k++) {
        st = field(tok, l, k, &v[k], path, ln, err);
    }
    if (st != JT_OK) {
        return st;
    }
    jt_vec3 cf = jt_vec3_make(v[C_FX], v[C_FY], v[C_FZ]);
    if (!l->body) {
        double a = l->fixed_angles ? l->aoa : v[C_AOA];
        double b = l->fixed_angles ? l->beta : v[C_BETA];
        cf = wind_to_body(v[C_CD], v[C_CSF], v[C_CL], a, b);
    }
    double y[6] = {cf.x, cf.y, cf.z, v[C_MX], v[C_MY], v[C_MZ]};
    return jt_history_push_row(out, cap, v[C_TIME], y, err);
}

static jt_status su2_layout_done(su2_layout *l, const su2_cfg *cfg, int n_cfg,
                                 const jt_sink *sink, jt_history *out, const char *path,
                                 jt_error *err)
{
    if (l->col[C_MX] < 0 || l->col[C_MY] < 0 || l->col[C_MZ] < 0) {
        out->partial = true;
        jt_warn(sink, path, 0, "CMx", "no CMx, CMy or CMz column: missing moments set to 0");
    }
    if (!l->body && l->col[C_AOA] < 0) {
        if (!cfg->has_aoa) {
            char dir[512];
            jt_path_dirname(path, dir, sizeof dir);
            return jt_fail(err, JT_ERR_INPUT, path, 0, "AOA",
                           "CD/CL/CSF need the inflow angles: no AOA column in this file and no "
                           "'AOA=' in the first *.cfg of %s (%d found)",
                           dir, n_cfg);
        }
        l->aoa = cfg->aoa;
        l->beta = cfg->beta;
        l->fixed_angles = true;
    }
    return JT_OK;
}

/* SU2's reference values, so that its coefficients can be rescaled and their moments moved. */
static jt_status apply_cfg(const su2_cfg *cfg, jt_history *out, jt_error *err)
{
    if (cfg->path[0] == '\0') {
        return JT_OK;
    }
    out->cfd_area = cfg->area > 0 ? cfg->area : 0.0;
    out->cfd_length = cfg->length > 0 ? cfg->length : 0.0;
    out->has_cofr = cfg->has_origin;
    out->cofr_cfd = cfg->origin;
    return jt_history_add_file(out, cfg->path, err);
}

jt_status jt_import_su2(const char *path, const jt_sink *sink, jt_history *out, jt_error *err)
{
    memset(out, 0, sizeof *out);
    jt_text t;
    jt_status st = jt_cfd_text_read(path, &t, err);
    if (st != JT_OK) {
        return st;
    }
    su2_layout *l = calloc(1, sizeof *l);
    if (l == NULL) {
        jt_text_free(&t);
        return jt_fail(err, JT_ERR_NOMEM, path, 0, "", "out of memory");
    }
    int cap = 0, n_cfg = 0;
    su2_cfg cfg;
    st = cfg_find(path, &cfg, &n_cfg, err);
    char *line;
    while (st == JT_OK && (line = jt_text_next_line(&t, NULL)) != NULL) {
        char *s = jt_str_trim(line);
        if (s[0] == '\0' || s[0] == '#') {
            continue;
        }
        if (l->n_names == 0) {
            st = su2_header(s, l, path, t.line, err);
            st = st == JT_OK ? su2_layout_done(l, &cfg, n_cfg, sink, out, path, err) : st;
        } else {
            st = su2_row(s, l, out, &cap, path, t.line, err);
        }
    }
    jt_text_free(&t);
    free(l);
    out->coeffs = true;
    st = st == JT_OK ? jt_history_add_file(out, path, err) : st;
    return st == JT_OK ? apply_cfg(&cfg, out, err) : st;
}
