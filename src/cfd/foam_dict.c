/* OpenFOAM dictionary scanning (see foam_dict.h). The lexer follows OpenFOAM's own rules where
 * they matter for finding entries: C and C++ comments, "strings", words that may hold balanced
 * parentheses (div(phi,U) is one word), #directives with one argument, #{ ... #} verbatim code,
 * and entries that end at a ';' outside any bracket or at a sub-dictionary's closing brace. */
#define _POSIX_C_SOURCE 200809L
#include "cfd/foam_dict.h"

#include "core/util.h"

#include <ctype.h>
#include <stdlib.h>
#include <string.h>

typedef enum tok_kind { TOK_END, TOK_WORD, TOK_STRING, TOK_PUNCT, TOK_DIRECTIVE } tok_kind;

typedef struct token {
    tok_kind kind;
    size_t begin, end;
    int line;
} token;

typedef struct lexer {
    const char *path, *s;
    size_t len, pos;
    int line;
    jt_error *err;
} lexer;

static jt_status lex_fail(const lexer *lx, int line, const char *what)
{
    return jt_fail(lx->err, JT_ERR_FORMAT, lx->path, line, "", "not an OpenFOAM dictionary: %s",
                   what);
}

static void advance(lexer *lx, size_t n)
{
    for (size_t i = 0; i < n && lx->pos < lx->len; i++) {
        lx->line += lx->s[lx->pos] == '\n';
        lx->pos++;
    }
}

static bool at(const lexer *lx, size_t off, char c)
{
    return lx->pos + off < lx->len && lx->s[lx->pos + off] == c;
}

static jt_status skip_space(lexer *lx)
{
    while (lx->pos < lx->len) {
        if (isspace((unsigned char)lx->s[lx->pos])) {
            advance(lx, 1);
        } else if (at(lx, 0, '/') && at(lx, 1, '/')) {
            while (lx->pos < lx->len && lx->s[lx->pos] != '\n') {
                advance(lx, 1);
            }
        } else if (at(lx, 0, '/') && at(lx, 1, '*')) {
            int line = lx->line;
            advance(lx, 2);
            while (lx->pos < lx->len && !(at(lx, 0, '*') && at(lx, 1, '/'))) {
                advance(lx, 1);
            }
            if (lx->pos >= lx->len) {
                return lex_fail(lx, line, "a /* comment is never closed");
            }
            advance(lx, 2);
        } else {
            break;
        }
    }
    return JT_OK;
}

static jt_status lex_string(lexer *lx, token *t)
{
    advance(lx, 1);
    while (lx->pos < lx->len && lx->s[lx->pos] != '"') {
        advance(lx, lx->s[lx->pos] == '\\' ? 2 : 1);
    }
    if (lx->pos >= lx->len) {
        return lex_fail(lx, t->line, "a \"string\" is never closed");
    }
    advance(lx, 1);
    t->kind = TOK_STRING;
    return JT_OK;
}

/* #{ ... #} is code for codeStream: skipped whole, as one directive token. */
static jt_status lex_directive(lexer *lx, token *t)
{
    t->kind = TOK_DIRECTIVE;
    if (at(lx, 1, '{')) {
        advance(lx, 2);
        while (lx->pos < lx->len && !(at(lx, 0, '#') && at(lx, 1, '}'))) {
            advance(lx, 1);
        }
        if (lx->pos >= lx->len) {
            return lex_fail(lx, t->line, "a #{ code block is never closed with #}");
        }
        advance(lx, 2);
        return JT_OK;
    }
    advance(lx, 1);
    while (lx->pos < lx->len && isalnum((unsigned char)lx->s[lx->pos])) {
        advance(lx, 1);
    }
    return JT_OK;
}

/* A word may hold balanced parentheses (div(phi,U)); a number may not: 2(wall body) is a list
 * of two, as OpenFOAM's tokeniser reads it. */
