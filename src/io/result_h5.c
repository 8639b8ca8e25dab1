#include "result_h5.h"
#include "fault.h"
#include "fsutil.h"
#include "../core/sha256.h"
#include <errno.h>
#include <fcntl.h>
#include "h5util.h"
#include <hdf5.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifndef CL_VERSION
#define CL_VERSION "unknown"
#endif

enum { E_POSITION, E_AXIS, E_LENGTH, E_GROWTH, E_ID, E_PARENT, E_BIRTH, E_VELOCITY, E_VIRIAL, NELEM };
static const struct { const char *name; int dim; int is_int; const char *unit; } ELEM[NELEM] = {
    [E_POSITION] = {"position", 3, 0, "um"}, [E_AXIS] = {"axis", 3, 0, ""}, [E_LENGTH] = {"length", 1, 0, "um"},
    [E_GROWTH] = {"growth_rate", 1, 0, "um/h"}, [E_ID] = {"id", 1, 1, ""}, [E_PARENT] = {"parent", 1, 1, ""},
    [E_BIRTH] = {"birth_time", 1, 0, "h"}, [E_VELOCITY] = {"velocity", 3, 0, "um/h"}, [E_VIRIAL] = {"virial", 9, 0, "Pa*um^3"},
};

struct cl_result {
    hid_t file;
    hid_t value[NELEM];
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

static hid_t group(hid_t loc, const char *name) { return H5Gcreate2(loc, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT); }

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
    chunk[0] = dims[0] * rest > ((hsize_t)1 << 20) ? (((hsize_t)1 << 20) / rest > 0 ? ((hsize_t)1 << 20) / rest : 1) : dims[0];
    for (int k = 1; k < rank; k++) chunk[k] = dims[k];
    if (H5Pset_chunk(pl, rank, chunk) < 0 || H5Pset_fletcher32(pl) < 0) { H5Pclose(pl); return -1; }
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
static hid_t extensible(hid_t loc, const char *name, hid_t type, int rank, const hsize_t *chunk, const void *fill)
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
    if (!r->path || !r->tmp) { free(r->path); free(r->tmp); free(r); return NULL; }
    snprintf(r->tmp, tl, "%s.tmp.%ld", path, (long)getpid());
    return r;
}

