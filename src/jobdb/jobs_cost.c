/* jobs_cost.c: what runs cost (jobs.h): the cost_models rows, read back as
 * input (their JSON and ranges checked, a damaged row named and passed
 * over), the finished jobs a model is fitted on, a stored scene's fields
 * for the forecast, and the choice of model that names its source. */
#include "jobs_sql.h"
#include "../core/integrator.h"
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int cl_jobs_cost_model_add(cl_db *db, cl_cost_model_row *r, cl_error *err)
{
    char json[512], why[200];
    if (cl_cost_model_check(&r->model, why, sizeof why))
        return cl_fail(err, CL_EINPUT, "the cost model is not recorded: %s", why);
    if (cl_cost_model_json(&r->model, json, sizeof json) < 0)
        return cl_fail(err, CL_EINPUT, "the cost model does not fit its text");
    cl_db_iso_time(cl_db_unix_now(), r->created);
    sqlite3_stmt *st;
    int rc = cl_sql_prepare(db,
                            "INSERT INTO cost_models(host, cpu, created, source, model) "
                            "VALUES (?, ?, ?, ?, ?)",
                            &st, "record the cost model", err);
    if (rc) return rc;
    sqlite3_bind_text(st, 1, r->host, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 2, r->cpu, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 3, r->created, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 4, r->source, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 5, json, -1, SQLITE_STATIC);
    rc = cl_sql_step_done(db, st, "record the cost model", err);
    sqlite3_finalize(st);
    if (!rc) r->id = sqlite3_last_insert_rowid(db->h);
    return rc;
}

/* columns 5..: json_valid, then each parameter's type and value */
/* columns 6..: json_valid, then each parameter's type and value (NULL when not JSON) */
#define MODEL_PARAM(name)                                                               \
    ", CASE WHEN json_valid(model) THEN json_type(model, '$." name "') END, CASE WHEN " \
    "json_valid(model) THEN json_extract(model, '$." name "') END"
#define MODEL_COLS                                                       \
    "json_valid(model)" MODEL_PARAM("step_s") MODEL_PARAM("cell_step_s") \
        MODEL_PARAM("size_exponent") MODEL_PARAM("reference_cells") MODEL_PARAM("observations")

static int is_number(sqlite3_stmt *st, int col)
{
    const char *t = cl_sql_col_text(st, col);
    return !strcmp(t, "real") || !strcmp(t, "integer");
}

/* the row's model, or why it is refused */
static int read_model(sqlite3_stmt *st, cl_cost_model *m, char *why, size_t size)
{
    static const char *names[] = {"step_s", "cell_step_s", "size_exponent", "reference_cells",
                                  "observations"};
    const char *source = cl_sql_col_text(st, 4);
    if (strcmp(source, "calibrate") && strcmp(source, "jobs")) {
        snprintf(why, size, "its source is '%.40s', not 'calibrate' or 'jobs'", source);
        return -1;
    }
    if (sqlite3_column_type(st, 6) == SQLITE_NULL || !sqlite3_column_int(st, 6)) {
        snprintf(why, size, "its model is not JSON");
        return -1;
    }
    double v[5];
    for (int k = 0; k < 5; k++) {
        if (!is_number(st, 7 + 2 * k)) {
            snprintf(why, size, "its model has no number '%s'", names[k]);
            return -1;
        }
        v[k] = sqlite3_column_double(st, 8 + 2 * k);
    }
    *m = (cl_cost_model){v[0], v[1], v[2], v[3], (long)v[4]};
    if (v[4] != floor(v[4]) || v[4] > 1e9) {
        snprintf(why, size, "its observations are not a count");
        return -1;
    }
    return cl_cost_model_check(m, why, size);
}

int cl_jobs_cost_model_newest(cl_db *db, const char *host, FILE *warn, cl_cost_model_row *out,
                              int *found, cl_error *err)
{
    *found = 0;
    sqlite3_stmt *st;
    int rc =
        cl_sql_prepare(db,
                       "SELECT id, host, cpu, created, source, typeof(model) = 'text', " MODEL_COLS
                       " FROM cost_models WHERE host = ?1 ORDER BY created DESC, id DESC",
                       &st, "read the cost models", err);
    if (rc) return rc;
    sqlite3_bind_text(st, 1, host, -1, SQLITE_STATIC);
    while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
        char why[200];
        cl_cost_model m;
        int64_t id = sqlite3_column_int64(st, 0);
        int text = sqlite3_column_int(st, 5);
        if (!text) snprintf(why, sizeof why, "its model is not text");
        if (!text || read_model(st, &m, why, sizeof why)) {
            if (warn)
                fprintf(warn, "%s: cost model %lld of host %s is damaged and passed over: %s\n",
                        db->path, (long long)id, host, why);
            continue;
        }
        memset(out, 0, sizeof *out);
        out->id = id;
        cl_sql_text(st, 1, out->host, sizeof out->host);
        cl_sql_text(st, 2, out->cpu, sizeof out->cpu);
        cl_sql_text(st, 3, out->created, sizeof out->created);
        cl_sql_text(st, 4, out->source, sizeof out->source);
        out->model = m;
        *found = 1;
        break;
    }
    int bad = rc != SQLITE_ROW && rc != SQLITE_DONE;
    sqlite3_finalize(st);
    return bad ? cl_db_fail(db, rc, "read the cost models", err) : 0;
}

