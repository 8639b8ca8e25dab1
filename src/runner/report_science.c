/* report_science.c: what a sweep found, for colony report: each parameter
 * group's per-job summaries with their spread, its ensemble profiles (the
 * seeds' mean and standard error per slice, computed from the slice rows as
 * colony aggregate computes them, nothing written) with the strain-element
 * theory beside S and the velocity, and a picture of one of its jobs. */
#include "report_private.h"
#include "aggregate.h"
#include "../analysis/frame.h"
#include "../analysis/theory.h"
#include "../analysis/welford.h"
#include "../base/json_text.h"
#include "../base/runpath.h"
#include "../input/scene_yaml.h"
#include "../view/movie.h"
#include "../view/render.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *const SUMMARY_NAMES[CL_REPORT_SUMMARIES] = {
    "k_g", "rho_rate_bulk", "rho_rate_paper", "rho_rate_flux", "gamma"};

void cl_report_free_groups(cl_report *r)
{
    for (size_t k = 0; k < r->ngroups; k++) {
        cl_report_group *g = &r->groups[k];
        free(g->sweep);
        free(g->grp);
        free(g->scene);
        free(g->render_result);
        free(g->render_file);
        for (int q = 0; q < CL_REPORT_SUMMARIES; q++) free(g->summary[q].v);
    }
    free(r->groups);
    r->groups = NULL;
    r->ngroups = r->capgroups = 0;
}

/* "a.b=1, c=x" from the group's canonical JSON {"a.b":1,"c":"x"}: a label only */
static void group_label(cl_strbuf *b, const char *grp)
{
    cl_strbuf l = {0};
    int quoted = 0;
    for (const char *c = grp; *c; c++) {
        if (*c == '"') quoted = !quoted;
        else if (!quoted && (*c == '{' || *c == '}')) continue;
        else if (!quoted && *c == ':') cl_strbuf_add(&l, "=");
        else if (!quoted && *c == ',') cl_strbuf_add(&l, ", ");
        else cl_strbuf_addf(&l, "%c", *c);
    }
    const char *s = cl_strbuf_str(&l);
    cl_json_text(b, s && s[0] ? s : "(every job)");
    cl_strbuf_free(&l);
}

static void write_summary(cl_strbuf *b, const cl_report_values *v)
{
    cl_welford w = {0};
    for (size_t k = 0; k < v->n; k++) cl_welford_add(&w, v->v[k]);
    cl_strbuf_addf(b, "{\"n\":%zu,\"mean\":", v->n);
    cl_json_number(b, v->n ? w.mean : NAN);
    cl_strbuf_add(b, ",\"std\":");
    cl_json_number(b, v->n > 1 ? cl_welford_std(&w) : NAN);
    cl_strbuf_add(b, ",\"sem\":");
    cl_json_number(b, v->n > 1 ? cl_welford_sem(&w) : NAN);
    cl_strbuf_add(b, ",\"values\":[");
    for (size_t k = 0; k < v->n; k++) {
        cl_strbuf_add(b, k ? "," : "");
        cl_json_number(b, v->v[k]);
    }
    cl_strbuf_add(b, "]}");
}

static double mean_of(const cl_report_values *v)
{
    double s = 0;
    for (size_t k = 0; k < v->n; k++) s += v->v[k];
    return v->n ? s / (double)v->n : NAN;
}

static void write_groups(cl_report *r, cl_strbuf *b)
{
    cl_strbuf_add(b, ",\n\"groups\":[");
    for (size_t k = 0; k < r->ngroups; k++) {
        const cl_report_group *g = &r->groups[k];
        cl_strbuf_addf(b, "%s\n{\"sweep\":", k ? "," : "");
        cl_json_text(b, g->sweep);
        cl_strbuf_addf(b, ",\"index\":%zu,\"label\":", k);
        group_label(b, g->grp);
        cl_strbuf_add(b, ",\"params\":");
        cl_json_text(b, g->grp);
        cl_strbuf_addf(b, ",\"jobs\":%d,\"done\":%d,\"render\":", g->jobs, g->done);
        cl_json_text(b, g->render_file);
        if (g->render_file) cl_strbuf_addf(b, ",\"render_job\":%lld", (long long)g->render_job);
        else cl_strbuf_add(b, ",\"render_job\":null");
        cl_strbuf_add(b, ",\"summaries\":{");
        for (int q = 0; q < CL_REPORT_SUMMARIES; q++) {
            cl_strbuf_addf(b, "%s\"%s\":", q ? "," : "", SUMMARY_NAMES[q]);
            write_summary(b, &g->summary[q]);
        }
        cl_strbuf_add(b, "}}");
    }
    cl_strbuf_add(b, "],\n\"summary_units\":{\"k_g\":\"1/h\",\"rho_rate_bulk\":\"1/h\","
                     "\"rho_rate_paper\":\"1/h\",\"rho_rate_flux\":\"1/h\",\"gamma\":\"\"}");
}

