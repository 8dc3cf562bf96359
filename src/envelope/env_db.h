/* Private to src/envelope: the run database's connection and its small helpers. */
#ifndef JT_ENV_DB_H
#define JT_ENV_DB_H

#include "envelope/env_impl.h"

#include <sqlite3.h>

typedef struct env_db {
    char path[4096];
    sqlite3 *db;
    int lock_fd; /* the writer's lock (env_lock.c), held while locked */
    bool locked;
} env_db;

/* Creates dir (and parents) and opens dir/jettison.db, creating the schema in a new one; an
 * existing database must be of this format and of this case file (its real path). */
jt_status env_db_open(env_db *d, const char *dir, const char *case_path, jt_error *err);
/* Opens dir/jettison.db read-only (a run may be writing it: WAL lets both work) and checks that
 * it is a run database of this format. Errors name the folder or the file and say what it is. */
jt_status env_db_open_readonly(env_db *d, const char *dir, jt_error *err);
void env_db_close(env_db *d);
/* Takes dir's writer's lock for a database opened for writing (JT_ERR_IO when another
 * process holds it), and drops it (env_db_close does). */
jt_status env_lock_take(env_db *d, const char *dir, jt_error *err);
void env_lock_drop(env_db *d);
jt_status env_db_exec(env_db *d, const char *sql, jt_error *err);
jt_status env_db_prepare(env_db *d, const char *sql, sqlite3_stmt **q, jt_error *err);
/* Steps a write statement to its end and resets it for the next bindings. */
jt_status env_db_step_done(env_db *d, sqlite3_stmt *q, jt_error *err);
jt_status env_db_get_meta(env_db *d, const char *key, char *out, size_t size, jt_error *err);
/* The located error for SQLite's last failure on db: JT_ERR_FORMAT for a file that is not a
 * database or is corrupt, JT_ERR_IO otherwise (disk full, locked, unreadable). */
jt_status env_db_fail(sqlite3 *db, const char *path, jt_error *err, const char *what);

#endif
