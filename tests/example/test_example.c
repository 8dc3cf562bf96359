/* The example geometry (issue 7): the ROBIN body against its reference coefficients and
 * equations, every part closed and outward, the STL files, and the tank's mass properties
 * against an independent integration of its profile. */
#include "jt_test.h"

#include "example/example_impl.h"
#include "jettison/clearance.h"
#include "jettison/example.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>

/* ---- ROBIN ---- */

static const char *const FUNCTION_NAMES[4] = {"H", "W", "Z0", "N"};

static void test_robin_table_equals_csv(void **state)
{
    (void)state;
    char path[1024];
    snprintf(path, sizeof path, "%s/robin/robin_coefficients_corrected_HSG2021.csv",
             JT_TEST_DATA_DIR);
    FILE *fp = fopen(path, "r");
    if (fp == NULL) {
        fail_msg("cannot read %s", path);
    }
    int n = 0, rows = 0;
    const robin_row *table = robin_table(&n);
    char line[512];
    bool header = false;
    while (fgets(line, sizeof line, fp) != NULL) {
        if (line[0] == '#' || line[0] == '\n') {
            continue;
        }
        if (!header) { /* component,function,x_min,... */
            header = true;
            continue;
        }
        char comp[32], fn[8];
        double v[10];
        int got = sscanf(line, "%31[^,],%7[^,],%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", comp, fn,
                         &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6], &v[7], &v[8], &v[9]);
        assert_int_equal(got, 12);
        assert_true(rows < n);
        const robin_row *r = &table[rows];
        assert_string_equal(comp, r->component == ROBIN_FUSELAGE ? "fuselage" : "pylon");
        assert_string_equal(fn, FUNCTION_NAMES[r->function]);
        /* the same decimal text on both sides: equal to the last bit */
        assert_true(v[0] == r->x_min && v[1] == r->x_max);
        for (int k = 0; k < 8; k++) {
            if (v[2 + k] != r->c[k]) {
                fail_msg("%s row %d (%s %s) C%d: table %.17g, CSV %.17g", path, rows + 1, comp, fn,
                         k + 1, r->c[k], v[2 + k]);
            }
        }
        rows++;
    }
    fclose(fp);
    assert_int_equal(rows, n);
    assert_int_equal(n, 24);
}

/* At the pointed ends H and W grow like a root of the distance from the end: the rounding of
 * x - x_end (1e-16) shows as up to 1e-8 there. */
static void assert_section(robin_component c, double x, double h, double w, double z0, double n)
{
    robin_section s;
    assert_true(robin_eval(c, x, &s));
    double tol = h == 0.0 ? 1e-7 : 1e-12;
    assert_close(s.h, h, tol);
    assert_close(s.w, w, tol);
    assert_close(s.z0, z0, 1e-12);
    assert_close(s.n, n, 1e-12);
}

static void test_robin_sanity_values(void **state)
{
    (void)state;
    /* tests/data/robin/README.md, "Sanity values" */
    for (double x = 0.4; x < 0.8; x += 0.05) {
        assert_section(ROBIN_FUSELAGE, x, 0.25, 0.25, 0.0, 5.0);
    }
    assert_section(ROBIN_FUSELAGE, 0.0, 0.0, 0.0, -0.08, 2.0);
    assert_section(ROBIN_FUSELAGE, 1.9, 0.05, 0.05, 0.04, 2.0);
    assert_section(ROBIN_FUSELAGE, 2.0, 0.0, 0.0, 0.04, 2.0);
    assert_section(ROBIN_PYLON, 0.8, 0.145, 0.166, 0.125, 5.0);
    assert_section(ROBIN_PYLON, 0.4, 0.0, 0.0, 0.125, 5.0);
    robin_section s;
    assert_true(robin_eval(ROBIN_PYLON, 1.018, &s));
    assert_close(s.h, 0.0, 1e-7);
    assert_close(s.w, 0.0, 1e-7);
    assert_false(robin_eval(ROBIN_PYLON, 0.39, &s));
    assert_false(robin_eval(ROBIN_PYLON, 1.02, &s));
    assert_false(robin_eval(ROBIN_FUSELAGE, 2.01, &s));
    assert_false(robin_eval(ROBIN_FUSELAGE, -0.01, &s));
    /* continuous across every section boundary */
    const double fb[] = {0.4, 0.8, 1.9}, pb[] = {0.8};
    for (int c = 0; c < 2; c++) {
        const double *b = c == 0 ? fb : pb;
        for (int i = 0; i < (c == 0 ? 3 : 1); i++) {
            robin_section lo, hi;
            assert_true(robin_eval((robin_component)c, b[i] - 1e-10, &lo));
            assert_true(robin_eval((robin_component)c, b[i], &hi));
            assert_close(lo.h, hi.h, 1e-6);
            assert_close(lo.w, hi.w, 1e-6);
            assert_close(lo.z0, hi.z0, 1e-6);
            assert_close(lo.n, hi.n, 1e-6);
        }
    }
}

