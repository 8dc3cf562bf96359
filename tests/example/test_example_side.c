/* `jettison example DIR --side left|right|both` (issue 24): the default is today's right-side
 * case to the byte; the left case is the right one's mirror image in the helicopter's x-z plane
 * (its pylon, its mount, its difference vector to the panel method's accuracy, and, for a
 * symmetric helicopter at no sideslip, its trajectories and closest passes); both sides give a
 * case of four series, each releasing one tank while the other stays on (docs/example.md). */
#include "jt_test.h"

#include "core/util.h"
#include "jettison/example.h"
#include "jettison/polar.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The SHA-256 of the default case's text files as they were before --side (commit 6c15c14):
 * the default must not move. Update them only when the example changes on purpose. */
#define CASE_YAML_SHA256 "0137a05d6a541182556acdd4412f40d2057ac37bface340a5c44abe1187e8d1d"
#define CAMERA_YAML_SHA256 "59b065b201cd5273861ee7af9648ad2dc9c962672144d60e30760bc6aa745940"

/* Mirror tolerances. The left and right fuselages are the same mesh, whose quads' diagonals
 * do not mirror, so the panel solution is mirror-symmetric only to its discretisation; that
 * asymmetry is well under the method's own error (4e-3 |U inf| at 0.2 body lengths,
 * docs/estimate-panel.md). */
#define DV_MIRROR_TOL 1e-3   /* |U inf| */
#define POS_MIRROR_TOL 5e-4  /* m: the store's c.g. relative to the helicopter */
#define QUAT_MIRROR_TOL 5e-4 /* its attitude's quaternion components (about 0.06 deg) */
#define DPASS_TOL 1e-3       /* m: the clearance's distance_tolerance */
#define SEP_SPEED_TOL 2e-4   /* m/s */
#define SEP_RATE_TOL 2e-2    /* deg/s */

static void expect_exit(jt_test_output *r, int code, const char *what)
{
    if (r->code != code) {
        fail_msg("%s: exit %d, expected %d\nstdout: %s\nstderr: %s", what, r->code, code,
                 r->out ? r->out : "", r->err ? r->err : "");
    }
}

/* The example written once per folder name into the test's temporary folder. */
static void example_dir(const char *name, const char *side, char *out, size_t size)
{
    jt_test_tmpdir_path(out, size, name);
    char probe[600];
    snprintf(probe, sizeof probe, "%s/case.yaml", out);
    FILE *fp = fopen(probe, "r");
    if (fp != NULL) {
        fclose(fp);
        return;
    }
    jt_test_output r = side != NULL ? jt_test_cli("example", out, "--side", side, NULL)
                                    : jt_test_cli("example", out, NULL);
    expect_exit(&r, 0, "jettison example");
    jt_test_output_free(&r);
}

static void assert_same_file(const char *a, const char *b, const char *name)
{
    char pa[700], pb[700];
    snprintf(pa, sizeof pa, "%s/%s", a, name);
    snprintf(pb, sizeof pb, "%s/%s", b, name);
    size_t na = 0, nb = 0;
    unsigned char *x = jt_test_read_bytes(pa, &na), *y = jt_test_read_bytes(pb, &nb);
    if (x == NULL || y == NULL || na != nb || memcmp(x, y, na) != 0) {
        fail_msg("%s differs between %s and %s", name, a, b);
    }
    free(x);
    free(y);
}

static void assert_sha256(const char *dir, const char *name, const char *hex)
{
    char path[700], got[65];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    jt_error err = {0};
    assert_int_equal(jt_sha256_file(path, got, &err), JT_OK);
    if (strcmp(got, hex) != 0) {
        fail_msg("%s: SHA-256 %s, expected today's %s (the default example changed)", name, got,
                 hex);
    }
}

/* ---- the CSV files, by line: line 0 the header, line k the k-th row ---- */

static const char *csv_text(const jt_test_table *t, int line, const char *column)
{
    return jt_test_table_field(t, line - 1, column);
}

static double csv_value(const jt_test_table *t, int line, const char *column)
{
    return strtod(csv_text(t, line, column), NULL);
}

/* ---- rewriting a written case ---- */

static int occurrences(const char *text, const char *what)
{
    int n = 0;
    for (const char *at = strstr(text, what); at != NULL; at = strstr(at + 1, what)) {
        n++;
    }
    return n;
}

