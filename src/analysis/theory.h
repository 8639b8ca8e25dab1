/* theory.h: the strain-element theory (docs/model.md, "Theory").
 *
 * For an incompressible colony growing at rate k, each geometry has a
 * velocity profile and a net strain-rate tensor E (diagonal in the
 * geometry's basis). With a measured rho_dot/rho, k is replaced by
 * k_eff = k_g - rho_dot/rho. The strain balance E = <eps> + D, with
 * D = -(rho_dot / 2 rho) I and <eps> ~ <G> = k_g diag((1+S)/2, (1-S)/2),
 * predicts the order parameter along the first basis vector:
 *     <S> = 2 (E_11 / k_g + gamma) - 1,   gamma = (rho_dot / 2 rho) / k_g.
 * The prediction holds only where no component of E is negative. */
#ifndef CL_THEORY_H
#define CL_THEORY_H

typedef enum { CL_GEOM_UNCONFINED, CL_GEOM_CHANNEL, CL_GEOM_INWARD, CL_GEOM_SPHERE } cl_geometry;

typedef struct {
    double coord; /* r (um), x (um) or theta (rad) */
    double velocity; /* v_r, v_x (um/h) or theta_dot (1/h) */
    double e11, e22; /* net strain rate E in the basis (r,theta), (x,y) or (theta,phi), 1/h */
    double s_pred; /* predicted <S> along the first basis vector */
    int valid; /* no component of E is negative */
} cl_theory_point;

/* k_g: growth constant; rho_rate: rho_dot/rho (0 for incompressible);
 * wall_radius: the inward geometry's R (unused otherwise). */
cl_theory_point cl_theory_at(cl_geometry g, double coord, double k_g, double rho_rate,
                             double wall_radius);
const char *cl_geometry_name(cl_geometry g);

/* What a run gives the theory besides its rates: its geometry and lengths
 * (um), as its scene has them, and for a free colony the radius it reached. */
typedef struct {
    cl_geometry geometry;
    double sphere_radius; /* the sphere's R */
    double wall_radius; /* the inward geometry's wall R */
    double outlet; /* the channel's outlets, at x = +-outlet */
    double colony_radius; /* unconfined: the outer edge of the last analysed frame's occupied
                             rings; 0 when unknown */
} cl_theory_run;

/* The length a geometry's profile spans (the sphere's radius, the wall's,
 * the channel's outlet x_o, the colony's radius) in run r; 0 when g is not
 * the run's geometry or the run does not give it. */
double cl_theory_run_length(cl_geometry g, const cl_theory_run *r);
/* A free colony's radius from the rings of an analysed frame: the outer
 * edge of the outermost ring with cells (centres r[k], k < n, evenly
 * spaced; cells[k] cells in ring k); 0 when no ring has cells. */
double cl_theory_colony_radius(const double *r, const double *cells, int n);
#endif
