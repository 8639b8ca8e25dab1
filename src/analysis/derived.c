/* derived.c: a finished run's per-job figures (derived.h), from its time
 * series and analysed frames; it reads them and the scene, nothing else.
 * A figure that cannot be had is 0: k_g with fewer than two points of
 * N >= 10, every gamma while k_g is 0, each rate without enough frames, the
 * predicted k_g unless growth and division are both on. */
#include "derived.h"
#include "density_rate.h"
#include "growth_rate.h"
#include <math.h>
#include <stdlib.h>

void cl_derived_compute(cl_derived *d, const cl_scene *sc, const double *t, const double *n,
                        size_t m, const cl_frame *frames, size_t nframes)
{
    d->k_g = cl_fit_log_growth(t, n, m, 10.0);
    int free_colony = cl_scene_geometry(sc) == CL_GEOM_UNCONFINED;
    d->rho_rate_bulk = cl_rho_rate_bulk(frames, nframes, sc->analysis.bulk_min_coverage,
                                        free_colony, &d->rho_frames);
    d->rho_rate_paper = cl_rho_rate_paper(frames, nframes, &d->rho_frames_paper);
    d->rho_rate_flux =
        cl_rho_rate_flux(frames, nframes, sc->analysis.bulk_min_coverage, &d->rho_frames_flux);
    d->rho_rate = d->rho_rate_bulk;
    double half_over_kg = d->k_g > 0 ? 0.5 / d->k_g : 0.0;
    d->gamma = half_over_kg * d->rho_rate_bulk;
    d->gamma_paper = half_over_kg * d->rho_rate_paper;
    d->gamma_flux = half_over_kg * d->rho_rate_flux;
    d->density_strain = -0.5 * d->rho_rate;
    double ld = sc->division.on ? sc->division.length : 0.0;
    d->k_g_paper = sc->division.on && sc->growth.on
                       ? cl_growth_rate_paper(ld, sc->cells.diameter, sc->growth.rate)
                       : 0.0;
    d->k_g_euler_lotka =
        sc->division.on && sc->growth.on
            ? cl_growth_rate_euler_lotka(ld, sc->cells.diameter, sc->growth.rate, sc->growth.spread)
            : 0.0;
}