static void test_robin_superellipse(void **state)
{
    (void)state;
    const double xs[] = {0.1, 0.3, 0.6, 1.2, 1.95};
    for (int i = 0; i < 5; i++) {
        robin_section s;
        assert_true(robin_eval(ROBIN_FUSELAGE, xs[i], &s));
        double y, z;
        robin_point(&s, 0.0, &y, &z);
        assert_close(y, 0.0, 1e-15);
        assert_close(z, s.z0 + 0.5 * s.h, 1e-15);
        robin_point(&s, 0.5 * JT_PI, &y, &z);
        assert_close(y, 0.5 * s.w, 1e-15);
        assert_close(z, s.z0, 1e-15);
        for (int k = 0; k < 37; k++) { /* on the curve |2y/W|^N + |2(z - Z0)/H|^N = 1 */
            robin_point(&s, 0.17 * k, &y, &z);
            double g = pow(fabs(2 * y / s.w), s.n) + pow(fabs(2 * (z - s.z0) / s.h), s.n);
            assert_close(g, 1.0, 1e-12);
        }
    }
    robin_section tip;
    assert_true(robin_eval(ROBIN_FUSELAGE, 0.0, &tip));
    double y, z;
    robin_point(&tip, 1.0, &y, &z); /* the 0/0 at the tip */
    assert_true(y == 0.0 && z == -0.08);
}

/* ---- the helicopter ---- */

static jt_mesh *g_heli; /* the default helicopter, built once for the group */

static double wall_seconds(void)
{
    struct timespec ts;
    timespec_get(&ts, TIME_UTC);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int heli_setup(void **state)
{
    jt_test_tmpdir_setup(state);
    jt_error err = {0};
    double t0 = wall_seconds();
    jt_status st = jt_example_helicopter(NULL, &g_heli, &err);
    double t1 = wall_seconds();
    if (st != JT_OK) {
        fprintf(stderr, "jt_example_helicopter: %s\n", err.message);
        return -1;
    }
    printf("# default helicopter: %d triangles, %d vertices, built in %.3f s\n",
           jt_mesh_triangle_count(g_heli), jt_mesh_vertex_count(g_heli), t1 - t0);
    return 0;
}

static int heli_teardown(void **state)
{
    jt_mesh_destroy(g_heli);
    return jt_test_tmpdir_teardown(state);
}

/* The volume a part's triangles enclose (positive when outward). */
static double part_volume(const jt_mesh *m, int part)
{
    const double *v = jt_mesh_vertices(m);
    const int *t = jt_mesh_triangles(m);
    double vol = 0.0;
    for (int i = 0; i < jt_mesh_triangle_count(m); i++) {
        if (jt_mesh_triangle_part(m, i) != part) {
            continue;
        }
        const double *a = v + 3 * t[3 * i], *b = v + 3 * t[3 * i + 1], *c = v + 3 * t[3 * i + 2];
        vol += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                a[2] * (b[0] * c[1] - b[1] * c[0])) / 6.0;
    }
    return vol;
}

