/* worker.c: one worker of colony run: claims a job with a lease, runs it
 * with heartbeats and checkpoints (run_scene.h), and records its result,
 * summary and slice rows, or why it stopped; a lost lease stops it without
 * writing. The job's directory is resolved and checked as it is claimed
 * (jobdb/run_dirs.c): a row pointing outside runs/ is refused before
 * anything is made, read or removed there. */
#include "worker.h"
#include "precision.h"
#include "../jobdb/jobs.h"
#include "../results/result_h5.h"
#include "../results/result_read.h"
#include "../input/scene_yaml.h"
#include "../base/rundir.h"
#include "../base/strbuf.h"
#include "run_scene.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

typedef struct {
    cl_db *db;
    const cl_worker_opts *o;
    const cl_claimed_job *job;
    cl_lease lease;
    const char *dir; /* the job's run directory, held: the path that reaches it */
    const cl_rundir *rd;
} run_ctx;

/* The paths of a claimed job, resolved against the database's folder and checked. */
typedef struct {
    cl_db *db;
    char *dir, *ckpt, *prev, *result; /* for messages */
    cl_rundir rd; /* the directory, held once checked (base/rundir.h) */
} job_paths;

static void job_paths_free(job_paths *p)
{
    cl_rundir_close(&p->rd);
    free(p->dir);
    free(p->ckpt);
    free(p->prev);
    free(p->result);
    p->dir = p->ckpt = p->prev = p->result = NULL;
}

/* The claim's check (inside its transaction): the run directory and the files the worker
   reads, writes or replaces there lie under runs/ with no symbolic link on the way, and
   runs/ is this database's; else the claim is undone. */
static int accept_job(void *ctx, const cl_claimed_job *job, cl_error *err)
{
    job_paths *p = ctx;
    job_paths_free(p);
    char **out[] = {&p->dir, &p->ckpt, &p->prev, &p->result};
    const char *names[] = {"", "/checkpoint.h5", "/checkpoint.h5.prev", "/result.h5"};
    int rc = 0;
    for (size_t k = 0; k < 4 && !rc; k++) {
        char *stored = cl_strdupf("%s%s", job->dir, names[k]);
        rc = stored ? cl_jobs_run_path(p->db, job->id, job->key, stored, k == 0, out[k], err)
                    : cl_fail(err, CL_ENOMEM, "out of memory claiming a job");
        free(stored);
    }
    if (!rc) rc = cl_jobs_claim_runs(p->db, 1, NULL, err);
    if (!rc) rc = cl_jobs_run_dir_open(p->db, job->id, job->key, job->dir, &p->rd, err);
    if (rc) job_paths_free(p);
    return rc;
}

/* the job's figures, its wall time counting every attempt's */
static cl_job_progress progress_of(const run_ctx *c, const cl_run_progress *p)
{
    return (cl_job_progress){.step = p->step,
                             .t = p->t,
                             .coverage = p->coverage,
                             .cells = p->cells,
                             .wall_s = c->job->wall_before + p->attempt_s};
}

static int on_heartbeat(void *ctx, const cl_run_progress *p, cl_error *err)
{
    run_ctx *c = ctx;
    cl_job_progress jp = progress_of(c, p);
    return cl_jobs_heartbeat(c->db, &c->lease, &jp, err);
}

static int on_checkpoint(void *ctx, const char *path, const char *sha, const cl_run_progress *p,
                         cl_error *err)
{
    run_ctx *c = ctx;
    cl_job_progress jp = progress_of(c, p);
    (void)path; /* recorded as the database stores it: relative to its folder */
    char *stored = cl_strdupf("%s/checkpoint.h5", c->job->dir);
    int rc = stored ? cl_jobs_checkpoint(c->db, &c->lease, &jp, stored, sha, err)
                    : cl_fail(err, CL_ENOMEM, "out of memory recording a checkpoint");
    free(stored);
    return rc;
}

/* Whether file is present, readable and one of the checksums the database knows;
   why it is not is appended to why. */
static int checkpoint_good(const cl_claimed_job *job, const char *file, const char *shown,
                           cl_strbuf *why)
{
    char sha[65];
    cl_error e;
    if (access(file, F_OK) != 0) {
        cl_strbuf_addf(why, "%s is missing; ", shown);
        return 0;
    }
    if (cl_file_sha256(file, sha, &e) != 0) {
        cl_strbuf_addf(why, "%s unreadable; ", shown);
        return 0;
    }
    if ((job->ckpt_sha[0] && !strcmp(sha, job->ckpt_sha)) ||
        (job->prev_sha[0] && !strcmp(sha, job->prev_sha)))
        return 1;
    cl_strbuf_addf(why, "%s fails its checksum (truncated or corrupted); ", shown);
    return 0;
}

