/* The envelope through the library: series expansion and overrides, bad envelopes, runs on 1, 2
 * and 4 threads (identical bytes), a failing state recorded, and content-hash invalidation of
 * exactly the dependent results (a changed override, mesh, polar). The manoeuvre dimensions: a
 * bank becomes the coordinated turn's rate g tan(bank) / V per state, n its n - 1, combined
 * after A with n fastest; their summary columns hold what was asked. The example case (tank
 * polar, meshes) is built once in the group's folder. */
#include "jt_test.h"

#include "jettison/envelope.h"
#include "jettison/run.h"
#include "jettison/run_data.h"
#include "jettison/units.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static jt_units *units;
static char base_case[8192]; /* the example case without an envelope, paths fixed */
static char folder[512];
static const char *const cli = JT_CLI_PATH;

static const double KT = 1852.0 / 3600.0, FPM = 0.3048 / 60.0, FT = 0.3048;
/* a height above ground just below the example helicopter's lowest point, where the store
   lands before it leaves the danger volume */
#define GROUND_H "3 m"

/* The example's case text with its data path pointing into the source tree, 1.5 s flights. */
static void read_base_case(void)
{
    char *text = jt_test_read_file(JT_EXAMPLES_DIR "/tank-drop/case.yaml");
    assert_non_null(text);
    size_t k = 0;
    for (const char *p = text; *p != '\0' && k + 64 < sizeof base_case;) {
        if (strncmp(p, "../../data/", 11) == 0) {
            k += (size_t)snprintf(base_case + k, sizeof base_case - k, "%s/../data/",
                                  JT_EXAMPLES_DIR);
            p += 11;
        } else if (strncmp(p, "duration: 3 s", 13) == 0) {
            k += (size_t)snprintf(base_case + k, sizeof base_case - k, "duration: 1.5 s");
            p += 13;
        } else {
            base_case[k++] = *p++;
        }
    }
    base_case[k] = '\0';
    char *own = strstr(base_case, "\nenvelope:"); /* the example's own envelope: ours instead */
    if (own != NULL) {
        own[1] = '\0';
    }
    free(text);
}

static int group_setup(void **state)
{
    jt_test_tmpdir_setup(state);
    snprintf(folder, sizeof folder, "%s", jt_test_tmpdir());
    char polar[600], meshes[600];
    jt_test_tmpdir_path(polar, sizeof polar, "tank.h5");
    jt_test_tmpdir_path(meshes, sizeof meshes, "meshes");
    jt_test_run_ok((const char *const[]){cli, "polar", "build", JT_EXAMPLES_DIR "/tank/polar.yaml",
                                         "-o", polar, "--quiet", NULL});
    jt_test_run_ok((const char *const[]){
        JT_PYTHON, JT_EXAMPLES_DIR "/../tools/make_example_meshes.py", meshes, NULL});
    read_base_case();
    jt_error err = {0};
    assert_int_equal(jt_units_create(&units, &err), JT_OK);
    return 0;
}

static int group_teardown(void **state)
{
    jt_units_destroy(units);
    return jt_test_tmpdir_teardown(state);
}

/* Writes NAME.yaml = the base case + envelope, returns its path (static buffer per call). */
static const char *write_case(const char *name, const char *envelope)
{
    static char path[4][600];
    static int slot;
    char *p = path[slot++ % 4];
    snprintf(p, 600, "%s/%s.yaml", folder, name);
    jt_test_write_concat(p, base_case, "\n", envelope);
    return p;
}

static jt_envelope *load(const char *path, bool clearance)
{
    jt_envelope_opts o = {.load_clearance = clearance};
    jt_envelope *e = NULL;
    jt_error err = {0};
    if (jt_envelope_load(path, units, &o, &e, &err) != JT_OK) {
        fail_msg("%s:%d: %s: %s", err.path, err.line, err.field, err.message);
    }
    return e;
}

/* Loading fails with status and a message holding want (and the line, when line > 0). */
static void load_fails(const char *envelope, jt_status status, int line, const char *want)
{
    const char *path = write_case("bad", envelope);
    jt_envelope_opts o = {.load_clearance = false};
    jt_envelope *e = NULL;
    jt_error err = {0};
    jt_status st = jt_envelope_load(path, units, &o, &e, &err);
    assert_null(e);
    jt_test_assert_error(st, &err, .status = status, .path = path, .line = line, .message = {want});
}

