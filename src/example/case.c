/* The example case folder (`jettison example DIR`, docs/example.md): everything a first
 * `jettison run` needs, made by the program itself. The meshes come from the example geometry,
 * the tank's polar from Jorgensen's estimate of the same shape (built in process, as
 * `jettison estimate store` + `jettison polar build --samples` would), the helicopter data set
 * from the copy of data/helicopters/puma.yaml compiled into the library (CMakeLists.txt), and
 * case.yaml is written here with the tank's computed mass properties. */
#include "jettison/estimate.h"
#include "jettison/example.h"
#include "jettison/panel.h"
#include "jettison/polar.h"

#include "core/util.h"

#include <dirent.h>
#include <stdlib.h>
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

/* generated at configure time from data/helicopters/puma.yaml (CMakeLists.txt) */
extern const unsigned char jt_puma_yaml[];
extern const size_t jt_puma_yaml_size;

/* C_A0 of a smooth, pointed drop tank on its cross-section: docs/estimate.md gives 0.1-0.3 for
 * drop tanks (skin friction, forebody and base drag); a pointed tail has little base drag. */
#define TANK_CA0 0.15

/* The helicopter's parts in jt_example_helicopter's order (include/jettison/example.h): each
 * is written as meshes/<name>.stl and named so in the clearance section. */
static const char *const heli_parts[] = {
    "fuselage",   "engine_pylon", "tail_boom_end", "horizontal_stabiliser", "fin", "landing_gear",
    "side_pylon", "main_rotor",   "tail_rotor"};
enum { N_HELI_PARTS = sizeof heli_parts / sizeof heli_parts[0] };
/* with both side pylons */
static const char *const heli_parts_both[] = {
    "fuselage",         "engine_pylon",    "tail_boom_end", "horizontal_stabiliser",
    "fin",              "landing_gear",    "side_pylon_right", "side_pylon_left",
    "main_rotor",       "tail_rotor"};
enum { N_HELI_PARTS_BOTH = sizeof heli_parts_both / sizeof heli_parts_both[0] };

/* The tank hangs a few degrees nose up, as tanks are often hung (docs/example.md). */
#define MOUNT_PITCH_DEG 3.0

/* Where the case's tanks hang (the full tank's c.g., helicopter axes): the base case releases
 * the tank at `mount`; with both sides the series of the left tank move it to `left`, and the
 * tank not released stays on its pylon (helicopter.stores, and a part of the clearance). */
typedef struct layout {
    jt_example_side side;
    jt_vec3 mount, left;
} layout;

static layout layout_of(jt_example_side side)
{
    const double th = MOUNT_PITCH_DEG * JT_DEG;
    layout l = {.side = side, .left = jt_example_mount_position_left(th)};
    l.mount = side == JT_EXAMPLE_LEFT ? l.left : jt_example_mount_position_pitched(th);
    return l;
}

/* The side the base case releases from, as the comments say it. */
static const char *side_word(const layout *l)
{
    return l->side == JT_EXAMPLE_LEFT ? "left" : "right";
}

static bool folder_is_empty(const char *dir)
{
    DIR *d = opendir(dir);
    if (d == NULL) {
        return false;
    }
    bool empty = true;
    for (struct dirent *e = readdir(d); e != NULL && empty; e = readdir(d)) {
        empty = strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0;
    }
    closedir(d);
    return empty;
}

static jt_status make_folder(const char *dir, jt_error *err)
{
    if (mkdir(dir, 0777) == 0 || (errno == EEXIST && jt_path_is_dir(dir))) {
        return JT_OK;
    }
    return jt_fail(err, JT_ERR_IO, dir, 0, "", "cannot create the folder: %s", strerror(errno));
}

/* The folder must be new or empty: the example writes a dozen files and should not mix them
 * into someone's work by accident. */
static jt_status prepare_folder(const char *dir, bool force, jt_error *err)
{
    if (jt_path_is_dir(dir) && !force && !folder_is_empty(dir)) {
        return jt_fail(err, JT_ERR_INPUT, dir, 0, "",
                       "the folder is not empty: expected a new "
                       "or empty folder (--force writes the example's files over what is there)");
    }
    jt_status st = make_folder(dir, err);
    char meshes[512];
    if (st == JT_OK && !jt_pathf(meshes, sizeof meshes, "%s/meshes", dir)) {
        st = jt_fail(err, JT_ERR_INPUT, dir, 0, "", "folder name too long");
    }
    return st == JT_OK ? make_folder(meshes, err) : st;
}

/* The polar of samples s (when st is JT_OK), saved to path; s is destroyed. */
static jt_status save_polar(jt_samples *s, jt_status st, const jt_polar_opts *po,
                            const jt_polar_meta *meta, const char *path, jt_error *err)
{
    jt_polar *p = NULL;
    st = st == JT_OK ? jt_polar_build(s, po, meta, &p, err) : st;
    st = st == JT_OK ? jt_polar_save(p, path, err) : st;
    jt_polar_destroy(p);
    jt_samples_destroy(s);
    return st;
}

/* ---- the tank's polar ---- */

/* Jorgensen's coefficients of the tank's exact shape (not the faceted mesh) about the full
 * tank's c.g., the store axes' origin, pushed as samples on a step_deg sphere grid. */
