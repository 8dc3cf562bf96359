/* OpenFOAM dictionary files with their #include's put in place (see foam_source.h). OpenFOAM
 * reads a relative #include from the folder of the file that holds it, #includeEtc from its
 * etc/ folder, and U.gz when there is no U; so does this. */
#define _XOPEN_SOURCE 700 /* realpath, PATH_MAX */
#include "cfd/foam_source.h"
#include "cfd/foam_dict.h"

#include "core/util.h"

#include <errno.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

enum { MAX_INCLUDE_DEPTH = 16 };

/* ---- reading and writing, plain or gzip ---- */

jt_status jt_foam_read_any(const char *path, char **out, size_t *len, jt_error *err)
{
    gzFile f = gzopen(path, "rb");
    if (f == NULL) {
        return jt_fail(err, JT_ERR_IO, path, 0, "", "cannot open: %s", JT_ERRNO_TEXT(errno));
    }
    size_t cap = 1 << 16, n = 0;
    char *text = malloc(cap + 1);
    int got = 0;
    while (text != NULL && (got = gzread(f, text + n, (unsigned)(cap - n))) > 0) {
        n += (size_t)got;
        if (n == cap) { /* full: twice the room (realloc may grow it in place) */
            char *more = realloc(text, 2 * cap + 1);
            if (more == NULL) {
                free(text);
            }
            text = more;
            cap *= 2;
        }
    }
    gzclose(f);
    if (text == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, path, 0, "", "out of memory");
    }
    if (got < 0) {
        free(text);
        return jt_fail(err, JT_ERR_FORMAT, path, 0, "", "cannot read: damaged or truncated");
    }
    text[n] = '\0';
    *out = text;
    *len = n;
    return JT_OK;
}

static jt_status write_gz(const char *path, const char *text, size_t len, jt_error *err)
{
    char tmp[PATH_MAX];
    jt_status st = jt_atomic_temp_name(path, tmp, sizeof tmp, err);
    gzFile f = st == JT_OK ? gzopen(tmp, "wb") : NULL;
    if (st == JT_OK && f == NULL) {
        st = jt_fail(err, JT_ERR_IO, path, 0, "", "cannot write: %s", JT_ERRNO_TEXT(errno));
    }
    if (f != NULL) {
        bool ok = len == 0 || gzwrite(f, text, (unsigned)len) == (int)len;
        ok = gzclose(f) == Z_OK && ok;
        st = ok ? jt_atomic_rename(tmp, path, err)
                : jt_fail(err, JT_ERR_IO, path, 0, "", "write failed: %s", JT_ERRNO_TEXT(errno));
        if (st != JT_OK) {
            remove(tmp);
        }
    }
    return st;
}

jt_status jt_foam_source_write(const jt_foam_source *s, jt_error *err)
{
    if (s->gz) {
        return write_gz(s->path, s->main, s->main_len, err);
    }
    jt_atomic_file f;
    jt_status st = jt_atomic_open(&f, s->path, err);
    if (st != JT_OK) {
        return st;
    }
    if (fwrite(s->main, 1, s->main_len, f.fp) != s->main_len) {
        int saved = errno;
        jt_atomic_abort(&f);
        return jt_fail(err, JT_ERR_IO, s->path, 0, "", "write failed: %s", JT_ERRNO_TEXT(saved));
    }
    return jt_atomic_commit(&f, err);
}

/* ---- expansion ---- */

typedef struct expander {
    jt_foam_source *s;
    const jt_foam_roots *roots;
    size_t cap;
    int seg_cap, file_cap, top_cap;
    jt_error *err;
} expander;

static jt_status emit(expander *x, int file, const char *src, size_t b, size_t e, int line, int top)
{
    jt_foam_source *s = x->s;
    if (e <= b) {
        return JT_OK;
    }
    while (s->len + (e - b) + 1 > x->cap) {
        char *more = realloc(s->text, 2 * x->cap + (e - b) + 1);
        if (more == NULL) {
            return jt_fail(x->err, JT_ERR_NOMEM, s->path, 0, "", "out of memory");
        }
        s->text = more;
        x->cap = 2 * x->cap + (e - b) + 1;
    }
    jt_status st = jt_grow((void **)&s->seg, &x->seg_cap, s->n_seg + 1, sizeof *s->seg, x->err);
    if (st != JT_OK) {
        return st;
    }
    s->seg[s->n_seg++] = (jt_foam_segment){s->len, s->len + (e - b), file, b, line, top};
    memcpy(s->text + s->len, src + b, e - b);
    s->len += e - b;
    s->text[s->len] = '\0';
    return JT_OK;
}

