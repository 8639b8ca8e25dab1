/* scene_key.h: how a scene's keys are described, as data.
 * A table of cl_key (ending with {NULL}) gives each key of one map of the
 * scene file: its type, unit, range, default and help text. The effects own
 * their tables (effects/<name>.c, listed in effects/effects.def); the scene
 * decoder, the JSON Schema and the canonical JSON of a scene are all read
 * from the tables (input/scene_schema.c), so they cannot drift apart. */
#ifndef CL_SCENE_KEY_H
#define CL_SCENE_KEY_H
#include <math.h>
#include <stddef.h>

struct cl_scene;

/* The dimension of a quantity ("14 um" is a length); input/units.c parses them. */
typedef enum {
    CL_DIM_NONE,
    CL_DIM_LENGTH,
    CL_DIM_TIME,
    CL_DIM_SPEED,
    CL_DIM_PRESSURE,
    CL_DIM_DRAG,
    CL_DIM_FORCE,
    CL_DIM_ANGLE,
    CL_DIM_COUNT
} cl_dim;

/* CL_K_NUMLIST: a list of up to 16 plain numbers in range, stored as double[16]
 * at off and its count as an int at `size` (an offset, for this type);
 * CL_K_ENUMSET: a list of names from choices, stored as a bit mask. */
typedef enum {
    CL_K_NUMBER,
    CL_K_INT,
    CL_K_QTY,
    CL_K_ENUM,
    CL_K_BOOL,
    CL_K_STRING,
    CL_K_MAP,
    CL_K_VEC,
    CL_K_CELLS,
    CL_K_NUMLIST,
    CL_K_ENUMSET
} cl_ktype;

typedef struct cl_key {
    const char *name;
    cl_ktype type;
    cl_dim dim; /* CL_K_QTY, CL_K_VEC */
    double lo, hi; /* inclusive range unless *_open; NAN = unbounded */
    int lo_open, hi_open;
    const char *choices; /* CL_K_ENUM: "plane|sphere", index = stored value */
    const struct cl_key *sub; /* CL_K_MAP: its keys, ending with {NULL} */
    long off; /* offset in cl_scene; for CL_K_MAP the int 'on' flag or -1 */
    int size; /* CL_K_INT, CL_K_STRING: bytes of the field */
    const char *dflt; /* default as YAML text; NULL: none (optional, or required) */
    int required;
    const char *doc;
} cl_key;

/* Ranges for the tables: none, > 0, >= 0. */
#define CL_NOLIM NAN, NAN, 0, 0
#define CL_POS 0.0, NAN, 1, 0
#define CL_NONNEG 0.0, NAN, 0, 0
/* A field of the scene, for cl_key.off. */
#define CL_SCENE_OFF(f) ((long)offsetof(struct cl_scene, f))

/* What a check of a decoded scene may ask of the decoder. Paths are dotted
 * ("effects.wall.stiffness"). */
typedef struct cl_scene_check {
    void *decoder;
    /* Whether the scene file gave the key. */
    int (*given)(void *decoder, const char *path);
    /* Refuses the scene with msg, at the key where it was given (else at
     * the scene's top); returns the error code. */
    int (*fail)(void *decoder, const char *path, const char *msg);
} cl_scene_check;

int cl_check_given(const cl_scene_check *c, const char *path);
int cl_check_fail(const cl_scene_check *c, const char *path, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* An effect's part of the scene file: the map effects.<name>, on when listed.
 * check (may be NULL) refuses or completes a decoded scene in which the
 * effect is on, once every key has its value and its default. */
typedef struct cl_effect_scene {
    const char *name;
    const char *doc;
    const cl_key *keys;
    long on; /* CL_SCENE_OFF(<name>.on) */
    int (*check)(struct cl_scene *sc, const cl_scene_check *c);
} cl_effect_scene;
#endif
