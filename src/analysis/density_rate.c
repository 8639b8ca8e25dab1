/* density_rate.c: the three estimates of rho_dot/rho (density_rate.h), from
 * frames already computed (frame.c); nothing here touches a simulation. A
 * frame at the same time as the one before it counts once (one step can
 * reach more than one target), and a shortage of frames, or of memory for the
 * fit, gives 0 with *used = 0. */
#include "density_rate.h"
#include <math.h>
#include <stdlib.h>

double cl_rho_rate_loglinear(const double *t, const double *rho, size_t n, int *used)
{
    double st = 0, sy = 0, stt = 0, sty = 0, last = NAN;
    size_t m = 0;
    for (size_t k = 0; k < n; k++) {
        if (!(rho[k] > 0) || t[k] == last) continue;
        double y = log(rho[k]);
        st += t[k];
        sy += y;
        stt += t[k] * t[k];
        sty += t[k] * y;
        last = t[k];
        m++;
    }
    double den = (double)m * stt - st * st;
    int ok = m >= 2 && den > 0;
    if (used) *used = ok ? (int)m : 0;
    return ok ? ((double)m * sty - st * sy) / den : 0.0;
}

/* The log-linear slope over the frames select() keeps. */
static double fit_frames(const cl_frame *frames, size_t n,
                         int (*select)(const cl_frame *, double, int), double arg, int iarg,
                         int *used)
{
    double *t = malloc((n ? n : 1) * sizeof *t), *r = malloc((n ? n : 1) * sizeof *r);
    size_t m = 0;
    for (size_t k = 0; t && r && k < n; k++)
        if (select(&frames[k], arg, iarg)) {
            t[m] = frames[k].time;
            r[m] = frames[k].rho_bulk;
            m++;
        }
    double rate = t && r ? cl_rho_rate_loglinear(t, r, m, used) : 0.0;
    if (!(t && r) && used) *used = 0;
    free(t);
    free(r);
    return rate;
}

static int is_bulk(const cl_frame *f, double min_coverage, int free_colony)
{
    return free_colony ? f->n >= 50 : f->coverage >= min_coverage;
}

static int is_paper(const cl_frame *f, double unused, int unused2)
{
    (void)unused;
    (void)unused2;
    const double eps = 1e-9;
    return !f->by_time && f->target >= CL_PAPER_COVERAGE_LO - eps &&
           f->target <= CL_PAPER_COVERAGE_HI + eps;
}

double cl_rho_rate_bulk(const cl_frame *frames, size_t n, double min_coverage, int free_colony,
                        int *used)
{
    return fit_frames(frames, n, is_bulk, min_coverage, free_colony, used);
}

double cl_rho_rate_paper(const cl_frame *frames, size_t n, int *used)
{
    return fit_frames(frames, n, is_paper, 0.0, 0, used);
}

double cl_rho_rate_cap_budget(const double *z, const double *area, const double *area_growth,
                              const double *down_speed, size_t n, double z_edge, double band)
{
    double mass = 0, growth = 0, flux = 0;
    for (size_t i = 0; i < n; i++) {
        if (z[i] > z_edge) {
            mass += area[i];
            growth += area_growth[i];
        }
        if (band > 0 && fabs(z[i] - z_edge) < 0.5 * band) flux += area[i] * down_speed[i];
    }
    if (band > 0) flux /= band;
    return mass > 0 ? (growth - flux) / mass : 0.0;
}

double cl_rho_rate_flux(const cl_frame *frames, size_t n, double min_coverage, int *used)
{
    double s = 0, last = NAN;
    int m = 0;
    for (size_t k = 0; k < n; k++) {
        const cl_frame *f = &frames[k];
        if (f->coverage < min_coverage || !isfinite(f->rho_rate_flux) || f->time == last) continue;
        s += f->rho_rate_flux;
        last = f->time;
        m++;
    }
    if (used) *used = m;
    return m ? s / m : 0.0;
}
