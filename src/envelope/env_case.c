/* The case file's `envelope:` section: calculation series expanded into flight states, each
 * series' cases built from the case merged with its overrides (docs/envelope.md). The content
 * hashes that key every stored result are env_hash.c's. */
#define _POSIX_C_SOURCE 200809L
#include "envelope/env_case.h"

#include "jettison/atmosphere.h"
#include "jettison/config.h"
#include "jettison/helicopter.h"
#include "jettison/units.h"

#include "core/util.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_LIST = 100000, MAX_STATES = 10000000 };

static const char *const AXIS_KEYS[ENV_AXES] = {"V", "R", "S", "T", "A"};
static const char *const AXIS_SI[ENV_AXES] = {"m/s", "m/s", "rad", "K", "m"};
static const char *const AXIS_DEFAULT[ENV_AXES] = {"kt", "ft/min", "deg", "K", "ft"};

/* ---- one axis: a list, a range or one value ------------------------------------------------ */

typedef struct axis_value {
    double si;       /* SI; for T, K of the offset or absolute (isa) */
    bool isa_offset; /* T only */
    const jt_cfg_node *node;
} axis_value;

typedef struct axis_list {
    int n;
    axis_value *v;
} axis_list;

static jt_status parse_value(const jt_cfg_node *n, int axis, const char *unit, const jt_units *u,
                             axis_value *out, jt_error *err)
{
    const char *text = jt_cfg_node_scalar(n);
    if (text == NULL) {
        return jt_cfg_fail(n, err, "expected a %s value, found a %s", AXIS_KEYS[axis],
                           jt_cfg_node_kind(n) == JT_CFG_MAP ? "map" : "list");
    }
    jt_error e = {0};
    jt_status st;
    out->node = n;
    out->isa_offset = false;
    if (axis == ENV_T) {
        jt_temperature_spec ts;
        st = jt_units_parse_temperature(u, text, &ts, &e);
        if (st == JT_OK) { /* ts is not set on failure */
            out->si = ts.value;
            out->isa_offset = ts.isa_offset;
        }
    } else {
        st = jt_units_parse(u, text, AXIS_SI[axis], unit, &out->si, &e);
    }
    if (st == JT_OK && !isfinite(out->si)) {
        return jt_cfg_fail(n, err, "'%s' is not a finite number", text);
    }
    return st == JT_OK ? JT_OK : jt_cfg_fail(n, err, "%s", e.message);
}

static jt_status push_value(axis_list *l, int *cap, axis_value v, const jt_cfg_node *at,
                            jt_error *err)
{
    if (l->n >= MAX_LIST) {
        return jt_cfg_fail(at, err, "more than %d values", MAX_LIST);
    }
    jt_status st = jt_grow((void **)&l->v, cap, l->n + 1, sizeof *l->v, err);
    if (st == JT_OK) {
        l->v[l->n++] = v;
    }
    return st;
}

/* {from: 0 kt, to: 120 kt, step: 10 kt}: from, from + step, ... up to to (included when it is
 * within a millionth of a step). Counted, not accumulated, so values are exact multiples. */
static jt_status parse_range(const jt_cfg_node *n, int axis, const char *unit, const jt_units *u,
                             axis_list *l, jt_error *err)
{
    static const char *const keys[] = {"from", "to", "step", NULL};
    if (axis == ENV_T) {
        return jt_cfg_fail(n, err, "give temperatures as a list (a range is for V, R, S, A)");
    }
    double a = 0, b = 0, h = 0;
    jt_status st = jt_cfg_check_keys(n, keys, err);
    st = st == JT_OK ? jt_cfg_quantity(n, "from", true, u, AXIS_SI[axis], unit, &a, err) : st;
    st = st == JT_OK ? jt_cfg_quantity(n, "to", true, u, AXIS_SI[axis], unit, &b, err) : st;
    st = st == JT_OK ? jt_cfg_quantity(n, "step", true, u, AXIS_SI[axis], unit, &h, err) : st;
    if (st != JT_OK) {
        return st;
    }
    if (!(h > 0) || !(b >= a) || (b - a) / h > MAX_LIST) {
        return jt_cfg_fail(n, err, "expected from <= to and a step > 0 giving at most %d values",
                           MAX_LIST);
    }
    int count = (int)floor((b - a) / h + 1e-6) + 1, cap = 0;
    for (int i = 0; i < count && st == JT_OK; i++) {
        st = push_value(l, &cap, (axis_value){.si = a + i * h, .node = n}, n, err);
    }
    return st;
}

