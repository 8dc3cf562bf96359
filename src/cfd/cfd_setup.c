/* Writing the cases: copy the template, link the one mesh, set the freestream and the function
 * objects, and record what the case was written from (jettison.case), so that a later setup
 * or run can tell a finished case from one whose settings have changed since.
 *
 * OpenFOAM reads constant/polyMesh through a symbolic link without complaint, and neither
 * potentialFoam nor the steady solvers write the mesh, so all cases share one mesh on disk. The
 * fields are edited in place (foam_dict.c): everything in the user's files that Jettison does
 * not set stays as the user wrote it. */
#define _XOPEN_SOURCE 700
#include "cfd/cfd_impl.h"
#include "cfd/foam_dict.h"

#include "core/util.h"

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <ftw.h>
#include <limits.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

enum { TEXT_MAX = 1 << 16 };

/* ---- folder trees ---- */

static int cmp_names(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Entry names of dir in byte order (not readdir's order: digests must not depend on it). */
static jt_status list_dir(const char *dir, char ***names, int *n, jt_error *err)
{
    *names = NULL;
    *n = 0;
    DIR *d = opendir(dir);
    if (d == NULL) {
        return jt_fail(err, JT_ERR_IO, dir, 0, "", "cannot open folder: %s", JT_ERRNO_TEXT(errno));
    }
    int cap = 0;
    jt_status st = JT_OK;
    for (struct dirent *e; st == JT_OK && (e = readdir(d)) != NULL;) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) {
            continue;
        }
        st = jt_grow((void **)names, &cap, *n + 1, sizeof **names, err);
        if (st == JT_OK && ((*names)[*n] = strdup(e->d_name)) == NULL) {
            st = jt_fail(err, JT_ERR_NOMEM, dir, 0, "", "out of memory");
        }
        *n += st == JT_OK;
    }
    closedir(d);
    if (*n > 1) { /* an empty folder leaves *names NULL, which qsort must not be given */
        qsort(*names, (size_t)*n, sizeof **names, cmp_names);
    }
    return st;
}

static void free_names(char **names, int n)
{
    for (int i = 0; i < n; i++) {
        free(names[i]);
    }
    free(names);
}

/* Called for every regular file under a tree, in byte order of the relative paths. */
typedef jt_status (*file_fn)(void *ctx, const char *src, const char *rel, jt_error *err);
/* Folders (relative paths) the walk leaves out. */
static bool skipped(const char *rel)
{
    return strcmp(rel, "constant/polyMesh") == 0;
}

static jt_status walk(const char *root, const char *rel, bool skip, file_fn fn, void *ctx,
                      jt_error *err)
{
    char dir[PATH_MAX];
    jt_pathf(dir, sizeof dir, "%s%s%s", root, rel[0] != '\0' ? "/" : "", rel);
    char **names;
    int n;
    jt_status st = list_dir(dir, &names, &n, err);
    for (int i = 0; st == JT_OK && i < n; i++) {
        char sub[PATH_MAX], path[PATH_MAX];
        jt_pathf(sub, sizeof sub, "%s%s%s", rel, rel[0] != '\0' ? "/" : "", names[i]);
        jt_pathf(path, sizeof path, "%s/%s", root, sub);
        struct stat sb;
        if (stat(path, &sb) != 0) {
            st = jt_fail(err, JT_ERR_IO, path, 0, "", "cannot read: %s", JT_ERRNO_TEXT(errno));
        } else if (S_ISDIR(sb.st_mode) && !(skip && skipped(sub))) {
            st = walk(root, sub, skip, fn, ctx, err);
        } else if (S_ISREG(sb.st_mode)) {
            st = fn(ctx, path, sub, err);
        }
    }
    free_names(names, n);
    return st;
}

/* The parts of the template a case copies: system/, constant/ (without the mesh), the initial
 * fields. */
static bool case_part(const jt_cfd_job *job, const char *rel)
{
    size_t z = strlen(job->zero_dir);
    return strncmp(rel, "system/", 7) == 0 || strncmp(rel, "constant/", 9) == 0 ||
           (strncmp(rel, job->zero_dir, z) == 0 && rel[z] == '/');
}

typedef struct copy_ctx {
    const jt_cfd_job *job; /* NULL: copy everything */
    const char *dst;
} copy_ctx;

