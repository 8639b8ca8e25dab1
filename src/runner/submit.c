/* submit.c: a sweep's jobs recorded in the database, keyed by the SHA-256 of
 * their canonical scene, so a sweep submitted twice adds nothing and a job
 * another sweep submitted already becomes this sweep's too (it runs once);
 * their run directories lie in runs/ beside the database, recorded relative
 * to its folder. */
#include "submit.h"
#include "precision.h"
#include "../jobdb/jobs.h"
#include "../input/scene_yaml.h"
#include "../base/runpath.h"
#include "../base/strbuf.h"
#include <libgen.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

char *cl_runs_dir_dup(const char *db_path)
{
    char *copy = strdup(db_path);
    if (!copy) return NULL;
    const char *dir = dirname(copy);
    char *real = realpath(dir, NULL);
    cl_strbuf b = {0};
    cl_strbuf_addf(&b, "%s/runs", real ? real : dir);
    free(real);
    free(copy);
    return cl_strbuf_take(&b);
}

/* job j's precision target checked against j's scene */
static int check_target(const cl_sweep *sw, const cl_job_spec *j, cl_error *err)
{
    cl_ydoc doc;
    cl_scene sc;
    int rc = cl_ydoc_load_string(&doc, j->scene, "jobs.scene", err);
    if (rc) return rc;
    rc = cl_scene_decode(&sc, &doc, err);
    cl_ydoc_free(&doc);
    if (rc) return rc;
    rc = cl_precision_check(&sw->targets[j->precision - 1], &sc, err);
    cl_scene_free(&sc);
    return rc;
}

/* The precision groups of a sweep, once each, sorted by group (a zip interleaves their jobs):
   the first job of each, and what its group was decided to take. */
typedef struct {
    const cl_job_spec *first;
    long seeds; /* -1: undecided */
} group_ref;

static int by_grp(const void *a, const void *b)
{
    return strcmp(((const group_ref *)a)->first->grp, ((const group_ref *)b)->first->grp);
}

static int precision_groups(const cl_sweep *sw, group_ref **out, size_t *n, cl_error *err)
{
    *out = NULL;
    *n = 0;
    size_t m = 0;
    for (size_t k = 0; k < sw->njobs; k++) m += sw->jobs[k].precision != 0;
    if (!m) return 0;
    group_ref *g = malloc(m * sizeof *g);
    if (!g) return cl_fail(err, CL_ENOMEM, "out of memory");
    m = 0;
    for (size_t k = 0; k < sw->njobs; k++)
        if (sw->jobs[k].precision) g[m++] = (group_ref){&sw->jobs[k], -1};
    qsort(g, m, sizeof *g, by_grp); /* stable enough: any job of a group has its target */
    size_t u = 0;
    for (size_t k = 0; k < m; k++)
        if (!u || strcmp(g[u - 1].first->grp, g[k].first->grp)) g[u++] = g[k];
    *out = g;
    *n = u;
    return 0;
}

static group_ref *group_of(group_ref *g, size_t n, const char *grp)
{
    const cl_job_spec key = {.grp = (char *)grp};
    const group_ref probe = {&key, 0};
    return bsearch(&probe, g, n, sizeof *g, by_grp);
}

int cl_submit_check(const cl_sweep *sw, cl_error *err)
{
    group_ref *g;
    size_t n;
    int rc = precision_groups(sw, &g, &n, err);
    for (size_t k = 0; !rc && k < n; k++) rc = check_target(sw, g[k].first, err);
    free(g);
    return rc;
}

/* A precision group's target recorded; r->seeds: what the group was decided to take (-1: its
   pilot has not decided yet). */
static int submit_target(cl_jobs_submission *s, const cl_sweep *sw, group_ref *r, cl_error *err)
{
    const cl_precision *t = &sw->targets[r->first->precision - 1];
    cl_precision_record rec = {.grp = r->first->grp,
                               .target = t->json,
                               .first_seed = t->first_seed,
                               .pilot = t->pilot,
                               .max = t->max};
    return cl_jobs_submit_precision(s, &rec, &r->seeds, err);
}

