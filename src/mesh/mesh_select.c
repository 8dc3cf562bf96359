/* Which of a file's parts a source's include and exclude patterns select (jt_mesh_source), and
 * the tally that lets a load refuse a pattern that selects nothing.
 *
 * Design. Patterns are fnmatch(3)'s, case-sensitive, without FNM_PATHNAME (a part name is not
 * a path: '*' matches any character), on the name the file gives the part, before the source's
 * "name/" prefix: the names a user reads from `jettison mesh info FILE`, whatever the case file
 * calls the source. Exclude wins over include, so that "everything but the shadow" needs no
 * include list and "the rotor but its hub" reads as it says. A pattern that selects nothing is
 * refused rather than ignored: the parts it was meant for would silently drop out of the
 * check, which for clearance is the unsafe direction. */
#define _POSIX_C_SOURCE 200809L /* fnmatch */
#include "mesh/mesh_internal.h"

#include "core/util.h"

#include <fnmatch.h>
#include <stdlib.h>
#include <string.h>

static int first_match(const char *const *patterns, int n, const char *name)
{
    for (int k = 0; k < n; k++) {
        if (patterns[k] != NULL && fnmatch(patterns[k], name, 0) == 0) {
            return k;
        }
    }
    return -1;
}

bool jt_mesh_source_selects(const jt_mesh_source *src, const char *name, int *include,
                            int *exclude)
{
    int in = first_match(src->include, src->n_include, name);
    int ex = first_match(src->exclude, src->n_exclude, name);
    if (include != NULL) {
        *include = in;
    }
    if (exclude != NULL) {
        *exclude = ex;
    }
    return ex < 0 && (src->n_include == 0 || in >= 0);
}

jt_status mesh_tally_init(mesh_tally *t, const jt_mesh_source *src, jt_error *err)
{
    memset(t, 0, sizeof *t);
    if (src->n_include < 0 || src->n_exclude < 0 || (src->n_include > 0 && !src->include) ||
        (src->n_exclude > 0 && !src->exclude)) {
        return jt_fail(err, JT_ERR_USAGE, src->path, 0, "", "expected pattern lists of their "
                       "length, got %d include and %d exclude", src->n_include, src->n_exclude);
    }
    size_t n = 2 * (size_t)src->n_include + (size_t)src->n_exclude;
    t->counts = calloc(n > 0 ? n : 1, sizeof *t->counts);
    if (t->counts == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, src->path, 0, "", "no memory");
    }
    return JT_OK;
}

/* counts: include_matched[n_include], include_selected[n_include], exclude_matched[n_exclude] */
bool mesh_tally_part(mesh_tally *t, const jt_mesh_source *src, const char *name)
{
    int in = -1, ex = -1;
    bool keep = jt_mesh_source_selects(src, name, &in, &ex);
    int ni = src->n_include;
    for (int k = 0; k < ni; k++) { /* every pattern that matches, not only the first */
        bool hit = src->include[k] != NULL && fnmatch(src->include[k], name, 0) == 0;
        t->counts[k] += hit;
        t->counts[ni + k] += hit && keep;
    }
    for (int k = 0; k < src->n_exclude; k++) {
        const char *pat = src->exclude[k];
        t->counts[2 * ni + k] += pat != NULL && fnmatch(pat, name, 0) == 0;
    }
    t->selected += keep;
    return keep;
}

/* The first pattern that selects nothing, or -1: *exclude says which list, *why the reason. */
static int idle_pattern(const mesh_tally *t, const jt_mesh_source *src, bool *exclude,
                        const char **why)
{
    int ni = src->n_include;
    for (int k = 0; k < ni; k++) {
        if (t->counts[ni + k] == 0) {
            *exclude = false;
            *why = t->counts[k] == 0 ? "matches none of the file's parts"
                                     : "matches only parts that an exclude pattern leaves out";
            return k;
        }
    }
    for (int k = 0; k < src->n_exclude; k++) {
        if (t->counts[2 * ni + k] == 0) {
            *exclude = true;
            *why = "matches none of the file's parts";
            return k;
        }
    }
    return -1;
}

jt_status mesh_tally_check(const mesh_tally *t, const jt_mesh_source *src, const char *names,
                           jt_error *err)
{
    bool exclude = false;
    const char *why = "";
    int k = idle_pattern(t, src, &exclude, &why);
    if (k >= 0) {
        char field[128];
        const char *at = src->field != NULL ? src->field : "";
        snprintf(field, sizeof field, "%.96s%s%s[%d]", at, at[0] ? "." : "",
                 exclude ? "exclude" : "include", k);
        return jt_fail(err, JT_ERR_INPUT, src->path, 0, field, "the pattern '%.80s' %s (its "
                       "parts include %s; `jettison mesh info FILE --parts` lists them all)",
                       exclude ? src->exclude[k] : src->include[k] ? src->include[k] : "",
                       why, names);
    }
    if (t->selected == 0 && src->n_exclude > 0) {
        const char *at = src->field != NULL ? src->field : "";
        char field[128];
        snprintf(field, sizeof field, "%.96s%sexclude", at, at[0] ? "." : "");
        return jt_fail(err, JT_ERR_INPUT, src->path, 0, field, "the patterns leave none of "
                       "the file's parts (its parts include %s)", names);
    }
    return JT_OK;
}

void mesh_tally_free(mesh_tally *t)
{
    free(t->counts);
    memset(t, 0, sizeof *t);
}

jt_status jt_mesh_check_patterns(const jt_mesh_source *src, const jt_mesh *m, jt_error *err)
{
    mesh_tally t;
    jt_status st = mesh_tally_init(&t, src, err);
    char names[320] = "";
    for (int i = 0; st == JT_OK && i < m->n_parts; i++) {
        mesh_tally_part(&t, src, m->parts[i].name);
        size_t len = strlen(names);
        if (i < 8) {
            snprintf(names + len, sizeof names - len, "%s'%.60s'", i ? ", " : "",
                     m->parts[i].name);
        } else if (i == 8) {
            snprintf(names + len, sizeof names - len, ", ...");
        }
    }
    st = st == JT_OK ? mesh_tally_check(&t, src, names, err) : st;
    mesh_tally_free(&t);
    return st;
}