static jt_status make_dirs_for(const char *path, jt_error *err)
{
    char dir[PATH_MAX];
    snprintf(dir, sizeof dir, "%s", path);
    for (char *p = dir + 1; (p = strchr(p, '/')) != NULL; p++) {
        *p = '\0';
        if (mkdir(dir, 0755) != 0 && errno != EEXIST) {
            return jt_fail(err, JT_ERR_IO, dir, 0, "", "cannot make folder: %s",
                           JT_ERRNO_TEXT(errno));
        }
        *p = '/';
    }
    return JT_OK;
}

/* Copies src to dst byte for byte (text or binary) through a temporary file beside dst, renamed
 * only when complete (jt_atomic_open): a full disk or a failed write leaves no partial dst. */
static jt_status copy_file(const char *src, const char *dst, jt_error *err)
{
    FILE *in = fopen(src, "rb");
    if (in == NULL) {
        return jt_fail(err, JT_ERR_IO, src, 0, "", "cannot open: %s", JT_ERRNO_TEXT(errno));
    }
    jt_atomic_file out;
    jt_status st = jt_atomic_open(&out, dst, err);
    char buf[1 << 15];
    size_t got;
    while (st == JT_OK && (got = fread(buf, 1, sizeof buf, in)) > 0) {
        if (fwrite(buf, 1, got, out.fp) != got) {
            st = jt_fail(err, JT_ERR_IO, dst, 0, "", "write failed: %s", JT_ERRNO_TEXT(errno));
        }
    }
    if (st == JT_OK && ferror(in)) {
        st = jt_fail(err, JT_ERR_IO, src, 0, "", "cannot read: %s", JT_ERRNO_TEXT(errno));
    }
    fclose(in);
    if (st == JT_OK) {
        return jt_atomic_commit(&out, err); /* checks the stream: a full disk often fails here */
    }
    if (out.fp != NULL) { /* NULL: jt_atomic_open failed and left nothing behind */
        jt_atomic_abort(&out);
    }
    return st;
}

static jt_status copy_one(void *ctx, const char *src, const char *rel, jt_error *err)
{
    const copy_ctx *c = ctx;
    if (c->job != NULL && !case_part(c->job, rel)) {
        return JT_OK;
    }
    char dst[PATH_MAX];
    size_t z = c->job != NULL ? strlen(c->job->zero_dir) : 0;
    if (c->job != NULL && strncmp(rel, c->job->zero_dir, z) == 0 && rel[z] == '/') {
        jt_pathf(dst, sizeof dst, "%s/0/%s", c->dst, rel + z + 1); /* 0.orig -> 0 */
    } else {
        jt_pathf(dst, sizeof dst, "%s/%s", c->dst, rel);
    }
    jt_status st = make_dirs_for(dst, err);
    return st == JT_OK ? copy_file(src, dst, err) : st;
}

static int remove_entry(const char *path, const struct stat *sb, int flag, struct FTW *ftw)
{
    (void)sb;
    (void)flag;
    (void)ftw;
    return remove(path);
}

static jt_status remove_tree(const char *dir, jt_error *err)
{
    struct stat sb;
    if (lstat(dir, &sb) != 0) {
        return JT_OK;
    }
    if (nftw(dir, remove_entry, 16, FTW_DEPTH | FTW_PHYS) != 0) {
        return jt_fail(err, JT_ERR_IO, dir, 0, "", "cannot remove: %s", JT_ERRNO_TEXT(errno));
    }
    return JT_OK;
}

/* Only folders Jettison wrote are ever removed: they hold its marker file. */
static jt_status replace_dir(const char *tmp, const char *dir, jt_error *err)
{
    char marker[PATH_MAX];
    jt_pathf(marker, sizeof marker, "%s/jettison.case", dir);
    if (jt_path_is_dir(dir) && !jt_path_is_file(marker)) {
        return jt_fail(err, JT_ERR_IO, dir, 0, "",
                       "exists and was not written by jettison (no jettison.case): refusing to "
                       "replace it; move it away or choose another cfd.work_dir");
    }
    jt_status st = remove_tree(dir, err);
    if (st == JT_OK && rename(tmp, dir) != 0) {
        st = jt_fail(err, JT_ERR_IO, dir, 0, "", "cannot rename %s into place: %s", tmp,
                     JT_ERRNO_TEXT(errno));
    }
    return st;
}

