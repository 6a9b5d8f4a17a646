/* Equilibria of the rod: Newton with the exact Hessian, pseudo-arclength continuation
 * through folds, quasi-static sweeps, stability from the inertia of the Hessian.
 *
 * Newton. The Hessian H of the potential over the free DOFs is factored as L D L^T without
 * pivoting: in a band of its own (band_factor) when only neighbours are coupled, by
 * SuiteSparse's LDL in AMD's order (rod_sparse.c) once self-contact couples distant nodes.
 * By Sylvester's
 * law the number of negative entries of D is the number of negative eigenvalues of H: 0 at
 * a stable equilibrium (a strict local minimum of the potential under the supports), one
 * more past each simple fold. Increments keep each segment's chord in its frame
 * (rod_increment_chords) and are capped at 0.5 rad and L/5 ((a + h)/2 with self-contact
 * while distant parts are near; free steps are checked by rod_contact_crossed), without a
 * line search. An indefinite factor is refined by two passes of iterative
 * refinement. Converged: the scaled residual below def.tolerance, or at its round-off floor
 * (tol_floor, rod.c) with negligible or stagnating increments.
 *
 * Continuation (Keller 1977; Riks 1979). The unknowns z = (q, p), the metric
 *   <u, v> = (1/n) sum_I w_I u_I v_I + u_p v_p / p_s^2
 * (w = 1/L^2 on positions, 1 on rotations; p_s the parameter's scale: 1/L for curvature,
 * the force scale for forces, L for displacements), the unit tangent t from
 * H b = -dg/dp (t ~ (b, 1)), oriented along the motion. Predictor z + ds t, corrector
 * Newton on g = 0 and <t, z - z_pred> = 0, solved by bordering with the two solves
 * H a = -g, H b = -dg/dp, within a trust radius of ds. dg/dp is analytic (rod_energy.c:
 * the natural strains' derivatives, the loads, the Hessian's coupling to moving held
 * values; central differences only for a clamped end's frame in the load factor). Away
 * from folds (p's share of the tangent above NATURAL_SHARE) the steps are in p itself,
 * landing on the requested values. Steps grow (x1.5) when Newton converges in 3 iterations
 * or fewer, shrink when it takes 8 or more, and are halved on failure or when the tangent
 * turns by more than 25 degrees. A fold (t_p changing sign) and each requested parameter
 * value are located by regula falsi on the step length.
 *
 * Sweeps (quasi-static loading, bc_rod_sweep and bc_rod_solve): continuation along the
 * branch while it stays stable; at a fold, or where the branch loses stability without one
 * (a symmetric bifurcation), the rod descends its potential at the next value (minimize:
 * Levenberg-Marquardt-shifted Newton with Armijo backtracking, leaving a symmetric saddle
 * along the eigenvector of H whose eigenvalue is the smallest in magnitude, by inverse
 * iteration). */
#include "rod_internal.h"

#include "core/core.h"
#include "core/vec3.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------------- linear algebra */

/* L D L^T of the band, no pivoting, in place: U = L^T where A's upper part was, D on the
 * diagonal (as LDL's factor; Sylvester's law counts D's negative entries as
 * the Hessian's negative eigenvalues). Written here because LAPACK's band routines factor
 * positive definite bands only (dpbtrf) or pivot (dgbtrf), which loses the inertia. */
static void band_fill(bc_rod *r)
{
    int n = (int)r->A->ncol, kd = r->kd, ld = kd + 1;
    double *B = r->band;
    const int *Ap = r->A->p, *Ai = r->A->i;
    const double *Ax = r->A->x;
    for (int j = 0; j < n; j++) {
        double *bj = B + (size_t)j * ld;
        int cnt = Ap[j + 1] - Ap[j], full = (j < kd ? j : kd) + 1;
        /* a column that fills its part of the band (rows sorted, the band's pattern):
         * copied whole */
        if (cnt == full) {
            for (int i = 0; i < ld - cnt; i++)
                bj[i] = 0;
            memcpy(bj + ld - cnt, Ax + Ap[j], sizeof(double) * (size_t)cnt);
        } else {
            memset(bj, 0, sizeof(double) * (size_t)ld);
            for (int q = Ap[j]; q < Ap[j + 1]; q++)
                bj[kd + Ai[q] - j] = Ax[q];
        }
    }
}

/* Column j of the band's L D L^T (cj[i] = U(i, j) over its rows, w = the same column from
 * its first stored row): w_i = a_ij - sum_{k<i} u_ki w_k, then u_ij = w_i / d_i and
 * d_j = a_jj - sum_i w_i u_ij. For kd a constant (the rod's 8 in 3D, 4 in the plane,
 * dispatched below) the compiler unrolls the interior columns' loops. Returns d_j. */
static inline __attribute__((always_inline)) double ldl_column(double *B, const double *dinv, int j,
                                                               int kd)
{
    int ld = kd + 1;
    if (j >= kd) {
        double *w = B + (size_t)j * ld; /* w[t]: row j - kd + t; w[kd]: the diagonal */
#pragma GCC unroll 8
        for (int t = 0; t < kd; t++) {
            const double *col = B + (size_t)(j - kd + t) * ld; /* row j - kd + u at kd + u - t */
            double sum = w[t];
#pragma GCC unroll 8
            for (int u = 0; u < t; u++)
                sum -= col[kd + u - t] * w[u];
            w[t] = sum;
        }
        double dj = w[kd];
#pragma GCC unroll 8
        for (int t = 0; t < kd; t++) {
            double u = w[t] * dinv[j - kd + t];
            dj -= w[t] * u;
            w[t] = u;
        }
        return dj;
    }
    double *cj = B + (size_t)j * ld + kd - j;
    for (int i = 0; i < j; i++) {
        const double *ci = B + (size_t)i * ld + kd - i;
        double sum = cj[i];
        for (int k = 0; k < i; k++)
            sum -= ci[k] * cj[k];
        cj[i] = sum;
    }
    double dj = cj[j];
    for (int i = 0; i < j; i++) {
        double u = cj[i] * dinv[i];
        dj -= cj[i] * u;
        cj[i] = u;
    }
    return dj;
}

static inline __attribute__((always_inline)) int ldl_band(double *B, double *dinv, int n, int kd,
                                                          int *neg)
{
    for (int j = 0; j < n; j++) {
        double dj = ldl_column(B, dinv, j, kd);
        if (!(dj != 0) || !isfinite(dj))
            return j;
        B[(size_t)j * (kd + 1) + kd] = dj;
        dinv[j] = 1.0 / dj;
        *neg += dj < 0;
    }
    return -1;
}

static int band_factor(bc_rod *r)
{
    int n = (int)r->A->ncol, kd = r->kd;
    double *B = r->band, *dinv = r->band_dinv;
    band_fill(r);
    int neg = 0, zero;
    switch (kd) {
    case 8:
        zero = ldl_band(B, dinv, n, 8, &neg);
        break;
    case 4:
        zero = ldl_band(B, dinv, n, 4, &neg);
        break;
    default:
        zero = ldl_band(B, dinv, n, kd, &neg);
    }
    if (zero >= 0)
        return bc_error(BC_ERR_SINGULAR, "rod: singular Hessian (zero pivot at %d of %d)", zero, n);
    r->negative = neg;
    return BC_OK;
}

/* x = (L D L^T)^{-1} b with the band factor, kd a constant where it can be. */
static inline __attribute__((always_inline)) void
ldl_band_solve(const double *B, const double *dinv, int n, int kd, const double *b, double *x)
{
    int ld = kd + 1;
    for (int j = 0; j < n; j++) {
        const double *w = B + (size_t)j * ld;
        double y = b[j];
        if (j >= kd)
#pragma GCC unroll 8
            for (int t = 0; t < kd; t++)
                y -= w[t] * x[j - kd + t];
        else
            for (int k = 0; k < j; k++)
                y -= w[kd - j + k] * x[k];
        x[j] = y;
    }
    for (int j = 0; j < n; j++)
        x[j] *= dinv[j];
    /* x_j -= sum_{i > j} U(j, i) x_i, U(j, i) in column i at kd + j - i */
    for (int j = n - 1; j >= 0; j--) {
        double z = x[j];
        if (j + kd < n)
#pragma GCC unroll 8
            for (int t = 1; t <= kd; t++)
                z -= B[(size_t)(j + t) * ld + kd - t] * x[j + t];
        else
            for (int i = j + 1; i < n; i++)
                z -= B[(size_t)i * ld + kd + j - i] * x[i];
        x[j] = z;
    }
}

static void band_solve(const bc_rod *r, const double *b, double *x)
{
    int n = (int)r->A->ncol, kd = r->kd;
    switch (kd) {
    case 8:
        ldl_band_solve(r->band, r->band_dinv, n, 8, b, x);
        break;
    case 4:
        ldl_band_solve(r->band, r->band_dinv, n, 4, b, x);
        break;
    default:
        ldl_band_solve(r->band, r->band_dinv, n, kd, b, x);
    }
}

void rod_factor_solve(bc_rod *r, const double *b, double *x)
{
    if (r->use_band)
        band_solve(r, b, x);
    else
        rod_sparse_solve(r, b, x);
}

/* Solve with whichever factor holds: into *x (allocated on first use). */
static int lsolve(bc_rod *r, cholmod_dense *b, cholmod_dense **x)
{
    if (!*x && !(*x = cholmod_zeros(b->nrow, 1, CHOLMOD_REAL, &r->cm)))
        return 0;
    if (r->use_band)
        band_solve(r, b->x, (*x)->x);
    else
        rod_sparse_solve(r, b->x, (*x)->x);
    return 1;
}

static int factor(bc_rod *r)
{
    if (r->use_band)
        return band_factor(r);
    int s;
    if (!r->analysed) {
        if ((s = rod_sparse_analyse(r)))
            return s;
        r->analysed = 1;
    }
    return rod_sparse_factor(r);
}

