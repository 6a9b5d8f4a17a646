/* The bath (src/cast/bath.c): the free surface at the bottom of the tube.
 *
 * Physics checks: Young-Laplace along the computed surface (finite-difference curvature,
 * order 2 in the step; the exact first integral cos theta = 1 - k0 z - z^2 / (2 l_c^2),
 * order 4), an independent solution of the same problem from that first integral by
 * adaptive quadrature (GSL), the limits Bo -> 0 (a circle of the void's area) and
 * Bo >> 1 (a flat pool with 2D menisci), contact and tangency on the film, the void area
 * from an independent polygon, the order of convergence in the step count, unit
 * invariance, the paper's three tubes, a sweep over Bo = 0.01..100, and every error. */
#include "test.h"

#include "bubblecast/cast.h"
#include "cast/cast_internal.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#define PI 3.14159265358979323846

/* The library's placeholder melt (material.c): rho = 1150 kg/m^3, gamma = 0.021 N/m. */
static double placeholder_lc(void) { return sqrt(0.021 / (1150.0 * 9.80665)); }

static bc_bath bath, bath2;
static bc_cast_result cast;

/* Most checks use the similarity film of apex h (a deposited film h_i = 1000 R: the memory
 * of the start is 1e-34 relative), so that they isolate the bath; test_exact_film uses the
 * film with its memory. h = 0: the bare wall. */
static bc_film similar(double R, double h) { return bc_film_from_apex(1e3 * R, h); }

static int solve(double R, double h, double lc, double area, int steps, double tol, bc_bath *b)
{
    bc_bath_def d = bc_bath_def_default();
    d.steps = steps;
    d.tolerance = tol;
    bc_film f = similar(R, h);
    return bc_cast_bath_solve(R, h > 0 ? &f : NULL, lc, area, &d, b);
}

/* Curvature of the circle through three points. */
static double menger(double x0, double y0, double x1, double y1, double x2, double y2)
{
    double ax = x1 - x0, ay = y1 - y0, bx = x2 - x1, by = y2 - y1, cx = x2 - x0, cy = y2 - y0;
    double cross = ax * by - ay * bx;
    return 2.0 * cross / sqrt((ax * ax + ay * ay) * (bx * bx + by * by) * (cx * cx + cy * cy));
}

/* Largest errors of the finite-difference curvature and of the first integral along the
 * surface, relative to the largest curvature and to 1. */
static void young_laplace_errors(const bc_bath *b, double lc, double *e_curv, double *e_first)
{
    double k0 = b->curvature_bottom, y0 = b->y_bottom, kmax = 0;
    *e_curv = 0;
    *e_first = 0;
    for (int i = 0; i < b->n; i++) {
        double z = b->y[i] - y0;
        double kappa = k0 + z / (lc * lc);
        if (kappa > kmax)
            kmax = kappa;
        double first = 1.0 - k0 * z - z * z / (2.0 * lc * lc);
        double e = fabs(cos(b->theta[i]) - first);
        if (e > *e_first)
            *e_first = e;
    }
    for (int i = 1; i + 1 < b->n; i++) {
        double km = menger(b->x[i - 1], b->y[i - 1], b->x[i], b->y[i], b->x[i + 1], b->y[i + 1]);
        double kappa = k0 + (b->y[i] - y0) / (lc * lc);
        double e = fabs(km - kappa);
        if (e > *e_curv)
            *e_curv = e;
    }
    *e_curv /= kmax;
}

static void test_young_laplace(void)
{
    double R = 2.385e-3, h = 0.1431e-3, lc = placeholder_lc(), A = PI * pow(0.67 * R, 2);
    int steps[5] = {32, 64, 128, 256, 512};
    double hs[5], ec[5], ef[5];
    for (int k = 0; k < 5; k++) {
        CHECK_OK(solve(R, h, lc, A, steps[k], 1e-13, &bath));
        young_laplace_errors(&bath, lc, &ec[k], &ef[k]);
        hs[k] = 1.0 / steps[k];
    }
    /* Three-point curvature on a uniform arc-length grid: O(ds^2). */
    CHECK_ORDER(hs, ec, 5, 2.0, 0.15);
    CHECK(ec[3] < 1e-4);
    /* The first integral of the exact equations holds to the RK4 truncation, O(ds^4). */
    CHECK_ORDER(hs, ef, 4, 4.0, 0.3);
    CHECK(ef[3] < 1e-9);
}

