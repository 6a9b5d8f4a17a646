/* Slower finite-element studies, run when BC_SLOW_TESTS is set (skipped otherwise): the
 * mesh convergence of a cast section's curvature against a 48 x 8 reference, at one
 * pressure with the fitted order, and along the whole curve for the meshes of the
 * benchmark; the same beyond the pressure maximum, under volume control; the traced
 * branches of the three cast sections of Fig. 3 with Gent and Mooney-Rivlin materials. */
#include "bubblecast/cast.h"
#include "bubblecast/fem.h"
#include "test.h"

#define R_TUBE  1.6e-3
#define G_VPS16 1.72e5

static bc_profile g_prof;
static bc_cast_result g_cast;

static void cast_profile(double h_f)
{
    bc_cast_def d = bc_cast_def_default();
    bc_material_find("VPS-16", &d.material);
    d.radius = R_TUBE;
    d.ca = 3.0;
    double hi = bc_cast_film_thickness(d.radius, d.ca, d.beta), w;
    CHECK_OK(bc_cast_wait_for_thickness(&d.material, d.radius, d.gravity, h_f, hi, &w));
    d.wait_time = w;
    CHECK_OK(bc_cast_run(&d, &g_cast));
    CHECK_OK(bc_cast_profile(&g_cast, 181, &g_prof));
}

static bc_fem *make(int around, int through)
{
    bc_fem_def d = bc_fem_def_default();
    d.shear_modulus = G_VPS16;
    d.elements_around = around;
    d.elements_through = through;
    d.tolerance = 1e-11;
    bc_fem *f = NULL;
    CHECK_OK(bc_fem_create(&d, &g_prof, &f));
    return f;
}

/* Errors of 6x1, 12x2, 24x4 against 48x8 at 22 kPa. Q2 elements give O(d^4) for a global
 * unknown on a smooth section; the cast outline is only C1 (its curvature jumps where the
 * meniscus meets the film), which the piecewise quadratic boundary interpolates with an
 * O(d^3) local error: the order lies between 3 and 4 (measured 3.2 here, 3.8 from the
 * coarser successive differences of test_fem.c). */
static void test_convergence_against_reference(void)
{
    cast_profile(165e-6);
    enum { L = 4 };
    double kap[L];
    for (int l = 0; l < L; l++) {
        bc_fem *f = make(6 << l, 1 << l);
        bc_fem_point pt;
        CHECK_OK(bc_fem_solve(f, 2.2e4, &pt, NULL));
        kap[l] = pt.kappa;
        bc_fem_destroy(f);
    }
    double h[L - 1], err[L - 1];
    for (int l = 0; l < L - 1; l++) {
        h[l] = 1.0 / (1 << l);
        err[l] = fabs(kap[l] - kap[L - 1]) / kap[L - 1];
        fprintf(stderr, "  %d x %d: kappa %.10g 1/m, relative error %.3e\n", 6 << l, 1 << l, kap[l],
                err[l]);
    }
    CHECK_ORDER(h, err, L - 1, 3.5, 0.75);
    CHECK(err[1] < 0.01);
    FILE *csv = test_validation_csv("fem_convergence_reference.csv", "elements,err_kappa");
    if (csv) {
        for (int l = 0; l < L - 1; l++)
            fprintf(csv, "%d,%.6e\n", (6 << l) * (1 << l), err[l]);
        fclose(csv);
    }
}

/* The benchmark's meshes (6x1, 12x2, 24x4) along the whole curve, 40 pressures up to 23 kPa
 * (98.5% of the limit pressure), against 48x8: 12x2 and finer within 1% wherever
 * kappa R >= 1e-3 (measured 0.99%, 0.075%, 0.011% for 6x1, 12x2, 24x4). Below,
 * kappa = O(P^2) and the discrete remainder of the vanishing linear term, O(d^4) P,
 * dominates the relative error (0.9% at the first point, kappa R = 2e-5, for 12x2). */
