/* scene_private.h: what the scene decoder (scene_yaml.c), the check of
 * whether a scene can stop (scene_stops.c), the canonical JSON writer
 * (scene_json.c) and the JSON Schema writer (scene_jsonschema.c) share,
 * inside the input layer only. */
#ifndef CL_SCENE_PRIVATE_H
#define CL_SCENE_PRIVATE_H
#include "scene_schema.h"
#include "../base/strbuf.h"
#include "../core/scene.h"
#include <stddef.h>

/* The keys of one cell of `initial.cells`, ending with {NULL}; the cell's
 * fields are those of cl_init_cell. */
extern const cl_key cl_scene_cell_keys[];
/* Whether initial kind `kind` (CL_INIT_*) reads the initial key `name`. */
int cl_scene_initial_uses(int kind, const char *name);
/* The key a dotted path names ("surface.radius"), or NULL. */
const cl_key *cl_scene_key_at(const char *path);
/* s as a JSON string, quotes and escapes included. */
void cl_json_str(cl_strbuf *b, const char *s);
/* Name idx of choices "a|b|c" into out; "?" when there is none. */
void cl_choice_name(const char *choices, int idx, char *out, size_t size);
/* scene_stops.c: the dotted path of the stop at which a scene that can never stop is refused
 * ("stop.coverage" or "stop.cells"), with why (and what would make it reachable) in why; NULL
 * when some stop can be met. */
const char *cl_scene_unreachable_stop(const cl_scene *sc, char *why, size_t size);
#endif
