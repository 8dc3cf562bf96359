/* Oracle: analytic trajectories. The test writes a run database itself (the schema of
 * env_impl.h) whose every column is a known function of time - the store falls as
 * z = g t^2 / 2 - packs them with jt_env_pack, and checks that the CSV parses back to exactly
 * those doubles and that the HDF5 datasets have the documented names, shapes and the same values
 * (read with the HDF5 C API, and with h5py: skipped without Debian's python3-h5py, failed
 * without it under CI). Failed and not-yet-simulated states must be absent; the error cases
 * must name what is wrong and leave no output behind; the database must be readable while a
 * writer holds it open in WAL mode. */
#define _POSIX_C_SOURCE 200809L
#include "jt_test.h"
#include "envelope/env_impl.h"

#include <hdf5.h>
#include <sqlite3.h>

#include <dirent.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const double G = 9.80665;

/* The stored value of column c at sample i of the trajectory with key k: distinct per column
 * and per trajectory, so a swapped column or state shows. */
static double analytic(int k, int c, int i)
{
    double t = 0.01 * i;
    switch (c) {
    case ENV_TIME: return t;
    case ENV_STORE_POS + 2: return 0.5 * G * t * t;
    case ENV_STORE_VEL + 2: return G * t;
    case ENV_STORE_ACC + 2: return G;
    default: return 100.0 * k + c + t / 3.0;
    }
}

static void exec_ok(sqlite3 *db, const char *sql)
{
    char *msg = NULL;
    if (sqlite3_exec(db, sql, NULL, NULL, &msg) != SQLITE_OK) {
        fail_msg("%s: %s", sql, msg != NULL ? msg : "?");
    }
}

static void insert_traj(sqlite3 *db, const char *hash, int status, int n, int key)
{
    double *col = malloc(sizeof *col * ENV_COLUMNS * (size_t)(n > 0 ? n : 1));
    assert_non_null(col);
    for (int c = 0; c < ENV_COLUMNS; c++) {
        for (int i = 0; i < n; i++) {
            col[(size_t)c * (size_t)n + (size_t)i] = analytic(key, c, i);
        }
    }
    unsigned char *blob = NULL;
    size_t size = 0;
    assert_int_equal(jt_env_pack(col, (size_t)n * ENV_COLUMNS, &blob, &size, NULL), JT_OK);
    sqlite3_stmt *q = NULL;
    assert_int_equal(sqlite3_prepare_v2(db,
                                        "INSERT INTO trajectories(hash, status, reason, theta, n,"
                                        " data) VALUES(?, ?, ?, 0.05, ?, ?)",
                                        -1, &q, NULL),
                     SQLITE_OK);
    sqlite3_bind_text(q, 1, hash, -1, SQLITE_STATIC);
    sqlite3_bind_int(q, 2, status);
    sqlite3_bind_text(q, 3, status == 0 ? "" : "trim did not converge", -1, SQLITE_STATIC);
    sqlite3_bind_int(q, 4, status == 0 ? n : 0);
    if (status == 0) {
        sqlite3_bind_blob(q, 5, blob, (int)size, SQLITE_TRANSIENT);
    }
    assert_int_equal(sqlite3_step(q), SQLITE_DONE);
    sqlite3_finalize(q);
    free(blob);
    free(col);
}

/* The samples of each stored trajectory; the states that have none. */
enum { N_LOW0 = 11, N_LOW2 = 7, N_HIGH0 = 5 };

/* Run folder dir: series "low" (4 states: 0 and 2 stored, 1 failed, 3 not simulated) and
 * "high" (1 state, stored). */
