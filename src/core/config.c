/* The YAML configuration loader.
 *
 * libyaml's event parser feeds a recursive builder that makes a small tree of nodes; each node
 * keeps its 1-based line and column (from libyaml's 0-based marks), its dotted field path and the
 * file name, so every later complaint can say exactly where. libyaml's document API was rejected:
 * it keeps marks too, but resolves aliases into shared nodes, which would give one node two
 * different field paths.
 *
 * Choices, stated once:
 * - Field paths join map keys with '.', and sequence items as "key[i]" with i counted from 0, as
 *   jt_cfg_at counts (the line and column in each message locate the item anyway).
 * - Aliases ("*name", and so the merge key "<<: *name") are rejected with their location: a
 *   shared node would have two paths, and copies hide which line a value came from. Anchors alone
 *   are harmless and ignored.
 * - Duplicate keys are an error at the second occurrence; YAML forbids them and libyaml does not
 *   check.
 * - An empty file, or one holding only comments or "---", gives an empty map as root.
 * - Quoted scalars are read like plain ones by the typed getters ("'5'" is 5): the files are
 *   written by people, and the type wanted is known from the key.
 * - A NULL map (an optional section that is absent) has no keys: getters see every key absent.
 * - A merged document (jt_cfg_merge) is made of copies, never of shared nodes, for the same
 *   reason aliases are refused: each node keeps the one place it was written. */
#include "jettison/config.h"
#include "core/util.h"

#include <ctype.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

enum {
    MAX_DEPTH = 64,    /* deeper nesting is certainly a mistake, and recursion must stay bounded */
    MAX_KEY_EDIT = 64, /* keys longer than this get no "did you mean" suggestion */
};

struct jt_cfg_node {
    jt_cfg_kind kind;
    int line, column;
    char *scalar; /* scalars only */
    char *field;  /* dotted path, "" for the root */
    const char *file;
    int n, cap;
    jt_cfg_node **items; /* sequence items or map values, in file order */
    jt_cfg_node **keys;  /* maps only: the key scalars, parallel to items */
};

struct jt_cfg {
    char *path;
    char *text;
    size_t len;
    jt_cfg_node *root;
    char **files; /* a merged document's copies of the other file names its nodes point at */
    int n_files;
};

typedef struct builder {
    yaml_parser_t parser;
    jt_cfg *cfg;
    jt_error *err;
} builder;

/* ---- nodes ------------------------------------------------------------------------------- */

static char *str_dup_n(const char *s, size_t n)
{
    char *d = malloc(n + 1);
    if (d != NULL) {
        memcpy(d, s, n);
        d[n] = '\0';
    }
    return d;
}

static void node_free(jt_cfg_node *n)
{
    if (n == NULL) {
        return;
    }
    for (int i = 0; i < n->n; i++) {
        node_free(n->items[i]);
        if (n->keys != NULL) {
            node_free(n->keys[i]);
        }
    }
    free(n->items);
    free(n->keys);
    free(n->scalar);
    free(n->field);
    free(n);
}

static jt_status no_memory(builder *b)
{
    return jt_fail(b->err, JT_ERR_NOMEM, b->cfg->path, 0, "", "out of memory reading YAML");
}

/* A node at mark m; takes ownership of field (freed on failure). */
static jt_cfg_node *node_new(builder *b, jt_cfg_kind kind, yaml_mark_t m, char *field)
{
    jt_cfg_node *n = field != NULL ? calloc(1, sizeof *n) : NULL;
    if (n == NULL) {
        free(field);
        return NULL;
    }
    n->kind = kind;
    n->line = (int)m.line + 1;
    n->column = (int)m.column + 1;
    n->field = field;
    n->file = b->cfg->path;
    return n;
}

static bool node_push(jt_cfg_node *parent, jt_cfg_node *key, jt_cfg_node *value)
{
    if (parent->n == parent->cap) {
        int cap = parent->cap > 0 ? 2 * parent->cap : 8;
        jt_cfg_node **items = realloc(parent->items, (size_t)cap * sizeof *items);
        if (items == NULL) {
            return false;
        }
        parent->items = items;
        if (parent->kind == JT_CFG_MAP) {
            jt_cfg_node **keys = realloc(parent->keys, (size_t)cap * sizeof *keys);
            if (keys == NULL) {
                return false;
            }
            parent->keys = keys;
        }
        parent->cap = cap;
    }
    parent->items[parent->n] = value;
    if (parent->kind == JT_CFG_MAP) {
        parent->keys[parent->n] = key;
    }
    parent->n++;
    return true;
}

/* "parent.key", or "key" at the root. */
static char *field_key(const char *parent, const char *key)
{
    size_t n = strlen(parent) + strlen(key) + 2;
    char *f = malloc(n);
    if (f != NULL) {
        snprintf(f, n, "%s%s%s", parent, parent[0] != '\0' ? "." : "", key);
    }
    return f;
}

/* "parent[i]" */
static char *field_index(const char *parent, int i)
{
    size_t n = strlen(parent) + 16;
    char *f = malloc(n);
    if (f != NULL) {
        snprintf(f, n, "%s[%d]", parent, i);
    }
    return f;
}

/* ---- parsing ----------------------------------------------------------------------------- */

static jt_status syntax_error(builder *b)
{
    const yaml_parser_t *p = &b->parser;
    if (p->error == YAML_MEMORY_ERROR) {
        return no_memory(b);
    }
    const char *problem = p->problem != NULL ? p->problem : "unknown problem";
    if (p->error == YAML_READER_ERROR) {
        return jt_fail(b->err, JT_ERR_FORMAT, b->cfg->path, 0, "",
                       "YAML cannot be read at byte %zu: %s (files must be UTF-8)",
                       p->problem_offset, problem);
    }
    int line = (int)p->problem_mark.line + 1, col = (int)p->problem_mark.column + 1;
    if (p->context != NULL) {
        return jt_fail_col(b->err, JT_ERR_FORMAT, b->cfg->path, line, col, "",
                           "YAML syntax error: %s %s (from line %d, column %d)", problem,
                           p->context, (int)p->context_mark.line + 1,
                           (int)p->context_mark.column + 1);
    }
    return jt_fail_col(b->err, JT_ERR_FORMAT, b->cfg->path, line, col, "", "YAML syntax error: %s",
                       problem);
}

