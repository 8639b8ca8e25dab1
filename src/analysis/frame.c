/* frame.c: one analysed frame (frame.h), computed on the calling thread from
 * a simulation it only reads. quantities.def gives each quantity's name,
 * unit and per-cell formula; this file adds the geometry: local bases, the
 * slices (a cell outside them counts in the nearest end one), the bulk region
 * and, on a sphere, the caps' area budgets. cl_frame_compute overwrites *f
 * without freeing it; out of memory it leaves f empty and returns CL_ENOMEM. */
#include "frame.h"
#include "density_rate.h"
#include "growth_rate.h"
#include "../core/surface.h"
#include "../core/vec3.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

cl_geometry cl_scene_geometry(const cl_scene *sc)
{
    if (sc->surface.kind == CL_SURFACE_SPHERE) return CL_GEOM_SPHERE;
    if (sc->wall.on) return CL_GEOM_INWARD;
    if (sc->channel.on) return CL_GEOM_CHANNEL;
    return CL_GEOM_UNCONFINED;
}

int cl_obs_has(unsigned obs, int q)
{
    static const unsigned by[CL_NQ] = {
#define CL_QUANTITY(id, sph, rad, chn, unit, sunit, obs, mean, aw, inspect, value, doc) obs,
#include "quantities.def"
#undef CL_QUANTITY
    };
    return q >= 0 && q < CL_NQ && (obs & by[q]) != 0;
}

const char *cl_frame_coord_name(int g)
{
    return g == CL_GEOM_SPHERE ? "theta" : (g == CL_GEOM_CHANNEL ? "x" : "r");
}

/* Each quantity's names: sphere, radial (free colony, inside a wall), channel. */
static const char *const Q_NAMES[3][CL_NQ] = {
#define CL_QUANTITY(id, sph, rad, chn, unit, sunit, obs, mean, aw, inspect, value, doc) sph,
    {
#include "quantities.def"
    },
#undef CL_QUANTITY
#define CL_QUANTITY(id, sph, rad, chn, unit, sunit, obs, mean, aw, inspect, value, doc) rad,
    {
#include "quantities.def"
    },
#undef CL_QUANTITY
#define CL_QUANTITY(id, sph, rad, chn, unit, sunit, obs, mean, aw, inspect, value, doc) chn,
    {
#include "quantities.def"
    },
#undef CL_QUANTITY
};
static const char *const Q_NAMES_AW[3][CL_NQ] = {
#define CL_QUANTITY(id, sph, rad, chn, unit, sunit, obs, mean, aw, inspect, value, doc) \
    aw ? sph "_aw" : "",
    {
#include "quantities.def"
    },
#undef CL_QUANTITY
#define CL_QUANTITY(id, sph, rad, chn, unit, sunit, obs, mean, aw, inspect, value, doc) \
    aw ? rad "_aw" : "",
    {
#include "quantities.def"
    },
#undef CL_QUANTITY
#define CL_QUANTITY(id, sph, rad, chn, unit, sunit, obs, mean, aw, inspect, value, doc) \
    aw ? chn "_aw" : "",
    {
#include "quantities.def"
    },
#undef CL_QUANTITY
};

static int names_row(int g) { return g == CL_GEOM_SPHERE ? 0 : (g == CL_GEOM_CHANNEL ? 2 : 1); }

const char *cl_frame_q_name(int g, int q)
{
    return q >= 0 && q < CL_NQ ? Q_NAMES[names_row(g)][q] : "?";
}

const char *cl_frame_q_name_aw(int g, int q)
{
    return q >= 0 && q < CL_NQ ? Q_NAMES_AW[names_row(g)][q] : "?";
}

int cl_q_area_weighted(int q)
{
    static const unsigned char aw[CL_NQ] = {
#define CL_QUANTITY(id, sph, rad, chn, unit, sunit, obs, mean, aw, inspect, value, doc) aw,
#include "quantities.def"
#undef CL_QUANTITY
    };
    return q >= 0 && q < CL_NQ && aw[q];
}

