/* `jettison example DIR` (issue 7): the folder it writes plans and runs with no other data,
 * every state gets a verdict, and the physics of the drops is sane (docs/example.md, "Sanity
 * checks"). The tests run in order on one folder: write, plan and run, then read the results. */
#include "jt_test.h"

#include "jettison/envelope.h"
#include "jettison/example.h"
#include "jettison/helicopter.h"
#include "jettison/units.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define G0 9.80665
/* case.yaml's release (src/example/case.c): the part-full tank's two springs, 1.5 kN easing
   linearly to 0.3 kN each over a 50 mm stroke; the empty tank's none; a 0.05 s delay */
#define SPRING_F0 3000.0
#define SPRING_F1 600.0
#define SPRING_STROKE 0.05
#define RELEASE_DELAY 0.05
/* state indices, A fastest (docs/envelope.md): V 0..150 step 30, R [-1000, 0, 1000, 2000],
   S [-30, -15, 0, 15, 30]: (iV 4 + iR) 5 + iS */
#define STATE_INDEX(iv, ir, is) (((iv) * 4 + (ir)) * 5 + (is))
#define STATE_HOVER STATE_INDEX(0, 1, 2) /* V 0, R 0, S 0 */
#define STATE_120KT STATE_INDEX(4, 1, 2) /* V 120 kt, R 0, S 0 */
#define STATES_PER_SERIES 120

static void case_dir(char *out, size_t size)
{
    jt_test_tmpdir_path(out, size, "ex");
}

static void expect_exit(jt_test_output *r, int code, const char *what)
{
    if (r->code != code) {
        fail_msg("%s: exit %d, expected %d\nstdout: %s\nstderr: %s", what, r->code, code,
                 r->out ? r->out : "", r->err ? r->err : "");
    }
}

/* ---- a small CSV reader: header names, rows of fields ---- */

typedef struct csv_table {
    char *text;
    char **lines; /* lines[0] the header */
    int n_lines;
} csv_table;

static csv_table csv_load(const char *path)
{
    csv_table t = {.text = jt_test_read_file(path)};
    if (t.text == NULL) {
        fail_msg("cannot read %s", path);
    }
    int cap = 64;
    t.lines = malloc((size_t)cap * sizeof *t.lines);
    for (char *s = strtok(t.text, "\n"); s != NULL; s = strtok(NULL, "\n")) {
        if (t.n_lines == cap) {
            cap *= 2;
            t.lines = realloc(t.lines, (size_t)cap * sizeof *t.lines);
        }
        t.lines[t.n_lines++] = s;
    }
    assert_true(t.n_lines >= 2);
    return t;
}

static void csv_free(csv_table *t)
{
    free(t->lines);
    free(t->text);
}

/* Field k of a line into buf ("" past the end). */
static const char *csv_field(const char *line, int k, char *buf, size_t size)
{
    for (int i = 0; i < k && line != NULL; i++) {
        line = strchr(line, ',');
        line = line != NULL ? line + 1 : NULL;
    }
    size_t n = line != NULL ? strcspn(line, ",") : 0;
    n = n < size - 1 ? n : size - 1;
    memcpy(buf, line != NULL ? line : "", n);
    buf[n] = '\0';
    return buf;
}

static int csv_column(const csv_table *t, const char *name)
{
    char buf[128];
    for (int k = 0; *csv_field(t->lines[0], k, buf, sizeof buf) != '\0'; k++) {
        if (strcmp(buf, name) == 0) {
            return k;
        }
    }
    fail_msg("no column %s", name);
    return -1;
}

static double csv_number(const csv_table *t, int row, int col)
{
    char buf[128];
    return strtod(csv_field(t->lines[row], col, buf, sizeof buf), NULL);
}

/* ---- the tests ---- */

