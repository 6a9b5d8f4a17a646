/* The scaling law (Eq. 3): the paper's example, inversions, range flags, invariance. */
#include "bubblecast/inflate.h"
#include "test.h"

/* Eq. 3 with the paper's C = 0.52, alpha = 3.72: VPS-16 (G = 172 kPa), R = 1.6 mm,
 * h_f = 0.17 mm: kappa R = 0.1 needs P R/(G h_f) = (0.1 (R/h_f) / 0.52)^(1/3.72) = 1.173,
 * P = 21.4 kPa. */
static void test_paper_example(void)
{
    bc_scaling_law law = bc_scaling_law_default();
    double R = 1.6e-3, G = 172e3, hf = 0.17e-3, P = 0;
    unsigned flags = 0;
    CHECK_OK(bc_scaling_pressure(&law, 0.1 / R, R, G, hf, &P, &flags));
    CHECK_REL(P * R / (G * hf), 1.17, 0.005);
    CHECK_REL(P, 21e3, 0.03);
    CHECK(flags == 0);
    double k;
    CHECK_OK(bc_scaling_curvature(&law, P, R, G, hf, &k, &flags));
    CHECK_REL(k, 0.1 / R, 1e-13);
}

static void test_inversions(void)
{
    bc_scaling_law law = bc_scaling_law_default();
    law.exponent = 3.7385;
    law.prefactor = 0.4871;
    double R = 2.385e-3, G = 7.24e4;
    for (double hf = 5e-5; hf < 5e-4; hf *= 1.7)
        for (double P = 1e3; P < 1e5; P *= 3.1) {
            double k, back, h;
            CHECK_OK(bc_scaling_curvature(&law, P, R, G, hf, &k, NULL));
            CHECK_OK(bc_scaling_pressure(&law, k, R, G, hf, &back, NULL));
            CHECK_REL(back, P, 1e-12);
            CHECK_OK(bc_scaling_membrane(&law, k, P, R, G, &h, NULL));
            CHECK_REL(h, hf, 1e-11);
            /* The paper's form: kappa R = C (P/G)^alpha (R/h_f)^(alpha - 1). */
            CHECK_REL(k * R,
                      law.prefactor * pow(P / G, law.exponent) * pow(R / hf, law.exponent - 1),
                      1e-12);
        }
}

static void test_range_flag(void)
{
    bc_scaling_law law = bc_scaling_law_default();
    unsigned flags = 0;
    double k;
    CHECK_OK(bc_scaling_curvature(&law, 500, 1.6e-3, 172e3, 1.7e-4, &k, &flags));
    CHECK(k * 1.6e-3 < 1e-2);
    CHECK(flags & BC_FLAG_OUTSIDE_FIT);
    flags = 0;
    CHECK_OK(bc_scaling_curvature(&law, 6e4, 1.6e-3, 172e3, 1.7e-4, &k, &flags));
    CHECK(k * 1.6e-3 > 1);
    CHECK(flags & BC_FLAG_OUTSIDE_FIT);
}

/* kappa R^2/h_f depends on P R/(G h_f) alone: scale G and P together, or R and h_f. */
static void test_collapse(void)
{
    bc_scaling_law law = bc_scaling_law_default();
    double k1, k2;
    CHECK_OK(bc_scaling_curvature(&law, 2.1e4, 1.6e-3, 1.72e5, 1.7e-4, &k1, NULL));
    CHECK_OK(bc_scaling_curvature(&law, 2.1e4 * 2.385, 1.6e-3, 1.72e5 * 2.385, 1.7e-4, &k2, NULL));
    CHECK_REL(k2, k1, 1e-14);
    CHECK_OK(bc_scaling_curvature(&law, 2.1e4, 1.6e-3 * 3.3, 1.72e5, 1.7e-4 * 3.3, &k2, NULL));
    CHECK_REL(k2 * 3.3, k1, 1e-13);
}

/* The bending coefficient: kappa_90 / P_90 with kappa_90 L = pi/2. */
static void test_bending_coefficient(void)
{
    bc_scaling_law law = bc_scaling_law_default();
    double c, p90, k;
    CHECK_OK(bc_scaling_bending_coefficient(&law, 0.05, 1.6e-3, 172e3, 1.3e-4, &c, &p90));
    CHECK_OK(bc_scaling_curvature(&law, p90, 1.6e-3, 172e3, 1.3e-4, &k, NULL));
    CHECK_REL(k * 0.05, BC_PI_TEST / 2, 1e-12);
    CHECK_REL(c, k / p90, 1e-15);
}

static void test_errors(void)
{
    bc_scaling_law law = bc_scaling_law_default();
    double v;
    CHECK_STATUS(bc_scaling_curvature(&law, -1, 1e-3, 1e5, 1e-4, &v, NULL), BC_ERR_INVALID);
    CHECK_MESSAGE("pressure = -1 Pa");
    CHECK_STATUS(bc_scaling_curvature(&law, 1e4, 1e-3, 1e5, 2e-3, &v, NULL), BC_ERR_INVALID);
    CHECK_MESSAGE("h_f = 0.002 m");
    law.exponent = 0.9;
    CHECK_STATUS(bc_scaling_curvature(&law, 1e4, 1e-3, 1e5, 1e-4, &v, NULL), BC_ERR_INVALID);
    CHECK_MESSAGE("scaling.exponent = 0.9");
    law = bc_scaling_law_default();
    CHECK_STATUS(bc_scaling_membrane(&law, 1.0, 1e5, 1.6e-3, 172e3, &v, NULL), BC_ERR_INFEASIBLE);
    CHECK_MESSAGE("not less than the radius");
}

int main(void)
{
    RUN(test_paper_example);
    RUN(test_inversions);
    RUN(test_range_flag);
    RUN(test_collapse);
    RUN(test_bending_coefficient);
    RUN(test_errors);
    return test_summary();
}
