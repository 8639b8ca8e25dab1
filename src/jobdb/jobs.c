/* jobs.c: job listings, the Slurm array tasks of jobs and the event log
 * (jobs.h), and the statement helpers every jobs*.c shares (jobs_sql.h). A
 * listing is in job id order (sweep by sweep when sweeps are named, a job
 * shared by two of them under the first) and is whole or empty: on any
 * failure it is freed. */
#include "jobs_sql.h"
#include <stdlib.h>
#include <string.h>

void cl_job_list_free(cl_job_list *l)
{
    for (size_t k = 0; k < l->n; k++) {
        free(l->v[k].dir);
        free(l->v[k].scene);
        free(l->v[k].error);
    }
    free(l->v);
    memset(l, 0, sizeof *l);
}

/* ---- what jobs*.c share (jobs_sql.h) ---- */

int cl_sql_prepare(cl_db *db, const char *sql, sqlite3_stmt **st, const char *what, cl_error *err)
{
    int rc = sqlite3_prepare_v2(db->h, sql, -1, st, NULL);
    if (rc == SQLITE_OK) return 0;
    *st = NULL;
    return cl_db_fail(db, rc, what, err);
}

const char *cl_sql_col_text(sqlite3_stmt *st, int col)
{
    const unsigned char *t = sqlite3_column_text(st, col);
    return t ? (const char *)t : "";
}

int cl_sql_each_row(cl_db *db, sqlite3_stmt *st, const char *sweep,
                    int (*read)(sqlite3_stmt *st, void *walk), void *walk, const char *what,
                    cl_error *err)
{
    if (sweep) sqlite3_bind_text(st, 1, sweep, -1, SQLITE_STATIC);
    else sqlite3_bind_null(st, 1);
    int r, rc = 0;
    while ((r = sqlite3_step(st)) == SQLITE_ROW)
        if ((rc = read(st, walk)) != 0) break;
    if (!rc && r != SQLITE_DONE) rc = cl_db_fail(db, r, what, err);
    sqlite3_finalize(st);
    return rc;
}

int cl_sql_step_done(cl_db *db, sqlite3_stmt *st, const char *what, cl_error *err)
{
    int r = sqlite3_step(st);
    sqlite3_reset(st);
    return r == SQLITE_DONE ? 0 : cl_db_fail(db, r, what, err);
}

void cl_sql_text(sqlite3_stmt *st, int col, char *out, size_t size)
{
    const unsigned char *t = sqlite3_column_text(st, col);
    snprintf(out, size, "%s", t ? (const char *)t : "");
}

char *cl_sql_dup(sqlite3_stmt *st, int col)
{
    const unsigned char *t = sqlite3_column_text(st, col);
    return strdup(t ? (const char *)t : "");
}

void cl_sql_bind_text_or_null(sqlite3_stmt *st, int k, const char *s)
{
    if (s && s[0]) sqlite3_bind_text(st, k, s, -1, SQLITE_STATIC);
    else sqlite3_bind_null(st, k);
}

void cl_sql_bind_num(sqlite3_stmt *st, int k, double v, int valid)
{
    if (valid) sqlite3_bind_double(st, k, v);
    else sqlite3_bind_null(st, k);
}

/* ---- job listings ---- */

/* the columns every job listing starts with: id, key, sweep, status, slurm_job, dir */
static void read_job_head(sqlite3_stmt *st, cl_job_row *j)
{
    j->id = sqlite3_column_int64(st, 0);
    cl_sql_text(st, 1, j->key, sizeof j->key);
    cl_sql_text(st, 2, j->sweep, sizeof j->sweep);
    cl_sql_text(st, 3, j->status, sizeof j->status);
    cl_sql_text(st, 4, j->slurm_job, sizeof j->slurm_job);
    j->dir = cl_sql_dup(st, 5);
}

int cl_job_list_push(cl_job_list *l, cl_error *err)
{
    if (l->n == l->cap) {
        size_t cap = l->cap ? 2 * l->cap : 256;
        cl_job_row *v = realloc(l->v, cap * sizeof *v);
        if (!v) return cl_fail(err, CL_ENOMEM, "out of memory listing jobs");
        l->v = v;
        l->cap = cap;
    }
    memset(&l->v[l->n], 0, sizeof l->v[l->n]);
    l->n++;
    return 0;
}

