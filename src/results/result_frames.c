/* result_frames.c: a result's frame index and frames (result_frames.h). Before
 * anything is read, every per-cell element must have the position's (T, N)
 * leading shape, or the file is refused as not a colony result. A frame's
 * cells are its leading rows with id >= 0. Geometry and sizes come from a
 * plain text search of the scene's canonical JSON, with defaults for a key
 * that is absent. Each cl_frames_read opens (and checks) the file anew. */
#include "result_frames.h"
#include "h5util.h"
#include <errno.h>
#include <hdf5.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A number in the scene's canonical JSON: the value of key inside the object
 * that follows anchor ("9 um" or 0.5; internal units). NAN-free: def when absent. */
static double scene_number(const char *json, const char *anchor, const char *key, double def)
{
    const char *a = strstr(json, anchor);
    if (!a) return def;
    a += strlen(anchor);
    if (*a != '{') return def;
    int depth = 0;
    size_t klen = strlen(key);
    for (const char *p = a; *p; p++) {
        if (*p == '{' || *p == '[') depth++;
        else if (*p == '}' || *p == ']') {
            if (--depth == 0) break;
        } else if (depth == 1 && !strncmp(p, key, klen)) {
            const char *v = p + klen;
            if (*v == '"') v++;
            char *end;
            double d = strtod(v, &end);
            return end == v ? def : d;
        }
    }
    return def;
}

static int read_scene(hid_t f, cl_frames *fr)
{
    fr->geometry = CL_FRAMES_PLANE;
    fr->diameter = 1.0;
    fr->growth_rate = 3.0;
    fr->growth_spread = 0.5;
    if (H5Lexists(f, "/colony", H5P_DEFAULT) <= 0) return 0;
    hid_t g = H5Gopen2(f, "/colony", H5P_DEFAULT);
    if (g < 0) return 0;
    char *json = cl_h5_str_attr(g, "scene");
    if (json) {
        if (strstr(json, "\"kind\":\"sphere\"")) {
            fr->geometry = CL_FRAMES_SPHERE;
            fr->radius = scene_number(json, "\"surface\":", "\"radius\":", 0);
        } else if (strstr(json, "\"wall\":{")) {
            fr->geometry = CL_FRAMES_WALL;
            fr->radius = scene_number(json, "\"wall\":", "\"radius\":", 0);
        } else if (strstr(json, "\"channel\":{")) {
            fr->geometry = CL_FRAMES_CHANNEL;
            fr->channel_width = scene_number(json, "\"channel\":", "\"width\":", 0);
            fr->channel_outlet = scene_number(json, "\"channel\":", "\"outlet\":", 0);
        }
        fr->diameter = scene_number(json, "\"cells\":", "\"diameter\":", 1.0);
        fr->growth_rate = scene_number(json, "\"growth\":", "\"rate\":", 3.0);
        fr->growth_spread = scene_number(json, "\"growth\":", "\"spread\":", 0.5);
    }
    free(json);
    H5Gclose(g);
    int ok = isfinite(fr->diameter) && fr->diameter > 0 && isfinite(fr->radius) &&
             fr->radius >= 0 && isfinite(fr->growth_rate) && isfinite(fr->growth_spread) &&
             isfinite(fr->channel_width) && isfinite(fr->channel_outlet);
    return ok ? 0 : -1;
}

static int dims_of(hid_t f, const char *path, int rank, hsize_t *d)
{
    if (H5Lexists(f, path, H5P_DEFAULT) <= 0) return -1;
    hid_t ds = H5Dopen2(f, path, H5P_DEFAULT);
    if (ds < 0) return -1;
    hid_t sp = H5Dget_space(ds);
    int r = H5Sget_simple_extent_ndims(sp);
    if (r == rank) H5Sget_simple_extent_dims(sp, d, NULL);
    H5Sclose(sp);
    H5Dclose(ds);
    return r == rank ? 0 : -1;
}

static int link_exists(hid_t f, const char *path) { return cl_h5_link_state(f, path) > 0; }

/* The per-cell elements besides position and id (the last two optional). */
static const struct {
    const char *path;
    int dim;
} ELEM[] = {
    {"/particles/cells/axis/value", 3},        {"/particles/cells/length/value", 1},
    {"/particles/cells/growth_rate/value", 1}, {"/particles/cells/birth_time/value", 1},
    {"/particles/cells/parent/value", 1},      {"/particles/cells/velocity/value", 3},
    {"/particles/cells/virial/value", 9},
};
#define NELEM (sizeof ELEM / sizeof *ELEM)

