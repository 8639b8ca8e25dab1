#include "derived.h"
#include "growth_rate.h"
#include <math.h>
#include <stdlib.h>

void cl_derived_compute(cl_derived *d, const cl_scene *sc, const double *t, const double *n, size_t m,
                        const cl_frame *frames, size_t nframes)
{
    d->k_g = cl_fit_log_growth(t, n, m, 10.0);
    double *ft = malloc((nframes ? nframes : 1) * sizeof *ft), *fr = malloc((nframes ? nframes : 1) * sizeof *fr);
    size_t k = 0;
    int free_colony = cl_scene_geometry(sc) == CL_GEOM_UNCONFINED;
    for (size_t i = 0; ft && fr && i < nframes; i++) {
        const cl_frame *f = &frames[i];
        int use = free_colony ? f->n >= 50 : f->coverage >= sc->analysis.bulk_min_coverage;
        if (!use || !(f->rho_bulk > 0)) continue;
        if (k > 0 && f->time == ft[k - 1]) continue; /* two targets crossed in one step */
        ft[k] = f->time;
        fr[k] = f->rho_bulk;
        k++;
    }
    d->rho_frames = k >= 2 ? (int)k : 0;
    d->rho_rate = k >= 2 ? cl_fit_log_growth(ft, fr, k, 0.0) : 0.0;
    free(ft);
    free(fr);
    d->gamma = d->k_g > 0 ? 0.5 * d->rho_rate / d->k_g : 0.0;
    d->density_strain = -0.5 * d->rho_rate;
    double ld = sc->division.on ? sc->division.length : 0.0;
    d->k_g_paper = sc->division.on && sc->growth.on ? cl_growth_rate_paper(ld, sc->cells.diameter, sc->growth.rate) : 0.0;
    d->k_g_euler_lotka = sc->division.on && sc->growth.on ? cl_growth_rate_euler_lotka(ld, sc->cells.diameter, sc->growth.rate, sc->growth.spread) : 0.0;
}
