/* Extended XYZ: per frame the row count, a comment line with the columns
 * (Properties=...) and the frame's time and step, then one line per cell.
 * A padded frame's rows past its cells are dummy cells: species X (ASE's
 * dummy atom, number 0) at z = CL_EXPORT_DUMMY_Z, length and diameter 0, id
 * and parent -1; its comment line says cells=N. A frame's defects: one
 * line each, species X, with its charge, kind, comet direction (0 0 0 where
 * it has none: readers take no NaN), S and members. */
#include "export.h"
#include <math.h>
#include <stdio.h>

static void header(FILE *o, const cl_frames *f, const cl_frame_cells *c, size_t k, size_t rows)
{
    fprintf(o, "%zu\n", rows);
    fprintf(o,
            "Properties=species:S:1:pos:R:3:axis:R:3:orientation:R:4:length:R:1:diameter:R:1:"
            "growth_rate:R:1:birth_time:R:1:id:I:1:parent:I:1%s ",
            c->v ? ":velo:R:3" : "");
    fprintf(o, "Time=%.17g Step=%lld Frame=%zu pbc=\"F F F\" units=\"um h\"", c->time, c->step, k);
    if (f->geometry == CL_FRAMES_SPHERE) fprintf(o, " sphere_radius=%.10g", f->radius);
    if (rows > c->n) fprintf(o, " cells=%zu", c->n);
    fprintf(o, "\n");
}

static void cell_line(FILE *o, const cl_frames *f, const cl_frame_cells *c, size_t i)
{
    const double *x = c->x + 3 * i, *u = c->u + 3 * i;
    double q[4];
    cl_axis_quaternion(u, q);
    /* orientation in OVITO's order (x, y, z, w) */
    fprintf(o,
            "C %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g "
            "%.10g %lld %lld",
            x[0], x[1], x[2], u[0], u[1], u[2], q[1], q[2], q[3], q[0], c->l[i], f->diameter,
            c->g[i], c->birth[i], (long long)c->id[i], (long long)c->parent[i]);
    if (c->v) fprintf(o, " %.10g %.10g %.10g", c->v[3 * i], c->v[3 * i + 1], c->v[3 * i + 2]);
    fprintf(o, "\n");
}

static void dummy_line(FILE *o, const cl_frame_cells *c)
{
    fprintf(o, "X 0 0 %.10g 0 0 1 0 0 0 1 0 0 0 0 -1 -1%s\n", CL_EXPORT_DUMMY_Z,
            c->v ? " 0 0 0" : "");
}

int cl_write_xyz_frame_padded(FILE *o, const cl_frames *f, const cl_frame_cells *c, size_t k,
                              size_t rows)
{
    if (rows < c->n) rows = c->n;
    header(o, f, c, k, rows);
    for (size_t i = 0; i < c->n; i++) cell_line(o, f, c, i);
    for (size_t i = c->n; i < rows; i++) dummy_line(o, c);
    return ferror(o) ? -1 : 0;
}

int cl_write_xyz_frame(FILE *o, const cl_frames *f, const cl_frame_cells *c, size_t k)
{
    return cl_write_xyz_frame_padded(o, f, c, k, c->n);
}

int cl_write_xyz_defects(FILE *o, const cl_frames *f, const cl_frame_defects *d, size_t k)
{
    fprintf(o, "%zu\n", d->n);
    fprintf(o, "Properties=species:S:1:pos:R:3:charge:R:1:kind:I:1:orientation:R:3:S:R:1:"
               "members:I:1 ");
    fprintf(o, "Time=%.17g Step=%lld Frame=%zu Analysed=%d pbc=\"F F F\" units=\"um h\"",
            f->time[k], f->step[k], k, d->frame);
    if (f->geometry == CL_FRAMES_SPHERE) fprintf(o, " sphere_radius=%.10g", f->radius);
    fprintf(o, "\n");
    for (size_t i = 0; i < d->n; i++) {
        const double *x = d->x + 3 * i, *p = d->p + 3 * i;
        int has = isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]);
        fprintf(o, "X %.10g %.10g %.10g %g %lld %.10g %.10g %.10g %.10g %lld\n", x[0], x[1], x[2],
                d->q[i], (long long)d->kind[i], has ? p[0] : 0.0, has ? p[1] : 0.0,
                has ? p[2] : 0.0, d->S[i], (long long)d->members[i]);
    }
    return ferror(o) ? -1 : 0;
}
