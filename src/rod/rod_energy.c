/* The rod's potential, its gradient and its exact Hessian, and the self-contact search.
 *
 * Every frame is perturbed on the right, R = R_ref exp([phi]) with phi in material
 * components, and the derivatives are taken at phi = 0 (the state is re-centred after each
 * Newton update). To second order, with a_i = e_i and Q0 = R_a^T R_b,
 *   Q_ik = Q0_ik + phi_a . (e_i x q_k) + phi_b . (e_k x p_i)
 *        + (1/2) phi_a^T H_aa phi_a + (1/2) phi_b^T H_bb phi_b + phi_a^T H_ab phi_b,
 *   H_aa = sym(e_i q_k^T) - Q0_ik I,  H_bb = sym(p_i e_k^T) - Q0_ik I,
 *   H_ab = -[e_i] Q0 [e_k],
 * q_k the k-th column of Q0, p_i its i-th row, [v] the cross-product matrix, sym(M) = M +
 * M^T over 2 ... times 1 (see the code). For the segment's strain, v = R^T (x_{j+1} - x_j):
 *   e_i . exp(-[phi]) v = v_i + phi . (e_i x v) + (1/2) phi^T (sym(e_i v^T) - v_i I) phi,
 * and d/dx of the linear term gives the mixed block [e_i] R^T. The energy is a sum of
 * (stiffness/2) f^2 over strain components f, so its Hessian is the exact
 * stiffness (grad f grad f^T + f hess f): Newton converges quadratically, and the Hessian's
 * inertia at an equilibrium decides its stability. */
#include "rod_internal.h"

#include "core/core.h"
#include "core/vec3.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------------- scatter */

/* The position of entry (row ri, column cj) in A's values (rows sorted within a column), or
 * -1 if the pattern lacks it. */
static int pattern_position(const cholmod_sparse *A, int ri, int cj)
{
    const int *Ap = A->p, *Ai = A->i;
    int lo = Ap[cj], hi = Ap[cj + 1] - 1;
    if (hi < lo)
        return -1;
    if (Ai[hi] - Ai[lo] == hi - lo) /* contiguous rows (sorted, unique): the band's */
        return ri >= Ai[lo] && ri <= Ai[hi] ? lo + ri - Ai[lo] : -1;
    while (lo < hi) {
        int mid = (lo + hi) / 2;
        if (Ai[mid] < ri)
            lo = mid + 1;
        else
            hi = mid;
    }
    return Ai[lo] == ri ? lo : -1;
}

/* Where entry (raw I, raw J) of the Hessian lands in A's values: -1 for a held DOF or the
 * lower triangle (its mirror is stored). */
static int raw_position(const bc_rod *r, int I, int J)
{
    int ri = r->eq[I], cj = r->eq[J];
    return ri >= 0 && cj >= 0 && ri <= cj ? pattern_position(r->A, ri, cj) : -1;
}

/* Add the block M (rows x cols, row-major) at raw (I0.., J0..) of the symmetric Hessian:
 * only free entries, only the upper triangle (eq[I] <= eq[J]). */
static void scatter(bc_rod *r, int I0, int rows, int J0, int cols, const double *M, int ldm)
{
    double *Ax = r->A->x;
    for (int a = 0; a < rows; a++) {
        int ri = r->eq[I0 + a];
        if (ri < 0)
            continue;
        for (int b = 0; b < cols; b++) {
            int cj = r->eq[J0 + b];
            if (cj < 0) {
                if (r->gpar_mode >= 0 && r->hrate[J0 + b] != 0)
                    r->gpar[I0 + a] += M[a * ldm + b] * r->hrate[J0 + b];
                continue;
            }
            if (ri > cj)
                continue;
            int pos = pattern_position(r->A, ri, cj);
            if (pos < 0) {
                r->pattern_misses++;
                continue;
            }
            Ax[pos] += M[a * ldm + b];
        }
    }
}

/* ---------------------------------------------------------------- strains */

/* e_i x v */
static const int next3[3] = {1, 2, 0}, prev3[3] = {2, 0, 1};

static void cross_unit(int i, const double v[3], double c[3])
{
    int j = next3[i], k = prev3[i];
    c[i] = 0;
    c[j] = -v[k];
    c[k] = v[j];
}

/* The natural chord of segment j in its frame, v0 / h - e3 (the natural stretch strain). */
static void natural_eps(const bc_rod *r, int j, double e0[3])
{
    double v[3];
    rod_natural_chord(r, j, v);
    for (int i = 0; i < 3; i++)
        e0[i] = v[i] / r->h;
}

/* The natural bending measure at node j over l: u0 sin(l |u0|) / (l |u0|). */
static void natural_kappa(const bc_rod *r, int j, double l, double k0[3])
{
    double u[3];
    rod_natural_u(r, j, u);
    double a = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    double f = a * l < 1e-4 ? 1.0 - a * a * l * l / 6.0 : sin(a * l) / (a * l);
    for (int i = 0; i < 3; i++)
        k0[i] = f * u[i];
}

/* A natural measure and its derivative in kappa_n, by central differences of this smooth
 * scalar function of kappa_n (no cancellation: not a difference of nearby states): the
 * bending measure at node j over l, or (l = 0) the stretch of segment j. */
static void natural_and_rate(bc_rod *r, int j, double l, double v[3], double dv[3])
{
    double k = r->kappa_n, dk = 1e-5 * (fabs(k) + 1.0 / r->def.length), p3[3], m3[3];
    for (int t = 0; t < 3; t++) {
        r->kappa_n = t == 0 ? k : (t == 1 ? k + dk : k - dk);
        double *out = t == 0 ? v : (t == 1 ? p3 : m3);
        if (l > 0)
            natural_kappa(r, j, l, out);
        else
            natural_eps(r, j, out);
    }
    r->kappa_n = k;
    for (int i = 0; i < 3; i++)
        dv[i] = (p3[i] - m3[i]) / (2 * dk);
}

/* The natural strains for the current kappa_n, computed once per value. */
static void natural_cache(bc_rod *r)
{
    if (r->cached_kappa == r->kappa_n)
        return;
    int uniform = !r->prof && !r->iprof && !r->def.curvature_of; /* every node alike: one, copied */
    for (int j = 0; j <= r->n; j++) {
        if (uniform && j > 0) {
            memcpy(r->k0 + 3 * j, r->k0, 3 * sizeof(double));
            memcpy(r->dk0 + 3 * j, r->dk0, 3 * sizeof(double));
            if (j < r->n) {
                memcpy(r->e0 + 3 * j, r->e0, 3 * sizeof(double));
                memcpy(r->de0 + 3 * j, r->de0, 3 * sizeof(double));
            }
            continue;
        }
        natural_and_rate(r, j, r->h, r->k0 + 3 * j, r->dk0 + 3 * j);
        if (j < r->n)
            natural_and_rate(r, j, 0, r->e0 + 3 * j, r->de0 + 3 * j);
    }
    natural_and_rate(r, 0, 0.5 * r->h, r->k0_end, r->dk0_end);
    natural_and_rate(r, r->n, 0.5 * r->h, r->k0_end + 3, r->dk0_end + 3);
    r->cached_kappa = r->kappa_n;
}

/* Stretch and shear of segment j in planar mode: d2 is the plane's normal and the free
 * DOFs are x_j, y_j, the rotation psi about d2, x_{j+1}, y_{j+1}. With a = d1, c = d3 (in
 * the plane), v1 = a . dx and v3 = c . dx (v2 = 0: no shear out of the plane's normal):
 *   eps1 = v1 / h - e0_1,  d eps1 = (-a, -v3, a) / h,  hess: psi psi -v1 / h, psi x' -c / h
 *   eps3 = v3 / h - 1 - e0_3,  d eps3 = (-c, v1, c) / h,  hess: psi psi -v3 / h, psi x' a / h
 * (x' = x_{j+1}; the x_j entries the opposite), since d d1 / d psi = -d3, d d3 / d psi = d1.
 * The 3D term's arithmetic on the five free DOFs only: its 9 x 9 block (stretch_term) is zero
 * elsewhere. The Hessian goes straight into A through the segment's map. */
static double stretch_term_planar(bc_rod *r, int j, double *g, int want_hess)
{
    const double *R = r->R + 9 * j;
    const double *x0 = r->x + 3 * j, *x1 = x0 + 3;
    double h = r->h, ih = 1.0 / h, dx = x1[0] - x0[0], dy = x1[1] - x0[1];
    double a[2] = {R[0], R[3]}, c[2] = {R[2], R[5]};
    double v1 = a[0] * dx + a[1] * dy, v3 = c[0] * dx + c[1] * dy;
    const double *e0 = r->e0 + 3 * j;
    double f1 = v1 * ih - e0[0], f3 = v3 * ih - 1.0 - e0[2];
    double GA = r->GA, EA = r->EA;
    double E = 0.5 * h * (GA * f1 * f1 + EA * f3 * f3);
    /* the gradients of eps1, eps3 over (x_j, y_j, psi, x_{j+1}, y_{j+1}), times h */
    double g1[5] = {-a[0], -a[1], -v3, a[0], a[1]}, g3[5] = {-c[0], -c[1], v1, c[0], c[1]};
    double c1 = GA * f1, c3 = EA * f3; /* h S eps / h */
    static const int raw[5] = {0, 1, 4, 6, 7};
    int base = 6 * j;
    for (int q = 0; q < 5; q++)
        g[base + raw[q]] += c1 * g1[q] + c3 * g3[q];
    if (r->gpar_mode == BC_ROD_PARAM_CURVATURE) {
        double p1 = -GA * r->de0[3 * j], p3 = -EA * r->de0[3 * j + 2];
        for (int q = 0; q < 5; q++)
            r->gpar[base + raw[q]] += p1 * g1[q] + p3 * g3[q];
    }
    if (!want_hess)
        return E;
    /* (S / h) g g^T, and h S eps hess(eps) = S eps hess(v) (psi psi: -v, psi x: -+c or +-a) */
    double H[25], s1 = GA * ih, s3 = EA * ih;
    for (int p = 0; p < 5; p++)
        for (int q = p; q < 5; q++)
            H[5 * p + q] = s1 * g1[p] * g1[q] + s3 * g3[p] * g3[q];
    H[5 * 2 + 2] -= c1 * v1 + c3 * v3;
    for (int k = 0; k < 2; k++) {
        double m = -c1 * c[k] + c3 * a[k]; /* psi with x_{j+1}: +m, with x_j: -m */
        H[5 * k + 2] -= m;
        H[5 * 2 + 3 + k] += m;
    }
    const int *mp = r->smap + 81 * j;
    double *Ax = r->A->x;
    for (int p = 0; p < 5; p++)
        for (int q = p; q < 5; q++) {
            int pos = mp[9 * raw[p] + raw[q]];
            if (pos >= 0)
                Ax[pos] += H[5 * p + q];
        }
    return E;
}

