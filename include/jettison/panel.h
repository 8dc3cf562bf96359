/* Aerodynamics without CFD: the potential flow around the helicopter's fuselage by a
 * constant-strength source panel method (Hess & Smith; Katz & Plotkin ch. 10), and from it the
 * fuselage's difference vector at a store's mount (docs/estimate-panel.md, docs/frames.md "The
 * fuselage difference vector").
 *
 * One flat triangle of the mesh is one panel with a uniform source density. The normal velocity
 * vanishes at every panel's centroid: A sigma = -U_inf . n, factored once (LAPACK LU) and solved
 * for the three unit freestreams along body x, y, z; any other freestream is their linear
 * combination, so one build serves every inflow direction. A jt_panel is immutable after build:
 * any number of threads may query it.
 *
 * The influence matrix is dense (8 n^2 bytes, LU in ~ n^3 / 1.5 flops): a few thousand panels
 * describe a fuselage's potential flow well at the distances a mount sits from it, while a
 * 200k-triangle clearance mesh does not fit. Give the build a coarser mesh of the same surface
 * (the clearance mesh stays for clearance); max_panels guards against a mistake. */
#ifndef JETTISON_PANEL_H
#define JETTISON_PANEL_H

#include "jettison/core.h"
#include "jettison/mesh.h"

typedef struct jt_panel jt_panel; /* opaque, immutable after jt_panel_build */

typedef struct jt_panel_opts {
    const int *parts; /* indices of the mesh's parts to panel (borrowed); NULL: every part */
    int n_parts;      /* entries of parts */
    int max_panels;   /* refuse more (JT_ERR_INPUT); default 12000 (1.2 GB of matrix) */
    double far_ratio; /* a panel farther than far_ratio times its longest side acts as a
                         point source at its centroid: default 10 (that panel's velocity within
                         ~0.06 / far_ratio^2 = 6e-4 of the exact one); 0: exact everywhere */
    jt_sink sink;     /* warnings (an inside-out part flipped); may be empty */
} jt_panel_opts;

JT_API jt_panel_opts jt_panel_opts_default(void);

/* What a build found and did. */
typedef struct jt_panel_report {
    int panels;
    double area;          /* m2, of the panels */
    double volume;        /* m3, the body's (positive: outward normals) */
    double max_diameter;  /* m, the largest panel's longest side */
    int flipped_parts;    /* parts that were inside out and were flipped */
    double net_source[3]; /* sum sigma_j A_j / (|U_inf| area) for the unit freestreams along
                             x, y, z: 0 for a closed body (a check of the solution) */
    double max_normal[3]; /* max |U . n| / |U_inf| after the solve, at up to 256 centroids
                             spread over the surface, for x, y, z */
    double seconds_assemble, seconds_factor; /* wall-clock time of the two stages */
} jt_panel_report;

/* Panels the selected parts of m (body axes, metres). Every selected part must be closed,
 * manifold and consistently oriented: JT_ERR_INPUT names the part and its open, non-manifold
 * or misoriented edge count; an inside-out part (negative volume) is flipped with a warning.
 * More than max_panels panels is JT_ERR_INPUT (with the matrix's size); a singular matrix
 * (coincident panels) is JT_ERR_NUMERIC. opts may be NULL (defaults). */
JT_API jt_status jt_panel_build(const jt_mesh *m, const jt_panel_opts *opts, jt_panel **out,
                                jt_error *err);
JT_API void jt_panel_destroy(jt_panel *p);
JT_API const jt_panel_report *jt_panel_get_report(const jt_panel *p);

/* The disturbance matrix at a point (body axes, m): the velocity the body adds there is
 * W u_inf for the freestream u_inf (the air's velocity relative to the body, body axes), so the
 * local velocity is u_inf + W u_inf, exactly linear in u_inf. A point inside the body (solid
 * angle of the surface below -2 pi, seen from the side the normals leave) is JT_ERR_INPUT; on
 * the surface the result is not defined. */
JT_API jt_status jt_panel_disturbance(const jt_panel *p, jt_vec3 point, jt_mat3 *w, jt_error *err);