static jt_status next_event(builder *b, yaml_event_t *ev)
{
    if (!yaml_parser_parse(&b->parser, ev)) {
        return syntax_error(b);
    }
    return JT_OK;
}

static jt_status fail_at_mark(builder *b, yaml_mark_t m, const char *field, const char *fmt,
                              const char *arg)
{
    return jt_fail_col(b->err, JT_ERR_INPUT, b->cfg->path, (int)m.line + 1, (int)m.column + 1,
                       field, fmt, arg);
}

static jt_status parse_node(builder *b, const yaml_event_t *ev, char *field, int depth,
                            jt_cfg_node **out);

static jt_status parse_scalar(builder *b, const yaml_event_t *ev, char *field, jt_cfg_node **out)
{
    jt_cfg_node *n = node_new(b, JT_CFG_SCALAR, ev->start_mark, field);
    if (n == NULL) {
        return no_memory(b);
    }
    n->scalar = str_dup_n((const char *)ev->data.scalar.value, ev->data.scalar.length);
    if (n->scalar == NULL) {
        node_free(n);
        return no_memory(b);
    }
    *out = n;
    return JT_OK;
}

/* The next item of a sequence or value of a map; *done when the collection's end came instead. */
static jt_status parse_child(builder *b, yaml_event_type_t end, char *field, int depth,
                             jt_cfg_node **out, bool *done)
{
    yaml_event_t ev;
    jt_status st = next_event(b, &ev);
    if (st != JT_OK) {
        free(field);
        return st;
    }
    *done = ev.type == end;
    if (*done) {
        free(field);
    } else {
        st = parse_node(b, &ev, field, depth, out);
    }
    yaml_event_delete(&ev);
    return st;
}

static jt_status parse_seq(builder *b, const yaml_event_t *ev, char *field, int depth,
                           jt_cfg_node **out)
{
    jt_cfg_node *n = node_new(b, JT_CFG_SEQ, ev->start_mark, field);
    if (n == NULL) {
        return no_memory(b);
    }
    for (;;) {
        char *item_field = field_index(n->field, n->n);
        if (item_field == NULL) {
            node_free(n);
            return no_memory(b);
        }
        jt_cfg_node *item = NULL;
        bool done = false;
        jt_status st = parse_child(b, YAML_SEQUENCE_END_EVENT, item_field, depth + 1, &item, &done);
        if (st == JT_OK && !done && !node_push(n, NULL, item)) {
            node_free(item);
            st = no_memory(b);
        }
        if (st != JT_OK) {
            node_free(n);
            return st;
        }
        if (done) {
            break;
        }
    }
    *out = n;
    return JT_OK;
}

static const jt_cfg_node *find_key(const jt_cfg_node *map, const char *key)
{
    for (int i = 0; i < map->n; i++) {
        if (strcmp(map->keys[i]->scalar, key) == 0) {
            return map->keys[i];
        }
    }
    return NULL;
}

/* Reads one key; *done at the end of the map. Keys must be scalars and unique. */
static jt_status parse_key(builder *b, const jt_cfg_node *map, jt_cfg_node **key, bool *done)
{
    yaml_event_t ev;
    jt_status st = next_event(b, &ev);
    if (st != JT_OK) {
        return st;
    }
    *done = ev.type == YAML_MAPPING_END_EVENT;
    if (*done) {
        yaml_event_delete(&ev);
        return JT_OK;
    }
    if (ev.type != YAML_SCALAR_EVENT) {
        st = fail_at_mark(b, ev.start_mark, map->field, "%s", "a map key must be a plain name");
    } else {
        char *kf = field_key(map->field, (const char *)ev.data.scalar.value);
        st = kf != NULL ? parse_scalar(b, &ev, kf, key) : no_memory(b);
    }
    yaml_event_delete(&ev);
    const jt_cfg_node *first = st == JT_OK ? find_key(map, (*key)->scalar) : NULL;
    if (first != NULL) {
        st = jt_fail_col(b->err, JT_ERR_INPUT, b->cfg->path, (*key)->line, (*key)->column,
                         (*key)->field, "duplicate key '%s' (first given at line %d, column %d)",
                         (*key)->scalar, first->line, first->column);
        node_free(*key);
        *key = NULL;
    }
    return st;
}

static jt_status parse_map(builder *b, const yaml_event_t *ev, char *field, int depth,
                           jt_cfg_node **out)
{
    jt_cfg_node *n = node_new(b, JT_CFG_MAP, ev->start_mark, field);
    if (n == NULL) {
        return no_memory(b);
    }
    for (;;) {
        jt_cfg_node *key = NULL, *value = NULL;
        bool done = false;
        jt_status st = parse_key(b, n, &key, &done);
        if (st == JT_OK && !done) {
            char *vf = str_dup_n(key->field, strlen(key->field));
            st = vf != NULL ? parse_child(b, YAML_MAPPING_END_EVENT, vf, depth + 1, &value, &done)
                            : no_memory(b);
            if (st == JT_OK && done) { /* libyaml always gives a value, if only an empty one */
                st = jt_fail(b->err, JT_ERR_INTERNAL, b->cfg->path, key->line, key->field,
                             "YAML map ended after a key");
            }
            if (st == JT_OK && !node_push(n, key, value)) {
                node_free(value);
                st = no_memory(b);
            }
            if (st != JT_OK) {
                node_free(key);
            }
        }
        if (st != JT_OK) {
            node_free(n);
            return st;
        }
        if (done) {
            break;
        }
    }
    *out = n;
    return JT_OK;
}

