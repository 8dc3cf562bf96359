/* Step 3: exact distance, margin and collision queries between two rigid meshes, and their use
 * along a trajectory (docs/clearance.md, "Queries").
 *
 * Mesh A is fixed (the helicopter, in its body axes); mesh B (the store) is placed in A's frame
 * by a pose: p_A = rot p_B + pos. Each mesh carries a bounding-volume hierarchy per part, built
 * once when it is loaded, so a query costs O(log n) for well-separated bodies. Queries read the
 * meshes only: any number of threads may query the same meshes at once. */
#ifndef JETTISON_CLEARANCE_H
#define JETTISON_CLEARANCE_H

#include "jettison/mesh.h"
#include "jettison/trajectory.h"

/* B's placement in A's frame: p_A = rot p_B + pos (rot a proper rotation). */
typedef struct jt_pose {
    jt_mat3 rot;
    jt_vec3 pos; /* m */
} jt_pose;

/* The pose of a body whose axes are q (child-to-parent, scalar first) at pos. */
JT_API jt_pose jt_pose_make(jt_vec3 pos, jt_quat q);

/* A POSES file (`jettison distance`, docs/cli.md): one pose of B in A's frame a line, 7 numbers
 * "x y z qw qx qy qz" (a unit quaternion, scalar first) or 12 "x y z r00 ... r22" (a row-major
 * rotation), separated by blanks (C locale); '#' starts a comment, blank lines are skipped.
 * A quaternion or matrix within 1e-6 of a rotation is made exact; further off, a token that is
 * not a finite number, a count other than 7 or 12, or a file without poses is an error naming
 * the file, line, column and field "pose" (JT_ERR_FORMAT or JT_ERR_INPUT; JT_ERR_IO: the file).
 * On error *out is empty. Free with jt_poses_free. */
typedef struct jt_pose_line {
    jt_pose pose;
    int line; /* 1-based, in the file */
} jt_pose_line;
typedef struct jt_poses {
    jt_pose_line *p; /* in the file's order */
    int n;
} jt_poses;
JT_API jt_status jt_poses_load(const char *path, jt_poses *out, jt_error *err);
JT_API void jt_poses_free(jt_poses *l);

typedef enum jt_query_mode {
    JT_QUERY_DISTANCE, /* the exact minimum distance, its points, triangles and parts */
    JT_QUERY_WITHIN,   /* is the distance below the margin? stops at the first pair that is */
    JT_QUERY_COLLIDE   /* do the bodies touch? stops at the first touching pair */
} jt_query_mode;

/* The answer of one query. Points and the normal are in A's frame. */
typedef struct jt_clear_result {
    bool colliding;    /* the surfaces touch or cross, or one body is inside a closed part of
                          the other (contained) */
    bool contained;    /* colliding without touching triangles: a closed part holds the other
                          body (its first vertex, then the mesh: docs/clearance.md); a thin
                          shell (open or flat) never holds anything */
    bool within;       /* distance < margin (JT_QUERY_WITHIN; colliding counts as within) */
    double distance;   /* m; 0 when colliding. DISTANCE: exact. WITHIN: the distance of a pair
                          closer than the margin (not always the closest), INFINITY if none.
                          COLLIDE: 0 or INFINITY (not computed) */
    jt_vec3 point_a, point_b; /* the closest (or witnessing, or touching) points; NaN if none.
                                 contained: both the contained body's vertex */
    jt_vec3 normal;    /* unit, from A towards B at the closest points (a face normal when
                          touching); zero if none */
    int tri_a, tri_b;  /* triangle indices in the meshes (jt_mesh_triangle_facet and _part give
                          the file's facet and the part), -1 if none */
    int part_a, part_b; /* parts of those triangles; contained: the holding part and -1 */
    long bv_tests, tri_tests; /* work done: bounding-volume pairs and triangle pairs tested */
} jt_clear_result;

