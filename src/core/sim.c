/* sim.c: a simulation's life (init, effects, ready, step, free) and the step
 * loop of sim.h. It also owns what must not depend on memory order or
 * threads: the total area (lengths summed in 2^-32 um fixed point) and the
 * digest (cells by ascending id, -0 as +0). An error found after the move
 * (memory, overflow, guards) is returned once step and time have advanced:
 * after any error the simulation is fit only to be freed. */
#include "sim.h"
#include "fastmath.h"
#include "rng.h"
#include "sha256.h"
#include "threads.h"
#include "vec3.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int cl_sim_init(cl_sim *s, const cl_scene *scene, cl_error *err)
{
    memset(s, 0, sizeof *s);
    s->scene = scene;
    s->dt = s->dt_next = scene->integrator.dt;
    s->d0 = scene->cells.diameter;
    s->drag = scene->cells.drag;
    s->next_id = 1;
    s->want_virial = scene->output.stress;
    s->ref_area = cl_scene_reference_area(scene);
    if (cl_cells_reserve(&s->c, 64) != 0) return cl_fail(err, CL_ENOMEM, "out of memory for cells");
    cl_nlist_init(&s->nl, s->d0, scene->neighbours.skin, scene->surface.kind == CL_SURFACE_SPHERE,
                  scene->channel.on, scene->channel.period);
    return 0;
}

int cl_sim_add_effect(cl_sim *s, const cl_effect_ops *ops, cl_error *err)
{
    if (ops->version != CL_EFFECT_API_VERSION)
        return cl_fail(err, CL_EINTERNAL, "effect '%s' was built for effect API %d, not %d",
                       ops->name, ops->version, CL_EFFECT_API_VERSION);
    if (s->neffects == CL_MAX_EFFECTS) return cl_fail(err, CL_EINTERNAL, "too many effects");
    void *ctx = NULL;
    cl_stage_fn stage[CL_NSTAGES];
    for (int st = 0; st < CL_NSTAGES; st++) stage[st] = ops->stage[st];
    if (ops->init) {
        int rc = ops->init(s, &ctx, stage, err);
        if (rc != 0) return rc;
    }
    s->effect[s->neffects] = ops;
    s->effect_ctx[s->neffects] = ctx;
    s->neffects++;
    for (int st = 0; st < CL_NSTAGES; st++) {
        if (!stage[st]) continue;
        int k = s->nstage[st]++;
        s->stage[st][k].fn = stage[st];
        s->stage[st][k].ctx = ctx;
    }
    if (ops->needs & CL_NEEDS_NEIGHBOURS) s->use_nlist = 1;
    return 0;
}

static int ensure_virial(cl_sim *s)
{
    if (!s->want_virial || s->c.n <= s->virial_cap) return 0;
    size_t cap = s->c.cap;
    double *v = realloc(s->virial, 9 * cap * sizeof *v);
    if (!v) return -1;
    /* zero, not garbage, until the first force evaluation fills it (a
     * frame analysed at step 0 reads it: uninitialised, its pressure could
     * be NaN, which the database refuses) */
    memset(v + 9 * s->virial_cap, 0, 9 * (cap - s->virial_cap) * sizeof *v);
    s->virial = v;
    s->virial_cap = cap;
    return 0;
}

int cl_sim_ready(cl_sim *s, cl_error *err)
{
    if (ensure_virial(s) != 0) return cl_fail(err, CL_ENOMEM, "out of memory for stresses");
    if (!s->use_nlist) return 0;
    if (cl_nlist_build(&s->nl, &s->c) != 0)
        return cl_fail(err, CL_ENOMEM, "out of memory for neighbour lists");
    /* cells placed (or restored) in any order: close in space, close in memory from the start */
    if (s->c.n >= CL_SORT_MIN_CELLS) {
        if (cl_cells_permute(&s->c, s->nl.bin_order) != 0 || cl_nlist_build(&s->nl, &s->c) != 0)
            return cl_fail(err, CL_ENOMEM, "out of memory sorting cells");
        s->sorted_at = s->nl.builds;
        s->sorted_patches = s->nl.patches;
    }
    return 0;
}

double cl_sim_time_after_step(const cl_sim *s)
{
    return cl_integrator_variable(s->scene->integrator.method) ? s->t + s->dt
                                                               : (double)(s->step + 1) * s->dt;
}

/* Time after a step of dt: summed at a variable dt (landing exactly on
 * t_end when within rounding of it), step * dt at a fixed one. */
static void advance_time(cl_sim *s, double dt)
{
    if (cl_integrator_variable(s->scene->integrator.method)) {
        s->t += dt;
        if (s->t_end > 0 && fabs(s->t - s->t_end) <= 1e-12 * s->t_end) s->t = s->t_end;
        s->dt = s->dt_next;
    } else {
        s->t = (double)s->step * s->dt;
    }
}

/* Keeps the neighbour list valid for the cells' new positions and ids
 * (refreshing the cells that moved too far), and now and then puts cells
 * that are close in space close in memory: after many rebuilds, or once
 * many newborns were appended. */
