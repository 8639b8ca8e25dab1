/* scene_schema.c: the table of every scene key (name, type, unit, range,
 * default, where it goes in cl_scene, help text), with the effects' maps
 * filled in once from effects/effects.def. The decoder, the canonical JSON
 * and the JSON Schema all read it, so they cannot disagree. */
#include "scene_schema.h"
#include "../core/scene.h"
#include "../effects/effects.h"
#include <math.h>
#include <pthread.h>
#include <string.h>

#define OFF(f) CL_SCENE_OFF(f)
#define SZ(f) ((int)sizeof(((cl_scene *)0)->f))
#define NOLIM CL_NOLIM
#define POS CL_POS
#define NONNEG CL_NONNEG
#define STR_(x) #x
#define STR(x) STR_(x)

static const cl_key surface_keys[] = {
    {"kind", CL_K_ENUM, 0, NOLIM, "plane|sphere", NULL, OFF(surface.kind), 0, NULL, 1,
     "the surface the cells live on"},
    {"radius", CL_K_QTY, CL_DIM_LENGTH, POS, NULL, NULL, OFF(surface.radius), 0, NULL, 0,
     "sphere radius R (sphere only)"},
    {NULL}};

static const cl_key cells_keys[] = {{"diameter", CL_K_QTY, CL_DIM_LENGTH, POS, NULL, NULL,
                                     OFF(cells.diameter), 0, "1 um", 0, "cell diameter d0"},
                                    {"drag", CL_K_QTY, CL_DIM_DRAG, POS, NULL, NULL,
                                     OFF(cells.drag), 0, "200 Pa*h", 0, "drag per length zeta"},
                                    {NULL}};

/* effects.<name>: each effect's part of the scene, from its own file
 * (effects/effects.def lists them), filled in once. */
enum {
    NEFFECT_SCENES = 0
#define CL_EFFECT(name, order, enabled)
#define CL_SCENE_EFFECT(name, order) +1
#include "../effects/effects.def"
#undef CL_EFFECT
#undef CL_SCENE_EFFECT
};
static cl_key effects_keys[NEFFECT_SCENES + 1];

static void fill_effects_keys(void)
{
    int i = 0;
    for (const cl_effect_scene *const *e = cl_effect_scenes; *e && i < NEFFECT_SCENES; e++, i++)
        effects_keys[i] = (cl_key){(*e)->name, CL_K_MAP, 0,    NOLIM, NULL,     (*e)->keys,
                                   (*e)->on,   0,        NULL, 0,     (*e)->doc};
    effects_keys[i] = (cl_key){NULL};
}

/* integrator.method's names "euler|heun|..." and its description
 * "euler: ...; heun: ...", from core/integrators.def (each starts with a
 * separator, skipped where the table points at it) */
static const char integrator_choices[] =
#define CL_INTEGRATOR(ID, name, step, flags, keys, help) "|" name
#include "../core/integrators.def"
#undef CL_INTEGRATOR
    ;
static const char integrator_help[] =
#define CL_INTEGRATOR(ID, name, step, flags, keys, help) "; " name ": " help
#include "../core/integrators.def"
#undef CL_INTEGRATOR
    ;

static const cl_key integrator_keys[] = {
    {"method", CL_K_ENUM, 0, NOLIM, integrator_choices + 1, NULL, OFF(integrator.method), 0,
     "euler", 0, integrator_help + 2},
    {"dt", CL_K_QTY, CL_DIM_TIME, POS, NULL, NULL, OFF(integrator.dt), 0, "0.072 s", 0,
     "time step (adaptive: the first step)"},
    {"tolerance", CL_K_QTY, CL_DIM_LENGTH, POS, NULL, NULL, OFF(integrator.tolerance), 0,
     "0.001 um", 0,
     "adaptive: the largest estimated error of one step in any cell's centre or tip position"},
    {"dt_min", CL_K_QTY, CL_DIM_TIME, POS, NULL, NULL, OFF(integrator.dt_min), 0, "0.001 s", 0,
     "adaptive, euler_stable: the smallest step"},
    {"dt_max", CL_K_QTY, CL_DIM_TIME, POS, NULL, NULL, OFF(integrator.dt_max), 0, "60 s", 0,
     "adaptive, euler_stable: the largest step"},
    {"safety", CL_K_NUMBER, 0, 0.0, 1.0, 1, 0, NULL, NULL, OFF(integrator.safety), 0, "0.5", 0,
     "adaptive, euler_stable: steps stay below this fraction of the stability bound"},
    {NULL}};

