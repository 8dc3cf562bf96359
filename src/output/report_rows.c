/* The report's states: every state of every series as its summary row, and which get a page
 * (docs/report.md, "Which states get a page"). */
#define _POSIX_C_SOURCE 200809L /* strtok_r */
#include "output/report_impl.h"

#include "jettison/envelope.h"

#include "core/util.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

jt_status rp_read_rows(rp_ctx *c, jt_error *err)
{
    int n = 0;
    for (int s = 0; s < jt_envelope_series_count(c->e); s++) {
        n += jt_envelope_state_count(c->e, s);
    }
    c->rows = calloc((size_t)(n > 0 ? n : 1), sizeof *c->rows);
    if (c->rows == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %d states", n);
    }
    jt_status st = JT_OK;
    for (int s = 0; s < jt_envelope_series_count(c->e) && st == JT_OK; s++) {
        char safe[128];
        rp_safe_name(jt_envelope_series_name(c->e, s), safe, sizeof safe);
        bool uq = jt_envelope_uncertainty(c->e, s) != NULL;
        c->uq = c->uq || uq;
        for (int i = 0; i < jt_envelope_state_count(c->e, s) && st == JT_OK; i++) {
            rp_row *r = &c->rows[c->n_rows++];
            r->series = s;
            r->index = i;
            snprintf(r->name, sizeof r->name, "%s-%d", safe, i);
            st = jt_run_data_state(c->d, s, i, &r->rec, err);
            st = st == JT_OK && uq ? jt_run_data_state_uq(c->d, s, i, &r->uq, err) : st;
        }
    }
    return st;
}

/* The order of "worst": the closest pass, else the minimum after separation; a contact is 0 */
static double worst_key(const rp_row *r)
{
    const jt_state_record *x = &r->rec;
    if (isfinite(x->t_contact)) {
        return 0.0;
    }
    return isfinite(x->d_pass) ? x->d_pass : isfinite(x->min_distance) ? x->min_distance : INFINITY;
}

static bool has_trajectory(const rp_row *r)
{
    return r->rec.n_samples > 0;
}

static int cmp_worst(const void *pa, const void *pb)
{
    const rp_row *a = *(const rp_row *const *)pa, *b = *(const rp_row *const *)pb;
    double ka = worst_key(a), kb = worst_key(b);
    if (ka != kb) {
        return ka < kb ? -1 : 1;
    }
    return a->series != b->series ? a->series - b->series : a->index - b->index;
}

static jt_status pick_worst(rp_ctx *c, jt_error *err)
{
    rp_row **order = malloc(sizeof *order * (size_t)(c->n_rows > 0 ? c->n_rows : 1));
    if (order == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory");
    }
    int m = 0;
    for (int k = 0; k < c->n_rows; k++) {
        rp_row *r = &c->rows[k];
        if (!has_trajectory(r) || !jt_verdict_checked(r->rec.verdict)) {
            continue;
        }
        order[m++] = r;
        /* every state an engineer must look at, whatever N: anything not clear */
        r->page = r->rec.verdict != JT_VERDICT_CLEAR;
    }
    qsort(order, (size_t)m, sizeof *order, cmp_worst);
    for (int k = 0; k < m && k < c->o->worst; k++) {
        order[k]->page = true;
    }
    free(order);
    return JT_OK;
}

static rp_row *find_row(rp_ctx *c, int series, long index)
{
    for (int k = 0; k < c->n_rows; k++) {
        if (c->rows[k].series == series && c->rows[k].index == index) {
            return &c->rows[k];
        }
    }
    return NULL;
}

/* One item of --states: "SERIES:N", or "N" when the run has one series. */
static jt_status pick_item(rp_ctx *c, char *item, jt_error *err)
{
    char *colon = strrchr(item, ':');
    int series = 0;
    const char *num = item;
    if (colon != NULL) {
        *colon = '\0';
        num = colon + 1;
        jt_error why = {0};
        if (jt_run_data_find_series(c->d, item, &series, &why) != JT_OK) {
            return jt_fail(err, JT_ERR_USAGE, "", 0, "--states", "%s", why.message);
        }
    } else if (jt_envelope_series_count(c->e) != 1) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "--states",
                       "'%s': the run has %d series: expected SERIES:N", item,
                       jt_envelope_series_count(c->e));
    }
    long index = -1;
    rp_row *r = jt_parse_int(num, &index) ? find_row(c, series, index) : NULL;
    if (r == NULL) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "--states",
                       "'%s': series %s has no state %s (it has 0 to %d)", num,
                       jt_envelope_series_name(c->e, series), num,
                       jt_envelope_state_count(c->e, series) - 1);
    }
    if (!has_trajectory(r)) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "--states",
                       "%s state %ld has no trajectory (it is %s): it can have no page",
                       jt_envelope_series_name(c->e, series), index,
                       jt_verdict_name(r->rec.verdict));
    }
    r->page = true;
    return JT_OK;
}

static jt_status pick_list(rp_ctx *c, jt_error *err)
{
    char buf[4096];
    if (c->o->list == NULL || jt_str_copy(buf, sizeof buf, c->o->list, err) != JT_OK) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "--states", "expected a list of states");
    }
    jt_status st = JT_OK;
    char *save = NULL;
    for (char *t = strtok_r(buf, ",", &save); t != NULL && st == JT_OK;
         t = strtok_r(NULL, ",", &save)) {
        st = pick_item(c, jt_str_trim(t), err);
    }
    return st;
}

jt_status rp_pick_pages(rp_ctx *c, jt_error *err)
{
    jt_status st = JT_OK;
    switch (c->o->pick) {
    case JT_REPORT_WORST: st = pick_worst(c, err); break;
    case JT_REPORT_LIST: st = pick_list(c, err); break;
    case JT_REPORT_ALL:
        for (int k = 0; k < c->n_rows; k++) {
            c->rows[k].page = has_trajectory(&c->rows[k]);
        }
        break;
    }
    c->n_pages = 0;
    for (int k = 0; k < c->n_rows; k++) {
        c->n_pages += c->rows[k].page ? 1 : 0;
    }
    return st;
}
