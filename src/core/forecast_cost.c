/* forecast_cost.c: the machine's cost model, its check, JSON and fit
 * (forecast_cost.h). */
#include "forecast_cost.h"
#include "scene.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

void cl_cost_model_default(cl_cost_model *m)
{
    *m = (cl_cost_model){CL_COST_DEFAULT_STEP_S, CL_COST_DEFAULT_CELL_STEP_S,
                         CL_COST_DEFAULT_EXPONENT, CL_COST_REFERENCE_CELLS, 0};
}

int cl_cost_model_check(const cl_cost_model *m, char *why, size_t size)
{
    const char *bad = NULL;
    if (!(m->step_s >= 0 && m->step_s < 1.0)) bad = "step_s is not in [0, 1) s";
    else if (!(m->cell_step_s > 0 && m->cell_step_s < 1e-3))
        bad = "cell_step_s is not in (0, 1e-3) s";
    else if (!(m->size_exponent >= 0 && m->size_exponent <= 1))
        bad = "size_exponent is not in [0, 1]";
    else if (!(m->reference_cells >= 1 && m->reference_cells <= 1e9))
        bad = "reference_cells is not in [1, 1e9]";
    else if (m->observations < 0) bad = "observations is negative";
    if (!bad) return 0;
    snprintf(why, size, "%s", bad);
    return -1;
}

static void shortest(char *out, size_t size, double v)
{
    for (int prec = 15; prec <= 17; prec++) {
        snprintf(out, size, "%.*g", prec, v);
        if (strtod(out, NULL) == v) return;
    }
}

int cl_cost_model_json(const cl_cost_model *m, char *buf, size_t size)
{
    char a[32], b[32], c[32], d[32];
    shortest(a, sizeof a, m->cell_step_s);
    shortest(b, sizeof b, m->reference_cells);
    shortest(c, sizeof c, m->size_exponent);
    shortest(d, sizeof d, m->step_s);
    int n = snprintf(buf, size,
                     "{\"cell_step_s\":%s,\"observations\":%ld,\"reference_cells\":%s,"
                     "\"size_exponent\":%s,\"step_s\":%s}",
                     a, m->observations, b, c, d);
    return n >= 0 && (size_t)n < size ? n : -1;
}

double cl_cost_evaluations(int method)
{
    switch (method) {
        case CL_INTEGRATOR_EULER: return 1.0;
        case CL_INTEGRATOR_HEUN: return 1.74;
        case CL_INTEGRATOR_ADAPTIVE: return 1.83;
        case CL_INTEGRATOR_EULER_STABLE: return 1.05;
        case CL_INTEGRATOR_IMPLICIT: return 2.13;
        default: return 2.0; /* a method without a measurement: two evaluations */
    }
}

double cl_cost_predict_s(const cl_cost_model *m, const cl_forecast *f, int method)
{
    const double a = m->size_exponent;
    return m->step_s * f->steps + m->cell_step_s * cl_cost_evaluations(method) *
                                      cl_forecast_sum_power(f, 1.0 + a) /
                                      pow(m->reference_cells, a);
}

/* mean over the run's cell-steps of (N / N_ref)^alpha */
static double size_factor(const cl_cost_obs *o, double alpha, double nref)
{
    if (!o->f) return pow(o->cells / nref, alpha);
    double s1 = cl_forecast_sum_power(o->f, 1.0);
    return s1 > 0 ? cl_forecast_sum_power(o->f, 1.0 + alpha) / s1 / pow(nref, alpha) : 1.0;
}

static double typical_cells(const cl_cost_obs *o)
{
    return o->f ? cl_forecast_sum_power(o->f, 2.0) / fmax(cl_forecast_sum_power(o->f, 1.0), 1e-300)
                : o->cells;
}

static int usable(const cl_cost_obs *o)
{
    return o->steps > 0 && o->cell_steps > 0 && o->wall_s > 0 && isfinite(o->wall_s) &&
           (o->f || o->cells > 0);
}

/* the best (a, b) >= 0 at alpha for wall ~ a steps + b x2, relative errors; returns the
   sum of squared relative errors */
static double fit_at(const cl_cost_obs *o, size_t n, double alpha, double nref, double *a,
                     double *b)
{
    double s11 = 0, s12 = 0, s22 = 0, s1y = 0, s2y = 0;
    for (size_t i = 0; i < n; i++) {
        if (!usable(&o[i])) continue;
        double w = 1.0 / (o[i].wall_s * o[i].wall_s), x1 = o[i].steps,
               x2 = cl_cost_evaluations(o[i].method) * o[i].cell_steps *
                    size_factor(&o[i], alpha, nref),
               y = o[i].wall_s;
        s11 += w * x1 * x1;
        s12 += w * x1 * x2;
        s22 += w * x2 * x2;
        s1y += w * x1 * y;
        s2y += w * x2 * y;
    }
    double det = s11 * s22 - s12 * s12;
    *a = det > 1e-12 * s11 * s22 ? (s1y * s22 - s2y * s12) / det : -1;
    *b = det > 1e-12 * s11 * s22 ? (s2y * s11 - s1y * s12) / det : -1;
    if (*a < 0 || *b <= 0) { /* the cell-steps alone */
        *a = 0;
        *b = s22 > 0 ? s2y / s22 : 0;
    }
    double e = 0;
    for (size_t i = 0; i < n; i++) {
        if (!usable(&o[i])) continue;
        double p = *a * o[i].steps + *b * cl_cost_evaluations(o[i].method) * o[i].cell_steps *
                                         size_factor(&o[i], alpha, nref);
        e += (p / o[i].wall_s - 1) * (p / o[i].wall_s - 1);
    }
    return e;
}

int cl_cost_fit(const cl_cost_obs *o, size_t n, cl_cost_model *m, char *why, size_t size)
{
    cl_cost_model_default(m);
    size_t used = 0;
    double lo = INFINITY, hi = 0;
    for (size_t i = 0; i < n; i++) {
        if (!usable(&o[i])) continue;
        used++;
        double c = typical_cells(&o[i]);
        lo = fmin(lo, c);
        hi = fmax(hi, c);
    }
    if (used < 2) {
        snprintf(why, size, "%zu run%s with steps, cell-steps and a wall time: 2 are needed", used,
                 used == 1 ? "" : "s");
        return -1;
    }
    double alpha = CL_COST_DEFAULT_EXPONENT, a, b;
    if (hi >= 4 * lo) {
        double best = INFINITY;
        for (int k = 0; k <= 60; k++) {
            double e = fit_at(o, n, 0.01 * k, m->reference_cells, &a, &b);
            if (e < best && b > 0) {
                best = e;
                alpha = 0.01 * k;
            }
        }
    }
    fit_at(o, n, alpha, m->reference_cells, &a, &b);
    m->step_s = a;
    m->cell_step_s = b;
    m->size_exponent = alpha;
    m->observations = (long)used;
    if (cl_cost_model_check(m, why, size)) return -1;
    return 0;
}
