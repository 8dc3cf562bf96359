/* Readers of OpenFOAM force output, one file (or force/moment pair) at a time.
 *
 * Design: every layout is read the same way -- '#' lines are header, data rows are split at
 * white space and parentheses -- and differs only in where the numbers sit:
 *  - openfoam.com force.dat/moment.dat: v1612-v2112 write "(total) (pressure) (viscous)" groups,
 *    v2206+ the same numbers without parentheses; both name the columns in the "# Time" header
 *    (total_x ...), so columns are found by name and either version reads the same.
 *  - openfoam.org forces.dat: "((Fp) (Fv) [(Fpor)]) ((Mp) (Mv) [(Mpor)])", no total; v5-8 always
 *    write three vectors per group, v9+ two unless porosity is on. The count is taken from the
 *    first row (1 + 6k numbers, k = 2 or 3) and every row must agree.
 *  - coefficient.dat (openfoam.com) / forceCoeffs.dat (openfoam.org): header "key : value" lines
 *    give the directions; columns by name. Each row becomes CFD-axis coefficients
 *    CF = Cd dragDir + Cs sideDir + Cl liftDir, CM = CmRoll rollAxis + CmPitch pitchAxis +
 *    CmYaw yawAxis; a coefficient that is not written (openfoam.org has no Cs, CmRoll, CmYaw) is
 *    0 and the history is flagged partial.
 * Every value must be a finite number; errors give file, line and column name. */
#include "polar/history_impl.h"

#include "core/util.h"

#include <stdlib.h>
#include <string.h>

enum { MAX_TOK = JT_MAX_COLUMNS };
static const char *const SEP_PAREN = " \t()";
static const char *const SEP_SPACE = " \t";

/* ---- shared row and header helpers -------------------------------------------------------- */

static int count_char(const char *s, char c)
{
    int n = 0;
    for (; *s != '\0'; s++) {
        n += *s == c;
    }
    return n;
}

/* Parses every token of a row into vals (finite numbers only). */
static jt_status parse_numbers(char **tok, int n, double *vals, char *const *names, int n_names,
                               const char *path, int line, jt_error *err)
{
    for (int i = 0; i < n; i++) {
        char fallback[32];
        snprintf(fallback, sizeof fallback, "column %d", i + 1);
        /* cppcheck-suppress nullPointer ; names is read only below n_names, 0 when it is NULL */
        const char *col = i < n_names ? names[i] : fallback;
        if (!jt_parse_double(tok[i], &vals[i])) {
            return jt_fail_col(err, JT_ERR_FORMAT, path, line, i + 1, col,
                               "'%.40s' is not a number", tok[i]);
        }
        if (!isfinite(vals[i])) {
            return jt_fail_col(err, JT_ERR_INPUT, path, line, i + 1, col,
                               "value is %s: expected a finite number (diverged run?)", tok[i]);
        }
    }
    return JT_OK;
}

/* "( x y z )" or "x" after the ':' of a header line into v (n = 3 or 1). */
static bool parse_header_value(char *text, double *v, int n)
{
    char *tok[4];
    int k = jt_split_tokens(text, SEP_PAREN, tok, 4);
    if (k != n) {
        return false;
    }
    for (int i = 0; i < n; i++) {
        if (!jt_parse_double(tok[i], &v[i]) || !isfinite(v[i])) {
            return false;
        }
    }
    return true;
}

/* Splits a '#' line into key and value at ':'; false when it has none. */
static bool header_key_value(char *line, char **key, char **value)
{
    char *colon = strchr(line, ':');
    if (colon == NULL) {
        return false;
    }
    *colon = '\0';
    *key = jt_str_trim(line + 1);
    *value = colon + 1;
    return true;
}

/* Reads "# CofR : (x y z)" into cofr. */
static jt_status header_cofr(char *line, bool *has, jt_vec3 *cofr, const char *path, int ln,
                             jt_error *err)
{
    char *key, *value;
    if (!header_key_value(line, &key, &value) || strcmp(key, "CofR") != 0) {
        return JT_OK;
    }
    double v[3];
    if (!parse_header_value(value, v, 3)) {
        return jt_fail(err, JT_ERR_FORMAT, path, ln, "CofR", "expected '(x y z)' after 'CofR :'");
    }
    *cofr = jt_vec3_make(v[0], v[1], v[2]);
    *has = true;
    return JT_OK;
}

