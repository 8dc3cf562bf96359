/* jt_run_export: the stored trajectories of a run folder as one CSV or one HDF5 file.
 *
 * The database is opened read-only and read inside one transaction: a run may still be writing
 * (WAL mode lets a reader and the writer work at once), and the transaction makes the export one
 * consistent snapshot - no state half in, no series counted before a batch and listed after it.
 * Read-only also means an export can never damage a run, whatever happens to it.
 *
 * One table (column_groups) names every group of columns of the stored layout (env_impl.h) for
 * both formats, so the CSV header, the HDF5 datasets and the layout cannot drift apart: adding
 * a column to the layout without a name here fails the _Static_assert below. The HDF5 names
 * and widths are the drop file's (trajectory/traj_columns.h), so the two files cannot drift
 * apart either.
 *
 * States are visited in the summary's order (series id, then state index), each unpacked and
 * handed to the format's writer, so memory holds one trajectory at a time, not the run. The
 * HDF5 writer runs under jt_h5_save's lock for the whole export (SQLite reads included):
 * simpler than staging every trajectory in memory first, and HDF5 is serial here anyway.
 *
 * A state is exported when its trajectory row exists with status 0; states not simulated yet,
 * or whose simulation failed, are skipped (a partial run exports what it has). An export with
 * nothing in it is an error, not an empty file. */
#define _POSIX_C_SOURCE 200809L
#include "envelope/env_db.h"

#include "core/h5_util.h"
#include "core/util.h"
#include "trajectory/traj_columns.h"

#include <sqlite3.h>

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* ---- the stored columns, named ------------------------------------------------------------ */

typedef struct column_group {
    int first;                 /* first column of the layout */
    const char *group;         /* the dataset's subgroup of the state's group (NULL: none) */
    const jt_traj_column *col; /* its name and width (how many columns) */
    const char *csv[4];        /* CSV header names: body, quantity, axes, SI unit */
} column_group;

/* NED: ground axes; heli: helicopter axes; rates p, q, r in the rotating body's own axes.
 * Quaternions are scalar first: store_q_* = q_ned_from_store, heli_q_* = q_ned_from_heli,
 * rel_q_* = q_heli_from_store. */
static const column_group column_groups[] = {
    {ENV_TIME, NULL, &jt_traj_store_columns[0], {"t_s"}},
    {ENV_STORE_POS,
     "store",
     &jt_traj_store_columns[1],
     {"store_x_ned_m", "store_y_ned_m", "store_z_ned_m"}},
    {ENV_STORE_VEL,
     "store",
     &jt_traj_store_columns[2],
     {"store_vn_m_s", "store_ve_m_s", "store_vd_m_s"}},
    {ENV_STORE_ACC,
     "store",
     &jt_traj_store_columns[3],
     {"store_an_m_s2", "store_ae_m_s2", "store_ad_m_s2"}},
    {ENV_STORE_Q,
     "store",
     &jt_traj_store_columns[4],
     {"store_q_w", "store_q_x", "store_q_y", "store_q_z"}},
    {ENV_STORE_OMEGA,
     "store",
     &jt_traj_store_columns[5],
     {"store_p_rad_s", "store_q_rad_s", "store_r_rad_s"}},
    {ENV_STORE_OMEGA_DOT,
     "store",
     &jt_traj_store_columns[6],
     {"store_p_dot_rad_s2", "store_q_dot_rad_s2", "store_r_dot_rad_s2"}},
    {ENV_HELI_POS,
     "helicopter",
     &jt_traj_heli_columns[0],
     {"heli_x_ned_m", "heli_y_ned_m", "heli_z_ned_m"}},
    {ENV_HELI_Q,
     "helicopter",
     &jt_traj_heli_columns[1],
     {"heli_q_w", "heli_q_x", "heli_q_y", "heli_q_z"}},
    {ENV_REL_POS,
     "relative",
     &jt_traj_rel_columns[1],
     {"rel_x_heli_m", "rel_y_heli_m", "rel_z_heli_m"}},
    {ENV_REL_VEL,
     "relative",
     &jt_traj_rel_columns[2],
     {"rel_vx_heli_m_s", "rel_vy_heli_m_s", "rel_vz_heli_m_s"}},
    {ENV_REL_ACC,
     "relative",
     &jt_traj_rel_columns[3],
     {"rel_ax_heli_m_s2", "rel_ay_heli_m_s2", "rel_az_heli_m_s2"}},
    {ENV_REL_Q,
     "relative",
     &jt_traj_rel_columns[4],
     {"rel_q_w", "rel_q_x", "rel_q_y", "rel_q_z"}},
    {ENV_REL_OMEGA,
     "relative",
     &jt_traj_rel_columns[5],
     {"rel_p_rad_s", "rel_q_rad_s", "rel_r_rad_s"}},
    {ENV_REL_OMEGA_DOT,
     "relative",
     &jt_traj_rel_columns[6],
     {"rel_p_dot_rad_s2", "rel_q_dot_rad_s2", "rel_r_dot_rad_s2"}},
    {ENV_HELI_FLAP,
     "helicopter",
     &jt_traj_heli_columns[2],
     {"heli_beta0_rad", "heli_beta1c_rad", "heli_beta1s_rad"}},
};
enum { N_GROUPS = sizeof column_groups / sizeof column_groups[0] };
/* the table walks the layout in order; its last group must end where the layout does */
_Static_assert(ENV_HELI_FLAP + 3 == ENV_COLUMNS, "every stored column has a name");
_Static_assert(N_GROUPS == 16, "one group per block of env_impl.h's layout");