/* Builds the node that starts with event ev; takes ownership of field. */
static jt_status parse_node(builder *b, const yaml_event_t *ev, char *field, int depth,
                            jt_cfg_node **out)
{
    if (depth > MAX_DEPTH) {
        jt_status st = jt_fail_col(b->err, JT_ERR_INPUT, b->cfg->path, (int)ev->start_mark.line + 1,
                                   (int)ev->start_mark.column + 1, field,
                                   "maps and lists nested deeper than %d levels", MAX_DEPTH);
        free(field);
        return st;
    }
    switch (ev->type) {
    case YAML_SCALAR_EVENT:
        return parse_scalar(b, ev, field, out);
    case YAML_SEQUENCE_START_EVENT:
        return parse_seq(b, ev, field, depth, out);
    case YAML_MAPPING_START_EVENT:
        return parse_map(b, ev, field, depth, out);
    case YAML_ALIAS_EVENT: {
        jt_status st = fail_at_mark(b, ev->start_mark, field,
                                    "YAML aliases (*%s) are not supported; write the value out",
                                    (const char *)ev->data.alias.anchor);
        free(field);
        return st;
    }
    default:
        free(field);
        return jt_fail_col(b->err, JT_ERR_INTERNAL, b->cfg->path, (int)ev->start_mark.line + 1,
                           (int)ev->start_mark.column + 1, "", "unexpected YAML event %d",
                           (int)ev->type);
    }
}

/* ---- documents --------------------------------------------------------------------------- */

static jt_status empty_root(builder *b, yaml_mark_t m)
{
    char *field = str_dup_n("", 0);
    b->cfg->root = node_new(b, JT_CFG_MAP, m, field);
    return b->cfg->root != NULL ? JT_OK : no_memory(b);
}

/* "---" alone, or "key:"-less empty content, is an empty plain scalar: treat it as {}. */
static bool is_empty_plain(const yaml_event_t *ev)
{
    return ev->type == YAML_SCALAR_EVENT && ev->data.scalar.length == 0 &&
           ev->data.scalar.style == YAML_PLAIN_SCALAR_STYLE;
}

static jt_status parse_root(builder *b)
{
    yaml_event_t ev;
    jt_status st = next_event(b, &ev);
    if (st != JT_OK) {
        return st;
    }
    if (is_empty_plain(&ev)) {
        st = empty_root(b, ev.start_mark);
    } else {
        char *field = str_dup_n("", 0);
        st = field != NULL ? parse_node(b, &ev, field, 0, &b->cfg->root) : no_memory(b);
    }
    yaml_event_delete(&ev);
    return st;
}

/* After the document: its end, then the stream's end; a second document is refused. */
static jt_status parse_tail(builder *b)
{
    for (int i = 0; i < 2; i++) {
        yaml_event_t ev;
        jt_status st = next_event(b, &ev);
        if (st != JT_OK) {
            return st;
        }
        if (ev.type == YAML_DOCUMENT_START_EVENT) {
            st = fail_at_mark(b, ev.start_mark, "", "%s",
                              "a second YAML document ('---'); a configuration file holds one");
        }
        yaml_event_delete(&ev);
        if (st != JT_OK) {
            return st;
        }
    }
    return JT_OK;
}

static jt_status parse_stream(builder *b)
{
    yaml_event_t ev;
    for (int i = 0; i < 2; i++) { /* STREAM-START, then DOCUMENT-START or STREAM-END */
        jt_status st = next_event(b, &ev);
        if (st != JT_OK) {
            return st;
        }
        yaml_event_type_t type = ev.type;
        yaml_mark_t m = ev.start_mark;
        yaml_event_delete(&ev);
        if (type == YAML_STREAM_END_EVENT) {
            m.line = 0;
            m.column = 0;
            return empty_root(b, m);
        }
    }
    jt_status st = parse_root(b);
    return st == JT_OK ? parse_tail(b) : st;
}

jt_status jt_cfg_parse(const char *text, size_t len, const char *name, jt_cfg **out,
                       jt_error *err)
{
    *out = NULL;
    jt_cfg *cfg = calloc(1, sizeof *cfg);
    if (cfg != NULL) {
        cfg->path = str_dup_n(name != NULL ? name : "", name != NULL ? strlen(name) : 0);
        cfg->text = str_dup_n(text, len);
        cfg->len = len;
    }
    if (cfg == NULL || cfg->path == NULL || cfg->text == NULL) {
        jt_cfg_destroy(cfg);
        return jt_fail(err, JT_ERR_NOMEM, name, 0, "", "out of memory reading YAML");
    }
    builder b = {.cfg = cfg, .err = err};
    if (!yaml_parser_initialize(&b.parser)) {
        jt_cfg_destroy(cfg);
        return jt_fail(err, JT_ERR_NOMEM, name, 0, "", "cannot start the YAML parser");
    }
    yaml_parser_set_input_string(&b.parser, (const unsigned char *)cfg->text, len);
    jt_status st = parse_stream(&b);
    yaml_parser_delete(&b.parser);
    if (st != JT_OK) {
        jt_cfg_destroy(cfg);
        return st;
    }
    *out = cfg;
    return JT_OK;
}

jt_status jt_cfg_load(const char *path, jt_cfg **out, jt_error *err)
{
    *out = NULL;
    jt_text t;
    jt_status st = jt_text_read(path, 0, &t, err);
    if (st != JT_OK) {
        return st;
    }
    st = jt_cfg_parse(t.data, t.len, path, out, err);
    jt_text_free(&t);
    return st;
}

void jt_cfg_destroy(jt_cfg *cfg)
{
    if (cfg == NULL) {
        return;
    }
    node_free(cfg->root);
    for (int i = 0; i < cfg->n_files; i++) {
        free(cfg->files[i]);
    }
    free(cfg->files);
    free(cfg->text);
    free(cfg->path);
    free(cfg);
}

/* ---- accessors --------------------------------------------------------------------------- */

