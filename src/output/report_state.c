/* A state's page: its inputs and figures, the distance to each part over time (an inline SVG
 * drawn here from exact-mesh queries), the side and top views (plots.h), and the 3D view
 * (report_view.c). */
#define _POSIX_C_SOURCE 200809L /* open_memstream */
#include "output/report_impl.h"

#include "jettison/envelope.h"
#include "jettison/mesh.h"
#include "jettison/plots.h"

#include "core/util.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { N_TIMES = 121 };              /* the distance plot's times: smooth at a page's width */
static const double PLOT_TOL = 1e-3; /* m: the plot's distances, well under a pixel */

static const char *PART_COLOURS[] = {"#1f77b4", "#2ca02c", "#9467bd", "#8c564b", "#e377c2",
                                     "#7f7f7f", "#bcbd22", "#17becf", "#ff7f0e", "#393b79"};
enum { N_COLOURS = sizeof PART_COLOURS / sizeof PART_COLOURS[0] };

static void fact(FILE *fp, const char *name, double v, int decimals, const char *unit)
{
    char b[64];
    fputs("<tr><th>", fp);
    jt_put_markup_text(fp, name);
    fprintf(fp, "</th><td class=\"n\">%s</td><td>%s</td></tr>\n", rp_num(v, decimals, b, sizeof b),
            unit);
}

static void fact_text(FILE *fp, const char *name, const char *v)
{
    fputs("<tr><th>", fp);
    jt_put_markup_text(fp, name);
    fputs("</th><td colspan=\"2\">", fp);
    jt_put_markup_text(fp, v[0] != '\0' ? v : "\xe2\x80\x94");
    fputs("</td></tr>\n", fp);
}

static void write_inputs(FILE *fp, const rp_ctx *c, const rp_row *r)
{
    static const char *axes[5] = {"V", "R", "S", "T", "A"};
    fputs("<section><h2>Flight state</h2><table class=\"facts\">\n", fp);
    for (int k = 0; k < 5; k++) {
        const char *u;
        double v = jt_envelope_display_value(c->e, &r->rec.state, k, &u);
        fact(fp, axes[k], v, k == 3 ? 1 : 0, strcmp(u, "ISA") == 0 ? "K from ISA" : u);
    }
    static const char *trim[7] = {"pitch",          "roll",  "collective", "longitudinal cyclic",
                                  "lateral cyclic", "pedal", "heading"};
    for (int k = 0; k < 6; k++) {
        fact(fp, trim[k], r->rec.trim[k] * 180.0 / JT_PI, 2, "deg (trim)");
    }
    fputs("</table></section>\n", fp);
}

static void write_figures(FILE *fp, const rp_row *r)
{
    const jt_state_record *x = &r->rec;
    fputs("<section><h2>Figures</h2><table class=\"facts\">\n", fp);
    fact_text(fp, "verdict", jt_verdict_name(x->verdict));
    fact(fp, "separation t_s", x->t_separation, 4, "s");
    fact(fp, "u at t_s (forward)", x->sep_vel_heli[0], 3, "m/s, helicopter axes");
    fact(fp, "v at t_s (right)", x->sep_vel_heli[1], 3, "m/s");
    fact(fp, "w at t_s (down)", x->sep_vel_heli[2], 3, "m/s");
    fact(fp, "q at t_s (pitch rate)", x->sep_omega_store[1] * 180.0 / JT_PI, 2, "deg/s");
    fact(fp, "closest pass d_pass", x->d_pass, 4, "m");
    fact(fp, "its time t_pass", x->t_pass, 4, "s");
    fact_text(fp, "its part", x->pass_part);
    fact(fp, "minimum after t_s", x->min_distance, 4, "m");
    fact(fp, "its time", x->t_min, 4, "s");
    fact_text(fp, "its parts", x->min_part_heli);
    fact(fp, "on the carriage, to the nearest part", x->carriage_distance, 4, "m");
    fact(fp, "left the danger volume t_clear", x->t_clear, 3, "s");
    fact(fp, "first within a margin", x->t_margin, 4, "s");
    fact_text(fp, "that part", x->margin_part);
    fact(fp, "polar coverage gap", x->inflow_gap_deg, 1, "deg");
    fact_text(fp, "polar", x->extrapolated ? "extrapolated" : "covered");
    fact_text(fp, "model validity", x->validity);
    if (x->verdict == JT_VERDICT_FAILED) {
        fact_text(fp, "reason", x->reason);
    }
    fputs("</table></section>\n", fp);
}

