/* Drainage (Eq. 2): the closed form against the general form integrated numerically for
 * several viscosity laws, the memory of the start, the inverse, the similarity shape g(psi)
 * against an independent integration of its ODE, and the exact drained film (characteristics)
 * against the incomplete beta function, quadrature, its similarity limit and the
 * finite-volume solution of the thin-film equation. */
#include "bubblecast/cast.h"
#include "bubblecast/material.h"
#include "bubblecast/thin_film.h"
#include "test.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_sf_gamma.h>

static bc_material material(double n)
{
    bc_material m = bc_material_default();
    snprintf(m.name, sizeof m.name, "test");
    m.shear_modulus = 1.72e5;
    m.density = 1137.5;
    m.surface_tension = 0.0213;
    m.mu0 = 7.385;
    m.cure_time = 913.0;
    m.exponent = n;
    return m;
}

static double power_law(double t, void *p) { return bc_material_viscosity(p, t); }

typedef struct exp_law {
    double mu0, tau;
} exp_law;
static double exponential_law(double t, void *p)
{
    const exp_law *e = p;
    return e->mu0 * exp(t / e->tau);
}

/* Eq. 2 = sqrt(3R / (2 rho g J)) with J integrated numerically, for n = 1, 2, 3.7. */
static void test_eq2_against_general_form(void)
{
    double ns[] = {1.0, 2.0, 3.7};
    for (int k = 0; k < 3; k++) {
        bc_material m = material(ns[k]);
        for (double tw = 0; tw < 900; tw += 137.3) {
            double h2 = 0, j = 0;
            CHECK_OK(bc_cast_eq2(&m, 2.385e-3, tw, BC_GRAVITY, &h2));
            CHECK_OK(bc_cast_fluidity_integral(power_law, &m, tw, m.cure_time, &j));
            CHECK_REL(j, bc_material_fluidity_integral(&m, tw, m.cure_time), 1e-10);
            CHECK_REL(bc_cast_drained_thickness(2.385e-3, m.density, BC_GRAVITY, j), h2, 1e-10);
        }
    }
}

/* Another law, mu = mu0 exp(t / tau): J = (tau / mu0)(exp(-t0/tau) - exp(-t1/tau)). */
static void test_general_form_exponential_law(void)
{
    exp_law e = {3.3, 211.0};
    double j = 0, t0 = 120.0, t1 = 2000.0;
    CHECK_OK(bc_cast_fluidity_integral(exponential_law, &e, t0, t1, &j));
    CHECK_REL(j, e.tau / e.mu0 * (exp(-t0 / e.tau) - exp(-t1 / e.tau)), 1e-11);
}

/* h_f ~ (tau_c / (tau_c - tau_w))^((n+1)/2) (paper, main text). */
static void test_waiting_time_scaling(void)
{
    bc_material m = material(2.0);
    double h0, h1;
    CHECK_OK(bc_cast_eq2(&m, 1.6e-3, 0.0, BC_GRAVITY, &h0));
    CHECK_OK(bc_cast_eq2(&m, 1.6e-3, 600.0, BC_GRAVITY, &h1));
    CHECK_REL(h1 / h0, pow(913.0 / (913.0 - 600.0), 1.5), 1e-13);
}

/* 1/h^2 = 1/h_i^2 + 2 rho g J / (3R): Eq. 2 as h_i -> inf, h_i as J -> 0. */
static void test_memory_of_start(void)
{
    double R = 2.4e-3, rho = 1150, j = 1.7e-2;
    double eq2 = bc_cast_drained_thickness(R, rho, BC_GRAVITY, j);
    for (double hi = 1e-3; hi < 1e3; hi *= 10) {
        double h = bc_cast_apex_thickness(R, rho, BC_GRAVITY, j, hi);
        CHECK_REL(h, eq2 / sqrt(1 + eq2 * eq2 / (hi * hi)), 1e-14);
        CHECK(h < eq2 && h < hi);
    }
    CHECK_REL(bc_cast_apex_thickness(R, rho, BC_GRAVITY, 0.0, 7.9e-4), 7.9e-4, 1e-15);
}