static void assert_parts_sound(const jt_mesh *m, bool print)
{
    for (int p = 0; p < jt_mesh_part_count(m); p++) {
        const jt_mesh_part *q = jt_mesh_get_part(m, p);
        double vol = part_volume(m, p);
        if (print) {
            printf("# %-22s %7d triangles  x [%7.3f, %7.3f]  y [%7.3f, %7.3f]  z [%7.3f, %7.3f] m"
                   "  volume %.4f m3\n", q->name, q->triangles, q->bbox_min.x, q->bbox_max.x,
                   q->bbox_min.y, q->bbox_max.y, q->bbox_min.z, q->bbox_max.z, vol);
        }
        if (q->open_edges || q->misoriented_edges || q->nonmanifold_edges || q->degenerate ||
            !(vol > 0.0)) {
            fail_msg("part %s: %d open, %d misoriented, %d non-manifold edges, %d degenerate, "
                     "volume %g m3 (expected 0, 0, 0, 0, > 0)", q->name, q->open_edges,
                     q->misoriented_edges, q->nonmanifold_edges, q->degenerate, vol);
        }
    }
}

static void test_heli_parts_closed(void **state)
{
    (void)state;
    static const char *const names[] = {"fuselage", "engine_pylon", "tail_boom_end",
                                        "horizontal_stabiliser", "fin", "landing_gear",
                                        "side_pylon", "main_rotor", "tail_rotor"};
    assert_int_equal(jt_mesh_part_count(g_heli), 9);
    for (int p = 0; p < 9; p++) {
        assert_string_equal(jt_mesh_get_part(g_heli, p)->name, names[p]);
    }
    assert_parts_sound(g_heli, true);
    assert_true(jt_mesh_triangle_count(g_heli) >= 200000);
    const jt_mesh_report *r = jt_mesh_get_report(g_heli);
    printf("# helicopter box x [%.3f, %.3f] y [%.3f, %.3f] z [%.3f, %.3f] m\n", r->bbox_min.x,
           r->bbox_max.x, r->bbox_min.y, r->bbox_max.y, r->bbox_min.z, r->bbox_max.z);
    /* the ROBIN body is 15 m: nose 6 m ahead of the c.g., tail 9 m aft */
    const jt_mesh_part *fus = jt_mesh_get_part(g_heli, 0);
    assert_close(fus->bbox_max.x, 6.0, 1e-12);
    assert_close(fus->bbox_min.x, -9.0, 1e-12);
}

/* The parts hang together: each attachment point lies inside both parts it joins. */
static void test_heli_parts_attach(void **state)
{
    (void)state;
    enum { FUS, ENG, BOOM, STAB, FIN, GEAR, SIDE };
    const struct {
        int a, b;
        jt_vec3 p;
    } joins[] = {
        {FUS, ENG, {0.75, 0.0, -0.75}},      /* engine pylon on the cabin roof */
        {FUS, BOOM, {-8.6, 0.0, -0.3}},      /* the fairing over the tail cone's end */
        {BOOM, FIN, {-9.0, 0.0, -0.4}},      /* the fin's root in the fairing */
        {FUS, STAB, {-7.0, 0.0, -0.28}},     /* the stabiliser through the tail cone */
        {FUS, GEAR, {-1.8, 0.6, 0.65}},      /* main struts into the belly */
        {FUS, GEAR, {-1.8, -0.6, 0.65}},
        {FUS, GEAR, {2.2, 0.0, 0.75}},       /* nose strut */
        {FUS, SIDE, {0.5, 0.8, 0.35}},       /* the side pylon's root in the cabin wall */
        {FUS, SIDE, {-0.05, 0.8, 0.44}},
    };
    for (size_t i = 0; i < sizeof joins / sizeof joins[0]; i++) {
        for (int k = 0; k < 2; k++) {
            int part = k == 0 ? joins[i].a : joins[i].b;
            if (!jt_mesh_point_inside(g_heli, part, joins[i].p)) {
                fail_msg("(%g, %g, %g) is not inside %s", joins[i].p.x, joins[i].p.y,
                         joins[i].p.z, jt_mesh_get_part(g_heli, part)->name);
            }
        }
    }
}