/* The line of the envelope text's first line in the written case file. */
static int envelope_line(void)
{
    int lines = 1;
    for (const char *p = base_case; *p != '\0'; p++) {
        lines += *p == '\n';
    }
    return lines + 1;
}

/* ---- series ---------------------------------------------------------------------------------- */

static void test_full_factorial_order_and_units(void **state)
{
    (void)state;
    jt_envelope *e = load(write_case("order", "envelope:\n"
                                              "  series:\n"
                                              "    - name: a\n"
                                              "      V: {from: 0 kt, to: 100 kt, step: 50 kt}\n"
                                              "      R: [0, 500]\n"
                                              "      S: 5 deg\n"
                                              "      T: [ISA, ISA+15, 300 K]\n"
                                              "      A: [0, 1000 m]\n"),
                          false);
    assert_int_equal(jt_envelope_series_count(e), 1);
    assert_int_equal(jt_envelope_state_count(e, 0), 3 * 2 * 1 * 3 * 2);
    /* V slowest, A fastest: state k = (((iV * 2 + iR) * 1 + iS) * 3 + iT) * 2 + iA */
    for (int k = 0; k < 36; k++) {
        jt_env_state s = jt_envelope_state(e, 0, k);
        int iA = k % 2, iT = (k / 2) % 3, iR = (k / 6) % 2, iV = k / 12;
        assert_int_equal(s.index, k);
        assert_close(s.q.V, 50 * KT * iV, 1e-12);
        assert_close(s.q.R, 500 * FPM * iR, 1e-12);
        assert_close(s.q.S, 5 * JT_DEG, 1e-15);
        assert_close(s.q.altitude, 1000.0 * iA, 1e-12);
        /* 300 K absolute is ISA+11.85 at sea level and ISA+18.35 at 1000 m */
        double dt = iT == 0 ? 0 : iT == 1 ? 15 : (iA == 0 ? 11.85 : 18.35);
        assert_close(s.q.dt, dt, 1e-9);
    }
    jt_envelope_destroy(e);
}

static void test_explicit_states_and_defaults(void **state)
{
    (void)state;
    jt_envelope *e = load(write_case("explicit", "envelope:\n"
                                                 "  series:\n"
                                                 "    - name: points\n"
                                                 "      states:\n"
                                                 "        - {V: 80, R: 500, T: ISA+15, A: 1000}\n"
                                                 "        - {V: 0 kt}\n"
                                                 "    - name: one\n"
                                                 "      V: 40 m/s\n"),
                          false);
    assert_int_equal(jt_envelope_state_count(e, 0), 2);
    jt_env_state a = jt_envelope_state(e, 0, 0), b = jt_envelope_state(e, 0, 1);
    assert_close(a.q.V, 80 * KT, 1e-12);
    assert_close(a.q.R, 500 * FPM, 1e-12);
    assert_close(a.q.dt, 15, 1e-12);
    assert_close(a.q.altitude, 1000 * FT, 1e-12);
    assert_true(b.q.V == 0 && b.q.R == 0 && b.q.S == 0 && b.q.dt == 0 && b.q.altitude == 0);
    assert_int_equal(jt_envelope_state_count(e, 1), 1);
    assert_close(jt_envelope_state(e, 1, 0).q.V, 40, 1e-12);
    assert_string_equal(jt_envelope_series_name(e, 1), "one");
    jt_envelope_destroy(e);
}

