#include "cells.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define GROW(ptr, count) do { void *p_ = realloc((ptr), (count) * sizeof *(ptr)); if (!p_) return -1; (ptr) = p_; } while (0)

int cl_cells_reserve(cl_cells *c, size_t cap)
{
    if (cap <= c->cap) return 0;
    GROW(c->id, cap); GROW(c->parent, cap);
    GROW(c->x, 3 * cap); GROW(c->u, 3 * cap);
    GROW(c->l, cap); GROW(c->g, cap); GROW(c->birth, cap);
    GROW(c->f, 3 * cap); GROW(c->t, 3 * cap);
    GROW(c->v, 3 * cap); GROW(c->w, 3 * cap);
    GROW(c->va, 3 * cap); GROW(c->wa, 3 * cap);
    c->cap = cap;
    return 0;
}

size_t cl_cells_push(cl_cells *c, uint64_t id, uint64_t parent, const double x[3], const double u[3],
                     double l, double g, double birth)
{
    if (c->n == c->cap && cl_cells_reserve(c, c->cap ? 2 * c->cap : 64) != 0) return (size_t)-1;
    size_t i = c->n++;
    c->id[i] = id; c->parent[i] = parent;
    memcpy(c->x + 3 * i, x, 3 * sizeof *x);
    memcpy(c->u + 3 * i, u, 3 * sizeof *u);
    c->l[i] = l; c->g[i] = g; c->birth[i] = birth;
    memset(c->f + 3 * i, 0, 3 * sizeof *c->f);
    memset(c->t + 3 * i, 0, 3 * sizeof *c->t);
    memset(c->v + 3 * i, 0, 3 * sizeof *c->v);
    memset(c->w + 3 * i, 0, 3 * sizeof *c->w);
    memset(c->va + 3 * i, 0, 3 * sizeof *c->va);
    memset(c->wa + 3 * i, 0, 3 * sizeof *c->wa);
    return i;
}

void cl_cells_remove(cl_cells *c, size_t i)
{
    size_t last = c->n - 1;
    if (i != last) {
        c->id[i] = c->id[last]; c->parent[i] = c->parent[last];
        memcpy(c->x + 3 * i, c->x + 3 * last, 3 * sizeof *c->x);
        memcpy(c->u + 3 * i, c->u + 3 * last, 3 * sizeof *c->u);
        memcpy(c->f + 3 * i, c->f + 3 * last, 3 * sizeof *c->f);
        memcpy(c->t + 3 * i, c->t + 3 * last, 3 * sizeof *c->t);
        memcpy(c->v + 3 * i, c->v + 3 * last, 3 * sizeof *c->v);
        memcpy(c->w + 3 * i, c->w + 3 * last, 3 * sizeof *c->w);
        memcpy(c->va + 3 * i, c->va + 3 * last, 3 * sizeof *c->va);
        memcpy(c->wa + 3 * i, c->wa + 3 * last, 3 * sizeof *c->wa);
        c->l[i] = c->l[last]; c->g[i] = c->g[last]; c->birth[i] = c->birth[last];
    }
    c->n = last;
}

void cl_cells_free(cl_cells *c)
{
    free(c->id); free(c->parent); free(c->x); free(c->u); free(c->l); free(c->g); free(c->birth);
    free(c->f); free(c->t); free(c->v); free(c->w); free(c->va); free(c->wa);
    memset(c, 0, sizeof *c);
}

double cl_cell_area(double l, double d0) { return l * d0 + 0.25 * M_PI * d0 * d0; }

static int permute_array(void *arr, size_t width, size_t n, const uint32_t *order, void *tmp)
{
    char *a = arr, *t = tmp;
    for (size_t k = 0; k < n; k++) memcpy(t + k * width, a + (size_t)order[k] * width, width);
    memcpy(a, t, n * width);
    return 0;
}

int cl_cells_permute(cl_cells *c, const uint32_t *order)
{
    void *tmp = malloc((c->n ? c->n : 1) * 3 * sizeof(double));
    if (!tmp) return -1;
    permute_array(c->id, sizeof *c->id, c->n, order, tmp);
    permute_array(c->parent, sizeof *c->parent, c->n, order, tmp);
    permute_array(c->x, 3 * sizeof *c->x, c->n, order, tmp);
    permute_array(c->u, 3 * sizeof *c->u, c->n, order, tmp);
    permute_array(c->l, sizeof *c->l, c->n, order, tmp);
    permute_array(c->g, sizeof *c->g, c->n, order, tmp);
    permute_array(c->birth, sizeof *c->birth, c->n, order, tmp);
    permute_array(c->f, 3 * sizeof *c->f, c->n, order, tmp);
    permute_array(c->t, 3 * sizeof *c->t, c->n, order, tmp);
    permute_array(c->v, 3 * sizeof *c->v, c->n, order, tmp);
    permute_array(c->w, 3 * sizeof *c->w, c->n, order, tmp);
    permute_array(c->va, 3 * sizeof *c->va, c->n, order, tmp);
    permute_array(c->wa, 3 * sizeof *c->wa, c->n, order, tmp);
    free(tmp);
    return 0;
}