static void test_wait_for_thickness(void)
{
    bc_material m = material(2.0);
    double R = 2.4e-3, hi = 0.79e-3;
    for (double tw = 13.0; tw < 900; tw += 111.0) {
        double j = bc_material_fluidity_integral(&m, tw, m.cure_time), back = -1;
        double hf = bc_cast_apex_thickness(R, m.density, BC_GRAVITY, j, hi);
        CHECK_OK(bc_cast_wait_for_thickness(&m, R, BC_GRAVITY, hf, hi, &back));
        CHECK_REL(back, tw, 1e-9);
        double eq2 = 0;
        CHECK_OK(bc_cast_eq2(&m, R, tw, BC_GRAVITY, &eq2));
        CHECK_OK(bc_cast_wait_for_thickness(&m, R, BC_GRAVITY, eq2, INFINITY, &back));
        CHECK_REL(back, tw, 1e-9);
    }
    double tw;
    CHECK_STATUS(bc_cast_wait_for_thickness(&m, R, BC_GRAVITY, 1e-3, hi, &tw), BC_ERR_INFEASIBLE);
    CHECK_MESSAGE("thinner than the deposited film");
    CHECK_STATUS(bc_cast_wait_for_thickness(&m, R, BC_GRAVITY, 1e-6, hi, &tw), BC_ERR_INFEASIBLE);
    CHECK_MESSAGE("thinnest film");
    CHECK_STATUS(bc_cast_eq2(&m, R, 913.0, BC_GRAVITY, &tw), BC_ERR_INVALID);
    CHECK_MESSAGE("wait_time = 913 s: must be in [0, 913) s");
}

/* g(psi)^2 = (2/3) sin(psi)^(-2/3) int_0^psi sin(s)^(-1/3) ds (the similarity film,
 * docs/models/cast.md): 1.004, 1.017, 1.040, 1.074, 1.121, 1.184 at 15..90 degrees, by
 * midpoint quadrature of the integral after s = u^(3/2) (200000 points, numpy). */
static void test_film_shape_values(void)
{
    double ref[] = {1.004, 1.017, 1.040, 1.074, 1.121, 1.184};
    for (int k = 0; k < 6; k++)
        CHECK_ABS(bc_cast_film_shape((k + 1) * 15.0 * BC_PI_TEST / 180.0), ref[k], 6e-4);
    /* g = 1 + psi^2/16 + O(psi^4): the remainder divided by psi^4 stays bounded. */
    for (double p = 0.2; p > 1e-3; p /= 2)
        CHECK(fabs(bc_cast_film_shape(p) - 1 - p * p / 16) < 0.01 * p * p * p * p);
    CHECK(isnan(bc_cast_film_shape(-0.1)));
    CHECK(isnan(bc_cast_film_shape(BC_PI_TEST)));
}

/* Independent check: integrate w' = (w / sin psi)^(1/3), w = g^3 sin psi, from a series
 * start, with GSL's adaptive Runge-Kutta-Prince-Dormand (8,9) at tight tolerance. */
static int shape_rhs(double psi, const double y[], double f[], void *p)
{
    (void)p;
    f[0] = cbrt(y[0] / sin(psi));
    return GSL_SUCCESS;
}

