/* defect_mesh.c: the square grid and the icosahedral sphere (defect_mesh.h).
 * The icosphere's nodes are made face by face and merged where they are
 * equal bit for bit: a point on an edge is the same sum of the same two
 * products in either face (one weight is zero, and a + b = b + a exactly),
 * so shared nodes coincide exactly and a sort finds them. */
#include "defect_mesh.h"
#include "../core/error.h"
#include "../core/surface.h"
#include "../core/vec3.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

void cl_defect_mesh_free(cl_defect_mesh *m)
{
    free(m->x);
    free(m->e1);
    free(m->e2);
    free(m->face);
    memset(m, 0, sizeof *m);
}

static int mesh_alloc(cl_defect_mesh *m, size_t nnodes, size_t nfaces, int nv)
{
    m->nnodes = nnodes;
    m->nfaces = nfaces;
    m->nv = nv;
    m->x = malloc(3 * nnodes * sizeof *m->x);
    m->e1 = malloc(3 * nnodes * sizeof *m->e1);
    m->e2 = malloc(3 * nnodes * sizeof *m->e2);
    m->face = malloc((size_t)nv * nfaces * sizeof *m->face);
    if (!m->x || !m->e1 || !m->e2 || !m->face) {
        cl_defect_mesh_free(m);
        return CL_ENOMEM;
    }
    return 0;
}

int cl_defect_mesh_grid(cl_defect_mesh *m, const double lo[2], const double hi[2], double h)
{
    memset(m, 0, sizeof *m);
    size_t nx = (size_t)ceil((hi[0] - lo[0]) / h) + 1, ny = (size_t)ceil((hi[1] - lo[1]) / h) + 1;
    if (nx < 2) nx = 2;
    if (ny < 2) ny = 2;
    if (mesh_alloc(m, nx * ny, (nx - 1) * (ny - 1), 4)) return CL_ENOMEM;
    m->nx = nx;
    m->ny = ny;
    double x0 = 0.5 * (lo[0] + hi[0]) - 0.5 * (double)(nx - 1) * h,
           y0 = 0.5 * (lo[1] + hi[1]) - 0.5 * (double)(ny - 1) * h;
    for (size_t j = 0; j < ny; j++)
        for (size_t i = 0; i < nx; i++) {
            size_t k = j * nx + i;
            double *x = m->x + 3 * k, *e1 = m->e1 + 3 * k, *e2 = m->e2 + 3 * k;
            x[0] = x0 + (double)i * h;
            x[1] = y0 + (double)j * h;
            x[2] = 0.0;
            e1[0] = 1.0, e1[1] = 0.0, e1[2] = 0.0;
            e2[0] = 0.0, e2[1] = 1.0, e2[2] = 0.0;
        }
    for (size_t j = 0; j + 1 < ny; j++)
        for (size_t i = 0; i + 1 < nx; i++) {
            uint32_t *f = m->face + 4 * (j * (nx - 1) + i);
            f[0] = (uint32_t)(j * nx + i);
            f[1] = (uint32_t)(j * nx + i + 1);
            f[2] = (uint32_t)((j + 1) * nx + i + 1);
            f[3] = (uint32_t)((j + 1) * nx + i);
        }
    return 0;
}

/* The mean edge of the icosahedron inscribed in the unit sphere. */
#define ICOSA_EDGE 1.0514622242382672

int cl_icosphere_frequency(double R, double h)
{
    int f = (int)ceil(ICOSA_EDGE * R / h);
    return f < 1 ? 1 : f;
}

static const double ICO_V[12][3] = {
    {-1, 1.618033988749895, 0},  {1, 1.618033988749895, 0},   {-1, -1.618033988749895, 0},
    {1, -1.618033988749895, 0},  {0, -1, 1.618033988749895},  {0, 1, 1.618033988749895},
    {0, -1, -1.618033988749895}, {0, 1, -1.618033988749895},  {1.618033988749895, 0, -1},
    {1.618033988749895, 0, 1},   {-1.618033988749895, 0, -1}, {-1.618033988749895, 0, 1}};
static const int ICO_F[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};

typedef struct {
    double p[3];
    size_t k; /* its place in the face-by-face list */
} raw_node;

