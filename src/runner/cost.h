/* cost.h: a run's cost known before it runs: each job's forecast
 * (core/forecast.h) priced by this machine's cost model (core/forecast_cost.h,
 * chosen and stored by jobdb/jobs.h), the sweep's totals, a Slurm time
 * limit proposed from them, colony calibrate's built-in measurement, and
 * the out-of-sample check of a model fitted on some sweeps against others. */
#ifndef CL_COST_H
#define CL_COST_H
#include "../jobdb/jobs.h"
#include "../input/sweep.h"
#include <stdio.h>

/* This host's name, and its processor's model name (/proc/cpuinfo; "unknown CPU"). */
void cl_cost_host(char *out, size_t size);
void cl_cost_cpu(char *out, size_t size);
/* A job's canonical scene decoded by the input layer (a cl_scene_reader). */
int cl_cost_read_scene(const char *json, cl_scene *sc, cl_error *err);
/* The model that prices this host's runs: cl_jobs_cost_choose with the input layer's
 * decoder; db NULL (no database yet): the built-in default. */
int cl_cost_choose(cl_db *db, FILE *warn, cl_cost_choice *c, cl_error *err);

typedef struct {
    cl_forecast f;
    int method, ok; /* ok = 0: no forecast (why) */
    double wall_s;
    char why[240];
} cl_job_cost;
/* The forecast and price of a job from its canonical scene; a scene that does not decode is
 * an error, one whose stop cannot be predicted is ok = 0 with why. */
int cl_cost_job(const cl_cost_model *m, const char *scene_json, cl_job_cost *out, cl_error *err);

typedef struct {
    size_t jobs, unpredicted, rough; /* rough: adaptive dt estimated */
    double cell_steps, wall_s, longest_s;
    char longest_key[17];
} cl_cost_totals;
void cl_cost_totals_add(cl_cost_totals *t, const char *key, const cl_job_cost *c);
/* "NAME: 48 jobs, 2.9e+09 cell-steps, 0.14 CPU-hours; longest job 11 s (KEY)" and the
 * source line. */
void cl_cost_totals_print(FILE *out, const char *name, const cl_cost_totals *t,
                          const cl_cost_choice *c, const char *prefix);
/* "  KEY  steps 6.1e+05  peak cells 663  cell-steps 6.0e+07  wall 9.8 s" */
void cl_cost_job_print(FILE *out, const char *key, const cl_job_cost *c, const char *prefix);
/* A duration as "3 min 20 s", "2 h 05 min". */
void cl_cost_duration(double s, char *out, size_t size);

/* colony submit --dry-run: the sweep's predicted totals (each job's with list) on out, priced
 * by cl_cost_choose(db) (db NULL: no database yet). */
int cl_cost_sweep_report(cl_db *db, const cl_sweep *sw, int list, FILE *out, cl_error *err);

/* The time limit for an array whose tasks are predicted to take task_s[0..n): the 95th
 * percentile times CL_COST_TIME_SAFETY, plus signal_s (the checkpoint before the limit),
 * rounded up to whole minutes; as seconds, and as Slurm's H:MM:00 in out. */
#define CL_COST_TIME_SAFETY 1.5
long cl_cost_propose_time(const double *task_s, size_t n, long signal_s, char *out, size_t size);
/* An array's jobs priced: scenes[k] and keys[k] for k < n, run K per task in that order; the
 * proposed --time (time, seconds; "" and 0 when a job has no prediction) from its tasks. */
typedef struct {
    cl_cost_totals totals;
    double q95_s; /* the tasks' 95th percentile, s */
    long seconds;
    char time[32];
} cl_cost_array;
int cl_cost_array_price(const cl_cost_model *m, const char *const *scenes, const char *const *keys,
                        size_t n, size_t K, long signal_s, cl_cost_array *out, cl_error *err);

/* Slurm's --time (M, M:S, H:M:S, D-H, D-H:M, D-H:M:S) in seconds; -1 when not one. */
long cl_cost_slurm_seconds(const char *t);

/* colony calibrate: runs the built-in scenes on this host (about budget_s in all), fits a
 * model, logs each measurement on log. */
int cl_cost_calibrate(double budget_s, FILE *log, cl_cost_model *m, cl_error *err);

/* The out-of-sample check: a model fitted on the done jobs of fit_sweeps predicts those of
 * predict_sweeps (both comma-separated; fit_sweeps "calibrate": this host's newest stored model
 * instead); prints each job (csv: one row each, with the
 * forecast's growth-law parameters) and the figures. */
int cl_cost_check(cl_db *db, const char *fit_sweeps, const char *predict_sweeps, int csv, FILE *out,
                  cl_error *err);
#endif
