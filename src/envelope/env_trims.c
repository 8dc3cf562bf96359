/* The trims a run's phase A shares between a state's items (docs/uncertainty.md, "The run"):
 * the nominal and every sample whose helicopter case is the nominal's fly from one trim. A trim
 * is a pure function of the helicopter case and the state, so whichever thread makes it first
 * makes the same bits; the lock only keeps the copy whole. */
#include "envelope/env_trims.h"

#include <stdlib.h>
#include <string.h>

jt_status env_trims_create(const jt_envelope *e, env_trims **out, jt_error *err)
{
    *out = NULL;
    long n = 0;
    bool any = false;
    for (int s = 0; s < e->n_series; s++) {
        n += e->series[s].n_states;
        any = any || e->series[s].n_samples > 0;
    }
    if (!any) {
        return JT_OK; /* nothing to share: each state's one flight trims itself */
    }
    env_trims *t = calloc(1, sizeof *t);
    if (t != NULL) {
        t->first = calloc((size_t)e->n_series, sizeof *t->first);
        t->trim = calloc((size_t)(n > 0 ? n : 1), sizeof *t->trim);
        t->ready = calloc((size_t)(n > 0 ? n : 1), 1);
    }
    if (t == NULL || t->first == NULL || t->trim == NULL || t->ready == NULL ||
        pthread_mutex_init(&t->lock, NULL) != 0) {
        if (t != NULL) {
            free(t->first);
            free(t->trim);
            free(t->ready);
        }
        free(t);
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for %ld trims", n);
    }
    for (int s = 1; s < e->n_series; s++) {
        t->first[s] = t->first[s - 1] + e->series[s - 1].n_states;
    }
    *out = t;
    return JT_OK;
}

void env_trims_destroy(env_trims *t)
{
    if (t == NULL) {
        return;
    }
    pthread_mutex_destroy(&t->lock);
    free(t->first);
    free(t->trim);
    free(t->ready);
    free(t);
}

bool env_trims_get(env_trims *t, int s, int i, const jt_drop_case *c, const jt_trim_query *q,
                   jt_trim *out)
{
    long k = t->first[s] + i;
    pthread_mutex_lock(&t->lock);
    bool ready = t->ready[k] != 0;
    if (ready) {
        *out = t->trim[k];
    }
    pthread_mutex_unlock(&t->lock);
    if (ready) {
        return true;
    }
    jt_trim_opts o = jt_trim_opts_default();
    jt_error ignored = {0};
    if (jt_heli_case_trim(jt_drop_helicopter(c), q, &o, out, &ignored) != JT_OK) {
        return false; /* the flight trims itself and fails as it would alone */
    }
    pthread_mutex_lock(&t->lock);
    if (!t->ready[k]) {
        t->trim[k] = *out;
        t->ready[k] = 1;
        t->made++;
    }
    pthread_mutex_unlock(&t->lock);
    return true;
}

void env_trims_own(env_trims *t)
{
    pthread_mutex_lock(&t->lock);
    t->own++;
    pthread_mutex_unlock(&t->lock);
}
