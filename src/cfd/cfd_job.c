/* The `cfd:` section of a configuration, read once into plain settings and a list of cases.
 * Schema: docs/cfd.md. Everything that can be checked before a single program runs is checked
 * here, with the line and column of the key at fault: the template folder and its fields, the
 * mesh path, the angle list, the command vectors. */
#define _XOPEN_SOURCE 700 /* realpath */
#include "cfd/cfd_impl.h"
#include "cfd/foam_dict.h"
#include "cfd/foam_source.h"
#include "jettison/config.h"
#include "jettison/units.h"

#include "core/util.h"

#include <dirent.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *const cfd_keys[] = {
    "template", "work_dir", "angles", "speed", "density", "cfd_axes", "farfield", "patches",
    "cofr", "probes", "iterations", "mesh", "commands", "environment", "timeout", "slurm", NULL};

static jt_cfd_job *job_new(void)
{
    jt_cfd_job *job = calloc(1, sizeof *job);
    if (job != NULL) {
        job->body_from_cfd = jt_mat3_identity();
        snprintf(job->farfield[0], sizeof job->farfield[0], "farfield");
        job->n_farfield = 1;
    }
    return job;
}

static void free_commands(jt_cfd_commands *c)
{
    for (int i = 0; i < c->n; i++) {
        for (int j = 0; j < c->cmd[i].argc; j++) {
            free(c->cmd[i].argv[j]);
        }
    }
    c->n = 0;
}

void jt_cfd_job_destroy(jt_cfd_job *job)
{
    if (job != NULL) {
        free_commands(&job->mesh_commands);
        free_commands(&job->commands);
        free(job->cases);
        free(job);
    }
}

/* A folder from the file, relative to the configuration's folder, made absolute: cases link to
 * the mesh and the SLURM script runs from anywhere. */
static jt_status get_dir(const jt_cfg_node *map, const char *key, const char *base,
                         const char *dflt, bool must_exist, char *out, size_t size,
                         jt_error *err)
{
    const char *rel = dflt;
    jt_status st = jt_cfg_string(map, key, dflt == NULL, &rel, err);
    char joined[PATH_MAX], base_abs[PATH_MAX];
    if (realpath(base, base_abs) == NULL) {
        snprintf(base_abs, sizeof base_abs, "%s", base);
    }
    if (st == JT_OK) {
        st = jt_path_join(base_abs, rel, joined, sizeof joined, err);
    }
    if (st != JT_OK) {
        return st;
    }
    const jt_cfg_node *n = jt_cfg_get(map, key) != NULL ? jt_cfg_get(map, key) : map;
    if (must_exist && !jt_path_is_dir(joined)) {
        return jt_cfg_fail(n, err, "expected a folder, '%s' is not one", joined);
    }
    char real[PATH_MAX];
    if (must_exist && realpath(joined, real) != NULL) {
        snprintf(joined, sizeof joined, "%s", real);
    }
    if (strlen(joined) >= size) {
        return jt_cfg_fail(n, err, "path too long");
    }
    snprintf(out, size, "%s", joined);
    return JT_OK;
}

static jt_status read_command(const jt_cfg_node *n, jt_cfd_command *c, jt_error *err)
{
    if (jt_cfg_node_kind(n) != JT_CFG_SEQ || jt_cfg_size(n) < 1 ||
        jt_cfg_size(n) > JT_CFD_MAX_ARGS) {
        return jt_cfg_fail(n, err, "expected a command as a list [program, arg, ...] of 1 to %d "
                                   "words (run as given, never through a shell)",
                           JT_CFD_MAX_ARGS);
    }
    for (int j = 0; j < jt_cfg_size(n); j++) {
        const char *w = jt_cfg_node_scalar(jt_cfg_at(n, j));
        if (w == NULL || (j == 0 && w[0] == '\0')) {
            return jt_cfg_fail(jt_cfg_at(n, j), err, "expected a word");
        }
        c->argv[j] = strdup(w);
        if (c->argv[j] == NULL) {
            return jt_cfg_fail(n, err, "out of memory");
        }
        c->argc = j + 1;
    }
    c->argv[c->argc] = NULL;
    return JT_OK;
}

