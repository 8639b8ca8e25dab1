/* sweep.c: sweep files. Reads the name, base scene, checkpoint cadence and
 * slurm section, expands the cases, axes and zips into jobs (last axis
 * fastest, within the size limits), decodes and validates every job's
 * scene, and keys each job by the SHA-256 of its canonical JSON, once per
 * key. A refused job is reported where its value was given, with the job's
 * parameters. */
#include "sweep.h"
#include "sweep_precision.h"
#include "../core/sha256.h"
#include "scene_yaml.h"
#include "../base/strbuf.h"
#include "../base/names.h"
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <libgen.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_AXES 32

typedef struct {
    const char *path;
    const cl_ynode *key_node; /* for errors: the axis' own node */
    int key_line, key_column;
    const char *file;
    const cl_ynode **values;
    size_t n;
} axis;

typedef struct {
    axis ax[MAX_AXES];
    int nax;
    axis zip[MAX_AXES];
    int nzip;
    axis set[MAX_AXES]; /* fixed values: n = 1 */
    int nset;
    int precision; /* 1 + the index of its precision target in the sweep's; 0: none */
    const cl_ynode *precision_node;
} case_spec;

typedef struct {
    cl_sweep *sw;
    cl_ydoc doc; /* the sweep file */
    cl_ydoc base; /* the base scene */
    cl_ynode **owned; /* synthetic nodes (ranges) */
    size_t nowned, capowned;
    const cl_ynode **valbuf; /* value arrays of axes */
    size_t *slots; /* open-addressing set of job indices + 1, by key */
    size_t nslots; /* a power of two, at least twice the jobs */
    size_t planned; /* jobs the cases expand to so far, before duplicates */
    cl_sweep_limits lim; /* CL_SWEEP_LIMITS but in the fuzz harness */
    cl_error *err;
} loader;

static int fail(loader *L, const char *file, int line, int col, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));
static int fail(loader *L, const char *file, int line, int col, const char *fmt, ...)
{
    char msg[700];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return cl_fail_at(L->err, CL_EINPUT, file, line, col, "%s", msg);
}

static cl_ynode *own(loader *L, cl_ynode *n)
{
    if (!n) return NULL;
    if (L->nowned == L->capowned) {
        size_t cap = L->capowned ? 2 * L->capowned : 64;
        cl_ynode **o = realloc(L->owned, cap * sizeof *o);
        if (!o) {
            cl_ynode_free(n);
            return NULL;
        }
        L->owned = o;
        L->capowned = cap;
    }
    L->owned[L->nowned++] = n;
    return n;
}

