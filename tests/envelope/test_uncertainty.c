/* The uncertainty section (include/jettison/uncertainty.h, docs/uncertainty.md): parsing and
 * its refusals at their lines, key paths, the samples' marginals and strata, zero widths,
 * correlation and groups, determinism, the replay of a sample as an override bit for bit, and
 * the statistics against SciPy 1.10 (values pasted below, each with the call that gave it). */
#include "jt_test.h"

#include "envelope/uq_impl.h"
#include "jettison/config.h"
#include "jettison/uncertainty.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A case; the uncertainty section follows it, "uncertainty:" on line 14. */
static const char CASE[] =
    "store:\n"                                                                    /* 1 */
    "  mass: 300 kg\n"                                                            /* 2 */
    "  cg_offset: [0.1 m, 0, 0.02 m]\n"                                           /* 3 */
    "  inertia: {ixx: 9.4 kg m2, iyy: 161 kg m2, izz: 161 kg m2}\n"               /* 4 */
    "  polar: tank.h5\n"                                                          /* 5 */
    "  release:\n"                                                                /* 6 */
    "    delay: 0.05 s\n"                                                         /* 7 */
    "    ejectors:\n"                                                             /* 8 */
    "      - {point: [0.4 m, 0 m, -0.25 m], force: 10 kN, stroke: 0.1 m}\n"       /* 9 */
    "      - {point: [-0.4 m, 0 m, -0.25 m], force: 10 kN, stroke: 0.1 m}\n"      /* 10 */
    "interaction:\n"                                                              /* 11 */
    "  downwash: true\n"                                                          /* 12 */
    "  factor: 2.5\n"                                                             /* 13 */
    "uncertainty:\n";                                                             /* 14 */

/* The issue's example, lines 15 to 22. */
static const char ISSUE[] =
    "  samples: 200\n"
    "  seed: 1\n"
    "  parameters:\n"
    "    - {key: store.mass, distribution: normal, sigma: 3 %}\n"
    "    - {key: store.release.delay, distribution: uniform, from: 0.03 s, to: 0.08 s}\n"
    "    - {key: \"store.cg_offset[0]\", distribution: normal, sigma: 20 mm}\n"
    "    - {key: \"store.release.ejectors[0].force\", distribution: normal, sigma: 5 %,\n"
    "       truncate: 3}\n";

static jt_units *units;

static int group_setup(void **state)
{
    (void)state;
    jt_error err;
    return jt_units_create(&units, &err) == JT_OK ? 0 : -1;
}

static int group_teardown(void **state)
{
    (void)state;
    jt_units_destroy(units);
    return 0;
}

/* The case with section as its uncertainty; the parse's status. */
static jt_status load(const char *section, jt_cfg **cfg, jt_uq_spec **spec, jt_error *err)
{
    size_t n = strlen(CASE) + strlen(section) + 1;
    char *text = malloc(n);
    assert_non_null(text);
    snprintf(text, n, "%s%s", CASE, section);
    jt_error perr;
    jt_status st = jt_cfg_parse(text, strlen(text), "case.yaml", cfg, &perr);
    free(text);
    if (st != JT_OK) {
        char buf[1024];
        fail_msg("%s", jt_error_format(&perr, buf, sizeof buf));
    }
    const jt_cfg_node *root = jt_cfg_root(*cfg);
    return jt_uq_parse(jt_cfg_get(root, "uncertainty"), root, units, spec, err);
}

static jt_uq_spec *load_ok(const char *section, jt_cfg **cfg)
{
    jt_uq_spec *s = NULL;
    jt_error err;
    jt_status st = load(section, cfg, &s, &err);
    if (st != JT_OK) {
        char buf[1024];
        fail_msg("%s", jt_error_format(&err, buf, sizeof buf));
    }
    return s;
}

/* ---- parsing ----------------------------------------------------------------------------- */