/* Whether the slices table has the quantity's per-cell mean. */
static int q_slice_mean(int q)
{
    static const unsigned char mean[CL_NQ] = {
#define CL_QUANTITY(id, sph, rad, chn, unit, sunit, obs, mean, aw, inspect, value, doc) mean,
#include "quantities.def"
#undef CL_QUANTITY
    };
    return mean[q];
}

const char *cl_frame_q_unit(int g, int q)
{
    static const char *const units[2][CL_NQ] = {
#define CL_QUANTITY(id, sph, rad, chn, unit, sunit, obs, mean, aw, inspect, value, doc) unit,
        {
#include "quantities.def"
        },
#undef CL_QUANTITY
#define CL_QUANTITY(id, sph, rad, chn, unit, sunit, obs, mean, aw, inspect, value, doc) sunit,
        {
#include "quantities.def"
        },
#undef CL_QUANTITY
    };
    return q >= 0 && q < CL_NQ ? units[g == CL_GEOM_SPHERE][q] : "";
}

const char *cl_frame_q_doc(int q)
{
    static const char *const docs[CL_NQ] = {
#define CL_QUANTITY(id, sph, rad, chn, unit, sunit, obs, mean, aw, inspect, value, doc) doc,
#include "quantities.def"
#undef CL_QUANTITY
    };
    return q >= 0 && q < CL_NQ ? docs[q] : "";
}

/* Place of rho_local among `colony inspect`'s per-cell-mean columns. */
#define INSPECT_RHO_LOCAL 3

int cl_frame_inspect_columns(int g, const char **names, int max)
{
    static const int place[CL_NQ] = {
#define CL_QUANTITY(id, sph, rad, chn, unit, sunit, obs, mean, aw, inspect, value, doc) inspect,
#include "quantities.def"
#undef CL_QUANTITY
    };
    int n = 0;
#define ADD(s)                       \
    do {                             \
        if (n < max) names[n] = (s); \
        n++;                         \
    } while (0)
    ADD(cl_frame_coord_name(g));
    ADD("n");
    for (int p = 1; p <= CL_NQ + 1; p++) {
        if (p == INSPECT_RHO_LOCAL) ADD("rho_local");
        for (int q = 0; q < CL_NQ; q++)
            if (place[q] == p) ADD(cl_frame_q_name(g, q));
    }
    for (int q = 0; q < CL_NQ; q++)
        if (place[q] && cl_q_area_weighted(q)) ADD(cl_frame_q_name_aw(g, q));
    if (g == CL_GEOM_SPHERE) ADD("rho_rate_cap");
#undef ADD
    return n;
}

/* The local basis of a cell; n is the surface normal. */
static void local_basis(int geom, const double x[3], const double centre[3], double e1[3],
                        double e2[3], double n[3])
{
    n[0] = 0;
    n[1] = 0;
    n[2] = 1;
    if (geom == CL_GEOM_SPHERE) {
        cl_sphere_basis(x, e1, e2);
        cl_copy(x, n);
        cl_scale(1.0 / cl_norm(n), n);
        return;
    }
    if (geom == CL_GEOM_CHANNEL) {
        e1[0] = 1;
        e1[1] = 0;
        e1[2] = 0;
        e2[0] = 0;
        e2[1] = 1;
        e2[2] = 0;
        return;
    }
    double d[3] = {x[0] - centre[0], x[1] - centre[1], 0.0}, r = hypot(d[0], d[1]);
    if (r > 1e-12) {
        e1[0] = d[0] / r;
        e1[1] = d[1] / r;
        e1[2] = 0;
    } else {
        e1[0] = 1;
        e1[1] = 0;
        e1[2] = 0;
    }
    cl_cross(n, e1, e2);
}

static double quad(const double *W, const double e[3])
{
    double s = 0;
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) s += e[a] * W[3 * a + b] * e[b];
    return s;
}

