/* The run's outputs, written from the database alone (so a resumed run writes exactly what an
 * uninterrupted one does): summary-<series>.csv per series and run.json. */
#define _POSIX_C_SOURCE 200809L
#include "envelope/env_run.h"
#include "envelope/env_uq_out.h"

#include "jettison/atmosphere.h"

#include "core/util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

enum { RAD_COLS = 6 };

static const char SQL_SUMMARY[] =
    "SELECT s.idx, s.V, s.R, s.S, s.dT, s.A,"                                         /* 0-5 */
    " t.status, t.reason, t.theta, t.phi, t.theta0, t.theta1s, t.theta1c, t.theta0t," /* 6-13 */
    " c.status, c.reason, c.result,"                                                  /* 14-16 */
    " t.t_sep, t.sep_u, t.sep_v, t.sep_w, t.sep_p, t.sep_q, t.sep_r,"                 /* 17-23 */
    " c.d_pass, c.t_pass, c.pass_part_heli,"                                          /* 24-26 */
    " c.min_distance, c.t_min, c.min_part_heli, c.min_part_store,"                    /* 27-30 */
    " c.carriage_distance, c.carriage_part, c.t_clear, c.t_margin, c.margin_part,"    /* 31-35 */
    " c.t_contact, c.contact_part_heli, c.contact_part_store, c.recontact,"           /* 36-39 */
    " c.energy_seed, c.energy_normal, c.normal_speed,"                                /* 40-42 */
    " c.contact_x, c.contact_y, c.contact_z, c.contact_u, c.contact_v, c.contact_w,"  /* 43-48 */
    " c.contact_p, c.contact_q, c.contact_r,"                                         /* 49-51 */
    " t.inflow_gap, t.inflow_alpha, t.inflow_beta, t.inflow_t, t.mount_gap,"          /* 52-56 */
    " t.validity, s.turn_rate, s.n,"                                                  /* 57-59 */
    " s.H, t.t_ground, t.ground_x, t.ground_y"                                        /* 60-63 */
    " FROM states s LEFT JOIN trajectories t ON t.hash = s.traj"
    " LEFT JOIN clearance c ON c.traj = s.traj AND c.setup = ?"
    " WHERE s.series = ? ORDER BY s.idx";

enum {
    COL_SEP = 17,
    COL_SEP_END = 23,
    COL_CHECK = 24,
    COL_RECONTACT = 39,
    COL_CHECK_END = 51,
    COL_COVER = 52,
    COL_VALIDITY = 57,
    COL_TURN_RATE = 58,
    COL_N = 59,
    COL_H = 60,
    COL_GROUND = 61 /* t_ground, ground_x, ground_y */
};

static const char *const TAIL_HEADER =
    "pitch_deg,roll_deg,collective_deg,long_cyclic_deg,lat_cyclic_deg,pedal_deg,"
    "result,t_separation_s,sep_u_mps,sep_v_mps,sep_w_mps,sep_p_degps,sep_q_degps,sep_r_degps,"
    "d_pass_m,t_pass_s,pass_part,min_distance_m,t_min_distance_s,min_part_helicopter,"
    "min_part_store,carriage_distance_m,carriage_part,t_clear_s,t_margin_s,margin_part,"
    "t_first_contact_s,contact_part_helicopter,contact_part_store,recontact,energy_seed_J,"
    "energy_normal_J,normal_speed_mps,contact_x_m,contact_y_m,contact_z_m,contact_u_mps,"
    "contact_v_mps,contact_w_mps,contact_p_radps,contact_q_radps,contact_r_radps,"
    "inflow_gap_deg,inflow_alpha_deg,inflow_beta_deg,t_inflow_gap_s,mount_inflow_gap_deg,"
    "polar_coverage,t_ground_s,ground_x_m,ground_y_m,validity,reason";

/* "ft/min" -> "ft_per_min": a column name scripts can use as an identifier. */
static void column_unit(const char *unit, char *out, size_t size)
{
    size_t k = 0;
    for (const char *p = unit; *p != '\0' && k + 6 < size; p++) {
        if (*p == '/') {
            k += (size_t)snprintf(out + k, size - k, "_per_");
        } else if (*p != ' ') {
            out[k++] = *p == '.' ? '_' : *p;
        }
    }
    out[k] = '\0';
}

