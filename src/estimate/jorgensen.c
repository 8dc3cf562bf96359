/* Loads of a body of revolution at any angle of attack: Jorgensen, NASA TR R-474 (1977).
 *
 * Design: the method needs only a few integrals of the radius r(x) (volume, base area,
 * planform area and its centroid), so every body becomes a polyline profile first and the
 * integrals are exact for it; a parametric nose-cylinder-tail shape is sampled finely (the
 * error is O(1/n^2), ~1e-7 here). A panel or slender-body strip integration at each direction
 * was rejected: the method's own closed form is all the data behind it support.
 *
 * For the total angle of attack alpha_c between the body's axis and its velocity (0..180 deg),
 *   C_N  = (A_b/A_r) sin 2a cos(a/2) + eta C_dn (A_p/A_r) sin^2 a
 *   C_mJ = ((V - A_b (l - x_m)) / (A_r l_r)) sin 2a cos(a/2)
 *          + eta C_dn (A_p/A_r) ((x_m - x_p)/l_r) sin^2 a          (nose up about x_m)
 *   C_A  = ca0 cos^2 a nose first (cos a >= 0), -ca180 cos^2 a base first.
 * Roll symmetry puts both in the cross-flow plane: with the unit cross-flow direction
 * n = (0, d_y, d_z)/|.| the force is -C_N n (it opposes the cross-flow motion) and the moment
 * C_mJ (n x e_x); docs/estimate.md derives the signs. */
#include "jettison/estimate.h"
#include "jettison/samples.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { END_POINTS = 2000 }; /* profile points per nose or tail */

static const double pi = 3.14159265358979323846;

/* Radius at distance s (0..len) from the cylinder towards an end of radius r_end. */
static double end_radius(jt_end_shape shape, double big_r, double r_end, double len, double s)
{
    double h = big_r - r_end;
    if (len <= 0 || h <= 0) {
        return big_r;
    }
    s = fmin(fmax(s, 0.0), len);
    switch (shape) {
    case JT_END_CONE: return big_r - h * s / len;
    case JT_END_ELLIPSE: {
        double t = s / len;
        return r_end + h * sqrt(fmax(0.0, 1 - t * t));
    }
    case JT_END_OGIVE:
    default: {
        /* circle of radius rho tangent to the cylinder at s = 0, through (len, r_end) */
        double rho = (len * len + h * h) / (2 * h);
        return big_r - rho + sqrt(fmax(0.0, rho * rho - s * s));
    }
    }
}

double jt_body_shape_radius(const jt_body_shape *s, double x)
{
    if (x < 0 || x > s->length) {
        return 0;
    }
    double big_r = s->diameter / 2, tail_start = s->length - s->tail_length;
    if (x < s->nose_length) {
        return end_radius(s->nose_shape, big_r, 0, s->nose_length, s->nose_length - x);
    }
    if (x > tail_start) {
        return end_radius(s->tail_shape, big_r, s->base_diameter / 2, s->tail_length,
                          x - tail_start);
    }
    return big_r;
}

static jt_status check_shape(const jt_body_shape *s, jt_error *err)
{
    if (!(s->length > 0) || !(s->diameter > 0)) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, s->length > 0 ? "store.diameter" : "store.length",
                       "expected a positive length and diameter, got %g m and %g m", s->length,
                       s->diameter);
    }
    if (!(s->nose_length > 0) || !(s->tail_length >= 0) ||
        !(s->nose_length + s->tail_length <= s->length)) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "store.nose.length",
                       "expected nose length > 0, tail length >= 0 and their sum <= the length "
                       "%g m, got %g m and %g m",
                       s->length, s->nose_length, s->tail_length);
    }
    if (!(s->base_diameter >= 0 && s->base_diameter <= s->diameter)) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "store.tail.base_diameter",
                       "expected 0 ... the diameter %g m, got %g m", s->diameter, s->base_diameter);
    }
    /* a tangent ogive longer than its radius drop turns past the vertical */
    if (s->nose_shape == JT_END_OGIVE && s->nose_length < s->diameter / 2) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "store.nose.length",
                       "an ogive nose must be at least the radius %g m long, got %g m",
                       s->diameter / 2, s->nose_length);
    }
    double drop = (s->diameter - s->base_diameter) / 2;
    if (s->tail_shape == JT_END_OGIVE && s->tail_length > 0 && s->tail_length < drop) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "store.tail.length",
                       "an ogive tail must be at least its radius drop %g m long, got %g m", drop,
                       s->tail_length);
    }
    return JT_OK;
}