static void make_run(const char *dir)
{
    mkdir(dir, 0777);
    char path[600];
    snprintf(path, sizeof path, "%s/jettison.db", dir);
    sqlite3 *db = NULL;
    assert_int_equal(sqlite3_open(path, &db), SQLITE_OK);
    exec_ok(db, "PRAGMA journal_mode = WAL");
    exec_ok(db, JT_ENV_SCHEMA);
    exec_ok(db, "INSERT INTO meta VALUES('format_version', '6'), ('case_path', '/x/case.yaml'),"
                " ('program_version', 'test')");
    exec_ok(db, "INSERT INTO series VALUES(1, 'low', 4, 'kt'), (2, 'high', 1, 'kt')");
    exec_ok(db, "INSERT INTO states VALUES"
                " (1, 0, 20.5, 1.0, 0.0, 0.0, 100.0, 'h0', 0, 1, NULL),"
                " (1, 1, 30.5, 1.0, 0.0, 0.0, 100.0, 'h1', 0, 1, NULL),"
                " (1, 2, 40.5, 2.5, -0.087, 15.0, 1524.0, 'h2', 0.12, 1, 25.0),"
                " (1, 3, 50.5, 1.0, 0.0, 0.0, 100.0, 'h3', 0, 1, NULL),"
                " (2, 0, 60.5, 1.0, 0.0, -10.0, 3000.0, 'h4', 0, 1, NULL)");
    insert_traj(db, "h0", 0, N_LOW0, 0);
    insert_traj(db, "h1", 1, 0, 1);
    insert_traj(db, "h2", 0, N_LOW2, 2);
    insert_traj(db, "h4", 0, N_HIGH0, 4);
    exec_ok(db, "UPDATE trajectories SET t_ground = 1.25, ground_x = 31.5, ground_y = 1.5"
                " WHERE hash = 'h2'");
    sqlite3_close(db);
}

static char run_dir[512];

static int setup(void **state)
{
    jt_test_tmpdir_setup(state);
    jt_test_tmpdir_path(run_dir, sizeof run_dir, "run");
    make_run(run_dir);
    return 0;
}

/* ---- CSV ---- */

/* Splits line in place at ','; returns the field count. */
static int split(char *line, char **f, int max)
{
    int n = 0;
    for (char *p = line; n < max;) {
        f[n++] = p;
        p = strchr(p, ',');
        if (p == NULL) {
            break;
        }
        *p++ = '\0';
    }
    return n;
}

typedef struct csv_expect {
    const char *series;
    int state, key, n;
} csv_expect;

/* The CSV at path holds exactly the rows of the expected states, in order, bit for bit. */
static void check_csv(const char *path, const csv_expect *want, int n_want)
{
    char *text = jt_test_read_file(path);
    assert_non_null(text);
    char *f[64];
    char *line = text, *next = strchr(line, '\n');
    assert_non_null(next);
    *next = '\0';
    assert_int_equal(split(line, f, 64), 2 + ENV_COLUMNS);
    assert_string_equal(f[0], "series");
    assert_string_equal(f[2], "t_s");
    assert_string_equal(f[2 + ENV_STORE_POS + 2], "store_z_ned_m");
    assert_string_equal(f[2 + ENV_REL_Q], "rel_q_w");
    assert_string_equal(f[2 + ENV_REL_OMEGA_DOT + 2], "rel_r_dot_rad_s2");
    assert_string_equal(f[2 + ENV_HELI_FLAP], "heli_beta0_rad");
    assert_string_equal(f[2 + ENV_COLUMNS - 1], "heli_beta1s_rad");
    line = next + 1;
    for (int w = 0; w < n_want; w++) {
        for (int i = 0; i < want[w].n; i++) {
            next = strchr(line, '\n');
            assert_non_null(next);
            *next = '\0';
            assert_int_equal(split(line, f, 64), 2 + ENV_COLUMNS);
            assert_string_equal(f[0], want[w].series);
            assert_int_equal(atoi(f[1]), want[w].state);
            for (int c = 0; c < ENV_COLUMNS; c++) {
                double v = strtod(f[2 + c], NULL), a = analytic(want[w].key, c, i);
                if (memcmp(&v, &a, sizeof v) != 0) {
                    fail_msg("%s state %d sample %d column %d: %s, expected %.17g", want[w].series,
                             want[w].state, i, c, f[2 + c], a);
                }
            }
            line = next + 1;
        }
    }
    assert_string_equal(line, ""); /* nothing else: no failed or missing state */
    free(text);
}

