/* db.c: opening, migrating and closing the job database (db.h), and the
 * error text every jobdb operation reports. Creation or migration and the
 * version bump are one BEGIN IMMEDIATE transaction, so a file is at one
 * version or the other. A read-only open takes any version up to
 * CL_DB_VERSION as it is (nothing migrated) and writes nothing: it opens
 * the file as a mode=ro URI, or immutable=1 when there is no -wal file and the
 * folder cannot be written (then SQLite could not make the -shm file that a
 * WAL database needs, and no writer can be at work there); one older than
 * version 8 reads sweep_jobs as a view of its jobs' one sweep each. A file
 * with tables but no version is refused, never written. */
#include "db.h"
#include "db_fault.h"
#include "db_paths.h"
#include "../base/textsafe.h"
#include <ctype.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

extern const char cl_db_schema_sql[]; /* schemas/db.sql, embedded by the build */

const char *cl_db_default_path(const char *flag)
{
    if (flag && flag[0]) return flag;
    const char *env = getenv("COLONY_DB");
    return env && env[0] ? env : "colony.db";
}

void cl_db_now(char out[32]) { cl_db_iso_time(cl_db_unix_now(), out); }

int cl_db_iso_time(double t, char out[32])
{
    struct tm tm;
    time_t s = (time_t)t;
    out[0] = 0;
    if (!(t > 0 && t < 1e11) || !gmtime_r(&s, &tm) || !strftime(out, 32, "%Y-%m-%dT%H:%M:%SZ", &tm))
        return -1;
    return 0;
}

double cl_db_unix_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int cl_db_fail(cl_db *db, int rc, const char *what, cl_error *err)
{
    if (rc == SQLITE_BUSY || rc == SQLITE_LOCKED)
        return cl_fail_at(
            err, CL_EIO, db->path, 0, 0,
            "database is locked: waited %d ms to %s (another colony command or an sqlite3 shell "
            "holds a write transaction; try again, or raise COLONY_BUSY_TIMEOUT_MS)",
            db->busy_ms, what);
    return cl_fail_at(err, CL_EIO, db->path, 0, 0, "cannot %s: %s", what,
                      db->h ? sqlite3_errmsg(db->h) : sqlite3_errstr(rc));
}

int cl_db_exec(cl_db *db, const char *sql, cl_error *err)
{
    char *msg = NULL;
    int rc = sqlite3_exec(db->h, sql, NULL, NULL, &msg);
    if (rc != SQLITE_OK) {
        int r;
        if (rc == SQLITE_BUSY || rc == SQLITE_LOCKED) r = cl_db_fail(db, rc, "write", err);
        else
            r = cl_fail_at(err, CL_EIO, db->path, 0, 0, "SQL error: %s",
                           msg ? msg : sqlite3_errstr(rc));
        sqlite3_free(msg);
        return r;
    }
    return 0;
}

int cl_db_begin(cl_db *db, cl_error *err) { return cl_db_exec(db, "BEGIN IMMEDIATE", err); }
int cl_db_commit(cl_db *db, cl_error *err) { return cl_db_exec(db, "COMMIT", err); }
void cl_db_rollback(cl_db *db) { sqlite3_exec(db->h, "ROLLBACK", NULL, NULL, NULL); }

static int user_version(cl_db *db, int *v)
{
    sqlite3_stmt *st;
    if (sqlite3_prepare_v2(db->h, "PRAGMA user_version", -1, &st, NULL) != SQLITE_OK) return -1;
    int rc = sqlite3_step(st);
    *v = rc == SQLITE_ROW ? sqlite3_column_int(st, 0) : 0;
    sqlite3_finalize(st);
    return rc == SQLITE_ROW ? 0 : rc;
}