/* The newest checkpoint file whose checksum the database knows (*out, a heap
   string), or none (*out NULL), with an event when it is not the current one. The
   files are the job directory's checkpoint.h5 and its .prev (ckpt, in the held
   directory; shown, its name for messages); the row's checkpoint column only says
   whether there is one. */
static int choose_checkpoint(cl_db *db, const cl_claimed_job *job, const char *ckpt,
                             const char *const shown[2], char **out, cl_error *err)
{
    *out = NULL;
    if (!job->ckpt[0]) return 0;
    cl_strbuf pb = {0}, why = {0};
    cl_strbuf_addf(&pb, "%s.prev", ckpt);
    char *prev = cl_strbuf_take(&pb);
    if (!prev) return cl_fail(err, CL_ENOMEM, "out of memory choosing a checkpoint");
    const char *files[2] = {ckpt, prev};
    int k = 0, rc = 0;
    while (k < 2 && !checkpoint_good(job, files[k], shown[k], &why)) k++;
    if (k < 2 && !(*out = strdup(files[k])))
        rc = cl_fail(err, CL_ENOMEM, "out of memory choosing a checkpoint");
    if (!rc && (k > 0 || why.n > 0)) {
        if (k < 2) cl_strbuf_addf(&why, "resuming from %s", shown[k]);
        else cl_strbuf_add(&why, "starting again from the beginning");
        char *msg = cl_strbuf_take(&why);
        rc = msg ? cl_jobs_event(db, job->id, k < 2 ? "checkpoint-fallback" : "checkpoint-lost",
                                 msg, err)
                 : cl_fail(err, CL_ENOMEM, "out of memory choosing a checkpoint");
        free(msg);
    }
    free(cl_strbuf_take(&why));
    free(prev);
    return rc;
}

static cl_job_summary summary_of(const cl_claimed_job *job, const cl_run_summary *s)
{
    return (cl_job_summary){
        .frames = s->frames,
        .k_g = s->k_g,
        .rho_rate = s->rho_rate,
        .gamma = s->gamma,
        .density_strain = s->density_strain,
        .k_g_paper = s->k_g_paper,
        .k_g_euler_lotka = s->k_g_euler_lotka,
        .cells = s->cells,
        .steps = s->steps,
        .rejected = s->guard.rejected,
        .sim_time = s->t,
        .wall_s = job->wall_before + s->attempt_s,
        .stability = s->guard.stability,
        .max_overlap = s->guard.overlap,
        .dt_min = s->guard.dt_lo,
        .dt_max = s->guard.dt_hi,
        .rho_rate_bulk = s->rho_rate_bulk,
        .rho_rate_paper = s->rho_rate_paper,
        .rho_rate_flux = s->rho_rate_flux,
        .cell_steps = s->cell_steps,
        .attempt_s = s->attempt_s,
        .peak_memory_mib = s->peak_memory_mib,
        .defect_check_failed = s->frames > 0 ? s->defect_check_failed : NAN,
    };
}

/* The slice rows the database records for a finished job: its result file's. */
static int result_slice_rows(void *result, cl_slice_row_fn row, void *ctx, cl_error *err)
{
    return cl_result_slice_rows(result, row, ctx, err);
}

static int finish(run_ctx *c, const cl_run_summary *sum, cl_error *err)
{
    cl_run_progress p = {sum->steps,  sum->t,         sum->coverage,
                         sum->wall_s, sum->attempt_s, sum->cells};
    cl_job_progress jp = progress_of(c, &p);
    cl_job_summary js = summary_of(c->job, sum);
    cl_slice_source rows = {result_slice_rows, (void *)sum->result};
    char *stored = cl_strdupf("%s/result.h5", c->job->dir); /* as the database stores it */
    int rc = stored ? cl_jobs_finish(c->db, &c->lease, &jp, stored, sum->digest, &js, rows, err)
                    : cl_fail(err, CL_ENOMEM, "out of memory recording a result");
    free(stored);
    return rc;
}

/* Marks the job failed or interrupted with a reason, if still ours; a failure to
   record it is said (the job's lease then runs out and another worker resumes it). */
static void give_up(run_ctx *c, const char *status, const char *reason)
{
    cl_error e;
    cl_error_clear(&e);
    if (cl_jobs_give_up(c->db, &c->lease, status, reason, &e) == 0) return;
    char why[1400];
    cl_error_format(&e, why, sizeof why);
    fprintf(stderr, "colony run: job %.16s: cannot record it as %s: %s\n", c->job->key, status,
            why);
}

