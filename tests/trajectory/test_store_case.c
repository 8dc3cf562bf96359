/* The store section as a new user writes it (issue 24): store.inertia: from_mesh (the store's
 * clearance mesh at a uniform density, as `jettison mesh info --mass` gives it), a release
 * without ejectors, and a file the case names that cannot be read, said at its key. Oracles:
 * the closed-form inertia of a box, m (b^2 + c^2) / 12, turned by the entry's attitude
 * (R I R^T); jt_mesh_mass_props on the same file; the messages' exact text. The envelope's
 * trajectory key follows the store mesh only when the inertia comes from it. */
#define _POSIX_C_SOURCE 200809L
#include "jt_test.h"

#include "envelope/env_case.h"

#include "jettison/config.h"
#include "jettison/drop.h"
#include "jettison/mesh.h"
#include "jettison/polar.h"
#include "jettison/units.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char dir[512];

/* A closed box of sides a, b, c (x, y, z) centred at `at`, outward-wound, as an OBJ file. */
static void write_box(const char *name, double a, double b, double c, jt_vec3 at)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    for (int i = 0; i < 8; i++) {
        fprintf(fp, "v %.17g %.17g %.17g\n", at.x + (i & 1 ? a : -a) / 2,
                at.y + (i & 2 ? b : -b) / 2, at.z + (i & 4 ? c : -c) / 2);
    }
    /* quads split into triangles, each face's normal outward (vertex i: bit 0 x, 1 y, 2 z) */
    static const int f[12][3] = {{1, 3, 4}, {1, 4, 2}, {5, 6, 8}, {5, 8, 7}, {1, 2, 6},
                                 {1, 6, 5}, {3, 7, 8}, {3, 8, 4}, {1, 5, 7}, {1, 7, 3},
                                 {2, 4, 8}, {2, 8, 6}};
    for (int i = 0; i < 12; i++) {
        fprintf(fp, "f %d %d %d\n", f[i][0], f[i][1], f[i][2]);
    }
    fclose(fp);
}

static int group_setup(void **state)
{
    (void)state;
    jt_test_mkdtemp(dir, sizeof dir);
    const double zero[6] = {0};
    jt_polar *p = jt_test_constant_polar(JT_KIND_AERO, zero, 0.2, 2.0);
    char path[1024];
    jt_error err = {0};
    snprintf(path, sizeof path, "%s/zero.h5", dir);
    assert_int_equal(jt_polar_save(p, path, &err), JT_OK);
    jt_polar_destroy(p);
    write_box("pod.obj", 2.0, 0.5, 0.75, jt_vec3_make(0, 0, 0));
    write_box("pod-off.obj", 2.0, 0.5, 0.75, jt_vec3_make(0.125, 0, -0.0625));
    write_box("pod-wide.obj", 2.0, 0.625, 0.75, jt_vec3_make(0, 0, 0));
    return 0;
}

static int group_teardown(void **state)
{
    (void)state;
    jt_test_rmtree(dir);
    return 0;
}

/* The Puma carrying a 120 kg pod on the left, dropped by gravity (no release: section). */
static void write_case(const char *inertia, const char *polar, const char *store_mesh)
{
    char text[4096];
    snprintf(text, sizeof text,
             "helicopter:\n  data: %s/../data/helicopters/puma.yaml\n"
             "store:\n  mass: 120 kg\n  inertia: %s\n  polar: %s\n"
             "  mount: {position: [0.5, -1.6, 1.2]}\n"
             "interaction: {downwash: false}\nsimulation: {duration: 0.3 s}\n"
             "clearance:\n  helicopter: [pod-wide.obj]\n  store: %s\n",
             JT_EXAMPLES_DIR, inertia, polar, store_mesh);
    jt_test_write_in(dir, "case.yaml", text, NULL, NULL, 0);
}

static jt_status load(jt_drop_case **c, jt_error *err)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/case.yaml", dir);
    jt_units *u = NULL;
    jt_status st = jt_units_create(&u, err);
    st = st == JT_OK ? jt_drop_case_load(path, u, c, err) : st;
    jt_units_destroy(u);
    return st;
}

static jt_drop_case *load_ok(void)
{
    jt_drop_case *c = NULL;
    jt_error err = {0};
    if (load(&c, &err) != JT_OK) {
        char buf[1024];
        fail_msg("%s", jt_error_format(&err, buf, sizeof buf));
    }
    return c;
}

