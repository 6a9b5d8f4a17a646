/* The matched profile h(psi) and the void outline (src/cast/profile.c), on casts set up by
 * hand from a solved bath (no dependence on bc_cast_run). */
#include "test.h"

#include "bubblecast/cast.h"
#include "cast/cast_internal.h"

#define PI 3.14159265358979323846

static bc_cast_result cast;
static double ox[2 * BC_BATH_MAX_POINTS + 4096], oy[2 * BC_BATH_MAX_POINTS + 4096];

/* Placeholder melt of PHYSICS.md: l_c = sqrt(gamma / (rho g)). */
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
    return bc_cast_bath_solve(R, h_f, lc, PI * (R - h_i) * (R - h_i), &d, &cast.bath);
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
    /* g(0) = 1: the apex is the drained film itself. */
    CHECK_REL(cast.h[0], h_f, 1e-15);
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
    CHECK_REL(bc_cast_thickness_at(&cast, p2), h_f * bc_cast_film_shape(p2), 1e-15);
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
    CHECK_REL(hypot(ox[n - 1], oy[n - 1]), R - h_f * bc_cast_film_shape(cast.bath.contact_psi),
              2e-12);
    CHECK_STATUS(bc_cast_void_outline(&cast, 0, ox, oy, needed, &count), BC_ERR_INVALID);
    CHECK_MESSAGE("film_points");
    CHECK_STATUS(bc_cast_void_outline(&cast, N, ox, oy, needed, NULL), BC_ERR_INVALID);
    CHECK_STATUS(bc_cast_void_outline(NULL, N, ox, oy, needed, &count), BC_ERR_INVALID);
}

static void test_off_centre(void)
{
    /* A small void in a wide tube: the pool stands above the axis. */
    double R = 3.127e-3;
    CHECK_OK(make_cast(R, 0.0512e-3, 0.55 * R, R / 12.0, 256));
    CHECK(cast.bath.y_bottom > 0);
    CHECK_OK(bc_cast_profile_fill(&cast, 361));
    CHECK(cast.flags & BC_FLAG_VOID_OFF_CENTRE);
    /* Rays below the void see the full wall; the ones that cross the free surface see the
     * outer intersection, so h stays continuous at psi*. */
    CHECK_ABS(cast.h[360], R, 0.0);
    double ps = cast.bath.contact_psi;
    CHECK_REL(bc_cast_thickness_at(&cast, ps * (1.0 + 1e-12)), cast.h_f * bc_cast_film_shape(ps),
              1e-9);
    /* The rays that miss are exactly those beyond the largest polar angle of the free
     * surface's points (to one polyline segment). */
    double top = 0;
    for (int i = 0; i < cast.bath.n; i++)
        top = fmax(top, atan2(cast.bath.x[i], cast.bath.y[i]));
    int full = 0;
    for (int j = 0; j < cast.n; j++) {
        CHECK(cast.h[j] > 0 && cast.h[j] <= R);
        if (cast.h[j] == R) {
            full++;
            CHECK(cast.psi[j] > top - 1e-3);
        } else {
            CHECK(cast.psi[j] < top + 1e-3);
        }
    }
    fprintf(stderr,
            "  off centre: y0 = %.3f R, psi* = %.2f deg, rays beyond %.2f deg miss "
            "(%d of %d)\n",
            cast.bath.y_bottom / R, ps * 180 / PI, top * 180 / PI, full, cast.n);
    CHECK(full > 0);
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
    cast.h_f = -1e-4;
    CHECK_STATUS(bc_cast_profile_fill(&cast, 181), BC_ERR_INVALID);
    CHECK_MESSAGE("h_f");
    CHECK(isnan(bc_cast_thickness_at(&cast, 0.5)));
    cast.h_f = 0.1431e-3;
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
