/* sim.h: a running simulation and its time-step loop.
 *
 * An effect (effects/) is a table of stage functions. Compiling a scene
 * (effects/registry.c) adds each listed effect's functions to per-stage
 * arrays once; cl_sim_step then walks only those arrays:
 *
 *   zero F, T -> FORCE -> CONSTRAIN -> explicit Euler move -> GROW
 *            -> TOPOLOGY -> POST -> t += dt -> neighbour list upkeep
 *
 * Every per-cell loop lives inside one stage function, so an effect a scene
 * does not list costs nothing, and the core has no branch on it. */
#ifndef CL_SIM_H
#define CL_SIM_H
#include "cells.h"
#include "error.h"
#include "neighbour.h"
#include "scene.h"
#include <stdint.h>

#define CL_EFFECT_API_VERSION 1
#define CL_MAX_EFFECTS 16
#define CL_SORT_MIN_CELLS 1024
#define CL_SORT_EVERY_BUILDS 16

typedef struct cl_sim cl_sim;
typedef void (*cl_stage_fn)(void *ctx, cl_sim *sim);
typedef enum { CL_STAGE_FORCE, CL_STAGE_CONSTRAIN, CL_STAGE_GROW, CL_STAGE_TOPOLOGY, CL_STAGE_POST, CL_NSTAGES } cl_stage;

enum { CL_NEEDS_NEIGHBOURS = 1u << 0 };

typedef struct cl_effect_ops {
    int version;            /* CL_EFFECT_API_VERSION */
    const char *name;
    unsigned needs;         /* CL_NEEDS_* */
    /* Checks the scene, allocates *ctx, and may replace entries of stage[]
     * (a copy of the table's own) with variants specialised for the scene;
     * may be NULL. */
    int (*init)(cl_sim *sim, void **ctx, cl_stage_fn stage[CL_NSTAGES], cl_error *err);
    cl_stage_fn stage[CL_NSTAGES];
    void (*fini)(void *ctx);
} cl_effect_ops;

struct cl_sim {
    const cl_scene *scene;
    cl_cells c;
    double t, dt;
    uint64_t step, next_id, removed, divisions;
    double d0, drag;
    struct { cl_stage_fn fn; void *ctx; } stage[CL_NSTAGES][CL_MAX_EFFECTS];
    int nstage[CL_NSTAGES];
    const cl_effect_ops *effect[CL_MAX_EFFECTS];
    void *effect_ctx[CL_MAX_EFFECTS];
    int neffects;
    int use_nlist, topology_changed;
    int failed_alloc;       /* an effect ran out of memory this step */
    int overflow;           /* a force too large for the fixed-point sums: unstable */
    int rebuild_due;        /* a removal: rebuild the neighbour list after this step */
    uint64_t sorted_at;     /* nl.builds at the last spatial sort */
    uint64_t sorted_patches; /* nl.patches then */
    cl_nlist nl;
    /* Per-cell virial sum W_i = sum_j (c_ij - x_i) (x) F_ij (9 per cell,
     * row-major), kept only when the scene asks for stress. */
    int want_virial;
    double *virial;
    size_t virial_cap;
    double ref_area;        /* the coverage's denominator; 0 when undefined */
};

/* Sets up an empty simulation of the scene (no effects yet). */
int cl_sim_init(cl_sim *s, const cl_scene *scene, cl_error *err);
int cl_sim_add_effect(cl_sim *s, const cl_effect_ops *ops, cl_error *err);
/* Call after effects are added and cells placed: builds the neighbour list. */
int cl_sim_ready(cl_sim *s, cl_error *err);
int cl_sim_step(cl_sim *s, cl_error *err);
void cl_sim_free(cl_sim *s);

double cl_sim_total_area(const cl_sim *s);
/* Total area over the reference area; 0 where there is none. */
double cl_sim_coverage(const cl_sim *s);
/* Topology changes that keep the neighbour list in step (effects call these). */
void cl_sim_cell_divided(cl_sim *s, size_t i, size_t m, double mother_half_length);
void cl_sim_remove_cell(cl_sim *s, size_t k);
/* A fresh cell id and its growth rate, drawn from (seed, id). */
uint64_t cl_sim_new_id(cl_sim *s);
double cl_sim_growth_rate(const cl_sim *s, uint64_t id);
/* Index of the first cell with a non-finite field, or -1. */
long cl_sim_find_nonfinite(const cl_sim *s);
/* SHA-256 of the canonical state: step, time, counters, and every cell's
 * id, parent, position, axis, length, growth rate and birth time, cells in
 * ascending id, numbers as little-endian IEEE 754 bytes. */
void cl_sim_digest(const cl_sim *s, unsigned char out[32]);
#endif
