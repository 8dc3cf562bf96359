/* Templates as OpenFOAM's versions and tutorials write them (issue 24): the freestream
 * conditions in every spelling (openfoam.com v1912 and later, openfoam.org, the 2.x forms),
 * rewritten on the far field and checked on the other patches; 0.orig/ instead of 0/;
 * gzip-compressed fields; #include'd boundary files, #includeEtc, macros, patch groups and
 * regular expressions (the motorBike tutorial's forms, in small stand-ins, and the tutorial
 * itself from Debian's openfoam-examples when it and blockMesh are installed: setup only).
 * Oracles: the case's files read back through the dictionary scanner, and error messages at the
 * file and line of the entry at fault. */
#define _XOPEN_SOURCE 700
#include "jt_test.h"

#include "jettison/cfd.h"
#include "jettison/units.h"

#include "cfd/foam_dict.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

static char root[512];

static void path_of(const char *rel, char *out, size_t size)
{
    snprintf(out, size, "%s/%s", root, rel);
}

static void write_at(const char *rel, const char *text)
{
    char path[1024];
    path_of(rel, path, sizeof path);
    for (char *p = path + strlen(root) + 1; (p = strchr(p, '/')) != NULL; p++) {
        *p = '\0';
        mkdir(path, 0755);
        *p = '/';
    }
    jt_test_write_file(path, text);
}

static void write_gz(const char *rel, const char *text)
{
    char path[1024];
    path_of(rel, path, sizeof path);
    gzFile f = gzopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(gzwrite(f, text, (unsigned)strlen(text)), (int)strlen(text));
    assert_int_equal(gzclose(f), Z_OK);
}

/* The whole of a file, plain or gzip-compressed. */
static char *read_any(const char *path)
{
    gzFile f = gzopen(path, "rb");
    assert_non_null(f);
    char *text = calloc(1, 1 << 16);
    assert_non_null(text);
    int n = gzread(f, text, (1 << 16) - 1);
    assert_true(n >= 0);
    gzclose(f);
    return text;
}

static const char header_u[] = "FoamFile { version 2.0; format ascii; class volVectorField; "
                               "object U; }\ndimensions [0 1 -1 0 0 0 0];\n";
static const char header_p[] = "FoamFile { version 2.0; format ascii; class volScalarField; "
                               "object p; }\ndimensions [0 2 -2 0 0 0 0];\n";

/* A box: inlet and outlet, a wall, a body in the group bikeGroup, symmetry sides. */
static void write_mesh_and_control(const char *dir)
{
    char rel[256];
    snprintf(rel, sizeof rel, "%s/system/controlDict", dir);
    write_at(rel, "FoamFile { version 2.0; format ascii; class dictionary; "
                  "object controlDict; }\napplication simpleFoam;\nendTime 100;\n");
    snprintf(rel, sizeof rel, "%s/constant/polyMesh/boundary", dir);
    write_at(rel, "FoamFile { version 2.0; format ascii; class polyBoundaryMesh; "
                  "object boundary; }\n5\n(\n"
                  "    inlet { type patch; nFaces 10; startFace 100; }\n"
                  "    outlet { type patch; nFaces 10; startFace 110; }\n"
                  "    ground { type wall; inGroups List<word> 1(wall); nFaces 4; "
                  "startFace 120; }\n"
                  "    bike_frame { type wall; inGroups List<word> 2(wall bikeGroup); "
                  "nFaces 4; startFace 124; }\n"
                  "    sides { type symmetryPlane; inGroups List<word> 1(symmetryPlane); "
                  "nFaces 40; startFace 128; }\n)\n");
}

/* U and p of the template in `zero` (0 or 0.orig): the inlet entries given, the rest plain. */
static void write_fields(const char *zero, const char *inlet_u, const char *outlet_u,
                         const char *inlet_p)
{
    char text[4096], rel[256];
    snprintf(text, sizeof text,
             "%sinternalField uniform (10 0 0);\nboundaryField\n{\n    inlet %s\n"
             "    outlet %s\n    ground { type noSlip; }\n    bikeGroup { type noSlip; }\n"
             "    sides { type symmetryPlane; }\n}\n",
             header_u, inlet_u, outlet_u);
    snprintf(rel, sizeof rel, "template/%s/U", zero);
    write_at(rel, text);
    snprintf(text, sizeof text,
             "%sinternalField uniform 0;\nboundaryField\n{\n    inlet %s\n"
             "    outlet { type zeroGradient; }\n    ground { type zeroGradient; }\n"
             "    bikeGroup { type zeroGradient; }\n    sides { type symmetryPlane; }\n}\n",
             header_p, inlet_p);
    snprintf(rel, sizeof rel, "template/%s/p", zero);
    write_at(rel, text);
}