/* Stretch and shear of segment j: energy, gradient into g (raw), Hessian. */
static double stretch_term(bc_rod *r, int j, double *g, int want_hess)
{
    if (r->def.planar && r->smap && !r->gpar_hold)
        return stretch_term_planar(r, j, g, want_hess);
    const double *R = r->R + 9 * j;
    const double *x0 = r->x + 3 * j, *x1 = x0 + 3;
    double h = r->h, dx[3] = {x1[0] - x0[0], x1[1] - x0[1], x1[2] - x0[2]};
    double v[3];
    const double *e0 = r->e0 + 3 * j;
    for (int i = 0; i < 3; i++)
        v[i] = R[i] * dx[0] + R[3 + i] * dx[1] + R[6 + i] * dx[2];
    double S[3] = {r->GA, r->GA, r->EA};
    double E = 0;
    /* the Hessian's core over (dx = x_{j+1} - x_j, phi), expanded to the 9 DOFs below */
    double M[36];
    if (want_hess)
        memset(M, 0, sizeof M);
    int base = 6 * j;
    for (int i = 0; i < 3; i++) {
        double eps = v[i] / h - (i == 2 ? 1.0 : 0.0) - e0[i];
        E += 0.5 * h * S[i] * eps * eps;
        /* gradient of eps_i: [x_j: -d_i/h, phi: (e_i x v)/h, x_{j+1}: d_i/h] */
        double gc[6], ei[3] = {0, 0, 0}, ev[3];
        ei[i] = 1.0;
        bc_cross3(ei, v, ev);
        for (int k = 0; k < 3; k++) {
            gc[k] = R[3 * k + i] / h;
            gc[3 + k] = ev[k] / h;
        }
        double c = h * S[i] * eps;
        for (int k = 0; k < 3; k++) {
            g[base + k] -= c * gc[k];
            g[base + 3 + k] += c * gc[3 + k];
            g[base + 6 + k] += c * gc[k];
        }
        if (r->gpar_mode == BC_ROD_PARAM_CURVATURE) {
            double cp = -h * S[i] * r->de0[3 * j + i];
            for (int k = 0; k < 3; k++) {
                r->gpar[base + k] -= cp * gc[k];
                r->gpar[base + 3 + k] += cp * gc[3 + k];
                r->gpar[base + 6 + k] += cp * gc[k];
            }
        }
        if (!want_hess)
            continue;
        double cs = h * S[i];
        for (int a = 0; a < 6; a++) {
            double ca = cs * gc[a];
            for (int bb = a; bb < 6; bb++)
                M[6 * a + bb] += ca * gc[bb];
        }
        /* c * hess(eps_i): phi-phi (sym(e_i v^T) - v_i I)/h, phi-dx [e_i] R^T / h */
        double ch = c / h;
        for (int a = 0; a < 3; a++) {
            M[6 * (3 + a) + 3 + i] += 0.5 * ch * v[a];
            M[6 * (3 + i) + 3 + a] += 0.5 * ch * v[a];
            M[6 * (3 + a) + 3 + a] -= ch * v[i];
        }
        for (int bb = 0; bb < 3; bb++) {
            double w[3] = {R[3 * bb], R[3 * bb + 1], R[3 * bb + 2]}; /* R^T e_b */
            double ew[3];
            bc_cross3(ei, w, ew);
            for (int a = 0; a < 3; a++) {
                M[6 * (3 + a) + bb] += ch * ew[a];
                M[6 * bb + 3 + a] += ch * ew[a];
            }
        }
    }
    if (want_hess) {
        /* the outer products went into the upper triangle only; the rest is symmetric */
        for (int a = 1; a < 6; a++)
            for (int bb = 0; bb < a; bb++)
                M[6 * a + bb] = M[6 * bb + a];
        /* blocks of (x_j, phi, x_{j+1}) from those of (dx, phi), dx = x_{j+1} - x_j */
        double H[81];
        for (int a = 0; a < 3; a++)
            for (int bb = 0; bb < 3; bb++) {
                double xx = M[6 * a + bb], xp = M[6 * a + 3 + bb], px = M[6 * (3 + a) + bb];
                double pp = M[6 * (3 + a) + 3 + bb];
                H[9 * a + bb] = xx;
                H[9 * a + 3 + bb] = -xp;
                H[9 * a + 6 + bb] = -xx;
                H[9 * (3 + a) + bb] = -px;
                H[9 * (3 + a) + 3 + bb] = pp;
                H[9 * (3 + a) + 6 + bb] = px;
                H[9 * (6 + a) + bb] = -xx;
                H[9 * (6 + a) + 3 + bb] = xp;
                H[9 * (6 + a) + 6 + bb] = xx;
            }
        if (r->gpar_hold || !r->smap)
            scatter(r, base, 9, base, 9, H, 9);
        else {
            /* the upper triangle (raw index of a <= that of b: a <= b): A's half */
            const int *mp = r->smap + 81 * j;
            double *Ax = r->A->x;
            for (int a = 0; a < 9; a++)
                for (int bb = a; bb < 9; bb++)
                    if (mp[9 * a + bb] >= 0)
                        Ax[mp[9 * a + bb]] += H[9 * a + bb];
        }
    }
    return E;
}

/* The 3D bending and twist measure of Q = Ra^T Rb over l against k0: its
 * energy; the gradients G[m] of its three components in (phi_a, phi_b), their weights
 * cgo[m] = l K_m (kappa_m - k0_m) in the energy's gradient, and with H the energy's 6 x 6
 * Hessian (row-major, (phi_a, phi_b)). */
