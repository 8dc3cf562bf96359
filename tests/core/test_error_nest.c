/* A file an input names that cannot be read is said where it is named (issue 24):
 * jt_error_nest places the lower loader's error at the naming entry, keeping the file's own
 * name and message; jt_cfg_locate_file finds that entry in a document by the file's path. The
 * exact messages a user reads are asserted. */
#include "jt_test.h"

#include "jettison/config.h"
#include "jettison/core.h"

#include <string.h>

static const char *formatted(const jt_error *err)
{
    static char buf[1024];
    return jt_error_format(err, buf, sizeof buf);
}

static void test_nest_whole_file_error(void **state)
{
    (void)state;
    jt_error err = {0};
    jt_status st = jt_fail(&err, JT_ERR_IO, "pods.h5", 0, "",
                           "cannot read a polar file: No such file or directory");
    assert_int_equal(jt_error_nest(&err, "case.yaml", 12, 5, "store.polar"), st);
    assert_string_equal(formatted(&err), "case.yaml:12:5: store.polar: pods.h5: cannot read a "
                                         "polar file: No such file or directory");
    assert_int_equal(err.status, JT_ERR_IO); /* still exit 3: the file is at fault */
    /* the file's own field goes into the message too */
    jt_fail(&err, JT_ERR_INPUT, "store.stl", 0, "fuselage", "the part is not closed");
    jt_error_nest(&err, "case.yaml", 8, 12, "store.inertia");
    assert_string_equal(formatted(&err),
                        "case.yaml:8:12: store.inertia: store.stl: fuselage: the part is not "
                        "closed");
}

static void test_nest_keeps_a_line_of_the_file(void **state)
{
    (void)state;
    /* an error at a line of the named file: that line is the one to fix */
    jt_error err = {0};
    jt_fail_col(&err, JT_ERR_INPUT, "puma.yaml", 14, 9, "helicopter.mass",
                "expected a positive mass");
    assert_int_equal(jt_error_nest(&err, "case.yaml", 5, 9, "helicopter.data"), JT_ERR_INPUT);
    assert_string_equal(formatted(&err),
                        "puma.yaml:14:9: helicopter.mass: expected a positive mass");
    /* an error that knew no file at all takes the entry's place */
    jt_fail(&err, JT_ERR_NOMEM, "", 0, "", "out of memory");
    jt_error_nest(&err, "case.yaml", 5, 9, "helicopter.data");
    assert_string_equal(formatted(&err), "case.yaml:5:9: helicopter.data: out of memory");
}

static void test_locate_file_in_document(void **state)
{
    (void)state;
    static const char text[] = "store:\n"
                               "  polar: pods.h5\n"
                               "clearance:\n"
                               "  helicopter:\n"
                               "    - {file: meshes/fuselage.stl, name: fuselage}\n"
                               "  store: meshes/pod.stl\n";
    jt_cfg *cfg = NULL;
    jt_error err = {0};
    assert_int_equal(jt_cfg_parse(text, strlen(text), "study/case.yaml", &cfg, &err), JT_OK);
    /* the loader saw the joined path, the folder of the case file before the case's name */
    jt_fail(&err, JT_ERR_IO, "study/meshes/fuselage.stl", 0, "",
            "cannot open the mesh: No such file or directory");
    assert_int_equal(jt_cfg_locate_file(cfg, &err), JT_ERR_IO);
    assert_string_equal(formatted(&err),
                        "study/case.yaml:5:14: clearance.helicopter[0].file: "
                        "study/meshes/fuselage.stl: cannot open the mesh: No such file or "
                        "directory");
    jt_fail(&err, JT_ERR_IO, "study/meshes/pod.stl", 0, "", "cannot open the mesh: Permission "
            "denied");
    jt_cfg_locate_file(cfg, &err);
    assert_string_equal(formatted(&err), "study/case.yaml:6:10: clearance.store: "
                                         "study/meshes/pod.stl: cannot open the mesh: "
                                         "Permission denied");
    /* a file the document does not name (another helicopter's, --helicopter) stays as it is */
    jt_fail(&err, JT_ERR_IO, "other/heli.stl", 0, "", "cannot open the mesh: No such file or "
            "directory");
    jt_cfg_locate_file(cfg, &err);
    assert_string_equal(formatted(&err), "other/heli.stl: cannot open the mesh: No such file or "
                                         "directory");
    jt_cfg_destroy(cfg);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nest_whole_file_error),
        cmocka_unit_test(test_nest_keeps_a_line_of_the_file),
        cmocka_unit_test(test_locate_file_in_document),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
