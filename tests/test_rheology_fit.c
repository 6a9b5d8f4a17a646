/* Fit of mu(t) = mu0 (1 - t/tau_c)^(-n): exact recovery from noiseless data, recovery
 * within the reported standard errors from noisy data, the standard errors against the
 * scatter of repeated fits, the sample table of tests/data, and every error path. */
#include "bubblecast/material.h"

#include "test.h"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <stdbool.h>

static const double MU0 = 7.1, TAU = 900.0, N_EXP = 2.0;

static double law(double t) { return MU0 * pow(1 - t / TAU, -N_EXP); }

/* 40 samples from mixing to 780 s, where mu has risen about 56-fold. */
enum { POINTS = 40 };
static void sample_times(double *t)
{
    for (int i = 0; i < POINTS; i++)
        t[i] = 20.0 * i;
}

static void test_exact_data(void)
{
    double t[POINTS], mu[POINTS];
    sample_times(t);
    for (int i = 0; i < POINTS; i++)
        mu[i] = law(t[i]);
    bc_rheology_fit_def def = bc_rheology_fit_def_default();
    bc_rheology_fit_result r;
    CHECK_OK(bc_rheology_fit(t, mu, POINTS, &def, &r));
    CHECK_REL(r.mu0, MU0, 1e-8);
    CHECK_REL(r.tau_c, TAU, 1e-8);
    CHECK_REL(r.n, N_EXP, 1e-8);
    CHECK(r.rms_log_residual < 1e-12);
    CHECK(r.points == POINTS);
    CHECK(r.iterations > 0 && r.iterations <= def.max_iterations);
    CHECK(r.status == BC_OK);
    fprintf(stderr, "  exact: relative errors mu0 %.2g, tau_c %.2g, n %.2g (%d iterations)\n",
            fabs(r.mu0 / MU0 - 1), fabs(r.tau_c / TAU - 1), fabs(r.n / N_EXP - 1), r.iterations);

    /* A user's starting point instead of the profile scan. */
    def.tau_c_guess = 1500;
    def.n_guess = 1.2;
    CHECK_OK(bc_rheology_fit(t, mu, POINTS, &def, &r));
    CHECK_REL(r.tau_c, TAU, 1e-8);
    CHECK_REL(r.n, N_EXP, 1e-8);

    /* The order of the points does not matter. */
    double tr[POINTS], mur[POINTS];
    for (int i = 0; i < POINTS; i++) {
        tr[i] = t[(i * 17) % POINTS];
        mur[i] = mu[(i * 17) % POINTS];
    }
    CHECK_OK(bc_rheology_fit(tr, mur, POINTS, NULL, &r));
    CHECK_REL(r.tau_c, TAU, 1e-8);
}

/* Time in minutes and viscosity in mPa s: tau_c comes out in minutes, mu0 in mPa s, n
 * unchanged (unit invariance of the fit). */
static void test_unit_invariance(void)
{
    double t[POINTS], mu[POINTS], tm[POINTS], mum[POINTS];
    sample_times(t);
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 2385);
    for (int i = 0; i < POINTS; i++) {
        mu[i] = law(t[i]) * exp(gsl_ran_gaussian(rng, 0.02));
        tm[i] = t[i] / 60;
        mum[i] = mu[i] * 1e3;
    }
    gsl_rng_free(rng);
    bc_rheology_fit_result a, b;
    CHECK_OK(bc_rheology_fit(t, mu, POINTS, NULL, &a));
    CHECK_OK(bc_rheology_fit(tm, mum, POINTS, NULL, &b));
    CHECK_REL(b.tau_c * 60, a.tau_c, 1e-7);
    CHECK_REL(b.mu0 * 1e-3, a.mu0, 1e-7);
    CHECK_REL(b.n, a.n, 1e-7);
    CHECK_REL(b.n_se, a.n_se, 1e-5);
    CHECK_REL(b.rms_log_residual, a.rms_log_residual, 1e-9);
}

/* 2% lognormal noise: one fit within 3 standard errors; over 200 fits the mean reported
 * standard error matches the observed scatter within 25%, and about 95% of the fits lie
 * within 2 of their standard errors of the truth. */
