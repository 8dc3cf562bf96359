/* Rotor downwash against the actuator-disc law of momentum theory, the skewed wake's geometry,
 * the ground's stagnation layer, the fade laws, and the fuselage gust from a difference-vector
 * polar. */
#include "jt_test.h"

#include "jettison/airflow.h"
#include "jettison/helicopter.h"
#include "jettison/polar.h"

#include <math.h>
#include <string.h>

static const double pi = 3.14159265358979323846;

static jt_rotor_wake hover(void)
{
    return jt_rotor_wake_make((jt_vec3){0, 0, -2}, (jt_vec3){0, 0, -1}, 5.0, 10.0, 0.0,
                              (jt_vec3){0, 0, 0});
}

static void test_actuator_disc_law(void **state)
{
    (void)state;
    jt_rotor_wake w = hover();
    for (double s = -40; s <= 40; s += 0.5) { /* along the axis, below the hub (+z) */
        jt_vec3 v = jt_rotor_wake_velocity(&w, (jt_vec3){0, 0, -2 + s});
        assert_close(v.x, 0, 1e-15);
        assert_close(v.y, 0, 1e-15);
        assert_close(v.z, 10.0 * (1 + s / sqrt(s * s + 25.0)), 1e-12);
    }
    assert_close(jt_rotor_wake_velocity(&w, (jt_vec3){0, 0, -2}).z, 10.0, 1e-12); /* v_i */
    assert_close(jt_rotor_wake_velocity(&w, (jt_vec3){0, 0, 1e6}).z, 20.0, 1e-9); /* 2 v_i */
    assert_close(jt_rotor_wake_velocity(&w, (jt_vec3){0, 0, -1e6}).z, 0.0, 1e-9);
}

static void test_edge(void **state)
{
    (void)state;
    jt_rotor_wake w = hover();
    double at_disc = 10.0;
    assert_close(jt_rotor_wake_velocity(&w, (jt_vec3){0, 0.89 * 5, -2}).z, at_disc, 1e-12);
    assert_close(jt_rotor_wake_velocity(&w, (jt_vec3){5, 0, -2}).z, 0.5 * at_disc, 1e-12);
    assert_close(jt_rotor_wake_velocity(&w, (jt_vec3){0, -1.11 * 5, -2}).z, 0, 0);
    double last = at_disc; /* monotonic across the band */
    for (double r = 4.4; r <= 5.6; r += 0.01) {
        double v = jt_rotor_wake_velocity(&w, (jt_vec3){r * cos(1.0), r * sin(1.0), -2}).z;
        assert_true(v <= last + 1e-12);
        last = v;
    }
}

/* Below the disc the wake contracts with continuity: v(s) pi R_w^2 = v_i pi R^2. */
static void test_contraction(void **state)
{
    (void)state;
    jt_rotor_wake w = hover();
    w.edge = 0;
    for (double s = 0.5; s < 60; s *= 1.7) {
        double v = 10.0 * (1 + s / sqrt(s * s + 25.0)), r_wake = 5.0 * sqrt(10.0 / v);
        double in = jt_rotor_wake_velocity(&w, (jt_vec3){0.999 * r_wake, 0, -2 + s}).z;
        double out = jt_rotor_wake_velocity(&w, (jt_vec3){0, 1.001 * r_wake, -2 + s}).z;
        assert_close(in, v, 1e-12);
        assert_close(out, 0, 0);
        assert_close(v * r_wake * r_wake, 10.0 * 25.0, 1e-9); /* the mass flow */
    }
    /* far below: R / sqrt(2) */
    assert_close(jt_rotor_wake_velocity(&w, (jt_vec3){0.70 * 5, 0, 1e4}).z, 20, 1e-5);
    assert_close(jt_rotor_wake_velocity(&w, (jt_vec3){0.72 * 5, 0, 1e4}).z, 0, 0);
}

/* In forward flight the wake trails aft at chi from the normal: a point on the skewed axis at
 * depth h sits h tan(chi) aft of the hub. */
