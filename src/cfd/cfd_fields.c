/* The template's initial fields, U and p (docs/cfd.md, "What setup writes into each case"):
 * read as OpenFOAM reads them (0/ or 0.orig/, plain or .gz, #include'd files in place), checked
 * so that no patch but the far field holds the inflow to a direction of its own, and rewritten
 * in each case with its freestream on the far-field patches.
 *
 * A far-field entry keeps the user's own freestream spelling: `freestream` or
 * `freestreamVelocity` for U, `freestream` or `freestreamPressure` for p (any OpenFOAM from 2.x
 * on, openfoam.com and openfoam.org alike, reads `freestreamValue` with each of them), and the
 * entry's other keys (`supersonic`, `phi`, `U`) are kept; `freestreamBC` and `value` go, since
 * they would hold the template's own inflow (a `value` only starts the field, and without it
 * each of these types starts from freestreamValue). Any other type on a far-field patch becomes
 * freestreamVelocity / freestreamPressure. */
#define _XOPEN_SOURCE 700 /* realpath, PATH_MAX */
#include "cfd/cfd_impl.h"
#include "cfd/foam_dict.h"
#include "cfd/foam_source.h"

#include "core/util.h"

#include <ctype.h>
#include <limits.h>
#include <regex.h>
#include <stdlib.h>
#include <string.h>

/* ---- where included files come from ---- */

typedef struct roots_buf {
    char inside[3][PATH_MAX];
    const char *list[4];
    jt_foam_roots roots;
} roots_buf;

/* The template's roots: includes must lie in system/, constant/ or its initial fields. */
static void template_roots(const jt_cfd_job *job, roots_buf *b)
{
    const char *parts[3] = {"system", "constant", job->zero_dir};
    int n = 0;
    for (int i = 0; i < 3; i++) {
        char p[PATH_MAX];
        jt_pathf(p, sizeof p, "%s/%s", job->template_dir, parts[i]);
        if (realpath(p, b->inside[n]) != NULL) {
            b->list[n] = b->inside[n];
            n++;
        }
    }
    b->list[n] = NULL;
    bool orig = strcmp(job->zero_dir, "0.orig") == 0;
    b->roots = (jt_foam_roots){job->template_dir, job->etc_dir, b->list,
                               orig && n == 3 ? b->inside[2] : NULL};
}

jt_status jt_cfd_outside_includes(const jt_cfd_job *job, const char *dir, const char *name,
                                  jt_cfd_include_fn fn, void *ctx, jt_error *err)
{
    roots_buf b;
    jt_foam_source s;
    jt_error ignored = {0};
    template_roots(job, &b);
    if (jt_foam_source_read(dir, name, &b.roots, &s, &ignored) != JT_OK) {
        return JT_OK;
    }
    jt_status st = JT_OK;
    size_t etc_len = strlen(job->etc_dir);
    char tdir[PATH_MAX];
    if (realpath(job->template_dir, tdir) == NULL) {
        tdir[0] = '\0'; /* gone since it was walked: every include counts as outside */
    }
    for (int k = 1; k < s.n_files && st == JT_OK; k++) { /* 0: the file itself */
        const char *f = s.files[k];
        char shown[PATH_MAX], real[PATH_MAX];
        if (tdir[0] != '\0' && !jt_path_outside(tdir, f, real, sizeof real)) {
            continue; /* in the digest as a file of the template */
        }
        bool etc = etc_len > 0 && strncmp(f, job->etc_dir, etc_len) == 0 && f[etc_len] == '/';
        jt_pathf(shown, sizeof shown, "%s%s", etc ? "<etc>" : "", etc ? f + etc_len : f);
        st = fn(ctx, f, shown, err);
    }
    jt_foam_source_free(&s);
    return st;
}

static jt_status read_template_field(const jt_cfd_job *job, const char *field, roots_buf *b,
                                     jt_foam_source *s, jt_error *err)
{
    char dir[PATH_MAX];
    template_roots(job, b);
    jt_pathf(dir, sizeof dir, "%s/%s", job->template_dir, job->zero_dir);
    return jt_foam_source_read(dir, field, &b->roots, s, err);
}

/* ---- small helpers ---- */

static bool listed(const char *word, const char *const *list)
{
    for (int i = 0; list[i] != NULL; i++) {
        if (strcmp(word, list[i]) == 0) {
            return true;
        }
    }
    return false;
}

