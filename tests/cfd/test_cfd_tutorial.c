/* OpenFOAM's own airFoil2D tutorial (Debian's openfoam-examples, v1912) as a `jettison cfd`
 * template, as a CFD engineer starts from it: two freestream patches (inlet and outlet) named
 * in `farfield`, three angles through setup, run (simpleFoam to the tutorial's residual
 * control) and collect. Checked: the 8 deg case's freestream on both patches is the tutorial's
 * own (25.75 3.62 0); the tutorial as a GUI saves it (the outlet's freestreamValue written out)
 * is refused with `farfield: inlet`, at the value's line, before anything is written, and so is
 * a sideslip, which would blow through the 2D mesh; the lift
 * grows linearly with the angle (the two slopes within 5 %) and the drag is positive; the
 * polar built from them gives, at each case's angles, the forces OpenFOAM wrote, turned into
 * store axes, to 1e-6; and it gives what OpenFOAM's own forceCoeffs wrote, the user's function
 * object in the template's controlDict (kept by setup beside Jettison's): Cd, Cs, Cl, CmRoll,
 * CmPitch and CmYaw along the directions its header states, turned into store axes, to 1e-6 of
 * the coefficients. Both normalise alike: forceCoeffs by rhoInf 1.225, magUInf 26, Aref 1 and
 * lRef 1 about CofR (0 0 0), the polar by its reference (density, velocity, area, length) and
 * cfd.cofr, the same numbers.
 * The tutorials are looked for in JT_OPENFOAM_TUTORIALS, else where the package puts them.
 * Skipped, with a message, when the tutorial or simpleFoam is absent and JT_REQUIRE_OPENFOAM is
 * unset; CI sets it. */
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

/* OpenFOAM's forceCoeffs, as a user adds it to the tutorial's controlDict: the polar's
 * reference (26 m/s, 1.225 kg/m3, 1 m2, 1 m) and Jettison's CofR; drag along CFD x (aft), lift
 * along CFD y (up); 12 digits, as Jettison's own forces are written. */
static void add_force_coeffs(const char *template_dir)
{
    char path[1100];
    snprintf(path, sizeof path, "%s/system/controlDict", template_dir);
    char *text = jt_test_read_file(path);
    assert_non_null(text);
    char *end = strstr(text, "// ****");
    assert_non_null(end);
    char edited[16384];
    snprintf(edited, sizeof edited,
             "%.*sfunctions\n{\n    forceCoeffs\n    {\n        type            forceCoeffs;\n"
             "        libs            (\"libforces.so\");\n        writeControl    timeStep;\n"
             "        writeInterval   1;\n        writePrecision  12;\n"
             "        patches         (walls);\n        rho             rhoInf;\n"
             "        rhoInf          1.225;\n        CofR            (0 0 0);\n"
             "        dragDir         (1 0 0);\n        liftDir         (0 1 0);\n"
             "        pitchAxis       (0 0 1);\n        magUInf         26;\n"
             "        lRef            1;\n        Aref            1;\n    }\n}\n\n%s",
             (int)(end - text), text, end);
    jt_test_write_file(path, edited);
    free(text);
}