int cl_result_open(cl_result **out, const char *path, const cl_sim *sim, const char *scene_json, cl_error *err)
{
    cl_result *r = result_new(path);
    if (!r) return cl_fail(err, CL_ENOMEM, "out of memory");
    r->file = H5Fcreate(r->tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (r->file < 0) { int rc = cl_h5_fail(err, r->tmp, "create the result file"); free(r->path); free(r->tmp); free(r); return rc; }
    int bad = 0;
    hid_t h5md = group(r->file, "h5md");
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

    hid_t parts = group(r->file, "particles");
    hid_t cells = group(parts, "cells");
    hid_t box = group(cells, "box");
    int three = 3;
    bad |= attr_num(box, "dimension", H5T_NATIVE_INT, &three, 1);
    {
        const cl_scene *sc = sim->scene;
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
    }
    H5Gclose(box);
    r->nelem = sim->want_virial ? NELEM : E_VIRIAL;
    double nan = NAN;
    long long minus1 = -1;
    for (int e = 0; e < r->nelem; e++) {
        hid_t eg = group(cells, ELEM[e].name);
        if (e == 0) {
            hsize_t ch = 256;
            r->step = extensible(eg, "step", H5T_NATIVE_LLONG, 1, &ch, NULL);
            r->time = extensible(eg, "time", H5T_NATIVE_DOUBLE, 1, &ch, NULL);
            bad |= attr_str(r->time, "unit", "h");
        } else {
            bad |= H5Lcreate_hard(r->file, "/particles/cells/position/step", eg, "step", H5P_DEFAULT, H5P_DEFAULT) < 0;
            bad |= H5Lcreate_hard(r->file, "/particles/cells/position/time", eg, "time", H5P_DEFAULT, H5P_DEFAULT) < 0;
        }
        hsize_t chunk[3] = {1, 1024, (hsize_t)ELEM[e].dim};
        int rank = ELEM[e].dim > 1 ? 3 : 2;
        r->value[e] = extensible(eg, "value", ELEM[e].is_int ? H5T_NATIVE_LLONG : H5T_NATIVE_DOUBLE, rank, chunk,
                                 ELEM[e].is_int ? (const void *)&minus1 : (const void *)&nan);
        if (r->value[e] < 0) bad = 1;
        else if (ELEM[e].unit[0]) bad |= attr_str(r->value[e], "unit", ELEM[e].unit);
        H5Gclose(eg);
    }
    H5Gclose(cells);
    H5Gclose(parts);
    hid_t col = group(r->file, "colony");
    bad |= attr_str(col, "scene", scene_json ? scene_json : "{}");
    bad |= attr_str(col, "code_version", CL_VERSION);
    unsigned long long seed = sim->scene->seed;
    bad |= attr_num(col, "seed", H5T_NATIVE_ULLONG, &seed, 1);
    H5Gclose(col);
    *out = r;
    if (bad || r->step < 0 || r->time < 0) {
        int rc = cl_h5_fail(err, r->tmp, "lay out the result file");
        cl_result_abort(r);
        *out = NULL;
        return rc;
    }
    return 0;
}

static int write_rows(hid_t d, hid_t type, hsize_t frame, hsize_t nmax, hsize_t n, int dim, const void *data)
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

int cl_result_frame(cl_result *r, const cl_sim *sim, cl_error *err)
{
    const cl_cells *c = &sim->c;
    hsize_t n = c->n, f = r->frames;
    if (n > r->nmax) r->nmax = n;
    long long *ids = malloc((n ? n : 1) * sizeof *ids), *par = malloc((n ? n : 1) * sizeof *par);
    if (!ids || !par) { free(ids); free(par); return cl_fail(err, CL_ENOMEM, "out of memory"); }
    for (size_t i = 0; i < n; i++) { ids[i] = (long long)c->id[i]; par[i] = (long long)c->parent[i]; }
    const void *src[NELEM] = {c->x, c->u, c->l, c->g, ids, par, c->birth, c->v, sim->virial};
    int bad = cl_fault_io("h5 frame write");
    for (int e = 0; e < r->nelem && !bad; e++)
        bad |= write_rows(r->value[e], ELEM[e].is_int ? H5T_NATIVE_LLONG : H5T_NATIVE_DOUBLE, f, r->nmax, n, ELEM[e].dim, src[e]);
    free(ids);
    free(par);
    long long step = (long long)sim->step;
    double t = sim->t;
    if (!bad) bad |= append1(r->step, H5T_NATIVE_LLONG, f, &step) | append1(r->time, H5T_NATIVE_DOUBLE, f, &t);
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
    int rc = d < 0 || (n > 0 && H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) ? -1 : 0;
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
            bad |= H5Lcreate_hard(r->file, "/observables/cells/step", g, "step", H5P_DEFAULT, H5P_DEFAULT) < 0;
            bad |= H5Lcreate_hard(r->file, "/observables/cells/time", g, "time", H5P_DEFAULT, H5P_DEFAULT) < 0;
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
    char buf[512];
    snprintf(buf, sizeof buf, "%s", path);
    hid_t cur = H5Gopen2(file, "/", H5P_DEFAULT);
    char *save = NULL;
    for (char *tok = strtok_r(buf, "/", &save); tok && cur >= 0; tok = strtok_r(NULL, "/", &save)) {
        hid_t next = H5Lexists(cur, tok, H5P_DEFAULT) > 0 ? H5Gopen2(cur, tok, H5P_DEFAULT) : group(cur, tok);
        H5Gclose(cur);
        cur = next;
    }
    return cur;
}

int cl_result_table(cl_result *r, const char *group_path, const cl_table *t, cl_error *err)
{
    if (cl_fault_io("h5 table write")) return cl_h5_fail(err, r->tmp, "write a table");
    hid_t g = group_path_open(r->file, group_path);
    if (g < 0) return cl_h5_fail(err, r->tmp, "create a table group");
    int bad = 0;
    char cols[1024] = "";
    size_t off = 0;
    for (int c = 0; c < t->ncols; c++) {
        const cl_column *col = &t->col[c];
        hid_t type = col->idata ? H5T_NATIVE_LLONG : H5T_NATIVE_DOUBLE;
        bad |= write_1d(g, col->name, type, t->nrows, col->idata ? (const void *)col->idata : (const void *)col->data);
        if (col->unit && col->unit[0]) {
            hid_t d = H5Dopen2(g, col->name, H5P_DEFAULT);
            bad |= d < 0 || attr_str(d, "unit", col->unit);
            if (d >= 0) H5Dclose(d);
        }
        off += (size_t)snprintf(cols + off, off < sizeof cols ? sizeof cols - off : 0, "%s%s", c ? "," : "", col->name);
    }
    bad |= attr_str(g, "columns", cols);
    for (int a = 0; a < t->nattrs; a++) bad |= attr_num(g, t->attr[a].name, H5T_NATIVE_DOUBLE, &t->attr[a].value, 1);
    H5Gclose(g);
    return bad ? cl_h5_fail(err, r->tmp, "write a table") : 0;
}

int cl_result_group_attr(cl_result *r, const char *group_path, const char *name, const char *value, cl_error *err)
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
    for (int e = 0; e < r->nelem; e++) if (r->value[e] > 0) H5Dclose(r->value[e]);
    if (r->step > 0) H5Dclose(r->step);
    if (r->time > 0) H5Dclose(r->time);
    if (r->file > 0) H5Fclose(r->file);
    r->file = -1;
    free(r->ts_t); free(r->ts_n); free(r->ts_cov); free(r->ts_area); free(r->ts_removed); free(r->ts_step);
}

