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

typedef struct cl_result cl_result;

int cl_result_open(cl_result **out, const char *path, const cl_sim *sim, const char *scene_json, cl_error *err);
int cl_result_frame(cl_result *r, const cl_sim *sim, cl_error *err);
int cl_result_series(cl_result *r, const cl_sim *sim, cl_error *err);
/* Writes a table under group_path (created with its parents): one 1-D
 * dataset per column with a `unit` attribute, the table's attributes on the
 * group, and a `columns` attribute listing the columns in order. */
int cl_result_table(cl_result *r, const char *group_path, const cl_table *t, cl_error *err);
/* A string attribute on an existing or new group. */
int cl_result_group_attr(cl_result *r, const char *group_path, const char *name, const char *value, cl_error *err);
/* Writes the digest and summary, closes, fsyncs and renames into place. */
int cl_result_close(cl_result *r, const cl_sim *sim, const char *digest_hex, double wall_s, cl_error *err);
/* Removes the temporary file of an unfinished result. */
void cl_result_abort(cl_result *r);
#endif
