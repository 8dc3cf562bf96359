/* A helicopter model as flight simulators ship them (issue 24): many named parts, open,
 * non-manifold and flat ones, Y-up axes with x aft, in AC3D, OBJ (millimetres) and glTF, loaded
 * through a case's mesh entries with include/exclude patterns, `axes:` and `units:`; thin shells;
 * mirrored meshes; the entries' refusals; `jettison mesh info --parts`.
 *
 * Oracles: tools/make_sim_model.py's heli.parts (each part's triangles, its open and
 * non-manifold edges counted on exactly welded vertices in Python, its box in the file's axes;
 * every coordinate exact in float), converted here by hand into helicopter axes (x forward =
 * -x_file, y right = -z_file, z down = -y_file); fnmatch(3) applied here to those names; a
 * brute-force minimum over every triangle pair; the closed-form volume and moments of a
 * tetrahedron and their mirror images. */
#include "jt_test.h"

#include "clearance/tri_dist.h"
#include "jettison/clearance.h"
#include "jettison/config.h"
#include "jettison/mesh.h"
#include "jettison/units.h"

#include <fnmatch.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_PARTS = 256 };

typedef struct oracle_part {
    char name[64];
    int triangles, open, nonmanifold, flat;
    double lo[3], hi[3]; /* file axes, m */
} oracle_part;

typedef struct oracle {
    oracle_part part[MAX_PARTS];
    int n, lines, triangles;
    double lo[3], hi[3];
} oracle;

static oracle model;
static jt_units *units;
static char model_dir[512];

static void read_oracle(const char *path, oracle *o)
{
    FILE *fp = fopen(path, "r");
    assert_non_null(fp);
    char line[512];
    while (fgets(line, sizeof line, fp) != NULL) {
        oracle_part *p = &o->part[o->n];
        if (line[0] == '#') {
            continue;
        }
        if (sscanf(line, "lines %d", &o->lines) == 1 ||
            sscanf(line, "triangles %d", &o->triangles) == 1 ||
            sscanf(line, "box %lf %lf %lf %lf %lf %lf", &o->lo[0], &o->lo[1], &o->lo[2],
                   &o->hi[0], &o->hi[1], &o->hi[2]) == 6) {
            continue;
        }
        assert_int_equal(sscanf(line, "%63s %d %d %d %d %lf %lf %lf %lf %lf %lf", p->name,
                                &p->triangles, &p->open, &p->nonmanifold, &p->flat, &p->lo[0],
                                &p->lo[1], &p->lo[2], &p->hi[0], &p->hi[1], &p->hi[2]),
                         11);
        assert_true(++o->n < MAX_PARTS);
    }
    fclose(fp);
}

static int group_setup(void **state)
{
    jt_test_tmpdir_setup(state);
    jt_test_tmpdir_path(model_dir, sizeof model_dir, "model");
    jt_test_run_ok((const char *const[]){JT_PYTHON, JT_EXAMPLES_DIR "/../tools/make_sim_model.py",
                                         model_dir, NULL});
    char path[600];
    snprintf(path, sizeof path, "%s/heli.parts", model_dir);
    read_oracle(path, &model);
    assert_int_equal(model.n, 250);
    jt_error err = {0};
    assert_int_equal(jt_units_create(&units, &err), JT_OK);
    return 0;
}

static int group_teardown(void **state)
{
    jt_units_destroy(units);
    return jt_test_tmpdir_teardown(state);
}

/* ---- helpers ---- */

static const oracle_part *oracle_find(const char *name)
{
    for (int i = 0; i < model.n; i++) {
        if (strcmp(model.part[i].name, name) == 0) {
            return &model.part[i];
        }
    }
    fail_msg("no part '%s' in the oracle", name);
    return NULL;
}

/* The file's box (x aft, y up, z left) in helicopter axes (x forward, y right, z down). */
static void to_heli(const double lo[3], const double hi[3], jt_vec3 *hlo, jt_vec3 *hhi)
{
    *hlo = (jt_vec3){-hi[0], -hi[2], -hi[1]};
    *hhi = (jt_vec3){-lo[0], -lo[2], -lo[1]};
}

static void assert_vec(jt_vec3 got, jt_vec3 want, double tol)
{
    assert_close(got.x, want.x, tol);
    assert_close(got.y, want.y, tol);
    assert_close(got.z, want.z, tol);
}

/* The patterns' choice, by fnmatch here: exclude wins, no include list takes every part. */
static bool oracle_selects(const char *name, const char *const *inc, int ni,
                           const char *const *exc, int ne)
{
    for (int k = 0; k < ne; k++) {
        if (fnmatch(exc[k], name, 0) == 0) {
            return false;
        }
    }
    for (int k = 0; k < ni; k++) {
        if (fnmatch(inc[k], name, 0) == 0) {
            return true;
        }
    }
    return ni == 0;
}

