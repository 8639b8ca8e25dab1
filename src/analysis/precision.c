/* precision.c: the seeds an ensemble needs for a standard error (precision.h). */
#include "precision.h"
#include <math.h>

double cl_precision_goal(const cl_precision_slice *sl, double error, int relative)
{
    return relative ? error * fabs(sl->mean) : error;
}

double cl_precision_seeds_needed(double std, double goal)
{
    if (!(goal > 0)) return INFINITY;
    double x = std * std / (goal * goal);
    double whole = nearbyint(x);
    /* s^2/e^2 computed as 16.000000000000004 asks for 16 seeds, not 17 */
    if (fabs(x - whole) <= 1e-9 * fmax(1.0, whole)) return whole;
    return ceil(x);
}

int cl_precision_estimable(const cl_precision_slice *sl, long needed)
{
    return sl->seeds >= 2 && sl->seeds >= needed && isfinite(sl->mean) && isfinite(sl->std);
}

double cl_precision_reached(const cl_precision_slice *sl)
{
    return sl->seeds > 0 ? sl->std / sqrt((double)sl->seeds) : INFINITY;
}

int cl_precision_mean_away_from_zero(const cl_precision_slice *sl)
{
    return fabs(sl->mean) > 2.0 * cl_precision_reached(sl);
}

void cl_precision_decide(const cl_precision_slice *sl, size_t n, long pilot, long max, double error,
                         int relative, cl_precision_decision *d)
{
    *d = (cl_precision_decision){
        .wanted = -INFINITY, .setter = -1, .first_sparse = -1, .first_near_zero = -1};
    for (size_t k = 0; k < n; k++) {
        if (!cl_precision_estimable(&sl[k], pilot)) {
            if (d->first_sparse < 0) d->first_sparse = (long)k;
            d->sparse++;
            continue;
        }
        if (relative && !cl_precision_mean_away_from_zero(&sl[k])) {
            if (d->first_near_zero < 0) d->first_near_zero = (long)k;
            d->near_zero++;
            continue;
        }
        double want =
            cl_precision_seeds_needed(sl[k].std, cl_precision_goal(&sl[k], error, relative));
        if (want > d->wanted) {
            d->wanted = want;
            d->setter = (long)k;
        }
    }
    if (d->setter < 0) d->wanted = INFINITY; /* nothing to estimate: the most seeds allowed */
    d->unmet = d->wanted > (double)max;
    d->seeds = d->unmet ? max : d->wanted < (double)pilot ? pilot : (long)d->wanted;
}