/* ---- Independent solution from the first integral (circular wall, h_apex = 0) --------- */

/* Units of R, b = Bo: kappa(theta) = sqrt(K0^2 + 4 b sin^2(theta/2)), x = int cos/kappa,
 * and the void area = 2 int x dy (below the contact height) + the circular segment above. */
typedef struct fi_problem {
    double K0, b;
    int which;
} fi_problem;

static gsl_integration_workspace *fi_ws;

static double fi_integrand(double t, void *par)
{
    const fi_problem *p = par;
    double s2 = sin(0.5 * t) * sin(0.5 * t), k = sqrt(p->K0 * p->K0 + 4.0 * p->b * s2);
    return p->which == 0 ? cos(t) / k : cos(t) * 4.0 * s2 / ((k + p->K0) * k);
}

static double fi_integral(double K0, double b, double th, int which)
{
    fi_problem p = {K0, b, which};
    gsl_function f = {fi_integrand, &p};
    double r = 0, e = 0, w = 10.0 * K0 / sqrt(b);
    double pts[3] = {0.0, w, th};
    if (w > 0 && w < th)
        gsl_integration_qagp(&f, pts, 3, 1e-15, 1e-13, 1000, fi_ws, &r, &e);
    else
        gsl_integration_qags(&f, 0.0, th, 1e-15, 1e-13, 1000, fi_ws, &r, &e);
    return r;
}

/* K0 of the surface tangent to the unit circle at psi (bisection in ln K0). */
static double fi_curvature(double b, double psi)
{
    double lo = -200.0, hi = 20.0;
    for (int i = 0; i < 200 && hi - lo > 1e-14; i++) {
        double m = 0.5 * (lo + hi);
        if (fi_integral(exp(m), b, PI - psi, 0) > sin(psi))
            lo = m;
        else
            hi = m;
    }
    return exp(0.5 * (lo + hi));
}

static double fi_area(double b, double psi, double *K0)
{
    double th = PI - psi;
    *K0 = fi_curvature(b, psi);
    double X = fi_integral(*K0, b, th, 0), E = fi_integral(*K0, b, th, 1);
    double sw = sin(0.5 * th), kw = sqrt(*K0 * *K0 + 4.0 * b * sw * sw);
    double Z = 4.0 * sw * sw / (kw + *K0);
    return 2.0 * (X * Z - E) + psi - sin(psi) * cos(psi);
}

static void test_first_integral_solution(void)
{
    fi_ws = gsl_integration_workspace_alloc(1000);
    gsl_set_error_handler_off();
    double bonds[3] = {0.0237, 1.37, 42.1}, R = 3.127e-3, A = 0.5113 * PI;
    for (int k = 0; k < 3; k++) {
        double b = bonds[k], lo = 1e-6, hi = PI - 1e-3, K0 = 0;
        for (int i = 0; i < 60; i++) {
            double m = 0.5 * (lo + hi);
            if (fi_area(b, m, &K0) < A)
                lo = m;
            else
                hi = m;
        }
        double psi = 0.5 * (lo + hi);
        fi_area(b, psi, &K0);
        CHECK_OK(solve(R, 0.0, R / sqrt(b), A * R * R, 1024, 1e-13, &bath));
        /* RK4 at 1024 steps: truncation below 1e-12 (test_convergence_order); the
         * quadratures and bisections: 1e-13; 1e-9 leaves room for their conditioning. */
        CHECK_REL(bath.contact_psi, psi, 1e-9);
        CHECK_REL(bath.curvature_bottom * R, K0, 1e-8);
        CHECK_REL(bath.bond, b, 1e-14);
    }
    gsl_integration_workspace_free(fi_ws);
}

/* ---- Limits ------------------------------------------------------------------------ */

