/* The content hashes that key every stored result (docs/envelope.md): each input file's
 * SHA-256, recorded once in the envelope's list of inputs, and the hashes of a case's sections
 * with the files they name. Below both the envelope's loading (envelope.c) and the parsing of
 * its series (env_case.c), so neither calls the other. */
#define _XOPEN_SOURCE 700
#include "envelope/env_case.h"

#include "jettison/clearance.h"
#include "jettison/config.h"
#include "jettison/mesh.h"

#include "core/util.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The sections of the case a trajectory depends on (phase A); clearance is phase B's. */
static const char *const SIM_SECTIONS[] = {"helicopter", "store", "interaction", "simulation"};

jt_status env_inputs_file_hash(env_inputs *in, const char *path, char hex[65], jt_error *err)
{
    for (int i = 0; i < in->n; i++) {
        if (strcmp(in->file[i].path, path) == 0) {
            memcpy(hex, in->file[i].hash, 65);
            return JT_OK;
        }
    }
    jt_status st = jt_sha256_file(path, hex, err);
    if (st == JT_OK && in->n < ENV_MAX_INPUTS && strlen(path) < sizeof in->file[0].path) {
        snprintf(in->file[in->n].path, sizeof in->file[0].path, "%s", path);
        memcpy(in->file[in->n].hash, hex, 65);
        char real[4096];
        in->file[in->n].outside = jt_path_outside(in->case_dir, path, real, sizeof real);
        in->n++;
    }
    return st;
}

/* Every scalar of n that names an existing file (relative to base) is an input: its bytes are
 * hashed, and a YAML file's own references followed (a helicopter data set). Generic on purpose:
 * a new file-valued key needs no change here. */
static jt_status hash_files(env_inputs *in, const jt_cfg_node *n, const char *base, int depth,
                            jt_sha256 *h, jt_error *err);

static jt_status hash_one_file(env_inputs *in, const char *path, int depth, jt_sha256 *h,
                               jt_error *err)
{
    char hex[65];
    jt_status st = env_inputs_file_hash(in, path, hex, err);
    if (st != JT_OK) {
        return st;
    }
    jt_sha256_update(h, hex, 64); /* not the path: a run from another folder is the same run */
    if (depth < 4 && (jt_str_ends_with(path, ".yaml") || jt_str_ends_with(path, ".yml"))) {
        jt_cfg *cfg = NULL;
        if (jt_cfg_load(path, &cfg, err) != JT_OK) {
            return JT_OK; /* not YAML after all: its bytes are hashed, that is enough */
        }
        char dir[1024];
        jt_path_dirname(path, dir, sizeof dir);
        st = hash_files(in, jt_cfg_root(cfg), dir, depth + 1, h, err);
        jt_cfg_destroy(cfg);
    }
    return st;
}

/* A file the case names outside its own folder (an absolute path, "..", a symbolic link) is
 * read, as the user may mean it, but said so once, where it is named. */
static void warn_outside(const env_inputs *in, int entry, const jt_cfg_node *n, const char *text,
                         const char *path)
{
    char real[4096];
    if (entry < in->n && in->file[entry].outside && strcmp(in->file[entry].path, path) == 0 &&
        jt_path_outside(in->case_dir, path, real, sizeof real)) {
        jt_warn(in->sink, jt_cfg_node_file(n), jt_cfg_node_line(n), jt_cfg_node_field(n),
                "'%s' is outside the case's folder %s: reading %s", text, in->case_dir, real);
    }
}

