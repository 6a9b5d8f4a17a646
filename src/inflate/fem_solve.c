/* Newton's method, the bordered banded solve and the continuation of the branch.
 *
 * Linear systems. The unknowns are the banded block b (displacements and element
 * pressures, numbered line by line: fem_mesh.c) and three globals y = (lambda0, kappa, P):
 *     [ K  B ] [db]   [r_b]        K  banded, B = dR_b / dy (n x 3),
 *     [ C  D ] [dy] = [r_y],       C = (B_0^T; B_1^T; t^T), D 3 x 3,
 * the last row being the continuation constraint: dP = 0 at a fixed pressure, or the
 * pseudo-arclength condition t . dz = -c, t = W tau_a (Riks 1979; Crisfield, Non-linear
 * Finite Element Analysis of Solids and Structures, 1991, ch. 9). Elimination of the block
 * (bordering): K X = [r_b, B] by one banded LU (LAPACK dgbtrf/dgbtrs, partial pivoting,
 * which the saddle-point structure of the mixed elements needs), then the 3 x 3 Schur
 * complement S = D - C K^-1 B. Why banded rather than a general sparse LU: the mapped mesh
 * numbered along psi has a half-bandwidth of two node lines, fixed as the mesh is refined
 * around, so the band costs O(n w^2) like a sparse LU of this 2D strip would, needs no
 * allocation after create (UMFPACK allocates inside every numeric factorization), and is
 * deterministic. The three globals couple to every element and would fill the band: the
 * bordering keeps them out of it. K is the tangent at fixed lambda0, kappa and P. The
 * pressure limit point of the capped tube is a singularity of the full system (free
 * lambda0 and kappa), not of K: at fixed axial stretch an inflated neo-Hookean tube has no
 * limit point (thin tube: P R / (G H) = (1 - l^-4 lz^-2) / lz grows with the hoop stretch
 * l at fixed lz), and K stayed regular along every branch of the tests, the cast sections'
 * included; the arclength row keeps the full system regular at the fold. A singular K
 * (exactly zero pivot) is reported as BC_ERR_SINGULAR by the step and shortens it.
 *
 * Newton. Residual and consistent tangent from fem_element.c; a backtracking line search
 * on the Euclidean norm of the residual (Armijo, factor 1/2) guards the first iterations
 * and rejects inadmissible states (inverted elements, lambda_z <= 0). Converged when the
 * largest scaled residual component is below def.tolerance.
 *
 * Continuation. From a converged state with unit tangent tau (W-norm of fem.h), a target
 * pressure within reach along the tangent (|P_t - P| / |tau_P| <= ds, tau_P not small) is
 * solved directly at fixed pressure from the tangent predictor; otherwise the branch is
 * followed by pseudo-arclength steps of length ds. The step adapts to the Newton
 * iterations (halved on failure). A change of sign of dP/ds between two points brackets a
 * pressure limit point; it is located by Illinois regula falsi on dP/ds along the
 * arclength from the last point before it, each trial a converged arclength solve, and
 * reported. */
#include "fem_internal.h"

#include "core/core.h"

#include <lapacke.h>
#include <math.h>
#include <string.h>
#include <time.h>

/* Natural (fixed-pressure) steps only while the tangent's pressure component (its share
 * of the unit W-norm) exceeds this: below, the branch is close to a fold, where
 * fixed-pressure Newton is ill-conditioned and arclength steps take over. */
#define NATURAL_THRESHOLD 0.2
/* Line search: at most this many halvings, Armijo constant. */
#define LINE_SEARCH_CUTS 8
#define ARMIJO           1e-4
/* Regula falsi iterations to locate a limit point (it stops at def.limit_tolerance). */
#define LIMIT_ITERATIONS 60