static void write_contact(FILE *fp, const rp_row *r)
{
    const jt_state_record *x = &r->rec;
    if (!isfinite(x->t_contact)) {
        return;
    }
    fputs("<section id=\"contact\"><h2>Contact</h2><table class=\"facts\">\n", fp);
    fact(fp, "first contact", x->t_contact, 4, "s");
    fact_text(fp, "helicopter part", x->contact_part_heli);
    fact_text(fp, "store part", x->contact_part_store);
    fact_text(fp, "recontact with the interface", x->recontact ? "yes" : "no");
    fact(fp, "normal closing speed", x->normal_speed, 3, "m/s");
    fact(fp, "energy of the normal closing speed", x->energy_normal, 1, "J");
    fact(fp, "energy relative to the helicopter (seed)", x->energy_seed, 1, "J");
    fputs("</table></section>\n", fp);
}

/* ---- the distance plot ----------------------------------------------------------------------- */

typedef struct chart {
    double t0, t1, dmax;
    double x0, y0, w, h; /* px: the plot area */
} chart;

static double px(const chart *g, double t)
{
    return g->x0 + g->w * (t - g->t0) / (g->t1 - g->t0);
}

static double py(const chart *g, double d)
{
    return g->y0 + g->h * (1.0 - fmin(d, g->dmax) / g->dmax);
}

static double nice_ceiling(double v)
{
    double p = pow(10.0, floor(log10(v)));
    double m = v / p;
    return (m <= 1.0 ? 1.0 : m <= 2.0 ? 2.0 : m <= 5.0 ? 5.0 : 10.0) * p;
}

static void axes(FILE *fp, const chart *g)
{
    fprintf(fp, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" class=\"frame\"/>\n",
            g->x0, g->y0, g->w, g->h);
    for (int k = 0; k <= 5; k++) {
        double d = g->dmax * k / 5.0, t = g->t0 + (g->t1 - g->t0) * k / 5.0;
        fprintf(fp, "<text x=\"%.1f\" y=\"%.1f\" class=\"yl\">%.2f</text>", g->x0 - 6, py(g, d) + 4,
                d);
        fprintf(fp, "<text x=\"%.1f\" y=\"%.1f\" class=\"xl\">%.2f</text>\n", px(g, t),
                g->y0 + g->h + 16, t);
    }
    fprintf(fp, "<text x=\"%.1f\" y=\"%.1f\" class=\"xl\">time after release (s)</text>",
            g->x0 + g->w / 2, g->y0 + g->h + 34);
    fprintf(fp,
            "<text x=\"14\" y=\"%.1f\" class=\"yl\" transform=\"rotate(-90 14 %.1f)\">"
            "distance (m)</text>\n",
            g->y0 + g->h / 2, g->y0 + g->h / 2);
}

static void vline(FILE *fp, const chart *g, double t, const char *cls, const char *label)
{
    if (!(t >= g->t0 && t <= g->t1)) {
        return;
    }
    fprintf(fp, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" class=\"%s\"/>", px(g, t),
            g->y0, px(g, t), g->y0 + g->h, cls);
    fprintf(fp, "<text x=\"%.1f\" y=\"%.1f\" class=\"mark\">%s</text>\n", px(g, t) + 3, g->y0 + 12,
            label);
}

static void series_line(FILE *fp, const chart *g, const double *t, const double *d, int n,
                        const char *colour, const char *name)
{
    fprintf(fp, "<polyline class=\"part\" stroke=\"%s\" points=\"", colour);
    for (int k = 0; k < n; k++) {
        if (isfinite(d[k])) {
            fprintf(fp, "%.1f,%.1f ", px(g, t[k]), py(g, d[k]));
        }
    }
    fputs("\"><title>", fp);
    jt_put_markup_text(fp, name);
    fputs("</title></polyline>\n", fp);
}

static void legend(FILE *fp, const chart *g, const jt_mesh *heli)
{
    for (int p = 0; p < jt_mesh_part_count(heli); p++) {
        double y = g->y0 + 8 + 16 * p;
        fprintf(fp,
                "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" "
                "class=\"part\"/><text x=\"%.1f\" y=\"%.1f\" class=\"legend\">",
                g->x0 + g->w + 12, y, g->x0 + g->w + 36, y, PART_COLOURS[p % N_COLOURS],
                g->x0 + g->w + 42, y + 4);
        jt_put_markup_text(fp, jt_mesh_get_part(heli, p)->name);
        fputs("</text>\n", fp);
    }
}

