/* precision.c: precision targets checked at submit, decided as their pilots
 * finish, and reported (precision.h). */
#include "precision.h"
#include "aggregate.h"
#include "collect_checks.h"
#include "../analysis/frame.h"
#include "../analysis/precision.h"
#include "../base/strbuf.h"
#include "../base/textsafe.h"
#include "../input/scene_yaml.h"
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static int near(double a, double b)
{
    return fabs(a - b) <= CL_OUTCOME_TARGET_TOLERANCE * fmax(1.0, fabs(b));
}

/* "a, b, c" of the first n names or numbers, within a short buffer */
static void list_names(char *out, size_t size, const char *const *names, int n)
{
    size_t used = 0;
    out[0] = 0;
    for (int k = 0; k < n && used + 1 < size; k++)
        used += (size_t)snprintf(out + used, size - used, "%s%s", k ? ", " : "", names[k]);
}

static int fail_at(const cl_precision *t, cl_sweep_at at, cl_error *err, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static int fail_at(const cl_precision *t, cl_sweep_at at, cl_error *err, const char *fmt, ...)
{
    char msg[900];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return cl_fail_at(err, CL_EINPUT, t->file, at.line, at.column, "%s", msg);
}

/* whether the scene's time cadence takes a frame at t (h) */
static int on_cadence(const cl_outcome_expect *an, double t)
{
    double every = an->s.every, k = every > 0 ? t / every : NAN;
    return every > 0 && near(k, nearbyint(k)) &&
           !(an->s.until > 0 && t > an->s.until * (1 + CL_OUTCOME_TARGET_TOLERANCE));
}

/* a target value both a coverage frame and a time frame have: the database keeps both under
   the same target (slice_stats.target), so their slices cannot be told apart */
static int check_unambiguous(const cl_precision *t, const cl_outcome_expect *an, cl_error *err)
{
    int coverage = 0;
    for (int k = 0; k < an->s.ncoverages; k++) coverage |= near(an->coverages[k], t->frame);
    if (!coverage || !on_cadence(an, t->frame)) return 0;
    return fail_at(t, t->at_frame, err,
                   "the scene analyses both at coverage %g and at time %g h (analysis.every), "
                   "which its slice rows keep under one target: take another frame, or drop one "
                   "of the two from the scene's analysis",
                   t->frame, t->frame);
}

static int check_frame(const cl_precision *t, const cl_outcome_expect *an, cl_error *err)
{
    if (!t->by_time) {
        for (int k = 0; k < an->s.ncoverages; k++)
            if (near(an->coverages[k], t->frame)) return check_unambiguous(t, an, err);
        char list[300] = "none";
        size_t used = 0;
        for (int k = 0; k < an->s.ncoverages && used + 1 < sizeof list; k++)
            used += (size_t)snprintf(list + used, sizeof list - used, "%s%g", k ? ", " : "",
                                     an->coverages[k]);
        return fail_at(t, t->at_frame, err,
                       "the scene analyses no frame at coverage %g (its analysis.coverages: %s)",
                       t->frame, list);
    }
    double every = an->s.every, k = every > 0 ? t->frame / every : NAN;
    if (!(every > 0))
        return fail_at(t, t->at_frame, err,
                       "the scene analyses no frames by time (no analysis.every): a frame "
                       "{time: T} needs one");
    if (!near(k, nearbyint(k)))
        return fail_at(t, t->at_frame, err,
                       "the scene analyses every %g h, so never at %g h (a multiple of %g h is)",
                       every, t->frame, every);
    if (an->s.until > 0 && t->frame > an->s.until * (1 + CL_OUTCOME_TARGET_TOLERANCE))
        return fail_at(t, t->at_frame, err,
                       "the scene stops at %g h (stop.time), before the frame at %g h", an->s.until,
                       t->frame);
    return check_unambiguous(t, an, err);
}

static int check_slices(const cl_precision *t, const cl_scene *sc, const cl_outcome_expect *an,
                        cl_error *err)
{
    int free_colony = cl_scene_geometry(sc) == CL_GEOM_UNCONFINED;
    if (free_colony &&
        (t->slices_kind == CL_SLICES_UPPER_HALF || t->slices_kind == CL_SLICES_LOWER_HALF))
        return fail_at(t, t->at_slices, err,
                       "a free colony's rings have no fixed count, so no upper or lower half: "
                       "give all or {from: A, to: B}");
    if (t->slices_kind == CL_SLICES_RANGE && t->slice_to >= an->s.slices)
        return fail_at(t, t->at_slices, err,
                       "slice %ld is out of range: the scene's frames have %ld slices (0 to %ld)",
                       t->slice_to, an->s.slices, an->s.slices - 1);
    if ((t->slices_kind == CL_SLICES_UPPER_HALF || t->slices_kind == CL_SLICES_LOWER_HALF) &&
        an->s.slices < 2)
        return fail_at(t, t->at_slices, err,
                       "the scene's frames have %ld slice%s: no half of them to take", an->s.slices,
                       an->s.slices == 1 ? "" : "s");
    return 0;
}

int cl_precision_check(const cl_precision *t, const cl_scene *sc, cl_error *err)
{
    cl_outcome_expect an;
    cl_outcome_expect_of(sc, &an);
    if (!an.s.analysed)
        return fail_at(t, t->at, err,
                       "the scene analyses no frames (it has no analysis): a precision target "
                       "needs the slice means of an analysed frame");
    for (int k = 0; k < t->nobservables; k++) {
        int found = 0;
        for (int c = 0; c < an.s.nobservables; c++)
            found |= !strcmp(an.observables[c], t->observables[k]);
        if (!found) {
            char list[400];
            list_names(list, sizeof list, an.observables, an.s.nobservables);
            return fail_at(t, t->at_observable[k], err,
                           "'%s' is not a column of this scene's slice tables (analysis."
                           "observables gives: %s)",
                           t->observables[k], list);
        }
    }
    int rc = check_frame(t, &an, err);
    return rc ? rc : check_slices(t, sc, &an, err);
}

void cl_precision_slice_range(const cl_precision *t, const cl_scene *sc, long *from, long *to)
{
    long k = cl_scene_geometry(sc) == CL_GEOM_UNCONFINED ? LONG_MAX : sc->analysis.slices;
    *from = 0;
    *to = k == LONG_MAX ? LONG_MAX : k - 1;
    if (t->slices_kind == CL_SLICES_UPPER_HALF) *to = k / 2 - 1;
    else if (t->slices_kind == CL_SLICES_LOWER_HALF) *from = (k + 1) / 2;
    else if (t->slices_kind == CL_SLICES_RANGE) *from = t->slice_from, *to = t->slice_to;
}

/* ---- a group's slices over its done jobs ---- */

typedef struct {
    const char *grp;
    const cl_precision *t;
    long from, to;
    cl_precision_slice *v;
    char (*label)[48];
    size_t n, cap;
} slice_set;

static int take_row(void *ctx, const cl_ensemble_row *r, cl_error *err)
{
    slice_set *s = ctx;
    if (strcmp(r->grp, s->grp) || !near(r->target, s->t->frame) || r->slice < s->from ||
        r->slice > s->to)
        return 0;
    int obs = -1;
    for (int k = 0; k < s->t->nobservables; k++)
        if (!strcmp(r->observable, s->t->observables[k])) obs = k;
    if (obs < 0) return 0;
    if (s->n == s->cap) {
        size_t cap = s->cap ? 2 * s->cap : 64;
        cl_precision_slice *v = realloc(s->v, cap * sizeof *v);
        if (v) s->v = v;
        char(*l)[48] = v ? realloc(s->label, cap * sizeof *l) : NULL;
        if (!v || !l) return cl_fail(err, CL_ENOMEM, "out of memory reading an ensemble");
        s->label = l;
        s->cap = cap;
    }
    s->v[s->n] = (cl_precision_slice){(long)r->seeds, r->mean, r->std};
    snprintf(s->label[s->n], sizeof s->label[0], "%.31s slice %ld", r->observable, r->slice);
    s->n++;
    return 0;
}

/* The group's target, read back from the database, and the slices its scene has. */
typedef struct {
    cl_precision t;
    long from, to;
} group_target;

static int read_target(cl_db *db, const cl_precision_group *g, group_target *gt, cl_error *err)
{
    char name[300];
    cl_text_shown sh = {0};
    snprintf(name, sizeof name, "%s: precision_groups.target of sweep %s, group %.120s", db->path,
             g->sweep, cl_text_show(&sh, g->grp));
    cl_text_shown_free(&sh);
    int rc = cl_precision_parse_json(g->target, name, &gt->t, err);
    if (rc) return rc;
    free(gt->t.json);
    gt->t.json = NULL;
    if (gt->t.pilot != g->pilot || gt->t.max != g->max || gt->t.first_seed != g->first_seed)
        return cl_fail_at(err, CL_EINPUT, name, 0, 0,
                          "the row's seeds (first %lld, pilot %ld, max %ld) disagree with its "
                          "target's (first %lld, pilot %ld, max %ld)",
                          g->first_seed, g->pilot, g->max, gt->t.first_seed, gt->t.pilot,
                          gt->t.max);
    char *scene = NULL;
    if ((rc = cl_jobs_group_scene(db, g->sweep, g->grp, &scene, err)) != 0) return rc;
    if (!scene) return cl_fail_at(err, CL_EINPUT, name, 0, 0, "the group has no job");
    cl_ydoc doc;
    cl_scene sc;
    if ((rc = cl_ydoc_load_string(&doc, scene, "jobs.scene", err)) == 0) {
        rc = cl_scene_decode(&sc, &doc, err);
        cl_ydoc_free(&doc);
        if (!rc) {
            rc = cl_precision_check(&gt->t, &sc, err);
            cl_precision_slice_range(&gt->t, &sc, &gt->from, &gt->to);
            cl_scene_free(&sc);
        }
    }
    free(scene);
    return rc;
}

static int group_slices(cl_db *db, const cl_precision_group *g, const group_target *gt,
                        slice_set *s, cl_error *err)
{
    *s = (slice_set){.grp = g->grp, .t = &gt->t, .from = gt->from, .to = gt->to};
    return cl_each_ensemble(db, g->sweep, take_row, s, err);
}

static void slice_set_free(slice_set *s)
{
    free(s->v);
    free(s->label);
}

/* why the group takes d->seeds seeds, in a line */
static void describe(const slice_set *s, const cl_precision_decision *d, const group_target *gt,
                     long pilot, long max, char *out, size_t size)
{
    cl_strbuf b = {0};
    if (d->setter < 0)
        cl_strbuf_addf(&b,
                       "no slice of the target could be estimated from the %ld pilot seeds: "
                       "the most allowed, %ld",
                       pilot, max);
    else {
        const cl_precision_slice *w = &s->v[d->setter];
        double goal = cl_precision_goal(w, gt->t.error, gt->t.relative);
        if (d->unmet)
            cl_strbuf_addf(&b,
                           "cannot be met within %ld seeds: %s needs %.0f (s = %.4g, goal %.4g)",
                           max, s->label[d->setter], d->wanted, w->std, goal);
        else if (d->seeds == pilot && d->wanted < (double)pilot)
            cl_strbuf_addf(&b,
                           "the pilot's %ld seeds meet it (the most any slice needs: %s, %.0f; "
                           "s = %.4g, goal %.4g)",
                           pilot, s->label[d->setter], d->wanted, w->std, goal);
        else
            cl_strbuf_addf(&b, "%ld seeds for %s (s = %.4g over %ld pilot seeds, goal %.4g)",
                           d->seeds, s->label[d->setter], w->std, w->seeds, goal);
    }
    if (d->sparse)
        cl_strbuf_addf(&b, "; %ld slice%s too sparse to estimate left out (first: %s)", d->sparse,
                       d->sparse == 1 ? "" : "s", s->label[d->first_sparse]);
    if (d->near_zero)
        cl_strbuf_addf(&b,
                       "; %ld slice%s with a mean within 2 standard errors of 0 left out of "
                       "the relative target (first: %s)",
                       d->near_zero, d->near_zero == 1 ? "" : "s", s->label[d->first_near_zero]);
    char *t = cl_strbuf_take(&b);
    snprintf(out, size, "%s", t ? t : "(out of memory)");
    free(t);
}

static void group_label(const cl_precision_group *g, const cl_precision_groups *l, char *out,
                        size_t size);

/* one group whose pilot is done: decided and settled (label: how to name it) */
static int decide(cl_db *db, const cl_precision_group *g, const char *label, FILE *report,
                  cl_precision_counts *c, cl_error *err)
{
    group_target gt;
    int rc = read_target(db, g, &gt, err);
    if (rc) return rc;
    slice_set s;
    if ((rc = group_slices(db, g, &gt, &s, err)) != 0) {
        slice_set_free(&s);
        return rc;
    }
    cl_precision_decision d;
    cl_precision_decide(s.v, s.n, g->pilot, g->max, gt.t.error, gt.t.relative, &d);
    char why[900];
    describe(&s, &d, &gt, g->pilot, g->max, why, sizeof why);
    slice_set_free(&s);
    long added = 0;
    int settled = 0;
    if ((rc = cl_jobs_precision_settle(db, g->sweep, g->grp, d.seeds, why, &added, &settled,
                                       err)) != 0)
        return rc;
    if (!settled) return 0; /* decided elsewhere meanwhile, or its pilot changed: next time */
    c->decided++;
    c->added += (size_t)added;
    if (report) {
        cl_text_shown sh = {0};
        fprintf(report, "colony: sweep %s, group %s: %ld seeds, %ld more job%s: %s\n",
                cl_text_show(&sh, g->sweep), cl_text_show(&sh, label), d.seeds, added,
                added == 1 ? "" : "s", why);
        cl_text_shown_free(&sh);
    }
    return 0;
}

int cl_precision_advance(cl_db *db, const char *sweep, FILE *report, FILE *warn,
                         cl_precision_counts *counts, cl_error *err)
{
    memset(counts, 0, sizeof *counts);
    cl_precision_groups l;
    int rc = cl_jobs_precision_groups(db, sweep, &l, err);
    for (size_t k = 0; !rc && k < l.n; k++) {
        const cl_precision_group *g = &l.v[k];
        if (g->seeds >= 0) continue;
        if (g->failed) counts->blocked++;
        else if (g->done < g->pilot || g->waiting) {
            counts->waiting++;
            counts->running += g->running > 0;
        } else {
            cl_error e;
            cl_error_clear(&e);
            char label[300];
            group_label(g, &l, label, sizeof label);
            int r = decide(db, g, label, report, counts, &e);
            if (r == CL_EINPUT) { /* damaged in the database: named, the group left undecided */
                if (warn) {
                    char msg[1200];
                    cl_error_format(&e, msg, sizeof msg);
                    fprintf(warn, "colony: %s\n", msg);
                }
                counts->blocked++;
            } else if (r) {
                *err = e;
                rc = r;
            }
        }
    }
    cl_precision_groups_free(&l);
    return rc;
}

/* ---- status ---- */

/* the slice sets of one sweep's groups, sorted by group as the database sorts them */
typedef struct {
    slice_set *sets;
    size_t n;
} set_index;

static int take_row_of_any(void *ctx, const cl_ensemble_row *r, cl_error *err)
{
    const set_index *x = ctx;
    size_t lo = 0, hi = x->n;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        int c = strcmp(r->grp, x->sets[mid].grp);
        if (c == 0) return x->sets[mid].t ? take_row(&x->sets[mid], r, err) : 0;
        if (c < 0) hi = mid;
        else lo = mid + 1;
    }
    return 0;
}

