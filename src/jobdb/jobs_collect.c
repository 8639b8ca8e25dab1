/* jobs_collect.c: importing the outcome files that jobs run away from the
 * database (Slurm array tasks) leave in their run directories. */
#include "jobs_sql.h"
#include "outcome_check.h"
#include "../base/strbuf.h"
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

static cl_job_summary summary_of(const cl_outcome *o)
{
    return (cl_job_summary){
        .frames = o->frames,
        .k_g = o->k_g,
        .rho_rate = o->rho_rate,
        .gamma = o->gamma,
        .density_strain = o->density_strain,
        .k_g_paper = o->k_g_paper,
        .k_g_euler_lotka = o->k_g_euler_lotka,
        .cells = o->cells,
        .steps = o->steps,
        .rejected = o->rejected,
        .sim_time = o->sim_time,
        .wall_s = o->wall_s,
        .stability = o->stability,
        .max_overlap = o->max_overlap,
        .dt_min = o->dt_min,
        .dt_max = o->dt_max,
        .rho_rate_bulk = o->rho_rate_bulk,
        .rho_rate_paper = o->rho_rate_paper,
        .rho_rate_flux = o->rho_rate_flux,
        .cell_steps = o->cell_steps,
        .attempt_s = o->attempt_s,
        .peak_memory_mib = o->peak_memory_mib,
        .defect_check_failed = o->frames > 0 ? o->defect_check_failed : NAN,
    };
}

/* the statements of an import, prepared once and reused for every outcome of a collect */
typedef struct {
    sqlite3_stmt *up, *sum, *del, *ins, *ev;
} import_stmts;

static void import_finalize(import_stmts *s)
{
    sqlite3_stmt **v[] = {&s->up, &s->sum, &s->del, &s->ins, &s->ev};
    for (size_t k = 0; k < sizeof v / sizeof v[0]; k++) {
        sqlite3_finalize(*v[k]);
        *v[k] = NULL;
    }
}

static int import_prepare(cl_db *db, import_stmts *s, cl_error *err)
{
    /* the job is ours, not done and without this outcome (an outcome is never imported into a
       done job, nor twice) */
    const char *up =
        "UPDATE jobs SET status = ?1, digest = CASE WHEN ?1 = 'done' THEN ?2 ELSE digest END, "
        "result = CASE WHEN ?1 = 'done' THEN dir || '/result.h5' ELSE result END, error = ?3, step "
        "= ?4, sim_time = ?5, coverage = ?6, cells = ?7, wall_s = ?8, outcome_sha256 = ?9, updated "
        "= ?10, finished = CASE WHEN ?1 = 'done' THEN ?14 ELSE finished END, started = "
        "COALESCE(started, ?13), attempts = attempts + 1, lease_owner = NULL, lease_expires = NULL "
        "WHERE id = ?11 AND key = ?12 AND status != 'done' AND outcome_sha256 IS NOT ?9";
    const char *sql[] = {
        up, CL_SQL_SUMMARY_INSERT, CL_SQL_SLICE_DELETE, CL_SQL_SLICE_INSERT,
        "INSERT INTO events(job, time, kind, message) VALUES (?, ?, 'collected', ?)"};
    sqlite3_stmt **v[] = {&s->up, &s->sum, &s->del, &s->ins, &s->ev};
    for (size_t k = 0; k < sizeof v / sizeof v[0]; k++) {
        int rc = cl_sql_prepare(db, sql[k], v[k], "import an outcome", err);
        if (rc) {
            import_finalize(s);
            return rc;
        }
    }
    return 0;
}

/* the summary and slice rows of a done job's outcome (those of an earlier attempt replaced) */
static int import_done_rows(cl_db *db, import_stmts *s, int64_t id, const cl_outcome *o,
                            cl_error *err)
{
    cl_job_summary sum = summary_of(o);
    cl_sql_bind_summary(s->sum, id, &sum);
    int rc = cl_sql_step_done(db, s->sum, "record a summary", err);
    if (rc) return rc;
    sqlite3_bind_int64(s->del, 1, id);
    if ((rc = cl_sql_step_done(db, s->del, "record slice statistics", err)) != 0) return rc;
    for (size_t k = 0; k < o->nslices && !rc; k++) {
        const cl_outcome_slice *sl = &o->slices[k];
        rc = cl_sql_insert_slice(db, s->ins, id, sl->frame, sl->target, sl->slice, sl->coord,
                                 sl->observable, sl->n, sl->value, err);
    }
    return rc;
}