/* Migrations from version k to k + 1, for k = 1 .. CL_DB_VERSION - 1. */
static const char *const MIGRATIONS[] = {
    /* 1 -> 2: the run-time guards' figures */
    "ALTER TABLE summaries ADD COLUMN stability REAL; ALTER TABLE summaries ADD COLUMN max_overlap "
    "REAL; "
    "ALTER TABLE summaries ADD COLUMN dt_min REAL; ALTER TABLE summaries ADD COLUMN dt_max REAL; "
    "ALTER TABLE summaries ADD COLUMN rejected INTEGER",
    /* 2 -> 3: running on Slurm (src/jobdb/jobs.c): the array task a job was given, and the checksum
       of the outcome file last imported from its run directory (so an outcome is imported once) */
    "ALTER TABLE jobs ADD COLUMN slurm_job TEXT; ALTER TABLE jobs ADD COLUMN outcome_sha256 TEXT",
    /* 3 -> 4: the three estimates of rho_dot/rho (rho_rate stays, the bulk one) */
    "ALTER TABLE summaries ADD COLUMN rho_rate_bulk REAL; ALTER TABLE summaries ADD COLUMN "
    "rho_rate_paper REAL; "
    "ALTER TABLE summaries ADD COLUMN rho_rate_flux REAL",
    /* 4 -> 5: slice_stats becomes a WITHOUT ROWID table: its rows live in the B-tree of their
       primary key (one B-tree to write instead of a rowid table plus its index; same columns, key
       and queries) */
    "ALTER TABLE slice_stats RENAME TO slice_stats_v4; "
    "CREATE TABLE slice_stats (job INTEGER NOT NULL REFERENCES jobs(id), frame INTEGER NOT NULL, "
    "target REAL NOT NULL, "
    "slice INTEGER NOT NULL, coord REAL NOT NULL, observable TEXT NOT NULL, n REAL NOT NULL, value "
    "REAL NOT NULL, "
    "PRIMARY KEY (job, frame, slice, observable)) WITHOUT ROWID; "
    "INSERT INTO slice_stats SELECT job, frame, target, slice, coord, observable, n, value FROM "
    "slice_stats_v4 ORDER BY job, frame, slice, observable; "
    "DROP TABLE slice_stats_v4",
    /* 5 -> 6: what a job cost: the cell-steps, wall time and peak resident memory of the attempt
       that finished it (colony report; NULL for jobs finished before) */
    "ALTER TABLE summaries ADD COLUMN cell_steps INTEGER; ALTER TABLE summaries ADD COLUMN "
    "attempt_s REAL; ALTER TABLE summaries ADD COLUMN peak_memory_mib REAL",
    /* 6 -> 7: the database's id (also in runs/.colony-db, src/base/runs_owner.h); the paths
       become relative to the database's folder after this (cl_db_migrate_paths) */
    "CREATE TABLE IF NOT EXISTS identity (id TEXT NOT NULL); "
    "INSERT INTO identity SELECT lower(hex(randomblob(16))) WHERE NOT EXISTS (SELECT 1 FROM "
    "identity)",
    /* 7 -> 8: a job may be in several sweeps (the same scene submitted under two names), with
       its parameters and group in each: every job is in the sweep that submitted it (jobs.sweep,
       kept as the first), with the parameters it had; check_job_sweeps has made sure each of
       those names a sweep (a membership there already, as in a copy of a newer database
       marked older, stays) */
    "CREATE TABLE IF NOT EXISTS sweep_jobs (sweep TEXT NOT NULL REFERENCES sweeps(name), job "
    "INTEGER NOT NULL REFERENCES jobs(id), params TEXT NOT NULL, grp TEXT NOT NULL, PRIMARY KEY "
    "(sweep, job)) WITHOUT ROWID; "
    "INSERT INTO sweep_jobs(sweep, job, params, grp) SELECT sweep, id, params, grp FROM jobs "
    "WHERE true ORDER BY sweep, id ON CONFLICT(sweep, job) DO NOTHING; "
    "CREATE INDEX IF NOT EXISTS sweep_jobs_grp ON sweep_jobs(sweep, grp)",
    /* (and summaries.defect_check_failed: add_missing_column, after this) */
    /* 8 -> 9: precision targets (a sweep's groups that ask for an error bar, and the seeds they
       hold back until their pilot decides) and the cost models of machines */
    "CREATE TABLE IF NOT EXISTS precision_groups (sweep TEXT NOT NULL REFERENCES sweeps(name), "
    "grp TEXT NOT NULL, target TEXT NOT NULL, first_seed INTEGER NOT NULL, pilot INTEGER NOT "
    "NULL, max_seeds INTEGER NOT NULL, seeds INTEGER, decided TEXT, reason TEXT, PRIMARY KEY "
    "(sweep, grp)) WITHOUT ROWID; "
    "CREATE TABLE IF NOT EXISTS precision_seeds (sweep TEXT NOT NULL, grp TEXT NOT NULL, seed "
    "INTEGER NOT NULL, key TEXT NOT NULL, params TEXT NOT NULL, scene TEXT NOT NULL, PRIMARY KEY "
    "(sweep, grp, seed), FOREIGN KEY (sweep, grp) REFERENCES precision_groups(sweep, grp)) "
    "WITHOUT ROWID; "
    "CREATE TABLE IF NOT EXISTS cost_models (id INTEGER PRIMARY KEY, host TEXT NOT NULL, cpu "
    "TEXT NOT NULL, created TEXT NOT NULL, source TEXT NOT NULL, model TEXT NOT NULL)",
};

