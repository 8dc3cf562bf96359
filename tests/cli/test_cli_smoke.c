/* One run of every jettison command on small inputs, through the real program. In the valgrind
 * pass each of these runs under memcheck (JT_MEMCHECK_CLI in tests/CMakeLists.txt): this is the
 * program's memory check, so the inputs are kept small (a unit-cube helicopter, a one-second
 * drop, two flight states) while every stage's code runs: polar build and lookup, trim, drop,
 * mesh import and mass properties, clearance, the envelope run and its export, plot, view and
 * render. Each step asserts its exit status and the files it must write. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <cmocka.h>

#include "jt_test.h"

#include "jettison/clearance.h"
#include "jettison/drop.h"
#include "jettison/helicopter.h"
#include "jettison/run_data.h"
#include "jettison/units.h"

#include <math.h>

static char dir[256];

static bool exists(const char *name)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    struct stat st;
    return stat(path, &st) == 0 && st.st_size > 0;
}

static void in_dir(char *out, size_t size, const char *name)
{
    snprintf(out, size, "%s/%s", dir, name);
}

/* The tank-drop example's case, with absolute paths, a one-second drop, unit cubes as meshes
 * and an envelope of two states, as name; store_extra goes below the store's polar. */
static void write_case_rotor(const char *name, const char *store_extra, const char *rotor)
{
    char *text = jt_test_read_file(JT_EXAMPLES_DIR "/tank-drop/case.yaml");
    assert_non_null(text);
    jt_test_strip_envelope(text);
    char *clear = strstr(text, "\nclearance:");
    assert_non_null(clear);
    clear[1] = '\0';
    char *a = jt_test_replace_all(text, "../../data/", JT_TESTS_DIR "/../data/");
    char *b0 = jt_test_replace_all(a, "duration: 3 s", "duration: 1 s");
    char polar_line[256];
    snprintf(polar_line, sizeof polar_line, "  polar: tank.h5%s", store_extra);
    char *b = jt_test_replace_all(b0, "  polar: tank.h5", polar_line);
    free(b0);
    char extra[2048];
    snprintf(extra, sizeof extra,
             "clearance:\n"
             "  helicopter:\n"
             "    - {file: %s/meshes/cube_ascii.stl, name: fuselage}\n"
             "    - {file: %s/meshes/cube_binary.stl, name: pylon, origin: [0 m, 1.2 m, 0.15 m]}\n"
             "%s"
             "  store: {file: %s/meshes/cube_binary.stl, scale: 0.5}\n"
             "  margin: 0.05 m\n"
             "  mount: {part: pylon}\n"
             "  history: true\n"
             "envelope:\n"
             "  units: {V: kt, R: ft/min, S: deg, T: ISA, A: ft}\n"
             "  series:\n"
             "    - name: smoke\n"
             "      V: [60, 100]\n"
             "      R: [0]\n"
             "      S: [0]\n"
             "      T: [ISA+15]\n"
             "      A: [1000]\n",
             JT_TEST_DATA_DIR, JT_TEST_DATA_DIR, rotor, JT_TEST_DATA_DIR);
    jt_test_write_in(dir, name, b, extra, NULL, 0);
    free(b);
    free(a);
    free(text);
}

static void test_version_and_help(void **state)
{
    (void)state;
    jt_test_run_ok((const char *const[]){JT_CLI_PATH, "--version", NULL});
    jt_test_run_ok((const char *const[]){JT_CLI_PATH, "--help", NULL});
    char *err = NULL;
    int code = jt_test_run((const char *const[]){JT_CLI_PATH, "no-such-command", NULL}, NULL,
                           &err);
    assert_int_equal(code, 2);
    free(err);
}

static void test_polar(void **state)
{
    (void)state;
    char polar[512];
    in_dir(polar, sizeof polar, "tank.h5");
    jt_test_run_ok((const char *const[]){JT_CLI_PATH, "polar", "build",
                                         JT_EXAMPLES_DIR "/tank/polar.yaml", "-o", polar, NULL});
    assert_true(exists("tank.h5"));
    char *out = NULL;
    int code = jt_test_run((const char *const[]){JT_CLI_PATH, "polar", "lookup", polar, "--alpha",
                                                 "10", "--beta", "5", NULL},
                           &out, NULL);
    assert_int_equal(code, 0);
    assert_non_null(out);
    assert_true(strlen(out) > 0);
    free(out);
}