static jt_status tank_samples(const jt_example_tank_props *tp, double step_deg, jt_samples *s,
                              jt_error *err)
{
    jt_body_shape shape = {.length = tp->length,
                           .diameter = JT_EXAMPLE_TANK_DIAMETER,
                           .nose_length = JT_EXAMPLE_TANK_NOSE,
                           .nose_shape = JT_END_OGIVE,
                           .tail_length = JT_EXAMPLE_TANK_TAIL,
                           .tail_shape = JT_END_OGIVE,
                           .base_diameter = 0};
    jt_store_estimate e = jt_store_estimate_default();
    e.ca0 = TANK_CA0;
    e.regime = JT_CDN_SUBCRITICAL; /* why: docs/example.md, "The tank's polar" */
    e.moment_x = tp->nose_x_store; /* the origin is nose_x_store behind the nose tip */
    double(*dirs)[2] = NULL, (*c)[6] = NULL;
    int n = 0;
    jt_status st = jt_body_props_from_shape(&shape, &e.body, err);
    st = st == JT_OK ? jt_estimate_sphere_grid(step_deg, &dirs, &n, err) : st;
    if (st == JT_OK && (c = malloc((size_t)n * sizeof *c)) == NULL) {
        st = jt_fail(err, JT_ERR_NOMEM, "", 0, "", "out of memory");
    }
    st = st == JT_OK ? jt_estimate_store_samples(&e, (const double(*)[2])dirs, n, c, err) : st;
    for (int i = 0; st == JT_OK && i < n; i++) {
        jt_sample v = {.alpha_deg = dirs[i][0], .beta_deg = dirs[i][1], .converged = true};
        snprintf(v.name, sizeof v.name, "jorgensen:%d", i + 1);
        memcpy(v.c, c[i], sizeof v.c);
        st = jt_samples_push(s, &v, err);
    }
    free(dirs);
    free(c);
    return st;
}

static jt_status write_polar(const char *path, const jt_example_tank_props *tp, double step_deg,
                             jt_error *err)
{
    jt_samples *s = NULL;
    jt_status st = jt_samples_create(JT_KIND_AERO, &s, err);
    st = st == JT_OK ? tank_samples(tp, step_deg, s, err) : st;
    /* rbf (thin plate): interpolates the smooth estimate well in a fraction of kriging's time
       (its hyperparameter search is not needed for data without noise) */
    jt_polar_opts po = jt_polar_opts_default();
    po.interp.method = JT_INTERP_RBF;
    const double d = JT_EXAMPLE_TANK_DIAMETER;
    char text[256];
    snprintf(text, sizeof text,
             "# jettison example: Jorgensen's estimate of the example tank (C_A0 %g, C_dn "
             "subcritical 1.2) on a %g deg grid, rbf\n",
             TANK_CA0, step_deg);
    jt_polar_meta meta = {.name = "tank",
                          .area = 0.25 * acos(-1.0) * d * d,
                          .length = tp->length,
                          .store_from_cfd = jt_mat3_identity(),
                          .config_text = text,
                          .config_path = ""};
    return save_polar(s, st, &po, &meta, path, err);
}

/* ---- the fuselage's difference vector at the mount ---- */

/* The fuselage alone, coarse (about 3.7k panels: the dense LU takes seconds; the flow 1.5 m
 * from the surface does not need the clearance mesh's 163k facets), for the panel method: built
 * once for every mount. */
static jt_status fuselage_panels(jt_panel **out, jt_error *err)
{
    jt_example_opts go = jt_example_opts_default();
    go.resolution = 0.15;
    jt_mesh *m = NULL;
    const int fuselage = 0; /* heli_parts[0] */
    jt_panel_opts po = jt_panel_opts_default();
    po.parts = &fuselage;
    po.n_parts = 1;
    jt_status st = jt_example_helicopter(&go, &m, err);
    st = st == JT_OK ? jt_panel_build(m, &po, out, err) : st;
    jt_mesh_destroy(m);
    return st;
}

/* The fuselage's difference vector at the store's c.g. on the mount by the panel method, every
 * step_deg; built into a difference-vector polar. */
static jt_status dv_samples(const jt_panel *p, jt_vec3 mount, double step_deg, jt_samples *s,
                            jt_error *err)
{
    double(*dirs)[2] = NULL;
    int n = 0;
    jt_status st = jt_estimate_sphere_grid(step_deg, &dirs, &n, err);
    for (int i = 0; st == JT_OK && i < n; i++) {
        jt_vec3 dv;
        st = jt_panel_difference_vector(p, mount, dirs[i][0], dirs[i][1], &dv, err);
        jt_sample v = {.alpha_deg = dirs[i][0], .beta_deg = dirs[i][1], .converged = true,
                       .c = {dv.x, dv.y, dv.z}};
        snprintf(v.name, sizeof v.name, "panel:%d", i + 1);
        st = st == JT_OK ? jt_samples_push(s, &v, err) : st;
    }
    free(dirs);
    return st;
}