typedef struct {
    int (*fn)(void *ctx, const cl_cost_run *r);
    void *ctx;
} run_walk;

static int read_run(sqlite3_stmt *st, void *walk)
{
    run_walk *w = walk;
    cl_cost_run r = {
        .id = sqlite3_column_int64(st, 0),
        .key = cl_sql_col_text(st, 1),
        .sweep = cl_sql_col_text(st, 2),
        .scene = cl_sql_col_text(st, 3),
        .result = sqlite3_column_type(st, 4) == SQLITE_NULL ? NULL : cl_sql_col_text(st, 4),
        .cells = sqlite3_column_double(st, 5),
        .steps = sqlite3_column_double(st, 6),
        .cell_steps = sqlite3_column_double(st, 7),
        .attempt_s = sqlite3_column_double(st, 8),
        .wall_s = sqlite3_column_double(st, 9),
        .sim_time = sqlite3_column_double(st, 10),
    };
    return w->fn(w->ctx, &r);
}

int cl_jobs_each_cost_run(cl_db *db, const char *sweeps, long limit,
                          int (*fn)(void *ctx, const cl_cost_run *r), void *ctx, cl_error *err)
{
    const char *q =
        "SELECT j.id, j.key, CASE WHEN ?1 IS NULL THEN j.sweep ELSE (SELECT min(m.sweep) FROM "
        "sweep_jobs m WHERE m.job = j.id AND instr(',' || ?1 || ',', ',' || m.sweep || ',') > 0) "
        "END, "
        "j.scene, j.result, s.cells, s.steps, s.cell_steps, s.attempt_s, s.wall_s, s.sim_time "
        "FROM jobs j JOIN summaries s ON s.job = j.id WHERE j.status = 'done' "
        "AND s.steps > 0 AND s.cell_steps > 0 AND s.attempt_s > 0 "
        "AND abs(s.wall_s - s.attempt_s) <= 0.02 * s.wall_s AND (?1 IS NULL OR j.id IN (SELECT "
        "job FROM sweep_jobs WHERE instr(',' || ?1 || ',', ',' || sweep || ',') > 0)) "
        "ORDER BY j.finished DESC, j.id DESC LIMIT ?2";
    sqlite3_stmt *st;
    int rc = cl_sql_prepare(db, q, &st, "read the finished jobs' costs", err);
    if (rc) return rc;
    sqlite3_bind_int64(st, 2, limit > 0 ? limit : -1);
    return cl_sql_each_row(db, st, sweeps, read_run, &(run_walk){fn, ctx},
                           "read the finished jobs' costs", err);
}

/* ---- a stored scene's fields, without the input layer ---- */

typedef struct {
    const char *path, *unit; /* unit NULL: a plain number */
    double *to;
} scene_field;

/* "value unit" in the internal unit, or a plain number; a missing field leaves *to as it is */
static int read_field(sqlite3_stmt *st, int col, const scene_field *f, cl_error *err)
{
    int type = sqlite3_column_type(st, col);
    if (type == SQLITE_NULL) return 0;
    if (!f->unit) {
        if (type != SQLITE_INTEGER && type != SQLITE_FLOAT)
            return cl_fail(err, CL_EINPUT, "the scene's %s is not a number", f->path);
        *f->to = sqlite3_column_double(st, col);
        return 0;
    }
    const char *s = cl_sql_col_text(st, col);
    char *end;
    double v = strtod(s, &end);
    if (end == s || *end != ' ' || strcmp(end + 1, f->unit))
        return cl_fail(err, CL_EINPUT, "the scene's %s is not a quantity in %s", f->path, f->unit);
    *f->to = v;
    return 0;
}

static int method_named(const char *name)
{
    for (int m = 0; m < CL_NINTEGRATORS; m++)
        if (!strcmp(cl_integrators[m].name, name)) return m;
    return -1;
}

/* x is a whole number from 0 to max */
static int whole_at_most(double x, double max)
{
    return isfinite(x) && x >= 0 && x <= max && floor(x) == x;
}

