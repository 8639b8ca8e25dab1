/* sweep_progress.c: a sweep's progress line (sweep_progress.h). Each sample
 * reads every job of the sweep and keeps its step and cell count, so the rate
 * counts only the steps made between samples (a job first seen later counts
 * from step 0). The ETA assumes each job left takes the done jobs' mean wall
 * time; before any is done it is unknown. */
#include "sweep_progress.h"
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void cl_sweep_progress_init(cl_sweep_progress *p) { memset(p, 0, sizeof *p); }

void cl_sweep_progress_free(cl_sweep_progress *p)
{
    free(p->seen_id);
    free(p->seen_step);
    free(p->seen_cells);
    memset(p, 0, sizeof *p);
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
        "SELECT id, status, coalesce(step, 0), coalesce(cells, 0), coalesce(wall_s, 0) FROM jobs "
        "WHERE (?1 IS NULL OR id IN (SELECT job FROM sweep_jobs WHERE sweep = ?1))";
    if (sqlite3_prepare_v2(db->h, q, -1, &st, NULL) != SQLITE_OK)
        return cl_db_fail(db, sqlite3_errcode(db->h), "read the jobs' progress", err);
    if (sweep) sqlite3_bind_text(st, 1, sweep, -1, SQLITE_STATIC);
    else sqlite3_bind_null(st, 1);
    int first = p->t0 == 0;
    p->jobs = p->done = p->running = p->left = p->failed = 0;
    double done_wall = 0;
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
            if (!c) {
                sqlite3_finalize(st);
                return cl_fail(err, CL_ENOMEM, "out of memory");
            }
            p->seen_cells = c;
            k = (long)p->nseen++;
            p->seen_id[k] = id;
            /* a job first seen after the first sample counts from step 0 when it is new work */
            p->seen_step[k] = first ? step : 0;
            p->seen_cells[k] = first ? cells : 1;
        }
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
    if (first) p->t0 = now;
    p->t_last = now;
    return 0;
}

double cl_sweep_progress_eta(const cl_sweep_progress *p, int workers)
{
    if (p->left + p->running == 0) return 0;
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
    snprintf(buf, size, "%d/%d done, %d running, %d left, %d failed | %s | ETA %s", p->done,
             p->jobs, p->running, p->left, p->failed, rate,
             p->left + p->running == 0 ? "finished" : eta);
}