/* y = H^{-1} v, raw-indexed (held entries of y set to 0). */
static int solve(bc_rod *r, const double *v, double *y)
{
    double *bx = r->rhs->x;
    for (int I = 0; I < r->ndof; I++)
        if (r->eq[I] >= 0)
            bx[r->eq[I]] = v[I];
    if (!lsolve(r, r->rhs, &r->sol))
        return bc_error(BC_ERR_NOMEM, "rod: out of memory for a solve's vector");
    /* Iterative refinement (two passes): L D L^T without pivoting on an indefinite Hessian
     * (between folds, and with AMD's order once contacts couple distant nodes) can lose
     * digits; the residual of the solve, computed with A itself, restores them. */
    double *sx = r->sol->x, *rx = r->rhs->x;
    size_t n = r->sol->nrow;
    /* (a positive definite Hessian needs none, in either order: L D L^T is backward stable
     * there) */
    int passes = r->negative == 0 ? 0 : 2;
    for (int pass = 0; pass < passes; pass++) {
        for (int I = 0; I < r->ndof; I++)
            if (r->eq[I] >= 0)
                rx[r->eq[I]] = v[I];
        /* rhs = v - A x, A symmetric with its upper triangle stored (CSC) */
        const int *Ap = r->A->p, *Ai = r->A->i;
        const double *Ax = r->A->x;
        for (size_t j = 0; j < n; j++)
            for (int q = Ap[j]; q < Ap[j + 1]; q++) {
                size_t i = (size_t)Ai[q];
                rx[i] -= Ax[q] * sx[j];
                if (i != j)
                    rx[j] -= Ax[q] * sx[i];
            }
        double rn = 0, vn = 0;
        for (size_t i = 0; i < n; i++)
            rn = fmax(rn, fabs(rx[i]));
        for (int I = 0; I < r->ndof; I++)
            if (r->eq[I] >= 0)
                vn = fmax(vn, fabs(v[I]));
        if (!(rn > 1e-14 * vn))
            break;
        if (!r->corr)
            r->corr = cholmod_zeros(n, 1, CHOLMOD_REAL, &r->cm);
        if (!r->corr || !lsolve(r, r->rhs, &r->corr))
            return bc_error(BC_ERR_NOMEM, "rod: the refinement solve failed");
        const double *cx = r->corr->x;
        for (size_t i = 0; i < n; i++)
            sx[i] += cx[i];
    }
    for (int I = 0; I < r->ndof; I++)
        y[I] = r->eq[I] >= 0 ? sx[r->eq[I]] : 0.0;
    return BC_OK;
}

static double inner(const bc_rod *r, const double *u, double up, const double *v, double vp,
                    double ps)
{
    double s = 0;
    for (int I = 0; I < r->ndof; I++)
        if (r->eq[I] >= 0)
            s += r->wt[I] * u[I] * v[I];
    return s / (r->neq > 0 ? r->neq : 1) + up * vp / (ps * ps);
}

/* dg/dp: analytic (the natural strains' derivatives, the loads, the coupling of the
 * Hessian to held values that move with p), by central differences only for the load
 * factor of a clamped end, whose frame is interpolated on SO(3). A difference quotient of
 * the whole gradient would carry its round-off, EA eps_mach |x| / h, divided by the
 * increment: with a stiff EA that swamps the tangent. */
/* Set up the analytic dg/dp for the next assembly (gpar_mode, and the rates at which held
 * end coordinates move with p); returns 1 if the assembly must include the Hessian for it
 * (the coupling to moving held values), 0 if not, -1 if the parameter is the load factor
 * of a clamped end (central differences, grad_param). */
static int gpar_begin(bc_rod *r, int param)
{
    if (param == BC_ROD_PARAM_LOAD && r->def.end == BC_ROD_CLAMPED)
        return -1;
    int n = r->n, need_h = 0;
    for (int i = 0; i < 3; i++) {
        double rate = 0;
        if (r->fix_end[i] && param == BC_ROD_PARAM_END_POSITION)
            rate = r->pdir[i];
        if (r->fix_end[i] && param == BC_ROD_PARAM_LOAD && !r->loaded)
            rate = r->hold[i] + r->disp * r->pdir[i] - r->xe0[i];
        r->hrate[6 * n + i] = rate;
        need_h |= rate != 0;
    }
    r->gpar_mode = param;
    r->gpar_hold = need_h;
    return need_h;
}

static void gpar_end(bc_rod *r)
{
    r->gpar_mode = -1;
    r->gpar_hold = 0;
    for (int i = 0; i < 3; i++)
        r->hrate[6 * r->n + i] = 0;
}

static void grad_param(bc_rod *r, int param, double *gpar)
{
    int need_h = gpar_begin(r, param);
    if (need_h < 0) {
        double p = rod_param_get(r, param), e = 1e-6;
        rod_param_set(r, param, p + e);
        rod_assemble(r, gpar, 0, NULL);
        rod_param_set(r, param, p - e);
        rod_assemble(r, r->gm, 0, NULL);
        rod_param_set(r, param, p);
        for (int I = 0; I < r->ndof; I++)
            gpar[I] = (gpar[I] - r->gm[I]) / (2.0 * e);
        return;
    }
    rod_assemble(r, r->gm, need_h, NULL);
    gpar_end(r);
    memcpy(gpar, r->gpar, sizeof(double) * (size_t)r->ndof);
}

/* ---------------------------------------------------------------- Newton */

/* Iterations a continuation step's corrector may take (def.max_iterations for solves). */
#define STEP_ITERATIONS 10

typedef struct corrector {
    int arclength;   /* 0: at fixed p */
    const double *t; /* tangent (raw) of the constraint */
    double tp;       /* its p component */
    double p_pred;   /* the predictor's p */
    double radius;   /* arclength: largest correction (the metric below), 0: none */
    int max_it;      /* iterations before giving up, 0: def.max_iterations */
} corrector;

/* The largest node motion of one iteration or predictor: L/2 (L/5 capped the first four
 * iterations of the cantilever under its own weight, whose first Newton step moves the tip
 * by w L^4 / (8 B), and cost it an iteration; the rotations' 0.5 rad is what keeps Newton
 * on course, 1 rad loses the hanging muscle); with self-contact and
 * distant parts within the margin of the search (candidates), (a + h) / 2, so that two
 * nodes close by less than that margin (a + h) between two searches and none crosses a
 * tube (2a) in one step. Without candidates the parts are 3a + h apart or more and the
 * steps go free, a step that took two parts through each other found afterwards
 * (rod_contact_crossed) and shortened. */
static double contact_motion_cap(const bc_rod *r)
{
    return r->def.self_contact && r->npairs > 0 ? 0.5 * (r->a_min + r->h) : 0.5 * r->def.length;
}

/* Largest step fraction that keeps rotations under 0.5 rad and displacements under the
 * motion cap above. */
static double step_cap(const bc_rod *r, const double *d)
{
    double m = 1.0;
    for (int I = 0; I < r->ndof; I++) {
        if (r->eq[I] < 0)
            continue;
        double lim = (I % 6) < 3 ? contact_motion_cap(r) : 0.5;
        double a = fabs(d[I]);
        if (a * m > lim)
            m = lim / a;
    }
    return m;
}

static int contact_search(bc_rod *r);

/* Newton to equilibrium from the current state. On return the Hessian of the final state
 * is factored (r->negative its inertia) when converged. */
static int correct(bc_rod *r, int param, const corrector *c, int *iterations)
{
    const bc_rod_def *d = &r->def;
    double ps = rod_param_scale(r, param);
    double *g = r->g, *a = r->a, *b = r->b, *gpar = r->gp, *acc = r->acc;
    /* nothing moved since the last converged solve: its factor and inertia stand */
    if (!c->arclength && r->fresh)
        return BC_OK;
    memset(acc, 0, sizeof(double) * (size_t)r->ndof);
    r->gpar_param = -1;
    int it = 0;
    double res = INFINITY;
    int s;
    int factored = 0; /* the factor holds the Hessian of the previous iterate */
    double hist[4] = {INFINITY, INFINITY, INFINITY, INFINITY}; /* the last residuals */
    double last_inc = INFINITY; /* largest scaled increment of the last iteration */
    int pattern_retries = 0;
    r->pattern_misses = 0;
    double prev_res = INFINITY;
    for (;;) {
        /* Near convergence try the gradient alone: if it passes, the previous iterate's
         * factor (a step of about the residual away) serves for the inertia and tangent. */
        int hess = !(factored && prev_res < 1e-3);
        /* dg/dp comes with the same assembly: an arclength corrector's for its bordering,
         * and, where it needs no Hessian, anyone's for the tangent at the converged state */
        int need_h = gpar_begin(r, param);
        if (need_h > 0 && !c->arclength) {
            gpar_end(r);
            need_h = -1;
        }
        rod_assemble(r, g, hess, NULL);
        int gpar_ok = need_h >= 0 && (hess || !need_h);
        if (need_h >= 0)
            gpar_end(r);
        res = rod_residual(r, g);
        double N = 0;
        if (c->arclength) {
            double cn = 0;
            for (int I = 0; I < r->ndof; I++)
                if (r->eq[I] >= 0)
                    cn += r->wt[I] * c->t[I] * acc[I];
            N = cn / (r->neq > 0 ? r->neq : 1) +
                c->tp * (rod_param_get(r, param) - c->p_pred) / (ps * ps);
        }
        /* Converged when the residual meets the tolerance; when round-off keeps it above
         * (tol_floor: stiff segments, many nodes), when it is at that floor and the last
         * increment was negligible. */
        double tol = d->tolerance;
        /* at the floor: the increments negligible, or the residual no longer falling */
        int at_floor =
            res <= r->tol_floor &&
            (last_inc < 1e-10 || (last_inc < 1e-7 && it > 1 && res > 0.5 * hist[(it + 3) % 4]));
        if ((res <= tol || at_floor) && fabs(N) <= 1e-10) {
            /* a contact term that fell outside the pattern (it touched between two
             * searches) leaves the Hessian short of it: take it in and converge again,
             * so that the inertia is that of the whole Hessian */
            if (hess && r->pattern_misses > 0 && pattern_retries < 2) {
                pattern_retries++;
                r->pattern_misses = 0;
                if ((s = contact_search(r)) < 0 || (s = rod_build_pattern(r)))
                    return s;
                factored = 0;
                continue;
            }
            if (hess && (s = factor(r)))
                return s;
            r->gpar_param = gpar_ok ? param : -1; /* r->gpar is dg/dp here */
            break;
        }
        if (!hess) {
            if (need_h >= 0)
                gpar_begin(r, param);
            rod_assemble(r, g, 1, NULL);
            if (need_h >= 0) {
                gpar_end(r);
                gpar_ok = 1;
            }
            hess = 1;
        }
        /* a step's corrector past c->max_it goes on only while it still converges fast (the
         * residual down 10x over three iterations) */
        int stalled = c->max_it > 0 && it >= c->max_it && !(res < 0.1 * hist[(it + 1) % 4]);
        /* from a good predictor Newton converges at once or not at all: a step's corrector
         * whose residual has not halved over two iterations is heading nowhere (unless it is
         * already near the tolerance, where round-off, not the model, sets the rate) */
        if (c->max_it > 0 && it >= 2 && !(res < 0.5 * hist[(it + 2) % 4]) &&
            res > 1e3 * fmax(tol, r->tol_floor))
            stalled = 1;
        hist[it % 4] = res;
        if (it >= d->max_iterations || !isfinite(res) || stalled) {
            r->residual = res;
            *iterations += it;
            return bc_error(BC_ERR_NO_CONVERGENCE,
                            "rod: Newton did not converge in %d iterations (residual %.3g, "
                            "tolerance %.3g)",
                            it, res, d->tolerance);
        }
        if ((s = factor(r)))
            return s;
        factored = 1;
        prev_res = res;
        for (int I = 0; I < r->ndof; I++)
            g[I] = -g[I];
        if ((s = solve(r, g, a)))
            return s;
        double dp = 0;
        if (c->arclength) {
            if (gpar_ok)
                for (int I = 0; I < r->ndof; I++)
                    gpar[I] = -r->gpar[I];
            else {
                grad_param(r, param, gpar);
                for (int I = 0; I < r->ndof; I++)
                    gpar[I] = -gpar[I];
            }
            if ((s = solve(r, gpar, b)))
                return s;
            double ca = 0, cb = 0;
            for (int I = 0; I < r->ndof; I++)
                if (r->eq[I] >= 0) {
                    ca += r->wt[I] * c->t[I] * a[I];
                    cb += r->wt[I] * c->t[I] * b[I];
                }
            double nn = r->neq > 0 ? r->neq : 1;
            double den = cb / nn + c->tp / (ps * ps);
            if (den == 0 || !isfinite(den))
                return bc_error(BC_ERR_SINGULAR, "rod: the arclength system is singular");
            dp = -(N + ca / nn) / den;
            for (int I = 0; I < r->ndof; I++)
                a[I] += dp * b[I];
        }
        /* backtracking on the scaled residual's 2-norm, from the capped step */
        /* an increment at the level of round-off: converged to the floor */
        double amax = 0;
        for (int I = 0; I < r->ndof; I++)
            if (r->eq[I] >= 0)
                amax = fmax(amax, fabs(a[I]) * ((I % 6) < 3 ? 1.0 / r->def.length : 1.0));
        if (amax < 1e-11 && res <= fmax(100 * tol, r->tol_floor) && fabs(N) <= 1e-8)
            break;
        last_inc = amax;
        double cap = step_cap(r, a);
        if (c->arclength && c->radius > 0) {
            /* a corrector that wants to move much farther than the step came is heading
             * for another branch (near a fold, where the Hessian is nearly singular):
             * keep it within a trust radius of the step's length */
            double an = sqrt(inner(r, a, dp, a, dp, ps));
            if (an * cap > c->radius)
                cap = c->radius / an;
        }
        double p0 = rod_param_get(r, param);
        rod_step(r, a, cap);
        if (dp != 0)
            rod_param_set(r, param, p0 + cap * dp);
        else
            rod_apply_held(r);
        for (int I = 0; I < r->ndof; I++)
            acc[I] += cap * a[I];
        it++;
    }
    r->residual = res;
    *iterations += it;
    r->fresh = 1;
    return BC_OK;
}

