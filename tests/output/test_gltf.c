/* Oracles: the Khronos glTF validator (npm gltf-validator 2.0.0-dev.3.10, tools/gltf-validator)
 * for the file's conformance; an independent reader, tests/output/check_glb.py (the glTF spec,
 * struct, json and numpy only), comparing the animation with `jettison export`'s CSV of the same
 * state sample by sample; the library's own store pose (jt_run_data_store_pose) for the mesh
 * origin and attitude at the sample times; the exact meshes' bounding boxes for decimation; the
 * summary's minimum distance and the clearance's distance tolerance for the closest-point
 * segment; and the axis conversion against its matrix, which must be a proper rotation.
 *
 * A small run of the example tank drop (1.5 s flights): series "full" at 0, 100 and 300 kt
 * (300 kt has no trim: failed) with 0 and 20 deg of sideslip, and series "up" whose ejector
 * pushes the store up into the stub wing: a collision. The rotors' materials are checked on a
 * run of the built-in example (`jettison example`, one state), whose helicopter has a main and a
 * tail rotor, renamed so that each rule is met on its own: the main rotor is "blades"
 * (clearance.main_rotor names it), the tail rotor "Tail ROTOR". Without the validator the
 * program skips (77), unless JT_REQUIRE_GLTF_VALIDATOR=1 (CI), where it fails. */
#define _POSIX_C_SOURCE 200809L
#include "jt_common.h"
#include "jt_test.h"

#include "core/util.h"
#include "jettison/envelope.h"
#include "jettison/gltf.h"
#include "jettison/run_data.h"
#include "output/gltf_impl.h"

#include <dirent.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const char ENVELOPE[] =
    "envelope:\n"
    "  series:\n"
    "    - name: full\n"
    "      V: [0 kt, 100 kt, 300 kt]      # 300 kt: no trim\n"
    "      S: [0 deg, 20 deg]\n"
    "    - name: up\n"
    "      V: [60 kt]\n"
    "      override:\n"
    "        store:\n"
    "          release:\n"
    "            ejectors:\n"
    "              - {point: [0 m, 0 m, -0.25 m], axis: [0, 0, -1], force: 5 kN, "
    "stroke: 0.3 m}\n";
enum { FULL_STATES = 6, FAILED_STATE = 4 }; /* state = iV * 2 + iS */

static const char *cli = JT_CLI_PATH;
static const char *validator_script = JT_TESTS_DIR "/../tools/gltf-validator/validate.mjs";
static const char *check_script = JT_TESTS_DIR "/output/check_glb.py";
static const char *three_script = JT_TESTS_DIR "/../tools/gltf-validator/three-load.mjs";
static char node_path[512];
static char case_path[512], run_dir[512];
static jt_run_data *data;

/* ---- helpers --------------------------------------------------------------------------------- */

static bool find_node(void)
{
    const char *path = getenv("PATH");
    char dir[4096];
    for (const char *p = path != NULL ? path : "/usr/bin"; *p != '\0';) {
        size_t n = strcspn(p, ":");
        snprintf(dir, sizeof dir, "%.*s/node", (int)n, p);
        if (access(dir, X_OK) == 0) {
            snprintf(node_path, sizeof node_path, "%s", dir);
            return true;
        }
        p += n + (p[n] == ':');
    }
    return false;
}

static bool have_validator(void)
{
    char pkg[600];
    snprintf(pkg, sizeof pkg, "%s/../tools/gltf-validator/node_modules/gltf-validator/index.js",
             JT_TESTS_DIR);
    return find_node() && access(pkg, R_OK) == 0;
}

static void path_in(char *out, size_t size, const char *name)
{
    jt_test_tmpdir_path(out, size, name);
}

static bool exists(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0;
}

/* Runs the Khronos validator on path: asserts 0 errors and 0 warnings. */
static void validate(const char *path)
{
    jt_test_output r =
        jt_test_run_output((const char *const[]){node_path, validator_script, path, NULL});
    if (r.code != 0 || strncmp(r.out, "errors 0 warnings 0 ", 20) != 0) {
        fail_msg("validator on %s: exit %d\n%s%s", path, r.code, r.out, r.err);
    }
    jt_test_output_free(&r);
}

static void export_csv(const char *series, int state, const char *csv)
{
    char n[16];
    snprintf(n, sizeof n, "%d", state);
    jt_test_run_ok((const char *const[]){cli, "export", run_dir, "--format", "csv", "--series",
                                         series, "--state", n, "-o", csv, NULL});
}

/* check_glb.py with extra arguments (NULL-terminated); asserts it says ok; returns its stdout.
 * csv may be NULL (a helicopter file). */
static char *check_glb(const char *glb, const char *csv, const char *const *extra)
{
    const char *argv[40] = {JT_PYTHON, check_script, glb, csv};
    int n = csv != NULL ? 4 : 3;
    for (int k = 0; extra[k] != NULL && n < 38; k++) {
        argv[n++] = extra[k];
    }
    argv[n] = NULL;
    jt_test_output r = jt_test_run_output(argv);
    if (r.code != 0 || strncmp(r.out, "ok ", 3) != 0) {
        fail_msg("check_glb.py %s: exit %d\n%s%s", glb, r.code, r.out, r.err);
    }
    char *out = r.out;
    r.out = NULL;
    jt_test_output_free(&r);
    return out;
}

static int find_series(const char *name)
{
    int s = -1;
    jt_error err = {0};
    assert_int_equal(jt_run_data_find_series(data, name, &s, &err), JT_OK);
    return s;
}

static jt_state_record record(int series, int state)
{
    jt_state_record r;
    jt_error err = {0};
    assert_int_equal(jt_run_data_state(data, series, state, &r, &err), JT_OK);
    return r;
}

/* The closest points the view marks: at the closest pass, else at the minimum after
 * separation. */
static double marked_distance(const jt_state_record *r)
{
    return isfinite(r->d_pass) && r->d_pass > 0 ? r->d_pass : r->min_distance;
}

static double marked_time(const jt_state_record *r)
{
    return isfinite(r->d_pass) && r->d_pass > 0 ? r->t_pass : r->t_min;
}

static double distance_tol(int series)
{
    const jt_envelope *e = jt_run_data_envelope(data);
    jt_mass_props m = jt_drop_store_mass(jt_envelope_drop_case(e, series));
    return jt_clear_case_opts(jt_envelope_clear_case(e, series), &m, 0.0, INFINITY).distance_tol;
}

static void fmt(char *buf, size_t size, double v)
{
    snprintf(buf, size, "%.17g", v);
}

/* No "<name>.tmp.*" left beside files in dir. */
static void assert_no_temp(const char *dir)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    for (struct dirent *e = readdir(d); e != NULL; e = readdir(d)) {
        if (strstr(e->d_name, ".tmp.") != NULL) {
            fail_msg("a temporary file was left: %s/%s", dir, e->d_name);
        }
    }
    closedir(d);
}

/* ---- fixtures -------------------------------------------------------------------------------- */

static int group_setup(void **state)
{
    jt_test_tmpdir_setup(state);
    jt_test_make_example_run(ENVELOPE, "1.5 s", "run", case_path, sizeof case_path, run_dir,
                             sizeof run_dir);
    jt_run_data_opts o = {.load_meshes = true};
    jt_error err = {0};
    if (jt_run_data_open(run_dir, &o, &data, &err) != JT_OK) {
        char buf[2048];
        fprintf(stderr, "%s\n", jt_error_format(&err, buf, sizeof buf));
        return -1;
    }
    return 0;
}

