/* One part checked on its own mesh, folded into the check of the rest (docs/clearance.md, "The
 * main rotor's disc"): every part is walked on its own, so a part whose shape changes per
 * flight state (the flapped rotor) can be checked against its own small mesh, and the
 * helicopter's large mesh (its bounding volumes built once) with that part left out. The
 * verdict is then the one a single check of both would give: the first contact and the first
 * margin violation are the earlier of the two, the minimum, the closest pass and the carriage
 * distance the nearer, and the store has left when it has left both danger volumes. */
#include "jettison/clearance.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static jt_clear_event on_part(jt_clear_event e, int p)
{
    e.part_a = e.part_a >= 0 ? p : -1;
    return e;
}

/* The first contact of both, and where the check then ends; true when it is q's. */
static bool fold_contact(jt_clear_traj_result *r, int p, const jt_clear_traj_result *q)
{
    bool first = q->collision && (!r->collision || q->contact.t < r->contact.t);
    if (first) {
        r->collision = true;
        r->recontact = false; /* the part is not the interface */
        r->contact = on_part(q->contact, p);
        r->energy_seed = q->energy_seed;
        r->energy_normal = q->energy_normal;
        r->normal_speed = q->normal_speed;
        r->contact_vel_rel = q->contact_vel_rel;
        r->contact_omega_rel = q->contact_omega_rel;
    }
    /* as the check: where the store leaves the danger volumes is found from the motion alone
     * (t_clear also for a collision); the check ends at the first contact */
    r->left = r->left && q->left;
    r->t_clear = r->left ? fmax(r->t_clear, q->t_clear) : NAN;
    r->t_end = r->collision ? r->contact.t : fmax(r->t_end, q->t_end);
    if (r->collision) {
        r->margin_violated = r->margin_violated && r->margin.t <= r->t_end;
    }
    return first;
}

/* Events of q before the end of the folded check. */
static void fold_events(jt_clear_traj_result *r, int p, const jt_clear_traj_result *q)
{
    if (q->margin_violated && q->margin.t <= r->t_end &&
        (!r->margin_violated || q->margin.t < r->margin.t)) {
        r->margin_violated = true;
        r->margin = on_part(q->margin, p);
    }
    if (!r->collision && q->min.distance < r->min.distance) {
        r->min = on_part(q->min, p);
    }
    r->min_bound = isnan(r->min_bound) ? q->min_bound : fmin(r->min_bound, q->min_bound);
    if (!r->collision && q->passed && (!r->passed || q->pass.distance < r->pass.distance)) {
        r->passed = true;
        r->pass = on_part(q->pass, p);
    }
    if (q->carriage.distance < r->carriage.distance || isnan(r->carriage.distance)) {
        r->carriage = on_part(q->carriage, p);
    }
    r->danger.lo =
        (jt_vec3){fmin(r->danger.lo.x, q->danger.lo.x), fmin(r->danger.lo.y, q->danger.lo.y),
                  fmin(r->danger.lo.z, q->danger.lo.z)};
    r->danger.hi =
        (jt_vec3){fmax(r->danger.hi.x, q->danger.hi.x), fmax(r->danger.hi.y, q->danger.hi.y),
                  fmax(r->danger.hi.z, q->danger.hi.z)};
    r->checks += q->checks;
}

/* Sample i of a series when it is at time t (the series share their times from 0 every
 * series_dt; a check's last one may be its end, off that grid). */
static bool at_time(const jt_clear_traj_result *x, int i, double t)
{
    return i < x->n_history && x->history_t[i] == t;
}

/* The times: those of the check that ended at the first contact, else the longer series. */
static const jt_clear_traj_result *times_of(const jt_clear_traj_result *r,
                                            const jt_clear_traj_result *q, bool q_contact)
{
    if (r->collision) {
        return q_contact ? q : r;
    }
    return r->n_history >= q->n_history ? r : q;
}

/* The distance held to: the smaller of the two where both have one; part p's own from q. */
static jt_status fold_history(jt_clear_traj_result *r, int p, const jt_clear_traj_result *q,
                              bool q_contact, jt_error *err)
{
    const jt_clear_traj_result *src = times_of(r, q, q_contact);
    int n = src->n_history;
    while (n > 0 && src->history_t[n - 1] > r->t_end) {
        n--;
    }
    if (n == 0) {
        return JT_OK;
    }
    size_t np = (size_t)r->n_parts;
    double *ht = malloc(sizeof *ht * (size_t)n), *hd = malloc(sizeof *hd * (size_t)n);
    double *hp = r->history_part_d != NULL ? malloc(sizeof *hp * np * (size_t)n) : NULL;
    if (ht == NULL || hd == NULL || (r->history_part_d != NULL && hp == NULL)) {
        free(ht);
        free(hd);
        free(hp);
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for the distance history");
    }
    memcpy(ht, src->history_t, sizeof *ht * (size_t)n);
    for (int i = 0; i < n; i++) {
        bool in_r = at_time(r, i, ht[i]), in_q = at_time(q, i, ht[i]);
        hd[i] = fmin(in_r ? r->history_d[i] : INFINITY, in_q ? q->history_d[i] : INFINITY);
        for (size_t k = 0; hp != NULL && k < np; k++) {
            bool own = (int)k == p;
            const double *d = own ? q->history_part_d : r->history_part_d;
            size_t at = own ? (size_t)i : k * (size_t)r->n_history + (size_t)i;
            hp[k * (size_t)n + (size_t)i] = d != NULL && (own ? in_q : in_r) ? d[at] : NAN;
        }
    }
    free(r->history_t);
    free(r->history_d);
    free(r->history_part_d);
    r->history_t = ht;
    r->history_d = hd;
    r->history_part_d = hp;
    r->n_history = n;
    return JT_OK;
}

jt_status jt_clear_traj_result_fold_part(jt_clear_traj_result *r, int p,
                                         const jt_clear_traj_result *q, jt_error *err)
{
    if (p < 0 || p >= r->n_parts || q->n_parts != 1) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "",
                       "expected a part of the check (0 to %d) "
                       "and a check of one part, got part %d and %d parts",
                       r->n_parts - 1, p, q->n_parts);
    }
    r->parts[p] = q->parts[0];
    r->parts[p].interface = false;
    bool q_contact = fold_contact(r, p, q);
    fold_events(r, p, q);
    jt_status st = fold_history(r, p, q, q_contact, err);
    r->verdict = !isfinite(r->t_separation) ? JT_CLEAR_HANG_UP
                 : r->collision             ? JT_CLEAR_COLLISION
                 : r->margin_violated       ? JT_CLEAR_MARGIN
                 : !r->left                 ? JT_CLEAR_UNDETERMINED
                                            : JT_CLEAR_CLEAR;
    if (r->collision) { /* as the check: the contact is the minimum and the pass */
        r->min = r->pass = r->contact;
        r->passed = true;
        r->min_bound = 0.0;
    }
    return st;
}
