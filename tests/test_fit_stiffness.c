/* The bending stiffness from a bench test (exp_calibrate.h: bc_exp_fit_stiffness_*), validated:
 *   sag   against the linear beam d = w L^4 / (8 B) at small sag (the difference of order
 *         (d/L)^2), against an independent computation of the heavy elastica at large sag
 *         (shooting on B phi'' = -w (L - s) cos phi, phi(0) = 0, phi'(L) = 0, with GSL's
 *         rk8pd at 1e-13), and B recovered from the engine's own drop at a known B (round
 *         trip, 1e-6); the delta method's B_se against the linear beam's B sigma_d / d;
 *   hang  B recovered from the contraction the rod experiment (bc_exp_rod_run, "hang",
 *         planar) computes at a known B; a contraction outside what kappa_n allows refused;
 *   block B recovered from the rod experiment's blocking forces ("block", Fig. 3c of Jones
 *         et al., Nature 599, 229, 2021) with and without gravity; forces doubled give B
 *         doubled (linear in B without gravity); the linear beam's F = 3 B kappa_n / (2 L)
 *         at small kappa_n L;
 * bad input named; the JSON. */
#include "bubblecast/bubblecast.h"

#include "test.h"

#include <cjson/cJSON.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <string.h>

/* ---- the heavy elastica by shooting (independent of the rod engine) ---- */

typedef struct {
    double q;
} heavy; /* q = w / B [1/m^3] */

static int heavy_rhs(double s, const double y[], double f[], void *p)
{
    /* y = (phi, phi', x, drop); L = 1 (the shooting is scaled to the unit length) */
    double q = ((const heavy *)p)->q;
    f[0] = y[1];
    f[1] = -q * (1 - s) * cos(y[0]);
    f[2] = cos(y[0]);
    f[3] = sin(y[0]);
    return GSL_SUCCESS;
}

/* phi'(1) for a start slope a; the drop and x of the tip. */
static double shoot(double q, double a, double *drop, double *x)
{
    heavy h = {q};
    gsl_odeiv2_system sys = {heavy_rhs, NULL, 4, &h};
    gsl_odeiv2_driver *d =
        gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-4, 1e-13, 0);
    double y[4] = {0, a, 0, 0}, s = 0;
    gsl_odeiv2_driver_apply(d, &s, 1.0, y);
    gsl_odeiv2_driver_free(d);
    *drop = y[3];
    *x = y[2];
    return y[1];
}

/* The tip drop / L of the heavy cantilever with w L^3 / B = q, by bisection on phi'(0). */
static double elastica_drop(double q, double *x)
{
    double lo = 0, hi = q / 2 * 1.0000001, drop = 0; /* the linear slope q/2 is an upper bound */
    for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; i++) {
        double mid = 0.5 * (lo + hi);
        if (shoot(q, mid, &drop, x) > 0)
            hi = mid;
        else
            lo = mid;
    }
    shoot(q, 0.5 * (lo + hi), &drop, x);
    return drop;
}

static bc_exp_fit_stiffness_def sag_def(double L, double w, double d, int N)
{
    bc_exp_fit_stiffness_def def;
    bc_exp_fit_stiffness_def_init(&def);
    def.test = BC_FIT_STIFFNESS_SAG;
    def.length = L;
    def.weight_per_length = w;
    def.deflection = d;
    def.segments = N;
    return def;
}

/* Small sag: the engine's B and the linear beam's differ by O((d/L)^2): the ratio of the
 * differences at d/L = 0.02 and 0.04 is 4 (order 2), and each is below (d/L)^2. */
static void test_small_sag_is_the_linear_beam(void)
{
    double L = 0.06, w = 0.11, err[2];
    for (int k = 0; k < 2; k++) {
        double dl = 0.02 * (k + 1);
        /* the exact drop of the heavy elastica, so that only the physics differs */
        double B = 1, q = 8 * dl, x;
        for (int it = 0; it < 60; it++) { /* q with drop(q) = dl, by secant on q */
            double f = elastica_drop(q, &x) - dl, q2 = q * 1.001, f2 = elastica_drop(q2, &x) - dl;
            q -= f * (q2 - q) / (f2 - f);
            if (fabs(f) < 1e-15)
                break;
        }
        B = w * L * L * L / q;
        bc_exp_fit_stiffness_def def = sag_def(L, w, dl * L, 400);
        bc_exp_fit_stiffness_result *r = NULL;
        CHECK_OK(bc_exp_fit_stiffness_run(&def, NULL, &r));
        if (!r)
            return;
        CHECK_REL(r->bending_stiffness, B, 2e-5); /* the engine's discretisation at N = 400 */
        err[k] = r->linear_error;
        printf("  d/L = %.2f: linear beam off by %.3e (d/L)^2 = %.1e, engine vs elastica %.2e, "
               "%d solves\n",
               dl, r->linear_error, dl * dl, r->bending_stiffness / B - 1, r->evaluations);
        CHECK(r->linear_error < dl * dl && !r->nonlinear);
        bc_exp_fit_stiffness_destroy(r);
    }
    CHECK_REL(err[1] / err[0], 4.0, 0.05);
}

