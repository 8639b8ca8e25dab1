/* colony slurm submit | status | cancel | task: sweeps as Slurm job arrays
 * (src/runner/slurm.h says how the work is split between the submit host and
 * the array tasks). */
#include "commands.h"
#include "../core/threads.h"
#include "../io/db.h"
#include "../io/fsutil.h"
#include "../io/jobs.h"
#include "../io/sweep.h"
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

static void usage_submit(FILE *f)
{
    fprintf(f, "usage: colony slurm submit [SWEEP ...] [--db DB] [--max-running N] [--chunk K] [--time T] [--partition P]\n"
               "                           [--account A] [--qos Q] [--mem M] [--cpus-per-task C] [--signal-seconds S]\n"
               "                           [--sbatch-arg ARG ...] [--failed] [--dry-run]\n\n"
               "Hands a sweep's unfinished jobs to Slurm as job arrays. SWEEP is a sweep file (submitted to the database\n"
               "first, as colony submit does; its slurm: section gives defaults) or the name of a sweep in the database;\n"
               "none: every sweep. Only jobs never given to Slurm are submitted; --failed instead resubmits the jobs\n"
               "Slurm no longer runs that did not finish (failed, timed out, cancelled, interrupted, lost). Each array\n"
               "has at most MaxArraySize tasks (scontrol show config), K jobs per task (--chunk), at most N running\n"
               "at once (--max-running: %%N); tasks get SIGTERM S seconds (default 120) before their time limit and\n"
               "checkpoint; --requeue lets Slurm requeue them after a node failure. --dry-run prints the batch script.\n"
               "The database stays here: tasks write outcome files that colony collect (and status, query,\n"
               "aggregate) imports.\n\nexample:\n  colony slurm submit jobs/demo.yaml --time 1:00:00 --max-running 20 --chunk 2\n");
}

static volatile sig_atomic_t stop_requested;
static void on_signal(int sig) { (void)sig; stop_requested = 1; }

static int is_file(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0 && S_ISREG(st.st_mode);
}

/* words only: no spaces or shell characters, so the script quotes nothing */
static int safe(const char *s, const char *what)
{
    for (const char *c = s; *c; c++)
        if (*c <= ' ' || strchr("'\"`$\\;&|<>(){}*?!#~", *c)) { fprintf(stderr, "colony slurm submit: %s '%s' has a space or shell character\n", what, s); return 0; }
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
        rc = cl_fail_at(err, CL_EIO, script_path, 0, 0, "sbatch refused the array (exit %d)%s%s", status, out[0] ? ": " : "", out);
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
    char (*ids)[64];
    size_t n = arrays(l, 1, &ids);
    const char **p = calloc(n ? n : 1, sizeof *p);
    for (size_t k = 0; p && k < n; k++) p[k] = ids[k];
    rc = p ? cl_slurm_query(p, n, acct, st, err) : cl_fail(err, CL_ENOMEM, "out of memory");
    free(p);
    free(ids);
    return rc;
}

/* what a job given to Slurm is now: pending, running, completed, failed, timed out, cancelled, interrupted, lost */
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
        if (strcmp(s, "COMPLETED")) { *reason = s; return "failed"; }
    }
    if (!strcmp(j->status, "failed")) { *reason = j->error; return "failed"; }
    if (!strcmp(j->status, "interrupted")) { *reason = j->error; return "interrupted"; }
    *reason = t ? "the task ended without an outcome file" : "unknown to Slurm and no outcome file";
    return "lost";
}

static int open_db(cl_db *db, const char *path, int create)
{
    cl_error err;
    if (cl_db_open(db, path, 0, create, &err)) { cli_report(&err); return 1; }
    return 0;
}

