/* Oracle: the run's own summary CSVs, read here independently of the plotting code, and the
 * stored trajectories and meshes. The PNGs cairo wrote are read back: each state's cell on its
 * V-R map must show the verdict colour of the summary's `result` in its ring and the distance
 * colour of its `d_pass_m` (the closest pass) in its fill; the distance curve must pass through the pixel of
 * the history's minimum; the side view must be grey at a helicopter vertex and the path's colour
 * at a trajectory sample. The geometry (a state's cell, a point's pixel) comes from
 * output/plot_impl.h, the same functions that drew them; the values come from the summary.
 *
 * The run: the example tank-drop case (jt_test_make_example_run), 1.5 s flights, three series:
 * a 3 x 2 x 2 grid that clears (with a distance history), an explicit list of states with the
 * ejectors pushing the tank up through its pylon, which it meets at the end of their stroke
 * (re-contacts: collisions; 300 kt does not trim: failed; not a grid), and a 0.9 m margin that
 * the tank's pass by the main gear at about 0.81 m violates (margin; no stored history, so the
 * plot computes one). */
#define _POSIX_C_SOURCE 200809L /* opendir */
#include "jt_test.h"

#include "core/util.h"
#include "jettison/plots.h"
#include "output/env_plot.h"
#include "output/plot_impl.h"

#include <cairo.h>

#include <dirent.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static const char ENVELOPE[] =
    "envelope:\n"
    "  series:\n"
    "    - name: full\n"
    "      V: [0 kt, 60 kt, 120 kt]\n"
    "      R: [0, 1000]\n"
    "      S: [0 deg, 10 deg]\n"
    "      override:\n"
    "        clearance: {history: true}\n"
    "    - name: up\n"
    "      states:\n"
    "        - {V: 0 kt}\n"
    "        - {V: 80 kt, R: 500 ft/min}\n"
    "        - {V: 300 kt}\n"
    "        - {V: 40 kt, R: -500 ft/min, S: 5 deg}\n"
    "      override:\n"
    "        store:\n"
    "          release:\n"
    "            ejectors:\n"
    "              - {point: [0.4 m, 0 m, -0.25 m], axis: [0, 0, -1], force: 10 kN, "
    "stroke: 0.1 m}\n"
    "              - {point: [-0.4 m, 0 m, -0.25 m], axis: [0, 0, -1], force: 10 kN, "
    "stroke: 0.1 m}\n"
    "        clearance: {history: true}\n"
    "    - name: tight\n"
    "      V: [0 kt, 80 kt]\n"
    "      override:\n"
    "        clearance: {history: false, margin: 0.9 m, mount: {part: pylon}}\n";

static const char *const SERIES[] = {"full", "up", "tight"};
enum { N_SERIES = 3 };

static char case_path[512], run_dir[512];

static int group_setup(void **state)
{
    jt_test_tmpdir_setup(state);
    jt_test_make_example_run(ENVELOPE, "1.5 s", "run", case_path, sizeof case_path, run_dir,
                             sizeof run_dir);
    return 0;
}

/* ---- the summary, read independently ------------------------------------------------------ */

