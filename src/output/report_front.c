/* The report's front page, index.html: what was computed, from what, under which definitions,
 * with what result. Plain HTML that reads with scripts off; assets/report.js only adds the
 * table's sorting and filtering. */
#include "output/report_impl.h"

#include "jettison/envelope.h"
#include "jettison/mesh.h"

#include "core/util.h"

#include <math.h>
#include <string.h>

static const char *scalar_or(const jt_cfg_node *map, const char *key, const char *dflt)
{
    const jt_cfg_node *n = map != NULL ? jt_cfg_get(map, key) : NULL;
    const char *s = n != NULL ? jt_cfg_node_scalar(n) : NULL;
    return s != NULL ? s : dflt;
}

static void write_title(FILE *fp, const rp_ctx *c, const char *title)
{
    const jt_cfg_node *rj = c->run_json != NULL ? jt_cfg_root(c->run_json) : NULL;
    fputs("<header><h1>", fp);
    jt_put_markup_text(fp, title);
    fputs("</h1>\n<dl class=\"facts\"><dt>Case file</dt><dd><code>", fp);
    jt_put_markup_text(fp, jt_envelope_path(c->e));
    fputs("</code></dd>\n<dt>Run folder</dt><dd><code>", fp);
    jt_put_markup_text(fp, c->run);
    fputs("</code></dd>\n<dt>Run by</dt><dd>jettison ", fp);
    jt_put_markup_text(fp, scalar_or(rj, "version", "(unknown: no run.json)"));
    fputs(" (commit ", fp);
    jt_put_markup_text(fp, scalar_or(rj, "commit", "not recorded"));
    fputs(")</dd>\n<dt>Report by</dt><dd>jettison ", fp);
    jt_put_markup_text(fp, jt_version());
    fputs(" (commit ", fp);
    jt_put_markup_text(fp, jt_version_commit());
    fputs(")</dd></dl></header>\n", fp);
}

typedef struct counts {
    int by[JT_VERDICT_UNDETERMINED + 1];
    int extrapolated, validity, n;
} counts;

static counts count_series(const rp_ctx *c, int series)
{
    counts k = {0};
    for (int i = 0; i < c->n_rows; i++) {
        const rp_row *r = &c->rows[i];
        if (series >= 0 && r->series != series) {
            continue;
        }
        k.by[r->rec.verdict]++;
        k.extrapolated += r->rec.extrapolated ? 1 : 0;
        k.validity += r->rec.validity[0] != '\0' ? 1 : 0;
        k.n++;
    }
    return k;
}

/* A run with states not checked says so first: they are not clear, whatever else is. */
static void write_banner(FILE *fp, const rp_ctx *c)
{
    counts all = count_series(c, -1);
    int open = all.by[JT_VERDICT_PENDING] + all.by[JT_VERDICT_UNCHECKED];
    if (open > 0) {
        fprintf(fp,
                "<p class=\"banner\">This run is incomplete: %d of %d states are not checked "
                "(pending or unchecked). They are not cleared by this report.</p>\n",
                open, all.n);
    }
    if (all.by[JT_VERDICT_FAILED] > 0) {
        fprintf(fp,
                "<p class=\"banner\">%d states failed (trim, flight or check): they are not "
                "cleared; the table gives each one's reason.</p>\n",
                all.by[JT_VERDICT_FAILED]);
    }
}

static void write_counts(FILE *fp, const rp_ctx *c)
{
    static const jt_verdict shown[] = {
        JT_VERDICT_CLEAR,        JT_VERDICT_MARGIN, JT_VERDICT_COLLISION, JT_VERDICT_HANG_UP,
        JT_VERDICT_UNDETERMINED, JT_VERDICT_FAILED, JT_VERDICT_UNCHECKED, JT_VERDICT_PENDING};
    enum { NS = sizeof shown / sizeof shown[0] };
    fputs("<section id=\"counts\"><h2>Results</h2>\n<table class=\"counts\"><thead><tr>"
          "<th>Series</th><th>States</th>",
          fp);
    for (int k = 0; k < NS; k++) {
        fprintf(fp, "<th class=\"%s\">%s</th>", rp_verdict_class(shown[k]),
                jt_verdict_name(shown[k]));
    }
    fputs("<th>polar extrapolated</th><th>model validity flags</th></tr></thead><tbody>\n", fp);
    int ns = jt_envelope_series_count(c->e);
    for (int s = -1; s < ns; s++) {
        if (s < 0 && ns == 1) {
            continue;
        }
        int series = s < 0 ? -1 : s;
        counts k = count_series(c, series);
        fputs(s < 0 ? "<tr class=\"total\"><td>all</td>" : "<tr><td>", fp);
        if (s >= 0) {
            jt_put_markup_text(fp, jt_envelope_series_name(c->e, s));
            fputs("</td>", fp);
        }
        fprintf(fp, "<td class=\"n\">%d</td>", k.n);
        for (int j = 0; j < NS; j++) {
            fprintf(fp, "<td class=\"n\">%d</td>", k.by[shown[j]]);
        }
        fprintf(fp, "<td class=\"n\">%d</td><td class=\"n\">%d</td></tr>\n", k.extrapolated,
                k.validity);
    }
    fputs("</tbody></table></section>\n", fp);
}

