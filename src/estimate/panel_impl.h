/* Private to the panel method: the influence of one constant-source flat triangle, and the
 * built method that the field's lattice reads. */
#ifndef JETTISON_PANEL_IMPL_H
#define JETTISON_PANEL_IMPL_H

#include "jettison/panel.h"

/* One panel: its corners counter-clockwise seen from outside, unit outward normal, centroid,
 * area and longest side. */
typedef struct jt_tri_panel {
    jt_vec3 q[3];
    jt_vec3 n, c;
    double area, diameter;
} jt_tri_panel;

/* Fills n, c, area and diameter from q. */
void jt_tri_panel_init(jt_tri_panel *t);

/* Velocity at p induced by a unit source density on t (potential -1/(4 pi) int dS / r), exact
 * for the flat triangle; *omega gets the solid angle t subtends at p (positive on the side n
 * points to). p on t's plane inside t is the limit from outside (omega = 2 pi). */
jt_vec3 jt_tri_source_exact(const jt_tri_panel *t, jt_vec3 p, double *omega);

/* The same, the panel lumped into a point source at its centroid (the far field). */
jt_vec3 jt_tri_source_far(const jt_tri_panel *t, jt_vec3 p, double *omega);

/* Exact within far_ratio diameters of the centroid, the point source beyond. */
jt_vec3 jt_tri_source(const jt_tri_panel *t, jt_vec3 p, double far_ratio, double *omega);

/* The built panel method (panel.c), read by the field's lattice (panel_field.c). */
struct jt_panel {
    int n;
    jt_tri_panel *t;
    double *sigma; /* sigma[k n + j]: panel j's source density for the unit freestream e_k */
    double far_ratio;
    jt_panel_report rep;
};

/* W at x (the disturbance matrix of jt_panel_disturbance) and the solid angle the whole surface
 * subtends there (0 outside, -4 pi inside), without judging it. */
jt_mat3 jt_panel_induced(const jt_panel *p, jt_vec3 x, double *omega);

#endif
