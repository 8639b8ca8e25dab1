/* colony scene: a scene file checked and printed as canonical JSON, the text
 * whose SHA-256 is a sweep job's key (input/scene_yaml.h). */
#include "commands.h"
#include "../input/scene_yaml.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char SCENE_ABOUT[] =
    "Checks a scene and prints it decoded, as canonical JSON: every key with its default filled\n"
    "in, values in internal units (um, h, Pa, pN). This is what a sweep job's key is the SHA-256\n"
    "of, and it is itself a valid scene file.";

static const char SCENE_EXAMPLE[] = "colony scene jobs/scenes/sphere.yaml --set seed=2";

int cmd_scene(int argc, char **argv)
{
    const char *path = NULL;
    cli_list sets = {0};
    const cli_option opts[] = {
        {"set", 0, CLI_STRING, "key.path=value",
         "override a scene key by its dotted path (repeatable)", .list = &sets},
        {0},
    };
    const cli_spec spec = {"colony scene", "SCENE.yaml", 1,           1, SCENE_ABOUT,
                           SCENE_EXAMPLE,  .opts = opts, .one = &path};
    int done = cli_parse(&spec, argc, argv, NULL, NULL);
    if (done != CLI_GO) return done;
    cl_scene sc;
    cl_error err;
    cl_error_clear(&err);
    int rc = cl_scene_load(&sc, path, sets.v, (int)sets.n, &err);
    cli_list_free(&sets);
    if (rc) {
        cli_report(&err);
        return 1;
    }
    char *json = cl_scene_to_json(&sc);
    cl_scene_free(&sc);
    if (!json) return 1;
    printf("%s\n", json);
    free(json);
    return 0;
}
