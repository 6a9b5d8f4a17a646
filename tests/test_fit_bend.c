/* The scaling law's fit to measured curvatures (exp_calibrate.h) against data drawn from the
 * law itself (Jones et al., Nature 599, 229, 2021, Eq. 3, its C = 0.52 and alpha = 3.72):
 * exact data give the law back to rounding; data with a known lognormal scatter give
 * estimates whose standard errors cover the truth as often as they should (68% within one,
 * 95% within two, over 400 draws); rows outside the law's range are left out and said so;
 * G alone is recovered at the law's C and alpha; bad rows are named. */
#include "bubblecast/bubblecast.h"

#include "test.h"

#include <cjson/cJSON.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#define C_TRUE 0.52
#define ALPHA_TRUE 3.72
#define G_TRUE 172e3
#define R_TRUE 1.6e-3

enum { PER = 10, THICK = 3, ROWS = PER * THICK };

static const double k_hf[THICK] = {130e-6, 165e-6, 273e-6};

/* Rows of the three membranes at pressures spread over kappa R = 0.02 to 0.8, their
 * curvatures from the law times exp(sigma N(0, 1)). */
static void draw(gsl_rng *rng, double sigma, double *p, double *k, double *h)
{
    bc_scaling_law law = bc_scaling_law_default();
    for (int t = 0; t < THICK; t++)
        for (int i = 0; i < PER; i++) {
            int j = t * PER + i;
            double kr = 0.02 * pow(0.8 / 0.02, i / (PER - 1.0));
            double hf = k_hf[t];
            /* the pressure of that kappa R on the exact law */
            CHECK_OK(bc_scaling_pressure(&law, kr / R_TRUE, R_TRUE, G_TRUE, hf, &p[j], NULL));
            k[j] = kr / R_TRUE * (rng ? exp(sigma * gsl_ran_ugaussian(rng)) : 1.0);
            h[j] = hf;
        }
}

static bc_exp_fit_bend_def def_of(const double *p, const double *k, const double *h, int n)
{
    bc_exp_fit_bend_def d;
    bc_exp_fit_bend_def_init(&d);
    d.count = n;
    d.pressure = p;
    d.kappa = k;
    d.h_f = h;
    d.radius_all = R_TRUE;
    d.shear_modulus_all = G_TRUE;
    return d;
}

static void test_exact_data_give_the_law_back(void)
{
    double p[ROWS], k[ROWS], h[ROWS];
    draw(NULL, 0, p, k, h);
    bc_exp_fit_bend_def d = def_of(p, k, h, ROWS);
    bc_exp_fit_bend_result *r = NULL;
    CHECK_OK(bc_exp_fit_bend_run(&d, NULL, &r));
    CHECK(r && r->used == ROWS && r->dof == ROWS - 2 && r->flags == 0);
    CHECK_REL(r->prefactor, C_TRUE, 1e-11);
    CHECK_REL(r->exponent, ALPHA_TRUE, 1e-12);
    CHECK(r->rms_log_residual < 1e-12 && r->exponent_se < 1e-10);
    for (int i = 0; i < ROWS; i++)
        CHECK_REL(r->y[i], C_TRUE * pow(r->x[i], ALPHA_TRUE), 1e-12);
    bc_exp_fit_bend_destroy(r);
}

/* Over 400 draws of 30 rows with a 5% lognormal scatter: the fraction of the estimates within
 * one and two standard errors of the truth. Student's t with 28 degrees of freedom gives
 * 0.674 and 0.945; with 400 draws the binomial spread is 0.023 and 0.011, so the checks
 * allow 3 of them. */
static void test_standard_errors_cover_the_truth(void)
{
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 20211111);
    enum { DRAWS = 400 };
    int a1 = 0, a2 = 0, c1 = 0, c2 = 0;
    double mean_alpha = 0;
    for (int t = 0; t < DRAWS; t++) {
        double p[ROWS], k[ROWS], h[ROWS];
        draw(rng, 0.05, p, k, h);
        bc_exp_fit_bend_def d = def_of(p, k, h, ROWS);
        d.law.fit_kappa_r_min = 0; /* the scatter may push a row out of [1e-2, 1] */
        d.law.fit_kappa_r_max = 10;
        bc_exp_fit_bend_result *r = NULL;
        CHECK_OK(bc_exp_fit_bend_run(&d, NULL, &r));
        if (!r)
            break;
        double ea = fabs(r->exponent - ALPHA_TRUE) / r->exponent_se;
        double ec = fabs(r->prefactor - C_TRUE) / r->prefactor_se;
        a1 += ea <= 1, a2 += ea <= 2, c1 += ec <= 1, c2 += ec <= 2;
        mean_alpha += r->exponent / DRAWS;
        bc_exp_fit_bend_destroy(r);
    }
    gsl_rng_free(rng);
    printf("  coverage over %d draws: alpha %.3f (1 se), %.3f (2 se); C %.3f, %.3f; mean "
           "alpha %.4f\n", DRAWS, a1 / (double)DRAWS, a2 / (double)DRAWS, c1 / (double)DRAWS,
           c2 / (double)DRAWS, mean_alpha);
    CHECK_ABS(a1 / (double)DRAWS, 0.674, 3 * 0.023);
    CHECK_ABS(a2 / (double)DRAWS, 0.945, 3 * 0.011);
    CHECK_ABS(c1 / (double)DRAWS, 0.674, 3 * 0.023);
    CHECK_ABS(c2 / (double)DRAWS, 0.945, 3 * 0.011);
    /* unbiased: the mean within 3 standard errors of the mean (se of one fit ~ 0.03) */
    CHECK_ABS(mean_alpha, ALPHA_TRUE, 3 * 0.03 / sqrt(DRAWS) * 2);
}

