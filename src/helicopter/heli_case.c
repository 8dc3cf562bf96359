/* The helicopter of a case file: a data set for the built-in trim, or an imported table. */
#include "core/util.h"
#include "jettison/atmosphere.h"
#include "jettison/helicopter.h"

#include <stdio.h>
#include <string.h>

/* One entry of helicopter.stores: {mass, position[, inertia]}, helicopter axes. */
static jt_status read_carried(const jt_cfg_node *n, const jt_units *u, jt_heli *h, jt_error *err)
{
    static const char *const keys[] = {"name", "mass", "position", "inertia", NULL};
    static const char *const inertia_keys[] = {"ixx", "iyy", "izz", "ixy", "ixz", "iyz", NULL};
    jt_heli_store s = {0};
    double r[3] = {0}, v[6] = {0};
    jt_status st = jt_cfg_check_keys(n, keys, err);
    st = st == JT_OK ? jt_cfg_quantity(n, "mass", true, u, "kg", "kg", &s.mass, err) : st;
    st = st == JT_OK ? jt_cfg_quantity_array(n, "position", true, u, "m", "m", r, 3, err) : st;
    const jt_cfg_node *in = jt_cfg_get(n, "inertia");
    st = st == JT_OK && in != NULL ? jt_cfg_check_keys(in, inertia_keys, err) : st;
    for (int i = 0; st == JT_OK && in != NULL && i < 6; i++) {
        st = jt_cfg_quantity(in, inertia_keys[i], i < 3, u, "kg m2", "kg m2", &v[i], err);
    }
    if (st != JT_OK) {
        return st;
    }
    s.cg_heli = (jt_vec3){r[0], r[1], r[2]};
    /* products as the integrals; the tensor holds their negatives */
    s.inertia_heli = (jt_mat3){{{v[0], -v[3], -v[4]}, {-v[3], v[1], -v[5]}, {-v[4], -v[5], v[2]}}};
    jt_mass_props mp = {.mass = s.mass, .inertia_body = s.inertia_heli};
    st = in != NULL ? jt_mass_props_check(&mp, err) : JT_OK;
    st = st == JT_OK ? jt_heli_add_store(h, &s, err) : st;
    if (st != JT_OK && err != NULL) {
        char field[sizeof err->field];
        snprintf(field, sizeof field, "%s", err->field);
        snprintf(err->field, sizeof err->field, "helicopter.stores.%.100s", field);
        (void)jt_error_locate(err, jt_cfg_node_file(n), jt_cfg_node_line(n), "");
    }
    return st;
}

/* helicopter.stores: the stores carried besides the case's own (which jt_drop_case adds), e.g.
 * the tank on the other side, that stay on at the release. */
static jt_status read_carried_list(const jt_cfg_node *sec, const jt_units *u, jt_heli_case *out,
                                   jt_error *err)
{
    const jt_cfg_node *list = jt_cfg_get(sec, "stores");
    if (list == NULL) {
        return JT_OK;
    }
    if (out->is_table) {
        return jt_cfg_fail(list, err,
                           "a trim table holds the trims of the loaded helicopter already: "
                           "stores are for the built-in trim ('data')");
    }
    if (jt_cfg_node_kind(list) != JT_CFG_SEQ || jt_cfg_size(list) >= JT_HELI_MAX_STORES) {
        return jt_cfg_fail(list, err,
                           "expected a list of at most %d stores {mass, position[, inertia]}",
                           JT_HELI_MAX_STORES - 1);
    }
    jt_status st = JT_OK;
    for (int i = 0; st == JT_OK && i < jt_cfg_size(list); i++) {
        st = read_carried(jt_cfg_at(list, i), u, &out->heli, err);
    }
    return st;
}

