/* Step 3: triangle meshes of the helicopter and the store, their load-time checks and the mass
 * properties of a closed store mesh (docs/clearance.md, "Meshes").
 *
 * A jt_mesh is immutable once loaded: any number of threads may query it. It is made of named
 * parts (fuselage, tail boom, ...), from the groups/solids/meshes of one file or from several
 * files. Coordinates are metres in the frame the caller asked for (the helicopter's body axes
 * for a helicopter, store axes for a store): p = R (scale * p_file) + t per file. */
#ifndef JETTISON_MESH_H
#define JETTISON_MESH_H

#include "jettison/config.h"
#include "jettison/core.h"

typedef struct jt_mesh jt_mesh; /* opaque, immutable */

/* One input file. Fields left zero take their defaults (jt_mesh_source_default). */
typedef struct jt_mesh_source {
    const char *path; /* borrowed for the call; STL (ASCII/binary), OBJ, PLY, glTF, ... */
    const char *name; /* part name when the file holds one group; the prefix "name/" of its
                         groups' names when it holds several; NULL: the file's own names */
    double scale;     /* metres per file unit (0.001 for mm); 0 means opts->scale */
    bool transform;   /* apply frame_from_file and origin below (else identity) */
    jt_mat3 frame_from_file; /* orthonormal, into the mesh's frame: column j is file axis j. A
                                reflection (det -1, a mirrored part) has each triangle's
                                winding reversed, so that its normal still points out */
    jt_vec3 origin;          /* m, where the file's origin lands, in the mesh's frame */
    /* Which of the file's parts are loaded (docs/clearance.md, "Selecting parts"): fnmatch(3)
     * patterns, case-sensitive, on the names the file gives its parts (those `jettison mesh
     * info FILE` prints: no "name/" prefix). No include patterns: every part; else the parts one
     * of them matches. A part an exclude pattern matches is left out whatever the includes.
     * The load fails (JT_ERR_INPUT, field "FIELD.include[k]" or "FIELD.exclude[k]", the k-th
     * pattern) on an exclude pattern that matches none of the file's parts, or an include
     * pattern that selects none (no match, or only excluded parts): a typo would otherwise drop
     * a part unseen. */
    const char *const *include;
    int n_include;
    const char *const *exclude;
    int n_exclude;
    const char *field; /* FIELD above: where the caller read the source (a case file's key,
                          "clearance.helicopter[2]"), so that it can place the error; NULL: "" */
} jt_mesh_source;

/* A case's mesh entry's frame keys from its map `entry` into s (docs/clearance.md, "Axes and
 * units of a mesh entry"): `scale` (a length per file unit) or `units` (a length unit's name),
 * not both; `origin` (m); `attitude` (roll, pitch, yaw, bare deg) or `axes` (the cfd_axes
 * words, or {matrix: ...}: where the file's x, y, z point in the mesh's frame), not both. Keys
 * left out keep s's scale and give the identity frame; s->transform is set. A reflection is
 * allowed and warned of to sink (may be NULL: said elsewhere) at the axes' line. Fails
 * JT_ERR_INPUT at the offending key's line. Every reader of a mesh entry goes through this. */
JT_API jt_status jt_mesh_entry_frame(const jt_cfg_node *entry, const jt_units *u,
                                     const jt_sink *sink, jt_mesh_source *s, jt_error *err);

/* Whether src's patterns select the part the file names `name` (as above). *include gets the
 * index of the first include pattern that matches it (-1: none, or no include patterns),
 * *exclude that of the first exclude pattern (-1: none); either may be NULL. */
JT_API bool jt_mesh_source_selects(const jt_mesh_source *src, const char *name, int *include,
                                   int *exclude);
/* Fails as jt_mesh_load_sources would on src's patterns, given m: src's file loaded with no
 * patterns and no name (so that m's part names are the file's). For a listing of every part
 * with what the patterns make of it (`jettison mesh info --parts`). */
JT_API jt_status jt_mesh_check_patterns(const jt_mesh_source *src, const jt_mesh *m,
                                        jt_error *err);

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
    double thickness;  /* m: the spread of its vertices across the plane they spread least
                          from (0 for a flat part, up to rounding) */
    bool flat;         /* thickness within 1e-6 of the larger of its size and its distance from
                          the origin (a shadow plane, a rotor disc drawn as one polygon) */
    bool thin_shell;   /* open or flat: it has no inside, so it never contains anything (the
                          queries' containment test); distances to it are exact all the same */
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