/* Warnings as a case gives them: the thin shells' parts, and whether a reflection was said. */
typedef struct warnings {
    int thin, reflection, other;
    char thin_parts[MAX_PARTS][64];
} warnings;

static void count_warning(void *ctx, const char *path, int line, const char *field,
                          const char *message)
{
    warnings *w = ctx;
    (void)path;
    (void)line;
    if (strstr(message, "thin shell") != NULL && w->thin < MAX_PARTS) {
        snprintf(w->thin_parts[w->thin++], sizeof w->thin_parts[0], "%s", field);
    } else if (strstr(message, "reflection") != NULL) {
        w->reflection++;
    } else {
        w->other++;
    }
}

static jt_clear_case *load_case(const char *name, const char *text, warnings *w, jt_error *err)
{
    char path[512];
    jt_test_tmpdir_path(path, sizeof path, name);
    jt_test_write_file(path, text);
    jt_sink sink = {count_warning, w};
    jt_clear_case *c = NULL;
    jt_status st = jt_clear_case_load(path, NULL, units, &sink, &c, err);
    assert_true(st == JT_OK || c == NULL);
    return c;
}

static const char probe_obj[] = "o probe\n"
                                "v -0.1 -0.1 -0.1\nv 0.1 -0.1 -0.1\nv -0.1 0.1 -0.1\n"
                                "v 0.1 0.1 -0.1\nv -0.1 -0.1 0.1\nv 0.1 -0.1 0.1\n"
                                "v -0.1 0.1 0.1\nv 0.1 0.1 0.1\n"
                                "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\n"
                                "f 2 4 8 6\n";

/* A case whose helicopter is the model's FILE through one entry with the given keys. */
static jt_clear_case *load_model(const char *file, const char *keys, warnings *w)
{
    char probe[512], text[2048];
    jt_test_tmpdir_path(probe, sizeof probe, "probe.obj");
    jt_test_write_file(probe, probe_obj);
    snprintf(text, sizeof text,
             "clearance:\n  helicopter:\n    - {file: model/%s, %s}\n  store: {file: probe.obj}\n",
             file, keys);
    jt_error err = {0};
    jt_clear_case *c = load_case("model-case.yaml", text, w, &err);
    if (c == NULL) {
        fail_msg("%s: %d:%d: %s: %s", file, err.line, err.column, err.field, err.message);
    }
    return c;
}

/* ---- the three formats read alike ---- */

/* Every part as the oracle has it: triangles, edges, flatness, thin shell, box; tol for the
 * box (0 for metres: every coordinate exact; a rounding of the mm scale for the OBJ). */
static void assert_parts(const jt_mesh *m, double tol)
{
    for (int i = 0; i < jt_mesh_part_count(m); i++) {
        const jt_mesh_part *p = jt_mesh_get_part(m, i);
        const oracle_part *o = oracle_find(p->name);
        assert_int_equal(p->triangles, o->triangles);
        assert_int_equal(p->degenerate, 0);
        assert_int_equal(p->open_edges, o->open);
        assert_int_equal(p->nonmanifold_edges, o->nonmanifold);
        assert_int_equal(p->misoriented_edges, 0);
        assert_int_equal(p->flat, o->flat);
        assert_int_equal(p->thin_shell, o->flat || o->open > 0);
        jt_vec3 lo, hi;
        to_heli(o->lo, o->hi, &lo, &hi);
        assert_vec(p->bbox_min, lo, tol);
        assert_vec(p->bbox_max, hi, tol);
        if (o->flat) {
            assert_true(p->thickness <= 1e-12);
        }
    }
}

static void test_formats_alike(void **state)
{
    (void)state;
    static const char *const files[] = {"heli.ac", "heli.obj", "heli.gltf"};
    static const char *const keys[] = {"axes: [aft, up, left]",
                                       "axes: [aft, up, left], units: mm",
                                       "axes: [aft, up, left]"};
    for (int f = 0; f < 3; f++) {
        warnings w = {0};
        jt_clear_case *c = load_model(files[f], keys[f], &w);
        const jt_mesh *m = jt_clear_case_helicopter(c);
        const jt_mesh_report *r = jt_mesh_get_report(m);
        assert_int_equal(r->parts, 250);
        assert_int_equal(r->triangles, model.triangles);
        assert_int_equal(r->triangles, 3682);
        assert_int_equal(r->ignored, model.lines); /* the antenna's two wires */
        assert_parts(m, f == 1 ? 1e-12 : 0.0);
        jt_vec3 lo, hi;
        to_heli(model.lo, model.hi, &lo, &hi);
        assert_vec(r->bbox_min, lo, f == 1 ? 1e-12 : 0.0);
        assert_vec(r->bbox_max, hi, f == 1 ? 1e-12 : 0.0);
        /* 3 flat shells, 31 open parts: one warning each, no other than the non-manifold 10 */
        assert_int_equal(w.thin, 34);
        assert_int_equal(w.reflection, 0);
        assert_int_equal(w.other, 10);
        jt_clear_case_destroy(c);
    }
}

