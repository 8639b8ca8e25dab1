/* fsutil.h: durable file publication (GROMACS-style): fsync the finished
 * temporary file, rename it over the final name, fsync the directory. */
#ifndef CL_FSUTIL_H
#define CL_FSUTIL_H
#include "../core/error.h"

int cl_publish_file(const char *tmp, const char *final_path, cl_error *err);
/* mkdir -p; 0 when it exists or was made. */
int cl_mkdir_p(const char *dir, cl_error *err);
#endif