/* What the read-only connection to a database older than version 8 reads as sweep_jobs: each
   job in its one sweep (a view of the connection's own, in memory: the file is not written). */
static const char OLD_SWEEP_JOBS[] =
    "PRAGMA temp_store = MEMORY; CREATE TEMP VIEW sweep_jobs(sweep, job, params, grp) AS SELECT "
    "sweep, id, params, grp FROM main.jobs";

/* What the read-only connection to a database older than version 9 reads as its precision
   targets and cost models: none (empty tables of the connection's own, in memory). */
static const char OLD_PRECISION[] =
    "PRAGMA temp_store = MEMORY; CREATE TEMP TABLE precision_groups (sweep TEXT, grp TEXT, target "
    "TEXT, first_seed INTEGER, pilot INTEGER, max_seeds INTEGER, seeds INTEGER, decided TEXT, "
    "reason TEXT); CREATE TEMP TABLE precision_seeds (sweep TEXT, grp TEXT, seed INTEGER, key "
    "TEXT, params TEXT, scene TEXT); CREATE TEMP TABLE cost_models (id INTEGER PRIMARY KEY, host "
    "TEXT, cpu TEXT, created TEXT, source TEXT, model TEXT)";

/* Before 7 -> 8: every job's sweep has its row in sweeps (the membership refers to it); a job
   naming another sweep is refused, named, and nothing is migrated. */
static int check_job_sweeps(cl_db *db, cl_error *err)
{
    sqlite3_stmt *st;
    int rc = sqlite3_prepare_v2(db->h,
                                "SELECT id, key, sweep, count(*) OVER () FROM jobs WHERE sweep NOT "
                                "IN (SELECT name FROM sweeps) ORDER BY id LIMIT 1",
                                -1, &st, NULL);
    if (rc != SQLITE_OK) return cl_db_fail(db, rc, "read the jobs' sweeps", err);
    int r = sqlite3_step(st);
    if (r == SQLITE_ROW) {
        const char *key = (const char *)sqlite3_column_text(st, 1),
                   *sweep = (const char *)sqlite3_column_text(st, 2);
        long long n = sqlite3_column_int64(st, 3);
        cl_text_shown t = {0};
        rc = cl_fail_at(err, CL_EINPUT, db->path, 0, 0,
                        "cannot migrate to schema version %d: job %lld (%.16s) names sweep '%s', "
                        "which has no row in the sweeps table (%lld such job%s); nothing was "
                        "changed",
                        CL_DB_VERSION, (long long)sqlite3_column_int64(st, 0),
                        cl_text_show(&t, key ? key : ""), cl_text_show(&t, sweep ? sweep : ""), n,
                        n == 1 ? "" : "s");
        cl_text_shown_free(&t);
    } else if (r != SQLITE_DONE) rc = cl_db_fail(db, r, "read the jobs' sweeps", err);
    sqlite3_finalize(st);
    return rc;
}

/* table gains column (declared as decl) unless it has it: a file marked older than it is
   (a copy of a newer database relabelled) migrates too */
