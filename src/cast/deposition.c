/* Deposition: the film a long bubble leaves behind in a tube (paper, Eq. 1).
 *
 *   h_i / R = 1.34 Ca^(2/3) / (1 + 1.34 beta Ca^(2/3)),   Ca = mu U / gamma
 *
 * Bretherton's lubrication law h = 1.3375 R Ca^(2/3) (Bretherton, J. Fluid Mech. 10, 166,
 * 1961) holds for Ca -> 0; applying it to the bubble's own radius R - beta h_i gives the
 * form above, which saturates at h_i = R / beta for Ca -> infinity (Aussillous & Quere,
 * Phys. Fluids 12, 2367, 2000, fitted beta = 2.5; the paper fits beta = 2.65 to its data for
 * 1e-3 < Ca < 10). Inverse: with c = h_i / R, 1.34 Ca^(2/3) = c / (1 - beta c).
 *
 * The syringe drives the bubble: air enters at the rate its cross-section pi (R - h_i)^2
 * advances, Q = pi (R - h_i)^2 U. Q(U) is strictly increasing (its derivative is
 * positive for every beta c < 1), so U(Q) is found by bracketing. */
#include "bubblecast/cast.h"

#include "core/core.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include <math.h>

double bc_cast_film_thickness(double radius, double ca, double beta)
{
    if (!(radius > 0 && ca >= 0 && beta >= 0 && isfinite(radius) && isfinite(beta)))
        return NAN;
    if (isinf(ca))
        return beta > 0 ? radius / beta : NAN;
    double c = BC_CAST_BRETHERTON * pow(ca, 2.0 / 3.0);
    return radius * c / (1.0 + beta * c);
}

int bc_cast_capillary_for_film(double radius, double h_i, double beta, double *ca)
{
    int s;
    if ((s = bc_check_positive("radius", radius, "m")) ||
        (s = bc_check_nonnegative("beta", beta, "")) || (s = bc_check_positive("h_i", h_i, "m")))
        return s;
    double x = h_i / radius;
    if (beta * x >= 1.0)
        return bc_error(BC_ERR_INFEASIBLE,
                        "h_i = %g m: must be < R / beta = %g m (the film saturates at "
                        "h_i / R = 1/beta = %.4g as Ca grows)",
                        h_i, radius / beta, 1.0 / beta);
    if (x >= 1.0)
        return bc_error(BC_ERR_INFEASIBLE, "h_i = %g m: must be < radius = %g m", h_i, radius);
    double c = x / (1.0 - beta * x);
    *ca = pow(c / BC_CAST_BRETHERTON, 1.5);
    return BC_OK;
}

double bc_cast_flow_rate(double radius, double h_i, double speed)
{
    double r = radius - h_i;
    return BC_PI * r * r * speed;
}

typedef struct flow_problem {
    double radius, viscosity, surface_tension, beta, flow_rate;
} flow_problem;

static double flow_residual(double log_u, void *p)
{
    const flow_problem *f = p;
    double u = exp(log_u);
    double h = bc_cast_film_thickness(f->radius, f->viscosity * u / f->surface_tension, f->beta);
    return log(bc_cast_flow_rate(f->radius, h, u) / f->flow_rate);
}

int bc_cast_speed_for_flow_rate(double radius, double flow_rate, double viscosity,
                                double surface_tension, double beta, double *speed)
{
    int s;
    if ((s = bc_check_positive("radius", radius, "m")) ||
        (s = bc_check_positive("flow_rate", flow_rate, "m^3/s")) ||
        (s = bc_check_positive("viscosity", viscosity, "Pa s")) ||
        (s = bc_check_positive("surface_tension", surface_tension, "N/m")) ||
        (s = bc_check_nonnegative("beta", beta, "")))
        return s;
    flow_problem fp = {radius, viscosity, surface_tension, beta, flow_rate};
    /* Bracket in log U: Q lies between pi R^2 (1 - 1/beta)^2 U and pi R^2 U. */
    double area = BC_PI * radius * radius;
    double sat = beta > 1 ? (1.0 - 1.0 / beta) * (1.0 - 1.0 / beta) : 0.0;
    double lo = log(flow_rate / area) - 1e-9;
    double hi = sat > 0 ? log(flow_rate / (area * sat)) + 1e-9 : lo + 60.0;
    while (flow_residual(hi, &fp) < 0 && hi < lo + 200)
        hi += 10;
    gsl_function fn = {flow_residual, &fp};
    gsl_root_fsolver *solver = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    if (!solver)
        return bc_error(BC_ERR_NOMEM, "bubble speed solver: out of memory");
    int status = gsl_root_fsolver_set(solver, &fn, lo, hi);
    int iter = 0;
    double root = lo;
    while (status == GSL_SUCCESS && iter++ < 200) {
        status = gsl_root_fsolver_iterate(solver);
        root = gsl_root_fsolver_root(solver);
        double a = gsl_root_fsolver_x_lower(solver), b = gsl_root_fsolver_x_upper(solver);
        if (gsl_root_test_interval(a, b, 0, 1e-14) == GSL_SUCCESS)
            break;
    }
    gsl_root_fsolver_free(solver);
    if (status != GSL_SUCCESS || iter > 200)
        return bc_error(BC_ERR_NO_CONVERGENCE,
                        "bubble speed for flow_rate = %g m^3/s: bracketing did not converge "
                        "(%d iterations, last speed %g m/s)",
                        flow_rate, iter, exp(root));
    *speed = exp(root);
    return BC_OK;
}