/* ---- the profiles ---- */

/* the ensembles being accumulated, one pass over the slice rows: a hash table keyed by
   (group, target, slice, observable), each entry Welford's sums over the seeds */
typedef struct {
    size_t group;
    double target, coord;
    long slice;
    int obs; /* index into names */
    int used;
    cl_welford acc;
} ens_entry;

typedef struct {
    cl_report *r;
    size_t sweep; /* the index of the sweep whose slice rows these are */
    ens_entry *e;
    size_t cap, n; /* cap: a power of two */
    char names[64][32]; /* the observables seen */
    int nnames, last;
    cl_error *err;
} ens_table;

static int observable_index(ens_table *t, const char *name)
{
    if (t->last < t->nnames && !strcmp(t->names[t->last], name)) return t->last;
    for (int k = 0; k < t->nnames; k++)
        if (!strcmp(t->names[k], name)) return t->last = k;
    if (t->nnames == 64 || strlen(name) >= sizeof t->names[0]) return -1;
    snprintf(t->names[t->nnames], sizeof t->names[0], "%s", name);
    return t->last = t->nnames++;
}

static size_t entry_hash(size_t group, double target, long slice, int obs)
{
    uint64_t bits;
    memcpy(&bits, &target, sizeof bits);
    uint64_t h = (uint64_t)group * 0x9e3779b97f4a7c15ull ^ bits * 0xbf58476d1ce4e5b9ull ^
                 (uint64_t)slice * 0x94d049bb133111ebull ^ (uint64_t)obs;
    return (size_t)(h ^ (h >> 31));
}

static ens_entry *entry_of(ens_table *t, size_t group, double target, long slice, int obs)
{
    size_t m = t->cap - 1, k = entry_hash(group, target, slice, obs) & m;
    for (;; k = (k + 1) & m) {
        ens_entry *e = &t->e[k];
        if (!e->used ||
            (e->group == group && e->target == target && e->slice == slice && e->obs == obs))
            return e;
    }
}

static int table_grow(ens_table *t)
{
    ens_table bigger = *t;
    bigger.cap = t->cap ? 2 * t->cap : 4096;
    if (!(bigger.e = calloc(bigger.cap, sizeof *bigger.e))) return -1;
    for (size_t k = 0; k < t->cap; k++)
        if (t->e[k].used)
            *entry_of(&bigger, t->e[k].group, t->e[k].target, t->e[k].slice, t->e[k].obs) = t->e[k];
    free(t->e);
    *t = bigger;
    return 0;
}

/* done job `job` as read for sweep k (with its group in that sweep) */
static const cl_report_done_job *done_job(const cl_report *r, int64_t job, size_t k)
{
    size_t lo = 0, hi = r->ndone;
    while (lo < hi) {
        size_t mid = (lo + hi) / 2;
        const cl_report_done_job *d = &r->done[mid];
        if (d->job < job || (d->job == job && d->sweep < k)) lo = mid + 1;
        else hi = mid;
    }
    return lo < r->ndone && r->done[lo].job == job && r->done[lo].sweep == k ? &r->done[lo] : NULL;
}

