/* report_run.c: how a sweep ran, for colony report: its sweeps' job counts,
 * span, CPU time and what is left; every job's row; and the attempts of the
 * workers (from the events that claim and end them) for the timeline. */
#include "report_private.h"
#include "../base/json_text.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static const char *const STATUSES[5] = {"pending", "running", "interrupted", "done", "failed"};

int cl_report_values_push(cl_report_values *a, double x)
{
    if (a->n == a->cap) {
        size_t cap = a->cap ? 2 * a->cap : 16;
        double *v = realloc(a->v, cap * sizeof *v);
        if (!v) return -1;
        a->v = v;
        a->cap = cap;
    }
    a->v[a->n++] = x;
    return 0;
}

double cl_report_unix_time(const char *iso)
{
    struct tm tm = {0};
    char z = 0;
    if (!iso ||
        sscanf(iso, "%4d-%2d-%2dT%2d:%2d:%2d%c", &tm.tm_year, &tm.tm_mon, &tm.tm_mday, &tm.tm_hour,
               &tm.tm_min, &tm.tm_sec, &z) != 7 ||
        z != 'Z')
        return NAN;
    tm.tm_year -= 1900;
    tm.tm_mon -= 1;
    time_t t = timegm(&tm);
    return t == (time_t)-1 ? NAN : (double)t;
}

static int oom(cl_report *r)
{
    if (!r->rc) r->rc = cl_fail(r->err, CL_ENOMEM, "out of memory writing the report");
    return r->rc;
}

/* ---- the sweeps ---- */

static int add_sweep(void *ctx, const cl_report_sweep *s)
{
    cl_report *r = ctx;
    cl_report_sweep_stats *v = realloc(r->sweeps, (r->nsweeps + 1) * sizeof *v);
    if (!v) return oom(r);
    r->sweeps = v;
    cl_report_sweep_stats *w = &v[r->nsweeps];
    memset(w, 0, sizeof *w);
    w->started = w->finished = NAN;
    w->name = strdup(s->name);
    w->file = strdup(s->file);
    w->created = strdup(s->created);
    r->nsweeps++;
    return w->name && w->file && w->created ? 0 : oom(r);
}

/* the sweeps asked for (all when none), each known to the database */
static int read_sweeps(cl_report *r)
{
    const cl_report_opts *o = r->o;
    if (!o->nsweeps) return cl_jobs_each_report_sweep(r->db, NULL, add_sweep, r, r->err) || r->rc;
    for (size_t k = 0; k < o->nsweeps; k++) {
        size_t before = r->nsweeps;
        int rc = cl_jobs_each_report_sweep(r->db, o->sweeps[k], add_sweep, r, r->err);
        if (rc || r->rc) return rc ? rc : r->rc;
        if (r->nsweeps == before)
            return cl_fail_at(r->err, CL_EINPUT, r->db->path, 0, 0,
                              "no sweep named '%s' (see colony status)", o->sweeps[k]);
    }
    return 0;
}

/* ---- the attempts, from the events ---- */

/* the worker named by a claim's message, "claimed by HOST:PID (attempt N)" */
static char *claimer(const char *msg)
{
    const char *p = strstr(msg, "claimed by "), *e;
    if (!p) return strdup("?");
    p += strlen("claimed by ");
    e = strstr(p, " (attempt");
    return strndup(p, e ? (size_t)(e - p) : strlen(p));
}

/* the Slurm task and host named by an import's message,
   "outcome of Slurm task TASK on HOST imported: ..." */
static char *slurm_worker(const char *msg)
{
    const char *p = strstr(msg, "Slurm task "), *on, *e;
    if (!p) return strdup("slurm");
    p += strlen("Slurm task ");
    on = strstr(p, " on ");
    e = on ? strstr(on + 4, " imported") : NULL;
    if (!on || !e) return strdup("slurm");
    return cl_strdupf("%.*s (task %.*s)", (int)(e - on - 4), on + 4, (int)(on - p), p);
}

static cl_report_attempt *last_open(cl_report *r, int64_t job)
{
    if (!r->nattempts) return NULL;
    cl_report_attempt *a = &r->attempts[r->nattempts - 1];
    return a->job == job && !a->outcome[0] ? a : NULL;
}