static int slurm_submit(int argc, char **argv)
{
    cl_slurm_submit_opts o;
    memset(&o, 0, sizeof o);
    cl_sweep_slurm cli;
    memset(&cli, 0, sizeof cli);
    const char *dbflag = NULL, *targets[256];
    int ntargets = 0, dry = 0, failed = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
#define STR(flag, field) else if (!strcmp(a, flag) && v) { if (!safe(v, flag) || strlen(v) >= sizeof cli.field) return 2; snprintf(cli.field, sizeof cli.field, "%s", v); i++; }
#define NUM(flag, field) else if (!strcmp(a, flag) && v) { cli.field = atoi(v); if (cli.field < 1) { fprintf(stderr, "colony slurm submit: %s takes a whole number >= 1\n", flag); return 2; } i++; }
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) { usage_submit(stdout); return 0; }
        else if (!strcmp(a, "--db") && v) dbflag = argv[++i];
        STR("--time", time) STR("--partition", partition) STR("--account", account) STR("--qos", qos) STR("--mem", mem)
        NUM("--max-running", max_running) NUM("--chunk", chunk) NUM("--cpus-per-task", cpus_per_task) NUM("--signal-seconds", signal_seconds)
        else if (!strcmp(a, "--sbatch-arg") && v) {
            if (!safe(v, "--sbatch-arg") || strncmp(v, "--", 2) || cli.nargs == CL_SLURM_MAX_ARGS || strlen(v) >= sizeof cli.args[0]) { fprintf(stderr, "colony slurm submit: --sbatch-arg takes one option such as --constraint=avx2\n"); return 2; }
            snprintf(cli.args[cli.nargs++], sizeof cli.args[0], "%s", v);
            i++;
        }
        else if (!strcmp(a, "--dry-run")) dry = 1;
        else if (!strcmp(a, "--failed")) failed = 1;
        else if (a[0] != '-' && ntargets < 256) targets[ntargets++] = a;
        else { fprintf(stderr, "colony slurm submit: unexpected argument '%s' (see colony slurm submit --help)\n", a); return 2; }
#undef STR
#undef NUM
    }
    const char *dbpath = cl_db_default_path(dbflag);
    cl_db db;
    cl_error err;
    cl_error_clear(&err);
    int any_file = 0;
    for (int t = 0; t < ntargets; t++) any_file |= is_file(targets[t]);
    /* a dry run writes nothing: a new sweep is expanded into a database in memory */
    struct stat dbst;
    int scratch = dry && stat(dbpath, &dbst) != 0;
    if (open_db(&db, scratch ? ":memory:" : dbpath, any_file || scratch)) return 1;
    /* sweep files: submit their jobs to the database, take their slurm: defaults */
    const char *names[256];
    char namebuf[256][128];
    for (int t = 0; t < ntargets; t++) {
        if (!is_file(targets[t])) { names[t] = targets[t]; continue; }
        cl_sweep sw;
        if (cl_sweep_load(&sw, targets[t], &err)) { cli_report(&err); cl_db_close(&db); return 1; }
        char runs[PATH_MAX];
        cl_runs_dir(dbpath, runs, sizeof runs);
        cl_submit_counts c;
        if ((!dry || scratch) && cl_submit(&db, &sw, runs, 0, 0, &c, &err)) { cli_report(&err); cl_sweep_free(&sw); cl_db_close(&db); return 1; }
        if (!dry) printf("%s: added %zu jobs, %zu already existed\n", sw.name, c.added, c.existing);
        if (t == 0 || !o.s.time[0]) o.s = sw.slurm;
        snprintf(namebuf[t], sizeof namebuf[t], "%s", sw.name);
        names[t] = namebuf[t];
        cl_sweep_free(&sw);
    }
    /* the command line overrides the sweep file */
#define OVR(f) if (cli.f[0]) snprintf(o.s.f, sizeof o.s.f, "%s", cli.f);
    OVR(time) OVR(partition) OVR(account) OVR(qos) OVR(mem)
