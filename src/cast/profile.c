/* The matched wall-thickness profile h(psi) of a cast tube, and the outline of its void.
 *
 * psi is the central angle from the top (0 at the apex, pi at the bottom); the profile is
 * symmetric, h(-psi) = h(psi). Two regions meet at the contact angle psi* of the bath
 * (bath.c):
 *
 *   psi <= psi*:  h = h_film(psi), the drained film from the deposited h_i (drainage.c,
 *                 bc_film_thickness: exact characteristics, the similarity shape
 *                 h_f g(psi) once the film has forgotten its start);
 *   psi >  psi*:  h = R - t(psi), t the distance from the tube axis to the bath's free
 *                 surface along the direction (sin psi, cos psi).
 *
 * The free surface is the bath's polyline (steps + 1 points from its lowest point to the
 * contact), and t is its exact intersection with the line; the polyline's chords lie
 * within kappa ds^2 / 8 of the smooth surface, which bounds the error of h there (about
 * 1e-5 R at 256 steps). The bath ends on the film's inner surface, R - h_film(psi*), with
 * the film's own tangent, so h is continuous at psi* (to the bath solver's tolerance) and
 * so is its slope, up to the turning of the last chord: a kink that vanishes as 1/steps
 * (a cubic through the tangent angles would remove it).
 *
 * Thickness along the diameter. In general the wall at psi is measured along the whole
 * line through the axis: from the outer wall point R (sin psi, cos psi) inwards, through
 * the axis, to the first point of the void's boundary, h = R - t with t the largest signed
 * parameter along (sin psi, cos psi) at which the line meets the boundary (both halves of
 * the free surface and the film), 2R if it never does. When the void contains the axis
 * (the lowest point of the free surface below it, y0 < 0) that is the ray from the axis,
 * which meets the free surface once: found by bisection on the sign of a cross product.
 * Otherwise (a small void in a wide tube, a flat pool above the axis: BC_FLAG_VOID_OFF_CENTRE)
 * every segment is tried. Where rays from the axis would meet the void twice this takes
 * the outer crossing, and below the void the line's far side: h is continuous in psi as
 * long as the line meets the void. A void above the axis lies within polar angles
 * |psi| < alpha < pi/2, so the lines at alpha < psi < pi - alpha miss it: there h = 2R,
 * and h jumps at psi = alpha and pi - alpha (no definition along lines through the axis
 * can avoid that; a normal thickness would).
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
        (s = bc_check_nonnegative("film.h_i", r->film.h_i, "m")) ||
        (s = bc_check_nonnegative("film.tau", r->film.tau, "")))
        return s;
    double apex = bc_film_apex(&r->film);
    if (!(apex < r->radius))
        return bc_error(BC_ERR_INVALID, "film apex = %g m: must be < radius = %g m", apex,
                        r->radius);
    const bc_bath *b = &r->bath;
    if (b->n < 2 || b->n > BC_BATH_MAX_POINTS)
        return bc_error(BC_ERR_INVALID, "bath.n = %d: the bath is not solved (must be in [2, %d])",
                        b->n, BC_BATH_MAX_POINTS);
    if (!(b->contact_psi > 0 && b->contact_psi < BC_PI))
        return bc_error(BC_ERR_INVALID, "bath.contact_psi = %g rad: must be in (0, pi)",
                        b->contact_psi);
    return BC_OK;
}

/* Signed parameter t of the line t (dx, dy) where it crosses the segment from (qx, qy) to
 * (qx + ex, qy + ey), or -INFINITY if it does not. */
static double line_segment(double qx, double qy, double ex, double ey, double dx, double dy)
{
    double den = dx * ey - dy * ex;
    if (den == 0)
        return -INFINITY;
    double lambda = (qx * dy - qy * dx) / den;
    /* a little slack: the line may pass through a vertex (the bottom point at psi = pi) */
    if (lambda < -1e-12 || lambda > 1.0 + 1e-12)
        return -INFINITY;
    return (qx * ey - qy * ex) / den;
}

static double ray_segment(const bc_bath *b, int i, double dx, double dy)
{
    return line_segment(b->x[i], b->y[i], b->x[i + 1] - b->x[i], b->y[i + 1] - b->y[i], dx, dy);
}

/* The film's inner radius at |psi| <= psi*. */
static double film_radius(const bc_cast_result *r, double psi)
{
    return r->radius - bc_film_thickness(&r->film, fabs(psi));
}

/* h(psi) for 0 <= psi <= pi. */
static double thickness(const bc_cast_result *r, double psi)
{
    const bc_bath *b = &r->bath;
    if (psi <= b->contact_psi)
        return bc_film_thickness(&r->film, psi);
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
    /* The whole diameter: both halves of the free surface, and the film where the line
     * crosses it on the far side (angle psi - pi, |psi - pi| < psi*). */
    double best = -r->radius;
    for (int i = 0; i <= last; i++) {
        double t = ray_segment(b, i, dx, dy);
        double tm =
            line_segment(-b->x[i], b->y[i], b->x[i] - b->x[i + 1], b->y[i + 1] - b->y[i], dx, dy);
        best = fmax(best, fmax(t, tm));
    }
    if (BC_PI - psi < b->contact_psi)
        best = fmax(best, -film_radius(r, BC_PI - psi));
    return r->radius - fmin(best, r->radius);
}

int bc_cast_profile_fill(bc_cast_result *r, int points)
{
    int s = check_solved(r);
    if (s)
        return s;
    if (points < 2 || points > BC_PROFILE_MAX_POINTS)
        return bc_error(BC_ERR_INVALID, "profile_points = %d: must be in [2, %d]", points,
                        BC_PROFILE_MAX_POINTS);
    for (int j = 0; j < points; j++) {
        double psi = j == points - 1 ? BC_PI : j * BC_PI / (points - 1);
        r->psi[j] = psi;
        r->h[j] = thickness(r, psi);
    }
    r->n = points;
    if (!(r->bath.y_bottom < 0))
        r->flags |= BC_FLAG_VOID_OFF_CENTRE;
    return BC_OK;
}

double bc_cast_thickness_at(const bc_cast_result *r, double psi)
{
    if (!r || check_solved(r) != BC_OK || !(fabs(psi) <= BC_PI))
        return NAN;
    return thickness(r, fabs(psi));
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
        double a = film_radius(r, psi);
        x[k] = a * sin(psi);
        y[k] = a * cos(psi);
    }
    for (int i = n - 1; i >= 1; i--, k++) {
        x[k] = -b->x[i];
        y[k] = b->y[i];
    }
    return BC_OK;
}
