/* db.h: the job database (SQLite, schemas/db.sql).
 * Opened in WAL mode with a busy timeout (COLONY_BUSY_TIMEOUT_MS, default
 * 10 s); every transaction that may write starts with BEGIN IMMEDIATE, so
 * writers queue at the start instead of failing half-way. A new database
 * gets the schema and PRAGMA user_version; an older one is migrated; a newer
 * one is refused. The default path is ./colony.db, or $COLONY_DB. */
#ifndef CL_DB_H
#define CL_DB_H
#include "../core/error.h"
#include <stdint.h>

#define CL_DB_VERSION 9

/* The connection is SQLite's, but only src/jobdb/ speaks SQL to it: the job
 * database's operations are in jobs.h. */
typedef struct cl_db {
    struct sqlite3 *h;
    char *path; /* heap copy of the path it was opened with */
    int busy_ms;
} cl_db;

const char *cl_db_default_path(const char *flag);
/* readonly: open read-only and write nothing, not even in a WAL database's
 * folder (status, query): a database in a read-only folder can be read;
 * create: make the file and schema when missing (submit does; others need
 * an existing one). */
int cl_db_open(cl_db *db, const char *path, int readonly, int create, cl_error *err);
/* Whether this process may write the database at path and its folder (where
 * SQLite keeps the -wal and -shm files). */
int cl_db_can_write(const char *path);
void cl_db_close(cl_db *db);
/* The database's id (32 hex digits, made with it; runs/ holds it too:
 * base/runs_owner.h). */
int cl_db_id(cl_db *db, char id[33], cl_error *err);
/* Runs SQL text of src/jobdb/ (never user input), statement after statement. */
int cl_db_exec(cl_db *db, const char *sql, cl_error *err);
/* BEGIN IMMEDIATE: a transaction that may write, so writers queue at its start. */
int cl_db_begin(cl_db *db, cl_error *err);
int cl_db_commit(cl_db *db, cl_error *err);
void cl_db_rollback(cl_db *db);
/* Fills err from the connection's last error, naming the database. */
int cl_db_fail(cl_db *db, int rc, const char *what, cl_error *err);
/* Current UTC time, ISO 8601, and unix seconds. */
void cl_db_now(char out[32]);
double cl_db_unix_now(void);
/* Unix time t as ISO 8601 UTC, the form of the database's times; 0, or -1 (out "") when t is
 * not a time between 1970 and the year 5138 (a value read back from a file or a row). */
int cl_db_iso_time(double t, char out[32]);
#endif
