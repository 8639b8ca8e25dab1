#include "worker.h"
#include "../io/db.h"
#include "../io/result_h5.h"
#include "../io/result_read.h"
#include "../io/scene_yaml.h"
#include "run_scene.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef struct {
    int64_t id;
    char key[65], sweep[128], dir[2048], ckpt[2200], ckpt_sha[65], prev_sha[65];
    char *scene;
    long ckpt_steps;
    double ckpt_seconds, wall_before;
} claimed;

typedef struct {
    cl_db *db;
    const cl_worker_opts *o;
    const claimed *job;
    char owner[300];
    int lease_lost;
} run_ctx;

static void text_col(sqlite3_stmt *st, int col, char *out, size_t size)
{
    const unsigned char *t = sqlite3_column_text(st, col);
    snprintf(out, size, "%s", t ? (const char *)t : "");
}

/* Claims one job in one statement; 0 with job->id = 0 when none is left. */
static int claim(cl_db *db, const cl_worker_opts *o, const char *owner, claimed *job, cl_error *err)
{
    memset(job, 0, sizeof *job);
    double now = cl_db_unix_now();
    char iso[32];
    cl_db_now(iso);
    const char *sql =
        "UPDATE jobs SET status = 'running', attempts = attempts + 1, lease_owner = ?1, lease_expires = ?2, "
        "started = COALESCE(started, ?3), updated = ?3, error = NULL "
        "WHERE id = (SELECT id FROM jobs WHERE (status IN ('pending', 'interrupted') OR (status = 'running' AND lease_expires < ?4) "
        "OR (?5 AND status = 'failed')) AND (?6 IS NULL OR sweep = ?6) ORDER BY id LIMIT 1) "
        "RETURNING id, key, sweep, dir, checkpoint, checkpoint_sha256, checkpoint_prev_sha256, scene, COALESCE(wall_s, 0), "
        "(SELECT ckpt_every_steps FROM sweeps WHERE name = jobs.sweep), (SELECT ckpt_every_seconds FROM sweeps WHERE name = jobs.sweep), attempts";
    int rc = cl_db_begin(db, err);
    if (rc) return rc;
    sqlite3_stmt *st;
    if ((rc = sqlite3_prepare_v2(db->h, sql, -1, &st, NULL)) != SQLITE_OK) { cl_db_rollback(db); return cl_db_fail(db, rc, "claim a job", err); }
    sqlite3_bind_text(st, 1, owner, -1, SQLITE_STATIC);
    sqlite3_bind_double(st, 2, now + o->lease_s);
    sqlite3_bind_text(st, 3, iso, -1, SQLITE_STATIC);
    sqlite3_bind_double(st, 4, now);
    sqlite3_bind_int(st, 5, o->retry_failed);
    if (o->sweep) sqlite3_bind_text(st, 6, o->sweep, -1, SQLITE_STATIC); else sqlite3_bind_null(st, 6);
    rc = sqlite3_step(st);
    int attempts = 0;
    if (rc == SQLITE_ROW) {
        job->id = sqlite3_column_int64(st, 0);
        text_col(st, 1, job->key, sizeof job->key);
        text_col(st, 2, job->sweep, sizeof job->sweep);
        text_col(st, 3, job->dir, sizeof job->dir);
        text_col(st, 4, job->ckpt, sizeof job->ckpt);
        text_col(st, 5, job->ckpt_sha, sizeof job->ckpt_sha);
        text_col(st, 6, job->prev_sha, sizeof job->prev_sha);
        const unsigned char *sc = sqlite3_column_text(st, 7);
        job->scene = strdup(sc ? (const char *)sc : "");
        job->wall_before = sqlite3_column_double(st, 8);
        job->ckpt_steps = (long)sqlite3_column_int64(st, 9);
        job->ckpt_seconds = sqlite3_column_double(st, 10);
        attempts = sqlite3_column_int(st, 11);
        rc = sqlite3_step(st);
    }
    sqlite3_finalize(st);
    if (rc != SQLITE_DONE) { cl_db_rollback(db); free(job->scene); job->id = 0; return cl_db_fail(db, rc, "claim a job", err); }
    if (job->id) {
        char msg[400];
        snprintf(msg, sizeof msg, "claimed by %s (attempt %d)", owner, attempts);
        if ((rc = cl_db_event(db, job->id, "claimed", msg, err)) != 0) { cl_db_rollback(db); free(job->scene); job->id = 0; return rc; }
    }
    return cl_db_commit(db, err);
}