static jt_status check_distinct(const axis_list *l, int axis, jt_error *err)
{
    for (int i = 0; i < l->n; i++) {
        for (int j = 0; j < i; j++) {
            if (l->v[i].si == l->v[j].si && l->v[i].isa_offset == l->v[j].isa_offset) {
                return jt_cfg_fail(l->v[i].node, err,
                                   "%s value repeats item %d of the list: every state must be "
                                   "distinct",
                                   AXIS_KEYS[axis], j);
            }
        }
    }
    return JT_OK;
}

static jt_status parse_axis(const jt_cfg_node *series, int axis, const char *unit,
                            const jt_units *u, axis_list *l, jt_error *err)
{
    const jt_cfg_node *n = jt_cfg_get(series, AXIS_KEYS[axis]);
    int cap = 0;
    jt_status st = JT_OK;
    if (n == NULL) { /* V is required; the others default to level flight, ISA, sea level */
        if (axis == ENV_V) {
            return jt_cfg_fail(series, err, "missing 'V' (airspeeds) in the series");
        }
        return push_value(l, &cap, (axis_value){.isa_offset = axis == ENV_T, .node = series},
                          series, err);
    }
    if (jt_cfg_node_kind(n) == JT_CFG_MAP) {
        st = parse_range(n, axis, unit, u, l, err);
    } else if (jt_cfg_node_kind(n) == JT_CFG_SCALAR) {
        axis_value v;
        st = parse_value(n, axis, unit, u, &v, err);
        st = st == JT_OK ? push_value(l, &cap, v, n, err) : st;
    } else {
        if (jt_cfg_size(n) == 0) {
            return jt_cfg_fail(n, err, "the %s list is empty: give at least one value",
                               AXIS_KEYS[axis]);
        }
        for (int i = 0; i < jt_cfg_size(n) && st == JT_OK; i++) {
            axis_value v;
            st = parse_value(jt_cfg_at(n, i), axis, unit, u, &v, err);
            st = st == JT_OK ? push_value(l, &cap, v, jt_cfg_at(n, i), err) : st;
        }
    }
    return st == JT_OK ? check_distinct(l, axis, err) : st;
}

/* ---- the manoeuvre: bank or turn_rate, and n (optional; docs/envelope.md) -------------------- */

/* One manoeuvre value: a bank (rad, converted per state), a turn rate (rad/s) or n - 1. */
typedef struct man_value {
    double si;
    const jt_cfg_node *node;
} man_value;

typedef struct man_lists {
    bool bank;   /* the turn list holds banks, not turn rates */
    bool ground; /* H was given: the heights above ground */
    int n_turn, n_load, n_height;
    man_value *turn, *load; /* one 0 each (straight, 1 g) when the key is not given */
    man_value *height;      /* one 0 (no ground) without H */
} man_lists;

/* The values under key (one scalar or a list of them) through jt_units_parse, less offset. */
static jt_status parse_man_list(const jt_cfg_node *series, const char *key, const char *si,
                                const char *bare, double offset, const jt_units *u, man_value **out,
                                int *n, jt_error *err)
{
    const jt_cfg_node *node = jt_cfg_get(series, key);
    bool seq = node != NULL && jt_cfg_node_kind(node) == JT_CFG_SEQ;
    int count = seq ? jt_cfg_size(node) : 1;
    if (count < 1 || count > MAX_LIST) {
        return jt_cfg_fail(node, err, "expected 1 to %d %s values", MAX_LIST, key);
    }
    *out = calloc((size_t)count, sizeof **out);
    if (*out == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %d values", count);
    }
    *n = count;
    for (int i = 0; i < count && node != NULL; i++) {
        const jt_cfg_node *v = seq ? jt_cfg_at(node, i) : node;
        const char *text = jt_cfg_node_scalar(v);
        jt_error e = {0};
        double x = 0;
        if (text == NULL) {
            return jt_cfg_fail(v, err, "expected a %s value (or a list of them)", key);
        }
        if (jt_units_parse(u, text, si, bare, &x, &e) != JT_OK || !isfinite(x)) {
            return jt_cfg_fail(v, err, "%s: %s", key, e.message[0] ? e.message : "not finite");
        }
        for (int j = 0; j < i; j++) {
            if ((*out)[j].si == x - offset) {
                return jt_cfg_fail(v, err,
                                   "%s value repeats item %d of the list: every state "
                                   "must be distinct",
                                   key, j);
            }
        }
        (*out)[i] = (man_value){x - offset, v};
    }
    return JT_OK;
}