static void test_parse_issue(void **state)
{
    (void)state;
    jt_cfg *cfg = NULL;
    jt_uq_spec *s = load_ok(ISSUE, &cfg);
    assert_int_equal(jt_uq_samples(s), 200);
    assert_int_equal(jt_uq_parameters(s), 4);
    assert_string_equal(jt_uq_key(s, 0), "store.mass");
    assert_string_equal(jt_uq_unit(s, 0), "kg");
    assert_true(jt_uq_nominal(s, 0) == 300.0);
    assert_close(s->p[0].sigma, 9.0, 1e-12);
    assert_string_equal(jt_uq_unit(s, 1), "s");
    assert_true(s->p[1].dist == UQ_UNIFORM && s->p[1].from == 0.03 && s->p[1].to == 0.08);
    assert_string_equal(jt_uq_key(s, 2), "store.cg_offset[0]");
    assert_string_equal(jt_uq_unit(s, 2), "m");
    assert_true(jt_uq_nominal(s, 2) == 0.1);
    assert_close(s->p[2].sigma, 0.02, 1e-15); /* 20 mm in the nominal's m */
    assert_string_equal(jt_uq_key(s, 3), "store.release.ejectors[0].force");
    assert_string_equal(jt_uq_unit(s, 3), "kN");
    assert_true(jt_uq_nominal(s, 3) == 10.0);
    assert_close(s->p[3].sigma, 0.5, 1e-15);
    assert_true(s->p[3].truncate == 3.0);
    assert_int_equal(s->dims, 4);
    assert_null(jt_uq_key(s, 4));
    assert_true(isnan(jt_uq_nominal(s, -1)));
    jt_uq_destroy(s);
    jt_cfg_destroy(cfg);
}

static void test_parse_absent(void **state)
{
    (void)state;
    jt_cfg *cfg = NULL;
    jt_uq_spec *s = (jt_uq_spec *)1;
    jt_error err;
    assert_int_equal(jt_cfg_parse(CASE, strlen(CASE), "case.yaml", &cfg, &err), JT_OK);
    const jt_cfg_node *root = jt_cfg_root(cfg);
    assert_int_equal(jt_uq_parse(NULL, root, units, &s, &err), JT_OK);
    assert_null(s);
    jt_cfg_destroy(cfg);
}

typedef struct bad_case {
    const char *section;
    int line;
    const char *field;
    const char *words[3];
} bad_case;

#define HEAD "  samples: 200\n  parameters:\n" /* lines 15, 16: parameters from line 17 */

