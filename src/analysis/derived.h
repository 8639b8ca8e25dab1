/* derived.h: per-job quantities derived from a run's frames and time series.
 *   k_g       least-squares slope of ln N(t) over time-series rows with N >= 10
 *   rho_rate  rho_dot/rho: slope of ln rho_bulk(t) over the analysed frames
 *             with coverage >= analysis.bulk_min_coverage (a free colony, which
 *             has no coverage: frames with at least 50 cells)
 *   gamma     (rho_dot / 2 rho) / k_g
 *   D         the density strain's diagonal, -rho_dot / (2 rho)
 * plus the predicted k_g of analysis/growth_rate.h for comparison. */
#ifndef CL_DERIVED_H
#define CL_DERIVED_H
#include "frame.h"

typedef struct {
    double k_g, rho_rate, gamma, density_strain;
    int rho_frames;               /* frames the rho_rate fit used (0: none, rho_rate = 0) */
    double k_g_paper, k_g_euler_lotka;
} cl_derived;

void cl_derived_compute(cl_derived *d, const cl_scene *sc, const double *t, const double *n, size_t m,
                        const cl_frame *frames, size_t nframes);
#endif