static jt_status load_named(const jt_cfg *cfg, const jt_cfg_node *sec, const jt_units *u,
                            jt_heli_case *out, jt_error *err)
{
    static const char *const keys[] = {"data", "trim_table", "stores", NULL};
    jt_status st = jt_cfg_check_keys(sec, keys, err);
    bool data = jt_cfg_get(sec, "data") != NULL, table = jt_cfg_get(sec, "trim_table") != NULL;
    if (st == JT_OK && data == table) {
        st = jt_cfg_fail(sec, err,
                         "give either 'data' (a helicopter data file for the "
                         "built-in trim) or 'trim_table' (a CSV of trims)");
    }
    const char *rel = NULL;
    if (st == JT_OK) {
        st = jt_cfg_string(sec, data ? "data" : "trim_table", true, &rel, err);
    }
    char dir[512];
    jt_path_dirname(jt_cfg_path(cfg), dir, sizeof dir);
    if (st == JT_OK) {
        st = jt_path_join(dir, rel, out->source, sizeof out->source, err);
    }
    out->is_table = table;
    if (st == JT_OK && table) {
        st = jt_trim_table_load(out->source, u, &out->table, err);
    } else if (st == JT_OK) {
        st = jt_heli_load(out->source, u, &out->heli, err);
    }
    if (st != JT_OK && rel != NULL) { /* a file that cannot be read: said where it is named */
        return jt_cfg_nest(jt_cfg_get(sec, data ? "data" : "trim_table"), err);
    }
    return st == JT_OK ? read_carried_list(sec, u, out, err) : st;
}

/* The case file is a helicopter data file itself: `helicopter:` its only top-level key, read
 * from the document in hand (so an override merged into it counts), as jt_heli_load reads it. */
static jt_status load_self(const jt_cfg *cfg, const jt_cfg_node *sec, const jt_units *u,
                           jt_heli_case *out, jt_error *err)
{
    static const char *const top[] = {"helicopter", NULL};
    snprintf(out->source, sizeof out->source, "%s", jt_cfg_path(cfg));
    jt_status st = jt_cfg_check_keys(jt_cfg_root(cfg), top, err);
    return st == JT_OK ? jt_heli_read(sec, u, &out->heli, err) : st;
}

jt_status jt_heli_case_load_cfg(const jt_cfg *cfg, const jt_units *u, jt_heli_case *out,
                                jt_error *err)
{
    memset(out, 0, sizeof *out);
    const jt_cfg_node *sec = jt_cfg_get(jt_cfg_root(cfg), "helicopter");
    jt_status st = JT_OK;
    if (sec == NULL) {
        st = jt_cfg_fail(jt_cfg_root(cfg), err, "no 'helicopter' section");
    } else if (jt_cfg_node_kind(sec) == JT_CFG_MAP &&
               (jt_cfg_get(sec, "data") != NULL || jt_cfg_get(sec, "trim_table") != NULL)) {
        st = load_named(cfg, sec, u, out, err);
    } else {
        st = load_self(cfg, sec, u, out, err);
    }
    if (st != JT_OK) {
        jt_heli_case_free(out);
    }
    return st;
}

jt_status jt_heli_case_load(const char *path, const jt_units *u, jt_heli_case *out, jt_error *err)
{
    memset(out, 0, sizeof *out);
    jt_cfg *cfg = NULL;
    jt_status st = jt_cfg_load(path, &cfg, err);
    st = st == JT_OK ? jt_heli_case_load_cfg(cfg, u, out, err) : st;
    jt_cfg_destroy(cfg);
    return st;
}

void jt_heli_case_free(jt_heli_case *c)
{
    if (c != NULL) {
        jt_trim_table_destroy(c->table);
        c->table = NULL;
    }
}

jt_status jt_heli_case_trim(const jt_heli_case *c, const jt_trim_query *q, const jt_trim_opts *opts,
                            jt_trim *out, jt_error *err)
{
    if (c->is_table) {
        if (q->turn_rate != 0 || q->delta_n != 0) {
            return jt_fail(err, JT_ERR_INPUT, c->source, 0, "n",
                           "a trim table holds straight 1 g flight only: expected no turn and "
                           "n = 1, found turn rate %g deg/s, n %g",
                           q->turn_rate / JT_DEG, 1 + q->delta_n);
        }
        return jt_trim_table_lookup(c->table, q, out, err);
    }
    jt_air air;
    jt_status st = jt_atmosphere(q->altitude, q->dt, &air, err);
    if (st != JT_OK) {
        return st;
    }
    jt_flight f = {.V = q->V,
                   .R = q->R,
                   .S = q->S,
                   .density = air.density,
                   .turn_rate = q->turn_rate,
                   .delta_n = q->delta_n,
                   .ground = q->ground,
                   .height = q->height};
    st = jt_trim_solve(&c->heli, &f, opts, out, err);
    /* a trim that fails is the data set's at that state: name the file it came from */
    if (st != JT_OK && err != NULL) {
        (void)jt_error_locate(err, c->source, 0, "");
    }
    return st;
}