/* imports one outcome into job id, inside the caller's transaction; the job's start and
   finish are the run's own, as the outcome gives them */
static int import_one(cl_db *db, import_stmts *s, int64_t id, const cl_outcome *o, cl_error *err)
{
    char now[32], started[32], finished[32];
    cl_db_now(now);
    if (cl_db_iso_time(o->started, started)) snprintf(started, sizeof started, "%s", now);
    if (cl_db_iso_time(o->finished, finished)) snprintf(finished, sizeof finished, "%s", now);
    sqlite3_stmt *st = s->up;
    sqlite3_bind_text(st, 1, o->status, -1, SQLITE_STATIC);
    cl_sql_bind_text_or_null(st, 2, o->digest);
    cl_sql_bind_text_or_null(st, 3, o->error);
    sqlite3_bind_int64(st, 4, (sqlite3_int64)o->steps);
    sqlite3_bind_double(st, 5, o->sim_time);
    sqlite3_bind_double(st, 6, o->coverage);
    sqlite3_bind_int64(st, 7, (sqlite3_int64)o->cells);
    sqlite3_bind_double(st, 8, o->wall_s);
    sqlite3_bind_text(st, 9, o->sha256, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 10, now, -1, SQLITE_STATIC);
    sqlite3_bind_int64(st, 11, id);
    sqlite3_bind_text(st, 12, o->key, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 13, started, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 14, finished, -1, SQLITE_STATIC);
    int rc = cl_sql_step_done(db, st, "import an outcome", err);
    if (rc) return rc;
    if (sqlite3_changes(db->h) != 1)
        return cl_fail_at(
            err, CL_EINPUT, db->path, 0, 0,
            "job %.16s is done already, has this outcome already or is not the outcome's job",
            o->key);
    if (!strcmp(o->status, "done") && (rc = import_done_rows(db, s, id, o, err)) != 0) return rc;
    char msg[1400];
    snprintf(
        msg, sizeof msg,
        "outcome of Slurm task %s on %s imported: %s%s%s (%llu steps, digest %.16s, sha256 %.16s)",
        o->slurm_job, o->host, o->status, o->error[0] ? ": " : "", o->error,
        (unsigned long long)o->steps, o->digest[0] ? o->digest : "-", o->sha256);
    sqlite3_bind_int64(s->ev, 1, id);
    sqlite3_bind_text(s->ev, 2, now, -1, SQLITE_STATIC);
    sqlite3_bind_text(s->ev, 3, msg, -1, SQLITE_STATIC);
    return cl_sql_step_done(db, s->ev, "log an event", err);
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

/* the row at st (id, key, dir, the Slurm job or outcome checksum, status), appended to l */
static int push_job_row(sqlite3_stmt *st, cl_job_list *l, cl_error *err)
{
    int rc = cl_job_list_push(l, err);
    if (rc) return rc;
    cl_job_row *j = &l->v[l->n - 1];
    j->id = sqlite3_column_int64(st, 0);
    cl_sql_text(st, 1, j->key, sizeof j->key);
    j->dir = cl_sql_dup(st, 2);
    cl_sql_text(st, 3, j->slurm_job, sizeof j->slurm_job);
    cl_sql_text(st, 4, j->status, sizeof j->status);
    j->on_slurm = sqlite3_column_int(st, 5);
    j->leased = sqlite3_column_int(st, 6);
    return j->dir ? 0 : cl_fail(err, CL_ENOMEM, "out of memory listing jobs");
}

/* the job whose key starts with prefix (a run directory's name), appended to l */
static int job_by_prefix(cl_db *db, sqlite3_stmt *st, const char *prefix, cl_job_list *l,
                         int *found, cl_error *err)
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
    *found = 1;
    return push_job_row(st, l, err);
}

/* the candidates of colony collect: every unfinished job on Slurm; slurm_job holds the
   outcome checksum already imported, here */
static int list_all(cl_db *db, cl_job_list *l, cl_error *err)
{
    sqlite3_stmt *st;
    int rc = cl_sql_prepare(db,
                            "SELECT id, key, dir, COALESCE(outcome_sha256, ''), status, slurm_job "
                            "IS NOT NULL, status = "
                            "'running' AND lease_expires > ?3 FROM jobs "
                            "WHERE slurm_job IS NOT NULL AND status != 'done' ORDER BY id",
                            &st, "list jobs to collect", err);
    if (rc) return rc;
    sqlite3_bind_double(st, 3, cl_db_unix_now());
    int r;
    while ((r = sqlite3_step(st)) == SQLITE_ROW) {
        if ((rc = push_job_row(st, l, err)) != 0) break;
    }
    if (!rc && r != SQLITE_DONE) rc = cl_db_fail(db, r, "list jobs to collect", err);
    sqlite3_finalize(st);
    return rc;
}