/* Relative spread of the curvature along the surface and its mean radius of curvature. */
static void circle_measures(const bc_bath *b, double lc, double *spread, double *radius)
{
    double kmin = INFINITY, kmax = 0, len = 0, turn = 0;
    for (int i = 0; i < b->n; i++) {
        double k = b->curvature_bottom + (b->y[i] - b->y_bottom) / (lc * lc);
        kmin = fmin(kmin, k);
        kmax = fmax(kmax, k);
        if (i > 0)
            len += hypot(b->x[i] - b->x[i - 1], b->y[i] - b->y[i - 1]);
    }
    turn = b->theta[b->n - 1] - b->theta[0];
    *spread = (kmax - kmin) / kmin;
    *radius = len / turn;
}

static void test_small_bond(void)
{
    double R = 1.873e-3, A = 0.4487 * PI * R * R, rho = sqrt(A / PI);
    double bonds[2] = {0.01, 1e-3}, spread[2], dev[2], psi[2];
    for (int k = 0; k < 2; k++) {
        double lc = R / sqrt(bonds[k]), radius;
        CHECK_OK(solve(R, 0.0, lc, A, 256, 1e-13, &bath));
        circle_measures(&bath, lc, &spread[k], &radius);
        dev[k] = fabs(radius / rho - 1.0);
        psi[k] = bath.contact_psi;
        fprintf(stderr,
                "  Bo = %g: curvature spread %.3e, radius / sqrt(A/pi) - 1 = %.3e, "
                "psi* = %.3e rad\n",
                bonds[k], spread[k], dev[k], psi[k]);
        /* A nearly full turn: the void touches the apex only. */
        CHECK(bath.theta[bath.n - 1] > PI - 3.0 * bonds[k]);
    }
    /* Each measure is O(Bo): a tenfold smaller Bo divides it by 10 (to O(Bo^2)). */
    CHECK_REL(spread[0] / spread[1], 10.0, 0.05);
    CHECK_REL(dev[0] / dev[1], 10.0, 0.05);
    CHECK_REL(psi[0] / psi[1], 10.0, 0.05);
    CHECK(spread[0] < 0.05 && dev[0] < 0.01);
}

static void test_large_bond(void)
{
    double R = 2.741e-3, lc = R / 10.0, A = 0.4871 * PI * R * R;
    CHECK_OK(solve(R, 0.0, lc, A, 256, 1e-13, &bath));
    int n = bath.n;
    double xc = bath.x[n - 1], thw = bath.theta[n - 1];
    /* Flat over the middle: the bottom curvature is exponentially small. */
    CHECK(bath.curvature_bottom * R < 1e-2);
    double tmax = 0;
    for (int i = 0; i < n; i++)
        if (bath.x[i] < xc - 5.0 * lc)
            tmax = fmax(tmax, fabs(bath.theta[i]));
    CHECK(tmax < 0.01);
    /* The meniscus of a semi-infinite pool against a wall of tangent angle thw rises
     * 2 l_c sin(thw/2) and reaches theta from 0.05 to thw over
     * l_c [ln(tan(thw/4) / tan(0.0125)) + 2 (cos(thw/2) - cos(0.025))]; the finite pool
     * differs by O(k0 l_c), here 1e-4. */
    double rise = bath.y[n - 1] - bath.y_bottom, eps = bath.curvature_bottom * lc;
    CHECK_REL(rise, 2.0 * lc * sin(0.5 * thw), 2.0 * eps);
    int i5 = 0;
    while (bath.theta[i5] < 0.05)
        i5++;
    double x5 = bath.x[i5 - 1] + (bath.x[i5] - bath.x[i5 - 1]) * (0.05 - bath.theta[i5 - 1]) /
                                     (bath.theta[i5] - bath.theta[i5 - 1]);
    double width = lc * (log(tan(0.25 * thw) / tan(0.0125)) + 2.0 * (cos(0.5 * thw) - cos(0.025)));
    fprintf(stderr, "  Bo = 100: k0 a = %.3e, meniscus width %.4f l_c (semi-infinite %.4f)\n",
            bath.curvature_bottom * bath.wall_radius, (xc - x5) / lc, width / lc);
    CHECK_REL(xc - x5, width, 1e-3);
    CHECK(width > lc && width < 5.0 * lc);
}

/* ---- Contact, tangency, area --------------------------------------------------------- */

