/* Private layout of jt_polar, shared by polar_build.c, polar_grid.c (lookup) and polar_h5.c. */
#ifndef JETTISON_POLAR_IMPL_H
#define JETTISON_POLAR_IMPL_H

#include "jettison/polar.h"

struct jt_polar {
    char name[128];
    /* grid: alpha_deg[i] = -90 + i step, beta_deg[j] = -180 + j step */
    int n_alpha, n_beta;
    double step_deg;
    double *alpha_deg, *beta_deg;
    double *values[JT_NCOEF]; /* values[k][i * n_beta + j] */

    /* reference values and frame */
    double area, length;
    jt_vec3 ref_point_cfd;
    jt_mat3 store_from_cfd;

    /* model and its figures */
    jt_interp_opts interp;
    char model_desc[JT_NCOEF][256]; /* jt_model_describe per coefficient */
    jt_cv_report cv;
    double max_gap_deg, gap_alpha_deg, gap_beta_deg;

    /* the samples the model was fitted to (mirrored ones flagged) */
    jt_samples samples;

    /* provenance */
    char *config_text;  /* may be NULL */
    char config_path[512];
    char version[64];   /* program version that built it */
};

/* Allocates an empty polar with the grid axes for step_deg (values zeroed). */
jt_status jt_polar_alloc(double step_deg, jt_polar **out, jt_error *err);

#endif