static void write_case(const char *name, const char *store_extra)
{
    write_case_rotor(name, store_extra, "");
}

static void test_trim_and_drop(void **state)
{
    (void)state;
    char case_path[512], csv[512], h5[512];
    in_dir(case_path, sizeof case_path, "case.yaml");
    in_dir(csv, sizeof csv, "drop.csv");
    in_dir(h5, sizeof h5, "drop.h5");
    char *err = NULL, *out = NULL;
    assert_int_equal(jt_test_run((const char *const[]){JT_CLI_PATH, "trim", case_path, "--V",
                                                       "80kt", "--R", "500ft/min", "--json", NULL},
                                 &out, &err),
                     0);
    /* trimmed as the run trims it: the Puma's 5805 kg carrying the case's 300 kg store */
    assert_close(jt_test_json_number(out, "mass_kg"), 5805 + 300, 1e-9);
    assert_close(jt_test_json_number(out, "stores"), 1, 0);
    free(out);
    /* the single-state commands say so too: the Puma's data is named out of the folder */
    assert_non_null(err);
    assert_non_null(strstr(err, "case.yaml:8: helicopter.data: '"));
    assert_non_null(strstr(err, "puma.yaml' is outside the case's folder"));
    free(err);
    jt_test_run_ok((const char *const[]){JT_CLI_PATH, "drop", case_path, "--V", "80kt", "--R",
                                         "500ft/min", "-o", csv, NULL});
    jt_test_run_ok((const char *const[]){JT_CLI_PATH, "drop", case_path, "--V", "80kt", "-o", h5,
                                         NULL});
    assert_true(exists("drop.csv"));
    assert_true(exists("drop.h5"));
    jt_test_run_ok((const char *const[]){JT_CLI_PATH, "clear", case_path, h5, NULL});
}

static void test_mesh_info(void **state)
{
    (void)state;
    jt_test_run_ok((const char *const[]){JT_CLI_PATH, "mesh", "info",
                                         JT_TEST_DATA_DIR "/meshes/cube_binary.stl", "--mass",
                                         "10kg", "--json", NULL});
    jt_test_run_ok((const char *const[]){JT_CLI_PATH, "mesh", "info",
                                         JT_TEST_DATA_DIR "/meshes/groups.obj", NULL});
}

static void test_envelope_and_views(void **state)
{
    (void)state;
    char case_path[512], run[512], csv[512], glb[512], plots[512];
    in_dir(case_path, sizeof case_path, "case.yaml");
    in_dir(run, sizeof run, "run");
    in_dir(csv, sizeof csv, "export.csv");
    in_dir(glb, sizeof glb, "state.glb");
    in_dir(plots, sizeof plots, "plots");
    jt_test_run_ok((const char *const[]){JT_CLI_PATH, "plan", case_path, NULL});
    jt_test_run_ok((const char *const[]){JT_CLI_PATH, "run", case_path, "-o", run, "-q", "-j", "2",
                                         NULL});
    char summary[512];
    in_dir(summary, sizeof summary, "run/summary-smoke.csv");
    char *text = jt_test_read_file(summary);
    assert_non_null(text);
    int rows = 0;
    for (const char *p = text; (p = strchr(p, '\n')) != NULL; p++) {
        rows++;
    }
    assert_int_equal(rows, 3); /* the header and the two states */
    assert_null(strstr(text, "failed"));
    /* the tank's 40 CFD cases lie within 30 deg of the inflow its drop meets */
    assert_non_null(strstr(strstr(text, ",covered,") + 1, ",covered,"));
    assert_null(strstr(text, "extrapolated"));
    free(text);
    jt_test_run_ok((const char *const[]){JT_CLI_PATH, "export", run, "-o", csv, NULL});
    assert_true(exists("export.csv"));
    jt_test_run_ok((const char *const[]){JT_CLI_PATH, "view", run, "--state", "1", "-o", glb,
                                         NULL});
    assert_true(exists("state.glb"));
    jt_test_run_ok((const char *const[]){JT_CLI_PATH, "plot", run, "-o", plots, "--format", "png",
                                         NULL});
    jt_test_run_ok((const char *const[]){JT_CLI_PATH, "plot", run, "--state", "0", "-o", plots,
                                         "--format", "svg", NULL});
    jt_test_run_ok((const char *const[]){JT_CLI_PATH, "render", run, "--state", "0", "--camera",
                                         JT_EXAMPLES_DIR "/tank-drop/camera.yaml", "--times",
                                         "0,0.2", NULL});
    assert_true(exists("run/renders/smoke-state-0-t0.000.png") ||
                exists("run/renders/smoke-state-0-t0.png"));
}