/* ---- patterns ---- */

typedef struct pattern_set {
    const char *yaml;
    const char *const *inc, *const *exc;
    int ni, ne, selected, thin;
} pattern_set;

static const char *const set_a_exc[] = {"shadow",       "*_disc",  "pilot_*",
                                        "instrument_*", "light_*", "glass_*"};
static const char *const set_b_inc[] = {"fuselage", "tail*", "skid_*",         "blade_?",
                                        "hub",      "antenna_*", "main_rotor_disc"};
static const char *const set_b_exc[] = {"tail_rotor_disc"};

static const pattern_set sets[] = {
    {"exclude: [shadow, \"*_disc\", \"pilot_*\", \"instrument_*\", \"light_*\", \"glass_*\"]",
     NULL, set_a_exc, 0, 6, 65, 11},
    {"include: [fuselage, \"tail*\", \"skid_*\", \"blade_?\", hub, \"antenna_*\", "
     "main_rotor_disc], exclude: [tail_rotor_disc]",
     set_b_inc, set_b_exc, 7, 1, 16, 7},
};

/* The selected parts and nothing else, each whole; one thin-shell warning per selected thin
 * part; the box of the selected parts. */
static void assert_selection(const jt_mesh *m, const pattern_set *s, const warnings *w,
                             double tol)
{
    int want = 0, thin = 0, tri = 0;
    jt_vec3 lo = {INFINITY, INFINITY, INFINITY}, hi = {-INFINITY, -INFINITY, -INFINITY};
    for (int i = 0; i < model.n; i++) {
        const oracle_part *o = &model.part[i];
        if (oracle_selects(o->name, s->inc, s->ni, s->exc, s->ne)) {
            jt_vec3 plo, phi;
            to_heli(o->lo, o->hi, &plo, &phi);
            lo = (jt_vec3){fmin(lo.x, plo.x), fmin(lo.y, plo.y), fmin(lo.z, plo.z)};
            hi = (jt_vec3){fmax(hi.x, phi.x), fmax(hi.y, phi.y), fmax(hi.z, phi.z)};
            want++;
            thin += o->flat || o->open > 0;
            tri += o->triangles;
        }
    }
    assert_int_equal(want, s->selected);
    assert_int_equal(thin, s->thin);
    assert_int_equal(jt_mesh_part_count(m), want);
    assert_int_equal(jt_mesh_triangle_count(m), tri);
    for (int i = 0; i < jt_mesh_part_count(m); i++) {
        assert_true(oracle_selects(jt_mesh_get_part(m, i)->name, s->inc, s->ni, s->exc, s->ne));
    }
    assert_parts(m, tol);
    assert_vec(jt_mesh_get_report(m)->bbox_min, lo, tol);
    assert_vec(jt_mesh_get_report(m)->bbox_max, hi, tol);
    assert_int_equal(w->thin, thin);
    for (int k = 0; k < w->thin; k++) {
        const oracle_part *o = oracle_find(w->thin_parts[k]);
        assert_true(o->flat || o->open > 0);
    }
}

static void test_patterns(void **state)
{
    (void)state;
    static const char *const files[] = {"heli.ac", "heli.obj", "heli.gltf"};
    for (int f = 0; f < 3; f++) {
        for (size_t k = 0; k < sizeof sets / sizeof sets[0]; k++) {
            char keys[600];
            snprintf(keys, sizeof keys, "axes: [aft, up, left], %s%s", f == 1 ? "units: mm, " : "",
                     sets[k].yaml);
            warnings w = {0};
            jt_clear_case *c = load_model(files[f], keys, &w);
            assert_selection(jt_clear_case_helicopter(c), &sets[k], &w, f == 1 ? 1e-12 : 0.0);
            jt_clear_case_destroy(c);
        }
    }
}

/* A named entry's parts are "name/part"; the patterns still match the file's names. */
static void test_patterns_named_entry(void **state)
{
    (void)state;
    warnings w = {0};
    jt_clear_case *c = load_model("heli.ac", "name: bo, axes: [aft, up, left], include: "
                                  "[\"blade_*\", hub]", &w);
    const jt_mesh *m = jt_clear_case_helicopter(c);
    assert_int_equal(jt_mesh_part_count(m), 5);
    for (int i = 0; i < 5; i++) {
        const char *name = jt_mesh_get_part(m, i)->name;
        assert_int_equal(strncmp(name, "bo/", 3), 0);
        assert_int_equal(jt_mesh_get_part(m, i)->triangles, oracle_find(name + 3)->triangles);
    }
    /* the facets keep their numbers in the file: the first blade's first is the file's */
    assert_true(jt_mesh_triangle_facet(m, 0) > 0);
    jt_clear_case_destroy(c);
}

/* ---- distances on the model ---- */