/* The "# Time ..." column header split by seps into names (first name "Time"); 0 if not it. */
static int header_columns(char *line, const char *seps, char **names)
{
    char *body = line + 1;
    body += strspn(body, " \t");
    if (strncmp(body, "Time", 4) != 0 || (body[4] != ' ' && body[4] != '\t')) {
        return 0;
    }
    int n = jt_split_tokens(body, seps, names, MAX_TOK);
    return n < 0 ? 0 : n;
}

static int find_name(char **names, int n, const char *want)
{
    for (int i = 0; i < n; i++) {
        if (strcmp(names[i], want) == 0) {
            return i;
        }
    }
    return -1;
}

/* ---- openfoam.com force.dat / moment.dat ------------------------------------------------------ */

typedef struct vec_file { /* one vector per row */
    int n, cap;
    double *t;
    jt_vec3 *v;
    int *line;
    bool has_cofr;
    jt_vec3 cofr;
} vec_file;

static void vec_file_free(vec_file *f)
{
    free(f->t);
    free(f->v);
    free(f->line);
}

static jt_status vec_file_push(vec_file *f, double t, jt_vec3 v, int line, jt_error *err)
{
    if (f->n >= f->cap) {
        int c1 = f->cap, c2 = f->cap, c3 = f->cap;
        void *pt = f->t, *pv = f->v, *pl = f->line;
        jt_status st = jt_grow(&pt, &c1, f->n + 1, sizeof *f->t, err);
        f->t = pt;
        if (st == JT_OK) {
            st = jt_grow(&pv, &c2, f->n + 1, sizeof *f->v, err);
            f->v = pv;
        }
        if (st == JT_OK) {
            st = jt_grow(&pl, &c3, f->n + 1, sizeof *f->line, err);
            f->line = pl;
        }
        if (st != JT_OK) {
            return st;
        }
        f->cap = c1 < c2 ? (c1 < c3 ? c1 : c3) : (c2 < c3 ? c2 : c3);
    }
    f->t[f->n] = t;
    f->v[f->n] = v;
    f->line[f->n] = line;
    f->n++;
    return JT_OK;
}

static const char *part_name(jt_force_part part)
{
    return part == JT_PART_PRESSURE ? "pressure" : (part == JT_PART_VISCOUS ? "viscous" : "total");
}

/* Column of <part>_x, with _y and _z after it; the v1612+ fixed place without a header. */
static int part_column(char **names, int n, jt_force_part part)
{
    if (n == 0) {
        return part == JT_PART_PRESSURE ? 4 : (part == JT_PART_VISCOUS ? 7 : 1);
    }
    char want[32];
    snprintf(want, sizeof want, "%s_x", part_name(part));
    int c = find_name(names, n, want);
    if (c < 0 || c + 2 >= n) {
        return -1;
    }
    want[strlen(want) - 1] = 'y';
    bool ok = strcmp(names[c + 1], want) == 0;
    want[strlen(want) - 1] = 'z';
    return ok && strcmp(names[c + 2], want) == 0 ? c : -1;
}

typedef struct com_layout {
    char *names[MAX_TOK];
    int n_names; /* 0 until a "# Time" header is seen */
    int col;     /* first column of the selected part */
} com_layout;

static jt_status com_header(char *line, com_layout *lay, vec_file *f, jt_force_part part,
                            const char *path, int ln, jt_error *err)
{
    char copy[4096];
    snprintf(copy, sizeof copy, "%s", line);
    jt_status st = header_cofr(copy, &f->has_cofr, &f->cofr, path, ln, err);
    if (st != JT_OK || lay->n_names > 0) {
        return st;
    }
    int n = header_columns(line, SEP_PAREN, lay->names);
    if (n == 0) {
        return JT_OK;
    }
    lay->n_names = n;
    lay->col = part_column(lay->names, n, part);
    if (lay->col < 0) {
        return jt_fail(err, JT_ERR_FORMAT, path, ln, part_name(part),
                       "column header has no %s_x %s_y %s_z columns", part_name(part),
                       part_name(part), part_name(part));
    }
    return JT_OK;
}

