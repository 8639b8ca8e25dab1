/* neighbour.h: Verlet neighbour lists with a skin, built in O(N) from a
 * uniform grid of bins (2D on the plane, periodic in y for the channel,
 * 3D for the sphere).
 *
 * The list holds each pair of cells whose backbones were within d0 + skin
 * at the last build once, the cell of lower id first. A pair can only come
 * into contact after one of its tips has moved by more than skin/2, so the
 * list is rebuilt when the largest tip displacement since the build exceeds
 * skin/2, and after any division or removal.
 *
 * Beside it, every cell's incident pairs sorted by the partner's id (inc):
 * force loops compute each pair once, then every cell sums its pairs in
 * ascending partner id. Pairs not in contact add nothing, so a cell's sums
 * do not depend on when the list was rebuilt, on what else it holds, nor on
 * where cells sit in memory. */
#ifndef CL_NEIGHBOUR_H
#define CL_NEIGHBOUR_H
#include "cells.h"
#include <math.h>
#include <stdint.h>

typedef struct cl_nlist {
    double skin, d0;
    int dim3;            /* bin in 3D (sphere) instead of x-y */
    int periodic_y;
    double period_y;
    uint32_t *pair_i;    /* pair p joins cells pair_i[p] and nbr[p], */
    uint32_t *nbr;       /* the one of lower id first */
    uint32_t *inc_start; /* n + 1 offsets into inc */
    uint32_t *inc;       /* (pair << 1) | side, side 1 when the cell is the pair's j */
    size_t nnbr, cap_nbr, cap_cells, cap_inc;
    double *tip0;        /* 6n: both tips of every cell at the last build */
    uint32_t *bin_of, *bin_order, *bin_start;
    size_t cap_bins;
    uint64_t builds;
} cl_nlist;

/* Minimum-image displacement in a direction of period L. */
static inline double cl_min_image(double d, double L) { return d - L * nearbyint(d / L); }

void cl_nlist_init(cl_nlist *nl, double d0, double skin, int dim3, int periodic_y, double period_y);
int cl_nlist_build(cl_nlist *nl, const cl_cells *c);
/* True when some tip moved more than skin/2 since the last build. */
int cl_nlist_stale(const cl_nlist *nl, const cl_cells *c);
void cl_nlist_free(cl_nlist *nl);
#endif
