/* neighbour.h: Verlet neighbour lists with a skin, built in O(N) from a
 * uniform grid of bins (2D on the plane, periodic in y for the channel,
 * 3D for the sphere), and patched in O(degree) when cells divide or leave.
 *
 * The list holds pairs of cells whose backbones were within d0 + skin at
 * the last build. A pair can only come into contact after one of its tips
 * has moved by more than skin/2, so the list is rebuilt when the largest tip
 * displacement since the build exceeds skin/2. A division does not need a
 * rebuild: both daughters lie inside their mother's backbone, so her pairs
 * become the first daughter's, copies of them the second's, plus the pair of
 * the two; their reference tips are the matching points of the mother's.
 * Pairs of the first daughter that are out of reach now are marked dead.
 * Each cell's pairs are linked (adjacency lists) for these patches. A removal
 * (a channel's outlet) renumbers cells; the list is rebuilt after it.
 *
 * What the list holds besides the pairs in contact, and in which order, is
 * not reproducible (it depends on when it was rebuilt): force loops must sum
 * in a way that does not depend on it (effects/contact.c sums exactly, in
 * fixed point). */
#ifndef CL_NEIGHBOUR_H
#define CL_NEIGHBOUR_H
#include "cells.h"
#include <math.h>
#include <stdint.h>

#define CL_NL_DEAD 0x80000000u /* set in pair_i and pair_j of a pair no longer listed */
#define CL_NL_END UINT32_MAX

typedef struct cl_nlist {
    double skin, d0;
    int dim3;            /* bin in 3D (sphere) instead of x-y */
    int periodic_y;
    double period_y;
    uint32_t *pair_i, *pair_j; /* pair p joins cells pair_i[p] and pair_j[p] (with CL_NL_DEAD set: gone) */
    uint32_t *next_i, *next_j; /* the next pair in the adjacency list of pair_i[p], of pair_j[p] */
    uint32_t *head;            /* per cell: its first pair, or CL_NL_END */
    size_t npairs, cap_pairs, cap_cells;
    double *tip0;        /* 6n: both tips of every cell at the last build (+h then -h) */
    uint32_t *bin_of, *bin_order, *bin_start;
    size_t cap_bins;
    uint64_t builds, patches;
} cl_nlist;

/* Minimum-image displacement in a direction of period L. */
static inline double cl_min_image(double d, double L) { return d - L * nearbyint(d / L); }

void cl_nlist_init(cl_nlist *nl, double d0, double skin, int dim3, int periodic_y, double period_y);
int cl_nlist_build(cl_nlist *nl, const cl_cells *c);
/* True when some tip moved more than skin/2 since the last build. */
int cl_nlist_stale(const cl_nlist *nl, const cl_cells *c);
/* After cell i divided into daughters at i (toward +u) and m (toward -u):
 * h is the mother's half length and d0 the diameter. */
int cl_nlist_divided(cl_nlist *nl, const cl_cells *c, size_t i, size_t m, double h);

void cl_nlist_free(cl_nlist *nl);
#endif
