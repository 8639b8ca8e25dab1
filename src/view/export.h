/* export.h: a result's particle frames in the formats other tools read.
 *   xdmf:   an XDMF 2 sidecar (ParaView, VisIt) over the result's own
 *           datasets: HDF5 hyperslabs of each frame's leading rows, no copy;
 *           one temporal collection, a Polyvertex grid per frame.
 *   xyz:    extended XYZ (OVITO, ASE, VMD; MDAnalysis reads name and x y z).
 *   lammps: a LAMMPS text dump with an orientation quaternion and shape
 *           (OVITO, VMD, MDAnalysis' DumpReader).
 * Files are written under a temporary name and renamed into place when all
 * are complete: an error leaves nothing behind. */
#ifndef CL_EXPORT_H
#define CL_EXPORT_H
#include "../results/result_frames.h"
#include <stdio.h>

typedef enum { CL_EXPORT_XDMF, CL_EXPORT_XYZ, CL_EXPORT_LAMMPS } cl_export_format;

/* "xdmf", "xyz" or "lammps"; -1 otherwise. */
int cl_export_format_parse(const char *name, cl_export_format *fmt);
const char *cl_export_extension(cl_export_format fmt);
/* Writes frames sel[0..nsel) of f to out; for xyz and lammps an out with one
 * printf-style %d conversion (such as cells-%04d.xyz) writes one file per
 * frame, named by frame index. */
int cl_export(const cl_frames *f, cl_export_format fmt, const size_t *sel, size_t nsel,
              const char *out, cl_error *err);

/* The writers behind it (one file per format). h5ref: the result file as the
 * XDMF file names it (relative to the XDMF file's folder, or absolute). */
int cl_write_xdmf(FILE *out, const cl_frames *f, const char *h5ref, const size_t *sel, size_t nsel);
int cl_write_xyz_frame(FILE *out, const cl_frames *f, const cl_frame_cells *c, size_t k);
int cl_write_lammps_frame(FILE *out, const cl_frames *f, const cl_frame_cells *c, size_t k);
/* The unit quaternion (w, x, y, z) of the rotation taking z-hat to the unit
 * axis u: the body frame of LAMMPS and OVITO's cylinders and spherocylinders. */
void cl_axis_quaternion(const double u[3], double q[4]);
#endif
