/* slurm.c: what the submit host writes for Slurm (each job's scene.json and
 * task.txt, the batch script), the programs it runs without a shell (sbatch,
 * scontrol, sacct) and the parsing of what they print. */
#include "slurm.h"
#include "../base/workfile.h"
#include "../base/fsutil.h"
#include "../base/strbuf.h"
#include "../base/names.h"
#include "../base/shquote.h"
#include "../base/textsafe.h"
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

int cl_slurm_capture(char *const argv[], char **out, int *status, cl_error *err)
{
    if (out) *out = NULL;
    *status = -1;
    int fd[2];
    if (pipe(fd) != 0)
        return cl_fail(err, CL_EIO, "cannot run %s: pipe: %s", argv[0], strerror(errno));
    pid_t p = fork();
    if (p < 0) {
        close(fd[0]);
        close(fd[1]);
        return cl_fail(err, CL_EIO, "cannot run %s: fork: %s", argv[0], strerror(errno));
    }
    if (p == 0) {
        dup2(fd[1], 1);
        close(fd[0]);
        close(fd[1]);
        execvp(argv[0], argv);
        fprintf(stderr, "colony: cannot run %s: %s\n", argv[0], strerror(errno));
        _exit(127);
    }
    close(fd[1]);
    cl_strbuf b = {0};
    char buf[8192];
    for (;;) {
        ssize_t k = read(fd[0], buf, sizeof buf - 1);
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) break;
        buf[k] = 0;
        cl_strbuf_add(&b, buf);
    }
    close(fd[0]);
    int st;
    while (waitpid(p, &st, 0) < 0 && errno == EINTR) {}
    *status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
    char *s = cl_strbuf_take(&b);
    if (!s) s = strdup("");
    if (out) *out = s;
    else free(s);
    if (*status == 127)
        return cl_fail(err, CL_EIO, "cannot run %s (is Slurm installed and on PATH?)", argv[0]);
    return 0;
}

int cl_slurm_config(long *max_array_size, int *accounting, cl_error *err)
{
    char *argv[] = {"scontrol", "show", "config", NULL}, *out;
    int status;
    int rc = cl_slurm_capture(argv, &out, &status, err);
    if (rc) return rc;
    if (status != 0) {
        free(out);
        return cl_fail(
            err, CL_EIO,
            "scontrol show config failed (exit %d): is slurmctld reachable, and SLURM_CONF set?",
            status);
    }
    *max_array_size = 1001; /* Slurm's default */
    *accounting = 0;
    for (char *line = strtok(out, "\n"); line; line = strtok(NULL, "\n")) {
        char key[64], val[256];
        if (sscanf(line, " %63s = %255s", key, val) != 2) continue;
        if (!strcmp(key, "MaxArraySize")) *max_array_size = atol(val);
        if (!strcmp(key, "AccountingStorageType"))
            *accounting = strcmp(val, "accounting_storage/none") != 0;
    }
    free(out);
    if (*max_array_size < 2)
        return cl_fail(err, CL_EIO,
                       "MaxArraySize is %ld: job arrays are switched off on this cluster",
                       *max_array_size);
    return 0;
}

/* dir/name written whole; not synced: the caller syncs once for many (syncfs) */
static int write_small(const char *dir, const char *name, const char *text, cl_error *err)
{
    char *path = cl_strdupf("%s/%s", dir, name);
    int rc = path ? cl_write_file_whole(path, text, strlen(text), 0, err)
                  : cl_fail(err, CL_ENOMEM, "out of memory");
    free(path);
    return rc;
}

int cl_slurm_prepare_job(const cl_job_row *j, const char *dir, cl_error *err)
{
    int rc = cl_mkdir_p(dir, err);
    if (rc) return rc;
    char *task = cl_strdupf("colony-task 1\nkey %s\nsweep %s\nckpt_steps %ld\nckpt_seconds %.17g\n",
                            j->key, j->sweep, j->ckpt_steps, j->ckpt_seconds);
    if (!task) return cl_fail(err, CL_ENOMEM, "out of memory");
    rc = write_small(dir, "scene.json", j->scene, err);
    if (!rc) rc = write_small(dir, "task.txt", task, err);
    free(task);
    return rc;
}

int cl_slurm_sbatch_path_ok(const char *s) { return cl_sh_text_ok(s) && !strpbrk(s, " '\"\\#"); }

/* a path in an #SBATCH filename option: '%' doubled, so Slurm reads it literally */
static void add_pattern_literal(cl_strbuf *b, const char *path)
{
    for (const char *p = path; *p; p++) cl_strbuf_add(b, *p == '%' ? "%%" : (char[2]){*p, 0});
}

