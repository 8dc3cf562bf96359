/* Envelope and state plots of a run folder (`jettison plot`): what is read from the run, the
 * slices of a series, the file names, and the files written.
 *
 * Everything a figure shows is gathered first into plain data (jt_plot_vr_map, jt_plot_state_data:
 * plot_impl.h) from the run's summary rows and stored trajectories, then drawn; the tests build
 * the same data to find a state's cell or a point's pixel. Every check that can fail (the folder,
 * the options, the state, its trajectory, the meshes) runs before the first file is written,
 * and each file is written to a temporary name and renamed, so a failed call leaves no partial
 * file. */
#include "output/env_plot.h"

#include "jettison/uncertainty.h"

#include "core/util.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- names -------------------------------------------------------------------------------- */

static double clean(double v) { return fabs(v) < 1e-9 ? 0.0 : v; }

/* "ISA+15", "ISA", "288.15 K", "15 degC": the temperature as the summary's unit says it. */
static void fmt_temperature(char *buf, size_t size, double v, const char *unit)
{
    if (strcmp(unit, "ISA") == 0) {
        v = clean(v);
        snprintf(buf, size, v == 0.0 ? "ISA" : "ISA%+.4g", v);
    } else {
        snprintf(buf, size, "%.5g %s", clean(v), unit);
    }
}

/* "V 80 kt, R 500 ft/min, S 0 deg, T ISA+15, A 1000 ft" from axis `from` on. */
static void fmt_state(const jt_envelope *e, const jt_env_state *s, int from, char *buf,
                      size_t size)
{
    static const char axis[] = "VRSTA";
    size_t len = 0;
    buf[0] = '\0';
    for (int k = from; k < 5 && len < size; k++) {
        const char *unit = "";
        double v = jt_envelope_display_value(e, s, k, &unit);
        char val[64];
        if (k == 3) {
            fmt_temperature(val, sizeof val, v, unit);
        } else {
            snprintf(val, sizeof val, "%.5g %s", clean(v), unit);
        }
        int w = snprintf(buf + len, size - len, "%s%c %s", k > from ? ", " : "", axis[k], val);
        len += w > 0 ? (size_t)w : 0;
    }
}

/* "S0_T15_A1000": the slice's values in the summary's units. */
static void slice_tag(const jt_envelope *e, const jt_env_state *s, char *buf, size_t size)
{
    const char *u;
    double sv = clean(jt_envelope_display_value(e, s, 2, &u));
    double tv = clean(jt_envelope_display_value(e, s, 3, &u));
    double av = clean(jt_envelope_display_value(e, s, 4, &u));
    char raw[128];
    snprintf(raw, sizeof raw, "S%.6g_T%.6g_A%.6g", sv, tv, av);
    jt_plot_safe_name(raw, "series", buf, size);
}

/* ---- the slices of a series --------------------------------------------------------------- */

static bool same_slice(const jt_env_state *a, const jt_env_state *b)
{
    return a->q.S == b->q.S && a->q.dt == b->q.dt && a->q.altitude == b->q.altitude;
}

static double series_margin(const jt_run_data *d, int series)
{
    const jt_clear_case *c = jt_envelope_clear_case(jt_run_data_envelope(d), series);
    if (c == NULL) {
        return NAN; /* opened without the meshes: the margin is not known */
    }
    jt_mass_props none = {0};
    return jt_clear_case_opts(c, &none, 0.0, INFINITY).margin;
}

