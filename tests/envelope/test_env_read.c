/* jt_run_data, the read-only view of a run folder that glTF, plots and renders use. Oracles: the
 * run's own summary CSV (every state's verdict and distances, as `jettison run` wrote them),
 * `jettison export` (the stored trajectories, both bodies, full precision), the store pose
 * recomputed here from the relative motion and the c.g. by an independent quaternion rotation,
 * and an exact distance query at the minimum's time that must give the summary's minimum
 * distance to the clearance tolerance. Error cases name the folder, series or state. */
#define _POSIX_C_SOURCE 200809L
#include "jt_test.h"

#include "jettison/envelope.h"
#include "jettison/run_data.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static const char ENVELOPE[] = "envelope:\n"
                               "  units: {V: kt, R: ft/min, S: deg, T: ISA, A: ft}\n"
                               "  series:\n"
                               "    - name: full\n"
                               "      V: [0 kt, 80 kt]\n"
                               "      R: [0, 1000]\n"
                               "      S: [0 deg, 10 deg]\n"
                               "      T: [ISA+15]\n"
                               "      A: [1000 ft]\n"
                               "    - name: fast\n"
                               "      V: [60 kt, 300 kt]      # 300 kt: no trim\n";
enum { N_FULL = 8, N_FAST = 2 };

static char case_path[512], run_dir[512];

static int group_setup(void **state)
{
    jt_test_tmpdir_setup(state);
    jt_test_make_example_run(ENVELOPE, "1.5 s", "run", case_path, sizeof case_path, run_dir,
                             sizeof run_dir);
    return 0;
}

/* ---- the summary CSV, read back ------------------------------------------------------------ */

/* Row i's field of column c as a number. */
static double number(const jt_test_table *t, int i, const char *c)
{
    return strtod(jt_test_table_field(t, i, c), NULL);
}

static void test_states_match_summary(void **state)
{
    (void)state;
    jt_run_data *d = jt_test_open_run(run_dir, false);
    const jt_envelope *e = jt_run_data_envelope(d);
    assert_int_equal(jt_envelope_series_count(e), 2);
    for (int s = 0; s < 2; s++) {
        const char *name = jt_envelope_series_name(e, s);
        int n = jt_envelope_state_count(e, s);
        assert_int_equal(n, s == 0 ? N_FULL : N_FAST);
        for (int i = 0; i < n; i++) {
            jt_state_record r;
            jt_error err = {0};
            assert_int_equal(jt_run_data_state(d, s, i, &r, &err), JT_OK);
            char path[700];
            snprintf(path, sizeof path, "%s/summary-%s.csv", run_dir, name);
            jt_test_table t = jt_test_read_table(path);
            assert_int_equal(atoi(jt_test_table_field(&t, i, "state")), i);
            assert_string_equal(jt_verdict_name(r.verdict), jt_test_table_field(&t, i, "result"));
            const char *unit = NULL;
            double V = jt_envelope_display_value(e, &r.state, 0, &unit);
            assert_string_equal(unit, "kt");
            assert_close(V, atof(jt_test_table_field(&t, i, "V_kt")), 1e-6);
            double R = jt_envelope_display_value(e, &r.state, 1, &unit);
            assert_close(R, atof(jt_test_table_field(&t, i, "R_ft_per_min")), 1e-5);
            if (r.verdict >= JT_VERDICT_CLEAR) {
                assert_close(r.min_distance,
                                    atof(jt_test_table_field(&t, i, "min_distance_m")),
                                    1e-8 * fabs(r.min_distance) + 1e-12);
                assert_string_equal(r.min_part_heli,
                                    jt_test_table_field(&t, i, "min_part_helicopter"));
                assert_close(r.t_separation, atof(jt_test_table_field(&t, i, "t_separation_s")),
                             1e-8);
                assert_close(r.carriage_distance,
                             atof(jt_test_table_field(&t, i, "carriage_distance_m")), 1e-8);
                assert_string_equal(r.carriage_part, jt_test_table_field(&t, i, "carriage_part"));
                if (isfinite(r.d_pass)) {
                    assert_close(r.d_pass, atof(jt_test_table_field(&t, i, "d_pass_m")), 1e-8);
                    assert_string_equal(r.pass_part, jt_test_table_field(&t, i, "pass_part"));
                }
                /* the flight ended one sample after the store had left the danger volume */
                assert_true(r.n_samples > 20);
                if (r.verdict != JT_VERDICT_COLLISION) {
                    assert_close(r.t_clear, 0.01 * (r.n_samples - 2), 1e-9);
                }
            }
            jt_test_table_free(&t);
        }
    }
    jt_state_record r;
    jt_error err = {0};
    assert_int_equal(jt_run_data_state(d, 1, 1, &r, &err), JT_OK); /* 300 kt */
    assert_int_equal(r.verdict, JT_VERDICT_FAILED);
    assert_true(strlen(r.reason) > 0);
    assert_int_equal(r.n_samples, 0);
    jt_run_data_close(d);
}

