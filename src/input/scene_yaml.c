/* scene_yaml.c: the scene decoder. Fills a cl_scene from a YAML tree
 * (defaults first, then every given key checked against the key table of
 * scene_schema.c), then checks the whole scene; every error points at the
 * file, line and column of the key or value that is wrong (for a value put
 * there by --set or a sweep, at that value). cl_scene_load adds the --set
 * overrides. A scene that fails is freed: nothing half-decoded escapes. */
#include "scene_yaml.h"
#include "scene_private.h"
#include "../core/initial.h"
#include "../effects/effects.h"
#include "units.h"
#include "../base/names.h"
#include "../core/integrator.h"
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The initial keys each kind uses (the rest are refused, and left out of
 * the canonical JSON). */
static const char *const INITIAL_USES[] = {
    [CL_INIT_SINGLE] = "kind position angle length",
    [CL_INIT_LIST] = "kind cells",
    [CL_INIT_RING] = "kind count radius length orientation",
    [CL_INIT_RANDOM] = "kind count radius length",
};

int cl_scene_initial_uses(int kind, const char *name)
{
    const char *u = INITIAL_USES[kind];
    size_t l = strlen(name);
    for (const char *p = strstr(u, name); p; p = strstr(p + 1, name))
        if ((p == u || p[-1] == ' ') && (p[l] == ' ' || p[l] == 0)) return 1;
    return 0;
}

/* Whether an integrator key is read by the method (core/integrators.def). */
static int integrator_uses(int method, const char *name)
{
    return cl_integrator_reads(method, name);
}
#define INTEGRATOR_NAME(method) (cl_integrators[method].name)

/* The largest stop.coverage a monolayer can reach (see validate). */
#define CL_MAX_REACHABLE_COVERAGE 2.0

/* Where each key was given, for errors found after decoding. */
typedef struct {
    const cl_key *key;
    const cl_ynode *value;
    const char *file;
    int line, column;
} seen_key;
typedef struct {
    seen_key *seen; /* every key given, however many cells are listed */
    int nseen, capseen;
    cl_error *err;
    const cl_ynode *root; /* where errors point when the key was not given */
} decoder;

static const seen_key *seen(const decoder *d, const cl_key *k)
{
    for (int i = 0; i < d->nseen; i++)
        if (d->seen[i].key == k) return &d->seen[i];
    return NULL;
}

static int fail_node(decoder *d, const cl_ynode *n, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static int fail_node(decoder *d, const cl_ynode *n, const char *fmt, ...)
{
    char msg[700];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return cl_fail_at(d->err, CL_EINPUT, n ? n->file : "", n ? n->line : 0, n ? n->column : 0, "%s",
                      msg);
}

static size_t edit_distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b);
    if (la > 63 || lb > 63) return 99;
    size_t prev[64], cur[64];
    for (size_t j = 0; j <= lb; j++) prev[j] = j;
    for (size_t i = 1; i <= la; i++) {
        cur[0] = i;
        for (size_t j = 1; j <= lb; j++) {
            size_t sub = prev[j - 1] + (a[i - 1] != b[j - 1]);
            size_t del = prev[j] + 1, ins = cur[j - 1] + 1;
            cur[j] = sub < del ? (sub < ins ? sub : ins) : (del < ins ? del : ins);
        }
        memcpy(prev, cur, (lb + 1) * sizeof *prev);
    }
    return prev[lb];
}

/* "did you mean 'x'?" or "expected one of a, b, c" */
static void suggest(const cl_key *table, const char *name, char *buf, size_t size)
{
    const char *best = NULL;
    size_t bd = 99;
    for (const cl_key *k = table; k->name; k++) {
        size_t dd = edit_distance(name, k->name);
        if (dd < bd) {
            bd = dd;
            best = k->name;
        }
    }
    size_t lim = strlen(name) / 2 + 1;
    if (best && bd <= (lim < 3 ? lim : 3)) {
        snprintf(buf, size, "did you mean '%s'?", best);
        return;
    }
    size_t off = (size_t)snprintf(buf, size, "expected one of:");
    for (const cl_key *k = table; k->name && off < size; k++)
        off += (size_t)snprintf(buf + off, size - off, " %s", k->name);
}

static int choice_index(const char *choices, const char *v)
{
    int idx = 0;
    const char *p = choices;
    size_t lv = strlen(v);
    while (*p) {
        const char *e = strchr(p, '|');
        size_t l = e ? (size_t)(e - p) : strlen(p);
        if (l == lv && strncmp(p, v, l) == 0) return idx;
        idx++;
        if (!e) break;
        p = e + 1;
    }
    return -1;
}

