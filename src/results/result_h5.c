/* result_h5.c: the result file's writer: HDF5 laid out as H5MD (particles,
 * observables), the analysis tables, and the file written under a working
 * name, every dataset checksummed, fsynced and renamed at close, so a reader
 * never sees half a result. Its layout is schemas/result-h5.md. */
#include "result_writer.h"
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

/* The elements of a result, in the order of cell_fields.def, the virial last. */
int rw_elements(element out[MAX_ELEM], int with_virial)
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

int rw_attr_str(hid_t loc, const char *name, const char *value)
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

int rw_attr_num(hid_t loc, const char *name, hid_t type, const void *v, hsize_t n)
{
    hid_t sp = n == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, NULL);
    hid_t a = H5Acreate2(loc, name, type, sp, H5P_DEFAULT, H5P_DEFAULT);
    int rc = a < 0 || H5Awrite(a, type, v) < 0 ? -1 : 0;
    if (a >= 0) H5Aclose(a);
    H5Sclose(sp);
    return rc;
}

hid_t rw_group(hid_t loc, const char *name)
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

hid_t rw_checked_create(hid_t loc, const char *name, hid_t type, int rank, const hsize_t *dims)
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

/* A result writer for path, its working file created beside it. */
int rw_result_new(const char *path, cl_result **out, cl_error *err)
{
    cl_h5_quiet();
    *out = NULL;
    cl_result *r = calloc(1, sizeof *r);
    if (!r || !(r->path = strdup(path))) {
        free(r);
        return cl_fail(err, CL_ENOMEM, "out of memory");
    }
    int rc = cl_workfile_create(&r->work, path, err);
    if (rc) {
        free(r->path);
        free(r);
        return rc;
    }
    r->tmp = cl_workfile_path(&r->work);
    *out = r;
    return 0;
}

void rw_name_working(const cl_result *r, cl_error *err)
{
    if (r->work.via[0]) cl_error_rename_path(err, r->work.via, r->work.name);
}

int rw_fail(const cl_result *r, cl_error *err, const char *what)
{
    int rc = cl_h5_fail(err, r->work.name, what);
    rw_name_working(r, err); /* HDF5's own words name the file by the path it was opened by */
    return rc;
}

/* /h5md: the format's version, author and creator. */
static int write_h5md(hid_t file)
{
    int bad = 0;
    hid_t h5md = rw_group(file, "h5md");
    int version[2] = {1, 1};
    bad |= rw_attr_num(h5md, "version", H5T_NATIVE_INT, version, 2);
    hid_t g = rw_group(h5md, "author");
    bad |= rw_attr_str(g, "name", "colony user");
    H5Gclose(g);
    g = rw_group(h5md, "creator");
    bad |= rw_attr_str(g, "name", "colony");
    bad |= rw_attr_str(g, "version", CL_VERSION);
    H5Gclose(g);
    H5Gclose(h5md);
    return bad;
}

/* /particles/cells/box: three dimensions, periodic along y in a channel. */
static int write_box(hid_t cells, const cl_scene *sc)
{
    int bad = 0;
    hid_t box = rw_group(cells, "box");
    int three = 3;
    bad |= rw_attr_num(box, "dimension", H5T_NATIVE_INT, &three, 1);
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
        hid_t e = rw_checked_create(box, "edges", H5T_NATIVE_DOUBLE, 1, &n3);
        bad |= e < 0 || H5Dwrite(e, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, edges) < 0;
        if (e >= 0) H5Dclose(e);
    }
    H5Gclose(box);
    return bad;
}

/* The path of dataset `what` of element e ("/particles/cells/<name>/<what>"), malloc'd. */
char *rw_element_path(const cl_result *r, int e, const char *what)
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
        return r->step < 0 || r->time < 0 || rw_attr_str(r->time, "unit", "h");
    }
    char *step = rw_element_path(r, 0, "step"), *time = rw_element_path(r, 0, "time");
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
    r->nelem = rw_elements(r->elem, with_virial);
    for (int e = 0; e < r->nelem; e++) {
        const element *el = &r->elem[e];
        hid_t eg = rw_group(cells, el->name);
        bad |= eg < 0 || element_clock(r, e, eg);
        hsize_t chunk[3] = {1, 1024, (hsize_t)el->dim};
        int rank = el->dim > 1 ? 3 : 2;
        r->value[e] =
            extensible(eg, "value", el->is_int ? H5T_NATIVE_LLONG : H5T_NATIVE_DOUBLE, rank, chunk,
                       el->is_int ? (const void *)&minus1 : (const void *)&nan);
        if (r->value[e] < 0) bad = 1;
        else if (el->unit[0]) bad |= rw_attr_str(r->value[e], "unit", el->unit);
        if (eg >= 0) H5Gclose(eg);
    }
    return bad;
}

/* /colony: the scene, the code's version, the seed. */
static int write_colony(hid_t file, const cl_sim *sim, const char *scene_json)
{
    int bad = 0;
    hid_t col = rw_group(file, "colony");
    bad |= rw_attr_str(col, "scene", scene_json ? scene_json : "{}");
    bad |= rw_attr_str(col, "code_version", CL_VERSION);
    unsigned long long seed = sim->scene->seed;
    bad |= rw_attr_num(col, "seed", H5T_NATIVE_ULLONG, &seed, 1);
    H5Gclose(col);
    return bad;
}