static jt_mesh *probe_box(double h)
{
    double v[24];
    for (int k = 0; k < 8; k++) {
        v[3 * k] = k & 1 ? h : -h;
        v[3 * k + 1] = k & 2 ? h : -h;
        v[3 * k + 2] = k & 4 ? h : -h;
    }
    static const int t[36] = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                              2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
    jt_mesh *m = NULL;
    jt_error err = {0};
    assert_int_equal(jt_mesh_from_arrays(v, 8, t, 12, NULL, NULL, 1, NULL, &m, &err), JT_OK);
    return m;
}

static void triangle_of(const jt_mesh *m, int i, jt_vec3 t[3])
{
    const int *tri = jt_mesh_triangles(m);
    for (int k = 0; k < 3; k++) {
        t[k] = jt_mesh_vertex(m, tri[3 * i + k]);
    }
}

/* The minimum over every triangle pair, B placed by pose. */
static double brute_distance(const jt_mesh *a, const jt_mesh *b, const jt_pose *pose)
{
    double best = INFINITY;
    for (int j = 0; j < jt_mesh_triangle_count(b); j++) {
        jt_vec3 tb[3], tbp[3];
        triangle_of(b, j, tb);
        jt_tri_transform(pose->rot, pose->pos, tb, tbp);
        for (int i = 0; i < jt_mesh_triangle_count(a); i++) {
            jt_vec3 ta[3];
            triangle_of(a, i, ta);
            best = fmin(best, jt_tri_tri_distance(ta, tbp).dist);
        }
    }
    return best;
}

/* Random poses about the selected model: the query equals the brute-force minimum; a pose
 * whose probe lies inside a part is inside a closed, not thin, part. */
static void random_poses(const jt_mesh *h, const jt_mesh *probe, uint64_t *rng, int n)
{
    const jt_mesh_report *r = jt_mesh_get_report(h);
    for (int k = 0; k < n; k++) {
        jt_vec3 pos;
        double *p = &pos.x;
        const double *lo = &r->bbox_min.x, *hi = &r->bbox_max.x;
        for (int i = 0; i < 3; i++) {
            p[i] = lo[i] - 0.5 + (hi[i] - lo[i] + 1.0) * jt_test_uniform(rng);
        }
        jt_quat q = jt_quat_from_euler321(6.3 * jt_test_uniform(rng), 3 * jt_test_uniform(rng),
                                          6.3 * jt_test_uniform(rng));
        jt_pose pose = jt_pose_make(pos, q);
        jt_clear_result res;
        jt_error err = {0};
        assert_int_equal(jt_clear_query(h, probe, &pose, NULL, &res, &err), JT_OK);
        double brute = brute_distance(h, probe, &pose);
        if (res.contained) {
            const jt_mesh_part *holder = jt_mesh_get_part(h, res.part_a);
            assert_true(brute > 0);
            assert_false(holder->thin_shell);
            assert_true(jt_mesh_point_inside(h, res.part_a, res.point_a));
        } else {
            assert_close(res.distance, brute, 1e-9);
        }
    }
}

static void test_distances(void **state)
{
    (void)state;
    const oracle_part *disc = oracle_find("main_rotor_disc"), *hub = oracle_find("hub");
    assert_int_equal(disc->flat, 1);
    assert_true(disc->lo[1] == disc->hi[1]);
    jt_mesh *probe = probe_box(0.1);
    uint64_t rng = 24;
    for (size_t k = 0; k < sizeof sets / sizeof sets[0]; k++) {
        char keys[600];
        snprintf(keys, sizeof keys, "axes: [aft, up, left], %s", sets[k].yaml);
        warnings w = {0};
        jt_clear_case *c = load_model("heli.gltf", keys, &w);
        const jt_mesh *h = jt_clear_case_helicopter(c);
        /* the probe's lower face 0.25 m above the rotor disc's plane, over its centre: the
         * disc where it is selected (set b), else the hub's top face below it */
        jt_pose pose = jt_pose_make((jt_vec3){0, 0, -disc->hi[1] - 0.25 - 0.1},
                                    jt_quat_identity());
        jt_clear_result res;
        jt_error err = {0};
        assert_int_equal(jt_clear_query(h, probe, &pose, NULL, &res, &err), JT_OK);
        double want = k == 1 ? 0.25 : disc->hi[1] + 0.25 - hub->hi[1];
        assert_close(res.distance, want, 1e-12);
        assert_close(brute_distance(h, probe, &pose), want, 1e-12);
        assert_string_equal(jt_mesh_get_part(h, res.part_a)->name,
                            k == 1 ? "main_rotor_disc" : "hub");
        random_poses(h, probe, &rng, 25);
        jt_clear_case_destroy(c);
    }
    jt_mesh_destroy(probe);
}

/* ---- thin shells hold nothing ---- */