static int add_slice(void *ctx, const cl_report_slice *s)
{
    ens_table *t = ctx;
    const cl_report_done_job *d = done_job(t->r, s->job, t->sweep);
    int obs = observable_index(t, s->observable);
    if (!d || obs < 0 || !isfinite(s->target)) return 0; /* not a job read, or an odd name */
    if (2 * (t->n + 1) > t->cap && table_grow(t))
        return cl_fail(t->err, CL_ENOMEM, "out of memory writing the report");
    ens_entry *e = entry_of(t, d->group, s->target, s->slice, obs);
    if (!e->used) {
        *e = (ens_entry){.group = d->group,
                         .target = s->target,
                         .coord = s->coord,
                         .slice = s->slice,
                         .obs = obs,
                         .used = 1};
        t->n++;
    }
    if (cl_ensemble_takes(s->observable, s->n)) cl_welford_add(&e->acc, s->value);
    return 0;
}

typedef struct {
    size_t group;
    double target, coord, seeds, mean, sem;
    long slice;
    const char *observable;
} ens_row;

static int by_profile(const void *pa, const void *pb)
{
    const ens_row *a = pa, *b = pb;
    if (a->group != b->group) return a->group < b->group ? -1 : 1;
    if (a->target != b->target) return a->target < b->target ? -1 : 1;
    int c = strcmp(a->observable, b->observable);
    if (c) return c;
    return a->slice < b->slice ? -1 : a->slice > b->slice;
}

/* what the profiles of a group need from its scene */
typedef struct {
    int ok;
    cl_geometry geometry;
    double wall_radius;
    double coverages[16];
    int ncoverages;
} group_scene;

static group_scene scene_of(const cl_report_group *g)
{
    group_scene s = {0};
    cl_ydoc doc;
    cl_scene sc;
    cl_error e;
    if (cl_ydoc_load_string(&doc, g->scene, "(job scene)", &e)) return s;
    int rc = cl_scene_decode(&sc, &doc, &e);
    cl_ydoc_free(&doc);
    if (rc) return s;
    s.ok = 1;
    s.geometry = cl_scene_geometry(&sc);
    s.wall_radius = sc.wall.radius;
    s.ncoverages = sc.analysis.ncoverages;
    memcpy(s.coverages, sc.analysis.coverages, sizeof s.coverages);
    cl_scene_free(&sc);
    return s;
}

/* the theory's value of observable at x, NaN where it has none or does not hold */
static double theory_value(const group_scene *s, const char *observable, double x, double k_g,
                           double rho_rate)
{
    cl_theory_point p = cl_theory_at(s->geometry, x, k_g, rho_rate, s->wall_radius);
    if (!strcmp(observable, cl_frame_q_name((int)s->geometry, CL_Q_S)))
        return p.valid ? p.s_pred : NAN;
    return !strcmp(observable, cl_frame_q_name((int)s->geometry, CL_Q_VEL1)) ? p.velocity : NAN;
}

static void number_array(cl_strbuf *b, const ens_row *v, size_t n, int which)
{
    cl_strbuf_add(b, "[");
    for (size_t k = 0; k < n; k++) {
        const double x[4] = {v[k].coord, v[k].mean, v[k].sem, v[k].seeds};
        cl_strbuf_add(b, k ? "," : "");
        cl_json_number(b, x[which]);
    }
    cl_strbuf_add(b, "]");
}

static void write_theory(cl_strbuf *b, const group_scene *s, const cl_report_group *g,
                         const ens_row *v, size_t n)
{
    double k_g = mean_of(&g->summary[0]), rho = mean_of(&g->summary[1]);
    if (!isfinite(rho)) rho = 0;
    int any = 0;
    for (size_t k = 0; s->ok && isfinite(k_g) && k < n; k++)
        any |= isfinite(theory_value(s, v[0].observable, v[k].coord, k_g, rho));
    if (!any) {
        cl_strbuf_add(b, "null");
        return;
    }
    cl_strbuf_add(b, "{\"x\":");
    number_array(b, v, n, 0);
    cl_strbuf_add(b, ",\"y\":[");
    for (size_t k = 0; k < n; k++) {
        cl_strbuf_add(b, k ? "," : "");
        cl_json_number(b, theory_value(s, v[0].observable, v[k].coord, k_g, rho));
    }
    cl_strbuf_addf(b, "],\"label\":\"strain-element theory (k_g %.4g/h, rho_dot/rho %.4g/h)\"}",
                   k_g, rho);
}

