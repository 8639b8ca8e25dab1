/* defects.c: the director field's topological defects (defects.h). The
 * cells are sorted into a canonical order (by position, then axis and area)
 * and binned in that order, so every sum runs in the same order whatever
 * order the cells came in. */
#include "defects.h"
#include "../core/cells.h"
#include "../core/error.h"
#include "../core/scene.h"
#include "../core/surface.h"
#include "../core/vec3.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

cl_defect_params cl_defect_params_default(double d0, double R)
{
    cl_defect_params p;
    memset(&p, 0, sizeof p);
    p.R = R;
    p.r_c = CL_DEFECT_RADIUS_D0 * d0;
    p.h = 0.5 * p.r_c;
    p.cover_min = 0.5;
    p.d_merge = p.r_c;
    p.r_ring = p.r_c;
    p.tol = 0.01;
    return p;
}

double cl_nematic_wrap(double a) { return a - M_PI * ceil(a / M_PI - 0.5); }

void cl_sphere_transport(const double a[3], const double b[3], const double v[3], double out[3])
{
    double w[3], wv[3], c = cl_dot(a, b);
    cl_cross(a, b, w);
    cl_cross(w, v, wv);
    double k = cl_dot(w, v) / (1.0 + c);
    for (int i = 0; i < 3; i++) out[i] = c * v[i] + wv[i] + k * w[i];
}

double cl_spherical_excess(const double a[3], const double b[3], const double c[3])
{
    double bc[3];
    cl_cross(b, c, bc);
    return 2.0 * atan2(cl_dot(a, bc), 1.0 + cl_dot(a, b) + cl_dot(b, c) + cl_dot(c, a));
}

/* ---- the cells, in canonical order and binned ---- */

typedef struct {
    double x[3], u[3], a;
} dcell;

typedef struct {
    size_t n;
    dcell *c; /* canonical order, then grouped by bin (a stable counting sort) */
    size_t *start; /* nbins + 1 */
    double lo[3], b;
    long nb[3];
    double R, r_c, wnorm; /* wnorm: integral of w over the disc */
} cellset;

static int dcell_cmp(const void *pa, const void *pb)
{
    const double *a = (const double *)pa, *b = (const double *)pb;
    for (int k = 0; k < 7; k++)
        if (a[k] != b[k]) return a[k] < b[k] ? -1 : 1;
    return 0;
}

/* The weight w(s) = (1 - (s/r_c)^2)^2 integrated over the disc s < r_c. */
static double weight_integral(double r_c, double R)
{
    if (R <= 0) return M_PI * r_c * r_c / 3.0;
    double pc = r_c / R < M_PI ? r_c / R : M_PI, sum = 0;
    int m = 256; /* Simpson over psi in [0, pc] of 2 pi R^2 w(R psi) sin psi */
    for (int k = 0; k <= m; k++) {
        double psi = pc * k / m, t = R * psi / r_c, w = (1 - t * t) * (1 - t * t);
        sum += (k == 0 || k == m ? 1 : (k % 2 ? 4 : 2)) * w * sin(psi);
    }
    return 2.0 * M_PI * R * R * sum * pc / (3.0 * m);
}

static long bin_coord(const cellset *s, const double *x, int d)
{
    return (long)floor((x[d] - s->lo[d]) / s->b);
}

static size_t bin_of(const cellset *s, const double *x)
{
    long k[3];
    for (int d = 0; d < 3; d++) {
        k[d] = bin_coord(s, x, d);
        if (k[d] < 0) k[d] = 0;
        if (k[d] >= s->nb[d]) k[d] = s->nb[d] - 1;
    }
    return (size_t)((k[2] * s->nb[1] + k[1]) * s->nb[0] + k[0]);
}

