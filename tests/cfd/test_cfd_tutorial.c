/* OpenFOAM's own airFoil2D tutorial (Debian's openfoam-examples, v1912) as a `jettison cfd`
 * template, as a CFD engineer starts from it: two freestream patches (inlet and outlet) named
 * in `farfield`, three angles through setup, run (simpleFoam to the tutorial's residual
 * control) and collect. Checked: the 8 deg case's freestream on both patches is the tutorial's
 * own (25.75 3.62 0); the tutorial as a GUI saves it (the outlet's freestreamValue written out)
 * is refused with `farfield: inlet`, at the value's line, before anything is written, and so is
 * a sideslip, which would blow through the 2D mesh; the lift
 * grows linearly with the angle (the two slopes within 5 %) and the drag is positive; the
 * polar built from them gives, at each case's angles, the forces OpenFOAM wrote, turned into
 * store axes, to 1e-6.
 * The tutorials are looked for in JT_OPENFOAM_TUTORIALS, else where the package puts them.
 * Skipped, with a message, when the tutorial or simpleFoam is absent and JT_REQUIRE_OPENFOAM is
 * unset; CI sets it. Not yet here (issue 24): OpenFOAM's forceCoeffs against the polar. */
#define _POSIX_C_SOURCE 200809L
#include "jt_test.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char root[512], tutorial[1024];

/* the tutorial's freestream is 26.0 m/s at 8 deg: (25.75 3.62 0) */
static const char config[] = "cfd:\n"
                             "  template: %s\n"
                             "  work_dir: cases\n"
                             "  angles: %s\n"
                             "  speed: 26 m/s\n"
                             "  density: 1.225 kg/m3\n"
                             "  cfd_axes: [aft, up, left]\n"
                             "  farfield: %s\n"
                             "  patches: [walls]\n"
                             "  iterations: 400\n"
                             "  commands: [[simpleFoam]]\n"
                             "polars:\n"
                             "  aerofoil:\n"
                             "    source: {angles: cases/angles.csv, format: openfoam, "
                             "function_object: jettisonForces}\n"
                             "    average: {last: 2}\n"
                             "    cfd_axes: [aft, up, left]\n"
                             "    reference: {velocity: 26 m/s, density: 1.225 kg/m3, area: 1 m2, "
                             "length: 1 m}\n"
                             "    method: kriging\n"
                             "    output: aerofoil.h5\n";

static void write_config(const char *name, const char *template_dir, const char *farfield)
{
    char path[1024], text[2048];
    snprintf(path, sizeof path, "%s/%s", root, name);
    bool off_plane = strcmp(name, "sideslip.yaml") == 0; /* the one case with a sideslip */
    snprintf(text, sizeof text, config, template_dir,
             off_plane ? "[[0, 0], [0, 5]]" : "[[0, 0], [4, 0], [8, 0]]", farfield);
    jt_test_write_file(path, text);
}

static int group_setup(void **state)
{
    (void)state;
    jt_test_mkdtemp(root, sizeof root);
    char dst[1024];
    snprintf(dst, sizeof dst, "%s/template", root);
    const char *cp[] = {"/bin/cp", "-r", tutorial, dst, NULL};
    assert_int_equal(jt_test_run(cp, NULL, NULL), 0);
    write_config("case.yaml", "template", "[inlet, outlet]");
    return 0;
}

static int group_teardown(void **state)
{
    (void)state;
    jt_test_rmtree(root);
    return 0;
}

/* The vector after `key` (the key's value "uniform (x y z)") in a case's 0/U, in `patch`. */
static void freestream_of(const char *case_name, const char *patch, double u[3])
{
    char path[1024];
    snprintf(path, sizeof path, "%s/cases/%s/0/U", root, case_name);
    char *text = jt_test_read_file(path);
    assert_non_null(text);
    const char *p = strstr(text, patch);
    assert_non_null(p);
    p = strstr(p, "freestreamValue");
    assert_non_null(p);
    assert_int_equal(sscanf(p, "freestreamValue uniform (%lf %lf %lf)", &u[0], &u[1], &u[2]), 3);
    free(text);
}