static int check_range(decoder *d, const cl_key *k, const cl_ynode *n, double v, const char *shown)
{
    int bad = 0;
    if (!isnan(k->lo) && (k->lo_open ? !(v > k->lo) : !(v >= k->lo))) bad = 1;
    if (!isnan(k->hi) && (k->hi_open ? !(v < k->hi) : !(v <= k->hi))) bad = 1;
    if (!bad) return 0;
    char range[128];
    const char *unit = k->type == CL_K_QTY ? cl_dim_unit(k->dim) : "";
    if (!isnan(k->lo) && !isnan(k->hi))
        snprintf(range, sizeof range, "%s%g%s%s, %g%s%s%s", k->lo_open ? "(" : "[", k->lo,
                 *unit ? " " : "", unit, k->hi, *unit ? " " : "", unit, k->hi_open ? ")" : "]");
    else if (!isnan(k->lo))
        snprintf(range, sizeof range, "%s %g%s%s", k->lo_open ? ">" : ">=", k->lo, *unit ? " " : "",
                 unit);
    else
        snprintf(range, sizeof range, "%s %g%s%s", k->hi_open ? "<" : "<=", k->hi, *unit ? " " : "",
                 unit);
    return fail_node(d, n, "%s = %s is out of range (expected %s)", k->name, shown, range);
}

static int need_scalar(decoder *d, const cl_key *k, const cl_ynode *n, const char *what)
{
    if (n->kind == CL_Y_SCALAR) return 0;
    return fail_node(d, n, "%s must be %s, not a %s", k->name, what,
                     n->kind == CL_Y_MAP ? "map" : "list");
}

static int decode_map(decoder *d, const cl_key *table, const cl_ynode *n, char *base,
                      const char *where);

static int decode_vec(decoder *d, const cl_key *k, const cl_ynode *n, double *out)
{
    if (n->kind != CL_Y_SEQ || n->n < 2 || n->n > 3)
        return fail_node(d, n, "%s must be a list of 2 or 3 %ss, such as [1 um, 2 um]", k->name,
                         cl_dim_name(k->dim) + 2);
    out[0] = out[1] = out[2] = 0.0;
    for (size_t i = 0; i < n->n; i++) {
        const cl_ynode *it = n->items[i];
        char why[256];
        if (it->kind != CL_Y_SCALAR)
            return fail_node(d, it, "%s[%zu] must be %s, such as '%s'", k->name, i,
                             cl_dim_name(k->dim), cl_dim_example(k->dim));
        if (cl_parse_quantity(it->text, k->dim, &out[i], why, sizeof why) != 0)
            return fail_node(d, it, "%s[%zu]: %s", k->name, i, why);
    }
    return 0;
}

const cl_key cl_scene_cell_keys[] = {
    {"position", CL_K_VEC, CL_DIM_LENGTH, NAN, NAN, 0, 0, NULL, NULL,
     (long)offsetof(cl_init_cell, x), 0, NULL, 1, "centre"},
    {"angle", CL_K_QTY, CL_DIM_ANGLE, NAN, NAN, 0, 0, NULL, NULL,
     (long)offsetof(cl_init_cell, angle), 0, "0 deg", 0, "axis angle"},
    {"length", CL_K_QTY, CL_DIM_LENGTH, 0.0, NAN, 1, 0, NULL, NULL,
     (long)offsetof(cl_init_cell, length), 0, NULL, 0, "backbone length"},
    {NULL}};

static int decode_cells(decoder *d, const cl_key *k, const cl_ynode *n, cl_scene *sc)
{
    if (n->kind != CL_Y_SEQ || n->n == 0)
        return fail_node(d, n,
                         "%s must be a non-empty list of cells, such as [{position: [0 um, 0 um]}]",
                         k->name);
    free(sc->initial.cells);
    sc->initial.cells = calloc(n->n, sizeof *sc->initial.cells);
    if (!sc->initial.cells) return cl_fail(d->err, CL_ENOMEM, "out of memory");
    sc->initial.ncells = (int)n->n;
    for (size_t i = 0; i < n->n; i++) {
        cl_init_cell *c = &sc->initial.cells[i];
        c->length = NAN;
        char where[64];
        snprintf(where, sizeof where, "initial.cells[%zu]", i);
        int rc = decode_map(d, cl_scene_cell_keys, n->items[i], (char *)c, where);
        if (rc) return rc;
    }
    return 0;
}