static const char *const TRIM_NAMES[] = {"theta",   "phi",     "theta0", "theta1s",
                                         "theta1c", "theta0t", "psi"};
enum { N_TRIM = sizeof TRIM_NAMES / sizeof TRIM_NAMES[0] };

/* ---- the database ------------------------------------------------------------------------- */

typedef struct exporter {
    sqlite3 *db;
    char path[4096];    /* <dir>/jettison.db */
    const char *series; /* NULL: all */
    int state;          /* < 0: all */
    long exported, skipped;
} exporter;

/* One state to write: its flight state, trim and columns. */
typedef struct export_state {
    const char *series;
    int index;
    double flight[5];    /* V (m/s), R (m/s, + down), S (rad), dT (K from ISA), A (m) */
    double turn_rate, n_load; /* rad/s, the load factor */
    bool ground, landed;      /* a height above ground H (m); where the store landed */
    double height, t_ground, ground_xy[2]; /* m; s; m, ground frame (docs/frames.md) */
    double trim[N_TRIM]; /* rad */
    bool has_trim[N_TRIM];
    int n;             /* samples */
    const double *col; /* ENV_COLUMNS x n, column-major */
} export_state;

typedef jt_status (*state_visitor)(void *ctx, const export_state *s, jt_error *err);

static jt_status db_fail(const exporter *ex, jt_error *err, const char *what)
{
    return env_db_fail(ex->db, ex->path, err, what);
}

/* Read-only, inside one transaction: one consistent snapshot however long the export takes. */
static jt_status open_database(exporter *ex, const char *dir, jt_error *err)
{
    env_db d;
    jt_status st = env_db_open_readonly(&d, dir, err);
    if (st != JT_OK) {
        return st;
    }
    ex->db = d.db;
    memcpy(ex->path, d.path, sizeof ex->path);
    if (sqlite3_exec(ex->db, "BEGIN", NULL, NULL, NULL) != SQLITE_OK) {
        return db_fail(ex, err, "cannot read the run database");
    }
    return JT_OK;
}

static void close_database(exporter *ex)
{
    if (ex->db != NULL) {
        (void)sqlite3_exec(ex->db, "COMMIT", NULL, NULL, NULL); /* read-only: nothing to keep */
        sqlite3_close(ex->db);
        ex->db = NULL;
    }
}

/* What HDF5 group names and CSV fields can hold as they are (the case loader allows less). */
static bool plain_name(const char *s)
{
    if (s == NULL || s[0] == '\0' || s[0] == '.' || strlen(s) > 200) {
        return false;
    }
    for (const unsigned char *p = (const unsigned char *)s; *p != '\0'; p++) {
        if (*p < 0x20 || *p == 0x7f || *p == '/' || *p == ',' || *p == '"') {
            return false;
        }
    }
    return true;
}

/* The series' names and state counts as one text for messages: "a (5 states), b (3 states)". */
typedef struct series_list {
    char text[1024];
    bool found;     /* the series asked for exists (or none was asked for) */
    int max_states; /* over the series selected */
} series_list;

