/* The run database: SQLite in WAL mode, one transaction per batch of states. SQLite was chosen
 * over HDF5 with a journal because its transactions are atomic against a kill at any moment
 * without code of ours, and its rows are keyed, so "is this result finished?" is one indexed
 * lookup (docs/envelope.md, "Database"). */
#define _POSIX_C_SOURCE 200809L
#include "envelope/env_db.h"

#include "core/util.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

jt_status env_db_fail(sqlite3 *db, const char *path, jt_error *err, const char *what)
{
    int code = db != NULL ? sqlite3_errcode(db) : SQLITE_ERROR;
    const char *why = db != NULL ? sqlite3_errmsg(db) : "cannot open";
    if (code == SQLITE_CORRUPT) {
        return jt_fail(err, JT_ERR_FORMAT, path, 0, "",
                       "%s: the run database is damaged (SQLite: %s): move it aside and run "
                       "again to recompute its results, or restore a copy",
                       what, why);
    }
    if (code == SQLITE_NOTADB) {
        return jt_fail(err, JT_ERR_FORMAT, path, 0, "",
                       "%s: not a jettison run database (SQLite: %s; a damaged header looks the "
                       "same)",
                       what, why);
    }
    jt_status st = code == SQLITE_NOMEM ? JT_ERR_NOMEM : JT_ERR_IO;
    if (code == SQLITE_BUSY || code == SQLITE_LOCKED) {
        why = "the database is in use by another jettison run";
    }
    /* "disk I/O error" alone does not say why: add the system's reason (disk full, ...) */
    char sys[256];
    int e = db != NULL ? sqlite3_system_errno(db) : 0;
    if (((code & 0xff) == SQLITE_IOERR || (code & 0xff) == SQLITE_FULL ||
         (code & 0xff) == SQLITE_CANTOPEN) && e != 0) {
        snprintf(sys, sizeof sys, "%s (%s)", why, JT_ERRNO_TEXT(e));
        why = sys;
    } else if ((code & 0xff) == SQLITE_IOERR || (code & 0xff) == SQLITE_FULL) {
        snprintf(sys, sizeof sys, "%s: check that the disk has room and the folder is writable",
                 why);
        why = sys;
    }
    return jt_fail(err, st, path, 0, "", "%s: %s", what, why);
}

jt_status env_db_exec(env_db *d, const char *sql, jt_error *err)
{
    if (sqlite3_exec(d->db, sql, NULL, NULL, NULL) != SQLITE_OK) {
        return env_db_fail(d->db, d->path, err, "database");
    }
    return JT_OK;
}

static jt_status make_dir(const char *dir, jt_error *err)
{
    char path[4096];
    if (jt_str_copy(path, sizeof path, dir, err) != JT_OK) {
        return JT_ERR_USAGE;
    }
    for (char *p = path + 1; ; p++) { /* mkdir -p */
        bool end = *p == '\0';
        if (*p == '/' || end) {
            *p = '\0';
            if (mkdir(path, 0777) != 0 && errno != EEXIST) {
                return jt_fail(err, JT_ERR_IO, path, 0, "", "cannot create the run folder: %s",
                               JT_ERRNO_TEXT(errno));
            }
            if (end) {
                break;
            }
            *p = '/';
        }
    }
    if (!jt_path_is_dir(dir)) {
        return jt_fail(err, JT_ERR_IO, dir, 0, "", "not a folder: the run folder must be one");
    }
    return JT_OK;
}

jt_status env_db_get_meta(env_db *d, const char *key, char *out, size_t size, jt_error *err)
{
    sqlite3_stmt *q = NULL;
    out[0] = '\0';
    if (sqlite3_prepare_v2(d->db, "SELECT value FROM meta WHERE key = ?", -1, &q, NULL) !=
        SQLITE_OK) {
        return env_db_fail(d->db, d->path, err, "reading the run database's meta table");
    }
    sqlite3_bind_text(q, 1, key, -1, SQLITE_STATIC);
    int rc = sqlite3_step(q);
    if (rc == SQLITE_ROW && sqlite3_column_text(q, 0) != NULL) {
        snprintf(out, size, "%s", (const char *)sqlite3_column_text(q, 0));
    }
    sqlite3_finalize(q);
    return rc == SQLITE_ROW || rc == SQLITE_DONE ? JT_OK
                                                 : env_db_fail(d->db, d->path, err, "meta");
}

