#include "sim.h"
#include "rng.h"
#include "sha256.h"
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
        return cl_fail(err, CL_EINTERNAL, "effect '%s' was built for effect API %d, not %d", ops->name, ops->version, CL_EFFECT_API_VERSION);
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
    if (cl_nlist_build(&s->nl, &s->c) != 0) return cl_fail(err, CL_ENOMEM, "out of memory for neighbour lists");
    /* cells placed (or restored) in any order: close in space, close in memory from the start */
    if (s->c.n >= CL_SORT_MIN_CELLS) {
        if (cl_cells_permute(&s->c, s->nl.bin_order) != 0 || cl_nlist_build(&s->nl, &s->c) != 0)
            return cl_fail(err, CL_ENOMEM, "out of memory sorting cells");
        s->sorted_at = s->nl.builds;
        s->sorted_patches = s->nl.patches;
    }
    return 0;
}

static void run_stage(cl_sim *s, int st)
{
    for (int k = 0; k < s->nstage[st]; k++) s->stage[st][k].fn(s->stage[st][k].ctx, s);
}

void cl_sim_evaluate_forces(cl_sim *s)
{
    cl_cells *c = &s->c;
    memset(c->f, 0, 3 * c->n * sizeof *c->f);
    memset(c->t, 0, 3 * c->n * sizeof *c->t);
    if (s->want_virial) memset(s->virial, 0, 9 * c->n * sizeof *s->virial);
    memset(&s->watch, 0, sizeof s->watch);
    if (s->watch_due && (c->n > s->rate_cap || !s->rate)) {
        size_t cap = c->cap > c->n ? c->cap : c->n;
        double *r = realloc(s->rate, (cap ? cap : 1) * sizeof *r);
        if (r) { s->rate = r; s->rate_cap = cap; }
        else { free(s->rate); s->rate = NULL; s->rate_cap = 0; s->failed_alloc = 1; }
    }
    if (s->watch_due && s->rate) memset(s->rate, 0, c->n * sizeof *s->rate);
    run_stage(s, CL_STAGE_FORCE);
    run_stage(s, CL_STAGE_CONSTRAIN);
    if (s->watch_due && s->rate)
        for (size_t i = 0; i < c->n; i++)
            if (s->rate[i] > s->watch.rate) { s->watch.rate = s->rate[i]; s->watch.rate_i = c->id[i]; }
}

void cl_sim_refresh_neighbours(cl_sim *s)
{
    if (s->use_nlist && cl_nlist_update(&s->nl, &s->c) != 0) s->failed_alloc = 1;
}

double cl_sim_time_after_step(const cl_sim *s)
{
    return cl_integrator_variable(s->scene->integrator.method) ? s->t + s->dt : (double)(s->step + 1) * s->dt;
}

static const char *const method_names[] = {"euler", "heun", "adaptive", "euler_stable", "implicit"};

