/* The samples of a series' uncertainty (docs/uncertainty.md, "The run"): each is the series'
 * case with the sample's override merged over it, read into its own drop case, and keyed by
 * the hashes of that document. A sample that changes nothing a result depends on has the
 * nominal's keys, so the nominal's results are reused. */
#define _POSIX_C_SOURCE 200809L
#include "envelope/env_case.h"

#include "jettison/config.h"

#include "core/util.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const CLEAR_SECTIONS[] = {"clearance", "store", "simulation"};

/* The SI unit a parameter's nominal unit converts to, tried in this order: a rate before an
 * angle, since udunits counts the radian as dimensionless. */
static const char *const SI_UNITS[] = {"m",     "kg",   "s",      "N",    "Pa",  "K",
                                       "kg.m2", "N.m",  "m/s",    "m/s2", "kg/m3", "m2",
                                       "m3",    "J",    "W",      "rad/s", "rad", NULL};

static jt_status si_unit_of(const jt_units *u, const char *unit, char out[24], jt_error *err)
{
    out[0] = '\0';
    if (unit[0] == '\0') {
        return JT_OK; /* a bare number: as the case writes it */
    }
    for (int k = 0; SI_UNITS[k] != NULL; k++) {
        jt_error ignored = {0};
        double v;
        if (jt_units_convert(u, 1.0, unit, SI_UNITS[k], &v, &ignored) == JT_OK) {
            snprintf(out, 24, "%s", SI_UNITS[k]);
            return JT_OK;
        }
    }
    return jt_fail(err, JT_ERR_INPUT, "", 0, "uncertainty",
                   "the unit '%s' converts to none of the SI units the samples files use", unit);
}

/* The sample's values in SI, read the way the case reader reads the override's text, so that
 * they are the bits the flight used. */
static jt_status to_si(const env_series *s, const jt_units *u, const double *v, double *si,
                       jt_error *err)
{
    jt_status st = JT_OK;
    for (int k = 0; k < jt_uq_parameters(s->uq) && st == JT_OK; k++) {
        const char *unit = jt_uq_unit(s->uq, k);
        if (unit[0] == '\0') {
            si[k] = v[k];
            continue;
        }
        char text[80];
        jt_uq_value_text(s->uq, k, v[k], text, sizeof text); /* the override's own text */
        st = jt_units_parse(u, text, s->si_unit[k], NULL, &si[k], err);
    }
    return st;
}

static bool touches(const jt_uq_spec *q, const char *section)
{
    size_t n = strlen(section);
    for (int k = 0; k < jt_uq_parameters(q); k++) {
        if (strncmp(jt_uq_key(q, k), section, n) == 0 && jt_uq_key(q, k)[n] == '.') {
            return true;
        }
    }
    return false;
}

/* The series' danger-volume set-up shared by its samples: the clearance case its flights end
 * beside (the case's own helicopter's, with another's) and that helicopter's mesh bound, made
 * once unless a sample changes the helicopter or the clearance. */
typedef struct danger_setup {
    jt_clear_case *own;
    jt_mesh *bound;
    bool shared;
} danger_setup;

/* The sample's document: the series' case with the override, named after the sample so that
 * a refusal of its values says which sample. */
static jt_status sample_cfg(const jt_envelope *e, int i, int j, jt_cfg **out, jt_error *err)
{
    const env_series *s = &e->series[i];
    const jt_cfg *base = env_series_cfg(e, i);
    char *text = NULL, name[1200];
    jt_cfg *overlay = NULL;
    snprintf(name, sizeof name, "%s (series %s, uncertainty sample %d)", e->path, s->name, j);
    jt_status st = jt_uq_override(s->uq, jt_cfg_root(base), j, &text, err);
    st = st == JT_OK ? jt_cfg_parse(text, strlen(text), name, &overlay, err) : st;
    st = st == JT_OK ? jt_cfg_merge(base, jt_cfg_root(overlay), NULL, out, err) : st;
    jt_cfg_destroy(overlay);
    free(text);
    return st;
}

