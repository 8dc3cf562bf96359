/* Crash-safe writes: temp file beside the target, flush, fsync, close, rename, fsync the folder
 * (Redis's rdbSave). A reader never sees a half-written result, and a failed write leaves the
 * previous file in place. */
#define _POSIX_C_SOURCE 200809L
#include "core/util.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static jt_status make_temp(const char *path, char *tmp, size_t size, int *fd, jt_error *err)
{
    int n = snprintf(tmp, size, "%s.tmp.XXXXXX", path);
    if (n < 0 || (size_t)n >= size) {
        return jt_fail(err, JT_ERR_IO, path, 0, "", "output path too long");
    }
    *fd = mkstemp(tmp);
    if (*fd < 0) {
        return jt_fail(err, JT_ERR_IO, path, 0, "", "cannot create a temporary file beside it: %s",
                       JT_ERRNO_TEXT(errno));
    }
    /* mkstemp makes the file private (0600); results are meant to be shared like any file the
     * user writes. Reading the umask would mean setting it (process-global), so use 0644. */
    (void)fchmod(*fd, 0644);
    return JT_OK;
}

static void fsync_dir_of(const char *path)
{
    char dir[512];
    jt_path_dirname(path, dir, sizeof dir);
    int fd = open(dir, O_RDONLY);
    if (fd >= 0) {
        (void)fsync(fd); /* best effort: some file systems refuse fsync on folders */
        close(fd);
    }
}

/* A target that exists and is not a regular file: a folder is refused; a device or a pipe
 * (/dev/stdout, /dev/full) cannot be replaced by a rename (as root that would put a regular file
 * in place of the device), so it is written in place. */
static jt_status special_target(const char *path, bool *special, jt_error *err)
{
    struct stat st;
    *special = stat(path, &st) == 0 && !S_ISREG(st.st_mode);
    if (*special && S_ISDIR(st.st_mode)) {
        return jt_fail(err, JT_ERR_IO, path, 0, "", "is a folder, expected an output file name");
    }
    return JT_OK;
}

jt_status jt_atomic_open(jt_atomic_file *f, const char *path, jt_error *err)
{
    memset(f, 0, sizeof *f);
    if (jt_str_copy(f->path, sizeof f->path, path, err) != JT_OK) {
        return jt_error_locate(err, path, 0, "");
    }
    bool special = false;
    jt_status st0 = special_target(path, &special, err);
    if (st0 != JT_OK) {
        return st0;
    }
    if (special) { /* written in place: no temporary file (tmp_path stays empty) */
        f->fp = fopen(path, "wb");
        return f->fp != NULL ? JT_OK
                             : jt_fail(err, JT_ERR_IO, path, 0, "", "cannot open for writing: %s",
                                       JT_ERRNO_TEXT(errno));
    }
    int fd = -1;
    jt_status st = make_temp(path, f->tmp_path, sizeof f->tmp_path, &fd, err);
    if (st != JT_OK) {
        return st;
    }
    f->fp = fdopen(fd, "wb");
    if (f->fp == NULL) {
        close(fd);
        unlink(f->tmp_path);
        return jt_fail(err, JT_ERR_IO, path, 0, "", "cannot open the temporary file: %s",
                       JT_ERRNO_TEXT(errno));
    }
    return JT_OK;
}

jt_status jt_atomic_commit(jt_atomic_file *f, jt_error *err)
{
    if (f->fp == NULL) {
        return jt_fail(err, JT_ERR_INTERNAL, f->path, 0, "", "file is not open");
    }
    const char *step = NULL;
    if (fflush(f->fp) != 0 || ferror(f->fp)) {
        step = "write";
    } else if (f->tmp_path[0] != '\0' && fsync(fileno(f->fp)) != 0) {
        step = "fsync";
    }
    int saved = errno;
    if (fclose(f->fp) != 0 && step == NULL) {
        step = "close";
        saved = errno;
    }
    f->fp = NULL;
    if (f->tmp_path[0] == '\0') { /* a device or a pipe, written in place */
        return step == NULL ? JT_OK
                            : jt_fail(err, JT_ERR_IO, f->path, 0, "", "%s failed: %s", step,
                                      JT_ERRNO_TEXT(saved));
    }
    if (step == NULL && rename(f->tmp_path, f->path) != 0) {
        step = "rename";
        saved = errno;
    }
    if (step != NULL) {
        unlink(f->tmp_path);
        return jt_fail(err, JT_ERR_IO, f->path, 0, "", "%s failed: %s%s", step,
                       JT_ERRNO_TEXT(saved),
                       access(f->path, F_OK) == 0 ? "; the previous file is kept" : "");
    }
    fsync_dir_of(f->path);
    return JT_OK;
}

void jt_atomic_abort(jt_atomic_file *f)
{
    if (f->fp != NULL) {
        fclose(f->fp);
        f->fp = NULL;
    }
    if (f->tmp_path[0] != '\0') {
        unlink(f->tmp_path);
    }
}

jt_status jt_atomic_temp_name(const char *path, char *tmp, size_t size, jt_error *err)
{
    bool special = false;
    jt_status st0 = special_target(path, &special, err);
    if (st0 != JT_OK) {
        return st0;
    }
    if (special) {
        return jt_fail(err, JT_ERR_IO, path, 0, "",
                       "is a device or a pipe, not a regular file: this output is written under "
                       "a temporary name and renamed, so give a file name");
    }
    int fd = -1;
    jt_status st = make_temp(path, tmp, size, &fd, err);
    if (st == JT_OK) {
        close(fd); /* the name is reserved; the writer (HDF5) truncates and reopens it */
    }
    return st;
}

jt_status jt_atomic_rename(const char *tmp, const char *path, jt_error *err)
{
    int fd = open(tmp, O_RDONLY);
    if (fd >= 0) {
        int rc = fsync(fd);
        close(fd);
        if (rc != 0) {
            unlink(tmp);
            return jt_fail(err, JT_ERR_IO, path, 0, "", "fsync failed: %s", JT_ERRNO_TEXT(errno));
        }
    }
    if (rename(tmp, path) != 0) {
        int saved = errno;
        unlink(tmp);
        return jt_fail(err, JT_ERR_IO, path, 0, "", "rename failed: %s; the previous file is kept",
                       JT_ERRNO_TEXT(saved));
    }
    fsync_dir_of(path);
    return JT_OK;
}
