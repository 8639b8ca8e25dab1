/* fsutil.h: durable file publication (GROMACS-style): fsync the finished
 * temporary file, rename it over the final name, fsync the directory. */
#ifndef CL_FSUTIL_H
#define CL_FSUTIL_H
#include "../core/error.h"

int cl_publish_file(const char *tmp, const char *final_path, cl_error *err);
/* Copies src to dst (created or truncated), without fsync: the caller
 * publishes it (cl_publish_file fsyncs) or uses it as scratch. fault (tests):
 * 1 = SIGKILL this process half-way, 2 = fail half-way as ENOSPC would. */
int cl_copy_file(const char *src, const char *dst, int fault, cl_error *err);
/* mkdir -p; 0 when it exists or was made. */
int cl_mkdir_p(const char *dir, cl_error *err);
/* Removes path; 0 when it is gone or was never there. */
int cl_remove_file(const char *path, cl_error *err);
/* Removes the files of dir whose names start with prefix (the working files
 * of a writer that was killed); 0, or the first failure. */
int cl_remove_prefixed(const char *dir, const char *prefix, cl_error *err);
#endif