/* The local air velocity (m/s, body axes) at point for the freestream inflow_body (m/s, the
 * air's velocity relative to the body far away, body axes). */
JT_API jt_status jt_panel_velocity(const jt_panel *p, jt_vec3 inflow_body, jt_vec3 point,
                                   jt_vec3 *v, jt_error *err);

/* The difference vector dv = (U - U_inf) / |U_inf| at point for the helicopter's inflow angles
 * (deg): U_inf = -V d(alpha, beta) (docs/frames.md), so dv = -W d. */
JT_API jt_status jt_panel_difference_vector(const jt_panel *p, jt_vec3 point, double alpha_deg,
                                            double beta_deg, jt_vec3 *dv, jt_error *err);

/* Writes the samples CSV of a difference-vector polar at the n directions angles_deg
 * ((alpha, beta) in degrees; jt_estimate_sphere_grid gives the sphere): '#' lines saying what
 * made it, then jt_estimate_write_samples's header and rows (dvx,dvy,dvz), crash-safely. Read it
 * back with `jettison polar build --samples path --kind difference-vector`. */
JT_API jt_status jt_panel_difference_vector_samples(const jt_panel *p, jt_vec3 point,
                                                    const double (*angles_deg)[2], int n,
                                                    const char *path, jt_error *err);

/* ---- the field tabulated on a lattice (docs/estimate-panel.md, "The field along a flight") ----
 *
 * A direct query costs O(panels); a store's flight asks for W at its c.g. and its strip stations
 * at every force evaluation. jt_panel_field tabulates W once at the nodes of a regular lattice
 * (a box, axes of the panels' frame) and interpolates the nine entries trilinearly in a cell
 * whose centre is more than near_cells cell diagonals from the surface (the distance to the
 * nearest panel, less half the diagonal from a node); a cell nearer the surface, a
 * point outside the box and a cell with a node inside the body are evaluated directly, but for
 * a cell wholly inside (every node inside, none within a diagonal of the surface): 0. Every
 * node is computed on its own by the same sum, so the table is the same to the bit whatever the
 * thread count (OpenMP over nodes); immutable after build, any number of threads may query it. */
typedef struct jt_panel_field jt_panel_field; /* opaque, immutable after build */

typedef struct jt_panel_field_opts {
    jt_vec3 lo, hi;    /* m: the lattice's box (lo < hi along each axis) */
    double spacing;    /* m: the nodes' spacing (each axis rounds it down to fit the box):
                          default 0.15 */
    double near_cells; /* cell diagonals from the surface below which a cell is evaluated
                          directly: default 2 */
    int max_nodes;     /* refuse more (JT_ERR_INPUT): default 2,000,000 (144 MB of table) */
} jt_panel_field_opts;

JT_API jt_panel_field_opts jt_panel_field_opts_default(void);

typedef struct jt_panel_field_report {
    int nodes[3];        /* along x, y, z */
    long cells, tabulated; /* cells, and those interpolated */
    long nodes_inside;   /* nodes inside the body */
    double seconds;      /* wall-clock time of the build */
} jt_panel_field_report;

/* Tabulates p's W over the box (p is borrowed: it must outlive the field). JT_ERR_INPUT for an
 * empty box, a spacing <= 0 or more than max_nodes nodes (with the count). */
JT_API jt_status jt_panel_field_build(const jt_panel *p, const jt_panel_field_opts *opts,
                                      jt_panel_field **out, jt_error *err);
JT_API void jt_panel_field_destroy(jt_panel_field *f);
JT_API const jt_panel_field_report *jt_panel_field_get_report(const jt_panel_field *f);

/* W at point (as jt_panel_disturbance): from the table where the point's cell is tabulated,
 * else directly. Returns false, with W = 0, for a point inside the body (there the field is not
 * defined; never an error: a store inside the fuselage is a collision, found elsewhere). */
JT_API bool jt_panel_field_at(const jt_panel_field *f, jt_vec3 point, jt_mat3 *w);
/* Whether point's cell is answered from the table: interpolated, or wholly inside the body
 * (false: summed directly, or outside the box). */
JT_API bool jt_panel_field_tabulated(const jt_panel_field *f, jt_vec3 point);

#endif