static void list_add(series_list *l, const char *name, int n_states)
{
    size_t used = strlen(l->text);
    if (used + 1 < sizeof l->text) {
        snprintf(l->text + used, sizeof l->text - used, "%s%s (%d state%s)", used > 0 ? ", " : "",
                 name, n_states, n_states == 1 ? "" : "s");
    }
}

static jt_status read_series(const exporter *ex, series_list *l, jt_error *err)
{
    sqlite3_stmt *q = NULL;
    memset(l, 0, sizeof *l);
    l->found = ex->series == NULL;
    if (sqlite3_prepare_v2(ex->db, "SELECT name, n_states FROM series ORDER BY id", -1, &q, NULL) !=
        SQLITE_OK) {
        return db_fail(ex, err, "reading the series");
    }
    int rc = SQLITE_DONE;
    jt_status st = JT_OK;
    while (st == JT_OK && (rc = sqlite3_step(q)) == SQLITE_ROW) {
        const char *name = (const char *)sqlite3_column_text(q, 0);
        int n_states = sqlite3_column_int(q, 1);
        if (!plain_name(name) || n_states < 0) {
            st = jt_fail(err, JT_ERR_FORMAT, ex->path, 0, "series",
                         "series '%s' with %d states: a damaged run database",
                         name != NULL ? name : "", n_states);
            break;
        }
        list_add(l, name, n_states);
        bool selected = ex->series == NULL || strcmp(ex->series, name) == 0;
        l->found = l->found || selected;
        if (selected && n_states > l->max_states) {
            l->max_states = n_states;
        }
    }
    sqlite3_finalize(q);
    if (st == JT_OK && rc != SQLITE_DONE) {
        st = db_fail(ex, err, "reading the series");
    }
    return st;
}

/* The series and state asked for exist. */
static jt_status check_selection(const exporter *ex, jt_error *err)
{
    series_list l;
    jt_status st = read_series(ex, &l, err);
    if (st != JT_OK) {
        return st;
    }
    if (!l.found) {
        return jt_fail(err, JT_ERR_USAGE, ex->path, 0, "series",
                       "no series '%s' in this run; "
                       "it has: %s",
                       ex->series, l.text[0] != '\0' ? l.text : "no series");
    }
    if (ex->state >= l.max_states && l.max_states > 0 && ex->series != NULL) {
        return jt_fail(err, JT_ERR_USAGE, ex->path, 0, "state",
                       "state %d is out of range: series '%s' has states 0 to %d", ex->state,
                       ex->series, l.max_states - 1);
    }
    if (ex->state >= l.max_states && l.max_states > 0) {
        return jt_fail(err, JT_ERR_USAGE, ex->path, 0, "state",
                       "state %d is out of range: no series has it; states are numbered from 0 "
                       "in each series (%s)",
                       ex->state, l.text);
    }
    return JT_OK;
}

/* ---- visiting the stored trajectories ----------------------------------------------------- */

static const char STATES_SQL[] =
    "SELECT se.name, st.idx, st.V, st.R, st.S, st.dT, st.A, t.status, t.n, t.data, st.traj,"
    " t.theta, t.phi, t.theta0, t.theta1s, t.theta1c, t.theta0t, t.psi,"
    " st.turn_rate, st.n, st.H, t.t_ground, t.ground_x, t.ground_y"
    " FROM states st JOIN series se ON se.id = st.series"
    " LEFT JOIN trajectories t ON t.hash = st.traj"
    " WHERE (?1 IS NULL OR se.name = ?1) AND (?2 < 0 OR st.idx = ?2)"
    " ORDER BY se.id, st.idx";
enum { COL_NAME, COL_IDX, COL_V, COL_STATUS = 7, COL_N, COL_DATA, COL_HASH, COL_TRIM };
enum { COL_TURN_RATE = COL_TRIM + 7, COL_LOAD, COL_H, COL_T_GROUND, COL_GROUND_X, COL_GROUND_Y };