int cl_result_close(cl_result *r, const cl_sim *sim, const char *digest_hex, double wall_s, cl_error *err)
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
    for (int e = 0; e < r->nelem; e++) if (r->value[e] > 0) H5Dclose(r->value[e]);
    if (r->step > 0) H5Dclose(r->step);
    if (r->time > 0) H5Dclose(r->time);
    if (r->file > 0) H5Fclose(r->file);
    r->file = r->step = r->time = -1;
    for (int e = 0; e < NELEM; e++) r->value[e] = -1;
}

static int open_handles(cl_result *r)
{
    r->file = H5Fopen(r->tmp, H5F_ACC_RDWR, H5P_DEFAULT);
    if (r->file < 0) return -1;
    r->step = H5Dopen2(r->file, "/particles/cells/position/step", H5P_DEFAULT);
    r->time = H5Dopen2(r->file, "/particles/cells/position/time", H5P_DEFAULT);
    r->nelem = H5Lexists(r->file, "/particles/cells/virial", H5P_DEFAULT) > 0 ? NELEM : E_VIRIAL;
    for (int e = 0; e < r->nelem; e++) {
        char path[128];
        snprintf(path, sizeof path, "/particles/cells/%s/value", ELEM[e].name);
        r->value[e] = H5Dopen2(r->file, path, H5P_DEFAULT);
        if (r->value[e] < 0) return -1;
    }
    if (r->step < 0 || r->time < 0) return -1;
    hid_t sp = H5Dget_space(r->value[E_POSITION]);
    hsize_t dims[3] = {0, 0, 0};
    H5Sget_simple_extent_dims(sp, dims, NULL);
    H5Sclose(sp);
    r->frames = dims[0];
    r->nmax = dims[1];
    return 0;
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
    int rc = d < 0 || (n > 0 && data && H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) ? -1 : 0;
    if (d >= 0) H5Dclose(d);
    return rc;
}

/* A checkpoint's array of count elements (as its counters say), NULL and *bad
 * when the dataset holds another number: read whole, a longer one would
 * overrun the buffer. */
static void *get_array(hid_t g, const char *name, hid_t type, size_t elem_size, size_t count, int *bad)
{
    hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
    hid_t sp = d >= 0 ? H5Dget_space(d) : -1;
    hssize_t np = sp >= 0 ? H5Sget_simple_extent_npoints(sp) : -1;
    if (sp >= 0) H5Sclose(sp);
    int fits = np >= 0 && (uint64_t)np == (uint64_t)count && count <= SIZE_MAX / elem_size;
    void *buf = fits ? malloc(count ? count * elem_size : 1) : NULL;
    if (!buf || (count > 0 && H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0)) *bad = 1;
    if (d >= 0) H5Dclose(d);
    return buf;
}