static int group_teardown(void **state)
{
    jt_run_data_close(data);
    return jt_test_tmpdir_teardown(state);
}

/* ---- axes ------------------------------------------------------------------------------------ */

static void test_axes_proper_rotation(void **state)
{
    (void)state;
    jt_mat3 m = jt_gltf_axes();
    assert_true(jt_mat3_is_rotation(m, 1e-15));
    assert_close(jt_mat3_det(m), 1.0, 0.0);
    /* forward -> +Z, right -> -X, down -> -Y (glTF: +Y up, +Z forward, -X right) */
    jt_vec3 f = jt_gltf_from_heli((jt_vec3){1, 0, 0}), r = jt_gltf_from_heli((jt_vec3){0, 1, 0}),
            d = jt_gltf_from_heli((jt_vec3){0, 0, 1});
    assert_true(f.x == 0 && f.y == 0 && f.z == 1);
    assert_true(r.x == -1 && r.y == 0 && r.z == 0);
    assert_true(d.x == 0 && d.y == -1 && d.z == 0);
    uint64_t seed = 12345;
    for (int k = 0; k < 200; k++) {
        jt_vec3 v = {jt_test_uniform(&seed) - 0.5, jt_test_uniform(&seed) - 0.5,
                     jt_test_uniform(&seed) - 0.5};
        jt_vec3 mv = jt_mat3_apply(m, v), fv = jt_gltf_from_heli(v);
        assert_true(mv.x == fv.x && mv.y == fv.y && mv.z == fv.z);
        jt_quat q = jt_quat_normalize(
            (jt_quat){jt_test_uniform(&seed) - 0.5, jt_test_uniform(&seed) - 0.5,
                      jt_test_uniform(&seed) - 0.5, jt_test_uniform(&seed) - 0.5});
        /* M R M^T (M v) = M (R v): the converted quaternion rotates converted vectors */
        jt_vec3 a = jt_quat_rotate(jt_gltf_quat_from_heli(q), mv);
        jt_vec3 b = jt_mat3_apply(m, jt_quat_rotate(q, v));
        assert_close(jt_vec3_dist(a, b), 0.0, 1e-15);
    }
}

/* ---- the GLB writer from plain arrays -------------------------------------------------------- */

/* element i of a long ramp, made on the fly: the writer must stream it in several blocks */
static void ramp(const void *ctx, size_t i, uint32_t out[4])
{
    (void)ctx;
    float f = (float)i * 0.5f;
    memcpy(&out[0], &f, 4);
}

