/* LAMMPS text dump: ITEM: TIMESTEP / NUMBER OF ATOMS / BOX BOUNDS / ATOMS
 * per frame (the step, not the time: MDAnalysis refuses other items), the box bounding the cells
 * (or the sphere). Columns: id, type, x y z, the orientation quaternion (quatw quati quatj quatk:
 * z-hat to the axis), shapex shapey shapez (LAMMPS' ellipsoid convention, full extents: d0, d0, l +
 * d0), and the backbone length, growth rate and mother's id. */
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

int cl_write_lammps_frame(FILE *o, const cl_frames *f, const cl_frame_cells *c, size_t k)
{
    (void)k;
    double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    if (f->geometry == CL_FRAMES_SPHERE && f->radius > 0) {
        for (int d = 0; d < 3; d++) {
            lo[d] = -f->radius - f->diameter;
            hi[d] = f->radius + f->diameter;
        }
    } else {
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
    fprintf(o, "ITEM: TIMESTEP\n%lld\nITEM: NUMBER OF ATOMS\n%zu\n", c->step, c->n);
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
    return ferror(o) ? -1 : 0;
}