static jt_status read_cells(const jt_run_data *d, int series, jt_plot_cell *cells,
                            jt_env_state *states, int n, jt_error *err)
{
    const jt_envelope *e = jt_run_data_envelope(d);
    jt_state_record *rec = malloc(sizeof *rec);
    if (rec == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for a state record");
    }
    jt_status st = JT_OK;
    bool uq = jt_envelope_uncertainty(e, series) != NULL;
    for (int i = 0; i < n && st == JT_OK; i++) {
        jt_state_uq q = {.p_collision = {NAN, NAN, NAN}};
        st = jt_run_data_state(d, series, i, rec, err);
        st = st == JT_OK && uq ? jt_run_data_state_uq(d, series, i, &q, err) : st;
        if (st == JT_OK) {
            const char *u;
            states[i] = rec->state;
            cells[i] = (jt_plot_cell){i, jt_envelope_display_value(e, &rec->state, 0, &u),
                                      jt_envelope_display_value(e, &rec->state, 1, &u),
                                      rec->verdict, rec->d_pass,
                                      rec->extrapolated || rec->validity[0] != '\0',
                                      q.samples > 0 ? q.p_collision[2] : NAN};
        }
    }
    free(rec);
    return st;
}

/* The map of the slice of state `first`: every state of the series in that slice. */
static jt_status make_slice(const jt_run_data *d, int series, const jt_plot_cell *cells,
                            const jt_env_state *states, int n, int first, jt_plot_cell *scratch,
                            jt_plot_vr_map *m, jt_error *err)
{
    const jt_envelope *e = jt_run_data_envelope(d);
    int k = 0;
    for (int i = first; i < n; i++) {
        if (same_slice(&states[i], &states[first])) {
            scratch[k++] = cells[i];
        }
    }
    memset(m, 0, sizeof *m);
    snprintf(m->series, sizeof m->series, "%s", jt_envelope_series_name(e, series));
    slice_tag(e, &states[first], m->tag, sizeof m->tag);
    fmt_state(e, &states[first], 2, m->slice, sizeof m->slice);
    const char *u = "";
    jt_envelope_display_value(e, &states[first], 0, &u);
    snprintf(m->v_unit, sizeof m->v_unit, "%s", u);
    jt_envelope_display_value(e, &states[first], 1, &u);
    snprintf(m->r_unit, sizeof m->r_unit, "%s", u);
    m->margin = series_margin(d, series);
    m->dist = jt_plot_distance_range(cells, n, m->margin); /* the series': slices compare */
    return jt_plot_vr_map_init(m, scratch, k, err);
}

static jt_status build_slices(const jt_run_data *d, int series, const jt_plot_cell *cells,
                              const jt_env_state *states, int n, jt_plot_vr_maps *out,
                              jt_error *err)
{
    size_t count = (size_t)(n > 0 ? n : 1);
    jt_plot_cell *scratch = malloc(count * sizeof *scratch);
    out->maps = calloc(count, sizeof *out->maps);
    if (scratch == NULL || out->maps == NULL) {
        free(scratch);
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %d states", n);
    }
    jt_status st = JT_OK;
    for (int i = 0; i < n && st == JT_OK; i++) {
        bool seen = false;
        for (int j = 0; j < i && !seen; j++) {
            seen = same_slice(&states[j], &states[i]);
        }
        if (!seen) {
            st = make_slice(d, series, cells, states, n, i, scratch, &out->maps[out->n], err);
            out->n += st == JT_OK;
        }
    }
    free(scratch);
    return st;
}

jt_status jt_plot_vr_maps_build(const jt_run_data *d, int series, jt_plot_vr_maps *out,
                                jt_error *err)
{
    memset(out, 0, sizeof *out);
    int n = jt_envelope_state_count(jt_run_data_envelope(d), series);
    size_t count = (size_t)(n > 0 ? n : 1);
    jt_plot_cell *cells = malloc(count * sizeof *cells);
    jt_env_state *states = malloc(count * sizeof *states);
    if (cells == NULL || states == NULL) {
        free(cells);
        free(states);
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %d states", n);
    }
    jt_status st = read_cells(d, series, cells, states, n, err);
    st = st == JT_OK ? build_slices(d, series, cells, states, n, out, err) : st;
    free(cells);
    free(states);
    if (st != JT_OK) {
        jt_plot_vr_maps_free(out);
    }
    return st;
}

void jt_plot_vr_maps_free(jt_plot_vr_maps *m)
{
    for (int i = 0; i < m->n; i++) {
        jt_plot_vr_map_free(&m->maps[i]);
    }
    free(m->maps);
    m->maps = NULL;
    m->n = 0;
}