static int factor(bc_fem *f)
{
    int nb = f->nb, kl = f->kl, ku = f->ku, lds = f->ld_asm, ld = f->ldab;
    for (int j = 0; j < nb; j++) {
        double *col = f->lu + (size_t)j * ld;
        memset(col, 0, sizeof(double) * (size_t)kl);
        memcpy(col + kl, f->ab + (size_t)j * lds, sizeof(double) * (size_t)lds);
    }
    lapack_int info = LAPACKE_dgbtrf_work(LAPACK_COL_MAJOR, nb, nb, kl, ku, f->lu, ld, f->ipiv);
    if (info != 0)
        return BC_ERR_SINGULAR;
    memcpy(f->xb, f->border, sizeof(double) * 3 * (size_t)nb);
    info = LAPACKE_dgbtrs_work(LAPACK_COL_MAJOR, 'N', nb, kl, ku, 3, f->lu, ld, f->ipiv, f->xb, nb);
    if (info != 0)
        return BC_ERR_SINGULAR;
    memcpy(f->dfac, f->d, sizeof f->d);
    f->factored = 1;
    return BC_OK;
}

static double dot(const double *a, const double *b, int n)
{
    double s = 0;
    for (int i = 0; i < n; i++)
        s += a[i] * b[i];
    return s;
}

/* 3 x 3 Gaussian elimination with partial pivoting. */
static int solve3(double a[3][3], double b[3])
{
    for (int c = 0; c < 3; c++) {
        int p = c;
        for (int r = c + 1; r < 3; r++)
            if (fabs(a[r][c]) > fabs(a[p][c]))
                p = r;
        if (!(fabs(a[p][c]) > 1e-300))
            return BC_ERR_SINGULAR;
        if (p != c) {
            for (int k = 0; k < 3; k++) {
                double t = a[c][k];
                a[c][k] = a[p][k];
                a[p][k] = t;
            }
            double t = b[c];
            b[c] = b[p];
            b[p] = t;
        }
        for (int r = c + 1; r < 3; r++) {
            double m = a[r][c] / a[c][c];
            for (int k = c; k < 3; k++)
                a[r][k] -= m * a[c][k];
            b[r] -= m * b[c];
        }
    }
    for (int c = 2; c >= 0; c--) {
        for (int k = c + 1; k < 3; k++)
            b[c] -= a[c][k] * b[k];
        b[c] /= a[c][c];
    }
    return BC_OK;
}

/* The constraint row of the last factorization's system: t over the band (f->trow) and
 * over the globals (row 2 of the corner). tw == NULL: fixed pressure. */
static void set_row(bc_fem *f, const double *tw)
{
    for (int b = 0; b < f->nb; b++)
        f->trow[b] = tw ? tw[f->state_of[b]] : 0.0;
    f->dfac[2][0] = tw ? tw[f->il] : 0.0;
    f->dfac[2][1] = tw ? tw[f->ik] : 0.0;
    f->dfac[2][2] = tw ? tw[f->iP] : 1.0;
}

/* Solve the bordered system with the last factorization: rb (band, may be NULL for 0)
 * and ry (3), into the state-shaped step dz. */
static int bordered_solve(bc_fem *f, const double *rb, const double ry[3], double *dz)
{
    int nb = f->nb;
    double *x0 = f->work;
    if (rb) {
        memcpy(x0, rb, sizeof(double) * (size_t)nb);
        lapack_int info = LAPACKE_dgbtrs_work(LAPACK_COL_MAJOR, 'N', nb, f->kl, f->ku, 1, f->lu,
                                              f->ldab, f->ipiv, x0, nb);
        if (info != 0)
            return BC_ERR_SINGULAR;
    } else {
        memset(x0, 0, sizeof(double) * (size_t)nb);
    }
    const double *crow[3] = {f->border, f->border + nb, f->trow};
    double s[3][3], y[3];
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++)
            s[r][c] = f->dfac[r][c] - dot(crow[r], f->xb + (size_t)c * nb, nb);
        y[r] = ry[r] - (rb ? dot(crow[r], x0, nb) : 0.0);
    }
    if (solve3(s, y))
        return BC_ERR_SINGULAR;
    memset(dz, 0, sizeof(double) * (size_t)f->ns);
    for (int b = 0; b < nb; b++)
        dz[f->state_of[b]] =
            x0[b] - f->xb[b] * y[0] - f->xb[b + nb] * y[1] - f->xb[b + 2 * (size_t)nb] * y[2];
    dz[f->il] = y[0];
    dz[f->ik] = y[1];
    dz[f->iP] = y[2];
    return BC_OK;
}