static jt_status parse_manoeuvre(const jt_cfg_node *n, const env_units *units, const jt_units *u,
                                 man_lists *m, jt_error *err)
{
    const jt_cfg_node *bank = jt_cfg_get(n, "bank"), *rate = jt_cfg_get(n, "turn_rate");
    if (bank != NULL && rate != NULL) {
        return jt_cfg_fail(rate, err, "give 'bank' or 'turn_rate', not both");
    }
    m->bank = bank != NULL;
    jt_status st = m->bank
                       ? parse_man_list(n, "bank", "rad", "deg", 0, u, &m->turn, &m->n_turn, err)
                       : parse_man_list(n, "turn_rate", "rad/s", units->turn_rate, 0, u, &m->turn,
                                        &m->n_turn, err);
    st = st == JT_OK ? parse_man_list(n, "n", "1", "1", 1, u, &m->load, &m->n_load, err) : st;
    m->ground = jt_cfg_get(n, "H") != NULL;
    st = st == JT_OK ? parse_man_list(n, "H", "m", units->H, 0, u, &m->height, &m->n_height, err)
                     : st;
    for (int i = 0; i < m->n_height && m->ground && st == JT_OK; i++) {
        if (!(m->height[i].si > 0)) { /* the c.g. above the ground: 0 or below is no flight */
            st = jt_cfg_fail(m->height[i].node, err,
                             "H %g m: expected a height above ground > 0 (the c.g.'s)",
                             m->height[i].si);
        }
    }
    return st;
}

static void man_free(man_lists *m)
{
    free(m->turn);
    free(m->load);
    free(m->height);
}

/* The ground of state q: none without H. */
static void set_ground(jt_trim_query *q, const man_lists *m, const man_value *height)
{
    q->ground = m->ground;
    q->height = m->ground ? height->si : 0;
}

/* The manoeuvre of state q (its V known), failing at the value's line for what cannot be
 * trimmed: n <= 0, a pull-up/push-over without forward speed or in a turn, a bank >= 90 deg or
 * in hover. */
static jt_status set_manoeuvre(jt_trim_query *q, const man_lists *m, const man_value *turn,
                               const man_value *load, jt_error *err)
{
    jt_error e = {0};
    q->turn_rate = turn->si;
    if (m->bank && jt_bank_turn_rate(turn->si, q->V, &q->turn_rate, &e) != JT_OK) {
        return jt_cfg_fail(turn->node, err, "%s", e.message);
    }
    q->delta_n = load->si;
    if (load->si == 0) {
        return JT_OK;
    }
    const char *why = !(load->si > -1) ? "expected a load factor n > 0"
                      : !(q->V > 0)    ? "a pull-up or push-over needs forward speed (V > 0)"
                      : q->turn_rate != 0
                          ? "a pull-up or push-over in a turn is no steady manoeuvre (a level "
                            "turn's load factor is 1/cos(bank)): give n 1 with a turn"
                          : NULL;
    if (why != NULL) {
        return jt_cfg_fail(load->node, err, "n %g at V %g m/s, turn rate %g deg/s: %s",
                           1 + load->si, q->V, q->turn_rate / JT_DEG, why);
    }
    return JT_OK;
}

/* ---- series ---------------------------------------------------------------------------------- */

static jt_trim_query make_state(const axis_value *v[ENV_AXES])
{
    jt_trim_query q = {
        .V = v[ENV_V]->si, .R = v[ENV_R]->si, .S = v[ENV_S]->si, .altitude = v[ENV_A]->si};
    q.dt = v[ENV_T]->isa_offset ? v[ENV_T]->si : jt_atmosphere_offset(q.altitude, v[ENV_T]->si);
    return q;
}

