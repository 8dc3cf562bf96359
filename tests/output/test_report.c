/* jettison report (docs/report.md), on a small run of the example tank-drop case. Oracles: the
 * run's own summary CSVs, read here independently of the report's code (the table's rows and
 * their d_pass), the file system (every link of the front page resolves, nothing is left behind
 * by a refusal), and the exact clearance figures of the run (the distance plot's per-part
 * distances meet the summary's closest pass at its time). The browser test
 * (tests/report/test_report_browser.py) opens the same kind of report in Chromium. */
#define _DEFAULT_SOURCE /* fork, opendir, flock */
#include "jt_test.h"

#include "jettison/report.h"
#include "jettison/run.h"
#include "jettison/run_data.h"
#include "jettison/units.h"

#include <dirent.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

/* A grid that clears and a list whose ejectors push the tank up into its pylon (collisions),
 * with one state that does not trim (300 kt: failed, no trajectory, no page). */
static const char ENVELOPE[] =
    "envelope:\n"
    "  series:\n"
    "    - name: full\n"
    "      V: [0 kt, 60 kt, 120 kt]\n"
    "      R: [0, 1000]\n"
    "    - name: up\n"
    "      states:\n"
    "        - {V: 0 kt}\n"
    "        - {V: 80 kt, R: 500 ft/min}\n"
    "        - {V: 300 kt}\n"
    "      override:\n"
    "        store:\n"
    "          release:\n"
    "            ejectors:\n"
    "              - {point: [0.4 m, 0 m, -0.25 m], axis: [0, 0, -1], force: 10 kN, "
    "stroke: 0.1 m}\n"
    "              - {point: [-0.4 m, 0 m, -0.25 m], axis: [0, 0, -1], force: 10 kN, "
    "stroke: 0.1 m}\n";

enum { N_FULL = 6, N_UP = 3 };

static char case_path[512], run_dir[512];

static int group_setup(void **state)
{
    jt_test_tmpdir_setup(state);
    jt_test_make_example_run(ENVELOPE, "1.5 s", "run", case_path, sizeof case_path, run_dir,
                             sizeof run_dir);
    return 0;
}

/* ---- the summary, read independently -------------------------------------------------------- */

typedef struct row {
    char result[32];
    double d_pass; /* NaN when empty */
} row;

/* The rows of summary-<series>.csv by state; returns their count. */
static int read_summary(const char *series, row *rows, int max)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/summary-%s.csv", run_dir, series);
    jt_test_table t = jt_test_read_table(path);
    int n = 0;
    for (; n < t.n_rows && n < max; n++) {
        const char *d = jt_test_table_field(&t, n, "d_pass_m");
        snprintf(rows[n].result, sizeof rows[n].result, "%s", jt_test_table_field(&t, n, "result"));
        rows[n].d_pass = d[0] != '\0' ? strtod(d, NULL) : NAN;
    }
    jt_test_table_free(&t);
    return n;
}

/* ---- helpers ------------------------------------------------------------------------------- */

static char *read_in(const char *dir, const char *rel)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, rel);
    char *text = jt_test_read_file(path);
    if (text == NULL) {
        fail_msg("%s: not written", path);
    }
    return text;
}

static int count_of(const char *text, const char *what)
{
    int n = 0;
    for (const char *p = strstr(text, what); p != NULL; p = strstr(p + 1, what)) {
        n++;
    }
    return n;
}

/* Every href and src of a page names a file of the report. */
static void assert_links_resolve(const char *dir, const char *page_dir, const char *text)
{
    static const char *const attrs[] = {"href=\"", "src=\""};
    for (int a = 0; a < 2; a++) {
        for (const char *p = strstr(text, attrs[a]); p != NULL; p = strstr(p + 1, attrs[a])) {
            const char *v = p + strlen(attrs[a]), *end = strchr(v, '"');
            char rel[512], path[1024];
            snprintf(rel, sizeof rel, "%.*s", (int)(end - v), v);
            assert_null(strstr(rel, "://")); /* nothing is fetched */
            snprintf(path, sizeof path, "%s/%s%s", dir, page_dir, rel);
            struct stat sb;
            if (stat(path, &sb) != 0) {
                fail_msg("%s links to %s, which is not there", page_dir, rel);
            }
        }
    }
}