/* Unpacks the current row's columns into s (s->col malloc'ed). */
static jt_status unpack_row(const exporter *ex, sqlite3_stmt *q, export_state *s, jt_error *err)
{
    const char *hash = (const char *)sqlite3_column_text(q, COL_HASH);
    sqlite3_int64 n = sqlite3_column_int64(q, COL_N);
    const void *blob = sqlite3_column_blob(q, COL_DATA);
    int size = sqlite3_column_bytes(q, COL_DATA);
    if (n < 0 || n > INT32_MAX / ENV_COLUMNS || blob == NULL) {
        return jt_fail(err, JT_ERR_FORMAT, ex->path, 0, "trajectories",
                       "series '%s' state %d (trajectory %.16s): %lld samples and %d bytes of "
                       "data: a damaged run database",
                       s->series, s->index, hash != NULL ? hash : "?", (long long)n, size);
    }
    double *col = NULL;
    size_t count = 0;
    jt_error e = {0};
    if (jt_env_unpack(blob, (size_t)size, (size_t)n * ENV_COLUMNS, &col, &count, &e) != JT_OK) {
        return jt_fail(err, e.status, ex->path, 0, "trajectories.data",
                       "series '%s' state %d (trajectory %.16s): %s", s->series, s->index,
                       hash != NULL ? hash : "?", e.message);
    }
    s->n = (int)n;
    s->col = col;
    return JT_OK;
}

/* The current row as a state, when its trajectory is stored and good; *ok false to skip it. */
static jt_status read_row(const exporter *ex, sqlite3_stmt *q, export_state *s, bool *ok,
                          jt_error *err)
{
    memset(s, 0, sizeof *s);
    s->series = (const char *)sqlite3_column_text(q, COL_NAME);
    s->index = sqlite3_column_int(q, COL_IDX);
    *ok =
        sqlite3_column_type(q, COL_STATUS) != SQLITE_NULL && sqlite3_column_int(q, COL_STATUS) == 0;
    if (!*ok) {
        return JT_OK;
    }
    for (int i = 0; i < 5; i++) {
        s->flight[i] = sqlite3_column_double(q, COL_V + i);
    }
    for (int i = 0; i < N_TRIM; i++) {
        s->has_trim[i] = sqlite3_column_type(q, COL_TRIM + i) != SQLITE_NULL;
        s->trim[i] = sqlite3_column_double(q, COL_TRIM + i);
    }
    s->turn_rate = sqlite3_column_double(q, COL_TURN_RATE);
    s->n_load = sqlite3_column_double(q, COL_LOAD);
    s->ground = sqlite3_column_type(q, COL_H) != SQLITE_NULL;
    s->height = sqlite3_column_double(q, COL_H);
    s->landed = sqlite3_column_type(q, COL_T_GROUND) != SQLITE_NULL;
    s->t_ground = sqlite3_column_double(q, COL_T_GROUND);
    s->ground_xy[0] = sqlite3_column_double(q, COL_GROUND_X);
    s->ground_xy[1] = sqlite3_column_double(q, COL_GROUND_Y);
    return unpack_row(ex, q, s, err);
}

static jt_status visit_states(exporter *ex, state_visitor visit, void *ctx, jt_error *err)
{
    sqlite3_stmt *q = NULL;
    if (sqlite3_prepare_v2(ex->db, STATES_SQL, -1, &q, NULL) != SQLITE_OK) {
        return db_fail(ex, err, "reading the states");
    }
    if (ex->series != NULL) {
        sqlite3_bind_text(q, 1, ex->series, -1, SQLITE_STATIC);
    }
    sqlite3_bind_int(q, 2, ex->state);
    int rc = SQLITE_DONE;
    jt_status st = JT_OK;
    while (st == JT_OK && (rc = sqlite3_step(q)) == SQLITE_ROW) {
        export_state s;
        bool ok = false;
        st = read_row(ex, q, &s, &ok, err);
        if (st == JT_OK && ok) {
            st = visit(ctx, &s, err);
            ex->exported += st == JT_OK;
        } else {
            ex->skipped += st == JT_OK;
        }
        free((void *)s.col);
    }
    sqlite3_finalize(q);
    if (st == JT_OK && rc != SQLITE_DONE) {
        st = db_fail(ex, err, "reading the states");
    }
    return st;
}