/* Large sag (w L^3 / B = 20: the tip drops to about 0.6 L): the engine against the shooting
 * of the elastica; its error falls at order 2 with N; the linear beam is far off and flagged. */
static void test_large_sag_against_the_elastica(void)
{
    double L = 0.06, w = 0.11, q = 20, B = w * L * L * L / q, x;
    double dl = elastica_drop(q, &x);
    double e[3], h[3];
    for (int k = 0; k < 3; k++) {
        int N = 50 << k;
        bc_exp_fit_stiffness_def def = sag_def(L, w, dl * L, N);
        bc_exp_fit_stiffness_result *r = NULL;
        CHECK_OK(bc_exp_fit_stiffness_run(&def, NULL, &r));
        if (!r)
            return;
        e[k] = fabs(r->bending_stiffness / B - 1);
        h[k] = 1.0 / N;
        printf("  w L^3/B = 20, drop %.5f L, N = %d: B off by %.3e; tip x %.5f L (elastica "
               "%.5f); linear beam off %.1f%%\n",
               dl, N, e[k], r->tip[0] / L, x, 100 * r->linear_error);
        CHECK(r->nonlinear && strstr(r->message, "elastica"));
        CHECK_ABS(r->tip[0] / L, x, 1e-3);
        CHECK_REL(r->load_number, q, 2e-2); /* B's own error at N = 50 */
        bc_exp_fit_stiffness_destroy(r);
    }
    CHECK(e[2] < 5e-4);
    CHECK_ORDER(h, e, 3, 2.0, 0.3);
}

/* The engine's drop at a known B gives B back to 1e-6; the delta method's standard error. */
static void test_sag_round_trip_and_error(void)
{
    double L = 0.06, w = 0.11, B = 3.3e-5;
    bc_exp_rod_def rd;
    bc_exp_rod_def_init(&rd);
    rd.scenario = BC_SCENARIO_FREE;
    rd.length = L;
    rd.bending_stiffness = B;
    rd.weight_per_length = w;
    rd.gravity = true;
    rd.planar = true;
    rd.curvature_points = 1;
    rd.curvature_from = rd.curvature_to = 0;
    bc_exp_rod_result *er = NULL;
    CHECK_OK(bc_exp_rod_run(&rd, NULL, &er));
    if (!er)
        return;
    double d = -er->run.point[er->run.count - 1].tip[1];
    bc_exp_rod_destroy(er);
    bc_exp_fit_stiffness_def def = sag_def(L, w, d, 100);
    def.deflection_se = 0.1e-3;
    bc_exp_fit_stiffness_result *r = NULL;
    CHECK_OK(bc_exp_fit_stiffness_run(&def, NULL, &r));
    if (!r)
        return;
    printf("  round trip: B %.9g (true %.9g), drop %.4f mm, B_se %.3g, linear B %.5g, %d "
           "solves\n",
           r->bending_stiffness, B, d * 1e3, r->bending_stiffness_se, r->linear_stiffness,
           r->evaluations);
    CHECK_REL(r->bending_stiffness, B, 1e-6);
    CHECK_REL(r->model, d, 1e-9);
    /* d nearly proportional to 1/B here (d/L = 0.1): B_se near B sigma / d */
    CHECK_REL(r->bending_stiffness_se, B * 0.1e-3 / d, 0.05);
    CHECK_REL(r->bending_stiffness_se, r->bending_stiffness * 0.1e-3 / fabs(r->sensitivity), 1e-12);
    CHECK(r->shape_points == 101 && r->linear_y && fabs(r->shape_y[100] + d) < 1e-12);
    bc_exp_fit_stiffness_destroy(r);
}

