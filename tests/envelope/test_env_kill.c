/* An envelope run killed (SIGKILL) at random moments and resumed until it finishes (issue 9's
 * faults), for several seeds: the summary, run.json's counts and the database must be
 * identical to an uninterrupted run's, whatever moment each kill hit (phase A, phase B, a
 * commit, the summaries' writing): the summary byte for byte, the database row for row (every
 * column of every stored trajectory and clearance result, blobs included; its file's bytes
 * differ, as SQLite's page layout follows the order of the commits, which a resume changes). test_env_cli kills at chosen row counts; this one at times
 * drawn uniformly over the uninterrupted run's wall time, so it also hits the moments a row
 * count cannot name. Oracle: the uninterrupted run's summary and rows. */
#define _POSIX_C_SOURCE 200809L
#include "jt_test.h"

#include <signal.h>
#include <sqlite3.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

/* 7 V x 2 R x 3 S = 42 states: long enough to be killed inside either phase */
static const char ENVELOPE[] = "envelope:\n"
                               "  series:\n"
                               "    - name: full\n"
                               "      V: {from: 0 kt, to: 120 kt, step: 20 kt}\n"
                               "      R: [0, 1000]\n"
                               "      S: [-10 deg, 0 deg, 10 deg]\n"
                               "      T: [ISA+15]\n"
                               "      A: [1000 ft]\n";
enum { MAX_KILLS = 4 };

static char case_path[512], ref_dir[512];
static double ref_seconds;

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void assert_same_file(const char *dir, const char *name);

/* The reference run, then a second uninterrupted one into another folder, timed: the kills are
 * drawn over its wall time, and its bytes must equal the first's (the same inputs give the same
 * bytes from one run to the next). */
static int group_setup(void **state)
{
    jt_test_tmpdir_setup(state);
    jt_test_make_example_run(ENVELOPE, "1.5 s", "ref", case_path, sizeof case_path, ref_dir,
                             sizeof ref_dir);
    char again[600];
    jt_test_tmpdir_path(again, sizeof again, "again");
    double t0 = now();
    jt_test_run_ok(
        (const char *const[]){JT_CLI_PATH, "run", case_path, "-o", again, "-j", "2", "-q", NULL});
    ref_seconds = now() - t0;
    printf("uninterrupted run: %.2f s\n", ref_seconds);
    assert_same_file(again, "summary-full.csv");
    assert_same_file(again, "jettison.db");
    return 0;
}

static void assert_same_file(const char *dir, const char *name)
{
    char a[700], b[700];
    snprintf(a, sizeof a, "%s/%s", ref_dir, name);
    snprintf(b, sizeof b, "%s/%s", dir, name);
    size_t na = 0, nb = 0;
    unsigned char *x = jt_test_read_bytes(a, &na), *y = jt_test_read_bytes(b, &nb);
    if (na != nb || memcmp(x, y, na) != 0) {
        fail_msg("%s differs from the uninterrupted run's (%zu and %zu bytes)", b, nb, na);
    }
    free(x);
    free(y);
}

/* Every row of the results' tables in key order, each column's type and bytes appended to one
 * buffer: equal buffers are equal results. */
static unsigned char *dump_results(const char *dir, size_t *len)
{
    static const char *const queries[] = {
        "SELECT * FROM trajectories ORDER BY hash",
        "SELECT * FROM clearance ORDER BY traj, setup",
        "SELECT series, idx, V, R, S, dT, A, traj FROM states ORDER BY series, idx",
    };
    char path[700];
    snprintf(path, sizeof path, "%s/jettison.db", dir);
    sqlite3 *db = NULL;
    assert_int_equal(sqlite3_open_v2(path, &db, SQLITE_OPEN_READONLY, NULL), SQLITE_OK);
    size_t cap = 1 << 20, n = 0;
    unsigned char *buf = malloc(cap);
    assert_non_null(buf);
    for (int k = 0; k < 3; k++) {
        sqlite3_stmt *q = NULL;
        assert_int_equal(sqlite3_prepare_v2(db, queries[k], -1, &q, NULL), SQLITE_OK);
        while (sqlite3_step(q) == SQLITE_ROW) {
            for (int c = 0; c < sqlite3_column_count(q); c++) {
                int type = sqlite3_column_type(q, c);
                const void *bytes = type == SQLITE_BLOB ? sqlite3_column_blob(q, c)
                                                        : (const void *)sqlite3_column_text(q, c);
                size_t size = (size_t)sqlite3_column_bytes(q, c);
                while (n + size + 16 > cap) {
                    cap *= 2;
                    buf = realloc(buf, cap);
                    assert_non_null(buf);
                }
                buf[n++] = (unsigned char)type;
                memcpy(buf + n, &size, sizeof size);
                n += sizeof size;
                if (size > 0) {
                    memcpy(buf + n, bytes, size);
                }
                n += size;
            }
        }
        sqlite3_finalize(q);
    }
    sqlite3_close(db);
    *len = n;
    return buf;
}

