/* jobs_lease.c: a worker's jobs: claiming one, and every write while it
 * holds the job's lease (heartbeat, checkpoint, finish, giving up). */
#include "jobs_sql.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void cl_claimed_job_free(cl_claimed_job *job)
{
    free(job->dir);
    free(job->ckpt);
    free(job->scene);
    memset(job, 0, sizeof *job);
}

static int read_claimed(sqlite3_stmt *st, cl_claimed_job *job, cl_error *err)
{
    job->id = sqlite3_column_int64(st, 0);
    cl_sql_text(st, 1, job->key, sizeof job->key);
    cl_sql_text(st, 2, job->sweep, sizeof job->sweep);
    job->dir = cl_sql_dup(st, 3);
    job->ckpt = cl_sql_dup(st, 4);
    cl_sql_text(st, 5, job->ckpt_sha, sizeof job->ckpt_sha);
    cl_sql_text(st, 6, job->prev_sha, sizeof job->prev_sha);
    job->scene = cl_sql_dup(st, 7);
    job->wall_before = sqlite3_column_double(st, 8);
    job->ckpt_steps = (long)sqlite3_column_int64(st, 9);
    job->ckpt_seconds = sqlite3_column_double(st, 10);
    job->attempts = sqlite3_column_int(st, 11);
    if (!job->dir || !job->ckpt || !job->scene)
        return cl_fail(err, CL_ENOMEM, "out of memory claiming a job");
    /* what submit writes: a damaged row is refused before anything is made from it */
    if (!job->dir[0] || !job->scene[0])
        return cl_fail(err, CL_EINPUT, "the database is damaged: job %.16s has no %s", job->key,
                       job->dir[0] ? "scene" : "directory");
    return 0;
}

/* the claim's one statement; job->id stays 0 when no job is left */
static int claim_step(cl_db *db, const cl_claim_opts *o, cl_claimed_job *job, cl_error *err)
{
    const char *sql =
        "UPDATE jobs SET status = 'running', attempts = attempts + 1, lease_owner = ?1, "
        "lease_expires = ?2, started = COALESCE(started, ?3), updated = ?3, error = NULL WHERE id "
        "= (SELECT id FROM jobs WHERE (status IN ('pending', 'interrupted') OR (status = 'running' "
        "AND lease_expires < ?4) OR (?5 AND status = 'failed')) AND (?6 IS NULL OR EXISTS (SELECT "
        "1 FROM sweep_jobs m WHERE m.sweep = ?6 AND m.job = jobs.id)) ORDER BY id LIMIT 1) "
        "RETURNING id, key, coalesce(?6, sweep), dir, checkpoint, checkpoint_sha256, "
        "checkpoint_prev_sha256, scene, COALESCE(wall_s, 0), (SELECT ckpt_every_steps FROM sweeps "
        "WHERE name = coalesce(?6, jobs.sweep)), (SELECT ckpt_every_seconds FROM sweeps WHERE name "
        "= coalesce(?6, jobs.sweep)), attempts";
    double now = cl_db_unix_now();
    char iso[32];
    cl_db_now(iso);
    sqlite3_stmt *st;
    int rc = cl_sql_prepare(db, sql, &st, "claim a job", err);
    if (rc) return rc;
    sqlite3_bind_text(st, 1, o->owner, -1, SQLITE_STATIC);
    sqlite3_bind_double(st, 2, now + o->lease_s);
    sqlite3_bind_text(st, 3, iso, -1, SQLITE_STATIC);
    sqlite3_bind_double(st, 4, now);
    sqlite3_bind_int(st, 5, o->retry_failed);
    cl_sql_bind_text_or_null(st, 6, o->sweep);
    int r = sqlite3_step(st);
    if (r == SQLITE_ROW) {
        rc = read_claimed(st, job, err);
        r = sqlite3_step(st);
    }
    sqlite3_finalize(st);
    if (!rc && r != SQLITE_DONE) rc = cl_db_fail(db, r, "claim a job", err);
    return rc;
}

