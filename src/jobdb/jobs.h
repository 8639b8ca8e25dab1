/* jobs.h: every operation on the job database (schemas/db.sql), so that
 * callers (runner/, cli/) hold no SQL and no SQLite calls. Every statement's
 * result is checked and a failure is reported in err, naming the database and
 * what was being done; an operation that writes more than one row does so in
 * one transaction (no half-written rows).
 *
 *   jobs.c          job listings, the Slurm array tasks of jobs, the event log
 *   jobs_submit.c   recording a sweep and its jobs (colony submit)
 *   jobs_lease.c    a worker's claim, heartbeat, checkpoint, finish, give-up
 *   jobs_results.c  the summary and slice rows a finished job leaves
 *   jobs_collect.c  importing the outcome files of jobs run on Slurm
 *   jobs_stats.c    status counts, running jobs, last errors
 *   jobs_ensembles.c  the reads and writes of colony aggregate
 *   jobs_query.c    colony query's read-only SQL
 *   run_dirs.c      the jobs' run directories: resolved and checked, runs/ claimed
 *
 * A job may be in several sweeps (the same scene, hence key, submitted under
 * each: sweep_jobs); it runs once and counts in each. Whatever takes a sweep
 * reads that sweep's jobs, and a row's sweep is then the one asked for; a
 * listing of every sweep's jobs (NULL) has each job once, its sweep the first
 * that submitted it (jobs.sweep), while counts per sweep count it in each. */
#ifndef CL_JOBS_H
#define CL_JOBS_H
#include "db.h"
#include "../base/rundir.h"
#include "outcome.h"
#include "../core/slice_row.h"
#include <stdint.h>
#include <stdio.h>

typedef struct {
    int64_t id;
    char key[65], sweep[128], status[16], slurm_job[65];
    char *dir, *scene, *error;
    long ckpt_steps;
    double ckpt_seconds;
    int on_slurm,
        leased; /* collect's candidates: given to Slurm; running under a live local lease */
} cl_job_row;

typedef struct {
    cl_job_row *v;
    size_t n, cap;
} cl_job_list;

void cl_job_list_free(cl_job_list *l);

/* Jobs of the given sweeps (all when nsweeps = 0) that are not done, each once: a job of
 * several of them is listed under the first that has it (its sweep and checkpoint settings
 * that sweep's). with_scene: also load each job's scene. */
int cl_jobs_unfinished(cl_db *db, const char *const *sweeps, int nsweeps, int with_scene,
                       cl_job_list *out, cl_error *err);
/* Jobs given to Slurm (slurm_job set), of one sweep or all, any status. */
int cl_jobs_on_slurm(cl_db *db, const char *sweep, cl_job_list *out, cl_error *err);
/* Unfinished jobs given to Slurm, of one sweep or all. */
int cl_jobs_count_on_slurm(cl_db *db, const char *sweep, long *n, cl_error *err);
/* Records the Slurm array task of each job, in one transaction. */
int cl_jobs_set_slurm(cl_db *db, const int64_t *ids, const char *const *slurm_jobs, size_t n,
                      cl_error *err);

typedef struct {
    size_t imported, unchanged, refused, pending;
} cl_collect_counts;

/* What collect checks through the layers above it, which read the scene and
 * the result file (NULL, or a NULL member: not checked). */
typedef struct {
    /* 0 when o's frames and slice rows are ones a run of scene_json (the job's canonical
       scene, jobs.scene) can make; else err names file and the row */
    int (*rows)(const char *scene_json, const cl_outcome *o, const char *file, cl_error *err);
    /* 0 when the result file at path holds the final-state digest `digest`; else err names
       path and what differs */
    int (*result)(const char *path, const char *digest, cl_error *err);
} cl_collect_checks;

/* Imports every new outcome file of the jobs handed to Slurm, one
 * transaction per outcome; a file already imported (same checksum) or one
 * of a job already done is left alone. A malformed or foreign file is
 * refused with a message on `report` naming it, and changes nothing. */
/* inbox: a directory where tasks drop an empty file named after the run
 * directory once its outcome is written; with it, only those jobs are looked
 * at (what status, query and aggregate do: no stat per job), and each marker
 * is removed once its outcome is imported or known. inbox NULL: every
 * unfinished job on Slurm is looked at (colony collect). An outcome is also
 * refused when checks refuse its rows (against the job's scene) or a done
 * one's result file. */