int cl_result_open(cl_result **out, const char *path, const cl_sim *sim, const char *scene_json,
                   cl_error *err)
{
    cl_result *r = NULL;
    int rc0 = rw_result_new(path, &r, err);
    if (rc0) return rc0;
    r->file = cl_h5_create(r->tmp, err);
    if (r->file < 0) {
        rw_name_working(r, err);
        int rc = err->code;
        r->file = -1;
        cl_result_abort(r);
        return rc;
    }
    int bad = write_h5md(r->file);
    hid_t parts = rw_group(r->file, "particles");
    hid_t cells = rw_group(parts, "cells");
    bad |= write_box(cells, sim->scene);
    bad |= create_elements(r, cells, sim->want_virial);
    H5Gclose(cells);
    H5Gclose(parts);
    bad |= write_colony(r->file, sim, scene_json);
    *out = r;
    if (bad || r->step < 0 || r->time < 0) {
        int rc = rw_fail(r, err, "lay out the result file");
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
    if (bad) return rw_fail(r, err, "write a frame");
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
    hid_t d = rw_checked_create(loc, name, type, 1, &n);
    int rc =
        d < 0 || (n > 0 && H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) ? -1 : 0;
    if (d >= 0) H5Dclose(d);
    return rc;
}

static int write_series(cl_result *r)
{
    if (cl_fault_io("h5 series write")) return -1;
    hid_t obs = rw_group(r->file, "observables");
    if (obs < 0) return -1;
    const char *names[4] = {"cells", "coverage", "area", "removed"};
    const char *units[4] = {"", "", "um^2", ""};
    const double *vals[4] = {r->ts_n, r->ts_cov, r->ts_area, r->ts_removed};
    int bad = 0;
    for (int k = 0; k < 4; k++) {
        hid_t g = rw_group(obs, names[k]);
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
            bad |= rw_attr_str(d, "unit", units[k]);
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
                                                          : rw_group(cur, tok);
        H5Gclose(cur);
        cur = next;
    }
    free(buf);
    return cur;
}

int cl_result_table(cl_result *r, const char *group_path, const cl_table *t, cl_error *err)
{
    if (cl_fault_io("h5 table write")) return rw_fail(r, err, "write a table");
    hid_t g = group_path_open(r->file, group_path);
    if (g < 0) return rw_fail(r, err, "create a table group");
    int bad = 0;
    cl_strbuf cols = {0};
    for (int c = 0; c < t->ncols; c++) {
        const cl_column *col = &t->col[c];
        hid_t type = col->idata ? H5T_NATIVE_LLONG : H5T_NATIVE_DOUBLE;
        bad |= write_1d(g, col->name, type, t->nrows,
                        col->idata ? (const void *)col->idata : (const void *)col->data);
        if (col->unit && col->unit[0]) {
            hid_t d = H5Dopen2(g, col->name, H5P_DEFAULT);
            bad |= d < 0 || rw_attr_str(d, "unit", col->unit);
            if (d >= 0) H5Dclose(d);
        }
        cl_strbuf_addf(&cols, "%s%s", c ? "," : "", col->name);
    }
    char *names = cl_strbuf_take(&cols);
    bad |= !names || rw_attr_str(g, "columns", names);
    free(names);
    for (int a = 0; a < t->nattrs; a++)
        bad |= rw_attr_num(g, t->attr[a].name, H5T_NATIVE_DOUBLE, &t->attr[a].value, 1);
    H5Gclose(g);
    return bad ? rw_fail(r, err, "write a table") : 0;
}

int cl_result_group_attr(cl_result *r, const char *group_path, const char *name, const char *value,
                         cl_error *err)
{
    hid_t g = group_path_open(r->file, group_path);
    if (g < 0) return rw_fail(r, err, "create a group");
    int bad = H5Aexists(g, name) > 0 ? H5Adelete(g, name) < 0 : 0;
    bad |= rw_attr_str(g, name, value);
    H5Gclose(g);
    return bad ? rw_fail(r, err, "write an attribute") : 0;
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
        bad |= rw_attr_str(col, "digest", digest_hex);
        long long steps = (long long)sim->step;
        bad |= rw_attr_num(col, "steps", H5T_NATIVE_LLONG, &steps, 1);
        bad |= rw_attr_num(col, "wall_s", H5T_NATIVE_DOUBLE, &wall_s, 1);
        double t = sim->t;
        bad |= rw_attr_num(col, "time", H5T_NATIVE_DOUBLE, &t, 1);
        H5Gclose(col);
    }
    if (bad) {
        int rc = rw_fail(r, err, "write the summary");
        cl_result_abort(r);
        return rc;
    }
    if (cl_fault_io("h5 flush") || H5Fflush(r->file, H5F_SCOPE_GLOBAL) < 0) {
        int rc = rw_fail(r, err, "flush the result file");
        cl_result_abort(r);
        return rc;
    }
    release(r);
    cl_fault_stop("result-written");
    int rc = cl_workfile_publish(&r->work, r->path, err);
    free(r->path);
    free(r);
    return rc;
}

void cl_result_abort(cl_result *r)
{
    if (!r) return;
    release(r);
    cl_workfile_discard(&r->work);
    free(r->path);
    free(r);
}
