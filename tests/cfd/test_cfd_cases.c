/* cfd setup / run / status / collect on a template with a stand-in mesh and stand-in programs
 * (true, false, sleep), so every path of the runner is exercised without OpenFOAM; the real
 * OpenFOAM run is test_cfd_openfoam.c. */
#define _XOPEN_SOURCE 700 /* M_PI, readlink, gethostname */
#include "jt_test.h"

#include "jettison/cfd.h"
#include "jettison/polar_job.h"
#include "jettison/units.h"

#include "cfd/foam_dict.h"

#include <dirent.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static char root[512];

static void write_at(const char *rel, const char *text)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", root, rel);
    for (char *p = path + strlen(root) + 1; (p = strchr(p, '/')) != NULL; p++) {
        *p = '\0';
        mkdir(path, 0755);
        *p = '/';
    }
    jt_test_write_file(path, text);
}

static const char field_u[] =
    "FoamFile { version 2.0; format ascii; class volVectorField; object U; }\n"
    "dimensions [0 1 -1 0 0 0 0];\ninternalField uniform (0 0 0);\n"
    "boundaryField\n{\n    farfield { type freestreamVelocity; freestreamValue uniform (0 0 0); }\n"
    "    body { type noSlip; }\n}\n";
static const char field_p[] =
    "FoamFile { version 2.0; format ascii; class volScalarField; object p; }\n"
    "dimensions [0 2 -2 0 0 0 0];\ninternalField uniform 0;\n"
    "boundaryField\n{\n    farfield { type zeroGradient; }\n    body { type zeroGradient; }\n}\n";
static const char boundary[] =
    "FoamFile { version 2.0; format ascii; class polyBoundaryMesh; object boundary; }\n"
    "2\n(\n    farfield { type patch; nFaces 10; startFace 100; }\n"
    "    body { type wall; nFaces 4; startFace 110; }\n)\n";

static void make_template(void)
{
    write_at("template/system/controlDict",
             "FoamFile { version 2.0; format ascii; class dictionary; object controlDict; }\n"
             "application simpleFoam;\nstartTime 0;\nendTime 100;\ndeltaT 1;\n");
    write_at("template/0/U", field_u);
    write_at("template/0/p", field_p);
    write_at("template/constant/transportProperties", "nu 1e-5;\n");
    write_at("template/constant/polyMesh/boundary", boundary);
}

/* the settings tests vary */
static const char *speed = "40 m/s", *patches = "[body]";

static void write_config(const char *extra)
{
    char text[4096];
    snprintf(text, sizeof text,
             "cfd:\n  template: template\n  work_dir: cases\n"
             "  angles: [[10, 0], [0, 30], [-90, 0]]\n  speed: %s\n"
             "  density: 1.225 kg/m3\n  cfd_axes: [aft, right, up]\n  patches: %s\n"
             "  cofr: [1.2, 0, 0]\n  probes: [[0, 0, 1]]\n  iterations: 50\n%s",
             speed, patches, extra);
    write_at("case.yaml", text);
}

static jt_status load(jt_cfd_job **job, jt_error *err)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/case.yaml", root);
    jt_units *u = NULL;
    jt_status st = jt_units_create(&u, err);
    if (st == JT_OK) {
        st = jt_cfd_job_load(path, u, job, err);
    }
    jt_units_destroy(u);
    return st;
}

static jt_cfd_job *setup_with(const char *extra)
{
    write_config(extra);
    jt_cfd_job *job = NULL;
    jt_error err = {0};
    assert_int_equal(load(&job, &err), JT_OK);
    assert_int_equal(jt_cfd_setup(job, NULL, NULL, &err), JT_OK);
    return job;
}

static int group_setup(void **state)
{
    (void)state;
    jt_test_mkdtemp(root, sizeof root);
    make_template();
    return 0;
}

static int group_teardown(void **state)
{
    (void)state;
    jt_test_rmtree(root);
    return 0;
}

static int fresh_cases(void **state)
{
    (void)state;
    char path[1024];
    snprintf(path, sizeof path, "%s/cases", root);
    jt_test_rmtree(path);
    return 0;
}

