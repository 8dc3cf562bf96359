/* Samples given directly as a plain CSV, one row per case.
 *
 * Design: columns are found by their names in the (required) header: alpha_deg, beta_deg, then
 * either the coefficients CX CY CZ Cl Cm Cn (store axes, about the reference point, taken as
 * given) or the forces Fx Fy Fz Mx My Mz (CFD axes). Names are case-sensitive because "Cl" (roll
 * moment) and "CL" (lift) differ. Force rows are turned into coefficients by the same code as
 * CFD histories: each is a one-row jt_history passed to jt_history_to_coefficients, so a force
 * CSV and a CFD case give the same numbers. A header with both sets is ambiguous and refused.
 * '#' lines and blank lines are skipped; an optional "case" column names the samples, which are
 * otherwise named "file:line". */
#include "jettison/polar.h"

#include "core/util.h"

#include <string.h>

enum { MAX_FIELDS = 256 };

static const char *const coef_cols[JT_NCOEF] = {"CX", "CY", "CZ", "Cl", "Cm", "Cn"};
static const char *const force_cols[JT_NCOEF] = {"Fx", "Fy", "Fz", "Mx", "My", "Mz"};

typedef struct csv_cols {
    int n;
    int alpha, beta, name;
    int val[JT_NCOEF];
    bool forces;
} csv_cols;

typedef struct csv_ctx {
    const char *path;
    const jt_transform *tr;
    jt_samples *out;
} csv_ctx;

/* Finds the six columns of set; returns how many were found, first missing in *missing. */
static int find_set(char **names, int n, const char *const set[JT_NCOEF], int col[JT_NCOEF],
                    const char **missing)
{
    int found = 0;
    *missing = NULL;
    for (int k = 0; k < JT_NCOEF; k++) {
        col[k] = jt_csv_column(names, n, set[k]);
        found += col[k] >= 0;
        if (col[k] < 0 && *missing == NULL) {
            *missing = set[k];
        }
    }
    return found;
}

static jt_status read_header(char *line, csv_cols *c, const csv_ctx *x, int ln, jt_error *err)
{
    char *names[MAX_FIELDS];
    int fc[JT_NCOEF];
    const char *miss_c, *miss_f;
    c->n = jt_csv_split(line, names, MAX_FIELDS);
    if (c->n < 0) {
        return jt_fail(err, JT_ERR_FORMAT, x->path, ln, "", "more than %d columns", MAX_FIELDS);
    }
    c->alpha = jt_csv_column(names, c->n, "alpha_deg");
    c->beta = jt_csv_column(names, c->n, "beta_deg");
    /* "alpha"/"beta" are common spellings of the same columns (still degrees) */
    c->alpha = c->alpha >= 0 ? c->alpha : jt_csv_column(names, c->n, "alpha");
    c->beta = c->beta >= 0 ? c->beta : jt_csv_column(names, c->n, "beta");
    c->name = jt_csv_column(names, c->n, "case");
    if (c->alpha < 0 || c->beta < 0) {
        return jt_fail(err, JT_ERR_FORMAT, x->path, ln, c->alpha < 0 ? "alpha_deg" : "beta_deg",
                       "header needs alpha_deg and beta_deg columns");
    }
    int nc = find_set(names, c->n, coef_cols, c->val, &miss_c);
    int nf = find_set(names, c->n, force_cols, fc, &miss_f);
    if (nc == JT_NCOEF && nf == JT_NCOEF) {
        return jt_fail(err, JT_ERR_FORMAT, x->path, ln, "",
                       "header has both CX..Cn and Fx..Mz columns: give one set");
    }
    if (nc != JT_NCOEF && nf != JT_NCOEF) {
        return jt_fail(err, JT_ERR_FORMAT, x->path, ln, nf > nc ? miss_f : miss_c,
                       "header has no '%s' column: expected CX,CY,CZ,Cl,Cm,Cn or "
                       "Fx,Fy,Fz,Mx,My,Mz",
                       nf > nc ? miss_f : miss_c);
    }
    c->forces = nf == JT_NCOEF;
    if (c->forces) {
        memcpy(c->val, fc, sizeof fc);
    }
    return JT_OK;
}

static jt_status number(char **f, int col, const char *name, double *v, const char *path, int ln,
                        jt_error *err)
{
    if (!jt_parse_double(f[col], v) || !isfinite(*v)) {
        return jt_fail_col(err, JT_ERR_FORMAT, path, ln, col + 1, name,
                           "'%.40s' is not a finite number", f[col]);
    }
    return JT_OK;
}

