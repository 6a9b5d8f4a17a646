/* Wall profiles: Steffen interpolation (order 3 on smooth monotone data, no overshoot at a
 * kink), symmetry, the cast's profile, errors. */
#include "bubblecast/cast.h"
#include "bubblecast/section.h"
#include "test.h"

static bc_profile g_p;

static double smooth(double psi) { return 1e-3 * (1.3 - cos(psi)); }

static void test_order(void)
{
    double hs[5], errs[5];
    static double psi[BC_SECTION_PROFILE_MAX], h[BC_SECTION_PROFILE_MAX];
    for (int k = 0; k < 5; k++) {
        int n = 17 << k;
        for (int i = 0; i < n; i++) {
            psi[i] = BC_PI_TEST * i / (n - 1);
            h[i] = smooth(psi[i]);
        }
        CHECK_OK(bc_profile_from_samples(2.385e-3, psi, h, n, &g_p));
        double e = 0;
        for (int j = 0; j < 1000; j++) {
            double p = BC_PI_TEST * (j + 0.37) / 1000;
            double d = fabs(bc_profile_thickness(&g_p, p) - smooth(p));
            e = d > e ? d : e;
        }
        hs[k] = 1.0 / n;
        errs[k] = e;
    }
    CHECK_ORDER(hs, errs, 5, 3.0, 0.3);
}

static void test_kink_and_symmetry(void)
{
    double psi[7] = {0, 0.5, 1.0, 1.5, 2.0, 2.5, BC_PI_TEST};
    double h[7] = {1e-4, 1e-4, 1e-4, 8e-4, 9e-4, 9.5e-4, 9.6e-4};
    CHECK_OK(bc_profile_from_samples(2e-3, psi, h, 7, &g_p));
    for (int j = 0; j <= 3000; j++) {
        double p = BC_PI_TEST * j / 3000;
        double v = bc_profile_thickness(&g_p, p);
        CHECK(v >= 1e-4 - 1e-18 && v <= 9.6e-4 + 1e-18);
        CHECK(bc_profile_thickness(&g_p, -p) == v);
    }
    CHECK_REL(bc_profile_thickness(&g_p, 1.5), 8e-4, 1e-15);
    CHECK(bc_profile_slope(&g_p, 0.0) == 0.0);
    /* slope: centred difference of the interpolant */
    double p = 1.7385, d = 1e-6;
    CHECK_REL(bc_profile_slope(&g_p, p),
              (bc_profile_thickness(&g_p, p + d) - bc_profile_thickness(&g_p, p - d)) / (2 * d),
              1e-6);
    CHECK(isnan(bc_profile_thickness(&g_p, 3.5)));
}

static void test_from_cast(void)
{
    static bc_cast_result r;
    bc_cast_def d = bc_cast_def_default();
    CHECK_OK(bc_cast_run(&d, &r));
    CHECK_OK(bc_cast_profile(&r, 1025, &g_p));
    CHECK_REL(g_p.membrane_half_angle, r.bath.contact_psi, 0);
    for (double p = 0.01; p < 3.1; p += 0.0937)
        CHECK_REL(bc_profile_thickness(&g_p, p), bc_cast_thickness_at(&r, p), 2e-4);
    CHECK_OK(bc_profile_uniform(1.6e-3, 2e-4, 5, &g_p));
    CHECK_REL(bc_profile_thickness(&g_p, 2.2), 2e-4, 1e-15);
}

static void test_errors(void)
{
    double psi[3] = {0, 1, BC_PI_TEST}, h[3] = {1e-4, 3e-3, 1e-4};
    CHECK_STATUS(bc_profile_from_samples(2e-3, psi, h, 3, &g_p), BC_ERR_INVALID);
    CHECK_MESSAGE("h[1] = 0.003 m");
    double psi2[3] = {0, 3.3, BC_PI_TEST};
    h[1] = 1e-4;
    CHECK_STATUS(bc_profile_from_samples(2e-3, psi2, h, 3, &g_p), BC_ERR_INVALID);
    CHECK_MESSAGE("increasing");
    double psi3[3] = {0, 1, 2};
    CHECK_STATUS(bc_profile_from_samples(2e-3, psi3, h, 3, &g_p), BC_ERR_INVALID);
    CHECK_MESSAGE("must run from 0 to pi");
    CHECK_STATUS(bc_profile_uniform(2e-3, 2e-3, 5, &g_p), BC_ERR_INVALID);
    CHECK_MESSAGE("thickness = 0.002 m");
}

int main(void)
{
    RUN(test_order);
    RUN(test_kink_and_symmetry);
    RUN(test_from_cast);
    RUN(test_errors);
    return test_summary();
}