static jt_status hash_files(env_inputs *in, const jt_cfg_node *n, const char *base, int depth,
                            jt_sha256 *h, jt_error *err)
{
    const char *text = jt_cfg_node_scalar(n);
    if (text != NULL) {
        char path[1024];
        jt_error ignored = {0};
        if (strlen(text) < 512 && strchr(text, '\n') == NULL &&
            jt_path_join(base, text, path, sizeof path, &ignored) == JT_OK &&
            jt_path_is_file(path)) {
            int entry = in->n; /* a new file is recorded there, before the files it names */
            jt_status st = hash_one_file(in, path, depth, h, err);
            warn_outside(in, entry, n, text, path);
            return st;
        }
        return JT_OK;
    }
    jt_status st = JT_OK;
    for (int i = 0; i < jt_cfg_size(n) && st == JT_OK; i++) {
        st = hash_files(in, jt_cfg_at(n, i), base, depth, h, err);
    }
    return st;
}

/* Keys that only say how a result is judged, not what it is: a changed coverage warning
 * re-judges the stored flights (the summary compares their gaps with the case's limits) and
 * recomputes nothing. */
static const char *const REPORT_ONLY_KEYS[] = {"polar_coverage_warning", "coverage_warning", NULL};

/* sections of cfg (canonical YAML) + the files they name + the program version: what a result
 * computed from them depends on. */
jt_status env_sections_hash(env_inputs *in, const jt_cfg *cfg, const char *const *sections,
                            int n_sections, const char *extra, char hex[65], jt_error *err)
{
    char base[1024];
    jt_path_dirname(jt_cfg_path(cfg), base, sizeof base);
    jt_sha256 h;
    jt_sha256_init(&h);
    jt_sha256_update(&h, jt_version(), strlen(jt_version()) + 1);
    jt_status st = JT_OK;
    for (int i = 0; i < n_sections && st == JT_OK; i++) {
        char sec[65];
        const jt_cfg_node *n = jt_cfg_get(jt_cfg_root(cfg), sections[i]);
        jt_cfg_node_hash_except(n, REPORT_ONLY_KEYS, sec);
        jt_sha256_update(&h, sections[i], strlen(sections[i]) + 1);
        jt_sha256_update(&h, sec, 64);
        st = n != NULL ? hash_files(in, n, base, 0, &h, err) : JT_OK;
    }
    if (extra != NULL) {
        jt_sha256_update(&h, extra, strlen(extra) + 1);
    }
    uint8_t d[32];
    jt_sha256_final(&h, d);
    for (int i = 0; i < 32; i++) {
        snprintf(hex + 2 * i, 3, "%02x", d[i]);
    }
    return st;
}

/* store.inertia: from_mesh: the store's inertia, so its flights, depend on clearance.store and
 * its files too. Only then: every other case keeps the key it had. */
static jt_status store_mesh_hash(env_inputs *in, const jt_cfg *cfg, char hex[65], bool *used,
                                 jt_error *err)
{
    const jt_cfg_node *root = jt_cfg_root(cfg);
    const char *inertia = jt_cfg_node_scalar(jt_cfg_get(jt_cfg_get(root, "store"), "inertia"));
    const jt_cfg_node *n = jt_cfg_get(jt_cfg_get(root, "clearance"), "store");
    *used = inertia != NULL && strcmp(inertia, "from_mesh") == 0 && n != NULL;
    if (!*used) {
        return JT_OK;
    }
    char base[1024], node[65];
    jt_path_dirname(jt_cfg_path(cfg), base, sizeof base);
    jt_cfg_node_hash(n, node);
    jt_sha256 h;
    jt_sha256_init(&h);
    jt_sha256_update(&h, node, 64);
    jt_status st = hash_files(in, n, base, 0, &h, err);
    uint8_t d[32];
    jt_sha256_final(&h, d);
    for (int i = 0; i < 32; i++) {
        snprintf(hex + 2 * i, 3, "%02x", d[i]);
    }
    return st;
}

jt_status env_sim_hash(env_inputs *in, const jt_cfg *cfg, char hex[65], jt_error *err)
{
    char mesh[65];
    bool used = false;
    jt_status st = store_mesh_hash(in, cfg, mesh, &used, err);
    return st == JT_OK ? env_sections_hash(in, cfg, SIM_SECTIONS, 4, used ? mesh : NULL, hex, err)
                       : st;
}