/* A sag beyond what the search range allows: a failure in the user's terms. */
static void test_sag_out_of_range(void)
{
    bc_exp_fit_stiffness_def def = sag_def(0.06, 0.11, 4.2e-3, 100);
    def.b_min = 1e-4; /* the 4.2 mm sag needs B about 3.5e-5 */
    bc_exp_fit_stiffness_result *r = NULL;
    CHECK_STATUS(bc_exp_fit_stiffness_run(&def, NULL, &r), BC_ERR_NO_CONVERGENCE);
    CHECK_MESSAGE("no B in [0.0001, 1] N m^2 gives a 4.2 mm sag of a 60 mm rod weighing 0.11 N/m");
    bc_exp_fit_stiffness_destroy(r);
}

static bc_exp_rod_result *rod_run(int scenario, double L, double B, double w, int n, double k0,
                                  double k1, bool gravity, int shapes)
{
    bc_exp_rod_def rd;
    bc_exp_rod_def_init(&rd);
    rd.scenario = scenario;
    rd.length = L;
    rd.bending_stiffness = B;
    rd.weight_per_length = w;
    rd.gravity = gravity && scenario != BC_SCENARIO_HANG;
    rd.planar = true;
    rd.mode = BC_ROD_MODE_SWEEP;
    rd.curvature_points = n;
    rd.curvature_from = k0;
    rd.curvature_to = k1;
    rd.shapes = shapes;
    bc_exp_rod_result *er = NULL;
    CHECK_OK(bc_exp_rod_run(&rd, NULL, &er));
    return er;
}

static void test_hang_round_trip(void)
{
    double L = 0.1, w = 0.11, B = 1e-4, k = 30;
    bc_exp_rod_result *er = rod_run(BC_SCENARIO_HANG, L, B, w, 1, k, k, true, 1);
    if (!er)
        return;
    CHECK(er->run.shapes == 1 && er->run.shape_points == 101);
    if (er->run.shapes != 1)
        return;
    /* l over the centerline's length (the engine's stretch, about 1e-8 here, left out) */
    const double *tip = er->run.point[er->run.count - 1].tip, *x = er->run.shape_xyz;
    double arc = 0;
    for (int j = 0; j < 100; j++)
        arc += hypot(x[3 * j + 3] - x[3 * j], x[3 * j + 4] - x[3 * j + 1]);
    double c = hypot(tip[0], tip[1]) / arc, R = er->setup.tube_radius;
    bc_exp_rod_destroy(er);
    bc_exp_fit_stiffness_def def;
    bc_exp_fit_stiffness_def_init(&def);
    def.test = BC_FIT_STIFFNESS_HANG;
    def.length = L;
    def.weight_per_length = w;
    def.natural_curvature = k;
    def.contraction = c;
    def.contraction_se = 0.01;
    def.radius = R;
    bc_exp_fit_stiffness_result *r = NULL;
    CHECK_OK(bc_exp_fit_stiffness_run(&def, NULL, &r));
    if (!r)
        return;
    printf("  hang: l/L = %.5f at kappa_n L = 3: B %.9g (true %.3g), +- %.3g; limits %.4f "
           "(limp) .. %.4f (stiff), %d solves\n",
           c, r->bending_stiffness, B, r->bending_stiffness_se, r->limp_limit, r->stiff_limit,
           r->evaluations);
    CHECK_REL(r->bending_stiffness, B, 1e-6);
    CHECK_REL(r->gravity_number, w / (B * k * k * k), 1e-6);
    CHECK_ABS(r->limp_limit, 1, 1e-3); /* w L^3 / B = 1e5: hanging nearly straight */
    CHECK_ABS(r->stiff_limit, 2 * sin(1.5) / 3, 0.02); /* the natural arc's chord */
    CHECK(r->bending_stiffness_se > 0 && isfinite(r->bending_stiffness_se));
    bc_exp_fit_stiffness_destroy(r);
    /* below the stiff arc's chord: no B gives it */
    def.contraction = 0.4;
    CHECK_STATUS(bc_exp_fit_stiffness_run(&def, NULL, &r), BC_ERR_NO_CONVERGENCE);
    CHECK_MESSAGE("gives l / L = 0.4");
    CHECK_MESSAGE("(stiff)");
    bc_exp_fit_stiffness_destroy(r);
}

