/* The bending stiffness B of an actuator from a bench test, through the rod engine
 * (exp_calibrate.h).
 *
 * Every test is a planar rod of length L, N segments, clamped at s = 0, of weight per length
 * w and stiffness B (rod.h; the scenarios' frames of exp_rod.h, bc_rod_setup_def):
 *
 *   sag    the "free" scenario with gravity at kappa_n = 0: a horizontal heavy cantilever.
 *          The heavy elastica, phi the angle below the horizontal,
 *              B phi'' = -w (L - s) cos phi,  phi(0) = 0,  phi'(L) = 0,
 *          has the tip drop d / L = D(w L^3 / B), increasing from 0 to 1; for small
 *          w L^3 / B the linear beam d = w L^4 / (8 B), whose relative error is O((d/L)^2)
 *          (the tip's inward shift and the shortened moment arm). B: the root of
 *          d_engine(ln B) - d by Brent's method, bracketed from the linear B (the elastica
 *          drops less than the linear beam at the same B, so the root lies below it).
 *   hang   the "hang" scenario (pointing down, weight along its axis, self-contact), in the
 *          plane, solved by quasi-static loading from kappa_n = 0 to kappa_n (bc_rod_solve:
 *          the state a lab reaches by inflating from rest). The contraction l / L depends
 *          on kappa_n L and w L^3 / B (equivalently the gravity number w / (B kappa_n^3) =
 *          (w L^3 / B) / (kappa_n L)^3). B is bracketed by a scan of ln B over
 *          w L^3 / B = 1e-2 .. 1e5 (4 a decade, within [b_min, b_max]) and refined by Brent;
 *          a measured value outside the scanned range, met more than once (folds), or where
 *          it hardly changes with B, is refused. l / L and depth / L are taken over the
 *          centerline's own length, so the engine's small stretch (its Kirchhoff penalty) does
 *          not count as a contraction.
 *   block  the "block" scenario: a plate at the tip's rest height. Without gravity the
 *          equilibrium depends on kappa_n L only (the plate sits at y = R from a centerline
 *          at y <= 0, and the engine's penalties scale with B), so F = B f(kappa_n L) / L^2:
 *          one sweep at a reference B, then B = sum w_i F_i f_i / sum w_i f_i^2. With
 *          gravity, B minimises sum w_i (F_i - F_engine,i(B))^2 over ln B (Brent's
 *          minimiser, bracketed by a scan around the weightless B).
 *
 * Uncertainty (delta method): B_se = sigma_m / |dm/dB|, dm/dB = (m(B e^h) - m(B e^-h)) /
 * (2 h B), h = 1e-3, by the engine; for block, Var B = s^2 / sum w_i (dF_i/dB)^2 with s^2 =
 * RSS / (n - 1) (1 with given errors: chi^2 per degree of freedom reported).
 * Reference: Jones et al., Nature 599, 229 (2021), Methods and Figs. 3c, 4. */
#include "bubblecast/exp_calibrate.h"
#include "bubblecast/exp_rod.h"

#include "core/core.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <gsl/gsl_roots.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

enum { ROWS_MAX = 100000, ITER_MAX = 200, SCAN_PER_DECADE = 4 };

#define GRAVITY   9.81
#define DIFF_STEP 1e-3

static const char *const k_tests[] = {"sag", "hang", "block"};

const char *bc_fit_stiffness_test_name(int test)
{
    return test >= 0 && test <= BC_FIT_STIFFNESS_BLOCK ? k_tests[test] : "unknown";
}

int bc_fit_stiffness_test_find(const char *name)
{
    for (int k = 0; name && k <= BC_FIT_STIFFNESS_BLOCK; k++)
        if (strcmp(name, k_tests[k]) == 0)
            return k;
    return -1;
}

void bc_exp_fit_stiffness_def_init(bc_exp_fit_stiffness_def *def)
{
    memset(def, 0, sizeof *def);
    def->test = BC_FIT_STIFFNESS_SAG;
    def->length = def->weight_per_length = NAN;
    def->deflection = def->deflection_se = def->tip_x = NAN;
    def->contraction = def->contraction_se = def->depth = def->depth_se = NAN;
    def->natural_curvature = def->pressure = NAN;
    def->law = bc_scaling_law_default();
    def->radius = def->shear_modulus = def->h_f = NAN;
    def->segments = 100;
    def->b_min = 1e-9;
    def->b_max = 1;
    def->tolerance = 1e-10;
}

/* ---- the engine ----------------------------------------------------------------------- */

typedef struct engine {
    int scenario;
    bool gravity;
    double L, w, R;
    int N;
    int evaluations;
    bc_rod_stats stats;
    int status;        ///< the first failure, or BC_OK
    char failure[400]; ///< its message
    double *xyz;       ///< N + 1 points of the last solve's centerline (or NULL)
    double force_balance;
} engine;

static void add_stats(bc_rod_stats *sum, const bc_rod_stats *s)
{
    sum->iterations += s->iterations;
    sum->steps += s->steps;
    sum->rejected += s->rejected;
    sum->folds += s->folds;
    sum->residual = s->residual;
    sum->time_s += s->time_s;
    sum->status = s->status;
}

/* The rod at B solved at each of the n values of kappa_n (increasing, from 0) in turn; the
 * points into out (may be NULL for n = 1 with one), the centerline of the last into e->xyz. */
