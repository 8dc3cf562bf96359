/* The main rotor's real disc (docs/clearance.md, "The main rotor's disc"). Closed forms:
 * Padfield's first-harmonic flapping beta(psi) = beta0 + beta1c cos psi + beta1s sin psi, the
 * blade turned rigidly about its hinge at radius e, so that its tip stands (R - e) sin beta(psi)
 * above the hub plane (up the shaft n = (sin tau, 0, -cos tau), docs/frames.md) at radius e +
 * (R - e) cos beta; the distance from a flat face held above the hub plane to a thin disc is the
 * face's height less the disc's highest point under it. */
#include "jt_test.h"

#include "jettison/clearance.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double TAU = 5.0 * JT_DEG, R = 7.5, E = 0.3;
static const jt_vec3 HUB = {-0.0375, 0.0, -2.157};
enum { N_FLAT = 72 };

static jt_rotor_geom geom(int direction, double thickness)
{
    return (jt_rotor_geom){.hub_heli = HUB,
                           .shaft_tilt = TAU,
                           .direction = direction,
                           .radius = R,
                           .hinge_offset = E,
                           .thickness = thickness};
}

/* The closed form's point: radius rho, azimuth psi, height up above the hub plane. */
static jt_vec3 shaft_pt(int d, double rho, double psi, double up)
{
    jt_vec3 x = {cos(TAU), 0, sin(TAU)}, y = {0, 1, 0}, n = {sin(TAU), 0, -cos(TAU)};
    jt_vec3 p =
        jt_vec3_add(jt_vec3_scale(x, -rho * cos(psi)), jt_vec3_scale(y, d * rho * sin(psi)));
    return jt_vec3_add(HUB, jt_vec3_add(p, jt_vec3_scale(n, up)));
}

static double beta_at(const double b[3], double psi)
{
    return b[0] + b[1] * cos(psi) + b[2] * sin(psi);
}

/* The thin blade's tip, and a point of it at radius r. */
static jt_vec3 blade_pt(int d, const double b[3], double r, double psi)
{
    double beta = beta_at(b, psi);
    return shaft_pt(d, E + (r - E) * cos(beta), psi, (r - E) * sin(beta));
}

static jt_vec3 n_up(void)
{
    return (jt_vec3){sin(TAU), 0, -cos(TAU)};
}

/* A helicopter of two parts: a box fuselage below and a flat (open, zero-thickness) disc of
 * N_FLAT sides in the hub plane, the user's rotor mesh. */
