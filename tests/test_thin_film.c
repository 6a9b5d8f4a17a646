/* Validation of the time-resolved drainage solver (src/cast/thin_film.c) against the closed
 * forms of the gravity model and the linear theory of the capillary one.
 *
 * Gravity only, in the scaled variables tau = a_g T (a_g = rho g h_i^2 / (3 mu0 R)) and
 * H = h/h_i from a uniform start, the flux sin(psi) H^3 is constant along the
 * characteristics dpsi/dtau = 3 sin(psi) H^2, which gives the exact solution
 *   F(psi) - F(psi0) = 3 tau sin(psi0)^(2/3),  H = (sin psi0 / sin psi)^(1/3),
 *   F(psi) = int_0^psi sin(s)^(-1/3) ds,
 * the apex law 1/H^2 = 1 + 2 tau, and, with u = sin(psi0)^(2/3) and
 * F(psi0) = (3/2)(u + u^4/8 + ...), the approach to the similarity shape
 *   h/h(0) = g(psi) [1 - F(psi)^3 (h(0)/h_i)^8 / 54 + ...]:
 * the shape forgets its start like (h(0)/h_i)^8, the apex only like (h(0)/h_i)^2. */
#include "bubblecast/cast.h"
#include "bubblecast/material.h"
#include "bubblecast/thin_film.h"

#include "test.h"

#include <gsl/gsl_sf_gamma.h>

#define PI        3.14159265358979323846
#define MAX_CELLS 1024

static const double RADIUS = 2.385e-3; /* m */
static const double FILM = 0.787e-3;   /* m, ~0.33 R */

static bc_thin_film_def base_def(int cells)
{
    bc_thin_film_def d = bc_thin_film_def_default();
    d.radius = RADIUS;
    d.h_initial = FILM;
    d.cells = cells;
    return d;
}

/* a_g [1/s]: the scaled time is tau = a_g T. */
static double gravity_rate(const bc_thin_film_def *d, double h)
{
    return d->material.density * d->gravity * h * h / (3.0 * d->material.mu0 * d->radius);
}

/* F(psi) = int_0^psi sin^(-1/3), for psi <= pi/2, from the incomplete beta function. */
static double f_int(double psi)
{
    double s = sin(psi);
    return 0.5 * gsl_sf_beta(1.0 / 3.0, 0.5) * gsl_sf_beta_inc(1.0 / 3.0, 0.5, s * s);
}

/* Exact H = h/h_i at psi <= pi/2 and scaled time tau, by bisection on the foot psi0. */
static double exact_film(double psi, double tau)
{
    double fp = f_int(psi), lo = 0.0, hi = psi;
    for (int i = 0; i < 200; i++) {
        double mid = 0.5 * (lo + hi);
        if (fp - f_int(mid) - 3.0 * tau * pow(sin(mid), 2.0 / 3.0) > 0)
            lo = mid;
        else
            hi = mid;
    }
    return cbrt(sin(0.5 * (lo + hi)) / sin(psi));
}

/* The reduced time at which the apex of a uniform start reaches ratio * h_i. */
static double reduced_for_ratio(const bc_thin_film_def *d, double ratio)
{
    return (1.0 / (ratio * ratio) - 1.0) / (2.0 * gravity_rate(d, d->h_initial));
}

/* max over cells with psi <= psi_hi of |h/h(0) - g(psi)|; *at_90 gets the signed value at
 * the last such cell. */
static double shape_deviation(const bc_thin_film *tf, double psi_hi, double *at_90)
{
    static double psi[MAX_CELLS], h[MAX_CELLS];
    int n = 0;
    bc_thin_film_state st;
    bc_thin_film_get_state(tf, &st);
    bc_thin_film_profile(tf, psi, h, MAX_CELLS, &n);
    double worst = 0.0, last = 0.0;
    for (int j = 0; j < n && psi[j] <= psi_hi; j++) {
        last = h[j] / st.apex - bc_cast_film_shape(psi[j]);
        worst = fmax(worst, fabs(last));
    }
    if (at_90)
        *at_90 = last;
    return worst;
}