static int by_id_then_place(const void *pa, const void *pb)
{
    const int64_t *a = pa, *b = pb; /* pairs: id, place in the listing */
    if (a[0] != b[0]) return a[0] < b[0] ? -1 : 1;
    return a[1] < b[1] ? -1 : a[1] > b[1];
}

/* a job listed under more than one sweep kept only where it came first (under the first of the
   sweeps named that has it) */
static int drop_repeats(cl_job_list *l, cl_error *err)
{
    int64_t(*p)[2] = malloc((l->n ? l->n : 1) * sizeof *p);
    char *drop = calloc(l->n ? l->n : 1, 1);
    if (!p || !drop) {
        free(p);
        free(drop);
        return cl_fail(err, CL_ENOMEM, "out of memory listing jobs");
    }
    for (size_t k = 0; k < l->n; k++) p[k][0] = l->v[k].id, p[k][1] = (int64_t)k;
    qsort(p, l->n, sizeof *p, by_id_then_place);
    for (size_t k = 1; k < l->n; k++)
        if (p[k][0] == p[k - 1][0]) drop[p[k][1]] = 1;
    size_t n = 0;
    for (size_t k = 0; k < l->n; k++) {
        if (!drop[k]) {
            l->v[n++] = l->v[k];
            continue;
        }
        free(l->v[k].dir);
        free(l->v[k].scene);
        free(l->v[k].error);
    }
    l->n = n;
    free(p);
    free(drop);
    return 0;
}

int cl_jobs_unfinished(cl_db *db, const char *const *sweeps, int nsweeps, int with_scene,
                       cl_job_list *out, cl_error *err)
{
    memset(out, 0, sizeof *out);
    const char *q =
        "SELECT j.id, j.key, coalesce(?2, j.sweep), j.status, j.slurm_job, j.dir, CASE WHEN ?1 "
        "THEN j.scene END, s.ckpt_every_steps, s.ckpt_every_seconds FROM jobs j JOIN sweeps s ON "
        "s.name = coalesce(?2, j.sweep) WHERE j.status != 'done' AND (?2 IS NULL OR j.id IN "
        "(SELECT job FROM sweep_jobs WHERE sweep = ?2)) ORDER BY j.id";
    sqlite3_stmt *st;
    int rc = sqlite3_prepare_v2(db->h, q, -1, &st, NULL);
    if (rc != SQLITE_OK) return cl_db_fail(db, rc, "list the unfinished jobs", err);
    for (int s = 0; s < (nsweeps > 0 ? nsweeps : 1) && !rc; s++) {
        sqlite3_reset(st);
        sqlite3_bind_int(st, 1, with_scene);
        if (nsweeps > 0) sqlite3_bind_text(st, 2, sweeps[s], -1, SQLITE_STATIC);
        else sqlite3_bind_null(st, 2);
        int r;
        while ((r = sqlite3_step(st)) == SQLITE_ROW) {
            if ((rc = cl_job_list_push(out, err)) != 0) break;
            cl_job_row *j = &out->v[out->n - 1];
            read_job_head(st, j);
            j->scene = with_scene ? cl_sql_dup(st, 6) : NULL;
            j->ckpt_steps = (long)sqlite3_column_int64(st, 7);
            j->ckpt_seconds = sqlite3_column_double(st, 8);
            if (!j->dir || (with_scene && !j->scene)) {
                rc = cl_fail(err, CL_ENOMEM, "out of memory listing jobs");
                break;
            }
        }
        if (!rc && r != SQLITE_DONE) rc = cl_db_fail(db, r, "list the unfinished jobs", err);
    }
    sqlite3_finalize(st);
    if (!rc && nsweeps > 1) rc = drop_repeats(out, err);
    if (rc) cl_job_list_free(out);
    return rc;
}

int cl_jobs_on_slurm(cl_db *db, const char *sweep, cl_job_list *out, cl_error *err)
{
    memset(out, 0, sizeof *out);
    sqlite3_stmt *st;
    int rc = sqlite3_prepare_v2(
        db->h,
        "SELECT id, key, coalesce(?1, sweep), status, slurm_job, dir, COALESCE(error, '') FROM "
        "jobs WHERE slurm_job IS NOT NULL AND (?1 IS NULL OR id IN (SELECT job FROM sweep_jobs "
        "WHERE sweep = ?1)) ORDER BY id",
        -1, &st, NULL);
    if (rc != SQLITE_OK) return cl_db_fail(db, rc, "list the jobs given to Slurm", err);
    if (sweep) sqlite3_bind_text(st, 1, sweep, -1, SQLITE_STATIC);
    else sqlite3_bind_null(st, 1);
    int r;
    while ((r = sqlite3_step(st)) == SQLITE_ROW) {
        if ((rc = cl_job_list_push(out, err)) != 0) break;
        cl_job_row *j = &out->v[out->n - 1];
        read_job_head(st, j);
        j->error = cl_sql_dup(st, 6);
        if (!j->dir || !j->error) {
            rc = cl_fail(err, CL_ENOMEM, "out of memory listing jobs");
            break;
        }
    }
    if (!rc && r != SQLITE_DONE) rc = cl_db_fail(db, r, "list the jobs given to Slurm", err);
    sqlite3_finalize(st);
    if (rc) cl_job_list_free(out);
    return rc;
}