static const char plain_inlet_u[] = "{ type freestreamVelocity; freestreamValue $internalField; }";
static const char plain_outlet_u[] = "{ type inletOutlet; inletValue uniform (0 0 0); "
                                     "value $internalField; }";
static const char plain_inlet_p[] = "{ type freestreamPressure; freestreamValue $internalField; }";

static void fresh_template(void)
{
    char path[1024];
    path_of("template", path, sizeof path);
    jt_test_rmtree(path);
    path_of("cases", path, sizeof path);
    jt_test_rmtree(path);
    write_mesh_and_control("template");
}

static void write_config(const char *extra)
{
    char text[2048];
    snprintf(text, sizeof text,
             "cfd:\n  template: template\n  work_dir: cases\n  angles: [[10, 0]]\n"
             "  speed: 40 m/s\n  density: 1.225 kg/m3\n  cfd_axes: [aft, right, up]\n"
             "  farfield: inlet\n  patches: [bike_frame]\n  commands: [[true]]\n%s",
             extra);
    write_at("case.yaml", text);
}

static jt_status setup(const char *extra, jt_error *err)
{
    write_config(extra);
    char path[1024];
    path_of("case.yaml", path, sizeof path);
    jt_units *u = NULL;
    jt_cfd_job *job = NULL;
    jt_status st = jt_units_create(&u, err);
    st = st == JT_OK ? jt_cfd_job_load(path, u, &job, err) : st;
    st = st == JT_OK ? jt_cfd_setup(job, NULL, NULL, err) : st;
    jt_cfd_job_destroy(job);
    jt_units_destroy(u);
    return st;
}

static void expect_ok(const char *extra)
{
    jt_error err = {0};
    if (setup(extra, &err) != JT_OK) {
        fail_msg("setup failed: %s:%d: %s", err.path, err.line, err.message);
    }
}

static bool ends_with(const char *s, const char *end)
{
    size_t n = strlen(s), m = strlen(end);
    return n >= m && strcmp(s + n - m, end) == 0;
}

/* Setup refused at path_end:line (0: any line) with a message holding what. */
static void expect_refused(const char *extra, const char *path_end, int line, const char *what)
{
    jt_error err = {0};
    jt_status st = setup(extra, &err);
    if (st != JT_ERR_INPUT || !ends_with(err.path, path_end) || strstr(err.message, what) == NULL ||
        (line > 0 && err.line != line)) {
        fail_msg("got %d %s:%d: %s (wanted ...%s:%d, '%s')", st, err.path, err.line, err.message,
                 path_end, line, what);
    }
}

/* The trimmed value of keypath in the case's file rel (plain or .gz). */
static void case_value(const char *rel, const char *keypath, char *out, size_t size)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/cases/a10_b0/%s", root, rel);
    char *text = read_any(path);
    jt_foam_entry e;
    jt_error err = {0};
    assert_int_equal(jt_foam_find(path, text, strlen(text), keypath, &e, &err), JT_OK);
    if (!e.found) {
        fail_msg("no %s in %s:\n%s", keypath, path, text);
    }
    size_t b = e.value_begin, n = e.value_end - b;
    while (n > 0 && (text[b] == ' ' || text[b] == '\n')) {
        b++, n--;
    }
    while (n > 0 && (text[b + n - 1] == ' ' || text[b + n - 1] == '\n')) {
        n--;
    }
    snprintf(out, size, "%.*s", (int)n, text + b);
    free(text);
}

static bool case_has(const char *rel, const char *keypath)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/cases/a10_b0/%s", root, rel);
    char *text = read_any(path);
    jt_foam_entry e;
    jt_error err = {0};
    assert_int_equal(jt_foam_find(path, text, strlen(text), keypath, &e, &err), JT_OK);
    free(text);
    return e.found;
}

static void assert_case_value(const char *rel, const char *keypath, const char *want)
{
    char v[512];
    case_value(rel, keypath, v, sizeof v);
    assert_string_equal(v, want);
}

