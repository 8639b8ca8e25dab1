/* colony export: writes the chosen frames in one format, each file under a
 * temporary name first; all are renamed into place only when every one is
 * complete, so an error leaves no file behind. */
#include "export.h"
#include "../base/fsutil.h"
#include "../base/strbuf.h"
#include <errno.h>
#include <libgen.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int cl_export_format_parse(const char *name, cl_export_format *fmt)
{
    if (!strcmp(name, "vtk")) *fmt = CL_EXPORT_VTK;
    else if (!strcmp(name, "xdmf")) *fmt = CL_EXPORT_XDMF;
    else if (!strcmp(name, "xyz")) *fmt = CL_EXPORT_XYZ;
    else if (!strcmp(name, "lammps")) *fmt = CL_EXPORT_LAMMPS;
    else return -1;
    return 0;
}

const char *cl_export_extension(cl_export_format fmt)
{
    switch (fmt) {
        case CL_EXPORT_VTK: return "pvd";
        case CL_EXPORT_XDMF: return "xmf";
        case CL_EXPORT_XYZ: return "xyz";
        default: return "lammpstrj";
    }
}

static int is_trajectory(cl_export_format fmt)
{
    return fmt == CL_EXPORT_XYZ || fmt == CL_EXPORT_LAMMPS;
}

size_t cl_export_unique_frames(size_t *sel, size_t nsel)
{
    size_t n = 0;
    for (size_t i = 0; i < nsel; i++) {
        int again = 0;
        for (size_t j = 0; j < n && !again; j++) again = sel[j] == sel[i];
        if (!again) sel[n++] = sel[i];
    }
    return n;
}

void cl_export_count_range(const cl_frames *f, const size_t *sel, size_t nsel, size_t *lo,
                           size_t *hi)
{
    *lo = nsel ? f->count[sel[0]] : 0;
    *hi = *lo;
    for (size_t s = 1; s < nsel; s++) {
        if (f->count[sel[s]] < *lo) *lo = f->count[sel[s]];
        if (f->count[sel[s]] > *hi) *hi = f->count[sel[s]];
    }
}

int cl_export_counts_vary(const cl_frames *f, const size_t *sel, size_t nsel)
{
    size_t lo, hi;
    cl_export_count_range(f, sel, nsel, &lo, &hi);
    return lo != hi;
}

static size_t largest_count(const cl_frames *f, const size_t *sel, size_t nsel)
{
    size_t lo, hi;
    cl_export_count_range(f, sel, nsel, &lo, &hi);
    return hi;
}

char *cl_export_default_out(const char *result, cl_export_format fmt, const cl_frames *f,
                            const size_t *sel, size_t nsel, int pad)
{
    const char *slash = strrchr(result, '/');
    int dirlen = slash ? (int)(slash - result) : 1;
    int per_frame = is_trajectory(fmt) && !pad && cl_export_counts_vary(f, sel, nsel);
    return cl_strdupf("%.*s/cells%s.%s", dirlen, slash ? result : ".", per_frame ? "-%04d" : "",
                      cl_export_extension(fmt));
}

/* Whether pattern has exactly one %d-style conversion (%d, %4d, %04d) and no other '%'. */
static int is_pattern(const char *s)
{
    int conv = 0;
    for (const char *p = s; *p; p++) {
        if (*p != '%') continue;
        p++;
        while (*p >= '0' && *p <= '9') p++;
        if (*p != 'd') return -1;
        conv++;
    }
    return conv == 1 ? 1 : conv == 0 ? 0 : -1;
}

/* The result file as the XDMF file at out should name it: its name alone
 * when both are in one folder, else its absolute path (caller frees). */
static char *h5_reference(const char *result, const char *out)
{
    char *a = strdup(result), *b = strdup(out), *base = strdup(result), *ref = NULL;
    char *rd = a ? realpath(dirname(a), NULL) : NULL, *od = b ? realpath(dirname(b), NULL) : NULL;
    if (a && b && base) {
        const char *name = basename(base);
        if (rd && od && !strcmp(rd, od)) ref = strdup(name);
        else if (rd) ref = cl_strdupf("%s/%s", rd, name);
        else ref = strdup(result);
    }
    free(a);
    free(b);
    free(base);
    free(rd);
    free(od);
    return ref;
}

