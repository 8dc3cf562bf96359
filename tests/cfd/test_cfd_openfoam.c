/* The real thing: OpenFOAM v1912 (Debian's openfoam package) meshes a box cut out of a
 * blockMesh background, runs potentialFoam + 60 simpleFoam iterations at three angle pairs
 * through `jettison cfd setup / run / collect`, and the polars built from them are checked
 * against numbers read straight from OpenFOAM's own output files, against the reference run of
 * the same case (tests/data/openfoam-v1912-sample), and against the physics (drag, lift,
 * symmetry, stagnation ahead of the body). Skipped, with a message, only when OpenFOAM is absent
 * and JT_REQUIRE_OPENFOAM is unset; CI sets it. */
#define _POSIX_C_SOURCE 200809L
#include "jt_test.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char root[512];
static const char *cli = JT_CLI_PATH;

static const char config[] =
    "cfd:\n"
    "  template: template\n"
    "  work_dir: cases\n"
    "  angles: angles-in.csv\n"
    "  speed: 10 m/s\n"
    "  density: 1.225 kg/m3\n"
    "  cfd_axes: [aft, right, up]\n"
    "  patches: [body]\n"
    "  cofr: [0, 0, 0]\n"
    "  probes: [[-1.5, 0, 0], [0, 0, 0.6]]\n"
    "  iterations: 60\n"
    "  mesh:\n"
    "    commands:\n"
    "      - [blockMesh]\n"
    "      - [topoSet]\n"
    "      - [subsetMesh, bodyCells, -patch, body, -overwrite]\n"
    "      - [foamDictionary, constant/polyMesh/boundary, -entry, entry0/body/type, -set, wall]\n"
    "polars:\n"
    "  box:\n"
    "    source: {angles: cases/angles.csv, format: openfoam, function_object: jettisonForces}\n"
    "    average: {last: 10}\n"
    "    cfd_axes: [aft, right, up]\n"
    "    reference: {velocity: 10 m/s, density: 1.225 kg/m3, area: 0.25 m2, length: 2 m}\n"
    "    symmetry: xz\n"
    "    method: kriging\n"
    "    output: box.h5\n"
    "  upstream:\n"
    "    kind: difference-vector\n"
    "    source: {angles: cases/angles.csv, function_object: jettisonProbes, "
    "point: [-1.5, 0, 0]}\n"
    "    average: {last: 10}\n"
    "    cfd_axes: [aft, right, up]\n"
    "    reference: {velocity: 10 m/s}\n"
    "    symmetry: xz\n"
    "    method: kriging\n"
    "    output: upstream.h5\n";

static int group_setup(void **state)
{
    (void)state;
    jt_test_mkdtemp(root, sizeof root);
    char src[1024], dst[1024], path[1024];
    snprintf(src, sizeof src, "%s/openfoam-v1912-sample/case", JT_TEST_DATA_DIR);
    snprintf(dst, sizeof dst, "%s/template", root);
    const char *cp[] = {"/bin/cp", "-r", src, dst, NULL};
    assert_int_equal(jt_test_run(cp, NULL, NULL), 0);
    snprintf(path, sizeof path, "%s/case.yaml", root);
    jt_test_write_file(path, config);
    snprintf(path, sizeof path, "%s/angles-in.csv", root);
    jt_test_write_file(path, "alpha_deg,beta_deg\n0,0\n10,0\n0,20\n");
    return 0;
}

static int group_teardown(void **state)
{
    (void)state;
    jt_test_rmtree(root);
    return 0;
}

/* The mean of the last n rows of the vectors (group g, 0-based) in an OpenFOAM file whose rows
 * are "time (x y z) (x y z) ...". */
static void mean_of_last(const char *path, int g, int n, double out[3])
{
    char *text = jt_test_read_file(path);
    assert_non_null(text);
    double rows[4096][3];
    int count = 0;
    for (char *line = strtok(text, "\n"); line != NULL && count < 4096; line = strtok(NULL, "\n")) {
        if (line[0] == '#') {
            continue;
        }
        for (char *p = line; *p != '\0'; p++) {
            *p = *p == '(' || *p == ')' ? ' ' : *p;
        }
        char *p = line;
        strtod(p, &p); /* time */
        for (int k = 0; k < 3 * g; k++) {
            strtod(p, &p);
        }
        for (int k = 0; k < 3; k++) {
            rows[count][k] = strtod(p, &p);
        }
        count++;
    }
    free(text);
    assert_true(count >= n);
    for (int k = 0; k < 3; k++) {
        out[k] = 0;
        for (int r = count - n; r < count; r++) {
            out[k] += rows[r][k] / n;
        }
    }
}