static int solve(engine *e, double B, const double *kappa, int n, bc_rod_point *out)
{
    bc_rod_setup s;
    memset(&s, 0, sizeof s);
    s.scenario = e->scenario;
    s.length = e->L;
    s.segments = e->N;
    s.bending_stiffness = s.bending_stiffness_out = B;
    s.twist_stiffness = NAN;
    s.weight_per_length = e->w;
    s.tube_radius = e->R;
    s.gravity = GRAVITY;
    s.planar = true;
    s.gravity_on = e->gravity;
    bc_rod_def rd = bc_rod_setup_def(&s);
    bc_rod *rod = NULL;
    int st = bc_rod_create(&rd, &rod);
    bc_rod_point pt;
    bc_rod_stats rs;
    memset(&pt, 0, sizeof pt);
    for (int i = 0; st == BC_OK && i < n; i++) {
        memset(&rs, 0, sizeof rs);
        st = bc_rod_solve(rod, kappa[i], &pt, &rs);
        add_stats(&e->stats, &rs);
        e->evaluations++;
        if (st == BC_OK &&
            !(isfinite(pt.tip[0]) && isfinite(pt.tip[1]) && isfinite(pt.plane_force)))
            st = bc_error(BC_ERR_NO_CONVERGENCE, "the equilibrium is not finite");
        if (st == BC_OK && out)
            out[i] = pt;
    }
    if (st == BC_OK) {
        e->force_balance = pt.force_balance;
        if (e->xyz)
            st = bc_rod_centerline(rod, e->xyz, e->N + 1);
    }
    if (st != BC_OK && e->status == BC_OK) {
        e->status = st == BC_ERR_NOMEM ? BC_ERR_NOMEM : BC_ERR_NO_CONVERGENCE;
        snprintf(e->failure, sizeof e->failure,
                 "the rod engine failed at B = %.4g N m^2 (w L^3 / B = "
                 "%.4g): %s",
                 B, e->w * e->L * e->L * e->L / B, bc_last_error());
    }
    bc_rod_destroy(rod);
    return st;
}

/* ---- one quantity matched: sag and hang -------------------------------------------------- */

typedef struct match {
    engine *e;
    int test;
    double kappa;  ///< hang's kappa_n
    bool depth;    ///< hang: depth / L rather than l / L
    double target; ///< the measured value (d [m], or l / L, depth / L)
    double tip[3];
} match;

/* The model's value of the measured quantity at B; NaN when the engine failed. */
static double model_at(match *m, double B)
{
    bc_rod_point pt;
    double k = m->test == BC_FIT_STIFFNESS_HANG ? m->kappa : 0;
    if (solve(m->e, B, &k, 1, &pt) != BC_OK)
        return NAN;
    memcpy(m->tip, pt.tip, sizeof m->tip);
    if (m->test == BC_FIT_STIFFNESS_SAG)
        return -pt.tip[1];
    /* Over the centerline's own length: the engine's stretch (w L / EA, EA = 1e7 B / L^2, the
     * Kirchhoff limit's penalty) would otherwise lift a limp rod's l / L above 1 and make B
     * seem to matter where only that penalty does. */
    const double *x = m->e->xyz;
    double arc = 0;
    for (int j = 0; x && j < m->e->N; j++) {
        double dx = x[3 * j + 3] - x[3 * j], dy = x[3 * j + 4] - x[3 * j + 1];
        double dz = x[3 * j + 5] - x[3 * j + 2];
        arc += sqrt(dx * dx + dy * dy + dz * dz);
    }
    if (!(arc > 0))
        arc = m->e->L;
    if (m->depth)
        return -pt.tip[1] / arc;
    return sqrt(pt.tip[0] * pt.tip[0] + pt.tip[1] * pt.tip[1] + pt.tip[2] * pt.tip[2]) / arc;
}

static double residual_fn(double lnb, void *ctx)
{
    match *m = ctx;
    double v = model_at(m, exp(lnb));
    return isfinite(v) ? v - m->target : GSL_NAN;
}

/* The root of model(B) = target for ln B in [a, b] (a sign change there), to tol in B. */
static int brent_root(match *m, double a, double b, double tol, double *lnb)
{
    gsl_function f = {residual_fn, m};
    gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    if (!s)
        return bc_error(BC_ERR_NOMEM, "out of memory");
    int st = gsl_root_fsolver_set(s, &f, a, b), it = 0;
    while (st == GSL_SUCCESS && it++ < ITER_MAX) {
        st = gsl_root_fsolver_iterate(s);
        if (st != GSL_SUCCESS)
            break;
        double lo = gsl_root_fsolver_x_lower(s), hi = gsl_root_fsolver_x_upper(s);
        if (gsl_root_test_interval(lo, hi, tol, 0) == GSL_SUCCESS)
            break;
    }
    *lnb = gsl_root_fsolver_root(s);
    gsl_root_fsolver_free(s);
    if (m->e->status)
        return bc_error(m->e->status, "%s", m->e->failure);
    if (st != GSL_SUCCESS || it > ITER_MAX)
        return bc_error(BC_ERR_NO_CONVERGENCE, "the root solve on ln B did not converge (%s)",
                        gsl_strerror(st));
    return BC_OK;
}

/* ---- the definition's checks ------------------------------------------------------------ */

static int positive(double v, const char *name, const char *unit, double scale, double hi)
{
    if (!(isfinite(v) && v > 0 && v <= hi))
        return bc_error(BC_ERR_INVALID, "%s = %g %s: must be in (0, %g] %s", name, v * scale, unit,
                        hi * scale, unit);
    return BC_OK;
}