typedef struct jt_clear_opts {
    jt_query_mode mode;   /* default JT_QUERY_DISTANCE */
    double margin;        /* m, > 0 for JT_QUERY_WITHIN */
    const bool *skip_a;   /* per part of A (jt_mesh_part_count entries): true to ignore it (an
                             exempt mount); NULL: none */
    const bool *skip_b;   /* the same for B */
    bool no_containment;  /* skip the containment test (surfaces only, as FCL) */
    int seed_tri_a, seed_tri_b; /* a pair known to be close (the previous answer along a
                                   trajectory): its distance at this pose bounds the search from
                                   the start; both -1 (default) for none, one alone is an
                                   error */
    double tolerance;     /* DISTANCE: m, the distance found may exceed the exact one by up to */
    double rel_tolerance; /* max(tolerance, rel_tolerance x distance): pairs that cannot beat
                             the answer by more are not opened; 0 and 0 (default): exact.
                             The pair, points and parts are those of the distance found; a
                             contact may hide within the tolerance (colliding false) */
} jt_clear_opts;

JT_API jt_clear_opts jt_clear_opts_default(void);

/* One query of B at pose b_in_a against A. JT_ERR_INPUT (nothing else written) for a pose that
 * is not finite or not a rotation, a margin that is not finite and positive in WITHIN mode, or
 * a bad seed index. opts may be NULL (DISTANCE, no seed). */
JT_API jt_status jt_clear_query(const jt_mesh *a, const jt_mesh *b, const jt_pose *b_in_a,
                                const jt_clear_opts *opts, jt_clear_result *out, jt_error *err);

/* Is point p (A's frame) inside closed part `part` of A (the solid it bounds)? Thin shells
 * (jt_mesh_part.thin_shell: open edges, or flat) bound no solid: false. Decided by ray
 * parity, the ray retried along another direction when it grazes an edge or a vertex. */
JT_API bool jt_mesh_point_inside(const jt_mesh *a, int part, jt_vec3 p);

/* ---- queries kept from pose to pose ------------------------------------------------------ */

/* The queries of one body pair along a sequence of nearby poses (a trajectory), each answered
 * as jt_clear_query answers it, from what the earlier ones learnt (docs/clearance.md,
 * "Coherence"): the pairs of bounding volumes their walks stopped at, each with the lower bound
 * of its distance where it was last tested. No point of B moves relative to A farther than the
 * motion bound of a pose change, so a bound less the motion since stays a bound, and a pair it
 * still prunes is not tested again. The answer does not depend on this history, except which of
 * two equally close pairs is reported and, with a tolerance, where in it the distance lands.
 * WITHIN queries are answered from the roots (they cost less so). A tracker holds the meshes
 * (not owned: they must outlive it) and is used by one thread at a time; any pose may follow
 * any other (a far jump costs a fresh walk). */
typedef struct jt_clear_tracker jt_clear_tracker;

/* A tracker of mesh b against mesh a. JT_ERR_NOMEM on failure (then *out is NULL). */
JT_API jt_status jt_clear_tracker_create(const jt_mesh *a, const jt_mesh *b,
                                         jt_clear_tracker **out, jt_error *err);
/* One query at pose b_in_a: opts, errors and *out as jt_clear_query's (its seed too, when
 * given, besides the tracker's own: the previous answer). Any mode, tolerance and skip lists
 * from call to call; a change of skip lists starts afresh. */
JT_API jt_status jt_clear_tracker_query(jt_clear_tracker *t, const jt_pose *b_in_a,
                                        const jt_clear_opts *opts, jt_clear_result *out,
                                        jt_error *err);
JT_API void jt_clear_tracker_destroy(jt_clear_tracker *t);

/* ---- along a trajectory ----------------------------------------------------------------- */

/* The verdict on one trajectory (docs/clearance.md, "Verdicts"), in order of precedence (a
 * failed check comes before all of them; the envelope says so). */
typedef enum jt_clear_verdict {
    JT_CLEAR_HANG_UP,      /* the constrained phase never ended (t_s not reached) */
    JT_CLEAR_COLLISION,    /* contact with any part after t_s, or with another than the
                              interface before it */
    JT_CLEAR_MARGIN,       /* a part came within its margin, or one that started within it did
                              not recede */
    JT_CLEAR_UNDETERMINED, /* the store is still in the danger volume when the motion ends */
    JT_CLEAR_CLEAR
} jt_clear_verdict;

/* "hang-up", "collision", "margin", "undetermined", "clear". */
JT_API const char *jt_clear_verdict_name(jt_clear_verdict v);