/* ---- digests and markers ---- */

static jt_status digest_one(void *ctx, const char *src, const char *rel, jt_error *err)
{
    char hex[65];
    jt_status st = jt_sha256_file(src, hex, err);
    if (st == JT_OK) {
        jt_sha256_update(ctx, rel, strlen(rel) + 1);
        jt_sha256_update(ctx, hex, 64);
    }
    return st;
}

typedef struct digest_ctx {
    const jt_cfd_job *job;
    jt_sha256 sha;
} digest_ctx;

static jt_status digest_include(void *ctx, const char *path, const char *name, jt_error *err)
{
    char rel[PATH_MAX + 16];
    jt_pathf(rel, sizeof rel, "#include %s", name);
    return digest_one(ctx, path, rel, err);
}

/* A file the case copies, and what it includes from outside the template: the cases read that
 * in place, so a changed file there makes them stale as a changed template does. Only the
 * fields and system/ are scanned (constant/ holds the mesh and surfaces, megabytes that
 * include nothing). */
static jt_status digest_case_part(void *ctx, const char *src, const char *rel, jt_error *err)
{
    digest_ctx *d = ctx;
    if (!case_part(d->job, rel)) {
        return JT_OK;
    }
    jt_status st = digest_one(&d->sha, src, rel, err);
    if (st == JT_OK && strncmp(rel, "constant/", 9) != 0) {
        char dir[PATH_MAX];
        jt_path_dirname(src, dir, sizeof dir);
        const char *base = strrchr(src, '/');
        st = jt_cfd_outside_includes(d->job, dir, base != NULL ? base + 1 : src, digest_include,
                                     &d->sha, err);
    }
    return st;
}

jt_status jt_cfd_template_digest(jt_cfd_job *job, jt_error *err)
{
    digest_ctx d = {.job = job};
    jt_sha256_init(&d.sha);
    jt_status st = walk(job->template_dir, "", true, digest_case_part, &d, err);
    uint8_t dig[32];
    jt_sha256_final(&d.sha, dig);
    for (int i = 0; i < 32; i++) {
        snprintf(job->template_digest + 2 * i, 3, "%02x", dig[i]);
    }
    return st;
}

/* Whether dir holds a marker equal to want. */
static bool marker_matches(const char *dir, const char *want)
{
    char path[PATH_MAX];
    jt_pathf(path, sizeof path, "%s/jettison.case", dir);
    jt_text t;
    jt_error ignored;
    if (jt_text_read(path, 0, &t, &ignored) != JT_OK) {
        return false;
    }
    bool same = strcmp(t.data, want) == 0;
    jt_text_free(&t);
    return same;
}

/* ---- editing the case's dictionaries ---- */

typedef struct dict_file {
    char path[PATH_MAX];
    char *text;
    size_t len;
} dict_file;

static jt_status dict_read(dict_file *d, const char *dir, const char *rel, jt_error *err)
{
    jt_pathf(d->path, sizeof d->path, "%s/%s", dir, rel);
    jt_text t;
    jt_status st = jt_text_read(d->path, 0, &t, err);
    d->text = st == JT_OK ? t.data : NULL;
    d->len = st == JT_OK ? t.len : 0;
    return st;
}

/* Replaces [begin, end) of the file's text. */
static jt_status dict_splice(dict_file *d, size_t begin, size_t end, const char *insert,
                             jt_error *err)
{
    char *next = jt_foam_splice(d->text, d->len, begin, end, insert);
    if (next == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, d->path, 0, "", "out of memory");
    }
    free(d->text);
    d->text = next;
    d->len = strlen(next);
    return JT_OK;
}

/* Replaces the value (or the whole { } of a sub-dictionary) of keypath. */
static jt_status dict_set(dict_file *d, const char *keypath, const char *value, jt_error *err)
{
    jt_foam_entry e;
    jt_status st = jt_foam_find(d->path, d->text, d->len, keypath, &e, err);
    if (st == JT_OK && !e.found) {
        return jt_fail(err, JT_ERR_INPUT, d->path, 0, keypath, "no entry '%s' to set", keypath);
    }
    return st == JT_OK ? dict_splice(d, e.value_begin, e.value_end, value, err) : st;
}