static double wdot(const bc_fem *f, const double *a, const double *b)
{
    double s = 0;
    for (int i = 0; i < f->ns; i++)
        s += f->weight[i] * a[i] * b[i];
    return s;
}

/* Norms of the residual in f->res plus the constraint residual c. */
static void norms(const bc_fem *f, double c, double *inf, double *two)
{
    double m = fabs(c), s = c * c;
    for (int i = 0; i < f->nb + 2; i++) {
        double a = fabs(f->res[i]);
        m = a > m ? a : m;
        s += a * a;
    }
    *inf = m;
    *two = sqrt(s);
}

/* Constraint residual at z: arclength (z - za) . W ta - ds, or 0 at fixed pressure. */
static double constraint(const bc_fem *f, const double *z, const double *za, const double *ta,
                         double ds)
{
    if (!ta)
        return 0.0;
    double s = 0;
    for (int i = 0; i < f->ns; i++)
        s += f->weight[i] * ta[i] * (z[i] - za[i]);
    return s - ds;
}

typedef struct newton_result {
    int iterations;
    double residual;
} newton_result;

/* Newton from z (overwritten). ta == NULL: fixed pressure z[iP]; else the arclength
 * constraint about za along ta with length ds. On success the assembled Jacobian (f->ab,
 * border, d) is that of the returned z, and the factorization that of the iterate before
 * (or of z itself if f->factored was cleared and it converged at once: see tangent()). */
static int newton(bc_fem *f, double *z, const double *za, const double *ta, double ds,
                  newton_result *nr)
{
    const bc_fem_def *d = &f->def;
    double *tw = f->tw; /* W ta */
    if (ta)
        for (int i = 0; i < f->ns; i++)
            tw[i] = f->weight[i] * ta[i];
    nr->iterations = 0;
    nr->residual = INFINITY;
    f->factored = 0;
    if (bc_fem__evaluate(f, z, BC_FEM_RESIDUAL | BC_FEM_JACOBIAN, NULL, NULL))
        return BC_ERR_NO_CONVERGENCE;
    double c = constraint(f, z, za, ta, ds), rinf, r2;
    norms(f, c, &rinf, &r2);
    nr->residual = rinf;
    f->last_residual = rinf;
    for (int it = 0; it < d->max_iterations; it++) {
        if (rinf <= d->tolerance)
            return BC_OK;
        int s = factor(f);
        if (s)
            return s;
        set_row(f, ta ? tw : NULL);
        double ry[3] = {-f->res[f->nb], -f->res[f->nb + 1], -c};
        for (int b = 0; b < f->nb; b++)
            f->rb[b] = -f->res[b];
        s = bordered_solve(f, f->rb, ry, f->dz);
        if (s)
            return s;
        nr->iterations++;
        f->it_total++;
        double alpha = 1.0;
        int accepted = 0;
        for (int ls = 0; ls < LINE_SEARCH_CUTS; ls++) {
            for (int i = 0; i < f->ns; i++)
                f->z_try[i] = z[i] + alpha * f->dz[i];
            if (bc_fem__evaluate(f, f->z_try, BC_FEM_RESIDUAL | BC_FEM_JACOBIAN, NULL, NULL) ==
                BC_OK) {
                double ct = constraint(f, f->z_try, za, ta, ds), ti, t2;
                norms(f, ct, &ti, &t2);
                if (ti <= d->tolerance || t2 <= (1.0 - ARMIJO * alpha) * r2) {
                    c = ct;
                    rinf = ti;
                    r2 = t2;
                    accepted = 1;
                    break;
                }
            }
            alpha *= 0.5;
        }
        if (!accepted) {
            /* Leave f->ab consistent with z for a caller that inspects it. */
            bc_fem__evaluate(f, z, BC_FEM_RESIDUAL | BC_FEM_JACOBIAN, NULL, NULL);
            f->last_residual = rinf;
            return BC_ERR_NO_CONVERGENCE;
        }
        memcpy(z, f->z_try, sizeof(double) * (size_t)f->ns);
        nr->residual = rinf;
        f->last_residual = rinf;
    }
    f->last_residual = rinf;
    return rinf <= d->tolerance ? BC_OK : BC_ERR_NO_CONVERGENCE;
}