static void test_skewed_wake(void **state)
{
    (void)state;
    double chi = 30 * pi / 180, h = 3.0;
    jt_rotor_wake w = jt_rotor_wake_make((jt_vec3){0, 0, 0}, (jt_vec3){0, 0, -1}, 1.0, 8.0, chi,
                                         (jt_vec3){-20, 0, 0});
    assert_close(w.skew_heli.x, -1, 1e-15);
    jt_vec3 on_axis = {-h * tan(chi), 0, h};
    jt_vec3 v = jt_rotor_wake_velocity(&w, on_axis);
    double s = h / cos(chi), speed = 8.0 * (1 + s / sqrt(s * s + 1.0));
    assert_close(v.x, -speed * sin(chi), 1e-12);
    assert_close(v.z, speed * cos(chi), 1e-12);
    assert_close(jt_vec3_norm(jt_rotor_wake_velocity(&w, (jt_vec3){0, 0, h})), 0, 0); /* missed */
}

/* The windmill-brake state (chi > 90 deg): the flow through the disc turns up and the wake leaves
 * above the disc; below it, upstream of the wake, the actuator disc's field blows down the shaft
 * (-n): v_i (1 + s / sqrt(s^2 + R^2)) with s = -depth, v_i / 2 at depth R / sqrt(3) and 0 far
 * below, whatever chi (so continuous as the flow through the disc changes sign), and inside the
 * disc's own radius (no contraction upstream). Never up: the air coming up is slowed. */
static void test_windmill_wake(void **state)
{
    (void)state;
    double r = 2.0;
    for (int k = 0; k < 3; k++) {
        double chi = (95.0 + 40.0 * k) * pi / 180;
        jt_rotor_wake w = jt_rotor_wake_make((jt_vec3){0, 0, 0}, (jt_vec3){0, 0, -1}, r, 6.0,
                                             chi, (jt_vec3){-20, 0, -30});
        for (double h = 0.5; h < 20; h *= 1.5) {
            double speed = 6.0 * (1 - h / sqrt(h * h + r * r));
            jt_vec3 v = jt_rotor_wake_velocity(&w, (jt_vec3){0.3, -0.4, h});
            assert_close(v.z, speed, 1e-12); /* down */
            assert_close(v.x, 0, 1e-15);
            assert_close(v.y, 0, 1e-15);
        }
        assert_close(jt_rotor_wake_velocity(&w, (jt_vec3){0, 0, r / sqrt(3)}).z, 3.0, 1e-12);
        assert_close(jt_rotor_wake_velocity(&w, (jt_vec3){0, 0, 1e-9}).z, 6.0, 1e-6);
        assert_close(jt_rotor_wake_velocity(&w, (jt_vec3){0, 1.2 * r, 1}).z, 0, 0); /* outside */
    }
    /* the normal working state's wake at the mirror angle blows along its axis, down and aft */
    jt_rotor_wake n = jt_rotor_wake_make((jt_vec3){0, 0, 0}, (jt_vec3){0, 0, -1}, r, 6.0,
                                         pi / 4, (jt_vec3){-20, 0, 0});
    assert_true(jt_rotor_wake_velocity(&n, (jt_vec3){-0.5, 0, 1}).z > 0);
}

/* The divergence of the wake's field at p by central differences (1/s). */
static double divergence(const jt_rotor_wake *w, jt_vec3 p)
{
    const double e = 1e-5;
    double d = 0;
    for (int i = 0; i < 3; i++) {
        jt_vec3 a = p, b = p;
        double *pa = i == 0   ? &a.x
                     : i == 1 ? &a.y
                              : &a.z,
               *pb = i == 0   ? &b.x
                     : i == 1 ? &b.y
                              : &b.z;
        *pa += e;
        *pb -= e;
        jt_vec3 va = jt_rotor_wake_velocity(w, a), vb = jt_rotor_wake_velocity(w, b);
        d += ((i == 0   ? va.x
               : i == 1 ? va.y
                        : va.z) -
              (i == 0   ? vb.x
               : i == 1 ? vb.y
                        : vb.z)) /
             (2 * e);
    }
    return d;
}

/* Cheeseman-Bennett's factor (Padfield eq. 3.218) by hand; the ground's stagnation layer: the
 * flow towards the ground vanishes at it, turns outward as rho w / delta there, is the free
 * wake's from one radius above it, and conserves mass: its divergence is the free wake's times
 * f = zeta (2 - zeta) (the layer itself adds none). */