static jt_status write_dv_polar(const char *path, const jt_panel *p, jt_vec3 mount,
                                double step_deg, jt_error *err)
{
    jt_samples *s = NULL;
    jt_status st = jt_samples_create(JT_KIND_FLOW, &s, err);
    st = st == JT_OK ? dv_samples(p, mount, step_deg, s, err) : st;
    jt_polar_opts po = jt_polar_opts_default();
    po.interp.method = JT_INTERP_RBF;
    char text[256];
    snprintf(text, sizeof text,
             "# jettison example: the fuselage's difference vector at the mount [%g, %g, %g] m "
             "by the source panel method on a %g deg grid, rbf\n",
             mount.x, mount.y, mount.z, step_deg);
    jt_polar_meta meta = {.name = "mount", .area = 1, .length = 1,
                          .store_from_cfd = jt_mat3_identity(), .config_text = text,
                          .config_path = ""};
    return save_polar(s, st, &po, &meta, path, err);
}

/* ---- the helicopter data set ---- */

static jt_status write_puma(const char *path, jt_error *err)
{
    jt_atomic_file f;
    jt_status st = jt_atomic_open(&f, path, err);
    if (st != JT_OK) {
        return st;
    }
    if (fwrite(jt_puma_yaml, 1, jt_puma_yaml_size, f.fp) != jt_puma_yaml_size) {
        jt_atomic_abort(&f);
        return jt_fail(err, JT_ERR_IO, path, 0, "", "write failed: %s", strerror(errno));
    }
    return jt_atomic_commit(&f, err);
}

/* ---- camera.yaml: a camera on the airframe filming the tank fall away (jettison render) ---- */

/* %s: the series and this file's name, a line for the case with both tanks, then the y of the
 * position and of look_at (the left tank's are the right's mirrored) */
static const char CAMERA_YAML[] =
    "# A camera fixed on the helicopter, for\n"
    "#   jettison render results --series %s --state 40 --camera %s\n"
    "#       [--times 0,0.25,0.5,0.75,1.0] [--background frame.png]\n"
    "# Keys, the projection and matching a flight-test photograph: docs/render.md; the camera's\n"
    "# axes: docs/frames.md, \"Camera\". A pod under the nose, inboard of and ahead of the tank,\n"
    "# filming aft and outboard at the pylon and the space below it.\n%s"
    "position: [4.2 m, %s m, 0.9 m]     # helicopter axes from the c.g.: x forward, y right, z down\n"
    "look_at: [0.3 m, %s m, 1.9 m]     # below the mount: where the tank falls\n"
    "roll: 0 deg                         # about the line of sight; 0: the image's top is up\n"
    "fov: 80 deg                         # horizontal\n"
    "width: 1280                         # the image the lens was calibrated at, pixels\n"
    "height: 720\n"
    "# distortion: {k1: -0.12, k2: 0.02} # radial, on normalised coordinates (OpenCV's k1, k2)\n";

/* The camera on the tank's side (left: the right's mirrored); with both tanks, which one
 * this file films (camera.yaml the right, camera-left.yaml the left). */
static jt_status write_camera(const char *path, const layout *l, bool left_of_both,
                              jt_error *err)
{
    jt_atomic_file f;
    jt_status st = jt_atomic_open(&f, path, err);
    if (st != JT_OK) {
        return st;
    }
    const bool both = l->side == JT_EXAMPLE_BOTH;
    const bool left = l->side == JT_EXAMPLE_LEFT || left_of_both;
    const char *note = !both         ? ""
                       : left_of_both ? "# The left tank's (series *-left); camera.yaml films the "
                                        "right tank's.\n"
                                      : "# The right tank's; camera-left.yaml films the left "
                                        "tank's (series *-left).\n";
    if (fprintf(f.fp, CAMERA_YAML,
                !both ? "part-full" : left_of_both ? "part-full-left" : "part-full-right",
                left_of_both ? "camera-left.yaml" : "camera.yaml", note,
                left ? "-1.2" : "1.2", left ? "-1.45" : "1.45") < 0) {
        jt_atomic_abort(&f);
        return jt_fail(err, JT_ERR_IO, path, 0, "", "write failed: %s", strerror(errno));
    }
    return jt_atomic_commit(&f, err);
}

/* ---- case.yaml ---- */

/* The header's lines on where the tank hangs, and on the difference vectors' files. */
static const char *const WHERE_ONE =
    "# %.1f m x %.1f m fuel tank from its %s side pylon, over an envelope of flight\n"
    "# states, part-full and empty. Everything this file names is in this folder:\n";
static const char *const WHERE_BOTH =
    "# %.1f m x %.1f m fuel tank from either side pylon while the other tank stays on,\n"
    "# over an envelope of flight states: a series for each tank, part-full and empty\n"
    "# (both tanks alike). Everything this file names is in this folder:\n";
static const char *const DV_ONE =
    "#   mount.h5       the fuselage's difference vector at the mount: a source panel method\n"
    "#                  on the fuselage (docs/estimate-panel.md)\n";
static const char *const DV_BOTH =
    "#   mount-right.h5, mount-left.h5   the fuselage's difference vector at each mount: a\n"
    "#                  source panel method on the fuselage (docs/estimate-panel.md)\n";

