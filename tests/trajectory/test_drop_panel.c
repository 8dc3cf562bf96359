/* The fuselage's gust by the panel method along the store's flight
 * (interaction.difference_vector.field: panel, src/trajectory/drop_air.c). Oracle: Lamb's
 * closed-form potential flow about a prolate spheroid (tests/support/jt_spheroid.h) standing in
 * for the fuselage: at every sample the air the store's c.g. meets, less the freestream, is
 * Lamb's disturbance there for the freestream at the mount. Also: field: polar is the default to
 * the bit; a store falling into the body flies on with the fuselage-field:inside reason; the
 * case file's refusals. */
#define _POSIX_C_SOURCE 200809L
#include "jt_test.h"
#include "jt_spheroid.h"

#include "jettison/drop.h"
#include "jettison/polar.h"
#include "jettison/units.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char dir[512];

/* The a:b spheroid of nt x np rings as an OBJ file, its centre at `at` (heli axes, m). */
static void write_spheroid(const char *name, double a, double b, int nt, int np, jt_vec3 at)
{
    jt_mesh *m = spheroid_mesh(a, b, nt, np, false, 0);
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    for (int i = 0; i < jt_mesh_vertex_count(m); i++) {
        jt_vec3 v = jt_vec3_add(jt_mesh_vertex(m, i), at);
        fprintf(fp, "v %.17g %.17g %.17g\n", v.x, v.y, v.z);
    }
    const int *t = jt_mesh_triangles(m);
    for (int i = 0; i < jt_mesh_triangle_count(m); i++) {
        fprintf(fp, "f %d %d %d\n", t[3 * i] + 1, t[3 * i + 1] + 1, t[3 * i + 2] + 1);
    }
    fclose(fp);
    jt_mesh_destroy(m);
}

static int group_setup(void **state)
{
    (void)state;
    jt_test_mkdtemp(dir, sizeof dir);
    const double zero[6] = {0}, dv[6] = {0.1};
    jt_polar *p = jt_test_constant_polar(JT_KIND_AERO, zero, 0.2, 2.5);
    jt_polar *q = jt_test_constant_polar(JT_KIND_FLOW, dv, 0.2, 2.5);
    char path[1024];
    jt_error err = {0};
    snprintf(path, sizeof path, "%s/zero.h5", dir);
    assert_int_equal(jt_polar_save(p, path, &err), JT_OK);
    snprintf(path, sizeof path, "%s/dv.h5", dir);
    assert_int_equal(jt_polar_save(q, path, &err), JT_OK);
    jt_polar_destroy(p);
    jt_polar_destroy(q);
    /* beside the mount [0.5, 1.6, 1.2] (0.6 m off its side), and one right below it */
    write_spheroid("spheroid.obj", 4, 1, 32, 20, jt_vec3_make(0, 0, 0));
    write_spheroid("below.obj", 4, 1, 16, 12, jt_vec3_make(0.5, 1.6, 3.5));
    write_spheroid("around.obj", 4, 1, 16, 12, jt_vec3_make(0.5, 1.6, 1.2));
    write_spheroid("open.obj", 4, 1, 16, 12, jt_vec3_make(0, 0, 0));
    /* the open mesh: its last facet removed */
    char open_path[1024];
    snprintf(open_path, sizeof open_path, "%s/open.obj", dir);
    char *text = jt_test_read_file(open_path);
    assert_non_null(text);
    char *last = strrchr(text, 'f');
    *last = '\0';
    jt_test_write_file(open_path, text);
    free(text);
    return 0;
}

static int group_teardown(void **state)
{
    (void)state;
    jt_test_rmtree(dir);
    return 0;
}

/* The Puma carrying a 300 kg store with no aerodynamic force (it falls freely: the gust it
 * meets is what is checked) on a pylon at [0.5, 1.6, 1.2] m. */
