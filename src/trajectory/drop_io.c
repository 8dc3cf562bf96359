/* A drop's trajectory written out (CSV and HDF5, include/jettison/drop.h) and its motion
 * relative to the helicopter and its separation read back from the HDF5 file (what
 * `jettison clear` evaluates). */
#define _POSIX_C_SOURCE 200809L
#include "jettison/drop.h"

#include "core/h5_util.h"
#include "core/util.h"
#include "trajectory/drop_impl.h"
#include "trajectory/traj_columns.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

static void write_row(FILE *fp, const drop_ctx *x, const jt_traj_sample *s)
{
    const jt_drop_case *c = x->c;
    const jt_drop_result *r = x->r;
    const double deg = 180.0 / 3.14159265358979323846;
    double psi, theta, phi;
    jt_quat_to_euler321(s->q_ned_from_body, &psi, &theta, &phi);
    jt_vec3 heli_pos;
    jt_quat heli_q;
    jt_drop_heli_pose(c, r, s->t, &heli_pos, &heli_q);
    jt_mat3 heli_from_ned = jt_mat3_transpose(jt_quat_to_mat3(heli_q));
    jt_vec3 p = jt_mat3_apply(heli_from_ned, jt_vec3_sub(s->pos_ned, heli_pos));
    double hpsi, htheta, hphi;
    jt_quat_to_euler321(heli_q, &hpsi, &htheta, &hphi);
    fprintf(fp, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,"
                "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g",
            s->t, s->pos_ned.x, s->pos_ned.y, s->pos_ned.z, phi * deg, theta * deg, psi * deg,
            s->vel_ned.x, s->vel_ned.y, s->vel_ned.z, s->omega_body.x * deg,
            s->omega_body.y * deg, s->omega_body.z * deg, p.x, p.y, p.z,
            jt_vec3_dist(p, c->mount_heli), heli_pos.x, heli_pos.y, heli_pos.z, hphi * deg,
            htheta * deg, hpsi * deg);
    jt_drop_inflow in = jt_drop_inflow_of(x, s);
    fprintf(fp, ",%.9g,%.9g,%.9g\n", in.airspeed, in.alpha_deg, in.beta_deg);
}

jt_status jt_drop_write_csv(const jt_drop_case *c, const jt_drop_result *r, const char *path,
                            jt_error *err)
{
    jt_atomic_file f;
    jt_status st = jt_atomic_open(&f, path, err);
    if (st != JT_OK) {
        return st;
    }
    fprintf(f.fp, "time_s,x_ned_m,y_ned_m,z_ned_m,roll_deg,pitch_deg,yaw_deg,vn_m_s,ve_m_s,"
                  "vd_m_s,p_deg_s,q_deg_s,r_deg_s,x_heli_m,y_heli_m,z_heli_m,"
                  "distance_from_mount_m,heli_x_ned_m,heli_y_ned_m,heli_z_ned_m,"
                  "heli_roll_deg,heli_pitch_deg,heli_yaw_deg,airspeed_m_s,alpha_deg,beta_deg\n");
    drop_ctx x;
    jt_drop_airflow_of(c, r, &x);
    for (int i = 0; i < r->store.n; i++) {
        write_row(f.fp, &x, &r->store.samples[i]);
    }
    return jt_atomic_commit(&f, err);
}

/* ---- HDF5 ---- */

typedef struct h5_ctx {
    const jt_drop_case *c;
    const jt_drop_result *r;
} h5_ctx;

/* One [n][k] dataset of column col of the n samples of size stride at samples, in group
 * (the column's name after it). */
static jt_status put_column(const jt_h5f *f, const char *group, const jt_traj_column *col,
                            const void *samples, size_t stride, int n)
{
    char name[64];
    snprintf(name, sizeof name, "%s/%s", group, col->name);
    int k = col->k;
    double *v = malloc(sizeof *v * (size_t)(n > 0 ? n : 1) * (size_t)k);
    if (v == NULL) {
        return jt_fail(f->err, JT_ERR_NOMEM, f->path, 0, name, "out of memory");
    }
    for (int i = 0; i < n; i++) {
        memcpy(v + (size_t)i * (size_t)k, (const char *)samples + (size_t)i * stride + col->off,
               sizeof *v * (size_t)k);
    }
    hsize_t dims[2] = {(hsize_t)n, (hsize_t)k};
    jt_status st = jt_h5_put_doubles(f, name, k == 1 ? 1 : 2, dims, v);
    free(v);
    return st;
}