/* ---- one state ---------------------------------------------------------------------------- */

static jt_status check_state(const jt_run_data *d, int series, int state, jt_error *err)
{
    const jt_envelope *e = jt_run_data_envelope(d);
    if (series < 0 || series >= jt_envelope_series_count(e)) {
        return jt_fail(err, JT_ERR_USAGE, jt_run_data_dir(d), 0, "series",
                       "series %d out of range: the run has %d", series,
                       jt_envelope_series_count(e));
    }
    int n = jt_envelope_state_count(e, series);
    if (state < 0 || state >= n) {
        return jt_fail(err, JT_ERR_USAGE, jt_run_data_dir(d), 0, "state",
                       "state %d out of range: series '%s' has states 0 to %d", state,
                       jt_envelope_series_name(e, series), n - 1);
    }
    return JT_OK;
}

static void state_title(const jt_run_data *d, jt_plot_state_data *s)
{
    const jt_envelope *e = jt_run_data_envelope(d);
    char values[200], verdict[96];
    fmt_state(e, &s->rec.state, 0, values, sizeof values);
    if (isfinite(s->rec.t_contact)) {
        snprintf(verdict, sizeof verdict, "%s at %.4f s", jt_verdict_name(s->rec.verdict),
                 s->rec.t_contact);
    } else if (isfinite(s->rec.d_pass)) {
        snprintf(verdict, sizeof verdict, "%s, closest pass %.3f m",
                 jt_verdict_name(s->rec.verdict), s->rec.d_pass);
    } else if (isfinite(s->rec.min_distance)) {
        snprintf(verdict, sizeof verdict, "%s, min %.3f m", jt_verdict_name(s->rec.verdict),
                 s->rec.min_distance);
    } else {
        snprintf(verdict, sizeof verdict, "%s", jt_verdict_name(s->rec.verdict));
    }
    snprintf(s->title, sizeof s->title, "%s state %d: %s: %s", s->series, s->state, values,
             verdict);
}

/* Part `name` of the helicopter, -1 when none. */
static int part_named(const jt_mesh *m, const char *name)
{
    for (int i = 0; i < jt_mesh_part_count(m); i++) {
        if (strcmp(jt_mesh_get_part(m, i)->name, name) == 0) {
            return i;
        }
    }
    return -1;
}

typedef struct walk { /* the distance at the trajectory's samples, as the check sees it */
    const jt_run_data *d;
    int series;
    const jt_plot_state_data *s;
    jt_clear_traj_opts o;
    bool *skip;         /* per helicopter part: not checked (now) */
    int seed_a, seed_b; /* the previous closest pair: the next query starts from it */
} walk;

static jt_status walk_query(walk *w, const jt_pose *pose, double *dist, jt_error *err)
{
    jt_clear_opts q = jt_clear_opts_default();
    q.skip_a = w->skip;
    q.tolerance = w->o.distance_tol;
    q.seed_tri_a = w->seed_a;
    q.seed_tri_b = w->seed_b;
    jt_clear_result r;
    jt_status st = jt_clear_query(w->s->heli, w->s->store, pose, &q, &r, err);
    if (st == JT_OK) {
        w->seed_a = r.tri_a;
        w->seed_b = r.tri_b;
        if (w->seed_a < 0 || w->seed_b < 0) {
            w->seed_a = w->seed_b = -1;
        }
    }
    *dist = st == JT_OK ? r.distance : NAN;
    return st;
}

/* The walk over the samples until the contact: the mount is exempt until the end of the
 * constrained phase, t_s (docs/clearance.md), as in phase B. */