/* U at alpha 10 deg, 40 m/s, x aft, z up, as setup prints it */
static void assert_freestream(const char *rel, const char *keypath)
{
    char v[512];
    case_value(rel, keypath, v, sizeof v);
    double u[3], a = 10 * JT_PI / 180;
    assert_int_equal(sscanf(v, "uniform (%lf %lf %lf)", &u[0], &u[1], &u[2]), 3);
    assert_close(u[0], 40 * cos(a), 1e-12);
    assert_close(u[1], 0, 1e-12);
    assert_close(u[2], 40 * sin(a), 1e-12);
}

/* ---- the freestream spellings ---- */

/* On the far field, each spelling keeps its type and its other keys; freestreamValue is the
 * case's, and what would hold the template's own inflow (value, freestreamBC) goes. */
static void test_farfield_spellings(void **state)
{
    (void)state;
    static const struct {
        const char *field, *entry, *type, *kept_key, *kept;
    } cases[] = {
        /* openfoam.com v1912 and later, openfoam.org 5 and later */
        {"U",
         "{ type freestreamVelocity; freestreamValue uniform (25.75 3.62 0); "
         "value uniform (25.75 3.62 0); }",
         "freestreamVelocity", NULL, NULL},
        /* the 2.x-4.x spelling, and freestream as every version still has it */
        {"U", "{ type freestream; freestreamValue uniform (25.75 3.62 0); phi phi; }", "freestream",
         "phi", "phi"},
        /* freestream taking its value from another condition (v1912, openfoam.org 6+) */
        {"U", "{ type freestream; freestreamBC { type fixedValue; value uniform (1 0 0); } }",
         "freestream", NULL, NULL},
        /* another type on the far field becomes freestreamVelocity */
        {"U", "{ type fixedValue; value uniform (3 0 0); }", "freestreamVelocity", NULL, NULL},
        /* p: v1912 */
        {"p", "{ type freestreamPressure; freestreamValue $internalField; }", "freestreamPressure",
         NULL, NULL},
        /* p: v2006+ and openfoam.org 6+ (supersonic, the velocity's name) */
        {"p", "{ type freestreamPressure; freestreamValue uniform 0; supersonic false; U U; }",
         "freestreamPressure", "supersonic", "false"},
        /* p: 2.x-4.x, a zero-gradient-like condition with no value */
        {"p", "{ type freestreamPressure; }", "freestreamPressure", NULL, NULL},
        {"p", "{ type freestream; freestreamValue uniform 0; }", "freestream", NULL, NULL},
        {"p", "{ type zeroGradient; }", "freestreamPressure", NULL, NULL},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        bool u = strcmp(cases[i].field, "U") == 0;
        fresh_template();
        write_fields("0", u ? cases[i].entry : plain_inlet_u, plain_outlet_u,
                     u ? plain_inlet_p : cases[i].entry);
        expect_ok("");
        char key[128];
        snprintf(key, sizeof key, "0/%s", cases[i].field);
        assert_case_value(key, "boundaryField/inlet/type", cases[i].type);
        if (u) {
            assert_freestream("0/U", "boundaryField/inlet/freestreamValue");
        } else {
            assert_case_value("0/p", "boundaryField/inlet/freestreamValue", "$internalField");
        }
        assert_false(case_has(key, "boundaryField/inlet/value"));
        assert_false(case_has(key, "boundaryField/inlet/freestreamBC"));
        if (cases[i].kept_key != NULL) {
            char kp[128];
            snprintf(kp, sizeof kp, "boundaryField/inlet/%s", cases[i].kept_key);
            assert_case_value(key, kp, cases[i].kept);
        }
        assert_freestream("0/U", "internalField");
    }
}

/* On a patch setup leaves as it is, each spelling is read for the value it holds the inflow
 * to; a `value` only starts the field and is not one. */