typedef struct row {
    char result[32];
    double d_pass; /* the closest pass, what the map's fill shows; NaN when empty */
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

static jt_verdict verdict_of(const char *name)
{
    for (int v = JT_VERDICT_PENDING; v <= JT_VERDICT_COLLISION; v++) {
        if (strcmp(jt_verdict_name((jt_verdict)v), name) == 0) {
            return (jt_verdict)v;
        }
    }
    fail_msg("unknown result '%s' in a summary", name);
    return JT_VERDICT_PENDING;
}

/* ---- pixels ------------------------------------------------------------------------------- */

static double colour_diff(jt_plot_rgb a, jt_plot_rgb b)
{
    return fmax(fabs(a.r - b.r), fmax(fabs(a.g - b.g), fabs(a.b - b.b)));
}

/* The closest colour to want among the pixels within r of (x, y). */
static double nearest_colour(const jt_plot_image *im, double x, double y, int r, jt_plot_rgb want)
{
    double best = INFINITY;
    for (int j = -r; j <= r; j++) {
        for (int i = -r; i <= r; i++) {
            jt_plot_rgb c = jt_plot_image_at(im, (int)floor(x) + i, (int)floor(y) + j);
            best = isnan(c.r) ? best : fmin(best, colour_diff(c, want));
        }
    }
    return best;
}

static int distinct_colours(const jt_plot_image *im)
{
    int n = 0;
    uint32_t seen[64];
    for (size_t i = 0; i < (size_t)im->w * (size_t)im->h && n < 64; i += 7) {
        bool found = false;
        for (int k = 0; k < n && !found; k++) {
            found = seen[k] == im->px[i];
        }
        if (!found) {
            seen[n++] = im->px[i];
        }
    }
    return n;
}

static void read_png(const char *path, jt_plot_image *im, int w, int h)
{
    jt_error err = {0};
    assert_int_equal(jt_plot_image_read(path, im, &err), JT_OK);
    assert_int_equal(im->w, w);
    assert_int_equal(im->h, h);
    assert_true(distinct_colours(im) > 8); /* not blank */
}

static void assert_svg(const char *path)
{
    char *text = jt_test_read_file(path);
    assert_non_null(text);
    assert_true(strncmp(text, "<?xml", 5) == 0);
    assert_non_null(strstr(text, "</svg>"));
    free(text);
}

/* ---- written files ------------------------------------------------------------------------ */

typedef struct written {
    int n;
    char paths[64][1024];
} written;

static void on_file(void *ctx, const char *path)
{
    written *w = ctx;
    assert_true(w->n < 64);
    snprintf(w->paths[w->n++], sizeof w->paths[0], "%s", path);
}

static int count_files(const char *dir, const char *needle)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    int n = 0;
    for (struct dirent *e = readdir(d); e != NULL; e = readdir(d)) {
        n += e->d_name[0] != '.' && (needle == NULL || strstr(e->d_name, needle) != NULL);
    }
    closedir(d);
    return n;
}

/* ---- the V-R maps ------------------------------------------------------------------------- */

/* Every state's cell shows its summary row: the verdict in the ring, the distance in the fill. */
/* The gap between two side-by-side cells (by their pixels) is black where the summary's
 * verdicts differ, the page's white where they agree: the verdict boundary. */
static void check_boundaries(const jt_plot_vr_map *m, const jt_plot_image *im, const row *rows,
                             const jt_plot_frame *f, int *black, int *white)
{
    for (int a = 0; a < m->n; a++) {
        jt_plot_frame ca = jt_plot_vr_cell(m, f, a);
        for (int b = 0; b < m->n; b++) {
            jt_plot_frame cb = jt_plot_vr_cell(m, f, b);
            bool right = cb.y0 == ca.y0 && cb.x0 == ca.x0 + ca.w + 3; /* VR_GAP */
            bool above = cb.x0 == ca.x0 && cb.y0 + cb.h + 3 == ca.y0;
            if (!right && !above) {
                continue;
            }
            bool differ = strcmp(rows[m->cells[a].state].result,
                                 rows[m->cells[b].state].result) != 0;
            jt_plot_rgb got = right ? jt_plot_image_at(im, ca.x0 + ca.w + 1, ca.y0 + ca.h / 2)
                                    : jt_plot_image_at(im, ca.x0 + ca.w / 2, ca.y0 - 2);
            jt_plot_rgb want = differ ? (jt_plot_rgb){0, 0, 0} : (jt_plot_rgb){1, 1, 1};
            if (colour_diff(got, want) > 0.01) {
                fail_msg("%s %s: the gap between states %d and %d is (%.3f %.3f %.3f): expected "
                         "%s (%s, %s)",
                         m->series, m->tag, m->cells[a].state, m->cells[b].state, got.r, got.g,
                         got.b, differ ? "black" : "white", rows[m->cells[a].state].result,
                         rows[m->cells[b].state].result);
            }
            *black += differ;
            *white += !differ;
        }
    }
}

