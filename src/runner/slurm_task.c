/* The array task's side of running on Slurm: no database, only the job's
 * run directory (see slurm.h). */
#include "slurm.h"
#include "../base/rundir.h"
#include "../base/workfile.h"
#include "../base/fsutil.h"
#include "../base/names.h"
#include "../base/runpath.h"
#include "../jobdb/outcome.h"
#include "../results/result_h5.h"
#include "../results/result_read.h"
#include "../input/scene_yaml.h"
#include "../base/strbuf.h"
#include "run_scene.h"
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

typedef struct {
    const char *dir; /* the job's run directory, held: the path that reaches it */
    const cl_rundir *rd; /* the held directory (its name for messages: rd->shown) */
    char key[65], sweep[128];
    long ckpt_steps;
    double ckpt_seconds;
    char cur_sha[65], prev_sha[65]; /* checksums of checkpoint.h5 and checkpoint.h5.prev */
    double wall_before;
    int lock_fd;
    char me[256]; /* host pid slurm-task */
} task_job;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static char *slurp(const char *path, cl_error *err)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        cl_fail_at(err, CL_EIO, path, 0, 0, "cannot open: %s", strerror(errno));
        return NULL;
    }
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = n >= 0 ? malloc((size_t)n + 1) : NULL;
    if (!s || fread(s, 1, (size_t)n, f) != (size_t)n) {
        free(s);
        fclose(f);
        cl_fail_at(err, CL_EIO, path, 0, 0, "cannot read");
        return NULL;
    }
    s[n] = 0;
    fclose(f);
    return s;
}

/* dir/name (caller frees; NULL out of memory) */
static char *job_file(const task_job *t, const char *name)
{
    return cl_strdupf("%s/%s", t->dir, name);
}

static const char *slurm_task_id(char *buf, size_t size)
{
    const char *a = getenv("SLURM_ARRAY_JOB_ID"), *i = getenv("SLURM_ARRAY_TASK_ID"),
               *j = getenv("SLURM_JOB_ID");
    if (a && i) snprintf(buf, size, "%s_%s", a, i);
    else snprintf(buf, size, "%s", j && j[0] ? j : "-");
    return buf;
}

static int read_task(task_job *t, cl_error *err)
{
    char *path = job_file(t, "task.txt");
    char *s = path ? slurp(path, err) : NULL;
    if (!path) return cl_fail(err, CL_ENOMEM, "out of memory");
    if (!s) {
        free(path);
        return err->code;
    }
    int ok = sscanf(s, "colony-task 1\nkey %64s\nsweep %127s\nckpt_steps %ld\nckpt_seconds %lf",
                    t->key, t->sweep, &t->ckpt_steps, &t->ckpt_seconds) == 4 &&
             strlen(t->key) == 64 && strspn(t->key, "0123456789abcdef") == 64 &&
             cl_name_ok(t->sweep);
    free(s);
    int rc = ok ? 0
                : cl_fail_at(err, CL_EINPUT, path, 1, 1,
                             "not a colony task file (expected colony-task 1, key of 64 hex "
                             "digits, sweep name, ckpt_steps, ckpt_seconds)");
    free(path);
    if (rc) return rc;
    /* the checkpoint checksums this task's earlier incarnations recorded */
    if (!(path = job_file(t, "checkpoint.sums"))) return cl_fail(err, CL_ENOMEM, "out of memory");
    FILE *f = fopen(path, "r");
    free(path);
    if (f) {
        if (fscanf(f, "current %64s\nprevious %64s\nwall %lf", t->cur_sha, t->prev_sha,
                   &t->wall_before) != 3)
            t->cur_sha[0] = t->prev_sha[0] = 0, t->wall_before = 0;
        if (!strcmp(t->prev_sha, "-")) t->prev_sha[0] = 0;
        fclose(f);
    }
    return 0;
}

/* ---- the lock: <dir>/lock holds "host pid slurm-task"; its mtime is the heartbeat ---- */