static void replace_in_file(const char *path, const char *const (*pairs)[2], int n)
{
    char *text = jt_test_read_file(path);
    assert_non_null(text);
    for (int i = 0; i < n; i++) {
        if (strstr(text, pairs[i][0]) == NULL) {
            fail_msg("%s does not hold '%s'", path, pairs[i][0]);
        }
        char *next = jt_test_replace_all(text, pairs[i][0], pairs[i][1]);
        free(text);
        text = next;
    }
    jt_test_write_file(path, text);
    free(text);
}

/* A small envelope, V 0, 60, 120 kt, R 0 and 1000 ft/min, no sideslip, in every series. */
static const char *const SMALL_ENVELOPE[][2] = {
    {"      V: {from: 0 kt, to: 150 kt, step: 30 kt}\n", "      V: [0, 60, 120]\n"},
    {"      R: [-1000, 0, 1000, 2000]", "      R: [0, 1000]"},
    {"      S: [-30 deg, -15 deg, 0 deg, 15 deg, 30 deg]", "      S: [0 deg]"}};

/* Two states per series, hover and 120 kt climbing, for the case with both tanks: its four
 * series on the 6DoF helicopter with the flapped disc per state took 94 s of the test's 190 s
 * under AddressSanitizer at SMALL_ENVELOPE's six. */
static const char *const BOTH_ENVELOPE[][2] = {
    {"      V: {from: 0 kt, to: 150 kt, step: 30 kt}\n", "      V: [0, 120]\n"},
    {"      R: [-1000, 0, 1000, 2000]", "      R: [1000]"},
    {"      S: [-30 deg, -15 deg, 0 deg, 15 deg, 30 deg]", "      S: [0 deg]"}};

/* The Puma, carrying the tank, has no mirror image: its tail rotor and its rotor's sense of
 * turning trim it rolled 2-3.5 deg with a side force. The mirror test needs a helicopter that
 * has one: the same flight states from a trim table at the Puma's pitch, induced velocity and
 * wake skew (`jettison trim` of this case at those states) with no roll, the rotor's wake from
 * the Puma's hub and disc, the helicopter flown steady (a table drives no 6DoF model) and no
 * flapped disc (a table has no flapping). */
static const char *const SYMMETRIC_HELICOPTER[][2] = {
    {"helicopter:\n  data: puma.yaml\n", "helicopter:\n  trim_table: trims.csv\n"},
    {"interaction:\n", "interaction:\n  rotor: {hub: [-0.0375 m, 0 m, -2.157 m], radius: 7.5 m, "
                       "shaft_tilt: 5 deg}\n"},
    {"helicopter: 6dof", "helicopter: steady"},
    {"  main_rotor: {part: main_rotor}\n", ""}};

static const char SYMMETRIC_TRIMS[] =
    "V [kt],R [ft/min],S [deg],dT,A [ft],theta [deg],phi [deg],vi,chi [deg]\n"
    "0,0,0,15,1000,1.27,0,12.17,0\n"
    "0,1000,0,15,1000,1.28,0,15.49,2.40\n"
    "60,0,0,15,1000,0.25,0,4.66,76.79\n"
    "60,1000,0,15,1000,-0.14,0,4.61,85.75\n"
    "120,0,0,15,1000,-1.96,0,2.38,80.86\n"
    "120,1000,0,15,1000,-2.87,0,2.28,84.74\n";

/* The example of `side` made symmetric and small, run; its folder in out. */
static void run_symmetric(const char *name, const char *side, char *out, size_t size)
{
    /* a copy of the side's folder: writing the example again took 11 s under ASan */
    char from[512], cmd[1200];
    example_dir(side, side, from, sizeof from);
    jt_test_tmpdir_path(out, size, name);
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && cp -R '%s' '%s'", out, from, out);
    assert_int_equal(system(cmd), 0);
    char path[700];
    snprintf(path, sizeof path, "%s/case.yaml", out);
    replace_in_file(path, SYMMETRIC_HELICOPTER, 4);
    replace_in_file(path, SMALL_ENVELOPE, 3);
    snprintf(path, sizeof path, "%s/trims.csv", out);
    jt_test_write_file(path, SYMMETRIC_TRIMS);
    snprintf(path, sizeof path, "%s/case.yaml", out);
    jt_test_output r = jt_test_cli("run", path, "-q", "-j", "2", NULL);
    expect_exit(&r, 0, "jettison run (symmetric)");
    assert_non_null(strstr(r.out, "0 failed"));
    jt_test_output_free(&r);
}