static int check_map_cells(const jt_plot_vr_map *m, const jt_plot_image *im, const row *rows,
                           int *verdicts, int *gaps)
{
    jt_plot_frame f = jt_plot_vr_frame(m, im->w, im->h);
    for (int k = 0; k < m->n; k++) {
        const row *r = &rows[m->cells[k].state];
        jt_verdict v = verdict_of(r->result);
        assert_int_equal(m->cells[k].verdict, v);
        verdicts[v]++;
        jt_plot_frame c = jt_plot_vr_cell(m, &f, k);
        int ring = jt_plot_vr_ring(&c);
        assert_true(c.x0 >= f.x0 && c.y0 >= f.y0 && c.x0 + c.w <= f.x0 + f.w &&
                    c.y0 + c.h <= f.y0 + f.h);
        jt_plot_rgb got = jt_plot_image_at(im, c.x0 + ring / 2, c.y0 + c.h / 2);
        if (colour_diff(got, jt_plot_verdict_colour(v)) > 0.01) {
            fail_msg("%s %s state %d: ring (%.3f %.3f %.3f), expected the colour of %s",
                     m->series, m->tag, m->cells[k].state, got.r, got.g, got.b, r->result);
        }
        jt_plot_rgb want = isfinite(r->d_pass)
                               ? jt_plot_distance_colour(jt_plot_range_t(m->dist, r->d_pass))
                               : jt_plot_no_distance_colour();
        /* inside the ring, left of the centred text, off a failed cell's cross */
        got = jt_plot_image_at(im, c.x0 + ring + 2, c.y0 + c.h / 2);
        if (colour_diff(got, want) > 0.01) {
            fail_msg("%s %s state %d: fill (%.3f %.3f %.3f), expected (%.3f %.3f %.3f) for %g m",
                     m->series, m->tag, m->cells[k].state, got.r, got.g, got.b, want.r, want.g,
                     want.b, r->d_pass);
        }
    }
    check_boundaries(m, im, rows, &f, &gaps[0], &gaps[1]);
    return m->n;
}

static void test_envelope_maps(void **state)
{
    (void)state;
    char dir[1024], path[1200];
    jt_test_tmpdir_path(dir, sizeof dir, "maps");
    assert_int_equal(mkdir(dir, 0777), 0);
    jt_run_data *d = jt_test_open_run(run_dir, false);
    written w = {0};
    jt_error err = {0};
    jt_plot_opts o = jt_plot_opts_default();
    assert_int_equal(jt_plot_envelope(d, -1, dir, &o, on_file, &w, &err), JT_OK);
    int verdicts[JT_VERDICT_UNDETERMINED + 1] = {0}, slices = 0, gaps[2] = {0, 0};
    for (int s = 0; s < N_SERIES; s++) {
        row rows[32];
        int n_rows = read_summary(SERIES[s], rows, 32);
        jt_plot_vr_maps maps;
        assert_int_equal(jt_plot_vr_maps_build(d, s, &maps, &err), JT_OK);
        int cells = 0;
        for (int i = 0; i < maps.n; i++) {
            snprintf(path, sizeof path, "%s/%s_vr_%s.svg", dir, SERIES[s], maps.maps[i].tag);
            assert_svg(path);
            snprintf(path, sizeof path, "%s/%s_vr_%s.png", dir, SERIES[s], maps.maps[i].tag);
            jt_plot_image im;
            read_png(path, &im, o.width, o.height);
            cells += check_map_cells(&maps.maps[i], &im, rows, verdicts, gaps);
            jt_plot_image_free(&im);
        }
        assert_int_equal(cells, n_rows); /* every state on exactly one map */
        slices += maps.n;
        jt_plot_vr_maps_free(&maps);
    }
    /* full: S 0 and 10; up: S 0 (three states, not a grid) and S 5; tight: one */
    assert_int_equal(slices, 5);
    assert_int_equal(w.n, 2 * slices);
    assert_int_equal(count_files(dir, NULL), 2 * slices);
    snprintf(path, sizeof path, "%s/full_vr_S10_T0_A0.png", dir);
    assert_true(jt_path_is_file(path));
    /* the design shows every verdict this run has */
    assert_int_equal(verdicts[JT_VERDICT_CLEAR], 12);
    assert_int_equal(verdicts[JT_VERDICT_COLLISION], 3);
    assert_int_equal(verdicts[JT_VERDICT_FAILED], 1);
    assert_int_equal(verdicts[JT_VERDICT_MARGIN], 2);
    jt_run_data_close(d);
}