static double film_radius(double R, double h, double psi)
{
    return R - h * bc_cast_film_shape(psi);
}

static void test_contact_and_tangency(void)
{
    double lc = placeholder_lc();
    double Rs[3] = {1.617e-3, 2.385e-3, 3.273e-3}, hs[3] = {0.1523e-3, 0.1431e-3, 0.2417e-3};
    for (int k = 0; k < 3; k++) {
        double R = Rs[k], h = hs[k];
        CHECK_OK(solve(R, h, lc, PI * pow(0.6713 * R, 2), 256, 1e-12, &bath));
        CHECK(bath.residual <= 1e-12);
        int n = bath.n;
        double ps = bath.contact_psi, xe = bath.x[n - 1], ye = bath.y[n - 1];
        /* The end lies on the film to the solver's tolerance on the contact abscissa. */
        CHECK_REL(hypot(xe, ye), film_radius(R, h, ps), 2e-12);
        CHECK_REL(atan2(xe, ye), ps, 2e-12);
        CHECK_REL(bath.wall_radius, film_radius(R, h, ps), 1e-14);
        /* Tangent of the film surface at psi*, going up, by central differences
         * (error ~ 1e-11 with this step). */
        double d = 1e-5;
        double xa = film_radius(R, h, ps + d) * sin(ps + d),
               ya = film_radius(R, h, ps + d) * cos(ps + d);
        double xb = film_radius(R, h, ps - d) * sin(ps - d),
               yb = film_radius(R, h, ps - d) * cos(ps - d);
        double wall = atan2(yb - ya, xb - xa);
        CHECK_ABS(bath.theta[n - 1], wall, 1e-9);
        fprintf(stderr,
                "  R = %g m: film tangent %.10f rad, meniscus %.10f rad; the circle "
                "r = r_f(psi*) would give %.6f (tilt %.2e rad)\n",
                R, wall, bath.theta[n - 1], PI - ps, PI - ps - wall);
        CHECK_REL(bath.bond, pow(bath.wall_radius / lc, 2), 1e-14);
        CHECK_REL(bath.void_area, PI * pow(0.6713 * R, 2), 1e-12);
        /* The polyline is shorter than the arc by the chords' sagitta, (kappa ds)^2 / 24. */
        double len = 0;
        for (int i = 1; i < n; i++)
            len += hypot(bath.x[i] - bath.x[i - 1], bath.y[i] - bath.y[i - 1]);
        CHECK(len < bath.arc_length);
        CHECK_REL(len, bath.arc_length, 1e-5);
        CHECK_ABS(bath.x[0], 0.0, 0.0);
        CHECK_ABS(bath.theta[0], 0.0, 0.0);
        CHECK_REL(bath.y[0], bath.y_bottom, 1e-15);
    }
}

/* Shoelace area of the outline with film_points per side, plus the segments between the
 * free surface and its chords (c^2 dtheta / 12 each, both sides). */
static double outline_area(const bc_cast_result *r, int film_points, double *chords)
{
    static double x[2 * BC_BATH_MAX_POINTS + 2 * 8192], y[2 * BC_BATH_MAX_POINTS + 2 * 8192];
    int count = 0;
    if (bc_cast_void_outline(r, film_points, x, y, (int)(sizeof x / sizeof x[0]), &count))
        return NAN;
    double a = 0;
    for (int k = 0; k < count; k++) {
        int j = (k + 1) % count;
        a += x[k] * y[j] - x[j] * y[k];
    }
    const bc_bath *b = &r->bath;
    double c = 0;
    for (int i = 0; i + 1 < b->n; i++) {
        double dx = b->x[i + 1] - b->x[i], dy = b->y[i + 1] - b->y[i];
        c += (dx * dx + dy * dy) * (b->theta[i + 1] - b->theta[i]) / 12.0;
    }
    *chords = 2.0 * c;
    return 0.5 * a;
}