/* An override changes its series' case only; series alike share one loaded case. */
static void test_overrides(void **state)
{
    (void)state;
    jt_envelope *e = load(write_case("override", "envelope:\n"
                                                 "  series:\n"
                                                 "    - name: full\n"
                                                 "      V: [80]\n"
                                                 "    - name: empty\n"
                                                 "      V: [80]\n"
                                                 "      override:\n"
                                                 "        store: {mass: 60 kg}\n"
                                                 "        simulation: {duration: 1 s}\n"
                                                 "    - name: same\n"
                                                 "      V: [80]\n"
                                                 "      override: {store: {mass: 300 kg}}\n"),
                          true);
    const jt_drop_case *full = jt_envelope_drop_case(e, 0), *empty = jt_envelope_drop_case(e, 1);
    assert_close(jt_drop_store_mass(full).mass, 300, 0);
    assert_close(jt_drop_store_mass(empty).mass, 60, 0);
    /* the inertia and everything else not overridden is the case's */
    assert_close(jt_drop_store_mass(empty).inertia_body.m[1][1],
                 jt_drop_store_mass(full).inertia_body.m[1][1], 0);
    /* "same" overrides the mass with the case's own value: the same inputs, one case */
    assert_ptr_equal(jt_envelope_drop_case(e, 2), full);
    assert_ptr_equal(jt_envelope_clear_case(e, 2), jt_envelope_clear_case(e, 0));
    assert_ptr_not_equal(jt_envelope_clear_case(e, 1), NULL);
    jt_drop_result r;
    jt_error err = {0};
    jt_env_state s = jt_envelope_state(e, 1, 0);
    assert_int_equal(jt_drop_run(empty, &s.q, &r, &err), JT_OK);
    assert_close(r.store.samples[r.store.n - 1].t, 1.0, 1e-12);
    jt_drop_result_free(&r);
    jt_envelope_destroy(e);
}

static void test_bad_envelopes(void **state)
{
    (void)state;
    int l = envelope_line();
    load_fails("envelope:\n  series:\n    - name: a\n      V: []\n", JT_ERR_INPUT, l + 3, "empty");
    load_fails("envelope:\n  series:\n    - name: a\n      V: [80, 60, 80]\n", JT_ERR_INPUT, l + 3,
               "repeats");
    load_fails("envelope:\n  series:\n    - name: a\n      states:\n        - {V: 80}\n"
               "        - {V: 80 kt, R: 0}\n",
               JT_ERR_INPUT, 0, "same flight state");
    load_fails("envelope:\n  series:\n    - name: a\n      V: [80]\n      override:\n"
               "        store: {masss: 1 kg}\n",
               JT_ERR_INPUT, l + 5, "masss");
    load_fails("envelope:\n  series:\n    - name: a\n      V: [80]\n      override:\n"
               "        envelope: {}\n",
               JT_ERR_INPUT, l + 5, "cannot override the envelope");
    load_fails("envelope:\n  series:\n    - name: a\n      V: [80]\n      W: [1]\n", JT_ERR_INPUT,
               l + 4, "W");
    load_fails("envelope:\n  series:\n    - name: a\n      V: [80 kg]\n", JT_ERR_INPUT, l + 3,
               "kg");
    load_fails("envelope:\n  series:\n    - name: a\n      V: [.nan]\n", JT_ERR_INPUT, l + 3, "");
    load_fails("envelope:\n  series:\n    - name: a\n      R: [0]\n", JT_ERR_INPUT, l + 2,
               "missing 'V'");
    load_fails("envelope:\n  series:\n    - name: a/b\n      V: [80]\n", JT_ERR_INPUT, l + 2,
               "series name");
    load_fails("envelope:\n  series:\n    - {name: a, V: [80]}\n    - {name: a, V: [60]}\n",
               JT_ERR_INPUT, l + 3, "used twice");
    load_fails("envelope:\n  series: []\n", JT_ERR_INPUT, l + 1, "non-empty list");
    load_fails("envelope:\n  series:\n    - name: a\n      V: {from: 0, to: 100, step: 0}\n",
               JT_ERR_INPUT, l + 3, "step > 0");
    load_fails("envelope:\n  units: {V: kg}\n  series:\n    - {name: a, V: [80]}\n", JT_ERR_INPUT,
               l + 1, "not a unit of V");
    load_fails("", JT_ERR_INPUT, 0, "no 'envelope' section");
}