/* Every object the frames are read from that is there opens: a damaged file
 * is said to be one (HDF5's message), not taken for a file of another kind. */
static int objects_open(hid_t f, const char *file, cl_error *err)
{
    static const char *const MAIN[] = {"/h5md",
                                       "/colony",
                                       "/particles/cells/position/value",
                                       "/particles/cells/position/time",
                                       "/particles/cells/position/step",
                                       "/particles/cells/id/value"};
    size_t nmain = sizeof MAIN / sizeof *MAIN;
    for (size_t k = 0; k < nmain + NELEM; k++) {
        const char *path = k < nmain ? MAIN[k] : ELEM[k - nmain].path;
        int there = cl_h5_link_state(f, path);
        hid_t o = there > 0 ? H5Oopen(f, path, H5P_DEFAULT) : 0;
        if (there < 0 || o < 0) {
            char what[96];
            snprintf(what, sizeof what, "open %s", path);
            return cl_h5_fail(err, file, what);
        }
        if (there > 0) H5Oclose(o);
    }
    return 0;
}

/* the H5MD particle frames colony writes: every per-cell element of the
 * position's (T, N) leading shape; pd: (T, N, 3) */
static int check_layout(hid_t f, const char *file, hsize_t pd[3], cl_error *err)
{
    hsize_t id[2], td[1], sd[1];
    if (objects_open(f, file, err)) return err->code;
    if (!link_exists(f, "/h5md") || !link_exists(f, "/particles/cells/position/value") ||
        dims_of(f, "/particles/cells/position/value", 3, pd) ||
        dims_of(f, "/particles/cells/id/value", 2, id) ||
        dims_of(f, "/particles/cells/position/time", 1, td) || pd[2] != 3 || id[0] != pd[0] ||
        id[1] != pd[1] || td[0] != pd[0]) {
        return cl_fail_at(err, CL_EINPUT, file, 0, 0,
                          "not a colony result (expected H5MD particle frames under "
                          "/particles/cells: position, id, time)");
    }
    /* every per-cell element has the position's (T, N) leading shape, and the
     * step index one entry per frame: what the readers and the XDMF
     * hyperslabs rely on */
    for (size_t e = 0; e < NELEM; e++) {
        hsize_t d[3] = {0, 0, 0};
        int optional = e >= 5, rank = ELEM[e].dim > 1 ? 3 : 2;
        if (optional && !link_exists(f, ELEM[e].path)) continue;
        if (dims_of(f, ELEM[e].path, rank, d) || d[0] != pd[0] || d[1] != pd[1] ||
            (rank == 3 && d[2] != (hsize_t)ELEM[e].dim)) {
            return cl_fail_at(err, CL_EINPUT, file, 0, 0,
                              "not a colony result: %s is missing or not of shape (%llu, %llu%s)",
                              ELEM[e].path, (unsigned long long)pd[0], (unsigned long long)pd[1],
                              ELEM[e].dim == 3   ? ", 3"
                              : ELEM[e].dim == 9 ? ", 9"
                                                 : "");
        }
    }
    if (dims_of(f, "/particles/cells/position/step", 1, sd) || sd[0] != pd[0]) {
        return cl_fail_at(
            err, CL_EINPUT, file, 0, 0,
            "not a colony result: /particles/cells/position/step is missing or not of shape (%llu)",
            (unsigned long long)pd[0]);
    }
    /* T x N ids are read at once and up to 9 N doubles per frame: refuse sizes that overflow */
    if (pd[1] > SIZE_MAX / (9 * sizeof(double)) ||
        (pd[0] && pd[1] > SIZE_MAX / sizeof(long long) / pd[0])) {
        return cl_fail_at(err, CL_EINPUT, file, 0, 0,
                          "implausible particle frames: %llu frames of %llu cells",
                          (unsigned long long)pd[0], (unsigned long long)pd[1]);
    }
    return 0;
}