static const bad_case BAD[] = {
    {HEAD "    - {key: store.masss, distribution: normal, sigma: 1 kg}\n", 17,
     "uncertainty.parameters[0].key", {"no 'store.masss'", "numeric case key"}},
    {HEAD "    - {key: store.polar, distribution: normal, sigma: 1 %}\n", 17,
     "uncertainty.parameters[0].key", {"'tank.h5'", "number or a quantity", "line 5"}},
    {HEAD "    - {key: store.release, distribution: normal, sigma: 1 %}\n", 17, NULL,
     {"a map", "number or a quantity"}},
    {HEAD "    - {key: \"store.release.ejectors[2].force\", distribution: normal, sigma: 1 %}\n",
     17, NULL, {"has 2 entries", "index 2"}},
    {HEAD "    - {key: store.mass.x, distribution: normal, sigma: 1 %}\n", 17, NULL,
     {"'store.mass' in the case is not a map"}},
    {HEAD "    - {key: store..mass, distribution: normal, sigma: 1 %}\n", 17, NULL,
     {"not a key's path"}},
    {HEAD "    - {key: envelope.series, distribution: normal, sigma: 1 %}\n", 17, NULL,
     {"not its 'envelope' section"}},
    {HEAD "    - {key: store.mass, distribution: normal,\n       sigma: -1 kg}\n", 18,
     "uncertainty.parameters[0].sigma", {"sigma >= 0"}},
    {HEAD "    - {key: store.mass, distribution: normal, sigma: -2 %}\n", 17, NULL,
     {"sigma >= 0"}},
    {HEAD "    - {key: store.release.delay, distribution: uniform, from: 0.08 s,\n"
          "       to: 0.03 s}\n", 18, "uncertainty.parameters[0].to", {"to > from"}},
    {HEAD "    - {key: store.release.delay, distribution: uniform, from: 50 ms,\n"
          "       to: 0.05 s}\n", 18, NULL, {"to > from"}},
    {HEAD "    - {key: store.mass, distribution: normal, sigma: 1 kg}\n"
          "    - {key: store.release.delay, distribution: normal, sigma: 1 ms}\n"
          "    - {key: store.mass, distribution: normal, sigma: 2 kg}\n", 19,
     "uncertainty.parameters[2].key", {"named twice", "line 17"}},
    {"  samples: 0\n  parameters:\n    - {key: store.mass, distribution: normal, sigma: 1 kg}\n",
     15, "uncertainty.samples", {"1 to", "found 0"}},
    {HEAD "    - {key: interaction.factor, distribution: normal, sigma: 1 m}\n", 17,
     "uncertainty.parameters[0].sigma", {"give the nominal a unit"}},
    {HEAD "    - {key: \"store.cg_offset[1]\", distribution: normal, sigma: 20 mm}\n", 17, NULL,
     {"give the nominal a unit"}},
    {HEAD "    - {key: store.mass, distribution: normal, sigma: 2 m}\n", 17, NULL,
     {"cannot be converted to kg"}},
    {HEAD "    - {key: store.mass, distribution: normal, sigma: 2}\n", 17, NULL,
     {"has no unit", "kg"}},
    {HEAD "    - {key: store.mass, distribution: normal}\n", 17, NULL, {"needs 'sigma'"}},
    {HEAD "    - {key: store.mass, distribution: normal, sigma: 1 kg, from: 1 kg}\n", 17,
     "uncertainty.parameters[0].from", {"not from/to"}},
    {HEAD "    - {key: store.mass, distribution: uniform, from: 1 kg, to: 2 kg, sigma: 1 kg}\n",
     17, NULL, {"not sigma"}},
    {HEAD "    - {key: store.mass, distribution: normal, sigma: 1 kg, truncate: 0}\n", 17,
     NULL, {"truncation > 0"}},
    {HEAD "    - {key: store.mass, distribution: lognormal, sigma: 1 kg}\n", 17, NULL,
     {"normal", "uniform"}},
    {HEAD "    - {key: store.mass, distribution: normal, sigmaa: 1 kg}\n", 17, NULL,
     {"sigmaa"}},
    {"  samples: 10\n", 15, NULL, {"missing 'parameters'"}},
    {HEAD "    - {key: store.mass, distribution: normal, sigma: 1 kg}\n"
          "    - {key: store.release.delay, distribution: normal, sigma: 1 ms}\n"
          "  correlation: [[1, 0.5], [0.4, 1]]\n", 19, NULL, {"not symmetric"}},
    {HEAD "    - {key: store.mass, distribution: normal, sigma: 1 kg}\n"
          "    - {key: store.release.delay, distribution: normal, sigma: 1 ms}\n"
          "  correlation: [[1, 0.5], [0.5, 0.9]]\n", 19, NULL, {"1 on its diagonal"}},
    {HEAD "    - {key: store.mass, distribution: normal, sigma: 1 kg}\n"
          "    - {key: store.release.delay, distribution: normal, sigma: 1 ms}\n"
          "  correlation: [[1, 1.5], [1.5, 1]]\n", 19, NULL, {"[-1, 1]"}},
    {HEAD "    - {key: store.mass, distribution: normal, sigma: 1 kg}\n"
          "    - {key: store.release.delay, distribution: normal, sigma: 1 ms}\n"
          "  correlation: [[1, 0.5]]\n", 19, "uncertainty.correlation", {"2 x 2"}},
    {HEAD "    - {key: store.mass, distribution: normal, sigma: 1 kg}\n"
          "    - {key: store.release.delay, distribution: normal, sigma: 1 ms}\n"
          "    - {key: \"store.cg_offset[0]\", distribution: normal, sigma: 1 mm}\n"
          "  correlation: [[1, 0.9, 0.9], [0.9, 1, -0.9], [0.9, -0.9, 1]]\n", 20, NULL,
     {"not positive definite"}},
    {HEAD "    - {key: store.mass, distribution: normal, sigma: 1 kg, group: a}\n"
          "    - {key: store.release.delay, distribution: normal, sigma: 1 ms}\n"
          "  correlation: [[1, 0.5], [0.5, 1]]\n", 17, "uncertainty.parameters[0].group",
     {"not both"}},
};

static void test_bad_inputs(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof BAD / sizeof BAD[0]; i++) {
        jt_cfg *cfg = NULL;
        jt_uq_spec *s = NULL;
        jt_error err;
        jt_error_clear(&err);
        jt_status st = load(BAD[i].section, &cfg, &s, &err);
        print_message("bad input %zu: %s:%d: %s: %s\n", i, err.path, err.line, err.field,
                      err.message);
        jt_test_assert_error(st, &err, .status = JT_ERR_INPUT, .path = "case.yaml",
                             .line = BAD[i].line, .field = BAD[i].field,
                             .message = {BAD[i].words[0], BAD[i].words[1], BAD[i].words[2]});
        assert_null(s);
        jt_cfg_destroy(cfg);
    }
}

