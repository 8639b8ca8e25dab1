/* derived.h: per-job quantities derived from a run's frames and time series.
 *   k_g       least-squares slope of ln N(t) over time-series rows with N >= 10
 *   rho_rate_bulk, rho_rate_paper, rho_rate_flux
 *             the three estimates of rho_dot/rho of density_rate.h (bulk
 *             compression; the paper's top-half fit over coverages 0.2-1.0;
 *             the top half's area budget from the velocities)
 *   rho_rate  the bulk one, under its older name
 *   gamma, gamma_paper, gamma_flux
 *             (rho_dot / 2 rho) / k_g for each (gamma: bulk)
 *   D         the density strain's diagonal, -rho_dot / (2 rho) (bulk)
 * plus the predicted k_g of analysis/growth_rate.h for comparison. */
#ifndef CL_DERIVED_H
#define CL_DERIVED_H
#include "frame.h"

typedef struct {
    double k_g, rho_rate, gamma, density_strain;
    int rho_frames; /* frames the bulk fit used (0: none, rho_rate = 0) */
    double k_g_paper, k_g_euler_lotka;
    double rho_rate_bulk, rho_rate_paper, rho_rate_flux;
    int rho_frames_paper, rho_frames_flux;
    double gamma_paper, gamma_flux;
} cl_derived;

void cl_derived_compute(cl_derived *d, const cl_scene *sc, const double *t, const double *n,
                        size_t m, const cl_frame *frames, size_t nframes);
#endif