/* No folder of the report's name, nor its temporary one, is left beside base. */
static void assert_nothing_left(const char *parent, const char *base)
{
    DIR *d = opendir(parent);
    assert_non_null(d);
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (strncmp(e->d_name, base, strlen(base)) == 0) {
            closedir(d);
            fail_msg("%s/%s was left behind", parent, e->d_name);
        }
    }
    closedir(d);
}

static jt_report_opts quiet_opts(const char *out)
{
    jt_report_opts o = jt_report_opts_default();
    o.output = out;
    o.max_triangles_heli = 4000; /* the 3D view's helicopter: small, the test is not about it */
    return o;
}

/* ---- tests ----------------------------------------------------------------------------------- */

/* The table has a row per state with the summary's verdict and d_pass; the default picks every
 * state that is not clear plus the worst N; every link resolves. */
static void test_front_page(void **state)
{
    (void)state;
    char out[1024];
    jt_test_tmpdir_path(out, sizeof out, "rep-front");
    jt_report_opts o = quiet_opts(out);
    o.worst = 2;
    jt_report_info info;
    jt_error err = {0};
    assert_int_equal(jt_report_write(run_dir, &o, &info, &err), JT_OK);
    assert_int_equal(info.states, N_FULL + N_UP);
    char *index = read_in(out, "index.html");
    assert_int_equal(count_of(index, "<tr data-verdict="), N_FULL + N_UP);
    row full[N_FULL], up[N_UP];
    assert_int_equal(read_summary("full", full, N_FULL), N_FULL);
    assert_int_equal(read_summary("up", up, N_UP), N_UP);
    int not_clear = 0, clear = 0;
    for (int i = 0; i < N_UP; i++) {
        not_clear += strcmp(up[i].result, "clear") != 0 && strcmp(up[i].result, "failed") != 0;
    }
    for (int i = 0; i < N_FULL; i++) {
        clear += strcmp(full[i].result, "clear") == 0;
        not_clear += strcmp(full[i].result, "clear") != 0 && strcmp(full[i].result, "failed");
    }
    assert_true(clear >= 2 && not_clear >= 1); /* the fixture has both kinds */
    /* every non-clear state with a trajectory, and the 2 worst of all (which may be among
       them) */
    assert_true(info.pages >= not_clear && info.pages <= not_clear + 2);
    /* no worst at all: still every state that is not clear, whatever its rank */
    char none[1024];
    jt_test_tmpdir_path(none, sizeof none, "rep-none");
    jt_report_opts o0 = quiet_opts(none);
    o0.worst = 0;
    jt_report_info info0;
    assert_int_equal(jt_report_write(run_dir, &o0, &info0, &err), JT_OK);
    assert_int_equal(info0.pages, not_clear);
    assert_int_equal(count_of(index, "<a href=\"states/"), info.pages);
    assert_string_equal(strstr(up[2].result, "failed"), "failed");
    assert_null(strstr(index, "href=\"states/up-2.html\"")); /* a failed state has no page */
    assert_links_resolve(out, "", index);
    free(index);
}

/* The d_pass column is the summary's number, to the digit the table shows and exactly in its
 * sort key. */