/* A closed box 2 x 2 x t: flat below 1e-6 of its size, a solid above. */
static jt_mesh *slab(double t)
{
    double v[24];
    for (int k = 0; k < 8; k++) {
        v[3 * k] = k & 1 ? 1 : -1;
        v[3 * k + 1] = k & 2 ? 1 : -1;
        v[3 * k + 2] = k & 4 ? t / 2 : -t / 2;
    }
    static const int tri[36] = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                                2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
    jt_mesh *m = NULL;
    jt_error err = {0};
    assert_int_equal(jt_mesh_from_arrays(v, 8, tri, 12, NULL, NULL, 1, NULL, &m, &err), JT_OK);
    return m;
}

static void test_thin_shells_contain_nothing(void **state)
{
    (void)state;
    jt_mesh *flat = slab(1e-7), *solid = slab(1e-4), *speck = probe_box(1e-8);
    const jt_mesh_part *pf = jt_mesh_get_part(flat, 0), *ps = jt_mesh_get_part(solid, 0);
    /* closed both: only flatness tells them apart */
    assert_int_equal(pf->open_edges, 0);
    assert_int_equal(ps->open_edges, 0);
    assert_true(pf->flat && pf->thin_shell);
    assert_false(ps->flat || ps->thin_shell);
    assert_close(pf->thickness, 1e-7, 1e-15);
    assert_close(ps->thickness, 1e-4, 1e-15);
    assert_false(jt_mesh_point_inside(flat, 0, (jt_vec3){0.3, 0.2, 0}));
    assert_true(jt_mesh_point_inside(solid, 0, (jt_vec3){0.3, 0.2, 0}));
    /* a speck of a store inside each, its surfaces clear of theirs */
    jt_pose pose = jt_pose_make((jt_vec3){0.3, 0.2, 0}, jt_quat_identity());
    jt_clear_result rf, rs;
    jt_error err = {0};
    assert_int_equal(jt_clear_query(flat, speck, &pose, NULL, &rf, &err), JT_OK);
    assert_int_equal(jt_clear_query(solid, speck, &pose, NULL, &rs, &err), JT_OK);
    assert_false(rf.contained || rf.colliding);
    assert_close(rf.distance, 0.5e-7 - 1e-8, 1e-15);
    assert_true(rs.contained && rs.colliding);
    jt_mesh_destroy(flat);
    jt_mesh_destroy(solid);
    jt_mesh_destroy(speck);
}

/* The model's open canopy over a probe in its would-be inside, and the flat disc through it:
 * never contained; the closed fuselage around one: contained. */
static void test_model_containment(void **state)
{
    (void)state;
    warnings w = {0};
    jt_clear_case *c = load_model("heli.ac", "axes: [aft, up, left]", &w);
    const jt_mesh *h = jt_clear_case_helicopter(c);
    jt_mesh *probe = probe_box(0.05);
    const oracle_part *fus = oracle_find("fuselage"), *disc = oracle_find("main_rotor_disc");
    struct {
        jt_vec3 at;
        bool contained;
        const char *part;
    } cases[] = {
        {{3.5, 0, -2.75}, false, "canopy"}, /* under the canopy, above the fuselage */
        {{0, 0, -0.5 * (fus->lo[1] + fus->hi[1])}, true, "fuselage"},
        {{-2.0, 1.0, -disc->hi[1]}, false, "main_rotor_disc"}, /* cut by the disc */
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        jt_pose pose = jt_pose_make(cases[k].at, jt_quat_identity());
        jt_clear_result r;
        jt_error err = {0};
        assert_int_equal(jt_clear_query(h, probe, &pose, NULL, &r, &err), JT_OK);
        assert_int_equal(r.contained, cases[k].contained);
        if (cases[k].contained) {
            assert_string_equal(jt_mesh_get_part(h, r.part_a)->name, cases[k].part);
        } else if (k == 2) {
            assert_true(r.colliding);
            assert_string_equal(jt_mesh_get_part(h, r.part_a)->name, cases[k].part);
        } else {
            assert_close(r.distance, brute_distance(h, probe, &pose), 1e-9);
            assert_true(r.distance > 0);
        }
    }
    jt_mesh_destroy(probe);
    jt_clear_case_destroy(c);
}

/* ---- mirrored meshes ---- */

/* A tetrahedron off every axis: volume 1 m3, products of inertia all non-zero; coordinates
 * exact in float. */
static const char tetra_obj[] = "o tetra\nv 0.25 0.75 -0.125\nv 1.25 0.75 -0.125\n"
                                "v 0.25 2.75 -0.125\nv 0.25 0.75 2.875\n"
                                "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

static jt_solid_props tetra_props(const jt_mesh *m)
{
    jt_solid_props p;
    jt_test_warnings w = {0};
    jt_sink sink = jt_test_warning_sink(&w);
    jt_error err = {0};
    assert_int_equal(jt_mesh_mass_props(m, 0, 1000, &sink, &p, &err), JT_OK);
    assert_int_equal(w.n, 0); /* not inside out: no flip */
    assert_int_equal(p.flipped_parts, 0);
    return p;
}

/* Mirrored in y: the same volume (positive: outward normals), the centroid's y and the products
 * with one y (Ixy, Iyz) negated, the rest and the principal moments kept. */