static void test_paths(void **state)
{
    (void)state;
    static const char *const good[] = {"store.mass", "store.release.ejectors[0].force",
                                       "a[1][2].b", "store.cg_offset[0]"};
    static const char *const bad[] = {"", ".a", "a.", "a..b", "a[", "a[]", "a[x]", "a[1]b",
                                      "a b", "a[-1]", "a.[0]"};
    uq_step path[UQ_MAX_DEPTH];
    int depth = 0;
    char back[UQ_KEY_SIZE];
    for (size_t i = 0; i < sizeof good / sizeof good[0]; i++) {
        assert_true(uq_path_parse(good[i], path, &depth));
        uq_path_format(path, depth, back, sizeof back);
        assert_string_equal(back, good[i]);
    }
    assert_true(uq_path_parse("store.release.ejectors[0].force", path, &depth));
    assert_int_equal(depth, 5);
    assert_int_equal(path[3].index, 0);
    assert_string_equal(path[4].name, "force");
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_false(uq_path_parse(bad[i], path, &depth));
    }
}

/* ---- samples ------------------------------------------------------------------------------- */

static void test_marginals(void **state)
{
    (void)state;
    enum { N = 10000 };
    jt_cfg *cfg = NULL;
    jt_uq_spec *s = load_ok("  samples: 10000\n  seed: 7\n  parameters:\n"
                            "    - {key: store.mass, distribution: normal, sigma: 3 kg}\n"
                            "    - {key: \"store.release.ejectors[0].force\", distribution: normal,"
                            " sigma: 5 %, truncate: 2}\n"
                            "    - {key: store.release.delay, distribution: uniform,"
                            " from: 0.03 s, to: 0.08 s}\n", &cfg);
    double sum = 0.0, sum2 = 0.0, lo = INFINITY, hi = -INFINITY;
    for (int j = 0; j < N; j++) {
        double v[3];
        assert_int_equal(jt_uq_sample(s, j, v, NULL), JT_OK);
        sum += v[0];
        sum2 += (v[0] - 300.0) * (v[0] - 300.0);
        assert_true(fabs(v[1] - 10.0) <= 2 * 0.5); /* never beyond truncate sigmas */
        lo = fmin(lo, v[1]);
        hi = fmax(hi, v[1]);
        assert_true(v[2] >= 0.03 && v[2] <= 0.08);
    }
    double mean = sum / N, sd = sqrt(sum2 / N - (mean - 300.0) * (mean - 300.0));
    print_message("normal: mean %.6f sd %.6f (300, 3); truncated in [%.4f, %.4f]\n", mean, sd,
                  lo, hi);
    assert_close(mean, 300.0, 4 * 3.0 / sqrt(N));         /* 4 standard errors */
    assert_close(sd, 3.0, 4 * 3.0 / sqrt(2.0 * N));       /* 4 standard errors of sigma */
    assert_true(lo < 9.05 && hi > 10.95);                  /* and it reaches its ends */
    jt_uq_destroy(s);
    jt_cfg_destroy(cfg);
}

/* Uniform on [0, 1) gives the point itself: every stratum of each dimension hit once. */
static void test_strata(void **state)
{
    (void)state;
    static const int ns[] = {1, 2, 3, 200, 1000, 4097};
    for (size_t t = 0; t < sizeof ns / sizeof ns[0]; t++) {
        int n = ns[t];
        char sec[512];
        snprintf(sec, sizeof sec, "  samples: %d\n  seed: 3\n  parameters:\n"
                 "    - {key: interaction.factor, distribution: uniform, from: 0, to: 1}\n"
                 "    - {key: \"store.cg_offset[0]\", distribution: uniform, from: 0 m, to: 1 m}\n",
                 n);
        jt_cfg *cfg = NULL;
        jt_uq_spec *s = load_ok(sec, &cfg);
        int *hits = calloc(2 * (size_t)n, sizeof *hits);
        assert_non_null(hits);
        for (int j = 0; j < n; j++) {
            double v[2];
            assert_int_equal(jt_uq_sample(s, j, v, NULL), JT_OK);
            for (int d = 0; d < 2; d++) {
                assert_true(v[d] > 0.0 && v[d] < 1.0);
                hits[d * n + (int)floor(v[d] * n)]++;
            }
        }
        for (int k = 0; k < 2 * n; k++) {
            assert_int_equal(hits[k], 1);
        }
        free(hits);
        jt_uq_destroy(s);
        jt_cfg_destroy(cfg);
    }
}

