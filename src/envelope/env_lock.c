/* The writer's lock of a run folder: RUNDIR/jettison.lock, held (an fcntl write lock) by the
 * process that has the run's database open for writing. The kernel drops it when that process
 * ends, however it ends, so a killed run never leaves a stale lock behind; a reader (the
 * report) asks whether anyone holds it before it reads results that may still be changing.
 * The database's own locks are SQLite's and are not used: closing any descriptor of a file
 * drops every fcntl lock the process holds on it. */
#define _POSIX_C_SOURCE 200809L
#include "envelope/env_db.h"

#include "core/util.h"

#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <unistd.h>

static bool lock_path(const char *dir, char *path, size_t size)
{
    return jt_pathf(path, size, "%s/jettison.lock", dir);
}

jt_status env_lock_take(env_db *d, const char *dir, jt_error *err)
{
    char path[4096];
    if (!lock_path(dir, path, sizeof path)) {
        return jt_fail(err, JT_ERR_USAGE, dir, 0, "", "run folder path too long");
    }
    int fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) {
        char buf[128];
        return jt_fail(err, JT_ERR_IO, path, 0, "", "cannot open the run's lock file: %s",
                       jt_errno_text(errno, buf, sizeof buf));
    }
    struct flock fl = {.l_type = F_WRLCK, .l_whence = SEEK_SET};
    if (fcntl(fd, F_SETLK, &fl) != 0) {
        struct flock who = {.l_type = F_WRLCK, .l_whence = SEEK_SET};
        long pid = fcntl(fd, F_GETLK, &who) == 0 ? (long)who.l_pid : 0;
        (void)close(fd);
        return jt_fail(err, JT_ERR_IO, dir, 0, "",
                       "another run (process %ld) is writing this run folder: wait for it to "
                       "end, or give another folder",
                       pid);
    }
    d->lock_fd = fd;
    d->locked = true;
    return JT_OK;
}

void env_lock_drop(env_db *d)
{
    if (d->locked) {
        (void)close(d->lock_fd); /* drops the lock */
        d->locked = false;
    }
}

jt_status jt_run_check_idle(const char *dir, jt_error *err)
{
    char path[4096];
    if (!lock_path(dir, path, sizeof path)) {
        return jt_fail(err, JT_ERR_USAGE, dir, 0, "", "run folder path too long");
    }
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        return JT_OK; /* no run has held it here (a run folder of an older version) */
    }
    struct flock who = {.l_type = F_WRLCK, .l_whence = SEEK_SET};
    int rc = fcntl(fd, F_GETLK, &who);
    int saved = errno;
    (void)close(fd);
    if (rc != 0) {
        char buf[128];
        return jt_fail(err, JT_ERR_IO, path, 0, "", "cannot ask for the run's lock: %s",
                       jt_errno_text(saved, buf, sizeof buf));
    }
    if (who.l_type != F_UNLCK) {
        return jt_fail(err, JT_ERR_IO, dir, 0, "",
                       "the run is still running (process %ld holds %s): its results may "
                       "still change; wait for it to end",
                       (long)who.l_pid, path);
    }
    return JT_OK;
}
