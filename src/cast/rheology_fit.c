/* Fit of the curing law to a rheometer's viscosity-time table.
 *
 * Model (Jones et al., Nature 599, 229, 2021, main text and SI S3.1):
 *     mu(t) = mu0 (1 - t/tau_c)^(-n),  so  ln mu = ln mu0 - n ln(1 - t/tau_c),
 * t from mixing [s], mu [Pa s]. Fitting ln mu rather than mu weights every point by its
 * relative error, which is how a rheometer's error behaves over the two or three decades
 * the viscosity climbs before the gel point.
 *
 * Unknowns x = (a, q, n) with mu0 = exp(a) and tau_c = t_max + exp(q): mu0 > 0 and
 * tau_c > max t hold for every x, so the solver never meets the singularity. Residuals
 * and their analytic Jacobian (z_i = -ln(1 - t_i/tau_c)):
 *     r_i = a + n z_i - ln mu_i
 *     dr_i/da = 1,  dr_i/dn = z_i,
 *     dr_i/dq = (dr_i/dtau_c) (tau_c - t_max),  dr_i/dtau_c = -n t_i / (tau_c (tau_c - t_i)).
 * Solved by GSL's trust-region Levenberg-Marquardt (gsl_multifit_nlinear, Gauss-Newton
 * model, More scaling).
 *
 * Starting guess: for a fixed tau_c the model is linear in (a, n), so the profile of the
 * residual sum of squares S(tau_c) is cheap. It is scanned on a logarithmic grid of
 * tau_c - t_max from 1e-3 t_max to 1e3 t_max; the solver starts from the (up to three)
 * deepest local minima and the best converged result is kept.
 *
 * Standard errors: with J at the solution and s^2 = S / (N - 3) the residual variance,
 * cov(x) = s^2 (J^T J)^-1 (gsl_multifit_nlinear_covar), then by the delta method
 * se(mu0) = mu0 se(a), se(tau_c) = (tau_c - t_max) se(q), se(n) = se(n). They assume
 * independent, equal relative errors and are linearised: trust them when they are small
 * compared with the values (a few percent), which needs data well into the rise of mu.
 *
 * A best fit with n <= 0 (a viscosity that does not grow) is reported as infeasible: the
 * law has no curing time then. */
#include "bubblecast/material.h"

#include "core/core.h"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>

#include <math.h>
#include <string.h>

enum { PARAMS = 3, GRID = 61, STARTS = 3 };

typedef struct fit_data {
    const double *t;
    const double *lnmu;
    size_t n;
    double t_max;
} fit_data;

bc_rheology_fit_def bc_rheology_fit_def_default(void)
{
    return (bc_rheology_fit_def){
        .tau_c_guess = 0,
        .n_guess = 2,
        .max_iterations = 200,
        .tolerance = 1e-10,
    };
}

static double cure_time(const fit_data *d, double q) { return d->t_max + exp(q); }

static int residuals(const gsl_vector *x, void *params, gsl_vector *f)
{
    const fit_data *d = params;
    double a = gsl_vector_get(x, 0), q = gsl_vector_get(x, 1), n = gsl_vector_get(x, 2);
    double tau = cure_time(d, q);
    if (!isfinite(tau) || !isfinite(a) || !isfinite(n))
        return GSL_EDOM;
    for (size_t i = 0; i < d->n; i++)
        gsl_vector_set(f, i, a - n * log1p(-d->t[i] / tau) - d->lnmu[i]);
    return GSL_SUCCESS;
}

static int jacobian(const gsl_vector *x, void *params, gsl_matrix *jac)
{
    const fit_data *d = params;
    double q = gsl_vector_get(x, 1), n = gsl_vector_get(x, 2);
    double tau = cure_time(d, q);
    double dtau_dq = tau - d->t_max;
    if (!isfinite(tau) || !isfinite(n))
        return GSL_EDOM;
    for (size_t i = 0; i < d->n; i++) {
        double t = d->t[i];
        gsl_matrix_set(jac, i, 0, 1.0);
        gsl_matrix_set(jac, i, 1, -n * t / (tau * (tau - t)) * dtau_dq);
        gsl_matrix_set(jac, i, 2, -log1p(-t / tau));
    }
    return GSL_SUCCESS;
}

