/* colony calibrate: what a cell-step costs on this machine, measured on
 * built-in scenes or fitted on the database's finished jobs, stored in
 * cost_models; with --fit and --predict, the model checked out of sample
 * (runner/cost.h). */
#include "commands.h"
#include "../runner/cost.h"
#include <stdio.h>
#include <string.h>

static const char CALIBRATE_ABOUT[] =
    "Measures what a run costs on this machine, so that colony submit --dry-run, colony slurm\n"
    "submit and the progress line of colony run and colony status --watch can predict a job's\n"
    "wall time before it runs (docs/cost.md). It runs four short built-in scenes (20 to 32,000\n"
    "cells, the paper's physics, about --seconds in all), fits the cost per step and per\n"
    "cell-step and how that grows with the colony's size, and records the model in the database's\n"
    "cost_models table with this host's name and processor. --from-jobs fits it on the finished\n"
    "jobs of the database instead (of --sweep's sweeps only, when given).\n\n"
    "--fit SWEEP[,SWEEP] --predict SWEEP[,SWEEP] checks the model out of sample and writes\n"
    "nothing: fitted on the finished jobs of the first sweeps, it predicts those of the others\n"
    "and prints, job by job, predicted and measured wall time, steps and peak cells, then the\n"
    "median of predicted/measured wall time and the 90th percentile of |ratio - 1|.";

static int check(const char *dbflag, const char *fit, const char *predict, int csv)
{
    cl_db db;
    cl_error err;
    cl_error_clear(&err);
    if (cl_db_open(&db, cl_db_default_path(dbflag), 1, 0, &err)) {
        cli_report(&err);
        return 1;
    }
    int rc = cl_cost_check(&db, fit, predict, csv, stdout, &err);
    cl_db_close(&db);
    if (rc) cli_report(&err);
    return rc ? 1 : 0;
}

static int measure(const char *dbflag, int from_jobs, const char *sweeps, double seconds)
{
    cl_db db;
    cl_error err;
    cl_error_clear(&err);
    cl_cost_model_row r = {0};
    cl_cost_host(r.host, sizeof r.host);
    cl_cost_cpu(r.cpu, sizeof r.cpu);
    snprintf(r.source, sizeof r.source, "%s", from_jobs ? "jobs" : "calibrate");
    /* the database first: a calibration that cannot be stored is not run */
    if (cl_db_open(&db, cl_db_default_path(dbflag), 0, !from_jobs, &err)) {
        cli_report(&err);
        return 1;
    }
    int rc = 0;
    if (from_jobs) {
        char why[240];
        int fitted = 0;
        rc = cl_jobs_cost_fit(&db, sweeps, cl_cost_read_scene, &r.model, &fitted, why, sizeof why,
                              &err);
        if (!rc && !fitted) rc = cl_fail(&err, CL_EINPUT, "no model fitted: %s", why);
    } else {
        printf("colony calibrate: on %s (%s), about %.0f s\n", r.host, r.cpu, seconds);
        fflush(stdout);
        rc = cl_cost_calibrate(seconds, stdout, &r.model, &err);
    }
    if (!rc) rc = cl_jobs_cost_model_add(&db, &r, &err);
    cl_db_close(&db);
    if (rc) {
        cli_report(&err);
        return 1;
    }
    char json[512];
    cl_cost_model_json(&r.model, json, sizeof json);
    printf(
        "colony calibrate: cost model %lld recorded (%s on %s, %s): %.3g s per step, %.3g ns per "
        "cell-step at %.0f cells, growing as cells^%.2f\n  %s\n",
        (long long)r.id, r.source, r.host, r.cpu, r.model.step_s, 1e9 * r.model.cell_step_s,
        r.model.reference_cells, r.model.size_exponent, json);
    return 0;
}

int cmd_calibrate(int argc, char **argv)
{
    const char *dbflag = NULL, *sweeps = NULL, *fit = NULL, *predict = NULL;
    int from_jobs = 0, format = 0;
    double seconds = 30;
    const cli_option opts[] = {
        {"seconds", 0, CLI_DOUBLE, "S",
         "about how long the built-in scenes run (1 to 600, default 30)", .real = &seconds},
        {"from-jobs", 0, CLI_FLAG, NULL, "fit on the database's finished jobs instead",
         .flag = &from_jobs},
        {"sweep", 0, CLI_STRING, "SWEEP[,SWEEP]", "with --from-jobs: only these sweeps' jobs",
         .str = &sweeps},
        {"fit", 0, CLI_STRING, "SWEEP[,SWEEP]", "check: fit on these sweeps' finished jobs",
         .str = &fit},
        {"predict", 0, CLI_STRING, "SWEEP[,SWEEP]", "check: predict these sweeps' finished jobs",
         .str = &predict},
        {"format", 0, CLI_CHOICE, NULL, "the check's output: table (default) or csv",
         .flag = &format, .choices = "table|csv"},
        CLI_DB_OPTION(&dbflag),
        {0},
    };
    const cli_spec spec = {
        "colony calibrate",
        NULL,
        0,
        0,
        CALIBRATE_ABOUT,
        "colony calibrate --seconds 10\ncolony calibrate --from-jobs --sweep demo\n"
        "colony calibrate --fit demo --predict demo",
        .opts = opts};
    int done = cli_parse(&spec, argc, argv, NULL, NULL);
    if (done != CLI_GO) return done;
    if (!(seconds >= 1 && seconds <= 600)) {
        fprintf(stderr, "colony calibrate: --seconds expects S from 1 to 600, got '%g'\n", seconds);
        return 2;
    }
    if (!fit != !predict) {
        fprintf(stderr, "colony calibrate: --fit and --predict go together (see colony calibrate "
                        "--help)\n");
        return 2;
    }
    if (fit && from_jobs) {
        fprintf(stderr, "colony calibrate: --fit/--predict check a model and --from-jobs stores "
                        "one: give one of them\n");
        return 2;
    }
    if (sweeps && !from_jobs) {
        fprintf(stderr, "colony calibrate: --sweep needs --from-jobs\n");
        return 2;
    }
    if (fit) return check(dbflag, fit, predict, format == 1);
    return measure(dbflag, from_jobs, sweeps, seconds);
}
