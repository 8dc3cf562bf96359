/* Non-inline vector, matrix and quaternion functions, and the inflow-direction map.
 *
 * jt_sind/jt_cosd reduce the angle to [-45, 45] deg around a multiple of 90 deg before calling
 * sin/cos, so 90, 180, ... give exact 0 and +-1: the output grid then meets the sphere's edge
 * conditions bit for bit instead of to round-off. */
#include "jettison/core.h"

#include <string.h>

jt_mat3 jt_mat3_mul(jt_mat3 a, jt_mat3 b)
{
    jt_mat3 r;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            r.m[i][j] = a.m[i][0] * b.m[0][j] + a.m[i][1] * b.m[1][j] + a.m[i][2] * b.m[2][j];
        }
    }
    return r;
}

jt_mat3 jt_mat3_transpose(jt_mat3 a)
{
    jt_mat3 r;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            r.m[i][j] = a.m[j][i];
        }
    }
    return r;
}

double jt_mat3_det(jt_mat3 a)
{
    return a.m[0][0] * (a.m[1][1] * a.m[2][2] - a.m[1][2] * a.m[2][1]) -
           a.m[0][1] * (a.m[1][0] * a.m[2][2] - a.m[1][2] * a.m[2][0]) +
           a.m[0][2] * (a.m[1][0] * a.m[2][1] - a.m[1][1] * a.m[2][0]);
}

bool jt_mat3_is_rotation(jt_mat3 a, double tol)
{
    jt_mat3 p = jt_mat3_mul(a, jt_mat3_transpose(a));
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            if (fabs(p.m[i][j] - (i == j ? 1.0 : 0.0)) > tol || !isfinite(a.m[i][j])) {
                return false;
            }
        }
    }
    return fabs(jt_mat3_det(a) - 1.0) <= tol;
}

jt_quat jt_quat_identity(void) { return (jt_quat){1, 0, 0, 0}; }