static int parse_int_text(const char *t, long double *v)
{
    errno = 0;
    char *end;
    while (isspace((unsigned char)*t)) t++;
    if (*t == '-') {
        long long x = strtoll(t, &end, 10);
        if (errno || end == t || *end) return -1;
        *v = (long double)x;
    } else {
        unsigned long long x = strtoull(t, &end, 10);
        if (errno || end == t || *end) return -1;
        *v = (long double)x;
    }
    return 0;
}

/* A list of up to 16 increasing plain numbers, each in range. */
static int decode_numlist(decoder *d, const cl_key *k, const cl_ynode *n, char *base)
{
    void *field = base + k->off;
    if (n->kind != CL_Y_SEQ)
        return fail_node(d, n, "%s must be a list of numbers, such as [0.2, 0.6, 1.0]", k->name);
    if (n->n > 16)
        return fail_node(d, n, "%s holds %zu values; at most 16 are allowed", k->name, n->n);
    double *out = field;
    for (size_t i = 0; i < n->n; i++) {
        const cl_ynode *it = n->items[i];
        char *end;
        double v = it->kind == CL_Y_SCALAR ? strtod(it->text, &end) : 0.0;
        if (it->kind != CL_Y_SCALAR || !it->plain || end == it->text || *end || !isfinite(v))
            return fail_node(d, it, "%s[%zu] must be a plain number", k->name, i);
        if (check_range(d, k, it, v, it->text)) return CL_EINPUT;
        if (i > 0 && !(v > out[i - 1]))
            return fail_node(d, it, "%s must be increasing (%g after %g)", k->name, v, out[i - 1]);
        out[i] = v;
    }
    *(int *)(base + k->size) = (int)n->n;
    return 0;
}

/* A list of names from k->choices, as a bit mask. */
static int decode_enumset(decoder *d, const cl_key *k, const cl_ynode *n, char *base)
{
    void *field = base + k->off;
    if (n->kind != CL_Y_SEQ)
        return fail_node(d, n, "%s must be a list of names from: %s", k->name, k->choices);
    unsigned mask = 0;
    for (size_t i = 0; i < n->n; i++) {
        const cl_ynode *it = n->items[i];
        int idx = it->kind == CL_Y_SCALAR ? choice_index(k->choices, it->text) : -1;
        if (idx < 0)
            return fail_node(d, it, "%s: unknown value '%s' (expected names from: %s)", k->name,
                             it->kind == CL_Y_SCALAR ? it->text : "?", k->choices);
        mask |= 1u << idx;
    }
    *(unsigned *)field = mask;
    return 0;
}

/* A map of keys; a listed effect's map switches it on. */
static int decode_section(decoder *d, const cl_key *k, const cl_ynode *n, char *base)
{
    void *field = base + k->off;
    if (k->off >= 0) *(int *)field = 1;
    /* `noise:` with nothing after it, or `noise: {}`, switches the effect on with its defaults */
    if (n->kind == CL_Y_SCALAR && n->plain &&
        (n->text[0] == 0 || !strcmp(n->text, "~") || !strcmp(n->text, "null"))) {
        /* ... but a section with required keys needs them: `surface:` alone is not a plane */
        for (const cl_key *s = k->sub; s->name; s++)
            if (s->required)
                return fail_node(d, n, "%s is empty: missing key '%s' (%s)", k->name, s->name,
                                 s->doc);
        return 0;
    }
    return decode_map(d, k->sub, n, base, k->name);
}

