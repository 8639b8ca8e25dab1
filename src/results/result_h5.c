#include "result_h5.h"
#include "../base/fault.h"
#include "../base/fsutil.h"
#include "../base/strbuf.h"
#include "../core/sha256.h"
#include <errno.h>
#include <fcntl.h>
#include "h5util.h"
#include <hdf5.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifndef CL_VERSION
#define CL_VERSION "unknown"
#endif

/* A time-dependent element of /particles/cells: a per-cell field marked
 * CL_CELL_RESULT (cell_fields.def), or the virial. Integers are stored as
 * signed 64-bit with fill -1, reals with fill NaN. */
typedef struct {
    const char *name, *unit;
    int dim, is_int;
    int field; /* index into cl_cell_fields; -1: the virial (cl_sim.virial) */
} element;
#define MAX_ELEM (CL_NCELL_FIELDS + 1)

/* The elements of a result, in the order of cell_fields.def, the virial last. */
static int elements(element out[MAX_ELEM], int with_virial)
{
    int n = 0;
    for (int k = 0; k < CL_NCELL_FIELDS; k++) {
        const cl_cell_field *f = &cl_cell_fields[k];
        if (f->flags & CL_CELL_RESULT)
            out[n++] = (element){f->elem, f->unit, f->comp, f->is_u64, k};
    }
    if (with_virial) out[n++] = (element){"virial", "Pa*um^3", 9, 0, -1};
    return n;
}

struct cl_result {
    hid_t file;
    element elem[MAX_ELEM]; /* elem[0]'s group holds step and time; the others link to them */
    hid_t value[MAX_ELEM];
    hid_t step, time;
    int nelem;
    hsize_t frames, nmax;
    /* time series, kept in memory and written at close */
    double *ts_t, *ts_n, *ts_cov, *ts_area, *ts_removed;
    long long *ts_step;
    size_t ts_len, ts_cap;
    char *tmp, *path;
};

static int attr_str(hid_t loc, const char *name, const char *value)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, strlen(value) + 1);
    H5Tset_strpad(t, H5T_STR_NULLTERM);
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(loc, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
    int rc = a < 0 || H5Awrite(a, t, value) < 0 ? -1 : 0;
    if (a >= 0) H5Aclose(a);
    H5Sclose(sp);
    H5Tclose(t);
    return rc;
}

static int attr_num(hid_t loc, const char *name, hid_t type, const void *v, hsize_t n)
{
    hid_t sp = n == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, NULL);
    hid_t a = H5Acreate2(loc, name, type, sp, H5P_DEFAULT, H5P_DEFAULT);
    int rc = a < 0 || H5Awrite(a, type, v) < 0 ? -1 : 0;
    if (a >= 0) H5Aclose(a);
    H5Sclose(sp);
    return rc;
}

static hid_t group(hid_t loc, const char *name)
{
    return H5Gcreate2(loc, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
}

/* Every dataset carries HDF5's Fletcher32 checksum per chunk, so a reader
 * gets an error instead of corrupted values. Fixed-size datasets are
 * chunked for it (one chunk of up to 2^20 elements along the first axis);
 * an empty one has nothing to check and stays contiguous. */
static hid_t checked_dcpl(int rank, const hsize_t *dims)
{
    hid_t pl = H5Pcreate(H5P_DATASET_CREATE);
    hsize_t chunk[3], rest = 1;
    for (int k = 1; k < rank; k++) rest *= dims[k];
    if (pl < 0 || rest == 0 || dims[0] == 0) return pl;
    chunk[0] = dims[0] * rest > ((hsize_t)1 << 20)
                   ? (((hsize_t)1 << 20) / rest > 0 ? ((hsize_t)1 << 20) / rest : 1)
                   : dims[0];
    for (int k = 1; k < rank; k++) chunk[k] = dims[k];
    if (H5Pset_chunk(pl, rank, chunk) < 0 || H5Pset_fletcher32(pl) < 0) {
        H5Pclose(pl);
        return -1;
    }
    return pl;
}

static hid_t checked_create(hid_t loc, const char *name, hid_t type, int rank, const hsize_t *dims)
{
    hid_t sp = H5Screate_simple(rank, dims, NULL);
    hid_t pl = checked_dcpl(rank, dims);
    hid_t d = sp < 0 || pl < 0 ? -1 : H5Dcreate2(loc, name, type, sp, H5P_DEFAULT, pl, H5P_DEFAULT);
    if (pl >= 0) H5Pclose(pl);
    if (sp >= 0) H5Sclose(sp);
    return d;
}

/* An extensible dataset of rank 1..3 with chunking and a fill value. */
static hid_t extensible(hid_t loc, const char *name, hid_t type, int rank, const hsize_t *chunk,
                        const void *fill)
{
    hsize_t dims[3] = {0, 0, 0}, maxd[3] = {H5S_UNLIMITED, H5S_UNLIMITED, H5S_UNLIMITED};
    if (rank == 3) maxd[2] = chunk[2];
    hid_t sp = H5Screate_simple(rank, dims, maxd);
    hid_t pl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(pl, rank, chunk);
    H5Pset_fletcher32(pl);
    if (fill) H5Pset_fill_value(pl, type, fill);
    hid_t d = H5Dcreate2(loc, name, type, sp, H5P_DEFAULT, pl, H5P_DEFAULT);
    H5Pclose(pl);
    H5Sclose(sp);
    return d;
}

/* A result writer for path, working under path.tmp.<pid>. */
static cl_result *result_new(const char *path)
{
    cl_h5_quiet();
    cl_result *r = calloc(1, sizeof *r);
    if (!r) return NULL;
    r->path = strdup(path);
    size_t tl = strlen(path) + 32;
    r->tmp = malloc(tl);
    if (!r->path || !r->tmp) {
        free(r->path);
        free(r->tmp);
        free(r);
        return NULL;
    }
    snprintf(r->tmp, tl, "%s" CL_RESULT_WORKING "%ld", path, (long)getpid());
    return r;
}

/* /h5md: the format's version, author and creator. */
static int write_h5md(hid_t file)
{
    int bad = 0;
    hid_t h5md = group(file, "h5md");
    int version[2] = {1, 1};
    bad |= attr_num(h5md, "version", H5T_NATIVE_INT, version, 2);
    hid_t g = group(h5md, "author");
    bad |= attr_str(g, "name", "colony user");
    H5Gclose(g);
    g = group(h5md, "creator");
    bad |= attr_str(g, "name", "colony");
    bad |= attr_str(g, "version", CL_VERSION);
    H5Gclose(g);
    H5Gclose(h5md);
    return bad;
}

/* /particles/cells/box: three dimensions, periodic along y in a channel. */
static int write_box(hid_t cells, const cl_scene *sc)
{
    int bad = 0;
    hid_t box = group(cells, "box");
    int three = 3;
    bad |= attr_num(box, "dimension", H5T_NATIVE_INT, &three, 1);
    const char *bnd[3] = {"none", sc->channel.on ? "periodic" : "none", "none"};
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, 9);
    char buf[3][9] = {{0}};
    for (int i = 0; i < 3; i++) snprintf(buf[i], 9, "%s", bnd[i]);
    hsize_t n3 = 3;
    hid_t sp = H5Screate_simple(1, &n3, NULL);
    hid_t a = H5Acreate2(box, "boundary", t, sp, H5P_DEFAULT, H5P_DEFAULT);
    bad |= a < 0 || H5Awrite(a, t, buf) < 0;
    if (a >= 0) H5Aclose(a);
    H5Sclose(sp);
    H5Tclose(t);
    if (sc->channel.on) {
        double edges[3] = {2.0 * sc->channel.outlet, sc->channel.period, 0.0};
        hid_t e = checked_create(box, "edges", H5T_NATIVE_DOUBLE, 1, &n3);
        bad |= e < 0 || H5Dwrite(e, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, edges) < 0;
        if (e >= 0) H5Dclose(e);
    }
    H5Gclose(box);
    return bad;
}