static jt_status nothing_exported(const exporter *ex, jt_error *err)
{
    char what[300] = "";
    if (ex->series != NULL || ex->state >= 0) {
        char state[32] = "";
        snprintf(state, sizeof state, "state %d", ex->state);
        snprintf(what, sizeof what, " for %s%s%s%s", ex->series != NULL ? "series " : "",
                 ex->series != NULL ? ex->series : "",
                 ex->series != NULL && ex->state >= 0 ? ", " : "", ex->state >= 0 ? state : "");
    }
    return jt_fail(err, JT_ERR_INPUT, ex->path, 0, "",
                   "no stored trajectories in the run database%s: %ld matching state%s, none "
                   "simulated successfully (not yet run, or failed: see the summary)",
                   what, ex->skipped, ex->skipped == 1 ? "" : "s");
}

/* ---- CSV ---------------------------------------------------------------------------------- */

static void csv_header(FILE *fp)
{
    fputs("series,state", fp);
    for (int g = 0; g < N_GROUPS; g++) {
        for (int j = 0; j < column_groups[g].col->k; j++) {
            fprintf(fp, ",%s", column_groups[g].csv[j]);
        }
    }
    fputc('\n', fp);
}

static jt_status csv_state(void *ctx, const export_state *s, jt_error *err)
{
    (void)err;
    FILE *fp = ctx;
    for (int i = 0; i < s->n; i++) {
        fprintf(fp, "%s,%d", s->series, s->index);
        for (int c = 0; c < ENV_COLUMNS; c++) {
            fprintf(fp, ",%.17g", s->col[(size_t)c * (size_t)s->n + (size_t)i]);
        }
        fputc('\n', fp);
    }
    return JT_OK; /* write errors surface at jt_atomic_commit (ferror) */
}

static jt_status export_csv(exporter *ex, const char *out, jt_error *err)
{
    jt_atomic_file f;
    jt_status st = jt_atomic_open(&f, out, err);
    if (st != JT_OK) {
        return st;
    }
    csv_header(f.fp);
    st = visit_states(ex, csv_state, f.fp, err);
    st = st == JT_OK && ex->exported == 0 ? nothing_exported(ex, err) : st;
    if (st != JT_OK) {
        jt_atomic_abort(&f);
        return st;
    }
    return jt_atomic_commit(&f, err);
}

/* ---- HDF5 --------------------------------------------------------------------------------- */

typedef struct h5_visit {
    const jt_h5f *f;
    char series[256]; /* the series whose group exists */
    double *rows;     /* scratch, [n][4] */
    size_t cap;
} h5_visit;

static jt_status h5_groups(h5_visit *v, const export_state *s, const char *base)
{
    static const char *const subgroups[] = {"store", "helicopter", "relative"};
    jt_status st = JT_OK;
    if (strcmp(v->series, s->series) != 0) {
        char series_group[260];
        snprintf(series_group, sizeof series_group, "/%s", s->series);
        st = jt_h5_put_group(v->f, series_group);
        snprintf(v->series, sizeof v->series, "%s", s->series);
    }
    st = st == JT_OK ? jt_h5_put_group(v->f, base) : st;
    for (int i = 0; st == JT_OK && i < 3; i++) {
        char name[320]; /* base (< 300) + "/" + the subgroup */
        snprintf(name, sizeof name, "%s/%s", base, subgroups[i]);
        st = jt_h5_put_group(v->f, name);
    }
    return st;
}

static jt_status h5_attributes(const h5_visit *v, const export_state *s, const char *base)
{
    static const char *const flight[] = {"V", "R", "S", "dT", "A"};
    jt_status st = jt_h5_put_attr_int(v->f, base, "state", s->index);
    for (int i = 0; st == JT_OK && i < 5; i++) {
        st = jt_h5_put_attr_double(v->f, base, flight[i], s->flight[i]);
    }
    for (int i = 0; st == JT_OK && i < N_TRIM; i++) {
        char name[32];
        snprintf(name, sizeof name, "trim_%s", TRIM_NAMES[i]);
        st = s->has_trim[i] ? jt_h5_put_attr_double(v->f, base, name, s->trim[i]) : JT_OK;
    }
    /* the manoeuvre always (0 and 1 in straight 1 g flight); the ground and the landing only
       where there are (an absent attribute, not a NaN, says none) */
    st = st == JT_OK ? jt_h5_put_attr_double(v->f, base, "turn_rate", s->turn_rate) : st;
    st = st == JT_OK ? jt_h5_put_attr_double(v->f, base, "n", s->n_load) : st;
    st = st == JT_OK && s->ground ? jt_h5_put_attr_double(v->f, base, "H", s->height) : st;
    st = st == JT_OK && s->landed ? jt_h5_put_attr_double(v->f, base, "t_ground", s->t_ground) : st;
    st = st == JT_OK && s->landed ? jt_h5_put_attr_double(v->f, base, "ground_x", s->ground_xy[0])
                                  : st;
    st = st == JT_OK && s->landed ? jt_h5_put_attr_double(v->f, base, "ground_y", s->ground_xy[1])
                                  : st;
    return st;
}