static void test_table_values(void **state)
{
    (void)state;
    char out[1024];
    jt_test_tmpdir_path(out, sizeof out, "rep-front");
    char *index = read_in(out, "index.html");
    row full[N_FULL];
    read_summary("full", full, N_FULL);
    for (int i = 0; i < N_FULL; i++) {
        char key[64];
        snprintf(key, sizeof key,
                 "data-series=\"full\"><td>full</td><td class=\"n\" "
                 "data-v=\"%d\">",
                 i);
        const char *p = strstr(index, key);
        assert_non_null(p);
        /* the cells after the state: V R S T A, verdict, then d_pass */
        const char *verdict = strstr(p, "class=\"verdict ");
        assert_non_null(verdict);
        assert_non_null(strstr(verdict, full[i].result));
        const char *d = strstr(verdict, "<td class=\"n\"");
        if (isnan(full[i].d_pass)) {
            assert_true(strncmp(d, "<td class=\"n\">", 14) == 0); /* no number: sorts last */
        } else {
            double v = strtod(strstr(d, "data-v=\"") + 8, NULL);
            assert_float_equal(v, full[i].d_pass, 1e-9 * fmax(1.0, v));
        }
    }
    free(index);
}

/* The distance plot's per-part distances meet the summary's closest pass at its time: the
 * same figure from the pass search and from plain queries. */
static void test_part_distances(void **state)
{
    (void)state;
    jt_run_data *d = jt_test_open_run(run_dir, true);
    jt_state_record rec;
    jt_error err = {0};
    int checked = 0;
    for (int i = 0; i < N_FULL; i++) {
        assert_int_equal(jt_run_data_state(d, 0, i, &rec, &err), JT_OK);
        if (!isfinite(rec.d_pass)) {
            continue;
        }
        jt_run_traj tr;
        assert_int_equal(jt_run_data_trajectory(d, 0, i, &tr, &err), JT_OK);
        const jt_mesh *heli = jt_run_data_helicopter(d, 0);
        int np = jt_mesh_part_count(heli), part = -1;
        for (int p = 0; p < np; p++) {
            part = strcmp(jt_mesh_get_part(heli, p)->name, rec.pass_part) == 0 ? p : part;
        }
        assert_true(part >= 0);
        double t[1] = {rec.t_pass}, *dist = malloc((size_t)np * sizeof *dist);
        assert_int_equal(jt_run_data_part_distances(d, 0, &tr, t, 1, 0.0, dist, &err), JT_OK);
        /* the pass is found to distance_tolerance (1 mm) */
        assert_float_equal(dist[part], rec.d_pass, 1.01e-3);
        for (int p = 0; p < np; p++) {
            assert_true(dist[p] >= 0.0);
        }
        free(dist);
        jt_run_traj_free(&tr);
        checked++;
    }
    assert_true(checked > 0);
    jt_run_data_close(d);
}

/* With a camera each page gets its five frames, and they resolve. */
static void test_camera_frames(void **state)
{
    (void)state;
    char out[1024], cam_path[1024];
    jt_test_tmpdir_path(out, sizeof out, "rep-camera");
    jt_test_tmpdir_path(cam_path, sizeof cam_path, "camera.yaml");
    jt_test_write_file(cam_path, "position: [3 m, 2.5 m, 0.5 m]\nlook_at: [0 m, 1 m, 1 m]\n"
                                 "roll: 0 deg\nfov: 70 deg\nwidth: 640\nheight: 360\n");
    jt_units *u = NULL;
    jt_camera cam;
    jt_error err = {0};
    assert_int_equal(jt_units_create(&u, &err), JT_OK);
    assert_int_equal(jt_camera_load(cam_path, u, &cam, &err), JT_OK);
    jt_units_destroy(u);
    jt_report_opts o = quiet_opts(out);
    o.pick = JT_REPORT_LIST;
    o.list = "full:0";
    o.camera = &cam;
    assert_int_equal(jt_report_write(run_dir, &o, NULL, &err), JT_OK);
    char *page = read_in(out, "states/full-0.html");
    assert_int_equal(count_of(page, "src=\"full-0/render-t"), 5);
    assert_links_resolve(out, "states/", page);
    free(page);
}

/* print.html holds the front page and every page, without the 3D view; --pdf prints it on A4
 * (with Chromium; skipped without it unless JT_REQUIRE_BROWSER=1). */