/* Given standard errors weigh the rows (a lab's percentage error on each measured kappa),
 * and the chi^2 per degree of freedom says whether they were right: chi^2_28 / 28 has mean 1
 * and spread 0.27, so over 200 draws the mean is 1 within 0.019 (the check allows 4 of
 * them); the noisy rows weigh less, so alpha's error is near that of the quiet rows alone. */
static void test_given_errors_weigh_the_rows(void)
{
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 7);
    enum { DRAWS = 200 };
    double mean_chi2 = 0, mean_se = 0;
    int within = 0;
    for (int t = 0; t < DRAWS; t++) {
        double p[ROWS], k[ROWS], h[ROWS], se[ROWS];
        draw(NULL, 0, p, k, h);
        for (int i = 0; i < ROWS; i++) {
            double s = i % 2 ? 0.02 : 0.2; /* every other row ten times noisier */
            k[i] *= exp(s * gsl_ran_ugaussian(rng));
            se[i] = s * k[i];
        }
        bc_exp_fit_bend_def d = def_of(p, k, h, ROWS);
        d.law.fit_kappa_r_min = 0;
        d.law.fit_kappa_r_max = 10;
        d.kappa_se = se;
        bc_exp_fit_bend_result *r = NULL;
        CHECK_OK(bc_exp_fit_bend_run(&d, NULL, &r));
        if (!r)
            break;
        CHECK(r->weighted);
        mean_chi2 += r->chi2_dof / DRAWS;
        mean_se += r->exponent_se / DRAWS;
        within += fabs(r->exponent - ALPHA_TRUE) <= 2 * r->exponent_se;
        bc_exp_fit_bend_destroy(r);
    }
    gsl_rng_free(rng);
    printf("  given errors: mean chi2/dof %.3f, mean se(alpha) %.4f, %.3f within 2 se\n",
           mean_chi2, mean_se, within / (double)DRAWS);
    CHECK_ABS(mean_chi2, 1.0, 4 * 0.019);
    CHECK_ABS(within / (double)DRAWS, 0.954, 4 * 0.015);
}

static void test_rows_outside_the_range_left_out(void)
{
    double p[ROWS + 2], k[ROWS + 2], h[ROWS + 2];
    draw(NULL, 0, p, k, h);
    /* a barely bent row (kappa R = 1e-3) and a ballooned one (kappa R = 2, far off the law) */
    p[ROWS] = 2e3, k[ROWS] = 1e-3 / R_TRUE, h[ROWS] = 165e-6;
    p[ROWS + 1] = 30e3, k[ROWS + 1] = 2 / R_TRUE, h[ROWS + 1] = 165e-6;
    bc_exp_fit_bend_def d = def_of(p, k, h, ROWS + 2);
    bc_exp_fit_bend_result *r = NULL;
    CHECK_OK(bc_exp_fit_bend_run(&d, NULL, &r));
    CHECK(r && r->used == ROWS && !r->kept[ROWS] && !r->kept[ROWS + 1]);
    CHECK(r && (r->flags & BC_FLAG_OUTSIDE_FIT) && strstr(r->message, "2 of 32 rows left out"));
    if (r)
        CHECK_REL(r->exponent, ALPHA_TRUE, 1e-12);
    bc_exp_fit_bend_destroy(r);
}

