/* colony export: a result's particle frames for other tools (VTK XML for
 * ParaView, XDMF, extended XYZ, LAMMPS dump); the options and the frame
 * selection's text, the writing is the view layer's (view/export.h). */
#include "commands.h"
#include "../view/export.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char EXPORT_ABOUT[] =
    "Writes a result's particle frames for other tools (docs/viewers.md):\n"
    "  vtk     (default) cells.pvd, a ParaView collection of one VTK PolyData file per frame\n"
    "          (in cells/): ParaView opens it with no reader to choose\n"
    "  xdmf    an XDMF 2 sidecar over the result's own datasets (no copy): VisIt, ParaView's\n"
    "          XDMF Reader\n"
    "  xyz     extended XYZ: ASE, MDAnalysis, OVITO, VMD\n"
    "  lammps  a LAMMPS dump with orientation quaternion and shape: MDAnalysis, OVITO, VMD\n"
    "SEL: all (default), first, last, an index (-1 is the last), a range A:B[:STEP] (B excluded),\n"
    "or a comma-separated list of these; a frame named twice is written once. --out defaults to\n"
    "RESULT's folder: cells.pvd, cells.xmf, cells.xyz or cells.lammpstrj. For xyz and lammps a\n"
    "name with one %d (cells-%04d.xyz) writes one file per frame. MDAnalysis reads one cell\n"
    "count per file, so xyz and lammps frames whose counts differ go to one file per frame\n"
    "(default cells-%04d.xyz), one named file of them is refused, and --pad writes one file\n"
    "with every frame filled up to the largest count by dummy cells (species X, dump type 2,\n"
    "at z = 1e6 um). A result whose scene's analysis.observables named defects also gets the\n"
    "topological defects of every selected frame whose state was analysed, as a second set of\n"
    "points: vtk NAME-defects.pvd over NAME-defects/ (charge, kind, orientation, S, members),\n"
    "xyz one file per frame, STEM-defects-KKKK.xyz; xdmf and lammps carry the cells only.\n"
    "Nothing is written on error.";

static const char EXPORT_EXAMPLE[] = "colony export out/sphere/result.h5\n"
                                     "colony export out/sphere/result.h5 --format xdmf\n"
                                     "colony export out/sphere/result.h5 --format xyz --frames -1 "
                                     "--out last.xyz";

static int parse_format(const char *name, cl_export_format *fmt)
{
    if (!name) {
        *fmt = CL_EXPORT_VTK;
        return 0;
    }
    if (!cl_export_format_parse(name, fmt)) return 0;
    fprintf(stderr, "colony export: unknown format '%s' (expected vtk, xdmf, xyz or lammps)\n",
            name);
    return 2;
}

/* Says where frames of differing cell counts went when --out was left to its default. */
static void note_per_frame(const cl_frames *f, const size_t *idx, size_t n, const char *out)
{
    size_t lo, hi;
    cl_export_count_range(f, idx, n, &lo, &hi);
    printf("the cell count varies from %zu to %zu, and MDAnalysis reads one count per file: one "
           "file per frame, %s (--pad writes one file padded to %zu cells)\n",
           lo, hi, out, hi);
}

/* Where the defects went, or why none were written. */
static void note_defects(const cl_frames *f, cl_export_format fmt, const cl_export_done *d)
{
    if (d->defects)
        printf("defects of %zu analysed frame%s: %s\n", d->defect_frames,
               d->defect_frames == 1 ? "" : "s", d->defects);
    else if (d->has_defects)
        printf("defects: none written: no selected frame's state was analysed "
               "(output.analysis_frames: true writes a frame at every analysed state)\n");
    else if (fmt == CL_EXPORT_XDMF || fmt == CL_EXPORT_LAMMPS) {
        cl_defect_index ix;
        cl_error err;
        if (!cl_defect_index_open(f->path, &ix, &err) && ix.n)
            printf("defects: not written: --format vtk and xyz export them, xdmf and lammps the "
                   "cells only\n");
        cl_defect_index_free(&ix);
    }
}

static int export_frames(const char *file, cl_export_format fmt, const char *fmtname,
                         const char *sel, const char *out, int pad)
{
    cl_error err;
    cl_error_clear(&err);
    cl_frames f;
    if (cl_frames_open(file, &f, &err)) return cli_report(&err), 1;
    size_t *idx = NULL, n = 0;
    char *def = NULL;
    int rc = cl_frames_select(&f, sel, &idx, &n, &err);
    if (!rc) n = cl_export_unique_frames(idx, n);
    if (!rc && !out && !(out = def = cl_export_default_out(file, fmt, &f, idx, n, pad)))
        rc = cl_fail(&err, CL_ENOMEM, "out of memory");
    cl_export_done done = {0};
    if (!rc) rc = cl_export(&f, fmt, idx, n, out, pad, &done, &err);
    if (rc) cli_report(&err);
    else {
        int traj = fmt == CL_EXPORT_XYZ || fmt == CL_EXPORT_LAMMPS;
        if (def && traj && !pad && cl_export_counts_vary(&f, idx, n))
            note_per_frame(&f, idx, n, out);
        printf("exported %zu frame%s of %s (%zu to %zu cells, t = %.4g to %.4g h) as %s: %s\n", n,
               n == 1 ? "" : "s", file, f.count[idx[0]], f.count[idx[n - 1]], f.time[idx[0]],
               f.time[idx[n - 1]], fmtname, out);
        note_defects(&f, fmt, &done);
    }
    cl_export_done_free(&done);
    free(def);
    free(idx);
    cl_frames_free(&f);
    return rc ? 1 : 0;
}

int cmd_export(int argc, char **argv)
{
    const char *file = NULL, *fmtname = NULL, *sel = "all", *out = NULL;
    int pad = 0;
    const cli_option opts[] = {
        {"format", 0, CLI_STRING, "vtk|xdmf|xyz|lammps", "what to write (default vtk)",
         .str = &fmtname},
        {"frames", 0, CLI_STRING, "SEL", "which frames (default all)", .str = &sel},
        {"out", 0, CLI_PATH, "PATH", "where to write (default: RESULT's folder)", .str = &out},
        {"pad", 0, CLI_FLAG, NULL,
         "xyz, lammps: one file, frames padded to the largest count with dummy cells",
         .flag = &pad},
        {0},
    };
    const cli_spec spec = {"colony export", "RESULT.h5",  1,           1, EXPORT_ABOUT,
                           EXPORT_EXAMPLE,  .opts = opts, .one = &file};
    int done = cli_parse(&spec, argc, argv, NULL, NULL);
    if (done != CLI_GO) return done;
    cl_export_format fmt;
    if (parse_format(fmtname, &fmt)) return 2;
    return export_frames(file, fmt, fmtname ? fmtname : "vtk", sel, out, pad);
}