/* 1. The apex against the exact law, and the order of convergence in the cells. */
static void test_apex_convergence(void)
{
    const int cells[] = {50, 100, 200, 400, 800};
    enum { NC = 5 };
    double dpsi[NC], err[NC], err_profile[NC];
    const double t_end = 650.0; /* s from mixing: h(0)/h_i ~ 0.21 */
    FILE *csv = test_validation_csv("thin_film_convergence.csv", "cells,err_apex");
    for (int k = 0; k < NC; k++) {
        bc_thin_film_def d = base_def(cells[k]);
        bc_thin_film *tf = NULL;
        CHECK_OK(bc_thin_film_create(&d, &tf));
        if (!tf)
            return;
        bc_thin_film_stats st;
        CHECK_OK(bc_thin_film_advance(tf, t_end, &st));
        CHECK(st.time == t_end && st.steps > 0 && st.rejected == 0);
        bc_thin_film_state s;
        bc_thin_film_get_state(tf, &s);
        double J = bc_material_fluidity_integral(&d.material, d.start_time, t_end);
        double exact =
            bc_cast_apex_thickness(d.radius, d.material.density, d.gravity, J, d.h_initial);
        CHECK_REL(s.reduced_time, d.material.mu0 * J, 1e-13);
        dpsi[k] = d.psi_max / cells[k];
        err[k] = fabs(s.apex / exact - 1.0);
        /* the whole profile against the characteristics, up to 90 degrees */
        static double psi[MAX_CELLS], h[MAX_CELLS];
        int n = 0;
        bc_thin_film_profile(tf, psi, h, MAX_CELLS, &n);
        double tau = gravity_rate(&d, d.h_initial) * s.reduced_time;
        err_profile[k] = 0.0;
        for (int j = 0; j < n && psi[j] <= 0.5 * PI; j++)
            err_profile[k] =
                fmax(err_profile[k], fabs(h[j] / d.h_initial - exact_film(psi[j], tau)));
        fprintf(stderr,
                "  cells %4d: apex %.10e m, exact %.10e m, rel err %.3e, profile %.3e, "
                "%ld steps\n",
                cells[k], s.apex, exact, err[k], err_profile[k], st.steps);
        if (csv)
            fprintf(csv, "%d,%.6e\n", cells[k], err[k]);
        bc_thin_film_destroy(tf);
    }
    if (csv)
        fclose(csv);
    CHECK_ORDER(dpsi, err, NC, 2.0, 0.1);
    CHECK_ORDER(dpsi, err_profile, NC, 2.0, 0.1);
    /* err ~ 0.06 dpsi^2: at 800 cells 4.4e-7 */
    CHECK(err[NC - 1] < 1e-6);
    CHECK(err_profile[NC - 1] < 2e-7);
}