static jt_status add_file(expander *x, const char *path, int *index)
{
    jt_foam_source *s = x->s;
    jt_status st =
        jt_grow((void **)&s->files, &x->file_cap, s->n_files + 1, sizeof *s->files, x->err);
    if (st == JT_OK && (s->files[s->n_files] = strdup(path)) == NULL) {
        st = jt_fail(x->err, JT_ERR_NOMEM, path, 0, "", "out of memory");
    }
    *index = s->n_files;
    s->n_files += st == JT_OK;
    return st;
}

/* The prefixes OpenFOAM expands in an include's name that name the case's folders. */
static bool case_prefix(const char *arg, const char **rest, const char **sub)
{
    static const char *const prefixes[][2] = {{"$FOAM_CASE/", ""},
                                              {"${FOAM_CASE}/", ""},
                                              {"<case>/", ""},
                                              {"<system>/", "system/"},
                                              {"<constant>/", "constant/"}};
    for (size_t i = 0; i < sizeof prefixes / sizeof prefixes[0]; i++) {
        size_t n = strlen(prefixes[i][0]);
        if (strncmp(arg, prefixes[i][0], n) == 0) {
            *rest = arg + n;
            *sub = prefixes[i][1];
            return true;
        }
    }
    return false;
}

static bool is_etc(const jt_foam_directive *d)
{
    return strncmp(d->name, "includeEtc", 10) == 0;
}

static bool if_present(const jt_foam_directive *d)
{
    return strstr(d->name, "IfPresent") != NULL || strcmp(d->name, "sinclude") == 0;
}

/* Where directive d of file `from` reads from, into out. */
static jt_status resolve(const expander *x, const char *from, const jt_foam_directive *d, char *out,
                         size_t size)
{
    const char *rest, *sub, *etc = x->roots->etc_dir;
    if (is_etc(d)) {
        if (etc == NULL || etc[0] == '\0') {
            return jt_fail(x->err, JT_ERR_INPUT, from, d->line, "",
                           "#%s \"%s\": OpenFOAM's etc folder is not found (no "
                           "$WM_PROJECT_DIR/etc, no /usr/share/openfoam/etc), so Jettison cannot "
                           "read the file; set WM_PROJECT_DIR in cfd.environment, or write its "
                           "entries into the file",
                           d->name, d->arg);
        }
        jt_pathf(out, size, "%s/%s", etc, d->arg);
    } else if (case_prefix(d->arg, &rest, &sub)) {
        jt_pathf(out, size, "%s/%s%s", x->roots->case_dir, sub, rest);
    } else if (strchr(d->arg, '$') != NULL || d->arg[0] == '<' || d->arg[0] == '~') {
        return jt_fail(x->err, JT_ERR_INPUT, from, d->line, "",
                       "#%s \"%s\": Jettison expands only $FOAM_CASE, <case>, <system> and "
                       "<constant> in an included file's name; write the path relative to the "
                       "file",
                       d->name, d->arg);
    } else if (d->arg[0] == '/') {
        jt_pathf(out, size, "%s", d->arg);
    } else {
        char dir[PATH_MAX];
        jt_path_dirname(from, dir, sizeof dir);
        jt_pathf(out, size, "%s/%s", dir, d->arg);
    }
    return JT_OK;
}

/* A relative (or $FOAM_CASE) include must lie in the parts of the template a case copies:
 * read from anywhere else, the cases would not find it. */
static jt_status check_inside(const expander *x, const char *from, const jt_foam_directive *d,
                              const char *path)
{
    char real[PATH_MAX];
    const char *rest, *sub, *renamed = x->roots->renamed;
    if (x->roots->inside == NULL || is_etc(d) || d->arg[0] == '/' || realpath(path, real) == NULL) {
        return JT_OK;
    }
    size_t rn = renamed != NULL ? strlen(renamed) : 0;
    if (rn > 0 && case_prefix(d->arg, &rest, &sub) && strncmp(real, renamed, rn) == 0 &&
        real[rn] == '/') {
        return jt_fail(x->err, JT_ERR_INPUT, from, d->line, "",
                       "#%s \"%s\" reads the template's 0.orig/, which the cases have as 0/ "
                       "(setup writes a case's fields there): write the path relative to the "
                       "file",
                       d->name, d->arg);
    }
    for (int i = 0; x->roots->inside[i] != NULL; i++) {
        size_t n = strlen(x->roots->inside[i]);
        if (strncmp(real, x->roots->inside[i], n) == 0 && real[n] == '/') {
            return JT_OK;
        }
    }
    return jt_fail(x->err, JT_ERR_INPUT, from, d->line, "",
                   "#%s \"%s\" reads %s, outside the template's system/, constant/ and initial "
                   "fields, which are all a case copies: the cases would not find it; move the "
                   "file into the template (or name it by an absolute path)",
                   d->name, d->arg, real);
}

