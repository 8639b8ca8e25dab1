/* colony slurm submit | status | cancel | task: the options of each, and
 * what they print; the engine is the runner's (runner/slurm_submit.h for the
 * submit host, runner/slurm.h for the array tasks). */
#include "commands.h"
#include "../core/threads.h"
#include "../runner/slurm_submit.h"
#include "../runner/stop.h"
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* words only: no spaces or shell characters, so the script quotes nothing */
static int safe(const char *s, const char *what)
{
    if (cl_slurm_word_ok(s)) return 1;
    fprintf(stderr, "colony slurm submit: %s '%s' has a space or shell character\n", what, s);
    return 0;
}

/* the options given on the command line; they override the sweep files' slurm: sections */
typedef struct {
    const char *time, *partition, *account, *qos, *mem;
    long max_running, chunk, cpus_per_task, signal_seconds;
    cli_list sbatch_args;
} submit_flags;

static int copy_word(char *dst, size_t size, const char *v, const char *flag)
{
    if (!v) return 0;
    if (!safe(v, flag)) return -1;
    if (strlen(v) >= size) {
        fprintf(stderr, "colony slurm submit: %s '%s' is longer than %zu characters\n", flag, v,
                size - 1);
        return -1;
    }
    snprintf(dst, size, "%s", v);
    return 0;
}

/* the flags, checked, as a slurm: section (0: not given) */
static int flags_section(const submit_flags *c, cl_sweep_slurm *s)
{
    memset(s, 0, sizeof *s);
    if (copy_word(s->time, sizeof s->time, c->time, "--time") ||
        copy_word(s->partition, sizeof s->partition, c->partition, "--partition") ||
        copy_word(s->account, sizeof s->account, c->account, "--account") ||
        copy_word(s->qos, sizeof s->qos, c->qos, "--qos") ||
        copy_word(s->mem, sizeof s->mem, c->mem, "--mem"))
        return -1;
    s->max_running = (int)c->max_running;
    s->chunk = (int)c->chunk;
    s->cpus_per_task = (int)c->cpus_per_task;
    s->signal_seconds = (int)c->signal_seconds;
    for (size_t k = 0; k < c->sbatch_args.n; k++) {
        const char *v = c->sbatch_args.v[k];
        if (!safe(v, "--sbatch-arg") || strncmp(v, "--", 2) || s->nargs == CL_SLURM_MAX_ARGS ||
            strlen(v) >= sizeof s->args[0]) {
            fprintf(
                stderr,
                "colony slurm submit: --sbatch-arg takes one option such as --constraint=avx2\n");
            return -1;
        }
        snprintf(s->args[s->nargs++], sizeof s->args[0], "%s", v);
    }
    return 0;
}

static const char SUBMIT_ABOUT[] =
    "Hands a sweep's unfinished jobs to Slurm as job arrays. SWEEP is a sweep file (submitted to\n"
    "the database first, as colony submit does; its slurm: section gives defaults) or the name of\n"
    "a sweep in the database; none: every sweep. Only jobs never given to Slurm are submitted;\n"
    "--failed instead resubmits the jobs Slurm no longer runs that did not finish (failed, timed\n"
    "out, cancelled, interrupted, lost). Each array has at most MaxArraySize tasks (scontrol show\n"
    "config), K jobs per task (--chunk), at most N running at once (--max-running: %N); tasks get\n"
    "SIGTERM S seconds (default 120) before their time limit and checkpoint; --requeue lets Slurm\n"
    "requeue them after a node failure. --dry-run prints the batch script. The database stays\n"
    "here: tasks write outcome files that colony collect (and status, query, aggregate) imports.";

static const char SLURM_SUBMIT_EXAMPLE[] =
    "colony slurm submit jobs/demo.yaml --time 1:00:00 --max-running 20 --chunk 2";

static int slurm_submit(int argc, char **argv)
{
    cl_slurm_submission u = {.out = stdout};
    submit_flags c = {0};
    const char *dbflag = NULL;
    cli_list targets;
    const cli_option opts[] = {
        CLI_DB_OPTION(&dbflag),
        {"max-running", 0, CLI_INT, "N", "at most N tasks of an array at once",
         .num = &c.max_running, .min = 1},
        {"chunk", 0, CLI_INT, "K", "K jobs per array task", .num = &c.chunk, .min = 1},
        {"time", 0, CLI_STRING, "T", "each task's time limit (sbatch --time)", .str = &c.time},
        {"partition", 0, CLI_STRING, "P", "sbatch --partition", .str = &c.partition},
        {"account", 0, CLI_STRING, "A", "sbatch --account", .str = &c.account},
        {"qos", 0, CLI_STRING, "Q", "sbatch --qos", .str = &c.qos},
        {"mem", 0, CLI_STRING, "M", "sbatch --mem", .str = &c.mem},
        {"cpus-per-task", 0, CLI_INT, "C", "threads per task (sbatch --cpus-per-task)",
         .num = &c.cpus_per_task, .min = 1},
        {"signal-seconds", 0, CLI_INT, "S", "SIGTERM S seconds before the time limit (default 120)",
         .num = &c.signal_seconds, .min = 1},
        {"sbatch-arg", 0, CLI_STRING, "ARG",
         "one more sbatch option such as --constraint=avx2 (repeatable)", .list = &c.sbatch_args},
        {"failed", 0, CLI_FLAG, NULL, "resubmit the jobs that ended on Slurm without finishing",
         .flag = &u.failed},
        {"dry-run", 0, CLI_FLAG, NULL, "print the batch script; submit and write nothing",
         .flag = &u.dry},
        {0},
    };
    const cli_spec spec = {"colony slurm submit", "[SWEEP ...]",        0,           -1,
                           SUBMIT_ABOUT,          SLURM_SUBMIT_EXAMPLE, .opts = opts};
    int done = cli_parse(&spec, argc, argv, &targets, NULL);
    if (done != CLI_GO) return done;
    int bad = flags_section(&c, &u.flags);
    cli_list_free(&c.sbatch_args);
    if (bad) {
        cli_list_free(&targets);
        return 2;
    }
    u.db_path = cl_db_default_path(dbflag);
    u.targets = (const char *const *)targets.v;
    u.ntargets = targets.n;
    cl_error err;
    cl_error_clear(&err);
    int rc = cl_slurm_submit(&u, &err);
    if (rc) cli_report(&err);
    cli_list_free(&targets);
    return rc ? 1 : 0;
}

