/* jt_clear_ground_check: the helicopter's parts are never below the ground.
 *
 * Oracle: a tetrahedron's vertices rotated by a pitch theta by hand: a vertex (x, y, z) in
 * helicopter axes lies z cos(theta) - x sin(theta) below the reference point (nose-up pitch
 * lifts the front), the lowest of them bounds the ground; a height a millimetre above it is
 * refused naming that vertex, a millimetre below it passes. */
#include "jt_test.h"

#include "jettison/clearance.h"
#include "jettison/mesh.h"

#include <math.h>
#include <string.h>

static void test_lowest_vertex_bounds_the_ground(void **state)
{
    (void)state;
    const double xyz[] = {4, 0, 1.2, -5, 0, 1.0, 0, 2, 0.5, 0, 0, -2};
    const int tri[] = {0, 1, 2, 0, 3, 1, 1, 3, 2, 2, 3, 0};
    jt_mesh *m = NULL;
    jt_error err = {0};
    jt_mesh_opts o = jt_mesh_opts_default();
    assert_int_equal(jt_mesh_from_arrays(xyz, 4, tri, 4, NULL, NULL, 1, &o, &m, &err), JT_OK);
    const double pitches[] = {0, 10 * JT_DEG, -10 * JT_DEG};
    for (int k = 0; k < 3; k++) {
        double th = pitches[k], depth = -INFINITY;
        int low = 0;
        for (int i = 0; i < 4; i++) {
            double d = xyz[3 * i + 2] * cos(th) - xyz[3 * i] * sin(th);
            low = d > depth ? i : low;
            depth = fmax(depth, d);
        }
        jt_quat q = jt_quat_from_euler321(0, th, 0);
        assert_int_equal(jt_clear_ground_check(m, q, depth + 1e-3, &err), JT_OK);
        assert_int_equal(jt_clear_ground_check(m, q, depth - 1e-3, &err), JT_ERR_INPUT);
        char where[64];
        snprintf(where, sizeof where, "(%.3g, %.3g, %.3g)", xyz[3 * low], xyz[3 * low + 1],
                 xyz[3 * low + 2]);
        printf("pitch %+.0f deg: lowest vertex %s, %.4f m below\n", th / JT_DEG, where, depth);
        assert_non_null(strstr(err.message, where));
        assert_string_equal(err.field, "H");
    }
    jt_mesh_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lowest_vertex_bounds_the_ground),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
