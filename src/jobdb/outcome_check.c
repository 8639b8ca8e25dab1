/* outcome_check.c: an outcome's figures and slice rows checked for what a
 * run can produce (outcome_check.h). */
#include "outcome_check.h"
#include <math.h>
#include <stdio.h>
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
    if (!isnan(o->defect_check_failed) && !(o->defect_check_failed <= (double)o->frames))
        return "checks: more frames failed than were analysed";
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

/* ---- against the job's scene ---- */

static int near(double a, double b, double scale)
{
    return a == b || fabs(a - b) <= CL_OUTCOME_TARGET_TOLERANCE * scale;
}

/* the coverage target t is (its index; -1: none) */
static int coverage_slot(const cl_outcome_scene *sc, double t)
{
    for (int j = 0; j < sc->ncoverages; j++)
        if (near(t, sc->coverages[j], fabs(sc->coverages[j]))) return j;
    return -1;
}

/* the step k of the time cadence, k every, that t is (-1: none) */
static long long time_slot(const cl_outcome_scene *sc, double t)
{
    if (!(sc->every > 0) || !(t >= 0)) return -1;
    if (sc->until > 0 && t > sc->until * (1.0 + CL_OUTCOME_TARGET_TOLERANCE)) return -1;
    double k = nearbyint(t / sc->every);
    if (!(k <= 9e15)) return -1;
    return near(t, k * sc->every, fmax(k, 1.0) * sc->every) ? (long long)k : -1;
}

static int observable_index(const cl_outcome_scene *sc, const char *name, int hint)
{
    if (hint >= 0 && hint < sc->nobservables && !strcmp(sc->observables[hint], name)) return hint;
    for (int k = 0; k < sc->nobservables; k++)
        if (!strcmp(sc->observables[k], name)) return k;
    return -1;
}

/* one analysed frame as the rows give it: its index, its target and the scene's analysis it
   is (slot: a coverage target's index, or the coverages' count plus the cadence's step; cap:
   how many frames the scene takes there, two where a coverage and a time target coincide) */
typedef struct {
    int frame;
    double target;
    long long slot;
    int cap;
} frame_use;

static int by_frame(const void *a, const void *b)
{
    const frame_use *x = a, *y = b;
    if (x->frame != y->frame) return x->frame < y->frame ? -1 : 1;
    return x->target < y->target ? -1 : (x->target > y->target ? 1 : 0);
}

static int by_slot(const void *a, const void *b)
{
    const frame_use *x = a, *y = b;
    if (x->slot != y->slot) return x->slot < y->slot ? -1 : 1;
    return x->frame < y->frame ? -1 : (x->frame > y->frame ? 1 : 0);
}

/* 0 when row s is one the scene makes (its frame appended to u); else what is wrong, in why */
static int row_refused(const cl_outcome_scene *sc, const cl_outcome_slice *s, int *hint,
                       frame_use *u, size_t *nu, char *why, size_t size)
{
    int ob = observable_index(sc, s->observable, *hint);
    if (ob < 0) {
        snprintf(why, size, "the job's scene does not analyse %s", s->observable);
        return 1;
    }
    *hint = ob;
    if (s->slice < 0 || s->slice >= sc->slices) {
        snprintf(why, size, "its slice index is not below the scene's %ld slices", sc->slices);
        return 1;
    }
    int cov = coverage_slot(sc, s->target);
    long long step = time_slot(sc, s->target);
    if (cov < 0 && step < 0) {
        snprintf(why, size,
                 "its target is none of the scene's %d coverage targets%s%s (analysis.coverages, "
                 "analysis.every)",
                 sc->ncoverages, sc->every > 0 ? " nor a multiple of its time cadence" : "",
                 sc->every > 0 && sc->until > 0 ? " up to its stop.time" : "");
        return 1;
    }
    if (*nu == 0 || u[*nu - 1].frame != s->frame || u[*nu - 1].target != s->target)
        u[(*nu)++] = (frame_use){s->frame, s->target, cov >= 0 ? cov : sc->ncoverages + step,
                                 (cov >= 0) + (step >= 0)};
    return 0;
}

/* the frames the rows give, each with one target and no target more often than the scene
   takes it */
static int check_frames(frame_use *u, size_t nu, const char *file, cl_error *err)
{
    qsort(u, nu, sizeof *u, by_frame);
    size_t n = 0;
    for (size_t k = 0; k < nu; k++) {
        if (n && u[n - 1].frame == u[k].frame && u[n - 1].target == u[k].target) continue;
        if (n && u[n - 1].frame == u[k].frame)
            return cl_fail_at(err, CL_EINPUT, file, 0, 0,
                              "refused: frame %d has slice rows for two targets, %.17g and %.17g",
                              u[k].frame, u[n - 1].target, u[k].target);
        u[n++] = u[k];
    }
    qsort(u, n, sizeof *u, by_slot);
    for (size_t k = 0, run = 1; k + 1 < n; k++) {
        run = u[k + 1].slot == u[k].slot ? run + 1 : 1;
        if (run > (size_t)u[k + 1].cap)
            return cl_fail_at(err, CL_EINPUT, file, 0, 0,
                              "refused: frames %d and %d both have target %.17g, which the job's "
                              "scene analyses %s",
                              u[k].frame, u[k + 1].frame, u[k + 1].target,
                              u[k + 1].cap == 1 ? "once" : "twice (a coverage and a time)");
    }
    return 0;
}

int cl_outcome_check_scene(const cl_outcome *o, const cl_outcome_scene *sc, const char *file,
                           cl_error *err)
{
    double most_frames = sc->analysed ? sc->ncoverages + sc->time_frames : 0;
    if (!sc->analysed && (o->frames != 0 || o->nslices != 0))
        return cl_fail_at(err, CL_EINPUT, file, 0, 0,
                          "refused: %d analysed frames and %zu slice rows, but the job's scene has "
                          "no analysis",
                          o->frames, o->nslices);
    if (o->frames > most_frames)
        return cl_fail_at(err, CL_EINPUT, file, 0, 0,
                          "refused: %d analysed frames, but the job's scene takes at most %.0f (%d "
                          "coverage targets and %.0f on its time cadence)",
                          o->frames, most_frames, sc->ncoverages, sc->time_frames);
    double most_rows =
        fmin((double)o->frames, most_frames) * (double)sc->slices * (double)sc->nobservables;
    if ((double)o->nslices > most_rows)
        return cl_fail_at(err, CL_EINPUT, file, 0, 0,
                          "refused: %zu slice rows, but the job's scene makes at most %.0f (%d "
                          "frames of %ld slices and %d observables)",
                          o->nslices, most_rows, o->frames, sc->slices, sc->nobservables);
    if (o->nslices == 0) return 0;
    frame_use *u = malloc(o->nslices * sizeof *u);
    if (!u) return cl_fail(err, CL_ENOMEM, "out of memory checking %s", file);
    size_t nu = 0;
    int hint = -1, rc = 0;
    for (size_t k = 0; k < o->nslices && !rc; k++) {
        const cl_outcome_slice *s = &o->slices[k];
        char why[200];
        if (row_refused(sc, s, &hint, u, &nu, why, sizeof why))
            rc = cl_fail_at(err, CL_EINPUT, file, 0, 0,
                            "refused: slice row %zu (frame %d, target %.17g, slice %ld, %s): %s",
                            k + 1, s->frame, s->target, s->slice, s->observable, why);
    }
    if (!rc) rc = check_frames(u, nu, file, err);
    free(u);
    return rc;
}
