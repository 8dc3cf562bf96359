/* jt_report_write: a run's clearance report, one static HTML folder (docs/report.md).
 *
 * The folder is written whole beside its target (TARGET.tmp-XXXXXX) and renamed into place, so
 * that a failure or a kill never leaves half a report, and an earlier report stays readable
 * until the new one replaces it. A target that exists must carry the marker of a report: the
 * command must not delete a folder of the user's that happens to have the name. */
#define _XOPEN_SOURCE 700 /* nftw, mkdtemp */
#include "output/report_impl.h"

#include "jettison/envelope.h"
#include "jettison/plots.h"
#include "jettison/run.h"

#include "core/util.h"
#include "jt_version.h"

#include <dirent.h>
#include <errno.h>
#include <ftw.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const char MARKER[] = ".jettison-report";

jt_report_opts jt_report_opts_default(void)
{
    return (jt_report_opts){.pick = JT_REPORT_WORST, .worst = 10, .max_triangles_heli = 60000};
}

static int remove_entry(const char *path, const struct stat *sb, int flag, struct FTW *ftw)
{
    (void)sb;
    (void)flag;
    (void)ftw;
    return remove(path);
}

/* Removes the folder tree dir (one the report made). */
static void remove_tree(const char *dir)
{
    (void)nftw(dir, remove_entry, 16, FTW_DEPTH | FTW_PHYS);
}

static jt_status check_target(const char *target, bool *exists, jt_error *err)
{
    struct stat sb;
    *exists = stat(target, &sb) == 0;
    if (!*exists) {
        return JT_OK;
    }
    char marker[4096];
    if (!S_ISDIR(sb.st_mode) || !jt_pathf(marker, sizeof marker, "%s/%s", target, MARKER) ||
        !jt_path_is_file(marker)) {
        return jt_fail(err, JT_ERR_IO, target, 0, "-o",
                       "exists and is not a report of jettison's (no %s in it): give another "
                       "folder, or remove it yourself",
                       MARKER);
    }
    return JT_OK;
}

static jt_status check_opts(const jt_report_opts *o, jt_error *err)
{
    if (o->pick == JT_REPORT_WORST && (o->worst < 0 || o->worst > 1000000)) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "--states", "worst:%d: expected 0 to 1000000",
                       o->worst);
    }
    if (o->pick == JT_REPORT_LIST && (o->list == NULL || o->list[0] == '\0')) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "--states", "expected a list of states");
    }
    if (o->max_triangles_heli < 0) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "max_triangles_heli", "expected 0 or more");
    }
    return JT_OK;
}

static void note_map(void *ctx, const char *path)
{
    rp_ctx *c = ctx;
    const char *base = strrchr(path, '/');
    base = base != NULL ? base + 1 : path;
    size_t n = strlen(base);
    if (c->n_maps < (int)(sizeof c->maps / sizeof c->maps[0]) && n > 4 &&
        strcmp(base + n - 4, ".png") == 0) {
        snprintf(c->maps[c->n_maps++], sizeof c->maps[0], "maps/%s", base);
    }
}

static jt_status write_maps(rp_ctx *c, jt_error *err)
{
    char dir[4096];
    jt_status st = rp_mkdir(c, "maps", err);
    if (st == JT_OK && !jt_pathf(dir, sizeof dir, "%s/maps", c->tmp)) {
        st = jt_fail(err, JT_ERR_USAGE, c->tmp, 0, "", "report path too long");
    }
    jt_plot_opts po = jt_plot_opts_default();
    po.svg = false;
    return st == JT_OK ? jt_plot_envelope(c->d, -1, dir, &po, note_map, c, err) : st;
}

static jt_status write_marker(rp_ctx *c, jt_error *err)
{
    rp_file f;
    jt_status st = rp_open(&f, c, MARKER, err);
    if (st == JT_OK) {
        fprintf(f.fp, "jettison report 1\n");
    }
    jt_status cl = rp_close(&f, err);
    return st != JT_OK ? st : cl;
}

/* The state pages on every core, each thread reading the run through its own jt_run_data
 * (one thread at a time each); the first failure in the rows' order is the one reported. */
static jt_status write_pages(const rp_ctx *c, jt_error *err)
{
    jt_error *errs = calloc((size_t)(c->n_rows > 0 ? c->n_rows : 1), sizeof *errs);
    if (errs == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory");
    }
    bool failed = false;
#pragma omp parallel
    {
        jt_run_data *d = NULL;
        jt_run_data_opts ro = {.load_meshes = true};
        jt_error open_err = {0};
        jt_status open_st =
            omp_get_thread_num() == 0 ? JT_OK : jt_run_data_open(c->run, &ro, &d, &open_err);
#pragma omp for schedule(dynamic)
        for (int k = 0; k < c->n_rows; k++) {
            bool skip;
#pragma omp atomic read
            skip = failed;
            if (!c->rows[k].page || skip) {
                continue;
            }
            jt_status st = open_st != JT_OK
                               ? (errs[k] = open_err, open_st)
                               : rp_write_state(c, d != NULL ? d : c->d, &c->rows[k], &errs[k]);
            if (st != JT_OK) {
#pragma omp atomic write
                failed = true;
            }
        }
        jt_run_data_close(d);
    }
    jt_status st = JT_OK;
    for (int k = 0; k < c->n_rows && st == JT_OK; k++) {
        if (errs[k].status != JT_OK) {
            *err = errs[k];
            st = errs[k].status;
        }
    }
    free(errs);
    return st;
}