/* where group g stands, from its target and its done jobs' slices */
static void group_status(const cl_precision_group *g, const group_target *gt, const slice_set *s,
                         cl_precision_status *st)
{
    st->error = gt->t.error;
    st->relative = gt->t.relative;
    if (s->n == 0 || g->done < 2) return;
    double worst = -1;
    for (size_t i = 0; i < s->n; i++) {
        double goal = cl_precision_goal(&s->v[i], gt->t.error, gt->t.relative),
               ratio = cl_precision_reached(&s->v[i]) / goal;
        if (isfinite(ratio) && ratio > worst) {
            worst = ratio;
            st->reached = cl_precision_reached(&s->v[i]);
            st->goal = goal;
            snprintf(st->worst, sizeof st->worst, "%s", s->label[i]);
        }
    }
    if (g->seeds >= 0) st->projected = g->seeds; /* decided: what runs */
    else { /* a preview: the rule over the pilot seeds done so far */ cl_precision_decision d;
        cl_precision_decide(s->v, s->n, g->done, g->max, gt->t.error, gt->t.relative, &d);
        st->projected = d.seeds < g->pilot ? g->pilot : d.seeds;
        st->unmet = d.unmet;
    }
    long left = st->projected - g->done;
    if (isfinite(g->mean_attempt_s))
        st->time_left_s = (double)(left > 0 ? left : 0) * g->mean_attempt_s;
}