int cl_jobs_forecast_scene(const char *json, cl_scene *sc, cl_error *err)
{
    double radius = 0, d0 = 0, drag = 0, rate = NAN, spread = 0, ld = 0, stiff = 0, period = 0,
           outlet = 0, wall = NAN, dt = 0, dt_min = 0, dt_max = 0, safety = 0.5, stab = 2,
           count = 1, length = 0, cov = 0, time = 0, cells = 0, steps = 0;
    const scene_field f[] = {
        {"$.surface.radius", "um", &radius},
        {"$.cells.diameter", "um", &d0},
        {"$.cells.drag", "Pa*h", &drag},
        {"$.effects.growth.rate", "um/h", &rate},
        {"$.effects.growth.spread", NULL, &spread},
        {"$.effects.division.length", "um", &ld},
        {"$.effects.contact.stiffness", "Pa", &stiff},
        {"$.effects.channel.width", "um", &period},
        {"$.effects.channel.outlet", "um", &outlet},
        {"$.effects.wall.radius", "um", &wall},
        {"$.integrator.dt", "h", &dt},
        {"$.integrator.dt_min", "h", &dt_min},
        {"$.integrator.dt_max", "h", &dt_max},
        {"$.integrator.safety", NULL, &safety},
        {"$.guards.stability", NULL, &stab},
        {"$.initial.count", NULL, &count},
        {"$.initial.length", "um", &length},
        {"$.stop.coverage", NULL, &cov},
        {"$.stop.time", "h", &time},
        {"$.stop.cells", NULL, &cells},
        {"$.stop.steps", NULL, &steps},
    };
    enum { NF = sizeof f / sizeof f[0] };
    static sqlite3 *mem;
    if (!mem && sqlite3_open(":memory:", &mem) != SQLITE_OK)
        return cl_fail(err, CL_ENOMEM, "out of memory reading a scene");
    char q[2048] = "SELECT json_valid(?1), json_extract(?1, '$.surface.kind'), "
                   "json_extract(?1, '$.integrator.method'), json_extract(?1, '$.initial.kind'), "
                   "json_type(?1, '$.effects.division'), json_type(?1, '$.effects.contact'), "
                   "json_type(?1, '$.effects.channel'), json_array_length(?1, '$.initial.cells')";
    for (int k = 0; k < NF; k++)
        snprintf(q + strlen(q), sizeof q - strlen(q), ", json_extract(?1, '%s')", f[k].path);
    sqlite3_stmt *st;
    if (sqlite3_prepare_v2(mem, q, -1, &st, NULL) != SQLITE_OK)
        return cl_fail(err, CL_EINPUT, "cannot read a scene: %s", sqlite3_errmsg(mem));
    sqlite3_bind_text(st, 1, json, -1, SQLITE_STATIC);
    int rc = sqlite3_step(st) == SQLITE_ROW && sqlite3_column_int(st, 0)
                 ? 0
                 : cl_fail(err, CL_EINPUT, "the scene is not JSON");
    memset(sc, 0, sizeof *sc);
    const char *surface = rc ? "" : cl_sql_col_text(st, 1);
    int method = rc ? -1 : method_named(cl_sql_col_text(st, 2));
    const char *init = rc ? "" : cl_sql_col_text(st, 3);
    if (!rc && method < 0) rc = cl_fail(err, CL_EINPUT, "the scene's integrator is unknown");
    for (int k = 0; !rc && k < NF; k++) rc = read_field(st, 8 + k, &f[k], err);
    if (!rc) {
        sc->surface.kind = !strcmp(surface, "sphere") ? CL_SURFACE_SPHERE : CL_SURFACE_PLANE;
        sc->division.on = sqlite3_column_type(st, 4) != SQLITE_NULL;
        sc->contact.on = sqlite3_column_type(st, 5) != SQLITE_NULL;
        sc->channel.on = sqlite3_column_type(st, 6) != SQLITE_NULL;
        sc->initial.kind = !strcmp(init, "single") ? CL_INIT_SINGLE
                           : !strcmp(init, "ring") ? CL_INIT_RING
                                                   : CL_INIT_RANDOM;
        if (!strcmp(init, "list")) count = sqlite3_column_double(st, 7); /* cells of `length` */
    }
    sqlite3_finalize(st);
    if (rc) return rc;
    if (!(d0 > 0) || !(drag > 0) || !(dt > 0))
        return cl_fail(err, CL_EINPUT, "the scene has no cell diameter, drag or dt");
    /* counts read back as numbers: whole and in range before they become integers */
    if (!whole_at_most(count, INT_MAX) || !whole_at_most(cells, (double)LONG_MAX / 2) ||
        !whole_at_most(steps, (double)LONG_MAX / 2))
        return cl_fail(err, CL_EINPUT,
                       "the scene's initial.count, stop.cells or stop.steps is not a whole number "
                       "in range");
    sc->surface.radius = radius;
    sc->cells.diameter = d0;
    sc->cells.drag = drag;
    sc->growth.on = !isnan(rate);
    sc->growth.rate = isnan(rate) ? 0 : rate;
    sc->growth.spread = spread;
    sc->division.length = ld;
    sc->contact.stiffness = stiff;
    sc->channel.period = period;
    sc->channel.outlet = outlet;
    sc->wall.on = !isnan(wall);
    sc->wall.radius = isnan(wall) ? 0 : wall;
    sc->integrator.method = method;
    sc->integrator.dt = dt;
    sc->integrator.dt_min = dt_min;
    sc->integrator.dt_max = dt_max;
    sc->integrator.safety = safety;
    sc->guards.stability = stab;
    sc->initial.count = (int)count;
    sc->initial.length = length > 0 ? length : 0.5 * (ld - d0);
    sc->stop.coverage = cov;
    sc->stop.time = time;
    sc->stop.cells = (long)cells;
    sc->stop.steps = (long)steps;
    return 0;
}