static jt_status load_sample(jt_envelope *e, int i, int j, const danger_setup *ds,
                             const jt_units *u, const jt_sink *sink, jt_error *err)
{
    env_series *s = &e->series[i];
    env_sample *x = &s->samples[j];
    char extra[65] = "";
    jt_status st = sample_cfg(e, i, j, &x->cfg, err);
    st = st == JT_OK ? env_sim_hash(&e->inputs, x->cfg, x->drop_hash, err) : st;
    if (st == JT_OK && strcmp(x->drop_hash, s->drop_hash) == 0) {
        x->drop = s->drop;
    } else if (st == JT_OK) {
        x->own_drop = true;
        st = jt_drop_case_load_cfg(x->cfg, u, &x->drop, err);
    }
    if (st == JT_OK) { /* equal bytes, equal trims; a table's pointer differs: its own */
        const jt_heli_case *a = jt_drop_helicopter(x->drop), *b = jt_drop_helicopter(s->drop);
        /* Byte equality is enough and never too little: padding that differs only costs the
           sample a trim of its own, and equal bytes are equal numbers, so the same trim. */
        /* NOLINTNEXTLINE(bugprone-suspicious-memory-comparison) */
        x->same_trim = !a->is_table && (a == b || memcmp(a, b, sizeof *a) == 0);
    }
    if (st == JT_OK && e->helicopter[0] != '\0') {
        st = env_path_hash(&e->inputs, e->helicopter, extra, err);
    }
    st = st == JT_OK ? env_sections_hash(&e->inputs, x->cfg, CLEAR_SECTIONS, 3, extra,
                                         x->clear_hash, err)
                     : st;
    x->clear = s->clear;
    if (st == JT_OK && s->clear != NULL && touches(s->uq, "clearance")) {
        x->own_clear = true;
        st = jt_clear_case_load_cfg(x->cfg, e->helicopter[0] ? e->helicopter : NULL, u, sink,
                                    &x->clear, err);
        st = st == JT_OK ? st : jt_cfg_locate_file(x->cfg, err);
    }
    const jt_clear_case *danger_case = ds->own != NULL ? ds->own : x->clear;
    if (st == JT_OK && s->has_danger && ds->shared) {
        env_danger_in(x->drop, danger_case, ds->bound, &x->danger);
        x->has_danger = true;
    } else if (st == JT_OK && s->has_danger) {
        st = env_danger_of(x->drop, danger_case, &x->danger, err);
        x->has_danger = st == JT_OK;
    }
    if (st == JT_OK) {
        env_traj_setup_hash(x->drop_hash, x->has_danger ? &x->danger : NULL, x->sim_hash);
        if (x->own_clear) {
            env_ground_hash(x->clear, x->ground_hash);
        } else {
            memcpy(x->ground_hash, s->ground_hash, 65);
        }
    }
    return st;
}

/* A refusal of the section against a series' case merged with its override says which
 * series, since the override may have removed what the key names. */
static jt_status in_series(const env_series *s, jt_status st, jt_error *err)
{
    if (st != JT_OK && err != NULL && s->override != NULL) {
        char m[sizeof err->message + 256];
        snprintf(m, sizeof m, "series %s: %s (a series whose override changes what a key names "
                 "can give its own uncertainty.parameters in its override)", s->name,
                 err->message);
        snprintf(err->message, sizeof err->message, "%.*s", (int)sizeof err->message - 1, m);
    }
    return st;
}

static jt_status alloc_samples(env_series *s, const jt_units *u, jt_error *err)
{
    int n = jt_uq_samples(s->uq), np = jt_uq_parameters(s->uq);
    s->samples = calloc((size_t)n, sizeof *s->samples);
    s->sample_values = malloc(sizeof(double) * (size_t)n * (size_t)(np > 0 ? np : 1));
    s->sample_si = malloc(sizeof(double) * (size_t)n * (size_t)(np > 0 ? np : 1));
    s->si_unit = calloc((size_t)(np > 0 ? np : 1), sizeof *s->si_unit);
    if (s->samples == NULL || s->sample_values == NULL || s->sample_si == NULL ||
        s->si_unit == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "uncertainty", "no memory for %d samples", n);
    }
    s->n_samples = n;
    jt_status st = JT_OK;
    for (int k = 0; k < np && st == JT_OK; k++) {
        st = si_unit_of(u, jt_uq_unit(s->uq, k), s->si_unit[k], err);
    }
    for (int j = 0; j < n && st == JT_OK; j++) {
        double *v = &s->sample_values[(size_t)j * (size_t)np];
        st = jt_uq_sample(s->uq, j, v, err);
        st = st == JT_OK ? to_si(s, u, v, &s->sample_si[(size_t)j * (size_t)np], err) : st;
    }
    return st;
}

