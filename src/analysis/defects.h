/* defects.h: topological defects of the cells' nematic director field
 * (docs/model.md, "Topological defects"), on the plane z = 0 or on a sphere
 * of radius R centred at the origin.
 *
 * From the cells (centres x_i, unit axes u_i tangent to the surface, areas
 * a_i) the director is coarse-grained at the nodes of a mesh (defect_mesh.h):
 * Q = sum_i w_i a_i (u_i u_i^T - P/2) / sum_i w_i a_i over the cells within
 * r_c of the node (geodesic distance s on the sphere), w = (1 - (s/r_c)^2)^2,
 * each u_i parallel-transported along the geodesic into the node's tangent
 * plane. A node is defined where its covered fraction sum_i w_i a_i /
 * integral(w dA over the disc) reaches cover_min. theta (mod pi) is the
 * director's angle from the node's e1 toward e2, S = 2 |eigenvalue of Q|.
 *
 * Each face whose nodes are all defined gets the charge
 *   q = (sum_edges wrap(theta_j - theta_i - rho_ij) + Omega) / 2 pi,
 * wrap into (-pi/2, pi/2], rho_ij the angle of node i's e1 after parallel
 * transport to node j, in j's frame, Omega the face's spherical excess
 * (rho and Omega are zero on the plane). Faces with q (rounded to a half)
 * nonzero are the local defects; those within d_merge of each other are
 * merged (connected components), and a component whose charges cancel is
 * annihilated. A +1/2 defect's comet direction is the direction of div Q,
 * found from the director on a ring of radius r_ring about it; a +1 defect
 * is an aster, a vortex or a spiral by the mean angle between the director
 * and the ring's radius.
 *
 * Pure functions of their input, which they only read; results do not
 * depend on the cells' order (the cells are put in a canonical order first),
 * bit for bit. */
#ifndef CL_DEFECTS_H
#define CL_DEFECTS_H
#include "../core/sim.h"
#include "../core/table.h"
#include "defect_mesh.h"
#include <stddef.h>
#include <stdint.h>

/* Switches for the tests only: drop the sphere's transport angle rho_ij or
 * its spherical excess Omega from the charge (the results are then wrong). */
enum { CL_DEFECT_DROP_TRANSPORT = 1u, CL_DEFECT_DROP_EXCESS = 2u };

/* A +1 defect's kind (0 for other charges, or when too little of its ring
 * was defined). */
enum {
    CL_DEFECT_UNCLASSIFIED = 0,
    CL_DEFECT_ASTER = 1,
    CL_DEFECT_VORTEX = 2,
    CL_DEFECT_SPIRAL = 3
};

typedef struct {
    double R; /* the sphere's radius; 0: the plane z = 0 */
    double r_c; /* coarse-graining radius, um */
    double h; /* mesh spacing (on the sphere the icosphere's mean edge, at most h), um */
    double cover_min; /* the area threshold: least covered fraction of a node's disc */
    double d_merge; /* local defects closer than this are merged, um */
    double r_ring; /* radius of the ring that orients and classifies defects, um */
    double tol; /* largest distance of a charge from a multiple of 1/2 that passes */
    unsigned drop; /* CL_DEFECT_DROP_*: tests only, 0 otherwise */
} cl_defect_params;

/* The defaults for cells of diameter d0 (docs/model.md): r_c = 3 d0,
 * h = r_c/2, cover_min = 1/2, d_merge = r_c, r_ring = r_c, tol = 0.01. */
cl_defect_params cl_defect_params_default(double d0, double R);

/* Defects as points, one row each. */
typedef struct {
    size_t n;
    double *x, *y, *z; /* position on the surface */
    double *q; /* charge, a multiple of 1/2 */
    double *S; /* local order (mean of the nodes' S) */
    double *psi; /* +1/2: comet direction, angle from e1 toward e2 at the point
                    ((x-hat, y-hat) on the plane, (theta-hat, phi-hat) on the
                    sphere); NaN for other charges */
    double *px, *py, *pz; /* the comet direction as a unit vector; NaN else */
    double *spiral; /* +1: mean angle of the director from the radius, (-pi/2, pi/2]; NaN else */
    int64_t *kind; /* CL_DEFECT_ASTER, ... for +1; 0 else */
    int64_t *members; /* local defects merged into it (1 in the local list) */
} cl_defect_list;

typedef struct {
    cl_defect_mesh mesh;
    double *theta, *S, *cover; /* per node; theta and S NaN where undefined */
    double *q; /* per face, the raw charge; NaN where a node is undefined */
    cl_defect_list local; /* faces with a nonzero charge, in the mesh's order */
    cl_defect_list merged; /* components, ordered by their first local defect */
    size_t ndefined; /* nodes defined */
    size_t ncharged; /* faces with a charge */
    size_t noff; /* charges farther than tol from a multiple of 1/2 (0 when all is well) */
    double max_dev; /* the largest distance from a multiple of 1/2 */
    double total; /* sum of the raw charges */
    double boundary; /* winding around the charged region's boundary, plus its excess, / 2 pi */
    size_t nannihilated; /* components whose charges cancelled */
    int complete; /* every node defined */
    int ok; /* noff == 0, total == boundary and, on a complete sphere, total == 2 (to 1e-6) */
} cl_defects;

/* Finds the defects of n cells (x and u 3 per cell, a one) into *d, which
 * it overwrites. 0, or CL_ENOMEM (d left empty). */
int cl_defects_find(cl_defects *d, const cl_defect_params *p, size_t n, const double *x,
                    const double *u, const double *a);
void cl_defects_free(cl_defects *d);
/* The defaults for a simulation (its d0 and, on a sphere, its radius). */
cl_defect_params cl_defect_params_of_sim(const cl_sim *s);
/* The parameters a scene asks for (analysis.defects; each key not given, or
 * 0, its default for the simulation's d0 as above, the spacing, merge and
 * ring distances from the radius chosen). */
cl_defect_params cl_defect_params_of_scene(const cl_sim *s);
/* cl_defects_find on a simulation's cells, each of area cl_cell_area(l, d0). */
int cl_defects_of_sim(cl_defects *d, const cl_defect_params *p, const cl_sim *s);

/* The two lists as tables pointing into d: "defects_local" and "defects"
 * (x, y, z, q, S, psi, px, py, pz, spiral, kind, members), with the checks
 * (noff, max_dev, total, boundary, nannihilated, complete, ok) and the
 * parameters as attributes of both. */
void cl_defects_tables(const cl_defects *d, const cl_defect_params *p, cl_table *local,
                       cl_table *merged);

/* The pieces, for tests and other callers. */
/* An angle difference of nematic directors, wrapped into (-pi/2, pi/2]. */
double cl_nematic_wrap(double a);
/* v (tangent at unit normal a) parallel-transported along the geodesic to
 * unit normal b: the rotation about a x b that takes a to b. */
void cl_sphere_transport(const double a[3], const double b[3], const double v[3], double out[3]);
/* The spherical excess of the triangle of unit vectors a, b, c, positive
 * when counterclockwise seen from outside. */
double cl_spherical_excess(const double a[3], const double b[3], const double c[3]);
#endif
