/* welford.h: one-pass mean and variance (Welford), mergeable across jobs
 * (Chan, Golub and LeVeque), so an ensemble over any subset of seeds can be
 * built from per-job accumulators in any order. */
#ifndef CL_WELFORD_H
#define CL_WELFORD_H

typedef struct {
    double n, mean, m2;
} cl_welford;

static inline void cl_welford_add(cl_welford *w, double x)
{
    w->n += 1.0;
    double d = x - w->mean;
    w->mean += d / w->n;
    w->m2 += d * (x - w->mean);
}

static inline void cl_welford_merge(cl_welford *a, const cl_welford *b)
{
    if (b->n == 0) return;
    if (a->n == 0) {
        *a = *b;
        return;
    }
    double n = a->n + b->n, d = b->mean - a->mean;
    a->mean += d * b->n / n;
    a->m2 += b->m2 + d * d * a->n * b->n / n;
    a->n = n;
}

/* Sample standard deviation (n - 1); 0 for fewer than two values. */
double cl_welford_std(const cl_welford *w);
/* Standard error of the mean, std / sqrt(n); 0 for fewer than two values. */
double cl_welford_sem(const cl_welford *w);
#endif
