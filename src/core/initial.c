/* initial.c: the cells a run starts from (initial.h), pushed in the scene's
 * order with fresh ids and put on the surface (on a sphere, a cell at the
 * origin goes to the north pole). Random placement keys each try by
 * (seed, cell number, try) and takes the first that touches no placed cell;
 * a cell that fits nowhere in 10000 tries refuses the scene (CL_EINPUT). */
#include "initial.h"
#include "rng.h"
#include "segment.h"
#include "surface.h"
#include "vec3.h"
#include <math.h>
#include <stdlib.h>

double cl_newborn_length(const cl_scene *sc)
{
    return sc->division.on ? 0.5 * (sc->division.length - sc->cells.diameter)
                           : 2.0 * sc->cells.diameter;
}

/* Axis at position x for an angle from the local first basis vector:
 * x-hat on the plane, theta-hat on the sphere. */
static void axis_at(const cl_scene *sc, const double x[3], double angle, double u[3])
{
    double e1[3] = {1, 0, 0}, e2[3] = {0, 1, 0};
    if (sc->surface.kind == CL_SURFACE_SPHERE) cl_sphere_basis(x, e1, e2);
    for (int d = 0; d < 3; d++) u[d] = cos(angle) * e1[d] + sin(angle) * e2[d];
}

static int add_cell(cl_sim *s, double x[3], double angle, double length, cl_error *err)
{
    const cl_scene *sc = s->scene;
    double u[3];
    if (sc->surface.kind == CL_SURFACE_SPHERE) {
        if (cl_norm(x) == 0.0) {
            x[0] = 0;
            x[1] = 0;
            x[2] = sc->surface.radius;
        }
        axis_at(sc, x, angle, u);
        cl_sphere_project(x, u, sc->surface.radius);
    } else {
        x[2] = 0.0;
        axis_at(sc, x, angle, u);
    }
    uint64_t id = cl_sim_new_id(s);
    if (cl_cells_push(&s->c, id, 0, x, u, length, cl_sim_growth_rate(s, id), 0.0) == (size_t)-1)
        return cl_fail(err, CL_ENOMEM, "out of memory placing cells");
    return 0;
}

/* Placed cells in uniform bins (linked lists), so checking a candidate for
 * overlap costs O(1) and placing n random cells O(n). */
typedef struct {
    double lo, size;
    long nb, dims;
    long *head, *next;
} place_grid;

static long grid_bin(const place_grid *g, const double x[3], long off[3])
{
    long b = 0, mul = 1;
    for (int d = 0; d < g->dims; d++) {
        long k = (long)floor((x[d] - g->lo) / g->size) + (off ? off[d] : 0);
        if (k < 0 || k >= g->nb) return -1;
        b += k * mul;
        mul *= g->nb;
    }
    return b;
}

static int overlaps(const cl_sim *s, const place_grid *g, const double x[3], const double u[3],
                    double l)
{
    long off[3] = {0, 0, 0};
    int span = g->dims == 3 ? 1 : 0;
    for (off[2] = -span; off[2] <= span; off[2]++)
        for (off[1] = -1; off[1] <= 1; off[1]++)
            for (off[0] = -1; off[0] <= 1; off[0]++) {
                long b = grid_bin(g, x, off);
                if (b < 0) continue;
                for (long j = g->head[b]; j >= 0; j = g->next[j]) {
                    cl_closest cp;
                    if (cl_segment_within(x, u, 0.5 * l, s->c.x + 3 * j, s->c.u + 3 * j,
                                          0.5 * s->c.l[j], s->d0, &cp))
                        return 1;
                }
            }
    return 0;
}