/* 2. The similarity shape: the memory of the start, then the discretisation floor. */
static void test_shape_similarity(void)
{
    const double ratios[] = {0.6, 0.5, 0.4, 0.3, 0.2, 0.1, 0.06, 0.03};
    enum { NR = 8 };
    double dev[NR], at90[NR], predicted[NR];
    bc_thin_film_def d = base_def(256);
    d.viscosity = BC_THIN_FILM_CONSTANT; /* to reach h(0)/h_i = 0.03 (only the T matters) */
    bc_thin_film *tf = NULL;
    CHECK_OK(bc_thin_film_create(&d, &tf));
    if (!tf)
        return;
    FILE *mem = test_validation_csv("thin_film_shape_memory.csv",
                                    "apex_over_hi,deviation_max_0_90deg,deviation_90deg,"
                                    "memory_r8_90deg");
    double psi_last = 0.0;
    for (int k = 0; k < NR; k++) {
        CHECK_OK(bc_thin_film_advance_reduced(tf, reduced_for_ratio(&d, ratios[k]), NULL));
        bc_thin_film_state s;
        bc_thin_film_get_state(tf, &s);
        CHECK_REL(s.apex / d.h_initial, ratios[k], 2e-5);
        dev[k] = shape_deviation(tf, 0.5 * PI, &at90[k]);
        /* the last centre below 90 degrees */
        int j90 = (int)(0.5 * PI / (d.psi_max / d.cells) - 0.5);
        psi_last = bc_thin_film_cell_centre(tf, j90);
        double F = f_int(psi_last), r8 = pow(ratios[k], 8);
        predicted[k] = -bc_cast_film_shape(psi_last) * F * F * F * r8 / 54.0;
        fprintf(stderr,
                "  h(0)/h_i = %.2f: max |h/h(0) - g| = %.3e (/ r^2 = %.2e), at %.1f deg "
                "%.3e, memory law %.3e\n",
                ratios[k], dev[k], dev[k] / (ratios[k] * ratios[k]), psi_last * 180 / PI, at90[k],
                predicted[k]);
        if (mem)
            fprintf(mem, "%.4f,%.6e,%.6e,%.6e\n", ratios[k], dev[k], at90[k], predicted[k]);
    }
    if (mem)
        fclose(mem);
    /* early: the memory, (h(0)/h_i)^8 with the predicted amplitude (next order ~ u^3) */
    CHECK_REL(at90[1], predicted[1], 0.05);
    CHECK_REL(at90[2], predicted[2], 0.03);
    CHECK_ORDER(ratios, dev, 3, 8.0, 0.3);
    /* late (h(0)/h_i = 0.06, 0.03): memory ~1e-10, what is left is the scheme's error,
     * below 1e-5, and the same at both times */
    CHECK(dev[6] < 1e-5 && dev[7] < 1e-5);
    CHECK_ABS(dev[7], dev[6], 1e-3 * dev[6]);

    FILE *csv = test_validation_csv("thin_film_shape.csv", "psi_rad,h_over_apex,g_similarity");
    if (csv) {
        static double psi[MAX_CELLS], h[MAX_CELLS];
        int n = 0;
        bc_thin_film_state s;
        bc_thin_film_get_state(tf, &s);
        bc_thin_film_profile(tf, psi, h, MAX_CELLS, &n);
        fprintf(csv, "0,1,1\n");
        for (int j = 0; j < n; j++)
            fprintf(csv, "%.6f,%.9f,%.9f\n", psi[j], h[j] / s.apex, bc_cast_film_shape(psi[j]));
        fclose(csv);
    }
    bc_thin_film_destroy(tf);

    /* the late floor is second order in the cells */
    const int cells[] = {128, 256, 512};
    double dpsi[3], floor_dev[3];
    for (int k = 0; k < 3; k++) {
        bc_thin_film_def dk = base_def(cells[k]);
        dk.viscosity = BC_THIN_FILM_CONSTANT;
        CHECK_OK(bc_thin_film_create(&dk, &tf));
        if (!tf)
            return;
        CHECK_OK(bc_thin_film_advance_reduced(tf, reduced_for_ratio(&dk, 0.03), NULL));
        dpsi[k] = dk.psi_max / cells[k];
        floor_dev[k] = shape_deviation(tf, 0.5 * PI, NULL);
        bc_thin_film_destroy(tf);
    }
    CHECK_ORDER(dpsi, floor_dev, 3, 2.0, 0.1);
}

