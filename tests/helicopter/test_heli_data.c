/* Helicopter data files, case files and `jettison trim`.
 *
 * Oracle: the shipped data sets load with the README's numbers; damaged copies of them (one
 * change each) fail at the line of the change with a message that says what is wrong; the
 * program's exit codes are those of docs/cli.md and its JSON agrees with the library. */
#include "jt_test.h"

#include "jettison/config.h"
#include "jettison/helicopter.h"
#include "jettison/units.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static char dir[512];
static char bo105[1024];

static int setup(void **state)
{
    (void)state;
    jt_test_mkdtemp(dir, sizeof dir);
    snprintf(bo105, sizeof bo105, "%s/../data/helicopters/bo105.yaml", JT_TESTS_DIR);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    jt_test_rmtree(dir);
    return 0;
}

static jt_status load(const char *path, jt_heli *h, jt_error *err)
{
    jt_units *u = NULL;
    assert_int_equal(jt_units_create(&u, err), JT_OK);
    jt_status st = jt_heli_load(path, u, h, err);
    jt_units_destroy(u);
    return st;
}

/* README configuration table, Bo105 column */
static void test_shipped_values(void **state)
{
    (void)state;
    jt_heli h;
    jt_error err = {0};
    assert_int_equal(load(bo105, &h, &err), JT_OK);
    assert_close(h.mass, 2200, 0);
    assert_close(h.main.radius, 4.91, 1e-12);
    assert_close(h.main.omega, 44.4, 1e-12);
    assert_close(h.main.shaft_tilt, 3 * JT_DEG, 1e-12);
    assert_close(h.main.hub_stiffness, 113330, 1e-9);
    assert_close(1 + h.main.hub_stiffness / (h.main.flap_inertia * 44.4 * 44.4), 1.248, 5e-4);
    assert_close(h.main.delta2, 38.66, 1e-12);
    assert_int_equal(h.main.direction, 1);
    assert_close(h.tail.omega, 2220 * 2 * JT_PI / 60, 0.01);
    assert_close(h.fin.incidence, 4.65 * JT_DEG, 1e-12);
    assert_close(h.fus_m[1], 12752, 0);
    char puma[1024];
    snprintf(puma, sizeof puma, "%s/../data/helicopters/puma.yaml", JT_TESTS_DIR);
    assert_int_equal(load(puma, &h, &err), JT_OK);
    assert_int_equal(h.main.direction, -1);
    assert_close(h.mass, 5805, 0);
}

/* A copy of bo105.yaml with the first occurrence of from replaced by to; returns the line. */
static int damaged(const char *from, const char *to, char *path, size_t size)
{
    char *text = jt_test_read_file(bo105);
    char *p = strstr(text, from);
    assert_non_null(p);
    int line = 1;
    for (const char *c = text; c < p; c++) {
        line += *c == '\n';
    }
    size_t n = strlen(text) + strlen(to) + 1;
    char *out = malloc(n);
    snprintf(out, n, "%.*s%s%s", (int)(p - text), text, to, p + strlen(from));
    snprintf(path, size, "%s/bad.yaml", dir);
    jt_test_write_file(path, out);
    free(out);
    free(text);
    return line;
}

static void expect_bad(const char *from, const char *to, const char *field, const char *msg)
{
    char path[600];
    int line = damaged(from, to, path, sizeof path);
    jt_heli h;
    jt_error err = {0};
    assert_int_equal(load(path, &h, &err), JT_ERR_INPUT);
    if (strstr(err.message, msg) == NULL || strstr(err.field, field) == NULL) {
        fail_msg("%s: '%s' does not say '%s' at '%s'", err.field, err.message, msg, field);
    }
    if (err.line != line) {
        fail_msg("%s at line %d, expected %d: %s", from, err.line, line, err.message);
    }
    assert_string_equal(err.path, path);
}

static void test_bad_files(void **state)
{
    (void)state;
    expect_bad("mass: 2200 kg", "mass: -2200 kg", "helicopter.mass", "positive");
    expect_bad("  main_rotor:\n", "  colour: red\n  main_rotor:\n", "helicopter.colour", "");
    expect_bad("    chord: 0.27 m", "    chord: 0.27 s", "chord", "");
    expect_bad("    blades: 4", "    blades: 1", "blades", "2 or more");
    expect_bad("    rotation: anticlockwise", "    rotation: widdershins", "rotation", "");
    expect_bad("    rotation: anticlockwise", "    inflow: swirl\n    rotation: anticlockwise",
               "inflow", "");
    expect_bad("    iyy: 4973 kg.m2", "    iyy: 49730 kg.m2", "inertia", "rigid body");
    expect_bad("    hub: [-0.080, 0, -1.48]", "    hub: [-0.080, 0, 1.48]", "hub", "above");
}

