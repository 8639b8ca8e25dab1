/* cost_check.c: the cost model checked out of sample (cost.h): fitted on the
 * done jobs of some sweeps, it predicts the done jobs of others, and the
 * predicted wall time, steps and peak cells are set against the measured. */
#include "cost.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    const cl_cost_model *m;
    int csv;
    FILE *out;
    double *ratio, *steps, *peak;
    size_t n, cap, unpredicted;
    cl_error *err;
} check_walk;

static int push(check_walk *w, double r, double s, double p)
{
    if (w->n == w->cap) {
        size_t cap = w->cap ? 2 * w->cap : 64;
        double *a = realloc(w->ratio, cap * sizeof *a);
        if (a) w->ratio = a;
        double *b = a ? realloc(w->steps, cap * sizeof *b) : NULL;
        if (b) w->steps = b;
        double *c = b ? realloc(w->peak, cap * sizeof *c) : NULL;
        if (!c) return cl_fail(w->err, CL_ENOMEM, "out of memory");
        w->peak = c;
        w->cap = cap;
    }
    w->ratio[w->n] = r;
    w->steps[w->n] = s;
    w->peak[w->n] = p;
    w->n++;
    return 0;
}

static int check_run(void *ctx, const cl_cost_run *r)
{
    check_walk *w = ctx;
    cl_job_cost c;
    int rc = cl_cost_job(w->m, r->scene, &c, w->err);
    if (rc) return rc;
    if (!c.ok) {
        w->unpredicted++;
        return 0;
    }
    double ratio = c.wall_s / r->attempt_s;
    if (w->csv)
        fprintf(w->out, "%.16s,%s,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.8g,%.8g,%.8g,%.8g,%.8g,%s\n",
                r->key, r->sweep, c.wall_s, r->attempt_s, ratio, c.f.steps, r->steps,
                c.f.peak_cells, r->cells, c.f.k, c.f.amplitude, c.f.n0,
                isfinite(c.f.cap) ? c.f.cap : -1.0, c.f.dt, r->result ? r->result : "");
    else
        fprintf(w->out,
                "  %.16s %-16.16s wall %8.1f s / %8.1f s = %5.2f  steps %9.0f / %9.0f  peak %7.0f "
                "/ %7.0f\n",
                r->key, r->sweep, c.wall_s, r->attempt_s, ratio, c.f.steps, r->steps,
                c.f.peak_cells, r->cells);
    return push(w, ratio, c.f.steps / r->steps, c.f.peak_cells / r->cells);
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* the q-quantile of v[0..n) (sorted in place), linear between ranks */
static double quantile(double *v, size_t n, double q)
{
    if (n == 0) return NAN;
    qsort(v, n, sizeof *v, cmp);
    double x = q * (double)(n - 1);
    size_t i = (size_t)floor(x);
    return i + 1 < n ? v[i] + (x - (double)i) * (v[i + 1] - v[i]) : v[n - 1];
}

static void figures(check_walk *w, const char *fit, const char *predict, int csv)
{
    double *dev = malloc((w->n ? w->n : 1) * sizeof *dev);
    if (!dev) return;
    for (size_t k = 0; k < w->n; k++) dev[k] = fabs(w->ratio[k] - 1.0);
    double med = quantile(w->ratio, w->n, 0.5), p90 = quantile(dev, w->n, 0.9),
           steps = quantile(w->steps, w->n, 0.5), peak = quantile(w->peak, w->n, 0.5);
    const char *c = csv ? "# " : "";
    fprintf(w->out,
            "%sfitted on %s, predicting %s: %zu jobs (%zu without a prediction)\n"
            "%swall time predicted/measured: median %.3f, 90th percentile of |ratio - 1| %.3f "
            "(targets: median within 0.8-1.2, 90th percentile within 0.5): %s\n"
            "%ssteps predicted/measured: median %.3f; peak cells predicted/measured: median %.3f\n",
            c, fit, predict, w->n, w->unpredicted, c, med, p90,
            w->n && fabs(med - 1) <= 0.2 && p90 <= 0.5 ? "met" : "missed", c, steps, peak);
    free(dev);
}

int cl_cost_check(cl_db *db, const char *fit_sweeps, const char *predict_sweeps, int csv, FILE *out,
                  cl_error *err)
{
    cl_cost_model m;
    char why[240], json[512];
    int fitted = 0, rc;
    if (!strcmp(fit_sweeps, "calibrate")) { /* this host's newest stored model instead */
        char host[256];
        cl_cost_model_row row;
        cl_cost_host(host, sizeof host);
        rc = cl_jobs_cost_model_newest(db, host, stderr, &row, &fitted, err);
        m = row.model;
        snprintf(why, sizeof why, "this host (%s) has no stored cost model", host);
    } else
        rc =
            cl_jobs_cost_fit(db, fit_sweeps, cl_cost_read_scene, &m, &fitted, why, sizeof why, err);
    if (rc) return rc;
    if (!fitted) return cl_fail(err, CL_EINPUT, "no model fitted on %s: %s", fit_sweeps, why);
    cl_cost_model_json(&m, json, sizeof json);
    char cpu[256];
    cl_cost_cpu(cpu, sizeof cpu);
    fprintf(out, "%smodel fitted on the done jobs of %s (this CPU: %s): %s\n", csv ? "# " : "",
            fit_sweeps, cpu, json);
    if (csv)
        fprintf(out, "key,sweep,predicted_wall_s,wall_s,ratio,predicted_steps,steps,"
                     "predicted_peak_cells,cells,k,amplitude,n0,cap,dt,result\n");
    check_walk w = {.m = &m, .csv = csv, .out = out, .err = err};
    rc = cl_jobs_each_cost_run(db, predict_sweeps, 0, check_run, &w, err);
    if (!rc && w.n == 0)
        rc = cl_fail(err, CL_EINPUT, "%s has no done job to predict", predict_sweeps);
    if (!rc) figures(&w, fit_sweeps, predict_sweeps, csv);
    free(w.ratio);
    free(w.steps);
    free(w.peak);
    return rc;
}