static int neighbour_upkeep(cl_sim *s, cl_error *err)
{
    cl_cells *c = &s->c;
    size_t grown = (size_t)(s->nl.patches - s->sorted_patches);
    /* on threads sooner, and below CL_SORT_MIN_CELLS too: each thread's
     * share of the pairs should be between its own cells, and the newborns
     * appended at the end are anywhere in space */
    const int threaded = cl_threads_for(c->n) > 1;
    size_t many =
        threaded ? (c->n / 64 > 64 ? c->n / 64 : 64) : (c->n / 8 > 1024 ? c->n / 8 : 1024);
    int sort_due = (threaded || c->n >= CL_SORT_MIN_CELLS) &&
                   (s->nl.builds - s->sorted_at >= CL_SORT_EVERY_BUILDS || grown >= many);
    if (!sort_due && !s->rebuild_due) {
        if (cl_nlist_update(&s->nl, c) != 0)
            return cl_fail(err, CL_ENOMEM, "out of memory for neighbour lists");
        return 0;
    }
    s->rebuild_due = 0;
    if (cl_nlist_build(&s->nl, c) != 0)
        return cl_fail(err, CL_ENOMEM, "out of memory for neighbour lists");
    if (sort_due) {
        if (cl_cells_permute(c, s->nl.bin_order) != 0 || cl_nlist_build(&s->nl, c) != 0)
            return cl_fail(err, CL_ENOMEM, "out of memory sorting cells");
        s->sorted_at = s->nl.builds;
        s->sorted_patches = s->nl.patches;
    }
    return 0;
}

/* One step, in the order sim.h shows. */
int cl_sim_step(cl_sim *s, cl_error *err)
{
    /* the contacts are watched every step at a variable dt, every 8th at a fixed one */
    const cl_scene *sc = s->scene;
    s->watch_due = cl_integrator_variable(sc->integrator.method) || (s->step & 7) == 0;
    /* a fixed explicit step whose bound has passed the limit: is it unstable? */
    s->mode_due = s->watch_due && s->step % CL_MODE_EVERY == 0 &&
                  !(cl_integrators[sc->integrator.method].flags &
                    (CL_INTEGRATOR_VARIABLE_DT | CL_INTEGRATOR_A_STABLE)) &&
                  s->guard.stability_bound > sc->guards.stability;
    if (s->mode_due) {
        cl_fastest_mode_prepare(&s->mode, s); /* out of memory: jac.failed, reported below */
        s->report.record_next = &s->mode.jac;
    }
    int rc = cl_integrate(s, err);
    if (rc) return rc;
    /* before divisions and removals renumber the cells the linearisation names */
    if (s->mode_due) {
        s->mode_rate = s->mode.jac.failed ? -1.0 : cl_fastest_mode_rate(&s->mode, s, &s->mode.jac);
        cl_mode_scratch_free(&s->mode); /* needed once in CL_MODE_EVERY steps: not kept */
    }
    const double dt = s->dt;
    cl_stages_run(s, CL_STAGE_GROW);
    s->topology_changed = 0;
    cl_stages_run(s, CL_STAGE_TOPOLOGY);
    cl_stages_run(s, CL_STAGE_POST);
    s->step++;
    advance_time(s, dt);
    if (s->failed_alloc)
        return cl_fail(err, CL_ENOMEM, "out of memory at step %llu", (unsigned long long)s->step);
    if (s->topology_changed && ensure_virial(s) != 0)
        return cl_fail(err, CL_ENOMEM, "out of memory for stresses");
    if (s->overflow)
        return cl_fail(err, CL_ENUMERIC,
                       "numerical failure at step %llu: a contact force or torque exceeded 1e9 pN "
                       "(the step is far too large for the contact stiffness; lower dt)",
                       (unsigned long long)s->step);
    if ((rc = cl_guards_check_step(s, dt, err)) != 0) return rc;
    return s->use_nlist ? neighbour_upkeep(s, err) : 0;
}

void cl_sim_free(cl_sim *s)
{
    for (int k = 0; k < s->neffects; k++)
        if (s->effect[k]->fini) s->effect[k]->fini(s->effect_ctx[k]);
    cl_cells_free(&s->c);
    cl_nlist_free(&s->nl);
    free(s->virial);
    free(s->report.rate);
    cl_integrator_scratch_free(&s->integrator_scratch);
    cl_mode_scratch_free(&s->mode);
    memset(s, 0, sizeof *s);
}

/* The sum over cells [lo, hi) of llrint(l * 2^32). Below 2^51 in magnitude
 * adding 1.5 * 2^52 rounds a double to a whole number as llrint does (to
 * nearest, ties to even) and leaves it in the low bits, a form the
 * compiler vectorises; any length beyond that (far beyond a cell's) takes
 * llrint itself. */
