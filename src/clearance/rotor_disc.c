/* The main rotor's real disc as a clearance part (docs/clearance.md, "The main rotor's disc"):
 * the trim's flapping cones and tilts the blades about their hinge; near the tips that moves
 * the disc by decimetres, where a strike is the worst outcome. A meshed rotor part is turned
 * vertex by vertex (steady flight), or replaced by a closed thick disc that holds every blade
 * position of a flapping range (the 6DoF helicopter's flight, or a generated rotor). */
#include "jettison/clearance.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { NA = JT_ROTOR_AZIMUTHS, NK = 8 /* radial stations outboard of the hinge */ };

static double azimuth(int j)
{
    return 2.0 * JT_PI * j / NA;
}

double jt_flap_at(const double beta[3], double psi)
{
    return beta[0] + beta[1] * cos(psi) + beta[2] * sin(psi);
}

void jt_flap_range_init(jt_flap_range *r)
{
    for (int j = 0; j < NA; j++) {
        r->lo[j] = INFINITY;
        r->hi[j] = -INFINITY;
    }
    r->amplitude = 0.0;
    r->n = 0;
}

jt_status jt_flap_range_add(jt_flap_range *r, const double beta[3], jt_error *err)
{
    if (!isfinite(beta[0]) || !isfinite(beta[1]) || !isfinite(beta[2])) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "flapping",
                       "the main rotor's flapping is not known (%g, %g, %g rad): a trim table "
                       "gives none, and clearance.main_rotor needs it",
                       beta[0], beta[1], beta[2]);
    }
    for (int j = 0; j < NA; j++) {
        double b = jt_flap_at(beta, azimuth(j));
        r->lo[j] = fmin(r->lo[j], b);
        r->hi[j] = fmax(r->hi[j], b);
    }
    r->amplitude = fmax(r->amplitude, hypot(beta[1], beta[2]));
    r->n++;
    return JT_OK;
}

bool jt_flap_range_steady(const jt_flap_range *r)
{
    bool steady = r->n > 0;
    for (int j = 0; steady && j < NA; j++) {
        steady = r->lo[j] == r->hi[j];
    }
    return steady;
}

/* The shaft's axes in helicopter axes (columns), as the rotor model's (heli_from_main_shaft). */
static jt_mat3 heli_from_shaft(const jt_rotor_geom *g)
{
    double c = cos(g->shaft_tilt), s = sin(g->shaft_tilt);
    return (jt_mat3){{{c, 0, -s}, {0, 1, 0}, {s, 0, c}}};
}

/* A point at horizontal radius rho, azimuth psi, height up above the hub plane. */
static jt_vec3 shaft_point(const jt_rotor_geom *g, double rho, double psi, double up)
{
    jt_vec3 p = {-rho * cos(psi), g->direction * rho * sin(psi), -up};
    return jt_vec3_add(g->hub_heli, jt_mat3_apply(heli_from_shaft(g), p));
}

jt_vec3 jt_rotor_point(const jt_rotor_geom *g, double r, double psi, double h, double beta)
{
    double e = g->hinge_offset, rho = r, up = h;
    if (r > e) { /* the blade turned about its hinge */
        double s = r - e;
        rho = e + s * cos(beta) - h * sin(beta);
        up = s * sin(beta) + h * cos(beta);
    }
    return shaft_point(g, rho, psi, up);
}

/* ---- the thick disc over a range ---- */

/* How far the facets may fall short of the swept blades (docs/clearance.md): vertically,
 * half the thickness across a blade coned by up to beta_abs plus the bend of beta between two
 * azimuths and the twist of a facet; radially the tip's arc beyond its chord and the
 * thickness's reach. */
typedef struct disc_pads {
    double kappa;  /* rad: beta below the chord of two azimuths by at most this */
    double half;   /* m: the half-thickness measured up the shaft */
    double up;     /* m: added to it */
    double radial; /* m: added at the tip */
    double scale;  /* horizontal: the polygon around the circle, 1 / cos(dpsi / 2) */
} disc_pads;

