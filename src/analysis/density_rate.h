/* density_rate.h: three estimates of rho_dot/rho, the relative rate at which
 * a region's packing fraction changes (docs/model.md, "rho_dot/rho").
 *
 *   bulk   the compression of the bulk: the least-squares slope of
 *          ln rho_bulk(t) over the analysed frames with coverage >=
 *          analysis.bulk_min_coverage (0.6 by default), where the region
 *          (the top half on a sphere) is already covered. A free colony,
 *          which has no coverage, uses its frames with >= 50 cells.
 *   paper  the paper's method as its text describes it: the same slope of
 *          ln rho_bulk(t), the top half's packing fraction, over every frame
 *          analysed at a target coverage from 0.2 to 1.0. Early on the top
 *          half is only partly covered (at coverage 0.2 every cell is in it
 *          and rho_bulk = 0.4), so this rate includes the top half filling
 *          up, not only compression.
 *   flux   from the velocity field, per frame: the area budget of the cap
 *          above a height z_e (on a sphere),
 *              rho_dot/rho = (growth inside - flux through the edge) / M,
 *          M the cells' area in the cap, growth = sum of da_i/dt = d0 g_i
 *          less the area a division loses, (1 - pi/4) d0^2 per division at
 *          the population's division rate; flux = the cells' area carried
 *          across z = z_e per unit time, sum of a_i (-dz_i/dt) over the
 *          cells within half a band of the edge, divided by the band's
 *          height. The job's value is the mean, over the bulk frames, of the
 *          top half's (z_e = 0).
 * Every rate is in 1/h; each function returns 0 where it has too few
 * frames or cells (and says how many it used). */
#ifndef CL_DENSITY_RATE_H
#define CL_DENSITY_RATE_H
#include "frame.h"
#include <stddef.h>

/* The paper's frames: analysed at a target coverage in [0.2, 1.0]. */
#define CL_PAPER_COVERAGE_LO 0.2
#define CL_PAPER_COVERAGE_HI 1.0

/* Slope of ln rho against t (points with rho <= 0 are skipped; two frames at
 * the same time count once). */
double cl_rho_rate_loglinear(const double *t, const double *rho, size_t n, int *used);
/* bulk: frames (their scalars) with coverage >= min_coverage, or >= 50 cells
 * when free_colony. */
double cl_rho_rate_bulk(const cl_frame *frames, size_t n, double min_coverage, int free_colony,
                        int *used);
/* paper: frames taken at a target coverage in [0.2, 1.0]. */
double cl_rho_rate_paper(const cl_frame *frames, size_t n, int *used);
/* flux, one cap: cells at heights z with areas a, area growth rates
 * da/dt (already less any division loss) and downward speeds -dz/dt; the cap
 * is z > z_edge, the flux band |z - z_edge| < band/2. Returns 0 for an empty
 * cap. */
double cl_rho_rate_cap_budget(const double *z, const double *area, const double *area_growth,
                              const double *down_speed, size_t n, double z_edge, double band);
/* flux, the job's value: the mean of the frames' top-half budgets
 * (cl_frame.rho_rate_flux) over the bulk frames. */
double cl_rho_rate_flux(const cl_frame *frames, size_t n, double min_coverage, int *used);
#endif