static int write_state(hid_t file, const cl_result *r, const cl_ckpt_state *st)
{
    hid_t g = group(file, "checkpoint");
    if (g < 0) return -1;
    int bad = 0;
    unsigned long long u;
#define PUTU(name, v) (u = (unsigned long long)(v), bad |= attr_num(g, name, H5T_NATIVE_ULLONG, &u, 1))
#define PUTD(name, v) do { double d_ = (v); bad |= attr_num(g, name, H5T_NATIVE_DOUBLE, &d_, 1); } while (0)
    PUTU("step", st->step); PUTU("next_id", st->next_id); PUTU("removed", st->removed); PUTU("divisions", st->divisions);
    PUTU("cell_steps", st->cell_steps); PUTU("n", st->n); PUTU("nframes", st->nframes); PUTU("next_cov", (unsigned long long)st->next_cov);
    PUTD("t", st->t); PUTD("wall_s", st->wall_s); PUTD("next_every", st->next_every); PUTD("next_frame", st->next_frame); PUTD("next_series", st->next_series);
    PUTD("dt", st->dt); PUTU("draw", st->draw);
    const cl_guard_record *gr = &st->guard;
    PUTD("guard_stability", gr->stability); PUTU("guard_stability_step", gr->stability_step);
    PUTD("guard_overlap", gr->overlap); PUTU("guard_overlap_step", gr->overlap_step);
    PUTD("guard_radius_error", gr->radius_error); PUTD("guard_axis_error", gr->axis_error);
    PUTD("guard_dt_lo", gr->dt_lo); PUTD("guard_dt_hi", gr->dt_hi); PUTU("guard_rejected", gr->rejected);
    PUTU("guard_floored", gr->floored); PUTD("guard_stability_bound", gr->stability_bound); PUTU("guard_iterations", gr->iterations);
#undef PUTU
#undef PUTD
    bad |= attr_str(g, "key", st->key);
    bad |= attr_str(g, "code_version", CL_VERSION);
    bad |= put_array(g, "id", H5T_NATIVE_ULLONG, st->n, 1, st->id);
    bad |= put_array(g, "parent", H5T_NATIVE_ULLONG, st->n, 1, st->parent);
    const double *v3[] = {st->x, st->u, st->v, st->w, st->va, st->wa};
    const char *n3[] = {"x", "u", "v", "w", "va", "wa"};
    for (int k = 0; k < 6; k++) bad |= put_array(g, n3[k], H5T_NATIVE_DOUBLE, st->n, 3, v3[k]);
    bad |= put_array(g, "l", H5T_NATIVE_DOUBLE, st->n, 1, st->l);
    bad |= put_array(g, "g", H5T_NATIVE_DOUBLE, st->n, 1, st->g);
    bad |= put_array(g, "birth", H5T_NATIVE_DOUBLE, st->n, 1, st->birth);
    bad |= put_array(g, "f_time", H5T_NATIVE_DOUBLE, st->nframes, 1, st->f_time);
    bad |= put_array(g, "f_coverage", H5T_NATIVE_DOUBLE, st->nframes, 1, st->f_coverage);
    bad |= put_array(g, "f_rho_bulk", H5T_NATIVE_DOUBLE, st->nframes, 1, st->f_rho_bulk);
    bad |= put_array(g, "f_n", H5T_NATIVE_DOUBLE, st->nframes, 1, st->f_n);
    if (st->f_target) bad |= put_array(g, "f_target", H5T_NATIVE_DOUBLE, st->nframes, 1, st->f_target);
    if (st->f_rho_rate_flux) bad |= put_array(g, "f_rho_rate_flux", H5T_NATIVE_DOUBLE, st->nframes, 1, st->f_rho_rate_flux);
    unsigned long long tl = r->ts_len;
    bad |= attr_num(g, "series_len", H5T_NATIVE_ULLONG, &tl, 1);
    bad |= put_array(g, "ts_step", H5T_NATIVE_LLONG, r->ts_len, 1, r->ts_step);
    const double *ts[] = {r->ts_t, r->ts_n, r->ts_cov, r->ts_area, r->ts_removed};
    const char *tn[] = {"ts_t", "ts_n", "ts_cov", "ts_area", "ts_removed"};
    for (int k = 0; k < 5; k++) bad |= put_array(g, tn[k], H5T_NATIVE_DOUBLE, r->ts_len, 1, ts[k]);
    H5Gclose(g);
    return bad ? -1 : 0;
}