static void put_header(FILE *fp, const jt_example_tank_props *tp, const layout *l)
{
    const bool both = l->side == JT_EXAMPLE_BOTH;
    fputs("# The example case, written by `jettison example` (docs/example.md): a Puma-class\n"
          "# helicopter (puma.yaml, the program's copy of data/helicopters/puma.yaml) drops a\n",
          fp);
    if (both) {
        fprintf(fp, WHERE_BOTH, tp->length, JT_EXAMPLE_TANK_DIAMETER);
    } else {
        fprintf(fp, WHERE_ONE, tp->length, JT_EXAMPLE_TANK_DIAMETER, side_word(l));
    }
    fprintf(fp,
            "#   meshes/*.stl   the helicopter's parts (helicopter axes) and the tank (store "
            "axes),\n"
            "#                  generated (docs/example-geometry.md)\n"
            "#   tank.h5        the tank's polar: Jorgensen's estimate of its shape, about the "
            "full\n"
            "#                  tank's c.g. (docs/estimate.md)\n"
            "%s"
            "# Run it:  jettison plan case.yaml   then   jettison run case.yaml\n"
            "# Keys: docs/flight-mechanics.md, docs/clearance.md, docs/envelope.md. Frames\n"
            "# (docs/frames.md): helicopter axes x forward, y right, z down, metres from its c.g.\n"
            "helicopter:\n"
            "  data: puma.yaml\n",
            both ? DV_BOTH : DV_ONE);
}

static void put_inertia(FILE *fp, const jt_example_mass *m)
{
    fprintf(fp, "{ixx: %.4f kg m2, iyy: %.4f kg m2, izz: %.4f kg m2}", m->inertia.m[0][0],
            m->inertia.m[1][1], m->inertia.m[2][2]);
}

/* The light springs of the part-full tank's rack: a push falling linearly from 1.5 kN to
 * 0.3 kN over a 50 mm stroke at each of two feet on the tank's top. */
static const char *const SPRINGS =
    "    ejectors:                     # two light springs on the tank's top, 1.5 kN easing to\n"
    "                                  # 0.3 kN over their 50 mm, along the rack's axis (down)\n"
    "      - {point: [0.4 m, 0 m, -0.25 m], axis: [0, 0, 1], stroke: 50 mm,\n"
    "         force: {stroke: [0 mm, 50 mm], force: [1.5 kN, 0.3 kN]}}\n"
    "      - {point: [-0.4 m, 0 m, -0.25 m], axis: [0, 0, 1], stroke: 50 mm,\n"
    "         force: {stroke: [0 mm, 50 mm], force: [1.5 kN, 0.3 kN]}}\n";

/* m with mass k m about cg' = cg: the parallel-axis shift of m's inertia to point p. */
static jt_mat3 inertia_about(const jt_example_mass *m, double k, jt_vec3 p)
{
    jt_vec3 d = jt_vec3_sub(m->cg, p);
    double dd = jt_vec3_dot(d, d), md = k * m->mass;
    jt_mat3 out;
    const double dv[3] = {d.x, d.y, d.z};
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            out.m[i][j] = k * m->inertia.m[i][j] + md * ((i == j ? dd : 0.0) - dv[i] * dv[j]);
        }
    }
    return out;
}

/* The part-full tank: the shell and half its fuel, the fuel taken as filling the whole volume
 * at half its density (a real half tank's fuel lies low, its c.g. lower: docs/example.md). */
static jt_example_mass part_full(const jt_example_tank_props *tp)
{
    const jt_example_mass *a = &tp->shell, *f = &tp->fuel;
    jt_example_mass m = {.mass = a->mass + 0.5 * f->mass};
    m.cg = jt_vec3_scale(jt_vec3_add(jt_vec3_scale(a->cg, a->mass),
                                     jt_vec3_scale(f->cg, 0.5 * f->mass)),
                         1.0 / m.mass);
    jt_mat3 ia = inertia_about(a, 1.0, m.cg), ifu = inertia_about(f, 0.5, m.cg);
    for (int i = 0; i < 9; i++) {
        m.inertia.m[i / 3][i % 3] = ia.m[i / 3][i % 3] + ifu.m[i / 3][i % 3];
    }
    return m;
}

/* The c.g. of a tank of mass m on the pitched mount (helicopter axes): the full tank's c.g.
 * (the store origin) is at mount, m's cg off it in store axes. */
static jt_vec3 cg_on_mount(jt_vec3 mount, const jt_example_mass *m)
{
    double th = MOUNT_PITCH_DEG * JT_DEG, c = cos(th), s = sin(th);
    jt_vec3 g = m->cg; /* nose up: x -> (c, 0, -s), z -> (s, 0, c) */
    return jt_vec3_make(mount.x + c * g.x + s * g.z, mount.y + g.y, mount.z - s * g.x + c * g.z);
}

/* m's inertia in helicopter axes, the tank pitched MOUNT_PITCH_DEG nose up: R I R^T with R's
 * columns the store axes (cg_on_mount). */
static jt_mat3 inertia_heli(const jt_example_mass *m)
{
    double th = MOUNT_PITCH_DEG * JT_DEG, c = cos(th), s = sin(th);
    jt_mat3 r = {{{c, 0, s}, {0, 1, 0}, {-s, 0, c}}};
    return jt_mat3_mul(jt_mat3_mul(r, m->inertia), jt_mat3_transpose(r));
}