static void test_manoeuvre_series(void **state)
{
    (void)state;
    jt_envelope *e = load(write_case("manoeuvre", "envelope:\n"
                                                  "  series:\n"
                                                  "    - name: turns\n"
                                                  "      V: [60, 100]\n"
                                                  "      A: [0, 1000]\n"
                                                  "      bank: [-30, 0, 45 deg]\n"
                                                  "    - name: pitch\n"
                                                  "      V: 80\n"
                                                  "      n: [0.5, 1, 2]\n"
                                                  "    - name: points\n"
                                                  "      states:\n"
                                                  "        - {V: 0, turn_rate: 10}\n"
                                                  "        - {V: 60, turn_rate: 0.1 rad/s}\n"),
                          false);
    assert_int_equal(jt_envelope_state_count(e, 0), 2 * 2 * 3);
    const double banks[3] = {-30, 0, 45};
    for (int k = 0; k < 12; k++) { /* k = (iV * 2 + iA) * 3 + iBank */
        jt_env_state s = jt_envelope_state(e, 0, k);
        double V = (k / 6 == 0 ? 60 : 100) * KT;
        assert_close(s.q.V, V, 1e-12);
        assert_close(s.q.altitude, (k / 3) % 2 * 1000 * FT, 1e-9);
        assert_close(s.q.turn_rate, 9.80665 * tan(banks[k % 3] * JT_DEG) / V, 1e-12);
        assert_true(s.q.delta_n == 0);
    }
    for (int k = 0; k < 3; k++) {
        jt_env_state s = jt_envelope_state(e, 1, k);
        assert_close(s.q.delta_n, (k == 0 ? 0.5 : k == 1 ? 1 : 2) - 1, 1e-15);
        assert_true(s.q.turn_rate == 0);
    }
    assert_close(jt_envelope_state(e, 2, 0).q.turn_rate, 10 * JT_DEG, 1e-15);
    assert_close(jt_envelope_state(e, 2, 1).q.turn_rate, 0.1, 1e-15);
    jt_envelope_destroy(e);
    int l = envelope_line();
    load_fails("envelope:\n  series:\n    - {name: a, V: [80], bank: 10, turn_rate: 2}\n",
               JT_ERR_INPUT, l + 2, "not both");
    load_fails("envelope:\n  units: {turn_rate: m}\n  series:\n    - {name: a, V: [80]}\n",
               JT_ERR_INPUT, l + 1, "not a unit of turn_rate");
    load_fails("envelope:\n  series:\n    - {name: a, V: [80], n: [1.5, 1.5]}\n", JT_ERR_INPUT,
               l + 2, "repeats");
}


/* The height above ground H: one more list, combined fastest (after n), bare numbers in
 * envelope.units.H (ft); a state without it has no ground; H <= 0 is refused at its line. */
static void test_ground_series(void **state)
{
    (void)state;
    jt_envelope *e = load(write_case("ground", "envelope:\n"
                                               "  series:\n"
                                               "    - name: g\n"
                                               "      V: [0, 60]\n"
                                               "      n: [1]\n"
                                               "      H: [30, 10 m, 100]\n"
                                               "    - name: none\n"
                                               "      V: 60\n"
                                               "    - name: points\n"
                                               "      states:\n"
                                               "        - {V: 60, H: 20 m}\n"
                                               "        - {V: 60}\n"),
                          false);
    assert_int_equal(jt_envelope_state_count(e, 0), 2 * 3);
    const double H[3] = {30 * FT, 10, 100 * FT};
    for (int k = 0; k < 6; k++) { /* k = iV * 3 + iH */
        jt_env_state s = jt_envelope_state(e, 0, k);
        assert_close(s.q.V, k / 3 * 60 * KT, 1e-12);
        assert_true(s.q.ground);
        assert_close(s.q.height, H[k % 3], 1e-12);
    }
    assert_false(jt_envelope_state(e, 1, 0).q.ground);
    assert_true(jt_envelope_state(e, 2, 0).q.ground);
    assert_close(jt_envelope_state(e, 2, 0).q.height, 20, 1e-12);
    assert_false(jt_envelope_state(e, 2, 1).q.ground);
    jt_envelope_destroy(e);
    int l = envelope_line();
    load_fails("envelope:\n  series:\n    - name: a\n      V: [80]\n      H: [10, 0]\n",
               JT_ERR_INPUT, l + 4, "expected a height above ground > 0");
    load_fails("envelope:\n  series:\n    - {name: a, V: [80], H: -3 m}\n", JT_ERR_INPUT,
               l + 2, "expected a height above ground > 0");
    load_fails("envelope:\n  units: {H: kg}\n  series:\n    - {name: a, V: [80], H: 10}\n",
               JT_ERR_INPUT, l + 1, "not a unit of H");
    load_fails("envelope:\n  series:\n    - {name: a, V: [80], H: [10, 10]}\n", JT_ERR_INPUT,
               l + 2, "repeats");
}

/* ---- runs -------------------------------------------------------------------------------------
 */