/* ---- the tests ---- */

static void test_default_is_todays_right_case(void **state)
{
    (void)state;
    char def[512], right[512];
    example_dir("default", NULL, def, sizeof def);
    example_dir("right", "right", right, sizeof right);
    static const char *const files[] = {"case.yaml",
                                        "camera.yaml",
                                        "puma.yaml",
                                        "tank.h5",
                                        "mount.h5",
                                        "meshes/tank.stl",
                                        "meshes/fuselage.stl",
                                        "meshes/engine_pylon.stl",
                                        "meshes/tail_boom_end.stl",
                                        "meshes/horizontal_stabiliser.stl",
                                        "meshes/fin.stl",
                                        "meshes/landing_gear.stl",
                                        "meshes/side_pylon.stl",
                                        "meshes/main_rotor.stl",
                                        "meshes/tail_rotor.stl"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        assert_same_file(def, right, files[i]);
    }
    assert_sha256(def, "case.yaml", CASE_YAML_SHA256);
    assert_sha256(def, "camera.yaml", CAMERA_YAML_SHA256);
}

/* The parts' boxes: the left pylon is the right one's mirror image, every other part the same
 * (the tail rotor stays on the right); both sides have both pylons, named apart. */
static void test_left_pylon_is_the_mirror(void **state)
{
    (void)state;
    jt_mesh *m[3] = {NULL, NULL, NULL};
    jt_error err = {0};
    for (int s = 0; s < 3; s++) {
        jt_example_opts o = jt_example_opts_default();
        o.resolution = 0.25; /* the boxes do not need the curved parts' facets */
        o.side = (jt_example_side)s;
        assert_int_equal(jt_example_helicopter(&o, &m[s], &err), JT_OK);
    }
    assert_int_equal(jt_mesh_part_count(m[0]), 9);
    assert_int_equal(jt_mesh_part_count(m[1]), 9);
    assert_int_equal(jt_mesh_part_count(m[2]), 10);
    for (int i = 0; i < 9; i++) {
        const jt_mesh_part *r = jt_mesh_get_part(m[0], i), *l = jt_mesh_get_part(m[1], i);
        assert_string_equal(r->name, l->name);
        bool pylon = strcmp(r->name, "side_pylon") == 0;
        assert_close(l->bbox_min.y, pylon ? -r->bbox_max.y : r->bbox_min.y, 1e-12);
        assert_close(l->bbox_max.y, pylon ? -r->bbox_min.y : r->bbox_max.y, 1e-12);
        assert_close(l->bbox_min.x, r->bbox_min.x, 1e-12);
        assert_close(l->bbox_max.z, r->bbox_max.z, 1e-12);
    }
    assert_string_equal(jt_mesh_get_part(m[2], 6)->name, "side_pylon_right");
    assert_string_equal(jt_mesh_get_part(m[2], 7)->name, "side_pylon_left");
    assert_close(jt_mesh_get_part(m[2], 7)->bbox_max.y, -jt_mesh_get_part(m[0], 6)->bbox_min.y,
                 1e-12);
    jt_vec3 r = jt_example_mount_position_pitched(0.05), l = jt_example_mount_position_left(0.05);
    assert_true(r.y > 0 && l.y == -r.y && l.x == r.x && l.z == r.z);
    for (int s = 0; s < 3; s++) {
        jt_mesh_destroy(m[s]);
    }
}

static jt_polar *load_polar(const char *dir, const char *name)
{
    char path[700];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    jt_polar *p = NULL;
    jt_error err = {0};
    if (jt_polar_load(path, &p, &err) != JT_OK) {
        fail_msg("%s: %s", path, err.message);
    }
    return p;
}

/* The mirror in the x-z plane takes the inflow d(alpha, beta) to d(alpha, -beta) and the
 * difference vector, a true vector, to (dvx, -dvy, dvz) (docs/frames.md, "The fuselage
 * difference vector"): the left mount's polar at (alpha, beta) is the right one's at
 * (alpha, -beta) with dvy negated. Checked on the 15 deg sample grid and between its nodes. */