static inline __attribute__((always_inline)) double bend_local(const bc_rod *r, const double Q[9],
                                                               double l, const double k0[3],
                                                               double ks, double G[3][6],
                                                               double cgo[3], double *H)
{
    double K[3] = {ks * r->B1, ks * r->B2, ks * r->C};
    double E = 0, il = 0.5 / l;
    double cs[3], W[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    for (int m = 0; m < 3; m++) {
        int b = next3[m], c = prev3[m];
        double kap = (Q[3 * c + b] - Q[3 * b + c]) * il;
        double f = kap - k0[m];
        E += 0.5 * l * K[m] * f * f;
        /* gradient of kap = (Q_cb - Q_bc) / (2 l): d Q_ik / d phi_a = e_i x q_k,
         * d Q_ik / d phi_b = e_k x p_i (q_k the k-th column of Q, p_i its i-th row) */
        double *gr = G[m];
        {
            double qb[3] = {Q[b], Q[3 + b], Q[6 + b]}, qc[3] = {Q[c], Q[3 + c], Q[6 + c]};
            double pc[3] = {Q[3 * c], Q[3 * c + 1], Q[3 * c + 2]};
            double pb[3] = {Q[3 * b], Q[3 * b + 1], Q[3 * b + 2]};
            double x1[3], x2[3], x3[3], x4[3];
            cross_unit(c, qb, x1);
            cross_unit(b, qc, x2);
            cross_unit(b, pc, x3);
            cross_unit(c, pb, x4);
            for (int a = 0; a < 3; a++) {
                gr[a] = il * (x1[a] - x2[a]);
                gr[3 + a] = il * (x3[a] - x4[a]);
            }
        }
        double cg = l * K[m] * f;
        cgo[m] = cg;
        cs[m] = l * K[m];
        /* the weights of hess(kap_m) below: + for Q_cb, - for Q_bc, over 2 l */
        W[3 * c + b] += cg * il;
        W[3 * b + c] -= cg * il;
    }
    if (H) {
        /* sum_m l K_m grad kap_m grad kap_m^T */
        for (int a = 0; a < 6; a++)
            for (int bb = a; bb < 6; bb++) {
                double v = cs[0] * G[0][a] * G[0][bb] + cs[1] * G[1][a] * G[1][bb] +
                           cs[2] * G[2][a] * G[2][bb];
                H[6 * a + bb] = H[6 * bb + a] = v;
            }
        /* plus sum_ik W_ik hess(Q_ik): aa: sym(e_i q_k^T) - Q_ik I, bb: sym(p_i e_k^T) -
         * Q_ik I, ab: -[e_i] Q [e_k]; summed over (i, k): aa = sym(W Q^T) - <W, Q> I,
         * bb = sym(Q^T W) - <W, Q> I, ab = -sum_i [e_i] (Q [w_i]), w_i the i-th row of W */
        double P[9], M[9], wq = 0;
        for (int i = 0; i < 3; i++)
            for (int q = 0; q < 3; q++) {
                P[3 * i + q] =
                    W[3 * i] * Q[3 * q] + W[3 * i + 1] * Q[3 * q + 1] + W[3 * i + 2] * Q[3 * q + 2];
                M[3 * q + i] = Q[q] * W[i] + Q[3 + q] * W[3 + i] + Q[6 + q] * W[6 + i];
                wq += W[3 * i + q] * Q[3 * i + q];
            }
        for (int a = 0; a < 3; a++)
            for (int bb = 0; bb < 3; bb++) {
                double dg = a == bb ? wq : 0.0;
                H[6 * a + bb] += 0.5 * (P[3 * a + bb] + P[3 * bb + a]) - dg;
                H[6 * (3 + a) + 3 + bb] += 0.5 * (M[3 * a + bb] + M[3 * bb + a]) - dg;
            }
        double X[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
        for (int i = 0; i < 3; i++) {
            const double *w = W + 3 * i;
            /* Y = Q [w], [w]_vb = -eps_vbk w_k */
            double Y[9];
            for (int u = 0; u < 3; u++) {
                const double *qu = Q + 3 * u;
                Y[3 * u] = qu[1] * w[2] - qu[2] * w[1];
                Y[3 * u + 1] = qu[2] * w[0] - qu[0] * w[2];
                Y[3 * u + 2] = qu[0] * w[1] - qu[1] * w[0];
            }
            /* [e_i] Y: row next(i) = -Y[prev(i)], row prev(i) = Y[next(i)] */
            int nx = next3[i], pv = prev3[i];
            for (int bb = 0; bb < 3; bb++) {
                X[3 * nx + bb] += Y[3 * pv + bb];
                X[3 * pv + bb] -= Y[3 * nx + bb];
            }
        }
        for (int a = 0; a < 3; a++)
            for (int bb = 0; bb < 3; bb++) {
                H[6 * a + 3 + bb] += X[3 * a + bb];
                H[6 * (3 + bb) + a] += X[3 * a + bb];
            }
    }
    return E;
}

/* Bending and twist between frames Ra (raw rotation DOFs ia, or -1: held) and Rb (ib),
 * over l, natural measure k0. */
static double bend_term(bc_rod *r, const double *Ra, int ia, const double *Rb, int ib, double l,
                        const double k0[3], const double dk0[3], double *g, int want_hess,
                        const int *bm, double ks)
{
    if (r->def.planar) {
        /* Q = Ra^T Rb a rotation by theta about e2: only kappa_2 = sin(theta) / l is
         * nonzero, and only the rotations about d2 are free; Q's entries (1,1) = d1a . d1b
         * and (1,3) = d1a . d3b are all it takes. */
        double cs = Ra[0] * Rb[0] + Ra[3] * Rb[3] + Ra[6] * Rb[6];
        double sn = Ra[0] * Rb[2] + Ra[3] * Rb[5] + Ra[6] * Rb[8];
        double f = sn / l - k0[1], B2 = ks * r->B2;
        double E2 = 0.5 * l * B2 * f * f;
        double gt = B2 * f * cs, ht = B2 * (cs * cs / l - f * sn);
        if (ia >= 0)
            g[ia + 1] -= gt;
        if (ib >= 0)
            g[ib + 1] += gt;
        if (r->gpar_mode == BC_ROD_PARAM_CURVATURE) {
            double gq = -B2 * dk0[1] * cs;
            if (ia >= 0)
                r->gpar[ia + 1] -= gq;
            if (ib >= 0)
                r->gpar[ib + 1] += gq;
        }
        if (want_hess && bm && !r->gpar_hold) {
            double *Ax = r->A->x;
            if (bm[7] >= 0)
                Ax[bm[7]] += ht;
            if (bm[28] >= 0)
                Ax[bm[28]] += ht;
            if (bm[10] >= 0)
                Ax[bm[10]] -= ht;
            if (bm[25] >= 0)
                Ax[bm[25]] -= ht;
        } else if (want_hess) {
            double hp = ht, hm = -ht;
            if (ia >= 0)
                scatter(r, ia + 1, 1, ia + 1, 1, &hp, 1);
            if (ib >= 0)
                scatter(r, ib + 1, 1, ib + 1, 1, &hp, 1);
            if (ia >= 0 && ib >= 0) {
                scatter(r, ia + 1, 1, ib + 1, 1, &hm, 1);
                scatter(r, ib + 1, 1, ia + 1, 1, &hm, 1);
            }
        }
        return E2;
    }
    double Q[9];
    rod_mulT(Ra, Rb, Q);
    double K[3] = {ks * r->B1, ks * r->B2, ks * r->C};
    double G[3][6], cg[3], H[36];
    double E = bend_local(r, Q, l, k0, ks, G, cg, want_hess ? H : NULL);
    for (int m = 0; m < 3; m++) {
        const double *gr = G[m];
        if (ia >= 0)
            for (int a = 0; a < 3; a++)
                g[ia + a] += cg[m] * gr[a];
        if (ib >= 0)
            for (int a = 0; a < 3; a++)
                g[ib + a] += cg[m] * gr[3 + a];
        if (r->gpar_mode == BC_ROD_PARAM_CURVATURE) {
            double cq = -l * K[m] * dk0[m];
            if (ia >= 0)
                for (int a = 0; a < 3; a++)
                    r->gpar[ia + a] += cq * gr[a];
            if (ib >= 0)
                for (int a = 0; a < 3; a++)
                    r->gpar[ib + a] += cq * gr[3 + a];
        }
    }
    if (want_hess && bm && !r->gpar_hold) {
        double *Ax = r->A->x;
        for (int a = 0; a < 6; a++) /* the upper triangle: A's half */
            for (int bb = a; bb < 6; bb++)
                if (bm[6 * a + bb] >= 0)
                    Ax[bm[6 * a + bb]] += H[6 * a + bb];
    } else if (want_hess) {
        if (ia >= 0)
            scatter(r, ia, 3, ia, 3, H, 6);
        if (ib >= 0)
            scatter(r, ib, 3, ib, 3, H + 21, 6);
        if (ia >= 0 && ib >= 0) {
            scatter(r, ia, 3, ib, 3, H + 3, 6);
            scatter(r, ib, 3, ia, 3, H + 18, 6);
        }
    }
    return E;
}

/* The penalty of an overlap d (d < 0: a gap): (k/2) s(d)^2 with s the softplus
 * d0 ln(1 + exp(d / d0)), so s = d for d >> d0 (the quadratic penalty) and the energy is
 * smooth through the onset of contact, with a stiffness of 0.42 k at d = 0: Newton keeps
 * its quadratic rate where a contact opens or closes (a C1 penalty makes it cycle, and
 * one whose stiffness vanishes at onset makes it crawl). Beyond a gap of 6 d0 the term is
 * dropped, tapered to zero over the last 2 d0 (below). Returns the energy; slope and
 * stiffness out. */
#define PENALTY_CUTOFF (-6.0)
#define PENALTY_TAPER  2.0 /* the taper's width, in d0, from the cutoff up */

static double penalty(double d, double k, double d0, double *f, double *kk)
{
    double x = d / d0;
    if (x < PENALTY_CUTOFF) {
        *f = *kk = 0;
        return 0;
    }
    double sg, sv;
    if (x > 30) {
        sv = d;
        sg = 1.0;
    } else {
        sv = d0 * log1p(exp(x));
        sg = 1.0 / (1.0 + exp(-x));
    }
    double s2 = sg * (1.0 - sg) / d0;
    double P = 0.5 * k * sv * sv;
    *f = k * sv * sg;
    *kk = k * (sg * sg + sv * s2);
    if (x < PENALTY_CUTOFF + PENALTY_TAPER) {
        /* tapered to zero by a quintic smoothstep over the taper's width, so that the term
         * ends with its force and stiffness (C2): a pair of nodes that sits at the cutoff
         * does not switch a force of e^-6 k d0 on and off between Newton's iterates */
        double t = (x - PENALTY_CUTOFF) / PENALTY_TAPER, u = 1.0 - t, wd = PENALTY_TAPER * d0;
        double w = t * t * t * (10.0 - 15.0 * t + 6.0 * t * t);
        double w1 = 30.0 * t * t * u * u / wd, w2 = 60.0 * t * u * (u - t) / (wd * wd);
        *kk = *kk * w + 2.0 * *f * w1 + P * w2;
        *f = *f * w + P * w1;
        P *= w;
    }
    return P;
}

/* The overlap below which penalty() is zero. */
static double penalty_reach(double d0) { return PENALTY_CUTOFF * d0; }

/* Obstacle k's penalty at node j (rod.h's bc_rod_obstacle): the energy, its slope f in the
 * overlap d, d's gradient in x_j (dd), and the 3 x 3 Hessian kk dd dd^T + f hess(d) (H, may
 * be NULL). With n the unit vector from the axis (or the center) to the node, rho its
 * distance and P the projector across the axis (I for a sphere): d = R + a - rho outside,
 * dd = -n, hess(d) = -(P - n n^T) / rho; inside d = rho - (R - a), the signs reversed. */
static double obstacle_term(const bc_rod *r, int k, int j, double *f, double *kk, double dd[3],
                            double *H)
{
    const bc_rod_obstacle *o = &r->def.obstacle[k];
    const double *x = r->x + 3 * j;
    double v[3] = {x[0] - o->center[0], x[1] - o->center[1], x[2] - o->center[2]};
    double along = o->kind == BC_ROD_SPHERE
                       ? 0.0
                       : v[0] * o->axis[0] + v[1] * o->axis[1] + v[2] * o->axis[2];
    for (int i = 0; i < 3; i++)
        v[i] -= along * o->axis[i];
    double rho = bc_norm3(v), a = rod_radius(r, j);
    bool inside = o->kind == BC_ROD_CYLINDER_INSIDE;
    double d = inside ? rho - (o->radius - a) : o->radius + a - rho;
    double kp = isnan(o->stiffness) ? r->kplane : o->stiffness;
    *f = *kk = 0;
    if (d <= penalty_reach(r->plane_d0) || !(rho > 0))
        return 0; /* apart (a node on the axis itself: the overlap's direction is unknown) */
    double E = penalty(d, kp, r->plane_d0, f, kk);
    double sg = inside ? 1.0 : -1.0, nv[3];
    for (int i = 0; i < 3; i++) {
        nv[i] = v[i] / rho;
        dd[i] = sg * nv[i];
    }
    if (H)
        for (int p = 0; p < 3; p++)
            for (int q = 0; q < 3; q++) {
                double proj = (p == q ? 1.0 : 0.0) - o->axis[p] * o->axis[q] - nv[p] * nv[q];
                H[3 * p + q] = *kk * dd[p] * dd[q] + *f * sg * proj / rho;
            }
    return E;
}

/* The friction's coefficient of surface q (0 the plane, 1 + k obstacle k). */
static double surface_mu(const bc_rod *r, int q)
{
    return q == 0 ? (r->def.plane_contact ? r->def.plane_friction : 0.0)
                  : r->def.obstacle[q - 1].friction;
}

/* Node j's slip u = P (x - x0) on surface q from its anchor, y = |u| (returned), and the
 * mollifier's f0(y), f1(y) / y and f1'(y) - f1(y) / y (friction_terms). */
static double friction_slip(const bc_rod *r, int q, int j, double u[3], double *f0, double *fy,
                            double *fd)
{
    int n1 = r->n + 1;
    const double *P = r->fric_P + 9 * (q * n1 + j), *x = r->x + 3 * j, *x0 = r->fric_x0 + 3 * j;
    double dx[3] = {x[0] - x0[0], x[1] - x0[1], x[2] - x0[2]}, eps = r->fric_eps;
    for (int a = 0; a < 3; a++)
        u[a] = P[3 * a] * dx[0] + P[3 * a + 1] * dx[1] + P[3 * a + 2] * dx[2];
    double y = bc_norm3(u);
    if (y < eps) {
        *f0 = -y * y * y / (3 * eps * eps) + y * y / eps + eps / 3;
        *fy = 2 / eps - y / (eps * eps);
        *fd = -y / (eps * eps);
    } else {
        *f0 = y;
        *fy = 1 / y;
        *fd = -1 / y;
    }
    return y;
}

/* The lagged friction's potential sum mu lambda f0(|u|), u = P (x - x0) (rod.h's
 * bc_rod_friction_anchor), its gradient mu lambda (f1(y) / y) u and Hessian
 * mu lambda [(f1 / y) P + (f1' - f1 / y) uh uh^T], y = |u|, uh = u / y, with f1 = f0': below
 * eps f1 / y = 2/eps - y/eps^2 and f1' - f1 / y = -y/eps^2 (finite at y = 0), above 1/y and
 * -1/y. Positive semidefinite. */
static double friction_terms(bc_rod *r, double *g, int want_hess)
{
    double V = 0;
    int n1 = r->n + 1;
    for (int q = 0; q <= r->def.obstacles; q++) {
        double mu = surface_mu(r, q);
        if (!(mu > 0))
            continue;
        for (int j = 0; j < n1; j++) {
            double lam = r->fric_lambda[q * n1 + j];
            if (lam == 0)
                continue;
            const double *P = r->fric_P + 9 * (q * n1 + j);
            double u[3], f0, fy, fd, c = mu * lam;
            double y = friction_slip(r, q, j, u, &f0, &fy, &fd);
            V += c * f0;
            for (int a = 0; a < 3; a++)
                g[6 * j + a] += c * fy * u[a];
            if (want_hess) {
                double H[9];
                for (int a = 0; a < 3; a++)
                    for (int b = 0; b < 3; b++)
                        H[3 * a + b] = c * (fy * P[3 * a + b] + (y > 0 ? fd * u[a] * u[b] / (y * y) : 0));
                scatter(r, 6 * j, 3, 6 * j, 3, H, 3);
            }
        }
    }
    return V;
}

void rod_surface_forces(const bc_rod *r, int j, double f[3], double *scale)
{
    f[0] = f[1] = f[2] = 0;
    for (int k = 0; k < r->def.obstacles; k++) {
        double fk, kk, dd[3];
        obstacle_term(r, k, j, &fk, &kk, dd, NULL);
        for (int i = 0; i < 3; i++)
            f[i] -= fk * dd[i];
        *scale += fabs(fk);
    }
    if (!r->fric_lambda)
        return;
    int n1 = r->n + 1;
    for (int q = 0; q <= r->def.obstacles; q++) {
        double mu = surface_mu(r, q), lam = r->fric_lambda[q * n1 + j];
        if (!(mu > 0) || lam == 0)
            continue;
        double u[3], f0, fy, fd;
        friction_slip(r, q, j, u, &f0, &fy, &fd);
        for (int a = 0; a < 3; a++)
            f[a] -= mu * lam * fy * u[a];
        *scale += mu * lam;
    }
}

int bc_rod_friction_anchor(bc_rod *r, int move_anchor)
{
    if (!r)
        return bc_error(BC_ERR_INVALID, "friction: the rod is NULL");
    if (!r->fric_lambda)
        return BC_OK; /* no surface has friction */
    int n1 = r->n + 1;
    if (move_anchor || !r->fric_anchored)
        memcpy(r->fric_x0, r->x, sizeof(double) * 3 * (size_t)n1);
    r->fric_anchored = 1;
    for (int q = 0; q <= r->def.obstacles; q++)
        for (int j = 0; j < n1; j++) {
            double *lam = r->fric_lambda + q * n1 + j, *P = r->fric_P + 9 * (q * n1 + j);
            double nv[3] = {0, 0, 0}, f = 0, kk, dd[3];
            *lam = 0;
            bool held = r->eq[6 * j] < 0 && r->eq[6 * j + 1] < 0 && r->eq[6 * j + 2] < 0;
            if (held || !(surface_mu(r, q) > 0))
                continue;
            if (q == 0) {
                const double *pn = r->def.plane_normal, *pp = r->def.plane_point,
                             *xj = r->x + 3 * j;
                double gap = pn[0] * (xj[0] - pp[0]) + pn[1] * (xj[1] - pp[1]) +
                             pn[2] * (xj[2] - pp[2]) - rod_radius(r, j);
                f = rod_plane_force(r, gap);
                memcpy(nv, pn, sizeof nv);
            } else {
                obstacle_term(r, q - 1, j, &f, &kk, dd, NULL);
                memcpy(nv, dd, sizeof nv); /* +-n: the projector is the same */
            }
            if (!(f > 0))
                continue;
            *lam = f;
            for (int a = 0; a < 3; a++)
                for (int b = 0; b < 3; b++)
                    P[3 * a + b] = (a == b ? 1.0 : 0.0) - nv[a] * nv[b];
        }
    r->fresh = 0;
    return BC_OK;
}

int bc_rod_obstacle_force(const bc_rod *r, int k, double force[3], int *contacts)
{
    if (!r || k < 0 || k >= r->def.obstacles)
        return bc_error(BC_ERR_INVALID, "obstacle %d: the rod has %d", k, r ? r->def.obstacles : 0);
    double F[3] = {0, 0, 0};
    int c = 0;
    for (int j = 0; j <= r->n; j++) {
        if (r->eq[6 * j] < 0 && r->eq[6 * j + 1] < 0 && r->eq[6 * j + 2] < 0)
            continue;
        double f, kk, dd[3];
        obstacle_term(r, k, j, &f, &kk, dd, NULL);
        if (f == 0)
            continue;
        /* the rod pushes the obstacle by the gradient of the penalty, f dd */
        for (int i = 0; i < 3; i++)
            F[i] += f * dd[i];
        c += f > 0;
    }
    if (force)
        memcpy(force, F, sizeof F);
    if (contacts)
        *contacts = c;
    return BC_OK;
}

/* ---------------------------------------------------------------- self-contact
 *
 * The tubes touch where the distance between centerlines falls below 2a. Each candidate
 * pair of nodes (i, k) contributes node i against the line of segment [k, k+1] and node k
 * against the line of segment [i, i+1], each weighted by w(u) along the segment (below).
 * For node a and segment (b, c): e = c - b, w = a - b, u = w.e / e.e, r = w - u e,
 * d = |r|, n = r / d,
 *   dd  = n.da - (1 - u) n.db - u n.dc,
 *   d2d = |P dr|^2 / d - 2 du (n.de),  P = I - n n^T,
 *   du  = (e.dw + (w - 2u e).de) / e.e,
 *   e.e d2u = 2 dw.de - 4 du (e.de) - 2 u |de|^2,
 * with dr = dw - e du - u de: exact to second order. The energy w(u) P(2a - d) penalises
 * the overlap (penalty() above). */

/* The weight of a segment's term along its line, u the foot of the perpendicular: 1 inside
 * [beta, 1 - beta], a quintic smoothstep (C2) down to 0 over beta on either side of each
 * end, so that two consecutive collinear segments' weights add up to 1 everywhere. */
#define CONTACT_BETA 0.25

static double smoothstep(double t, double *d1, double *d2)
{
    if (t <= 0 || t >= 1) {
        *d1 = *d2 = 0;
        return t <= 0 ? 0.0 : 1.0;
    }
    *d1 = 30 * t * t * (t - 1) * (t - 1);
    *d2 = 60 * t * (t - 1) * (2 * t - 1);
    return t * t * t * (t * (6 * t - 15) + 10);
}

static double contact_weight(double u, double *w1, double *w2)
{
    const double b = CONTACT_BETA;
    double d1, d2, w;
    if (u < b) {
        w = smoothstep((u + b) / (2 * b), &d1, &d2);
    } else if (u > 1 - b) {
        w = 1.0 - smoothstep((u - 1 + b) / (2 * b), &d1, &d2);
        d1 = -d1;
        d2 = -d2;
    } else {
        *w1 = *w2 = 0;
        return 1.0;
    }
    *w1 = d1 / (2 * b);
    *w2 = d2 / (4 * b * b);
    return w;
}

/* Node a against the line of segment (b, c), weighted along it: E = w(u) P(2a - d), d the
 * distance to the infinite line (smooth), so a node sliding along a straight strand feels
 * a constant force and the sum over segments is C2 (no ripple at the nodes). */
static double node_segment(bc_rod *r, int ia, int kb, double *g, int want_hess)
{
    if (kb >= r->n)
        return 0;
    const double *A = r->x + 3 * ia, *Bp = r->x + 3 * kb, *Cp = Bp + 3;
    double e[3], w[3], rr[3];
    for (int c = 0; c < 3; c++) {
        e[c] = Cp[c] - Bp[c];
        w[c] = A[c] - Bp[c];
    }
    double ss = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
    double u = (w[0] * e[0] + w[1] * e[1] + w[2] * e[2]) / ss;
    if (!(u > -CONTACT_BETA && u < 1 + CONTACT_BETA))
        return 0;
    for (int c = 0; c < 3; c++)
        rr[c] = w[c] - u * e[c];
    double dd = sqrt(rr[0] * rr[0] + rr[1] * rr[1] + rr[2] * rr[2]);
    /* the tubes' radii: the node's and the segment's (the mean of its nodes') */
    double sum = rod_radius(r, ia) + 0.5 * (rod_radius(r, kb) + rod_radius(r, kb + 1));
    double del = sum - dd;
    if (del <= penalty_reach(r->contact_d0) || dd <= 0)
        return 0;
    double f, kk, w1, w2;
    double P = penalty(del, r->kcontact, r->contact_d0, &f, &kk);
    double om = contact_weight(u, &w1, &w2);
    if (om <= 0)
        return 0;
    if (del > -2.0 * r->contact_d0) /* pressing: at least a fifth of the force at contact */
        r->active_contacts++;
    r->contact_min = fmin(r->contact_min, dd / sum);
    double n[3] = {rr[0] / dd, rr[1] / dd, rr[2] / dd};
    /* linear maps of (da, db, dc): Ju (du), Jr (dr), Jne (n.de), gd (dd) */
    double Ju[9], Jne[9], gd[9], q[3];
    for (int c = 0; c < 3; c++)
        q[c] = w[c] - 2.0 * u * e[c];
    for (int c = 0; c < 3; c++) {
        /* dw = da - db, de = dc - db */
        Ju[c] = e[c] / ss;
        Ju[3 + c] = (-e[c] - q[c]) / ss;
        Ju[6 + c] = q[c] / ss;
        Jne[c] = 0;
        Jne[3 + c] = -n[c];
        Jne[6 + c] = n[c];
        gd[c] = n[c];
        gd[3 + c] = -(1.0 - u) * n[c];
        gd[6 + c] = -u * n[c];
    }
    /* E = om P(del), del = 2a - d: dE = -om f dd + P w1 du */
    int nodes[3] = {ia, kb, kb + 1};
    for (int p = 0; p < 3; p++)
        for (int c = 0; c < 3; c++)
            g[6 * nodes[p] + c] += -om * f * gd[3 * p + c] + P * w1 * Ju[3 * p + c];
    if (!want_hess)
        return om * P;
    double Jr[27];
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 9; b++) {
            int blk = b / 3, cmp = b % 3;
            double dw = (blk == 0 ? 1.0 : (blk == 1 ? -1.0 : 0.0)) * (cmp == a);
            double de = (blk == 2 ? 1.0 : (blk == 1 ? -1.0 : 0.0)) * (cmp == a);
            Jr[9 * a + b] = dw - e[a] * Ju[b] - u * de;
        }
    double PJ[27];
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 9; b++) {
            double nd = n[0] * Jr[b] + n[1] * Jr[9 + b] + n[2] * Jr[18 + b];
            PJ[9 * a + b] = Jr[9 * a + b] - n[a] * nd;
        }
    /* d2u: s d2u = 2 dw.de - 4 du (e.de) - 2 u |de|^2; Jw, Je the maps of dw, de */
    double Je_e[9]; /* e . de */
    for (int b = 0; b < 9; b++) {
        int blk = b / 3, cmp = b % 3;
        Je_e[b] = (blk == 2 ? 1.0 : (blk == 1 ? -1.0 : 0.0)) * e[cmp];
    }
    double H[81];
    for (int a = 0; a < 9; a++)
        for (int b = 0; b < 9; b++) {
            double hd = (PJ[a] * PJ[b] + PJ[9 + a] * PJ[9 + b] + PJ[18 + a] * PJ[18 + b]) / dd -
                        (Ju[a] * Jne[b] + Jne[a] * Ju[b]);
            int ba = a / 3, ca = a % 3, bb = b / 3, cb = b % 3;
            double wa = ba == 0 ? 1.0 : (ba == 1 ? -1.0 : 0.0),
                   ea = ba == 2 ? 1.0 : (ba == 1 ? -1.0 : 0.0);
            double wb = bb == 0 ? 1.0 : (bb == 1 ? -1.0 : 0.0),
                   eb = bb == 2 ? 1.0 : (bb == 1 ? -1.0 : 0.0);
            double dwde = ca == cb ? wa * eb + ea * wb : 0.0; /* sym 2 dw.de */
            double dede = ca == cb ? ea * eb : 0.0;
            double hu = (dwde - 2.0 * (Ju[a] * Je_e[b] + Je_e[a] * Ju[b]) - 2.0 * u * dede) / ss;
            /* E = om(u) P(2a - d(x)) */
            H[9 * a + b] = om * (kk * gd[a] * gd[b] - f * hd) + P * (w2 * Ju[a] * Ju[b] + w1 * hu) -
                           f * w1 * (Ju[a] * gd[b] + gd[a] * Ju[b]);
        }
    for (int p = 0; p < 3; p++)
        for (int q2 = 0; q2 < 3; q2++)
            scatter(r, 6 * nodes[p], 3, 6 * nodes[q2], 3, H + 27 * p + 3 * q2, 9);
    return om * P;
}

