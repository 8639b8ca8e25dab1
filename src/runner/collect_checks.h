/* collect_checks.h: what colony collect checks of an outcome file through
 * the layers that read scenes (input), know the analysis' tables (analysis)
 * and read result files (results), which the job database does not link:
 * its slice rows against the job's own scene, and a done outcome's result
 * file against its digest (jobdb/jobs.h, cl_collect_checks). */
#ifndef CL_COLLECT_CHECKS_H
#define CL_COLLECT_CHECKS_H
#include "../core/scene.h"
#include "../core/table.h"
#include "../jobdb/jobs.h"
#include "../jobdb/outcome_check.h"

/* The most slices a free colony's frame has (its rings of analysis.bin_width
 * out to the farthest cell, at most this many: analysis/frame.c). */
#define CL_FREE_COLONY_MAX_SLICES 100000

/* What the analysis of a scene can put in an outcome; s points into the rest. */
typedef struct {
    cl_outcome_scene s;
    const char *observables[CL_TABLE_MAX_COLS];
    double coverages[16];
} cl_outcome_expect;

/* The slice tables' value columns, slices, frames and targets the analysis
 * of sc makes (none when sc has no analysis). */
void cl_outcome_expect_of(const cl_scene *sc, cl_outcome_expect *out);

/* cl_collect_checks->rows: scene_json (canonical, as jobs.scene holds it)
 * decoded, and o checked against its analysis (cl_outcome_check_scene);
 * a scene that does not decode refuses the file too. */
int cl_collect_rows(const char *scene_json, const cl_outcome *o, const char *file, cl_error *err);

/* cl_collect_checks->result: the result file at path opened (checked, as
 * every HDF5 file colony opens) and its final-state digest (/colony's
 * attribute `digest`) equal to digest. */
int cl_collect_result(const char *path, const char *digest, cl_error *err);

/* Both of them: what every collection checks. */
extern const cl_collect_checks cl_collect_all_checks;
#endif