/* The path of dataset `what` of element e ("/particles/cells/<name>/<what>"), malloc'd. */
static char *element_path(const cl_result *r, int e, const char *what)
{
    cl_strbuf b = {0};
    cl_strbuf_addf(&b, "/particles/cells/%s/%s", r->elem[e].name, what);
    return cl_strbuf_take(&b);
}

/* The clock (step and time) in element 0's group, hard links to it in the others. */
static int element_clock(cl_result *r, int e, hid_t eg)
{
    if (e == 0) {
        hsize_t ch = 256;
        r->step = extensible(eg, "step", H5T_NATIVE_LLONG, 1, &ch, NULL);
        r->time = extensible(eg, "time", H5T_NATIVE_DOUBLE, 1, &ch, NULL);
        return r->step < 0 || r->time < 0 || attr_str(r->time, "unit", "h");
    }
    char *step = element_path(r, 0, "step"), *time = element_path(r, 0, "time");
    int bad = !step || !time;
    if (!bad) bad |= H5Lcreate_hard(r->file, step, eg, "step", H5P_DEFAULT, H5P_DEFAULT) < 0;
    if (!bad) bad |= H5Lcreate_hard(r->file, time, eg, "time", H5P_DEFAULT, H5P_DEFAULT) < 0;
    free(step);
    free(time);
    return bad;
}

/* /particles/cells/<element>/{step, time, value}, empty, for every element. */
static int create_elements(cl_result *r, hid_t cells, int with_virial)
{
    int bad = 0;
    double nan = NAN;
    long long minus1 = -1;
    r->nelem = elements(r->elem, with_virial);
    for (int e = 0; e < r->nelem; e++) {
        const element *el = &r->elem[e];
        hid_t eg = group(cells, el->name);
        bad |= eg < 0 || element_clock(r, e, eg);
        hsize_t chunk[3] = {1, 1024, (hsize_t)el->dim};
        int rank = el->dim > 1 ? 3 : 2;
        r->value[e] =
            extensible(eg, "value", el->is_int ? H5T_NATIVE_LLONG : H5T_NATIVE_DOUBLE, rank, chunk,
                       el->is_int ? (const void *)&minus1 : (const void *)&nan);
        if (r->value[e] < 0) bad = 1;
        else if (el->unit[0]) bad |= attr_str(r->value[e], "unit", el->unit);
        if (eg >= 0) H5Gclose(eg);
    }
    return bad;
}

/* /colony: the scene, the code's version, the seed. */
static int write_colony(hid_t file, const cl_sim *sim, const char *scene_json)
{
    int bad = 0;
    hid_t col = group(file, "colony");
    bad |= attr_str(col, "scene", scene_json ? scene_json : "{}");
    bad |= attr_str(col, "code_version", CL_VERSION);
    unsigned long long seed = sim->scene->seed;
    bad |= attr_num(col, "seed", H5T_NATIVE_ULLONG, &seed, 1);
    H5Gclose(col);
    return bad;
}

int cl_result_open(cl_result **out, const char *path, const cl_sim *sim, const char *scene_json,
                   cl_error *err)
{
    cl_result *r = result_new(path);
    if (!r) return cl_fail(err, CL_ENOMEM, "out of memory");
    r->file = cl_h5_create(r->tmp, err);
    if (r->file < 0) {
        int rc = err->code;
        free(r->path);
        free(r->tmp);
        free(r);
        return rc;
    }
    int bad = write_h5md(r->file);
    hid_t parts = group(r->file, "particles");
    hid_t cells = group(parts, "cells");
    bad |= write_box(cells, sim->scene);
    bad |= create_elements(r, cells, sim->want_virial);
    H5Gclose(cells);
    H5Gclose(parts);
    bad |= write_colony(r->file, sim, scene_json);
    *out = r;
    if (bad || r->step < 0 || r->time < 0) {
        int rc = cl_h5_fail(err, r->tmp, "lay out the result file");
        cl_result_abort(r);
        *out = NULL;
        return rc;
    }
    return 0;
}

