/* forecast_cost.h: what a run costs on a machine: a model of the wall time
 * of its steps, fitted on runs measured there (core/forecast.h predicts the
 * steps and cells it is applied to). Pure arithmetic.
 *
 *   wall = step_s x steps + cell_step_s x E x sum over steps of N (N / N_ref)^alpha
 *
 * step_s is what a step costs whatever the colony's size (the step loop,
 * output, guards); cell_step_s what a cell-step costs at N_ref cells with one
 * force evaluation; a cell-step costs more in larger colonies (memory and
 * cache: about 3x from 1,000 to 91,000 cells, alpha = ln 3 / ln 91 = 0.24);
 * E is the method's cost per step relative to explicit Euler
 * (cl_cost_evaluations). */
#ifndef CL_FORECAST_COST_H
#define CL_FORECAST_COST_H
#include "forecast.h"
#include <stddef.h>

typedef struct {
    double step_s; /* s per step */
    double cell_step_s; /* s per cell-step at reference_cells, per Euler evaluation */
    double size_exponent; /* alpha */
    double reference_cells; /* N_ref */
    long observations; /* the runs it was fitted on (0: none, a default) */
} cl_cost_model;

/* The model of an unmeasured machine: the project's benchmarks (docs/benchmarks.md) */
#define CL_COST_DEFAULT_STEP_S 2e-6
#define CL_COST_DEFAULT_CELL_STEP_S 150e-9
#define CL_COST_DEFAULT_EXPONENT 0.2436
#define CL_COST_REFERENCE_CELLS 1000.0
void cl_cost_model_default(cl_cost_model *m);
/* 0 when every parameter is finite and in range; else -1 with why. */
int cl_cost_model_check(const cl_cost_model *m, char *why, size_t size);
/* The model's canonical JSON (keys sorted, shortest exact decimals) into
 * buf; the length, or -1 when it does not fit. */
int cl_cost_model_json(const cl_cost_model *m, char *buf, size_t size);

/* A method's cost per step relative to explicit Euler: its force evaluations
 * weighted by what each costs (docs/benchmarks.md: heun 1.74, adaptive
 * 1.83, euler_stable 1.05, implicit 2.13). */
double cl_cost_evaluations(int method);
/* Predicted wall time (s) of a run of forecast f with method. */
double cl_cost_predict_s(const cl_cost_model *m, const cl_forecast *f, int method);

/* One measured run: its steps, cell-steps, wall time and method; the size
 * its cells had, from f (its forecast's curve, scaled to the measured
 * cell-steps) or, f NULL, a colony of a constant `cells`. */
typedef struct {
    double steps, cell_steps, wall_s;
    int method;
    const cl_forecast *f;
    double cells;
} cl_cost_obs;

/* Fits m on n runs, minimising the squared relative error of the wall time:
 * step_s and cell_step_s (>= 0) by least squares at each alpha of a grid
 * in [0, 0.6], alpha the best one when the runs' sizes span a factor of 4
 * or more, else the default exponent. Returns 0, or -1 (why) when fewer
 * than 2 runs are usable or the fit is degenerate. */
int cl_cost_fit(const cl_cost_obs *o, size_t n, cl_cost_model *m, char *why, size_t size);
#endif