static void test_zero_width(void **state)
{
    (void)state;
    jt_cfg *cfg = NULL;
    jt_uq_spec *s = load_ok("  samples: 50\n  parameters:\n"
                            "    - {key: store.mass, distribution: normal, sigma: 0 kg}\n"
                            "    - {key: \"store.cg_offset[0]\", distribution: normal, sigma: 0 %,"
                            " truncate: 1}\n"
                            "    - {key: interaction.factor, distribution: normal, sigma: 0}\n",
                            &cfg);
    for (int j = 0; j < 50; j++) {
        double v[3];
        assert_int_equal(jt_uq_sample(s, j, v, NULL), JT_OK);
        assert_memory_equal(&v[0], &(double){300.0}, sizeof v[0]);
        assert_memory_equal(&v[1], &(double){0.1}, sizeof v[1]);
        assert_memory_equal(&v[2], &(double){2.5}, sizeof v[2]);
    }
    jt_error err;
    assert_int_equal(jt_uq_sample(s, 50, (double[3]){0}, &err), JT_ERR_USAGE);
    assert_int_equal(jt_uq_sample(s, -1, (double[3]){0}, &err), JT_ERR_USAGE);
    jt_uq_destroy(s);
    jt_cfg_destroy(cfg);
}

static double correlation(const double *x, const double *y, int n)
{
    double mx = 0, my = 0, sxy = 0, sxx = 0, syy = 0;
    for (int i = 0; i < n; i++) {
        mx += x[i] / n;
        my += y[i] / n;
    }
    for (int i = 0; i < n; i++) {
        sxy += (x[i] - mx) * (y[i] - my);
        sxx += (x[i] - mx) * (x[i] - mx);
        syy += (y[i] - my) * (y[i] - my);
    }
    return sxy / sqrt(sxx * syy);
}

static void test_correlation(void **state)
{
    (void)state;
    enum { N = 5000 };
    static const double r[3][3] = {{1, 0.8, -0.5}, {0.8, 1, -0.3}, {-0.5, -0.3, 1}};
    jt_cfg *cfg = NULL;
    jt_uq_spec *s = load_ok("  samples: 5000\n  seed: 11\n  parameters:\n"
                            "    - {key: store.mass, distribution: normal, sigma: 3 kg}\n"
                            "    - {key: store.release.delay, distribution: normal,"
                            " sigma: 5 ms}\n"
                            "    - {key: \"store.cg_offset[0]\", distribution: normal, sigma: 2 cm}\n"
                            "  correlation: [[1, 0.8, -0.5], [0.8, 1, -0.3], [-0.5, -0.3, 1]]\n",
                            &cfg);
    double *v = malloc(3 * N * sizeof *v);
    assert_non_null(v);
    for (int j = 0; j < N; j++) {
        double x[3];
        assert_int_equal(jt_uq_sample(s, j, x, NULL), JT_OK);
        for (int i = 0; i < 3; i++) {
            v[i * N + j] = x[i];
        }
    }
    for (int a = 0; a < 3; a++) {
        for (int b = 0; b < a; b++) {
            double got = correlation(&v[a * N], &v[b * N], N);
            print_message("r[%d][%d] = %.4f (target %.2f)\n", a, b, got, r[a][b]);
            assert_close(got, r[a][b], 0.03);
        }
    }
    free(v);
    jt_uq_destroy(s);
    jt_cfg_destroy(cfg);
}

/* Both ejectors of one cartridge: one draw, so equal sigmas give equal values. */
static void test_groups(void **state)
{
    (void)state;
    jt_cfg *cfg = NULL;
    jt_uq_spec *s = load_ok("  samples: 100\n  parameters:\n"
                            "    - {key: \"store.release.ejectors[0].force\", distribution: normal,"
                            " sigma: 5 %, group: cartridge}\n"
                            "    - {key: store.mass, distribution: normal, sigma: 3 kg}\n"
                            "    - {key: \"store.release.ejectors[1].force\", distribution: normal,"
                            " sigma: 500 N, group: cartridge}\n", &cfg);
    assert_int_equal(s->dims, 2);
    int differ = 0;
    for (int j = 0; j < 100; j++) {
        double v[3];
        assert_int_equal(jt_uq_sample(s, j, v, NULL), JT_OK);
        assert_memory_equal(&v[0], &v[2], sizeof v[0]);
        differ += v[0] != 10.0;
    }
    assert_int_equal(differ, 100);
    jt_uq_destroy(s);
    jt_cfg_destroy(cfg);
}

