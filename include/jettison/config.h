/* The YAML configuration loader.
 *
 * A configuration file is read once into a tree of nodes that remember their line, column and
 * dotted path ("polar.reference.area"). Typed getters report wrong types and bad units with that
 * location; jt_cfg_check_keys reports unknown keys (a misspelt key is an error, never ignored).
 * The tree is immutable after loading; jt_cfg_merge makes a new one with overrides. */
#ifndef JETTISON_CONFIG_H
#define JETTISON_CONFIG_H

#include "jettison/core.h"
#include "jettison/units.h"

typedef struct jt_cfg jt_cfg;           /* a loaded document; owns all nodes */
typedef struct jt_cfg_node jt_cfg_node; /* a node inside it; valid while the jt_cfg lives */

typedef enum jt_cfg_kind { JT_CFG_SCALAR, JT_CFG_MAP, JT_CFG_SEQ } jt_cfg_kind;

/* Loads a YAML file (one document). Syntax errors carry the line and column. */
JT_API jt_status jt_cfg_load(const char *path, jt_cfg **out, jt_error *err);
/* Warns (to sink) of every file the YAML file at path names, directly or through a YAML file
 * it names, that resolves out of path's folder (an absolute path, "..", a symbolic link out):
 * such a file is read, but never silently. A value names a file when it is the path of an
 * existing regular file, relative to the folder of the file that holds it. Returns how many;
 * a file that cannot be read is not reported here (its loader does that). */
JT_API int jt_cfg_warn_outside(const char *path, const jt_sink *sink);
/* Parses YAML text; name is used as the path in messages. */
JT_API jt_status jt_cfg_parse(const char *text, size_t len, const char *name, jt_cfg **out,
                              jt_error *err);
JT_API void jt_cfg_destroy(jt_cfg *cfg);

/* A new document: base with overlay (a map node of another, or the same, document) merged over
 * its root. Maps merge key by key, recursively; any other value in overlay (scalar, sequence)
 * replaces base's value, as does a map over a non-map; keys new in overlay are appended after
 * base's keys. Every node of the result is a copy that keeps the line, column, file and field of
 * the document it came from (so a later complaint about an overridden value points at the
 * override). jt_cfg_path and jt_cfg_text of the result are base's. skip (NULL-terminated, may
 * be NULL) lists top-level keys of base left out of the result (a skipped key that overlay
 * also holds comes from overlay alone, appended). The result owns all it holds: it outlives
 * base and overlay's document. A NULL overlay is an empty map (an absent optional section);
 * any other non-map fails with JT_ERR_INPUT located at it. */
JT_API jt_status jt_cfg_merge(const jt_cfg *base, const jt_cfg_node *overlay,
                              const char *const *skip, jt_cfg **out, jt_error *err);
/* SHA-256 (hex) of n's canonical form: kinds, map keys sorted bytewise, sequence order kept,
 * scalar text exactly; not lines, columns, comments, quoting style or key order. NULL n hashes as
 * an empty map. */
JT_API void jt_cfg_node_hash(const jt_cfg_node *n, char hex[65]);
/* The same without the map entries whose key is in skip (NULL-terminated), at any depth: what a
 * result depends on when some keys only say how to report it. skip NULL: jt_cfg_node_hash. */
JT_API void jt_cfg_node_hash_except(const jt_cfg_node *n, const char *const *skip,
                                    char hex[65]);

JT_API const jt_cfg_node *jt_cfg_root(const jt_cfg *cfg);
JT_API const char *jt_cfg_path(const jt_cfg *cfg); /* file name given at load */
/* The whole file's bytes, for provenance (stored in outputs) and hashing. */
JT_API const char *jt_cfg_text(const jt_cfg *cfg, size_t *len);

JT_API jt_cfg_kind jt_cfg_node_kind(const jt_cfg_node *n);
JT_API int jt_cfg_node_line(const jt_cfg_node *n);   /* 1-based */
JT_API int jt_cfg_node_column(const jt_cfg_node *n); /* 1-based */
JT_API const char *jt_cfg_node_field(const jt_cfg_node *n); /* dotted path; "" for the root */
JT_API const char *jt_cfg_node_file(const jt_cfg_node *n);
/* Scalar text; NULL for maps and sequences. */
JT_API const char *jt_cfg_node_scalar(const jt_cfg_node *n);