static void test_film_shape_ode(void)
{
    gsl_odeiv2_system sys = {shape_rhs, NULL, 1, NULL};
    gsl_odeiv2_driver *d =
        gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-6, 1e-14, 1e-14);
    double psi0 = 1e-3, psi = psi0;
    double g0 = 1 + psi0 * psi0 / 16;
    double y[1] = {g0 * g0 * g0 * sin(psi0)};
    FILE *csv = test_validation_csv("film_shape.csv", "psi_rad,g_closed_form,g_ode");
    double worst = 0;
    for (int k = 1; k <= 170; k++) {
        double target = k * BC_PI_TEST / 180.0;
        if (target <= psi0)
            continue;
        CHECK(gsl_odeiv2_driver_apply(d, &psi, target, y) == GSL_SUCCESS);
        double g_ode = cbrt(y[0] / sin(target)), g = bc_cast_film_shape(target);
        double err = fabs(g_ode - g) / g;
        if (err > worst)
            worst = err;
        if (csv)
            fprintf(csv, "%.8g,%.12g,%.12g\n", target, g, g_ode);
    }
    if (csv)
        fclose(csv);
    gsl_odeiv2_driver_free(d);
    fprintf(stderr, "  closed-form g vs ODE, 1..170 deg: worst relative difference %.2e\n", worst);
    /* The series start carries an O(psi0^4) error: 1e-12 relative. */
    CHECK(worst < 1e-9);
}

/* The ODE (sin psi g^3)' = g checked on the closed form by central differences: the
 * residual falls at the difference's order, 2. */
static void test_film_shape_residual_order(void)
{
    double hs[5], errs[5], psi = 0.9137;
    for (int k = 0; k < 5; k++) {
        double h = 0.02 / pow(2, k);
        double wp = pow(bc_cast_film_shape(psi + h), 3) * sin(psi + h);
        double wm = pow(bc_cast_film_shape(psi - h), 3) * sin(psi - h);
        hs[k] = h;
        errs[k] = fabs((wp - wm) / (2 * h) - bc_cast_film_shape(psi));
    }
    CHECK_ORDER(hs, errs, 5, 2.0, 0.1);
}

/* ---- The exact film ------------------------------------------------------------------ */

/* F(psi) = int_0^psi sin^(-1/3) from GSL's incomplete beta function (independent of the
 * series in drainage.c). */
static double beta_f(double psi)
{
    double s = sin(psi), c = cos(psi), b = gsl_sf_beta(1.0 / 3.0, 0.5);
    if (fabs(c) < s) {
        /* near pi/2 in cos^2 (sin^2 near 1 would lose digits): int_psi^(pi/2) sin^(-1/3) =
         * (1/2) B(cos^2 psi; 1/2, 1/3) */
        double side = 0.5 * b * gsl_sf_beta_inc(0.5, 1.0 / 3.0, c * c);
        return psi <= 0.5 * BC_PI_TEST ? 0.5 * b - side : 0.5 * b + side;
    }
    double part = 0.5 * b * gsl_sf_beta_inc(1.0 / 3.0, 0.5, s * s);
    return psi <= 0.5 * BC_PI_TEST ? part : b - part;
}

/* g(psi) from the series against g from the incomplete beta function, 0..179 degrees. */
static void test_film_shape_beta(void)
{
    double worst = 0;
    for (int k = 1; k < 1790; k++) {
        double psi = k * BC_PI_TEST / 1800.0, s = sin(psi);
        double g = sqrt((2.0 / 3.0) * beta_f(psi) / pow(s, 2.0 / 3.0));
        worst = fmax(worst, fabs(bc_cast_film_shape(psi) / g - 1.0));
    }
    fprintf(stderr, "  g(psi) series vs incomplete beta: worst relative difference %.1e\n", worst);
    /* GSL's beta_inc is good to a few 1e-15 */
    CHECK(worst < 1e-14);
    CHECK_ABS(bc_cast_film_shape(0.0), 1.0, 0.0);
}

/* The foot psi0 of the characteristic through psi, from the closed forms: sin(psi0) from
 * h, psi0 from the integral (or from asin where the integral is mostly the (2/3) tau
 * sin(psi0) term). They must satisfy F(psi) - F(psi0) = tau sin(psi0)^(2/3). */