/* A tank of mass m that stays on its mount (helicopter.stores): its c.g. and inertia in
 * helicopter axes, the products as the key wants them (the integrals, the tensor's negatives);
 * + 0.0: a zero is written 0, not -0. */
static void put_carried(FILE *fp, const char *indent, const char *name, jt_vec3 mount,
                        const jt_example_mass *m)
{
    jt_vec3 cg = cg_on_mount(mount, m);
    jt_mat3 i = inertia_heli(m);
    fprintf(fp,
            "%s- {name: %s tank, mass: %.3f kg, position: [%.5f m, %.5f m, %.5f m],\n"
            "%s   inertia: {ixx: %.4f kg m2, iyy: %.4f kg m2, izz: %.4f kg m2,\n"
            "%s             ixz: %.4f kg m2}}   # about its c.g., helicopter axes\n",
            indent, name, m->mass, cg.x, cg.y, cg.z, indent, i.m[0][0], i.m[1][1], i.m[2][2],
            indent, -i.m[0][2] + 0.0);
}

/* The damping derivatives by slender-body theory from the tank's exact shape. */
static jt_store_damping tank_damping(const jt_example_tank_props *tp)
{
    jt_body_shape shape = {.length = tp->length, .diameter = JT_EXAMPLE_TANK_DIAMETER,
                           .nose_length = JT_EXAMPLE_TANK_NOSE, .nose_shape = JT_END_OGIVE,
                           .tail_length = JT_EXAMPLE_TANK_TAIL, .tail_shape = JT_END_OGIVE,
                           .base_diameter = 0};
    jt_store_estimate e = jt_store_estimate_default(), r;
    e.ca0 = TANK_CA0;
    e.moment_x = tp->nose_x_store;
    jt_store_damping d = {0, 0, 0};
    if (jt_body_props_from_shape(&shape, &e.body, NULL) == JT_OK &&
        jt_store_estimate_resolve(&e, &r, NULL) == JT_OK) {
        d = jt_estimate_store_damping(&r);
    }
    return d;
}

/* The tank's shape for the strip correction (docs/flight-mechanics.md, "Strip correction"):
 * its exact radius at the ends of STRIP_CONES cones along each ogive, x forward from the
 * polar's reference point (the full tank's c.g., the store origin), tail first. */
#define STRIP_CONES 8
static void put_strips(FILE *fp, const jt_example_tank_props *tp)
{
    jt_body_shape shape = {.length = tp->length, .diameter = JT_EXAMPLE_TANK_DIAMETER,
                           .nose_length = JT_EXAMPLE_TANK_NOSE, .nose_shape = JT_END_OGIVE,
                           .tail_length = JT_EXAMPLE_TANK_TAIL, .tail_shape = JT_END_OGIVE,
                           .base_diameter = 0};
    double xs[2 * STRIP_CONES + 2]; /* from the nose tip, aft */
    int n = 0;
    for (int k = 0; k <= STRIP_CONES; k++) {
        xs[n++] = JT_EXAMPLE_TANK_NOSE * k / STRIP_CONES;
    }
    for (int k = STRIP_CONES; k >= 0; k--) {
        xs[n++] = tp->length - JT_EXAMPLE_TANK_TAIL * k / STRIP_CONES;
    }
    fputs("  # the tank's radius along its axis for the strip correction: each station adds the\n"
          "  # slender-body force of its own inflow's difference from the c.g.'s (the downwash's\n"
          "  # edge, the fuselage's fading flow); x from the polar's point, tail first\n"
          "  strips:\n    x: [", fp);
    for (int i = n - 1; i >= 0; i--) {
        fprintf(fp, "%s%.4f", i == n - 1 ? "" : ", ", tp->nose_x_store - xs[i] + 0.0);
    }
    fputs("]   # m\n    radius: [", fp);
    for (int i = n - 1; i >= 0; i--) {
        fprintf(fp, "%s%.4f", i == n - 1 ? "" : ", ", jt_body_shape_radius(&shape, xs[i]));
    }
    fputs("]   # m\n", fp);
}