static int write_rows(hid_t d, hid_t type, hsize_t frame, hsize_t nmax, hsize_t n, int dim,
                      const void *data)
{
    int rank = dim > 1 ? 3 : 2;
    hsize_t size[3] = {frame + 1, nmax, (hsize_t)dim};
    if (H5Dset_extent(d, size) < 0) return -1;
    if (n == 0) return 0;
    hid_t fs = H5Dget_space(d);
    hsize_t start[3] = {frame, 0, 0}, count[3] = {1, n, (hsize_t)dim};
    H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, count, NULL);
    hid_t ms = H5Screate_simple(rank, count, NULL);
    herr_t rc = H5Dwrite(d, type, ms, fs, H5P_DEFAULT, data);
    H5Sclose(ms);
    H5Sclose(fs);
    return rc < 0 ? -1 : 0;
}

static int append1(hid_t d, hid_t type, hsize_t at, const void *v)
{
    hsize_t size = at + 1, start = at, one = 1;
    if (H5Dset_extent(d, &size) < 0) return -1;
    hid_t fs = H5Dget_space(d);
    H5Sselect_hyperslab(fs, H5S_SELECT_SET, &start, NULL, &one, NULL);
    hid_t ms = H5Screate_simple(1, &one, NULL);
    herr_t rc = H5Dwrite(d, type, ms, fs, H5P_DEFAULT, v);
    H5Sclose(ms);
    H5Sclose(fs);
    return rc < 0 ? -1 : 0;
}

/* Element e's rows now: the cells' own array, or for integers their values
 * as signed 64-bit in ibuf. */
static const void *element_rows(const cl_result *r, int e, const cl_sim *sim, long long *ibuf)
{
    const element *el = &r->elem[e];
    if (el->field < 0) return sim->virial;
    const void *a = cl_cells_array(&sim->c, el->field);
    if (!el->is_int) return a;
    const uint64_t *u = a;
    for (size_t i = 0; i < sim->c.n * (size_t)el->dim; i++) ibuf[i] = (long long)u[i];
    return ibuf;
}

int cl_result_frame(cl_result *r, const cl_sim *sim, cl_error *err)
{
    hsize_t n = sim->c.n, f = r->frames;
    if (n > r->nmax) r->nmax = n;
    int idim = 1;
    for (int e = 0; e < r->nelem; e++)
        if (r->elem[e].is_int && r->elem[e].dim > idim) idim = r->elem[e].dim;
    long long *ibuf = malloc((n ? n : 1) * (size_t)idim * sizeof *ibuf);
    if (!ibuf) return cl_fail(err, CL_ENOMEM, "out of memory");
    int bad = cl_fault_io("h5 frame write");
    for (int e = 0; e < r->nelem && !bad; e++) {
        const element *el = &r->elem[e];
        bad |= write_rows(r->value[e], el->is_int ? H5T_NATIVE_LLONG : H5T_NATIVE_DOUBLE, f,
                          r->nmax, n, el->dim, element_rows(r, e, sim, ibuf));
    }
    free(ibuf);
    long long step = (long long)sim->step;
    double t = sim->t;
    if (!bad)
        bad |= append1(r->step, H5T_NATIVE_LLONG, f, &step) |
               append1(r->time, H5T_NATIVE_DOUBLE, f, &t);
    if (bad) return cl_h5_fail(err, r->tmp, "write a frame");
    r->frames++;
    return 0;
}

int cl_result_series(cl_result *r, const cl_sim *sim, cl_error *err)
{
    if (r->ts_len == r->ts_cap) {
        size_t cap = r->ts_cap ? 2 * r->ts_cap : 1024;
        double **arrs[5] = {&r->ts_t, &r->ts_n, &r->ts_cov, &r->ts_area, &r->ts_removed};
        for (int k = 0; k < 5; k++) {
            double *p = realloc(*arrs[k], cap * sizeof *p);
            if (!p) return cl_fail(err, CL_ENOMEM, "out of memory");
            *arrs[k] = p;
        }
        long long *s = realloc(r->ts_step, cap * sizeof *s);
        if (!s) return cl_fail(err, CL_ENOMEM, "out of memory");
        r->ts_step = s;
        r->ts_cap = cap;
    }
    size_t k = r->ts_len++;
    r->ts_step[k] = (long long)sim->step;
    r->ts_t[k] = sim->t;
    r->ts_n[k] = (double)sim->c.n;
    r->ts_area[k] = cl_sim_total_area(sim);
    r->ts_cov[k] = sim->ref_area > 0 ? r->ts_area[k] / sim->ref_area : NAN;
    r->ts_removed[k] = (double)sim->removed;
    return 0;
}

void cl_result_series_data(const cl_result *r, const double **t, const double **n, size_t *len)
{
    *t = r->ts_t;
    *n = r->ts_n;
    *len = r->ts_len;
}

static int write_1d(hid_t loc, const char *name, hid_t type, hsize_t n, const void *data)
{
    hid_t d = checked_create(loc, name, type, 1, &n);
    int rc =
        d < 0 || (n > 0 && H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) ? -1 : 0;
    if (d >= 0) H5Dclose(d);
    return rc;
}