static jt_status walk_samples(walk *w, double *t, double *dist, int *n, jt_error *err)
{
    const jt_rel_motion *rel = &w->s->tr->rel;
    int mount = w->o.mount_part, stride = rel->n / 300 + 1;
    double t_end = isfinite(w->s->rec.t_contact) ? w->s->rec.t_contact : INFINITY;
    double t_s = isfinite(w->s->rec.t_separation) ? w->s->rec.t_separation : INFINITY;
    jt_status st = JT_OK;
    *n = 0;
    for (int i = 0; i < rel->n && rel->samples[i].t <= t_end && st == JT_OK; i += stride) {
        double ti = rel->samples[i].t;
        jt_pose pose = jt_run_data_store_pose(w->d, w->series, w->s->tr, ti);
        if (mount >= 0) {
            w->skip[mount] = ti < t_s || (w->o.skip_a != NULL && w->o.skip_a[mount]);
        }
        /* NOLINTNEXTLINE(clang-analyzer-unix.Malloc): w->skip belongs to compute_history, which frees it; the analyser loses it in the struct */
        st = walk_query(w, &pose, &dist[*n], err);
        t[*n] = ti;
        *n += st == JT_OK;
    }
    return st;
}

/* Without a stored history (clearance.history false), the distance at the trajectory's samples
 * (at most about 300), computed here from the meshes so the plot still shows the approach. */
static jt_status compute_history(const jt_run_data *d, int series, jt_plot_state_data *s,
                                 jt_error *err)
{
    const jt_clear_case *c = jt_envelope_clear_case(jt_run_data_envelope(d), series);
    if (c == NULL) {
        return JT_OK; /* the meshes without their case: nothing to walk with */
    }
    int parts = jt_mesh_part_count(s->heli), rows = s->tr->rel.n > 0 ? s->tr->rel.n : 1;
    jt_mass_props none = {0};
    walk w = {d, series, s, jt_clear_case_opts(c, &none, 0.0, INFINITY),
              calloc((size_t)parts, 1), -1, -1};
    s->own_hist = malloc(2 * (size_t)rows * sizeof *s->own_hist);
    if (w.skip == NULL || s->own_hist == NULL) {
        free(w.skip);
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for a distance history");
    }
    for (int p = 0; p < parts; p++) {
        w.skip[p] = w.o.skip_a != NULL && w.o.skip_a[p];
    }
    int n = 0;
    jt_status st = walk_samples(&w, s->own_hist, s->own_hist + rows, &n, err);
    free(w.skip);
    s->n_hist = st == JT_OK ? n : 0;
    s->hist_t = s->own_hist;
    s->hist_d = s->own_hist + rows;
    s->hist_computed = st == JT_OK;
    return st;
}

/* The history to draw, and the closest points at the minimum (with the meshes). */
static jt_status state_distances(const jt_run_data *d, int series, jt_plot_state_data *s,
                                 jt_error *err)
{
    s->n_hist = s->tr->n_history;
    s->hist_t = s->tr->history_t;
    s->hist_d = s->tr->history_d;
    if (s->heli == NULL || s->store == NULL) {
        return JT_OK;
    }
    jt_status st = s->n_hist == 0 ? compute_history(d, series, s, err) : JT_OK;
    /* the closest points at the closest pass, else at the minimum after separation */
    bool pass = isfinite(s->rec.t_pass) && part_named(s->heli, s->rec.pass_part) >= 0;
    double t = pass ? s->rec.t_pass : s->rec.t_min;
    const char *part = pass ? s->rec.pass_part : s->rec.min_part_heli;
    if (st == JT_OK && isfinite(t) && part_named(s->heli, part) >= 0) {
        jt_clear_result r;
        st = jt_run_data_closest(d, series, s->tr, t, part, &r, err);
        s->has_closest = st == JT_OK && isfinite(r.point_a.x) && isfinite(r.point_b.x);
        s->closest_heli = r.point_a;
        s->closest_store = r.point_b;
    }
    return st;
}