/* An axis from `path: [values]` or `path: {from: a, to: b}`. */
static int read_axis(loader *L, const cl_ynode *map, size_t i, axis *a, int fixed)
{
    const char *path = map->keys[i];
    const cl_ynode *v = map->items[i];
    a->path = path;
    a->file = map->file;
    a->key_line = map->key_line[i];
    a->key_column = map->key_column[i];
    a->key_node = v;
    char hint[500];
    if (cl_scene_check_path(path, hint, sizeof hint) != 0)
        return fail(L, map->file, a->key_line, a->key_column, "unknown parameter path '%s' (%s)",
                    path, hint);
    if (fixed) {
        a->values = malloc(sizeof *a->values);
        if (!a->values) return cl_fail(L->err, CL_ENOMEM, "out of memory");
        a->values[0] = v;
        a->n = 1;
        return 0;
    }
    if (v->kind == CL_Y_SEQ) {
        if (v->n == 0)
            return fail(L, map->file, a->key_line, a->key_column,
                        "axis '%s' is empty (expected a list of values)", path);
        a->values = malloc(v->n * sizeof *a->values);
        if (!a->values) return cl_fail(L->err, CL_ENOMEM, "out of memory");
        for (size_t k = 0; k < v->n; k++) a->values[k] = v->items[k];
        a->n = v->n;
        return 0;
    }
    if (v->kind == CL_Y_MAP) {
        const cl_ynode *from = cl_ymap_get(v, "from"), *to = cl_ymap_get(v, "to");
        for (size_t k = 0; k < v->n; k++)
            if (strcmp(v->keys[k], "from") && strcmp(v->keys[k], "to"))
                return fail(L, v->file, v->key_line[k], v->key_column[k],
                            "unknown key '%s' in a range (expected from and to)", v->keys[k]);
        if (!from || !to)
            return fail(L, v->file, v->line, v->column,
                        "a range needs from and to, such as {from: 1, to: 48}");
        long long a0, b0;
        if (from->kind != CL_Y_SCALAR || cl_sweep_parse_whole(from->text, &a0) != 0)
            return fail(L, from->file, from->line, from->column,
                        "from must be a whole number between %lld and %lld", LLONG_MIN, LLONG_MAX);
        if (to->kind != CL_Y_SCALAR || cl_sweep_parse_whole(to->text, &b0) != 0)
            return fail(L, to->file, to->line, to->column,
                        "to must be a whole number between %lld and %lld", LLONG_MIN, LLONG_MAX);
        if (b0 < a0)
            return fail(L, to->file, to->line, to->column,
                        "axis '%s' is empty: to (%lld) is below from (%lld)", path, b0, a0);
        /* the span in unsigned arithmetic: b0 - a0 overflows a signed long long */
        unsigned long long span = (unsigned long long)b0 - (unsigned long long)a0;
        if (span >= L->lim.max_axis)
            return fail(L, to->file, to->line, to->column,
                        "a range from %lld to %lld is too long (at most %zu values)", a0, b0,
                        L->lim.max_axis);
        a->n = (size_t)span + 1;
        a->values = malloc(a->n * sizeof *a->values);
        if (!a->values) return cl_fail(L->err, CL_ENOMEM, "out of memory");
        for (size_t k = 0; k < a->n; k++) {
            long long x = a0 + (long long)k;
            cl_ynode *n = cl_ynode_copy(from);
            if (!n || !own(L, n)) return cl_fail(L->err, CL_ENOMEM, "out of memory");
            free(n->text);
            n->text = malloc(32);
            if (!n->text) return cl_fail(L->err, CL_ENOMEM, "out of memory");
            snprintf(n->text, 32, "%lld", x);
            a->values[k] = n;
        }
        return 0;
    }
    return fail(L, map->file, a->key_line, a->key_column,
                "axis '%s' must be a list of values or a range {from, to}", path);
}

static int read_axes(loader *L, const cl_ynode *n, axis *out, int *count, int fixed,
                     const char *what)
{
    if (!n) return 0;
    if (n->kind != CL_Y_MAP)
        return fail(L, n->file, n->line, n->column, "%s must be a map of parameter paths", what);
    for (size_t i = 0; i < n->n; i++) {
        if (*count == MAX_AXES)
            return fail(L, n->file, n->key_line[i], n->key_column[i],
                        "too many parameters in %s (at most %d)", what, MAX_AXES);
        int rc = read_axis(L, n, i, &out[*count], fixed);
        (*count)++;
        if (rc) return rc;
    }
    return 0;
}

static void free_case(case_spec *c)
{
    for (int i = 0; i < c->nax; i++) free(c->ax[i].values);
    for (int i = 0; i < c->nzip; i++) free(c->zip[i].values);
    for (int i = 0; i < c->nset; i++) free(c->set[i].values);
}

typedef struct {
    const char *path;
    const cl_ynode *value;
} assignment;

static int by_path(const void *a, const void *b)
{
    return strcmp(((const assignment *)a)->path, ((const assignment *)b)->path);
}

/* The slot of key: the one holding it, or the empty one where it goes. */
static size_t key_slot(const loader *L, const char *key)
{
    uint64_t h = 0;
    for (int i = 0; i < 16; i++)
        h = h << 4 | (uint64_t)(isdigit((unsigned char)key[i]) ? key[i] - '0' : key[i] - 'a' + 10);
    size_t mask = L->nslots - 1, s = (size_t)h & mask;
    while (L->slots[s] && strcmp(L->sw->jobs[L->slots[s] - 1].key, key) != 0) s = (s + 1) & mask;
    return s;
}

static int grow_slots(loader *L)
{
    size_t n = L->nslots ? 2 * L->nslots : 1024;
    size_t *old = L->slots, nold = L->nslots;
    L->slots = calloc(n, sizeof *L->slots);
    if (!L->slots) {
        L->slots = old;
        return -1;
    }
    L->nslots = n;
    for (size_t i = 0; i < nold; i++)
        if (old[i]) L->slots[key_slot(L, L->sw->jobs[old[i] - 1].key)] = old[i];
    free(old);
    return 0;
}

