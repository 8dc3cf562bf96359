/* jettison distance, run as a user runs it. Oracle: a jt_clear_tracker over the same STL files
 * at the same poses in the same order, as the CLI runs its queries (the CLI's numbers must
 * round-trip to its results bit for bit), whose distances and flags are jt_clear_query's,
 * plus a few answers known in closed form (boxes face to face). Error cases: the exit codes
 * of docs/cli.md, the file:line in the message, and nothing on stdout. */
#include "jt_test.h"

#include "jettison/clearance.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *cli = JT_CLI_PATH;

static char a_path[512], b_path[512], poses_path[512];

/* ---- fixtures ---- */

static void stl_facet(FILE *fp, const double v[3][3])
{
    fprintf(fp, "facet normal 0 0 0\n outer loop\n");
    for (int k = 0; k < 3; k++) {
        fprintf(fp, "  vertex %.17g %.17g %.17g\n", v[k][0], v[k][1], v[k][2]);
    }
    fprintf(fp, " endloop\nendfacet\n");
}

/* A box centre c, half sides h, as 12 facets (two per face, outward), after `lead` degenerate
 * facets (dropped on load; the kept facets keep their file numbers). */
static void write_box(const char *path, const double c[3], const double h[3], int lead)
{
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fprintf(fp, "solid box\n");
    for (int i = 0; i < lead; i++) {
        const double d[3][3] = {{c[0], c[1], c[2]}, {c[0], c[1], c[2]}, {c[0] + h[0], c[1], c[2]}};
        stl_facet(fp, d);
    }
    double v[8][3];
    for (int i = 0; i < 8; i++) {
        v[i][0] = c[0] + ((i & 4) ? h[0] : -h[0]);
        v[i][1] = c[1] + ((i & 2) ? h[1] : -h[1]);
        v[i][2] = c[2] + ((i & 1) ? h[2] : -h[2]);
    }
    static const int q[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                                {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
    for (int f = 0; f < 6; f++) {
        const int t[2][3] = {{q[f][0], q[f][1], q[f][2]}, {q[f][0], q[f][2], q[f][3]}};
        for (int k = 0; k < 2; k++) {
            const double tri[3][3] = {{v[t[k][0]][0], v[t[k][0]][1], v[t[k][0]][2]},
                                      {v[t[k][1]][0], v[t[k][1]][1], v[t[k][1]][2]},
                                      {v[t[k][2]][0], v[t[k][2]][1], v[t[k][2]][2]}};
            stl_facet(fp, tri);
        }
    }
    fprintf(fp, "endsolid box\n");
    fclose(fp);
}

/* The poses file: both formats, comments, blank lines, a CRLF line and tabs. Line numbers in
 * comments are the file's. */
static const char poses_text[] =
    "# poses of B in A's frame\n"                                  /* 1 */
    "3 0 0 1 0 0 0\n"                                              /* 2: gap 1.5 */
    "\n"                                                           /* 3 */
    "   # an indented comment\n"                                   /* 4 */
    "0 2.25 0  1 0 0  0 1 0  0 0 1   # a matrix: gap 0.75\n"       /* 5 */
    "1.2 0.1 -0.2 0.96592582628906831 0 0 0.25881904510252074\r\n" /* 6: crossing */
    "0\t0\t0\t1\t0\t0\t0\n"                                        /* 7: contained */
    "0.3 -2.1 1.9 0.5 0.5 0.5 0.5\n"                               /* 8 */
    "-2 1 0.5  0 1 0  0 0 -1  -1 0 0\n"                            /* 9: matrix turn */
    "1e5 0 0 1 0 0 0\n";                                           /* 10: far */
enum { N_POSES = 7 };

static int setup(void **state)
{
    if (jt_test_tmpdir_setup(state) != 0) {
        return -1;
    }
    jt_test_tmpdir_path(a_path, sizeof a_path, "a.stl");
    jt_test_tmpdir_path(b_path, sizeof b_path, "b.stl");
    jt_test_tmpdir_path(poses_path, sizeof poses_path, "poses.txt");
    write_box(a_path, (double[3]){0, 0, 0}, (double[3]){1, 1, 1}, 0);
    write_box(b_path, (double[3]){0, 0, 0}, (double[3]){0.5, 0.5, 0.5}, 2);
    jt_test_write_file(poses_path, poses_text);
    return 0;
}

/* The poses as the CLI reads them (docs/cli.md): quaternions normalised, matrices through their
 * nearest quaternion. */
static void expected_poses(jt_pose p[N_POSES])
{
    const double q7[][7] = {{3, 0, 0, 1, 0, 0, 0},
                            {1.2, 0.1, -0.2, 0.96592582628906831, 0, 0, 0.25881904510252074},
                            {0, 0, 0, 1, 0, 0, 0},
                            {0.3, -2.1, 1.9, 0.5, 0.5, 0.5, 0.5},
                            {1e5, 0, 0, 1, 0, 0, 0}};
    const double m12[][12] = {{0, 2.25, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1},
                              {-2, 1, 0.5, 0, 1, 0, 0, 0, -1, -1, 0, 0}};
    const int order[N_POSES] = {0, -1, 1, 2, 3, -2, 4}; /* >= 0: q7 row; < 0: m12 row -1-k */
    for (int i = 0; i < N_POSES; i++) {
        if (order[i] >= 0) {
            const double *v = q7[order[i]];
            p[i] = jt_pose_make((jt_vec3){v[0], v[1], v[2]},
                                jt_quat_normalize((jt_quat){v[3], v[4], v[5], v[6]}));
        } else {
            const double *v = m12[-1 - order[i]];
            jt_mat3 r = {{{v[3], v[4], v[5]}, {v[6], v[7], v[8]}, {v[9], v[10], v[11]}}};
            p[i] =
                jt_pose_make((jt_vec3){v[0], v[1], v[2]}, jt_quat_normalize(jt_quat_from_mat3(r)));
        }
    }
}

static jt_mesh *load(const char *path)
{
    jt_mesh *m = NULL;
    jt_error err = {0};
    if (jt_mesh_load(path, NULL, &m, &err) != JT_OK) {
        fail_msg("%s: %s", path, err.message);
    }
    return m;
}

/* ---- reading the output ---- */

/* Splits text into lines (in place); returns their count. */
static int split_lines(char *text, char **lines, int max)
{
    int n = 0;
    char *s = text;
    while (*s != '\0') {
        char *nl = strchr(s, '\n');
        assert_non_null(nl); /* every line ends with a newline */
        *nl = '\0';
        assert_true(n < max);
        lines[n++] = s;
        s = nl + 1;
    }
    return n;
}

/* Splits a line at single spaces; returns the token count. */
static int split_tokens(char *line, char **tok, int max)
{
    int n = 0;
    char *s = line;
    for (;;) {
        assert_true(n < max);
        tok[n++] = s;
        char *sp = strchr(s, ' ');
        if (sp == NULL) {
            return n;
        }
        *sp = '\0';
        s = sp + 1;
        assert_true(*s != ' ' && *s != '\0'); /* single separators, none trailing */
    }
}

/* The token is %.17g of want: it reads back to the same double (or is "nan" / "inf"). */
static void check_number(const char *tok, double want)
{
    if (isnan(want)) {
        assert_string_equal(tok, "nan");
        return;
    }
    char buf[64];
    snprintf(buf, sizeof buf, "%.17g", want);
    assert_string_equal(tok, buf);
    char *end = NULL;
    double got = strtod(tok, &end);
    assert_true(*end == '\0');
    assert_true(got == want);
}

static void check_int(const char *tok, long want)
{
    char *end = NULL;
    long got = strtol(tok, &end, 10);
    assert_true(*end == '\0' && end != tok);
    assert_int_equal(got, want);
}

static int facet(const jt_mesh *m, int tri)
{
    return tri >= 0 ? jt_mesh_triangle_facet(m, tri) : -1;
}

/* collides distance ax ay az bx by bz triA triB, from tok[0]. */
static void check_distance_tokens(char **tok, const jt_mesh *a, const jt_mesh *b,
                                  const jt_clear_result *r)
{
    check_int(tok[0], r->colliding ? 1 : 0);
    check_number(tok[1], r->distance);
    const double pts[6] = {r->point_a.x, r->point_a.y, r->point_a.z,
                           r->point_b.x, r->point_b.y, r->point_b.z};
    for (int k = 0; k < 6; k++) {
        check_number(tok[2 + k], pts[k]);
    }
    check_int(tok[8], facet(a, r->tri_a));
    check_int(tok[9], facet(b, r->tri_b));
}

static jt_clear_result query(const jt_mesh *a, const jt_mesh *b, const jt_pose *p,
                             const jt_clear_opts *o)
{
    jt_clear_result r;
    jt_error err = {0};
    if (jt_clear_query(a, b, p, o, &r, &err) != JT_OK) {
        fail_msg("jt_clear_query: %s", err.message);
    }
    return r;
}

/* The CLI's own sequence of queries: one tracker over the poses in the file's order. */
static jt_clear_result tquery(jt_clear_tracker *t, const jt_pose *p, const jt_clear_opts *o)
{
    jt_clear_result r;
    jt_error err = {0};
    if (jt_clear_tracker_query(t, p, o, &r, &err) != JT_OK) {
        fail_msg("jt_clear_tracker_query: %s", err.message);
    }
    return r;
}

static jt_clear_tracker *tracker(const jt_mesh *a, const jt_mesh *b)
{
    jt_clear_tracker *t = NULL;
    jt_error err = {0};
    if (jt_clear_tracker_create(a, b, &t, &err) != JT_OK) {
        fail_msg("jt_clear_tracker_create: %s", err.message);
    }
    return t;
}

/* ---- tests ---- */

static void test_distance_lines(void **state)
{
    (void)state;
    jt_test_output r = jt_test_cli("distance", a_path, b_path, poses_path, NULL);
    if (r.code != 0) {
        fail_msg("exit %d: %s", r.code, r.err);
    }
    char *lines[32], *tok[32];
    assert_int_equal(split_lines(r.out, lines, 32), N_POSES);
    jt_mesh *a = load(a_path), *b = load(b_path);
    jt_pose p[N_POSES];
    expected_poses(p);
    jt_clear_tracker *t = tracker(a, b);
    for (int i = 0; i < N_POSES; i++) {
        assert_int_equal(split_tokens(lines[i], tok, 32), 10);
        jt_clear_result want = tquery(t, &p[i], NULL), plain = query(a, b, &p[i], NULL);
        check_distance_tokens(tok, a, b, &want);
        assert_true(want.distance == plain.distance && want.colliding == plain.colliding &&
                    want.contained == plain.contained);
    }
    jt_clear_tracker_destroy(t);
    /* closed-form answers: the first pose is 1.5 from A's +x face, the second 0.75 from +y */
    jt_clear_result r0 = query(a, b, &p[0], NULL), r1 = query(a, b, &p[1], NULL);
    assert_true(r0.distance == 1.5 && r0.point_a.x == 1 && r0.point_b.x == 2.5);
    assert_true(r1.distance == 0.75 && r1.point_a.y == 1 && r1.point_b.y == 1.75);
    /* B's file starts with two degenerate facets: its facet numbers are its triangles' + 2 */
    assert_int_equal(jt_mesh_triangle_facet(b, r0.tri_b), r0.tri_b + 2);
    assert_int_equal(jt_mesh_triangle_facet(b, 0), 2);
    /* crossing, contained, far */
    jt_clear_result r2 = query(a, b, &p[2], NULL), r3 = query(a, b, &p[3], NULL);
    assert_true(r2.colliding && !r2.contained && r2.distance == 0);
    assert_true(r3.colliding && r3.contained && r3.tri_a == -1 && r3.tri_b == -1);
    assert_close(query(a, b, &p[6], NULL).distance, 1e5 - 1.5, 1e-7);
    jt_mesh_destroy(a);
    jt_mesh_destroy(b);
    jt_test_output_free(&r);
}

static void test_margin_lines(void **state)
{
    (void)state;
    const double margin = 0.8;
    jt_test_output r = jt_test_cli("distance", a_path, b_path, poses_path, "--margin", "0.8", NULL);
    if (r.code != 0) {
        fail_msg("exit %d: %s", r.code, r.err);
    }
    char *lines[32], *tok[32];
    assert_int_equal(split_lines(r.out, lines, 32), N_POSES);
    jt_mesh *a = load(a_path), *b = load(b_path);
    jt_pose p[N_POSES];
    expected_poses(p);
    int n_within = 0, n_beyond = 0;
    jt_clear_tracker *t = tracker(a, b);
    for (int i = 0; i < N_POSES; i++) {
        jt_clear_opts o = jt_clear_opts_default();
        o.mode = JT_QUERY_WITHIN;
        o.margin = margin;
        jt_clear_result w = tquery(t, &p[i], &o);
        assert_int_equal(w.within, query(a, b, &p[i], &o).within);
        if (!w.within) {
            assert_string_equal(lines[i], "0 0 inf nan nan nan nan nan nan -1 -1");
            n_beyond++;
            continue;
        }
        n_within++;
        assert_int_equal(split_tokens(lines[i], tok, 32), 11);
        check_int(tok[0], 1);
        /* the rest: the exact query seeded with the witness pair, as the CLI runs it (where
         * many pairs touch, the seed decides which one is reported, never the distance) */
        jt_clear_opts ds = jt_clear_opts_default();
        if (w.tri_a >= 0) {
            ds.seed_tri_a = w.tri_a;
            ds.seed_tri_b = w.tri_b;
        }
        jt_clear_result d = tquery(t, &p[i], &ds);
        check_distance_tokens(tok + 1, a, b, &d);
        assert_true(d.distance < margin);
        assert_true(d.distance == query(a, b, &p[i], NULL).distance);
    }
    /* 1.5 and 1e5 are beyond, 0.75 and the touching ones within */
    assert_true(n_within >= 4 && n_beyond >= 2);
    jt_clear_tracker_destroy(t);
    assert_string_equal(lines[0], "0 0 inf nan nan nan nan nan nan -1 -1");
    jt_mesh_destroy(a);
    jt_mesh_destroy(b);
    jt_test_output_free(&r);

    /* with a unit */
    jt_test_output r2 = jt_test_cli("distance", a_path, b_path, poses_path, "--margin=800mm", NULL);
    assert_int_equal(r2.code, 0);
    jt_test_output r3 =
        jt_test_cli("distance", a_path, b_path, poses_path, "--margin", "0.8", NULL);
    assert_string_equal(r2.out, r3.out);
    jt_test_output_free(&r2);
    jt_test_output_free(&r3);
}

static void test_collide_only_lines(void **state)
{
    (void)state;
    jt_test_output r = jt_test_cli("distance", a_path, b_path, poses_path, "--collide-only", NULL);
    if (r.code != 0) {
        fail_msg("exit %d: %s", r.code, r.err);
    }
    char *lines[32], *tok[32];
    assert_int_equal(split_lines(r.out, lines, 32), N_POSES);
    jt_mesh *a = load(a_path), *b = load(b_path);
    /* crossing and contained collide; the others do not */
    assert_string_equal(lines[0], "0 -1 -1");
    assert_true(lines[2][0] == '1');
    assert_string_equal(lines[3], "1 -1 -1");
    jt_pose p[N_POSES];
    expected_poses(p);
    jt_clear_tracker *t = tracker(a, b);
    for (int i = 0; i < N_POSES; i++) {
        assert_int_equal(split_tokens(lines[i], tok, 32), 3);
        jt_clear_opts o = jt_clear_opts_default();
        o.mode = JT_QUERY_COLLIDE;
        jt_clear_result c = tquery(t, &p[i], &o);
        assert_int_equal(c.colliding, query(a, b, &p[i], &o).colliding);
        check_int(tok[0], c.colliding ? 1 : 0);
        check_int(tok[1], facet(a, c.tri_a));
        check_int(tok[2], facet(b, c.tri_b));
    }
    jt_clear_tracker_destroy(t);
    jt_mesh_destroy(a);
    jt_mesh_destroy(b);
    jt_test_output_free(&r);
}

/* --scale: the same files read in mm are 1000 times smaller; poses are metres. */
static void test_scale(void **state)
{
    (void)state;
    char path[512];
    jt_test_tmpdir_path(path, sizeof path, "scale_poses.txt");
    jt_test_write_file(path, "0.003 0 0 1 0 0 0\n");
    jt_test_output r = jt_test_cli("distance", a_path, b_path, path, "--scale", "mm", NULL);
    assert_int_equal(r.code, 0);
    char *lines[4], *tok[16];
    assert_int_equal(split_lines(r.out, lines, 4), 1);
    assert_int_equal(split_tokens(lines[0], tok, 16), 10);
    assert_close(strtod(tok[1], NULL), 0.0015, 1e-12);
    jt_test_output_free(&r);
}

/* A bad POSES file: exit 4, the file and line in the message, nothing on stdout. */
static void check_bad_poses(const char *name, const char *text, const char *where, const char *what)
{
    char path[512];
    jt_test_tmpdir_path(path, sizeof path, name);
    jt_test_write_file(path, text);
    const char *modes[3][2] = {{NULL, NULL}, {"--margin", "0.5"}, {"--collide-only", NULL}};
    for (int m = 0; m < 3; m++) {
        jt_test_output r =
            jt_test_cli("distance", a_path, b_path, path, modes[m][0], modes[m][1], NULL);
        if (r.code != 4 || r.out[0] != '\0' || strstr(r.err, where) == NULL ||
            strstr(r.err, what) == NULL) {
            fail_msg("%s: exit %d, stdout '%s', stderr '%s' (expected 4, '%s', '%s')", name, r.code,
                     r.out, r.err, where, what);
        }
        jt_test_output_free(&r);
    }
}

static void test_bad_poses(void **state)
{
    (void)state;
    /* good lines first: the error must still leave stdout empty */
    check_bad_poses("count.txt", "3 0 0 1 0 0 0\n# c\n\n3 0 0 1 0 0\n", "count.txt:4",
                    "expected 7 numbers");
    check_bad_poses("count8.txt", "3 0 0 1 0 0 0 0\n", "count8.txt:1", "found 8");
    check_bad_poses("count13.txt", "3 0 0 1 0 0 0 1 0 0 0 1 5\n", "count13.txt:1", "expected 7");
    check_bad_poses("quat.txt", "3 0 0 1 0 0 0\n3 0 0 1 0 0 0.01\n", "quat.txt:2",
                    "unit quaternion");
    check_bad_poses("quat0.txt", "3 0 0 0 0 0 0\n", "quat0.txt:1", "unit quaternion");
    check_bad_poses("matrix.txt", "3 0 0 1 0 0 0\n3 0 0 1 0 0 0 1 0 0 0 1.01\n", "matrix.txt:2",
                    "not a rotation");
    check_bad_poses("mirror.txt", "3 0 0 -1 0 0 0 1 0 0 0 1\n", "mirror.txt:1", "not a rotation");
    check_bad_poses("word.txt", "3 0 0 1 0 0 0\n3 0 zero 1 0 0 0\n", "word.txt:2:5",
                    "found 'zero'");
    check_bad_poses("nan.txt", "3 nan 0 1 0 0 0\n", "nan.txt:1", "finite number");
    check_bad_poses("comma.txt", "3,0,0,1,0,0,0\n", "comma.txt:1", "number");
    check_bad_poses("empty.txt", "# nothing\n\n", "empty.txt", "no poses");
}

static void test_bad_files_and_usage(void **state)
{
    (void)state;
    char missing[512];
    jt_test_tmpdir_path(missing, sizeof missing, "missing.txt");
    /* a missing poses file, a missing mesh: 3 */
    const char *m1[] = {cli, "distance", a_path, b_path, missing, NULL};
    const char *m2[] = {cli, "distance", a_path, missing, poses_path, NULL};
    const char *const *io[] = {m1, m2};
    for (int i = 0; i < 2; i++) {
        jt_test_output r = jt_test_run_output(io[i]);
        assert_int_equal(r.code, 3);
        assert_string_equal(r.out, "");
        assert_non_null(strstr(r.err, "missing.txt"));
        jt_test_output_free(&r);
    }
    /* bad command lines: 2 */
    const char *u1[] = {cli, "distance", NULL};
    const char *u2[] = {cli, "distance", a_path, b_path, NULL};
    const char *u3[] = {cli, "distance", a_path, b_path, poses_path, "--margin", NULL};
    const char *u4[] = {cli, "distance", a_path, b_path, poses_path, "--margin", "0", NULL};
    const char *u5[] = {cli,        "distance", a_path,           b_path, poses_path,
                        "--margin", "0.1",      "--collide-only", NULL};
    const char *u6[] = {cli, "distance", a_path, b_path, poses_path, "--bogus", NULL};
    const char *u7[] = {cli, "distance", a_path, b_path, poses_path, poses_path, NULL};
    const char *u8[] = {cli, "distance", a_path, b_path, poses_path, "--scale", "parsec2", NULL};
    const char *u9[] = {cli, "distance", a_path, b_path, poses_path, "--margin", "5kg", NULL};
    const char *const *usage[] = {u1, u2, u3, u4, u5, u6, u7, u8, u9};
    for (size_t i = 0; i < sizeof usage / sizeof usage[0]; i++) {
        jt_test_output r = jt_test_run_output(usage[i]);
        if (r.code != 2 || r.out[0] != '\0') {
            fail_msg("usage case %zu: exit %d, stdout '%s', stderr '%s'", i, r.code, r.out, r.err);
        }
        jt_test_output_free(&r);
    }
    /* help */
    jt_test_output r = jt_test_cli("distance", "--help", NULL);
    assert_int_equal(r.code, 0);
    assert_non_null(strstr(r.out, "POSES"));
    assert_non_null(strstr(r.out, "--collide-only"));
    jt_test_output_free(&r);
    r = jt_test_cli("--help", NULL);
    assert_int_equal(r.code, 0);
    assert_non_null(strstr(r.out, "distance"));
    jt_test_output_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_distance_lines),     cmocka_unit_test(test_margin_lines),
        cmocka_unit_test(test_collide_only_lines), cmocka_unit_test(test_scale),
        cmocka_unit_test(test_bad_poses),          cmocka_unit_test(test_bad_files_and_usage),
    };
    return cmocka_run_group_tests(tests, setup, jt_test_tmpdir_teardown);
}