static void write_inputs(FILE *fp, const rp_ctx *c)
{
    fputs("<section id=\"inputs\"><h2>Inputs</h2>\n", fp);
    const jt_cfg_node *in =
        c->run_json != NULL ? jt_cfg_get(jt_cfg_root(c->run_json), "inputs") : NULL;
    if (in == NULL) {
        fputs("<p class=\"banner\">The run has no run.json yet (it has not finished writing its "
              "outputs): its inputs' checksums are not known.</p></section>\n",
              fp);
        return;
    }
    fputs("<p>Every file the run read, with its SHA-256 as the run read it (run.json).</p>\n"
          "<table class=\"inputs\"><thead><tr><th>File</th><th>SHA-256</th></tr></thead>"
          "<tbody>\n",
          fp);
    for (int i = 0; i < jt_cfg_size(in); i++) {
        const jt_cfg_node *item = jt_cfg_at(in, i);
        fputs("<tr><td><code>", fp);
        jt_put_markup_text(fp, scalar_or(item, "path", "?"));
        fputs("</code></td><td><code class=\"hash\">", fp);
        jt_put_markup_text(fp, scalar_or(item, "sha256", "?"));
        fputs("</code></td></tr>\n", fp);
    }
    fputs("</tbody></table></section>\n", fp);
}

static void write_parts(FILE *fp, const rp_ctx *c, int s)
{
    const jt_clear_case *cc = jt_envelope_clear_case(c->e, s);
    const jt_mesh *heli = cc != NULL ? jt_clear_case_helicopter(cc) : NULL;
    if (heli == NULL) {
        return;
    }
    jt_mass_props none = {0};
    jt_clear_traj_opts co = jt_clear_case_opts(cc, &none, 0.0, INFINITY);
    char b[64], bd[32], bt[32], bp[32];
    fputs("<h3>Series ", fp);
    jt_put_markup_text(fp, jt_envelope_series_name(c->e, s));
    fprintf(fp,
            "</h3>\n<p>Margin %s m; distances to %s mm, times to %s ms; passes looked for "
            "within %s m of a part.</p>\n",
            rp_num(co.margin, 3, b, sizeof b), rp_num(1e3 * co.distance_tol, 3, bd, sizeof bd),
            rp_num(1e3 * co.time_tol, 3, bt, sizeof bt), rp_num(co.pass_range, 2, bp, sizeof bp));
    fputs("<table class=\"parts\"><thead><tr><th>Part</th><th>Margin (m)</th><th>Checked</th>"
          "</tr></thead><tbody>\n",
          fp);
    for (int p = 0; p < jt_mesh_part_count(heli); p++) {
        double m =
            co.part_margin != NULL && co.part_margin[p] >= 0.0 ? co.part_margin[p] : co.margin;
        const char *how = co.skip_a != NULL && co.skip_a[p] ? "exempt (never checked)"
                          : p == co.mount_part ? "the interface: from separation t_s on"
                                               : "from the release on";
        fputs("<tr><td>", fp);
        jt_put_markup_text(fp, jt_mesh_get_part(heli, p)->name);
        fprintf(fp, "</td><td class=\"n\">%s</td><td>%s</td></tr>\n", rp_num(m, 3, b, sizeof b),
                how);
    }
    fputs("</tbody></table>\n", fp);
}

