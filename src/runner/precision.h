/* precision.h: a sweep's precision targets at submit and as it runs.
 *
 * At submit every target is checked against its group's scene (an observable
 * the scene's frames have, a frame it analyses, slices it has); its pilot
 * seeds become jobs and the rest are held back. Once a group's pilot is done
 * (every pilot job done), cl_precision_advance decides how many seeds the
 * group takes from the pilot's spread alone (analysis/precision.h) and makes
 * those held seeds jobs: `colony run` does it when it runs out of jobs,
 * `colony slurm submit` each time it is called. The job set depends only on
 * the pilot's results, never on workers, waves or the order jobs finish. */
#ifndef CL_RUNNER_PRECISION_H
#define CL_RUNNER_PRECISION_H
#include "../core/scene.h"
#include "../input/sweep.h"
#include "../jobdb/jobs.h"
#include <stdio.h>

/* 0 when target t can mean something for scene sc; else CL_EINPUT at the
 * line and column of the field that cannot (t->file). */
int cl_precision_check(const cl_precision *t, const cl_scene *sc, cl_error *err);
/* The slices [*from, *to] target t takes in scene sc (*to = LONG_MAX: every ring a free
 * colony has). */
void cl_precision_slice_range(const cl_precision *t, const cl_scene *sc, long *from, long *to);

typedef struct {
    size_t decided; /* groups decided now */
    size_t added; /* jobs they added */
    size_t running; /* undecided groups whose pilot is still running */
    size_t blocked; /* undecided groups with a failed pilot job */
    size_t waiting; /* undecided groups whose pilot jobs are not all done */
} cl_precision_counts;

/* Decides every group of sweep (NULL: every sweep) whose pilot is done, and
 * makes the seeds it takes jobs; says so on report (NULL: quiet). A damaged
 * target or held seed read back from the database is named on warn (NULL:
 * not) and the group left undecided (counted blocked). */
int cl_precision_advance(cl_db *db, const char *sweep, FILE *report, FILE *warn,
                         cl_precision_counts *counts, cl_error *err);

/* How far a group is from its target, from its done jobs. */
typedef struct {
    const cl_precision_group *g;
    double error; /* the target's standard error (relative: a fraction of |mean|) */
    int relative;
    double reached; /* the standard error now at the worst slice (NAN: none yet) */
    double goal; /* that slice's goal */
    char worst[48]; /* "S slice 7" */
    long projected; /* decided: the seeds it takes; before: what the rule gives over the pilot
                       seeds done so far, within [pilot, max] (-1: unknown) */
    int unmet; /* before the decision: the spread so far asks for more than max */
    double time_left_s; /* CPU seconds the projected seeds still take (NAN: unknown) */
    char problem[400]; /* why its target or scene cannot be read back ("": none) */
} cl_precision_status;

/* The status of every precision group of sweep (NULL: every sweep), handed to fn in order. */
int cl_precision_each_status(cl_db *db, const char *sweep,
                             int (*fn)(void *ctx, const cl_precision_status *s), void *ctx,
                             cl_error *err);
/* Prints the table of precision groups of sweep to out (nothing when it has none). */
int cl_precision_print_status(cl_db *db, const char *sweep, FILE *out, cl_error *err);
#endif