static jt_mesh *flat_helicopter(int d)
{
    double xyz[3 * (N_FLAT + 1 + 8)];
    int tri[3 * (N_FLAT + 12)], part[N_FLAT + 12], nt = 0;
    jt_vec3 c = shaft_pt(d, 0, 0, 0);
    memcpy(xyz, (double[3]){c.x, c.y, c.z}, sizeof(double[3]));
    for (int j = 0; j < N_FLAT; j++) {
        jt_vec3 p = shaft_pt(d, R, 2 * JT_PI * j / N_FLAT, 0);
        memcpy(&xyz[3 * (j + 1)], (double[3]){p.x, p.y, p.z}, sizeof(double[3]));
        int t[3] = {0, j + 1, (j + 1) % N_FLAT + 1};
        memcpy(&tri[3 * nt], t, sizeof t);
        part[nt++] = 1;
    }
    static const int box[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6},
                                   {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},
                                   {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    for (int k = 0; k < 8; k++) {
        double *v = &xyz[3 * (N_FLAT + 1 + k)];
        v[0] = k & 1 ? 2 : -3;
        v[1] = k & 2 ? 1 : -1;
        v[2] = k & 4 ? 1 : -0.5;
    }
    for (int k = 0; k < 12; k++) {
        int t[3] = {N_FLAT + 1 + box[k][0], N_FLAT + 1 + box[k][1], N_FLAT + 1 + box[k][2]};
        memcpy(&tri[3 * nt], t, sizeof t);
        part[nt++] = 0;
    }
    const char *names[2] = {"fuselage", "main_rotor"};
    jt_mesh *m = NULL;
    jt_error err = {0};
    assert_int_equal(jt_mesh_from_arrays(xyz, N_FLAT + 9, tri, nt, part, names, 2, NULL, &m, &err),
                     JT_OK);
    return m;
}

/* A cube of side a with its faces along the shaft axes, centred at c. */
static jt_mesh *cube(double a)
{
    double xyz[24];
    static const int t[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    jt_vec3 x = {cos(TAU), 0, sin(TAU)}, y = {0, 1, 0}, z = {-sin(TAU), 0, cos(TAU)};
    for (int k = 0; k < 8; k++) {
        jt_vec3 p = jt_vec3_add(jt_vec3_scale(x, k & 1 ? a / 2 : -a / 2),
                                jt_vec3_add(jt_vec3_scale(y, k & 2 ? a / 2 : -a / 2),
                                            jt_vec3_scale(z, k & 4 ? a / 2 : -a / 2)));
        memcpy(&xyz[3 * k], (double[3]){p.x, p.y, p.z}, sizeof(double[3]));
    }
    jt_mesh *m = NULL;
    jt_error err = {0};
    assert_int_equal(jt_mesh_from_arrays(xyz, 8, &t[0][0], 12, NULL, NULL, 1, NULL, &m, &err),
                     JT_OK);
    return m;
}

static jt_flap_range steady(const double b[3])
{
    jt_flap_range r;
    jt_error err = {0};
    jt_flap_range_init(&r);
    assert_int_equal(jt_flap_range_add(&r, b, &err), JT_OK);
    return r;
}

static double nearest_vertex(const jt_mesh *m, jt_vec3 p)
{
    double d = INFINITY;
    for (int v = 0; v < jt_mesh_vertex_count(m); v++) {
        d = fmin(d, jt_vec3_dist(jt_mesh_vertex(m, v), p));
    }
    return d;
}

/* The user's flat disc turned by the trim's flapping: the tips at psi = 0, 90, 180, 270 deg
 * stand (R - e) sin beta(psi) above the hub plane at radius e + (R - e) cos beta, to rounding,
 * for both directions of rotation; the fuselage does not move. */
static void test_turned_tip_heights(void **state)
{
    (void)state;
    const double b[3] = {4 * JT_DEG, -2 * JT_DEG, 1.5 * JT_DEG};
    for (int d = -1; d <= 1; d += 2) {
        jt_mesh *h = flat_helicopter(d), *f = NULL;
        jt_rotor_geom g = geom(d, 0.0);
        jt_flap_range r = steady(b);
        jt_error err = {0};
        assert_int_equal(jt_rotor_flap_mesh(h, 1, &g, &r, b, false, &f, &err), JT_OK);
        assert_int_equal(jt_mesh_part_count(f), 2);
        assert_string_equal(jt_mesh_get_part(f, 1)->name, "main_rotor");
        for (int q = 0; q < 4; q++) {
            double psi = q * JT_PI / 2;
            jt_vec3 tip = blade_pt(d, b, R, psi);
            assert_true(nearest_vertex(f, tip) < 1e-12);
            double up = jt_vec3_dot(jt_vec3_sub(tip, HUB), n_up());
            assert_close(up, (R - E) * sin(beta_at(b, psi)), 1e-12);
        }
        assert_true(jt_mesh_get_part(f, 0)->bbox_max.z == jt_mesh_get_part(h, 0)->bbox_max.z);
        assert_true(jt_mesh_get_part(f, 0)->bbox_min.x == jt_mesh_get_part(h, 0)->bbox_min.x);
        jt_mesh_destroy(f);
        jt_mesh_destroy(h);
    }
}

/* The generated thick disc holds the blade's section (thickness t across it) at every tip,
 * within 1 cm: a point t/2 above (and below) the thin tip, 1 mm inboard, is inside; 1 cm
 * beyond that it is outside (the pads of docs/clearance.md are some 5 mm here). Closed and outward:
 * its volume is that of a disc pi R^2 t to the polygon's and the pads' (at most 5 mm a side),
 * positive. */
static void test_generated_tips(void **state)
{
    (void)state;
    const double b[3] = {5 * JT_DEG, -3 * JT_DEG, 2 * JT_DEG}, t = 0.12;
    for (int d = -1; d <= 1; d += 2) {
        jt_rotor_geom g = geom(d, t);
        jt_flap_range r = steady(b);
        jt_mesh *m = NULL;
        jt_error err = {0};
        assert_int_equal(jt_rotor_disc_mesh(&g, &r, "main_rotor", &m, &err), JT_OK);
        const jt_mesh_report *rep = jt_mesh_get_report(m);
        assert_int_equal(rep->open_edges, 0);
        assert_int_equal(rep->misoriented_edges, 0);
        jt_solid_props sp;
        assert_int_equal(jt_mesh_mass_props(m, 1.0, 0, NULL, &sp, &err), JT_OK);
        assert_int_equal(sp.flipped_parts, 0);
        assert_true(sp.volume > JT_PI * R * R * t);
        assert_true(sp.volume < JT_PI * R * R * (t + 0.01));
        for (int q = 0; q < 4; q++) {
            double psi = q * JT_PI / 2, beta = beta_at(b, psi);
            jt_vec3 tip = blade_pt(d, b, R - 0.001, psi);
            /* the blade's normal, in the (radius, up) plane */
            jt_vec3 normal = jt_vec3_sub(shaft_pt(d, -sin(beta), psi, cos(beta)), HUB);
            for (int side = -1; side <= 1; side += 2) {
                jt_vec3 in = jt_vec3_add(tip, jt_vec3_scale(normal, side * 0.5 * t));
                jt_vec3 out = jt_vec3_add(tip, jt_vec3_scale(normal, side * (0.5 * t + 0.01)));
                assert_true(jt_mesh_point_inside(m, 0, in));
                assert_false(jt_mesh_point_inside(m, 0, out));
            }
        }
        jt_mesh_destroy(m);
    }
}

/* The case the old check passes: a 0.2 m cube 0.4 m above the flat disc's hub plane, its centre
 * 4 m ahead of the hub (psi = 180 deg), is 0.3 m from the flat disc (0.4 - 0.1, exact) but the
 * disc coned 3.5 deg and tilted up at the front by beta1c = -3 deg (beta = 6.5 deg there) rises
 * (4 - e) sin 6.5 deg = 0.42 m at that radius: through the cube. */
static void test_strike_missed_by_flat_disc(void **state)
{
    (void)state;
    const double b[3] = {3.5 * JT_DEG, -3 * JT_DEG, 0};
    jt_mesh *h = flat_helicopter(1), *f = NULL, *s = cube(0.2);
    jt_rotor_geom g = geom(1, 0.0);
    jt_flap_range r = steady(b);
    jt_error err = {0};
    assert_int_equal(jt_rotor_flap_mesh(h, 1, &g, &r, b, false, &f, &err), JT_OK);
    jt_pose pose = {.rot = jt_mat3_identity(), .pos = shaft_pt(1, 4.0, JT_PI, 0.4)};
    bool skip[2] = {true, false};
    jt_clear_opts o = jt_clear_opts_default();
    o.skip_a = skip;
    jt_clear_result flat, coned;
    assert_int_equal(jt_clear_query(h, s, &pose, &o, &flat, &err), JT_OK);
    assert_int_equal(jt_clear_query(f, s, &pose, &o, &coned, &err), JT_OK);
    assert_false(flat.colliding);
    assert_close(flat.distance, 0.3, 1e-9);
    assert_true(coned.colliding);
    jt_mesh_destroy(f);
    jt_mesh_destroy(h);
    jt_mesh_destroy(s);
}

/* The part follows each state's trim: a 0.05 m cube whose lower face is 1.2 m above the hub
 * plane, centred over the turned tip at psi = 90 deg, is H - (R - e) sin beta(90 deg) from the
 * disc in each of two states (beta1s 1 and 4 deg: the tip there is the disc's highest point
 * under the cube), and the two distances differ by the closed form's difference. */
static void test_follows_the_trim(void **state)
{
    (void)state;
    const double H = 1.2;
    double d[2];
    for (int k = 0; k < 2; k++) {
        const double b[3] = {3 * JT_DEG, 0, (k == 0 ? 1 : 4) * JT_DEG};
        jt_mesh *h = flat_helicopter(1), *f = NULL, *s = cube(0.05);
        jt_rotor_geom g = geom(1, 0.0);
        jt_flap_range r = steady(b);
        jt_error err = {0};
        assert_int_equal(jt_rotor_flap_mesh(h, 1, &g, &r, b, false, &f, &err), JT_OK);
        double beta = beta_at(b, JT_PI / 2), rho = E + (R - E) * cos(beta);
        jt_pose pose = {.rot = jt_mat3_identity(), .pos = shaft_pt(1, rho, JT_PI / 2, H + 0.025)};
        jt_clear_result res;
        assert_int_equal(jt_clear_query(f, s, &pose, NULL, &res, &err), JT_OK);
        d[k] = res.distance;
        assert_close(d[k], H - (R - E) * sin(beta), 1e-9);
        assert_int_equal(res.part_a, 1);
        jt_mesh_destroy(f);
        jt_mesh_destroy(h);
        jt_mesh_destroy(s);
    }
    assert_close(d[0] - d[1],
                 (R - E) * (sin(6 * JT_DEG + 1 * JT_DEG) - sin(3 * JT_DEG + 1 * JT_DEG)), 1e-9);
}

/* The 6DoF helicopter's flapping changes over the flight: the disc over the range holds every
 * state's thin blade at every radius and azimuth sampled (not only the range's own 72
 * azimuths), and the range is each azimuth's least and largest beta. A meshed rotor over a
 * range that is not steady becomes the generated disc of its own radius. */
static void test_range_holds_every_state(void **state)
{
    (void)state;
    enum { NS = 5 };
    double states[NS][3];
    jt_flap_range r;
    jt_error err = {0};
    jt_flap_range_init(&r);
    for (int k = 0; k < NS; k++) { /* a flapping that drifts over the flight */
        double f = (double)k / (NS - 1);
        states[k][0] = (4 + 2 * f) * JT_DEG;
        states[k][1] = (-2 + 3 * f * f) * JT_DEG;
        states[k][2] = (1 - 2.5 * f) * JT_DEG;
        assert_int_equal(jt_flap_range_add(&r, states[k], &err), JT_OK);
    }
    assert_false(jt_flap_range_steady(&r));
    for (int j = 0; j < JT_ROTOR_AZIMUTHS; j += 9) {
        double psi = 2 * JT_PI * j / JT_ROTOR_AZIMUTHS, lo = INFINITY, hi = -INFINITY;
        for (int k = 0; k < NS; k++) {
            lo = fmin(lo, beta_at(states[k], psi));
            hi = fmax(hi, beta_at(states[k], psi));
        }
        assert_close(r.lo[j], lo, 1e-15);
        assert_close(r.hi[j], hi, 1e-15);
    }
    jt_mesh *h = flat_helicopter(1), *f = NULL;
    jt_rotor_geom g = geom(1, 0.02);
    assert_int_equal(jt_rotor_flap_mesh(h, 1, &g, &r, states[0], false, &f, &err), JT_OK);
    assert_int_equal(jt_mesh_get_report(f)->open_edges, 0);
    int rotor_tris = 0;
    for (int t = 0; t < jt_mesh_triangle_count(f); t++) {
        rotor_tris += jt_mesh_triangle_part(f, t) == 1;
    }
    assert_true(rotor_tris > 4 * JT_ROTOR_AZIMUTHS); /* the thick disc, not the 72-sided fan */
    for (int k = 0; k < NS; k++) {
        for (int a = 0; a < 360; a += 7) {
            for (double rr = 0.5; rr <= R - 0.01; rr += 1.7) {
                jt_vec3 p = blade_pt(1, states[k], rr, a * JT_DEG);
                assert_true(jt_mesh_point_inside(f, 1, p));
            }
        }
    }
    jt_mesh_destroy(f);
    jt_mesh_destroy(h);
}

/* A straight motion at velocity v (helicopter axes) from p0, n samples over duration. */
static jt_rel_motion straight(jt_vec3 p0, jt_vec3 v, double duration, int n)
{
    jt_rel_motion m = {.n = n, .samples = calloc((size_t)n, sizeof(jt_rel_sample))};
    assert_non_null(m.samples);
    for (int k = 0; k < n; k++) {
        double t = duration * k / (n - 1);
        m.samples[k] = (jt_rel_sample){.t = t,
                                       .pos_heli = jt_vec3_add(p0, jt_vec3_scale(v, t)),
                                       .vel_heli = v,
                                       .q_heli_from_store = {1, 0, 0, 0}};
    }
    return m;
}

/* The rotor checked on its own mesh and folded into the helicopter's check with it left out is
 * the single check of the helicopter with the flapped rotor in it (jt_rotor_flap_mesh): the
 * same verdict, first contact (to the time tolerance), carriage distance and part. And the
 * contact's time is the closed form's: a 0.2 m cube rising at 2 m/s up the shaft, its centre
 * 1 m below the hub plane 4 m ahead of the hub, meets the disc flapped to beta(180 deg) = 6.5
 * deg where the disc is lowest over it, at its inboard edge (3.9 m): the user's mesh is a fan
 * from the hub, so there it is the plane through the hub and the turned tip, at the height
 * 3.9 m x (R - e) sin beta / (e + (R - e) cos beta). The check reports the contact within
 * time_tol after it. */
static void test_fold_is_one_check(void **state)
{
    (void)state;
    const double b[3] = {3.5 * JT_DEG, -3 * JT_DEG, 0}, v = 2.0;
    jt_mesh *h = flat_helicopter(1), *whole = NULL, *piece = NULL, *s = cube(0.2);
    jt_rotor_geom g = geom(1, 0.0);
    jt_flap_range r = steady(b);
    jt_error err = {0};
    assert_int_equal(jt_rotor_flap_mesh(h, 1, &g, &r, b, false, &whole, &err), JT_OK);
    assert_int_equal(jt_rotor_part_mesh(h, 1, &g, &r, b, false, &piece, &err), JT_OK);
    jt_rel_motion m = straight(shaft_pt(1, 4.0, JT_PI, -1.0), jt_vec3_scale(n_up(), v), 1.0, 101);
    jt_clear_traj_opts o = jt_clear_traj_opts_default();
    o.store = (jt_mass_props){.mass = 1, .inertia_body = jt_mat3_identity()};
    o.t_separation = 0;
    o.margin = 0.1;
    o.keep_history = true;
    jt_clear_traj_result one, rest, rotor;
    assert_int_equal(jt_clear_trajectory(whole, s, &m, &o, &one, &err), JT_OK);
    bool skip[2] = {false, true};
    o.skip_a = skip;
    assert_int_equal(jt_clear_trajectory(h, s, &m, &o, &rest, &err), JT_OK);
    o.skip_a = NULL;
    assert_int_equal(jt_clear_trajectory(piece, s, &m, &o, &rotor, &err), JT_OK);
    assert_int_equal(jt_clear_traj_result_fold_part(&rest, 1, &rotor, &err), JT_OK);
    assert_int_equal(one.verdict, JT_CLEAR_COLLISION);
    assert_int_equal(rest.verdict, one.verdict);
    assert_int_equal(rest.contact.part_a, 1);
    assert_close(rest.contact.t, one.contact.t, o.time_tol);
    double beta = 6.5 * JT_DEG, tip_up = (R - E) * sin(beta), tip_rho = E + (R - E) * cos(beta);
    double t_closed = (3.9 * tip_up / tip_rho + 1.0 - 0.1) / v;
    assert_true(rest.contact.t >= t_closed - 1e-9);
    assert_true(rest.contact.t <= t_closed + o.time_tol + 1e-9);
    assert_close(rest.carriage.distance, one.carriage.distance, o.distance_tol);
    assert_int_equal(rest.carriage.part_a, one.carriage.part_a);
    assert_true(rest.margin_violated && one.margin_violated);
    assert_close(rest.margin.t, one.margin.t, o.time_tol);
    assert_int_equal(rest.n_history, one.n_history);
    jt_clear_traj_result_free(&one);
    jt_clear_traj_result_free(&rest);
    jt_clear_traj_result_free(&rotor);
    jt_rel_motion_free(&m);
    jt_mesh_destroy(whole);
    jt_mesh_destroy(piece);
    jt_mesh_destroy(h);
    jt_mesh_destroy(s);
}

/* A flapping that is not known (a trim table's NaN) is refused, naming the key that needs it;
 * so is a rotor that is none. */
static void test_refusals(void **state)
{
    (void)state;
    jt_flap_range r;
    jt_error err = {0};
    jt_flap_range_init(&r);
    const double nan3[3] = {NAN, NAN, NAN}, zero[3] = {0, 0, 0};
    assert_int_equal(jt_flap_range_add(&r, nan3, &err), JT_ERR_INPUT);
    assert_non_null(strstr(err.message, "clearance.main_rotor"));
    jt_mesh *m = NULL;
    assert_int_equal(
        jt_rotor_disc_mesh(&(jt_rotor_geom){.radius = 5, .direction = 1}, &r, "x", &m, &err),
        JT_ERR_INPUT); /* no thickness */
    assert_int_equal(jt_flap_range_add(&r, zero, &err), JT_OK);
    jt_rotor_geom g = geom(1, 0.1);
    g.hinge_offset = R;
    assert_int_equal(jt_rotor_disc_mesh(&g, &r, "x", &m, &err), JT_ERR_INPUT);
    assert_null(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_turned_tip_heights),
        cmocka_unit_test(test_generated_tips),
        cmocka_unit_test(test_strike_missed_by_flat_disc),
        cmocka_unit_test(test_follows_the_trim),
        cmocka_unit_test(test_range_holds_every_state),
        cmocka_unit_test(test_fold_is_one_check),
        cmocka_unit_test(test_refusals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