/* every value the script takes, checked again here: NULL when all pass, else what failed */
static const char *script_refusal(const cl_slurm_submit_opts *o, const char *sweep,
                                  const char *list, const char *logdir)
{
    const cl_sweep_slurm *s = &o->s;
    if (!cl_name_ok(sweep)) return "the sweep's name";
    if (!cl_sh_text_ok(o->colony)) return "colony's own path";
    if (!cl_sh_text_ok(list)) return "the task list's path";
    if (!cl_slurm_sbatch_path_ok(logdir)) return "the log folder's path";
    const char *words[] = {s->time, s->partition, s->account, s->qos, s->mem};
    for (size_t k = 0; k < sizeof words / sizeof words[0]; k++)
        if (!cl_slurm_word_ok(words[k])) return "a Slurm option";
    for (int k = 0; k < s->nargs; k++)
        if (!s->args[k][0] || !cl_slurm_word_ok(s->args[k])) return "an sbatch argument";
    return NULL;
}

char *cl_slurm_script(const cl_slurm_submit_opts *o, const char *sweep, const char *list,
                      const char *logdir, size_t ntasks, cl_error *err)
{
    const char *refused = script_refusal(o, sweep, list, logdir);
    if (refused) {
        char shown[160];
        cl_text_printable(sweep, shown, sizeof shown);
        cl_fail(err, CL_EINPUT,
                "the batch script for sweep '%s' is not written: %s holds characters it cannot "
                "name (names: " CL_NAME_RULE "; paths: no control characters, and no space, "
                "quote, backslash or '#' in runs/)",
                shown, refused);
        return NULL;
    }
    const cl_sweep_slurm *s = &o->s;
    cl_strbuf b = {0};
    cl_strbuf_addf(&b,
                   "#!/bin/bash\n# generated by colony slurm submit (%s): array task i runs the "
                   "jobs on line i + 1 of\n# %s\n",
                   sweep, list);
    cl_strbuf_addf(&b, "#SBATCH --job-name=colony-%s\n", sweep);
    if (s->max_running > 0)
        cl_strbuf_addf(&b, "#SBATCH --array=0-%zu%%%d\n", ntasks - 1, s->max_running);
    else cl_strbuf_addf(&b, "#SBATCH --array=0-%zu\n", ntasks - 1);
    cl_strbuf_add(&b, "#SBATCH --output=");
    add_pattern_literal(&b, logdir);
    cl_strbuf_add(&b, "/%A_%a.out\n#SBATCH --open-mode=append\n");
    cl_strbuf_addf(&b, "#SBATCH --signal=B:TERM@%d\n#SBATCH --requeue\n",
                   s->signal_seconds > 0 ? s->signal_seconds : 120);
    if (s->time[0]) cl_strbuf_addf(&b, "#SBATCH --time=%s\n", s->time);
    if (s->partition[0]) cl_strbuf_addf(&b, "#SBATCH --partition=%s\n", s->partition);
    if (s->account[0]) cl_strbuf_addf(&b, "#SBATCH --account=%s\n", s->account);
    if (s->qos[0]) cl_strbuf_addf(&b, "#SBATCH --qos=%s\n", s->qos);
    if (s->mem[0]) cl_strbuf_addf(&b, "#SBATCH --mem=%s\n", s->mem);
    cl_strbuf_addf(&b, "#SBATCH --cpus-per-task=%d\n", s->cpus_per_task > 0 ? s->cpus_per_task : 1);
    for (int k = 0; k < s->nargs; k++) cl_strbuf_addf(&b, "#SBATCH %s\n", s->args[k]);
    cl_strbuf_add(&b, "export COLONY_THREADS=${SLURM_CPUS_PER_TASK:-1}\n");
    /* exec: the batch shell becomes the task, so --signal=B:TERM reaches it */
    cl_strbuf_add(&b, "exec ");
    cl_sh_quote(&b, o->colony);
    cl_strbuf_add(&b, " slurm task --list ");
    cl_sh_quote(&b, list);
    cl_strbuf_add(&b, " --index \"$SLURM_ARRAY_TASK_ID\"\n");
    char *text = cl_strbuf_take(&b);
    if (!text) cl_fail(err, CL_ENOMEM, "out of memory");
    return text;
}

/* ---- Slurm's state ---- */

void cl_slurm_states_free(cl_slurm_states *s)
{
    free(s->v);
    memset(s, 0, sizeof *s);
}

static int add_state(cl_slurm_states *s, const char *id, const char *state, const char *reason)
{
    if (s->n == s->cap) {
        size_t cap = s->cap ? 2 * s->cap : 256;
        cl_slurm_task_state *v = realloc(s->v, cap * sizeof *v);
        if (!v) return -1;
        s->v = v;
        s->cap = cap;
    }
    cl_slurm_task_state *t = &s->v[s->n++];
    snprintf(t->id, sizeof t->id, "%s", id);
    snprintf(t->state, sizeof t->state, "%s", state);
    snprintf(t->reason, sizeof t->reason, "%s",
             reason && strcmp(reason, "None") && strcmp(reason, "(null)") ? reason : "");
    char *plus = strchr(t->state, '+'); /* CANCELLED+ */
    if (plus) *plus = 0;
    char *sp = strchr(t->state, ' '); /* CANCELLED by 0 */
    if (sp) *sp = 0;
    return 0;
}