static void test_csv_one_state(void **state)
{
    (void)state;
    char out[600];
    jt_test_tmpdir_path(out, sizeof out, "one.csv");
    jt_error err = {0};
    assert_int_equal(jt_run_export(run_dir, JT_EXPORT_CSV, "low", 2, out, &err), JT_OK);
    check_csv(out, (const csv_expect[]){{"low", 2, 2, N_LOW2}}, 1);
}

static void test_csv_all(void **state)
{
    (void)state;
    char out[600];
    jt_test_tmpdir_path(out, sizeof out, "all.csv");
    jt_error err = {0};
    assert_int_equal(jt_run_export(run_dir, JT_EXPORT_CSV, NULL, -1, out, &err), JT_OK);
    const csv_expect all[] = {
        {"low", 0, 0, N_LOW0}, {"low", 2, 2, N_LOW2}, {"high", 0, 4, N_HIGH0}};
    check_csv(out, all, 3);
    /* one series; state 0 of every series */
    assert_int_equal(jt_run_export(run_dir, JT_EXPORT_CSV, "low", -1, out, &err), JT_OK);
    check_csv(out, all, 2);
    assert_int_equal(jt_run_export(run_dir, JT_EXPORT_CSV, NULL, 0, out, &err), JT_OK);
    check_csv(out, (const csv_expect[]){{"low", 0, 0, N_LOW0}, {"high", 0, 4, N_HIGH0}}, 2);
}

/* ---- HDF5 ---- */

static void read_dataset(hid_t file, const char *name, int rank, const hsize_t *dims, double *v)
{
    hid_t d = H5Dopen2(file, name, H5P_DEFAULT);
    if (d < 0) {
        fail_msg("no dataset %s", name);
    }
    hid_t space = H5Dget_space(d);
    hsize_t got[4] = {0};
    assert_int_equal(H5Sget_simple_extent_ndims(space), rank);
    H5Sget_simple_extent_dims(space, got, NULL);
    for (int r = 0; r < rank; r++) {
        if (got[r] != dims[r]) {
            fail_msg("%s: dimension %d is %llu, expected %llu", name, r, (unsigned long long)got[r],
                     (unsigned long long)dims[r]);
        }
    }
    assert_true(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) >= 0);
    H5Sclose(space);
    H5Dclose(d);
}

static double read_attr(hid_t file, const char *obj, const char *name)
{
    double v = NAN;
    hid_t a = H5Aopen_by_name(file, obj, name, H5P_DEFAULT, H5P_DEFAULT);
    if (a < 0) {
        fail_msg("no attribute %s on %s", name, obj);
    }
    assert_true(H5Aread(a, H5T_NATIVE_DOUBLE, &v) >= 0);
    H5Aclose(a);
    return v;
}

/* name (a dataset of the state group), its first column in the layout and width */
static const struct {
    const char *name;
    int first, k;
} DATASETS[] = {
    {"time", ENV_TIME, 1},
    {"store/pos_ned", ENV_STORE_POS, 3},
    {"store/vel_ned", ENV_STORE_VEL, 3},
    {"store/acc_ned", ENV_STORE_ACC, 3},
    {"store/q_ned_from_body", ENV_STORE_Q, 4},
    {"store/omega_body", ENV_STORE_OMEGA, 3},
    {"store/omega_dot_body", ENV_STORE_OMEGA_DOT, 3},
    {"helicopter/pos_ned", ENV_HELI_POS, 3},
    {"helicopter/q_ned_from_heli", ENV_HELI_Q, 4},
    {"relative/pos_heli", ENV_REL_POS, 3},
    {"relative/vel_heli", ENV_REL_VEL, 3},
    {"relative/acc_heli", ENV_REL_ACC, 3},
    {"relative/q_heli_from_store", ENV_REL_Q, 4},
    {"relative/omega_store", ENV_REL_OMEGA, 3},
    {"relative/omega_dot_store", ENV_REL_OMEGA_DOT, 3},
    {"helicopter/flapping", ENV_HELI_FLAP, 3},
};