/* ---- fitting on the finished jobs, and choosing a model ---- */

typedef struct {
    cl_scene_reader read;
    cl_forecast *f;
    cl_cost_obs *o;
    size_t n, cap;
} fit_walk;

static int take_run(void *ctx, const cl_cost_run *r)
{
    fit_walk *w = ctx;
    cl_scene sc;
    cl_error e;
    char why[200];
    if (w->read(r->scene, &sc, &e)) return 0; /* a scene that does not read: not used */
    cl_forecast f;
    int ok = cl_forecast_scene(&sc, &f, why, sizeof why) == 0;
    int method = sc.integrator.method;
    cl_scene_free(&sc);
    if (!ok || w->n >= w->cap) return 0;
    w->f[w->n] = f;
    w->o[w->n] = (cl_cost_obs){r->steps, r->cell_steps, r->attempt_s, method, NULL, r->cells};
    w->n++;
    return 0;
}

int cl_jobs_cost_fit(cl_db *db, const char *sweeps, cl_scene_reader read, cl_cost_model *m,
                     int *fitted, char *why, size_t size, cl_error *err)
{
    enum { MOST = 500 };
    fit_walk w = {read, calloc(MOST, sizeof(cl_forecast)), calloc(MOST, sizeof(cl_cost_obs)), 0,
                  MOST};
    if (!w.f || !w.o) {
        free(w.f);
        free(w.o);
        return cl_fail(err, CL_ENOMEM, "out of memory");
    }
    int rc = cl_jobs_each_cost_run(db, sweeps, MOST, take_run, &w, err);
    for (size_t k = 0; k < w.n; k++) w.o[k].f = &w.f[k];
    *fitted = 0;
    if (!rc && w.n < 3)
        snprintf(why, size, "%zu finished job%s with the costs of one whole attempt: 3 are needed",
                 w.n, w.n == 1 ? "" : "s");
    else if (!rc) *fitted = cl_cost_fit(w.o, w.n, m, why, size) == 0;
    free(w.f);
    free(w.o);
    return rc;
}

static void row_source(const cl_cost_model_row *row, char *out, size_t size)
{
    if (!strcmp(row->source, "calibrate"))
        snprintf(out, size, "cost model: colony calibrate on %s (%s) at %s (cost_models row %lld)",
                 row->host, row->cpu, row->created, (long long)row->id);
    else
        snprintf(out, size,
                 "cost model: fitted on %ld finished jobs on %s (%s) at %s (cost_models row %lld)",
                 row->model.observations, row->host, row->cpu, row->created, (long long)row->id);
}

int cl_jobs_cost_choose(cl_db *db, const char *host, cl_scene_reader read, FILE *warn,
                        cl_cost_choice *c, cl_error *err)
{
    memset(c, 0, sizeof *c);
    char why[200];
    int fitted = 0, rc;
    /* the real workload first: its analysis, output and density included */
    if (read && (rc = cl_jobs_cost_fit(db, NULL, read, &c->m, &fitted, why, sizeof why, err)))
        return rc;
    if (fitted && c->m.observations >= CL_COST_FIT_JOBS) {
        c->from = CL_COST_FROM_JOBS;
        snprintf(c->source, sizeof c->source,
                 "cost model: fitted on %ld finished jobs of this database (on the machines "
                 "that ran them; this is %s)",
                 c->m.observations, host);
        return 0;
    }
    cl_cost_model_row row;
    int found = 0;
    if ((rc = cl_jobs_cost_model_newest(db, host, warn, &row, &found, err))) return rc;
    if (found) {
        c->m = row.model;
        c->from = CL_COST_FROM_ROW;
        row_source(&row, c->source, sizeof c->source);
        return 0;
    }
    cl_cost_model_default(&c->m);
    c->from = CL_COST_FROM_DEFAULT;
    snprintf(c->source, sizeof c->source,
             "cost model: a built-in default for an unmeasured machine: run colony calibrate");
    return 0;
}