/* ---- trajectories against the export ------------------------------------------------------- */

static void test_trajectory_matches_export(void **state)
{
    (void)state;
    char out[700];
    jt_test_tmpdir_path(out, sizeof out, "full-3.csv");
    jt_test_run_ok((const char *const[]){JT_CLI_PATH, "export", run_dir, "--format", "csv",
                                         "--series", "full", "--state", "3", "-o", out, NULL});
    jt_test_table t = jt_test_read_table(out);
    jt_run_data *d = jt_test_open_run(run_dir, false);
    jt_run_traj tr;
    jt_error err = {0};
    assert_int_equal(jt_run_data_trajectory(d, 0, 3, &tr, &err), JT_OK);
    assert_int_equal(t.n_rows, tr.n);
    for (int i = 0; i < t.n_rows; i++) {
        assert_true(tr.t[i] == number(&t, i, "t_s"));
        assert_true(tr.store_pos_ned[i].z == number(&t, i, "store_z_ned_m"));
        assert_true(tr.store_q_ned[i].w == number(&t, i, "store_q_w"));
        assert_true(tr.heli_pos_ned[i].x == number(&t, i, "heli_x_ned_m"));
        assert_true(tr.heli_q_ned[i].y == number(&t, i, "heli_q_y"));
        assert_true(tr.rel.samples[i].pos_heli.y ==
                    number(&t, i, "rel_y_heli_m"));
        assert_true(tr.rel.samples[i].q_heli_from_store.z ==
                    number(&t, i, "rel_q_z"));
    }
    assert_int_equal(tr.rel.n, tr.n);
    /* 100 Hz (with t_s) until the store left the danger volume, unless a contact ended it */
    assert_true(tr.n_history > 20);
    assert_true(tr.history_t[tr.n_history - 1] <= tr.t[tr.n - 1]);
    for (int k = 1; k < tr.n_history; k++) {
        assert_true(tr.history_t[k] > tr.history_t[k - 1]);
        assert_true(tr.history_d[k] >= 0.0);
    }
    jt_run_traj_free(&tr);
    jt_run_data_close(d);
    jt_test_table_free(&t);
}

/* p rotated by unit quaternion q (scalar first): p + 2 w (v x p) + 2 v x (v x p). */
static jt_vec3 rotate(jt_quat q, jt_vec3 p)
{
    jt_vec3 v = {q.x, q.y, q.z};
    jt_vec3 c = {v.y * p.z - v.z * p.y, v.z * p.x - v.x * p.z, v.x * p.y - v.y * p.x};
    jt_vec3 cc = {v.y * c.z - v.z * c.y, v.z * c.x - v.x * c.z, v.x * c.y - v.y * c.x};
    return (jt_vec3){p.x + 2 * (q.w * c.x + cc.x), p.y + 2 * (q.w * c.y + cc.y),
                     p.z + 2 * (q.w * c.z + cc.z)};
}