/* the groups [a, b) of l, all of one sweep: their targets, one pass over the sweep's
   ensembles, and each one's status handed to fn */
static int sweep_status(cl_db *db, const cl_precision_groups *l, size_t a, size_t b,
                        int (*fn)(void *ctx, const cl_precision_status *s), void *ctx,
                        cl_error *err)
{
    size_t n = b - a;
    group_target *gts = calloc(n, sizeof *gts);
    slice_set *sets = calloc(n, sizeof *sets);
    char(*problem)[400] = calloc(n, sizeof *problem);
    int rc = gts && sets && problem ? 0 : cl_fail(err, CL_ENOMEM, "out of memory");
    for (size_t k = 0; !rc && k < n; k++) {
        const cl_precision_group *g = &l->v[a + k];
        cl_error e;
        cl_error_clear(&e);
        int r = read_target(db, g, &gts[k], &e);
        sets[k] = (slice_set){
            .grp = g->grp, .t = r ? NULL : &gts[k].t, .from = gts[k].from, .to = gts[k].to};
        if (r == CL_ENOMEM) rc = (*err = e, r);
        else if (r) cl_error_format(&e, problem[k], sizeof problem[k]);
    }
    if (!rc) rc = cl_each_ensemble(db, l->v[a].sweep, take_row_of_any, &(set_index){sets, n}, err);
    for (size_t k = 0; !rc && k < n; k++) {
        cl_precision_status st = {
            .g = &l->v[a + k], .reached = NAN, .projected = -1, .time_left_s = NAN};
        if (sets[k].t) group_status(&l->v[a + k], &gts[k], &sets[k], &st);
        snprintf(st.problem, sizeof st.problem, "%s", problem[k]);
        rc = fn(ctx, &st);
    }
    for (size_t k = 0; sets && k < n; k++) slice_set_free(&sets[k]);
    free(gts);
    free(sets);
    free(problem);
    return rc;
}