static void put_store(FILE *fp, const jt_example_tank_props *tp, const layout *l)
{
    jt_example_mass m = part_full(tp);
    jt_vec3 cg = cg_on_mount(l->mount, &m);
    jt_store_damping dmp = tank_damping(tp);
    fprintf(fp,
            "store:\n"
            "  # part-full: the shell (%.1f kg, %g kg/m2 over %.2f m2) and half of the %.0f kg\n"
            "  # of fuel that fill its %.3f m3, smeared over the volume (jt_example_tank_mass)\n"
            "  mass: %.3f kg\n"
            "  inertia: ",
            tp->shell.mass, tp->shell.mass / tp->area, tp->area, tp->fuel.mass, tp->volume,
            m.mass);
    put_inertia(fp, &m);
    fprintf(fp,
            "\n"
            "  # (about its c.g., store axes; the products are 0 by the tank's symmetry)\n"
            "  polar: tank.h5                  # about the full tank's c.g. (the store origin)\n"
            "  cg_offset: [%.5f m, %.5f m, %.5f m]   # the polar's point minus the c.g.\n"
            "  # slender-body damping of the tank's shape (jt_estimate_store_damping): a pointed\n"
            "  # body has none, the viscous cross-flow's is left out (less than a real tank's)\n"
            "  damping: {clp: %g, cmq: %g, cnr: %g}   # per rad of rate l / 2V (l = %.1f m)\n",
            /* + 0.0: a zero derivative is written 0, not -0 */
            -m.cg.x, -m.cg.y, -m.cg.z, dmp.clp + 0.0, dmp.cmq + 0.0, dmp.cnr + 0.0, tp->length);
    put_strips(fp, tp);
    fprintf(fp,
            "  mount:\n"
            "    position: [%.5f m, %.5f m, %.5f m]   # the c.g. under the %s side pylon,\n"
            "                                 # the tank's top 10 mm below the pylon's face\n"
            "    attitude: [0 deg, %g deg, 0 deg]   # a few degrees nose up\n"
            "  release:\n"
            "    delay: 0.05 s                 # the command to the hooks opening\n"
            "%s"
            "interaction:\n"
            "  downwash: true                  # the main rotor's, from the trim (Puma data set)\n"
            "  difference_vector: {polar: %s, fade: cosine, distance: 2 m}   # the fuselage's\n"
            "                                  # flow at the mount (panel method), fading away\n"
            "# Each flight ends once the tank has left the helicopter's danger volume\n"
            "# (docs/clearance.md): at most 10 s\n"
            "simulation:\n"
            "  rate: 100 Hz\n"
            "  helicopter: 6dof                # after the release it heaves and rolls, lighter by\n"
            "                                  # the tank and pushed by its ejectors' reaction\n",
            cg.x, cg.y, cg.z, side_word(l), MOUNT_PITCH_DEG, SPRINGS,
            l->side == JT_EXAMPLE_BOTH ? "mount-right.h5" : "mount.h5");
}

/* The helicopter's parts as clearance mesh entries; with both sides, the tank that stays on
 * (`carried`, "left" or "right") is one more, placed as it hangs: the mesh's origin, the full
 * tank's c.g., at its mount, pitched as the mount is. */
static void put_heli_entries(FILE *fp, const char *indent, const layout *l, const char *carried)
{
    const bool both = l->side == JT_EXAMPLE_BOTH;
    const char *const *names = both ? heli_parts_both : heli_parts;
    for (int i = 0; i < (both ? N_HELI_PARTS_BOTH : N_HELI_PARTS); i++) {
        fprintf(fp, "%s- {file: meshes/%s.stl, name: %s}\n", indent, names[i], names[i]);
    }
    if (carried != NULL) {
        jt_vec3 at = l->left;
        at.y = strcmp(carried, "left") == 0 ? at.y : -at.y;
        fprintf(fp,
                "%s- {file: meshes/tank.stl, name: tank_%s,   # the %s tank, staying on\n"
                "%s   origin: [%.5f m, %.5f m, %.5f m], attitude: [0 deg, %g deg, 0 deg]}\n",
                indent, carried, carried, indent, at.x, at.y, at.z, MOUNT_PITCH_DEG);
    }
}

static void put_clearance(FILE *fp, const jt_example_tank_props *tp, const layout *l)
{
    jt_example_mass m = part_full(tp);
    const bool both = l->side == JT_EXAMPLE_BOTH;
    fputs("clearance:\n"
          "  helicopter:                     # helicopter axes, metres from its c.g.\n",
          fp);
    put_heli_entries(fp, "    ", l, both ? "left" : NULL);
    fprintf(fp,
            "  # the mesh's origin is the full tank's c.g.: from this tank's c.g., there\n"
            "  store: {file: meshes/tank.stl, origin: [%.5f m, %.5f m, %.5f m]}\n"
            "  margin: 0.15 m                  # closer than this is a margin violation\n"
            "  margins: {main_rotor: 0.5 m, tail_rotor: 0.5 m}   # the blades flap\n"
            "  # the main rotor coned and tilted by each state's flapping (docs/clearance.md)\n"
            "  main_rotor: {part: main_rotor}\n"
            "  # The tank hangs 10 mm under its pylon, the interface: it is left out until the\n"
            "  # separation (the hooks open, the lugs free), then checked; inside its margin\n"
            "  # then, the tank must move away until it is 0.15 m clear (docs/clearance.md).\n"
            "  mount: {part: %s}\n"
            "  time_tolerance: 0.1 ms\n"
            "  distance_tolerance: 1 mm\n"
            "  history: true                   # the distance over time, for jettison plot\n",
            -m.cg.x, -m.cg.y, -m.cg.z, both ? "side_pylon_right" : "side_pylon");
}

/* The state lists: the default (2 x 120 states) is quick (a few seconds on two cores),
 * --full is 13 V x 5 R x 5 S x 2 T x 2 A = 1300 states, split between the series by A. */
