/* scene_schema.h: the scene file's keys, as one table (the effects' maps
 * come from the effects' own files, core/scene_key.h).
 * The decoder (scene_yaml.c), the JSON Schema that editors use
 * (`colony schema scene`, kept in schemas/scene.schema.json) and the
 * canonical JSON of a decoded scene are all generated from this table, so
 * they cannot drift apart. */
#ifndef CL_SCENE_SCHEMA_H
#define CL_SCENE_SCHEMA_H
#include "../core/scene_key.h"
#include "units.h"
#include <stddef.h>

/* The scene file's keys: the top-level table, ending with {NULL}. */
const cl_key *cl_scene_key_table(void);
/* Finds a key by name in a table ending with {NULL}. */
const cl_key *cl_key_find(const cl_key *table, const char *name);
#endif