int cl_precision_each_status(cl_db *db, const char *sweep,
                             int (*fn)(void *ctx, const cl_precision_status *s), void *ctx,
                             cl_error *err)
{
    cl_precision_groups l;
    int rc = cl_jobs_precision_groups(db, sweep, &l, err);
    for (size_t a = 0, b; !rc && a < l.n; a = b) {
        for (b = a + 1; b < l.n && !strcmp(l.v[b].sweep, l.v[a].sweep);) b++;
        rc = sweep_status(db, &l, a, b, fn, ctx, err);
    }
    cl_precision_groups_free(&l);
    return rc;
}

static void duration(char *out, size_t size, double s)
{
    if (!isfinite(s)) snprintf(out, size, "?");
    else if (s < 90) snprintf(out, size, "%.0f s", s);
    else if (s < 5400) snprintf(out, size, "%.0f min", s / 60);
    else snprintf(out, size, "%.1f h", s / 3600);
}

/* The top-level "key":value pairs of a flat JSON object such as a group's, as [start, end)
   offsets into obj (after its '{'); at most max of them. */
static size_t json_pairs(const char *obj, size_t (*span)[2], size_t max)
{
    size_t n = 0, k = obj[0] == '{' ? 1 : 0, start = k;
    int depth = 0, in_str = 0;
    for (; obj[k]; k++) {
        char c = obj[k];
        if (in_str) {
            if (c == '\\' && obj[k + 1]) k++;
            else if (c == '"') in_str = 0;
            continue;
        }
        if (c == '"') in_str = 1;
        else if (c == '{' || c == '[') depth++;
        else if ((c == '}' || c == ']') && depth > 0) depth--;
        else if ((c == ',' || c == '}') && depth == 0) {
            if (k > start && n < max) span[n][0] = start, span[n][1] = k, n++;
            start = k + 1;
            if (c == '}') break;
        }
    }
    return n;
}