static void test_curve_within_one_percent(void)
{
    cast_profile(165e-6);
    static bc_fem_point ref[40], pts[40];
    int n = 0, m = 0;
    bc_fem *f = make(48, 8);
    CHECK_OK(bc_fem_sweep(f, 2.3e4, 40, ref, &n, NULL));
    bc_fem_destroy(f);
    int meshes[3][2] = {{6, 1}, {12, 2}, {24, 4}};
    for (int c = 0; c < 3; c++) {
        f = make(meshes[c][0], meshes[c][1]);
        CHECK_OK(bc_fem_sweep(f, 2.3e4, 40, pts, &m, NULL));
        CHECK(m == n);
        double worst = 0;
        for (int i = 0; i < m && i < n; i++)
            if (ref[i].kappa * R_TUBE >= 1e-3)
                worst = fmax(worst, fabs(pts[i].kappa - ref[i].kappa) / ref[i].kappa);
        double first = fabs(pts[0].kappa - ref[0].kappa) / ref[0].kappa;
        fprintf(stderr,
                "  %d x %d: largest relative curvature error on the curve (kappa R >= 1e-3) "
                "%.3e; at the first point (kappa R = %.1e) %.3e\n",
                meshes[c][0], meshes[c][1], worst, ref[0].kappa * R_TUBE, first);
        /* 6 x 1 is at the edge (0.99%): reported, not asserted */
        if (c > 0)
            CHECK(worst < 0.01);
        bc_fem_destroy(f);
    }
}

/* Beyond the pressure maximum, under volume control (bc_fem_solve_volume): P and kappa at
 * V / V_0 = 2.9 (the limit point), 5.9, 13 and 21 (stretch_max 2.0, 3.0, 4.4, 5.4) for
 * 6x1, 12x2, 24x4 against 48x8. Measured: 12x2 within 2e-4 in kappa everywhere, 6x1
 * within 3e-3; the branch's mesh error does not grow past the limit point. */
static void test_post_limit_convergence(void)
{
    cast_profile(165e-6);
    enum { L = 4, NV = 4 };
    const double vol[NV] = {1.05e-5, 2.1e-5, 4.7e-5, 7.5e-5};
    double kap[L][NV], pre[L][NV];
    for (int l = 0; l < L; l++) {
        bc_fem *f = make(6 << l, 1 << l);
        for (int v = 0; v < NV; v++) {
            bc_fem_point pt;
            CHECK_OK(bc_fem_solve_volume(f, vol[v], &pt, NULL));
            kap[l][v] = pt.kappa;
            pre[l][v] = pt.pressure;
            if (l == L - 1)
                fprintf(stderr, "  V = %.2e m^2: 48x8 P = %.3f Pa, kappa R = %.5f, stretch %.2f\n",
                        vol[v], pt.pressure, pt.kappa * R_TUBE, pt.stretch_max);
        }
        bc_fem_destroy(f);
    }
    for (int l = 0; l < L - 1; l++) {
        double ek = 0, ep = 0;
        for (int v = 0; v < NV; v++) {
            ek = fmax(ek, fabs(kap[l][v] - kap[L - 1][v]) / kap[L - 1][v]);
            ep = fmax(ep, fabs(pre[l][v] - pre[L - 1][v]) / pre[L - 1][v]);
        }
        fprintf(stderr, "  %d x %d: largest relative error beyond the limit: kappa %.2e, P %.2e\n",
                6 << l, 1 << l, ek, ep);
        CHECK(ek < (l == 0 ? 5e-3 : 5e-4));
        CHECK(ep < (l == 0 ? 5e-3 : 5e-4));
    }
}

/* The traced branches of the three sections of Fig. 3: neo-Hookean on 16x2 against 32x4
 * (the limit point and the end at a stretch of 6), and Gent (Jm = 10, 20, 50) and
 * Mooney-Rivlin (C10 = 0.4 G, C01 = 0.1 G), traced to kappa R = 1, a stretch of 6 or
 * p = P R / (G h_f) = 3. None reaches kappa R = 1; Gent with Jm = 10, 20 has no pressure
 * maximum on any section; this Mooney-Rivlin has one on the thickest (273 um) only. */