static int cellset_build(cellset *s, const cl_defect_params *p, size_t n, const double *x,
                         const double *u, const double *a)
{
    memset(s, 0, sizeof *s);
    s->n = n;
    s->R = p->R;
    s->r_c = p->r_c;
    s->wnorm = weight_integral(p->r_c, p->R);
    dcell *c = malloc((n ? n : 1) * sizeof *c);
    if (!c) return CL_ENOMEM;
    double hi[3] = {0, 0, 0};
    for (size_t i = 0; i < n; i++) {
        memcpy(c[i].x, x + 3 * i, sizeof c[i].x);
        memcpy(c[i].u, u + 3 * i, sizeof c[i].u);
        if (p->R <= 0) c[i].x[2] = c[i].u[2] = 0.0; /* the plane z = 0 */
        c[i].a = a[i];
    }
    qsort(c, n, sizeof *c, dcell_cmp);
    for (int d = 0; d < 3; d++) {
        s->lo[d] = n ? c[0].x[d] : 0;
        hi[d] = s->lo[d];
    }
    for (size_t i = 0; i < n; i++)
        for (int d = 0; d < 3; d++) {
            if (c[i].x[d] < s->lo[d]) s->lo[d] = c[i].x[d];
            if (c[i].x[d] > hi[d]) hi[d] = c[i].x[d];
        }
    /* bins no narrower than r_c, and not many more than the cells */
    s->b = p->r_c;
    for (;;) {
        double nbins = 1;
        for (int d = 0; d < 3; d++) nbins *= floor((hi[d] - s->lo[d]) / s->b) + 1;
        if (nbins <= 4.0 * (double)n + 64) break;
        s->b *= 1.5;
    }
    size_t nbins = 1;
    for (int d = 0; d < 3; d++) {
        s->nb[d] = (long)floor((hi[d] - s->lo[d]) / s->b) + 1;
        nbins *= (size_t)s->nb[d];
    }
    s->start = calloc(nbins + 1, sizeof *s->start);
    s->c = malloc((n ? n : 1) * sizeof *s->c);
    if (!s->start || !s->c) {
        free(c);
        free(s->start);
        free(s->c);
        return CL_ENOMEM;
    }
    for (size_t i = 0; i < n; i++) s->start[bin_of(s, c[i].x) + 1]++;
    for (size_t k = 0; k < nbins; k++) s->start[k + 1] += s->start[k];
    size_t *fill = malloc((nbins ? nbins : 1) * sizeof *fill);
    if (!fill) {
        free(c);
        free(s->start);
        free(s->c);
        return CL_ENOMEM;
    }
    memcpy(fill, s->start, nbins * sizeof *fill);
    for (size_t i = 0; i < n; i++) s->c[fill[bin_of(s, c[i].x)]++] = c[i];
    free(fill);
    free(c);
    return 0;
}

static void cellset_free(cellset *s)
{
    free(s->c);
    free(s->start);
}

/* Distance along the surface. */
static double surface_distance(double R, const double a[3], const double b[3])
{
    if (R <= 0) return hypot(a[0] - b[0], a[1] - b[1]);
    double w[3];
    cl_cross(a, b, w);
    return R * atan2(cl_norm(w), cl_dot(a, b));
}

static void unit(const double x[3], double n[3])
{
    double r = cl_norm(x);
    for (int i = 0; i < 3; i++) n[i] = x[i] / r;
}

/* The coarse-grained director at y (on the surface), in the tangent frame
 * (e1, e2) there: its angle, S and the covered fraction. Returns whether it
 * is defined. */
static int director_at(const cellset *s, double cover_min, const double y[3], const double e1[3],
                       const double e2[3], double *theta, double *S, double *cover)
{
    double W = 0, Qc = 0, Qs = 0, ny[3] = {0, 0, 1};
    int sphere = s->R > 0;
    if (sphere) unit(y, ny);
    long k[3];
    for (int d = 0; d < 3; d++) k[d] = bin_coord(s, y, d);
    for (long bz = k[2] - 1; bz <= k[2] + 1; bz++) {
        if (bz < 0 || bz >= s->nb[2]) continue;
        for (long by = k[1] - 1; by <= k[1] + 1; by++) {
            if (by < 0 || by >= s->nb[1]) continue;
            for (long bx = k[0] - 1; bx <= k[0] + 1; bx++) {
                if (bx < 0 || bx >= s->nb[0]) continue;
                size_t b = (size_t)((bz * s->nb[1] + by) * s->nb[0] + bx);
                for (size_t i = s->start[b]; i < s->start[b + 1]; i++) {
                    const dcell *c = s->c + i;
                    double dist = surface_distance(s->R, c->x, y);
                    if (!(dist < s->r_c)) continue;
                    double t = dist / s->r_c, w = (1 - t * t) * (1 - t * t) * c->a, v[3];
                    if (sphere) {
                        double nc[3];
                        unit(c->x, nc);
                        cl_sphere_transport(nc, ny, c->u, v);
                    } else {
                        cl_copy(c->u, v);
                    }
                    double cx = cl_dot(v, e1), sy = cl_dot(v, e2), r2 = cx * cx + sy * sy;
                    if (!(r2 > 0)) continue;
                    W += w;
                    Qc += w * (cx * cx - sy * sy) / r2;
                    Qs += w * 2.0 * cx * sy / r2;
                }
            }
        }
    }
    *cover = W / s->wnorm;
    if (!(W > 0) || !(*cover >= cover_min)) {
        *theta = *S = NAN;
        return 0;
    }
    *theta = 0.5 * atan2(Qs, Qc);
    *S = hypot(Qc, Qs) / W;
    return 1;
}

