/* colony simulate: one scene run to its stop without a database (runner/run_scene.h);
 * the options (--set, --out, --threads, progress) and the summary line ending in
 * the final state's digest. */
#include "../base/rundir.h"
#include "commands.h"
#include "../input/scene_yaml.h"
#include "../base/strbuf.h"
#include "../runner/run_scene.h"
#include "../core/threads.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* runs the scene at scene_path with the --set overrides; the command's exit status */
static int simulate(const char *scene_path, const cli_list *sets, const char *out, int no_output,
                    int quiet, const char *threads_arg)
{
    cl_scene sc;
    cl_error err;
    cl_error_clear(&err);
    int threads = 1;
    if ((threads_arg ? cl_threads_parse(threads_arg, "colony simulate: --threads", &threads, &err)
                     : cl_threads_default(&threads, &err)) ||
        cl_threads_min_cells_default(&err)) {
        cli_report(&err);
        return 2;
    }
    cl_threads_use(threads);
    int rc = cl_scene_load(&sc, scene_path, sets->v, (int)sets->n, &err);
    if (rc) {
        cli_report(&err);
        return 1;
    }
    char *outbuf = out ? NULL : cl_strdupf("out/%s", sc.name);
    if (!out && !outbuf) {
        fprintf(stderr, "colony simulate: out of memory\n");
        cl_scene_free(&sc);
        return 1;
    }
    /* the output directory made and held, so that a swap of its name mid-run changes nothing */
    cl_rundir rd = {.fd = -1};
    if (!no_output) rc = cl_rundir_open_given(out ? out : outbuf, &rd, &err);
    cl_run_opts o = {.out_dir = no_output ? NULL : cl_rundir_path(&rd),
                     .progress = !quiet && isatty(2)};
    cl_run_summary sum;
    memset(&sum, 0, sizeof sum);
    if (!rc) rc = cl_run_scene(&sc, &o, &sum, &err);
    cl_rundir_unmask(&rd, &err);
    size_t nv = strlen(rd.via);
    if (!rc && nv && !strncmp(sum.result, rd.via, nv)) { /* its name, not the /proc path */
        char shown[sizeof sum.result];
        snprintf(shown, sizeof shown, "%s%s", rd.shown, sum.result + nv);
        snprintf(sum.result, sizeof sum.result, "%s", shown);
    }
    cl_rundir_close(&rd);
    free(outbuf);
    cl_scene_free(&sc);
    if (rc) {
        cli_report(&err);
        return 1;
    }
    char frames[160] = "";
    if (sum.frames > 0)
        snprintf(frames, sizeof frames,
                 " frames=%d analysis=%.4f s k_g=%.4f rho_rate=%.4f gamma=%.4f", sum.frames,
                 sum.analysis_s, sum.k_g, sum.rho_rate, sum.gamma);
    printf("simulated %s: t=%.6g h steps=%llu cells=%zu removed=%llu coverage=%.4f wall=%.3f s "
           "cell-steps/s=%.4g list-builds=%llu list-refreshes=%llu list-pairs=%llu list-skin=%.4g "
           "um%s result=%s digest=%s\n",
           scene_path, sum.t, (unsigned long long)sum.steps, sum.cells,
           (unsigned long long)sum.removed, sum.coverage, sum.wall_s,
           sum.wall_s > 0 ? (double)sum.cell_steps / sum.wall_s : 0.0,
           (unsigned long long)sum.rebuilds, (unsigned long long)sum.refreshes,
           (unsigned long long)sum.pairs, sum.skin, frames, sum.result[0] ? sum.result : "-",
           sum.digest);
    return 0;
}

static const char SIMULATE_ABOUT[] =
    "Runs one scene to its stop condition without any database and writes DIR/result.h5 (H5MD\n"
    "1.1: particle frames, time series, and the final-state digest). Shows progress on a\n"
    "terminal. Prints one summary line ending in digest=<SHA-256 of the final state>.";

static const char SIMULATE_EXAMPLE[] =
    "colony simulate jobs/scenes/sphere.yaml --set seed=7 --set stop.coverage=0.5 "
    "--out out/sphere7";

int cmd_simulate(int argc, char **argv)
{
    const char *scene_path = NULL, *out = NULL, *threads_arg = NULL;
    cli_list sets = {0};
    int quiet = 0, no_output = 0;
    const cli_option opts[] = {
        {"set", 0, CLI_STRING, "key.path=value",
         "override any scene key by its dotted path (repeatable);\n"
         "the value is YAML, e.g. --set 'effects.noise.amplitude=500 pN'",
         .list = &sets},
        {"out", 0, CLI_PATH, "DIR", "where to write result.h5 (default: out/<scene name>)",
         .str = &out},
        {"no-output", 0, CLI_FLAG, NULL, "run without writing a result file", .flag = &no_output},
        {"threads", 0, CLI_STRING, "N",
         "threads for this run (default: $COLONY_THREADS, else 1);\nresults do not depend on it; "
         "loops over fewer cells than\n$COLONY_THREADS_MIN_CELLS "
         "(default " CL_THREADS_MIN_CELLS_TEXT ") stay on one thread",
         .str = &threads_arg},
        {"quiet", 0, CLI_FLAG, NULL, "no progress line", .flag = &quiet},
        {0},
    };
    const cli_spec spec = {
        "colony simulate", "SCENE.yaml",      1, 1, SIMULATE_ABOUT, SIMULATE_EXAMPLE,
        .opts = opts,      .one = &scene_path};
    int done = cli_parse(&spec, argc, argv, NULL, NULL);
    if (done != CLI_GO) return done;
    int rc = simulate(scene_path, &sets, out, no_output, quiet, threads_arg);
    cli_list_free(&sets);
    return rc;
}
