/* growth_rate.c: the measured and predicted growth rates (growth_rate.h).
 * The fit also skips points with n <= 0. The Euler-Lotka root takes a fixed
 * amount of work: 200 bisections over [0, 10 ln2 g0(1+w) / c], c = (l_d + d0)/2,
 * with E[exp(-k tau)] by Simpson's rule on 2000 intervals, so the same
 * arguments always give the same bits. */
#include "growth_rate.h"
#include <math.h>

double cl_fit_log_growth(const double *t, const double *n, size_t count, double nmin)
{
    double st = 0, sy = 0, stt = 0, sty = 0;
    size_t m = 0;
    for (size_t k = 0; k < count; k++) {
        if (n[k] < nmin || n[k] <= 0) continue;
        double y = log(n[k]);
        st += t[k];
        sy += y;
        stt += t[k] * t[k];
        sty += t[k] * y;
        m++;
    }
    if (m < 2) return 0.0;
    double den = (double)m * stt - st * st;
    return den > 0 ? ((double)m * sty - st * sy) / den : 0.0;
}

double cl_growth_rate_paper(double ld, double d0, double g0)
{
    return 2.0 * log(2.0) * g0 / (ld + d0);
}

/* E[exp(-k c / g)] for g uniform on [a, b], by composite Simpson's rule
 * (the integrand is smooth on the interval). */
static double mean_survival(double k, double c, double a, double b)
{
    const int n = 2000;
    double h = (b - a) / n, s = 0.0;
    for (int i = 0; i <= n; i++) {
        double g = a + i * h, w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
        s += w * exp(-k * c / g);
    }
    return s * h / 3.0 / (b - a);
}

double cl_growth_rate_euler_lotka(double ld, double d0, double g0, double w)
{
    double c = 0.5 * (ld + d0);
    if (w <= 0.0) return log(2.0) * g0 / c;
    double a = g0 * (1.0 - w), b = g0 * (1.0 + w);
    double lo = 0.0, hi = 10.0 * log(2.0) * b / c; /* 2E[.] - 1 is > 0 at lo, < 0 at hi */
    for (int it = 0; it < 200; it++) {
        double mid = 0.5 * (lo + hi);
        if (2.0 * mean_survival(mid, c, a, b) > 1.0) lo = mid;
        else hi = mid;
    }
    return 0.5 * (lo + hi);
}