static void test_spellings_on_other_patches(void **state)
{
    (void)state;
    static const char *const pass[] = {
        "{ type freestreamVelocity; freestreamValue $internalField; "
        "value uniform (25.75 3.62 0); }",
        "{ type freestream; freestreamValue $internalField; }",
        "{ type freestream; freestreamBC { type fixedValue; value uniform (0 0 0); } }",
        "{ type freestream; freestreamBC { type zeroGradient; } freestreamValue uniform (1 0 "
        "0); }",
        "{ type inletOutlet; inletValue uniform (0 0 0); value uniform (25.75 3.62 0); }",
    };
    for (size_t i = 0; i < sizeof pass / sizeof pass[0]; i++) {
        fresh_template();
        write_fields("0", plain_inlet_u, pass[i], plain_inlet_p);
        expect_ok("");
    }
    static const struct {
        const char *entry, *what;
    } refused[] = {
        {"{ type freestream; freestreamValue uniform (25.75 3.62 0); }",
         "patch 'outlet' keeps a 'freestream' velocity with freestreamValue uniform (25.75 3.62 "
         "0)"},
        {"{ type freestream; freestreamBC { type fixedValue; value uniform (5 0 0); } }",
         "patch 'outlet' keeps a 'fixedValue' velocity with value uniform (5 0 0)"},
        {"{ type freestreamVelocity; value uniform (0 0 0); }",
         "keeps a 'freestreamVelocity' velocity with no value"},
        {"{ type freestreamPressure; freestreamValue uniform 0; }",
         "keeps a 'freestreamPressure' velocity Jettison cannot check"},
    };
    for (size_t i = 0; i < sizeof refused / sizeof refused[0]; i++) {
        fresh_template();
        write_fields("0", plain_inlet_u, refused[i].entry, plain_inlet_p);
        expect_refused("", "template/0/U", 0, refused[i].what);
    }
}

/* ---- 0.orig and compressed fields ---- */

/* A template with 0.orig/ and no 0/ (as the tutorials ship, for their Allrun to copy): the
 * case's 0/ is written from it, and the case holds no 0.orig/, whose freestream would be the
 * template's. */
static void test_zero_orig(void **state)
{
    (void)state;
    fresh_template();
    write_fields("0.orig", "{ type freestream; freestreamValue uniform (10 0 0); }", plain_outlet_u,
                 plain_inlet_p);
    write_at("template/0.orig/nut", "FoamFile { object nut; }\ninternalField uniform 0;\n");
    expect_ok("");
    assert_freestream("0/U", "boundaryField/inlet/freestreamValue");
    assert_case_value("0/nut", "internalField", "uniform 0");
    char path[1024];
    path_of("cases/a10_b0/0.orig", path, sizeof path);
    assert_int_not_equal(access(path, F_OK), 0);
}

/* 0/U.gz and 0/p.gz are read, and written back compressed (no plain U beside them: OpenFOAM
 * would read that first). */
static void test_compressed_fields(void **state)
{
    (void)state;
    fresh_template();
    write_fields("0", plain_inlet_u, plain_outlet_u, plain_inlet_p);
    char u[1024], p[1024];
    path_of("template/0/U", u, sizeof u);
    path_of("template/0/p", p, sizeof p);
    char *tu = jt_test_read_file(u), *tp = jt_test_read_file(p);
    assert_int_equal(unlink(u), 0);
    assert_int_equal(unlink(p), 0);
    write_gz("template/0/U.gz", tu);
    write_gz("template/0/p.gz", tp);
    free(tu);
    free(tp);
    expect_ok("");
    assert_freestream("0/U.gz", "boundaryField/inlet/freestreamValue");
    assert_freestream("0/U.gz", "internalField");
    assert_case_value("0/p.gz", "boundaryField/inlet/type", "freestreamPressure");
    path_of("cases/a10_b0/0/U", u, sizeof u);
    assert_int_not_equal(access(u, F_OK), 0);
    path_of("cases/a10_b0/0/U.gz", u, sizeof u);
    FILE *f = fopen(u, "rb");
    assert_non_null(f);
    assert_true(fgetc(f) == 0x1f && fgetc(f) == 0x8b); /* gzip's magic */
    fclose(f);
    /* a field that is neither */
    path_of("template/0/U.gz", u, sizeof u);
    assert_int_equal(unlink(u), 0);
    jt_error err = {0};
    assert_int_equal(setup("", &err), JT_ERR_IO);
    assert_true(ends_with(err.path, "template/0/U"));
    assert_non_null(strstr(err.message, "cannot open (nor U.gz)"));
}

/* ---- #include, #includeEtc, macros, groups ---- */

static const char included_u[] =
    "#include \"include/initialConditions\"\n"
    "internalField uniform $flowVelocity;\n"
    "boundaryField\n{\n"
    "    #includeEtc \"caseDicts/setConstraintTypes\"\n"
    "    #include \"include/fixedInlet\"\n"
    "    outlet { type inletOutlet; inletValue uniform $still; value $internalField; }\n"
    "    ground { type fixedValue; value $internalField; }\n"
    "    bikeGroup { type noSlip; }\n"
    "    #include \"include/sides\"\n"
    "}\n";