void cl_frame_release_arrays(cl_frame *f)
{
    free(f->id);
    free(f->slice);
    free(f->coord);
    free(f->area);
    free(f->count);
    free(f->rho_local);
    free(f->rho_rate_cap);
    free(f->defects_plus);
    free(f->defects_minus);
    free(f->defects_charge);
    cl_defects_free(&f->defects);
    f->id = f->slice = NULL;
    f->coord = f->area = f->count = f->rho_local = f->rho_rate_cap = NULL;
    f->defects_plus = f->defects_minus = f->defects_charge = NULL;
    for (int q = 0; q < CL_NQ; q++) {
        free(f->q[q]);
        free(f->mean[q]);
        free(f->mean_aw[q]);
        f->q[q] = f->mean[q] = f->mean_aw[q] = NULL;
    }
}

void cl_frame_free(cl_frame *f)
{
    cl_frame_release_arrays(f);
    memset(f, 0, sizeof *f);
}

static void frame_attrs(const cl_frame *f, cl_table *t)
{
    cl_table_attr(t, f->by_time ? "target_time" : "target_coverage", f->by_time ? "h" : "",
                  f->target);
    cl_table_attr(t, "step", "", (double)f->step);
    cl_table_attr(t, "time", "h", f->time);
    cl_table_attr(t, "coverage", "", f->coverage);
    cl_table_attr(t, "rho_bulk", "", f->rho_bulk);
    if (f->geometry == CL_GEOM_SPHERE) cl_table_attr(t, "rho_rate_flux", "1/h", f->rho_rate_flux);
    cl_table_attr(t, "cells", "", (double)f->n);
    cl_table_attr(t, "slices", "", (double)f->nslices);
    cl_table_attr(t, "centre_x", "um", f->centre[0]);
    cl_table_attr(t, "centre_y", "um", f->centre[1]);
}

void cl_frame_tables(const cl_frame *f, cl_table *cells, cl_table *slices)
{
    memset(cells, 0, sizeof *cells);
    memset(slices, 0, sizeof *slices);
    cells->name = "cells";
    cells->nrows = f->n;
    slices->name = "slices";
    slices->nrows = (size_t)f->nslices;
    cl_table_icol(cells, "id", f->id);
    cl_table_icol(cells, "slice", f->slice);
    const char *cu = f->geometry == CL_GEOM_SPHERE ? "rad" : "um";
    cl_table_col(slices, cl_frame_coord_name(f->geometry), cu, f->coord);
    cl_table_col(slices, "area", "um^2", f->area);
    cl_table_col(slices, "n", "", f->count);
    if (f->obs & CL_OBS_DENSITY) cl_table_col(slices, "rho_local", "", f->rho_local);
    for (int q = 0; q < CL_NQ; q++) {
        if (!f->q[q]) continue;
        cl_table_col(cells, cl_frame_q_name(f->geometry, q), cl_frame_q_unit(f->geometry, q),
                     f->q[q]);
        if (q_slice_mean(q))
            cl_table_col(slices, cl_frame_q_name(f->geometry, q), cl_frame_q_unit(f->geometry, q),
                         f->mean[q]);
    }
    for (int q = 0; q < CL_NQ; q++)
        if (f->mean_aw[q])
            cl_table_col(slices, cl_frame_q_name_aw(f->geometry, q),
                         cl_frame_q_unit(f->geometry, q), f->mean_aw[q]);
    if (f->rho_rate_cap) cl_table_col(slices, "rho_rate_cap", "1/h", f->rho_rate_cap);
    if (f->obs & CL_OBS_DEFECTS) {
        cl_table_col(slices, "defects_plus", "1/um^2", f->defects_plus);
        cl_table_col(slices, "defects_minus", "1/um^2", f->defects_minus);
        cl_table_col(slices, "defects_charge", "1/um^2", f->defects_charge);
    }
    frame_attrs(f, cells);
    frame_attrs(f, slices);
}

