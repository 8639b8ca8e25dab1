/* growth_rate.h: the colony's exponential growth rate, measured and predicted.
 *
 * Measured: k_g is the least-squares slope of ln N(t).
 * Predicted: with dl/dt = g, g uniform in [g0(1-w), g0(1+w)] drawn afresh
 * for every newborn, and division at l_d into two daughters of length
 * (l_d - d0)/2, a cell lives tau = (l_d + d0)/(2g). Cell lifetimes are
 * independent, so the population is a Bellman-Harris branching process whose
 * Malthusian rate k solves the Euler-Lotka equation 2 E[exp(-k tau)] = 1.
 * The paper's k = 2 ln2 g0/(l_d + d0) is the w = 0 case. A spread w > 0
 * lowers the rate (0.561/h instead of 0.594/h for l_d = 6, w = 1/2): the
 * mean lifetime E[c/g] exceeds c/g0, and that outweighs the head start of
 * fast-growing lineages. */
#ifndef CL_GROWTH_RATE_H
#define CL_GROWTH_RATE_H
#include <stddef.h>

/* Slope of ln n against t over points with n >= nmin (0 when < 2 points). */
double cl_fit_log_growth(const double *t, const double *n, size_t count, double nmin);
/* The paper's formula, 2 ln2 g0 / (l_d + d0). */
double cl_growth_rate_paper(double ld, double d0, double g0);
/* The Euler-Lotka rate for uniform g in [g0(1-w), g0(1+w)]. */
double cl_growth_rate_euler_lotka(double ld, double d0, double g0, double w);
#endif
