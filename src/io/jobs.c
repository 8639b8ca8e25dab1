#include "jobs.h"
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <dirent.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <sys/stat.h>
#include <unistd.h>

void cl_job_list_free(cl_job_list *l)
{
    for (size_t k = 0; k < l->n; k++) { free(l->v[k].dir); free(l->v[k].scene); free(l->v[k].error); }
    free(l->v);
    memset(l, 0, sizeof *l);
}

static void text_col(sqlite3_stmt *st, int col, char *out, size_t size)
{
    const unsigned char *t = sqlite3_column_text(st, col);
    snprintf(out, size, "%s", t ? (const char *)t : "");
}

static char *dup_col(sqlite3_stmt *st, int col)
{
    const unsigned char *t = sqlite3_column_text(st, col);
    return strdup(t ? (const char *)t : "");
}

/* the columns every job listing starts with: id, key, sweep, status, slurm_job, dir */
static void read_job_head(sqlite3_stmt *st, cl_job_row *j)
{
    j->id = sqlite3_column_int64(st, 0);
    text_col(st, 1, j->key, sizeof j->key);
    text_col(st, 2, j->sweep, sizeof j->sweep);
    text_col(st, 3, j->status, sizeof j->status);
    text_col(st, 4, j->slurm_job, sizeof j->slurm_job);
    j->dir = dup_col(st, 5);
}

static int push(cl_job_list *l, cl_error *err)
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

int cl_jobs_unfinished(cl_db *db, const char *const *sweeps, int nsweeps, int with_scene, cl_job_list *out, cl_error *err)
{
    memset(out, 0, sizeof *out);
    const char *q = "SELECT j.id, j.key, j.sweep, j.status, j.slurm_job, j.dir, CASE WHEN ?1 THEN j.scene END, s.ckpt_every_steps, s.ckpt_every_seconds "
                    "FROM jobs j JOIN sweeps s ON s.name = j.sweep WHERE j.status != 'done' AND (?2 IS NULL OR j.sweep = ?2) ORDER BY j.id";
    sqlite3_stmt *st;
    int rc = sqlite3_prepare_v2(db->h, q, -1, &st, NULL);
    if (rc != SQLITE_OK) return cl_db_fail(db, rc, "list the unfinished jobs", err);
    for (int s = 0; s < (nsweeps > 0 ? nsweeps : 1) && !rc; s++) {
        sqlite3_reset(st);
        sqlite3_bind_int(st, 1, with_scene);
        if (nsweeps > 0) sqlite3_bind_text(st, 2, sweeps[s], -1, SQLITE_STATIC); else sqlite3_bind_null(st, 2);
        int r;
        while ((r = sqlite3_step(st)) == SQLITE_ROW) {
            if ((rc = push(out, err)) != 0) break;
            cl_job_row *j = &out->v[out->n - 1];
            read_job_head(st, j);
            j->scene = with_scene ? dup_col(st, 6) : NULL;
            j->ckpt_steps = (long)sqlite3_column_int64(st, 7);
            j->ckpt_seconds = sqlite3_column_double(st, 8);
            if (!j->dir || (with_scene && !j->scene)) { rc = cl_fail(err, CL_ENOMEM, "out of memory listing jobs"); break; }
        }
        if (!rc && r != SQLITE_DONE) rc = cl_db_fail(db, r, "list the unfinished jobs", err);
    }
    sqlite3_finalize(st);
    if (rc) cl_job_list_free(out);
    return rc;
}

