/* The matched profile h(psi) and the void outline (src/cast/profile.c), on casts set up by
 * hand from a solved bath (no dependence on bc_cast_run). */
#include "test.h"

#include "bubblecast/cast.h"
#include "cast/cast_internal.h"

#define PI 3.14159265358979323846

static bc_cast_result cast;
static double ox[2 * BC_BATH_MAX_POINTS + 8192], oy[2 * BC_BATH_MAX_POINTS + 8192];

/* The library's placeholder melt (rho = 1150 kg/m^3, gamma = 0.021 N/m, material.c):
 * l_c = sqrt(gamma / (rho g)). */
static double placeholder_lc(void) { return sqrt(0.021 / (1150.0 * 9.80665)); }

/* A cast with R, h_f and a void of radius R - h_i, bath solved with steps. */
static int make_cast(double R, double h_f, double h_i, double lc, int steps)
{
    memset(&cast, 0, sizeof cast);
    cast.radius = R;
    cast.h_f = h_f;
    cast.h_i = h_i;
    bc_bath_def d = bc_bath_def_default();
    d.steps = steps;
    cast.film = bc_film_from_apex(1e3 * R, h_f);
    return bc_cast_bath_solve(R, &cast.film, lc, PI * (R - h_i) * (R - h_i), &d, &cast.bath);
}

static void test_samples(void)
{
    double R = 2.385e-3, h_f = 0.1431e-3;
    CHECK_OK(make_cast(R, h_f, 0.33 * R, placeholder_lc(), 256));
    CHECK_OK(bc_cast_profile_fill(&cast, 181));
    CHECK(cast.n == 181);
    CHECK_ABS(cast.psi[0], 0.0, 0.0);
    CHECK_ABS(cast.psi[180], PI, 0.0);
    CHECK_REL(cast.psi[45], PI / 4.0, 1e-15);
    /* The apex is the drained film itself. */
    CHECK_REL(cast.h[0], h_f, 1e-14);
    /* The ray straight down meets the bottom of the free surface. */
    CHECK_REL(cast.h[180], R + cast.bath.y_bottom, 1e-14);
    CHECK((cast.flags & BC_FLAG_VOID_OFF_CENTRE) == 0);
    int decreasing = 0;
    for (int j = 0; j < cast.n; j++) {
        CHECK_REL(bc_cast_thickness_at(&cast, cast.psi[j]), cast.h[j], 1e-15);
        CHECK_REL(bc_cast_thickness_at(&cast, -cast.psi[j]), cast.h[j], 1e-15);
        if (j > 0 && cast.h[j] < cast.h[j - 1])
            decreasing++;
    }
    /* Thin film on top, thickening all the way to the bath at the bottom. */
    CHECK(decreasing == 0);
    /* In the film region the profile is h_f g(psi), in the bath it follows the surface:
     * at psi = 100 degrees the ray meets it between two polyline points. */
    double psi = 100.0 * PI / 180.0, t = R - bc_cast_thickness_at(&cast, psi);
    CHECK(psi > cast.bath.contact_psi);
    double px = t * sin(psi), py = t * cos(psi), best = INFINITY;
    for (int i = 0; i + 1 < cast.bath.n; i++) {
        double ex = cast.bath.x[i + 1] - cast.bath.x[i], ey = cast.bath.y[i + 1] - cast.bath.y[i];
        double cr = (px - cast.bath.x[i]) * ey - (py - cast.bath.y[i]) * ex;
        double dot = (px - cast.bath.x[i]) * ex + (py - cast.bath.y[i]) * ey;
        if (dot >= 0 && dot <= ex * ex + ey * ey)
            best = fmin(best, fabs(cr) / sqrt(ex * ex + ey * ey));
    }
    CHECK(best < 1e-15 * R * 10);
    double p2 = 0.5 * cast.bath.contact_psi;
    CHECK_REL(bc_cast_thickness_at(&cast, p2), bc_film_thickness(&cast.film, p2), 1e-15);
    CHECK_REL(bc_cast_thickness_at(&cast, p2), h_f * bc_cast_film_shape(p2), 1e-14);
    CHECK(isnan(bc_cast_thickness_at(&cast, 3.2)));
}