static const char ENVELOPE[] = "envelope:\n"
                               "  series:\n"
                               "    - name: full\n"
                               "      V: [0, 60, 120, 300]\n" /* 300 kt: no trim */
                               "      R: [0, 1000]\n"
                               "      S: [0 deg, 10 deg]\n"
                               "      T: [ISA+15]\n"
                               "      A: [1000 ft]\n"
                               "    - name: empty\n"
                               "      V: [60, 100]\n"
                               "      override: {store: {mass: 60 kg}}\n";

static jt_run_stats run_in(const jt_envelope *e, const char *dir, int threads, unsigned phases)
{
    jt_run *r = NULL;
    jt_error err = {0};
    jt_run_stats s = {0};
    jt_run_opts o = {.phases = phases, .threads = threads, .batch = 3};
    if (jt_run_open(e, dir, &r, &err) != JT_OK || jt_run_execute(r, &o, &s, &err) != JT_OK) {
        fail_msg("%s:%d: %s", err.path, err.line, err.message);
    }
    jt_run_close(r);
    return s;
}

static void assert_same_file(const char *a, const char *b)
{
    size_t na = 0, nb = 0;
    unsigned char *x = jt_test_read_bytes(a, &na), *y = jt_test_read_bytes(b, &nb);
    if (na != nb || memcmp(x, y, na) != 0) {
        fail_msg("%s and %s differ (%zu and %zu bytes)", a, b, na, nb);
    }
    free(x);
    free(y);
}

static char *summary_path(const char *dir, const char *series)
{
    static char path[4][800];
    static int slot;
    char *p = path[slot++ % 4];
    snprintf(p, 800, "%s/summary-%s.csv", dir, series);
    return p;
}

static const char *sub(const char *name)
{
    static char path[8][700];
    static int slot;
    char *p = path[slot++ % 8];
    snprintf(p, 700, "%s/%s", folder, name);
    return p;
}

/* The row of state k of a summary (static buffer), its fields split at commas. */
static int summary_row(const char *path, int k, char *fields[64])
{
    static char line[4096];
    char *text = jt_test_read_file(path);
    assert_non_null(text);
    char *p = text;
    for (int i = 0; i <= k && p != NULL; i++) {
        p = strchr(p, '\n');
        p = p != NULL ? p + 1 : NULL;
    }
    assert_non_null(p);
    size_t n = strcspn(p, "\n");
    snprintf(line, sizeof line, "%.*s", (int)n, p);
    free(text);
    int count = 0; /* CSV: a quoted field may hold commas; quotes are kept */
    bool quoted = false;
    fields[count++] = line;
    for (char *f = line; *f != '\0' && count < 64; f++) {
        quoted = *f == '"' ? !quoted : quoted;
        if (*f == ',' && !quoted) {
            *f = '\0';
            fields[count++] = f + 1;
        }
    }
    return count;
}

/* A flown pull-up and turn: the summary's turn_rate and n columns, after A, say what was asked,
 * and the states are flown (their trims hold the manoeuvre). */
static void test_manoeuvre_summary(void **state)
{
    (void)state;
    jt_envelope *e = load(write_case("man-run", "envelope:\n"
                                                "  series:\n"
                                                "    - name: m\n"
                                                "      V: [60]\n"
                                                "      turn_rate: [0, 6]\n"
                                                "    - name: p\n"
                                                "      V: [60]\n"
                                                "      n: [0.5]\n"),
                          true);
    run_in(e, sub("man"), 2, JT_PHASE_SIMULATE);
    char *f[64];
    char *header = jt_test_read_file(summary_path(sub("man"), "m"));
    assert_non_null(strstr(header, ",A_ft,turn_rate_deg_per_s,n,H_ft,pitch_deg,"));
    free(header);
    for (int k = 0; k < 2; k++) {
        int n = summary_row(summary_path(sub("man"), "m"), k, f);
        assert_int_equal(n, 62);
        assert_close(atof(f[6]), k == 0 ? 0 : 6, 1e-9);
        assert_close(atof(f[7]), 1, 1e-12);
        assert_string_equal(f[15], "unchecked");
    }
    (void)summary_row(summary_path(sub("man"), "p"), 0, f);
    assert_close(atof(f[6]), 0, 0);
    assert_close(atof(f[7]), 0.5, 1e-12);
    assert_string_equal(f[15], "unchecked");
    jt_envelope_destroy(e);
}


