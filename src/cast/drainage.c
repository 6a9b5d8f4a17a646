/* Drainage of the upper film while the melt cures (paper, Eq. 2).
 *
 * Lubrication flow in the thin film on the inside of a horizontal tube, axial flow and
 * (at leading order) capillarity neglected, psi the angle from the apex:
 *
 *   dh/dt + (1/R) d/dpsi [ rho g sin(psi) h^3 / (3 mu(t)) ] = 0.
 *
 * With the reduced time T = int_tau_w^t mu0/mu dt' the viscosity drops out. At the apex
 * (h_psi = 0 by symmetry) dh/dT = -rho g h^3 / (3 mu0 R), so
 *
 *   1/h^2 - 1/h_i^2 = 2 rho g J / (3 R),   J = int_tau_w^tau_c dt / mu(t)
 *
 * and for h_i >> h this is h_f^2 = 3 R / (2 rho g J), which for the power law is Eq. 2:
 * h_f^2 = 3 mu0 R (n+1) tau_c^n / (2 rho g (tau_c - tau_w)^(n+1)). The film forgets its
 * start: h_f does not depend on h_i (the paper's remark), which is why a flip of the mold
 * at tau_w resets the drainage.
 *
 * Away from the apex the long-time solution is separable, h = h_apex(T) g(psi), with
 * (sin(psi) g^3)' = g, g(0) = 1. Writing w = g^3 sin(psi), w^(-1/3) dw = sin^(-1/3) dpsi,
 *
 *   g(psi)^2 = (2/3) sin(psi)^(-2/3) F(psi),   F(psi) = int_0^psi sin(s)^(-1/3) ds,
 *
 * and with x = sin^2(s), F(psi) = (1/2) B(x; 1/3, 1/2) for psi <= pi/2, by symmetry
 * F = B(1/3, 1/2) - (1/2) B(x; 1/3, 1/2) beyond (B the incomplete beta function).
 * g = 1 + psi^2/16 + O(psi^4): a quasi-uniform film, 18% thicker at 90 degrees, growing
 * without bound towards the bottom, where the bath takes over. Compare Takagi & Huppert,
 * J. Fluid Mech. 647, 221 (2010), for films on the outside of cylinders. */
#include "bubblecast/cast.h"

#include "core/core.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_sf_gamma.h>
#include <math.h>

double bc_cast_drained_thickness(double radius, double density, double gravity,
                                 double fluidity_integral)
{
    if (!(radius > 0 && density > 0 && gravity > 0 && fluidity_integral > 0))
        return NAN;
    return sqrt(3.0 * radius / (2.0 * density * gravity * fluidity_integral));
}

double bc_cast_apex_thickness(double radius, double density, double gravity,
                              double fluidity_integral, double h_i)
{
    if (!(radius > 0 && density > 0 && gravity > 0 && fluidity_integral >= 0 && h_i > 0))
        return NAN;
    double inv = 1.0 / (h_i * h_i) + 2.0 * density * gravity * fluidity_integral / (3.0 * radius);
    return 1.0 / sqrt(inv);
}

typedef struct fluidity_problem {
    double (*viscosity)(double t, void *user);
    void *user;
} fluidity_problem;

static double fluidity(double t, void *p)
{
    const fluidity_problem *f = p;
    double mu = f->viscosity(t, f->user);
    return isinf(mu) ? 0.0 : 1.0 / mu;
}