static bool is_farfield(const jt_cfd_job *job, const char *patch)
{
    for (int k = 0; k < job->n_farfield; k++) {
        if (strcmp(job->farfield[k], patch) == 0) {
            return true;
        }
    }
    return false;
}

/* The trimmed text of [b, e) of text. */
static void trimmed(const char *text, size_t b, size_t e, char *out, size_t size)
{
    while (b < e && isspace((unsigned char)text[b])) {
        b++;
    }
    while (e > b && isspace((unsigned char)text[e - 1])) {
        e--;
    }
    size_t n = e - b < size - 1 ? e - b : size - 1;
    memcpy(out, text + b, n);
    out[n] = '\0';
}

/* The entry key inside the sub-dictionary dict of s's text (offsets made absolute). */
static jt_status find_in(const jt_foam_source *s, const jt_foam_entry *dict, const char *key,
                         jt_foam_entry *out, jt_error *err)
{
    size_t base = dict->value_begin + 1;
    jt_status st = jt_foam_find(s->path, s->text + base, dict->value_end - 1 - base, key, out, err);
    if (st == JT_OK && out->found) {
        out->key_begin += base;
        out->key_end += base;
        out->value_begin += base;
        out->value_end += base;
        out->entry_end += base;
    }
    return st;
}

static void where(const jt_foam_source *s, size_t off, const char **path, int *line)
{
    jt_foam_source_where(s, off, path, line);
}

/* ---- which entry OpenFOAM takes a patch's field from ---- */

/* Does the quoted key (a regular expression) match the whole of name? -1: not compiled. */
static int pattern_matches(const char *pattern, const char *name)
{
    char anchored[600];
    regex_t re;
    snprintf(anchored, sizeof anchored, "^(%s)$", pattern);
    if (regcomp(&re, anchored, REG_EXTENDED | REG_NOSUB) != 0) {
        return -1;
    }
    int m = regexec(&re, name, 0, NULL, 0) == 0;
    regfree(&re);
    return m;
}

/* A patch named twice: OpenFOAM merges the two entries (a later key replacing an earlier one,
 * by its inputMode), so what holds would be neither as written; setup would read and rewrite
 * one of them only. Refused at the second. */
static jt_status twice(const jt_foam_source *s, const jt_foam_entry *first,
                       const jt_foam_entry *second, const char *key, jt_error *err)
{
    const char *path1, *path2;
    int line1, line2;
    where(s, first->key_begin, &path1, &line1);
    where(s, second->key_begin, &path2, &line2);
    return jt_fail(err, JT_ERR_INPUT, path2, line2, "boundaryField",
                   "the patch '%s' has a second entry (the first at %s:%d): OpenFOAM merges "
                   "them, and setup would read and rewrite only one; give it one entry",
                   key, path1, line1);
}

typedef struct patch_entry {
    jt_foam_entry e;
    char via[200]; /* "" (its own name), "the group 'g'", "the regular expression \"r\"" */
} patch_entry;

/* OpenFOAM's order: the patch's own name, else one of its groups, else a regular expression;
 * a later entry of the same kind replaces an earlier one. */
static jt_status choose_entry(const jt_foam_source *s, const jt_foam_entry *c, int n,
                              const jt_foam_patch *p, patch_entry *out, jt_error *err)
{
    int own = -1, group = -1, pattern = -1;
    for (int i = 0; i < n; i++) {
        char key[256];
        if (!c[i].is_dict && s->text[c[i].key_begin] == '#') {
            continue; /* a directive */
        }
        size_t q = c[i].is_pattern;
        trimmed(s->text, c[i].key_begin + q, c[i].key_end - q, key, sizeof key);
        if (strcmp(key, p->name) == 0) {
            own = i;
        }
        for (int g = 0; !c[i].is_pattern && g < p->n_groups; g++) {
            group = strcmp(key, p->groups[g]) == 0 ? i : group;
        }
        int m = c[i].is_pattern ? pattern_matches(key, p->name) : 0;
        if (m < 0) {
            const char *path;
            int line;
            where(s, c[i].key_begin, &path, &line);
            return jt_fail(err, JT_ERR_INPUT, path, line, "boundaryField",
                           "the key \"%s\" is not a regular expression Jettison can compile "
                           "(POSIX extended), so it cannot tell whether OpenFOAM gives it the "
                           "patch '%s'; name the patch",
                           key, p->name);
        }
        pattern = m > 0 ? i : pattern;
    }
    int pick = own >= 0 ? own : group >= 0 ? group : pattern;
    out->e = pick >= 0 ? c[pick] : (jt_foam_entry){0};
    out->via[0] = '\0';
    if (pick >= 0 && pick != own) {
        char key[160];
        size_t q = c[pick].is_pattern;
        trimmed(s->text, c[pick].key_begin + q, c[pick].key_end - q, key, sizeof key);
        snprintf(out->via, sizeof out->via,
                 pick == group ? " (through its group '%s')"
                               : " (through the regular expression "
                                 "\"%s\")",
                 key);
    }
    return JT_OK;
}

