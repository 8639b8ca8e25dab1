/* run_scene.h: run one scene from start to its stop condition, writing the
 * result file; no database involved (that is `colony run`'s job). */
#ifndef CL_RUN_SCENE_H
#define CL_RUN_SCENE_H
#include "../core/error.h"
#include "../core/scene.h"
#include <stddef.h>
#include <stdint.h>

typedef struct {
    const char *out_dir;   /* result goes to out_dir/result.h5; NULL: no file */
    int progress;          /* draw a progress line on stderr */
} cl_run_opts;

typedef struct {
    double wall_s, t, coverage;
    uint64_t steps, cell_steps, removed, rebuilds;
    size_t cells;
    int frames;            /* analysed frames */
    double analysis_s;     /* wall time spent analysing and writing frames */
    double k_g, rho_rate, gamma;
    char digest[65];
    char result[1100];
} cl_run_summary;

int cl_run_scene(const cl_scene *sc, const cl_run_opts *o, cl_run_summary *sum, cl_error *err);
#endif