/* The value of keypath in a case's file, read back through the dictionary scanner. */
static void read_entry(const char *dir, const char *rel, const char *keypath, char *out,
                       size_t size)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, rel);
    char *text = jt_test_read_file(path);
    assert_non_null(text);
    jt_foam_entry e;
    jt_error err = {0};
    assert_int_equal(jt_foam_find(path, text, strlen(text), keypath, &e, &err), JT_OK);
    assert_true(e.found);
    const char *v = text + e.value_begin;
    int n = (int)(e.value_end - e.value_begin);
    for (; n > 0 && (*v == ' ' || *v == '\n'); v++, n--) {
    }
    while (n > 0 && (v[n - 1] == ' ' || v[n - 1] == '\n')) {
        n--;
    }
    snprintf(out, size, "%.*s", n, v); /* trimmed */
    free(text);
}

static void assert_velocity(const char *dir, const char *keypath, double x, double y, double z)
{
    char v[256];
    read_entry(dir, "0/U", keypath, v, sizeof v);
    double u[3];
    assert_int_equal(sscanf(v, " uniform (%lf %lf %lf)", &u[0], &u[1], &u[2]), 3);
    assert_close(u[0], x, 1e-12);
    assert_close(u[1], y, 1e-12);
    assert_close(u[2], z, 1e-12);
}

static void test_setup_writes_cases(void **state)
{
    (void)state;
    jt_cfd_job *job = setup_with("  commands: [[true]]\n");
    assert_int_equal(jt_cfd_job_count(job), 3);
    /* U_cfd = V (cos a cos b, -sin b, sin a cos b) with x aft, z up (docs/frames.md) */
    jt_cfd_case c = jt_cfd_job_case(job, 0);
    assert_string_equal(c.name, "a10_b0");
    double a = 10 * M_PI / 180, b = 30 * M_PI / 180;
    assert_velocity(c.dir, "internalField", 40 * cos(a), 0, 40 * sin(a));
    assert_velocity(c.dir, "boundaryField/farfield/freestreamValue", 40 * cos(a), 0, 40 * sin(a));
    assert_velocity(jt_cfd_job_case(job, 1).dir, "internalField", 40 * cos(b), -40 * sin(b), 0);
    assert_velocity(jt_cfd_job_case(job, 2).dir, "internalField", 0, 0, -40); /* from above */
    char v[512];
    read_entry(c.dir, "0/U", "boundaryField/body/type", v, sizeof v);
    assert_string_equal(v, "noSlip");
    read_entry(c.dir, "0/p", "boundaryField/farfield/type", v, sizeof v);
    assert_string_equal(v, "freestreamPressure");
    read_entry(c.dir, "system/controlDict", "endTime", v, sizeof v);
    assert_string_equal(v, "50");
    read_entry(c.dir, "system/controlDict", "functions/jettisonForces/CofR", v, sizeof v);
    assert_string_equal(v, "(1.2 0 0)");
    read_entry(c.dir, "system/controlDict", "functions/jettisonForces/patches", v, sizeof v);
    assert_string_equal(v, "(body)");
    read_entry(c.dir, "system/controlDict", "functions/jettisonProbes/fields", v, sizeof v);
    assert_string_equal(v, "(U p)");
    /* one mesh for all cases */
    char link[1024], target[1024] = "";
    snprintf(link, sizeof link, "%s/constant/polyMesh", c.dir);
    assert_true(readlink(link, target, sizeof target - 1) > 0);
    assert_non_null(strstr(target, "/template/constant/polyMesh"));
    jt_cfd_status s;
    jt_error err = {0};
    assert_int_equal(jt_cfd_case_status(job, 0, &s, &err), JT_OK);
    assert_int_equal(s.state, JT_CFD_READY);
    snprintf(link, sizeof link, "%s/slurm.sh", jt_cfd_job_work_dir(job));
    char *script = jt_test_read_file(link);
    assert_non_null(strstr(script, "#SBATCH --array=0-2\n"));
    assert_non_null(strstr(script, "cfd run --index \"$SLURM_ARRAY_TASK_ID\" '"));
    free(script);
    jt_cfd_job_destroy(job);
}

static int count_calls;
static void count_progress(void *ctx, const jt_cfd_job *job, int i, const jt_cfd_status *st,
                           int finished, int total)
{
    (void)ctx, (void)job, (void)i, (void)finished, (void)total;
    assert_int_equal(st->state, JT_CFD_DONE);
    count_calls++;
}