static void write_header(FILE *fp, const env_units *u, bool samples)
{
    static const char *const axis[ENV_AXES] = {"V", "R", "S", "T", "A"};
    fprintf(fp, "state");
    for (int a = 0; a < ENV_AXES; a++) {
        char cu[48];
        column_unit(u->name[a], cu, sizeof cu);
        if (a == ENV_T && strcmp(u->name[a], "ISA") == 0) {
            fprintf(fp, ",T_ISA_offset_K");
        } else {
            fprintf(fp, ",%s_%s", axis[a], cu);
        }
    }
    char cu[48];
    column_unit(u->turn_rate, cu, sizeof cu);
    fprintf(fp, ",turn_rate_%s,n", cu);
    column_unit(u->H, cu, sizeof cu);
    fprintf(fp, ",H_%s", cu);
    fprintf(fp, ",%s%s%s\n", TAIL_HEADER, samples ? "," : "", samples ? ENV_UQ_HEADER : "");
}

static void put_real(FILE *fp, sqlite3_stmt *q, int col, double scale)
{
    if (sqlite3_column_type(q, col) == SQLITE_NULL) {
        fputc(',', fp);
    } else {
        fprintf(fp, ",%.9g", sqlite3_column_double(q, col) * scale);
    }
}

/* A CSV text field: quoted when it holds a comma, quote or line break. */
static void put_text(FILE *fp, const char *s)
{
    fputc(',', fp);
    if (s == NULL) {
        return;
    }
    if (strpbrk(s, ",\"\n\r") == NULL) {
        fputs(s, fp);
        return;
    }
    fputc('"', fp);
    for (const char *p = s; *p != '\0'; p++) {
        if (*p == '"') {
            fputc('"', fp);
        }
        fputc(*p == '\n' || *p == '\r' ? ' ' : *p, fp);
    }
    fputc('"', fp);
}

static const char *col_text(sqlite3_stmt *q, int col)
{
    return (const char *)sqlite3_column_text(q, col);
}

static void put_state(FILE *fp, sqlite3_stmt *q, const env_units *u)
{
    fprintf(fp, "%d", sqlite3_column_int(q, 0));
    const double V = sqlite3_column_double(q, 1), dT = sqlite3_column_double(q, 4),
                 A = sqlite3_column_double(q, 5);
    fprintf(fp, ",%.9g", V / u->si_per_unit[ENV_V]);
    fprintf(fp, ",%.9g", sqlite3_column_double(q, 2) / u->si_per_unit[ENV_R]);
    fprintf(fp, ",%.9g", sqlite3_column_double(q, 3) / u->si_per_unit[ENV_S]);
    double T = strcmp(u->name[ENV_T], "ISA") == 0 ? dT : dT + jt_atmosphere_std_temperature(A);
    fprintf(fp, ",%.9g", strcmp(u->name[ENV_T], "degC") == 0 ? T - 273.15 : T);
    fprintf(fp, ",%.9g", A / u->si_per_unit[ENV_A]);
    fprintf(fp, ",%.9g", sqlite3_column_double(q, COL_TURN_RATE) / u->turn_rate_si_per_unit);
    fprintf(fp, ",%.9g", sqlite3_column_double(q, COL_N));
    put_real(fp, q, COL_H, 1.0 / u->H_si_per_unit); /* empty without ground */
}

/* The verdict and reason of one row: a failed or missing trajectory first, then the check. */
static void verdict(sqlite3_stmt *q, const char **result, const char **reason)
{
    bool flown = sqlite3_column_type(q, 6) != SQLITE_NULL;
    bool checked = sqlite3_column_type(q, 14) != SQLITE_NULL;
    *reason = NULL;
    if (!flown) {
        *result = "pending";
    } else if (sqlite3_column_int(q, 6) != 0) {
        *result = "failed";
        *reason = col_text(q, 7);
    } else if (!checked) {
        *result = "unchecked";
    } else {
        *result = col_text(q, 16);
        *reason = sqlite3_column_int(q, 14) != 0 ? col_text(q, 15) : NULL;
    }
}