/* 3. Eq. 2 with a curing viscosity: tau_w = 300 s to 0.999 tau_c, VPS-32-like melt. */
static double eq2_run(double h_i, FILE *csv, double *eq2_out, long *steps)
{
    bc_thin_film_def d = bc_thin_film_def_default();
    CHECK_OK(bc_material_find("VPS-32", &d.material));
    d.radius = 2.4e-3;
    d.h_initial = h_i;
    d.start_time = 300.0;
    d.cells = 256;
    bc_thin_film *tf = NULL;
    CHECK_OK(bc_thin_film_create(&d, &tf));
    if (!tf)
        return NAN;
    const double tc = d.material.cure_time, t_end = 0.999 * tc;
    bc_thin_film_state s;
    bc_thin_film_get_state(tf, &s);
    CHECK(s.flags & BC_FLAG_PLACEHOLDER_MATERIAL);
    CHECK(s.flags & BC_FLAG_THICK_FILM);
    double worst = 0.0;
    *steps = 0;
    if (csv)
        fprintf(csv, "%.6e,%.9e,%.9e\n", 0.0, s.apex, h_i);
    /* 40 snapshots, evenly spaced in time from mixing */
    for (int k = 1; k <= 40; k++) {
        double t = k == 40 ? t_end : d.start_time + (t_end - d.start_time) * k / 40.0;
        bc_thin_film_stats st;
        CHECK_OK(bc_thin_film_advance(tf, t, &st));
        *steps += st.steps;
        bc_thin_film_get_state(tf, &s);
        CHECK(s.time == t);
        /* near tau_c, T(t) is flat: t(T) is conditioned like eps / (1 - t/tau_c)^n */
        CHECK_REL(bc_thin_film_time(tf, s.reduced_time), t, 1e-10);
        double J = bc_material_fluidity_integral(&d.material, d.start_time, t);
        double exact = bc_cast_apex_thickness(d.radius, d.material.density, d.gravity, J, h_i);
        worst = fmax(worst, fabs(s.apex / exact - 1.0));
        if (csv)
            fprintf(csv, "%.6e,%.9e,%.9e\n", s.reduced_time, s.apex, exact);
    }
    CHECK(worst < 1e-5);
    double eq2 = NAN;
    CHECK_OK(bc_cast_eq2(&d.material, d.radius, d.start_time, d.gravity, &eq2));
    *eq2_out = eq2;
    double apex = s.apex;
    /* on to the curing time itself: the reduced time stays finite */
    CHECK_OK(bc_thin_film_advance(tf, tc, NULL));
    bc_thin_film_get_state(tf, &s);
    CHECK(isinf(s.viscosity));
    double Jc = bc_material_fluidity_integral(&d.material, d.start_time, tc);
    CHECK_REL(s.apex, bc_cast_apex_thickness(d.radius, d.material.density, d.gravity, Jc, h_i),
              1e-5);
    bc_thin_film_destroy(tf);
    return apex;
}

static void test_eq2_curing(void)
{
    const double R = 2.4e-3;
    FILE *csv =
        test_validation_csv("thin_film_apex.csv", "reduced_time_s,apex_numeric_m,apex_exact_m");
    double eq2 = 0, eq2b = 0;
    long steps = 0, steps_b = 0;
    double apex = eq2_run(0.33 * R, csv, &eq2, &steps);
    if (csv)
        fclose(csv);
    double apex_b = eq2_run(0.95 * R, NULL, &eq2b, &steps_b);
    CHECK_REL(eq2b, eq2, 1e-15);
    /* Eq. 2 is the h_i -> infinity limit: h = h_eq2 / sqrt(1 + (h_eq2/h_i)^2) */
    double x = eq2 / (0.33 * R), xb = eq2 / (0.95 * R);
    CHECK_REL(apex, eq2 / sqrt(1.0 + x * x), 1e-5);
    CHECK_REL(apex_b, eq2 / sqrt(1.0 + xb * xb), 1e-5);
    double dev = 1.0 - apex / eq2, dev_b = 1.0 - apex_b / eq2;
    fprintf(stderr,
            "  Eq. 2: h_f = %.6e m; numeric %.6e m (h_i = 0.33 R, %ld steps, %.2f%% "
            "below), %.6e m (h_i = 0.95 R, %.3f%% below)\n",
            eq2, apex, steps, 100 * dev, apex_b, 100 * dev_b);
    CHECK(dev > 0 && dev < 0.5 * x * x * 1.001);
    CHECK(dev_b > 0 && dev_b < 0.5 * xb * xb * 1.001);
    CHECK(steps < 20000);
}