static void check_h5_state(hid_t file, const char *series, int state, int key, int n,
                           const double flight[5])
{
    char base[128], name[200];
    snprintf(base, sizeof base, "/%s/state_%d", series, state);
    static const char *const attrs[] = {"V", "R", "S", "dT", "A"};
    for (int i = 0; i < 5; i++) {
        assert_true(read_attr(file, base, attrs[i]) == flight[i]);
    }
    assert_true(read_attr(file, base, "trim_theta") == 0.05);
    double *v = malloc(sizeof *v * 4 * (size_t)n);
    assert_non_null(v);
    int covered = 0;
    for (size_t d = 0; d < sizeof DATASETS / sizeof DATASETS[0]; d++) {
        snprintf(name, sizeof name, "%s/%s", base, DATASETS[d].name);
        int k = DATASETS[d].k;
        hsize_t dims[2] = {(hsize_t)n, (hsize_t)k};
        read_dataset(file, name, k == 1 ? 1 : 2, dims, v);
        for (int i = 0; i < n; i++) {
            for (int j = 0; j < k; j++) {
                double a = analytic(key, DATASETS[d].first + j, i);
                if (memcmp(&v[i * k + j], &a, sizeof a) != 0) {
                    fail_msg("%s[%d][%d] = %.17g, expected %.17g", name, i, j, v[i * k + j], a);
                }
            }
        }
        covered += k;
    }
    assert_int_equal(covered, ENV_COLUMNS);
    free(v);
}

static bool h5_has(hid_t file, const char *path)
{
    return H5Lexists(file, path, H5P_DEFAULT) > 0;
}

static void test_hdf5_all(void **state)
{
    (void)state;
    char out[600];
    jt_test_tmpdir_path(out, sizeof out, "all.h5");
    jt_error err = {0};
    assert_int_equal(jt_run_export(run_dir, JT_EXPORT_HDF5, NULL, -1, out, &err), JT_OK);
    hid_t file = H5Fopen(out, H5F_ACC_RDONLY, H5P_DEFAULT);
    assert_true(file >= 0);
    hid_t a = H5Aopen_by_name(file, "/", "format_version", H5P_DEFAULT, H5P_DEFAULT);
    int version = 0;
    assert_true(a >= 0 && H5Aread(a, H5T_NATIVE_INT, &version) >= 0);
    H5Aclose(a);
    assert_int_equal(version, 1);
    check_h5_state(file, "low", 0, 0, N_LOW0, (const double[]){20.5, 1.0, 0.0, 0.0, 100.0});
    check_h5_state(file, "low", 2, 2, N_LOW2, (const double[]){40.5, 2.5, -0.087, 15.0, 1524.0});
    /* the manoeuvre and the ground as attributes; none where there is no ground or landing */
    assert_true(read_attr(file, "/low/state_2", "turn_rate") == 0.12);
    assert_true(read_attr(file, "/low/state_2", "n") == 1);
    assert_true(read_attr(file, "/low/state_2", "H") == 25.0);
    assert_true(read_attr(file, "/low/state_2", "t_ground") == 1.25);
    assert_true(read_attr(file, "/low/state_2", "ground_x") == 31.5);
    assert_true(read_attr(file, "/low/state_2", "ground_y") == 1.5);
    assert_true(read_attr(file, "/low/state_0", "turn_rate") == 0);
    assert_false(H5Aexists_by_name(file, "/low/state_0", "H", H5P_DEFAULT) > 0);
    assert_false(H5Aexists_by_name(file, "/low/state_0", "t_ground", H5P_DEFAULT) > 0);
    check_h5_state(file, "high", 0, 4, N_HIGH0, (const double[]){60.5, 1.0, 0.0, -10.0, 3000.0});
    assert_false(h5_has(file, "/low/state_1")); /* failed */
    assert_false(h5_has(file, "/low/state_3")); /* not simulated */
    H5Fclose(file);
}