static jt_status put_vec(const jt_h5f *f, const char *name, jt_vec3 v)
{
    hsize_t dims[1] = {3};
    return jt_h5_put_doubles(f, name, 1, dims, (const double[]){v.x, v.y, v.z});
}

/* The helicopter's reference point and attitude at the store's sample times. */
static jt_status put_heli_poses(const jt_h5f *f, const jt_drop_case *c, const jt_drop_result *r)
{
    int n = r->store.n;
    jt_heli_sample *h = malloc(sizeof *h * (size_t)(n > 0 ? n : 1));
    jt_status st = h != NULL ? JT_OK
                             : jt_fail(f->err, JT_ERR_NOMEM, f->path, 0, "", "out of memory");
    for (int i = 0; st == JT_OK && i < n; i++) {
        jt_drop_heli_pose(c, r, r->store.samples[i].t, &h[i].pos_ned, &h[i].q_ned_from_heli);
        jt_drop_flapping(c, r, r->store.samples[i].t, h[i].flapping);
    }
    for (int i = 0; st == JT_OK && i < JT_TRAJ_HELI_COLUMNS; i++) {
        st = put_column(f, "/helicopter", &jt_traj_heli_columns[i], h, sizeof *h, n);
    }
    free(h);
    return st;
}

/* The motion relative to the helicopter (jt_drop_relative_motion): what `jettison clear`
 * reads back. Names say the frame: heli = helicopter axes, store = store axes. */
static jt_status put_relative(const jt_h5f *f, const jt_drop_case *c, const jt_drop_result *r)
{
    jt_rel_motion rel;
    jt_status st = jt_drop_relative_motion(c, r, &rel, f->err);
    st = st == JT_OK ? jt_h5_put_group(f, "/relative") : st;
    for (int i = 0; st == JT_OK && i < JT_TRAJ_REL_COLUMNS; i++) {
        st = put_column(f, "/relative", &jt_traj_rel_columns[i], rel.samples,
                        sizeof *rel.samples, rel.n);
    }
    jt_rel_motion_free(&rel);
    return st;
}

/* /release: the end of the constrained phase (NaN: a hang-up) and whether the flight ended
 * once the store had left the danger volume. */
static jt_status put_release(const jt_h5f *f, const jt_drop_result *r)
{
    const jt_drop_separation *s = &r->separation;
    jt_status st = jt_h5_put_group(f, "/release");
    st = st == JT_OK ? jt_h5_put_double(f, "/release/t_separation", s->reached ? s->t : NAN) : st;
    st = st == JT_OK ? put_vec(f, "/release/vel_heli", s->vel_heli) : st;
    st = st == JT_OK ? put_vec(f, "/release/omega_store", s->omega_store) : st;
    return st == JT_OK ? jt_h5_put_double(f, "/release/left", r->left ? 1.0 : 0.0) : st;
}

static jt_status read_release(const jt_h5f *f, jt_drop_separation *s)
{
    double v[3], w[3], t = NAN;
    hsize_t three[1] = {3};
    jt_status st = jt_h5_need(f, "/release/t_separation", "dataset");
    st = st == JT_OK ? jt_h5_get_double(f, "/release/t_separation", &t) : st;
    st = st == JT_OK ? jt_h5_get_doubles(f, "/release/vel_heli", 1, three, v) : st;
    st = st == JT_OK ? jt_h5_get_doubles(f, "/release/omega_store", 1, three, w) : st;
    *s = (jt_drop_separation){isfinite(t), t, {v[0], v[1], v[2]}, {w[0], w[1], w[2]}};
    return st;
}

typedef struct motion_in {
    jt_rel_motion *traj;
    jt_drop_separation *sep;
} motion_in;

