/* colony slurm submit | status | cancel | task: sweeps as Slurm job arrays
 * (src/runner/slurm.h says how the work is split between the submit host and
 * the array tasks). */
#include "commands.h"
#include "../core/threads.h"
#include "../jobdb/db.h"
#include "../base/fsutil.h"
#include "../jobdb/jobs.h"
#include "../base/strbuf.h"
#include "../input/sweep.h"
#include "../runner/slurm.h"
#include "../runner/submit.h"
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

static volatile sig_atomic_t stop_requested;
static void on_signal(int sig)
{
    (void)sig;
    stop_requested = 1;
}

static int is_file(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0 && S_ISREG(st.st_mode);
}

/* words only: no spaces or shell characters, so the script quotes nothing */
static int safe(const char *s, const char *what)
{
    for (const char *c = s; *c; c++)
        if (*c <= ' ' || strchr("'\"`$\\;&|<>(){}*?!#~", *c)) {
            fprintf(stderr, "colony slurm submit: %s '%s' has a space or shell character\n", what,
                    s);
            return 0;
        }
    return 1;
}

static int sbatch(const char *script_path, char *id, size_t size, cl_error *err)
{
    char *argv[] = {"sbatch", "--parsable", (char *)script_path, NULL}, *out;
    int status;
    int rc = cl_slurm_capture(argv, &out, &status, err);
    if (rc) return rc;
    out[strcspn(out, ";\n")] = 0; /* "ID" or "ID;cluster" */
    if (status != 0 || !out[0] || strspn(out, "0123456789") != strlen(out)) {
        rc = cl_fail_at(err, CL_EIO, script_path, 0, 0, "sbatch refused the array (exit %d)%s%s",
                        status, out[0] ? ": " : "", out);
        free(out);
        return rc;
    }
    snprintf(id, size, "%s", out);
    free(out);
    return 0;
}

static void array_of(const char *task, char *out, size_t size)
{
    snprintf(out, size, "%s", task);
    out[strcspn(out, "_")] = 0;
}

/* distinct array ids of the given tasks */
static size_t arrays(const cl_job_list *l, int not_done_only, char (**ids)[64])
{
    *ids = calloc(l->n ? l->n : 1, sizeof **ids);
    size_t n = 0;
    if (!*ids) return 0;
    for (size_t k = 0; k < l->n; k++) {
        if (!l->v[k].slurm_job[0] || (not_done_only && !strcmp(l->v[k].status, "done"))) continue;
        char a[64];
        array_of(l->v[k].slurm_job, a, sizeof a);
        int seen = 0;
        for (size_t i = 0; i < n && !seen; i++) seen = !strcmp((*ids)[i], a);
        if (!seen) snprintf((*ids)[n++], 64, "%s", a);
    }
    return n;
}

static int query_slurm(const cl_job_list *l, cl_slurm_states *st, cl_error *err)
{
    long maxarr;
    int acct = 0;
    int rc = cl_slurm_config(&maxarr, &acct, err);
    if (rc) return rc;
    char(*ids)[64];
    size_t n = arrays(l, 1, &ids);
    const char **p = calloc(n ? n : 1, sizeof *p);
    for (size_t k = 0; p && k < n; k++) p[k] = ids[k];
    rc = p ? cl_slurm_query(p, n, acct, st, err) : cl_fail(err, CL_ENOMEM, "out of memory");
    free(p);
    free(ids);
    return rc;
}

/* what a job given to Slurm is now: pending, running, completed, failed, timed out, cancelled,
 * interrupted, lost */
