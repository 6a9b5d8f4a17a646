/* Deposition (Eq. 1): limits, tabulated values, inverses, unit invariance, errors. */
#include "bubblecast/cast.h"
#include "test.h"

static const double BETA = BC_CAST_BETA_DEFAULT;

/* Ca -> 0: h/R = c (1 - beta c + O(c^2)), c = 1.34 Ca^(2/3): the relative deviation from
 * Bretherton's law is -beta c to within (beta c)^2. */
static void test_small_ca_limit(void)
{
    FILE *csv = test_validation_csv("deposition.csv", "ca,h_over_R,bretherton,saturation");
    for (double ca = 1e-6; ca <= 1e3; ca *= 1.25) {
        double c = BC_CAST_BRETHERTON * pow(ca, 2.0 / 3.0);
        double x = bc_cast_film_thickness(2.385e-3, ca, BETA) / 2.385e-3;
        if (csv)
            fprintf(csv, "%.6g,%.10g,%.10g,%.10g\n", ca, x, c, 1.0 / BETA);
        if (ca < 1e-3) {
            double dev = x / c - 1.0;
            CHECK_ABS(dev, -BETA * c, 1.01 * (BETA * c) * (BETA * c));
        }
    }
    if (csv)
        fclose(csv);
}

/* Ca -> inf: 1/beta - h/R = 1/(beta (1 + beta c)). */
static void test_large_ca_limit(void)
{
    double ca[] = {1e2, 1e4, 1e6, 1e9};
    for (int i = 0; i < 4; i++) {
        double c = BC_CAST_BRETHERTON * pow(ca[i], 2.0 / 3.0);
        double x = bc_cast_film_thickness(1.6e-3, ca[i], BETA) / 1.6e-3;
        CHECK_REL(1.0 / BETA - x, 1.0 / (BETA * (1.0 + BETA * c)), 1e-6);
    }
    CHECK_REL(bc_cast_film_thickness(1.6e-3, INFINITY, BETA), 1.6e-3 / BETA, 1e-15);
}

/* Eq. 1 of the paper, beta = 2.65: Ca = 0.001 .. 10 give 0.0129, 0.0534, 0.164, 0.294, 0.332,
 * 0.356 (3 digits; tests/data/film_thickness_eq1.csv). */
static void test_reference_values(void)
{
    double ca[] = {0.001, 0.01, 0.1, 1, 3, 10};
    double ref[] = {0.0129, 0.0534, 0.164, 0.294, 0.332, 0.356};
    for (int i = 0; i < 6; i++)
        CHECK_ABS(bc_cast_film_thickness(1.0, ca[i], BETA), ref[i], 0.0005 + 0.0005 * ref[i]);
}

static void test_inverse_round_trip(void)
{
    for (double ca = 2.385e-4; ca < 50; ca *= 3.1) {
        double h = bc_cast_film_thickness(3.2e-3, ca, 2.5), back = 0;
        CHECK_OK(bc_cast_capillary_for_film(3.2e-3, h, 2.5, &back));
        CHECK_REL(back, ca, 1e-11);
    }
    double ca = 0;
    CHECK_STATUS(bc_cast_capillary_for_film(2.4e-3, 2.4e-3 / BETA, BETA, &ca), BC_ERR_INFEASIBLE);
    CHECK_MESSAGE("R / beta");
    CHECK_STATUS(bc_cast_capillary_for_film(-2.4e-3, 1e-4, BETA, &ca), BC_ERR_INVALID);
    CHECK_MESSAGE("radius = -0.0024 m");
}

static void test_flow_rate_round_trip(void)
{
    double R = 2.385e-3, mu = 11.3, gamma = 0.0213;
    for (double u = 1e-6; u < 1.0; u *= 4.7) {
        double h = bc_cast_film_thickness(R, mu * u / gamma, BETA);
        double q = bc_cast_flow_rate(R, h, u), back = 0;
        CHECK_REL(q, 3.141592653589793 * (R - h) * (R - h) * u, 1e-15);
        CHECK_OK(bc_cast_speed_for_flow_rate(R, q, mu, gamma, BETA, &back));
        CHECK_REL(back, u, 1e-10);
    }
    double u;
    CHECK_STATUS(bc_cast_speed_for_flow_rate(R, NAN, mu, gamma, BETA, &u), BC_ERR_INVALID);
    CHECK_MESSAGE("flow_rate = nan m^3/s");
}

/* h_i/R depends on Ca alone: scaling R leaves it unchanged. */
static void test_unit_invariance(void)
{
    double base = bc_cast_film_thickness(1.0, 0.37, BETA);
    for (double s = 1e-4; s < 1e3; s *= 7.3)
        CHECK_REL(bc_cast_film_thickness(s, 0.37, BETA) / s, base, 1e-14);
}

static void test_invalid_inputs(void)
{
    CHECK(isnan(bc_cast_film_thickness(-1e-3, 1, BETA)));
    CHECK(isnan(bc_cast_film_thickness(1e-3, NAN, BETA)));
    CHECK(isnan(bc_cast_film_thickness(1e-3, -1, BETA)));
    CHECK(isnan(bc_cast_film_thickness(INFINITY, 1, BETA)));
}

int main(void)
{
    RUN(test_small_ca_limit);
    RUN(test_large_ca_limit);
    RUN(test_reference_values);
    RUN(test_inverse_round_trip);
    RUN(test_flow_rate_round_trip);
    RUN(test_unit_invariance);
    RUN(test_invalid_inputs);
    return test_summary();
}