static int place_random(cl_sim *s, cl_error *err)
{
    const cl_scene *sc = s->scene;
    double len = sc->initial.length;
    int sphere = sc->surface.kind == CL_SURFACE_SPHERE;
    double extent = sphere ? sc->surface.radius : sc->initial.radius + len;
    place_grid g = {.lo = -extent - 1.0, .size = len + s->d0, .dims = sphere ? 3 : 2};
    g.nb = (long)ceil((2.0 * extent + 2.0) / g.size) + 1;
    double nbins = pow((double)g.nb, (double)g.dims);
    if (nbins > 4e7) { /* a huge sparse region: coarser bins */
        g.size *= pow(nbins / 4e7, 1.0 / g.dims);
        g.nb = (long)ceil((2.0 * extent + 2.0) / g.size) + 1;
        nbins = pow((double)g.nb, (double)g.dims);
    }
    g.head = malloc((size_t)nbins * sizeof *g.head);
    g.next = malloc((size_t)(sc->initial.count > 0 ? sc->initial.count : 1) * sizeof *g.next);
    if (!g.head || !g.next) {
        free(g.head);
        free(g.next);
        return cl_fail(err, CL_ENOMEM, "out of memory placing cells");
    }
    for (long b = 0; b < (long)nbins; b++) g.head[b] = -1;
    int rc = 0;
    for (int k = 0; k < sc->initial.count && !rc; k++) {
        int placed = 0;
        for (uint64_t tries = 0; tries < 10000 && !placed; tries++) {
            cl_rng4 r = cl_philox(sc->seed, (uint64_t)k, tries, CL_RNG_INITIAL);
            double a = cl_u01_53(r.v[0], r.v[1]), b = cl_u01(r.v[2]),
                   ang = 2.0 * M_PI * cl_u01(r.v[3]);
            double x[3], u[3];
            if (sphere) {
                /* uniform on the cap of geodesic radius `radius` about the north pole */
                double R = sc->surface.radius, tmax = fmin(sc->initial.radius / R, M_PI);
                double ct = 1.0 - a * (1.0 - cos(tmax)), st = sqrt(fmax(0.0, 1.0 - ct * ct)),
                       ph = 2.0 * M_PI * b;
                x[0] = R * st * cos(ph);
                x[1] = R * st * sin(ph);
                x[2] = R * ct;
            } else {
                double rr = sc->initial.radius * sqrt(a), ph = 2.0 * M_PI * b;
                x[0] = rr * cos(ph);
                x[1] = rr * sin(ph);
                x[2] = 0.0;
            }
            axis_at(sc, x, ang, u);
            if (sphere) cl_sphere_project(x, u, sc->surface.radius);
            if (overlaps(s, &g, x, u, len)) continue;
            if ((rc = add_cell(s, x, ang, len, err)) != 0) break;
            long bin = grid_bin(&g, s->c.x + 3 * (s->c.n - 1), NULL);
            g.next[s->c.n - 1] = bin >= 0 ? g.head[bin] : -1;
            if (bin >= 0) g.head[bin] = (long)(s->c.n - 1);
            placed = 1;
        }
        if (!placed && !rc)
            rc = cl_fail(err, CL_EINPUT,
                         "initial: could not place %d non-overlapping cells in a region of radius "
                         "%g um (placed %d)",
                         sc->initial.count, sc->initial.radius, k);
    }
    free(g.head);
    free(g.next);
    return rc;
}

static int place_ring(cl_sim *s, cl_error *err)
{
    const cl_scene *sc = s->scene;
    int n = sc->initial.count;
    for (int k = 0; k < n; k++) {
        double ph = 2.0 * M_PI * k / n;
        double x[3] = {sc->initial.radius * cos(ph), sc->initial.radius * sin(ph), 0.0};
        double ang;
        if (sc->initial.orientation == CL_ORIENT_TANGENTIAL) ang = ph + 0.5 * M_PI;
        else if (sc->initial.orientation == CL_ORIENT_RADIAL) ang = ph;
        else ang = 2.0 * M_PI * cl_u01(cl_philox(sc->seed, (uint64_t)k, 0, CL_RNG_INITIAL).v[0]);
        int rc = add_cell(s, x, ang, sc->initial.length, err);
        if (rc) return rc;
    }
    return 0;
}

int cl_initial_place(cl_sim *s, cl_error *err)
{
    const cl_scene *sc = s->scene;
    switch (sc->initial.kind) {
        case CL_INIT_SINGLE: {
            double x[3] = {sc->initial.position[0], sc->initial.position[1],
                           sc->initial.position[2]};
            return add_cell(s, x, sc->initial.angle, sc->initial.length, err);
        }
        case CL_INIT_LIST:
            for (int k = 0; k < sc->initial.ncells; k++) {
                const cl_init_cell *ic = &sc->initial.cells[k];
                double x[3] = {ic->x[0], ic->x[1], ic->x[2]};
                int rc = add_cell(s, x, ic->angle, ic->length, err);
                if (rc) return rc;
            }
            return 0;
        case CL_INIT_RING: return place_ring(s, err);
        case CL_INIT_RANDOM: return place_random(s, err);
    }
    return cl_fail(err, CL_EINTERNAL, "unknown initial kind %d", sc->initial.kind);
}