static void lex_word(lexer *lx, token *t)
{
    int depth = 0;
    bool digits = true;
    t->kind = TOK_WORD;
    while (lx->pos < lx->len) {
        char c = lx->s[lx->pos];
        if (isspace((unsigned char)c) || strchr("{};\"[]", c) != NULL ||
            (c == ')' && depth == 0) || (c == '(' && digits && lx->pos > t->begin)) {
            break;
        }
        digits = digits && isdigit((unsigned char)c);
        depth += c == '(';
        depth -= c == ')';
        advance(lx, 1);
    }
}

static jt_status next_token(lexer *lx, token *t)
{
    jt_status st = skip_space(lx);
    if (st != JT_OK) {
        return st;
    }
    t->begin = lx->pos;
    t->line = lx->line;
    if (lx->pos >= lx->len) {
        t->kind = TOK_END;
        t->end = lx->pos;
        return JT_OK;
    }
    char c = lx->s[lx->pos];
    if (strchr("{};[]()", c) != NULL) {
        t->kind = TOK_PUNCT;
        advance(lx, 1);
    } else if (c == '"') {
        st = lex_string(lx, t);
    } else if (c == '#') {
        st = lex_directive(lx, t);
    } else {
        lex_word(lx, t);
    }
    t->end = lx->pos;
    return st;
}

static bool is_punct(const lexer *lx, const token *t, char c)
{
    return t->kind == TOK_PUNCT && lx->s[t->begin] == c;
}

/* A key token equal to name (a "string" key compares by its contents). */
static bool key_is(const lexer *lx, const token *t, const char *name, size_t name_len)
{
    size_t b = t->begin, e = t->end;
    if (t->kind == TOK_STRING) {
        b++;
        e--;
    } else if (t->kind != TOK_WORD) {
        return false;
    }
    return e - b == name_len && memcmp(lx->s + b, name, name_len) == 0;
}

typedef struct want {
    const char *const *names; /* path components still to match; NULL: match nothing */
    const size_t *lens;
    int n;
} want;

static jt_status scan_scope(lexer *lx, char close, want w, jt_foam_entry *out);
static void token_text(const lexer *lx, const token *t, char *buf, size_t size);

/* A value up to its ';' at bracket depth 0. */
static jt_status skip_value(lexer *lx, const token *key, size_t *semicolon)
{
    int depth = 0;
    for (;;) {
        token t;
        jt_status st = next_token(lx, &t);
        if (st != JT_OK) {
            return st;
        }
        if (t.kind == TOK_END || (depth == 0 && (is_punct(lx, &t, '}') || is_punct(lx, &t, ')')))) {
            char msg[200];
            snprintf(msg, sizeof msg, "the entry '%.*s' has no ';' at its end",
                     (int)(key->end - key->begin > 60 ? 60 : key->end - key->begin),
                     lx->s + key->begin);
            return lex_fail(lx, key->line, msg);
        }
        if (t.kind == TOK_PUNCT) {
            char c = lx->s[t.begin];
            if (c == ';' && depth == 0) {
                *semicolon = t.begin;
                return JT_OK;
            }
            depth += c == '(' || c == '[' || c == '{';
            depth -= c == ')' || c == ']' || c == '}';
        }
    }
}

/* Directives take one argument (#include "file", #inputMode merge, #remove key or (keys)). */
static jt_status skip_directive(lexer *lx, const token *d)
{
    if (lx->s[d->begin + 1] == '{') {
        return JT_OK;
    }
    size_t save = lx->pos;
    int save_line = lx->line;
    token a;
    jt_status st = next_token(lx, &a);
    if (st != JT_OK) {
        return st;
    }
    if (is_punct(lx, &a, '(')) {
        size_t semi;
        return skip_value(lx, d, &semi) == JT_OK ? JT_OK : lex_fail(lx, d->line, "bad #remove");
    }
    if (a.kind != TOK_WORD && a.kind != TOK_STRING) {
        lx->pos = save;
        lx->line = save_line;
    }
    return JT_OK;
}