static void assert_mirrored(const jt_solid_props *a, const jt_solid_props *b)
{
    assert_close(a->volume, 1.0, 1e-12);
    assert_close(b->volume, a->volume, 1e-12);
    assert_vec(b->centroid, (jt_vec3){a->centroid.x, -a->centroid.y, a->centroid.z}, 1e-12);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            double sign = (i == 1) != (j == 1) ? -1 : 1;
            assert_close(b->inertia.m[i][j], sign * a->inertia.m[i][j], 1e-9);
        }
        assert_close(b->principal[i], a->principal[i], 1e-9);
    }
    assert_true(fabs(a->inertia.m[0][1]) > 1 && fabs(a->inertia.m[1][2]) > 1);
}

static void test_reflection(void **state)
{
    (void)state;
    char path[512];
    jt_test_tmpdir_path(path, sizeof path, "tetra.obj");
    jt_test_write_file(path, tetra_obj);
    jt_mesh_source src = {.path = path};
    jt_mesh *plain = NULL, *mirror = NULL;
    jt_error err = {0};
    assert_int_equal(jt_mesh_load_sources(&src, 1, NULL, &plain, &err), JT_OK);
    src.transform = true;
    src.frame_from_file = (jt_mat3){{{1, 0, 0}, {0, -1, 0}, {0, 0, 1}}};
    assert_int_equal(jt_mesh_load_sources(&src, 1, NULL, &mirror, &err), JT_OK);
    jt_solid_props a = tetra_props(plain), b = tetra_props(mirror);
    assert_mirrored(&a, &b);
    /* the same through a case entry: [forward, left, down] mirrors y, and is said once */
    jt_test_write_file(path, tetra_obj);
    warnings w = {0};
    jt_clear_case *c = load_case("mirror.yaml",
                                 "clearance:\n  helicopter:\n    - {file: tetra.obj, axes: "
                                 "[forward, left, down]}\n  store: {file: tetra.obj}\n",
                                 &w, &err);
    assert_non_null(c);
    assert_int_equal(w.reflection, 1);
    jt_solid_props d = tetra_props(jt_clear_case_helicopter(c));
    assert_mirrored(&a, &d);
    /* a frame neither a rotation nor a reflection is the library's refusal */
    src.frame_from_file = (jt_mat3){{{1, 0, 0}, {0, 1, 0}, {0, 1, 0}}};
    jt_mesh *bad = NULL;
    assert_int_equal(jt_mesh_load_sources(&src, 1, NULL, &bad, &err), JT_ERR_INPUT);
    assert_non_null(strstr(err.message, "neither a rotation nor a reflection"));
    jt_clear_case_destroy(c);
    jt_mesh_destroy(plain);
    jt_mesh_destroy(mirror);
}

/* ---- the entries' refusals ---- */

typedef struct bad_entry {
    const char *keys;
    int column; /* of the value at fault, in "    - {file: model/heli.ac, " + keys */
    const char *field, *words[2];
} bad_entry;

static void test_entry_errors(void **state)
{
    (void)state;
    static const bad_entry bad[] = {
        {"include: [fuselage, \"rotr*\"]", 49, "clearance.helicopter[0].include[1]",
         {"model/heli.ac: the pattern 'rotr*' matches none of the file's parts",
          "'fuselage', 'tailboom'"}},
        {"include: [\"light_*\"], exclude: [\"light_*\"]", 39,
         "clearance.helicopter[0].include[0]",
         {"'light_*' matches only parts that an exclude pattern leaves out", NULL}},
        {"exclude: [shadow, \"pilots_*\"]", 47, "clearance.helicopter[0].exclude[1]",
         {"the pattern 'pilots_*' matches none", NULL}},
        {"exclude: [\"*\"]", 38, "clearance.helicopter[0].exclude",
         {"the patterns leave none of the file's parts", NULL}},
        {"include: []", 38, "clearance.helicopter[0].include",
         {"expected a list of part-name patterns", "leave the key out"}},
        {"include: fuselage", 38, "clearance.helicopter[0].include",
         {"expected a list of part-name patterns", NULL}},
        {"axes: [aft, up, aft]", 45, "clearance.helicopter[0].axes[2]",
         {"file z ('aft') lies along x ('aft')", NULL}},
        {"axes: [aft, up, sideways]", 45, "clearance.helicopter[0].axes[2]",
         {"expected one of forward, aft", "'sideways'"}},
        {"attitude: [0, 0, 90 deg], axes: [aft, up, left]", 61, "clearance.helicopter[0].axes",
         {"give attitude", "or axes"}},
        {"axes: {matrix: [[1, 0, 0], [0, 1, 0], [0, 0.5, 1]]}", 35,
         "clearance.helicopter[0].axes", {"not orthonormal", NULL}},
        {"units: kg", 36, "clearance.helicopter[0].units",
         {"expected the name of the file's length unit", "found 'kg'"}},
        {"units: 2 mm", 36, "clearance.helicopter[0].units", {"found '2 mm'", NULL}},
        {"scale: 1 mm, units: mm", 49, "clearance.helicopter[0].units",
         {"give scale", "or units"}},
    };
    char probe[512];
    jt_test_tmpdir_path(probe, sizeof probe, "probe.obj");
    jt_test_write_file(probe, probe_obj);
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        char text[1024];
        snprintf(text, sizeof text, "clearance:\n  helicopter:\n    - {file: model/heli.ac, %s}\n"
                 "  store: {file: probe.obj}\n", bad[k].keys);
        warnings w = {0};
        jt_error err = {0};
        jt_clear_case *c = load_case("bad-entry.yaml", text, &w, &err);
        assert_null(c);
        jt_test_assert_error(err.status, &err, .status = JT_ERR_INPUT, .line = 3,
                             .column = bad[k].column, .field = bad[k].field,
                             .message = {bad[k].words[0], bad[k].words[1]});
        assert_non_null(strstr(err.path, "bad-entry.yaml"));
    }
}

