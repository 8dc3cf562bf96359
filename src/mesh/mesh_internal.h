/* Private to the mesh files: the mesh's layout, and the triangle soup (mesh_soup.c) the importer fills before
 * the mesh is welded and checked (mesh.c). */
#ifndef JETTISON_MESH_INTERNAL_H
#define JETTISON_MESH_INTERNAL_H

#include "jettison/mesh.h"

#include "mesh/bvh.h"

struct jt_mesh {
    int n_vertices, n_triangles, n_parts;
    double *vertices; /* 3 per vertex */
    int *triangles;   /* 3 per triangle */
    int *tri_part, *tri_facet;
    jt_mesh_part *parts;
    jt_mesh_report report;
    bvh tree; /* built on load: the queries' bounding volumes */
};

/* Triangles as the importer finds them: 9 coordinates each (m, in the mesh's frame). */
typedef struct mesh_soup {
    double *xyz;
    int *part, *facet;
    int n, cap;
    jt_mesh_part *parts;
    int n_parts, parts_cap;
} mesh_soup;

/* Adds a part (or finds the one of that name and file); returns its index, or -1 (no memory). */
int mesh_soup_part(mesh_soup *s, const char *name, const char *path);
/* Appends one triangle unless it is degenerate (then counts it on its part). */
jt_status mesh_soup_add(mesh_soup *s, int part, int facet, const jt_vec3 p[3], jt_error *err);
void mesh_soup_free(mesh_soup *s);
/* Welds, counts edges, fills the report and warns; takes the soup's arrays (the soup is freed
 * either way). */
jt_status mesh_from_soup(mesh_soup *s, const jt_mesh_opts *opts, jt_mesh **out, jt_error *err);

/* The parts' boxes and the report from the triangles and the parts' counts; warns to
 * opts->sink. */
void mesh_fill_report(jt_mesh *m, const jt_mesh_opts *opts);

/* Cyclic Jacobi on a symmetric 3x3 matrix (a is overwritten): eigenvalues ascending, column k
 * of evec the unit eigenvector of eval[k], right-handed. Small, exact to rounding,
 * deterministic. */
void mesh_sym3_eigen(double a[3][3], double eval[3], double evec[3][3]);

/* What a source's patterns did over one file (mesh_select.c): per include pattern the parts it
 * matched and those it selected, per exclude pattern the parts it matched; parts selected. */
typedef struct mesh_tally {
    int *counts; /* include matched [n_include], selected [n_include], exclude matched */
    int selected;
} mesh_tally;

jt_status mesh_tally_init(mesh_tally *t, const jt_mesh_source *src, jt_error *err);
/* Whether src selects the part the file names `name`, counted on the patterns. */
bool mesh_tally_part(mesh_tally *t, const jt_mesh_source *src, const char *name);
/* Fails (field "include[k]" or "exclude[k]") on the first pattern that selected nothing, and
 * when nothing is selected; names: a few of the file's part names, for the message. */
jt_status mesh_tally_check(const mesh_tally *t, const jt_mesh_source *src, const char *names,
                           jt_error *err);
void mesh_tally_free(mesh_tally *t);

/* Reads one source's triangles into the soup (assimp, serialised). */
jt_status mesh_import(const jt_mesh_source *src, double scale, mesh_soup *s, jt_error *err);

#endif
