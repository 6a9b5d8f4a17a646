/* The cured cross-section: a disc of radius R with a polygonal void.
 *
 * Geometry. Origin on the tube axis, y up, psi the central angle from the top, so that the
 * ray at psi points along (sin psi, cos psi). The void is a simple closed polygon
 * (x_k, y_k), k = 0..n-1, of either orientation.
 *
 * Polygon integrals (Green's theorem, c_k = x_k y_{k+1} - x_{k+1} y_k, indices mod n):
 *     A      = (1/2)  sum c_k
 *     A xbar = (1/6)  sum (x_k + x_{k+1}) c_k
 *     A ybar = (1/6)  sum (y_k + y_{k+1}) c_k
 *     int y^2 dA = (1/12) sum (y_k^2 + y_k y_{k+1} + y_{k+1}^2) c_k
 *     int x^2 dA = (1/12) sum (x_k^2 + x_k x_{k+1} + x_{k+1}^2) c_k
 * exact for the polygon; a clockwise polygon gives every sum with the opposite sign, so
 * they are all divided by sign(A). The sums are taken about the void's first vertex, which
 * keeps the cancellation of the second moments to that of the void's own size.
 *
 * Solid = disc - void. The disc has A = pi R^2, centroid at the origin and
 * int y^2 dA = int x^2 dA = pi R^4 / 4. With A_v, (x_v, y_v) and I_v (about the void's own
 * centroid) for the void:
 *     A_s = pi R^2 - A_v,   y_s = -A_v y_v / A_s,   x_s = -A_v x_v / A_s,
 *     I_x = pi R^4/4 + pi R^2 y_s^2 - [I_vx + A_v (y_v - y_s)^2]   (parallel axes),
 *     S_v = A_v (y_v - y_s),  offset e = y_v - y_s,
 * and I_y likewise about the vertical axis x = x_s. The product of inertia is not computed:
 * the sections of the model are symmetric about the vertical.
 *
 * Thickness along the ray at psi: R - r(psi), with r(psi) the distance from the axis to the
 * farthest intersection of the ray with the void's boundary, or the full radius R when the
 * ray misses the void (a void off the axis). The intersections are exact for the polygon.
 * Extremes over all rays, exact for the polygon:
 *  - min: R - max_k |(x_k, y_k)|, since |p| is convex along an edge;
 *  - max: between two consecutive vertex directions the farthest intersection lies on one
 *    fixed edge (edges of a simple polygon cross only at vertices), so the smallest r over
 *    that sector is the distance from the axis to the part of that edge inside the sector.
 *    This costs O(n^2). The usual void, star-shaped about the axis (the vertex directions
 *    turn monotonically once around it), is recognised first: every ray then meets one
 *    edge, and the answer is the distance from the axis to the nearest edge, in O(n).
 *
 * Assumptions: the polygon is simple (not checked) and lies in the closed disc (checked).
 * A polygon inscribed in a smooth outline converges to it at second order in the spacing.
 * Bending stiffness B = E I_x with E = 3 G (incompressible elastomer, small strains),
 * bending in the vertical plane about the horizontal centroidal axis (Jones et al.,
 * Nature 599, 229, 2021, Methods; Timoshenko & Gere, Mechanics of Materials, for the
 * parallel-axis theorem). */
#include "bubblecast/section.h"
#include "bubblecast/cast.h"

#include "core/core.h"

#include <math.h>
#include <stdlib.h>

typedef struct polygon_moments {
    double area;     ///< > 0 [m^2]
    double cx, cy;   ///< centroid [m]
    double ixx, iyy; ///< int (y - cy)^2 dA, int (x - cx)^2 dA [m^4]
} polygon_moments;

static void polygon_integrals(const double *x, const double *y, int n, polygon_moments *m)
{
    double x0 = x[0], y0 = y[0];
    double a = 0, sx = 0, sy = 0, sxx = 0, syy = 0;
    for (int k = 0; k < n; k++) {
        int j = (k + 1 == n) ? 0 : k + 1;
        double xk = x[k] - x0, yk = y[k] - y0, xj = x[j] - x0, yj = y[j] - y0;
        double c = xk * yj - xj * yk;
        a += c;
        sx += (xk + xj) * c;
        sy += (yk + yj) * c;
        sxx += (xk * xk + xk * xj + xj * xj) * c;
        syy += (yk * yk + yk * yj + yj * yj) * c;
    }
    double sign = a < 0 ? -1.0 : 1.0;
    double area = 0.5 * a * sign;
    m->area = area;
    if (area == 0) {
        m->cx = m->cy = m->ixx = m->iyy = 0;
        return;
    }
    double cx = sx * sign / (6 * area), cy = sy * sign / (6 * area);
    m->cx = x0 + cx;
    m->cy = y0 + cy;
    m->ixx = syy * sign / 12 - area * cy * cy;
    m->iyy = sxx * sign / 12 - area * cx * cx;
}