static uint32_t le32_at(const unsigned char *b)
{
    return (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24;
}

static void test_glb_writer_plain(void **state)
{
    (void)state;
    static const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    static const uint32_t tri[3] = {0, 1, 2};
    static const float rot[8] = {0, 0, 0, 1, 0, 0.70710677f, 0, 0.70710677f};
    enum { N_RAMP = 40000 }; /* 160 kB: more than two of the writer's 64 KiB blocks */
    jt_gltf_array a_xyz = {.f = xyz, .comps = 3}, a_tri = {.u = tri, .comps = 1},
                  a_rot = {.f = rot, .comps = 4};
    jt_gltf_accessor acc[4] = {
        {3, JT_GLTF_FLOAT, JT_GLTF_ARRAY_BUFFER, 3, jt_gltf_get_array, &a_xyz, true, {0}, {0}},
        {1,
         JT_GLTF_UNSIGNED_INT,
         JT_GLTF_ELEMENT_ARRAY_BUFFER,
         3,
         jt_gltf_get_array,
         &a_tri,
         false,
         {0},
         {0}},
        {1, JT_GLTF_FLOAT, 0, N_RAMP, ramp, NULL, true, {0}, {0}},
        {4, JT_GLTF_FLOAT, 0, 2, jt_gltf_get_array, &a_rot, false, {0}, {0}},
    };
    /* the ramp and the rotation are data only (named in extras): the validator reports them
     * as unused (an info), and the ramp is long enough to be streamed in several blocks */
    jt_gltf_json j = {0};
    jt_gltf_json_printf(&j, "\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":"
                            "[0]}],\"nodes\":[{\"name\":");
    jt_gltf_json_string(&j, "tri \"q\" \\ \x01 \xc3\xa9 \xff");
    jt_gltf_json_printf(&j, ",\"mesh\":0}],\"meshes\":[{\"primitives\":[{\"attributes\":"
                            "{\"POSITION\":0},\"indices\":1}]}],\"extras\":{\"ramp\":2,"
                            "\"rot\":3}");
    char path[512];
    path_in(path, sizeof path, "plain.glb");
    size_t bytes = 0;
    jt_error err = {0};
    assert_int_equal(jt_gltf_write_glb(path, &j, acc, 4, &bytes, &err), JT_OK);
    jt_gltf_json_free(&j);
    size_t len = 0;
    unsigned char *b = jt_test_read_bytes(path, &len);
    assert_int_equal(len, bytes);
    assert_memory_equal(b, "glTF", 4);
    assert_int_equal(le32_at(b + 4), 2);
    assert_int_equal(le32_at(b + 8), len);
    uint32_t jlen = le32_at(b + 12);
    assert_int_equal(jlen % 4, 0);
    assert_int_equal(le32_at(b + 16), 0x4E4F534A);
    assert_true(b[20 + jlen - 1] == ' ' || b[20 + jlen - 1] == '}');
    const unsigned char *bin = b + 20 + jlen;
    uint32_t blen = le32_at(bin);
    assert_int_equal(le32_at(bin + 4), 0x004E4942);
    assert_int_equal(blen, 36 + 12 + 4 * N_RAMP + 32);
    /* the escaped name, with the invalid byte replaced */
    assert_non_null(strstr((const char *)b + 20, "\"tri \\\"q\\\" \\\\ \\u0001 \xc3\xa9 ?\""));
    /* min/max of the ramp, and its last element in place after the streamed blocks */
    assert_non_null(strstr((const char *)b + 20, "\"min\":[0],\"max\":[19999.5]"));
    float last;
    uint32_t w = le32_at(bin + 8 + 36 + 12 + 4 * (N_RAMP - 1));
    memcpy(&last, &w, 4);
    assert_true(last == 19999.5f);
    free(b);
    if (node_path[0] != '\0') {
        validate(path);
    }
}

static void test_glb_writer_refuses_nan(void **state)
{
    (void)state;
    static const float bad[3] = {0, NAN, 0};
    jt_gltf_array a = {.f = bad, .comps = 3};
    jt_gltf_accessor acc = {3, JT_GLTF_FLOAT, 0, 1, jt_gltf_get_array, &a, true, {0}, {0}};
    jt_gltf_json j = {0};
    jt_gltf_json_printf(&j, "\"asset\":{\"version\":\"2.0\"}");
    char path[512];
    path_in(path, sizeof path, "nan.glb");
    jt_error err = {0};
    assert_int_equal(jt_gltf_write_glb(path, &j, &acc, 1, NULL, &err), JT_ERR_NUMERIC);
    assert_false(exists(path));
    jt_gltf_json_free(&j);
    assert_no_temp(jt_test_tmpdir());
}

/* ---- decimation ------------------------------------------------------------------------------ */

/* the part's box in glTF axes from the exact mesh */
static void part_box(const jt_mesh *m, int p, jt_vec3 *lo, jt_vec3 *hi)
{
    const jt_mesh_part *part = jt_mesh_get_part(m, p);
    jt_vec3 a = jt_gltf_from_heli(part->bbox_min), b = jt_gltf_from_heli(part->bbox_max);
    *lo = (jt_vec3){fmin(a.x, b.x), fmin(a.y, b.y), fmin(a.z, b.z)};
    *hi = (jt_vec3){fmax(a.x, b.x), fmax(a.y, b.y), fmax(a.z, b.z)};
}

static void assert_box_within_cell(const jt_mesh *m, const jt_gltf_part *d, int p)
{
    jt_vec3 lo, hi, dlo = {INFINITY, INFINITY, INFINITY}, dhi = {-INFINITY, -INFINITY, -INFINITY};
    part_box(m, p, &lo, &hi);
    for (int v = 0; v < d->n_vertices; v++) {
        const float *x = d->xyz + 3 * v;
        dlo = (jt_vec3){fmin(dlo.x, x[0]), fmin(dlo.y, x[1]), fmin(dlo.z, x[2])};
        dhi = (jt_vec3){fmax(dhi.x, x[0]), fmax(dhi.y, x[1]), fmax(dhi.z, x[2])};
    }
    double slack = 1e-6 * (1.0 + jt_vec3_norm(hi)); /* float rounding of the vertices */
    double lo_d[3] = {dlo.x - lo.x, dlo.y - lo.y, dlo.z - lo.z};
    double hi_d[3] = {hi.x - dhi.x, hi.y - dhi.y, hi.z - dhi.z};
    for (int k = 0; k < 3; k++) {
        /* never outside the exact box, never more than one cell inside it */
        assert_true(lo_d[k] >= -slack && lo_d[k] <= d->cell + slack);
        assert_true(hi_d[k] >= -slack && hi_d[k] <= d->cell + slack);
    }
}

static void test_decimate_budget_parts_box(void **state)
{
    (void)state;
    const jt_mesh *m = jt_run_data_helicopter(data, 0);
    int np = jt_mesh_part_count(m);
    int budgets[] = {5000, 800, 4 * np};
    for (size_t b = 0; b < sizeof budgets / sizeof budgets[0]; b++) {
        jt_gltf_shape s;
        jt_error err = {0};
        assert_int_equal(jt_gltf_decimate(m, budgets[b], "b", &s, &err), JT_OK);
        assert_int_equal(s.n_parts, np);
        assert_true(s.triangles <= budgets[b]);
        assert_int_equal(s.source_triangles, jt_mesh_triangle_count(m));
        for (int p = 0; p < np; p++) {
            const jt_gltf_part *d = &s.parts[p];
            assert_string_equal(d->name, jt_mesh_get_part(m, p)->name);
            assert_true(d->n_triangles >= 1);
            for (int t = 0; t < 3 * d->n_triangles; t++) {
                assert_true(d->tri[t] < (uint32_t)d->n_vertices);
            }
            /* at 4 triangles a part the few cells left need not reach the box's sides */
            if (budgets[b] > 4 * np) {
                assert_box_within_cell(m, d, p);
            }
        }
        if (b == 0) {
            assert_true(s.triangles > budgets[b] / 2); /* the bisection uses the budget */
        }
        /* deterministic: the same arrays again */
        jt_gltf_shape s2;
        assert_int_equal(jt_gltf_decimate(m, budgets[b], "b", &s2, &err), JT_OK);
        for (int p = 0; p < np; p++) {
            assert_int_equal(s.parts[p].n_vertices, s2.parts[p].n_vertices);
            assert_int_equal(s.parts[p].n_triangles, s2.parts[p].n_triangles);
            assert_memory_equal(s.parts[p].xyz, s2.parts[p].xyz,
                                3 * sizeof(float) * (size_t)s.parts[p].n_vertices);
            assert_memory_equal(s.parts[p].tri, s2.parts[p].tri,
                                3 * sizeof(uint32_t) * (size_t)s.parts[p].n_triangles);
        }
        jt_gltf_shape_free(&s);
        jt_gltf_shape_free(&s2);
    }
}

static void test_decimate_exact_and_bad_budget(void **state)
{
    (void)state;
    const jt_mesh *m = jt_run_data_store(data, 0);
    jt_gltf_shape s;
    jt_error err = {0};
    assert_int_equal(jt_gltf_decimate(m, 0, "b", &s, &err), JT_OK); /* 0: exact */
    assert_int_equal(s.triangles, jt_mesh_triangle_count(m));
    /* exact: the mesh's own vertices, converted */
    const jt_gltf_part *d = &s.parts[0];
    assert_true(d->cell == 0.0);
    for (int t = 0; t < jt_mesh_triangle_count(m) && jt_mesh_triangle_part(m, t) == 0; t++) {
        for (int c = 0; c < 3; c++) {
            jt_vec3 want = jt_gltf_from_heli(jt_mesh_vertex(m, jt_mesh_triangles(m)[3 * t + c]));
            const float *got = d->xyz + 3 * d->tri[3 * t + c];
            assert_true(got[0] == (float)want.x && got[1] == (float)want.y &&
                        got[2] == (float)want.z);
        }
    }
    jt_gltf_shape_free(&s);
    /* a budget the mesh already meets keeps it exact */
    assert_int_equal(jt_gltf_decimate(m, jt_mesh_triangle_count(m), "b", &s, &err), JT_OK);
    assert_int_equal(s.triangles, jt_mesh_triangle_count(m));
    jt_gltf_shape_free(&s);
    const jt_mesh *h = jt_run_data_helicopter(data, 0);
    assert_int_equal(jt_gltf_decimate(h, 4 * jt_mesh_part_count(h) - 1, "budget", &s, &err),
                     JT_ERR_USAGE);
    assert_string_equal(err.field, "budget");
    assert_null(s.parts);
}

/* ---- one state: the file against the stored trajectory --------------------------------------- */

/* The dumped store track (t, translation, rotation x y z w in glTF axes) against the library's
 * own pose of the store mesh at each sample time. */
static void assert_track_is_store_pose(const char *dump, int series, int state)
{
    jt_run_traj tr;
    jt_error err = {0};
    assert_int_equal(jt_run_data_trajectory(data, series, state, &tr, &err), JT_OK);
    FILE *fp = fopen(dump, "r");
    assert_non_null(fp);
    double v[8];
    int k = 0;
    while (fscanf(fp, "%lf %lf %lf %lf %lf %lf %lf %lf", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5],
                  &v[6], &v[7]) == 8) {
        assert_true(k < tr.n);
        assert_close(v[0], tr.t[k], 1e-6 * (1 + tr.t[k]));
        jt_pose p = jt_run_data_store_pose(data, series, &tr, tr.t[k]);
        jt_vec3 want = jt_gltf_from_heli(p.pos);
        assert_close(v[1], want.x, 1e-5);
        assert_close(v[2], want.y, 1e-5);
        assert_close(v[3], want.z, 1e-5);
        /* back to helicopter axes: x = Z, y = -X, z = -Y */
        jt_quat q = {v[7], v[6], -v[4], -v[5]};
        jt_mat3 r = jt_quat_to_mat3(jt_quat_normalize(q));
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                assert_close(r.m[i][j], p.rot.m[i][j], 2e-6);
            }
        }
        k++;
    }
    fclose(fp);
    assert_int_equal(k, tr.n);
    jt_run_traj_free(&tr);
}