static void draw_chart(FILE *fp, const rp_ctx *c, const rp_row *r, const double *t, const double *d,
                       const jt_mesh *heli, double margin)
{
    int np = jt_mesh_part_count(heli);
    double dmax = 0.0;
    for (int k = 0; k < np * N_TIMES; k++) {
        dmax = isfinite(d[k]) ? fmax(dmax, d[k]) : dmax;
    }
    /* the near field is what matters: far parts are cut at three times the margin or 2 m */
    dmax = nice_ceiling(fmax(1e-3, fmin(dmax, fmax(2.0, 3.0 * margin))));
    chart g = {t[0], t[N_TIMES - 1], dmax, 60, 10, 700, 300};
    fprintf(fp,
            "<svg class=\"distance\" viewBox=\"0 0 %d 360\" width=\"%d\" height=\"360\" "
            "role=\"img\" aria-label=\"distance to each part over time\">\n",
            960, 960);
    axes(fp, &g);
    if (margin > 0.0) {
        fprintf(fp,
                "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" class=\"margin\"/>"
                "<text x=\"%.1f\" y=\"%.1f\" class=\"mark\">margin</text>\n",
                g.x0, py(&g, margin), g.x0 + g.w, py(&g, margin), g.x0 + 4, py(&g, margin) - 4);
    }
    for (int p = 0; p < np; p++) {
        series_line(fp, &g, t, d + (size_t)p * N_TIMES, N_TIMES, PART_COLOURS[p % N_COLOURS],
                    jt_mesh_get_part(heli, p)->name);
    }
    vline(fp, &g, r->rec.t_separation, "sep", "t_s");
    vline(fp, &g, r->rec.t_pass, "pass", "pass");
    vline(fp, &g, r->rec.t_contact, "contact", "contact");
    legend(fp, &g, heli);
    (void)c;
    fputs("</svg>\n", fp);
}

static jt_status write_distance(FILE *fp, const rp_ctx *c, jt_run_data *d_run, const rp_row *r,
                                const jt_run_traj *tr, jt_error *err)
{
    const jt_mesh *heli = jt_run_data_helicopter(d_run, r->series);
    int np = jt_mesh_part_count(heli);
    double *t = malloc(N_TIMES * sizeof *t);
    double *d = malloc((size_t)np * N_TIMES * sizeof *d);
    jt_status st =
        t != NULL && d != NULL ? JT_OK : jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory");
    double t_end = tr->t[tr->n - 1];
    for (int k = 0; st == JT_OK && k < N_TIMES; k++) {
        t[k] = tr->t[0] + (t_end - tr->t[0]) * k / (N_TIMES - 1);
    }
    st = st == JT_OK
             ? jt_run_data_part_distances(d_run, r->series, tr, t, N_TIMES, PLOT_TOL, d, err)
             : st;
    if (st == JT_OK) {
        jt_mass_props none = {0};
        double margin =
            jt_clear_case_opts(jt_envelope_clear_case(c->e, r->series), &none, 0.0, INFINITY)
                .margin;
        fputs("<section><h2>Distance to each part</h2>\n<p>Between the exact meshes (to 1 mm), "
              "at 121 times over the stored flight; the margin, separation t_s, the closest "
              "pass and the first contact marked. The interface is held to its margin only "
              "from t_s on; an exempt part is never checked.</p>\n",
              fp);
        draw_chart(fp, c, r, t, d, heli, margin);
        fputs("</section>\n", fp);
    }
    free(t);
    free(d);
    return st;
}

/* ---- the page -------------------------------------------------------------------------------- */