jt_status jt_body_props_from_shape(const jt_body_shape *s, jt_body_props *out, jt_error *err)
{
    jt_status st = check_shape(s, err);
    if (st != JT_OK) {
        return st;
    }
    int n = 2 * (END_POINTS + 1) + 2;
    double *x = malloc(2 * (size_t)n * sizeof *x);
    if (x == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory for the body profile");
    }
    double *r = x + n, tail_start = s->length - s->tail_length;
    int k = 0;
    for (int i = 0; i <= END_POINTS; i++) {
        x[k] = s->nose_length * i / END_POINTS;
        r[k] = jt_body_shape_radius(s, x[k]);
        k++;
    }
    for (int i = 0; i <= END_POINTS; i++) {
        x[k] = tail_start + s->tail_length * i / END_POINTS;
        r[k] = i == 0 ? s->diameter / 2 : jt_body_shape_radius(s, x[k]);
        k++;
    }
    /* The ends exactly: the nose's point, and the base (a blunt one, of a tail shorter than its
       drop, closes with a vertical step). Sampled, x = len * n / n can fall short of len by a
       rounding, and an ellipse's radius there is sqrt(2 eps) of the drop: a base of 1e-16 m2
       that would give a closed body damping and call it not pointed. */
    r[0] = 0;
    r[k - 1] = s->base_diameter / 2;
    x[k - 1] = s->length;
    st = jt_body_props_from_profile(x, r, k, out, err);
    free(x);
    return st;
}

jt_status jt_body_props_from_profile(const double *x, const double *r, int n, jt_body_props *out,
                                     jt_error *err)
{
    if (n < 2 || x[0] != 0 || r[0] != 0) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "store.profile",
                       "expected at least 2 points starting at a pointed nose (0, 0), got %d", n);
    }
    jt_body_props p = {.length = x[n - 1], .base_area = pi * r[n - 1] * r[n - 1]};
    double moment = 0, rmax = 0;
    for (int i = 1; i < n; i++) {
        double x0 = x[i - 1], r0 = r[i - 1], h = x[i] - x0, r1 = r[i];
        if (!(h >= 0) || !(r1 >= 0)) {
            return jt_fail(err, JT_ERR_INPUT, "", 0, "store.profile",
                           "point %d: expected x not decreasing and r >= 0, got (%g, %g) m", i + 1,
                           x[i], r1);
        }
        p.volume += pi * h * (r0 * r0 + r0 * r1 + r1 * r1) / 3;
        p.planform_area += h * (r0 + r1);
        /* int 2 r x dx over the segment, r and x linear in t */
        moment += 2 * h * (r0 * x0 + r0 * h / 2 + (r1 - r0) * x0 / 2 + (r1 - r0) * h / 3);
        rmax = fmax(rmax, r1);
    }
    if (!(p.length > 0) || !(rmax > 0)) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "store.profile",
                       "expected a body of positive length and radius");
    }
    p.diameter = 2 * rmax;
    p.planform_x = moment / p.planform_area;
    *out = p;
    return JT_OK;
}

double jt_estimate_cdn(jt_cdn_regime regime, double given)
{
    switch (regime) {
    case JT_CDN_SUBCRITICAL: return 1.2;
    case JT_CDN_SUPERCRITICAL: return 0.5;
    case JT_CDN_GIVEN:
    default: return given;
    }
}

double jt_estimate_eta(double fineness)
{
    double f = fmin(fmax(fineness, 1.0), 60.0), q = 13.006 / (f + 24.368);
    return 1 - 23.009 / (f + 122.769) - q * q;
}

jt_store_estimate jt_store_estimate_default(void)
{
    return (jt_store_estimate){
        .moment_x = NAN, .regime = JT_CDN_SUBCRITICAL, .eta = NAN, .ca0 = NAN, .ca180 = NAN};
}