static jt_status expand(expander *x, int file, const char *text, size_t len, int depth, int top);

static jt_status new_top(expander *x, const jt_foam_directive *d, int *top)
{
    jt_foam_source *s = x->s;
    jt_status st = jt_grow((void **)&s->top, &x->top_cap, s->n_top + 1, sizeof *s->top, x->err);
    if (st == JT_OK) {
        s->top[s->n_top] = (jt_foam_include){d->begin, d->end, s->len, s->len};
        *top = s->n_top++;
    }
    return st;
}

/* Directive d of file `file` (at include depth `depth`): the file it reads, expanded. */
static jt_status include(expander *x, int file, const jt_foam_directive *d, int depth, int top)
{
    char path[PATH_MAX];
    const char *from = x->s->files[file];
    if (depth >= MAX_INCLUDE_DEPTH) {
        return jt_fail(x->err, JT_ERR_INPUT, from, d->line, "",
                       "#%s \"%s\": includes nested deeper than %d (a file that includes "
                       "itself?)",
                       d->name, d->arg, MAX_INCLUDE_DEPTH);
    }
    jt_status st = resolve(x, from, d, path, sizeof path);
    if (st != JT_OK || (!jt_path_is_file(path) && if_present(d))) {
        return st;
    }
    if (!jt_path_is_file(path)) {
        return jt_fail(x->err, JT_ERR_INPUT, from, d->line, "", "#%s \"%s\": no such file %s%s",
                       d->name, d->arg, path, is_etc(d) ? " in OpenFOAM's etc folder" : "");
    }
    st = check_inside(x, from, d, path);
    char *text = NULL;
    size_t len = 0;
    int index = 0;
    st = st == JT_OK ? add_file(x, path, &index) : st;
    st = st == JT_OK ? jt_foam_read_any(path, &text, &len, x->err) : st;
    st = st == JT_OK ? expand(x, index, text, len, depth + 1, top) : st;
    free(text);
    return st;
}

static jt_status expand(expander *x, int file, const char *text, size_t len, int depth, int top)
{
    size_t last = 0;
    int last_line = 1;
    for (;;) {
        jt_foam_directive d;
        jt_status st =
            jt_foam_next_include(x->s->files[file], text, len, last, last_line, &d, x->err);
        if (st != JT_OK || !d.found) {
            return st == JT_OK ? emit(x, file, text, last, len, last_line, top) : st;
        }
        st = emit(x, file, text, last, d.begin, last_line, top);
        int t = top;
        if (st == JT_OK && depth == 0) {
            st = new_top(x, &d, &t);
        }
        st = st == JT_OK ? include(x, file, &d, depth, t) : st;
        if (st != JT_OK) {
            return st;
        }
        if (depth == 0) {
            x->s->top[t].out_end = x->s->len;
        }
        last = d.end;
        last_line = d.end_line;
    }
}

static void clear_expansion(jt_foam_source *s)
{
    for (int i = 0; i < s->n_files; i++) {
        free(s->files[i]);
    }
    free(s->files);
    free(s->seg);
    free(s->top);
    free(s->text);
    s->files = NULL;
    s->seg = NULL;
    s->top = NULL;
    s->text = NULL;
    s->n_files = s->n_seg = s->n_top = 0;
    s->len = 0;
}

jt_status jt_foam_source_set(jt_foam_source *s, char *text, const jt_foam_roots *roots,
                             jt_error *err)
{
    clear_expansion(s);
    free(s->main);
    s->main = text;
    s->main_len = strlen(text);
    expander x = {s, roots, s->main_len + 1, 0, 0, 0, err};
    s->text = malloc(x.cap + 1);
    if (s->text == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, s->path, 0, "", "out of memory");
    }
    s->text[0] = '\0';
    int index;
    jt_status st = add_file(&x, s->path, &index);
    return st == JT_OK ? expand(&x, 0, s->main, s->main_len, 0, -1) : st;
}