/* Tangent at the state of the last Newton solve: dz/ds with t . tau = 1, t = W tref (or
 * dP = 1 if tref == NULL), into tau, then scaled to unit W-norm. Uses the last
 * factorization if there was one in that solve (one Newton step behind: the error is of
 * the size of the last step), else factors the Jacobian assembled at z. */
static int tangent(bc_fem *f, const double *tref, double *tau)
{
    if (!f->factored) {
        int s = factor(f);
        if (s)
            return s;
    }
    double *tw = f->tw;
    if (tref)
        for (int i = 0; i < f->ns; i++)
            tw[i] = f->weight[i] * tref[i];
    set_row(f, tref ? tw : NULL);
    double ry[3] = {0, 0, 1};
    int s = bordered_solve(f, NULL, ry, tau);
    if (s)
        return s;
    double n = sqrt(wdot(f, tau, tau));
    if (!(n > 0) || !isfinite(n))
        return BC_ERR_SINGULAR;
    for (int i = 0; i < f->ns; i++)
        tau[i] /= n;
    return BC_OK;
}

static void record(bc_fem *f, const double *z, const newton_result *nr, int limit, bc_fem_point *pt)
{
    if (!pt)
        return;
    bc_fem__point(f, z, pt);
    pt->iterations = nr->iterations;
    pt->residual = nr->residual;
    pt->converged = nr->residual <= f->def.tolerance;
    pt->limit_point = limit;
}

/* Make src (with unit tangent tan) the current state. */
static void accept(bc_fem *f, const double *src, const double *tan, const newton_result *nr,
                   int limit)
{
    size_t bytes = sizeof(double) * (size_t)f->ns;
    memcpy(f->z, src, bytes);
    memcpy(f->tangent, tan, bytes);
    f->z_res = nr->residual;
    f->z_it = nr->iterations;
    f->z_limit = limit;
    f->steps++;
}

static void adapt(bc_fem *f, int iterations, double used)
{
    const bc_fem_def *d = &f->def;
    double factor = 1.0;
    if (iterations > d->newton_target)
        factor = fmax(0.5, sqrt((double)d->newton_target / iterations));
    else if (used >= 0.5 * f->ds)
        factor = iterations <= 1 ? 2.0 : fmin(2.0, sqrt((double)d->newton_target / iterations));
    f->ds = fmin(d->step_max, fmax(d->step_min, f->ds * factor));
}

/* Locate the limit point between f->z (tangent f->tangent, dP/ds dir = g_a > 0) and
 * f->z_b, an arclength ds_ab further (g_b < 0 there), by Illinois regula falsi on dP/ds.
 * The best estimate (smallest |dP/ds|) is left in f->z_a with its unit tangent in
 * f->tan_a. */
static int locate_limit(bc_fem *f, double ds_ab, double g_a, double g_b, double dir,
                        newton_result *best_nr)
{
    const double *za = f->z, *ta = f->tangent, *zb = f->z_b;
    double s_lo = 0, g_lo = g_a, s_hi = ds_ab, g_hi = g_b;
    double best = INFINITY;
    int side = 0, have = 0;
    for (int it = 0; it < LIMIT_ITERATIONS; it++) {
        double mid = 0.5 * (s_lo + s_hi);
        double s = s_hi - g_hi * (s_hi - s_lo) / (g_hi - g_lo);
        if (!(s > s_lo && s < s_hi))
            s = mid;
        for (int i = 0; i < f->ns; i++)
            f->z_c[i] = za[i] + (s / ds_ab) * (zb[i] - za[i]);
        newton_result nr;
        int st = newton(f, f->z_c, za, ta, s, &nr);
        if (st == BC_OK)
            st = tangent(f, ta, f->tan_c);
        if (st != BC_OK)
            break;
        double g = f->tan_c[f->iP] * dir;
        if (fabs(g) < best) {
            best = fabs(g);
            memcpy(f->z_a, f->z_c, sizeof(double) * (size_t)f->ns);
            memcpy(f->tan_a, f->tan_c, sizeof(double) * (size_t)f->ns);
            *best_nr = nr;
            have = 1;
        }
        if (g == 0 || s_hi - s_lo <= f->def.limit_tolerance * ds_ab)
            break;
        if (g > 0) {
            s_lo = s;
            g_lo = g;
            if (side == 1)
                g_hi *= 0.5;
            side = 1;
        } else {
            s_hi = s;
            g_hi = g;
            if (side == -1)
                g_lo *= 0.5;
            side = -1;
        }
    }
    return have ? BC_OK : BC_ERR_NO_CONVERGENCE;
}