static void test_exact_film_root(void)
{
    const double taus[] = {1e-7, 0.0567, 0.31, 1.2, 1.5, 1.73, 2.7, 37.4, 684.0, 3e4};
    double worst = 0, worst_sin = 0;
    for (int k = 0; k < 10; k++) {
        bc_film f = {0.7213e-3, taus[k]};
        for (int j = 1; j < 60; j++) {
            double psi = j * BC_PI_TEST / 60.0;
            double h = bc_film_thickness(&f, psi), I = bc_film_integral(&f, psi);
            double s0 = pow(h / f.h_i, 3) * sin(psi);
            /* from the integral where that does not cancel (psi0 may pass pi/2 there) */
            double m = (2.0 / 3.0) * f.tau * s0;
            double psi0 = m < 0.5 * I / f.h_i ? I / f.h_i - m : asin(s0);
            double res = beta_f(psi) - beta_f(psi0) - f.tau * pow(s0, 2.0 / 3.0);
            worst = fmax(worst, fabs(res) / beta_f(psi));
            worst_sin = fmax(worst_sin, fabs(sin(psi0) - s0));
            CHECK(psi0 >= 0 && psi0 <= psi + 1e-15);
        }
    }
    fprintf(stderr, "  characteristic equation: worst residual %.1e, |sin psi0 - s0| %.1e\n", worst,
            worst_sin);
    CHECK(worst < 1e-13);
    CHECK(worst_sin < 1e-13);
}

static double film_h(double psi, void *p) { return bc_film_thickness(p, psi); }

/* The apex and the integral closed forms against quadrature; the slope against central
 * differences, which converge at order 2. */
static void test_exact_film_closed_forms(void)
{
    gsl_set_error_handler_off();
    gsl_integration_workspace *w = gsl_integration_workspace_alloc(1000);
    const double taus[] = {0.0567, 0.84, 1.5, 2.7, 37.4};
    for (int k = 0; k < 5; k++) {
        bc_film f = {0.6131e-3, taus[k]};
        double apex = f.h_i / sqrt(1.0 + 2.0 * f.tau / 3.0);
        CHECK_REL(bc_film_apex(&f), apex, 1e-15);
        CHECK_REL(bc_film_thickness(&f, 1e-9), apex, 1e-15);
        CHECK_REL(bc_film_thickness(&f, 0.0), apex, 1e-15);
        /* the memory formula of the apex, with tau = rho g h_i^2 J / R */
        double R = 2.385e-3, rho = 1150.0, J = f.tau * R / (rho * BC_GRAVITY * f.h_i * f.h_i);
        CHECK_REL(bc_cast_apex_thickness(R, rho, BC_GRAVITY, J, f.h_i), apex, 1e-14);
        gsl_function fn = {film_h, &f};
        for (double psi = 0.3; psi < 3.1; psi += 0.7) {
            double q = 0, err = 0;
            gsl_integration_qag(&fn, 0.0, psi, 0.0, 1e-13, 1000, GSL_INTEG_GAUSS61, w, &q, &err);
            CHECK_REL(bc_film_integral(&f, psi), q, 1e-13);
        }
        double hs[5], errs[5], psi = 1.1173;
        for (int j = 0; j < 5; j++) {
            double d = 0.02 / pow(2.0, j);
            double fd = (bc_film_thickness(&f, psi + d) - bc_film_thickness(&f, psi - d)) / (2 * d);
            hs[j] = d;
            errs[j] = fabs(fd - bc_film_slope(&f, psi));
        }
        CHECK_ORDER(hs, errs, 5, 2.0, 0.1);
        /* near the apex, h = h_apex (1 + (1 - r^8) psi^2 / 16 + O(psi^4)) */
        double r8 = pow(apex / f.h_i, 8), p = 1e-3;
        CHECK_REL(bc_film_slope(&f, p), apex * (1.0 - r8) * p / 8.0, 1e-5);
        CHECK_REL(bc_film_thickness(&f, p) / apex - 1.0, (1.0 - r8) * p * p / 16.0, 1e-5);
    }
    gsl_integration_workspace_free(w);
    /* a bare wall, an undrained film, invalid input */
    bc_film bare = {0.0, 0.0}, flat = {3.1e-4, 0.0}, bad = {-1.0, 1.0};
    CHECK_ABS(bc_film_thickness(&bare, 1.0), 0.0, 0.0);
    CHECK_ABS(bc_film_thickness(&flat, 2.0), 3.1e-4, 0.0);
    CHECK_ABS(bc_film_slope(&flat, 2.0), 0.0, 0.0);
    CHECK_REL(bc_film_integral(&flat, 2.0), 6.2e-4, 1e-15);
    CHECK(isnan(bc_film_thickness(&bad, 1.0)) && isnan(bc_film_apex(&bad)));
    CHECK(isnan(bc_film_thickness(&flat, -0.1)) && isnan(bc_film_thickness(&flat, BC_PI_TEST)));
    CHECK(isnan(bc_film_slope(NULL, 1.0)) && isnan(bc_film_integral(NULL, 1.0)));
}