/* A run simulated but not checked (`jettison simulate`): every flown state's cell is light
 * grey, ring and fill, and says `unchecked` as its summary does. */
static void test_unchecked_maps(void **state)
{
    (void)state;
    char sim[1024], dir[1024], path[1200];
    jt_test_tmpdir_path(sim, sizeof sim, "sim");
    jt_test_tmpdir_path(dir, sizeof dir, "sim-plots");
    jt_test_run_ok((const char *const[]){JT_CLI_PATH, "simulate", case_path, "-o", sim, "-q",
                                         NULL});
    jt_test_run_ok((const char *const[]){JT_CLI_PATH, "plot", sim, "--series", "up", "-o", dir,
                                         "--format", "png", NULL});
    jt_run_data_opts o = {0};
    jt_run_data *d = NULL;
    assert_int_equal(jt_run_data_open(sim, &o, &d, NULL), JT_OK);
    jt_plot_vr_maps maps;
    assert_int_equal(jt_plot_vr_maps_build(d, 1, &maps, NULL), JT_OK);
    int unchecked = 0;
    for (int i = 0; i < maps.n; i++) {
        snprintf(path, sizeof path, "%s/up_vr_%s.png", dir, maps.maps[i].tag);
        jt_plot_image im;
        read_png(path, &im, 960, 540);
        jt_plot_frame f = jt_plot_vr_frame(&maps.maps[i], im.w, im.h);
        for (int k = 0; k < maps.maps[i].n; k++) {
            const jt_plot_cell *c = &maps.maps[i].cells[k];
            jt_plot_frame r = jt_plot_vr_cell(&maps.maps[i], &f, k);
            int ring = jt_plot_vr_ring(&r);
            jt_plot_rgb want = jt_plot_verdict_colour(c->verdict);
            assert_true(colour_diff(jt_plot_image_at(&im, r.x0 + ring / 2, r.y0 + r.h / 2),
                                    want) < 0.01);
            assert_true(colour_diff(jt_plot_image_at(&im, r.x0 + ring + 2, r.y0 + r.h / 2),
                                    jt_plot_no_distance_colour()) < 0.01);
            unchecked += c->verdict == JT_VERDICT_UNCHECKED;
        }
        jt_plot_image_free(&im);
    }
    assert_int_equal(unchecked, 3); /* 300 kt failed */
    assert_true(colour_diff(jt_plot_verdict_colour(JT_VERDICT_UNCHECKED),
                            jt_plot_verdict_colour(JT_VERDICT_PENDING)) == 0.0);
    jt_plot_vr_maps_free(&maps);
    jt_run_data_close(d);
}

/* A state outside a model's range (cell 0) has a black corner inside its verdict ring; the
 * others keep their fill there. */
static void check_validity_mark(const jt_plot_vr_map *m, const jt_plot_frame *f)
{
    char path[1024];
    jt_test_tmpdir_path(path, sizeof path, "marks.png");
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 960, 540);
    cairo_t *cr = cairo_create(s);
    jt_plot_vr_draw(cr, m, 960, 540);
    cairo_destroy(cr);
    assert_int_equal(cairo_surface_write_to_png(s, path), CAIRO_STATUS_SUCCESS);
    cairo_surface_destroy(s);
    jt_plot_image im;
    read_png(path, &im, 960, 540);
    for (int k = 0; k < 4; k++) {
        jt_plot_frame r = jt_plot_vr_cell(m, f, k);
        int ring = jt_plot_vr_ring(&r);
        jt_plot_rgb corner = jt_plot_image_at(&im, r.x0 + r.w - ring - 2, r.y0 + ring + 1);
        jt_plot_rgb fill = jt_plot_image_at(&im, r.x0 + ring + 2, r.y0 + r.h / 2);
        if (m->cells[k].outside_model) {
            assert_true(colour_diff(corner, (jt_plot_rgb){0, 0, 0}) < 0.01);
            assert_true(colour_diff(fill, (jt_plot_rgb){0, 0, 0}) > 0.5);
        } else if (m->cells[k].verdict != JT_VERDICT_FAILED) { /* a cross runs through those */
            assert_true(colour_diff(corner, fill) < 0.01);
        }
    }
    jt_plot_image_free(&im);
}

