/* sweep_precision.h: the precision target of a sweep or case (sweep.h),
 * read from its YAML (or canonical JSON) map. Private to src/input/. */
#ifndef CL_SWEEP_PRECISION_H
#define CL_SWEEP_PRECISION_H
#include "sweep.h"
#include "ytree.h"

/* The target map v (errors at its nodes' places; file: where v came from when its nodes
 * do not say), its seeds at most max_seeds; out->json is its canonical JSON (the caller
 * frees it). CL_EINPUT at the first field that is wrong. */
int cl_precision_read(const cl_ynode *v, const char *file, size_t max_seeds, cl_precision *out,
                      cl_error *err);
/* A whole number that fits a long long: no clamping (strtoll saturates and
 * sets ERANGE), no trailing text; 0, or -1. */
int cl_sweep_parse_whole(const char *t, long long *out);
#endif