static void test_run_is_resumable(void **state)
{
    (void)state;
    jt_cfd_job *job = setup_with("  commands: [[true], [true]]\n");
    jt_cfd_run_opts o = jt_cfd_run_opts_default();
    o.jobs = 2;
    o.progress = count_progress;
    int failed = -1;
    jt_error err = {0};
    count_calls = 0;
    assert_int_equal(jt_cfd_run(job, &o, &failed, &err), JT_OK);
    assert_int_equal(failed, 0);
    assert_int_equal(count_calls, 3);
    char log[1024];
    snprintf(log, sizeof log, "%s/log.true.2", jt_cfd_job_case(job, 1).dir);
    char *second = jt_test_read_file(log); /* the second command has its own log */
    assert_non_null(second);
    free(second);
    count_calls = 0;
    assert_int_equal(jt_cfd_run(job, &o, &failed, &err), JT_OK); /* all done: nothing to run */
    assert_int_equal(count_calls, 0);
    assert_int_equal(jt_cfd_collect(job, &err), JT_OK);
    char table_path[1024];
    snprintf(table_path, sizeof table_path, "%s/angles.csv", jt_cfd_job_work_dir(job));
    jt_angle_table t = {0};
    assert_int_equal(jt_angle_table_load(table_path, &t, &err), JT_OK);
    assert_int_equal(t.n, 3);
    assert_close(t.rows[1].alpha_deg, 0, 0);
    assert_close(t.rows[1].beta_deg, 30, 0);
    assert_string_equal(t.rows[2].case_dir, jt_cfd_job_case(job, 2).dir);
    jt_angle_table_free(&t);
    jt_cfd_job_destroy(job);

    /* a changed freestream makes every case stale; setup rewrites them, run reruns them */
    speed = "45 m/s";
    write_config("  commands: [[true], [true]]\n  timeout: 1 min\n");
    speed = "40 m/s";
    assert_int_equal(load(&job, &err), JT_OK);
    jt_cfd_status s;
    assert_int_equal(jt_cfd_case_status(job, 0, &s, &err), JT_OK);
    assert_int_equal(s.state, JT_CFD_STALE);
    assert_int_equal(jt_cfd_collect(job, &err), JT_ERR_INPUT);
    count_calls = 0;
    assert_int_equal(jt_cfd_run(job, &o, &failed, &err), JT_OK);
    assert_int_equal(count_calls, 3);
    jt_cfd_job_destroy(job);
}

static void assert_failed(const jt_cfd_job *job, int i, const char *detail)
{
    jt_cfd_status s;
    jt_error err = {0};
    assert_int_equal(jt_cfd_case_status(job, i, &s, &err), JT_OK);
    assert_int_equal(s.state, JT_CFD_FAILED);
    if (strstr(s.detail, detail) == NULL) {
        fail_msg("detail '%s' lacks '%s'", s.detail, detail);
    }
}

static void test_failures_are_reported(void **state)
{
    (void)state;
    jt_cfd_job *job = setup_with("  commands: [[true], [false]]\n");
    int failed = 0;
    jt_error err = {0};
    jt_cfd_run_opts o = jt_cfd_run_opts_default();
    int only[] = {0, 2};
    o.only = only;
    o.n_only = 2;
    assert_int_equal(jt_cfd_run(job, &o, &failed, &err), JT_OK);
    assert_int_equal(failed, 2);
    assert_failed(job, 0, "false exited with status 1");
    assert_failed(job, 0, "/a10_b0/log.false");
    jt_cfd_status s;
    assert_int_equal(jt_cfd_case_status(job, 1, &s, &err), JT_OK);
    assert_int_equal(s.state, JT_CFD_READY); /* not selected */
    assert_int_equal(jt_cfd_collect(job, &err), JT_ERR_INPUT);
    assert_non_null(strstr(err.message, "3 of 3 cases are not done"));
    assert_non_null(strstr(err.message, "a10_b0 failed"));
    assert_non_null(strstr(err.message, "a0_b30 ready"));
    jt_cfd_job_destroy(job);

    fresh_cases(NULL);
    job = setup_with("  commands: [[no-such-program-for-jettison]]\n");
    o.n_only = 1;
    assert_int_equal(jt_cfd_run(job, &o, &failed, &err), JT_OK);
    assert_failed(job, 0, "exited with status 127");
    char log[1024];
    snprintf(log, sizeof log, "%s/log.no-such-program-for-jettison", jt_cfd_job_case(job, 0).dir);
    char *text = jt_test_read_file(log);
    assert_non_null(strstr(text, "cannot run 'no-such-program-for-jettison'"));
    free(text);
    jt_cfd_job_destroy(job);

    /* a solver that diverges dies of SIGFPE (OpenFOAM traps floating-point exceptions) */
    fresh_cases(NULL);
    job = setup_with("  commands: [[python3, -c, 'import os; os.kill(os.getpid(), 8)']]\n");
    assert_int_equal(jt_cfd_run(job, &o, &failed, &err), JT_OK);
    assert_failed(job, 0, "python3 was killed by signal 8 (Floating point exception)");
    jt_cfd_job_destroy(job);

    fresh_cases(NULL);
    job = setup_with("  commands: [[sleep, '30']]\n  timeout: 0.2 s\n");
    assert_int_equal(jt_cfd_run(job, &o, &failed, &err), JT_OK);
    assert_failed(job, 0, "ran past the timeout of 0.2 s");
    jt_cfd_job_destroy(job);
}