/* Every innermost "( ... )" of the row holds exactly three numbers and the parentheses nest
 * properly: a row like "(1 2 3 1)\t(2 3)" has the right count of numbers and of parentheses
 * but is damaged, and would otherwise be read shifted. */
static bool vectors_well_formed(const char *line)
{
    int depth = 0, words = 0;
    bool in_word = false, innermost = false;
    for (const char *c = line; *c != '\0'; c++) {
        if (*c == '(') {
            depth++;
            words = 0;
            innermost = true;
            in_word = false;
        } else if (*c == ')') {
            if (--depth < 0 || (innermost && words != 3)) {
                return false;
            }
            innermost = false;
            in_word = false;
        } else if (*c == ' ' || *c == '\t') {
            in_word = false;
        } else if (!in_word) {
            in_word = true;
            words += depth > 0 ? 1 : 0;
        }
    }
    return depth == 0;
}

/* The parentheses of a row of either line: balanced, and grouping three numbers each. */
static jt_status check_vectors(const char *line, const char *path, int ln, jt_error *err)
{
    if (count_char(line, '(') != count_char(line, ')')) {
        return jt_fail(err, JT_ERR_FORMAT, path, ln, "",
                       "unbalanced parentheses: truncated or damaged row");
    }
    if (!vectors_well_formed(line)) {
        return jt_fail(err, JT_ERR_FORMAT, path, ln, "",
                       "damaged row: expected vectors of three numbers, '(x y z)'");
    }
    return JT_OK;
}

static jt_status com_row(char *line, const com_layout *lay, vec_file *f, const char *path,
                         int ln, jt_error *err)
{
    char *tok[MAX_TOK];
    double v[MAX_TOK];
    jt_status st = check_vectors(line, path, ln, err);
    if (st != JT_OK) {
        return st;
    }
    int n = jt_split_tokens(line, SEP_PAREN, tok, MAX_TOK);
    bool ok = lay->n_names > 0 ? n == lay->n_names : (n == 10 || n == 13);
    if (!ok) {
        if (lay->n_names > 0) {
            return jt_fail(err, JT_ERR_FORMAT, path, ln, "",
                           "expected %d numbers as named in the '# Time' header, found %d",
                           lay->n_names, n);
        }
        return jt_fail(err, JT_ERR_FORMAT, path, ln, "",
                       "expected time and 3 or 4 vectors (10 or 13 numbers), found %d", n);
    }
    st = parse_numbers(tok, n, v, lay->names, lay->n_names, path, ln, err);
    if (st != JT_OK) {
        return st;
    }
    return vec_file_push(f, v[0], jt_vec3_make(v[lay->col], v[lay->col + 1], v[lay->col + 2]),
                         ln, err);
}

static jt_status read_vec_file(const char *path, jt_force_part part, vec_file *f, jt_error *err)
{
    jt_text t;
    jt_status st = jt_cfd_text_read(path, &t, err);
    if (st != JT_OK) {
        return st;
    }
    com_layout lay;
    memset(&lay, 0, sizeof lay);
    lay.col = part_column(NULL, 0, part);
    char *line;
    while (st == JT_OK && (line = jt_text_next_line(&t, NULL)) != NULL) {
        char *s = jt_str_trim(line);
        if (s[0] == '#') {
            st = com_header(s, &lay, f, part, path, t.line, err);
        } else if (s[0] != '\0') {
            st = com_row(s, &lay, f, path, t.line, err);
        }
    }
    jt_text_free(&t);
    return st;
}