static void write_definitions(FILE *fp, const rp_ctx *c)
{
    fputs("<section id=\"definitions\"><h2>Definitions</h2>\n"
          "<p>A verdict is the first of these that holds (docs/clearance.md):</p>\n<ol>\n"
          "<li><b>failed</b>: the trim, the flight or the check could not be computed.</li>\n"
          "<li><b>hang-up</b>: the store never separated (t_s not reached).</li>\n"
          "<li><b>collision</b>: contact with any part after separation t_s, or with a part "
          "other than the interface (the mount) before it.</li>\n"
          "<li><b>margin</b>: a part came within its margin, or one that started within it came "
          "closer.</li>\n"
          "<li><b>undetermined</b>: the store was still within the helicopter's danger volume "
          "when the flight ended: the check's horizon is the store's exit from that volume, "
          "never a fixed time.</li>\n"
          "<li><b>clear</b>: none of these. Only a state checked to its end is clear.</li>\n"
          "</ol>\n<p><b>d_pass</b> is the closest pass: the smallest interior local minimum, after "
          "t_s, of the distance to any one part (a part the store only recedes from has none). "
          "The exact mesh distances are continuous in time: no time step can hide a "
          "contact.</p>\n",
          fp);
    for (int s = 0; s < jt_envelope_series_count(c->e); s++) {
        write_parts(fp, c, s);
    }
    fputs("</section>\n", fp);
}

/* Validity: each distinct reason of the trims' model checks, with its count. */
static void write_validity(FILE *fp, const rp_ctx *c)
{
    enum { MAXR = 48 };
    char reason[MAXR][128];
    int count[MAXR], nr = 0, extrapolated = 0;
    for (int i = 0; i < c->n_rows; i++) {
        extrapolated += c->rows[i].rec.extrapolated ? 1 : 0;
        char buf[256];
        snprintf(buf, sizeof buf, "%s", c->rows[i].rec.validity);
        for (char *t = buf, *next; t != NULL && *t != '\0'; t = next) {
            next = strpbrk(t, ",;"); /* jt_validity_format's "a, b" */
            if (next != NULL) {
                *next++ = '\0';
            }
            t = jt_str_trim(t);
            int k = 0;
            while (k < nr && strcmp(reason[k], t) != 0) {
                k++;
            }
            if (k == nr && nr == MAXR) {
                continue; /* more distinct reasons than the table shows */
            }
            if (k == nr) {
                snprintf(reason[nr], sizeof reason[0], "%s", t);
                count[nr++] = 0;
            }
            count[k]++;
        }
    }
    fputs("<section id=\"validity\"><h2>Assumptions and validity</h2>\n", fp);
    fprintf(fp,
            "<p>Polars extrapolated (the inflow met lies beyond the CFD samples' coverage): "
            "<b>%d</b> states.</p>\n",
            extrapolated);
    if (nr == 0) {
        fputs("<p>No trim met a model outside its range.</p>\n", fp);
    } else {
        fputs("<table class=\"validity\"><thead><tr><th>A model outside its range</th>"
              "<th>States</th></tr></thead><tbody>\n",
              fp);
        for (int k = 0; k < nr; k++) {
            fputs("<tr><td><code>", fp);
            jt_put_markup_text(fp, reason[k]);
            fprintf(fp, "</code></td><td class=\"n\">%d</td></tr>\n", count[k]);
        }
        fputs("</tbody></table>\n", fp);
    }
    fputs("</section>\n", fp);
}

static void write_maps(FILE *fp, const rp_ctx *c)
{
    fputs("<section id=\"maps\"><h2>Envelope maps</h2>\n<p>Per sideslip, temperature and "
          "altitude, the V-R plane: the fill is the closest pass d_pass, the border the "
          "verdict.</p>\n",
          fp);
    for (int k = 0; k < c->n_maps; k++) {
        fputs("<figure><img src=\"", fp);
        jt_put_markup_text(fp, c->maps[k]);
        fputs("\" alt=\"envelope map ", fp);
        jt_put_markup_text(fp, c->maps[k] + 5);
        fputs("\"><figcaption>", fp);
        jt_put_markup_text(fp, c->maps[k] + 5);
        fputs("</figcaption></figure>\n", fp);
    }
    fputs("</section>\n", fp);
}