/* h / (h_apex g) - 1 = -F(psi)^3 (h_apex/h_i)^8 / 54 + ...: the memory of the start. */
static void test_exact_film_similarity_limit(void)
{
    const double ratios[] = {0.3, 0.2, 0.14, 0.1};
    double dev[4], psi = 0.5 * BC_PI_TEST, F = beta_f(psi);
    FILE *csv = test_validation_csv("film_memory.csv", "apex_over_hi,deviation_90deg,law_90deg");
    for (int k = 0; k < 4; k++) {
        double r = ratios[k];
        bc_film f = bc_film_from_apex(1.0e-3, r * 1.0e-3);
        double d = bc_film_thickness(&f, psi) / (bc_film_apex(&f) * bc_cast_film_shape(psi)) - 1.0;
        double law = -F * F * F * pow(r, 8) / 54.0;
        dev[k] = fabs(d);
        fprintf(stderr, "  h_apex/h_i = %.2f: deviation at 90 deg %.4e, law %.4e\n", r, d, law);
        if (csv)
            fprintf(csv, "%.3f,%.6e,%.6e\n", r, d, law);
        /* the next term is smaller by r^6 F^3 (3/16 u^-3 relative, u = tau + 3/2) */
        CHECK_REL(d, law, 30.0 * pow(r, 6));
    }
    if (csv)
        fclose(csv);
    CHECK_ORDER(ratios, dev, 4, 8.0, 0.05);
    /* beyond TAU_SIMILAR the similarity form is used: the switch is below rounding */
    bc_film a = {1.0e-3, 19999.0}, b = {1.0e-3, 20001.0};
    double ga = bc_film_thickness(&a, psi) / (bc_film_apex(&a) * bc_cast_film_shape(psi));
    double gb = bc_film_thickness(&b, psi) / (bc_film_apex(&b) * bc_cast_film_shape(psi));
    CHECK_ABS(ga, 1.0, 4e-16);
    CHECK_ABS(gb, 1.0, 4e-16);
}

/* The exact film against the finite-volume solution of the same equation
 * (src/cast/thin_film.c, gravity only, constant viscosity) at h_apex/h_i = 0.6 and 0.8,
 * where the memory of the start is large: the difference is the scheme's error, order 2 in
 * the cell size (cell averages against point values, also O(dpsi^2)). */