static double target(double p_end, int points, int k)
{
    return k == points - 1 ? p_end : p_end * (k + 1) / points;
}

static int give_up(bc_fem *f, double p_target, const char *why)
{
    return bc_error(BC_ERR_NO_CONVERGENCE,
                    "fem: no convergence on the way to P = %g Pa: %s (reached P = %g Pa after "
                    "%d steps, %d rejected; last residual %g, tolerance %g)",
                    p_target * f->modulus, why, f->z[f->iP] * f->modulus, f->steps, f->rejected,
                    f->last_residual, f->def.tolerance);
}

/* Follow the branch from the current state through the targets p_k (scaled), writing a
 * point for each; stops at a pressure limit point (BC_LIMIT_POINT). */
static int trace(bc_fem *f, double p_end, int points, bc_fem_point *pts, int *count, double *plim)
{
    const bc_fem_def *d = &f->def;
    int ns = f->ns, iP = f->iP;
    size_t bytes = sizeof(double) * (size_t)ns;
    double sw = sqrt(f->p_weight);
    newton_result nr;
    *count = 0;
    *plim = NAN;

    int s = newton(f, f->z, NULL, NULL, 0, &nr);
    if (s)
        return give_up(f, target(p_end, points, 0), "the current state does not converge");
    f->z_res = nr.residual;
    if (nr.iterations)
        f->z_it = nr.iterations;
    s = tangent(f, f->have_tangent ? f->tangent : NULL, f->tan_b);
    if (s)
        return give_up(f, target(p_end, points, 0), "singular tangent at the current state");
    memcpy(f->tangent, f->tan_b, bytes);
    f->have_tangent = 1;
    if ((target(p_end, points, 0) - f->z[iP]) * f->tangent[iP] < 0)
        for (int i = 0; i < ns; i++)
            f->tangent[i] = -f->tangent[i];

    int k = 0;
    while (k < points) {
        double pt = target(p_end, points, k), pa = f->z[iP];
        if (f->steps + f->rejected >= d->max_steps)
            return give_up(f, pt, "max_steps reached");
        if (f->ds < d->step_min)
            return give_up(f, pt, "the step fell below step_min");
        if (pt == pa) {
            if (pts)
                bc_fem_current(f, pts + k);
            k++;
            *count = k;
            continue;
        }
        double dir = pt > pa ? 1.0 : -1.0;
        double ga = f->tangent[iP] * dir;
        double dist = ga > 0 ? fabs(pt - pa) / ga : INFINITY;

        if (sw * ga > NATURAL_THRESHOLD && dist <= f->ds) {
            for (int i = 0; i < ns; i++)
                f->z_b[i] = f->z[i] + dist * f->tangent[i];
            f->z_b[iP] = pt;
            s = newton(f, f->z_b, NULL, NULL, 0, &nr);
            if (s == BC_OK)
                s = tangent(f, f->tangent, f->tan_b);
            if (s == BC_OK && f->tan_b[iP] * dir > 0) {
                accept(f, f->z_b, f->tan_b, &nr, 0);
                if (pts)
                    record(f, f->z, &nr, 0, pts + k);
                k++;
                *count = k;
                adapt(f, nr.iterations, dist);
                continue;
            }
            f->rejected++;
            f->ds = 0.5 * dist;
            continue;
        }

        double ds = f->ds;
        for (int i = 0; i < ns; i++)
            f->z_b[i] = f->z[i] + ds * f->tangent[i];
        s = newton(f, f->z_b, f->z, f->tangent, ds, &nr);
        if (s == BC_OK)
            s = tangent(f, f->tangent, f->tan_b);
        if (s != BC_OK) {
            f->rejected++;
            f->ds *= 0.5;
            continue;
        }
        double gb = f->tan_b[iP] * dir;
        if (gb < 0) {
            newton_result lim;
            s = locate_limit(f, ds, ga, gb, dir, &lim);
            if (s)
                return give_up(f, pt, "the limit point could not be located");
            accept(f, f->z_a, f->tan_a, &lim, 1);
            if (pts)
                record(f, f->z, &lim, 1, pts + k);
            *count = k + 1;
            *plim = f->z[iP] * f->modulus;
            return BC_LIMIT_POINT;
        }
        if ((f->z_b[iP] - pt) * dir >= 0) {
            double sig = (pt - pa) / (f->z_b[iP] - pa);
            for (int i = 0; i < ns; i++)
                f->z_c[i] = f->z[i] + sig * (f->z_b[i] - f->z[i]);
            f->z_c[iP] = pt;
            newton_result nc;
            s = newton(f, f->z_c, NULL, NULL, 0, &nc);
            if (s == BC_OK)
                s = tangent(f, f->tangent, f->tan_c);
            if (s == BC_OK && f->tan_c[iP] * dir > 0) {
                accept(f, f->z_c, f->tan_c, &nc, 0);
                if (pts)
                    record(f, f->z, &nc, 0, pts + k);
                k++;
                *count = k;
                adapt(f, nr.iterations, ds);
                continue;
            }
            f->rejected++;
            f->ds *= 0.5;
            continue;
        }
        accept(f, f->z_b, f->tan_b, &nr, 0);
        adapt(f, nr.iterations, ds);
    }
    return BC_OK;
}

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void begin(bc_fem *f)
{
    f->it_total = 0;
    f->steps = 0;
    f->rejected = 0;
    f->last_residual = NAN;
}