const jt_cfg_node *jt_cfg_root(const jt_cfg *cfg) { return cfg != NULL ? cfg->root : NULL; }
const char *jt_cfg_path(const jt_cfg *cfg) { return cfg != NULL ? cfg->path : ""; }

const char *jt_cfg_text(const jt_cfg *cfg, size_t *len)
{
    if (len != NULL) {
        *len = cfg != NULL ? cfg->len : 0;
    }
    return cfg != NULL ? cfg->text : NULL;
}

/* NULL-safe, so a caller may ask about an optional node it did not find. */
jt_cfg_kind jt_cfg_node_kind(const jt_cfg_node *n) { return n != NULL ? n->kind : JT_CFG_MAP; }
int jt_cfg_node_line(const jt_cfg_node *n) { return n != NULL ? n->line : 0; }
int jt_cfg_node_column(const jt_cfg_node *n) { return n != NULL ? n->column : 0; }
const char *jt_cfg_node_field(const jt_cfg_node *n) { return n != NULL ? n->field : ""; }
const char *jt_cfg_node_file(const jt_cfg_node *n) { return n != NULL ? n->file : ""; }
const char *jt_cfg_node_scalar(const jt_cfg_node *n)
{
    return n != NULL && n->kind == JT_CFG_SCALAR ? n->scalar : NULL;
}

const jt_cfg_node *jt_cfg_get(const jt_cfg_node *map, const char *key)
{
    if (map == NULL || map->kind != JT_CFG_MAP) {
        return NULL;
    }
    for (int i = 0; i < map->n; i++) {
        if (strcmp(map->keys[i]->scalar, key) == 0) {
            return map->items[i];
        }
    }
    return NULL;
}

int jt_cfg_size(const jt_cfg_node *n)
{
    return n != NULL && n->kind != JT_CFG_SCALAR ? n->n : 0;
}

const jt_cfg_node *jt_cfg_at(const jt_cfg_node *n, int i)
{
    if (n == NULL || n->kind == JT_CFG_SCALAR || i < 0 || i >= n->n) {
        return NULL;
    }
    return n->items[i];
}

const char *jt_cfg_key_at(const jt_cfg_node *map, int i)
{
    if (map == NULL || map->kind != JT_CFG_MAP || i < 0 || i >= map->n) {
        return NULL;
    }
    return map->keys[i]->scalar;
}

jt_status jt_cfg_fail(const jt_cfg_node *n, jt_error *err, const char *fmt, ...)
{
    char message[sizeof err->message];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(message, sizeof message, fmt, ap);
    va_end(ap);
    if (n == NULL) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "", "%s", message);
    }
    return jt_fail_col(err, JT_ERR_INPUT, n->file, n->line, n->column, n->field, "%s", message);
}

/* ---- key checking ------------------------------------------------------------------------ */

/* Levenshtein distance, or INT_MAX for keys too long to bother with. */
static int edit_distance(const char *a, const char *b)
{
    size_t na = strlen(a), nb = strlen(b);
    if (na > MAX_KEY_EDIT || nb > MAX_KEY_EDIT) {
        return INT_MAX;
    }
    int row[MAX_KEY_EDIT + 1];
    for (size_t j = 0; j <= nb; j++) {
        row[j] = (int)j;
    }
    for (size_t i = 1; i <= na; i++) {
        int diag = row[0];
        row[0] = (int)i;
        for (size_t j = 1; j <= nb; j++) {
            int up = row[j];
            int best = diag + (a[i - 1] != b[j - 1]);
            best = up + 1 < best ? up + 1 : best;
            best = row[j - 1] + 1 < best ? row[j - 1] + 1 : best;
            row[j] = best;
            diag = up;
        }
    }
    return row[nb];
}

/* The closest name to word, if it is close enough to be a plausible typo; else NULL. */
static const char *closest_name(const char *word, const char *const *names)
{
    const char *best = NULL;
    int best_d = INT_MAX;
    for (int i = 0; names[i] != NULL; i++) {
        int d = edit_distance(word, names[i]);
        if (d < best_d) {
            best_d = d;
            best = names[i];
        }
    }
    int limit = strlen(word) <= 4 ? 1 : 2;
    return best_d <= limit ? best : NULL;
}

/* "a, b, c" followed by "; did you mean 'b'?" when one name is close to word. */
static void describe_choices(const char *word, const char *const *names, char *buf, size_t size)
{
    size_t used = 0;
    buf[0] = '\0';
    for (int i = 0; names[i] != NULL && used < size; i++) {
        int n = snprintf(buf + used, size - used, "%s%s", i > 0 ? ", " : "", names[i]);
        used = n > 0 ? used + (size_t)n : used;
    }
    const char *near = closest_name(word, names);
    if (near != NULL && used < size) {
        snprintf(buf + used, size - used, "; did you mean '%s'?", near);
    }
}

static bool name_listed(const char *name, const char *const *names)
{
    for (int i = 0; names[i] != NULL; i++) {
        if (strcmp(names[i], name) == 0) {
            return true;
        }
    }
    return false;
}

static const char *kind_name(jt_cfg_kind k)
{
    return k == JT_CFG_MAP ? "a map" : (k == JT_CFG_SEQ ? "a sequence" : "a single value");
}

jt_status jt_cfg_check_keys(const jt_cfg_node *map, const char *const *allowed, jt_error *err)
{
    if (map == NULL) {
        return JT_OK; /* an absent optional section has no unknown keys */
    }
    if (map->kind != JT_CFG_MAP) {
        return jt_cfg_fail(map, err, "expected a map of keys, found %s", kind_name(map->kind));
    }
    for (int i = 0; i < map->n; i++) {
        const jt_cfg_node *key = map->keys[i];
        if (!name_listed(key->scalar, allowed)) {
            char choices[400];
            describe_choices(key->scalar, allowed, choices, sizeof choices);
            return jt_cfg_fail(key, err, "unknown key '%s'; expected one of: %s", key->scalar,
                               choices);
        }
    }
    return JT_OK;
}