/* Map lookup; NULL when the key is absent or n is not a map. */
JT_API const jt_cfg_node *jt_cfg_get(const jt_cfg_node *map, const char *key);
/* Number of entries of a map or sequence (0 for a scalar). */
JT_API int jt_cfg_size(const jt_cfg_node *n);
/* i-th item of a sequence, or i-th value of a map (in file order); NULL when out of range. */
JT_API const jt_cfg_node *jt_cfg_at(const jt_cfg_node *n, int i);
/* i-th key of a map (in file order); NULL otherwise. */
JT_API const char *jt_cfg_key_at(const jt_cfg_node *map, int i);

/* Fails with the location of the first key of map not listed in allowed (NULL-terminated), and
 * names the allowed keys. Fails also when map is not a map. */
JT_API jt_status jt_cfg_check_keys(const jt_cfg_node *map, const char *const *allowed,
                                   jt_error *err);

/* Typed getters for map[key]. When the key is absent: required -> JT_ERR_INPUT naming the key;
 * not required -> *out is left unchanged and JT_OK is returned (so set the default first).
 * Wrong types fail with JT_ERR_INPUT at the value's line and column. */
JT_API jt_status jt_cfg_string(const jt_cfg_node *map, const char *key, bool required,
                               const char **out, jt_error *err);
JT_API jt_status jt_cfg_double(const jt_cfg_node *map, const char *key, bool required,
                               double *out, jt_error *err);
JT_API jt_status jt_cfg_int(const jt_cfg_node *map, const char *key, bool required, int *out,
                            jt_error *err);
JT_API jt_status jt_cfg_bool(const jt_cfg_node *map, const char *key, bool required, bool *out,
                             jt_error *err);
/* One of the NULL-terminated names; *out is its index. The message lists the choices. */
JT_API jt_status jt_cfg_enum(const jt_cfg_node *map, const char *key, bool required,
                             const char *const *names, int *out, jt_error *err);
/* A quantity with a unit ("80 kt"), converted to si_unit; a bare number is in default_unit. */
JT_API jt_status jt_cfg_quantity(const jt_cfg_node *map, const char *key, bool required,
                                 const jt_units *u, const char *si_unit, const char *default_unit,
                                 double *out, jt_error *err);
/* A sequence of exactly n numbers, each with an optional unit ("[0.1, 0, -0.05] m" is not YAML:
 * write [0.1 m, 0 m, -0.05 m] or [0.1, 0, -0.05] with default_unit). */
JT_API jt_status jt_cfg_quantity_array(const jt_cfg_node *map, const char *key, bool required,
                                       const jt_units *u, const char *si_unit,
                                       const char *default_unit, double *out, int n,
                                       jt_error *err);

/* Fills err with a JT_ERR_INPUT located at node n. Returns JT_ERR_INPUT. */
JT_API jt_status jt_cfg_fail(const jt_cfg_node *n, jt_error *err, const char *fmt, ...)
    JT_PRINTF(3, 4);

/* An error about the file that node n names (a polar, a data set, a mesh: it cannot be opened
 * or read) placed at n, as jt_error_nest. Returns err->status. */
JT_API jt_status jt_cfg_nest(const jt_cfg_node *n, jt_error *err);
/* The same when the caller has only the document: the entry of cfg whose value, relative to
 * the folder of cfg's file, is err->path (the file a lower loader could not read) takes the
 * error; an error about another file, or at a line of its file, is left as it is. */
JT_API jt_status jt_cfg_locate_file(const jt_cfg *cfg, jt_error *err);

/* A CFD mesh's axes on the body it is of (docs/frames.md): the list [aft, right, up] names where
 * CFD x, y, z point (forward, aft, right, left, down, up), or {matrix: [[...], [...], [...]]}
 * gives body_from_cfd row by row. Anything but a proper rotation fails. */
JT_API jt_status jt_cfg_axes(const jt_cfg_node *n, jt_mat3 *body_from_cfd, jt_error *err);
/* A mesh file's axes (docs/clearance.md, "Axes and units"): the same words or matrix, naming
 * where file x, y, z point in the mesh's frame (helicopter or store axes), but a reflection is
 * allowed (det -1, such as [forward, left, down]: the part mirrored), *reflect set. Two words
 * along one line (a set that is not a permutation with signs) fail at the second word. */
JT_API jt_status jt_cfg_mesh_axes(const jt_cfg_node *n, jt_mat3 *frame_from_file, bool *reflect,
                                  jt_error *err);

#endif
