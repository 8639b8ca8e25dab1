/* pool.h: a sweep's worker processes on one machine (colony run -j N):
 * forked, waited for, told to stop. */
#ifndef CL_POOL_H
#define CL_POOL_H
#include <signal.h>

typedef struct {
    int workers; /* processes (1..256) */
    int (*work)(void *ctx); /* what each runs; its return is its exit code */
    void *ctx;
    void (*tick)(void *ctx); /* NULL, or called about once a second while they run */
    void *tick_ctx;
    volatile sig_atomic_t *stop; /* once set, every worker gets SIGTERM (once) */
} cl_pool;

/* Starts the workers and waits for all of them; the largest exit code (a
 * worker killed by a signal counts 1). A fork that fails is said on stderr
 * and the pool runs with the workers it has. */
int cl_pool_run(const cl_pool *p);
#endif