static double dv_mirror_error(const jt_polar *right, const jt_polar *left, double *dvy0)
{
    double worst = 0;
    for (double a = -90; a <= 90; a += 7.5) {
        for (double b = -180; b <= 180; b += 7.5) {
            jt_vec3 r = jt_polar_lookup_vector(right, a, -b),
                    l = jt_polar_lookup_vector(left, a, b);
            worst = fmax(worst, fmax(fabs(l.x - r.x), fmax(fabs(l.y + r.y), fabs(l.z - r.z))));
        }
    }
    dvy0[0] = jt_polar_lookup_vector(right, 0, 0).y;
    dvy0[1] = jt_polar_lookup_vector(left, 0, 0).y;
    return worst;
}

static void test_left_difference_vector_is_the_mirror(void **state)
{
    (void)state;
    char right[512], left[512], both[512];
    example_dir("default", NULL, right, sizeof right);
    example_dir("left", "left", left, sizeof left);
    example_dir("both", "both", both, sizeof both);
    jt_polar *r = load_polar(right, "mount.h5"), *l = load_polar(left, "mount.h5");
    double dvy0[2];
    double e = dv_mirror_error(r, l, dvy0);
    printf("left mount's difference vector against the right's mirrored: largest difference "
           "%.2e |U inf|; dvy at alpha = beta = 0: %.5f right, %.5f left\n",
           e, dvy0[0], dvy0[1]);
    assert_true(e < DV_MIRROR_TOL);
    /* beside the cabin the flow turns inboard: towards -y on the right, +y on the left */
    assert_true(dvy0[0] < -0.003 && dvy0[1] > 0.003);
    /* with both sides: the same polars, from the same panel solution */
    jt_polar *br = load_polar(both, "mount-right.h5"), *bl = load_polar(both, "mount-left.h5");
    for (double a = -90; a <= 90; a += 15) {
        for (double b = -180; b <= 180; b += 15) {
            jt_vec3 x = jt_polar_lookup_vector(r, a, b), y = jt_polar_lookup_vector(br, a, b);
            jt_vec3 u = jt_polar_lookup_vector(l, a, b), v = jt_polar_lookup_vector(bl, a, b);
            assert_true(x.x == y.x && x.y == y.y && x.z == y.z);
            assert_true(u.x == v.x && u.y == v.y && u.z == v.z);
        }
    }
    jt_polar_destroy(r);
    jt_polar_destroy(l);
    jt_polar_destroy(br);
    jt_polar_destroy(bl);
}

/* A symmetric helicopter at no sideslip: the left tank's flight is the right one's mirror
 * image, state by state and series by series: the same separation (t_s, u, w, q; v, p, r
 * negated) and the same closest pass to the same part. */
static void compare_summaries(const char *right, const char *left, const char *series)
{
    char pr[700], pl[700];
    snprintf(pr, sizeof pr, "%s/results/summary-%s.csv", right, series);
    snprintf(pl, sizeof pl, "%s/results/summary-%s.csv", left, series);
    jt_test_table r = jt_test_read_table(pr), l = jt_test_read_table(pl);
    assert_int_equal(r.n_rows, 6);
    assert_int_equal(l.n_rows, 6);
    static const struct {
        const char *col;
        double sign, tol;
    } m[] = {{"t_separation_s", 1, 1e-4},       {"sep_u_mps", 1, SEP_SPEED_TOL},
             {"sep_v_mps", -1, SEP_SPEED_TOL},  {"sep_w_mps", 1, SEP_SPEED_TOL},
             {"sep_p_degps", -1, SEP_RATE_TOL}, {"sep_q_degps", 1, SEP_RATE_TOL},
             {"sep_r_degps", -1, SEP_RATE_TOL}, {"d_pass_m", 1, DPASS_TOL},
             {"min_distance_m", 1, DPASS_TOL}};
    double worst_pass = 0;
    for (int row = 1; row <= r.n_rows; row++) {
        assert_string_equal(csv_text(&r, row, "result"), csv_text(&l, row, "result"));
        assert_string_equal(csv_text(&r, row, "pass_part"), csv_text(&l, row, "pass_part"));
        for (size_t k = 0; k < sizeof m / sizeof m[0]; k++) {
            double x = csv_value(&r, row, m[k].col), y = m[k].sign * csv_value(&l, row, m[k].col);
            if (!(fabs(x - y) <= m[k].tol)) {
                fail_msg("%s state %d: %s %.9g right, %.9g left mirrored", series, row - 1,
                         m[k].col, x, y);
            }
        }
        worst_pass =
            fmax(worst_pass, fabs(csv_value(&r, row, "d_pass_m") - csv_value(&l, row, "d_pass_m")));
    }
    printf("%s: closest passes equal to %.2e m\n", series, worst_pass);
    jt_test_table_free(&r);
    jt_test_table_free(&l);
}

