/* --pdf: the report's print.html printed to DIR/report.pdf by a headless Chromium, started with
 * an argument vector (never a shell), its output discarded, stopped after a time limit so that
 * a browser that hangs cannot hang the command. Written to a temporary name and renamed: a
 * failed print leaves no PDF, and the HTML report stands either way. */
#define _XOPEN_SOURCE 700 /* realpath */
#include "jettison/report.h"

#include "core/util.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static void exec_browser(char *const argv[])
{
    int null = open("/dev/null", O_RDWR);
    if (null >= 0) {
        (void)dup2(null, STDIN_FILENO);
        (void)dup2(null, STDOUT_FILENO);
        (void)dup2(null, STDERR_FILENO);
    }
    execvp(argv[0], argv);
    _exit(127); /* not found: the parent says so */
}

/* Waits for pid up to limit seconds; kills it after. Returns its wait status, or -1 on a
 * timeout. */
static int wait_limited(pid_t pid, double limit)
{
    struct timespec pause = {0, 50 * 1000 * 1000};
    for (double waited = 0.0;; waited += 0.05) {
        int status = 0;
        pid_t r = waitpid(pid, &status, WNOHANG);
        if (r == pid) {
            return status;
        }
        if ((r < 0 && errno != EINTR) || waited > limit) {
            kill(pid, SIGKILL);
            (void)waitpid(pid, &status, 0);
            return -1;
        }
        nanosleep(&pause, NULL);
    }
}

jt_status jt_report_print_pdf(const char *dir, const char *browser, double timeout, jt_error *err)
{
    char real[PATH_MAX], url[PATH_MAX + 32], out[PATH_MAX + 32], tmp[PATH_MAX + 48],
        arg[PATH_MAX + 64];
    if (realpath(dir, real) == NULL || !jt_pathf(url, sizeof url, "file://%s/print.html", real) ||
        !jt_pathf(out, sizeof out, "%s/report.pdf", real) ||
        !jt_pathf(tmp, sizeof tmp, "%s/.report.pdf.tmp", real) ||
        !jt_pathf(arg, sizeof arg, "--print-to-pdf=%s", tmp)) {
        return jt_fail(err, JT_ERR_IO, dir, 0, "", "not a report folder, or its path is too long");
    }
    char *argv[] = {(char *)(browser != NULL ? browser : "chromium"),
                    "--headless=new",
                    "--disable-gpu",
                    "--no-pdf-header-footer",
                    arg,
                    url,
                    geteuid() == 0 ? "--no-sandbox" : NULL,
                    NULL}; /* root: no sandbox */
    pid_t pid = fork();
    if (pid < 0) {
        return jt_fail(err, JT_ERR_IO, dir, 0, "--pdf", "cannot start %s: %s", argv[0],
                       strerror(errno));
    }
    if (pid == 0) {
        exec_browser(argv);
    }
    int status = wait_limited(pid, timeout);
    bool ok = status >= 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0 && jt_path_is_file(tmp);
    if (!ok) {
        (void)unlink(tmp);
        return jt_fail(err, JT_ERR_IO, dir, 0, "--pdf",
                       status < 0 ? "%s did not print within %.0f s"
                       : WIFEXITED(status) && WEXITSTATUS(status) == 127
                           ? "%s: not found (Debian's chromium prints the report)"
                           : "%s failed to print the report",
                       argv[0], timeout);
    }
    return jt_atomic_rename(tmp, out, err);
}