/* an observable's unit and what it is (slice means; _aw: area-weighted) */
static void describe(cl_strbuf *b, const group_scene *s, const char *observable)
{
    const char *unit = NULL, *doc = NULL;
    int g = s->ok ? (int)s->geometry : (int)CL_GEOM_UNCONFINED, aw = 0;
    for (int q = 0; q < CL_NQ && !unit; q++) {
        int plain = !strcmp(observable, cl_frame_q_name(g, q));
        aw = !plain && !strcmp(observable, cl_frame_q_name_aw(g, q));
        if (plain || aw) {
            unit = cl_frame_q_unit(g, q);
            doc = cl_frame_q_doc(q);
        }
    }
    if (!unit && !strcmp(observable, "rho_local")) {
        unit = "";
        doc = "local density: the area the cells cover over the slice's area";
    }
    if (!unit && !strcmp(observable, "rho_rate_cap")) {
        unit = "1/h";
        doc = "rho_dot/rho of the polar cap down to the slice, from its area budget";
    }
    cl_strbuf_add(b, ",\"unit\":");
    cl_json_text(b, unit);
    cl_strbuf_add(b, ",\"doc\":");
    if (doc && aw) {
        char *d = cl_strdupf("%s (area-weighted mean)", doc);
        cl_json_text(b, d ? d : doc);
        free(d);
    } else cl_json_text(b, doc);
}

static int is_coverage(const group_scene *s, double target)
{
    for (int k = 0; k < s->ncoverages; k++)
        if (fabs(s->coverages[k] - target) < 1e-9) return 1;
    return 0;
}

/* one profile: a group's rows of one target and observable, by slice */
static void write_profile(cl_report *r, cl_strbuf *b, const group_scene *s, const ens_row *v,
                          size_t n, int frame)
{
    const cl_report_group *g = &r->groups[v[0].group];
    cl_strbuf_add(b, r->nprofiles ? ",\n{\"sweep\":" : "\n{\"sweep\":");
    cl_json_text(b, g->sweep);
    cl_strbuf_addf(b, ",\"group\":%zu,\"frame\":%d,\"target\":", v[0].group, frame);
    cl_json_number(b, v[0].target);
    cl_strbuf_addf(b, ",\"target_kind\":\"%s\",\"observable\":",
                   is_coverage(s, v[0].target) ? "coverage" : "time");
    cl_json_text(b, v[0].observable);
    describe(b, s, v[0].observable);
    cl_strbuf_addf(
        b, ",\"coord\":\"%s\",\"coord_unit\":\"%s\",\"x\":", cl_frame_coord_name((int)s->geometry),
        s->geometry == CL_GEOM_SPHERE ? "rad" : "um");
    number_array(b, v, n, 0);
    cl_strbuf_add(b, ",\"mean\":");
    number_array(b, v, n, 1);
    cl_strbuf_add(b, ",\"sem\":");
    number_array(b, v, n, 2);
    cl_strbuf_add(b, ",\"seeds\":");
    number_array(b, v, n, 3);
    cl_strbuf_add(b, ",\"theory\":");
    write_theory(b, s, g, v, n);
    cl_strbuf_add(b, "}");
    r->nprofiles++;
}

static int by_value(const void *pa, const void *pb)
{
    double a = *(const double *)pa, b = *(const double *)pb;
    return a < b ? -1 : a > b;
}

/* the index of target among the sweep's distinct targets (sorted, nt of them) */
static int frame_of(const double *targets, size_t nt, double target)
{
    size_t k = 0;
    while (k < nt && targets[k] != target) k++;
    return (int)k;
}

static void write_profiles_of(cl_report *r, cl_strbuf *b, ens_row *v, size_t n)
{
    qsort(v, n, sizeof *v, by_profile);
    double *targets = malloc((n ? n : 1) * sizeof *targets);
    size_t nt = 0;
    for (size_t k = 0; targets && k < n; k++) targets[nt++] = v[k].target;
    if (targets) qsort(targets, nt, sizeof *targets, by_value);
    size_t u = 0;
    for (size_t k = 0; k < nt; k++)
        if (!u || targets[k] != targets[u - 1]) targets[u++] = targets[k];
    group_scene s = {0};
    size_t scene_group = (size_t)-1;
    for (size_t a = 0; a < n;) {
        size_t z = a + 1;
        while (z < n && v[z].group == v[a].group && v[z].target == v[a].target &&
               !strcmp(v[z].observable, v[a].observable))
            z++;
        if (v[a].group != scene_group) {
            scene_group = v[a].group;
            s = scene_of(&r->groups[scene_group]);
        }
        write_profile(r, b, &s, v + a, z - a, targets ? frame_of(targets, u, v[a].target) : -1);
        a = z;
    }
    free(targets);
}

