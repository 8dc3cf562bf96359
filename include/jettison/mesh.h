/* Step 3: triangle meshes of the helicopter and the store, their load-time checks and the mass
 * properties of a closed store mesh (docs/clearance.md, "Meshes").
 *
 * A jt_mesh is immutable once loaded: any number of threads may query it. It is made of named
 * parts (fuselage, tail boom, ...), from the groups/solids/meshes of one file or from several
 * files. Coordinates are metres in the frame the caller asked for (the helicopter's body axes
 * for a helicopter, store axes for a store): p = R (scale * p_file) + t per file. */
#ifndef JETTISON_MESH_H
#define JETTISON_MESH_H

#include "jettison/core.h"

typedef struct jt_mesh jt_mesh; /* opaque, immutable */

/* One input file. Fields left zero take their defaults (jt_mesh_source_default). */
typedef struct jt_mesh_source {
    const char *path; /* borrowed for the call; STL (ASCII/binary), OBJ, PLY, glTF, ... */
    const char *name; /* part name when the file holds one group; the prefix "name/" of its
                         groups' names when it holds several; NULL: the file's own names */
    double scale;     /* metres per file unit (0.001 for mm); 0 means opts->scale */
    bool transform;   /* apply frame_from_file and origin below (else identity) */
    jt_mat3 frame_from_file; /* proper rotation into the mesh's frame */
    jt_vec3 origin;          /* m, where the file's origin lands, in the mesh's frame */
} jt_mesh_source;

typedef struct jt_mesh_opts {
    double scale;   /* metres per file unit for sources that do not set theirs; default 1 */
    jt_sink sink;   /* warnings (units hint, open or non-manifold edges); may be empty */
} jt_mesh_opts;

JT_API jt_mesh_opts jt_mesh_opts_default(void);

/* One part: its name, the file it came from and its load-time checks. Edges are counted on
 * the part's own vertices welded by exact position; a part need not be closed. */
typedef struct jt_mesh_part {
    char name[128];
    char path[512];
    int triangles;     /* kept */
    int degenerate;    /* dropped: a repeated vertex or zero area (|e1 x e2| <= 1e-12 |e|max^2) */
    int ignored;       /* point and line primitives of the file, not facets: ignored */
    int open_edges;    /* edges of one triangle only (0 for a closed surface) */
    int nonmanifold_edges; /* edges shared by more than two triangles */
    int misoriented_edges; /* edges two triangles run the same way (inconsistent normals) */
    jt_vec3 bbox_min, bbox_max; /* m */
} jt_mesh_part;

/* The whole mesh: the parts' counts summed, and the overall box. */
typedef struct jt_mesh_report {
    int triangles, vertices, parts, files;
    int degenerate, ignored, open_edges, nonmanifold_edges, misoriented_edges;
    jt_vec3 bbox_min, bbox_max; /* m */
    double largest_extent;      /* m: the largest side of the box */
    bool units_suspect;         /* largest_extent outside 0.1-100 m (warned on load) */
} jt_mesh_report;

/* Loads one file (all its groups as parts). Errors name the file, and the facet (0-based, in the
 * message) where one is at fault: JT_ERR_IO (missing, unreadable), JT_ERR_FORMAT (assimp could
 * not parse it), JT_ERR_INPUT (no triangles, NaN/Inf or beyond 1e6 m coordinates, a concave
 * polygon). opts may be NULL (defaults). */
JT_API jt_status jt_mesh_load(const char *path, const jt_mesh_opts *opts, jt_mesh **out,
                              jt_error *err);
/* Loads n files into one mesh; parts keep the order of the files, then of each file's groups. */
JT_API jt_status jt_mesh_load_sources(const jt_mesh_source *src, int n, const jt_mesh_opts *opts,
                                      jt_mesh **out, jt_error *err);
/* A mesh from arrays (generated geometry, tests): xyz[3 n_vertices] in metres, tri[3
 * n_triangles] 0-based vertex indices, tri_part[n_triangles] in [0, n_parts) (NULL: all part 0),
 * part_names[n_parts] (NULL: part0, part1, ...). A triangle's facet is its index in tri; the
 * same checks and drops as loading a file (the path is "(arrays)"). */
JT_API jt_status jt_mesh_from_arrays(const double *xyz, int n_vertices, const int *tri,
                                     int n_triangles, const int *tri_part,
                                     const char *const *part_names, int n_parts,
                                     const jt_mesh_opts *opts, jt_mesh **out, jt_error *err);
JT_API void jt_mesh_destroy(jt_mesh *m);
/* base with its part `part` replaced by piece's only part (its triangles, their facets, its
 * checks; the part keeps base's name): a part that changes shape per case without the cost
 * of rebuilding the other parts' bounding volumes (copies of base's arrays, and piece's own
 * tree). The other parts' triangles keep their order and come first, piece's follow. JT_ERR_USAGE
 * for a part out of range or a piece of several parts. */
JT_API jt_status jt_mesh_replace_part(const jt_mesh *base, int part, const jt_mesh *piece,
                                      jt_mesh **out, jt_error *err);

JT_API const jt_mesh_report *jt_mesh_get_report(const jt_mesh *m);
JT_API int jt_mesh_part_count(const jt_mesh *m);
JT_API const jt_mesh_part *jt_mesh_get_part(const jt_mesh *m, int i);

/* Vertices (x, y, z per vertex, m, welded by exact position) and triangles (three 0-based
 * vertex indices each, in the file's winding). Valid while the mesh lives. */
JT_API int jt_mesh_vertex_count(const jt_mesh *m);
JT_API const double *jt_mesh_vertices(const jt_mesh *m);
JT_API int jt_mesh_triangle_count(const jt_mesh *m);
JT_API const int *jt_mesh_triangles(const jt_mesh *m);
/* Triangle i's part index, and its facet in that part's file: 0-based, and for STL exactly the
 * file's facet order, kept when degenerate facets before it were dropped (docs/clearance.md). */
JT_API int jt_mesh_triangle_part(const jt_mesh *m, int i);
JT_API int jt_mesh_triangle_facet(const jt_mesh *m, int i);
JT_API jt_vec3 jt_mesh_vertex(const jt_mesh *m, int v);

/* Mass properties of a closed mesh of uniform density, in the mesh's frame. */
typedef struct jt_solid_props {
    double volume;      /* m3 */
    double mass;        /* kg */
    double density;     /* kg/m3 */
    jt_vec3 centroid;   /* m: the centre of gravity */
    jt_mat3 inertia;    /* kg m2, about the centroid, mesh axes: Ixx = int (y2 + z2) dm, and
                           products with their minus sign (Ixy = -int x y dm) */
    double principal[3]; /* kg m2, ascending */
    jt_mat3 principal_axes; /* column k is the unit axis of principal[k] (right-handed) */
    int flipped_parts;  /* parts that were inside out (negative volume) and were flipped */
} jt_solid_props;

/* Volume, centroid and inertia of the solid the mesh bounds (signed tetrahedra, exact to
 * rounding). Give mass > 0 or density > 0 (the other 0). Every part must be closed and
 * consistently oriented: JT_ERR_INPUT names the part and its open or misoriented edge count. A
 * part that is inside out is flipped, with a warning to sink (may be NULL). */
JT_API jt_status jt_mesh_mass_props(const jt_mesh *m, double mass, double density,
                                    const jt_sink *sink, jt_solid_props *out, jt_error *err);

#endif