static jt_status write_all(rp_ctx *c, jt_error *err)
{
    jt_status st = rp_read_rows(c, err);
    st = st == JT_OK ? rp_pick_pages(c, err) : st;
    st = st == JT_OK ? rp_write_assets(c, err) : st;
    st = st == JT_OK ? write_maps(c, err) : st;
    st = st == JT_OK ? rp_write_front(c, err) : st;
    st = st == JT_OK ? rp_mkdir(c, "states", err) : st;
    st = st == JT_OK ? write_pages(c, err) : st;
    st = st == JT_OK ? rp_write_print(c, err) : st;
    return st == JT_OK ? write_marker(c, err) : st;
}

/* The bytes of the files below dir (the report's size, for its target). */
static size_t tree_bytes(const char *dir, int depth)
{
    DIR *dp = depth < 8 ? opendir(dir) : NULL;
    size_t total = 0;
    struct dirent *de;
    while (dp != NULL && (de = readdir(dp)) != NULL) {
        char path[4096];
        struct stat sb;
        if (strcmp(de->d_name, ".") == 0 || strcmp(de->d_name, "..") == 0 ||
            !jt_pathf(path, sizeof path, "%s/%s", dir, de->d_name) || lstat(path, &sb) != 0) {
            continue;
        }
        total += S_ISDIR(sb.st_mode) ? tree_bytes(path, depth + 1) : (size_t)sb.st_size;
    }
    if (dp != NULL) {
        closedir(dp);
    }
    return total;
}

/* Renames the written folder into place; an earlier report goes only once the new one is
 * there. */
static jt_status put_in_place(rp_ctx *c, const char *target, bool exists, jt_error *err)
{
    char old[4096];
    if (exists) {
        if (!jt_pathf(old, sizeof old, "%s.old-XXXXXX", target) || mkdtemp(old) == NULL ||
            rmdir(old) != 0 || rename(target, old) != 0) {
            char buf[128];
            return jt_fail(err, JT_ERR_IO, target, 0, "", "cannot move the earlier report: %s",
                           jt_errno_text(errno, buf, sizeof buf));
        }
    }
    if (rename(c->tmp, target) != 0) {
        char buf[128];
        jt_status st = jt_fail(err, JT_ERR_IO, target, 0, "", "cannot rename %s to it: %s", c->tmp,
                               jt_errno_text(errno, buf, sizeof buf));
        if (exists) {
            (void)rename(old, target);
        }
        return st;
    }
    if (exists) {
        remove_tree(old);
    }
    return JT_OK;
}

static jt_status open_run(rp_ctx *c, const char *run, jt_error *err)
{
    if (!jt_path_is_dir(run)) {
        return jt_fail(err, JT_ERR_IO, run, 0, "",
                       "no run folder here (expected the folder "
                       "`jettison run` wrote: its jettison.db and summaries)");
    }
    jt_status st = jt_run_check_idle(run, err);
    jt_run_data_opts ro = {.load_meshes = true, .sink = c->o->sink};
    st = st == JT_OK ? jt_run_data_open(run, &ro, &c->d, err) : st;
    if (st != JT_OK) {
        return st;
    }
    c->e = jt_run_data_envelope(c->d);
    char path[4096];
    if (jt_pathf(path, sizeof path, "%s/run.json", run) && jt_path_is_file(path)) {
        st = jt_cfg_load(path, &c->run_json, err);
    }
    return st;
}

static jt_status make_temp(rp_ctx *c, const char *target, jt_error *err)
{
    if (!jt_pathf(c->tmp, sizeof c->tmp, "%s.tmp-XXXXXX", target) || mkdtemp(c->tmp) == NULL) {
        char buf[128];
        c->tmp[0] = '\0';
        return jt_fail(err, JT_ERR_IO, target, 0, "", "cannot make a folder beside it: %s",
                       jt_errno_text(errno, buf, sizeof buf));
    }
    (void)chmod(c->tmp, 0755); /* mkdtemp's is 0700: a report is for others to read */
    return JT_OK;
}

static void free_ctx(rp_ctx *c)
{
    free(c->rows);
    free(c->heli_asset);
    jt_cfg_destroy(c->run_json);
    jt_run_data_close(c->d);
}

jt_status jt_report_write(const char *run, const jt_report_opts *opts, jt_report_info *info,
                          jt_error *err)
{
    jt_report_opts o = opts != NULL ? *opts : jt_report_opts_default();
    rp_ctx c = {.o = &o, .run = run};
    char target[4096];
    bool exists = false;
    jt_status st = check_opts(&o, err);
    if (st == JT_OK && !(o.output != NULL ? jt_pathf(target, sizeof target, "%s", o.output)
                                          : jt_pathf(target, sizeof target, "%s/report", run))) {
        st = jt_fail(err, JT_ERR_USAGE, run, 0, "-o", "report path too long");
    }
    st = st == JT_OK ? open_run(&c, run, err) : st;
    st = st == JT_OK ? check_target(target, &exists, err) : st;
    st = st == JT_OK ? make_temp(&c, target, err) : st;
    st = st == JT_OK ? write_all(&c, err) : st;
    if (st == JT_OK && info != NULL) {
        *info = (jt_report_info){.states = c.n_rows,
                                 .pages = c.n_pages,
                                 .viewer_3d = c.three,
                                 .bytes = tree_bytes(c.tmp, 0)};
        snprintf(info->dir, sizeof info->dir, "%s", target);
    }
    st = st == JT_OK ? put_in_place(&c, target, exists, err) : st;
    if (st != JT_OK && c.tmp[0] != '\0') {
        remove_tree(c.tmp);
    }
    free_ctx(&c);
    return st;
}