static jt_status patch_entry_of(const jt_foam_source *s, const jt_foam_patch *p, patch_entry *out,
                                jt_error *err)
{
    jt_foam_entry bf, *c = NULL;
    int n = 0;
    jt_status st = jt_foam_find(s->path, s->text, s->len, "boundaryField", &bf, err);
    if (st == JT_OK && (!bf.found || !bf.is_dict)) {
        return jt_fail(err, JT_ERR_INPUT, s->path, 0, "boundaryField",
                       "expected a boundaryField { ... } dictionary");
    }
    st = st == JT_OK ? jt_foam_children(s->path, s->text, &bf, &c, &n, err) : st;
    st = st == JT_OK ? choose_entry(s, c, n, p, out, err) : st;
    free(c);
    return st;
}

/* ---- values that leave the inflow's direction free ---- */

/* v with a macro ($name, uniform $name) replaced by the top-level entry it names, once. */
static bool expand_macro(const jt_foam_source *s, const char *v, char *out, size_t size)
{
    bool uni = strncmp(v, "uniform", 7) == 0 && isspace((unsigned char)v[7]);
    const char *m = uni ? v + 8 : v;
    while (isspace((unsigned char)*m)) {
        m++;
    }
    if (*m != '$' || strspn(m + 1, "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                   "0123456789_") != strlen(m + 1)) {
        return false;
    }
    jt_foam_entry e;
    jt_error ignored = {0};
    if (jt_foam_find(s->path, s->text, s->len, m + 1, &e, &ignored) != JT_OK || !e.found ||
        e.is_dict) {
        return false;
    }
    snprintf(out, size, "%s", uni ? "uniform " : "");
    size_t used = strlen(out);
    trimmed(s->text, e.value_begin, e.value_end, out + used, size - used);
    return true;
}

/* A uniform zero, scalar or vector. */
static bool is_uniform_zero(const char *v)
{
    if (strncmp(v, "uniform", 7) != 0) {
        return false;
    }
    const char *s = v + 7;
    while (isspace((unsigned char)*s)) {
        s++;
    }
    bool vector = *s == '(';
    s += vector;
    for (int i = 0; i < (vector ? 3 : 1); i++) {
        char *end;
        double x = strtod(s, &end);
        if (end == s || x != 0.0) {
            return false;
        }
        s = end;
    }
    while (isspace((unsigned char)*s)) {
        s++;
    }
    return vector ? strcmp(s, ")") == 0 : *s == '\0';
}

/* Does a value leave the inflow's direction free: $internalField (which setup sets to each
 * case's freestream) or a uniform zero, directly or through macros of the file? shown: the
 * value as written, and what its macros stand for. */
static bool value_is_free(const jt_foam_source *s, const char *v, char *shown, size_t size)
{
    char cur[256], next[256];
    snprintf(cur, sizeof cur, "%s", v);
    snprintf(shown, size, "%s", v);
    for (int depth = 0; depth < 8; depth++) {
        if (strcmp(cur, "$internalField") == 0 || is_uniform_zero(cur)) {
            return true;
        }
        if (!expand_macro(s, cur, next, sizeof next)) {
            return false;
        }
        jt_cfd_append(shown, size, ", which is %s", next);
        memcpy(cur, next, sizeof cur);
    }
    return false;
}

/* ---- the check ---- */

/* Types of the mesh (constraints) and of U that never fix a direction of inflow. */
static const char *const CONSTRAINT_TYPES[] = {
    "empty",      "wedge",      "symmetry",  "symmetryPlane",   "cyclic", "cyclicAMI",
    "cyclicACMI", "cyclicSlip", "processor", "processorCyclic", NULL};
static const char *const FREE_TYPES[] = {"zeroGradient",
                                         "noSlip",
                                         "slip",
                                         "partialSlip",
                                         "symmetry",
                                         "symmetryPlane",
                                         "empty",
                                         "wedge",
                                         "cyclic",
                                         "cyclicAMI",
                                         "cyclicACMI",
                                         "processor",
                                         "processorCyclic",
                                         "calculated",
                                         "pressureInletOutletVelocity",
                                         "advective",
                                         "waveTransmissive",
                                         NULL};
/* U types that hold the velocity (or its inflow) to a value, and the keys that hold it; a
 * `value` of the others only starts the field. freestream may take its value from another
 * condition instead, freestreamBC { ... }, which is checked as a patch's own. */
static const char *const HOLDING[][2] = {{"fixedValue", "value"},
                                         {"movingWallVelocity", "value"},
                                         {"uniformFixedValue", "uniformValue"},
                                         {"freestream", "freestreamValue"},
                                         {"freestreamVelocity", "freestreamValue"},
                                         {"inletOutlet", "inletValue"},
                                         {"uniformInletOutlet", "uniformInletValue"},
                                         {"surfaceNormalFixedValue", "refValue"}};

static const char *holding_key(const char *type)
{
    for (size_t i = 0; i < sizeof HOLDING / sizeof HOLDING[0]; i++) {
        if (strcmp(type, HOLDING[i][0]) == 0) {
            return HOLDING[i][1];
        }
    }
    return NULL;
}

typedef struct check_ctx {
    const jt_foam_source *s;
    const char *patch, *via;
    jt_error *err;
} check_ctx;

static jt_status holds_inflow(const check_ctx *c, size_t at, const char *type, const char *why)
{
    const char *path;
    int line;
    where(c->s, at, &path, &line);
    return jt_fail(c->err, JT_ERR_INPUT, path, line, "boundaryField",
                   "patch '%s'%s keeps a '%s' velocity %s that setup does not rewrite: every "
                   "case would have that inflow there besides its own at the far field; add "
                   "the patch to cfd.farfield, or give it $internalField or a zero value",
                   c->patch, c->via, type, why);
}

/* One condition (a patch's entry, or a freestreamBC inside one): its type never fixes the
 * inflow, or the value it holds the velocity to is $internalField or zero. */
static jt_status check_condition(const check_ctx *c, const jt_foam_entry *bc, int depth)
{
    char type[64] = "", v[256], why[700];
    jt_foam_entry e = {0};
    jt_status st = bc->is_dict ? find_in(c->s, bc, "type", &e, c->err) : JT_OK;
    if (st == JT_OK && e.found && !e.is_dict) {
        trimmed(c->s->text, e.value_begin, e.value_end, type, sizeof type);
    }
    if (st != JT_OK || listed(type, FREE_TYPES)) {
        return st;
    }
    const char *key = holding_key(type);
    if (key == NULL) {
        return holds_inflow(c, bc->key_begin, type[0] ? type : "(no type)",
                            "Jettison cannot check");
    }
    if (strcmp(type, "freestream") == 0 && depth == 0) { /* freestreamBC comes first */
        st = find_in(c->s, bc, "freestreamBC", &e, c->err);
        if (st == JT_OK && e.found && e.is_dict) {
            return check_condition(c, &e, depth + 1);
        }
    }
    st = st == JT_OK ? find_in(c->s, bc, key, &e, c->err) : st;
    if (st != JT_OK || !e.found) {
        return st != JT_OK ? st : holds_inflow(c, bc->key_begin, type, "with no value");
    }
    trimmed(c->s->text, e.value_begin, e.value_end, v, sizeof v);
    char shown[512];
    if (e.is_dict || !value_is_free(c->s, v, shown, sizeof shown)) {
        snprintf(why, sizeof why, "with %s %s", key, e.is_dict ? "{ ... }" : shown);
        return holds_inflow(c, e.key_begin, type, why);
    }
    return JT_OK;
}

static jt_status check_patch(const jt_foam_source *s, const jt_foam_patch *p, jt_error *err)
{
    patch_entry pe;
    jt_status st = patch_entry_of(s, p, &pe, err);
    if (st == JT_OK && !pe.e.found) {
        return jt_fail(err, JT_ERR_INPUT, s->path, 0, "boundaryField",
                       "no entry for the mesh's patch '%s': not by its name, its groups or a "
                       "regular expression; give it one, so that setup can check it does not "
                       "fix the inflow",
                       p->name);
    }
    check_ctx c = {s, p->name, pe.via, err};
    return st == JT_OK ? check_condition(&c, &pe.e, 0) : st;
}

jt_status jt_cfd_check_inflow(const jt_cfd_job *job, const jt_foam_patch *p, int n, jt_error *err)
{
    roots_buf b;
    jt_foam_source s;
    jt_status st = read_template_field(job, "U", &b, &s, err);
    for (int i = 0; i < n && st == JT_OK; i++) {
        if (!is_farfield(job, p[i].name) && !listed(p[i].type, CONSTRAINT_TYPES)) {
            st = check_patch(&s, &p[i], err);
        }
    }
    jt_foam_source_free(&s);
    return st;
}

/* ---- the far-field patches have entries of their own ---- */

/* No key of boundaryField written twice (see twice()). */
static jt_status check_unique_keys(const jt_foam_source *s, jt_error *err)
{
    jt_foam_entry bf, *c = NULL;
    int n = 0;
    jt_status st = jt_foam_find(s->path, s->text, s->len, "boundaryField", &bf, err);
    if (st != JT_OK || !bf.found || !bf.is_dict) {
        return st; /* said where each patch's entry is looked for */
    }
    st = jt_foam_children(s->path, s->text, &bf, &c, &n, err);
    for (int i = 0; i < n && st == JT_OK; i++) {
        char ki[256], kj[256];
        if (!c[i].is_dict && s->text[c[i].key_begin] == '#') {
            continue; /* a directive */
        }
        trimmed(s->text, c[i].key_begin, c[i].key_end, ki, sizeof ki);
        for (int j = 0; j < i && st == JT_OK; j++) {
            trimmed(s->text, c[j].key_begin, c[j].key_end, kj, sizeof kj);
            st = strcmp(ki, kj) == 0 ? twice(s, &c[j], &c[i], ki, err) : JT_OK;
        }
    }
    free(c);
    return st;
}

static jt_status check_field(const jt_cfd_job *job, const char *field, jt_error *err)
{
    roots_buf b;
    jt_foam_source s;
    jt_status st = read_template_field(job, field, &b, &s, err);
    st = st == JT_OK ? check_unique_keys(&s, err) : st;
    for (int k = 0; k < job->n_farfield && st == JT_OK; k++) {
        char key[200];
        snprintf(key, sizeof key, "boundaryField/%s", job->farfield[k]);
        jt_foam_entry e;
        st = jt_foam_find(s.path, s.text, s.len, key, &e, err);
        if (st == JT_OK && !e.found) {
            st = jt_fail(err, JT_ERR_INPUT, s.path, 0, "boundaryField",
                         "no entry for the far-field patch '%s' (cfd.farfield) of its own: "
                         "setup rewrites that entry for each case, and will not rewrite one "
                         "reached through a regular expression or a patch group, which other "
                         "patches share; name the patch",
                         job->farfield[k]);
        }
    }
    jt_foam_source_free(&s);
    return st;
}

jt_status jt_cfd_check_fields(const jt_cfd_job *job, jt_error *err)
{
    jt_status st = check_field(job, "U", err);
    return st == JT_OK ? check_field(job, "p", err) : st;
}

/* ---- rewriting a case's fields ---- */

/* The entry keypath, wholly in the main file's text (its include put in place if it lies in
 * one): [*b, *e) of the main text is its value, from '{' to after '}' for a dictionary. */
static jt_status main_range(jt_foam_source *s, const char *keypath, const jt_foam_roots *r,
                            jt_foam_entry *out, size_t *b, size_t *e, jt_error *err)
{
    for (int pass = 0; pass < 32; pass++) {
        jt_status st = jt_foam_find(s->path, s->text, s->len, keypath, out, err);
        if (st != JT_OK || !out->found) {
            return st != JT_OK ? st
                               : jt_fail(err, JT_ERR_INPUT, s->path, 0, keypath,
                                         "no entry '%s' to set", keypath);
        }
        int t1 = -1, t2 = -1;
        size_t k;
        bool in = jt_foam_source_main_offset(s, out->key_begin, &k, &t1);
        in = jt_foam_source_main_offset(s, out->value_end - 1, e, &t2) && in;
        if (in) {
            jt_foam_source_main_offset(s, out->value_begin, b, &t1);
            *e += 1;
            return JT_OK;
        }
        st = jt_foam_source_inline(s, t1 >= 0 ? t1 : t2, r, err);
        if (st != JT_OK) {
            return st;
        }
    }
    return jt_fail(err, JT_ERR_INPUT, s->path, 0, keypath, "cannot put its includes in place");
}

static jt_status splice_main(jt_foam_source *s, size_t b, size_t e, const char *insert,
                             const jt_foam_roots *r, jt_error *err)
{
    char *next = jt_foam_splice(s->main, s->main_len, b, e, insert);
    if (next == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, s->path, 0, "", "out of memory");
    }
    return jt_foam_source_set(s, next, r, err);
}