/* One group of columns as an [n][k] dataset (row-major: h5py and MATLAB see n x k). */
static jt_status h5_dataset(h5_visit *v, const export_state *s, const char *base,
                            const column_group *g)
{
    size_t n = (size_t)s->n;
    int k = g->col->k;
    char name[360]; /* base (< 300) + "/" + the subgroup + "/" + the dataset's name */
    if (g->group != NULL) {
        snprintf(name, sizeof name, "%s/%s/%s", base, g->group, g->col->name);
    } else {
        snprintf(name, sizeof name, "%s/%s", base, g->col->name);
    }
    for (size_t i = 0; i < n; i++) {
        for (int j = 0; j < k; j++) {
            v->rows[i * (size_t)k + (size_t)j] = s->col[(size_t)(g->first + j) * n + i];
        }
    }
    hsize_t dims[2] = {(hsize_t)n, (hsize_t)k};
    return jt_h5_put_doubles(v->f, name, k == 1 ? 1 : 2, dims, v->rows);
}

static jt_status h5_state(void *ctx, const export_state *s, jt_error *err)
{
    h5_visit *v = ctx;
    size_t need = 4 * (size_t)(s->n > 0 ? s->n : 1);
    if (need > v->cap) {
        double *rows = realloc(v->rows, sizeof *rows * need);
        if (rows == NULL) {
            return jt_fail(err, JT_ERR_NOMEM, v->f->path, 0, "", "no memory for %d samples", s->n);
        }
        v->rows = rows;
        v->cap = need;
    }
    char base[300];
    snprintf(base, sizeof base, "/%s/state_%d", s->series, s->index);
    jt_status st = h5_groups(v, s, base);
    st = st == JT_OK ? h5_attributes(v, s, base) : st;
    for (int g = 0; st == JT_OK && g < N_GROUPS; g++) {
        st = h5_dataset(v, s, base, &column_groups[g]);
    }
    return st;
}

static jt_status write_h5(const jt_h5f *f, const void *ctx)
{
    exporter *ex = (exporter *)ctx; /* jt_h5_save passes its context const; ours counts */
    jt_status st = jt_h5_put_attr_str(f, "/", "format", "jettison-export");
    st = st == JT_OK ? jt_h5_put_attr_int(f, "/", "format_version", 1) : st;
    st = st == JT_OK ? jt_h5_put_attr_str(f, "/", "units",
                                          "SI: m, s, rad; V, R (+ down) m/s, S rad, dT K from "
                                          "ISA, A m; NED ground frame (docs/frames.md)")
                     : st;
    h5_visit v = {.f = f};
    st = st == JT_OK ? visit_states(ex, h5_state, &v, f->err) : st;
    free(v.rows);
    return st == JT_OK && ex->exported == 0 ? nothing_exported(ex, f->err) : st;
}

/* ---- the export --------------------------------------------------------------------------- */

jt_status jt_run_export(const char *dir, jt_export_format format, const char *series, int state,
                        const char *out, jt_error *err)
{
    if (dir == NULL || out == NULL || (format != JT_EXPORT_CSV && format != JT_EXPORT_HDF5)) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "",
                       "jt_run_export needs a run folder, an output path and a format");
    }
    exporter ex = {.series = series, .state = state < 0 ? -1 : state};
    jt_status st = open_database(&ex, dir, err);
    st = st == JT_OK ? check_selection(&ex, err) : st;
    if (st == JT_OK) {
        st = format == JT_EXPORT_CSV ? export_csv(&ex, out, err)
                                     : jt_h5_save(out, write_h5, &ex, err);
    }
    close_database(&ex);
    return st;
}
