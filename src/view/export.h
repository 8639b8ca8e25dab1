/* export.h: a result's particle frames in the formats other tools read.
 *   vtk:    a ParaView Data collection (cells.pvd, VTK XML "Collection": one
 *           DataSet per frame, timestep its time in h) over one VTK XML
 *           PolyData file per frame (cells/frame-KKKK.vtp, ASCII): the cells as
 *           vertices with every per-cell field as point data. What ParaView's
 *           OpenDataFile opens with no reader named (the default format).
 *   xdmf:   an XDMF 2 sidecar (VisIt, ParaView's XDMF Reader) over the
 *           result's own datasets: HDF5 hyperslabs of each frame's leading
 *           rows, no copy; one temporal collection, a Polyvertex grid per frame.
 *   xyz:    extended XYZ (OVITO, ASE, VMD; MDAnalysis reads name and x y z).
 *   lammps: a LAMMPS text dump with an orientation quaternion and shape
 *           (OVITO, VMD, MDAnalysis' DumpReader).
 * xyz and lammps readers such as MDAnalysis take one cell count per file:
 * frames whose counts differ go to one file per frame (a %d in the name) or,
 * with pad, to one file padded with dummy cells; one plain file of differing
 * counts is refused. A frame selected twice is written once.
 * A result whose analysis named the defects observable also gets, for every
 * selected frame whose state was analysed (frame_defects.h), its merged
 * topological defects as a second set of points: with vtk a second
 * collection beside the first, NAME-defects.pvd over NAME-defects/frame-KKKK.vtp
 * (the defects as vertices; point data charge, kind, orientation, S,
 * members); with xyz one extended XYZ file per such frame that has any
 * defect (MDAnalysis reads no file of no atoms), STEM-defects-KKKK.xyz
 * (species X; charge, kind, orientation, S, members);
 * xdmf and lammps carry the cells only.
 * Files are written under a temporary name and renamed into place when all
 * are complete: an error leaves nothing behind. */
#ifndef CL_EXPORT_H
#define CL_EXPORT_H
#include "../results/result_frames.h"
#include "frame_defects.h"
#include <stdio.h>

typedef enum { CL_EXPORT_VTK, CL_EXPORT_XDMF, CL_EXPORT_XYZ, CL_EXPORT_LAMMPS } cl_export_format;

/* The dummy cells of a padded xyz or lammps frame sit at (0, 0, this) um, a
 * metre above any colony: species X (ASE's dummy atom), dump type 2. A
 * position selection (z < 1e5) drops them in readers whose names and types
 * are the first frame's (MDAnalysis). */
#define CL_EXPORT_DUMMY_Z 1e6

/* "vtk", "xdmf", "xyz" or "lammps"; -1 otherwise. */
int cl_export_format_parse(const char *name, cl_export_format *fmt);
const char *cl_export_extension(cl_export_format fmt);
/* Drops the repeats of a selection in place, keeping each frame where it is
 * first named; returns the new count. */
size_t cl_export_unique_frames(size_t *sel, size_t nsel);
/* The fewest and most cells among frames sel[0..nsel). */
void cl_export_count_range(const cl_frames *f, const size_t *sel, size_t nsel, size_t *lo,
                           size_t *hi);
/* Whether frames sel[0..nsel) do not all hold the same number of cells. */
int cl_export_counts_vary(const cl_frames *f, const size_t *sel, size_t nsel);
/* Where an export of RESULT goes when no --out is given (caller frees): RESULT's
 * folder, cells.EXT, or cells-%04d.EXT for xyz and lammps frames whose cell
 * counts vary (unless pad). */
char *cl_export_default_out(const char *result, cl_export_format fmt, const cl_frames *f,
                            const size_t *sel, size_t nsel, int pad);
/* What an export wrote besides the cells. */
typedef struct {
    int has_defects; /* the result has defect tables */
    size_t defect_frames; /* frames whose defects were written */
    char *defects; /* their .pvd, or the xyz files' name pattern (malloc'd; NULL: none) */
} cl_export_done;
void cl_export_done_free(cl_export_done *d);
/* Where the defects of an export to out go (caller frees): for vtk NAME.pvd ->
 * NAME-defects.pvd; for xyz out's folder and STEM-defects-%04d.xyz, STEM its
 * file name without the extension, without a %d conversion and the '-', '_'
 * or '.' before it ("defects-%04d.xyz" when nothing is left). */
char *cl_export_defects_name(const char *out, cl_export_format fmt);
/* Writes frames sel[0..nsel) of f to out; for xyz and lammps an out with one
 * printf-style %d conversion (such as cells-%04d.xyz) writes one file per
 * frame, named by frame index; pad (xyz and lammps, one file) fills every frame
 * up to the largest count with dummy cells. A vtk out ends in .pvd; its frames
 * go to the folder of the same name without .pvd. vtk and xyz also write the
 * defects (above). done (may be NULL) says what else was written. */
int cl_export(const cl_frames *f, cl_export_format fmt, const size_t *sel, size_t nsel,
              const char *out, int pad, cl_export_done *done, cl_error *err);

/* The files of one export, each written under a temporary name, all renamed
 * into place by cl_export_files_finish (or all removed on an error). */
typedef struct {
    size_t n, cap;
    char **names, **tmps;
} cl_export_files;
/* Opens name's temporary file for writing and records both names. */
FILE *cl_export_files_open(cl_export_files *b, const char *name, cl_error *err);
/* Closes o, an error naming the file if it or its writing (rc) failed. */
int cl_export_files_close(const cl_export_files *b, FILE *o, int rc, cl_error *err);
/* rc 0: renames every file into place in the order opened; otherwise (or when
 * a rename fails) removes the temporary files. Frees b; returns the outcome. */
int cl_export_files_finish(cl_export_files *b, int rc, cl_error *err);

/* The writers behind it (one file per format). h5ref: the result file as the
 * XDMF file names it (relative to the XDMF file's folder, or absolute). rows:
 * how many rows a padded xyz or lammps frame has (those past c->n are dummy
 * cells); the plain writers write c->n. */
int cl_write_xdmf(FILE *out, const cl_frames *f, const char *h5ref, const size_t *sel, size_t nsel);
int cl_write_xyz_frame(FILE *out, const cl_frames *f, const cl_frame_cells *c, size_t k);
int cl_write_lammps_frame(FILE *out, const cl_frames *f, const cl_frame_cells *c, size_t k);
int cl_write_xyz_frame_padded(FILE *out, const cl_frames *f, const cl_frame_cells *c, size_t k,
                              size_t rows);
int cl_write_lammps_frame_padded(FILE *out, const cl_frames *f, const cl_frame_cells *c, size_t k,
                                 size_t rows);
/* A frame's merged defects as extended XYZ (one block, species X). */
int cl_write_xyz_defects(FILE *out, const cl_frames *f, const cl_frame_defects *d, size_t k);
/* The cells' collection, and with ix (may be NULL) the defects' beside it. */
int cl_export_vtk(const cl_frames *f, const size_t *sel, size_t nsel, const char *pvd,
                  const cl_defect_index *ix, cl_export_done *done, cl_error *err);
/* The unit quaternion (w, x, y, z) of the rotation taking z-hat to the unit
 * axis u: the body frame of LAMMPS and OVITO's cylinders and spherocylinders. */
void cl_axis_quaternion(const double u[3], double q[4]);
#endif