static void test_interrupted_case_is_rerun(void **state)
{
    (void)state;
    jt_cfd_job *job = setup_with("  commands: [[true]]\n");
    pid_t gone = fork();
    if (gone == 0) {
        _exit(0);
    }
    waitpid(gone, NULL, 0);
    char host[128] = "", path[1024], text[512];
    gethostname(host, sizeof host - 1);
    snprintf(path, sizeof path, "%s/jettison.status", jt_cfd_job_case(job, 1).dir);
    snprintf(text, sizeof text, "state: running\npid: %ld\nhost: %s\ncommand: simpleFoam\n",
             (long)gone, host);
    jt_test_write_file(path, text);
    jt_cfd_status s;
    jt_error err = {0};
    assert_int_equal(jt_cfd_case_status(job, 1, &s, &err), JT_OK);
    assert_int_equal(s.state, JT_CFD_INTERRUPTED);
    snprintf(text, sizeof text, "state: running\npid: %ld\nhost: %s\ncommand: simpleFoam\n",
             (long)getpid(), host);
    jt_test_write_file(path, text);
    assert_int_equal(jt_cfd_case_status(job, 1, &s, &err), JT_OK);
    assert_int_equal(s.state, JT_CFD_RUNNING);
    snprintf(text, sizeof text, "state: running\npid: %ld\nhost: %s\ncommand: simpleFoam\n",
             (long)gone, host);
    jt_test_write_file(path, text);
    int failed = 0;
    assert_int_equal(jt_cfd_run(job, NULL, &failed, &err), JT_OK);
    assert_int_equal(jt_cfd_case_status(job, 1, &s, &err), JT_OK);
    assert_int_equal(s.state, JT_CFD_DONE);
    jt_cfd_job_destroy(job);
}

static bool ends_with(const char *s, const char *end)
{
    size_t n = strlen(s), m = strlen(end);
    return n >= m && strcmp(s + n - m, end) == 0;
}

/* Loads a config with extra keys and expects an input error at the given line naming what. */
static void expect_config_error(const char *extra, const char *path_end, int line,
                                const char *what)
{
    write_config(extra);
    jt_cfd_job *job = NULL;
    jt_error err = {0};
    jt_status st = load(&job, &err);
    if (st == JT_OK) {
        st = jt_cfd_setup(job, NULL, NULL, &err);
    }
    assert_int_equal(st, JT_ERR_INPUT);
    if (!ends_with(err.path, path_end) || strstr(err.message, what) == NULL ||
        (line > 0 && err.line != line)) {
        fail_msg("got %s:%d: %s (wanted ...%s:%d, '%s')", err.path, err.line, err.message,
                 path_end, line, what);
    }
    jt_cfd_job_destroy(job);
}

/* A template as OpenFOAM's airFoil2D tutorial has it: two freestream patches, inlet and outlet,
 * a wall, and front and back (symmetry planes here: test_2d_mesh has the empty ones); `outlet`
 * is the text of the outlet's U entry. */