jt_status jt_plot_state_load(const jt_run_data *d, int series, int state, jt_plot_state_data *s,
                             jt_error *err)
{
    memset(s, 0, sizeof *s);
    jt_status st = check_state(d, series, state, err);
    if (st != JT_OK) {
        return st;
    }
    jt_run_traj *tr = calloc(1, sizeof *tr);
    if (tr == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for a trajectory");
    }
    st = jt_run_data_state(d, series, state, &s->rec, err);
    st = st == JT_OK ? jt_run_data_trajectory(d, series, state, tr, err) : st;
    if (st != JT_OK) {
        free(tr);
        return st;
    }
    s->tr = tr;
    s->state = state;
    snprintf(s->series, sizeof s->series, "%s",
             jt_envelope_series_name(jt_run_data_envelope(d), series));
    s->margin = series_margin(d, series);
    s->heli = jt_run_data_helicopter(d, series);
    s->store = jt_run_data_store(d, series);
    if (s->heli != NULL) { /* as the check saw it: the rotor flapped */
        st = jt_run_data_state_mesh(d, series, tr, &s->heli, err);
    }
    if (st != JT_OK) {
        jt_plot_state_free(s);
        return st;
    }
    if (s->store != NULL) {
        s->n_outlines = jt_plot_outline_times(tr, &s->rec, s->heli, s->outline_t);
        for (int i = 0; i < s->n_outlines; i++) {
            s->outline_pose[i] = jt_run_data_store_pose(d, series, tr, s->outline_t[i]);
        }
    }
    state_title(d, s);
    st = state_distances(d, series, s, err);
    if (st != JT_OK) {
        jt_plot_state_free(s);
    }
    return st;
}

void jt_plot_state_free(jt_plot_state_data *s)
{
    if (s->tr != NULL) {
        jt_run_traj *tr = (jt_run_traj *)s->tr;
        jt_run_traj_free(tr);
        free(tr);
    }
    free(s->own_hist);
    jt_mesh_destroy(s->own_heli);
    memset(s, 0, sizeof *s);
}

/* ---- files -------------------------------------------------------------------------------- */

typedef struct figure {
    const jt_plot_vr_map *map;
    const jt_plot_state_data *state;
    const jt_plot_layers *layers; /* of a view */
    int kind; /* 0 map, 1 distance, 2 side, 3 top */
    int width, height;
} figure;

static void draw_figure(cairo_t *cr, const void *ctx)
{
    const figure *f = ctx;
    if (f->kind == 0) {
        jt_plot_vr_draw(cr, f->map, f->width, f->height);
    } else if (f->kind == 1) {
        jt_plot_distance_draw(cr, f->state, f->width, f->height);
    } else {
        jt_plot_view_draw(cr, f->state, f->kind == 2 ? JT_PLOT_SIDE : JT_PLOT_TOP, f->layers,
                          f->width, f->height);
    }
}

typedef struct sink_out {
    jt_plot_file_fn fn;
    void *ctx;
} sink_out;

/* <dir>/<stem>.png and/or .svg */
static jt_status write_formats(const jt_plot_opts *o, const char *dir, const char *stem,
                               const figure *fig, const sink_out *out, jt_error *err)
{
    jt_status st = JT_OK;
    for (int svg = 0; svg <= 1 && st == JT_OK; svg++) {
        if (!(svg ? o->svg : o->png)) {
            continue;
        }
        char path[1024];
        if (!jt_pathf(path, sizeof path, "%s/%s.%s", dir, stem, svg ? "svg" : "png")) {
            return jt_fail(err, JT_ERR_INPUT, dir, 0, "", "output path too long (expected at "
                           "most %zu characters)", sizeof path - 1);
        }
        st = jt_plot_write_figure(path, svg != 0, fig->width, fig->height, draw_figure, fig,
                                  err);
        if (st == JT_OK && out->fn != NULL) {
            out->fn(out->ctx, path);
        }
    }
    return st;
}

static jt_status check_opts(const jt_plot_opts *o, const char *dir, jt_error *err)
{
    jt_status st = jt_plot_check_opts(o, err);
    if (st != JT_OK) {
        return st;
    }
    if (dir == NULL || !jt_path_is_dir(dir)) {
        return jt_fail(err, JT_ERR_IO, dir != NULL ? dir : "", 0, "",
                       "the output folder does not exist; expected an existing folder");
    }
    return JT_OK;
}