/* A value as the sweep file writes it, in brief: a scalar's text, a list
 * or map in flow style */
static void brief_value(cl_strbuf *b, const cl_ynode *v)
{
    if (v->kind == CL_Y_SCALAR) {
        cl_strbuf_add(b, v->text);
        return;
    }
    cl_strbuf_add(b, v->kind == CL_Y_MAP ? "{" : "[");
    for (size_t k = 0; k < v->n; k++) {
        if (k) cl_strbuf_add(b, ", ");
        if (v->kind == CL_Y_MAP) cl_strbuf_addf(b, "%s: ", v->keys[k]);
        brief_value(b, v->items[k]);
    }
    cl_strbuf_add(b, v->kind == CL_Y_MAP ? "}" : "]");
}

/* Names the job whose scene was refused at the front of the message:
 * "job seed=3, surface.radius=7 um: ...", parameters by path. */
static void name_job(loader *L, assignment *as, int nas)
{
    qsort(as, (size_t)nas, sizeof *as, by_path);
    cl_strbuf b = {0};
    cl_strbuf_add(&b, "job ");
    for (int i = 0; i < nas; i++) {
        cl_strbuf v = {0};
        brief_value(&v, as[i].value);
        char *t = cl_strbuf_take(&v);
        if (!t) break;
        cl_strbuf_addf(&b, "%s%s=%.40s%s", i ? ", " : "", as[i].path, t,
                       strlen(t) > 40 ? "..." : "");
        free(t);
    }
    char *prefix = cl_strbuf_take(&b);
    if (!prefix) return;
    char msg[sizeof L->err->msg];
    snprintf(msg, sizeof msg, "%s", L->err->msg);
    snprintf(L->err->msg, sizeof L->err->msg, "%.300s: %s", prefix, msg);
    free(prefix);
}

/* The job's scene: the base with the job's assignments, decoded */
static int job_scene(loader *L, assignment *as, int nas, cl_scene *sc)
{
    cl_ydoc d = {0};
    d.file = L->base.file;
    d.root = cl_ynode_copy(L->base.root);
    if (L->base.root && !d.root) return cl_fail(L->err, CL_ENOMEM, "out of memory");
    int rc = 0;
    for (int i = 0; i < nas && !rc; i++) rc = cl_ydoc_set_node(&d, as[i].path, as[i].value, L->err);
    if (!rc) rc = cl_scene_decode(sc, &d, L->err);
    d.file = NULL; /* owned by the base */
    cl_ydoc_free(&d);
    if (rc == CL_EINPUT) name_job(L, as, nas);
    return rc;
}

