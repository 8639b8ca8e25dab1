/* Division without noise: from one cell on the plane, daughters born on
 * their mother's axis keep the colony an exact line (every y and u_y stays
 * 0, the mirror symmetry nothing breaks); with division.tilt the line
 * buckles into a two-dimensional colony. A tilt turns daughters' axes by
 * at most the tilt and keeps them unit vectors, on the plane and on a
 * sphere (in the tangent plane). */
#include "helpers.h"
#include <math.h>

static const char *flat =
    "seed: 4\nsurface: {kind: plane}\n"
    "effects: {growth: {rate: 20 um/h}, division: {length: 4 um%s}, contact: {}}\n"
    "integrator: {dt: 0.036 s}\ninitial: {kind: single, angle: 0 deg}\nstop: {steps: 1}\n";

/* The colony's extent across the first cell's axis, and the largest |u_y|. */
static void spread(const cl_sim *s, double *ymax, double *uymax)
{
    *ymax = *uymax = 0;
    for (size_t i = 0; i < s->c.n; i++) {
        *ymax = fmax(*ymax, fabs(s->c.x[3 * i + 1]));
        *uymax = fmax(*uymax, fabs(s->c.u[3 * i + 1]));
    }
}

static void grow_flat(const char *tilt, size_t cells, double *ymax, double *uymax, size_t *n)
{
    char yaml[1024];
    snprintf(yaml, sizeof yaml, flat, tilt);
    cl_scene sc;
    cl_sim s;
    *n = 0;
    if (make_sim(&s, &sc, yaml) != 0) {
        CHECK(0, "scene with tilt '%s'", tilt);
        return;
    }
    while (s.c.n < cells && run_steps(&s, 100) == 0) {}
    spread(&s, ymax, uymax);
    *n = s.c.n;
    cl_sim_free(&s);
    cl_scene_free(&sc);
}

/* Every daughter's axis within tilt of her mother's (on a sphere: in the
 * tangent plane, turned about the normal), and of unit length. */
static void tilt_bounds(const char *yaml, double tilt, const char *what)
{
    cl_scene sc;
    cl_sim s;
    if (make_sim(&s, &sc, yaml) != 0) {
        CHECK(0, "%s: scene", what);
        return;
    }
    double worst = 0, norm_err = 0;
    long births = 0;
    cl_cell_divide(&s, 0);
    for (int k = 0; k < 40 && s.c.n < 200; k++) {
        size_t n = s.c.n;
        for (size_t i = 0; i < n; i++) {
            double u0[3] = {s.c.u[3 * i], s.c.u[3 * i + 1], s.c.u[3 * i + 2]};
            cl_cell_divide(&s, i);
            for (size_t j = 0; j < 2; j++) {
                const double *u = s.c.u + 3 * (j ? s.c.n - 1 : i);
                double cosang =
                    fmin(1.0, fabs(u[0] * u0[0] + u[1] * u0[1] + u[2] * u0[2]) / cl_norm(u));
                worst = fmax(worst, acos(cosang));
                norm_err = fmax(norm_err, fabs(cl_norm(u) - 1.0));
                births++;
            }
        }
    }
    CHECK(births > 100, "%s: %ld daughters", what, births);
    CHECK(worst <= tilt * (1 + 1e-9) + 1e-12, "%s: largest turn %.4g rad within the tilt %.4g rad",
          what, worst, tilt);
    CHECK(worst > 0.5 * tilt, "%s: turns reach near the tilt (%.4g of %.4g rad)", what, worst,
          tilt);
    CHECK(norm_err < 1e-14, "%s: axes stay unit vectors (%.2g)", what, norm_err);
    cl_sim_free(&s);
    cl_scene_free(&sc);
}

int main(void)
{
    double ymax, uymax;
    size_t n;
    grow_flat("", 40, &ymax, &uymax, &n);
    CHECK(n >= 40, "no tilt: grew to %zu cells", n);
    CHECK(ymax == 0.0 && uymax == 0.0,
          "no tilt, no noise: an exact line (|y| <= %g um, |u_y| <= %g)", ymax, uymax);
    grow_flat(", tilt: 2 deg", 40, &ymax, &uymax, &n);
    CHECK(n >= 40, "tilt: grew to %zu cells", n);
    CHECK(ymax > 2.0 && uymax > 0.1,
          "tilt 2 deg: the line buckles (|y| up to %g um, |u_y| up to %g)", ymax, uymax);
    printf("from one cell to %zu cells without noise, tilt 2 deg: |y| up to %.2f um, |u_y| up to "
           "%.2f\n",
           n, ymax, uymax);

    char yaml[1024];
    snprintf(yaml, sizeof yaml, flat, ", tilt: 5 deg");
    tilt_bounds(yaml, 5 * M_PI / 180, "plane, tilt 5 deg");
    tilt_bounds("seed: 2\nsurface: {kind: sphere, radius: 14 um}\n"
                "effects: {growth: {}, division: {length: 4 um, tilt: 10 deg}, contact: {}}\n"
                "initial: {kind: single}\nstop: {steps: 1}\n",
                10 * M_PI / 180, "sphere, tilt 10 deg");
    return T_DONE();
}
