/* wall: a rigid circular wall of radius R_w centred at the origin (flat
 * scenes, for inward growth). Each cap whose sphere crosses the wall feels a
 * Hertz force toward the centre, with overlap h = |p| + d0/2 - R_w for the
 * cap centre p, applied at the cap's contact point on the wall. */
#include "effects.h"
#include "../core/hertz.h"
#include "../core/vec3.h"
#include <math.h>
#include <stdlib.h>

typedef struct {
    double radius, stiffness;
} wall_ctx;

static inline void wall_kernel(const wall_ctx *k, cl_sim *s, const int virial)
{
    cl_cells *c = &s->c;
    const double d0 = s->d0, Rw = k->radius, inv_drag = 1.0 / s->drag;
    const int watching = s->watch_due;
    double *rates = cl_sim_contact_rates(s);
    if (watching && !rates) {
        s->failed_alloc = 1;
        return;
    }
    for (size_t i = 0; i < c->n; i++) {
        const double *x = c->x + 3 * i, *u = c->u + 3 * i;
        double h2 = 0.5 * c->l[i];
        for (int end = -1; end <= 1; end += 2) {
            double p[3];
            cl_axpy(x, end * h2, u, p);
            double rp = sqrt(p[0] * p[0] + p[1] * p[1]);
            double h = rp + 0.5 * d0 - Rw;
            if (!(h > 0.0) || rp == 0.0) continue;
            double mag = cl_hertz_magnitude(h, d0, k->stiffness);
            double nh[3] = {p[0] / rp, p[1] / rp, 0.0};
            double f[3] = {-mag * nh[0], -mag * nh[1], 0.0};
            double cpt[3], r[3], tq[3];
            cl_axpy(p, 0.5 * d0, nh, cpt);
            cl_sub(cpt, x, r);
            cl_cross(r, f, tq);
            for (int d = 0; d < 3; d++) {
                c->f[3 * i + d] += f[d];
                c->t[3 * i + d] += tq[d];
            }
            if (cl_sim_linearising(s)) {
                double N[3] = {-nh[0], -nh[1], 0.0};
                cl_sim_record_contact(s, (uint32_t)i, CL_JAC_WALL, 1.5 * mag / h, N, r, NULL);
            }
            if (watching) { /* the cap's relaxation rate against a rigid wall (contact.c) */
                double l = c->l[i], m = (1.0 + 12.0 * cl_norm2(tq) / (mag * mag * l * l)) / l;
                double rate = 1.5 * mag / h * m * inv_drag;
                rates[i] += rate;
                if (rate > s->watch.pair_rate) {
                    s->watch.pair_rate = rate;
                    s->watch.pair_overlap = h;
                    s->watch.pair_i = c->id[i];
                    s->watch.pair_j = 0;
                }
                if (h > s->watch.wall_overlap) {
                    s->watch.wall_overlap = h;
                    s->watch.wall_i = c->id[i];
                }
            }
            if (virial) {
                double *W = s->virial + 9 * i;
                for (int a = 0; a < 3; a++)
                    for (int b = 0; b < 3; b++) W[3 * a + b] += r[a] * f[b];
            }
        }
    }
}

static void wall_force(void *ctx, cl_sim *s) { wall_kernel(ctx, s, 0); }
static void wall_force_virial(void *ctx, cl_sim *s) { wall_kernel(ctx, s, 1); }

static int wall_init(cl_sim *s, void **ctx, cl_stage_fn stage[CL_NSTAGES], cl_error *err)
{
    wall_ctx *k = malloc(sizeof *k);
    if (!k) return cl_fail(err, CL_ENOMEM, "out of memory");
    k->radius = s->scene->wall.radius;
    k->stiffness = s->scene->wall.stiffness;
    stage[CL_STAGE_FORCE] = s->want_virial ? wall_force_virial : wall_force;
    *ctx = k;
    return 0;
}

static void wall_fini(void *ctx) { free(ctx); }

const cl_effect_ops cl_effect_wall = {
    .version = CL_EFFECT_API_VERSION,
    .name = "wall",
    .init = wall_init,
    .stage = {[CL_STAGE_FORCE] = wall_force},
    .fini = wall_fini,
};

/* The initial cells' distance from the centre: a ring's or a region's
 * radius, else each cell's own. Returns the first at or beyond the wall, or
 * -1 when all are inside. */
static double first_outside(const cl_scene *sc)
{
    const int list = sc->initial.kind == CL_INIT_LIST;
    const int spread = sc->initial.kind == CL_INIT_RING || sc->initial.kind == CL_INIT_RANDOM;
    int n = list ? sc->initial.ncells : 1;
    for (int i = 0; i < n; i++) {
        const double *x = list ? sc->initial.cells[i].x : sc->initial.position;
        double reach = spread ? sc->initial.radius : hypot(x[0], x[1]);
        if (reach >= sc->wall.radius) return reach;
    }
    return -1.0;
}

static int wall_check(cl_scene *sc, const cl_scene_check *c)
{
    if (sc->surface.kind == CL_SURFACE_SPHERE)
        return cl_check_fail(c, "effects.wall",
                             "a circular wall needs surface.kind: plane, not sphere");
    if (sc->channel.on)
        return cl_check_fail(c, "effects.wall",
                             "a circular wall cannot be combined with a channel (choose "
                             "effects.channel or effects.wall)");
    double reach = first_outside(sc);
    if (reach >= 0.0) {
        int kind = sc->initial.kind;
        const char *at = kind == CL_INIT_LIST
                             ? "initial.cells"
                             : (kind == CL_INIT_SINGLE ? "initial.position" : "initial.radius");
        return cl_check_fail(
            c, at, "initial cells at %g um from the centre lie outside the wall of radius %g um",
            reach, sc->wall.radius);
    }
    /* the wall is as stiff as the cells unless told otherwise */
    if (sc->contact.on && !cl_check_given(c, "effects.wall.stiffness"))
        sc->wall.stiffness = sc->contact.stiffness;
    return 0;
}

static const cl_key wall_keys[] = {
    {"radius", CL_K_QTY, CL_DIM_LENGTH, CL_POS, NULL, NULL, CL_SCENE_OFF(wall.radius), 0, NULL, 1,
     "radius R_w of the circular wall"},
    {"stiffness", CL_K_QTY, CL_DIM_PRESSURE, CL_POS, NULL, NULL, CL_SCENE_OFF(wall.stiffness), 0,
     "4 MPa", 0, "Hertz modulus of the wall contact"},
    {NULL}};

CL_EFFECT_SCENE(wall, "rigid circular wall (inward growth)", wall_keys, wall_check);
