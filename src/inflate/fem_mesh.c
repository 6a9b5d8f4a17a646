/* The mapped mesh of the half cross-section and its numbering.
 *
 * Map: (psi, s) in [0, pi] x [0, 1] -> r = R - s h(psi), X = r sin psi, Y = r cos psi, so
 * s = 0 is the outer surface and s = 1 the void's. Nodes sit exactly on both surfaces and on
 * the rays; the biquadratic (Q9) elements are isoparametric, so the discrete boundaries are
 * piecewise quadratic interpolants of the true ones (geometric error O(d^3) for an element
 * size d).
 *
 * Angular grading. The element edges psi_j equidistribute the density
 *     rho(psi) = (h_max / h(psi))^g,
 * so thin walls get elements of proportionally smaller angle (g = 1: angle ~ thickness).
 * A uniform annulus gets a uniform mesh, whose up-down symmetry keeps it from bending.
 * Layers are uniform in s: every ray has the same number of element layers, the
 * membrane as many as the base.
 *
 * Numbering. The banded block holds the displacements and element pressures, node line by
 * node line along psi (the lines are short: 2 n_s + 1 nodes), with the pressures of each
 * column of elements after its middle line. The half-bandwidth is then about two lines plus
 * one column of pressures, independent of the number of elements along psi. Removed:
 * u_x on the symmetry line (psi = 0 and pi) and u_y of the bottom outer node (the vertical
 * translation; see fem.c for why this fixes the axis). */
#include "fem_internal.h"

#include "core/core.h"

#include <math.h>
#include <string.h>

#define DENSITY_SAMPLES 4096

/* 1D quadratic Lagrange basis on [-1, 1] at nodes -1, 0, 1, and its derivative. */
static void lagrange2(double t, double l[3], double dl[3])
{
    l[0] = 0.5 * t * (t - 1.0);
    l[1] = 1.0 - t * t;
    l[2] = 0.5 * t * (t + 1.0);
    dl[0] = t - 0.5;
    dl[1] = -2.0 * t;
    dl[2] = t + 0.5;
}

static const double gauss_x[3] = {-0.77459666924148337704, 0.0, 0.77459666924148337704};
static const double gauss_w[3] = {0.55555555555555555556, 0.88888888888888888889,
                                  0.55555555555555555556};

/* Element edges psi_j, j = 0..ne_psi, by equidistribution of rho on a fine table.
 * Returns 1 for a uniform wall (uniform edges). */
static int angular_edges(const bc_fem *f, double *edge)
{
    int n = f->ne_psi;
    const bc_profile *p = &f->profile;
    double hmax = 0, hmin = INFINITY;
    for (int i = 0; i < p->n; i++) {
        hmax = fmax(hmax, p->h[i]);
        hmin = fmin(hmin, p->h[i]);
    }
    if (f->def.grading == 0 || hmax == hmin) {
        for (int j = 0; j <= n; j++)
            edge[j] = BC_PI * j / n;
        return hmax == hmin;
    }
    static _Thread_local double cum[DENSITY_SAMPLES + 1];
    double dpsi = BC_PI / DENSITY_SAMPLES;
    double prev = pow(hmax / bc_profile_thickness(p, 0.0), f->def.grading);
    cum[0] = 0;
    for (int m = 1; m <= DENSITY_SAMPLES; m++) {
        double psi = m == DENSITY_SAMPLES ? BC_PI : m * dpsi;
        double rho = pow(hmax / bc_profile_thickness(p, psi), f->def.grading);
        cum[m] = cum[m - 1] + 0.5 * (prev + rho) * dpsi;
        prev = rho;
    }
    edge[0] = 0;
    edge[n] = BC_PI;
    int m = 0;
    for (int j = 1; j < n; j++) {
        double target = cum[DENSITY_SAMPLES] * j / n;
        while (m < DENSITY_SAMPLES - 1 && cum[m + 1] < target)
            m++;
        double t = (target - cum[m]) / (cum[m + 1] - cum[m]);
        edge[j] = (m + t) * dpsi;
    }
    return 0;
}

