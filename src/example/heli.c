/* The example helicopter: the ROBIN fuselage and engine pylon scaled to a 15 m body, and
 * generic parts sized from the Puma data set (data/helicopters/puma.yaml), in helicopter axes.
 *
 * Layout (m, helicopter axes, origin at the c.g.): ROBIN x = 0.8 (the end of the constant
 * cabin, under the engine pylon's widest point) on the section centre line; the nose is 6 m
 * ahead of it and the tail 9 m aft, where the Puma's tail rotor hub is. The Puma's main rotor
 * hub (x = -0.0375, z = -2.157) then stands 0.68 m over the engine pylon's top, a plausible
 * mast. The tail rotor disc sits 0.35 m right of the hub the data set gives (y = 0) so that it
 * clears the fin and the tail fairing; the data set's hub stays what the aerodynamics use. */
#include "example/example_impl.h"

#include <stdlib.h>

/* the tank hangs under the side pylon's outboard half (see jt_example_mount_position_heli) */
#define PYLON_X 0.5        /* m: the mount's x */
#define PYLON_Y_OUT 1.75   /* m: the pylon's outboard face */
#define PYLON_Z_LOW 0.45   /* m: the pylon's lower face */
#define MOUNT_Y 1.45       /* m: the tank's axis */
#define MOUNT_GAP 0.01     /* m: from the pylon's lower face to the tank's top */

#define PYLON_HALF 0.6      /* m: the pylon's half length, about the mount's x */

jt_vec3 jt_example_mount_position_heli(void)
{
    return jt_example_mount_position_pitched(0.0);
}

jt_vec3 jt_example_mount_position_pitched(double pitch)
{
    /* the cylinder's top line, pitched: z = -x tan(pitch) - r / cos(pitch) from the c.g., its
       highest point under the pylon at the pylon's front edge, x = PYLON_HALF (still on the
       cylinder, which reaches 0.658 m ahead of the c.g.) */
    double th = fmin(fmax(pitch, 0.0), 30.0 * JT_DEG), r = 0.5 * JT_EXAMPLE_TANK_DIAMETER;
    return jt_vec3_make(PYLON_X, MOUNT_Y,
                        PYLON_Z_LOW + MOUNT_GAP + PYLON_HALF * tan(th) + r / cos(th));
}

jt_vec3 jt_example_mount_position_left(double pitch)
{
    jt_vec3 p = jt_example_mount_position_pitched(pitch);
    p.y = -p.y;
    return p;
}

/* The side pylons: a stub from inside the cabin's wall on the right, its mirror image on the
 * left (y negated), or both, named apart then. */
static void side_pylons(mesh_builder *b, jt_example_side side)
{
    const jt_vec3 lo = jt_vec3_make(PYLON_X - PYLON_HALF, 0.75, PYLON_Z_LOW - 0.2);
    const jt_vec3 hi = jt_vec3_make(PYLON_X + PYLON_HALF, PYLON_Y_OUT, PYLON_Z_LOW);
    const bool both = side == JT_EXAMPLE_BOTH;
    if (side != JT_EXAMPLE_LEFT) {
        mb_part(b, both ? "side_pylon_right" : "side_pylon");
        mb_box(b, lo, hi);
    }
    if (side != JT_EXAMPLE_RIGHT) {
        mb_part(b, both ? "side_pylon_left" : "side_pylon");
        mb_box(b, jt_vec3_make(lo.x, -hi.y, lo.z), jt_vec3_make(hi.x, -lo.y, hi.z));
    }
}

static jt_vec3 heli_from_robin(double x, double y, double z)
{
    /* ROBIN: x aft from the nose, y sideways, z up; a half turn about y (a proper rotation) */
    return jt_vec3_make(ROBIN_SCALE * (ROBIN_X_CG - x), ROBIN_SCALE * y, -ROBIN_SCALE * z);
}

/* A ROBIN component between its pointed ends, n intervals clustered towards both ends (the
 * ends are blunt: H grows like a root of the distance from them) and m points a section. */