static bool beyond(sqlite3_stmt *q, int gap, double limit)
{
    return sqlite3_column_type(q, gap) != SQLITE_NULL && sqlite3_column_double(q, gap) > limit;
}

/* The state's reasons to doubt a model, "; "-separated: the trim's (negative-power, vortex-ring,
 * fuselage-fit-clamped:alpha, ...; docs/helicopter.md, "Validity") and polar-extrapolated when
 * the inflow met lay beyond a polar's coverage warning. Empty when within every model, or for a
 * state that did not fly. */
static void put_validity(FILE *fp, sqlite3_stmt *q, bool flown, bool extrapolated)
{
    char list[2 * ENV_VALIDITY_MAX] = "";
    size_t k = 0;
    const char *trim = flown ? col_text(q, COL_VALIDITY) : NULL;
    for (const char *p = trim; p != NULL && *p != '\0' && k + 2 < sizeof list; p++) {
        bool sep = p[0] == ',' && p[1] == ' ';
        list[k++] = sep ? ';' : *p; /* ", " -> "; ": the column is itself CSV */
    }
    list[k] = '\0';
    if (extrapolated) {
        snprintf(list + k, sizeof list - k, "%spolar-extrapolated", k > 0 ? "; " : "");
    }
    put_text(fp, list);
}

/* How far the flight's inflow lay from the polars' CFD samples: "extrapolated" beyond a
 * polar's coverage warning, the case's as it is now (limit: the store polar's, the difference
 * vector's). */
static void put_coverage(FILE *fp, sqlite3_stmt *q, bool flown, const double limit[2],
                         env_counts *n)
{
    for (int k = COL_COVER; k <= COL_COVER + 4; k++) {
        if (flown) {
            put_real(fp, q, k, 1.0);
        } else {
            fputc(',', fp);
        }
    }
    bool out = flown && (beyond(q, COL_COVER, limit[0]) || beyond(q, COL_COVER + 4, limit[1]));
    put_text(fp, !flown ? "" : out ? "extrapolated" : "covered");
    n->extrapolated += out;
    for (int k = COL_GROUND; k < COL_GROUND + 3; k++) { /* the landing: empty when none */
        if (flown) {
            put_real(fp, q, k, 1.0);
        } else {
            fputc(',', fp);
        }
    }
    put_validity(fp, q, flown, out);
}

static bool is_text_column(int k)
{
    return k == 26 || k == 29 || k == 30 || k == 32 || k == 35 || k == 37 || k == 38;
}

static void count(env_counts *n, const char *result)
{
    n->failed += strcmp(result, "failed") == 0;
    n->collisions += strcmp(result, "collision") == 0;
    n->margin += strcmp(result, "margin") == 0;
    n->clear += strcmp(result, "clear") == 0;
    n->hang_ups += strcmp(result, "hang-up") == 0;
    n->undetermined += strcmp(result, "undetermined") == 0;
    n->pending += strcmp(result, "pending") == 0 || strcmp(result, "unchecked") == 0;
}

/* The check's columns: empty unless checked; recontact only with a contact. */
static void put_check(FILE *fp, sqlite3_stmt *q, bool checked)
{
    for (int k = COL_CHECK; k <= COL_CHECK_END; k++) {
        bool none = !checked || (k == COL_RECONTACT && sqlite3_column_type(q, 36) == SQLITE_NULL);
        if (none) {
            fputc(',', fp);
        } else if (k == COL_RECONTACT) {
            fprintf(fp, ",%d", sqlite3_column_int(q, k));
        } else if (is_text_column(k)) {
            put_text(fp, col_text(q, k));
        } else {
            put_real(fp, q, k, 1.0);
        }
    }
}