static const cl_key guards_keys[] = {
    {"stability", CL_K_NUMBER, 0, POS, NULL, NULL, OFF(guards.stability), 0, "2", 0,
     "stop when dt times the fastest contact's relaxation rate exceeds this (2 is the explicit "
     "schemes' stability limit)"},
    {"max_overlap", CL_K_QTY, CL_DIM_LENGTH, NONNEG, NULL, NULL, OFF(guards.max_overlap), 0, "0 um",
     0, "stop when any overlap exceeds this (0 um: no limit; overlaps are always reported)"},
    {"no_progress", CL_K_NUMBER, 0, POS, NULL, NULL, OFF(guards.no_progress), 0, NULL, 0,
     "a run whose stops are all on cells or coverage fails when none of them has progressed (a "
     "new largest cell count; the coverage up by a thousandth of itself) for this many lifetimes "
     "of "
     "the slowest newborn, (l_d + d0) / (2 g0 (1 - w)) (default " STR(
         CL_NO_PROGRESS_LIFETIMES) ")"},
    {NULL}};

static const cl_key neighbours_keys[] = {
    {"skin", CL_K_QTY, CL_DIM_LENGTH, POS, NULL, NULL, OFF(neighbours.skin), 0, "0.5 um", 0,
     "Verlet skin: a cell's neighbours are found again when one of its tips moves by half of it; "
     "the narrowest the list uses (it widens the skin while refreshes cost more than a quarter of "
     "the contact pairs' work, in a colony of 1,024 cells or more, up to 3.8 times)"},
    {NULL}};

static const cl_key initial_keys[] = {
    {"kind", CL_K_ENUM, 0, NOLIM, "single|list|ring|random", NULL, OFF(initial.kind), 0, NULL, 1,
     "how the first cells are placed"},
    {"position", CL_K_VEC, CL_DIM_LENGTH, NOLIM, NULL, NULL, OFF(initial.position), 0, NULL, 0,
     "single: centre [x, y] or [x, y, z] (default: origin, or the north pole on a sphere)"},
    {"angle", CL_K_QTY, CL_DIM_ANGLE, NOLIM, NULL, NULL, OFF(initial.angle), 0, NULL, 0,
     "single: axis angle from x-hat (plane) or theta-hat (sphere), default 0 deg"},
    {"length", CL_K_QTY, CL_DIM_LENGTH, POS, NULL, NULL, OFF(initial.length), 0, NULL, 0,
     "single, ring, random: backbone length (default: a newborn's, (l_d - d0)/2)"},
    {"count", CL_K_INT, 0, 1.0, 10000000.0, 0, 0, NULL, NULL, OFF(initial.count), SZ(initial.count),
     NULL, 0, "ring, random: number of cells"},
    {"radius", CL_K_QTY, CL_DIM_LENGTH, POS, NULL, NULL, OFF(initial.radius), 0, NULL, 0,
     "ring: radius of the ring; random: radius of the region (geodesic on a sphere)"},
    {"orientation", CL_K_ENUM, 0, NOLIM, "random|tangential|radial", NULL, OFF(initial.orientation),
     0, NULL, 0, "ring: cell axes (default tangential)"},
    {"cells", CL_K_CELLS, 0, NOLIM, NULL, NULL, -1, 0, NULL, 0,
     "list: [{position: [x, y], angle: a, length: l}, ...]"},
    {NULL}};