static int add_job(loader *L, assignment *as, int nas, int precision, int held)
{
    cl_sweep *sw = L->sw;
    cl_scene sc;
    int rc = job_scene(L, as, nas, &sc);
    if (rc) return rc;
    qsort(as, (size_t)nas, sizeof *as, by_path);
    cl_strbuf p = {0}, g = {0};
    cl_strbuf_add(&p, "{");
    cl_strbuf_add(&g, "{");
    int gfirst = 1;
    for (int i = 0; i < nas; i++) {
        if (i > 0 && !strcmp(as[i].path, as[i - 1].path)) continue;
        char *v = cl_scene_path_json(&sc, as[i].path);
        cl_strbuf_addf(&p, "%s\"%s\":%s", i ? "," : "", as[i].path, v ? v : "null");
        if (strcmp(as[i].path, "seed") != 0) {
            cl_strbuf_addf(&g, "%s\"%s\":%s", gfirst ? "" : ",", as[i].path, v ? v : "null");
            gfirst = 0;
        }
        free(v);
    }
    cl_strbuf_add(&p, "}");
    cl_strbuf_add(&g, "}");
    cl_job_spec js = {.params = cl_strbuf_take(&p),
                      .grp = cl_strbuf_take(&g),
                      .scene = cl_scene_to_json(&sc),
                      .seed = sc.seed,
                      .precision = precision,
                      .held = held};
    cl_scene_free(&sc);
    if (!js.params || !js.grp || !js.scene) {
        free(js.params);
        free(js.grp);
        free(js.scene);
        return cl_fail(L->err, CL_ENOMEM, "out of memory");
    }
    unsigned char dg[32];
    cl_sha256 h;
    cl_sha256_init(&h);
    cl_sha256_update(&h, js.scene, strlen(js.scene));
    cl_sha256_final(&h, dg);
    cl_sha256_hex(dg, js.key);
    /* the same job twice in one sweep (overlapping cases) counts once: a
     * hash set of the keys keeps the check O(1) per job */
    if (2 * (sw->njobs + 1) > L->nslots && grow_slots(L) != 0) {
        free(js.params);
        free(js.grp);
        free(js.scene);
        return cl_fail(L->err, CL_ENOMEM, "out of memory");
    }
    size_t slot = key_slot(L, js.key);
    if (L->slots[slot]) {
        /* the same job from two cases: its seeds may come from one precision target only */
        const cl_job_spec *had = &sw->jobs[L->slots[slot] - 1];
        const char *a = had->precision ? sw->targets[had->precision - 1].json : "",
                   *b = precision ? sw->targets[precision - 1].json : "";
        int rc = 0;
        if (strcmp(a, b) != 0) {
            const cl_precision *t = &sw->targets[(precision ? precision : had->precision) - 1];
            rc = fail(L, t->file, t->at.line, t->at.column,
                      "job %.200s comes from this precision target and from %s: a group's "
                      "seeds come from one precision target or from the sweep's seeds",
                      js.params,
                      precision && had->precision ? "another precision target"
                                                  : "seeds given elsewhere");
        }
        free(js.params);
        free(js.grp);
        free(js.scene);
        return rc;
    }
    if ((sw->njobs & (sw->njobs - 1)) == 0) { /* capacity doubles at each power of two */
        cl_job_spec *jobs = realloc(sw->jobs, (sw->njobs ? 2 * sw->njobs : 1) * sizeof *jobs);
        if (!jobs) {
            free(js.params);
            free(js.grp);
            free(js.scene);
            return cl_fail(L->err, CL_ENOMEM, "out of memory");
        }
        sw->jobs = jobs;
    }
    L->slots[slot] = sw->njobs + 1;
    sw->jobs[sw->njobs++] = js;
    return 0;
}

/* Expands one case: set values, the product of all axes, times the zip.
 * `where` (in file `path`) is the case, or the sweep without cases: errors
 * about a case with neither axes nor zip point there. */
static int expand_case_with(loader *L, const case_spec *top, const case_spec *cs, const char *path,
                            const cl_ynode *where, axis *seeds);
static int expand_case(loader *L, const case_spec *top, const case_spec *cs, const char *path,
                       const cl_ynode *where)
{
    axis seeds = {0};
    int rc = expand_case_with(L, top, cs, path, where, &seeds);
    free(seeds.values);
    return rc;
}

/* The seed axis of a precision target: first ... first + max - 1 (an error where the case or
   the sweep gives seeds as well). */
static int precision_seed_axis(loader *L, const case_spec *top, const case_spec *cs, int precision,
                               axis *out)
{
    const cl_precision *p = &L->sw->targets[precision - 1];
    const cl_ynode *pn = cs && cs->precision ? cs->precision_node : top->precision_node;
    const case_spec *both[2] = {top, cs};
    for (int c = 0; c < 2; c++) {
        if (!both[c]) continue;
        const axis *lists[3] = {both[c]->set, both[c]->ax, both[c]->zip};
        int counts[3] = {both[c]->nset, both[c]->nax, both[c]->nzip};
        for (int l = 0; l < 3; l++)
            for (int i = 0; i < counts[l]; i++)
                if (!strcmp(lists[l][i].path, "seed"))
                    return fail(L, lists[l][i].file, lists[l][i].key_line, lists[l][i].key_column,
                                "seed is given here and by the precision target at line %d, "
                                "column %d: a precision target chooses the seeds (give one or "
                                "the other)",
                                p->at.line, p->at.column);
    }
    out->path = "seed";
    out->file = pn->file;
    out->key_line = p->at_max.line;
    out->key_column = p->at_max.column;
    out->n = (size_t)p->max;
    out->values = malloc(out->n * sizeof *out->values);
    if (!out->values) return cl_fail(L->err, CL_ENOMEM, "out of memory");
    for (size_t k = 0; k < out->n; k++) {
        cl_ynode *n = calloc(1, sizeof *n);
        if (!n || !own(L, n)) {
            free(n);
            return cl_fail(L->err, CL_ENOMEM, "out of memory");
        }
        n->kind = CL_Y_SCALAR;
        n->plain = 1;
        n->file = pn->file;
        n->line = p->at_max.line;
        n->column = p->at_max.column;
        if (!(n->text = malloc(32))) return cl_fail(L->err, CL_ENOMEM, "out of memory");
        snprintf(n->text, 32, "%lld", p->first_seed + (long long)k);
        out->values[k] = n;
    }
    return 0;
}

