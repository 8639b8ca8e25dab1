/* peak_memory.c: the process's peak resident memory, reset between the jobs
 * one worker runs (peak_memory.h). */
#include "peak_memory.h"
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/resource.h>

int cl_peak_memory_reset(void)
{
    /* Linux: writing 5 to clear_refs resets the peak resident set size (VmHWM) */
    FILE *f = fopen("/proc/self/clear_refs", "w");
    if (!f) return -1;
    int ok = fputs("5", f) >= 0;
    return fclose(f) == 0 && ok ? 0 : -1;
}

/* VmHWM from /proc/self/status in kB, or -1 */
static double status_hwm_kb(void)
{
    FILE *f = fopen("/proc/self/status", "r");
    if (!f) return -1;
    char line[256];
    double kb = -1;
    while (fgets(line, sizeof line, f))
        if (!strncmp(line, "VmHWM:", 6) && sscanf(line + 6, "%lf", &kb) != 1) kb = -1;
    fclose(f);
    return kb;
}

double cl_peak_memory_mib(void)
{
    double kb = status_hwm_kb();
    if (kb < 0) {
        struct rusage ru;
        kb = getrusage(RUSAGE_SELF, &ru) == 0 ? (double)ru.ru_maxrss : -1; /* kB on Linux */
    }
    return kb > 0 ? kb / 1024.0 : NAN;
}