void env_traj_setup_hash(const char drop_hash[65], const jt_danger_volume *v, char hex[65])
{
    jt_sha256 h;
    jt_sha256_init(&h);
    jt_sha256_update(&h, drop_hash, 64);
    char text[256] = "no danger volume";
    if (v != NULL) { /* exact bits: %a round-trips */
        snprintf(text, sizeof text, "%a %a %a %a %a %a %a", v->lo.x, v->lo.y, v->lo.z, v->hi.x,
                 v->hi.y, v->hi.z, v->radius);
    }
    jt_sha256_update(&h, text, strlen(text) + 1);
    uint8_t d[32];
    jt_sha256_final(&h, d);
    for (int i = 0; i < 32; i++) {
        snprintf(hex + 2 * i, 3, "%02x", d[i]);
    }
}

static void mesh_vertices_update(jt_sha256 *h, const jt_mesh *m)
{
    int n = m != NULL ? jt_mesh_vertex_count(m) : 0;
    const double *xyz = n > 0 ? jt_mesh_vertices(m) : NULL;
    char text[128];
    snprintf(text, sizeof text, "%d vertices", n);
    jt_sha256_update(h, text, strlen(text) + 1);
    for (int i = 0; xyz != NULL && i < 3 * n; i++) { /* exact bits: %a round-trips */
        int k = snprintf(text, sizeof text, "%a", xyz[i]);
        jt_sha256_update(h, text, (size_t)k + 1);
    }
}

void env_ground_hash(const jt_clear_case *cc, char hex[65])
{
    jt_sha256 h;
    jt_sha256_init(&h);
    mesh_vertices_update(&h, cc != NULL ? jt_clear_case_helicopter(cc) : NULL);
    mesh_vertices_update(&h, cc != NULL ? jt_clear_case_store(cc) : NULL);
    uint8_t d[32];
    jt_sha256_final(&h, d);
    for (int i = 0; i < 32; i++) {
        snprintf(hex + 2 * i, 3, "%02x", d[i]);
    }
}

/* A state's phase A key: its series' simulation hash and the state's exact bits; with a ground
 * also the meshes the landing and the ground check read. */
void env_state_hash(const char sim_hash[65], const char ground_hash[65], const jt_trim_query *q,
                    char hex[65])
{
    jt_sha256 h;
    jt_sha256_init(&h);
    jt_sha256_update(&h, sim_hash, 64);
    if (q->ground) {
        jt_sha256_update(&h, ground_hash, 64);
    }
    /* a manoeuvre's turn rate and n - 1, and the height above ground, are part of the state; a
       straight 1 g state without ground hashes as before they existed */
    const double v[8] = {q->V,        q->R,         q->S,      q->dt,
                         q->altitude, q->turn_rate, q->delta_n, q->height};
    int n = q->ground ? 8 : q->turn_rate != 0 || q->delta_n != 0 ? 7 : 5;
    unsigned char bytes[64];
    for (int i = 0; i < n; i++) { /* little-endian whatever the host, for portable keys */
        uint64_t b;
        memcpy(&b, &v[i], 8);
        for (int k = 0; k < 8; k++) {
            bytes[8 * i + k] = (unsigned char)(b >> (8 * k));
        }
    }
    jt_sha256_update(&h, bytes, 8 * (size_t)n);
    uint8_t d[32];
    jt_sha256_final(&h, d);
    for (int i = 0; i < 32; i++) {
        snprintf(hex + 2 * i, 3, "%02x", d[i]);
    }
}

jt_status env_path_hash(env_inputs *in, const char *path, char hex[65], jt_error *err)
{
    jt_sha256 h;
    jt_sha256_init(&h);
    jt_status st = hash_one_file(in, path, 0, &h, err);
    uint8_t d[32];
    jt_sha256_final(&h, d);
    for (int i = 0; i < 32; i++) {
        snprintf(hex + 2 * i, 3, "%02x", d[i]);
    }
    return st;
}