static int open_attempt(cl_report *r, int64_t job, char *worker, double start)
{
    if (!worker) return oom(r);
    if (r->nattempts == r->capattempts) {
        size_t cap = r->capattempts ? 2 * r->capattempts : 64;
        cl_report_attempt *v = realloc(r->attempts, cap * sizeof *v);
        if (!v) {
            free(worker);
            return oom(r);
        }
        r->attempts = v;
        r->capattempts = cap;
    }
    r->attempts[r->nattempts] = (cl_report_attempt){.job = job,
                                                    .sweep = r->reading,
                                                    .order = r->nattempts,
                                                    .worker = worker,
                                                    .start = start,
                                                    .end = NAN};
    r->nattempts++;
    return 0;
}

static int add_event(void *ctx, const cl_report_event *e)
{
    cl_report *r = ctx;
    double t = cl_report_unix_time(e->time);
    cl_report_attempt *a = last_open(r, e->job);
    if (!strcmp(e->kind, "claimed")) {
        if (a) { /* claimed again before it ended: its worker was lost */
            a->end = t;
            snprintf(a->outcome, sizeof a->outcome, "lost");
        }
        return open_attempt(r, e->job, claimer(e->message), t);
    }
    if (!strcmp(e->kind, "collected")) { /* a Slurm task's run: its times are the job's */
        if (a) snprintf(a->outcome, sizeof a->outcome, "lost");
        if (open_attempt(r, e->job, slurm_worker(e->message), NAN)) return r->rc;
        a = &r->attempts[r->nattempts - 1];
        const char *s = strstr(e->message, "imported: ");
        s = s ? s + strlen("imported: ") : "";
        const char *ends[3] = {"done", "failed", "interrupted"};
        for (int k = 0; k < 3; k++)
            if (!strncmp(s, ends[k], strlen(ends[k]))) snprintf(a->outcome, 16, "%s", ends[k]);
        if (!a->outcome[0]) snprintf(a->outcome, sizeof a->outcome, "lost");
        a->end = t;
        return 0;
    }
    if (a) { /* done, failed or interrupted */
        a->end = t;
        snprintf(a->outcome, sizeof a->outcome, "%s", e->kind);
    }
    return 0;
}

/* the attempts of job as read for sweep k (contiguous: they are sorted by job, then sweep) */
static cl_report_attempt *attempts_of(cl_report *r, int64_t job, size_t k, size_t *n)
{
    size_t lo = 0, hi = r->nattempts;
    while (lo < hi) {
        size_t mid = (lo + hi) / 2;
        const cl_report_attempt *a = &r->attempts[mid];
        if (a->job < job || (a->job == job && a->sweep < k)) lo = mid + 1;
        else hi = mid;
    }
    size_t end = lo;
    while (end < r->nattempts && r->attempts[end].job == job && r->attempts[end].sweep == k) end++;
    *n = end - lo;
    return r->attempts + lo;
}

/* ---- the jobs ---- */

static int status_index(const char *s)
{
    for (int k = 0; k < 5; k++)
        if (!strcmp(s, STATUSES[k])) return k;
    return -1;
}

static cl_report_sweep_stats *sweep_named(cl_report *r, const char *name)
{
    for (size_t k = 0; k < r->nsweeps; k++)
        if (!strcmp(r->sweeps[k].name, name)) return &r->sweeps[k];
    return NULL;
}

/* the group of (sweep, grp): the last one, since the jobs come by sweep and group */
static cl_report_group *group_of(cl_report *r, const cl_report_job *j)
{
    if (r->ngroups) {
        cl_report_group *g = &r->groups[r->ngroups - 1];
        if (!strcmp(g->sweep, j->sweep) && !strcmp(g->grp, j->grp)) return g;
    }
    if (r->ngroups == r->capgroups) {
        size_t cap = r->capgroups ? 2 * r->capgroups : 16;
        cl_report_group *v = realloc(r->groups, cap * sizeof *v);
        if (!v) return NULL;
        r->groups = v;
        r->capgroups = cap;
    }
    cl_report_group *g = &r->groups[r->ngroups];
    memset(g, 0, sizeof *g);
    g->sweep = strdup(j->sweep);
    g->grp = strdup(j->grp);
    g->scene = strdup(j->scene);
    r->ngroups++;
    return g->sweep && g->grp && g->scene ? g : NULL;
}