static void test_view_matches_trajectory(void **state)
{
    (void)state;
    int s = find_series("full");
    const int st = 3; /* 100 kt, 20 deg sideslip */
    jt_state_record r = record(s, st);
    assert_true(r.verdict == JT_VERDICT_CLEAR || r.verdict == JT_VERDICT_MARGIN);
    char glb[512], csv[512], dump[512], d[32], tol[32], tmin[32], cg[128];
    path_in(glb, sizeof glb, "full-3.glb");
    path_in(csv, sizeof csv, "full-3.csv");
    path_in(dump, sizeof dump, "full-3.track");
    jt_test_output o =
        jt_test_cli("view", run_dir, "--series", "full", "--state", "3", "-o", glb, NULL);
    if (o.code != 0) {
        fail_msg("view: exit %d: %s", o.code, o.err);
    }
    assert_contains(o.out, "closest points");
    jt_test_output_free(&o);
    validate(glb);
    export_csv("full", st, csv);
    jt_vec3 c = jt_run_data_store_cg(data, s);
    snprintf(cg, sizeof cg, "%.17g,%.17g,%.17g", c.x, c.y, c.z);
    fmt(d, sizeof d, marked_distance(&r));
    fmt(tol, sizeof tol, distance_tol(s));
    fmt(tmin, sizeof tmin, marked_time(&r));
    char *out = check_glb(glb, csv,
                          (const char *const[]){"--cg", cg, "--min-distance", d, "--distance-tol",
                                                tol, "--t-min", tmin, "--max-heli", "60000",
                                                "--max-store", "8000", "--dump", dump, NULL});
    free(out);
    assert_track_is_store_pose(dump, s, st);
}

/* glTF axes of a helicopter-axes point: (X, Y, Z) = (-y, -z, x) (docs/gltf.md). */
static jt_vec3 to_gltf(jt_vec3 p) { return (jt_vec3){-p.y, -p.z, p.x}; }

/* Opens in three.js as a web viewer loads it (GLTFLoader, AnimationMixer): every mesh, the
 * triangles written, one animation over the stored duration, and at stored sample times the
 * store node's world placement is the stored pose (points of its local frame, glTF axes). */
static void test_view_opens_in_three(void **state)
{
    (void)state;
    int s = find_series("full");
    const int st = 3;
    char glb[512];
    path_in(glb, sizeof glb, "three-3.glb");
    jt_gltf_info info;
    jt_error err = {0};
    assert_int_equal(jt_view_gltf(data, s, st, glb, NULL, &info, &err), JT_OK);
    jt_run_traj tr;
    assert_int_equal(jt_run_data_trajectory(data, s, st, &tr, &err), JT_OK);
    const int k[3] = {0, tr.n / 2, tr.n - 1};
    char times[3][32];
    for (int i = 0; i < 3; i++) {
        snprintf(times[i], sizeof times[i], "%.9g", tr.t[k[i]]);
    }
    jt_test_output r = jt_test_run_output((const char *const[]){
        node_path, three_script, glb, times[0], times[1], times[2], NULL});
    if (r.code != 0) {
        fail_msg("three-load.mjs: exit %d\n%s%s", r.code, r.out, r.err);
    }
    int meshes = 0, triangles = 0, clips = 0;
    double duration = 0;
    assert_int_equal(sscanf(r.out, "meshes %d triangles %d animations %d duration %lf", &meshes,
                            &triangles, &clips, &duration), 4);
    assert_true(meshes >= 2);
    assert_true(triangles >= info.triangles_heli + info.triangles_store);
    assert_int_equal(clips, 1);
    assert_close(duration, tr.t[tr.n - 1], 1e-6);
    const char *line = strchr(r.out, '\n');
    for (int i = 0; i < 3; i++) {
        assert_non_null(line);
        line = strstr(line, " store ");
        assert_non_null(line);
        jt_pose p = jt_run_data_store_pose(data, s, &tr, tr.t[k[i]]);
        for (int j = 0; j < 4; j++) {
            double x, y, z;
            char key[8];
            snprintf(key, sizeof key, " %d:", j);
            const char *at = strstr(line, key);
            assert_non_null(at);
            assert_int_equal(sscanf(at + strlen(key), "%lf,%lf,%lf", &x, &y, &z), 3);
            /* the node's local glTF point e_j is C^T e_j in store axes (x = Z, y = -X,
               z = -Y), placed by the stored pose, then converted back to glTF axes */
            jt_vec3 e_store = j == 1 ? (jt_vec3){0, -1, 0}
                              : j == 2 ? (jt_vec3){0, 0, -1}
                              : j == 3 ? (jt_vec3){1, 0, 0}
                                       : (jt_vec3){0, 0, 0};
            jt_vec3 w = jt_mat3_apply(p.rot, e_store);
            jt_vec3 want = to_gltf((jt_vec3){w.x + p.pos.x, w.y + p.pos.y, w.z + p.pos.z});
            assert_close(x, want.x, 1e-5);
            assert_close(y, want.y, 1e-5);
            assert_close(z, want.z, 1e-5);
        }
        line = strchr(line, '\n');
    }
    jt_test_output_free(&r);
    jt_run_traj_free(&tr);
}

static void test_view_ground_frame(void **state)
{
    (void)state;
    int s = find_series("full");
    jt_state_record r = record(s, 1);
    char glb[512], csv[512], d[32], tol[32], tmin[32];
    path_in(glb, sizeof glb, "full-1-ground.glb");
    path_in(csv, sizeof csv, "full-1.csv");
    jt_test_run_ok((const char *const[]){cli, "view", run_dir, "--series", "full", "--state", "1",
                                         "--frame", "ground", "-o", glb, NULL});
    validate(glb);
    export_csv("full", 1, csv);
    fmt(d, sizeof d, marked_distance(&r));
    fmt(tol, sizeof tol, distance_tol(s));
    fmt(tmin, sizeof tmin, marked_time(&r));
    free(check_glb(glb, csv,
                   (const char *const[]){"--frame", "ground", "--min-distance", d, "--distance-tol",
                                         tol, "--t-min", tmin, NULL}));
    /* the ground frame is another file than the helicopter frame's, not the same data */
    char other[512];
    path_in(other, sizeof other, "full-1-heli.glb");
    jt_test_run_ok((const char *const[]){cli, "view", run_dir, "--series", "full", "--state", "1",
                                         "-o", other, NULL});
    jt_test_output o = jt_test_run_output(
        (const char *const[]){JT_PYTHON, check_script, other, csv, "--frame", "ground", NULL});
    assert_int_not_equal(o.code, 0);
    assert_contains(o.out, "helicopter: no track");
    jt_test_output_free(&o);
}

