/* LAMMPS text dump: ITEM: TIMESTEP / NUMBER OF ATOMS / BOX BOUNDS / ATOMS
 * per frame (the step, not the time: MDAnalysis refuses other items), the box bounding the cells
 * (or the sphere). Columns: id, type, x y z, the orientation quaternion (quatw quati quatj quatk:
 * z-hat to the axis), shapex shapey shapez (LAMMPS' ellipsoid convention, full extents: d0, d0, l +
 * d0), and the backbone length, growth rate and mother's id. A padded frame's rows past its cells
 * are dummy cells of type 2 at z = CL_EXPORT_DUMMY_Z (the box's top raised
 * to hold them), shape and length 0, ids
 * after the frame's largest and parent -1. */
#include "export.h"
#include <math.h>
#include <stdio.h>

void cl_axis_quaternion(const double u[3], double q[4])
{
    /* half-way rotation: q = (1 + z.u, z x u), normalised */
    double w = 1.0 + u[2], x = -u[1], y = u[0], z = 0.0;
    double norm = sqrt(w * w + x * x + y * y + z * z);
    if (norm < 1e-12) {
        q[0] = 0;
        q[1] = 1;
        q[2] = 0;
        q[3] = 0;
        return;
    } /* u = -z: half a turn about x */
    q[0] = w / norm;
    q[1] = x / norm;
    q[2] = y / norm;
    q[3] = z / norm;
}

/* the box around the cells (or the sphere), with the periodic channel's period in y */
static void frame_box(const cl_frames *f, const cl_frame_cells *c, double lo[3], double hi[3])
{
    for (int d = 0; d < 3; d++) lo[d] = hi[d] = 0;
    if (f->geometry == CL_FRAMES_SPHERE && f->radius > 0) {
        for (int d = 0; d < 3; d++) {
            lo[d] = -f->radius - f->diameter;
            hi[d] = f->radius + f->diameter;
        }
        return;
    }
    for (size_t i = 0; i < c->n; i++)
        for (int d = 0; d < 3; d++) {
            double r = 0.5 * (c->l[i] + f->diameter), v = c->x[3 * i + d];
            if (i == 0 || v - r < lo[d]) lo[d] = v - r;
            if (i == 0 || v + r > hi[d]) hi[d] = v + r;
        }
    lo[2] = fmin(lo[2], -f->diameter);
    hi[2] = fmax(hi[2], f->diameter);
    /* the channel is periodic in y with period L_y, centres wrapped into [-L_y/2, L_y/2): the
     * periodic (pp) bounds are that period, not the cells' extent */
    if (f->geometry == CL_FRAMES_CHANNEL && f->channel_width > 0) {
        lo[1] = -0.5 * f->channel_width;
        hi[1] = 0.5 * f->channel_width;
    }
}

static long long largest_id(const cl_frame_cells *c)
{
    long long m = 0;
    for (size_t i = 0; i < c->n; i++)
        if (c->id[i] > m) m = (long long)c->id[i];
    return m;
}

int cl_write_lammps_frame_padded(FILE *o, const cl_frames *f, const cl_frame_cells *c, size_t k,
                                 size_t rows)
{
    (void)k;
    if (rows < c->n) rows = c->n;
    double lo[3], hi[3];
    frame_box(f, c, lo, hi);
    if (rows > c->n) hi[2] = fmax(hi[2], CL_EXPORT_DUMMY_Z + f->diameter);
    fprintf(o, "ITEM: TIMESTEP\n%lld\nITEM: NUMBER OF ATOMS\n%zu\n", c->step, rows);
    fprintf(o, "ITEM: BOX BOUNDS %s %s ff\n", "ff", f->geometry == CL_FRAMES_CHANNEL ? "pp" : "ff");
    for (int d = 0; d < 3; d++) fprintf(o, "%.10g %.10g\n", lo[d], hi[d]);
    fprintf(o, "ITEM: ATOMS id type x y z quatw quati quatj quatk shapex shapey shapez length "
               "growth_rate parent\n");
    for (size_t i = 0; i < c->n; i++) {
        double q[4];
        cl_axis_quaternion(c->u + 3 * i, q);
        fprintf(
            o,
            "%lld 1 %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g %lld\n",
            (long long)c->id[i], c->x[3 * i], c->x[3 * i + 1], c->x[3 * i + 2], q[0], q[1], q[2],
            q[3], f->diameter, f->diameter, c->l[i] + f->diameter, c->l[i], c->g[i],
            (long long)c->parent[i]);
    }
    long long next = largest_id(c) + 1;
    for (size_t i = c->n; i < rows; i++)
        fprintf(o, "%lld 2 0 0 %.10g 1 0 0 0 0 0 0 0 0 -1\n", next++, CL_EXPORT_DUMMY_Z);
    return ferror(o) ? -1 : 0;
}

int cl_write_lammps_frame(FILE *o, const cl_frames *f, const cl_frame_cells *c, size_t k)
{
    return cl_write_lammps_frame_padded(o, f, c, k, c->n);
}