static const cl_key stop_keys[] = {
    {"coverage", CL_K_NUMBER, 0, POS, NULL, NULL, OFF(stop.coverage), 0, NULL, 0,
     "stop when total cell area / surface area reaches this"},
    {"cells", CL_K_INT, 0, 1.0, 1e9, 0, 0, NULL, NULL, OFF(stop.cells), SZ(stop.cells), NULL, 0,
     "stop when the colony has this many cells"},
    {"time", CL_K_QTY, CL_DIM_TIME, POS, NULL, NULL, OFF(stop.time), 0, NULL, 0,
     "stop at this simulated time"},
    {"steps", CL_K_INT, 0, 1.0, 1e15, 0, 0, NULL, NULL, OFF(stop.steps), SZ(stop.steps), NULL, 0,
     "stop after this many steps"},
    {NULL}};

static const cl_key output_keys[] = {
    {"frame_every", CL_K_QTY, CL_DIM_TIME, POS, NULL, NULL, OFF(output.frame_every), 0, "1 h", 0,
     "simulated time between particle frames"},
    {"series_every", CL_K_QTY, CL_DIM_TIME, POS, NULL, NULL, OFF(output.series_every), 0, "0.01 h",
     0, "simulated time between time-series rows"},
    {"stress", CL_K_BOOL, 0, NOLIM, NULL, NULL, OFF(output.stress), 0, "false", 0,
     "accumulate per-cell virial stress and write it with each frame"},
    {"analysis_frames", CL_K_BOOL, 0, NOLIM, NULL, NULL, OFF(output.analysis_frames), 0, "false", 0,
     "also write a particle frame at every analysed frame (pictures at the coverage targets)"},
    {NULL}};

/* "order|velocity|..." and the default, every one but defects: "[order,
 * velocity, ..., ]" (a trailing comma is valid in a YAML flow list), from
 * core/scene.h's lists. */
#define OBS_NAME(id, name) "|" #name
#define OBS_ITEM(id, name) #name ", "
#define OBSERVABLE_NAMES ("" CL_OBSERVABLES(OBS_NAME) + 1)
#define DEFAULT_OBSERVABLES "[" CL_OBSERVABLES_DEFAULT(OBS_ITEM) "]"

/* analysis.defects: the defect analysis' parameters (analysis/defects.h,
 * docs/model.md). None has a default in the table: 0 stands for the one
 * derived from d0, so the canonical JSON names only what a scene gave. */
static const cl_key defects_keys[] = {
    {"radius", CL_K_QTY, CL_DIM_LENGTH, POS, NULL, NULL, OFF(analysis.defects.radius), 0, NULL, 0,
     "coarse-graining radius r_c of the director (default 3 d0)"},
    {"spacing", CL_K_QTY, CL_DIM_LENGTH, POS, NULL, NULL, OFF(analysis.defects.spacing), 0, NULL, 0,
     "mesh spacing h, at most the radius (default radius/2)"},
    {"cover", CL_K_NUMBER, 0, 0.0, 1.0, 1, 0, NULL, NULL, OFF(analysis.defects.cover), 0, NULL, 0,
     "least covered fraction of a node's disc for the node to be defined (default 0.5)"},
    {"merge", CL_K_QTY, CL_DIM_LENGTH, POS, NULL, NULL, OFF(analysis.defects.merge), 0, NULL, 0,
     "local defects closer than this are merged (default: the radius)"},
    {"ring", CL_K_QTY, CL_DIM_LENGTH, POS, NULL, NULL, OFF(analysis.defects.ring), 0, NULL, 0,
     "radius of the ring that orients +1/2 and classifies +1 defects (default: the radius)"},
    {NULL}};

