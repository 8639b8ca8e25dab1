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
    switch (q) {
    case CL_Q_ALPHA: case CL_Q_S: return (obs & CL_OBS_ORDER) != 0;
    case CL_Q_VEL1: case CL_Q_VEL2: return (obs & CL_OBS_VELOCITY) != 0;
    case CL_Q_G11: case CL_Q_G22: case CL_Q_A11: case CL_Q_A22: return (obs & CL_OBS_STRAIN) != 0;
    case CL_Q_SIG11: case CL_Q_SIG22: case CL_Q_PRESSURE: return (obs & CL_OBS_PRESSURE) != 0;
    }
    return 0;
}

const char *cl_frame_coord_name(int g) { return g == CL_GEOM_SPHERE ? "theta" : (g == CL_GEOM_CHANNEL ? "x" : "r"); }

const char *cl_frame_q_name(int g, int q)
{
    static const char *const sphere[CL_NQ] = {"alpha", "S", "theta_dot", "phi_velocity", "G_tt", "G_pp", "A_tt", "A_pp", "sigma_tt", "sigma_pp", "pressure"};
    static const char *const radial[CL_NQ] = {"alpha", "S", "v_r", "v_t", "G_rr", "G_tt", "A_rr", "A_tt", "sigma_rr", "sigma_tt", "pressure"};
    static const char *const channel[CL_NQ] = {"alpha", "S", "v_x", "v_y", "G_xx", "G_yy", "A_xx", "A_yy", "sigma_xx", "sigma_yy", "pressure"};
    if (q < 0 || q >= CL_NQ) return "?";
    return g == CL_GEOM_SPHERE ? sphere[q] : (g == CL_GEOM_CHANNEL ? channel[q] : radial[q]);
}

int cl_q_area_weighted(int q)
{
    return q == CL_Q_S || q == CL_Q_VEL1 || q == CL_Q_G11 || q == CL_Q_G22 || q == CL_Q_A11 || q == CL_Q_A22;
}

const char *cl_frame_q_name_aw(int g, int q)
{
    static const char *const sphere[CL_NQ] = {"", "S_aw", "theta_dot_aw", "", "G_tt_aw", "G_pp_aw", "A_tt_aw", "A_pp_aw", "", "", ""};
    static const char *const radial[CL_NQ] = {"", "S_aw", "v_r_aw", "", "G_rr_aw", "G_tt_aw", "A_rr_aw", "A_tt_aw", "", "", ""};
    static const char *const channel[CL_NQ] = {"", "S_aw", "v_x_aw", "", "G_xx_aw", "G_yy_aw", "A_xx_aw", "A_yy_aw", "", "", ""};
    if (q < 0 || q >= CL_NQ) return "?";
    return g == CL_GEOM_SPHERE ? sphere[q] : (g == CL_GEOM_CHANNEL ? channel[q] : radial[q]);
}

const char *cl_frame_q_unit(int g, int q)
{
    static const char *const units[CL_NQ] = {"rad", "", "um/h", "um/h", "1/h", "1/h", "1/h", "1/h", "Pa", "Pa", "Pa"};
    if (q == CL_Q_VEL1 && g == CL_GEOM_SPHERE) return "1/h";
    return q >= 0 && q < CL_NQ ? units[q] : "";
}

/* The local basis of a cell; n is the surface normal. */
static void local_basis(int geom, const double x[3], const double centre[3], double e1[3], double e2[3], double n[3])
{
    n[0] = 0; n[1] = 0; n[2] = 1;
    if (geom == CL_GEOM_SPHERE) {
        cl_sphere_basis(x, e1, e2);
        cl_copy(x, n);
        cl_scale(1.0 / cl_norm(n), n);
        return;
    }
    if (geom == CL_GEOM_CHANNEL) {
        e1[0] = 1; e1[1] = 0; e1[2] = 0;
        e2[0] = 0; e2[1] = 1; e2[2] = 0;
        return;
    }
    double d[3] = {x[0] - centre[0], x[1] - centre[1], 0.0}, r = hypot(d[0], d[1]);
    if (r > 1e-12) {
        e1[0] = d[0] / r; e1[1] = d[1] / r; e1[2] = 0;
    } else {
        e1[0] = 1; e1[1] = 0; e1[2] = 0;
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
    free(f->id); free(f->slice); free(f->coord); free(f->area); free(f->count); free(f->rho_local); free(f->rho_rate_cap);
    f->id = f->slice = NULL;
    f->coord = f->area = f->count = f->rho_local = f->rho_rate_cap = NULL;
    for (int q = 0; q < CL_NQ; q++) {
        free(f->q[q]); free(f->mean[q]); free(f->mean_aw[q]);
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
    cl_table_attr(t, f->by_time ? "target_time" : "target_coverage", f->by_time ? "h" : "", f->target);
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
        cl_table_col(cells, cl_frame_q_name(f->geometry, q), cl_frame_q_unit(f->geometry, q), f->q[q]);
        if (q != CL_Q_ALPHA) cl_table_col(slices, cl_frame_q_name(f->geometry, q), cl_frame_q_unit(f->geometry, q), f->mean[q]);
    }
    for (int q = 0; q < CL_NQ; q++)
        if (f->mean_aw[q]) cl_table_col(slices, cl_frame_q_name_aw(f->geometry, q), cl_frame_q_unit(f->geometry, q), f->mean_aw[q]);
    if (f->rho_rate_cap) cl_table_col(slices, "rho_rate_cap", "1/h", f->rho_rate_cap);
    frame_attrs(f, cells);
    frame_attrs(f, slices);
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
        k_div = cl_growth_rate_euler_lotka(sc->division.length, d0, sc->growth.rate, sc->growth.spread);
    size_t n = c->n, nn = n ? n : 1;
    double *z = malloc(nn * sizeof *z), *growth = malloc(nn * sizeof *growth), *down = malloc(nn * sizeof *down);
    if (!z || !growth || !down) { free(z); free(growth); free(down); return 0; }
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
        f->rho_rate_cap[k] = cl_rho_rate_cap_budget(z, cell_a, growth, down, n, z_edge, k == f->nslices - 1 ? 0.0 : band);
    }
    f->rho_rate_flux = cl_rho_rate_cap_budget(z, cell_a, growth, down, n, 0.0, band);
    free(z);
    free(growth);
    free(down);
    return 1;
}