CL_VECTOR_CLONES static int64_t fixed_length_sum(const double *restrict l, size_t lo, size_t hi)
{
    const double magic = 0x1.8p52;
    uint64_t sum = 0, magic_bits;
    memcpy(&magic_bits, &magic, sizeof magic_bits);
    int big = 0;
    for (size_t i = lo; i < hi; i++) {
        const double v = l[i] * 4294967296.0, y = v + magic;
        uint64_t bits;
        memcpy(&bits, &y, sizeof bits);
        sum += bits - magic_bits;
        big |= !(fabs(v) < 0x1p51);
    }
    if (big) {
        int64_t exact = 0;
        for (size_t i = lo; i < hi; i++) exact += (int64_t)llrint(l[i] * 4294967296.0);
        return exact;
    }
    return (int64_t)sum;
}

/* The sum of lengths in fixed point (2^-32 um), exact and so independent
 * of the order of the cells (and of the threads that share it): the
 * coverage that stops a run cannot depend on memory order. The runner
 * takes it after every step, so it is split like the step's loops. */
double cl_sim_total_area(const cl_sim *s)
{
    const size_t n = s->c.n;
    const double *l = s->c.l;
    const int nt = cl_threads_for(n);
    int64_t sum = 0;
    if (nt > 1) {
#pragma omp parallel num_threads(nt) reduction(+ : sum)
        {
            const size_t t = (size_t)cl_thread_id(), m = (size_t)cl_thread_count();
            sum += fixed_length_sum(l, n * t / m, n * (t + 1) / m);
        }
    } else sum = fixed_length_sum(l, 0, n);
    return (double)s->c.n * cl_cell_area(0.0, s->d0) + s->d0 * ((double)sum / 4294967296.0);
}

double cl_sim_coverage(const cl_sim *s)
{
    return s->ref_area > 0.0 ? cl_sim_total_area(s) / s->ref_area : 0.0;
}

uint64_t cl_sim_new_id(cl_sim *s) { return s->next_id++; }

void cl_sim_cell_divided(cl_sim *s, size_t i, size_t m, double h)
{
    s->topology_changed = 1;
    if (s->use_nlist && cl_nlist_divided(&s->nl, &s->c, i, m, h) != 0) s->failed_alloc = 1;
}

void cl_sim_remove_cell(cl_sim *s, size_t k)
{
    cl_cells_remove(&s->c, k);
    s->removed++;
    s->topology_changed = 1;
    s->rebuild_due = 1; /* removals renumber cells: rebuild rather than patch twice */
}

double cl_sim_growth_rate(const cl_sim *s, uint64_t id)
{
    const cl_scene *sc = s->scene;
    if (!sc->growth.on) return 0.0;
    cl_rng4 r = cl_philox(sc->seed, id, 0, CL_RNG_GROWTH_RATE);
    double u = cl_u01_53(r.v[0], r.v[1]);
    return sc->growth.rate * (1.0 + sc->growth.spread * (2.0 * u - 1.0));
}

static void put_u64(cl_sha256 *h, uint64_t v)
{
    unsigned char b[8];
    for (int k = 0; k < 8; k++) b[k] = (unsigned char)(v >> (8 * k));
    cl_sha256_update(h, b, 8);
}

static void put_f64(cl_sha256 *h, double v)
{
    uint64_t bits;
    if (v == 0.0) v = 0.0; /* -0 and +0 are the same state */
    memcpy(&bits, &v, 8);
    put_u64(h, bits);
}

typedef struct {
    uint64_t id;
    size_t i;
} id_index;
static int by_id(const void *a, const void *b)
{
    uint64_t x = ((const id_index *)a)->id, y = ((const id_index *)b)->id;
    return x < y ? -1 : (x > y);
}

int cl_sim_digest(const cl_sim *s, unsigned char out[32])
{
    const cl_cells *c = &s->c;
    id_index *order = malloc((c->n ? c->n : 1) * sizeof *order);
    if (!order) return CL_ENOMEM; /* never a digest of the counters alone */
    cl_sha256 h;
    cl_sha256_init(&h);
    cl_sha256_update(&h, "colony-state-v1", 15);
    put_u64(&h, s->step);
    put_f64(&h, s->t);
    put_u64(&h, c->n);
    put_u64(&h, s->next_id);
    put_u64(&h, s->removed);
    for (size_t i = 0; i < c->n; i++) {
        order[i].id = c->id[i];
        order[i].i = i;
    }
    qsort(order, c->n, sizeof *order, by_id);
    /* each cell: its fields marked CL_CELL_DIGEST, in cell_fields.def's order */
#define PUT_VALUE(v) _Generic((v), uint64_t : put_u64, double : put_f64)(&h, (v))
#define CL_CELL_FIELD(name, ctype, comp, flags, ckpt, elem, unit, doc) \
    if ((flags)&CL_CELL_DIGEST)                                        \
        for (size_t d = 0; d < (comp); d++) PUT_VALUE(c->name[(comp)*i + d]);
    for (size_t k = 0; k < c->n; k++) {
        size_t i = order[k].i;
#include "cell_fields.def"
    }
#undef CL_CELL_FIELD
#undef PUT_VALUE
    free(order);
    cl_sha256_final(&h, out);
    return 0;
}