static void robin_part(mesh_builder *b, robin_component comp, double x0, double x1, int n, int m)
{
    jt_vec3 *pts = malloc((size_t)(n - 1) * (size_t)m * sizeof *pts);
    if (pts == NULL) {
        mb_nomem(b, "the ROBIN body");
        return;
    }
    robin_section s;
    for (int k = 1; k < n; k++) {
        double x = x0 + (x1 - x0) * 0.5 * (1.0 - cos(JT_PI * k / n));
        robin_eval(comp, x, &s);
        for (int i = 0; i < m; i++) {
            double y, z;
            robin_point(&s, 2.0 * JT_PI * i / m, &y, &z);
            pts[(k - 1) * m + i] = heli_from_robin(x, y, z);
        }
    }
    robin_eval(comp, x0, &s);
    jt_vec3 tip0 = heli_from_robin(x0, 0.0, s.z0);
    robin_eval(comp, x1, &s);
    jt_vec3 tip1 = heli_from_robin(x1, 0.0, s.z0);
    mb_loft(b, pts, n - 1, m, &tip0, &tip1);
    free(pts);
}

/* An ellipsoid of revolution about an axis parallel to x: centre c, half-length a, radius r. */
static void ellipsoid_x(mesh_builder *b, jt_vec3 c, double a, double r, int n, int m)
{
    jt_vec3 *pts = malloc((size_t)(n - 1) * (size_t)m * sizeof *pts);
    if (pts == NULL) {
        mb_nomem(b, "an ellipsoid");
        return;
    }
    for (int k = 1; k < n; k++) {
        double phi = JT_PI * k / n;
        for (int i = 0; i < m; i++) {
            double t = 2.0 * JT_PI * i / m;
            pts[(k - 1) * m + i] = jt_vec3_make(c.x + a * cos(phi), c.y + r * sin(phi) * cos(t),
                                                c.z + r * sin(phi) * sin(t));
        }
    }
    jt_vec3 tip0 = jt_vec3_make(c.x + a, c.y, c.z), tip1 = jt_vec3_make(c.x - a, c.y, c.z);
    mb_loft(b, pts, n - 1, m, &tip0, &tip1);
    free(pts);
}

/* Half-thickness of a NACA 00xx section with a closed trailing edge, per unit chord. */
static double naca_half(double xi, double t)
{
    return 5.0 * t * (0.2969 * sqrt(xi) - 0.1260 * xi - 0.3516 * xi * xi +
                      0.2843 * xi * xi * xi - 0.1036 * xi * xi * xi * xi);
}

/* A straight tapered surface of NACA 00xx sections lofted between a root and a tip: le the
 * leading edges, chords along -x, the thickness along `thick` (unit, y or z), m points a
 * section (cosine spaced, denser at the edges). The sections are convex: flat end caps. */
static void surface(mesh_builder *b, jt_vec3 le_root, double c_root, jt_vec3 le_tip,
                    double c_tip, jt_vec3 thick, double t, int m)
{
    jt_vec3 *pts = malloc(2 * (size_t)m * sizeof *pts);
    if (pts == NULL) {
        mb_nomem(b, "a surface");
        return;
    }
    for (int k = 0; k < 2; k++) {
        jt_vec3 le = k == 0 ? le_root : le_tip;
        double c = k == 0 ? c_root : c_tip;
        for (int i = 0; i < m; i++) {
            double phi = 2.0 * JT_PI * i / m;
            double xi = 0.5 * (1.0 + cos(phi)); /* 1 (trailing edge) at i = 0 */
            double h = c * naca_half(xi, t) * (i < m / 2 ? 1.0 : -1.0);
            pts[k * m + i] = jt_vec3_add(jt_vec3_make(le.x - c * xi, le.y, le.z),
                                         jt_vec3_scale(thick, h));
        }
    }
    mb_loft(b, pts, 2, m, NULL, NULL);
    free(pts);
}