/* The ground in a run (phase A, the meshes loaded): the summary's H column after n; a state
 * released low enough lands (t_ground after the separation, about where the helicopter's speed
 * carries it), one without H has empty landing columns, and a ground above the helicopter's
 * lowest point fails its state with the check's reason, at the trim or later in the flight. */
static void test_ground_summary(void **state)
{
    (void)state;
    jt_envelope *e = load(write_case("ground-run", "envelope:\n"
                                                   "  series:\n"
                                                   "    - name: g\n"
                                                   "      V: [60]\n"
                                                   "      H: [1 ft, " GROUND_H "]\n"
                                                   "    - name: air\n"
                                                   "      V: [60]\n"
                                                   "    - name: descent\n"
                                                   "      V: [60]\n"
                                                   "      R: [2000]\n"
                                                   "      H: [" GROUND_H "]\n"),
                          true);
    run_in(e, sub("ground"), 2, JT_PHASE_SIMULATE);
    char *header = jt_test_read_file(summary_path(sub("ground"), "g"));
    assert_non_null(strstr(header, ",turn_rate_deg_per_s,n,H_ft,pitch_deg,"));
    assert_non_null(strstr(header, ",polar_coverage,t_ground_s,ground_x_m,ground_y_m,validity,"));
    free(header);
    char *f[64];
    int n = summary_row(summary_path(sub("ground"), "g"), 0, f);
    assert_int_equal(n, 62);
    assert_close(atof(f[8]), 1, 1e-9);
    assert_string_equal(f[15], "failed"); /* the ground is above the skids */
    assert_non_null(strstr(f[61], "below the helicopter's lowest point"));
    n = summary_row(summary_path(sub("ground"), "g"), 1, f);
    assert_int_equal(n, 62);
    assert_string_equal(f[15], "unchecked");
    double t_sep = atof(f[16]), t_ground = atof(f[57]), x = atof(f[58]), y = atof(f[59]);
    assert_true(f[57][0] != '\0' && t_ground > t_sep);
    /* the store falls from the pylon's 1.2 m below the c.g. to the ground 3 m below: the
       ejectors and its lowest point below its c.g. make it land sooner than a free fall from
       rest after the release delay (0.05 s) would */
    assert_true(t_ground < 0.05 + sqrt(2 * (3 - 1.2) / 9.80665));
    /* carried at 60 kt from the pylon (0.5 m forward, 1.6 m right), less what drag takes */
    assert_true(x <= 0.5 + 60 * KT * t_ground + 0.5 && x > 0.5 * 60 * KT * t_ground);
    assert_true(fabs(y - 1.6) < 0.5);
    /* the database gives the same landing and the state's ground back */
    jt_run_data *d = jt_test_open_run(sub("ground"), false);
    jt_state_record r;
    jt_error err = {0};
    assert_int_equal(jt_run_data_state(d, 0, 1, &r, &err), JT_OK);
    assert_true(r.state.q.ground);
    assert_close(r.state.q.height, 3, 1e-12);
    assert_close(r.t_ground, t_ground, 1e-8); /* the summary has 9 digits */
    assert_close(r.ground_pos_ned[0], x, 1e-7);
    assert_close(r.ground_pos_ned[1], y, 1e-7);
    assert_int_equal(jt_run_data_state(d, 1, 0, &r, &err), JT_OK);
    assert_false(r.state.q.ground);
    assert_true(isnan(r.t_ground));
    jt_run_data_close(d);
    n = summary_row(summary_path(sub("ground"), "air"), 0, f);
    assert_int_equal(n, 62);
    assert_string_equal(f[8], "");
    assert_string_equal(f[15], "unchecked");
    for (int k = 57; k <= 59; k++) {
        assert_string_equal(f[k], "");
    }
    /* released 3 m up in a 2000 ft/min (10 m/s) descent: the helicopter's skids, clear of the
       ground at the trim, reach it a fraction of a second later, before the store lands */
    n = summary_row(summary_path(sub("ground"), "descent"), 0, f);
    assert_int_equal(n, 62);
    assert_string_equal(f[15], "failed");
    assert_non_null(strstr(f[61], "lowest point over the flight"));
    printf("# descent near the ground: %s\n", f[61]);
    jt_envelope_destroy(e);
}