static void test_area_conservation(void)
{
    double R = 2.385e-3, h = 0.1431e-3, A = PI * pow(0.6613 * R, 2);
    CHECK_OK(solve(R, h, placeholder_lc(), A, 2048, 1e-13, &cast.bath));
    CHECK(cast.bath.residual <= 1e-12);
    cast.radius = R;
    cast.h_f = h;
    cast.film = similar(R, h);
    int N[5] = {16, 32, 64, 128, 256};
    double hN[5], err[5], chords = 0;
    for (int k = 0; k < 5; k++) {
        double a = outline_area(&cast, N[k], &chords) + chords;
        hN[k] = 1.0 / N[k];
        err[k] = fabs(a - A) / A;
    }
    /* Chords of the film surface: O(N^-2). */
    CHECK_ORDER(hN, err, 5, 2.0, 0.05);
    /* Richardson on that term leaves O(N^-4), the chord formula O(dtheta^2) of its own
     * 1e-6 and RK4 O(steps^-4): all below 1e-11. */
    double a1 = outline_area(&cast, 4096, &chords), a2 = outline_area(&cast, 8192, &chords);
    double richardson = (4.0 * a2 - a1) / 3.0 + chords;
    fprintf(stderr, "  void area from the outline: relative error %.2e (chords %.2e)\n",
            fabs(richardson - A) / A, chords / A);
    CHECK_REL(richardson, A, 1e-9);
}

/* The bath on the film with its memory: a film drained to 0.8 of its start (tau = 0.84),
 * whose similarity shape would hold more than the deposited liquid. Contact, tangency and
 * the area against the outline as above; and a vanishing bath (a film hardly drained,
 * the bath near the bottom, where the void area grows like (pi - psi*)^5: the
 * ill-conditioned case the solver polishes by a nested solve). */
static void test_exact_film(void)
{
    double R = 2.385e-3, lc = placeholder_lc(), hi = 0.2137 * R;
    bc_film f = bc_film_from_apex(hi, 0.8 * hi);
    double A = PI * (R - hi) * (R - hi);
    bc_bath_def d = bc_bath_def_default();
    d.steps = 2048;
    d.tolerance = 1e-13;
    CHECK_OK(bc_cast_bath_solve(R, &f, lc, A, &d, &cast.bath));
    const bc_bath *b = &cast.bath;
    int n = b->n;
    double ps = b->contact_psi, rf = R - bc_film_thickness(&f, ps);
    fprintf(stderr, "  tau = %.4f: psi* = %.4f rad, %d iterations, residual %.1e\n", f.tau, ps,
            b->iterations, b->residual);
    CHECK(ps > 0.5 * PI && ps < PI);
    CHECK_REL(hypot(b->x[n - 1], b->y[n - 1]), rf, 2e-13);
    CHECK_REL(b->wall_radius, rf, 1e-14);
    double e = 1e-5;
    double ra = R - bc_film_thickness(&f, ps + e), rb = R - bc_film_thickness(&f, ps - e);
    double wall = atan2(rb * cos(ps - e) - ra * cos(ps + e), rb * sin(ps - e) - ra * sin(ps + e));
    CHECK_ABS(b->theta[n - 1], wall, 1e-9);
    CHECK_REL(b->void_area, A, 1e-13);
    cast.radius = R;
    cast.film = f;
    double chords = 0;
    double a1 = outline_area(&cast, 4096, &chords), a2 = outline_area(&cast, 8192, &chords);
    double richardson = (4.0 * a2 - a1) / 3.0 + chords;
    fprintf(stderr, "  exact film: void area from the outline, relative error %.2e\n",
            fabs(richardson - A) / A);
    CHECK_REL(richardson, A, 1e-9);
    /* The similarity film of the same apex cannot leave the deposited area. */
    bc_film g = similar(R, 0.8 * hi);
    CHECK_STATUS(bc_cast_bath_solve(R, &g, lc, A, NULL, &bath), BC_ERR_INFEASIBLE);

    /* A film of 6.9 um drained by 0.3%: the drained liquid, 4e-11 of the void, makes a
     * bath at 179 degrees. */
    double R2 = 2.4e-3, h2 = 6.876e-6;
    bc_film v = {h2, 0.00939};
    double A2 = PI * (R2 - h2) * (R2 - h2);
    CHECK_OK(bc_cast_bath_solve(R2, &v, placeholder_lc(), A2, NULL, &bath));
    fprintf(stderr, "  vanishing bath: psi* = %.5f rad, %d iterations, residual %.1e\n",
            bath.contact_psi, bath.iterations, bath.residual);
    CHECK(bath.residual <= 1e-12);
    CHECK(bath.contact_psi > PI - 0.05);
    CHECK_REL(bath.void_area, A2, 1e-12);
}

