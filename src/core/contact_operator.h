/* contact_operator.h: the contacts' linearisation (contact_report.h) as an
 * operator on the cells' moves. With q a move (per cell a displacement and
 * a rotation, 6 unknowns), mu the mobilities (translation 1/(l zeta),
 * rotation 12/(l^3 zeta)), K = sum over contacts of k B^T B the normal
 * contact stiffness (B q the change of the contact's overlap under q) and
 * P the projection onto the confinement's motions (the plane's, or the
 * sphere's tangent plane), the operator is the symmetric form
 *     A = P mu^1/2 K mu^1/2 P.
 * Its eigenvalues are the relaxation rates of the linearised contacts: the
 * implicit step solves (I + dt A) y = dt mu^1/2 F with it, and an explicit
 * step is unstable past dt lambda_max(A) = 2 (guards.c estimates lambda_max).
 * Every sum is taken in 64-bit fixed point at a scale fitted to its
 * largest term, so results depend neither on the order of the contacts nor
 * on that of the cells in memory. */
#ifndef CL_CONTACT_OPERATOR_H
#define CL_CONTACT_OPERATOR_H
#include "contact_report.h"
#include <stddef.h>
#include <stdint.h>

typedef struct cl_sim cl_sim;

/* Per cell the square roots of the mobilities (mt, mr) and the
 * confinement's normal (nrm, 3 per cell), and the scratch apply needs: W
 * (6 per cell), g (one per contact) and acc (6 per cell). */
typedef struct {
    size_t n;
    double *mt, *mr, *nrm, *W, *g;
    int64_t *acc;
} cl_contact_op;

/* Doubles the operator's arrays take for n cells and m contacts (acc
 * counted in doubles' room). */
size_t cl_contact_op_size(size_t n, size_t m);
/* Points op's arrays into mem (cl_contact_op_size(n, m) doubles). */
void cl_contact_op_place(cl_contact_op *op, size_t n, size_t m, double *mem);
/* The mobilities and normals now of s's cells cells[0..op->n) (cells
 * NULL: its first op->n cells, in order). */
void cl_contact_op_setup(cl_contact_op *op, const cl_sim *s, const uint32_t *cells);
/* out = p + dt A p (plus_identity: the implicit step's matrix), else dt A p. */
void cl_contact_op_apply(const cl_contact_op *op, const cl_jacobian *jac, int plus_identity,
                         double dt, const double *p, double *out);
/* p onto the confinement's motions, in place. */
void cl_contact_op_project(const cl_contact_op *op, double *p);
/* The dot product of a and b (m entries), summed in fixed point. */
double cl_contact_op_dot(const double *a, const double *b, size_t m);
#endif