/* Whether what comes in the JSON object that entry is in, before its closing brace. */
static bool in_entry(const char *entry, const char *what)
{
    const char *at = strstr(entry, what), *end = strchr(entry, '}');
    return at != NULL && end != NULL && at < end;
}

/* The case names the Puma's data by an absolute path out of its folder, and its polar beside
 * it: plan says so for the one, not the other, and run.json records both. */
static void test_inputs_outside_case_folder(void **state)
{
    (void)state;
    char case_path[512], run_json[512];
    in_dir(case_path, sizeof case_path, "case.yaml");
    in_dir(run_json, sizeof run_json, "run/run.json");
    char *err = NULL;
    assert_int_equal(jt_test_run((const char *const[]){JT_CLI_PATH, "plan", case_path, NULL},
                                 NULL, &err),
                     0);
    assert_non_null(err);
    assert_non_null(strstr(err, "case.yaml:8: helicopter.data: '"));
    assert_non_null(strstr(err, "puma.yaml' is outside the case's folder"));
    assert_null(strstr(err, "tank.h5' is outside"));
    free(err);
    char *json = jt_test_read_file(run_json);
    assert_non_null(json);
    const char *puma = strstr(json, "puma.yaml\", \"sha256\"");
    const char *tank = strstr(json, "tank.h5\", \"sha256\"");
    assert_non_null(puma);
    assert_non_null(tank);
    assert_true(in_entry(puma, "\"outside_case_folder\": true"));
    assert_true(in_entry(tank, "\"outside_case_folder\": false"));
    free(json);
}

/* A limit below the inflow's distance from the tank's CFD cases (about 15 deg): drop, plan and
 * run say so, the summary marks both states and run.json counts them. The limit only judges
 * the flights: run first with the default, then with the low limit, and the second run finds
 * every result done. Under memcheck it is skipped: the commands above already run the same
 * check there, and four more flights of the envelope would add a minute to that pass. */
static void test_inflow_beyond_the_cfd_data(void **state)
{
    (void)state;
    if (getenv("JT_TEST_CLI_VALGRIND") != NULL) {
        skip();
    }
    char case_path[512], run[512], summary[512], run_json[512];
    in_dir(case_path, sizeof case_path, "strict.yaml");
    in_dir(run, sizeof run, "strict-run");
    in_dir(summary, sizeof summary, "strict-run/summary-smoke.csv");
    in_dir(run_json, sizeof run_json, "strict-run/run.json");
    write_case("strict.yaml", "");
    jt_test_run_ok((const char *const[]){JT_CLI_PATH, "run", case_path, "-o", run, "-q", NULL});
    char *text = jt_test_read_file(summary);
    assert_null(strstr(text, "extrapolated"));
    free(text);

    write_case("strict.yaml", "\n  polar_coverage_warning: 5 deg");
    char *out = NULL, *err = NULL;
    assert_int_equal(jt_test_run((const char *const[]){JT_CLI_PATH, "drop", case_path, "--V",
                                                       "80kt", NULL}, &out, &err), 0);
    assert_non_null(strstr(err, "strict.yaml:12: store.polar: the store meets the inflow alpha"));
    assert_non_null(strstr(err, "store.polar_coverage_warning is 5 deg"));
    assert_non_null(strstr(out, "inflow met after the release: at most"));
    free(out);
    free(err);
    assert_int_equal(jt_test_run((const char *const[]){JT_CLI_PATH, "plan", case_path, NULL},
                                 &out, &err), 0);
    assert_non_null(strstr(err, "store.polar: series smoke, 2 of 2 corners; the worst, V "));
    assert_non_null(strstr(out, "2 corner flights met inflow far from the polars' CFD samples"));
    free(out);
    free(err);
    assert_int_equal(jt_test_run((const char *const[]){JT_CLI_PATH, "run", case_path, "-o", run,
                                                       "-q", NULL}, &out, &err), 0);
    assert_non_null(strstr(out, "simulated 0 (2 found done), cleared 0 (2 found done)"));
    assert_non_null(strstr(err, "warning: 2 states met inflow further from the CFD samples"));
    free(out);
    free(err);
    text = jt_test_read_file(summary);
    assert_non_null(text);
    assert_non_null(strstr(strstr(text, ",extrapolated,") + 1, ",extrapolated,"));
    free(text);
    char *json = jt_test_read_file(run_json);
    assert_non_null(strstr(json, "\"pending\": 0, \"extrapolated\": 2,"));
    free(json);
}