/* What the check along a trajectory does and with what store. */
typedef struct jt_clear_traj_opts {
    double margin;        /* m: every part's margin unless part_margin says otherwise; 0: none */
    const double *part_margin; /* per part of A (NULL: none): its margin (m) where >= 0 */
    double time_tol;      /* s: first contact and margin times to this; default 1e-4 */
    double distance_tol;  /* m: the minimum distance and the closest pass to this; default 1e-3 */
    const bool *skip_a;   /* A's parts never checked (per part; NULL: none); they still count in
                             the danger volume */
    int mount_part;       /* A's part the store hangs on, the interface: checked from t_s on;
                             -1: none */
    double t_separation;  /* s: t_s, the end of the constrained phase (jt_drop_separation);
                             INFINITY: not reached, a hang-up (the interface is never checked) */
    double series_dt;     /* s: the distance series' interval, where the closest pass is looked
                             for and the history kept (default 0.01; the motion's sample
                             interval is a good choice) */
    double history_tol, history_rel_tol; /* the series' distances may exceed the exact ones by
                                            max(history_tol, history_rel_tol x d); 0, 0: exact */
    double pass_range;    /* m: passes are looked for this close to a part (default 2) */
    bool keep_history;    /* keep the distance held to, every series_dt from 0 (n_history ...) */
    bool keep_part_history; /* and each checked part's own (history_part_d): one query per part
                               and time */
    jt_mass_props store;  /* B's mass, c.g. (B's mesh frame) and inertia (B's axes, about the
                             c.g.): the motion is the c.g.'s, the energies need the rest */
} jt_clear_traj_opts;

JT_API jt_clear_traj_opts jt_clear_traj_opts_default(void);

/* The meshes' state at one checked time. */
typedef struct jt_clear_event {
    double t;          /* s */
    double distance;   /* m (0 in contact) */
    jt_vec3 point_a, point_b, normal; /* A's frame; normal from A towards B */
    int part_a, part_b, tri_a, tri_b; /* -1 when not known */
} jt_clear_event;

/* One part of A along the trajectory. Events not met have t = NaN and distance = INFINITY. */
typedef struct jt_clear_part_result {
    bool checked;        /* false: exempt (skip_a), or the interface of a hang-up */
    bool interface;      /* the mount part: checked from t_s */
    double margin_distance; /* m: its margin */
    double t_start;      /* s: its check's start, 0 (or t_s for the interface) */
    double d_start;      /* m: its distance then (exact where a band of max(distance_tol,
                            10 %) below it would hold its margin, or inside it; else the
                            pair found, at most that band above) */
    bool receding;       /* it started within its margin: until it first reaches the margin its
                            distance may not drop below d_start - distance_tol */
    double t_reached;    /* s: when it first reached its margin (NaN: not receding, or never) */
    bool collision;
    jt_clear_event contact;   /* its first check in contact */
    bool margin_violated;
    jt_clear_event margin;    /* its first check violating its margin (or the recede rule) */
    jt_clear_event min;       /* its smallest distance found over [max(t_start, t_s), t_end] */
    bool passed;
    jt_clear_event pass;      /* its closest pass: the smallest interior local minimum of its
                                 distance after t_s (docs/clearance.md, "The closest pass") */
} jt_clear_part_result;

typedef struct jt_clear_traj_result {
    jt_clear_verdict verdict;
    double t_separation;       /* s: t_s as given (INFINITY: a hang-up) */
    jt_danger_volume danger;   /* the helicopter's danger volume (jt_clear_danger_volume) */
    bool left;                 /* the store left it within the motion, at t_clear (s) */
    double t_clear;            /* NaN when it did not */
    double t_end;              /* s: the check's end: the first contact, t_clear or the motion's
                                  end */
    bool collision;
    bool recontact;            /* the contact is with the interface, after t_s */
    jt_clear_event contact;    /* the first contact over all parts: it is in (contact.t -
                                  time_tol, contact.t]; points, normal and triangles from the
                                  last check before it (the touching pair) */
    double energy_seed;        /* J: m |v_rel|^2 / 2 + I_max |omega_rel|^2 / 2 at contact */
    double energy_normal;      /* J: v_n^2 / 2 / (1/m + (r x n)^T I^-1 (r x n)), inelastic
                                  impact along the contact normal */
    double normal_speed;       /* m/s: v_n, the approach speed of the contact points */
    jt_vec3 contact_vel_rel;   /* m/s, A's frame: B's c.g. relative to A at contact */
    jt_vec3 contact_omega_rel; /* rad/s, B's axes: B's rates relative to A */
    bool margin_violated;
    jt_clear_event margin;     /* the first violation over all parts */
    jt_clear_event min;        /* the smallest distance over t >= t_s, all parts (to
                                  distance_tol); the contact when there is one; none (NaN, INF)
                                  for a hang-up */
    double min_bound;          /* m: over t >= t_s the distance provably never fell below this;
                                  min.distance - min_bound <= distance_tol */
    bool passed;
    jt_clear_event pass;       /* the closest pass over all parts: d_pass, t_pass, its part; the
                                  contact when there is one */
    jt_clear_event carriage;   /* t = 0: the nearest checked part but the interface */
    int n_parts;               /* A's parts, with their results: */
    jt_clear_part_result *parts;
    int n_history;             /* keep_history: the series' times (0 .. t_end), */
    double *history_t;
    double *history_d;         /* the distance held to: the nearest checked part, the interface
                                  from t_s on */
    double *history_part_d;    /* keep_part_history: [n_parts][n_history], each part's (NaN
                                  where not checked); else NULL */
    long checks;               /* distance queries made */
} jt_clear_traj_result;