#undef OVR
    if (cli.max_running) o.s.max_running = cli.max_running;
    if (cli.chunk) o.s.chunk = cli.chunk;
    if (cli.cpus_per_task) o.s.cpus_per_task = cli.cpus_per_task;
    if (cli.signal_seconds) o.s.signal_seconds = cli.signal_seconds;
    for (int k = 0; k < cli.nargs && o.s.nargs < CL_SLURM_MAX_ARGS; k++) snprintf(o.s.args[o.s.nargs++], sizeof o.s.args[0], "%s", cli.args[k]);
    int K = o.s.chunk > 0 ? o.s.chunk : 1;
    char self[PATH_MAX];
    ssize_t sl = readlink("/proc/self/exe", self, sizeof self - 1);
    if (sl <= 0) { fprintf(stderr, "colony slurm submit: cannot find this program's path\n"); cl_db_close(&db); return 1; }
    self[sl] = 0;
    o.colony = self;
    o.db_path = dbpath;
    if (!dry && cli_collect(dbpath, 0) < 0) { cl_db_close(&db); return 1; }
    cl_job_list l;
    if (cl_jobs_unfinished(&db, names, ntargets, 1, &l, &err)) { cli_report(&err); cl_db_close(&db); return 1; }
    long maxarr = 1001;
    int acct = 0;
    int saved = -1;
    if (dry) { fflush(stderr); saved = dup(2); int nul = open("/dev/null", O_WRONLY); if (nul >= 0) { dup2(nul, 2); close(nul); } } /* a dry run needs no cluster */
    int have_slurm = cl_slurm_config(&maxarr, &acct, &err) == 0;
    if (saved >= 0) { dup2(saved, 2); close(saved); }
    if (dry && !have_slurm) printf("# (no Slurm cluster reachable: assuming MaxArraySize = %ld)\n", maxarr);
    if (!have_slurm && !dry) { cli_report(&err); cl_job_list_free(&l); cl_db_close(&db); return 1; }
    cl_slurm_states st = {0};
    if (failed && have_slurm && query_slurm(&l, &st, &err)) { cli_report(&err); cl_job_list_free(&l); cl_db_close(&db); return 1; }
    /* the jobs to hand over, kept in sweep order */
    size_t *pick = malloc((l.n ? l.n : 1) * sizeof *pick), npick = 0, given = 0, live = 0;
    for (size_t k = 0; pick && k < l.n; k++) {
        const cl_job_row *j = &l.v[k];
        if (!failed) {
            if (j->slurm_job[0]) { given++; continue; }
        } else {
            if (!j->slurm_job[0]) continue;
            const cl_slurm_task_state *t = cl_slurm_find(&st, j->slurm_job);
            if (t && cl_slurm_state_live(t->state)) { live++; continue; }
        }
        pick[npick++] = k;
    }
    cl_slurm_states_free(&st);
    if (given) printf("%zu unfinished jobs were given to Slurm already (colony slurm status; --failed resubmits those that ended)\n", given);
    if (live) printf("%zu jobs are still pending or running on Slurm: left alone\n", live);
    if (npick == 0) { printf("nothing to submit\n"); free(pick); cl_job_list_free(&l); cl_db_close(&db); return 0; }
    char runs[PATH_MAX], sdir[PATH_MAX + 16], logdir[PATH_MAX + 32];
    cl_runs_dir(dbpath, runs, sizeof runs);
    snprintf(sdir, sizeof sdir, "%s/slurm", runs);
    snprintf(logdir, sizeof logdir, "%s/logs", sdir);
    if (!safe(runs, "the runs directory") || !safe(self, "the colony path")) { free(pick); cl_job_list_free(&l); cl_db_close(&db); return 1; }
    if (!dry && (cl_mkdir_p(logdir, &err))) { cli_report(&err); free(pick); cl_job_list_free(&l); cl_db_close(&db); return 1; }
    if (!dry)
        for (size_t k = 0; k < npick; k++)
            if (cl_slurm_prepare_job(&l.v[pick[k]], &err)) { cli_report(&err); free(pick); cl_job_list_free(&l); cl_db_close(&db); return 1; }
    if (!dry) sync(); /* the run directories are on disk before any task reads them */
    int rc = 0;
    size_t per_array = (size_t)maxarr * (size_t)K, first = 0;
    char stamp[32];
    time_t now = time(NULL);
    strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%S", gmtime(&now));
    int narray = 0;
    int64_t *ids = malloc(npick * sizeof *ids);
    char (*tasks)[64] = malloc(npick * sizeof *tasks);
    const char **tp = malloc(npick * sizeof *tp);
    size_t nrec = 0;
    while (first < npick && !rc && ids && tasks && tp) {
        /* one array per sweep and per MaxArraySize tasks */
        const char *sweep = l.v[pick[first]].sweep;
        size_t end = first;
        while (end < npick && end - first < per_array && !strcmp(l.v[pick[end]].sweep, sweep)) end++;
        size_t njobs = end - first, ntasks = (njobs + (size_t)K - 1) / (size_t)K;
        char list[PATH_MAX + 200], script[PATH_MAX + 200];
        snprintf(list, sizeof list, "%s/%s-%s-%d-%ld.list", sdir, sweep, stamp, narray, (long)getpid());
        snprintf(script, sizeof script, "%s/%s-%s-%d-%ld.sh", sdir, sweep, stamp, narray, (long)getpid());
        char *text = cl_slurm_script(&o, sweep, list, logdir, ntasks);
        if (!text) { rc = cl_fail(&err, CL_ENOMEM, "out of memory"); break; }
        if (dry) {
            printf("# %s: %zu jobs in %zu array tasks (%d per task); the script would be %s\n%s", sweep, njobs, ntasks, K, script, text);
            free(text);
            first = end;
            narray++;
            continue;
        }
        FILE *lf = fopen(list, "w"), *sf = fopen(script, "w");
        if (!lf || !sf) { if (lf) fclose(lf); if (sf) fclose(sf); free(text); rc = cl_fail_at(&err, CL_EIO, list, 0, 0, "cannot write the task list or script: %s", strerror(errno)); break; }
        for (size_t t = 0; t < ntasks; t++) {
            for (size_t k = first + t * (size_t)K; k < end && k < first + (t + 1) * (size_t)K; k++) fprintf(lf, "%s%s", k == first + t * (size_t)K ? "" : "\t", l.v[pick[k]].dir);
            fputc('\n', lf);
        }
        fputs(text, sf);
        free(text);
        int bad = fclose(lf) != 0;
        bad |= fclose(sf) != 0;
        if (bad) { rc = cl_fail_at(&err, CL_EIO, list, 0, 0, "cannot write the task list or script"); break; }
        sync();
        char id[64];
        if ((rc = sbatch(script, id, sizeof id, &err)) != 0) break;
        size_t rec0 = nrec;
        for (size_t k = first; k < end; k++) {
            ids[nrec] = l.v[pick[k]].id;
            snprintf(tasks[nrec], sizeof tasks[nrec], "%s_%zu", id, (k - first) / (size_t)K);
            tp[nrec] = tasks[nrec];
            nrec++;
        }
        if ((rc = cl_jobs_set_slurm(&db, ids + rec0, tp + rec0, nrec - rec0, &err)) != 0) {
            char *cancel[] = {"scancel", id, NULL};
            int s;
            cl_error e2;
            cl_slurm_capture(cancel, NULL, &s, &e2);
            fprintf(stderr, "colony slurm submit: could not record array %s in the database, so it was cancelled\n", id);
            break;
        }
        printf("%s: submitted %zu jobs as array %s (%zu tasks%s%s)\n", sweep, njobs, id, ntasks, K > 1 ? ", chunked" : "", o.s.max_running ? ", throttled" : "");
        first = end;
        narray++;
    }
    if (rc) cli_report(&err);
    free(ids);
    free(tasks);
    free(tp);
    free(pick);
    cl_job_list_free(&l);
    cl_db_close(&db);
    return rc ? 1 : 0;
}