int cl_result_checkpoint(cl_result *r, const cl_ckpt_state *st, const char *ckpt_path, int fault, char sha256[65], cl_error *err)
{
    if (cl_fault_io("h5 flush") || H5Fflush(r->file, H5F_SCOPE_GLOBAL) < 0) return cl_h5_fail(err, r->tmp, "flush the working result file");
    close_handles(r);
    char tmp[1200], prev[1200];
    snprintf(tmp, sizeof tmp, "%s.tmp", ckpt_path);
    snprintf(prev, sizeof prev, "%s.prev", ckpt_path);
    int rc = cl_copy_file(r->tmp, tmp, fault, err);
    if (!rc) {
        hid_t f = H5Fopen(tmp, H5F_ACC_RDWR, H5P_DEFAULT);
        if (f < 0 || cl_fault_io("h5 checkpoint write") || write_state(f, r, st) != 0) rc = cl_h5_fail(err, tmp, "write the checkpoint state");
        if (f >= 0 && H5Fclose(f) < 0 && !rc) rc = cl_h5_fail(err, tmp, "close the checkpoint");
        if (rc) unlink(tmp);
    }
    if (!rc) {
        /* keep the previous checkpoint beside the new one */
        if (access(ckpt_path, F_OK) == 0 && rename(ckpt_path, prev) != 0) rc = cl_fail_at(err, CL_EIO, prev, 0, 0, "cannot keep the previous checkpoint: %s", strerror(errno));
        if (!rc) rc = cl_publish_file(tmp, ckpt_path, err);
        if (!rc) rc = cl_file_sha256(ckpt_path, sha256, err);
    }
    if (open_handles(r) != 0) {
        int r2 = cl_h5_fail(err, r->tmp, "reopen the working result file");
        return rc ? rc : r2;
    }
    return rc;
}

static int get_attr(hid_t g, const char *name, hid_t type, void *out)
{
    if (H5Aexists(g, name) <= 0) return 1;
    hid_t a = H5Aopen(g, name, H5P_DEFAULT);
    if (a < 0) return 1;
    int bad = H5Aread(a, type, out) < 0;
    H5Aclose(a);
    return bad;
}

/* Removes the state from the working copy of a checkpoint that has been read. */
static int drop_checkpoint_group(const char *tmp, cl_error *err)
{
    hid_t f = H5Fopen(tmp, H5F_ACC_RDWR, H5P_DEFAULT);
    int rc = 0;
    if (f < 0 || H5Ldelete(f, "checkpoint", H5P_DEFAULT) < 0)
        rc = cl_h5_fail(err, tmp, "remove the checkpoint from the working result file");
    if (f >= 0 && H5Fclose(f) < 0 && !rc)
        rc = cl_h5_fail(err, tmp, "close the working result file");
    return rc;
}