/* the attempts' ends for a job now known to be running or not */
static const char *settle_attempts(cl_report *r, const cl_report_job *j, size_t sweep)
{
    size_t n;
    cl_report_attempt *a = attempts_of(r, j->id, sweep, &n);
    for (size_t k = 0; k < n; k++)
        if (!a[k].outcome[0])
            snprintf(a[k].outcome, sizeof a[k].outcome, "%s",
                     k + 1 == n && !strcmp(j->status, "running") ? "running" : "lost");
    if (n && isnan(a[n - 1].start)) { /* a Slurm run: the job's own times */
        a[n - 1].start = cl_report_unix_time(j->started);
        double f = cl_report_unix_time(j->finished);
        if (isfinite(f)) a[n - 1].end = f;
    }
    return n ? a[n - 1].worker : NULL;
}

static void count_job(cl_report *r, const cl_report_job *j, cl_report_sweep_stats *s)
{
    size_t sweep = (size_t)(s - r->sweeps);
    int k = status_index(j->status);
    if (k >= 0) s->counts[k]++;
    if (isfinite(j->wall_s) && j->wall_s > 0) s->cpu_s += j->wall_s;
    if (k == 3 && isfinite(j->attempt_s) && j->attempt_s > 0) {
        s->done_attempt_s += j->attempt_s;
        s->done_timed++;
    }
    size_t n;
    cl_report_attempt *a = attempts_of(r, j->id, sweep, &n);
    for (size_t q = 0; q < n; q++) {
        if (isfinite(a[q].start) && !(a[q].start >= s->started)) s->started = a[q].start;
        if (isfinite(a[q].end) && !(a[q].end <= s->finished)) s->finished = a[q].end;
    }
}

static void json_sep(cl_strbuf *b, size_t k) { cl_strbuf_add(b, k ? "," : ""); }

/* one row of the jobs table, in the column order of write_jobs */
static void job_row(cl_report *r, const cl_report_job *j, long group, const char *worker)
{
    cl_strbuf *b = &r->jobs;
    double per_s = isfinite(j->cell_steps) && j->attempt_s > 0 ? j->cell_steps / j->attempt_s : NAN;
    json_sep(b, r->njobs);
    cl_strbuf_addf(b, "\n[%lld,", (long long)j->id);
    cl_json_text(b, j->sweep);
    cl_strbuf_addf(b, ",%ld,%lld,", group, (long long)j->seed);
    cl_json_text(b, j->status);
    cl_strbuf_addf(b, ",%lld,%ld", (long long)j->attempts, j->resumes);
    const double nums[] = {j->wall_s,          j->cell_steps, per_s,
                           j->peak_memory_mib, j->cells,      j->sim_time};
    for (size_t k = 0; k < sizeof nums / sizeof nums[0]; k++) {
        cl_strbuf_add(b, ",");
        cl_json_number(b, nums[k]);
    }
    cl_strbuf_addf(b, ",%ld,", j->warnings);
    cl_json_text(b, j->error[0] ? j->error : NULL);
    cl_strbuf_add(b, ",");
    cl_json_text(b, worker);
    cl_strbuf_add(b, ",");
    cl_json_text(b, j->started[0] ? j->started : NULL);
    cl_strbuf_add(b, ",");
    cl_json_text(b, j->finished[0] ? j->finished : NULL);
    cl_strbuf_add(b, "]");
    r->njobs++;
}

static int remember_done(cl_report *r, int64_t job, size_t sweep, size_t group)
{
    if (r->ndone == r->capdone) {
        size_t cap = r->capdone ? 2 * r->capdone : 256;
        cl_report_done_job *v = realloc(r->done, cap * sizeof *v);
        if (!v) return -1;
        r->done = v;
        r->capdone = cap;
    }
    r->done[r->ndone++] = (cl_report_done_job){job, sweep, group};
    return 0;
}