static const char *job_state(const cl_job_row *j, const cl_slurm_states *st, const char **reason)
{
    *reason = "";
    if (!strcmp(j->status, "done")) return "completed";
    const cl_slurm_task_state *t = cl_slurm_find(st, j->slurm_job);
    if (t) {
        *reason = t->reason;
        const char *s = t->state;
        if (!strcmp(s, "PENDING") || !strncmp(s, "REQUEUE", 7)) return "pending";
        if (cl_slurm_state_live(s)) return "running";
        if (!strcmp(s, "TIMEOUT")) return "timed out";
        if (!strcmp(s, "CANCELLED") || !strcmp(s, "PREEMPTED")) return "cancelled";
        if (strcmp(s, "COMPLETED")) {
            *reason = s;
            return "failed";
        }
    }
    if (!strcmp(j->status, "failed")) {
        *reason = j->error;
        return "failed";
    }
    if (!strcmp(j->status, "interrupted")) {
        *reason = j->error;
        return "interrupted";
    }
    *reason = t ? "the task ended without an outcome file" : "unknown to Slurm and no outcome file";
    return "lost";
}

/* the jobs given to Slurm, of one sweep or all (collecting outcomes first); 1 on an error,
 * reported */
static int jobs_on_slurm(const char *dbflag, const char *sweep, int collect, cl_job_list *l)
{
    const char *dbpath = cl_db_default_path(dbflag);
    cl_db db;
    cl_error err;
    cl_error_clear(&err);
    if (cl_db_open(&db, dbpath, 0, 0, &err)) {
        cli_report(&err);
        return 1;
    }
    if (collect && cli_collect(dbpath, 0) < 0) {
        cl_db_close(&db);
        return 1;
    }
    int rc = cl_jobs_on_slurm(&db, sweep, l, &err);
    cl_db_close(&db);
    if (rc) cli_report(&err);
    return rc ? 1 : 0;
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

/* the command line over the sweep file */
static void override(cl_sweep_slurm *s, const cl_sweep_slurm *cli)
{
#define OVR(f) \
    if (cli->f[0]) snprintf(s->f, sizeof s->f, "%s", cli->f);
    OVR(time)
    OVR(partition)
    OVR(account) OVR(qos) OVR(mem)
#undef OVR
        if (cli->max_running) s->max_running = cli->max_running;
    if (cli->chunk) s->chunk = cli->chunk;
    if (cli->cpus_per_task) s->cpus_per_task = cli->cpus_per_task;
    if (cli->signal_seconds) s->signal_seconds = cli->signal_seconds;
    for (int k = 0; k < cli->nargs && s->nargs < CL_SLURM_MAX_ARGS; k++)
        snprintf(s->args[s->nargs++], sizeof s->args[0], "%s", cli->args[k]);
}

typedef struct {
    cl_slurm_submit_opts o;
    const char *dbpath;
    int dry, failed, scratch;
    cl_db db;
    char **names; /* the sweeps' names, one per target */
    size_t ntargets;
    cl_job_list l;
    size_t *pick, npick; /* the jobs to hand over: indices into l, in sweep order */
    long maxarr;
    char *self, *runs, *sdir, *logdir;
    cl_error err;
} submission;

static void submission_free(submission *u)
{
    for (size_t t = 0; u->names && t < u->ntargets; t++) free(u->names[t]);
    free(u->names);
    free(u->pick);
    free(u->self);
    free(u->runs);
    free(u->sdir);
    free(u->logdir);
    cl_job_list_free(&u->l);
    cl_db_close(&u->db);
}

/* one target: a sweep file (its jobs go into the database, its slurm: section is the default)
 * or a sweep's name */
static int take_target(submission *u, const char *target, size_t t, const char *runs)
{
    cl_sweep sw;
    cl_submit_counts c = {0};
    int rc = 0;
    if (!is_file(target))
        return (u->names[t] = strdup(target)) ? 0 : cl_fail(&u->err, CL_ENOMEM, "out of memory");
    if ((rc = cl_sweep_load(&sw, target, &u->err))) return rc;
    if ((!u->dry || u->scratch) && (rc = cl_submit(&u->db, &sw, runs, 0, 0, &c, &u->err))) {
        cl_sweep_free(&sw);
        return rc;
    }
    if (!u->dry) printf("%s: added %zu jobs, %zu already existed\n", sw.name, c.added, c.existing);
    if (t == 0 || !u->o.s.time[0]) u->o.s = sw.slurm;
    u->names[t] = strdup(sw.name);
    cl_sweep_free(&sw);
    return u->names[t] ? 0 : cl_fail(&u->err, CL_ENOMEM, "out of memory");
}

/* sweep files: their jobs go into the database, their slurm: sections are the defaults */
static int take_targets(submission *u, const cli_list *targets)
{
    u->ntargets = targets->n;
    if (!(u->names = calloc(targets->n ? targets->n : 1, sizeof *u->names)))
        return cl_fail(&u->err, CL_ENOMEM, "out of memory");
    char *runs = cl_runs_dir_dup(u->dbpath);
    if (!runs) return cl_fail(&u->err, CL_ENOMEM, "out of memory");
    int rc = 0;
    for (size_t t = 0; t < targets->n && !rc; t++) rc = take_target(u, targets->v[t], t, runs);
    free(runs);
    return rc;
}

/* MaxArraySize; a dry run needs no cluster (and says so) */
static int cluster_config(submission *u, int *have_slurm, int *acct)
{
    int saved = -1;
    u->maxarr = 1001;
    if (u->dry) { /* quiet: a dry run needs no cluster */
        fflush(stderr);
        saved = dup(2);
        int nul = open("/dev/null", O_WRONLY);
        if (nul >= 0) {
            dup2(nul, 2);
            close(nul);
        }
    }
    *have_slurm = cl_slurm_config(&u->maxarr, acct, &u->err) == 0;
    if (saved >= 0) {
        dup2(saved, 2);
        close(saved);
    }
    if (u->dry && !*have_slurm)
        printf("# (no Slurm cluster reachable: assuming MaxArraySize = %ld)\n", u->maxarr);
    return !*have_slurm && !u->dry ? -1 : 0;
}

/* the jobs never given to Slurm, or with --failed those Slurm no longer runs */
static int pick_jobs(submission *u, int have_slurm)
{
    cl_slurm_states st = {0};
    if (u->failed && have_slurm && query_slurm(&u->l, &st, &u->err)) return -1;
    size_t given = 0, live = 0;
    if (!(u->pick = malloc((u->l.n ? u->l.n : 1) * sizeof *u->pick))) {
        cl_slurm_states_free(&st);
        return cl_fail(&u->err, CL_ENOMEM, "out of memory");
    }
    for (size_t k = 0; k < u->l.n; k++) {
        const cl_job_row *j = &u->l.v[k];
        if (!u->failed) {
            if (j->slurm_job[0]) {
                given++;
                continue;
            }
        } else {
            if (!j->slurm_job[0]) continue;
            const cl_slurm_task_state *t = cl_slurm_find(&st, j->slurm_job);
            if (t && cl_slurm_state_live(t->state)) {
                live++;
                continue;
            }
        }
        u->pick[u->npick++] = k;
    }
    cl_slurm_states_free(&st);
    if (given)
        printf("%zu unfinished jobs were given to Slurm already (colony slurm status; --failed "
               "resubmits those that ended)\n",
               given);
    if (live) printf("%zu jobs are still pending or running on Slurm: left alone\n", live);
    return 0;
}

/* the runs, slurm and log folders; the picked jobs' run directories, on disk */
static int prepare_dirs(submission *u)
{
    u->runs = cl_runs_dir_dup(u->dbpath);
    u->sdir = u->runs ? cl_strdupf("%s/slurm", u->runs) : NULL;
    u->logdir = u->runs ? cl_strdupf("%s/slurm/logs", u->runs) : NULL;
    if (!u->runs || !u->sdir || !u->logdir) return cl_fail(&u->err, CL_ENOMEM, "out of memory");
    if (!safe(u->runs, "the runs directory") || !safe(u->self, "the colony path")) return 1;
    if (u->dry) return 0;
    int rc = cl_mkdir_p(u->logdir, &u->err);
    for (size_t k = 0; k < u->npick && !rc; k++)
        rc = cl_slurm_prepare_job(&u->l.v[u->pick[k]], &u->err);
    if (!rc) sync(); /* the run directories are on disk before any task reads them */
    return rc;
}

/* the task list: line t holds task t's job directories, tab-separated */
static void write_list(const submission *u, size_t first, size_t end, size_t K, size_t ntasks,
                       FILE *lf)
{
    for (size_t t = 0; t < ntasks; t++) {
        for (size_t k = first + t * K; k < end && k < first + (t + 1) * K; k++)
            fprintf(lf, "%s%s", k == first + t * K ? "" : "\t", u->l.v[u->pick[k]].dir);
        fputc('\n', lf);
    }
}

static int write_files(const submission *u, const char *list, const char *script, const char *text,
                       size_t first, size_t end, size_t K, size_t ntasks, cl_error *err)
{
    FILE *lf = fopen(list, "w"), *sf = fopen(script, "w");
    if (!lf || !sf) {
        if (lf) fclose(lf);
        if (sf) fclose(sf);
        return cl_fail_at(err, CL_EIO, list, 0, 0, "cannot write the task list or script: %s",
                          strerror(errno));
    }
    write_list(u, first, end, K, ntasks, lf);
    fputs(text, sf);
    int bad = fclose(lf) != 0;
    bad |= fclose(sf) != 0;
    if (bad) return cl_fail_at(err, CL_EIO, list, 0, 0, "cannot write the task list or script");
    sync();
    return 0;
}

/* records array id's tasks for jobs pick[first..end); cancels the array if the database refuses */
static int record_array(submission *u, const char *id, size_t first, size_t end, size_t K)
{
    size_t n = end - first;
    int64_t *ids = malloc((n ? n : 1) * sizeof *ids);
    char(*tasks)[64] = malloc((n ? n : 1) * sizeof *tasks);
    const char **tp = malloc((n ? n : 1) * sizeof *tp);
    int rc = ids && tasks && tp ? 0 : cl_fail(&u->err, CL_ENOMEM, "out of memory");
    for (size_t k = 0; !rc && k < n; k++) {
        ids[k] = u->l.v[u->pick[first + k]].id;
        snprintf(tasks[k], sizeof tasks[k], "%s_%zu", id, k / K);
        tp[k] = tasks[k];
    }
    if (!rc && (rc = cl_jobs_set_slurm(&u->db, ids, tp, n, &u->err)) != 0) {
        char *cancel[] = {"scancel", (char *)id, NULL};
        int s;
        cl_error e2;
        cl_slurm_capture(cancel, NULL, &s, &e2);
        fprintf(
            stderr,
            "colony slurm submit: could not record array %s in the database, so it was cancelled\n",
            id);
    }
    free(ids);
    free(tasks);
    free(tp);
    return rc;
}

/* one array for jobs pick[first..end) of one sweep */
static int submit_array(submission *u, const char *sweep, size_t first, size_t end,
                        const char *stamp, int narray)
{
    size_t K = u->o.s.chunk > 0 ? (size_t)u->o.s.chunk : 1, njobs = end - first,
           ntasks = (njobs + K - 1) / K;
    char *list = cl_strdupf("%s/%s-%s-%d-%ld.list", u->sdir, sweep, stamp, narray, (long)getpid());
    char *script = cl_strdupf("%s/%s-%s-%d-%ld.sh", u->sdir, sweep, stamp, narray, (long)getpid());
    char *text = list && script ? cl_slurm_script(&u->o, sweep, list, u->logdir, ntasks) : NULL;
    int rc = text ? 0 : cl_fail(&u->err, CL_ENOMEM, "out of memory");
    char id[64];
    if (!rc && u->dry)
        printf("# %s: %zu jobs in %zu array tasks (%zu per task); the script would be %s\n%s",
               sweep, njobs, ntasks, K, script, text);
    else if (!rc && !(rc = write_files(u, list, script, text, first, end, K, ntasks, &u->err)) &&
             !(rc = sbatch(script, id, sizeof id, &u->err)) &&
             !(rc = record_array(u, id, first, end, K)))
        printf("%s: submitted %zu jobs as array %s (%zu tasks%s%s)\n", sweep, njobs, id, ntasks,
               K > 1 ? ", chunked" : "", u->o.s.max_running ? ", throttled" : "");
    free(list);
    free(script);
    free(text);
    return rc;
}

/* one array per sweep and per MaxArraySize tasks */
static int submit_arrays(submission *u)
{
    size_t K = u->o.s.chunk > 0 ? (size_t)u->o.s.chunk : 1, per_array = (size_t)u->maxarr * K,
           first = 0;
    char stamp[32];
    time_t now = time(NULL);
    strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%S", gmtime(&now));
    int rc = 0;
    for (int narray = 0; first < u->npick && !rc; narray++) {
        const char *sweep = u->l.v[u->pick[first]].sweep;
        size_t end = first;
        while (end < u->npick && end - first < per_array &&
               !strcmp(u->l.v[u->pick[end]].sweep, sweep))
            end++;
        rc = submit_array(u, sweep, first, end, stamp, narray);
        first = end;
    }
    return rc;
}

/* everything after the options: the database, the sweeps, the jobs, the arrays */
static int submit(submission *u, const cli_list *targets, const cl_sweep_slurm *cli)
{
    int any_file = 0, have_slurm = 0, acct = 0;
    for (size_t t = 0; t < targets->n; t++) any_file |= is_file(targets->v[t]);
    /* a dry run writes nothing: a new sweep is expanded into a database in memory */
    struct stat dbst;
    u->scratch = u->dry && stat(u->dbpath, &dbst) != 0;
    if (cl_db_open(&u->db, u->scratch ? ":memory:" : u->dbpath, 0, any_file || u->scratch, &u->err))
        return -1;
    if (take_targets(u, targets)) return -1;
    override(&u->o.s, cli);
    if (!(u->self = realpath("/proc/self/exe", NULL))) {
        fprintf(stderr, "colony slurm submit: cannot find this program's path\n");
        return 1;
    }
    u->o.colony = u->self;
    u->o.db_path = u->dbpath;
    if (!u->dry && cli_collect(u->dbpath, 0) < 0) return 1;
    if (cl_jobs_unfinished(&u->db, (const char *const *)u->names, (int)u->ntargets, 1, &u->l,
                           &u->err))
        return -1;
    if (cluster_config(u, &have_slurm, &acct) || pick_jobs(u, have_slurm)) return -1;
    if (u->npick == 0) {
        printf("nothing to submit\n");
        return 0;
    }
    int rc = prepare_dirs(u);
    return rc ? rc : submit_arrays(u);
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
    submission u = {.dbpath = NULL};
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
    cl_sweep_slurm cli;
    int bad = flags_section(&c, &cli);
    cli_list_free(&c.sbatch_args);
    if (bad) {
        cli_list_free(&targets);
        return 2;
    }
    u.dbpath = cl_db_default_path(dbflag);
    cl_error_clear(&u.err);
    int rc = submit(&u, &targets, &cli);
    if (rc < 0) cli_report(&u.err);
    submission_free(&u);
    cli_list_free(&targets);
    return rc ? 1 : 0;
}

static const char SLURM_STATUS_ABOUT[] =
    "Collects outcomes, then shows each job given to Slurm as pending, running, completed,\n"
    "failed, timed out, cancelled, interrupted or lost, with the reason Slurm gives, counted per\n"
    "sweep (--all lists every job). Slurm's state comes from sacct where accounting is\n"
    "configured, else from scontrol.";

static int slurm_status(int argc, char **argv)
{
    const char *dbflag = NULL, *sweep = NULL;
    int all = 0;
    const cli_option opts[] = {
        CLI_DB_OPTION(&dbflag),
        {"all", 0, CLI_FLAG, NULL, "list every job, not only the first 20 unfinished ones",
         .flag = &all},
        {0},
    };
    const cli_spec spec = {"colony slurm status",
                           "[SWEEP]",
                           0,
                           1,
                           SLURM_STATUS_ABOUT,
                           "colony slurm status demo --all",
                           .opts = opts,
                           .one = &sweep};
    int done = cli_parse(&spec, argc, argv, NULL, NULL);
    if (done != CLI_GO) return done;
    cl_job_list l;
    if (jobs_on_slurm(dbflag, sweep, 1, &l)) return 1;
    cl_error err;
    cl_error_clear(&err);
    cl_slurm_states st = {0};
    if (query_slurm(&l, &st, &err)) {
        cli_report(&err);
        cl_job_list_free(&l);
        return 1;
    }
    static const char *const STATES[] = {"pending",   "running",   "completed",   "failed",
                                         "timed out", "cancelled", "interrupted", "lost"};
    enum { NS = 8 };
    printf("%-20s %6s", "sweep", "jobs");
    for (int s = 0; s < NS; s++) printf(" %11s", STATES[s]);
    printf("\n");
    size_t first = 0;
    while (first < l.n) {
        size_t count[NS] = {0}, end = first;
        while (end < l.n && !strcmp(l.v[end].sweep, l.v[first].sweep)) {
            const char *why, *s = job_state(&l.v[end], &st, &why);
            for (int k = 0; k < NS; k++) count[k] += !strcmp(s, STATES[k]);
            end++;
        }
        printf("%-20s %6zu", l.v[first].sweep, end - first);
        for (int s = 0; s < NS; s++) printf(" %11zu", count[s]);
        printf("\n");
        first = end;
    }
    if (l.n == 0)
        printf("(no jobs given to Slurm%s%s)\n", sweep ? " in sweep " : "", sweep ? sweep : "");
    int shown = 0;
    for (size_t k = 0; k < l.n; k++) {
        const char *why, *s = job_state(&l.v[k], &st, &why);
        if (!all && (!strcmp(s, "completed") || shown >= 20)) continue;
        if (!shown++)
            printf("\n%-16s %-12s %-14s %-11s %s\n", "job", "sweep", "slurm task", "state",
                   "reason");
        printf("%-16.16s %-12s %-14s %-11s %s\n", l.v[k].key, l.v[k].sweep, l.v[k].slurm_job, s,
               why);
    }
    printf("\n(Slurm's state from %s)\n", st.source ? st.source : "scontrol");
    cl_slurm_states_free(&st);
    cl_job_list_free(&l);
    return 0;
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
    cl_job_list l;
    if (jobs_on_slurm(dbflag, sweep, 0, &l)) return 1;
    cl_error err;
    cl_error_clear(&err);
    int rc;
    char(*ids)[64];
    size_t n = arrays(&l, 1, &ids);
    cl_job_list_free(&l);
    if (n == 0) {
        printf("nothing to cancel\n");
        free(ids);
        return 0;
    }
    char **argv2 = calloc(n + 4, sizeof *argv2);
    argv2[0] = "scancel";
    argv2[1] = "--signal=TERM"; /* the batch shell is the task (exec): it checkpoints */
    argv2[2] = "--batch";
    for (size_t k = 0; k < n; k++) argv2[3 + k] = ids[k];
    int status;
    rc = cl_slurm_capture(argv2, NULL, &status, &err);
    if (!rc && status == 0) {
        /* then end the pending ones too */
        argv2[1] = "--state=PENDING";
        argv2[2] = "--quiet";
        cl_slurm_capture(argv2, NULL, &status, &err);
        printf("cancelled %zu array%s:", n, n == 1 ? "" : "s");
        for (size_t k = 0; k < n; k++) printf(" %s", ids[k]);
        printf("\n");
    } else if (!rc) {
        fprintf(stderr, "colony slurm cancel: scancel failed (exit %d)\n", status);
        rc = 1;
    } else cli_report(&err);
    free(argv2);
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
    if (cl_threads_default(&threads, &terr)) {
        cli_report(&terr);
        return 2;
    }
    cl_threads_use(threads);
    cli_on_stop_signals(on_signal);
    cl_task_counts n;
    cl_error err;
    cl_error_clear(&err);
    if (cl_slurm_task(list, index, &stop_requested, &n, &err)) {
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
        {"status", slurm_status},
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
