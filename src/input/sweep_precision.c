/* sweep_precision.c: a sweep's precision target read from its map
 * (sweep_precision.h), with every field's place kept for later errors, and
 * its canonical JSON; and the target read back from that JSON. */
#include "sweep_precision.h"
#include "../base/strbuf.h"
#include "units.h"
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int cl_sweep_parse_whole(const char *t, long long *out)
{
    char *end;
    errno = 0;
    long long v = strtoll(t, &end, 10);
    if (errno || end == t || *end) return -1;
    *out = v;
    return 0;
}

static cl_sweep_at at_node(const cl_ynode *n) { return (cl_sweep_at){n->line, n->column}; }

/* a finite number (plain text, no unit) */
static int parse_number(const cl_ynode *v, double *x)
{
    if (v->kind != CL_Y_SCALAR) return -1;
    char *end;
    errno = 0;
    *x = strtod(v->text, &end);
    return errno || end == v->text || *end || !isfinite(*x) ? -1 : 0;
}

static int read_observables(cl_error *err, const cl_ynode *v, cl_precision *p)
{
    size_t n = v->kind == CL_Y_SEQ ? v->n : 1;
    if ((v->kind != CL_Y_SEQ && v->kind != CL_Y_SCALAR) || n == 0 || n > CL_PRECISION_MAX_OBS)
        return cl_fail_at(
            err, CL_EINPUT, v->file, v->line, v->column,
            "precision.observable must be a slice table's column (such as S) or a list "
            "of 1 to %d of them",
            CL_PRECISION_MAX_OBS);
    for (size_t k = 0; k < n; k++) {
        const cl_ynode *o = v->kind == CL_Y_SEQ ? v->items[k] : v;
        size_t len = o->kind == CL_Y_SCALAR ? strlen(o->text) : 0;
        if (len == 0 || len >= sizeof p->observables[0] ||
            strspn(o->text, "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") !=
                len)
            return cl_fail_at(
                err, CL_EINPUT, o->file, o->line, o->column,
                "precision.observable: expected a column name of letters, digits and '_' "
                "(such as S or theta_dot), at most %zu characters",
                sizeof p->observables[0] - 1);
        snprintf(p->observables[k], sizeof p->observables[k], "%s", o->text);
        p->at_observable[k] = at_node(o);
    }
    p->nobservables = (int)n;
    return 0;
}

static int read_frame(cl_error *err, const cl_ynode *v, cl_precision *p)
{
    p->at_frame = at_node(v);
    if (v->kind != CL_Y_MAP || v->n != 1 ||
        (strcmp(v->keys[0], "coverage") && strcmp(v->keys[0], "time")))
        return cl_fail_at(
            err, CL_EINPUT, v->file, v->line, v->column,
            "precision.frame must be {coverage: C} or {time: T} (an analysed frame of "
            "the scene, such as {coverage: 1.0} or {time: 11 h})");
    const cl_ynode *x = v->items[0];
    p->at_frame = at_node(x);
    p->by_time = !strcmp(v->keys[0], "time");
    if (p->by_time) {
        char why[200];
        if (x->kind != CL_Y_SCALAR ||
            cl_parse_quantity(x->text, CL_DIM_TIME, &p->frame, why, sizeof why) != 0 ||
            !(p->frame >= 0) || !isfinite(p->frame))
            return cl_fail_at(err, CL_EINPUT, x->file, x->line, x->column,
                              "precision.frame.time must be a time of at least 0, such as 11 h");
    } else if (parse_number(x, &p->frame) != 0 || !(p->frame > 0))
        return cl_fail_at(err, CL_EINPUT, x->file, x->line, x->column,
                          "precision.frame.coverage must be a number above 0, such as 1.0");
    return 0;
}

static int read_slices(cl_error *err, const cl_ynode *v, cl_precision *p)
{
    p->at_slices = at_node(v);
    if (v->kind == CL_Y_SCALAR) {
        static const char *const names[] = {"all", "upper-half", "lower-half"};
        for (int k = 0; k < 3; k++)
            if (!strcmp(v->text, names[k])) {
                p->slices_kind = k;
                return 0;
            }
    } else if (v->kind == CL_Y_MAP) {
        const cl_ynode *from = cl_ymap_get(v, "from"), *to = cl_ymap_get(v, "to");
        long long a, b;
        if (from && to && v->n == 2 && from->kind == CL_Y_SCALAR && to->kind == CL_Y_SCALAR &&
            cl_sweep_parse_whole(from->text, &a) == 0 && cl_sweep_parse_whole(to->text, &b) == 0) {
            if (a < 0 || b < a || b > LONG_MAX)
                return cl_fail_at(
                    err, CL_EINPUT, to->file, to->line, to->column,
                    "precision.slices: from %lld to %lld is no range of slices (slices "
                    "count from 0, and to may not be below from)",
                    a, b);
            p->slices_kind = CL_SLICES_RANGE;
            p->slice_from = (long)a;
            p->slice_to = (long)b;
            return 0;
        }
    }
    return cl_fail_at(err, CL_EINPUT, v->file, v->line, v->column,
                      "precision.slices must be all, upper-half, lower-half or {from: A, to: B} "
                      "(slice indices, inclusive)");
}