static void test_hdf5_one_state(void **state)
{
    (void)state;
    char out[600];
    jt_test_tmpdir_path(out, sizeof out, "one.h5");
    jt_error err = {0};
    assert_int_equal(jt_run_export(run_dir, JT_EXPORT_HDF5, "high", 0, out, &err), JT_OK);
    hid_t file = H5Fopen(out, H5F_ACC_RDONLY, H5P_DEFAULT);
    assert_true(file >= 0);
    check_h5_state(file, "high", 0, 4, N_HIGH0, (const double[]){60.5, 1.0, 0.0, -10.0, 3000.0});
    assert_false(h5_has(file, "/low"));
    H5Fclose(file);
}

/* The same file through h5py: what users' scripts will see (n x 3 arrays, attributes). */
static void test_hdf5_h5py(void **state)
{
    (void)state;
    const char *probe[] = {JT_PYTHON, "-c", "import h5py", NULL};
    if (access(JT_PYTHON, X_OK) != 0 || jt_test_run(probe, NULL, NULL) != 0) {
        const char *ci = getenv("CI");
        if (ci != NULL && ci[0] != '\0') {
            fail_msg("%s cannot import h5py and CI is set: the h5py check must run", JT_PYTHON);
        }
        print_message("SKIP: %s cannot import h5py (install python3-h5py)\n", JT_PYTHON);
        skip();
    }
    char out[600];
    jt_test_tmpdir_path(out, sizeof out, "py.h5");
    jt_error err = {0};
    assert_int_equal(jt_run_export(run_dir, JT_EXPORT_HDF5, NULL, -1, out, &err), JT_OK);
    const char *argv[] = {JT_PYTHON, JT_TESTS_DIR "/envelope/check_export_h5.py", out, NULL};
    jt_test_output r = jt_test_run_output(argv);
    if (r.code != 0) {
        fail_msg("check_export_h5.py exit %d:\n%s%s", r.code, r.out, r.err);
    }
    assert_non_null(strstr(r.out, "3 states ok"));
    jt_test_output_free(&r);
}

/* ---- errors ---- */

/* No file or temporary file named like out is left in the test folder. */
static void assert_no_output(const char *base)
{
    DIR *d = opendir(jt_test_tmpdir());
    assert_non_null(d);
    for (struct dirent *e = readdir(d); e != NULL; e = readdir(d)) {
        if (strncmp(e->d_name, base, strlen(base)) == 0) {
            fail_msg("%s left behind", e->d_name);
        }
    }
    closedir(d);
}

static jt_error expect_fail(const char *dir, jt_export_format fmt, const char *series, int st,
                            jt_status want, const char *text)
{
    char out[600];
    jt_test_tmpdir_path(out, sizeof out, fmt == JT_EXPORT_CSV ? "bad.csv" : "bad.h5");
    jt_error err = {0};
    jt_status got = jt_run_export(dir, fmt, series, st, out, &err);
    jt_test_assert_error(got, &err, .status = want, .message = {text});
    assert_no_output("bad.");
    return err;
}

static void test_bad_selection(void **state)
{
    (void)state;
    for (int fmt = JT_EXPORT_CSV; fmt <= JT_EXPORT_HDF5; fmt++) {
        jt_error e = expect_fail(run_dir, fmt, "nope", -1, JT_ERR_USAGE, "'nope'");
        assert_non_null(strstr(e.message, "low (4 states), high (1 state)"));
        assert_string_equal(e.field, "series");
        e = expect_fail(run_dir, fmt, "low", 4, JT_ERR_USAGE, "0 to 3");
        assert_string_equal(e.field, "state");
        expect_fail(run_dir, fmt, "high", 1, JT_ERR_USAGE, "series 'high' has states 0 to 0");
        expect_fail(run_dir, fmt, NULL, 9, JT_ERR_USAGE, "out of range");
        /* a failed state and a state not simulated: nothing to export */
        e = expect_fail(run_dir, fmt, "low", 1, JT_ERR_INPUT, "no stored trajectories in the run");
        assert_non_null(strstr(e.message, "series low, state 1"));
        expect_fail(run_dir, fmt, "low", 3, JT_ERR_INPUT, "no stored trajectories");
    }
}

