#include "welford.h"
#include <math.h>

double cl_welford_std(const cl_welford *w) { return w->n > 1.0 ? sqrt(w->m2 / (w->n - 1.0)) : 0.0; }
double cl_welford_sem(const cl_welford *w)
{
    return w->n > 1.0 ? cl_welford_std(w) / sqrt(w->n) : 0.0;
}