/* The danger volume of B moving through A: the box of every part of A (exempt ones included)
 * grown by the largest margin of opts, and B's farthest vertex from its c.g. The store's
 * flight may end once it has left it (jt_drop_run_until); the check does. */
JT_API void jt_clear_danger_volume(const jt_mesh *a, const jt_mesh *b,
                                   const jt_clear_traj_opts *opts, jt_danger_volume *out);

/* Checks B (the store) moving through A (the helicopter) along motion: samples of B's c.g. in
 * A's frame, B's attitude and rates relative to A (jt_rel_motion: what jt_drop_relative_motion
 * gives). Between samples B moves along jt_rel_sample_interp's poses. Every checked part is walked on its own
 * by conservative advancement, so that no contact or margin crossing between two checks is
 * missed; the check ends at the first contact, or once the store has left the danger volume
 * (docs/clearance.md, "Along a trajectory"). Free the result with jt_clear_traj_result_free.
 * JT_ERR_INPUT names a bad option. */
JT_API jt_status jt_clear_trajectory(const jt_mesh *a, const jt_mesh *b,
                                     const jt_rel_motion *motion, const jt_clear_traj_opts *opts,
                                     jt_clear_traj_result *out, jt_error *err);
JT_API void jt_clear_traj_result_free(jt_clear_traj_result *r);
/* Folds into r, a check of A with part p left out (skip_a), the check q of part p alone on its
 * own mesh of one part (the same motion, store and t_s; its margin p's): the result one check
 * of A with that part would give (docs/clearance.md, "The main rotor's disc"). The first
 * contact and margin violation are the earlier, the minimum, closest pass and carriage distance
 * the nearer, the store has left when it has left both danger volumes (r->danger: their
 * union), the histories are merged; q is not changed. JT_ERR_USAGE for a part out of range or
 * a q of several parts. */
JT_API jt_status jt_clear_traj_result_fold_part(jt_clear_traj_result *r, int p,
                                                const jt_clear_traj_result *q, jt_error *err);

/* ---- the main rotor's real disc (docs/clearance.md, "The main rotor's disc") ------------ */

/* The main rotor's geometry: hub, shaft and blades. Shaft axes (docs/frames.md): x forward, y
 * right, z down the shaft, the top of the shaft leaning forward by shaft_tilt; a blade at
 * azimuth psi (from the tail, in the direction of rotation) points along (-cos psi,
 * direction sin psi, 0) and flaps up (towards -z) by beta(psi) about its hinge. */
typedef struct jt_rotor_geom {
    jt_vec3 hub_heli;    /* m, helicopter axes */
    double shaft_tilt;   /* rad, forward */
    int direction;       /* +1 anticlockwise seen from above, -1 clockwise */
    double radius;       /* m: the tips */
    double hinge_offset; /* m: inboard of it nothing flaps (0: the centre-spring model's) */
    double thickness;    /* m: the blade's, across the disc */
} jt_rotor_geom;

/* The azimuths the flapping's range is kept at, and the generated disc is built on. */
enum { JT_ROTOR_AZIMUTHS = 72 };

/* The range of the flapping over a flight: beta's least and largest value at each azimuth
 * psi_j = 2 pi j / JT_ROTOR_AZIMUTHS, and the largest first-harmonic amplitude met (how far
 * beta may bend away from a straight line between two azimuths). */