static int expand_case_with(loader *L, const case_spec *top, const case_spec *cs, const char *path,
                            const cl_ynode *where, axis *seeds)
{
    const axis *ax[2 * MAX_AXES + 1], *zp[2 * MAX_AXES];
    int nax = 0, nzip = 0;
    for (int i = 0; i < top->nax; i++) ax[nax++] = &top->ax[i];
    for (int i = 0; cs && i < cs->nax; i++) ax[nax++] = &cs->ax[i];
    for (int i = 0; i < top->nzip; i++) zp[nzip++] = &top->zip[i];
    for (int i = 0; cs && i < cs->nzip; i++) zp[nzip++] = &cs->zip[i];
    /* a precision target (the case's, else the sweep's) gives the seeds: the last axis */
    int precision = cs && cs->precision ? cs->precision : top->precision;
    if (precision) {
        int rc = precision_seed_axis(L, top, cs, precision, seeds);
        if (rc) return rc;
        ax[nax++] = seeds;
    }
    size_t zlen = nzip ? zp[0]->n : 1;
    for (int i = 1; i < nzip; i++)
        if (zp[i]->n != zlen)
            return fail(L, zp[i]->file, zp[i]->key_line, zp[i]->key_column,
                        "zipped axis '%s' has %zu values, but '%s' has %zu (zipped axes need equal "
                        "lengths)",
                        zp[i]->path, zp[i]->n, zp[0]->path, zlen);
    /* the case's size, checked before anything is expanded */
    const size_t max = L->lim.max_jobs;
    size_t size = zlen;
    for (int i = 0; i < nax && size <= max; i++) size = ax[i]->n > max ? max + 1 : size * ax[i]->n;
    if (size > max || L->planned + size > max) {
        const axis *at = nax ? ax[nax - 1] : nzip ? zp[0] : NULL;
        return fail(L, at ? at->file : path, at ? at->key_line : where->line,
                    at ? at->key_column : where->column,
                    "the sweep expands to more than %zu jobs (%s%zu in this case): "
                    "split it into several sweeps, or use fewer values",
                    max, size > max ? "over " : "", size > max ? max : size);
    }
    L->planned += size;
    size_t idx[2 * MAX_AXES + 1] = {0}; /* and a precision target's seed axis */
    /* every set, zip and axis of the sweep and of the case: up to 6 * MAX_AXES */
    size_t cap = (size_t)top->nset + (size_t)(cs ? cs->nset : 0) + (size_t)nzip + (size_t)nax;
    assignment *as = malloc((cap ? cap : 1) * sizeof *as),
               *uniq = malloc((cap ? cap : 1) * sizeof *uniq);
    if (!as || !uniq) {
        free(as);
        free(uniq);
        return cl_fail(L->err, CL_ENOMEM, "out of memory");
    }
    for (;;) {
        for (size_t z = 0; z < zlen; z++) {
            int nas = 0;
            for (int i = 0; i < top->nset; i++)
                as[nas++] = (assignment){top->set[i].path, top->set[i].values[0]};
            for (int i = 0; cs && i < cs->nset; i++)
                as[nas++] = (assignment){cs->set[i].path, cs->set[i].values[0]};
            for (int i = 0; i < nzip; i++) as[nas++] = (assignment){zp[i]->path, zp[i]->values[z]};
            for (int i = 0; i < nax; i++)
                as[nas++] = (assignment){ax[i]->path, ax[i]->values[idx[i]]};
            /* a later assignment of the same path wins: keep the last of each */
            int nu = 0;
            for (int i = nas - 1; i >= 0; i--) {
                int dup = 0;
                for (int k = 0; k < nu; k++) dup |= !strcmp(uniq[k].path, as[i].path);
                if (!dup) uniq[nu++] = as[i];
            }
            /* the seed axis of a precision target is the last: past the pilot, held back */
            int held = precision && idx[nax - 1] >= (size_t)L->sw->targets[precision - 1].pilot;
            int rc = add_job(L, uniq, nu, precision, held);
            if (rc) {
                free(as);
                free(uniq);
                return rc;
            }
        }
        int k = nax - 1;
        while (k >= 0 && ++idx[k] == ax[k]->n) idx[k--] = 0;
        if (k < 0) break;
    }
    free(as);
    free(uniq);
    return 0;
}

