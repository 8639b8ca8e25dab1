/* sweep.h: sweep files: a base scene and the parameters to vary.
 *
 *   sweep: demo                     # name
 *   scene: scenes/demo.yaml         # base scene: a path (relative to this file) or an inline map
 *   checkpoint: {every_steps: 100000, every_seconds: 60}   # default: every 60 s only
 *   axes:                           # cartesian product, last axis fastest
 *     effects.division.length: [4 um, 6 um]
 *     seed: {from: 1, to: 3}        # integer range, inclusive
 *   zip:                            # advance together (equal lengths), times the axes
 *     surface.radius: [12 um, 14 um]
 *     stop.coverage: [0.9, 1.0]
 *   cases:                          # the sweep is the union of its cases
 *     - {set: {effects.division.length: 6 um}, axes: {seed: {from: 1, to: 48}}}
 *     - {set: {effects.division.length: 3 um}, axes: {seed: {from: 1, to: 12}}}
 *
 * Expansion is deterministic. Every job's scene is decoded and validated
 * (errors point at the sweep file's line and column where the value came
 * from); its key is the SHA-256 of its canonical scene JSON, so the same
 * parameters always give the same key whatever their spelling. */
#ifndef CL_SWEEP_H
#define CL_SWEEP_H
#include "../core/error.h"
#include "sweep_slurm.h"
#include "ytree.h"
#include <stddef.h>
#include <stdint.h>

/* Limits: a range axis holds at most CL_SWEEP_MAX_AXIS values; a sweep
 * (all its cases, before duplicates are dropped) at most CL_SWEEP_MAX_JOBS
 * jobs; both are refused with the line and column of the offending axis. */
#define CL_SWEEP_MAX_AXIS 1000000
#define CL_SWEEP_MAX_JOBS 100000

/* The two limits as a loader applies them: colony uses CL_SWEEP_LIMITS;
 * a caller that wants big sweeps refused sooner (the fuzz harness, whose
 * every input would otherwise expand up to 100,000 jobs) passes smaller
 * ones, checked by the same code. */
typedef struct {
    size_t max_axis, max_jobs;
} cl_sweep_limits;
#define CL_SWEEP_LIMITS ((cl_sweep_limits){CL_SWEEP_MAX_AXIS, CL_SWEEP_MAX_JOBS})

typedef struct {
    char key[65];
    char *params; /* canonical JSON {"path": value, ...}, paths sorted */
    char *grp; /* the same without "seed" */
    char *scene; /* canonical JSON of the decoded scene */
    uint64_t seed;
} cl_job_spec;

typedef struct {
    char name[128];
    char file[1024];
    long ckpt_steps;
    double ckpt_seconds;
    cl_sweep_slurm slurm; /* the `slurm:` section: defaults for colony slurm submit */
    cl_job_spec *jobs;
    size_t njobs;
} cl_sweep;

int cl_sweep_load(cl_sweep *sw, const char *path, cl_error *err);
/* The same from text in memory named `name` (a relative scene path is
 * taken from the directory of name). */
int cl_sweep_load_string(cl_sweep *sw, const char *text, const char *name, cl_error *err);
/* cl_sweep_load_string with limits lim in place of CL_SWEEP_LIMITS. */
int cl_sweep_load_string_within(cl_sweep *sw, const char *text, const char *name,
                                cl_sweep_limits lim, cl_error *err);
void cl_sweep_free(cl_sweep *sw);
#endif