static void test_continuity_at_contact(void)
{
    double R = 2.385e-3, h_f = 0.1431e-3, lc = placeholder_lc();
    CHECK_OK(make_cast(R, h_f, 0.33 * R, lc, 256));
    double ps = cast.bath.contact_psi, h0 = h_f * bc_cast_film_shape(ps);
    /* The bath ends on the film surface to the solver's tolerance (1e-12 of R) and the ray
     * intersection is exact up to rounding: a jump of at most ~1e-11 of h there, where a
     * meniscus joined to the wrong circle would jump by h_f (g(psi*) - 1) ~ 4e-2 h. */
    double eps = 1e-12;
    double left = bc_cast_thickness_at(&cast, ps * (1.0 - eps));
    double right = bc_cast_thickness_at(&cast, ps * (1.0 + eps));
    CHECK_REL(right, h0, 1e-10);
    CHECK_REL(left, h0, 1e-10);
    /* The slope: the film's h' against the last chord's. The chord turns by half the
     * surface's turning over a step, so the kink is O(1/steps) and vanishes with it; a
     * junction tangent to the circle r = r_f(psi*) instead would leave
     * R tan(delta) ~ 2e-5 m/rad. */
    int steps[4] = {128, 256, 512, 1024};
    double hs[4], kink[4];
    for (int k = 0; k < 4; k++) {
        CHECK_OK(make_cast(R, h_f, 0.33 * R, lc, steps[k]));
        ps = cast.bath.contact_psi;
        double d = 1e-7;
        double sl = (bc_cast_thickness_at(&cast, ps) - bc_cast_thickness_at(&cast, ps - d)) / d;
        double sr = (bc_cast_thickness_at(&cast, ps + d) - bc_cast_thickness_at(&cast, ps)) / d;
        hs[k] = 1.0 / steps[k];
        kink[k] = fabs(sr - sl);
    }
    double film_slope =
        h_f * (bc_cast_film_shape(ps + 1e-6) - bc_cast_film_shape(ps - 1e-6)) / 2e-6;
    fprintf(stderr,
            "  slope kink at psi*: %.3e m/rad at 256 steps, %.3e at 1024 (film slope "
            "%.3e m/rad)\n",
            kink[1], kink[3], film_slope);
    CHECK_ORDER(hs, kink, 4, 1.0, 0.1);
    CHECK(kink[3] < 0.3 * film_slope);
}