static int write_series(cl_result *r)
{
    if (cl_fault_io("h5 series write")) return -1;
    hid_t obs = group(r->file, "observables");
    if (obs < 0) return -1;
    const char *names[4] = {"cells", "coverage", "area", "removed"};
    const char *units[4] = {"", "", "um^2", ""};
    const double *vals[4] = {r->ts_n, r->ts_cov, r->ts_area, r->ts_removed};
    int bad = 0;
    for (int k = 0; k < 4; k++) {
        hid_t g = group(obs, names[k]);
        bad |= g < 0;
        if (g < 0) continue;
        if (k == 0) {
            bad |= write_1d(g, "step", H5T_NATIVE_LLONG, r->ts_len, r->ts_step);
            bad |= write_1d(g, "time", H5T_NATIVE_DOUBLE, r->ts_len, r->ts_t);
        } else {
            bad |= H5Lcreate_hard(r->file, "/observables/cells/step", g, "step", H5P_DEFAULT,
                                  H5P_DEFAULT) < 0;
            bad |= H5Lcreate_hard(r->file, "/observables/cells/time", g, "time", H5P_DEFAULT,
                                  H5P_DEFAULT) < 0;
        }
        bad |= write_1d(g, "value", H5T_NATIVE_DOUBLE, r->ts_len, vals[k]);
        if (units[k][0]) {
            hid_t d = H5Dopen2(g, "value", H5P_DEFAULT);
            bad |= attr_str(d, "unit", units[k]);
            H5Dclose(d);
        }
        H5Gclose(g);
    }
    H5Gclose(obs);
    return bad ? -1 : 0;
}

/* Opens group_path, creating it and its parents as needed. */
static hid_t group_path_open(hid_t file, const char *path)
{
    char *buf = strdup(path);
    if (!buf) return -1;
    hid_t cur = H5Gopen2(file, "/", H5P_DEFAULT);
    char *save = NULL;
    for (char *tok = strtok_r(buf, "/", &save); tok && cur >= 0; tok = strtok_r(NULL, "/", &save)) {
        hid_t next = H5Lexists(cur, tok, H5P_DEFAULT) > 0 ? H5Gopen2(cur, tok, H5P_DEFAULT)
                                                          : group(cur, tok);
        H5Gclose(cur);
        cur = next;
    }
    free(buf);
    return cur;
}

int cl_result_table(cl_result *r, const char *group_path, const cl_table *t, cl_error *err)
{
    if (cl_fault_io("h5 table write")) return cl_h5_fail(err, r->tmp, "write a table");
    hid_t g = group_path_open(r->file, group_path);
    if (g < 0) return cl_h5_fail(err, r->tmp, "create a table group");
    int bad = 0;
    cl_strbuf cols = {0};
    for (int c = 0; c < t->ncols; c++) {
        const cl_column *col = &t->col[c];
        hid_t type = col->idata ? H5T_NATIVE_LLONG : H5T_NATIVE_DOUBLE;
        bad |= write_1d(g, col->name, type, t->nrows,
                        col->idata ? (const void *)col->idata : (const void *)col->data);
        if (col->unit && col->unit[0]) {
            hid_t d = H5Dopen2(g, col->name, H5P_DEFAULT);
            bad |= d < 0 || attr_str(d, "unit", col->unit);
            if (d >= 0) H5Dclose(d);
        }
        cl_strbuf_addf(&cols, "%s%s", c ? "," : "", col->name);
    }
    char *names = cl_strbuf_take(&cols);
    bad |= !names || attr_str(g, "columns", names);
    free(names);
    for (int a = 0; a < t->nattrs; a++)
        bad |= attr_num(g, t->attr[a].name, H5T_NATIVE_DOUBLE, &t->attr[a].value, 1);
    H5Gclose(g);
    return bad ? cl_h5_fail(err, r->tmp, "write a table") : 0;
}

int cl_result_group_attr(cl_result *r, const char *group_path, const char *name, const char *value,
                         cl_error *err)
{
    hid_t g = group_path_open(r->file, group_path);
    if (g < 0) return cl_h5_fail(err, r->tmp, "create a group");
    int bad = H5Aexists(g, name) > 0 ? H5Adelete(g, name) < 0 : 0;
    bad |= attr_str(g, name, value);
    H5Gclose(g);
    return bad ? cl_h5_fail(err, r->tmp, "write an attribute") : 0;
}

static void release(cl_result *r)
{
    for (int e = 0; e < r->nelem; e++)
        if (r->value[e] > 0) H5Dclose(r->value[e]);
    if (r->step > 0) H5Dclose(r->step);
    if (r->time > 0) H5Dclose(r->time);
    if (r->file > 0) H5Fclose(r->file);
    r->file = -1;
    free(r->ts_t);
    free(r->ts_n);
    free(r->ts_cov);
    free(r->ts_area);
    free(r->ts_removed);
    free(r->ts_step);
}

int cl_result_close(cl_result *r, const cl_sim *sim, const char *digest_hex, double wall_s,
                    cl_error *err)
{
    int bad = write_series(r);
    hid_t col = H5Gopen2(r->file, "colony", H5P_DEFAULT);
    bad |= col < 0;
    if (col >= 0) {
        bad |= attr_str(col, "digest", digest_hex);
        long long steps = (long long)sim->step;
        bad |= attr_num(col, "steps", H5T_NATIVE_LLONG, &steps, 1);
        bad |= attr_num(col, "wall_s", H5T_NATIVE_DOUBLE, &wall_s, 1);
        double t = sim->t;
        bad |= attr_num(col, "time", H5T_NATIVE_DOUBLE, &t, 1);
        H5Gclose(col);
    }
    if (bad) {
        int rc = cl_h5_fail(err, r->tmp, "write the summary");
        cl_result_abort(r);
        return rc;
    }
    if (cl_fault_io("h5 flush") || H5Fflush(r->file, H5F_SCOPE_GLOBAL) < 0) {
        int rc = cl_h5_fail(err, r->tmp, "flush the result file");
        cl_result_abort(r);
        return rc;
    }
    release(r);
    int rc = cl_publish_file(r->tmp, r->path, err);
    if (rc) unlink(r->tmp);
    free(r->tmp);
    free(r->path);
    free(r);
    return rc;
}

void cl_result_abort(cl_result *r)
{
    if (!r) return;
    release(r);
    unlink(r->tmp);
    free(r->tmp);
    free(r->path);
    free(r);
}

/* ---- checkpoints ---- */

static void close_handles(cl_result *r)
{
    for (int e = 0; e < r->nelem; e++)
        if (r->value[e] > 0) H5Dclose(r->value[e]);
    if (r->step > 0) H5Dclose(r->step);
    if (r->time > 0) H5Dclose(r->time);
    if (r->file > 0) H5Fclose(r->file);
    r->file = r->step = r->time = -1;
    for (int e = 0; e < MAX_ELEM; e++) r->value[e] = -1;
}

