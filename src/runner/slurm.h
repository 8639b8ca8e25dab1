/* slurm.h: running a sweep as Slurm job arrays.
 *
 * The database stays on the submit host: array tasks never open it. At
 * submission each job's run directory gets its scene (scene.json) and
 * what the task needs to run it (task.txt); an array's task list names the
 * run directories of each array task (K per task with --chunk). A task
 * (`colony slurm task`) takes a lock with a heartbeat in each run
 * directory, resumes from the newest checkpoint whose checksum it recorded,
 * checkpoints on SIGTERM, and ends by writing the job's outcome file, which
 * `colony collect` imports on the submit host. */
#ifndef CL_SLURM_H
#define CL_SLURM_H
#include "../core/error.h"
#include "../jobdb/jobs.h"
#include "../input/sweep_slurm.h"
#include <signal.h>

/* Runs argv (argv[0] looked up in PATH), capturing stdout (caller frees *out,
 * may be NULL); *status: the exit status, or -1 when it could not run. */
int cl_slurm_capture(char *const argv[], char **out, int *status, cl_error *err);

/* MaxArraySize from `scontrol show config`, and whether job accounting
 * (sacct) is configured. */
int cl_slurm_config(long *max_array_size, int *accounting, cl_error *err);

typedef struct {
    cl_sweep_slurm s; /* time, partition, ..., chunk, max_running, sbatch args */
    const char *colony; /* absolute path of the colony binary the tasks run */
    const char *db_path;
} cl_slurm_submit_opts;

/* Writes the files a task needs into job j's run directory dir (its row's
 * dir resolved, jobdb/run_dirs.c), durably. */
int cl_slurm_prepare_job(const cl_job_row *j, const char *dir, cl_error *err);
/* The batch script for an array of ntasks tasks over the task list `list`
 * (heap). Every value is checked again before it is written: the sweep's name
 * (names.h), the paths (no control character; logdir, which an #SBATCH line
 * names, cl_slurm_sbatch_path_ok), the option words (cl_slurm_word_ok); the
 * paths on the exec line are single-quoted, and '%' in --output is doubled
 * (Slurm expands %A, %j, ... in file names). NULL, with err set, when one
 * fails. */
char *cl_slurm_script(const cl_slurm_submit_opts *o, const char *sweep, const char *list,
                      const char *logdir, size_t ntasks, cl_error *err);
/* Whether path can be written in an #SBATCH line: no control character, and
 * none of what sbatch's own parser of those lines reads as syntax (space,
 * quotes, backslash, '#'). */
int cl_slurm_sbatch_path_ok(const char *path);

/* The Slurm state of array tasks ("ARRAY_INDEX"), from sacct when
 * accounting works, else from scontrol. */
typedef struct {
    char id[64], state[32], reason[96];
} cl_slurm_task_state;
typedef struct {
    cl_slurm_task_state *v;
    size_t n, cap;
    const char *source;
} cl_slurm_states;
int cl_slurm_query(const char *const *array_ids, size_t n, int accounting, cl_slurm_states *out,
                   cl_error *err);
const cl_slurm_task_state *cl_slurm_find(const cl_slurm_states *s, const char *task_id);
void cl_slurm_states_free(cl_slurm_states *s);
/* PENDING, RUNNING, REQUEUED, ...: the task will still run or is running. */
int cl_slurm_state_live(const char *state);

/* The array task: runs the jobs of line `index` (0-based) of the task list. */
typedef struct {
    size_t done, failed, interrupted, skipped;
} cl_task_counts;
int cl_slurm_task(const char *list, long index, volatile sig_atomic_t *stop, cl_task_counts *counts,
                  cl_error *err);
#endif