static void record(jt_foam_entry *out, const token *key, bool is_dict, size_t vb, size_t ve,
                   size_t end)
{
    *out = (jt_foam_entry){.found = true, .is_dict = is_dict, .key_begin = key->begin,
                           .key_end = key->end, .value_begin = vb, .value_end = ve,
                           .entry_end = end, .line = key->line,
                           .is_pattern = key->kind == TOK_STRING};
}

static jt_status scan_entry(lexer *lx, const token *key, want w, jt_foam_entry *out)
{
    bool match = w.n > 0 && key_is(lx, key, w.names[0], w.lens[0]);
    size_t save = lx->pos;
    int save_line = lx->line;
    token v;
    jt_status st = next_token(lx, &v);
    if (st != JT_OK) {
        return st;
    }
    if (is_punct(lx, &v, '{')) {
        want inner = match && w.n > 1 ? (want){w.names + 1, w.lens + 1, w.n - 1} : (want){0};
        st = scan_scope(lx, '}', inner, out);
        if (st == JT_OK && match && w.n == 1) {
            record(out, key, true, v.begin, lx->pos, lx->pos);
        }
        return st;
    }
    lx->pos = save;
    lx->line = save_line;
    size_t semi = 0;
    st = skip_value(lx, key, &semi);
    if (st == JT_OK && match && w.n == 1) {
        record(out, key, false, key->end, semi, semi + 1);
    }
    return st;
}

static jt_status scan_scope(lexer *lx, char close, want w, jt_foam_entry *out)
{
    int open_line = lx->line;
    for (;;) {
        token t;
        jt_status st = next_token(lx, &t);
        if (st != JT_OK || out->found) {
            return st;
        }
        if (t.kind == TOK_END) {
            return close == '\0' ? JT_OK : lex_fail(lx, open_line, "a '{' is never closed");
        }
        if (close != '\0' && is_punct(lx, &t, close)) {
            return JT_OK;
        }
        if (is_punct(lx, &t, ';')) {
            continue;
        }
        if (t.kind == TOK_DIRECTIVE) {
            st = skip_directive(lx, &t);
        } else if (t.kind == TOK_WORD || t.kind == TOK_STRING) {
            st = scan_entry(lx, &t, w, out);
        } else {
            char msg[80];
            snprintf(msg, sizeof msg, "expected a keyword, found '%c'", lx->s[t.begin]);
            return lex_fail(lx, t.line, msg);
        }
        if (st != JT_OK) {
            return st;
        }
    }
}

enum { MAX_DEPTH = 16 };

jt_status jt_foam_find(const char *path, const char *text, size_t len, const char *keypath,
                       jt_foam_entry *out, jt_error *err)
{
    memset(out, 0, sizeof *out);
    const char *names[MAX_DEPTH];
    size_t lens[MAX_DEPTH];
    int n = 0;
    for (const char *p = keypath; *p != '\0' && n < MAX_DEPTH;) {
        const char *slash = strchr(p, '/');
        size_t l = slash != NULL ? (size_t)(slash - p) : strlen(p);
        names[n] = p;
        lens[n++] = l;
        p += l + (slash != NULL);
    }
    lexer lx = {path, text, len, 0, 1, err};
    return scan_scope(&lx, '\0', (want){names, lens, n}, out);
}

/* The entries directly inside a sub-dictionary, each recorded as jt_foam_find records one; a
 * directive inside it is listed too (is_dict false, key_begin..entry_end its text). */