int cl_jobs_count_on_slurm(cl_db *db, const char *sweep, long *n, cl_error *err)
{
    *n = 0;
    sqlite3_stmt *st;
    int rc = sqlite3_prepare_v2(
        db->h,
        "SELECT count(*) FROM jobs WHERE slurm_job IS NOT NULL AND status != 'done' AND (?1 IS "
        "NULL OR id IN (SELECT job FROM sweep_jobs WHERE sweep = ?1))",
        -1, &st, NULL);
    if (rc != SQLITE_OK) return cl_db_fail(db, rc, "count the jobs on Slurm", err);
    if (sweep) sqlite3_bind_text(st, 1, sweep, -1, SQLITE_STATIC);
    else sqlite3_bind_null(st, 1);
    rc = sqlite3_step(st);
    if (rc == SQLITE_ROW) *n = (long)sqlite3_column_int64(st, 0);
    sqlite3_finalize(st);
    return rc == SQLITE_ROW ? 0 : cl_db_fail(db, rc, "count the jobs on Slurm", err);
}

int cl_jobs_set_slurm(cl_db *db, const int64_t *ids, const char *const *slurm_jobs, size_t n,
                      cl_error *err)
{
    int rc = cl_db_begin(db, err);
    if (rc) return rc;
    sqlite3_stmt *st;
    char now[32];
    cl_db_now(now);
    if ((rc =
             sqlite3_prepare_v2(db->h, "UPDATE jobs SET slurm_job = ?1, updated = ?2 WHERE id = ?3",
                                -1, &st, NULL)) != SQLITE_OK) {
        cl_db_rollback(db);
        return cl_db_fail(db, rc, "record the Slurm jobs", err);
    }
    for (size_t k = 0; k < n && !rc; k++) {
        sqlite3_reset(st);
        sqlite3_bind_text(st, 1, slurm_jobs[k], -1, SQLITE_STATIC);
        sqlite3_bind_text(st, 2, now, -1, SQLITE_STATIC);
        sqlite3_bind_int64(st, 3, ids[k]);
        int r = sqlite3_step(st);
        if (r != SQLITE_DONE) rc = cl_db_fail(db, r, "record the Slurm jobs", err);
        else if (sqlite3_changes(db->h) != 1)
            rc = cl_fail_at(err, CL_EINTERNAL, db->path, 0, 0,
                            "job %lld vanished while recording its Slurm job", (long long)ids[k]);
    }
    sqlite3_finalize(st);
    if (!rc) {
        char msg[200];
        snprintf(msg, sizeof msg, "%zu jobs given to Slurm (first %s)", n, n ? slurm_jobs[0] : "-");
        rc = cl_jobs_event(db, 0, "slurm-submitted", msg, err);
    }
    if (!rc) rc = cl_db_commit(db, err);
    if (rc) cl_db_rollback(db);
    return rc;
}

/* ---- the event log ---- */

int cl_jobs_event(cl_db *db, int64_t job, const char *kind, const char *message, cl_error *err)
{
    sqlite3_stmt *st;
    char now[32];
    cl_db_now(now);
    int rc = cl_sql_prepare(db, "INSERT INTO events(job, time, kind, message) VALUES (?, ?, ?, ?)",
                            &st, "log an event", err);
    if (rc) return rc;
    if (job > 0) sqlite3_bind_int64(st, 1, job);
    else sqlite3_bind_null(st, 1);
    sqlite3_bind_text(st, 2, now, -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(st, 3, kind, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 4, message ? message : "", -1, SQLITE_TRANSIENT);
    rc = cl_sql_step_done(db, st, "log an event", err);
    sqlite3_finalize(st);
    return rc;
}