/* the candidates of an implicit collection: the jobs named by the inbox's markers */
static int list_inbox(cl_db *db, const char *inbox, cl_job_list *l, cl_error *err)
{
    DIR *d = opendir(inbox);
    if (!d) return 0; /* nothing was ever submitted to Slurm here */
    sqlite3_stmt *st;
    int rc = cl_sql_prepare(db,
                            "SELECT id, key, dir, COALESCE(outcome_sha256, ''), status, slurm_job "
                            "IS NOT NULL, status = "
                            "'running' AND lease_expires > ?3 FROM jobs "
                            "WHERE key >= ?1 AND key < ?2 ORDER BY key LIMIT 1",
                            &st, "list jobs to collect", err);
    if (!rc) sqlite3_bind_double(st, 3, cl_db_unix_now());
    struct dirent *e;
    while (!rc && (e = readdir(d)) != NULL) {
        if (strlen(e->d_name) != 16 || strspn(e->d_name, "0123456789abcdef") != 16) continue;
        int found;
        rc = job_by_prefix(db, st, e->d_name, l, &found, err);
    }
    sqlite3_finalize(st);
    closedir(d);
    return rc;
}

/* Each file is read, checked and parsed in full before anything is written; the
   imports then share one transaction per COLLECT_BATCH outcomes (and their prepared
   statements), each inside a savepoint, so a failing import undoes only its own rows
   and stops the collection with the outcomes before it kept. A marker is removed only
   once its outcome's transaction is committed. */
enum { COLLECT_BATCH = 128 };

typedef struct {
    cl_db *db;
    const char *inbox;
    const cl_collect_checks *checks;
    FILE *report;
    cl_collect_counts *counts;
    import_stmts s;
    sqlite3_stmt *scene; /* a job's scene, for checks->rows; prepared at its first use */
    int in_tx, fail; /* fail: an import failed and was undone; the batch before it is kept */
    size_t batch, nmarkers;
    char *markers[COLLECT_BATCH];
} collection;

static void drop_markers(collection *c, int remove)
{
    for (size_t m = 0; m < c->nmarkers; m++) {
        if (remove) unlink(c->markers[m]);
        free(c->markers[m]);
    }
    c->nmarkers = 0;
}

/* ends the open transaction: committed (the outcomes imported and their markers
   removed) unless an error other than a failed import stopped it, then rolled back */
static void commit_batch(collection *c, int *rc, cl_error *err)
{
    int r = -1;
    if (!*rc || c->fail) {
        cl_error ce;
        cl_error_clear(&ce);
        r = cl_db_commit(c->db, *rc ? &ce : err);
        if (r && !*rc) *rc = r;
    }
    if (r) cl_db_rollback(c->db);
    else c->counts->imported += c->batch;
    drop_markers(c, r == 0);
    c->in_tx = 0;
    c->batch = 0;
}

/* imports o into job j inside the batch's transaction, in a savepoint of its own */
static int import_in_batch(collection *c, const cl_job_row *j, const cl_outcome *o, char **marker,
                           cl_error *err)
{
    int rc = 0;
    if (!c->in_tx && (rc = cl_db_begin(c->db, err)) == 0) c->in_tx = 1;
    if (!rc && !c->s.up) rc = import_prepare(c->db, &c->s, err);
    if (!rc) rc = cl_db_exec(c->db, "SAVEPOINT outcome", err);
    if (rc) return rc;
    if ((rc = import_one(c->db, &c->s, j->id, o, err)) != 0) {
        /* keep this error; the outcomes before it are still committed, unless this one's rows
           cannot be undone alone (then the whole batch is rolled back) */
        cl_error ue;
        c->fail = cl_db_exec(c->db, "ROLLBACK TO outcome; RELEASE outcome", &ue) == 0;
        return rc;
    }
    if ((rc = cl_db_exec(c->db, "RELEASE outcome", err)) != 0) return rc;
    c->batch++;
    if (*marker) {
        c->markers[c->nmarkers++] = *marker;
        *marker = NULL;
    }
    return 0;
}

/* a refused outcome: a line on the report and an event of the job (once per message), which
   colony status shows */