/* Linear least squares in (a, n) at a fixed tau_c; returns the residual sum of squares. */
static double profile_fit(const fit_data *d, double tau, double *a, double *n)
{
    double zbar = 0, ybar = 0;
    for (size_t i = 0; i < d->n; i++) {
        zbar += -log1p(-d->t[i] / tau);
        ybar += d->lnmu[i];
    }
    zbar /= (double)d->n;
    ybar /= (double)d->n;
    double szz = 0, szy = 0;
    for (size_t i = 0; i < d->n; i++) {
        double z = -log1p(-d->t[i] / tau) - zbar;
        szz += z * z;
        szy += z * (d->lnmu[i] - ybar);
    }
    *n = szz > 0 ? szy / szz : 0;
    *a = ybar - *n * zbar;
    double ssr = 0;
    for (size_t i = 0; i < d->n; i++) {
        double r = *a - *n * log1p(-d->t[i] / tau) - d->lnmu[i];
        ssr += r * r;
    }
    return ssr;
}

typedef struct start {
    double x[PARAMS];
    double ssr;
} start;

/* The deepest local minima of the profile S(tau_c) on the grid, best first. */
static int profile_starts(const fit_data *d, start *out)
{
    double ssr[GRID], a[GRID], n[GRID], q[GRID];
    for (int k = 0; k < GRID; k++) {
        double ratio = pow(10.0, -3.0 + 6.0 * k / (GRID - 1));
        q[k] = log(ratio * d->t_max);
        ssr[k] = profile_fit(d, cure_time(d, q[k]), &a[k], &n[k]);
    }
    int count = 0;
    for (int k = 0; k < GRID; k++) {
        bool left = (k == 0) || ssr[k] <= ssr[k - 1];
        bool right = (k == GRID - 1) || ssr[k] <= ssr[k + 1];
        if (!(left && right) || !isfinite(ssr[k]))
            continue;
        start s = {{a[k], q[k], n[k]}, ssr[k]};
        int pos = count < STARTS ? count : STARTS;
        while (pos > 0 && out[pos - 1].ssr > s.ssr) {
            if (pos < STARTS)
                out[pos] = out[pos - 1];
            pos--;
        }
        if (pos < STARTS) {
            out[pos] = s;
            if (count < STARTS)
                count++;
        }
    }
    return count;
}

typedef struct attempt {
    double x[PARAMS];
    double ssr;
    int iterations;
    int gsl_status;
} attempt;

static void solve(gsl_multifit_nlinear_workspace *w, gsl_multifit_nlinear_fdf *fdf,
                  const double *x0, const bc_rheology_fit_def *def, attempt *out)
{
    double x0_copy[PARAMS];
    memcpy(x0_copy, x0, sizeof x0_copy);
    gsl_vector_view xv = gsl_vector_view_array(x0_copy, PARAMS);
    /* The gradient test is kept far below the step test: on exact data it would otherwise
     * stop the iteration while the parameters still move at 1e-6. */
    const double gtol = 1e-15, ftol = 0;
    int info = 0;
    int status = gsl_multifit_nlinear_init(&xv.vector, fdf, w);
    if (status == GSL_SUCCESS)
        status = gsl_multifit_nlinear_driver((size_t)def->max_iterations, def->tolerance, gtol,
                                             ftol, NULL, NULL, &info, w);
    const gsl_vector *x = gsl_multifit_nlinear_position(w);
    const gsl_vector *f = gsl_multifit_nlinear_residual(w);
    for (int k = 0; k < PARAMS; k++)
        out->x[k] = gsl_vector_get(x, (size_t)k);
    double norm = gsl_blas_dnrm2(f);
    out->ssr = norm * norm;
    out->iterations = (int)gsl_multifit_nlinear_niter(w);
    out->gsl_status = status;
}

static void fill_values(const fit_data *d, const double *x, bc_rheology_fit_result *out)
{
    out->mu0 = exp(x[0]);
    out->tau_c = cure_time(d, x[1]);
    out->n = x[2];
}