static int error_given(double v, const char *name, const char *unit, double scale)
{
    if (!isnan(v) && !(isfinite(v) && v >= 0 && v <= 1e6))
        return bc_error(BC_ERR_INVALID, "%s = %g %s: must be >= 0 and finite (or not given)", name,
                        v * scale, unit);
    return BC_OK;
}

/* kappa_n of a pressure through the scaling law (R, G, h_f given). */
static int law_kappa(const bc_exp_fit_stiffness_def *d, double R, double p, double *k,
                     unsigned *flags)
{
    int s;
    const char *missing = isnan(R)                  ? "the tube's radius R"
                          : isnan(d->shear_modulus) ? "the shear modulus G"
                          : isnan(d->h_f)           ? "the membrane h_f"
                                                    : NULL;
    if (missing)
        return bc_error(BC_ERR_INVALID,
                        "a pressure given: its kappa_n from the scaling law (Eq. 3) "
                        "needs R, G and h_f: %s is not given",
                        missing);
    if ((s = positive(R, "radius", "mm", 1e3, 1)) ||
        (s = positive(d->shear_modulus, "shear_modulus", "kPa", 1e-3, 1e7)) ||
        (s = positive(d->h_f, "h_f", "mm", 1e3, 0.1)))
        return bc_error(BC_ERR_INVALID,
                        "a pressure given: its kappa_n from the scaling law needs "
                        "R, G and h_f: %s",
                        bc_last_error());
    if (!(isfinite(p) && p >= 0 && p <= 1e8))
        return bc_error(BC_ERR_INVALID, "pressure = %g kPa: must be in [0, 1e+05] kPa", p / 1e3);
    if (p == 0) {
        *k = 0;
        return BC_OK;
    }
    if (bc_scaling_curvature(&d->law, p, R, d->shear_modulus, d->h_f, k, flags))
        return bc_error_context(BC_ERR_INVALID, "scaling law: ");
    return BC_OK;
}

static int check_def(const bc_exp_fit_stiffness_def *d)
{
    int s;
    if (!d)
        return bc_error(BC_ERR_INVALID, "fit-stiffness: the definition is NULL");
    if (d->test < BC_FIT_STIFFNESS_SAG || d->test > BC_FIT_STIFFNESS_BLOCK)
        return bc_error(BC_ERR_INVALID, "test = %d: must be sag (0), hang (1) or block (2)",
                        d->test);
    if ((s = positive(d->length, "length", "mm", 1e3, 100)))
        return s;
    if (d->segments < 10 || d->segments > 100000)
        return bc_error(BC_ERR_INVALID, "segments = %d: must be in [10, 100000]", d->segments);
    if (!(d->b_min > 0 && d->b_max > d->b_min && d->b_max <= 1e6))
        return bc_error(BC_ERR_INVALID,
                        "the range of B, [%g, %g] N m^2: must be 0 < b_min < "
                        "b_max <= 1e+06",
                        d->b_min, d->b_max);
    if (!(d->tolerance >= 1e-14 && d->tolerance <= 1e-2))
        return bc_error(BC_ERR_INVALID, "tolerance = %g: must be in [1e-14, 1e-2]", d->tolerance);
    if (!isnan(d->weight_per_length) && !(isfinite(d->weight_per_length) &&
                                          d->weight_per_length >= 0 && d->weight_per_length <= 1e5))
        return bc_error(BC_ERR_INVALID, "weight_per_length = %g N/m: must be in [0, 1e+05] N/m",
                        d->weight_per_length);
    if (!isnan(d->radius) && (s = positive(d->radius, "radius", "mm", 1e3, 1)))
        return s;
    if (d->test == BC_FIT_STIFFNESS_SAG) {
        if (!(isfinite(d->deflection) && d->deflection > 0 && d->deflection < d->length))
            return bc_error(BC_ERR_INVALID,
                            "deflection = %g mm: must be in (0, %g) mm (the tip's "
                            "drop, less than the length)",
                            d->deflection * 1e3, d->length * 1e3);
        if ((s = error_given(d->deflection_se, "deflection_se", "mm", 1e3)))
            return s;
        if (!isnan(d->tip_x) && !(isfinite(d->tip_x) && d->tip_x > 0 && d->tip_x <= d->length))
            return bc_error(BC_ERR_INVALID,
                            "tip_x = %g mm: must be in (0, %g] mm (the tip's "
                            "horizontal distance from the clamp)",
                            d->tip_x * 1e3, d->length * 1e3);
    } else if (d->test == BC_FIT_STIFFNESS_HANG) {
        if (isnan(d->contraction) == isnan(d->depth))
            return bc_error(BC_ERR_INVALID, "hang: give the contraction l / L or the depth below "
                                            "the clamp (one of them)");
        if (!isnan(d->contraction) && !(d->contraction > 0 && d->contraction <= 1))
            return bc_error(BC_ERR_INVALID, "contraction = %g: must be in (0, 1] (l / L)",
                            d->contraction);
        if (!isnan(d->depth) &&
            !(isfinite(d->depth) && d->depth > -d->length && d->depth <= d->length))
            return bc_error(BC_ERR_INVALID,
                            "depth = %g mm: must be in (-%g, %g] mm (the tip's "
                            "depth below the clamp)",
                            d->depth * 1e3, d->length * 1e3, d->length * 1e3);
        if ((s = error_given(d->contraction_se, "contraction_se", "", 1)) ||
            (s = error_given(d->depth_se, "depth_se", "mm", 1e3)))
            return s;
        if (isnan(d->natural_curvature) == isnan(d->pressure))
            return bc_error(BC_ERR_INVALID, "hang: give the natural curvature kappa_n or the "
                                            "pressure (one of them)");
        if (!isnan(d->natural_curvature) &&
            !(isfinite(d->natural_curvature) && d->natural_curvature > 0 &&
              d->natural_curvature <= 1e5))
            return bc_error(BC_ERR_INVALID,
                            "natural_curvature = %g 1/m: must be in (0, 1e+05] "
                            "1/m",
                            d->natural_curvature);
    } else {
        if (d->count < 1 || d->count > ROWS_MAX)
            return bc_error(BC_ERR_INVALID, "%d rows: a blocking-force curve takes 1 to %d",
                            d->count, ROWS_MAX);
        if (!d->force || (!d->kappa == !d->pressure_rows))
            return bc_error(BC_ERR_INVALID, "block: the forces and either kappa_n or the pressure "
                                            "of each row are needed");
        for (int i = 0; i < d->count; i++) {
            if (!(isfinite(d->force[i]) && d->force[i] >= 0 && d->force[i] <= 1e6))
                return bc_error(BC_ERR_INVALID, "row %d: force = %g mN: must be in [0, 1e+09] mN",
                                i + 1, d->force[i] * 1e3);
            if (d->kappa && !(isfinite(d->kappa[i]) && d->kappa[i] >= 0 && d->kappa[i] <= 1e5))
                return bc_error(BC_ERR_INVALID,
                                "row %d: kappa = %g 1/m: must be in [0, 1e+05] "
                                "1/m",
                                i + 1, d->kappa[i]);
            if (d->force_se && !(isfinite(d->force_se[i]) && d->force_se[i] > 0))
                return bc_error(BC_ERR_INVALID, "row %d: force_se = %g mN: must be finite and > 0",
                                i + 1, d->force_se[i] * 1e3);
        }
    }
    return BC_OK;
}

