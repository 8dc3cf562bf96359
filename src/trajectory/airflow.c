/* Rotor downwash and the fuselage's difference-vector gust (include/jettison/airflow.h).
 *
 * The wake cylinder's cross-section at any depth is the disc moved along the wake axis, so a
 * point belongs to the wake when, followed back along the axis to the disc plane, it lands
 * inside the disc. Its distance from the disc along the axis is what the actuator-disc law
 * needs, and the same distance sets the contracted radius of the wake there. The ground is
 * taken parallel to the disc (the trim attitudes are a few degrees). */
#include "jettison/airflow.h"
#include "jettison/polar.h"

#include <math.h>

static const double pi = 3.14159265358979323846;

jt_rotor_wake jt_rotor_wake_make(jt_vec3 hub_heli, jt_vec3 normal_heli, double radius,
                                 double v_induced, double chi, jt_vec3 u_air_heli)
{
    jt_vec3 n = jt_vec3_normalize(normal_heli);
    jt_vec3 in_plane = jt_vec3_sub(u_air_heli, jt_vec3_scale(n, jt_vec3_dot(u_air_heli, n)));
    jt_vec3 skew;
    if (jt_vec3_norm(in_plane) > 1e-9 * (1.0 + jt_vec3_norm(u_air_heli))) {
        skew = jt_vec3_normalize(in_plane);
    } else { /* hover: any in-plane direction; chi is 0 there */
        jt_vec3 any = fabs(n.x) < 0.9 ? (jt_vec3){1, 0, 0} : (jt_vec3){0, 1, 0};
        skew = jt_vec3_normalize(jt_vec3_sub(any, jt_vec3_scale(n, jt_vec3_dot(any, n))));
    }
    return (jt_rotor_wake){.hub_heli = hub_heli,
                           .normal_heli = n,
                           .skew_heli = skew,
                           .radius = radius,
                           .v_induced = v_induced,
                           .chi = chi,
                           .edge = 0.1,
                           .hub_height = 0};
}

/* The ground's stagnation layer (docs/flight-mechanics.md, "Local air"): within one rotor radius
 * delta of the ground the velocity's component towards it, w, becomes w f(zeta), f = zeta (2 -
 * zeta), zeta the height over delta (0 at the ground, 1 with zero slope at the layer's top), and
 * the flux it loses turns outward from where the wake axis meets the ground, u = rho w f'(zeta) /
 * (2 delta) for the in-plane offset rho: the axisymmetric stagnation flow, divergence-free for a
 * w constant across the layer. rel: the point from the hub, along: the wake's direction. */
static jt_vec3 ground_layer(const jt_rotor_wake *w, jt_vec3 rel, jt_vec3 along, double depth,
                            jt_vec3 v)
{
    double delta = w->radius, height = w->hub_height - depth;
    if (!(w->hub_height > 0) || !isfinite(w->hub_height) || !(height < delta)) {
        return v;
    }
    jt_vec3 down = jt_vec3_scale(w->normal_heli, -1.0);
    double zeta = height / delta, wn = jt_vec3_dot(v, down), a = jt_vec3_dot(along, down);
    jt_vec3 centre = jt_vec3_scale(along, w->hub_height / a); /* the axis at the ground */
    jt_vec3 off = jt_vec3_sub(rel, centre);
    off = jt_vec3_sub(off, jt_vec3_scale(down, jt_vec3_dot(off, down)));
    jt_vec3 tangential = jt_vec3_sub(v, jt_vec3_scale(down, wn));
    jt_vec3 normal = jt_vec3_scale(down, wn * zeta * (2.0 - zeta));
    jt_vec3 outward = jt_vec3_scale(off, wn * (1.0 - zeta) / delta);
    return jt_vec3_add(jt_vec3_add(tangential, normal), outward);
}