/* The unit tangent at the current (converged, factored) state into r->tan, r->tan_p,
 * oriented so that <t, ref> > 0 (ref NULL: so that t_p has the sign of dir). */
static int tangent(bc_rod *r, int param, const double *ref, double ref_p, double dir)
{
    double ps = rod_param_scale(r, param);
    /* dg/dp from the corrector's last assembly when it was taken at this state */
    if (r->fresh && r->gpar_param == param)
        memcpy(r->gp, r->gpar, sizeof(double) * (size_t)r->ndof);
    else
        grad_param(r, param, r->gp);
    for (int I = 0; I < r->ndof; I++)
        r->gp[I] = -r->gp[I];
    int s = solve(r, r->gp, r->tan);
    if (s)
        return s;
    double tp = 1.0;
    double nrm = sqrt(inner(r, r->tan, tp, r->tan, tp, ps));
    for (int I = 0; I < r->ndof; I++)
        r->tan[I] /= nrm;
    tp /= nrm;
    double sg = ref ? inner(r, r->tan, tp, ref, ref_p, ps) : tp * dir;
    if (sg < 0) {
        for (int I = 0; I < r->ndof; I++)
            r->tan[I] = -r->tan[I];
        tp = -tp;
    }
    r->tan_p = tp;
    return BC_OK;
}

/* ---------------------------------------------------------------- points */

void rod_fill_point(bc_rod *r, bc_rod_point *p)
{
    const bc_rod_def *d = &r->def;
    int n = r->n;
    memset(p, 0, sizeof *p);
    double strain = 0;
    double *g = r->gm;
    p->potential = rod_assemble(r, g, 0, &strain);
    p->energy = strain;
    p->param = rod_param_get(r, r->param);
    p->kappa_n = r->kappa_n;
    /* the frame at s = L: half a segment past the last midpoint at the natural strain (the
     * moment vanishes at a free or pinned end), or a clamped end's frame */
    double Rt[9];
    rod_end_frame_at_tip(r, Rt);
    for (int i = 0; i < 3; i++) {
        p->tip[i] = r->x[3 * n + i];
        p->tip_tangent[i] = Rt[3 * i + 2];
    }
    /* the angle turned: summed in the plane, or between the end tangents in 3D */
    if (d->planar) {
        double tot = 0, prev[3] = {r->Rc[2], r->Rc[5], r->Rc[8]};
        for (int j = 0; j < n; j++) {
            const double *Rj = r->R + 9 * j;
            double t[3] = {Rj[2], Rj[5], Rj[8]};
            double cz = prev[0] * t[1] - prev[1] * t[0];
            double cd = prev[0] * t[0] + prev[1] * t[1];
            tot += atan2(cz, cd);
            memcpy(prev, t, sizeof prev);
        }
        tot += atan2(prev[0] * p->tip_tangent[1] - prev[1] * p->tip_tangent[0],
                     prev[0] * p->tip_tangent[0] + prev[1] * p->tip_tangent[1]);
        /* positive towards the start's normal d1 */
        double t0[3] = {r->Rc[2], r->Rc[5], r->Rc[8]}, n0[3] = {r->Rc[0], r->Rc[3], r->Rc[6]};
        double z = t0[0] * n0[1] - t0[1] * n0[0];
        p->tip_angle = z >= 0 ? tot : -tot;
    } else {
        double t0[3] = {r->Rc[2], r->Rc[5], r->Rc[8]}, cr[3];
        bc_cross3(t0, p->tip_tangent, cr);
        double c =
            t0[0] * p->tip_tangent[0] + t0[1] * p->tip_tangent[1] + t0[2] * p->tip_tangent[2];
        p->tip_angle = atan2(sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]), c);
    }
    /* Supports: the gradient of the potential at a held DOF is what the support exerts
     * (positions: forces; frames: moments). The start's reaction sums nodes 0 (and 1 for
     * the element clamp); held coordinates of the end give end_reaction; the planar mode's
     * held out-of-plane DOFs count as supports too, so that the balances below check the
     * translation and rotation invariance of the discrete energy independently of Newton's
     * residual. */
    double t = r->loaded ? 1.0 : r->load;
    double fsum[3] = {0, 0, 0}, msum[3] = {0, 0, 0};
    double o[3] = {d->origin[0], d->origin[1], d->origin[2]};
    double wsum = 0, fext_sum = 0, surface_scale = 0;
    int start_nodes = d->start == BC_ROD_CLAMPED && d->clamp == BC_ROD_CLAMP_ELEMENT ? 2 : 1;
    for (int j = 0; j <= n; j++) {
        double f[3] = {0, 0, 0};
        double wj = t * rod_node_weight(r, j);
        wsum += fabs(wj);
        for (int i = 0; i < 3; i++) {
            f[i] = wj * d->gravity[i];
            if (r->eq[6 * j + i] < 0) {
                f[i] += g[6 * j + i];
                if (j < start_nodes && d->start != BC_ROD_FREE)
                    p->reaction[i] += g[6 * j + i];
                if (j == n && r->fix_end[i])
                    p->end_reaction[i] = g[6 * j + i];
            }
        }
        if (j == n)
            for (int i = 0; i < 3; i++)
                f[i] += t * d->end_force[i] + r->force_add * r->pdir[i];
        if (r->fext) {
            for (int i = 0; i < 3; i++)
                f[i] += t * r->fext[3 * j + i];
            fext_sum += t * bc_norm3(r->fext + 3 * j);
        }
        int held_node = r->eq[6 * j] < 0 && r->eq[6 * j + 1] < 0 && r->eq[6 * j + 2] < 0;
        if (d->plane_contact && !held_node) {
            const double *pn = d->plane_normal, *pp = d->plane_point, *xj = r->x + 3 * j;
            double gap = pn[0] * (xj[0] - pp[0]) + pn[1] * (xj[1] - pp[1]) +
                         pn[2] * (xj[2] - pp[2]) - rod_radius(r, j);
            double fn = rod_plane_force(r, gap);
            if (fn > 0) {
                p->plane_force += fn;
                p->plane_contacts += gap < 0;
                for (int i = 0; i < 3; i++)
                    f[i] += fn * pn[i];
            }
        }
        if ((d->obstacles > 0 || r->fric_lambda) && !held_node) {
            double fs[3];
            rod_surface_forces(r, j, fs, &surface_scale);
            for (int i = 0; i < 3; i++)
                f[i] += fs[i];
        }
        /* the depth below the start along the weight's direction, the lowest node's */
        double dep = (r->x[3 * j] - o[0]) * d->gravity[0] + (r->x[3 * j + 1] - o[1]) * d->gravity[1] +
                     (r->x[3 * j + 2] - o[2]) * d->gravity[2];
        p->depth = fmax(p->depth, dep);
        double arm[3] = {r->x[3 * j] - o[0], r->x[3 * j + 1] - o[1], r->x[3 * j + 2] - o[2]}, m[3];
        bc_cross3(arm, f, m);
        for (int i = 0; i < 3; i++) {
            fsum[i] += f[i];
            msum[i] += m[i];
        }
    }
    /* moments: the end moment, held frame DOFs, the clamps' half-cell terms */
    for (int i = 0; i < 3; i++)
        msum[i] += t * d->end_moment[i];
    for (int j = 0; j < n; j++) {
        const double *Rj = r->R + 9 * j;
        for (int a = 0; a < 3; a++) {
            int I = 6 * j + 3 + a;
            if (r->eq[I] >= 0)
                continue;
            for (int i = 0; i < 3; i++)
                msum[i] += Rj[3 * i + a] * g[I];
        }
    }
    double ms[3], me[3];
    rod_support_moments(r, ms, me);
    for (int i = 0; i < 3; i++)
        msum[i] += ms[i] + me[i];
    double scale = wsum +
                   sqrt(d->end_force[0] * d->end_force[0] + d->end_force[1] * d->end_force[1] +
                        d->end_force[2] * d->end_force[2]) +
                   fext_sum + fabs(r->force_add) + r->B1 / (d->length * d->length) +
                   fabs(p->plane_force) + surface_scale;
    p->force_balance = sqrt(fsum[0] * fsum[0] + fsum[1] * fsum[1] + fsum[2] * fsum[2]) / scale;
    p->moment_balance =
        sqrt(msum[0] * msum[0] + msum[1] * msum[1] + msum[2] * msum[2]) / (scale * d->length);
    p->self_contacts = r->active_contacts; /* of the assembly above */
    p->residual = r->residual;
    p->negative_modes = r->negative;
    p->stable = r->negative == 0;
    p->converged = 1;
}

int bc_rod_current(const bc_rod *r, bc_rod_point *p)
{
    if (!r || !p)
        return bc_error(BC_ERR_INVALID, "rod current: NULL argument");
    rod_fill_point((bc_rod *)r, p);
    return BC_OK;
}

/* ---------------------------------------------------------------- contacts */

