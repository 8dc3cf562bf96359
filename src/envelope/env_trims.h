/* Private to src/envelope: the trims phase A shares between a state's nominal flight and its
 * uncertainty's samples (env_trims.c). */
#ifndef JT_ENV_TRIMS_H
#define JT_ENV_TRIMS_H

#include "envelope/env_case.h"

#include <pthread.h>

typedef struct env_trims {
    pthread_mutex_t lock;
    long *first;          /* [series]: the slot of its state 0 */
    jt_trim *trim;        /* [every state of every series] */
    unsigned char *ready; /* the same: made */
    long made;            /* trims made here (the rest were shared) */
    long own;             /* flights that trimmed themselves (a trim input sampled) */
} env_trims;

/* NULL (and JT_OK) when no series has an uncertainty: nothing to share. */
jt_status env_trims_create(const jt_envelope *e, env_trims **out, jt_error *err);
void env_trims_destroy(env_trims *t);
/* The trim of state i of series s for drop case c (the series' own, or a sample's whose
 * helicopter case is the same), made once; false when it cannot be made. */
bool env_trims_get(env_trims *t, int s, int i, const jt_drop_case *c, const jt_trim_query *q,
                   jt_trim *out);

/* A flight of the phase trims itself (counted). */
void env_trims_own(env_trims *t);

#endif
