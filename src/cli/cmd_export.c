#include "commands.h"
#include "../io/export.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void help(void)
{
    printf("usage: colony export RESULT.h5 --format xdmf|xyz|lammps [--frames SEL] [--out PATH]\n\n"
           "Writes a result's particle frames for other tools (docs/viewers.md):\n"
           "  xdmf    an XDMF sidecar over the result's own datasets (no copy): ParaView, VisIt\n"
           "  xyz     extended XYZ: OVITO, ASE, VMD, MDAnalysis\n"
           "  lammps  a LAMMPS dump with orientation quaternion and shape: OVITO, VMD, MDAnalysis\n"
           "SEL: all (default), first, last, an index (-1 is the last), a range A:B[:STEP] (B excluded),\n"
           "or a comma-separated list of these. --out defaults to RESULT's folder, cells.xmf / cells.xyz /\n"
           "cells.lammpstrj; for xyz and lammps a name with one %%d (cells-%%04d.xyz) writes one file per frame\n"
           "(what MDAnalysis needs: it reads a fixed number of atoms per file). Nothing is written on error.\n\n"
           "examples:\n  colony export out/sphere/result.h5 --format xdmf\n"
           "  colony export out/sphere/result.h5 --format xyz --frames -1 --out last.xyz\n");
}

int cmd_export(int argc, char **argv)
{
    const char *file = NULL, *fmtname = NULL, *sel = "all", *out = NULL;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) { help(); return 0; }
        else if (!strcmp(argv[i], "--format") && i + 1 < argc) fmtname = argv[++i];
        else if (!strcmp(argv[i], "--frames") && i + 1 < argc) sel = argv[++i];
        else if (!strcmp(argv[i], "--out") && i + 1 < argc) out = argv[++i];
        else if (argv[i][0] == '-' || file) { fprintf(stderr, "colony export: unexpected argument '%s' (see colony export --help)\n", argv[i]); return 2; }
        else file = argv[i];
    }
    if (!file) { fprintf(stderr, "colony export: missing RESULT.h5 (see colony export --help)\n"); return 2; }
    cl_export_format fmt;
    if (!fmtname) { fprintf(stderr, "colony export: missing --format (xdmf, xyz or lammps)\n"); return 2; }
    if (cl_export_format_parse(fmtname, &fmt)) { fprintf(stderr, "colony export: unknown format '%s' (expected xdmf, xyz or lammps)\n", fmtname); return 2; }
    cl_error err;
    cl_error_clear(&err);
    cl_frames f;
    if (cl_frames_open(file, &f, &err)) { cli_report(&err); return 1; }
    size_t *idx, n;
    if (cl_frames_select(&f, sel, &idx, &n, &err)) { cli_report(&err); cl_frames_free(&f); return 1; }
    char def[1100];
    if (!out) {
        const char *slash = strrchr(file, '/');
        int dirlen = slash ? (int)(slash - file) : 1;
        snprintf(def, sizeof def, "%.*s/cells.%s", dirlen, slash ? file : ".", cl_export_extension(fmt));
        out = def;
    }
    int rc = cl_export(&f, fmt, idx, n, out, &err);
    if (rc) cli_report(&err);
    else {
        size_t first = f.count[idx[0]], last = f.count[idx[n - 1]];
        printf("exported %zu frame%s of %s (%zu to %zu cells, t = %.4g to %.4g h) as %s: %s\n", n, n == 1 ? "" : "s", file, first, last, f.time[idx[0]],
               f.time[idx[n - 1]], fmtname, out);
    }
    free(idx);
    cl_frames_free(&f);
    return rc ? 1 : 0;
}