/* One state's exported flight, left against right: the store relative to the helicopter,
 * y negated, and its attitude mirrored, q = (w, x, y, z) -> (w, -x, y, -z), at every sample. */
static void compare_flights(const char *right, const char *left, const char *series, const char *st)
{
    char run[700], out[2][700];
    const char *dirs[2] = {right, left};
    for (int k = 0; k < 2; k++) {
        snprintf(run, sizeof run, "%s/results", dirs[k]);
        snprintf(out[k], sizeof out[k], "%s/flight-%s-%s.csv", dirs[k], series, st);
        jt_test_output r =
            jt_test_cli("export", run, "--series", series, "--state", st, "-o", out[k], NULL);
        expect_exit(&r, 0, "jettison export");
        jt_test_output_free(&r);
    }
    jt_test_table r = jt_test_read_table(out[0]), l = jt_test_read_table(out[1]);
    assert_int_equal(r.n_rows, l.n_rows);
    static const struct {
        const char *col;
        double sign, tol;
    } m[] = {{"rel_x_heli_m", 1, POS_MIRROR_TOL}, {"rel_y_heli_m", -1, POS_MIRROR_TOL},
             {"rel_z_heli_m", 1, POS_MIRROR_TOL}, {"rel_q_w", 1, QUAT_MIRROR_TOL},
             {"rel_q_x", -1, QUAT_MIRROR_TOL},    {"rel_q_y", 1, QUAT_MIRROR_TOL},
             {"rel_q_z", -1, QUAT_MIRROR_TOL}};
    double worst = 0;
    for (int row = 1; row <= r.n_rows; row++) {
        for (size_t k = 0; k < sizeof m / sizeof m[0]; k++) {
            double x = csv_value(&r, row, m[k].col), y = m[k].sign * csv_value(&l, row, m[k].col);
            if (!(fabs(x - y) <= m[k].tol)) {
                fail_msg("%s state %s sample %d: %s %.9g right, %.9g left mirrored", series, st,
                         row, m[k].col, x, y);
            }
            worst = k < 3 ? fmax(worst, fabs(x - y)) : worst;
        }
    }
    /* the flight moves the tank sideways enough for a sign error to show */
    assert_true(fabs(csv_value(&r, r.n_rows, "rel_y_heli_m") - 1.45) > 0.01);
    printf("%s state %s: %d samples, the c.g.'s mirror to %.2e m\n", series, st, r.n_rows,
           worst);
    jt_test_table_free(&r);
    jt_test_table_free(&l);
}

static void test_symmetric_state_mirrors(void **state)
{
    (void)state;
    char right[512], left[512];
    run_symmetric("sym-right", "right", right, sizeof right);
    run_symmetric("sym-left", "left", left, sizeof left);
    compare_summaries(right, left, "part-full");
    compare_summaries(right, left, "empty");
    compare_flights(right, left, "empty", "3"); /* 60 kt, 1000 ft/min: pitches up, yaws */
    compare_flights(right, left, "empty", "4"); /* 120 kt level: strikes the fuselage */
    compare_flights(right, left, "part-full", "0");
}

/* Both sides: four series, each releasing one tank with the other on (the same trim for the
 * mirrored loads), the left tank's series meeting only the left pylon at its release. */