/* ---- typed getters ----------------------------------------------------------------------- */

/* map[key] as *v; *v NULL (and JT_OK) when absent and not required. */
static jt_status lookup(const jt_cfg_node *map, const char *key, bool required,
                        const jt_cfg_node **v, jt_error *err)
{
    *v = NULL;
    if (map != NULL && map->kind != JT_CFG_MAP) {
        return jt_cfg_fail(map, err, "expected a map with key '%s', found %s", key,
                           kind_name(map->kind));
    }
    *v = jt_cfg_get(map, key);
    if (*v != NULL || !required) {
        return JT_OK;
    }
    if (map == NULL) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, key, "missing required key '%s'", key);
    }
    char field[sizeof err->field];
    snprintf(field, sizeof field, "%s%s%s", map->field, map->field[0] != '\0' ? "." : "", key);
    return jt_fail_col(err, JT_ERR_INPUT, map->file, map->line, map->column, field,
                       "missing required key '%s'", key);
}

/* map[key] as a scalar's text; *text NULL when absent and not required. */
static jt_status lookup_scalar(const jt_cfg_node *map, const char *key, bool required,
                               const char *wanted, const jt_cfg_node **v, jt_error *err)
{
    jt_status st = lookup(map, key, required, v, err);
    if (st != JT_OK || *v == NULL) {
        return st;
    }
    if ((*v)->kind != JT_CFG_SCALAR) {
        return jt_cfg_fail(*v, err, "expected %s, found %s", wanted, kind_name((*v)->kind));
    }
    return JT_OK;
}

jt_status jt_cfg_string(const jt_cfg_node *map, const char *key, bool required, const char **out,
                        jt_error *err)
{
    const jt_cfg_node *v = NULL;
    jt_status st = lookup_scalar(map, key, required, "a text value", &v, err);
    if (st == JT_OK && v != NULL) {
        *out = v->scalar;
    }
    return st;
}

/* Scalar text without surrounding blanks, for number parsing. */
static void trimmed(const char *s, char *buf, size_t size)
{
    while (isspace((unsigned char)*s)) {
        s++;
    }
    snprintf(buf, size, "%s", s);
    size_t n = strlen(buf);
    while (n > 0 && isspace((unsigned char)buf[n - 1])) {
        buf[--n] = '\0';
    }
}

static jt_status node_double(const jt_cfg_node *v, double *out, jt_error *err)
{
    char buf[128];
    trimmed(v->scalar, buf, sizeof buf);
    double d = 0.0;
    if (buf[0] == '\0') {
        return jt_cfg_fail(v, err, "expected a number, found an empty value");
    }
    if (strlen(v->scalar) >= sizeof buf || !jt_parse_double(buf, &d)) {
        return jt_cfg_fail(v, err, "expected a number, found '%s'", v->scalar);
    }
    if (!isfinite(d)) {
        return jt_cfg_fail(v, err, "expected a finite number, found '%s'", v->scalar);
    }
    *out = d;
    return JT_OK;
}

jt_status jt_cfg_double(const jt_cfg_node *map, const char *key, bool required, double *out,
                        jt_error *err)
{
    const jt_cfg_node *v = NULL;
    jt_status st = lookup_scalar(map, key, required, "a number", &v, err);
    if (st == JT_OK && v != NULL) {
        st = node_double(v, out, err);
    }
    return st;
}

jt_status jt_cfg_int(const jt_cfg_node *map, const char *key, bool required, int *out,
                     jt_error *err)
{
    const jt_cfg_node *v = NULL;
    jt_status st = lookup_scalar(map, key, required, "an integer", &v, err);
    if (st != JT_OK || v == NULL) {
        return st;
    }
    char buf[64];
    trimmed(v->scalar, buf, sizeof buf);
    long n = 0;
    if (strlen(v->scalar) >= sizeof buf || !jt_parse_int(buf, &n)) {
        return jt_cfg_fail(v, err, "expected an integer, found '%s'", v->scalar);
    }
    if (n < INT_MIN || n > INT_MAX) {
        return jt_cfg_fail(v, err, "integer %ld is out of range", n);
    }
    *out = (int)n;
    return JT_OK;
}

jt_status jt_cfg_bool(const jt_cfg_node *map, const char *key, bool required, bool *out,
                      jt_error *err)
{
    static const char *const yes[] = {"true", "yes", "on"};
    static const char *const no[] = {"false", "no", "off"};
    const jt_cfg_node *v = NULL;
    jt_status st = lookup_scalar(map, key, required, "true or false", &v, err);
    if (st != JT_OK || v == NULL) {
        return st;
    }
    for (int i = 0; i < 3; i++) {
        if (jt_str_ieq(v->scalar, yes[i]) || jt_str_ieq(v->scalar, no[i])) {
            *out = jt_str_ieq(v->scalar, yes[i]);
            return JT_OK;
        }
    }
    return jt_cfg_fail(v, err, "expected true or false (or yes/no, on/off), found '%s'",
                       v->scalar);
}

jt_status jt_cfg_enum(const jt_cfg_node *map, const char *key, bool required,
                      const char *const *names, int *out, jt_error *err)
{
    const jt_cfg_node *v = NULL;
    jt_status st = lookup_scalar(map, key, required, "a name", &v, err);
    if (st != JT_OK || v == NULL) {
        return st;
    }
    for (int i = 0; names[i] != NULL; i++) {
        if (strcmp(names[i], v->scalar) == 0) {
            *out = i;
            return JT_OK;
        }
    }
    char choices[400];
    describe_choices(v->scalar, names, choices, sizeof choices);
    return jt_cfg_fail(v, err, "unknown value '%s'; expected one of: %s", v->scalar, choices);
}