/* The candidate pairs' storage, grown (doubled) when a search finds more pairs than it
 * holds. rod.c sizes it for coils the segments resolve (h below the tube's radius a: about
 * 20 a / h a node); a coarse rod (h several times a) coiled tightly packs more nodes within
 * a candidate's reach 3a + h: at most those of tubes packed hexagonally (length 1 / (2
 * sqrt(3) a^2) per volume), (4 pi / 3) (4a + h)^3 / (2 sqrt(3) a^2 h) in the ball whose
 * tubes reach within 3a + h, that many pairs a node (twice the pairs counted once, a
 * margin). Beyond that bound (or all pairs, or 4e6) the parts interpenetrate: the rod
 * has collapsed onto itself, and the search's error stands. Returns 1 grown, 0 at the
 * bound, BC_ERR_NOMEM. */
static int grow_pairs(bc_rod *r)
{
    double a = r->a_min > 0 ? r->a_min : r->def.tube_radius, h = r->h, n1 = r->n + 1;
    double packed = ceil(4.0 * BC_PI / 3.0 * pow(4 * a + h, 3) / (2 * sqrt(3.0) * a * a * h));
    double bound = fmin(fmin(n1 * fmax(16.0, packed), 0.5 * n1 * (n1 + 1) + 16), 4e6);
    if (!(r->cap_pairs < bound))
        return 0;
    int cap = (int)fmin(bound, 2.0 * r->cap_pairs);
    rod_pair *pairs = bc_malloc(sizeof *pairs * (size_t)cap),
             *list = bc_malloc(sizeof *list * (size_t)cap),
             *blocks = bc_malloc(sizeof *blocks * 4 * (size_t)cap);
    int *near = bc_malloc(sizeof *near * (size_t)cap);
    if (!pairs || !list || !blocks || !near) {
        bc_free(pairs);
        bc_free(list);
        bc_free(blocks);
        bc_free(near);
        return bc_error(BC_ERR_NOMEM, "rod: out of memory for %d contact candidates", cap);
    }
    memcpy(pairs, r->pairs, sizeof *pairs * (size_t)r->npairs);
    memcpy(near, r->pair_near, sizeof *near * (size_t)r->npairs);
    memcpy(list, r->pattern_list, sizeof *list * (size_t)r->pattern_pairs);
    memcpy(blocks, r->blocks, sizeof *blocks * (size_t)r->nblocks);
    bc_free(r->pairs);
    bc_free(r->pair_near);
    bc_free(r->pattern_list);
    bc_free(r->blocks);
    r->pairs = pairs;
    r->pair_near = near;
    r->pattern_list = list;
    r->blocks = blocks;
    r->cap_pairs = cap;
    r->search_valid = 0;
    return 1;
}

/* The contact search (rod_contact_search: 1 the pattern needs rebuilding, 0 not, < 0 an
 * error), its storage grown while the candidates overflow it (its one failure). */
static int contact_search(bc_rod *r)
{
    for (;;) {
        int ch = rod_contact_search(r);
        if (ch != BC_ERR_NO_CONVERGENCE)
            return ch;
        int g = grow_pairs(r);
        if (g <= 0)
            return g < 0 ? g : ch;
        bc_clear_error();
    }
}

/* ---------------------------------------------------------------- continuation */

/* Contacts of the current state; a new pattern if they changed (outside Newton). */
static int update_contacts(bc_rod *r)
{
    if (!r->def.self_contact)
        return BC_OK;
    int ch = contact_search(r);
    if (ch < 0)
        return ch;
    if (ch)
        return rod_build_pattern(r);
    return BC_OK;
}

/* Would the current state's contacts need pairs the pattern lacks (actual overlap)? */
static int contacts_missing(bc_rod *r)
{
    if (!r->def.self_contact)
        return 0;
    int ch = contact_search(r);
    if (ch <= 0)
        return 0;
    /* any pair in actual contact that is not in the pattern? (both lists sorted by (k, i)) */
    double a2 = 2.0 * r->a_max;
    int miss = 0, z = 0;
    for (int q = 0; q < r->npairs && !miss; q++) {
        const rod_pair *pq = &r->pairs[q];
        while (z < r->pattern_pairs &&
               (r->pattern_list[z].k < pq->k ||
                (r->pattern_list[z].k == pq->k && r->pattern_list[z].i < pq->i)))
            z++;
        if (z < r->pattern_pairs && r->pattern_list[z].k == pq->k && r->pattern_list[z].i == pq->i)
            continue;
        const double *xi = r->x + 3 * pq->i, *xk = r->x + 3 * pq->k;
        double d2 = (xi[0] - xk[0]) * (xi[0] - xk[0]) + (xi[1] - xk[1]) * (xi[1] - xk[1]) +
                    (xi[2] - xk[2]) * (xi[2] - xk[2]);
        miss = d2 < a2 * a2;
    }
    return miss;
}

/* Did distant parts pass through each other since x0 (only when steps go free)? */
static int contacts_crossed(bc_rod *r, const double *x0)
{
    return r->def.self_contact && rod_contact_crossed(r, x0);
}

/* From the step start (r->xs, r->Rs, p_a, tangent r->tan_prev / tp_a), a step of length
 * sigma: predictor and corrector. The state is left there. */
static int take_step(bc_rod *r, int param, double p_a, double tp_a, double sigma, int *its)
{
    rod_restore(r, r->xs, r->Rs);
    rod_param_set(r, param, p_a);
    rod_step(r, r->tan_prev, sigma);
    double p_pred = p_a + sigma * tp_a;
    rod_param_set(r, param, p_pred);
    /* a continuation step's corrector converges in a few iterations from a good predictor
     * or not at all: give up early and shorten the step */
    corrector c = {1, r->tan_prev, tp_a, p_pred, sigma, sigma > 1e-4 ? STEP_ITERATIONS : 0};
    return correct(r, param, &c, its);
}

/* Back at the step's start (saved in r->xs, r->Rs, its tangent in r->tan_prev). */
static void back_to_start(bc_rod *r, int param, double p_a, double tp_a)
{
    rod_restore(r, r->xs, r->Rs);
    rod_param_set(r, param, p_a);
    memcpy(r->tan, r->tan_prev, sizeof(double) * (size_t)r->ndof);
    r->tan_p = tp_a;
}

typedef struct trace_out {
    bc_rod_point *out;
    int max_out, count;
} trace_out;

static void record(bc_rod *r, trace_out *to, int fold)
{
    if (!to || to->count >= to->max_out)
        return;
    rod_fill_point(r, &to->out[to->count]);
    to->out[to->count].fold = fold;
    if (r->observer)
        r->observer(r, &to->out[to->count], r->observer_ctx);
    to->count++;
}

/* Locate on the current step, sigma in (lo, hi), where f = 0: kind 0 the tangent's p
 * component (a fold), kind 1 p - v. f_lo, f_hi of opposite signs. Leaves the state there
 * (for kind 1 at exactly p = v). */
static int locate(bc_rod *r, int param, double p_a, double tp_a, double lo, double hi, double f_lo,
                  double f_hi, int kind, double v, int *its, double *sigma)
{
    double ps = rod_param_scale(r, param);
    int side = 0, s = BC_OK;
    double sg = 0.5 * (lo + hi);
    for (int k = 0; k < 60; k++) {
        sg = lo - f_lo * (hi - lo) / (f_hi - f_lo);
        if (!(sg > lo && sg < hi))
            sg = 0.5 * (lo + hi);
        if ((s = take_step(r, param, p_a, tp_a, sg, its)))
            return s;
        double f;
        if (kind == 0) {
            if ((s = tangent(r, param, r->tan_prev, tp_a, 1.0)))
                return s;
            f = r->tan_p;
        } else {
            f = (rod_param_get(r, param) - v) / ps;
        }
        /* a fold's p is quadratic in the step about it: |t_p| / p_s < 1e-5 places p to about
         * 1e-10 p_s */
        if ((kind == 0 && fabs(f) < 1e-5) || (kind == 1 && fabs(f) < 1e-9) ||
            hi - lo < 1e-9 * (hi + lo))
            break;
        if ((f < 0) == (f_lo < 0)) {
            lo = sg;
            f_lo = f;
            if (side == -1)
                f_hi *= 0.5;
            side = -1;
        } else {
            hi = sg;
            f_hi = f;
            if (side == 1)
                f_lo *= 0.5;
            side = 1;
        }
    }
    if (sigma)
        *sigma = sg;
    if (kind == 1) {
        /* finish at exactly p = v */
        rod_param_set(r, param, v);
        corrector c = {0, NULL, 0, 0, 0, 0};
        s = correct(r, param, &c, its);
    }
    return s;
}

/* Values crossed on the piece from p0 (excluded) to p1 (included), recorded in order.
 * Returns 1 if the last value was among them (the state is then there). */
static int record_crossings(bc_rod *r, int param, double p_a, double tp_a, double s0, double s1,
                            double p0, double p1, const double *values, int nv, trace_out *to,
                            int *its, int *status)
{
    /* crossing values between p0 and p1 in the order met */
    int dir = p1 > p0 ? 1 : -1;
    int last_hit = 0;
    /* the values are monotone: walk them in the direction of motion */
    int inc = (nv > 1 && values[nv - 1] < values[0]) ? -1 : 1;
    int start = (dir * inc > 0) ? 0 : nv - 1, step = (dir * inc > 0) ? 1 : -1;
    for (int q = start; q >= 0 && q < nv; q += step) {
        double v = values[q];
        int in = dir > 0 ? (v > p0 && v <= p1) : (v < p0 && v >= p1);
        if (!in)
            continue;
        double ps = rod_param_scale(r, param);
        int s = locate(r, param, p_a, tp_a, s0, s1, (p0 - v) / ps, (p1 - v) / ps, 1, v, its, NULL);
        if (s) {
            *status = s;
            return -1;
        }
        record(r, to, 0);
        if (q == nv - 1) {
            last_hit = 1;
            break;
        }
    }
    return last_hit;
}

/* Steps at most along a branch past a fold, looking for its next stable part. */
#define OVER_STEPS 3000

/* The step (scaled arclength) within which the loss of stability of a branch is located
 * when the loading stops there (bc_rod_def.stop_at_instability). */
#define LOSS_STEP 1e-3

/* Natural-parameter steps while |t_p| / p_s exceeds this (the tangent's share in p). */
#define NATURAL_SHARE 0.3

/* stop_at_fold: return BC_LIMIT_POINT with the state at the first fold (recorded); 2: also
 * where the branch loses its stability without a fold, the state the last stable one; 3:
 * from a fold (r->tan_fold), on through folds to the first stable state past it. */