static jt_status dict_write(dict_file *d, jt_error *err)
{
    jt_status st = jt_cfd_write_file(d->path, d->text, err);
    free(d->text);
    d->text = NULL;
    return st;
}

/* Written at 12 digits rather than the controlDict's writePrecision (6 in the tutorials): the
 * polar is made of these numbers, and 6 digits would round them at 5e-7 of their size, the
 * order of the agreement checked against OpenFOAM's own forceCoeffs. */
static void function_objects(const jt_cfd_job *job, char *fo, size_t size)
{
    fo[0] = '\0';
    jt_cfd_append(fo, size, "\n    // written by jettison cfd setup\n    jettisonForces\n    {\n"
                     "        type            forces;\n        libs            (\"libforces.so\");\n"
                     "        writeControl    timeStep;\n        writeInterval   1;\n"
                     "        writePrecision  12;\n        patches         (");
    for (int k = 0; k < job->n_patches; k++) {
        jt_cfd_append(fo, size, "%s%s", k > 0 ? " " : "", job->patches[k]);
    }
    jt_cfd_append(fo, size, ");\n        rho             rhoInf;\n        rhoInf          %.17g;\n"
                     "        CofR            (%.17g %.17g %.17g);\n    }\n",
           job->density, job->cofr_cfd.x, job->cofr_cfd.y, job->cofr_cfd.z);
    if (job->n_probes == 0) {
        return;
    }
    jt_cfd_append(fo, size, "    jettisonProbes\n    {\n        type            probes;\n"
                     "        libs            (\"libsampling.so\");\n"
                     "        writeControl    timeStep;\n        writeInterval   1;\n"
                     "        writePrecision  12;\n        fields          (U p);\n"
                     "        probeLocations\n        (\n");
    for (int k = 0; k < job->n_probes; k++) {
        jt_vec3 p = job->probes_cfd[k];
        jt_cfd_append(fo, size, "            (%.17g %.17g %.17g)\n", p.x, p.y, p.z);
    }
    jt_cfd_append(fo, size, "        );\n    }\n");
}

static jt_status set_control(const jt_cfd_job *job, const char *dir, jt_error *err)
{
    dict_file d;
    jt_status st = dict_read(&d, dir, "system/controlDict", err);
    char num[32], *fo = malloc(TEXT_MAX);
    snprintf(num, sizeof num, " %d", job->iterations);
    if (st == JT_OK && fo == NULL) {
        st = jt_fail(err, JT_ERR_NOMEM, d.path, 0, "", "out of memory");
    }
    if (st == JT_OK && job->iterations > 0) {
        st = dict_set(&d, "endTime", num, err);
    }
    jt_foam_entry e = {0}, clash = {0};
    if (st == JT_OK) {
        st = jt_foam_find(d.path, d.text, d.len, "functions", &e, err);
    }
    if (st == JT_OK) {
        st = jt_foam_find(d.path, d.text, d.len, "functions/jettisonForces", &clash, err);
    }
    if (st == JT_OK && clash.found) {
        st = jt_fail(err, JT_ERR_INPUT, d.path, clash.line, "functions",
                     "the template already has a function object 'jettisonForces': remove it "
                     "(jettison adds its own)");
    }
    if (st == JT_OK) {
        function_objects(job, fo, TEXT_MAX);
        if (e.found && e.is_dict) {
            st = dict_splice(&d, e.value_begin + 1, e.value_begin + 1, fo, err);
        } else if (e.found) {
            st = jt_fail(err, JT_ERR_INPUT, d.path, e.line, "functions",
                         "expected 'functions' to be a dictionary { ... }");
        } else {
            char *block = malloc(TEXT_MAX + 32);
            st = block == NULL ? jt_fail(err, JT_ERR_NOMEM, d.path, 0, "", "out of memory")
                               : JT_OK;
            if (st == JT_OK) {
                snprintf(block, TEXT_MAX + 32, "\nfunctions\n{%s}\n", fo);
                st = dict_splice(&d, d.len, d.len, block, err);
            }
            free(block);
        }
    }
    free(fo);
    if (st == JT_OK) {
        return dict_write(&d, err);
    }
    free(d.text);
    return st;
}

/* ---- cases ---- */