/* ---- the result -------------------------------------------------------------------------- */

void bc_exp_fit_stiffness_destroy(bc_exp_fit_stiffness_result *r)
{
    if (!r)
        return;
    bc_free(r->kappa);
    bc_free(r->force);
    bc_free(r->model_force);
    bc_free(r->linear_force);
    bc_free(r->shape_x);
    bc_free(r->shape_y);
    bc_free(r->linear_y);
    bc_free(r);
}

static void finish_numbers(bc_exp_fit_stiffness_result *r)
{
    double B = r->bending_stiffness, L = r->length;
    r->load_number = r->weight_per_length * L * L * L / B;
    if (isfinite(r->linear_stiffness)) {
        r->linear_error = fabs(r->linear_stiffness / B - 1);
        r->nonlinear = r->linear_error > 0.01;
    } else {
        r->linear_error = NAN;
    }
}

/* The centerline at B into the result (sag: with the linear beam's). */
static int keep_shape(engine *e, bc_exp_fit_stiffness_result *r, double B, match *m)
{
    int n = e->N + 1;
    double *xyz = bc_malloc(sizeof(double) * 3 * (size_t)n);
    r->shape_x = bc_calloc((size_t)n, sizeof(double));
    r->shape_y = bc_calloc((size_t)n, sizeof(double));
    if (r->test == BC_FIT_STIFFNESS_SAG)
        r->linear_y = bc_calloc((size_t)n, sizeof(double));
    if (!xyz || !r->shape_x || !r->shape_y || (r->test == BC_FIT_STIFFNESS_SAG && !r->linear_y)) {
        bc_free(xyz);
        return bc_error(BC_ERR_NOMEM, "out of memory");
    }
    double *kept = e->xyz;
    e->xyz = xyz;
    double v = model_at(m, B);
    e->xyz = kept;
    if (!isfinite(v)) {
        bc_free(xyz);
        return bc_error(e->status, "%s", e->failure);
    }
    r->model = v;
    memcpy(r->tip, m->tip, sizeof r->tip);
    r->shape_points = n;
    double L = e->L, w = e->w;
    for (int j = 0; j < n; j++) {
        r->shape_x[j] = xyz[3 * j];
        r->shape_y[j] = xyz[3 * j + 1];
        if (r->linear_y) { /* the linear beam that matches the drop, at x = s_j */
            double x = L * j / (n - 1), Bl = r->linear_stiffness;
            r->linear_y[j] = -w * x * x * (6 * L * L - 4 * L * x + x * x) / (24 * Bl);
        }
    }
    bc_free(xyz);
    return BC_OK;
}

/* The derivative of the matched quantity in ln B, by a central difference. */
static int sensitivity(match *m, double B, double *dm)
{
    double up = model_at(m, B * exp(DIFF_STEP)), down = model_at(m, B * exp(-DIFF_STEP));
    if (!(isfinite(up) && isfinite(down)))
        return bc_error(m->e->status, "%s", m->e->failure);
    *dm = (up - down) / (2 * DIFF_STEP);
    return BC_OK;
}

