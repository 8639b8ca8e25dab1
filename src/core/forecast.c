/* forecast.c: a run's steps, cells and cell-steps predicted from its scene
 * (forecast.h). Averages over the growth rates g use Simpson's rule on a
 * fixed grid and the Euler-Lotka root a fixed number of bisections, so the
 * same scene always gives the same bits. */
#include "forecast.h"
#include "integrator.h"
#include <math.h>
#include <stdio.h>

#define GRID 200 /* Simpson intervals over [g0(1-w), g0(1+w)] (even) */
/* the typical fastest contact rate is LAMBDA_Y * Y d0 / (zeta l_mean): the
   paper's sphere at l_d = 3 um relaxes its fastest contact in 0.03 s (docs/accuracy.md) */
#define LAMBDA_Y 12.0

typedef double (*g_fn)(double g, const void *ctx);

/* The mean of h(g) over g uniform in [g0(1-w), g0(1+w)] (h(g0) when w = 0). */
static double mean_over_g(g_fn h, const void *ctx, double g0, double w)
{
    if (w <= 0.0) return h(g0, ctx);
    double a = g0 * (1.0 - w), b = g0 * (1.0 + w), step = (b - a) / GRID, s = 0.0;
    for (int i = 0; i <= GRID; i++) {
        double wt = (i == 0 || i == GRID) ? 1.0 : (i % 2 ? 4.0 : 2.0);
        s += wt * h(a + i * step, ctx);
    }
    return s * step / 3.0 / (b - a);
}

typedef struct {
    double k, c; /* rate, and c = (l_d + d0)/2: a lifetime is c/g */
} life;

static double survival(double g, const void *p)
{
    const life *L = p;
    return exp(-L->k * L->c / g);
}

static double tau_survival(double g, const void *p)
{
    const life *L = p;
    double tau = L->c / g;
    return tau * exp(-L->k * tau);
}

/* integral over a cell's life of e^{-ka} da, and of g a e^{-ka} da */
static double age_weight(double g, const void *p)
{
    const life *L = p;
    double kt = L->k * L->c / g;
    return L->k > 0 ? (1.0 - exp(-kt)) / L->k : L->c / g;
}

static double length_weight(double g, const void *p)
{
    const life *L = p;
    double tau = L->c / g, kt = L->k * tau;
    if (!(L->k > 0)) return g * 0.5 * tau * tau;
    return g * (1.0 - exp(-kt) * (1.0 + kt)) / (L->k * L->k);
}

double cl_forecast_growth_rate(double ld, double d0, double g0, double w)
{
    life L = {0.0, 0.5 * (ld + d0)};
    if (!(g0 > 0) || !(L.c > 0)) return 0.0;
    if (w <= 0.0) return log(2.0) * g0 / L.c;
    double lo = 0.0, hi = 10.0 * log(2.0) * g0 * (1.0 + w) / L.c;
    for (int it = 0; it < 100; it++) {
        L.k = 0.5 * (lo + hi);
        if (2.0 * mean_over_g(survival, &L, g0, w) > 1.0) lo = L.k;
        else hi = L.k;
    }
    return 0.5 * (lo + hi);
}

double cl_forecast_mean_length(double ld, double d0, double g0, double w)
{
    life L = {cl_forecast_growth_rate(ld, d0, g0, w), 0.5 * (ld + d0)};
    double born = 0.5 * (ld - d0);
    return born + mean_over_g(length_weight, &L, g0, w) / mean_over_g(age_weight, &L, g0, w);
}

typedef struct {
    life L;
    double to_go; /* l_d - l0: growth left before the first division */
} first_div;

static double first_survival(double g, const void *p)
{
    const first_div *F = p;
    return exp(-F->L.k * F->to_go / g);
}

/* A in N(t) ~ A e^{kt}: each initial cell of length l0 divides after (l_d - l0)/g into two
   newborns, each worth n1 = 1/(4k E[tau e^{-k tau}]) (Bellman-Harris, m = 2). */