static void test_view_collision_marks_contact(void **state)
{
    (void)state;
    int s = find_series("up");
    jt_state_record r = record(s, 0);
    assert_int_equal(r.verdict, JT_VERDICT_COLLISION);
    assert_true(r.t_contact > 0.0);
    char glb[512], csv[512], tc[32];
    path_in(glb, sizeof glb, "up-0.glb");
    path_in(csv, sizeof csv, "up-0.csv");
    jt_gltf_opts o = jt_gltf_opts_default();
    jt_gltf_info info;
    jt_error err = {0};
    assert_int_equal(jt_view_gltf(data, s, 0, glb, &o, &info, &err), JT_OK);
    assert_true(info.contact);
    assert_false(info.closest); /* the minimum is 0 at the contact: the marker shows it */
    assert_close(info.contact_t, r.t_contact, 0.0);
    validate(glb);
    export_csv("up", 0, csv);
    fmt(tc, sizeof tc, r.t_contact);
    free(check_glb(glb, csv, (const char *const[]){"--t-contact", tc, NULL}));
}

static void test_view_segment_is_the_exact_minimum(void **state)
{
    (void)state;
    int s = find_series("full");
    double tol = distance_tol(s);
    for (int st = 0; st < FULL_STATES; st++) {
        jt_state_record r = record(s, st);
        char glb[512];
        path_in(glb, sizeof glb, "segment.glb");
        jt_gltf_info info;
        jt_error err = {0};
        jt_status status = jt_view_gltf(data, s, st, glb, NULL, &info, &err);
        if (st == FAILED_STATE || st == FAILED_STATE + 1) {
            assert_int_equal(status, JT_ERR_INPUT); /* 300 kt: no trim, no trajectory */
            assert_contains(err.message, "failed");
            continue;
        }
        assert_int_equal(status, JT_OK);
        assert_true(info.closest);
        /* the summary's figure may exceed the exact one by up to the tolerance */
        assert_true(info.closest_length <= marked_distance(&r) + 1e-9);
        assert_true(info.closest_length >= marked_distance(&r) - tol);
        assert_close(info.closest_t, marked_time(&r), 0.0);
        assert_true(info.triangles_heli <= 60000 && info.triangles_store <= 8000);
    }
}

static void test_view_deterministic(void **state)
{
    (void)state;
    int s = find_series("full");
    char a[512], b[512];
    path_in(a, sizeof a, "det-a.glb");
    path_in(b, sizeof b, "det-b.glb");
    jt_gltf_opts o = jt_gltf_opts_default();
    o.max_triangles_heli = 3000; /* decimated: the clustering must be deterministic too */
    o.max_triangles_store = 500;
    jt_error err = {0};
    assert_int_equal(jt_view_gltf(data, s, 2, a, &o, NULL, &err), JT_OK);
    assert_int_equal(jt_view_gltf(data, s, 2, b, &o, NULL, &err), JT_OK);
    size_t na = 0, nb = 0;
    unsigned char *ba = jt_test_read_bytes(a, &na), *bb = jt_test_read_bytes(b, &nb);
    assert_int_equal(na, nb);
    assert_memory_equal(ba, bb, na);
    free(ba);
    free(bb);
    validate(a);
}

static void test_view_budget_options(void **state)
{
    (void)state;
    char glb[512], csv[512];
    path_in(glb, sizeof glb, "budget.glb");
    path_in(csv, sizeof csv, "full-0.csv");
    jt_test_output o =
        jt_test_cli("view", run_dir, "--series", "full", "--state", "0", "--max-triangles", "2000",
                    "--max-store-triangles", "300", "-o", glb, NULL);
    assert_int_equal(o.code, 0);
    assert_contains(o.out, "clustered");
    jt_test_output_free(&o);
    validate(glb);
    export_csv("full", 0, csv);
    jt_state_record r = record(find_series("full"), 0);
    char d[32], tmin[32];
    fmt(d, sizeof d, marked_distance(&r));
    fmt(tmin, sizeof tmin, marked_time(&r));
    free(check_glb(glb, csv,
                   (const char *const[]){"--max-heli", "2000", "--max-store", "300",
                                         "--min-distance", d, "--t-min", tmin, NULL}));
    /* --exact keeps every triangle */
    o = jt_test_cli("view", run_dir, "--series", "full", "--state", "0", "--exact", "-o", glb,
                    NULL);
    assert_int_equal(o.code, 0);
    assert_contains(o.out, "(exact)");
    jt_test_output_free(&o);
    /* below 4 triangles a part: a usage error naming the option's field */
    o = jt_test_cli("view", run_dir, "--series", "full", "--state", "0", "--max-triangles", "3",
                    "-o", glb, NULL);
    assert_int_equal(o.code, 2);
    assert_contains(o.err, "max_triangles_heli");
    jt_test_output_free(&o);
}

/* ---- partial files and materials: check_glb.py --describe ------------------------------------ */

/* The line of a --describe listing that starts with kind, a tab and name (and a tab or the line's
 * end), or NULL. */
static const char *desc_line(const char *out, const char *kind, const char *name)
{
    char head[300];
    snprintf(head, sizeof head, "\n%s%s%s", kind, name[0] != '\0' ? "\t" : "", name);
    size_t n = strlen(head);
    for (const char *p = strstr(out, head); p != NULL; p = strstr(p + 1, head)) {
        if (p[n] == '\t' || p[n] == '\n' || p[n] == '\0') {
            return p + 1;
        }
    }
    return NULL;
}

/* A line of the listing, which must be there, as a string (freed by the caller). */
static char *desc_copy(const char *out, const char *kind, const char *name)
{
    const char *l = desc_line(out, kind, name);
    if (l == NULL) {
        fail_msg("no line '%s %s' in\n%s", kind, name, out);
    }
    size_t n = strcspn(l, "\n");
    char *c = malloc(n + 1);
    assert_non_null(c);
    memcpy(c, l, n);
    c[n] = '\0';
    return c;
}

/* The value of key= on a line of the listing that must be there. */
static void desc_field(const char *out, const char *kind, const char *name, const char *key,
                       char *buf, size_t size)
{
    char *l = desc_copy(out, kind, name), want[64];
    snprintf(want, sizeof want, "\t%s=", key);
    const char *at = strstr(l, want);
    if (at == NULL) {
        fail_msg("no %s= in: %s", key, l);
    }
    at += strlen(want);
    snprintf(buf, size, "%.*s", (int)strcspn(at, "\t"), at);
    free(l);
}

/* The same line in two listings (mesh, marker or channel: its data's SHA-256 included). */
static void assert_same_line(const char *a, const char *b, const char *kind, const char *name)
{
    char *la = desc_copy(a, kind, name), *lb = desc_copy(b, kind, name);
    assert_string_equal(la, lb);
    free(la);
    free(lb);
}

static void write_content(const jt_run_data *d, int series, int state, jt_gltf_content content,
                          const char *glb, jt_gltf_info *info)
{
    jt_gltf_opts o = jt_gltf_opts_default();
    o.content = content;
    jt_error err = {0};
    if (jt_view_gltf(d, series, state, glb, &o, info, &err) != JT_OK) {
        fail_msg("jt_view_gltf content %d: %s", (int)content, err.message);
    }
    validate(glb);
}

/* check_glb.py's arguments for a state of run d: its c.g., the marker it must find, and
 * --describe, then --content content unless NULL. */
typedef struct glb_args {
    char cg[128], d[32], tol[32], t[32];
    const char *argv[16];
} glb_args;

