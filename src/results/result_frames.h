/* result_frames.h: reading the particle frames of a result file
 * (/particles/cells/..., schemas/result-h5.md) for the exporters and the
 * renderer: the frame index (step, time, cell count of every frame), one
 * frame's cells, the scene's geometry, and frame selections ("all", "last",
 * "0,5,-1", "2:10:2"). */
#ifndef CL_RESULT_FRAMES_H
#define CL_RESULT_FRAMES_H
#include "../core/error.h"
#include <stddef.h>
#include <stdint.h>

typedef enum { CL_FRAMES_SPHERE, CL_FRAMES_PLANE, CL_FRAMES_WALL, CL_FRAMES_CHANNEL } cl_frames_geometry;

typedef struct {
    char *path; /* the file (malloc'd) */
    size_t nframes, nmax; /* T and N of the (T, N, ...) datasets */
    double *time; /* (T) h */
    long long *step; /* (T) */
    size_t *count; /* cells in each frame: its leading rows */
    int has_virial, has_velocity;
    cl_frames_geometry geometry;
    double radius; /* sphere radius, wall radius (um); 0 otherwise */
    double diameter; /* cell diameter d0 (um) */
    double growth_rate, growth_spread; /* g0 (um/h) and w, for colour scales */
    double channel_width, channel_outlet;
} cl_frames;

/* One frame's cells (arrays of count rows; malloc'd). */
typedef struct {
    size_t n;
    double time;
    long long step;
    double *x, *u, *l, *g, *birth, *v,
        *virial; /* (n,3), (n,3), (n), (n), (n), (n,3) or NULL, (n,9) or NULL */
    int64_t *id, *parent;
} cl_frame_cells;

/* Opens file's frame index; a file that is not a colony result (no H5MD
 * particle frames) is refused with a message naming it. */
int cl_frames_open(const char *file, cl_frames *f, cl_error *err);
void cl_frames_free(cl_frames *f);
int cl_frames_read(const cl_frames *f, size_t k, cl_frame_cells *c, cl_error *err);
void cl_frame_cells_free(cl_frame_cells *c);
/* Parses a selection into ascending-order-as-written frame indices (malloc'd):
 * comma-separated items, each "all", "first", "last", an index K (negative
 * counts from the end) or a range A:B[:S] (B exclusive, either end may be
 * omitted, negatives count from the end). A frame that does not exist is an
 * error naming it and the frame count. */
int cl_frames_select(const cl_frames *f, const char *sel, size_t **idx, size_t *nidx,
                     cl_error *err);
#endif