/* Units errors know the text but not where it was: put the node's place on them. */
static jt_status node_quantity(const jt_cfg_node *v, const jt_units *u, const char *si_unit,
                               const char *default_unit, double *out, jt_error *err)
{
    if (v->kind != JT_CFG_SCALAR) {
        return jt_cfg_fail(v, err, "expected a number with an optional unit, found %s",
                           kind_name(v->kind));
    }
    jt_error local;
    jt_error_clear(&local);
    jt_status st = jt_units_parse(u, v->scalar, si_unit, default_unit, out, &local);
    if (st == JT_OK) {
        return JT_OK;
    }
    if (err != NULL) {
        jt_fail_at(err, local.origin, st, v->file, v->line, v->column, v->field, "%s",
                   local.message);
    }
    return st;
}

jt_status jt_cfg_quantity(const jt_cfg_node *map, const char *key, bool required,
                          const jt_units *u, const char *si_unit, const char *default_unit,
                          double *out, jt_error *err)
{
    const jt_cfg_node *v = NULL;
    jt_status st = lookup(map, key, required, &v, err);
    if (st == JT_OK && v != NULL) {
        st = node_quantity(v, u, si_unit, default_unit, out, err);
    }
    return st;
}

jt_status jt_cfg_quantity_array(const jt_cfg_node *map, const char *key, bool required,
                                const jt_units *u, const char *si_unit, const char *default_unit,
                                double *out, int n, jt_error *err)
{
    const jt_cfg_node *v = NULL;
    jt_status st = lookup(map, key, required, &v, err);
    if (st != JT_OK || v == NULL) {
        return st;
    }
    if (v->kind != JT_CFG_SEQ || v->n != n) {
        return v->kind != JT_CFG_SEQ
                   ? jt_cfg_fail(v, err, "expected a list of %d values, found %s", n,
                                 kind_name(v->kind))
                   : jt_cfg_fail(v, err, "expected a list of %d values, found %d", n, v->n);
    }
    double *tmp = malloc((size_t)(n > 0 ? n : 1) * sizeof *tmp);
    if (tmp == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, v->file, v->line, v->field, "out of memory");
    }
    for (int i = 0; i < n && st == JT_OK; i++) {
        st = node_quantity(v->items[i], u, si_unit, default_unit, &tmp[i], err);
    }
    if (st == JT_OK) {
        memcpy(out, tmp, (size_t)n * sizeof *out);
    }
    free(tmp);
    return st;
}

/* ---- frames ---- */

static bool axis_word(const char *w, jt_vec3 *out)
{
    static const struct {
        const char *word;
        jt_vec3 v;
    } words[] = {{"forward", {1, 0, 0}}, {"aft", {-1, 0, 0}}, {"right", {0, 1, 0}},
                 {"left", {0, -1, 0}},   {"down", {0, 0, 1}}, {"up", {0, 0, -1}}};
    for (size_t i = 0; i < sizeof words / sizeof words[0]; i++) {
        if (jt_str_ieq(w, words[i].word)) {
            *out = words[i].v;
            return true;
        }
    }
    return false;
}

/* [w0, w1, w2]: column j of *m is where axis j points. A word along the line of an earlier one
 * fails at its own line: the set is no frame, and the message can say which two collide. */
static jt_status axes_words(const jt_cfg_node *n, const char *what, jt_mat3 *m, jt_error *err)
{
    if (jt_cfg_size(n) != 3) {
        return jt_cfg_fail(n, err, "expected three words (where %s x, y, z point), e.g. [aft, "
                                   "right, up]", what);
    }
    jt_vec3 col[3];
    for (int j = 0; j < 3; j++) {
        const jt_cfg_node *item = jt_cfg_at(n, j);
        const char *w = jt_cfg_node_scalar(item);
        if (w == NULL || !axis_word(w, &col[j])) {
            return jt_cfg_fail(item, err, "expected one of forward, aft, right, left, down, "
                                          "up, found '%s'", w != NULL ? w : "a list or map");
        }
        for (int i = 0; i < j; i++) {
            if (fabs(jt_vec3_dot(col[i], col[j])) > 0.5) {
                return jt_cfg_fail(item, err, "%s %c ('%s') lies along %c ('%s'): name each "
                                   "line (forward/aft, right/left, down/up) once",
                                   what, "xyz"[j], w, "xyz"[i],
                                   jt_cfg_node_scalar(jt_cfg_at(n, i)));
            }
        }
        m->m[0][j] = col[j].x;
        m->m[1][j] = col[j].y;
        m->m[2][j] = col[j].z;
    }
    return JT_OK;
}

/* The words or {matrix: rows}, into *out; any orthonormal set, the caller judges its sign. */
static jt_status read_axes(const jt_cfg_node *n, const char *what, jt_mat3 *out, jt_error *err)
{
    jt_mat3 m = jt_mat3_identity();
    if (jt_cfg_node_kind(n) == JT_CFG_SEQ) {
        jt_status st = axes_words(n, what, &m, err);
        if (st != JT_OK) {
            return st;
        }
    } else {
        static const char *const keys[] = {"matrix", NULL};
        jt_status st = jt_cfg_check_keys(n, keys, err);
        const jt_cfg_node *rows = jt_cfg_get(n, "matrix");
        if (st != JT_OK) {
            return st;
        }
        if (rows == NULL || jt_cfg_node_kind(rows) != JT_CFG_SEQ || jt_cfg_size(rows) != 3) {
            return jt_cfg_fail(rows != NULL ? rows : n, err,
                               "expected 'matrix' with three rows of three numbers");
        }
        for (int i = 0; i < 3; i++) {
            const jt_cfg_node *row = jt_cfg_at(rows, i);
            if (jt_cfg_node_kind(row) != JT_CFG_SEQ || jt_cfg_size(row) != 3) {
                return jt_cfg_fail(row, err, "expected a row of three numbers");
            }
            for (int j = 0; j < 3; j++) {
                const char *t = jt_cfg_node_scalar(jt_cfg_at(row, j));
                if (t == NULL || !jt_parse_double(t, &m.m[i][j]) || !isfinite(m.m[i][j])) {
                    return jt_cfg_fail(jt_cfg_at(row, j), err, "expected a finite number");
                }
            }
        }
    }
    *out = m;
    return JT_OK;
}