static void test_bad_database(void **state)
{
    (void)state;
    char dir[600], path[700];
    jt_error e =
        expect_fail("/nonexistent/run", JT_EXPORT_CSV, NULL, -1, JT_ERR_IO, "no run database");
    assert_string_equal(e.path, "/nonexistent/run/jettison.db");

    jt_test_tmpdir_path(dir, sizeof dir, "text");
    mkdir(dir, 0777);
    snprintf(path, sizeof path, "%s/jettison.db", dir);
    jt_test_write_file(path, "series,state\nthis is not a database, but long enough to look like "
                             "one to a careless reader of headers ..........................\n");
    e = expect_fail(dir, JT_EXPORT_CSV, NULL, -1, JT_ERR_FORMAT, "not a jettison run database");
    assert_string_equal(e.path, path);
    expect_fail(dir, JT_EXPORT_HDF5, NULL, -1, JT_ERR_FORMAT, "not a jettison run database");

    /* an SQLite database of something else */
    jt_test_tmpdir_path(dir, sizeof dir, "other");
    mkdir(dir, 0777);
    snprintf(path, sizeof path, "%s/jettison.db", dir);
    sqlite3 *db = NULL;
    assert_int_equal(sqlite3_open(path, &db), SQLITE_OK);
    exec_ok(db, "CREATE TABLE t(x)");
    sqlite3_close(db);
    e = expect_fail(dir, JT_EXPORT_CSV, NULL, -1, JT_ERR_FORMAT, "not a jettison run database");
    assert_string_equal(e.path, path);

    /* a jettison database of another format */
    jt_test_tmpdir_path(dir, sizeof dir, "future");
    make_run(dir);
    snprintf(path, sizeof path, "%s/jettison.db", dir);
    assert_int_equal(sqlite3_open(path, &db), SQLITE_OK);
    exec_ok(db, "UPDATE meta SET value = '7' WHERE key = 'format_version'");
    sqlite3_close(db);
    e = expect_fail(dir, JT_EXPORT_HDF5, NULL, -1, JT_ERR_FORMAT, "format '7'");
    assert_string_equal(e.field, "format_version");

    /* the run folder given as the database file */
    expect_fail(path, JT_EXPORT_CSV, NULL, -1, JT_ERR_IO, "not a folder");
}

/* A damaged blob names the state and the column; nothing is written. */
static void test_damaged_blob(void **state)
{
    (void)state;
    char dir[600], path[700];
    jt_test_tmpdir_path(dir, sizeof dir, "damaged");
    make_run(dir);
    snprintf(path, sizeof path, "%s/jettison.db", dir);
    sqlite3 *db = NULL;
    assert_int_equal(sqlite3_open(path, &db), SQLITE_OK);
    exec_ok(db, "UPDATE trajectories SET data = substr(data, 1, 40) WHERE hash = 'h2'");
    sqlite3_close(db);
    for (int fmt = JT_EXPORT_CSV; fmt <= JT_EXPORT_HDF5; fmt++) {
        jt_error e = expect_fail(dir, fmt, NULL, -1, JT_ERR_FORMAT, "series 'low' state 2");
        assert_string_equal(e.field, "trajectories.data");
        assert_string_equal(e.path, path);
    }
    /* a sample count that does not match the blob */
    assert_int_equal(sqlite3_open(path, &db), SQLITE_OK);
    exec_ok(db, "UPDATE trajectories SET n = 12 WHERE hash = 'h0'");
    sqlite3_close(db);
    char want[32];
    snprintf(want, sizeof want, "expected %d", 12 * ENV_COLUMNS); /* 12 samples of every column */
    expect_fail(dir, JT_EXPORT_CSV, "low", 0, JT_ERR_FORMAT, want);
}