static void test_outline(void)
{
    double R = 1.873e-3, h_f = 0.1173e-3;
    CHECK_OK(make_cast(R, h_f, 0.3121 * R, placeholder_lc(), 128));
    int n = cast.bath.n, N = 37, count = -1;
    int needed = 2 * n + 2 * N - 2;
    CHECK_STATUS(bc_cast_void_outline(&cast, N, ox, oy, needed - 1, &count), BC_ERR_INVALID);
    CHECK_MESSAGE("capacity");
    CHECK(count == needed);
    CHECK_OK(bc_cast_void_outline(&cast, N, ox, oy, needed, &count));
    CHECK(count == needed);
    /* Starts at the bottom of the free surface, first point not repeated. */
    CHECK_ABS(ox[0], 0.0, 0.0);
    CHECK_REL(oy[0], cast.bath.y_bottom, 1e-15);
    CHECK(ox[count - 1] != ox[0]);
    /* Counterclockwise, symmetric about x = 0: point k mirrors point count - k. */
    double a = 0;
    for (int k = 0; k < count; k++) {
        int j = (k + 1) % count;
        a += ox[k] * oy[j] - ox[j] * oy[k];
    }
    CHECK(a > 0);
    for (int k = 1; k < count; k++) {
        CHECK_ABS(ox[count - k], -ox[k], 1e-15 * R);
        CHECK_ABS(oy[count - k], oy[k], 1e-15 * R);
    }
    /* The apex of the film is in the middle. */
    CHECK_ABS(ox[n - 1 + N], 0.0, 1e-15 * R);
    CHECK_REL(oy[n - 1 + N], R - h_f, 1e-15);
    /* The contact is shared by the free surface and the film. */
    CHECK_REL(hypot(ox[n - 1], oy[n - 1]), R - bc_film_thickness(&cast.film, cast.bath.contact_psi),
              2e-12);
    /* The film points lie on the film, uniform in psi. */
    for (int j = 1; j < 2 * N; j++) {
        double psi = cast.bath.contact_psi * (1.0 - (double)j / N);
        CHECK_REL(hypot(ox[n - 1 + j], oy[n - 1 + j]), R - bc_film_thickness(&cast.film, fabs(psi)),
                  1e-15);
    }
    CHECK_STATUS(bc_cast_void_outline(&cast, 0, ox, oy, needed, &count), BC_ERR_INVALID);
    CHECK_MESSAGE("film_points");
    CHECK_STATUS(bc_cast_void_outline(&cast, N, ox, oy, needed, NULL), BC_ERR_INVALID);
    CHECK_STATUS(bc_cast_void_outline(NULL, N, ox, oy, needed, &count), BC_ERR_INVALID);
}

/* The thickness of the wall at psi, by brute force: march along the diameter line from
 * the outer wall point inwards and stop at the first point inside the void (the polygon
 * of the outline, even-odd rule). */
static int inside(const double *x, const double *y, int n, double px, double py)
{
    int in = 0;
    for (int i = 0, j = n - 1; i < n; j = i++)
        if ((y[i] > py) != (y[j] > py) && px < (x[j] - x[i]) * (py - y[i]) / (y[j] - y[i]) + x[i])
            in = !in;
    return in;
}

static void test_off_centre(void)
{
    /* A small void in a wide tube: the pool stands above the axis. */
    double R = 3.127e-3;
    CHECK_OK(make_cast(R, 0.0512e-3, 0.55 * R, R / 12.0, 256));
    CHECK(cast.bath.y_bottom > 0);
    CHECK_OK(bc_cast_profile_fill(&cast, 361));
    CHECK(cast.flags & BC_FLAG_VOID_OFF_CENTRE);
    /* Straight down, the diameter line meets the void first at its lowest point. */
    CHECK_REL(cast.h[360], R + cast.bath.y_bottom, 1e-14);
    double ps = cast.bath.contact_psi;
    CHECK_REL(bc_cast_thickness_at(&cast, ps * (1.0 + 1e-12)), bc_film_thickness(&cast.film, ps),
              1e-9);
    /* The void lies above the axis, within the polar angles |psi| < alpha < pi/2: lines
     * at alpha < psi < pi - alpha miss it (the whole diameter is wall, 2R), and there h
     * jumps, from the tangent line's R - t(alpha) to 2R. Elsewhere h is continuous: the
     * largest step between neighbouring samples is the slope times the spacing. */
    int count = 0;
    CHECK_OK(bc_cast_void_outline(&cast, 500, ox, oy, (int)(sizeof ox / sizeof ox[0]), &count));
    double alpha = 0;
    for (int k = 0; k < count; k++)
        alpha = fmax(alpha, fabs(atan2(ox[k], oy[k])));
    CHECK(alpha < 0.5 * PI);
    double jump = 0, dpsi = PI / 360;
    int full = 0;
    for (int j = 1; j < cast.n; j++) {
        double p0 = cast.psi[j - 1], p1 = cast.psi[j];
        CHECK(cast.h[j] > 0 && cast.h[j] <= 2.0 * R);
        if (p0 > alpha + dpsi && p1 < PI - alpha - dpsi) {
            CHECK_ABS(cast.h[j], 2.0 * R, 0.0);
            full++;
        } else if (p1 < alpha - dpsi || p0 > PI - alpha + dpsi) {
            jump = fmax(jump, fabs(cast.h[j] - cast.h[j - 1]));
        }
    }
    fprintf(stderr,
            "  off centre: y0 = %.3f R, psi* = %.2f deg, alpha = %.2f deg, %d lines miss, largest "
            "step elsewhere %.2e R\n",
            cast.bath.y_bottom / R, ps * 180 / PI, alpha * 180 / PI, full, jump / R);
    CHECK(full > 0);
    CHECK(jump < 0.05 * R);
    /* The definition against a march along the diameter through the outline polygon. */
    double worst = 0;
    for (int j = 0; j < cast.n; j += 12) {
        double psi = cast.psi[j], dx = sin(psi), dy = cos(psi), t = R, dt = 5e-4 * R;
        while (t > -R && !inside(ox, oy, count, t * dx, t * dy))
            t -= dt;
        worst = fmax(worst, fabs((R - t) - cast.h[j]));
    }
    fprintf(stderr, "  march along the diameter: largest difference %.2e R\n", worst / R);
    CHECK(worst < 1e-3 * R);
    /* The star-shaped case is unchanged: the ray from the axis. */
    CHECK_OK(make_cast(R, 0.1431e-3, 0.33 * R, placeholder_lc(), 256));
    CHECK(cast.bath.y_bottom < 0);
    CHECK_OK(bc_cast_profile_fill(&cast, 181));
    CHECK(!(cast.flags & BC_FLAG_VOID_OFF_CENTRE));
    CHECK_REL(cast.h[180], R + cast.bath.y_bottom, 1e-14);
}

