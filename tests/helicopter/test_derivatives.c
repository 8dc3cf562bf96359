/* The quasi-steady loads that fly the helicopter after a release (jt_heli_loads) against
 * Helisim's stability derivatives for the same data sets, as tests/data/helicopter-data/
 * README.md quotes them ("Helisim stability derivatives (hover -> 140 kt)"):
 *   Puma  Zw -0.32 -> -0.95, Lp -1.61 -> -1.42, Mq -0.45 -> -0.97 (1/s)
 *   Bo105 Zw -0.32 -> -0.96, Lp -14.2 -> -13.2, Mq -3.75 -> -4.35 (1/s)
 * Heave damping is momentum theory plus blade-element lift and must agree closely; the
 * rotor's rate damping depends on flapping dynamics that a quasi-steady disc leaves out, so Lp
 * and Mq are held to their sign and size (measured: within 30 %; docs/helicopter.md). */
#include "jt_test.h"

#include "jettison/helicopter.h"
#include "jettison/units.h"

#include <math.h>
#include <stdio.h>

typedef struct derivs {
    double zw, lp, mq; /* 1/s: dZ/dw / m, dL/dp / Ixx, dM/dq / Iyy */
} derivs;

/* Central differences of the loads about the trim at V (kt), level flight, sea level. */
static derivs derivatives(const jt_heli *h, double kt)
{
    jt_trim t = jt_test_trim(h, kt * 0.514444, 0, 0, 1.225, 0);
    const double dw = 0.05, dr = 0.005;
    jt_vec3 zero = {0, 0, 0}, f1, m1, f2, m2;
    jt_vec3 up = t.v_heli, down = t.v_heli;
    up.z += dw;
    down.z -= dw;
    derivs d;
    jt_heli_loads(h, &t.x, up, zero, 1.225, &f1, &m1);
    jt_heli_loads(h, &t.x, down, zero, 1.225, &f2, &m2);
    d.zw = (f1.z - f2.z) / (2 * dw) / h->mass;
    jt_heli_loads(h, &t.x, t.v_heli, (jt_vec3){dr, 0, 0}, 1.225, &f1, &m1);
    jt_heli_loads(h, &t.x, t.v_heli, (jt_vec3){-dr, 0, 0}, 1.225, &f2, &m2);
    d.lp = (m1.x - m2.x) / (2 * dr) / h->ixx;
    jt_heli_loads(h, &t.x, t.v_heli, (jt_vec3){0, dr, 0}, 1.225, &f1, &m1);
    jt_heli_loads(h, &t.x, t.v_heli, (jt_vec3){0, -dr, 0}, 1.225, &f2, &m2);
    d.mq = (m1.y - m2.y) / (2 * dr) / h->iyy;
    printf("%s %3.0f kt: Zw %.3f  Lp %.3f  Mq %.3f 1/s\n", h->name, kt, d.zw, d.lp, d.mq);
    return d;
}

static void check(const char *file, const derivs want[2])
{
    jt_heli h = jt_test_load_heli(file);
    const double kts[2] = {0, 140};
    for (int i = 0; i < 2; i++) {
        derivs d = derivatives(&h, kts[i]);
        assert_close(d.zw, want[i].zw, 0.05 * fabs(want[i].zw));
        assert_true(d.lp < 0 && fabs(d.lp / want[i].lp - 1) < 0.35);
        assert_true(d.mq < 0 && fabs(d.mq / want[i].mq - 1) < 0.35);
    }
}

static void test_puma(void **state)
{
    (void)state;
    const derivs helisim[2] = {{-0.32, -1.61, -0.45}, {-0.95, -1.42, -0.97}};
    check("puma", helisim);
}

static void test_bo105(void **state)
{
    (void)state;
    const derivs helisim[2] = {{-0.32, -14.2, -3.75}, {-0.96, -13.2, -4.35}};
    check("bo105", helisim);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_puma),
        cmocka_unit_test(test_bo105),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