/* The motorBike tutorial's forms: initial conditions, the inlet and the sides in included
 * files, macros for the values, the body's patches through their group. */
static void write_included_template(const char *etc_dir)
{
    fresh_template();
    char text[4096];
    snprintf(text, sizeof text, "%s%s", header_u, included_u);
    write_at("template/0.orig/U", text);
    snprintf(text, sizeof text,
             "%s#include \"include/initialConditions\"\ninternalField uniform $pressure;\n"
             "boundaryField\n{\n    #includeEtc \"caseDicts/setConstraintTypes\"\n"
             "    inlet { type zeroGradient; }\n    outlet { type fixedValue; value "
             "$internalField; }\n    ground { type zeroGradient; }\n"
             "    bikeGroup { type zeroGradient; }\n    #include \"include/sides\"\n}\n",
             header_p);
    write_at("template/0.orig/p", text);
    write_at("template/0.orig/include/initialConditions",
             "flowVelocity (20 0 0);\npressure 0;\nstill (0 0 0);\n");
    write_at("template/0.orig/include/fixedInlet",
             "// the inlet\ninlet\n{\n    type  fixedValue;\n    value $internalField;\n}\n");
    write_at("template/0.orig/include/sides", "sides { type symmetryPlane; }\n");
    write_at("etc/caseDicts/setConstraintTypes",
             "empty { type empty; }\nsymmetryPlane { type symmetryPlane; }\n");
    (void)etc_dir;
}

static const char etc_env[] = "  environment: {WM_PROJECT_DIR: %s}\n";

static void env_extra(char *out, size_t size, const char *project_dir)
{
    char dir[1024];
    path_of(project_dir, dir, sizeof dir);
    snprintf(out, size, etc_env, dir);
}

static void test_includes(void **state)
{
    (void)state;
    char extra[1200];
    env_extra(extra, sizeof extra, "."); /* #includeEtc reads <root>/etc */
    write_included_template(NULL);
    expect_ok(extra);
    /* the inlet came from include/fixedInlet: its text is put in place in the case's U and
     * rewritten; the included file, which other fields may share, is copied as it is */
    assert_case_value("0/U", "boundaryField/inlet/type", "freestreamVelocity");
    assert_freestream("0/U", "boundaryField/inlet/freestreamValue");
    assert_freestream("0/U", "internalField");
    assert_case_value("0/U", "boundaryField/outlet/inletValue", "uniform $still");
    assert_case_value("0/U", "boundaryField/bikeGroup/type", "noSlip");
    assert_case_value("0/include/fixedInlet", "inlet/type", "fixedValue");
    char path[1024];
    snprintf(path, sizeof path, "%s/cases/a10_b0/0/U", root);
    char *u = jt_test_read_file(path);
    assert_non_null(strstr(u, "// #include \"include/fixedInlet\" (put in place by jettison "
                              "cfd setup)\n// the inlet\ninlet\n"));
    assert_non_null(strstr(u, "#include \"include/initialConditions\"\n"));
    assert_non_null(strstr(u, "    #include \"include/sides\"\n"));
    assert_non_null(strstr(u, "#includeEtc \"caseDicts/setConstraintTypes\""));
    free(u);
    assert_case_value("0/p", "boundaryField/inlet/type", "freestreamPressure");
    assert_case_value("0/p", "internalField", "uniform $pressure");
}

