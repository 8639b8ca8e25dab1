/* sweep_slurm.h: the optional `slurm:` section of a sweep file, per-sweep
 * defaults for `colony slurm submit` (its command-line options override them):
 *
 *   slurm: {time: "2:00:00", partition: short, account: lab, qos: normal, mem: 2G,
 *           cpus_per_task: 1, max_running: 50, chunk: 4, signal_seconds: 120,
 *           sbatch_args: ["--constraint=avx2"]}
 */
#ifndef CL_SWEEP_SLURM_H
#define CL_SWEEP_SLURM_H
#include "../core/error.h"
#include "ytree.h"

#define CL_SLURM_MAX_ARGS 16

typedef struct {
    char time[32], partition[64], account[64], qos[64], mem[32];
    int cpus_per_task, max_running, chunk, signal_seconds; /* 0: not given */
    char args[CL_SLURM_MAX_ARGS][128];
    int nargs;
} cl_sweep_slurm;

/* Reads the section (n may be NULL: nothing given); errors name file, line, column. */
int cl_sweep_slurm_read(const cl_ynode *n, cl_sweep_slurm *out, cl_error *err);
/* 1 when s is text Slurm and the batch script take verbatim, unquoted: no
 * space, control, quote or shell character (the empty text passes). */
int cl_slurm_word_ok(const char *s);
#endif
