/* The panel method's field tabulated on a lattice (src/estimate/panel_field.c). Oracles: the
 * direct sum of the same panels (jt_panel_disturbance), which the lattice must reproduce to the
 * trilinear interpolation's error at every tabulated point; Lamb's closed-form potential flow
 * about a prolate spheroid (axial and cross flow, tests/support/jt_spheroid.h) at points off the
 * surface, through the lattice; zero and false inside the body; the same bits whatever the
 * thread count; and the refusals of a bad box. */
#include "jt_test.h"
#include "jt_spheroid.h"

#include "jettison/panel.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* libgomp's, through libjettison (the tests are not compiled with -fopenmp) */
void omp_set_num_threads(int n);
int omp_get_max_threads(void);

typedef struct fixture {
    jt_mesh *m;
    jt_panel *p;
    jt_panel_field *f;
} fixture;

/* The 4:1 spheroid (a = 4 m, b = 1 m) of 1872 panels, built as the drop's field is (far_ratio
 * 5), and its lattice over [-5, 5] x [-2.5, 2.5] x [-2.5, 2.5] m at the defaults the drop uses
 * (0.15 m, near_cells 2). */
static jt_panel_field_opts box_opts(void)
{
    jt_panel_field_opts o = jt_panel_field_opts_default();
    o.lo = jt_vec3_make(-5, -2.5, -2.5);
    o.hi = jt_vec3_make(5, 2.5, 2.5);
    return o;
}

static int setup(void **state)
{
    fixture *fx = calloc(1, sizeof *fx);
    jt_error err;
    fx->m = spheroid_mesh(4, 1, 40, 24, false, 0);
    jt_panel_opts po = jt_panel_opts_default();
    po.far_ratio = 5; /* as the drop's field builds it */
    assert_int_equal(jt_panel_build(fx->m, &po, &fx->p, &err), JT_OK);
    jt_panel_field_opts o = box_opts();
    assert_int_equal(jt_panel_field_build(fx->p, &o, &fx->f, &err), JT_OK);
    const jt_panel_field_report *r = jt_panel_field_get_report(fx->f);
    printf("lattice %d x %d x %d, %ld of %ld cells tabulated, %ld nodes inside, %.2f s\n",
           r->nodes[0], r->nodes[1], r->nodes[2], r->tabulated, r->cells, r->nodes_inside,
           r->seconds);
    *state = fx;
    return 0;
}

static int teardown(void **state)
{
    fixture *fx = *state;
    jt_panel_field_destroy(fx->f);
    jt_panel_destroy(fx->p);
    jt_mesh_destroy(fx->m);
    free(fx);
    return 0;
}

/* A reproducible point in the box (a linear congruential sequence). */
static jt_vec3 box_point(unsigned *seed)
{
    double u[3];
    for (int a = 0; a < 3; a++) {
        *seed = *seed * 1664525u + 1013904223u;
        u[a] = (double)(*seed >> 8) / 16777216.0;
    }
    return jt_vec3_make(-5 + 10 * u[0], -2.5 + 5 * u[1], -2.5 + 5 * u[2]);
}

static double max_entry_diff(jt_mat3 a, jt_mat3 b)
{
    double d = 0;
    for (int i = 0; i < 9; i++) {
        d = fmax(d, fabs(a.m[i / 3][i % 3] - b.m[i / 3][i % 3]));
    }
    return d;
}

/* Oracle: the direct sum. The trilinear error is h^2/8 times the second derivative per axis,
 * largest in the cells nearest the surface (two diagonals, 0.52 m, here), where the faceted
 * body's field still varies over a panel's size, and near the tips. Measured, the largest entry
 * of W_lattice - W_direct over the tabulated points (W itself up to ~0.5 there): 2.4e-3 at
 * h = 0.15 m, near_cells 2 (5.0e-3 with 1.5); 2.6e-3 at h = 0.1 m, near_cells 1.5. */
static void test_lattice_against_direct(void **state)
{
    fixture *fx = *state;
    unsigned seed = 12345;
    double worst = 0;
    int tabulated = 0, direct = 0;
    for (int i = 0; i < 4000; i++) {
        jt_vec3 x = box_point(&seed);
        jt_mat3 wl, wd;
        jt_error err;
        bool outside = jt_panel_disturbance(fx->p, x, &wd, &err) == JT_OK;
        bool defined = jt_panel_field_at(fx->f, x, &wl);
        assert_int_equal(defined, outside);
        if (!outside) {
            continue;
        }
        double e = max_entry_diff(wl, wd);
        if (jt_panel_field_tabulated(fx->f, x)) {
            tabulated++;
            worst = fmax(worst, e);
        } else {
            direct++;
            assert_true(e == 0.0); /* the same sum */
        }
    }
    printf("%d points tabulated, %d direct; max |W_lattice - W_direct| %.2e\n", tabulated, direct,
           worst);
    assert_true(tabulated > 2000);
    assert_true(worst < 3e-3);
}