static int fit_sag(const bc_exp_fit_stiffness_def *d, engine *e, bc_exp_fit_stiffness_result *r)
{
    double L = e->L, w = e->w, dm = d->deflection;
    match m = {e, BC_FIT_STIFFNESS_SAG, 0, false, dm, {0}};
    r->measured = dm;
    r->measured_se = d->deflection_se;
    r->linear_stiffness = w * L * L * L * L / (8 * dm);
    /* Bracket: the elastica drops less than the linear beam at the same B, so the root is
     * at or below the linear B; step down by 4 until the drop exceeds the measured one. */
    double lo_b = d->b_min, hi_b = d->b_max;
    double hi = log(fmin(fmax(r->linear_stiffness * 1.01, lo_b), hi_b)), lo = hi;
    double fhi = residual_fn(hi, &m), flo = fhi;
    while (isfinite(fhi) && fhi > 0 && hi < log(hi_b)) { /* not expected: go up */
        lo = hi, flo = fhi;
        hi = fmin(hi + log(4), log(hi_b));
        fhi = residual_fn(hi, &m);
    }
    while (isfinite(flo) && flo < 0 && lo > log(lo_b)) {
        hi = lo, fhi = flo;
        lo = fmax(lo - log(4), log(lo_b));
        flo = residual_fn(lo, &m);
    }
    if (e->status)
        return bc_error(e->status, "%s", e->failure);
    if (!(flo >= 0 && fhi <= 0)) {
        bool soft = flo < 0;
        return bc_error(BC_ERR_NO_CONVERGENCE,
                        "no B in [%g, %g] N m^2 gives a %.4g mm sag of a %.4g mm rod weighing %.4g "
                        "N/m: %s",
                        lo_b, hi_b, dm * 1e3, L * 1e3, w,
                        soft ? "the sag is more than the rod's length and weight allow (even at "
                               "the lowest B the tip drops less)"
                             : "the sag is less than the stiffest B gives (raise the range's "
                               "upper end, or check the weight)");
    }
    double lnb = lo;
    int s = flo == 0   ? BC_OK
            : fhi == 0 ? (lnb = hi, BC_OK)
                       : brent_root(&m, lo, hi, d->tolerance, &lnb);
    if (s)
        return s;
    double B = exp(lnb), slope = NAN;
    r->bending_stiffness = B;
    if ((s = sensitivity(&m, B, &slope)) || (s = keep_shape(e, r, B, &m)))
        return s;
    r->sensitivity = slope;
    r->bending_stiffness_se = isnan(d->deflection_se) ? NAN : B * d->deflection_se / fabs(slope);
    r->tip_x_residual = isnan(d->tip_x) ? NAN : d->tip_x - r->tip[0];
    return BC_OK;
}

static int fit_hang(const bc_exp_fit_stiffness_def *d, engine *e, bc_exp_fit_stiffness_result *r)
{
    double L = e->L, w = e->w, k = r->natural_curvature;
    bool depth = isnan(d->contraction);
    double target = depth ? d->depth / L : d->contraction;
    double se = depth ? d->depth_se / L : d->contraction_se;
    const char *what = depth ? "depth / L" : "l / L";
    match m = {e, BC_FIT_STIFFNESS_HANG, k, depth, target, {0}};
    r->measured = target;
    r->measured_se = se;
    r->linear_stiffness = NAN;
    /* The scan of ln B, from the limp end up. */
    double wl3 = w * L * L * L;
    double b0 = fmax(d->b_min, wl3 / 1e5), b1 = fmin(d->b_max, wl3 / 1e-2);
    if (!(b1 > b0))
        return bc_error(BC_ERR_NO_CONVERGENCE,
                        "the range of B [%g, %g] N m^2 is outside w L^3 / B "
                        "= 1e-2 .. 1e5, where the hanging rod's shape "
                        "depends on B",
                        d->b_min, d->b_max);
    int n = (int)ceil(log10(b1 / b0) * SCAN_PER_DECADE) + 1;
    if (n < 3)
        n = 3;
    double lb[64], f[64];
    int good = 0;
    for (int i = 0; i < n && i < 64; i++) {
        lb[i] = log(b0) + (log(b1) - log(b0)) * i / (n - 1);
        f[i] = residual_fn(lb[i], &m);
        e->status = BC_OK; /* a scan point the engine cannot reach is skipped */
        good += isfinite(f[i]);
    }
    int first = -1, last = -1, crossings = 0, at = -1;
    for (int i = 0; i < n; i++)
        if (isfinite(f[i])) {
            if (first < 0)
                first = i;
            if (last >= 0 && (f[last] == 0 || (f[last] < 0) != (f[i] < 0))) {
                crossings++;
                if (at < 0)
                    at = last;
            }
            last = i;
        }
    if (good < 2)
        return bc_error(BC_ERR_NO_CONVERGENCE,
                        "the rod engine failed at %d of the %d values of B "
                        "scanned: %s",
                        n - good, n, e->failure);
    r->limp_limit = f[first] + target;
    r->stiff_limit = f[last] + target;
    if (crossings == 0)
        return bc_error(BC_ERR_NO_CONVERGENCE,
                        "no B in [%.3g, %.3g] N m^2 gives %s = %.4g for a %.4g mm rod weighing "
                        "%.4g N/m at kappa_n = %.4g 1/m (kappa_n L = %.3g): it goes from %.4f "
                        "(limp) to %.4f (stiff) over that range",
                        b0, b1, what, target, L * 1e3, w, k, k * L, r->limp_limit, r->stiff_limit);
    if (crossings > 1)
        return bc_error(BC_ERR_NO_CONVERGENCE,
                        "%s = %.4g is met at %d places in B (the hanging rod's branch folds "
                        "back at kappa_n L = %.3g): B is not identifiable from this "
                        "contraction alone",
                        what, target, crossings, k * L);
    int next = at + 1;
    while (!isfinite(f[next]))
        next++;
    double lnb;
    int s = brent_root(&m, lb[at], lb[next], d->tolerance, &lnb);
    if (s)
        return s;
    double B = exp(lnb), slope = NAN;
    r->bending_stiffness = B;
    if ((s = sensitivity(&m, B, &slope)))
        return s;
    r->sensitivity = slope;
    if (!(fabs(slope) >= 1e-4))
        return bc_error(BC_ERR_NO_CONVERGENCE,
                        "%s = %.4g hardly changes with B there (d(%s)/d ln B = %.2g at B = %.3g N "
                        "m^2, w L^3 / B = %.3g): B is not identifiable from it",
                        what, target, what, slope, B, wl3 / B);
    if ((s = keep_shape(e, r, B, &m)))
        return s;
    if (fabs(r->model - target) > 1e-6)
        return bc_error(BC_ERR_NO_CONVERGENCE,
                        "%s jumps past %.4g near B = %.3g N m^2 (from %.4f to %.4f: a fold of "
                        "the hanging rod's branch): no B gives it",
                        what, target, B, model_at(&m, B * 0.999), model_at(&m, B * 1.001));
    r->bending_stiffness_se = isnan(se) ? NAN : B * se / fabs(slope);
    r->gravity_number = w / (B * k * k * k);
    return BC_OK;
}

