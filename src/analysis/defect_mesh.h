/* defect_mesh.h: the meshes on which the director field's defects are
 * counted (docs/model.md, "Topological defects"): a square grid on the
 * plane z = 0 and a subdivided icosahedron projected onto a sphere centred
 * at the origin. Every node has an orthonormal tangent frame (e1, e2) with
 * e1 x e2 along the outward normal (+z on the plane): (x-hat, y-hat) on the
 * plane, (theta-hat, phi-hat) on the sphere (core/surface.h, its limit along
 * phi = 0 at a pole). Every face lists its nodes counterclockwise seen from
 * outside. */
#ifndef CL_DEFECT_MESH_H
#define CL_DEFECT_MESH_H
#include <stddef.h>
#include <stdint.h>

typedef struct {
    double R; /* the sphere's radius; 0 on the plane */
    size_t nnodes, nfaces;
    int nv; /* nodes per face: 4 (squares) or 3 (triangles) */
    double *x; /* 3 per node, on the surface */
    double *e1, *e2; /* the tangent frame, 3 each per node */
    uint32_t *face; /* nv per face */
    size_t nx, ny; /* the plane's grid: node (i, j) is j nx + i */
} cl_defect_mesh;

/* A square grid of spacing h whose nodes cover [lo, hi] (x and y), centred
 * on it. 0, or CL_ENOMEM (m left empty). */
int cl_defect_mesh_grid(cl_defect_mesh *m, const double lo[2], const double hi[2], double h);
/* The icosahedron's edges cut into f pieces, projected onto the sphere of
 * radius R: 10 f^2 + 2 nodes, 20 f^2 triangles. 0, or CL_ENOMEM. */
int cl_defect_mesh_icosphere(cl_defect_mesh *m, double R, int f);
/* The f whose mean edge is closest to, and not longer than, h. */
int cl_icosphere_frequency(double R, double h);
void cl_defect_mesh_free(cl_defect_mesh *m);
#endif
