/* scene.h: a decoded scene, in internal units (um, h, Pa; forces in
 * Pa*um^2 = pN). Plain data: input/scene_yaml.c fills it from a YAML file,
 * effects read their parameters from it, the core reads the geometry. */
#ifndef CL_SCENE_H
#define CL_SCENE_H
#include "scene_key.h"
#include <stdint.h>

typedef enum { CL_SURFACE_PLANE = 0, CL_SURFACE_SPHERE = 1 } cl_surface_kind;
typedef enum { CL_NOISE_PER_STEP = 0, CL_NOISE_WHITE = 1 } cl_noise_form;
/* integrator.method: one per line of integrators.def, in its order */
typedef enum {
#define CL_INTEGRATOR(ID, name, step, flags, keys, help) CL_INTEGRATOR_##ID,
#include "integrators.def"
#undef CL_INTEGRATOR
    CL_NINTEGRATORS
} cl_integrator;
typedef enum {
    CL_INIT_SINGLE = 0,
    CL_INIT_LIST = 1,
    CL_INIT_RING = 2,
    CL_INIT_RANDOM = 3
} cl_init_kind;
typedef enum {
    CL_ORIENT_RANDOM = 0,
    CL_ORIENT_TANGENTIAL = 1,
    CL_ORIENT_RADIAL = 2
} cl_orientation;
/* Observables an analysis can compute: X(ID, name) gives the bit CL_OBS_<ID>
 * and the name in analysis.observables (input/scene_schema.c), in this order;
 * analysis/quantities.def says which quantities each computes. The default
 * (analysis.observables not given) is CL_OBSERVABLES_DEFAULT: every one but
 * defects, which a scene asks for by name (analysis/defects.h). */
#define CL_OBSERVABLES_DEFAULT(X) \
    X(ORDER, order)               \
    X(VELOCITY, velocity) X(DENSITY, density) X(PRESSURE, pressure) X(STRAIN, strain)
#define CL_OBSERVABLES(X) CL_OBSERVABLES_DEFAULT(X) X(DEFECTS, defects)
#define CL_OBS_INDEX_(id, name) CL_OBS_INDEX_##id,
enum { CL_OBSERVABLES(CL_OBS_INDEX_) CL_NOBS };
#undef CL_OBS_INDEX_
#define CL_OBS_BIT_(id, name) CL_OBS_##id = 1u << CL_OBS_INDEX_##id,
enum { CL_OBSERVABLES(CL_OBS_BIT_) };
#undef CL_OBS_BIT_

typedef struct {
    double x[3];
    double angle; /* rad, from the local first basis vector toward the second */
    double length;
} cl_init_cell;

typedef struct cl_scene {
    char name[128];
    char source[512]; /* file the scene came from */
    uint64_t seed;

    struct {
        int kind;
        double radius;
    } surface;
    struct {
        double diameter, drag;
    } cells;

    /* Each effect's parameters: its keys, defaults and checks are in
     * effects/<name>.c (effects.def lists the effects). */
    struct {
        int on;
        double rate, spread;
    } growth;
    struct {
        int on;
        double length, tilt;
    } division;
    struct {
        int on;
        double stiffness;
    } contact;
    struct {
        int on;
        int form;
        double amplitude, reference_dt;
    } noise;
    struct {
        int on;
        double period, outlet;
    } channel;
    struct {
        int on;
        double radius, stiffness;
    } wall;

    struct {
        int method;
        double dt, tolerance, dt_min, dt_max, safety;
    } integrator;
    struct {
        double stability, max_overlap;
        double no_progress; /* lifetimes; 0: not given, CL_NO_PROGRESS_LIFETIMES */
    } guards;
    struct {
        double skin;
    } neighbours;

    struct {
        int kind;
        double position[3]; /* single */
        double angle; /* single, rad */
        double length; /* single, ring, random: backbone length */
        int count; /* ring, random */
        double radius; /* ring: radius of the ring; random: radius of the region */
        int orientation; /* ring, random */
        cl_init_cell *cells; /* list */
        int ncells;
    } initial;

    struct {
        double coverage, time;
        long cells, steps;
    } stop;
    struct {
        double frame_every, series_every;
        int stress, analysis_frames;
    } output;
    struct {
        int on;
        double coverages[16]; /* analyse at the first step where coverage reaches each */
        int ncoverages;
        double every; /* and every this much simulated time (0: never) */
        unsigned observables; /* CL_OBS_* bits */
        int slices; /* sphere, inward, channel: number of slices */
        double bin_width; /* free colony: width of the rings in r */
        double bulk_min_coverage; /* frames used for rho_dot/rho */
        double velocity_window; /* running average of v and omega (0: the last step's) */
        struct {
            int on; /* analysis.defects given (the observable is CL_OBS_DEFECTS) */
            double radius, spacing, cover, merge, ring; /* 0: the default for d0 */
        } defects;
    } analysis;
} cl_scene;

/* The defects observable's coarse-graining radius when analysis.defects.radius
 * is not given, in cell diameters d0 (analysis/defects.h, docs/model.md). */
#define CL_DEFECT_RADIUS_D0 3.0

/* The bound guards.no_progress takes when the scene does not give it, in
 * lifetimes of the slowest newborn (cl_scene_slowest_lifetime). */
#define CL_NO_PROGRESS_LIFETIMES 10

void cl_scene_free(cl_scene *s);
/* Area of the surface the coverage is measured against; 0 where there is
 * none (a free colony on the plane). */
double cl_scene_reference_area(const cl_scene *s);
/* The longest backbone the scene starts with or grows to: the division
 * length, or the longest initial cell. */
double cl_scene_longest_cell(const cl_scene *sc);
/* The number of cells the scene starts with. */
long cl_scene_initial_count(const cl_scene *sc);
/* The initial cells' coverage (their area over the reference area; 0 on a
 * free colony). */
double cl_scene_initial_coverage(const cl_scene *sc);
/* Whether cells elongate: effects.growth on with a rate above 0. */
int cl_scene_grows(const cl_scene *sc);
/* The most cells a scene without growth can hold: each initial cell
 * longer than l_d splits, and its pieces again while longer (division
 * conserves tip-to-tip length); the initial count without division. */
double cl_scene_most_cells_without_growth(const cl_scene *sc);
/* The longest a newborn lives: from (l_d - d0)/2 to l_d at the slowest
 * rate a newborn draws, (l_d + d0) / (2 g0 (1 - w)), in hours; INFINITY
 * when the scene does not grow. */
double cl_scene_slowest_lifetime(const cl_scene *sc);
/* Whether every stop the scene gives is on the colony's cells or
 * coverage, so that only its growth can end the run (no stop.time or
 * stop.steps). */
int cl_scene_stops_on_growth_only(const cl_scene *sc);
#endif