static void test_branch_models_all_sections(void)
{
    const double hf[3] = {130e-6, 165e-6, 273e-6};
    static bc_fem_point pts[1000];
    for (int c = 0; c < 3; c++) {
        cast_profile(hf[c]);
        double h = g_cast.h_f, sc = R_TUBE / (G_VPS16 * h);
        double plim[2], kend[2];
        for (int m = 0; m < 2; m++) {
            bc_fem_def d = bc_fem_def_default();
            d.shear_modulus = G_VPS16;
            d.elements_around = m ? 32 : 16;
            d.elements_through = m ? 4 : 2;
            d.step_max = 0.05;
            bc_fem *f = NULL;
            CHECK_OK(bc_fem_create(&d, &g_prof, &f));
            int n = 0;
            bc_fem_stats st;
            CHECK_OK(bc_fem_trace(f, 1.0 / R_TUBE, 6.0, 1000, pts, &n, &st));
            CHECK(st.stop == BC_FEM_STOP_STRETCH && st.limit_points == 1);
            plim[m] = st.limit_pressure * sc;
            kend[m] = pts[n - 1].kappa * R_TUBE;
            bc_fem_destroy(f);
        }
        fprintf(stderr,
                "  h_f = %.0f um neo-Hookean: limit p = %.5f (32x4 %.5f), kappa R at stretch 6 = "
                "%.4f (32x4 %.4f)\n",
                h * 1e6, plim[0], plim[1], kend[0], kend[1]);
        CHECK(fabs(plim[0] / plim[1] - 1) < 2e-4);
        /* the end is where stretch_max, a nodal maximum at the membrane's edge, reaches 6:
         * it converges more slowly than kappa at a given volume */
        CHECK(fabs(kend[0] / kend[1] - 1) < 5e-3);
        for (int k = 0; k < 4; k++) {
            const double jm[4] = {10, 20, 50, 0};
            bc_fem_def d = bc_fem_def_default();
            d.shear_modulus = G_VPS16;
            d.model = k < 3 ? BC_FEM_GENT : BC_FEM_MOONEY_RIVLIN;
            d.jm = k < 3 ? jm[k] : 30;
            d.c10 = 0.4 * G_VPS16;
            d.c01 = 0.1 * G_VPS16;
            d.step_max = 0.05;
            d.trace_pressure_max = 3.0 / sc;
            bc_fem *f = NULL;
            CHECK_OK(bc_fem_create(&d, &g_prof, &f));
            int n = 0;
            bc_fem_stats st;
            CHECK_OK(bc_fem_trace(f, 1.0 / R_TUBE, 6.0, 1000, pts, &n, &st));
            double kpk = 0, ppk = 0;
            for (int i = 0; i < n; i++)
                if (pts[i].kappa * R_TUBE > kpk)
                    kpk = pts[i].kappa * R_TUBE, ppk = pts[i].pressure * sc;
            fprintf(stderr,
                    "  h_f = %.0f um %s%s: %d limit point(s); kappa R peaks at %.3f at p = "
                    "%.3f; end p = %.3f, kappa R = %.3f, stretch %.2f\n",
                    h * 1e6, k < 3 ? "Gent Jm = " : "Mooney-Rivlin",
                    k < 3 ? (k == 0   ? "10"
                             : k == 1 ? "20"
                                      : "50")
                          : "",
                    st.limit_points, kpk, ppk, pts[n - 1].pressure * sc, pts[n - 1].kappa * R_TUBE,
                    pts[n - 1].stretch_max);
            CHECK(st.stop == BC_FEM_STOP_PRESSURE || st.stop == BC_FEM_STOP_STRETCH);
            CHECK(kpk < 0.6);
            if (k < 2)
                CHECK(st.limit_points == 0);
            bc_fem_destroy(f);
        }
    }
}

int main(void)
{
    if (!getenv("BC_SLOW_TESTS")) {
        fprintf(stderr, "test_fem_slow: skipped (set BC_SLOW_TESTS=1 to run)\n");
        return test_summary();
    }
    RUN(test_convergence_against_reference);
    RUN(test_curve_within_one_percent);
    RUN(test_post_limit_convergence);
    RUN(test_branch_models_all_sections);
    return test_summary();
}