static void test_determinism(void **state)
{
    (void)state;
    jt_cfg *c1 = NULL, *c2 = NULL, *c3 = NULL;
    jt_uq_spec *a = load_ok(ISSUE, &c1), *b = load_ok(ISSUE, &c2);
    char other[sizeof ISSUE];
    snprintf(other, sizeof other, "%s", ISSUE);
    other[strlen("  samples: 200\n  seed: ")] = '2';
    jt_uq_spec *c = load_ok(other, &c3);
    int same_as_other = 0;
    for (int j = 199; j >= 0; j--) { /* backwards: a sample depends on nothing drawn before */
        double va[4], vb[4], vc[4];
        assert_int_equal(jt_uq_sample(a, j, va, NULL), JT_OK);
        assert_int_equal(jt_uq_sample(b, j, vb, NULL), JT_OK);
        assert_int_equal(jt_uq_sample(c, j, vc, NULL), JT_OK);
        assert_memory_equal(va, vb, sizeof va);
        same_as_other += va[0] == vc[0];
    }
    assert_int_equal(same_as_other, 0);
    /* sample 0 of the issue's case, as this code draws it on every machine: a change to the
     * sampling changes these and every recorded result */
    double v0[4];
    assert_int_equal(jt_uq_sample(a, 0, v0, NULL), JT_OK);
    print_message("sample 0: %.17g %.17g %.17g %.17g\n", v0[0], v0[1], v0[2], v0[3]);
    static const double want[4] = {301.47804654852439, 0.070996497772634032,
                                   0.066349257438064191, 9.5491382756817416};
    assert_memory_equal(v0, want, sizeof want);
    jt_uq_destroy(a);
    jt_uq_destroy(b);
    jt_uq_destroy(c);
    jt_cfg_destroy(c1);
    jt_cfg_destroy(c2);
    jt_cfg_destroy(c3);
}

/* ---- replay -------------------------------------------------------------------------------- */

static const jt_cfg_node *at_path(const jt_cfg_node *n, const char *key)
{
    uq_step path[UQ_MAX_DEPTH];
    int depth = 0;
    assert_true(uq_path_parse(key, path, &depth));
    for (int i = 0; i < depth && n != NULL; i++) {
        n = path[i].index >= 0 ? jt_cfg_at(n, path[i].index) : jt_cfg_get(n, path[i].name);
    }
    return n;
}

/* The number and unit of "305.1 kg". */
static void split(const char *text, double *v, char *unit, size_t size)
{
    char *end = NULL;
    *v = strtod(text, &end);
    while (*end == ' ') {
        end++;
    }
    snprintf(unit, size, "%s", end);
}

static jt_cfg *merged(const jt_cfg *base, const char *text)
{
    jt_cfg *over = NULL, *out = NULL;
    jt_error err;
    assert_int_equal(jt_cfg_parse(text, strlen(text), "override", &over, &err), JT_OK);
    assert_int_equal(jt_cfg_merge(base, jt_cfg_root(over), NULL, &out, &err), JT_OK);
    jt_cfg_destroy(over);
    return out;
}