static jt_status link_mesh(const jt_cfd_job *job, const char *dir, jt_error *err)
{
    char target[PATH_MAX], link_path[PATH_MAX];
    jt_pathf(target, sizeof target, "%s/constant/polyMesh", job->mesh_dir);
    jt_pathf(link_path, sizeof link_path, "%s/constant/polyMesh", dir);
    jt_status st = make_dirs_for(link_path, err);
    if (st == JT_OK && symlink(target, link_path) != 0) {
        st = jt_fail(err, JT_ERR_IO, link_path, 0, "", "cannot link the mesh %s: %s", target,
                     JT_ERRNO_TEXT(errno));
    }
    return st;
}

static jt_status fill_case(const jt_cfd_job *job, int i, const char *tmp, jt_error *err)
{
    copy_ctx cc = {job, tmp};
    jt_status st = mkdir(tmp, 0755) == 0 ? JT_OK
                                          : jt_fail(err, JT_ERR_IO, tmp, 0, "", "cannot make "
                                                    "folder: %s", JT_ERRNO_TEXT(errno));
    if (st == JT_OK) {
        st = walk(job->template_dir, "", true, copy_one, &cc, err);
    }
    if (st == JT_OK) {
        st = link_mesh(job, tmp, err);
    }
    if (st == JT_OK) {
        st = jt_cfd_write_fields(job, tmp, job->cases[i].u_cfd, err);
    }
    if (st == JT_OK) {
        st = set_control(job, tmp, err);
    }
    char *marker = st == JT_OK ? jt_cfd_case_marker(job, i) : NULL;
    if (st == JT_OK) {
        char path[PATH_MAX];
        jt_pathf(path, sizeof path, "%s/jettison.case", tmp);
        st = marker != NULL ? jt_cfd_write_file(path, marker, err)
                            : jt_fail(err, JT_ERR_NOMEM, tmp, 0, "", "out of memory");
    }
    free(marker);
    return st;
}

static void temp_dir_of(const char *work_dir, const char *name, char *out, size_t size)
{
    snprintf(out, size, "%s/.%s.tmp", work_dir, name);
}

/* A folder is written as tmp and renamed to dir when complete, so a failed write inside tmp
 * is reported where the file belongs (dir/...), as jt_atomic_commit names its target rather
 * than its temporary file: tmp is removed, and the user knows the case by its folder. */
static void name_final_path(jt_error *err, const char *tmp, const char *dir)
{
    size_t n = strlen(tmp);
    if (err == NULL || err->status != JT_ERR_IO || strncmp(err->path, tmp, n) != 0 ||
        err->path[n] != '/') {
        return;
    }
    char final[sizeof err->path];
    if (jt_pathf(final, sizeof final, "%s%s", dir, err->path + n)) { /* else keep the tmp name */
        memcpy(err->path, final, sizeof final);
    }
}

jt_status jt_cfd_write_case(const jt_cfd_job *job, int i, jt_error *err)
{
    char tmp[PATH_MAX];
    temp_dir_of(job->work_dir, job->cases[i].name, tmp, sizeof tmp);
    jt_status st = remove_tree(tmp, err);
    if (st == JT_OK) {
        st = fill_case(job, i, tmp, err);
    }
    if (st == JT_OK) {
        st = replace_dir(tmp, job->cases[i].dir, err);
    }
    if (st != JT_OK) {
        name_final_path(err, tmp, job->cases[i].dir);
        jt_error dummy;
        remove_tree(tmp, &dummy);
    }
    return st;
}

/* ---- the mesh ---- */

static jt_status has_patch(const jt_foam_patch *p, int n, const char *name, const char *path,
                           const char *what, jt_error *err)
{
    for (int i = 0; i < n; i++) {
        if (strcmp(p[i].name, name) == 0) {
            return JT_OK;
        }
    }
    char list[512] = "";
    for (int i = 0; i < n; i++) {
        jt_cfd_append(list, sizeof list, "%s%s", i > 0 ? ", " : "", p[i].name);
    }
    return jt_fail(err, JT_ERR_INPUT, path, 0, what,
                   "the mesh has no patch '%s' (%s); its patches are: %s", name, what, list);
}