static int read_error(cl_error *err, const cl_ynode *v, int relative, cl_precision *p)
{
    p->at_error = at_node(v);
    p->relative = relative;
    double x = -1;
    int pct = 0;
    if (v->kind == CL_Y_SCALAR && relative) {
        size_t len = strlen(v->text);
        pct = len > 1 && v->text[len - 1] == '%';
        if (pct) {
            char buf[64];
            snprintf(buf, sizeof buf, "%.*s", (int)(len - 1), v->text);
            cl_ynode t = *v;
            t.text = buf;
            if (parse_number(&t, &x) != 0) x = -1;
            x /= 100;
        } else if (parse_number(v, &x) != 0) x = -1;
    } else if (parse_number(v, &x) != 0) x = -1;
    if (relative && !(x > 0 && x < 1))
        return cl_fail_at(err, CL_EINPUT, v->file, v->line, v->column,
                          "precision.relative_error must be above 0 and below 1 (a fraction of the "
                          "slice's mean, such as 0.05 or 5%%)");
    if (!relative && !(x > 0))
        return cl_fail_at(err, CL_EINPUT, v->file, v->line, v->column,
                          "precision.standard_error must be a number above 0 (in the observable's "
                          "unit, such as 0.02 for S)");
    p->error = x;
    return 0;
}

static int read_seed_count(cl_error *err, const cl_ynode *v, const char *what, long long lo,
                           long long hi, long long *out)
{
    if (v->kind != CL_Y_SCALAR || cl_sweep_parse_whole(v->text, out) != 0 || *out < lo || *out > hi)
        return cl_fail_at(err, CL_EINPUT, v->file, v->line, v->column,
                          "precision.seeds.%s must be a whole number from %lld to %lld", what, lo,
                          hi);
    return 0;
}

static int read_seeds(cl_error *err, const cl_ynode *v, size_t max_seeds, cl_precision *p)
{
    if (v->kind != CL_Y_MAP)
        return cl_fail_at(err, CL_EINPUT, v->file, v->line, v->column,
                          "precision.seeds must be {pilot: P, max: M} (and first: F, default 1)");
    p->first_seed = 1;
    const cl_ynode *pilot = NULL, *max = NULL;
    for (size_t i = 0; i < v->n; i++) {
        const cl_ynode *x = v->items[i];
        long long w;
        int rc = 0;
        if (!strcmp(v->keys[i], "pilot")) {
            pilot = x;
            if (!(rc = read_seed_count(err, x, "pilot", 2, (long long)max_seeds, &w)))
                p->pilot = (long)w;
        } else if (!strcmp(v->keys[i], "max")) {
            max = x;
            if (!(rc = read_seed_count(err, x, "max", 2, (long long)max_seeds, &w)))
                p->max = (long)w;
        } else if (!strcmp(v->keys[i], "first")) {
            if (!(rc = read_seed_count(err, x, "first", 0, LLONG_MAX - (long long)max_seeds, &w)))
                p->first_seed = w;
        } else
            return cl_fail_at(err, CL_EINPUT, v->file, v->key_line[i], v->key_column[i],
                              "unknown key '%s' in precision.seeds (expected pilot, max, first)",
                              v->keys[i]);
        if (rc) return rc;
    }
    if (!pilot || !max)
        return cl_fail_at(err, CL_EINPUT, v->file, v->line, v->column,
                          "precision.seeds needs pilot and max, such as {pilot: 8, max: 96}");
    p->at_pilot = at_node(pilot);
    p->at_max = at_node(max);
    if (p->max < p->pilot)
        return cl_fail_at(
            err, CL_EINPUT, max->file, max->line, max->column,
            "precision.seeds.max (%ld) is below the pilot (%ld): the maximum may not be "
            "below the minimum",
            p->max, p->pilot);
    return 0;
}

/* the target's canonical JSON: its keys as a sweep file writes them, sorted, every default
   spelled out (read back by cl_precision_parse_json) */
