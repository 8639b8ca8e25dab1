/* h5util.h: HDF5 error reporting shared by the result writer and reader.
 * HDF5's own printing is switched off; its innermost message is copied into
 * ours. */
#ifndef CL_H5UTIL_H
#define CL_H5UTIL_H
#include "../core/error.h"
#include <hdf5.h>

/* Turns off HDF5's automatic error printing (call before any HDF5 use). */
void cl_h5_quiet(void);
/* Fills err with "HDF5: cannot <what>: <HDF5's innermost message>" at path. */
int cl_h5_fail(cl_error *err, const char *path, const char *what);
/* obj's fixed-length string attribute name, NUL-terminated (malloc'd); NULL
 * when it is absent, not such a string, unreadable, or memory runs out. */
char *cl_h5_str_attr(hid_t obj, const char *name);
#endif