static int decode_value(decoder *d, const cl_key *k, const cl_ynode *n, char *base)
{
    void *field = base + k->off;
    char why[300];
    switch (k->type) {
        case CL_K_NUMBER: {
            if (need_scalar(d, k, n, "a number")) return CL_EINPUT;
            char *end;
            double v = strtod(n->text, &end);
            while (isspace((unsigned char)*end)) end++;
            if (!n->plain || end == n->text || *end || !isfinite(v))
                return fail_node(d, n, "%s must be a plain number, such as 1.3 (got '%s')", k->name,
                                 n->text);
            if (check_range(d, k, n, v, n->text)) return CL_EINPUT;
            *(double *)field = v;
            return 0;
        }
        case CL_K_INT: {
            if (need_scalar(d, k, n, "a whole number")) return CL_EINPUT;
            long double v;
            if (!n->plain || parse_int_text(n->text, &v) != 0)
                return fail_node(d, n, "%s must be a whole number (got '%s')", k->name, n->text);
            if (check_range(d, k, n, (double)v, n->text)) return CL_EINPUT;
            if (k->size == 4) *(int *)field = (int)v;
            else if (k->size == 8 && k->lo >= 0 && strcmp(k->name, "seed") == 0)
                *(uint64_t *)field = (uint64_t)strtoull(n->text, NULL, 10);
            else *(long *)field = (long)v;
            return 0;
        }
        case CL_K_QTY: {
            if (need_scalar(d, k, n, cl_dim_name(k->dim))) return CL_EINPUT;
            double v;
            if (cl_parse_quantity(n->text, k->dim, &v, why, sizeof why) != 0)
                return fail_node(d, n, "%s: %s", k->name, why);
            if (check_range(d, k, n, v, n->text)) return CL_EINPUT;
            *(double *)field = v;
            return 0;
        }
        case CL_K_ENUM: {
            if (need_scalar(d, k, n, "a name")) return CL_EINPUT;
            int idx = choice_index(k->choices, n->text);
            if (idx < 0)
                return fail_node(d, n, "%s: unknown value '%s' (expected one of: %s)", k->name,
                                 n->text, k->choices);
            *(int *)field = idx;
            return 0;
        }
        case CL_K_BOOL: {
            if (need_scalar(d, k, n, "true or false")) return CL_EINPUT;
            const char *t = n->text;
            if (!strcmp(t, "true") || !strcmp(t, "yes") || !strcmp(t, "on")) *(int *)field = 1;
            else if (!strcmp(t, "false") || !strcmp(t, "no") || !strcmp(t, "off"))
                *(int *)field = 0;
            else return fail_node(d, n, "%s must be true or false (got '%s')", k->name, t);
            return 0;
        }
        case CL_K_STRING: {
            if (need_scalar(d, k, n, "a string")) return CL_EINPUT;
            if (strlen(n->text) >= (size_t)k->size)
                return fail_node(d, n, "%s is longer than %d characters", k->name, k->size - 1);
            if (!strcmp(k->name, "name") && !cl_name_ok(n->text))
                return fail_node(d, n,
                                 "name '%s' must be one path component: letters, digits, '-', '_' "
                                 "and '.', not starting with '.'",
                                 n->text);
            snprintf((char *)field, (size_t)k->size, "%s", n->text);
            return 0;
        }
        case CL_K_VEC: return decode_vec(d, k, n, (double *)field);
        case CL_K_NUMLIST: return decode_numlist(d, k, n, base);
        case CL_K_ENUMSET: return decode_enumset(d, k, n, base);
        case CL_K_CELLS: return decode_cells(d, k, n, (cl_scene *)base);
        case CL_K_MAP: return decode_section(d, k, n, base);
    }
    return cl_fail(d->err, CL_EINTERNAL, "bad key type");
}

/* Where errors about key i of map n point: the key, or, for a value put
 * there by --set or a sweep (its key's line is the base scene's), the value. */
static seen_key key_place(const cl_key *k, const cl_ynode *n, size_t i)
{
    const cl_ynode *v = n->items[i];
    if (v->placed) return (seen_key){k, v, v->file, v->line, v->column};
    return (seen_key){k, v, n->file, n->key_line[i], n->key_column[i]};
}

static int decode_map(decoder *d, const cl_key *table, const cl_ynode *n, char *base,
                      const char *where)
{
    if (n->kind != CL_Y_MAP)
        return fail_node(d, n, "%s must be a map of keys (expected keys such as '%s')", where,
                         table[0].name);
    for (size_t i = 0; i < n->n; i++) {
        const cl_key *k = cl_key_find(table, n->keys[i]);
        if (!k) {
            char hint[400];
            suggest(table, n->keys[i], hint, sizeof hint);
            const seen_key at = key_place(NULL, n, i);
            return cl_fail_at(d->err, CL_EINPUT, at.file, at.line, at.column,
                              "unknown key '%s' in %s (%s)", n->keys[i], where, hint);
        }
        if (d->nseen == d->capseen) {
            int cap = d->capseen ? 2 * d->capseen : 64;
            seen_key *sk = realloc(d->seen, (size_t)cap * sizeof *sk);
            if (!sk) return cl_fail(d->err, CL_ENOMEM, "out of memory");
            d->seen = sk;
            d->capseen = cap;
        }
        d->seen[d->nseen++] = key_place(k, n, i);
        int rc = decode_value(d, k, n->items[i], base);
        if (rc) return rc;
    }
    for (const cl_key *k = table; k->name; k++) {
        if (!k->required || cl_ymap_get(n, k->name)) continue;
        return fail_node(d, n, "missing key '%s' in %s (%s)", k->name, where, k->doc);
    }
    return 0;
}