static jt_status write_views(FILE *fp, const rp_ctx *c, jt_run_data *d_run, const rp_row *r,
                             jt_error *err)
{
    char rel[512], dir[4096];
    snprintf(rel, sizeof rel, "states/%s", r->name);
    jt_status st = rp_mkdir(c, rel, err);
    if (st == JT_OK && !jt_pathf(dir, sizeof dir, "%s/%s", c->tmp, rel)) {
        st = jt_fail(err, JT_ERR_USAGE, c->tmp, 0, "", "report path too long");
    }
    jt_plot_opts po = jt_plot_opts_default();
    po.svg = false;
    st = st == JT_OK ? jt_plot_state(d_run, r->series, r->index, dir, &po, NULL, NULL, err) : st;
    if (st != JT_OK) {
        return st;
    }
    char safe[128];
    rp_safe_name(jt_envelope_series_name(c->e, r->series), safe, sizeof safe);
    fputs("<section><h2>Side and top views</h2>\n", fp);
    static const char *views[2] = {"side", "top"};
    for (int k = 0; k < 2; k++) {
        fprintf(fp, "<figure><img src=\"" RP_HERE "%s/", r->name);
        jt_put_markup_text(fp, safe);
        fprintf(fp,
                "_state%d_%s.png\" alt=\"%s view\"><figcaption>The store's path seen from "
                "the %s</figcaption></figure>\n",
                r->index, views[k], views[k], k == 0 ? "right" : "top");
    }
    fputs("</section>\n", fp);
    return JT_OK;
}

static void write_3d_section(FILE *fp, const rp_ctx *c, const rp_row *r)
{
    fputs("<section id=\"view\"><h2>3D view</h2>\n", fp);
    if (!c->three) {
        fputs("<p class=\"banner\">No 3D view: this jettison found no three.js (Debian's "
              "libjs-three) when it wrote the report.</p></section>\n",
              fp);
        return;
    }
    fputs("<div class=\"viewer\" id=\"viewer\"><canvas id=\"view3d\" width=\"960\" "
          "height=\"540\"></canvas>\n<div class=\"controls\">"
          "<button id=\"play\" type=\"button\">Play</button>"
          "<input id=\"scrub\" type=\"range\" min=\"0\" max=\"1000\" value=\"0\" "
          "aria-label=\"time\">"
          "<span id=\"time\">0.000 s</span>"
          "<label>speed <select id=\"speed\"><option value=\"0.1\">0.1x</option>"
          "<option value=\"0.25\" selected>0.25x</option><option value=\"1\">1x</option>"
          "</select></label>"
          "<label>camera <select id=\"camera\"><option value=\"helicopter\">on the helicopter"
          "</option><option value=\"store\">on the store</option></select></label>"
          "</div></div>\n<p>The helicopter stands still and the store moves relative to it, as "
          "the check saw it. Rotor discs are translucent; the closest points (red) and the "
          "contact (magenta) are drawn over everything.</p>\n",
          fp);
    fputs("<script src=\"" RP_ROOT "assets/three.min.js\"></script>\n"
          "<script src=\"" RP_ROOT "assets/GLTFLoader.js\"></script>\n"
          "<script src=\"" RP_ROOT "assets/OrbitControls.js\"></script>\n",
          fp);
    if (c->heli_asset[r->series] == RP_OWN_HELI) {
        fprintf(fp, "<script src=\"" RP_HERE "%s/helicopter.js\"></script>\n", r->name);
    } else {
        fprintf(fp, "<script src=\"" RP_ROOT "assets/helicopter-%d.js\"></script>\n",
                c->heli_asset[r->series]);
    }
    fprintf(fp,
            "<script src=\"" RP_HERE "%s/store.js\"></script>\n"
            "<script src=\"" RP_ROOT "assets/viewer.js\"></script>\n</section>\n",
            r->name);
}

/* The camera's frames at five times from the release to the flight's end (whole ms, within
 * it), as jt_render_state names them. */
static jt_status write_renders(FILE *fp, const rp_ctx *c, jt_run_data *d_run, const rp_row *r,
                               const jt_run_traj *tr, jt_error *err)
{
    enum { N_RENDERS = 5 };
    double times[N_RENDERS];
    double t_end = floor(1e3 * tr->t[tr->n - 1]) / 1e3;
    for (int k = 0; k < N_RENDERS; k++) {
        times[k] = floor(1e3 * t_end * k / (N_RENDERS - 1)) / 1e3;
    }
    char pattern[4096];
    if (!jt_pathf(pattern, sizeof pattern, "%s/states/%s/render-t{t}.png", c->tmp, r->name)) {
        return jt_fail(err, JT_ERR_USAGE, c->tmp, 0, "", "report path too long");
    }
    jt_status st = jt_render_state(d_run, r->series, r->index, c->o->camera, times, N_RENDERS, NULL,
                                   pattern, err);
    if (st != JT_OK) {
        return st;
    }
    fputs("<section id=\"renders\"><h2>Camera frames</h2>\n<p>The case's camera, fixed on the "
          "helicopter: feature edges and silhouettes, hidden lines removed (docs/render.md).</p>\n",
          fp);
    for (int k = 0; k < N_RENDERS; k++) {
        fprintf(fp,
                "<figure><img src=\"" RP_HERE "%s/render-t%.6g.png\" alt=\"camera frame at %.3f s\">"
                "<figcaption>t = %.3f s</figcaption></figure>\n",
                r->name, times[k], times[k], times[k]);
    }
    fputs("</section>\n", fp);
    return JT_OK;
}