jt_status jt_foam_children(const char *path, const char *text, const jt_foam_entry *dict,
                           jt_foam_entry **out, int *n, jt_error *err)
{
    *out = NULL;
    *n = 0;
    lexer lx = {path, text, dict->value_end - 1, dict->value_begin + 1, dict->line, err};
    int cap = 0;
    for (;;) {
        token t;
        jt_status st = next_token(&lx, &t);
        if (st != JT_OK || t.kind == TOK_END) {
            return st;
        }
        if (is_punct(&lx, &t, ';')) {
            continue;
        }
        jt_foam_entry e = {0};
        if (t.kind == TOK_DIRECTIVE) {
            st = skip_directive(&lx, &t);
            record(&e, &t, false, t.end, lx.pos, lx.pos);
        } else if (t.kind == TOK_WORD || t.kind == TOK_STRING) {
            size_t after_key = lx.pos;
            st = scan_entry(&lx, &t, (want){0}, &e);
            bool sub = lx.s[lx.pos - 1] == '}';
            record(&e, &t, sub, sub ? after_key : t.end, sub ? lx.pos : lx.pos - 1, lx.pos);
            if (sub) { /* at the '{' */
                while (e.value_begin < lx.pos && lx.s[e.value_begin] != '{') {
                    e.value_begin++;
                }
            }
        } else {
            return lex_fail(&lx, t.line, "expected a keyword");
        }
        st = st == JT_OK ? jt_grow((void **)out, &cap, *n + 1, sizeof **out, err) : st;
        if (st != JT_OK) {
            free(*out);
            *out = NULL;
            *n = 0;
            return st;
        }
        (*out)[(*n)++] = e;
    }
}

/* #include-like directives that read another file in place. */
static bool is_include(const char *name, size_t n)
{
    static const char *const names[] = {"#include", "#includeIfPresent", "#sinclude",
                                        "#includeEtc", "#includeEtcIfPresent", NULL};
    for (int i = 0; names[i] != NULL; i++) {
        if (strlen(names[i]) == n && memcmp(names[i], name, n) == 0) {
            return true;
        }
    }
    return false;
}

jt_status jt_foam_next_include(const char *path, const char *text, size_t len, size_t from,
                               int from_line, jt_foam_directive *out, jt_error *err)
{
    memset(out, 0, sizeof *out);
    lexer lx = {path, text, len, from, from_line, err};
    for (;;) {
        token t;
        jt_status st = next_token(&lx, &t);
        if (st != JT_OK || t.kind == TOK_END) {
            out->end = lx.pos;
            out->end_line = lx.line;
            return st;
        }
        if (t.kind != TOK_DIRECTIVE || !is_include(text + t.begin, t.end - t.begin)) {
            continue;
        }
        token a;
        st = next_token(&lx, &a);
        if (st != JT_OK) {
            return st;
        }
        if (a.kind != TOK_STRING && a.kind != TOK_WORD) {
            return lex_fail(&lx, t.line, "expected a file name after the #include");
        }
        out->found = true;
        snprintf(out->name, sizeof out->name, "%.*s", (int)(t.end - t.begin - 1),
                 text + t.begin + 1);
        token_text(&lx, &a, out->arg, sizeof out->arg);
        out->begin = t.begin;
        out->end = a.end;
        out->line = t.line;
        out->end_line = lx.line;
        return JT_OK;
    }
}

char *jt_foam_splice(const char *text, size_t len, size_t begin, size_t end, const char *insert)
{
    size_t ins = strlen(insert), total = begin + ins + (len - end);
    char *out = malloc(total + 1);
    if (out == NULL) {
        return NULL;
    }
    memcpy(out, text, begin);
    memcpy(out + begin, insert, ins);
    memcpy(out + begin + ins, text + end, len - end);
    out[total] = '\0';
    return out;
}

/* ---- constant/polyMesh/boundary: FoamFile { } then N ( name { type ...; } ... ) ---- */

static void token_text(const lexer *lx, const token *t, char *buf, size_t size)
{
    size_t b = t->begin + (t->kind == TOK_STRING), e = t->end - (t->kind == TOK_STRING);
    snprintf(buf, size, "%.*s", (int)(e - b), lx->s + b);
}

/* inGroups as OpenFOAM writes it: List<word> 2(wall motorBikeGroup), or (wall). */
static void read_groups(const char *v, size_t n, jt_foam_patch *p)
{
    const char *open = memchr(v, '(', n), *end = v + n;
    for (const char *s = open != NULL ? open + 1 : end; s < end && *s != ')';) {
        size_t w = strcspn(s, " \t\n\r)");
        if (w > 0 && w < sizeof p->groups[0] && p->n_groups < JT_FOAM_MAX_GROUPS) {
            snprintf(p->groups[p->n_groups++], sizeof p->groups[0], "%.*s", (int)w, s);
        }
        s += w;
        s += s < end && *s != ')';
    }
}