/* ---- block -------------------------------------------------------------------------------- */

typedef struct block {
    engine *e;
    const double *k; ///< sorted kappa_n
    const int *order;
    const double *F, *wt; ///< measured and weights, in the rows' order
    int n;
    double *model; ///< forces at the last B, rows' order
    bc_rod_point *pts;
} block;

static int block_forces(block *b, double B)
{
    int s = solve(b->e, B, b->k, b->n, b->pts);
    if (s)
        return s;
    for (int i = 0; i < b->n; i++)
        b->model[b->order[i]] = fabs(b->pts[i].plane_force);
    return BC_OK;
}

static double block_rss(double lnb, void *ctx)
{
    block *b = ctx;
    if (block_forces(b, exp(lnb)))
        return GSL_NAN;
    double ss = 0;
    for (int i = 0; i < b->n; i++)
        ss += b->wt[i] * (b->F[i] - b->model[i]) * (b->F[i] - b->model[i]);
    return ss;
}

static void sort_rows(const double *k, int n, int *order)
{
    for (int i = 0; i < n; i++)
        order[i] = i;
    for (int i = 1; i < n; i++) { /* insertion: a lab's curve is nearly sorted */
        int v = order[i], j = i - 1;
        while (j >= 0 && k[order[j]] > k[v]) {
            order[j + 1] = order[j];
            j--;
        }
        order[j + 1] = v;
    }
}

