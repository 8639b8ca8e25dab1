/* colony export: writes the chosen frames in one format, each file under a
 * temporary name first; all are renamed into place only when every one is
 * complete, so an error leaves no file behind. */
#include "export.h"
#include "fsutil.h"
#include <errno.h>
#include <libgen.h>
#include <limits.h>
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
 * when both are in one folder, else its absolute path. */
static void h5_reference(const char *result, const char *out, char *ref, size_t size)
{
    char a[PATH_MAX], b[PATH_MAX], rd[PATH_MAX], od[PATH_MAX];
    snprintf(a, sizeof a, "%s", result);
    snprintf(b, sizeof b, "%s", out);
    char *ra = realpath(dirname(a), rd), *ob = realpath(dirname(b), od);
    snprintf(a, sizeof a, "%s", result);
    const char *base = basename(a);
    if (ra && ob && !strcmp(rd, od)) snprintf(ref, size, "%s", base);
    else if (ra) snprintf(ref, size, "%s/%s", rd, base);
    else snprintf(ref, size, "%s", result);
}

static int write_one(const cl_frames *f, cl_export_format fmt, const size_t *sel, size_t nsel, const char *out, const char *tmp, cl_error *err)
{
    FILE *o = fopen(tmp, "w");
    if (!o) return cl_fail_at(err, CL_EIO, out, 0, 0, "cannot create: %s", strerror(errno));
    int rc = 0;
    if (fmt == CL_EXPORT_XDMF) {
        char ref[PATH_MAX + 64];
        h5_reference(f->path, out, ref, sizeof ref);
        if (cl_write_xdmf(o, f, ref, sel, nsel)) rc = cl_fail_at(err, CL_EIO, out, 0, 0, "cannot write: %s", strerror(errno));
    } else {
        for (size_t s = 0; s < nsel && !rc; s++) {
            cl_frame_cells c;
            if ((rc = cl_frames_read(f, sel[s], &c, err))) break;
            int w = fmt == CL_EXPORT_XYZ ? cl_write_xyz_frame(o, f, &c, sel[s]) : cl_write_lammps_frame(o, f, &c, sel[s]);
            if (w) rc = cl_fail_at(err, CL_EIO, out, 0, 0, "cannot write: %s", strerror(errno));
            cl_frame_cells_free(&c);
        }
    }
    if (fclose(o) != 0 && !rc) rc = cl_fail_at(err, CL_EIO, out, 0, 0, "cannot write: %s", strerror(errno));
    return rc;
}

int cl_export(const cl_frames *f, cl_export_format fmt, const size_t *sel, size_t nsel, const char *out, cl_error *err)
{
    int pat = is_pattern(out);
    if (pat < 0) return cl_fail(err, CL_EINPUT, "output name '%s': a per-frame pattern takes one %%d conversion (such as cells-%%04d.xyz) and no other %%", out);
    if (pat && fmt == CL_EXPORT_XDMF) return cl_fail(err, CL_EINPUT, "xdmf writes one file for all frames: '%s' has a %%d pattern", out);
    size_t nfiles = pat ? nsel : 1;
    char (*names)[PATH_MAX] = calloc(nfiles, sizeof *names), (*tmps)[PATH_MAX + 32] = calloc(nfiles, sizeof *tmps);
    if (!names || !tmps) { free(names); free(tmps); return cl_fail(err, CL_ENOMEM, "out of memory"); }
    int rc = 0;
    size_t made = 0;
    for (size_t i = 0; i < nfiles && !rc; i++) {
        if (pat) {
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
            snprintf(names[i], sizeof names[i], out, (int)sel[i]);
#pragma GCC diagnostic pop
        } else snprintf(names[i], sizeof names[i], "%s", out);
        made = i + 1;
        /* a frame selected twice ("0,0", "first,0") is one file, written once */
        int again = 0;
        for (size_t j = 0; j < i && !again; j++) again = tmps[j][0] && !strcmp(names[j], names[i]);
        if (again) continue;
        snprintf(tmps[i], sizeof tmps[i], "%s.tmp.%ld", names[i], (long)getpid());
        rc = write_one(f, fmt, pat ? sel + i : sel, pat ? 1 : nsel, names[i], tmps[i], err);
    }
    for (size_t i = 0; i < nfiles && !rc; i++)
        if (tmps[i][0]) rc = cl_publish_file(tmps[i], names[i], err);
    if (rc)
        for (size_t i = 0; i < made; i++)
            if (tmps[i][0]) unlink(tmps[i]);
    free(names);
    free(tmps);
    return rc;
}
