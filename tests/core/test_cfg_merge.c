/* Merging YAML documents and their canonical hash. Oracle: the YAML texts written in each test,
 * their lines counted by hand (1-based); merge rules as stated in jettison/config.h. */
#include "jt_test.h"
#include "jettison/config.h"

#include <stdlib.h>
#include <string.h>

static jt_cfg *parse_as(const char *text, const char *name)
{
    jt_cfg *cfg = NULL;
    jt_error err;
    jt_error_clear(&err);
    if (jt_cfg_parse(text, strlen(text), name, &cfg, &err) != JT_OK) {
        fail_msg("parse of %s failed: %d:%d %s", name, err.line, err.column, err.message);
    }
    return cfg;
}

static jt_cfg *merge_ok(const jt_cfg *base, const jt_cfg_node *overlay, const char *const *skip)
{
    jt_cfg *out = NULL;
    jt_error err;
    jt_error_clear(&err);
    if (jt_cfg_merge(base, overlay, skip, &out, &err) != JT_OK) {
        fail_msg("merge failed: %s", err.message);
    }
    return out;
}

static const char *const base_text =
    "store:\n"                 /* 1 */
    "  mass: 250 kg\n"         /* 2 */
    "  inertia:\n"             /* 3 */
    "    ixx: 10\n"            /* 4 */
    "    iyy: 20\n"            /* 5 */
    "  points: [1, 2, 3]\n"    /* 6 */
    "  name: old\n"            /* 7 */
    "simulation:\n"            /* 8 */
    "  duration: 2 s\n"        /* 9 */
    "envelope:\n"              /* 10 */
    "  series: []\n";          /* 11 */

/* The override sits deep in its own document, as an envelope series' override does. */
static const char *const over_text =
    "envelope:\n"                      /* 1 */
    "  series:\n"                      /* 2 */
    "    - override:\n"                /* 3 */
    "        store:\n"                 /* 4 */
    "          mass: 300 kg\n"         /* 5 */
    "          inertia: {izz: 30}\n"   /* 6 */
    "          points: [9]\n"          /* 7 */
    "          name: {first: a}\n"     /* 8 */
    "        extra: 1.5\n";            /* 9 */

static const jt_cfg_node *override_of(const jt_cfg *over)
{
    const jt_cfg_node *series = jt_cfg_get(jt_cfg_get(jt_cfg_root(over), "envelope"), "series");
    return jt_cfg_get(jt_cfg_at(series, 0), "override");
}

static void test_merge_rules(void **state)
{
    /* Oracle: the rules in config.h applied by hand to the two texts above. */
    (void)state;
    jt_cfg *base = parse_as(base_text, "case.yaml");
    jt_cfg *over = parse_as(over_text, "env.yaml");
    jt_cfg *m = merge_ok(base, override_of(over), NULL);
    const jt_cfg_node *root = jt_cfg_root(m);
    const jt_cfg_node *store = jt_cfg_get(root, "store");
    /* scalar replaced */
    assert_string_equal(jt_cfg_node_scalar(jt_cfg_get(store, "mass")), "300 kg");
    /* nested maps merged: base's keys first, the new one after */
    const jt_cfg_node *inertia = jt_cfg_get(store, "inertia");
    assert_int_equal(jt_cfg_size(inertia), 3);
    assert_string_equal(jt_cfg_key_at(inertia, 0), "ixx");
    assert_string_equal(jt_cfg_key_at(inertia, 1), "iyy");
    assert_string_equal(jt_cfg_key_at(inertia, 2), "izz");
    assert_string_equal(jt_cfg_node_scalar(jt_cfg_get(inertia, "ixx")), "10");
    assert_string_equal(jt_cfg_node_scalar(jt_cfg_get(inertia, "izz")), "30");
    /* sequence replaced, not merged item by item */
    const jt_cfg_node *points = jt_cfg_get(store, "points");
    assert_int_equal(jt_cfg_size(points), 1);
    assert_string_equal(jt_cfg_node_scalar(jt_cfg_at(points, 0)), "9");
    /* a map over a scalar replaces it */
    const jt_cfg_node *name = jt_cfg_get(store, "name");
    assert_int_equal(jt_cfg_node_kind(name), JT_CFG_MAP);
    assert_string_equal(jt_cfg_node_scalar(jt_cfg_get(name, "first")), "a");
    /* untouched sections kept, a new top-level key appended after base's */
    assert_int_equal(jt_cfg_size(root), 4);
    assert_string_equal(jt_cfg_key_at(root, 0), "store");
    assert_string_equal(jt_cfg_key_at(root, 1), "simulation");
    assert_string_equal(jt_cfg_key_at(root, 2), "envelope");
    assert_string_equal(jt_cfg_key_at(root, 3), "extra");
    assert_string_equal(jt_cfg_node_scalar(jt_cfg_get(jt_cfg_get(root, "simulation"),
                                                      "duration")),
                        "2 s");
    /* the result's path and text are base's */
    size_t len = 0, base_len = 0;
    assert_string_equal(jt_cfg_path(m), "case.yaml");
    assert_memory_equal(jt_cfg_text(m, &len), jt_cfg_text(base, &base_len), base_len);
    assert_int_equal(len, base_len);
    jt_cfg_destroy(m);
    jt_cfg_destroy(over);
    jt_cfg_destroy(base);
}

