/* bubblecast: the energy model of inflation, the curvature kappa(P) of a long actuator
 * computed from its wall-thickness profile.
 *
 * A long tube with closed ends, bent to a uniform curvature kappa by an internal pressure
 * P. The thick lower part (the base) is a linear beam, E = 3 G; the thin upper wall (the
 * membrane) is an incompressible neo-Hookean membrane that inflates to a circular arc on
 * the chord between its clamped edges, its axial stretch set by the beam kinematics at its
 * current height. The membrane's law is the chain's (elastic.h: neo-Hookean by default,
 * Mooney-Rivlin, Gent, Ogden), W(lambda, mu, 1/(lambda mu)) at its hoop, axial and thickness
 * stretches; the base's strains are small and it stays a linear beam. The total potential
 * energy per unit length,
 *
 *     Pi = (E/2) (A_b eps^2 + I_b kappa^2) + sum_i V_i W(lambda_i, mu_i) - P V,
 *
 * (V the void volume per unit length, with the end caps) is minimised by Newton's method
 * over a few unknowns, with continuation in P and a clean stop at the limit point (the
 * pressure maximum where bending and membrane thinning run away), or at a given void volume
 * with P its Lagrange multiplier (a syringe pump), through and past that maximum. A
 * stiffening law (Gent, Ogden with alpha > 2) may make P rise again after the limit point, or
 * remove it. Three variants:
 *
 *   BC_ENERGY_BULGE        default: the section contracts laterally with the base's axial
 *                          strain, as an incompressible solid must (then V does not change
 *                          with eps and kappa to first order, and the bending is quadratic
 *                          in P); the membrane's thickness follows the profile, with a hoop
 *                          stretch per segment and each segment's axial stretch at its
 *                          current height in the bulge;
 *   BC_ENERGY_BULGE_RIGID  the same membrane on a base that does not contract laterally;
 *   BC_ENERGY_ARC          the simplest model on the paper's picture (its FEM shows the base
 *                          almost undeformed, the membrane stretched): a uniform membrane
 *                          h_f with one hoop stretch, its axial stretch at its reference
 *                          centroid, on a rigid base.
 *
 * In p = P R / (G h_f) and k = kappa R^2 / h_f the result depends on p alone as h_f/R -> 0
 * (the paper's collapse). Derivation, validation and the comparison with the paper's
 * scaling law (inflate.h): docs/models/inflate_energy.md. */
#ifndef BUBBLECAST_ENERGY_H
#define BUBBLECAST_ENERGY_H

#include "bubblecast/base.h"
#include "bubblecast/elastic.h"
#include "bubblecast/section.h"