int rod_user_load(bc_rod *r, double p)
{
    if (!r->def.load)
        return BC_OK;
    int nodes = r->n + 1;
    size_t cnt = 3 * (size_t)nodes;
    memset(r->fcb, 0, sizeof(double) * cnt);
    int rc = r->def.load(p, nodes, r->x, r->fcb, r->def.load_context);
    if (rc)
        return bc_error(BC_CANCELLED, "rod: the load callback returned %d at %g: stopped", rc, p);
    for (size_t q = 0; q < cnt; q++) {
        double v = r->fcb[q];
        if (!isfinite(v) || fabs(v) > 1e9)
            return bc_error(BC_ERR_INVALID,
                            "load callback at %g: force[%zu] = %g N (node %zu): must be finite, "
                            "within -1e9..1e9 N",
                            p, q, v, q / 3);
        if (r->def.planar && q % 3 == 2 && v != 0)
            return bc_error(BC_ERR_INVALID,
                            "load callback at %g: force[%zu] = %g N (z of node %zu): must be 0 "
                            "in planar mode",
                            p, q, v, q / 3);
    }
    for (size_t q = 0; q < cnt; q++)
        r->fext[q] = (r->nf ? r->nf[q] : 0.0) + r->fcb[q];
    r->fresh = 0; /* the state is no longer an equilibrium of these loads */
    r->gpar_param = -1;
    return BC_OK;
}

static int minimize(bc_rod *r, int param, int *its);

/* Where a trace's continuation stalls on a stable part of the branch (its step below
 * step_min, every predictor's corrector failing), the rod descends its potential at p_t, a
 * little ahead (as a sweep does past a fold), from the step's start (r->xs, r->Rs, its
 * tangent r->tan_prev / tp_a). Kept when it lands on a stable state of the same branch: its
 * tangent within 25 degrees of the start's, moving the same way in p; else the state is
 * back at the start, and the stall stands. Nodes at the onset of a contact, within a few
 * of the plane's softplus widths (1e-10 L), keep Newton crawling from any predictor where
 * the blocked cantilever's force is small (kappa_n L below about 1e-3, the rod straight on
 * the plate): the descent's line search gets through. */
static int stalled_descent(bc_rod *r, int param, double p_a, double tp_a, double p_t, int *its)
{
    double ps = rod_param_scale(r, param);
    corrector fixed = {0, NULL, 0, 0, 0, 0};
    rod_restore(r, r->xs, r->Rs);
    rod_param_set(r, param, p_t);
    int s = rod_user_load(r, p_t);
    if (!s && !(s = update_contacts(r)) && !(s = minimize(r, param, its)) &&
        !(s = update_contacts(r)) && !(s = correct(r, param, &fixed, its)) && r->negative == 0 &&
        !(s = tangent(r, param, r->tan_prev, tp_a, 1.0)) &&
        inner(r, r->tan, r->tan_p, r->tan_prev, tp_a, ps) >= 0.9 && r->tan_p * tp_a > 0)
        return BC_OK;
    if (s == BC_ERR_NOMEM)
        return s;
    bc_clear_error();
    back_to_start(r, param, p_a, tp_a);
    if (r->def.load && (s = rod_user_load(r, p_a)))
        return s;
    if ((s = update_contacts(r)))
        return s;
    return BC_ERR_NO_CONVERGENCE;
}

/* The stalled trace's descent (stalled_descent) to p_a + 0.05 p_s + 2% of |p_a| along the
 * tangent (jump_ahead's reach), or to the first value within it: 1 landed (recorded if at a
 * value), 2 landed at the last value, 0 not, < 0 an error. */
static int descend_ahead(bc_rod *r, int param, double p_a, double tp_a, const double *values,
                         int nv, trace_out *to, int *its)
{
    double ps = rod_param_scale(r, param), sdir = tp_a > 0 ? 1.0 : -1.0;
    double p_t = p_a + sdir * (0.05 * ps + 0.02 * fabs(p_a));
    int at_value = -1;
    for (int q = 0; q < nv; q++) {
        double dv = (values[q] - p_a) * sdir;
        if (dv > 1e-12 * ps && dv <= (p_t - p_a) * sdir) {
            p_t = values[q];
            at_value = q;
        }
    }
    int s = stalled_descent(r, param, p_a, tp_a, p_t, its);
    if (s == BC_ERR_NO_CONVERGENCE)
        return 0;
    if (s)
        return s;
    if (at_value >= 0)
        record(r, to, 0);
    return at_value == nv - 1 ? 2 : 1;
}

/* A step rejected below step_min: the stalled trace's descent ahead (descend_ahead), when
 * allowed (a stable start, a trace that descends) and not yet tried since the last accepted
 * step; counted as a step where it lands. 0: not tried or not landed (the trace fails), 1:
 * go on from where it landed, 2: landed at the last value, < 0 an error. */
static int stalled(bc_rod *r, int param, double p_a, double tp_a, const double *values, int nv,
                   trace_out *to, int *its, bool allowed, int *descended, bc_rod_stats *st)
{
    if (!allowed || *descended)
        return 0;
    int da = descend_ahead(r, param, p_a, tp_a, values, nv, to, its);
    if (da > 0) {
        *descended = 1;
        st->steps++;
    }
    return da;
}

/* user_steps: the load callback is evaluated at each step's start (bc_rod_trace). */
static int trace_impl(bc_rod *r, int param, const double *values, int nv, trace_out *to,
                      bc_rod_stats *st, int stop_at_fold, int user_steps)
{
    const bc_rod_def *d = &r->def;
    int its = 0, s = BC_OK;
    double p_end = values[nv - 1];
    double ps = rod_param_scale(r, param);
    if ((s = update_contacts(r)))
        return s;
    corrector fixed = {0, NULL, 0, 0, 0, 0};
    if ((s = correct(r, param, &fixed, &its))) {
        st->iterations += its;
        return s;
    }
    double p = rod_param_get(r, param);
    if (to && fabs(p - values[0]) <= 1e-12 * ps)
        record(r, to, 0);
    if (fabs(p - p_end) <= 1e-12 * ps) {
        st->iterations += its;
        return BC_OK;
    }
    double dir = p_end > p ? 1.0 : -1.0;
    /* stop_at_fold 3: on from a fold along the branch (the tangent the fold was met with),
     * through its unstable part, to the first stable state past the fold's parameter */
    double p_start = p;
    if ((s = stop_at_fold == 3 ? tangent(r, param, r->tan_fold, r->tan_fold_p, 1.0)
                               : tangent(r, param, NULL, 0, dir)))
        return s;
    /* the step carries over from the last trace (a sweep calls one per value) */
    double ds = r->ds_last > 0 ? fmin(fmax(r->ds_last, d->step_min), d->step_max) : d->step_initial;
    /* a trace's stall on a stable part descends a little ahead (descend_ahead), once
     * between two steps (descended); sweeps jump on their own (jump_ahead) */
    int retries = 0, descended = 0, descend = user_steps && stop_at_fold == 0;
    for (int stepno = 0;; stepno++) {
        if (r->stop_flag && *r->stop_flag) {
            s = bc_error(BC_CANCELLED, "rod: stopped by the caller at parameter %g",
                         rod_param_get(r, param));
            break;
        }
        if (stop_at_fold == 3 && stepno >= OVER_STEPS) {
            s = bc_error(BC_ERR_NO_CONVERGENCE,
                         "rod: no stable state in %d steps along the branch past the fold at %g",
                         OVER_STEPS, p_start);
            break;
        }
        if (stepno >= d->max_steps) {
            s = bc_error(BC_ERR_NO_CONVERGENCE,
                         "rod: %d continuation steps without reaching the end (parameter %g of "
                         "%g)",
                         d->max_steps, rod_param_get(r, param), p_end);
            break;
        }
        /* with self-contact, the predictor moves no node by more than the motion cap */
        if (d->self_contact) {
            double tm = 0;
            for (int I = 0; I < r->ndof; I++)
                if ((I % 6) < 3 && r->eq[I] >= 0)
                    tm = fmax(tm, fabs(r->tan[I]));
            double lim = contact_motion_cap(r);
            if (tm * ds > lim)
                ds = fmax(lim / tm, d->step_min);
        }
        /* the step's start */
        rod_save(r, r->xs, r->Rs);
        memcpy(r->tan_prev, r->tan, sizeof(double) * (size_t)r->ndof);
        double p_a = rod_param_get(r, param), tp_a = r->tan_p;
        int neg_a = r->negative;
        if ((s = update_contacts(r)))
            break;
        int before = its;
        int user_done = !user_steps || !r->def.load; /* this step's load evaluated */
        /* Far from a fold (p carries a good share of the tangent) step in p itself, onto
         * the next requested value when it is within reach: one corrector per point. */
        if (fabs(tp_a) / ps > NATURAL_SHARE) {
            double sdir = tp_a > 0 ? 1.0 : -1.0, v_next = NAN;
            for (int q = 0; q < nv; q++) {
                double dv = (values[q] - p_a) * sdir;
                if (dv > 1e-12 * ps && (isnan(v_next) || dv < (v_next - p_a) * sdir))
                    v_next = values[q];
            }
            double sig = isnan(v_next) ? ds : (v_next - p_a) / tp_a;
            int hit = !isnan(v_next) && sig <= ds;
            if (!hit)
                sig = ds;
            double p_t = hit ? v_next : p_a + sig * tp_a;
            /* the user's load at the step's target, from the step's start (explicit) */
            if (!user_done) {
                if ((s = rod_user_load(r, p_t)))
                    break;
                user_done = 1;
            }
            rod_restore(r, r->xs, r->Rs);
            rod_step(r, r->tan_prev, sig);
            rod_param_set(r, param, p_t);
            corrector nat = {0, NULL, 0, 0, 0, STEP_ITERATIONS};
            int ns = correct(r, param, &nat, &its);
            int good = ns == BC_OK && !contacts_missing(r) && !contacts_crossed(r, r->xs);
            if (good && (ns = tangent(r, param, r->tan_prev, tp_a, 1.0)) == BC_OK) {
                double cg = inner(r, r->tan, r->tan_p, r->tan_prev, tp_a, ps);
                good = cg >= 0.9 && r->tan_p * tp_a > 0 && r->negative == neg_a;
            } else {
                good = 0;
            }
            if (good) {
                st->steps++;
                retries = 0;
                if (hit && to)
                    record(r, to, 0);
                if (hit && v_next == p_end)
                    break;
                int step_its = its - before;
                if (step_its <= 3)
                    ds = fmin(1.5 * ds, d->step_max);
                else if (step_its >= 8)
                    ds *= 0.7;
                continue;
            }
            if (ns == BC_ERR_NOMEM) {
                s = ns;
                break;
            }
            bc_clear_error();
            back_to_start(r, param, p_a, tp_a);
            if (r->def.self_contact && (s = update_contacts(r)))
                break;
            st->rejected++;
            ds *= 0.5;
            int da = ds < d->step_min ? stalled(r, param, p_a, tp_a, values, nv, to, &its,
                                                 descend && neg_a == 0, &descended, st)
                                      : 0;
            if (da != 0) {
                s = da < 0 ? da : BC_OK;
                if (da != 1)
                    break;
                ds = d->step_initial;
                goto next_step;
            }
            if (ds < d->step_min) {
                s = bc_error(BC_ERR_NO_CONVERGENCE,
                             "rod: the continuation step fell below step_min = %g at parameter "
                             "%g",
                             d->step_min, p_a);
                break;
            }
            /* retry, in arclength from here on if p's share stays large (the user's load
             * then at the arclength step's target) */
            rod_save(r, r->xs, r->Rs);
            before = its;
            user_done = !user_steps || !r->def.load;
        }
        if (!user_done && (s = rod_user_load(r, p_a + ds * tp_a)))
            break;
        s = take_step(r, param, p_a, tp_a, ds, &its);
        if (s == BC_ERR_NOMEM)
            break;
        int ok = s == BC_OK;
        if (ok && contacts_missing(r)) {
            /* new contacts appeared: redo the step with them in the pattern */
            if ((s = rod_build_pattern(r)))
                break;
            ok = 0;
            if (retries++ < 3) {
                back_to_start(r, param, p_a, tp_a);
                stepno--;
                continue;
            }
        }
        if (ok && contacts_crossed(r, r->xs))
            ok = 0;
        double cosang = 0;
        if (ok) {
            if ((s = tangent(r, param, r->tan_prev, tp_a, 1.0)) == BC_ERR_NOMEM)
                break;
            else if (s)
                ok = 0;
            else
                cosang = inner(r, r->tan, r->tan_p, r->tan_prev, tp_a, ps);
        }
        /* stop_at_fold 2: the stable branch ends where a step loses the stability without
         * a fold (a bifurcation): the step halved until it is within LOSS_STEP of there,
         * and the state left at the last stable one */
        if (ok && stop_at_fold == 2 && neg_a == 0 && r->negative > 0 && r->tan_p * tp_a > 0 &&
            !(cosang < 0.9 && ds > 4 * d->step_min)) {
            back_to_start(r, param, p_a, tp_a);
            r->negative = neg_a; /* the start's inertia, for the next step's comparison */
            if (ds > LOSS_STEP) {
                st->rejected++;
                ds *= 0.5;
                continue;
            }
            r->branch_end = 2;
            if ((s = correct(r, param, &fixed, &its)) == BC_OK)
                s = bc_error(BC_LIMIT_POINT,
                             "rod: the stable branch ends at parameter %g, where the equilibrium "
                             "loses its stability (a bifurcation)",
                             rod_param_get(r, param));
            break;
        }
        if (!ok || (cosang < 0.9 && ds > 4 * d->step_min)) {
            back_to_start(r, param, p_a, tp_a);
            st->rejected++;
            ds *= 0.5;
            int da = ds < d->step_min ? stalled(r, param, p_a, tp_a, values, nv, to, &its,
                                                 descend && neg_a == 0, &descended, st)
                                      : 0;
            if (da != 0) {
                s = da < 0 ? da : BC_OK;
                if (da != 1)
                    break;
                ds = d->step_initial;
                continue;
            }
            if (ds < d->step_min) {
                char why[256];
                snprintf(why, sizeof why, "%s", bc_last_error());
                s = bc_error(BC_ERR_NO_CONVERGENCE,
                             "rod: the continuation step fell below step_min = %g at parameter "
                             "%g (%s)",
                             d->step_min, p_a, why);
                /* the last converged state */
                rod_assemble(r, r->g, 1, NULL);
                r->residual = rod_residual(r, r->g);
                factor(r);
                break;
            }
            continue;
        }
        retries = 0;
        descended = 0;
        st->steps++;
        int step_its = its - before;
        /* the end of the step, saved */
        rod_save(r, r->xb, r->Rb);
        memcpy(r->tan_b, r->tan, sizeof(double) * (size_t)r->ndof);
        double p_b = rod_param_get(r, param), tp_b = r->tan_p;
        int neg_b = r->negative;
        double res_b = r->residual;
        int finished = 0;
        if (tp_a * tp_b < 0) {
            /* a fold inside the step: crossings before it, the fold, crossings after */
            double sf;
            if ((s = locate(r, param, p_a, tp_a, 0, ds, tp_a, tp_b, 0, 0, &its, &sf)))
                break;
            double p_f = rod_param_get(r, param);
            finished =
                record_crossings(r, param, p_a, tp_a, 0, sf, p_a, p_f, values, nv, to, &its, &s);
            if (finished < 0)
                break;
            if (!finished) {
                if ((s = take_step(r, param, p_a, tp_a, sf, &its)))
                    break;
                record(r, to, 1);
                st->folds++;
                if (stop_at_fold == 1 || stop_at_fold == 2) {
                    s = BC_LIMIT_POINT;
                    r->branch_end = 1;
                    if (stop_at_fold == 2)
                        bc_error(BC_LIMIT_POINT,
                                 "rod: the stable branch ends at parameter %g, a fold (the "
                                 "parameter turns back)",
                                 p_f);
                    break;
                }
                finished = record_crossings(r, param, p_a, tp_a, sf, ds, p_f, p_b, values, nv, to,
                                            &its, &s);
                if (finished < 0)
                    break;
            }
        } else {
            finished =
                record_crossings(r, param, p_a, tp_a, 0, ds, p_a, p_b, values, nv, to, &its, &s);
            if (finished < 0)
                break;
        }
        if (finished)
            break;
        /* back to B */
        rod_restore(r, r->xb, r->Rb);
        rod_param_set(r, param, p_b);
        memcpy(r->tan, r->tan_b, sizeof(double) * (size_t)r->ndof);
        r->tan_p = tp_b;
        r->negative = neg_b;
        r->residual = res_b;
        if (stop_at_fold == 3 && neg_b == 0 && (p_b - p_start) * dir > 0) {
            r->fresh = 0; /* B's factor was overwritten by the crossings' solves */
            s = correct(r, param, &fixed, &its);
            break;
        }
        if (step_its <= 3)
            ds = fmin(1.5 * ds, d->step_max);
        else if (step_its >= 8)
            ds *= 0.7;
    next_step:;
    }
    st->iterations += its;
    st->residual = r->residual;
    r->ds_last = ds;
    return s;
}