int cl_frame_defect_tables(const cl_frame *f, cl_table *local, cl_table *merged)
{
    if (!(f->obs & CL_OBS_DEFECTS)) return 0;
    cl_defects_tables(&f->defects, &f->defect_params, local, merged);
    cl_table *both[2] = {local, merged};
    for (int k = 0; k < 2; k++) {
        cl_table_attr(both[k], "nodes", "", (double)f->defects.mesh.nnodes);
        cl_table_attr(both[k], "defined", "", (double)f->defects.ndefined);
        cl_table_attr(both[k], "ncharged", "", (double)f->defects.ncharged);
    }
    return 1;
}

/* The velocity-field estimate of rho_dot/rho on a sphere (density_rate.h):
 * the area budget of the cap above every slice's lower edge, and of the top
 * half. A division loses (1 - pi/4) d0^2 of area (tip-to-tip length is
 * conserved, a cap is added); divisions happen at the population's rate, the
 * Euler-Lotka k of growth_rate.h, per cell. Returns 0 when out of memory. */
static int cap_budgets(cl_frame *f, const cl_sim *s, const double *cell_a)
{
    const cl_scene *sc = s->scene;
    const cl_cells *c = &s->c;
    const double R = sc->surface.radius, d0 = s->d0, band = 2.0 * R / f->nslices;
    const int averaged = sc->analysis.velocity_window > 0;
    double k_div = 0.0;
    if (sc->division.on && sc->growth.on)
        k_div =
            cl_growth_rate_euler_lotka(sc->division.length, d0, sc->growth.rate, sc->growth.spread);
    size_t n = c->n, nn = n ? n : 1;
    double *z = malloc(nn * sizeof *z), *growth = malloc(nn * sizeof *growth),
           *down = malloc(nn * sizeof *down);
    if (!z || !growth || !down) {
        free(z);
        free(growth);
        free(down);
        return 0;
    }
    for (size_t i = 0; i < n; i++) {
        const double *x = c->x + 3 * i, *v = (averaged ? c->va : c->v) + 3 * i;
        double th[3], ph[3];
        cl_sphere_basis(x, th, ph);
        double sin_t = hypot(x[0], x[1]) / cl_norm(x);
        z[i] = x[2];
        growth[i] = (sc->growth.on ? d0 * c->g[i] : 0.0) - (1.0 - M_PI / 4.0) * d0 * d0 * k_div;
        down[i] = cl_dot(v, th) * sin_t; /* -dz/dt of a tangential velocity */
    }
    for (int k = 0; k < f->nslices; k++) {
        double z_edge = R - (k + 1) * band;
        /* the last edge is the south pole: the whole sphere, nothing crosses */
        f->rho_rate_cap[k] = cl_rho_rate_cap_budget(z, cell_a, growth, down, n, z_edge,
                                                    k == f->nslices - 1 ? 0.0 : band);
    }
    f->rho_rate_flux = cl_rho_rate_cap_budget(z, cell_a, growth, down, n, 0.0, band);
    free(z);
    free(growth);
    free(down);
    return 1;
}

/* How a frame's cells fall into slices (frame.h): the slices' width, the
 * channel's lower edge, and for a free colony its farthest cell. */
typedef struct {
    double R, width, lo, rmax;
} slicing;

static void frame_header(cl_frame *f, const cl_sim *s, double target, int by_time)
{
    const cl_cells *c = &s->c;
    memset(f, 0, sizeof *f);
    f->target = target;
    f->by_time = by_time;
    f->time = s->t;
    f->step = s->step;
    f->coverage = cl_sim_coverage(s);
    f->n = c->n;
    f->geometry = cl_scene_geometry(s->scene);
    f->obs = s->scene->analysis.observables;
    /* the radial basis is centred on the colony's centroid when free, else the origin */
    if (f->geometry == CL_GEOM_UNCONFINED && c->n > 0) {
        for (size_t i = 0; i < c->n; i++) {
            f->centre[0] += c->x[3 * i];
            f->centre[1] += c->x[3 * i + 1];
        }
        f->centre[0] /= (double)c->n;
        f->centre[1] /= (double)c->n;
    }
}