static double amplitude(const cl_scene *sc, double k)
{
    life L = {k, 0.5 * (sc->division.length + sc->cells.diameter)};
    double g0 = sc->growth.rate, w = sc->growth.spread;
    double n1 = 1.0 / (4.0 * k * mean_over_g(tau_survival, &L, g0, w)), a = 0.0;
    long n = cl_scene_initial_count(sc);
    for (long i = 0; i < n; i++) {
        double l0 =
            sc->initial.kind == CL_INIT_LIST ? sc->initial.cells[i].length : sc->initial.length;
        first_div F = {L, fmax(0.0, sc->division.length - l0)};
        a += 2.0 * n1 * mean_over_g(first_survival, &F, g0, w);
        if (sc->initial.kind != CL_INIT_LIST) { /* every cell alike */
            a *= (double)n;
            break;
        }
    }
    return a;
}

static double initial_mean_length(const cl_scene *sc)
{
    long n = cl_scene_initial_count(sc);
    if (sc->initial.kind != CL_INIT_LIST || n == 0) return sc->initial.length;
    double s = 0.0;
    for (long i = 0; i < n; i++) s += sc->initial.cells[i].length;
    return s / (double)n;
}

/* the step: fixed, or a variable method's typical one */
static double step_of(const cl_scene *sc, double mean_length, int *estimated)
{
    const int m = sc->integrator.method;
    *estimated = m >= 0 && m < CL_NINTEGRATORS && cl_integrator_variable(m);
    if (!*estimated) return sc->integrator.dt;
    double lambda = LAMBDA_Y * sc->contact.stiffness * sc->cells.diameter /
                    (sc->cells.drag * fmax(mean_length, 0.1 * sc->cells.diameter));
    double stability = sc->guards.stability > 0 ? sc->guards.stability : 2.0;
    double dt = sc->contact.on && lambda > 0 ? sc->integrator.safety * stability / lambda
                                             : sc->integrator.dt_max;
    if (sc->integrator.dt_max > 0 && dt > sc->integrator.dt_max) dt = sc->integrator.dt_max;
    if (dt < sc->integrator.dt_min) dt = sc->integrator.dt_min;
    return dt;
}

/* time (h) at which the forecast reaches n cells; INFINITY when never */
static double time_to_cells(const cl_forecast *f, double n)
{
    if (n <= f->n0) return 0.0;
    if (n > f->cap || !(f->k > 0)) return INFINITY;
    return fmax(0.0, log(n / f->amplitude) / f->k);
}

/* time of the coverage stop C when the cells grow but never divide: n0 cells of
   mean length l0 + g0 t */
static double coverage_time_no_division(const cl_scene *sc, double c, double ref)
{
    double d0 = sc->cells.diameter, n0 = (double)cl_scene_initial_count(sc);
    if (!cl_scene_grows(sc) || n0 <= 0) return INFINITY;
    double l = (c * ref / n0 - 0.25 * M_PI * d0 * d0) / d0;
    return fmax(0.0, (l - initial_mean_length(sc)) / sc->growth.rate);
}

static void growth_law(const cl_scene *sc, cl_forecast *f)
{
    const double d0 = sc->cells.diameter, ld = sc->division.length;
    const int divides = cl_scene_grows(sc) && sc->division.on;
    f->n0 = divides ? (double)cl_scene_initial_count(sc) : cl_scene_most_cells_without_growth(sc);
    f->k = divides ? cl_forecast_growth_rate(ld, d0, sc->growth.rate, sc->growth.spread) : 0.0;
    f->amplitude = f->k > 0 ? amplitude(sc, f->k) : f->n0;
    double l = divides ? cl_forecast_mean_length(ld, d0, sc->growth.rate, sc->growth.spread)
                       : initial_mean_length(sc);
    f->mean_area = l * d0 + 0.25 * M_PI * d0 * d0;
    f->cap = INFINITY;
    /* a channel's cells leave through its outlets: it holds its area's worth */
    if (sc->channel.on && divides) f->cap = fmax(f->n0, cl_scene_reference_area(sc) / f->mean_area);
}