static void test_example_plans_and_runs(void **state)
{
    (void)state;
    char dir[512], path[600];
    case_dir(dir, sizeof dir);
    jt_test_output r = jt_test_cli("example", dir, NULL);
    expect_exit(&r, 0, "jettison example");
    assert_non_null(strstr(r.out, "next: jettison run"));
    jt_test_output_free(&r);
    static const char *const files[] = {
        "case.yaml",       "puma.yaml",           "tank.h5",
        "meshes/tank.stl", "meshes/fuselage.stl", "meshes/side_pylon.stl"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        snprintf(path, sizeof path, "%s/%s", dir, files[i]);
        FILE *fp = fopen(path, "rb");
        if (fp == NULL) {
            fail_msg("jettison example did not write %s", path);
        }
        fclose(fp);
    }
    snprintf(path, sizeof path, "%s/case.yaml", dir);
    r = jt_test_cli("plan", path, NULL);
    expect_exit(&r, 0, "jettison plan");
    assert_non_null(strstr(r.out, "240 states in 2 series"));
    jt_test_output_free(&r);
    r = jt_test_cli("run", path, "-q", "-j", "2", NULL);
    expect_exit(&r, 0, "jettison run");
    assert_non_null(strstr(r.out, "0 failed"));
    jt_test_output_free(&r);
}

/* Every state has a verdict: the example's envelope is inside the Puma's trim envelope, so no
 * state may fail, and every tank separates and leaves the danger volume. */
static void test_every_state_has_a_verdict(void **state)
{
    (void)state;
    static const char *const series[] = {"part-full", "empty"};
    char dir[512], path[600], buf[64];
    case_dir(dir, sizeof dir);
    for (int s = 0; s < 2; s++) {
        snprintf(path, sizeof path, "%s/results/summary-%s.csv", dir, series[s]);
        csv_table t = csv_load(path);
        assert_int_equal(t.n_lines - 1, STATES_PER_SERIES);
        int col = csv_column(&t, "result");
        for (int i = 1; i < t.n_lines; i++) {
            csv_field(t.lines[i], col, buf, sizeof buf);
            if (strcmp(buf, "clear") != 0 && strcmp(buf, "margin") != 0 &&
                strcmp(buf, "collision") != 0) {
                fail_msg("%s row %d: result '%s'", path, i, buf);
            }
        }
        csv_free(&t);
    }
}

typedef struct tally {
    int clear, margin, collision;
    double pass_lo, pass_hi; /* the closest pass over the states that did not collide */
} tally;

