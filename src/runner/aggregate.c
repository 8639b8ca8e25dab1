/* aggregate.c: a sweep's ensembles: the slice values of each parameter
 * group's jobs (the same scene but for the seed) combined per frame, slice and
 * observable (Welford's sums) into mean, standard deviation and standard
 * error, stored in the ensembles table and written as CSV; and each group's
 * spread of the per-job summaries. */
#include "aggregate.h"
#include "../analysis/welford.h"
#include "../jobdb/jobs.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A growable copy of a string (the current group's or observable's name). */
typedef struct {
    char *s;
    size_t cap;
} name_buf;

static int name_set(name_buf *b, const char *s, cl_error *err)
{
    size_t n = strlen(s) + 1;
    if (n > b->cap) {
        char *p = realloc(b->s, n);
        if (!p) return cl_fail(err, CL_ENOMEM, "out of memory aggregating");
        b->s = p;
        b->cap = n;
    }
    memcpy(b->s, s, n);
    return 0;
}

/* The ensemble being accumulated: one (group, target, slice, observable) over the seeds. */
typedef struct {
    int (*fn)(void *ctx, const cl_ensemble_row *r, cl_error *err);
    void *ctx;
    name_buf grp, obs;
    double target, coord;
    long slice;
    cl_welford acc;
    int have;
} ensemble;

/* Hands on the ensemble accumulated so far (none when no job had cells there). */
static int ensemble_close(ensemble *e, cl_error *err)
{
    if (!e->have) return 0;
    e->have = 0;
    if (e->acc.n == 0) return 0;
    cl_ensemble_row r = {
        .grp = e->grp.s,
        .observable = e->obs.s,
        .target = e->target,
        .coord = e->coord,
        .slice = e->slice,
        .seeds = e->acc.n,
        .mean = e->acc.mean,
        .std = cl_welford_std(&e->acc),
        .sem = cl_welford_sem(&e->acc),
    };
    return e->fn(e->ctx, &r, err);
}

/* One job's slice value: a new ensemble starts where the key changes. */
static int ensemble_add(void *ctx, const cl_slice_stat *r, cl_error *err)
{
    ensemble *e = ctx;
    int same = e->have && !strcmp(r->grp, e->grp.s) && r->target == e->target &&
               r->slice == e->slice && !strcmp(r->observable, e->obs.s);
    if (!same) {
        int rc = ensemble_close(e, err);
        if (!rc) rc = name_set(&e->grp, r->grp, err);
        if (!rc) rc = name_set(&e->obs, r->observable, err);
        if (rc) return rc;
        e->target = r->target;
        e->slice = r->slice;
        e->coord = r->coord;
        memset(&e->acc, 0, sizeof e->acc);
        e->have = 1;
    }
    if (cl_ensemble_takes(r->observable, r->n)) cl_welford_add(&e->acc, r->value);
    return 0;
}

int cl_ensemble_takes(const char *observable, double n)
{
    return n > 0 || !strcmp(observable, "rho_local");
}

int cl_each_ensemble(cl_db *db, const char *sweep,
                     int (*fn)(void *ctx, const cl_ensemble_row *r, cl_error *err), void *ctx,
                     cl_error *err)
{
    ensemble e = {.fn = fn, .ctx = ctx};
    int rc = cl_jobs_each_slice_stat(db, sweep, ensemble_add, &e, err);
    if (!rc) rc = ensemble_close(&e, err);
    free(e.grp.s);
    free(e.obs.s);
    return rc;
}

static void csv_row(FILE *csv, const char *sweep, const cl_ensemble_row *r)
{
    fprintf(csv, "%s,\"", sweep);
    for (const char *c = r->grp; *c; c++) fputs(*c == '"' ? "\"\"" : (char[]){*c, 0}, csv);
    fprintf(csv, "\",%.10g,%ld,%.10g,%s,%.0f,%.10g,%.10g,%.10g\n", r->target, r->slice, r->coord,
            r->observable, r->seeds, r->mean, r->std, r->sem);
}

/* where aggregate's ensembles go: the table, and the CSV when asked */
typedef struct {
    cl_ensemble_writer *w;
    const char *sweep;
    FILE *csv;
    cl_aggregate_counts *counts;
} ensemble_out;

static int ensemble_store(void *ctx, const cl_ensemble_row *r, cl_error *err)
{
    ensemble_out *o = ctx;
    int rc = cl_jobs_ensemble_put(o->w, r, err);
    if (rc) return rc;
    if (o->csv) csv_row(o->csv, o->sweep, r);
    o->counts->rows++;
    return 0;
}

static int write_ensembles(cl_db *db, const char *sweep, FILE *csv, cl_aggregate_counts *counts,
                           cl_error *err)
{
    ensemble_out o = {.sweep = sweep, .csv = csv, .counts = counts};
    int rc = cl_jobs_ensembles_replace(db, sweep, &o.w, err);
    if (rc) return rc;
    if (csv) fprintf(csv, "sweep,group,target,slice,coord,observable,seeds,mean,std,sem\n");
    rc = cl_each_ensemble(db, sweep, ensemble_store, &o, err);
    cl_jobs_ensembles_close(o.w);
    return rc;
}

typedef struct {
    FILE *report;
    cl_aggregate_counts *counts;
} group_report;

static int report_group(void *ctx, const cl_group_summary *g)
{
    group_report *r = ctx;
    r->counts->groups++;
    if (!r->report) return 0;
    FILE *f = r->report;
    if (!g->has_summary) {
        fprintf(f, "%-48s %6d %6d %9s %9s %9s %9s %9s\n", g->grp, g->done, g->jobs, "-", "-", "-",
                "-", "-");
        return 0;
    }
    fprintf(f, "%-48s %6d %6d %9.4f %9.4f %9.4f", g->grp, g->done, g->jobs, g->k_g, g->rho_bulk,
            g->gamma);
    double more[2] = {g->rho_paper, g->rho_flux};
    for (int c = 0; c < 2; c++) {
        if (isnan(more[c])) fprintf(f, " %9s", "-");
        else fprintf(f, " %9.4f", more[c]);
    }
    fprintf(f, "\n");
    return 0;
}

/* the groups, with their seeds and derived quantities */
static int report_groups(cl_db *db, const char *sweep, FILE *report, cl_aggregate_counts *counts,
                         cl_error *err)
{
    if (report)
        fprintf(report, "%-48s %6s %6s %9s %9s %9s %9s %9s\n", "group (parameters less the seed)",
                "seeds", "jobs", "k_g", "rho_bulk", "gamma", "rho_paper", "rho_flux");
    group_report r = {report, counts};
    return cl_jobs_each_group(db, sweep, report_group, &r, err);
}

int cl_aggregate(cl_db *db, const char *sweep, FILE *csv, FILE *report, cl_aggregate_counts *counts,
                 cl_error *err)
{
    memset(counts, 0, sizeof *counts);
    int rc = cl_db_begin(db, err);
    if (rc) return rc;
    rc = cl_jobs_sweep_size(db, sweep, &counts->jobs_total, &counts->jobs_done, err);
    if (!rc && counts->jobs_total == 0)
        rc = cl_fail_at(err, CL_EINPUT, db->path, 0, 0, "no sweep named '%s' (see colony status)",
                        sweep);
    if (!rc) rc = write_ensembles(db, sweep, csv, counts, err);
    if (!rc) rc = report_groups(db, sweep, report, counts, err);
    if (!rc) rc = cl_db_commit(db, err);
    if (rc) cl_db_rollback(db);
    return rc;
}
