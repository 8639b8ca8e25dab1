#include "commands.h"
#include "../io/scene_yaml.h"
#include "../runner/run_scene.h"
#include "../core/threads.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static void help(void)
{
    printf("usage: colony simulate SCENE.yaml [--set key.path=value ...] [--out DIR] [--threads N] [--quiet]\n\n"
           "Runs one scene to its stop condition without any database and writes DIR/result.h5\n"
           "(H5MD 1.1: particle frames, time series, and the final-state digest). Shows progress\n"
           "on a terminal. Prints one summary line ending in digest=<SHA-256 of the final state>.\n\n"
           "options:\n"
           "  --set key.path=value  override any scene key by its dotted path (repeatable);\n"
           "                        the value is YAML, e.g. --set 'effects.noise.amplitude=500 pN'\n"
           "  --out DIR             where to write result.h5 (default: out/<scene name>)\n"
           "  --no-output           run without writing a result file\n"
           "  --threads N           threads for this run (default: $COLONY_THREADS, else 1);\n"
           "                        results do not depend on it\n"
           "  --quiet               no progress line\n\n"
           "example:\n"
           "  colony simulate jobs/scenes/sphere.yaml --set seed=7 --set stop.coverage=0.5 --out out/sphere7\n");
}

int cmd_simulate(int argc, char **argv)
{
    const char *scene_path = NULL, *out = NULL;
    const char **sets = calloc((size_t)argc + 1, sizeof *sets);
    int nsets = 0, quiet = 0, no_output = 0, threads = 1;
    const char *threads_arg = NULL;
    if (!sets) return 1;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) { help(); free(sets); return 0; }
        else if (!strcmp(argv[i], "--set") && i + 1 < argc) sets[nsets++] = argv[++i];
        else if (!strncmp(argv[i], "--set=", 6)) sets[nsets++] = argv[i] + 6;
        else if (!strcmp(argv[i], "--out") && i + 1 < argc) out = argv[++i];
        else if (!strcmp(argv[i], "--quiet")) quiet = 1;
        else if (!strcmp(argv[i], "--no-output")) no_output = 1;
        else if (!strcmp(argv[i], "--threads") && i + 1 < argc) threads_arg = argv[++i];
        else if (argv[i][0] == '-' || scene_path) {
            fprintf(stderr, "colony simulate: unexpected argument '%s' (see colony simulate --help)\n", argv[i]);
            free(sets);
            return 2;
        } else scene_path = argv[i];
    }
    if (!scene_path) { fprintf(stderr, "colony simulate: missing SCENE.yaml (see colony simulate --help)\n"); free(sets); return 2; }
    cl_scene sc;
    cl_error err;
    cl_error_clear(&err);
    if (threads_arg ? cl_threads_parse(threads_arg, "colony simulate: --threads", &threads, &err) : cl_threads_default(&threads, &err)) {
        cli_report(&err);
        free(sets);
        return 2;
    }
    cl_threads_use(threads);
    int rc = cl_scene_load(&sc, scene_path, sets, nsets, &err);
    free(sets);
    if (rc) { cli_report(&err); return 1; }
    char outbuf[600];
    if (!out) { snprintf(outbuf, sizeof outbuf, "out/%s", sc.name); out = outbuf; }
    cl_run_opts o = {.out_dir = no_output ? NULL : out, .progress = !quiet && isatty(2)};
    cl_run_summary sum;
    rc = cl_run_scene(&sc, &o, &sum, &err);
    cl_scene_free(&sc);
    if (rc) { cli_report(&err); return 1; }
    char frames[160] = "";
    if (sum.frames > 0)
        snprintf(frames, sizeof frames, " frames=%d analysis=%.4f s k_g=%.4f rho_rate=%.4f gamma=%.4f", sum.frames, sum.analysis_s, sum.k_g, sum.rho_rate, sum.gamma);
    printf("simulated %s: t=%.6g h steps=%llu cells=%zu removed=%llu coverage=%.4f wall=%.3f s cell-steps/s=%.4g list-builds=%llu%s result=%s digest=%s\n",
           scene_path, sum.t, (unsigned long long)sum.steps, sum.cells, (unsigned long long)sum.removed, sum.coverage, sum.wall_s,
           sum.wall_s > 0 ? (double)sum.cell_steps / sum.wall_s : 0.0, (unsigned long long)sum.rebuilds, frames, sum.result[0] ? sum.result : "-", sum.digest);
    return 0;
}
