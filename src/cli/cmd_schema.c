/* colony schema: the JSON Schema of scene or sweep files, generated from the
 * decoder's own key tables (input/scene_schema.h). */
#include "commands.h"
#include "../input/scene_yaml.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char SCHEMA_ABOUT[] =
    "Prints the JSON Schema of scene files, generated from the table the decoder itself uses\n"
    "(schemas/scene.schema.json is this output).";

int cmd_schema(int argc, char **argv)
{
    const char *which = NULL;
    const cli_option opts[] = {{0}};
    const cli_spec spec = {"colony schema",
                           "scene",
                           1,
                           1,
                           SCHEMA_ABOUT,
                           "colony schema scene > schemas/scene.schema.json",
                           .opts = opts,
                           .one = &which};
    int done = cli_parse(&spec, argc, argv, NULL, NULL);
    if (done != CLI_GO) return done;
    if (strcmp(which, "scene")) {
        const char *const names[] = {"scene", NULL};
        cli_unknown(stderr, "colony schema", "schema", which, names);
        return 2;
    }
    char *s = cl_scene_json_schema();
    if (!s) return 1;
    fputs(s, stdout);
    free(s);
    return 0;
}
