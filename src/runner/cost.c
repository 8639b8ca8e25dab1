/* cost.c: jobs priced before they run (cost.h). */
#include "cost.h"
#include "run_scene.h"
#include "../input/scene_yaml.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

void cl_cost_host(char *out, size_t size)
{
    if (gethostname(out, size) != 0 || !out[0]) snprintf(out, size, "unknown-host");
    out[size - 1] = 0;
}

void cl_cost_cpu(char *out, size_t size)
{
    snprintf(out, size, "unknown CPU");
    FILE *f = fopen("/proc/cpuinfo", "r");
    if (!f) return;
    char line[512];
    while (fgets(line, sizeof line, f)) {
        char *colon = strchr(line, ':');
        if (strncmp(line, "model name", 10) || !colon) continue;
        colon += 1 + strspn(colon + 1, " \t");
        colon[strcspn(colon, "\n")] = 0;
        for (char *p = colon; *p; p++)
            if ((unsigned char)*p < 0x20) *p = ' ';
        if (*colon) snprintf(out, size, "%s", colon);
        break;
    }
    fclose(f);
}

int cl_cost_read_scene(const char *json, cl_scene *sc, cl_error *err)
{
    cl_ydoc doc;
    int rc = cl_ydoc_load_string(&doc, json, "jobs.scene", err);
    if (rc) return rc;
    rc = cl_scene_decode(sc, &doc, err);
    cl_ydoc_free(&doc);
    return rc;
}

int cl_cost_choose(cl_db *db, FILE *warn, cl_cost_choice *c, cl_error *err)
{
    char host[256];
    cl_cost_host(host, sizeof host);
    if (db) return cl_jobs_cost_choose(db, host, cl_cost_read_scene, warn, c, err);
    memset(c, 0, sizeof *c);
    cl_cost_model_default(&c->m);
    c->from = CL_COST_FROM_DEFAULT;
    snprintf(c->source, sizeof c->source,
             "cost model: a built-in default for an unmeasured machine: run colony calibrate");
    return 0;
}

int cl_cost_job(const cl_cost_model *m, const char *scene_json, cl_job_cost *out, cl_error *err)
{
    memset(out, 0, sizeof *out);
    cl_scene sc;
    int rc = cl_cost_read_scene(scene_json, &sc, err);
    if (rc) return rc;
    out->method = sc.integrator.method;
    out->ok = cl_forecast_scene(&sc, &out->f, out->why, sizeof out->why) == 0;
    if (out->ok) out->wall_s = cl_cost_predict_s(m, &out->f, out->method);
    cl_scene_free(&sc);
    return 0;
}

void cl_cost_totals_add(cl_cost_totals *t, const char *key, const cl_job_cost *c)
{
    t->jobs++;
    if (!c->ok) {
        t->unpredicted++;
        return;
    }
    t->rough += c->f.dt_estimated;
    t->cell_steps += c->f.cell_steps;
    t->wall_s += c->wall_s;
    if (c->wall_s > t->longest_s) {
        t->longest_s = c->wall_s;
        snprintf(t->longest_key, sizeof t->longest_key, "%.16s", key);
    }
}

void cl_cost_duration(double s, char *out, size_t size)
{
    if (!(s >= 0) || !isfinite(s)) snprintf(out, size, "?");
    else if (s < 60) snprintf(out, size, "%.2g s", s);
    else if (s < 3600) snprintf(out, size, "%ld min %02ld s", (long)s / 60, (long)s % 60);
    else snprintf(out, size, "%ld h %02ld min", (long)s / 3600, ((long)s % 3600) / 60);
}

void cl_cost_totals_print(FILE *out, const char *name, const cl_cost_totals *t,
                          const cl_cost_choice *c, const char *prefix)
{
    char longest[48];
    cl_cost_duration(t->longest_s, longest, sizeof longest);
    fprintf(out,
            "%spredicted for %s: %zu jobs, %.3g cell-steps, %.3g CPU-hours; longest job %s (%s)\n",
            prefix, name, t->jobs, t->cell_steps, t->wall_s / 3600.0, longest,
            t->longest_key[0] ? t->longest_key : "-");
    if (t->unpredicted)
        fprintf(out, "%s  %zu jobs have no prediction (a stop their growth law never reaches)\n",
                prefix, t->unpredicted);
    if (t->rough)
        fprintf(out,
                "%s  %zu jobs use an adaptive step: their steps are estimated from the contact "
                "stiffness, rougher\n",
                prefix, t->rough);
    fprintf(out, "%s  %s\n", prefix, c->source);
}