static void test_shear_modulus_alone(void)
{
    double p[ROWS], k[ROWS], h[ROWS];
    draw(NULL, 0, p, k, h);
    bc_exp_fit_bend_def d = def_of(p, k, h, ROWS);
    d.fit = BC_FIT_BEND_SHEAR_MODULUS;
    d.shear_modulus_all = NAN; /* unknown: fitted */
    bc_exp_fit_bend_result *r = NULL;
    CHECK_OK(bc_exp_fit_bend_run(&d, NULL, &r));
    if (r) {
        CHECK_REL(r->shear_modulus, G_TRUE, 1e-12);
        CHECK(r->dof == ROWS - 1 && r->prefactor == C_TRUE && r->exponent == ALPHA_TRUE);
        CHECK_REL(r->x[3], p[3] * R_TRUE / (G_TRUE * h[3]), 1e-12);
    }
    bc_exp_fit_bend_destroy(r);
    /* with 5% scatter: within 3 standard errors, and the error near 0.05/(alpha sqrt(N)) */
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 3);
    draw(rng, 0.05, p, k, h);
    gsl_rng_free(rng);
    d.law.fit_kappa_r_max = 10;
    CHECK_OK(bc_exp_fit_bend_run(&d, NULL, &r));
    if (r) {
        CHECK(fabs(r->shear_modulus - G_TRUE) < 3 * r->shear_modulus_se);
        CHECK_REL(r->shear_modulus_se / r->shear_modulus, 0.05 / (ALPHA_TRUE * sqrt(ROWS)), 0.4);
    }
    bc_exp_fit_bend_destroy(r);
}

static void test_bad_input_named(void)
{
    double p[ROWS], k[ROWS], h[ROWS];
    draw(NULL, 0, p, k, h);
    bc_exp_fit_bend_result *r = (void *)1;
    bc_exp_fit_bend_def d = def_of(p, k, h, ROWS);
    d.count = 0;
    CHECK_STATUS(bc_exp_fit_bend_run(&d, NULL, &r), BC_ERR_INVALID);
    CHECK(r == NULL);
    CHECK_MESSAGE("0 rows");
    d = def_of(p, k, h, ROWS);
    k[4] = -1;
    CHECK_STATUS(bc_exp_fit_bend_run(&d, NULL, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("row 5: kappa = -1 1/m");
    k[4] = 1;
    d.h_f = NULL;
    CHECK_STATUS(bc_exp_fit_bend_run(&d, NULL, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("h_f: not given");
    d.h_f_all = 165e-6;
    d.radius_all = -1;
    CHECK_STATUS(bc_exp_fit_bend_run(&d, NULL, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("radius = -1000 mm");
    /* one pressure and one membrane: alpha has nothing to be fitted on */
    double pp[4] = {10e3, 10e3, 10e3, 10e3}, kk[4] = {10, 11, 9, 10};
    d = def_of(pp, kk, NULL, 4);
    d.h_f_all = 165e-6;
    CHECK_STATUS(bc_exp_fit_bend_run(&d, NULL, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("the exponent cannot be fitted");
    /* too few rows in the law's range */
    double kb[4] = {1e3, 1e3, 1e3, 1e3};
    d.kappa = kb;
    CHECK_STATUS(bc_exp_fit_bend_run(&d, NULL, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("0 of 4 rows have kappa R in the law's range");
}

static void test_json_and_law_file(void)
{
    double p[ROWS], k[ROWS], h[ROWS];
    draw(NULL, 0, p, k, h);
    bc_exp_fit_bend_def d = def_of(p, k, h, ROWS);
    bc_exp_fit_bend_result *r = NULL;
    CHECK_OK(bc_exp_fit_bend_run(&d, NULL, &r));
    char *text = bc_exp_fit_bend_json(r), *law = bc_exp_fit_bend_law_json(r);
    cJSON *j = text ? cJSON_Parse(text) : NULL, *l = law ? cJSON_Parse(law) : NULL;
    CHECK(j && l);
    if (j && l) {
        CHECK_REL(cJSON_GetObjectItem(j, "exponent")->valuedouble, r->exponent, 0);
        CHECK(cJSON_GetArraySize(cJSON_GetObjectItem(cJSON_GetObjectItem(j, "points"), "x")) ==
              ROWS);
        CHECK(strcmp(cJSON_GetObjectItem(l, "model")->valuestring, "scaling") == 0);
        CHECK_REL(cJSON_GetObjectItem(l, "prefactor")->valuedouble, r->prefactor, 0);
        CHECK(cJSON_GetArraySize(cJSON_GetObjectItem(l, "fit_kappa_r")) == 2);
    }
    cJSON_Delete(j);
    cJSON_Delete(l);
    bc_io_free(text);
    bc_io_free(law);
    bc_exp_fit_bend_destroy(r);
}

int main(void)
{
    RUN(test_exact_data_give_the_law_back);
    RUN(test_standard_errors_cover_the_truth);
    RUN(test_given_errors_weigh_the_rows);
    RUN(test_rows_outside_the_range_left_out);
    RUN(test_shear_modulus_alone);
    RUN(test_bad_input_named);
    RUN(test_json_and_law_file);
    return test_summary();
}