/* Opens the working file r->tmp for writing, and the datasets frames go to;
 * -1 on failure, err filled when the file itself could not be opened. */
static int open_handles(cl_result *r, cl_error *err)
{
    r->file = cl_h5_open_checked(r->tmp, H5F_ACC_RDWR, err);
    if (r->file < 0) return -1;
    r->nelem = elements(r->elem, H5Lexists(r->file, "/particles/cells/virial", H5P_DEFAULT) > 0);
    char *step = element_path(r, 0, "step"), *time = element_path(r, 0, "time");
    r->step = step ? H5Dopen2(r->file, step, H5P_DEFAULT) : -1;
    r->time = time ? H5Dopen2(r->file, time, H5P_DEFAULT) : -1;
    free(step);
    free(time);
    for (int e = 0; e < r->nelem; e++) {
        char *value = element_path(r, e, "value");
        r->value[e] = value ? H5Dopen2(r->file, value, H5P_DEFAULT) : -1;
        free(value);
        if (r->value[e] < 0) return -1;
    }
    if (r->step < 0 || r->time < 0) return -1;
    hid_t sp = H5Dget_space(r->value[0]);
    hsize_t dims[3] = {0, 0, 0};
    H5Sget_simple_extent_dims(sp, dims, NULL);
    H5Sclose(sp);
    r->frames = dims[0];
    r->nmax = dims[1];
    return 0;
}

/* open_handles, its failure in err: the file's refusal, or HDF5's message for what. */
static int reopen(cl_result *r, const char *what, cl_error *err)
{
    cl_error e;
    cl_error_clear(&e);
    if (open_handles(r, &e) == 0) return 0;
    if (!e.code) return cl_h5_fail(err, r->tmp, what);
    *err = e;
    return e.code;
}

int cl_file_sha256(const char *path, char hex[65], cl_error *err)
{
    int fd = open(path, O_RDONLY);
    if (fd < 0) return cl_fail_at(err, CL_EIO, path, 0, 0, "cannot open: %s", strerror(errno));
    cl_sha256 h;
    cl_sha256_init(&h);
    char buf[1 << 16];
    ssize_t k;
    while ((k = read(fd, buf, sizeof buf)) > 0) cl_sha256_update(&h, buf, (size_t)k);
    close(fd);
    if (k < 0) return cl_fail_at(err, CL_EIO, path, 0, 0, "cannot read: %s", strerror(errno));
    unsigned char d[32];
    cl_sha256_final(&h, d);
    cl_sha256_hex(d, hex);
    return 0;
}

