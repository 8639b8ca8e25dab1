/* colony export: a result's particle frames for other tools (XDMF, extended
 * XYZ, LAMMPS dump); the options and the frame selection's text, the writing is
 * the view layer's (view/export.h). */
#include "commands.h"
#include "../view/export.h"
#include "../base/strbuf.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char EXPORT_ABOUT[] =
    "Writes a result's particle frames for other tools (docs/viewers.md):\n"
    "  xdmf    an XDMF sidecar over the result's own datasets (no copy): ParaView, VisIt\n"
    "  xyz     extended XYZ: OVITO, ASE, VMD, MDAnalysis\n"
    "  lammps  a LAMMPS dump with orientation quaternion and shape: OVITO, VMD, MDAnalysis\n"
    "SEL: all (default), first, last, an index (-1 is the last), a range A:B[:STEP] (B excluded),\n"
    "or a comma-separated list of these. --out defaults to RESULT's folder, cells.xmf / cells.xyz\n"
    "/ cells.lammpstrj; for xyz and lammps a name with one %d (cells-%04d.xyz) writes one file\n"
    "per frame (what MDAnalysis needs: it reads a fixed number of atoms per file). Nothing is\n"
    "written on error.";

/* RESULT's folder/cells.EXT (caller frees) */
static char *default_out(const char *file, cl_export_format fmt)
{
    const char *slash = strrchr(file, '/');
    int dirlen = slash ? (int)(slash - file) : 1;
    return cl_strdupf("%.*s/cells.%s", dirlen, slash ? file : ".", cl_export_extension(fmt));
}

static const char EXPORT_EXAMPLE[] =
    "colony export out/sphere/result.h5 --format xdmf\n"
    "colony export out/sphere/result.h5 --format xyz --frames -1 --out last.xyz";

int cmd_export(int argc, char **argv)
{
    const char *file = NULL, *fmtname = NULL, *sel = "all", *out = NULL;
    const cli_option opts[] = {
        {"format", 0, CLI_STRING, "xdmf|xyz|lammps", "what to write (required)", .str = &fmtname},
        {"frames", 0, CLI_STRING, "SEL", "which frames (default all)", .str = &sel},
        {"out", 0, CLI_PATH, "PATH", "where to write (default: RESULT's folder)", .str = &out},
        {0},
    };
    const cli_spec spec = {"colony export", "RESULT.h5",  1,           1, EXPORT_ABOUT,
                           EXPORT_EXAMPLE,  .opts = opts, .one = &file};
    int done = cli_parse(&spec, argc, argv, NULL, NULL);
    if (done != CLI_GO) return done;
    cl_export_format fmt;
    if (!fmtname) {
        fprintf(stderr, "colony export: missing --format (xdmf, xyz or lammps)\n");
        return 2;
    }
    if (cl_export_format_parse(fmtname, &fmt)) {
        fprintf(stderr, "colony export: unknown format '%s' (expected xdmf, xyz or lammps)\n",
                fmtname);
        return 2;
    }
    cl_error err;
    cl_error_clear(&err);
    cl_frames f;
    if (cl_frames_open(file, &f, &err)) {
        cli_report(&err);
        return 1;
    }
    size_t *idx, n;
    if (cl_frames_select(&f, sel, &idx, &n, &err)) {
        cli_report(&err);
        cl_frames_free(&f);
        return 1;
    }
    char *def = out ? NULL : default_out(file, fmt);
    if (!out && !def) {
        fprintf(stderr, "colony export: out of memory\n");
        free(idx);
        cl_frames_free(&f);
        return 1;
    }
    if (!out) out = def;
    int rc = cl_export(&f, fmt, idx, n, out, &err);
    if (rc) cli_report(&err);
    else {
        size_t first = f.count[idx[0]], last = f.count[idx[n - 1]];
        printf("exported %zu frame%s of %s (%zu to %zu cells, t = %.4g to %.4g h) as %s: %s\n", n,
               n == 1 ? "" : "s", file, first, last, f.time[idx[0]], f.time[idx[n - 1]], fmtname,
               out);
    }
    free(def);
    free(idx);
    cl_frames_free(&f);
    return rc ? 1 : 0;
}