jt_status jt_cfg_axes(const jt_cfg_node *n, jt_mat3 *body_from_cfd, jt_error *err)
{
    jt_mat3 m;
    jt_status st = read_axes(n, "CFD", &m, err);
    if (st != JT_OK) {
        return st;
    }
    if (!jt_mat3_is_rotation(m, 1e-6)) {
        return jt_cfg_fail(n, err, "the CFD axes do not form a right-handed orthonormal set "
                                   "(det = %.6g); check the signs",
                           jt_mat3_det(m));
    }
    *body_from_cfd = m;
    return JT_OK;
}

jt_status jt_cfg_mesh_axes(const jt_cfg_node *n, jt_mat3 *frame_from_file, bool *reflect,
                           jt_error *err)
{
    jt_mat3 m;
    jt_status st = read_axes(n, "file", &m, err);
    if (st != JT_OK) {
        return st;
    }
    jt_mat3 turned = m; /* a reflection is a rotation once one axis is turned */
    bool mirror = jt_mat3_det(m) < 0;
    for (int i = 0; i < 3 && mirror; i++) {
        turned.m[i][2] = -turned.m[i][2];
    }
    /* to the mesh loader's 1e-9, so that what passes here loads: a turn that is not a quarter
     * is attitude's business, not a matrix's of rounded entries */
    if (!jt_mat3_is_rotation(turned, 1e-9)) {
        return jt_cfg_fail(n, err, "the file's axes are not orthonormal to 1e-9 (det = %.6g): "
                                   "expected a rotation or a reflection", jt_mat3_det(m));
    }
    *frame_from_file = m;
    *reflect = mirror;
    return JT_OK;
}

/* ---- merging ----------------------------------------------------------------------------- */

/* cfg's own copy of a file name, so that nodes copied from another document name a file for as
 * long as cfg lives. NULL when out of memory. */
static const char *intern_file(jt_cfg *cfg, const char *file)
{
    if (strcmp(file, cfg->path) == 0) {
        return cfg->path;
    }
    for (int i = 0; i < cfg->n_files; i++) {
        if (strcmp(cfg->files[i], file) == 0) {
            return cfg->files[i];
        }
    }
    char **files = realloc(cfg->files, (size_t)(cfg->n_files + 1) * sizeof *files);
    if (files == NULL) {
        return NULL;
    }
    cfg->files = files;
    files[cfg->n_files] = str_dup_n(file, strlen(file));
    return files[cfg->n_files] != NULL ? files[cfg->n_files++] : NULL;
}

/* A childless copy of src (kind, place, scalar text) with room for n children; NULL when out of
 * memory. */
static jt_cfg_node *node_like(jt_cfg *cfg, const jt_cfg_node *src, int n)
{
    jt_cfg_node *d = calloc(1, sizeof *d);
    if (d == NULL) {
        return NULL;
    }
    d->kind = src->kind;
    d->line = src->line;
    d->column = src->column;
    d->field = str_dup_n(src->field, strlen(src->field));
    d->file = intern_file(cfg, src->file != NULL ? src->file : "");
    d->scalar = src->scalar != NULL ? str_dup_n(src->scalar, strlen(src->scalar)) : NULL;
    if (n > 0) {
        d->cap = n;
        d->items = calloc((size_t)n, sizeof *d->items);
        d->keys = src->kind == JT_CFG_MAP ? calloc((size_t)n, sizeof *d->keys) : NULL;
    }
    bool ok = d->field != NULL && d->file != NULL && (src->scalar == NULL || d->scalar != NULL) &&
              (n == 0 || (d->items != NULL && (src->kind != JT_CFG_MAP || d->keys != NULL)));
    if (!ok) {
        node_free(d);
        return NULL;
    }
    return d;
}

/* Appends key (NULL in a sequence) and value to a node made with room for them, taking both:
 * on failure (a NULL from an earlier copy) both are freed. */
static bool push_copies(jt_cfg_node *parent, jt_cfg_node *key, jt_cfg_node *value)
{
    if (value != NULL && (key != NULL || parent->kind != JT_CFG_MAP) &&
        node_push(parent, key, value)) {
        return true;
    }
    node_free(key);
    node_free(value);
    return false;
}

/* A deep copy of src into cfg; NULL when out of memory. Recursion is bounded by the depth the
 * parser allowed. */
static jt_cfg_node *node_copy(jt_cfg *cfg, const jt_cfg_node *src)
{
    jt_cfg_node *d = node_like(cfg, src, src->n);
    bool ok = d != NULL;
    for (int i = 0; ok && i < src->n; i++) {
        jt_cfg_node *key = src->keys != NULL ? node_copy(cfg, src->keys[i]) : NULL;
        ok = push_copies(d, key, node_copy(cfg, src->items[i]));
    }
    if (!ok) {
        node_free(d);
        return NULL;
    }
    return d;
}

static int key_index(const jt_cfg_node *map, const char *key)
{
    for (int i = 0; map != NULL && i < map->n; i++) {
        if (strcmp(map->keys[i]->scalar, key) == 0) {
            return i;
        }
    }
    return -1;
}

static bool skipped(const char *key, const char *const *skip)
{
    return skip != NULL && name_listed(key, skip);
}

/* base's entries in base's order, each overridden or merged from over (NULL: no entries), then
 * over's new keys in over's order. skip applies to base's keys. The merged map and the key of a
 * merged entry keep base's place; a replaced value comes with over's key, so that the key and
 * its value name the same line. NULL when out of memory. */
