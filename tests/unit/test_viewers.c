/* The viewers' geometry: the orientation quaternion takes z-hat to the axis
 * (LAMMPS' and OVITO's body frame), S = cos 2 alpha against the scene's basis,
 * the in-plane virial pressure of an isotropic compression, frame selections. */
#include "view/export.h"
#include "view/render.h"
#include "t.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* v' = q v q* for q = (w, x, y, z) */
static void rotate(const double q[4], const double v[3], double out[3])
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    double m[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                      {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                      {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
    for (int a = 0; a < 3; a++) out[a] = m[a][0] * v[0] + m[a][1] * v[1] + m[a][2] * v[2];
}

int main(void)
{
    const double zhat[3] = {0, 0, 1};
    srand(7);
    for (int k = 0; k < 1000; k++) {
        double u[3], n = 0;
        for (int d = 0; d < 3; d++) {
            u[d] = 2.0 * rand() / RAND_MAX - 1;
            n += u[d] * u[d];
        }
        if (k == 0) {
            u[0] = 0;
            u[1] = 0;
            u[2] = -1;
            n = 1;
        } /* the antipode: half a turn */
        if (k == 1) {
            u[0] = 0;
            u[1] = 0;
            u[2] = 1;
            n = 1;
        }
        n = sqrt(n);
        for (int d = 0; d < 3; d++) u[d] /= n;
        double q[4], r[3];
        cl_axis_quaternion(u, q);
        rotate(q, zhat, r);
        CHECK_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-12,
                   "unit quaternion");
        CHECK(fabs(r[0] - u[0]) < 1e-9 && fabs(r[1] - u[1]) < 1e-9 && fabs(r[2] - u[2]) < 1e-9,
              "q takes z-hat to u (%d): %g %g %g vs %g %g %g", k, r[0], r[1], r[2], u[0], u[1],
              u[2]);
    }

    /* S on a sphere: a cell along theta-hat has S = 1, along phi-hat -1, at 45 degrees 0 */
    double centre[3] = {0, 0, 0}, e[3];
    double th = 1.1, ph = 0.7, R = 14;
    double x[3] = {R * sin(th) * cos(ph), R * sin(th) * sin(ph), R * cos(th)};
    double that[3] = {cos(th) * cos(ph), cos(th) * sin(ph), -sin(th)},
           phat[3] = {-sin(ph), cos(ph), 0};
    cl_reference_direction(CL_FRAMES_SPHERE, x, centre, e);
    CHECK_NEAR(e[0] * that[0] + e[1] * that[1] + e[2] * that[2], 1.0, 1e-12,
               "theta-hat on the sphere");
    CHECK_NEAR(cl_order_S(that, e), 1.0, 1e-12, "S along theta-hat");
    CHECK_NEAR(cl_order_S(phat, e), -1.0, 1e-12, "S along phi-hat");
    double diag[3] = {(that[0] + phat[0]) / sqrt(2), (that[1] + phat[1]) / sqrt(2),
                      (that[2] + phat[2]) / sqrt(2)};
    CHECK_NEAR(cl_order_S(diag, e), 0.0, 1e-12, "S at 45 degrees");
    double pole[3] = {0, 0, R};
    cl_reference_direction(CL_FRAMES_SPHERE, pole, centre, e);
    CHECK(e[0] == 1 && e[1] == 0 && e[2] == 0,
          "theta-hat at the north pole is its limit along phi = 0 (x-hat)");
    double flat[3] = {3, 4, 0}, c2[3] = {0, 0, 0}, rad[3] = {0.6, 0.8, 0}, tan_[3] = {-0.8, 0.6, 0};
    cl_reference_direction(CL_FRAMES_PLANE, flat, c2, e);
    CHECK_NEAR(cl_order_S(rad, e), 1.0, 1e-12, "radial cell on a free colony");
    CHECK_NEAR(cl_order_S(tan_, e), -1.0, 1e-12, "tangential cell on a free colony");
    cl_reference_direction(CL_FRAMES_CHANNEL, flat, c2, e);
    CHECK_NEAR(cl_order_S(rad, e), 2 * 0.36 - 1, 1e-12, "channel: against x-hat");

    /* pressure: W = -p a (I - n n) in the tangent plane gives p back, whatever the normal part */
    double l = 3, d0 = 1, a = l * d0 + M_PI * d0 * d0 / 4, p = 250.0,
           nrm[3] = {x[0] / R, x[1] / R, x[2] / R}, W[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            W[3 * i + j] = -p * a * ((i == j) - nrm[i] * nrm[j]) + 77.0 * nrm[i] * nrm[j];
    CHECK_NEAR(cl_cell_pressure(W, x, CL_FRAMES_SPHERE, l, d0), p, 1e-9,
               "isotropic in-plane compression");
    double Wf[9] = {-p * a, 0, 0, 0, -p * a, 0, 0, 0, 5};
    CHECK_NEAR(cl_cell_pressure(Wf, flat, CL_FRAMES_PLANE, l, d0), p, 1e-9, "flat: the xy part");

    /* selections */
    cl_frames f = {.path = "x.h5", .nframes = 10};
    cl_error err;
    size_t *idx, n;
    CHECK(cl_frames_select(&f, "all", &idx, &n, &err) == 0 && n == 10 && idx[9] == 9, "all");
    free(idx);
    CHECK(cl_frames_select(&f, "-1,first,2:8:3", &idx, &n, &err) == 0 && n == 4 && idx[0] == 9 &&
              idx[1] == 0 && idx[2] == 2 && idx[3] == 5,
          "list");
    free(idx);
    CHECK(cl_frames_select(&f, "::4", &idx, &n, &err) == 0 && n == 3 && idx[2] == 8, "stride");
    free(idx);
    CHECK(cl_frames_select(&f, "-3:", &idx, &n, &err) == 0 && n == 3 && idx[0] == 7,
          "from the end");
    free(idx);
    CHECK(cl_frames_select(&f, "10", &idx, &n, &err) < 0 && idx == NULL,
          "frame 10 of 10 does not exist");
    CHECK(cl_frames_select(&f, "-11", &idx, &n, &err) < 0, "-11 of 10 does not exist");
    CHECK(cl_frames_select(&f, "3:1", &idx, &n, &err) < 0, "an empty range selects nothing");
    CHECK(cl_frames_select(&f, "1:2:0", &idx, &n, &err) < 0 &&
              cl_frames_select(&f, "a", &idx, &n, &err) < 0,
          "bad syntax");
    CHECK(cl_frames_select(&f, "3::9223372036854775807", &idx, &n, &err) == 0 && n == 1 &&
              idx[0] == 3,
          "a step past LONG_MAX - 3: one frame");
    free(idx);
    CHECK(cl_frames_select(&f, "3:99999999999999999999", &idx, &n, &err) < 0 &&
              cl_frames_select(&f, "-99999999999999999999", &idx, &n, &err) < 0,
          "a number beyond long is bad syntax, not LONG_MAX");

    /* LAMMPS dump of a channel: y is periodic (pp) and its bounds are the period [-L_y/2, L_y/2),
     * not the cells' extent */
    {
        cl_frames ch = {.path = "ch.h5",
                        .nframes = 1,
                        .geometry = CL_FRAMES_CHANNEL,
                        .diameter = 1,
                        .channel_width = 30,
                        .channel_outlet = 40};
        double cx[3] = {2, 14.9, 0}, cu[3] = {0, 1, 0}, cl_[1] = {3}, cg[1] = {3}, cb[1] = {0};
        int64_t cid[1] = {1}, cpar[1] = {0};
        cl_frame_cells cc = {
            .n = 1, .x = cx, .u = cu, .l = cl_, .g = cg, .birth = cb, .id = cid, .parent = cpar};
        FILE *t = tmpfile();
        CHECK(t && cl_write_lammps_frame(t, &ch, &cc, 0) == 0, "lammps frame written");
        char buf[4096] = "";
        if (t) {
            rewind(t);
            buf[fread(buf, 1, sizeof buf - 1, t)] = 0;
            fclose(t);
        }
        CHECK(strstr(buf, "ITEM: BOX BOUNDS ff pp ff\n") && strstr(buf, "\n-15 15\n"),
              "channel: periodic y bounds are the period: %s", buf);
    }
    return T_DONE();
}
