/* The report's scripts and its 3D views' data. Scale: a report of many state pages must not
 * hold a copy of the helicopter per page, so each helicopter (one per clearance case) is
 * written once, decimated, as assets/helicopter-<k>.js, and each page loads it with its own
 * store file (the store, its animation and the markers). The glTF files are wrapped in scripts
 * (base64) because a page opened from disk (file://) may load a script but may not read a
 * file. three.js is Debian's libjs-three, copied into the report: nothing is fetched when it
 * is opened. */
#define _POSIX_C_SOURCE 200809L
#include "output/report_impl.h"

#include "jettison/envelope.h"
#include "jettison/gltf.h"

#include "output/report_assets.h"

#include "core/util.h"
#include "jt_version.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* three.js's files the viewer uses: (path in libjs-three, name in the report) */
static const char *const THREE_FILES[][2] = {
    {"build/three.min.js", "three.min.js"},
    {"examples/js/loaders/GLTFLoader.js", "GLTFLoader.js"},
    {"examples/js/controls/OrbitControls.js", "OrbitControls.js"},
};
enum { N_THREE = sizeof THREE_FILES / sizeof THREE_FILES[0] };

static bool find_three(rp_ctx *c)
{
    const char *dir = c->o->three_dir != NULL ? c->o->three_dir : JT_THREE_DIR;
    snprintf(c->three_dir, sizeof c->three_dir, "%s", dir);
    for (int k = 0; k < N_THREE; k++) {
        char path[4096];
        if (!jt_pathf(path, sizeof path, "%s/%s", dir, THREE_FILES[k][0]) ||
            !jt_path_is_file(path)) {
            jt_warn(c->o->sink, path, 0, "",
                    "no three.js here (Debian's libjs-three): the "
                    "report's state pages have no 3D view");
            return false;
        }
    }
    return true;
}

/* A state's glTF of the given content, as a script in rel setting JT_GLB[key]. */
static jt_status glb_script(const rp_ctx *c, jt_run_data *d, const rp_row *r,
                            jt_gltf_content content, int triangles, const char *key,
                            const char *rel, jt_error *err)
{
    char glb[4096]; /* beside the script: pages are written by several threads */
    if (!jt_pathf(glb, sizeof glb, "%s/%s.glb", c->tmp, rel)) {
        return jt_fail(err, JT_ERR_USAGE, c->tmp, 0, "", "report path too long");
    }
    jt_gltf_opts go = jt_gltf_opts_default();
    go.content = content;
    if (content == JT_GLTF_CONTENT_HELICOPTER) {
        go.max_triangles_heli = triangles;
    }
    jt_status st = jt_view_gltf(d, r->series, r->index, glb, &go, NULL, err);
    st = st == JT_OK ? rp_glb_script(c, glb, key, rel, err) : st;
    (void)unlink(glb);
    return st;
}

static bool flaps(const rp_ctx *c, int series)
{
    return jt_clear_case_rotor(jt_envelope_clear_case(c->e, series)) != NULL;
}

/* One helicopter per clearance case among the series with pages, from its first page's state;
 * none for a case whose main rotor flaps with the state (clearance.main_rotor): each page then
 * gets its own (RP_OWN_HELI), since a shared one would show another state's rotor disc, off by
 * up to the rotor's margin. */
static jt_status write_helicopters(rp_ctx *c, jt_error *err)
{
    int ns = jt_envelope_series_count(c->e), next = 0;
    c->heli_asset = malloc((size_t)(ns > 0 ? ns : 1) * sizeof *c->heli_asset);
    if (c->heli_asset == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory");
    }
    for (int s = 0; s < ns; s++) {
        c->heli_asset[s] = flaps(c, s) ? RP_OWN_HELI : -1;
    }
    jt_status st = JT_OK;
    for (int k = 0; k < c->n_rows && st == JT_OK; k++) {
        const rp_row *r = &c->rows[k];
        if (!r->page || c->heli_asset[r->series] != -1) {
            continue;
        }
        char rel[64];
        snprintf(rel, sizeof rel, "assets/helicopter-%d.js", next);
        st = glb_script(c, c->d, r, JT_GLTF_CONTENT_HELICOPTER, c->o->max_triangles_heli,
                        "helicopter", rel, err);
        for (int s = 0; s < ns; s++) { /* every series of this clearance case */
            bool same = jt_envelope_clear_case(c->e, s) == jt_envelope_clear_case(c->e, r->series);
            c->heli_asset[s] = same ? next : c->heli_asset[s];
        }
        next++;
    }
    return st;
}

jt_status rp_write_assets(rp_ctx *c, jt_error *err)
{
    jt_status st = rp_mkdir(c, "assets", err);
    for (int k = 0; k < jt_report_asset_count && st == JT_OK; k++) {
        char rel[256];
        rp_file f;
        snprintf(rel, sizeof rel, "assets/%s", jt_report_assets[k].name);
        st = rp_open(&f, c, rel, err);
        if (st == JT_OK) {
            (void)fwrite(jt_report_assets[k].data, 1, jt_report_assets[k].size, f.fp);
        }
        jt_status cl = rp_close(&f, err);
        st = st != JT_OK ? st : cl;
    }
    c->three = st == JT_OK && c->n_pages > 0 && find_three(c);
    for (int k = 0; c->three && k < N_THREE && st == JT_OK; k++) {
        char src[4096], rel[256];
        (void)jt_pathf(src, sizeof src, "%s/%s", c->three_dir, THREE_FILES[k][0]);
        snprintf(rel, sizeof rel, "assets/%s", THREE_FILES[k][1]);
        st = rp_copy(c, src, rel, err);
    }
    return st == JT_OK && c->three ? write_helicopters(c, err) : st;
}

jt_status rp_write_state_glb(const rp_ctx *c, jt_run_data *d, const rp_row *r, const char *dir,
                             jt_error *err)
{
    char rel[512];
    snprintf(rel, sizeof rel, "%s/store.js", dir);
    jt_status st = glb_script(c, d, r, JT_GLTF_CONTENT_STORE, 0, "store", rel, err);
    if (st == JT_OK && c->heli_asset[r->series] == RP_OWN_HELI) {
        snprintf(rel, sizeof rel, "%s/helicopter.js", dir);
        st = glb_script(c, d, r, JT_GLTF_CONTENT_HELICOPTER, c->o->max_triangles_heli,
                        "helicopter", rel, err);
    }
    return st;
}
