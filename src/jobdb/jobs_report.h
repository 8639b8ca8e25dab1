/* jobs_report.h: what colony report reads from the job database, on a
 * read-only connection: the sweeps, every job with its summary and counts of
 * its events, and the events that start and end its attempts. Each row is
 * handed to a callback; its strings are valid only during the call (""
 * for NULL) and its numbers are NaN for NULL. */
#ifndef CL_JOBS_REPORT_H
#define CL_JOBS_REPORT_H
#include "jobs.h"

typedef struct {
    const char *name, *file, *created;
} cl_report_sweep;
/* The sweeps, by name; sweep NULL: all of them, else only that one. */
int cl_jobs_each_report_sweep(cl_db *db, const char *sweep,
                              int (*fn)(void *ctx, const cl_report_sweep *s), void *ctx,
                              cl_error *err);

typedef struct {
    int64_t id, seed, attempts;
    const char *sweep, *grp, *status, *error, *started, *finished, *result, *scene, *slurm_job;
    double wall_s, cells, sim_time;
    double k_g, rho_rate_bulk, rho_rate_paper, rho_rate_flux, gamma; /* done jobs' summaries */
    double cell_steps, attempt_s, peak_memory_mib;
    long resumes, warnings; /* 'resumed' events; events that are neither routine nor an end */
} cl_report_job;
/* The jobs of sweep (NULL: every sweep) by sweep, group, seed and id. */
int cl_jobs_each_report_job(cl_db *db, const char *sweep,
                            int (*fn)(void *ctx, const cl_report_job *j), void *ctx, cl_error *err);

typedef struct {
    int64_t job;
    const char *observable;
    double target, coord, n, value;
    long slice;
} cl_report_slice;
/* The slice rows of sweep's done jobs, in no promised order (none is sorted:
 * this is one pass over the rows). */
int cl_jobs_each_done_slice(cl_db *db, const char *sweep,
                            int (*fn)(void *ctx, const cl_report_slice *s), void *ctx,
                            cl_error *err);

typedef struct {
    int64_t job;
    const char *time, *kind, *message; /* time: UTC, ISO 8601 */
} cl_report_event;
/* The events that begin or end attempts (claimed, done, failed, interrupted,
 * slurm-submitted, collected) of sweep's jobs, by job and order of writing. */
int cl_jobs_each_attempt_event(cl_db *db, const char *sweep,
                               int (*fn)(void *ctx, const cl_report_event *e), void *ctx,
                               cl_error *err);
#endif