/* The mean total force (the first vector) of the last two rows of a case's jettisonForces, as
 * OpenFOAM wrote it, in CFD axes: what the polar's `average: {last: 2}` takes. */
static void last_force(const char *case_name, double f[3])
{
    char path[1024];
    snprintf(path, sizeof path, "%s/cases/%s/postProcessing/jettisonForces/0/force.dat", root,
             case_name);
    char *text = jt_test_read_file(path);
    assert_non_null(text);
    char *rows[2] = {NULL, NULL};
    for (char *line = strtok(text, "\n"); line != NULL; line = strtok(NULL, "\n")) {
        if (line[0] != '#') {
            rows[0] = rows[1], rows[1] = line;
        }
    }
    assert_non_null(rows[0]);
    f[0] = f[1] = f[2] = 0.0;
    for (int r = 0; r < 2; r++) {
        for (char *p = rows[r]; *p != '\0'; p++) {
            *p = *p == '(' || *p == ')' ? ' ' : *p;
        }
        char *p = rows[r];
        strtod(p, &p); /* the iteration */
        for (int k = 0; k < 3; k++) {
            f[k] += 0.5 * strtod(p, &p);
        }
    }
    free(text);
}

/* The polar's model (jettison polar eval) at (alpha, 0) against the case's forces turned into
 * store axes: CFD x aft, y up, z left, so CX = -Fx / qS, CZ = -Fy / qS, CY = -Fz / qS. */
static void assert_polar_at(const char *cfg, int alpha_deg, const double f[3])
{
    const double qs = 0.5 * 1.225 * 26 * 26 * 1.0;
    char at[32];
    snprintf(at, sizeof at, "%d,0", alpha_deg);
    jt_test_output r = jt_test_cli("polar", "eval", cfg, "--at", at, "--json", NULL);
    assert_int_equal(r.code, 0);
    assert_close(jt_test_json_number(r.out, "CX"), -f[0] / qs, 1e-6);
    assert_close(jt_test_json_number(r.out, "CZ"), -f[1] / qs, 1e-6);
    assert_close(jt_test_json_number(r.out, "CY"), -f[2] / qs, 1e-6);
    jt_test_output_free(&r);
}

static void test_gui_saved_tutorial_refused(void **state)
{
    (void)state;
    char src[1024], dst[1024];
    snprintf(src, sizeof src, "%s/template", root);
    snprintf(dst, sizeof dst, "%s/template-gui", root);
    const char *cp[] = {"/bin/cp", "-r", src, dst, NULL};
    assert_int_equal(jt_test_run(cp, NULL, NULL), 0);
    char path[1100];
    snprintf(path, sizeof path, "%s/0/U", dst);
    char *text = jt_test_read_file(path);
    assert_non_null(text);
    char *outlet = strstr(text, "outlet"), *value = strstr(outlet, "$internalField");
    assert_non_null(value);
    char edited[8192];
    snprintf(edited, sizeof edited, "%.*suniform (25.75 3.62 0)%s", (int)(value - text), text,
             value + strlen("$internalField"));
    jt_test_write_file(path, edited);
    free(text);
    write_config("gui.yaml", "template-gui", "inlet");
    snprintf(path, sizeof path, "%s/gui.yaml", root);
    jt_test_output r = jt_test_cli("cfd", "setup", path, NULL);
    assert_int_equal(r.code, 4);
    assert_non_null(strstr(r.err, "template-gui/0/U:32: boundaryField: patch 'outlet' keeps a "
                                  "'freestreamVelocity' velocity with freestreamValue uniform "
                                  "(25.75 3.62 0)"));
    jt_test_output_free(&r);
    snprintf(path, sizeof path, "%s/cases", root);
    assert_int_not_equal(access(path, F_OK), 0); /* nothing written */
}

/* The tutorial's mesh is 2D (empty front and back, normal to CFD z = left): a sideslip would
 * blow through it, and is refused at its line before anything is written. */