/* Standard errors from the Jacobian at x, scaled by the residual variance. */
static int standard_errors(const fit_data *d, gsl_multifit_nlinear_fdf *fdf, const double *x,
                           double ssr, bc_rheology_fit_result *out)
{
    gsl_matrix *jac = gsl_matrix_alloc(d->n, PARAMS);
    gsl_matrix *cov = gsl_matrix_alloc(PARAMS, PARAMS);
    if (!jac || !cov) {
        gsl_matrix_free(jac);
        gsl_matrix_free(cov);
        return bc_error(BC_ERR_NOMEM, "rheology fit: out of memory for the covariance");
    }
    double xc[PARAMS];
    memcpy(xc, x, sizeof xc);
    gsl_vector_view xv = gsl_vector_view_array(xc, PARAMS);
    int status = fdf->df(&xv.vector, fdf->params, jac);
    if (status == GSL_SUCCESS)
        status = gsl_multifit_nlinear_covar(jac, 0.0, cov);
    double s2 = ssr / (double)(d->n - PARAMS);
    double var[PARAMS];
    for (int k = 0; k < PARAMS; k++)
        var[k] = s2 * gsl_matrix_get(cov, (size_t)k, (size_t)k);
    gsl_matrix_free(jac);
    gsl_matrix_free(cov);
    if (status != GSL_SUCCESS || !(var[0] >= 0 && var[1] >= 0 && var[2] >= 0) ||
        !isfinite(var[0] + var[1] + var[2]))
        return bc_error(BC_ERR_SINGULAR,
                        "rheology fit: the covariance of (mu0, tau_c, n) is singular: the "
                        "data do not determine all three parameters");
    out->mu0_se = out->mu0 * sqrt(var[0]);
    out->tau_c_se = (out->tau_c - d->t_max) * sqrt(var[1]);
    out->n_se = sqrt(var[2]);
    return BC_OK;
}

static int validate(const double *t, const double *mu, int count, const bc_rheology_fit_def *def,
                    double *t_max)
{
    if (count < 4)
        return bc_error(BC_ERR_INVALID, "rheology fit: %d points: needs >= 4 for three parameters",
                        count);
    if (!t || !mu)
        return bc_error(BC_ERR_INVALID, "rheology fit: NULL time or viscosity array");
    double lo = INFINITY, hi = -INFINITY;
    int distinct = 0;
    for (int i = 0; i < count; i++) {
        if (!(isfinite(t[i]) && t[i] >= 0))
            return bc_error(BC_ERR_INVALID, "t[%d] = %g s: must be finite and >= 0", i, t[i]);
        if (!(isfinite(mu[i]) && mu[i] > 0))
            return bc_error(BC_ERR_INVALID, "mu[%d] = %g Pa s: must be finite and > 0", i, mu[i]);
        bool seen = false;
        for (int j = 0; j < i && !seen && distinct < PARAMS; j++)
            seen = (t[j] == t[i]);
        if (!seen && distinct < PARAMS)
            distinct++;
        lo = t[i] < lo ? t[i] : lo;
        hi = t[i] > hi ? t[i] : hi;
    }
    if (distinct < PARAMS)
        return bc_error(BC_ERR_INVALID,
                        "rheology fit: the times take %d distinct values: needs >= 3 "
                        "(t from %g to %g s)",
                        distinct, lo, hi);
    *t_max = hi;
    if (!isfinite(def->n_guess))
        return bc_error(BC_ERR_INVALID, "n_guess = %g: must be finite", def->n_guess);
    if (!isfinite(def->tau_c_guess))
        return bc_error(BC_ERR_INVALID, "tau_c_guess = %g s: must be finite (<= 0 to guess)",
                        def->tau_c_guess);
    if (def->tau_c_guess > 0 && !(def->tau_c_guess > hi))
        return bc_error(BC_ERR_INVALID,
                        "tau_c_guess = %g s: must be > %g s, the latest time of the data "
                        "(or <= 0 to guess)",
                        def->tau_c_guess, hi);
    if (def->max_iterations < 1)
        return bc_error(BC_ERR_INVALID, "max_iterations = %d: must be >= 1", def->max_iterations);
    return bc_check_range("tolerance", def->tolerance, "", 0, true, 1, true);
}