static jt_status expand_lists(env_series *s, const axis_list lists[ENV_AXES], const man_lists *m,
                              const jt_cfg_node *at, jt_error *err)
{
    long total = (long)m->n_turn * m->n_load * m->n_height;
    for (int a = 0; a < ENV_AXES; a++) {
        total *= lists[a].n;
        if (total > MAX_STATES) {
            return jt_cfg_fail(at, err, "more than %d states in one series", MAX_STATES);
        }
    }
    s->states = calloc((size_t)total, sizeof *s->states);
    if (s->states == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %ld states", total);
    }
    s->n_states = (int)total;
    jt_status st = JT_OK;
    for (long k = 0; k < total && st == JT_OK; k++) { /* V slowest, then A, turn, n, H fastest */
        const axis_value *v[ENV_AXES];
        long rest = k;
        const man_value *height = &m->height[rest % m->n_height];
        rest /= m->n_height;
        const man_value *load = &m->load[rest % m->n_load];
        rest /= m->n_load;
        const man_value *turn = &m->turn[rest % m->n_turn];
        rest /= m->n_turn;
        for (int a = ENV_AXES - 1; a >= 0; a--) {
            v[a] = &lists[a].v[rest % lists[a].n];
            rest /= lists[a].n;
        }
        s->states[k] = make_state(v);
        set_ground(&s->states[k], m, height);
        st = set_manoeuvre(&s->states[k], m, turn, load, err);
    }
    return st;
}

static jt_status parse_lists(env_series *s, const jt_cfg_node *n, const env_units *units,
                             const jt_units *u, jt_error *err)
{
    axis_list lists[ENV_AXES] = {{0}};
    man_lists m = {0};
    jt_status st = JT_OK;
    for (int a = 0; a < ENV_AXES && st == JT_OK; a++) {
        st = parse_axis(n, a, units->name[a], u, &lists[a], err);
    }
    st = st == JT_OK ? parse_manoeuvre(n, units, u, &m, err) : st;
    st = st == JT_OK ? expand_lists(s, lists, &m, n, err) : st;
    for (int a = 0; a < ENV_AXES; a++) {
        free(lists[a].v);
    }
    man_free(&m);
    return st;
}

static jt_status parse_explicit(env_series *s, const jt_cfg_node *list, const env_units *units,
                                const jt_units *u, jt_error *err)
{
    static const char *const keys[] = {"V",         "R", "S", "T", "A", "bank",
                                       "turn_rate", "n", "H", NULL};
    int n = jt_cfg_size(list);
    if (jt_cfg_node_kind(list) != JT_CFG_SEQ || n == 0) {
        return jt_cfg_fail(list, err, "expected a non-empty list of states {V, R, S, T, A}");
    }
    s->states = calloc((size_t)n, sizeof *s->states);
    if (s->states == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %d states", n);
    }
    jt_status st = JT_OK;
    for (int i = 0; i < n && st == JT_OK; i++) {
        const jt_cfg_node *item = jt_cfg_at(list, i);
        axis_list one[ENV_AXES] = {{0}};
        st = jt_cfg_check_keys(item, keys, err);
        for (int a = 0; a < ENV_AXES && st == JT_OK; a++) {
            const jt_cfg_node *v = jt_cfg_get(item, AXIS_KEYS[a]);
            if (v != NULL && jt_cfg_node_kind(v) != JT_CFG_SCALAR) {
                st =
                    jt_cfg_fail(v, err, "expected one %s value in an explicit state", AXIS_KEYS[a]);
            }
            st = st == JT_OK ? parse_axis(item, a, units->name[a], u, &one[a], err) : st;
        }
        man_lists m = {0};
        st = st == JT_OK ? parse_manoeuvre(item, units, u, &m, err) : st;
        if (st == JT_OK && (m.n_turn > 1 || m.n_load > 1 || m.n_height > 1)) {
            st = jt_cfg_fail(item, err,
                             "expected one bank, turn_rate, n and H in an explicit state");
        }
        if (st == JT_OK) {
            const axis_value *v[ENV_AXES] = {one[0].v, one[1].v, one[2].v, one[3].v, one[4].v};
            s->states[s->n_states] = make_state(v);
            set_ground(&s->states[s->n_states], &m, m.height);
            st = set_manoeuvre(&s->states[s->n_states++], &m, m.turn, m.load, err);
        }
        man_free(&m);
        for (int a = 0; a < ENV_AXES; a++) {
            free(one[a].v);
        }
    }
    return st;
}

/* By value, so that 0 and -0 (a sideslip written "-0 deg") are the same state. */
static bool same_state(const jt_trim_query *a, const jt_trim_query *b)
{
    return a->V == b->V && a->R == b->R && a->S == b->S && a->dt == b->dt &&
           a->altitude == b->altitude && a->turn_rate == b->turn_rate && a->delta_n == b->delta_n &&
           a->ground == b->ground && (!a->ground || a->height == b->height);
}