/* the time, step and cell count of every frame */
static int read_index(hid_t f, cl_frames *fr, long long *ids)
{
    int bad = 0;
    if (fr->nframes) {
        hid_t d = H5Dopen2(f, "/particles/cells/position/time", H5P_DEFAULT);
        bad |= d < 0 || H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, fr->time) < 0;
        if (d >= 0) H5Dclose(d);
        d = H5Dopen2(f, "/particles/cells/position/step", H5P_DEFAULT);
        bad |= d < 0 || H5Dread(d, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, fr->step) < 0;
        if (d >= 0) H5Dclose(d);
        if (fr->nmax) {
            d = H5Dopen2(f, "/particles/cells/id/value", H5P_DEFAULT);
            bad |= d < 0 || H5Dread(d, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, ids) < 0;
            if (d >= 0) H5Dclose(d);
        }
    }
    if (!bad)
        for (size_t k = 0; k < fr->nframes; k++) {
            size_t n = 0;
            while (n < fr->nmax && ids[k * fr->nmax + n] >= 0) n++;
            fr->count[k] = n;
        }
    return bad;
}

int cl_frames_open(const char *file, cl_frames *fr, cl_error *err)
{
    memset(fr, 0, sizeof *fr);
    cl_h5_quiet();
    hid_t f = cl_h5_open_checked(file, H5F_ACC_RDONLY, err);
    if (f < 0) return err->code;
    hsize_t pd[3];
    if (check_layout(f, file, pd, err)) {
        H5Fclose(f);
        return err->code;
    }
    fr->nframes = pd[0];
    fr->nmax = pd[1];
    fr->has_virial = link_exists(f, "/particles/cells/virial/value");
    fr->has_velocity = link_exists(f, "/particles/cells/velocity/value");
    size_t T = fr->nframes ? fr->nframes : 1, N = fr->nmax ? fr->nmax : 1;
    fr->time = malloc(T * sizeof *fr->time);
    fr->step = malloc(T * sizeof *fr->step);
    fr->count = calloc(T, sizeof *fr->count);
    long long *ids = malloc(T * N * sizeof *ids);
    if (!fr->time || !fr->step || !fr->count || !ids) {
        free(ids);
        cl_frames_free(fr);
        H5Fclose(f);
        return cl_fail_at(err, CL_ENOMEM, file, 0, 0,
                          "out of memory for the frame index (%zu frames of %zu cells)", T, N);
    }
    int bad = read_index(f, fr, ids);
    free(ids);
    int bad_scene = !bad && read_scene(f, fr) != 0;
    H5Fclose(f);
    if (bad_scene) {
        cl_frames_free(fr);
        return cl_fail_at(err, CL_EINPUT, file, 0, 0,
                          "the scene stored in /colony (attribute scene) has a cell diameter, "
                          "radius or growth rate that is not a finite positive number");
    }
    if (bad) {
        cl_frames_free(fr);
        return cl_h5_fail(err, file, "read the frame index");
    }
    if (fr->nframes == 0) {
        cl_frames_free(fr);
        return cl_fail_at(err, CL_EINPUT, file, 0, 0, "the result has no particle frames");
    }
    if (!(fr->path = strdup(file))) {
        cl_frames_free(fr);
        return cl_fail(err, CL_ENOMEM, "out of memory");
    }
    return 0;
}

void cl_frames_free(cl_frames *f)
{
    free(f->time);
    free(f->step);
    free(f->count);
    free(f->path);
    f->path = NULL;
    f->time = NULL;
    f->step = NULL;
    f->count = NULL;
}

/* Rows [0, n) of frame k of a (T, N[, dim]) dataset. */
static int read_rows(hid_t f, const char *path, hid_t type, size_t k, size_t n, int dim, void *out)
{
    hid_t d = H5Dopen2(f, path, H5P_DEFAULT);
    if (d < 0) return -1;
    hid_t fs = H5Dget_space(d);
    int rank = H5Sget_simple_extent_ndims(fs);
    hsize_t start[3] = {k, 0, 0}, count[3] = {1, n, (hsize_t)dim};
    herr_t rc = H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, count, NULL);
    hsize_t m = n * (hsize_t)dim;
    hid_t ms = H5Screate_simple(1, &m, NULL);
    if (rc >= 0 && rank == (dim > 1 ? 3 : 2)) rc = H5Dread(d, type, ms, fs, H5P_DEFAULT, out);
    else rc = -1;
    H5Sclose(ms);
    H5Sclose(fs);
    H5Dclose(d);
    return rc < 0 ? -1 : 0;
}