/* 4. The area changes only by the outflow through psi_max. */
static void check_mass(bool capillarity)
{
    bc_thin_film_def d = base_def(capillarity ? 128 : 256);
    d.capillarity = capillarity;
    bc_thin_film *tf = NULL;
    CHECK_OK(bc_thin_film_create(&d, &tf));
    if (!tf)
        return;
    bc_thin_film_state s0, s;
    bc_thin_film_get_state(tf, &s0);
    CHECK_ABS(s0.outflow, 0.0, 0.0);
    CHECK_REL(s0.area, d.radius * d.h_initial * d.psi_max, 1e-14);
    CHECK_OK(bc_thin_film_advance(tf, 850.0, NULL));
    bc_thin_film_get_state(tf, &s);
    fprintf(stderr,
            "  capillarity %d: area %.6e -> %.6e m^2, outflow %.6e m^2, imbalance %.2e "
            "(%ld steps)\n",
            capillarity, s0.area, s.area, s.outflow, (s.area + s.outflow) / s0.area - 1.0, s.steps);
    CHECK(s.outflow > 0.5 * s0.area); /* most of the film has left */
    CHECK_REL(s.area + s.outflow, s0.area, 1e-12);
    bc_thin_film_destroy(tf);
}

static void test_mass_conservation(void)
{
    check_mass(false);
    check_mass(true);
}

/* 5a. Capillarity: a small correction for thin films, vanishing like gamma h/(rho g R^3). */
static double apex_at(double h_i, bool capillarity, double ratio, int cells)
{
    bc_thin_film_def d = base_def(cells);
    d.h_initial = h_i;
    d.capillarity = capillarity;
    d.viscosity = BC_THIN_FILM_CONSTANT;
    bc_thin_film *tf = NULL;
    CHECK_OK(bc_thin_film_create(&d, &tf));
    if (!tf)
        return NAN;
    CHECK_OK(bc_thin_film_advance_reduced(tf, reduced_for_ratio(&d, ratio), NULL));
    bc_thin_film_state s;
    bc_thin_film_get_state(tf, &s);
    bc_thin_film_destroy(tf);
    return s.apex;
}

static void test_capillarity_small_film(void)
{
    const double fractions[] = {0.03, 0.01};
    double rel[2], S[2];
    bc_thin_film_def d = base_def(8);
    double lc2 = d.material.surface_tension / (d.material.density * d.gravity);
    for (int k = 0; k < 2; k++) {
        double h_i = fractions[k] * RADIUS;
        S[k] = lc2 / (RADIUS * RADIUS) * fractions[k]; /* capillary / gravity */
        double g = apex_at(h_i, false, 0.2, 256), c = apex_at(h_i, true, 0.2, 256);
        rel[k] = c / g - 1.0;
        fprintf(stderr,
                "  h_i = %.2f R (gamma h_i/(rho g R^3) = %.2e): apex with capillarity "
                "%+.3e relative to gravity only\n",
                fractions[k], S[k], rel[k]);
        /* the film flows towards the thicker flanks: the apex drains a little faster */
        CHECK(rel[k] < 0 && fabs(rel[k]) < 0.1 * S[k]);
    }
    CHECK_REL(rel[0] / rel[1], S[0] / S[1], 0.15);
}

/* 5b. Zero gravity: a cosine ripple relaxes at the linear rate a_c (k^4 - k^2). */
static double ripple_decay(double step_fraction, double *rate_exact, double *rate_discrete)
{
    const double k = 20.0, eps = 1.3e-3, h0 = 0.1 * RADIUS;
    enum { N = 400 };
    static double init[N], h[N];
    bc_thin_film_def d = base_def(N);
    d.gravity = 0.0;
    d.capillarity = true;
    d.viscosity = BC_THIN_FILM_CONSTANT;
    double dpsi = d.psi_max / N, href = 0.0;
    for (int j = 0; j < N; j++) {
        double a = j * dpsi, b = a + dpsi;
        init[j] = h0 * (1.0 + eps * (sin(k * b) - sin(k * a)) / (k * dpsi));
        href = fmax(href, init[j]);
    }
    d.initial_profile = init;
    double ac = d.material.surface_tension * pow(h0, 3) / (3.0 * d.material.mu0 * pow(d.radius, 4));
    double s2 = 4.0 / (dpsi * dpsi) * pow(sin(0.5 * k * dpsi), 2);
    *rate_exact = ac * (pow(k, 4) - k * k);
    *rate_discrete = ac * (s2 * s2 - s2);
    d.max_step = step_fraction / *rate_exact;
    bc_thin_film *tf = NULL;
    CHECK_OK(bc_thin_film_create(&d, &tf));
    if (!tf)
        return NAN;
    /* amplitude over three wavelengths from the apex, clear of the outlet */
    int m = (int)(3.0 * 2.0 * PI / k / dpsi);
    double a0 = 0.0, a1 = 0.0;
    for (int j = 0; j < m; j++)
        a0 += (init[j] - h0) * cos(k * (j + 0.5) * dpsi);
    CHECK_OK(bc_thin_film_advance_reduced(tf, 2.0 / *rate_exact, NULL));
    int n = 0;
    bc_thin_film_profile(tf, NULL, h, N, &n);
    for (int j = 0; j < m; j++)
        a1 += (h[j] - h0) * cos(k * (j + 0.5) * dpsi);
    bc_thin_film_destroy(tf);
    return a1 / a0;
}