static int read_precision(loader *L, const cl_ynode *v, case_spec *c)
{
    if (!v) return 0;
    cl_sweep *sw = L->sw;
    cl_precision p;
    int rc = cl_precision_read(v, sw->file, L->lim.max_axis, &p, L->err);
    if (rc) return rc;
    cl_precision *t = realloc(sw->targets, (sw->ntargets + 1) * sizeof *t);
    if (!t) {
        free(p.json);
        return cl_fail(L->err, CL_ENOMEM, "out of memory");
    }
    sw->targets = t;
    t[sw->ntargets++] = p;
    c->precision = (int)sw->ntargets;
    c->precision_node = v;
    return 0;
}

static int read_case(loader *L, const cl_ynode *n, case_spec *c, int top)
{
    static const char *const top_keys[] = {"sweep", "scene", "checkpoint", "axes",      "zip",
                                           "cases", "set",   "slurm",      "precision", NULL};
    static const char *const case_keys[] = {"set", "axes", "zip", "precision", NULL};
    const char *const *keys = top ? top_keys : case_keys;
    if (n->kind != CL_Y_MAP)
        return fail(L, n->file, n->line, n->column, "%s must be a map", top ? "a sweep" : "a case");
    for (size_t i = 0; i < n->n; i++) {
        int ok = 0;
        for (const char *const *k = keys; *k; k++) ok |= !strcmp(*k, n->keys[i]);
        if (!ok) {
            char list[200] = "";
            for (const char *const *k = keys; *k; k++) {
                strcat(list, " ");
                strcat(list, *k);
            }
            return fail(L, n->file, n->key_line[i], n->key_column[i],
                        "unknown key '%s' in %s (expected one of:%s)", n->keys[i],
                        top ? "the sweep" : "a case", list);
        }
    }
    int rc = read_axes(L, cl_ymap_get(n, "set"), c->set, &c->nset, 1, "set");
    if (!rc) rc = read_axes(L, cl_ymap_get(n, "axes"), c->ax, &c->nax, 0, "axes");
    if (!rc) rc = read_axes(L, cl_ymap_get(n, "zip"), c->zip, &c->nzip, 0, "zip");
    if (!rc) rc = read_precision(L, cl_ymap_get(n, "precision"), c);
    return rc;
}

/* the scene file a sweep names, relative to the sweep file's folder */
static int load_scene_file(loader *L, const char *path, const cl_ynode *scene)
{
    char *dir = strdup(path), *full = NULL;
    if (dir)
        full = scene->text[0] == '/' ? strdup(scene->text)
                                     : cl_strdupf("%s/%s", dirname(dir), scene->text);
    free(dir);
    if (!full) return cl_fail(L->err, CL_ENOMEM, "out of memory");
    cl_error e2;
    int rc = 0;
    if (cl_ydoc_load_file(&L->base, full, &e2) != 0) {
        if (e2.line > 0) *L->err = e2, rc = e2.code;
        else
            rc = fail(L, path, scene->line, scene->column, "cannot read the scene '%s' (%s)", full,
                      e2.msg);
    }
    free(full);
    return rc;
}

/* sweep: NAME, one path component */
static int read_name(loader *L, const char *path, const cl_ynode *root)
{
    cl_sweep *sw = L->sw;
    const cl_ynode *name = cl_ymap_get(root, "sweep");
    if (!name || name->kind != CL_Y_SCALAR || !name->text[0])
        return fail(L, path, name ? name->line : root->line, name ? name->column : root->column,
                    "the sweep needs a name: sweep: NAME");
    if (strlen(name->text) >= sizeof sw->name)
        return fail(L, path, name->line, name->column,
                    "sweep name is %zu characters long (at most %zu)", strlen(name->text),
                    sizeof sw->name - 1);
    if (!cl_name_ok(name->text))
        return fail(L, path, name->line, name->column,
                    "sweep name '%s' may hold letters, digits, '-', '_' and '.' only, and may not "
                    "start with '.'",
                    name->text);
    snprintf(sw->name, sizeof sw->name, "%s", name->text);
    return 0;
}

