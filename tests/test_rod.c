/* The rod engine (include/bubblecast/rod.h) against reference values of the planar
 * inextensible elastica and against its own invariants.
 *
 * Non-dimensional: B = 1, L = 1, clamped at the origin along +x with the normal +y, loads
 * along -y. References: Euler's elastica, the clamped-free column, in closed form (k =
 * sin(a/2), a the tip angle: P / P_cr = (2 K(k) / pi)^2, x_tip = 2 E(k) / K(k) - 1, y_tip =
 * 2 k / K(k), P_cr = pi^2 / 4; Timoshenko & Gere, Theory of Elastic Stability, 2nd ed., 1961,
 * section 2.7); the large-deflection cantilever under a tip load (the first integral of
 * theta'' = P cos theta, Bisshopp & Drucker, Q. Appl. Math. 3, 272, 1945); under its own
 * weight, and naturally curved with gravity (no closed form: shooting on theta'' = (w (1 - s)
 * + P) cos theta, theta(0) = 0, theta'(1) = kappa_0, RK4 with 4000 steps, Newton on theta'(0),
 * continued in w); the blocking force on a frictionless plate (the propped elastica,
 * tests/data/blocking_force_elastica.csv). Every value of the tables below was recomputed
 * that way to its 6 decimals (numpy; the elastica's K and E by the arithmetic-geometric mean,
 * the tip load also by quadrature of the first integral), all but one equal (see
 * check_table_). Each is also computed here by shooting on the planar Reissner rod (GSL rk8pd, with
 * the engine's default stretching and shear stiffness, so that the only difference left is the
 * discretisation), and checked to 1e-4 relative at N = 200. Observed orders of convergence of the
 * tip for both clamps (rod_convergence.csv). The natural shape is exactly the arc (planar, 3D, a
 * helix, the closed circle). Balance of forces and moments at every converged point; energy:
 * Clapeyron in the linear range, the envelope theorem along END_FORCE and CURVATURE traces.
 * Invariance under units and rigid motions; stability of the column and the fold of a hanging
 * naturally curved rod (against the shooting family K(theta'(0))); self-contact without
 * interpenetration; bad input; determinism; memory linear in N and no allocation per Newton
 * iteration. User loads at the nodes (node_force, the load callback): a uniform load against
 * Timoshenko's cantilever with its observed order, a tip node force bit for bit the end force,
 * large deflections against the shooting and the tables, the callback's explicit evaluation and its
 * stop. Slower studies: tests/test_rod_slow.c (BC_SLOW_TESTS).
 *
 * Validation CSVs in $BC_VALIDATION_DIR: rod_validation.csv (every table value),
 * rod_convergence.csv (clamp,segments,err_tip: tip load P L^2/B = 2),
 * rod_convergence_curved.csv (the same for kappa_0 L = pi, w = 1.726), rod_block.csv,
 * rod_hang.csv (the traced hanging branch). */
#include "bubblecast/rod.h"
#include "rod/rod_internal.h"
#include "rod_hessian_fd.h"
#include "test.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#define PI     BC_PI_TEST
#define P_CR   (PI * PI / 4)
#define MAXPTS 512

/* Balance of forces and moments at a converged point, scaled as in bc_rod_point. The
 * engine's Newton stops at max(tolerance, a round-off floor 4 eps |x| EA / (h B / L^2)),
 * 1.8e-7 at N = 200 with the default EA = 1e6 B / L^2: a balance within 1e-6. */
#define BALANCE_TOL 1e-6

/* ---- bookkeeping of every converged point ------------------------------------------- */

static int g_points;
static double g_max_force_balance, g_max_moment_balance;
static FILE *g_csv;

/* Every point returned as converged must balance its forces and moments. */
static void check_point_(const bc_rod_point *p, const char *what, int line)
{
    g_points++;
    if (p->force_balance > g_max_force_balance)
        g_max_force_balance = p->force_balance;
    if (p->moment_balance > g_max_moment_balance)
        g_max_moment_balance = p->moment_balance;
    if (!p->converged || !(p->force_balance < BALANCE_TOL) || !(p->moment_balance < BALANCE_TOL) ||
        !(p->residual < BALANCE_TOL) || !isfinite(p->energy) || !isfinite(p->potential) ||
        !isfinite(p->tip[0]) || p->stable != (p->negative_modes == 0))
        T_FAIL("line %d, %s: point at param %.9g: converged %d, force balance %.3g, moment "
               "balance %.3g, residual %.3g, energy %.9g, negative modes %d, stable %d",
               line, what, p->param, p->converged, p->force_balance, p->moment_balance, p->residual,
               p->energy, p->negative_modes, p->stable);
}
#define check_point(p, what) check_point_((p), (what), __LINE__)

/* ---- the non-dimensional rod ---------------------------------------------------------- */

static bc_rod_def nd_def(int n, int planar)
{
    bc_rod_def d = bc_rod_def_default();
    d.length = 1;
    d.segments = n;
    d.bending_stiffness = 1;
    d.weight_per_length = 0;
    d.gravity[0] = 0, d.gravity[1] = -1, d.gravity[2] = 0;
    d.kappa_n = 0;
    d.origin[0] = d.origin[1] = d.origin[2] = 0;
    d.tangent[0] = 1, d.tangent[1] = 0, d.tangent[2] = 0;
    d.normal[0] = 0, d.normal[1] = 1, d.normal[2] = 0;
    d.start = BC_ROD_CLAMPED;
    d.clamp = BC_ROD_CLAMP_HALF_CELL;
    d.end = BC_ROD_FREE;
    d.planar = planar;
    /* EA = 1e6 B / L^2 (the header's default is 1e7), given explicitly: the references below
     * are computed with it (test_pull checks the default itself). */
    d.stretch_stiffness = 1e6;
    d.tolerance = 1e-10;
    return d;
}

/* The same rod clamped at the top, hanging along -y, bending towards +x. */
static bc_rod_def hang_def(int n, int planar)
{
    bc_rod_def d = nd_def(n, planar);
    d.tangent[0] = 0, d.tangent[1] = -1;
    d.normal[0] = 1, d.normal[1] = 0;
    return d;
}

static bc_rod *make(const bc_rod_def *d)
{
    bc_rod *r = NULL;
    int s = bc_rod_create(d, &r);
    if (s)
        T_FAIL("bc_rod_create: %d %s", s, bc_last_error());
    return r;
}

/* Create, switch the loads on at def.kappa_n (a CURVATURE solve), destroy; NULL on error. */
static int solve_def(const bc_rod_def *d, bc_rod_point *p)
{
    bc_rod *r = make(d);
    if (!r)
        return BC_ERR_INVALID;
    int s = bc_rod_solve(r, d->param == BC_ROD_PARAM_CURVATURE ? d->kappa_n : 0.0, p, NULL);
    if (s)
        T_FAIL("bc_rod_solve: %d %s", s, bc_last_error());
    else
        check_point(p, "solve_def");
    bc_rod_destroy(r);
    return s;
}

static double dist3(const double *a, const double *b)
{
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                (a[2] - b[2]) * (a[2] - b[2]));
}

/* ---- reference: the planar Reissner rod by shooting ------------------------------------ */

typedef struct ref_rod {
    double L, B, EA, GA; /* EA, GA: 0 for inextensible, unshearable */
    double theta0;       /* angle of the clamp's tangent */
    double kappa0;       /* natural curvature, towards the normal (counter-clockwise) */
    double w, g[2];      /* weight per length and its direction */
    double F[2];         /* dead end force */
    double M;            /* dead end moment (counter-clockwise) */
} ref_rod;

/* The engine's defaults: EA = 1e6 B / L^2, GA = EA / 3. */
static ref_rod ref_nd(void)
{
    ref_rod r = {1, 1, 1e6, 1e6 / 3, 0, 0, 0, {0, -1}, {0, 0}, 0};
    return r;
}

/* State theta, theta', x, y. The internal force n(s) = F + w g (L - s) (what the part
 * beyond s exerts on the part before it); B theta'' + (r' x n).e_z = 0 with
 * r' = (1 + n.t / EA) t + (n.nu / GA) nu. */
static int ref_rhs(double s, const double y[], double dy[], void *p)
{
    const ref_rod *r = p;
    double c = cos(y[0]), sn = sin(y[0]);
    double nx = r->F[0] + r->w * r->g[0] * (r->L - s), ny = r->F[1] + r->w * r->g[1] * (r->L - s);
    double nt = nx * c + ny * sn, nn = -nx * sn + ny * c;
    double eps = r->EA > 0 ? nt / r->EA : 0, gam = r->GA > 0 ? nn / r->GA : 0;
    dy[0] = y[1];
    dy[1] = -((1 + eps) * nn - gam * nt) / r->B;
    dy[2] = (1 + eps) * c - gam * sn;
    dy[3] = (1 + eps) * sn + gam * c;
    return GSL_SUCCESS;
}

static void ref_shoot(const ref_rod *r, double a, double out[4])
{
    gsl_odeiv2_system sys = {ref_rhs, NULL, 4, (void *)r};
    gsl_odeiv2_driver *d =
        gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-3 * r->L, 1e-13, 1e-13);
    double s = 0, y[4] = {r->theta0, a, 0, 0};
    gsl_odeiv2_driver_apply(d, &s, r->L, y);
    gsl_odeiv2_driver_free(d);
    memcpy(out, y, sizeof y);
}

/* Free end, B (theta'(L) - kappa0) = M: Newton on a = theta'(0) from the given a. */
static double ref_solve_free(const ref_rod *r, double a, double out[4])
{
    for (int it = 0; it < 80; it++) {
        double y0[4], y1[4], da = 1e-7 * (1 + fabs(a));
        ref_shoot(r, a, y0);
        double f0 = r->B * (y0[1] - r->kappa0) - r->M;
        if (fabs(f0) < 1e-12 * r->B / r->L) {
            memcpy(out, y0, sizeof y0);
            return a;
        }
        ref_shoot(r, a + da, y1);
        double step = -f0 * da / (r->B * (y1[1] - y0[1]));
        double lim = 0.5 / r->L;
        a += step > lim ? lim : step < -lim ? -lim : step;
    }
    ref_shoot(r, a, out);
    return a;
}

/* Continuation in a load factor from the natural shape to the loads of *r: the branch
 * that the engine's first solve follows. Returns theta'(0); out as ref_shoot. */
static double ref_free(const ref_rod *r, int steps, double out[4])
{
    ref_rod q = *r;
    double a = r->kappa0;
    for (int k = 1; k <= steps; k++) {
        double lam = (double)k / steps;
        q.w = lam * r->w;
        q.F[0] = lam * r->F[0];
        q.F[1] = lam * r->F[1];
        q.M = lam * r->M;
        a = ref_solve_free(&q, a, out);
    }
    return a;
}

/* Blocking force: the tip held at y = 0 by a frictionless plate (a tip force (0, -F)),
 * theta'(L) = kappa0; Newton in (a, F) by continuation in kappa0 from the straight rod. */
static double ref_block(const ref_rod *r0, int steps, double out[4])
{
    ref_rod r = *r0;
    double a = 0, F = 0;
    for (int k = 1; k <= steps; k++) {
        r.kappa0 = r0->kappa0 * k / steps;
        if (k == 1) {
            F = 1.5 * r.B * r.kappa0 / r.L;
            a = r.kappa0 - F * r.L / r.B;
        }
        for (int it = 0; it < 60; it++) {
            double y0[4], ya[4], yf[4];
            r.F[1] = -F;
            ref_shoot(&r, a, y0);
            double f0 = (y0[1] - r.kappa0) * r.L, g0 = y0[3] / r.L;
            if (fabs(f0) < 1e-13 && fabs(g0) < 1e-13)
                break;
            double da = 1e-7 * (1 + fabs(a)), dF = 1e-7 * (1 + fabs(F));
            ref_shoot(&r, a + da, ya);
            r.F[1] = -(F + dF);
            ref_shoot(&r, a, yf);
            double J00 = (ya[1] - y0[1]) * r.L / da, J01 = (yf[1] - y0[1]) * r.L / dF;
            double J10 = (ya[3] - y0[3]) / r.L / da, J11 = (yf[3] - y0[3]) / r.L / dF;
            double det = J00 * J11 - J01 * J10;
            a -= (f0 * J11 - J01 * g0) / det;
            F -= (J00 * g0 - J10 * f0) / det;
        }
    }
    r.F[1] = -F;
    ref_shoot(&r, a, out);
    return F;
}

/* The hanging rod (no end load): uniform natural curvature only enters through the free
 * end, theta'(L) = kappa_n, so the equilibria form the one-parameter family
 * K(a) = theta'(L; a), a = theta'(0). The first maximum of K is the fold of the extended
 * branch: scan a on a logarithmic grid, then golden section. */
