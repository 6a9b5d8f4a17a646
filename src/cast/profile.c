/* The matched wall-thickness profile h(psi) of a cast tube, and the outline of its void.
 *
 * psi is the central angle from the top (0 at the apex, pi at the bottom); the profile is
 * symmetric, h(-psi) = h(psi). Two regions meet at the contact angle psi* of the bath
 * (bath.c):
 *
 *   psi <= psi*:  h = h_f g(psi), the drained film (drainage.c), g(0) = 1;
 *   psi >  psi*:  h = R - t(psi), t the distance from the tube axis, along the ray at psi,
 *                 to the bath's free surface.
 *
 * The free surface is the bath's polyline (steps + 1 points from its lowest point to the
 * contact), and t is its exact intersection with the ray; the polyline's chords lie
 * within kappa ds^2 / 8 of the smooth surface, which bounds the error of h there (about
 * 1e-5 R at 256 steps). The bath ends on the film's inner surface, R - h_f g(psi*), with
 * the film's own tangent, so h is continuous at psi* (to the bath solver's tolerance) and
 * so is its slope, up to the turning of the last chord: a kink that vanishes as 1/steps
 * (a cubic through the tangent angles would remove it).
 *
 * The void contains the axis when the lowest point of the free surface is below it
 * (y0 < 0); then every ray meets the free surface once, found by bisection on the sign of
 * a cross product. Otherwise (a small void in a wide tube, a flat pool above the axis) a
 * ray may meet the surface twice or not at all: the outer intersection sets the wall
 * thickness, rays that miss get h = R, and BC_FLAG_VOID_OFF_CENTRE is raised.
 *
 * Reference: Jones et al., Nature 599, 229 (2021), Fig. 2; docs/models/cast.md. */
#include "cast_internal.h"

#include "core/core.h"

#include <math.h>
#include <stdbool.h>

static int check_solved(const bc_cast_result *r)
{
    if (!r)
        return bc_error(BC_ERR_INVALID, "cast result: missing");
    int s;
    if ((s = bc_check_positive("radius", r->radius, "m")) ||
        (s = bc_check_range("h_f", r->h_f, "m", 0.0, false, r->radius, true)))
        return s;
    const bc_bath *b = &r->bath;
    if (b->n < 2 || b->n > BC_BATH_MAX_POINTS)
        return bc_error(BC_ERR_INVALID, "bath.n = %d: the bath is not solved (must be in [2, %d])",
                        b->n, BC_BATH_MAX_POINTS);
    if (!(b->contact_psi > 0 && b->contact_psi < BC_PI))
        return bc_error(BC_ERR_INVALID, "bath.contact_psi = %g rad: must be in (0, pi)",
                        b->contact_psi);
    return BC_OK;
}

/* Distance t along the unit ray d from the axis to segment i of the free surface, or -1
 * if the ray misses it. */
static double ray_segment(const bc_bath *b, int i, double dx, double dy)
{
    double qx = b->x[i], qy = b->y[i];
    double ex = b->x[i + 1] - qx, ey = b->y[i + 1] - qy;
    double den = dx * ey - dy * ex;
    if (den == 0)
        return -1.0;
    double lambda = (qx * dy - qy * dx) / den;
    double t = (qx * ey - qy * ex) / den;
    if (lambda < 0.0 || lambda > 1.0 || t < 0.0)
        return -1.0;
    return t;
}

/* h(psi) for 0 <= psi <= pi; *miss is set when the ray misses the void. */
static double thickness(const bc_cast_result *r, double psi, bool *miss)
{
    const bc_bath *b = &r->bath;
    if (psi <= b->contact_psi)
        return r->h_f * bc_cast_film_shape(psi);
    double dx = sin(psi), dy = cos(psi);
    int last = b->n - 2;
    if (b->y_bottom < 0) {
        /* The polar angle of the points falls from pi (bottom) to psi* (contact): the
         * segment that the ray crosses changes the sign of d x Q. */
        int lo = 0, hi = last + 1;
        while (hi - lo > 1) {
            int mid = (lo + hi) / 2;
            if (dx * b->y[mid] - dy * b->x[mid] <= 0)
                lo = mid;
            else
                hi = mid;
        }
        double t = ray_segment(b, lo, dx, dy);
        if (t >= 0)
            return r->radius - t;
        /* Rounding at a vertex: the neighbours decide. */
        for (int i = lo > 0 ? lo - 1 : 0; i <= last && i <= lo + 1; i++)
            if ((t = ray_segment(b, i, dx, dy)) >= 0)
                return r->radius - t;
    }
    double best = -1.0;
    for (int i = 0; i <= last; i++) {
        double t = ray_segment(b, i, dx, dy);
        if (t > best)
            best = t;
    }
    if (best < 0) {
        *miss = true;
        return r->radius;
    }
    return r->radius - best;
}

int bc_cast_profile_fill(bc_cast_result *r, int points)
{
    int s = check_solved(r);
    if (s)
        return s;
    if (points < 2 || points > BC_PROFILE_MAX_POINTS)
        return bc_error(BC_ERR_INVALID, "profile_points = %d: must be in [2, %d]", points,
                        BC_PROFILE_MAX_POINTS);
    bool miss = false;
    for (int j = 0; j < points; j++) {
        double psi = j == points - 1 ? BC_PI : j * BC_PI / (points - 1);
        r->psi[j] = psi;
        r->h[j] = thickness(r, psi, &miss);
    }
    r->n = points;
    if (miss)
        r->flags |= BC_FLAG_VOID_OFF_CENTRE;
    return BC_OK;
}

double bc_cast_thickness_at(const bc_cast_result *r, double psi)
{
    if (!r || check_solved(r) != BC_OK || !(fabs(psi) <= BC_PI))
        return NAN;
    bool miss = false;
    return thickness(r, fabs(psi), &miss);
}

int bc_cast_void_outline(const bc_cast_result *r, int film_points, double *x, double *y,
                         int capacity, int *count)
{
    if (!count)
        return bc_error(BC_ERR_INVALID, "void outline: missing count");
    *count = 0;
    int s = check_solved(r);
    if (s)
        return s;
    if (film_points < 1 || film_points > 1 << 24)
        return bc_error(BC_ERR_INVALID, "film_points = %d: must be in [1, %d]", film_points,
                        1 << 24);
    const bc_bath *b = &r->bath;
    int n = b->n, needed = 2 * n + 2 * film_points - 2;
    *count = needed;
    if (capacity < needed)
        return bc_error(BC_ERR_INVALID,
                        "capacity = %d: the outline needs %d points (2 bath.n + 2 film_points "
                        "- 2)",
                        capacity, needed);
    if (!x || !y)
        return bc_error(BC_ERR_INVALID, "void outline: missing x or y");
    int k = 0;
    for (int i = 0; i < n; i++, k++) {
        x[k] = b->x[i];
        y[k] = b->y[i];
    }
    /* Over the top, from psi* to -psi*, both ends excluded (they are the contacts). */
    double ps = b->contact_psi;
    for (int j = 1; j < 2 * film_points; j++, k++) {
        double psi = ps * (1.0 - (double)j / film_points);
        double a = r->radius - r->h_f * bc_cast_film_shape(fabs(psi));
        x[k] = a * sin(psi);
        y[k] = a * cos(psi);
    }
    for (int i = n - 1; i >= 1; i--, k++) {
        x[k] = -b->x[i];
        y[k] = b->y[i];
    }
    return BC_OK;
}