static int slurm_status(int argc, char **argv)
{
    const char *dbflag = NULL, *sweep = NULL;
    int all = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            printf("usage: colony slurm status [SWEEP] [--db DB] [--all]\n\n"
                   "Collects outcomes, then shows each job given to Slurm as pending, running, completed, failed, timed\n"
                   "out, cancelled, interrupted or lost, with the reason Slurm gives, counted per sweep (--all lists every\n"
                   "job). Slurm's state comes from sacct where accounting is configured, else from scontrol.\n");
            return 0;
        } else if (!strcmp(argv[i], "--db") && i + 1 < argc) dbflag = argv[++i];
        else if (!strcmp(argv[i], "--all")) all = 1;
        else if (argv[i][0] != '-' && !sweep) sweep = argv[i];
        else { fprintf(stderr, "colony slurm status: unexpected argument '%s'\n", argv[i]); return 2; }
    }
    const char *dbpath = cl_db_default_path(dbflag);
    cl_db db;
    cl_error err;
    cl_error_clear(&err);
    if (open_db(&db, dbpath, 0)) return 1;
    if (cli_collect(dbpath, 0) < 0) { cl_db_close(&db); return 1; }
    cl_job_list l;
    if (cl_jobs_on_slurm(&db, sweep, &l, &err)) { cli_report(&err); cl_db_close(&db); return 1; }
    cl_db_close(&db);
    cl_slurm_states st = {0};
    if (query_slurm(&l, &st, &err)) { cli_report(&err); cl_job_list_free(&l); return 1; }
    static const char *const STATES[] = {"pending", "running", "completed", "failed", "timed out", "cancelled", "interrupted", "lost"};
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
    if (l.n == 0) printf("(no jobs given to Slurm%s%s)\n", sweep ? " in sweep " : "", sweep ? sweep : "");
    int shown = 0;
    for (size_t k = 0; k < l.n; k++) {
        const char *why, *s = job_state(&l.v[k], &st, &why);
        if (!all && (!strcmp(s, "completed") || shown >= 20)) continue;
        if (!shown++) printf("\n%-16s %-12s %-14s %-11s %s\n", "job", "sweep", "slurm task", "state", "reason");
        printf("%-16.16s %-12s %-14s %-11s %s\n", l.v[k].key, l.v[k].sweep, l.v[k].slurm_job, s, why);
    }
    printf("\n(Slurm's state from %s)\n", st.source ? st.source : "scontrol");
    cl_slurm_states_free(&st);
    cl_job_list_free(&l);
    return 0;
}