/* 1 inside, 0 outside, a cubic smoothstep across r = R +- e */
static double edge_factor(double r, double radius, double e)
{
    if (e <= 0) {
        return r <= radius ? 1.0 : 0.0;
    }
    if (r <= radius - e) {
        return 1.0;
    }
    if (r >= radius + e) {
        return 0.0;
    }
    double x = (radius + e - r) / (2.0 * e);
    return x * x * (3.0 - 2.0 * x);
}

jt_vec3 jt_rotor_wake_velocity(const jt_rotor_wake *w, jt_vec3 p_heli)
{
    const jt_vec3 zero = {0, 0, 0};
    if (!(w->v_induced > 0) || !(w->radius > 0)) {
        return zero;
    }
    double c = cos(w->chi);
    if (fabs(c) < 1e-12) {
        return zero; /* an edge-on wake: no point traces back along it to the disc */
    }
    jt_vec3 axis = jt_vec3_add(jt_vec3_scale(w->normal_heli, -c),
                               jt_vec3_scale(w->skew_heli, sin(w->chi)));
    jt_vec3 rel = jt_vec3_sub(p_heli, w->hub_heli);
    double depth = -jt_vec3_dot(rel, w->normal_heli); /* below the disc, along -normal */
    if (w->hub_height > 0 && isfinite(w->hub_height) && depth > w->hub_height) {
        return zero; /* below the ground */
    }
    /* where the wake goes down, distances run along its axis; in the windmill-brake state (chi
       > 90 deg: the flow through the disc turns up and the wake leaves above it) a point below
       is upstream of the wake and sees the actuator disc's field along the normal, which does
       not depend on chi, so it stays continuous as the flow through the disc changes sign */
    bool up = c < 0;
    double s = up ? -depth : depth / c;
    jt_vec3 along = up ? jt_vec3_scale(w->normal_heli, -1.0) : axis;
    jt_vec3 at_disc = up ? jt_vec3_add(rel, jt_vec3_scale(w->normal_heli, depth))
                         : jt_vec3_sub(rel, jt_vec3_scale(axis, s));
    double r = w->radius, growth = 1.0 + s / sqrt(s * s + r * r);
    double r_wake = s > 0 && !up ? r / sqrt(growth) : r; /* continuity: v A constant below */
    double f = edge_factor(jt_vec3_norm(at_disc), r_wake, w->edge * r_wake);
    if (f == 0.0) {
        return zero;
    }
    /* the induced velocity opposes the thrust: along the wake where it goes down; down the
       shaft (-n) in the windmill-brake state, slowing the air that comes up from below */
    jt_vec3 v = jt_vec3_scale(along, w->v_induced * growth * f);
    return ground_layer(w, rel, along, depth, v);
}

const char *jt_fade_law_name(jt_fade_law f)
{
    static const char *const names[] = {"linear", "cosine", "exponential"};
    return (int)f >= 0 && f <= JT_FADE_EXPONENTIAL ? names[f] : "unknown";
}

double jt_fade(jt_fade_law law, double length, double s)
{
    if (s <= 0) {
        return 1.0;
    }
    if (!(length > 0)) {
        return 0.0;
    }
    switch (law) {
    case JT_FADE_LINEAR:
        return s < length ? 1.0 - s / length : 0.0;
    case JT_FADE_COSINE:
        return s < length ? 0.5 * (1.0 + cos(pi * s / length)) : 0.0;
    case JT_FADE_EXPONENTIAL:
        return exp(-s / length);
    }
    return 0.0;
}

jt_vec3 jt_fuselage_gust(const jt_polar *dv_polar, jt_vec3 u_air_heli, double fade)
{
    double speed = jt_vec3_norm(u_air_heli);
    if (!(speed > 0) || fade == 0.0) {
        return (jt_vec3){0, 0, 0};
    }
    /* the helicopter moves against the air: its inflow direction is -u_air */
    jt_vec3 d = jt_vec3_scale(u_air_heli, -1.0 / speed);
    jt_coeffs dv = jt_polar_lookup_dir(dv_polar, d);
    return jt_vec3_scale((jt_vec3){dv.c[0], dv.c[1], dv.c[2]}, speed * fade);
}
