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
    if (!strcmp(name, "xdmf")) *fmt = CL_EXPORT_XDMF;
    else if (!strcmp(name, "xyz")) *fmt = CL_EXPORT_XYZ;
    else if (!strcmp(name, "lammps")) *fmt = CL_EXPORT_LAMMPS;
    else return -1;
    return 0;
}

const char *cl_export_extension(cl_export_format fmt)
{
    return fmt == CL_EXPORT_XDMF ? "xmf" : fmt == CL_EXPORT_XYZ ? "xyz" : "lammpstrj";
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

static int write_one(const cl_frames *f, cl_export_format fmt, const size_t *sel, size_t nsel,
                     const char *out, const char *tmp, cl_error *err)
{
    FILE *o = fopen(tmp, "w");
    if (!o) return cl_fail_at(err, CL_EIO, out, 0, 0, "cannot create: %s", strerror(errno));
    int rc = 0;
    if (fmt == CL_EXPORT_XDMF) {
        char *ref = h5_reference(f->path, out);
        if (!ref) rc = cl_fail(err, CL_ENOMEM, "out of memory");
        else if (cl_write_xdmf(o, f, ref, sel, nsel))
            rc = cl_fail_at(err, CL_EIO, out, 0, 0, "cannot write: %s", strerror(errno));
        free(ref);
    } else {
        for (size_t s = 0; s < nsel && !rc; s++) {
            cl_frame_cells c;
            if ((rc = cl_frames_read(f, sel[s], &c, err))) break;
            int w = fmt == CL_EXPORT_XYZ ? cl_write_xyz_frame(o, f, &c, sel[s])
                                         : cl_write_lammps_frame(o, f, &c, sel[s]);
            if (w) rc = cl_fail_at(err, CL_EIO, out, 0, 0, "cannot write: %s", strerror(errno));
            cl_frame_cells_free(&c);
        }
    }
    if (fclose(o) != 0 && !rc)
        rc = cl_fail_at(err, CL_EIO, out, 0, 0, "cannot write: %s", strerror(errno));
    return rc;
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

/* writes each file under a temporary name (tmps[i], NULL for a name written already) */
static int write_all(const cl_frames *f, cl_export_format fmt, const size_t *sel, size_t nsel,
                     const char *out, int pat, char **names, char **tmps, size_t nfiles,
                     cl_error *err)
{
    int rc = 0;
    for (size_t i = 0; i < nfiles && !rc; i++) {
        names[i] = pat ? frame_name(out, (int)sel[i]) : strdup(out);
        if (!names[i]) return cl_fail(err, CL_ENOMEM, "out of memory");
        /* a frame selected twice ("0,0", "first,0") is one file, written once */
        int again = 0;
        for (size_t j = 0; j < i && !again; j++) again = tmps[j] && !strcmp(names[j], names[i]);
        if (again) continue;
        if (!(tmps[i] = cl_strdupf("%s.tmp.%ld", names[i], (long)getpid())))
            return cl_fail(err, CL_ENOMEM, "out of memory");
        rc = write_one(f, fmt, pat ? sel + i : sel, pat ? 1 : nsel, names[i], tmps[i], err);
    }
    return rc;
}

int cl_export(const cl_frames *f, cl_export_format fmt, const size_t *sel, size_t nsel,
              const char *out, cl_error *err)
{
    int pat = is_pattern(out);
    if (pat < 0)
        return cl_fail(err, CL_EINPUT,
                       "output name '%s': a per-frame pattern takes one %%d conversion (such as "
                       "cells-%%04d.xyz) and no other %%",
                       out);
    if (pat && fmt == CL_EXPORT_XDMF)
        return cl_fail(err, CL_EINPUT,
                       "xdmf writes one file for all frames: '%s' has a %%d pattern", out);
    size_t nfiles = pat ? nsel : 1;
    char **names = calloc(nfiles, sizeof *names), **tmps = calloc(nfiles, sizeof *tmps);
    int rc = names && tmps ? write_all(f, fmt, sel, nsel, out, pat, names, tmps, nfiles, err)
                           : cl_fail(err, CL_ENOMEM, "out of memory");
    for (size_t i = 0; i < nfiles && !rc; i++)
        if (tmps[i]) rc = cl_publish_file(tmps[i], names[i], err);
    for (size_t i = 0; names && tmps && i < nfiles; i++) {
        if (rc && tmps[i]) unlink(tmps[i]);
        free(names[i]);
        free(tmps[i]);
    }
    free(names);
    free(tmps);
    return rc;
}