static int fit_block(const bc_exp_fit_stiffness_def *d, engine *e, bc_exp_fit_stiffness_result *r)
{
    int n = r->rows;
    double L = e->L;
    int *order = bc_malloc(sizeof(int) * (size_t)n);
    double *ks = bc_malloc(sizeof(double) * (size_t)n), *wt = bc_malloc(sizeof(double) * (size_t)n);
    bc_rod_point *pts = bc_malloc(sizeof(bc_rod_point) * (size_t)n);
    int s = BC_OK;
    if (!order || !ks || !wt || !pts) {
        s = bc_error(BC_ERR_NOMEM, "out of memory");
        goto done;
    }
    sort_rows(r->kappa, n, order);
    for (int i = 0; i < n; i++) {
        ks[i] = r->kappa[order[i]];
        wt[i] = d->force_se ? 1 / (d->force_se[i] * d->force_se[i]) : 1;
    }
    r->curvature_number = ks[n - 1] * L;
    /* the linear beam: F = 3 B kappa_n / (2 L) */
    double sfk = 0, skk = 0;
    for (int i = 0; i < n; i++) {
        double g = 1.5 * r->kappa[i] / L;
        sfk += wt[i] * r->force[i] * g;
        skk += wt[i] * g * g;
    }
    if (!(sfk > 0 && skk > 0)) {
        s = bc_error(BC_ERR_NO_CONVERGENCE, "the blocking forces are all 0, or at kappa_n = 0: no "
                                            "B makes the plate push");
        goto done;
    }
    r->linear_stiffness = sfk / skk;
    block b = {e, ks, order, r->force, wt, n, r->model_force, pts};
    /* Weightless: F = B f exactly, f from one sweep at the linear B. */
    bool gravity = e->gravity;
    e->gravity = false;
    double Bref = fmin(fmax(r->linear_stiffness, d->b_min), d->b_max);
    if ((s = block_forces(&b, Bref)))
        goto engine_failed;
    double sff = 0, sFf = 0;
    for (int i = 0; i < n; i++) {
        double fi = r->model_force[i] / Bref;
        sff += wt[i] * fi * fi;
        sFf += wt[i] * r->force[i] * fi;
    }
    double B = sFf / sff;
    e->gravity = gravity;
    if (gravity) {
        /* Brent's minimiser on ln B, bracketed by a scan around the weightless B. */
        double lb[9], f[9];
        int best = -1;
        for (int i = 0; i < 9; i++) {
            lb[i] = log(B) + log(10) * (i - 4) / 2.0;
            f[i] = block_rss(lb[i], &b);
            if (e->status)
                goto engine_failed;
            if (best < 0 || f[i] < f[best])
                best = i;
        }
        if (best == 0 || best == 8) {
            s = bc_error(BC_ERR_NO_CONVERGENCE,
                         "the residuals of the blocking force keep falling "
                         "towards B = %.3g N m^2, the end of the range "
                         "scanned: no B fits the curve",
                         exp(lb[best]));
            goto done;
        }
        gsl_function fn = {block_rss, &b};
        gsl_min_fminimizer *m = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
        if (!m) {
            s = bc_error(BC_ERR_NOMEM, "out of memory");
            goto done;
        }
        int gs = gsl_min_fminimizer_set_with_values(m, &fn, lb[best], f[best], lb[best - 1],
                                                    f[best - 1], lb[best + 1], f[best + 1]);
        for (int it = 0; gs == GSL_SUCCESS && it < ITER_MAX; it++) {
            gs = gsl_min_fminimizer_iterate(m);
            if (gs != GSL_SUCCESS)
                break;
            if (gsl_min_test_interval(gsl_min_fminimizer_x_lower(m), gsl_min_fminimizer_x_upper(m),
                                      d->tolerance, 0) == GSL_SUCCESS)
                break;
        }
        B = exp(gsl_min_fminimizer_x_minimum(m));
        gsl_min_fminimizer_free(m);
        if (e->status)
            goto engine_failed;
        if (gs != GSL_SUCCESS) {
            s = bc_error(BC_ERR_NO_CONVERGENCE, "the minimisation over ln B failed (%s)",
                         gsl_strerror(gs));
            goto done;
        }
    }
    r->bending_stiffness = B;
    /* the Jacobian dF_i/dB by a central difference, then the forces at B */
    double *up = bc_malloc(sizeof(double) * (size_t)n);
    if (!up) {
        s = bc_error(BC_ERR_NOMEM, "out of memory");
        goto done;
    }
    double sjj = 0, sjj_rows = 0;
    s = block_forces(&b, B * exp(DIFF_STEP));
    if (s == BC_OK) {
        memcpy(up, r->model_force, sizeof(double) * (size_t)n);
        s = block_forces(&b, B * exp(-DIFF_STEP));
    }
    for (int i = 0; s == BC_OK && i < n; i++) {
        double j = (up[i] - r->model_force[i]) / (2 * DIFF_STEP * B);
        sjj += wt[i] * j * j;
        sjj_rows += j * j;
    }
    bc_free(up);
    if (s || (s = block_forces(&b, B)))
        goto engine_failed;
    double rss = 0, ss = 0;
    for (int i = 0; i < n; i++) {
        double res = r->force[i] - r->model_force[i];
        rss += wt[i] * res * res;
        ss += res * res;
        r->linear_force[i] = 1.5 * B * r->kappa[i] / L;
    }
    r->dof = n - 1;
    r->rms_residual = sqrt(ss / n);
    r->chi2_dof = d->force_se && r->dof > 0 ? rss / r->dof : NAN;
    double s2 = d->force_se ? 1.0 : r->dof > 0 ? rss / r->dof : NAN;
    r->bending_stiffness_se = sjj > 0 ? sqrt(s2 / sjj) : NAN;
    r->sensitivity = sqrt(sjj_rows / n) * B; /* the rms of dF_i / d ln B [N] */
    r->model = NAN;
    r->measured = r->measured_se = NAN;
    goto done;
engine_failed:
    s = bc_error(e->status ? e->status : BC_ERR_NO_CONVERGENCE, "%s", e->failure);
done:
    bc_free(order);
    bc_free(ks);
    bc_free(wt);
    bc_free(pts);
    return s;
}

/* The design's section: its weight per length (in air), its radius and its B. */
static int from_design(const bc_exp_fit_stiffness_def *d, double *w, double *R, double *B)
{
    bc_exp_rod_def rd;
    bc_exp_rod_def_init(&rd);
    rd.design = d->design;
    rd.scenario = BC_SCENARIO_FREE;
    rd.length = d->length;
    rd.segments = 10;
    rd.curvature_points = 1;
    rd.curvature_from = rd.curvature_to = 0;
    rd.gravity = true;
    rd.planar = true;
    bc_exp_rod_result *er = NULL;
    int s = bc_exp_rod_run(&rd, NULL, &er);
    if (s == BC_OK && er) {
        *w = er->setup.weight_per_length;
        *R = er->setup.tube_radius;
        *B = er->setup.bending_stiffness;
    }
    bc_exp_rod_destroy(er);
    return s ? bc_error_context(s, "the design's section: ") : BC_OK;
}

