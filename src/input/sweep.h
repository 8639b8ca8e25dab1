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
 *   precision:                      # in place of a seed range, at the top or in a case:
 *     observable: S                 # the slice means to make precise (one or a list)
 *     frame: {coverage: 1.0}        # the analysed frame ({time: 11 h} on a cadence)
 *     slices: upper-half            # all, upper-half, lower-half or {from: A, to: B}
 *     standard_error: 0.02          # or relative_error: 5% (of the slice's mean)
 *     seeds: {pilot: 8, max: 96}    # seeds first (default 1) ... first + max - 1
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

/* A precision target (docs/sweeps.md): the group's seeds are first,
 * first + 1, ...; the first `pilot` run, and their spread decides how many
 * of the rest (up to max in all) the group takes. Where each field was
 * written, for the errors of checks that need the scene (runner/precision.h). */
#define CL_PRECISION_MAX_OBS 8
typedef struct {
    int line, column;
} cl_sweep_at;
typedef struct {
    char observables[CL_PRECISION_MAX_OBS][32];
    int nobservables;
    int by_time; /* frame: 0 a coverage target, 1 a time (h) on the analysis cadence */
    double frame;
    int slices_kind; /* CL_SLICES_* */
    long slice_from, slice_to; /* CL_SLICES_RANGE: inclusive */
    double error; /* the standard error to reach: absolute, or a fraction of |mean| */
    int relative;
    long long first_seed;
    long pilot, max;
    char file[1024];
    cl_sweep_at at, at_observable[CL_PRECISION_MAX_OBS], at_frame, at_slices, at_error, at_pilot,
        at_max;
    char *json; /* canonical JSON of the target (precision_groups.target) */
} cl_precision;
enum { CL_SLICES_ALL = 0, CL_SLICES_UPPER_HALF, CL_SLICES_LOWER_HALF, CL_SLICES_RANGE };

typedef struct {
    char key[65];
    char *params; /* canonical JSON {"path": value, ...}, paths sorted */
    char *grp; /* the same without "seed" */
    char *scene; /* canonical JSON of the decoded scene */
    uint64_t seed;
    int precision; /* 1 + its index in cl_sweep.targets; 0: seeds given by the sweep */
    int held; /* a precision target's seed beyond the pilot: held back until it decides */
} cl_job_spec;

typedef struct {
    char name[128];
    char file[1024];
    long ckpt_steps;
    double ckpt_seconds;
    cl_sweep_slurm slurm; /* the `slurm:` section: defaults for colony slurm submit */
    cl_job_spec *jobs;
    size_t njobs;
    cl_precision *targets; /* the precision targets of its cases (or of the sweep) */
    size_t ntargets;
} cl_sweep;

int cl_sweep_load(cl_sweep *sw, const char *path, cl_error *err);
/* The same from text in memory named `name` (a relative scene path is
 * taken from the directory of name). */
int cl_sweep_load_string(cl_sweep *sw, const char *text, const char *name, cl_error *err);
/* cl_sweep_load_string with limits lim in place of CL_SWEEP_LIMITS. */
int cl_sweep_load_string_within(cl_sweep *sw, const char *text, const char *name,
                                cl_sweep_limits lim, cl_error *err);
void cl_sweep_free(cl_sweep *sw);
/* A precision target from its canonical JSON (cl_precision.json, as the database keeps it),
 * checked as a sweep file's would be; errors name `name`. out->json is its canonical JSON
 * again (the caller frees it). */
int cl_precision_parse_json(const char *json, const char *name, cl_precision *out, cl_error *err);
#endif
