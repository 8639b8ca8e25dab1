/* colony run: the options of a local sweep run (workers, threads per job,
 * which jobs) and its progress line; the workers are the runner's
 * (runner/pool.h, runner/worker.h). */
#include "commands.h"
#include "../core/threads.h"
#include "../jobdb/db.h"
#include "../jobdb/sweep_progress.h"
#include "../runner/pool.h"
#include "../runner/stop.h"
#include "../runner/worker.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Set by SIGINT/SIGTERM: the running job finishes its step, checkpoints,
 * is marked interrupted, and the worker exits. */
static volatile sig_atomic_t *stop_requested;

static int worker(void *ctx)
{
    const cl_worker_opts *o = ctx;
    cl_error err;
    cl_error_clear(&err);
    cl_worker_counts n;
    int rc = cl_worker_run(o, stop_requested, &n, &err);
    if (rc) {
        cli_report(&err);
        return 1;
    }
    if (!o->quiet)
        fprintf(stderr, "colony run: worker %ld: %zu done, %zu failed, %zu interrupted\n",
                (long)getpid(), n.done, n.failed, n.interrupted);
    return n.interrupted > 0 ? 3 : 0;
}

/* On a terminal: one line for the whole sweep, redrawn every second from the
 * database while the workers run (they are quiet then). */
typedef struct {
    cl_sweep_progress p;
    const cl_worker_opts *o;
    int workers;
} progress_line;

static void show_progress(cl_sweep_progress *p, const cl_worker_opts *o, int workers, int final)
{
    cl_db db;
    cl_error err;
    if (cl_db_open(&db, o->db_path, 1, 0, &err)) return;
    if (!cl_sweep_progress_sample(p, &db, o->sweep, cl_db_unix_now(), &err)) {
        char line[256];
        cl_sweep_progress_format(p, workers, line, sizeof line);
        fprintf(stderr, "\r\033[Kcolony run: %s%s", line, final ? "\n" : "");
    }
    cl_db_close(&db);
}

static void tick(void *ctx)
{
    progress_line *l = ctx;
    show_progress(&l->p, l->o, l->workers, 0);
}

/* Threads per job so that workers x threads fits the cores this process may use. */
static int choose_threads(int nproc, const char *arg)
{
    cl_error err;
    int cores = cl_threads_cores(), fit = cores / nproc > 1 ? cores / nproc : 1, t = fit;
    const char *env = getenv("COLONY_THREADS");
    if (arg) {
        if (cl_threads_parse(arg, "colony run: --threads", &t, &err)) {
            cli_report(&err);
            return -1;
        }
        if (t > 1 && t * nproc > cores) {
            fprintf(stderr,
                    "colony run: -j %d x --threads %d = %d threads exceeds the %d cores available; "
                    "use --threads %d or fewer\n",
                    nproc, t, nproc * t, cores, fit);
            return -1;
        }
    } else if (env && *env) {
        if (cl_threads_default(&t, &err)) {
            cli_report(&err);
            return -1;
        }
        if (t > fit) t = fit;
    }
    if (cl_threads_min_cells_default(&err)) {
        cli_report(&err);
        return -1;
    }
    cl_threads_use(t);
    return 0;
}

static const char RUN_ABOUT[] =
    "Starts N worker processes that claim jobs (pending, interrupted, or running with an expired\n"
    "lease), run them with periodic checkpoints (the sweep's checkpoint cadence), and record\n"
    "results and summaries; exits when no work is left. SIGINT/SIGTERM: the running jobs\n"
    "checkpoint and are marked interrupted; a later `colony run` resumes them. A killed worker's\n"
    "jobs are taken over when their lease (60 s, or $COLONY_LEASE_S) expires. Nothing keeps\n"
    "running afterwards. On a terminal it shows one line for the sweep (jobs done / running /\n"
    "left, cell-steps/s, ETA) and the workers are quiet; otherwise each worker logs its jobs\n"
    "(--quiet: nothing).\n\n"
    "Each job runs on T threads (results do not depend on T): --threads T, else $COLONY_THREADS,\n"
    "else the cores this process may use divided by N; N x T never exceeds those cores\n"
    "($COLONY_THREADS is lowered to fit; an explicit --threads that does not fit is refused).\n"
    "Loops over fewer cells than $COLONY_THREADS_MIN_CELLS (default " CL_THREADS_MIN_CELLS_TEXT
    ") stay on one thread.";

int cmd_run(int argc, char **argv)
{
    cl_worker_opts o = {.lease_s = 60};
    const char *dbflag = NULL, *ls = getenv("COLONY_LEASE_S"), *threads_arg = NULL;
    if (ls && atof(ls) > 0) o.lease_s = atof(ls);
    long jobs = 1;
    const cli_option opts[] = {
        {"jobs", 'j', CLI_INT, "N", "worker processes (default 1)", .num = &jobs, .min = 1,
         .max = 256},
        {"threads", 0, CLI_STRING, "T", "threads per job (see above)", .str = &threads_arg},
        {"sweep", 0, CLI_STRING, "NAME", "only this sweep's jobs", .str = &o.sweep},
        {"limit", 0, CLI_INT, "K", "at most K jobs per worker (default 0: no limit)",
         .num = &o.limit},
        {"retry-failed", 0, CLI_FLAG, NULL, "run failed jobs again too", .flag = &o.retry_failed},
        CLI_DB_OPTION(&dbflag),
        {"quiet", 0, CLI_FLAG, NULL, "the workers log nothing", .flag = &o.quiet},
        {0},
    };
    const cli_spec spec = {"colony run", NULL, 0, 0, RUN_ABOUT, "colony run -j 2 --sweep demo",
                           .opts = opts};
    int done = cli_parse(&spec, argc, argv, NULL, NULL);
    if (done != CLI_GO) return done;
    int nproc = (int)jobs;
    if (choose_threads(nproc, threads_arg) != 0) return 2;
    o.db_path = cl_db_default_path(dbflag);
    /* fail early and clearly on a bad database */
    cl_db db;
    cl_error err;
    if (cl_db_open(&db, o.db_path, 0, 0, &err)) {
        cli_report(&err);
        return 1;
    }
    cl_db_close(&db);
    stop_requested = cl_stop_on_signals();
    int progress = !o.quiet && isatty(STDERR_FILENO);
    if (nproc == 1 && !progress) return worker(&o);
    progress_line line = {.o = &o, .workers = nproc};
    cl_sweep_progress_init(&line.p);
    if (progress) {
        o.quiet = 1;
        show_progress(&line.p, &o, nproc, 0);
    }
    cl_pool pool = {nproc, worker, &o, progress ? tick : NULL, &line, stop_requested};
    int worst = cl_pool_run(&pool);
    if (progress) show_progress(&line.p, &o, nproc, 1);
    cl_sweep_progress_free(&line.p);
    return worst;
}