static int slurm_cancel(int argc, char **argv)
{
    const char *dbflag = NULL, *sweep = NULL;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            printf("usage: colony slurm cancel [SWEEP] [--db DB]\n\nCancels (scancel) the Slurm arrays that hold unfinished jobs of the sweep (or of every sweep).\n"
                   "Running tasks get SIGTERM and checkpoint; colony slurm submit --failed resumes them later.\n");
            return 0;
        } else if (!strcmp(argv[i], "--db") && i + 1 < argc) dbflag = argv[++i];
        else if (argv[i][0] != '-' && !sweep) sweep = argv[i];
        else { fprintf(stderr, "colony slurm cancel: unexpected argument '%s'\n", argv[i]); return 2; }
    }
    const char *dbpath = cl_db_default_path(dbflag);
    cl_db db;
    cl_error err;
    cl_error_clear(&err);
    if (open_db(&db, dbpath, 0)) return 1;
    cl_job_list l;
    int rc = cl_jobs_on_slurm(&db, sweep, &l, &err);
    cl_db_close(&db);
    if (rc) { cli_report(&err); return 1; }
    char (*ids)[64];
    size_t n = arrays(&l, 1, &ids);
    cl_job_list_free(&l);
    if (n == 0) { printf("nothing to cancel\n"); free(ids); return 0; }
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
    } else if (!rc) { fprintf(stderr, "colony slurm cancel: scancel failed (exit %d)\n", status); rc = 1; }
    else cli_report(&err);
    free(argv2);
    free(ids);
    return rc ? 1 : 0;
}

static int slurm_task(int argc, char **argv)
{
    const char *list = NULL;
    long index = -1;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            printf("usage: colony slurm task --list FILE --index I\n\nWhat an array task's batch script runs (internal): the jobs on line I + 1 of the task list, each\n"
                   "in its run directory, without the database. SIGTERM: checkpoint and stop.\n");
            return 0;
        } else if (!strcmp(argv[i], "--list") && i + 1 < argc) list = argv[++i];
        else if (!strcmp(argv[i], "--index") && i + 1 < argc) {
            char *end;
            index = strtol(argv[++i], &end, 10);
            if (*end || index < 0) index = -2;
        } else { fprintf(stderr, "colony slurm task: unexpected argument '%s'\n", argv[i]); return 2; }
    }
    if (!list || index < 0) { fprintf(stderr, "colony slurm task: needs --list FILE and --index I (a whole number)\n"); return 2; }
    int threads = 1; /* the batch script exports COLONY_THREADS from the task's --cpus-per-task */
    cl_error terr;
    if (cl_threads_default(&threads, &terr)) { cli_report(&terr); return 2; }
    cl_threads_use(threads);
    cli_on_stop_signals(on_signal);
    cl_task_counts n;
    cl_error err;
    cl_error_clear(&err);
    if (cl_slurm_task(list, index, &stop_requested, &n, &err)) { cli_report(&err); return 1; }
    fprintf(stderr, "colony slurm task: %zu done, %zu failed, %zu interrupted, %zu left alone\n", n.done, n.failed, n.interrupted, n.skipped);
    return n.failed ? 1 : n.interrupted ? 3 : 0;
}

int cmd_slurm(int argc, char **argv)
{
    if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
        FILE *f = argc < 2 ? stderr : stdout;
        fprintf(f, "usage: colony slurm submit|status|cancel [options]   (colony slurm COMMAND --help)\n\n"
                   "  submit   hand a sweep's unfinished jobs to Slurm as job arrays\n"
                   "  status   each job's Slurm state beside the database's, with Slurm's reason\n"
                   "  cancel   scancel a sweep's arrays (running tasks checkpoint)\n"
                   "  task     (internal) what an array task runs\n");
        return argc < 2 ? 2 : 0;
    }
    if (!strcmp(argv[1], "submit")) return slurm_submit(argc - 1, argv + 1);
    if (!strcmp(argv[1], "status")) return slurm_status(argc - 1, argv + 1);
    if (!strcmp(argv[1], "cancel")) return slurm_cancel(argc - 1, argv + 1);
    if (!strcmp(argv[1], "task")) return slurm_task(argc - 1, argv + 1);
    fprintf(stderr, "colony slurm: unknown command '%s' (submit, status, cancel)\n", argv[1]);
    return 2;
}