static int raw_cmp(const void *a, const void *b)
{
    const raw_node *x = a, *y = b;
    for (int c = 0; c < 3; c++)
        if (x->p[c] != y->p[c]) return x->p[c] < y->p[c] ? -1 : 1;
    return (x->k > y->k) - (x->k < y->k);
}

/* Node (i, j) of a face, counted row by row: (f + 1)(f + 2)/2 per face. */
static size_t tri_index(int f, int i, int j) { return (size_t)(i * (2 * f + 3 - i) / 2 + j); }

/* The face's point with weights (f - i - j, i, j) on its corners, on the unit sphere. */
static void face_point(const double *A, const double *B, const double *C, int f, int i, int j,
                       double p[3])
{
    double wa = (double)(f - i - j), wb = (double)i, wc = (double)j;
    for (int c = 0; c < 3; c++) p[c] = (wa * A[c] + wb * B[c]) + wc * C[c];
    double r = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    for (int c = 0; c < 3; c++) p[c] /= r;
}

int cl_defect_mesh_icosphere(cl_defect_mesh *m, double R, int f)
{
    memset(m, 0, sizeof *m);
    size_t per = (size_t)(f + 1) * (size_t)(f + 2) / 2, nraw = 20 * per;
    raw_node *raw = malloc(nraw * sizeof *raw);
    size_t *id = malloc(nraw * sizeof *id);
    if (!raw || !id ||
        mesh_alloc(m, 10 * (size_t)f * (size_t)f + 2, 20 * (size_t)f * (size_t)f, 3)) {
        free(raw);
        free(id);
        return CL_ENOMEM;
    }
    m->R = R;
    for (int t = 0; t < 20; t++)
        for (int i = 0; i <= f; i++)
            for (int j = 0; i + j <= f; j++) {
                size_t k = (size_t)t * per + tri_index(f, i, j);
                face_point(ICO_V[ICO_F[t][0]], ICO_V[ICO_F[t][1]], ICO_V[ICO_F[t][2]], f, i, j,
                           raw[k].p);
                raw[k].k = k;
            }
    qsort(raw, nraw, sizeof *raw, raw_cmp);
    size_t n = 0;
    for (size_t r = 0; r < nraw; r++) {
        if (r == 0 || memcmp(raw[r].p, raw[r - 1].p, sizeof raw[r].p) != 0) {
            if (n < m->nnodes)
                for (int c = 0; c < 3; c++) m->x[3 * n + c] = R * raw[r].p[c];
            n++;
        }
        id[raw[r].k] = n - 1;
    }
    free(raw);
    if (n != m->nnodes) { /* cannot happen: the construction's count */
        free(id);
        cl_defect_mesh_free(m);
        return CL_ENOMEM;
    }
    for (size_t k = 0; k < n; k++) cl_sphere_basis(m->x + 3 * k, m->e1 + 3 * k, m->e2 + 3 * k);
    size_t nf = 0;
    for (int t = 0; t < 20; t++) {
        size_t b = (size_t)t * per;
        for (int i = 0; i < f; i++)
            for (int j = 0; i + j < f; j++) {
                uint32_t up[3] = {(uint32_t)id[b + tri_index(f, i, j)],
                                  (uint32_t)id[b + tri_index(f, i + 1, j)],
                                  (uint32_t)id[b + tri_index(f, i, j + 1)]};
                memcpy(m->face + 3 * nf++, up, sizeof up);
                if (i + j + 2 <= f) {
                    uint32_t dn[3] = {(uint32_t)id[b + tri_index(f, i + 1, j)],
                                      (uint32_t)id[b + tri_index(f, i + 1, j + 1)],
                                      (uint32_t)id[b + tri_index(f, i, j + 1)]};
                    memcpy(m->face + 3 * nf++, dn, sizeof dn);
                }
            }
    }
    free(id);
    /* counterclockwise seen from outside */
    for (size_t k = 0; k < nf; k++) {
        uint32_t *v = m->face + 3 * k;
        const double *a = m->x + 3 * v[0], *b = m->x + 3 * v[1], *c = m->x + 3 * v[2];
        double ab[3], ac[3], nrm[3];
        cl_sub(b, a, ab);
        cl_sub(c, a, ac);
        cl_cross(ab, ac, nrm);
        if (cl_dot(nrm, a) < 0) {
            uint32_t s = v[1];
            v[1] = v[2];
            v[2] = s;
        }
    }
    return 0;
}