static void test_errors(void)
{
    double R = 2.385e-3;
    CHECK_OK(make_cast(R, 0.1431e-3, 0.33 * R, placeholder_lc(), 64));
    CHECK_STATUS(bc_cast_profile_fill(&cast, 1), BC_ERR_INVALID);
    CHECK_MESSAGE("profile_points");
    CHECK_STATUS(bc_cast_profile_fill(&cast, BC_PROFILE_MAX_POINTS + 1), BC_ERR_INVALID);
    CHECK_MESSAGE("profile_points");
    CHECK_STATUS(bc_cast_profile_fill(NULL, 181), BC_ERR_INVALID);
    double h_i = cast.film.h_i;
    cast.film.h_i = -1e-4;
    CHECK_STATUS(bc_cast_profile_fill(&cast, 181), BC_ERR_INVALID);
    CHECK_MESSAGE("film.h_i");
    CHECK(isnan(bc_cast_thickness_at(&cast, 0.5)));
    cast.film.h_i = h_i;
    cast.film.tau = NAN;
    CHECK_STATUS(bc_cast_profile_fill(&cast, 181), BC_ERR_INVALID);
    CHECK_MESSAGE("film.tau");
    cast.film = bc_film_from_apex(1e3 * R, 0.1431e-3);
    cast.radius = NAN;
    CHECK_STATUS(bc_cast_profile_fill(&cast, 181), BC_ERR_INVALID);
    CHECK_MESSAGE("radius");
    cast.radius = R;
    cast.bath.n = 0;
    CHECK_STATUS(bc_cast_profile_fill(&cast, 181), BC_ERR_INVALID);
    CHECK_MESSAGE("bath.n");
    CHECK(isnan(bc_cast_thickness_at(&cast, 0.5)));
    CHECK(isnan(bc_cast_thickness_at(NULL, 0.5)));
    int count = -1;
    CHECK_STATUS(bc_cast_void_outline(&cast, 10, ox, oy, 100, &count), BC_ERR_INVALID);
    CHECK(count == 0);
}

int main(void)
{
    RUN(test_samples);
    RUN(test_continuity_at_contact);
    RUN(test_outline);
    RUN(test_off_centre);
    RUN(test_errors);
    return test_summary();
}