/* `jettison polar lookup --json` of the polar file in root (malloc'd output). */
static char *lookup(const char *polar, const char *alpha, const char *beta)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", root, polar);
    const char *argv[] = {cli, "polar", "lookup", path, "--alpha", alpha, "--beta", beta,
                          "--json", NULL};
    char **out = calloc(1, sizeof *out);
    assert_int_equal(jt_test_run(argv, out, NULL), 0);
    char *text = *out;
    free(out);
    return text;
}

static void test_cases_run_and_collect(void **state)
{
    (void)state;
    char cfg[1024];
    snprintf(cfg, sizeof cfg, "%s/case.yaml", root);
    jt_test_output r = jt_test_cli("cfd", "setup", cfg, NULL);
    if (r.code != 0) {
        fail_msg("cfd setup: %d\n%s\n%s", r.code, r.out, r.err);
    }
    assert_non_null(strstr(r.out, "3 cases: 3 ready"));
    jt_test_output_free(&r);
    r = jt_test_cli("cfd", "collect", cfg, NULL);
    assert_int_equal(r.code, 4); /* nothing run yet */
    assert_non_null(strstr(r.err, "3 of 3 cases are not done"));
    jt_test_output_free(&r);
    r = jt_test_cli("cfd", "run", "-j2", cfg, NULL);
    if (r.code != 0) {
        fail_msg("cfd run: %d\n%s\n%s", r.code, r.out, r.err);
    }
    assert_non_null(strstr(r.out, "3 cases: 3 done"));
    jt_test_output_free(&r);
    r = jt_test_cli("cfd", "collect", cfg, NULL);
    if (r.code != 0) {
        fail_msg("cfd collect: %d\n%s\n%s", r.code, r.out, r.err);
    }
    assert_non_null(strstr(r.out, "wrote"));
    jt_test_output_free(&r);
}

/* The generated alpha = 10 case is the reference sample's case: same mesh, same inflow. */
static void test_matches_reference_run(void **state)
{
    (void)state;
    char mine[1024], ref[1024];
    snprintf(mine, sizeof mine, "%s/cases/a10_b0/postProcessing/jettisonForces/0/force.dat", root);
    snprintf(ref, sizeof ref, "%s/openfoam-v1912-sample/postProcessing/forces1/0/force.dat",
             JT_TEST_DATA_DIR);
    double f[3], g[3];
    mean_of_last(mine, 0, 1, f);
    mean_of_last(ref, 0, 1, g);
    /* same build, same case: equal but for the solver's run-to-run rounding (seen: 0.1 %) */
    assert_close(f[0], g[0], 0.01 * fabs(g[0]));
    assert_close(f[2], g[2], 0.01 * fabs(g[2]));
}

static void test_force_polar(void **state)
{
    (void)state;
    const double qs = 0.5 * 1.225 * 10 * 10 * 0.25;
    char path[1024];
    snprintf(path, sizeof path, "%s/cases/a10_b0/postProcessing/jettisonForces/0/force.dat", root);
    double f[3];
    mean_of_last(path, 0, 10, f);
    char *j = lookup("box.h5", "10", "0");
    /* CFD x aft, z up: store CX = -Fx / qS, CZ = -Fz / qS */
    assert_close(jt_test_json_number(j, "CX"), -f[0] / qs, 1e-6);
    assert_close(jt_test_json_number(j, "CZ"), -f[2] / qs, 1e-6);
    assert_true(jt_test_json_number(j, "CX") < 0); /* drag */
    assert_true(jt_test_json_number(j, "CZ") < 0); /* lift, upwards: -z */
    free(j);
    j = lookup("box.h5", "0", "0");
    assert_true(fabs(jt_test_json_number(j, "CY")) < 0.01 * fabs(jt_test_json_number(j, "CX")));
    assert_true(fabs(jt_test_json_number(j, "CZ")) < 0.01 * fabs(jt_test_json_number(j, "CX")));
    free(j);
    char *p = lookup("box.h5", "0", "20"), *m = lookup("box.h5", "0", "-20");
    assert_true(jt_test_json_number(p, "CY") < 0); /* beta > 0: wind from the right pushes it left */
    assert_close(jt_test_json_number(m, "CY"), -jt_test_json_number(p, "CY"), 1e-9);
    assert_close(jt_test_json_number(m, "Cn"), -jt_test_json_number(p, "Cn"), 1e-9);
    assert_close(jt_test_json_number(m, "CX"), jt_test_json_number(p, "CX"), 1e-9);
    free(p);
    free(m);
}

