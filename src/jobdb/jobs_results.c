/* jobs_results.c: the rows a finished job leaves beside its own: its summary
 * and its per-slice statistics (see jobs_sql.h). */
#include "jobs_sql.h"
#include <math.h>

void cl_sql_bind_summary(sqlite3_stmt *st, int64_t job, const cl_job_summary *s)
{
    sqlite3_bind_int64(st, 1, job);
    double v[6] = {s->k_g,       s->rho_rate,       s->gamma, s->density_strain,
                   s->k_g_paper, s->k_g_euler_lotka};
    for (int k = 0; k < 6; k++) cl_sql_bind_num(st, 2 + k, v[k], s->frames > 0);
    sqlite3_bind_int64(st, 8, (sqlite3_int64)s->cells);
    sqlite3_bind_double(st, 9, s->sim_time);
    sqlite3_bind_int64(st, 10, (sqlite3_int64)s->steps);
    sqlite3_bind_double(st, 11, s->wall_s);
    sqlite3_bind_double(st, 12, s->stability);
    sqlite3_bind_double(st, 13, s->max_overlap);
    sqlite3_bind_double(st, 14, s->dt_min);
    sqlite3_bind_double(st, 15, s->dt_max);
    sqlite3_bind_int64(st, 16, (sqlite3_int64)s->rejected);
    double r3[3] = {s->rho_rate_bulk, s->rho_rate_paper,
                    s->rho_rate_flux}; /* flux: NULL off a sphere */
    for (int k = 0; k < 3; k++)
        cl_sql_bind_num(st, 17 + k, r3[k], s->frames > 0 && isfinite(r3[k]));
    sqlite3_bind_int64(st, 20, (sqlite3_int64)s->cell_steps);
    cl_sql_bind_num(st, 21, s->attempt_s, isfinite(s->attempt_s) && s->attempt_s >= 0);
    cl_sql_bind_num(st, 22, s->peak_memory_mib,
                    isfinite(s->peak_memory_mib) && s->peak_memory_mib > 0);
    cl_sql_bind_num(st, 23, s->defect_check_failed,
                    isfinite(s->defect_check_failed) && s->defect_check_failed >= 0);
}

int cl_sql_insert_slice(cl_db *db, sqlite3_stmt *st, int64_t job, int frame, double target,
                        long slice, double coord, const char *observable, double n, double value,
                        cl_error *err)
{
    sqlite3_bind_int64(st, 1, job);
    sqlite3_bind_int(st, 2, frame);
    sqlite3_bind_double(st, 3, target);
    sqlite3_bind_int64(st, 4, slice);
    sqlite3_bind_double(st, 5, coord);
    sqlite3_bind_text(st, 6, observable, -1, SQLITE_STATIC);
    sqlite3_bind_double(st, 7, n);
    sqlite3_bind_double(st, 8, value);
    return cl_sql_step_done(db, st, "record slice statistics", err);
}
