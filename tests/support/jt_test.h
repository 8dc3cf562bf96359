/* What every test needs, compiled into each test program: cmocka includes, tolerance checks,
 * temp folders and files in them (jt_test_write_in), running programs and the jettison CLI
 * (jt_test_cli), checking a jt_error (jt_test_assert_error), a few fixtures (polars, example
 * runs). Helpers that only some tests share are in tests/common/jt_common.h (assert_contains). */
#ifndef JETTISON_TEST_SUPPORT_H
#define JETTISON_TEST_SUPPORT_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdbool.h>
#include <stdio.h>

#include "jettison/core.h"

/* Fails the test with both values and the tolerance when |a - b| > tol. */
#define assert_close(a, b, tol) jt_test_assert_close((a), (b), (tol), #a, #b, __FILE__, __LINE__)
void jt_test_assert_close(double a, double b, double tol, const char *ea, const char *eb,
                          const char *file, int line);

/* A fresh empty folder under $TMPDIR (or /tmp), unique per call; the path is static per test
 * binary run and is removed by jt_test_rmtree. */
void jt_test_mkdtemp(char *out, size_t size);
void jt_test_rmtree(const char *path);
void jt_test_write_file(const char *path, const char *text);
/* Writes a, then between (e.g. "" or "\n"), then b to path: a case file from its parts, without
 * building the joined text; fails the test when it cannot open the file. */
void jt_test_write_concat(const char *path, const char *a, const char *between, const char *b);
/* Writes a then b (NULL: nothing) to the file name in folder dir, and its path into path (size
 * bytes; path NULL: not wanted): a case file in a test's folder in one call. Fails the test when
 * the path does not fit or the file cannot be written. */
void jt_test_write_in(const char *dir, const char *name, const char *a, const char *b, char *path,
                      size_t size);
/* A group fixture: a fresh temporary folder for the test program (kept when JT_KEEP is set),
 * and paths in it. */
int jt_test_tmpdir_setup(void **state);
int jt_test_tmpdir_teardown(void **state);
const char *jt_test_tmpdir(void);
void jt_test_tmpdir_path(char *out, size_t size, const char *name);
/* The bytes of a binary file (malloc'd, with a NUL after them) and their count; fails the test
 * when it cannot. */
unsigned char *jt_test_read_bytes(const char *path, size_t *len);
/* Reads a whole file (malloc'd, NUL-terminated); NULL if it cannot. */
char *jt_test_read_file(const char *path);

/* Runs argv (argv[0] a path) with stdout and stderr captured into malloc'd strings (may be NULL
 * args to drop). Returns the exit status, or -1 when it did not exit normally. */
int jt_test_run(const char *const *argv, char **out, char **err);
/* Starts argv (no shell) with stdin /dev/null and stdout, stderr into the files; env_set
 * ("NAME=VALUE", may be NULL) for the child only. Returns the child's pid (< 0: no fork). */
long jt_test_spawn(const char *const *argv, const char *out_path, const char *err_path,
                   const char *env_set);
/* jt_test_spawn as the user (and group) uid, from root: what a root test needs to see a
 * permission fail. The child exits JT_TEST_SPAWN_UNREACHABLE when it cannot become that user,
 * or as that user cannot run argv[0] or read its working folder (a parent folder closed to
 * others). */
enum { JT_TEST_SPAWN_UNREACHABLE = 125, JT_TEST_NOBODY = 65534 };
long jt_test_spawn_as(const char *const *argv, const char *out_path, const char *err_path,
                      const char *env_set, long uid);
/* Runs argv and fails the test, with its stderr, unless it exits 0. */
void jt_test_run_ok(const char *const *argv);
/* text with every `from` replaced by `to` (malloc'd; fails the test without memory). */
char *jt_test_replace_all(const char *text, const char *from, const char *to);
/* Removes the top-level envelope: section from a case text (in place): its line and the
 * indented or comment lines after it. */
void jt_test_strip_envelope(char *text);
/* A small envelope run of the example tank-drop case (examples/tank-drop, the meshes of
 * tools/make_example_meshes.py) in the test's folder (jt_test_tmpdir_setup first): tank.h5,
 * meshes/, case.yaml (the example with `envelope` as its envelope: section, a flight of
 * `duration`, e.g. "1.5 s", and the clearance's distance history kept), then
 * `jettison run case.yaml -o <run_name> -q`. Writes the case file's and the run folder's paths.
 * Fails the test on any error. */
void jt_test_make_example_run(const char *envelope, const char *duration, const char *run_name,
                              char *case_path, size_t case_size, char *run_dir, size_t run_size);
/* A helicopter data set of data/helicopters/<name>.yaml (e.g. "puma"); fails the test, with the
 * error, when it does not load. */
struct jt_heli jt_test_load_heli(const char *name);
/* jt_trim_solve at airspeed V, rate of descent R, sideslip S (SI) and density rho; tol > 0: the
 * force tolerance as a fraction of the data set's weight (the moment's: that times the rotor
 * radius), tol <= 0: the default options. Fails the test, with the error, when it does not trim. */