typedef struct farfield_rule {
    const char *dflt;             /* the type a far-field patch of another type gets */
    const char *const *spellings; /* freestream types that are kept */
    const char *value;            /* freestreamValue */
} farfield_rule;

/* The entry's other keys, kept when its type is a freestream spelling. */
static jt_status kept_keys(const jt_foam_source *s, const jt_foam_entry *ff, char *out, size_t size,
                           jt_error *err)
{
    static const char *const dropped[] = {"type", "freestreamValue", "freestreamBC", "value", NULL};
    jt_foam_entry *c = NULL;
    int n = 0;
    jt_status st = jt_foam_children(s->path, s->text, ff, &c, &n, err);
    for (int i = 0; i < n && st == JT_OK; i++) {
        char key[128];
        trimmed(s->text, c[i].key_begin, c[i].key_end, key, sizeof key);
        if (!listed(key, dropped)) {
            jt_cfd_append(out, size, "        %.*s\n", (int)(c[i].entry_end - c[i].key_begin),
                          s->text + c[i].key_begin);
        }
    }
    free(c);
    return st;
}

static jt_status set_farfield(jt_foam_source *s, const char *patch, const farfield_rule *rule,
                              const jt_foam_roots *r, jt_error *err)
{
    char key[200], type[64] = "", text[4096] = "";
    jt_foam_entry e, t = {0};
    size_t b, end;
    snprintf(key, sizeof key, "boundaryField/%s", patch);
    jt_status st = main_range(s, key, r, &e, &b, &end, err);
    if (st == JT_OK && e.is_dict) {
        st = find_in(s, &e, "type", &t, err);
    }
    if (st == JT_OK && t.found && !t.is_dict) {
        trimmed(s->text, t.value_begin, t.value_end, type, sizeof type);
    }
    bool keep = e.is_dict && listed(type, rule->spellings);
    jt_cfd_append(text, sizeof text, "{\n        type            %s;\n        freestreamValue%s;\n",
                  keep ? type : rule->dflt, rule->value);
    if (st == JT_OK && keep) {
        st = kept_keys(s, &e, text, sizeof text, err);
    }
    jt_cfd_append(text, sizeof text, "    }");
    return st == JT_OK ? splice_main(s, b, end, text, r, err) : st;
}