static int add_job(void *ctx, const cl_report_job *j)
{
    cl_report *r = ctx;
    cl_report_sweep_stats *s = sweep_named(r, j->sweep);
    cl_report_group *g = group_of(r, j);
    if (!g) return oom(r);
    if (!s) return 0;
    const char *worker = settle_attempts(r, j, (size_t)(s - r->sweeps));
    count_job(r, j, s);
    g->jobs++;
    if (!strcmp(j->status, "done")) {
        g->done++;
        if (remember_done(r, j->id, (size_t)(s - r->sweeps), (size_t)(g - r->groups)))
            return oom(r);
        const double v[CL_REPORT_SUMMARIES] = {j->k_g, j->rho_rate_bulk, j->rho_rate_paper,
                                               j->rho_rate_flux, j->gamma};
        for (int k = 0; k < CL_REPORT_SUMMARIES; k++)
            if (isfinite(v[k]) && cl_report_values_push(&g->summary[k], v[k])) return oom(r);
        if (!g->render_job && j->result[0]) {
            g->render_job = j->id;
            if (!(g->render_result = strdup(j->result))) return oom(r);
        }
    }
    job_row(r, j, (long)(g - r->groups), worker);
    return r->jobs.oom ? oom(r) : 0;
}

static int by_done_job(const void *pa, const void *pb)
{
    const cl_report_done_job *a = pa, *b = pb;
    if (a->job != b->job) return a->job < b->job ? -1 : 1;
    return a->sweep < b->sweep ? -1 : a->sweep > b->sweep;
}

static int by_job(const void *pa, const void *pb)
{
    const cl_report_attempt *a = pa, *b = pb;
    if (a->job != b->job) return a->job < b->job ? -1 : 1;
    if (a->sweep != b->sweep) return a->sweep < b->sweep ? -1 : 1;
    return a->order < b->order ? -1 : a->order > b->order;
}

int cl_report_read_run(cl_report *r)
{
    int rc = read_sweeps(r);
    for (size_t k = 0; !rc && k < r->nsweeps; k++) {
        r->reading = k;
        if ((rc = cl_jobs_each_attempt_event(r->db, r->sweeps[k].name, add_event, r, r->err)) == 0)
            rc = r->rc;
    }
    /* the events came sweep by sweep: the attempts by job, then sweep (a job shared by two
       sweeps was read for each), and in their order, for attempts_of */
    if (!rc) qsort(r->attempts, r->nattempts, sizeof *r->attempts, by_job);
    for (size_t k = 0; !rc && k < r->nsweeps; k++)
        if ((rc = cl_jobs_each_report_job(r->db, r->sweeps[k].name, add_job, r, r->err)) == 0)
            rc = r->rc;
    if (!rc) qsort(r->done, r->ndone, sizeof *r->done, by_done_job);
    return rc;
}

/* ---- writing ---- */

static void json_time(cl_strbuf *b, double t)
{
    char iso[32];
    cl_db_iso_time(t, iso);
    cl_json_text(b, iso[0] ? iso : NULL);
}

static int by_name(const void *pa, const void *pb)
{
    return strcmp(*(const char *const *)pa, *(const char *const *)pb);
}

/* the workers of sweep k's attempts: those running now, else every one seen (-1: no memory) */
static long workers_of(cl_report *r, size_t k)
{
    const char **names = malloc((r->nattempts ? r->nattempts : 1) * sizeof *names);
    if (!names) return -1;
    size_t n = 0;
    long running = 0, seen = 0;
    for (size_t q = 0; q < r->nattempts; q++)
        if (r->attempts[q].sweep == k) {
            names[n++] = r->attempts[q].worker;
            running += !strcmp(r->attempts[q].outcome, "running");
        }
    qsort(names, n, sizeof *names, by_name);
    for (size_t q = 0; q < n; q++) seen += q == 0 || strcmp(names[q], names[q - 1]) != 0;
    free(names);
    return running ? running : seen;
}