static const char SLURM_CANCEL_ABOUT[] =
    "Cancels (scancel) the Slurm arrays that hold unfinished jobs of the sweep (or of every\n"
    "sweep). Running tasks get SIGTERM and checkpoint; colony slurm submit --failed resumes them\n"
    "later.";

static int slurm_cancel(int argc, char **argv)
{
    const char *dbflag = NULL, *sweep = NULL;
    const cli_option opts[] = {CLI_DB_OPTION(&dbflag), {0}};
    const cli_spec spec = {
        "colony slurm cancel", "[SWEEP]",    0, 1, SLURM_CANCEL_ABOUT, "colony slurm cancel demo",
        .opts = opts,          .one = &sweep};
    int done = cli_parse(&spec, argc, argv, NULL, NULL);
    if (done != CLI_GO) return done;
    cl_error err;
    cl_error_clear(&err);
    char(*ids)[64];
    size_t n;
    int rc = cl_slurm_cancel(cl_db_default_path(dbflag), sweep, &ids, &n, &err);
    if (rc) cli_report(&err);
    else if (n == 0) printf("nothing to cancel\n");
    else {
        printf("cancelled %zu array%s:", n, n == 1 ? "" : "s");
        for (size_t k = 0; k < n; k++) printf(" %s", ids[k]);
        printf("\n");
    }
    free(ids);
    return rc ? 1 : 0;
}

static const char SLURM_TASK_ABOUT[] =
    "What an array task's batch script runs (internal): the jobs on line I + 1 of the task list,\n"
    "each in its run directory, without the database. SIGTERM: checkpoint and stop.";

static int slurm_task(int argc, char **argv)
{
    const char *list = NULL;
    long index = -1;
    const cli_option opts[] = {
        {"list", 0, CLI_PATH, "FILE", "the array's task list (required)", .str = &list},
        {"index", 0, CLI_INT, "I", "this task's index: it runs line I + 1 (required)",
         .num = &index},
        {0},
    };
    const cli_spec spec = {"colony slurm task", NULL, 0, 0, SLURM_TASK_ABOUT, NULL, .opts = opts};
    int done = cli_parse(&spec, argc, argv, NULL, NULL);
    if (done != CLI_GO) return done;
    if (!list || index < 0) {
        fprintf(stderr, "colony slurm task: needs --list FILE and --index I\n");
        return 2;
    }
    int threads = 1; /* the batch script exports COLONY_THREADS from the task's --cpus-per-task */
    cl_error terr;
    if (cl_threads_default(&threads, &terr) || cl_threads_min_cells_default(&terr)) {
        cli_report(&terr);
        return 2;
    }
    cl_threads_use(threads);
    volatile sig_atomic_t *stop_requested = cl_stop_on_signals();
    cl_task_counts n;
    cl_error err;
    cl_error_clear(&err);
    if (cl_slurm_task(list, index, stop_requested, &n, &err)) {
        cli_report(&err);
        return 1;
    }
    fprintf(stderr, "colony slurm task: %zu done, %zu failed, %zu interrupted, %zu left alone\n",
            n.done, n.failed, n.interrupted, n.skipped);
    return n.failed ? 1 : n.interrupted ? 3 : 0;
}

static void subcommands(FILE *f)
{
    fprintf(f, "\ncommands:\n"
               "  submit   hand a sweep's unfinished jobs to Slurm as job arrays\n"
               "  status   each job's Slurm state beside the database's, with Slurm's reason\n"
               "  cancel   scancel a sweep's arrays (running tasks checkpoint)\n"
               "  task     (internal) what an array task runs\n"
               "\n`colony slurm COMMAND --help` describes a command.\n");
}

static const char SLURM_ABOUT[] = "Runs sweeps as Slurm job arrays.";

int cmd_slurm(int argc, char **argv)
{
    static const struct {
        const char *name;
        int (*fn)(int, char **);
    } SUB[] = {
        {"submit", slurm_submit},
        {"status", cmd_slurm_status},
        {"cancel", slurm_cancel},
        {"task", slurm_task},
    };
    const cli_option opts[] = {{0}};
    const cli_spec spec = {"colony slurm",
                           "COMMAND",
                           1,
                           -1,
                           SLURM_ABOUT,
                           NULL,
                           .opts = opts,
                           .stop_at_operand = 1,
                           .more_help = subcommands};
    cli_list rest; /* the subcommand and its arguments */
    int done = cli_parse(&spec, argc, argv, &rest, NULL);
    if (done != CLI_GO) return done;
    const char *which = rest.v[0], *names[sizeof SUB / sizeof *SUB + 1] = {NULL};
    for (size_t k = 0; k < sizeof SUB / sizeof *SUB; k++) {
        if (!strcmp(which, SUB[k].name)) {
            int rc = SUB[k].fn((int)rest.n, (char **)rest.v);
            cli_list_free(&rest);
            return rc;
        }
        names[k] = SUB[k].name;
    }
    cli_unknown(stderr, "colony slurm", "command", which, names);
    cli_list_free(&rest);
    return 2;
}