static void test_print_document(void **state)
{
    (void)state;
    char out[1024];
    jt_test_tmpdir_path(out, sizeof out, "rep-print");
    jt_report_opts o = quiet_opts(out);
    o.pick = JT_REPORT_LIST;
    o.list = "up:0,full:1";
    jt_error err = {0};
    assert_int_equal(jt_report_write(run_dir, &o, NULL, &err), JT_OK);
    char *doc = read_in(out, "print.html");
    assert_int_equal(count_of(doc, "<article class=\"state-page\">"), 2);
    assert_int_equal(count_of(doc, "<tr data-verdict="), N_FULL + N_UP);
    assert_null(strstr(doc, "<script"));  /* for paper: no scripts, no 3D view */
    assert_null(strstr(doc, "\x01"));     /* every marker resolved */
    assert_non_null(strstr(doc, "src=\"states/up-0/")); /* a page's pictures from the root */
    assert_links_resolve(out, "", doc);
    free(doc);
    char *page = read_in(out, "states/up-0.html");
    assert_non_null(strstr(page, "href=\"../index.html\""));
    free(page);
    if (!jt_test_on_path("chromium")) {
        if (getenv("JT_REQUIRE_BROWSER") != NULL) {
            fail_msg("chromium is not on the PATH and JT_REQUIRE_BROWSER is set");
        }
        return;
    }
    assert_int_equal(jt_report_print_pdf(out, NULL, 300.0, &err), JT_OK);
    char pdf[1100];
    snprintf(pdf, sizeof pdf, "%s/report.pdf", out);
    size_t len = 0;
    unsigned char *bytes = jt_test_read_bytes(pdf, &len);
    assert_true(len > 1000 && memcmp(bytes, "%PDF-", 5) == 0);
    /* A4 is 595.28 x 841.89 pt; Chromium rounds it to whole device pixels */
    char *text = malloc(len + 1);
    memcpy(text, bytes, len);
    text[len] = '\0';
    for (size_t k = 0; k < len; k++) {
        text[k] = text[k] == '\0' ? ' ' : text[k];
    }
    const char *box = strstr(text, "/MediaBox [0 0 ");
    assert_non_null(box);
    char *end = NULL;
    double w = strtod(box + 15, &end), h = strtod(end, NULL);
    assert_float_equal(w, 595.28, 0.5);
    assert_float_equal(h, 841.89, 0.5);
    free(text);
    free(bytes);
}

/* A second report replaces the first one whole; the same run gives the same bytes. */
static void test_replace_and_determinism(void **state)
{
    (void)state;
    char a[1024], b[1024];
    jt_test_tmpdir_path(a, sizeof a, "rep-a");
    jt_test_tmpdir_path(b, sizeof b, "rep-b");
    jt_report_opts o = quiet_opts(a);
    o.pick = JT_REPORT_LIST;
    o.list = "up:0,full:1";
    jt_error err = {0};
    assert_int_equal(jt_report_write(run_dir, &o, NULL, &err), JT_OK);
    assert_int_equal(jt_report_write(run_dir, &o, NULL, &err), JT_OK); /* replaces it */
    o.output = b;
    assert_int_equal(jt_report_write(run_dir, &o, NULL, &err), JT_OK);
    static const char *const files[] = {"index.html", "states/up-0.html", "states/full-1.html"};
    for (int k = 0; k < 3; k++) {
        char *x = read_in(a, files[k]), *y = read_in(b, files[k]);
        assert_string_equal(x, y);
        free(x);
        free(y);
    }
    char *page = read_in(a, "states/up-0.html");
    assert_links_resolve(a, "states/", page);
    free(page);
    char parent[1024];
    snprintf(parent, sizeof parent, "%s", jt_test_tmpdir());
    assert_nothing_left(parent, "rep-a.");
}

static void assert_refused(const char *run, jt_report_opts *o, jt_status want, const char *text)
{
    jt_error err = {0};
    assert_int_equal(jt_report_write(run, o, NULL, &err), want);
    if (strstr(err.message, text) == NULL) {
        fail_msg("expected '%s' in: %s", text, err.message);
    }
}