/* ---- charges ---- */

/* The angle of node i's e1, parallel-transported to node j, in j's frame. */
static double transport_angle(const cl_defect_mesh *m, size_t i, size_t j)
{
    double ni[3], nj[3], t[3];
    unit(m->x + 3 * i, ni);
    unit(m->x + 3 * j, nj);
    cl_sphere_transport(ni, nj, m->e1 + 3 * i, t);
    return atan2(cl_dot(t, m->e2 + 3 * j), cl_dot(t, m->e1 + 3 * j));
}

/* The edge i -> j's term of the winding. */
static double edge_winding(const cl_defect_mesh *m, const double *theta, unsigned drop, size_t i,
                           size_t j)
{
    double rho = m->R > 0 && !(drop & CL_DEFECT_DROP_TRANSPORT) ? transport_angle(m, i, j) : 0.0;
    return cl_nematic_wrap(theta[j] - theta[i] - rho);
}

static double face_excess(const cl_defect_mesh *m, unsigned drop, size_t f)
{
    if (m->R <= 0 || (drop & CL_DEFECT_DROP_EXCESS)) return 0.0;
    const uint32_t *v = m->face + 3 * f;
    double a[3], b[3], c[3];
    unit(m->x + 3 * v[0], a);
    unit(m->x + 3 * v[1], b);
    unit(m->x + 3 * v[2], c);
    return cl_spherical_excess(a, b, c);
}

static double face_charge(const cl_defect_mesh *m, const double *theta, unsigned drop, size_t f)
{
    const uint32_t *v = m->face + (size_t)m->nv * f;
    double sum = 0;
    for (int k = 0; k < m->nv; k++) {
        if (isnan(theta[v[k]])) return NAN;
        sum += edge_winding(m, theta, drop, v[k], v[(k + 1) % m->nv]);
    }
    return (sum + face_excess(m, drop, f)) / (2.0 * M_PI);
}

/* An edge of a charged face, its nodes in the face's order. */
typedef struct {
    uint32_t lo, hi, i, j;
} dedge;

static int dedge_cmp(const void *pa, const void *pb)
{
    const dedge *a = pa, *b = pb;
    if (a->lo != b->lo) return a->lo < b->lo ? -1 : 1;
    if (a->hi != b->hi) return a->hi < b->hi ? -1 : 1;
    return (a->i > b->i) - (a->i < b->i);
}

/* The winding around the charged faces' boundary (the edges only one of
 * them has) plus their excess, over 2 pi. */