static void test_capillarity_ripple(void)
{
    const double fractions[] = {0.1, 0.05, 0.025};
    double err[3], re = 0, rd = 0;
    for (int k = 0; k < 3; k++) {
        double ratio = ripple_decay(fractions[k], &re, &rd);
        err[k] = fabs(ratio / exp(-2.0 * rd / re) - 1.0);
        fprintf(stderr,
                "  ripple, step %.3f/rate: decay %.6f, linear theory %.6f (discrete "
                "operator %.6f)\n",
                fractions[k], ratio, exp(-2.0), exp(-2.0 * rd / re));
        if (k == 1) {
            CHECK_REL(ratio, exp(-2.0), 5e-3); /* (k dpsi)^2/6 of the rate, over 2 e-folds */
            CHECK(err[k] < 1e-3);
        }
    }
    CHECK_ORDER(fractions, err, 3, 2.0, 0.2); /* the IMEX step is second order */
}

/* 5c. The IMEX stepper of the full problem converges at second order in the step. */
static void test_capillarity_time_order(void)
{
    const double cfl[] = {0.4, 0.2, 0.1, 0.05};
    double apex[4];
    for (int k = 0; k < 4; k++) {
        bc_thin_film_def d = base_def(64);
        d.h_initial = 0.1 * RADIUS;
        d.capillarity = true;
        d.cfl = cfl[k];
        bc_thin_film *tf = NULL;
        CHECK_OK(bc_thin_film_create(&d, &tf));
        if (!tf)
            return;
        CHECK_OK(bc_thin_film_advance(tf, 800.0, NULL));
        bc_thin_film_state s;
        bc_thin_film_get_state(tf, &s);
        apex[k] = s.apex;
        bc_thin_film_destroy(tf);
    }
    double diff[3];
    for (int k = 0; k < 3; k++)
        diff[k] = fabs(apex[k] - apex[k + 1]) / apex[3];
    CHECK_ORDER(cfl, diff, 3, 2.0, 0.3);
}

/* Scaling R and h_i together leaves h/h_i(psi) unchanged at the same a_g T. */
static void test_unit_invariance(void)
{
    static double h1[256], h2[256];
    const double scale = 2.385;
    double tau = 7.3;
    for (int k = 0; k < 2; k++) {
        bc_thin_film_def d = base_def(256);
        if (k) {
            d.radius *= scale;
            d.h_initial *= scale;
        }
        bc_thin_film *tf = NULL;
        CHECK_OK(bc_thin_film_create(&d, &tf));
        if (!tf)
            return;
        CHECK_OK(bc_thin_film_advance_reduced(tf, tau / gravity_rate(&d, d.h_initial), NULL));
        int n = 0;
        bc_thin_film_profile(tf, NULL, k ? h2 : h1, 256, &n);
        double *h = k ? h2 : h1;
        for (int j = 0; j < n; j++)
            h[j] /= d.h_initial;
        bc_thin_film_destroy(tf);
    }
    double worst = 0.0;
    for (int j = 0; j < 256; j++)
        worst = fmax(worst, fabs(h2[j] - h1[j]));
    CHECK(worst < 1e-12);
}