static jt_status put_meta(env_db *d, const char *key, const char *value, jt_error *err)
{
    sqlite3_stmt *q = NULL;
    int rc = sqlite3_prepare_v2(d->db, "INSERT OR REPLACE INTO meta VALUES(?, ?)", -1, &q, NULL);
    if (rc == SQLITE_OK) {
        sqlite3_bind_text(q, 1, key, -1, SQLITE_STATIC);
        sqlite3_bind_text(q, 2, value, -1, SQLITE_STATIC);
        rc = sqlite3_step(q) == SQLITE_DONE ? SQLITE_OK : SQLITE_ERROR;
    }
    sqlite3_finalize(q);
    return rc == SQLITE_OK ? JT_OK : env_db_fail(d->db, d->path, err, "meta");
}

static jt_status create_schema(env_db *d, const char *case_path, jt_error *err)
{
    char version[16];
    snprintf(version, sizeof version, "%d", JT_ENV_FORMAT_VERSION);
    jt_status st = env_db_exec(d, "BEGIN IMMEDIATE;" JT_ENV_SCHEMA, err);
    st = st == JT_OK ? put_meta(d, "format_version", version, err) : st;
    st = st == JT_OK ? put_meta(d, "case_path", case_path, err) : st;
    st = st == JT_OK ? put_meta(d, "program_version", jt_version(), err) : st;
    return st == JT_OK ? env_db_exec(d, "COMMIT", err) : st;
}

/* A database of ours, for this case file, of this format. */
static jt_status check_identity(env_db *d, const char *case_path, jt_error *err)
{
    char version[32], owner[4096];
    jt_status st = env_db_get_meta(d, "format_version", version, sizeof version, err);
    st = st == JT_OK ? env_db_get_meta(d, "case_path", owner, sizeof owner, err) : st;
    if (st != JT_OK) {
        return st;
    }
    if (atoi(version) != JT_ENV_FORMAT_VERSION) {
        return jt_fail(err, JT_ERR_FORMAT, d->path, 0, "format_version",
                       "database format %s, this program reads format %d: use a new run folder",
                       version, JT_ENV_FORMAT_VERSION);
    }
    if (strcmp(owner, case_path) != 0) {
        return jt_fail(err, JT_ERR_INPUT, d->path, 0, "case_path",
                       "this run database belongs to the case %s, not %s: give that case, or "
                       "another run folder (-o)", owner, case_path);
    }
    return JT_OK;
}

static bool has_meta_table(env_db *d)
{
    sqlite3_stmt *q = NULL;
    bool yes = false;
    if (sqlite3_prepare_v2(d->db, "SELECT 1 FROM sqlite_master WHERE name = 'meta'", -1, &q,
                           NULL) == SQLITE_OK) {
        yes = sqlite3_step(q) == SQLITE_ROW;
    }
    sqlite3_finalize(q);
    return yes;
}

static jt_status count_tables(env_db *d, int *n, jt_error *err)
{
    sqlite3_stmt *q = NULL;
    int rc = sqlite3_prepare_v2(d->db, "SELECT count(*) FROM sqlite_master", -1, &q, NULL);
    rc = rc == SQLITE_OK ? sqlite3_step(q) : rc;
    *n = rc == SQLITE_ROW ? sqlite3_column_int(q, 0) : 0;
    sqlite3_finalize(q);
    if (rc == SQLITE_ROW) {
        return JT_OK;
    }
    if (rc == SQLITE_BUSY || rc == SQLITE_LOCKED || rc == SQLITE_IOERR || rc == SQLITE_CANTOPEN ||
        rc == SQLITE_PERM || rc == SQLITE_FULL || rc == SQLITE_CORRUPT || rc == SQLITE_NOTADB) {
        return env_db_fail(d->db, d->path, err, "cannot read the run database");
    }
    return jt_fail(err, JT_ERR_FORMAT, d->path, 0, "", "not a jettison run database: %s",
                   sqlite3_errmsg(d->db));
}

static jt_status configure(env_db *d, jt_error *err)
{
    /* WAL with synchronous NORMAL: every committed batch survives a kill of the process; only a
     * power cut may lose the last batches, never consistency. */
    jt_status st = env_db_exec(d, "PRAGMA journal_mode = WAL", err);
    st = st == JT_OK ? env_db_exec(d, "PRAGMA synchronous = NORMAL", err) : st;
    return st;
}