static double lease_s(void)
{
    const char *e = getenv("COLONY_LEASE_S");
    return e && atof(e) > 0 ? atof(e) : 60.0;
}

/* take_lock at path: 0 taken, 1 held by a live task */
static int try_lock(task_job *t, const char *path, char *holder, size_t hsize, cl_error *err)
{
    for (int attempt = 0; attempt < 3; attempt++) {
        int fd = open(path, O_WRONLY | O_CREAT | O_EXCL, 0644);
        if (fd >= 0) {
            size_t n = strlen(t->me);
            if (write(fd, t->me, n) != (ssize_t)n || write(fd, "\n", 1) != 1) {
                close(fd);
                unlink(path);
                return cl_fail_at(err, CL_EIO, path, 0, 0, "cannot write the lock");
            }
            fsync(fd);
            t->lock_fd = fd;
            return 0;
        }
        if (errno != EEXIST)
            return cl_fail_at(err, CL_EIO, path, 0, 0, "cannot create the lock: %s",
                              strerror(errno));
        char host[128] = "", task[64] = "", myhost[128] = "", mytask[64] = "";
        long pid = 0, mypid = 0;
        struct stat st;
        FILE *f = fopen(path, "r");
        if (f) {
            if (fscanf(f, "%127s %ld %63s", host, &pid, task) != 3) host[0] = 0;
            fclose(f);
        }
        if (stat(path, &st) != 0) continue; /* gone meanwhile: try again */
        sscanf(t->me, "%127s %ld %63s", myhost, &mypid, mytask);
        double age = now_s() - ((double)st.st_mtim.tv_sec + 1e-9 * (double)st.st_mtim.tv_nsec);
        int stale = !host[0] && age > 5; /* unreadable and not being written */
        stale |=
            strcmp(task, "-") && !strcmp(task, mytask); /* this very Slurm task, before a requeue */
        stale |= !strcmp(host, myhost) && pid > 0 && kill((pid_t)pid, 0) != 0 &&
                 errno == ESRCH; /* its process is gone */
        stale |= age > lease_s(); /* no heartbeat for a lease */
        if (!stale) {
            snprintf(holder, hsize, "%s pid %ld (Slurm task %s), heartbeat %.0f s ago", host, pid,
                     task, age);
            return 1;
        }
        unlink(path);
    }
    return cl_fail_at(err, CL_EIO, path, 0, 0, "cannot take the lock (it keeps reappearing)");
}

/* 0: taken; 1: a live task holds it */
static int take_lock(task_job *t, char *holder, size_t hsize, cl_error *err)
{
    char *path = job_file(t, "lock");
    int rc =
        path ? try_lock(t, path, holder, hsize, err) : cl_fail(err, CL_ENOMEM, "out of memory");
    free(path);
    return rc;
}

static void drop_lock(task_job *t)
{
    if (t->lock_fd <= 0) return;
    char *path = job_file(t, "lock");
    if (path) unlink(path);
    free(path);
    close(t->lock_fd);
    t->lock_fd = -1;
}

static int on_heartbeat(void *ctx, const cl_run_progress *p, cl_error *err)
{
    (void)p;
    task_job *t = ctx;
    if (futimens(t->lock_fd, NULL) != 0)
        return cl_fail(err, CL_EIO, "cannot renew the lock's heartbeat in %s: %s", t->rd->shown,
                       strerror(errno));
    return 0;
}

static int write_sums(const task_job *t, const char *path, double wall, cl_error *err)
{
    char *text = cl_strdupf("current %s\nprevious %s\nwall %.17g\n", t->cur_sha,
                            t->prev_sha[0] ? t->prev_sha : "-", wall);
    int rc = text ? cl_write_file_whole(path, text, strlen(text), 1, err)
                  : cl_fail(err, CL_ENOMEM, "out of memory");
    free(text);
    return rc;
}