jt_status jt_foam_source_read(const char *dir, const char *name, const jt_foam_roots *roots,
                              jt_foam_source *out, jt_error *err)
{
    memset(out, 0, sizeof *out);
    jt_pathf(out->path, sizeof out->path, "%s/%s", dir, name);
    if (!jt_path_is_file(out->path)) {
        char gz[sizeof out->path];
        jt_pathf(gz, sizeof gz, "%s/%s.gz", dir, name);
        if (jt_path_is_file(gz)) {
            memcpy(out->path, gz, sizeof gz);
            out->gz = true;
        }
    }
    char *text = NULL;
    size_t len = 0;
    if (!out->gz && !jt_path_is_file(out->path)) {
        return jt_fail(err, JT_ERR_IO, out->path, 0, "", "cannot open (nor %s.gz): %s", name,
                       JT_ERRNO_TEXT(ENOENT));
    }
    jt_status st = jt_foam_read_any(out->path, &text, &len, err);
    if (st == JT_OK && strlen(text) != len) {
        free(text);
        return jt_fail(err, JT_ERR_FORMAT, out->path, 0, "",
                       "expected a text dictionary, "
                       "found a NUL byte");
    }
    return st == JT_OK ? jt_foam_source_set(out, text, roots, err) : st;
}

void jt_foam_source_free(jt_foam_source *s)
{
    clear_expansion(s);
    free(s->main);
    s->main = NULL;
}

static const jt_foam_segment *segment_of(const jt_foam_source *s, size_t off)
{
    for (int i = 0; i < s->n_seg; i++) {
        if (off < s->seg[i].out_end) {
            return &s->seg[i];
        }
    }
    return s->n_seg > 0 ? &s->seg[s->n_seg - 1] : NULL;
}

void jt_foam_source_where(const jt_foam_source *s, size_t off, const char **path, int *line)
{
    const jt_foam_segment *g = segment_of(s, off);
    *path = s->path;
    *line = 1;
    if (g == NULL) {
        return;
    }
    *path = s->files[g->file];
    *line = g->src_line;
    for (size_t i = g->out_begin; i < off && i < s->len; i++) {
        *line += s->text[i] == '\n';
    }
}

bool jt_foam_source_main_offset(const jt_foam_source *s, size_t off, size_t *main_off, int *top)
{
    const jt_foam_segment *g = segment_of(s, off);
    *top = g != NULL ? g->top : -1;
    *main_off = g != NULL ? g->src_begin + (off - g->out_begin) : off;
    return g == NULL || g->top < 0;
}

jt_status jt_foam_source_inline(jt_foam_source *s, int top, const jt_foam_roots *roots,
                                jt_error *err)
{
    const jt_foam_include *t = &s->top[top];
    static const char note[] = " (put in place by jettison cfd setup)\n";
    size_t dl = t->end - t->begin, il = t->out_end - t->out_begin;
    size_t n = t->begin + 3 + dl + sizeof note + il + (s->main_len - t->end);
    char *text = malloc(n + 1);
    if (text == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, s->path, 0, "", "out of memory");
    }
    size_t o = 0;
    memcpy(text, s->main, t->begin);
    o = t->begin;
    memcpy(text + o, "// ", 3);
    o += 3;
    memcpy(text + o, s->main + t->begin, dl);
    o += dl;
    memcpy(text + o, note, sizeof note - 1);
    o += sizeof note - 1;
    memcpy(text + o, s->text + t->out_begin, il);
    o += il;
    memcpy(text + o, s->main + t->end, s->main_len - t->end);
    o += s->main_len - t->end;
    text[o] = '\0';
    return jt_foam_source_set(s, text, roots, err);
}

void jt_foam_etc_dir(const char *env_project_dir, char *out, size_t size)
{
    const char *dir = env_project_dir != NULL ? env_project_dir : getenv("WM_PROJECT_DIR");
    out[0] = '\0';
    if (dir != NULL && dir[0] != '\0') {
        jt_pathf(out, size, "%s/etc", dir);
        if (!jt_path_is_dir(out)) {
            out[0] = '\0';
        }
        return; /* a WM_PROJECT_DIR that is set is the one OpenFOAM uses */
    }
    if (jt_path_is_dir("/usr/share/openfoam/etc")) {
        jt_pathf(out, size, "%s", "/usr/share/openfoam/etc");
    }
}