static void test_sideslip_refused(void **state)
{
    (void)state;
    write_config("sideslip.yaml", "template", "[inlet, outlet]");
    char path[1100];
    snprintf(path, sizeof path, "%s/sideslip.yaml", root);
    jt_test_output r = jt_test_cli("cfd", "setup", path, NULL);
    assert_int_equal(r.code, 4);
    assert_non_null(strstr(r.err, "sideslip.yaml:4: cfd.angles: alpha 0, beta 5 deg gives the "
                                  "freestream a component along CFD z"));
    jt_test_output_free(&r);
    snprintf(path, sizeof path, "%s/cases", root);
    assert_int_not_equal(access(path, F_OK), 0);
}

static void test_tutorial_runs(void **state)
{
    (void)state;
    char cfg[1024];
    snprintf(cfg, sizeof cfg, "%s/case.yaml", root);
    jt_test_output r = jt_test_cli("cfd", "setup", cfg, NULL);
    assert_int_equal(r.code, 0);
    jt_test_output_free(&r);
    double in[3], out[3], a = 8 * JT_PI / 180;
    freestream_of("a8_b0", "inlet", in);
    freestream_of("a8_b0", "outlet", out);
    for (int k = 0; k < 3; k++) {
        assert_true(in[k] == out[k]);
    }
    assert_close(in[0], 26 * cos(a), 1e-12);
    assert_close(in[1], 26 * sin(a), 1e-12);
    assert_close(in[0], 25.75, 0.005); /* the tutorial's own, to its digits */
    assert_close(in[1], 3.62, 0.005);
    r = jt_test_cli("cfd", "run", "-j2", cfg, NULL);
    assert_int_equal(r.code, 0);
    jt_test_output_free(&r);
    r = jt_test_cli("cfd", "collect", cfg, NULL);
    assert_int_equal(r.code, 0);
    jt_test_output_free(&r);
    /* lift and drag in the wind's axes: x aft (along the flow at 0), y up */
    const char *names[3] = {"a0_b0", "a4_b0", "a8_b0"};
    double lift[3], drag[3];
    for (int i = 0; i < 3; i++) {
        double f[3], al = 4.0 * i * JT_PI / 180;
        last_force(names[i], f);
        assert_polar_at(cfg, 4 * i, f);
        lift[i] = f[1] * cos(al) - f[0] * sin(al);
        drag[i] = f[0] * cos(al) + f[1] * sin(al);
        assert_true(drag[i] > 0);
    }
    double s1 = lift[1] - lift[0], s2 = lift[2] - lift[1];
    printf("lift %.1f %.1f %.1f N, drag %.2f %.2f %.2f N: slope %.1f then %.1f N per 4 deg\n",
           lift[0], lift[1], lift[2], drag[0], drag[1], drag[2], s1, s2);
    assert_true(s1 > 0 && s2 > 0);
    assert_true(fabs(s2 - s1) < 0.05 * s1);
}

int main(void)
{
    const char *dir = getenv("JT_OPENFOAM_TUTORIALS");
    snprintf(tutorial, sizeof tutorial, "%s/incompressible/simpleFoam/airFoil2D",
             dir != NULL ? dir : "/usr/share/doc/openfoam-examples/examples");
    bool have = access(tutorial, F_OK) == 0 && jt_test_on_path("simpleFoam");
    if (!have) {
        if (getenv("JT_REQUIRE_OPENFOAM") != NULL) {
            fprintf(stderr, "OpenFOAM's airFoil2D tutorial is required here (JT_REQUIRE_OPENFOAM "
                            "is set) but %s or simpleFoam is absent: install Debian's openfoam "
                            "and openfoam-examples\n", tutorial);
            return 1;
        }
        printf("SKIPPED: OpenFOAM's tutorials (Debian package openfoam-examples) or simpleFoam "
               "are not installed; the tutorial case is not tested\n");
        return 77; /* CTest's SKIP_RETURN_CODE */
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gui_saved_tutorial_refused),
        cmocka_unit_test(test_sideslip_refused),
        cmocka_unit_test(test_tutorial_runs),
    };
    return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
