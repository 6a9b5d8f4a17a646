/* Wall-thickness profiles h(psi) and their interpolation.
 *
 * A measured or cast profile is known at samples; the finite-element mesh and the energy
 * model need it anywhere. Between samples we use monotone piecewise cubic Hermite
 * interpolation with Steffen's derivatives (M. Steffen, Astron. Astrophys. 239, 443, 1990):
 * with the secants s_i = (h_(i+1) - h_i) / d_i and p_i = (s_(i-1) d_i + s_i d_(i-1)) /
 * (d_(i-1) + d_i),
 *     h'_i = (sign s_(i-1) + sign s_i) min(|s_(i-1)|, |s_i|, |p_i| / 2),
 * which is C1, exact to third order where the data are smooth, and never overshoots (the
 * kink where the film meets the bath stays a kink, without ringing). The profile is
 * symmetric about the vertical and 2 pi periodic, so h' = 0 at psi = 0 and psi = pi. GSL
 * has the same interpolant (gsl_interp_steffen) but needs an allocated object per profile;
 * this keeps bc_profile plain data that threads can share. */
#include "bubblecast/section.h"

#include "core/core.h"

#include <math.h>
#include <string.h>

static double sign(double x) { return (x > 0) - (x < 0); }

static void steffen_slopes(bc_profile *p)
{
    int n = p->n;
    p->dh[0] = 0.0;
    p->dh[n - 1] = 0.0;
    for (int i = 1; i < n - 1; i++) {
        double d0 = p->psi[i] - p->psi[i - 1], d1 = p->psi[i + 1] - p->psi[i];
        double s0 = (p->h[i] - p->h[i - 1]) / d0, s1 = (p->h[i + 1] - p->h[i]) / d1;
        double q = (s0 * d1 + s1 * d0) / (d0 + d1);
        double m = fmin(fabs(s0), fmin(fabs(s1), 0.5 * fabs(q)));
        p->dh[i] = (sign(s0) + sign(s1)) * m;
    }
}

int bc_profile_from_samples(double radius, const double *psi, const double *h, int n,
                            bc_profile *out)
{
    int s;
    if ((s = bc_check_positive("profile.radius", radius, "m")))
        return s;
    if (!psi || !h || !out)
        return bc_error(BC_ERR_INVALID, "profile: missing samples");
    if (n < 2 || n > BC_SECTION_PROFILE_MAX)
        return bc_error(BC_ERR_INVALID, "profile: %d samples: must be in [2, %d]", n,
                        BC_SECTION_PROFILE_MAX);
    if (fabs(psi[0]) > 1e-12 || fabs(psi[n - 1] - BC_PI) > 1e-9)
        return bc_error(BC_ERR_INVALID,
                        "profile: psi runs from %g to %g rad: must run from 0 to pi (%.10g)",
                        psi[0], psi[n - 1], BC_PI);
    for (int i = 0; i < n; i++) {
        if (!isfinite(psi[i]) || (i > 0 && !(psi[i] > psi[i - 1])))
            return bc_error(BC_ERR_INVALID,
                            "profile: psi[%d] = %g rad: must be finite and increasing", i, psi[i]);
        if (!(h[i] > 0 && h[i] < radius))
            return bc_error(BC_ERR_INVALID,
                            "profile: h[%d] = %g m at psi = %g rad: must be in (0, %g) m "
                            "(0 < h < R)",
                            i, h[i], psi[i], radius);
    }
    out->radius = radius;
    out->n = n;
    memcpy(out->psi, psi, sizeof(double) * (size_t)n);
    memcpy(out->h, h, sizeof(double) * (size_t)n);
    out->psi[0] = 0.0;
    out->psi[n - 1] = BC_PI;
    out->membrane_half_angle = NAN;
    steffen_slopes(out);
    return BC_OK;
}

int bc_profile_uniform(double radius, double thickness, int n, bc_profile *out)
{
    int s;
    if ((s = bc_check_positive("radius", radius, "m")) ||
        (s = bc_check_range("thickness", thickness, "m", 0, true, radius, true)))
        return s;
    if (n < 2 || n > BC_SECTION_PROFILE_MAX)
        return bc_error(BC_ERR_INVALID, "profile: %d samples: must be in [2, %d]", n,
                        BC_SECTION_PROFILE_MAX);
    out->radius = radius;
    out->n = n;
    for (int i = 0; i < n; i++) {
        out->psi[i] = BC_PI * i / (n - 1);
        out->h[i] = thickness;
        out->dh[i] = 0.0;
    }
    out->membrane_half_angle = NAN;
    return BC_OK;
}

/* The interval [psi_i, psi_(i+1)] holding |psi|, and the local coordinate in it. */
static int locate(const bc_profile *p, double psi, double *t)
{
    int lo = 0, hi = p->n - 1;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (p->psi[mid] <= psi)
            lo = mid;
        else
            hi = mid;
    }
    *t = (psi - p->psi[lo]) / (p->psi[lo + 1] - p->psi[lo]);
    return lo;
}

double bc_profile_thickness(const bc_profile *p, double psi)
{
    psi = fabs(psi);
    if (!(psi <= BC_PI))
        return NAN;
    double t;
    int i = locate(p, psi, &t);
    double d = p->psi[i + 1] - p->psi[i];
    double t2 = t * t, t3 = t2 * t;
    return (2 * t3 - 3 * t2 + 1) * p->h[i] + (t3 - 2 * t2 + t) * d * p->dh[i] +
           (-2 * t3 + 3 * t2) * p->h[i + 1] + (t3 - t2) * d * p->dh[i + 1];
}

double bc_profile_slope(const bc_profile *p, double psi)
{
    double sg = psi < 0 ? -1.0 : 1.0;
    psi = fabs(psi);
    if (!(psi <= BC_PI))
        return NAN;
    double t;
    int i = locate(p, psi, &t);
    double d = p->psi[i + 1] - p->psi[i];
    double t2 = t * t;
    double v = (6 * t2 - 6 * t) * p->h[i] / d + (3 * t2 - 4 * t + 1) * p->dh[i] +
               (-6 * t2 + 6 * t) * p->h[i + 1] / d + (3 * t2 - 2 * t) * p->dh[i + 1];
    return sg * v;
}