/* Bad input: each refused with its reason, and nothing left behind. */
static void test_refusals(void **state)
{
    (void)state;
    char out[1024], missing[1024], mine[1024];
    jt_test_tmpdir_path(out, sizeof out, "rep-bad");
    jt_test_tmpdir_path(missing, sizeof missing, "no-such-run");
    jt_report_opts o = quiet_opts(out);
    assert_refused(missing, &o, JT_ERR_IO, "no run folder");
    o.pick = JT_REPORT_LIST;
    o.list = "full:99";
    assert_refused(run_dir, &o, JT_ERR_USAGE, "has no state 99");
    o.list = "nonesuch:1";
    assert_refused(run_dir, &o, JT_ERR_USAGE, "nonesuch");
    o.list = "3";
    assert_refused(run_dir, &o, JT_ERR_USAGE, "expected SERIES:N");
    o.list = "up:2";
    assert_refused(run_dir, &o, JT_ERR_USAGE, "no trajectory");
    assert_nothing_left(jt_test_tmpdir(), "rep-bad");
    /* a folder of the user's is never replaced */
    jt_test_tmpdir_path(mine, sizeof mine, "mine");
    assert_int_equal(mkdir(mine, 0777), 0);
    char keep[1100];
    snprintf(keep, sizeof keep, "%s/notes.txt", mine);
    jt_test_write_file(keep, "mine\n");
    o = quiet_opts(mine);
    assert_refused(run_dir, &o, JT_ERR_IO, "is not a report");
    char *text = jt_test_read_file(keep);
    assert_string_equal(text, "mine\n");
    free(text);
    assert_nothing_left(jt_test_tmpdir(), "mine.");
}

/* A run still running (another process holds its writer's lock, as jt_run_open does: a run of
 * the same folder is refused) is refused: its results may still change. Once that process is
 * gone, however it ended, the lock is gone with it. */
static void test_running_run(void **state)
{
    (void)state;
    char out[1024];
    jt_test_tmpdir_path(out, sizeof out, "rep-running");
    int ready[2];
    assert_int_equal(pipe(ready), 0);
    pid_t child = fork();
    assert_true(child >= 0);
    if (child == 0) { /* the "run": holds the folder's lock */
        int fd = open(run_dir, O_RDONLY | O_DIRECTORY);
        char ok = fd >= 0 && flock(fd, LOCK_EX | LOCK_NB) == 0 ? 'y' : 'n';
        (void)write(ready[1], &ok, 1);
        pause();
        _exit(0);
    }
    char ok = 0;
    assert_int_equal(read(ready[0], &ok, 1), 1);
    assert_int_equal(ok, 'y');
    jt_report_opts o = quiet_opts(out);
    o.worst = 0;
    assert_refused(run_dir, &o, JT_ERR_IO, "still running");
    assert_nothing_left(jt_test_tmpdir(), "rep-running");
    /* and a second run of the folder: refused, naming the lock */
    jt_test_output r = jt_test_cli("run", case_path, "-o", run_dir, "-q", NULL);
    assert_int_equal(r.code, 3);
    assert_non_null(strstr(r.err, "another run is writing this run folder"));
    jt_test_output_free(&r);
    kill(child, SIGKILL); /* killed, as a crashed run would be */
    int status;
    waitpid(child, &status, 0);
    close(ready[0]);
    close(ready[1]);
    jt_error err = {0};
    assert_int_equal(jt_run_check_idle(run_dir, &err), JT_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_front_page),
        cmocka_unit_test(test_table_values),
        cmocka_unit_test(test_part_distances),
        cmocka_unit_test(test_replace_and_determinism),
        cmocka_unit_test(test_camera_frames),
        cmocka_unit_test(test_print_document),
        cmocka_unit_test(test_refusals),
        cmocka_unit_test(test_running_run),
    };
    return cmocka_run_group_tests_name("output.report", tests, group_setup,
                                       jt_test_tmpdir_teardown);
}
