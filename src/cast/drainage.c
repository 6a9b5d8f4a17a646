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

#include "cast/cast_internal.h"
#include "core/core.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <math.h>
#include <stdbool.h>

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
    if ((s = bc_material_validate(m)) || (s = cast_check_radius(radius)) ||
        (s = bc_check_range("gravity", gravity, "m/s^2", 1e-3, false, 1e3, false)) ||
        (s = bc_check_range("wait_time", wait_time, "s", 0, false, m->cure_time, true)))
        return s;
    double tc = m->cure_time, n = m->exponent;
    /* in (tc / (tc - t))^n form: pow(tc, n) alone overflows for tc = 1e7 s, n = 20 */
    double h2 = 3.0 * m->mu0 * radius * (n + 1.0) * pow(tc / (tc - wait_time), n) /
                (2.0 * m->density * gravity * (tc - wait_time));
    if (!isfinite(h2))
        return bc_error(BC_ERR_INVALID,
                        "wait_time = %.15g s: so close to the curing time (%g s) that the drained "
                        "film of Eq. 2 is not finite",
                        wait_time, tc);
    *h_f = sqrt(h2);
    return BC_OK;
}

int bc_cast_wait_for_thickness(const bc_material *m, double radius, double gravity, double h_f,
                               double h_i, double *wait_time)
{
    int s;
    if ((s = bc_material_validate(m)) || (s = cast_check_radius(radius)) ||
        (s = bc_check_range("gravity", gravity, "m/s^2", 1e-3, false, 1e3, false)) ||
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

/* ---- F(psi) = int_0^psi sin(s)^(-1/3) ds -------------------------------------------------
 *
 * Three convergent power series instead of the incomplete beta function (about 10 times
 * faster, and accurate to a few units in the last place; test_drainage checks them against
 * GSL's gsl_sf_beta_inc):
 *   0 <= psi <= pi/3:     F = (3/2) psi^(2/3) sum_k A_k psi^(2k), from
 *                         (s / sin s)^(1/3) = sum_k a_k s^(2k), A_k = a_k / (3k + 1);
 *   |psi - pi/2| <= pi/6: F = B/2 + C(psi - pi/2), C(u) = int_0^u cos^(-1/3)
 *                         = u sum_k C_k u^(2k) (cos^(-1/3) = sum_k c_k u^(2k), C_k = c_k/(2k+1));
 *   2pi/3 <= psi < pi:    F = B - F(pi - psi) (symmetry about pi/2),
 * B = B(1/3, 1/2) = 2 F(pi/2). The series converge like (psi/pi)^(2k) and (u/(pi/2))^(2k):
 * at the ends of their ranges both like 9^-k, so 17 terms leave 1e-18. Near the apex, in
 * the variable s = sin(psi)^(2/3) (so sin^2 psi = s^3), F = (3/2) s sum_k P_k s^(3k) with
 * P_k = (1/2)_k / (k! (3k+1)), used below 0.1 for s^3 (16 terms leave 3e-19). All the
 * coefficients are positive (no cancellation); they were computed once to 21 digits. */
#define F_TERMS         17
#define BETA_THIRD_HALF 4.206546315976362783525 /* B(1/3, 1/2) */

static const double apex_series[F_TERMS] = {
    1.0,
    1.38888888888888888889e-2,
    4.85008818342151675485e-4,
    2.49036514468613234045e-5,
    1.56306440599993412065e-6,
    1.09642350785564472502e-7,
    8.23678935988629000477e-9,
    6.48208306648429598959e-10,
    5.27603035506409294579e-11,
    4.40595216750017477933e-12,
    3.75450394612146165173e-13,
    3.25215901478367483860e-14,
    2.85538072293241299324e-15,
    2.53567190533535215682e-16,
    2.27368777715908860223e-17,
    2.05588936737547190059e-18,
    1.87255141641992932259e-19,
};
static const double side_series[F_TERMS] = {
    1.0,
    5.55555555555555555556e-2,
    8.33333333333333333333e-3,
    1.82980599647266313933e-3,
    4.76333365993859821020e-4,
    1.36291820319598097376e-4,
    4.14377277481701350014e-5,
    1.31457934361353101963e-5,
    4.30385943784373179279e-6,
    1.44371222328910206558e-6,
    4.93732982867773629630e-7,
    1.71527873079560480670e-7,
    6.03737671713138272929e-8,
    2.14855065307017855459e-8,
    7.71849738420077548664e-9,
    2.79548252327158298533e-9,
    1.01969388448189749022e-9,
};
/* P_k; small_series[0] = 1 is left out of the sum where P - 1 is wanted. */
static const double small_series[F_TERMS] = {
    1.0,
    1.25000000000000000000e-1,
    5.35714285714285714286e-2,
    3.12500000000000000000e-2,
    2.10336538461538461538e-2,
    1.53808593750000000000e-2,
    1.18729440789473684211e-2,
    9.52148437500000000000e-3,
    7.85522460937500000000e-3,
    6.62394932338169642857e-3,
    5.68377587103074596774e-3,
    4.94670867919921875000e-3,
    4.35622318370922191723e-3,
    3.87452542781829833984e-3,
    3.47548792528551678325e-3,
    3.14053148031234741211e-3,
    2.85612110390650982759e-3,
};
/* Below this value of s^3 = sin^2 the small series is used. */
#define SMALL_X 0.1

static double horner(const double *c, int n, double z)
{
    double sum = c[n - 1];
    for (int k = n - 2; k >= 0; k--)
        sum = sum * z + c[k];
    return sum;
}

/* sum_{k>=1} P_k x^k = P(x) - 1, x <= SMALL_X, with as many terms as rounding needs. */
static double small_tail(double x)
{
    int n = x <= 1e-4 ? 3 : x <= 1e-3 ? 5 : x <= 1e-2 ? 8 : F_TERMS - 1;
    return x * horner(small_series + 1, n, x);
}

/* pi - psi to full relative precision near pi (BC_PI is 1.2e-16 below pi). */
static double pi_minus(double psi) { return (BC_PI - psi) + 1.2246467991473532e-16; }

/* F(psi) for 0 <= psi <= pi. */
static double f_int(double psi)
{
    if (psi <= BC_PI / 3.0) {
        double p2 = psi * psi;
        return 1.5 * cbrt(p2) * horner(apex_series, F_TERMS, p2);
    }
    if (psi <= 2.0 * BC_PI / 3.0) {
        double u = psi - 0.5 * BC_PI;
        return 0.5 * BETA_THIRD_HALF + u * horner(side_series, F_TERMS, u * u);
    }
    double q = pi_minus(psi), q2 = q * q;
    return BETA_THIRD_HALF - 1.5 * cbrt(q2) * horner(apex_series, F_TERMS, q2);
}

/* F at the angle psi0 <= pi/2 with sin(psi0)^(2/3) = s, 0 <= s <= 1. */
static double f_low(double s)
{
    double x = s * s * s;
    if (x <= SMALL_X)
        return 1.5 * s * (1.0 + small_tail(x));
    /* cos(psi0) = sqrt(1 - s^3) without the cancellation of 1 - x near s = 1 */
    return f_int(atan2(s * sqrt(s), sqrt((1.0 - s) * (1.0 + s + s * s))));
}

double bc_cast_film_shape(double psi)
{
    if (!(psi >= 0 && psi < BC_PI))
        return NAN;
    if (psi < 1e-300)
        return 1.0;
    double sg = cbrt(sin(psi));
    return sqrt((2.0 / 3.0) * f_int(psi) / (sg * sg));
}

/* ---- The drained film, exactly -------------------------------------------------------
 *
 * Characteristics of h_T + (c/3) (sin(psi) h^3)_psi = 0, c = rho g / (mu0 R), T the reduced
 * time, from h = h_i: w = h^3 sin(psi) obeys w_T + c sin(psi) h^2 w_psi = 0, so w is carried
 * at the speed dpsi/dT = c sin(psi) h^2 = c w^(2/3) sin(psi)^(1/3); integrating,
 *     F(psi) = Phi(psi0) = F(psi0) + tau sin(psi0)^(2/3),   tau = c h_i^2 T = rho g h_i^2 J / R,
 *     h = h_i (sin(psi0) / sin(psi))^(1/3).
 * Apex (psi0 -> 0, F ~ (3/2) psi^(2/3)): h = h_i (1 + 2 tau / 3)^(-1/2), which is the memory
 * formula 1/h^2 = 1/h_i^2 + 2 rho g J / (3 R). Mass between the apex and a characteristic:
 * d/dT int_0^psi h = h dpsi/dT - (c/3) w = (2/3) c w, so int_0^psi h = h_i (psi0 + (2/3) tau
 * sin(psi0)). Similarity limit: with s = sin(psi0)^(2/3), F(psi0) = (3/2) s + (3/16) s^4 + ...,
 * so s = (F / u) (1 - (3/16) F^3 / u^4 + ...), u = tau + 3/2, and h / h_apex = g(psi)
 * (1 - F(psi)^3 (h_apex / h_i)^8 / 54 + ...): the memory fades like (h_apex / h_i)^8.
 *
 * Which characteristic arrives where. dPhi/dpsi0 = sin(psi0)^(-1/3) (1 + (2/3) tau cos(psi0))
 * is positive up to psi0c = acos(-3 / (2 tau)) (pi if tau <= 3/2), and Phi(psi0c) >= B =
 * F(pi): the characteristics beyond psi0c have all reached the bottom, where they meet
 * their mirror images (the liquid that will form the bath; a point mass at psi = pi in this
 * leading-order model). So at every time each psi in [0, pi) is reached by exactly one
 * surviving characteristic, psi0 in [0, psi0c): the characteristics never cross inside
 * (0, pi), and the functions below are defined on all of [0, pi). For tau <= 3/2 no liquid
 * has reached the bottom yet and h(pi-) = h_i (1 - 2 tau / 3)^(-1/2) is finite; for
 * tau > 3/2, h ~ (pi - psi)^(-1/3) there. The bath replaces the film beyond psi* anyway.
 *
 * The root. For psi0 <= pi/2 (F(psi) <= B/2 + tau), solve tau s + F_low(s) = F(psi) in
 * s in [0, 1], F_low(s) = F(asin(s^(3/2))): increasing and convex (dF_low/ds =
 * (3/2) / cos(psi0)), so Newton from the upper bound s = F / u decreases monotonically to
 * the root, in one to three steps when tau is large (s small). Beyond pi/2, with
 * t = sin(psi0)^(2/3) and the complement F(pi - psi) (no cancellation near the bottom),
 * F_low(t) - tau t = F(pi - psi), increasing and convex on [t(psi0c), 1]: Newton with a
 * bisection safeguard. Fast path: for tau >= TAU_SIMILAR the memory term is below
 * 7 / u^4 < 5e-17 relative (F <= B), under half an ulp: s = F / u is the similarity film
 * to rounding, and no iteration is needed. */
#define TAU_SIMILAR 2e4

/* The characteristic through psi: q = sin(psi0)^(2/3), psi0, c0 = cos(psi0), sg =
 * sin(psi)^(1/3); near: solved in q on the apex side (regime i). */
typedef struct film_root {
    double q, psi0, c0, sg;
    bool near;
} film_root;

static bool film_valid(const bc_film *f)
{
    return f && isfinite(f->h_i) && f->h_i >= 0 && isfinite(f->tau) && f->tau >= 0;
}

/* sqrt(1 - q^3) = |cos(psi0)|, without the cancellation near q = 1. */
static double cos_of(double q) { return sqrt((1.0 - q) * (1.0 + q + q * q)); }

/* F_low(q) + k q = target for q^3 <= SMALL_X, by Newton's method safeguarded by the bracket
 * [lo, hi], on which the left side is increasing and convex. */
static double newton_small(double q, double lo, double hi, double k, double target)
{
    for (int it = 0; it < 200; it++) {
        double c = cos_of(q), d1 = 1.5 / c + k;
        double r = f_low(q) + k * q - target;
        if (r == 0)
            return q;
        if (r > 0)
            hi = q;
        else
            lo = q;
        double next = q - r / d1;
        if (next > lo && next < hi) {
            /* After a Newton step the error is about f'' step^2 / (2 f'), f'' = 2.25 q^2 / c^3:
             * stop once that is below rounding, which saves the confirming iteration. */
            double step = next - q, d2 = 2.25 * q * q / (c * c * c);
            q = next;
            if (d2 * step * step <= 2e-17 * q * d1)
                break;
        } else {
            q = 0.5 * (lo + hi);
        }
        if (hi - lo <= 2e-16 * hi)
            break;
    }
    return q;
}

/* Phi(psi0) = target on [lo, hi] (Phi increasing there), Newton in psi0 itself with a
 * bisection safeguard: away from the ends, where q would lose half the digits of psi0
 * near pi/2. */
static double newton_mid(double psi0, double lo, double hi, double tau, double target)
{
    for (int it = 0; it < 200; it++) {
        double sn = sin(psi0), cs = cos(psi0), sg = cbrt(sn);
        double r = f_int(psi0) + tau * sg * sg - target;
        if (r == 0)
            return psi0;
        if (r > 0)
            hi = psi0;
        else
            lo = psi0;
        double next = psi0 - r * sg / (1.0 + (2.0 / 3.0) * tau * cs);
        bool newton = next > lo && next < hi;
        if (!newton)
            next = 0.5 * (lo + hi);
        double step = fabs(next - psi0);
        psi0 = next;
        if ((newton && step <= 1e-9 * psi0 && step * step <= 1e-17 * psi0) || hi - lo <= 4e-16 * hi)
            break;
    }
    return psi0;
}

/* sin^2(psi0) = SMALL_X: where the small series hands over to psi0 as the variable. */
#define Q_SMALL 0.46415888336127788924 /* SMALL_X^(1/3) */

/* psi in (0, pi), tau > 0. */
static void film_solve(double tau, double psi, film_root *out)
{
    double u = tau + 1.5;
    out->sg = cbrt(sin(psi));
    double T = f_int(psi), q;
    out->near = true;
    if (tau >= TAU_SIMILAR) {
        q = T / u;
    } else if (T <= f_low(Q_SMALL) + tau * Q_SMALL) {
        q = newton_small(T / u, 0.0, Q_SMALL, tau, T);
    } else {
        out->near = false;
        double Tc = f_int(pi_minus(psi)), gb = f_low(Q_SMALL) - tau * Q_SMALL;
        double q_min = tau > 1.5 ? cbrt(1.0 - 2.25 / (tau * tau)) : 0.0;
        if (q_min < Q_SMALL && Tc <= gb) {
            /* psi0 near pi: the complement F(pi - psi) = F_low(q) - tau q on [q_min, Q_SMALL] */
            q = newton_small(Q_SMALL, q_min, Q_SMALL, -tau, Tc);
            out->q = q;
            out->c0 = -cos_of(q);
            out->psi0 = BC_PI - atan2(q * sqrt(q), -out->c0);
            return;
        }
        double lo = asin(sqrt(SMALL_X)), hi = BC_PI - lo;
        if (tau > 1.5 && acos(-1.5 / tau) < hi)
            hi = acos(-1.5 / tau);
        /* Start: for a short drainage psi - psi0 ~ tau sin(psi) (first order in tau);
         * otherwise the psi0 of the upper bound q = T / u. */
        double g = T / u, start = g < 1.0 ? asin(g * sqrt(g)) : 0.5 * BC_PI;
        if (tau < 0.75)
            start = psi - tau * sin(psi);
        if (!(start > lo && start < hi))
            start = 0.5 * (lo + hi);
        double psi0 = newton_mid(start, lo, hi, tau, T), sg0 = cbrt(sin(psi0));
        out->psi0 = psi0;
        out->q = sg0 * sg0;
        out->c0 = cos(psi0);
        return;
    }
    out->q = q;
    out->c0 = cos_of(q);
    out->psi0 = atan2(q * sqrt(q), out->c0);
}

/* Below this angle the film is its apex to rounding (the correction is (1 - r^8) psi^2/16). */
#define PSI_APEX 1e-100

double bc_film_thickness(const bc_film *f, double psi)
{
    if (!film_valid(f) || !(psi >= 0 && psi < BC_PI))
        return NAN;
    if (f->h_i == 0 || f->tau == 0)
        return f->h_i;
    if (psi < PSI_APEX)
        return bc_film_apex(f);
    film_root r;
    film_solve(f->tau, psi, &r);
    return f->h_i * sqrt(r.q) / r.sg;
}

double bc_film_slope(const bc_film *f, double psi)
{
    if (!film_valid(f) || !(psi >= 0 && psi < BC_PI))
        return NAN;
    if (f->h_i == 0 || f->tau == 0 || psi < PSI_APEX)
        return 0.0;
    film_root r;
    film_solve(f->tau, psi, &r);
    double h = f->h_i * sqrt(r.q) / r.sg, sn = sin(psi), cs = cos(psi);
    double sigma = r.sg * r.sg, x = sigma * sigma * sigma;
    double phi1 = f->tau + 1.5 / r.c0; /* Phi' sin(psi0)^(1/3) */
    if (r.near && psi < 0.5 * BC_PI && x <= SMALL_X) {
        /* Near the apex the two terms of the general form below cancel to O(psi^2). With
         * T = F_low(sigma), sigma = sin(psi)^(2/3), and tau q = T - F_low(q) it becomes,
         * exactly,
         *   h'/h = N / (2 sin(psi) q (tau + 3/(2 c0))),
         *   N = sigma [(1 - cos psi) - cos psi (P(sigma^3) - 1)] - q cos psi D(q^3),
         * D(x) = (1 - x)^(-1/2) - P(x) = sum_k 3k P_k x^k: no cancellation left. (In the
         * similarity fast path the identity holds to 1/u^4, below rounding.) */
        double xq = r.q * r.q * r.q, dsum = 0.0;
        for (int k = F_TERMS - 1; k >= 1; k--)
            dsum = dsum * xq + 3.0 * k * small_series[k];
        dsum *= xq;
        double half = sin(0.5 * psi);
        double n = sigma * (2.0 * half * half - cs * small_tail(x)) - r.q * cs * dsum;
        return h * n / (2.0 * sn * r.q * phi1);
    }
    /* h'/h = (cot(psi0) psi0' - cot(psi)) / 3, psi0' = (sin psi0 / sin psi)^(1/3) /
     * (1 + (2/3) tau cos psi0) */
    double s0 = r.q * sqrt(r.q);
    double d0 = sqrt(r.q) / (r.sg * (1.0 + (2.0 / 3.0) * f->tau * r.c0));
    return h * (r.c0 / s0 * d0 - cs / sn) / 3.0;
}

double bc_film_integral(const bc_film *f, double psi)
{
    if (!film_valid(f) || !(psi >= 0 && psi < BC_PI))
        return NAN;
    if (f->h_i == 0 || f->tau == 0 || psi < PSI_APEX)
        return f->h_i * psi;
    film_root r;
    film_solve(f->tau, psi, &r);
    return f->h_i * (r.psi0 + (2.0 / 3.0) * f->tau * r.q * sqrt(r.q));
}

bc_film bc_film_from_apex(double h_i, double h_apex)
{
    bc_film f = {h_i, 1.5 * ((h_i / h_apex) * (h_i / h_apex) - 1.0)};
    return f;
}

double bc_film_apex(const bc_film *f)
{
    if (!film_valid(f))
        return NAN;
    if (f->h_i == 0)
        return 0.0;
    return f->h_i / sqrt(1.0 + 2.0 * f->tau / 3.0);
}