/* An UPDATE of the job's row, only while this worker holds its lease. */
static int update_owned(run_ctx *c, const char *sql_set, const cl_run_progress *p, const char *s1, const char *s2, cl_error *err)
{
    char sql[1024];
    snprintf(sql, sizeof sql, "UPDATE jobs SET %s, updated = ?1, lease_expires = ?2, step = ?3, sim_time = ?4, coverage = ?5, cells = ?6, wall_s = ?7 "
                              "WHERE id = ?8 AND lease_owner = ?9 AND status = 'running'", sql_set);
    sqlite3_stmt *st;
    int rc = sqlite3_prepare_v2(c->db->h, sql, -1, &st, NULL);
    if (rc != SQLITE_OK) return cl_db_fail(c->db, rc, "update a job", err);
    char iso[32];
    cl_db_now(iso);
    sqlite3_bind_text(st, 1, iso, -1, SQLITE_TRANSIENT);
    sqlite3_bind_double(st, 2, cl_db_unix_now() + c->o->lease_s);
    sqlite3_bind_int64(st, 3, (sqlite3_int64)p->step);
    sqlite3_bind_double(st, 4, p->t);
    sqlite3_bind_double(st, 5, p->coverage);
    sqlite3_bind_int64(st, 6, (sqlite3_int64)p->cells);
    sqlite3_bind_double(st, 7, c->job->wall_before + p->wall_s);
    sqlite3_bind_int64(st, 8, c->job->id);
    sqlite3_bind_text(st, 9, c->owner, -1, SQLITE_STATIC);
    if (s1) sqlite3_bind_text(st, 10, s1, -1, SQLITE_TRANSIENT);
    if (s2) sqlite3_bind_text(st, 11, s2, -1, SQLITE_TRANSIENT);
    rc = sqlite3_step(st);
    sqlite3_finalize(st);
    if (rc != SQLITE_DONE) return cl_db_fail(c->db, rc, "update a job", err);
    if (sqlite3_changes(c->db->h) == 0) {
        c->lease_lost = 1;
        return cl_fail(err, CL_EINTR, "lost the lease on job %.16s (another worker took it over)", c->job->key);
    }
    return 0;
}

static int on_heartbeat(void *ctx, const cl_run_progress *p, cl_error *err)
{
    return update_owned(ctx, "lease_owner = lease_owner", p, NULL, NULL, err);
}

static int on_checkpoint(void *ctx, const char *path, const char *sha, const cl_run_progress *p, cl_error *err)
{
    run_ctx *c = ctx;
    int rc = cl_db_begin(c->db, err);
    if (rc) return rc;
    /* the previous checksum is whatever was current: the file kept as .prev */
    rc = update_owned(c, "checkpoint_prev_sha256 = checkpoint_sha256, checkpoint = ?10, checkpoint_sha256 = ?11", p, path, sha, err);
    if (!rc) {
        char msg[200];
        snprintf(msg, sizeof msg, "checkpoint at step %llu (t = %.4g h), sha256 %.16s", (unsigned long long)p->step, p->t, sha);
        rc = cl_db_event(c->db, c->job->id, "checkpoint", msg, err);
    }
    if (!rc) rc = cl_db_commit(c->db, err);
    if (rc) cl_db_rollback(c->db);
    return rc;
}