/* An explicit list's cells sit on its distinct values, never on top of each other. */
/* A 3 x 2 grid drawn and read back: a black bar exactly between the neighbours whose
 * verdicts differ (4 of the 7 pairs), white between the others. */
static void test_verdict_boundary(void **state)
{
    (void)state;
    const jt_verdict v[6] = {JT_VERDICT_CLEAR, JT_VERDICT_CLEAR,  JT_VERDICT_COLLISION,
                             JT_VERDICT_CLEAR, JT_VERDICT_MARGIN, JT_VERDICT_COLLISION};
    jt_plot_cell cells[6];
    row rows[6];
    for (int k = 0; k < 6; k++) {
        cells[k] = (jt_plot_cell){k, 30.0 * (k % 3), k < 3 ? 0.0 : 500.0, v[k], 0.3, false, NAN};
        snprintf(rows[k].result, sizeof rows[k].result, "%s", jt_verdict_name(v[k]));
        rows[k].d_pass = 0.3;
    }
    jt_plot_vr_map m = {0};
    assert_int_equal(jt_plot_vr_map_init(&m, cells, 6, NULL), JT_OK);
    m.dist = jt_plot_distance_range(cells, 6, 0.15);
    char path[1024];
    jt_test_tmpdir_path(path, sizeof path, "boundary.png");
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 960, 540);
    cairo_t *cr = cairo_create(s);
    jt_plot_vr_draw(cr, &m, 960, 540);
    cairo_destroy(cr);
    assert_int_equal(cairo_surface_write_to_png(s, path), CAIRO_STATUS_SUCCESS);
    cairo_surface_destroy(s);
    jt_plot_image im;
    read_png(path, &im, 960, 540);
    jt_plot_frame f = jt_plot_vr_frame(&m, 960, 540);
    int black = 0, white = 0;
    check_boundaries(&m, &im, rows, &f, &black, &white);
    assert_int_equal(black, 4);
    assert_int_equal(white, 3);
    jt_plot_image_free(&im);
    jt_plot_vr_map_free(&m);
}

static void test_cells_of_a_list(void **state)
{
    (void)state;
    const jt_plot_cell cells[] = {{0, 0.0, 0.0, JT_VERDICT_CLEAR, 0.5, true, NAN},
                                  {1, 80.0, 500.0, JT_VERDICT_MARGIN, 0.1, false, NAN},
                                  {2, 300.0, 0.0, JT_VERDICT_FAILED, NAN, false, NAN},
                                  {3, 35.0, -200.0, JT_VERDICT_COLLISION, 0.0, false, NAN}};
    jt_plot_vr_map m = {0};
    assert_int_equal(jt_plot_vr_map_init(&m, cells, 4, NULL), JT_OK);
    assert_int_equal(m.nv, 4);
    assert_int_equal(m.nr, 3);
    assert_close(m.vs[1], 35.0, 0.0);
    assert_close(m.rs[2], 500.0, 0.0);
    jt_plot_frame f = jt_plot_vr_frame(&m, 960, 540);
    for (int i = 0; i < 4; i++) {
        jt_plot_frame a = jt_plot_vr_cell(&m, &f, i);
        assert_true(a.w > 10 && a.h > 10 && jt_plot_vr_ring(&a) >= 2);
        for (int j = 0; j < i; j++) {
            jt_plot_frame b = jt_plot_vr_cell(&m, &f, j);
            assert_true(a.x0 >= b.x0 + b.w || b.x0 >= a.x0 + a.w || a.y0 >= b.y0 + b.h ||
                        b.y0 >= a.y0 + a.h);
        }
    }
    /* higher R is higher on the page, higher V further right */
    assert_true(jt_plot_vr_cell(&m, &f, 1).y0 < jt_plot_vr_cell(&m, &f, 0).y0);
    assert_true(jt_plot_vr_cell(&m, &f, 2).x0 > jt_plot_vr_cell(&m, &f, 1).x0);
    jt_plot_range r = jt_plot_distance_range(cells, 4, 0.15);
    assert_close(r.lo, 0.0, 0.0);
    assert_close(r.hi, 0.5, 1e-12);
    /* the scales: dark when near, and no verdict colour among the distance colours */
    jt_plot_rgb near = jt_plot_distance_colour(0.0), far = jt_plot_distance_colour(1.0);
    assert_true(near.r + near.g + near.b < 1.0 && far.r + far.g + far.b > 2.7);
    for (double t = 0.0; t <= 1.0; t += 0.05) {
        for (int v = JT_VERDICT_FAILED; v <= JT_VERDICT_COLLISION; v++) {
            assert_true(colour_diff(jt_plot_distance_colour(t),
                                    jt_plot_verdict_colour((jt_verdict)v)) > 0.2);
        }
    }
    check_validity_mark(&m, &f);
    jt_plot_vr_map_free(&m);
}