static void test_difference_vector_polar(void **state)
{
    (void)state;
    char path[1024];
    snprintf(path, sizeof path, "%s/cases/a0_b0/postProcessing/jettisonProbes/0/U", root);
    double u[3];
    mean_of_last(path, 0, 10, u);
    /* (U - U_inf) / |U_inf| with U_inf = (10, 0, 0) in CFD axes, then x and z flipped */
    double dv[3] = {-(u[0] - 10) / 10, u[1] / 10, -u[2] / 10};
    char *j = lookup("upstream.h5", "0", "0");
    assert_close(jt_test_json_number(j, "dvx"), dv[0], 1e-6);
    assert_close(jt_test_json_number(j, "dvy"), dv[1], 1e-6);
    assert_close(jt_test_json_number(j, "dvz"), dv[2], 1e-6);
    /* 0.5 m ahead of the nose the flow is slowed: U_x < U_inf, so dvx (forward) > 0 */
    assert_true(dv[0] > 0.05 && dv[0] < 0.9);
    assert_true(fabs(dv[1]) < 0.02);
    free(j);
    char *p = lookup("upstream.h5", "0", "20"), *m = lookup("upstream.h5", "0", "-20");
    assert_close(jt_test_json_number(m, "dvy"), -jt_test_json_number(p, "dvy"), 1e-9);
    assert_close(jt_test_json_number(m, "dvx"), jt_test_json_number(p, "dvx"), 1e-9);
    free(p);
    free(m);
}

/* Bad inputs against real output: a probe point the cases do not have, and an averaging window
 * longer than the run (a case that stopped early). */
static void test_bad_polar_inputs(void **state)
{
    (void)state;
    char path[1024], *err = NULL;
    snprintf(path, sizeof path, "%s/bad.yaml", root);
    jt_test_write_file(path, "polar:\n  kind: difference-vector\n"
                             "  source: {angles: cases/angles.csv, point: [9, 9, 9]}\n"
                             "  cfd_axes: [aft, right, up]\n  reference: {velocity: 10 m/s}\n"
                             "  average: {last: 10}\n  output: bad.h5\n");
    const char *build[] = {cli, "polar", "build", path, NULL};
    assert_int_equal(jt_test_run(build, NULL, &err), 4);
    if (strstr(err, "no probe at (9 9 9)") == NULL || strstr(err, "(-1.5 0 0)") == NULL ||
        strstr(err, "bad.yaml:3") == NULL || strstr(err, "postProcessing/jettisonProbes") == NULL) {
        fail_msg("unexpected message: %s", err);
    }
    free(err);
    jt_test_write_file(path, "polar:\n  source: {angles: cases/angles.csv, format: openfoam, "
                             "function_object: jettisonForces}\n  cfd_axes: [aft, right, up]\n"
                             "  reference: {velocity: 10 m/s, density: 1.225, area: 0.25, "
                             "length: 2}\n  average: {last: 100}\n  output: bad.h5\n");
    assert_int_equal(jt_test_run(build, NULL, &err), 4);
    if (strstr(err, "force.dat") == NULL || strstr(err, "100") == NULL ||
        strstr(err, "a0_b0") == NULL) {
        fail_msg("unexpected message: %s", err);
    }
    free(err);
    snprintf(path, sizeof path, "%s/bad.h5", root);
    assert_int_equal(access(path, F_OK), -1); /* nothing written */
}

int main(void)
{
    bool have = jt_test_on_path("blockMesh") && jt_test_on_path("simpleFoam") &&
                jt_test_on_path("potentialFoam");
    if (!have) {
        if (getenv("JT_REQUIRE_OPENFOAM") != NULL) {
            fprintf(stderr, "OpenFOAM is required here (JT_REQUIRE_OPENFOAM is set) but "
                            "blockMesh, potentialFoam or simpleFoam is not on PATH: install "
                            "Debian's openfoam package\n");
            return 1;
        }
        printf("SKIPPED: OpenFOAM (Debian package openfoam) is not installed; the real CFD run "
               "is not tested\n");
        return 77; /* CTest's SKIP_RETURN_CODE */
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cases_run_and_collect),
        cmocka_unit_test(test_matches_reference_run),
        cmocka_unit_test(test_force_polar),
        cmocka_unit_test(test_difference_vector_polar),
        cmocka_unit_test(test_bad_polar_inputs),
    };
    return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