/* the ensembles of one sweep's groups, as rows with their mean and standard error */
static int sweep_profiles(cl_report *r, cl_strbuf *b, size_t k)
{
    ens_table t = {.r = r, .sweep = k, .err = r->err};
    int rc = cl_jobs_each_done_slice(r->db, r->sweeps[k].name, add_slice, &t, r->err);
    ens_row *v = rc ? NULL : malloc((t.n ? t.n : 1) * sizeof *v);
    if (!rc && !v) rc = cl_fail(r->err, CL_ENOMEM, "out of memory writing the report");
    size_t n = 0;
    for (size_t k = 0; !rc && k < t.cap; k++) {
        const ens_entry *e = &t.e[k];
        if (!e->used || e->acc.n == 0) continue;
        v[n++] = (ens_row){.group = e->group,
                           .target = e->target,
                           .coord = e->coord,
                           .seeds = e->acc.n,
                           .mean = e->acc.mean,
                           .sem = cl_welford_sem(&e->acc),
                           .slice = e->slice,
                           .observable = t.names[e->obs]};
    }
    if (!rc) write_profiles_of(r, b, v, n);
    free(v);
    free(t.e);
    return rc;
}

static int write_profiles(cl_report *r, cl_strbuf *b)
{
    cl_strbuf_add(b, ",\n\"profiles\":[");
    int rc = 0;
    for (size_t k = 0; !rc && k < r->nsweeps; k++) rc = sweep_profiles(r, b, k);
    cl_strbuf_add(b, "]");
    return rc;
}

int cl_report_write_science(cl_report *r, cl_strbuf *b)
{
    write_groups(r, b);
    return write_profiles(r, b);
}

/* ---- pictures ---- */

/* a picture of the group's job at DIR/render/group-K.png; a job whose result cannot be drawn
   (its path read back from the database is refused unless it lies under the database's runs/:
   base/runpath.h) has none, and log says why */
static void render_group(cl_report *r, cl_report_group *g, size_t k, const char *dir)
{
    group_scene s = scene_of(g);
    cl_render_opts ro = {.color = CL_COLOR_S, .size = 480};
    cl_view_parse(s.ok && s.geometry == CL_GEOM_SPHERE ? "+x" : "top", ro.view);
    char *name = cl_strdupf("render/group-%zu.png", k), *out = cl_strdupf("%s/%s", dir, name);
    char *folder = cl_db_folder_dup(r->o->db_path),
         *row = cl_strdupf("job %lld", (long long)g->render_job);
    char *result = NULL;
    cl_render_done d = {0};
    cl_error e;
    cl_error_clear(&e);
    int ok = name && out && folder && row &&
             cl_runpath_resolve(folder, g->render_result, 0, row, &result, &e) == 0;
    cl_render_request q = {result, "last", out, NULL, ro};
    if (ok && cl_render_frames(&q, &d, &e) == 0) {
        g->render_file = name;
        name = NULL;
        r->nrenders++;
    } else if (r->o->log) {
        char why[600];
        cl_error_format(&e, why, sizeof why);
        fprintf(r->o->log, "colony report: no picture of job %lld: %s\n", (long long)g->render_job,
                name && out ? why : "out of memory");
    }
    cl_render_done_free(&d);
    free(name);
    free(out);
    free(folder);
    free(row);
    free(result);
}

int cl_report_render(cl_report *r, const char *dir)
{
    int made = 0;
    for (size_t k = 0; k < r->ngroups && made < r->o->renders; k++)
        if (r->groups[k].render_result) {
            render_group(r, &r->groups[k], k, dir);
            made++;
        }
    return 0;
}
