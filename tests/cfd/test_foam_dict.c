/* The OpenFOAM dictionary scanner that cfd setup edits the user's files with: entries found
 * through comments, strings, words with parentheses, directives and code blocks; text outside
 * the edited entry kept byte for byte; malformed files rejected with their line. */
#include "jt_test.h"

#include "cfd/foam_dict.h"

#include <stdlib.h>
#include <string.h>

static const char dict[] =
    "/*--------------------------------*- C++ -*----------------------------------*\\\n"
    "  a banner with { braces } and ; semicolons\n"
    "\\*---------------------------------------------------------------------------*/\n"
    "FoamFile { version 2.0; format ascii; class volVectorField; object U; }\n"
    "#include \"include/initialConditions\"\n"
    "dimensions [0 1 -1 0 0 0 0];\n"
    "internalField uniform (1 2 3); // the old value\n"
    "boundaryField\n"
    "{\n"
    "    \"(wall|body).*\" { type noSlip; }\n"
    "    inlet { type codedFixedValue; code #{ if (x) { y; } #}; value uniform (0 0 0); }\n"
    "    farfield\n"
    "    {\n"
    "        type freestreamVelocity; /* ; } */\n"
    "        freestreamValue uniform (9 0 1);\n"
    "    }\n"
    "}\n"
    "divSchemes { div(phi,U) bounded Gauss linearUpwind grad(U); }\n";

static jt_foam_entry find(const char *key)
{
    jt_foam_entry e;
    jt_error err = {0};
    assert_int_equal(jt_foam_find("U", dict, strlen(dict), key, &e, &err), JT_OK);
    return e;
}

static void assert_value(const jt_foam_entry *e, const char *want)
{
    assert_true(e->found);
    size_t n = e->value_end - e->value_begin;
    char got[256];
    snprintf(got, sizeof got, "%.*s", (int)n, dict + e->value_begin);
    assert_string_equal(got, want);
}

static void test_finds_entries(void **state)
{
    (void)state;
    jt_foam_entry e = find("internalField");
    assert_false(e.is_dict);
    assert_int_equal(e.line, 7);
    assert_value(&e, " uniform (1 2 3)");
    e = find("boundaryField/farfield/freestreamValue");
    assert_value(&e, " uniform (9 0 1)");
    assert_int_equal(e.line, 15);
    e = find("boundaryField/farfield");
    assert_true(e.is_dict);
    assert_int_equal(dict[e.value_begin], '{');
    assert_int_equal(dict[e.value_end - 1], '}');
    e = find("boundaryField/(wall|body).*/type");
    assert_value(&e, " noSlip");
    e = find("boundaryField/inlet/value");
    assert_value(&e, " uniform (0 0 0)");
    e = find("divSchemes/div(phi,U)");
    assert_value(&e, " bounded Gauss linearUpwind grad(U)");
    e = find("dimensions");
    assert_value(&e, " [0 1 -1 0 0 0 0]");
}

static void test_absent_entries(void **state)
{
    (void)state;
    assert_false(find("boundaryField/outlet").found);
    assert_false(find("farfield").found); /* only inside boundaryField */
    assert_false(find("internalField/x").found);
    assert_false(find("boundaryField/body").found); /* regular expressions are not followed */
}

static void test_splice_keeps_the_rest(void **state)
{
    (void)state;
    jt_foam_entry e = find("internalField");
    char *out = jt_foam_splice(dict, strlen(dict), e.value_begin, e.value_end, " uniform (4 5 6)");
    assert_non_null(out);
    assert_int_equal(strlen(out), strlen(dict));
    assert_memory_equal(out, dict, e.value_begin);
    assert_string_equal(out + e.value_end, dict + e.value_end);
    jt_foam_entry again;
    jt_error err = {0};
    assert_int_equal(jt_foam_find("U", out, strlen(out), "internalField", &again, &err), JT_OK);
    assert_memory_equal(out + again.value_begin, " uniform (4 5 6)", 16);
    free(out);
}

static void expect_format_error(const char *text, int line)
{
    jt_foam_entry e;
    jt_error err = {0};
    assert_int_equal(jt_foam_find("bad", text, strlen(text), "x/y", &e, &err), JT_ERR_FORMAT);
    assert_string_equal(err.path, "bad");
    assert_int_equal(err.line, line);
}