static void test_heli_coarse_and_fine(void **state)
{
    (void)state;
    const double res[] = {0.1, 0.5};
    int prev = 0;
    for (int i = 0; i < 2; i++) {
        jt_example_opts o = jt_example_opts_default();
        o.resolution = res[i];
        jt_mesh *m = NULL;
        jt_error err = {0};
        assert_int_equal(jt_example_helicopter(&o, &m, &err), JT_OK);
        assert_parts_sound(m, false);
        assert_true(jt_mesh_triangle_count(m) > prev);
        assert_true(jt_mesh_triangle_count(m) < jt_mesh_triangle_count(g_heli));
        prev = jt_mesh_triangle_count(m);
        jt_mesh_destroy(m);
    }
}

static void test_bad_options(void **state)
{
    (void)state;
    const struct {
        double res, store_res, shell, fuel;
        int side;
        const char *field;
    } bad[] = {{-1, 0, 0, 0, 0, "resolution"},      {NAN, 0, 0, 0, 0, "resolution"},
               {9, 0, 0, 0, 0, "resolution"},       {0, -0.5, 0, 0, 0, "store_resolution"},
               {0, 0, -1, 0, 0, "shell_density"},   {0, 0, 0, INFINITY, 0, "fuel_density"},
               {0, 0, 0, 0, 3, "side"},             {0, 0, 0, 0, -1, "side"}};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        jt_example_opts o = {bad[i].res, bad[i].store_res, bad[i].shell, bad[i].fuel,
                             (jt_example_side)bad[i].side};
        jt_error err = {0};
        jt_mesh *m = NULL;
        jt_example_tank_props p;
        assert_int_equal(jt_example_helicopter(&o, &m, &err), JT_ERR_INPUT);
        assert_null(m);
        assert_string_equal(err.field, bad[i].field);
        assert_int_equal(jt_example_tank_mass(&o, &p, &err), JT_ERR_INPUT);
        assert_int_equal(jt_example_tank(&o, &m, &err), JT_ERR_INPUT);
        assert_int_equal(jt_example_write_meshes(jt_test_tmpdir(), &o, &err), JT_ERR_INPUT);
    }
}

/* The extent of a part's cut by the plane x = x0: z and y ranges of the edge crossings. */
typedef struct cut {
    double zmin, zmax, ymin, ymax;
    int n;
} cut;

static cut slice(const jt_mesh *m, int part, double x0)
{
    cut c = {INFINITY, -INFINITY, INFINITY, -INFINITY, 0};
    const double *v = jt_mesh_vertices(m);
    const int *t = jt_mesh_triangles(m);
    for (int i = 0; i < jt_mesh_triangle_count(m); i++) {
        if (jt_mesh_triangle_part(m, i) != part) {
            continue;
        }
        for (int e = 0; e < 3; e++) {
            const double *a = v + 3 * t[3 * i + e], *b = v + 3 * t[3 * i + (e + 1) % 3];
            if ((a[0] - x0) * (b[0] - x0) >= 0.0) {
                continue;
            }
            double s = (x0 - a[0]) / (b[0] - a[0]);
            double y = a[1] + s * (b[1] - a[1]), z = a[2] + s * (b[2] - a[2]);
            c.zmin = fmin(c.zmin, z);
            c.zmax = fmax(c.zmax, z);
            c.ymin = fmin(c.ymin, y);
            c.ymax = fmax(c.ymax, y);
            c.n++;
        }
    }
    return c;
}