static double ref_hang_fold(const ref_rod *r, double a_lo, double a_hi, double *a_fold,
                            double out[4])
{
    int n = 400;
    double prev = -1e300, q = pow(a_hi / a_lo, 1.0 / n), a = a_lo, lo = NAN, hi = NAN;
    for (int i = 0; i <= n; i++, a *= q) {
        ref_shoot(r, a, out);
        if (out[1] < prev) {
            lo = a / (q * q);
            hi = a;
            break;
        }
        prev = out[1];
    }
    if (isnan(lo))
        return NAN;
    double gr = 0.5 * (sqrt(5.0) - 1), x1 = hi - gr * (hi - lo), x2 = lo + gr * (hi - lo), f1, f2;
    ref_shoot(r, x1, out);
    f1 = out[1];
    ref_shoot(r, x2, out);
    f2 = out[1];
    while (hi - lo > 1e-9 * hi) {
        if (f1 > f2) {
            hi = x2, x2 = x1, f2 = f1, x1 = hi - gr * (hi - lo);
            ref_shoot(r, x1, out);
            f1 = out[1];
        } else {
            lo = x1, x1 = x2, f1 = f2, x2 = lo + gr * (hi - lo);
            ref_shoot(r, x2, out);
            f2 = out[1];
        }
    }
    *a_fold = 0.5 * (lo + hi);
    ref_shoot(r, *a_fold, out);
    return out[1];
}

/* ---- exact natural shapes ---------------------------------------------------------- */

/* Frame from tangent t and normal n: columns d1 = n (orthogonalised), d2 = t x n, d3 = t. */
static void frame_of(const double t_in[3], const double n_in[3], double R[9])
{
    double t[3], n[3], lt = sqrt(t_in[0] * t_in[0] + t_in[1] * t_in[1] + t_in[2] * t_in[2]);
    for (int i = 0; i < 3; i++)
        t[i] = t_in[i] / lt;
    double dn = n_in[0] * t[0] + n_in[1] * t[1] + n_in[2] * t[2];
    for (int i = 0; i < 3; i++)
        n[i] = n_in[i] - dn * t[i];
    double ln = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (int i = 0; i < 3; i++)
        n[i] /= ln;
    double b[3] = {t[1] * n[2] - t[2] * n[1], t[2] * n[0] - t[0] * n[2], t[0] * n[1] - t[1] * n[0]};
    for (int i = 0; i < 3; i++) {
        R[3 * i] = n[i];
        R[3 * i + 1] = b[i];
        R[3 * i + 2] = t[i];
    }
}

/* Position at s on the rod of constant material strain u (a helix): x0 + R0 int_0^s
 * exp(sigma [u]x) e3 d sigma, by Rodrigues. */
static void helix_point(const double x0[3], const double R0[9], const double u[3], double s,
                        double out[3])
{
    double w = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]), v[3];
    if (w * s < 1e-8) {
        v[0] = 0.5 * u[1] * s * s, v[1] = -0.5 * u[0] * s * s, v[2] = s;
    } else {
        double a[3] = {u[0] / w, u[1] / w, u[2] / w}, ae = a[2];
        double c1 = sin(w * s) / w, c2 = (1 - cos(w * s)) / w;
        /* a x e3 = (a1, -a0, 0) */
        v[0] = ae * a[0] * s + c1 * (-ae * a[0]) + c2 * a[1];
        v[1] = ae * a[1] * s + c1 * (-ae * a[1]) - c2 * a[0];
        v[2] = ae * a[2] * s + c1 * (1 - ae * a[2]);
    }
    for (int i = 0; i < 3; i++)
        out[i] = x0[i] + R0[3 * i] * v[0] + R0[3 * i + 1] * v[1] + R0[3 * i + 2] * v[2];
}

/* Largest distance of the nodes from the helix of the definition's natural strain. */
static double arc_error(const bc_rod *r, const bc_rod_def *d)
{
    int n = d->segments;
    double *xyz = malloc(3 * (size_t)(n + 1) * sizeof *xyz), R0[9], e = 0;
    double u[3] = {-d->kappa_n * sin(d->bend_angle) + d->intrinsic_curvature[0],
                   d->kappa_n * cos(d->bend_angle) + d->intrinsic_curvature[1],
                   d->intrinsic_curvature[2]};
    frame_of(d->tangent, d->normal, R0);
    CHECK_OK(bc_rod_centerline(r, xyz, n + 1));
    for (int j = 0; j <= n; j++) {
        double p[3];
        helix_point(d->origin, R0, u, d->length * j / n, p);
        double dj = dist3(p, xyz + 3 * j);
        if (!(dj <= e))
            e = dj;
    }
    free(xyz);
    return e / d->length;
}

/* ---- tests ------------------------------------------------------------------------- */

static void test_defaults(void)
{
    bc_rod_def d = bc_rod_def_default();
    CHECK(d.length > 0 && d.segments >= 2 && d.bending_stiffness > 0);
    CHECK(d.start == BC_ROD_CLAMPED && d.end == BC_ROD_FREE);
    CHECK(d.clamp == BC_ROD_CLAMP_HALF_CELL);
    CHECK(d.max_iterations > 0 && d.tolerance > 0);
    bc_rod *r = make(&d);
    if (!r)
        return;
    bc_rod_point p;
    CHECK_OK(bc_rod_current(r, &p));
    CHECK_ABS(p.tip[0], d.length, 1e-15 * d.length);
    CHECK_ABS(p.tip[1], 0, 1e-15 * d.length);
    bc_rod_info info;
    CHECK_OK(bc_rod_get_info(r, &info));
    CHECK(info.nodes == d.segments + 1);
    /* 3D, half-cell clamp: 6 DOFs per node and segment beyond the clamped first node. */
    CHECK(info.unknowns == 6 * d.segments);
    CHECK(info.bytes > 0);
    CHECK_OK(bc_rod_solve(r, 0.0, &p, NULL));
    check_point(&p, "default");
    CHECK_ABS(p.energy, 0, 1e-20);
    bc_rod_destroy(r);
    bc_rod_destroy(NULL);
}

