/* result_read.h: reading tables back from a result file (colony inspect,
 * and later the sweep runner's aggregation). */
#ifndef CL_RESULT_READ_H
#define CL_RESULT_READ_H
#include "../core/error.h"
#include "../core/slice_row.h"
#include <stddef.h>

#define CL_RT_MAX 40

typedef struct {
    size_t nrows;
    int ncols, nattrs, nsattrs;
    char col_name[CL_RT_MAX][64], col_unit[CL_RT_MAX][32];
    double *col[CL_RT_MAX];
    char attr_name[CL_RT_MAX][64];
    double attr[CL_RT_MAX];
    char sattr_name[8][64], sattr[8][512];
} cl_rtable;

/* Reads the table written by cl_result_table at group (columns in order,
 * numeric and string attributes). */
int cl_rtable_read(const char *file, const char *group, cl_rtable *t, cl_error *err);
void cl_rtable_free(cl_rtable *t);
/* NULL / NAN when absent */
const double *cl_rtable_col(const cl_rtable *t, const char *name);
double cl_rtable_attr(const cl_rtable *t, const char *name);
const char *cl_rtable_sattr(const cl_rtable *t, const char *name);
/* Number of analysed frames in the file (0 when it has no analysis). */
int cl_result_frame_count(const char *file, int *count, cl_error *err);

/* Calls row(ctx, &r, err) for every slice value of every analysed frame of
 * file (frame by frame, observable by observable, slice by slice) and stops at
 * the first non-zero return, which it returns. A value that is not finite is
 * an error naming the frame, slice and observable. */
int cl_result_slice_rows(const char *file,
                         cl_slice_row_fn row, void *ctx,
                         cl_error *err);
#endif
