/* The Hessian's sparse L D L^T once self-contact couples distant nodes: SuiteSparse's AMD
 * for the order and its LDL (Davis 2005, the up-looking L D L^T with the elimination tree)
 * for the factor, no pivoting, so that D's signs are the Hessian's inertia (rod_solve.c).
 *
 * A holds the upper triangle over the equations (CSC, rod_build_pattern). Per pattern
 * (rod_sparse_analyse): the AMD order P of A + A^T, the upper triangle C of P A P^T as a
 * pattern with the position in C of every entry of A (map), and LDL's symbolic analysis of
 * C. Per factorisation: C's values copied through map, and ldl_numeric on C in its natural
 * order. Permuting by map costs one pass over A's entries, where CHOLMOD's simplicial
 * factor forms P A P^T by a transpose each time. The arrays grow only, so that a rebuilt
 * pattern of no larger size allocates nothing. */
#include "rod_internal.h"

#include "core/core.h"

#include <amd.h>
#include <ldl.h>
#include <string.h>

/* The arrays of a group to at least cnt elements each (growing only, all together); 0 on
 * failure (the old arrays kept). */
static int grow(void **p[], const size_t sz[], int np, size_t *cap, size_t cnt)
{
    if (cnt <= *cap)
        return 1;
    size_t nc = cnt > 2 * *cap ? cnt : 2 * *cap;
    for (int k = 0; k < np; k++) {
        void *q = bc_malloc(nc * sz[k]);
        if (!q)
            return 0;
        bc_free(*p[k]);
        *p[k] = q;
    }
    *cap = nc;
    return 1;
}

void rod_ldl_free(rod_ldl *f)
{
    void *arrays[] = {f->perm, f->pinv, f->Cp,      f->Ci, f->map, f->Cx, f->Lp, f->parent,
                      f->lnz,  f->flag, f->pattern, f->D,  f->Y,   f->Li, f->Lx};
    for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; i++)
        bc_free(arrays[i]);
    memset(f, 0, sizeof *f);
}

size_t rod_ldl_bytes(const rod_ldl *f)
{
    return f->ncap * (8 * sizeof(int) + 2 * sizeof(double)) +
           f->ccap * (2 * sizeof(int) + sizeof(double)) + f->lcap * (sizeof(int) + sizeof(double));
}

