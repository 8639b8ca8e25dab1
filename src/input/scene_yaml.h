/* scene_yaml.h: reading scene files.
 * cl_scene_load reads a YAML scene, applies `--set key.path=value`
 * overrides, checks every key against the schema table (scene_schema.c) and
 * the physics' own limits, and fills a cl_scene in internal units. Any
 * mistake is reported as file:line:column with what was expected; nothing
 * is run or written before the whole scene is known to be valid. */
#ifndef CL_SCENE_YAML_H
#define CL_SCENE_YAML_H
#include "../core/error.h"
#include "../core/scene.h"
#include "ytree.h"

/* sets: "key.path=value" strings, nsets of them. */
int cl_scene_load(cl_scene *sc, const char *path, const char *const *sets, int nsets,
                  cl_error *err);
int cl_scene_decode(cl_scene *sc, const cl_ydoc *doc, cl_error *err);
/* Canonical JSON of the decoded scene (every key, defaults filled, numbers
 * in internal units, the shortest decimal that reads back exactly); malloc'd, NULL on OOM. */
char *cl_scene_to_json(const cl_scene *sc);
/* Checks that a dotted path names a scene key; on failure fills hint with
 * the closest names. Returns 0 when valid. */
int cl_scene_check_path(const char *path, char *hint, unsigned long size);
/* The canonical JSON of one key's decoded value ("6 um" -> "\"6 um\""),
 * malloc'd; NULL when the path is not a key. */
char *cl_scene_path_json(const cl_scene *sc, const char *path);
/* The JSON Schema of scene files (draft 2020-12); malloc'd. */
char *cl_scene_json_schema(void);
#endif
