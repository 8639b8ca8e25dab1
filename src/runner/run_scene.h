/* run_scene.h: run one scene from start to its stop condition, writing the
 * result file; no database involved (that is `colony run`'s job). */
#ifndef CL_RUN_SCENE_H
#define CL_RUN_SCENE_H
#include "../core/error.h"
#include "../core/scene.h"
#include "../core/sim.h"
#include <stddef.h>
#include <stdint.h>

#include <signal.h>

typedef struct {
    uint64_t step;
    /* wall_s: the state's wall time, the runs before a resume included (as
     * the checkpoint carried it); attempt_s: this process's run alone */
    double t, coverage, wall_s, attempt_s;
    size_t cells;
} cl_run_progress;

typedef struct {
    const char *out_dir; /* result goes to out_dir/result.h5; NULL: no file */
    int progress; /* draw a progress line on stderr */
    /* checkpoints (the sweep runner): none when checkpoint is NULL */
    const char *checkpoint; /* path of the checkpoint file */
    long ckpt_every_steps; /* checkpoint every K steps ... */
    double ckpt_every_seconds; /* ... or W wall-clock seconds, whichever comes first */
    int resume; /* start from the checkpoint (verified by the caller) */
    const char *key; /* the job's key, stored in and checked against checkpoints */
    int fault_kill_at, fault_enospc_at; /* tests: fail the N-th checkpoint of this process */
    volatile sig_atomic_t *stop; /* set by a signal handler: checkpoint and return CL_EINTR */
    double heartbeat_s; /* call on_heartbeat this often (wall seconds) */
    int (*on_checkpoint)(void *ctx, const char *path, const char *sha256, const cl_run_progress *p,
                         cl_error *err);
    int (*on_heartbeat)(void *ctx, const cl_run_progress *p, cl_error *err);
    void *ctx;
} cl_run_opts;

typedef struct {
    double wall_s, attempt_s, t, coverage; /* wall_s and attempt_s as in cl_run_progress */
    double skin; /* the neighbour list's at the end */
    uint64_t steps, cell_steps, removed, rebuilds, refreshes, pairs; /* pairs: listed at the end */
    size_t cells;
    int frames; /* analysed frames */
    double analysis_s; /* wall time spent analysing and writing frames */
    double k_g, rho_rate, gamma;
    char digest[65];
    char result[1100];
    int resumed_at_step_valid;
    uint64_t resumed_at_step;
    double rho_frames, k_g_paper, k_g_euler_lotka, density_strain;
    double rho_rate_bulk, rho_rate_paper,
        rho_rate_flux; /* the three rho_dot/rho (analysis/density_rate.h); flux NaN off a sphere */
    int checkpoints;
    cl_guard_record guard; /* the run-time guards' figures */
    double peak_memory_mib; /* this attempt's peak resident memory (NaN: unknown) */
    double defect_check_failed; /* frames whose defects failed their check (NaN: not analysed) */
} cl_run_summary;

int cl_run_scene(const cl_scene *sc, const cl_run_opts *o, cl_run_summary *sum, cl_error *err);
#endif