typedef struct jt_flap_range {
    double lo[JT_ROTOR_AZIMUTHS], hi[JT_ROTOR_AZIMUTHS]; /* rad */
    double amplitude;                                    /* rad: max sqrt(beta1c^2 + beta1s^2) */
    int n;                                               /* flapping states added */
} jt_flap_range;

/* beta(psi) = beta0 + beta1c cos psi + beta1s sin psi (rad), beta = {beta0, beta1c, beta1s}. */
JT_API double jt_flap_at(const double beta[3], double psi);
/* An empty range (n = 0), then each state's flapping added to it. A state with a flapping that
 * is not finite is refused: JT_ERR_INPUT. */
JT_API void jt_flap_range_init(jt_flap_range *r);
JT_API jt_status jt_flap_range_add(jt_flap_range *r, const double beta[3], jt_error *err);
/* Is the range one flapping state (steady flight: lo == hi everywhere)? */
JT_API bool jt_flap_range_steady(const jt_flap_range *r);

/* A point of the rotor in helicopter axes: at radius r from the shaft, azimuth psi and height
 * h above the hub plane (up the shaft) of the unflapped blade, turned about the hinge (at
 * radius hinge_offset) by beta: radius e + (r - e) cos beta - h sin beta, height (r - e) sin
 * beta + h cos beta; inboard of the hinge unmoved. */
JT_API jt_vec3 jt_rotor_point(const jt_rotor_geom *g, double r, double psi, double h, double beta);

/* The closed thick disc that holds every blade position of the range: over each azimuth the
 * blade's section (its thickness across) swept from lo to hi, plus the bounds of docs/
 * clearance.md for the facets between the azimuths, the radial stations and the tip's arc. One
 * part named name, closed and outward. JT_ERR_INPUT for a geometry that is no rotor (radius <=
 * 0 or not finite, hinge_offset outside [0, radius), thickness <= 0) or an empty range. */
JT_API jt_status jt_rotor_disc_mesh(const jt_rotor_geom *g, const jt_flap_range *range,
                                    const char *name, jt_mesh **out, jt_error *err);

/* The helicopter's mesh with its main-rotor part flapped: each vertex of part turned about
 * the hinge by beta at its azimuth (steady flight, generate false), or the part replaced by
 * jt_rotor_disc_mesh's disc over range (generate true, or a range that is not steady; the
 * radius and thickness then from g). The other parts, their names and order are kept. */
JT_API jt_status jt_rotor_flap_mesh(const jt_mesh *heli, int part, const jt_rotor_geom *g,
                                    const jt_flap_range *range, const double beta[3], bool generate,
                                    jt_mesh **out, jt_error *err);
/* The flapped part alone, as a mesh of one part of the same name: what jt_rotor_flap_mesh puts
 * in the helicopter's mesh (cheap: a check of it on its own folds into the helicopter's, with
 * jt_clear_traj_result_fold_part, without copying the helicopter's bounding volumes). */
JT_API jt_status jt_rotor_part_mesh(const jt_mesh *heli, int part, const jt_rotor_geom *g,
                                    const jt_flap_range *range, const double beta[3], bool generate,
                                    jt_mesh **out, jt_error *err);
/* The part's own radius (its farthest vertex from the shaft) and thickness (its extent along
 * the shaft) in g's shaft axes: what a disc spanning a range takes from a meshed rotor. */
JT_API void jt_rotor_part_extent(const jt_mesh *heli, int part, const jt_rotor_geom *g,
                                 double *radius, double *thickness);

/* ---- the case file's `clearance:` section ----------------------------------------------- */

typedef struct jt_units jt_units;
typedef struct jt_cfg jt_cfg;
typedef struct jt_clear_case jt_clear_case; /* immutable once loaded */

/* Reads `clearance:` of a case file (docs/clearance.md, "Case file"): the helicopter's parts
 * (mesh files in helicopter axes, from its reference point) and the store's mesh (store axes,
 * from its reference point), margin, margins (per part), mount {part, gap}, exempt parts,
 * time_tolerance, distance_tolerance, history. helicopter (may be NULL) replaces the
 * helicopter's meshes: a mesh file, or another case file whose clearance.helicopter is used.
 * Mesh warnings go to sink (may be NULL). Errors name the file, line and field. */
JT_API jt_status jt_clear_case_load(const char *path, const char *helicopter, const jt_units *u,
                                    const jt_sink *sink, jt_clear_case **out, jt_error *err);
