/* The rod engine's exact Hessian against central differences of its gradient, for the tests
 * that include the engine's internals (rod/rod_internal.h): the state moved off equilibrium
 * by a fixed pseudo-random increment of size `offset` (sin(1.7 I + 0.4) on each free DOF),
 * then |H - sym(dg/dq)| over max|H| with steps of 1e-6, the differences' DOFs moved by
 * rod_increment and restored. Returns that ratio (NaN out of memory); *hmax the largest |H|. */
#ifndef BC_TEST_ROD_HESSIAN_FD_H
#define BC_TEST_ROD_HESSIAN_FD_H

#include "bubblecast/rod.h"
#include "rod/rod_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static double rod_hessian_fd_error(bc_rod *r, double offset, double *hmax_out)
{
    int nd = r->ndof, ne = r->neq, nx = 3 * (r->n + 1), nR = 9 * r->n;
    double *dq = calloc((size_t)nd, sizeof(double)), *gp = calloc((size_t)nd, sizeof(double)),
           *gm = calloc((size_t)nd, sizeof(double)),
           *H = calloc((size_t)ne * (size_t)ne, sizeof(double)),
           *F = calloc((size_t)ne * (size_t)ne, sizeof(double)),
           *x0 = malloc(sizeof(double) * (size_t)nx), *R0 = malloc(sizeof(double) * (size_t)nR);
    double result = NAN;
    if (dq && gp && gm && H && F && x0 && R0) {
        for (int I = 0; I < nd; I++)
            dq[I] = r->eq[I] >= 0 ? offset * sin(1.7 * I + 0.4) : 0.0;
        rod_increment(r, dq, 1.0);
        rod_apply_held(r);
        rod_assemble(r, gp, 1, NULL);
        const int *Ap = r->A->p, *Ai = r->A->i;
        const double *Ax = r->A->x;
        for (int c = 0; c < ne; c++)
            for (int q = Ap[c]; q < Ap[c + 1]; q++) {
                H[(size_t)Ai[q] * ne + c] += Ax[q];
                if (Ai[q] != c)
                    H[(size_t)c * ne + Ai[q]] += Ax[q];
            }
        memcpy(x0, r->x, sizeof(double) * (size_t)nx);
        memcpy(R0, r->R, sizeof(double) * (size_t)nR);
        const double e = 1e-6;
        for (int J = 0; J < nd; J++) {
            if (r->eq[J] < 0)
                continue;
            memset(dq, 0, sizeof(double) * (size_t)nd);
            dq[J] = 1;
            for (int side = 0; side < 2; side++) {
                rod_increment(r, dq, side ? -e : e);
                rod_assemble(r, side ? gm : gp, 0, NULL);
                memcpy(r->x, x0, sizeof(double) * (size_t)nx);
                memcpy(r->R, R0, sizeof(double) * (size_t)nR);
            }
            for (int I = 0; I < nd; I++)
                if (r->eq[I] >= 0)
                    F[(size_t)r->eq[I] * ne + r->eq[J]] = (gp[I] - gm[I]) / (2 * e);
        }
        double hmax = 0, err = 0;
        for (int i = 0; i < ne * ne; i++)
            hmax = fmax(hmax, fabs(H[i]));
        for (int i = 0; i < ne; i++)
            for (int j = 0; j < ne; j++) {
                double fs = 0.5 * (F[(size_t)i * ne + j] + F[(size_t)j * ne + i]);
                err = fmax(err, fabs(fs - H[(size_t)i * ne + j]));
            }
        if (hmax_out)
            *hmax_out = hmax;
        result = err / hmax;
    }
    free(dq), free(gp), free(gm), free(H), free(F), free(x0), free(R0);
    return result;
}

#endif