int cl_forecast_scene(const cl_scene *sc, cl_forecast *f, char *why, size_t size)
{
    *f = (cl_forecast){0};
    growth_law(sc, f);
    f->dt = step_of(sc, f->mean_area / sc->cells.diameter - 0.25 * M_PI * sc->cells.diameter,
                    &f->dt_estimated);
    if (!(f->dt > 0)) {
        snprintf(why, size, "the scene's time step is not positive");
        return -1;
    }
    const double ref = cl_scene_reference_area(sc);
    double t[4] = {INFINITY, INFINITY, INFINITY, INFINITY};
    if (sc->stop.coverage > 0 && ref > 0) {
        if (cl_scene_initial_coverage(sc) >= sc->stop.coverage) t[CL_FORECAST_STOP_COVERAGE] = 0;
        else if (f->k > 0)
            t[CL_FORECAST_STOP_COVERAGE] = time_to_cells(f, sc->stop.coverage * ref / f->mean_area);
        else if (!sc->division.on)
            t[CL_FORECAST_STOP_COVERAGE] = coverage_time_no_division(sc, sc->stop.coverage, ref);
    }
    if (sc->stop.time > 0) t[CL_FORECAST_STOP_TIME] = sc->stop.time;
    if (sc->stop.cells > 0) t[CL_FORECAST_STOP_CELLS] = time_to_cells(f, (double)sc->stop.cells);
    if (sc->stop.steps > 0) t[CL_FORECAST_STOP_STEPS] = (double)sc->stop.steps * f->dt;
    f->stop = -1;
    for (int k = 0; k < 4; k++)
        if (isfinite(t[k]) && (f->stop < 0 || t[k] < t[f->stop])) f->stop = k;
    if (f->stop < 0) {
        snprintf(why, size,
                 "none of the scene's stops is reached by its growth law (the colony %s), and it "
                 "has no stop.time or stop.steps",
                 f->k > 0 ? "fills its channel first" : "does not grow in number");
        return -1;
    }
    f->t_stop = t[f->stop];
    if (f->stop == CL_FORECAST_STOP_STEPS) f->steps = (double)sc->stop.steps;
    else f->steps = fmax(1.0, ceil(f->t_stop / f->dt * (1.0 - 1e-12)));
    f->peak_cells = cl_forecast_cells_at(f, f->t_stop);
    f->cell_steps = cl_forecast_sum_power(f, 1.0);
    return 0;
}

double cl_forecast_cells_at(const cl_forecast *f, double t)
{
    if (!(f->k > 0)) return f->n0;
    double n = fmax(f->n0, f->amplitude * exp(f->k * t));
    return n < f->cap ? n : f->cap;
}

double cl_forecast_sum_power(const cl_forecast *f, double p)
{
    const double T = f->steps * f->dt;
    if (!(f->k > 0)) return pow(f->n0, p) * f->steps;
    double t1 = f->amplitude < f->n0 ? log(f->n0 / f->amplitude) / f->k : 0.0;
    double t2 = isfinite(f->cap) ? log(f->cap / f->amplitude) / f->k : INFINITY;
    t1 = fmin(t1, T);
    t2 = fmin(fmax(t2, t1), T);
    double pk = p * f->k;
    double s = pow(f->n0, p) * t1;
    s += pow(f->amplitude, p) * (exp(pk * t2) - exp(pk * t1)) / pk;
    if (isfinite(f->cap)) s += pow(f->cap, p) * (T - t2);
    return s / f->dt;
}

const char *cl_forecast_stop_name(int stop)
{
    static const char *names[] = {"coverage", "time", "cells", "steps"};
    return stop >= 0 && stop < 4 ? names[stop] : "none";
}
