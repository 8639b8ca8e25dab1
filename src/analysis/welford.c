/* welford.c: the spreads of a Welford accumulator (welford.h, where adding
 * and merging are inline). Both use the sample variance m2 / (n - 1) and are
 * 0, not NaN, for fewer than two values. */
#include "welford.h"
#include <math.h>

double cl_welford_std(const cl_welford *w) { return w->n > 1.0 ? sqrt(w->m2 / (w->n - 1.0)) : 0.0; }
double cl_welford_sem(const cl_welford *w)
{
    return w->n > 1.0 ? cl_welford_std(w) / sqrt(w->n) : 0.0;
}
