/* JSBSim table export.
 * Oracles: an independent XML parser (Python's xml.etree, run with Debian's python3) must accept
 * the file, find one 2-D table per coefficient with aero/alpha-deg rows and aero/beta-deg
 * columns, and read back every grid value bit for bit (the file prints %.17g); special
 * characters in the polar's name must survive as text. Without python3 the test is skipped,
 * except under CI, where it fails. */
#define _POSIX_C_SOURCE 200809L
#include "jt_test.h"
#include "polar/polar_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char SCRIPT[] =
    "import sys, xml.etree.ElementTree as ET\n"
    "root = ET.parse(sys.argv[1]).getroot()\n"
    "assert root.tag == 'aerodynamics', root.tag\n"
    "print(root.get('name'))\n"
    "for f in root.findall('function'):\n"
    "    t = f.find('table')\n"
    "    iv = [(v.get('lookup'), v.text) for v in t.findall('independentVar')]\n"
    "    assert iv == [('row', 'aero/alpha-deg'), ('column', 'aero/beta-deg')], iv\n"
    "    lines = [l.split() for l in t.find('tableData').text.strip().splitlines()]\n"
    "    print(f.get('name'), len(lines) - 1, len(lines[0]))\n"
    "    for row in lines[1:]:\n"
    "        assert len(row) == len(lines[0]) + 1\n"
    "        print(' '.join(row))\n";

static jt_polar *make_polar(void)
{
    jt_polar *p = NULL;
    assert_int_equal(jt_polar_alloc(15, &p, NULL), JT_OK);
    snprintf(p->name, sizeof p->name, "pod <A&B> \"x\" 'y'");
    snprintf(p->version, sizeof p->version, "%s", jt_version());
    for (int i = 0; i < p->n_alpha; i++) {
        for (int j = 0; j < p->n_beta; j++) {
            for (int k = 0; k < JT_NCOEF; k++) {
                /* values with long decimal expansions, to test the round trip */
                p->values[k][i * p->n_beta + j] = sin(0.1 * i + k) / 3.0 + cos(0.07 * j) / 7.0;
            }
        }
    }
    return p;
}

static bool python_available(void)
{
    return access(JT_PYTHON, X_OK) == 0;
}

static void test_jsbsim_round_trip(void **state)
{
    (void)state;
    if (!python_available()) {
        if (getenv("CI") != NULL) {
            fail_msg("%s not found: the XML check needs it under CI", JT_PYTHON);
        }
        skip();
    }
    char dir[256], xml[320], script[320];
    jt_test_mkdtemp(dir, sizeof dir);
    snprintf(xml, sizeof xml, "%s/p.xml", dir);
    snprintf(script, sizeof script, "%s/check.py", dir);
    jt_test_write_file(script, SCRIPT);
    jt_polar *p = make_polar();
    jt_error err = {0};
    assert_int_equal(jt_polar_export_jsbsim(p, xml, &err), JT_OK);
    const char *argv[] = {JT_PYTHON, script, xml, NULL};
    char *out = NULL, *errs = NULL;
    int rc = jt_test_run(argv, &out, &errs);
    if (rc != 0) {
        fail_msg("the XML check failed (%d): %s", rc, errs != NULL ? errs : "");
    }
    char *line = out, *next;
    next = strchr(line, '\n');
    *next = '\0';
    assert_string_equal(line, "pod <A&B> \"x\" 'y'");
    line = next + 1;
    for (int k = 0; k < JT_NCOEF; k++) {
        char want[128];
        snprintf(want, sizeof want, "aero/coefficient/pod__A_B___x___y_/%s %d %d", jt_coef_name(k),
                 p->n_alpha, p->n_beta);
        next = strchr(line, '\n');
        *next = '\0';
        assert_string_equal(line, want);
        line = next + 1;
        for (int i = 0; i < p->n_alpha; i++) {
            char *end = NULL;
            double a = strtod(line, &end);
            assert_true(a == p->alpha_deg[i]);
            for (int j = 0; j < p->n_beta; j++) {
                double v = strtod(end, &end);
                assert_true(v == p->values[k][i * p->n_beta + j]);
            }
            line = strchr(end, '\n') + 1;
        }
    }
    free(out);
    free(errs);
    jt_polar_destroy(p);
    jt_test_rmtree(dir);
}

static void test_jsbsim_bad_path(void **state)
{
    (void)state;
    jt_polar *p = make_polar();
    jt_error err = {0};
    assert_int_equal(jt_polar_export_jsbsim(p, "/nonexistent-folder/p.xml", &err), JT_ERR_IO);
    assert_non_null(strstr(err.path, "/nonexistent-folder/p.xml"));
    jt_polar_destroy(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_jsbsim_round_trip),
        cmocka_unit_test(test_jsbsim_bad_path),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