static void test_threads_identical_and_failed_state(void **state)
{
    (void)state;
    jt_envelope *e = load(write_case("threads", ENVELOPE), true);
    jt_run_stats s1 = run_in(e, sub("t1"), 1, JT_PHASE_SIMULATE | JT_PHASE_CLEAR);
    jt_run_stats s2 = run_in(e, sub("t2"), 2, JT_PHASE_SIMULATE | JT_PHASE_CLEAR);
    jt_run_stats s4 = run_in(e, sub("t4"), 4, JT_PHASE_SIMULATE | JT_PHASE_CLEAR);
    assert_int_equal(s1.states, 18);
    assert_int_equal(s1.simulated, 18);
    assert_int_equal(s1.failed, 4); /* the four 300 kt states */
    assert_int_equal(s1.cleared, 14);
    assert_int_equal(s4.threads, 4);
    (void)s2;
    for (int k = 0; k < 2; k++) {
        const char *series = k == 0 ? "full" : "empty";
        assert_same_file(summary_path(sub("t1"), series), summary_path(sub("t2"), series));
        assert_same_file(summary_path(sub("t1"), series), summary_path(sub("t4"), series));
    }
    /* the database too: results are committed in state order in fixed batches */
    char a[800], b[800];
    snprintf(a, sizeof a, "%s/jettison.db", sub("t1"));
    snprintf(b, sizeof b, "%s/jettison.db", sub("t4"));
    assert_same_file(a, b);
    /* state 12 is 300 kt, R 0, S 0: failed, with the trim's reason; state 0 is flown */
    char *f[64];
    int n = summary_row(summary_path(sub("t1"), "full"), 12, f);
    assert_int_equal(n, 62);
    assert_string_equal(f[0], "12");
    assert_string_equal(f[1], "300");
    assert_string_equal(f[15], "failed");
    for (int k = 16; k <= 60; k++) { /* no flight: no separation, check, inflow, landing */
        assert_string_equal(f[k], "");
    }
    assert_non_null(strstr(f[61], "no trim"));
    n = summary_row(summary_path(sub("t1"), "full"), 0, f);
    assert_true(strcmp(f[15], "clear") == 0 || strcmp(f[15], "margin") == 0 ||
                strcmp(f[15], "collision") == 0);
    /* separated after the release delay (0.05 s) and the ejectors' stroke */
    assert_true(atof(f[16]) > 0.05 && atof(f[16]) < 0.5);
    assert_true(atof(f[19]) > 1);                     /* w: down, away from the pylon, m/s */
    assert_true(atof(f[26]) > 0 && atof(f[26]) < 10); /* the minimum: metres */
    assert_true(atof(f[32]) > atof(f[16]));           /* it left the danger volume after */
    /* the inflow's gap to the polar's samples, an angle, and the verdict on it */
    assert_true(atof(f[51]) >= 0 && atof(f[51]) <= 180);
    assert_true(strcmp(f[56], atof(f[51]) > 30 ? "extrapolated" : "covered") == 0);
    jt_envelope_destroy(e);
}

/* A resumed run finds everything; a changed override recomputes its series only; a changed
 * mesh recomputes phase B only; a changed polar recomputes everything. */