/* whether the pair [a, b) of grp is in every group of the list's sweep */
static int pair_common(const char *grp, size_t a, size_t b, const cl_precision_groups *l,
                       const char *sweep)
{
    for (size_t k = 0; k < l->n; k++) {
        if (strcmp(l->v[k].sweep, sweep)) continue;
        size_t sp[64][2], n = json_pairs(l->v[k].grp, sp, 64);
        int found = 0;
        for (size_t i = 0; i < n && !found; i++)
            found = sp[i][1] - sp[i][0] == b - a && !memcmp(l->v[k].grp + sp[i][0], grp + a, b - a);
        if (!found) return 0;
    }
    return 1;
}

/* A group named by what tells it from the sweep's other groups: path=value, ... ("all" when
   the sweep has one group) */
static void group_label(const cl_precision_group *g, const cl_precision_groups *l, char *out,
                        size_t size)
{
    size_t sp[64][2], n = json_pairs(g->grp, sp, 64), used = 0;
    out[0] = 0;
    for (size_t i = 0; i < n && used + 1 < size; i++) {
        if (pair_common(g->grp, sp[i][0], sp[i][1], l, g->sweep)) continue;
        const char *p = g->grp + sp[i][0], *colon = NULL;
        for (const char *q = p + 1; q < g->grp + sp[i][1]; q++)
            if (*q == '"' && q[-1] != '\\') {
                colon = q + 1;
                break;
            }
        if (!colon || *colon != ':') continue;
        int klen = (int)(colon - p - 2), vlen = (int)(g->grp + sp[i][1] - colon - 1);
        used += (size_t)snprintf(out + used, size - used, "%s%.*s=%.*s", used ? ", " : "", klen,
                                 p + 1, vlen, colon + 1);
    }
    if (!out[0]) snprintf(out, size, "(the sweep's only group)");
}

