/* Aerodynamic estimates without CFD (docs/estimate.md).
 *
 * Store section: the six coefficients of a body of revolution at any inflow direction by
 * Jorgensen's semi-empirical method (NASA TR R-474, 1977), written as the polar stage's samples
 * CSV so that `jettison polar build --samples` makes the polar exactly as from CFD results.
 * All lengths in metres, areas m2, volumes m3, angles in the CSV in degrees. */
#ifndef JETTISON_ESTIMATE_H
#define JETTISON_ESTIMATE_H

#include "jettison/core.h"
#include "jettison/samples.h" /* jt_polar_kind: what the samples CSV holds */

/* ---- store: bodies of revolution (Jorgensen) ---- */

/* The shape of the nose or of the tail (boattail) between the cylinder and the end. */
typedef enum jt_end_shape {
    JT_END_OGIVE,  /* tangent ogive: a circular arc tangent to the cylinder */
    JT_END_CONE,   /* straight line */
    JT_END_ELLIPSE /* quarter ellipse (a hemisphere when its length is the radius) */
} jt_end_shape;

/* A nose - cylinder - tail body, nose tip at x = 0, x aft. */
typedef struct jt_body_shape {
    double length;           /* m, nose tip to base, > 0 */
    double diameter;         /* m, of the cylinder (the largest), > 0 */
    double nose_length;      /* m, >= 0; the nose is pointed */
    jt_end_shape nose_shape; /* default ogive */
    double tail_length;      /* m, >= 0; nose_length + tail_length <= length */
    jt_end_shape tail_shape; /* default ogive */
    double base_diameter;    /* m, at x = length, 0 (closed) ... diameter */
} jt_body_shape;

/* What the method needs of a body: integrals of its radius r(x). */
typedef struct jt_body_props {
    double length;        /* m, l */
    double diameter;      /* m, largest, d (fineness l/d picks eta) */
    double volume;        /* m3, V = int pi r^2 dx */
    double base_area;     /* m2, A_b = pi r(l)^2 */
    double planform_area; /* m2, A_p = int 2 r dx */
    double planform_x;    /* m behind the nose tip, x_p = int 2 r x dx / A_p */
} jt_body_props;

/* Radius of the shape at x (m); 0 outside [0, length]. */
JT_API double jt_body_shape_radius(const jt_body_shape *s, double x);
/* Checks the shape (fails with JT_ERR_INPUT naming the field, e.g. "store.tail.length") and
 * integrates it (a fine piecewise-linear profile through jt_body_props_from_profile). */
JT_API jt_status jt_body_props_from_shape(const jt_body_shape *s, jt_body_props *out,
                                          jt_error *err);
/* From a profile: n >= 2 points (x[i], r[i]) with x increasing from 0 and r >= 0, joined by
 * straight lines (cones); the integrals are exact for that polyline. */
JT_API jt_status jt_body_props_from_profile(const double *x, const double *r, int n,
                                            jt_body_props *out, jt_error *err);

/* Cross-flow drag coefficient of the circular cylinder, by Reynolds regime of the cross flow. */
typedef enum jt_cdn_regime {
    JT_CDN_SUBCRITICAL,   /* 1.2: Jorgensen's value, Re_D sin(alpha_c) below ~2e5 */
    JT_CDN_SUPERCRITICAL, /* 0.5: above the drag crisis (~0.3 at it, 0.4-0.7 beyond) */
    JT_CDN_GIVEN          /* the value in jt_store_estimate.cdn */
} jt_cdn_regime;
JT_API double jt_estimate_cdn(jt_cdn_regime regime, double given);

/* Jorgensen's finite-length factor eta of the cross-flow drag for fineness ratio l/d (a fit of
 * his table: 0.59 at 3, 0.68 at 10, 0.82 at 40); clamped to fineness [1, 60]. */
JT_API double jt_estimate_eta(double fineness);

/* The inputs of the method; from jt_store_estimate_default(), then field by field. */
typedef struct jt_store_estimate {
    jt_body_props body;
    double ref_area;      /* m2, A_r; 0: the largest cross-section pi d^2 / 4 (default) */
    double ref_length;    /* m, l_r; 0: the body length (default) */
    double moment_x;      /* m behind the nose tip, x_m: the store axes' origin; NaN: l / 2 */
    jt_cdn_regime regime; /* default JT_CDN_SUBCRITICAL */
    double cdn;           /* used with JT_CDN_GIVEN, >= 0 */
    double eta;           /* NaN (default): jt_estimate_eta(l / d); else 0 ... 1 */
    double ca0;           /* axial force coefficient nose first (alpha_c = 0), on A_r;
                             NaN (default) must be set */
    double ca180;         /* the same base first (alpha_c = 180 deg); NaN (default): ca0 */
} jt_store_estimate;