static int boundary_winding(const cl_defect_mesh *m, const double *theta, const double *q,
                            unsigned drop, double *out)
{
    size_t ne = 0;
    double excess = 0;
    for (size_t f = 0; f < m->nfaces; f++)
        if (!isnan(q[f])) ne += (size_t)m->nv;
    dedge *e = malloc((ne ? ne : 1) * sizeof *e);
    if (!e) return CL_ENOMEM;
    ne = 0;
    for (size_t f = 0; f < m->nfaces; f++) {
        if (isnan(q[f])) continue;
        excess += face_excess(m, drop, f);
        const uint32_t *v = m->face + (size_t)m->nv * f;
        for (int k = 0; k < m->nv; k++) {
            uint32_t i = v[k], j = v[(k + 1) % m->nv];
            e[ne++] = (dedge){i < j ? i : j, i < j ? j : i, i, j};
        }
    }
    qsort(e, ne, sizeof *e, dedge_cmp);
    double sum = 0;
    for (size_t k = 0; k < ne;) {
        size_t r = k + 1;
        while (r < ne && e[r].lo == e[k].lo && e[r].hi == e[k].hi) r++;
        if (r - k == 1) sum += edge_winding(m, theta, drop, e[k].i, e[k].j);
        k = r;
    }
    free(e);
    *out = (sum + excess) / (2.0 * M_PI);
    return 0;
}

/* ---- defects as points ---- */

static void list_free(cl_defect_list *l)
{
    double **d[] = {&l->x, &l->y, &l->z, &l->q, &l->S, &l->psi, &l->px, &l->py, &l->pz, &l->spiral};
    for (size_t k = 0; k < sizeof d / sizeof *d; k++) free(*d[k]);
    free(l->kind);
    free(l->members);
    memset(l, 0, sizeof *l);
}

static int list_alloc(cl_defect_list *l, size_t n)
{
    memset(l, 0, sizeof *l);
    l->n = n;
    size_t m = n ? n : 1;
    double **d[] = {&l->x, &l->y, &l->z, &l->q, &l->S, &l->psi, &l->px, &l->py, &l->pz, &l->spiral};
    int bad = 0;
    for (size_t k = 0; k < sizeof d / sizeof *d; k++) bad |= !(*d[k] = malloc(m * sizeof **d[k]));
    bad |= !(l->kind = malloc(m * sizeof *l->kind));
    bad |= !(l->members = malloc(m * sizeof *l->members));
    if (bad) {
        list_free(l);
        return CL_ENOMEM;
    }
    return 0;
}

/* The frame of the surface at y: (x-hat, y-hat) or (theta-hat, phi-hat). */
static void surface_frame(double R, const double y[3], double e1[3], double e2[3])
{
    if (R > 0) {
        cl_sphere_basis(y, e1, e2);
        return;
    }
    e1[0] = 1, e1[1] = 0, e1[2] = 0;
    e2[0] = 0, e2[1] = 1, e2[2] = 0;
}

#define RING_POINTS 32

/* The shape of defect i of l, of charge q, from the director on a ring of
 * radius r about it, in the frame at its position transported to each ring
 * point: with phi_k the ring point's azimuth and theta_k the director's
 * angle, a +1/2 points along arg sum S_k exp(i (2 theta_k - phi_k)) (div Q's
 * direction, toward where the director is radial), and a +1's angle from
 * the radius is arg sum S_k exp(i (2 theta_k - 2 phi_k)) / 2. Needs half the
 * ring defined. */
static void defect_shape(const cellset *s, const cl_defect_params *p, cl_defect_list *l, size_t i)
{
    l->psi[i] = l->px[i] = l->py[i] = l->pz[i] = l->spiral[i] = NAN;
    l->kind[i] = CL_DEFECT_UNCLASSIFIED;
    int m = l->q[i] == 0.5 ? 1 : (l->q[i] == 1.0 ? 2 : 0);
    if (!m) return;
    double P[3] = {l->x[i], l->y[i], l->z[i]}, e1[3], e2[3], nP[3] = {0, 0, 1};
    double R = p->R, zc = 0, zs = 0;
    surface_frame(R, P, e1, e2);
    if (R > 0) unit(P, nP);
    int ndef = 0;
    for (int k = 0; k < RING_POINTS; k++) {
        double phi = 2.0 * M_PI * k / RING_POINTS, t[3], y[3], f1[3], f2[3];
        for (int c = 0; c < 3; c++) t[c] = cos(phi) * e1[c] + sin(phi) * e2[c];
        if (R > 0) {
            double a = p->r_ring / R, ny[3];
            for (int c = 0; c < 3; c++) y[c] = P[c] * cos(a) + R * t[c] * sin(a);
            unit(y, ny);
            cl_sphere_transport(nP, ny, e1, f1);
            cl_sphere_transport(nP, ny, e2, f2);
        } else {
            for (int c = 0; c < 3; c++) y[c] = P[c] + p->r_ring * t[c];
            cl_copy(e1, f1);
            cl_copy(e2, f2);
        }
        double th, S, cover;
        if (!director_at(s, p->cover_min, y, f1, f2, &th, &S, &cover)) continue;
        ndef++;
        zc += S * cos(2.0 * th - m * phi);
        zs += S * sin(2.0 * th - m * phi);
    }
    if (2 * ndef < RING_POINTS || (zc == 0 && zs == 0)) return;
    double arg = atan2(zs, zc);
    if (m == 1) {
        l->psi[i] = arg;
        l->px[i] = cos(arg) * e1[0] + sin(arg) * e2[0];
        l->py[i] = cos(arg) * e1[1] + sin(arg) * e2[1];
        l->pz[i] = cos(arg) * e1[2] + sin(arg) * e2[2];
    } else {
        double c = 0.5 * arg, ac = fabs(c);
        l->spiral[i] = c;
        l->kind[i] = ac <= M_PI / 8 ? CL_DEFECT_ASTER
                                    : (ac >= 3 * M_PI / 8 ? CL_DEFECT_VORTEX : CL_DEFECT_SPIRAL);
    }
}