static tally count_series(const char *series)
{
    char dir[512], path[600], buf[64];
    case_dir(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/results/summary-%s.csv", dir, series);
    csv_table t = csv_load(path);
    int cr = csv_column(&t, "result"), cp = csv_column(&t, "d_pass_m");
    tally n = {.pass_lo = INFINITY, .pass_hi = -INFINITY};
    for (int i = 1; i < t.n_lines; i++) {
        csv_field(t.lines[i], cr, buf, sizeof buf);
        n.clear += strcmp(buf, "clear") == 0;
        n.margin += strcmp(buf, "margin") == 0;
        n.collision += strcmp(buf, "collision") == 0;
        double d = csv_number(&t, i, cp);
        if (strcmp(buf, "collision") != 0 && *csv_field(t.lines[i], cp, buf, sizeof buf)) {
            n.pass_lo = fmin(n.pass_lo, d);
            n.pass_hi = fmax(n.pass_hi, d);
        }
    }
    csv_free(&t);
    return n;
}

/* The envelope has a boundary (docs/example.md): the part-full tank, pushed off by its springs,
 * clears every state; the empty tank, dropped by gravity, collides in descent at speed, is
 * within its margin near that boundary and clear elsewhere; its closest pass varies from
 * millimetres to most of a metre. */
static void test_envelope_has_a_boundary(void **state)
{
    (void)state;
    tally full = count_series("part-full"), empty = count_series("empty");
    printf("part-full: %d clear, %d margin, %d collision, pass %.3f..%.3f m\n", full.clear,
           full.margin, full.collision, full.pass_lo, full.pass_hi);
    printf("empty: %d clear, %d margin, %d collision, pass %.3f..%.3f m\n", empty.clear,
           empty.margin, empty.collision, empty.pass_lo, empty.pass_hi);
    assert_int_equal(full.clear, STATES_PER_SERIES);
    assert_true(empty.clear > 0 && empty.margin > 0 && empty.collision > 0);
    assert_true(empty.pass_lo < 0.15 && empty.pass_hi > 0.5);
    assert_true(full.pass_hi - full.pass_lo > 0.3);
}

static csv_table load_summary(const char *series)
{
    char dir[512], path[600];
    case_dir(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/results/summary-%s.csv", dir, series);
    return csv_load(path);
}

/* The summary's validity (docs/helicopter.md, "Validity"): a vertical descent at 2000 ft/min
 * (10 m/s, about 0.85 of the Puma's hover induced velocity) is in the vortex-ring region; at 90
 * kt the same descent needs less than no power (beyond autorotation, about 1550 ft/min there);
 * level flight at 60 kt is within every model. */
static void test_validity_in_summary(void **state)
{
    (void)state;
    csv_table s = load_summary("part-full");
    int cv = csv_column(&s, "validity");
    char buf[256];
    const char *hover = csv_field(s.lines[1 + STATE_INDEX(0, 3, 2)], cv, buf, sizeof buf);
    printf("V 0, 2000 ft/min: %s\n", hover);
    assert_non_null(strstr(hover, "vortex-ring"));
    assert_string_equal(csv_field(s.lines[1 + STATE_INDEX(3, 3, 2)], cv, buf, sizeof buf),
                        "negative-power");
    assert_string_equal(csv_field(s.lines[1 + STATE_INDEX(2, 1, 2)], cv, buf, sizeof buf), "");
    csv_free(&s);
}

/* The mechanism: without sideslip the empty tank separates pitching nose up in descent (the
 * faster and steeper, the more: the air meets it from below and its Munk moment, undamped,
 * grows with the dynamic pressure) and comes back up into its pylon, a re-contact, at 90 kt
 * and above from 1000 ft/min; in a climb it pitches nose down and clears. */
static void test_empty_tank_pitches_back_into_its_pylon(void **state)
{
    (void)state;
    csv_table t = load_summary("empty");
    int cr = csv_column(&t, "result"), cq = csv_column(&t, "sep_q_degps");
    int cp = csv_column(&t, "contact_part_helicopter"), cx = csv_column(&t, "recontact");
    char buf[64];
    for (int iv = 3; iv <= 5; iv++) {
        for (int ir = 2; ir <= 3; ir++) { /* 1000, 2000 ft/min */
            int row = 1 + STATE_INDEX(iv, ir, 2);
            assert_string_equal(csv_field(t.lines[row], cr, buf, sizeof buf), "collision");
            assert_string_equal(csv_field(t.lines[row], cp, buf, sizeof buf), "side_pylon");
            assert_string_equal(csv_field(t.lines[row], cx, buf, sizeof buf), "1");
            assert_true(csv_number(&t, row, cq) > 20);
        }
        int climb = 1 + STATE_INDEX(iv, 0, 2);
        assert_true(csv_number(&t, climb, cq) < 0);
        assert_true(csv_number(&t, 1 + STATE_INDEX(iv, 3, 2), cq) >
                    csv_number(&t, 1 + STATE_INDEX(iv, 2, 2), cq)); /* steeper, faster */
    }
    int hover = 1 + STATE_HOVER;
    assert_string_equal(csv_field(t.lines[hover], cr, buf, sizeof buf), "clear");
    csv_free(&t);
}

static csv_table export_state(const char *series, int st, const char *name)
{
    char dir[512], results[600], out[600], num[16];
    case_dir(dir, sizeof dir);
    snprintf(results, sizeof results, "%s/results", dir);
    jt_test_tmpdir_path(out, sizeof out, name);
    snprintf(num, sizeof num, "%d", st);
    const char *argv[] = {JT_CLI_PATH, "export",   results, "--series", series, "--state",
                          num,         "--format", "csv",   "-o",       out,    NULL};
    jt_test_run_ok(argv);
    return csv_load(out);
}

/* The springs' push along z falls linearly with the stroke s, F = F0 - k s, k = (F0 - F1) /
 * stroke. The 6DoF helicopter recoils: a force P down at the rack moves the rack point by
 * P k_eff, k_eff = 1/m_h + (r x z)^T I^-1 (r x z) (its effective mass there), and it is pushed up
 * by the lost tank's weight too, which the loaded trim carried at the same x, y. So the stroke
 * obeys s'' = F / mu + g', 1/mu = 1/m + k_eff, g' = g (1 + m k_eff): s = A (1 - cos w t),
 * A = (F0 + mu g') / k, w = sqrt(k / mu), until the stroke is spent, then s'' = g' while the
 * helicopter's rise is not damped. k_eff = 0 is a rack that does not recoil. */
typedef struct spring_fall {
    double a, w, t_s, v_s, g_after;
} spring_fall;

static spring_fall springs(double mass, double g, double k_eff)
{
    double k = (SPRING_F0 - SPRING_F1) / SPRING_STROKE;
    double mu = 1 / (1 / mass + k_eff), g_after = g * (1 + mass * k_eff);
    spring_fall f = {.a = (SPRING_F0 + mu * g_after) / k, .w = sqrt(k / mu), .g_after = g_after};
    f.t_s = acos(1 - SPRING_STROKE / f.a) / f.w;
    f.v_s = f.a * f.w * sin(f.w * f.t_s);
    return f;
}

/* k_eff of the case's helicopter at the part-full tank's rack (x, y of its c.g., the feet
 * symmetric fore and aft), pushed along its z axis (the data set's mass and inertia: once the
 * tank has gone, the helicopter is the data set). */
static double rack_compliance(const char *dir, const char *case_text)
{
    char path[600];
    snprintf(path, sizeof path, "%s/puma.yaml", dir);
    jt_heli h;
    jt_error err = {0};
    jt_units *u = NULL;
    assert_int_equal(jt_units_create(&u, &err), JT_OK);
    assert_int_equal(jt_heli_load(path, u, &h, &err), JT_OK);
    jt_units_destroy(u);
    const char *p = strstr(case_text, "    position: [");
    assert_non_null(p);
    double x = strtod(p + 15, NULL), y = strtod(strchr(p, ',') + 1, NULL);
    /* (r x z) = (y, -x, 0); I = [[ixx, 0, -ixz], [0, iyy, 0], [-ixz, 0, izz]] */
    double det = h.ixx * h.izz - h.ixz * h.ixz;
    double inv_xx = h.izz / det, inv_yy = 1 / h.iyy;
    return 1 / h.mass + y * y * inv_xx + x * x * inv_yy;
}

static double predicted_fall(const spring_fall *f, double tau, double g)
{
    if (tau <= 0) {
        return 0;
    }
    if (tau < f->t_s) {
        return f->a * (1 - cos(f->w * tau));
    }
    double u = tau - f->t_s;
    return SPRING_STROKE + f->v_s * u + g * u * u / 2;
}

/* In hover the part-full tank's separation (the springs spent) comes at the recoiling closed
 * form's time and speed to a few per cent (the downwash pushes too); afterwards it falls at
 * least as far as from a rack that does not recoil, at most a few per cent further than from
 * one whose rise is not damped, and always further than g t^2 / 2. */
static void test_hover_fall_is_free_fall_plus_springs(void **state)
{
    (void)state;
    csv_table s = load_summary("part-full");
    int cm = csv_column(&s, "t_separation_s"), cw = csv_column(&s, "sep_w_mps");
    double t_sep = csv_number(&s, 1 + STATE_HOVER, cm), w_sep = csv_number(&s, 1 + STATE_HOVER,
                                                                          cw);
    csv_free(&s);
    char dir[512], path[600];
    case_dir(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/case.yaml", dir);
    char *text = jt_test_read_file(path);
    assert_non_null(text);
    double mass = strtod(strstr(text, "  mass: ") + 8, NULL);
    double k_eff = rack_compliance(dir, text);
    free(text);
    csv_table t = export_state("part-full", STATE_HOVER, "hover.csv");
    int ct = csv_column(&t, "t_s"), cz = csv_column(&t, "rel_z_heli_m");
    double z0 = csv_number(&t, 1, cz);
    /* gravity along the helicopter's z, rolled a few degrees in the hover trim */
    int cr = csv_column(&t, "heli_q_x");
    double qx = csv_number(&t, 1, cr), g = G0 * (1 - 2 * qx * qx);
    spring_fall f = springs(mass, g, k_eff), rigid = springs(mass, g, 0);
    printf("springs: stroke spent at %.4f s (closed form %.4f, rigid rack %.4f), %.4f m/s (%.4f, "
           "%.4f)\n",
           t_sep, RELEASE_DELAY + f.t_s, RELEASE_DELAY + rigid.t_s, w_sep, f.v_s, rigid.v_s);
    /* the hover's downwash adds its push to the springs': a few per cent */
    assert_close(t_sep, RELEASE_DELAY + f.t_s, 0.03 * f.t_s);
    assert_close(w_sep, f.v_s, 0.03 * f.v_s);
    int checked = 0;
    for (int i = 1; i < t.n_lines; i++) {
        double time = csv_number(&t, i, ct), dz = csv_number(&t, i, cz) - z0;
        double tau = time - RELEASE_DELAY;
        if (tau <= 1e-9) {
            assert_true(fabs(dz) < 1e-9); /* held on the hooks */
            continue;
        }
        double low = predicted_fall(&rigid, tau, g), high = predicted_fall(&f, tau, f.g_after);
        /* the downwash, faster than the fall, pushes it down too: a few % more */
        if (tau >= 0.1 && (dz < low - 1e-4 || dz > 1.06 * high || dz < g * tau * tau / 2)) {
            fail_msg("t %.2f s: fell %.4f m, closed forms %.4f (rigid rack) to %.4f m, g t^2/2 "
                     "%.4f m",
                     time, dz, low, high, g * tau * tau / 2);
        }
        checked += tau >= 0.1;
    }
    assert_true(checked > 40);
    csv_free(&t);
}

/* How far aft the tank moved relative to the helicopter beyond what gravity's share along the
 * helicopter's x (its trim pitch tilts its axes) explains, over the first n samples: the air's
 * drag. */
static double aft_beyond_gravity(const csv_table *t, int n)
{
    int cx = csv_column(t, "rel_x_heli_m"), ct = csv_column(t, "t_s");
    int cw = csv_column(t, "heli_q_w"), cy = csv_column(t, "heli_q_y");
    int cxq = csv_column(t, "heli_q_x"), cz = csv_column(t, "heli_q_z");
    double qw = csv_number(t, 1, cw), qx = csv_number(t, 1, cxq), qy = csv_number(t, 1, cy),
           qz = csv_number(t, 1, cz);
    double g_x = G0 * 2 * (qx * qz - qw * qy); /* NED's down in helicopter axes, x */
    double tau = csv_number(t, n - 1, ct) - RELEASE_DELAY;
    double dx = csv_number(t, n - 1, cx) - csv_number(t, 1, cx);
    return -(dx - 0.5 * g_x * tau * tau);
}

/* At 120 kt the air's drag carries the tank aft relative to the helicopter, beyond gravity's
 * share, far more than in hover over the same time. */
static void test_forward_flight_carries_the_tank_aft(void **state)
{
    (void)state;
    csv_table h = export_state("part-full", STATE_HOVER, "hover.csv");
    csv_table f = export_state("part-full", STATE_120KT, "fast.csv");
    int n = h.n_lines < f.n_lines ? h.n_lines : f.n_lines;
    double aft_hover = aft_beyond_gravity(&h, n), aft_fast = aft_beyond_gravity(&f, n);
    printf("aft beyond gravity over %d samples: %.3f m at 120 kt, %.3f m in hover\n", n - 1,
           aft_fast, aft_hover);
    assert_true(aft_fast > aft_hover + 0.05);
    csv_free(&h);
    csv_free(&f);
}

static void test_refuses_a_used_folder_unless_forced(void **state)
{
    (void)state;
    char dir[512];
    case_dir(dir, sizeof dir);
    jt_test_output r = jt_test_cli("example", dir, NULL);
    expect_exit(&r, 4, "jettison example on a used folder");
    assert_non_null(strstr(r.err, "not empty"));
    assert_non_null(strstr(r.err, "--force"));
    jt_test_output_free(&r);
    r = jt_test_cli("example", dir, "--force", NULL);
    expect_exit(&r, 0, "jettison example --force");
    jt_test_output_free(&r);
}

/* --full is the 13 V x 5 R x 5 S x 2 T x 2 A envelope, split between the series: the
 * case loads and expands to 1300 states (through the library, not `jettison plan`, which also
 * flies the corners: 50 s under ASan, and the quick case's plan runs above). */
static void test_full_envelope_plans_1300_states(void **state)
{
    (void)state;
    char dir[512], path[600];
    jt_test_tmpdir_path(dir, sizeof dir, "full");
    jt_test_output r = jt_test_cli("example", dir, "--full", NULL);
    expect_exit(&r, 0, "jettison example --full");
    jt_test_output_free(&r);
    snprintf(path, sizeof path, "%s/case.yaml", dir);
    jt_error err = {0};
    jt_units *u = NULL;
    jt_envelope *e = NULL;
    assert_int_equal(jt_units_create(&u, &err), JT_OK);
    jt_envelope_opts o = {0};
    if (jt_envelope_load(path, u, &o, &e, &err) != JT_OK) {
        fail_msg("the --full case does not load: %s", err.message);
    }
    assert_int_equal(jt_envelope_series_count(e), 2);
    int states = 0;
    for (int k = 0; k < jt_envelope_series_count(e); k++) {
        states += jt_envelope_state_count(e, k);
    }
    assert_int_equal(states, 1300);
    jt_envelope_destroy(e);
    jt_units_destroy(u);
}

static void test_bad_options_name_the_field(void **state)
{
    (void)state;
    char dir[512];
    jt_test_tmpdir_path(dir, sizeof dir, "bad");
    jt_example_case_opts o = {.polar_step_deg = 7};
    jt_error err = {0};
    assert_int_equal(jt_example_write_case(dir, &o, &err), JT_ERR_INPUT);
    assert_string_equal(err.field, "polar_step_deg");
    o = (jt_example_case_opts){.geometry = {.resolution = 9}};
    assert_int_equal(jt_example_write_case(dir, &o, &err), JT_ERR_INPUT);
    jt_test_output r = jt_test_cli("example", dir, "--resolution", "0", NULL);
    expect_exit(&r, 2, "jettison example --resolution 0");
    jt_test_output_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_example_plans_and_runs),
        cmocka_unit_test(test_every_state_has_a_verdict),
        cmocka_unit_test(test_envelope_has_a_boundary),
        cmocka_unit_test(test_validity_in_summary),
        cmocka_unit_test(test_empty_tank_pitches_back_into_its_pylon),
        cmocka_unit_test(test_hover_fall_is_free_fall_plus_springs),
        cmocka_unit_test(test_forward_flight_carries_the_tank_aft),
        cmocka_unit_test(test_refuses_a_used_folder_unless_forced),
        cmocka_unit_test(test_full_envelope_plans_1300_states),
        cmocka_unit_test(test_bad_options_name_the_field),
    };
    return cmocka_run_group_tests(tests, jt_test_tmpdir_setup, jt_test_tmpdir_teardown);
}
