#include "aggregate.h"
#include "../analysis/welford.h"
#include <stdlib.h>
#include <string.h>

int cl_aggregate(cl_db *db, const char *sweep, FILE *csv, FILE *report, cl_aggregate_counts *counts, cl_error *err)
{
    memset(counts, 0, sizeof *counts);
    sqlite3_stmt *st;
    int rc = cl_db_begin(db, err);
    if (rc) return rc;
    /* the sweep exists? */
    if (sqlite3_prepare_v2(db->h, "SELECT count(*), sum(status = 'done') FROM jobs WHERE sweep = ?", -1, &st, NULL) != SQLITE_OK) { rc = cl_db_fail(db, sqlite3_errcode(db->h), "aggregate", err); goto out; }
    sqlite3_bind_text(st, 1, sweep, -1, SQLITE_STATIC);
    if (sqlite3_step(st) == SQLITE_ROW) {
        counts->jobs_total = (size_t)sqlite3_column_int64(st, 0);
        counts->jobs_done = (size_t)sqlite3_column_int64(st, 1);
    }
    sqlite3_finalize(st);
    if (counts->jobs_total == 0) { rc = cl_fail_at(err, CL_EINPUT, db->path, 0, 0, "no sweep named '%s' (see colony status)", sweep); goto out; }
    {
        sqlite3_stmt *del;
        if (sqlite3_prepare_v2(db->h, "DELETE FROM ensembles WHERE sweep = ?", -1, &del, NULL) != SQLITE_OK) { rc = cl_db_fail(db, sqlite3_errcode(db->h), "aggregate", err); goto out; }
        sqlite3_bind_text(del, 1, sweep, -1, SQLITE_STATIC);
        rc = sqlite3_step(del) == SQLITE_DONE ? 0 : cl_db_fail(db, sqlite3_errcode(db->h), "aggregate", err);
        sqlite3_finalize(del);
        if (rc) goto out;
    }
    /* rows sorted so each (group, target, slice, observable) is contiguous */
    const char *q = "SELECT j.grp, s.target, s.slice, s.observable, s.coord, s.n, s.value FROM slice_stats s JOIN jobs j ON j.id = s.job "
                    "WHERE j.sweep = ? AND j.status = 'done' ORDER BY j.grp, s.target, s.slice, s.observable, j.id";
    if (sqlite3_prepare_v2(db->h, q, -1, &st, NULL) != SQLITE_OK) { rc = cl_db_fail(db, sqlite3_errcode(db->h), "aggregate", err); goto out; }
    sqlite3_bind_text(st, 1, sweep, -1, SQLITE_STATIC);
    sqlite3_stmt *ins;
    if (sqlite3_prepare_v2(db->h, "INSERT INTO ensembles(sweep, grp, target, slice, coord, observable, seeds, mean, std, sem) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)", -1, &ins, NULL) != SQLITE_OK) {
        sqlite3_finalize(st);
        rc = cl_db_fail(db, sqlite3_errcode(db->h), "aggregate", err);
        goto out;
    }
    if (csv) fprintf(csv, "sweep,group,target,slice,coord,observable,seeds,mean,std,sem\n");
    char grp[4096] = "", obs[64] = "";
    double target = 0, coord = 0;
    long slice = -1;
    cl_welford w = {0};
    int have = 0, step;
    for (;;) {
        step = sqlite3_step(st);
        int row = step == SQLITE_ROW;
        const char *g = row ? (const char *)sqlite3_column_text(st, 0) : "";
        double tg = row ? sqlite3_column_double(st, 1) : 0;
        long sl = row ? (long)sqlite3_column_int64(st, 2) : 0;
        const char *ob = row ? (const char *)sqlite3_column_text(st, 3) : "";
        int same = row && have && !strcmp(g, grp) && tg == target && sl == slice && !strcmp(ob, obs);
        if (have && !same && w.n == 0) have = 0; /* no job had cells there: no row */
        if (have && !same) {
            sqlite3_reset(ins);
            sqlite3_bind_text(ins, 1, sweep, -1, SQLITE_STATIC);
            sqlite3_bind_text(ins, 2, grp, -1, SQLITE_STATIC);
            sqlite3_bind_double(ins, 3, target);
            sqlite3_bind_int64(ins, 4, slice);
            sqlite3_bind_double(ins, 5, coord);
            sqlite3_bind_text(ins, 6, obs, -1, SQLITE_STATIC);
            sqlite3_bind_int64(ins, 7, (sqlite3_int64)w.n);
            sqlite3_bind_double(ins, 8, w.mean);
            sqlite3_bind_double(ins, 9, cl_welford_std(&w));
            sqlite3_bind_double(ins, 10, cl_welford_sem(&w));
            if (sqlite3_step(ins) != SQLITE_DONE) { rc = cl_db_fail(db, sqlite3_errcode(db->h), "write ensembles", err); break; }
            if (csv) {
                fprintf(csv, "%s,\"", sweep);
                for (const char *c = grp; *c; c++) fputs(*c == '"' ? "\"\"" : (char[]){*c, 0}, csv);
                fprintf(csv, "\",%.10g,%ld,%.10g,%s,%.0f,%.10g,%.10g,%.10g\n", target, slice, coord, obs, w.n, w.mean, cl_welford_std(&w), cl_welford_sem(&w));
            }
            counts->rows++;
            have = 0;
        }
        if (!row) break;
        if (!have) {
            snprintf(grp, sizeof grp, "%s", g);
            snprintf(obs, sizeof obs, "%s", ob);
            target = tg;
            slice = sl;
            coord = sqlite3_column_double(st, 4);
            memset(&w, 0, sizeof w);
            have = 1;
        }
        double n = sqlite3_column_double(st, 5), v = sqlite3_column_double(st, 6);
        if (n > 0 || !strcmp(ob, "rho_local")) cl_welford_add(&w, v);
    }
    if (!rc && step != SQLITE_DONE) rc = cl_db_fail(db, step, "read slice statistics", err);
    sqlite3_finalize(ins);
    sqlite3_finalize(st);
    if (rc) goto out;
    /* the groups, with their seeds and derived quantities */
    q = "SELECT j.grp, count(*), sum(j.status = 'done'), avg(s.k_g), avg(s.rho_rate_bulk), avg(s.gamma), avg(s.rho_rate_paper), avg(s.rho_rate_flux) "
        "FROM jobs j LEFT JOIN summaries s ON s.job = j.id AND j.status = 'done' WHERE j.sweep = ? GROUP BY j.grp ORDER BY j.grp";
    if (sqlite3_prepare_v2(db->h, q, -1, &st, NULL) != SQLITE_OK) { rc = cl_db_fail(db, sqlite3_errcode(db->h), "aggregate", err); goto out; }
    sqlite3_bind_text(st, 1, sweep, -1, SQLITE_STATIC);
    if (report)
        fprintf(report, "%-48s %6s %6s %9s %9s %9s %9s %9s\n", "group (parameters less the seed)", "seeds", "jobs", "k_g", "rho_bulk", "gamma",
                "rho_paper", "rho_flux");
    while (sqlite3_step(st) == SQLITE_ROW) {
        counts->groups++;
        if (!report) continue;
        const char *g = (const char *)sqlite3_column_text(st, 0);
        int jobs = sqlite3_column_int(st, 1), done = sqlite3_column_int(st, 2);
        if (sqlite3_column_type(st, 3) == SQLITE_NULL)
            fprintf(report, "%-48s %6d %6d %9s %9s %9s %9s %9s\n", g, done, jobs, "-", "-", "-", "-", "-");
        else {
            fprintf(report, "%-48s %6d %6d %9.4f %9.4f %9.4f", g, done, jobs, sqlite3_column_double(st, 3), sqlite3_column_double(st, 4), sqlite3_column_double(st, 5));
            for (int c = 6; c <= 7; c++) {
                if (sqlite3_column_type(st, c) == SQLITE_NULL) fprintf(report, " %9s", "-");
                else fprintf(report, " %9.4f", sqlite3_column_double(st, c));
            }
            fprintf(report, "\n");
        }
    }
    sqlite3_finalize(st);
out:
    if (!rc) rc = cl_db_commit(db, err);
    if (rc) cl_db_rollback(db);
    return rc;
}