static jt_cfg_node *merge_maps(jt_cfg *cfg, const jt_cfg_node *base, const jt_cfg_node *over,
                               const char *const *skip)
{
    int n_over = over != NULL ? over->n : 0;
    jt_cfg_node *d = node_like(cfg, base, base->n + n_over);
    bool ok = d != NULL;
    for (int i = 0; ok && i < base->n; i++) {
        if (skipped(base->keys[i]->scalar, skip)) {
            continue;
        }
        const jt_cfg_node *b = base->items[i];
        int j = key_index(over, base->keys[i]->scalar);
        const jt_cfg_node *o = j >= 0 ? over->items[j] : NULL;
        bool both_maps = o != NULL && o->kind == JT_CFG_MAP && b->kind == JT_CFG_MAP;
        const jt_cfg_node *key = o == NULL || both_maps ? base->keys[i] : over->keys[j];
        jt_cfg_node *value = both_maps ? merge_maps(cfg, b, o, NULL)
                                       : node_copy(cfg, o != NULL ? o : b);
        ok = push_copies(d, node_copy(cfg, key), value);
    }
    for (int j = 0; ok && j < n_over; j++) {
        int i = key_index(base, over->keys[j]->scalar);
        if (i < 0 || skipped(over->keys[j]->scalar, skip)) {
            ok = push_copies(d, node_copy(cfg, over->keys[j]), node_copy(cfg, over->items[j]));
        }
    }
    if (!ok) {
        node_free(d);
        return NULL;
    }
    return d;
}

static jt_cfg_node *merge_root(jt_cfg *cfg, const jt_cfg_node *root, const jt_cfg_node *overlay,
                               const char *const *skip)
{
    if (root->kind == JT_CFG_MAP) {
        return merge_maps(cfg, root, overlay, skip);
    }
    return node_copy(cfg, overlay != NULL ? overlay : root);
}

jt_status jt_cfg_merge(const jt_cfg *base, const jt_cfg_node *overlay, const char *const *skip,
                       jt_cfg **out, jt_error *err)
{
    *out = NULL;
    if (overlay != NULL && overlay->kind != JT_CFG_MAP) {
        return jt_cfg_fail(overlay, err, "expected a map of values to merge over '%s', found %s",
                           base->path, kind_name(overlay->kind));
    }
    jt_cfg *cfg = calloc(1, sizeof *cfg);
    if (cfg != NULL) {
        cfg->path = str_dup_n(base->path, strlen(base->path));
        cfg->text = str_dup_n(base->text, base->len);
        cfg->len = base->len;
    }
    if (cfg != NULL && cfg->path != NULL && cfg->text != NULL) {
        cfg->root = merge_root(cfg, base->root, overlay, skip);
    }
    if (cfg == NULL || cfg->root == NULL) {
        jt_cfg_destroy(cfg);
        return jt_fail(err, JT_ERR_NOMEM, base->path, 0, "", "out of memory merging YAML");
    }
    *out = cfg;
    return JT_OK;
}

/* ---- canonical hash ---------------------------------------------------------------------- */

/* The canonical form: each node is a tag byte ('S' scalar, 'Q' sequence, 'M' map) and a count
 * (bytes of a scalar, entries of a collection) as 8 bytes big-endian; then a scalar's bytes, a
 * sequence's items in order, or a map's entries by key in bytewise order, each entry the key as
 * a scalar and then its value. Counts make it unambiguous: no text can end a string early. */
static void hash_head(jt_sha256 *h, char tag, size_t count)
{
    uint8_t b[9];
    b[0] = (uint8_t)tag;
    for (int i = 0; i < 8; i++) {
        b[1 + i] = (uint8_t)((uint64_t)count >> (56 - 8 * i));
    }
    jt_sha256_update(h, b, sizeof b);
}

static void hash_text(jt_sha256 *h, const char *s)
{
    size_t n = strlen(s);
    hash_head(h, 'S', n);
    jt_sha256_update(h, s, n);
}

/* The map's entry whose key follows prev (NULL: the first) bytewise, or -1. Selection rather
 * than a sort: hashing cannot fail for want of memory, and configuration maps are small. Keys
 * are unique (the parser refuses duplicates; merging keeps them unique). */
static int next_key(const jt_cfg_node *map, const char *prev)
{
    int best = -1;
    for (int i = 0; i < map->n; i++) {
        const char *k = map->keys[i]->scalar;
        if ((prev == NULL || strcmp(k, prev) > 0) &&
            (best < 0 || strcmp(k, map->keys[best]->scalar) < 0)) {
            best = i;
        }
    }
    return best;
}

static void hash_node(jt_sha256 *h, const jt_cfg_node *n, const char *const *skip)
{
    if (n->kind == JT_CFG_SCALAR) {
        hash_text(h, n->scalar);
        return;
    }
    int count = n->n;
    for (int k = 0; n->kind == JT_CFG_MAP && k < n->n; k++) {
        count -= skipped(n->keys[k]->scalar, skip);
    }
    hash_head(h, n->kind == JT_CFG_SEQ ? 'Q' : 'M', (size_t)count);
    const char *prev = NULL;
    for (int k = 0; k < n->n; k++) {
        int i = k;
        if (n->kind == JT_CFG_MAP) {
            i = next_key(n, prev);
            if (i < 0) {
                break; /* only with duplicate keys, which no document holds */
            }
            prev = n->keys[i]->scalar;
            if (skipped(prev, skip)) {
                continue;
            }
            hash_text(h, prev);
        }
        hash_node(h, n->items[i], skip);
    }
}

void jt_cfg_node_hash(const jt_cfg_node *n, char hex[65])
{
    jt_cfg_node_hash_except(n, NULL, hex);
}

void jt_cfg_node_hash_except(const jt_cfg_node *n, const char *const *skip, char hex[65])
{
    jt_sha256 h;
    jt_sha256_init(&h);
    if (n != NULL) {
        hash_node(&h, n, skip);
    } else {
        hash_head(&h, 'M', 0);
    }
    uint8_t d[32];
    jt_sha256_final(&h, d);
    for (int i = 0; i < 32; i++) {
        snprintf(hex + 2 * i, 3, "%02x", d[i]);
    }
}