static int fault_at(const char *name)
{
    const char *f = getenv("COLONY_FAULT");
    if (!f) return 0;
    const char *p = strstr(f, name);
    return p ? atoi(p + strlen(name) + 1) : 0;
}

static int decode_scene(const cl_claimed_job *job, cl_scene *sc, cl_error *e)
{
    cl_ydoc doc;
    int rc = cl_ydoc_load_string(&doc, job->scene, "(job scene)", e);
    if (!rc) {
        rc = cl_scene_decode(sc, &doc, e);
        cl_ydoc_free(&doc);
    }
    return rc;
}

/* Where the job starts: its checkpoint when one is good (the kept previous one made the
   current), else the beginning. */
static int prepare_resume(const run_ctx *c, const char *ckpt_path, int *resume, cl_error *e)
{
    char *from = NULL, *prev = cl_strdupf("%s/checkpoint.h5.prev", c->rd->shown),
         *cur = cl_strdupf("%s/checkpoint.h5", c->rd->shown);
    const char *shown[2] = {cur, prev};
    int rc = prev && cur ? choose_checkpoint(c->db, c->job, ckpt_path, shown, &from, e)
                         : cl_fail(e, CL_ENOMEM, "out of memory choosing a checkpoint");
    free(prev);
    free(cur);
    *resume = !rc && from;
    if (!rc && from && strcmp(from, ckpt_path) != 0) {
        /* resuming from the kept previous one: make it the current */
        rc = rename(from, ckpt_path) == 0
                 ? 0
                 : cl_fail_at(e, CL_EIO, from, 0, 0, "cannot restore the previous checkpoint");
    }
    free(from);
    return rc;
}

/* Runs a claimed job whose scene decoded, to its end, a stop or an error (in e). */
static int run_job(run_ctx *c, const cl_scene *sc, volatile sig_atomic_t *stop, cl_run_summary *sum,
                   cl_error *e)
{
    const cl_claimed_job *job = c->job;
    const cl_worker_opts *o = c->o;
    cl_strbuf b = {0};
    cl_strbuf_addf(&b, "%s/checkpoint.h5", c->dir);
    char *ckpt_path = cl_strbuf_take(&b);
    if (!ckpt_path) return cl_fail(e, CL_ENOMEM, "out of memory starting job %.16s", job->key);
    int resume = 0, rc = prepare_resume(c, ckpt_path, &resume, e);
    cl_run_opts ro = {
        .out_dir = c->dir,
        .checkpoint = ckpt_path,
        .ckpt_every_steps = job->ckpt_steps,
        .ckpt_every_seconds = job->ckpt_seconds,
        .resume = resume,
        .key = job->key,
        .stop = stop,
        .heartbeat_s = o->lease_s / 4 < 5
                           ? o->lease_s / 4
                           : 5, /* progress for colony run and status every 5 s at most */
        .on_checkpoint = on_checkpoint,
        .on_heartbeat = on_heartbeat,
        .ctx = c,
        .fault_kill_at = fault_at("ckpt-kill"),
        .fault_enospc_at = fault_at("ckpt-enospc"),
    };
    if (!rc && !o->quiet)
        fprintf(stderr, "colony run: job %.16s of %s%s\n", job->key, job->sweep,
                resume ? " (resuming)" : "");
    if (!rc) rc = cl_run_scene(sc, &ro, sum, e);
    cl_rundir_unmask(c->rd, e);
    if (!rc && resume) {
        char msg[200];
        snprintf(msg, sizeof msg, "resumed from step %llu",
                 (unsigned long long)sum->resumed_at_step);
        rc = cl_jobs_event(c->db, job->id, "resumed", msg, e);
    }
    free(ckpt_path);
    return rc;
}

/* After a job: counted, said, and recorded as failed or interrupted when it did not
   finish; 1 when the worker should stop (an I/O error). */