static void test_both_sides_case(void **state)
{
    (void)state;
    char dir[512], path[700];
    example_dir("both", "both", dir, sizeof dir);
    snprintf(path, sizeof path, "%s/case.yaml", dir);
    /* each of the four series has the default's 120-state envelope (the test's first version
     * asked `jettison plan` for 480 states: 30 s under AddressSanitizer, flying 32 corners) */
    char *text = jt_test_read_file(path);
    for (int i = 0; i < 3; i++) {
        assert_int_equal(occurrences(text, BOTH_ENVELOPE[i][0]), 4);
    }
    free(text);
    replace_in_file(path, BOTH_ENVELOPE, 3);
    jt_test_output r = jt_test_cli("run", path, "-q", "-j", "2", NULL);
    expect_exit(&r, 0, "jettison run (both)");
    assert_non_null(strstr(r.out, "8 states in 4 series"));
    assert_non_null(strstr(r.out, "0 failed"));
    jt_test_output_free(&r);
    static const char *const series[] = {"part-full-right", "empty-right", "part-full-left",
                                         "empty-left"};
    jt_test_table t[4];
    for (int s = 0; s < 4; s++) {
        snprintf(path, sizeof path, "%s/results/summary-%s.csv", dir, series[s]);
        t[s] = jt_test_read_table(path);
        assert_int_equal(t[s].n_rows, 2);
    }
    for (int row = 1; row < 3; row++) {
        for (int s = 0; s < 4; s++) {
            char part[64];
            snprintf(part, sizeof part, "%s", csv_text(&t[s], row, "min_part_helicopter"));
            /* the tank that stays on, and the other side's pylon, are never the nearest */
            assert_null(strstr(part, s < 2 ? "left" : "right"));
            assert_true(csv_value(&t[s], row, "d_pass_m") >= 0);
        }
        /* the helicopter carries both tanks either way: one trim for the mirrored loads */
        for (int s = 0; s < 2; s++) {
            assert_close(csv_value(&t[s], row, "roll_deg"), csv_value(&t[s + 2], row, "roll_deg"),
                         1e-6);
        }
    }
    for (int s = 0; s < 4; s++) {
        jt_test_table_free(&t[s]);
    }
    /* a camera for each tank: the left one's is the right one's mirrored */
    double pos[2][3], look[2][3];
    static const char *const cameras[2] = {"camera.yaml", "camera-left.yaml"};
    for (int k = 0; k < 2; k++) {
        snprintf(path, sizeof path, "%s/%s", dir, cameras[k]);
        char *cam = jt_test_read_file(path);
        const char *p = strstr(cam, "\nposition: ["), *l = strstr(cam, "\nlook_at: [");
        assert_true(p != NULL && l != NULL);
        assert_int_equal(sscanf(p, "\nposition: [%lf m, %lf m, %lf m]", &pos[k][0], &pos[k][1],
                                &pos[k][2]), 3);
        assert_int_equal(sscanf(l, "\nlook_at: [%lf m, %lf m, %lf m]", &look[k][0], &look[k][1],
                                &look[k][2]), 3);
        const char *series_line = k == 0 ? "--series part-full-right" : "--series part-full-left";
        assert_non_null(strstr(cam, series_line));
        free(cam);
    }
    for (int i = 0; i < 3; i++) {
        assert_true(pos[1][i] == (i == 1 ? -pos[0][i] : pos[0][i]));
        assert_true(look[1][i] == (i == 1 ? -look[0][i] : look[0][i]));
    }
    assert_true(pos[0][1] > 0); /* the right tank's camera on the right */
}

static void test_bad_side_is_refused(void **state)
{
    (void)state;
    char dir[512];
    jt_test_tmpdir_path(dir, sizeof dir, "bad-side");
    jt_test_output r = jt_test_cli("example", dir, "--side", "port", NULL);
    expect_exit(&r, 2, "jettison example --side port");
    assert_non_null(strstr(r.err, "--side expects right, left or both, found 'port'"));
    jt_test_output_free(&r);
    jt_example_case_opts o = {.geometry = {.side = (jt_example_side)5}};
    jt_error err = {0};
    assert_int_equal(jt_example_write_case(dir, &o, &err), JT_ERR_INPUT);
    assert_string_equal(err.field, "side");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_default_is_todays_right_case),
        cmocka_unit_test(test_left_pylon_is_the_mirror),
        cmocka_unit_test(test_left_difference_vector_is_the_mirror),
        cmocka_unit_test(test_symmetric_state_mirrors),
        cmocka_unit_test(test_both_sides_case),
        cmocka_unit_test(test_bad_side_is_refused),
    };
    return cmocka_run_group_tests(tests, jt_test_tmpdir_setup, jt_test_tmpdir_teardown);
}