void cl_cost_job_print(FILE *out, const char *key, const cl_job_cost *c, const char *prefix)
{
    if (!c->ok) {
        fprintf(out, "%s%.16s  no prediction: %s\n", prefix, key, c->why);
        return;
    }
    char wall[48];
    cl_cost_duration(c->wall_s, wall, sizeof wall);
    fprintf(out, "%s%.16s  steps %.3g%s  peak cells %.0f  cell-steps %.3g  wall %s\n", prefix, key,
            c->f.steps, c->f.dt_estimated ? " (adaptive: rough)" : "", c->f.peak_cells,
            c->f.cell_steps, wall);
}

int cl_cost_sweep_report(cl_db *db, const cl_sweep *sw, int list, FILE *out, cl_error *err)
{
    cl_cost_choice c;
    int rc = cl_cost_choose(db, stderr, &c, err);
    if (rc) return rc;
    cl_cost_totals t = {0}, held = {0}; /* held: precision targets' seeds past their pilots */
    if (list) fprintf(out, "predicted per job (%s):\n", sw->name);
    for (size_t k = 0; k < sw->njobs; k++) {
        cl_job_cost jc;
        if ((rc = cl_cost_job(&c.m, sw->jobs[k].scene, &jc, err))) return rc;
        if (list) cl_cost_job_print(out, sw->jobs[k].key, &jc, sw->jobs[k].held ? "  held " : "  ");
        cl_cost_totals_add(sw->jobs[k].held ? &held : &t, sw->jobs[k].key, &jc);
    }
    cl_cost_totals_print(out, sw->name, &t, &c, "");
    if (held.jobs) {
        char at_most[64];
        cl_cost_duration(held.wall_s, at_most, sizeof at_most);
        fprintf(out,
                "held back by precision targets: at most %zu more jobs, %.3g cell-steps, %.3g "
                "CPU-hours (%s) if every group takes its maximum; the pilots decide how many run\n",
                held.jobs, held.cell_steps, held.wall_s / 3600, at_most);
    }
    return 0;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

long cl_cost_propose_time(const double *task_s, size_t n, long signal_s, char *out, size_t size)
{
    double q = 0;
    double *v = n ? malloc(n * sizeof *v) : NULL;
    if (v) {
        memcpy(v, task_s, n * sizeof *v);
        qsort(v, n, sizeof *v, cmp_double);
        size_t rank = (size_t)ceil(0.95 * (double)n); /* nearest rank */
        q = v[rank > 0 ? rank - 1 : 0];
        free(v);
    }
    double s = q * CL_COST_TIME_SAFETY + (double)(signal_s > 0 ? signal_s : 0);
    long minutes = (long)ceil(s / 60.0 - 1e-9);
    if (minutes < 1) minutes = 1;
    snprintf(out, size, "%ld:%02ld:00", minutes / 60, minutes % 60);
    return minutes * 60;
}

int cl_cost_array_price(const cl_cost_model *m, const char *const *scenes, const char *const *keys,
                        size_t n, size_t K, long signal_s, cl_cost_array *out, cl_error *err)
{
    memset(out, 0, sizeof *out);
    K = K ? K : 1;
    size_t ntasks = (n + K - 1) / K;
    double *task = calloc(ntasks ? ntasks : 1, sizeof *task);
    if (!task) return cl_fail(err, CL_ENOMEM, "out of memory");
    for (size_t k = 0; k < n; k++) {
        cl_job_cost c;
        int rc = cl_cost_job(m, scenes[k], &c, err);
        if (rc) {
            free(task);
            return rc;
        }
        cl_cost_totals_add(&out->totals, keys[k], &c);
        task[k / K] += c.wall_s;
    }
    if (!out->totals.unpredicted && ntasks) {
        out->seconds = cl_cost_propose_time(task, ntasks, signal_s, out->time, sizeof out->time);
        double *v = task;
        qsort(v, ntasks, sizeof *v, cmp_double);
        size_t rank = (size_t)ceil(0.95 * (double)ntasks);
        out->q95_s = v[rank > 0 ? rank - 1 : 0];
    }
    free(task);
    return 0;
}

long cl_cost_slurm_seconds(const char *t)
{
    long f[4] = {0};
    int nf = 0, days = 0;
    const char *p = t, *dash = strchr(t, '-');
    if (dash) {
        char *end;
        long d = strtol(t, &end, 10);
        if (end != dash || d < 0) return -1;
        days = (int)d;
        p = dash + 1;
    }
    while (*p && nf < 3) {
        char *end;
        if (*p < '0' || *p > '9') return -1;
        f[nf++] = strtol(p, &end, 10);
        p = end;
        if (*p == ':') p++;
        else if (*p) return -1;
    }
    if (*p || nf == 0) return -1;
    if (dash) { /* D-H, D-H:M, D-H:M:S */
        return ((days * 24 + f[0]) * 60 + f[1]) * 60 + f[2];
    }
    if (nf == 1) return f[0] * 60; /* M */
    if (nf == 2) return f[0] * 60 + f[1]; /* M:S */
    return (f[0] * 60 + f[1]) * 60 + f[2]; /* H:M:S */
}

/* ---- colony calibrate ---- */

/* the built-in scenes: the paper's physics at its dt (growth, division, contacts, noise), in a
   packed lattice like a grown colony's (aligned newborns, rows 0.98 d0 apart, packing 0.9), so
   that a cell-step costs what it does in a real colony; at most a quarter of an hour of
   growth, so that none divides and each keeps its size */
static const int calib[] = {100, 1000, 8000, 32000};
#define CALIB_MOST_STEPS 12500

static int lattice(cl_scene *sc, int n)
{
    const double dx = 3.6, dy = 0.98; /* tip to tip 3.5 um, side by side 0.98 um */
    int cols = (int)ceil(sqrt(n * dy / dx)), rows = (n + cols - 1) / cols;
    cl_init_cell *c = calloc((size_t)n, sizeof *c);
    if (!c) return -1;
    for (int k = 0; k < n; k++) {
        int i = k % cols, j = k / cols;
        c[k].x[0] = (i - 0.5 * (cols - 1)) * dx + (j % 2) * 0.5 * dx;
        c[k].x[1] = (j - 0.5 * (rows - 1)) * dy;
        c[k].length = 2.5;
    }
    sc->initial.kind = CL_INIT_LIST;
    sc->initial.cells = c;
    sc->initial.ncells = n;
    return 0;
}

static int run_one(int n, long steps, double *wall, uint64_t *cell_steps, cl_error *err)
{
    char yaml[1024];
    snprintf(yaml, sizeof yaml,
             "name: calibrate\nsurface: {kind: plane}\n"
             "effects: {growth: {rate: 3 um/h, spread: 0.5}, division: {length: 6 um}, "
             "contact: {stiffness: 4 MPa}, noise: {form: per_step, amplitude: 1000 pN}}\n"
             "integrator: {method: euler, dt: 0.072 s}\n"
             "initial: {kind: single}\nstop: {steps: %ld}\n",
             steps);
    cl_ydoc doc;
    cl_scene sc;
    int rc = cl_ydoc_load_string(&doc, yaml, "calibrate", err);
    if (rc) return rc;
    rc = cl_scene_decode(&sc, &doc, err);
    cl_ydoc_free(&doc);
    if (rc) return rc;
    if (lattice(&sc, n)) {
        cl_scene_free(&sc);
        return cl_fail(err, CL_ENOMEM, "out of memory");
    }
    cl_run_opts o = {0};
    cl_run_summary s;
    rc = cl_run_scene(&sc, &o, &s, err);
    cl_scene_free(&sc);
    *wall = s.attempt_s;
    *cell_steps = s.cell_steps;
    return rc;
}

int cl_cost_calibrate(double budget_s, FILE *log, cl_cost_model *m, cl_error *err)
{
    enum { N = sizeof calib / sizeof calib[0] };
    cl_cost_obs o[N];
    cl_cost_model guess;
    cl_cost_model_default(&guess);
    double share = budget_s / (N + 1); /* a share each, and one to spare */
    for (int k = 0; k < N; k++) {
        double n = calib[k], per_step = guess.step_s + guess.cell_step_s * n *
                                                           pow(n / 1000.0, guess.size_exponent);
        long steps = (long)fmin(CALIB_MOST_STEPS, fmax(20.0, share / per_step));
        double wall;
        uint64_t cs;
        int rc = run_one(calib[k], steps, &wall, &cs, err);
        if (rc) return rc;
        o[k] = (cl_cost_obs){(double)steps,       (double)cs, wall,
                             CL_INTEGRATOR_EULER, NULL,       (double)cs / (double)steps};
        if (log)
            fprintf(log, "  %6d cells, %7ld steps: %.3g s, %.3g ns per cell-step\n", calib[k],
                    steps, wall, 1e9 * wall / (double)cs);
    }
    char why[200];
    if (cl_cost_fit(o, N, m, why, sizeof why))
        return cl_fail(err, CL_EINPUT, "the calibration runs give no model: %s", why);
    return 0;
}