/* ---- jettison mesh info ---- */

static int count_of(const char *text, const char *piece)
{
    int n = 0;
    for (const char *at = strstr(text, piece); at != NULL; at = strstr(at + 1, piece)) {
        n++;
    }
    return n;
}

static void test_mesh_info_parts(void **state)
{
    (void)state;
    char ac[600], obj[600], want[200];
    snprintf(ac, sizeof ac, "%s/heli.ac", model_dir);
    snprintf(obj, sizeof obj, "%s/heli.obj", model_dir);
    jt_test_output r = jt_test_cli("mesh", "info", ac, NULL);
    assert_int_equal(r.code, 0);
    assert_int_equal(count_of(r.out, "  thin shell: part "), 34);
    assert_int_equal(count_of(r.out, "is flat (its vertices within 0 m of a plane)"), 3);
    assert_non_null(strstr(r.out, "thin shell: part canopy is open (14 open edges)"));
    jt_test_output_free(&r);

    r = jt_test_cli("mesh", "info", obj, "--scale", "mm", "--exclude", "shadow", "--exclude",
                    "*_disc", "--exclude", "pilot_*", "--exclude", "instrument_*", "--exclude",
                    "light_*", "--exclude", "glass_*", NULL);
    assert_int_equal(r.code, 0);
    int tri = 0;
    for (int i = 0; i < model.n; i++) {
        tri += oracle_selects(model.part[i].name, NULL, 0, set_a_exc, 6) ? model.part[i].triangles
                                                                        : 0;
    }
    snprintf(want, sizeof want, "selected: 65 of 250 parts, %d triangles", tri);
    assert_non_null(strstr(r.out, want));
    assert_int_equal(count_of(r.out, ": selected (no include patterns)"), 65);
    assert_int_equal(count_of(r.out, ": left out by exclude 'instrument_*'"), 120);
    assert_non_null(strstr(r.out, "part shadow: 2 triangles, 0 degenerate dropped, 4 open, 0 "
                                  "non-manifold, 0 misoriented edges (not closed), flat: left "
                                  "out by exclude 'shadow'"));
    jt_test_output_free(&r);

    r = jt_test_cli("mesh", "info", ac, "--json", "--include", "blade_?", "--include", "hub",
                    NULL);
    assert_int_equal(r.code, 0);
    assert_int_equal(count_of(r.out, "\"selected\": true"), 5);
    assert_int_equal(count_of(r.out, "\"selected\": false"), 245);
    assert_int_equal(count_of(r.out, "\"include\": \"blade_?\""), 4);
    assert_close(jt_test_json_number(r.out, "selected_parts"), 5, 0);
    assert_close(jt_test_json_number(r.out, "selected_triangles"), 5 * 12, 0);
    jt_test_output_free(&r);

    r = jt_test_cli("mesh", "info", ac, "--include", "fus*", "--include", "rotr*", NULL);
    assert_int_equal(r.code, 2);
    assert_non_null(strstr(r.err, "--include: the pattern 'rotr*' matches none of the file's "
                                  "parts"));
    assert_string_equal(r.out, "");
    jt_test_output_free(&r);
}

/* Three numbers after `key` in text from `at` on: "key": [x, y, z]. */
static jt_vec3 json_vec(const char *at, const char *key)
{
    char pattern[64];
    snprintf(pattern, sizeof pattern, "\"%s\": [", key);
    const char *p = strstr(at, pattern);
    jt_vec3 v = {NAN, NAN, NAN};
    if (p == NULL || sscanf(p + strlen(pattern), "%lf, %lf, %lf", &v.x, &v.y, &v.z) != 3) {
        fail_msg("no %s after %.60s", key, at);
    }
    return v;
}

/* `mesh info --axes --units` with patterns and a mass gives the numbers a case's entry with the
 * same axes:, units:, include: and exclude: gives: the same code reads both (jt_mesh_entry_frame),
 * so the part boxes, the selection and the mass properties agree to the last digit printed
 * (17 significant), in helicopter axes, for a rotation (the simulator's [aft, up, left]) and for
 * a reflection ([aft, up, right], warned of by both). */
