/* scene_schema.h: the scene file's keys, as one table.
 * The decoder (scene_yaml.c), the JSON Schema that editors use
 * (`colony schema scene`, kept in schemas/scene.schema.json) and the
 * canonical JSON of a decoded scene are all generated from this table, so
 * they cannot drift apart. */
#ifndef CL_SCENE_SCHEMA_H
#define CL_SCENE_SCHEMA_H
#include "units.h"
#include <stddef.h>

/* CL_K_NUMLIST: a list of up to 16 plain numbers in range, stored as double[16]
 * at off and its count as an int at `size` (an offset, for this type);
 * CL_K_ENUMSET: a list of names from choices, stored as a bit mask. */
typedef enum { CL_K_NUMBER, CL_K_INT, CL_K_QTY, CL_K_ENUM, CL_K_BOOL, CL_K_STRING, CL_K_MAP, CL_K_VEC, CL_K_CELLS, CL_K_NUMLIST, CL_K_ENUMSET } cl_ktype;

typedef struct cl_key {
    const char *name;
    cl_ktype type;
    cl_dim dim;               /* CL_K_QTY, CL_K_VEC */
    double lo, hi;            /* inclusive range unless *_open; NAN = unbounded */
    int lo_open, hi_open;
    const char *choices;      /* CL_K_ENUM: "plane|sphere", index = stored value */
    const struct cl_key *sub; /* CL_K_MAP: its keys, ending with {NULL} */
    long off;                 /* offset in cl_scene; for CL_K_MAP the int 'on' flag or -1 */
    int size;                 /* CL_K_INT, CL_K_STRING: bytes of the field */
    const char *dflt;         /* default as YAML text; NULL: none (optional, or required) */
    int required;
    const char *doc;
} cl_key;

extern const cl_key cl_scene_keys[];
/* Finds a key by name in a table ending with {NULL}. */
const cl_key *cl_key_find(const cl_key *table, const char *name);
#endif