static void write_two_patch_template(const char *outlet)
{
    char u[2048];
    snprintf(u, sizeof u,
             "FoamFile { version 2.0; format ascii; class volVectorField; object U; }\n"
             "dimensions [0 1 -1 0 0 0 0];\ninternalField uniform (25.75 3.62 0);\n"
             "boundaryField\n{\n"
             "    inlet { type freestreamVelocity; freestreamValue $internalField; }\n"
             "    %s\n    walls { type noSlip; }\n    frontAndBack { type symmetryPlane; }\n}\n",
             outlet);
    write_at("template/0/U", u);
    write_at("template/0/p",
             "FoamFile { version 2.0; format ascii; class volScalarField; object p; }\n"
             "dimensions [0 2 -2 0 0 0 0];\ninternalField uniform 0;\nboundaryField\n{\n"
             "    inlet { type freestreamPressure; freestreamValue $internalField; }\n"
             "    outlet { type freestreamPressure; freestreamValue $internalField; }\n"
             "    walls { type zeroGradient; }\n    frontAndBack { type symmetryPlane; }\n}\n");
    write_at("template/constant/polyMesh/boundary",
             "FoamFile { version 2.0; format ascii; class polyBoundaryMesh; object boundary; }\n"
             "4\n(\n    inlet { type patch; nFaces 10; startFace 100; }\n"
             "    outlet { type patch; nFaces 10; startFace 110; }\n"
             "    walls { type wall; nFaces 4; startFace 120; }\n"
             "    frontAndBack { type symmetryPlane; nFaces 40; startFace 124; }\n)\n");
}

/* Several far-field patches are each rewritten; a patch setup does not rewrite must not hold
 * the inflow to a velocity of its own. The trap: the tutorial saved by a GUI keeps the outlet's
 * freestreamValue at its own 8 deg, so every case would have its own angle at the inlet and 8
 * deg at the outlet, and the polar built from them would be wrong with nothing to show it. */
static void test_farfield_patches(void **state)
{
    (void)state;
    const char *follows = "outlet { type freestreamVelocity; freestreamValue $internalField; }";
    write_two_patch_template(follows);
    patches = "[walls]";
    jt_cfd_job *job = setup_with("  farfield: [inlet, outlet]\n  commands: [[true]]\n");
    jt_cfd_case c = jt_cfd_job_case(job, 0);
    double a = 10 * M_PI / 180;
    assert_velocity(c.dir, "boundaryField/inlet/freestreamValue", 40 * cos(a), 0, 40 * sin(a));
    assert_velocity(c.dir, "boundaryField/outlet/freestreamValue", 40 * cos(a), 0, 40 * sin(a));
    char v[256];
    read_entry(c.dir, "0/p", "boundaryField/outlet/type", v, sizeof v);
    assert_string_equal(v, "freestreamPressure");
    jt_cfd_job_destroy(job);
    /* the outlet not named but following internalField (as the tutorial ships): kept as it is */
    job = setup_with("  farfield: inlet\n  commands: [[true]]\n");
    c = jt_cfd_job_case(job, 0);
    read_entry(c.dir, "0/U", "boundaryField/outlet/freestreamValue", v, sizeof v);
    assert_string_equal(v, "$internalField");
    assert_velocity(c.dir, "internalField", 40 * cos(a), 0, 40 * sin(a));
    jt_cfd_job_destroy(job);
    /* the trap, at the line of the value that holds the inflow (line 7 of 0/U) */
    write_two_patch_template("outlet { type freestreamVelocity; "
                             "freestreamValue uniform (25.75 3.62 0); }");
    expect_config_error("  farfield: inlet\n", "template/0/U", 7,
                        "patch 'outlet' keeps a 'freestreamVelocity' velocity with "
                        "freestreamValue uniform (25.75 3.62 0)");
    job = setup_with("  farfield: [inlet, outlet]\n  commands: [[true]]\n"); /* rewritten */
    jt_cfd_job_destroy(job);
    /* an outflow patch whose inflow value is zero is free; a non-zero one holds the inflow */
    write_two_patch_template("outlet { type inletOutlet; inletValue uniform (0 0 0); "
                             "value uniform (0 0 0); }");
    jt_cfd_job_destroy(setup_with("  farfield: inlet\n  commands: [[true]]\n"));
    write_two_patch_template("outlet { type inletOutlet; inletValue uniform (1 0 0); "
                             "value $internalField; }");
    expect_config_error("  farfield: inlet\n", "template/0/U", 7, "inletValue uniform (1 0 0)");
    /* what cannot be checked is refused too: a type Jettison does not know; a patch reached
     * through a regular expression is checked by the entry OpenFOAM gives it */
    write_two_patch_template("outlet { type codedFixedValue; name jet; }");
    expect_config_error("  farfield: inlet\n", "template/0/U", 7, "Jettison cannot check");
    write_two_patch_template("\"(outlet|sides)\" { type zeroGradient; }");
    jt_cfd_job_destroy(setup_with("  farfield: inlet\n  commands: [[true]]\n"));
    write_two_patch_template("\"(outlet|sides)\" { type fixedValue; value uniform (1 0 0); }");
    expect_config_error("  farfield: inlet\n", "template/0/U", 7,
                        "patch 'outlet' (through the regular expression \"(outlet|sides)\") "
                        "keeps a 'fixedValue' velocity with value uniform (1 0 0)");
    write_two_patch_template("\"(outlet|sides\" { type zeroGradient; }");
    expect_config_error("  farfield: inlet\n", "template/0/U", 7,
                        "is not a regular expression Jettison can compile");
    write_two_patch_template("sides { type zeroGradient; }");
    expect_config_error("  farfield: inlet\n", "template/0/U", 0,
                        "no entry for the mesh's patch 'outlet': not by its name, its groups");
    /* the list itself */
    write_two_patch_template(follows);
    expect_config_error("  farfield: []\n", "case.yaml", 12, "expected a list of 1 to 8");
    expect_config_error("  farfield: [inlet, \"a b\"]\n", "case.yaml", 12,
                        "expected a patch name");
    expect_config_error("  farfield: [inlet, sides]\n", "template/0/U", 0,
                        "no entry for the far-field patch 'sides'");
    patches = "[body]";
    make_template();
}