/* The newest checkpoint file whose checksum the database knows, or none. */
static int choose_checkpoint(cl_db *db, const claimed *job, char *out, size_t size, cl_error *err)
{
    out[0] = 0;
    if (!job->ckpt[0]) return 0;
    char prev[2300];
    snprintf(prev, sizeof prev, "%s.prev", job->ckpt);
    const char *files[2] = {job->ckpt, prev};
    char why[600] = "";
    for (int k = 0; k < 2; k++) {
        char sha[65];
        cl_error e;
        if (access(files[k], F_OK) != 0) { snprintf(why + strlen(why), sizeof why - strlen(why), "%s is missing; ", files[k]); continue; }
        if (cl_file_sha256(files[k], sha, &e) != 0) { snprintf(why + strlen(why), sizeof why - strlen(why), "%s unreadable; ", files[k]); continue; }
        if ((job->ckpt_sha[0] && !strcmp(sha, job->ckpt_sha)) || (job->prev_sha[0] && !strcmp(sha, job->prev_sha))) {
            snprintf(out, size, "%s", files[k]);
            if (k == 1 || why[0]) {
                char msg[1000];
                snprintf(msg, sizeof msg, "%sresuming from %s", why, files[k]);
                return cl_db_event(db, job->id, "checkpoint-fallback", msg, err);
            }
            return 0;
        }
        snprintf(why + strlen(why), sizeof why - strlen(why), "%s fails its checksum (truncated or corrupted); ", files[k]);
    }
    char msg[1000];
    snprintf(msg, sizeof msg, "%sstarting again from the beginning", why);
    return cl_db_event(db, job->id, "checkpoint-lost", msg, err);
}

/* Per-slice statistics of every frame, from the result file. */
typedef struct { cl_db *db; sqlite3_stmt *st; int64_t job; } slice_sink;

static int record_slice(void *ctx, const cl_slice_row *r, cl_error *err)
{
    slice_sink *k = ctx;
    sqlite3_stmt *st = k->st;
    sqlite3_reset(st);
    sqlite3_bind_int64(st, 1, k->job);
    sqlite3_bind_int(st, 2, r->frame);
    sqlite3_bind_double(st, 3, r->target);
    sqlite3_bind_int64(st, 4, (sqlite3_int64)r->slice);
    sqlite3_bind_double(st, 5, r->coord);
    sqlite3_bind_text(st, 6, r->observable, -1, SQLITE_STATIC);
    sqlite3_bind_double(st, 7, r->n);
    sqlite3_bind_double(st, 8, r->value);
    return sqlite3_step(st) == SQLITE_DONE ? 0 : cl_db_fail(k->db, sqlite3_errcode(k->db->h), "record slice statistics", err);
}

static int record_slices(cl_db *db, int64_t job, const char *result, cl_error *err)
{
    slice_sink k = {.db = db, .job = job};
    int rc = sqlite3_prepare_v2(db->h, "INSERT INTO slice_stats(job, frame, target, slice, coord, observable, n, value) VALUES (?, ?, ?, ?, ?, ?, ?, ?)", -1, &k.st, NULL);
    if (rc != SQLITE_OK) return cl_db_fail(db, rc, "record slice statistics", err);
    rc = cl_result_slice_rows(result, record_slice, &k, err);
    sqlite3_finalize(k.st);
    return rc;
}