static double rounded_half(double q) { return 0.5 * round(2.0 * q); }

/* The faces with a nonzero charge, at their centroids on the surface. */
static int local_defects(cl_defects *d, const cellset *s, const cl_defect_params *p)
{
    const cl_defect_mesh *m = &d->mesh;
    size_t n = 0;
    for (size_t f = 0; f < m->nfaces; f++)
        if (!isnan(d->q[f]) && rounded_half(d->q[f]) != 0) n++;
    if (list_alloc(&d->local, n)) return CL_ENOMEM;
    n = 0;
    for (size_t f = 0; f < m->nfaces; f++) {
        if (isnan(d->q[f]) || rounded_half(d->q[f]) == 0) continue;
        const uint32_t *v = m->face + (size_t)m->nv * f;
        double c[3] = {0, 0, 0}, S = 0;
        for (int k = 0; k < m->nv; k++) {
            for (int j = 0; j < 3; j++) c[j] += m->x[3 * v[k] + j] / m->nv;
            S += d->S[v[k]] / m->nv;
        }
        if (m->R > 0) {
            unit(c, c);
            cl_scale(m->R, c);
        }
        d->local.x[n] = c[0], d->local.y[n] = c[1], d->local.z[n] = c[2];
        d->local.q[n] = rounded_half(d->q[f]);
        d->local.S[n] = S;
        d->local.members[n] = 1;
        defect_shape(s, p, &d->local, n);
        n++;
    }
    return 0;
}

static size_t uf_find(size_t *parent, size_t i)
{
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
}

/* Connected components of the local defects closer than d_merge; each
 * component's charge is the sum, its position and S the mean of its
 * members'; those whose charge is zero are annihilated. */
