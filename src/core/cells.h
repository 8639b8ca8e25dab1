/* cells.h: the colony's state as arrays (structure of arrays).
 * A division puts one daughter in the parent's slot and appends the other; a
 * removal moves the last cell into the gap; the simulation also reorders the
 * cells in space now and then for cache locality. Nothing computed depends
 * on the index order: ids (never reused) key random numbers, order force
 * sums and the digest.
 *
 * The per-cell arrays are declared once, in cell_fields.def; everything that
 * goes over all of them (growth, push, removal, reordering, freeing, the
 * checkpoint, the digest, the result's frames) is written from that list. */
#ifndef CL_CELLS_H
#define CL_CELLS_H
#include <stddef.h>
#include <stdint.h>

/* A field's flags (cell_fields.def says what each means). */
enum { CL_CELL_CKPT = 1u, CL_CELL_DIGEST = 2u, CL_CELL_RESULT = 4u };

typedef struct cl_cells {
    size_t n, cap;
#define CL_CELL_FIELD(name, ctype, comp, flags, ckpt, elem, unit, doc) ctype *name;
#include "cell_fields.def"
#undef CL_CELL_FIELD
} cl_cells;

/* The fields' indices into cl_cell_fields: CL_CELL_F_id, CL_CELL_F_x, ... */
enum {
#define CL_CELL_FIELD(name, ctype, comp, flags, ckpt, elem, unit, doc) CL_CELL_F_##name,
#include "cell_fields.def"
#undef CL_CELL_FIELD
    CL_NCELL_FIELDS
};

/* One field's description, for code that goes over the fields at run time
 * (the checkpoint and result writers). */
typedef struct {
    const char *name, *ckpt, *elem, *unit, *doc;
    unsigned flags;
    int comp; /* values per cell */
    size_t size; /* bytes per value */
    int is_u64; /* uint64_t values; otherwise double */
} cl_cell_field;

extern const cl_cell_field cl_cell_fields[CL_NCELL_FIELDS];

/* The array of field k (an index from the enum above). */
void *cl_cells_array(const cl_cells *c, int k);
/* Copies src's n cells, in every field with one of flags, into the first
 * slots of dst (which has room for them); dst->n is left to the caller. */
void cl_cells_copy(cl_cells *dst, const cl_cells *src, unsigned flags);

int cl_cells_reserve(cl_cells *c, size_t cap);
/* Appends a cell; returns its index, or (size_t)-1 when out of memory.
 * Its fields not given here start at zero. */
size_t cl_cells_push(cl_cells *c, uint64_t id, uint64_t parent, const double x[3],
                     const double u[3], double l, double g, double birth);
void cl_cells_remove(cl_cells *c, size_t i);
/* Reorders the cells: new index k holds the cell that was at order[k]. */
int cl_cells_permute(cl_cells *c, const uint32_t *order);
void cl_cells_free(cl_cells *c);
/* Lengthwise cross-sectional area of a cell: l d0 + pi d0^2 / 4. */
double cl_cell_area(double l, double d0);
#endif
