/* Drainage (Eq. 2): the closed form against the general form integrated numerically for
 * several viscosity laws, the memory of the start, the inverse, and the similarity shape
 * g(psi) against an independent integration of its ODE. */
#include "bubblecast/cast.h"
#include "bubblecast/material.h"
#include "test.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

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

/* g(psi) of PHYSICS.md: 1.004, 1.017, 1.040, 1.074, 1.121, 1.184 at 15..90 degrees. */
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

int main(void)
{
    RUN(test_eq2_against_general_form);
    RUN(test_general_form_exponential_law);
    RUN(test_waiting_time_scaling);
    RUN(test_memory_of_start);
    RUN(test_wait_for_thickness);
    RUN(test_film_shape_values);
    RUN(test_film_shape_ode);
    RUN(test_film_shape_residual_order);
    RUN(test_invalid);
    return test_summary();
}