static const char *const *marker_args(const jt_run_data *d, int series, int state,
                                      const char *content, glb_args *a)
{
    jt_state_record r;
    jt_error err = {0};
    assert_int_equal(jt_run_data_state(d, series, state, &r, &err), JT_OK);
    jt_vec3 c = jt_run_data_store_cg(d, series);
    snprintf(a->cg, sizeof a->cg, "%.17g,%.17g,%.17g", c.x, c.y, c.z);
    const jt_envelope *e = jt_run_data_envelope(d);
    jt_mass_props m = jt_drop_store_mass(jt_envelope_drop_case(e, series));
    fmt(a->tol, sizeof a->tol,
        jt_clear_case_opts(jt_envelope_clear_case(e, series), &m, 0.0, INFINITY).distance_tol);
    fmt(a->d, sizeof a->d, marked_distance(&r));
    bool contact = r.verdict == JT_VERDICT_COLLISION;
    fmt(a->t, sizeof a->t, contact ? r.t_contact : marked_time(&r));
    int n = 0;
    a->argv[n++] = "--cg";
    a->argv[n++] = a->cg;
    if (contact) {
        a->argv[n++] = "--t-contact";
        a->argv[n++] = a->t;
    } else {
        a->argv[n++] = "--min-distance";
        a->argv[n++] = a->d;
        a->argv[n++] = "--distance-tol";
        a->argv[n++] = a->tol;
        a->argv[n++] = "--t-min";
        a->argv[n++] = a->t;
    }
    a->argv[n++] = "--describe";
    if (content != NULL) {
        a->argv[n++] = "--content";
        a->argv[n++] = content;
    }
    a->argv[n] = NULL;
    return a->argv;
}

/* A whole file's and a store file's listings of one state: check_glb.py checks both against
 * `jettison export` (tracks, segment or contact); returns them in *whole and *store. */
static void describe_whole_and_store(const char *series, int state, char **whole, char **store)
{
    int s = find_series(series);
    char all[512], part[512], csv[512], name[64];
    snprintf(name, sizeof name, "%s-%d-all.glb", series, state);
    path_in(all, sizeof all, name);
    snprintf(name, sizeof name, "%s-%d-store.glb", series, state);
    path_in(part, sizeof part, name);
    snprintf(name, sizeof name, "%s-%d.csv", series, state);
    path_in(csv, sizeof csv, name);
    jt_gltf_info ia, is;
    write_content(data, s, state, JT_GLTF_CONTENT_ALL, all, &ia);
    write_content(data, s, state, JT_GLTF_CONTENT_STORE, part, &is);
    assert_int_equal(is.samples, ia.samples);
    assert_int_equal(is.triangles_heli, 0);
    assert_int_equal(is.triangles_store, ia.triangles_store);
    assert_true(is.closest == ia.closest && is.contact == ia.contact);
    export_csv(series, state, csv);
    glb_args a;
    *whole = check_glb(all, csv, marker_args(data, s, state, NULL, &a));
    *store = check_glb(part, csv, marker_args(data, s, state, "store", &a));
}

/* A store file: no helicopter; the store and its animation as in the whole file, byte for
 * byte; the markers at the scene's root where the whole file has them under the helicopter, at
 * the same coordinates; the same extras. */
static void assert_store_file(const char *series, int state, const char *marker)
{
    char *all = NULL, *part = NULL, buf[64];
    describe_whole_and_store(series, state, &all, &part);
    const jt_mesh *h = jt_run_data_helicopter(data, find_series(series));
    assert_null(desc_line(part, "node", "helicopter"));
    for (int p = 0; p < jt_mesh_part_count(h); p++) {
        const char *name = jt_mesh_get_part(h, p)->name;
        assert_non_null(desc_line(all, "node", name));
        assert_null(desc_line(part, "node", name));
    }
    desc_field(part, "node", "store", "parent", buf, sizeof buf);
    assert_string_equal(buf, "-");
    assert_same_line(all, part, "node", "store"); /* its first pose */
    assert_same_line(all, part, "channel", "store\ttranslation");
    assert_same_line(all, part, "channel", "store\trotation");
    jt_run_traj tr;
    jt_error err = {0};
    assert_int_equal(jt_run_data_trajectory(data, find_series(series), state, &tr, &err), JT_OK);
    desc_field(part, "channel", "store\ttranslation", "count", buf, sizeof buf);
    assert_int_equal(atoi(buf), tr.n);
    jt_run_traj_free(&tr);
    desc_field(part, "channel", "store\trotation", "animation", buf, sizeof buf);
    assert_string_equal(buf, "release");
    char roots[128];
    snprintf(roots, sizeof roots, "\nroots\tstore\t%s\n", marker);
    assert_contains(part, roots);
    desc_field(all, "node", marker, "parent", buf, sizeof buf);
    assert_string_equal(buf, "helicopter");
    desc_field(part, "node", marker, "parent", buf, sizeof buf);
    assert_string_equal(buf, "-");
    char ta[128], tp[128];
    desc_field(all, "node", marker, "translation", ta, sizeof ta);
    desc_field(part, "node", marker, "translation", tp, sizeof tp);
    assert_string_equal(ta, tp);
    assert_same_line(all, part, "mesh", marker);
    desc_field(part, "mesh", marker, "base", ta, sizeof ta);
    desc_field(part, "mesh", marker, "emissive", tp, sizeof tp);
    assert_string_equal(ta, tp); /* emissive in its own colour */
    assert_same_line(all, part, "channel", marker);
    assert_same_line(all, part, "extras", "");
    free(all);
    free(part);
}

static void test_view_store_file(void **state)
{
    (void)state;
    assert_store_file("full", 3, "closest-points");
    assert_store_file("up", 0, "contact");
}

/* A helicopter file: the helicopter's parts as in the whole file (the same vertices and
 * materials), no store, no markers, no animation; extras naming the series and the frame. */
static void test_view_helicopter_file(void **state)
{
    (void)state;
    int s = find_series("full");
    char all[512], heli[512], csv[512], buf[64];
    path_in(all, sizeof all, "full-3-all.glb");
    path_in(heli, sizeof heli, "full-3-heli.glb");
    path_in(csv, sizeof csv, "full-3.csv");
    jt_gltf_info ia, ih;
    write_content(data, s, 3, JT_GLTF_CONTENT_ALL, all, &ia);
    write_content(data, s, 3, JT_GLTF_CONTENT_HELICOPTER, heli, &ih);
    assert_int_equal(ih.samples, 0);
    assert_int_equal(ih.triangles_store, 0);
    assert_int_equal(ih.triangles_heli, ia.triangles_heli);
    assert_false(ih.closest || ih.contact);
    export_csv("full", 3, csv);
    glb_args a;
    char *da = check_glb(all, csv, marker_args(data, s, 3, NULL, &a));
    char *dh =
        check_glb(heli, NULL, (const char *const[]){"--content", "helicopter", "--describe", NULL});
    assert_contains(dh, "\nroots\thelicopter\n");
    assert_contains(dh, "\nanimations\t0\n");
    assert_null(desc_line(dh, "channel", "store"));
    assert_null(desc_line(dh, "node", "store"));
    assert_null(desc_line(dh, "node", "closest-points"));
    const jt_mesh *h = jt_run_data_helicopter(data, s);
    for (int p = 0; p < jt_mesh_part_count(h); p++) {
        const char *name = jt_mesh_get_part(h, p)->name;
        desc_field(dh, "node", name, "parent", buf, sizeof buf);
        assert_string_equal(buf, "helicopter");
        assert_same_line(da, dh, "mesh", name);
        /* the example tank drop's helicopter has no rotor part: all opaque */
        desc_field(dh, "mesh", name, "alpha_mode", buf, sizeof buf);
        assert_string_equal(buf, "-");
        desc_field(dh, "mesh", name, "alpha", buf, sizeof buf);
        assert_true(strtod(buf, NULL) == 1.0);
    }
    char *extras = desc_copy(dh, "extras", "");
    assert_contains(extras, "\"series\":\"full\"");
    assert_contains(extras, "\"frame\":\"helicopter\"");
    assert_contains(extras, "\"state\":3");
    assert_null(strstr(extras, "verdict")); /* shared by the series' states: none of theirs */
    free(extras);
    free(da);
    free(dh);
    /* it still needs the state's trajectory (the rotor's flapping): a failed state has none */
    jt_gltf_opts o = jt_gltf_opts_default();
    o.content = JT_GLTF_CONTENT_HELICOPTER;
    jt_error err = {0};
    assert_int_equal(jt_view_gltf(data, s, FAILED_STATE, heli, &o, NULL, &err), JT_ERR_INPUT);
}