static void finish(bc_fem *f, int status, double t0, double plim, bc_fem_stats *st)
{
    if (!st)
        return;
    st->iterations = f->it_total;
    st->steps = f->steps;
    st->rejected = f->rejected;
    st->residual = f->last_residual;
    st->time_s = now() - t0;
    st->limit_pressure = plim;
    st->status = status;
}

static void empty_stats(bc_fem_stats *st, int status)
{
    if (!st)
        return;
    memset(st, 0, sizeof *st);
    st->residual = NAN;
    st->limit_pressure = NAN;
    st->status = status;
}

int bc_fem_solve(bc_fem *f, double pressure, bc_fem_point *point, bc_fem_stats *stats)
{
    double t0 = now();
    if (!f) {
        empty_stats(stats, BC_ERR_INVALID);
        return bc_error(BC_ERR_INVALID, "fem solve: missing fem object");
    }
    int s = bc_check_finite("pressure", pressure, "Pa");
    if (s) {
        empty_stats(stats, s);
        return s;
    }
    begin(f);
    int count;
    double plim;
    s = trace(f, pressure / f->modulus, 1, point, &count, &plim);
    if (s < 0 && point)
        bc_fem_current(f, point);
    finish(f, s, t0, plim, stats);
    return s;
}

int bc_fem_sweep(bc_fem *f, double p_max, int points, bc_fem_point *out, int *count,
                 bc_fem_stats *stats)
{
    double t0 = now();
    if (count)
        *count = 0;
    if (!f || !out || !count) {
        empty_stats(stats, BC_ERR_INVALID);
        return bc_error(BC_ERR_INVALID, "fem sweep: missing fem object, output or count");
    }
    int s = bc_check_positive("p_max", p_max, "Pa");
    if (!s && (points < 1 || points > 1000000))
        s = bc_error(BC_ERR_INVALID, "points = %d: must be in [1, 1000000]", points);
    if (s) {
        empty_stats(stats, s);
        return s;
    }
    bc_fem_reset(f);
    begin(f);
    double plim;
    s = trace(f, p_max / f->modulus, points, out, count, &plim);
    finish(f, s, t0, plim, stats);
    return s;
}