/* Snapshot output and the reduced-time map. */
static void test_output(void)
{
    size_t bytes = bc_bytes_in_use();
    bc_thin_film_def d = base_def(64);
    bc_thin_film *tf = NULL;
    CHECK_OK(bc_thin_film_create(&d, &tf));
    if (!tf)
        return;
    CHECK(bc_thin_film_cells(tf) == 64);
    CHECK_OK(bc_thin_film_advance(tf, 512.5, NULL));
    double psi[64], h[64];
    int n = -1;
    CHECK_OK(bc_thin_film_profile(tf, psi, h, 10, &n));
    CHECK(n == 64);
    CHECK_OK(bc_thin_film_profile(tf, psi, h, 64, &n));
    bc_thin_film_state s;
    bc_thin_film_get_state(tf, &s);
    CHECK_REL(bc_thin_film_thickness_at(tf, 0.0), s.apex, 1e-15);
    CHECK_REL(bc_thin_film_thickness_at(tf, psi[17]), h[17], 1e-14);
    CHECK_REL(bc_thin_film_thickness_at(tf, 0.5 * (psi[30] + psi[31])), 0.5 * (h[30] + h[31]),
              1e-14);
    CHECK(isnan(bc_thin_film_thickness_at(tf, -0.1)));
    CHECK(isnan(bc_thin_film_thickness_at(tf, d.psi_max + 0.1)));
    CHECK_REL(psi[5], bc_thin_film_cell_centre(tf, 5), 1e-15);
    CHECK(s.h_min <= s.apex * 1.001 && s.h_max >= h[63] && s.h_min > 0);
    CHECK_REL(bc_thin_film_time(tf, bc_thin_film_reduced_time(tf, 612.3)), 612.3, 1e-13);
    CHECK(isnan(bc_thin_film_reduced_time(tf, 950.0)));
    CHECK(isnan(bc_thin_film_reduced_time(tf, 250.0)));
    /* mu(t) [Pa s] against the material law */
    CHECK_REL(s.viscosity, bc_material_viscosity(&d.material, 512.5), 1e-15);
    bc_thin_film_destroy(tf);
    bc_thin_film_destroy(NULL);
    CHECK(bc_bytes_in_use() == bytes);
}