static void test_block(void)
{
    double L = 0.06, B = 2.7e-5, w = 0.11;
    enum { N = 6 };
    for (int g = 0; g < 2; g++) {
        bc_exp_rod_result *er = rod_run(BC_SCENARIO_BLOCK, L, B, w, N, 5, 30, g == 1, 0);
        if (!er)
            return;
        double k[N], F[N];
        CHECK(er->run.count == N);
        for (int i = 0; i < N; i++) {
            k[i] = er->run.point[i].kappa_n;
            F[i] = fabs(er->run.point[i].plane_force);
        }
        bc_exp_rod_destroy(er);
        bc_exp_fit_stiffness_def def;
        bc_exp_fit_stiffness_def_init(&def);
        def.test = BC_FIT_STIFFNESS_BLOCK;
        def.length = L;
        def.count = N;
        def.kappa = k;
        def.force = F;
        def.gravity = g == 1;
        if (g)
            def.weight_per_length = w;
        bc_exp_fit_stiffness_result *r = NULL;
        CHECK_OK(bc_exp_fit_stiffness_run(&def, NULL, &r));
        if (!r)
            return;
        printf("  block (gravity %s): B %.9g (true %.3g), linear beam %.4g, rms %.2e N, %d "
               "solves\n",
               g ? "on" : "off", r->bending_stiffness, B, r->linear_stiffness, r->rms_residual,
               r->evaluations);
        CHECK_REL(r->bending_stiffness, B, g ? 1e-5 : 1e-6);
        CHECK(r->rms_residual < 1e-6 * F[N - 1]);
        bc_exp_fit_stiffness_destroy(r);
        if (g)
            continue;
        /* twice the forces: twice B, exactly (B scales F when the weight is off) */
        for (int i = 0; i < N; i++)
            F[i] *= 2;
        CHECK_OK(bc_exp_fit_stiffness_run(&def, NULL, &r));
        if (r)
            CHECK_REL(r->bending_stiffness, 2 * B, 1e-6);
        bc_exp_fit_stiffness_destroy(r);
    }
    /* small kappa_n L = 0.006: the linear beam F = 3 B kappa_n / (2 L) */
    bc_exp_rod_result *er = rod_run(BC_SCENARIO_BLOCK, L, B, 0, 2, 0.05, 0.1, false, 0);
    if (!er)
        return;
    double k[2] = {er->run.point[0].kappa_n, er->run.point[1].kappa_n};
    double F[2] = {fabs(er->run.point[0].plane_force), fabs(er->run.point[1].plane_force)};
    double se[2] = {1e-9, 1e-9};
    bc_exp_rod_destroy(er);
    CHECK_REL(F[1], 1.5 * B * k[1] / L, 1e-3);
    bc_exp_fit_stiffness_def def;
    bc_exp_fit_stiffness_def_init(&def);
    def.test = BC_FIT_STIFFNESS_BLOCK;
    def.length = L;
    def.count = 2;
    def.kappa = k;
    def.force = F;
    def.force_se = se;
    bc_exp_fit_stiffness_result *r = NULL;
    CHECK_OK(bc_exp_fit_stiffness_run(&def, NULL, &r));
    if (r) {
        CHECK_REL(r->linear_stiffness, B, 1e-3);
        CHECK(!r->nonlinear && isfinite(r->chi2_dof));
    }
    bc_exp_fit_stiffness_destroy(r);
}

/* Unit invariance: L x 2, w x 3, d x 2 (the same d / L) give B x 3 x 8 and the same
 * dimensionless numbers. */
static void test_sag_scales(void)
{
    bc_exp_fit_stiffness_def a = sag_def(0.06, 0.11, 7.3e-3, 100),
                             b = sag_def(0.12, 0.33, 14.6e-3, 100);
    bc_exp_fit_stiffness_result *ra = NULL, *rb = NULL;
    CHECK_OK(bc_exp_fit_stiffness_run(&a, NULL, &ra));
    CHECK_OK(bc_exp_fit_stiffness_run(&b, NULL, &rb));
    if (ra && rb) {
        CHECK_REL(rb->bending_stiffness, 24 * ra->bending_stiffness, 1e-8);
        CHECK_REL(rb->load_number, ra->load_number, 1e-8);
        CHECK_REL(rb->linear_error, ra->linear_error, 1e-6);
    }
    bc_exp_fit_stiffness_destroy(ra);
    bc_exp_fit_stiffness_destroy(rb);
}

/* The hanging test's other inputs: a pressure through the scaling law gives the law's
 * kappa_n and the same B; the depth below the clamp gives the same B as the contraction; a
 * contraction of 1 (hanging straight: every limp rod's) is refused. */
