/* forecast.h: what a run of a scene will take, predicted from the scene
 * alone, before it runs: the simulated time and steps to its stop, the cells
 * against time, the peak cells and the cell-steps (the sum over steps of the
 * number of cells). Pure arithmetic on a decoded scene (core/scene.h).
 *
 * The growth law: every newborn draws g uniform in [g0(1-w), g0(1+w)] and
 * lives tau = (l_d + d0)/(2g). The colony grows as a Bellman-Harris process:
 * N(t) ~ A e^{kt}, k the Euler-Lotka rate (2 E[e^{-k tau}] = 1) and A from
 * the initial cells (a newborn contributes 1/(4k E[tau e^{-k tau}]), a cell
 * of length l0 that much times 2 E[e^{-k (l_d - l0)/g}]). The forecast is
 * N(t) = min(cap, max(n0, A e^{kt})), cap being the most cells a channel
 * holds (its area over the mean cell area; no cap elsewhere). Coverage
 * converts to cells through the reference area and the mean cell area of
 * balanced exponential growth (lengths from (l_d-d0)/2 to l_d, ages weighted
 * by e^{-ka}).
 *
 * Adaptive methods (adaptive, euler_stable) choose their own dt: the forecast
 * takes safety x guards.stability / lambda, lambda = 12 Y d0 / (zeta l_mean)
 * the typical fastest contact rate (measured on the paper's sphere), within
 * [dt_min, dt_max], and marks the forecast as rougher (dt_estimated). */
#ifndef CL_FORECAST_H
#define CL_FORECAST_H
#include "scene.h"
#include <stddef.h>

typedef enum {
    CL_FORECAST_STOP_COVERAGE,
    CL_FORECAST_STOP_TIME,
    CL_FORECAST_STOP_CELLS,
    CL_FORECAST_STOP_STEPS
} cl_forecast_stop;

typedef struct {
    double k; /* 1/h, the colony's growth rate (0: it does not grow in number) */
    double amplitude; /* N(t) ~ amplitude e^{kt} once grown */
    double n0; /* the cells it starts with */
    double cap; /* the most cells it holds (a channel's); INFINITY elsewhere */
    double mean_area; /* um^2, a cell's mean area in balanced growth */
    double dt; /* h, the step (estimated for adaptive methods) */
    int dt_estimated; /* the method picks dt itself: the forecast is rougher */
    int stop; /* cl_forecast_stop: the stop met first */
    double t_stop; /* h, simulated time at the stop */
    double steps; /* steps to the stop */
    double peak_cells; /* the most cells at once */
    double cell_steps; /* sum over steps of the cells */
} cl_forecast;

/* Fills f from the scene. Returns 0, or -1 when no stop the scene gives can
 * be predicted (why: the reason, in a sentence). */
int cl_forecast_scene(const cl_scene *sc, cl_forecast *f, char *why, size_t size);
/* The forecast's cells at simulated time t (h). */
double cl_forecast_cells_at(const cl_forecast *f, double t);
/* The sum over the forecast's steps of N^p (p = 1: its cell-steps), from
 * the integral of N(t)^p over [0, t_stop] divided by dt. */
double cl_forecast_sum_power(const cl_forecast *f, double p);
/* The population growth rate k of the growth law (Euler-Lotka), 1/h:
 * ld, d0 in um, g0 in um/h, w the spread. */
double cl_forecast_growth_rate(double ld, double d0, double g0, double w);
/* The mean backbone length (um) of a colony in balanced exponential growth. */
double cl_forecast_mean_length(double ld, double d0, double g0, double w);
/* The name of a stop ("coverage", "time", "cells", "steps"). */
const char *cl_forecast_stop_name(int stop);
#endif