static void test_merge_keeps_places(void **state)
{
    /* Oracle: lines and fields counted by hand in the texts above; overridden values name the
     * override's place, kept ones base's, after both inputs are gone. */
    (void)state;
    jt_cfg *base = parse_as(base_text, "case.yaml");
    jt_cfg *over = parse_as(over_text, "env.yaml");
    jt_cfg *m = merge_ok(base, override_of(over), NULL);
    jt_cfg_destroy(over);
    jt_cfg_destroy(base);
    const jt_cfg_node *store = jt_cfg_get(jt_cfg_root(m), "store");
    const jt_cfg_node *mass = jt_cfg_get(store, "mass");
    assert_int_equal(jt_cfg_node_line(mass), 5);
    assert_int_equal(jt_cfg_node_column(mass), 17);
    assert_string_equal(jt_cfg_node_field(mass), "envelope.series[0].override.store.mass");
    assert_string_equal(jt_cfg_node_file(mass), "env.yaml");
    const jt_cfg_node *inertia = jt_cfg_get(store, "inertia");
    /* a merged map stays base's (a block map starts at its first key) */
    assert_int_equal(jt_cfg_node_line(inertia), 4);
    assert_int_equal(jt_cfg_node_column(inertia), 5);
    assert_string_equal(jt_cfg_node_field(inertia), "store.inertia");
    assert_string_equal(jt_cfg_node_file(inertia), "case.yaml");
    assert_int_equal(jt_cfg_node_line(jt_cfg_get(inertia, "ixx")), 4);
    assert_int_equal(jt_cfg_node_line(jt_cfg_get(inertia, "izz")), 6);
    assert_string_equal(jt_cfg_node_field(jt_cfg_get(inertia, "izz")),
                        "envelope.series[0].override.store.inertia.izz");
    assert_int_equal(jt_cfg_node_line(jt_cfg_at(jt_cfg_get(store, "points"), 0)), 7);
    /* a typed getter's complaint about an overridden value points at the override */
    jt_error err;
    jt_error_clear(&err);
    double d = 0;
    assert_int_equal(jt_cfg_double(store, "name", true, &d, &err), JT_ERR_INPUT);
    assert_string_equal(err.path, "env.yaml");
    assert_int_equal(err.line, 8);
    assert_string_equal(err.field, "envelope.series[0].override.store.name");
    /* a merge of a merge keeps the names of both files after the first result is gone */
    jt_cfg *again = merge_ok(m, NULL, NULL);
    jt_cfg_destroy(m);
    store = jt_cfg_get(jt_cfg_root(again), "store");
    assert_string_equal(jt_cfg_node_file(jt_cfg_get(store, "mass")), "env.yaml");
    assert_string_equal(jt_cfg_node_file(jt_cfg_get(store, "inertia")), "case.yaml");
    assert_string_equal(jt_cfg_path(again), "case.yaml");
    jt_cfg_destroy(again);
}