static jt_status read_motion(const jt_h5f *f, void *ctx)
{
    motion_in *in = ctx;
    jt_rel_motion *out = in->traj;
    int n = 0;
    jt_status st = jt_h5_length(f, "/relative/time", &n);
    if (st == JT_OK && n < 1) {
        st = jt_fail(f->err, JT_ERR_FORMAT, f->path, 0, "/relative/time", "no samples");
    }
    double *v = st == JT_OK ? malloc(sizeof *v * 4 * (size_t)n) : NULL;
    out->samples = st == JT_OK ? calloc((size_t)n, sizeof *out->samples) : NULL;
    if (st == JT_OK && (v == NULL || out->samples == NULL)) {
        st = jt_fail(f->err, JT_ERR_NOMEM, f->path, 0, "", "no memory for %d samples", n);
    }
    for (int i = 0; st == JT_OK && i < JT_TRAJ_REL_COLUMNS; i++) {
        const jt_traj_column *m = &jt_traj_rel_columns[i];
        char name[64];
        snprintf(name, sizeof name, "/relative/%s", m->name);
        hsize_t dims[2] = {(hsize_t)n, (hsize_t)m->k};
        st = jt_h5_get_doubles(f, name, m->k == 1 ? 1 : 2, dims, v);
        for (int j = 0; st == JT_OK && j < n; j++) {
            memcpy((char *)&out->samples[j] + m->off, v + (size_t)j * (size_t)m->k,
                   sizeof *v * (size_t)m->k);
        }
    }
    for (int j = 1; st == JT_OK && j < n; j++) {
        if (!(out->samples[j].t > out->samples[j - 1].t)) {
            st = jt_fail(f->err, JT_ERR_FORMAT, f->path, 0, "/relative/time",
                         "sample %d: times must increase", j);
        }
    }
    free(v);
    out->n = st == JT_OK ? n : 0;
    return st == JT_OK ? read_release(f, in->sep) : st;
}

jt_status jt_drop_read_motion(const char *path, jt_rel_motion *out, jt_drop_separation *sep,
                              jt_error *err)
{
    memset(out, 0, sizeof *out);
    motion_in in = {out, sep};
    jt_status st = jt_h5_load(path, "a drop trajectory (jettison drop -o X.h5, format 3)",
                              read_motion, &in, err);
    if (st != JT_OK) {
        jt_rel_motion_free(out);
    }
    return st;
}

typedef struct flapping_in {
    double (**beta)[3];
    int *n;
} flapping_in;

static jt_status read_flapping(const jt_h5f *f, void *ctx)
{
    flapping_in *in = ctx;
    int n = 0;
    jt_status st = jt_h5_need(f, "/helicopter/flapping", "dataset");
    st = st == JT_OK ? jt_h5_length(f, "/relative/time", &n) : st; /* a row per sample */
    if (st == JT_OK && n < 1) {
        st = jt_fail(f->err, JT_ERR_FORMAT, f->path, 0, "/helicopter/flapping", "no samples");
    }
    double(*beta)[3] = st == JT_OK ? malloc(sizeof *beta * (size_t)n) : NULL;
    if (st == JT_OK && beta == NULL) {
        st = jt_fail(f->err, JT_ERR_NOMEM, f->path, 0, "", "no memory for %d samples", n);
    }
    hsize_t dims[2] = {(hsize_t)n, 3};
    st = st == JT_OK ? jt_h5_get_doubles(f, "/helicopter/flapping", 2, dims, &beta[0][0]) : st;
    if (st != JT_OK) {
        free(beta);
        return st;
    }
    *in->beta = beta;
    *in->n = n;
    return JT_OK;
}

jt_status jt_drop_read_flapping(const char *path, double (**beta)[3], int *n, jt_error *err)
{
    *beta = NULL;
    *n = 0;
    flapping_in in = {beta, n};
    return jt_h5_load(path, "a drop trajectory (jettison drop -o X.h5, format 3)", read_flapping,
                      &in, err);
}