/* 6. Every error path, with messages naming the field, value, unit and range. */
static void test_errors(void)
{
    static int sentinel;
    bc_thin_film *tf = (bc_thin_film *)(void *)&sentinel; /* must come back NULL */
    bc_thin_film_def d = base_def(64);
    d.radius = -2.385e-3;
    CHECK_STATUS(bc_thin_film_create(&d, &tf), BC_ERR_INVALID);
    CHECK_MESSAGE("radius = -0.002385 m");
    CHECK(tf == NULL);

    d = base_def(64);
    d.start_time = 913.0;
    CHECK_STATUS(bc_thin_film_create(&d, &tf), BC_ERR_INVALID);
    CHECK_MESSAGE("start_time = 913 s: must be in [0, 900) s");

    d = base_def(0);
    CHECK_STATUS(bc_thin_film_create(&d, &tf), BC_ERR_INVALID);
    CHECK_MESSAGE("cells = 0: must be in [8, 1000000]");

    d = base_def(64);
    d.psi_max = PI;
    CHECK_STATUS(bc_thin_film_create(&d, &tf), BC_ERR_INVALID);
    CHECK_MESSAGE("psi_max = 3.14159 rad");

    d = base_def(64);
    d.h_initial = 2.5e-3;
    CHECK_STATUS(bc_thin_film_create(&d, &tf), BC_ERR_INVALID);
    CHECK_MESSAGE("h_initial = 0.0025 m: must be in (0, 0.002385) m");

    d = base_def(64);
    d.gravity = NAN;
    CHECK_STATUS(bc_thin_film_create(&d, &tf), BC_ERR_INVALID);
    CHECK_MESSAGE("gravity = nan m/s^2");

    d = base_def(64);
    d.cfl = 0.0;
    CHECK_STATUS(bc_thin_film_create(&d, &tf), BC_ERR_INVALID);
    CHECK_MESSAGE("cfl = 0");

    d = base_def(64);
    d.material.mu0 = -7.1;
    CHECK_STATUS(bc_thin_film_create(&d, &tf), BC_ERR_INVALID);
    CHECK_MESSAGE("material.mu0 = -7.1 Pa s");

    d = base_def(64);
    d.capillarity = true;
    d.material.surface_tension = 0.0;
    CHECK_STATUS(bc_thin_film_create(&d, &tf), BC_ERR_INVALID);
    CHECK_MESSAGE("material.surface_tension = 0 N/m");

    d = base_def(64);
    d.viscosity = 7;
    CHECK_STATUS(bc_thin_film_create(&d, &tf), BC_ERR_INVALID);
    CHECK_MESSAGE("viscosity = 7");

    d = base_def(64);
    d.max_step = NAN;
    CHECK_STATUS(bc_thin_film_create(&d, &tf), BC_ERR_INVALID);
    CHECK_MESSAGE("max_step = nan s");

    d = base_def(64);
    d.capillary_iterations = 0;
    CHECK_STATUS(bc_thin_film_create(&d, &tf), BC_ERR_INVALID);
    CHECK_MESSAGE("capillary_iterations = 0");

    double profile[64];
    for (int j = 0; j < 64; j++)
        profile[j] = 0.5e-3;
    profile[17] = -1.0e-4;
    d = base_def(64);
    d.initial_profile = profile;
    CHECK_STATUS(bc_thin_film_create(&d, &tf), BC_ERR_INVALID);
    CHECK_MESSAGE("initial_profile[17] = -0.0001 m");

    CHECK_STATUS(bc_thin_film_create(NULL, &tf), BC_ERR_INVALID);
    d = base_def(64);
    CHECK_STATUS(bc_thin_film_create(&d, NULL), BC_ERR_INVALID);

    /* driver calls outside the time range */
    CHECK_OK(bc_thin_film_create(&d, &tf));
    if (!tf)
        return;
    bc_thin_film_stats st;
    CHECK_STATUS(bc_thin_film_advance(tf, 901.0, &st), BC_ERR_INVALID);
    CHECK_MESSAGE("time = 901 s: must be in [300, 900] s");
    CHECK(st.status == BC_ERR_INVALID && st.steps == 0 && st.time == 300.0);
    CHECK_OK(bc_thin_film_advance(tf, 400.0, &st));
    CHECK_STATUS(bc_thin_film_advance(tf, 350.0, &st), BC_ERR_INVALID);
    CHECK_STATUS(bc_thin_film_advance(tf, NAN, &st), BC_ERR_INVALID);
    CHECK_STATUS(bc_thin_film_advance_reduced(tf, 1e9, &st), BC_ERR_INVALID);
    CHECK_MESSAGE("reduced_time = 1e+09 s");
    CHECK_STATUS(bc_thin_film_advance(NULL, 500.0, &st), BC_ERR_INVALID);
    bc_thin_film_destroy(tf);

    /* the step limit is reported, with the statistics of the partial run */
    d.max_steps = 5;
    CHECK_OK(bc_thin_film_create(&d, &tf));
    if (!tf)
        return;
    CHECK_STATUS(bc_thin_film_advance(tf, 800.0, &st), BC_ERR_NO_CONVERGENCE);
    CHECK_MESSAGE("max_steps = 5");
    CHECK(st.steps == 5 && st.time > 300.0 && st.time < 800.0);
    bc_thin_film_destroy(tf);
}

int main(void)
{
    RUN(test_apex_convergence);
    RUN(test_shape_similarity);
    RUN(test_eq2_curing);
    RUN(test_mass_conservation);
    RUN(test_capillarity_small_film);
    RUN(test_capillarity_ripple);
    RUN(test_capillarity_time_order);
    RUN(test_unit_invariance);
    RUN(test_output);
    RUN(test_errors);
    return test_summary();
}
