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
#endif