/* Forces and moments (CFD axes) into store-axis coefficients through a one-row history. */
static jt_status to_coefficients(double y[6], const csv_ctx *x, int ln, jt_error *err)
{
    if (x->tr == NULL) {
        return jt_fail(err, JT_ERR_USAGE, x->path, ln, "", "force columns need a transform");
    }
    double t[1] = {0.0};
    double rows[1][6];
    char file[512];
    char *files[1] = {file};
    snprintf(file, sizeof file, "%s", x->path);
    memcpy(rows[0], y, sizeof rows[0]);
    jt_history h;
    memset(&h, 0, sizeof h);
    h.n = 1;
    h.t = t;
    h.y = rows;
    h.n_files = 1;
    h.files = files;
    jt_status st = jt_history_to_coefficients(&h, x->tr, err);
    if (st != JT_OK) {
        return jt_error_locate(err, x->path, ln, "");
    }
    memcpy(y, rows[0], sizeof rows[0]);
    return JT_OK;
}

static jt_status check_angles(const jt_sample *s, const csv_cols *c, const char *path, int ln,
                              jt_error *err)
{
    if (s->alpha_deg < -90 || s->alpha_deg > 90) {
        return jt_fail_col(err, JT_ERR_INPUT, path, ln, c->alpha + 1, "alpha_deg",
                           "%g is outside [-90, 90] degrees", s->alpha_deg);
    }
    if (s->beta_deg < -180 || s->beta_deg > 180) {
        return jt_fail_col(err, JT_ERR_INPUT, path, ln, c->beta + 1, "beta_deg",
                           "%g is outside [-180, 180] degrees", s->beta_deg);
    }
    return JT_OK;
}

static jt_status read_row(char *line, const csv_cols *c, const csv_ctx *x, int ln,
                          jt_error *err)
{
    char *f[MAX_FIELDS];
    jt_sample s;
    double y[6];
    memset(&s, 0, sizeof s);
    if (jt_csv_split(line, f, MAX_FIELDS) != c->n) {
        return jt_fail(err, JT_ERR_FORMAT, x->path, ln, "",
                       "expected %d comma-separated columns as in the header", c->n);
    }
    const char *const *set = c->forces ? force_cols : coef_cols;
    jt_status st = number(f, c->alpha, "alpha_deg", &s.alpha_deg, x->path, ln, err);
    st = st == JT_OK ? number(f, c->beta, "beta_deg", &s.beta_deg, x->path, ln, err) : st;
    for (int k = 0; st == JT_OK && k < JT_NCOEF; k++) {
        st = number(f, c->val[k], set[k], &y[k], x->path, ln, err);
    }
    st = st == JT_OK ? check_angles(&s, c, x->path, ln, err) : st;
    if (st == JT_OK && c->forces) {
        st = to_coefficients(y, x, ln, err);
    }
    if (st != JT_OK) {
        return st;
    }
    memcpy(s.c, y, sizeof s.c);
    s.converged = true;
    if (c->name >= 0 && f[c->name][0] != '\0') {
        snprintf(s.name, sizeof s.name, "%s", f[c->name]);
    } else {
        snprintf(s.name, sizeof s.name, "%s:%d", x->path, ln);
    }
    return jt_samples_push(x->out, &s, err);
}

jt_status jt_samples_read_csv(const char *path, const jt_transform *tr, jt_samples *out,
                              jt_error *err)
{
    jt_text t;
    jt_status st = jt_text_read(path, 0, &t, err);
    if (st != JT_OK) {
        return st;
    }
    csv_ctx x = {path, tr, out};
    int n0 = out->n; /* on failure the samples of this file are taken back */
    csv_cols c;
    memset(&c, 0, sizeof c);
    int rows = 0;
    char *line;
    while (st == JT_OK && (line = jt_text_next_line(&t, NULL)) != NULL) {
        char *s = jt_str_trim(line);
        if (s[0] == '\0' || s[0] == '#') {
            continue;
        }
        st = c.n == 0 ? read_header(s, &c, &x, t.line, err) : read_row(s, &c, &x, t.line, err);
        rows += c.n != 0;
    }
    jt_text_free(&t);
    if (st == JT_OK && rows <= 1) {
        st = jt_fail(err, JT_ERR_INPUT, path, 0, "",
                     c.n == 0 ? "empty: expected a header and one row per case"
                              : "no rows after the header");
    }
    st = st == JT_OK ? jt_samples_add_input(out, path, err) : st;
    if (st != JT_OK) {
        out->n = n0;
    }
    return st;
}
