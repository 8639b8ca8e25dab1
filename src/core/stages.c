/* stages.c: the effects' stage functions run over a simulation (stages.h). */
#include "stages.h"
#include "sim.h"
#include "threads.h"
#include <stdlib.h>
#include <string.h>

void cl_stages_run(cl_sim *s, cl_stage st)
{
    for (int k = 0; k < s->nstage[st]; k++) s->stage[st][k].fn(s->stage[st][k].ctx, s);
}

/* The per-cell rates the contacts add to on a watched evaluation, zeroed;
 * out of memory, none (the contacts then flag failed_alloc). */
static void zero_contact_rates(cl_sim *s)
{
    cl_contact_report *r = &s->report;
    const cl_cells *c = &s->c;
    if (c->n > r->rate_cap || !r->rate) {
        size_t cap = c->cap > c->n ? c->cap : c->n;
        double *p = realloc(r->rate, (cap ? cap : 1) * sizeof *p);
        if (p) {
            r->rate = p;
            r->rate_cap = cap;
        } else {
            free(r->rate);
            r->rate = NULL;
            r->rate_cap = 0;
            s->failed_alloc = 1;
        }
    }
    if (r->rate) memset(r->rate, 0, c->n * sizeof *r->rate);
}

/* The largest cell sum of contact rates into the watch (the first such cell). */
static void watch_fastest_cell(cl_sim *s)
{
    const cl_cells *c = &s->c;
    const double *rate = s->report.rate;
    for (size_t i = 0; i < c->n; i++)
        if (rate[i] > s->watch.rate) {
            s->watch.rate = rate[i];
            s->watch.rate_i = c->id[i];
        }
}

void cl_sim_evaluate_forces(cl_sim *s)
{
    cl_cells *c = &s->c;
    const int nt = cl_threads_for(c->n), virial = s->want_virial;
    /* zeroed by the threads that go on to write these cells */
    CL_FOR_CELLS(i, c->n, {
        for (int d = 0; d < 3; d++) c->f[3 * i + d] = c->t[3 * i + d] = 0.0;
        if (virial)
            for (int q = 0; q < 9; q++) s->virial[9 * i + q] = 0.0;
    });
    memset(&s->watch, 0, sizeof s->watch);
    if (s->watch_due) zero_contact_rates(s);
    cl_jacobian *once = s->report.record_next;
    if (once) {
        s->report.jac = once;
        s->report.record_next = NULL;
    }
    cl_stages_run(s, CL_STAGE_FORCE);
    cl_stages_run(s, CL_STAGE_CONSTRAIN);
    if (once) s->report.jac = NULL;
    if (s->watch_due && s->report.rate) watch_fastest_cell(s);
}

void cl_sim_evaluate_linearised(cl_sim *s, cl_jacobian *J)
{
    J->n = 0;
    J->failed = 0;
    s->report.jac = J;
    cl_sim_evaluate_forces(s);
    s->report.jac = NULL;
}

void cl_sim_refresh_neighbours(cl_sim *s)
{
    if (s->use_nlist && cl_nlist_update(&s->nl, &s->c) != 0) s->failed_alloc = 1;
}