/* The per-step guards, on what the integrator's force evaluations saw. */
static int check_step(cl_sim *s, double dt, cl_error *err)
{
    const cl_scene *sc = s->scene;
    cl_guard_record *g = &s->guard;
    const cl_contact_watch *w = &s->watch;
    if (g->dt_lo == 0 || dt < g->dt_lo) g->dt_lo = dt;
    if (dt > g->dt_hi) g->dt_hi = dt;
    if (!s->watch_due) return 0;
    double stab = dt * w->pair_rate;
    if (stab > g->stability) { g->stability = stab; g->stability_step = s->step; }
    if (dt * w->rate > g->stability_bound) g->stability_bound = dt * w->rate;
    double deepest = w->overlap > w->wall_overlap ? w->overlap : w->wall_overlap;
    if (deepest > g->overlap) { g->overlap = deepest; g->overlap_step = s->step; }
    char deep[96];
    if (w->wall_overlap > w->overlap) snprintf(deep, sizeof deep, "overlap %.3g d0 between cell %llu and the wall", w->wall_overlap / s->d0, (unsigned long long)w->wall_i);
    else snprintf(deep, sizeof deep, "overlap %.3g d0 between cells %llu and %llu", w->overlap / s->d0, (unsigned long long)w->overlap_i, (unsigned long long)w->overlap_j);
    if (stab > sc->guards.stability && sc->integrator.method != CL_INTEGRATOR_IMPLICIT) {
        double tau_s = 3600.0 / w->pair_rate;
        char pair[96];
        if (w->pair_j == 0) snprintf(pair, sizeof pair, "the contact of cell %llu with the wall", (unsigned long long)w->pair_i);
        else snprintf(pair, sizeof pair, "the contact between cells %llu and %llu", (unsigned long long)w->pair_i, (unsigned long long)w->pair_j);
        if (cl_integrator_variable(sc->integrator.method))
            return cl_fail(err, CL_ENUMERIC,
                           "unstable at step %llu (t = %g h): %s (overlap %.3g d0) relaxes in %.3g s (deepest now: %s), and the %s step "
                           "is at its floor dt_min = %.3g s, %.3g times that (limit guards.stability = %g); lower integrator.dt_min",
                           (unsigned long long)s->step, s->t, pair, w->pair_overlap / s->d0, tau_s, deep, method_names[sc->integrator.method],
                           dt * 3600.0, stab, sc->guards.stability);
        return cl_fail(err, CL_ENUMERIC,
                       "unstable at step %llu (t = %g h): %s (overlap %.3g d0) relaxes in %.3g s (deepest now: %s); the fixed step %.3g s "
                       "(%s) is %.3g times that, over the limit guards.stability = %g: lower integrator.dt or use the adaptive integrator",
                       (unsigned long long)s->step, s->t, pair, w->pair_overlap / s->d0, tau_s, deep, dt * 3600.0, method_names[sc->integrator.method],
                       stab, sc->guards.stability);
    }
    if (sc->guards.max_overlap > 0 && deepest > sc->guards.max_overlap)
        return cl_fail(err, CL_ENUMERIC,
                       "unstable at step %llu (t = %g h): %s exceeds guards.max_overlap = %.3g d0; "
                       "the step %.3g s (%s) may exceed the contact time scale here: lower integrator.dt or use the adaptive integrator",
                       (unsigned long long)s->step, s->t, deep, sc->guards.max_overlap / s->d0, dt * 3600.0, method_names[sc->integrator.method]);
    return 0;
}

int cl_sim_check_invariants(cl_sim *s, cl_error *err)
{
    const cl_cells *c = &s->c;
    const int sphere = s->scene->surface.kind == CL_SURFACE_SPHERE;
    const double R = s->scene->surface.radius;
    double worst_x = 0.0, worst_u = 0.0;
    size_t at_x = 0, at_u = 0;
    for (size_t i = 0; i < c->n; i++) {
        const double *x = c->x + 3 * i, *u = c->u + 3 * i;
        double acc = c->l[i] + c->g[i] + x[0] + x[1] + x[2] + u[0] + u[1] + u[2];
        if (!isfinite(acc))
            return cl_fail(err, CL_ENUMERIC, "numerical failure at step %llu (t = %g h): cell %llu has a non-finite position, axis or length",
                           (unsigned long long)s->step, s->t, (unsigned long long)c->id[i]);
        double ex = sphere ? fabs(cl_norm(x) - R) : fabs(x[2]);
        double eu = fabs(cl_norm(u) - 1.0);
        if (ex > worst_x) { worst_x = ex; at_x = i; }
        if (eu > worst_u) { worst_u = eu; at_u = i; }
    }
    if (worst_x > s->guard.radius_error) s->guard.radius_error = worst_x;
    if (worst_u > s->guard.axis_error) s->guard.axis_error = worst_u;
    if (worst_x > 1e-9 * (sphere ? R : 1.0))
        return cl_fail(err, CL_ENUMERIC, "invariant broken at step %llu (t = %g h): cell %llu is %.3g um off the %s", (unsigned long long)s->step, s->t,
                       (unsigned long long)c->id[at_x], worst_x, sphere ? "sphere" : "plane");
    if (worst_u > 1e-9)
        return cl_fail(err, CL_ENUMERIC, "invariant broken at step %llu (t = %g h): cell %llu has |u| - 1 = %.3g", (unsigned long long)s->step, s->t,
                       (unsigned long long)c->id[at_u], worst_u);
    return 0;
}

