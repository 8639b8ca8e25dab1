/* jobs_submit.c: recording a sweep and its jobs (colony submit), in one
 * transaction, with the statements prepared once for all the jobs. A job is
 * in every sweep that submitted it (sweep_jobs); its row, run and results
 * are one, whichever sweep first submitted it (jobs.sweep). */
#include "jobs_sql.h"
#include "../base/textsafe.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct cl_jobs_submission {
    cl_db *db;
    const char *sweep;
    int write;
    char now[32];
    sqlite3_stmt *exists, *ins, *id, *member, *ev;
};

static void submission_free(cl_jobs_submission *s)
{
    sqlite3_finalize(s->exists);
    sqlite3_finalize(s->ins);
    sqlite3_finalize(s->id);
    sqlite3_finalize(s->member);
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
    int rc = cl_sql_prepare(db,
                            "SELECT EXISTS (SELECT 1 FROM sweep_jobs m WHERE m.sweep = ?2 AND "
                            "m.job = jobs.id) FROM jobs WHERE key = ?1",
                            &s->exists, "look up a job", err);
    if (!rc && write && (rc = cl_db_begin(db, err)) == 0) {
        rc = record_sweep(s, sw, err);
        if (!rc)
            rc = cl_sql_prepare(db,
                                "INSERT INTO jobs(key, sweep, params, grp, seed, scene, dir, "
                                "code_version, created, updated) VALUES (?, ?, ?, ?, ?, ?, ?, ?, "
                                "?, ?) ON CONFLICT(key) DO NOTHING",
                                &s->ins, "record the sweep", err);
        /* no RETURNING: it would open a statement journal for every job */
        if (!rc)
            rc = cl_sql_prepare(db, "SELECT id FROM jobs WHERE key = ?", &s->id, "look up a job",
                                err);
        if (!rc)
            rc = cl_sql_prepare(db,
                                "INSERT INTO sweep_jobs(sweep, job, params, grp) VALUES (?1, ?2, "
                                "?3, ?4) ON CONFLICT(sweep, job) DO NOTHING",
                                &s->member, "record the sweep", err);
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

int cl_jobs_submit_exists(cl_jobs_submission *s, const char *key, int *exists, int *member,
                          cl_error *err)
{
    sqlite3_stmt *st = s->exists;
    sqlite3_bind_text(st, 1, key, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 2, s->sweep, -1, SQLITE_STATIC);
    int r = sqlite3_step(st);
    *exists = r == SQLITE_ROW;
    *member = r == SQLITE_ROW && sqlite3_column_int(st, 0);
    sqlite3_reset(st);
    return r == SQLITE_ROW || r == SQLITE_DONE ? 0 : cl_db_fail(s->db, r, "look up a job", err);
}

/* the job of j's key (its id: known, or 0 to look it up) made one of the sweep's, with j's
   parameters and group in it; *id: the job's id when it was not one before, else 0 */
static int add_member(cl_jobs_submission *s, const cl_job_record *j, int64_t known, int64_t *id,
                      cl_error *err)
{
    *id = 0;
    int r = SQLITE_ROW;
    if (!known) {
        sqlite3_bind_text(s->id, 1, j->key, -1, SQLITE_STATIC);
        r = sqlite3_step(s->id);
        if (r == SQLITE_ROW) known = sqlite3_column_int64(s->id, 0);
        sqlite3_reset(s->id);
        if (r == SQLITE_DONE) return 0; /* no such job: nothing to join */
        if (r != SQLITE_ROW) return cl_db_fail(s->db, r, "look up a job", err);
    }
    sqlite3_stmt *st = s->member;
    sqlite3_bind_text(st, 1, s->sweep, -1, SQLITE_STATIC);
    sqlite3_bind_int64(st, 2, known);
    sqlite3_bind_text(st, 3, j->params, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 4, j->grp, -1, SQLITE_STATIC);
    r = sqlite3_step(st);
    sqlite3_reset(st);
    if (r != SQLITE_DONE) return cl_db_fail(s->db, r, "record the sweep's jobs", err);
    if (sqlite3_changes(s->db->h) == 1) *id = known;
    return 0;
}

/* the job's 'submitted' event: how (as new, or also in this sweep) and with what */
static int log_submitted(cl_jobs_submission *s, int64_t id, const char *how, const char *params,
                         cl_error *err)
{
    char now[32];
    cl_db_now(now);
    char msg[600];
    snprintf(msg, sizeof msg, "%s sweep %s: %s", how, s->sweep, params);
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
    if (!rc && sqlite3_changes(s->db->h) != 1)
        rc = cl_fail_at(err, CL_EINTERNAL, s->db->path, 0, 0, "job %.16s exists already", j->key);
    int64_t id = 0;
    if (!rc) rc = add_member(s, j, sqlite3_last_insert_rowid(s->db->h), &id, err);
    return rc ? rc : log_submitted(s, id, "submitted with", j->params, err);
}

int cl_jobs_submit_join(cl_jobs_submission *s, const cl_job_record *j, cl_error *err)
{
    if (!s->write) return cl_fail(err, CL_EINTERNAL, "a dry run records no job");
    int64_t id = 0;
    int rc = add_member(s, j, 0, &id, err);
    return rc || !id ? rc : log_submitted(s, id, "also in", j->params, err);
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

int cl_jobs_submit_precision(cl_jobs_submission *s, const cl_precision_record *t, long *seeds,
                             cl_error *err)
{
    *seeds = -1;
    sqlite3_stmt *st;
    int rc = cl_sql_prepare(
        s->db, "SELECT target, seeds FROM precision_groups WHERE sweep = ? AND grp = ?", &st,
        "read the precision targets", err);
    if (rc) return rc;
    sqlite3_bind_text(st, 1, s->sweep, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 2, t->grp, -1, SQLITE_STATIC);
    int r = sqlite3_step(st), found = r == SQLITE_ROW;
    if (found) {
        const char *had = cl_sql_col_text(st, 0);
        if (strcmp(had, t->target) != 0) {
            cl_text_shown sh = {0};
            rc = cl_fail_at(err, CL_EINPUT, s->db->path, 0, 0,
                            "group %.300s of sweep %s was submitted with the precision target "
                            "%.400s, not %.400s: give the new target a new sweep name (the "
                            "jobs they share run once)",
                            cl_text_show(&sh, t->grp), s->sweep, cl_text_show(&sh, had), t->target);
            cl_text_shown_free(&sh);
        } else if (sqlite3_column_type(st, 1) != SQLITE_NULL)
            *seeds = (long)sqlite3_column_int64(st, 1);
    } else if (r != SQLITE_DONE) rc = cl_db_fail(s->db, r, "read the precision targets", err);
    sqlite3_finalize(st);
    if (rc || found || !s->write) return rc;
    if ((rc = cl_sql_prepare(s->db,
                             "INSERT INTO precision_groups(sweep, grp, target, first_seed, pilot, "
                             "max_seeds) VALUES (?, ?, ?, ?, ?, ?)",
                             &st, "record a precision target", err)) != 0)
        return rc;
    sqlite3_bind_text(st, 1, s->sweep, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 2, t->grp, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 3, t->target, -1, SQLITE_STATIC);
    sqlite3_bind_int64(st, 4, t->first_seed);
    sqlite3_bind_int64(st, 5, t->pilot);
    sqlite3_bind_int64(st, 6, t->max);
    rc = cl_sql_step_done(s->db, st, "record a precision target", err);
    sqlite3_finalize(st);
    return rc;
}

int cl_jobs_submit_hold(cl_jobs_submission *s, const cl_job_record *j, cl_error *err)
{
    if (!s->write) return cl_fail(err, CL_EINTERNAL, "a dry run records no job");
    sqlite3_stmt *st;
    int rc = cl_sql_prepare(s->db,
                            "INSERT INTO precision_seeds(sweep, grp, seed, key, params, scene) "
                            "VALUES (?, ?, ?, ?, ?, ?) ON CONFLICT DO NOTHING",
                            &st, "hold back a seed", err);
    if (rc) return rc;
    sqlite3_bind_text(st, 1, s->sweep, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 2, j->grp, -1, SQLITE_STATIC);
    sqlite3_bind_int64(st, 3, (sqlite3_int64)j->seed);
    sqlite3_bind_text(st, 4, j->key, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 5, j->params, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 6, j->scene, -1, SQLITE_STATIC);
    rc = cl_sql_step_done(s->db, st, "hold back a seed", err);
    sqlite3_finalize(st);
    return rc;
}

int cl_jobs_submit_seed_free(cl_jobs_submission *s, const cl_job_record *j, cl_error *err)
{
    sqlite3_stmt *st;
    int rc = cl_sql_prepare(
        s->db,
        "SELECT j.key FROM sweep_jobs m JOIN jobs j ON j.id = m.job WHERE m.sweep = ?1 AND m.grp "
        "= ?2 AND j.seed = ?3 AND j.key != ?4 UNION ALL SELECT key FROM precision_seeds WHERE "
        "sweep = ?1 AND grp = ?2 AND seed = ?3 AND key != ?4 LIMIT 1",
        &st, "look up a group's seed", err);
    if (rc) return rc;
    sqlite3_bind_text(st, 1, s->sweep, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 2, j->grp, -1, SQLITE_STATIC);
    sqlite3_bind_int64(st, 3, (sqlite3_int64)j->seed);
    sqlite3_bind_text(st, 4, j->key, -1, SQLITE_STATIC);
    int r = sqlite3_step(st);
    if (r == SQLITE_ROW) {
        cl_text_shown sh = {0};
        rc = cl_fail_at(err, CL_EINPUT, s->db->path, 0, 0,
                        "seed %llu of group %.300s in sweep %s was submitted with another scene "
                        "(job %.16s): the sweep's base scene or a fixed value changed since; "
                        "submit the changed sweep under a new name",
                        (unsigned long long)j->seed, cl_text_show(&sh, j->grp), s->sweep,
                        cl_text_show(&sh, cl_sql_col_text(st, 0)));
        cl_text_shown_free(&sh);
    } else if (r != SQLITE_DONE) rc = cl_db_fail(s->db, r, "look up a group's seed", err);
    sqlite3_finalize(st);
    return rc;
}