static void test_robin_mesh_sections(void **state)
{
    (void)state;
    const struct {
        robin_component comp;
        int part;
        double x;
    } cuts[] = {{ROBIN_FUSELAGE, 0, 0.05}, {ROBIN_FUSELAGE, 0, 0.2},  {ROBIN_FUSELAGE, 0, 0.55},
                {ROBIN_FUSELAGE, 0, 1.0},  {ROBIN_FUSELAGE, 0, 1.45}, {ROBIN_FUSELAGE, 0, 1.85},
                {ROBIN_FUSELAGE, 0, 1.97}, {ROBIN_PYLON, 1, 0.5},     {ROBIN_PYLON, 1, 0.77},
                {ROBIN_PYLON, 1, 0.95}};
    /* 1 mm at full scale: the stations are ~0.1 m apart, the sections' curvature along x small */
    const double tol = 1e-3 / ROBIN_SCALE;
    for (size_t i = 0; i < sizeof cuts / sizeof cuts[0]; i++) {
        robin_section s;
        assert_true(robin_eval(cuts[i].comp, cuts[i].x, &s));
        cut c = slice(g_heli, cuts[i].part, ROBIN_SCALE * (ROBIN_X_CG - cuts[i].x));
        assert_true(c.n > 16);
        double h = (c.zmax - c.zmin) / ROBIN_SCALE, w = (c.ymax - c.ymin) / ROBIN_SCALE;
        double z0 = -0.5 * (c.zmax + c.zmin) / ROBIN_SCALE; /* ROBIN z is up */
        printf("# %s x = %.3f: H %.6f (%.6f), W %.6f (%.6f), Z0 %.6f (%.6f)\n",
               cuts[i].comp == ROBIN_FUSELAGE ? "fuselage" : "pylon", cuts[i].x, h, s.h, w, s.w,
               z0, s.z0);
        assert_close(h, s.h, tol);
        assert_close(w, s.w, tol);
        assert_close(z0, s.z0, tol);
    }
}

static void test_mount_under_pylon(void **state)
{
    (void)state;
    jt_vec3 mp = jt_example_mount_position_heli();
    const jt_mesh_part *pyl = jt_mesh_get_part(g_heli, 6);
    const double r = 0.5 * JT_EXAMPLE_TANK_DIAMETER;
    assert_string_equal(pyl->name, "side_pylon");
    assert_close(mp.z - r - pyl->bbox_max.z, 0.01, 1e-12); /* 10 mm under its lower face */
    assert_true(mp.y - r > pyl->bbox_min.y && mp.y + r < pyl->bbox_max.y);
    assert_true(mp.x > pyl->bbox_min.x && mp.x < pyl->bbox_max.x);
    /* the hung tank clears the fuselage: the fuselage's cut through the tank's axis ends
     * inboard of the tank */
    cut c = slice(g_heli, 0, mp.x);
    assert_true(c.ymax < mp.y - r);
    /* the tank hung there: 10 mm from the pylon, well clear of every other part */
    jt_mesh *tank = NULL;
    jt_error err = {0};
    assert_int_equal(jt_example_tank(NULL, &tank, &err), JT_OK);
    jt_pose pose = jt_pose_make(mp, jt_quat_identity());
    bool skip[9] = {false};
    for (int k = 0; k < 2; k++) {
        for (int p = 0; p < 9; p++) {
            skip[p] = (p == 6) != (k == 1); /* k = 0: all but the pylon; 1: the pylon only */
        }
        jt_clear_opts o = jt_clear_opts_default();
        o.skip_a = skip;
        jt_clear_result res;
        assert_int_equal(jt_clear_query(g_heli, tank, &pose, &o, &res, &err), JT_OK);
        printf("# tank at the mount: %.4f m from %s\n", res.distance,
               jt_mesh_get_part(g_heli, res.part_a)->name);
        if (k == 0) {
            assert_true(res.distance > 0.2);
        } else {
            assert_close(res.distance, 0.01, 1e-9);
        }
    }
    jt_mesh_destroy(tank);
}

/* ---- STL files ---- */

static bool file_exists(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (fp != NULL) {
        fclose(fp);
    }
    return fp != NULL;
}

