/* sim.h: a running simulation and its time-step loop.
 *
 * An effect (effects/) is a table of stage functions. Compiling a scene
 * (effects/registry.c) adds each listed effect's functions to per-stage
 * arrays once; stages.c runs only those arrays. The step loop,
 * cl_sim_step, owns the order of one step:
 *
 *   move        cl_integrate (integrator.h): the scene's integrator runs
 *               zero F, T -> FORCE -> CONSTRAIN (stages.c) at each state
 *               it needs and moves the cells; sets dt and dt_next
 *   -> GROW -> TOPOLOGY -> POST                           (stages.c)
 *   -> step += 1, t += dt
 *   -> guards on what the step's force evaluations saw     (guards.c)
 *   -> neighbour list upkeep, now and then a spatial sort
 *
 * Calls go one way: sim.c -> integrator.c -> integrate_*.c ->
 * integrator_kit.c, stages.c, and sim.c -> stages.c, guards.c; none calls
 * back into its caller.
 * Every per-cell loop lives inside one stage function, so an effect a scene
 * does not list costs nothing, and the core has no branch on it. */
#ifndef CL_SIM_H
#define CL_SIM_H
#include "cells.h"
#include "contact_report.h"
#include "error.h"
#include "fastest_mode.h"
#include "guards.h"
#include "integrator.h"
#include "neighbour.h"
#include "scene.h"
#include "stages.h"
#include <stdint.h>
#include <stdlib.h>

#define CL_EFFECT_API_VERSION 1
#define CL_MAX_EFFECTS 16
#define CL_SORT_MIN_CELLS 1024
#define CL_SORT_EVERY_BUILDS 16
/* Fixed explicit steps estimate the contacts' fastest mode every this many
 * steps once dt times the watch's upper bound has passed guards.stability
 * (fastest_mode.h: on at most CL_MODE_MAX_CELLS cells). */
#define CL_MODE_EVERY 4096

enum { CL_NEEDS_NEIGHBOURS = 1u << 0 };

typedef struct cl_effect_ops {
    int version; /* CL_EFFECT_API_VERSION */
    const char *name;
    unsigned needs; /* CL_NEEDS_* */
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
    double t, dt; /* dt: the step being taken (variable steps: the next one between) */
    uint64_t step, next_id, removed, divisions;
    uint64_t draw; /* key of the current attempt's random draws (= step at a fixed dt) */
    double dt_next; /* the integrator's choice for the next step */
    double t_end; /* variable steps: do not step past this time (0: no limit) */
    cl_contact_watch watch; /* this step's contacts, when watch_due */
    int watch_due; /* compute the watch this step (set by the step loop) */
    int mode_due; /* also estimate the fastest mode this step (guards.c, fastest_mode.h) */
    double mode_rate; /* its estimate (1/h), -1 out of memory: set after the move */
    cl_mode_scratch mode;
    cl_contact_report report; /* where contacts report rates and linearisations */
    cl_guard_record guard;
    cl_integrator_scratch integrator_scratch; /* the integrator's own buffers */
    double d0, drag;
    struct {
        cl_stage_fn fn;
        void *ctx;
    } stage[CL_NSTAGES][CL_MAX_EFFECTS];
    int nstage[CL_NSTAGES];
    const cl_effect_ops *effect[CL_MAX_EFFECTS];
    void *effect_ctx[CL_MAX_EFFECTS];
    int neffects;
    int use_nlist, topology_changed;
    int failed_alloc; /* an effect ran out of memory this step */
    int overflow; /* a force too large for the fixed-point sums: unstable */
    int rebuild_due; /* a removal: rebuild the neighbour list after this step */
    uint64_t sorted_at; /* nl.builds at the last spatial sort */
    uint64_t sorted_patches; /* nl.patches then */
    cl_nlist nl;
    /* Per-cell virial sum W_i = sum_j (c_ij - x_i) (x) F_ij (9 per cell,
     * row-major), kept only when the scene asks for stress. */
    int want_virial;
    double *virial;
    size_t virial_cap;
    double ref_area; /* the coverage's denominator; 0 when undefined */
};

/* For the contact effects (contact_report.h). The per-cell relaxation
 * rates to add to on a watched evaluation (s->watch_due); NULL when they
 * did not fit in memory. */
static inline double *cl_sim_contact_rates(cl_sim *s) { return s->report.rate; }
/* Whether this evaluation records each contact's linearisation. */
static inline int cl_sim_linearising(const cl_sim *s) { return s->report.jac != NULL; }
/* Records a contact's linearisation (when cl_sim_linearising). */
static inline void cl_sim_record_contact(cl_sim *s, uint32_t i, uint32_t j, double k,
                                         const double N[3], const double ri[3], const double rj[3])
{
    cl_jacobian_record(s->report.jac, i, j, k, N, ri, rj);
}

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
/* Time at the end of the step being taken: (step + 1) dt at a fixed dt. */
double cl_sim_time_after_step(const cl_sim *s);
/* SHA-256 of the canonical state: step, time, counters, and every cell's
 * id, parent, position, axis, length, growth rate and birth time, cells in
 * ascending id, numbers as little-endian IEEE 754 bytes. 0, or CL_ENOMEM
 * (out unset) when the cells' order cannot be allocated. */
int cl_sim_digest(const cl_sim *s, unsigned char out[32]);
#endif
