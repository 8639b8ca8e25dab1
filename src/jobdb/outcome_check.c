/* outcome_check.c: an outcome's figures and slice rows checked for what a
 * run can produce (outcome_check.h). */
#include "outcome_check.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

static int bounded(double x) { return isfinite(x) && fabs(x) <= CL_OUTCOME_MAX_MAGNITUDE; }
/* a figure that may be "not measured" (NaN) but never infinite or huge */
static int bounded_or_nan(double x) { return isnan(x) || bounded(x); }
static int whole_count(double x) { return bounded(x) && x >= 0 && x == floor(x); }

static const char *figure_refused(const cl_outcome *o)
{
    if (!(o->sim_time >= 0) || !bounded(o->sim_time)) return "progress: the simulated time";
    if (!(o->coverage >= 0) || !bounded(o->coverage)) return "progress: the coverage";
    if ((double)o->steps > 9.007199254740992e15 || (double)o->cells > 1e12)
        return "progress: the steps or cells";
    if (!bounded(o->wall_s)) return "timing: the wall time";
    const double v[] = {o->k_g,          o->rho_rate,        o->gamma,         o->density_strain,
                        o->k_g_paper,    o->k_g_euler_lotka, o->stability,     o->max_overlap,
                        o->dt_min,       o->dt_max,          o->rho_rate_bulk, o->rho_rate_paper,
                        o->rho_rate_flux};
    for (size_t k = 0; k < sizeof v / sizeof v[0]; k++)
        if (!bounded_or_nan(v[k])) return "summary or rates: a value infinite or out of range";
    if (!bounded(o->attempt_s) || !(isnan(o->peak_memory_mib) || bounded(o->peak_memory_mib)))
        return "cost: the attempt's time or memory";
    return NULL;
}

static int observable_word(const char *s)
{
    if (!s[0]) return 0;
    for (; *s; s++)
        if (!((*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') || (*s >= '0' && *s <= '9') ||
              *s == '_'))
            return 0;
    return 1;
}

static int row_order(const void *a, const void *b)
{
    const cl_outcome_slice *x = *(const cl_outcome_slice *const *)a,
                           *y = *(const cl_outcome_slice *const *)b;
    if (x->frame != y->frame) return x->frame < y->frame ? -1 : 1;
    if (x->target != y->target) return x->target < y->target ? -1 : 1;
    if (x->slice != y->slice) return x->slice < y->slice ? -1 : 1;
    return strcmp(x->observable, y->observable);
}

/* the first duplicate row (the database keeps one row per frame, target, slice, observable) */
static const cl_outcome_slice *duplicate_row(const cl_outcome *o, int *nomem)
{
    *nomem = 0;
    if (o->nslices < 2) return NULL;
    const cl_outcome_slice **p = malloc(o->nslices * sizeof *p);
    if (!p) {
        *nomem = 1;
        return NULL;
    }
    for (size_t k = 0; k < o->nslices; k++) p[k] = &o->slices[k];
    qsort(p, o->nslices, sizeof *p, row_order);
    const cl_outcome_slice *dup = NULL;
    for (size_t k = 1; k < o->nslices && !dup; k++)
        if (row_order(&p[k - 1], &p[k]) == 0) dup = p[k];
    free(p);
    return dup;
}

int cl_outcome_check(const cl_outcome *o, const char *file, cl_error *err)
{
    const char *why = figure_refused(o);
    if (why)
        return cl_fail_at(err, CL_EINPUT, file, 0, 0, "refused: %s is out of range or not finite",
                          why);
    if (o->frames < 0 || o->nslices > (size_t)o->frames * CL_OUTCOME_MAX_ROWS_PER_FRAME)
        return cl_fail_at(err, CL_EINPUT, file, 0, 0,
                          "refused: %zu slice rows for %d analysed frames (at most %d a frame)",
                          o->nslices, o->frames, CL_OUTCOME_MAX_ROWS_PER_FRAME);
    for (size_t k = 0; k < o->nslices; k++) {
        const cl_outcome_slice *s = &o->slices[k];
        const char *bad = s->frame < 0 || s->frame >= o->frames
                              ? "its frame is not an analysed frame"
                          : s->slice < 0 || s->slice >= CL_OUTCOME_MAX_ROWS_PER_FRAME
                              ? "its slice index is out of range"
                          : !(s->target >= 0) || !bounded(s->target) ? "its target is out of range"
                          : !bounded(s->coord) ? "its coordinate is out of range"
                          : !whole_count(s->n) ? "its count n is not a whole number >= 0"
                          : !bounded(s->value) ? "its value is out of range or not finite"
                          : !observable_word(s->observable) ? "its observable is not a plain name"
                                                            : NULL;
        if (bad)
            return cl_fail_at(err, CL_EINPUT, file, 0, 0,
                              "refused: slice row %zu (frame %d, %s): %s", k + 1, s->frame,
                              s->observable, bad);
    }
    int nomem;
    const cl_outcome_slice *d = duplicate_row(o, &nomem);
    if (nomem) return cl_fail(err, CL_ENOMEM, "out of memory checking %s", file);
    if (d)
        return cl_fail_at(err, CL_EINPUT, file, 0, 0,
                          "refused: two slice rows for frame %d, target %.17g, slice %ld, %s",
                          d->frame, d->target, d->slice, d->observable);
    return 0;
}
