/* threads.c: the process-wide thread count (threads.h): one static value, set
 * before a run and read by every loop, so cl_threads_use is not for calling
 * while loops run. OpenMP's dynamic adjustment is turned off, so a parallel
 * loop gets the threads asked for. The core count is the CPU affinity where
 * the system reports it, else the online processors. */
#define _GNU_SOURCE /* sched_getaffinity, CPU_COUNT */
#include "threads.h"
#include <errno.h>
#include <sched.h>
#include <stdlib.h>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif

static int in_use = 1;
size_t cl_threads_min_cells = CL_THREADS_MIN_CELLS;

/* text as a whole number from 1 to max into *v; 0, or -1 when it is not one */
static int whole_in_range(const char *text, long long max, long long *v)
{
    char *end;
    errno = 0;
    *v = text ? strtoll(text, &end, 10) : 0;
    return !text || end == text || *end || errno || *v < 1 || *v > max ? -1 : 0;
}

int cl_threads_parse(const char *text, const char *what, int *n, cl_error *err)
{
    long long v;
    if (whole_in_range(text, CL_THREADS_MAX, &v) != 0)
        return cl_fail(err, CL_EINPUT,
                       "%s: '%s' is not a thread count: expected a whole number from 1 to %d", what,
                       text ? text : "", CL_THREADS_MAX);
    *n = (int)v;
    return 0;
}

int cl_threads_default(int *n, cl_error *err)
{
    const char *e = getenv("COLONY_THREADS");
    if (!e || !*e) {
        *n = 1;
        return 0;
    }
    return cl_threads_parse(e, "environment variable COLONY_THREADS", n, err);
}

int cl_threads_min_cells_default(cl_error *err)
{
    const char *e = getenv("COLONY_THREADS_MIN_CELLS");
    if (!e || !*e) {
        cl_threads_min_cells = CL_THREADS_MIN_CELLS;
        return 0;
    }
    long long v;
    if (whole_in_range(e, CL_THREADS_MIN_CELLS_MAX, &v) != 0)
        return cl_fail(err, CL_EINPUT,
                       "environment variable COLONY_THREADS_MIN_CELLS: '%s' is not a cell count: "
                       "expected a whole number from 1 to %d",
                       e, CL_THREADS_MIN_CELLS_MAX);
    cl_threads_min_cells = (size_t)v;
    return 0;
}

void cl_threads_use(int n)
{
    if (n < 1) n = 1;
    in_use = n;
#ifdef _OPENMP
    omp_set_dynamic(0);
    omp_set_num_threads(n);
#endif
}

int cl_threads_in_use(void) { return in_use; }

int cl_threads_cores(void)
{
#ifdef CPU_COUNT
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
#endif
    long k = sysconf(_SC_NPROCESSORS_ONLN);
    return k > 0 ? (int)k : 1;
}