/* The 3D view: on screen only (RP_SCREEN ... RP_SCREEN_END), not in the printed document. */
static void write_3d(FILE *fp, const rp_ctx *c, const rp_row *r)
{
    fputs(RP_SCREEN, fp);
    write_3d_section(fp, c, r);
    fputs(RP_SCREEN_END, fp);
}

static void write_header(FILE *fp, const rp_ctx *c, const rp_row *r, char *title, size_t size)
{
    snprintf(title, size, "%s state %d: %s", jt_envelope_series_name(c->e, r->series), r->index,
             jt_verdict_name(r->rec.verdict));
    fputs("<header>" RP_SCREEN "<p><a href=\"" RP_ROOT "index.html\">Back to the report</a></p>"
          RP_SCREEN_END "<h1>",
          fp);
    jt_put_markup_text(fp, title);
    fprintf(fp, " <span class=\"verdict %s\">%s</span></h1></header>\n<main>\n",
            rp_verdict_class(r->rec.verdict), jt_verdict_name(r->rec.verdict));
}

/* The page, and its part of the printed document (report_print.c), from one body text. */
static jt_status write_variants(const rp_ctx *c, const rp_row *r, const char *title,
                                const char *body, jt_error *err)
{
    char rel[512];
    rp_file f;
    snprintf(rel, sizeof rel, "states/%s.html", r->name);
    jt_status st = rp_open(&f, c, rel, err);
    if (st == JT_OK) {
        rp_head(f.fp, title, "../");
        rp_expand(f.fp, body, false);
        rp_foot(f.fp);
    }
    jt_status cl = rp_close(&f, err);
    snprintf(rel, sizeof rel, "states/%s.print", r->name);
    st = st == JT_OK ? cl : st;
    st = st == JT_OK ? rp_open(&f, c, rel, err) : st;
    if (st == JT_OK) {
        fputs("<article class=\"state-page\">\n", f.fp);
        rp_expand(f.fp, body, true);
        fputs("</article>\n", f.fp);
    }
    cl = rp_close(&f, err);
    return st == JT_OK ? cl : st;
}

/* The page's body (header to </main>) into fp, with the markers of report_impl.h. */
static jt_status write_body(FILE *fp, const rp_ctx *c, jt_run_data *d_run, const rp_row *r,
                            char *title, size_t size, jt_error *err)
{
    jt_run_traj tr = {0};
    jt_status st = jt_run_data_trajectory(d_run, r->series, r->index, &tr, err);
    if (st == JT_OK) {
        write_header(fp, c, r, title, size);
        write_inputs(fp, c, r);
        write_figures(fp, r);
        write_contact(fp, r);
        st = write_distance(fp, c, d_run, r, &tr, err);
    }
    st = st == JT_OK ? write_views(fp, c, d_run, r, err) : st;
    if (st == JT_OK && c->o->camera != NULL) {
        st = write_renders(fp, c, d_run, r, &tr, err);
    }
    if (st == JT_OK) {
        char rel[512];
        snprintf(rel, sizeof rel, "states/%s", r->name);
        st = c->three ? rp_write_state_glb(c, d_run, r, rel, err) : JT_OK;
        write_3d(fp, c, r);
        fputs("</main>\n", fp);
    }
    jt_run_traj_free(&tr);
    return st;
}

jt_status rp_write_state(const rp_ctx *c, jt_run_data *d_run, const rp_row *r, jt_error *err)
{
    char title[512] = "";
    char *body = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&body, &len);
    if (fp == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for a state page");
    }
    jt_status st = write_body(fp, c, d_run, r, title, sizeof title, err);
    bool bad = fclose(fp) != 0;
    if (st == JT_OK && bad) {
        st = jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for a state page");
    }
    st = st == JT_OK ? write_variants(c, r, title, body, err) : st;
    free(body);
    return st;
}