static void test_malformed(void **state)
{
    (void)state;
    expect_format_error("a 1;\nq\n{\n  r 2;\n", 3);            /* brace never closed */
    expect_format_error("a 1;\nb 2\n}\n", 2);                 /* no ';' before the '}' */
    expect_format_error("a \"never closed;\n", 1);
    expect_format_error("a 1;\n/* open comment\nb 2;\n", 2);
    expect_format_error("a 1;\nb #{ code without end\n", 2);
}

static void test_boundary_patches(void **state)
{
    (void)state;
    char dir[512], path[600];
    jt_test_mkdtemp(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/boundary", dir);
    jt_test_write_file(path,
                       "FoamFile { version 2.0; format ascii; class polyBoundaryMesh; "
                       "object boundary; }\n"
                       "// comment\n"
                       "2\n(\n    farfield\n    {\n        type patch;\n        nFaces 3456;\n"
                       "        startFace 61000;\n    }\n"
                       "    body\n    {\n        type wall;\n"
                       "        inGroups List<word> 2(wall bikeGroup);\n"
                       "        nFaces 72;\n        startFace 64456;\n    }\n)\n");
    jt_foam_patch *p = NULL;
    int n = 0;
    jt_error err = {0};
    assert_int_equal(jt_foam_boundary_patches(path, &p, &n, &err), JT_OK);
    assert_int_equal(n, 2);
    assert_string_equal(p[0].name, "farfield");
    assert_string_equal(p[0].type, "patch");
    assert_string_equal(p[1].name, "body");
    assert_string_equal(p[1].type, "wall");
    assert_int_equal(p[1].line, 11);
    assert_int_equal(p[0].n_groups, 0);
    assert_int_equal(p[1].n_groups, 2); /* a number before a list is no word: 2(a b) is a list */
    assert_string_equal(p[1].groups[0], "wall");
    assert_string_equal(p[1].groups[1], "bikeGroup");
    free(p);
    jt_test_write_file(path, "FoamFile { version 2.0; }\n");
    assert_int_equal(jt_foam_boundary_patches(path, &p, &n, &err), JT_ERR_FORMAT);
    assert_string_equal(err.path, path);
    assert_null(p);
    jt_test_rmtree(dir);
}

/* The entries of a sub-dictionary, and the include directives outside comments and strings. */
static void test_children_and_includes(void **state)
{
    (void)state;
    jt_foam_entry bf, *c = NULL;
    jt_error err = {0};
    assert_int_equal(jt_foam_find("U", dict, strlen(dict), "boundaryField", &bf, &err), JT_OK);
    int n = 0;
    assert_int_equal(jt_foam_children("U", dict, &bf, &c, &n, &err), JT_OK);
    assert_int_equal(n, 3);
    assert_true(c[0].is_pattern && c[0].is_dict);
    assert_int_equal(strncmp(dict + c[0].key_begin, "\"(wall|body).*\"", 15), 0);
    assert_int_equal(c[0].key_end - c[0].key_begin, 15);
    assert_false(c[1].is_pattern);
    assert_int_equal(strncmp(dict + c[2].key_begin, "farfield", 8), 0);
    assert_int_equal(dict[c[2].value_begin], '{');
    assert_int_equal(dict[c[2].value_end - 1], '}');
    free(c);
    static const char inc[] = "// #include \"not/this\"\nx \"#include y\";\n"
                              "#include \"include/a\"\nb { #includeEtc \"caseDicts/c\" }\n";
    jt_foam_directive d;
    assert_int_equal(jt_foam_next_include("U", inc, strlen(inc), 0, 1, &d, &err), JT_OK);
    assert_true(d.found);
    assert_string_equal(d.name, "include");
    assert_string_equal(d.arg, "include/a");
    assert_int_equal(d.line, 3);
    assert_int_equal(strncmp(inc + d.begin, "#include \"include/a\"", d.end - d.begin), 0);
    assert_int_equal(jt_foam_next_include("U", inc, strlen(inc), d.end, d.end_line, &d, &err),
                     JT_OK);
    assert_string_equal(d.name, "includeEtc");
    assert_string_equal(d.arg, "caseDicts/c");
    assert_int_equal(d.line, 4);
    assert_int_equal(jt_foam_next_include("U", inc, strlen(inc), d.end, d.end_line, &d, &err),
                     JT_OK);
    assert_false(d.found);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_finds_entries),
        cmocka_unit_test(test_absent_entries),
        cmocka_unit_test(test_splice_keeps_the_rest),
        cmocka_unit_test(test_malformed),
        cmocka_unit_test(test_boundary_patches),
        cmocka_unit_test(test_children_and_includes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