static disc_pads pads_of(const jt_rotor_geom *g, const jt_flap_range *r)
{
    double dpsi = 2.0 * JT_PI / NA, L = g->radius - g->hinge_offset;
    double kappa = r->amplitude * dpsi * dpsi / 8.0, babs = 0, step = 0, sweep = 0;
    for (int j = 0; j < NA; j++) {
        int k = (j + 1) % NA;
        babs = fmax(babs, fmax(fabs(r->lo[j]), fabs(r->hi[j])) + kappa);
        step = fmax(step, fmax(fabs(r->hi[k] - r->hi[j]), fabs(r->lo[k] - r->lo[j])));
        sweep = fmax(sweep, r->hi[j] - r->lo[j] + 2 * kappa);
    }
    disc_pads p = {
        .kappa = kappa, .half = 0.5 * g->thickness / cos(babs), .scale = 1.0 / cos(0.5 * dpsi)};
    double twist = L / NK * step / 4.0; /* a bilinear cell off its two triangles */
    p.radial = L * (1.0 - cos(0.5 * sweep)) + p.half * sin(babs) + twist;
    p.up = twist + p.radial * sin(babs);
    return p;
}

typedef struct disc_arrays {
    double *xyz;
    int *tri, nv, nt;
} disc_arrays;

static int nrings(const jt_rotor_geom *g)
{
    return NK + (g->hinge_offset > 0);
}
static int top_at(int ring, int j)
{
    return 2 + 2 * ring * NA + (j % NA);
}
static int bottom_at(int ring, int j)
{
    return 2 + (2 * ring + 1) * NA + (j % NA);
}

static void put_vertex(disc_arrays *a, int i, jt_vec3 p)
{
    a->xyz[3 * i] = p.x;
    a->xyz[3 * i + 1] = p.y;
    a->xyz[3 * i + 2] = p.z;
}

/* Ring i's vertex at azimuth j on the top (side +1) or the bottom (-1). */
static jt_vec3 ring_vertex(const jt_rotor_geom *g, const jt_flap_range *r, const disc_pads *p,
                           int ring, int j, int side)
{
    double e = g->hinge_offset, L = g->radius - e;
    int k = ring - (e > 0) + 1; /* station: 0 the hinge ring, NK the tip */
    double s = k <= 0 ? 0.0 : L * k / NK;
    double beta = side > 0 ? r->hi[j] + p->kappa : r->lo[j] - p->kappa;
    double rho = (e + s * cos(beta) + (k == NK ? p->radial : 0.0)) * p->scale;
    double up = s * sin(beta) + side * (p->half + p->up);
    return shaft_point(g, rho, azimuth(j), up);
}

static void add_tri(disc_arrays *a, int v0, int v1, int v2, bool flip)
{
    int *t = &a->tri[3 * a->nt++];
    t[0] = v0;
    t[1] = flip ? v2 : v1;
    t[2] = flip ? v1 : v2;
}

/* Outward for an anticlockwise rotor (the azimuth turns the horizontal angle backwards); a
 * clockwise one mirrors the positions, so its triangles are flipped. */
static void disc_triangles(const jt_rotor_geom *g, disc_arrays *a)
{
    bool f = g->direction < 0;
    int last = nrings(g) - 1;
    for (int j = 0; j < NA; j++) {
        add_tri(a, 0, top_at(0, j), top_at(0, j + 1), f);
        add_tri(a, 1, bottom_at(0, j + 1), bottom_at(0, j), f);
        for (int i = 0; i < last; i++) {
            add_tri(a, top_at(i, j), top_at(i + 1, j), top_at(i + 1, j + 1), f);
            add_tri(a, top_at(i, j), top_at(i + 1, j + 1), top_at(i, j + 1), f);
            add_tri(a, bottom_at(i, j), bottom_at(i + 1, j + 1), bottom_at(i + 1, j), f);
            add_tri(a, bottom_at(i, j), bottom_at(i, j + 1), bottom_at(i + 1, j + 1), f);
        }
        add_tri(a, top_at(last, j), bottom_at(last, j), bottom_at(last, j + 1), f);
        add_tri(a, top_at(last, j), bottom_at(last, j + 1), top_at(last, j + 1), f);
    }
}