/* The points of a stand-in 2D mesh: on the planes y = 0 and y = 0.1 (normal to CFD y), spread
 * in x and z; ASCII, or binary (the machine's doubles, as OpenFOAM writes them). */
static void write_points_2d(const char *rel, bool binary)
{
    double xyz[18][3];
    int n = 0;
    for (int i = 0; i < 3; i++) {
        for (int k = 0; k < 3; k++) {
            for (int j = 0; j < 2; j++) {
                xyz[n][0] = -1 + 0.9 * i, xyz[n][1] = 0.1 * j, xyz[n][2] = -1 + 0.7 * k;
                n++;
            }
        }
    }
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", root, rel);
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fprintf(f, "FoamFile { version 2.0; format %s; class vectorField; object points; }\n"
               "// the points\n%d\n(", binary ? "binary" : "ascii", n);
    for (int i = 0; i < n; i++) {
        if (binary) {
            assert_int_equal(fwrite(xyz[i], sizeof xyz[i], 1, f), 1);
        } else {
            fprintf(f, "\n(%.6g %.6g %.6g)", xyz[i][0], xyz[i][1], xyz[i][2]);
        }
    }
    fprintf(f, ")\n");
    assert_int_equal(fclose(f), 0);
}

static void expect_2d(const char *angles, int line, const char *what)
{
    char text[2048];
    snprintf(text, sizeof text,
             "cfd:\n  template: template\n  work_dir: cases\n  angles:\n%s  speed: 40 m/s\n"
             "  density: 1.225 kg/m3\n  cfd_axes: [aft, right, up]\n  patches: [body]\n"
             "  commands: [[true]]\n", angles);
    write_at("case.yaml", text);
    jt_cfd_job *job = NULL;
    jt_error err = {0};
    jt_status st = load(&job, &err);
    st = st == JT_OK ? jt_cfd_setup(job, NULL, NULL, &err) : st;
    if (what == NULL) {
        assert_int_equal(st, JT_OK);
    } else if (st != JT_ERR_INPUT || !ends_with(err.path, "case.yaml") || err.line != line ||
               strstr(err.message, what) == NULL) {
        fail_msg("got %d %s:%d: %s (wanted case.yaml:%d, '%s')", st, err.path, err.line,
                 err.message, line, what);
    }
    jt_cfd_job_destroy(job);
}

/* A 2D mesh (empty front and back, here normal to CFD y): an angle pair whose freestream has a
 * y component is refused at its line, before anything is written; the points are read as
 * OpenFOAM writes them, ASCII, gzip-compressed or binary. */