int bc_exp_fit_stiffness_run(const bc_exp_fit_stiffness_def *d, const bc_observer *obs,
                             bc_exp_fit_stiffness_result **out)
{
    (void)obs; /* a handful of engine solves: nothing to tell, nothing to stop */
    if (!out)
        return bc_error(BC_ERR_INVALID, "fit-stiffness: the result pointer is NULL");
    *out = NULL;
    int s = check_def(d);
    if (s)
        return s;
    double w = d->weight_per_length, R = d->radius, Bd = NAN;
    if (d->design && (isnan(w) || isnan(R))) {
        double dw = NAN, dr = NAN;
        if ((s = from_design(d, &dw, &dr, &Bd)))
            return s;
        w = isnan(w) ? dw : w;
        R = isnan(R) ? dr : R;
    }
    if (isnan(w)) {
        if (d->test != BC_FIT_STIFFNESS_BLOCK || d->gravity)
            return bc_error(BC_ERR_INVALID, "weight_per_length: not given (the weight per length, "
                                            "the mass and length, or a design's section)");
        w = 0;
    }
    if (d->test != BC_FIT_STIFFNESS_BLOCK && !(w > 0))
        return bc_error(BC_ERR_INVALID,
                        "weight_per_length = %g N/m: the %s test needs the rod's "
                        "weight: must be in (0, 1e+05] N/m",
                        w, bc_fit_stiffness_test_name(d->test));
    double Rlaw = R;
    if (isnan(R))
        R = d->length / 200;
    bc_exp_fit_stiffness_result *r = bc_calloc(1, sizeof *r);
    if (!r)
        return bc_error(BC_ERR_NOMEM, "out of memory");
    r->test = d->test;
    r->length = d->length;
    r->weight_per_length = w;
    r->tube_radius = R;
    r->design_stiffness = Bd;
    r->bending_stiffness = r->bending_stiffness_se = r->linear_stiffness = NAN;
    r->gravity_number = r->natural_curvature = r->measured = r->measured_se = NAN;
    r->model = r->sensitivity = r->tip_x_residual = NAN;
    r->stiff_limit = r->limp_limit = r->rms_residual = r->chi2_dof = NAN;
    r->curvature_number = 0;
    engine e;
    memset(&e, 0, sizeof e);
    e.L = d->length;
    e.w = w;
    e.R = R;
    e.N = d->segments;
    if (d->test == BC_FIT_STIFFNESS_SAG) {
        e.scenario = BC_SCENARIO_FREE;
        e.gravity = true;
        s = fit_sag(d, &e, r);
    } else if (d->test == BC_FIT_STIFFNESS_HANG) {
        e.scenario = BC_SCENARIO_HANG;
        e.gravity = true;
        double k = d->natural_curvature;
        if (isnan(k) && (s = law_kappa(d, Rlaw, d->pressure, &k, &r->flags)) == BC_OK && !(k > 0))
            s = bc_error(BC_ERR_INVALID, "pressure = %g kPa: gives no curvature",
                         d->pressure / 1e3);
        if (s) {
            bc_exp_fit_stiffness_destroy(r);
            return s;
        }
        r->natural_curvature = k;
        r->curvature_number = k * d->length;
        e.xyz = bc_malloc(sizeof(double) * 3 * (size_t)(e.N + 1));
        s = e.xyz ? fit_hang(d, &e, r) : bc_error(BC_ERR_NOMEM, "out of memory");
        bc_free(e.xyz);
        e.xyz = NULL;
    } else {
        e.scenario = BC_SCENARIO_BLOCK;
        e.gravity = d->gravity;
        int n = d->count;
        r->rows = n;
        r->kappa = bc_calloc((size_t)n, sizeof(double));
        r->force = bc_calloc((size_t)n, sizeof(double));
        r->model_force = bc_calloc((size_t)n, sizeof(double));
        r->linear_force = bc_calloc((size_t)n, sizeof(double));
        if (!r->kappa || !r->force || !r->model_force || !r->linear_force) {
            bc_exp_fit_stiffness_destroy(r);
            return bc_error(BC_ERR_NOMEM, "out of memory");
        }
        for (int i = 0; i < n && s == BC_OK; i++) {
            r->force[i] = d->force[i];
            if (d->kappa)
                r->kappa[i] = d->kappa[i];
            else if ((s = law_kappa(d, Rlaw, d->pressure_rows[i], &r->kappa[i], &r->flags))) {
                char prefix[32];
                snprintf(prefix, sizeof prefix, "row %d: ", i + 1);
                s = bc_error_context(s, prefix);
            }
        }
        if (s) {
            bc_exp_fit_stiffness_destroy(r);
            return s;
        }
        s = fit_block(d, &e, r);
    }
    r->evaluations = e.evaluations;
    r->stats = e.stats;
    r->force_balance = e.force_balance;
    if (s == BC_OK && !(isfinite(r->bending_stiffness) && r->bending_stiffness > 0))
        s = bc_error(BC_ERR_NO_CONVERGENCE, "the fitted B is not finite");
    if (s == BC_OK) {
        finish_numbers(r);
        if (r->nonlinear && d->test == BC_FIT_STIFFNESS_SAG)
            snprintf(r->message, sizeof r->message,
                     "the linear beam's B (%.4g N m^2) is %.3g%% off the engine's: w L^3 / B = "
                     "%.3g, a large sag (the elastica was needed)",
                     r->linear_stiffness, 100 * r->linear_error, r->load_number);
        else if (r->nonlinear)
            snprintf(r->message, sizeof r->message,
                     "the linear beam's B (%.4g N m^2) is %.3g%% off the engine's: kappa_n L up "
                     "to %.3g, w L^3 / B = %.3g (a large bend%s: the engine was needed)",
                     r->linear_stiffness, 100 * r->linear_error, r->curvature_number,
                     r->load_number, e.gravity ? ", and the weight" : "");
    } else {
        snprintf(r->message, sizeof r->message, "%s", bc_last_error());
    }
    r->status = s;
    *out = r;
    return s;
}
