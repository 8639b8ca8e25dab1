/* noise: a random force at each cell's centre, in its tangent plane.
 *   per_step (the paper's): every step, a random direction and a magnitude
 *     uniform in [0, eta0]; its effect on motion grows with the step count,
 *     so results depend on dt.
 *   white (dt-consistent): a Gaussian force of variance
 *     eta0^2 * dt_ref / (6 dt) per tangent component, so the displacement
 *     variance over a fixed time does not depend on dt; at dt = dt_ref its
 *     mean square equals the per-step form's (eta0^2 / 3).
 * Directions are taken in the basis (u, n x u) of the cell's own axis,
 * which is defined everywhere, poles included. Draws are keyed by
 * (seed, cell id, draw): the attempt, which is the step at a fixed dt (both
 * stages of a Heun step see the same force); the white form's variance
 * follows the step the integrator is taking. */
#include "../core/threads.h"
#include "effects.h"
#include "../core/fastmath.h"
#include "../core/lanes.h"
#include "../core/rng.h"
#include "../core/vec3.h"
#include <stdlib.h>

typedef struct {
    double amplitude, reference_dt, sigma, sigma_dt;
    uint64_t seed;
} noise_ctx;

/* Cells are drawn for in blocks: first every draw of a block (Philox and the
 * direction's sine and cosine, a loop free of branches that the compiler
 * vectorises), then each cell's force. */
#define NOISE_BLOCK 64

/* The draws of cells [lo, lo + m): the uniform u0 that sets the magnitude
 * and the direction's sine and cosine. */
CL_VECTOR_CLONES static void noise_draws(uint64_t seed, uint64_t draw, const uint64_t *restrict id,
                                         size_t m, double *restrict u0, double *restrict sn,
                                         double *restrict cs)
{
    for (size_t q = 0; q < m; q++) {
        cl_rng4 r = cl_philox_inline(seed, id[q], draw, CL_RNG_NOISE);
        u0[q] = cl_u01(r.v[0]);
        cl_sincos_turn(cl_u01(r.v[1]) - 0x1p-32, sn + q, cs + q);
    }
}

/* One cell's force from its magnitude and direction: along a cos + p sin,
 * p = n x u, n the surface's normal. */
static inline void noise_force(double mag, double sn, double cs, const double *x, const double *u,
                               double *f, const int sphere)
{
    double a = mag * cs, b = mag * sn;
    double n[3] = {0.0, 0.0, 1.0}, p[3];
    if (sphere) {
        cl_copy(x, n);
        cl_scale(1.0 / cl_norm(n), n);
    }
    cl_cross(n, u, p);
    for (int d = 0; d < 3; d++) f[d] += a * u[d] + b * p[d];
}

/* noise_force for cells [0, m) (arrays from their first cell), CL_LANES at
 * a time (core/lanes.h), with its operations. */
CL_VECTOR_CLONES static void noise_forces(const double *restrict mag, const double *restrict sn,
                                          const double *restrict cs, const double *restrict x,
                                          const double *restrict u, double *restrict f, size_t m,
                                          int sphere)
{
    size_t q = 0;
    for (; q + CL_LANES <= m; q += CL_LANES) {
        const cl_lane M = cl_lane_load(mag + q), A = M * cl_lane_load(cs + q),
                      B = M * cl_lane_load(sn + q);
        cl_lane U[3], F[3], N[3], P[3];
        cl_lane_load3(u + 3 * q, U);
        cl_lane_load3(f + 3 * q, F);
        if (sphere) {
            cl_lane_load3(x + 3 * q, N);
            const cl_lane s = 1.0 / cl_lane_sqrt(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]);
            for (int d = 0; d < 3; d++) N[d] = N[d] * s;
        } else {
            N[0] = cl_lane_of(0.0);
            N[1] = cl_lane_of(0.0);
            N[2] = cl_lane_of(1.0);
        }
        P[0] = N[1] * U[2] - N[2] * U[1];
        P[1] = N[2] * U[0] - N[0] * U[2];
        P[2] = N[0] * U[1] - N[1] * U[0];
        for (int d = 0; d < 3; d++) F[d] = F[d] + (A * U[d] + B * P[d]);
        cl_lane_store3(f + 3 * q, F);
    }
    for (; q < m; q++) {
        if (sphere) noise_force(mag[q], sn[q], cs[q], x + 3 * q, u + 3 * q, f + 3 * q, 1);
        else noise_force(mag[q], sn[q], cs[q], x + 3 * q, u + 3 * q, f + 3 * q, 0);
    }
}