static void test_noisy_data(void)
{
    enum { REPS = 200 };
    const double sigma = 0.02;
    double t[POINTS], mu[POINTS];
    sample_times(t);
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 20211117);
    const double truth[3] = {MU0, TAU, N_EXP};
    const char *names[3] = {"mu0", "tau_c", "n"};
    double sum[3] = {0}, sum2[3] = {0}, se_sum[3] = {0};
    int within2[3] = {0}, failures = 0;
    for (int rep = 0; rep < REPS; rep++) {
        for (int i = 0; i < POINTS; i++)
            mu[i] = law(t[i]) * exp(gsl_ran_gaussian(rng, sigma));
        bc_rheology_fit_result r;
        if (bc_rheology_fit(t, mu, POINTS, NULL, &r) != BC_OK) {
            failures++;
            continue;
        }
        double v[3] = {r.mu0, r.tau_c, r.n}, se[3] = {r.mu0_se, r.tau_c_se, r.n_se};
        for (int k = 0; k < 3; k++) {
            sum[k] += v[k];
            sum2[k] += v[k] * v[k];
            se_sum[k] += se[k];
            within2[k] += fabs(v[k] - truth[k]) <= 2 * se[k];
            if (rep == 0)
                CHECK(fabs(v[k] - truth[k]) <= 3 * se[k]);
        }
        if (rep == 0) {
            fprintf(stderr,
                    "  one fit: mu0 %.4f +- %.4f, tau_c %.2f +- %.2f, n %.4f +- %.4f, "
                    "rms %.4f\n",
                    r.mu0, r.mu0_se, r.tau_c, r.tau_c_se, r.n, r.n_se, r.rms_log_residual);
            CHECK_REL(r.rms_log_residual, sigma, 0.3);
        }
    }
    gsl_rng_free(rng);
    CHECK(failures == 0);
    int ok = REPS - failures;
    for (int k = 0; k < 3; k++) {
        double mean = sum[k] / ok;
        double sd = sqrt((sum2[k] - ok * mean * mean) / (ok - 1));
        double se = se_sum[k] / ok;
        fprintf(stderr,
                "  %-5s mean %.5g (truth %.5g), scatter %.4g, mean SE %.4g, ratio "
                "%.3f, within 2 SE %d/%d\n",
                names[k], mean, truth[k], sd, se, se / sd, within2[k], ok);
        CHECK_REL(se, sd, 0.25);
        /* The bias of the mean is small against the scatter of one fit. */
        CHECK(fabs(mean - truth[k]) < 0.3 * sd);
        CHECK(within2[k] >= (int)(0.90 * ok));
    }
}

/* The sample table shipped for users and the CLI test: tau_c close to 900 s. */
static void test_sample_table(void)
{
    const char *root = getenv("BC_SOURCE_DIR");
    char path[1024];
    snprintf(path, sizeof path, "%s/tests/data/rheology_vps32_synthetic.csv", root ? root : "..");
    FILE *f = fopen(path, "r");
    if (!f) {
        T_FAIL("cannot open %s (set BC_SOURCE_DIR to the source tree)", path);
        return;
    }
    double t[64], mu[64];
    int n = 0;
    char line[256];
    bool header = false;
    while (fgets(line, sizeof line, f) && n < 64) {
        if (line[0] == '#')
            continue;
        if (!header) {
            CHECK(strncmp(line, "time_s,viscosity_Pa_s", 21) == 0);
            header = true;
            continue;
        }
        if (sscanf(line, "%lf,%lf", &t[n], &mu[n]) == 2)
            n++;
    }
    fclose(f);
    CHECK(n == 25);
    bc_rheology_fit_result r;
    CHECK_OK(bc_rheology_fit(t, mu, n, NULL, &r));
    fprintf(stderr, "  sample table: mu0 %.4f +- %.4f, tau_c %.2f +- %.2f, n %.4f +- %.4f\n", r.mu0,
            r.mu0_se, r.tau_c, r.tau_c_se, r.n, r.n_se);
    CHECK(fabs(r.tau_c - TAU) <= 3 * r.tau_c_se);
    CHECK_REL(r.tau_c, TAU, 0.01);
    CHECK_REL(r.mu0, MU0, 0.02);
    CHECK_REL(r.n, N_EXP, 0.05);
}