FILE *cl_export_files_open(cl_export_files *b, const char *name, cl_error *err)
{
    if (b->n == b->cap) {
        size_t cap = b->cap ? 2 * b->cap : 16;
        char **names = realloc(b->names, cap * sizeof *names);
        if (names) b->names = names;
        char **tmps = names ? realloc(b->tmps, cap * sizeof *tmps) : NULL;
        if (tmps) b->tmps = tmps;
        if (!names || !tmps) return cl_fail(err, CL_ENOMEM, "out of memory"), NULL;
        b->cap = cap;
    }
    char *nm = strdup(name), *tmp = cl_strdupf("%s.tmp.%ld", name, (long)getpid());
    if (!nm || !tmp) {
        free(nm);
        free(tmp);
        return cl_fail(err, CL_ENOMEM, "out of memory"), NULL;
    }
    FILE *o = fopen(tmp, "w");
    if (!o) {
        cl_fail_at(err, CL_EIO, name, 0, 0, "cannot create: %s", strerror(errno));
        free(nm);
        free(tmp);
        return NULL;
    }
    b->names[b->n] = nm;
    b->tmps[b->n++] = tmp;
    return o;
}

int cl_export_files_close(const cl_export_files *b, FILE *o, int rc, cl_error *err)
{
    const char *name = b->names[b->n - 1];
    if (rc == 1) rc = cl_fail_at(err, CL_EIO, name, 0, 0, "cannot write: %s", strerror(errno));
    if (fclose(o) != 0 && !rc)
        rc = cl_fail_at(err, CL_EIO, name, 0, 0, "cannot write: %s", strerror(errno));
    return rc;
}

int cl_export_files_finish(cl_export_files *b, int rc, cl_error *err)
{
    size_t i = 0;
    for (; i < b->n && !rc; i++) rc = cl_publish_file(b->tmps[i], b->names[i], err);
    if (rc) i = i ? i - 1 : 0; /* the one whose rename failed is still there */
    for (size_t j = 0; j < b->n; j++) {
        if (rc && j >= i) unlink(b->tmps[j]);
        free(b->names[j]);
        free(b->tmps[j]);
    }
    free(b->names);
    free(b->tmps);
    *b = (cl_export_files){0};
    return rc;
}

void cl_export_done_free(cl_export_done *d)
{
    free(d->defects);
    *d = (cl_export_done){0};
}

char *cl_export_defects_name(const char *out, cl_export_format fmt)
{
    size_t n = strlen(out);
    if (fmt == CL_EXPORT_VTK)
        return n > 4 && !strcmp(out + n - 4, ".pvd")
                   ? cl_strdupf("%.*s-defects.pvd", (int)(n - 4), out)
                   : cl_strdupf("%s-defects.pvd", out);
    const char *slash = strrchr(out, '/'), *base = slash ? slash + 1 : out;
    const char *dot = strrchr(base, '.');
    size_t len = dot && dot > base ? (size_t)(dot - base) : strlen(base);
    char *stem = cl_strdupf("%.*s", (int)len, base);
    if (!stem) return NULL;
    char *pct = strchr(stem, '%');
    if (pct) { /* the conversion out, and the separator before it */
        char *end = pct + 1;
        while (*end >= '0' && *end <= '9') end++;
        if (*end == 'd') end++;
        if (pct > stem && strchr("-_.", pct[-1])) pct--;
        memmove(pct, end, strlen(end) + 1);
    }
    cl_strbuf dir = {
        0}; /* a '%' in the folder's name doubled: the pattern's one conversion is ours */
    for (const char *p = out; slash && p < base; p++)
        cl_strbuf_add(&dir, *p == '%' ? "%%" : (char[2]){*p, 0});
    char *name = cl_strdupf("%s%s%sdefects-%%04d.%s", dir.s ? dir.s : "", stem, *stem ? "-" : "",
                            cl_export_extension(fmt));
    free(dir.s);
    free(stem);
    return name;
}