int bc_fem__mesh(bc_fem *f)
{
    int ne_psi = f->ne_psi, ne_s = f->ne_s;
    int ni = f->ni, nk = f->nk;
    double R = f->radius;
    const bc_profile *p = &f->profile;

    double *edge = f->work; /* ne_psi + 1 entries; the work array is larger */
    int uniform = angular_edges(f, edge);
    for (int j = 0; j < ne_psi; j++) {
        f->psi_node[2 * j] = edge[j];
        f->psi_node[2 * j + 1] = 0.5 * (edge[j] + edge[j + 1]);
    }
    f->psi_node[ni - 1] = BC_PI;

    f->h_min = INFINITY;
    for (int i = 0; i < ni; i++) {
        double psi = f->psi_node[i];
        double h = bc_profile_thickness(p, psi) / R;
        if (!(h > 0 && h < 1))
            return bc_error(BC_ERR_INVALID,
                            "fem: wall thickness %g m at psi = %g rad: must be in (0, %g) m", h * R,
                            psi, R);
        f->h_min = fmin(f->h_min, h);
        double sn = (i == 0 || i == ni - 1) ? 0.0 : sin(psi), cs = cos(psi);
        for (int k = 0; k < nk; k++) {
            double r = 1.0 - h * k / (nk - 1);
            f->X[i * nk + k] = r * sn;
            f->Y[i * nk + k] = r * cs;
        }
    }
    /* A uniform wall gets a mesh exactly symmetric about the horizontal (to the last bit),
     * so that nothing but the round-off of the solve can bend it. */
    if (uniform)
        for (int i = ni / 2 + 1; i < ni; i++)
            for (int k = 0; k < nk; k++) {
                f->X[i * nk + k] = f->X[(ni - 1 - i) * nk + k];
                f->Y[i * nk + k] = -f->Y[(ni - 1 - i) * nk + k];
            }
    if (uniform)
        for (int k = 0; k < nk; k++)
            f->Y[(ni / 2) * nk + k] = 0.0;

    /* Connectivity, quadrature data and the pressure basis. */
    f->solid_area = 0;
    for (int j = 0; j < ne_psi; j++)
        for (int m = 0; m < ne_s; m++) {
            int e = j * ne_s + m;
            int *c = f->conn + 9 * e;
            for (int kk = 0; kk < 3; kk++)
                for (int ii = 0; ii < 3; ii++)
                    c[3 * kk + ii] = (2 * j + ii) * nk + (2 * m + kk);
            double area = 0, xc = 0, yc = 0, xg[BC_FEM_GP], yg[BC_FEM_GP];
            for (int gk = 0; gk < 3; gk++)
                for (int gi = 0; gi < 3; gi++) {
                    int g = 3 * gk + gi;
                    double lx[3], dlx[3], ly[3], dly[3];
                    lagrange2(gauss_x[gi], lx, dlx);
                    lagrange2(gauss_x[gk], ly, dly);
                    double dn[9][2], nv[9];
                    double j00 = 0, j01 = 0, j10 = 0, j11 = 0, x = 0, y = 0;
                    for (int kk = 0; kk < 3; kk++)
                        for (int ii = 0; ii < 3; ii++) {
                            int a = 3 * kk + ii;
                            nv[a] = lx[ii] * ly[kk];
                            dn[a][0] = dlx[ii] * ly[kk];
                            dn[a][1] = lx[ii] * dly[kk];
                            double Xa = f->X[c[a]], Ya = f->Y[c[a]];
                            j00 += Xa * dn[a][0];
                            j01 += Xa * dn[a][1];
                            j10 += Ya * dn[a][0];
                            j11 += Ya * dn[a][1];
                            x += Xa * nv[a];
                            y += Ya * nv[a];
                        }
                    /* The map turns the orientation (psi clockwise, s inwards): det < 0
                     * for every valid element. */
                    double det = j00 * j11 - j01 * j10;
                    if (!(det < 0))
                        return bc_error(BC_ERR_INVALID,
                                        "fem: element %d (psi %g..%g rad) is degenerate: the "
                                        "profile varies too fast for %d elements along psi",
                                        e, edge[j], edge[j + 1], ne_psi);
                    double w = gauss_w[gi] * gauss_w[gk] * fabs(det);
                    for (int a = 0; a < 9; a++)
                        f->nq[g][a] = nv[a];
                    double *d = f->dndx + (size_t)(9 * e + g) * 18;
                    for (int a = 0; a < 9; a++) {
                        /* [dN/dX dN/dY] = [dN/dxi dN/deta] J^-1 */
                        d[2 * a] = (dn[a][0] * j11 - dn[a][1] * j10) / det;
                        d[2 * a + 1] = (-dn[a][0] * j01 + dn[a][1] * j00) / det;
                    }
                    f->wdet[9 * e + g] = w;
                    xg[g] = x;
                    yg[g] = y;
                    area += w;
                    xc += w * x;
                    yc += w * y;
                }
            xc /= area;
            yc /= area;
            double he = sqrt(area);
            for (int g = 0; g < BC_FEM_GP; g++) {
                double *ph = f->phi + (size_t)(9 * e + g) * 3;
                ph[0] = 1.0;
                ph[1] = (xg[g] - xc) / he;
                ph[2] = (yg[g] - yc) / he;
            }
            f->solid_area += area;
        }

    /* The reference void (half): -int x dy along the inner surface, psi increasing. */
    f->void_area = 0;
    for (int j = 0; j < ne_psi; j++) {
        int n0 = (2 * j) * nk + nk - 1;
        for (int g = 0; g < 3; g++) {
            double l[3], dl[3];
            lagrange2(gauss_x[g], l, dl);
            double x = 0, dy = 0;
            for (int a = 0; a < 3; a++) {
                x += l[a] * f->X[n0 + a * nk];
                dy += dl[a] * f->Y[n0 + a * nk];
            }
            f->void_area -= gauss_w[g] * x * dy;
        }
    }

    /* Numbering of the banded block. */
    int nb = 0;
    for (int i = 0; i < ni; i++) {
        for (int k = 0; k < nk; k++) {
            int n = i * nk + k;
            int on_axis = (i == 0 || i == ni - 1);
            int gauge = (i == ni - 1 && k == 0);
            f->eq[f->iu + 2 * n] = on_axis ? BC_FEM_FIXED : nb++;
            f->eq[f->iu + 2 * n + 1] = gauge ? BC_FEM_FIXED : nb++;
        }
        if (i % 2 == 1) {
            int j = i / 2;
            for (int m = 0; m < ne_s; m++)
                for (int q = 0; q < BC_FEM_NP; q++)
                    f->eq[f->ip + 3 * (j * ne_s + m) + q] = nb++;
        }
    }
    f->nb = nb;
    for (int i = 0; i < f->ip + 3 * f->ne; i++)
        if (f->eq[i] >= 0)
            f->state_of[f->eq[i]] = i;

    int bw = 0;
    for (int e = 0; e < f->ne; e++) {
        int lo = nb, hi = -1;
        for (int a = 0; a < 9; a++)
            for (int c = 0; c < 2; c++) {
                int q = f->eq[f->iu + 2 * f->conn[9 * e + a] + c];
                if (q >= 0) {
                    lo = q < lo ? q : lo;
                    hi = q > hi ? q : hi;
                }
            }
        for (int q = 0; q < BC_FEM_NP; q++) {
            int r = f->eq[f->ip + 3 * e + q];
            lo = r < lo ? r : lo;
            hi = r > hi ? r : hi;
        }
        bw = hi - lo > bw ? hi - lo : bw;
    }
    f->kl = f->ku = bw;
    f->ld_asm = 2 * bw + 1;
    f->ldab = 3 * bw + 1;

    /* Arc-length weights: rms displacement, lambda0, kappa R, P R / (G h_min). */
    int nfree = 0;
    for (int i = 0; i < 2 * f->nn; i++)
        nfree += f->eq[f->iu + i] >= 0;
    for (int i = 0; i < f->ns; i++)
        f->weight[i] = 0;
    for (int i = 0; i < 2 * f->nn; i++)
        f->weight[f->iu + i] = f->eq[f->iu + i] >= 0 ? 1.0 / nfree : 0.0;
    f->weight[f->il] = f->stretch_free ? 1.0 : 0.0;
    f->weight[f->ik] = f->kappa_free ? 1.0 : 0.0;
    f->p_weight = 1.0 / (f->h_min * f->h_min);
    f->weight[f->iP] = f->p_weight;
    return BC_OK;
}
