/* Core of libjettison: small value types (vectors, quaternions, 3x3 matrices), the status and
 * error type every fallible function returns, and a warning sink.
 *
 * Frames and sign conventions are defined once, in docs/frames.md. A vector's name ends with the
 * axes it is expressed in (_store, _cfd, _heli, _ned, _wind); rotations read target_from_source.
 * Everything is SI and radians; other units live only in parsers and printers. */
#ifndef JETTISON_CORE_H
#define JETTISON_CORE_H

#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#if defined(__GNUC__)
#define JT_API __attribute__((visibility("default")))
#define JT_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define JT_API
#define JT_PRINTF(f, a)
#endif

#define JT_PI 3.14159265358979323846
#define JT_DEG (JT_PI / 180.0) /* one degree in radians */

/* ---- value types ------------------------------------------------------------------------- */

typedef struct jt_vec3 {
    double x, y, z;
} jt_vec3;

typedef struct jt_quat { /* unit quaternion, scalar first; rotates child axes into parent axes */
    double w, x, y, z;
} jt_quat;

typedef struct jt_mat3 { /* row-major: m[row][col]; v_target = M v_source */
    double m[3][3];
} jt_mat3;

static inline jt_vec3 jt_vec3_make(double x, double y, double z) { return (jt_vec3){x, y, z}; }
static inline jt_vec3 jt_vec3_add(jt_vec3 a, jt_vec3 b) { return (jt_vec3){a.x + b.x, a.y + b.y, a.z + b.z}; }
static inline jt_vec3 jt_vec3_sub(jt_vec3 a, jt_vec3 b) { return (jt_vec3){a.x - b.x, a.y - b.y, a.z - b.z}; }
static inline jt_vec3 jt_vec3_scale(jt_vec3 a, double s) { return (jt_vec3){s * a.x, s * a.y, s * a.z}; }
static inline double jt_vec3_dot(jt_vec3 a, jt_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
/* a x b (right-handed) */
static inline jt_vec3 jt_vec3_cross(jt_vec3 a, jt_vec3 b)
{
    return (jt_vec3){a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
static inline double jt_vec3_norm(jt_vec3 a) { return sqrt(jt_vec3_dot(a, a)); }
/* a / |a|; the zero vector stays zero */
static inline jt_vec3 jt_vec3_normalize(jt_vec3 a)
{
    double n = jt_vec3_norm(a);
    return n > 0.0 ? jt_vec3_scale(a, 1.0 / n) : a;
}
/* chordal distance |a - b|: for unit vectors sqrt(2 - 2 cos(angle)) */
static inline double jt_vec3_dist(jt_vec3 a, jt_vec3 b) { return jt_vec3_norm(jt_vec3_sub(a, b)); }
static inline double jt_vec3_get(jt_vec3 a, int i) { return i == 0 ? a.x : (i == 1 ? a.y : a.z); }

static inline jt_mat3 jt_mat3_identity(void) { return (jt_mat3){{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}; }
/* M v */
static inline jt_vec3 jt_mat3_apply(jt_mat3 m, jt_vec3 v)
{
    return (jt_vec3){m.m[0][0] * v.x + m.m[0][1] * v.y + m.m[0][2] * v.z,
                     m.m[1][0] * v.x + m.m[1][1] * v.y + m.m[1][2] * v.z,
                     m.m[2][0] * v.x + m.m[2][1] * v.y + m.m[2][2] * v.z};
}
JT_API jt_mat3 jt_mat3_mul(jt_mat3 a, jt_mat3 b);
JT_API jt_mat3 jt_mat3_transpose(jt_mat3 a);
JT_API double jt_mat3_det(jt_mat3 a);
/* true when M is a proper rotation: orthonormal rows to tol and det = +1 */
JT_API bool jt_mat3_is_rotation(jt_mat3 a, double tol);

JT_API jt_quat jt_quat_identity(void);
JT_API jt_quat jt_quat_mul(jt_quat a, jt_quat b);
JT_API jt_quat jt_quat_conj(jt_quat q);
JT_API jt_quat jt_quat_normalize(jt_quat q);
/* rotation by angle (rad) about a unit axis, right-hand rule */
JT_API jt_quat jt_quat_from_axis_angle(jt_vec3 axis, double angle);
/* v rotated by q: q v q* */
JT_API jt_vec3 jt_quat_rotate(jt_quat q, jt_vec3 v);
JT_API jt_mat3 jt_quat_to_mat3(jt_quat q);
/* nearest unit quaternion of a rotation matrix (Shepperd's method) */
JT_API jt_quat jt_quat_from_mat3(jt_mat3 m);
/* aerospace 3-2-1 Euler angles (yaw psi, pitch theta, roll phi; rad): parent_from_child rotation */
JT_API jt_quat jt_quat_from_euler321(double psi, double theta, double phi);

/* ---- inflow directions (docs/frames.md, "Inflow angles") ---------------------------------- */

/* Unit vector of the body's velocity relative to the air, in body axes:
 * d(alpha, beta) = (cos a cos b, sin b, sin a cos b). Angles in degrees; multiples of 90 deg give
 * exact zeros and ones, so the sphere's edge conditions hold bit for bit on a degree grid. */
JT_API jt_vec3 jt_dir_from_angles_deg(double alpha_deg, double beta_deg);
/* The inverse: alpha in [-90, 90], beta in [-180, 180] (deg). At the poles (d = (0, +-1, 0))
 * alpha is 0. A zero vector gives (0, 0). */
JT_API void jt_dir_to_angles_deg(jt_vec3 d, double *alpha_deg, double *beta_deg);
/* sin and cos of an angle in degrees, exact at multiples of 90 deg */
JT_API double jt_sind(double deg);
JT_API double jt_cosd(double deg);

/* ---- status and errors ------------------------------------------------------------------- */

/* One list gives the enum and jt_status_name(). 0 is success; every failure is non-zero. */
#define JT_STATUS_LIST(X)                                                                  \
    X(JT_OK, "ok")                                                                         \
    X(JT_ERR_USAGE, "usage error")                                                         \
    X(JT_ERR_IO, "i/o error")                                                              \
    X(JT_ERR_FORMAT, "format error")                                                       \
    X(JT_ERR_INPUT, "invalid input")                                                       \
    X(JT_ERR_NUMERIC, "numerical failure")                                                 \
    X(JT_ERR_NOMEM, "out of memory")                                                       \
    X(JT_ERR_INTERNAL, "internal error")

typedef enum jt_status {
#define JT_STATUS_ENUM(name, text) name,
    JT_STATUS_LIST(JT_STATUS_ENUM)
#undef JT_STATUS_ENUM
        JT_STATUS_COUNT
} jt_status;

typedef struct jt_error {
    jt_status status;
    char path[512];     /* input file at fault, "" if none */
    int line, column;   /* 1-based in that file, 0 if unknown */
    char field[128];    /* dotted key or column name, e.g. "polar.reference.area"; "" if none */
    char message[512];  /* what was found and what was expected */
    const char *origin; /* Jettison source file:line that raised it, for bug reports */
} jt_error;

JT_API const char *jt_status_name(jt_status st);

/* Fills *err (when err is not NULL) and returns st. Use through jt_fail(). */
JT_API jt_status jt_fail_at(jt_error *err, const char *origin, jt_status st, const char *path,
                            int line, int column, const char *field, const char *fmt, ...)
    JT_PRINTF(8, 9);

#define JT_STR2(x) #x
#define JT_STR(x) JT_STR2(x)
#define JT_ORIGIN __FILE__ ":" JT_STR(__LINE__)
/* return jt_fail(err, JT_ERR_FORMAT, path, line, "force", "expected %d numbers, found %d", 7, n); */
#define jt_fail(err, st, path, line, field, ...) \
    jt_fail_at((err), JT_ORIGIN, (st), (path), (line), 0, (field), __VA_ARGS__)
#define jt_fail_col(err, st, path, line, col, field, ...) \
    jt_fail_at((err), JT_ORIGIN, (st), (path), (line), (col), (field), __VA_ARGS__)
#if defined(__clang_analyzer__)
/* The analyser (clang-tidy, tools/analyse.sh) cannot see into jt_fail_at, another translation
 * unit, and so follows paths where a failure returns JT_OK; it is shown that jt_fail yields st. */
#undef jt_fail
#undef jt_fail_col
#define jt_fail(err, st, path, line, field, ...) \
    (jt_fail_at((err), JT_ORIGIN, (st), (path), (line), 0, (field), __VA_ARGS__), (st))
#define jt_fail_col(err, st, path, line, col, field, ...) \
    (jt_fail_at((err), JT_ORIGIN, (st), (path), (line), (col), (field), __VA_ARGS__), (st))
#endif

/* Adds location to an error raised by a lower level that did not know it: fills path, line and
 * field only where they are still empty or zero. Returns err->status. */
JT_API jt_status jt_error_locate(jt_error *err, const char *path, int line, const char *field);

/* Places an error about a whole file that an input names (it cannot be opened or read, or is not
 * the kind of file expected: no line of its own) at the entry that names it, so the message
 * says where the name was written: path, line, column and field become the entry's, and the
 * file's name, its field and the message become the message ("case.yaml:12:5: store.polar:
 * pods.h5: cannot read a polar file: No such file or directory"). An error at a line of the
 * named file is left as it is: that line is what to fix. Returns err->status. */
JT_API jt_status jt_error_nest(jt_error *err, const char *path, int line, int column,
                               const char *field);

/* "path:line:col: field: message" (parts that are unknown are left out). Returns buf. */
JT_API char *jt_error_format(const jt_error *err, char *buf, size_t size);

/* Clears *err to JT_OK. */
JT_API void jt_error_clear(jt_error *err);

/* ---- warnings ------------------------------------------------------------------------------ */

/* Where non-fatal findings go (an unconverged CFD case, a coverage gap). The library never prints:
 * a caller that wants warnings passes a sink in the options. fn may be called from the thread that
 * called the library function, never from another. */
typedef struct jt_sink {
    void (*fn)(void *ctx, const char *path, int line, const char *field, const char *message);
    void *ctx;
} jt_sink;

/* Sends one formatted warning to the sink; a NULL sink or fn drops it. */
JT_API void jt_warn(const jt_sink *sink, const char *path, int line, const char *field,
                    const char *fmt, ...) JT_PRINTF(5, 6);

/* ---- version ------------------------------------------------------------------------------- */
JT_API const char *jt_version(void);
/* The git commit the library was built from (12 hex digits, "-dirty" with uncommitted changes
 * to tracked files; "unknown" outside a git work tree). */
JT_API const char *jt_version_commit(void);

#endif