static int finish(run_ctx *c, const cl_run_summary *sum, cl_error *err)
{
    cl_db *db = c->db;
    int rc = cl_db_begin(db, err);
    if (rc) return rc;
    cl_run_progress p = {sum->steps, sum->t, sum->coverage, sum->wall_s, sum->cells};
    rc = update_owned(c, "status = 'done', lease_owner = NULL, result = ?10, digest = ?11, finished = ?1", &p, sum->result, sum->digest, err);
    sqlite3_stmt *st = NULL;
    if (!rc) rc = sqlite3_prepare_v2(db->h, "INSERT OR REPLACE INTO summaries(job, k_g, rho_rate, gamma, density_strain, k_g_paper, k_g_euler_lotka, cells, sim_time, steps, wall_s, "
                                            "stability, max_overlap, dt_min, dt_max, rejected, rho_rate_bulk, rho_rate_paper, rho_rate_flux) "
                                            "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)", -1, &st, NULL) == SQLITE_OK ? 0 : cl_db_fail(db, sqlite3_errcode(db->h), "record a summary", err);
    if (!rc) {
        sqlite3_bind_int64(st, 1, c->job->id);
        double v[6] = {sum->k_g, sum->rho_rate, sum->gamma, sum->density_strain, sum->k_g_paper, sum->k_g_euler_lotka};
        for (int k = 0; k < 6; k++) {
            if (sum->frames > 0) sqlite3_bind_double(st, 2 + k, v[k]);
            else sqlite3_bind_null(st, 2 + k);
        }
        sqlite3_bind_int64(st, 8, (sqlite3_int64)sum->cells);
        sqlite3_bind_double(st, 9, sum->t);
        sqlite3_bind_int64(st, 10, (sqlite3_int64)sum->steps);
        sqlite3_bind_double(st, 11, c->job->wall_before + sum->wall_s);
        sqlite3_bind_double(st, 12, sum->guard.stability);
        sqlite3_bind_double(st, 13, sum->guard.overlap);
        sqlite3_bind_double(st, 14, sum->guard.dt_lo);
        sqlite3_bind_double(st, 15, sum->guard.dt_hi);
        sqlite3_bind_int64(st, 16, (sqlite3_int64)sum->guard.rejected);
        double r3[3] = {sum->rho_rate_bulk, sum->rho_rate_paper, sum->rho_rate_flux}; /* flux: NULL off a sphere */
        for (int k = 0; k < 3; k++) {
            if (sum->frames > 0 && isfinite(r3[k])) sqlite3_bind_double(st, 17 + k, r3[k]);
            else sqlite3_bind_null(st, 17 + k);
        }
        if (sqlite3_step(st) != SQLITE_DONE) rc = cl_db_fail(db, sqlite3_errcode(db->h), "record a summary", err);
    }
    if (st) sqlite3_finalize(st);
    if (!rc) {
        char sql[128];
        snprintf(sql, sizeof sql, "DELETE FROM slice_stats WHERE job = %lld", (long long)c->job->id);
        rc = cl_db_exec(db, sql, err);
    }
    if (!rc) rc = record_slices(db, c->job->id, sum->result, err);
    if (!rc) {
        char msg[300];
        snprintf(msg, sizeof msg, "done: %llu steps, %zu cells, t = %.4g h, digest %.16s", (unsigned long long)sum->steps, sum->cells, sum->t, sum->digest);
        rc = cl_db_event(db, c->job->id, "done", msg, err);
    }
    if (!rc) rc = cl_db_commit(db, err);
    if (rc) cl_db_rollback(db);
    return rc;
}

/* Marks the job failed or interrupted with a reason, if still ours. */
static void give_up(run_ctx *c, const char *status, const char *reason)
{
    cl_error e;
    if (cl_db_begin(c->db, &e) != 0) return;
    sqlite3_stmt *st;
    char iso[32];
    cl_db_now(iso);
    if (sqlite3_prepare_v2(c->db->h, "UPDATE jobs SET status = ?1, error = ?2, lease_owner = NULL, lease_expires = NULL, updated = ?3 "
                                     "WHERE id = ?4 AND lease_owner = ?5", -1, &st, NULL) == SQLITE_OK) {
        sqlite3_bind_text(st, 1, status, -1, SQLITE_STATIC);
        sqlite3_bind_text(st, 2, reason, -1, SQLITE_STATIC);
        sqlite3_bind_text(st, 3, iso, -1, SQLITE_STATIC);
        sqlite3_bind_int64(st, 4, c->job->id);
        sqlite3_bind_text(st, 5, c->owner, -1, SQLITE_STATIC);
        sqlite3_step(st);
        sqlite3_finalize(st);
    }
    cl_db_event(c->db, c->job->id, status, reason, &e);
    if (cl_db_commit(c->db, &e) != 0) cl_db_rollback(c->db);
}

static int fault_at(const char *name)
{
    const char *f = getenv("COLONY_FAULT");
    if (!f) return 0;
    const char *p = strstr(f, name);
    return p ? atoi(p + strlen(name) + 1) : 0;
}