/* One frame into an open xyz or lammps file; 1 when writing failed (errno). */
static int write_frame(FILE *o, const cl_frames *f, cl_export_format fmt, size_t k, size_t pad,
                       cl_error *err)
{
    cl_frame_cells c;
    int rc = cl_frames_read(f, k, &c, err);
    if (rc) return rc;
    size_t rows = pad > c.n ? pad : c.n;
    int w = fmt == CL_EXPORT_XYZ ? cl_write_xyz_frame_padded(o, f, &c, k, rows)
                                 : cl_write_lammps_frame_padded(o, f, &c, k, rows);
    cl_frame_cells_free(&c);
    return w ? 1 : 0;
}

/* One file of frames sel[0..nsel): an XDMF sidecar, or xyz or lammps frames padded to pad rows. */
static int write_file(cl_export_files *b, const cl_frames *f, cl_export_format fmt,
                      const size_t *sel, size_t nsel, const char *out, size_t pad, cl_error *err)
{
    FILE *o = cl_export_files_open(b, out, err);
    if (!o) return err->code;
    int rc = 0;
    if (fmt == CL_EXPORT_XDMF) {
        char *ref = h5_reference(f->path, out);
        if (!ref) rc = cl_fail(err, CL_ENOMEM, "out of memory");
        else if (cl_write_xdmf(o, f, ref, sel, nsel)) rc = 1;
        free(ref);
    } else {
        for (size_t s = 0; s < nsel && !rc; s++) rc = write_frame(o, f, fmt, sel[s], pad, err);
    }
    return cl_export_files_close(b, o, rc, err);
}

/* the file of frame k for a per-frame pattern (cells-%04d.xyz); caller frees */
static char *frame_name(const char *pattern, int k)
{
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
    int n = snprintf(NULL, 0, pattern, k);
    char *s = n < 0 ? NULL : malloc((size_t)n + 1);
    if (s) snprintf(s, (size_t)n + 1, pattern, k);
#pragma GCC diagnostic pop
    return s;
}

static int write_per_frame(cl_export_files *b, const cl_frames *f, cl_export_format fmt,
                           const size_t *sel, size_t nsel, const char *pattern, cl_error *err)
{
    int rc = 0;
    for (size_t s = 0; s < nsel && !rc; s++) {
        char *name = frame_name(pattern, (int)sel[s]);
        rc = name ? write_file(b, f, fmt, sel + s, 1, name, 0, err)
                  : cl_fail(err, CL_ENOMEM, "out of memory");
        free(name);
    }
    return rc;
}

/* How out, the format and pad go together; 0 or an error naming out. */
static int check_output(const cl_frames *f, cl_export_format fmt, const size_t *sel, size_t nsel,
                        const char *out, int pat, int pad, cl_error *err)
{
    const char *ext = cl_export_extension(fmt);
    if (pat < 0)
        return cl_fail(err, CL_EINPUT,
                       "output name '%s': a per-frame pattern takes one %%d conversion (such as "
                       "cells-%%04d.%s) and no other %%",
                       out, ext);
    if (pat && !is_trajectory(fmt))
        return cl_fail(err, CL_EINPUT, "%s writes one file for all frames: '%s' has a %%d pattern",
                       fmt == CL_EXPORT_VTK ? "vtk" : "xdmf", out);
    if (pad && !is_trajectory(fmt))
        return cl_fail(err, CL_EINPUT,
                       "--pad applies to xyz and lammps, whose readers need one "
                       "cell count per file");
    if (pad && pat)
        return cl_fail(err, CL_EINPUT,
                       "--pad writes one file of all frames: '%s' has a %%d pattern", out);
    size_t lo, hi;
    cl_export_count_range(f, sel, nsel, &lo, &hi);
    if (is_trajectory(fmt) && !pat && !pad && lo != hi) {
        return cl_fail_at(err, CL_EINPUT, out, 0, 0,
                          "the selected frames hold %zu to %zu cells, and MDAnalysis reads one "
                          "cell count per file: put a %%d in --out for one file per frame "
                          "(such as cells-%%04d.%s), or add --pad for one file padded to %zu "
                          "cells with dummy cells",
                          lo, hi, ext, hi);
    }
    return 0;
}