static void write_row(FILE *fp, const rp_ctx *c, const rp_row *r)
{
    const jt_state_record *x = &r->rec;
    const char *series = jt_envelope_series_name(c->e, r->series);
    fprintf(fp, "<tr data-verdict=\"%s\" data-series=\"", rp_verdict_class(x->verdict));
    jt_put_markup_text(fp, series);
    fputs("\"><td>", fp);
    jt_put_markup_text(fp, series);
    fprintf(fp, "</td><td class=\"n\" data-v=\"%d\">", r->index);
    if (r->page) {
        fprintf(fp, "<a href=\"states/%s.html\">%d</a>", r->name, r->index);
    } else {
        fprintf(fp, "%d", r->index);
    }
    fputs("</td>", fp);
    for (int k = 0; k < 5; k++) {
        const char *u;
        rp_cell_num(fp, jt_envelope_display_value(c->e, &x->state, k, &u), k == 3 ? 1 : 0);
    }
    fprintf(fp, "<td class=\"verdict %s\">%s</td>", rp_verdict_class(x->verdict),
            jt_verdict_name(x->verdict));
    rp_cell_num(fp, isfinite(x->t_contact) ? 0.0 : x->d_pass, 3);
    rp_cell_num(fp, x->min_distance, 3);
    rp_cell_num(fp, x->t_separation, 3);
    rp_cell_num(fp, x->sep_vel_heli[2], 2);
    rp_cell_num(fp, x->t_clear, 2);
    if (c->uq) {
        rp_cell_num(fp, r->uq.samples > 0 ? r->uq.p_collision[0] : NAN, 3);
        rp_cell_num(fp, r->uq.samples > 0 ? r->uq.p_collision[2] : NAN, 3);
    }
    fputs("<td>", fp);
    jt_put_markup_text(fp, x->verdict == JT_VERDICT_FAILED ? x->reason : x->validity);
    fputs(x->extrapolated ? " polar-extrapolated</td></tr>\n" : "</td></tr>\n", fp);
}

static void write_table(FILE *fp, const rp_ctx *c)
{
    const jt_env_state s0 = c->n_rows > 0 ? c->rows[0].rec.state : (jt_env_state){0};
    const char *u[5];
    for (int k = 0; k < 5; k++) {
        (void)jt_envelope_display_value(c->e, &s0, k, &u[k]);
    }
    fputs("<section id=\"states\"><h2>Every state</h2>\n<div id=\"filters\"></div>\n"
          "<table id=\"state-table\" class=\"states\"><thead><tr><th>Series</th>"
          "<th data-sort=\"n\">State</th>",
          fp);
    static const char *axes[5] = {"V", "R", "S", "T", "A"};
    for (int k = 0; k < 5; k++) {
        fprintf(fp, "<th data-sort=\"n\">%s (%s)</th>", axes[k], u[k]);
    }
    fputs("<th>Verdict</th><th data-sort=\"n\" id=\"col-d_pass\">d_pass (m)</th>"
          "<th data-sort=\"n\">min distance (m)</th><th data-sort=\"n\">t_s (s)</th>"
          "<th data-sort=\"n\">w at t_s (m/s)</th><th data-sort=\"n\">t_clear (s)</th>",
          fp);
    if (c->uq) {
        fputs("<th data-sort=\"n\">P(collision)</th><th data-sort=\"n\">P 95 % upper</th>", fp);
    }
    fputs("<th>Validity, reason</th></tr></thead>\n<tbody>\n", fp);
    for (int i = 0; i < c->n_rows; i++) {
        write_row(fp, c, &c->rows[i]);
    }
    fputs("</tbody></table></section>\n", fp);
}

jt_status rp_write_front(rp_ctx *c, jt_error *err)
{
    char title[512];
    if (c->o->title != NULL) {
        snprintf(title, sizeof title, "%s", c->o->title);
    } else {
        const char *p = jt_envelope_path(c->e), *slash = strrchr(p, '/');
        snprintf(title, sizeof title, "Jettison clearance: %s", slash != NULL ? slash + 1 : p);
    }
    rp_file f;
    jt_status st = rp_open(&f, c, "index.html", err);
    if (st != JT_OK) {
        return st;
    }
    rp_head(f.fp, title, "");
    write_title(f.fp, c, title);
    fputs("<main>\n", f.fp);
    write_banner(f.fp, c);
    write_counts(f.fp, c);
    write_maps(f.fp, c);
    write_table(f.fp, c);
    write_definitions(f.fp, c);
    write_validity(f.fp, c);
    write_inputs(f.fp, c);
    fputs("</main>\n<script src=\"assets/report.js\"></script>\n", f.fp);
    rp_foot(f.fp);
    return rp_close(&f, err);
}