JT_API jt_store_estimate jt_store_estimate_default(void);
/* Checks e (JT_ERR_INPUT naming the field) and resolves its defaults (reference values,
 * moment point, eta, cdn, ca180) into *out, which jt_estimate_body_coeffs then takes. */
JT_API jt_status jt_store_estimate_resolve(const jt_store_estimate *e, jt_store_estimate *out,
                                           jt_error *err);
/* Reads a store-estimate file (YAML, docs/estimate.md) into *out from
 * jt_store_estimate_default(): store {length, diameter, nose {shape: ogive|cone|ellipse,
 * length}, tail {shape, length, base_diameter}} or store {profile: [[x, r], ...]}; reference
 * {area, length, moment_point}; aero {axial_force (required), axial_force_base_first,
 * cross_flow_drag: subcritical|supercritical|a number, eta: auto|a number}. Lengths take unit
 * strings (bare: m). Every key is checked and the result must resolve
 * (jt_store_estimate_resolve); errors name the file, line and field. */
JT_API jt_status jt_store_estimate_load(const char *path, jt_store_estimate *out, jt_error *err);
/* The same, and where the body leaves the method's range (Jorgensen's is for slender bodies
 * with pointed noses: an ellipse nose or tail, a profile whose nose rises steeper than 45
 * deg, a fineness ratio l/d below 3) a warning to sink (may be NULL) at the key that says it,
 * once each. The file is read all the same. */
JT_API jt_status jt_store_estimate_read(const char *path, const jt_sink *sink,
                                        jt_store_estimate *out, jt_error *err);

/* CX CY CZ Cl Cm Cn (store axes about x_m, on A_r and l_r; docs/frames.md) for the inflow
 * direction (alpha, beta) in degrees; e must be resolved. Pure; thread-safe. */
JT_API void jt_estimate_body_coeffs(const jt_store_estimate *e, double alpha_deg, double beta_deg,
                                    double c[6]);
/* The same for n directions angles_deg[i] = {alpha, beta}; fails when e does not resolve. */
JT_API jt_status jt_estimate_store_samples(const jt_store_estimate *e,
                                           const double (*angles_deg)[2], int n, double (*c)[6],
                                           jt_error *err);
/* The damping derivatives of the body by slender-body theory (docs/estimate.md, "Damping"), per
 * radian of p l_r / 2V, q l_r / 2V and r l_r / 2V, on A_r and l_r, about x_m, as the case file's
 * store.damping takes them. In a pitching (or yawing) body the apparent-mass terms of the
 * rotation and of the incidence rate cancel but for the base's: Cmq + Cmalpha_dot = Cnr +
 * Cnbeta_dot = -4 (A_b / A_r) ((l - x_m) / l_r)^2, zero for a pointed body; a body of revolution
 * without fins has no roll damping (Clp = 0). The viscous cross-flow's damping, quadratic in the
 * rate, is not in them: an estimate that errs towards less damping. e must be resolved. */
typedef struct jt_store_damping {
    double clp, cmq, cnr;
} jt_store_damping;
JT_API jt_store_damping jt_estimate_store_damping(const jt_store_estimate *e);

/* Every direction of the sphere once on a step_deg grid (step >= 0.1 deg, dividing 90), the
 * inflow directions both estimates sample: alpha in (-90, 90] (alpha = -90 repeats alpha = 90
 * with beta -> 180 - beta), beta in (-180, 180], and at beta = +-90 (one direction whatever
 * alpha) only alpha = 0. Row by row in alpha, then beta; 0 and +-90 are exact. *out is malloc'd
 * (free it), (alpha_deg, beta_deg) per row; *n its count, 8 m^2 - 4 m + 2 for m = 90 / step. */
JT_API jt_status jt_estimate_sphere_grid(double step_deg, double (**out)[2], int *n, jt_error *err);
typedef struct jt_samples_reference jt_samples_reference; /* jettison/polar.h */
/* The reference the coefficients of e (resolved) are based on, as the samples CSV states it for
 * `polar build --samples` (jt_samples_reference_format): the area A_r, the length l_r, and the
 * moment point x_m as a point in store axes (x forward) from the nose tip, (-x_m, 0, 0). The
 * values are e's own doubles (the point's x is 0 - x_m: exact). */
JT_API void jt_estimate_store_reference(const jt_store_estimate *e, jt_samples_reference *out);
/* Writes the samples CSV a polar is built from (`polar build --samples`, docs/polar.md "CSV
 * samples"): "# " comment lines (comment may be NULL or hold several lines), the header
 * case,alpha_deg,beta_deg and the kind's components (CX..Cn, store axes; or dvx,dvy,dvz,
 * helicopter body axes), one row per direction with 17 significant digits; values holds n rows
 * of jt_kind_components(kind) numbers. Written to a temporary file and renamed. */
JT_API jt_status jt_estimate_write_samples(const char *path, const char *comment,
                                           jt_polar_kind kind, const double (*angles_deg)[2],
                                           const double *values, int n, jt_error *err);

#endif
