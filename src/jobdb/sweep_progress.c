/* sweep_progress.c: a sweep's progress line (sweep_progress.h). Each sample
 * reads every job of the sweep and keeps its step and cell count, so the rate
 * counts only the steps made between samples (a job first seen later counts
 * from step 0). The ETA assumes each job left takes the done jobs' mean wall
 * time; while fewer than CL_PROGRESS_FEW_DONE are done, each job's wall time
 * predicted from its scene by the cost model (read without the input layer,
 * cl_jobs_forecast_scene), computed once per job. */
#include "sweep_progress.h"
#include <math.h>
#include <sqlite3.h>
#include <stdio.h>
#include <unistd.h>
#include <stdlib.h>
#include <string.h>

void cl_sweep_progress_init(cl_sweep_progress *p) { memset(p, 0, sizeof *p); }

void cl_sweep_progress_free(cl_sweep_progress *p)
{
    free(p->seen_id);
    free(p->seen_step);
    free(p->seen_cells);
    free(p->seen_pred);
    memset(p, 0, sizeof *p);
}

/* A job's predicted wall time (s), NaN when its scene gives none; the model is chosen once. */
static int predict_job(cl_sweep_progress *p, cl_db *db, const char *scene, double *out,
                       cl_error *err)
{
    *out = -1; /* tried: -1 stays when there is no prediction */
    if (!scene) return 0;
    if (!p->cost_chosen) {
        char host[256];
        if (gethostname(host, sizeof host) != 0) snprintf(host, sizeof host, "unknown-host");
        host[sizeof host - 1] = 0;
        int rc = cl_jobs_cost_choose(db, host, cl_jobs_forecast_scene, NULL, &p->cost, err);
        if (rc) return rc;
        p->cost_chosen = 1;
    }
    cl_scene sc;
    cl_forecast f;
    cl_error e;
    char why[200];
    if (cl_jobs_forecast_scene(scene, &sc, &e) || cl_forecast_scene(&sc, &f, why, sizeof why))
        return 0;
    *out = cl_cost_predict_s(&p->cost.m, &f, sc.integrator.method);
    return 0;
}

static long find_seen(const cl_sweep_progress *p, long long id)
{
    for (size_t k = 0; k < p->nseen; k++)
        if (p->seen_id[k] == id) return (long)k;
    return -1;
}

