/* stall.c: the bound on a run that makes no progress towards its stop
 * (stall.h). */
#include "stall.h"
#include <math.h>
#include <stdio.h>

double cl_stall_window(const cl_scene *sc)
{
    if (!cl_scene_stops_on_growth_only(sc)) return INFINITY;
    double k = sc->guards.no_progress > 0 ? sc->guards.no_progress : CL_NO_PROGRESS_LIFETIMES;
    return k * cl_scene_slowest_lifetime(sc);
}

void cl_stall_mark_now(cl_stall_mark *m, const cl_sim *s, double cov)
{
    m->t = s->t;
    m->cells = s->c.n;
    m->coverage = cov;
}

int cl_stall_progressed(cl_stall_mark *m, const cl_scene *sc, const cl_sim *s, double cov)
{
    const int more_cells = sc->stop.cells > 0 && s->c.n > m->cells;
    const int more_cover =
        sc->stop.coverage > 0 && cov >= m->coverage * (1.0 + CL_STALL_COVERAGE_GAIN);
    if (!more_cells && !more_cover) return 0;
    m->t = s->t;
    if (more_cells) m->cells = s->c.n;
    if (more_cover) m->coverage = cov;
    return 1;
}

/* Whether any cell is longer than the division length (it divides next step). */
static int any_cell_divides(const cl_sim *s)
{
    const cl_scene *sc = s->scene;
    if (!sc->division.on) return 0;
    for (size_t i = 0; i < s->c.n; i++)
        if (s->c.l[i] > sc->division.length) return 1;
    return 0;
}

/* The stops the run waits for, in words. */
static void stops_words(const cl_scene *sc, char *out, size_t size)
{
    if (sc->stop.cells > 0 && sc->stop.coverage > 0)
        snprintf(out, size, "stop.cells = %ld and stop.coverage = %g", sc->stop.cells,
                 sc->stop.coverage);
    else if (sc->stop.cells > 0) snprintf(out, size, "stop.cells = %ld", sc->stop.cells);
    else snprintf(out, size, "stop.coverage = %g", sc->stop.coverage);
}

/* What has not progressed since the mark, in words. */
static void held_words(const cl_scene *sc, const cl_stall_mark *m, char *out, size_t size)
{
    const double below = m->coverage * (1.0 + CL_STALL_COVERAGE_GAIN);
    if (sc->stop.cells > 0 && sc->stop.coverage > 0)
        snprintf(out, size,
                 "the colony has held at most %llu cells and its coverage has stayed below %.4g",
                 (unsigned long long)m->cells, below);
    else if (sc->stop.cells > 0)
        snprintf(out, size, "the colony has held at most %llu cells", (unsigned long long)m->cells);
    else snprintf(out, size, "the coverage has stayed below %.4g", below);
}

/* Why the colony can never change again, or NULL. */
static const char *never_changes(const cl_sim *s)
{
    if (s->c.n == 0) return "no cell is left";
    if (!cl_scene_grows(s->scene) && !any_cell_divides(s))
        return "its cells do not grow and none is longer than the division length";
    return NULL;
}

int cl_stall_check(cl_stall_mark *m, const cl_sim *s, double cov, cl_error *err)
{
    const cl_scene *sc = s->scene;
    if (!cl_scene_stops_on_growth_only(sc)) return 0;
    if (cl_stall_progressed(m, sc, s, cov)) return 0;
    char stops[96];
    stops_words(sc, stops, sizeof stops);
    const char *never = never_changes(s);
    if (never)
        return cl_fail(err, CL_ESTALL,
                       "no progress is possible at step %llu (t = %g h): %s (%zu cells, coverage "
                       "%.4g, %llu removed at the outlets), so %s cannot be reached; add a stop "
                       "on time or steps, or change the scene",
                       (unsigned long long)s->step, s->t, never, s->c.n, cov,
                       (unsigned long long)s->removed, stops);
    const double window = cl_stall_window(sc);
    if (!(s->t - m->t > window)) return 0;
    const double k = sc->guards.no_progress > 0 ? sc->guards.no_progress : CL_NO_PROGRESS_LIFETIMES;
    char held[160];
    held_words(sc, m, held, sizeof held);
    return cl_fail(err, CL_ESTALL,
                   "no progress towards %s at step %llu (t = %g h): since t = %g h %s (now %zu "
                   "cells, coverage %.4g, %llu removed at the outlets), for %g h, past "
                   "guards.no_progress = %g lifetimes of the slowest newborn (%.3g h each); "
                   "raise guards.no_progress, add a stop on time or steps, or change the scene",
                   stops, (unsigned long long)s->step, s->t, m->t, held, s->c.n, cov,
                   (unsigned long long)s->removed, s->t - m->t, k, cl_scene_slowest_lifetime(sc));
}