static char *precision_json(const cl_precision *p)
{
    cl_strbuf b = {0};
    if (p->by_time)
        cl_strbuf_addf(&b, "{\"frame\":{\"time\":\"%.17g h\"},\"observable\":[", p->frame);
    else cl_strbuf_addf(&b, "{\"frame\":{\"coverage\":%.17g},\"observable\":[", p->frame);
    for (int k = 0; k < p->nobservables; k++)
        cl_strbuf_addf(&b, "%s\"%s\"", k ? "," : "", p->observables[k]);
    cl_strbuf_add(&b, "],");
    if (p->relative) cl_strbuf_addf(&b, "\"relative_error\":%.17g,", p->error);
    cl_strbuf_addf(&b, "\"seeds\":{\"first\":%lld,\"max\":%ld,\"pilot\":%ld},\"slices\":",
                   p->first_seed, p->max, p->pilot);
    static const char *const names[] = {"\"all\"", "\"upper-half\"", "\"lower-half\""};
    if (p->slices_kind == CL_SLICES_RANGE)
        cl_strbuf_addf(&b, "{\"from\":%ld,\"to\":%ld}", p->slice_from, p->slice_to);
    else cl_strbuf_add(&b, names[p->slices_kind]);
    if (!p->relative) cl_strbuf_addf(&b, ",\"standard_error\":%.17g", p->error);
    cl_strbuf_add(&b, "}");
    return cl_strbuf_take(&b);
}

/* precision: {...} of a case (or of the sweep) into the sweep's targets; c->precision names it */
int cl_precision_read(const cl_ynode *v, const char *file, size_t max_seeds, cl_precision *out,
                      cl_error *err)
{
    if (v->kind != CL_Y_MAP)
        return cl_fail_at(err, CL_EINPUT, v->file, v->line, v->column,
                          "precision must be a map {observable, frame, slices, standard_error or "
                          "relative_error, seeds}");
    cl_precision p = {.at = at_node(v)};
    *out = p;
    snprintf(p.file, sizeof p.file, "%s", v->file ? v->file : file);
    const cl_ynode *error = NULL;
    int seen[6] = {0};
    static const char *const keys[] = {"observable",     "frame", "slices", "standard_error",
                                       "relative_error", "seeds", NULL};
    for (size_t i = 0; i < v->n; i++) {
        int k = 0;
        while (keys[k] && strcmp(keys[k], v->keys[i])) k++;
        if (!keys[k])
            return cl_fail_at(err, CL_EINPUT, v->file, v->key_line[i], v->key_column[i],
                              "unknown key '%s' in precision (expected observable, frame, slices, "
                              "standard_error, relative_error, seeds)",
                              v->keys[i]);
        const cl_ynode *x = v->items[i];
        int rc = 0;
        switch (k) {
            case 0: rc = read_observables(err, x, &p); break;
            case 1: rc = read_frame(err, x, &p); break;
            case 2: rc = read_slices(err, x, &p); break;
            case 3:
            case 4:
                if (error)
                    return cl_fail_at(err, CL_EINPUT, v->file, v->key_line[i], v->key_column[i],
                                      "precision takes standard_error or relative_error, not both");
                error = x;
                rc = read_error(err, x, k == 4, &p);
                break;
            default: rc = read_seeds(err, x, max_seeds, &p); break;
        }
        if (rc) return rc;
        seen[k] = 1;
    }
    const char *missing = !seen[0]   ? "observable (such as S)"
                          : !seen[1] ? "frame (such as {coverage: 1.0})"
                          : !error   ? "standard_error or relative_error"
                          : !seen[5] ? "seeds ({pilot: P, max: M})"
                                     : NULL;
    if (missing)
        return cl_fail_at(err, CL_EINPUT, v->file, v->line, v->column, "precision needs %s",
                          missing);
    if (!(p.json = precision_json(&p))) return cl_fail(err, CL_ENOMEM, "out of memory");
    *out = p;
    return 0;
}

int cl_precision_parse_json(const char *json, const char *name, cl_precision *out, cl_error *err)
{
    memset(out, 0, sizeof *out);
    cl_ydoc doc;
    int rc = cl_ydoc_load_string(&doc, json, name, err);
    if (rc) return rc;
    rc = doc.root ? cl_precision_read(doc.root, name, CL_SWEEP_MAX_AXIS, out, err)
                  : cl_fail_at(err, CL_EINPUT, name, 1, 1, "an empty precision target");
    if (!rc) snprintf(out->file, sizeof out->file, "%s", name);
    cl_ydoc_free(&doc);
    return rc;
}
