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

typedef struct {
    size_t group;
    double target, coord, seeds, mean, sem;
    long slice;
    char observable[32];
} ens_row;

typedef struct {
    cl_report *r;
    size_t first, end; /* the sweep's groups: [first, end) */
    size_t at; /* the group last matched */
    ens_row *v;
    size_t n, cap;
} ens_rows;

static int find_group(ens_rows *e, const char *grp)
{
    const cl_report_group *g = e->r->groups;
    if (e->at < e->end && !strcmp(g[e->at].grp, grp)) return 0;
    for (size_t k = e->first; k < e->end; k++)
        if (!strcmp(g[k].grp, grp)) {
            e->at = k;
            return 0;
        }
    return -1;
}

static int keep_row(void *ctx, const cl_ensemble_row *row, cl_error *err)
{
    ens_rows *e = ctx;
    if (find_group(e, row->grp) != 0) return 0; /* a group none of whose jobs were read */
    if (e->n == e->cap) {
        size_t cap = e->cap ? 2 * e->cap : 256;
        ens_row *v = realloc(e->v, cap * sizeof *v);
        if (!v) return cl_fail(err, CL_ENOMEM, "out of memory writing the report");
        e->v = v;
        e->cap = cap;
    }
    ens_row *w = &e->v[e->n++];
    *w = (ens_row){.group = e->at,
                   .target = row->target,
                   .coord = row->coord,
                   .seeds = row->seeds,
                   .mean = row->mean,
                   .sem = row->sem,
                   .slice = row->slice};
    snprintf(w->observable, sizeof w->observable, "%s", row->observable);
    return 0;
}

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

static const char *coord_name(cl_geometry g)
{
    return g == CL_GEOM_SPHERE ? "theta" : g == CL_GEOM_CHANNEL ? "x" : "r";
}

/* the theory's value of observable at x, NaN where it has none or does not hold */
static double theory_value(const group_scene *s, const char *observable, double x, double k_g,
                           double rho_rate)
{
    cl_theory_point p = cl_theory_at(s->geometry, x, k_g, rho_rate, s->wall_radius);
    if (!strcmp(observable, "S")) return p.valid ? p.s_pred : NAN;
    const char *vel = s->geometry == CL_GEOM_SPHERE    ? "theta_dot"
                      : s->geometry == CL_GEOM_CHANNEL ? "v_x"
                                                       : "v_r";
    return !strcmp(observable, vel) ? p.velocity : NAN;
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
    cl_strbuf_addf(b, ",\"coord\":\"%s\",\"coord_unit\":\"%s\",\"x\":", coord_name(s->geometry),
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

static void write_profiles_of(cl_report *r, cl_strbuf *b, ens_rows *e)
{
    qsort(e->v, e->n, sizeof *e->v, by_profile);
    group_scene s = {0};
    size_t scene_group = (size_t)-1;
    int frame = 0;
    for (size_t a = 0; a < e->n;) {
        size_t z = a + 1;
        while (z < e->n && e->v[z].group == e->v[a].group && e->v[z].target == e->v[a].target &&
               !strcmp(e->v[z].observable, e->v[a].observable))
            z++;
        if (e->v[a].group != scene_group) {
            scene_group = e->v[a].group;
            s = scene_of(&r->groups[scene_group]);
            frame = 0;
        } else if (e->v[a].target != e->v[a - 1].target) frame++;
        write_profile(r, b, &s, e->v + a, z - a, frame);
        a = z;
    }
}

static int write_profiles(cl_report *r, cl_strbuf *b)
{
    cl_strbuf_add(b, ",\n\"profiles\":[");
    int rc = 0;
    for (size_t k = 0; !rc && k < r->nsweeps; k++) {
        ens_rows e = {.r = r};
        while (e.first < r->ngroups && strcmp(r->groups[e.first].sweep, r->sweeps[k].name))
            e.first++;
        e.end = e.at = e.first;
        while (e.end < r->ngroups && !strcmp(r->groups[e.end].sweep, r->sweeps[k].name)) e.end++;
        rc = cl_each_ensemble(r->db, r->sweeps[k].name, keep_row, &e, r->err);
        if (!rc) write_profiles_of(r, b, &e);
        free(e.v);
    }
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
   has none, and log says why */
static void render_group(cl_report *r, cl_report_group *g, size_t k, const char *dir)
{
    group_scene s = scene_of(g);
    cl_render_opts ro = {.color = CL_COLOR_S, .size = 480};
    cl_view_parse(s.ok && s.geometry == CL_GEOM_SPHERE ? "+x" : "top", ro.view);
    char *name = cl_strdupf("render/group-%zu.png", k), *out = cl_strdupf("%s/%s", dir, name);
    cl_render_request q = {g->render_result, "last", out, NULL, ro};
    cl_render_done d = {0};
    cl_error e;
    cl_error_clear(&e);
    if (name && out && cl_render_frames(&q, &d, &e) == 0) {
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