/* /store/v_air_store [n][3]: what the polar was looked up at (jt_drop_inflow_at). */
static jt_status put_inflow(const jt_h5f *f, const jt_drop_case *c, const jt_drop_result *r)
{
    int n = r->store.n;
    double *v = malloc(sizeof *v * 3 * (size_t)(n > 0 ? n : 1));
    if (v == NULL) {
        return jt_fail(f->err, JT_ERR_NOMEM, f->path, 0, "", "out of memory");
    }
    drop_ctx x;
    jt_drop_airflow_of(c, r, &x);
    for (int i = 0; i < n; i++) {
        jt_vec3 a = jt_drop_inflow_of(&x, &r->store.samples[i]).v_air_store;
        memcpy(v + 3 * i, (const double[]){a.x, a.y, a.z}, sizeof(double[3]));
    }
    hsize_t d3[2] = {(hsize_t)n, 3};
    jt_status st = jt_h5_put_doubles(f, "/store/v_air_store", 2, d3, v);
    free(v);
    return st;
}

/* /state: the flight state the drop was run at (SI), its manoeuvre (turn_rate, n) and, with a
 * ground, its height and the landing (NaN when the store did not land): what a run's export
 * writes as attributes of its state groups. */
static jt_status put_state(const jt_h5f *f, const jt_drop_result *r)
{
    const jt_trim_query *q = &r->state;
    bool landed = r->ground && r->landed;
    const struct {
        const char *name;
        double v;
    } v[] = {{"V", q->V},
             {"R", q->R},
             {"S", q->S},
             {"dt", q->dt},
             {"altitude", q->altitude},
             {"turn_rate", q->turn_rate},
             {"n", 1.0 + q->delta_n},
             {"H", q->ground ? q->height : NAN},
             {"t_ground", landed ? r->t_ground : NAN},
             {"ground_x", landed ? r->ground_pos_ned.x : NAN},
             {"ground_y", landed ? r->ground_pos_ned.y : NAN}};
    jt_status st = jt_h5_put_group(f, "/state");
    for (size_t i = 0; st == JT_OK && i < sizeof v / sizeof v[0]; i++) {
        char name[32];
        snprintf(name, sizeof name, "/state/%s", v[i].name);
        st = jt_h5_put_double(f, name, v[i].v);
    }
    return st;
}

static jt_status write_traj_h5(const jt_h5f *f, const void *ctx)
{
    const h5_ctx *x = ctx;
    const jt_traj *tr = &x->r->store;
    const jt_quat q = x->r->heli_q_ned_from_heli;
    jt_status st = jt_h5_put_attr_str(f, "/", "format", "jettison-drop");
    st = st == JT_OK ? jt_h5_put_attr_int(f, "/", "format_version", 3) : st;
    st = st == JT_OK ? jt_h5_put_attr_str(f, "/", "units", "SI: m, s, rad; NED ground frame, "
                                          "origin the helicopter's c.g. at t = 0 "
                                          "(docs/flight-mechanics.md)")
                     : st;
    st = st == JT_OK ? jt_h5_put_group(f, "/store") : st;
    for (int i = 0; st == JT_OK && i < JT_TRAJ_STORE_COLUMNS; i++) {
        st = put_column(f, "/store", &jt_traj_store_columns[i], tr->samples, sizeof *tr->samples,
                        tr->n);
    }
    st = st == JT_OK ? jt_h5_put_group(f, "/helicopter") : st;
    st = st == JT_OK ? put_vec(f, "/helicopter/trim_vel_ned", x->r->heli_vel_ned) : st;
    hsize_t four[1] = {4};
    st = st == JT_OK ? jt_h5_put_doubles(f, "/helicopter/trim_q_ned_from_heli", 1, four,
                                         (const double[]){q.w, q.x, q.y, q.z})
                     : st;
    st = st == JT_OK ? put_heli_poses(f, x->c, x->r) : st;
    st = st == JT_OK ? put_vec(f, "/store/mount_heli", x->c->mount_heli) : st;
    st = st == JT_OK ? put_relative(f, x->c, x->r) : st;
    st = st == JT_OK ? put_inflow(f, x->c, x->r) : st;
    st = st == JT_OK ? put_release(f, x->r) : st;
    return st == JT_OK ? put_state(f, x->r) : st;
}

jt_status jt_drop_write_h5(const jt_drop_case *c, const jt_drop_result *r, const char *path,
                           jt_error *err)
{
    h5_ctx x = {c, r};
    return jt_h5_save(path, write_traj_h5, &x, err);
}