/* Oracle: Lamb's closed form for the 4:1 spheroid, axial (x) and cross flow (y, z), at points
 * 0.4 m (0.05 L) and 1.6 m (0.2 L) off the surface; the tolerances are the direct method's
 * measured errors for about 2k panels (docs/estimate-panel.md's table: 1.7e-2 at 0.05 L, 4.6e-3
 * at 0.2 L), plus the lattice's above. */
static void test_lattice_against_lamb(void **state)
{
    fixture *fx = *state;
    lamb s = lamb_make(4, 1);
    const jt_vec3 flows[] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const double d[] = {0.4, 1.6}, tol[] = {2.0e-2, 5.0e-3};
    for (int k = 0; k < 2; k++) {
        double worst = 0;
        for (int i = 1; i < 8; i++) {
            double th = JT_SPHEROID_PI * i / 8, ph = 0.7 * i;
            jt_vec3 x = jt_vec3_add(spheroid_point(4, 1, th, ph),
                                    jt_vec3_scale(spheroid_normal(4, 1, th, ph), d[k]));
            jt_mat3 w;
            assert_true(jt_panel_field_at(fx->f, x, &w));
            for (int f = 0; f < 3; f++) {
                jt_vec3 u = jt_vec3_add(flows[f], jt_mat3_apply(w, flows[f]));
                worst = fmax(worst, jt_vec3_dist(u, lamb_velocity(&s, flows[f], x)));
            }
        }
        printf("%.1f m off the surface: max |U_field - U_lamb| = %.2e |U_inf|\n", d[k], worst);
        assert_true(worst < tol[k]);
    }
}

/* Inside the body the field is not defined: false and W = 0, directly or in a cell; deep inside
 * (the centre, a metre from the surface) from the table, without a sum. */
static void test_inside(void **state)
{
    fixture *fx = *state;
    const jt_vec3 in[] = {{0, 0, 0}, {3.5, 0, 0.2}, {0, 0.95, 0}, {-2, 0, -0.5}};
    for (int i = 0; i < 4; i++) {
        jt_mat3 w = {{{1}}};
        assert_false(jt_panel_field_at(fx->f, in[i], &w));
        assert_true(max_entry_diff(w, (jt_mat3){{{0}}}) == 0.0);
    }
    assert_true(jt_panel_field_tabulated(fx->f, jt_vec3_make(0, 0, 0)));
    assert_false(jt_panel_field_tabulated(fx->f, jt_vec3_make(0, 0.95, 0)));
}

/* The table is the same to the bit on one thread and on several. */
static void test_thread_count(void **state)
{
    fixture *fx = *state;
    int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    jt_panel_field *one = NULL;
    jt_error err;
    jt_panel_field_opts o = box_opts();
    assert_int_equal(jt_panel_field_build(fx->p, &o, &one, &err), JT_OK);
    omp_set_num_threads(threads > 1 ? threads : 2);
    unsigned seed = 99;
    for (int i = 0; i < 2000; i++) {
        jt_vec3 x = box_point(&seed);
        jt_mat3 a, b;
        assert_int_equal(jt_panel_field_at(one, x, &a), jt_panel_field_at(fx->f, x, &b));
        assert_memory_equal(&a, &b, sizeof a);
    }
    omp_set_num_threads(threads);
    jt_panel_field_destroy(one);
}

static void test_refusals(void **state)
{
    fixture *fx = *state;
    jt_panel_field *f = NULL;
    jt_error err;
    jt_panel_field_opts o = box_opts();
    o.hi.y = o.lo.y;
    assert_int_equal(jt_panel_field_build(fx->p, &o, &f, &err), JT_ERR_INPUT);
    assert_non_null(strstr(err.message, "min < max"));
    o = box_opts();
    o.spacing = 0;
    assert_int_equal(jt_panel_field_build(fx->p, &o, &f, &err), JT_ERR_INPUT);
    o = box_opts();
    o.spacing = 0.001;
    assert_int_equal(jt_panel_field_build(fx->p, &o, &f, &err), JT_ERR_INPUT);
    assert_non_null(strstr(err.message, "nodes"));
    assert_null(f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lattice_against_direct),
        cmocka_unit_test(test_lattice_against_lamb),
        cmocka_unit_test(test_inside),
        cmocka_unit_test(test_thread_count),
        cmocka_unit_test(test_refusals),
    };
    return cmocka_run_group_tests_name("estimate.panel_field", tests, setup, teardown);
}
