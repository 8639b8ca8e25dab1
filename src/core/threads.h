/* threads.h: how many threads one simulation uses (an execution choice, not
 * physics: results, digests included, do not depend on it).
 * The per-cell loops and the contact pairs are split between OpenMP threads;
 * contact sums are exact integers, so their order cannot matter. The count
 * comes from --threads, else $COLONY_THREADS, else 1. Built without OpenMP,
 * every count runs on one thread. */
#ifndef CL_THREADS_H
#define CL_THREADS_H
#include "error.h"
#include <stddef.h>

#define CL_THREADS_MAX 256
/* Below this many cells a loop runs on one thread (the fork-join costs more):
 * on the 2-core VM where tools/bench --threads-threshold measured it, two
 * threads won at no doubling up to 4,096 cells (2,048 -> 4,096: 1.01x). */
#define CL_THREADS_MIN_CELLS 4096
#define CL_THREADS_TEXT_(x) #x
#define CL_THREADS_TEXT(x) CL_THREADS_TEXT_(x)
#define CL_THREADS_MIN_CELLS_TEXT CL_THREADS_TEXT(CL_THREADS_MIN_CELLS) /* for help texts */
#define CL_THREADS_MIN_CELLS_MAX 1000000000
extern size_t cl_threads_min_cells; /* CL_THREADS_MIN_CELLS, $COLONY_THREADS_MIN_CELLS, or lowered
                                       by tests to split small colonies */

/* Parses a thread count (1 to CL_THREADS_MAX); `what` names its source in the error. */
int cl_threads_parse(const char *text, const char *what, int *n, cl_error *err);
/* $COLONY_THREADS when set (validated), else 1. */
int cl_threads_default(int *n, cl_error *err);
/* The threshold from $COLONY_THREADS_MIN_CELLS when set (validated), else
 * CL_THREADS_MIN_CELLS: a machine's own measurement can replace ours. */
int cl_threads_min_cells_default(cl_error *err);
/* Uses n threads from now on (in this process and in processes forked later). */
void cl_threads_use(int n);
int cl_threads_in_use(void);
/* The cores this process may run on (its CPU affinity: what Slurm or taskset gave it). */
int cl_threads_cores(void);

/* Inside a parallel region: this thread's number and the region's size. */
#ifdef _OPENMP
#include <omp.h>
static inline int cl_thread_id(void) { return omp_get_thread_num(); }
static inline int cl_thread_count(void) { return omp_get_num_threads(); }
#else
static inline int cl_thread_id(void) { return 0; }
static inline int cl_thread_count(void) { return 1; }
#endif
/* for (size_t i = 0; i < n; i++) body, split in contiguous shares between
 * nt threads when nt > 1, else a plain loop (no outlined function, so one
 * thread keeps the compiler's full view of the loop). */
/* clang-format off */
#define CL_FOR_CELLS(i, n, ...)                                                     \
    do {                                                                            \
        if (nt > 1) {                                                               \
            _Pragma("omp parallel for num_threads(nt) schedule(static)")            \
            for (size_t i = 0; i < (n); i++) __VA_ARGS__                            \
        } else {                                                                    \
            for (size_t i = 0; i < (n); i++) __VA_ARGS__                            \
        }                                                                           \
    } while (0)
/* clang-format on */
/* The threads for a loop over n cells (1 below cl_threads_min_cells). */
static inline int cl_threads_for(size_t n)
{
    return n >= cl_threads_min_cells ? cl_threads_in_use() : 1;
}
#endif