static void put_row(FILE *fp, sqlite3_stmt *q, const env_units *u, const double limit[2],
                    env_counts *n)
{
    const double deg = 1.0 / JT_DEG;
    put_state(fp, q, u);
    for (int k = 0; k < RAD_COLS; k++) {
        put_real(fp, q, 8 + k, deg);
    }
    const char *result, *reason;
    verdict(q, &result, &reason);
    put_text(fp, result);
    count(n, result);
    /* a trajectory that flew keeps its separation and coverage even if its check failed */
    bool flown = sqlite3_column_type(q, 6) != SQLITE_NULL && sqlite3_column_int(q, 6) == 0;
    bool checked = flown && strcmp(result, "unchecked") != 0 && strcmp(result, "failed") != 0;
    for (int k = COL_SEP; k <= COL_SEP_END; k++) { /* the separation: phase A's */
        if (flown) {
            put_real(fp, q, k, k >= COL_SEP + 4 ? deg : 1.0);
        } else {
            fputc(',', fp);
        }
    }
    put_check(fp, q, checked);
    put_coverage(fp, q, flown, limit, n);
    put_text(fp, reason);
}

static void mkdir_result_set(const char *dir)
{
    mkdir(dir, 0777); /* exists already, or the summary's open names the failure */
}

static jt_status summary_path(const jt_run *r, const char *name, char *out, size_t size,
                              jt_error *err)
{
    bool main_set = strcmp(r->e->result_set, "main") == 0;
    bool ok = main_set ? jt_pathf(out, size, "%s/%s", r->dir, name)
                       : jt_pathf(out, size, "%s/%s/%s", r->dir, r->e->result_set, name);
    if (!ok) {
        return jt_fail(err, JT_ERR_USAGE, r->dir, 0, "", "run folder path too long");
    }
    if (!main_set) {
        char dir[4096];
        jt_path_dirname(out, dir, sizeof dir);
        mkdir_result_set(dir);
    }
    return JT_OK;
}

static jt_status write_series(jt_run *r, int s, sqlite3_stmt *q, env_counts *n, jt_error *err)
{
    char name[128], path[4096];
    snprintf(name, sizeof name, "summary-%s.csv", r->e->series[s].name);
    jt_status st = summary_path(r, name, path, sizeof path, err);
    jt_atomic_file f;
    st = st == JT_OK ? jt_atomic_open(&f, path, err) : st;
    if (st != JT_OK) {
        return st;
    }
    write_header(f.fp, &r->e->units, r->e->series[s].n_samples > 0);
    env_uq_ctx uq;
    st = env_uq_begin(r, s, &uq, err);
    if (st != JT_OK) {
        jt_atomic_abort(&f);
        return st;
    }
    double limit[2];
    jt_drop_coverage_limits(r->e->series[s].drop, &limit[0], &limit[1]);
    sqlite3_bind_text(q, 1, r->e->series[s].clear_hash, 64, SQLITE_STATIC);
    sqlite3_bind_int(q, 2, s + 1);
    int rc;
    while ((rc = sqlite3_step(q)) == SQLITE_ROW && st == JT_OK) {
        put_row(f.fp, q, &r->e->units, limit, n);
        st = env_uq_state(&uq, sqlite3_column_int(q, 0), f.fp, err);
        fputc('\n', f.fp);
    }
    sqlite3_reset(q);
    if (st == JT_OK && rc != SQLITE_DONE) {
        st = env_db_fail(r->db.db, r->db.path, err, "reading the results");
    }
    st = st == JT_OK ? env_uq_finish(&uq, err) : st;
    env_uq_end(&uq);
    if (st != JT_OK) {
        jt_atomic_abort(&f);
        return st;
    }
    return jt_atomic_commit(&f, err);
}

jt_status env_write_summaries(jt_run *r, env_counts *per_series, jt_error *err)
{
    sqlite3_stmt *q = NULL;
    jt_status st = env_db_prepare(&r->db, SQL_SUMMARY, &q, err);
    for (int s = 0; s < r->e->n_series && st == JT_OK; s++) {
        per_series[s] = (env_counts){0};
        st = write_series(r, s, q, &per_series[s], err);
    }
    sqlite3_finalize(q);
    return st;
}