static void test_2d_mesh(void **state)
{
    (void)state;
    write_at("template/0/U", "FoamFile { version 2.0; format ascii; class volVectorField; object "
                             "U; }\ninternalField uniform (0 0 0);\nboundaryField\n{\n"
                             "    farfield { type freestreamVelocity; freestreamValue "
                             "$internalField; }\n    body { type noSlip; }\n"
                             "    frontAndBack { type empty; }\n}\n");
    write_at("template/0/p", "FoamFile { version 2.0; format ascii; class volScalarField; "
                             "object p; }\ninternalField uniform 0;\nboundaryField\n{\n"
                             "    farfield { type zeroGradient; }\n    body { type zeroGradient; }"
                             "\n    frontAndBack { type empty; }\n}\n");
    write_at("template/constant/polyMesh/boundary",
             "FoamFile { version 2.0; format ascii; class polyBoundaryMesh; object boundary; }\n"
             "3\n(\n    farfield { type patch; nFaces 10; startFace 100; }\n"
             "    body { type wall; nFaces 4; startFace 110; }\n"
             "    frontAndBack { type empty; nFaces 40; startFace 114; }\n)\n");
    const char *in_plane = "    - [0, 0]\n    - [10, 0]\n    - [-90, 0]\n";
    const char *off_plane = "    - [0, 0]\n    - [10, 0]\n    - [0, 30]\n";
    const char *what = "alpha 0, beta 30 deg gives the freestream a component along CFD y";
    for (int form = 0; form < 3; form++) { /* ASCII, gzip, binary */
        char gz[1100];
        snprintf(gz, sizeof gz, "%s/template/constant/polyMesh/points.gz", root);
        unlink(gz);
        write_points_2d("template/constant/polyMesh/points", form == 2);
        if (form == 1) {
            char plain[1100];
            snprintf(plain, sizeof plain, "%s/template/constant/polyMesh/points", root);
            const char *zip[] = {"/bin/gzip", "-f", plain, NULL};
            assert_int_equal(jt_test_run(zip, NULL, NULL), 0);
        }
        expect_2d(off_plane, 7, what);
        char cases[1100];
        snprintf(cases, sizeof cases, "%s/cases", root);
        assert_int_not_equal(access(cases, F_OK), 0); /* nothing written */
        expect_2d(in_plane, 0, NULL);
        jt_test_rmtree(cases);
    }
    char path[1100];
    snprintf(path, sizeof path, "%s/template/constant/polyMesh/points", root);
    unlink(path);
    make_template();
}

static void test_bad_configurations(void **state)
{
    (void)state;
    expect_config_error("  iteratons: 5\n", "case.yaml", 12, "iterations");
    expect_config_error("  commands: [simpleFoam]\n", "case.yaml", 12, "[program, arg, ...]");
    expect_config_error("  mesh: {path: no-such-case}\n", "case.yaml", 12, "is not one");
    expect_config_error("  farfield: inlet\n", "template/0/U", 0, "far-field patch 'inlet'");
    write_at("template/0/p", "boundaryField { body { type zeroGradient; } }\n");
    expect_config_error("", "template/0/p", 0, "far-field patch 'farfield'");
    write_at("template/0/p", field_p);
    patches = "[body, fin]";
    expect_config_error("", "polyMesh/boundary", 0, "no patch 'fin'");
    patches = "[body]";
    char poly[1024], moved[1024];
    snprintf(poly, sizeof poly, "%s/template/constant/polyMesh", root);
    snprintf(moved, sizeof moved, "%s/template/constant/polyMesh.away", root);
    assert_int_equal(rename(poly, moved), 0);
    expect_config_error("", "case.yaml", 2, "no mesh");
    assert_int_equal(rename(moved, poly), 0);
    /* an angle outside the ranges is named with its line */
    write_at("case.yaml", "cfd:\n  template: template\n  angles: [[0, 0],\n    [95, 0]]\n"
                          "  speed: 40\n  density: 1.2\n  patches: [body]\n");
    jt_cfd_job *job = NULL;
    jt_error err = {0};
    assert_int_equal(load(&job, &err), JT_ERR_INPUT);
    assert_int_equal(err.line, 4);
    assert_non_null(strstr(err.message, "alpha in [-90, 90]"));
}

/* Runs jt_cfd_setup in a child whose file size limit is limit bytes (SIGXFSZ ignored): a write
 * past it fails with EFBIG, as on a full disk. Returns the status; the error's path and message
 * come back through a pipe (which the limit does not apply to). */
static jt_status setup_with_size_limit(long limit, char *report, size_t size)
{
    int fds[2];
    assert_int_equal(pipe(fds), 0);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        close(fds[0]);
        signal(SIGXFSZ, SIG_IGN);
        struct rlimit rl = {(rlim_t)limit, (rlim_t)limit};
        jt_cfd_job *job = NULL;
        jt_error err = {0};
        jt_status st = setrlimit(RLIMIT_FSIZE, &rl) == 0 ? load(&job, &err) : JT_ERR_INTERNAL;
        if (st == JT_OK) {
            st = jt_cfd_setup(job, NULL, NULL, &err);
        }
        char text[1200];
        int n = snprintf(text, sizeof text, "%s: %s", err.path, err.message);
        ssize_t wrote = write(fds[1], text, n > 0 ? (size_t)n : 0);
        (void)wrote;
        jt_cfd_job_destroy(job);
        _exit((int)st);
    }
    close(fds[1]);
    ssize_t got = read(fds[0], report, size - 1);
    report[got > 0 ? got : 0] = '\0';
    close(fds[0]);
    int status = 0;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFEXITED(status));
    return (jt_status)WEXITSTATUS(status);
}