static void assert_mat_close(jt_mat3 a, jt_mat3 b, double tol)
{
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            assert_close(a.m[i][j], b.m[i][j], tol);
        }
    }
}

/* The box's moments, 120 kg over 2 x 0.5 x 0.75 m: m (b^2 + c^2) / 12 and so on (sides a
 * float holds exactly: assimp reads single precision). */
static jt_mat3 box_inertia(void)
{
    const double m = 120, a = 2.0, b = 0.5, c = 0.75;
    return (jt_mat3){{{m * (b * b + c * c) / 12, 0, 0},
                      {0, m * (a * a + c * c) / 12, 0},
                      {0, 0, m * (a * a + b * b) / 12}}};
}

static void test_inertia_from_mesh(void **state)
{
    (void)state;
    write_case("from_mesh", "zero.h5", "pod.obj");
    jt_drop_case *c = load_ok();
    jt_mass_props m = jt_drop_store_mass(c);
    jt_drop_inertia_source src = jt_drop_store_inertia_source(c);
    assert_true(src.from_mesh);
    assert_close(src.volume, 2.0 * 0.5 * 0.75, 1e-14);
    assert_close(src.density, 120 / (2.0 * 0.5 * 0.75), 1e-12);
    assert_close(m.mass, 120, 0);
    assert_mat_close(m.inertia_body, box_inertia(), 1e-12);
    /* exactly what mesh info --mass computes, bit for bit */
    char path[1024];
    snprintf(path, sizeof path, "%s/pod.obj", dir);
    jt_mesh *mesh = NULL;
    jt_error err = {0};
    jt_mesh_opts o = jt_mesh_opts_default();
    assert_int_equal(jt_mesh_load(path, &o, &mesh, &err), JT_OK);
    jt_solid_props p;
    assert_int_equal(jt_mesh_mass_props(mesh, 120, 0, NULL, &p, &err), JT_OK);
    assert_memory_equal(&p.inertia, &m.inertia_body, sizeof p.inertia);
    jt_mesh_destroy(mesh);
    /* the trim carries it: the loaded helicopter's store has the same inertia (no attitude) */
    const jt_heli *h = &jt_drop_helicopter(c)->heli;
    assert_int_equal(h->n_stores, 1);
    assert_mat_close(h->stores[0].inertia_heli, box_inertia(), 1e-12);
    jt_drop_case_destroy(c);
    /* given moments: no mesh read for them */
    write_case("{ixx: 5.2, iyy: 43.6, izz: 41.6}", "zero.h5", "pod.obj");
    c = load_ok();
    assert_false(jt_drop_store_inertia_source(c).from_mesh);
    assert_close(jt_drop_store_mass(c).inertia_body.m[1][1], 43.6, 0);
    jt_drop_case_destroy(c);
}

/* The entry's attitude turns the mesh into store axes, and the tensor with it: R I R^T; its
 * origin moves the centroid, not the moments. */
static void test_inertia_turned_and_moved(void **state)
{
    (void)state;
    write_case("from_mesh", "zero.h5",
               "{file: pod-off.obj, attitude: [0 deg, 30 deg, 0 deg], origin: [0 m, 0 m, 0.05 m]}");
    jt_drop_case *c = load_ok();
    jt_mat3 r = jt_quat_to_mat3(jt_quat_from_euler321(0, 30 * JT_DEG, 0));
    jt_mat3 want = jt_mat3_mul(jt_mat3_mul(r, box_inertia()), jt_mat3_transpose(r));
    assert_mat_close(jt_drop_store_mass(c).inertia_body, want, 1e-12);
    assert_true(fabs(jt_drop_store_mass(c).inertia_body.m[0][2]) > 1); /* a product appears */
    jt_drop_inertia_source src = jt_drop_store_inertia_source(c);
    jt_vec3 centroid = jt_vec3_add(jt_mat3_apply(r, jt_vec3_make(0.125, 0, -0.0625)),
                                   jt_vec3_make(0, 0, 0.05));
    assert_close(src.centroid.x, centroid.x, 1e-12);
    assert_close(src.centroid.z, centroid.z, 1e-12);
    jt_drop_case_destroy(c);
}