static void refuse(collection *c, const cl_job_row *j, const char *msg)
{
    if (c->report) fprintf(c->report, "colony collect: refused %s\n", msg);
    c->counts->refused++;
    sqlite3_stmt *st;
    cl_error e;
    if (cl_sql_prepare(c->db,
                       "INSERT INTO events(job, time, kind, message) SELECT ?1, ?2, 'refused', ?3 "
                       "WHERE NOT EXISTS (SELECT 1 FROM events WHERE job = ?1 AND kind = "
                       "'refused' AND message = ?3)",
                       &st, "record a refused outcome", &e))
        return;
    char now[32];
    cl_db_now(now);
    sqlite3_bind_int64(st, 1, j->id);
    sqlite3_bind_text(st, 2, now, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 3, msg, -1, SQLITE_STATIC);
    cl_sql_step_done(c->db, st, "record a refused outcome", &e);
    sqlite3_finalize(st);
}

static void refuse_error(collection *c, const cl_job_row *j, const cl_error *e)
{
    char buf[1400];
    cl_error_format(e, buf, sizeof buf);
    refuse(c, j, buf);
}

/* why an outcome is not this job's to take now: never given to Slurm, or running here */
static const char *not_owned(const cl_job_row *j)
{
    if (!j->on_slurm)
        return "the job was never given to Slurm (jobs.slurm_job is empty), so no task of "
               "colony's wrote this outcome";
    if (j->leased)
        return "the job is running under a live lease of a local worker (colony run), which "
               "owns its directory";
    return NULL;
}

/* o's frames and slice rows against the job's own scene (jobs.scene), where checks->rows is
   given and o has any (a failed outcome has none, whatever its scene) */
static int rows_fit_scene(collection *c, const cl_job_row *j, const cl_outcome *o, const char *path,
                          cl_error *e)
{
    if (!c->checks || !c->checks->rows || (o->frames == 0 && o->nslices == 0)) return 0;
    if (!c->scene && cl_sql_prepare(c->db, "SELECT scene FROM jobs WHERE id = ?", &c->scene,
                                    "read a job's scene", e))
        return e->code;
    sqlite3_bind_int64(c->scene, 1, j->id);
    int r = sqlite3_step(c->scene), rc;
    const char *scene = r == SQLITE_ROW ? (const char *)sqlite3_column_text(c->scene, 0) : NULL;
    if (r != SQLITE_ROW && r != SQLITE_DONE) rc = cl_db_fail(c->db, r, "read a job's scene", e);
    else if (!scene || !scene[0])
        rc = cl_fail_at(e, CL_EINPUT, c->db->path, 0, 0,
                        "the database is damaged: job %.16s (id %lld) has no scene to check %s "
                        "against",
                        j->key, (long long)j->id, path);
    else rc = c->checks->rows(scene, o, path, e);
    sqlite3_reset(c->scene);
    return rc;
}

/* a done outcome's result file: under the run directory (the one rule), a regular file, and
   holding the outcome's digest where checks->result is given; a refusal names the outcome
   file (at outcome) and the result file */
static int result_present(collection *c, const cl_job_row *j, const cl_outcome *o,
                          const char *outcome, cl_error *e)
{
    char *stored = cl_strdupf("%s/result.h5", j->dir), *path = NULL;
    if (!stored) return cl_fail(e, CL_ENOMEM, "out of memory collecting outcomes");
    int rc = cl_jobs_run_path(c->db, j->id, j->key, stored, 0, &path, e);
    free(stored);
    if (rc) return rc;
    struct stat sb;
    cl_error re;
    cl_error_clear(&re);
    if (stat(path, &sb) != 0 || !S_ISREG(sb.st_mode) || sb.st_size == 0)
        rc = cl_fail_at(&re, CL_EINPUT, path, 0, 0,
                        "the outcome says done, but the job's result file is not there");
    else if (c->checks && c->checks->result) rc = c->checks->result(path, o->digest, &re);
    free(path);
    if (rc == CL_ENOMEM) return cl_fail(e, CL_ENOMEM, "out of memory collecting outcomes");
    if (rc) {
        char why[1000];
        cl_error_format(&re, why, sizeof why);
        rc = cl_fail_at(e, CL_EINPUT, outcome, 0, 0, "refused: %s", why);
    }
    return rc;
}