/* ---- Convergence, invariance, sweep ---------------------------------------------------- */

static void test_convergence_order(void)
{
    double R = 2.385e-3, h = 0.1431e-3, lc = placeholder_lc(), A = PI * pow(0.67 * R, 2);
    CHECK_OK(solve(R, h, lc, A, 4096, 1e-14, &bath2));
    int steps[5] = {64, 128, 256, 512, 1024};
    double hs[5], ep[5], ey[5];
    FILE *f = test_validation_csv("bath_convergence.csv", "steps,err_psi,err_y0");
    for (int k = 0; k < 5; k++) {
        CHECK_OK(solve(R, h, lc, A, steps[k], 1e-14, &bath));
        hs[k] = 1.0 / steps[k];
        ep[k] = fabs(bath.contact_psi - bath2.contact_psi);
        ey[k] = fabs(bath.y_bottom - bath2.y_bottom) / R;
        if (f)
            fprintf(f, "%d,%.6e,%.6e\n", steps[k], ep[k], ey[k]);
    }
    if (f)
        fclose(f);
    CHECK_ORDER(hs, ep, 5, 4.0, 0.3);
    CHECK_ORDER(hs, ey, 5, 4.0, 0.3);
    /* At the default 256 steps the discretisation error is far below the model's. */
    CHECK(ep[2] < 1e-9 && ey[2] < 1e-9);
}

static void test_unit_invariance(void)
{
    double R = 2.385e-3, h = 0.1431e-3, lc = placeholder_lc(), A = PI * pow(0.67 * R, 2);
    double s = 3.7;
    CHECK_OK(solve(R, h, lc, A, 256, 1e-12, &bath));
    CHECK_OK(solve(s * R, s * h, s * lc, s * s * A, 256, 1e-12, &bath2));
    CHECK_REL(bath2.contact_psi, bath.contact_psi, 1e-12);
    CHECK_REL(bath2.curvature_bottom * s, bath.curvature_bottom, 1e-11);
    CHECK_REL(bath2.y_bottom / s, bath.y_bottom, 1e-11);
    CHECK_REL(bath2.bond, bath.bond, 1e-12);
    CHECK_REL(bath2.x[100] / s, bath.x[100], 1e-11);
}

static void write_surface(const char *name, const bc_bath *b)
{
    FILE *f = test_validation_csv(name, "x_over_a,y_over_a");
    if (!f)
        return;
    for (int i = 0; i < b->n; i++)
        fprintf(f, "%.9f,%.9f\n", b->x[i] / b->wall_radius, b->y[i] / b->wall_radius);
    fclose(f);
}

static void test_bond_sweep(void)
{
    /* The cast's geometry: h_i = 0.33 R, h_f = 0.06 R; l_c set from Bo = a^2 / l_c^2 with
     * a ~ R - 1.05 h_f, so the solved Bo is within 2% of the nominal one. */
    double R = 2.385e-3, h = 0.06 * R, A = PI * pow(0.67 * R, 2), a = R - 1.05 * h;
    FILE *f = test_validation_csv("bath_sweep.csv", "bond,psi_star_rad,k0_a,y0_over_a");
    double prev_psi = 0, prev_k = INFINITY;
    int failed = 0;
    for (int k = 0; k < 30; k++) {
        double bo = pow(10.0, -2.0 + 4.0 * k / 29.0);
        int s = solve(R, h, a / sqrt(bo), A, 256, 1e-12, &bath);
        if (s || !(bath.residual <= 1e-12)) {
            failed++;
            fprintf(stderr, "  Bo = %g: %s\n", bo, bc_last_error());
            continue;
        }
        double k0a = bath.curvature_bottom * bath.wall_radius;
        if (f)
            fprintf(f, "%.6e,%.12f,%.9e,%.9f\n", bath.bond, bath.contact_psi, k0a,
                    bath.y_bottom / bath.wall_radius);
        /* psi* grows and the bottom flattens as gravity wins. */
        CHECK(bath.contact_psi > prev_psi);
        CHECK(k0a < prev_k);
        CHECK(bath.iterations <= 6);
        prev_psi = bath.contact_psi;
        prev_k = k0a;
    }
    if (f)
        fclose(f);
    CHECK(failed == 0);
    /* Free surfaces for docs/, with the bare wall so that Bo is exact. */
    const double bonds[4] = {0.01, 1.0, 3.09, 100.0};
    const char *names[4] = {"bath_surface_bo0.01.csv", "bath_surface_bo1.csv",
                            "bath_surface_bo3.09.csv", "bath_surface_bo100.csv"};
    for (int k = 0; k < 4; k++) {
        CHECK_OK(solve(R, h, a / sqrt(bonds[k]), A, 256, 1e-12, &bath));
        write_surface(names[k], &bath);
    }
}