static jt_status check_geom(const jt_rotor_geom *g, const jt_flap_range *r, jt_error *err)
{
    if (!(g->radius > 0) || !isfinite(g->radius) || !(g->hinge_offset >= 0) ||
        !(g->hinge_offset < g->radius) || !(g->thickness > 0) || !isfinite(g->thickness) ||
        (g->direction != 1 && g->direction != -1)) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "main_rotor",
                       "expected a rotor radius > 0, a hinge offset in [0, radius), a "
                       "thickness > 0 and a direction of +-1; got %g m, %g m, %g m, %d",
                       g->radius, g->hinge_offset, g->thickness, g->direction);
    }
    return r->n > 0 ? JT_OK
                    : jt_fail(err, JT_ERR_INPUT, "", 0, "flapping", "an empty flapping range");
}

/* The disc's vertices and triangles (malloc'ed into a). */
static jt_status disc_build(const jt_rotor_geom *g, const jt_flap_range *r, disc_arrays *a,
                            jt_error *err)
{
    int rings = nrings(g);
    a->nv = 2 + 2 * rings * NA;
    a->nt = 0;
    a->xyz = malloc(sizeof *a->xyz * 3 * (size_t)a->nv);
    a->tri = malloc(sizeof *a->tri * 3 * (size_t)(4 * NA * rings));
    if (a->xyz == NULL || a->tri == NULL) {
        free(a->xyz);
        free(a->tri);
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for the rotor disc");
    }
    disc_pads p = pads_of(g, r);
    put_vertex(a, 0, shaft_point(g, 0, 0, p.half + p.up));
    put_vertex(a, 1, shaft_point(g, 0, 0, -p.half - p.up));
    for (int i = 0; i < rings; i++) {
        for (int j = 0; j < NA; j++) {
            put_vertex(a, top_at(i, j), ring_vertex(g, r, &p, i, j, +1));
            put_vertex(a, bottom_at(i, j), ring_vertex(g, r, &p, i, j, -1));
        }
    }
    disc_triangles(g, a);
    return JT_OK;
}

jt_status jt_rotor_disc_mesh(const jt_rotor_geom *g, const jt_flap_range *range, const char *name,
                             jt_mesh **out, jt_error *err)
{
    *out = NULL;
    disc_arrays a;
    jt_status st = check_geom(g, range, err);
    st = st == JT_OK ? disc_build(g, range, &a, err) : st;
    if (st != JT_OK) {
        return st;
    }
    jt_mesh_opts o = jt_mesh_opts_default();
    const char *names[1] = {name};
    st = jt_mesh_from_arrays(a.xyz, a.nv, a.tri, a.nt, NULL, names, 1, &o, out, err);
    free(a.xyz);
    free(a.tri);
    return st;
}

/* ---- the helicopter's mesh with its rotor flapped ---- */

/* Where a vertex lies about the shaft: radius, azimuth, height above the hub plane. */
static void shaft_coords(const jt_rotor_geom *g, jt_vec3 p, double *rho, double *psi, double *up)
{
    jt_vec3 q = jt_mat3_apply(jt_mat3_transpose(heli_from_shaft(g)), jt_vec3_sub(p, g->hub_heli));
    *rho = hypot(q.x, q.y);
    *psi = atan2(g->direction * q.y, -q.x);
    *up = -q.z;
}