static jt_status read_commands(const jt_cfg_node *n, jt_cfd_commands *out, jt_error *err)
{
    if (jt_cfg_node_kind(n) != JT_CFG_SEQ || jt_cfg_size(n) < 1 ||
        jt_cfg_size(n) > JT_CFD_MAX_COMMANDS) {
        return jt_cfg_fail(n, err, "expected a list of 1 to %d commands, each [program, arg, ...]",
                           JT_CFD_MAX_COMMANDS);
    }
    for (int i = 0; i < jt_cfg_size(n); i++) {
        jt_status st = read_command(jt_cfg_at(n, i), &out->cmd[i], err);
        out->n = i + (st == JT_OK || out->cmd[i].argc > 0);
        if (st != JT_OK) {
            return st;
        }
    }
    return JT_OK;
}

static jt_status add_command(jt_cfd_commands *c, const char *const *words, jt_error *err)
{
    jt_cfd_command *cmd = &c->cmd[c->n++];
    for (int j = 0; words[j] != NULL; j++) {
        cmd->argv[j] = strdup(words[j]);
        if (cmd->argv[j] == NULL) {
            return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "out of memory");
        }
        cmd->argc = j + 1;
    }
    cmd->argv[cmd->argc] = NULL;
    return JT_OK;
}

/* The solver is the template's controlDict `application`, as OpenFOAM's own scripts take it. */
static jt_status default_commands(jt_cfd_job *job, jt_error *err)
{
    char path[1024];
    jt_pathf(path, sizeof path, "%s/system/controlDict", job->template_dir);
    jt_text t;
    jt_status st = jt_text_read(path, 0, &t, err);
    jt_foam_entry app;
    if (st == JT_OK) {
        st = jt_foam_find(path, t.data, t.len, "application", &app, err);
    }
    if (st == JT_OK && !app.found) {
        st = jt_fail(err, JT_ERR_INPUT, path, 0, "application",
                     "no 'application' entry naming the solver; add one or give cfd.commands");
    }
    char solver[128] = "";
    if (st == JT_OK) {
        int n = sscanf(t.data + app.value_begin, " %127[A-Za-z0-9_.-]", solver);
        if (n != 1) {
            st = jt_fail(err, JT_ERR_INPUT, path, app.line, "application",
                         "expected a solver name");
        }
    }
    if (st == JT_OK) {
        st = add_command(&job->commands, (const char *const[]){"potentialFoam", "-writep", NULL},
                         err);
    }
    if (st == JT_OK) {
        st = add_command(&job->commands, (const char *const[]){solver, NULL}, err);
    }
    if (t.data != NULL) {
        jt_text_free(&t);
    }
    return st;
}

/* A patch name as OpenFOAM's words are (no blanks, no '/' of a key path, no punctuation of its
 * dictionaries), that fits. */
static bool patch_name_ok(const char *w)
{
    return w != NULL && w[0] != '\0' && strlen(w) < 128 && strpbrk(w, " \t/(){};\"") == NULL;
}

static jt_status read_names(const jt_cfg_node *n, char (*names)[128], int max, int *count,
                            jt_error *err)
{
    if (jt_cfg_node_kind(n) != JT_CFG_SEQ || jt_cfg_size(n) < 1 || jt_cfg_size(n) > max) {
        return jt_cfg_fail(n, err, "expected a list of 1 to %d patch names", max);
    }
    for (int i = 0; i < jt_cfg_size(n); i++) {
        const char *w = jt_cfg_node_scalar(jt_cfg_at(n, i));
        if (!patch_name_ok(w)) {
            return jt_cfg_fail(jt_cfg_at(n, i), err, "expected a patch name");
        }
        snprintf(names[i], 128, "%s", w);
    }
    *count = jt_cfg_size(n);
    return JT_OK;
}