/* ---------------------------------------------------------------- jumps */

/* Perturb the state along the eigenvector of the factored (indefinite) Hessian whose
 * eigenvalue is the smallest in magnitude (at a saddle next to a bifurcation, the unstable
 * one), by inverse iteration from a fixed pseudo-random start (deterministic), with an
 * amplitude of 1e-3 L in positions (1e-3 rad in rotations). */
static int escape_saddle(bc_rod *r)
{
    double *y = r->b, *x = r->dq;
    uint64_t seed = 0x9E3779B97F4A7C15u;
    for (int I = 0; I < r->ndof; I++) {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        x[I] = r->eq[I] >= 0 ? (double)(seed >> 11) / 9007199254740992.0 - 0.5 : 0.0;
    }
    int s;
    for (int k = 0; k < 8; k++) {
        if ((s = solve(r, x, y)))
            return s;
        double m = 0;
        for (int I = 0; I < r->ndof; I++)
            m = fmax(m, fabs(y[I]));
        if (!(m > 0))
            return bc_error(BC_ERR_SINGULAR, "rod: no unstable direction found at a saddle");
        for (int I = 0; I < r->ndof; I++)
            x[I] = y[I] / m;
    }
    double m = 0;
    for (int I = 0; I < r->ndof; I++)
        if (r->eq[I] >= 0)
            m = fmax(m, fabs(x[I]) * ((I % 6) < 3 ? 1.0 / r->def.length : 1.0));
    /* along the mode as far as the potential keeps falling (amplitudes 1e-3 doubling, up
     * to the step cap), which spares the descent a long walk off a nearly flat saddle */
    rod_save(r, r->xl, r->Rl);
    double best = rod_assemble(r, r->gm, 0, NULL), best_amp = 0;
    double cap = step_cap(r, x) * m; /* the largest amplitude one step may take */
    for (double amp = 1e-3; amp <= cap; amp *= 2) {
        rod_restore(r, r->xl, r->Rl);
        rod_step(r, x, amp / m);
        rod_apply_held(r);
        double e = rod_assemble(r, r->gm, 0, NULL);
        if (!(e < best))
            break;
        best = e;
        best_amp = amp;
    }
    rod_restore(r, r->xl, r->Rl);
    if (best_amp == 0)
        best_amp = 1e-3;
    rod_step(r, x, best_amp / m);
    rod_apply_held(r);
    return update_contacts(r);
}

/* Descend to a stable equilibrium at the current parameter: Newton on the potential with
 * the Hessian shifted by mu diag(|H|) until L D L^T has no negative pivot (Levenberg-
 * Marquardt on a modified Hessian), Armijo backtracking on the potential; mu shrinks as
 * steps succeed, so the last iterations are plain Newton at the minimum. What a real rod
 * does past a fold (a dynamic snap, damped), without following time. */
static int minimize(bc_rod *r, int param, int *its)
{
    const bc_rod_def *d = &r->def;
    double mu = 1e-3, last_inc = INFINITY;
    int s;
    double *g = r->g, *a = r->a, *d0 = r->acc;
    /* 20 max_iterations, and on (to 100) while the potential still falls: a coil that
     * unwinds or slides over itself past a fold descends slowly, its contacts opening one
     * by one (a pulled muscle), but it does descend */
    int maxit = 20 * d->max_iterations, hard = 100 * d->max_iterations;
    double checkpoint = INFINITY;
    (void)param;
    int it_done = 0;
    for (int it = 0; it < hard; it++, it_done = it) {
        double pot = rod_assemble(r, g, 1, NULL);
        if (it >= maxit && it % 100 == 0) {
            if (!(pot < checkpoint - 1e-9 * fabs(pot)))
                break;
            checkpoint = pot;
        } else if (it == maxit - 100) {
            checkpoint = pot;
        }
        double res = rod_residual(r, g);
        int ncol = (int)r->A->ncol;
        const int *Ap = r->A->p;
        double *Ax = r->A->x;
        if (res <= d->tolerance || (res <= r->tol_floor && last_inc < 1e-10)) {
            if ((s = factor(r)))
                return s;
            if (r->negative == 0) {
                r->residual = res;
                *its += it;
                return BC_OK;
            }
            /* a saddle (by symmetry, e.g. a planar state unstable out of its plane): leave
             * it along the unstable mode, found by inverse iteration on H */
            if ((s = escape_saddle(r)))
                return s;
            mu = fmax(mu, 1e-3);
            continue;
        }
        /* the smallest shift (from the last one, x10 at a time) that makes H + mu |diag H|
         * positive definite; the diagonal is the last entry of each column */
        for (int c = 0; c < ncol; c++)
            d0[c] = Ax[Ap[c + 1] - 1];
        for (int tries = 0;; tries++) {
            for (int c = 0; c < ncol; c++)
                Ax[Ap[c + 1] - 1] = d0[c] + mu * fabs(d0[c]);
            s = factor(r);
            if (s == BC_OK && r->negative == 0)
                break;
            if (s == BC_ERR_NOMEM)
                return s;
            bc_clear_error();
            mu = mu > 0 ? mu * 10 : 1e-8;
            if (tries > 30)
                return bc_error(BC_ERR_NO_CONVERGENCE, "rod: no positive definite shift of the "
                                                       "Hessian was found in the jump");
        }
        for (int I = 0; I < r->ndof; I++)
            g[I] = -g[I];
        if ((s = solve(r, g, a)))
            return s;
        double slope = 0;
        for (int I = 0; I < r->ndof; I++)
            if (r->eq[I] >= 0)
                slope -= g[I] * a[I]; /* g holds -grad: slope = grad . a < 0 */
        double cap = step_cap(r, a), alpha = cap;
        rod_save(r, r->xl, r->Rl);
        int accepted = 0;
        for (int k = 0; k < 30; k++) {
            rod_step(r, a, alpha);
            rod_apply_held(r);
            double pn = rod_assemble(r, r->gm, 0, NULL);
            if ((pn <= pot + 1e-4 * alpha * slope || fabs(pn - pot) <= 1e-14 * fabs(pot)) &&
                !contacts_crossed(r, r->xl)) {
                accepted = 1;
                break;
            }
            rod_restore(r, r->xl, r->Rl);
            alpha *= 0.5;
        }
        if (!accepted) {
            /* no step lowers the potential even along a direction shifted a million times
             * past the Hessian (a steepest descent, its steps a millionth of a Newton
             * step's): the descent is stuck, and shifting on (x10 each time, to overflow)
             * only repeats its 31 potentials a search; such a descent ended at the
             * checkpoint above anyway, hundreds of searches later (a coiled muscle's jump
             * spent a third of its pull so) */
            if (mu >= 1e6)
                break;
            mu = mu > 0 ? mu * 10 : 1e-8;
            continue;
        }
        /* a full (capped) step: trust the model more */
        if (alpha >= 0.99 * cap)
            mu = mu > 1e-8 ? mu * 0.3 : 0;
        last_inc = 0;
        for (int I = 0; I < r->ndof; I++)
            if (r->eq[I] >= 0)
                last_inc =
                    fmax(last_inc, alpha * fabs(a[I]) * ((I % 6) < 3 ? 1.0 / d->length : 1.0));
        if (r->def.self_contact && (s = update_contacts(r)))
            return s;
    }
    return bc_error(BC_ERR_NO_CONVERGENCE,
                    "rod: the jump past a fold found no stable "
                    "equilibrium in %d iterations",
                    it_done);
}