jt_status jt_store_estimate_resolve(const jt_store_estimate *e, jt_store_estimate *out,
                                    jt_error *err)
{
    jt_store_estimate r = *e;
    const jt_body_props *b = &e->body;
    if (!(b->length > 0) || !(b->diameter > 0) || !(b->planform_area > 0)) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "store",
                       "the body has no length, diameter or planform: compute it with "
                       "jt_body_props_from_shape or _from_profile");
    }
    r.ref_area = e->ref_area > 0 ? e->ref_area : pi * b->diameter * b->diameter / 4;
    r.ref_length = e->ref_length > 0 ? e->ref_length : b->length;
    r.moment_x = isnan(e->moment_x) ? b->length / 2 : e->moment_x;
    r.eta = isnan(e->eta) ? jt_estimate_eta(b->length / b->diameter) : e->eta;
    r.cdn = jt_estimate_cdn(e->regime, e->cdn);
    r.regime = JT_CDN_GIVEN;
    r.ca180 = isnan(e->ca180) ? e->ca0 : e->ca180;
    if (e->ref_area < 0 || e->ref_length < 0 || !isfinite(r.moment_x)) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "reference",
                       "expected a positive area and length (or 0 for the defaults) and a finite "
                       "moment point, got %g m2, %g m, %g m",
                       e->ref_area, e->ref_length, r.moment_x);
    }
    if (!(r.eta >= 0 && r.eta <= 1) || !(r.cdn >= 0 && r.cdn < 10)) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "aero.cross_flow_drag",
                       "expected eta in 0 ... 1 and a cross-flow drag coefficient in 0 ... 10, "
                       "got %g and %g",
                       r.eta, r.cdn);
    }
    if (!isfinite(r.ca0) || !isfinite(r.ca180)) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "aero.axial_force",
                       "expected the zero-lift axial force coefficient C_A0 (a drop tank: "
                       "~0.1 ... 0.3 on its cross-section), got %g",
                       r.ca0);
    }
    *out = r;
    return JT_OK;
}

void jt_estimate_body_coeffs(const jt_store_estimate *e, double alpha_deg, double beta_deg,
                             double c[6])
{
    const jt_body_props *b = &e->body;
    jt_vec3 d = jt_dir_from_angles_deg(alpha_deg, beta_deg);
    double cross = hypot(d.y, d.z);           /* sin alpha_c, >= 0 */
    double cosc = fmax(-1.0, fmin(1.0, d.x)); /* cos alpha_c */
    double ac = atan2(cross, cosc);           /* alpha_c in [0, pi] */
    double ny = cross > 0 ? d.y / cross : 0, nz = cross > 0 ? d.z / cross : 0;
    double pot = 2 * cross * cosc * cos(ac / 2); /* sin 2a cos(a/2) */
    double visc = e->eta * e->cdn * (b->planform_area / e->ref_area) * cross * cross;
    double cn = (b->base_area / e->ref_area) * pot + visc;
    double munk =
        (b->volume - b->base_area * (b->length - e->moment_x)) / (e->ref_area * e->ref_length);
    double cm = munk * pot + visc * (e->moment_x - b->planform_x) / e->ref_length;
    double ca = (cosc >= 0 ? e->ca0 : -e->ca180) * cosc * cosc;
    c[0] = -ca;
    c[1] = -cn * ny;
    c[2] = -cn * nz;
    c[3] = 0; /* a body of revolution has no roll moment */
    c[4] = cm * nz;
    c[5] = -cm * ny;
}

jt_status jt_estimate_store_samples(const jt_store_estimate *e, const double (*angles_deg)[2],
                                    int n, double (*c)[6], jt_error *err)
{
    jt_store_estimate r;
    jt_status st = jt_store_estimate_resolve(e, &r, err);
    for (int i = 0; st == JT_OK && i < n; i++) {
        jt_estimate_body_coeffs(&r, angles_deg[i][0], angles_deg[i][1], c[i]);
    }
    return st;
}

jt_store_damping jt_estimate_store_damping(const jt_store_estimate *e)
{
    const jt_body_props *b = &e->body;
    double arm = (b->length - e->moment_x) / e->ref_length;
    double cmq = -4.0 * b->base_area / e->ref_area * arm * arm;
    return (jt_store_damping){0.0, cmq, cmq};
}

/* The reference goes into the samples CSV's comment as the lines src/polar/samples_reference.c
 * reads back, so the polar gets the same area, length and moment point as the estimate used. */
void jt_estimate_store_reference(const jt_store_estimate *e, jt_samples_reference *out)
{
    memset(out, 0, sizeof *out);
    out->has_area = out->has_length = out->has_moment_point = true;
    out->area = e->ref_area;
    out->length = e->ref_length;
    /* 0 - x: exactly -x, and +0 (not -0) for a moment point at the nose tip */
    out->moment_point = (jt_vec3){0.0 - e->moment_x, 0.0, 0.0};
}