static int merge_defects(cl_defects *d, const cellset *s, const cl_defect_params *p)
{
    const cl_defect_list *l = &d->local;
    size_t n = l->n, *parent = malloc((n ? n : 1) * sizeof *parent),
           *slot = malloc((n ? n : 1) * sizeof *slot);
    long *halves = calloc(n ? n : 1, sizeof *halves);
    if (!parent || !slot || !halves) {
        free(parent);
        free(slot);
        free(halves);
        return CL_ENOMEM;
    }
    for (size_t i = 0; i < n; i++) parent[i] = i;
    for (size_t i = 0; i < n; i++) {
        double a[3] = {l->x[i], l->y[i], l->z[i]};
        for (size_t j = i + 1; j < n; j++) {
            double b[3] = {l->x[j], l->y[j], l->z[j]};
            if (surface_distance(p->R, a, b) < p->d_merge) {
                size_t ri = uf_find(parent, i), rj = uf_find(parent, j);
                if (ri != rj) parent[ri > rj ? ri : rj] = ri < rj ? ri : rj;
            }
        }
    }
    size_t nc = 0, nroots = 0;
    for (size_t i = 0; i < n; i++) halves[uf_find(parent, i)] += lround(2.0 * l->q[i]);
    for (size_t i = 0; i < n; i++)
        if (uf_find(parent, i) == i) {
            nroots++;
            if (halves[i]) nc++;
        }
    d->nannihilated = nroots - nc;
    if (list_alloc(&d->merged, nc)) {
        free(parent);
        free(slot);
        free(halves);
        return CL_ENOMEM;
    }
    cl_defect_list *g = &d->merged;
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        slot[i] = (size_t)-1;
        if (uf_find(parent, i) != i || !halves[i]) continue;
        slot[i] = k;
        g->x[k] = g->y[k] = g->z[k] = g->S[k] = 0;
        g->q[k] = 0.5 * (double)halves[i];
        g->members[k] = 0;
        k++;
    }
    for (size_t i = 0; i < n; i++) {
        size_t r = slot[uf_find(parent, i)];
        if (r == (size_t)-1) continue;
        g->x[r] += l->x[i], g->y[r] += l->y[i], g->z[r] += l->z[i];
        g->S[r] += l->S[i];
        g->members[r]++;
    }
    for (size_t r = 0; r < nc; r++) {
        double w = (double)g->members[r], c[3] = {g->x[r] / w, g->y[r] / w, g->z[r] / w};
        if (p->R > 0) {
            unit(c, c);
            cl_scale(p->R, c);
        }
        g->x[r] = c[0], g->y[r] = c[1], g->z[r] = c[2];
        g->S[r] /= w;
        defect_shape(s, p, g, r);
    }
    free(parent);
    free(slot);
    free(halves);
    return 0;
}

/* ---- the whole ---- */

void cl_defects_free(cl_defects *d)
{
    cl_defect_mesh_free(&d->mesh);
    free(d->theta);
    free(d->S);
    free(d->cover);
    free(d->q);
    list_free(&d->local);
    list_free(&d->merged);
    memset(d, 0, sizeof *d);
}

static int build_mesh(cl_defect_mesh *m, const cl_defect_params *p, size_t n, const double *x)
{
    if (p->R > 0) return cl_defect_mesh_icosphere(m, p->R, cl_icosphere_frequency(p->R, p->h));
    double lo[2] = {0, 0}, hi[2] = {0, 0};
    for (size_t i = 0; i < n; i++)
        for (int c = 0; c < 2; c++) {
            double v = x[3 * i + c];
            if (i == 0 || v < lo[c]) lo[c] = v;
            if (i == 0 || v > hi[c]) hi[c] = v;
        }
    return cl_defect_mesh_grid(m, lo, hi, p->h);
}

static void check_charges(cl_defects *d, const cl_defect_params *p)
{
    const cl_defect_mesh *m = &d->mesh;
    for (size_t f = 0; f < m->nfaces; f++) {
        if (isnan(d->q[f])) continue;
        double dev = fabs(d->q[f] - rounded_half(d->q[f]));
        d->ncharged++;
        d->total += d->q[f];
        if (dev > d->max_dev) d->max_dev = dev;
        if (dev > p->tol) d->noff++;
    }
    d->complete = d->ndefined == m->nnodes;
    d->ok = d->noff == 0 && fabs(d->total - d->boundary) < 1e-6 &&
            (!(m->R > 0 && d->complete) || fabs(d->total - 2.0) < 1e-6);
}

int cl_defects_find(cl_defects *d, const cl_defect_params *p, size_t n, const double *x,
                    const double *u, const double *a)
{
    memset(d, 0, sizeof *d);
    cellset s;
    if (cellset_build(&s, p, n, x, u, a)) return CL_ENOMEM;
    int rc = build_mesh(&d->mesh, p, n, x);
    const cl_defect_mesh *m = &d->mesh;
    if (!rc) {
        d->theta = malloc(m->nnodes * sizeof *d->theta);
        d->S = malloc(m->nnodes * sizeof *d->S);
        d->cover = malloc(m->nnodes * sizeof *d->cover);
        d->q = malloc(m->nfaces * sizeof *d->q);
        if (!d->theta || !d->S || !d->cover || !d->q) rc = CL_ENOMEM;
    }
    if (!rc) {
        for (size_t k = 0; k < m->nnodes; k++)
            d->ndefined += (size_t)director_at(&s, p->cover_min, m->x + 3 * k, m->e1 + 3 * k,
                                               m->e2 + 3 * k, d->theta + k, d->S + k, d->cover + k);
        for (size_t f = 0; f < m->nfaces; f++) d->q[f] = face_charge(m, d->theta, p->drop, f);
        rc = boundary_winding(m, d->theta, d->q, p->drop, &d->boundary);
    }
    if (!rc) {
        check_charges(d, p);
        rc = local_defects(d, &s, p);
    }
    if (!rc) rc = merge_defects(d, &s, p);
    cellset_free(&s);
    if (rc) cl_defects_free(d);
    return rc;
}