CL_FLAGS_INLINE void noise_block(const noise_ctx *k, cl_sim *s, size_t lo, size_t m,
                                 const int sphere, const int white)
{
    cl_cells *c = &s->c;
    double u0[NOISE_BLOCK], sn[NOISE_BLOCK], cs[NOISE_BLOCK], mag[NOISE_BLOCK];
    noise_draws(k->seed, s->draw, c->id + lo, m, u0, sn, cs);
    for (size_t q = 0; q < m; q++)
        mag[q] = white ? k->sigma * sqrt(-2.0 * log(u0[q])) : k->amplitude * u0[q];
    noise_forces(mag, sn, cs, c->x + 3 * lo, c->u + 3 * lo, c->f + 3 * lo, m, sphere);
}

/* One form's blocks, compiled for it: called through a pointer from the
 * threads' loop, whose outlined body would otherwise take the flags at run
 * time. */
typedef void (*noise_block_fn)(const noise_ctx *k, cl_sim *s, size_t lo, size_t m);

static inline void noise_kernel(noise_ctx *k, cl_sim *s, noise_block_fn block, const int white)
{
    const size_t n = s->c.n, nblocks = (n + NOISE_BLOCK - 1) / NOISE_BLOCK;
    if (white && s->dt != k->sigma_dt) {
        k->sigma = k->amplitude * sqrt(k->reference_dt / (6.0 * s->dt));
        k->sigma_dt = s->dt;
    }
    const int nt = cl_threads_for(n);
    CL_FOR_CELLS(bk, nblocks, {
        size_t lo = bk * NOISE_BLOCK;
        block(k, s, lo, n - lo < NOISE_BLOCK ? n - lo : NOISE_BLOCK);
    });
}

#define NOISE_KERNEL(name, sphere, white)                                        \
    static void name##_block(const noise_ctx *k, cl_sim *s, size_t lo, size_t m) \
    {                                                                            \
        noise_block(k, s, lo, m, sphere, white);                                 \
    }                                                                            \
    static void name(void *ctx, cl_sim *s) { noise_kernel(ctx, s, name##_block, white); }
NOISE_KERNEL(noise_plane_step, 0, 0)
NOISE_KERNEL(noise_plane_white, 0, 1)
NOISE_KERNEL(noise_sphere_step, 1, 0)
NOISE_KERNEL(noise_sphere_white, 1, 1)

static int noise_init(cl_sim *s, void **ctx, cl_stage_fn stage[CL_NSTAGES], cl_error *err)
{
    static const cl_stage_fn kernels[2][2] = {{noise_plane_step, noise_plane_white},
                                              {noise_sphere_step, noise_sphere_white}};
    const cl_scene *sc = s->scene;
    noise_ctx *k = malloc(sizeof *k);
    if (!k) return cl_fail(err, CL_ENOMEM, "out of memory");
    k->amplitude = sc->noise.amplitude;
    k->reference_dt = sc->noise.reference_dt;
    k->sigma_dt = 0.0;
    k->sigma = 0.0;
    k->seed = sc->seed;
    stage[CL_STAGE_FORCE] =
        kernels[sc->surface.kind == CL_SURFACE_SPHERE][sc->noise.form == CL_NOISE_WHITE];
    *ctx = k;
    return 0;
}

static void noise_fini(void *ctx) { free(ctx); }

const cl_effect_ops cl_effect_noise = {
    .version = CL_EFFECT_API_VERSION,
    .name = "noise",
    .init = noise_init,
    .stage = {[CL_STAGE_FORCE] = noise_plane_step},
    .fini = noise_fini,
};

static const cl_key noise_keys[] = {
    {"form", CL_K_ENUM, 0, CL_NOLIM, "per_step|white", NULL, CL_SCENE_OFF(noise.form), 0,
     "per_step", 0, "per_step: the paper's (depends on dt); white: dt-consistent"},
    {"amplitude", CL_K_QTY, CL_DIM_FORCE, CL_NONNEG, NULL, NULL, CL_SCENE_OFF(noise.amplitude), 0,
     "1000 pN", 0, "eta0: the largest per-step noise force (not given in the paper)"},
    {"reference_dt", CL_K_QTY, CL_DIM_TIME, CL_POS, NULL, NULL, CL_SCENE_OFF(noise.reference_dt), 0,
     "0.072 s", 0, "white form: the step at which it matches the per-step form's mean square"},
    {NULL}};

CL_EFFECT_SCENE(noise, "random force at each cell's centre", noise_keys, NULL);