static void assert_same_results(const char *dir)
{
    size_t na = 0, nb = 0;
    unsigned char *a = dump_results(ref_dir, &na), *b = dump_results(dir, &nb);
    if (na != nb || memcmp(a, b, na) != 0) {
        fail_msg("the results stored in %s/jettison.db differ from the uninterrupted run's "
                 "(%zu and %zu bytes of rows)",
                 dir, nb, na);
    }
    free(a);
    free(b);
}

/* Starts `jettison run` into dir and kills it after delay seconds; true when it finished first
 * (exit 0), false when it was killed. Any other end fails the test. */
static bool run_or_kill(const char *dir, double delay, int k)
{
    char out[700], err[700];
    snprintf(out, sizeof out, "%s.%d.out", dir, k);
    snprintf(err, sizeof err, "%s.%d.err", dir, k);
    const char *const argv[] = {JT_CLI_PATH, "run", case_path, "-o", dir, "-j", "2", "-q", NULL};
    pid_t pid = (pid_t)jt_test_spawn(argv, out, err, NULL);
    assert_true(pid > 0);
    const double t0 = now();
    int status = 0;
    while (now() - t0 < delay) {
        if (waitpid(pid, &status, WNOHANG) == pid) {
            if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
                char *text = jt_test_read_file(err);
                fail_msg("run %d into %s: status 0x%x: %s", k, dir, status, text);
            }
            return true;
        }
        struct timespec ts = {0, 2000000}; /* 2 ms */
        nanosleep(&ts, NULL);
    }
    assert_int_equal(kill(pid, SIGKILL), 0);
    assert_int_equal(waitpid(pid, &status, 0), pid);
    if (WIFEXITED(status)) { /* it finished between the last poll and the kill */
        assert_int_equal(WEXITSTATUS(status), 0);
        return true;
    }
    assert_true(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
    return false;
}

static void kill_and_resume(uint64_t seed)
{
    char name[32], dir[600];
    snprintf(name, sizeof name, "seed-%llu", (unsigned long long)seed);
    jt_test_tmpdir_path(dir, sizeof dir, name);
    uint64_t rng = seed;
    int kills = 0;
    bool done = false;
    for (int k = 0; !done; k++) {
        /* the last attempt runs to its end: the test must finish whatever the draws */
        double delay = k < MAX_KILLS ? (0.02 + 0.95 * jt_test_uniform(&rng)) * ref_seconds : 1e9;
        done = run_or_kill(dir, delay, k);
        kills += !done;
        if (!done) {
            printf("seed %llu: killed after %.3f s\n", (unsigned long long)seed, delay);
        }
    }
    printf("seed %llu: %d kills, then finished\n", (unsigned long long)seed, kills);
    assert_same_file(dir, "summary-full.csv");
    assert_same_results(dir);
}

static void test_seed_1(void **state)
{
    (void)state;
    kill_and_resume(1);
}

/* Under AddressSanitizer (its CI pass) one seed: the sanitizer checks the memory of the
 * resume path, which one seed runs as well as three; the Release pass runs all three. */
#if defined(__SANITIZE_ADDRESS__)
#define MORE_SEEDS false
#else
#define MORE_SEEDS true
#endif

static void test_seed_2(void **state)
{
    (void)state;
    if (!MORE_SEEDS) {
        skip();
    }
    kill_and_resume(2);
}

static void test_seed_3(void **state)
{
    (void)state;
    if (!MORE_SEEDS) {
        skip();
    }
    kill_and_resume(3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_seed_1),
        cmocka_unit_test(test_seed_2),
        cmocka_unit_test(test_seed_3),
    };
    return cmocka_run_group_tests(tests, group_setup, jt_test_tmpdir_teardown);
}