static int write_files(cl_export_files *b, const cl_frames *f, cl_export_format fmt,
                       const size_t *sel, size_t nsel, const char *out, int pat, int pad,
                       cl_error *err)
{
    if (pat) return write_per_frame(b, f, fmt, sel, nsel, out, err);
    return write_file(b, f, fmt, sel, nsel, out, pad ? largest_count(f, sel, nsel) : 0, err);
}

/* Every selected frame's defects as an xyz file of its own, where its state was analysed and
   it has any (MDAnalysis cannot read an XYZ file of no atoms). */
static int write_xyz_defects(cl_export_files *b, const cl_frames *f, const cl_defect_index *ix,
                             const size_t *sel, size_t nsel, const char *out, cl_export_done *done,
                             cl_error *err)
{
    char *pattern = cl_export_defects_name(out, CL_EXPORT_XYZ);
    int rc = pattern ? 0 : cl_fail(err, CL_ENOMEM, "out of memory");
    size_t n = 0;
    for (size_t s = 0; s < nsel && !rc; s++) {
        cl_frame_defects d;
        int found = 0;
        if ((rc = cl_frame_defects_of(f, ix, sel[s], &d, &found, err)) || !found) continue;
        if (!d.n) {
            cl_frame_defects_free(&d);
            continue;
        }
        char *name = frame_name(pattern, (int)sel[s]);
        FILE *o = name ? cl_export_files_open(b, name, err) : NULL;
        if (!name) rc = cl_fail(err, CL_ENOMEM, "out of memory");
        else if (!o) rc = err->code;
        else rc = cl_export_files_close(b, o, cl_write_xyz_defects(o, f, &d, sel[s]) ? 1 : 0, err);
        n += !rc;
        free(name);
        cl_frame_defects_free(&d);
    }
    if (!rc && n && done) {
        done->defect_frames = n;
        done->defects = pattern;
        pattern = NULL;
    }
    free(pattern);
    return rc;
}

int cl_export(const cl_frames *f, cl_export_format fmt, const size_t *sel, size_t nsel,
              const char *out, int pad, cl_export_done *done, cl_error *err)
{
    if (done) *done = (cl_export_done){0};
    size_t *uniq = malloc((nsel ? nsel : 1) * sizeof *uniq);
    if (!uniq) return cl_fail(err, CL_ENOMEM, "out of memory");
    memcpy(uniq, sel, nsel * sizeof *uniq);
    nsel = cl_export_unique_frames(uniq, nsel);
    int pat = is_pattern(out);
    int rc = check_output(f, fmt, uniq, nsel, out, pat, pad, err);
    cl_export_files b = {0};
    cl_defect_index ix = {0};
    if (!rc && (fmt == CL_EXPORT_VTK || fmt == CL_EXPORT_XYZ))
        rc = cl_defect_index_open(f->path, &ix, err);
    if (done) done->has_defects = ix.n > 0;
    if (!rc && fmt == CL_EXPORT_VTK) rc = cl_export_vtk(f, uniq, nsel, out, &ix, done, err);
    else if (!rc) rc = write_files(&b, f, fmt, uniq, nsel, out, pat, pad, err);
    if (!rc && fmt == CL_EXPORT_XYZ && ix.n)
        rc = write_xyz_defects(&b, f, &ix, uniq, nsel, out, done, err);
    rc = cl_export_files_finish(&b, rc, err);
    if (rc && done) cl_export_done_free(done);
    cl_defect_index_free(&ix);
    free(uniq);
    return rc;
}