static void test_write_meshes(void **state)
{
    (void)state;
    jt_example_opts o = jt_example_opts_default();
    o.resolution = 0.5; /* the writer, not the resolution, is under test */
    jt_error err = {0};
    char dir[1024];
    jt_test_tmpdir_path(dir, sizeof dir, "meshes");
    char cmd[1100];
    snprintf(cmd, sizeof cmd, "mkdir -p '%s'", dir);
    assert_int_equal(system(cmd), 0);
    if (jt_example_write_meshes(dir, &o, &err) != JT_OK) {
        fail_msg("%s: %s", err.path, err.message);
    }
    jt_mesh *heli = NULL, *tank = NULL;
    assert_int_equal(jt_example_helicopter(&o, &heli, &err), JT_OK);
    assert_int_equal(jt_example_tank(&o, &tank, &err), JT_OK);
    const jt_mesh *ms[2] = {heli, tank};
    for (int k = 0; k < 2; k++) {
        for (int p = 0; p < jt_mesh_part_count(ms[k]); p++) {
            const jt_mesh_part *q = jt_mesh_get_part(ms[k], p);
            char path[1200];
            snprintf(path, sizeof path, "%s/%s.stl", dir, q->name);
            size_t len = 0;
            free(jt_test_read_bytes(path, &len));
            assert_int_equal(len, 84 + 50 * (size_t)q->triangles);
            jt_mesh *back = NULL;
            if (jt_mesh_load(path, NULL, &back, &err) != JT_OK) {
                fail_msg("%s: %s", path, err.message);
            }
            const jt_mesh_report *r = jt_mesh_get_report(back);
            assert_int_equal(r->triangles, q->triangles);
            assert_int_equal(r->open_edges + r->misoriented_edges + r->nonmanifold_edges, 0);
            assert_close(r->bbox_max.x, q->bbox_max.x, 1e-5);
            assert_close(r->bbox_min.z, q->bbox_min.z, 1e-5);
            jt_mesh_destroy(back);
        }
    }
    char one[1200];
    snprintf(one, sizeof one, "%s/one.stl", dir);
    assert_int_equal(jt_example_write_stl(tank, 1, one, &err), JT_ERR_USAGE);
    assert_false(file_exists(one));
    jt_mesh_destroy(heli);
    jt_mesh_destroy(tank);
    /* a missing folder is an error that names it */
    char missing[1200];
    snprintf(missing, sizeof missing, "%s/none", dir);
    assert_int_equal(jt_example_write_meshes(missing, &o, &err), JT_ERR_IO);
    assert_string_equal(err.path, missing);
}

/* ---- the tank ---- */

/* An independent profile: tangent ogive r(s) = sqrt(rho^2 - (l - s)^2) - (rho - R) from the tip,
 * its slope, and the integrals of the smooth tank by Simpson's rule per segment. */
typedef struct profile_integrals {
    double vol, vol_d, vol_ixx, vol_r2;     /* int pi r^2, pi r^2 d, pi r^4 / 2, pi r^4 / 4 */
    double vol_d2;                          /* int pi r^2 d^2 */
    double area, area_d, area_r2, area_d2;  /* int 2 pi r ds, .. d, .. r^2, .. d^2 */
} profile_integrals;

static void ogive_at(double s, double l, double *r, double *slope)
{
    const double R = 0.5 * JT_EXAMPLE_TANK_DIAMETER, rho = (R * R + l * l) / (2 * R);
    double u = l - s, q = sqrt(rho * rho - u * u);
    *r = q - (rho - R);
    *slope = u / q;
}

static void profile_at(double d, double *r, double *slope)
{
    const double ln = JT_EXAMPLE_TANK_NOSE, lc = JT_EXAMPLE_TANK_CYLINDER;
    const double lt = JT_EXAMPLE_TANK_TAIL;
    if (d <= ln) {
        ogive_at(d, ln, r, slope);
    } else if (d <= ln + lc) {
        *r = 0.5 * JT_EXAMPLE_TANK_DIAMETER;
        *slope = 0.0;
    } else {
        ogive_at(ln + lc + lt - d, lt, r, slope);
    }
}