static void test_paper_tubes(void)
{
    /* Placeholder melt, h_i = 0.33 R, h_f = 0.15 mm: an independent nested shooting of the
     * meniscus gives psi* ~ 43, 52, 58 degrees, to the degree
     * (tests/data/bath_contact_angle.csv). */
    const double Rs[3] = {1.6e-3, 2.4e-3, 3.2e-3}, quoted[3] = {43.0, 52.0, 58.0};
    for (int k = 0; k < 3; k++) {
        CHECK_OK(
            solve(Rs[k], 0.15e-3, placeholder_lc(), PI * pow(0.67 * Rs[k], 2), 256, 1e-12, &bath));
        double deg = bath.contact_psi * 180.0 / PI;
        fprintf(stderr,
                "  R = %.1f mm: psi* = %.3f deg (Bo = %.3f, %d iterations, residual "
                "%.1e)\n",
                Rs[k] * 1e3, deg, bath.bond, bath.iterations, bath.residual);
        CHECK_ABS(deg, quoted[k], 1.0);
    }
}

/* ---- Errors ---------------------------------------------------------------------------- */

/* The bath on the similarity film of apex h (h = 0: bare wall), any definition. */
static int solve_def(double R, double h, double lc, double area, const bc_bath_def *d, bc_bath *b)
{
    bc_film f = bc_film_from_apex(1e3 * R, h);
    return bc_cast_bath_solve(R, h != 0 ? &f : NULL, lc, area, d, b);
}