int cl_jobs_on_slurm(cl_db *db, const char *sweep, cl_job_list *out, cl_error *err)
{
    memset(out, 0, sizeof *out);
    sqlite3_stmt *st;
    int rc = sqlite3_prepare_v2(db->h, "SELECT id, key, sweep, status, slurm_job, dir, COALESCE(error, '') FROM jobs "
                                       "WHERE slurm_job IS NOT NULL AND (?1 IS NULL OR sweep = ?1) ORDER BY id", -1, &st, NULL);
    if (rc != SQLITE_OK) return cl_db_fail(db, rc, "list the jobs given to Slurm", err);
    if (sweep) sqlite3_bind_text(st, 1, sweep, -1, SQLITE_STATIC); else sqlite3_bind_null(st, 1);
    int r;
    while ((r = sqlite3_step(st)) == SQLITE_ROW) {
        if ((rc = push(out, err)) != 0) break;
        cl_job_row *j = &out->v[out->n - 1];
        read_job_head(st, j);
        j->error = dup_col(st, 6);
        if (!j->dir || !j->error) { rc = cl_fail(err, CL_ENOMEM, "out of memory listing jobs"); break; }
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
    int rc = sqlite3_prepare_v2(db->h, "SELECT count(*) FROM jobs WHERE slurm_job IS NOT NULL AND status != 'done' AND (?1 IS NULL OR sweep = ?1)", -1, &st, NULL);
    if (rc != SQLITE_OK) return cl_db_fail(db, rc, "count the jobs on Slurm", err);
    if (sweep) sqlite3_bind_text(st, 1, sweep, -1, SQLITE_STATIC); else sqlite3_bind_null(st, 1);
    rc = sqlite3_step(st);
    if (rc == SQLITE_ROW) *n = (long)sqlite3_column_int64(st, 0);
    sqlite3_finalize(st);
    return rc == SQLITE_ROW ? 0 : cl_db_fail(db, rc, "count the jobs on Slurm", err);
}

int cl_jobs_set_slurm(cl_db *db, const int64_t *ids, const char *const *slurm_jobs, size_t n, cl_error *err)
{
    int rc = cl_db_begin(db, err);
    if (rc) return rc;
    sqlite3_stmt *st;
    char now[32];
    cl_db_now(now);
    if ((rc = sqlite3_prepare_v2(db->h, "UPDATE jobs SET slurm_job = ?1, updated = ?2 WHERE id = ?3", -1, &st, NULL)) != SQLITE_OK) {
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
        else if (sqlite3_changes(db->h) != 1) rc = cl_fail_at(err, CL_EINTERNAL, db->path, 0, 0, "job %lld vanished while recording its Slurm job", (long long)ids[k]);
    }
    sqlite3_finalize(st);
    if (!rc) {
        char msg[200];
        snprintf(msg, sizeof msg, "%zu jobs given to Slurm (first %s)", n, n ? slurm_jobs[0] : "-");
        rc = cl_db_event(db, 0, "slurm-submitted", msg, err);
    }
    if (!rc) rc = cl_db_commit(db, err);
    if (rc) cl_db_rollback(db);
    return rc;
}

static void bind_num(sqlite3_stmt *st, int k, double v, int valid)
{
    if (valid) sqlite3_bind_double(st, k, v); else sqlite3_bind_null(st, k);
}

/* the statements of an import, prepared once and reused for every outcome of a collect */
typedef struct {
    sqlite3_stmt *up, *sum, *del, *ins, *ev;
} import_stmts;

static void import_finalize(import_stmts *s)
{
    sqlite3_stmt **v[] = {&s->up, &s->sum, &s->del, &s->ins, &s->ev};
    for (size_t k = 0; k < sizeof v / sizeof v[0]; k++) { sqlite3_finalize(*v[k]); *v[k] = NULL; }
}

static int import_prepare(cl_db *db, import_stmts *s, cl_error *err)
{
    /* the job is ours, not done and without this outcome (an outcome is never imported into a done job, nor twice) */
    const char *up = "UPDATE jobs SET status = ?1, digest = CASE WHEN ?1 = 'done' THEN ?2 ELSE digest END, "
                     "result = CASE WHEN ?1 = 'done' THEN dir || '/result.h5' ELSE result END, error = ?3, "
                     "step = ?4, sim_time = ?5, coverage = ?6, cells = ?7, wall_s = ?8, outcome_sha256 = ?9, updated = ?10, "
                     "finished = CASE WHEN ?1 = 'done' THEN ?10 ELSE finished END, started = COALESCE(started, ?10), "
                     "attempts = attempts + 1, lease_owner = NULL, lease_expires = NULL "
                     "WHERE id = ?11 AND key = ?12 AND status != 'done' AND outcome_sha256 IS NOT ?9";
    const char *sum = "INSERT OR REPLACE INTO summaries(job, k_g, rho_rate, gamma, density_strain, k_g_paper, k_g_euler_lotka, cells, sim_time, steps, wall_s, "
                      "stability, max_overlap, dt_min, dt_max, rejected, rho_rate_bulk, rho_rate_paper, rho_rate_flux) "
                      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)";
    const char *sql[] = {up, sum, "DELETE FROM slice_stats WHERE job = ?",
                         "INSERT INTO slice_stats(job, frame, target, slice, coord, observable, n, value) VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                         "INSERT INTO events(job, time, kind, message) VALUES (?, ?, 'collected', ?)"};
    sqlite3_stmt **v[] = {&s->up, &s->sum, &s->del, &s->ins, &s->ev};
    for (size_t k = 0; k < sizeof v / sizeof v[0]; k++) {
        int rc = sqlite3_prepare_v2(db->h, sql[k], -1, v[k], NULL);
        if (rc != SQLITE_OK) { *v[k] = NULL; import_finalize(s); return cl_db_fail(db, rc, "import an outcome", err); }
    }
    return 0;
}

/* one prepared statement, bound and stepped to completion, then reset for its next use */
static int step1(cl_db *db, sqlite3_stmt *st, const char *what, cl_error *err)
{
    int r = sqlite3_step(st);
    sqlite3_reset(st);
    return r == SQLITE_DONE ? 0 : cl_db_fail(db, r, what, err);
}

/* imports one outcome into job id, inside the caller's transaction */
static int import_one(cl_db *db, import_stmts *s, int64_t id, const cl_outcome *o, cl_error *err)
{
    char now[32];
    cl_db_now(now);
    sqlite3_stmt *st = s->up;
    sqlite3_bind_text(st, 1, o->status, -1, SQLITE_STATIC);
    if (o->digest[0]) sqlite3_bind_text(st, 2, o->digest, -1, SQLITE_STATIC); else sqlite3_bind_null(st, 2);
    if (o->error[0]) sqlite3_bind_text(st, 3, o->error, -1, SQLITE_STATIC); else sqlite3_bind_null(st, 3);
    sqlite3_bind_int64(st, 4, (sqlite3_int64)o->steps);
    sqlite3_bind_double(st, 5, o->sim_time);
    sqlite3_bind_double(st, 6, o->coverage);
    sqlite3_bind_int64(st, 7, (sqlite3_int64)o->cells);
    sqlite3_bind_double(st, 8, o->wall_s);
    sqlite3_bind_text(st, 9, o->sha256, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 10, now, -1, SQLITE_STATIC);
    sqlite3_bind_int64(st, 11, id);
    sqlite3_bind_text(st, 12, o->key, -1, SQLITE_STATIC);
    int rc = step1(db, st, "import an outcome", err);
    if (rc) return rc;
    if (sqlite3_changes(db->h) != 1) return cl_fail_at(err, CL_EINPUT, db->path, 0, 0, "job %.16s is done already, has this outcome already or is not the outcome's job", o->key);
    if (!strcmp(o->status, "done")) {
        st = s->sum;
        sqlite3_bind_int64(st, 1, id);
        double v[6] = {o->k_g, o->rho_rate, o->gamma, o->density_strain, o->k_g_paper, o->k_g_euler_lotka};
        for (int k = 0; k < 6; k++) bind_num(st, 2 + k, v[k], o->frames > 0);
        sqlite3_bind_int64(st, 8, (sqlite3_int64)o->cells);
        sqlite3_bind_double(st, 9, o->sim_time);
        sqlite3_bind_int64(st, 10, (sqlite3_int64)o->steps);
        sqlite3_bind_double(st, 11, o->wall_s);
        sqlite3_bind_double(st, 12, o->stability);
        sqlite3_bind_double(st, 13, o->max_overlap);
        sqlite3_bind_double(st, 14, o->dt_min);
        sqlite3_bind_double(st, 15, o->dt_max);
        sqlite3_bind_int64(st, 16, (sqlite3_int64)o->rejected);
        double r3[3] = {o->rho_rate_bulk, o->rho_rate_paper, o->rho_rate_flux}; /* flux: NULL off a sphere */
        for (int k = 0; k < 3; k++) bind_num(st, 17 + k, r3[k], o->frames > 0 && isfinite(r3[k]));
        if ((rc = step1(db, st, "record a summary", err)) != 0) return rc;
        sqlite3_bind_int64(s->del, 1, id);
        if ((rc = step1(db, s->del, "record slice statistics", err)) != 0) return rc;
        st = s->ins;
        for (size_t k = 0; k < o->nslices && !rc; k++) {
            const cl_outcome_slice *sl = &o->slices[k];
            sqlite3_bind_int64(st, 1, id);
            sqlite3_bind_int(st, 2, sl->frame);
            sqlite3_bind_double(st, 3, sl->target);
            sqlite3_bind_int64(st, 4, sl->slice);
            sqlite3_bind_double(st, 5, sl->coord);
            sqlite3_bind_text(st, 6, sl->observable, -1, SQLITE_STATIC);
            sqlite3_bind_double(st, 7, sl->n);
            sqlite3_bind_double(st, 8, sl->value);
            rc = step1(db, st, "record slice statistics", err);
        }
        if (rc) return rc;
    }
    char msg[1400];
    snprintf(msg, sizeof msg, "outcome of Slurm task %s on %s imported: %s%s%s (%llu steps, digest %.16s, sha256 %.16s)", o->slurm_job, o->host, o->status,
             o->error[0] ? ": " : "", o->error, (unsigned long long)o->steps, o->digest[0] ? o->digest : "-", o->sha256);
    sqlite3_bind_int64(s->ev, 1, id);
    sqlite3_bind_text(s->ev, 2, now, -1, SQLITE_STATIC);
    sqlite3_bind_text(s->ev, 3, msg, -1, SQLITE_STATIC);
    return step1(db, s->ev, "log an event", err);
}

int cl_jobs_import_outcome(cl_db *db, int64_t id, const cl_outcome *o, cl_error *err)
{
    import_stmts s = {0};
    int rc = cl_db_begin(db, err);
    if (rc) return rc;
    if ((rc = import_prepare(db, &s, err)) == 0) rc = import_one(db, &s, id, o, err);
    import_finalize(&s);
    if (!rc) rc = cl_db_commit(db, err);
    if (rc) cl_db_rollback(db);
    return rc;
}

/* the job whose key starts with prefix (a run directory's name), appended to l */
static int job_by_prefix(cl_db *db, sqlite3_stmt *st, const char *prefix, cl_job_list *l, int *found, cl_error *err)
{
    *found = 0;
    char hi[40];
    snprintf(hi, sizeof hi, "%sg", prefix);
    sqlite3_reset(st);
    sqlite3_bind_text(st, 1, prefix, -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(st, 2, hi, -1, SQLITE_TRANSIENT);
    int r = sqlite3_step(st);
    if (r == SQLITE_DONE) return 0;
    if (r != SQLITE_ROW) return cl_db_fail(db, r, "look up a job", err);
    int rc = push(l, err);
    if (rc) return rc;
    cl_job_row *j = &l->v[l->n - 1];
    j->id = sqlite3_column_int64(st, 0);
    text_col(st, 1, j->key, sizeof j->key);
    j->dir = dup_col(st, 2);
    text_col(st, 3, j->slurm_job, sizeof j->slurm_job);
    text_col(st, 4, j->status, sizeof j->status);
    *found = 1;
    return j->dir ? 0 : cl_fail(err, CL_ENOMEM, "out of memory listing jobs");
}

/* ends collect's open transaction: committed (the outcomes imported and their markers
   removed) unless an error other than a failed import stopped it, then rolled back */
static void commit_batch(cl_db *db, int *in_tx, size_t *batch, char (*markers)[2200], size_t *nmarkers, cl_collect_counts *counts, int *rc, int fail,
                         cl_error *err)
{
    int c = -1;
    if (!*rc || fail) {
        cl_error ce;
        cl_error_clear(&ce);
        c = cl_db_commit(db, *rc ? &ce : err);
        if (c && !*rc) *rc = c;
    }
    if (c) cl_db_rollback(db);
    else {
        counts->imported += *batch;
        for (size_t m = 0; m < *nmarkers; m++) unlink(markers[m]);
    }
    *in_tx = 0;
    *batch = *nmarkers = 0;
}

int cl_jobs_collect(cl_db *db, const char *inbox, FILE *report, cl_collect_counts *counts, cl_error *err)
{
    memset(counts, 0, sizeof *counts);
    /* a larger page cache for the slice rows' index, and fewer WAL checkpoints (each one fsyncs) */
    int rc = cl_db_exec(db, "PRAGMA cache_size = -65536; PRAGMA wal_autocheckpoint = 16384", err);
    if (rc) return rc;
    /* the candidates first (no statement stays open across the imports' transactions);
       slurm_job holds the outcome checksum already imported, here */
    cl_job_list l = {0};
    sqlite3_stmt *st;
    int r;
    if (!inbox) {
        rc = sqlite3_prepare_v2(db->h, "SELECT id, key, dir, COALESCE(outcome_sha256, ''), status FROM jobs WHERE slurm_job IS NOT NULL AND status != 'done' ORDER BY id", -1, &st, NULL);
        if (rc != SQLITE_OK) return cl_db_fail(db, rc, "list jobs to collect", err);
        while ((r = sqlite3_step(st)) == SQLITE_ROW) {
            if ((rc = push(&l, err)) != 0) break;
            cl_job_row *j = &l.v[l.n - 1];
            j->id = sqlite3_column_int64(st, 0);
            text_col(st, 1, j->key, sizeof j->key);
            j->dir = dup_col(st, 2);
            text_col(st, 3, j->slurm_job, sizeof j->slurm_job);
            text_col(st, 4, j->status, sizeof j->status);
            if (!j->dir) { rc = cl_fail(err, CL_ENOMEM, "out of memory listing jobs"); break; }
        }
        if (!rc && r != SQLITE_DONE) rc = cl_db_fail(db, r, "list jobs to collect", err);
        sqlite3_finalize(st);
    } else {
        DIR *d = opendir(inbox);
        if (!d) return 0; /* nothing was ever submitted to Slurm here */
        rc = sqlite3_prepare_v2(db->h, "SELECT id, key, dir, COALESCE(outcome_sha256, ''), status FROM jobs WHERE key >= ?1 AND key < ?2 ORDER BY key LIMIT 1", -1, &st, NULL);
        if (rc != SQLITE_OK) { closedir(d); return cl_db_fail(db, rc, "list jobs to collect", err); }
        struct dirent *e;
        while (!rc && (e = readdir(d)) != NULL) {
            if (strlen(e->d_name) != 16 || strspn(e->d_name, "0123456789abcdef") != 16) continue;
            int found;
            rc = job_by_prefix(db, st, e->d_name, &l, &found, err);
        }
        sqlite3_finalize(st);
        closedir(d);
    }
    /* Each file is read, checked and parsed in full before anything is written; the
       imports then share one transaction per COLLECT_BATCH outcomes (and their prepared
       statements), each inside a savepoint, so a failing import undoes only its own rows
       and stops the collection with the outcomes before it kept. A marker is removed only
       once its outcome's transaction is committed. */
    enum { COLLECT_BATCH = 128 };
#ifdef __GLIBC__
    /* each outcome's buffers are freed before the next is read: keep the heap instead of
       handing it back to the kernel and faulting it in again (about a tenth of the CPU time) */
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
#endif
    import_stmts s = {0};
    int in_tx = 0, fail = 0;
    size_t batch = 0, nmarkers = 0;
    char (*markers)[2200] = inbox ? malloc(COLLECT_BATCH * sizeof *markers) : NULL;
    if (inbox && !markers) rc = cl_fail(err, CL_ENOMEM, "out of memory collecting outcomes");
    for (size_t k = 0; k < l.n && !rc; k++) {
        cl_job_row *j = &l.v[k];
        char path[2200], marker[2200] = "";
        snprintf(path, sizeof path, "%s/%s", j->dir, CL_OUTCOME_FILE);
        if (inbox) {
            const char *base = strrchr(j->dir, '/');
            snprintf(marker, sizeof marker, "%s/%s", inbox, base ? base + 1 : j->dir);
        }
        if (!strcmp(j->status, "done")) { if (marker[0]) unlink(marker); counts->unchanged++; continue; }
        struct stat sb;
        if (stat(path, &sb) != 0) { counts->pending++; continue; }
        cl_outcome o;
        cl_error e;
        cl_error_clear(&e);
        if (cl_outcome_read(path, &o, &e) != 0) {
            char buf[1400];
            cl_error_format(&e, buf, sizeof buf);
            if (report) fprintf(report, "colony collect: refused %s\n", buf);
            counts->refused++;
            continue;
        }
        if (strcmp(o.key, j->key) != 0) {
            if (report) fprintf(report, "colony collect: refused %s: the outcome of job %.16s, not of this directory's job %.16s\n", path, o.key, j->key);
            counts->refused++;
        } else if (!strcmp(o.sha256, j->slurm_job)) {
            counts->unchanged++;
            if (marker[0]) unlink(marker);
        } else {
            if (!in_tx && (rc = cl_db_begin(db, err)) == 0) in_tx = 1;
            if (!rc && !s.up) rc = import_prepare(db, &s, err);
            if (!rc) rc = cl_db_exec(db, "SAVEPOINT outcome", err);
            if (!rc) {
                if ((rc = import_one(db, &s, j->id, &o, err)) != 0) {
                    fail = 1; /* keep this error; the outcomes before it are still committed */
                    sqlite3_exec(db->h, "ROLLBACK TO outcome; RELEASE outcome", NULL, NULL, NULL);
                } else if ((rc = cl_db_exec(db, "RELEASE outcome", err)) == 0) {
                    batch++;
                    if (marker[0]) snprintf(markers[nmarkers++], sizeof markers[0], "%s", marker);
                }
            }
        }
        cl_outcome_free(&o);
        if (in_tx && (batch == COLLECT_BATCH || rc)) commit_batch(db, &in_tx, &batch, markers, &nmarkers, counts, &rc, fail, err);
    }
    if (in_tx) commit_batch(db, &in_tx, &batch, markers, &nmarkers, counts, &rc, fail, err);
    import_finalize(&s);
    free(markers);
    cl_job_list_free(&l);
    return rc;
}