/* What the check finds through includes, macros and groups, at the included file's line. */
static void test_include_refusals(void **state)
{
    (void)state;
    char extra[1200];
    env_extra(extra, sizeof extra, ".");
    write_included_template(NULL);
    write_at("template/0.orig/include/initialConditions",
             "flowVelocity (20 0 0);\npressure 0;\nstill (0 0 1);\n");
    expect_refused(extra, "template/0.orig/U", 9,
                   "patch 'outlet' keeps a 'inletOutlet' velocity with inletValue uniform "
                   "$still, which is uniform (0 0 1)");
    write_included_template(NULL);
    write_at("template/0.orig/include/sides",
             "sides { type symmetryPlane; }\nbikeGroup { type fixedValue; value uniform (1 0 "
             "0); }\n");
    /* the group written again in an included file: OpenFOAM would merge the two */
    expect_refused(extra, "template/0.orig/include/sides", 2,
                   "the patch 'bikeGroup' has a second entry (the first at ");
    write_included_template(NULL);
    char *held = jt_test_replace_all(included_u, "bikeGroup { type noSlip; }",
                                     "bikeGroup { type fixedValue; value uniform (1 0 0); }");
    char text[4096];
    snprintf(text, sizeof text, "%s%s", header_u, held);
    free(held);
    write_at("template/0.orig/U", text);
    expect_refused(extra, "template/0.orig/U", 0,
                   "patch 'bike_frame' (through its group 'bikeGroup') keeps a 'fixedValue' "
                   "velocity with value uniform (1 0 0)");
    write_included_template(NULL);
    write_at("template/0.orig/include/fixedInlet", "\"in.*\" { type fixedValue; value "
                                                   "$internalField; }\n");
    expect_refused(extra, "template/0.orig/U", 0,
                   "no entry for the far-field patch 'inlet' (cfd.farfield) of its own");
    write_included_template(NULL);
    char path[1024];
    path_of("template/0.orig/include/fixedInlet", path, sizeof path);
    assert_int_equal(unlink(path), 0);
    expect_refused(extra, "template/0.orig/U", 8, "#include \"include/fixedInlet\": no such file");
    write_included_template(NULL);
    env_extra(extra, sizeof extra, "nowhere"); /* a WM_PROJECT_DIR without etc/ */
    expect_refused(extra, "template/0.orig/U", 7,
                   "#includeEtc \"caseDicts/setConstraintTypes\": OpenFOAM's etc folder is not "
                   "found");
    write_at("nowhere/etc/caseDicts/README", "");
    expect_refused(extra, "template/0.orig/U", 7,
                   "#includeEtc \"caseDicts/setConstraintTypes\": no such file");
    env_extra(extra, sizeof extra, ".");
    write_at("elsewhere/sides", "sides { type symmetryPlane; }\n");
    write_included_template(NULL);
    write_at("template/0.orig/include/sides", "#include \"../../../elsewhere/sides\"\n");
    expect_refused(extra, "template/0.orig/include/sides", 1,
                   "outside the template's system/, constant/ and initial fields");
    write_included_template(NULL);
    write_at("template/0.orig/include/sides", "#include \"$HOME/sides\"\n");
    expect_refused(extra, "template/0.orig/include/sides", 1,
                   "Jettison expands only $FOAM_CASE, <case>, <system> and <constant>");
    write_at("template/0.orig/include/sides", "#include \"$FOAM_CASE/0.orig/include/s2\"\n");
    write_at("template/0.orig/include/s2", "sides { type symmetryPlane; }\n");
    expect_refused(extra, "template/0.orig/include/sides", 1,
                   "reads the template's 0.orig/, which the cases have as 0/");
    write_at("template/0.orig/include/sides", "#include \"<constant>/s2\"\n");
    write_at("template/constant/s2", "sides { type symmetryPlane; }\n");
    expect_ok(extra);
}

/* The template's SHA-256 as the case's marker records it. */
static void marker_digest(char *out, size_t size)
{
    char path[1024];
    path_of("cases/a10_b0/jettison.case", path, sizeof path);
    char *text = jt_test_read_file(path);
    const char *at = strstr(text, "template_sha256: ");
    assert_non_null(at);
    snprintf(out, size, "%.64s", at + strlen("template_sha256: "));
    free(text);
}

/* A file the cases read from outside the template (an absolute #include, #includeEtc) is in
 * the template's digest: changed, it makes the cases stale as a changed template file does,
 * where the digest of the template's own files alone would keep results computed with the old
 * one. A file beside it that nothing includes changes nothing. */
static void test_outside_includes_in_digest(void **state)
{
    (void)state;
    char extra[1200], sides[1024], text[1100], d0[65], d1[65], d2[65], d3[65];
    env_extra(extra, sizeof extra, ".");
    write_included_template(NULL);
    write_at("elsewhere/sides", "sides { type symmetryPlane; }\n");
    write_at("elsewhere/unused", "nothing\n");
    path_of("elsewhere/sides", sides, sizeof sides);
    snprintf(text, sizeof text, "#include \"%s\"\n", sides);
    write_at("template/0.orig/include/sides", text);
    expect_ok(extra);
    marker_digest(d0, sizeof d0);
    write_at("elsewhere/unused", "still nothing\n");
    expect_ok(extra);
    marker_digest(d1, sizeof d1);
    assert_string_equal(d0, d1);
    write_at("elsewhere/sides", "sides { type symmetryPlane; } // edited\n");
    expect_ok(extra);
    marker_digest(d2, sizeof d2);
    assert_string_not_equal(d1, d2);
    write_at("etc/caseDicts/setConstraintTypes",
             "empty { type empty; }\nsymmetryPlane { type symmetryPlane; }\n"
             "wedge { type wedge; }\n");
    expect_ok(extra);
    marker_digest(d3, sizeof d3);
    assert_string_not_equal(d2, d3);
    /* the case was rewritten: it includes the file by the same absolute name */
    char path[1024];
    path_of("cases/a10_b0/0/include/sides", path, sizeof path);
    char *copied = jt_test_read_file(path);
    assert_string_equal(copied, text);
    free(copied);
}