static int put_array(hid_t g, const char *name, hid_t type, size_t n, int width, const void *data)
{
    hsize_t dims[2] = {(hsize_t)n, (hsize_t)width};
    hid_t d = checked_create(g, name, type, width > 1 ? 2 : 1, dims);
    int rc = d < 0 || (n > 0 && data && H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
                 ? -1
                 : 0;
    if (d >= 0) H5Dclose(d);
    return rc;
}

/* The number of values dataset name holds; -1 when it cannot be opened. */
static hssize_t dataset_points(hid_t g, const char *name)
{
    if (H5Lexists(g, name, H5P_DEFAULT) <= 0) return -1;
    hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
    if (d < 0) return -1;
    hid_t sp = H5Dget_space(d);
    hssize_t np = sp < 0 ? -1 : H5Sget_simple_extent_npoints(sp);
    if (sp >= 0) H5Sclose(sp);
    H5Dclose(d);
    return np;
}

/* Reads dataset name, which must hold count values, into buf. */
static int get_into(hid_t g, const char *name, hid_t type, size_t count, void *buf)
{
    hssize_t np = dataset_points(g, name);
    if (np < 0 || (size_t)np != count) return 1;
    if (count == 0) return 0;
    hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
    int bad = d < 0 || H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0;
    if (d >= 0) H5Dclose(d);
    return bad;
}

/* A malloc'd copy of dataset name, which must hold count values (NULL, and
 * *bad set, when it does not). */
static void *get_array(hid_t g, const char *name, hid_t type, size_t elem_size, size_t count,
                       int *bad)
{
    hssize_t np = dataset_points(g, name);
    void *buf = np >= 0 && (size_t)np == count && count <= SIZE_MAX / elem_size
                    ? malloc(count ? count * elem_size : 1)
                    : NULL;
    if (!buf || get_into(g, name, type, count, buf)) {
        *bad = 1;
        free(buf);
        return NULL;
    }
    return buf;
}

/* The checkpoint's scalars: attributes of /checkpoint, each a member of
 * cl_ckpt_state stored as a double or (integers) an unsigned 64-bit value.
 * One list for writing and reading. */
#define STATE_ATTR_OF(name, member, optional)                                         \
    {                                                                                 \
        name, offsetof(cl_ckpt_state, member), sizeof(((cl_ckpt_state *)0)->member),  \
            _Generic(((cl_ckpt_state *)0)->member, double : 1, default : 0), optional \
    }
#define STATE_ATTR(name, member) STATE_ATTR_OF(name, member, 0)
typedef struct {
    const char *name;
    size_t off, size;
    int is_double;
    int optional; /* missing from checkpoints written before it was kept: left 0 */
} state_attr;
static const state_attr STATE_ATTRS[] = {
    STATE_ATTR("step", step),
    STATE_ATTR("next_id", next_id),
    STATE_ATTR("removed", removed),
    STATE_ATTR("divisions", divisions),
    STATE_ATTR("cell_steps", cell_steps),
    STATE_ATTR("n", cells.n),
    STATE_ATTR("nframes", nframes),
    STATE_ATTR("next_cov", next_cov),
    STATE_ATTR("t", t),
    STATE_ATTR("wall_s", wall_s),
    STATE_ATTR("next_every", next_every),
    STATE_ATTR("next_frame", next_frame),
    STATE_ATTR("next_series", next_series),
    STATE_ATTR("dt", dt),
    STATE_ATTR("draw", draw),
    STATE_ATTR("guard_stability", guard.stability),
    STATE_ATTR("guard_stability_step", guard.stability_step),
    STATE_ATTR("guard_overlap", guard.overlap),
    STATE_ATTR("guard_overlap_step", guard.overlap_step),
    STATE_ATTR("guard_radius_error", guard.radius_error),
    STATE_ATTR("guard_axis_error", guard.axis_error),
    STATE_ATTR("guard_dt_lo", guard.dt_lo),
    STATE_ATTR("guard_dt_hi", guard.dt_hi),
    STATE_ATTR("guard_rejected", guard.rejected),
    STATE_ATTR("guard_floored", guard.floored),
    STATE_ATTR("guard_stability_bound", guard.stability_bound),
    STATE_ATTR("guard_iterations", guard.iterations),
    STATE_ATTR_OF("list_skin_level", skin_level, 1),
};
#undef STATE_ATTR
#undef STATE_ATTR_OF
#define NSTATE_ATTRS (sizeof STATE_ATTRS / sizeof STATE_ATTRS[0])

/* The analysed frames' scalars: datasets of nframes values; the optional
 * ones are missing from checkpoints written before they were kept. */
typedef struct {
    const char *name;
    size_t off;
    int optional;
} frame_array_name;
static const frame_array_name FRAME_ARRAYS[] = {
    {"f_time", offsetof(cl_ckpt_state, f_time), 0},
    {"f_coverage", offsetof(cl_ckpt_state, f_coverage), 0},
    {"f_rho_bulk", offsetof(cl_ckpt_state, f_rho_bulk), 0},
    {"f_n", offsetof(cl_ckpt_state, f_n), 0},
    {"f_target", offsetof(cl_ckpt_state, f_target), 1},
    {"f_rho_rate_flux", offsetof(cl_ckpt_state, f_rho_rate_flux), 1},
};
#define NFRAME_ARRAYS (sizeof FRAME_ARRAYS / sizeof FRAME_ARRAYS[0])

/* The time series so far (besides ts_step, integers): datasets of series_len values. */
static const struct {
    const char *name;
    size_t off;
} SERIES_ARRAYS[] = {
    {"ts_t", offsetof(cl_result, ts_t)},
    {"ts_n", offsetof(cl_result, ts_n)},
    {"ts_cov", offsetof(cl_result, ts_cov)},
    {"ts_area", offsetof(cl_result, ts_area)},
    {"ts_removed", offsetof(cl_result, ts_removed)},
};
#define NSERIES_ARRAYS (sizeof SERIES_ARRAYS / sizeof SERIES_ARRAYS[0])

static double **frame_array(cl_ckpt_state *st, size_t k)
{
    return (double **)((char *)st + FRAME_ARRAYS[k].off);
}
static double **series_array(cl_result *r, size_t k)
{
    return (double **)((char *)r + SERIES_ARRAYS[k].off);
}

static unsigned long long load_uint(const void *p, size_t size)
{
    if (size == sizeof(int)) {
        int v;
        memcpy(&v, p, sizeof v);
        return (unsigned long long)v;
    }
    uint64_t v;
    memcpy(&v, p, sizeof v);
    return v;
}

static void store_uint(void *p, size_t size, unsigned long long u)
{
    if (size == sizeof(int)) {
        int v = (int)u;
        memcpy(p, &v, sizeof v);
        return;
    }
    uint64_t v = u;
    memcpy(p, &v, sizeof v);
}

static int put_state_attrs(hid_t g, const cl_ckpt_state *st)
{
    int bad = 0;
    for (size_t k = 0; k < NSTATE_ATTRS; k++) {
        const void *p = (const char *)st + STATE_ATTRS[k].off;
        unsigned long long u = STATE_ATTRS[k].is_double ? 0 : load_uint(p, STATE_ATTRS[k].size);
        bad |= STATE_ATTRS[k].is_double
                   ? attr_num(g, STATE_ATTRS[k].name, H5T_NATIVE_DOUBLE, p, 1)
                   : attr_num(g, STATE_ATTRS[k].name, H5T_NATIVE_ULLONG, &u, 1);
    }
    return bad;
}

static hid_t cell_type(const cl_cell_field *f)
{
    return f->is_u64 ? H5T_NATIVE_ULLONG : H5T_NATIVE_DOUBLE;
}

/* Every field marked CL_CELL_CKPT, as dataset (n) or (n, comp). */
static int put_cells(hid_t g, const cl_cells *c)
{
    int bad = 0;
    for (int k = 0; k < CL_NCELL_FIELDS; k++) {
        const cl_cell_field *f = &cl_cell_fields[k];
        if (f->flags & CL_CELL_CKPT)
            bad |= put_array(g, f->ckpt, cell_type(f), c->n, f->comp, cl_cells_array(c, k));
    }
    return bad;
}

static int write_state(hid_t file, const cl_result *r, const cl_ckpt_state *st)
{
    hid_t g = group(file, "checkpoint");
    if (g < 0) return -1;
    int bad = put_state_attrs(g, st);
    bad |= attr_str(g, "key", st->key);
    bad |= attr_str(g, "code_version", CL_VERSION);
    bad |= put_cells(g, &st->cells);
    for (size_t k = 0; k < NFRAME_ARRAYS; k++) {
        const double *a = *frame_array((cl_ckpt_state *)st, k);
        if (a || !FRAME_ARRAYS[k].optional)
            bad |= put_array(g, FRAME_ARRAYS[k].name, H5T_NATIVE_DOUBLE, st->nframes, 1, a);
    }
    unsigned long long tl = r->ts_len;
    bad |= attr_num(g, "series_len", H5T_NATIVE_ULLONG, &tl, 1);
    bad |= put_array(g, "ts_step", H5T_NATIVE_LLONG, r->ts_len, 1, r->ts_step);
    for (size_t k = 0; k < NSERIES_ARRAYS; k++)
        bad |= put_array(g, SERIES_ARRAYS[k].name, H5T_NATIVE_DOUBLE, r->ts_len, 1,
                         *series_array((cl_result *)r, k));
    H5Gclose(g);
    return bad ? -1 : 0;
}

static char *with_suffix(const char *path, const char *suffix)
{
    cl_strbuf b = {0};
    cl_strbuf_add(&b, path);
    cl_strbuf_add(&b, suffix);
    return cl_strbuf_take(&b);
}

/* A checkpoint at PATH is written as PATH CKPT_WORKING until it is published. */
#define CKPT_WORKING ".tmp"

int cl_result_checkpoint_discard_working(const char *ckpt_path, cl_error *err)
{
    char *tmp = with_suffix(ckpt_path, CKPT_WORKING);
    if (!tmp) return cl_fail(err, CL_ENOMEM, "out of memory");
    int rc = cl_remove_file(tmp, err);
    free(tmp);
    return rc;
}

int cl_result_checkpoint(cl_result *r, const cl_ckpt_state *st, const char *ckpt_path, int fault,
                         char sha256[65], cl_error *err)
{
    if (cl_fault_io("h5 flush") || H5Fflush(r->file, H5F_SCOPE_GLOBAL) < 0)
        return cl_h5_fail(err, r->tmp, "flush the working result file");
    char *tmp = with_suffix(ckpt_path, CKPT_WORKING), *prev = with_suffix(ckpt_path, ".prev");
    if (!tmp || !prev) {
        free(tmp);
        free(prev);
        return cl_fail(err, CL_ENOMEM, "out of memory");
    }
    close_handles(r);
    int rc = cl_copy_file(r->tmp, tmp, fault, err);
    if (!rc) {
        hid_t f = cl_h5_open_checked(tmp, H5F_ACC_RDWR, err);
        if (f < 0) rc = err->code;
        else if (cl_fault_io("h5 checkpoint write") || write_state(f, r, st) != 0)
            rc = cl_h5_fail(err, tmp, "write the checkpoint state");
        if (f >= 0 && H5Fclose(f) < 0 && !rc) rc = cl_h5_fail(err, tmp, "close the checkpoint");
        if (rc) unlink(tmp);
    }
    if (!rc) {
        /* keep the previous checkpoint beside the new one */
        if (access(ckpt_path, F_OK) == 0 && rename(ckpt_path, prev) != 0)
            rc = cl_fail_at(err, CL_EIO, prev, 0, 0, "cannot keep the previous checkpoint: %s",
                            strerror(errno));
        if (!rc) rc = cl_publish_file(tmp, ckpt_path, err);
        if (!rc) rc = cl_file_sha256(ckpt_path, sha256, err);
    }
    free(tmp);
    free(prev);
    cl_error e2;
    int r2 = reopen(r, "reopen the working result file", rc ? &e2 : err);
    return rc ? rc : r2;
}

static int get_attr(hid_t g, const char *name, hid_t type, void *out)
{
    if (H5Aexists(g, name) <= 0) return 1;
    hid_t a = H5Aopen(g, name, H5P_DEFAULT);
    if (a < 0) return 1;
    int bad = !cl_h5_attr_single(a) || H5Aread(a, type, out) < 0;
    H5Aclose(a);
    return bad;
}

static int get_state_attrs(hid_t g, cl_ckpt_state *st)
{
    int bad = 0;
    for (size_t k = 0; k < NSTATE_ATTRS; k++) {
        void *p = (char *)st + STATE_ATTRS[k].off;
        unsigned long long u = 0;
        if (STATE_ATTRS[k].optional && H5Aexists(g, STATE_ATTRS[k].name) == 0) continue;
        if (STATE_ATTRS[k].is_double) bad |= get_attr(g, STATE_ATTRS[k].name, H5T_NATIVE_DOUBLE, p);
        else if (!(bad |= get_attr(g, STATE_ATTRS[k].name, H5T_NATIVE_ULLONG, &u)))
            store_uint(p, STATE_ATTRS[k].size, u);
    }
    return bad;
}

static void get_key(hid_t g, cl_ckpt_state *st)
{
    char *key = cl_h5_str_attr(g, "key");
    snprintf(st->key, sizeof st->key, "%s", key ? key : "");
    free(key);
}

/* The n cells' fields marked CL_CELL_CKPT, into c (allocated here); *what:
 * the dataset that could not be read. */
static int get_cells(hid_t g, size_t n, cl_cells *c, const char **what)
{
    for (int k = 0; k < CL_NCELL_FIELDS; k++) { /* the sizes first: n may be damaged */
        const cl_cell_field *f = &cl_cell_fields[k];
        hssize_t np = f->flags & CL_CELL_CKPT ? dataset_points(g, f->ckpt) : 0;
        if (np < 0 || (f->flags & CL_CELL_CKPT && (size_t)np / (size_t)f->comp != n)) {
            *what = f->ckpt;
            return 1;
        }
    }
    if (cl_cells_reserve(c, n) != 0) return 1;
    int bad = 0;
    for (int k = 0; k < CL_NCELL_FIELDS && !bad; k++) {
        const cl_cell_field *f = &cl_cell_fields[k];
        size_t count = n * (size_t)f->comp;
        if (n > 0) memset(cl_cells_array(c, k), 0, count * f->size); /* the others read as zero */
        if (!(f->flags & CL_CELL_CKPT)) continue;
        if (get_into(g, f->ckpt, cell_type(f), count, cl_cells_array(c, k))) {
            bad = 1;
            *what = f->ckpt;
        }
    }
    c->n = n;
    return bad;
}

/* Everything /checkpoint holds: the state into st, the series into r;
 * *what: a per-cell dataset that could not be read. */
static int read_state(hid_t g, cl_ckpt_state *st, cl_result *r, const char **what)
{
    int bad = get_state_attrs(g, st);
    unsigned long long tsl = 0;
    bad |= get_attr(g, "series_len", H5T_NATIVE_ULLONG, &tsl);
    if (bad) return bad;
    get_key(g, st);
    size_t n = st->cells.n;
    st->cells.n = 0;
    bad |= get_cells(g, n, &st->cells, what);
    for (size_t k = 0; k < NFRAME_ARRAYS; k++)
        if (!FRAME_ARRAYS[k].optional || H5Lexists(g, FRAME_ARRAYS[k].name, H5P_DEFAULT) > 0)
            *frame_array(st, k) =
                get_array(g, FRAME_ARRAYS[k].name, H5T_NATIVE_DOUBLE, 8, st->nframes, &bad);
    r->ts_len = r->ts_cap = (size_t)tsl;
    r->ts_step = get_array(g, "ts_step", H5T_NATIVE_LLONG, 8, r->ts_len, &bad);
    for (size_t k = 0; k < NSERIES_ARRAYS; k++)
        *series_array(r, k) =
            get_array(g, SERIES_ARRAYS[k].name, H5T_NATIVE_DOUBLE, 8, r->ts_len, &bad);
    return bad;
}

/* The working result file from a checkpoint: every object at the top of the
 * checkpoint but its state, copied into a new file. (Copying the whole file
 * and deleting the state left the state's space in it: HDF5 does not give
 * back the space of a deleted object, so the working file, every later
 * checkpoint and the published result grew by one state for every resume.) */
static int copy_result_so_far(const char *ckpt_path, const char *tmp, cl_error *err)
{
    hid_t src = cl_h5_open_checked(ckpt_path, H5F_ACC_RDONLY, err);
    if (src < 0) return err->code;
    hid_t dst = cl_h5_create(tmp, err);
    int rc = dst < 0 ? err->code : 0;
    H5G_info_t gi;
    memset(&gi, 0, sizeof gi);
    char vlen[300];
    int found = rc ? 0 : cl_h5_find_vlen_attr(src, vlen, sizeof vlen);
    if (found > 0)
        rc = cl_fail_at(err, CL_EIO, ckpt_path, 0, 0,
                        "not a checkpoint colony wrote: attribute %s is of variable length"
                        " (colony writes fixed-length ones)",
                        vlen);
    else if (found < 0 || (!rc && H5Gget_info(src, &gi) < 0))
        rc = cl_fail_at(err, CL_EIO, ckpt_path, 0, 0, "not a readable checkpoint");
    for (hsize_t k = 0; !rc && k < gi.nlinks; k++) {
        char name[256];
        ssize_t len = H5Lget_name_by_idx(src, ".", H5_INDEX_NAME, H5_ITER_INC, k, name, sizeof name,
                                         H5P_DEFAULT);
        if (len < 0 || (size_t)len >= sizeof name)
            rc = cl_fail_at(err, CL_EIO, ckpt_path, 0, 0, "not a readable checkpoint");
        else if (strcmp(name, "checkpoint") != 0 &&
                 H5Ocopy(src, name, dst, name, H5P_DEFAULT, H5P_DEFAULT) < 0)
            rc = cl_h5_fail(err, tmp, "copy the result so far from the checkpoint");
    }
    if (dst >= 0 && H5Fclose(dst) < 0 && !rc)
        rc = cl_h5_fail(err, tmp, "close the working result file");
    H5Fclose(src);
    if (rc) unlink(tmp);
    return rc;
}

/* The checkpoint itself is checked before it is copied, so that a refusal
 * names it; a refusal is an I/O error, which leaves a job resumable (its
 * checkpoint kept) rather than failed. */
static int refused_checkpoint(const char *ckpt_path, cl_error *err)
{
    if (cl_h5_check_file(ckpt_path, err) == 0) return 0;
    char msg[sizeof err->msg];
    snprintf(msg, sizeof msg,
             "%s; colony cannot resume from it: finish the run with the colony"
             " that wrote it, or remove the checkpoint to start the run again",
             err->msg);
    snprintf(err->msg, sizeof err->msg, "%s", msg);
    return err->code = CL_EIO;
}

int cl_result_resume(cl_result **out, const char *path, const char *ckpt_path, cl_ckpt_state *st,
                     cl_error *err)
{
    memset(st, 0, sizeof *st);
    cl_result *r = result_new(path);
    if (!r) return cl_fail(err, CL_ENOMEM, "out of memory");
    r->file = r->step = r->time = -1;
    int rc = refused_checkpoint(ckpt_path, err);
    hid_t f = -1, g = -1;
    if (!rc) {
        f = cl_h5_open_checked(ckpt_path, H5F_ACC_RDONLY, err);
        g = f >= 0 ? H5Gopen2(f, "checkpoint", H5P_DEFAULT) : -1;
        if (g < 0) rc = cl_fail_at(err, CL_EIO, ckpt_path, 0, 0, "not a readable checkpoint");
    }
    const char *what = NULL;
    if (!rc && read_state(g, st, r, &what))
        rc = what ? cl_fail_at(err, CL_EIO, ckpt_path, 0, 0,
                               "checkpoint is incomplete or damaged: no readable dataset '%s'"
                               " of %zu cells (or written by a version without that field)",
                               what, st->cells.n)
                  : cl_fail_at(err, CL_EIO, ckpt_path, 0, 0, "checkpoint is incomplete or damaged");
    if (g >= 0) H5Gclose(g);
    if (f >= 0) H5Fclose(f);
    if (!rc) rc = copy_result_so_far(ckpt_path, r->tmp, err);
    if (!rc) rc = reopen(r, "open the working result file", err);
    if (rc) {
        cl_ckpt_state_free(st);
        cl_result_abort(r);
        return rc;
    }
    *out = r;
    return 0;
}

void cl_ckpt_state_free(cl_ckpt_state *st)
{
    cl_cells_free(&st->cells);
    for (size_t k = 0; k < NFRAME_ARRAYS; k++) free(*frame_array(st, k));
    memset(st, 0, sizeof *st);
}