static void test_replay(void **state)
{
    (void)state;
    jt_cfg *cfg = NULL;
    jt_uq_spec *s = load_ok("  samples: 200\n  parameters:\n"
                            "    - {key: store.mass, distribution: normal, sigma: 3 %}\n"
                            "    - {key: store.release.delay, distribution: uniform,"
                            " from: 30 ms, to: 80 ms}\n"
                            "    - {key: \"store.cg_offset[0]\", distribution: normal, sigma: 20 mm}\n"
                            "    - {key: \"store.release.ejectors[1].force\", distribution: normal,"
                            " sigma: 5 %, truncate: 3}\n"
                            "    - {key: store.polar_scale.CZ, distribution: normal,"
                            " sigma: 10 %}\n"
                            "    - {key: interaction.factor, distribution: normal, sigma: 0.1}\n",
                            &cfg);
    assert_true(s->p[4].defaulted && jt_uq_nominal(s, 4) == 1.0);
    int n = jt_uq_parameters(s);
    for (int j = 0; j < 200; j += 7) {
        char *text = NULL;
        double v[UQ_MAX_PARAMS];
        assert_int_equal(jt_uq_override(s, jt_cfg_root(cfg), j, &text, NULL), JT_OK);
        assert_int_equal(jt_uq_sample(s, j, v, NULL), JT_OK);
        if (j == 0) {
            print_message("override of sample 0: %s\n", text);
        }
        jt_cfg *m = merged(cfg, text);
        const jt_cfg_node *root = jt_cfg_root(m);
        for (int i = 0; i < n; i++) {
            double back = 0.0;
            char unit[32];
            split(jt_cfg_node_scalar(at_path(root, jt_uq_key(s, i))), &back, unit,
                  sizeof unit);
            assert_memory_equal(&back, &v[i], sizeof back); /* bit for bit */
            assert_string_equal(unit, jt_uq_unit(s, i));
        }
        /* the case reads it back as the same SI value: kg to kg is the identity */
        double mass = 0.0;
        assert_int_equal(jt_cfg_quantity(jt_cfg_get(root, "store"), "mass", true, units, "kg",
                                         "kg", &mass, NULL), JT_OK);
        assert_memory_equal(&mass, &v[0], sizeof mass);
        /* everything else as it was: the other ejector, the rest of the list entries */
        const jt_cfg_node *ej = at_path(root, "store.release.ejectors");
        assert_int_equal(jt_cfg_size(ej), 2);
        assert_string_equal(jt_cfg_node_scalar(at_path(root, "store.release.ejectors[0].force")),
                            "10 kN");
        assert_string_equal(jt_cfg_node_scalar(at_path(root, "store.release.ejectors[1].stroke")),
                            "0.1 m");
        assert_string_equal(jt_cfg_node_scalar(at_path(root, "store.cg_offset[1]")), "0");
        assert_string_equal(jt_cfg_node_scalar(at_path(root, "store.cg_offset[2]")), "0.02 m");
        assert_string_equal(jt_cfg_node_scalar(at_path(root, "store.polar")), "tank.h5");
        assert_string_equal(jt_cfg_node_scalar(at_path(root, "interaction.downwash")), "true");
        assert_int_equal(jt_cfg_size(at_path(root, "store.inertia")), 3);
        jt_cfg_destroy(m);
        free(text);
    }
    jt_uq_destroy(s);
    jt_cfg_destroy(cfg);
}

/* ---- statistics ---------------------------------------------------------------------------- */

/* scipy.special.betainc(a, b, x), SciPy 1.10.1 */
static const double BETAINC[][4] = {
    {0.5, 0.5, 0.3, 0.3690101195655454},     {2, 3, 0.4, 0.5247999999999999},
    {1, 200, 0.01, 0.8660203251420484},      {10, 5, 0.9, 0.99076978754415},
    {100, 300, 0.25, 0.5076806528981104},    {5000, 5000, 0.505, 0.8413447463720453},
    {0.1, 10, 0.001, 0.6596666602208243},
};

/* k, n, scipy.stats.beta.ppf(0.05, k, n - k + 1) (0 for k = 0),
 * scipy.stats.beta.ppf(0.95, k + 1, n - k) (1 for k = n); SciPy 1.10.1 */
static const double CP[][4] = {
    {0, 200, 0.0, 0.014867039231272056},
    {1, 200, 0.0002564335872234742, 0.023498470434950704},
    {5, 200, 0.009901244217107584, 0.05184333912029053},
    {200, 200, 0.9851329607687279, 1.0},
    {3, 10, 0.08726443391415033, 0.6066242161054123},
    {10, 10, 0.7411344491069477, 1.0},
    {0, 1, 0.0, 0.95},
    {1, 1, 0.05, 1.0},
    {50, 100, 0.41362171463091163, 0.5863782853690883},
    {7, 10000, 0.0003285761745354777, 0.0013144072195026937},
};

/* scipy.stats.norm.ppf(p), SciPy 1.10.1 */
static const double PPF[][2] = {
    {1e-10, -6.361340902404056}, {1e-05, -4.264890793922825}, {0.001, -3.090232306167813},
    {0.02, -2.053748910631823},  {0.1, -1.2815515655446004},  {0.3, -0.5244005127080409},
    {0.5, 0.0},                  {0.7, 0.5244005127080407},   {0.97, 1.8807936081512509},
    {0.999999, 4.753424308817087},
};

static void test_beta(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof BETAINC / sizeof BETAINC[0]; i++) {
        const double *t = BETAINC[i];
        double got = jt_uq_beta_inc(t[0], t[1], t[2]);
        assert_close(got, t[3], 1e-12 * t[3]);
        double x = jt_uq_beta_inc_inv(t[0], t[1], t[3]);
        assert_close(x, t[2], 1e-9 * t[2]);
    }
    assert_true(jt_uq_beta_inc(2, 3, 0.0) == 0.0 && jt_uq_beta_inc(2, 3, 1.0) == 1.0);
    assert_true(isnan(jt_uq_beta_inc(0, 3, 0.5)) && isnan(jt_uq_beta_inc(2, 3, 1.5)));
    assert_true(isnan(jt_uq_beta_inc_inv(2, 3, -0.1)));
}