/* One job of the sweep: counted as existing or added (and recorded unless dry). */
static int submit_job(cl_jobs_submission *s, const cl_job_spec *j, int dry_run, int verbose,
                      cl_submit_counts *counts, cl_error *err)
{
    int exists = 0, member = 0, rc = cl_jobs_submit_exists(s, j->key, &exists, &member, err);
    if (rc) return rc;
    if (exists) {
        counts->existing++;
        counts->joined += !member;
        cl_job_record r = {.key = j->key, .params = j->params, .grp = j->grp};
        if (!member && !dry_run && (rc = cl_jobs_submit_join(s, &r, err)) != 0) return rc;
    } else {
        counts->added++;
        if (!dry_run) {
            cl_strbuf b = {0};
            cl_strbuf_addf(&b, CL_RUNS_DIR "/%.16s", j->key);
            char *dir = cl_strbuf_take(&b);
            if (!dir) return cl_fail(err, CL_ENOMEM, "out of memory recording a job");
            cl_job_record r = {.key = j->key,
                               .params = j->params,
                               .grp = j->grp,
                               .scene = j->scene,
                               .dir = dir,
                               .seed = j->seed};
            rc = cl_jobs_submit_add(s, &r, err);
            free(dir);
            if (rc) return rc;
        }
    }
    if (verbose)
        printf("  %s %.16s %s\n",
               !exists  ? (dry_run ? "would add" : "added ")
               : member ? "exists"
                        : (dry_run ? "would join" : "joined"),
               j->key, j->params);
    return 0;
}

int cl_submit(cl_db *db, const cl_sweep *sw, int dry_run, int verbose, cl_submit_counts *counts,
              cl_error *err)
{
    memset(counts, 0, sizeof *counts);
    cl_sweep_record rec = {.name = sw->name,
                           .file = sw->file,
                           .ckpt_steps = sw->ckpt_steps,
                           .ckpt_seconds = sw->ckpt_seconds};
    cl_jobs_submission *s;
    int rc = cl_jobs_submit_begin(db, &rec, !dry_run, &s, err);
    if (rc) return rc;
    /* the precision groups: each target checked and recorded once */
    group_ref *groups = NULL;
    size_t ngroups = 0;
    if (!rc) rc = precision_groups(sw, &groups, &ngroups, err);
    for (size_t k = 0; !rc && k < ngroups; k++) rc = check_target(sw, groups[k].first, err);
    for (size_t k = 0; !rc && k < ngroups; k++) rc = submit_target(s, sw, &groups[k], err);
    for (size_t k = 0; k < sw->njobs && !rc; k++) {
        const cl_job_spec *j = &sw->jobs[k];
        const group_ref *g = j->precision ? group_of(groups, ngroups, j->grp) : NULL;
        long seeds = g ? g->seeds : -1;
        long long index =
            j->precision ? (long long)j->seed - sw->targets[j->precision - 1].first_seed : 0;
        cl_job_record r = {
            .key = j->key, .params = j->params, .grp = j->grp, .scene = j->scene, .seed = j->seed};
        /* a group's seed is one scene: the base scene changed since the group was submitted */
        if (j->precision && (rc = cl_jobs_submit_seed_free(s, &r, err)) != 0) break;
        if (j->held && seeds < 0) { /* until the pilot decides */
            counts->held++;
            if (!dry_run) rc = cl_jobs_submit_hold(s, &r, err);
            if (verbose && !rc)
                printf("  %s %.16s %s\n", dry_run ? "would hold" : "held  ", j->key, j->params);
        } else if (j->held && index >= seeds) /* beyond what the pilot decided */
            counts->dropped++;
        else rc = submit_job(s, j, dry_run, verbose, counts, err);
    }
    free(groups);
    int end = cl_jobs_submit_end(s, rc == 0, err);
    if (!rc) rc = end;
    if (rc) memset(counts, 0, sizeof *counts);
    return rc;
}