/* one candidate: skipped, refused, already imported, or imported */
static int collect_job(collection *c, const cl_job_row *j, cl_error *err)
{
    cl_strbuf pb = {0}, mb = {0};
    cl_strbuf_addf(&pb, "%s/%s", j->dir, CL_OUTCOME_FILE);
    if (c->inbox) {
        const char *base = strrchr(j->dir, '/');
        cl_strbuf_addf(&mb, "%s/%s", c->inbox, base ? base + 1 : j->dir);
    }
    char *stored = cl_strbuf_take(&pb), *marker = c->inbox ? cl_strbuf_take(&mb) : NULL,
         *path = NULL;
    if (!stored || (c->inbox && !marker)) {
        free(stored);
        free(marker);
        return cl_fail(err, CL_ENOMEM, "out of memory collecting outcomes");
    }
    int rc = 0;
    struct stat sb;
    cl_outcome o;
    cl_error e;
    cl_error_clear(&e);
    /* the outcome file as the row names it, under runs/ with no link on the way */
    int bad = cl_jobs_run_path(c->db, j->id, j->key, stored, 0, &path, &e);
    free(stored);
    if (bad == CL_ENOMEM) rc = cl_fail(err, CL_ENOMEM, "out of memory collecting outcomes");
    else if (bad) refuse_error(c, j, &e);
    else if (!strcmp(j->status, "done")) {
        if (marker) unlink(marker);
        c->counts->unchanged++;
    } else if (stat(path, &sb) != 0) {
        c->counts->pending++;
    } else if (not_owned(j)) {
        cl_strbuf mb2 = {0};
        cl_strbuf_addf(&mb2, "%s: %s", path, not_owned(j));
        char *msg = cl_strbuf_take(&mb2);
        refuse(c, j, msg ? msg : "an outcome (out of memory)");
        free(msg);
        if (marker && !j->on_slurm) unlink(marker); /* collect (all) never looks there again */
    } else if (cl_outcome_read(path, &o, &e) != 0) {
        refuse_error(c, j, &e);
    } else {
        if (strcmp(o.key, j->key) != 0) {
            char msg[1400];
            snprintf(msg, sizeof msg,
                     "%s: the outcome of job %.16s, not of this directory's job %.16s", path, o.key,
                     j->key);
            refuse(c, j, msg);
        } else if (!strcmp(o.sha256, j->slurm_job)) {
            c->counts->unchanged++;
            if (marker) unlink(marker);
        } else if (cl_outcome_check(&o, path, &e) != 0 || rows_fit_scene(c, j, &o, path, &e) != 0 ||
                   (!strcmp(o.status, "done") && result_present(c, j, &o, path, &e) != 0)) {
            if (e.code == CL_ENOMEM) rc = cl_fail(err, CL_ENOMEM, "out of memory collecting");
            else if (e.code != CL_EINPUT) *err = e, rc = e.code; /* the database failed: stop */
            else refuse_error(c, j, &e);
        } else if ((rc = import_in_batch(c, j, &o, &marker, &e)) != 0 && c->fail == 1) {
            /* undone alone (a row the database refuses): this file is refused, the rest go on */
            rc = 0;
            c->fail = 0;
            refuse_error(c, j, &e);
        } else if (rc) *err = e;
        cl_outcome_free(&o);
    }
    free(path);
    free(marker);
    return rc;
}

int cl_jobs_collect(cl_db *db, const char *inbox, const cl_collect_checks *checks, FILE *report,
                    cl_collect_counts *counts, cl_error *err)
{
    memset(counts, 0, sizeof *counts);
    /* a larger page cache for the slice rows' index, and fewer WAL checkpoints (each one fsyncs) */
    int rc = cl_db_exec(db, "PRAGMA cache_size = -65536; PRAGMA wal_autocheckpoint = 16384", err);
    if (rc) return rc;
    /* the candidates first (no statement stays open across the imports' transactions) */
    cl_job_list l = {0};
    rc = inbox ? list_inbox(db, inbox, &l, err) : list_all(db, &l, err);
#ifdef __GLIBC__
    /* each outcome's buffers are freed before the next is read: keep the heap instead of
       handing it back to the kernel and faulting it in again (about a tenth of the CPU time) */
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
#endif
    collection c = {.db = db, .inbox = inbox, .checks = checks, .report = report, .counts = counts};
    for (size_t k = 0; k < l.n && !rc; k++) {
        rc = collect_job(&c, &l.v[k], err);
        if (c.in_tx && (c.batch == COLLECT_BATCH || rc)) commit_batch(&c, &rc, err);
    }
    if (c.in_tx) commit_batch(&c, &rc, err);
    import_finalize(&c.s);
    sqlite3_finalize(c.scene);
    drop_markers(&c, 0);
    cl_job_list_free(&l);
    return rc;
}