/* The clamped end's frame at the current load factor: exp(t log(Re Re0^T)) Re0. */
static void end_frame(const bc_rod *r, double F[9])
{
    double t = r->loaded ? 1.0 : r->load;
    double D[9], p[3], E[9];
    /* D = Re Re0^T */
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++)
            D[3 * i + k] = r->Re[3 * i] * r->Re0[3 * k] + r->Re[3 * i + 1] * r->Re0[3 * k + 1] +
                           r->Re[3 * i + 2] * r->Re0[3 * k + 2];
    rod_logm(D, p);
    for (int i = 0; i < 3; i++)
        p[i] *= t;
    rod_expm(p, E);
    rod_mul(E, r->Re0, F);
}

void rod_end_frame_at_tip(bc_rod *r, double F[9])
{
    if (r->def.end == BC_ROD_CLAMPED) {
        end_frame(r, F);
        return;
    }
    natural_cache(r);
    double u[3], p[3], E[9];
    rod_natural_u(r, r->n, u);
    for (int i = 0; i < 3; i++)
        p[i] = 0.5 * r->h * u[i];
    rod_expm(p, E);
    rod_mul(r->R + 9 * (r->n - 1), E, F);
}

double rod_assemble(bc_rod *r, double *g, int want_hess, double *strain)
{
    const bc_rod_def *d = &r->def;
    int n = r->n;
    double h = r->h;
    memset(g, 0, sizeof(double) * (size_t)r->ndof);
    if (want_hess)
        memset(r->A->x, 0, sizeof(double) * r->A->nzmax);
    if (r->gpar_mode >= 0)
        memset(r->gpar, 0, sizeof(double) * (size_t)r->ndof);
    double E = 0;
    natural_cache(r);
    for (int j = 0; j < n; j++)
        E += stretch_term(r, j, g, want_hess);
    for (int j = 1; j < n; j++)
        E += bend_term(r, r->R + 9 * (j - 1), 6 * (j - 1) + 3, r->R + 9 * j, 6 * j + 3, h,
                       r->k0 + 3 * j, r->dk0 + 3 * j, g, want_hess, r->bmap + 36 * j,
                       r->kprof ? r->kprof[j] : 1.0);
    if (d->start == BC_ROD_CLAMPED && d->clamp == BC_ROD_CLAMP_HALF_CELL)
        E += bend_term(r, r->Rc, -1, r->R, 3, 0.5 * h, r->k0_end, r->dk0_end, g, want_hess, NULL,
                       r->kprof ? r->kprof[0] : 1.0);
    if (d->end == BC_ROD_CLAMPED) {
        double F[9];
        end_frame(r, F);
        E += bend_term(r, r->R + 9 * (n - 1), 6 * (n - 1) + 3, F, -1, 0.5 * h, r->k0_end + 3,
                       r->dk0_end + 3, g, want_hess, NULL, r->kprof ? r->kprof[n] : 1.0);
    }
    if (strain)
        *strain = E;

    double t = r->loaded ? 1.0 : r->load;
    double V = 0;
    /* weight */
    if (d->weight_per_length != 0) {
        for (int j = 0; j <= n; j++) {
            double w1 = rod_node_weight(r, j), wj = t * w1;
            for (int i = 0; i < 3; i++) {
                double f = wj * d->gravity[i];
                V -= f * r->x[3 * j + i];
                g[6 * j + i] -= f;
                if (r->gpar_mode == BC_ROD_PARAM_LOAD)
                    r->gpar[6 * j + i] -= w1 * d->gravity[i];
            }
        }
    }
    /* end force and moment */
    {
        double F[3];
        for (int i = 0; i < 3; i++) {
            F[i] = t * d->end_force[i] + r->force_add * r->pdir[i];
            V -= F[i] * r->x[3 * n + i];
            g[6 * n + i] -= F[i];
            if (r->gpar_mode == BC_ROD_PARAM_LOAD)
                r->gpar[6 * n + i] -= d->end_force[i];
            if (r->gpar_mode == BC_ROD_PARAM_END_FORCE)
                r->gpar[6 * n + i] -= r->pdir[i];
        }
        const double *Rl = r->R + 9 * (n - 1);
        for (int i = 0; i < 3; i++) {
            double mm = 0, m1 = 0;
            for (int k = 0; k < 3; k++) {
                mm += Rl[3 * k + i] * t * d->end_moment[k];
                m1 += Rl[3 * k + i] * d->end_moment[k];
            }
            g[6 * (n - 1) + 3 + i] -= mm;
            if (r->gpar_mode == BC_ROD_PARAM_LOAD)
                r->gpar[6 * (n - 1) + 3 + i] -= m1;
        }
    }
    /* the user's node forces: dead during the solve, at the load factor as the weight */
    if (r->fext)
        for (int j = 0; j <= n; j++)
            for (int i = 0; i < 3; i++) {
                double f1 = r->fext[3 * j + i], f = t * f1;
                V -= f * r->x[3 * j + i];
                g[6 * j + i] -= f;
                if (r->gpar_mode == BC_ROD_PARAM_LOAD)
                    r->gpar[6 * j + i] -= f1;
            }
    /* the plane */
    if (d->plane_contact) {
        const double *pn = d->plane_normal, *pp = d->plane_point;
        double kp = r->kplane;
        double Hn[9];
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++)
                Hn[3 * a + b] = kp * pn[a] * pn[b];
        for (int j = 0; j <= n; j++) {
            if (r->eq[6 * j] < 0 && r->eq[6 * j + 1] < 0 && r->eq[6 * j + 2] < 0)
                continue; /* a held node: the support takes the plate's push */
            const double *xj = r->x + 3 * j;
            double gap = pn[0] * (xj[0] - pp[0]) + pn[1] * (xj[1] - pp[1]) +
                         pn[2] * (xj[2] - pp[2]) - rod_radius(r, j);
            if (-gap <= penalty_reach(r->plane_d0))
                continue;
            double f, kk;
            V += penalty(-gap, kp, r->plane_d0, &f, &kk);
            for (int i = 0; i < 3; i++)
                g[6 * j + i] -= f * pn[i];
            if (want_hess) {
                double Hk[9];
                for (int q = 0; q < 9; q++)
                    Hk[q] = Hn[q] * kk / kp;
                scatter(r, 6 * j, 3, 6 * j, 3, Hk, 3);
            }
        }
    }
    /* the obstacles */
    for (int k = 0; k < d->obstacles; k++)
        for (int j = 0; j <= n; j++) {
            if (r->eq[6 * j] < 0 && r->eq[6 * j + 1] < 0 && r->eq[6 * j + 2] < 0)
                continue;
            double f, kk, dd[3], H[9];
            double P = obstacle_term(r, k, j, &f, &kk, dd, want_hess ? H : NULL);
            if (P == 0 && f == 0)
                continue;
            V += P;
            for (int i = 0; i < 3; i++)
                g[6 * j + i] += f * dd[i];
            if (want_hess)
                scatter(r, 6 * j, 3, 6 * j, 3, H, 3);
        }
    /* the lagged friction of the plane and the obstacles */
    if (r->fric_lambda)
        V += friction_terms(r, g, want_hess);
    /* self-contact */
    r->active_contacts = 0;
    r->contact_min = INFINITY;
    if (d->self_contact)
        for (int q = 0; q < r->npairs; q++) {
            int i = r->pairs[q].i, k = r->pairs[q].k;
            V += node_segment(r, i, k, g, want_hess);
            V += node_segment(r, k, i, g, want_hess);
        }
    if (r->dyn_active)
        V += rod_dynamics_terms(r, g, want_hess);
    return E + V;
}