cl_defect_params cl_defect_params_of_sim(const cl_sim *s)
{
    int sphere = s->scene->surface.kind == CL_SURFACE_SPHERE;
    return cl_defect_params_default(s->d0, sphere ? s->scene->surface.radius : 0.0);
}

cl_defect_params cl_defect_params_of_scene(const cl_sim *s)
{
    cl_defect_params p = cl_defect_params_of_sim(s);
    const double radius = s->scene->analysis.defects.radius,
                 spacing = s->scene->analysis.defects.spacing,
                 cover = s->scene->analysis.defects.cover, merge = s->scene->analysis.defects.merge,
                 ring = s->scene->analysis.defects.ring;
    if (radius > 0) p.r_c = radius;
    p.h = spacing > 0 ? spacing : 0.5 * p.r_c;
    if (cover > 0) p.cover_min = cover;
    p.d_merge = merge > 0 ? merge : p.r_c;
    p.r_ring = ring > 0 ? ring : p.r_c;
    return p;
}

int cl_defects_of_sim(cl_defects *d, const cl_defect_params *p, const cl_sim *s)
{
    size_t n = s->c.n;
    double *a = malloc((n ? n : 1) * sizeof *a);
    if (!a) {
        memset(d, 0, sizeof *d);
        return CL_ENOMEM;
    }
    for (size_t i = 0; i < n; i++) a[i] = cl_cell_area(s->c.l[i], s->d0);
    int rc = cl_defects_find(d, p, n, s->c.x, s->c.u, a);
    free(a);
    return rc;
}

static void list_table(cl_table *t, const char *name, const cl_defect_list *l, const cl_defects *d,
                       const cl_defect_params *p)
{
    memset(t, 0, sizeof *t);
    t->name = name;
    t->nrows = l->n;
    cl_table_col(t, "x", "um", l->x);
    cl_table_col(t, "y", "um", l->y);
    cl_table_col(t, "z", "um", l->z);
    cl_table_col(t, "q", "", l->q);
    cl_table_col(t, "S", "", l->S);
    cl_table_col(t, "psi", "rad", l->psi);
    cl_table_col(t, "px", "", l->px);
    cl_table_col(t, "py", "", l->py);
    cl_table_col(t, "pz", "", l->pz);
    cl_table_col(t, "spiral", "rad", l->spiral);
    cl_table_icol(t, "kind", l->kind);
    cl_table_icol(t, "members", l->members);
    cl_table_attr(t, "noff", "", (double)d->noff);
    cl_table_attr(t, "max_dev", "", d->max_dev);
    cl_table_attr(t, "total", "", d->total);
    cl_table_attr(t, "boundary", "", d->boundary);
    cl_table_attr(t, "nannihilated", "", (double)d->nannihilated);
    cl_table_attr(t, "complete", "", (double)d->complete);
    cl_table_attr(t, "ok", "", (double)d->ok);
    cl_table_attr(t, "r_c", "um", p->r_c);
    cl_table_attr(t, "h", "um", p->h);
    cl_table_attr(t, "cover_min", "", p->cover_min);
    cl_table_attr(t, "d_merge", "um", p->d_merge);
    cl_table_attr(t, "r_ring", "um", p->r_ring);
}

void cl_defects_tables(const cl_defects *d, const cl_defect_params *p, cl_table *local,
                       cl_table *merged)
{
    list_table(local, "defects_local", &d->local, d, p);
    list_table(merged, "defects", &d->merged, d, p);
}
