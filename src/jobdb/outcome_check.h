/* outcome_check.h: what an outcome file says, checked before it is imported,
 * beyond its syntax and checksum (outcome.c): a file with a valid checksum
 * can still be made by anyone who can write in runs/. */
#ifndef CL_OUTCOME_CHECK_H
#define CL_OUTCOME_CHECK_H
#include "outcome.h"

/* The largest magnitude a figure of an outcome may have (a summary value, a
 * slice row's target, coordinate or value): far beyond any measured value,
 * far below where sums over an ensemble overflow. */
#define CL_OUTCOME_MAX_MAGNITUDE 1e12
/* Slice rows an analysed frame may have (slices times observables). */
#define CL_OUTCOME_MAX_ROWS_PER_FRAME 100000

/* 0 when o's figures are in range (finite where required, counts whole and
 * >= 0, no Inf anywhere, NaN only where "not measured" is allowed) and its
 * slice rows are possible (frames below the outcome's analysed frames, at
 * most CL_OUTCOME_MAX_ROWS_PER_FRAME per frame, observables named by plain
 * words, no two rows for one frame, target, slice and observable); else
 * CL_EINPUT naming file and the first row or figure refused. */
int cl_outcome_check(const cl_outcome *o, const char *file, cl_error *err);

/* What the analysis of a job's scene can put in an outcome: its frames, their
 * targets, slices and observables (the runner fills it from the job's scene,
 * runner/collect_checks.h). */
typedef struct {
    int analysed; /* the scene has an analysis; without one, no frame and no slice row */
    const char *const *observables; /* the slice tables' value columns: "S", "rho_local", ... */
    int nobservables;
    long slices; /* the slices of a frame: exactly these where the surface fixes them, else at
                    most */
    const double *coverages; /* the coverage targets, each analysed once */
    int ncoverages;
    double every; /* the time cadence, h (0: none): targets 0, every, 2 every, ... */
    double until; /* time targets at most this, h (stop.time; 0: no bound) */
    double time_frames; /* the most frames the cadence takes (INFINITY: no bound) */
} cl_outcome_scene;

/* A slice row's target matches a scene's coverage or time target within this
 * relative difference (a run writes them exactly; the cadence adds up). */
#define CL_OUTCOME_TARGET_TOLERANCE 1e-9

/* 0 when o's frames and slice rows are ones a run of the scene sc can make:
 * at most sc's frames (none without analysis) and rows (frames times slices
 * times observables), every row's observable one sc analyses, its slice index
 * below sc's slices, its target one of sc's coverage or time targets, one
 * target per frame and no target taken by more frames than sc takes it; else
 * CL_EINPUT naming file, the first row refused and what was wrong (CL_ENOMEM
 * when out of memory). A pure function. */
int cl_outcome_check_scene(const cl_outcome *o, const cl_outcome_scene *sc, const char *file,
                           cl_error *err);
#endif