/* OpenFOAM's motorBike tutorial (Debian's openfoam-examples) as a template: its background mesh
 * made by blockMesh (the bike's surface is not in the package, and snappyHexMesh would take
 * minutes), setup only. */
static void test_motorbike_tutorial(void **state)
{
    (void)state;
    const char *dir = getenv("JT_OPENFOAM_TUTORIALS");
    char src[1024], dst[1024];
    snprintf(src, sizeof src, "%s/incompressible/simpleFoam/motorBike",
             dir != NULL ? dir : "/usr/share/doc/openfoam-examples/examples");
    if (access(src, F_OK) != 0 || !jt_test_on_path("blockMesh")) {
        if (getenv("JT_REQUIRE_OPENFOAM") != NULL) {
            fail_msg("the motorBike tutorial (%s) or blockMesh is absent", src);
        }
        printf("SKIPPED: the motorBike tutorial or blockMesh is not installed\n");
        skip();
    }
    path_of("motorBike", dst, sizeof dst);
    const char *cp[] = {"/bin/cp", "-r", src, dst, NULL};
    assert_int_equal(jt_test_run(cp, NULL, NULL), 0);
    write_at("bike.yaml", "cfd:\n  template: motorBike\n  work_dir: bike-cases\n"
                          "  angles: [[0, 0], [5, 0]]\n  speed: 20 m/s\n  density: 1 kg/m3\n"
                          "  cfd_axes: [aft, right, up]\n  farfield: inlet\n"
                          "  patches: [lowerWall]\n  mesh: {commands: [[blockMesh]]}\n"
                          "  commands: [[true]]\n");
    char cfg[1024];
    path_of("bike.yaml", cfg, sizeof cfg);
    jt_test_output r = jt_test_cli("cfd", "setup", cfg, NULL);
    if (r.code != 0) {
        fail_msg("cfd setup: %s", r.err);
    }
    jt_test_output_free(&r);
    char path[1024];
    path_of("bike-cases/a5_b0/0/U", path, sizeof path);
    char *text = jt_test_read_file(path);
    jt_foam_entry e;
    jt_error err = {0};
    assert_int_equal(
        jt_foam_find(path, text, strlen(text), "boundaryField/inlet/freestreamValue", &e, &err),
        JT_OK);
    assert_true(e.found);
    double u[3], a = 5 * JT_PI / 180;
    assert_int_equal(sscanf(text + e.value_begin, " uniform (%lf %lf %lf)", &u[0], &u[1], &u[2]),
                     3);
    assert_close(u[0], 20 * cos(a), 1e-12);
    assert_close(u[2], 20 * sin(a), 1e-12);
    assert_non_null(strstr(text, "// #include \"include/fixedInlet\" (put in place"));
    assert_non_null(strstr(text, "#include \"include/frontBackUpperPatches\""));
    free(text);
    path_of("bike-cases/a5_b0/0/include/fixedInlet", path, sizeof path);
    assert_true(access(path, F_OK) == 0);
}

static int group_setup(void **state)
{
    (void)state;
    jt_test_mkdtemp(root, sizeof root);
    return 0;
}

static int group_teardown(void **state)
{
    (void)state;
    jt_test_rmtree(root);
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_farfield_spellings),
        cmocka_unit_test(test_spellings_on_other_patches),
        cmocka_unit_test(test_zero_orig),
        cmocka_unit_test(test_compressed_fields),
        cmocka_unit_test(test_includes),
        cmocka_unit_test(test_include_refusals),
        cmocka_unit_test(test_outside_includes_in_digest),
        cmocka_unit_test(test_motorbike_tutorial),
    };
    return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