int cl_sweep_progress_sample(cl_sweep_progress *p, cl_db *db, const char *sweep, double now,
                             cl_error *err)
{
    sqlite3_stmt *st;
    const char *q =
        "SELECT id, status, coalesce(step, 0), coalesce(cells, 0), coalesce(wall_s, 0), scene "
        "FROM jobs "
        "WHERE (?1 IS NULL OR id IN (SELECT job FROM sweep_jobs WHERE sweep = ?1))";
    if (sqlite3_prepare_v2(db->h, q, -1, &st, NULL) != SQLITE_OK)
        return cl_db_fail(db, sqlite3_errcode(db->h), "read the jobs' progress", err);
    if (sweep) sqlite3_bind_text(st, 1, sweep, -1, SQLITE_STATIC);
    else sqlite3_bind_null(st, 1);
    int first = p->t0 == 0, want = p->done < CL_PROGRESS_FEW_DONE; /* predictions still used */
    p->jobs = p->done = p->running = p->left = p->failed = 0;
    double done_wall = 0, pred_left = 0;
    p->running_wall = 0;
    int rc;
    while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
        long long id = sqlite3_column_int64(st, 0), step = sqlite3_column_int64(st, 2);
        const char *status = (const char *)sqlite3_column_text(st, 1);
        int cells = sqlite3_column_int(st, 3);
        double wall = sqlite3_column_double(st, 4);
        p->jobs++;
        if (!strcmp(status, "done")) {
            p->done++;
            done_wall += wall;
        } else if (!strcmp(status, "running")) {
            p->running++;
            p->running_wall += wall;
        } else if (!strcmp(status, "failed")) p->failed++;
        else p->left++;
        long k = find_seen(p, id);
        if (k < 0) {
            size_t n = p->nseen + 1;
            long long *a = realloc(p->seen_id, n * sizeof *a),
                      *b = a ? realloc(p->seen_step, n * sizeof *b) : NULL;
            if (a) p->seen_id = a;
            if (b) p->seen_step = b;
            int *c = b ? realloc(p->seen_cells, n * sizeof *c) : NULL;
            if (c) p->seen_cells = c;
            double *d = c ? realloc(p->seen_pred, n * sizeof *d) : NULL;
            if (!d) {
                sqlite3_finalize(st);
                return cl_fail(err, CL_ENOMEM, "out of memory");
            }
            p->seen_pred = d;
            k = (long)p->nseen++;
            p->seen_id[k] = id;
            /* a job first seen after the first sample counts from step 0 when it is new work */
            p->seen_step[k] = first ? step : 0;
            p->seen_cells[k] = first ? cells : 1;
            p->seen_pred[k] = NAN;
        }
        int open = strcmp(status, "done") && strcmp(status, "failed");
        if (open && want && isnan(p->seen_pred[k]) &&
            predict_job(p, db, (const char *)sqlite3_column_text(st, 5), &p->seen_pred[k], err)) {
            sqlite3_finalize(st);
            return err->code;
        }
        double pj = p->seen_pred[k]; /* NaN: not predicted, -1: no prediction */
        if (open)
            pred_left += pj >= 0 ? fmax(0.0, pj - (!strcmp(status, "running") ? wall : 0)) : NAN;
        if (step > p->seen_step[k]) {
            /* steps since the last sample at the mean of the cell counts then and now */
            p->cell_steps +=
                (double)(step - p->seen_step[k]) * 0.5 * (double)(cells + p->seen_cells[k]);
        }
        p->seen_step[k] = step;
        p->seen_cells[k] = cells;
    }
    sqlite3_finalize(st);
    if (rc != SQLITE_DONE) return cl_db_fail(db, rc, "read the jobs' progress", err);
    p->mean_done_wall = p->done ? done_wall / p->done : 0;
    p->predicted_left = pred_left; /* NaN when a job has no prediction */
    if (first) p->t0 = now;
    p->t_last = now;
    return 0;
}

double cl_sweep_progress_eta(const cl_sweep_progress *p, int workers)
{
    if (p->left + p->running == 0) return 0;
    int w0 = workers > 0 ? workers : (p->running > 0 ? p->running : 1);
    if (p->done < CL_PROGRESS_FEW_DONE && p->predicted_left >= 0) return p->predicted_left / w0;
    if (p->mean_done_wall <= 0) return -1;
    double work = p->mean_done_wall * (p->left + p->running) - p->running_wall;
    if (work < 0) work = 0;
    int w = workers > 0 ? workers : (p->running > 0 ? p->running : 1);
    return work / w;
}

static void duration(double s, char *buf, size_t size)
{
    if (s < 0) snprintf(buf, size, "?");
    else if (s < 60) snprintf(buf, size, "%.0f s", s);
    else if (s < 3600)
        snprintf(buf, size, "%.0f min %02.0f s", (double)((long)s / 60), (double)((long)s % 60));
    else
        snprintf(buf, size, "%.0f h %02.0f min", (double)((long)s / 3600),
                 (double)(((long)s % 3600) / 60));
}

void cl_sweep_progress_format(const cl_sweep_progress *p, int workers, char *buf, size_t size)
{
    char eta[48], rate[48] = "- cell-steps/s";
    double dt = p->t_last - p->t0;
    if (dt > 0 && p->cell_steps > 0)
        snprintf(rate, sizeof rate, "%.2g cell-steps/s", p->cell_steps / dt);
    double e = cl_sweep_progress_eta(p, workers);
    duration(e, eta, sizeof eta);
    int predicted = p->done < CL_PROGRESS_FEW_DONE && p->predicted_left >= 0;
    snprintf(buf, size, "%d/%d done, %d running, %d left, %d failed | %s | ETA %s%s", p->done,
             p->jobs, p->running, p->left, p->failed, rate,
             p->left + p->running == 0 ? "finished" : eta,
             p->left + p->running > 0 && predicted ? " predicted" : "");
}