static slicing choose_slices(cl_frame *f, const cl_sim *s)
{
    const cl_scene *sc = s->scene;
    const cl_cells *c = &s->c;
    slicing sl = {sc->surface.radius, 0, 0, 0};
    f->nslices = sc->analysis.slices;
    if (f->geometry == CL_GEOM_INWARD) {
        sl.width = sc->wall.radius / f->nslices;
    } else if (f->geometry == CL_GEOM_CHANNEL) {
        sl.width = 2.0 * sc->channel.outlet / f->nslices;
        sl.lo = -sc->channel.outlet;
    } else if (f->geometry == CL_GEOM_UNCONFINED) {
        for (size_t i = 0; i < c->n; i++)
            sl.rmax =
                fmax(sl.rmax, hypot(c->x[3 * i] - f->centre[0], c->x[3 * i + 1] - f->centre[1]));
        sl.width = sc->analysis.bin_width;
        f->nslices = (int)fmin(100000.0, floor(sl.rmax / sl.width) + 1.0);
    }
    return sl;
}

/* The frame's arrays for nn cells and its slices; 0 when out of memory. */
static int frame_alloc(cl_frame *f, size_t nn)
{
    size_t K = (size_t)f->nslices;
    f->id = malloc(nn * sizeof *f->id);
    f->slice = malloc(nn * sizeof *f->slice);
    f->coord = calloc(K, sizeof *f->coord);
    f->area = calloc(K, sizeof *f->area);
    f->count = calloc(K, sizeof *f->count);
    f->rho_local = calloc(K, sizeof *f->rho_local);
    int oom = !f->id || !f->slice || !f->coord || !f->area || !f->count || !f->rho_local;
    for (int q = 0; q < CL_NQ && !oom; q++) {
        if (!cl_obs_has(f->obs, q)) continue;
        f->q[q] = calloc(nn, sizeof(double));
        f->mean[q] = calloc(K, sizeof(double));
        oom |= !f->q[q] || !f->mean[q];
        if (cl_q_area_weighted(q)) oom |= !(f->mean_aw[q] = calloc(K, sizeof(double)));
    }
    if (!oom && f->geometry == CL_GEOM_SPHERE)
        oom |= !(f->rho_rate_cap = calloc(K, sizeof *f->rho_rate_cap));
    if (!oom && (f->obs & CL_OBS_DEFECTS)) {
        f->defects_plus = calloc(K, sizeof *f->defects_plus);
        f->defects_minus = calloc(K, sizeof *f->defects_minus);
        f->defects_charge = calloc(K, sizeof *f->defects_charge);
        oom |= !f->defects_plus || !f->defects_minus || !f->defects_charge;
    }
    return !oom;
}

static void slice_shapes(cl_frame *f, const cl_scene *sc, const slicing *sl)
{
    const int K = f->nslices;
    for (int k = 0; k < K; k++) {
        if (f->geometry == CL_GEOM_SPHERE) {
            f->coord[k] = acos(1.0 - (2.0 * k + 1.0) / K);
            f->area[k] = 4.0 * M_PI * sl->R * sl->R / K;
        } else if (f->geometry == CL_GEOM_CHANNEL) {
            f->coord[k] = sl->lo + (k + 0.5) * sl->width;
            f->area[k] = sl->width * sc->channel.period;
        } else {
            f->coord[k] = (k + 0.5) * sl->width;
            f->area[k] = M_PI * sl->width * sl->width * (2.0 * k + 1.0);
        }
    }
}

