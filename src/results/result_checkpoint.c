/* result_checkpoint.c: checkpoints and resuming from them: the state that
 * makes a resumed run end with the uninterrupted digest (cells, counters,
 * guards, frames and series so far), written beside the result's working
 * file and renamed into place; a checkpoint is read back only after its
 * shape and types are checked, and a damaged one is refused with what is
 * wrong. */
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
#include <sys/stat.h>
#include <unistd.h>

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
    r->nelem = rw_elements(r->elem, H5Lexists(r->file, "/particles/cells/virial", H5P_DEFAULT) > 0);
    char *step = rw_element_path(r, 0, "step"), *time = rw_element_path(r, 0, "time");
    r->step = step ? H5Dopen2(r->file, step, H5P_DEFAULT) : -1;
    r->time = time ? H5Dopen2(r->file, time, H5P_DEFAULT) : -1;
    free(step);
    free(time);
    for (int e = 0; e < r->nelem; e++) {
        char *value = rw_element_path(r, e, "value");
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
    if (!e.code) return rw_fail(r, err, what);
    rw_name_working(r, &e);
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
    hid_t d = rw_checked_create(g, name, type, width > 1 ? 2 : 1, dims);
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
    STATE_ATTR_OF("stall_t", stall_t, 1),
    STATE_ATTR_OF("stall_cells", stall_cells, 1),
    STATE_ATTR_OF("stall_coverage", stall_coverage, 1),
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
    {"f_defects_failed", offsetof(cl_ckpt_state, f_defects_failed), 1},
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
                   ? rw_attr_num(g, STATE_ATTRS[k].name, H5T_NATIVE_DOUBLE, p, 1)
                   : rw_attr_num(g, STATE_ATTRS[k].name, H5T_NATIVE_ULLONG, &u, 1);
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
    hid_t g = rw_group(file, "checkpoint");
    if (g < 0) return -1;
    int bad = put_state_attrs(g, st);
    bad |= rw_attr_str(g, "key", st->key);
    bad |= rw_attr_str(g, "code_version", CL_VERSION);
    bad |= put_cells(g, &st->cells);
    for (size_t k = 0; k < NFRAME_ARRAYS; k++) {
        const double *a = *frame_array((cl_ckpt_state *)st, k);
        if (a || !FRAME_ARRAYS[k].optional)
            bad |= put_array(g, FRAME_ARRAYS[k].name, H5T_NATIVE_DOUBLE, st->nframes, 1, a);
    }
    unsigned long long tl = r->ts_len;
    bad |= rw_attr_num(g, "series_len", H5T_NATIVE_ULLONG, &tl, 1);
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

/* A checkpoint at PATH is written under a working name PATH.tmp.XXXXXX
 * (workfile.h) until it is published; older versions used PATH.tmp. */
int cl_result_checkpoint_discard_working(const char *ckpt_path, cl_error *err)
{
    const char *slash = strrchr(ckpt_path, '/');
    char *dir = slash ? strndup(ckpt_path, (size_t)(slash - ckpt_path)) : strdup("."),
         *prefix = with_suffix(slash ? slash + 1 : ckpt_path, ".tmp");
    int rc = dir && prefix ? cl_remove_prefixed(dir, prefix, err)
                           : cl_fail(err, CL_ENOMEM, "out of memory");
    free(dir);
    free(prefix);
    return rc;
}

/* The working result file copied, with the state added, into a working
 * checkpoint (w); 0 or the failure, w discarded then. */
static int write_working_checkpoint(cl_result *r, const cl_ckpt_state *st, cl_workfile *w,
                                    int fault, cl_error *err)
{
    const char *via = cl_workfile_path(w);
    int rc = cl_copy_file(r->tmp, via, fault, err);
    if (!rc) {
        hid_t f = cl_h5_open_checked(via, H5F_ACC_RDWR, err);
        if (f < 0) rc = err->code;
        else if (cl_fault_io("h5 checkpoint write") || write_state(f, r, st) != 0)
            rc = cl_h5_fail(err, w->name, "write the checkpoint state");
        if (f >= 0 && H5Fclose(f) < 0 && !rc) rc = cl_h5_fail(err, w->name, "close the checkpoint");
    }
    if (rc) {
        if (w->via[0]) cl_error_rename_path(err, w->via, w->name);
        rw_name_working(r, err);
        cl_workfile_discard(w);
    }
    return rc;
}

int cl_result_checkpoint(cl_result *r, const cl_ckpt_state *st, const char *ckpt_path, int fault,
                         char sha256[65], cl_error *err)
{
    if (cl_fault_io("h5 flush") || H5Fflush(r->file, H5F_SCOPE_GLOBAL) < 0)
        return rw_fail(r, err, "flush the working result file");
    char *prev = with_suffix(ckpt_path, ".prev");
    if (!prev) return cl_fail(err, CL_ENOMEM, "out of memory");
    close_handles(r);
    cl_workfile w;
    int rc = cl_workfile_create(&w, ckpt_path, err);
    if (!rc) rc = write_working_checkpoint(r, st, &w, fault, err);
    /* the checksum of what is published, read through the descriptor */
    if (!rc && (rc = cl_file_sha256(cl_workfile_path(&w), sha256, err)) != 0)
        cl_workfile_discard(&w);
    if (!rc) cl_fault_stop("checkpoint-written");
    if (!rc && (rc = cl_workfile_check(&w, ckpt_path, err)) != 0) cl_workfile_discard(&w);
    if (!rc) {
        /* keep the previous checkpoint beside the new one */
        struct stat sb;
        if (lstat(ckpt_path, &sb) == 0 && rename(ckpt_path, prev) != 0) {
            rc = cl_fail_at(err, CL_EIO, prev, 0, 0, "cannot keep the previous checkpoint: %s",
                            strerror(errno));
            cl_workfile_discard(&w);
        }
        if (!rc) rc = cl_workfile_publish(&w, ckpt_path, err);
    }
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
    cl_result *r = NULL;
    int rc = rw_result_new(path, &r, err);
    if (rc) return rc;
    r->file = r->step = r->time = -1;
    rc = refused_checkpoint(ckpt_path, err);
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
    if (!rc && (rc = copy_result_so_far(ckpt_path, r->tmp, err)) != 0) rw_name_working(r, err);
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
