/* Uncertainty of a case (issue 21, the foundation; docs/uncertainty.md): the case's
 * `uncertainty:` section read and checked against the case, its samples drawn (a Latin
 * hypercube from the seed, a pure function of the sample's index), each sample as an override of
 * the case, and the statistics of a probability of collision (Clopper-Pearson, Spearman's rank
 * correlation). The envelope run flies each sample (docs/uncertainty.md, "The run").
 *
 * Values are in the unit the case gives the nominal in ("300 kg": kg; "10 kN": kN; bare: the
 * number as written), so an override prints them back exactly. */
#ifndef JETTISON_UNCERTAINTY_H
#define JETTISON_UNCERTAINTY_H

#include "jettison/config.h"
#include "jettison/core.h"
#include "jettison/units.h"

#include <stddef.h>
#include <stdint.h>

typedef struct jt_uq_spec jt_uq_spec; /* a checked section; immutable, safe from many threads */

/* Reads section (the case's `uncertainty:` map) against root (the case document the values
 * perturb: a series' override merged already). Every refusal is JT_ERR_INPUT at the value's
 * file, line and field. section NULL: *out is NULL and JT_OK (no uncertainty). */
JT_API jt_status jt_uq_parse(const jt_cfg_node *section, const jt_cfg_node *root,
                             const jt_units *u, jt_uq_spec **out, jt_error *err);
JT_API void jt_uq_destroy(jt_uq_spec *s);

JT_API int jt_uq_samples(const jt_uq_spec *s);    /* N, per flight state */
JT_API int jt_uq_parameters(const jt_uq_spec *s); /* how many parameters */
/* Parameter i's key as the case names it ("store.release.ejectors[0].force"), its unit ("" for
 * a bare number) and nominal value in that unit; NULL and NaN out of range. */
JT_API const char *jt_uq_key(const jt_uq_spec *s, int i);
JT_API const char *jt_uq_unit(const jt_uq_spec *s, int i);
JT_API double jt_uq_nominal(const jt_uq_spec *s, int i);
JT_API uint64_t jt_uq_seed(const jt_uq_spec *s);
/* `sensitivity: states`: the run ranks the parameters per state too, not only over the
 * envelope (the default, `sensitivity: envelope`). */
JT_API bool jt_uq_per_state_sensitivity(const jt_uq_spec *s);
/* Parameter i's distribution as a JSON object ({"distribution": "normal", "sigma": ...,
 * "truncate": ...} or {"distribution": "uniform", "from": ..., "to": ...}, in its unit). */
JT_API void jt_uq_describe(const jt_uq_spec *s, int i, char *out, size_t size);

/* Sample j (0 <= j < N): one value per parameter, in each parameter's unit, into
 * values[jt_uq_parameters(s)]. A pure function of the spec and j: the same bits on any thread,
 * rank or machine. JT_ERR_USAGE when j is out of range. */
JT_API jt_status jt_uq_sample(const jt_uq_spec *s, int j, double *values, jt_error *err);

/* Value v of parameter i as the case reads it back exactly: the shortest decimal that is the
 * same double, then the parameter's unit ("1734.2 mm"; "0.9" without one): what
 * jt_uq_override writes; into out (size >= 80). */
JT_API void jt_uq_value_text(const jt_uq_spec *s, int i, double v, char *out, size_t size);

/* Sample j as YAML text (a flow map, NUL-terminated, malloc'd into *text) that jt_cfg_merge
 * over the case sets exactly the sample's values: a list on a key's path is given whole, the
 * case's own entries with the one value changed (jt_cfg_merge replaces lists whole). */
JT_API jt_status jt_uq_override(const jt_uq_spec *s, const jt_cfg_node *root, int j,
                                char **text, jt_error *err);

/* The regularized incomplete beta function I_x(a, b) (a, b > 0; x in [0, 1]) and its inverse
 * in x for p in [0, 1]; NaN for arguments outside. */
JT_API double jt_uq_beta_inc(double a, double b, double x);
JT_API double jt_uq_beta_inc_inv(double a, double b, double p);
/* Clopper-Pearson one-sided bounds for k events in n trials at confidence conf (0.95): low is
 * the one-sided lower bound (0 when k = 0), high the one-sided upper (1 when k = n); each
 * holds at conf on its own. 0 of 200 at 0.95: high = 1 - 0.05^(1/200) = 0.01487. */
JT_API jt_status jt_uq_clopper_pearson(int k, int n, double conf, double *low, double *high,
                                       jt_error *err);
/* Spearman's rank correlation of x and y (n >= 2), ties given their mean rank; NaN (JT_OK)
 * when either is constant. */
JT_API jt_status jt_uq_spearman(const double *x, const double *y, int n, double *rho,
                                jt_error *err);

#endif
