/* result_h5.h: the result file of one run, in H5MD 1.1 layout.
 *
 *   /h5md                     version = [1, 1]; author/, creator/ (name, version)
 *   /particles/cells/box      dimension = 3, boundary = none|periodic per axis
 *   /particles/cells/<elem>/{step, time, value}   time-dependent elements:
 *       position (T,N,3) um, axis (T,N,3), length (T,N) um,
 *       growth_rate (T,N) um/h, id (T,N), parent (T,N), birth_time (T,N) h,
 *       velocity (T,N,3) um/h, and virial (T,N,9) Pa*um^3 when asked for.
 *       N grows with the colony; rows past a frame's count hold the fill
 *       value (NaN, or -1 for ids). All elements share one step and time.
 *   /observables/{cells, coverage, area, removed}/{step, time, value}
 *   /colony                   attributes: digest (SHA-256 of the final
 *       state), scene (canonical JSON), code_version, seed, steps, wall_s
 *
 * The file is written under a temporary name and renamed into place when
 * complete (after fsync), so a killed run never leaves a half-written
 * result under the final name. */
#ifndef CL_RESULT_H5_H
#define CL_RESULT_H5_H
#include "../core/error.h"
#include "../core/sim.h"
#include "../core/table.h"
#include "../base/workfile.h"

/* A result at PATH is written as PATH CL_RESULT_WORKING XXXXXX (workfile.h) until it is published. */
#define CL_RESULT_WORKING CL_WORKFILE_SUFFIX

typedef struct cl_result cl_result;

int cl_result_open(cl_result **out, const char *path, const cl_sim *sim, const char *scene_json,
                   cl_error *err);
int cl_result_frame(cl_result *r, const cl_sim *sim, cl_error *err);
int cl_result_series(cl_result *r, const cl_sim *sim, cl_error *err);
/* Writes a table under group_path (created with its parents): one 1-D
 * dataset per column with a `unit` attribute, the table's attributes on the
 * group, and a `columns` attribute listing the columns in order. */
int cl_result_table(cl_result *r, const char *group_path, const cl_table *t, cl_error *err);
/* A string attribute on an existing or new group. */
int cl_result_group_attr(cl_result *r, const char *group_path, const char *name, const char *value,
                         cl_error *err);
/* The state a checkpoint holds besides the result so far (which it copies):
 * the cells, the counters, and the runner's analysis bookkeeping. */
typedef struct {
    uint64_t step, next_id, removed, divisions, cell_steps;
    double t, wall_s;
    double dt; /* the next step (adaptive) */
    uint64_t draw; /* the random draws' key */
    cl_guard_record guard;
    int skin_level; /* the neighbour list's skin (cl_nlist): 0 from an older checkpoint */
    double stall_t, stall_coverage; /* the last progress towards the stop (runner/stall.h) */
    uint64_t stall_cells; /* its largest count; 0 from an older checkpoint */
    cl_cells cells; /* n cells; only the fields marked CL_CELL_CKPT (cell_fields.def)
                       are stored. Written: the simulation's own arrays, lent;
                       read: malloc'd (all fields; the others zero) */
    int next_cov; /* coverage targets already analysed */
    double next_every, next_frame, next_series;
    size_t nframes; /* analysed frames, and their scalars: */
    double *f_time, *f_coverage, *f_rho_bulk, *f_n;
    double *f_target, *f_rho_rate_flux; /* target (by time: -1 - t); the top half's flux rate. NULL
                                           from an older checkpoint */
    double *f_defects_failed; /* 1: the frame's defects failed their check, 0: passed, NaN: not
                                 analysed; NULL from an older checkpoint */
    char key[65]; /* the job's key: a checkpoint resumes only its own job */
} cl_ckpt_state;

/* Publishes a checkpoint at ckpt_path: closes the working file, copies it
 * with the state added to ckpt_path.tmp, fsyncs, keeps the previous
 * checkpoint as ckpt_path.prev, renames into place, fsyncs the directory,
 * reopens the working file. Fills sha256 with the checksum of the published
 * file. fault: for tests, 1 = die by SIGKILL half-way through the copy,
 * 2 = fail as if the disk were full; 0 in normal use. */
int cl_result_checkpoint(cl_result *r, const cl_ckpt_state *st, const char *ckpt_path, int fault,
                         char sha256[65], cl_error *err);
/* Removes the half-written ckpt_path.tmp of a run killed while publishing a
 * checkpoint, if there is one; 0 when none is left. */
int cl_result_checkpoint_discard_working(const char *ckpt_path, cl_error *err);
/* Starts a working result file from a checkpoint; fills *st (arrays
 * malloc'd, free with cl_ckpt_state_free). */
int cl_result_resume(cl_result **out, const char *path, const char *ckpt_path, cl_ckpt_state *st,
                     cl_error *err);
void cl_ckpt_state_free(cl_ckpt_state *st);
/* SHA-256 of a file's bytes; 0 on success. */
int cl_file_sha256(const char *path, char hex[65], cl_error *err);

/* The time series so far (t and N), for fits. */
void cl_result_series_data(const cl_result *r, const double **t, const double **n, size_t *len);

/* Writes the digest and summary, closes, fsyncs and renames into place. */
int cl_result_close(cl_result *r, const cl_sim *sim, const char *digest_hex, double wall_s,
                    cl_error *err);
/* Removes the temporary file of an unfinished result. */
void cl_result_abort(cl_result *r);
#endif