static jt_status read_points(const jt_cfg_node *n, const jt_units *u, jt_cfd_job *job,
                             jt_error *err)
{
    if (jt_cfg_node_kind(n) != JT_CFG_SEQ || jt_cfg_size(n) > JT_CFD_MAX_PROBES) {
        return jt_cfg_fail(n, err, "expected a list of up to %d points [x, y, z] (m, CFD axes)",
                           JT_CFD_MAX_PROBES);
    }
    for (int i = 0; i < jt_cfg_size(n); i++) {
        /* one-key map trick: the getters take map + key, so read the item through its parent */
        const jt_cfg_node *item = jt_cfg_at(n, i);
        if (jt_cfg_node_kind(item) != JT_CFG_SEQ || jt_cfg_size(item) != 3) {
            return jt_cfg_fail(item, err, "expected a point [x, y, z] (m, CFD axes)");
        }
        double p[3];
        for (int k = 0; k < 3; k++) {
            const char *s = jt_cfg_node_scalar(jt_cfg_at(item, k));
            jt_status st = s != NULL ? jt_units_parse(u, s, "m", "m", &p[k], err) : JT_ERR_INPUT;
            if (st != JT_OK || !isfinite(p[k])) {
                jt_error_clear(err);
                return jt_cfg_fail(jt_cfg_at(item, k), err, "expected a length, e.g. 0.5 or "
                                                            "0.5 m");
            }
        }
        job->probes_cfd[i] = (jt_vec3){p[0], p[1], p[2]};
    }
    job->n_probes = jt_cfg_size(n);
    return JT_OK;
}

static jt_status read_environment(const jt_cfg_node *n, jt_cfd_job *job, jt_error *err)
{
    if (jt_cfg_node_kind(n) != JT_CFG_MAP || jt_cfg_size(n) > JT_CFD_MAX_ENV) {
        return jt_cfg_fail(n, err, "expected a map of up to %d NAME: value variables",
                           JT_CFD_MAX_ENV);
    }
    for (int i = 0; i < jt_cfg_size(n); i++) {
        const char *k = jt_cfg_key_at(n, i), *v = jt_cfg_node_scalar(jt_cfg_at(n, i));
        bool ok = k != NULL && k[0] != '\0' && strlen(k) < 64 && strchr(k, '=') == NULL;
        if (!ok || v == NULL || strlen(v) >= 512) {
            return jt_cfg_fail(jt_cfg_at(n, i), err, "expected NAME: value");
        }
        snprintf(job->env_name[i], 64, "%s", k);
        snprintf(job->env_value[i], 512, "%s", v);
    }
    job->n_env = jt_cfg_size(n);
    return JT_OK;
}