static const cl_key analysis_keys[] = {
    {"coverages", CL_K_NUMLIST, 0, POS, NULL, NULL, OFF(analysis.coverages),
     (int)OFF(analysis.ncoverages), "[0.2, 0.4, 0.6, 0.8, 1.0]", 0,
     "analyse at the first step where coverage reaches each of these (at most 16; [] for none)"},
    {"every", CL_K_QTY, CL_DIM_TIME, POS, NULL, NULL, OFF(analysis.every), 0, NULL, 0,
     "also analyse every this much simulated time"},
    {"observables", CL_K_ENUMSET, 0, NOLIM, OBSERVABLE_NAMES, NULL, OFF(analysis.observables), 0,
     DEFAULT_OBSERVABLES, 0,
     "what to compute (pressure switches on the per-cell virial; defects, never on by default, "
     "finds the director's topological defects)"},
    {"slices", CL_K_INT, 0, 1.0, 10000.0, 0, 0, NULL, NULL, OFF(analysis.slices),
     SZ(analysis.slices), "20", 0,
     "number of slices: equal-area on a sphere, rings inside a wall, bins in x in a channel"},
    {"bin_width", CL_K_QTY, CL_DIM_LENGTH, POS, NULL, NULL, OFF(analysis.bin_width), 0, "2 um", 0,
     "free colony: width of the rings in r"},
    {"velocity_window", CL_K_QTY, CL_DIM_TIME, NONNEG, NULL, NULL, OFF(analysis.velocity_window), 0,
     "0.05 h", 0,
     "velocities and rotation rates are running averages over this time (0 s: the last step's)"},
    {"bulk_min_coverage", CL_K_NUMBER, 0, NONNEG, NULL, NULL, OFF(analysis.bulk_min_coverage), 0,
     "0.6", 0, "frames at or above this coverage give rho_dot/rho"},
    {"defects", CL_K_MAP, 0, NOLIM, NULL, defects_keys, OFF(analysis.defects.on), 0, NULL, 0,
     "parameters of the defects observable (analysis.observables must name it)"},
    {NULL}};

static const cl_key scene_keys[] = {
    {"name", CL_K_STRING, 0, NOLIM, NULL, NULL, OFF(name), SZ(name), "scene", 0,
     "a name for the run"},
    {"seed", CL_K_INT, 0, 0.0, 18446744073709551615.0, 0, 0, NULL, NULL, OFF(seed), SZ(seed), "1",
     0, "random seed"},
    {"surface", CL_K_MAP, 0, NOLIM, NULL, surface_keys, -1, 0, NULL, 1, "the surface"},
    {"cells", CL_K_MAP, 0, NOLIM, NULL, cells_keys, -1, 0, NULL, 0, "cell shape and drag"},
    {"effects", CL_K_MAP, 0, NOLIM, NULL, effects_keys, -1, 0, NULL, 1,
     "the effects to run; only those listed run"},
    {"integrator", CL_K_MAP, 0, NOLIM, NULL, integrator_keys, -1, 0, NULL, 0, "time stepping"},
    {"guards", CL_K_MAP, 0, NOLIM, NULL, guards_keys, -1, 0, NULL, 0,
     "run-time checks that stop an unstable run"},
    {"neighbours", CL_K_MAP, 0, NOLIM, NULL, neighbours_keys, -1, 0, NULL, 0, "neighbour search"},
    {"initial", CL_K_MAP, 0, NOLIM, NULL, initial_keys, -1, 0, NULL, 1, "initial condition"},
    {"stop", CL_K_MAP, 0, NOLIM, NULL, stop_keys, -1, 0, NULL, 1,
     "stop conditions (the first one met ends the run)"},
    {"output", CL_K_MAP, 0, NOLIM, NULL, output_keys, -1, 0, NULL, 0, "output cadence"},
    {"analysis", CL_K_MAP, 0, NOLIM, NULL, analysis_keys, OFF(analysis.on), 0, NULL, 0,
     "analysed frames: per-cell observables and per-slice tables (see schemas/result-h5.md)"},
    {NULL}};

const cl_key *cl_scene_key_table(void)
{
    static pthread_once_t once = PTHREAD_ONCE_INIT;
    pthread_once(&once, fill_effects_keys);
    return scene_keys;
}

const cl_key *cl_key_find(const cl_key *table, const char *name)
{
    for (const cl_key *k = table; k->name; k++)
        if (strcmp(k->name, name) == 0) return k;
    return NULL;
}