static void write_sweep(cl_report *r, cl_strbuf *b, cl_report_sweep_stats *s, size_t k)
{
    json_sep(b, k);
    cl_strbuf_add(b, "\n{\"name\":");
    cl_json_text(b, s->name);
    cl_strbuf_add(b, ",\"file\":");
    cl_json_text(b, s->file);
    cl_strbuf_add(b, ",\"created\":");
    cl_json_text(b, s->created);
    cl_strbuf_add(b, ",\"counts\":{");
    for (int q = 0; q < 5; q++)
        cl_strbuf_addf(b, "%s\"%s\":%ld", q ? "," : "", STATUSES[q], s->counts[q]);
    long left = s->counts[0] + s->counts[1] + s->counts[2];
    double end = left ? r->now : s->finished;
    s->workers = workers_of(r, k);
    double remaining = !left           ? 0
                       : s->done_timed ? (double)left * s->done_attempt_s / (double)s->done_timed /
                                             (double)(s->workers > 0 ? s->workers : 1)
                                       : NAN;
    cl_strbuf_add(b, "},\"started\":");
    json_time(b, s->started);
    cl_strbuf_add(b, ",\"finished\":");
    json_time(b, left ? NAN : s->finished);
    cl_strbuf_add(b, ",\"span_s\":");
    cl_json_number(b, end - s->started);
    cl_strbuf_add(b, ",\"cpu_s\":");
    cl_json_number(b, s->cpu_s);
    cl_strbuf_add(b, ",\"remaining_s\":");
    cl_json_number(b, remaining);
    cl_strbuf_addf(b, ",\"workers\":%ld}", s->workers);
}

/* the attempts as seconds since the first one began; a job shared by sweeps ran once: its
   attempts as read for the first of them */
static void write_timeline(cl_report *r, cl_strbuf *b)
{
    double t0 = NAN;
    for (size_t k = 0; k < r->nattempts; k++)
        if (isfinite(r->attempts[k].start) && !(r->attempts[k].start >= t0))
            t0 = r->attempts[k].start;
    cl_strbuf_add(b, ",\n\"timeline\":{\"t0\":");
    json_time(b, t0);
    cl_strbuf_add(b, ",\"columns\":[\"job\",\"worker\",\"start_s\",\"end_s\",\"outcome\"],"
                     "\"rows\":[");
    size_t n = 0, first = 0; /* first: where the attempts of this attempt's job begin */
    for (size_t k = 0; k < r->nattempts; k++) {
        const cl_report_attempt *a = &r->attempts[k];
        if (a->job != r->attempts[first].job) first = k;
        if (!isfinite(a->start) || a->sweep != r->attempts[first].sweep) continue;
        double end = isfinite(a->end) ? a->end : !strcmp(a->outcome, "running") ? r->now : NAN;
        json_sep(b, n++);
        cl_strbuf_addf(b, "\n[%lld,", (long long)a->job);
        cl_json_text(b, a->worker);
        cl_strbuf_add(b, ",");
        cl_json_number(b, a->start - t0);
        cl_strbuf_add(b, ",");
        cl_json_number(b, end - t0);
        cl_strbuf_add(b, ",");
        cl_json_text(b, a->outcome);
        cl_strbuf_add(b, "]");
    }
    cl_strbuf_add(b, "]}");
}

void cl_report_write_run(cl_report *r, cl_strbuf *b)
{
    cl_strbuf_add(b, ",\n\"sweeps\":[");
    for (size_t k = 0; k < r->nsweeps; k++) write_sweep(r, b, &r->sweeps[k], k);
    cl_strbuf_add(b, "],\n\"jobs\":{\"columns\":[\"id\",\"sweep\",\"group\",\"seed\",\"status\","
                     "\"attempts\",\"resumes\",\"wall_s\",\"cell_steps\",\"cell_steps_per_s\","
                     "\"peak_rss_mb\",\"cells\",\"sim_time\",\"warnings\",\"error\",\"worker\","
                     "\"started\",\"finished\"],\"rows\":[");
    cl_strbuf_add(b, cl_strbuf_str(&r->jobs) ? cl_strbuf_str(&r->jobs) : "");
    cl_strbuf_add(b, "]}");
    write_timeline(r, b);
}