/* #SBATCH values go into a script: only characters that cannot end or extend its line. */
static jt_status slurm_word(const jt_cfg_node *map, const char *key, char *out, size_t size,
                            jt_error *err)
{
    const char *v = NULL;
    jt_status st = jt_cfg_string(map, key, false, &v, err);
    if (st != JT_OK || v == NULL) {
        return st;
    }
    if (strlen(v) >= size || strspn(v, "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                       "0123456789_.:,=@/+-") != strlen(v)) {
        return jt_cfg_fail(jt_cfg_get(map, key), err, "expected a SLURM value of letters, "
                                                      "digits and _.:,=@/+- only");
    }
    snprintf(out, size, "%s", v);
    return JT_OK;
}

static jt_status read_slurm(const jt_cfg_node *n, jt_cfd_slurm *s, jt_error *err)
{
    static const char *const keys[] = {"partition", "time", "account", "cpus_per_task",
                                       "max_parallel", NULL};
    s->cpus_per_task = 1;
    jt_status st = jt_cfg_check_keys(n, keys, err);
    if (st == JT_OK) {
        st = slurm_word(n, "partition", s->partition, sizeof s->partition, err);
    }
    if (st == JT_OK) {
        st = slurm_word(n, "time", s->time, sizeof s->time, err);
    }
    if (st == JT_OK) {
        st = slurm_word(n, "account", s->account, sizeof s->account, err);
    }
    if (st == JT_OK) {
        st = jt_cfg_int(n, "cpus_per_task", false, &s->cpus_per_task, err);
    }
    if (st == JT_OK) {
        st = jt_cfg_int(n, "max_parallel", false, &s->max_parallel, err);
    }
    if (st == JT_OK && (s->cpus_per_task < 1 || s->max_parallel < 0)) {
        st = jt_cfg_fail(n, err, "expected cpus_per_task >= 1 and max_parallel >= 0");
    }
    return st;
}

/* ---- the angle list ---- */

static jt_status push_case(jt_cfd_job *job, int *cap, double a, double b, const char *where,
                           int line, jt_error *err)
{
    if (!isfinite(a) || !isfinite(b) || a < -90 || a > 90 || b < -180 || b > 180) {
        return jt_fail(err, JT_ERR_INPUT, where, line, "angles",
                       "expected alpha in [-90, 90] and beta in [-180, 180] deg, found %g, %g",
                       a, b);
    }
    jt_status st = jt_grow((void **)&job->cases, cap, job->n_cases + 1, sizeof *job->cases, err);
    if (st != JT_OK) {
        return st;
    }
    jt_cfd_case_def *c = &job->cases[job->n_cases];
    memset(c, 0, sizeof *c);
    c->alpha_deg = a;
    c->beta_deg = b;
    snprintf(c->where, sizeof c->where, "%s", where != NULL ? where : "");
    c->line = line;
    snprintf(c->name, sizeof c->name, "a%.10g_b%.10g", a, b);
    for (int i = 0; i < job->n_cases; i++) {
        if (strcmp(job->cases[i].name, c->name) == 0) {
            return jt_fail(err, JT_ERR_INPUT, where, line, "angles",
                           "alpha %g, beta %g is listed twice", a, b);
        }
    }
    job->n_cases++;
    return JT_OK;
}

static jt_status angles_from_list(jt_cfd_job *job, const jt_cfg_node *n, jt_error *err)
{
    int cap = 0;
    for (int i = 0; i < jt_cfg_size(n); i++) {
        const jt_cfg_node *item = jt_cfg_at(n, i);
        double ab[2];
        bool ok = jt_cfg_node_kind(item) == JT_CFG_SEQ && jt_cfg_size(item) == 2;
        for (int k = 0; ok && k < 2; k++) {
            const char *s = jt_cfg_node_scalar(jt_cfg_at(item, k));
            ok = s != NULL && jt_parse_double(s, &ab[k]);
        }
        if (!ok) {
            return jt_cfg_fail(item, err, "expected a pair [alpha, beta] in degrees");
        }
        jt_status st = push_case(job, &cap, ab[0], ab[1], jt_cfg_node_file(item),
                                 jt_cfg_node_line(item), err);
        if (st != JT_OK) {
            return st;
        }
    }
    return JT_OK;
}

static jt_status angles_from_csv(jt_cfd_job *job, const char *path, jt_error *err)
{
    jt_text t;
    jt_status st = jt_text_read(path, 0, &t, err);
    if (st != JT_OK) {
        return st;
    }
    int cap = 0, ca = -1, cb = -1;
    char *line;
    while (st == JT_OK && (line = jt_text_next_line(&t, NULL)) != NULL) {
        char *hash = strchr(line, '#');
        if (hash != NULL) {
            *hash = '\0';
        }
        if (jt_str_trim(line)[0] == '\0') {
            continue;
        }
        char *f[64];
        int nf = jt_csv_split(line, f, 64);
        if (ca < 0) {
            ca = jt_csv_column(f, nf, "alpha_deg");
            cb = jt_csv_column(f, nf, "beta_deg");
            if (ca < 0 || cb < 0) {
                st = jt_fail(err, JT_ERR_FORMAT, path, t.line, "",
                             "expected a header with columns alpha_deg and beta_deg");
            }
            continue;
        }
        double a, b;
        if (nf <= (ca > cb ? ca : cb) || !jt_parse_double(f[ca], &a) ||
            !jt_parse_double(f[cb], &b)) {
            st = jt_fail(err, JT_ERR_FORMAT, path, t.line, "",
                         "expected numbers in the alpha_deg and beta_deg columns");
            continue;
        }
        st = push_case(job, &cap, a, b, path, t.line, err);
    }
    if (st == JT_OK && job->n_cases == 0) {
        st = jt_fail(err, JT_ERR_INPUT, path, 0, "", "no angle pairs in the file");
    }
    jt_text_free(&t);
    return st;
}

static jt_status read_angles(jt_cfd_job *job, const jt_cfg_node *sec, const char *base,
                             jt_error *err)
{
    const jt_cfg_node *n = jt_cfg_get(sec, "angles");
    if (n == NULL) {
        return jt_cfg_fail(sec, err, "missing key 'angles': a table (alpha_deg,beta_deg) or a "
                                     "list of [alpha, beta] pairs in degrees");
    }
    if (jt_cfg_node_kind(n) == JT_CFG_SEQ) {
        return angles_from_list(job, n, err);
    }
    const char *file = jt_cfg_node_scalar(n);
    if (file == NULL) {
        return jt_cfg_fail(n, err, "expected a table file (alpha_deg,beta_deg) or a list of "
                                   "[alpha, beta] pairs in degrees, found a map");
    }
    char path[1024];
    jt_status st = jt_path_join(base, file, path, sizeof path, err);
    st = st == JT_OK ? angles_from_csv(job, path, err) : st;
    return st == JT_OK ? JT_OK : jt_error_locate(err, jt_cfg_node_file(n), jt_cfg_node_line(n),
                                                 "cfd.angles");
}

/* U_cfd = -V body_from_cfd^T d(alpha, beta) (docs/frames.md). */
static void finish_cases(jt_cfd_job *job)
{
    for (int i = 0; i < job->n_cases; i++) {
        jt_cfd_case_def *c = &job->cases[i];
        jt_vec3 d = jt_dir_from_angles_deg(c->alpha_deg, c->beta_deg);
        c->u_cfd = jt_vec3_scale(jt_mat3_apply(jt_mat3_transpose(job->body_from_cfd), d), -job->speed);
        c->u_cfd = jt_vec3_add(c->u_cfd, (jt_vec3){0, 0, 0}); /* -0 -> 0 in the files */
        jt_pathf(c->dir, sizeof c->dir, "%s/%s", job->work_dir, c->name);
    }
}

/* ---- the template ---- */

static jt_status check_template(jt_cfd_job *job, const jt_cfg_node *sec, jt_error *err)
{
    char path[1024];
    jt_pathf(path, sizeof path, "%s/system/controlDict", job->template_dir);
    if (!jt_path_is_file(path)) {
        return jt_cfg_fail(jt_cfg_get(sec, "template"), err,
                           "'%s' is not an OpenFOAM case: it has no system/controlDict",
                           job->template_dir);
    }
    jt_pathf(path, sizeof path, "%s/0", job->template_dir);
    snprintf(job->zero_dir, sizeof job->zero_dir, "%s", jt_path_is_dir(path) ? "0" : "0.orig");
    jt_pathf(path, sizeof path, "%s/%s", job->template_dir, job->zero_dir);
    if (!jt_path_is_dir(path)) {
        return jt_cfg_fail(jt_cfg_get(sec, "template"), err,
                           "'%s' has no initial fields (a 0/ or 0.orig/ folder)",
                           job->template_dir);
    }
    return jt_cfd_check_fields(job, err);
}

static jt_status read_mesh(jt_cfd_job *job, const jt_cfg_node *sec, const char *base,
                           jt_error *err)
{
    static const char *const keys[] = {"commands", "path", NULL};
    const jt_cfg_node *m = jt_cfg_get(sec, "mesh");
    jt_status st = m != NULL ? jt_cfg_check_keys(m, keys, err) : JT_OK;
    if (st == JT_OK && m != NULL && jt_cfg_get(m, "commands") != NULL) {
        if (jt_cfg_get(m, "path") != NULL) {
            return jt_cfg_fail(m, err, "give either 'commands' (make the mesh here) or 'path' "
                                       "(a case whose constant/polyMesh is the mesh)");
        }
        job->make_mesh = true;
        jt_pathf(job->mesh_dir, sizeof job->mesh_dir, "%s/mesh", job->work_dir);
        return read_commands(jt_cfg_get(m, "commands"), &job->mesh_commands, err);
    }
    if (st == JT_OK && m != NULL && jt_cfg_get(m, "path") != NULL) {
        st = get_dir(m, "path", base, NULL, true, job->mesh_dir, sizeof job->mesh_dir, err);
    } else if (st == JT_OK) {
        snprintf(job->mesh_dir, sizeof job->mesh_dir, "%s", job->template_dir);
    }
    char poly[1024];
    jt_pathf(poly, sizeof poly, "%s/constant/polyMesh/boundary", job->mesh_dir);
    if (st == JT_OK && !jt_path_is_file(poly)) {
        const jt_cfg_node *at = m != NULL ? m : jt_cfg_get(sec, "template");
        st = jt_cfg_fail(at, err, "no mesh: '%s' does not exist; make the mesh in the template "
                                  "first, give mesh.path, or give mesh.commands",
                         poly);
    }
    return st;
}

static jt_status read_physics(jt_cfd_job *job, const jt_cfg_node *sec, const jt_units *u,
                              jt_error *err)
{
    jt_status st = jt_cfg_quantity(sec, "speed", true, u, "m/s", "m/s", &job->speed, err);
    if (st == JT_OK) {
        st = jt_cfg_quantity(sec, "density", true, u, "kg/m3", "kg/m3", &job->density, err);
    }
    if (st == JT_OK && (!(job->speed > 0) || !(job->density > 0))) {
        st = jt_cfg_fail(sec, err, "expected speed > 0 and density > 0 (the freestream of the "
                                   "cases; density is the forces' rhoInf)");
    }
    if (st == JT_OK && jt_cfg_get(sec, "cfd_axes") != NULL) {
        st = jt_cfg_axes(jt_cfg_get(sec, "cfd_axes"), &job->body_from_cfd, err);
    }
    double p[3] = {0, 0, 0};
    if (st == JT_OK) {
        st = jt_cfg_quantity_array(sec, "cofr", false, u, "m", "m", p, 3, err);
    }
    job->cofr_cfd = (jt_vec3){p[0], p[1], p[2]};
    if (st == JT_OK) {
        st = jt_cfg_quantity(sec, "timeout", false, u, "s", "s", &job->timeout, err);
    }
    if (st == JT_OK) {
        st = jt_cfg_int(sec, "iterations", false, &job->iterations, err);
    }
    if (st == JT_OK && (job->iterations < 0 || job->timeout < 0)) {
        st = jt_cfg_fail(sec, err, "expected iterations >= 1 and timeout > 0 when given");
    }
    return st;
}

static jt_status read_patches(jt_cfd_job *job, const jt_cfg_node *sec, jt_error *err)
{
    const jt_cfg_node *f = jt_cfg_get(sec, "farfield");
    jt_status st = JT_OK;
    if (f != NULL && jt_cfg_node_kind(f) == JT_CFG_SEQ) { /* several: inlet and outlet */
        st = read_names(f, job->farfield, JT_CFD_MAX_FARFIELD, &job->n_farfield, err);
    } else if (f != NULL) {
        const char *ff = jt_cfg_node_scalar(f);
        if (!patch_name_ok(ff)) {
            return jt_cfg_fail(f, err, "expected a patch name or a list of 1 to %d of them",
                               JT_CFD_MAX_FARFIELD);
        }
        snprintf(job->farfield[0], sizeof job->farfield[0], "%s", ff);
    }
    const jt_cfg_node *p = jt_cfg_get(sec, "patches");
    if (st == JT_OK) {
        st = p != NULL ? read_names(p, job->patches, JT_CFD_MAX_PATCHES, &job->n_patches, err)
                       : jt_cfg_fail(sec, err, "missing key 'patches': the body's patches "
                                               "whose forces the polar is made of");
    }
    return st;
}

static jt_status read_runner(jt_cfd_job *job, const jt_cfg_node *sec, jt_error *err)
{
    jt_status st = JT_OK;
    if (jt_cfg_get(sec, "commands") != NULL) {
        st = read_commands(jt_cfg_get(sec, "commands"), &job->commands, err);
    } else {
        st = default_commands(job, err);
    }
    job->slurm.cpus_per_task = 1;
    if (st == JT_OK && jt_cfg_get(sec, "slurm") != NULL) {
        st = read_slurm(jt_cfg_get(sec, "slurm"), &job->slurm, err);
    }
    return st;
}

static const char *env_value(const jt_cfd_job *job, const char *name)
{
    for (int i = 0; i < job->n_env; i++) {
        if (strcmp(job->env_name[i], name) == 0) {
            return job->env_value[i];
        }
    }
    return NULL;
}

static jt_status read_section(jt_cfd_job *job, const jt_cfg_node *sec, const char *base,
                              const jt_units *u, jt_error *err)
{
    jt_status st = jt_cfg_check_keys(sec, cfd_keys, err);
    if (st == JT_OK) {
        st = get_dir(sec, "template", base, NULL, true, job->template_dir,
                     sizeof job->template_dir, err);
    }
    if (st == JT_OK) {
        st = get_dir(sec, "work_dir", base, "cases", false, job->work_dir, sizeof job->work_dir,
                     err);
    }
    if (st == JT_OK) {
        st = read_patches(job, sec, err);
    }
    if (st == JT_OK && jt_cfg_get(sec, "probes") != NULL) {
        st = read_points(jt_cfg_get(sec, "probes"), u, job, err);
    }
    if (st == JT_OK) {
        st = read_physics(job, sec, u, err);
    }
    if (st == JT_OK && jt_cfg_get(sec, "environment") != NULL) {
        st = read_environment(jt_cfg_get(sec, "environment"), job, err);
    }
    if (st == JT_OK) { /* the fields' #includeEtc: from the OpenFOAM the cases will run */
        jt_foam_etc_dir(env_value(job, "WM_PROJECT_DIR"), job->etc_dir, sizeof job->etc_dir);
        st = check_template(job, sec, err);
    }
    if (st == JT_OK) {
        st = read_mesh(job, sec, base, err);
    }
    if (st == JT_OK) {
        st = read_runner(job, sec, err);
    }
    if (st == JT_OK) {
        st = read_angles(job, sec, base, err);
    }
    return st;
}

jt_status jt_cfd_job_load(const char *path, const jt_units *u, jt_cfd_job **out, jt_error *err)
{
    *out = NULL;
    jt_cfg *cfg = NULL;
    jt_status st = jt_cfg_load(path, &cfg, err);
    if (st != JT_OK) {
        return st;
    }
    jt_cfd_job *job = job_new();
    const jt_cfg_node *sec = jt_cfg_get(jt_cfg_root(cfg), "cfd");
    char base[512];
    jt_path_dirname(path, base, sizeof base);
    if (job == NULL) {
        st = jt_fail(err, JT_ERR_NOMEM, path, 0, "", "out of memory");
    } else if (sec == NULL) {
        st = jt_fail(err, JT_ERR_INPUT, path, 1, "cfd",
                     "no 'cfd:' section (the template case, the angles and the freestream)");
    } else {
        snprintf(job->config_path, sizeof job->config_path, "%s", path);
        st = read_section(job, sec, base, u, err);
    }
    if (st == JT_OK) {
        finish_cases(job);
        st = jt_cfd_template_digest(job, err);
    }
    jt_cfg_destroy(cfg);
    if (st != JT_OK) {
        jt_cfd_job_destroy(job);
        return st;
    }
    *out = job;
    return JT_OK;
}

int jt_cfd_job_count(const jt_cfd_job *job) { return job->n_cases; }
const char *jt_cfd_job_work_dir(const jt_cfd_job *job) { return job->work_dir; }

jt_cfd_case jt_cfd_job_case(const jt_cfd_job *job, int i)
{
    const jt_cfd_case_def *c = &job->cases[i];
    return (jt_cfd_case){c->name, c->dir, c->alpha_deg, c->beta_deg, c->u_cfd};
}
