/* A new user's own case through the program (issue 24): `plan` says the envelope's units and
 * with --states lists every state in them, prints the inertia store.inertia: from_mesh
 * derived, and `drop` says where the store is with words that match the signs. A 100 kg pod
 * with no ejectors under the left of two box pylons on a box fuselage (the bad-input
 * catalogue's meshes), its polar built from the catalogue's samples. Every line is asserted as
 * printed. */
#define _POSIX_C_SOURCE 200809L
#include "jt_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MESHES JT_TESTS_DIR "/bad-inputs/43-ejector-no-stroke"

static char dir[512];

/* A closed box of sides a, b, c centred at the origin, outward-wound, as an OBJ file. */
static void write_box(const char *path, double a, double b, double c)
{
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    for (int i = 0; i < 8; i++) {
        fprintf(fp, "v %.17g %.17g %.17g\n", (i & 1 ? a : -a) / 2, (i & 2 ? b : -b) / 2,
                (i & 4 ? c : -c) / 2);
    }
    static const int f[12][3] = {{1, 3, 4}, {1, 4, 2}, {5, 6, 8}, {5, 8, 7}, {1, 2, 6},
                                 {1, 6, 5}, {3, 7, 8}, {3, 8, 4}, {1, 5, 7}, {1, 7, 3},
                                 {2, 4, 8}, {2, 8, 6}};
    for (int i = 0; i < 12; i++) {
        fprintf(fp, "f %d %d %d\n", f[i][0], f[i][1], f[i][2]);
    }
    fclose(fp);
}

static const char case_text[] =
    "helicopter:\n"
    "  data: " JT_TESTS_DIR "/../data/helicopters/puma.yaml\n"
    "store:\n"
    "  mass: 100 kg\n"
    "  inertia: from_mesh\n"
    "  polar: store.h5\n"
    "  mount: {position: [0 m, -1.3 m, 0.775 m]}\n"
    "simulation: {duration: 0.6 s, rate: 50 Hz}\n"
    "clearance:\n"
    "  helicopter:\n"
    "    - {file: " MESHES "/fuselage.stl, name: fuselage}\n"
    "    - {file: " MESHES "/pylon_right.stl, name: pylon_right}\n"
    "    - {file: " MESHES "/pylon_left.stl, name: pylon_left}\n"
    "  store: pod.obj\n"
    "  margin: 0.1 m\n"
    "  mount: {part: pylon_left}\n"
    "envelope:\n"
    "  units: {V: m/s, R: ft/min}\n"
    "  series:\n"
    "    - {name: one, V: [0, 80 kt], R: [0, 500]}\n"
    "    - {name: turns, V: 60 kt, turn_rate: [-3, 3], H: [30, 60]}\n";

static int group_setup(void **state)
{
    (void)state;
    jt_test_mkdtemp(dir, sizeof dir);
    char path[1024], polar[1024];
    snprintf(path, sizeof path, "%s/pod.obj", dir);
    write_box(path, 1.5, 0.25, 0.25); /* sides a float holds exactly */
    snprintf(polar, sizeof polar, "%s/store.h5", dir);
    jt_test_output o = jt_test_cli("polar", "build", "--samples", MESHES "/samples.csv",
                                   "--method", "linear", "--step", "30", "-o", polar, "--quiet",
                                   NULL);
    assert_int_equal(o.code, 0);
    jt_test_output_free(&o);
    jt_test_write_in(dir, "case.yaml", case_text, NULL, NULL, 0);
    return 0;
}

static int group_teardown(void **state)
{
    (void)state;
    jt_test_rmtree(dir);
    return 0;
}

static void test_plan_units_and_states(void **state)
{
    (void)state;
    char path[1024];
    snprintf(path, sizeof path, "%s/case.yaml", dir);
    jt_test_output o = jt_test_cli("plan", path, "--states", NULL);
    if (o.code != 0) {
        fail_msg("plan: %s", o.err);
    }
    static const char inertia[] =
        "  store.inertia from_mesh: 100 kg over the mesh's 0.09375 m3, a uniform 1066.67 kg/m3: "
        "ixx 1.04167, iyy 19.2708, izz 19.2708, ixy 0, ixz 0, iyz 0 kg m2 (store axes, about "
        "the mesh's centroid (0, 0, 0) m from its origin)\n";
    char want[4096];
    snprintf(want, sizeof want,
             "envelope units (the states, the summaries' columns and bare numbers in "
             "envelope:): V m/s, R ft/min (+ down), S deg, T ISA (the offset, K; a bare number "
             "is degC), A ft, turn_rate deg/s, H ft\n"
             "series one: 4 states\n%s"
             "   state          V          R          S          T          A\n"
             "                m/s     ft/min        deg        ISA         ft\n"
             "       0          0          0          0          0          0\n"
             "       1          0        500          0          0          0\n"
             "       2    41.1556          0          0          0          0\n"
             "       3    41.1556        500          0          0          0\n"
             "series turns: 4 states\n%s"
             "   state          V          R          S          T          A  turn_rate"
             "          H\n"
             "                m/s     ft/min        deg        ISA         ft      deg/s"
             "         ft\n"
             "       0    30.8667          0          0          0          0         -3"
             "         30\n"
             "       1    30.8667          0          0          0          0         -3"
             "         60\n"
             "       2    30.8667          0          0          0          0          3"
             "         30\n"
             "       3    30.8667          0          0          0          0          3"
             "         60\n"
             "8 states in 2 series; inputs read and checked; 5 corner states flown, 0 failed\n",
             inertia, inertia);
    assert_string_equal(o.out, want);
    jt_test_output_free(&o);
    /* without --states: the units and the counts, no table */
    o = jt_test_cli("plan", path, NULL);
    assert_int_equal(o.code, 0);
    assert_null(strstr(o.out, "   state "));
    assert_non_null(strstr(o.out, "series one: 4 states\n  store.inertia from_mesh: "));
    jt_test_output_free(&o);
    /* --states is plan's: the run commands refuse it */
    o = jt_test_cli("run", path, "--states", NULL);
    assert_int_equal(o.code, 2);
    assert_non_null(strstr(o.err, "jettison run: --states is for plan"));
    jt_test_output_free(&o);
    o = jt_test_cli("plan", "--help", NULL);
    assert_non_null(strstr(o.out, "with --states it lists every state"));
    jt_test_output_free(&o);
}

