/* result_writer.h: private to src/results/: the result writer's state and
 * the helpers its two halves share (result_h5.c writes results,
 * result_checkpoint.c writes checkpoints and resumes from them). */
#ifndef CL_RESULT_WRITER_H
#define CL_RESULT_WRITER_H
#include "../base/workfile.h"
#include "result_h5.h"
#include <hdf5.h>

/* A time-dependent element of /particles/cells: a per-cell field marked
 * CL_CELL_RESULT (cell_fields.def), or the virial. Integers are stored as
 * signed 64-bit with fill -1, reals with fill NaN. */
typedef struct {
    const char *name, *unit;
    int dim, is_int;
    int field; /* index into cl_cell_fields; -1: the virial (cl_sim.virial) */
} element;
#define MAX_ELEM (CL_NCELL_FIELDS + 1)

struct cl_result {
    hid_t file;
    element elem[MAX_ELEM]; /* elem[0]'s group holds step and time; the others link to them */
    hid_t value[MAX_ELEM];
    hid_t step, time;
    int nelem;
    hsize_t frames, nmax;
    /* time series, kept in memory and written at close */
    double *ts_t, *ts_n, *ts_cov, *ts_area, *ts_removed;
    long long *ts_step;
    size_t ts_len, ts_cap;
    cl_workfile work; /* the working file, published over path at close */
    const char *tmp; /* the path that opens it (cl_workfile_path); messages name work.name */
    char *path;
};

/* The elements of a result, in the order of cell_fields.def, the virial last. */
int rw_elements(element out[MAX_ELEM], int with_virial);
/* The path of element e's dataset what ("step", "time", "value"); caller frees. */
char *rw_element_path(const cl_result *r, int e, const char *what);
/* A result writer for path, its working file created (workfile.h). */
int rw_result_new(const char *path, cl_result **out, cl_error *err);
/* err from opening r's working file by its /proc path, naming its working name instead. */
void rw_name_working(const cl_result *r, cl_error *err);
/* cl_h5_fail for r's working file (what could not be done), named by its working name. */
int rw_fail(const cl_result *r, cl_error *err, const char *what);
/* A scalar string attribute; a numeric attribute of n values. */
int rw_attr_str(hid_t loc, const char *name, const char *value);
int rw_attr_num(hid_t loc, const char *name, hid_t type, const void *v, hsize_t n);
hid_t rw_group(hid_t loc, const char *name);
/* A dataset with HDF5's Fletcher32 checksum per chunk. */
hid_t rw_checked_create(hid_t loc, const char *name, hid_t type, int rank, const hsize_t *dims);
#endif