static void test_exact_film_pde(void)
{
    const double ratios[] = {0.6, 0.8};
    const int cells[] = {100, 200, 400};
    FILE *csv = test_validation_csv("film_exact_vs_pde.csv", "apex_over_hi,cells,max_err_over_hi");
    for (int k = 0; k < 2; k++) {
        double dpsi[3], err[3];
        for (int c = 0; c < 3; c++) {
            bc_thin_film_def d = bc_thin_film_def_default();
            d.radius = 2.385e-3;
            d.h_initial = 0.787e-3;
            d.cells = cells[c];
            d.viscosity = BC_THIN_FILM_CONSTANT;
            bc_thin_film *tf = NULL;
            CHECK_OK(bc_thin_film_create(&d, &tf));
            if (!tf)
                return;
            /* apex law: 1/h^2 - 1/h_i^2 = 2 rho g T / (3 mu0 R) */
            double a = d.material.density * d.gravity / (d.material.mu0 * d.radius);
            double r = ratios[k], T = 1.5 * (1.0 / (r * r) - 1.0) / (a * d.h_initial * d.h_initial);
            CHECK_OK(bc_thin_film_advance_reduced(tf, T, NULL));
            bc_film f = {d.h_initial, a * d.h_initial * d.h_initial * T};
            static double psi[1024], h[1024];
            int n = 0;
            bc_thin_film_profile(tf, psi, h, 1024, &n);
            double e = 0;
            for (int j = 0; j < n && psi[j] <= 0.5 * BC_PI_TEST; j++)
                e = fmax(e, fabs(h[j] - bc_film_thickness(&f, psi[j])) / d.h_initial);
            dpsi[c] = d.psi_max / cells[c];
            err[c] = e;
            fprintf(stderr, "  h_apex/h_i = %.1f, %d cells: max |h_pde - h_exact| / h_i = %.2e\n",
                    r, cells[c], e);
            if (csv)
                fprintf(csv, "%.1f,%d,%.6e\n", r, cells[c], e);
            bc_thin_film_destroy(tf);
        }
        CHECK_ORDER(dpsi, err, 3, 2.0, 0.2);
        CHECK(err[2] < 1e-4);
    }
    if (csv)
        fclose(csv);
}

static void test_invalid(void)
{
    bc_material m = material(2.0);
    double h;
    m.exponent = -1;
    CHECK_STATUS(bc_cast_eq2(&m, 2.4e-3, 100, BC_GRAVITY, &h), BC_ERR_INVALID);
    CHECK_MESSAGE("material.exponent");
    m = material(2.0);
    m.mu0 = NAN;
    CHECK_STATUS(bc_cast_eq2(&m, 2.4e-3, 100, BC_GRAVITY, &h), BC_ERR_INVALID);
    CHECK_MESSAGE("material.mu0 = nan Pa s");
    CHECK_STATUS(bc_cast_fluidity_integral(power_law, &m, 10, 5, &h), BC_ERR_INVALID);
}

/* Eq. 2 at the ends of the material's ranges: a curing time of 1e7 s and n = 20 (pow(tau_c,
 * n) alone is 1e140), finite where the film is; one ulp before the cure the film is not
 * finite, which is refused rather than returned as inf. */
static void test_eq2_extremes(void)
{
    bc_material m;
    CHECK_OK(bc_material_find("VPS-32", &m));
    m.cure_time = 1e7, m.exponent = 20;
    double h, tw = 0.5e7;
    CHECK_OK(bc_cast_eq2(&m, 2.385e-3, tw, BC_GRAVITY, &h));
    /* h^2 = 3 mu0 R (n + 1) tc^n / (2 rho g (tc - t)^(n+1)) */
    double ref =
        sqrt(3 * m.mu0 * 2.385e-3 * 21 * pow(2.0, 20) / (2 * m.density * BC_GRAVITY * 0.5e7));
    CHECK_REL(h, ref, 1e-13);
    CHECK_STATUS(bc_cast_eq2(&m, 2.385e-3, nextafter(1e7, 0), BC_GRAVITY, &h), BC_ERR_INVALID);
    CHECK_MESSAGE("the drained film of Eq. 2 is not finite");
    CHECK_STATUS(bc_cast_eq2(&m, 1e300, tw, BC_GRAVITY, &h), BC_ERR_INVALID);
    CHECK_MESSAGE("radius = 1e+300 m: must be in [1e-05, 0.1] m");
}

int main(void)
{
    RUN(test_eq2_against_general_form);
    RUN(test_eq2_extremes);
    RUN(test_general_form_exponential_law);
    RUN(test_waiting_time_scaling);
    RUN(test_memory_of_start);
    RUN(test_wait_for_thickness);
    RUN(test_film_shape_values);
    RUN(test_film_shape_ode);
    RUN(test_film_shape_residual_order);
    RUN(test_film_shape_beta);
    RUN(test_exact_film_root);
    RUN(test_exact_film_closed_forms);
    RUN(test_exact_film_similarity_limit);
    RUN(test_exact_film_pde);
    RUN(test_invalid);
    return test_summary();
}