static void test_clopper_pearson(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof CP / sizeof CP[0]; i++) {
        const double *t = CP[i];
        double lo = -1, hi = -1;
        assert_int_equal(jt_uq_clopper_pearson((int)t[0], (int)t[1], 0.95, &lo, &hi, NULL),
                         JT_OK);
        print_message("%3.0f of %5.0f: [%.10g, %.10g]\n", t[0], t[1], lo, hi);
        assert_close(lo, t[2], 1e-10 * t[2]);
        assert_close(hi, t[3], 1e-10 * t[3]);
    }
    /* the issue's "what N can show": 0 of 200 means P < 1.5 % at 95 % */
    double lo = 0, hi = 0;
    assert_int_equal(jt_uq_clopper_pearson(0, 200, 0.95, &lo, &hi, NULL), JT_OK);
    assert_close(hi, 1.0 - pow(0.05, 1.0 / 200.0), 1e-15);
    assert_true(lo == 0.0);
    jt_error err;
    assert_int_equal(jt_uq_clopper_pearson(3, 2, 0.95, &lo, &hi, &err), JT_ERR_USAGE);
    assert_int_equal(jt_uq_clopper_pearson(0, 0, 0.95, &lo, &hi, &err), JT_ERR_USAGE);
    assert_int_equal(jt_uq_clopper_pearson(1, 2, 1.0, &lo, &hi, &err), JT_ERR_USAGE);
}

static void test_norm_inv(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof PPF / sizeof PPF[0]; i++) {
        double got = uq_norm_inv(PPF[i][0]);
        assert_close(got, PPF[i][1], 1e-14 * fmax(1.0, fabs(PPF[i][1])));
    }
    assert_true(isinf(uq_norm_inv(0.0)) && uq_norm_inv(0.0) < 0 && isinf(uq_norm_inv(1.0)));
    assert_true(isnan(uq_norm_inv(1.5)));
}

static void test_spearman(void **state)
{
    (void)state;
    static const double x[] = {3.1, 1.2, 1.2, 5.0, 4.4, 2.0, 2.0, 2.0, 9.9, 0.5};
    static const double y[] = {2.0, 1.0, 3.5, 6.0, 6.0, 1.5, 0.2, 0.9, 8.0, 1.0};
    static const double x3[] = {0.3, -1.2, 4.5, 2.2, 0.0, 7.1, 3.3, -0.4};
    static const double y3[] = {1.1, 0.2, 2.9, 2.0, 0.5, 2.5, 3.1, -1.0};
    double rho = 0;
    /* scipy.stats.spearmanr(x, y).correlation, SciPy 1.10.1: ties in both */
    assert_int_equal(jt_uq_spearman(x, y, 10, &rho, NULL), JT_OK);
    assert_close(rho, 0.6656633874555314, 1e-14);
    /* scipy.stats.spearmanr(x3, y3).correlation: no ties */
    assert_int_equal(jt_uq_spearman(x3, y3, 8, &rho, NULL), JT_OK);
    assert_close(rho, 0.880952380952381, 1e-14);
    /* with itself: 1 */
    assert_int_equal(jt_uq_spearman(x3, x3, 8, &rho, NULL), JT_OK);
    assert_close(rho, 1.0, 1e-15);
    assert_int_equal(jt_uq_spearman(x, (double[10]){0}, 10, &rho, NULL), JT_OK);
    assert_true(isnan(rho)); /* a constant has no ranks to correlate */
    jt_error err;
    assert_int_equal(jt_uq_spearman(x, y, 1, &rho, &err), JT_ERR_USAGE);
    assert_int_equal(jt_uq_spearman((double[2]){1, NAN}, y, 2, &rho, &err), JT_ERR_USAGE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parse_issue),  cmocka_unit_test(test_parse_absent),
        cmocka_unit_test(test_bad_inputs),   cmocka_unit_test(test_paths),
        cmocka_unit_test(test_marginals),    cmocka_unit_test(test_strata),
        cmocka_unit_test(test_zero_width),   cmocka_unit_test(test_correlation),
        cmocka_unit_test(test_groups),       cmocka_unit_test(test_determinism),
        cmocka_unit_test(test_replay),       cmocka_unit_test(test_beta),
        cmocka_unit_test(test_clopper_pearson), cmocka_unit_test(test_norm_inv),
        cmocka_unit_test(test_spearman),
    };
    return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