static void test_merged_values_readable(void **state)
{
    /* Oracle: 300 kg and 1.5 as written in the override; 10 from base. */
    (void)state;
    jt_cfg *base = parse_as(base_text, "case.yaml");
    jt_cfg *over = parse_as(over_text, "env.yaml");
    jt_cfg *m = merge_ok(base, override_of(over), NULL);
    jt_cfg_destroy(over);
    jt_units *u = NULL;
    jt_error err;
    jt_error_clear(&err);
    assert_int_equal(jt_units_create(&u, &err), JT_OK);
    const jt_cfg_node *root = jt_cfg_root(m), *store = jt_cfg_get(root, "store");
    double mass = 0, extra = 0;
    int ixx = 0;
    assert_int_equal(jt_cfg_quantity(store, "mass", true, u, "kg", "kg", &mass, &err), JT_OK);
    assert_close(mass, 300.0, 0.0);
    assert_int_equal(jt_cfg_double(root, "extra", true, &extra, &err), JT_OK);
    assert_close(extra, 1.5, 0.0);
    assert_int_equal(jt_cfg_int(jt_cfg_get(store, "inertia"), "ixx", true, &ixx, &err), JT_OK);
    assert_int_equal(ixx, 10);
    jt_units_destroy(u);
    jt_cfg_destroy(m);
    jt_cfg_destroy(base);
}

static void test_merge_skip_and_self(void **state)
{
    /* Oracle: the skip list drops base's 'envelope'; an overlay from base's own document. */
    (void)state;
    static const char *const skip[] = {"envelope", NULL};
    jt_cfg *base = parse_as(base_text, "case.yaml");
    jt_cfg *m = merge_ok(base, NULL, skip);
    assert_int_equal(jt_cfg_size(jt_cfg_root(m)), 2);
    assert_null(jt_cfg_get(jt_cfg_root(m), "envelope"));
    assert_non_null(jt_cfg_get(jt_cfg_root(m), "store"));
    jt_cfg_destroy(m);
    /* the same document's simulation map merged over its root: a new top key 'duration' */
    m = merge_ok(base, jt_cfg_get(jt_cfg_root(base), "simulation"), skip);
    jt_cfg_destroy(base);
    const jt_cfg_node *root = jt_cfg_root(m);
    assert_int_equal(jt_cfg_size(root), 3);
    assert_string_equal(jt_cfg_key_at(root, 2), "duration");
    assert_string_equal(jt_cfg_node_field(jt_cfg_get(root, "duration")), "simulation.duration");
    jt_cfg_destroy(m);
}

static void test_merge_needs_map(void **state)
{
    /* Oracle: 'points' (line 6, column 11) is a sequence; 'mass' a scalar. */
    (void)state;
    jt_cfg *base = parse_as(base_text, "case.yaml");
    const jt_cfg_node *store = jt_cfg_get(jt_cfg_root(base), "store");
    jt_cfg *m = NULL;
    jt_error err;
    jt_error_clear(&err);
    assert_int_equal(jt_cfg_merge(base, jt_cfg_get(store, "points"), NULL, &m, &err),
                     JT_ERR_INPUT);
    assert_null(m);
    assert_string_equal(err.path, "case.yaml");
    assert_int_equal(err.line, 6);
    assert_int_equal(err.column, 11);
    assert_string_equal(err.field, "store.points");
    jt_error_clear(&err);
    assert_int_equal(jt_cfg_merge(base, jt_cfg_get(store, "mass"), NULL, &m, &err), JT_ERR_INPUT);
    assert_int_equal(err.line, 2);
    jt_cfg_destroy(base);
}

static void hash_of(const char *text, char hex[65])
{
    jt_cfg *cfg = parse_as(text, "h.yaml");
    jt_cfg_node_hash(jt_cfg_root(cfg), hex);
    jt_cfg_destroy(cfg);
}

static void assert_same_hash(const char *a, const char *b)
{
    char ha[65], hb[65];
    hash_of(a, ha);
    hash_of(b, hb);
    if (strcmp(ha, hb) != 0) {
        fail_msg("hashes differ for\n%s\nand\n%s", a, b);
    }
}

static void assert_other_hash(const char *a, const char *b)
{
    char ha[65], hb[65];
    hash_of(a, ha);
    hash_of(b, hb);
    if (strcmp(ha, hb) == 0) {
        fail_msg("hashes equal for\n%s\nand\n%s", a, b);
    }
}

