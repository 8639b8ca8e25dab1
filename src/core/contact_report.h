/* contact_report.h: what the contact effects (effects/contact.c, wall.c)
 * report besides their forces, to whoever asked for it:
 *   - each cell's summed contact relaxation rate (1/h; guards.h says what
 *     it bounds), on the force evaluations that watch the contacts
 *     (s->watch_due). The force evaluation (stages.c) owns the buffer and
 *     folds its largest entry into s->watch.rate;
 *   - each contact's linearisation, while the implicit step asks for it
 *     (integrate_implicit.c owns the entries).
 * cl_sim holds only where to write (a cl_contact_report); effects reach it
 * through cl_sim_contact_rates, cl_sim_linearising and
 * cl_sim_record_contact (sim.h). */
#ifndef CL_CONTACT_REPORT_H
#define CL_CONTACT_REPORT_H
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

/* One contact's linearisation: the normal N (from j to i), the lever arms
 * from each centre to the contact point, and the stiffness k = dF/dh;
 * j = CL_JAC_WALL for the wall. */
#define CL_JAC_WALL UINT32_MAX
typedef struct {
    uint32_t i, j;
    double k, N[3], ri[3], rj[3];
} cl_jac_entry;

/* The linearisations recorded by one force evaluation. With a subset, only
 * those of the subset's cells, numbered in it (subset[cell], or
 * CL_JAC_OUTSIDE), and a contact with a cell outside it recorded as one
 * with a wall: the outside cell held still. The subset's operator is then
 * the principal submatrix of the whole colony's. */
#define CL_JAC_OUTSIDE UINT32_MAX
typedef struct cl_jacobian {
    cl_jac_entry *e;
    size_t n, cap;
    int failed; /* an entry did not fit in memory */
    const uint32_t *subset; /* per cell, its index in the subset; NULL: every cell */
} cl_jacobian;

typedef struct {
    double *rate; /* per cell, on watched evaluations; NULL when out of memory */
    size_t rate_cap;
    cl_jacobian *jac; /* where to record linearisations; NULL: nobody asked */
    cl_jacobian *record_next; /* the next force evaluation records into it (then NULL) */
} cl_contact_report;

static inline void cl_jacobian_add(cl_jacobian *J, uint32_t i, uint32_t j, double k,
                                   const double N[3], const double ri[3], const double rj[3])
{
    if (J->n == J->cap) {
        size_t cap = J->cap ? 2 * J->cap : 1024;
        cl_jac_entry *p = (cl_jac_entry *)realloc(J->e, cap * sizeof *p);
        if (!p) {
            J->failed = 1;
            return;
        }
        J->e = p;
        J->cap = cap;
    }
    cl_jac_entry *e = &J->e[J->n++];
    e->i = i;
    e->j = j;
    e->k = k;
    for (int d = 0; d < 3; d++) {
        e->N[d] = N[d];
        e->ri[d] = ri[d];
        e->rj[d] = rj ? rj[d] : 0.0;
    }
}
/* Contact (i, j) (j = CL_JAC_WALL: with the wall) into J, through its subset. */
static inline void cl_jacobian_record(cl_jacobian *J, uint32_t i, uint32_t j, double k,
                                      const double N[3], const double ri[3], const double rj[3])
{
    if (!J->subset) {
        cl_jacobian_add(J, i, j, k, N, ri, rj);
        return;
    }
    uint32_t a = J->subset[i], b = j == CL_JAC_WALL ? CL_JAC_OUTSIDE : J->subset[j];
    if (a != CL_JAC_OUTSIDE)
        cl_jacobian_add(J, a, b == CL_JAC_OUTSIDE ? CL_JAC_WALL : b, k, N, ri,
                        b == CL_JAC_OUTSIDE ? NULL : rj);
    else if (b != CL_JAC_OUTSIDE) { /* j alone inside: as seen from j, the normal reversed */
        const double Nj[3] = {-N[0], -N[1], -N[2]};
        cl_jacobian_add(J, b, CL_JAC_WALL, k, Nj, rj, NULL);
    }
}
#endif