jt_status jt_cfd_check_mesh(const jt_cfd_job *job, jt_error *err)
{
    char path[PATH_MAX];
    jt_pathf(path, sizeof path, "%s/constant/polyMesh/boundary", job->mesh_dir);
    jt_foam_patch *p = NULL;
    int n = 0;
    jt_status st = jt_foam_boundary_patches(path, &p, &n, err);
    for (int k = 0; st == JT_OK && k < job->n_farfield; k++) {
        st = has_patch(p, n, job->farfield[k], path, "cfd.farfield", err);
    }
    for (int k = 0; st == JT_OK && k < job->n_patches; k++) {
        st = has_patch(p, n, job->patches[k], path, "cfd.patches", err);
    }
    st = st == JT_OK ? jt_cfd_check_inflow(job, p, n, err) : st;
    st = st == JT_OK ? jt_cfd_check_plane(job, p, n, err) : st;
    free(p);
    return st;
}

static jt_status mesh_failed(const jt_cfd_job *job, const jt_cfd_record *r, jt_error *err)
{
    return jt_fail(err, JT_ERR_INPUT, job->mesh_dir, 0, "cfd.mesh.commands",
                   "making the mesh failed: %s", r->detail);
}

jt_status jt_cfd_make_mesh(const jt_cfd_job *job, jt_error *err)
{
    if (!job->make_mesh) {
        return jt_cfd_check_mesh(job, err);
    }
    char *marker = jt_cfd_mesh_marker(job);
    jt_cfd_record r;
    if (marker == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, job->mesh_dir, 0, "", "out of memory");
    }
    jt_status st = jt_cfd_record_read(job->mesh_dir, &r, err);
    if (st == JT_OK && strcmp(r.state, "done") == 0 && marker_matches(job->mesh_dir, marker)) {
        free(marker);
        return jt_cfd_check_mesh(job, err);
    }
    char tmp[PATH_MAX], path[PATH_MAX];
    temp_dir_of(job->work_dir, "mesh", tmp, sizeof tmp);
    copy_ctx cc = {NULL, tmp};
    jt_pathf(path, sizeof path, "%s/jettison.case", tmp);
    st = st == JT_OK ? remove_tree(tmp, err) : st;
    if (st == JT_OK) {
        st = mkdir(tmp, 0755) == 0 ? walk(job->template_dir, "", false, copy_one, &cc, err)
                                   : jt_fail(err, JT_ERR_IO, tmp, 0, "", "cannot make folder: "
                                             "%s", JT_ERRNO_TEXT(errno));
    }
    if (st == JT_OK) {
        st = jt_cfd_write_file(path, marker, err);
    }
    if (st == JT_OK) {
        st = jt_cfd_run_commands(job, tmp, &job->mesh_commands, &r, err);
    }
    if (st == JT_OK) { /* a failed mesh is kept too, for its logs */
        st = replace_dir(tmp, job->mesh_dir, err);
    }
    if (st != JT_OK) { /* no half-copied mesh folder left behind */
        name_final_path(err, tmp, job->mesh_dir);
        jt_error dummy;
        remove_tree(tmp, &dummy);
    }
    free(marker);
    if (st == JT_OK && strcmp(r.state, "done") != 0) {
        return mesh_failed(job, &r, err);
    }
    return st == JT_OK ? jt_cfd_check_mesh(job, err) : st;
}

/* ---- setup ---- */

/* A string as one shell word: '...' with each ' written as '\''. */
static void shell_quote(const char *s, char *out, size_t size)
{
    size_t o = 0;
    out[o++] = '\'';
    for (; *s != '\0' && o + 6 < size; s++) {
        if (*s == '\'') {
            memcpy(out + o, "'\\''", 4);
            o += 4;
        } else {
            out[o++] = *s;
        }
    }
    out[o++] = '\'';
    out[o] = '\0';
}

