/* sim.h: a running simulation and its time-step loop.
 *
 * An effect (effects/) is a table of stage functions. Compiling a scene
 * (effects/registry.c) adds each listed effect's functions to per-stage
 * arrays once; cl_sim_step then walks only those arrays:
 *
 *   zero F, T -> FORCE -> CONSTRAIN -> move -> GROW
 *            -> TOPOLOGY -> POST -> t += dt -> guards -> neighbour list upkeep
 *
 * The move is the scene's integrator (integrator.c): explicit Euler; Heun
 * (FORCE and CONSTRAIN run twice, at the start and at the Euler predictor);
 * adaptive Heun, which repeats a step at a smaller dt when its error
 * estimate exceeds the tolerance; Euler at a stability-bounded dt; or the
 * linearly implicit step, which also asks the contacts for their
 * linearisation (jac_on).
 * Every per-cell loop lives inside one stage function, so an effect a scene
 * does not list costs nothing, and the core has no branch on it. */
#ifndef CL_SIM_H
#define CL_SIM_H
#include "cells.h"
#include "error.h"
#include "neighbour.h"
#include "scene.h"
#include <stdint.h>
#include <stdlib.h>

#define CL_EFFECT_API_VERSION 1
#define CL_MAX_EFFECTS 16
#define CL_SORT_MIN_CELLS 1024
#define CL_SORT_EVERY_BUILDS 16

typedef struct cl_sim cl_sim;
typedef void (*cl_stage_fn)(void *ctx, cl_sim *sim);
typedef enum { CL_STAGE_FORCE, CL_STAGE_CONSTRAIN, CL_STAGE_GROW, CL_STAGE_TOPOLOGY, CL_STAGE_POST, CL_NSTAGES } cl_stage;

enum { CL_NEEDS_NEIGHBOURS = 1u << 0 };

/* What one force evaluation saw. Contact relaxation rates (1/h) bracket
 * the fastest mode of the linearised contact dynamics, lambda: the fastest
 * single contact (the rate at which that pair's overlap would relax alone)
 * is a lower bound, and the largest cell sum over its contacts (s->rate,
 * Gershgorin) an upper bound. An explicit step is unstable past
 * dt * lambda = 2, so dt * pair_rate > 2 is surely unstable (the guard) and
 * dt * rate < 2 surely stable (what the variable steps keep to). Also the
 * largest overlaps between cells and with the wall, with their cells. */
typedef struct {
    double pair_rate, pair_overlap;
    uint64_t pair_i, pair_j;
    double rate;
    uint64_t rate_i;
    double overlap;
    uint64_t overlap_i, overlap_j;
    double wall_overlap;
    uint64_t wall_i;
} cl_contact_watch;

/* The guards' figures over the run so far (written into the results). */
typedef struct {
    double stability;       /* largest dt * pair_rate (a lower bound on dt * lambda) */
    uint64_t stability_step;
    double stability_bound; /* largest dt * rate (an upper bound) */
    double overlap;         /* largest overlap, um */
    uint64_t overlap_step;
    double radius_error;    /* worst | |x| - R | (sphere) or |z| (plane), um */
    double axis_error;      /* worst | |u| - 1 | */
    double dt_lo, dt_hi;    /* smallest and largest step taken, h */
    uint64_t rejected;      /* adaptive: steps repeated at a smaller dt; euler_stable: re-evaluated at a stiffer bound */
    uint64_t floored;       /* adaptive: steps kept at dt_min with an error above the tolerance;
                               implicit: steps whose linear solve stopped short of its tolerance */
    uint64_t iterations;    /* implicit: conjugate-gradient iterations, all steps */
} cl_guard_record;


/* One contact's linearisation for the implicit step (integrator.c): the
 * normal N (from j to i), the lever arms from each centre to the contact
 * point, and the stiffness k = dF/dh; j = CL_JAC_WALL for the wall. */
#define CL_JAC_WALL UINT32_MAX
typedef struct { uint32_t i, j; double k, N[3], ri[3], rj[3]; } cl_jac_entry;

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
    double t, dt;           /* dt: the step being taken (adaptive: the next one between steps) */
    uint64_t step, next_id, removed, divisions;
    uint64_t draw;          /* key of the random draws of the current attempt (= step at a fixed dt) */
    double dt_next;         /* the integrator's choice for the next step */
    double t_end;           /* variable steps: do not step past this time (0: no limit) */
    cl_contact_watch watch; /* this step's contacts, when watch_due */
    int watch_due;          /* compute the watch this step (every step at a variable dt, every 8th at a fixed one) */
    cl_guard_record guard;
    struct { double *x0, *u0, *l0, *v1, *w1, *k1, *k2, *vir1; size_t cap; } scratch; /* integrator.c */
    /* the implicit step: contacts record their linearisation when jac_on */
    int jac_on;
    cl_jac_entry *jac;
    size_t njac, jac_cap;
    int jac_failed;
    double *cg;             /* the implicit step's solver vectors */
    size_t cg_cap;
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
    double *rate;           /* per cell: its contacts' summed relaxation rate, 1/h (contact.c) */
    size_t rate_cap;
    double ref_area;        /* the coverage's denominator; 0 when undefined */
};

/* Records a contact's linearisation (when the implicit step asks: jac_on). */
static inline void cl_sim_record_contact(cl_sim *s, uint32_t i, uint32_t j, double k, const double N[3], const double ri[3], const double rj[3])
{
    if (s->njac == s->jac_cap) {
        size_t cap = s->jac_cap ? 2 * s->jac_cap : 1024;
        cl_jac_entry *p = (cl_jac_entry *)realloc(s->jac, cap * sizeof *p);
        if (!p) { s->jac_failed = 1; return; }
        s->jac = p;
        s->jac_cap = cap;
    }
    cl_jac_entry *e = &s->jac[s->njac++];
    e->i = i; e->j = j; e->k = k;
    for (int d = 0; d < 3; d++) { e->N[d] = N[d]; e->ri[d] = ri[d]; e->rj[d] = rj ? rj[d] : 0.0; }
}

/* Sets up an empty simulation of the scene (no effects yet). */
int cl_sim_init(cl_sim *s, const cl_scene *scene, cl_error *err);
int cl_sim_add_effect(cl_sim *s, const cl_effect_ops *ops, cl_error *err);
/* Call after effects are added and cells placed: builds the neighbour list. */
int cl_sim_ready(cl_sim *s, cl_error *err);
int cl_sim_step(cl_sim *s, cl_error *err);
/* Zeroes forces, torques and virials and runs the FORCE and CONSTRAIN
 * stages at the current state (s->watch records the contacts). */
void cl_sim_evaluate_forces(cl_sim *s);
/* Brings the neighbour list up to date (refreshes the cells that moved too far). */
void cl_sim_refresh_neighbours(cl_sim *s);
/* The move of one step (integrator.c); sets s->dt to the step taken and
 * s->dt_next to the next one. */
int cl_integrate(cl_sim *s, cl_error *err);
/* The invariants checked now and then (cheap, O(N)): any non-finite field,
 * | |x| - R | on a sphere or |z| on the plane, | |u| - 1 |. Updates
 * s->guard and fails with CL_ENUMERIC naming the cell when one is broken. */
int cl_sim_check_invariants(cl_sim *s, cl_error *err);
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
 * ascending id, numbers as little-endian IEEE 754 bytes. */
void cl_sim_digest(const cl_sim *s, unsigned char out[32]);
#endif