void jt_rotor_part_extent(const jt_mesh *heli, int part, const jt_rotor_geom *g, double *radius,
                          double *thickness)
{
    double rmax = 0, lo = INFINITY, hi = -INFINITY;
    const int *tri = jt_mesh_triangles(heli);
    for (int t = 0; t < jt_mesh_triangle_count(heli); t++) {
        for (int c = 0; c < 3 && jt_mesh_triangle_part(heli, t) == part; c++) {
            double rho, psi, up;
            shaft_coords(g, jt_mesh_vertex(heli, tri[3 * t + c]), &rho, &psi, &up);
            rmax = fmax(rmax, rho);
            lo = fmin(lo, up);
            hi = fmax(hi, up);
        }
    }
    *radius = rmax;
    *thickness = hi > lo ? hi - lo : 0.0;
}

/* The part's triangles alone, each vertex turned about the hinge by beta at its azimuth. */
static jt_status turned_part(const jt_mesh *h, int part, const jt_rotor_geom *g,
                             const double beta[3], jt_mesh **out, jt_error *err)
{
    int nv = jt_mesh_vertex_count(h), nt = jt_mesh_triangle_count(h), kv = 0, kt = 0;
    int *copy = malloc(sizeof *copy * (size_t)nv), *tri = malloc(sizeof *tri * 3 * (size_t)nt);
    double *xyz = malloc(sizeof *xyz * 3 * (size_t)nv);
    jt_status st = copy != NULL && tri != NULL && xyz != NULL
                       ? JT_OK
                       : jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for the rotor");
    for (int v = 0; st == JT_OK && v < nv; v++) {
        copy[v] = -1;
    }
    const int *t = jt_mesh_triangles(h);
    for (int i = 0; st == JT_OK && i < nt; i++) {
        for (int c = 0; c < 3 && jt_mesh_triangle_part(h, i) == part; c++) {
            int old = t[3 * i + c];
            if (copy[old] < 0) {
                double rho, psi, up;
                shaft_coords(g, jt_mesh_vertex(h, old), &rho, &psi, &up);
                jt_vec3 p = jt_rotor_point(g, rho, psi, up, jt_flap_at(beta, psi));
                memcpy(&xyz[3 * kv], (double[3]){p.x, p.y, p.z}, sizeof(double[3]));
                copy[old] = kv++;
            }
            tri[3 * kt + c] = copy[old];
        }
        kt += jt_mesh_triangle_part(h, i) == part;
    }
    jt_mesh_opts o = jt_mesh_opts_default();
    st = st == JT_OK ? jt_mesh_from_arrays(xyz, kv, tri, kt, NULL, NULL, 1, &o, out, err) : st;
    free(copy);
    free(tri);
    free(xyz);
    return st;
}

jt_status jt_rotor_part_mesh(const jt_mesh *heli, int part, const jt_rotor_geom *g,
                             const jt_flap_range *range, const double beta[3], bool generate,
                             jt_mesh **out, jt_error *err)
{
    *out = NULL;
    if (part < 0 || part >= jt_mesh_part_count(heli)) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "main_rotor", "no part %d in the mesh", part);
    }
    jt_mesh *piece = NULL;
    jt_status st;
    if (generate || !jt_flap_range_steady(range)) {
        jt_rotor_geom gp = *g;
        if (!generate) { /* the meshed rotor's own size; a flat one needs g's thickness */
            double thickness;
            jt_rotor_part_extent(heli, part, g, &gp.radius, &thickness);
            gp.thickness = fmax(g->thickness, thickness);
        }
        st = jt_rotor_disc_mesh(&gp, range, jt_mesh_get_part(heli, part)->name, &piece, err);
    } else {
        st = turned_part(heli, part, g, beta, &piece, err);
    }
    if (st == JT_OK) {
        *out = piece;
    }
    return st;
}

jt_status jt_rotor_flap_mesh(const jt_mesh *heli, int part, const jt_rotor_geom *g,
                             const jt_flap_range *range, const double beta[3], bool generate,
                             jt_mesh **out, jt_error *err)
{
    jt_mesh *piece = NULL;
    jt_status st = jt_rotor_part_mesh(heli, part, g, range, beta, generate, &piece, err);
    st = st == JT_OK ? jt_mesh_replace_part(heli, part, piece, out, err) : st;
    jt_mesh_destroy(piece);
    return st;
}