void rod_add_block(bc_rod *r, int I0, int J0, const double M[9]) { scatter(r, I0, 3, J0, 3, M, 3); }

/* The moments [N m] that the start's clamp frame and a clamped end's frame exert on the
 * rod (spatial): the gradient of their half-cell bending terms with respect to a rotation
 * of the held frame, as a reaction force is the gradient at a held position. */
void rod_support_moments(bc_rod *r, double m_start[3], double m_end[3])
{
    const bc_rod_def *d = &r->def;
    double buf[6] = {0, 0, 0, 0, 0, 0};
    int mode = r->gpar_mode;
    r->gpar_mode = -1;
    natural_cache(r);
    for (int i = 0; i < 3; i++)
        m_start[i] = m_end[i] = 0;
    if (d->start == BC_ROD_CLAMPED && d->clamp == BC_ROD_CLAMP_HALF_CELL) {
        bend_term(r, r->Rc, 0, r->R, -1, 0.5 * r->h, r->k0_end, r->dk0_end, buf, 0, NULL,
                  r->kprof ? r->kprof[0] : 1.0);
        for (int i = 0; i < 3; i++)
            m_start[i] =
                r->Rc[3 * i] * buf[0] + r->Rc[3 * i + 1] * buf[1] + r->Rc[3 * i + 2] * buf[2];
    }
    if (d->end == BC_ROD_CLAMPED) {
        double F[9];
        end_frame(r, F);
        bend_term(r, r->R + 9 * (r->n - 1), -1, F, 3, 0.5 * r->h, r->k0_end + 3, r->dk0_end + 3,
                  buf, 0, NULL, r->kprof ? r->kprof[r->n] : 1.0);
        for (int i = 0; i < 3; i++)
            m_end[i] = F[3 * i] * buf[3] + F[3 * i + 1] * buf[4] + F[3 * i + 2] * buf[5];
    }
    r->gpar_mode = mode;
}