int cl_frames_read(const cl_frames *fr, size_t k, cl_frame_cells *c, cl_error *err)
{
    memset(c, 0, sizeof *c);
    if (k >= fr->nframes)
        return cl_fail_at(err, CL_EINPUT, fr->path, 0, 0, "no frame %zu (the result has %zu)", k,
                          fr->nframes);
    size_t n = fr->count[k], m = n ? n : 1;
    c->n = n;
    c->time = fr->time[k];
    c->step = fr->step[k];
    c->x = malloc(3 * m * sizeof *c->x);
    c->u = malloc(3 * m * sizeof *c->u);
    c->l = malloc(m * sizeof *c->l);
    c->g = malloc(m * sizeof *c->g);
    c->birth = malloc(m * sizeof *c->birth);
    c->id = malloc(m * sizeof *c->id);
    c->parent = malloc(m * sizeof *c->parent);
    if (fr->has_velocity) c->v = malloc(3 * m * sizeof *c->v);
    if (fr->has_virial) c->virial = malloc(9 * m * sizeof *c->virial);
    if (!c->x || !c->u || !c->l || !c->g || !c->birth || !c->id || !c->parent ||
        (fr->has_velocity && !c->v) || (fr->has_virial && !c->virial)) {
        cl_frame_cells_free(c);
        return cl_fail(err, CL_ENOMEM, "out of memory reading frame %zu", k);
    }
    if (n == 0) return 0;
    hid_t f = cl_h5_open_checked(fr->path, H5F_ACC_RDONLY, err);
    if (f < 0) {
        cl_frame_cells_free(c);
        return err->code;
    }
    int bad = read_rows(f, "/particles/cells/position/value", H5T_NATIVE_DOUBLE, k, n, 3, c->x);
    bad |= read_rows(f, "/particles/cells/axis/value", H5T_NATIVE_DOUBLE, k, n, 3, c->u);
    bad |= read_rows(f, "/particles/cells/length/value", H5T_NATIVE_DOUBLE, k, n, 1, c->l);
    bad |= read_rows(f, "/particles/cells/growth_rate/value", H5T_NATIVE_DOUBLE, k, n, 1, c->g);
    bad |= read_rows(f, "/particles/cells/birth_time/value", H5T_NATIVE_DOUBLE, k, n, 1, c->birth);
    bad |= read_rows(f, "/particles/cells/id/value", H5T_NATIVE_INT64, k, n, 1, c->id);
    bad |= read_rows(f, "/particles/cells/parent/value", H5T_NATIVE_INT64, k, n, 1, c->parent);
    if (c->v)
        bad |= read_rows(f, "/particles/cells/velocity/value", H5T_NATIVE_DOUBLE, k, n, 3, c->v);
    if (c->virial)
        bad |= read_rows(f, "/particles/cells/virial/value", H5T_NATIVE_DOUBLE, k, n, 9, c->virial);
    H5Fclose(f);
    if (bad) {
        cl_frame_cells_free(c);
        return cl_h5_fail(err, fr->path, "read a particle frame");
    }
    return 0;
}

void cl_frame_cells_free(cl_frame_cells *c)
{
    free(c->x);
    free(c->u);
    free(c->l);
    free(c->g);
    free(c->birth);
    free(c->v);
    free(c->virial);
    free(c->id);
    free(c->parent);
    memset(c, 0, sizeof *c);
}

/* An index in a selection: K or -K; *ok = 0 when it is not a number. */
static long parse_index(const char *s, const char *end, int *ok)
{
    char buf[32];
    size_t len = (size_t)(end - s);
    *ok = len > 0 && len < sizeof buf;
    if (!*ok) return 0;
    memcpy(buf, s, len);
    buf[len] = 0;
    char *e;
    errno = 0;
    long v = strtol(buf, &e, 10);
    *ok = *e == 0 && errno != ERANGE;
    return v;
}

/* One item of a selection as frames: a, a + s, ... below b. */
typedef struct {
    long a, b, s;
} frame_span;

/* Why an item of a selection was refused (SPAN_OK: it was not). */
enum { SPAN_OK, SPAN_UNREADABLE, SPAN_NO_FRAME, SPAN_BAD_START };

/* An index K or -K, p[0..e), of T frames; a K naming no frame is left in
 * sp->a as written, for the message. */
static int index_span(const char *p, const char *e, long T, frame_span *sp)
{
    int ok = 1;
    long a = parse_index(p, e, &ok);
    sp->a = a;
    if (!ok) return SPAN_UNREADABLE;
    if (a >= T || a < -T) return SPAN_NO_FRAME;
    if (a < 0) a += T;
    *sp = (frame_span){a, a + 1, 1};
    return SPAN_OK;
}

