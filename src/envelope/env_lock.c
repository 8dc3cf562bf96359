/* The writer's lock of a run folder: an flock(2) on the folder itself, held exclusively by the
 * process that has the run's database open for writing. The kernel drops it when that process
 * ends, however it ends, so a killed run never leaves a stale lock, and no lock file is left in
 * the folder by a run that failed. A reader (the report) asks whether anyone holds it before it
 * reads results that may still change. SQLite's own locks on the database are not used: they
 * are held only while a transaction is open. */
#define _DEFAULT_SOURCE /* flock */
#include "envelope/env_db.h"

#include "core/util.h"

#include <errno.h>
#include <fcntl.h>
#include <sys/file.h>
#include <time.h>
#include <unistd.h>

enum { LOCK_TRIES = 20 }; /* 10 ms apart: a reader's probe holds the lock a moment */

static jt_status open_dir(const char *dir, int *fd, jt_error *err)
{
    *fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (*fd < 0) {
        char buf[128];
        return jt_fail(err, JT_ERR_IO, dir, 0, "", "cannot open the run folder to lock it: %s",
                       jt_errno_text(errno, buf, sizeof buf));
    }
    return JT_OK;
}

jt_status env_lock_take(env_db *d, const char *dir, jt_error *err)
{
    int fd;
    jt_status st = open_dir(dir, &fd, err);
    if (st != JT_OK) {
        return st;
    }
    struct timespec pause = {0, 10 * 1000 * 1000};
    int rc = flock(fd, LOCK_EX | LOCK_NB);
    for (int k = 1; k < LOCK_TRIES && rc != 0 && errno == EWOULDBLOCK; k++) {
        nanosleep(&pause, NULL);
        rc = flock(fd, LOCK_EX | LOCK_NB);
    }
    if (rc != 0) {
        (void)close(fd);
        return jt_fail(err, JT_ERR_IO, dir, 0, "",
                       "another run is writing this run folder (it holds the folder's lock): "
                       "wait for it to end, or give another folder");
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
    int fd;
    jt_status st = open_dir(dir, &fd, err);
    if (st != JT_OK) {
        return st;
    }
    int rc = flock(fd, LOCK_SH | LOCK_NB);
    int saved = errno;
    (void)close(fd); /* and the probe's shared lock with it */
    if (rc != 0 && saved == EWOULDBLOCK) {
        return jt_fail(err, JT_ERR_IO, dir, 0, "",
                       "the run is still running (a process holds the run folder's lock): its "
                       "results may still change; wait for it to end");
    }
    if (rc != 0) {
        char buf[128];
        return jt_fail(err, JT_ERR_IO, dir, 0, "", "cannot ask for the run folder's lock: %s",
                       jt_errno_text(saved, buf, sizeof buf));
    }
    return JT_OK;
}