double rod_plane_force(const bc_rod *r, double gap)
{
    double f, kk;
    if (-gap <= penalty_reach(r->plane_d0))
        return 0;
    penalty(-gap, r->kplane, r->plane_d0, &f, &kk);
    return f;
}

double rod_residual(const bc_rod *r, const double *g)
{
    double m = 0;
    double fs = r->fscale, ms = r->fscale * r->def.length;
    for (int I = 0; I < r->ndof; I++) {
        if (r->eq[I] < 0)
            continue;
        double v = fabs(g[I]) / ((I % 6) < 3 ? fs : ms);
        if (!(v <= m))
            m = isnan(v) ? INFINITY : v;
    }
    return m;
}

/* R exp(psi [e2]) in place: a turn by psi about d2 (d1 -> d1 cos - d3 sin, d3 -> d1 sin +
 * d3 cos), the planar rod's only free rotation, without the general exponential. */
static void turn_about_d2(double R[9], double psi)
{
    double c = cos(psi), sn = sin(psi);
    for (int k = 0; k < 3; k++) {
        double d1 = R[3 * k], d3 = R[3 * k + 2];
        R[3 * k] = c * d1 - sn * d3;
        R[3 * k + 2] = sn * d1 + c * d3;
    }
}

void rod_increment(bc_rod *r, const double *dq, double s)
{
    r->fresh = 0;
    int n = r->n;
    for (int j = 0; j <= n; j++)
        for (int i = 0; i < 3; i++)
            if (r->eq[6 * j + i] >= 0)
                r->x[3 * j + i] += s * dq[6 * j + i];
    for (int j = 0; j < n; j++) {
        double p[3], E[9], T[9];
        int any = 0;
        for (int i = 0; i < 3; i++) {
            int I = 6 * j + 3 + i;
            p[i] = r->eq[I] >= 0 ? s * dq[I] : 0.0;
            any |= p[i] != 0.0;
        }
        if (!any)
            continue;
        if (r->def.planar) {
            turn_about_d2(r->R + 9 * j, p[1]);
            continue;
        }
        rod_expm(p, E);
        rod_mul(r->R + 9 * j, E, T);
        memcpy(r->R + 9 * j, T, sizeof T);
    }
}

/* The same increment, with the positions rebuilt from the new frames: each segment keeps
 * the chord v + s dv that the linearisation predicts in its own frame (dv = R^T (dx_{j+1}
 * - dx_j) + v x dphi), placed from the held start. This agrees with rod_increment to first
 * order, so Newton stays quadratic, but does not stretch the stiff segments by the
 * second-order error of a linearised rotation (EA h |dphi|^2 / 2), which otherwise makes
 * the residual leap between iterations. Used when the start is held and the end is not. */