static jt_status load_case(const char *interaction, jt_drop_case **c, jt_error *err)
{
    char text[4096];
    snprintf(text, sizeof text,
             "helicopter:\n  data: %s/../data/helicopters/puma.yaml\n"
             "store:\n  mass: 300 kg\n  inertia: {ixx: 9.4, iyy: 161, izz: 161}\n"
             "  polar: zero.h5\n  mount: {position: [0.5, 1.6, 1.2]}\n"
             "interaction:\n%ssimulation: {duration: 0.8 s}\n",
             JT_EXAMPLES_DIR, interaction);
    jt_test_write_in(dir, "case.yaml", text, NULL, NULL, 0);
    char path[1024];
    snprintf(path, sizeof path, "%s/case.yaml", dir);
    jt_units *u = NULL;
    jt_status st = jt_units_create(&u, err);
    st = st == JT_OK ? jt_drop_case_load(path, u, c, err) : st;
    jt_units_destroy(u);
    return st;
}

static void fly(const char *interaction, jt_drop_result *r)
{
    jt_drop_case *c = NULL;
    jt_error err = {0};
    if (load_case(interaction, &c, &err) != JT_OK || jt_drop_run(c, &(jt_trim_query){.V = 30,
                                                                  .altitude = 500}, r, &err)
                                                          != JT_OK) {
        char buf[1024];
        fail_msg("%s", jt_error_format(&err, buf, sizeof buf));
    }
    jt_drop_case_destroy(c);
}

/* Oracle: Lamb's spheroid. The air's velocity met at the c.g. (NED: the store's velocity less
 * its velocity through the air), in helicopter axes, is the gust there (no downwash, still air);
 * Lamb's disturbance at the c.g. (relative to the helicopter, heli axes) for the freestream at
 * the mount, u = -v_heli in straight flight. The bound is the panel method's for ~1.2k panels
 * 0.04-0.2 L off a 4:1 spheroid (docs/estimate-panel.md's table: up to 2.1e-2 |U_inf| at 0.05 L,
 * over probes that include the nose; beside the body, here, the measured error is 5e-4) and
 * the lattice's 2.6e-3 (test_panel_field): 5e-3 |u|. */
static void test_gust_is_lamb(void **state)
{
    (void)state;
    jt_drop_case *c = NULL;
    jt_error err = {0};
    assert_int_equal(load_case("  downwash: false\n  difference_vector: {field: panel, mesh: "
                               "spheroid.obj, lattice: {spacing: 0.2 m}}\n", &c, &err), JT_OK);
    jt_drop_result r;
    assert_int_equal(jt_drop_run(c, &(jt_trim_query){.V = 30, .altitude = 500}, &r, &err), JT_OK);
    lamb s = lamb_make(4, 1);
    jt_mat3 ned_from_heli = jt_quat_to_mat3(r.heli_q_ned_from_heli);
    jt_mat3 heli_from_ned = jt_mat3_transpose(ned_from_heli);
    jt_vec3 u = jt_vec3_scale(r.trim.v_heli, -1.0);
    double worst = 0, largest = 0;
    for (int k = 0; k < r.store.n; k++) {
        const jt_traj_sample *smp = &r.store.samples[k];
        jt_drop_inflow in = jt_drop_inflow_at(c, &r, k);
        jt_vec3 v_air_ned = jt_mat3_apply(jt_quat_to_mat3(smp->q_ned_from_body), in.v_air_store);
        jt_vec3 gust = jt_mat3_apply(heli_from_ned, jt_vec3_sub(smp->vel_ned, v_air_ned));
        jt_vec3 rel = jt_vec3_sub(smp->pos_ned, jt_vec3_scale(r.heli_vel_ned, smp->t));
        jt_vec3 p = jt_mat3_apply(heli_from_ned, rel);
        if (k == 0) {
            assert_true(jt_vec3_dist(p, jt_vec3_make(0.5, 1.6, 1.2)) < 1e-9);
        }
        jt_vec3 ref = jt_vec3_sub(lamb_velocity(&s, u, p), u);
        worst = fmax(worst, jt_vec3_dist(gust, ref) / jt_vec3_norm(u));
        largest = fmax(largest, jt_vec3_norm(ref) / jt_vec3_norm(u));
    }
    print_message("# %d samples: the gust at the c.g. within %.2e |u| of Lamb's (which reaches "
                  "%.3f |u|)\n", r.store.n, worst, largest);
    assert_true(largest > 0.03); /* a gust worth checking */
    assert_true(worst < 5e-3);
    assert_int_equal(r.trim.validity & (1u << JT_VALIDITY_FIELD_INSIDE), 0);
    jt_drop_result_free(&r);
    jt_drop_case_destroy(c);
}