int cl_result_resume(cl_result **out, const char *path, const char *ckpt_path, cl_ckpt_state *st, cl_error *err)
{
    memset(st, 0, sizeof *st);
    cl_result *r = result_new(path);
    if (!r) return cl_fail(err, CL_ENOMEM, "out of memory");
    r->file = r->step = r->time = -1;
    int rc = cl_copy_file(ckpt_path, r->tmp, 0, err);
    hid_t f = -1, g = -1;
    int bad = 0;
    if (!rc) {
        /* read-only until the state has been read: closing a damaged file
         * opened for writing can fail in HDF5 and leave it open */
        f = H5Fopen(r->tmp, H5F_ACC_RDONLY, H5P_DEFAULT);
        g = f >= 0 ? H5Gopen2(f, "checkpoint", H5P_DEFAULT) : -1;
        if (g < 0) rc = cl_fail_at(err, CL_EIO, ckpt_path, 0, 0, "not a readable checkpoint");
    }
    if (!rc) {
        unsigned long long u = 0;
        double d = 0;
#define GETU(name, dst) (bad |= get_attr(g, name, H5T_NATIVE_ULLONG, &u), (dst) = u)
#define GETD(name, dst) (bad |= get_attr(g, name, H5T_NATIVE_DOUBLE, &d), (dst) = d)
        GETU("step", st->step); GETU("next_id", st->next_id); GETU("removed", st->removed); GETU("divisions", st->divisions);
        GETU("cell_steps", st->cell_steps); GETU("n", st->n); GETU("nframes", st->nframes); GETU("next_cov", st->next_cov);
        GETD("t", st->t); GETD("wall_s", st->wall_s); GETD("next_every", st->next_every); GETD("next_frame", st->next_frame); GETD("next_series", st->next_series);
        GETD("dt", st->dt); GETU("draw", st->draw);
        cl_guard_record *gr = &st->guard;
        GETD("guard_stability", gr->stability); GETU("guard_stability_step", gr->stability_step);
        GETD("guard_overlap", gr->overlap); GETU("guard_overlap_step", gr->overlap_step);
        GETD("guard_radius_error", gr->radius_error); GETD("guard_axis_error", gr->axis_error);
        GETD("guard_dt_lo", gr->dt_lo); GETD("guard_dt_hi", gr->dt_hi); GETU("guard_rejected", gr->rejected);
        GETU("guard_floored", gr->floored); GETD("guard_stability_bound", gr->stability_bound); GETU("guard_iterations", gr->iterations);
        size_t tsl = 0;
        GETU("series_len", tsl);
#undef GETU
#undef GETD
        char key[80] = "";
        hid_t a = H5Aopen(g, "key", H5P_DEFAULT);
        if (a >= 0) {
            hid_t t = H5Aget_type(a);
            if (H5Tget_size(t) < sizeof key) H5Aread(a, t, key);
            H5Tclose(t);
            H5Aclose(a);
        }
        snprintf(st->key, sizeof st->key, "%s", key);
        size_t n = st->n;
        st->id = get_array(g, "id", H5T_NATIVE_ULLONG, 8, n, &bad);
        st->parent = get_array(g, "parent", H5T_NATIVE_ULLONG, 8, n, &bad);
        double **v3[] = {&st->x, &st->u, &st->v, &st->w, &st->va, &st->wa};
        const char *n3[] = {"x", "u", "v", "w", "va", "wa"};
        for (int k = 0; k < 6; k++) *v3[k] = get_array(g, n3[k], H5T_NATIVE_DOUBLE, 8, 3 * n, &bad);
        st->l = get_array(g, "l", H5T_NATIVE_DOUBLE, 8, n, &bad);
        st->g = get_array(g, "g", H5T_NATIVE_DOUBLE, 8, n, &bad);
        st->birth = get_array(g, "birth", H5T_NATIVE_DOUBLE, 8, n, &bad);
        st->f_time = get_array(g, "f_time", H5T_NATIVE_DOUBLE, 8, st->nframes, &bad);
        st->f_coverage = get_array(g, "f_coverage", H5T_NATIVE_DOUBLE, 8, st->nframes, &bad);
        st->f_rho_bulk = get_array(g, "f_rho_bulk", H5T_NATIVE_DOUBLE, 8, st->nframes, &bad);
        st->f_n = get_array(g, "f_n", H5T_NATIVE_DOUBLE, 8, st->nframes, &bad);
        if (H5Lexists(g, "f_target", H5P_DEFAULT) > 0) st->f_target = get_array(g, "f_target", H5T_NATIVE_DOUBLE, 8, st->nframes, &bad);
        if (H5Lexists(g, "f_rho_rate_flux", H5P_DEFAULT) > 0) st->f_rho_rate_flux = get_array(g, "f_rho_rate_flux", H5T_NATIVE_DOUBLE, 8, st->nframes, &bad);
        r->ts_len = r->ts_cap = tsl;
        r->ts_step = get_array(g, "ts_step", H5T_NATIVE_LLONG, 8, tsl, &bad);
        double **ts[] = {&r->ts_t, &r->ts_n, &r->ts_cov, &r->ts_area, &r->ts_removed};
        const char *tn[] = {"ts_t", "ts_n", "ts_cov", "ts_area", "ts_removed"};
        for (int k = 0; k < 5; k++) *ts[k] = get_array(g, tn[k], H5T_NATIVE_DOUBLE, 8, tsl, &bad);
        if (bad) rc = cl_fail_at(err, CL_EIO, ckpt_path, 0, 0, "checkpoint is incomplete or damaged");
    }
    if (g >= 0) H5Gclose(g);
    if (f >= 0) H5Fclose(f);
    if (!rc) rc = drop_checkpoint_group(r->tmp, err); /* the working file is the result so far */
    if (!rc && open_handles(r) != 0) rc = cl_h5_fail(err, r->tmp, "open the working result file");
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
    free(st->id); free(st->parent); free(st->x); free(st->u); free(st->l); free(st->g); free(st->birth);
    free(st->v); free(st->w); free(st->va); free(st->wa);
    free(st->f_time); free(st->f_coverage); free(st->f_rho_bulk); free(st->f_n); free(st->f_target); free(st->f_rho_rate_flux);
    memset(st, 0, sizeof *st);
}
