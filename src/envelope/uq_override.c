/* A sample as an override of the case (docs/uncertainty.md, "Replay"). jt_cfg_merge merges maps
 * key by key but replaces a list whole, so a list on a key's path is copied from the case
 * entire, with only the sampled values changed: ejectors[0].force keeps ejectors[1]. */
#include "envelope/uq_impl.h"

#include "core/util.h"

#include <stdlib.h>
#include <string.h>

/* The override as a small tree before it is written. */
typedef struct onode {
    char *key; /* map entry's key; NULL in a list */
    char *text; /* a scalar's text; NULL for a map or a list */
    jt_cfg_kind kind;
    struct onode *kids;
    int n, cap;
} onode;

static void onode_free(onode *o)
{
    for (int i = 0; i < o->n; i++) {
        onode_free(&o->kids[i]);
    }
    free(o->kids);
    free(o->key);
    free(o->text);
}

static char *dup_str(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    return d != NULL ? memcpy(d, s, n) : NULL;
}

/* A new child of o (key NULL in a list); NULL when out of memory. */
static onode *add_kid(onode *o, const char *key, jt_cfg_kind kind)
{
    if (o->n == o->cap) {
        int cap = o->cap > 0 ? 2 * o->cap : 4;
        onode *k = realloc(o->kids, (size_t)cap * sizeof *k);
        if (k == NULL) {
            return NULL;
        }
        o->kids = k;
        o->cap = cap;
    }
    onode *c = &o->kids[o->n];
    *c = (onode){.kind = kind};
    if (key != NULL && (c->key = dup_str(key)) == NULL) {
        return NULL;
    }
    o->n++;
    return c;
}

/* A deep copy of the case's node n into o (o's key already set). */
static bool copy_node(const jt_cfg_node *n, onode *o)
{
    o->kind = jt_cfg_node_kind(n);
    if (o->kind == JT_CFG_SCALAR) {
        o->text = dup_str(jt_cfg_node_scalar(n));
        return o->text != NULL;
    }
    for (int i = 0; i < jt_cfg_size(n); i++) {
        onode *c = add_kid(o, o->kind == JT_CFG_MAP ? jt_cfg_key_at(n, i) : NULL, JT_CFG_MAP);
        if (c == NULL || !copy_node(jt_cfg_at(n, i), c)) {
            return false;
        }
    }
    return true;
}

static onode *find_kid(onode *o, const char *key)
{
    for (int i = 0; i < o->n; i++) {
        if (o->kids[i].key != NULL && strcmp(o->kids[i].key, key) == 0) {
            return &o->kids[i];
        }
    }
    return NULL;
}

/* The map entry key of o, made when absent: the case's list whole when the path goes on into
 * it, an empty map (merged key by key) otherwise. */
static onode *map_entry(onode *o, const char *key, const jt_cfg_node *cn)
{
    onode *c = find_kid(o, key);
    if (c != NULL) {
        return c;
    }
    c = add_kid(o, key, JT_CFG_MAP);
    if (c != NULL && cn != NULL && jt_cfg_node_kind(cn) != JT_CFG_MAP && !copy_node(cn, c)) {
        return NULL;
    }
    return c;
}

/* Puts text at p's path into the tree. */
static bool put(onode *root, const jt_cfg_node *case_root, const uq_param *p, const char *text)
{
    onode *o = root;
    const jt_cfg_node *cn = case_root;
    for (int i = 0; i < p->depth && o != NULL; i++) {
        const uq_step *s = &p->path[i];
        cn = cn == NULL ? NULL
                        : (s->index >= 0 ? jt_cfg_at(cn, s->index) : jt_cfg_get(cn, s->name));
        if (s->index >= 0) {
            o = s->index < o->n ? &o->kids[s->index] : NULL; /* the list is a copy: walk it */
        } else {
            o = map_entry(o, s->name, i + 1 < p->depth ? cn : NULL);
        }
    }
    if (o == NULL) {
        return false;
    }
    free(o->text);
    o->kind = JT_CFG_SCALAR;
    o->text = dup_str(text);
    return o->text != NULL;
}

/* ---- the text ------------------------------------------------------------------------------ */

typedef struct sbuf {
    char *s;
    size_t len, cap;
    bool failed;
} sbuf;

static void put_bytes(sbuf *b, const char *s, size_t n)
{
    if (b->failed) {
        return;
    }
    if (b->len + n + 1 > b->cap) {
        size_t cap = 2 * (b->len + n + 1) + 64;
        char *t = realloc(b->s, cap);
        if (t == NULL) {
            b->failed = true;
            return;
        }
        b->s = t;
        b->cap = cap;
    }
    memcpy(b->s + b->len, s, n);
    b->len += n;
    b->s[b->len] = '\0';
}

static void put_str(sbuf *b, const char *s) { put_bytes(b, s, strlen(s)); }

/* A double-quoted YAML scalar: the loader reads quoted and plain scalars alike. */
static void put_quoted(sbuf *b, const char *s)
{
    put_str(b, "\"");
    for (const unsigned char *c = (const unsigned char *)s; *c != '\0'; c++) {
        char esc[8];
        if (*c == '"' || *c == '\\') {
            snprintf(esc, sizeof esc, "\\%c", *c);
        } else if (*c < 0x20 || *c == 0x7f) {
            snprintf(esc, sizeof esc, "\\x%02x", *c);
        } else {
            snprintf(esc, sizeof esc, "%c", *c);
        }
        put_str(b, esc);
    }
    put_str(b, "\"");
}

static void emit(sbuf *b, const onode *o)
{
    if (o->kind == JT_CFG_SCALAR) {
        put_quoted(b, o->text);
        return;
    }
    put_str(b, o->kind == JT_CFG_MAP ? "{" : "[");
    for (int i = 0; i < o->n; i++) {
        put_str(b, i > 0 ? ", " : "");
        if (o->kind == JT_CFG_MAP) {
            put_str(b, o->kids[i].key); /* a plain name in the case, so plain here */
            put_str(b, ": ");
        }
        emit(b, &o->kids[i]);
    }
    put_str(b, o->kind == JT_CFG_MAP ? "}" : "]");
}

void jt_uq_value_text(const jt_uq_spec *s, int i, double v, char *out, size_t size)
{
    char num[40];
    jt_format_exact_plain(v, num, sizeof num); /* the shortest that reads back exact */
    const char *unit = s != NULL && i >= 0 && i < s->n ? s->p[i].unit : "";
    snprintf(out, size, "%s%s%s", num, unit[0] != '\0' ? " " : "", unit);
}

jt_status jt_uq_override(const jt_uq_spec *s, const jt_cfg_node *root, int j, char **text,
                         jt_error *err)
{
    double v[UQ_MAX_PARAMS];
    *text = NULL;
    jt_status st = jt_uq_sample(s, j, v, err);
    if (st != JT_OK) {
        return st;
    }
    onode tree = {.kind = JT_CFG_MAP};
    bool ok = true;
    for (int i = 0; ok && i < s->n; i++) {
        char value[80];
        jt_uq_value_text(s, i, v[i], value, sizeof value);
        ok = put(&tree, root, &s->p[i], value);
    }
    sbuf b = {0};
    if (ok) {
        emit(&b, &tree);
    }
    onode_free(&tree);
    if (!ok || b.failed) {
        free(b.s);
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "uncertainty", "no memory for sample %d's "
                       "override", j);
    }
    *text = b.s;
    return JT_OK;
}