jt_quat jt_quat_mul(jt_quat a, jt_quat b)
{
    return (jt_quat){a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
                     a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
                     a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
                     a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

jt_quat jt_quat_conj(jt_quat q) { return (jt_quat){q.w, -q.x, -q.y, -q.z}; }

jt_quat jt_quat_normalize(jt_quat q)
{
    double n = sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
    if (n == 0.0) {
        return jt_quat_identity();
    }
    return (jt_quat){q.w / n, q.x / n, q.y / n, q.z / n};
}

jt_quat jt_quat_from_axis_angle(jt_vec3 axis, double angle)
{
    jt_vec3 u = jt_vec3_normalize(axis);
    double s = sin(0.5 * angle);
    return (jt_quat){cos(0.5 * angle), s * u.x, s * u.y, s * u.z};
}

jt_vec3 jt_quat_rotate(jt_quat q, jt_vec3 v)
{
    /* v' = v + 2w (u x v) + 2 u x (u x v), u the vector part: no full quaternion products */
    jt_vec3 u = {q.x, q.y, q.z};
    jt_vec3 t = jt_vec3_scale(jt_vec3_cross(u, v), 2.0);
    return jt_vec3_add(jt_vec3_add(v, jt_vec3_scale(t, q.w)), jt_vec3_cross(u, t));
}

jt_mat3 jt_quat_to_mat3(jt_quat q)
{
    double w = q.w, x = q.x, y = q.y, z = q.z;
    return (jt_mat3){{{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                      {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                      {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}}};
}

jt_quat jt_quat_from_mat3(jt_mat3 a)
{
    double m[3][3];
    memcpy(m, a.m, sizeof m);
    double tr = m[0][0] + m[1][1] + m[2][2];
    jt_quat q;
    /* Shepperd: divide by the largest of the four candidate components for accuracy */
    if (tr >= m[0][0] && tr >= m[1][1] && tr >= m[2][2]) {
        double s = 2.0 * sqrt(1.0 + tr);
        q = (jt_quat){0.25 * s, (m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s,
                      (m[1][0] - m[0][1]) / s};
    } else if (m[0][0] >= m[1][1] && m[0][0] >= m[2][2]) {
        double s = 2.0 * sqrt(1.0 + m[0][0] - m[1][1] - m[2][2]);
        q = (jt_quat){(m[2][1] - m[1][2]) / s, 0.25 * s, (m[0][1] + m[1][0]) / s,
                      (m[0][2] + m[2][0]) / s};
    } else if (m[1][1] >= m[2][2]) {
        double s = 2.0 * sqrt(1.0 + m[1][1] - m[0][0] - m[2][2]);
        q = (jt_quat){(m[0][2] - m[2][0]) / s, (m[0][1] + m[1][0]) / s, 0.25 * s,
                      (m[1][2] + m[2][1]) / s};
    } else {
        double s = 2.0 * sqrt(1.0 + m[2][2] - m[0][0] - m[1][1]);
        q = (jt_quat){(m[1][0] - m[0][1]) / s, (m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s,
                      0.25 * s};
    }
    if (q.w < 0) {
        q = (jt_quat){-q.w, -q.x, -q.y, -q.z};
    }
    return jt_quat_normalize(q);
}

jt_quat jt_quat_from_euler321(double psi, double theta, double phi)
{
    jt_quat qz = jt_quat_from_axis_angle((jt_vec3){0, 0, 1}, psi);
    jt_quat qy = jt_quat_from_axis_angle((jt_vec3){0, 1, 0}, theta);
    jt_quat qx = jt_quat_from_axis_angle((jt_vec3){1, 0, 0}, phi);
    return jt_quat_mul(qz, jt_quat_mul(qy, qx));
}

/* angle = 90 k + r with r in [-45, 45]; returns r and sets *quadrant = k mod 4 */
static double reduce_deg(double deg, int *quadrant)
{
    if (!isfinite(deg)) {
        *quadrant = 0;
        return NAN; /* sin and cos of NaN or Inf are NaN; no integer conversion of them */
    }
    double k = nearbyint(deg / 90.0);
    double r = deg - 90.0 * k;
    long q = (long)fmod(k, 4.0);
    *quadrant = (int)(q < 0 ? q + 4 : q);
    return r;
}

double jt_sind(double deg)
{
    int q;
    double r = reduce_deg(deg, &q) * JT_DEG;
    switch (q) {
    case 0: return r == 0.0 ? 0.0 : sin(r);
    case 1: return cos(r);
    case 2: return r == 0.0 ? 0.0 : -sin(r);
    default: return -cos(r);
    }
}

double jt_cosd(double deg)
{
    int q;
    double r = reduce_deg(deg, &q) * JT_DEG;
    switch (q) {
    case 0: return cos(r);
    case 1: return r == 0.0 ? 0.0 : -sin(r);
    case 2: return -cos(r);
    default: return r == 0.0 ? 0.0 : sin(r);
    }
}

jt_vec3 jt_dir_from_angles_deg(double alpha_deg, double beta_deg)
{
    double ca = jt_cosd(alpha_deg), sa = jt_sind(alpha_deg);
    double cb = jt_cosd(beta_deg), sb = jt_sind(beta_deg);
    return (jt_vec3){ca * cb, sb, sa * cb};
}

void jt_dir_to_angles_deg(jt_vec3 d, double *alpha_deg, double *beta_deg)
{
    double n = jt_vec3_norm(d);
    double a = 0.0, b = 0.0;
    if (n > 0.0) {
        d = jt_vec3_scale(d, 1.0 / n);
        /* cos b >= 0 on the alpha range [-90, 90]: b = atan2(dy, |(dx, dz)|) with the sign of dx
         * deciding whether b lies beyond +-90 */
        double h = hypot(d.x, d.z);
        if (h == 0.0) {
            a = 0.0;
            b = d.y > 0 ? 90.0 : -90.0;
        } else if (d.x >= 0.0) {
            a = atan2(d.z, d.x) / JT_DEG;
            b = atan2(d.y, h) / JT_DEG;
        } else {
            /* cos b < 0: d = (ca cb, sb, sa cb) with cb < 0 means ca*|cb| = -dx > 0 */
            a = atan2(-d.z, -d.x) / JT_DEG;
            double bb = atan2(d.y, h) / JT_DEG; /* in [-90, 90]; reflect past the pole */
            b = bb >= 0.0 ? 180.0 - bb : -180.0 - bb;
        }
    }
    if (alpha_deg != NULL) {
        *alpha_deg = a;
    }
    if (beta_deg != NULL) {
        *beta_deg = b;
    }
}