#ifdef __cplusplus
extern "C" {
#endif

#define BC_ENERGY_MAX_SEGMENTS 32
#define BC_ENERGY_MAX_UNKNOWNS (BC_ENERGY_MAX_SEGMENTS + 2)

typedef enum bc_energy_variant {
    BC_ENERGY_BULGE = 0,       ///< incompressible base, graded membrane, axial stretch in the bulge
    BC_ENERGY_ARC = 1,         ///< the simple arc on a rigid base (no collapse; for comparison)
    BC_ENERGY_BULGE_RIGID = 2, ///< the bulge on a base that does not contract laterally
} bc_energy_variant;

/* Where the membrane ends and the base begins. */
typedef enum bc_energy_edge {
    BC_ENERGY_EDGE_THICKNESS = 0, ///< where h(psi) first reaches edge_ratio h(0)
    BC_ENERGY_EDGE_CAST = 1,      ///< the profile's psi* (profile->membrane_half_angle)
    BC_ENERGY_EDGE_ANGLE = 2,     ///< the half-angle edge_angle
} bc_energy_edge;

typedef struct bc_energy_def {
    int variant;        ///< bc_energy_variant, typ. BC_ENERGY_BULGE
    int edge;           ///< bc_energy_edge, typ. BC_ENERGY_EDGE_THICKNESS
    double edge_ratio;  ///< membrane edge where h = edge_ratio h(0) [-], typ. 3 (> 1)
    double edge_angle;  ///< membrane half-angle for BC_ENERGY_EDGE_ANGLE [rad], in (0, 3 pi/4]
    int segments;       ///< membrane segments of the bulge variants, typ. 12 (1..32); the arc
                        ///< has one. The error falls as segments^-2.
    double tolerance;   ///< relative Newton step at convergence [-], typ. 1e-10
    int max_iterations; ///< Newton iterations per solve, typ. 50
    bc_elastic elastic; ///< the membrane's law, typ. bc_elastic_default() (neo-Hookean). Only
                        ///< its shape is kept: Gent's Jm, Mooney-Rivlin's C10/G and C01/G,
                        ///< Ogden's mu_k/G and alpha_k, scaled at each call by the G passed.
                        ///< Mooney-Rivlin needs C10 or G (bc_elastic_resolve it first).
} bc_energy_def;

bc_energy_def bc_energy_def_default(void);

/* A profile prepared for the solver: section properties computed once (Gauss-Legendre
 * quadrature of the interpolated profile), so that a point costs only the Newton solve.
 * Plain data; the fields below the SI ones are the solver's, in units of R. */
typedef struct bc_energy_model {
    int variant;                ///< bc_energy_variant
    double radius;              ///< outer radius R [m]
    double membrane_thickness;  ///< h_f = h(0), the apex thickness, the scale of p and k [m]
    double membrane_half_angle; ///< psi_m, the membrane's half-angle [rad]
    double base_area;           ///< A_b, the solid outside |psi| < psi_m [m^2]
    double base_centroid_y;     ///< y_b, height of its centroid above the axis [m]
    double base_second_moment;  ///< I_b about its horizontal centroidal axis [m^4]
    double void_area;           ///< A_v [m^2]
    double void_first_moment;   ///< S_v, first moment of the void about y = y_b [m^3]
    double membrane_length;     ///< reference mid-surface length, edge to edge [m]
    double chord_half_width;    ///< half the distance between the membrane's edges [m]
    double chord_height;        ///< height of the edges above y_b [m]
    double tolerance;           ///< from the def [-]
    int max_iterations;         ///< from the def
    /* Solver data, lengths in units of R. */
    int segments;                              ///< membrane segments per half
    double seg_length[BC_ENERGY_MAX_SEGMENTS]; ///< reference length of segment i of a half [R]
    double seg_volume[BC_ENERGY_MAX_SEGMENTS]; ///< reference volume of the pair i, 2 h dl [R^2]
    double half_length;                        ///< sum of seg_length [R]
    double a, yc;                              ///< chord half-width, edge height - y_b [R]
    double theta0, area0;                      ///< reference arc's half-angle [rad], segment [R^2]
    double region_area, region_moment;         ///< void below the chord: area, moment [R^2, R^3]
    double arc_height;                         ///< arc variant: membrane centroid - y_b [R]
    double ab, ib;                             ///< A_b [R^2], I_b [R^4]
    bc_elastic law; ///< the membrane's law in units of its own G: shear_modulus = 1, c10, c01
                    ///< and mu_k divided by G [-]; jm, alpha_k as given
} bc_energy_model;

int bc_energy_prepare(const bc_energy_def *def, const bc_profile *profile, bc_energy_model *out);

/* One equilibrium. Always filled; NaN and converged = 0 on failure. */
typedef struct bc_energy_point {
    double pressure;             ///< P [Pa] (the limit pressure at a limit point)
    double kappa;                ///< curvature, membrane on the convex side [1/m]
    double hoop_stretch;         ///< membrane length over its reference length [-]
    double axial_strain;         ///< eps, axial strain at the base centroid [-]
    double membrane_stretch_max; ///< largest principal stretch in the membrane [-]
    double volume;               ///< void volume per unit length V (void area with the end
                                 ///< caps' axial stretch) [m^2]
    double volume_ratio;         ///< V / V0, V0 = void_area the rest volume [-]
    double dp_dv;                ///< dP/dV along the branch [Pa/m^2]; 0 at the limit point
    int stable_pressure;         ///< 1 if stable under pressure control (dP/dV > 0 and the
                                 ///< Hessian of Pi positive definite); 0 past the limit point
                                 ///< and at it
    int limit_point;             ///< 1 if this is the limit point (pressure maximum)
    int converged;               ///< 1 if the solve converged
    int iterations;              ///< Newton iterations spent on this point
    double residual;             ///< last relative Newton step [-]
} bc_energy_point;

/* The stable equilibrium at pressure P [Pa] >= 0, reached by continuation from P = 0;
 * G = shear modulus [Pa]. BC_LIMIT_POINT if P exceeds the limit pressure: *point then
 * holds the limit point. */
int bc_energy_model_curvature(const bc_energy_model *m, double shear_modulus, double pressure,
                              bc_energy_point *point);

/* The same, and the solver's unknowns x[0..bc_energy_model_unknowns(m) - 1]: the hoop
 * strains lambda_i - 1 of the segments, then eps, then kappa R. */
int bc_energy_model_state(const bc_energy_model *m, double shear_modulus, double pressure,
                          double *x, bc_energy_point *point);

/* n points at P_i = p_max (i + 1) / n [Pa]; *count gets the number written. At a limit
 * point below p_max the last point written is the limit point and BC_LIMIT_POINT is
 * returned (pressure control would snap there: a stiffening branch that rises again is
 * reached only by bc_energy_model_at_volume). Without a limit point (a stiffening law) the
 * sweep goes to p_max. */
int bc_energy_model_sweep(const bc_energy_model *m, double shear_modulus, double p_max, int n,
                          bc_energy_point *points, int *count);

/* The limit point: the largest pressure of the stable branch (its first pressure maximum).
 * BC_ERR_INFEASIBLE ("no limit point") if the pressure rises along the whole branch: up to
 * the Gent chains' lock, or to a mean hoop stretch of 12. */
int bc_energy_model_limit(const bc_energy_model *m, double shear_modulus, bc_energy_point *point);

/* The equilibrium at the void volume V = volume_ratio V0 (V0 the rest void area, V at P = 0),
 * volume_ratio >= 1, the pressure P its Lagrange multiplier (a syringe pump's control),
 * reached by continuation in V from the rest state: through and past the pressure maximum.
 * point->stable_pressure says whether the state would also be stable under pressure control.
 * BC_ERR_NO_CONVERGENCE if the branch cannot be followed to V (a Gent membrane's chains lock
 * below it). */
int bc_energy_model_at_volume(const bc_energy_model *m, double shear_modulus, double volume_ratio,
                              bc_energy_point *point);

/* A syringe pump on the model: the volume-controlled branch followed from state to state, so
 * that a sequence of increasing volumes costs one continuation (bc_energy_model_at_volume
 * starts from rest each time). create: at rest (V / V0 = 1); advance: to a volume ratio at
 * least the current one, the state kept there (on failure the last converged state);
 * copy: the state, to try a volume and come back (a bisection). */
typedef struct bc_energy_pump bc_energy_pump;
int bc_energy_pump_create(const bc_energy_model *m, double shear_modulus, bc_energy_pump **out);
int bc_energy_pump_advance(bc_energy_pump *p, double volume_ratio, bc_energy_point *point);
int bc_energy_pump_copy(const bc_energy_pump *p, bc_energy_pump **out);
void bc_energy_pump_destroy(bc_energy_pump *p);

/* Number of unknowns of the Newton solve. */
int bc_energy_model_unknowns(const bc_energy_model *m);

/* Pi [J/m] at the unknowns x, its gradient [J/m] and Hessian (row-major, n x n) [J/m] with
 * respect to x (either may be NULL). BC_ERR_INVALID if x is outside the model's domain
 * (the membrane shorter than its chord, or a stretch <= 0). */
int bc_energy_model_potential(const bc_energy_model *m, double shear_modulus, double pressure,
                              const double *x, double *pi, double *gradient, double *hessian);

/* Conveniences that prepare the profile and solve. */
int bc_energy_curvature(const bc_energy_def *def, const bc_profile *profile, double shear_modulus,
                        double pressure, bc_energy_point *point);
int bc_energy_sweep(const bc_energy_def *def, const bc_profile *profile, double shear_modulus,
                    double p_max, int n, bc_energy_point *points, int *count);

#ifdef __cplusplus
}
#endif
#endif