typedef struct {
    FILE *out;
    int rows;
    cl_precision_groups all; /* every group listed, for their labels */
} printing;

static int print_row(void *ctx, const cl_precision_status *s)
{
    printing *p = ctx;
    const cl_precision_group *g = s->g;
    if (!p->rows++)
        fprintf(p->out,
                "\nprecision targets (standard error at the worst slice of each group):\n"
                "  %-22s %-30s %-16s %-22s %-22s %s\n",
                "sweep", "group", "seeds done", "reached / target", "projected seeds", "CPU left");
    cl_text_shown sh = {0};
    char seeds[40], se[64], proj[48], left[32], label[300];
    group_label(g, &p->all, label, sizeof label);
    if (g->seeds >= 0) snprintf(seeds, sizeof seeds, "%ld of %ld", g->done, g->seeds);
    else snprintf(seeds, sizeof seeds, "%ld of %ld pilot", g->done, g->pilot);
    if (isfinite(s->reached))
        snprintf(se, sizeof se, "%.3g / %.3g%s", s->reached, s->goal, s->relative ? " (rel.)" : "");
    else snprintf(se, sizeof se, "- / %g%s", s->error, s->relative ? " of |mean|" : "");
    if (s->projected >= 0)
        snprintf(proj, sizeof proj, "%ld%s", s->projected, s->unmet ? " (max: unmet)" : "");
    else snprintf(proj, sizeof proj, "?");
    duration(left, sizeof left, s->time_left_s);
    fprintf(p->out, "  %-22s %-30s %-16s %-22s %-22s %s\n", cl_text_show(&sh, g->sweep),
            cl_text_show(&sh, label), seeds, se, proj, left);
    if (s->problem[0])
        fprintf(p->out, "    its target cannot be read: %s\n", cl_text_show(&sh, s->problem));
    else if (g->failed && g->seeds < 0)
        fprintf(p->out,
                "    its pilot waits for job %s, which failed (colony run --retry-failed)\n",
                g->first_failed);
    else if (g->seeds >= 0 && g->reason[0])
        fprintf(p->out, "    decided: %s\n", cl_text_show(&sh, g->reason));
    cl_text_shown_free(&sh);
    return 0;
}

int cl_precision_print_status(cl_db *db, const char *sweep, FILE *out, cl_error *err)
{
    printing p = {out, 0, {0}};
    int rc = cl_jobs_precision_groups(db, sweep, &p.all, err);
    if (!rc && p.all.n) rc = cl_precision_each_status(db, sweep, print_row, &p, err);
    cl_precision_groups_free(&p.all);
    return rc;
}