static int on_checkpoint(void *ctx, const char *path, const char *sha, const cl_run_progress *p,
                         cl_error *err)
{
    (void)path;
    task_job *t = ctx;
    snprintf(t->prev_sha, sizeof t->prev_sha, "%s", t->cur_sha);
    snprintf(t->cur_sha, sizeof t->cur_sha, "%s", sha);
    char *fin = job_file(t, "checkpoint.sums");
    int rc = fin ? on_heartbeat(ctx, p, err) : cl_fail(err, CL_ENOMEM, "out of memory");
    if (!rc) rc = write_sums(t, fin, t->wall_before + p->attempt_s, err);
    free(fin);
    /* tests: COLONY_FAULT=ckpt-sleep=MS makes a job last long enough for Slurm's time-limit signal
     */
    const char *fe = getenv("COLONY_FAULT"), *q = fe ? strstr(fe, "ckpt-sleep=") : NULL;
    if (!rc && q) {
        struct timespec ts = {atoi(q + 11) / 1000, (long)(atoi(q + 11) % 1000) * 1000000L};
        nanosleep(&ts, NULL); /* a signal ends it early */
    }
    return rc;
}

/* the newest checkpoint whose checksum was recorded into *out (caller
 * frees; NULL: start afresh), and in why what was passed over */
static int choose_checkpoint(const task_job *t, char **out, cl_strbuf *why)
{
    *out = NULL;
    char *cur = job_file(t, "checkpoint.h5"), *prev = cur ? cl_strdupf("%s.prev", cur) : NULL;
    if (!prev) {
        free(cur);
        return -1;
    }
    const char *files[2] = {cur, prev};
    for (int k = 0; k < 2 && !*out; k++) {
        char sha[65];
        cl_error e;
        if (access(files[k], F_OK) != 0) continue;
        if (cl_file_sha256(files[k], sha, &e) != 0) continue;
        if ((t->cur_sha[0] && !strcmp(sha, t->cur_sha)) ||
            (t->prev_sha[0] && !strcmp(sha, t->prev_sha))) {
            if (k == 1 && rename(prev, cur) != 0) continue;
            *out = cur;
            cur = NULL;
            if (k == 1) {
                cl_strbuf_reset(why);
                cl_strbuf_add(why,
                              "checkpoint.h5 fails its checksum: resumed from checkpoint.h5.prev");
            }
            break;
        }
        cl_strbuf_addf(why, "%s fails its checksum; ", files[k] + strlen(t->dir) + 1);
    }
    free(cur);
    free(prev);
    return cl_strbuf_str(why) ? 0 : -1;
}

static int add_slices(cl_outcome *o, const char *result, cl_error *err)
{
    return cl_result_slice_rows(result, cl_outcome_add_slice_row, o, err);
}

/* whether the job's outcome file says it is done already */
static int done_already(const task_job *t)
{
    char *opath = job_file(t, CL_OUTCOME_FILE);
    cl_outcome o;
    cl_error e;
    cl_error_clear(&e);
    int done = 0;
    if (opath && access(opath, F_OK) == 0 && cl_outcome_read(opath, &o, &e) == 0) {
        done = !strcmp(o.status, "done") && !strcmp(o.key, t->key);
        cl_outcome_free(&o);
    }
    free(opath);
    return done;
}

/* the job's scene.json, decoded into sc */
static int read_scene(const task_job *t, cl_scene *sc, cl_error *e)
{
    char *spath = job_file(t, "scene.json");
    if (!spath) return cl_fail(e, CL_ENOMEM, "out of memory");
    char *text = slurp(spath, e);
    int rc = text ? 0 : e->code;
    if (!rc) {
        cl_ydoc doc;
        rc = cl_ydoc_load_string(&doc, text, spath, e);
        if (!rc) {
            rc = cl_scene_decode(sc, &doc, e);
            cl_ydoc_free(&doc);
        }
    }
    free(text);
    free(spath);
    return rc;
}