static jt_status read_patch(lexer *lx, const token *name, jt_foam_patch *p)
{
    memset(p, 0, sizeof *p);
    token_text(lx, name, p->name, sizeof p->name);
    p->line = name->line;
    token open;
    jt_status st = next_token(lx, &open);
    if (st != JT_OK) {
        return st;
    }
    if (!is_punct(lx, &open, '{')) {
        return lex_fail(lx, name->line, "expected '{' after the patch name");
    }
    jt_foam_entry none = {0};
    st = scan_scope(lx, '}', (want){0}, &none);
    if (st != JT_OK) {
        return st;
    }
    jt_foam_entry type;
    st = jt_foam_find(lx->path, lx->s + open.begin + 1, lx->pos - open.begin - 2, "type", &type,
                      lx->err);
    if (st == JT_OK && type.found) {
        const char *v = lx->s + open.begin + 1 + type.value_begin;
        size_t vl = type.value_end - type.value_begin;
        while (vl > 0 && isspace((unsigned char)*v)) {
            v++;
            vl--;
        }
        while (vl > 0 && isspace((unsigned char)v[vl - 1])) {
            vl--;
        }
        snprintf(p->type, sizeof p->type, "%.*s", (int)vl, v);
    }
    jt_foam_entry groups = {0};
    if (st == JT_OK) {
        st = jt_foam_find(lx->path, lx->s + open.begin + 1, lx->pos - open.begin - 2, "inGroups",
                          &groups, lx->err);
    }
    if (st == JT_OK && groups.found) {
        read_groups(lx->s + open.begin + 1 + groups.value_begin,
                    groups.value_end - groups.value_begin, p);
    }
    return st;
}

static jt_status read_patch_list(lexer *lx, jt_foam_patch **patches, int *n)
{
    int cap = 0;
    for (;;) {
        token t;
        jt_status st = next_token(lx, &t);
        if (st != JT_OK) {
            return st;
        }
        if (is_punct(lx, &t, ')')) {
            return JT_OK;
        }
        if (t.kind != TOK_WORD && t.kind != TOK_STRING) {
            return lex_fail(lx, t.line, "expected a patch name or ')'");
        }
        st = jt_grow((void **)patches, &cap, *n + 1, sizeof **patches, lx->err);
        if (st == JT_OK) {
            st = read_patch(lx, &t, &(*patches)[*n]);
        }
        if (st != JT_OK) {
            return st;
        }
        (*n)++;
    }
}

jt_status jt_foam_boundary_patches(const char *path, jt_foam_patch **patches, int *n,
                                   jt_error *err)
{
    *patches = NULL;
    *n = 0;
    jt_text txt;
    jt_status st = jt_text_read(path, 0, &txt, err);
    if (st != JT_OK) {
        return st;
    }
    lexer lx = {path, txt.data, txt.len, 0, 1, err};
    bool listed = false;
    while (st == JT_OK && !listed) {
        token t;
        st = next_token(&lx, &t);
        if (st != JT_OK || t.kind == TOK_END) {
            break;
        }
        if (is_punct(&lx, &t, '(')) {
            st = read_patch_list(&lx, patches, n);
            listed = true;
        } else if (t.kind == TOK_WORD && !isdigit((unsigned char)txt.data[t.begin])) {
            st = scan_entry(&lx, &t, (want){0}, &(jt_foam_entry){0});
        }
    }
    if (st == JT_OK && !listed) {
        st = jt_fail(err, JT_ERR_FORMAT, path, lx.line, "",
                     "expected the list of patches, N ( name { type ...; } ... )");
    }
    jt_text_free(&txt);
    if (st != JT_OK) {
        free(*patches);
        *patches = NULL;
        *n = 0;
    }
    return st;
}