int cl_worker_run(const cl_worker_opts *o, volatile sig_atomic_t *stop, cl_worker_counts *counts, cl_error *err)
{
    memset(counts, 0, sizeof *counts);
    cl_db db;
    int rc = cl_db_open(&db, o->db_path, 0, 0, err);
    if (rc) return rc;
    run_ctx c = {.db = &db, .o = o};
    char host[256] = "localhost";
    gethostname(host, sizeof host - 1);
    snprintf(c.owner, sizeof c.owner, "%s:%ld", host, (long)getpid());
    long taken = 0;
    while (!rc && !(stop && *stop) && (o->limit <= 0 || taken < o->limit)) {
        claimed job;
        if ((rc = claim(&db, o, c.owner, &job, err)) != 0) break;
        if (!job.id) break;
        taken++;
        c.job = &job;
        c.lease_lost = 0;
        cl_scene sc;
        cl_ydoc doc;
        cl_error e;
        cl_error_clear(&e);
        int jrc = cl_ydoc_load_string(&doc, job.scene, "(job scene)", &e);
        if (!jrc) { jrc = cl_scene_decode(&sc, &doc, &e); cl_ydoc_free(&doc); }
        if (jrc) {
            char why[1000];
            cl_error_format(&e, why, sizeof why);
            give_up(&c, "failed", why);
            counts->failed++;
            free(job.scene);
            continue;
        }
        char ckpt_path[2300], resume_from[2300];
        snprintf(ckpt_path, sizeof ckpt_path, "%s/checkpoint.h5", job.dir);
        jrc = choose_checkpoint(&db, &job, resume_from, sizeof resume_from, &e);
        if (!jrc && resume_from[0] && strcmp(resume_from, ckpt_path) != 0) {
            /* resuming from the kept previous one: make it the current */
            jrc = rename(resume_from, ckpt_path) == 0 ? 0 : cl_fail_at(&e, CL_EIO, resume_from, 0, 0, "cannot restore the previous checkpoint");
        }
        cl_run_opts ro = {
            .out_dir = job.dir, .checkpoint = ckpt_path, .ckpt_every_steps = job.ckpt_steps, .ckpt_every_seconds = job.ckpt_seconds,
            .resume = resume_from[0] != 0, .key = job.key, .stop = stop, .heartbeat_s = o->lease_s / 4 < 5 ? o->lease_s / 4 : 5, /* progress for colony run and status every 5 s at most */
            .on_checkpoint = on_checkpoint, .on_heartbeat = on_heartbeat, .ctx = &c,
            .fault_kill_at = fault_at("ckpt-kill"), .fault_enospc_at = fault_at("ckpt-enospc"),
        };
        cl_run_summary sum;
        if (!jrc && !o->quiet) fprintf(stderr, "colony run: job %.16s of %s%s\n", job.key, job.sweep, ro.resume ? " (resuming)" : "");
        if (!jrc) jrc = cl_run_scene(&sc, &ro, &sum, &e);
        cl_scene_free(&sc);
        if (!jrc && ro.resume) {
            char msg[200];
            snprintf(msg, sizeof msg, "resumed from step %llu", (unsigned long long)sum.resumed_at_step);
            cl_db_event(&db, job.id, "resumed", msg, &e);
        }
        if (!jrc) jrc = finish(&c, &sum, &e);
        if (!jrc) {
            counts->done++;
            if (!o->quiet) fprintf(stderr, "colony run: job %.16s done: %llu steps, %zu cells, digest %.16s\n", job.key, (unsigned long long)sum.steps, sum.cells, sum.digest);
        } else if (c.lease_lost) {
            if (!o->quiet) fprintf(stderr, "colony run: job %.16s: %s\n", job.key, e.msg);
        } else {
            char why[1200];
            cl_error_format(&e, why, sizeof why);
            int resumable = jrc == CL_EINTR || jrc == CL_EIO;
            give_up(&c, resumable ? "interrupted" : "failed", why);
            if (resumable) counts->interrupted++; else counts->failed++;
            if (!o->quiet) fprintf(stderr, "colony run: job %.16s %s: %s\n", job.key, resumable ? "interrupted" : "failed", why);
            if (jrc == CL_EIO) { /* a full or failing disk: stop here rather than fail job after job */
                free(job.scene);
                if (!o->quiet) fprintf(stderr, "colony run: stopping this worker after an I/O error; run again once it is fixed\n");
                break;
            }
        }
        free(job.scene);
    }
    cl_db_close(&db);
    return rc;
}
