/* frame_defects.h: the topological defects of a particle frame, for the
 * pictures and the exports: the merged defects (/analysis/frames/NNN/defects,
 * schemas/result-h5.md) of the analysed frame taken at the particle frame's
 * step. A result has them when its scene's analysis.observables named
 * defects; a particle frame has them when its state was analysed (with
 * output.analysis_frames: true every analysed state is also a particle
 * frame). */
#ifndef CL_FRAME_DEFECTS_H
#define CL_FRAME_DEFECTS_H
#include "../results/result_frames.h"
#include <stddef.h>
#include <stdint.h>

/* The analysed frames of a result that carry defect tables, by step. */
typedef struct {
    size_t n; /* analysed frames; 0 when the result has no defect tables */
    long long *step; /* (n) each analysed frame's step */
} cl_defect_index;

/* One analysed frame's merged defects (arrays of n rows; malloc'd). */
typedef struct {
    size_t n;
    int frame; /* the analysed frame's index */
    double *x; /* (n,3) position on the surface, um */
    double *q; /* charge, a multiple of 1/2 */
    double *S; /* local order */
    double *psi; /* +1/2: comet direction from e1 toward e2; NaN else */
    double *p; /* (n,3) +1/2: the comet direction (toward its tail) as a unit vector; NaN else */
    int64_t *kind; /* +1: 1 aster, 2 vortex, 3 spiral; 0 else */
    int64_t *members; /* local defects merged into it */
} cl_frame_defects;

/* Reads which analysed frames of file have defect tables (none when its
 * analysis did not name defects: ix->n = 0, not an error). */
int cl_defect_index_open(const char *file, cl_defect_index *ix, cl_error *err);
void cl_defect_index_free(cl_defect_index *ix);
/* The first analysed frame taken at step, or -1. */
int cl_defect_index_find(const cl_defect_index *ix, long long step);
/* The merged defects of analysed frame a of file into *d. */
int cl_frame_defects_read(const char *file, int a, cl_frame_defects *d, cl_error *err);
void cl_frame_defects_free(cl_frame_defects *d);
/* The defects of particle frame k of f: *found 0 (and d empty) when no
 * analysed frame was taken at its step. */
int cl_frame_defects_of(const cl_frames *f, const cl_defect_index *ix, size_t k,
                        cl_frame_defects *d, int *found, cl_error *err);
#endif
