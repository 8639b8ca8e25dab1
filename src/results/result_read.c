/* result_read.c: tables of a result read back whole (result_read.h). Limits
 * are silent: columns past CL_RT_MAX or past 4 KiB of the `columns` list, and
 * attributes past the table's slots, are not read; names and strings are cut
 * to their fields. Every column read must have the first one's rows. Analysed
 * frames are /analysis/frames/000, 001, ...; their slice values are the
 * columns after coordinate, area and n. Each call opens the file anew. */
#include "result_read.h"
#include "result_layout.h"
#include "h5util.h"
#include <hdf5.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int read_str_attr(hid_t obj, const char *name, char *out, size_t size)
{
    char *s = cl_h5_str_attr(obj, name);
    snprintf(out, size, "%s", s ? s : "");
    free(s);
    return s ? 0 : -1;
}

typedef struct {
    cl_rtable *t;
} attr_ctx;

static herr_t each_attr(hid_t loc, const char *name, const H5A_info_t *info, void *data)
{
    (void)info;
    cl_rtable *t = ((attr_ctx *)data)->t;
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
    hid_t ty = H5Aget_type(a);
    H5T_class_t cls = H5Tget_class(ty);
    if ((cls == H5T_FLOAT || cls == H5T_INTEGER) && t->nattrs < CL_RT_MAX && cl_h5_attr_single(a)) {
        double v;
        if (H5Aread(a, H5T_NATIVE_DOUBLE, &v) >= 0) {
            snprintf(t->attr_name[t->nattrs], sizeof t->attr_name[0], "%s", name);
            t->attr[t->nattrs++] = v;
        }
    } else if (cls == H5T_STRING && t->nsattrs < 8 && strcmp(name, "columns") != 0) {
        snprintf(t->sattr_name[t->nsattrs], sizeof t->sattr_name[0], "%s", name);
        H5Tclose(ty);
        H5Aclose(a);
        read_str_attr(loc, name, t->sattr[t->nsattrs], sizeof t->sattr[0]);
        t->nsattrs++;
        return 0;
    }
    H5Tclose(ty);
    H5Aclose(a);
    return 0;
}

int cl_rtable_read(const char *file, const char *group, cl_rtable *t, cl_error *err)
{
    memset(t, 0, sizeof *t);
    cl_h5_quiet();
    hid_t f = cl_h5_open_checked(file, H5F_ACC_RDONLY, err);
    if (f < 0) return err->code;
    int there = cl_h5_link_state(f, group);
    if (there <= 0) {
        int rc = there < 0 ? cl_h5_fail(err, file, "read the file's groups")
                           : cl_fail_at(err, CL_EINPUT, file, 0, 0, "no %s in this file", group);
        H5Fclose(f);
        return rc;
    }
    hid_t g = H5Gopen2(f, group, H5P_DEFAULT);
    if (g < 0) {
        H5Fclose(f);
        return cl_h5_fail(err, file, "open a table");
    }
    char cols[4096];
    read_str_attr(g, "columns", cols, sizeof cols);
    int rc = 0;
    char *save = NULL;
    for (char *tok = strtok_r(cols, ",", &save); tok && t->ncols < CL_RT_MAX;
         tok = strtok_r(NULL, ",", &save)) {
        hid_t d = H5Dopen2(g, tok, H5P_DEFAULT);
        if (d < 0) {
            rc = cl_h5_fail(err, file, "open a column");
            break;
        }
        hid_t sp = H5Dget_space(d);
        hsize_t n = 0;
        int rank = sp < 0 ? -1 : H5Sget_simple_extent_ndims(sp);
        if (rank == 1) H5Sget_simple_extent_dims(sp, &n, NULL);
        if (sp >= 0) H5Sclose(sp);
        if (rank != 1) {
            H5Dclose(d);
            rc = cl_fail_at(err, CL_EINPUT, file, 0, 0, "%s/%s is not a column (rank %d)", group,
                            tok, rank);
            break;
        }
        if (t->ncols > 0 && n != t->nrows) { /* every reader indexes all columns by one row count */
            H5Dclose(d);
            rc = cl_fail_at(err, CL_EINPUT, file, 0, 0,
                            "%s/%s has %llu rows where the table's first column has %zu", group,
                            tok, (unsigned long long)n, t->nrows);
            break;
        }
        double *v = malloc((n ? n : 1) * sizeof *v);
        if (!v || (n && H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0)) {
            free(v);
            H5Dclose(d);
            char what[200];
            snprintf(what, sizeof what,
                     "read column %s/%s (its checksum is checked: the data may be corrupted)",
                     group, tok);
            rc = cl_h5_fail(err, file, what);
            break;
        }
        int c = t->ncols++;
        snprintf(t->col_name[c], sizeof t->col_name[0], "%s", tok);
        read_str_attr(d, "unit", t->col_unit[c], sizeof t->col_unit[0]);
        t->col[c] = v;
        t->nrows = n;
        H5Dclose(d);
    }
    attr_ctx ctx = {t};
    if (!rc) H5Aiterate2(g, H5_INDEX_NAME, H5_ITER_INC, NULL, each_attr, &ctx);
    H5Gclose(g);
    H5Fclose(f);
    if (rc) cl_rtable_free(t);
    return rc;
}