/* "3", "3-9", "3-9%2", "1,4-6": every index */
static int add_range(cl_slurm_states *s, const char *array, const char *spec, const char *state,
                     const char *reason)
{
    char buf[512];
    snprintf(buf, sizeof buf, "%s", spec);
    char *pct = strchr(buf, '%');
    if (pct) *pct = 0;
    char *save = NULL;
    for (char *part = strtok_r(buf, ",", &save); part; part = strtok_r(NULL, ",", &save)) {
        long a, b;
        char *dash = strchr(part, '-');
        a = atol(part);
        b = dash ? atol(dash + 1) : a;
        for (long i = a; i <= b; i++) {
            char id[64];
            snprintf(id, sizeof id, "%s_%ld", array, i);
            if (add_state(s, id, state, reason)) return -1;
        }
    }
    return 0;
}

static const char *field(const char *line, const char *key, char *out, size_t size)
{
    char pat[64];
    snprintf(pat, sizeof pat, " %s=", key);
    const char *p = strstr(line, pat);
    if (!p && !strncmp(line, pat + 1, strlen(pat) - 1)) p = line - 1;
    if (!p) {
        out[0] = 0;
        return NULL;
    }
    p += strlen(pat);
    size_t n = strcspn(p, " \n");
    if (n >= size) n = size - 1;
    memcpy(out, p, n);
    out[n] = 0;
    return out;
}

int cl_slurm_query(const char *const *array_ids, size_t n, int accounting, cl_slurm_states *out,
                   cl_error *err)
{
    memset(out, 0, sizeof *out);
    out->source = accounting ? "sacct" : "scontrol";
    for (size_t k = 0; k < n; k++) {
        char *o = NULL;
        int status, rc;
        if (accounting) {
            char *argv[] = {
                "sacct", "-n", "-P", "-X", "-j", (char *)array_ids[k], "-o", "JobID,State,Reason",
                NULL};
            rc = cl_slurm_capture(argv, &o, &status, err);
        } else {
            char *argv[] = {"scontrol", "-o", "show", "job", (char *)array_ids[k], NULL};
            rc = cl_slurm_capture(argv, &o, &status, err);
        }
        if (rc) {
            cl_slurm_states_free(out);
            return rc;
        }
        if (status != 0) {
            free(o);
            continue;
        } /* unknown to Slurm now (finished long ago) */
        char *save = NULL;
        for (char *line = strtok_r(o, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
            int bad = 0;
            if (accounting) {
                char id[128] = "", st[64] = "", why[96] = "";
                if (sscanf(line, "%127[^|]|%63[^|]|%95[^\n]", id, st, why) < 2) continue;
                char *us = strchr(id, '_');
                if (!us) continue;
                *us = 0;
                char *spec = us + 1;
                if (spec[0] == '[') {
                    spec++;
                    spec[strcspn(spec, "]")] = 0;
                }
                bad = add_range(out, id, spec, st, why);
            } else {
                char arr[64], idx[512], st[64], why[96];
                if (!field(line, "ArrayJobId", arr, sizeof arr) ||
                    !field(line, "ArrayTaskId", idx, sizeof idx) ||
                    !field(line, "JobState", st, sizeof st))
                    continue;
                field(line, "Reason", why, sizeof why);
                bad = add_range(out, arr, idx, st, why);
            }
            if (bad) {
                free(o);
                cl_slurm_states_free(out);
                return cl_fail(err, CL_ENOMEM, "out of memory reading Slurm's state");
            }
        }
        free(o);
    }
    return 0;
}

const cl_slurm_task_state *cl_slurm_find(const cl_slurm_states *s, const char *task_id)
{
    for (size_t k = s->n; k-- > 0;) /* the last line for a task is the newest (requeues) */
        if (!strcmp(s->v[k].id, task_id)) return &s->v[k];
    return NULL;
}

int cl_slurm_state_live(const char *st)
{
    static const char *const LIVE[] = {"PENDING",       "RUNNING",   "REQUEUED",    "REQUEUE_HOLD",
                                       "REQUEUE_FED",   "SUSPENDED", "CONFIGURING", "COMPLETING",
                                       "RESIZING",      "SIGNALING", "STAGE_OUT",   "STOPPED",
                                       "RESV_DEL_HOLD", NULL};
    for (const char *const *p = LIVE; *p; p++)
        if (!strcmp(*p, st)) return 1;
    return 0;
}