/* scene: a scene file's path, or an inline scene, into L->base */
static int read_scene(loader *L, const char *path, const cl_ynode *root)
{
    const cl_ynode *scene = cl_ymap_get(root, "scene");
    if (!scene)
        return fail(L, path, root->line, root->column,
                    "missing key 'scene' (a scene file's path, or an inline scene)");
    if (scene->kind == CL_Y_SCALAR) return load_scene_file(L, path, scene);
    if (scene->kind != CL_Y_MAP)
        return fail(L, path, scene->line, scene->column, "scene must be a path or a map");
    L->base.file = strdup(path);
    L->base.root = cl_ynode_copy(scene);
    if (!L->base.file || !L->base.root) return cl_fail(L->err, CL_ENOMEM, "out of memory");
    return 0;
}

/* checkpoint: {every_steps: K, every_seconds: W} (by default by wall time only: the cost
 * stays a fixed fraction of any job) */
static int read_checkpoint(loader *L, const char *path, const cl_ynode *ck)
{
    cl_sweep *sw = L->sw;
    sw->ckpt_steps = 0;
    sw->ckpt_seconds = 60.0;
    if (!ck) return 0;
    if (ck->kind != CL_Y_MAP)
        return fail(L, path, ck->line, ck->column,
                    "checkpoint must be a map {every_steps: K, every_seconds: W}");
    for (size_t i = 0; i < ck->n; i++) {
        const cl_ynode *v = ck->items[i];
        char *end;
        double x = v->kind == CL_Y_SCALAR ? strtod(v->text, &end) : -1;
        int bad = v->kind != CL_Y_SCALAR || *end || end == v->text || !(x > 0) || !isfinite(x);
        /* below 2^53 a whole double converts to a long exactly; beyond it (1e19) the conversion
         * is undefined */
        if (!strcmp(ck->keys[i], "every_steps") && !bad && x <= 9007199254740992.0 && x == floor(x))
            sw->ckpt_steps = (long)x;
        else if (!strcmp(ck->keys[i], "every_seconds") && !bad) sw->ckpt_seconds = x;
        else if (strcmp(ck->keys[i], "every_steps") && strcmp(ck->keys[i], "every_seconds"))
            return fail(L, path, ck->key_line[i], ck->key_column[i],
                        "unknown key '%s' in checkpoint (expected every_steps, every_seconds)",
                        ck->keys[i]);
        else
            return fail(L, path, v->line, v->column, "checkpoint.%s must be a positive %s",
                        ck->keys[i],
                        strcmp(ck->keys[i], "every_steps") ? "finite number of seconds"
                                                           : "whole number up to 2^53");
    }
    return 0;
}

/* the jobs: each of cases (over the top level's set, axes and zip), or the top level alone */
static int expand_cases(loader *L, const char *path, const cl_ynode *root, const case_spec *top)
{
    const cl_ynode *cases = cl_ymap_get(root, "cases");
    if (!cases) return expand_case(L, top, NULL, path, root);
    if (cases->kind != CL_Y_SEQ || cases->n == 0)
        return fail(L, path, cases->line, cases->column,
                    "cases must be a non-empty list of {set, axes, zip}");
    int rc = 0;
    for (size_t i = 0; i < cases->n && !rc; i++) {
        case_spec cs = {0};
        rc = read_case(L, cases->items[i], &cs, 0);
        if (!rc) rc = expand_case(L, top, &cs, path, cases->items[i]);
        free_case(&cs);
    }
    return rc;
}

/* job indices by group, then by target (its JSON; none first) */
static const cl_sweep *by_group_sweep;
static int by_group(const void *a, const void *b)
{
    const cl_job_spec *x = &by_group_sweep->jobs[*(const size_t *)a],
                      *y = &by_group_sweep->jobs[*(const size_t *)b];
    int c = strcmp(x->grp, y->grp);
    if (c) return c;
    const char *tx = x->precision ? by_group_sweep->targets[x->precision - 1].json : "",
               *ty = y->precision ? by_group_sweep->targets[y->precision - 1].json : "";
    return strcmp(tx, ty);
}

