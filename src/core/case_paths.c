/* The files a configuration names, and the ones out of its folder: a value is a file's name when
 * it is the path, relative to the folder of the file that holds it, of an existing regular file
 * (generic, as the envelope's input hashes: a new file-valued key needs nothing here). A named
 * YAML file (a helicopter data set) is followed in turn, four levels deep at most. And the entry
 * that names a file a loader could not read, to say where it was named. */
#define _XOPEN_SOURCE 700 /* realpath */
#include "jettison/config.h"

#include "core/util.h"

#include <stdlib.h>
#include <string.h>

enum { MAX_DEPTH = 4 };

typedef struct outside_walk {
    char case_dir[4096]; /* the top file's folder, resolved */
    const jt_sink *sink;
    int found;
} outside_walk;

static void walk_file(outside_walk *w, const char *path, int depth);

static void walk_node(outside_walk *w, const jt_cfg_node *n, const char *base, int depth)
{
    const char *text = jt_cfg_node_scalar(n);
    if (text == NULL) {
        for (int i = 0; i < jt_cfg_size(n); i++) {
            walk_node(w, jt_cfg_at(n, i), base, depth);
        }
        return;
    }
    char path[1024], real[4096];
    jt_error ignored = {0};
    if (strlen(text) >= 512 || strchr(text, '\n') != NULL ||
        jt_path_join(base, text, path, sizeof path, &ignored) != JT_OK || !jt_path_is_file(path)) {
        return;
    }
    if (jt_path_outside(w->case_dir, path, real, sizeof real)) {
        w->found++;
        jt_warn(w->sink, jt_cfg_node_file(n), jt_cfg_node_line(n), jt_cfg_node_field(n),
                "'%s' is outside the case's folder %s: reading %s", text, w->case_dir, real);
    }
    walk_file(w, path, depth + 1);
}

static void walk_file(outside_walk *w, const char *path, int depth)
{
    if (depth > MAX_DEPTH || !(jt_str_ends_with(path, ".yaml") || jt_str_ends_with(path, ".yml"))) {
        return;
    }
    jt_cfg *cfg = NULL;
    jt_error ignored = {0};
    if (jt_cfg_load(path, &cfg, &ignored) != JT_OK) {
        return; /* not YAML after all, or unreadable: its loader says so */
    }
    char dir[1024];
    jt_path_dirname(path, dir, sizeof dir);
    walk_node(w, jt_cfg_root(cfg), dir, depth);
    jt_cfg_destroy(cfg);
}

int jt_cfg_warn_outside(const char *path, const jt_sink *sink)
{
    outside_walk w = {.sink = sink};
    char real[4096];
    if (realpath(path, real) == NULL) {
        return 0;
    }
    jt_path_dirname(real, w.case_dir, sizeof w.case_dir);
    walk_file(&w, path, 0);
    return w.found;
}

jt_status jt_cfg_nest(const jt_cfg_node *n, jt_error *err)
{
    if (n == NULL) {
        return err != NULL ? err->status : JT_ERR_INTERNAL;
    }
    return jt_error_nest(err, jt_cfg_node_file(n), jt_cfg_node_line(n), jt_cfg_node_column(n),
                         jt_cfg_node_field(n));
}

/* The scalar under n whose value joined to base is path; NULL when none is. A missing file
 * cannot be recognised by its existence, as the walk above does: the name itself is matched. */
static const jt_cfg_node *naming(const jt_cfg_node *n, const char *base, const char *path)
{
    const char *text = jt_cfg_node_scalar(n);
    if (text != NULL) {
        char joined[1024];
        jt_error ignored = {0};
        bool same = strlen(text) < 512 &&
                    jt_path_join(base, text, joined, sizeof joined, &ignored) == JT_OK &&
                    strcmp(joined, path) == 0;
        return same ? n : NULL;
    }
    const jt_cfg_node *found = NULL;
    for (int i = 0; found == NULL && i < jt_cfg_size(n); i++) {
        found = naming(jt_cfg_at(n, i), base, path);
    }
    return found;
}

jt_status jt_cfg_locate_file(const jt_cfg *cfg, jt_error *err)
{
    if (err == NULL || cfg == NULL || err->path[0] == '\0' || err->line > 0) {
        return err != NULL ? err->status : JT_ERR_INTERNAL;
    }
    char base[1024];
    jt_path_dirname(jt_cfg_path(cfg), base, sizeof base);
    const jt_cfg_node *n = naming(jt_cfg_root(cfg), base, err->path);
    return n != NULL ? jt_cfg_nest(n, err) : err->status;
}