/* The column named in a CSV header, or -1. */
static int column(const char *header, const char *name)
{
    int k = 0;
    size_t n = strlen(name);
    for (const char *p = header; *p != '\0' && *p != '\n'; k++) {
        if (strncmp(p, name, n) == 0 && (p[n] == ',' || p[n] == '\n')) {
            return k;
        }
        p = strchr(p, ',');
        if (p == NULL) {
            break;
        }
        p++;
    }
    return -1;
}

/* Field k of a CSV line. */
static double field(const char *line, int k)
{
    const char *p = line;
    for (int i = 0; i < k && p != NULL; i++) {
        p = strchr(p, ',');
        p = p != NULL ? p + 1 : NULL;
    }
    assert_non_null(p);
    return strtod(p, NULL);
}

static void sided(char *buf, size_t size, double v, const char *plus, const char *minus)
{
    snprintf(buf, size, "%.2f m %s", fabs(v), v <= -0.005 ? minus : plus);
}

/* drop's end line: the store from the helicopter's reference point in the ground axes (x along
 * its track, y right, z down), each figure with the word of its sign, as the CSV's last row
 * gives them. At 60 kt with 20 deg of sideslip the nose points 20 deg left of the track
 * (docs/frames.md, "Ground axes"), so the left pylon's pod is behind the reference point along
 * the track (1.3 m sin 20 deg), to its left and below (the old line said "-1.30 m beside", and
 * "-0.47 m behind" for a pod ahead). */
static void test_drop_says_where_in_words(void **state)
{
    (void)state;
    char path[1024], csv[1024];
    snprintf(path, sizeof path, "%s/case.yaml", dir);
    snprintf(csv, sizeof csv, "%s/drop.csv", dir);
    jt_test_output o = jt_test_cli("drop", path, "--V", "60kt", "--S", "20deg", "-o", csv, NULL);
    if (o.code != 0) {
        fail_msg("drop: %s", o.err);
    }
    char *text = jt_test_read_file(csv);
    assert_non_null(text);
    int kt = column(text, "time_s"), kx = column(text, "x_ned_m"), ky = column(text, "y_ned_m");
    int kz = column(text, "z_ned_m"), hx = column(text, "heli_x_ned_m");
    int hy = column(text, "heli_y_ned_m"), hz = column(text, "heli_z_ned_m");
    assert_true(kt >= 0 && kx >= 0 && ky >= 0 && kz >= 0 && hx >= 0 && hy >= 0 && hz >= 0);
    size_t len = strlen(text);
    while (len > 0 && text[len - 1] == '\n') {
        text[--len] = '\0';
    }
    const char *last = strrchr(text, '\n') + 1;
    double t = field(last, kt), x = field(last, kx) - field(last, hx);
    double y = field(last, ky) - field(last, hy), z = field(last, kz) - field(last, hz);
    char sx[48], sy[48], sz[48], head[128], want[512];
    sided(sz, sizeof sz, z, "below", "above");
    sided(sx, sizeof sx, x, "ahead", "behind");
    sided(sy, sizeof sy, y, "right", "left");
    snprintf(head, sizeof head, "\nstore after %.2f s", t);
    snprintf(want, sizeof want, ": %s, %s, %s of the helicopter's c.g. (ground axes, x along its "
             "track); ", sz, sx, sy);
    const char *line = strstr(o.out, head);
    assert_non_null(line);
    const char *end = strchr(line + 1, '\n');
    assert_non_null(strstr(line, want));
    assert_true(strstr(line, want) < end);
    /* the pod falls away behind, on the left: the words carry the signs, no figure is negative */
    assert_true(x < -0.005 && y < -0.005 && z > 0.005);
    assert_non_null(strstr(want, " m behind, "));
    assert_non_null(strstr(want, " m left of "));
    assert_null(strchr(want, '-'));
    free(text);
    jt_test_output_free(&o);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_plan_units_and_states),
        cmocka_unit_test(test_drop_says_where_in_words),
    };
    return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