static void test_hash_ignores_form(void **state)
{
    /* Oracle: the texts hold the same values, written differently. */
    (void)state;
    assert_same_hash("a: 1\nb: {c: x, d: [1, 2]}\n", "b:\n  d:\n    - 1\n    - 2\n  c: x\na: 1\n");
    assert_same_hash("a: 1 # one\nb: two\n", "# header\na: 1\n\nb: two   # the second\n");
    assert_same_hash("a: '5'\nb: \"x y\"\n", "a: 5\nb: x y\n");
    assert_same_hash("{}", "");
    char h[65], empty[65];
    hash_of("", empty);
    jt_cfg_node_hash(NULL, h);
    assert_string_equal(h, empty);
    assert_int_equal(strlen(h), 64);
}

static void test_hash_sees_values(void **state)
{
    /* Oracle: each pair differs in one value, order of a sequence, kind, or where text ends. */
    (void)state;
    assert_other_hash("a: 1\nb: 2\n", "a: 1\nb: 3\n");
    assert_other_hash("s: [1, 2, 3]\n", "s: [2, 1, 3]\n");
    assert_other_hash("s: x\n", "s: [x]\n");
    assert_other_hash("s: {}\n", "s: []\n");
    assert_other_hash("s: ''\n", "s: {}\n");
    assert_other_hash("s: [ab, c]\n", "s: [a, bc]\n");
    assert_other_hash("ab: c\n", "a: bc\n");
    assert_other_hash("a: {b: 1}\n", "a: {b: 1, c: 2}\n");
    assert_other_hash("a: 1\n", "b: 1\n");
}

static void hash_except(const char *text, char hex[65])
{
    static const char *const skip[] = {"note", "limit", NULL};
    jt_cfg *cfg = parse_as(text, "h.yaml");
    jt_cfg_node_hash_except(jt_cfg_root(cfg), skip, hex);
    jt_cfg_destroy(cfg);
}

static void test_hash_except(void **state)
{
    /* Oracle: a document with the skipped keys, at any depth, hashes as the one without them;
     * a skipped key's name is still seen elsewhere (a value) and other keys still count. */
    (void)state;
    char a[65], b[65], plain[65];
    hash_except("a: 1\nnote: x\nb: {c: 2, limit: 30 deg, d: [{limit: 1, e: 3}]}\n", a);
    hash_of("a: 1\nb: {c: 2, d: [{e: 3}]}\n", plain);
    assert_string_equal(a, plain);
    hash_except("a: 1\nb: {c: 2, d: [{e: 3}]}\n", b);
    assert_string_equal(b, plain);
    hash_except("a: limit\nb: {c: 2}\n", a);
    hash_except("a: note\nb: {c: 2}\n", b);
    assert_string_not_equal(a, b);
    hash_except("a: 1\nb: {c: 2, limit: 5}\n", a);
    hash_except("a: 1\nb: {c: 3, limit: 5}\n", b);
    assert_string_not_equal(a, b);
    hash_of("a: 1\nnote: x\n", a);
    hash_of("a: 1\n", b);
    assert_string_not_equal(a, b); /* without skip every key counts */
}

static void test_hash_of_merge(void **state)
{
    /* Oracle: the merged document equals, value for value, the text written out by hand. */
    (void)state;
    jt_cfg *base = parse_as("a: 1\nb: {c: 2, d: 3}\ne: [1]\n", "b.yaml");
    jt_cfg *over = parse_as("b: {d: 4, f: 5}\ne: [2, 3]\n", "o.yaml");
    jt_cfg *m = merge_ok(base, jt_cfg_root(over), NULL);
    char hm[65], hw[65];
    jt_cfg_node_hash(jt_cfg_root(m), hm);
    hash_of("e: [2, 3]\nb: {f: 5, c: 2, d: 4}\na: 1\n", hw);
    assert_string_equal(hm, hw);
    jt_cfg_destroy(m);
    jt_cfg_destroy(over);
    jt_cfg_destroy(base);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_merge_rules),
        cmocka_unit_test(test_merge_keeps_places),
        cmocka_unit_test(test_merged_values_readable),
        cmocka_unit_test(test_merge_skip_and_self),
        cmocka_unit_test(test_merge_needs_map),
        cmocka_unit_test(test_hash_ignores_form),
        cmocka_unit_test(test_hash_sees_values),
        cmocka_unit_test(test_hash_of_merge),
        cmocka_unit_test(test_hash_except),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