static void test_case_files(void **state)
{
    (void)state;
    char path[600], table[600], text[2048];
    jt_units *u = NULL;
    jt_error err = {0};
    assert_int_equal(jt_units_create(&u, &err), JT_OK);
    snprintf(path, sizeof path, "%s/case.yaml", dir);
    snprintf(text, sizeof text, "helicopter: {data: %s}\nstore: {whatever: 1}\n", bo105);
    jt_test_write_file(path, text);
    jt_heli_case c;
    assert_int_equal(jt_heli_case_load(path, u, &c, &err), JT_OK);
    assert_false(c.is_table);
    jt_trim_query q = {.V = 30, .R = 0, .S = 0, .dt = 0, .altitude = 0};
    jt_trim t;
    assert_int_equal(jt_heli_case_trim(&c, &q, NULL, &t, &err), JT_OK);
    jt_heli_case_free(&c);

    snprintf(table, sizeof table, "%s/t.csv", dir);
    jt_test_write_file(table, "V,R,S,dT,A,theta,phi,vi,chi\n0,0,0,0,0,0.05,0,10,0\n"
                              "40,0,0,0,0,-0.01,0,3,1.4\n");
    jt_test_write_file(path, "helicopter: {trim_table: t.csv}\n"); /* relative to the case */
    assert_int_equal(jt_heli_case_load(path, u, &c, &err), JT_OK);
    assert_true(c.is_table);
    assert_int_equal(jt_heli_case_trim(&c, &q, NULL, &t, &err), JT_OK);
    assert_close(t.v_i, 10 - 7 * 30.0 / 40, 1e-12);
    jt_heli_case_free(&c);

    jt_test_write_file(path, "helicopter: {trim_table: t.csv, data: x.yaml}\n");
    assert_int_equal(jt_heli_case_load(path, u, &c, &err), JT_ERR_INPUT);
    assert_int_equal(err.line, 1);
    jt_units_destroy(u);
}

static void test_cli(void **state)
{
    (void)state;
    char *out = NULL, *errs = NULL;
    const char *ok[] = {JT_CLI_PATH, "trim", bo105, "--V", "80kt", "--R",    "500ft/min", "--S",
                        "0deg",      "--T",  "ISA", "--A", "0ft",  "--json", NULL};
    assert_int_equal(jt_test_run(ok, &out, &errs), 0);
    double th0 = jt_test_json_number(out, "theta0_deg");
    assert_true(th0 > 9 && th0 < 14);
    assert_close(jt_test_json_number(out, "R"), 2.54, 1e-12);
    free(out);
    free(errs);
    const char *far[] = {JT_CLI_PATH, "trim", bo105, "--V", "300kt", NULL};
    assert_int_equal(jt_test_run(far, &out, &errs), 5);
    assert_non_null(strstr(errs, "residual"));
    free(out);
    free(errs);
    const char *bad[] = {JT_CLI_PATH, "trim", bo105, "--V", "80 furlongs", NULL};
    assert_int_equal(jt_test_run(bad, &out, &errs), 2);
    assert_non_null(strstr(errs, "--V"));
    free(out);
    free(errs);
    const char *hot[] = {JT_CLI_PATH, "trim", bo105,    "--V",    "0", "--T",
                         "ISA+20",    "--A",  "5000ft", "--json", NULL};
    assert_int_equal(jt_test_run(hot, &out, &errs), 0);
    double rho = jt_test_json_number(out, "density");
    assert_true(rho > 0.95 && rho < 1.02); /* ISA 5000 ft 1.0555 kg/m3, hotter by 20 K */
    free(out);
    free(errs);
}

/* A case that is a data file itself, merged with an override: the data set is read from the
 * merged document, its source still the data file. Oracle: the README's 2200 kg, the override's
 * 2500 kg; an unknown key names the override's line (3) and field. */
static void test_data_file_case_merged(void **state)
{
    (void)state;
    jt_units *u = NULL;
    jt_error err = {0};
    assert_int_equal(jt_units_create(&u, &err), JT_OK);
    jt_heli_case c;
    assert_int_equal(jt_heli_case_load(bo105, u, &c, &err), JT_OK);
    assert_false(c.is_table);
    assert_string_equal(c.source, bo105);
    assert_close(c.heli.mass, 2200.0, 0.0);
    jt_heli_case_free(&c);

    jt_cfg *base = NULL, *over = NULL, *merged = NULL;
    assert_int_equal(jt_cfg_load(bo105, &base, &err), JT_OK);
    const char *text = "series:\n  - helicopter:\n      mass: 2500 kg\n";
    assert_int_equal(jt_cfg_parse(text, strlen(text), "env.yaml", &over, &err), JT_OK);
    const jt_cfg_node *first = jt_cfg_at(jt_cfg_get(jt_cfg_root(over), "series"), 0);
    assert_int_equal(jt_cfg_merge(base, first, NULL, &merged, &err), JT_OK);
    assert_int_equal(jt_heli_case_load_cfg(merged, u, &c, &err), JT_OK);
    assert_string_equal(c.source, bo105);
    assert_close(c.heli.mass, 2500.0, 0.0);
    jt_heli_case_free(&c);
    jt_cfg_destroy(merged);
    jt_cfg_destroy(over);

    text = "series:\n  - helicopter:\n      mas: 2500 kg\n";
    assert_int_equal(jt_cfg_parse(text, strlen(text), "env.yaml", &over, &err), JT_OK);
    first = jt_cfg_at(jt_cfg_get(jt_cfg_root(over), "series"), 0);
    assert_int_equal(jt_cfg_merge(base, first, NULL, &merged, &err), JT_OK);
    assert_int_equal(jt_heli_case_load_cfg(merged, u, &c, &err), JT_ERR_INPUT);
    assert_string_equal(err.path, "env.yaml");
    assert_int_equal(err.line, 3);
    assert_string_equal(err.field, "series[0].helicopter.mas");
    jt_cfg_destroy(merged);
    jt_cfg_destroy(over);
    jt_cfg_destroy(base);
    jt_units_destroy(u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shipped_values),
        cmocka_unit_test(test_bad_files),
        cmocka_unit_test(test_case_files),
        cmocka_unit_test(test_data_file_case_merged),
        cmocka_unit_test(test_cli),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