/* A range A:B[:S], p[0..e) with c1 its first colon, of T frames: an end
 * omitted is 0 or T, negatives count from the end, B past the end is T. */
static int range_span(const char *p, const char *c1, const char *e, long T, frame_span *sp)
{
    const char *c2 = memchr(c1 + 1, ':', (size_t)(e - c1 - 1));
    const char *bend = c2 ? c2 : e;
    int oka = 1, okb = 1, oks = 1;
    long a = c1 > p ? parse_index(p, c1, &oka) : 0;
    long b = bend > c1 + 1 ? parse_index(c1 + 1, bend, &okb) : T;
    long s = c2 && e > c2 + 1 ? parse_index(c2 + 1, e, &oks) : 1;
    if (!(oka && okb && oks && s > 0)) return SPAN_UNREADABLE;
    if (a < 0) a += T;
    if (b < 0) b += T;
    if (b > T) b = T;
    if (a < 0 || a >= T) return SPAN_BAD_START;
    *sp = (frame_span){a, b, s};
    return SPAN_OK;
}

/* One comma-separated item, p[0..len), of T frames. */
static int item_span(const char *p, size_t len, long T, frame_span *sp)
{
    if (len == 3 && !strncmp(p, "all", 3)) *sp = (frame_span){0, T, 1};
    else if (len == 5 && !strncmp(p, "first", 5)) *sp = (frame_span){0, 1, 1};
    else if (len == 4 && !strncmp(p, "last", 4)) *sp = (frame_span){T - 1, T, 1};
    else {
        const char *c1 = memchr(p, ':', len);
        return c1 ? range_span(p, c1, p + len, T, sp) : index_span(p, p + len, T, sp);
    }
    return SPAN_OK;
}

/* The error for item p[0..len) that item_span refused with why. */
static int span_fail(const cl_frames *f, const char *p, size_t len, int why, const frame_span *sp,
                     cl_error *err)
{
    long T = (long)f->nframes;
    if (why == SPAN_NO_FRAME)
        return cl_fail(err, CL_EINPUT,
                       "no frame %ld in %s (it has %ld frames: 0 to %ld, or -1 for the last)",
                       sp->a, f->path, T, T - 1);
    if (why == SPAN_BAD_START)
        return cl_fail(err, CL_EINPUT,
                       "range '%.*s' starts at a frame that %s does not have (it has %ld frames)",
                       (int)len, p, f->path, T);
    return cl_fail(err, CL_EINPUT,
                   "cannot read frame selection '%.*s' (expected all, first, last, an "
                   "index such as 3 or -1, or a range such as 0:10:2)",
                   (int)len, p);
}

/* Appends the frames of sp to (*out)[0..*n), growing it (*cap); -1 when out
 * of memory, *out still the caller's to free. */
static int append_span(size_t **out, size_t *n, size_t *cap, const frame_span *sp)
{
    const long b = sp->b, s = sp->s;
    for (long k = sp->a; k < b; k = (b - k > s) ? k + s : b) { /* no k + s past LONG_MAX */
        if (*n == *cap) {
            size_t *grown = realloc(*out, 2 * *cap * sizeof **out);
            if (!grown) return -1;
            *out = grown;
            *cap *= 2;
        }
        (*out)[(*n)++] = (size_t)k;
    }
    return 0;
}

int cl_frames_select(const cl_frames *f, const char *sel, size_t **idx, size_t *nidx, cl_error *err)
{
    *idx = NULL;
    *nidx = 0;
    size_t cap = 16, n = 0;
    size_t *out = malloc(cap * sizeof *out);
    if (!out) return cl_fail(err, CL_ENOMEM, "out of memory");
    const char *p = sel && *sel ? sel : "all";
    while (*p) {
        const char *e = strchr(p, ',');
        if (!e) e = p + strlen(p);
        size_t len = (size_t)(e - p);
        frame_span sp;
        int why = item_span(p, len, (long)f->nframes, &sp), rc = 0;
        if (why != SPAN_OK) rc = span_fail(f, p, len, why, &sp, err);
        else if (append_span(&out, &n, &cap, &sp) != 0)
            rc = cl_fail(err, CL_ENOMEM, "out of memory");
        if (rc) {
            free(out);
            return rc;
        }
        p = *e ? e + 1 : e;
    }
    if (n == 0) {
        free(out);
        return cl_fail(err, CL_EINPUT, "frame selection '%s' selects no frame", sel);
    }
    *idx = out;
    *nidx = n;
    return 0;
}