/* Snaps between two values, at most (a safeguard: each is a fold passed). */
#define MAX_JUMPS 1000

/* The jump past a fold (or from a state where the continuation stalled): from the current
 * state at p, a descent (minimize) to a stable state at p + delta towards v, with delta
 * 0.05 p_s + 2% of |p| (kappa_n L by 0.05 plus 2%; a held end's displacement 0.005 p_s +
 * 0.5%), or v itself when nearer; where the descent fails, again from the same state with
 * delta / 4, then / 16, then at v (the jump of the quasi-static loading between two
 * values); where none lands and the state is a fold (r->has_fold_tan), along the branch on
 * through its unstable part to its next stable state past p. The state is left converged
 * at the parameter reached. */
static int jump_ahead(bc_rod *r, int param, double v, double ps, int *its)
{
    corrector fixed = {0, NULL, 0, 0, 0, 0};
    double p0 = rod_param_get(r, param), dir = v > p0 ? 1.0 : -1.0;
    /* a held end moved (END_POSITION) strains the last segment by all of delta: smaller */
    int moved = param == BC_ROD_PARAM_END_POSITION;
    double delta = moved ? 0.005 * ps + 0.005 * fabs(p0) : 0.05 * ps + 0.02 * fabs(p0);
    int s = BC_ERR_NO_CONVERGENCE;
    rod_save(r, r->xs, r->Rs);
    for (int k = 0; k < 4; k++, delta *= 0.25) {
        double pj = k == 3 || fabs(v - p0) <= delta ? v : p0 + dir * delta;
        if (k > 0) {
            bc_clear_error();
            rod_restore(r, r->xs, r->Rs);
        }
        rod_param_set(r, param, pj);
        if (moved) {
            /* the held coordinates' displacement spread along the rod (node j by j / n of
             * it), not all in the last segment: the descent starts near the stretched rod */
            for (int j = 1; j < r->n; j++)
                for (int i = 0; i < 3; i++)
                    if (r->fix_end[i])
                        r->x[3 * j + i] += (pj - p0) * r->pdir[i] * j / r->n;
            rod_apply_held(r);
        }
        if ((s = update_contacts(r)))
            return s;
        s = minimize(r, param, its);
        if (s == BC_OK && (s = update_contacts(r)) == BC_OK)
            s = correct(r, param, &fixed, its);
        if (s == BC_OK && r->negative == 0)
            return BC_OK;
        if (s == BC_ERR_NOMEM)
            return s;
        if (s == BC_OK)
            s = bc_error(BC_ERR_NO_CONVERGENCE,
                         "rod: the jump past a fold at %g ended on an "
                         "unstable state",
                         p0);
        if (pj == v)
            break;
    }
    if (s == BC_ERR_NOMEM || !r->has_fold_tan)
        return s;
    /* Where no descent lands, the branch itself: on from the fold through its unstable part
     * (an S-shaped branch turns back at a second fold onto a stable part past the first),
     * to its first stable state past the fold's parameter. */
    bc_clear_error();
    rod_restore(r, r->xs, r->Rs);
    rod_param_set(r, param, p0);
    r->fresh = 0;
    bc_rod_stats over;
    memset(&over, 0, sizeof over);
    if ((s = update_contacts(r)) || (s = correct(r, param, &fixed, its)))
        return s;
    s = trace_impl(r, param, &v, 1, NULL, &over, 3, 0);
    *its += over.iterations;
    if (s == BC_OK && r->negative > 0)
        s = bc_error(BC_ERR_NO_CONVERGENCE,
                     "rod: the jump past a fold at %g found no stable equilibrium, by descent or "
                     "along the branch up to %g",
                     p0, v);
    return s;
}

/* Quasi-static loading: from the current state to each value in turn along the branch
 * while it stays stable; where it folds, the fold is located and recorded (fold = 1), the
 * rod jumps (minimize) to a stable state at the next value, and the loading goes on from
 * there. Records each value's stable state. */
static int sweep_impl(bc_rod *r, int param, const double *values, int nv, trace_out *to,
                      bc_rod_stats *st)
{
    int its = 0, s;
    corrector fixed = {0, NULL, 0, 0, 0, 0};
    r->branch_end = 0;
    if ((s = update_contacts(r)))
        return s;
    if ((s = correct(r, param, &fixed, &its)))
        goto out;
    if (r->negative > 0 && (s = minimize(r, param, &its)))
        goto out;
    double ps = rod_param_scale(r, param);
    for (int q = 0; q < nv; q++) {
        double v = values[q];
        if (r->stop_flag && *r->stop_flag) {
            s = bc_error(BC_CANCELLED, "rod: stopped by the caller before the value %g", v);
            goto out;
        }
        /* the user's load at this value, from the last value's state (explicit) */
        if (q > 0 && (s = rod_user_load(r, v)))
            goto out;
        /* The branch from here to v, stopping at its first fold; there the rod snaps, and
         * the loading goes on from the state it snapped to. The snap is taken just past the
         * fold (jump_ahead below), as a rod loaded slowly snaps, not at v: a jump from the
         * fold straight to a distant value (one pressure solved from rest, a blocked rod at
         * kappa_n L = 60) asks the descent for the whole rearrangement of many folds at once
         * (a rod that has coiled many turns), which it does not find. */
        int stop = r->def.stop_at_instability;
        for (int jumps = 0;; jumps++) {
            s = trace_impl(r, param, &v, 1, NULL, st, stop ? 2 : 1, 0);
            if (s == BC_OK && r->negative == 0)
                break;
            if (s < 0 && s != BC_ERR_NO_CONVERGENCE)
                goto out;
            if (s == BC_LIMIT_POINT)
                record(r, to, !stop || r->branch_end == 1); /* the fold, or the last stable state */
            if (stop && (s == BC_LIMIT_POINT || (s == BC_OK && r->negative > 0))) {
                /* the loading stops where the stable branch ends (the caller's choice) */
                if (s == BC_OK)
                    s = bc_error(BC_LIMIT_POINT, "rod: the equilibrium at %g is unstable", v);
                goto out;
            }
            if (jumps >= MAX_JUMPS) {
                s = bc_error(BC_ERR_NO_CONVERGENCE,
                             "rod: %d snaps between two values without reaching %g (at %g)",
                             MAX_JUMPS, v, rod_param_get(r, param));
                goto out;
            }
            /* (a continuation that stalls, as it may where contacts open and close along
             * the branch, ends the same way: from its last converged state, the descent) */
            bc_clear_error();
            r->has_fold_tan = s == BC_LIMIT_POINT && r->branch_end != 2;
            if (r->has_fold_tan) {
                memcpy(r->tan_fold, r->tan, sizeof(double) * (size_t)r->ndof);
                r->tan_fold_p = r->tan_p;
            }
            if ((s = jump_ahead(r, param, v, ps, &its)))
                goto out;
            r->ds_last = 0.5 * r->def.step_max; /* a new branch: steps start afresh */
            if (rod_param_get(r, param) == v)
                break;
        }
        record(r, to, 0);
    }
    s = BC_OK;
out:
    st->iterations += its;
    return s;
}

/* ---------------------------------------------------------------- drivers */

/* Switch the loads on: a direct Newton at full load from the natural shape if it lands on a
 * stable state, else continuation in the load factor. */
/* settle: 1 for solves and sweeps (a stable state, by descent when the direct Newton
 * does not give one), 0 for traces (the branch from the unloaded state, by continuation in
 * the load factor). */
static int ensure_loaded(bc_rod *r, bc_rod_stats *st, int settle)
{
    if (r->loaded)
        return BC_OK;
    int its = 0, s;
    rod_save(r, r->xb, r->Rb);
    r->load = 1.0;
    rod_apply_held(r);
    if ((s = update_contacts(r)))
        return s;
    corrector fixed = {0, NULL, 0, 0, 0, 0};
    s = correct(r, BC_ROD_PARAM_LOAD, &fixed, &its);
    if (s == BC_OK && r->negative == 0 && !contacts_missing(r)) {
        st->iterations += its;
        r->loaded = 1;
        return BC_OK;
    }
    if (s == BC_ERR_NOMEM)
        return s;
    /* else settle at full load by descent, as a rod set down under its loads would (this
     * also copes with supports that leave the unloaded rod free to turn, a hinge: there
     * the load continuation would start from a singular Hessian) */
    bc_clear_error();
    rod_restore(r, r->xb, r->Rb);
    r->load = 1.0;
    rod_apply_held(r);
    if ((s = update_contacts(r)))
        return s;
    s = settle ? minimize(r, BC_ROD_PARAM_LOAD, &its) : BC_ERR_NO_CONVERGENCE;
    if (s == BC_OK) {
        st->iterations += its;
        r->loaded = 1;
        return BC_OK;
    }
    st->iterations += its;
    if (s == BC_ERR_NOMEM)
        return s;
    bc_clear_error();
    rod_restore(r, r->xb, r->Rb);
    r->load = 0.0;
    rod_apply_held(r);
    if ((s = update_contacts(r)))
        return s;
    double one = 1.0;
    s = trace_impl(r, BC_ROD_PARAM_LOAD, &one, 1, NULL, st, 0, 0);
    if (s)
        return bc_error_context(s, "switching the loads on: ");
    r->loaded = 1;
    r->load = 1.0;
    return BC_OK;
}