static int group_setup(void **state)
{
    (void)state;
    jt_test_mkdtemp(root, sizeof root);
    char dst[1024];
    snprintf(dst, sizeof dst, "%s/template", root);
    const char *cp[] = {"/bin/cp", "-r", tutorial, dst, NULL};
    assert_int_equal(jt_test_run(cp, NULL, NULL), 0);
    add_force_coeffs(dst);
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

/* A vector "(x y z)" after name in a coefficient.dat header line "# name : (x y z)". */
static void header_vector(const char *text, const char *name, double v[3])
{
    char want[64];
    snprintf(want, sizeof want, "# %s", name);
    const char *p = strstr(text, want);
    assert_non_null(p);
    p = strchr(p, '(');
    assert_non_null(p);
    assert_int_equal(sscanf(p, "(%lf %lf %lf)", &v[0], &v[1], &v[2]), 3);
}

/* forceCoeffs' coefficients of a case, the mean of its last two rows (as the polar's average)
 * along the directions its header gives, as CFD-axis vectors: force c[0..2], moment c[3..5]. */
static void force_coeffs(const char *case_name, double c[6])
{
    char path[1024];
    snprintf(path, sizeof path, "%s/cases/%s/postProcessing/forceCoeffs/0/coefficient.dat", root,
             case_name);
    char *text = jt_test_read_file(path);
    assert_non_null(text);
    static const char *const dirs[6] = {"dragDir", "sideDir", "liftDir", "rollAxis",
                                        "pitchAxis", "yawAxis"};
    double d[6][3];
    for (int k = 0; k < 6; k++) {
        header_vector(text, dirs[k], d[k]);
    }
    /* v1912's columns: Time Cd Cs Cl CmRoll CmPitch CmYaw ... */
    const char *cols = strstr(text, "# Time");
    assert_non_null(cols);
    char got[7][16];
    assert_int_equal(sscanf(cols + 1, "%15s %15s %15s %15s %15s %15s %15s", got[0], got[1],
                            got[2], got[3], got[4], got[5], got[6]), 7);
    for (int k = 0; k < 6; k++) {
        static const char *const want[6] = {"Cd", "Cs", "Cl", "CmRoll", "CmPitch", "CmYaw"};
        assert_string_equal(got[k + 1], want[k]);
    }
    char *rows[2] = {NULL, NULL};
    for (char *line = strtok(text, "\n"); line != NULL; line = strtok(NULL, "\n")) {
        if (line[0] != '#') {
            rows[0] = rows[1], rows[1] = line;
        }
    }
    assert_non_null(rows[0]);
    double mean[6] = {0};
    for (int r = 0; r < 2; r++) {
        char *p = rows[r];
        strtod(p, &p); /* the iteration */
        for (int k = 0; k < 6; k++) {
            mean[k] += 0.5 * strtod(p, &p);
        }
    }
    for (int i = 0; i < 6; i++) {
        c[i] = 0;
    }
    for (int k = 0; k < 6; k++) {
        for (int i = 0; i < 3; i++) {
            c[(k / 3) * 3 + i] += mean[k] * d[k][i];
        }
    }
    free(text);
}

/* The polar at (alpha, 0) against forceCoeffs turned into store axes: x forward = -CFD x,
 * y right = -CFD z (left), z down = -CFD y (up), for forces and moments alike (a rotation). */
static void assert_polar_is_force_coeffs(const char *cfg, int alpha_deg, const double c[6])
{
    static const char *const names[6] = {"CX", "CY", "CZ", "Cl", "Cm", "Cn"};
    const double store[6] = {-c[0], -c[2], -c[1], -c[3], -c[5], -c[4]};
    char at[32];
    snprintf(at, sizeof at, "%d,0", alpha_deg);
    jt_test_output r = jt_test_cli("polar", "eval", cfg, "--at", at, "--json", NULL);
    assert_int_equal(r.code, 0);
    double worst = 0;
    for (int k = 0; k < 6; k++) {
        double got = jt_test_json_number(r.out, names[k]);
        worst = fmax(worst, fabs(got - store[k]));
        if (!(fabs(got - store[k]) <= 1e-6)) {
            fail_msg("alpha %d: polar %s %.9g, forceCoeffs %.9g", alpha_deg, names[k], got,
                     store[k]);
        }
    }
    printf("alpha %2d: forceCoeffs in store axes CX %.6f CZ %.6f Cm %.6f; the polar's differ "
           "by %.1e at most\n", alpha_deg, store[0], store[2], store[4], worst);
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
    /* the user's function object is kept beside Jettison's */
    char path[1100];
    snprintf(path, sizeof path, "%s/cases/a8_b0/system/controlDict", root);
    char *control = jt_test_read_file(path);
    assert_non_null(strstr(control, "jettisonForces"));
    assert_non_null(strstr(control, "    forceCoeffs\n    {\n"
                                    "        type            forceCoeffs;"));
    free(control);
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
        double c[6];
        force_coeffs(names[i], c);
        assert_polar_is_force_coeffs(cfg, 4 * i, c);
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