void rod_increment_chords(bc_rod *r, const double *dq, double s)
{
    r->fresh = 0;
    int n = r->n;
    /* prev: the new position of node j; old: its position before the increment */
    double prev[3], old[3];
    for (int i = 0; i < 3; i++) {
        old[i] = r->x[i];
        prev[i] = r->x[i] + (r->eq[i] >= 0 ? s * dq[i] : 0.0);
    }
    for (int j = 0; j < n; j++) {
        double *R = r->R + 9 * j;
        const double *x1 = r->x + 3 * (j + 1);
        double dx[3], ddx[3], v[3], dv[3], ph[3];
        for (int i = 0; i < 3; i++) {
            dx[i] = x1[i] - old[i];
            int I0 = 6 * j + i, I1 = 6 * (j + 1) + i;
            ddx[i] = (r->eq[I1] >= 0 ? dq[I1] : 0.0) - (r->eq[I0] >= 0 ? dq[I0] : 0.0);
            int Ip = 6 * j + 3 + i;
            ph[i] = r->eq[Ip] >= 0 ? s * dq[Ip] : 0.0;
        }
        for (int i = 0; i < 3; i++) {
            v[i] = R[i] * dx[0] + R[3 + i] * dx[1] + R[6 + i] * dx[2];
            dv[i] = R[i] * ddx[0] + R[3 + i] * ddx[1] + R[6 + i] * ddx[2];
        }
        double vp[3];
        bc_cross3(v, ph, vp);
        for (int i = 0; i < 3; i++)
            v[i] += s * dv[i] + vp[i];
        if (r->def.planar) {
            turn_about_d2(R, ph[1]);
        } else {
            double E[9], T[9];
            rod_expm(ph, E);
            rod_mul(R, E, T);
            memcpy(R, T, sizeof T);
        }
        /* x_j already moved (prev holds its new value); place x_{j+1} */
        double *xn = r->x + 3 * (j + 1);
        double nx[3];
        for (int i = 0; i < 3; i++)
            nx[i] = prev[i] + R[3 * i] * v[0] + R[3 * i + 1] * v[1] + R[3 * i + 2] * v[2];
        if (j == 0)
            for (int i = 0; i < 3; i++)
                r->x[i] = prev[i];
        for (int i = 0; i < 3; i++) {
            old[i] = xn[i];
            prev[i] = nx[i];
            xn[i] = nx[i];
        }
    }
}

void rod_step(bc_rod *r, const double *dq, double s)
{
    if (r->chords)
        rod_increment_chords(r, dq, s);
    else
        rod_increment(r, dq, s);
}

void rod_save(const bc_rod *r, double *xs, double *Rs)
{
    memcpy(xs, r->x, sizeof(double) * 3 * (size_t)(r->n + 1));
    memcpy(Rs, r->R, sizeof(double) * 9 * (size_t)r->n);
}

void rod_restore(bc_rod *r, const double *xs, const double *Rs)
{
    r->fresh = 0;
    memcpy(r->x, xs, sizeof(double) * 3 * (size_t)(r->n + 1));
    memcpy(r->R, Rs, sizeof(double) * 9 * (size_t)r->n);
}

/* ---------------------------------------------------------------- contact search */

static int cmp_cell(const void *pa, const void *pb)
{
    const rod_cell *a = pa, *b = pb;
    if (a->key != b->key)
        return a->key < b->key ? -1 : 1;
    return a->node < b->node ? -1 : (a->node > b->node);
}

static int64_t cell_key(int64_t cx, int64_t cy, int64_t cz)
{
    /* 21 bits per coordinate, offset to be nonnegative */
    const int64_t off = 1 << 20, mask = (1 << 21) - 1;
    return (((cx + off) & mask) << 42) | (((cy + off) & mask) << 21) | ((cz + off) & mask);
}

static int cmp_pair(const void *pa, const void *pb)
{
    const rod_pair *a = pa, *b = pb;
    if (a->k != b->k)
        return a->k < b->k ? -1 : 1;
    return a->i < b->i ? -1 : (a->i > b->i);
}

/* The nodes sorted by their cell of the given size (into c: r->cells for the contact
 * search, r->cells_swept for the swept test, each keeping its own last order).
 * From one search to the next few nodes change cells: the last order, re-keyed, is nearly
 * sorted, and an insertion sort finishes it in about n steps (qsort if it would take more
 * than 8 n moves). */
static void sort_cells(const bc_rod *r, rod_cell *c, double cell)
{
    int n1 = r->n + 1;
    for (int q = 0; q < n1; q++) {
        const double *xj = r->x + 3 * c[q].node;
        c[q].key = cell_key((int64_t)floor(xj[0] / cell), (int64_t)floor(xj[1] / cell),
                            (int64_t)floor(xj[2] / cell));
    }
    long moves = 0, budget = 8L * n1;
    for (int q = 1; q < n1 && moves <= budget; q++) {
        rod_cell v = c[q];
        int z = q;
        while (z > 0 && cmp_cell(&c[z - 1], &v) > 0 && moves <= budget) {
            c[z] = c[z - 1];
            z--;
            moves++;
        }
        c[z] = v;
    }
    if (moves > budget)
        qsort(c, (size_t)n1, sizeof(rod_cell), cmp_cell);
}