static void test_errors(void)
{
    double R = 2.385e-3, h = 0.1431e-3, lc = placeholder_lc(), A = PI * pow(0.67 * R, 2);
    bc_bath_def d = bc_bath_def_default();
    CHECK_STATUS(solve_def(-R, h, lc, A, &d, &bath), BC_ERR_INVALID);
    CHECK_MESSAGE("radius");
    CHECK(bath.status == BC_ERR_INVALID && bath.n == 0 && isnan(bath.contact_psi));
    CHECK_STATUS(solve_def(NAN, h, lc, A, &d, &bath), BC_ERR_INVALID);
    CHECK_MESSAGE("radius");
    CHECK_STATUS(solve_def(R, R, lc, A, &d, &bath), BC_ERR_INVALID);
    CHECK_MESSAGE("film apex");
    bc_film bad = {-1e-4, 3.0};
    CHECK_STATUS(bc_cast_bath_solve(R, &bad, lc, A, &d, &bath), BC_ERR_INVALID);
    CHECK_MESSAGE("film.h_i = -0.0001 m");
    bad.h_i = 0.3 * R;
    bad.tau = NAN;
    CHECK_STATUS(bc_cast_bath_solve(R, &bad, lc, A, &d, &bath), BC_ERR_INVALID);
    CHECK_MESSAGE("film.tau");
    bad.tau = -1.0;
    CHECK_STATUS(bc_cast_bath_solve(R, &bad, lc, A, &d, &bath), BC_ERR_INVALID);
    CHECK_MESSAGE("film.tau");
    /* h_i = 0 is the bare wall, like NULL */
    bad.h_i = 0.0;
    bad.tau = 0.0;
    CHECK_OK(bc_cast_bath_solve(R, &bad, lc, A, &d, &bath));
    double psi_bare = bath.contact_psi;
    CHECK_OK(bc_cast_bath_solve(R, NULL, lc, A, &d, &bath));
    CHECK_ABS(bath.contact_psi, psi_bare, 0.0);
    /* An undrained film (tau = 0) leaves exactly the disc: accepted, not an error. */
    bc_film flat = {0.2 * R, 0.0};
    CHECK_STATUS(
        bc_cast_bath_solve(R, &flat, lc, PI * pow(0.8 * R, 2), &d, &bath) == BC_ERR_INVALID, 0);
    CHECK_STATUS(solve_def(R, h, 0.0, A, &d, &bath), BC_ERR_INVALID);
    CHECK_MESSAGE("capillary_length");
    CHECK_STATUS(solve_def(R, h, INFINITY, A, &d, &bath), BC_ERR_INVALID);
    CHECK_MESSAGE("capillary_length");
    CHECK_STATUS(solve_def(R, h, lc, PI * (R - h) * (R - h) * 1.0001, &d, &bath), BC_ERR_INVALID);
    CHECK_MESSAGE("void_area");
    CHECK_STATUS(solve_def(R, h, lc, -A, &d, &bath), BC_ERR_INVALID);
    CHECK_MESSAGE("void_area");
    CHECK_STATUS(solve_def(R, h, lc, A, &d, NULL), BC_ERR_INVALID);
    d.steps = 4;
    CHECK_STATUS(solve_def(R, h, lc, A, &d, &bath), BC_ERR_INVALID);
    CHECK_MESSAGE("steps");
    d.steps = BC_BATH_MAX_POINTS;
    CHECK_STATUS(solve_def(R, h, lc, A, &d, &bath), BC_ERR_INVALID);
    CHECK_MESSAGE("steps");
    d = bc_bath_def_default();
    d.tolerance = 0.0;
    CHECK_STATUS(solve_def(R, h, lc, A, &d, &bath), BC_ERR_INVALID);
    CHECK_MESSAGE("tolerance");
    d = bc_bath_def_default();
    d.max_iterations = 0;
    CHECK_STATUS(solve_def(R, h, lc, A, &d, &bath), BC_ERR_INVALID);
    CHECK_MESSAGE("max_iterations");

    /* A void below the apex disc that the thickening film still cannot leave room for. */
    CHECK_STATUS(solve_def(R, 0.2 * R, lc / 30.0, 0.6 * PI * R * R, NULL, &bath),
                 BC_ERR_INFEASIBLE);
    CHECK_MESSAGE("void_area");
    /* The bath of the largest void is left in the result. */
    CHECK(bath.status == BC_ERR_INFEASIBLE && bath.n == 257);
    CHECK(bath.void_area < 0.6 * PI * R * R && bath.void_area > 0.5 * PI * R * R);
    CHECK(bath.contact_psi > 0.5 * PI && bath.contact_psi < PI);

    /* Stopped early: the last state is still there. */
    d = bc_bath_def_default();
    d.max_iterations = 1;
    d.tolerance = 1e-15;
    CHECK_STATUS(solve_def(R, h, R / 10.0, A, &d, &bath), BC_ERR_NO_CONVERGENCE);
    CHECK_MESSAGE("did not converge");
    CHECK(bath.status == BC_ERR_NO_CONVERGENCE && bath.iterations == 1);
    CHECK(bath.n == d.steps + 1 && bath.residual > 1e-15 && bath.residual < 1e-6);
    CHECK(isfinite(bath.contact_psi) && isfinite(bath.y[bath.n - 1]));

    /* NULL definition: the defaults. */
    CHECK_OK(solve_def(R, h, lc, A, NULL, &bath));
    CHECK(bath.n == 257 && bath.status == BC_OK);
}

int main(void)
{
    RUN(test_paper_tubes);
    RUN(test_young_laplace);
    RUN(test_first_integral_solution);
    RUN(test_small_bond);
    RUN(test_large_bond);
    RUN(test_contact_and_tangency);
    RUN(test_area_conservation);
    RUN(test_exact_film);
    RUN(test_convergence_order);
    RUN(test_unit_invariance);
    RUN(test_bond_sweep);
    RUN(test_errors);
    return test_summary();
}