int cl_sim_step(cl_sim *s, cl_error *err)
{
    cl_cells *c = &s->c;
    int rc = cl_integrate(s, err);
    if (rc) return rc;
    const double dt = s->dt;
    run_stage(s, CL_STAGE_GROW);
    s->topology_changed = 0;
    run_stage(s, CL_STAGE_TOPOLOGY);
    run_stage(s, CL_STAGE_POST);
    s->step++;
    if (cl_integrator_variable(s->scene->integrator.method)) {
        s->t += dt;
        if (s->t_end > 0 && fabs(s->t - s->t_end) <= 1e-12 * s->t_end) s->t = s->t_end;
        s->dt = s->dt_next;
    } else {
        s->t = (double)s->step * s->dt;
    }
    if (s->failed_alloc) return cl_fail(err, CL_ENOMEM, "out of memory at step %llu", (unsigned long long)s->step);
    if (s->topology_changed && ensure_virial(s) != 0) return cl_fail(err, CL_ENOMEM, "out of memory for stresses");
    if (s->overflow)
        return cl_fail(err, CL_ENUMERIC, "numerical failure at step %llu: a contact force or torque exceeded 1e9 pN (the step is far too large "
                                         "for the contact stiffness; lower dt)", (unsigned long long)s->step);
    if ((rc = check_step(s, dt, err)) != 0) return rc;
    if (s->use_nlist) {
        /* now and then, put cells that are close in space close in memory:
         * after many rebuilds, or once many newborns were appended */
        size_t grown = (size_t)(s->nl.patches - s->sorted_patches);
        int sort_due = c->n >= CL_SORT_MIN_CELLS &&
                       (s->nl.builds - s->sorted_at >= CL_SORT_EVERY_BUILDS || grown >= (c->n / 8 > 1024 ? c->n / 8 : 1024));
        if (!sort_due && !s->rebuild_due) {
            if (cl_nlist_update(&s->nl, c) != 0) return cl_fail(err, CL_ENOMEM, "out of memory for neighbour lists");
        } else {
            s->rebuild_due = 0;
            if (cl_nlist_build(&s->nl, c) != 0) return cl_fail(err, CL_ENOMEM, "out of memory for neighbour lists");
            if (sort_due) {
                if (cl_cells_permute(c, s->nl.bin_order) != 0 || cl_nlist_build(&s->nl, c) != 0)
                    return cl_fail(err, CL_ENOMEM, "out of memory sorting cells");
                s->sorted_at = s->nl.builds;
                s->sorted_patches = s->nl.patches;
            }
        }
    }
    return 0;
}

void cl_sim_free(cl_sim *s)
{
    for (int k = 0; k < s->neffects; k++)
        if (s->effect[k]->fini) s->effect[k]->fini(s->effect_ctx[k]);
    cl_cells_free(&s->c);
    cl_nlist_free(&s->nl);
    free(s->virial);
    free(s->rate);
    free(s->jac);
    free(s->cg);
    free(s->scratch.x0); free(s->scratch.u0); free(s->scratch.l0); free(s->scratch.v1);
    free(s->scratch.w1); free(s->scratch.k1); free(s->scratch.k2); free(s->scratch.vir1);
    memset(s, 0, sizeof *s);
}

/* The sum of lengths in fixed point (2^-32 um), exact and so independent
 * of the order of the cells: the coverage that stops a run cannot depend on
 * memory order. */
double cl_sim_total_area(const cl_sim *s)
{
    int64_t sum = 0;
    for (size_t i = 0; i < s->c.n; i++) sum += (int64_t)llrint(s->c.l[i] * 4294967296.0);
    return (double)s->c.n * cl_cell_area(0.0, s->d0) + s->d0 * ((double)sum / 4294967296.0);
}

double cl_sim_coverage(const cl_sim *s) { return s->ref_area > 0.0 ? cl_sim_total_area(s) / s->ref_area : 0.0; }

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

typedef struct { uint64_t id; size_t i; } id_index;
static int by_id(const void *a, const void *b)
{
    uint64_t x = ((const id_index *)a)->id, y = ((const id_index *)b)->id;
    return x < y ? -1 : (x > y);
}

void cl_sim_digest(const cl_sim *s, unsigned char out[32])
{
    const cl_cells *c = &s->c;
    id_index *order = malloc((c->n ? c->n : 1) * sizeof *order);
    cl_sha256 h;
    cl_sha256_init(&h);
    cl_sha256_update(&h, "colony-state-v1", 15);
    put_u64(&h, s->step);
    put_f64(&h, s->t);
    put_u64(&h, c->n);
    put_u64(&h, s->next_id);
    put_u64(&h, s->removed);
    if (order) {
        for (size_t i = 0; i < c->n; i++) { order[i].id = c->id[i]; order[i].i = i; }
        qsort(order, c->n, sizeof *order, by_id);
        for (size_t k = 0; k < c->n; k++) {
            size_t i = order[k].i;
            put_u64(&h, c->id[i]);
            put_u64(&h, c->parent[i]);
            for (int d = 0; d < 3; d++) put_f64(&h, c->x[3 * i + d]);
            for (int d = 0; d < 3; d++) put_f64(&h, c->u[3 * i + d]);
            put_f64(&h, c->l[i]);
            put_f64(&h, c->g[i]);
            put_f64(&h, c->birth[i]);
        }
        free(order);
    }
    cl_sha256_final(&h, out);
}