/* The first of the sorted nodes in the cell of this key. */
static int first_in_cell(const rod_cell *c, int n1, int64_t key)
{
    int lo = 0, hi = n1;
    while (lo < hi) {
        int mid = (lo + hi) / 2;
        if (c[mid].key < key)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

/* Nodes closer along the rod than this are neighbours, never contact candidates. */
static int contact_skip(const bc_rod *r)
{
    int skip = (int)ceil(BC_PI * r->a_max / r->h);
    return skip < 2 ? 2 : skip;
}

#define NEAR_MARGIN 0.25

/* Insertion-free search: sort nodes by cell, then scan the 27 neighbouring cells. */
int rod_contact_search(bc_rod *r)
{
    int n1 = r->n + 1;
    /* a node within 2a of a segment is within 2a + h of its first node; a margin of a */
    double a = r->a_max, cell = 3.0 * a + r->h;
    int skip = contact_skip(r);
    /* the state of the last search, unchanged: its candidates stand */
    if (r->search_valid && memcmp(r->xsearch, r->x, sizeof(double) * 3 * (size_t)n1) == 0)
        return r->search_changed;
    sort_cells(r, r->cells, cell);
    int old = r->npairs;
    int np = 0, overflow = 0;
    double lim2 = cell * cell;
    for (int j = 0; j < n1; j++) {
        const double *xj = r->x + 3 * j;
        int64_t cx = (int64_t)floor(xj[0] / cell), cy = (int64_t)floor(xj[1] / cell),
                cz = (int64_t)floor(xj[2] / cell);
        for (int dx = -1; dx <= 1; dx++)
            for (int dy = -1; dy <= 1; dy++) {
                /* the three cells along z are consecutive keys */
                int64_t k0 = cell_key(cx + dx, cy + dy, cz - 1),
                        k1 = cell_key(cx + dx, cy + dy, cz + 1);
                for (int q = first_in_cell(r->cells, n1, k0); q < n1 && r->cells[q].key <= k1;
                     q++) {
                    int k = r->cells[q].node;
                    if (k <= j + skip)
                        continue;
                    const double *xk = r->x + 3 * k;
                    double d2 = (xj[0] - xk[0]) * (xj[0] - xk[0]) +
                                (xj[1] - xk[1]) * (xj[1] - xk[1]) +
                                (xj[2] - xk[2]) * (xj[2] - xk[2]);
                    if (d2 >= lim2)
                        continue;
                    if (np >= r->cap_pairs) {
                        overflow = 1;
                        continue;
                    }
                    r->pairs[np].i = j;
                    r->pairs[np].k = k;
                    np++;
                }
            }
    }
    if (overflow)
        return bc_error(BC_ERR_NO_CONVERGENCE,
                        "self-contact: more than %d node pairs in contact (the rod has "
                        "collapsed onto itself)",
                        r->cap_pairs);
    if (np > 1)
        qsort(r->pairs, (size_t)np, sizeof(rod_pair), cmp_pair);
    r->npairs = np;
    (void)old;
    /* A candidate is near when one of its node pairs (i, k), (i, k+1), (i+1, k) is within
     * reach of the penalty: a node-to-line distance of 2a + 6 d0 (where penalty() starts)
     * and a margin of a/4 is a node-to-node distance of at most the root of that squared
     * plus (h/2)^2. Only near pairs go in the Hessian's pattern; one that comes within reach
     * between two searches is caught when Newton converges (pattern_misses, rod_solve.c).
     * The pattern needs rebuilding only when a near pair is not in it (pairs that move
     * apart stay, their terms zero). Without near pairs the Hessian keeps its band. */
    double reach_line = 2.0 * a - penalty_reach(r->contact_d0) + NEAR_MARGIN * a;
    double near2 = reach_line * reach_line + 0.25 * r->h * r->h;
    int q2 = 0, changed = 0;
    for (int q = 0; q < np; q++) {
        int i = r->pairs[q].i, k = r->pairs[q].k, near = 0;
        for (int t = 0; t < 3 && !near; t++) {
            int ii = i + (t == 2), kk = k + (t == 1);
            if (ii > r->n || kk > r->n)
                continue;
            const double *xi = r->x + 3 * ii, *xk = r->x + 3 * kk;
            double d2 = (xi[0] - xk[0]) * (xi[0] - xk[0]) + (xi[1] - xk[1]) * (xi[1] - xk[1]) +
                        (xi[2] - xk[2]) * (xi[2] - xk[2]);
            near = d2 < near2;
        }
        r->pair_near[q] = near;
        if (!near || changed)
            continue;
        while (q2 < r->pattern_pairs && cmp_pair(&r->pattern_list[q2], &r->pairs[q]) < 0)
            q2++;
        if (q2 >= r->pattern_pairs || cmp_pair(&r->pattern_list[q2], &r->pairs[q]) != 0)
            changed = 1;
    }
    memcpy(r->xsearch, r->x, sizeof(double) * 3 * (size_t)n1);
    r->search_valid = 1;
    r->search_changed = changed;
    return changed;
}

/* Did two distant parts pass through each other between x0 (a step's start) and now?
 * With the nodes moving in straight lines, the relative position of nodes j, k is
 * r(t) = r0 + t (r1 - r0): a pair whose path comes within 2a of each other inside the
 * step (t in (0, 1)) but is apart at its end has crossed, or grazed, another part
 * unseen: a tube that passes through another takes its nodes through its centerline.
 * Only pairs within 2a + 2 dmax at the end can have (dmax the largest node motion). */
int rod_contact_crossed(bc_rod *r, const double *x0)
{
    int n1 = r->n + 1;
    double a2 = 2.0 * r->a_max, dmax2 = 0;
    for (int j = 0; j < n1; j++) {
        const double *p = r->x + 3 * j, *q = x0 + 3 * j;
        double d2 = (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                    (p[2] - q[2]) * (p[2] - q[2]);
        dmax2 = fmax(dmax2, d2);
    }
    double reach = a2 + 2.0 * sqrt(dmax2);
    /* every distant pair starts a candidate reach apart (3a + h) or it would be one: a
     * motion under (a + h) / 2 brings none within 2a */
    if (2.0 * sqrt(dmax2) < r->a_min + r->h)
        return 0;
    int skip = contact_skip(r);
    const rod_cell *cs = r->cells_swept;
    sort_cells(r, r->cells_swept, reach);
    for (int j = 0; j < n1; j++) {
        const double *xj = r->x + 3 * j, *yj = x0 + 3 * j;
        int64_t cx = (int64_t)floor(xj[0] / reach), cy = (int64_t)floor(xj[1] / reach),
                cz = (int64_t)floor(xj[2] / reach);
        for (int dx = -1; dx <= 1; dx++)
            for (int dy = -1; dy <= 1; dy++) {
                /* the three cells along z are consecutive keys */
                int64_t k0 = cell_key(cx + dx, cy + dy, cz - 1),
                        k1 = cell_key(cx + dx, cy + dy, cz + 1);
                for (int q = first_in_cell(cs, n1, k0); q < n1 && cs[q].key <= k1; q++) {
                    int k = cs[q].node;
                    if (k <= j + skip)
                        continue;
                    const double *xk = r->x + 3 * k, *yk = x0 + 3 * k;
                    double r0[3], dr[3], rr = 0, rd = 0, r1 = 0;
                    for (int c = 0; c < 3; c++) {
                        r0[c] = yj[c] - yk[c];
                        dr[c] = (xj[c] - xk[c]) - r0[c];
                        rr += dr[c] * dr[c];
                        rd += r0[c] * dr[c];
                        r1 += (xj[c] - xk[c]) * (xj[c] - xk[c]);
                    }
                    double ajk = rod_radius(r, j) + rod_radius(r, k); /* their contact */
                    if (r1 >= reach * reach || r1 < ajk * ajk || !(rr > 0))
                        continue;
                    double t = -rd / rr;
                    if (t <= 0 || t >= 1)
                        continue;
                    double m2 = 0;
                    for (int c = 0; c < 3; c++)
                        m2 += (r0[c] + t * dr[c]) * (r0[c] + t * dr[c]);
                    if (m2 < ajk * ajk)
                        return 1;
                }
            }
    }
    return 0;
}

/* ---------------------------------------------------------------- pattern */

int rod_build_pattern(bc_rod *r)
{
    r->fresh = 0;
    r->search_changed = 0; /* the pattern holds the last search's near pairs */
    int neq = r->neq, nd = r->ndof;
    const int band = 8;
    /* the pattern's pairs: the near candidates (rod_contact_search) */
    int nu = 0;
    if (r->self_contact_on)
        for (int q = 0; q < r->npairs; q++)
            if (r->pair_near[q])
                r->pattern_list[nu++] = r->pairs[q];
    r->pattern_pairs = nu;
    /* the node blocks the pattern's pairs couple: {i, i+1} x {k, k+1} */
    int nb = 0;
    for (int q = 0; q < nu; q++)
        for (int di = 0; di < 2; di++)
            for (int dk = 0; dk < 2; dk++) {
                int i = r->pattern_list[q].i + di, k = r->pattern_list[q].k + dk;
                if (i > r->n || k > r->n || i >= k)
                    continue;
                r->blocks[nb].i = i;
                r->blocks[nb].k = k;
                nb++;
            }
    if (nb > 1)
        qsort(r->blocks, (size_t)nb, sizeof(rod_pair), cmp_pair);
    int u = 0;
    for (int q = 0; q < nb; q++)
        if (u == 0 || r->blocks[q].i != r->blocks[u - 1].i || r->blocks[q].k != r->blocks[u - 1].k)
            r->blocks[u++] = r->blocks[q];
    r->nblocks = nb = u;
    /* count, walking exactly as the fill below */
    size_t nnz = 0;
    int pq = 0;
    for (int J = 0; J < nd; J++) {
        if (r->eq[J] < 0)
            continue;
        int node = J % 6 < 3 ? J / 6 : -1;
        if (node >= 0) {
            while (pq < nb && r->blocks[pq].k < node)
                pq++;
            for (int q = pq; q < nb && r->blocks[q].k == node; q++)
                for (int c = 0; c < 3; c++)
                    nnz += r->eq[6 * r->blocks[q].i + c] >= 0;
        }
        for (int I = J - band < 0 ? 0 : J - band; I <= J; I++)
            nnz += r->eq[I] >= 0;
    }
    if (r->A)
        cholmod_free_sparse(&r->A, &r->cm);
    r->A = cholmod_allocate_sparse((size_t)neq, (size_t)neq, nnz, 1, 1, 1, CHOLMOD_REAL, &r->cm);
    if (!r->A)
        return bc_error(BC_ERR_NOMEM, "rod: out of memory for the Hessian (%zu entries)", nnz);
    int *Ap = r->A->p, *Ai = r->A->i;
    size_t k = 0;
    int col = 0;
    int q0 = 0;
    for (int J = 0; J < nd; J++) {
        if (r->eq[J] < 0)
            continue;
        Ap[col] = (int)k;
        int node = J % 6 < 3 ? J / 6 : -1;
        if (node >= 0) {
            while (q0 < nb && r->blocks[q0].k < node)
                q0++;
            for (int q = q0; q < nb && r->blocks[q].k == node; q++)
                for (int c = 0; c < 3; c++) {
                    int e = r->eq[6 * r->blocks[q].i + c];
                    if (e >= 0)
                        Ai[k++] = e;
                }
        }
        for (int I = J - band < 0 ? 0 : J - band; I <= J; I++)
            if (r->eq[I] >= 0)
                Ai[k++] = r->eq[I];
        col++;
    }
    Ap[col] = (int)k;
    r->analysed = 0;
    /* the sparse factor in AMD's order when contacts couple distant nodes (rod_sparse.c),
     * else the natural (banded) order, factored in a band of its own (rod_solve.c) */
    r->use_band = nb == 0;
    if (r->use_band) {
        int kd = 0;
        for (int c = 0; c < neq; c++)
            if (Ap[c + 1] > Ap[c] && c - Ai[Ap[c]] > kd)
                kd = c - Ai[Ap[c]];
        r->kd = kd;
        size_t need = ((size_t)kd + 1) * (size_t)(neq > 0 ? neq : 1);
        if (need > r->band_cap) {
            bc_free(r->band);
            bc_free(r->band_dinv);
            r->band = bc_malloc(need * sizeof(double));
            r->band_dinv = bc_malloc((size_t)(neq > 0 ? neq : 1) * sizeof(double));
            r->band_cap = r->band && r->band_dinv ? need : 0;
            if (!r->band_cap)
                return bc_error(BC_ERR_NOMEM, "rod: out of memory for the band (%zu)", need);
        }
    }
    /* where each segment's 9 x 9 block lands in A, and each interior node's 6 x 6 bending
     * block (the rotations of its two segments) */
    if (r->smap)
        for (int j = 0; j < r->n; j++)
            for (int a = 0; a < 9; a++)
                for (int b = 0; b < 9; b++)
                    r->smap[81 * j + 9 * a + b] = raw_position(r, 6 * j + a, 6 * j + b);
    if (r->bmap)
        for (int j = 1; j < r->n; j++)
            for (int a = 0; a < 6; a++)
                for (int b = 0; b < 6; b++)
                    r->bmap[36 * j + 6 * a + b] =
                        raw_position(r, a < 3 ? 6 * (j - 1) + 3 + a : 6 * j + a,
                                     b < 3 ? 6 * (j - 1) + 3 + b : 6 * j + b);

    /* the work vectors of the solves */
    if (r->rhs && r->rhs->nrow != (size_t)neq) {
        cholmod_free_dense(&r->rhs, &r->cm);
        cholmod_free_dense(&r->sol, &r->cm);
        if (r->corr)
            cholmod_free_dense(&r->corr, &r->cm);
    }
    if (!r->rhs) {
        r->rhs = cholmod_zeros((size_t)neq, 1, CHOLMOD_REAL, &r->cm);
        if (!r->rhs)
            return bc_error(BC_ERR_NOMEM, "rod: out of memory");
    }
    return BC_OK;
}

double rod_bend_element(const bc_rod *r, const double *Ra, const double *Rb, double l,
                        const double k0[3], double ks, double grad[6], double H[36])
{
    double G[3][6], cg[3], Q[9];
    rod_mulT(Ra, Rb, Q);
    double E = bend_local(r, Q, l, k0, ks, G, cg, H);
    for (int a = 0; a < 6; a++)
        grad[a] = cg[0] * G[0][a] + cg[1] * G[1][a] + cg[2] * G[2][a];
    return E;
}