static jt_status write_slurm(const jt_cfd_job *job, const char *program, jt_error *err)
{
    char *s = calloc(1, TEXT_MAX), prog[PATH_MAX + 64], cfg[PATH_MAX + 64], cfg_abs[PATH_MAX];
    if (s == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, job->work_dir, 0, "", "out of memory");
    }
    if (realpath(job->config_path, cfg_abs) == NULL) {
        snprintf(cfg_abs, sizeof cfg_abs, "%s", job->config_path);
    }
    shell_quote(program != NULL ? program : "jettison", prog, sizeof prog);
    shell_quote(cfg_abs, cfg, sizeof cfg);
    const jt_cfd_slurm *sl = &job->slurm;
    jt_cfd_append(s, TEXT_MAX, "#!/bin/bash\n# Written by jettison cfd setup: one array task per case "
                        "(cases.txt, 0-based).\n# Submit with: sbatch %s/slurm.sh\n"
                        "#SBATCH --job-name=jettison-cfd\n#SBATCH --array=0-%d",
           job->work_dir, job->n_cases - 1);
    if (sl->max_parallel > 0) {
        jt_cfd_append(s, TEXT_MAX, "%%%d", sl->max_parallel);
    }
    jt_cfd_append(s, TEXT_MAX, "\n#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=%d\n", sl->cpus_per_task);
    jt_cfd_append(s, TEXT_MAX, "#SBATCH --output=%s/slurm-%%A_%%a.out\n", job->work_dir);
    if (sl->partition[0] != '\0') {
        jt_cfd_append(s, TEXT_MAX, "#SBATCH --partition=%s\n", sl->partition);
    }
    if (sl->time[0] != '\0') {
        jt_cfd_append(s, TEXT_MAX, "#SBATCH --time=%s\n", sl->time);
    }
    if (sl->account[0] != '\0') {
        jt_cfd_append(s, TEXT_MAX, "#SBATCH --account=%s\n", sl->account);
    }
    jt_cfd_append(s, TEXT_MAX, "exec %s cfd run --index \"$SLURM_ARRAY_TASK_ID\" %s\n", prog, cfg);
    char path[PATH_MAX];
    jt_pathf(path, sizeof path, "%s/slurm.sh", job->work_dir);
    jt_status st = jt_cfd_write_file(path, s, err);
    if (st == JT_OK && chmod(path, 0755) != 0) {
        st = jt_fail(err, JT_ERR_IO, path, 0, "", "cannot make executable: %s",
                     JT_ERRNO_TEXT(errno));
    }
    free(s);
    return st;
}

static jt_status write_case_list(const jt_cfd_job *job, jt_error *err)
{
    size_t size = (size_t)job->n_cases * 64 + 16;
    char *s = calloc(1, size), path[PATH_MAX];
    if (s == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, job->work_dir, 0, "", "out of memory");
    }
    for (int i = 0; i < job->n_cases; i++) {
        jt_cfd_append(s, size, "%s\n", job->cases[i].name);
    }
    jt_pathf(path, sizeof path, "%s/cases.txt", job->work_dir);
    jt_status st = jt_cfd_write_file(path, s, err);
    free(s);
    return st;
}

jt_status jt_cfd_setup(const jt_cfd_job *job, const jt_cfd_setup_opts *opts, const jt_sink *sink,
                       jt_error *err)
{
    jt_cfd_setup_opts o = opts != NULL ? *opts : (jt_cfd_setup_opts){0};
    char probe[PATH_MAX];
    jt_pathf(probe, sizeof probe, "%s/x", job->work_dir);
    /* a mesh that is there already is checked before anything is written; one to be made is
     * checked once made (jt_cfd_make_mesh) */
    jt_status st = job->make_mesh ? JT_OK : jt_cfd_check_mesh(job, err);
    st = st == JT_OK ? make_dirs_for(probe, err) : st;
    if (st == JT_OK && job->make_mesh) {
        st = jt_cfd_make_mesh(job, err);
    }
    for (int i = 0; st == JT_OK && i < job->n_cases; i++) {
        jt_cfd_status cs;
        st = jt_cfd_case_status(job, i, &cs, err);
        /* failed and interrupted cases keep their logs until jt_cfd_run starts them again */
        bool write = cs.state == JT_CFD_PENDING || cs.state == JT_CFD_STALE ||
                     (o.force && cs.state != JT_CFD_RUNNING);
        if (st == JT_OK && cs.state == JT_CFD_STALE) {
            jt_warn(sink, job->cases[i].dir, 0, "", "%s", cs.detail);
        }
        if (st == JT_OK && write) {
            st = jt_cfd_write_case(job, i, err);
        }
    }
    if (st == JT_OK) {
        st = write_case_list(job, err);
    }
    return st == JT_OK ? write_slurm(job, o.program, err) : st;
}