int rod_ldl_analyse(rod_ldl *f, int n, const int *Ap, const int *Ai)
{
    size_t nnz = (size_t)Ap[n];
    void **pn[] = {(void **)&f->perm,   (void **)&f->pinv, (void **)&f->Cp,   (void **)&f->Lp,
                   (void **)&f->parent, (void **)&f->lnz,  (void **)&f->flag, (void **)&f->pattern,
                   (void **)&f->D,      (void **)&f->Y};
    const size_t sn[] = {sizeof(int), sizeof(int), sizeof(int), sizeof(int),    sizeof(int),
                         sizeof(int), sizeof(int), sizeof(int), sizeof(double), sizeof(double)};
    void **pc[] = {(void **)&f->Ci, (void **)&f->map, (void **)&f->Cx};
    const size_t sc[] = {sizeof(int), sizeof(int), sizeof(double)};
    if (!grow(pn, sn, 10, &f->ncap, (size_t)n + 1) || !grow(pc, sc, 3, &f->ccap, nnz))
        return bc_error(BC_ERR_NOMEM, "rod: out of memory for the sparse factor (%d equations)", n);
    /* the fill-reducing order of A + A^T (AMD reads either triangle) */
    int st = amd_order(n, (int *)Ap, (int *)Ai, f->perm, NULL, NULL);
    if (st != AMD_OK && st != AMD_OK_BUT_JUMBLED)
        return bc_error(st == AMD_OUT_OF_MEMORY ? BC_ERR_NOMEM : BC_ERR_INVALID,
                        "rod: the AMD ordering failed (status %d%s)", st,
                        st == AMD_OUT_OF_MEMORY ? ", out of memory" : ", an invalid pattern");
    for (int k = 0; k < n; k++)
        f->pinv[f->perm[k]] = k;
    /* C = upper triangle of P A P^T: entry (i, j) of A goes to column max(pi, pj) */
    int *cnt = f->flag; /* scratch */
    memset(cnt, 0, sizeof(int) * (size_t)(n + 1));
    for (int j = 0; j < n; j++)
        for (int q = Ap[j]; q < Ap[j + 1]; q++) {
            int pi = f->pinv[Ai[q]], pj = f->pinv[j];
            cnt[pi > pj ? pi : pj]++;
        }
    f->Cp[0] = 0;
    for (int k = 0; k < n; k++)
        f->Cp[k + 1] = f->Cp[k] + cnt[k];
    memcpy(cnt, f->Cp, sizeof(int) * (size_t)n);
    for (int j = 0; j < n; j++)
        for (int q = Ap[j]; q < Ap[j + 1]; q++) {
            int pi = f->pinv[Ai[q]], pj = f->pinv[j];
            int col = pi > pj ? pi : pj, row = pi > pj ? pj : pi;
            int pos = cnt[col]++;
            f->Ci[pos] = row;
            f->map[q] = pos;
        }
    ldl_symbolic(n, f->Cp, f->Ci, f->Lp, f->parent, f->lnz, f->flag, NULL, NULL);
    size_t lnz = (size_t)f->Lp[n];
    void **pl[] = {(void **)&f->Li, (void **)&f->Lx};
    const size_t sl[] = {sizeof(int), sizeof(double)};
    if (!grow(pl, sl, 2, &f->lcap, lnz))
        return bc_error(BC_ERR_NOMEM, "rod: out of memory for the sparse factor (%zu entries)",
                        lnz);
    f->n = n;
    return BC_OK;
}

int rod_ldl_factor(rod_ldl *f, const int *Ap, const double *Ax, int *negative)
{
    int n = f->n;
    size_t nnz = (size_t)Ap[n];
    for (size_t q = 0; q < nnz; q++)
        f->Cx[f->map[q]] = Ax[q];
    int k = ldl_numeric(n, f->Cp, f->Ci, f->Cx, f->Lp, f->parent, f->lnz, f->Li, f->Lx, f->D, f->Y,
                        f->pattern, f->flag, NULL, NULL);
    if (k != n)
        return bc_error(BC_ERR_SINGULAR, "rod: singular Hessian (zero pivot at %d of %d)", k, n);
    int neg = 0;
    for (int j = 0; j < n; j++)
        neg += f->D[j] < 0;
    *negative = neg;
    return BC_OK;
}

void rod_ldl_solve(rod_ldl *f, const double *b, double *x)
{
    int n = f->n;
    double *y = f->Y;
    for (int k = 0; k < n; k++)
        y[k] = b[f->perm[k]];
    ldl_lsolve(n, y, f->Lp, f->Li, f->Lx);
    ldl_dsolve(n, y, f->D);
    ldl_ltsolve(n, y, f->Lp, f->Li, f->Lx);
    for (int k = 0; k < n; k++)
        x[f->perm[k]] = y[k];
}

void rod_sparse_free(bc_rod *r) { rod_ldl_free(&r->ldl); }

size_t rod_sparse_bytes(const bc_rod *r) { return rod_ldl_bytes(&r->ldl); }

int rod_sparse_analyse(bc_rod *r)
{
    return rod_ldl_analyse(&r->ldl, (int)r->A->ncol, r->A->p, r->A->i);
}

int rod_sparse_factor(bc_rod *r) { return rod_ldl_factor(&r->ldl, r->A->p, r->A->x, &r->negative); }

void rod_sparse_solve(bc_rod *r, const double *b, double *x) { rod_ldl_solve(&r->ldl, b, x); }
