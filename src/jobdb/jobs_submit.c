/* jobs_submit.c: recording a sweep and its jobs (colony submit), in one
 * transaction, with the statements prepared once for all the jobs. */
#include "jobs_sql.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct cl_jobs_submission {
    cl_db *db;
    const char *sweep;
    int write;
    char now[32];
    sqlite3_stmt *exists, *ins, *ev;
};

static void submission_free(cl_jobs_submission *s)
{
    sqlite3_finalize(s->exists);
    sqlite3_finalize(s->ins);
    sqlite3_finalize(s->ev);
    free(s);
}

/* the sweep's row: inserted, or its file and checkpoint settings updated */
static int record_sweep(cl_jobs_submission *s, const cl_sweep_record *sw, cl_error *err)
{
    sqlite3_stmt *st;
    int rc = cl_sql_prepare(
        s->db,
        "INSERT INTO sweeps(name, file, ckpt_every_steps, ckpt_every_seconds, created) VALUES (?, "
        "?, ?, ?, ?) ON CONFLICT(name) DO UPDATE SET file = excluded.file, ckpt_every_steps = "
        "excluded.ckpt_every_steps, ckpt_every_seconds = excluded.ckpt_every_seconds",
        &st, "record the sweep", err);
    if (rc) return rc;
    sqlite3_bind_text(st, 1, sw->name, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 2, sw->file, -1, SQLITE_STATIC);
    sqlite3_bind_int64(st, 3, sw->ckpt_steps);
    sqlite3_bind_double(st, 4, sw->ckpt_seconds);
    sqlite3_bind_text(st, 5, s->now, -1, SQLITE_STATIC);
    rc = cl_sql_step_done(s->db, st, "record the sweep", err);
    sqlite3_finalize(st);
    return rc;
}

int cl_jobs_submit_begin(cl_db *db, const cl_sweep_record *sw, int write, cl_jobs_submission **out,
                         cl_error *err)
{
    *out = NULL;
    cl_jobs_submission *s = calloc(1, sizeof *s);
    if (!s) return cl_fail(err, CL_ENOMEM, "out of memory submitting a sweep");
    s->db = db;
    s->sweep = sw->name;
    s->write = write;
    cl_db_now(s->now);
    int rc =
        cl_sql_prepare(db, "SELECT 1 FROM jobs WHERE key = ?", &s->exists, "look up a job", err);
    if (!rc && write && (rc = cl_db_begin(db, err)) == 0) {
        rc = record_sweep(s, sw, err);
        if (!rc)
            rc = cl_sql_prepare(db,
                                "INSERT INTO jobs(key, sweep, params, grp, seed, scene, dir, "
                                "code_version, created, updated) VALUES (?, ?, ?, ?, ?, ?, ?, ?, "
                                "?, ?) ON CONFLICT(key) DO NOTHING",
                                &s->ins, "record the sweep", err);
        if (!rc)
            rc = cl_sql_prepare(
                db, "INSERT INTO events(job, time, kind, message) VALUES (?, ?, 'submitted', ?)",
                &s->ev, "log an event", err);
        if (rc) cl_db_rollback(db);
    }
    if (rc) {
        submission_free(s);
        return rc;
    }
    *out = s;
    return 0;
}

int cl_jobs_submit_exists(cl_jobs_submission *s, const char *key, int *exists, cl_error *err)
{
    sqlite3_stmt *st = s->exists;
    sqlite3_bind_text(st, 1, key, -1, SQLITE_STATIC);
    int r = sqlite3_step(st);
    sqlite3_reset(st);
    *exists = r == SQLITE_ROW;
    return r == SQLITE_ROW || r == SQLITE_DONE ? 0 : cl_db_fail(s->db, r, "look up a job", err);
}

static int log_submitted(cl_jobs_submission *s, int64_t id, const char *params, cl_error *err)
{
    char now[32];
    cl_db_now(now);
    char msg[600];
    snprintf(msg, sizeof msg, "submitted with sweep %s: %s", s->sweep, params);
    sqlite3_bind_int64(s->ev, 1, id);
    sqlite3_bind_text(s->ev, 2, now, -1, SQLITE_STATIC);
    sqlite3_bind_text(s->ev, 3, msg, -1, SQLITE_STATIC);
    return cl_sql_step_done(s->db, s->ev, "log an event", err);
}

int cl_jobs_submit_add(cl_jobs_submission *s, const cl_job_record *j, cl_error *err)
{
    if (!s->write) return cl_fail(err, CL_EINTERNAL, "a dry run records no job");
    sqlite3_stmt *st = s->ins;
    sqlite3_bind_text(st, 1, j->key, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 2, s->sweep, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 3, j->params, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 4, j->grp, -1, SQLITE_STATIC);
    sqlite3_bind_int64(st, 5, (sqlite3_int64)j->seed);
    sqlite3_bind_text(st, 6, j->scene, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 7, j->dir, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 8, CL_VERSION, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 9, s->now, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 10, s->now, -1, SQLITE_STATIC);
    int rc = cl_sql_step_done(s->db, st, "record a job", err);
    return rc ? rc : log_submitted(s, sqlite3_last_insert_rowid(s->db->h), j->params, err);
}

int cl_jobs_submit_end(cl_jobs_submission *s, int ok, cl_error *err)
{
    int rc = ok ? 0 : -1;
    if (s->write) {
        if (ok) rc = cl_db_commit(s->db, err);
        if (rc) cl_db_rollback(s->db);
    }
    submission_free(s);
    return ok ? rc : 0;
}