static int after_job(run_ctx *c, int jrc, const cl_run_summary *sum, const cl_error *e,
                     cl_worker_counts *counts)
{
    const cl_claimed_job *job = c->job;
    int quiet = c->o->quiet;
    if (!jrc) {
        counts->done++;
        if (!quiet)
            fprintf(stderr, "colony run: job %.16s done: %llu steps, %zu cells, digest %.16s\n",
                    job->key, (unsigned long long)sum->steps, sum->cells, sum->digest);
        return 0;
    }
    if (c->lease.lost) {
        if (!quiet) fprintf(stderr, "colony run: job %.16s: %s\n", job->key, e->msg);
        return 0;
    }
    char why[1200];
    cl_error_format(e, why, sizeof why);
    int resumable = jrc == CL_EINTR || jrc == CL_EIO;
    give_up(c, resumable ? "interrupted" : "failed", why);
    if (resumable) counts->interrupted++;
    else counts->failed++;
    if (!quiet)
        fprintf(stderr, "colony run: job %.16s %s: %s\n", job->key,
                resumable ? "interrupted" : "failed", why);
    if (jrc != CL_EIO) return 0;
    /* a full or failing disk: stop here rather than fail job after job */
    if (!quiet)
        fprintf(
            stderr,
            "colony run: stopping this worker after an I/O error; run again once it is fixed\n");
    return 1;
}

/* One claimed job, from its scene to its record; 1 when the worker should stop. */
static int work_on(run_ctx *c, volatile sig_atomic_t *stop, cl_worker_counts *counts)
{
    cl_scene sc;
    cl_error e;
    cl_error_clear(&e);
    if (decode_scene(c->job, &sc, &e)) {
        char why[1000];
        cl_error_format(&e, why, sizeof why);
        give_up(c, "failed", why);
        counts->failed++;
        return 0;
    }
    cl_run_summary sum;
    int jrc = run_job(c, &sc, stop, &sum, &e);
    cl_scene_free(&sc);
    if (!jrc) jrc = finish(c, &sum, &e);
    cl_rundir_unmask(c->rd, &e);
    return after_job(c, jrc, &sum, &e, counts);
}

/* When no job is left to claim: decides the precision groups whose pilot is done. *more: 1
   when that added jobs, or when a pilot still runs elsewhere (after a pause, to look again:
   1 s, then longer, up to 5 s). A damaged group is named once (*warned). */
static int precision_next(cl_db *db, const cl_worker_opts *o, volatile sig_atomic_t *stop,
                          int *more, int *waits, int *warned, cl_error *err)
{
    cl_precision_counts pc;
    int rc = cl_precision_advance(db, o->sweep, o->quiet ? NULL : stderr,
                                  o->quiet || *warned ? NULL : stderr, &pc, err);
    if (rc) return rc;
    *warned |= pc.blocked > 0;
    *more = pc.added > 0 || pc.running > 0;
    if (pc.added) *waits = 0;
    else if (pc.running && !(stop && *stop)) {
        int s = *waits < 4 ? 1 << *waits : 5;
        struct timespec pause = {s > 5 ? 5 : s, 0};
        nanosleep(&pause, NULL);
        (*waits)++;
    }
    return 0;
}

int cl_worker_run(const cl_worker_opts *o, volatile sig_atomic_t *stop, cl_worker_counts *counts,
                  cl_error *err)
{
    memset(counts, 0, sizeof *counts);
    cl_db db;
    int rc = cl_db_open(&db, o->db_path, 0, 0, err);
    if (rc) return rc;
    char host[256] = "localhost", owner[300];
    gethostname(host, sizeof host - 1);
    snprintf(owner, sizeof owner, "%s:%ld", host, (long)getpid());
    job_paths paths = {.db = &db, .rd = {.fd = -1}};
    cl_claim_opts co = {.owner = owner,
                        .lease_s = o->lease_s,
                        .retry_failed = o->retry_failed,
                        .sweep = o->sweep,
                        .accept = accept_job,
                        .accept_ctx = &paths};
    long taken = 0;
    int waits = 0, warned = 0; /* for the precision targets' pilots */
    while (!rc && !(stop && *stop) && (o->limit <= 0 || taken < o->limit)) {
        cl_claimed_job job;
        if ((rc = cl_jobs_claim(&db, &co, &job, err)) != 0) break;
        if (!job.id) {
            /* out of jobs: a precision group whose pilot is done may add some; one whose pilot
               another worker still runs is waited for */
            int more = 0;
            if ((rc = precision_next(&db, o, stop, &more, &waits, &warned, err)) != 0 || !more)
                break;
            continue;
        }
        taken++;
        waits = 0;
        run_ctx c = {.db = &db,
                     .o = o,
                     .job = &job,
                     .lease = {.id = job.id, .key = job.key, .owner = owner, .lease_s = o->lease_s},
                     .dir = cl_rundir_path(&paths.rd),
                     .rd = &paths.rd};
        int halt = work_on(&c, stop, counts);
        cl_claimed_job_free(&job);
        job_paths_free(&paths);
        if (halt) break;
    }
    job_paths_free(&paths);
    cl_db_close(&db);
    return rc;
}