/* Entries in the work folder (none: setup left nothing half-written, not even its temporary
 * folders, which start with '.'). */
static int entries_in_cases(void)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/cases", root);
    DIR *d = opendir(path);
    assert_non_null(d);
    int n = 0;
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
        n += strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
    }
    closedir(d);
    return n;
}

static bool same_bytes(const char *a, const char *b)
{
    FILE *fa = fopen(a, "rb"), *fb = fopen(b, "rb");
    bool same = fa != NULL && fb != NULL;
    for (int ca = 0, cb = 0; same && ca != EOF;) {
        ca = fgetc(fa);
        cb = fgetc(fb);
        same = ca == cb;
    }
    if (fa != NULL) {
        fclose(fa);
    }
    if (fb != NULL) {
        fclose(fb);
    }
    return same;
}

/* Every file setup writes goes through a temporary file and a rename, and every case and the
 * mesh folder through a temporary folder: a write that fails (here past a file size limit)
 * stops setup with JT_ERR_IO naming the file where it belongs, and leaves no case, no mesh
 * folder and no temporary file. Without the limit the copies are byte for byte, NUL bytes
 * included. Oracle: the listing of the work folder and a byte comparison with the template. */
static void test_full_disk_leaves_nothing_half_written(void **state)
{
    (void)state;
    enum { LIMIT = 4096, BIG = 3 * LIMIT };
    char big[1024];
    snprintf(big, sizeof big, "%s/template/constant/big", root);
    FILE *fp = fopen(big, "wb");
    assert_non_null(fp);
    for (int i = 0; i < BIG; i++) {
        fputc(i % 7 == 0 ? '\0' : 'a' + i % 26, fp); /* binary: NUL bytes inside */
    }
    assert_int_equal(fclose(fp), 0);
    char report[1200];

    write_config("  commands: [[true]]\n"); /* the cases, on the template's mesh */
    assert_int_equal(setup_with_size_limit(LIMIT, report, sizeof report), JT_ERR_IO);
    if (strstr(report, "/cases/a10_b0/constant/big: write failed: File too large") == NULL) {
        fail_msg("unexpected report: %s", report);
    }
    assert_int_equal(entries_in_cases(), 0);

    write_config("  commands: [[true]]\n  mesh:\n    commands: [[true]]\n"); /* the mesh folder */
    assert_int_equal(setup_with_size_limit(LIMIT, report, sizeof report), JT_ERR_IO);
    if (strstr(report, "/cases/mesh/constant/big: write failed: File too large") == NULL) {
        fail_msg("unexpected report: %s", report);
    }
    assert_int_equal(entries_in_cases(), 0);

    write_config("  commands: [[true]]\n");
    assert_int_equal(setup_with_size_limit(1L << 30, report, sizeof report), JT_OK);
    const char *const copied[] = {"constant/big", "constant/transportProperties"};
    for (int i = 0; i < 2; i++) {
        char from[1024], to[1024];
        snprintf(from, sizeof from, "%s/template/%s", root, copied[i]);
        snprintf(to, sizeof to, "%s/cases/a10_b0/%s", root, copied[i]);
        assert_true(same_bytes(from, to));
    }
    assert_int_equal(unlink(big), 0); /* the template of the other tests */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_setup_writes_cases, fresh_cases),
        cmocka_unit_test_setup(test_run_is_resumable, fresh_cases),
        cmocka_unit_test_setup(test_failures_are_reported, fresh_cases),
        cmocka_unit_test_setup(test_interrupted_case_is_rerun, fresh_cases),
        cmocka_unit_test_setup(test_bad_configurations, fresh_cases),
        cmocka_unit_test_setup(test_farfield_patches, fresh_cases),
        cmocka_unit_test_setup(test_2d_mesh, fresh_cases),
        cmocka_unit_test_setup(test_full_disk_leaves_nothing_half_written, fresh_cases),
    };
    return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