jt_status env_db_open(env_db *d, const char *dir, const char *case_path, jt_error *err)
{
    memset(d, 0, sizeof *d);
    jt_status st = make_dir(dir, err);
    if (st == JT_OK && !jt_pathf(d->path, sizeof d->path, "%s/jettison.db", dir)) {
        st = jt_fail(err, JT_ERR_USAGE, dir, 0, "", "run folder path too long");
    }
    st = st == JT_OK ? env_lock_take(d, dir, err) : st;
    if (st != JT_OK) {
        return st;
    }
    if (sqlite3_open_v2(d->path, &d->db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, NULL) !=
        SQLITE_OK) {
        st = env_db_fail(d->db, d->path, err, "cannot open the run database");
        env_db_close(d);
        return st;
    }
    sqlite3_extended_result_codes(d->db, 0);
    /* a reader (export, sqlite3, a script) may hold the file a moment: wait, don't fail */
    sqlite3_busy_timeout(d->db, 10000);
    int tables = 0;
    st = count_tables(d, &tables, err);
    st = st == JT_OK ? configure(d, err) : st;
    if (st == JT_OK && tables == 0) {
        st = create_schema(d, case_path, err);
    } else if (st == JT_OK) {
        st = has_meta_table(d) ? check_identity(d, case_path, err)
                               : jt_fail(err, JT_ERR_FORMAT, d->path, 0, "",
                                         "an SQLite database, but not a jettison run database "
                                         "(no meta table)");
    }
    if (st != JT_OK) {
        env_db_close(d);
    }
    return st;
}

static jt_status find_database(env_db *d, const char *dir, jt_error *err)
{
    if (!jt_pathf(d->path, sizeof d->path, "%s/jettison.db", dir)) {
        return jt_fail(err, JT_ERR_USAGE, dir, 0, "", "run folder path too long");
    }
    struct stat sb;
    if (stat(dir, &sb) == 0 && !S_ISDIR(sb.st_mode)) {
        return jt_fail(err, JT_ERR_IO, dir, 0, "",
                       "not a folder: give the run folder that holds jettison.db");
    }
    if (stat(d->path, &sb) != 0) {
        return jt_fail(err, JT_ERR_IO, d->path, 0, "",
                       "no run database: %s (is %s a run folder of `jettison run`?)",
                       JT_ERRNO_TEXT(errno), dir);
    }
    return JT_OK;
}

/* A database of ours, of this format (whatever case it belongs to). */
static jt_status check_format(env_db *d, jt_error *err)
{
    if (!has_meta_table(d)) {
        int tables = 0;
        jt_status st = count_tables(d, &tables, err); /* unreadable, or not a database */
        return st != JT_OK ? st
                           : jt_fail(err, JT_ERR_FORMAT, d->path, 0, "meta",
                                     "an SQLite database, but not a jettison run database (no "
                                     "meta table)");
    }
    char version[32];
    jt_status st = env_db_get_meta(d, "format_version", version, sizeof version, err);
    if (st != JT_OK) {
        return st;
    }
    if (version[0] == '\0') {
        return jt_fail(err, JT_ERR_FORMAT, d->path, 0, "format_version",
                       "no format_version in the meta table: not a jettison run database");
    }
    long v = 0;
    if (!jt_parse_int(version, &v) || v != JT_ENV_FORMAT_VERSION) {
        return jt_fail(err, JT_ERR_FORMAT, d->path, 0, "format_version",
                       "database format '%s', this program reads format %d", version,
                       JT_ENV_FORMAT_VERSION);
    }
    return JT_OK;
}

jt_status env_db_open_readonly(env_db *d, const char *dir, jt_error *err)
{
    memset(d, 0, sizeof *d);
    jt_status st = find_database(d, dir, err);
    if (st != JT_OK) {
        return st;
    }
    if (sqlite3_open_v2(d->path, &d->db, SQLITE_OPEN_READONLY, NULL) != SQLITE_OK) {
        st = d->db != NULL ? env_db_fail(d->db, d->path, err, "cannot open the run database")
                           : jt_fail(err, JT_ERR_NOMEM, d->path, 0, "",
                                     "no memory to open the run database");
        env_db_close(d);
        return st;
    }
    sqlite3_extended_result_codes(d->db, 0);
    /* a writer's checkpoint can hold the database for a moment; wait rather than fail */
    sqlite3_busy_timeout(d->db, 10000);
    st = check_format(d, err);
    if (st != JT_OK) {
        env_db_close(d);
    }
    return st;
}

void env_db_close(env_db *d)
{
    if (d->db != NULL) {
        sqlite3_close(d->db);
        d->db = NULL;
    }
    env_lock_drop(d);
}

jt_status env_db_prepare(env_db *d, const char *sql, sqlite3_stmt **q, jt_error *err)
{
    if (sqlite3_prepare_v2(d->db, sql, -1, q, NULL) != SQLITE_OK) {
        return env_db_fail(d->db, d->path, err, "database query");
    }
    return JT_OK;
}

jt_status env_db_step_done(env_db *d, sqlite3_stmt *q, jt_error *err)
{
    int rc = sqlite3_step(q);
    sqlite3_reset(q);
    sqlite3_clear_bindings(q);
    return rc == SQLITE_DONE ? JT_OK : env_db_fail(d->db, d->path, err, "database write");
}