static void put_lists(FILE *fp, bool full, const char *altitudes)
{
    if (full) {
        fprintf(fp,
                "      V: {from: 0 kt, to: 150 kt, step: 12.5 kt}\n"
                "      R: {from: -1000 ft/min, to: 2000 ft/min, step: 750 ft/min}   # + down\n"
                "      S: {from: -30 deg, to: 30 deg, step: 15 deg}   # + wind from the right\n"
                "      T: [ISA, ISA+20]\n"
                "      A: %s\n",
                altitudes);
        return;
    }
    fprintf(fp,
            "      V: {from: 0 kt, to: 150 kt, step: 30 kt}\n"
            "      R: [-1000, 0, 1000, 2000]    # descent positive, climb < 0\n"
            "      S: [-30 deg, -15 deg, 0 deg, 15 deg, 30 deg]   # + wind from the right\n"
            "      T: [ISA+15]\n"
            "      A: %s\n",
            altitudes);
}

/* One series: its tank's fill and, with both sides, which tank it releases. */
typedef struct series_spec {
    const char *name, *comment;
    bool empty; /* the shell alone, dropped by gravity; else part-full on its springs */
    bool left;  /* with both sides: the left tank released, the right one staying on */
} series_spec;

/* The empty tank's c.g. is off the full tank's (the mesh and polar origin): its series moves
 * the c.g. to the same physical point under the pylon, tells the loads where the polar's point
 * is (cg_offset = -cg) and the clearance where the mesh's origin is; it has no springs. */
static void put_empty_store(FILE *fp, const jt_example_tank_props *tp, jt_vec3 mount)
{
    const jt_example_mass *e = &tp->empty;
    const jt_vec3 cg = e->cg, at = cg_on_mount(mount, e);
    fprintf(fp,
            "        # the shell alone (%.1f kg); its c.g. is %.1f mm %s of the full tank's\n"
            "        store:\n"
            "          mass: %.3f kg\n"
            "          inertia: ",
            e->mass, 1000 * fabs(cg.x), cg.x < 0 ? "aft" : "forward", e->mass);
    put_inertia(fp, e);
    fprintf(fp,
            "\n"
            "          cg_offset: [%.5f m, %.5f m, %.5f m]\n"
            "          mount: {position: [%.5f m, %.5f m, %.5f m]}\n"
            "          release: {ejectors: []}   # none: free once its c.g. has fallen 25 mm\n",
            -cg.x, -cg.y, -cg.z, at.x, at.y, at.z);
}

/* With both sides: the tank that stays on, as full as the one released; for the left tank's
 * series its mount, its difference vector and its pylon (the base case releases the right). */
static void put_other_side(FILE *fp, const jt_example_tank_props *tp, const layout *l,
                           const series_spec *s)
{
    jt_example_mass pf = part_full(tp);
    const jt_example_mass *m = s->empty ? &tp->empty : &pf;
    jt_vec3 right = l->left;
    right.y = -right.y;
    if (s->left && !s->empty) {
        jt_vec3 cg = cg_on_mount(l->left, m);
        fprintf(fp, "        store:\n          mount: {position: [%.5f m, %.5f m, %.5f m]}\n",
                cg.x, cg.y, cg.z);
    }
    fprintf(fp, "        helicopter:\n          stores:                   # the %s tank stays on\n",
            s->left ? "right" : "left");
    put_carried(fp, "            ", s->left ? "right" : "left", s->left ? right : l->left, m);
    if (s->left) {
        fputs("        interaction:\n          difference_vector: {polar: mount-left.h5}\n", fp);
    }
}

/* The clearance's changes: the empty tank's mesh origin; the left tank's pylon and, as a
 * helicopter part, the right tank staying on. */
static void put_series_clearance(FILE *fp, const jt_example_tank_props *tp, const layout *l,
                                 const series_spec *s)
{
    const jt_vec3 cg = tp->empty.cg;
    if (!s->empty && !s->left) {
        return;
    }
    fputs("        clearance:\n", fp);
    if (s->empty) {
        fprintf(fp,
                "          store: {file: meshes/tank.stl, origin: [%.5f m, %.5f m, %.5f m]}\n",
                -cg.x, -cg.y, -cg.z);
    }
    if (s->left) {
        fputs("          mount: {part: side_pylon_left}\n          helicopter:\n", fp);
        put_heli_entries(fp, "            ", l, "right");
    }
}

static void put_series(FILE *fp, const jt_example_tank_props *tp, const layout *l,
                       const series_spec *s, bool full)
{
    const bool both = l->side == JT_EXAMPLE_BOTH;
    fprintf(fp, "    - name: %-21s # %s\n", s->name, s->comment);
    put_lists(fp, full, full && s->empty ? "[5000 ft]" : "[1000 ft]");
    if (!s->empty && !s->left) {
        return; /* the base case's */
    }
    fputs("      override:\n", fp);
    if (s->empty) {
        put_empty_store(fp, tp, s->left ? l->left : l->mount);
    }
    if (both) {
        put_other_side(fp, tp, l, s);
    }
    put_series_clearance(fp, tp, l, s);
}