static jt_status check_unique_states(const env_series *s, const jt_cfg_node *at, jt_error *err)
{
    for (int i = 0; i < s->n_states; i++) {
        for (int j = 0; j < i && s->n_states <= 20000; j++) {
            if (same_state(&s->states[i], &s->states[j])) {
                return jt_cfg_fail(at, err,
                                   "states %d and %d of series '%s' are the same "
                                   "flight state",
                                   j, i, s->name);
            }
        }
    }
    return JT_OK;
}

static bool valid_name(const char *name)
{
    if (name[0] == '\0' || strlen(name) >= ENV_NAME_MAX) {
        return false;
    }
    for (const char *p = name; *p != '\0'; p++) {
        bool ok = (*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') ||
                  (*p >= '0' && *p <= '9') || *p == '-' || *p == '_' || *p == '.';
        if (!ok || (p == name && *p == '.')) {
            return false;
        }
    }
    return true;
}

static jt_status parse_series(env_series *s, const jt_cfg_node *n, const env_units *units,
                              const jt_units *u, jt_error *err)
{
    static const char *const keys[] = {"name", "V",         "R", "S", "T",      "A",
                                       "bank", "turn_rate", "n", "H", "states", "override",
                                       NULL};
    const char *name = NULL;
    jt_status st = jt_cfg_check_keys(n, keys, err);
    st = st == JT_OK ? jt_cfg_string(n, "name", true, &name, err) : st;
    if (st != JT_OK) {
        return st;
    }
    if (!valid_name(name)) {
        return jt_cfg_fail(jt_cfg_get(n, "name"), err,
                           "series name '%s': expected 1 to %d letters, digits, '-', '_' or '.' "
                           "(it names the summary file)",
                           name, ENV_NAME_MAX - 1);
    }
    snprintf(s->name, sizeof s->name, "%s", name);
    s->node = n;
    s->override = jt_cfg_get(n, "override");
    const jt_cfg_node *states = jt_cfg_get(n, "states");
    if (states != NULL) {
        static const char *const lists[] = {"V",         "R", "S", "T", "A", "bank",
                                            "turn_rate", "n", "H"};
        for (int a = 0; a < 9; a++) {
            if (jt_cfg_get(n, lists[a]) != NULL) {
                return jt_cfg_fail(jt_cfg_get(n, lists[a]), err,
                                   "give either lists (V, R, S, T, A, bank or turn_rate, n, H) or "
                                   "'states', not both");
            }
        }
        st = parse_explicit(s, states, units, u, err);
    } else {
        st = parse_lists(s, n, units, u, err);
    }
    return st == JT_OK ? check_unique_states(s, states != NULL ? states : n, err) : st;
}

/* ---- the summary's units ----------------------------------------------------------------------
 */

/* envelope.units.turn_rate (an angular velocity, default deg/s) or .H (a length, default ft):
 * unit (16 chars, holding the default) and its SI value. */
static jt_status parse_extra_unit(const jt_cfg_node *n, const char *key, const char *si,
                                  const char *what, char unit[16], double *si_per_unit,
                                  const jt_units *u, jt_error *err)
{
    const char *name = NULL;
    jt_status st = jt_cfg_string(n, key, false, &name, err);
    jt_error e = {0};
    if (st == JT_OK && name != NULL) {
        if (strlen(name) >= 16 || jt_units_convert(u, 1.0, name, si, si_per_unit, &e) != JT_OK) {
            return jt_cfg_fail(jt_cfg_get(n, key), err, "'%s' is not a unit of %s (%s)", name, key,
                               what);
        }
        snprintf(unit, 16, "%s", name);
    }
    return st == JT_OK ? jt_units_convert(u, 1.0, unit, si, si_per_unit, err) : st;
}

static jt_status parse_turn_unit(env_units *out, const jt_cfg_node *n, const jt_units *u,
                                 jt_error *err)
{
    jt_status st = parse_extra_unit(n, "turn_rate", "rad/s", "an angular velocity",
                                    out->turn_rate, &out->turn_rate_si_per_unit, u, err);
    return st == JT_OK ? parse_extra_unit(n, "H", "m", "a length", out->H, &out->H_si_per_unit, u,
                                          err)
                       : st;
}

static jt_status parse_units(env_units *out, const jt_cfg_node *n, const jt_units *u, jt_error *err)
{
    static const char *const keys[] = {"V", "R", "S", "T", "A", "turn_rate", "H", NULL};
    for (int a = 0; a < ENV_AXES; a++) {
        snprintf(out->name[a], sizeof out->name[a], "%s", AXIS_DEFAULT[a]);
    }
    snprintf(out->turn_rate, sizeof out->turn_rate, "deg/s");
    snprintf(out->H, sizeof out->H, "ft");
    snprintf(out->name[ENV_T], sizeof out->name[ENV_T], "ISA");
    jt_status st = n != NULL ? jt_cfg_check_keys(n, keys, err) : JT_OK;
    for (int a = 0; a < ENV_AXES && st == JT_OK; a++) {
        const char *name = NULL;
        st = jt_cfg_string(n, AXIS_KEYS[a], false, &name, err);
        if (st != JT_OK || name == NULL) {
            continue;
        }
        double probe;
        jt_error e = {0};
        bool ok = strlen(name) < sizeof out->name[a];
        if (a == ENV_T) {
            ok = ok &&
                 (strcmp(name, "ISA") == 0 || strcmp(name, "K") == 0 || strcmp(name, "degC") == 0);
        } else {
            ok = ok && jt_units_convert(u, 1.0, name, AXIS_SI[a], &probe, &e) == JT_OK;
        }
        if (!ok) {
            return jt_cfg_fail(jt_cfg_get(n, AXIS_KEYS[a]), err, "'%s' is not a unit of %s%s", name,
                               AXIS_KEYS[a], a == ENV_T ? " (expected ISA, K or degC)" : "");
        }
        snprintf(out->name[a], sizeof out->name[a], "%s", name);
    }
    for (int a = 0; a < ENV_AXES && st == JT_OK; a++) {
        out->si_per_unit[a] = 1.0;
        if (a != ENV_T) {
            st = jt_units_convert(u, 1.0, out->name[a], AXIS_SI[a], &out->si_per_unit[a], err);
        }
    }
    return st == JT_OK ? parse_turn_unit(out, n, u, err) : st;
}

jt_status env_parse_envelope(jt_envelope *e, const jt_units *u, jt_error *err)
{
    static const char *const keys[] = {"units", "series", NULL};
    const jt_cfg_node *env = jt_cfg_get(jt_cfg_root(e->cfg), "envelope");
    if (env == NULL) {
        return jt_cfg_fail(jt_cfg_root(e->cfg), err,
                           "no 'envelope' section: give envelope.series (docs/envelope.md)");
    }
    jt_status st = jt_cfg_check_keys(env, keys, err);
    st = st == JT_OK ? parse_units(&e->units, jt_cfg_get(env, "units"), u, err) : st;
    const jt_cfg_node *list = jt_cfg_get(env, "series");
    if (st == JT_OK &&
        (list == NULL || jt_cfg_node_kind(list) != JT_CFG_SEQ || jt_cfg_size(list) == 0)) {
        return jt_cfg_fail(list != NULL ? list : env, err,
                           "expected envelope.series: a non-empty list of series");
    }
    int n = st == JT_OK ? jt_cfg_size(list) : 0;
    e->series = calloc((size_t)(n > 0 ? n : 1), sizeof *e->series);
    if (e->series == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory");
    }
    for (int i = 0; i < n && st == JT_OK; i++) {
        st = parse_series(&e->series[i], jt_cfg_at(list, i), &e->units, u, err);
        e->n_series = i + 1;
        for (int j = 0; j < i && st == JT_OK; j++) {
            if (strcmp(e->series[j].name, e->series[i].name) == 0) {
                st = jt_cfg_fail(jt_cfg_get(jt_cfg_at(list, i), "name"), err,
                                 "series name '%s' is used twice", e->series[i].name);
            }
        }
    }
    return st;
}

const jt_cfg *env_series_cfg(const jt_envelope *e, int s)
{
    return e->series[s].cfg != NULL ? e->series[s].cfg : e->cfg;
}

void env_series_free(env_series *s)
{
    free(s->states);
    if (s->own_drop) {
        jt_drop_case_destroy(s->drop);
    }
    if (s->own_clear) {
        jt_clear_case_destroy(s->clear);
    }
    jt_cfg_destroy(s->cfg);
}