void cl_rtable_free(cl_rtable *t)
{
    for (int c = 0; c < t->ncols; c++) free(t->col[c]);
    memset(t, 0, sizeof *t);
}

const double *cl_rtable_col(const cl_rtable *t, const char *name)
{
    for (int c = 0; c < t->ncols; c++)
        if (!strcmp(t->col_name[c], name)) return t->col[c];
    return NULL;
}

double cl_rtable_attr(const cl_rtable *t, const char *name)
{
    for (int a = 0; a < t->nattrs; a++)
        if (!strcmp(t->attr_name[a], name)) return t->attr[a];
    return NAN;
}

const char *cl_rtable_sattr(const cl_rtable *t, const char *name)
{
    for (int a = 0; a < t->nsattrs; a++)
        if (!strcmp(t->sattr_name[a], name)) return t->sattr[a];
    return NULL;
}

int cl_result_frame_count(const char *file, int *count, cl_error *err)
{
    *count = 0;
    cl_h5_quiet();
    hid_t f = cl_h5_open_checked(file, H5F_ACC_RDONLY, err);
    if (f < 0) return err->code;
    int there = cl_h5_link_state(f, CL_RESULT_FRAMES);
    if (there < 0) {
        int rc = cl_h5_fail(err, file, "read the file's groups");
        H5Fclose(f);
        return rc;
    }
    if (there) {
        hid_t g = H5Gopen2(f, CL_RESULT_FRAMES, H5P_DEFAULT);
        H5G_info_t info;
        if (g >= 0 && H5Gget_info(g, &info) >= 0) *count = (int)info.nlinks;
        if (g >= 0) H5Gclose(g);
    }
    H5Fclose(f);
    return 0;
}

int cl_result_slice_rows(const char *file,
                         int (*row)(void *ctx, const cl_slice_row *r, cl_error *err), void *ctx,
                         cl_error *err)
{
    int count = 0;
    int rc = cl_result_frame_count(file, &count, err);
    for (int f = 0; f < count && !rc; f++) {
        char path[64];
        cl_rtable t;
        cl_result_frame_table(path, sizeof path, f, "slices");
        if ((rc = cl_rtable_read(file, path, &t, err)) != 0) break;
        double target = cl_rtable_attr(&t, "target_coverage");
        if (isnan(target)) target = cl_rtable_attr(&t, "target_time");
        const double *coord = t.ncols > 0 ? t.col[0] : NULL, *n = cl_rtable_col(&t, "n");
        for (int c = 3; c < t.ncols && !rc; c++) /* after the coordinate, area and n */
            for (size_t k = 0; k < t.nrows && !rc; k++) {
                if (!isfinite(t.col[c][k])) { /* the analysis must not make one; say so rather than
                                                 break a table */
                    rc = cl_fail(err, CL_ENUMERIC,
                                 "analysis frame %d, slice %zu: %s is not finite (%g) in %s", f, k,
                                 t.col_name[c], t.col[c][k], file);
                    break;
                }
                cl_slice_row r = {.frame = f,
                                  .target = target,
                                  .slice = (long)k,
                                  .coord = coord ? coord[k] : 0,
                                  .observable = t.col_name[c],
                                  .n = n ? n[k] : 0,
                                  .value = t.col[c][k]};
                rc = row(ctx, &r, err);
            }
        cl_rtable_free(&t);
    }
    return rc;
}