static profile_integrals integrate_profile(void)
{
    const double seg[3] = {JT_EXAMPLE_TANK_NOSE, JT_EXAMPLE_TANK_CYLINDER, JT_EXAMPLE_TANK_TAIL};
    profile_integrals q = {0};
    double start = 0.0;
    const int n = 4000; /* even */
    for (int s = 0; s < 3; s++) {
        double h = seg[s] / n;
        for (int k = 0; k <= n; k++) {
            double w = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
            double d = start + h * k, r, sl;
            profile_at(fmin(d, start + seg[s] * (1 - 1e-15)), &r, &sl);
            w *= h / 3.0;
            double ds = sqrt(1 + sl * sl);
            q.vol += w * JT_PI * r * r;
            q.vol_d += w * JT_PI * r * r * d;
            q.vol_d2 += w * JT_PI * r * r * d * d;
            q.vol_ixx += w * JT_PI * r * r * r * r / 2;
            q.vol_r2 += w * JT_PI * r * r * r * r / 4;
            q.area += w * 2 * JT_PI * r * ds;
            q.area_d += w * 2 * JT_PI * r * ds * d;
            q.area_d2 += w * 2 * JT_PI * r * ds * d * d;
            q.area_r2 += w * 2 * JT_PI * r * ds * r * r;
        }
        start += seg[s];
    }
    return q;
}

typedef struct tank_errors {
    double e[8]; /* relative: volume, area, fuel Ixx, Iyy, shell Ixx, Iyy, full Ixx, Iyy */
} tank_errors;

static double rel(double a, double b) { return fabs(a - b) / fabs(b); }

static tank_errors tank_check(double res, bool print)
{
    jt_example_opts o = jt_example_opts_default();
    o.store_resolution = res;
    jt_example_tank_props p;
    jt_error err = {0};
    assert_int_equal(jt_example_tank_mass(&o, &p, &err), JT_OK);
    profile_integrals q = integrate_profile();
    const double rho = o.fuel_density, sig = o.shell_density;
    /* reference values from the profile; d is the distance aft of the nose tip */
    double dc_f = q.vol_d / q.vol, dc_s = q.area_d / q.area;
    double mf = rho * q.vol, msh = sig * q.area, mt = mf + msh;
    double dc_t = (mf * dc_f + msh * dc_s) / mt;
    double f_ixx = rho * q.vol_ixx, f_iyy = rho * (q.vol_r2 + q.vol_d2 - q.vol * dc_f * dc_f);
    double s_ixx = sig * q.area_r2;
    double s_iyy = sig * (0.5 * q.area_r2 + q.area_d2 - q.area * dc_s * dc_s);
    double t_iyy = f_iyy + s_iyy + mf * (dc_f - dc_t) * (dc_f - dc_t) +
                   msh * (dc_s - dc_t) * (dc_s - dc_t);
    if (print) {
        printf("# tank (resolution %g): volume %.5f m3 (%.5f), area %.5f m2 (%.5f)\n", res,
               p.volume, q.vol, p.area, q.area);
        printf("#   empty %.2f kg, c.g. x %.4f m, Ixx %.3f Iyy %.3f Izz %.3f kg m2\n",
               p.empty.mass, p.empty.cg.x, p.empty.inertia.m[0][0], p.empty.inertia.m[1][1],
               p.empty.inertia.m[2][2]);
        printf("#   full  %.2f kg, c.g. x %.4f m, Ixx %.3f Iyy %.3f Izz %.3f kg m2; nose at x = "
               "%.4f m, %.4f m aft of the nose\n", p.full.mass, p.full.cg.x,
               p.full.inertia.m[0][0], p.full.inertia.m[1][1], p.full.inertia.m[2][2],
               p.nose_x_store, dc_t);
    }
    /* store axes: the full tank's c.g. at the origin, the nose at +x */
    assert_close(p.full.cg.x, 0.0, 1e-12);
    assert_close(p.full.cg.y, 0.0, 1e-12);
    assert_close(p.full.cg.z, 0.0, 1e-12);
    assert_close(p.length, 3.0, 1e-15);
    assert_close(p.fuel.cg.x, p.nose_x_store - dc_f, 2e-4);
    assert_close(p.shell.cg.x, p.nose_x_store - dc_s, 2e-4);
    assert_close(p.nose_x_store, dc_t, 2e-4);
    assert_close(p.empty.mass, p.shell.mass, 0.0);
    assert_close(p.full.mass, p.shell.mass + p.fuel.mass, 1e-12);
    assert_close(p.shell.mass, sig * p.area, 1e-12);
    assert_close(p.fuel.mass, rho * p.volume, 1e-12);
    /* axisymmetric: Iyy = Izz, no products */
    const jt_example_mass *all[3] = {&p.shell, &p.fuel, &p.full};
    for (int k = 0; k < 3; k++) {
        const jt_mat3 *in = &all[k]->inertia;
        assert_close(in->m[1][1], in->m[2][2], 1e-9 * in->m[1][1]);
        assert_close(in->m[0][1], 0.0, 1e-9 * in->m[1][1]);
        assert_close(in->m[0][2], 0.0, 1e-9 * in->m[1][1]);
        assert_close(in->m[1][2], 0.0, 1e-9 * in->m[1][1]);
    }
    tank_errors e = {{rel(p.volume, q.vol), rel(p.area, q.area),
                      rel(p.fuel.inertia.m[0][0], f_ixx), rel(p.fuel.inertia.m[1][1], f_iyy),
                      rel(p.shell.inertia.m[0][0], s_ixx), rel(p.shell.inertia.m[1][1], s_iyy),
                      rel(p.full.inertia.m[0][0], f_ixx + s_ixx),
                      rel(p.full.inertia.m[1][1], t_iyy)}};
    return e;
}