static jt_status set_value(jt_foam_source *s, const char *keypath, const char *value,
                           const jt_foam_roots *r, jt_error *err)
{
    jt_foam_entry e;
    size_t b, end;
    jt_status st = main_range(s, keypath, r, &e, &b, &end, err);
    return st == JT_OK ? splice_main(s, b, end, value, r, err) : st;
}

static jt_status write_field(const jt_cfd_job *job, const char *dir, const char *field,
                             const char *internal, const farfield_rule *rule, jt_error *err)
{
    char zero[PATH_MAX], etc[PATH_MAX];
    jt_pathf(zero, sizeof zero, "%s/0", dir);
    snprintf(etc, sizeof etc, "%s", job->etc_dir);
    jt_foam_roots r = {dir, etc, NULL, NULL}; /* the template's were checked already */
    jt_foam_source s;
    jt_status st = jt_foam_source_read(zero, field, &r, &s, err);
    if (st == JT_OK && internal != NULL) {
        st = set_value(&s, "internalField", internal, &r, err);
    }
    for (int k = 0; k < job->n_farfield && st == JT_OK; k++) {
        st = set_farfield(&s, job->farfield[k], rule, &r, err);
    }
    st = st == JT_OK ? jt_foam_source_write(&s, err) : st;
    jt_foam_source_free(&s);
    return st;
}

jt_status jt_cfd_write_fields(const jt_cfd_job *job, const char *dir, jt_vec3 u, jt_error *err)
{
    static const char *const u_types[] = {"freestream", "freestreamVelocity", NULL};
    static const char *const p_types[] = {"freestream", "freestreamPressure", NULL};
    char vec[160];
    snprintf(vec, sizeof vec, " uniform (%.17g %.17g %.17g)", u.x, u.y, u.z);
    farfield_rule ru = {"freestreamVelocity", u_types, vec};
    farfield_rule rp = {"freestreamPressure", p_types, " $internalField"};
    jt_status st = write_field(job, dir, "U", vec, &ru, err);
    return st == JT_OK ? write_field(job, dir, "p", NULL, &rp, err) : st;
}