/* field: polar is the default: the same flight to the bit. */
static void test_polar_default(void **state)
{
    (void)state;
    jt_drop_result a, b;
    fly("  difference_vector: {polar: dv.h5, fade: cosine, distance: 2 m}\n", &a);
    fly("  difference_vector: {field: polar, polar: dv.h5, fade: cosine, distance: 2 m}\n", &b);
    assert_int_equal(a.store.n, b.store.n);
    assert_memory_equal(a.store.samples, b.store.samples, sizeof *a.store.samples * a.store.n);
    jt_drop_result_free(&a);
    jt_drop_result_free(&b);
}

/* A body right below the mount: the falling store enters it. The flight goes on (no crash, no
 * error), the gust inside is 0 and the state says fuselage-field:inside. */
static void test_store_inside(void **state)
{
    (void)state;
    jt_drop_result r;
    fly("  downwash: false\n  difference_vector: {field: panel, mesh: below.obj}\n", &r);
    assert_true(r.store.samples[r.store.n - 1].pos_ned.z > 2.5);
    assert_int_not_equal(r.trim.validity & (1u << JT_VALIDITY_FIELD_INSIDE), 0);
    char buf[256];
    (void)jt_validity_format(r.trim.validity, buf, sizeof buf);
    assert_non_null(strstr(buf, "fuselage-field:inside"));
    jt_drop_result_free(&r);
}

static void expect_error(const char *interaction, const char *what, int line)
{
    jt_drop_case *c = NULL;
    jt_error err = {0};
    jt_status st = load_case(interaction, &c, &err);
    jt_test_assert_error(st, &err, .status = JT_ERR_INPUT, .line = line,
                         .text = {what, "case.yaml"});
}

static void test_refusals(void **state)
{
    (void)state;
    expect_error("  difference_vector: {field: panel}\n", "needs 'mesh'", 9);
    expect_error("  difference_vector: {field: panel, mesh: spheroid.obj, polar: dv.h5}\n",
                 "'polar' belongs to field: polar", 9);
    expect_error("  difference_vector: {polar: dv.h5, mesh: spheroid.obj}\n",
                 "'mesh' belongs to field: panel", 9);
    expect_error("  difference_vector: {field: panels, mesh: spheroid.obj}\n", "panel", 9);
    expect_error("  difference_vector:\n    field: panel\n    mesh: open.obj\n",
                 "open", 11);
    expect_error("  difference_vector: {field: panel, mesh: spheroid.obj, parts: [wing]}\n",
                 "no part 'wing'", 9);
    expect_error("  difference_vector: {field: panel, mesh: spheroid.obj, lattice: {step: 1}}\n",
                 "step", 9);
    expect_error("  difference_vector: {field: panel, mesh: spheroid.obj, lattice: {min: [1, 0, "
                 "0], max: [0, 1, 1]}}\n", "min < max", 9);
    /* the mount inside the body */
    expect_error("  difference_vector: {field: panel, mesh: around.obj}\n", "is inside the "
                 "panelled body", 9);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gust_is_lamb),
        cmocka_unit_test(test_polar_default),
        cmocka_unit_test(test_store_inside),
        cmocka_unit_test(test_refusals),
    };
    return cmocka_run_group_tests_name("trajectory.drop_panel", tests, group_setup,
                                       group_teardown);
}