static double cross(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

/* Intersection of the ray t (dx, dy), t >= 0 (unit direction), with the edge from
 * (ax, ay) to (bx, by): the largest t of the intersection, or -1 if there is none. A ray
 * through a vertex hits both of its edges: the small slack on u absorbs rounding. */
static double ray_edge(double dx, double dy, double ax, double ay, double bx, double by)
{
    const double slack = 1e-12;
    double ex = bx - ax, ey = by - ay;
    double den = cross(dx, dy, ex, ey);
    if (den == 0) {
        if (cross(dx, dy, ax, ay) != 0)
            return -1;
        double ta = ax * dx + ay * dy, tb = bx * dx + by * dy;
        double t = ta > tb ? ta : tb;
        return t >= 0 ? t : -1;
    }
    double t = cross(ax, ay, ex, ey) / den;
    double u = cross(ax, ay, dx, dy) / den;
    if (u < -slack || u > 1 + slack || t < 0)
        return -1;
    return t;
}

/* Farthest intersection of the ray at psi with the polygon; -1 when it misses. */
static double ray_polygon(const double *x, const double *y, int n, double psi, int *edge)
{
    double dx = sin(psi), dy = cos(psi);
    double best = -1;
    int best_edge = -1;
    for (int k = 0; k < n; k++) {
        int j = (k + 1 == n) ? 0 : k + 1;
        double t = ray_edge(dx, dy, x[k], y[k], x[j], y[j]);
        if (t > best) {
            best = t;
            best_edge = k;
        }
    }
    if (edge)
        *edge = best_edge;
    return best;
}

/* Where the line through edge (a, b) meets the ray at psi. */
static void line_at(double ax, double ay, double bx, double by, double psi, double *px, double *py)
{
    double dx = sin(psi), dy = cos(psi);
    double ex = bx - ax, ey = by - ay;
    double den = cross(dx, dy, ex, ey);
    double t = den != 0 ? cross(ax, ay, ex, ey) / den : hypot(ax, ay);
    *px = t * dx;
    *py = t * dy;
}

static double segment_distance(double ax, double ay, double bx, double by)
{
    double ex = bx - ax, ey = by - ay;
    double ee = ex * ex + ey * ey;
    double u = ee > 0 ? -(ax * ex + ay * ey) / ee : 0;
    if (u < 0)
        u = 0;
    if (u > 1)
        u = 1;
    return hypot(ax + u * ex, ay + u * ey);
}

static int compare_double(const void *a, const void *b)
{
    double u = *(const double *)a, v = *(const double *)b;
    return (u > v) - (u < v);
}

/* Whether the vertex directions turn strictly monotonically once around the axis; the
 * polygon is then star-shaped about it, each ray crossing exactly one edge. */
static bool star_shaped_about_axis(const double *x, const double *y, int n)
{
    double total = 0;
    int sign = 0;
    for (int k = 0; k < n; k++) {
        int j = (k + 1 == n) ? 0 : k + 1;
        double turn = atan2(cross(x[k], y[k], x[j], y[j]), x[k] * x[j] + y[k] * y[j]);
        int sk = (turn > 0) - (turn < 0);
        if (sk == 0 || (sign != 0 && sk != sign) || (x[k] == 0 && y[k] == 0))
            return false;
        sign = sk;
        total += turn;
    }
    return fabs(fabs(total) - 2 * BC_PI) < 1e-6;
}

/* Smallest farthest-intersection distance over all rays, or -1 if some ray misses. */
static int min_ray_distance(const double *x, const double *y, int n, double *out)
{
    if (star_shaped_about_axis(x, y, n)) {
        double best = INFINITY;
        for (int k = 0; k < n; k++) {
            int j = (k + 1 == n) ? 0 : k + 1;
            double d = segment_distance(x[k], y[k], x[j], y[j]);
            if (d < best)
                best = d;
        }
        *out = best;
        return BC_OK;
    }
    double *angle = bc_malloc((size_t)n * sizeof *angle);
    if (!angle)
        return bc_error(BC_ERR_NOMEM, "section: out of memory for %d outline points", n);
    for (int k = 0; k < n; k++)
        angle[k] = atan2(x[k], y[k]);
    qsort(angle, (size_t)n, sizeof *angle, compare_double);

    const double min_sector = 1e-13;
    double best = INFINITY;
    for (int s = 0; s < n; s++) {
        double a1 = angle[s];
        double a2 = (s + 1 < n) ? angle[s + 1] : angle[0] + 2 * BC_PI;
        if (a2 - a1 <= min_sector)
            continue;
        int edge;
        if (ray_polygon(x, y, n, 0.5 * (a1 + a2), &edge) < 0) {
            best = -1;
            break;
        }
        int j = (edge + 1 == n) ? 0 : edge + 1;
        double p1x, p1y, p2x, p2y;
        line_at(x[edge], y[edge], x[j], y[j], a1, &p1x, &p1y);
        line_at(x[edge], y[edge], x[j], y[j], a2, &p2x, &p2y);
        double d = segment_distance(p1x, p1y, p2x, p2y);
        if (d < best)
            best = d;
    }
    bc_free(angle);
    *out = best;
    return BC_OK;
}

int bc_section_from_outline(double radius, const double *x, const double *y, int n, bc_section *out)
{
    if (!out)
        return bc_error(BC_ERR_INVALID, "section: output pointer is NULL");
    int s = bc_check_positive("radius", radius, "m");
    if (s)
        return s;
    if (n < 3)
        return bc_error(BC_ERR_INVALID, "void outline: %d points: a polygon needs >= 3", n);
    if (!x || !y)
        return bc_error(BC_ERR_INVALID, "void outline: coordinate array is NULL");
    for (int k = 0; k < n; k++) {
        if (!isfinite(x[k]) || !isfinite(y[k]))
            return bc_error(BC_ERR_INVALID,
                            "void outline point %d: (x, y) = (%g, %g) m: must be finite", k, x[k],
                            y[k]);
        double r = hypot(x[k], y[k]);
        if (r > radius)
            return bc_error(BC_ERR_INVALID,
                            "void outline point %d: (x, y) = (%g, %g) m at distance %g m "
                            "from the axis: must lie inside the disc, distance <= radius = "
                            "%g m",
                            k, x[k], y[k], r, radius);
    }

    polygon_moments v;
    polygon_integrals(x, y, n, &v);
    double disc_area = BC_PI * radius * radius;
    if (!(v.area > 1e-14 * disc_area))
        return bc_error(BC_ERR_INVALID,
                        "void outline: area = %g m^2: must be > 0 (the %d points are "
                        "collinear or the polygon is degenerate)",
                        v.area, n);

    double as = disc_area - v.area;
    double ys = -v.area * v.cy / as, xs = -v.area * v.cx / as;
    double ev = v.cy - ys, exv = v.cx - xs;
    double disc_i = 0.25 * disc_area * radius * radius;
    double void_ix = v.ixx + v.area * ev * ev;
    double void_iy = v.iyy + v.area * exv * exv;

    double rmax = 0;
    for (int k = 0; k < n; k++) {
        double r = hypot(x[k], y[k]);
        if (r > rmax)
            rmax = r;
    }
    double top = ray_polygon(x, y, n, 0.0, NULL);
    double rmin = -1;
    s = min_ray_distance(x, y, n, &rmin);
    if (s)
        return s;

    *out = (bc_section){
        .radius = radius,
        .solid_area = as,
        .void_area = v.area,
        .solid_centroid_y = ys,
        .void_centroid_y = v.cy,
        .offset = ev,
        .second_moment = disc_i + disc_area * ys * ys - void_ix,
        .second_moment_y = disc_i + disc_area * xs * xs - void_iy,
        .void_second_moment = void_ix,
        .void_first_moment = v.area * ev,
        .membrane_thickness = top < 0 ? radius : radius - top,
        .max_thickness = rmin < 0 ? radius : radius - rmin,
        .min_thickness = radius - rmax,
    };
    return BC_OK;
}

int bc_section_outline_from_profile(double radius, const double *psi, const double *h, int m,
                                    double *x, double *y, int capacity, int *count)
{
    const double angle_slack = 1e-9;
    int s = bc_check_positive("radius", radius, "m");
    if (s)
        return s;
    if (!psi || !h || !x || !y || !count)
        return bc_error(BC_ERR_INVALID, "section profile: NULL array or count pointer");
    if (m < 3)
        return bc_error(BC_ERR_INVALID,
                        "section profile: %d samples: needs >= 3 over psi in [0, pi]", m);
    int needed = 2 * m - 2;
    *count = needed;
    if (capacity < needed)
        return bc_error(BC_ERR_INVALID,
                        "section profile: capacity = %d points: must be >= %d (2 m - 2 for "
                        "m = %d samples)",
                        capacity, needed, m);
    for (int i = 0; i < m; i++) {
        if (!isfinite(psi[i]))
            return bc_error(BC_ERR_INVALID, "psi[%d] = %g rad: must be finite", i, psi[i]);
        if (!(isfinite(h[i]) && h[i] > 0 && h[i] < radius))
            return bc_error(BC_ERR_INVALID,
                            "h[%d] = %g m at psi = %g rad: must be in (0, %g) m, the radius", i,
                            h[i], psi[i], radius);
        if (i > 0 && !(psi[i] > psi[i - 1]))
            return bc_error(BC_ERR_INVALID,
                            "psi[%d] = %g rad: must be > psi[%d] = %g rad (increasing)", i, psi[i],
                            i - 1, psi[i - 1]);
    }
    if (fabs(psi[0]) > angle_slack)
        return bc_error(BC_ERR_INVALID, "psi[0] = %g rad: must be 0 (the apex)", psi[0]);
    if (fabs(psi[m - 1] - BC_PI) > angle_slack)
        return bc_error(BC_ERR_INVALID, "psi[%d] = %.17g rad: must be pi (the bottom)", m - 1,
                        psi[m - 1]);

    /* Counterclockwise from the apex: down the left side (x < 0), up the right. The two
     * points on the axis are placed on it exactly. */
    for (int i = 0; i < m; i++) {
        double r = radius - h[i];
        bool axis = (i == 0 || i == m - 1);
        x[i] = axis ? 0.0 : -r * sin(psi[i]);
        y[i] = axis ? (i == 0 ? r : -r) : r * cos(psi[i]);
    }
    for (int i = m - 2, k = m; i >= 1; i--, k++) {
        x[k] = -x[i];
        y[k] = y[i];
    }
    return BC_OK;
}

int bc_section_annulus(double radius, double thickness, bc_section *out)
{
    if (!out)
        return bc_error(BC_ERR_INVALID, "section: output pointer is NULL");
    int s = bc_check_positive("radius", radius, "m");
    if (s)
        return s;
    s = bc_check_range("thickness", thickness, "m", 0, true, radius, false);
    if (s)
        return s;
    double a = radius - thickness;
    double void_area = BC_PI * a * a;
    double void_i = 0.25 * void_area * a * a;
    double i = 0.25 * BC_PI * (radius * radius * radius * radius) - void_i;
    *out = (bc_section){
        .radius = radius,
        .solid_area = BC_PI * radius * radius - void_area,
        .void_area = void_area,
        .solid_centroid_y = 0,
        .void_centroid_y = 0,
        .offset = 0,
        .second_moment = i,
        .second_moment_y = i,
        .void_second_moment = void_i,
        .void_first_moment = 0,
        .membrane_thickness = thickness,
        .max_thickness = thickness,
        .min_thickness = thickness,
    };
    return BC_OK;
}

double bc_section_bending_stiffness(const bc_section *s, double shear_modulus)
{
    if (!s) {
        bc_error(BC_ERR_INVALID, "section: NULL section");
        return NAN;
    }
    if (bc_check_positive("shear_modulus", shear_modulus, "Pa"))
        return NAN;
    if (bc_check_positive("section.second_moment", s->second_moment, "m^4"))
        return NAN;
    return 3.0 * shear_modulus * s->second_moment;
}

int bc_section_from_cast(const bc_cast_result *cast, int film_points, bc_section *out)
{
    if (!cast || !out)
        return bc_error(BC_ERR_INVALID, "section from cast: NULL argument");
    if (film_points < 2 || film_points > 1000000)
        return bc_error(BC_ERR_INVALID, "film_points = %d: must be in [2, 1000000]", film_points);
    int cap = 2 * film_points + 2 * BC_BATH_MAX_POINTS + 8, n = 0;
    double *x = bc_malloc(sizeof(double) * (size_t)cap),
           *y = bc_malloc(sizeof(double) * (size_t)cap);
    int s = x && y ? BC_OK : bc_error(BC_ERR_NOMEM, "section from cast: out of memory");
    if (s == BC_OK && !(s = bc_cast_void_outline(cast, film_points, x, y, cap, &n)) && n > cap)
        s = bc_error(BC_ERR_INVALID, "section from cast: the outline has %d points, more than %d",
                     n, cap);
    if (s == BC_OK)
        s = bc_section_from_outline(cast->radius, x, y, n, out);
    bc_free(x);
    bc_free(y);
    if (s)
        return s;
    double disc = BC_PI * cast->radius * cast->radius;
    if (!(cast->deposited_area > 0 && cast->deposited_area < disc))
        return bc_error(BC_ERR_INVALID,
                        "section from cast: deposited_area = %g m^2: must be in (0, %g) m^2, the "
                        "tube's",
                        cast->deposited_area, disc);
    out->solid_area = cast->deposited_area;
    out->void_area = disc - cast->deposited_area;
    return BC_OK;
}
