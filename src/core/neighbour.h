/* neighbour.h: Verlet neighbour lists with a skin, kept up to date cell by
 * cell. Built in O(N) from a uniform grid of bins (2D on the plane, periodic
 * in y for the channel, 3D for the sphere), then refreshed locally: only the
 * cells that moved or grew too far get their pairs found again.
 *
 * Every cell has a reference backbone: where it was when its pairs were last
 * found. The list holds (at least) every pair whose reference backbones are
 * within d0 + skin of each other. While each tip of each cell stays within
 * skin/2 of its reference tip, every point of a backbone stays within skin/2
 * of its reference, so two cells can only touch (come within d0) when their
 * references are within d0 + skin, that is, when the pair is listed. A cell
 * whose tip moves further (by motion or growth) is refreshed: its pairs are
 * dropped, its reference becomes its current backbone, and its partners are
 * found again against the other cells' references, through the grid. No other
 * cell's pairs change, so the cost is that of the cells that moved, not of the
 * colony. The whole list is built again only when many cells moved at once,
 * when dropped pairs make up half of the arrays, when a reference outgrows the
 * bins, or after a removal (a channel's outlet renumbers cells).
 *
 * A division does not need a refresh: both daughters lie inside their
 * mother's backbone, so their references are the matching pieces of hers;
 * the first daughter keeps those of her mother's pairs whose references are
 * within reach of her own, the second gets copies of those within reach of
 * hers, plus the pair of the two. Each cell's pairs are linked (adjacency
 * lists) for these patches; dropped pairs are marked dead in place.
 *
 * The skin is the scene's at the start. Where tips cross half of it every
 * few steps (the jitter of cells packed deep in a large colony, or a fast
 * drift) the refreshes cost more than the contacts; every CL_NL_WINDOW
 * updates the list weighs its upkeep against the pairs it lists and widens
 * the skin a level (a build) or narrows it back toward the scene's.
 *
 * What the list holds besides the pairs in contact, and in which order, is
 * not reproducible (it depends on when cells were refreshed): force loops
 * must sum in a way that does not depend on it (effects/contact.c sums
 * exactly, in fixed point). */
#ifndef CL_NEIGHBOUR_H
#define CL_NEIGHBOUR_H
#include "cells.h"
#include <math.h>
#include <stdint.h>

#define CL_NL_DEAD 0x80000000u /* set in pair_i and pair_j of a pair no longer listed */
#define CL_NL_END UINT32_MAX

/* Pairs found and not yet listed (one such list per thread). */
typedef struct {
    uint32_t *ij; /* pairs (ij[2k], ij[2k + 1]) */
    size_t n, cap;
    uint64_t tests; /* reference pairs tested for reach, ever */
    /* each thread counts into its own cache line: two threads' counts in
     * one line would pass it between their cores on every test */
    unsigned char apart[96];
} cl_nl_found;
#define CL_NL_FOUND_MAX 16 /* threads that find pairs at once */
#define CL_NL_CHUNK 1024 /* pair slots per chunk of the live counts */
#define CL_NL_WINDOW 128 /* updates over which the skin's upkeep is weighed */

typedef struct cl_nlist {
    double skin, d0;
    /* the skin in use is skin_min (the scene's) times 1.25^skin_level, the
     * level (0 ... skin_levels) chosen by cl_nlist_update; skin_levels = 0
     * keeps the scene's skin */
    double skin_min;
    int skin_level, skin_levels;
    int dim3; /* bin in 3D (sphere) instead of x-y */
    int periodic_y;
    double period_y;
    int local; /* refresh moved cells one by one (1, the default) or rebuild all (0) */
    uint32_t *pair_i,
        *pair_j; /* pair p joins cells pair_i[p] and pair_j[p] (with CL_NL_DEAD set: gone) */
    uint32_t *next_i, *next_j; /* the next pair in the adjacency list of pair_i[p], of pair_j[p] */
    uint32_t *head; /* per cell: its first pair, or CL_NL_END */
    uint32_t *chunk_live; /* live pairs in slots [k CL_NL_CHUNK, (k + 1) CL_NL_CHUNK) */
    size_t npairs, ndead, cap_pairs, cap_cells;
    /* per cell, its reference backbone: both tips (6n: +h then -h), and the
     * same as centre (3n), unit axis (3n) and half length (n) */
    double *tip0, *xr, *ur, *hr;
    /* the grid of the last build: bins hold cells by their reference centre
     * (clamped to the grid), each bin a doubly linked list */
    double lo[3], bsize[3], lbin; /* lbin: the longest reference backbone the bins allow */
    long nb[3];
    uint32_t *bin_head, *bin_next, *bin_prev, *bin_of;
    size_t cap_bins;
    uint32_t *bin_order; /* cells in bin order at the last build (for the spatial sort) */
    uint32_t *movers; /* scratch: the cells to refresh */
    unsigned char *moved; /* scratch: 1 for a mover while refreshing together, else 0 */
    cl_nl_found found[CL_NL_FOUND_MAX];
    uint64_t builds, patches, refreshes, together; /* together: rounds refreshed on threads */
    uint64_t compactions; /* times the dead pairs were squeezed out */
    /* the current window of updates for the skin's choice: updates in it,
     * the live pairs summed over them (what the contact loop goes
     * through), and the reach tests the updates made (refreshes and the
     * builds they needed) */
    uint64_t window_updates, window_pairs, window_tests;
    uint64_t widened, narrowed; /* the skin's changes */
} cl_nlist;

/* Minimum-image displacement in a direction of period L. */
static inline double cl_min_image(double d, double L) { return d - L * nearbyint(d / L); }

void cl_nlist_init(cl_nlist *nl, double d0, double skin, int dim3, int periodic_y, double period_y);
/* Builds the whole list from the current backbones. */
int cl_nlist_build(cl_nlist *nl, const cl_cells *c);
/* True when some tip moved more than skin/2 from its reference. */
int cl_nlist_stale(const cl_nlist *nl, const cl_cells *c);
/* Brings the list up to date: refreshes each cell whose tip moved more than
 * skin/2 from its reference (or builds the whole list when that is cheaper),
 * and every CL_NL_WINDOW updates chooses the skin again (a new skin means a
 * build). Returns -1 when out of memory. */
int cl_nlist_update(cl_nlist *nl, const cl_cells *c);
/* Sets the skin to the scene's times 1.25^level, level clamped to
 * 0 ... skin_levels (a resumed run takes the level it had); the next build
 * takes it up. */
void cl_nlist_set_skin_level(cl_nlist *nl, int level);
/* After cell i divided into daughters at i (toward +u) and m (toward -u):
 * h is the mother's half length and d0 the diameter. */
int cl_nlist_divided(cl_nlist *nl, const cl_cells *c, size_t i, size_t m, double h);

/* The first pair slot of share t of nt (t = nt: the end): contiguous
 * shares of the slots whose numbers of live pairs differ by at most one,
 * however the dropped pairs lie (found through the counts per chunk). */
size_t cl_nlist_share_start(const cl_nlist *nl, int t, int nt);

void cl_nlist_free(cl_nlist *nl);
#endif