int cl_jobs_claim(cl_db *db, const cl_claim_opts *o, cl_claimed_job *job, cl_error *err)
{
    memset(job, 0, sizeof *job);
    int rc = cl_db_begin(db, err);
    if (rc) return rc;
    rc = claim_step(db, o, job, err);
    if (!rc && job->id && o->accept) rc = o->accept(o->accept_ctx, job, err);
    if (!rc && job->id) {
        char msg[400];
        snprintf(msg, sizeof msg, "claimed by %s (attempt %d)", o->owner, job->attempts);
        rc = cl_jobs_event(db, job->id, "claimed", msg, err);
    }
    if (!rc) rc = cl_db_commit(db, err);
    if (rc) {
        cl_db_rollback(db);
        cl_claimed_job_free(job);
    }
    return rc;
}

/* An UPDATE of the job's row, only while this worker holds its lease: sql_set, then the
   progress; s1 and s2 bind to ?10 and ?11 of sql_set. */
static int update_owned(cl_db *db, cl_lease *l, const char *sql_set, const cl_job_progress *p,
                        const char *s1, const char *s2, cl_error *err)
{
    char sql[1024];
    snprintf(
        sql, sizeof sql,
        "UPDATE jobs SET %s, updated = ?1, lease_expires = ?2, step = ?3, sim_time = ?4, coverage "
        "= ?5, cells = ?6, wall_s = ?7 WHERE id = ?8 AND lease_owner = ?9 AND status = 'running'",
        sql_set);
    sqlite3_stmt *st;
    int rc = cl_sql_prepare(db, sql, &st, "update a job", err);
    if (rc) return rc;
    char iso[32];
    cl_db_now(iso);
    sqlite3_bind_text(st, 1, iso, -1, SQLITE_TRANSIENT);
    sqlite3_bind_double(st, 2, cl_db_unix_now() + l->lease_s);
    sqlite3_bind_int64(st, 3, (sqlite3_int64)p->step);
    sqlite3_bind_double(st, 4, p->t);
    sqlite3_bind_double(st, 5, p->coverage);
    sqlite3_bind_int64(st, 6, (sqlite3_int64)p->cells);
    sqlite3_bind_double(st, 7, p->wall_s);
    sqlite3_bind_int64(st, 8, l->id);
    sqlite3_bind_text(st, 9, l->owner, -1, SQLITE_STATIC);
    if (s1) sqlite3_bind_text(st, 10, s1, -1, SQLITE_TRANSIENT);
    if (s2) sqlite3_bind_text(st, 11, s2, -1, SQLITE_TRANSIENT);
    rc = cl_sql_step_done(db, st, "update a job", err);
    sqlite3_finalize(st);
    if (rc) return rc;
    if (sqlite3_changes(db->h) == 0) {
        l->lost = 1;
        return cl_fail(err, CL_EINTR, "lost the lease on job %.16s (another worker took it over)",
                       l->key);
    }
    return 0;
}

int cl_jobs_heartbeat(cl_db *db, cl_lease *l, const cl_job_progress *p, cl_error *err)
{
    return update_owned(db, l, "lease_owner = lease_owner", p, NULL, NULL, err);
}

int cl_jobs_checkpoint(cl_db *db, cl_lease *l, const cl_job_progress *p, const char *path,
                       const char *sha, cl_error *err)
{
    int rc = cl_db_begin(db, err);
    if (rc) return rc;
    /* the previous checksum is whatever was current: the file kept as .prev */
    rc = update_owned(
        db, l,
        "checkpoint_prev_sha256 = checkpoint_sha256, checkpoint = ?10, checkpoint_sha256 = ?11", p,
        path, sha, err);
    if (!rc) {
        char msg[200];
        snprintf(msg, sizeof msg, "checkpoint at step %llu (t = %.4g h), sha256 %.16s",
                 (unsigned long long)p->step, p->t, sha);
        rc = cl_jobs_event(db, l->id, "checkpoint", msg, err);
    }
    if (!rc) rc = cl_db_commit(db, err);
    if (rc) cl_db_rollback(db);
    return rc;
}