static void test_tank_mass_properties(void **state)
{
    (void)state;
    static const char *const what[8] = {"volume", "area", "fuel Ixx", "fuel Iyy", "shell Ixx",
                                        "shell Iyy", "full Ixx", "full Iyy"};
    tank_errors e1 = tank_check(1.0, true), e2 = tank_check(2.0, true);
    for (int k = 0; k < 8; k++) {
        printf("# %-9s relative error %.2e (resolution 1), %.2e (2): ratio %.2f\n", what[k],
               e1.e[k], e2.e[k], e1.e[k] / e2.e[k]);
        /* the inscribed polygon of 128 sides loses (2 pi / 128)^2 / 6 = 4e-4 of a section's
         * area; second order: doubling the resolution divides the error by about 4 */
        assert_true(e1.e[k] < 2e-3);
        assert_true(e2.e[k] < e1.e[k] / 3.0);
    }
}

static void test_tank_mesh(void **state)
{
    (void)state;
    jt_mesh *m = NULL;
    jt_error err = {0};
    assert_int_equal(jt_example_tank(NULL, &m, &err), JT_OK);
    assert_int_equal(jt_mesh_part_count(m), 1);
    assert_string_equal(jt_mesh_get_part(m, 0)->name, "tank");
    assert_parts_sound(m, true);
    jt_example_tank_props p;
    assert_int_equal(jt_example_tank_mass(NULL, &p, &err), JT_OK);
    const jt_mesh_part *q = jt_mesh_get_part(m, 0);
    assert_close(q->bbox_max.x, p.nose_x_store, 1e-12);
    assert_close(q->bbox_max.x - q->bbox_min.x, 3.0, 1e-12);
    assert_close(q->bbox_max.y, 0.25, 1e-12);
    /* the mesh's own solid agrees with the props: the same mesh */
    jt_solid_props s;
    assert_int_equal(jt_mesh_mass_props(m, 0.0, 800.0, NULL, &s, &err), JT_OK);
    assert_close(s.volume, p.volume, 1e-12);
    assert_int_equal(s.flipped_parts, 0);
    jt_mesh_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_robin_table_equals_csv),
        cmocka_unit_test(test_robin_sanity_values),
        cmocka_unit_test(test_robin_superellipse),
        cmocka_unit_test(test_heli_parts_closed),
        cmocka_unit_test(test_heli_parts_attach),
        cmocka_unit_test(test_heli_coarse_and_fine),
        cmocka_unit_test(test_bad_options),
        cmocka_unit_test(test_robin_mesh_sections),
        cmocka_unit_test(test_mount_under_pylon),
        cmocka_unit_test(test_write_meshes),
        cmocka_unit_test(test_tank_mass_properties),
        cmocka_unit_test(test_tank_mesh),
    };
    return cmocka_run_group_tests(tests, heli_setup, heli_teardown);
}
