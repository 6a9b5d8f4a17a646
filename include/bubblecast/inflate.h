/* bubblecast: inflation, how the cast cross-section bends under pressure.
 *
 * Three models of increasing fidelity give the curvature kappa(P) of a long actuator:
 * the paper's scaling law (Eq. 3, here), the energy model of a thin neo-Hookean membrane on
 * an undeformed base (energy.h), and a finite-strain finite-element model of the
 * cross-section (fem.h). Equations and validation: docs/models/inflate.md. */
#ifndef BUBBLECAST_INFLATE_H
#define BUBBLECAST_INFLATE_H

#include "bubblecast/base.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The scaling law (paper, Eq. 3), fitted to the paper's data for 1e-2 < kappa R < 1:
 *     kappa R^2 / h_f = C (P R / (G h_f))^alpha,   C = 0.52, alpha = 3.72 +- 0.07. */
typedef struct bc_scaling_law {
    double prefactor;       ///< C [-], typ. 0.52
    double exponent;        ///< alpha [-], typ. 3.72 (> 1)
    double fit_kappa_r_min; ///< lower end of the fitted range of kappa R [-], typ. 1e-2
    double fit_kappa_r_max; ///< upper end of the fitted range of kappa R [-], typ. 1
} bc_scaling_law;

bc_scaling_law bc_scaling_law_default(void);

/* Curvature [1/m] at pressure P [Pa] of an actuator of outer radius R [m], shear modulus
 * G [Pa] and membrane h_f [m]. *flags (may be NULL) gets BC_FLAG_OUTSIDE_FIT when kappa R
 * falls outside the fitted range. */
int bc_scaling_curvature(const bc_scaling_law *law, double pressure, double radius,
                         double shear_modulus, double h_f, double *kappa, unsigned *flags);

/* The pressure [Pa] that gives the curvature kappa [1/m]. */
int bc_scaling_pressure(const bc_scaling_law *law, double kappa, double radius,
                        double shear_modulus, double h_f, double *pressure, unsigned *flags);

/* The membrane h_f [m] that gives the curvature kappa [1/m] at the pressure P [Pa]:
 *     h_f = [C (P R / G)^alpha / (kappa R^2)]^(1 / (alpha - 1)). */
int bc_scaling_membrane(const bc_scaling_law *law, double kappa, double pressure,
                        double radius, double shear_modulus, double *h_f, unsigned *flags);

/* The paper's bending coefficient of an actuator of length L [m]: the curvature over the
 * pressure at a 90 degree bend, kappa_90 / P_90 with kappa_90 = pi / (2 L) [1/(m Pa)].
 * *pressure_90 [Pa] (may be NULL) gets P_90. */
int bc_scaling_bending_coefficient(const bc_scaling_law *law, double length, double radius,
                                   double shear_modulus, double h_f, double *coefficient,
                                   double *pressure_90);

#ifdef __cplusplus
}
#endif
#endif
