/* One flight's clearance with the main rotor's real disc (include/jettison/envelope.h,
 * docs/clearance.md "The main rotor's disc"): the rotor part flapped over the flight's
 * flapping, checked on its own with its margin and folded into the helicopter's check as that
 * part. Shared by `jettison run` (phase B) and `jettison clear` on drop files. */
#include "jettison/envelope.h"
#include "jettison/helicopter.h"

#include "envelope/env_compute.h"

#include <math.h>
#include <stdlib.h>

void env_rotor_geom(const jt_heli *h, const jt_clear_rotor *cr, jt_rotor_geom *g)
{
    *g = (jt_rotor_geom){.hub_heli = h->main.hub_heli,
                         .shaft_tilt = h->main.shaft_tilt,
                         .direction = h->main.direction,
                         .radius = h->main.radius,
                         .hinge_offset = cr->hinge_offset,
                         .thickness = cr->thickness};
}

jt_status jt_envelope_rotor_mesh(const jt_drop_case *dc, const jt_clear_case *cc,
                                 const double (*beta)[3], int n, jt_mesh **out, jt_error *err)
{
    *out = NULL;
    const jt_clear_rotor *cr = jt_clear_case_rotor(cc);
    if (cr == NULL) {
        return JT_OK;
    }
    const jt_heli_case *hc = jt_drop_helicopter(dc);
    if (hc->is_table) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "clearance.main_rotor",
                       "a trim table gives no flapping, which the main rotor's disc needs");
    }
    if (n < 1) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "clearance.main_rotor",
                       "expected the flapping of at least one sample");
    }
    jt_rotor_geom g;
    env_rotor_geom(&hc->heli, cr, &g);
    jt_flap_range range;
    jt_flap_range_init(&range);
    jt_status st = JT_OK;
    for (int k = 0; k < n && st == JT_OK; k++) {
        st = jt_flap_range_add(&range, beta[k], err);
    }
    return st == JT_OK ? jt_rotor_part_mesh(jt_clear_case_helicopter(cc), cr->part, &g, &range,
                                            beta[0], cr->generate, out, err)
                       : st;
}

/* The flapped rotor's own check (its part p left out of the helicopter's), folded into r. */
static jt_status check_rotor(const jt_mesh *rotor, int p, const jt_clear_traj_opts *o,
                             const jt_clear_case *cc, const jt_rel_motion *motion,
                             jt_clear_traj_result *r, jt_error *e)
{
    jt_clear_traj_opts ro = *o;
    double margin =
        o->part_margin != NULL && o->part_margin[p] >= 0 ? o->part_margin[p] : o->margin;
    ro.part_margin = &margin;
    ro.skip_a = NULL;
    ro.mount_part = -1;
    jt_clear_traj_result q = {0};
    jt_status st = jt_clear_trajectory(rotor, jt_clear_case_store(cc), motion, &ro, &q, e);
    st = st == JT_OK ? jt_clear_traj_result_fold_part(r, p, &q, e) : st;
    jt_clear_traj_result_free(&q);
    return st;
}

jt_status jt_envelope_clear_motion(const jt_clear_case *cc, const jt_mesh *rotor,
                                   const jt_rel_motion *motion, const jt_clear_traj_opts *opts,
                                   jt_clear_traj_result *r, jt_error *err)
{
    const jt_mesh *heli = jt_clear_case_helicopter(cc);
    const jt_clear_rotor *cr = jt_clear_case_rotor(cc);
    rotor = cr != NULL ? rotor : NULL;
    int np = jt_mesh_part_count(heli), p = rotor != NULL ? cr->part : -1;
    bool *skip = rotor != NULL ? calloc((size_t)np, sizeof *skip) : NULL;
    if (rotor != NULL && skip == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory");
    }
    jt_clear_traj_opts o = *opts;
    bool exempt = p >= 0 && o.skip_a != NULL && o.skip_a[p];
    for (int k = 0; skip != NULL && k < np; k++) {
        skip[k] = (o.skip_a != NULL && o.skip_a[k]) || k == p;
    }
    o.skip_a = skip != NULL ? skip : o.skip_a;
    jt_status st = jt_clear_trajectory(heli, jt_clear_case_store(cc), motion, &o, r, err);
    st = st == JT_OK && rotor != NULL && !exempt ? check_rotor(rotor, p, &o, cc, motion, r, err)
                                                 : st;
    free(skip);
    return st;
}