/* A group's seeds come from one place: one precision target, or the sweep's seeds (an error
   naming the target otherwise). */
static int check_groups(loader *L)
{
    cl_sweep *sw = L->sw;
    if (!sw->ntargets || sw->njobs < 2) return 0;
    size_t *order = malloc(sw->njobs * sizeof *order);
    if (!order) return cl_fail(L->err, CL_ENOMEM, "out of memory");
    for (size_t k = 0; k < sw->njobs; k++) order[k] = k;
    by_group_sweep = sw;
    qsort(order, sw->njobs, sizeof *order, by_group);
    int rc = 0;
    for (size_t k = 1; k < sw->njobs && !rc; k++) {
        const cl_job_spec *a = &sw->jobs[order[k - 1]], *b = &sw->jobs[order[k]];
        if (strcmp(a->grp, b->grp) || a->precision == b->precision) continue;
        const char *ja = a->precision ? sw->targets[a->precision - 1].json : "",
                   *jb = b->precision ? sw->targets[b->precision - 1].json : "";
        if (!strcmp(ja, jb)) continue;
        const cl_precision *t = &sw->targets[(b->precision ? b->precision : a->precision) - 1];
        rc = fail(L, t->file, t->at.line, t->at.column,
                  "group %.200s gets its seeds from this precision target and from %s: a group's "
                  "seeds come from one precision target or from the sweep's seeds",
                  b->grp, a->precision ? "another precision target" : "seeds given elsewhere");
    }
    free(order);
    return rc;
}

static int load(cl_sweep *sw, const char *path, const char *text, cl_sweep_limits lim,
                cl_error *err)
{
    memset(sw, 0, sizeof *sw);
    snprintf(sw->file, sizeof sw->file, "%s", path);
    loader L = {.sw = sw, .err = err, .lim = lim};
    int rc =
        text ? cl_ydoc_load_string(&L.doc, text, path, err) : cl_ydoc_load_file(&L.doc, path, err);
    if (rc) return rc;
    const cl_ynode *root = L.doc.root;
    case_spec top = {0};
    if (!root)
        rc = cl_fail_at(err, CL_EINPUT, path, 1, 1,
                        "empty sweep (expected keys sweep, scene, axes)");
    if (!rc) rc = read_case(&L, root, &top, 1);
    if (!rc) rc = read_name(&L, path, root);
    if (!rc) rc = read_scene(&L, path, root);
    if (!rc) rc = read_checkpoint(&L, path, cl_ymap_get(root, "checkpoint"));
    if (!rc) rc = cl_sweep_slurm_read(cl_ymap_get(root, "slurm"), &sw->slurm, err);
    if (!rc) rc = expand_cases(&L, path, root, &top);
    if (!rc) rc = check_groups(&L);
    if (rc) {
        cl_ydoc_error_context(&L.doc, err);
        cl_ydoc_error_context(&L.base, err);
    }
    free_case(&top);
    for (size_t i = 0; i < L.nowned; i++) cl_ynode_free(L.owned[i]);
    free(L.owned);
    free(L.slots);
    cl_ydoc_free(&L.base);
    cl_ydoc_free(&L.doc);
    if (rc) cl_sweep_free(sw);
    return rc;
}

int cl_sweep_load(cl_sweep *sw, const char *path, cl_error *err)
{
    return load(sw, path, NULL, CL_SWEEP_LIMITS, err);
}

int cl_sweep_load_string(cl_sweep *sw, const char *text, const char *name, cl_error *err)
{
    return load(sw, name, text, CL_SWEEP_LIMITS, err);
}

int cl_sweep_load_string_within(cl_sweep *sw, const char *text, const char *name,
                                cl_sweep_limits lim, cl_error *err)
{
    return load(sw, name, text, lim, err);
}

void cl_sweep_free(cl_sweep *sw)
{
    for (size_t i = 0; i < sw->njobs; i++) {
        free(sw->jobs[i].params);
        free(sw->jobs[i].grp);
        free(sw->jobs[i].scene);
    }
    free(sw->jobs);
    sw->jobs = NULL;
    sw->njobs = 0;
    for (size_t i = 0; i < sw->ntargets; i++) free(sw->targets[i].json);
    free(sw->targets);
    sw->targets = NULL;
    sw->ntargets = 0;
}
