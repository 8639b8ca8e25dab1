#include "commands.h"
#include "../io/scene_yaml.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int cmd_scene(int argc, char **argv)
{
    const char *path = NULL;
    const char **sets = calloc((size_t)argc + 1, sizeof *sets);
    int nsets = 0;
    if (!sets) return 1;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            printf("usage: colony scene SCENE.yaml [--set key.path=value ...]\n\n"
                   "Checks a scene and prints it decoded, as canonical JSON: every key with its default filled in,\n"
                   "values in internal units (um, h, Pa, pN). This is what a sweep job's key is the SHA-256 of,\n"
                   "and it is itself a valid scene file.\n\nexample:\n  colony scene jobs/scenes/sphere.yaml --set seed=2\n");
            free(sets);
            return 0;
        } else if (!strcmp(argv[i], "--set") && i + 1 < argc) sets[nsets++] = argv[++i];
        else if (argv[i][0] == '-' || path) { fprintf(stderr, "colony scene: unexpected argument '%s'\n", argv[i]); free(sets); return 2; }
        else path = argv[i];
    }
    if (!path) { fprintf(stderr, "colony scene: missing SCENE.yaml\n"); free(sets); return 2; }
    cl_scene sc;
    cl_error err;
    cl_error_clear(&err);
    int rc = cl_scene_load(&sc, path, sets, nsets, &err);
    free(sets);
    if (rc) { cli_report(&err); return 1; }
    char *json = cl_scene_to_json(&sc);
    cl_scene_free(&sc);
    if (!json) return 1;
    printf("%s\n", json);
    free(json);
    return 0;
}