int cl_jobs_collect(cl_db *db, const char *inbox, const cl_collect_checks *checks, FILE *report,
                    cl_collect_counts *counts, cl_error *err);
/* Imports one outcome into job `id` (whose key must match), in one transaction. */
int cl_jobs_import_outcome(cl_db *db, int64_t id, const cl_outcome *o, cl_error *err);

/* ---- run directories (run_dirs.c) ---- */

/* A path as a job's row stores it (runs/NAME, or a file in it) resolved
 * against the database's folder and checked (base/runpath.h), the job
 * named (id, key) when it is refused. is_dir: the run directory itself. */
int cl_jobs_run_path(const cl_db *db, int64_t id, const char *key, const char *stored, int is_dir,
                     char **out, cl_error *err);
/* The job's run directory (stored: runs/NAME) opened and held, made when
 * missing, each component from runs/ on refused when it is a link
 * (base/rundir.h). */
int cl_jobs_run_dir_open(const cl_db *db, int64_t id, const char *key, const char *stored,
                         cl_rundir *d, cl_error *err);
/* Claims the database's runs/ for it (base/runs_owner.h): refused when
 * another database owns it. make: make runs/ when missing; otherwise a
 * missing runs/ sets *absent (claims nothing). */
int cl_jobs_claim_runs(cl_db *db, int make, int *absent, cl_error *err);

/* ---- the event log (jobs.c) ---- */

/* Appends an event (job <= 0: none), outside or inside a transaction. */
int cl_jobs_event(cl_db *db, int64_t job, const char *kind, const char *message, cl_error *err);

/* ---- submitting a sweep (jobs_submit.c) ---- */

typedef struct cl_jobs_submission cl_jobs_submission;
typedef struct {
    const char *name, *file;
    long ckpt_steps;
    double ckpt_seconds;
} cl_sweep_record;
typedef struct {
    const char *key, *params, *grp, *scene, *dir;
    uint64_t seed;
} cl_job_record;

/* Starts a submission. write: in a transaction, with the sweep's row inserted
 * or updated; without it (a dry run) only cl_jobs_submit_exists may be used. */
int cl_jobs_submit_begin(cl_db *db, const cl_sweep_record *sweep, int write,
                         cl_jobs_submission **out, cl_error *err);
/* Whether the job of key exists, and whether it is one of this sweep's already. */
int cl_jobs_submit_exists(cl_jobs_submission *s, const char *key, int *exists, int *member,
                          cl_error *err);
/* Records a new job (its key must not exist), as one of this sweep's (with its parameters and
 * group), and its 'submitted' event. */
int cl_jobs_submit_add(cl_jobs_submission *s, const cl_job_record *job, cl_error *err);
/* Makes the existing job of job->key one of this sweep's too (sweep_jobs: with job->params and
 * job->grp, its parameters and group in this sweep; the other fields are not read), with a
 * 'submitted' event "also in sweep NAME: params"; a job already the sweep's is left as it is. */
int cl_jobs_submit_join(cl_jobs_submission *s, const cl_job_record *job, cl_error *err);
/* Ends it: committed when ok, else rolled back (nothing of it stays); frees s. */
int cl_jobs_submit_end(cl_jobs_submission *s, int ok, cl_error *err);

/* ---- precision targets (jobs_precision.c) ---- */

/* A group's precision target as recorded (precision_groups). */
typedef struct {
    const char *grp, *target; /* canonical JSON */
    long long first_seed;
    long pilot, max;
} cl_precision_record;
/* Records group t->grp's target in the submission's sweep, unless it is there already with
 * the same target; *seeds: the seeds the group was decided to take, or -1 while its pilot
 * runs. Another target recorded for the group is refused (CL_EINPUT) naming both. */
int cl_jobs_submit_precision(cl_jobs_submission *s, const cl_precision_record *t, long *seeds,
                             cl_error *err);
/* 0 unless the submission's sweep already has, in group j->grp, seed j->seed as another scene
 * (a job, or a held seed, of another key): then CL_EINPUT naming both (its base scene changed). */
int cl_jobs_submit_seed_free(cl_jobs_submission *s, const cl_job_record *j, cl_error *err);
/* Holds back job j (a seed beyond its group's pilot) until the group's pilot decides. */
int cl_jobs_submit_hold(cl_jobs_submission *s, const cl_job_record *j, cl_error *err);