static int add_missing_column(cl_db *db, const char *table, const char *column, const char *decl,
                              cl_error *err)
{
    char sql[256];
    snprintf(sql, sizeof sql, "SELECT 1 FROM pragma_table_info('%s') WHERE name = '%s'", table,
             column);
    sqlite3_stmt *st;
    int rc = sqlite3_prepare_v2(db->h, sql, -1, &st, NULL);
    if (rc != SQLITE_OK) return cl_db_fail(db, rc, "read the schema", err);
    int r = sqlite3_step(st);
    sqlite3_finalize(st);
    if (r == SQLITE_ROW) return 0;
    if (r != SQLITE_DONE) return cl_db_fail(db, r, "read the schema", err);
    snprintf(sql, sizeof sql, "ALTER TABLE %s ADD COLUMN %s %s", table, column, decl);
    return cl_db_exec(db, sql, err);
}

/* A new file gets the schema; an older version is migrated; one transaction. */
static int create_or_migrate(cl_db *db, cl_error *err)
{
    int rc = cl_db_begin(db, err), v = 0;
    if (rc) return rc;
    if ((rc = user_version(db, &v)) != 0) rc = cl_db_fail(db, rc, "read the schema version", err);
    else if (v == 0) {
        /* a file that already holds tables but no version is not ours */
        sqlite3_stmt *st;
        int tables = 0;
        if ((rc = sqlite3_prepare_v2(db->h, "SELECT count(*) FROM sqlite_master", -1, &st, NULL)) ==
            SQLITE_OK) {
            int r = sqlite3_step(st);
            if (r == SQLITE_ROW) tables = sqlite3_column_int(st, 0);
            rc = r == SQLITE_ROW ? 0 : r;
            sqlite3_finalize(st);
        }
        if (rc) rc = cl_db_fail(db, rc, "read the schema", err);
        else if (tables > 0)
            rc = cl_fail_at(err, CL_EINPUT, db->path, 0, 0,
                            "not a colony database (it has tables but no colony schema version)");
        else rc = cl_db_exec(db, cl_db_schema_sql, err);
    } else {
        for (; rc == 0 && v < CL_DB_VERSION; v++) {
            if (v == 7) rc = check_job_sweeps(db, err);
            if (!rc && MIGRATIONS[v - 1]) rc = cl_db_exec(db, MIGRATIONS[v - 1], err);
            if (!rc && v == 6) rc = cl_db_migrate_paths(db, err);
            /* the frames whose defects failed their topological check (NULL: not analysed) */
            if (!rc && v == 7)
                rc = add_missing_column(db, "summaries", "defect_check_failed", "INTEGER", err);
        }
    }
    char sql[64];
    snprintf(sql, sizeof sql, "PRAGMA user_version = %d", CL_DB_VERSION);
    if (!rc) rc = cl_db_exec(db, sql, err);
    if (!rc) rc = cl_db_commit(db, err);
    if (rc) cl_db_rollback(db);
    return rc;
}

int cl_db_id(cl_db *db, char id[33], cl_error *err)
{
    id[0] = 0;
    sqlite3_stmt *st;
    int rc = sqlite3_prepare_v2(db->h, "SELECT id FROM identity", -1, &st, NULL);
    if (rc != SQLITE_OK) return cl_db_fail(db, rc, "read the database's id", err);
    const unsigned char *t = NULL;
    if ((rc = sqlite3_step(st)) == SQLITE_ROW && (t = sqlite3_column_text(st, 0)) &&
        strlen((const char *)t) == 32 && strspn((const char *)t, "0123456789abcdef") == 32)
        memcpy(id, t, 33);
    sqlite3_finalize(st);
    if (rc != SQLITE_ROW && rc != SQLITE_DONE)
        return cl_db_fail(db, rc, "read the database's id", err);
    return id[0] ? 0
                 : cl_fail_at(err, CL_EINPUT, db->path, 0, 0,
                              "the database is damaged: its identity table holds no id of 32 hex "
                              "digits");
}