static void test_invalidation(void **state)
{
    (void)state;
    const char *path = write_case("inval", ENVELOPE);
    const char *dir = sub("inval-run");
    jt_envelope *e = load(path, true);
    jt_run_stats s = run_in(e, dir, 2, JT_PHASE_SIMULATE | JT_PHASE_CLEAR);
    assert_int_equal(s.simulated, 18);
    s = run_in(e, dir, 2, JT_PHASE_SIMULATE | JT_PHASE_CLEAR);
    assert_int_equal(s.simulated, 0);
    assert_int_equal(s.cleared, 0);
    assert_int_equal(s.skipped_simulate, 18);
    assert_int_equal(s.skipped_clear, 14);
    jt_envelope_destroy(e);

    /* the empty series' mass: its 2 states again, phase A and B; the full series untouched */
    char changed[sizeof ENVELOPE + 16];
    snprintf(changed, sizeof changed, "%s", ENVELOPE);
    memcpy(strstr(changed, "60 kg"), "70 kg", 5);
    write_case("inval", changed);
    e = load(path, true);
    s = run_in(e, dir, 2, JT_PHASE_SIMULATE | JT_PHASE_CLEAR);
    assert_int_equal(s.simulated, 2);
    assert_int_equal(s.skipped_simulate, 16);
    assert_int_equal(s.cleared, 2);
    jt_envelope_destroy(e);

    /* a mesh: phase B of every state, no trajectory */
    char gear[700], copy[700];
    snprintf(gear, sizeof gear, "%s/meshes/gear.stl", folder);
    snprintf(copy, sizeof copy, "%s/gear.orig", folder);
    size_t n = 0;
    unsigned char *bytes = jt_test_read_bytes(gear, &n);
    FILE *fp = fopen(copy, "wb");
    assert_non_null(fp);
    fwrite(bytes, 1, n, fp);
    fclose(fp);
    bytes[80 + 4 + 12] ^= 0x01; /* one normal's bit: content changes, geometry does not */
    fp = fopen(gear, "wb");
    fwrite(bytes, 1, n, fp);
    fclose(fp);
    e = load(path, true);
    s = run_in(e, dir, 2, JT_PHASE_SIMULATE | JT_PHASE_CLEAR);
    assert_int_equal(s.simulated, 0);
    assert_int_equal(s.cleared, 14);
    jt_envelope_destroy(e);
    rename(copy, gear);
    free(bytes);

    /* the polar: everything (phase A, then B of the flown ones) */
    char polar[700];
    snprintf(polar, sizeof polar, "%s/tank.h5", folder);
    bytes = jt_test_read_bytes(polar, &n);
    fp = fopen(polar, "ab");
    fputc(0, fp); /* a byte more at the end: HDF5 reads it alike, the hash does not */
    fclose(fp);
    e = load(path, true);
    s = run_in(e, dir, 2, JT_PHASE_SIMULATE);
    assert_int_equal(s.simulated, 18);
    jt_envelope_destroy(e);
    fp = fopen(polar, "wb");
    fwrite(bytes, 1, n, fp);
    fclose(fp);
    free(bytes);
}

static void test_database_errors(void **state)
{
    (void)state;
    const char *path = write_case("dbcase", "envelope:\n  series:\n    - {name: a, V: [60]}\n");
    jt_envelope *e = load(path, true);
    jt_run *r = NULL;
    jt_error err = {0};
    /* not a database */
    const char *dir = sub("garbage");
    assert_int_equal(mkdir(dir, 0777), 0);
    char file[800];
    snprintf(file, sizeof file, "%s/jettison.db", dir);
    jt_test_write_file(file, "this is not a database, it is a note left by someone\n");
    assert_int_equal(jt_run_open(e, dir, &r, &err), JT_ERR_FORMAT);
    assert_null(r);
    assert_non_null(strstr(err.message, "not a jettison run database"));
    assert_string_equal(err.path, file);
    /* another case's database */
    const char *other =
        write_case("dbcase-copy", "envelope:\n  series:\n    - {name: a, V: [60]}\n");
    jt_envelope *f = load(other, true);
    assert_int_equal(jt_run_open(e, sub("owned"), &r, &err), JT_OK);
    jt_run_close(r);
    r = NULL;
    assert_int_equal(jt_run_open(f, sub("owned"), &r, &err), JT_ERR_INPUT);
    assert_null(r);
    assert_non_null(strstr(err.message, "belongs to the case"));
    assert_non_null(strstr(err.message, "dbcase.yaml"));
    assert_non_null(strstr(err.message, "dbcase-copy.yaml"));
    /* without the meshes a run cannot key its trajectories (their flights end at the
       helicopter's danger volume) */
    jt_envelope *bare = load(path, false);
    assert_int_equal(jt_run_open(bare, sub("owned"), &r, &err), JT_ERR_USAGE);
    assert_null(r);
    assert_non_null(strstr(err.message, "danger volume"));
    jt_envelope_destroy(bare);
    jt_envelope_destroy(f);
    jt_envelope_destroy(e);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_full_factorial_order_and_units),
        cmocka_unit_test(test_explicit_states_and_defaults),
        cmocka_unit_test(test_overrides),
        cmocka_unit_test(test_bad_envelopes),
        cmocka_unit_test(test_manoeuvre_series),
        cmocka_unit_test(test_manoeuvre_summary),
        cmocka_unit_test(test_ground_series),
        cmocka_unit_test(test_ground_summary),
        cmocka_unit_test(test_threads_identical_and_failed_state),
        cmocka_unit_test(test_invalidation),
        cmocka_unit_test(test_database_errors),
    };
    return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
