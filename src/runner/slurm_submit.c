/* slurm_submit.c: the submit host's side of running sweeps on Slurm: which
 * jobs go to Slurm (never a job already given, unless --failed and Slurm no
 * longer runs it), their run directories and task lists, one array per sweep
 * and per MaxArraySize tasks, sbatch, and the record of each job's array task
 * in the database (an array the database cannot record is cancelled); the
 * Slurm state of the jobs given to it, and cancelling their arrays. */
#include "slurm_submit.h"
#include "precision.h"
#include "collect.h"
#include "submit.h"
#include "cost.h"
#include "../base/strbuf.h"
#include "../base/fsutil.h"
#include "../base/names.h"
#include "../base/shquote.h"
#include "../base/textsafe.h"
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

static int is_file(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0 && S_ISREG(st.st_mode);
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

/* the array of task "ARRAY_INDEX" as read back from the database; "" unless both are
   numbers (the value becomes an argument of scancel and squeue: never an option) */
static void array_of(const char *task, char *out, size_t size)
{
    size_t a = strspn(task, "0123456789");
    int ok = a > 0 && task[a] == '_' && task[a + 1] &&
             strspn(task + a + 1, "0123456789") == strlen(task + a + 1);
    snprintf(out, size, "%s", ok ? task : "");
    out[strcspn(out, "_")] = 0;
}

size_t cl_slurm_arrays(const cl_job_list *l, int not_done_only, char (**ids)[64])
{
    *ids = calloc(l->n ? l->n : 1, sizeof **ids);
    size_t n = 0;
    if (!*ids) return 0;
    for (size_t k = 0; k < l->n; k++) {
        if (!l->v[k].slurm_job[0] || (not_done_only && !strcmp(l->v[k].status, "done"))) continue;
        char a[64];
        array_of(l->v[k].slurm_job, a, sizeof a);
        if (!a[0]) continue;
        int seen = 0;
        for (size_t i = 0; i < n && !seen; i++) seen = !strcmp((*ids)[i], a);
        if (!seen) snprintf((*ids)[n++], 64, "%s", a);
    }
    return n;
}

int cl_slurm_query_jobs(const cl_job_list *l, cl_slurm_states *st, cl_error *err)
{
    long maxarr;
    int acct = 0;
    int rc = cl_slurm_config(&maxarr, &acct, err);
    if (rc) return rc;
    char(*ids)[64];
    size_t n = cl_slurm_arrays(l, 1, &ids);
    const char **p = calloc(n ? n : 1, sizeof *p);
    for (size_t k = 0; p && k < n; k++) p[k] = ids[k];
    rc = p ? cl_slurm_query(p, n, acct, st, err) : cl_fail(err, CL_ENOMEM, "out of memory");
    free(p);
    free(ids);
    return rc;
}

const char *cl_slurm_job_state(const cl_job_row *j, const cl_slurm_states *st, const char **reason)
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

/* the command line over the sweep file */
static void override(cl_sweep_slurm *s, const cl_sweep_slurm *cli)
{
#define OVR(f) \
    if (cli->f[0]) snprintf(s->f, sizeof s->f, "%s", cli->f);
    OVR(time)
    OVR(partition)
    OVR(account)
    OVR(qos)
    OVR(mem)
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
    FILE *out;
    cl_cost_choice cost; /* what prices the arrays' tasks, to propose --time */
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
static int take_target(submission *u, const char *target, size_t t)
{
    cl_sweep sw;
    cl_submit_counts c = {0};
    int rc = 0;
    if (!is_file(target)) {
        if (!cl_name_ok(target))
            return cl_fail(&u->err, CL_EINPUT,
                           "%s is neither a sweep file nor a sweep's name (" CL_NAME_RULE ")",
                           target);
        return (u->names[t] = strdup(target)) ? 0 : cl_fail(&u->err, CL_ENOMEM, "out of memory");
    }
    if ((rc = cl_sweep_load(&sw, target, &u->err))) return rc;
    if ((!u->dry || u->scratch) && (rc = cl_submit(&u->db, &sw, 0, 0, &c, &u->err))) {
        cl_sweep_free(&sw);
        return rc;
    }
    if (!u->dry) {
        fprintf(u->out, "%s: added %zu jobs, %zu already existed", sw.name, c.added, c.existing);
        if (c.held)
            fprintf(u->out, "; %zu seed%s held back until the pilot of %s precision target decides",
                    c.held, c.held == 1 ? "" : "s", c.held == 1 ? "its" : "their");
        fprintf(u->out, "\n");
    }
    if (t == 0 || !u->o.s.time[0]) u->o.s = sw.slurm;
    u->names[t] = strdup(sw.name);
    cl_sweep_free(&sw);
    return u->names[t] ? 0 : cl_fail(&u->err, CL_ENOMEM, "out of memory");
}

/* sweep files: their jobs go into the database, their slurm: sections are the defaults */
static int take_targets(submission *u, const char *const *targets, size_t ntargets)
{
    u->ntargets = ntargets;
    if (!(u->names = calloc(ntargets ? ntargets : 1, sizeof *u->names)))
        return cl_fail(&u->err, CL_ENOMEM, "out of memory");
    int rc = 0;
    for (size_t t = 0; t < ntargets && !rc; t++) rc = take_target(u, targets[t], t);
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
        fprintf(u->out, "# (no Slurm cluster reachable: assuming MaxArraySize = %ld)\n", u->maxarr);
    return !*have_slurm && !u->dry ? -1 : 0;
}

/* the jobs never given to Slurm, or with --failed those Slurm no longer runs */
static int pick_jobs(submission *u, int have_slurm)
{
    cl_slurm_states st = {0};
    if (u->failed && have_slurm && cl_slurm_query_jobs(&u->l, &st, &u->err)) return -1;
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
        fprintf(u->out,
                "%zu unfinished jobs were given to Slurm already (colony slurm status; --failed "
                "resubmits those that ended)\n",
                given);
    if (live) fprintf(u->out, "%zu jobs are still pending or running on Slurm: left alone\n", live);
    return 0;
}

static int is_key(const char *s) { return strlen(s) == 64 && strspn(s, "0123456789abcdef") == 64; }

/* the picked rows' names and keys, read back from the database, checked again before any of
   them reaches a file name, a task file or the batch script: a refused row submits nothing */
static int check_rows(submission *u)
{
    for (size_t k = 0; k < u->npick; k++) {
        const cl_job_row *j = &u->l.v[u->pick[k]];
        const char *what = !is_key(j->key)         ? "its key is not 64 hex digits"
                           : !cl_name_ok(j->sweep) ? "its sweep's name is not a name (" CL_NAME_RULE
                                                     ")"
                                                   : NULL;
        if (!what) continue;
        cl_text_shown t = {0};
        cl_fail(&u->err, CL_EINPUT,
                "%s: job %lld (key '%s', sweep '%s') is refused: %s; nothing was submitted",
                u->dbpath, (long long)j->id, cl_text_show(&t, j->key), cl_text_show(&t, j->sweep),
                what);
        cl_text_shown_free(&t);
        return CL_EINPUT;
    }
    return 0;
}

/* the runs, slurm and log folders; the picked jobs' run directories, on disk */
static int prepare_dirs(submission *u)
{
    u->runs = cl_runs_dir_dup(u->dbpath);
    u->sdir = u->runs ? cl_strdupf("%s/slurm", u->runs) : NULL;
    u->logdir = u->runs ? cl_strdupf("%s/slurm/logs", u->runs) : NULL;
    if (!u->runs || !u->sdir || !u->logdir) return cl_fail(&u->err, CL_ENOMEM, "out of memory");
    const char *unsafe = !cl_slurm_sbatch_path_ok(u->runs) ? u->runs
                         : !cl_sh_text_ok(u->self)         ? u->self
                                                           : NULL;
    if (unsafe)
        return cl_fail(&u->err, CL_EINPUT,
                       "%s has a space, quote, backslash, '#' or control character: the batch "
                       "script cannot name it",
                       unsafe);
    if (u->dry) return 0;
    /* every picked job's directory checked before anything is made, and runs/ this database's */
    char **dirs = calloc(u->npick ? u->npick : 1, sizeof *dirs);
    int rc = dirs ? 0 : cl_fail(&u->err, CL_ENOMEM, "out of memory");
    for (size_t k = 0; k < u->npick && !rc; k++) {
        const cl_job_row *j = &u->l.v[u->pick[k]];
        rc = cl_jobs_run_path(&u->db, j->id, j->key, j->dir, 1, &dirs[k], &u->err);
    }
    if (!rc) rc = cl_jobs_claim_runs(&u->db, 1, NULL, &u->err);
    if (!rc) rc = cl_mkdir_p(u->logdir, &u->err);
    for (size_t k = 0; k < u->npick && !rc; k++)
        rc = cl_slurm_prepare_job(&u->l.v[u->pick[k]], dirs[k], &u->err);
    for (size_t k = 0; dirs && k < u->npick; k++) free(dirs[k]);
    free(dirs);
    if (!rc) sync(); /* the run directories are on disk before any task reads them */
    return rc;
}

/* the task list: line t holds task t's job directories, tab-separated, as the database
   stores them (runs/NAME): a task resolves them against the folder that holds the list's
   runs/ (slurm_task.c), so the list names the same directories wherever the project is */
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

/* The predicted cost of jobs pick[first..end), K per task: the time limit proposed from it
   goes into opts when none was given; a given one below it is warned about. */
static int price_array(submission *u, const char *sweep, size_t first, size_t end, size_t K,
                       cl_slurm_submit_opts *opts)
{
    size_t n = end - first;
    const char **scenes = malloc((n ? n : 1) * sizeof *scenes),
               **keys = malloc((n ? n : 1) * sizeof *keys);
    int rc = scenes && keys ? 0 : cl_fail(&u->err, CL_ENOMEM, "out of memory");
    for (size_t k = 0; !rc && k < n; k++) {
        scenes[k] = u->l.v[u->pick[first + k]].scene;
        keys[k] = u->l.v[u->pick[first + k]].key;
    }
    long signal_s = u->o.s.signal_seconds > 0 ? u->o.s.signal_seconds : 120;
    cl_cost_array a;
    if (!rc) rc = cl_cost_array_price(&u->cost.m, scenes, keys, n, K, signal_s, &a, &u->err);
    free(scenes);
    free(keys);
    if (rc) return rc;
    cl_cost_totals_print(u->out, sweep, &a.totals, &u->cost, "# ");
    if (!a.seconds) {
        fprintf(u->out, "# no --time proposed: %zu of its jobs have no prediction\n",
                a.totals.unpredicted);
        return 0;
    }
    char q[48];
    cl_cost_duration(a.q95_s, q, sizeof q);
    fprintf(u->out,
            "# proposed --time=%s: the 95th percentile of its tasks' predictions (%s for %zu "
            "job%s each) x %.1f, plus the %ld s before the limit when a task checkpoints\n",
            a.time, q, K, K == 1 ? "" : "s", CL_COST_TIME_SAFETY, signal_s);
    if (!opts->s.time[0]) {
        snprintf(opts->s.time, sizeof opts->s.time, "%s", a.time);
        fprintf(u->out, "# no --time given: %s uses the proposed --time=%s\n", sweep, a.time);
    } else {
        long given = cl_cost_slurm_seconds(opts->s.time);
        if (given >= 0 && given < a.seconds)
            fprintf(stderr,
                    "colony slurm submit: warning: --time=%s for %s is below the predicted "
                    "--time=%s (%s per task, x %.1f, + %ld s): its tasks may reach the limit and "
                    "need colony slurm submit --failed\n",
                    opts->s.time, sweep, a.time, q, CL_COST_TIME_SAFETY, signal_s);
    }
    return 0;
}

/* one array for jobs pick[first..end) of one sweep */
static int submit_array(submission *u, const char *sweep, size_t first, size_t end,
                        const char *stamp, int narray)
{
    size_t K = u->o.s.chunk > 0 ? (size_t)u->o.s.chunk : 1, njobs = end - first,
           ntasks = (njobs + K - 1) / K;
    cl_slurm_submit_opts opts = u->o; /* this array's: its --time proposed when none was given */
    if (price_array(u, sweep, first, end, K, &opts)) return u->err.code ? u->err.code : CL_EINPUT;
    char *list = cl_strdupf("%s/%s-%s-%d-%ld.list", u->sdir, sweep, stamp, narray, (long)getpid());
    char *script = cl_strdupf("%s/%s-%s-%d-%ld.sh", u->sdir, sweep, stamp, narray, (long)getpid());
    int rc = list && script ? 0 : cl_fail(&u->err, CL_ENOMEM, "out of memory");
    char *text = rc ? NULL : cl_slurm_script(&opts, sweep, list, u->logdir, ntasks, &u->err);
    if (!rc && !text) rc = u->err.code ? u->err.code : CL_EINPUT;
    char id[64];
    if (!rc && u->dry)
        fprintf(u->out,
                "# %s: %zu jobs in %zu array tasks (%zu per task); the script would be %s\n%s",
                sweep, njobs, ntasks, K, script, text);
    else if (!rc && !(rc = write_files(u, list, script, text, first, end, K, ntasks, &u->err)) &&
             !(rc = sbatch(script, id, sizeof id, &u->err)) &&
             !(rc = record_array(u, id, first, end, K)))
        fprintf(u->out, "%s: submitted %zu jobs as array %s (%zu tasks%s%s)\n", sweep, njobs, id,
                ntasks, K > 1 ? ", chunked" : "", u->o.s.max_running ? ", throttled" : "");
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

/* The precision groups of the sweeps whose pilot is done (collected) decided, the seeds they
   take made jobs to submit now; *waiting: the groups whose pilot is not done yet, *blocked:
   those whose pilot cannot finish by itself (a failed job; a damaged row, named). There is no
   daemon to decide when the pilot's arrays end: the next slurm submit does. */
static int decide_pilots(submission *u, size_t *waiting, size_t *blocked)
{
    *waiting = *blocked = 0;
    for (size_t t = 0; t < u->ntargets; t++) {
        cl_precision_counts pc;
        if (cl_precision_advance(&u->db, u->names[t], u->out, stderr, &pc, &u->err)) return -1;
        *waiting += pc.waiting;
        *blocked += pc.blocked;
    }
    return 0;
}

static void say_waiting(const submission *u, size_t waiting, size_t blocked)
{
    if (waiting) {
        fprintf(u->out,
                "%zu precision group%s wait%s for %s pilot: once its jobs have finished, run "
                "colony slurm submit",
                waiting, waiting == 1 ? "" : "s", waiting == 1 ? "s" : "",
                waiting == 1 ? "its" : "their");
        for (size_t t = 0; t < u->ntargets; t++) fprintf(u->out, " %s", u->names[t]);
        fprintf(u->out, " again: it collects them, decides the seeds each group takes and submits "
                        "those (colony status shows the pilots)\n");
    }
    if (blocked)
        fprintf(u->out,
                "%zu precision group%s cannot decide: a pilot job failed (colony slurm submit "
                "--failed runs it again; colony status names it) or the group's row is damaged "
                "(named above)\n",
                blocked, blocked == 1 ? "" : "s");
}

/* everything after the options: the database, the sweeps, the jobs, the arrays */
static int submit(submission *u, const char *const *targets, size_t ntargets,
                  const cl_sweep_slurm *cli)
{
    int any_file = 0, have_slurm = 0, acct = 0;
    for (size_t t = 0; t < ntargets; t++) any_file |= is_file(targets[t]);
    /* a dry run writes nothing: a new sweep is expanded into a database in memory */
    struct stat dbst;
    u->scratch = u->dry && stat(u->dbpath, &dbst) != 0;
    if (cl_db_open(&u->db, u->scratch ? ":memory:" : u->dbpath, 0, any_file || u->scratch, &u->err))
        return -1;
    if (take_targets(u, targets, ntargets)) return -1;
    override(&u->o.s, cli);
    if (!(u->self = realpath("/proc/self/exe", NULL)))
        return cl_fail(&u->err, CL_EIO, "cannot find this program's path");
    u->o.colony = u->self;
    u->o.db_path = u->dbpath;
    if (!u->dry && cl_collect_inbox(u->dbpath, stderr, &u->err)) return -1;
    size_t waiting = 0, blocked = 0;
    if (!u->dry && decide_pilots(u, &waiting, &blocked)) return -1;
    if (cl_jobs_unfinished(&u->db, (const char *const *)u->names, (int)u->ntargets, 1, &u->l,
                           &u->err))
        return -1;
    if (cluster_config(u, &have_slurm, &acct) || pick_jobs(u, have_slurm)) return -1;
    if (u->npick == 0) {
        fprintf(u->out, "nothing to submit\n");
        say_waiting(u, waiting, blocked);
        return 0;
    }
    int rc = check_rows(u);
    if (!rc) rc = cl_cost_choose(u->scratch ? NULL : &u->db, stderr, &u->cost, &u->err);
    if (!rc) rc = prepare_dirs(u);
    if (!rc) rc = submit_arrays(u);
    if (!rc) say_waiting(u, waiting, blocked);
    return rc;
}

int cl_slurm_submit(const cl_slurm_submission *s, cl_error *err)
{
    submission u = {.dbpath = s->db_path, .dry = s->dry, .failed = s->failed, .out = s->out};
    cl_error_clear(&u.err);
    int rc = submit(&u, s->targets, s->ntargets, &s->flags);
    if (rc) *err = u.err;
    submission_free(&u);
    return rc ? (rc < 0 ? rc : CL_EINPUT) : 0;
}

int cl_slurm_jobs_given(const char *db_path, const char *sweep, int collect, cl_job_list *l,
                        cl_error *err)
{
    cl_db db;
    int rc = collect ? cl_collect_inbox(db_path, stderr, err) : 0;
    if (rc || (rc = cl_db_open(&db, db_path, 1, 0, err)) != 0) return rc;
    rc = cl_jobs_on_slurm(&db, sweep, l, err);
    cl_db_close(&db);
    return rc;
}

int cl_slurm_cancel(const char *db_path, const char *sweep, char (**ids)[64], size_t *n,
                    cl_error *err)
{
    cl_job_list l;
    *ids = NULL;
    *n = 0;
    int rc = cl_slurm_jobs_given(db_path, sweep, 0, &l, err);
    if (rc) return rc;
    *n = cl_slurm_arrays(&l, 1, ids);
    cl_job_list_free(&l);
    if (*n == 0) return 0;
    char **argv = calloc(*n + 4, sizeof *argv);
    if (!argv) return cl_fail(err, CL_ENOMEM, "out of memory");
    argv[0] = "scancel";
    argv[1] = "--signal=TERM"; /* the batch shell is the task (exec): it checkpoints */
    argv[2] = "--batch";
    for (size_t k = 0; k < *n; k++) argv[3 + k] = (*ids)[k];
    int status;
    rc = cl_slurm_capture(argv, NULL, &status, err);
    if (!rc && status == 0) {
        /* then end the pending ones too */
        argv[1] = "--state=PENDING";
        argv[2] = "--quiet";
        cl_error e2;
        cl_slurm_capture(argv, NULL, &status, &e2);
    } else if (!rc) rc = cl_fail(err, CL_EIO, "scancel failed (exit %d)", status);
    free(argv);
    return rc;
}