/* The same from a loaded document (borrowed, and not kept; it may be a jt_cfg_merge result):
 * relative files resolve against the folder of jt_cfg_path(cfg). */
JT_API jt_status jt_clear_case_load_cfg(const jt_cfg *cfg, const char *helicopter,
                                        const jt_units *u, const jt_sink *sink,
                                        jt_clear_case **out, jt_error *err);
JT_API void jt_clear_case_destroy(jt_clear_case *c);
JT_API const jt_mesh *jt_clear_case_helicopter(const jt_clear_case *c);
JT_API const jt_mesh *jt_clear_case_store(const jt_clear_case *c);
JT_API bool jt_clear_case_history(const jt_clear_case *c);
/* The options for jt_clear_trajectory with the store's mass properties, the per-part series at
 * series_dt (the trajectory's sample interval; <= 0: the default) and t_s (INFINITY: a
 * hang-up). The options borrow the case's arrays. */
JT_API jt_clear_traj_opts jt_clear_case_opts(const jt_clear_case *c, const jt_mass_props *store,
                                             double series_dt, double t_separation);
/* clearance.main_rotor: the part the trim's flapping cones and tilts per flight state. */
typedef struct jt_clear_rotor {
    int part;            /* the helicopter's part */
    bool generate;       /* replace it by a disc of the data set's radius (jt_rotor_disc_mesh) */
    double thickness;    /* m: that disc's (generate) */
    double hinge_offset; /* m: the blades' hinge from the shaft (default 0) */
} jt_clear_rotor;
/* NULL without clearance.main_rotor (or when another helicopter's mesh has no such part). */
JT_API const jt_clear_rotor *jt_clear_case_rotor(const jt_clear_case *c);
/* clearance.mount.gap (m, default 0.1). */
JT_API double jt_clear_case_mount_gap(const jt_clear_case *c);
/* The store's mesh on its carriage (store_in_heli) must lie within clearance.mount.gap of the
 * mount part: farther is JT_ERR_INPUT at file:line:column, store.mount.position, naming the
 * distance and the part the store is nearest (a mount in mm, a sign slip); for another
 * helicopter's geometry, or without a mount part (then against every checked part), a warning.
 * Another part nearer than the mount part is a warning. */
JT_API jt_status jt_clear_case_check_carriage(const jt_clear_case *c, const jt_pose *store_in_heli,
                                              const char *file, int line, int column,
                                              const jt_sink *sink, jt_error *err);

/* The results' distance histories as one CSV (trajectory,time_s,distance_m, then one column
 * per part of the helicopter, empty where it was not checked), labels[k] naming result k;
 * written through a temporary file renamed over path. */
JT_API jt_status jt_clear_history_write(const char *path, const jt_mesh *helicopter,
                                        const jt_clear_traj_result *r, int n,
                                        const char *const *labels, jt_error *err);

/* The helicopter's parts are never below the ground: JT_ERR_INPUT (field "H") when the lowest
 * vertex of its mesh heli (helicopter axes, from the reference point) at attitude
 * q_ned_from_heli (the trim's) is not above the ground height (m) below the reference point,
 * naming the vertex and its depth; JT_OK otherwise, and for a mesh without vertices. */
JT_API jt_status jt_clear_ground_check(const jt_mesh *heli, jt_quat q_ned_from_heli, double height,
                                       jt_error *err);

/* The same along the helicopter's motion over a flight: n poses at times t (s), its reference
 * point at pos_ned (m) and attitude q_ned_from_heli, the ground at ground_z_ned (the ground
 * frame's z of the ground plane, m). JT_ERR_INPUT (field "H", naming the vertex and the two
 * samples) when its mesh's lowest point comes within the most it can move between two
 * consecutive poses (the reference point's vertical travel plus the turn times the mesh's
 * reach) of the ground: conservative, so a helicopter that touches the ground between samples
 * is never passed. Exact at each pose (every vertex); the mesh's box screens the poses first. */
JT_API jt_status jt_clear_ground_track(const jt_mesh *heli, int n, const double *t,
                                       const jt_vec3 *pos_ned, const jt_quat *q_ned_from_heli,
                                       double ground_z_ned, jt_error *err);

/* B's pose in A's frame at time t of such a motion, for B's c.g. at cg_b (B's mesh frame). */
JT_API jt_pose jt_clear_motion_pose(const jt_rel_motion *motion, jt_vec3 cg_b, double t);

#endif