static void test_hang_inputs(void)
{
    double L = 0.1, w = 0.11, R = 1.6e-3, G = 172e3, hf = 170e-6, P = 20e3, k;
    bc_scaling_law law = bc_scaling_law_default();
    CHECK_OK(bc_scaling_curvature(&law, P, R, G, hf, &k, NULL));
    bc_exp_fit_stiffness_def def;
    bc_exp_fit_stiffness_def_init(&def);
    def.test = BC_FIT_STIFFNESS_HANG;
    def.length = L;
    def.weight_per_length = w;
    def.radius = R;
    def.natural_curvature = k;
    def.contraction = 0.8;
    bc_exp_fit_stiffness_result *a = NULL, *b = NULL, *c = NULL;
    CHECK_OK(bc_exp_fit_stiffness_run(&def, NULL, &a));
    def.natural_curvature = NAN;
    def.pressure = P;
    def.shear_modulus = G;
    def.h_f = hf;
    CHECK_OK(bc_exp_fit_stiffness_run(&def, NULL, &b));
    if (a && b) {
        printf("  hang at %.0f kPa: kappa_n = %.4g 1/m (kappa_n L = %.3g), B = %.6g N m^2\n",
               P / 1e3, k, k * L, b->bending_stiffness);
        CHECK(b->natural_curvature == k);
        CHECK_REL(b->bending_stiffness, a->bending_stiffness, 1e-12);
        /* the depth of that equilibrium (over the centerline's length, as the fit takes it) */
        double arc = 0;
        for (int j = 0; j + 1 < a->shape_points; j++)
            arc += hypot(a->shape_x[j + 1] - a->shape_x[j], a->shape_y[j + 1] - a->shape_y[j]);
        def.contraction = NAN;
        def.depth = -a->tip[1] * L / arc;
        CHECK_OK(bc_exp_fit_stiffness_run(&def, NULL, &c));
        if (c)
            CHECK_REL(c->bending_stiffness, a->bending_stiffness, 1e-6);
        bc_exp_fit_stiffness_destroy(c);
    }
    bc_exp_fit_stiffness_destroy(a);
    bc_exp_fit_stiffness_destroy(b);
    def.depth = NAN;
    def.contraction = 1;
    CHECK_STATUS(bc_exp_fit_stiffness_run(&def, NULL, &c), BC_ERR_NO_CONVERGENCE);
    CHECK_MESSAGE("gives l / L = 1 for a 100 mm rod");
    bc_exp_fit_stiffness_destroy(c);
}

/* The weight from a design's section (the default design): the rod experiment's, and the
 * section's own B reported beside the fitted one; a block table in pressures. */
static void test_design_and_pressures(void)
{
    bc_design dsg;
    bc_design_init(&dsg);
    bc_exp_rod_def rd;
    bc_exp_rod_def_init(&rd);
    rd.design = &dsg;
    rd.scenario = BC_SCENARIO_FREE;
    rd.length = 0.06;
    rd.gravity = true;
    rd.curvature_points = 1;
    bc_exp_rod_result *er = NULL;
    CHECK_OK(bc_exp_rod_run(&rd, NULL, &er));
    if (!er)
        return;
    double w = er->setup.weight_per_length, Bd = er->setup.bending_stiffness;
    bc_exp_rod_destroy(er);
    bc_exp_fit_stiffness_def def = sag_def(0.06, NAN, 4.2e-3, 100);
    def.design = &dsg;
    bc_exp_fit_stiffness_result *r = NULL;
    CHECK_OK(bc_exp_fit_stiffness_run(&def, NULL, &r));
    if (r) {
        CHECK(r->weight_per_length == w && r->design_stiffness == Bd);
        printf("  the default design: w = %.4g N/m, its section's B = %.4g N m^2; a 4.2 mm sag "
               "of 60 mm gives B = %.4g N m^2\n",
               w, Bd, r->bending_stiffness);
    }
    bc_exp_fit_stiffness_destroy(r);
    /* block in pressures: the law's kappa_n at each row */
    double R = 1.6e-3, G = 172e3, hf = 170e-6, p[3] = {10e3, 15e3, 20e3}, k[3], F[3];
    bc_scaling_law law = bc_scaling_law_default();
    for (int i = 0; i < 3; i++) {
        CHECK_OK(bc_scaling_curvature(&law, p[i], R, G, hf, &k[i], NULL));
        F[i] = 1.5 * 2e-5 * k[i] / 0.06;
    }
    bc_exp_fit_stiffness_def bd;
    bc_exp_fit_stiffness_def_init(&bd);
    bd.test = BC_FIT_STIFFNESS_BLOCK;
    bd.length = 0.06;
    bd.count = 3;
    bd.force = F;
    bd.kappa = k;
    bc_exp_fit_stiffness_result *a = NULL, *b = NULL;
    CHECK_OK(bc_exp_fit_stiffness_run(&bd, NULL, &a));
    bd.kappa = NULL;
    bd.pressure_rows = p;
    bd.radius = R;
    bd.shear_modulus = G;
    bd.h_f = hf;
    CHECK_OK(bc_exp_fit_stiffness_run(&bd, NULL, &b));
    if (a && b) {
        CHECK_REL(b->bending_stiffness, a->bending_stiffness, 1e-10);
        CHECK_REL(b->linear_stiffness, 2e-5, 1e-12);
        CHECK(b->kappa[2] == k[2]);
    }
    bc_exp_fit_stiffness_destroy(a);
    bc_exp_fit_stiffness_destroy(b);
}