/* ---- one state ---------------------------------------------------------------------------- */

static void check_distance_plot(const jt_plot_state_data *s, const char *path)
{
    jt_plot_image im;
    read_png(path, &im, 960, 540);
    assert_true(s->n_hist > 10);
    int k = 0;
    for (int i = 1; i < s->n_hist; i++) {
        k = s->hist_d[i] < s->hist_d[k] ? i : k;
    }
    jt_plot_axes a = jt_plot_distance_axes(s, im.w, im.h);
    double x, y;
    jt_plot_axes_xy(&a, s->hist_t[k], s->hist_d[k], &x, &y);
    assert_true(nearest_colour(&im, x, y, 1, jt_plot_path_colour()) < 0.08);
    /* and the curve is not everywhere: the pixel 40 below it (a smaller distance, which the
       curve never reaches) is background or a grid line */
    assert_true(nearest_colour(&im, x, y + 40.0, 0, jt_plot_path_colour()) > 0.3);
    jt_plot_image_free(&im);
}

/* A vertex of the helicopter's fuselage near the middle of the fuselage in the side view, far
 * from the store's path: its pixel is the helicopter's grey (fill or edge). */
static void check_side_view(const jt_plot_state_data *s, const char *path)
{
    jt_plot_image im;
    read_png(path, &im, 960, 540);
    jt_plot_axes a = jt_plot_view_axes(s, JT_PLOT_SIDE, im.w, im.h);
    const jt_mesh_part *fus = jt_mesh_get_part(s->heli, 0);
    assert_string_equal(fus->name, "fuselage");
    jt_vec3 mid = jt_vec3_scale(jt_vec3_add(fus->bbox_min, fus->bbox_max), 0.5);
    int best = -1;
    double best_d = INFINITY;
    for (int v = 0; v < jt_mesh_vertex_count(s->heli); v++) {
        jt_vec3 p = jt_mesh_vertex(s->heli, v);
        double d = hypot(p.x - mid.x, p.z - mid.z), near_path = INFINITY;
        for (int i = 0; i < s->tr->rel.n; i++) {
            jt_vec3 q = s->tr->rel.samples[i].pos_heli;
            near_path = fmin(near_path, hypot(p.x - q.x, p.z - q.z));
        }
        if (near_path > 1.5 && d < best_d) {
            best = v;
            best_d = d;
        }
    }
    assert_true(best >= 0);
    double u, v, x, y;
    jt_plot_view_uv(JT_PLOT_SIDE, jt_mesh_vertex(s->heli, best), &u, &v);
    jt_plot_axes_xy(&a, u, v, &x, &y);
    double grey = fmin(nearest_colour(&im, x, y, 0, jt_plot_heli_colour()),
                       nearest_colour(&im, x, y, 0, jt_plot_heli_edge_colour()));
    assert_true(grey < 0.05);
    /* the store's path at a sample between the second and third outline */
    double t = 0.5 * (s->outline_t[1] + s->outline_t[2]);
    int k = 0;
    while (k + 1 < s->tr->rel.n && s->tr->rel.samples[k].t < t) {
        k++;
    }
    jt_plot_view_uv(JT_PLOT_SIDE, s->tr->rel.samples[k].pos_heli, &u, &v);
    jt_plot_axes_xy(&a, u, v, &x, &y);
    assert_true(x > a.f.x0 && x < a.f.x0 + a.f.w && y > a.f.y0 && y < a.f.y0 + a.f.h);
    assert_true(nearest_colour(&im, x, y, 1, jt_plot_path_colour()) < 0.08);
    /* equal scales: a metre is as long across as down */
    assert_close((a.u_hi - a.u_lo) / a.f.w, (a.v_hi - a.v_lo) / a.f.h, 1e-12);
    jt_plot_image_free(&im);
}