/* The slice of a cell at x, and whether it lies in the bulk region (frame.h). */
static int cell_slice(const cl_frame *f, const cl_scene *sc, const slicing *sl, const double x[3],
                      double *bulk)
{
    const int K = f->nslices;
    int k;
    if (f->geometry == CL_GEOM_SPHERE) {
        k = (int)floor((sl->R - x[2]) / (2.0 * sl->R / K));
        *bulk = x[2] > 0.0;
    } else if (f->geometry == CL_GEOM_CHANNEL) {
        k = (int)floor((x[0] - sl->lo) / sl->width);
        *bulk = fabs(x[0]) < 0.5 * sc->channel.outlet;
    } else {
        double r = hypot(x[0] - f->centre[0], x[1] - f->centre[1]);
        k = (int)floor(r / sl->width);
        *bulk = f->geometry == CL_GEOM_INWARD ? r > 0.75 * sc->wall.radius : r < 0.5 * sl->rmax;
    }
    if (k < 0) k = 0;
    if (k >= K) k = K - 1;
    return k;
}

/* One cell as the quantities (quantities.def) see it, in its local basis:
 * the axis' components ca, sa, its area a, its growth strain rate
 * gr = g/(l + d0), its rotation rate adot = omega.n, its velocity along e1
 * and e2 and its virial stress along them. */
typedef struct {
    double ca, sa, a, gr, adot, vel1, vel2, sig11, sig22;
} cl_cell_view;

static cl_cell_view cell_view(const cl_frame *f, const cl_sim *s, const slicing *sl, size_t i)
{
    const cl_cells *c = &s->c;
    const int averaged = s->scene->analysis.velocity_window > 0;
    const double *x = c->x + 3 * i, *u = c->u + 3 * i;
    const double *v = (averaged ? c->va : c->v) + 3 * i, *w = (averaged ? c->wa : c->w) + 3 * i;
    double e1[3], e2[3], nrm[3];
    local_basis(f->geometry, x, f->centre, e1, e2, nrm);
    cl_cell_view cv;
    cv.ca = cl_dot(u, e1);
    cv.sa = cl_dot(u, e2);
    cv.a = cl_cell_area(c->l[i], s->d0);
    cv.vel1 = f->geometry == CL_GEOM_SPHERE ? cl_dot(v, e1) / sl->R : cl_dot(v, e1);
    cv.vel2 = cl_dot(v, e2);
    cv.gr = c->g[i] / (c->l[i] + s->d0);
    cv.adot = cl_dot(w, nrm);
    const double *W = s->want_virial ? s->virial : NULL;
    cv.sig11 = W ? -quad(W + 9 * i, e1) / cv.a : 0.0;
    cv.sig22 = W ? -quad(W + 9 * i, e2) / cv.a : 0.0;
    return cv;
}