static void test_bad_input_named(void)
{
    bc_exp_fit_stiffness_def def = sag_def(0.06, 0.11, 0.07, 100);
    bc_exp_fit_stiffness_result *r = NULL;
    CHECK_STATUS(bc_exp_fit_stiffness_run(&def, NULL, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("deflection = 70 mm: must be in (0, 60) mm");
    CHECK(r == NULL);
    def = sag_def(-0.06, 0.11, 0.004, 100);
    CHECK_STATUS(bc_exp_fit_stiffness_run(&def, NULL, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("length = -60 mm: must be in (0,");
    def = sag_def(0.06, NAN, 0.004, 100);
    CHECK_STATUS(bc_exp_fit_stiffness_run(&def, NULL, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("weight_per_length: not given");
    bc_exp_fit_stiffness_def_init(&def);
    def.test = BC_FIT_STIFFNESS_HANG;
    def.length = 0.32;
    def.weight_per_length = 0.05;
    def.contraction = 0.6;
    CHECK_STATUS(bc_exp_fit_stiffness_run(&def, NULL, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("natural curvature kappa_n or the pressure");
    def.pressure = 20e3;
    CHECK_STATUS(bc_exp_fit_stiffness_run(&def, NULL, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("needs R, G and h_f");
    CHECK_STATUS(bc_exp_fit_stiffness_run(NULL, NULL, &r), BC_ERR_INVALID);
    bc_exp_fit_stiffness_destroy(NULL);
}

static void test_json(void)
{
    bc_exp_fit_stiffness_def def = sag_def(0.06, 0.11, 4.2e-3, 100);
    bc_exp_fit_stiffness_result *r = NULL;
    CHECK_OK(bc_exp_fit_stiffness_run(&def, NULL, &r));
    char *text = bc_exp_fit_stiffness_json(r);
    cJSON *j = text ? cJSON_Parse(text) : NULL;
    CHECK(j != NULL);
    if (j && r) {
        CHECK(strcmp(cJSON_GetObjectItem(j, "test")->valuestring, "sag") == 0);
        CHECK(cJSON_GetObjectItem(j, "bending_stiffness")->valuedouble == r->bending_stiffness);
        CHECK(cJSON_IsNull(cJSON_GetObjectItem(j, "bending_stiffness_se")));
        CHECK(cJSON_GetArraySize(cJSON_GetObjectItem(cJSON_GetObjectItem(j, "shape"), "x")) == 101);
        CHECK(cJSON_GetObjectItem(cJSON_GetObjectItem(j, "engine"), "solves")->valueint ==
              r->evaluations);
    }
    cJSON_Delete(j);
    bc_io_free(text);
    bc_exp_fit_stiffness_destroy(r);
}

int main(void)
{
    RUN(test_small_sag_is_the_linear_beam);
    RUN(test_large_sag_against_the_elastica);
    RUN(test_sag_round_trip_and_error);
    RUN(test_sag_out_of_range);
    RUN(test_hang_round_trip);
    RUN(test_block);
    RUN(test_sag_scales);
    RUN(test_hang_inputs);
    RUN(test_design_and_pressures);
    RUN(test_bad_input_named);
    RUN(test_json);
    return test_summary();
}