/* the scene from its newest good checkpoint (or the start), checkpointing as the sweep asks */
static int run_from_checkpoint(task_job *t, cl_scene *sc, volatile sig_atomic_t *stop,
                               cl_run_summary *sum, cl_error *e)
{
    char *ckpt = job_file(t, "checkpoint.h5"), *from = NULL;
    cl_strbuf why = {0};
    int rc =
        ckpt && !choose_checkpoint(t, &from, &why) ? 0 : cl_fail(e, CL_ENOMEM, "out of memory");
    const char *w = cl_strbuf_str(&why);
    if (!rc && w && w[0])
        fprintf(stderr, "colony slurm task: job %.16s: %s%s\n", t->key, w,
                from ? "" : "starting from the beginning");
    if (!rc) {
        fprintf(stderr, "colony slurm task: job %.16s of %s%s\n", t->key, t->sweep,
                from ? " (resuming)" : "");
        cl_run_opts ro = {
            .out_dir = t->dir,
            .checkpoint = ckpt,
            .ckpt_every_steps = t->ckpt_steps,
            .ckpt_every_seconds = t->ckpt_seconds,
            .resume = from != NULL,
            .key = t->key,
            .stop = stop,
            .heartbeat_s = lease_s() / 4,
            .on_checkpoint = on_checkpoint,
            .on_heartbeat = on_heartbeat,
            .ctx = t,
        };
        rc = cl_run_scene(sc, &ro, sum, e);
    }
    cl_strbuf_free(&why);
    free(ckpt);
    free(from);
    return rc;
}

/* the outcome of a finished run: its summary and slice rows */
static int record_done(cl_outcome *o, const cl_run_summary *sum, cl_error *e)
{
    snprintf(o->status, sizeof o->status, "done");
    snprintf(o->digest, sizeof o->digest, "%s", sum->digest);
    o->frames = sum->frames;
    o->k_g = sum->k_g;
    o->rho_rate = sum->rho_rate;
    o->gamma = sum->gamma;
    o->density_strain = sum->density_strain;
    o->k_g_paper = sum->k_g_paper;
    o->k_g_euler_lotka = sum->k_g_euler_lotka;
    o->rho_rate_bulk = sum->rho_rate_bulk;
    o->rho_rate_paper = sum->rho_rate_paper;
    o->rho_rate_flux = sum->rho_rate_flux;
    o->stability = sum->guard.stability;
    o->max_overlap = sum->guard.overlap;
    o->dt_min = sum->guard.dt_lo;
    o->dt_max = sum->guard.dt_hi;
    o->rejected = sum->guard.rejected;
    o->cell_steps = sum->cell_steps;
    o->attempt_s = sum->attempt_s;
    o->peak_memory_mib = sum->peak_memory_mib;
    o->defect_check_failed = sum->frames > 0 ? sum->defect_check_failed : NAN;
    int rc = add_slices(o, sum->result, e);
    if (rc) {
        cl_outcome_free(o);
        memset(o->digest, 0, sizeof o->digest);
    }
    return rc;
}

/* tell the submit host's collection which directory has news:
 * <runs>/slurm/inbox/<run dir's name> */
static void notify_inbox(const char *dir)
{
    char *copy = strdup(dir), *base = copy ? strrchr(copy, '/') : NULL, *inbox = NULL, *mark = NULL;
    if (base) {
        *base++ = 0;
        inbox = cl_strdupf("%s/slurm/inbox", copy);
        cl_error e2;
        if (inbox && cl_mkdir_p(inbox, &e2) == 0 && (mark = cl_strdupf("%s/%s", inbox, base))) {
            int fd = open(mark, O_WRONLY | O_CREAT, 0644);
            if (fd >= 0) close(fd);
        }
    }
    free(mark);
    free(inbox);
    free(copy);
}