static void check_info_against_case(const char *axes_words, const char *axes_yaml, bool mirror)
{
    char obj[600], keys[400];
    snprintf(obj, sizeof obj, "%s/heli.obj", model_dir);
    snprintf(keys, sizeof keys, "units: mm, axes: %s, include: [fuselage, tailboom, \"skid_*\"], "
             "exclude: [skid_right]", axes_yaml);
    warnings w = {0};
    jt_clear_case *c = load_model("heli.obj", keys, &w);
    assert_int_equal(w.reflection, mirror ? 1 : 0);
    const jt_mesh *m = jt_clear_case_helicopter(c);
    jt_test_output r = jt_test_cli("mesh", "info", obj, "--json", "--units", "mm", "--axes",
                                   axes_words, "--include", "fuselage", "--include", "tailboom",
                                   "--include", "skid_*", "--exclude", "skid_right", "--mass",
                                   "1000", NULL);
    assert_int_equal(r.code, 0);
    assert_int_equal(strstr(r.err, "the axes are a reflection") != NULL, mirror);
    assert_int_equal(jt_mesh_part_count(m), (int)jt_test_json_number(r.out, "selected_parts"));
    for (int i = 0; i < jt_mesh_part_count(m); i++) {
        const jt_mesh_part *p = jt_mesh_get_part(m, i);
        char name[160];
        snprintf(name, sizeof name, "\"name\": \"%s\"", p->name);
        const char *at = strstr(r.out, name);
        assert_non_null(at);
        assert_vec(json_vec(at, "bbox_min"), p->bbox_min, 0);
        assert_vec(json_vec(at, "bbox_max"), p->bbox_max, 0);
    }
    jt_solid_props sp;
    jt_error err = {0};
    assert_int_equal(jt_mesh_mass_props(m, 1000, 0, NULL, &sp, &err), JT_OK);
    assert_close(jt_test_json_number(r.out, "volume"), sp.volume, 0);
    assert_vec(json_vec(r.out, "centroid"), sp.centroid, 0);
    const char *inertia = strstr(r.out, "\"inertia\": ");
    double t[3][3];
    assert_non_null(inertia);
    const char *rows = "[[%lf, %lf, %lf], [%lf, %lf, %lf], [%lf, %lf, %lf]]";
    assert_int_equal(sscanf(inertia + strlen("\"inertia\": "), rows, &t[0][0], &t[0][1],
                            &t[0][2], &t[1][0], &t[1][1], &t[1][2], &t[2][0], &t[2][1], &t[2][2]),
                     9);
    for (int i = 0; i < 9; i++) {
        assert_close(t[i / 3][i % 3], sp.inertia.m[i / 3][i % 3], 0);
    }
    assert_true(sp.volume > 0 && jt_test_json_number(r.out, "scale") == 0.001);
    jt_test_output_free(&r);
    jt_clear_case_destroy(c);
}

static void test_mesh_info_axes_as_the_case(void **state)
{
    (void)state;
    check_info_against_case("aft,up,left", "[aft, up, left]", false);
    check_info_against_case("[aft, up, right]", "[aft, up, right]", true);
    char ac[600];
    snprintf(ac, sizeof ac, "%s/heli.ac", model_dir);
    /* the same refusals as the case's, said of the option (exit 2) */
    static const char *const bad[][3] = {
        {"--axes", "aft,up,starboard", "--axes: expected one of forward, aft, right, left, down, "
                                       "up, found 'starboard'"},
        {"--axes", "aft,aft,up", "--axes: file y ('aft') lies along x ('aft')"},
        {"--axes", "aft,up", "--axes: expected three words (where file x, y, z point)"},
        {"--axes", "1,0,0", "--axes: expected where the file's x, y, z point, three of"},
        {"--units", "kg", "--units: expected the name of the file's length unit (mm, cm, m, in, "
                          "ft), found 'kg'"}};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        jt_test_output r = jt_test_cli("mesh", "info", ac, bad[i][0], bad[i][1], NULL);
        assert_int_equal(r.code, 2);
        if (strstr(r.err, bad[i][2]) == NULL) {
            fail_msg("%s %s: %s", bad[i][0], bad[i][1], r.err);
        }
        assert_string_equal(r.out, "");
        jt_test_output_free(&r);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_formats_alike),
        cmocka_unit_test(test_patterns),
        cmocka_unit_test(test_patterns_named_entry),
        cmocka_unit_test(test_distances),
        cmocka_unit_test(test_thin_shells_contain_nothing),
        cmocka_unit_test(test_model_containment),
        cmocka_unit_test(test_reflection),
        cmocka_unit_test(test_entry_errors),
        cmocka_unit_test(test_mesh_info_parts),
        cmocka_unit_test(test_mesh_info_axes_as_the_case),
    };
    return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