/* Fills every default (effect parameters too; they matter only when on). */
static int apply_defaults(decoder *d, const cl_key *table, char *base)
{
    for (const cl_key *k = table; k->name; k++) {
        if (k->type == CL_K_MAP) {
            int rc = apply_defaults(d, k->sub, base);
            if (rc) return rc;
            continue;
        }
        if (!k->dflt) continue;
        int rc;
        if (k->type == CL_K_NUMLIST || k->type == CL_K_ENUMSET) {
            cl_ydoc doc;
            rc = cl_ydoc_load_string(&doc, k->dflt, "(default)", d->err);
            if (rc) return rc;
            rc = decode_value(d, k, doc.root, base);
            cl_ydoc_free(&doc);
        } else {
            cl_ynode n = {.kind = CL_Y_SCALAR,
                          .text = (char *)k->dflt,
                          .plain = 1,
                          .file = "(default)",
                          .line = 0,
                          .column = 0};
            rc = decode_value(d, k, &n, base);
        }
        if (rc) return rc;
    }
    return 0;
}

/* Errors found after decoding point at the key that is wrong. */
static int fail_key(decoder *d, const cl_key *k, const cl_ynode *fallback, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static int fail_key(decoder *d, const cl_key *k, const cl_ynode *fallback, const char *fmt, ...)
{
    char msg[700];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    const seen_key *s = k ? seen(d, k) : NULL;
    if (s) return cl_fail_at(d->err, CL_EINPUT, s->file, s->line, s->column, "%s", msg);
    return fail_node(d, fallback, "%s", msg);
}

const cl_key *cl_scene_key_at(const char *path)
{
    const cl_key *table = cl_scene_key_table(), *k = NULL;
    char buf[128];
    snprintf(buf, sizeof buf, "%s", path);
    char *save = NULL;
    for (char *tok = strtok_r(buf, ".", &save); tok; tok = strtok_r(NULL, ".", &save)) {
        if (!table) return NULL;
        k = cl_key_find(table, tok);
        if (!k) return NULL;
        table = k->sub;
    }
    return k;
}

/* The decoder's side of an effect's check (core/scene_key.h). */
static int check_given(void *dec, const char *path)
{
    const cl_key *k = cl_scene_key_at(path);
    return k && seen(dec, k);
}

static int check_fail(void *dec, const char *path, const char *msg)
{
    decoder *d = dec;
    return fail_key(d, cl_scene_key_at(path), d->root, "%s", msg);
}

/* Each effect the scene lists checks its own keys (effects/<name>.c). */
static int check_effects(decoder *d, cl_scene *sc)
{
    const cl_scene_check chk = {d, check_given, check_fail};
    for (const cl_effect_scene *const *e = cl_effect_scenes; *e; e++) {
        if (!(*e)->check || !*(const int *)((const char *)sc + (*e)->on)) continue;
        int rc = (*e)->check(sc, &chk);
        if (rc) return rc;
    }
    return 0;
}

static int check_surface(decoder *d, const cl_scene *sc, const cl_ynode *root)
{
    const int sphere = sc->surface.kind == CL_SURFACE_SPHERE;
    if (sphere && !seen(d, cl_scene_key_at("surface.radius")))
        return fail_key(d, cl_scene_key_at("surface"), root,
                        "a sphere needs surface.radius (such as 'radius: 14 um')");
    if (!sphere && seen(d, cl_scene_key_at("surface.radius")))
        return fail_key(d, cl_scene_key_at("surface.radius"), root,
                        "surface.radius is only for a sphere (surface.kind is plane; use "
                        "effects.wall for a circular boundary)");
    return 0;
}

static int check_integrator(decoder *d, const cl_scene *sc, const cl_ynode *root)
{
    const cl_key *K;
    for (const cl_key *ik = cl_scene_key_at("integrator")->sub; ik->name; ik++) {
        char path[64], readers[128];
        snprintf(path, sizeof path, "integrator.%s", ik->name);
        if (!seen(d, K = cl_scene_key_at(path)) || integrator_uses(sc->integrator.method, ik->name))
            continue;
        cl_integrator_readers(ik->name, readers, sizeof readers);
        return fail_key(d, K, root, "integrator.%s is not used by method %s (only %s %s it)",
                        ik->name, INTEGRATOR_NAME(sc->integrator.method), readers,
                        strchr(readers, ',') ? "read" : "reads");
    }
    if (cl_integrator_variable(sc->integrator.method)) {
        if (!(sc->integrator.dt_min < sc->integrator.dt_max))
            return fail_key(d, cl_scene_key_at("integrator.dt_min"), root,
                            "integrator.dt_min (%g s) must be below dt_max (%g s)",
                            sc->integrator.dt_min * 3600.0, sc->integrator.dt_max * 3600.0);
        if (sc->noise.on && sc->noise.form == CL_NOISE_PER_STEP)
            return fail_key(
                d,
                (K = cl_scene_key_at("effects.noise.form")) && seen(d, K)
                    ? K
                    : cl_scene_key_at("effects.noise"),
                root,
                "integrator %s changes dt, and per_step noise depends on dt: use noise form: white "
                "(dt-consistent)",
                INTEGRATOR_NAME(sc->integrator.method));
    }
    return 0;
}

static const char *const INITIAL_KINDS[] = {"single", "list", "ring", "random"};

/* Refuses initial keys the kind does not use, and fills the defaults that
 * depend on the rest of the scene. */
static int check_initial_keys(decoder *d, cl_scene *sc, const cl_ynode *root)
{
    const cl_key *K;
    if (!seen(d, cl_scene_key_at("initial.length"))) sc->initial.length = cl_newborn_length(sc);
    for (const char *const *nm = (const char *const[]){"position", "angle", "length", "count",
                                                       "radius", "orientation", "cells", NULL};
         *nm; nm++) {
        char path[64];
        snprintf(path, sizeof path, "initial.%s", *nm);
        K = cl_scene_key_at(path);
        if (seen(d, K) && !cl_scene_initial_uses(sc->initial.kind, *nm))
            return fail_key(d, K, root,
                            "initial.%s is not used by initial kind '%s' (it takes: %s)", *nm,
                            INITIAL_KINDS[sc->initial.kind], INITIAL_USES[sc->initial.kind] + 5);
    }
    return 0;
}

static int check_initial(decoder *d, cl_scene *sc, const cl_ynode *root)
{
    const int sphere = sc->surface.kind == CL_SURFACE_SPHERE;
    const cl_key *K;
    int rc = check_initial_keys(d, sc, root);
    if (rc) return rc;
    int kind = sc->initial.kind;
    if ((kind == CL_INIT_RING || kind == CL_INIT_RANDOM) &&
        (!seen(d, cl_scene_key_at("initial.count")) || !seen(d, cl_scene_key_at("initial.radius"))))
        return fail_key(d, cl_scene_key_at("initial.kind"), root,
                        "initial kind '%s' needs count and radius", INITIAL_KINDS[kind]);
    if (kind == CL_INIT_LIST && !seen(d, cl_scene_key_at("initial.cells")))
        return fail_key(d, cl_scene_key_at("initial.kind"), root,
                        "initial kind 'list' needs cells: [{position: [x, y]}, ...]");
    if (kind == CL_INIT_RING && sphere)
        return fail_key(d, cl_scene_key_at("initial.kind"), root,
                        "initial kind 'ring' is for flat scenes (place cells near a wall)");
    if (kind == CL_INIT_RING && !seen(d, cl_scene_key_at("initial.orientation")))
        sc->initial.orientation = CL_ORIENT_TANGENTIAL;
    if (kind == CL_INIT_LIST)
        for (int i = 0; i < sc->initial.ncells; i++)
            if (isnan(sc->initial.cells[i].length))
                sc->initial.cells[i].length = sc->initial.length;
    if (kind == CL_INIT_SINGLE && !sphere && seen(d, K = cl_scene_key_at("initial.position")) &&
        sc->initial.position[2] != 0.0)
        return fail_key(d, K, root, "initial.position has z = %g um, but the plane is z = 0",
                        sc->initial.position[2]);
    return 0;
}

/* The paper's condition for attaching rods by their centres to a sphere,
 * and cells given by position must start on it (the centre has no tangent
 * plane). */
static int check_on_sphere(decoder *d, const cl_scene *sc, const cl_ynode *root)
{
    const double d0 = sc->cells.diameter, R = sc->surface.radius;
    double lmax = cl_scene_longest_cell(sc), lift = sqrt(R * R + 0.25 * lmax * lmax) - R;
    if (!(lift < 0.5 * d0))
        return fail_key(d, cl_scene_key_at("surface.radius"), root,
                        "sphere radius %g um is too small for cells of length %g um: their tips "
                        "lift %.3g um off the surface, "
                        "which must stay below d0/2 = %g um (expected a radius above %.3g um)",
                        R, lmax, lift, 0.5 * d0, (0.25 * lmax * lmax - 0.25 * d0 * d0) / d0);
    const int list = sc->initial.kind == CL_INIT_LIST;
    int n =
        list ? sc->initial.ncells
             : (sc->initial.kind == CL_INIT_SINGLE && seen(d, cl_scene_key_at("initial.position"))
                    ? 1
                    : 0);
    for (int i = 0; i < n; i++) {
        const double *x = list ? sc->initial.cells[i].x : sc->initial.position;
        double r = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
        if (!(fabs(r - R) <= 0.5 * d0))
            return fail_key(d, cl_scene_key_at(list ? "initial.cells" : "initial.position"), root,
                            "initial cell %d lies %g um from the centre, off the sphere of radius "
                            "%g um (expected within d0/2 = %g um of it)",
                            i, r, R, 0.5 * d0);
    }
    return 0;
}

/* A scene whose every stop can never be met would run for ever: refused at
 * the first such stop (scene_stops.c says which, and why). */
static int check_stop_reachable(decoder *d, const cl_scene *sc, const cl_ynode *root)
{
    char why[1000];
    const char *key = cl_scene_unreachable_stop(sc, why, sizeof why);
    return key ? fail_key(d, cl_scene_key_at(key), root, "%s", why) : 0;
}

static int check_stop(decoder *d, const cl_scene *sc, const cl_ynode *root)
{
    if (sc->stop.coverage == 0 && sc->stop.cells == 0 && sc->stop.time == 0 && sc->stop.steps == 0)
        return fail_key(d, cl_scene_key_at("stop"), root,
                        "stop needs at least one of coverage, cells, time, steps");
    if (sc->stop.coverage > 0 && cl_scene_reference_area(sc) == 0.0)
        return fail_key(d, cl_scene_key_at("stop.coverage"), root,
                        "stop.coverage needs a bounded surface (a sphere, a wall or a channel); a "
                        "free colony has none (use cells or time)");
    /* Coverage sums the cells' areas, so above 1 they must overlap. For rods
     * side by side at axis spacing s the coverage is d0/s; at coverage 2,
     * s = d0/2 and each backbone lies inside its neighbours' bodies, where
     * the contact model (forces along the shortest distance between two
     * backbones) stops describing a monolayer. Runs towards it end by their
     * guards or not at all, so a stop at coverage >= 2 cannot be met. */
    if (sc->stop.coverage >= CL_MAX_REACHABLE_COVERAGE)
        return fail_key(d, cl_scene_key_at("stop.coverage"), root,
                        "stop.coverage = %g cannot be reached: coverage %g or more means every "
                        "cell's backbone inside its neighbours' bodies (expected below %g)",
                        sc->stop.coverage, CL_MAX_REACHABLE_COVERAGE, CL_MAX_REACHABLE_COVERAGE);
    return check_stop_reachable(d, sc, root);
}

/* analysis.defects: only with the defects observable, and a mesh no coarser
 * than the coarse-graining (the director must turn by much less than pi/2
 * along an edge for the winding to be unambiguous, docs/model.md). */
static int check_defects(decoder *d, const cl_scene *sc, const cl_ynode *root)
{
    const cl_key *K = cl_scene_key_at("analysis.defects");
    if (sc->analysis.defects.on && !(sc->analysis.observables & CL_OBS_DEFECTS))
        return fail_key(d, K, root,
                        "analysis.defects sets the defects observable's parameters, but "
                        "analysis.observables does not name defects (add it to the list)");
    double r_c = sc->analysis.defects.radius > 0 ? sc->analysis.defects.radius
                                                 : CL_DEFECT_RADIUS_D0 * sc->cells.diameter;
    if (sc->analysis.defects.spacing > r_c)
        return fail_key(d, cl_scene_key_at("analysis.defects.spacing"), root,
                        "analysis.defects.spacing = %g um is coarser than the radius %g um (the "
                        "mesh must resolve the coarse-grained director: at most the radius)",
                        sc->analysis.defects.spacing, r_c);
    return 0;
}

static int check_analysis(decoder *d, cl_scene *sc, const cl_ynode *root)
{
    const cl_key *K;
    if (!sc->analysis.on) return 0;
    if (sc->analysis.ncoverages > 0 && cl_scene_reference_area(sc) == 0.0) {
        if (seen(d, K = cl_scene_key_at("analysis.coverages")))
            return fail_key(d, K, root,
                            "analysis.coverages needs a bounded surface; a free colony has no "
                            "coverage (use analysis.every, and coverages: [])");
        sc->analysis.ncoverages = 0; /* the default list does not apply to a free colony */
    }
    if (sc->analysis.ncoverages == 0 && sc->analysis.every == 0)
        return fail_key(d, cl_scene_key_at("analysis"), root,
                        "analysis needs coverages or every (when to analyse)");
    if (sc->analysis.observables & CL_OBS_PRESSURE) sc->output.stress = 1;
    return check_defects(d, sc, root);
}

/* The checks that need the whole scene, in the order their errors are
 * reported: the surface, the integrator, the initial cells, each effect,
 * the sphere's fit, the stop and the analysis. */
static int validate(decoder *d, cl_scene *sc, const cl_ynode *root)
{
    int rc = check_surface(d, sc, root);
    if (!rc) rc = check_integrator(d, sc, root);
    if (!rc) rc = check_initial(d, sc, root);
    if (!rc) rc = check_effects(d, sc);
    if (!rc && sc->surface.kind == CL_SURFACE_SPHERE) rc = check_on_sphere(d, sc, root);
    if (!rc) rc = check_stop(d, sc, root);
    if (!rc) rc = check_analysis(d, sc, root);
    return rc;
}

int cl_scene_decode(cl_scene *sc, const cl_ydoc *doc, cl_error *err)
{
    decoder *d = calloc(1, sizeof *d);
    if (!d) return cl_fail(err, CL_ENOMEM, "out of memory");
    d->err = err;
    d->root = doc->root;
    memset(sc, 0, sizeof *sc);
    int rc = apply_defaults(d, cl_scene_key_table(), (char *)sc);
    if (!rc && !doc->root)
        rc = cl_fail_at(err, CL_EINPUT, doc->file, 1, 1,
                        "empty scene (expected keys surface, effects, initial, stop)");
    if (!rc) rc = decode_map(d, cl_scene_key_table(), doc->root, (char *)sc, "the scene");
    if (!rc) rc = validate(d, sc, doc->root);
    if (!rc) snprintf(sc->source, sizeof sc->source, "%s", doc->file);
    free(d->seen);
    free(d);
    if (rc) cl_scene_free(sc);
    return rc;
}

int cl_scene_load(cl_scene *sc, const char *path, const char *const *sets, int nsets, cl_error *err)
{
    cl_ydoc doc;
    int rc = cl_ydoc_load_file(&doc, path, err);
    if (rc) return rc;
    for (int i = 0; i < nsets && !rc; i++) {
        const char *eq = strchr(sets[i], '=');
        if (!eq) {
            rc = cl_fail_at(err, CL_EINPUT, "--set", 0, 0, "'%s' is not key.path=value", sets[i]);
            break;
        }
        char key[256];
        snprintf(key, sizeof key, "%.*s", (int)(eq - sets[i]), sets[i]);
        rc = cl_ydoc_set(&doc, key, eq + 1, err);
    }
    if (!rc) rc = cl_scene_decode(sc, &doc, err);
    if (rc) cl_ydoc_error_context(&doc, err);
    cl_ydoc_free(&doc);
    return rc;
}

int cl_scene_check_path(const char *path, char *hint, unsigned long size)
{
    const cl_key *table = cl_scene_key_table();
    char buf[256], where[256] = "the scene";
    snprintf(buf, sizeof buf, "%s", path);
    char *save = NULL;
    hint[0] = 0;
    for (char *tok = strtok_r(buf, ".", &save); tok; tok = strtok_r(NULL, ".", &save)) {
        if (!table) {
            snprintf(hint, size, "%s takes no sub-keys", where);
            return -1;
        }
        const cl_key *k = cl_key_find(table, tok);
        if (!k) {
            char s2[400];
            suggest(table, tok, s2, sizeof s2);
            snprintf(hint, size, "no key '%s' in %s: %s", tok, where, s2);
            return -1;
        }
        snprintf(where, sizeof where, "%s", k->name);
        table = k->type == CL_K_MAP ? k->sub : NULL;
    }
    return 0;
}