/* Every field out of range: BC_ERR_INVALID with the field named. */
static void bad_(bc_rod_def d, const char *field, const char *what, int line)
{
    bc_rod *r = NULL;
    bc_clear_error();
    int s = bc_rod_create(&d, &r);
    if (s != BC_ERR_INVALID)
        T_FAIL("line %d: %s: bc_rod_create returned %d, expected BC_ERR_INVALID (%s)", line, what,
               s, bc_last_error());
    else if (!strstr(bc_last_error(), field))
        T_FAIL("line %d: %s: message '%s' does not name '%s'", line, what, bc_last_error(), field);
    if (r) {
        T_FAIL("line %d: %s: a rod was returned", line, what);
        bc_rod_destroy(r);
    }
}
#define BAD(stmt, field)                                                                           \
    do {                                                                                           \
        bc_rod_def d_ = nd_def(10, 0);                                                             \
        stmt;                                                                                      \
        bad_(d_, field, #stmt, __LINE__);                                                          \
    } while (0)
#define BADP(stmt, field)                                                                          \
    do {                                                                                           \
        bc_rod_def d_ = nd_def(10, 1);                                                             \
        stmt;                                                                                      \
        bad_(d_, field, #stmt, __LINE__);                                                          \
    } while (0)

static void test_invalid_inputs(void)
{
    double nan = NAN, inf = INFINITY;
    BAD(d_.length = 0, "length");
    BAD(d_.length = -1, "length");
    BAD(d_.length = nan, "length");
    BAD(d_.length = inf, "length");
    BAD(d_.length = 1e27, "length = 1e+27 m: must be in [1e-06, 1000] m");
    BAD(d_.bending_stiffness = 1e300,
        "bending_stiffness = 1e+300 N m^2: must be in [1e-15, 1e+06]");
    BAD(d_.kappa_n = 1e30, "kappa_n = 1e+30 1/m: must be in [-1e+07, 1e+07] 1/m");
    BAD(d_.weight_per_length = 1e300, "weight_per_length = 1e+300 N/m: must be in");
    BAD(d_.end_force[1] = 1e300, "end_force[1] = 1e+300 N: must be in [-1e+09, 1e+09] N");
    BAD(d_.origin[0] = -1e30, "origin[0] = -1e+30 m: must be in [-1000, 1000] m");
    BAD(d_.stretch_stiffness = 1e300, "stretch_stiffness = 1e+300 N: must be in (0, 1e+12] N");
    BAD(d_.segments = 1, "segments");
    BAD(d_.segments = 0, "segments");
    BAD(d_.segments = -3, "segments");
    BAD(d_.segments = 10000001, "segments");
    BAD(d_.bending_stiffness = 0, "bending_stiffness");
    BAD(d_.bending_stiffness = -1, "bending_stiffness");
    BAD(d_.bending_stiffness = nan, "bending_stiffness");
    BAD(d_.bending_stiffness = inf, "bending_stiffness");
    BAD(d_.bending_stiffness_2 = 0, "bending_stiffness_2");
    BAD(d_.bending_stiffness_2 = -1, "bending_stiffness_2");
    BAD(d_.bending_stiffness_2 = inf, "bending_stiffness_2");
    BAD(d_.twist_stiffness = -1, "twist_stiffness");
    BAD(d_.twist_stiffness = 0, "twist_stiffness");
    BAD(d_.twist_stiffness = inf, "twist_stiffness");
    BAD(d_.stretch_stiffness = 0, "stretch_stiffness");
    BAD(d_.stretch_stiffness = -1, "stretch_stiffness");
    BAD(d_.shear_stiffness = 0, "shear_stiffness");
    BAD(d_.shear_stiffness = -1, "shear_stiffness");
    BAD(d_.weight_per_length = nan, "weight_per_length");
    BAD(d_.weight_per_length = inf, "weight_per_length");
    BAD(d_.gravity[1] = nan, "gravity");
    BAD((d_.weight_per_length = 1, d_.gravity[1] = 0), "gravity");
    BAD(d_.kappa_n = nan, "kappa_n");
    BAD(d_.kappa_n = -inf, "kappa_n");
    BAD(d_.bend_angle = nan, "bend_angle");
    BAD(d_.intrinsic_curvature[2] = nan, "intrinsic_curvature");
    BAD(d_.origin[0] = nan, "origin");
    BAD(d_.tangent[0] = 0, "tangent");
    BAD(d_.tangent[2] = nan, "tangent");
    BAD((d_.normal[0] = 2, d_.normal[1] = 0), "normal");
    BAD(d_.normal[1] = 0, "normal");
    BAD(d_.normal[2] = nan, "normal");
    BAD(d_.start = -1, "start");
    BAD(d_.start = 3, "start");
    BAD(d_.clamp = -1, "clamp");
    BAD(d_.clamp = 2, "clamp");
    BAD(d_.end = -1, "end");
    BAD(d_.end = 3, "end");
    BAD((d_.end = BC_ROD_PINNED, d_.end_position[0] = nan), "end_position");
    BAD((d_.end = BC_ROD_CLAMPED, d_.end_position[0] = 1, d_.end_tangent[0] = 0,
         d_.end_tangent[1] = 0, d_.end_tangent[2] = 0),
        "end_tangent");
    BAD((d_.end = BC_ROD_CLAMPED, d_.end_position[0] = 1, d_.end_tangent[0] = 0,
         d_.end_tangent[1] = 1, d_.end_normal[0] = 0, d_.end_normal[1] = 1),
        "end_normal");
    BAD(d_.end_fix[1] = 2, "end_fix");
    BAD(d_.end_fix[0] = -1, "end_fix");
    BAD(d_.end_force[1] = nan, "end_force");
    BAD(d_.end_force[0] = inf, "end_force");
    BAD(d_.end_moment[2] = nan, "end_moment");
    BAD(d_.planar = 2, "planar");
    BAD(d_.planar = -1, "planar");
    BAD(d_.plane_contact = 2, "plane_contact");
    BAD((d_.plane_contact = 1, d_.plane_point[1] = nan), "plane_point");
    BAD((d_.plane_contact = 1, d_.plane_normal[0] = d_.plane_normal[1] = d_.plane_normal[2] = 0),
        "plane_normal");
    BAD((d_.plane_contact = 1, d_.plane_stiffness = -1), "plane_stiffness");
    BAD((d_.plane_contact = 1, d_.plane_stiffness = 0), "plane_stiffness");
    BAD(d_.self_contact = 2, "self_contact");
    BAD(d_.tube_radius = -1e-3, "tube_radius");
    BAD(d_.tube_radius = nan, "tube_radius");
    BAD((d_.self_contact = 1, d_.tube_radius = 0), "tube_radius");
    BAD((d_.self_contact = 1, d_.tube_radius = 0.01, d_.contact_stiffness = -1),
        "contact_stiffness");
    BAD(d_.param = -1, "param");
    BAD(d_.param = 3, "param");
    BAD((d_.param = BC_ROD_PARAM_END_FORCE,
         d_.param_direction[0] = d_.param_direction[1] = d_.param_direction[2] = 0),
        "param_direction");
    BAD((d_.param = BC_ROD_PARAM_END_FORCE, d_.param_direction[0] = nan), "param_direction");
    BAD(d_.param = BC_ROD_PARAM_END_POSITION, "param"); /* a free end, nothing held */
    BAD(d_.tolerance = 0, "tolerance");
    BAD(d_.tolerance = -1e-10, "tolerance");
    BAD(d_.tolerance = nan, "tolerance");
    BAD(d_.max_iterations = 0, "max_iterations");
    BAD(d_.step_initial = 0, "step_initial");
    BAD(d_.step_initial = nan, "step_initial");
    BAD(d_.step_min = 0, "step_min");
    BAD(d_.step_min = -1, "step_min");
    BAD((d_.step_min = 1e-3, d_.step_max = 1e-4), "step_");
    BAD(d_.step_max = nan, "step_max");
    BAD(d_.max_steps = 0, "max_steps");
    /* A free start and a free end: no support. */
    BAD(d_.start = BC_ROD_FREE, "start");
    /* Planar mode: everything in the plane. */
    BADP(d_.tangent[2] = 1, "tangent");
    BADP((d_.weight_per_length = 1, d_.gravity[2] = 0.5), "gravity");
    BADP(d_.end_force[2] = 1, "end_force");
    BADP((d_.kappa_n = 1, d_.bend_angle = 1), "bend_angle");
    BADP(d_.intrinsic_curvature[2] = 1, "intrinsic_curvature");
    {
        double prof[11];
        for (int j = 0; j < 11; j++)
            prof[j] = 1;
        prof[4] = nan;
        BAD(d_.curvature_profile = prof, "curvature_profile");
    }
    /* NULL arguments. */
    bc_rod *r = NULL;
    bc_rod_def d = nd_def(10, 0);
    CHECK_STATUS(bc_rod_create(NULL, &r), BC_ERR_INVALID);
    CHECK_STATUS(bc_rod_create(&d, NULL), BC_ERR_INVALID);
    /* Calls on a valid rod. */
    r = make(&d);
    if (!r)
        return;
    double xyz[3 * 11], r9[9 * 10], vals[3] = {0.5, 0.2, 1.0}, dir0[3] = {0, 0, 0};
    bc_rod_point pts[4];
    int count = -1;
    CHECK_STATUS(bc_rod_solve(r, NAN, NULL, NULL), BC_ERR_INVALID);
    CHECK_STATUS(bc_rod_solve(r, INFINITY, NULL, NULL), BC_ERR_INVALID);
    CHECK_STATUS(bc_rod_trace(r, vals, 3, 4, pts, &count, NULL), BC_ERR_INVALID);
    CHECK_STATUS(bc_rod_trace(r, vals, 0, 4, pts, &count, NULL), BC_ERR_INVALID);
    CHECK_STATUS(bc_rod_trace(r, NULL, 1, 4, pts, &count, NULL), BC_ERR_INVALID);
    CHECK_STATUS(bc_rod_trace(r, vals, 1, 4, NULL, &count, NULL), BC_ERR_INVALID);
    CHECK_STATUS(bc_rod_centerline(r, xyz, 10), BC_ERR_INVALID);
    CHECK_MESSAGE("capacity");
    CHECK_STATUS(bc_rod_frames(r, r9, 9), BC_ERR_INVALID);
    CHECK_STATUS(bc_rod_set_param(r, 7, NULL), BC_ERR_INVALID);
    CHECK_MESSAGE("param");
    CHECK_STATUS(bc_rod_set_param(r, BC_ROD_PARAM_END_FORCE, dir0), BC_ERR_INVALID);
    CHECK_MESSAGE("param_direction");
    int fix[3] = {0, 2, 0};
    CHECK_STATUS(bc_rod_set_end_fix(r, fix), BC_ERR_INVALID);
    CHECK_OK(bc_rod_centerline(r, xyz, 11));
    CHECK_OK(bc_rod_frames(r, r9, 10));
    xyz[7] = NAN;
    CHECK_STATUS(bc_rod_set_state(r, xyz, r9), BC_ERR_INVALID);
    xyz[7] = 0;
    r9[0] = 2; /* not a rotation */
    CHECK_STATUS(bc_rod_set_state(r, xyz, r9), BC_ERR_INVALID);
    CHECK_STATUS(bc_rod_get_info(r, NULL), BC_ERR_INVALID);
    CHECK_STATUS(bc_rod_current(r, NULL), BC_ERR_INVALID);
    /* The rod is still usable. */
    bc_rod_point p;
    CHECK_OK(bc_rod_solve(r, 1.0, &p, NULL));
    check_point(&p, "after bad calls");
    bc_rod_destroy(r);
}

/* The natural shape is exactly the arc, node for node, in the plane and in 3D. */
static void test_arc_exact(void)
{
    const double ks[] = {0.5, -1.3, PI, 2 * PI};
    for (int planar = 0; planar <= 1; planar++)
        for (int i = 0; i < 4; i++) {
            bc_rod_def d = nd_def(50, planar);
            d.kappa_n = ks[i];
            bc_rod *r = make(&d);
            if (!r)
                continue;
            double e0 = arc_error(r, &d);
            bc_rod_point p;
            CHECK_OK(bc_rod_current(r, &p));
            double h = 1.0 / d.segments;
            /* The angle of the tangent at s = L: kappa L exactly; modulo 2 pi. */
            double ang = planar ? ks[i] : fabs(ks[i]);
            (void)h;
            if (planar || ang <= PI)
                CHECK_ABS(remainder(p.tip_angle - ang, 2 * PI), 0, 1e-12);
            CHECK_OK(bc_rod_solve(r, ks[i], &p, NULL));
            check_point(&p, "arc");
            double e1 = arc_error(r, &d);
            if (!(e0 < 1e-12 && e1 < 1e-12))
                T_FAIL("kappa L = %g, planar %d: nodes off the arc by %.3g (created), %.3g "
                       "(solved)",
                       ks[i], planar, e0, e1);
            CHECK_ABS(p.energy, 0, 1e-20);
            CHECK_ABS(p.potential, 0, 1e-20);
            if (i == 3) /* the closed circle */
                CHECK_ABS(sqrt(p.tip[0] * p.tip[0] + p.tip[1] * p.tip[1] + p.tip[2] * p.tip[2]), 0,
                          1e-12);
            bc_rod_destroy(r);
        }
    /* 3D: a rotated, shifted clamp, a bend direction beta, and a helix with twist. */
    for (int c = 0; c < 3; c++) {
        bc_rod_def d = nd_def(64, 0);
        d.length = 0.7;
        d.origin[0] = 0.3, d.origin[1] = -1.2, d.origin[2] = 2.0;
        d.tangent[0] = 0.2, d.tangent[1] = -0.5, d.tangent[2] = 0.8;
        d.normal[0] = 1, d.normal[1] = 0.3, d.normal[2] = 0;
        d.kappa_n = c == 2 ? 2 * PI / d.length : 3.1;
        d.bend_angle = c == 0 ? 0.7 : c == 1 ? -2.0 : PI / 2;
        if (c == 1) {
            d.intrinsic_curvature[0] = 0.4;
            d.intrinsic_curvature[2] = 5.0; /* twist: a helix */
        }
        bc_rod *r = make(&d);
        if (!r)
            continue;
        double e0 = arc_error(r, &d);
        bc_rod_point p;
        CHECK_OK(bc_rod_solve(r, d.kappa_n, &p, NULL));
        check_point(&p, "3D arc");
        double e1 = arc_error(r, &d);
        if (!(e0 < 1e-12 && e1 < 1e-12))
            T_FAIL("3D case %d: nodes off the helix by %.3g L (created), %.3g L (solved)", c, e0,
                   e1);
        if (c == 2)
            CHECK_ABS(dist3(p.tip, d.origin) / d.length, 0, 1e-12);
        CHECK_ABS(p.energy, 0, 1e-18);
        bc_rod_destroy(r);
    }
    /* Closing the circle by continuation in kappa_n from the straight rod, planar: the tip
     * follows the arc at every recorded curvature, and comes back to the clamp at 2 pi. */
    bc_rod_def d = nd_def(100, 1);
    bc_rod *r = make(&d);
    if (!r)
        return;
    double vals[9];
    for (int i = 0; i < 9; i++)
        vals[i] = 2 * PI * i / 8;
    bc_rod_point pts[MAXPTS];
    int count = 0;
    bc_rod_stats st;
    CHECK_OK(bc_rod_trace(r, vals, 9, MAXPTS, pts, &count, &st));
    CHECK(count == 9);
    CHECK(st.folds == 0);
    for (int i = 0; i < count; i++) {
        check_point(&pts[i], "trace to the circle");
        double k = pts[i].kappa_n, x = k == 0 ? 1 : sin(k) / k, y = k == 0 ? 0 : (1 - cos(k)) / k;
        /* to the Newton tolerance (the created rod above: to round-off) */
        CHECK_ABS(pts[i].tip[0], x, 1e-9);
        CHECK_ABS(pts[i].tip[1], y, 1e-9);
        CHECK_ABS(pts[i].energy, 0, 1e-16);
    }
    if (count == 9) {
        CHECK_ABS(pts[8].kappa_n, 2 * PI, 1e-12);
        CHECK_ABS(pts[8].tip[0], 0, 1e-9);
        CHECK_ABS(pts[8].tip[1], 0, 1e-9);
        CHECK_ABS(pts[8].tip_angle, 2 * PI, 1e-9);
        d.kappa_n = 2 * PI;
        double e = arc_error(r, &d);
        if (!(e < 1e-9))
            T_FAIL("traced circle: nodes off by %.3g", e);
    }
    bc_rod_destroy(r);
}

/* ---- the reference tables at N = 200 and 400 ---------------------------------------------
 * Each value against the shooting of the same continuum rod (extensible and shearable with
 * the engine's default EA and GA): within 1e-4 at N = 400; N = 200 and the Richardson
 * extrapolation of the two are printed and written to rod_validation.csv. N = 200 alone
 * reaches 1e-4 for the tip loads and most values, not for the stiffest cases (w = 25, the
 * elastica near its bifurcation, kappa_0 L = 3 pi / 2 with w = 5): see the errors printed.
 * Scalars (deflection, rotation, ...) relative to max(|value|, 0.1); the tip position as a
 * vector, relative to its distance from the clamp. The shooting of the inextensible,
 * unshearable rod reproduces the tables (see the top of this file) to their 6 decimals
 * (within 1e-6), except (kappa_0 L, w) = (1, 1.726), whose (0.934048, 0.282273) is
 * (0.9340496, 0.2822699) here and in the independent RK4 shooting: 3.1e-6 off in y, beyond
 * the rounding (checked to 5e-6). */
static void report_(const char *c, double param, const char *quantity, double v200, double v400,
                    double ref, double table, double scale, double e200, double e400, double eext)
{
    if (g_csv)
        fprintf(g_csv, "%s,%.9g,%s,%.12g,%.9g,%.12g,%.12g,%.12g,%.3e,%.3e,%.3e\n", c, param,
                quantity, ref, table, v200, v400, (4 * v400 - v200) / 3, e200, e400, eext);
    fprintf(stderr,
            "  %-14s %8.5f %-10s ref %11.7f (/%.3f): err N=200 %.2e, N=400 %.2e, extrap. "
            "%.2e\n",
            c, param, quantity, ref, scale, e200, e400, eext);
}

static void check_table_(const char *c, double param, const char *quantity, double v200,
                         double v400, double ref, double ref_inext, double table, int line)
{
    double scale = fmax(fabs(ref), 0.1), ext = (4 * v400 - v200) / 3;
    double e200 = fabs(v200 - ref) / scale, e400 = fabs(v400 - ref) / scale,
           eext = fabs(ext - ref) / scale;
    report_(c, param, quantity, v200, v400, ref, table, scale, e200, e400, eext);
    if (!(e400 <= 1e-4) || !(e200 <= 1e-3))
        T_FAIL("line %d: %s at %g, %s: %.12g (N = 200), %.12g (N = 400), reference %.12g: "
               "errors %.3g, %.3g",
               line, c, param, quantity, v200, v400, ref, e200, e400);
    if (!isnan(table) && !(fabs(ref_inext - table) <= 5e-6))
        T_FAIL("line %d: %s at %g, %s: the inextensible shooting %.9g is not the table's %.6f",
               line, c, param, quantity, ref_inext, table);
}
#define check_table(c, param, quantity, v200, v400, ref, ref_inext, table)                         \
    check_table_((c), (param), (quantity), (v200), (v400), (ref), (ref_inext), (table), __LINE__)

/* The tip (x, y) at N = 200 and 400 against the shooting y[2], y[3] (and the inextensible
 * yi against the table). */
static void check_tip_(const char *c, double param, const bc_rod_point *a, const bc_rod_point *b,
                       const double y[4], const double yi[4], const double table[2], int line)
{
    double scale = hypot(y[2], y[3]);
    double e200 = hypot(a->tip[0] - y[2], a->tip[1] - y[3]) / scale;
    double e400 = hypot(b->tip[0] - y[2], b->tip[1] - y[3]) / scale;
    double eext =
        hypot((4 * b->tip[0] - a->tip[0]) / 3 - y[2], (4 * b->tip[1] - a->tip[1]) / 3 - y[3]) /
        scale;
    for (int i = 0; i < 2; i++)
        report_(c, param, i ? "y_tip" : "x_tip", a->tip[i], b->tip[i], y[2 + i], table[i], scale,
                e200, e400, eext);
    if (!(e400 <= 1e-4) || !(e200 <= 1e-3))
        T_FAIL("line %d: %s at %g: tip (%.9f, %.9f) (N = 200), (%.9f, %.9f) (N = 400), reference "
               "(%.9f, %.9f): errors %.3g, %.3g of |tip|",
               line, c, param, a->tip[0], a->tip[1], b->tip[0], b->tip[1], y[2], y[3], e200, e400);
    for (int i = 0; i < 2; i++)
        if (!(fabs(yi[2 + i] - table[i]) <= 5e-6))
            T_FAIL("line %d: %s at %g: the inextensible shooting %.9f is not the table's %.6f",
                   line, c, param, yi[2 + i], table[i]);
}
#define check_tip(c, param, a, b, y, yi, table)                                                    \
    check_tip_((c), (param), (a), (b), (y), (yi), (table), __LINE__)

/* Cantilever under a tip load P L^2 / B = 0.5 .. 10, one END_FORCE trace; 3D at N = 200
 * gives the planar result. */
static void test_tip_load(void)
{
    static const double P[5] = {0.5, 1, 2, 5, 10};
    static const double defl[5] = {0.162144, 0.301721, 0.493457, 0.713792, 0.810609};
    static const double shorten[5] = {0.015919, 0.056433, 0.160642, 0.387628, 0.554996};
    static const double rot[5] = {0.244534, 0.461352, 0.781750, 1.215368, 1.430286};
    bc_rod_point pts[3][MAXPTS];
    const int Ns[3] = {200, 400, 200}, planar[3] = {1, 1, 0};
    int count[3] = {0, 0, 0};
    for (int k = 0; k < 3; k++) {
        bc_rod_def d = nd_def(Ns[k], planar[k]);
        d.param = BC_ROD_PARAM_END_FORCE;
        d.param_direction[0] = 0, d.param_direction[1] = -1, d.param_direction[2] = 0;
        bc_rod *r = make(&d);
        if (!r)
            return;
        bc_rod_stats st;
        CHECK_OK(bc_rod_trace(r, P, 5, MAXPTS, pts[k], &count[k], &st));
        CHECK(count[k] == 5);
        CHECK(st.folds == 0);
        fprintf(stderr, "  tip load, N = %d %s: %d steps, %d Newton iterations, %.3f ms\n", Ns[k],
                planar[k] ? "planar" : "3D", st.steps, st.iterations, 1e3 * st.time_s);
        for (int i = 0; i < count[k]; i++) {
            bc_rod_point *p = &pts[k][i];
            check_point(p, "tip load");
            CHECK_REL(p->param, P[i], 1e-12);
            CHECK_ABS(p->tip[2], 0, 1e-12);
            CHECK(p->stable);
            /* The clamp carries the load. */
            CHECK_REL(p->reaction[1], P[i], 1e-6);
            CHECK_ABS(p->reaction[0], 0, 1e-6 * P[i]);
        }
        bc_rod_destroy(r);
    }
    if (count[0] != 5 || count[1] != 5 || count[2] != 5)
        return;
    for (int i = 0; i < 5; i++) {
        ref_rod q = ref_nd();
        q.F[1] = -P[i];
        double y[4], yi[4];
        ref_free(&q, 20, y);
        q.EA = q.GA = 0;
        ref_free(&q, 20, yi);
        const bc_rod_point *a = &pts[0][i], *b = &pts[1][i], *c = &pts[2][i];
        check_table("tip_load", P[i], "deflection", -a->tip[1], -b->tip[1], -y[3], -yi[3], defl[i]);
        check_table("tip_load", P[i], "shortening", 1 - a->tip[0], 1 - b->tip[0], 1 - y[2],
                    1 - yi[2], shorten[i]);
        /* signed in the plane (positive towards the normal), unsigned in 3D */
        check_table("tip_load", P[i], "rotation", -a->tip_angle, -b->tip_angle, -y[0], -yi[0],
                    rot[i]);
        CHECK(a->tip_angle < 0);
        /* 3D and planar agree to the Newton accuracy of the recorded points */
        CHECK_ABS(c->tip[0], a->tip[0], 1e-6);
        CHECK_ABS(c->tip[1], a->tip[1], 1e-6);
        CHECK_ABS(c->tip_angle, -a->tip_angle, 1e-6);
    }
}

/* Cantilever under its own weight w L^3 / B = 1, 3, 10, 25. */
static void test_own_weight(void)
{
    static const double w[4] = {1, 3, 10, 25};
    static const double xt[4] = {0.991246, 0.931511, 0.656354, 0.386160};
    static const double de[4] = {0.123471, 0.339648, 0.700200, 0.855900};
    for (int i = 0; i < 4; i++) {
        bc_rod_point p[2];
        int bad = 0;
        for (int k = 0; k < 2; k++) {
            bc_rod_def d = nd_def(200 << k, 1);
            d.weight_per_length = w[i];
            bad |= solve_def(&d, &p[k]);
            CHECK_REL(p[k].reaction[1], w[i], 1e-6);
            CHECK(p[k].stable);
        }
        if (bad)
            continue;
        ref_rod q = ref_nd();
        q.w = w[i];
        double y[4], yi[4];
        ref_free(&q, 20, y);
        q.EA = q.GA = 0;
        ref_free(&q, 20, yi);
        check_table("own_weight", w[i], "x_tip", p[0].tip[0], p[1].tip[0], y[2], yi[2], xt[i]);
        check_table("own_weight", w[i], "deflection", -p[0].tip[1], -p[1].tip[1], -y[3], -yi[3],
                    de[i]);
        /* 3D, one case: the same. */
        if (i == 2) {
            bc_rod_point p3;
            bc_rod_def d = nd_def(200, 0);
            d.weight_per_length = w[i];
            if (!solve_def(&d, &p3)) {
                CHECK_ABS(p3.tip[0], p[0].tip[0], 1e-6);
                CHECK_ABS(p3.tip[1], p[0].tip[1], 1e-6);
                CHECK_ABS(p3.tip[2], 0, 1e-12);
            }
        }
    }
}

/* Naturally curved cantilevers with gravity, (kappa_0 L, w) -> tip. */
static void test_curved_gravity(void)
{
    static const double kw[5][2] = {
        {1, 1.726}, {PI / 2, 0.5}, {PI, 1.726}, {1.5 * PI, 5}, {-PI / 2, 5}};
    static const double tip[5][2] = {{0.934048, 0.282273},
                                     {0.669798, 0.610358},
                                     {0.017119, 0.629131},
                                     {-0.188659, 0.092498},
                                     {0.405557, -0.765548}};
    for (int i = 0; i < 5; i++) {
        bc_rod_point p[2];
        int bad = 0;
        for (int k = 0; k < 2; k++) {
            bc_rod_def d = nd_def(200 << k, 1);
            d.kappa_n = kw[i][0];
            d.weight_per_length = kw[i][1];
            bad |= solve_def(&d, &p[k]);
            CHECK_REL(p[k].reaction[1], kw[i][1], 1e-6);
        }
        if (bad)
            continue;
        ref_rod q = ref_nd();
        q.kappa0 = kw[i][0];
        q.w = kw[i][1];
        double y[4], yi[4];
        ref_free(&q, 40, y);
        q.EA = q.GA = 0;
        ref_free(&q, 40, yi);
        char c[64];
        snprintf(c, sizeof c, "curved_k%.4f", kw[i][0]);
        check_tip(c, kw[i][1], &p[0], &p[1], y, yi, tip[i]);
    }
}

/* Euler's elastica: the clamped-free column under a dead compressive end load, onto the
 * buckled branch with a small natural curvature, which is then removed, and traced in the
 * end force to the loads of the table. */
static int elastica_run(int n, bc_rod_point *pts)
{
    static const double ratio[4] = {1.035121, 1.151720, 1.393204, 1.884801};
    bc_rod_def d = nd_def(n, 1);
    d.kappa_n = 0.01;
    d.param = BC_ROD_PARAM_END_FORCE;
    d.param_direction[0] = -1, d.param_direction[1] = 0, d.param_direction[2] = 0;
    bc_rod *r = make(&d);
    if (!r)
        return 0;
    bc_rod_point p;
    int count = 0;
    const double p0 = 1.02 * P_CR;
    CHECK_OK(bc_rod_solve(r, p0, &p, NULL));
    check_point(&p, "imperfect column");
    CHECK(p.tip[1] > 0.1);
    CHECK_OK(bc_rod_set_param(r, BC_ROD_PARAM_CURVATURE, NULL));
    CHECK_OK(bc_rod_solve(r, 0.0, &p, NULL));
    check_point(&p, "perfect column");
    CHECK_ABS(p.kappa_n, 0, 0);
    CHECK(p.tip[1] > 0.1);
    CHECK(p.stable);
    double dir[3] = {-1, 0, 0}, vals[4];
    CHECK_OK(bc_rod_set_param(r, BC_ROD_PARAM_END_FORCE, dir));
    for (int i = 0; i < 4; i++)
        vals[i] = ratio[i] * P_CR - p0;
    CHECK_OK(bc_rod_trace(r, vals, 4, 4, pts, &count, NULL));
    CHECK(count == 4);
    for (int i = 0; i < count; i++) {
        check_point(&pts[i], "elastica");
        CHECK_REL(pts[i].reaction[0], ratio[i] * P_CR, 1e-6);
        CHECK(pts[i].stable);
    }
    bc_rod_destroy(r);
    return count;
}

static void test_elastica(void)
{
    static const double ratio[4] = {1.035121, 1.151720, 1.393204, 1.884801};
    static const double xt[4] = {0.932432, 0.741020, 0.456947, 0.123160};
    static const double yt[4] = {0.323900, 0.593208, 0.762760, 0.803171};
    bc_rod_point a[4], b[4];
    if (elastica_run(200, a) != 4 || elastica_run(400, b) != 4)
        return;
    for (int i = 0; i < 4; i++) {
        double angle = (30.0 + 30 * i) * PI / 180, P = ratio[i] * P_CR, y[4], yi[4];
        double table[2] = {xt[i], yt[i]};
        ref_rod q = ref_nd();
        q.F[0] = -P;
        ref_solve_free(&q, sqrt(2 * P * (1 - cos(angle))), y);
        q.EA = q.GA = 0;
        ref_solve_free(&q, sqrt(2 * P * (1 - cos(angle))), yi);
        check_tip("elastica", ratio[i], &a[i], &b[i], y, yi, table);
        /* the table's angle is exact; its loads are rounded to 1e-6 */
        check_table("elastica", ratio[i], "tip_angle", a[i].tip_angle, b[i].tip_angle, y[0], yi[0],
                    NAN);
        CHECK_ABS(yi[0], angle, 1e-5);
    }
}

/* The straight column: stable below P_cr, unstable above it (one mode in the plane, two in
 * 3D); P_cr of the discrete rod within 1e-4. */
static void test_column_stability(void)
{
    static const double ratio[4] = {0.5, 0.999, 1.001, 1.2};
    for (int planar = 1; planar >= 0; planar--)
        for (int i = 0; i < 4; i++) {
            bc_rod_def d = nd_def(100, planar);
            d.end_force[0] = -ratio[i] * P_CR;
            /* the straight branch itself: traced (bc_rod_solve would let the column buckle
             * onto its stable branch above P_cr) */
            bc_rod *r = make(&d);
            if (!r)
                continue;
            bc_rod_point p;
            int count = 0;
            double zero = 0;
            int s = bc_rod_trace(r, &zero, 1, 1, &p, &count, NULL);
            bc_rod_destroy(r);
            if (s || count != 1) {
                T_FAIL("straight column at P / P_cr = %g: %d %s", ratio[i], s, bc_last_error());
                continue;
            }
            check_point(&p, "column");
            CHECK_ABS(p.tip[1], 0, 1e-14);
            CHECK_ABS(p.tip[2], 0, 1e-14);
            int expect = ratio[i] < 1 ? 0 : planar ? 1 : 2;
            if (p.negative_modes != expect)
                T_FAIL("straight column at P / P_cr = %g, %s: %d negative modes, expected %d",
                       ratio[i], planar ? "planar" : "3D", p.negative_modes, expect);
            CHECK(p.stable == (expect == 0));
        }
}

/* Blocking force: clamped, tip held at its rest height by a frictionless plate. */
static void test_block(void)
{
    static const double kL[6] = {0.01, 0.45, 1.25, 2.05, 2.85, 3.65};
    /* F L^2 / B of the propped elastica, tests/data/blocking_force_elastica.csv to 3 decimals */
    static const double table[6] = {NAN, 0.676, 1.890, 3.143, 4.467, 5.906};
    const double a = 0.01; /* tube radius: the centerline keeps this distance from the plate */
    bc_rod_def d = nd_def(200, 1);
    d.plane_contact = 1;
    d.tube_radius = a;
    d.plane_point[0] = 0, d.plane_point[1] = a, d.plane_point[2] = 0;
    d.plane_normal[0] = 0, d.plane_normal[1] = -1, d.plane_normal[2] = 0;
    bc_rod *r = make(&d);
    if (!r)
        return;
    bc_rod_point pts[MAXPTS];
    int count = 0;
    bc_rod_stats st;
    CHECK_OK(bc_rod_trace(r, kL, 6, MAXPTS, pts, &count, &st));
    CHECK(count == 6);
    FILE *f = test_validation_csv("rod_block.csv", "kappa_L,force,linear,reference,table");
    for (int i = 0; i < count && i < 6; i++) {
        check_point(&pts[i], "block");
        ref_rod q = ref_nd();
        q.kappa0 = kL[i];
        double y[4], F = ref_block(&q, 20, y);
        double got = fabs(pts[i].plane_force);
        if (f)
            fprintf(f, "%.6g,%.9g,%.9g,%.9g,%.6g\n", kL[i], got, 1.5 * kL[i], F, table[i]);
        CHECK_REL(got, F, 1e-4);
        if (i == 0)
            CHECK_REL(got, 1.5 * kL[i], 1e-4);
        else
            CHECK_ABS(F, table[i], 5e-4); /* the table's digits */
        CHECK(pts[i].plane_contacts == 1);
        CHECK_ABS(pts[i].tip[1], 0, 1e-5);
        CHECK_REL(pts[i].reaction[1], got, 1e-6);
        CHECK(pts[i].stable);
    }
    if (f)
        fclose(f);
    bc_rod_destroy(r);
    /* The same with the end's y held instead of the plate (end_fix: a frictionless grip):
     * the end's reaction is the blocking force. */
    d = nd_def(200, 1);
    d.end_fix[1] = 1;
    d.end_position[1] = 0;
    d.kappa_n = 0;
    r = make(&d);
    if (!r)
        return;
    bc_rod_point p;
    CHECK_OK(bc_rod_solve(r, 2.05, &p, NULL));
    check_point(&p, "block, end_fix");
    if (count >= 4)
        CHECK_REL(p.end_reaction[1], -fabs(pts[3].plane_force), 1e-4);
    CHECK_ABS(p.tip[1], 0, 1e-14);
    bc_rod_destroy(r);
}

/* Observed order of convergence of the tip: 2 for the half-cell clamp, 1 for a clamped
 * first element. */
static void convergence_case(const char *csv, double P, double kappa0, double w, double *order)
{
    enum { M = 4 };
    static const int Ns[M] = {25, 50, 100, 200};
    ref_rod q = ref_nd();
    q.F[1] = -P;
    q.kappa0 = kappa0;
    q.w = w;
    double y[4];
    ref_free(&q, 40, y);
    FILE *f = test_validation_csv(csv, "clamp,segments,err_tip");
    for (int c = 0; c < 2; c++) {
        double h[M], err[M];
        for (int k = 0; k < M; k++) {
            bc_rod_def d = nd_def(Ns[k], 1);
            d.clamp = c ? BC_ROD_CLAMP_ELEMENT : BC_ROD_CLAMP_HALF_CELL;
            d.end_force[1] = -P;
            d.kappa_n = kappa0;
            d.weight_per_length = w;
            d.tolerance = 1e-12;
            bc_rod_point p;
            h[k] = 1.0 / Ns[k];
            err[k] = NAN;
            if (solve_def(&d, &p))
                continue;
            err[k] = hypot(p.tip[0] - y[2], p.tip[1] - y[3]);
            if (f)
                fprintf(f, "%s,%d,%.6e\n", c ? "element" : "half_cell", Ns[k], err[k]);
            fprintf(stderr, "  %s N = %3d: tip error %.3e\n", c ? "element  " : "half-cell", Ns[k],
                    err[k]);
        }
        order[c] = test_fit_order(h, err, M);
        if (c == 0) {
            CHECK_ORDER(h, err, M, 2.0, 0.15);
            CHECK(err[M - 1] < 1e-4);
        } else
            CHECK_ORDER(h, err, M, 1.0, 0.15);
    }
    if (f)
        fclose(f);
}

static void test_convergence(void)
{
    double o1[2], o2[2];
    convergence_case("rod_convergence.csv", 2.0, 0, 0, o1);
    convergence_case("rod_convergence_curved.csv", 0, PI, 1.726, o2);
    fprintf(stderr, "  orders: tip load %.3f (half cell), %.3f (element); curved %.3f, %.3f\n",
            o1[0], o1[1], o2[0], o2[1]);
    /* A pi arc with a clamped first element, no load: the tip is one element's rotation
     * off (the arc turned back by kappa h / 2 about the clamp, times its chord 2 L / pi: h). */
    bc_rod_def d = nd_def(50, 1);
    d.clamp = BC_ROD_CLAMP_ELEMENT;
    d.kappa_n = PI;
    bc_rod_point p;
    if (!solve_def(&d, &p)) {
        double err = hypot(p.tip[0] - 0, p.tip[1] - 2 / PI);
        fprintf(stderr, "  pi arc, element clamp, N = 50: tip off by %.4f L (h = %.4f L)\n", err,
                1.0 / 50);
        CHECK(err > 0.2 / 50);
    }
}

/* Energy: Clapeyron in the linear range; the envelope theorem d Pi / d p = partial. */
static void test_energy(void)
{
    /* Clapeyron: strain energy F delta / 2, potential -F delta / 2 at a small tip load. */
    bc_rod_def d = nd_def(100, 1);
    const double F = 1e-3;
    d.end_force[1] = -F;
    bc_rod_point p;
    if (solve_def(&d, &p))
        return;
    double delta = -p.tip[1];
    CHECK_REL(delta, F / 3, 5e-4);
    CHECK_REL(p.energy, F * delta / 2, 1e-5);
    CHECK_REL(p.potential, -F * delta / 2, 1e-5);
    /* d Pi / d P = -d . tip along an END_FORCE trace (d = -y): Pi = E - P (-y_tip). */
    d = nd_def(100, 1);
    d.param = BC_ROD_PARAM_END_FORCE;
    d.param_direction[0] = 0, d.param_direction[1] = -1, d.param_direction[2] = 0;
    d.weight_per_length = 1.5;
    d.kappa_n = 0.8;
    d.tolerance = 1e-12;
    bc_rod *r = make(&d);
    if (!r)
        return;
    const double dp = 1e-3, vals[3] = {2 - dp, 2, 2 + dp};
    bc_rod_point pts[MAXPTS];
    int count = 0;
    CHECK_OK(bc_rod_trace(r, vals, 3, MAXPTS, pts, &count, NULL));
    CHECK(count == 3);
    if (count == 3) {
        double dPi = (pts[2].potential - pts[0].potential) / (2 * dp);
        CHECK_REL(dPi, pts[1].tip[1], 1e-6);
    }
    bc_rod_destroy(r);
    /* Along CURVATURE: d Pi / d kappa_n = -int m ds = B (kappa_n L - theta(L)), theta(L) the
     * tip angle (at s = L). */
    d = nd_def(200, 1);
    d.weight_per_length = 0.5;
    d.kappa_n = 1.5;
    d.tolerance = 1e-12;
    r = make(&d);
    if (!r)
        return;
    const double dk = 1e-3, kv[3] = {PI / 2 - dk, PI / 2, PI / 2 + dk};
    CHECK_OK(bc_rod_trace(r, kv, 3, MAXPTS, pts, &count, NULL));
    CHECK(count == 3);
    if (count == 3) {
        double dPi = (pts[2].potential - pts[0].potential) / (2 * dk);
        double thetaL = pts[1].tip_angle;
        fprintf(stderr, "  d Pi / d kappa_n = %.8f, B (kappa_n L - theta_L) = %.8f\n", dPi,
                PI / 2 - thetaL);
        CHECK_REL(dPi, PI / 2 - thetaL, 1e-3);
        for (int i = 0; i < 3; i++)
            check_point(&pts[i], "energy trace");
    }
    bc_rod_destroy(r);
}

/* Units: L, B, w, F scaled consistently leave the dimensionless outputs unchanged; a rigid
 * motion of the whole problem moves the solution with it (3D). */
static void test_invariance(void)
{
    /* EA = 1e4 B / L^2: a lower round-off floor of the Newton residual (see BALANCE_TOL),
     * so that the two converge to 1e-9 of each other. */
    const double L = 0.32, B = 1.5e-6, Gamma = 5, PF = 2, K = 3;
    bc_rod_def d = nd_def(80, 1);
    d.stretch_stiffness = 1e4;
    d.tolerance = 1e-12;
    d.weight_per_length = Gamma;
    d.end_force[1] = -PF;
    d.kappa_n = K;
    bc_rod_point p1, p2;
    if (solve_def(&d, &p1))
        return;
    d.length = L;
    d.bending_stiffness = B;
    d.stretch_stiffness = 1e4 * B / (L * L);
    d.weight_per_length = Gamma * B / (L * L * L);
    d.end_force[1] = -PF * B / (L * L);
    d.kappa_n = K / L;
    d.origin[0] = 0.05, d.origin[1] = -0.1;
    if (solve_def(&d, &p2))
        return;
    for (int i = 0; i < 2; i++) {
        CHECK_ABS((p2.tip[i] - d.origin[i]) / L, p1.tip[i], 1e-9);
        CHECK_ABS(p2.reaction[i] * L * L / B, p1.reaction[i], 1e-9 * (Gamma + PF));
    }
    CHECK_ABS(p2.tip_angle, p1.tip_angle, 1e-9);
    CHECK_REL(p2.energy * L / B, p1.energy, 1e-9);
    /* The potential counts the loads' work from the origin of coordinates: the shift of the
     * clamp adds -(w L g + F) . origin. */
    double shift = -(-d.weight_per_length * L + d.end_force[1]) * d.origin[1];
    CHECK_REL((p2.potential - shift) * L / B, p1.potential, 1e-9);
    CHECK(p2.negative_modes == p1.negative_modes);
    /* Rigid motion, 3D: tangent, normal, gravity and force rotated by Q. */
    bc_rod_def e = nd_def(80, 0);
    e.stretch_stiffness = 1e4;
    e.tolerance = 1e-12;
    e.weight_per_length = Gamma;
    e.end_force[1] = -PF;
    e.kappa_n = K;
    e.bend_angle = 0.3;
    bc_rod_point q1, q2;
    if (solve_def(&e, &q1))
        return;
    double Q[9], t[3] = {0.3, 0.4, -0.866}, n[3] = {1, -0.2, 0.25};
    frame_of(t, n, Q);
    /* M maps x -> t (column 3 of the frame), y -> n (column 1), z -> t x n (column 2). */
    double M[9];
    for (int i = 0; i < 3; i++) {
        M[3 * i + 0] = Q[3 * i + 2];
        M[3 * i + 1] = Q[3 * i + 0];
        M[3 * i + 2] = Q[3 * i + 1];
    }
#define ROT(v, out)                                                                                \
    for (int i_ = 0; i_ < 3; i_++)                                                                 \
    (out)[i_] = M[3 * i_] * (v)[0] + M[3 * i_ + 1] * (v)[1] + M[3 * i_ + 2] * (v)[2]
    bc_rod_def e2 = e;
    double ex[3] = {1, 0, 0}, ey[3] = {0, 1, 0}, g[3] = {0, -1, 0}, fo[3] = {0, -PF, 0};
    ROT(ex, e2.tangent);
    ROT(ey, e2.normal);
    ROT(g, e2.gravity);
    ROT(fo, e2.end_force);
    e2.origin[0] = 1, e2.origin[1] = 2, e2.origin[2] = 3;
    if (solve_def(&e2, &q2))
        return;
    double tip[3];
    ROT(q1.tip, tip);
    for (int i = 0; i < 3; i++)
        CHECK_ABS(q2.tip[i] - e2.origin[i], tip[i], 1e-9);
#undef ROT
    CHECK_REL(q2.energy, q1.energy, 1e-9);
    CHECK_ABS(q2.tip_angle, q1.tip_angle, 1e-9);
}

/* The hanging naturally curved rod (clamped at the top): the extended branch ends at a
 * fold, then a second fold, unstable between them (planar), against the shooting. */
static void test_hanging_fold(void)
{
    const double Gamma = 100;
    bc_rod_def d = hang_def(100, 1);
    d.weight_per_length = Gamma;
    bc_rod *r = make(&d);
    if (!r)
        return;
    double vals[49];
    for (int i = 0; i < 49; i++)
        vals[i] = 0.25 * i;
    bc_rod_point pts[MAXPTS];
    int count = 0;
    bc_rod_stats st;
    CHECK_OK(bc_rod_trace(r, vals, 49, MAXPTS, pts, &count, &st));
    fprintf(stderr, "  hanging, Gamma = %g: %d points, %d folds, %d steps (%d rejected), %.1f ms\n",
            Gamma, count, st.folds, st.steps, st.rejected, 1e3 * st.time_s);
    CHECK(st.folds == 2);
    ref_rod q = ref_nd();
    q.theta0 = -PI / 2;
    q.w = Gamma;
    double af, y[4], Kf = ref_hang_fold(&q, 1e-4, 10, &af, y);
    FILE *f = test_validation_csv("rod_hang.csv", "kappa_L,tip_x,tip_y,contraction,stable,fold");
    int folds = 0, first = -1;
    for (int i = 0; i < count; i++) {
        check_point(&pts[i], "hanging");
        if (f)
            fprintf(f, "%.9g,%.9g,%.9g,%.9g,%d,%d\n", pts[i].kappa_n, pts[i].tip[0], pts[i].tip[1],
                    -pts[i].tip[1], pts[i].stable, pts[i].fold);
        if (pts[i].fold) {
            folds++;
            if (first < 0)
                first = i;
            continue;
        }
        int expect_stable = folds != 1;
        if (pts[i].stable != expect_stable)
            T_FAIL("hanging: point %d at kappa_n L = %g after %d folds: stable = %d", i,
                   pts[i].kappa_n, folds, pts[i].stable);
        if (folds == 1 && pts[i].negative_modes != 1)
            T_FAIL("hanging: between the folds %d negative modes", pts[i].negative_modes);
    }
    if (f)
        fclose(f);
    CHECK(folds == st.folds);
    if (first >= 0) {
        fprintf(stderr,
                "  first fold at kappa_n L = %.6f (shooting %.6f, rel %.2e), tip y %.4f "
                "(%.4f)\n",
                pts[first].kappa_n, Kf, fabs(pts[first].kappa_n / Kf - 1), pts[first].tip[1], y[3]);
        CHECK_REL(pts[first].kappa_n, Kf, 2e-3);
        CHECK_ABS(pts[first].tip[1], y[3], 5e-3);
    }
    bc_rod_destroy(r);
}

/* Self-contact: the coiling hanging rod never passes through itself. */
static void test_self_contact(void)
{
    const double Gamma = 100, a = 1.0 / 200;
    for (int planar = 1; planar >= 0; planar--) {
        bc_rod_def d = hang_def(100, planar);
        d.weight_per_length = Gamma;
        d.self_contact = 1;
        d.tube_radius = a;
        d.step_min = 1e-5; /* a failing continuation gives up in a bounded time */
        bc_rod *r = make(&d);
        if (!r)
            return;
        int n = d.segments, most = 0;
        double xyz[3 * 101], worst = 1e30, h = 1.0 / n;
        for (double K = 2; K <= 20; K += 2) {
            bc_rod_point p;
            int s = bc_rod_solve(r, K, &p, NULL);
            if (s) {
                T_FAIL("self-contact, %s: solve at kappa_n L = %g: %d %s", planar ? "planar" : "3D",
                       K, s, bc_last_error());
                break;
            }
            check_point(&p, "self-contact");
            CHECK_OK(bc_rod_centerline(r, xyz, n + 1));
            for (int i = 0; i <= n; i++)
                for (int k = i + 1; k <= n; k++)
                    if ((k - i) * h > PI * a) {
                        double dd = dist3(xyz + 3 * i, xyz + 3 * k) / (2 * a);
                        if (dd < worst)
                            worst = dd;
                    }
            if (p.self_contacts > most)
                most = p.self_contacts;
        }
        fprintf(stderr, "  self-contact, %s: closest distant pair %.4f (2 a), up to %d contacts\n",
                planar ? "planar" : "3D", worst, most);
        CHECK(worst >= 1 - 1e-2);
        /* the planar coil must stack its turns; in 3D the rod leaves the plane (a helix of
         * wide pitch at Gamma = 100) and need not touch itself */
        CHECK(most > 0 || !planar);
        bc_rod_destroy(r);
    }
}

/* A tube whose radius varies (radius_profile):
 *   - a heavy rod lying on a plane, its radius halved over its second half: where it lies
 *     flat its centerline is at the local radius above the plane, less the penalty's
 *     overlap w h / k;
 *   - the hanging coil with self-contact: a uniform profile of 1/2 on a tube of radius 2a
 *     is the tube of radius a, to round-off; with the radius halved over the second half,
 *     no two distant parts overlap by more than 1% of their local radii' sum, and the thin
 *     part comes closer than the thick one's 2 a could allow. */
static void test_radius_profile(void)
{
    {
        int n = 100;
        double a1 = 0.01, a2 = 0.005, prof[101], xyz[303];
        bc_rod_def d = nd_def(n, 1);
        d.weight_per_length = 1000;
        d.origin[1] = a1;
        d.plane_contact = 1;
        d.tube_radius = a1;
        d.plane_normal[0] = 0, d.plane_normal[1] = 1, d.plane_normal[2] = 0;
        for (int j = 0; j <= n; j++)
            prof[j] = j < n / 2 ? 1.0 : (j == n / 2 ? 0.75 : a2 / a1);
        d.radius_profile = prof;
        bc_rod *r = make(&d);
        if (!r)
            return;
        bc_rod_point p;
        CHECK_OK(bc_rod_solve(r, 0, &p, NULL));
        CHECK_OK(bc_rod_centerline(r, xyz, n + 1));
        double overlap = 1000 * (1.0 / n) / 1e6, worst = 0; /* w h / k, k = 1e6 B / L^3 */
        for (int j = 0; j <= n; j++) {
            double s = (double)j / n;
            if ((s >= 0.1 && s <= 0.25) || (s >= 0.8 && s <= 0.97))
                worst = fmax(worst, fabs(xyz[3 * j + 1] - (prof[j] * a1 - overlap)));
        }
        fprintf(stderr,
                "  a rod on a plane, its radius halved at L/2: where it lies flat the centerline "
                "is at the local radius less w h / k (%.1e) to %.1e; %d nodes touch\n",
                overlap, worst, p.plane_contacts);
        CHECK(worst < 0.05 * overlap);
        bc_rod_destroy(r);
    }
    const double Gamma = 100, a = 1.0 / 200;
    double prof[101], tip[2][3];
    for (int c = 0; c < 3; c++) {
        bc_rod_def d = hang_def(100, 1);
        d.weight_per_length = Gamma;
        d.self_contact = 1;
        d.tube_radius = c == 1 ? 2 * a : a;
        for (int j = 0; j <= 100; j++)
            prof[j] = c == 1 ? 0.5 : (j <= 50 ? 1.0 : 0.5);
        d.radius_profile = c == 0 ? NULL : prof;
        d.step_min = 1e-5;
        bc_rod *r = make(&d);
        if (!r)
            return;
        bc_rod_point p;
        double xyz[303], worst = 1e30, closest = 1e30;
        for (double K = 2; K <= 20; K += 2)
            CHECK_OK(bc_rod_solve(r, K, &p, NULL));
        CHECK_OK(bc_rod_centerline(r, xyz, 101));
        if (c < 2)
            memcpy(tip[c], p.tip, sizeof p.tip);
        for (int i = 0; i <= 100; i++)
            for (int k = i + 1; k <= 100; k++)
                if ((k - i) * 0.01 > PI * 2 * a) {
                    double dd = dist3(xyz + 3 * i, xyz + 3 * k);
                    double ai = d.tube_radius * (c ? prof[i] : 1),
                           ak = d.tube_radius * (c ? prof[k] : 1);
                    worst = fmin(worst, dd / (ai + ak));
                    closest = fmin(closest, dd);
                }
        if (c == 2) {
            fprintf(stderr,
                    "  hanging coil, its radius halved over the lower half: closest distant pair "
                    "%.4f of its local radii' sum, %.3f of 2 a; %d contacts\n",
                    worst, closest / (2 * a), p.self_contacts);
            CHECK(worst >= 1 - 1e-2);
            CHECK(closest < 0.9 * 2 * a);
        }
        bc_rod_destroy(r);
    }
    double e = fmax(fabs(tip[0][0] - tip[1][0]), fabs(tip[0][1] - tip[1][1]));
    fprintf(stderr,
            "  a uniform profile of 1/2 on 2a against the tube of radius a: tips within %.1e\n", e);
    CHECK(e < 1e-12);
}

/* The exact Hessian (rod_assemble's A, upper triangle over the free unknowns) against
 * central differences of the gradient, at a bent, twisted, stretched state off
 * equilibrium, in 3D and in the plane, for both clamps: the symmetric part of the
 * difference quotient (the gradient's rotation components are material, so the quotient
 * carries an antisymmetric part of order |g|) within 1e-6 of the largest entry. */
static void test_hessian_fd(void)
{
    for (int planar = 0; planar <= 1; planar++)
        for (int clamp = 0; clamp <= 1; clamp++) {
            bc_rod_def d = nd_def(6, planar);
            d.stretch_stiffness = 50; /* soft: the differences' round-off stays small */
            d.shear_stiffness = 20;
            d.kappa_n = 2.5;
            d.intrinsic_curvature[2] = planar ? 0 : 0.7;
            d.intrinsic_curvature[0] = planar ? 0 : -0.4;
            d.weight_per_length = 3;
            d.clamp = clamp ? BC_ROD_CLAMP_ELEMENT : BC_ROD_CLAMP_HALF_CELL;
            bc_rod *r = make(&d);
            if (!r)
                return;
            double hmax = 0, err = rod_hessian_fd_error(r, 0.3, &hmax);
            fprintf(stderr, "  Hessian, %s, %s clamp: |H - sym(dg/dq)| = %.2e of max|H| = %.3g\n",
                    planar ? "planar" : "3D", clamp ? "element" : "half-cell", err, hmax);
            CHECK(err <= 1e-6);
            bc_rod_destroy(r);
        }
}

/* The swept test that guards free steps (rod_contact_crossed): node 16 of a straight rod
 * of 20 segments taken from one side of node 5 to the other (3a either side, through its
 * centerline) has crossed it; taken to within 2.5 a on the same side, or past it at 2.5 a,
 * it has not; and a motion under (a + h) / 2 is never searched. */
static void test_contact_crossed(void)
{
    bc_rod_def d = hang_def(20, 0);
    d.self_contact = 1;
    d.tube_radius = 0.01;
    bc_rod *r = make(&d);
    if (!r)
        return;
    double x0[3 * 21], a = d.tube_radius;
    const double *p5 = r->x + 15;
    struct {
        double from[3], to[3];
        int crossed;
    } cases[] = {
        {{0, 3, 0}, {0, -3, 0}, 1},     /* through the centerline */
        {{0, 3, 1}, {0, -3, 1}, 1},     /* within a of it */
        {{0, 3, 0}, {0, 2.5, 0}, 0},    /* closer, same side */
        {{3, 2.5, 0}, {-3, 2.5, 0}, 0}, /* past it, clear */
        {{0, 3, 2.5}, {0, -3, 2.5}, 0}, /* past it, clear by 0.5 a */
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        memcpy(x0, r->x, sizeof x0);
        double save[3];
        memcpy(save, r->x + 48, sizeof save);
        for (int k = 0; k < 3; k++) {
            x0[48 + k] = p5[k] + a * cases[c].from[k];
            r->x[48 + k] = p5[k] + a * cases[c].to[k];
        }
        int got = rod_contact_crossed(r, x0);
        if (got != cases[c].crossed)
            T_FAIL("contact crossed, case %zu: %d, expected %d", c, got, cases[c].crossed);
        memcpy(r->x + 48, save, sizeof save);
    }
    /* no motion: nothing to search */
    memcpy(x0, r->x, sizeof x0);
    CHECK(rod_contact_crossed(r, x0) == 0);
    bc_rod_destroy(r);
}

/* Pull: the end held and moved by END_POSITION; the end reaction of a straight hanging rod
 * is EA times the strain. */
static void test_pull(void)
{
    bc_rod_def d = hang_def(50, 0);
    d.stretch_stiffness = NAN; /* the default: 1e7 B / L^2 (rod.h) */
    bc_rod *r = make(&d);
    if (!r)
        return;
    bc_rod_point p;
    CHECK_OK(bc_rod_solve(r, 0.0, &p, NULL));
    int fix[3] = {1, 1, 1};
    CHECK_OK(bc_rod_set_end_fix(r, fix));
    double dir[3] = {0, -1, 0};
    CHECK_OK(bc_rod_set_param(r, BC_ROD_PARAM_END_POSITION, dir));
    const double delta = 1e-5;
    CHECK_OK(bc_rod_solve(r, delta, &p, NULL));
    check_point(&p, "pull");
    CHECK_REL(p.tip[1], -1 - delta, 1e-12);
    CHECK_REL(p.end_reaction[1], -1e7 * delta, 1e-6);
    CHECK_REL(p.reaction[1], 1e7 * delta, 1e-6);
    bc_rod_destroy(r);
}

/* Two identical runs: bit-identical states. */
static void test_determinism(void)
{
    enum { N = 100 };
    static double x[2][3 * (N + 1)], R[2][9 * N];
    bc_rod_point p[2];
    for (int k = 0; k < 2; k++) {
        bc_rod_def d = nd_def(N, 0);
        d.weight_per_length = 3;
        d.kappa_n = 2.5;
        d.bend_angle = 0.4;
        bc_rod *r = make(&d);
        if (!r)
            return;
        CHECK_OK(bc_rod_solve(r, 4.0, &p[k], NULL));
        CHECK_OK(bc_rod_centerline(r, x[k], N + 1));
        CHECK_OK(bc_rod_frames(r, R[k], N));
        bc_rod_destroy(r);
    }
    CHECK(memcmp(x[0], x[1], sizeof x[0]) == 0);
    CHECK(memcmp(R[0], R[1], sizeof R[0]) == 0);
    CHECK(memcmp(&p[0].tip, &p[1].tip, sizeof p[0].tip) == 0);
}

/* Memory linear in N. */
static void test_memory(void)
{
    static const int Ns[3] = {1000, 4000, 16000};
    size_t b[3], fb[3];
    for (int k = 0; k < 3; k++) {
        bc_rod_def d = nd_def(Ns[k], 0);
        d.weight_per_length = 1;
        bc_rod *r = make(&d);
        if (!r)
            return;
        bc_rod_point p;
        CHECK_OK(bc_rod_solve(r, 0.0, &p, NULL));
        bc_rod_info info;
        CHECK_OK(bc_rod_get_info(r, &info));
        b[k] = info.bytes;
        fb[k] = info.factor_bytes;
        CHECK(info.nodes == Ns[k] + 1);
        if (k == 2) {
            /* and it is solved: the tip as at N = 400 (w L^3 / B = 1: 0.99125, -0.12347) */
            /* (the residual floor grows like N: 7e-6 here, so no check_point) */
            CHECK(p.converged && p.force_balance < BALANCE_TOL);
            CHECK_ABS(p.tip[0], 0.9912463, 1e-4);
            CHECK_ABS(p.tip[1], -0.1234729, 1e-4);
        }
        fprintf(stderr, "  N = %5d: %zu bytes (%.0f per segment), factor %zu (%.0f)\n", Ns[k], b[k],
                (double)b[k] / Ns[k], fb[k], (double)fb[k] / Ns[k]);
        bc_rod_destroy(r);
    }
    double r1 = (double)(b[2] - b[1]) / (double)(b[1] - b[0]);
    double r2 = (double)(fb[2] - fb[1]) / (double)(fb[1] - fb[0]);
    CHECK(fabs(r1 - 4) < 0.2);
    CHECK(fabs(r2 - 4) < 0.4);
    CHECK(b[2] < 4000.0 * Ns[2]);
}

/* No allocation inside Newton iterations: allocations per call do not grow with the
 * iterations (counted through the allocator hooks, set in main). */
static long g_allocs;
static void *count_alloc(size_t n, void *u)
{
    (void)u;
    g_allocs++;
    return malloc(n);
}
static void count_free(void *p, void *u)
{
    (void)u;
    free(p);
}

static void test_no_allocation_in_newton(void)
{
    bc_rod_def d = nd_def(200, 0);
    d.weight_per_length = 10;
    bc_rod *r = make(&d);
    if (!r)
        return;
    bc_rod_point p;
    bc_rod_stats st;
    CHECK_OK(bc_rod_solve(r, 0.0, &p, &st));
    long a0 = g_allocs;
    CHECK_OK(bc_rod_solve(r, 5.0, &p, &st));
    long used = g_allocs - a0;
    fprintf(stderr, "  %ld allocations over %d Newton iterations (%d steps)\n", used, st.iterations,
            st.steps);
    CHECK(st.iterations >= 10);
    CHECK(used * 4 < st.iterations);
    bc_rod_destroy(r);
}

/* A curvature profile: the natural shape is still stress-free; all ones is no profile. */
/* Pinned supports: a simply supported beam under a small uniform load sags at midspan by
 * 5 w L^4 / (384 B) (Euler-Bernoulli; the geometric nonlinearity is O((w L^3 / B)^2)), in
 * the plane and in 3D (the start a hinge about d2, the end a ball joint); second order in
 * h. And a rod pinned at the top hangs straight down from its hinge, stable. */
static void test_pinned(void)
{
    const double w = 1e-3, exact = 5.0 * w / 384.0;
    for (int planar = 1; planar >= 0; planar--) {
        double err[3], hh[3];
        for (int k = 0; k < 3; k++) {
            int n = 50 << k; /* even: a node at midspan */
            bc_rod_def d = nd_def(n, planar);
            d.start = BC_ROD_PINNED;
            d.end = BC_ROD_PINNED;
            d.end_position[0] = 1, d.end_position[1] = 0, d.end_position[2] = 0;
            d.weight_per_length = w;
            bc_rod *r = make(&d);
            if (!r)
                return;
            bc_rod_point p;
            CHECK_OK(bc_rod_solve(r, 0.0, &p, NULL));
            check_point(&p, "simply supported");
            CHECK(p.stable);
            static double xyz[3 * 201];
            CHECK_OK(bc_rod_centerline(r, xyz, n + 1));
            double sag = -xyz[3 * (n / 2) + 1];
            err[k] = fabs(sag - exact) / exact;
            hh[k] = 1.0 / n;
            /* the supports carry w L / 2 each, upwards */
            CHECK_REL(p.reaction[1], 0.5 * w, 1e-6);
            CHECK_REL(p.end_reaction[1], 0.5 * w, 1e-6);
            bc_rod_destroy(r);
        }
        double order = test_fit_order(hh, err, 3);
        fprintf(
            stderr,
            "  simply supported, %s: sag errors %.2e %.2e %.2e (N = 50, 100, 200), order %.2f\n",
            planar ? "planar" : "3D", err[0], err[1], err[2], order);
        CHECK(err[2] < 1e-4);
        CHECK(order > 1.8);
    }
    /* hanging from a hinge */
    bc_rod_def d = nd_def(40, 0);
    d.start = BC_ROD_PINNED;
    d.tangent[0] = 0.6, d.tangent[1] = -0.8; /* tilted: the hinge lets it swing down */
    d.normal[0] = 0.8, d.normal[1] = 0.6;
    d.weight_per_length = 10;
    bc_rod *r = make(&d);
    if (!r)
        return;
    bc_rod_point p;
    CHECK_OK(bc_rod_solve(r, 0.0, &p, NULL));
    CHECK_ABS(p.tip[0], 0, 1e-9);
    CHECK_REL(p.tip[1], -1, 1e-5); /* stretched by w L / EA */
    CHECK(p.stable);
    bc_rod_destroy(r);
}

/* Properties along the rod. A tip load P on a cantilever of stiffness B(s) = B (1 + s/L)
 * deflects by P int (L - s)^2 / B(s) ds = (P L^3 / B) (4 ln 2 - 5/2) (small P: linear); an
 * intrinsic curvature c s / L^2 gives the unloaded tip angle c / 2; a weight w (1 + s / L)
 * loads the clamp with 3 w L / 2. */
static void test_profiles(void)
{
    enum { N = 200 };
    static double kp[N + 1], ip[3 * (N + 1)], wp[N + 1];
    for (int j = 0; j <= N; j++) {
        double sj = (double)j / N;
        kp[j] = 1 + sj;
        ip[3 * j] = 0, ip[3 * j + 1] = 0.8 * sj, ip[3 * j + 2] = 0;
        wp[j] = 1 + sj;
    }
    for (int planar = 1; planar >= 0; planar--) {
        bc_rod_def d = nd_def(N, planar);
        d.stiffness_profile = kp;
        d.end_force[1] = -1e-4;
        bc_rod_point p;
        if (solve_def(&d, &p) == BC_OK)
            CHECK_REL(-p.tip[1], 1e-4 * (4 * log(2.0) - 2.5), 1e-4);
        bc_rod_def e = nd_def(N, planar);
        e.intrinsic_profile = ip;
        bc_rod *r = make(&e);
        if (r) {
            CHECK_OK(bc_rod_current(r, &p));
            CHECK_ABS(p.tip_angle, 0.4, 1e-5);
            CHECK_ABS(p.energy, 0, 1e-14); /* the natural shape: no strain */
            bc_rod_destroy(r);
        }
        bc_rod_def f = nd_def(N, planar);
        f.weight_profile = wp;
        f.weight_per_length = 0.01;
        if (solve_def(&f, &p) == BC_OK)
            CHECK_REL(p.reaction[1], 0.015, 1e-9);
    }
    double bad[N + 1];
    for (int j = 0; j <= N; j++)
        bad[j] = j == 7 ? -1 : 1;
    bc_rod_def d = nd_def(N, 1);
    d.stiffness_profile = bad;
    bc_rod *r = NULL;
    CHECK_STATUS(bc_rod_create(&d, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("stiffness_profile[7]");
}

static void test_curvature_profile(void)
{
    enum { N = 40 };
    double prof[N + 1], ones[N + 1];
    for (int j = 0; j <= N; j++) {
        prof[j] = j < N / 2 ? 0.0 : 1.0 + 0.5 * sin(j);
        ones[j] = 1;
    }
    bc_rod_def d = nd_def(N, 0);
    d.kappa_n = 2;
    d.curvature_profile = prof;
    bc_rod *r = make(&d);
    if (!r)
        return;
    bc_rod_point p, p1, p2;
    CHECK_OK(bc_rod_solve(r, 2.0, &p, NULL));
    check_point(&p, "profile");
    CHECK_ABS(p.energy, 0, 1e-18);
    bc_rod_destroy(r);
    d.weight_per_length = 2;
    d.curvature_profile = ones;
    if (solve_def(&d, &p1))
        return;
    d.curvature_profile = NULL;
    if (solve_def(&d, &p2))
        return;
    for (int i = 0; i < 3; i++)
        CHECK_ABS(p1.tip[i], p2.tip[i], 1e-13);
}

#ifndef TEST_ROD_NO_MAIN
/* ---- user loads at the nodes (def.node_force, def.load) --------------------------------- */

/* A uniform load q (force per length along -y) lumped at the nodes: q h, q h / 2 at the ends. */
static void uniform_load(int n, double q, double *f)
{
    for (int j = 0; j <= n; j++) {
        f[3 * j] = f[3 * j + 2] = 0;
        f[3 * j + 1] = -q * (1.0 / n) * (j == 0 || j == n ? 0.5 : 1.0);
    }
}

/* The small-deflection cantilever under a uniform load q through node_force: its tip
 * deflection against Timoshenko's closed form q L^4 / (8 B) + q L^2 / (2 GA) (the engine's
 * rod shears, GA = EA / 3 = 1e6 / 3 B / L^2: the second term is 1.2e-5 of the first). At q
 * L^3 / B = 1e-3 the geometric nonlinearity is O((q L^3 / 6 B)^2) ~ 3e-8 relative, below
 * the discretisation's error at N = 200 (~1e-5 relative): the observed order over N = 25 ..
 * 200 is that of the discretisation (the half-cell clamp and the lumped load: second
 * order), asserted within 1.8 .. 2.2. */
static void test_node_force_uniform(void)
{
    static const int Ns[4] = {25, 50, 100, 200};
    const double q = 1e-3, GA = 1e6 / 3;
    const double ref = q / 8 + q / (2 * GA);
    double hs[4], err[4];
    for (int k = 0; k < 4; k++) {
        int n = Ns[k];
        double *f = malloc(sizeof(double) * 3 * (size_t)(n + 1));
        if (!f)
            return;
        uniform_load(n, q, f);
        bc_rod_def d = nd_def(n, 1);
        d.node_force = f;
        d.tolerance = 1e-12;
        bc_rod_point p;
        int s = solve_def(&d, &p);
        free(f);
        if (s)
            return;
        hs[k] = 1.0 / n;
        err[k] = fabs(-p.tip[1] - ref) / ref;
        /* the clamp carries the whole load (to the round-off floor of the stretching
         * forces, EA eps |x| / h) */
        CHECK_REL(p.reaction[1], q, 1e-5);
        CHECK_ABS(p.reaction[0], 0, 1e-5 * q);
        fprintf(stderr,
                "  uniform node load q L^3/B = %g, N = %3d: tip deflection %.12g, closed "
                "form %.12g, rel err %.3e\n",
                q, n, -p.tip[1], ref, err[k]);
    }
    double order = test_fit_order(hs, err, 4);
    fprintf(stderr, "  uniform node load: observed order %.3f (N = 25 .. 200)\n", order);
    CHECK(order > 1.8 && order < 2.2);
    CHECK(err[3] < 1e-4);
}

/* A point force at the tip through node_force is the end force: the same equilibrium, bit
 * for bit (the same terms in the same order), planar and 3D, and the same diagnostics. */
static void test_node_force_tip(void)
{
    for (int planar = 1; planar >= 0; planar--) {
        const int n = 100;
        const double P = 2.0;
        double f[3 * (n + 1)];
        memset(f, 0, sizeof f);
        f[3 * n + 1] = -P;
        bc_rod_def de = nd_def(n, planar), dn = nd_def(n, planar);
        de.end_force[1] = -P;
        dn.node_force = f;
        bc_rod *re = make(&de), *rn = make(&dn);
        if (!re || !rn) {
            bc_rod_destroy(re);
            bc_rod_destroy(rn);
            return;
        }
        bc_rod_point pe, pn;
        CHECK_OK(bc_rod_solve(re, 0, &pe, NULL));
        CHECK_OK(bc_rod_solve(rn, 0, &pn, NULL));
        check_point(&pn, "tip node force");
        double xe[3 * (n + 1)], xn[3 * (n + 1)], Re[9 * n], Rn[9 * n];
        CHECK_OK(bc_rod_centerline(re, xe, n + 1));
        CHECK_OK(bc_rod_centerline(rn, xn, n + 1));
        CHECK_OK(bc_rod_frames(re, Re, n));
        CHECK_OK(bc_rod_frames(rn, Rn, n));
        double dx = 0, dR = 0;
        for (int q = 0; q < 3 * (n + 1); q++)
            dx = fmax(dx, fabs(xe[q] - xn[q]));
        for (int q = 0; q < 9 * n; q++)
            dR = fmax(dR, fabs(Re[q] - Rn[q]));
        int same = !memcmp(xe, xn, sizeof xe) && !memcmp(Re, Rn, sizeof Re);
        fprintf(stderr,
                "  tip force P L^2/B = 2 through node_force (%s): %s the end force's "
                "(max |dx| %.3g L, |dR| %.3g)\n",
                planar ? "planar" : "3D", same ? "bit for bit" : "NOT bitwise", dx, dR);
        CHECK(same);
        CHECK(pn.potential == pe.potential);
        CHECK(pn.energy == pe.energy);
        CHECK_REL(pn.reaction[1], pe.reaction[1], 1e-12);
        CHECK_REL(pn.force_balance + 1e-300, pe.force_balance + 1e-300, 1e-9);
        CHECK_ABS(pn.moment_balance, pe.moment_balance, 1e-15);
        bc_rod_destroy(re);
        bc_rod_destroy(rn);
    }
}

/* Large deflection through node_force against the references of test_tip_load and
 * test_own_weight: a tip force P L^2 / B = 2 and 5 (the shooting of the same rod, and the
 * table's inextensible 0.493457, 0.713792), and a uniform load q L^3 / B = 3 lumped at the
 * nodes, which is the engine's own weight w = 3 (table: deflection 0.339648, x 0.931511).
 * N = 200: within 2e-4 (seen: 1.6e-5 to 5e-5). */
static void test_node_force_large(void)
{
    const int n = 200;
    double *f = calloc(3 * (size_t)(n + 1), sizeof(double));
    if (!f)
        return;
    static const double P[2] = {2, 5}, defl[2] = {0.493457, 0.713792};
    for (int i = 0; i < 2; i++) {
        memset(f, 0, sizeof(double) * 3 * (size_t)(n + 1));
        f[3 * n + 1] = -P[i];
        bc_rod_def d = nd_def(n, 1);
        d.node_force = f;
        bc_rod_point p;
        if (solve_def(&d, &p))
            break;
        ref_rod q = ref_nd();
        q.F[1] = -P[i];
        double y[4];
        ref_free(&q, 20, y);
        double e = hypot(p.tip[0] - y[2], p.tip[1] - y[3]) / hypot(y[2], y[3]);
        fprintf(stderr,
                "  tip node force P = %g: tip (%.7f, %.7f), shooting (%.7f, %.7f): %.2e "
                "of |tip|; deflection vs the table %.2e\n",
                P[i], p.tip[0], p.tip[1], y[2], y[3], e, fabs(-p.tip[1] - defl[i]) / defl[i]);
        CHECK(e < 2e-4);
        CHECK_REL(-p.tip[1], defl[i], 2e-4);
        CHECK_REL(p.reaction[1], P[i], 1e-9);
    }
    uniform_load(n, 3.0, f);
    bc_rod_def d = nd_def(n, 1), dw = nd_def(n, 1);
    d.node_force = f;
    dw.weight_per_length = 3.0;
    bc_rod_point p, pw;
    if (!solve_def(&d, &p) && !solve_def(&dw, &pw)) {
        ref_rod q = ref_nd();
        q.w = 3.0;
        double y[4];
        ref_free(&q, 20, y);
        fprintf(stderr,
                "  uniform node load q L^3/B = 3: tip (%.7f, %.7f), own weight (%.7f, "
                "%.7f), shooting (%.7f, %.7f)\n",
                p.tip[0], p.tip[1], pw.tip[0], pw.tip[1], y[2], y[3]);
        CHECK_REL(-p.tip[1], -y[3], 2e-4);
        CHECK_REL(p.tip[0], y[2], 2e-4);
        CHECK_REL(-p.tip[1], 0.339648, 2e-4);
        CHECK_ABS(p.tip[0], pw.tip[0], 1e-12);
        CHECK_ABS(p.tip[1], pw.tip[1], 1e-12);
        CHECK_REL(p.potential, pw.potential, 1e-12);
        CHECK_REL(p.reaction[1], 3.0, 1e-9);
    }
    free(f);
}

/* The load callback: a tip force proportional to the parameter. */
typedef struct load_ctx {
    int calls, fail_at; /* returns 1 at call fail_at (0: never) */
    double c;           /* the tip force -c p along y [N per unit of p] */
    double f0;          /* and a constant one along y [N] */
    int nan_at;         /* a NaN force at this call */
    double fz;          /* a force along z at the tip [N] */
    double seen_y[8];   /* the tip's y the first 8 calls saw [m] */
} load_ctx;

static int tip_load(double p, int nodes, const double *xyz, double *force, void *user)
{
    load_ctx *c = user;
    c->calls++;
    if (c->calls <= 8)
        c->seen_y[c->calls - 1] = xyz[3 * (nodes - 1) + 1];
    if (c->fail_at && c->calls == c->fail_at)
        return 1;
    force[3 * (nodes - 1) + 1] = -c->c * p + c->f0;
    force[3 * (nodes - 1) + 2] = c->fz;
    if (c->nan_at && c->calls == c->nan_at)
        force[3 * (nodes - 1)] = NAN;
    return 0;
}

/* Sweeps with the callback: evaluated once per value, at the value, so each recorded point
 * carries the load of its value (the clamp's reaction c p), computed from the state of the
 * value before (the positions the callback sees); a constant callback gives the
 * node_force array's equilibrium (to Newton's tolerance: the array's forces also enter the
 * force scale of the tolerance, the callback's cannot); a callback that returns nonzero
 * stops the sweep with BC_CANCELLED, the points before it kept and the state the last
 * converged one; a NaN force is refused with the node named. */
static void test_load_callback(void)
{
    const int n = 60;
    bc_rod_def d = nd_def(n, 1);
    load_ctx c = {0, 0, 0.4, 0, 0, 0, {0}};
    d.load = tip_load;
    d.load_context = &c;
    bc_rod *r = make(&d);
    if (!r)
        return;
    static const double k[4] = {0.5, 1.0, 1.5, 2.0};
    bc_rod_point out[8];
    int count = 0;
    CHECK_OK(bc_rod_sweep(r, k, 4, 8, out, &count, NULL));
    CHECK(count == 4);
    CHECK(c.calls == 4);
    /* explicit: each value's call saw the state of the value before (the first: straight) */
    CHECK(c.seen_y[0] == 0);
    for (int i = 1; i < count; i++)
        CHECK(c.seen_y[i] == out[i - 1].tip[1]);
    for (int i = 0; i < count; i++) {
        check_point(&out[i], "load callback sweep");
        CHECK_REL(out[i].reaction[1], 0.4 * k[i], 1e-9);
        CHECK_REL(out[i].kappa_n, k[i], 1e-12);
    }
    /* the same last point from node_force at kappa_n = 2 */
    {
        double f[3 * (n + 1)];
        memset(f, 0, sizeof f);
        f[3 * n + 1] = -0.8;
        bc_rod_def da = nd_def(n, 1);
        da.node_force = f;
        da.kappa_n = 2.0;
        bc_rod_point pa;
        if (!solve_def(&da, &pa)) {
            CHECK_ABS(out[3].tip[0], pa.tip[0], 1e-9);
            CHECK_ABS(out[3].tip[1], pa.tip[1], 1e-9);
            CHECK_REL(out[3].potential, pa.potential, 1e-9);
        }
    }
    /* a stop at the third call of the next sweep */
    c.calls = 0;
    c.fail_at = 3;
    static const double k2[4] = {2.5, 3.0, 3.5, 4.0};
    count = 0;
    bc_rod_stats st;
    CHECK_STATUS(bc_rod_sweep(r, k2, 4, 8, out, &count, &st), BC_CANCELLED);
    CHECK_MESSAGE("load callback returned 1");
    CHECK(st.status == BC_CANCELLED);
    CHECK(count == 2);
    bc_rod_point cur;
    CHECK_OK(bc_rod_current(r, &cur));
    if (count == 2) {
        CHECK(cur.tip[0] == out[1].tip[0] && cur.tip[1] == out[1].tip[1]);
        CHECK_REL(cur.kappa_n, 3.0, 1e-12);
        CHECK_REL(cur.reaction[1], 0.4 * 3.0, 1e-9);
    }
    /* it goes on from there once the callback lets it */
    c.fail_at = 0;
    bc_rod_point p;
    CHECK_OK(bc_rod_solve(r, 4.0, &p, NULL));
    check_point(&p, "load callback after a stop");
    CHECK_REL(p.reaction[1], 1.6, 1e-9);
    /* a non-finite force */
    c.calls = 0;
    c.nan_at = 1;
    CHECK_STATUS(bc_rod_solve(r, 4.5, &p, NULL), BC_ERR_INVALID);
    CHECK_MESSAGE("force[180] = nan N (node 60)");
    c.nan_at = 0;
    CHECK_OK(bc_rod_current(r, &cur));
    CHECK_REL(cur.kappa_n, 4.0, 1e-12);
    bc_rod_destroy(r);

    /* a trace: the callback once before and once per continuation step; with a constant
     * load the array's branch */
    {
        double f[3 * (n + 1)];
        memset(f, 0, sizeof f);
        f[3 * n + 1] = -0.5;
        bc_rod_def da = nd_def(n, 1), dc = nd_def(n, 1);
        da.node_force = f;
        load_ctx cc = {0, 0, 0, -0.5, 0, 0, {0}};
        dc.load = tip_load;
        dc.load_context = &cc;
        bc_rod *ra = make(&da), *rc = make(&dc);
        if (ra && rc) {
            static const double kv[3] = {1, 2, 3};
            bc_rod_point oa[16], oc[16];
            int na = 0, nc = 0;
            bc_rod_stats sa, sc;
            CHECK_OK(bc_rod_trace(ra, kv, 3, 16, oa, &na, &sa));
            CHECK_OK(bc_rod_trace(rc, kv, 3, 16, oc, &nc, &sc));
            CHECK(na == 3 && nc == 3);
            CHECK(cc.calls >= 1 + sc.steps);
            fprintf(stderr,
                    "  trace with a constant load callback: %d calls, %d steps (%d "
                    "rejected)\n",
                    cc.calls, sc.steps, sc.rejected);
            for (int i = 0; i < na && i < nc; i++) {
                check_point(&oc[i], "load callback trace");
                CHECK_ABS(oc[i].tip[0], oa[i].tip[0], 1e-9);
                CHECK_ABS(oc[i].tip[1], oa[i].tip[1], 1e-9);
            }
            /* stopped at the trace's second call: the state of the step's start */
            cc.calls = 0;
            cc.fail_at = 2;
            static const double kb[2] = {3, 1};
            CHECK_STATUS(bc_rod_trace(rc, kb, 2, 16, oc, &nc, NULL), BC_CANCELLED);
            CHECK(nc == 1);
            CHECK_OK(bc_rod_current(rc, &cur));
            CHECK_REL(cur.kappa_n, 3.0, 1e-12);
        }
        bc_rod_destroy(ra);
        bc_rod_destroy(rc);
    }
}

/* Bad node loads: every entry validated, named with its node; planar rods take no z force;
 * networks take none. */
static void test_node_force_invalid(void)
{
    const int n = 10;
    double f[3 * (n + 1)];
    memset(f, 0, sizeof f);
    bc_rod_def d = nd_def(n, 1);
    d.node_force = f;
    bc_rod *r = NULL;
    f[7] = NAN;
    CHECK_STATUS(bc_rod_create(&d, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("node_force[7]");
    f[7] = 2e9;
    CHECK_STATUS(bc_rod_create(&d, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("node_force[7] = 2e+09 N: must be in [-1e+09, 1e+09] N");
    f[7] = 0;
    f[5] = 0.3;
    CHECK_STATUS(bc_rod_create(&d, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("node_force[5] = 0.3 N (z of node 1): must be 0 in planar mode");
    CHECK(r == NULL);
    /* in 3D a z force is a load like any */
    d.planar = 0;
    CHECK_OK(bc_rod_create(&d, &r));
    bc_rod_destroy(r);
    /* a planar callback's z force */
    d.planar = 1;
    d.node_force = NULL;
    load_ctx c = {0, 0, 0, -0.1, 0, 0.25, {0}};
    d.load = tip_load;
    d.load_context = &c;
    r = make(&d);
    if (r) {
        bc_rod_point p;
        CHECK_STATUS(bc_rod_solve(r, 0, &p, NULL), BC_ERR_INVALID);
        CHECK_MESSAGE("force[32] = 0.25 N (z of node 10): must be 0 in planar mode");
        c.fz = 0;
        CHECK_OK(bc_rod_solve(r, 0, &p, NULL));
        CHECK_REL(p.reaction[1], 0.1, 1e-9);
        bc_rod_destroy(r);
    }
    /* networks */
    bc_rod_branch b[1];
    b[0].def = nd_def(n, 0);
    b[0].parent = -1;
    memset(b[0].offset, 0, sizeof b[0].offset);
    b[0].offset[0] = b[0].offset[4] = b[0].offset[8] = 1;
    b[0].def.node_force = f;
    f[5] = 0;
    bc_rod_network *net = NULL;
    CHECK_STATUS(bc_rod_network_create(b, 1, &net), BC_ERR_INVALID);
    CHECK_MESSAGE("branch 0: node_force: user node loads are not supported in networks");
    b[0].def.node_force = NULL;
    b[0].def.load = tip_load;
    CHECK_STATUS(bc_rod_network_create(b, 1, &net), BC_ERR_INVALID);
    CHECK_MESSAGE("branch 0: load:");
    CHECK(net == NULL);
}

int main(void)
{
    bc_set_allocator(count_alloc, count_free, NULL);
    gsl_set_error_handler_off();
    g_csv =
        test_validation_csv("rod_validation.csv", "case,param,quantity,reference,table,n200,n400,"
                                                  "extrapolated,err200,err400,err_extrapolated");
    RUN(test_defaults);
    RUN(test_invalid_inputs);
    RUN(test_arc_exact);
    RUN(test_tip_load);
    RUN(test_own_weight);
    RUN(test_curved_gravity);
    RUN(test_elastica);
    RUN(test_column_stability);
    RUN(test_block);
    RUN(test_convergence);
    RUN(test_energy);
    RUN(test_invariance);
    RUN(test_hanging_fold);
    RUN(test_pull);
    RUN(test_determinism);
    RUN(test_memory);
    RUN(test_no_allocation_in_newton);
    RUN(test_curvature_profile);
    RUN(test_node_force_uniform);
    RUN(test_node_force_tip);
    RUN(test_node_force_large);
    RUN(test_load_callback);
    RUN(test_node_force_invalid);
    RUN(test_pinned);
    RUN(test_profiles);
    RUN(test_hessian_fd);
    RUN(test_contact_crossed);
    RUN(test_radius_profile);
    RUN(test_self_contact); /* last: it has corrupted the heap of the engine of the day */
    if (g_csv)
        fclose(g_csv);
    fprintf(stderr,
            "  %d converged points checked: force balance <= %.2e, moment balance <= %.2e\n",
            g_points, g_max_force_balance, g_max_moment_balance);
    return test_summary();
}
#endif
