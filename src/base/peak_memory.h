/* peak_memory.h: how much memory a job took at most, measured as the
 * process's peak resident set (what a cluster's memory limit counts). */
#ifndef CL_PEAK_MEMORY_H
#define CL_PEAK_MEMORY_H

/* Starts a new measurement (Linux: /proc/self/clear_refs); -1 when the kernel
 * cannot reset it, and the next reading is then the process's peak so far. */
int cl_peak_memory_reset(void);
/* The peak resident memory since the last reset, in MiB; NaN when unknown. */
double cl_peak_memory_mib(void);
#endif