/* Per-slice statistics of every frame, from the runner's source of rows. */
typedef struct {
    cl_db *db;
    sqlite3_stmt *st;
    int64_t job;
} slice_sink;

static int record_slice(void *ctx, const cl_slice_row *r, cl_error *err)
{
    slice_sink *k = ctx;
    return cl_sql_insert_slice(k->db, k->st, k->job, r->frame, r->target, r->slice, r->coord,
                               r->observable, r->n, r->value, err);
}

static int record_slices(cl_db *db, int64_t job, cl_slice_source rows, cl_error *err)
{
    slice_sink k = {.db = db, .job = job};
    int rc = cl_sql_prepare(db, CL_SQL_SLICE_DELETE, &k.st, "record slice statistics", err);
    if (rc) return rc;
    sqlite3_bind_int64(k.st, 1, job);
    rc = cl_sql_step_done(db, k.st, "record slice statistics", err);
    sqlite3_finalize(k.st);
    if (rc) return rc;
    if ((rc = cl_sql_prepare(db, CL_SQL_SLICE_INSERT, &k.st, "record slice statistics", err)) != 0)
        return rc;
    rc = rows.each(rows.src, record_slice, &k, err);
    sqlite3_finalize(k.st);
    return rc;
}

static int record_summary(cl_db *db, int64_t job, const cl_job_summary *s, cl_error *err)
{
    sqlite3_stmt *st;
    int rc = cl_sql_prepare(db, CL_SQL_SUMMARY_INSERT, &st, "record a summary", err);
    if (rc) return rc;
    cl_sql_bind_summary(st, job, s);
    rc = cl_sql_step_done(db, st, "record a summary", err);
    sqlite3_finalize(st);
    return rc;
}

int cl_jobs_finish(cl_db *db, cl_lease *l, const cl_job_progress *p, const char *result,
                   const char *digest, const cl_job_summary *s, cl_slice_source rows, cl_error *err)
{
    int rc = cl_db_begin(db, err);
    if (rc) return rc;
    rc = update_owned(
        db, l, "status = 'done', lease_owner = NULL, result = ?10, digest = ?11, finished = ?1", p,
        result, digest, err);
    if (!rc) rc = record_summary(db, l->id, s, err);
    if (!rc) rc = record_slices(db, l->id, rows, err);
    if (!rc) {
        char msg[300];
        snprintf(msg, sizeof msg, "done: %llu steps, %zu cells, t = %.4g h, digest %.16s",
                 (unsigned long long)p->step, p->cells, p->t, digest);
        rc = cl_jobs_event(db, l->id, "done", msg, err);
    }
    if (!rc) rc = cl_db_commit(db, err);
    if (rc) cl_db_rollback(db);
    return rc;
}

int cl_jobs_give_up(cl_db *db, const cl_lease *l, const char *status, const char *reason,
                    cl_error *err)
{
    int rc = cl_db_begin(db, err);
    if (rc) return rc;
    sqlite3_stmt *st;
    char iso[32];
    cl_db_now(iso);
    rc = cl_sql_prepare(db,
                        "UPDATE jobs SET status = ?1, error = ?2, lease_owner = NULL, "
                        "lease_expires = NULL, updated = ?3 WHERE id = ?4 AND lease_owner = ?5",
                        &st, "record why a job stopped", err);
    if (!rc) {
        sqlite3_bind_text(st, 1, status, -1, SQLITE_STATIC);
        sqlite3_bind_text(st, 2, reason, -1, SQLITE_STATIC);
        sqlite3_bind_text(st, 3, iso, -1, SQLITE_STATIC);
        sqlite3_bind_int64(st, 4, l->id);
        sqlite3_bind_text(st, 5, l->owner, -1, SQLITE_STATIC);
        rc = cl_sql_step_done(db, st, "record why a job stopped", err);
        sqlite3_finalize(st);
    }
    if (!rc) rc = cl_jobs_event(db, l->id, status, reason, err);
    if (!rc) rc = cl_db_commit(db, err);
    if (rc) cl_db_rollback(db);
    return rc;
}
