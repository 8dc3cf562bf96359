/* The uncertainty section inside (include/jettison/uncertainty.h, docs/uncertainty.md). */
#ifndef JETTISON_UQ_IMPL_H
#define JETTISON_UQ_IMPL_H

#include "jettison/uncertainty.h"

#include <stdint.h>

#define UQ_MAX_PARAMS 64
#define UQ_MAX_DEPTH 16
#define UQ_KEY_SIZE 128

typedef enum uq_dist { UQ_NORMAL, UQ_UNIFORM } uq_dist;

/* One step of a key's path: a map key or a list index. */
typedef struct uq_step {
    char name[64]; /* "" for an index */
    int index;     /* -1 for a map key */
} uq_step;

typedef struct uq_param {
    char key[UQ_KEY_SIZE]; /* canonical path: "store.release.ejectors[0].force" */
    uq_step path[UQ_MAX_DEPTH];
    int depth;
    char unit[32];  /* "" for a bare number */
    double nominal; /* in unit */
    uq_dist dist;
    double sigma;    /* normal, in unit (>= 0) */
    double truncate; /* normal, in sigmas; 0: not truncated */
    double from, to; /* uniform, in unit */
    int dim;         /* which of the spec's dimensions (draws) it takes */
    bool defaulted;  /* absent from the case: its nominal is the default table's */
} uq_param;

struct jt_uq_spec {
    int samples;
    uint64_t seed;
    int n;    /* parameters */
    int dims; /* independent draws: one per group, one per parameter outside groups */
    uq_param p[UQ_MAX_PARAMS];
    bool correlated;                     /* a correlation matrix (over the parameters) */
    bool per_state_sensitivity;          /* sensitivity: states (a file per state too) */
    double chol[UQ_MAX_PARAMS * UQ_MAX_PARAMS]; /* its lower Cholesky factor, row-major n x n */
};

/* uq_path.c: "a.b[2].c" into steps (false when malformed) and back to its canonical text. */
bool uq_path_parse(const char *text, uq_step *path, int *depth);
void uq_path_format(const uq_step *path, int depth, char *out, size_t size);

/* uq_sample.c */
double uq_norm_inv(double p); /* the standard normal's inverse CDF, p in (0, 1) */
double uq_norm_cdf(double z);
/* Lower Cholesky factor of the n x n row-major a into l (own loops: the same bits on every
 * machine); false when a is not positive definite. */
bool uq_cholesky(const double *a, int n, double *l);

#endif