/* Both files must have the same times, row for row. */
static jt_status check_pair(const vec_file *fo, const vec_file *mo, const char *fpath,
                            const char *mpath, jt_error *err)
{
    int n = fo->n < mo->n ? fo->n : mo->n;
    for (int i = 0; i < n; i++) {
        if (fo->t[i] != mo->t[i]) {
            return jt_fail(err, JT_ERR_INPUT, mpath, mo->line[i], "Time",
                           "time %g does not match time %g at line %d of %s: force and moment "
                           "files must have the same rows",
                           mo->t[i], fo->t[i], fo->line[i], fpath);
        }
    }
    if (fo->n != mo->n) {
        return jt_fail(err, JT_ERR_INPUT, mpath, 0, "",
                       "%d rows, but %s has %d: force and moment files must have the same rows",
                       mo->n, fpath, fo->n);
    }
    return JT_OK;
}

jt_status jt_import_openfoam_com(const char *force_path, const char *moment_path,
                                 jt_force_part part, jt_history *out, jt_error *err)
{
    vec_file fo, mo;
    memset(&fo, 0, sizeof fo);
    memset(&mo, 0, sizeof mo);
    memset(out, 0, sizeof *out);
    jt_status st = read_vec_file(force_path, part, &fo, err);
    if (st == JT_OK) {
        st = read_vec_file(moment_path, part, &mo, err);
    }
    if (st == JT_OK) {
        st = check_pair(&fo, &mo, force_path, moment_path, err);
    }
    int cap = 0;
    for (int i = 0; st == JT_OK && i < fo.n; i++) {
        double y[6] = {fo.v[i].x, fo.v[i].y, fo.v[i].z, mo.v[i].x, mo.v[i].y, mo.v[i].z};
        st = jt_history_push_row(out, &cap, fo.t[i], y, err);
    }
    out->has_cofr = mo.has_cofr || fo.has_cofr;
    out->cofr_cfd = mo.has_cofr ? mo.cofr : fo.cofr;
    if (st == JT_OK) {
        st = jt_history_add_file(out, force_path, err);
    }
    if (st == JT_OK) {
        st = jt_history_add_file(out, moment_path, err);
    }
    vec_file_free(&fo);
    vec_file_free(&mo);
    return st;
}

/* ---- openfoam.org forces.dat ------------------------------------------------------------------ */

/* The selected part of group g (0 forces, 1 moments) of a row with k vectors per group. */
static jt_vec3 org_vector(const double *v, int k, int g, jt_force_part part)
{
    const double *grp = v + 1 + 3 * k * g;
    if (part != JT_PART_TOTAL) {
        const double *p = grp + (part == JT_PART_PRESSURE ? 0 : 3);
        return jt_vec3_make(p[0], p[1], p[2]);
    }
    jt_vec3 s = jt_vec3_make(0, 0, 0);
    for (int i = 0; i < k; i++) {
        s = jt_vec3_add(s, jt_vec3_make(grp[3 * i], grp[3 * i + 1], grp[3 * i + 2]));
    }
    return s;
}

static jt_status org_row(char *line, int *k, jt_force_part part, jt_history *out, int *cap,
                         const char *path, int ln, jt_error *err)
{
    char *tok[MAX_TOK];
    double v[MAX_TOK];
    jt_status st = check_vectors(line, path, ln, err);
    if (st != JT_OK) {
        return st;
    }
    int n = jt_split_tokens(line, SEP_PAREN, tok, MAX_TOK);
    int kk = n > 1 && (n - 1) % 6 == 0 ? (n - 1) / 6 : 0;
    if ((kk != 2 && kk != 3) || (*k != 0 && kk != *k)) {
        return jt_fail(err, JT_ERR_FORMAT, path, ln, "",
                       "expected time then forces and moments of %s vectors each (%s numbers), "
                       "found %d numbers",
                       *k == 3 ? "3" : (*k == 2 ? "2" : "2 or 3"),
                       *k == 3 ? "19" : (*k == 2 ? "13" : "13 or 19"), n);
    }
    *k = kk;
    st = parse_numbers(tok, n, v, NULL, 0, path, ln, err);
    if (st != JT_OK) {
        return st;
    }
    jt_vec3 f = org_vector(v, kk, 0, part), m = org_vector(v, kk, 1, part);
    double y[6] = {f.x, f.y, f.z, m.x, m.y, m.z};
    return jt_history_push_row(out, cap, v[0], y, err);
}