/* A run still writing: the export reads committed states only, beside an open writer. */
static void test_live_writer(void **state)
{
    (void)state;
    char dir[600], path[700], out[600];
    jt_test_tmpdir_path(dir, sizeof dir, "live");
    make_run(dir);
    snprintf(path, sizeof path, "%s/jettison.db", dir);
    sqlite3 *db = NULL;
    assert_int_equal(sqlite3_open(path, &db), SQLITE_OK);
    exec_ok(db, "PRAGMA journal_mode = WAL");
    exec_ok(db, "BEGIN IMMEDIATE");
    insert_traj(db, "h3", 0, 3, 3); /* not committed yet */
    jt_test_tmpdir_path(out, sizeof out, "live.csv");
    jt_error err = {0};
    assert_int_equal(jt_run_export(dir, JT_EXPORT_CSV, "low", -1, out, &err), JT_OK);
    check_csv(out, (const csv_expect[]){{"low", 0, 0, N_LOW0}, {"low", 2, 2, N_LOW2}}, 2);
    exec_ok(db, "COMMIT");
    assert_int_equal(jt_run_export(dir, JT_EXPORT_CSV, "low", -1, out, &err), JT_OK);
    check_csv(out,
              (const csv_expect[]){{"low", 0, 0, N_LOW0}, {"low", 2, 2, N_LOW2}, {"low", 3, 3, 3}},
              3);
    sqlite3_close(db);
}

/* ---- the command ---- */

static void test_cli(void **state)
{
    (void)state;
    char out[600], h5[600];
    jt_test_tmpdir_path(out, sizeof out, "cli.csv");
    jt_test_tmpdir_path(h5, sizeof h5, "cli.hdf5");
    jt_test_output r =
        jt_test_cli("export", run_dir, "--series", "low", "--state", "2", "-o", out, NULL);
    assert_int_equal(r.code, 0);
    jt_test_output_free(&r);
    check_csv(out, (const csv_expect[]){{"low", 2, 2, N_LOW2}}, 1);

    /* the format from the extension */
    r = jt_test_cli("export", run_dir, "-o", h5, NULL);
    assert_int_equal(r.code, 0);
    jt_test_output_free(&r);
    hid_t file = H5Fopen(h5, H5F_ACC_RDONLY, H5P_DEFAULT);
    assert_true(file >= 0);
    assert_true(h5_has(file, "/high/state_0"));
    H5Fclose(file);

    r = jt_test_cli("export", run_dir, "--series", "x", "-o", out, NULL);
    assert_int_equal(r.code, 2);
    assert_non_null(strstr(r.err, "no series 'x'"));
    jt_test_output_free(&r);

    r = jt_test_cli("export", run_dir, "--state", "2x", "-o", out, NULL);
    assert_int_equal(r.code, 2);
    assert_non_null(strstr(r.err, "--state"));
    jt_test_output_free(&r);

    r = jt_test_cli("export", run_dir, "--format", "xls", "-o", out, NULL);
    assert_int_equal(r.code, 2);
    assert_non_null(strstr(r.err, "csv or hdf5"));
    jt_test_output_free(&r);

    r = jt_test_cli("export", run_dir, NULL);
    assert_int_equal(r.code, 2);
    jt_test_output_free(&r);

    r = jt_test_cli("export", "/nonexistent/run", "-o", out, NULL);
    assert_int_equal(r.code, 3);
    assert_non_null(strstr(r.err, "/nonexistent/run/jettison.db"));
    jt_test_output_free(&r);

    r = jt_test_cli("export", "--help", NULL);
    assert_int_equal(r.code, 0);
    assert_non_null(strstr(r.out, "Usage: jettison export RUN"));
    jt_test_output_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_csv_one_state), cmocka_unit_test(test_csv_all),
        cmocka_unit_test(test_hdf5_all),      cmocka_unit_test(test_hdf5_one_state),
        cmocka_unit_test(test_hdf5_h5py),     cmocka_unit_test(test_bad_selection),
        cmocka_unit_test(test_bad_database),  cmocka_unit_test(test_damaged_blob),
        cmocka_unit_test(test_live_writer),   cmocka_unit_test(test_cli),
    };
    return cmocka_run_group_tests(tests, setup, jt_test_tmpdir_teardown);
}
