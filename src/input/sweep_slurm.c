/* sweep_slurm.c: a sweep file's optional `slurm:` section, read into
 * cl_sweep_slurm: known keys only; the counts whole numbers from 1 to
 * 1,000,000; every word Slurm receives verbatim (the values, each
 * sbatch_args option, which must start with "--") free of spaces, quotes
 * and shell metacharacters. */
#include "sweep_slurm.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const KEYS[] = {
    "time",        "partition", "account",        "qos",         "mem", "cpus_per_task",
    "max_running", "chunk",     "signal_seconds", "sbatch_args", NULL};

int cl_slurm_word_ok(const char *s)
{
    for (const char *c = s; *c; c++)
        if (*c <= ' ' || strchr("'\"`$\\;&|<>(){}*?!#~", *c)) return 0;
    return 1;
}

/* a value of the section: one word, not empty */
static int safe_word(const char *s) { return s[0] && cl_slurm_word_ok(s); }

int cl_sweep_slurm_read(const cl_ynode *n, cl_sweep_slurm *out, cl_error *err)
{
    memset(out, 0, sizeof *out);
    if (!n) return 0;
    if (n->kind != CL_Y_MAP)
        return cl_fail_at(err, CL_EINPUT, n->file, n->line, n->column,
                          "slurm must be a map {time, partition, account, qos, mem, cpus_per_task, "
                          "max_running, chunk, signal_seconds, sbatch_args}");
    for (size_t i = 0; i < n->n; i++) {
        const char *k = n->keys[i];
        const cl_ynode *v = n->items[i];
        int known = 0;
        for (const char *const *q = KEYS; *q; q++) known |= !strcmp(*q, k);
        if (!known)
            return cl_fail_at(
                err, CL_EINPUT, n->file, n->key_line[i], n->key_column[i],
                "unknown key '%s' in slurm (expected time, partition, account, qos, mem, "
                "cpus_per_task, max_running, chunk, signal_seconds, sbatch_args)",
                k);
        if (!strcmp(k, "sbatch_args")) {
            if (v->kind != CL_Y_SEQ)
                return cl_fail_at(err, CL_EINPUT, v->file, v->line, v->column,
                                  "slurm.sbatch_args must be a list of sbatch options, such as "
                                  "[\"--constraint=avx2\"]");
            for (size_t a = 0; a < v->n; a++) {
                const cl_ynode *s = v->items[a];
                if (s->kind != CL_Y_SCALAR || strncmp(s->text, "--", 2) || !safe_word(s->text) ||
                    strlen(s->text) >= sizeof out->args[0] || out->nargs == CL_SLURM_MAX_ARGS)
                    return cl_fail_at(
                        err, CL_EINPUT, s->file, s->line, s->column,
                        "slurm.sbatch_args: each item must be one option such as --constraint=avx2 "
                        "(no spaces or shell characters; at most %d)",
                        CL_SLURM_MAX_ARGS);
                snprintf(out->args[out->nargs++], sizeof out->args[0], "%s", s->text);
            }
            continue;
        }
        if (v->kind != CL_Y_SCALAR || !safe_word(v->text))
            return cl_fail_at(err, CL_EINPUT, v->file, v->line, v->column,
                              "slurm.%s must be one word (no spaces or shell characters)", k);
        int *num = !strcmp(k, "cpus_per_task")    ? &out->cpus_per_task
                   : !strcmp(k, "max_running")    ? &out->max_running
                   : !strcmp(k, "chunk")          ? &out->chunk
                   : !strcmp(k, "signal_seconds") ? &out->signal_seconds
                                                  : NULL;
        if (num) {
            char *end;
            long x = strtol(v->text, &end, 10);
            if (*end || x < 1 || x > 1000000)
                return cl_fail_at(err, CL_EINPUT, v->file, v->line, v->column,
                                  "slurm.%s must be a whole number from 1 to 1000000", k);
            *num = (int)x;
            continue;
        }
        char *dst = !strcmp(k, "time")        ? out->time
                    : !strcmp(k, "partition") ? out->partition
                    : !strcmp(k, "account")   ? out->account
                    : !strcmp(k, "qos")       ? out->qos
                                              : out->mem;
        size_t cap = !strcmp(k, "time") || !strcmp(k, "mem") ? 32 : 64;
        if (strlen(v->text) >= cap)
            return cl_fail_at(err, CL_EINPUT, v->file, v->line, v->column, "slurm.%s is too long",
                              k);
        snprintf(dst, cap, "%s", v->text);
    }
    return 0;
}
