/* slice_row.h: one slice value of an analysed frame, the row that travels from
 * a result file (results/result_read.h reads them) to a sweep's database
 * (jobdb/jobs.h stores them) and to a Slurm task's outcome file. Pure data, so
 * that neither of those layers needs the other. */
#ifndef CL_SLICE_ROW_H
#define CL_SLICE_ROW_H
#include "error.h"

typedef struct {
    int frame; /* the analysed frame's index */
    double target; /* its target coverage (or time) */
    long slice;
    double coord; /* the slice's coordinate: theta (rad), r or x (um) */
    const char *observable; /* valid during the callback only */
    double n, value; /* cells in the slice, the slice mean */
} cl_slice_row;

/* Called for each row; a non-zero return stops the walk and is returned. */
typedef int (*cl_slice_row_fn)(void *ctx, const cl_slice_row *r, cl_error *err);

/* A source of slice rows: calls row(row_ctx, ...) for every row it holds, in
 * order, and returns the first non-zero value row returned (or its own error). */
typedef struct {
    int (*each)(void *src, cl_slice_row_fn row, void *row_ctx, cl_error *err);
    void *src;
} cl_slice_source;
#endif
