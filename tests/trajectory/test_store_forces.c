/* The store's forces from a polar of known constant coefficients: q S C, the moment transfer to
 * the c.g., the damping derivatives, the polar's scale factors, and ejector pushes over their
 * strokes. */
#include "jt_test.h"

#include "jettison/polar.h"
#include "jettison/store.h"

#include <math.h>

static jt_polar *constant_polar(void)
{
    static const double c[6] = {-0.3, 0.02, -0.1, 0.001, 0.05, -0.01};
    return jt_test_constant_polar(JT_KIND_AERO, c, 0.2, 3);
}

static void test_aero(void **state)
{
    (void)state;
    jt_polar *p = constant_polar();
    jt_store_aero a = {.polar = p, .area = 0.2, .length = 3, .ref_offset_store = {0.5, 0, 0},
                       .clp = -0.5, .cmq = -20, .cnr = -10, .v_floor = 1};
    jt_vec3 f, m;
    double rho = 1.1, v = 40, qs = 0.5 * rho * v * v * 0.2;
    jt_store_aero_forces(&a, (jt_vec3){v * cos(0.2), 0, v * sin(0.2)}, (jt_vec3){0, 0, 0}, rho,
                         &f, &m);
    assert_close(f.x, -0.3 * qs, 1e-9 * qs);
    assert_close(f.y, 0.02 * qs, 1e-9 * qs);
    assert_close(f.z, -0.1 * qs, 1e-9 * qs);
    /* reference point 0.5 m ahead of the c.g.: + (0.5, 0, 0) x F */
    assert_close(m.x, 0.001 * qs * 3, 1e-8 * qs);
    assert_close(m.y, 0.05 * qs * 3 - 0.5 * f.z, 1e-8 * qs);
    assert_close(m.z, -0.01 * qs * 3 + 0.5 * f.y, 1e-8 * qs);
    /* damping: q S l Cmq (q l / 2V) */
    jt_vec3 f2, m2;
    jt_store_aero_forces(&a, (jt_vec3){v * cos(0.2), 0, v * sin(0.2)}, (jt_vec3){0, 2, 0}, rho,
                         &f2, &m2);
    assert_close(m2.y - m.y, qs * 3 * -20 * (2 * 3 / (2 * v)), 1e-8 * qs);
    /* store.polar_scale: CZ doubled and Cm halved scale those coefficients alone, before the
       moment transfer (the transfer of the doubled CZ follows it) */
    jt_store_aero scaled = a;
    scaled.scaled = true;
    for (int i = 0; i < JT_NCOEF; i++) {
        scaled.scale[i] = 1;
    }
    scaled.scale[JT_CZ] = 2;
    scaled.scale[JT_CM] = 0.5;
    jt_store_aero_forces(&scaled, (jt_vec3){v * cos(0.2), 0, v * sin(0.2)}, (jt_vec3){0, 0, 0},
                         rho, &f2, &m2);
    assert_close(f2.x, f.x, 1e-12 * qs);
    assert_close(f2.z, -0.2 * qs, 1e-9 * qs);
    assert_close(m2.y, 0.025 * qs * 3 - 0.5 * f2.z, 1e-8 * qs);
    assert_close(m2.x, m.x, 1e-12 * qs);
    /* still air: no force, damping through the floor speed is q-scaled: zero too */
    jt_store_aero_forces(&a, (jt_vec3){0, 0, 0}, (jt_vec3){1, 1, 1}, rho, &f, &m);
    assert_close(jt_vec3_norm(f), 0, 0);
    assert_close(jt_vec3_norm(m), 0, 0);
    jt_polar_destroy(p);
}

static jt_ejector ejector(jt_vec3 foot, double force, double stroke)
{
    /* on a mount at the helicopter's origin with the store's axes parallel: it starts there */
    return (jt_ejector){.foot_store = foot, .axis_heli = {0, 0, 1}, .start_heli = foot,
                        .force = force, .stroke = stroke};
}

/* Pushes along the rack's axis at the feet, each while its own foot is within its stroke; the
 * helicopter takes the opposite force and moment. */
static void test_ejectors(void **state)
{
    (void)state;
    jt_ejector e[2] = {ejector((jt_vec3){0.6, 0, -0.2}, 8000, 0.1),
                       ejector((jt_vec3){-0.6, 0, -0.2}, 6000, 0.12)};
    jt_ejector_loads l;
    jt_mat3 level = jt_mat3_identity();
    jt_ejector_loads_at(e, 2, (jt_vec3){0, 0, 0.05}, level, &l);
    assert_close(l.force_store.z, 14000, 0);
    assert_close(l.moment_store.y, -0.6 * 8000 + 0.6 * 6000, 1e-9); /* y = z_r F_x - x_r F_z */
    assert_false(l.spent);
    /* the reaction: -F at the racks, its moment about the helicopter's origin */
    assert_close(l.force_heli.z, -14000, 0);
    assert_close(l.moment_heli.y, 0.6 * 8000 - 0.6 * 6000, 1e-9);
    jt_ejector_loads_at(e, 2, (jt_vec3){0, 0, 0.11}, level, &l); /* the forward one is spent */
    assert_close(l.force_store.z, 6000, 0);
    jt_ejector_loads_at(e, 2, (jt_vec3){0, 0, 0.2}, level, &l);
    assert_close(jt_vec3_norm(l.force_store), 0, 0);
    assert_true(l.spent);
    /* pitched 5 deg nose up about the c.g. (which has not moved): the stroke is measured at
       each foot along the rack's axis, so the aft foot has moved down and the fore one up */
    double th = 5 * JT_DEG;
    jt_mat3 pitch = jt_quat_to_mat3(jt_quat_from_euler321(0, th, 0));
    double s_fore = -0.6 * sin(th) - 0.2 * cos(th) + 0.2;
    double s_aft = 0.6 * sin(th) - 0.2 * cos(th) + 0.2;
    assert_close(jt_ejector_stroke(&e[0], (jt_vec3){0, 0, 0}, pitch), s_fore, 1e-15);
    assert_close(jt_ejector_stroke(&e[1], (jt_vec3){0, 0, 0}, pitch), s_aft, 1e-15);
    assert_true(s_fore < 0 && s_aft > 0);
    /* the push stays along the helicopter's z: in store axes it is (-sin, 0, cos) F */
    jt_ejector_loads_at(e, 2, (jt_vec3){0, 0, 0}, pitch, &l);
    assert_close(l.force_store.x, -sin(th) * 14000, 1e-9);
    assert_close(l.force_store.z, cos(th) * 14000, 1e-9);
}

/* A force-stroke table: linear in between, its first value before 0, none past the stroke. */
static void test_ejector_table(void **state)
{
    (void)state;
    jt_ejector e = ejector((jt_vec3){0, 0, -0.25}, 0, 0.09);
    e.n_table = 3;
    const double xs[3] = {0, 0.05, 0.1}, fs[3] = {10000, 8000, 2000};
    for (int i = 0; i < 3; i++) {
        e.table_stroke[i] = xs[i];
        e.table_force[i] = fs[i];
    }
    assert_close(jt_ejector_push(&e, -0.01), 10000, 0);
    assert_close(jt_ejector_push(&e, 0.025), 9000, 1e-9);
    assert_close(jt_ejector_push(&e, 0.075), 5000, 1e-9);
    assert_close(jt_ejector_push(&e, 0.0899), 2000 + 6000 * (0.1 - 0.0899) / 0.05, 1e-6);
    assert_close(jt_ejector_push(&e, 0.09), 0, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_aero),
        cmocka_unit_test(test_ejectors),
        cmocka_unit_test(test_ejector_table),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