/* The maps of a series: by the closest pass, and with an uncertainty also by the probability
 * of a collision (SERIES_vr_p_SLICE). */
static jt_status plot_series(const jt_run_data *d, int series, const char *dir,
                             const jt_plot_opts *o, const sink_out *out, jt_error *err)
{
    jt_plot_vr_maps maps;
    const jt_uq_spec *uq = jt_envelope_uncertainty(jt_run_data_envelope(d), series);
    jt_status st = jt_plot_vr_maps_build(d, series, &maps, err);
    int kinds = uq != NULL ? 2 : 1; /* by the closest pass; and by the probability */
    for (int p = 0; p < kinds; p++) {
        for (int i = 0; i < maps.n && st == JT_OK; i++) {
            char name[160], stem[400];
            jt_plot_safe_name(maps.maps[i].series, "series", name, sizeof name);
            snprintf(stem, sizeof stem, "%s_vr_%s%s", name, p ? "p_" : "", maps.maps[i].tag);
            maps.maps[i].probability = p == 1;
            maps.maps[i].samples = jt_uq_samples(uq);
            figure fig = {.map = &maps.maps[i], .kind = 0, .width = o->width,
                          .height = o->height};
            st = write_formats(o, dir, stem, &fig, out, err);
        }
    }
    jt_plot_vr_maps_free(&maps);
    return st;
}

jt_status jt_plot_envelope(const jt_run_data *d, int series, const char *dir,
                           const jt_plot_opts *opts, jt_plot_file_fn written, void *ctx,
                           jt_error *err)
{
    jt_plot_opts o = opts != NULL ? *opts : jt_plot_opts_default();
    jt_status st = check_opts(&o, dir, err);
    int n = jt_envelope_series_count(jt_run_data_envelope(d));
    if (st == JT_OK && series >= n) {
        st = jt_fail(err, JT_ERR_USAGE, jt_run_data_dir(d), 0, "series",
                     "series %d out of range: the run has %d", series, n);
    }
    sink_out out = {written, ctx};
    for (int s = series < 0 ? 0 : series; st == JT_OK && s < (series < 0 ? n : series + 1);
         s++) {
        st = plot_series(d, s, dir, &o, &out, err);
    }
    return st;
}

jt_status jt_plot_state(const jt_run_data *d, int series, int state, const char *dir,
                        const jt_plot_opts *opts, jt_plot_file_fn written, void *ctx,
                        jt_error *err)
{
    jt_plot_opts o = opts != NULL ? *opts : jt_plot_opts_default();
    jt_status st = check_opts(&o, dir, err);
    jt_plot_state_data s;
    st = st == JT_OK ? jt_plot_state_load(d, series, state, &s, err) : st;
    if (st != JT_OK) {
        return st;
    }
    if (s.heli == NULL || s.store == NULL) {
        jt_plot_state_free(&s);
        return jt_fail(err, JT_ERR_USAGE, jt_run_data_dir(d), 0, "load_meshes",
                       "the side and top views need the meshes: open the run with "
                       "load_meshes");
    }
    char name[160], stem[400];
    jt_plot_safe_name(s.series, "series", name, sizeof name);
    static const char *const what[] = {"distance", "side", "top"};
    sink_out out = {written, ctx};
    for (int k = 0; k < 3 && st == JT_OK; k++) {
        jt_plot_layers layers = {0};
        if (k > 0) {
            st = jt_plot_layers_make(&s, k == 1 ? JT_PLOT_SIDE : JT_PLOT_TOP, o.width, o.height,
                                     &layers, err);
        }
        snprintf(stem, sizeof stem, "%s_state%d_%s", name, state, what[k]);
        figure fig = {.state = &s, .layers = &layers, .kind = k + 1, .width = o.width,
                      .height = o.height};
        st = st == JT_OK ? write_formats(&o, dir, stem, &fig, &out, err) : st;
        jt_plot_layers_free(&layers);
    }
    jt_plot_state_free(&s);
    return st;
}