/* A precision group with its pilot's state. */
typedef struct {
    char sweep[128];
    char *grp, *target, *reason, *decided;
    long long first_seed;
    long pilot, max, seeds; /* seeds: -1 until decided */
    long jobs, done, failed, waiting; /* the group's jobs in the sweep: all, done, failed, the
                                         rest (pending, running, interrupted) */
    long running; /* of the rest, those running */
    long held; /* seeds held back */
    double mean_attempt_s; /* of its done jobs (NAN: none measured) */
    char first_failed[17]; /* the key (16 digits) of a failed job of the group, "" if none */
} cl_precision_group;
typedef struct {
    cl_precision_group *v;
    size_t n, cap;
} cl_precision_groups;
void cl_precision_groups_free(cl_precision_groups *l);
/* The precision groups of sweep (NULL: every sweep), by sweep and group. */
int cl_jobs_precision_groups(cl_db *db, const char *sweep, cl_precision_groups *out, cl_error *err);
/* Settles a group: records that it takes `seeds` seeds (and why), makes its held seeds below
 * first_seed + seeds jobs of its sweep (a key another sweep has already is joined) and drops
 * the rest; one transaction. A held row whose key is not the SHA-256 of its scene, or whose
 * seed is out of the group's range or not its scene's, or whose parameters are not the
 * group's, refuses the whole decision (CL_EINPUT, nothing changed). *added: the jobs made or
 * joined; *settled: 1 when this call recorded the decision, 0 (nothing done) when another
 * process settled it first or the group's jobs are no longer all done. */
/* The canonical scene of one job of group grp in sweep (the lowest seed's): a heap string,
 * or NULL in *scene when the group has no job. */
int cl_jobs_group_scene(cl_db *db, const char *sweep, const char *grp, char **scene, cl_error *err);
int cl_jobs_precision_settle(cl_db *db, const char *sweep, const char *grp, long seeds,
                             const char *reason, long *added, int *settled, cl_error *err);

/* ---- a worker's jobs (jobs_lease.c) ---- */

struct cl_claimed_job;

typedef struct {
    const char *owner; /* host:pid */
    double lease_s;
    int retry_failed; /* failed jobs may be claimed too */
    const char *sweep; /* NULL: any; else only that sweep's jobs, with its checkpoint settings */
    /* called inside the claim's transaction with the claimed row (NULL: none);
       an error undoes the claim, the row and its events as they were */
    int (*accept)(void *ctx, const struct cl_claimed_job *job, cl_error *err);
    void *accept_ctx;
} cl_claim_opts;

typedef struct cl_claimed_job {
    int64_t id;
    char key[65], sweep[128], ckpt_sha[65], prev_sha[65];
    char *dir, *ckpt, *scene; /* as stored (dir: runs/NAME); ckpt: "" when the job has none */
    long ckpt_steps;
    double ckpt_seconds, wall_before;
    int attempts;
} cl_claimed_job;

/* Claims the first job that is pending, interrupted, running with an expired
 * lease (or failed, with retry_failed), in one statement, with its 'claimed'
 * event; job->id = 0 when none is left. */
int cl_jobs_claim(cl_db *db, const cl_claim_opts *o, cl_claimed_job *job, cl_error *err);
void cl_claimed_job_free(cl_claimed_job *job);

/* A job held by this worker: every write below changes it only while the
 * lease is this owner's, and renews the lease; lost is set (and CL_EINTR
 * returned) once another worker has taken it over. */
typedef struct {
    int64_t id;
    const char *key, *owner;
    double lease_s;
    int lost;
} cl_lease;
typedef struct {
    uint64_t step;
    double t, coverage;
    size_t cells;
    double wall_s; /* s, every attempt's */
} cl_job_progress;

/* The run's figures so far. */
int cl_jobs_heartbeat(cl_db *db, cl_lease *l, const cl_job_progress *p, cl_error *err);
/* A checkpoint written (the one it replaces is kept as .prev), with its event. */
int cl_jobs_checkpoint(cl_db *db, cl_lease *l, const cl_job_progress *p, const char *path,
                       const char *sha, cl_error *err);