static void cell_values(const cl_cell_view cv, double val[CL_NQ])
{
#define CL_QUANTITY(id, sph, rad, chn, unit, sunit, obs, mean, aw, inspect, value, doc) \
    val[CL_Q_##id] = (value);
#include "quantities.def"
#undef CL_QUANTITY
}

/* Adds every cell to its slice: counts, areas and the sums of the means.
 * Returns the area of the cells in the bulk region. */
static double add_cells(cl_frame *f, const cl_sim *s, const slicing *sl, double *cell_a,
                        double *slice_a)
{
    const cl_cells *c = &s->c;
    double bulk_area_sum = 0.0;
    for (size_t i = 0; i < c->n; i++) {
        double bulk = 0;
        int k = cell_slice(f, s->scene, sl, c->x + 3 * i, &bulk);
        cl_cell_view cv = cell_view(f, s, sl, i);
        double a = cv.a;
        f->id[i] = (int64_t)c->id[i];
        f->slice[i] = k;
        f->count[k] += 1.0;
        f->rho_local[k] += a;
        slice_a[k] += a;
        cell_a[i] = a;
        bulk_area_sum += bulk * a;
        double val[CL_NQ];
        cell_values(cv, val);
        for (int q = 0; q < CL_NQ; q++) {
            if (!f->q[q]) continue;
            f->q[q][i] = val[q];
            f->mean[q][k] += val[q];
            if (f->mean_aw[q]) f->mean_aw[q][k] += a * val[q];
        }
    }
    return bulk_area_sum;
}

static void slice_means(cl_frame *f, const double *slice_a)
{
    for (int k = 0; k < f->nslices; k++) {
        f->rho_local[k] /= f->area[k];
        for (int q = 0; q < CL_NQ; q++) {
            if (f->mean[q]) f->mean[q][k] = f->count[k] > 0 ? f->mean[q][k] / f->count[k] : 0.0;
            if (f->mean_aw[q])
                f->mean_aw[q][k] = slice_a[k] > 0 ? f->mean_aw[q][k] / slice_a[k] : 0.0;
        }
    }
}

/* The bulk packing fraction: the bulk cells' area over the bulk region's (frame.h). */
static double bulk_packing(const cl_frame *f, const cl_scene *sc, const slicing *sl,
                           double bulk_area_sum)
{
    double bulk_region;
    if (f->geometry == CL_GEOM_SPHERE) bulk_region = 2.0 * M_PI * sl->R * sl->R;
    else if (f->geometry == CL_GEOM_CHANNEL) bulk_region = sc->channel.outlet * sc->channel.period;
    else if (f->geometry == CL_GEOM_INWARD)
        bulk_region = M_PI * sc->wall.radius * sc->wall.radius * (1.0 - 0.5625);
    else bulk_region = M_PI * 0.25 * sl->rmax * sl->rmax;
    return bulk_region > 0 ? bulk_area_sum / bulk_region : 0.0;
}

/* The defects observable: the defects of the frame's cells (none below
 * CL_FRAME_DEFECTS_MIN cells: an empty result that passes its check) and the
 * local defects' densities per slice. Returns 0 when out of memory. */
static int frame_defects(cl_frame *f, const cl_sim *s, const slicing *sl)
{
    f->defect_params = cl_defect_params_of_scene(s);
    memset(&f->defects, 0, sizeof f->defects);
    f->defects.ok = 1;
    if (s->c.n >= CL_FRAME_DEFECTS_MIN && cl_defects_of_sim(&f->defects, &f->defect_params, s))
        return 0;
    f->defects_failed = f->defects.ok ? 0.0 : 1.0;
    const cl_defect_list *l = &f->defects.local;
    for (size_t i = 0; i < l->n; i++) {
        double x[3] = {l->x[i], l->y[i], l->z[i]}, bulk;
        int k = cell_slice(f, s->scene, sl, x, &bulk);
        if (l->q[i] == 0.5) f->defects_plus[k] += 1.0;
        if (l->q[i] == -0.5) f->defects_minus[k] += 1.0;
        f->defects_charge[k] += l->q[i];
    }
    for (int k = 0; k < f->nslices; k++) {
        f->defects_plus[k] /= f->area[k];
        f->defects_minus[k] /= f->area[k];
        f->defects_charge[k] /= f->area[k];
    }
    return 1;
}

int cl_frame_compute(cl_frame *f, const cl_sim *s, double target, int by_time)
{
    frame_header(f, s, target, by_time);
    slicing sl = choose_slices(f, s);
    size_t nn = s->c.n ? s->c.n : 1;
    double *cell_a = malloc(nn * sizeof *cell_a),
           *slice_a = calloc((size_t)f->nslices, sizeof *slice_a);
    int ok = frame_alloc(f, nn) && cell_a && slice_a;
    if (ok) {
        slice_shapes(f, s->scene, &sl);
        double bulk_area_sum = add_cells(f, s, &sl, cell_a, slice_a);
        slice_means(f, slice_a);
        f->rho_rate_flux = NAN;
        ok = f->geometry != CL_GEOM_SPHERE || cap_budgets(f, s, cell_a);
        f->rho_bulk = bulk_packing(f, s->scene, &sl, bulk_area_sum);
        f->defects_failed = NAN;
        if (ok && (f->obs & CL_OBS_DEFECTS)) ok = frame_defects(f, s, &sl);
    }
    free(cell_a);
    free(slice_a);
    if (!ok) {
        cl_frame_free(f);
        return CL_ENOMEM;
    }
    return 0;
}
