/* table.h: a named table of columns with units and numeric attributes.
 * Pure data, the interface between what is computed (analysis) and where it
 * is stored (results: HDF5 result files; jobdb: the sweep database): the producer
 * points columns at its arrays, the writer copies them out. */
#ifndef CL_TABLE_H
#define CL_TABLE_H
#include <stddef.h>
#include <stdint.h>

#define CL_TABLE_MAX_COLS 32
#define CL_TABLE_MAX_ATTRS 24

typedef struct {
    const char *name, *unit;
    const double *data; /* one of data and idata */
    const int64_t *idata;
} cl_column;

typedef struct {
    const char *name, *unit;
    double value;
} cl_attr;

typedef struct cl_table {
    const char *name;
    size_t nrows;
    int ncols, nattrs;
    cl_column col[CL_TABLE_MAX_COLS];
    cl_attr attr[CL_TABLE_MAX_ATTRS];
} cl_table;

static inline void cl_table_col(cl_table *t, const char *name, const char *unit, const double *data)
{
    if (t->ncols < CL_TABLE_MAX_COLS) t->col[t->ncols++] = (cl_column){name, unit, data, NULL};
}
static inline void cl_table_icol(cl_table *t, const char *name, const int64_t *data)
{
    if (t->ncols < CL_TABLE_MAX_COLS) t->col[t->ncols++] = (cl_column){name, "", NULL, data};
}
static inline void cl_table_attr(cl_table *t, const char *name, const char *unit, double v)
{
    if (t->nattrs < CL_TABLE_MAX_ATTRS) t->attr[t->nattrs++] = (cl_attr){name, unit, v};
}
#endif