typedef struct {
    int frames; /* analysed frames: the derived values are recorded only when > 0 */
    double k_g, rho_rate, gamma, density_strain, k_g_paper, k_g_euler_lotka;
    uint64_t cells, steps, rejected;
    double sim_time, wall_s, stability, max_overlap, dt_min, dt_max;
    double rho_rate_bulk, rho_rate_paper, rho_rate_flux; /* flux: not finite off a sphere (NULL) */
    uint64_t cell_steps; /* the finishing attempt's cost: cell-steps, wall time, peak memory */
    double attempt_s, peak_memory_mib; /* peak_memory_mib: NaN when not measured (NULL) */
    double defect_check_failed; /* frames whose defects failed their check; NaN: not analysed */
} cl_job_summary;

/* The job done, in one transaction: its row (result is the result file's
 * path), its summary, the slice rows of its result from rows (those of an
 * earlier attempt replaced), its event. */
int cl_jobs_finish(cl_db *db, cl_lease *l, const cl_job_progress *p, const char *result,
                   const char *digest, const cl_job_summary *s, cl_slice_source rows,
                   cl_error *err);
/* Marks the job failed or interrupted with a reason (if still this owner's),
 * and logs the reason as an event of that kind, in one transaction. */
int cl_jobs_give_up(cl_db *db, const cl_lease *l, const char *status, const char *reason,
                    cl_error *err);

/* ---- colony status (jobs_stats.c) ---- */

typedef struct {
    const char *sweep;
    int jobs, pending, running, interrupted, done, failed;
    double mean_done_wall; /* s; 0 when none is done */
} cl_sweep_status;
typedef struct {
    const char *key, *sweep, *owner; /* owner: "" when none */
    long long step;
    double sim_time, coverage;
    int cells, lease_expired;
} cl_running_job;
typedef struct {
    const char *key, *sweep, *status, *error;
} cl_job_error;

/* Each calls fn for every row (its strings live until fn returns); a
 * non-zero return from fn stops the walk and is returned. sweep NULL: all. */
int cl_jobs_each_sweep_status(cl_db *db, const char *sweep,
                              int (*fn)(void *ctx, const cl_sweep_status *s), void *ctx,
                              cl_error *err);
/* Running jobs, by id. */
int cl_jobs_each_running(cl_db *db, const char *sweep,
                         int (*fn)(void *ctx, const cl_running_job *j), void *ctx, cl_error *err);
/* The last `limit` errors of failed or interrupted jobs, newest first. */
int cl_jobs_each_last_error(cl_db *db, const char *sweep, int limit,
                            int (*fn)(void *ctx, const cl_job_error *e), void *ctx, cl_error *err);
/* The last `limit` outcome files colony collect refused (events of kind
 * 'refused'), newest first; status is "refused", error the reason. */
int cl_jobs_each_refused_outcome(cl_db *db, const char *sweep, int limit,
                                 int (*fn)(void *ctx, const cl_job_error *e), void *ctx,
                                 cl_error *err);

/* ---- colony aggregate (jobs_ensembles.c), inside the caller's transaction ---- */

/* The sweep's jobs, and those done (total 0: no such sweep). */
int cl_jobs_sweep_size(cl_db *db, const char *sweep, size_t *total, size_t *done, cl_error *err);

typedef struct {
    const char *grp, *observable;
    double target, coord, n, value;
    long slice;
} cl_slice_stat;
/* The done jobs' slice rows, sorted so that each (group, target, slice,
 * observable) is contiguous, then by job. */
int cl_jobs_each_slice_stat(cl_db *db, const char *sweep,
                            int (*fn)(void *ctx, const cl_slice_stat *r, cl_error *err), void *ctx,
                            cl_error *err);

typedef struct cl_ensemble_writer cl_ensemble_writer;
typedef struct {
    const char *grp, *observable;
    double target, coord;
    long slice;
    double seeds, mean, std, sem;
} cl_ensemble_row;
/* Removes the sweep's ensemble rows, and prepares to write new ones. */
int cl_jobs_ensembles_replace(cl_db *db, const char *sweep, cl_ensemble_writer **out,
                              cl_error *err);
int cl_jobs_ensemble_put(cl_ensemble_writer *w, const cl_ensemble_row *r, cl_error *err);
void cl_jobs_ensembles_close(cl_ensemble_writer *w);