/* The main_rotor part's figure in clear's JSON. */
static double rotor_min_distance(const char *json)
{
    const char *at = strstr(json, "{\"part\": \"main_rotor\"");
    assert_non_null(at);
    return jt_test_json_number(at, "min_distance_m");
}

/* `jettison clear` on a drop file cones and tilts the main rotor by the flapping the file holds,
 * as `jettison run` does (clearance.main_rotor). Oracle: the library's own steps on the same
 * inputs (the file's flapping over its samples, jt_rotor_part_mesh with the Puma's rotor, the
 * rotor part checked on its own), and the figure differs from the rotor as meshed. */
static void test_clear_flapped_rotor(void **state)
{
    (void)state;
    const char *rotor_part = "    - {file: " JT_TEST_DATA_DIR "/meshes/cube_binary.stl, name: "
                             "main_rotor, origin: [-0.0375 m, 0 m, -2.157 m], scale: 3}\n";
    char flat_rotor[1024];
    snprintf(flat_rotor, sizeof flat_rotor, "%s", rotor_part);
    write_case_rotor("flat.yaml", "", flat_rotor);
    char flapped[1024];
    snprintf(flapped, sizeof flapped, "%s  main_rotor: {part: main_rotor}\n", rotor_part);
    write_case_rotor("rotor.yaml", "", flapped);
    char flat_case[512], rotor_case[512], h5[512];
    in_dir(flat_case, sizeof flat_case, "flat.yaml");
    in_dir(rotor_case, sizeof rotor_case, "rotor.yaml");
    in_dir(h5, sizeof h5, "rotor-drop.h5");
    jt_test_run_ok((const char *const[]){JT_CLI_PATH, "drop", rotor_case, "--V", "100kt", "-o",
                                         h5, NULL});
    jt_test_output flat = jt_test_run_output(
        (const char *const[]){JT_CLI_PATH, "clear", flat_case, h5, "--json", NULL});
    jt_test_output cone = jt_test_run_output(
        (const char *const[]){JT_CLI_PATH, "clear", rotor_case, h5, "--json", NULL});
    if (flat.code != 0 || cone.code != 0) {
        printf("# %s\n# %s\n", flat.err, cone.err);
    }
    assert_int_equal(flat.code, 0);
    assert_int_equal(cone.code, 0);
    double d_flat = rotor_min_distance(flat.out), d_cone = rotor_min_distance(cone.out);
    /* the library's steps */
    jt_units *u = NULL;
    jt_error err = {0};
    assert_int_equal(jt_units_create(&u, &err), JT_OK);
    jt_drop_case *dc = NULL;
    jt_clear_case *cc = NULL;
    assert_int_equal(jt_drop_case_load(rotor_case, u, &dc, &err), JT_OK);
    assert_int_equal(jt_clear_case_load(rotor_case, NULL, u, NULL, &cc, &err), JT_OK);
    double(*beta)[3] = NULL;
    int n = 0;
    assert_int_equal(jt_drop_read_flapping(h5, &beta, &n, &err), JT_OK);
    const jt_heli *h = &jt_drop_helicopter(dc)->heli;
    const jt_clear_rotor *cr = jt_clear_case_rotor(cc);
    jt_rotor_geom g = {.hub_heli = h->main.hub_heli,
                       .shaft_tilt = h->main.shaft_tilt,
                       .direction = h->main.direction,
                       .radius = h->main.radius,
                       .hinge_offset = cr->hinge_offset,
                       .thickness = cr->thickness};
    jt_flap_range range;
    jt_flap_range_init(&range);
    for (int k = 0; k < n; k++) {
        assert_int_equal(jt_flap_range_add(&range, beta[k], &err), JT_OK);
    }
    const jt_mesh *heli = jt_clear_case_helicopter(cc);
    int part = cr->part;
    jt_mesh *rotor = NULL;
    assert_int_equal(jt_rotor_part_mesh(heli, part, &g, &range, beta[0], false, &rotor, &err),
                     JT_OK);
    jt_rel_motion motion;
    jt_drop_separation sep;
    assert_int_equal(jt_drop_read_motion(h5, &motion, &sep, &err), JT_OK);
    jt_mass_props store = jt_drop_store_mass(dc);
    jt_clear_traj_opts o = jt_clear_case_opts(cc, &store, 0, sep.reached ? sep.t : INFINITY);
    o.skip_a = NULL;
    o.mount_part = -1;
    jt_clear_traj_result r = {0};
    assert_int_equal(jt_clear_trajectory(rotor, jt_clear_case_store(cc), &motion, &o, &r, &err),
                     JT_OK);
    printf("# main rotor at 100 kt: coning %.2f deg; closest %.6f m flapped (the library's own "
           "%.6f m), %.6f m as meshed\n",
           beta[0][0] / JT_DEG, d_cone, r.parts[0].min.distance, d_flat);
    assert_close(d_cone, r.parts[0].min.distance, 1e-9);
    assert_true(fabs(d_cone - d_flat) > 1e-3);
    jt_clear_traj_result_free(&r);
    /* the run's views see the state's helicopter as its check did: the rotor part flapped over
       the stored flight's flapping, vertex for vertex */
    char run[512];
    in_dir(run, sizeof run, "rotor-run");
    jt_test_run_ok((const char *const[]){JT_CLI_PATH, "run", rotor_case, "-o", run, "-q", NULL});
    jt_run_data *d = jt_test_open_run(run, true);
    jt_run_traj tr = {0};
    assert_int_equal(jt_run_data_trajectory(d, 0, 1, &tr, &err), JT_OK);
    jt_mesh *seen = NULL, *part_mesh = NULL;
    assert_int_equal(jt_run_data_state_helicopter(d, 0, &tr, &seen, &err), JT_OK);
    assert_non_null(seen);
    jt_flap_range_init(&range);
    for (int k = 0; k < tr.n; k++) {
        assert_int_equal(jt_flap_range_add(&range, tr.flapping[k], &err), JT_OK);
    }
    assert_int_equal(jt_rotor_part_mesh(heli, part, &g, &range, tr.flapping[0], false, &part_mesh,
                                        &err),
                     JT_OK);
    /* the replaced part's triangles come last (jt_mesh_replace_part) */
    int nt = jt_mesh_triangle_count(part_mesh), first = jt_mesh_triangle_count(seen) - nt;
    double moved = 0;
    for (int i = 0; i < nt; i++) {
        for (int c = 0; c < 3; c++) {
            jt_vec3 a = jt_mesh_vertex(seen, jt_mesh_triangles(seen)[3 * (first + i) + c]);
            jt_vec3 b = jt_mesh_vertex(part_mesh, jt_mesh_triangles(part_mesh)[3 * i + c]);
            jt_vec3 base = jt_mesh_vertex(heli, jt_mesh_triangles(heli)[3 * (first + i) + c]);
            assert_true(jt_vec3_dist(a, b) == 0);
            moved = fmax(moved, jt_vec3_dist(a, base));
        }
    }
    printf("# the run's view of state 1: its rotor's vertices moved up to %.3f m\n", moved);
    assert_true(moved > 1e-3);
    jt_mesh_destroy(part_mesh);
    jt_mesh_destroy(seen);
    jt_run_traj_free(&tr);
    jt_run_data_close(d);
    jt_rel_motion_free(&motion);
    jt_mesh_destroy(rotor);
    free(beta);
    jt_clear_case_destroy(cc);
    jt_drop_case_destroy(dc);
    jt_units_destroy(u);
    jt_test_output_free(&flat);
    jt_test_output_free(&cone);
}

static int setup(void **state)
{
    (void)state;
    jt_test_mkdtemp(dir, sizeof dir);
    write_case("case.yaml", "");
    /* the case names its polar beside it: tank.h5 */
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    jt_test_rmtree(dir);
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_version_and_help), cmocka_unit_test(test_polar),
        cmocka_unit_test(test_trim_and_drop),    cmocka_unit_test(test_mesh_info),
        cmocka_unit_test(test_envelope_and_views), cmocka_unit_test(test_inputs_outside_case_folder),
        cmocka_unit_test(test_inflow_beyond_the_cfd_data),
        cmocka_unit_test(test_clear_flapped_rotor),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