int bc_rheology_fit(const double *t, const double *mu, int count, const bc_rheology_fit_def *def,
                    bc_rheology_fit_result *out)
{
    if (!out)
        return bc_error(BC_ERR_INVALID, "rheology fit: NULL result");
    *out = (bc_rheology_fit_result){
        .mu0 = NAN,
        .tau_c = NAN,
        .n = NAN,
        .mu0_se = NAN,
        .tau_c_se = NAN,
        .n_se = NAN,
        .rms_log_residual = NAN,
        .points = count > 0 ? count : 0,
        .iterations = 0,
        .status = BC_ERR_INVALID,
    };
    bc_rheology_fit_def defaults = bc_rheology_fit_def_default();
    if (!def)
        def = &defaults;
    double t_max = 0;
    int s = validate(t, mu, count, def, &t_max);
    if (s)
        return out->status = s;

    double *lnmu = bc_malloc((size_t)count * sizeof *lnmu);
    if (!lnmu)
        return out->status = bc_error(BC_ERR_NOMEM, "rheology fit: out of memory");
    for (int i = 0; i < count; i++)
        lnmu[i] = log(mu[i]);
    fit_data d = {t, lnmu, (size_t)count, t_max};

    start starts[STARTS];
    int nstarts;
    if (def->tau_c_guess > 0) {
        double tau = def->tau_c_guess, a = 0;
        for (int i = 0; i < count; i++)
            a += lnmu[i] + def->n_guess * log1p(-t[i] / tau);
        starts[0] = (start){{a / count, log(tau - t_max), def->n_guess}, 0};
        nstarts = 1;
    } else {
        nstarts = profile_starts(&d, starts);
        if (nstarts == 0) {
            starts[0] = (start){{lnmu[0], log(t_max), def->n_guess}, 0};
            nstarts = 1;
        }
    }

    gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
    params.trs = gsl_multifit_nlinear_trs_lm;
    gsl_multifit_nlinear_workspace *w =
        gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, d.n, PARAMS);
    if (!w) {
        bc_free(lnmu);
        return out->status = bc_error(BC_ERR_NOMEM, "rheology fit: out of memory");
    }
    gsl_multifit_nlinear_fdf fdf = {
        .f = residuals, .df = jacobian, .fvv = NULL, .n = d.n, .p = PARAMS, .params = &d};

    attempt best = {{0}, INFINITY, 0, GSL_FAILURE};
    attempt best_failed = {{0}, INFINITY, 0, GSL_FAILURE};
    bool have_failed = false;
    for (int k = 0; k < nstarts; k++) {
        attempt a;
        solve(w, &fdf, starts[k].x, def, &a);
        bool finite = isfinite(a.ssr) && isfinite(a.x[0] + a.x[1] + a.x[2]);
        if (a.gsl_status == GSL_SUCCESS && finite) {
            if (a.ssr < best.ssr)
                best = a;
        } else if (!have_failed || a.ssr < best_failed.ssr) {
            best_failed = a;
            have_failed = true;
        }
    }
    gsl_multifit_nlinear_free(w);

    bool ok = isfinite(best.ssr);
    const attempt *result = ok ? &best : &best_failed;
    out->iterations = result->iterations;
    if (isfinite(result->ssr)) {
        fill_values(&d, result->x, out);
        out->rms_log_residual = sqrt(result->ssr / (double)count);
    }
    if (!ok) {
        s = bc_error(BC_ERR_NO_CONVERGENCE,
                     "rheology fit: no convergence in %d iterations (%s); last iterate mu0 = "
                     "%g Pa s, tau_c = %g s, n = %g",
                     def->max_iterations, gsl_strerror(result->gsl_status), out->mu0, out->tau_c,
                     out->n);
    } else {
        s = standard_errors(&d, &fdf, result->x, result->ssr, out);
        /* A table with no growth gives n ~ 0 and vanishing errors: no curing time in it. */
        if (s == BC_OK && !(out->n > 1e-3))
            s = bc_error(BC_ERR_INFEASIBLE,
                         "rheology fit: best fit n = %g <= 0: the viscosity does not grow "
                         "towards a curing time in this table",
                         out->n);
        /* A fit can run off to a law no material takes (mu0 underflowing to 0 with a huge
         * n, from a table whose times all but coincide): the material's ranges. */
        if (s == BC_OK && !(out->mu0 >= 1e-4 && out->mu0 <= 1e6 && out->tau_c >= 0.1 &&
                            out->tau_c <= 1e7 && out->n <= 20))
            s = bc_error(BC_ERR_INFEASIBLE,
                         "rheology fit: best fit mu0 = %g Pa s, tau_c = %g s, n = %g: outside "
                         "the material's ranges (mu0 in [1e-4, 1e6] Pa s, tau_c in [0.1, 1e7] s, "
                         "n in (0, 20]): the table does not determine a curing law",
                         out->mu0, out->tau_c, out->n);
    }
    bc_free(lnmu);
    return out->status = s;
}
