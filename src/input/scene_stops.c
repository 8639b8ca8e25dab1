/* scene_stops.c: whether a decoded scene can ever stop (scene_private.h).
 * Pure functions over the scene: which of its stops on cells or coverage can
 * never be met, and the words that say why and what would make it reachable;
 * the decoder places the message at the stop's key. */
#include "scene_private.h"
#include "../core/scene.h"
#include <stdio.h>

/* What keeps a scene's cells from growing, for a message. */
static const char *no_growth_words(const cl_scene *sc)
{
    return sc->growth.on ? "with effects.growth.rate 0 um/h" : "without effects.growth";
}

/* What would make them grow. */
static const char *growth_remedy(const cl_scene *sc)
{
    return sc->growth.on ? "give effects.growth a rate above 0" : "add effects.growth";
}

/* Whether stop.cells can never be met; if so, why (into why). A stop the
 * initial cells already meet is met at once. */
static int cells_unreachable(const cl_scene *sc, char *why, size_t size)
{
    const long n0 = cl_scene_initial_count(sc);
    if (sc->stop.cells <= n0) return 0;
    if (!sc->division.on) {
        snprintf(why, size,
                 "stop.cells = %ld cannot be reached without effects.division (the colony keeps "
                 "its %ld initial cell%s): add division, or a stop on time or steps",
                 sc->stop.cells, n0, n0 == 1 ? "" : "s");
        return 1;
    }
    const double most = cl_scene_most_cells_without_growth(sc);
    if (cl_scene_grows(sc) || (double)sc->stop.cells <= most) return 0;
    snprintf(why, size,
             "stop.cells = %ld cannot be reached %s: the cells never grow to the division length "
             "%g um, so the colony never holds more than %.0f cell%s: %s, or a stop on time or "
             "steps",
             sc->stop.cells, no_growth_words(sc), sc->division.length, most, most == 1 ? "" : "s",
             growth_remedy(sc));
    return 1;
}

/* Whether stop.coverage can never be met; if so, why. Without growth the
 * cells' area never rises (a division loses d0^2 (1 - pi/4), an outlet
 * removes cells). */
static int coverage_unreachable(const cl_scene *sc, char *why, size_t size)
{
    const double cov0 = cl_scene_initial_coverage(sc);
    if (cov0 >= sc->stop.coverage || cl_scene_grows(sc)) return 0;
    snprintf(why, size,
             "stop.coverage cannot be reached %s (the cells' area never grows, and the initial "
             "cells cover %.3g): %s, or a stop on time or steps",
             no_growth_words(sc), cov0, growth_remedy(sc));
    return 1;
}

const char *cl_scene_unreachable_stop(const cl_scene *sc, char *why, size_t size)
{
    /* the stops combine by "any": time and steps are always met */
    if (!cl_scene_stops_on_growth_only(sc)) return NULL;
    char cov_why[400] = "", cells_why[400] = "";
    const int cov_never =
        sc->stop.coverage > 0 && coverage_unreachable(sc, cov_why, sizeof cov_why);
    const int cells_never =
        sc->stop.cells > 0 && cells_unreachable(sc, cells_why, sizeof cells_why);
    if ((sc->stop.coverage > 0 && !cov_never) || (sc->stop.cells > 0 && !cells_never)) return NULL;
    if (cov_never && cells_never) snprintf(why, size, "%s; and %s", cov_why, cells_why);
    else snprintf(why, size, "%s", cov_never ? cov_why : cells_why);
    return cov_never ? "stop.coverage" : "stop.cells";
}
