/* The danger volume that ends a series' flights (docs/clearance.md, "The danger volume"): the
 * helicopter's meshes, their main rotor swept over the flapping the flights allow for, and the
 * store's size and margins about its c.g. Shared by the envelope's series and their samples. */
#include "envelope/env_case.h"
#include "envelope/env_compute.h"

#include "jettison/clearance.h"
#include "jettison/mesh.h"

#include <math.h>

/* rad: the flapping the flights' danger volume allows for, at every azimuth, beyond any trim's
 * (docs/clearance.md, "The main rotor's disc"): up to 30 deg, down to 15 (the coning keeps the
 * blades up; the example's trims reach -9.9 and 23 deg). A flight flapping more is still
 * checked against its own disc, and found undetermined if its flight ended too early. */
#define ENV_FLAP_UP (30.0 * JT_DEG)
#define ENV_FLAP_DOWN (15.0 * JT_DEG)

/* The helicopter's mesh with its main rotor (if any) swept over that range. */
jt_status env_rotor_bound(const jt_drop_case *d, const jt_clear_case *c, jt_mesh **out,
                          jt_error *err)
{
    *out = NULL;
    const jt_clear_rotor *cr = jt_clear_case_rotor(c);
    const jt_heli_case *hc = jt_drop_helicopter(d);
    if (cr == NULL || hc->is_table) {
        return JT_OK;
    }
    const jt_mesh *h = jt_clear_case_helicopter(c);
    jt_rotor_geom g;
    env_rotor_geom(&hc->heli, cr, &g);
    if (!cr->generate) {
        double thickness;
        jt_rotor_part_extent(h, cr->part, &g, &g.radius, &thickness);
        g.thickness = fmax(g.thickness, thickness);
    }
    jt_flap_range r;
    jt_flap_range_init(&r);
    const double up[3] = {ENV_FLAP_UP, 0, 0}, down[3] = {-ENV_FLAP_DOWN, 0, 0};
    jt_status st = jt_flap_range_add(&r, up, err);
    st = st == JT_OK ? jt_flap_range_add(&r, down, err) : st;
    return st == JT_OK ? jt_rotor_flap_mesh(h, cr->part, &g, &r, up, true, out, err) : st;
}

void env_danger_in(const jt_drop_case *d, const jt_clear_case *c, const jt_mesh *bound,
                   jt_danger_volume *v)
{
    jt_mass_props m = jt_drop_store_mass(d);
    jt_clear_traj_opts o = jt_clear_case_opts(c, &m, 0, INFINITY);
    jt_clear_danger_volume(bound != NULL ? bound : jt_clear_case_helicopter(c),
                           jt_clear_case_store(c), &o, v);
}

jt_status env_danger_of(const jt_drop_case *d, const jt_clear_case *c, jt_danger_volume *v,
                        jt_error *err)
{
    jt_mesh *bound = NULL;
    jt_status st = env_rotor_bound(d, c, &bound, err);
    if (st == JT_OK) {
        env_danger_in(d, c, bound, v);
    }
    jt_mesh_destroy(bound);
    return st;
}
