/* cells.c: the cell arrays (cells.h). Every operation over all fields is
 * written from cell_fields.def, and a static check holds each field to
 * uint64_t or double, the only types the writers know. Capacity doubles from
 * 64; a failed reserve leaves the cells as they were (some arrays perhaps
 * larger). No bounds are checked: indices and the order passed in are trusted. */
#include "cells.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Each function that goes over every field includes cell_fields.def with
 * CL_CELL_FIELD defined as its per-field statement. */
#define IS_U64(ctype) _Generic((ctype)0, uint64_t : 1, default : 0)

const cl_cell_field cl_cell_fields[CL_NCELL_FIELDS] = {
#define CL_CELL_FIELD(name, ctype, comp, flags, ckpt, elem, unit, doc) \
    [CL_CELL_F_##name] = {#name, ckpt, elem, unit, doc, flags, comp, sizeof(ctype), IS_U64(ctype)},
#include "cell_fields.def"
#undef CL_CELL_FIELD
};

/* Only the two value types the writers know. */
#define CL_CELL_FIELD(name, ctype, comp, flags, ckpt, elem, unit, doc) \
    _Static_assert(_Generic((ctype)0, uint64_t : 1, double : 1, default : 0), #name ": type");
#include "cell_fields.def"
#undef CL_CELL_FIELD

void *cl_cells_array(const cl_cells *c, int k)
{
    switch (k) {
#define CL_CELL_FIELD(name, ctype, comp, flags, ckpt, elem, unit, doc) \
    case CL_CELL_F_##name:                                             \
        return c->name;
#include "cell_fields.def"
#undef CL_CELL_FIELD
        default: return NULL;
    }
}

static size_t field_width(int k) { return (size_t)cl_cell_fields[k].comp * cl_cell_fields[k].size; }

void cl_cells_copy(cl_cells *dst, const cl_cells *src, unsigned flags)
{
    if (src->n == 0) return;
    for (int k = 0; k < CL_NCELL_FIELDS; k++)
        if (cl_cell_fields[k].flags & flags)
            memcpy(cl_cells_array(dst, k), cl_cells_array(src, k), src->n * field_width(k));
}

#define GROW(ptr, count)                                    \
    do {                                                    \
        void *p_ = realloc((ptr), (count) * sizeof *(ptr)); \
        if (!p_) return -1;                                 \
        (ptr) = p_;                                         \
    } while (0)

int cl_cells_reserve(cl_cells *c, size_t cap)
{
    if (cap <= c->cap) return 0;
#define CL_CELL_FIELD(name, ctype, comp, flags, ckpt, elem, unit, doc) GROW(c->name, (comp)*cap);
#include "cell_fields.def"
#undef CL_CELL_FIELD
    c->cap = cap;
    return 0;
}

size_t cl_cells_push(cl_cells *c, uint64_t id, uint64_t parent, const double x[3],
                     const double u[3], double l, double g, double birth)
{
    if (c->n == c->cap && cl_cells_reserve(c, c->cap ? 2 * c->cap : 64) != 0) return (size_t)-1;
    size_t i = c->n++;
#define CL_CELL_FIELD(name, ctype, comp, flags, ckpt, elem, unit, doc) \
    memset(c->name + (comp)*i, 0, (comp) * sizeof *c->name);
#include "cell_fields.def"
#undef CL_CELL_FIELD
    c->id[i] = id;
    c->parent[i] = parent;
    memcpy(c->x + 3 * i, x, 3 * sizeof *x);
    memcpy(c->u + 3 * i, u, 3 * sizeof *u);
    c->l[i] = l;
    c->g[i] = g;
    c->birth[i] = birth;
    return i;
}

void cl_cells_remove(cl_cells *c, size_t i)
{
    size_t last = c->n - 1;
    if (i != last) {
#define CL_CELL_FIELD(name, ctype, comp, flags, ckpt, elem, unit, doc) \
    memcpy(c->name + (comp)*i, c->name + (comp)*last, (comp) * sizeof *c->name);
#include "cell_fields.def"
#undef CL_CELL_FIELD
    }
    c->n = last;
}

void cl_cells_free(cl_cells *c)
{
#define CL_CELL_FIELD(name, ctype, comp, flags, ckpt, elem, unit, doc) free(c->name);
#include "cell_fields.def"
#undef CL_CELL_FIELD
    memset(c, 0, sizeof *c);
}

double cl_cell_area(double l, double d0) { return l * d0 + 0.25 * M_PI * d0 * d0; }

static void permute_array(void *arr, size_t width, size_t n, const uint32_t *order, void *tmp)
{
    char *a = arr, *t = tmp;
    for (size_t k = 0; k < n; k++) memcpy(t + k * width, a + (size_t)order[k] * width, width);
    memcpy(a, t, n * width);
}

int cl_cells_permute(cl_cells *c, const uint32_t *order)
{
    size_t widest = 1;
    for (int k = 0; k < CL_NCELL_FIELDS; k++)
        if (field_width(k) > widest) widest = field_width(k);
    void *tmp = malloc((c->n ? c->n : 1) * widest);
    if (!tmp) return -1;
    if (c->n > 0)
        for (int k = 0; k < CL_NCELL_FIELDS; k++)
            permute_array(cl_cells_array(c, k), field_width(k), c->n, order, tmp);
    free(tmp);
    return 0;
}