/* A sample the case reader refuses (a mass drawn below 0) is the section's fault: said at the
 * section, with the sample's values and the reader's own complaint. */
static jt_status sample_refused(const env_series *s, const jt_cfg_node *section, int j,
                                jt_error *err)
{
    char values[256] = "";
    size_t k = 0;
    int np = jt_uq_parameters(s->uq);
    for (int p = 0; p < np && k + 1 < sizeof values; p++) {
        char text[80];
        jt_uq_value_text(s->uq, p, s->sample_values[(size_t)j * (size_t)np + (size_t)p], text,
                         sizeof text);
        int w = snprintf(values + k, sizeof values - k, "%s%s = %s", p > 0 ? ", " : "",
                         jt_uq_key(s->uq, p), text);
        k += w > 0 ? (size_t)w : 0;
    }
    char why[sizeof err->message + 160];
    snprintf(why, sizeof why, "%s%s%s", err->field, err->field[0] ? ": " : "", err->message);
    jt_status st = jt_cfg_fail(section, err,
                               "sample %d of series %s (%s) is not a case the reader accepts: "
                               "%s; narrow or truncate (truncate: N sigmas) the distributions so "
                               "that every sample is", j, s->name, values, why);
    return st;
}

jt_status env_samples_load(jt_envelope *e, int i, const jt_units *u, const jt_sink *sink,
                           jt_error *err)
{
    env_series *s = &e->series[i];
    const jt_cfg_node *root = jt_cfg_root(env_series_cfg(e, i));
    const jt_cfg_node *section = jt_cfg_get(root, "uncertainty");
    if (section == NULL) {
        return JT_OK;
    }
    jt_status st = in_series(s, jt_uq_parse(section, root, u, &s->uq, err), err);
    st = st == JT_OK ? alloc_samples(s, u, err) : st;
    danger_setup ds = {.shared = st == JT_OK && !touches(s->uq, "helicopter") &&
                                 !touches(s->uq, "clearance")};
    if (st == JT_OK && s->has_danger && e->helicopter[0] != '\0') {
        st = jt_clear_case_load_cfg(env_series_cfg(e, i), NULL, u, NULL, &ds.own, err);
        st = st == JT_OK ? st : jt_cfg_locate_file(env_series_cfg(e, i), err);
    }
    if (st == JT_OK && s->has_danger && ds.shared) {
        st = env_rotor_bound(s->drop, ds.own != NULL ? ds.own : s->clear, &ds.bound, err);
    }
    for (int j = 0; j < s->n_samples && st == JT_OK; j++) {
        st = load_sample(e, i, j, &ds, u, sink, err);
        st = st == JT_ERR_INPUT ? sample_refused(s, section, j, err) : st;
    }
    jt_mesh_destroy(ds.bound);
    jt_clear_case_destroy(ds.own);
    return st;
}

void env_samples_free(env_series *s)
{
    for (int j = 0; s->samples != NULL && j < s->n_samples; j++) {
        env_sample *x = &s->samples[j];
        if (x->own_drop) {
            jt_drop_case_destroy(x->drop);
        }
        if (x->own_clear) {
            jt_clear_case_destroy(x->clear);
        }
        jt_cfg_destroy(x->cfg);
    }
    free(s->samples);
    free(s->sample_values);
    free(s->sample_si);
    free(s->si_unit);
    jt_uq_destroy(s->uq);
    s->samples = NULL;
    s->uq = NULL;
    s->n_samples = 0;
}