static void test_state_plots(void **state)
{
    (void)state;
    char dir[1024], path[1200];
    jt_test_tmpdir_path(dir, sizeof dir, "state");
    assert_int_equal(mkdir(dir, 0777), 0);
    jt_run_data *d = jt_test_open_run(run_dir, true);
    written w = {0};
    jt_error err = {0};
    assert_int_equal(jt_plot_state(d, 0, 6, dir, NULL, on_file, &w, &err), JT_OK);
    assert_int_equal(w.n, 6);
    assert_int_equal(count_files(dir, NULL), 6);
    static const char *const what[] = {"distance", "side", "top"};
    for (int k = 0; k < 3; k++) {
        snprintf(path, sizeof path, "%s/full_state6_%s.svg", dir, what[k]);
        assert_svg(path);
    }
    jt_plot_state_data s;
    assert_int_equal(jt_plot_state_load(d, 0, 6, &s, &err), JT_OK);
    assert_non_null(strstr(s.title, "V 60 kt, R 1000 ft/min, S 0 deg, T ISA, A 0 ft"));
    assert_true(s.n_outlines >= 5);
    /* the stored history is drawn as it is; the closest points at the closest pass (else the
     * minimum; placed by jt_run_data_store_pose) are the summary's distance apart, to its
     * tolerance */
    assert_false(s.hist_computed);
    assert_true(s.hist_d == s.tr->history_d && s.n_hist == s.tr->n_history);
    assert_true(s.has_closest);
    double marked = isfinite(s.rec.d_pass) ? s.rec.d_pass : s.rec.min_distance;
    assert_close(jt_vec3_dist(s.closest_heli, s.closest_store), marked, 1.5e-3);
    snprintf(path, sizeof path, "%s/full_state6_distance.png", dir);
    check_distance_plot(&s, path);
    snprintf(path, sizeof path, "%s/full_state6_side.png", dir);
    check_side_view(&s, path);
    snprintf(path, sizeof path, "%s/full_state6_top.png", dir);
    jt_plot_image im;
    read_png(path, &im, 960, 540);
    jt_plot_image_free(&im);
    jt_plot_state_free(&s);
    /* a series without a history: computed at the samples with the check's mount exemption,
     * never below the check's minimum (the check's walk is exact between samples) */
    assert_int_equal(jt_plot_state_load(d, 2, 1, &s, &err), JT_OK);
    if (!s.hist_computed || s.n_hist <= 20) {
        fail_msg("computed %d, %d points, stored %d", s.hist_computed, s.n_hist, s.tr->n_history);
    }
    double low = INFINITY;
    for (int i = 0; i < s.n_hist; i++) {
        low = fmin(low, s.hist_d[i]);
    }
    assert_true(low >= s.rec.min_distance - 1.5e-3 && low < s.rec.min_distance + 0.05);
    jt_plot_state_free(&s);
    /* a collision: the first contact is among the outline times' range and drawn */
    w.n = 0;
    assert_int_equal(jt_plot_state(d, 1, 1, dir, NULL, on_file, &w, &err), JT_OK);
    assert_int_equal(w.n, 6);
    /* a failed state has no trajectory: nothing written */
    assert_int_equal(jt_plot_state(d, 1, 2, dir, NULL, on_file, &w, &err), JT_ERR_INPUT);
    assert_int_equal(count_files(dir, "up_state2"), 0);
    jt_run_data_close(d);
    /* without the meshes the views cannot be drawn: refused before writing */
    d = jt_test_open_run(run_dir, false);
    assert_int_equal(jt_plot_state(d, 0, 0, dir, NULL, NULL, NULL, &err), JT_ERR_USAGE);
    assert_string_equal(err.field, "load_meshes");
    assert_int_equal(count_files(dir, "full_state0"), 0);
    jt_run_data_close(d);
}

/* ---- the command line --------------------------------------------------------------------- */