static void test_view_partial_needs_helicopter_frame(void **state)
{
    (void)state;
    char glb[512];
    path_in(glb, sizeof glb, "partial-ground.glb");
    const jt_gltf_content partial[] = {JT_GLTF_CONTENT_HELICOPTER, JT_GLTF_CONTENT_STORE};
    for (int k = 0; k < 2; k++) {
        jt_gltf_opts o = jt_gltf_opts_default();
        o.frame = JT_GLTF_FRAME_GROUND;
        o.content = partial[k];
        jt_error err = {0};
        assert_int_equal(jt_view_gltf(data, 0, 0, glb, &o, NULL, &err), JT_ERR_USAGE);
        assert_string_equal(err.field, "content");
        assert_contains(err.message, "helicopter frame");
        assert_false(exists(glb));
    }
    jt_gltf_opts o = jt_gltf_opts_default();
    o.content = (jt_gltf_content)7;
    jt_error err = {0};
    assert_int_equal(jt_view_gltf(data, 0, 0, glb, &o, NULL, &err), JT_ERR_USAGE);
    assert_false(exists(glb));
}

/* ---- rotors: the built-in example's helicopter ----------------------------------------------- */

static const char ROTOR_ENVELOPE[] = "envelope:\n"
                                     "  series:\n"
                                     "    - name: rotor\n"
                                     "      V: [60 kt]\n";

/* text with from replaced by to, which must be there; text is freed */
static char *replace_once(char *text, const char *from, const char *to)
{
    if (strstr(text, from) == NULL) {
        fail_msg("the example's case.yaml has no '%s'", from);
    }
    char *out = jt_test_replace_all(text, from, to);
    free(text);
    return out;
}

/* `jettison example`, its main rotor renamed "blades" and its tail rotor "Tail ROTOR", run for
 * one state into run. */
static void make_rotor_run(char *run, size_t size)
{
    char dir[512], case_file[600];
    path_in(dir, sizeof dir, "demo");
    jt_test_run_ok((const char *const[]){cli, "example", dir, NULL});
    snprintf(case_file, sizeof case_file, "%s/case.yaml", dir);
    char *text = jt_test_read_file(case_file);
    assert_non_null(text);
    text = replace_once(text, "main_rotor: {part: main_rotor}", "main_rotor: {part: blades}");
    text = replace_once(text, "name: main_rotor}", "name: blades}");
    text = replace_once(text, "name: tail_rotor}", "name: Tail ROTOR}");
    text = replace_once(text, "margins: {main_rotor: 0.5 m, tail_rotor: 0.5 m}",
                        "margins: {blades: 0.5 m, Tail ROTOR: 0.5 m}");
    jt_test_strip_envelope(text);
    jt_test_write_concat(case_file, text, "\n", ROTOR_ENVELOPE);
    free(text);
    path_in(run, size, "demo-run");
    jt_test_run_ok((const char *const[]){cli, "run", case_file, "-o", run, "-q", NULL});
}

/* SHA-256 of a part's vertices as the file stores them (little-endian floats) */
static void part_digest(const jt_gltf_part *p, char hex[65])
{
    size_t n = 3 * (size_t)p->n_vertices;
    unsigned char *b = malloc(4 * n);
    assert_non_null(b);
    for (size_t i = 0; i < n; i++) {
        uint32_t w;
        memcpy(&w, &p->xyz[i], 4);
        for (int k = 0; k < 4; k++) {
            b[4 * i + (size_t)k] = (unsigned char)(w >> (8 * k));
        }
    }
    jt_sha256_hex(b, 4 * n, hex);
    free(b);
}

/* The decimated vertices of part of mesh m at the default budget, as a digest. */
static void decimated_digest(const jt_mesh *m, int part, char hex[65])
{
    jt_gltf_shape sh;
    jt_error err = {0};
    assert_int_equal(jt_gltf_decimate(m, jt_gltf_opts_default().max_triangles_heli, "b", &sh, &err),
                     JT_OK);
    part_digest(&sh.parts[part], hex);
    jt_gltf_shape_free(&sh);
}

static bool is_rotor_name(const char *name)
{
    return strcmp(name, "blades") == 0 || strcmp(name, "Tail ROTOR") == 0;
}

/* Each helicopter part's material in a listing: the rotors translucent, the others opaque. */
static void assert_rotor_materials(const char *desc, const jt_mesh *h)
{
    char mode[32], alpha[32], sided[8];
    for (int p = 0; p < jt_mesh_part_count(h); p++) {
        const char *name = jt_mesh_get_part(h, p)->name;
        desc_field(desc, "mesh", name, "alpha_mode", mode, sizeof mode);
        desc_field(desc, "mesh", name, "alpha", alpha, sizeof alpha);
        desc_field(desc, "mesh", name, "double_sided", sided, sizeof sided);
        assert_string_equal(sided, "1");
        bool rotor = is_rotor_name(name);
        assert_string_equal(mode, rotor ? "BLEND" : "-"); /* "-": no alphaMode, OPAQUE */
        assert_true((float)strtod(alpha, NULL) == (rotor ? 0.3f : 1.0f));
    }
}

/* The rotors are BLEND at alpha 0.3 (one by clearance.main_rotor, one by its name), the other
 * parts and the store opaque, the markers emissive in their colour; a helicopter file has the
 * state's own flapped main rotor. */
