/* cells.h: the colony's state as arrays (structure of arrays).
 * A division puts one daughter in the parent's slot and appends the other; a
 * removal moves the last cell into the gap; the simulation also reorders the
 * cells in space now and then for cache locality. Nothing computed depends
 * on the index order: ids (never reused) key random numbers, order force
 * sums and the digest. */
#ifndef CL_CELLS_H
#define CL_CELLS_H
#include <stddef.h>
#include <stdint.h>

typedef struct cl_cells {
    size_t n, cap;
    uint64_t *id, *parent;
    double *x, *u;          /* 3n: centre, unit axis */
    double *l, *g, *birth;  /* backbone length, growth rate, birth time */
    double *f, *t;          /* 3n: force and torque accumulators of the current step */
    double *v, *w;          /* 3n: velocity and angular velocity of the last step */
    double *va, *wa;        /* 3n: their running averages (effects/velocity_average.c) */
} cl_cells;

int cl_cells_reserve(cl_cells *c, size_t cap);
/* Appends a cell; returns its index, or (size_t)-1 when out of memory. */
size_t cl_cells_push(cl_cells *c, uint64_t id, uint64_t parent, const double x[3], const double u[3],
                     double l, double g, double birth);
void cl_cells_remove(cl_cells *c, size_t i);
/* Reorders the cells: new index k holds the cell that was at order[k]. */
int cl_cells_permute(cl_cells *c, const uint32_t *order);
void cl_cells_free(cl_cells *c);
/* Lengthwise cross-sectional area of a cell: l d0 + pi d0^2 / 4. */
double cl_cell_area(double l, double d0);
#endif