static void landing_gear(mesh_builder *b, double f)
{
    int mw = example_count(64, f, 12, 4), ms = example_count(24, f, 8, 4);
    for (int side = -1; side <= 1; side += 2) {
        /* main gear: a wheel 0.3 m in radius, 0.2 m wide, its strut into the fuselage's belly */
        double y = 1.30 * side;
        mb_cylinder(b, jt_vec3_make(-1.8, y - 0.1, 1.55), jt_vec3_make(-1.8, y + 0.1, 1.55), 0.30,
                    mw);
        mb_cylinder(b, jt_vec3_make(-1.8, 0.55 * side, 0.60), jt_vec3_make(-1.8, y, 1.55), 0.06,
                    ms);
        /* twin nose wheels */
        mb_cylinder(b, jt_vec3_make(2.2, 0.2 * side - 0.075, 1.55),
                    jt_vec3_make(2.2, 0.2 * side + 0.075, 1.55), 0.25, mw);
    }
    mb_cylinder(b, jt_vec3_make(2.2, 0.0, 0.70), jt_vec3_make(2.2, 0.0, 1.55), 0.07, ms);
    mb_cylinder(b, jt_vec3_make(2.2, -0.28, 1.55), jt_vec3_make(2.2, 0.28, 1.55), 0.04, ms);
}

static void rotors(mesh_builder *b, double f)
{
    /* the main rotor disc: 7.5 m, its shaft tilted 5 deg forward (docs/frames.md, rotor wake
     * axes: n = (sin tau, 0, -cos tau)), 0.12 m thick, about a blade's thickness */
    double tau = 5.0 * JT_DEG, h = 0.06;
    jt_vec3 hub = jt_vec3_make(-0.0375, 0.0, -2.157), n = jt_vec3_make(sin(tau), 0.0, -cos(tau));
    mb_part(b, "main_rotor");
    mb_cylinder(b, jt_vec3_sub(hub, jt_vec3_scale(n, h)), jt_vec3_add(hub, jt_vec3_scale(n, h)),
                7.5, example_count(512, f, 32, 4));
    mb_part(b, "tail_rotor");
    mb_cylinder(b, jt_vec3_make(-9.0, 0.31, -1.587), jt_vec3_make(-9.0, 0.39, -1.587), 1.56,
                example_count(160, f, 16, 4));
}

jt_status jt_example_helicopter(const jt_example_opts *opts, jt_mesh **out, jt_error *err)
{
    jt_example_opts o;
    jt_status st = example_opts(opts, &o, err);
    if (st != JT_OK) {
        return st;
    }
    double f = o.resolution;
    mesh_builder b;
    mb_init(&b, err);
    mb_part(&b, "fuselage");
    robin_part(&b, ROBIN_FUSELAGE, 0.0, 2.0, example_count(256, f, 16, 1),
               example_count(320, f, 16, 4));
    mb_part(&b, "engine_pylon");
    robin_part(&b, ROBIN_PYLON, 0.4, 1.018, example_count(128, f, 8, 1),
               example_count(192, f, 16, 4));
    mb_part(&b, "tail_boom_end"); /* a gearbox fairing over the tail cone's end */
    ellipsoid_x(&b, jt_vec3_make(-8.95, 0.0, -0.30), 0.65, 0.26, example_count(48, f, 8, 1),
                example_count(96, f, 16, 4));
    int ms = example_count(96, f, 16, 4);
    mb_part(&b, "horizontal_stabiliser"); /* Puma: 1.34 m2; here 2.3 m x 0.6 m */
    surface(&b, jt_vec3_make(-6.7, -1.15, -0.28), 0.6, jt_vec3_make(-6.7, 1.15, -0.28), 0.6,
            jt_vec3_make(0, 0, 1), 0.12, ms);
    mb_part(&b, "fin"); /* Puma: 1.395 m2; here 1.55 m high, chord 1.0 to 0.8 m */
    surface(&b, jt_vec3_make(-8.5, 0.0, -0.30), 1.0, jt_vec3_make(-8.9, 0.0, -1.85), 0.8,
            jt_vec3_make(0, 1, 0), 0.15, ms);
    mb_part(&b, "landing_gear");
    landing_gear(&b, f);
    side_pylons(&b, o.side);
    rotors(&b, f);
    return mb_finish(&b, out);
}