static void test_view_rotor_materials(void **state)
{
    (void)state;
    char run[512], all[512], heli[512], csv[512], base[64], em[64];
    make_rotor_run(run, sizeof run);
    jt_run_data *rd = jt_test_open_run(run, true);
    const jt_mesh *h = jt_run_data_helicopter(rd, 0);
    int blades = -1;
    for (int p = 0; p < jt_mesh_part_count(h); p++) {
        blades = strcmp(jt_mesh_get_part(h, p)->name, "blades") == 0 ? p : blades;
    }
    assert_true(blades >= 0 && jt_mesh_part_count(h) == 9);
    path_in(all, sizeof all, "rotor-all.glb");
    path_in(heli, sizeof heli, "rotor-heli.glb");
    path_in(csv, sizeof csv, "rotor.csv");
    write_content(rd, 0, 0, JT_GLTF_CONTENT_ALL, all, NULL);
    write_content(rd, 0, 0, JT_GLTF_CONTENT_HELICOPTER, heli, NULL);
    jt_test_run_ok((const char *const[]){cli, "export", run, "--format", "csv", "--state", "0",
                                         "-o", csv, NULL});
    glb_args a;
    char *da = check_glb(all, csv, marker_args(rd, 0, 0, NULL, &a));
    char *dh =
        check_glb(heli, NULL, (const char *const[]){"--content", "helicopter", "--describe", NULL});
    assert_rotor_materials(da, h);
    assert_rotor_materials(dh, h);
    desc_field(da, "mesh", "tank.stl", "alpha_mode", em, sizeof em);
    assert_string_equal(em, "-");
    const char *marker = desc_line(da, "node", "contact") != NULL ? "contact" : "closest-points";
    desc_field(da, "mesh", marker, "base", base, sizeof base);
    desc_field(da, "mesh", marker, "emissive", em, sizeof em);
    assert_string_equal(em, base);
    /* the helicopter file's main rotor is the state's flapped one, not the series' mesh */
    jt_run_traj tr;
    jt_mesh *flapped = NULL;
    jt_error err = {0};
    assert_int_equal(jt_run_data_trajectory(rd, 0, 0, &tr, &err), JT_OK);
    assert_int_equal(jt_run_data_state_helicopter(rd, 0, &tr, &flapped, &err), JT_OK);
    assert_non_null(flapped);
    char want[65], unflapped[65], got[80];
    decimated_digest(flapped, blades, want);
    decimated_digest(h, blades, unflapped);
    desc_field(dh, "mesh", "blades", "positions", got, sizeof got);
    assert_string_equal(got, want);
    assert_string_not_equal(got, unflapped);
    assert_same_line(da, dh, "mesh", "blades");
    jt_mesh_destroy(flapped);
    jt_run_traj_free(&tr);
    free(da);
    free(dh);
    jt_run_data_close(rd);
}

/* ---- the command line: default path, series, errors ------------------------------------------ */

static void test_cli_default_path_and_series(void **state)
{
    (void)state;
    char want[700];
    snprintf(want, sizeof want, "%s/views/up-state-0.glb", run_dir);
    jt_test_output o = jt_test_cli("view", run_dir, "--series", "up", "--state", "0", NULL);
    assert_int_equal(o.code, 0);
    assert_contains(o.out, want);
    assert_contains(o.out, "contact at t =");
    jt_test_output_free(&o);
    assert_true(exists(want));
    /* two series: --series is needed, and the message lists them */
    o = jt_test_cli("view", run_dir, "--state", "0", NULL);
    assert_int_equal(o.code, 2);
    assert_contains(o.err, "--series");
    assert_contains(o.err, "full (6 states)");
    assert_contains(o.err, "up (1 state");
    jt_test_output_free(&o);
}

/* exit code, a needle in stderr, and out neither written nor left as a temporary file */
static void expect_failure(const char *const *argv, int code, const char *needle, const char *out)
{
    jt_test_output o = jt_test_run_output(argv);
    if (o.code != code) {
        fail_msg("%s %s: exit %d, expected %d: %s", argv[1], argv[2], o.code, code, o.err);
    }
    assert_contains(o.err, needle);
    jt_test_output_free(&o);
    if (out != NULL) {
        assert_false(exists(out));
    }
}

static void test_cli_errors(void **state)
{
    (void)state;
    char out[512], missing[512], keep[512];
    path_in(out, sizeof out, "error.glb");
    path_in(missing, sizeof missing, "no-such-run");
    expect_failure((const char *const[]){cli, "view", missing, "--state", "0", "-o", out, NULL}, 3,
                   missing, out);
    expect_failure((const char *const[]){cli, "view", run_dir, "--series", "full", "--state", "99",
                                         "-o", out, NULL},
                   2, "99", out);
    expect_failure((const char *const[]){cli, "view", run_dir, "--series", "nope", "--state", "0",
                                         "-o", out, NULL},
                   2, "nope", out);
    expect_failure((const char *const[]){cli, "view", run_dir, "--series", "full", "--state", "4",
                                         "-o", out, NULL},
                   4, "failed", out);
    expect_failure((const char *const[]){cli, "view", run_dir, "--state", "-1", NULL}, 2, "--state",
                   NULL);
    expect_failure((const char *const[]){cli, "view", run_dir, "--series", "full", "--state", "0",
                                         "--frame", "sideways", NULL},
                   2, "--frame", NULL);
    /* unwritable: into a missing folder, and over a folder; nothing is left beside them */
    char bad[700];
    snprintf(bad, sizeof bad, "%s/no-such-folder/x.glb", jt_test_tmpdir());
    expect_failure((const char *const[]){cli, "view", run_dir, "--series", "full", "--state", "0",
                                         "-o", bad, NULL},
                   3, bad, bad);
    path_in(keep, sizeof keep, "a-folder");
    assert_int_equal(mkdir(keep, 0755), 0);
    expect_failure((const char *const[]){cli, "view", run_dir, "--series", "full", "--state", "0",
                                         "-o", keep, NULL},
                   3, keep, NULL);
    assert_no_temp(jt_test_tmpdir());
    /* a failure leaves an earlier file as it was */
    char prev[512];
    path_in(prev, sizeof prev, "previous.glb");
    jt_test_write_file(prev, "previous");
    expect_failure((const char *const[]){cli, "view", run_dir, "--series", "full", "--state", "4",
                                         "-o", prev, NULL},
                   4, "failed", NULL);
    char *text = jt_test_read_file(prev);
    assert_string_equal(text, "previous");
    free(text);
}

int main(void)
{
    if (!have_validator()) {
        const char *req = getenv("JT_REQUIRE_GLTF_VALIDATOR");
        if (req != NULL && strcmp(req, "1") == 0) {
            fprintf(stderr,
                    "the Khronos glTF validator is required here "
                    "(JT_REQUIRE_GLTF_VALIDATOR=1) but node or %s/../tools/gltf-"
                    "validator/node_modules is missing: run npm ci --prefix "
                    "tools/gltf-validator (tools/deps.sh does)\n",
                    JT_TESTS_DIR);
            return 1;
        }
        printf("SKIPPED: the Khronos glTF validator is not installed (node, and npm ci "
               "--prefix tools/gltf-validator); jettison view's files are not validated\n");
        return 77; /* CTest's SKIP_RETURN_CODE */
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_axes_proper_rotation),
        cmocka_unit_test(test_glb_writer_plain),
        cmocka_unit_test(test_glb_writer_refuses_nan),
        cmocka_unit_test(test_decimate_budget_parts_box),
        cmocka_unit_test(test_decimate_exact_and_bad_budget),
        cmocka_unit_test(test_view_matches_trajectory),
        cmocka_unit_test(test_view_opens_in_three),
        cmocka_unit_test(test_view_ground_frame),
        cmocka_unit_test(test_view_collision_marks_contact),
        cmocka_unit_test(test_view_segment_is_the_exact_minimum),
        cmocka_unit_test(test_view_deterministic),
        cmocka_unit_test(test_view_budget_options),
        cmocka_unit_test(test_view_store_file),
        cmocka_unit_test(test_view_helicopter_file),
        cmocka_unit_test(test_view_partial_needs_helicopter_frame),
        cmocka_unit_test(test_view_rotor_materials),
        cmocka_unit_test(test_cli_default_path_and_series),
        cmocka_unit_test(test_cli_errors),
    };
    return cmocka_run_group_tests_name("output.gltf", tests, group_setup, group_teardown);
}
