/* jt_clear_ground_check: the helicopter's parts are never below the ground.
 *
 * Oracle: a tetrahedron's vertices rotated by a pitch theta by hand: a vertex (x, y, z) in
 * helicopter axes lies z cos(theta) - x sin(theta) below the reference point (nose-up pitch
 * lifts the front), the lowest of them bounds the ground; a height a millimetre above it is
 * refused naming that vertex, a millimetre below it passes.
 *
 * jt_clear_ground_track, along a flight. Oracle: the same tetrahedron level, descending at
 * 5 m/s from h above the ground by its lowest vertex, reaches it at t* = h / 5: the track is
 * refused no later than the sample interval holding t* and no earlier than the one before it
 * (within the 5 cm it descends per 10 ms sample); climbing or level it passes; and a pitch that
 * brings the mesh's box corner, but no vertex, to the ground passes (the box only screens). */
#include "jt_test.h"

#include "jettison/clearance.h"
#include "jettison/mesh.h"

#include <math.h>
#include <string.h>

/* The tetrahedron both tests stand on, its vertices in helicopter axes (m). */
static const double xyz[] = {4, 0, 1.2, -5, 0, 1.0, 0, 2, 0.5, 0, 0, -2};

static jt_mesh *tetrahedron(void)
{
    const int tri[] = {0, 1, 2, 0, 3, 1, 1, 3, 2, 2, 3, 0};
    jt_mesh *m = NULL;
    jt_error err = {0};
    jt_mesh_opts o = jt_mesh_opts_default();
    assert_int_equal(jt_mesh_from_arrays(xyz, 4, tri, 4, NULL, NULL, 1, &o, &m, &err), JT_OK);
    return m;
}

static void test_lowest_vertex_bounds_the_ground(void **state)
{
    (void)state;
    jt_mesh *m = tetrahedron();
    jt_error err = {0};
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

static void test_descent_reaches_the_ground(void **state)
{
    (void)state;
    jt_mesh *m = tetrahedron();
    jt_error err = {0};
    enum { N = 201 };
    double t[N];
    jt_vec3 pos[N];
    jt_quat q[N];
    const double h = 3.0, ground = 1.2 + h, rate = 5.0, dt = 0.01, t_star = h / rate;
    for (int k = 0; k < N; k++) {
        t[k] = k * dt;
        pos[k] = (jt_vec3){40 * t[k], 0, rate * t[k]};
        q[k] = jt_quat_identity();
    }
    assert_int_equal(jt_clear_ground_track(m, N, t, pos, q, ground, &err), JT_ERR_INPUT);
    double from = 0, to = 0;
    const char *between = strstr(err.message, "between t = ");
    assert_non_null(between);
    assert_int_equal(sscanf(between, "between t = %lf s and %lf s", &from, &to), 2);
    printf("descent: reaches the ground at %.3f s, refused between %.3f and %.3f s\n", t_star,
           from, to);
    assert_true(from <= t_star + 1e-12 && from >= t_star - 2 * dt - 1e-12);
    assert_string_equal(err.field, "H");
    /* the same flight over the ground 10 cm farther down passes up to t* (its first 2.9 s) */
    assert_int_equal(jt_clear_ground_track(m, (int)(t_star / dt) + 1, t, pos, q, ground + 0.1,
                                           &err),
                     JT_OK);
    for (int k = 0; k < N; k++) { /* climbing */
        pos[k].z = -rate * t[k];
    }
    assert_int_equal(jt_clear_ground_track(m, N, t, pos, q, ground, &err), JT_OK);
    /* rolled 45 deg, level: the box's corner (y = 2, z = 1.2) dips to (2 + 1.2) / sqrt 2 =
       2.26 m, the lowest vertex only to max over the vertices of (z cos + y sin) = 1.2 / sqrt 2
       + 0 = 0.85 (vertex 0) or (0.5 + 2) / sqrt 2 = 1.77 (vertex 2): a ground 2 m down passes */
    jt_quat roll = jt_quat_from_euler321(0, 0, 45 * JT_DEG);
    for (int k = 0; k < N; k++) {
        pos[k].z = 0;
        q[k] = roll;
    }
    assert_int_equal(jt_clear_ground_track(m, N, t, pos, q, 2.0, &err), JT_OK);
    assert_int_equal(jt_clear_ground_track(m, N, t, pos, q, 1.7, &err), JT_ERR_INPUT);
    jt_mesh_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lowest_vertex_bounds_the_ground),
        cmocka_unit_test(test_descent_reaches_the_ground),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