static void test_pose_and_closest(void **state)
{
    (void)state;
    jt_run_data *d = jt_test_open_run(run_dir, true);
    assert_non_null(jt_run_data_helicopter(d, 0));
    assert_non_null(jt_run_data_store(d, 0));
    jt_vec3 cg = jt_run_data_store_cg(d, 0);
    for (int i = 0; i < N_FULL; i++) {
        jt_state_record r;
        jt_run_traj tr;
        jt_error err = {0};
        assert_int_equal(jt_run_data_state(d, 0, i, &r, &err), JT_OK);
        assert_int_equal(jt_run_data_trajectory(d, 0, i, &tr, &err), JT_OK);
        for (int k = 0; k < tr.n; k += 37) { /* the mesh origin: c.g. - R cg_body */
            const jt_rel_sample *s = &tr.rel.samples[k];
            jt_pose p = jt_run_data_store_pose(d, 0, &tr, s->t);
            jt_vec3 rc = rotate(s->q_heli_from_store, cg);
            assert_close(p.pos.x, s->pos_heli.x - rc.x, 1e-12);
            assert_close(p.pos.z, s->pos_heli.z - rc.z, 1e-12);
            jt_vec3 ex = rotate(s->q_heli_from_store, (jt_vec3){1, 0, 0});
            assert_close(p.rot.m[0][0], ex.x, 1e-12);
            assert_close(p.rot.m[2][0], ex.z, 1e-12);
        }
        assert_true(r.verdict >= JT_VERDICT_CLEAR);
        jt_clear_result c;
        assert_int_equal(jt_run_data_closest(d, 0, &tr, r.t_min, r.min_part_heli, &c, &err),
                         JT_OK);
        /* the stored minimum is to the case's distance tolerance, 1 mm */
        assert_close(c.distance, r.min_distance, 1.01e-3);
        double seg = sqrt(pow(c.point_b.x - c.point_a.x, 2) + pow(c.point_b.y - c.point_a.y, 2) +
                          pow(c.point_b.z - c.point_a.z, 2));
        assert_close(seg, c.distance, 1e-9);
        jt_run_traj_free(&tr);
    }
    jt_clear_result c;
    jt_run_traj tr;
    jt_error err = {0};
    assert_int_equal(jt_run_data_trajectory(d, 0, 0, &tr, &err), JT_OK);
    assert_int_equal(jt_run_data_closest(d, 0, &tr, 0.5, "no such part", &c, &err), JT_ERR_INPUT);
    assert_non_null(strstr(err.message, "no such part"));
    jt_run_traj_free(&tr);
    jt_run_data_close(d);
}

/* ---- errors -------------------------------------------------------------------------------- */

static void test_selection_errors(void **state)
{
    (void)state;
    jt_run_data *d = jt_test_open_run(run_dir, false);
    int s = -2;
    jt_error err = {0};
    assert_int_equal(jt_run_data_find_series(d, NULL, &s, &err), JT_ERR_USAGE);
    assert_non_null(strstr(err.message, "full (8 states), fast (2 states)"));
    assert_int_equal(jt_run_data_find_series(d, "fast", &s, &err), JT_OK);
    assert_int_equal(s, 1);
    assert_int_equal(jt_run_data_find_series(d, "slow", &s, &err), JT_ERR_USAGE);
    assert_non_null(strstr(err.message, "no series 'slow'"));
    jt_state_record r;
    assert_int_equal(jt_run_data_state(d, 0, N_FULL, &r, &err), JT_ERR_USAGE);
    assert_non_null(strstr(err.message, "states 0 to 7"));
    assert_string_equal(err.field, "state");
    jt_run_traj tr;
    assert_int_equal(jt_run_data_trajectory(d, 1, 1, &tr, &err), JT_ERR_INPUT);
    assert_non_null(strstr(err.message, "simulation failed"));
    assert_null(tr.t);
    jt_clear_result c;
    assert_int_equal(jt_run_data_trajectory(d, 0, 0, &tr, &err), JT_OK);
    assert_int_equal(jt_run_data_closest(d, 0, &tr, 0.1, NULL, &c, &err), JT_ERR_USAGE);
    jt_run_traj_free(&tr);
    jt_run_data_close(d);
}

static void test_open_errors(void **state)
{
    (void)state;
    jt_run_data *d = NULL;
    jt_error err = {0};
    char path[600];
    jt_test_tmpdir_path(path, sizeof path, "no-such-run");
    assert_int_equal(jt_run_data_open(path, NULL, &d, &err), JT_ERR_IO);
    assert_null(d);
    assert_non_null(strstr(err.message, "no run database"));
    assert_int_equal(jt_run_data_open(case_path, NULL, &d, &err), JT_ERR_IO);
    assert_non_null(strstr(err.message, "not a folder"));
    jt_test_tmpdir_path(path, sizeof path, "fake");
    assert_int_equal(mkdir(path, 0777), 0); /* a folder whose jettison.db is not a database */
    char db[700];
    snprintf(db, sizeof db, "%s/jettison.db", path);
    jt_test_write_file(db, "this is not an SQLite database, but some text long enough to be a "
                           "header of one hundred bytes or so, which SQLite checks first.....\n");
    assert_int_equal(jt_run_data_open(path, NULL, &d, &err), JT_ERR_FORMAT);
    assert_string_equal(err.path, db);
    assert_null(d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_states_match_summary),
        cmocka_unit_test(test_trajectory_matches_export),
        cmocka_unit_test(test_pose_and_closest),
        cmocka_unit_test(test_selection_errors),
        cmocka_unit_test(test_open_errors),
    };
    return cmocka_run_group_tests(tests, group_setup, jt_test_tmpdir_teardown);
}
