/* fault.c: the counter behind injected I/O failures (tests only): which
 * write or sync of this process fails, and the trace of every one counted. */
#include "fault.h"
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static long fault_n = -1, fault_count;
static const char *fault_trace;

int cl_fault_active(void)
{
    if (fault_n < 0) {
        const char *n = getenv("COLONY_FAULT_IO");
        fault_trace = getenv("COLONY_FAULT_IO_TRACE");
        fault_n = n && atol(n) > 0 ? atol(n) : 0;
        if (fault_trace && !fault_trace[0]) fault_trace = NULL;
    }
    return fault_n > 0 || fault_trace;
}

int cl_fault_io(const char *what)
{
    if (!cl_fault_active()) return 0;
    long k = ++fault_count;
    if (fault_trace) {
        FILE *f = fopen(fault_trace, "a");
        if (f) {
            fprintf(f, "%ld %s%s\n", k, what, k == fault_n ? " (fails)" : "");
            fclose(f);
        }
    }
    return k == fault_n;
}

void cl_fault_stop(const char *point)
{
    const char *want = getenv("COLONY_FAULT_STOP_AT");
    if (!want || !want[0]) return;
    size_t n = strcspn(want, ":");
    if (strlen(point) != n || strncmp(want, point, n) != 0) return;
    static long seen;
    long nth = want[n] == ':' ? atol(want + n + 1) : 1;
    if (++seen != (nth > 0 ? nth : 1)) return;
    fprintf(stderr,
            "colony: process %ld stopped at %s (COLONY_FAULT_STOP_AT); SIGCONT continues it\n",
            (long)getpid(), point);
    fflush(stderr);
    raise(SIGSTOP);
}