int cl_frame_compute(cl_frame *f, const cl_sim *s, double target, int by_time)
{
    const cl_scene *sc = s->scene;
    const cl_cells *c = &s->c;
    memset(f, 0, sizeof *f);
    f->target = target;
    f->by_time = by_time;
    f->time = s->t;
    f->step = s->step;
    f->coverage = cl_sim_coverage(s);
    f->n = c->n;
    f->geometry = cl_scene_geometry(sc);
    f->obs = sc->analysis.observables;
    const int geom = f->geometry;
    const double d0 = s->d0;
    size_t n = c->n, nn = n ? n : 1;

    /* the radial basis is centred on the colony's centroid when free, else the origin */
    if (geom == CL_GEOM_UNCONFINED && n > 0) {
        for (size_t i = 0; i < n; i++) { f->centre[0] += c->x[3 * i]; f->centre[1] += c->x[3 * i + 1]; }
        f->centre[0] /= (double)n;
        f->centre[1] /= (double)n;
    }
    /* slices */
    double R = sc->surface.radius, width = 0, lo = 0, rmax = 0;
    if (geom == CL_GEOM_SPHERE) {
        f->nslices = sc->analysis.slices;
    } else if (geom == CL_GEOM_INWARD) {
        f->nslices = sc->analysis.slices;
        width = sc->wall.radius / f->nslices;
    } else if (geom == CL_GEOM_CHANNEL) {
        f->nslices = sc->analysis.slices;
        width = 2.0 * sc->channel.outlet / f->nslices;
        lo = -sc->channel.outlet;
    } else {
        for (size_t i = 0; i < n; i++) rmax = fmax(rmax, hypot(c->x[3 * i] - f->centre[0], c->x[3 * i + 1] - f->centre[1]));
        width = sc->analysis.bin_width;
        f->nslices = (int)fmin(100000.0, floor(rmax / width) + 1.0);
    }
    int K = f->nslices;
    f->id = malloc(nn * sizeof *f->id);
    f->slice = malloc(nn * sizeof *f->slice);
    f->coord = calloc((size_t)K, sizeof *f->coord);
    f->area = calloc((size_t)K, sizeof *f->area);
    f->count = calloc((size_t)K, sizeof *f->count);
    f->rho_local = calloc((size_t)K, sizeof *f->rho_local);
    int oom = !f->id || !f->slice || !f->coord || !f->area || !f->count || !f->rho_local;
    for (int q = 0; q < CL_NQ && !oom; q++) {
        if (!cl_obs_has(f->obs, q)) continue;
        f->q[q] = calloc(nn, sizeof(double));
        f->mean[q] = calloc((size_t)K, sizeof(double));
        oom |= !f->q[q] || !f->mean[q];
        if (cl_q_area_weighted(q)) oom |= !(f->mean_aw[q] = calloc((size_t)K, sizeof(double)));
    }
    double *cell_a = malloc(nn * sizeof *cell_a), *slice_a = calloc((size_t)K, sizeof *slice_a);
    oom |= !cell_a || !slice_a;
    if (!oom && geom == CL_GEOM_SPHERE) oom |= !(f->rho_rate_cap = calloc((size_t)K, sizeof *f->rho_rate_cap));
    if (oom) { free(cell_a); free(slice_a); cl_frame_free(f); return CL_ENOMEM; }
    for (int k = 0; k < K; k++) {
        if (geom == CL_GEOM_SPHERE) {
            f->coord[k] = acos(1.0 - (2.0 * k + 1.0) / K);
            f->area[k] = 4.0 * M_PI * R * R / K;
        } else if (geom == CL_GEOM_CHANNEL) {
            f->coord[k] = lo + (k + 0.5) * width;
            f->area[k] = width * sc->channel.period;
        } else {
            f->coord[k] = (k + 0.5) * width;
            f->area[k] = M_PI * width * width * (2.0 * k + 1.0);
        }
    }
    double bulk_area_sum = 0.0, bulk_region = 0.0;
    const double *W = s->want_virial ? s->virial : NULL;
    const int averaged = sc->analysis.velocity_window > 0;
    for (size_t i = 0; i < n; i++) {
        const double *x = c->x + 3 * i, *u = c->u + 3 * i;
        const double *v = (averaged ? c->va : c->v) + 3 * i, *w = (averaged ? c->wa : c->w) + 3 * i;
        double e1[3], e2[3], nrm[3];
        local_basis(geom, x, f->centre, e1, e2, nrm);
        double ca = cl_dot(u, e1), sa = cl_dot(u, e2), a = cl_cell_area(c->l[i], d0);
        int k;
        double bulk = 0;
        if (geom == CL_GEOM_SPHERE) {
            k = (int)floor((R - x[2]) / (2.0 * R / K));
            bulk = x[2] > 0.0;
        } else if (geom == CL_GEOM_CHANNEL) {
            k = (int)floor((x[0] - lo) / width);
            bulk = fabs(x[0]) < 0.5 * sc->channel.outlet;
        } else {
            double r = hypot(x[0] - f->centre[0], x[1] - f->centre[1]);
            k = (int)floor(r / width);
            bulk = geom == CL_GEOM_INWARD ? r > 0.75 * sc->wall.radius : r < 0.5 * rmax;
        }
        if (k < 0) k = 0;
        if (k >= K) k = K - 1;
        f->id[i] = (int64_t)c->id[i];
        f->slice[i] = k;
        f->count[k] += 1.0;
        f->rho_local[k] += a;
        slice_a[k] += a;
        cell_a[i] = a;
        bulk_area_sum += bulk * a;
        double val[CL_NQ];
        val[CL_Q_ALPHA] = atan2(sa, ca);
        val[CL_Q_S] = 2.0 * ca * ca - 1.0;
        val[CL_Q_VEL1] = geom == CL_GEOM_SPHERE ? cl_dot(v, e1) / R : cl_dot(v, e1);
        val[CL_Q_VEL2] = cl_dot(v, e2);
        double gr = c->g[i] / (c->l[i] + d0), adot = cl_dot(w, nrm);
        val[CL_Q_G11] = gr * ca * ca;
        val[CL_Q_G22] = gr * sa * sa;
        val[CL_Q_A11] = adot * sa * ca;
        val[CL_Q_A22] = -val[CL_Q_A11];
        if (W) {
            val[CL_Q_SIG11] = -quad(W + 9 * i, e1) / a;
            val[CL_Q_SIG22] = -quad(W + 9 * i, e2) / a;
        } else {
            val[CL_Q_SIG11] = val[CL_Q_SIG22] = 0.0;
        }
        val[CL_Q_PRESSURE] = 0.5 * (val[CL_Q_SIG11] + val[CL_Q_SIG22]);
        for (int q = 0; q < CL_NQ; q++) {
            if (!f->q[q]) continue;
            f->q[q][i] = val[q];
            f->mean[q][k] += val[q];
            if (f->mean_aw[q]) f->mean_aw[q][k] += a * val[q];
        }
    }
    for (int k = 0; k < K; k++) {
        f->rho_local[k] /= f->area[k];
        for (int q = 0; q < CL_NQ; q++) {
            if (f->mean[q]) f->mean[q][k] = f->count[k] > 0 ? f->mean[q][k] / f->count[k] : 0.0;
            if (f->mean_aw[q]) f->mean_aw[q][k] = slice_a[k] > 0 ? f->mean_aw[q][k] / slice_a[k] : 0.0;
        }
    }
    f->rho_rate_flux = NAN;
    if (geom == CL_GEOM_SPHERE && !cap_budgets(f, s, cell_a)) {
        free(cell_a); free(slice_a); cl_frame_free(f); return CL_ENOMEM;
    }
    free(cell_a);
    free(slice_a);
    if (geom == CL_GEOM_SPHERE) bulk_region = 2.0 * M_PI * R * R;
    else if (geom == CL_GEOM_CHANNEL) bulk_region = sc->channel.outlet * sc->channel.period;
    else if (geom == CL_GEOM_INWARD) bulk_region = M_PI * sc->wall.radius * sc->wall.radius * (1.0 - 0.5625);
    else bulk_region = M_PI * 0.25 * rmax * rmax;
    f->rho_bulk = bulk_region > 0 ? bulk_area_sum / bulk_region : 0.0;
    return 0;
}