static void test_errors(void)
{
    double t[6] = {0, 100, 200, 300, 400, 500};
    double mu[6] = {7.1, 8.2, 9.8, 12.0, 15.4, 20.9};
    bc_rheology_fit_result r;
    CHECK_STATUS(bc_rheology_fit(t, mu, 3, NULL, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("3 points: needs >= 4");
    CHECK(isnan(r.mu0) && r.status == BC_ERR_INVALID && r.points == 3);

    double tn[6] = {0, 100, -200, 300, 400, 500};
    CHECK_STATUS(bc_rheology_fit(tn, mu, 6, NULL, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("t[2] = -200 s");
    double tnan[6] = {0, 100, 200, NAN, 400, 500};
    CHECK_STATUS(bc_rheology_fit(tnan, mu, 6, NULL, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("t[3] = nan s");
    double mz[6] = {7.1, 8.2, 0, 12.0, 15.4, 20.9};
    CHECK_STATUS(bc_rheology_fit(t, mz, 6, NULL, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("mu[2] = 0 Pa s");
    double minf[6] = {7.1, 8.2, 9.8, INFINITY, 15.4, 20.9};
    CHECK_STATUS(bc_rheology_fit(t, minf, 6, NULL, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("mu[3] = inf Pa s");
    double tsame[6] = {100, 100, 200, 200, 100, 200};
    CHECK_STATUS(bc_rheology_fit(tsame, mu, 6, NULL, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("2 distinct values");
    /* three times within 7 s of one another at 10 h and a falling viscosity: the best fit
     * runs off to mu0 = 0 with n ~ 1e6, a law no material takes (a table the fuzzer made) */
    double tfew[4] = {10.05 * 3600, 10.078 * 3600, 10 * 3600, 10 * 3600};
    double mfew[4] = {78.002, 0.8, 0.016, 0.010};
    int sf = bc_rheology_fit(tfew, mfew, 4, NULL, &r);
    CHECK(sf != BC_OK);
    CHECK(sf != BC_OK && strstr(bc_last_error(), "rheology fit") != NULL);
    printf("  a table of near-equal times: %s\n", bc_last_error());
    CHECK_STATUS(bc_rheology_fit(NULL, mu, 6, NULL, &r), BC_ERR_INVALID);
    CHECK_STATUS(bc_rheology_fit(t, mu, 6, NULL, NULL), BC_ERR_INVALID);

    bc_rheology_fit_def def = bc_rheology_fit_def_default();
    def.tau_c_guess = 450;
    CHECK_STATUS(bc_rheology_fit(t, mu, 6, &def, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("tau_c_guess = 450 s: must be > 500 s");
    def = bc_rheology_fit_def_default();
    def.max_iterations = 0;
    CHECK_STATUS(bc_rheology_fit(t, mu, 6, &def, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("max_iterations = 0");
    def = bc_rheology_fit_def_default();
    def.tolerance = NAN;
    CHECK_STATUS(bc_rheology_fit(t, mu, 6, &def, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("tolerance = nan");

    /* Too few iterations: no convergence, and the result still carries the last iterate
     * and its statistics. */
    double tt[POINTS], mm[POINTS];
    sample_times(tt);
    for (int i = 0; i < POINTS; i++)
        mm[i] = law(tt[i]) * (1 + 0.02 * sin(1.3 * i));
    def = bc_rheology_fit_def_default();
    def.tau_c_guess = 5000;
    def.n_guess = 0.5;
    def.max_iterations = 1;
    CHECK_STATUS(bc_rheology_fit(tt, mm, POINTS, &def, &r), BC_ERR_NO_CONVERGENCE);
    CHECK_MESSAGE("no convergence in 1 iterations");
    CHECK(r.status == BC_ERR_NO_CONVERGENCE);
    CHECK(r.iterations == 1);
    CHECK(isfinite(r.tau_c) && r.tau_c > tt[POINTS - 1]);
    CHECK(isfinite(r.rms_log_residual) && r.rms_log_residual > 0);

    /* A viscosity that falls with time has no curing time. */
    double fall[6];
    for (int i = 0; i < 6; i++)
        fall[i] = 20.0 * pow(1 - t[i] / 900, 1.5);
    int s = bc_rheology_fit(t, fall, 6, NULL, &r);
    CHECK(s == BC_ERR_INFEASIBLE || s == BC_ERR_NO_CONVERGENCE);
    CHECK(r.status == s);
    CHECK(strstr(bc_last_error(), "rheology fit") != NULL);
}

int main(void)
{
    RUN(test_exact_data);
    RUN(test_unit_invariance);
    RUN(test_noisy_data);
    RUN(test_sample_table);
    RUN(test_errors);
    return test_summary();
}