/* runs the locked job and writes its outcome file */
static int run_locked(task_job *t, const char *host, const char *tid, volatile sig_atomic_t *stop,
                      char *status, size_t ssize, cl_error *err)
{
    cl_outcome o;
    cl_error e;
    cl_error_clear(&e);
    cl_outcome_init(&o);
    snprintf(o.key, sizeof o.key, "%s", t->key);
    snprintf(o.host, sizeof o.host, "%s", host);
    snprintf(o.slurm_job, sizeof o.slurm_job, "%s", tid);
    o.started = now_s();
    cl_scene sc;
    cl_run_summary sum;
    memset(&sum, 0, sizeof sum);
    int jrc = read_scene(t, &sc, &e);
    if (!jrc) {
        jrc = run_from_checkpoint(t, &sc, stop, &sum, &e);
        cl_scene_free(&sc);
    }
    o.steps = sum.steps;
    o.sim_time = sum.t;
    o.coverage = sum.coverage;
    o.cells = sum.cells;
    o.wall_s = t->wall_before + sum.attempt_s;
    if (!jrc) jrc = record_done(&o, &sum, &e);
    cl_rundir_unmask(t->rd, &e);
    if (jrc) {
        int resumable = jrc == CL_EINTR || jrc == CL_EIO;
        snprintf(o.status, sizeof o.status, "%s", resumable ? "interrupted" : "failed");
        cl_error_format(&e, o.error, sizeof o.error);
        o.digest[0] = 0;
        o.frames = 0;
    }
    o.finished = now_s();
    if (!isfinite(o.k_g)) o.k_g = 0;
    int rc = cl_outcome_write(t->dir, &o, err);
    cl_rundir_unmask(t->rd, err);
    if (!rc) notify_inbox(t->rd->shown);
    fprintf(stderr, "colony slurm task: job %.16s %s: %s\n", t->key, o.status,
            o.error[0] ? o.error : o.digest);
    snprintf(status, ssize, "%s", o.status);
    cl_outcome_free(&o);
    return rc;
}

/* Runs one job; returns 0 with *status set to what the outcome says (or "busy"/"skipped"). */
static int run_job(const cl_rundir *rd, volatile sig_atomic_t *stop, char *status, size_t ssize,
                   cl_error *err)
{
    task_job t = {.dir = cl_rundir_path(rd), .rd = rd, .lock_fd = -1};
    char host[128] = "localhost", tid[64];
    gethostname(host, sizeof host - 1);
    snprintf(t.me, sizeof t.me, "%s %ld %s", host, (long)getpid(), slurm_task_id(tid, sizeof tid));
    int rc = read_task(&t, err);
    cl_rundir_unmask(rd, err);
    if (rc) return rc;
    if (done_already(&t)) {
        snprintf(status, ssize, "skipped");
        fprintf(stderr, "colony slurm task: job %.16s is done already\n", t.key);
        return 0;
    }
    char holder[400];
    int busy = take_lock(&t, holder, sizeof holder, err);
    cl_rundir_unmask(rd, err);
    if (busy < 0) return busy;
    if (busy) {
        snprintf(status, ssize, "busy");
        fprintf(stderr,
                "colony slurm task: job %.16s is running elsewhere (%s): leaving it alone\n", t.key,
                holder);
        return 0;
    }
    rc = run_locked(&t, host, tid, stop, status, ssize, err);
    drop_lock(&t);
    cl_rundir_unmask(rd, err);
    return rc;
}

/* The project folder of a task list: the list lies in <folder>/runs/slurm/ (heap; NULL with
   err filled when it does not). */