static void expect_message(const char *want_fmt, jt_status want_status)
{
    jt_drop_case *c = NULL;
    jt_error err = {0};
    jt_status st = load(&c, &err);
    assert_int_equal(st, want_status);
    assert_null(c);
    char want[2048], buf[1024];
    snprintf(want, sizeof want, want_fmt, dir, dir);
    assert_string_equal(jt_error_format(&err, buf, sizeof buf), want);
}

static void test_refusals(void **state)
{
    (void)state;
    write_case("from_mesh", "zero.h5", "{file: pod.obj, units: mm, colour: red}");
    expect_message("%s/case.yaml:12:37: clearance.store.colour: unknown key 'colour'; expected "
                   "one of: file, name, scale, units, origin, attitude, axes, include, exclude",
                   JT_ERR_INPUT);
    write_case("from_mesh", "zero.h5", "missing.obj");
    expect_message("%s/case.yaml:12:10: clearance.store: %s/missing.obj: cannot open the mesh: "
                   "No such file or directory", JT_ERR_IO);
    /* a missing polar: at its key, with the file's own message; exit 3, the file is at fault */
    write_case("from_mesh", "nope.h5", "pod.obj");
    expect_message("%s/case.yaml:6:10: store.polar: %s/nope.h5: cannot read a polar file: No "
                   "such file or directory", JT_ERR_IO);
    write_case("[1, 2, 3]", "zero.h5", "pod.obj");
    expect_message("%s/case.yaml:5:12: store.inertia: expected a map of keys, found a sequence",
                   JT_ERR_INPUT);
    write_case("from mesh", "zero.h5", "pod.obj");
    expect_message("%s/case.yaml:5:12: store.inertia: expected {ixx, iyy, izz[, ixy, ixz, iyz]} "
                   "(kg m2, about the c.g., store axes) or from_mesh, found 'from mesh'",
                   JT_ERR_INPUT);
}

/* No ejectors and no release: section: a gravity release, free after the 25 mm lug travel. */
static void test_gravity_release(void **state)
{
    (void)state;
    write_case("from_mesh", "zero.h5", "pod.obj");
    jt_drop_case *c = load_ok();
    double delay = -1, lug = -1;
    int n = -1;
    jt_drop_release(c, &delay, &lug, &n);
    assert_int_equal(n, 0);
    assert_true(delay == 0.0);
    assert_true(lug == 0.025);
    jt_drop_result r = {0};
    jt_error err = {0};
    assert_int_equal(jt_drop_run(c, &(jt_trim_query){.V = 0}, &r, &err), JT_OK);
    assert_true(r.separation.reached);
    jt_drop_result_free(&r);
    jt_drop_case_destroy(c);
}

static void sim_hash(char hex[65])
{
    char path[1024];
    snprintf(path, sizeof path, "%s/case.yaml", dir);
    jt_cfg *cfg = NULL;
    jt_error err = {0};
    assert_int_equal(jt_cfg_load(path, &cfg, &err), JT_OK);
    env_inputs *in = calloc(1, sizeof *in);
    assert_non_null(in);
    assert_int_equal(env_sim_hash(in, cfg, hex, &err), JT_OK);
    free(in);
    jt_cfg_destroy(cfg);
}

/* A run's trajectories are keyed by what they depend on: the store mesh too with from_mesh. */
static void test_trajectory_key_follows_the_mesh(void **state)
{
    (void)state;
    char a[65], b[65];
    write_case("from_mesh", "zero.h5", "pod.obj");
    sim_hash(a);
    write_case("from_mesh", "zero.h5", "pod-off.obj");
    sim_hash(b);
    assert_string_not_equal(a, b);
    write_case("{ixx: 5.2, iyy: 43.6, izz: 41.6}", "zero.h5", "pod.obj");
    sim_hash(a);
    write_case("{ixx: 5.2, iyy: 43.6, izz: 41.6}", "zero.h5", "pod-off.obj");
    sim_hash(b);
    assert_string_equal(a, b); /* given moments: the mesh is the clearance's business alone */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_inertia_from_mesh),
        cmocka_unit_test(test_inertia_turned_and_moved),
        cmocka_unit_test(test_refusals),
        cmocka_unit_test(test_gravity_release),
        cmocka_unit_test(test_trajectory_key_follows_the_mesh),
    };
    return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