jt_status jt_import_openfoam_org(const char *path, jt_force_part part, jt_history *out,
                                 jt_error *err)
{
    memset(out, 0, sizeof *out);
    jt_text t;
    jt_status st = jt_cfd_text_read(path, &t, err);
    if (st != JT_OK) {
        return st;
    }
    int k = 0, cap = 0;
    char *line;
    while (st == JT_OK && (line = jt_text_next_line(&t, NULL)) != NULL) {
        char *s = jt_str_trim(line);
        if (s[0] == '#') {
            st = header_cofr(s, &out->has_cofr, &out->cofr_cfd, path, t.line, err);
        } else if (s[0] != '\0') {
            st = org_row(s, &k, part, out, &cap, path, t.line, err);
        }
    }
    jt_text_free(&t);
    return st == JT_OK ? jt_history_add_file(out, path, err) : st;
}

/* ---- coefficient.dat / forceCoeffs.dat -------------------------------------------------------- */

enum { DIR_DRAG, DIR_SIDE, DIR_LIFT, DIR_ROLL, DIR_PITCH, DIR_YAW, DIR_COFR, N_DIRS };
static const char *const dir_key[N_DIRS] = {"dragDir",  "sideDir",   "liftDir", "rollAxis",
                                            "pitchAxis", "yawAxis", "CofR"};

typedef struct coef_header {
    bool has_dir[N_DIRS];
    jt_vec3 dir[N_DIRS];
    bool has_lref, has_aref;
    double lref, aref;
    char *names[MAX_TOK];
    int n_names;
    int col[6]; /* column of Cd Cs Cl CmRoll CmPitch CmYaw, -1 absent */
} coef_header;

/* Coefficient k in the order CF = (Cd, Cs, Cl), CM = (CmRoll, CmPitch, CmYaw); alt: org name. */
static const char *const coef_col[6] = {"Cd", "Cs", "Cl", "CmRoll", "CmPitch", "CmYaw"};
static const char *const coef_alt[6] = {NULL, NULL, NULL, NULL, "Cm", NULL};

static jt_status coef_key_value(char *line, coef_header *h, const char *path, int ln,
                                jt_error *err)
{
    char *key, *value;
    if (!header_key_value(line, &key, &value)) {
        return JT_OK;
    }
    for (int d = 0; d < N_DIRS; d++) {
        double v[3];
        if (strcmp(key, dir_key[d]) == 0) {
            if (!parse_header_value(value, v, 3)) {
                return jt_fail(err, JT_ERR_FORMAT, path, ln, dir_key[d],
                               "expected '(x y z)' after '%s :'", dir_key[d]);
            }
            h->dir[d] = jt_vec3_make(v[0], v[1], v[2]);
            h->has_dir[d] = true;
        }
    }
    double *scalar = strcmp(key, "lRef") == 0 ? &h->lref
                     : strcmp(key, "Aref") == 0 ? &h->aref
                                                : NULL;
    if (scalar != NULL && !parse_header_value(value, scalar, 1)) {
        return jt_fail(err, JT_ERR_FORMAT, path, ln, key, "expected a number after '%s :'", key);
    }
    h->has_lref = h->has_lref || scalar == &h->lref;
    h->has_aref = h->has_aref || scalar == &h->aref;
    return JT_OK;
}

/* Finds the coefficient columns and checks each has its direction in the header. */
static jt_status coef_columns(coef_header *h, const char *path, int ln, jt_error *err)
{
    int found = 0;
    for (int k = 0; k < 6; k++) {
        h->col[k] = find_name(h->names, h->n_names, coef_col[k]);
        if (h->col[k] < 0 && coef_alt[k] != NULL) {
            h->col[k] = find_name(h->names, h->n_names, coef_alt[k]);
        }
        if (h->col[k] == 0) {
            h->col[k] = -1;
        }
        if (h->col[k] > 0 && !h->has_dir[k]) {
            return jt_fail(err, JT_ERR_FORMAT, path, ln, dir_key[k],
                           "column %s needs a '# %s : (x y z)' header line before it",
                           h->names[h->col[k]], dir_key[k]);
        }
        found += h->col[k] > 0;
    }
    if (found == 0) {
        return jt_fail(err, JT_ERR_FORMAT, path, ln, "",
                       "column header names none of Cd Cs Cl CmRoll CmPitch CmYaw Cm");
    }
    return JT_OK;
}

