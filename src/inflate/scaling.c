/* The scaling law of the paper (Eq. 3) and its inversions.
 *
 *     kappa R^2 / h_f = C (P R / (G h_f))^alpha,      C = 0.52, alpha = 3.72 +- 0.07,
 *
 * fitted to the collapse of the paper's Fig. 3b in the useful range 1e-2 < kappa R < 1
 * (Jones et al., Nature 599, 229, 2021). Equivalently kappa R = C (P/G)^alpha
 * (R/h_f)^(alpha - 1), the paper's form with (alpha - 1)/alpha inside the bracket.
 * Inversions:
 *     P   = (G h_f / R) (kappa R^2 / (C h_f))^(1/alpha),
 *     h_f = [C (P R / G)^alpha / (kappa R^2)]^(1/(alpha - 1)).
 * The paper's bending coefficient (its ref. 25) is the curvature over the pressure at a
 * 90 degree bend: kappa_90 = pi / (2 L), P_90 = P(kappa_90). */
#include "bubblecast/inflate.h"

#include "core/core.h"

#include <math.h>

bc_scaling_law bc_scaling_law_default(void)
{
    bc_scaling_law law = {0.52, 3.72, 1e-2, 1.0};
    return law;
}

static int check_law(const bc_scaling_law *law)
{
    int s;
    if (!law)
        return bc_error(BC_ERR_INVALID, "scaling law: missing");
    if ((s = bc_check_positive("scaling.prefactor", law->prefactor, "")) ||
        (s = bc_check_range("scaling.exponent", law->exponent, "", 1.0, true, 50.0, false)))
        return s;
    return BC_OK;
}

static void flag_range(const bc_scaling_law *law, double kappa_r, unsigned *flags)
{
    if (flags && (kappa_r < law->fit_kappa_r_min || kappa_r > law->fit_kappa_r_max))
        *flags |= BC_FLAG_OUTSIDE_FIT;
}

int bc_scaling_curvature(const bc_scaling_law *law, double pressure, double radius,
                         double shear_modulus, double h_f, double *kappa, unsigned *flags)
{
    int s;
    if ((s = check_law(law)) || (s = bc_check_nonnegative("pressure", pressure, "Pa")) ||
        (s = bc_check_positive("radius", radius, "m")) ||
        (s = bc_check_positive("shear_modulus", shear_modulus, "Pa")) ||
        (s = bc_check_range("h_f", h_f, "m", 0, true, radius, true)))
        return s;
    double p = pressure * radius / (shear_modulus * h_f);
    *kappa = law->prefactor * pow(p, law->exponent) * h_f / (radius * radius);
    flag_range(law, *kappa * radius, flags);
    return BC_OK;
}

int bc_scaling_pressure(const bc_scaling_law *law, double kappa, double radius,
                        double shear_modulus, double h_f, double *pressure, unsigned *flags)
{
    int s;
    if ((s = check_law(law)) || (s = bc_check_nonnegative("kappa", kappa, "1/m")) ||
        (s = bc_check_positive("radius", radius, "m")) ||
        (s = bc_check_positive("shear_modulus", shear_modulus, "Pa")) ||
        (s = bc_check_range("h_f", h_f, "m", 0, true, radius, true)))
        return s;
    double k = kappa * radius * radius / (law->prefactor * h_f);
    *pressure = shear_modulus * h_f / radius * pow(k, 1.0 / law->exponent);
    flag_range(law, kappa * radius, flags);
    return BC_OK;
}

int bc_scaling_membrane(const bc_scaling_law *law, double kappa, double pressure, double radius,
                        double shear_modulus, double *h_f, unsigned *flags)
{
    int s;
    if ((s = check_law(law)) || (s = bc_check_positive("kappa", kappa, "1/m")) ||
        (s = bc_check_positive("pressure", pressure, "Pa")) ||
        (s = bc_check_positive("radius", radius, "m")) ||
        (s = bc_check_positive("shear_modulus", shear_modulus, "Pa")))
        return s;
    double a = law->exponent;
    double h =
        pow(law->prefactor * pow(pressure * radius / shear_modulus, a) / (kappa * radius * radius),
            1.0 / (a - 1.0));
    if (!(h < radius))
        return bc_error(BC_ERR_INFEASIBLE,
                        "membrane for kappa = %g 1/m at P = %g Pa: the scaling law asks for "
                        "h_f = %g m, not less than the radius %g m; ask for more curvature or "
                        "less pressure",
                        kappa, pressure, h, radius);
    *h_f = h;
    flag_range(law, kappa * radius, flags);
    return BC_OK;
}

int bc_scaling_bending_coefficient(const bc_scaling_law *law, double length, double radius,
                                   double shear_modulus, double h_f, double *coefficient,
                                   double *pressure_90)
{
    int s;
    if ((s = bc_check_positive("length", length, "m")))
        return s;
    double k90 = BC_PI / (2.0 * length), p90 = 0;
    if ((s = bc_scaling_pressure(law, k90, radius, shear_modulus, h_f, &p90, NULL)))
        return s;
    *coefficient = k90 / p90;
    if (pressure_90)
        *pressure_90 = p90;
    return BC_OK;
}
