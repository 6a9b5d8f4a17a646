/* Slower finite-element studies, run when BC_SLOW_TESTS is set (skipped otherwise): the
 * mesh convergence of a cast section's curvature against a 48 x 8 reference, at one
 * pressure with the fitted order, and along the whole curve for the meshes of the
 * benchmark. */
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

int main(void)
{
    if (!getenv("BC_SLOW_TESTS")) {
        fprintf(stderr, "test_fem_slow: skipped (set BC_SLOW_TESTS=1 to run)\n");
        return test_summary();
    }
    RUN(test_convergence_against_reference);
    RUN(test_curve_within_one_percent);
    return test_summary();
}