typedef struct {
    const char *grp;
    int jobs, done;
    int has_summary; /* some done job has a summary: the means below mean something */
    double k_g, rho_bulk, gamma; /* means over the group's done jobs */
    double rho_paper, rho_flux; /* NaN where no job measured them */
} cl_group_summary;
/* The sweep's parameter groups, by group. */
int cl_jobs_each_group(cl_db *db, const char *sweep,
                       int (*fn)(void *ctx, const cl_group_summary *g), void *ctx, cl_error *err);

/* ---- colony query (jobs_query.c) ---- */

typedef enum { CL_VALUE_NULL, CL_VALUE_NUMBER, CL_VALUE_TEXT } cl_value_kind;
typedef struct {
    void *ctx;
    /* once, before any row; then once per row (values as text, "" for NULL) */
    int (*columns)(void *ctx, int n, const char *const *names);
    int (*row)(void *ctx, int n, const char *const *names, const cl_value_kind *kinds,
               const char *const *values);
} cl_query_sink;
/* Runs the first statement of a user's SQL (on a read-only connection). */
int cl_jobs_query(cl_db *db, const char *sql, const cl_query_sink *sink, cl_error *err);

/* ---- what runs cost: cost models and the runs they are fitted on (jobs_cost.c) ---- */

#include "../core/forecast_cost.h"

typedef struct {
    int64_t id;
    char host[256], cpu[256], created[32], source[16]; /* source: 'calibrate' or 'jobs' */
    cl_cost_model model;
} cl_cost_model_row;

/* Records r (created: now, UTC; the model as its canonical JSON); sets r->id. */
int cl_jobs_cost_model_add(cl_db *db, cl_cost_model_row *r, cl_error *err);
/* The newest row of host whose model reads back whole and in range
 * (cl_cost_model_check); each newer row that does not is named on warn (its
 * id and what is wrong) and passed over. *found = 0 when none is. */
int cl_jobs_cost_model_newest(cl_db *db, const char *host, FILE *warn, cl_cost_model_row *out,
                              int *found, cl_error *err);

/* A done job with a summary: what its finishing attempt cost. */
typedef struct {
    int64_t id;
    const char *key, *sweep, *scene, *result; /* scene: canonical JSON; result: as stored */
    double cells, steps, cell_steps, attempt_s, wall_s, sim_time;
} cl_cost_run;
/* The done jobs of the sweeps named in `sweeps` (comma-separated; NULL: every sweep) whose one
 * attempt did all the work (attempt_s within 2 % of wall_s), newest first, at most limit
 * (0: all). */
int cl_jobs_each_cost_run(cl_db *db, const char *sweeps, long limit,
                          int (*fn)(void *ctx, const cl_cost_run *r), void *ctx, cl_error *err);

/* Reads a job's stored scene (canonical JSON) into a cl_scene. */
typedef int (*cl_scene_reader)(const char *json, cl_scene *sc, cl_error *err);
/* The forecast's fields of a canonical scene, read with SQLite's JSON functions, for code
 * below the input layer (the progress line); the initial cell list is not read (a list
 * counts as cells of the mean length). -1 when a field is missing or not in internal units. */
int cl_jobs_forecast_scene(const char *json, cl_scene *sc, cl_error *err);

/* The cost model fitted on the done jobs of `sweeps` (NULL: all; at most the newest 500),
 * their scenes read with read; *fitted = 0 (why says so) when fewer than 3 are usable. */
int cl_jobs_cost_fit(cl_db *db, const char *sweeps, cl_scene_reader read, cl_cost_model *m,
                     int *fitted, char *why, size_t size, cl_error *err);

/* Which model predicts, and the sentence that names it. */
typedef enum { CL_COST_FROM_ROW, CL_COST_FROM_JOBS, CL_COST_FROM_DEFAULT } cl_cost_from;
typedef struct {
    cl_cost_model m;
    int from; /* cl_cost_from */
    char source[600]; /* "cost model: colony calibrate on HOST (CPU) at DATE", ... */
} cl_cost_choice;
/* A fit on this database's done jobs when CL_COST_FIT_JOBS or more are usable (read NULL: not
 * tried), else the newest valid row of host, else the built-in default; damaged rows are named
 * on warn (NULL: passed over silently). */
#define CL_COST_FIT_JOBS 8
int cl_jobs_cost_choose(cl_db *db, const char *host, cl_scene_reader read, FILE *warn,
                        cl_cost_choice *c, cl_error *err);
#endif