struct jt_trim jt_test_trim(const struct jt_heli *h, double V, double R, double S, double rho,
                            double tol);

/* jt_run_data_open of a run folder, with or without its meshes; fails the test, with the
 * error's file and message, when it cannot. Close with jt_run_data_close. */
struct jt_run_data *jt_test_open_run(const char *run_dir, bool meshes);
/* A warning sink that counts warnings and keeps the last message. */
typedef struct jt_test_warnings {
    int n;
    char last[512];
} jt_test_warnings;
struct jt_sink jt_test_warning_sink(jt_test_warnings *w);

/* What a failed call's status and jt_error must be, for jt_test_assert_error. The status is
 * always checked to be a failure; every other member left out (0 or NULL) is not checked. */
enum { JT_TEST_ERROR_WORDS = 4 };
typedef struct jt_test_expected_error {
    jt_status status;  /* the status returned; JT_OK (left out): any failure */
    const char *path;  /* err->path exactly; NULL: any */
    int line, column;  /* err->line, err->column; 0: any */
    const char *field; /* err->field exactly ("": none); NULL: any */
    /* words each in err->message, and each in the formatted error (jt_error_format's
     * "path:line:col: field: message"); the lists end at the first NULL */
    const char *message[JT_TEST_ERROR_WORDS];
    const char *text[JT_TEST_ERROR_WORDS];
} jt_test_expected_error;

/* jt_test_assert_error(got, err, .status = JT_ERR_INPUT, .line = 4, .message = {"positive"}):
 * fails the test unless the status got and *err meet the expectations given as designated
 * initializers, with one message showing everything got (status name, path:line:column, field,
 * message) and what was expected, from the caller's file and line. */
#define jt_test_assert_error(got, err, ...)                                                    \
    jt_test_assert_error_at(__FILE__, __LINE__, (got), (err),                                  \
                            &(const jt_test_expected_error){__VA_ARGS__})
void jt_test_assert_error_at(const char *file, int line, jt_status got, const jt_error *err,
                             const jt_test_expected_error *want);

/* `jettison polar lookup POLAR --alpha A --beta B --json`'s six coefficients (asserts exit 0). */
void jt_test_polar_lookup(const char *polar, const char *alpha, const char *beta, double c[6]);

/* Uniform in [0, 1) from splitmix64 on an explicit seeded state: the same numbers on every
 * machine and run (no rand()). */
double jt_test_uniform(uint64_t *state);

/* jt_test_run with its exit code and both outputs (asserted captured); free with
 * jt_test_output_free. */
typedef struct jt_test_output {
    int code;
    char *out, *err;
} jt_test_output;
jt_test_output jt_test_run_output(const char *const *argv);
/* Is prog an executable in a folder of PATH (the tests of external tools skip without one)? */
bool jt_test_on_path(const char *prog);
/* The jettison program (JT_CLI_PATH) run with the arguments, a list ended by NULL, as
 * jt_test_run_output: jt_test_cli("polar", "lookup", path, "--json", NULL). At most
 * JT_TEST_CLI_ARGS arguments. */
enum { JT_TEST_CLI_ARGS = 64 };
#if defined(__GNUC__)
__attribute__((sentinel))
#endif
jt_test_output jt_test_cli(const char *arg, ...);
void jt_test_output_free(jt_test_output *r);
/* A polar with the same values c[0..5] in every direction (six samples on the axes; kriging's
 * constant trend reproduces them exactly), kind and reference values as given. */
typedef struct jt_polar jt_polar;
jt_polar *jt_test_constant_polar(int kind, const double c[6], double area, double length);
/* A new, empty set of samples of kind (a jt_polar_kind; jt_samples_destroy it); fails the test
 * when it cannot be made. */
typedef struct jt_samples jt_samples;
jt_samples *jt_test_samples(int kind);

/* The number after "key": in a JSON text (the CLI's --json output); fails the test if absent. */
double jt_test_json_number(const char *json, const char *key);

/* jt_test_spawn with the child's file size limit (RLIMIT_FSIZE) set to max_bytes and SIGXFSZ
 * ignored (ignored signals stay ignored across exec), so a write past the limit fails with
 * EFBIG as on a full disk. The limit also applies to the captured stdout and stderr. Returns
 * the pid of a process whose exit status is the command's (128 + N when signal N ended it). */
long jt_test_spawn_fsize_limit(const char *const *argv, const char *out_path,
                               const char *err_path, const char *env_set, long max_bytes);

/* A CSV file read independently of the library: its header and rows, split at commas (the
 * files the tests read hold no quoted commas). */
typedef struct jt_test_table {
    char *text;     /* the file, cut into fields in place */
    char **field;   /* (n_rows + 1) x n_cols: the header, then the rows; "" where a row is short */
    int n_rows, n_cols;
} jt_test_table;
/* Reads path; fails the test when it cannot, or the file has no header. */
jt_test_table jt_test_read_table(const char *path);
/* Row `row`'s (0-based, after the header) field of the column named `column`; fails the test
 * when there is no such column or row. */
const char *jt_test_table_field(const jt_test_table *t, int row, const char *column);
void jt_test_table_free(jt_test_table *t);

#endif
