#include "commands.h"
#include "../io/scene_yaml.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int cmd_schema(int argc, char **argv)
{
    if (argc < 2 || !strcmp(argv[1], "--help") || strcmp(argv[1], "scene") != 0) {
        printf("usage: colony schema scene\n\nPrints the JSON Schema of scene files, generated from the table the\n"
               "decoder itself uses (schemas/scene.schema.json is this output).\n\nexample:\n  colony schema scene > schemas/scene.schema.json\n");
        return argc < 2 || strcmp(argv[1], "--help") ? 2 : 0;
    }
    char *s = cl_scene_json_schema();
    if (!s) return 1;
    fputs(s, stdout);
    free(s);
    return 0;
}