/* The connection's settings and schema version, once it is open. */
static int prepare_connection(cl_db *db, int readonly, cl_error *err)
{
    sqlite3_busy_timeout(db->h, db->busy_ms);
    sqlite3_extended_result_codes(db->h, 0);
    int v = 0, rc = user_version(db, &v);
    if (rc == SQLITE_NOTADB)
        return cl_fail_at(err, CL_EINPUT, db->path, 0, 0,
                          "not a colony database (not an SQLite file)");
    if (rc) return cl_db_fail(db, rc, "read the schema version", err);
    if (v > CL_DB_VERSION)
        return cl_fail_at(err, CL_EINPUT, db->path, 0, 0,
                          "database schema version %d is newer than this colony understands (%d): "
                          "use a newer colony, or another --db",
                          v, CL_DB_VERSION);
    if (readonly) {
        if (v == 0)
            return cl_fail_at(err, CL_EINPUT, db->path, 0, 0, "not a colony database (no schema)");
        if (v < 8 && (rc = cl_db_exec(db, OLD_SWEEP_JOBS, err)) != 0) return rc;
        return v < 9 ? cl_db_exec(db, OLD_PRECISION, err) : 0;
    }
    if ((rc = cl_db_exec(
             db, "PRAGMA journal_mode = WAL; PRAGMA foreign_keys = ON; PRAGMA synchronous = NORMAL",
             err)) != 0)
        return rc;
    return v == CL_DB_VERSION ? 0 : create_or_migrate(db, err);
}

/* The folder that holds path (a heap copy; NULL when out of memory). */
static char *folder_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    if (!slash) return strdup(".");
    if (slash == path) return strdup("/");
    return strndup(path, (size_t)(slash - path));
}

int cl_db_can_write(const char *path)
{
    char *dir = folder_of(path);
    int ok = dir && access(path, W_OK) == 0 && access(dir, W_OK) == 0;
    free(dir);
    return ok;
}

/* "file:PATH?mode=ro", or "?immutable=1" (see above), with PATH percent-encoded. */
static char *readonly_uri(const char *path)
{
    char *wal = malloc(strlen(path) + 5), *dir = folder_of(path);
    struct stat st;
    int immutable =
        wal && dir && (sprintf(wal, "%s-wal", path), stat(wal, &st) != 0) && access(dir, W_OK) != 0;
    free(wal);
    free(dir);
    size_t n = strlen(path);
    char *uri = malloc(3 * n + 32), *o = uri;
    if (!uri) return NULL;
    o += sprintf(o, "file:");
    while (path[0] == '/' && path[1] == '/') path++; /* "file://" would name a host */
    for (const unsigned char *p = (const unsigned char *)path; *p; p++)
        if (isalnum(*p) || strchr("/._-~", *p)) *o++ = (char)*p;
        else o += sprintf(o, "%%%02X", *p);
    sprintf(o, "%s", immutable ? "?immutable=1" : "?mode=ro");
    return uri;
}

int cl_db_open(cl_db *db, const char *path, int readonly, int create, cl_error *err)
{
    memset(db, 0, sizeof *db);
    const char *env = getenv("COLONY_BUSY_TIMEOUT_MS");
    db->busy_ms = env && atoi(env) >= 0 ? atoi(env) : 10000;
    struct stat stt;
    int exists = stat(path, &stt) == 0;
    if (!exists && !create)
        return cl_fail_at(
            err, CL_EINPUT, path, 0, 0,
            "no such database (submit a sweep first: colony submit SWEEP.yaml, or give --db)");
    char *uri = readonly ? readonly_uri(path) : NULL;
    if (!(db->path = strdup(path)) || (readonly && !uri)) {
        free(uri);
        free(db->path);
        db->path = NULL;
        return cl_fail(err, CL_ENOMEM, "out of memory opening %s", path);
    }
    cl_fault_sqlite_install(); /* tests only: inert unless COLONY_FAULT_IO is set */
    int flags = readonly ? SQLITE_OPEN_READONLY | SQLITE_OPEN_URI
                         : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    int rc = sqlite3_open_v2(readonly ? uri : path, &db->h, flags, NULL);
    free(uri);
    if (rc != SQLITE_OK) rc = cl_db_fail(db, rc, "open the database", err);
    else rc = prepare_connection(db, readonly, err);
    if (rc) cl_db_close(db);
    return rc;
}

void cl_db_close(cl_db *db)
{
    if (db->h) sqlite3_close(db->h);
    db->h = NULL;
    free(db->path);
    db->path = NULL;
}