static void stats_begin(bc_rod_stats *st)
{
    memset(st, 0, sizeof *st);
    st->time_s = bc_wall_time();
}

static int stats_end(bc_rod_stats *st, int s, const bc_rod *r)
{
    st->time_s = bc_wall_time() - st->time_s;
    st->status = s;
    st->residual = r ? r->residual : NAN;
    return s;
}

int rod_loaded(bc_rod *r, bc_rod_stats *st) { return ensure_loaded(r, st, 1); }

/* One step of the energy-conserving integrator (rod_dynamics.c): the midpoint rule with
 * Gonzalez's discrete gradient, no rotary inertia, no drag. Unknowns q = (x, psi), the
 * positions and the rotations' increments from the step's start (R = R^n exp([psi]), a
 * vector space within the step); with the midpoint q_m = (q^n + q) / 2,
 *   2 M (x - x^n - dt v^n) / dt^2 + Gbar_x = 0,   Gbar_psi = 0,
 *   Gbar = G + (V(q) - V(q^n) - G . dq) W dq / (dq . W dq),   G = grad V(q_m),
 * W the continuation's metric (1/L^2 on positions, 1 on angles). Then v = 2 (x - x^n)/dt -
 * v^n, and H = K + V changes by v_m . M dv + Gbar . dq = 0: conserved to the solver's
 * tolerance, whatever G is (the correction makes Gbar . dq = dV exactly). Newton with the
 * Jacobian H(q_m) / 2 + 2 M / dt^2 (exact without the correction's derivative). */
/* The state x^n + f dx, R^n exp(f [psi]) of the increments q. */
static void dg_state(bc_rod *r, const double *q, double f)
{
    int n = r->n;
    for (int j = 0; j <= n; j++)
        for (int i = 0; i < 3; i++)
            r->x[3 * j + i] = r->dyn_x0[3 * j + i] + f * q[6 * j + i];
    for (int k = 0; k < n; k++) {
        double p[3] = {f * q[6 * k + 3], f * q[6 * k + 4], f * q[6 * k + 5]}, E[9];
        rod_expm(p, E);
        rod_mul(r->dyn_R0 + 9 * k, E, r->R + 9 * k);
    }
    r->fresh = 0;
    rod_apply_held(r);
}

int rod_dg_step(bc_rod *r, double dt, const double *mass, int *iterations)
{
    int nd = r->ndof, n = r->n, s;
    double *q = r->dq, *res = r->a, *del = r->b, *g = r->g;
    /* the start's potential */
    rod_restore(r, r->dyn_x0, r->dyn_R0);
    rod_apply_held(r);
    double V0 = rod_assemble(r, r->gm, 0, NULL);
    /* the guess: the inertial prediction for x, the rotations as they were */
    memset(q, 0, sizeof(double) * (size_t)nd);
    for (int j = 0; j <= n; j++)
        for (int i = 0; i < 3; i++)
            if (r->eq[6 * j + i] >= 0)
                q[6 * j + i] = dt * r->dyn_v[3 * j + i];
    double tol = r->def.tolerance, rn_prev = INFINITY;
    for (int it = 0; it < r->def.max_iterations; it++) {
        /* the end state's potential, then G and H at the midpoint */
        double V1 = 0;
        for (int pass = 0; pass < 2; pass++) {
            dg_state(r, q, pass == 0 ? 1.0 : 0.5);
            if (pass == 0)
                V1 = rod_assemble(r, r->gm, 0, NULL);
            else
                rod_assemble(r, g, 1, NULL);
        }
        double dV = V1 - V0, Gq = 0, qWq = 0;
        for (int I = 0; I < nd; I++)
            if (r->eq[I] >= 0) {
                Gq += g[I] * q[I];
                qWq += r->wt[I] * q[I] * q[I];
            }
        /* (where dV - G . dq is at the round-off of V itself, as at a turning point, the
         * correction is noise: the midpoint's gradient is then exact to round-off) */
        double c =
            qWq > 0 && fabs(dV - Gq) > 1e3 * 2.2e-16 * (fabs(V0) + fabs(V1)) ? (dV - Gq) / qWq : 0;
        for (int I = 0; I < nd; I++) {
            double v = 0;
            if (r->eq[I] >= 0) {
                v = g[I] + c * r->wt[I] * q[I];
                if (I % 6 < 3) {
                    int j = I / 6, i = I % 6;
                    v += 2 * mass[j] * (q[I] - dt * r->dyn_v[3 * j + i]) / (dt * dt);
                }
            }
            res[I] = v;
        }
        /* convergence: the residual scaled like Newton's (forces by F_s, moments by F_s L) */
        /* converged at the tolerance, or where round-off stops the residual falling, near
         * the floor of the stiff stretching (tol_floor, as Newton's): the energy's error is
         * that residual times the step */
        double rn = rod_residual(r, res);
        int stalled = it >= 2 && rn <= 10 * r->tol_floor && rn > 0.5 * rn_prev;
        rn_prev = rn;
        if (rn <= tol || stalled) {
            *iterations += it;
            dg_state(r, q, 1.0);
            for (int j = 0; j <= n; j++)
                for (int i = 0; i < 3; i++)
                    r->dyn_v[3 * j + i] = 2 * q[6 * j + i] / dt - r->dyn_v[3 * j + i];
            return BC_OK;
        }
        /* J = H(q_m) / 2 + 2 M / dt^2 on the positions' diagonal */
        double *Ax = r->A->x;
        const int *Ap = r->A->p;
        for (int k = 0; k < Ap[r->A->ncol]; k++)
            Ax[k] *= 0.5;
        for (int j = 0; j <= n; j++)
            for (int i = 0; i < 3; i++) {
                int e = r->eq[6 * j + i];
                if (e >= 0)
                    Ax[Ap[e + 1] - 1] += 2 * mass[j] / (dt * dt);
            }
        if ((s = factor(r)))
            return s;
        for (int I = 0; I < nd; I++)
            res[I] = -res[I];
        if ((s = solve(r, res, del)))
            return s;
        for (int I = 0; I < nd; I++)
            if (r->eq[I] >= 0)
                q[I] += del[I];
    }
    return bc_error(BC_ERR_NO_CONVERGENCE,
                    "rod: the energy-conserving step did not converge in %d iterations",
                    r->def.max_iterations);
}

int rod_newton(bc_rod *r, int *iterations)
{
    int s;
    corrector fixed = {0, NULL, 0, 0, 0, 0};
    for (int tries = 0; tries < 3; tries++) {
        if ((s = update_contacts(r)) || (s = correct(r, r->def.param, &fixed, iterations)))
            return s;
        if (!contacts_missing(r))
            return BC_OK;
        if ((s = rod_build_pattern(r)))
            return s;
    }
    return bc_error(BC_ERR_NO_CONVERGENCE, "rod: contacts kept appearing outside the pattern");
}

int bc_rod_solve(bc_rod *r, double p, bc_rod_point *point, bc_rod_stats *stats)
{
    bc_rod_stats local;
    bc_rod_stats *st = stats ? stats : &local;
    stats_begin(st);
    if (!r)
        return stats_end(st, bc_error(BC_ERR_INVALID, "rod solve: NULL rod"), NULL);
    int s = bc_check_finite("parameter", p, "");
    if (s)
        return stats_end(st, s, r);
    if ((s = rod_user_load(r, p)) == BC_OK && (s = ensure_loaded(r, st, 1)) == BC_OK)
        s = sweep_impl(r, r->param, &p, 1, NULL, st);
    if (point) {
        rod_fill_point(r, point);
        point->converged = s == BC_OK || s == BC_LIMIT_POINT;
        point->fold = s == BC_LIMIT_POINT && r->branch_end == 1;
    }
    return stats_end(st, s, r);
}

/* The arguments of a trace or a sweep; monotone: the values must be. */
static int check_values(const char *what, const bc_rod *r, const double *values, int nv,
                        int max_out, const bc_rod_point *out, const int *count, int monotone)
{
    if (!r || !values || !out || !count)
        return bc_error(BC_ERR_INVALID, "rod %s: NULL argument", what);
    if (nv < 1)
        return bc_error(BC_ERR_INVALID, "n_values = %d: must be >= 1", nv);
    if (max_out < 1)
        return bc_error(BC_ERR_INVALID, "max_out = %d: must be >= 1", max_out);
    int s;
    for (int i = 0; i < nv; i++) {
        char name[32];
        snprintf(name, sizeof name, "values[%d]", i);
        if ((s = bc_check_finite(name, values[i], "")))
            return s;
        if (monotone && i >= 2 && (values[i] - values[i - 1]) * (values[1] - values[0]) < 0)
            return bc_error(BC_ERR_INVALID, "values[%d] = %g: the values must be monotone", i,
                            values[i]);
    }
    return BC_OK;
}

/* Trace (0) or sweep (1) over the values. */
static int run_values(bc_rod *r, int sweep, const double *values, int nv, int max_out,
                      bc_rod_point *out, int *count, bc_rod_stats *stats)
{
    bc_rod_stats local;
    bc_rod_stats *st = stats ? stats : &local;
    stats_begin(st);
    if (count)
        *count = 0;
    int s = check_values(sweep ? "sweep" : "trace", r, values, nv, max_out, out, count, !sweep);
    if (s)
        return stats_end(st, s, r);
    trace_out to = {out, max_out, 0};
    /* the user's load: a sweep's at its first value, a trace's at the current parameter */
    if ((s = rod_user_load(r, sweep ? values[0] : rod_param_get(r, r->param))) == BC_OK &&
        (s = ensure_loaded(r, st, sweep)) == BC_OK)
        s = sweep ? sweep_impl(r, r->param, values, nv, &to, st)
                  : trace_impl(r, r->param, values, nv, &to, st, 0, 1);
    *count = to.count;
    return stats_end(st, s, r);
}

int bc_rod_trace(bc_rod *r, const double *values, int nv, int max_out, bc_rod_point *out,
                 int *count, bc_rod_stats *stats)
{
    return run_values(r, 0, values, nv, max_out, out, count, stats);
}

int bc_rod_sweep(bc_rod *r, const double *values, int nv, int max_out, bc_rod_point *out,
                 int *count, bc_rod_stats *stats)
{
    return run_values(r, 1, values, nv, max_out, out, count, stats);
}

int bc_rod_set_stop(bc_rod *r, const int *flag)
{
    if (!r)
        return bc_error(BC_ERR_INVALID, "rod set_stop: NULL rod");
    r->stop_flag = flag;
    return BC_OK;
}

int bc_rod_set_observer(bc_rod *r, bc_rod_observer observer, void *context)
{
    if (!r)
        return bc_error(BC_ERR_INVALID, "rod set_observer: NULL rod");
    r->observer = observer;
    r->observer_ctx = context;
    return BC_OK;
}