static char *list_folder(const char *list, cl_error *err)
{
    char *real = realpath(list, NULL); /* a bare name from inside runs/slurm/ too */
    char *slurm = cl_db_folder_dup(real ? real : list),
         *runs = slurm ? cl_db_folder_dup(slurm) : NULL,
         *folder = runs ? cl_db_folder_dup(runs) : NULL;
    const char *s = slurm ? strrchr(slurm, '/') : NULL, *r = runs ? strrchr(runs, '/') : NULL;
    int ok = folder && s && r && !strcmp(s + 1, "slurm") && !strcmp(r + 1, CL_RUNS_DIR);
    if (!folder) cl_fail(err, CL_ENOMEM, "out of memory");
    else if (!ok)
        cl_fail_at(err, CL_EINPUT, list, 0, 0,
                   "a task list lies in runs/slurm/ of its project (colony slurm submit writes "
                   "it there), and names run directories under that runs/");
    free(real);
    free(slurm);
    free(runs);
    if (!ok) {
        free(folder);
        folder = NULL;
    }
    return folder;
}

/* Entry k of a task list's line: a run directory as the database stores it (runs/NAME),
   or an absolute path under the project's runs/ (lists written before paths were
   relative), resolved against the project folder and checked with the files a task
   replaces there (base/runpath.h). */
static int list_entry_dir(const char *list, long index, const char *folder, const char *entry,
                          cl_rundir *out, cl_error *err)
{
    memset(out, 0, sizeof *out);
    out->fd = -1;
    char *real = entry[0] == '/' ? realpath(folder, NULL) : NULL,
         *rel = entry[0] == '/' ? (real ? cl_runpath_relative(real, entry) : NULL) : strdup(entry),
         *row = cl_strdupf("%s: line %ld", list, index + 1);
    free(real);
    int rc = row ? 0 : cl_fail(err, CL_ENOMEM, "out of memory");
    const char *files[] = {"",           "/checkpoint.h5", "/checkpoint.h5.prev",
                           "/result.h5", "/outcome.txt",   "/lock"};
    for (size_t k = 0; k < sizeof files / sizeof files[0] && !rc; k++) {
        char *stored = cl_strdupf("%s%s", rel ? rel : entry, files[k]), *p = NULL;
        rc = stored ? cl_runpath_resolve(folder, stored, k == 0, row, &p, err)
                    : cl_fail(err, CL_ENOMEM, "out of memory");
        free(p);
        free(stored);
    }
    /* checked: now opened and held, so that a swap of its name later changes nothing */
    if (!rc) rc = cl_rundir_open(folder, rel ? rel : entry, 0, row, out, err);
    free(rel);
    free(row);
    return rc;
}

int cl_slurm_task(const char *list, long index, volatile sig_atomic_t *stop, cl_task_counts *counts,
                  cl_error *err)
{
    memset(counts, 0, sizeof *counts);
    FILE *f = fopen(list, "r");
    if (!f)
        return cl_fail_at(err, CL_EIO, list, 0, 0, "cannot open the task list: %s",
                          strerror(errno));
    char *line = NULL;
    size_t cap = 0;
    long k = 0;
    ssize_t n;
    while ((n = getline(&line, &cap, f)) >= 0 && k < index) k++;
    fclose(f);
    if (n < 0 || k != index) {
        free(line);
        return cl_fail_at(err, CL_EINPUT, list, 0, 0,
                          "the task list has no line for array index %ld", index);
    }
    char *folder = list_folder(list, err);
    int rc = folder ? 0 : err->code;
    for (char *save = NULL, *entry = strtok_r(line, "\t\n", &save); entry && !rc;
         entry = strtok_r(NULL, "\t\n", &save)) {
        if (stop && *stop) {
            counts->interrupted++;
            continue;
        } /* left for a resubmission */
        char status[32] = "";
        cl_rundir rd;
        rc = list_entry_dir(list, index, folder, entry, &rd, err);
        if (!rc) rc = run_job(&rd, stop, status, sizeof status, err);
        cl_rundir_close(&rd);
        if (rc) break;
        if (!strcmp(status, "done")) counts->done++;
        else if (!strcmp(status, "failed")) counts->failed++;
        else if (!strcmp(status, "interrupted")) counts->interrupted++;
        else counts->skipped++;
    }
    free(line);
    free(folder);
    return rc;
}