int bc_cast_fluidity_integral(double (*viscosity)(double t, void *user), void *user, double t0,
                              double t1, double *fluidity_integral)
{
    int s;
    if (!viscosity)
        return bc_error(BC_ERR_INVALID, "viscosity law: missing");
    if ((s = bc_check_nonnegative("t0", t0, "s")) || (s = bc_check_finite("t1", t1, "s")))
        return s;
    if (t1 < t0)
        return bc_error(BC_ERR_INVALID, "t1 = %g s: must be >= t0 = %g s", t1, t0);
    fluidity_problem fp = {viscosity, user};
    gsl_function fn = {fluidity, &fp};
    gsl_integration_workspace *w = gsl_integration_workspace_alloc(256);
    if (!w)
        return bc_error(BC_ERR_NOMEM, "fluidity integral: out of memory");
    bc_gsl_quiet();
    double result = 0, abserr = 0;
    int status = gsl_integration_qags(&fn, t0, t1, 0, 1e-12, 256, w, &result, &abserr);
    gsl_integration_workspace_free(w);
    if (status != GSL_SUCCESS && !(abserr <= 1e-9 * fabs(result)))
        return bc_error(BC_ERR_NO_CONVERGENCE,
                        "fluidity integral over [%g, %g] s: quadrature failed (%s), estimate "
                        "%g 1/Pa +- %g",
                        t0, t1, gsl_strerror(status), result, abserr);
    *fluidity_integral = result;
    return BC_OK;
}

int bc_cast_eq2(const bc_material *m, double radius, double wait_time, double gravity, double *h_f)
{
    int s;
    if ((s = bc_material_validate(m)) || (s = bc_check_positive("radius", radius, "m")) ||
        (s = bc_check_positive("gravity", gravity, "m/s^2")) ||
        (s = bc_check_range("wait_time", wait_time, "s", 0, false, m->cure_time, true)))
        return s;
    double tc = m->cure_time, n = m->exponent;
    double h2 = 3.0 * m->mu0 * radius * (n + 1.0) * pow(tc, n) /
                (2.0 * m->density * gravity * pow(tc - wait_time, n + 1.0));
    *h_f = sqrt(h2);
    return BC_OK;
}

int bc_cast_wait_for_thickness(const bc_material *m, double radius, double gravity, double h_f,
                               double h_i, double *wait_time)
{
    int s;
    if ((s = bc_material_validate(m)) || (s = bc_check_positive("radius", radius, "m")) ||
        (s = bc_check_positive("gravity", gravity, "m/s^2")) ||
        (s = bc_check_positive("h_f", h_f, "m")))
        return s;
    if (!(h_i > 0))
        return bc_error(BC_ERR_INVALID, "h_i = %g m: must be > 0 (+Inf for Eq. 2)", h_i);
    if (h_f >= h_i)
        return bc_error(BC_ERR_INFEASIBLE,
                        "h_f = %g m: must be thinner than the deposited film h_i = %g m "
                        "(deposit a thicker film: a faster bubble)",
                        h_f, h_i);
    double tc = m->cure_time, n1 = m->exponent + 1.0;
    /* (1 - tau_w/tau_c)^(n+1) = (3 R / (2 rho g)) (1/h_f^2 - 1/h_i^2) mu0 (n+1) / tau_c */
    double q = 3.0 * radius / (2.0 * m->density * gravity) *
               (1.0 / (h_f * h_f) - 1.0 / (h_i * h_i)) * m->mu0 * n1 / tc;
    if (q > 1.0) {
        double j0 = bc_material_fluidity_integral(m, 0.0, tc);
        double thinnest = bc_cast_apex_thickness(radius, m->density, gravity, j0, h_i);
        return bc_error(BC_ERR_INFEASIBLE,
                        "h_f = %g m: thinner than the thinnest film this material drains to "
                        "in a tube of radius %g m (%g m, draining from mixing, tau_w = 0 s); "
                        "choose h_f >= %g m, a less viscous melt or a longer curing time",
                        h_f, radius, thinnest, thinnest);
    }
    *wait_time = tc * (1.0 - pow(q, 1.0 / n1));
    return BC_OK;
}

double bc_cast_film_shape(double psi)
{
    if (!(psi >= 0 && psi < BC_PI))
        return NAN;
    if (psi < 1e-4)
        return 1.0 + psi * psi / 16.0;
    double sn = sin(psi), x = sn * sn;
    double half = 0.5 * gsl_sf_beta(1.0 / 3.0, 0.5);
    double partial = half * gsl_sf_beta_inc(1.0 / 3.0, 0.5, x > 1.0 ? 1.0 : x);
    double f = psi <= 0.5 * BC_PI ? partial : 2.0 * half - partial;
    return sqrt((2.0 / 3.0) * pow(sn, -2.0 / 3.0) * f);
}