static jt_status coef_header_line(char *line, coef_header *h, const char *path, int ln,
                                  jt_error *err)
{
    if (h->n_names > 0) {
        return JT_OK;
    }
    char copy[4096];
    snprintf(copy, sizeof copy, "%s", line);
    jt_status st = coef_key_value(copy, h, path, ln, err);
    if (st != JT_OK) {
        return st;
    }
    h->n_names = header_columns(line, SEP_SPACE, h->names);
    return h->n_names > 0 ? coef_columns(h, path, ln, err) : JT_OK;
}

static jt_status coef_row(char *line, const coef_header *h, jt_history *out, int *cap,
                          const char *path, int ln, jt_error *err)
{
    char *tok[MAX_TOK];
    double v[MAX_TOK];
    if (h->n_names == 0) {
        return jt_fail(err, JT_ERR_FORMAT, path, ln, "",
                       "data row before the '# Time ...' column header");
    }
    int n = jt_split_tokens(line, SEP_SPACE, tok, MAX_TOK);
    if (n != h->n_names) {
        return jt_fail(err, JT_ERR_FORMAT, path, ln, "",
                       "expected %d columns as named in the '# Time' header, found %d",
                       h->n_names, n);
    }
    jt_status st = parse_numbers(tok, n, v, h->names, h->n_names, path, ln, err);
    if (st != JT_OK) {
        return st;
    }
    jt_vec3 cf = jt_vec3_make(0, 0, 0), cm = jt_vec3_make(0, 0, 0);
    for (int k = 0; k < 6; k++) {
        if (h->col[k] > 0) {
            jt_vec3 term = jt_vec3_scale(h->dir[k], v[h->col[k]]);
            if (k < 3) {
                cf = jt_vec3_add(cf, term);
            } else {
                cm = jt_vec3_add(cm, term);
            }
        }
    }
    double y[6] = {cf.x, cf.y, cf.z, cm.x, cm.y, cm.z};
    return jt_history_push_row(out, cap, v[0], y, err);
}

static void coef_finish(const coef_header *h, const jt_sink *sink, jt_history *out,
                        const char *path)
{
    out->coeffs = true;
    out->cfd_area = h->has_aref ? h->aref : 0.0;
    out->cfd_length = h->has_lref ? h->lref : 0.0;
    out->has_cofr = h->has_dir[DIR_COFR];
    out->cofr_cfd = h->dir[DIR_COFR];
    char missing[128] = "";
    for (int k = 0; k < 6; k++) {
        if (h->col[k] < 0) {
            size_t n = strlen(missing);
            snprintf(missing + n, sizeof missing - n, "%s%s", n > 0 ? " " : "", coef_col[k]);
        }
    }
    if (missing[0] != '\0' && h->n_names > 0) {
        out->partial = true;
        jt_warn(sink, path, 0, "",
                "no %s column(s): those components (side force, roll or yaw for openfoam.org "
                "forceCoeffs.dat) are absent and set to 0",
                missing);
    }
}

jt_status jt_import_openfoam_coeffs(const char *path, const jt_sink *sink, jt_history *out,
                                    jt_error *err)
{
    memset(out, 0, sizeof *out);
    jt_text t;
    jt_status st = jt_cfd_text_read(path, &t, err);
    if (st != JT_OK) {
        return st;
    }
    coef_header h;
    memset(&h, 0, sizeof h);
    int cap = 0;
    char *line;
    while (st == JT_OK && (line = jt_text_next_line(&t, NULL)) != NULL) {
        char *s = jt_str_trim(line);
        if (s[0] == '#') {
            st = coef_header_line(s, &h, path, t.line, err);
        } else if (s[0] != '\0') {
            st = coef_row(s, &h, out, &cap, path, t.line, err);
        }
    }
    jt_text_free(&t);
    if (st == JT_OK) {
        coef_finish(&h, sink, out, path);
        st = jt_history_add_file(out, path, err);
    }
    return st;
}