static void test_cli(void **state)
{
    (void)state;
    char dir[1024], path[1200];
    jt_test_output r = jt_test_cli("plot", run_dir, NULL);
    assert_int_equal(r.code, 0);
    snprintf(dir, sizeof dir, "%s/plots", run_dir); /* the default folder, made */
    int lines = 0;
    for (const char *p = strstr(r.out, "wrote "); p != NULL; p = strstr(p + 1, "wrote ")) {
        lines++;
    }
    assert_int_equal(lines, 10);
    assert_int_equal(count_files(dir, NULL), 10);
    jt_test_output_free(&r);
    jt_test_tmpdir_path(dir, sizeof dir, "cli");
    r = jt_test_cli("plot", run_dir, "--series", "up", "--state", "1", "-o", dir, "--format", "png",
                    "--size", "640x400", NULL);
    assert_int_equal(r.code, 0);
    snprintf(path, sizeof path, "%s/up_state1_side.png", dir);
    assert_non_null(strstr(r.out, path));
    jt_plot_image im;
    read_png(path, &im, 640, 400);
    jt_plot_image_free(&im);
    assert_int_equal(count_files(dir, NULL), 3);
    jt_test_output_free(&r);
}

/* code and a message naming needle; nothing written into dir */
static void expect_failure(const char *const *argv, int code, const char *needle,
                           const char *dir)
{
    jt_test_output r = jt_test_run_output(argv);
    if (r.code != code || strstr(r.err, needle) == NULL) {
        fail_msg("exit %d (expected %d), stderr '%s' (expected to name '%s')", r.code, code,
                 r.err, needle);
    }
    if (dir != NULL && jt_path_is_dir(dir)) {
        assert_int_equal(count_files(dir, NULL), 0);
    }
    jt_test_output_free(&r);
}

static void test_cli_errors(void **state)
{
    (void)state;
    char dir[1024], missing[1024], file[1024], under[1100];
    jt_test_tmpdir_path(dir, sizeof dir, "errors");
    jt_test_tmpdir_path(missing, sizeof missing, "no-such-run");
    jt_test_tmpdir_path(file, sizeof file, "a-file");
    jt_test_write_file(file, "not a folder\n");
    snprintf(under, sizeof under, "%s/plots", file);
    expect_failure((const char *const[]){JT_CLI_PATH, "plot", missing, NULL}, 3, missing, NULL);
    expect_failure((const char *const[]){JT_CLI_PATH, "plot", run_dir, "--series", "full",
                                         "--state", "99", "-o", dir, NULL},
                   2, "state 99", dir);
    expect_failure((const char *const[]){JT_CLI_PATH, "plot", run_dir, "--series", "nope", "-o",
                                         dir, NULL},
                   2, "nope", dir);
    /* several series: --state needs --series */
    expect_failure((const char *const[]){JT_CLI_PATH, "plot", run_dir, "--state", "0", "-o",
                                         dir, NULL},
                   2, "series", dir);
    expect_failure((const char *const[]){JT_CLI_PATH, "plot", run_dir, "--series", "up",
                                         "--state", "2", "-o", dir, NULL},
                   4, "failed", dir);
    expect_failure((const char *const[]){JT_CLI_PATH, "plot", run_dir, "-o", file, NULL}, 3,
                   file, NULL);
    expect_failure((const char *const[]){JT_CLI_PATH, "plot", run_dir, "-o", under, NULL}, 3,
                   under, NULL);
    expect_failure((const char *const[]){JT_CLI_PATH, "plot", run_dir, "--format", "gif", "-o",
                                         dir, NULL},
                   2, "gif", dir);
    expect_failure((const char *const[]){JT_CLI_PATH, "plot", run_dir, "--size", "10x10", "-o",
                                         dir, NULL},
                   2, "10x10", dir);
    char *text = jt_test_read_file(file);
    assert_string_equal(text, "not a folder\n");
    free(text);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cells_of_a_list),
        cmocka_unit_test(test_verdict_boundary),
        cmocka_unit_test(test_envelope_maps),
        cmocka_unit_test(test_unchecked_maps),
        cmocka_unit_test(test_state_plots),
        cmocka_unit_test(test_cli),
        cmocka_unit_test(test_cli_errors),
    };
    return cmocka_run_group_tests_name("output.env_plot", tests, group_setup,
                                       jt_test_tmpdir_teardown);
}