static void test_ground(void **state)
{
    (void)state;
    assert_close(jt_ground_effect_factor(5, 5, 0), 1 - 1.0 / 16, 1e-15);
    assert_close(jt_ground_effect_factor(5, 5, 2), 1 - 1.0 / 16 / 5, 1e-15); /* fades with mu */
    assert_close(jt_ground_effect_factor(5, 0, 0), 1, 0);
    assert_close(jt_ground_effect_factor(5, 0.5, 0), 0.5, 0);
    jt_rotor_wake w = hover(), free = hover(); /* hub at z -2, R 5, v_i 10 */
    w.hub_height = 20.0;                       /* the ground at z_heli = 18 */
    const double r = 5.0, z_ground = 18.0;
    /* from one radius above the ground, the free wake; the disc's own value is v_i */
    for (double z = -10; z <= z_ground - r; z += 0.5) {
        jt_vec3 p = {1.0, 0.5, z}, a = jt_rotor_wake_velocity(&w, p),
                b = jt_rotor_wake_velocity(&free, p);
        assert_close(a.x, b.x, 0);
        assert_close(a.z, b.z, 0);
    }
    assert_close(jt_rotor_wake_velocity(&w, (jt_vec3){0, 0, -2}).z, 10.0, 1e-12);
    for (double x = 0; x <= 3; x += 1) {
        jt_vec3 at = jt_rotor_wake_velocity(&w, (jt_vec3){x, 0, z_ground - 1e-12});
        double wn = jt_rotor_wake_velocity(&free, (jt_vec3){x, 0, z_ground - 1e-12}).z;
        assert_close(at.z, 0, 1e-11);
        assert_close(at.x, x * wn / r, 1e-9); /* outward, rho w / delta */
        assert_close(at.y, 0, 1e-12);
    }
    for (double zeta = 0.1; zeta < 1; zeta += 0.2) {
        jt_vec3 p = {1.5, 0.7, z_ground - zeta * r};
        double f = zeta * (2 - zeta);
        assert_close(jt_rotor_wake_velocity(&w, p).z, f * jt_rotor_wake_velocity(&free, p).z,
                     1e-12);
        assert_close(divergence(&w, p), f * divergence(&free, p), 1e-5);
    }
    assert_close(jt_rotor_wake_velocity(&w, (jt_vec3){0, 0, 18.5}).z, 0, 0); /* underground */
}

static void test_fade(void **state)
{
    (void)state;
    assert_close(jt_fade(JT_FADE_LINEAR, 2, 0), 1, 0);
    assert_close(jt_fade(JT_FADE_LINEAR, 2, 1), 0.5, 1e-15);
    assert_close(jt_fade(JT_FADE_LINEAR, 2, 3), 0, 0);
    assert_close(jt_fade(JT_FADE_COSINE, 2, 1), 0.5, 1e-15);
    assert_close(jt_fade(JT_FADE_COSINE, 2, 2), 0, 1e-15);
    assert_close(jt_fade(JT_FADE_COSINE, 2, 1e-4), 1, 1e-7); /* flat at the start */
    assert_close(jt_fade(JT_FADE_EXPONENTIAL, 2, 2), exp(-1), 1e-15);
    assert_string_equal(jt_fade_law_name(JT_FADE_COSINE), "cosine");
}

/* A constant difference vector (kriging's constant trend reproduces it exactly). */
static void test_fuselage_gust(void **state)
{
    (void)state;
    static const double dv[6] = {0.1, 0, -0.05};
    jt_polar *p = jt_test_constant_polar(JT_KIND_FLOW, dv, 0, 0);
    jt_vec3 g = jt_fuselage_gust(p, (jt_vec3){-30, 0, 5}, 0.5);
    double speed = sqrt(900 + 25);
    assert_close(g.x, 0.1 * speed * 0.5, 1e-9);
    assert_close(g.y, 0, 1e-9);
    assert_close(g.z, -0.05 * speed * 0.5, 1e-9);
    g = jt_fuselage_gust(p, (jt_vec3){0, 0, 0}, 1.0);
    assert_close(jt_vec3_norm(g), 0, 0);
    jt_polar_destroy(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_actuator_disc_law), cmocka_unit_test(test_edge),
        cmocka_unit_test(test_skewed_wake),       cmocka_unit_test(test_windmill_wake),
        cmocka_unit_test(test_ground),
        cmocka_unit_test(test_contraction),
        cmocka_unit_test(test_fade),              cmocka_unit_test(test_fuselage_gust),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