static void put_envelope(FILE *fp, const jt_example_tank_props *tp, const layout *l, bool full)
{
    static const series_spec one[] = {
        {"part-full", "pushed off by the springs", false, false},
        {"empty", "the shell, dropped by gravity alone", true, false}};
    static const series_spec both[] = {
        {"part-full-right", "the right tank on its springs, the left on", false, false},
        {"empty-right", "the right tank's shell, by gravity", true, false},
        {"part-full-left", "the left tank on its springs, the right on", false, true},
        {"empty-left", "the left tank's shell, by gravity", true, true}};
    const bool b = l->side == JT_EXAMPLE_BOTH;
    fprintf(fp, "# The envelope: jettison run case.yaml writes results/summary-<series>.csv\n"
                "envelope:\n"
                "  units: {V: kt, R: ft/min, S: deg, T: ISA, A: ft}\n"
                "  series:\n");
    for (int i = 0; i < (b ? 4 : 2); i++) {
        put_series(fp, tp, l, b ? &both[i] : &one[i], full);
    }
}

static jt_status write_case_yaml(const char *path, const jt_example_tank_props *tp,
                                 const layout *l, bool full, jt_error *err)
{
    jt_atomic_file f;
    jt_status st = jt_atomic_open(&f, path, err);
    if (st != JT_OK) {
        return st;
    }
    put_header(f.fp, tp, l);
    if (l->side == JT_EXAMPLE_BOTH) {
        jt_example_mass m = part_full(tp);
        fputs("  stores:                         # the left tank stays on while the right one "
              "is\n                                  # released (the series *-left: the other "
              "way round)\n", f.fp);
        put_carried(f.fp, "    ", "left", l->left, &m);
    }
    put_store(f.fp, tp, l);
    put_clearance(f.fp, tp, l);
    put_envelope(f.fp, tp, l, full);
    if (ferror(f.fp)) {
        jt_atomic_abort(&f);
        return jt_fail(err, JT_ERR_IO, path, 0, "", "write failed");
    }
    return jt_atomic_commit(&f, err);
}

/* ---- all of it ---- */

static jt_status check_opts(const jt_example_case_opts *o, double *step, jt_error *err)
{
    *step = o->polar_step_deg > 0 ? o->polar_step_deg : 15.0;
    double k = 90.0 / *step;
    if (!(*step >= 1.0) || fabs(k - nearbyint(k)) > 1e-9) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "polar_step_deg",
                       "expected degrees >= 1 that divide 90, found %g", o->polar_step_deg);
    }
    return JT_OK;
}

/* The fuselage's difference vector at each mount the case has: mount.h5 (one side), or
 * mount-right.h5 and mount-left.h5, from one panel solution. */
static jt_status write_dv_polars(const char *dir, const layout *l, double step, jt_error *err)
{
    const bool both = l->side == JT_EXAMPLE_BOTH;
    char path[2][512];
    if (!jt_pathf(path[0], sizeof path[0], "%s/%s", dir, both ? "mount-right.h5" : "mount.h5") ||
        !jt_pathf(path[1], sizeof path[1], "%s/mount-left.h5", dir)) {
        return jt_fail(err, JT_ERR_INPUT, dir, 0, "", "folder name too long");
    }
    jt_panel *p = NULL;
    jt_status st = fuselage_panels(&p, err);
    st = st == JT_OK ? write_dv_polar(path[0], p, l->mount, step, err) : st;
    st = st == JT_OK && both ? write_dv_polar(path[1], p, l->left, step, err) : st;
    jt_panel_destroy(p);
    return st;
}

jt_status jt_example_write_case(const char *dir, const jt_example_case_opts *o, jt_error *err)
{
    jt_example_case_opts def = {0};
    o = o != NULL ? o : &def;
    double step;
    jt_example_tank_props tp;
    char meshes[512], polar[512], puma[512], camera[512], camera_left[512], yaml[512];
    jt_status st = check_opts(o, &step, err);
    if (st == JT_OK && !(jt_pathf(meshes, sizeof meshes, "%s/meshes", dir) &&
                         jt_pathf(polar, sizeof polar, "%s/tank.h5", dir) &&
                         jt_pathf(puma, sizeof puma, "%s/puma.yaml", dir) &&
                         jt_pathf(camera, sizeof camera, "%s/camera.yaml", dir) &&
                         jt_pathf(camera_left, sizeof camera_left, "%s/camera-left.yaml", dir) &&
                         jt_pathf(yaml, sizeof yaml, "%s/case.yaml", dir))) {
        st = jt_fail(err, JT_ERR_INPUT, dir, 0, "", "folder name too long");
    }
    /* the side is checked here, before the folder is made */
    st = st == JT_OK ? jt_example_tank_mass(&o->geometry, &tp, err) : st;
    const layout l = layout_of(o->geometry.side);
    st = st == JT_OK ? prepare_folder(dir, o->force, err) : st;
    st = st == JT_OK ? jt_example_write_meshes(meshes, &o->geometry, err) : st;
    st = st == JT_OK ? write_polar(polar, &tp, step, err) : st;
    st = st == JT_OK ? write_dv_polars(dir, &l, step, err) : st;
    st = st == JT_OK ? write_puma(puma, err) : st;
    st = st == JT_OK ? write_camera(camera, &l, false, err) : st;
    if (l.side == JT_EXAMPLE_BOTH) {
        st = st == JT_OK ? write_camera(camera_left, &l, true, err) : st;
    }
    /* last: a folder with case.yaml is a complete one */
    return st == JT_OK ? write_case_yaml(yaml, &tp, &l, o->full, err) : st;
}
