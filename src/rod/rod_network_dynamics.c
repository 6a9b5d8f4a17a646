/* The motion of a network (rod.h, "Networks"): every branch in one system, stepped by the
 * single rod's backward Euler (rod_dynamics.c) with one Newton over all the branches.
 *
 * Each branch is a rod of the engine (a twin of the static branch) whose start, for a child,
 * is free; the junctions are written into the joint system:
 *   - a child's first node is its parent's last: one node, whose lumped mass, weight and
 *     drag are the sums of the two halves that meet there, and whose three equations are
 *     the junction's force balance;
 *   - a junction frame F at the tip of each branch that carries others, with two half-cell
 *     bending terms: the parent's last segment frame to F over h_p / 2 (against the
 *     parent's natural measure at its end), and F Q_c to the child's first segment frame
 *     over h_c / 2 (Q_c the child's offset, against the child's natural measure at its
 *     start). That is the statics' half-cell clamp with the clamp set free, so that a
 *     junction is second order in h as a clamp is. F has no inertia: its three equations
 *     are the junction's moment balance.
 * A junction therefore transmits force and moment exactly, to Newton's tolerance, at every
 * step. A rotation of F, F exp([theta]), turns the child's clamp frame F Q_c by Q_c^T theta
 * in its own components, so the child's term enters theta's rows as Q_c g and Q_c H Q_c^T.
 *
 * The joint system's Hessian is the sum of the branches' (each assembled by the engine over
 * its own equations, then mapped) and the junctions' blocks; it is no longer banded, and
 * is factored by the engine's sparse L D L^T (AMD's order, LDL) on a pattern built once.
 * The motion starts from the network's equilibrium by Gauss-Seidel (rod_network.c), which
 * the joint system, whose junction differs from Gauss-Seidel's by O(h^2), first corrects by
 * a static Newton. */
#include "rod_internal.h"

#include "core/core.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct rod_net_dyn {
    bc_rod **rod;       /* the twins [n] */
    int **gq;           /* raw DOF of twin k -> joint equation, -1 held [n][ndof_k] */
    int **pos;          /* position in Ax of each entry of twin k's Hessian [n][nnz_k] */
    int *jeq;           /* first equation of the junction frame at branch k's tip, -1 [n] */
    double *F, *F0;     /* the junction frames [9 n], at the step's start */
    int neq;            /* joint equations */
    int *Ap, *Ai;       /* upper triangle, CSC [neq + 1], [nnz] */
    double *Ax;         /* its values */
    double *g, *d;      /* joint gradient and increment [neq] */
    double *raw;        /* a twin's raw increment [largest ndof] */
    unsigned char *rot; /* 1: the equation is a rotation [neq] */
    rod_ldl ldl;
    double t, step, dtmin, dtmax;
    double fs, L, tol, floor;
    int max_it;
    double junction_energy;
};

void rod_network_dynamics_free(bc_rod_network *net)
{
    rod_net_dyn *nd = net ? net->dyn : NULL;
    if (!nd)
        return;
    for (int k = 0; k < net->n; k++) {
        bc_rod_destroy(nd->rod ? nd->rod[k] : NULL);
        if (nd->gq)
            bc_free(nd->gq[k]);
        if (nd->pos)
            bc_free(nd->pos[k]);
    }
    bc_free(nd->rod);
    bc_free(nd->gq);
    bc_free(nd->pos);
    bc_free(nd->jeq);
    bc_free(nd->F);
    bc_free(nd->F0);
    bc_free(nd->Ap);
    bc_free(nd->Ai);
    bc_free(nd->Ax);
    bc_free(nd->g);
    bc_free(nd->d);
    bc_free(nd->raw);
    bc_free(nd->rot);
    rod_ldl_free(&nd->ldl);
    bc_free(nd);
    net->dyn = NULL;
}

/* ---------------------------------------------------------------- the joint pattern */

typedef struct entry {
    int i, j; /* row <= column */
} entry;

static int cmp_entry(const void *pa, const void *pb)
{
    const entry *a = pa, *b = pb;
    if (a->j != b->j)
        return a->j < b->j ? -1 : 1;
    return (a->i > b->i) - (a->i < b->i);
}

static void put(entry *e, size_t *m, int a, int b)
{
    if (a < 0 || b < 0)
        return;
    e[*m].i = a < b ? a : b;
    e[*m].j = a < b ? b : a;
    (*m)++;
}

/* The position of (row, column) in the upper triangle, or -1. */
static int find(const rod_net_dyn *nd, int a, int b)
{
    int i = a < b ? a : b, j = a < b ? b : a;
    int lo = nd->Ap[j], hi = nd->Ap[j + 1] - 1;
    while (lo <= hi) {
        int mid = (lo + hi) / 2;
        if (nd->Ai[mid] == i)
            return mid;
        if (nd->Ai[mid] < i)
            lo = mid + 1;
        else
            hi = mid - 1;
    }
    return -1;
}

/* The three joint equations of raw DOFs I0.. of twin k. */
static void eqs3(const rod_net_dyn *nd, int k, int I0, int e[3])
{
    for (int i = 0; i < 3; i++)
        e[i] = nd->gq[k][I0 + i];
}

static int build_pattern(bc_rod_network *net)
{
    rod_net_dyn *nd = net->dyn;
    int n = net->n;
    size_t cap = 0;
    for (int k = 0; k < n; k++)
        cap += (size_t)((const int *)nd->rod[k]->A->p)[nd->rod[k]->A->ncol];
    cap += 45 * (size_t)n; /* junction blocks: 6 per parent's F and last frame, 15 a child */
    entry *e = bc_malloc(cap * sizeof *e);
    int *e2r = NULL;
    if (!e)
        return bc_error(BC_ERR_NOMEM, "rod network dynamics: out of memory for the pattern");
    size_t m = 0;
    for (int k = 0; k < n; k++) {
        bc_rod *r = nd->rod[k];
        bc_free(e2r);
        e2r = bc_malloc(sizeof(int) * (size_t)(r->neq > 0 ? r->neq : 1));
        if (!e2r) {
            bc_free(e);
            return bc_error(BC_ERR_NOMEM, "rod network dynamics: out of memory for the pattern");
        }
        for (int I = 0; I < r->ndof; I++)
            if (r->eq[I] >= 0)
                e2r[r->eq[I]] = I;
        const int *Ap = r->A->p, *Ai = r->A->i;
        for (int c = 0; c < (int)r->A->ncol; c++)
            for (int q = Ap[c]; q < Ap[c + 1]; q++)
                put(e, &m, nd->gq[k][e2r[Ai[q]]], nd->gq[k][e2r[c]]);
    }
    bc_free(e2r);
    for (int p = 0; p < n; p++) {
        if (nd->jeq[p] < 0)
            continue;
        int J[3] = {nd->jeq[p], nd->jeq[p] + 1, nd->jeq[p] + 2}, P[3];
        eqs3(nd, p, 6 * (nd->rod[p]->n - 1) + 3, P);
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) {
                put(e, &m, J[a], J[b]);
                put(e, &m, J[a], P[b]);
            }
        for (int c = p + 1; c < n; c++) {
            if (net->parent[c] != p)
                continue;
            int C[3];
            eqs3(nd, c, 3, C);
            for (int a = 0; a < 3; a++)
                for (int b = 0; b < 3; b++)
                    put(e, &m, J[a], C[b]);
        }
    }
    qsort(e, m, sizeof *e, cmp_entry);
    size_t u = 0;
    for (size_t q = 0; q < m; q++)
        if (u == 0 || e[q].i != e[u - 1].i || e[q].j != e[u - 1].j)
            e[u++] = e[q];
    nd->Ap = bc_calloc((size_t)nd->neq + 1, sizeof(int));
    nd->Ai = bc_malloc(sizeof(int) * (u > 0 ? u : 1));
    nd->Ax = bc_calloc(u > 0 ? u : 1, sizeof(double));
    if (!nd->Ap || !nd->Ai || !nd->Ax) {
        bc_free(e);
        return bc_error(BC_ERR_NOMEM, "rod network dynamics: out of memory for the pattern");
    }
    for (size_t q = 0; q < u; q++) {
        nd->Ap[e[q].j + 1]++;
        nd->Ai[q] = e[q].i;
    }
    for (int j = 0; j < nd->neq; j++)
        nd->Ap[j + 1] += nd->Ap[j];
    bc_free(e);
    /* where each twin's entries land */
    for (int k = 0; k < n; k++) {
        bc_rod *r = nd->rod[k];
        const int *Ap = r->A->p, *Ai = r->A->i;
        int nnz = Ap[r->A->ncol];
        nd->pos[k] = bc_malloc(sizeof(int) * (size_t)(nnz > 0 ? nnz : 1));
        int *inv = bc_malloc(sizeof(int) * (size_t)(r->neq > 0 ? r->neq : 1));
        if (!nd->pos[k] || !inv) {
            bc_free(inv);
            return bc_error(BC_ERR_NOMEM, "rod network dynamics: out of memory for the pattern");
        }
        for (int I = 0; I < r->ndof; I++)
            if (r->eq[I] >= 0)
                inv[r->eq[I]] = nd->gq[k][I];
        for (int c = 0; c < (int)r->A->ncol; c++)
            for (int q = Ap[c]; q < Ap[c + 1]; q++)
                nd->pos[k][q] = find(nd, inv[Ai[q]], inv[c]);
        bc_free(inv);
    }
    return rod_ldl_analyse(&nd->ldl, nd->neq, nd->Ap, nd->Ai);
}

/* ---------------------------------------------------------------- assembly */

/* Add the 3 x 3 block M (row-major) at joint rows I, columns J: the upper triangle's
 * entries only (a block and its mirror both passed fill each entry once). */
static void add_block(rod_net_dyn *nd, const int I[3], const int J[3], const double *M, int ldm)
{
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) {
            if (I[a] < 0 || J[b] < 0 || I[a] > J[b])
                continue;
            int q = find(nd, I[a], J[b]);
            if (q >= 0)
                nd->Ax[q] += M[a * ldm + b];
        }
}

/* The junction at branch p's tip: its terms' energy, into g and (want_hess) Ax. */
static double junction_terms(bc_rod_network *net, int p, int want_hess)
{
    rod_net_dyn *nd = net->dyn;
    bc_rod *rp = nd->rod[p];
    const double *F = nd->F + 9 * p;
    int J[3] = {nd->jeq[p], nd->jeq[p] + 1, nd->jeq[p] + 2}, P[3];
    eqs3(nd, p, 6 * (rp->n - 1) + 3, P);
    double gr[6], H[36], E;
    E = rod_bend_element(rp, rp->R + 9 * (rp->n - 1), F, 0.5 * rp->h, rp->k0_end + 3,
                         rp->kprof ? rp->kprof[rp->n] : 1.0, gr, want_hess ? H : NULL);
    for (int i = 0; i < 3; i++) {
        if (P[i] >= 0)
            nd->g[P[i]] += gr[i];
        nd->g[J[i]] += gr[3 + i];
    }
    if (want_hess) {
        add_block(nd, P, P, H, 6);
        add_block(nd, P, J, H + 3, 6);
        add_block(nd, J, P, H + 18, 6);
        add_block(nd, J, J, H + 21, 6);
    }
    for (int c = p + 1; c < net->n; c++) {
        if (net->parent[c] != p)
            continue;
        bc_rod *rc = nd->rod[c];
        const double *Q = net->offset + 9 * c;
        double Ra[9];
        rod_mul(F, Q, Ra);
        E += rod_bend_element(rc, Ra, rc->R, 0.5 * rc->h, rc->k0_end,
                              rc->kprof ? rc->kprof[0] : 1.0, gr, want_hess ? H : NULL);
        int C[3];
        eqs3(nd, c, 3, C);
        /* phi_a = Q^T theta: theta's rows take Q g_a, Q H_aa Q^T, Q H_ab */
        for (int i = 0; i < 3; i++) {
            nd->g[J[i]] += Q[3 * i] * gr[0] + Q[3 * i + 1] * gr[1] + Q[3 * i + 2] * gr[2];
            if (C[i] >= 0)
                nd->g[C[i]] += gr[3 + i];
        }
        if (want_hess) {
            double Haa[9], Hab[9], T[9], Hjj[9], Hjc[9], Hcj[9], Hcc[9];
            for (int a = 0; a < 3; a++)
                for (int b = 0; b < 3; b++) {
                    Haa[3 * a + b] = H[6 * a + b];
                    Hab[3 * a + b] = H[6 * a + 3 + b];
                    Hcc[3 * a + b] = H[6 * (3 + a) + 3 + b];
                }
            rod_mul(Q, Haa, T);
            for (int a = 0; a < 3; a++) /* T Q^T */
                for (int b = 0; b < 3; b++)
                    Hjj[3 * a + b] = T[3 * a] * Q[3 * b] + T[3 * a + 1] * Q[3 * b + 1] +
                                     T[3 * a + 2] * Q[3 * b + 2];
            rod_mul(Q, Hab, Hjc);
            for (int a = 0; a < 3; a++)
                for (int b = 0; b < 3; b++)
                    Hcj[3 * a + b] = Hjc[3 * b + a];
            add_block(nd, J, J, Hjj, 3);
            add_block(nd, J, C, Hjc, 3);
            add_block(nd, C, J, Hcj, 3);
            add_block(nd, C, C, Hcc, 3);
        }
    }
    return E;
}

/* The joint gradient into nd->g, with want_hess the Hessian into nd->Ax; the scaled
 * residual returned, the total (incremental) potential in *energy. */
static double joint_assemble(bc_rod_network *net, int want_hess, double *energy)
{
    rod_net_dyn *nd = net->dyn;
    memset(nd->g, 0, sizeof(double) * (size_t)nd->neq);
    if (want_hess)
        memset(nd->Ax, 0, sizeof(double) * (size_t)nd->Ap[nd->neq]);
    double E = 0;
    for (int k = 0; k < net->n; k++) {
        bc_rod *r = nd->rod[k];
        E += rod_assemble(r, r->g, want_hess, NULL);
        const int *gq = nd->gq[k];
        for (int I = 0; I < r->ndof; I++)
            if (gq[I] >= 0)
                nd->g[gq[I]] += r->g[I];
        if (want_hess) {
            const double *x = r->A->x;
            int nnz = ((const int *)r->A->p)[r->A->ncol];
            for (int q = 0; q < nnz; q++)
                if (nd->pos[k][q] >= 0)
                    nd->Ax[nd->pos[k][q]] += x[q];
        }
    }
    double Ej = 0;
    for (int p = 0; p < net->n; p++)
        if (nd->jeq[p] >= 0)
            Ej += junction_terms(net, p, want_hess);
    nd->junction_energy = Ej;
    if (energy)
        *energy = E + Ej;
    double res = 0;
    for (int i = 0; i < nd->neq; i++) {
        double v = fabs(nd->g[i]) / (nd->rot[i] ? nd->fs * nd->L : nd->fs);
        if (!(v <= res))
            res = isnan(v) ? INFINITY : v;
    }
    return res;
}

/* Branch k (> 0) moved rigidly so that it starts exactly at its parent's tip. */
static void attach(bc_rod_network *net, int k)
{
    bc_rod *r = net->dyn->rod[k];
    const bc_rod *pr = net->dyn->rod[net->parent[k]];
    const double *tip = pr->x + 3 * pr->n;
    double dx[3] = {tip[0] - r->x[0], tip[1] - r->x[1], tip[2] - r->x[2]};
    for (int j = 1; j <= r->n; j++)
        for (int i = 0; i < 3; i++)
            r->x[3 * j + i] += dx[i];
    memcpy(r->x, tip, sizeof(double) * 3);
}

/* Apply the joint increment d scaled by s: each branch in order (a parent before its
 * children), a child then moved to start exactly at its parent's new tip (the chords'
 * placement of the parent's tip differs from the linear one at second order); the
 * junction frames turned. */
static void joint_step(bc_rod_network *net, double s)
{
    rod_net_dyn *nd = net->dyn;
    for (int k = 0; k < net->n; k++) {
        bc_rod *r = nd->rod[k];
        for (int I = 0; I < r->ndof; I++)
            nd->raw[I] = nd->gq[k][I] >= 0 ? nd->d[nd->gq[k][I]] : 0.0;
        rod_step(r, nd->raw, s);
        if (k > 0)
            attach(net, k);
        else
            rod_apply_held(r);
    }
    for (int p = 0; p < net->n; p++) {
        if (nd->jeq[p] < 0)
            continue;
        double ph[3], E[9], T[9];
        for (int i = 0; i < 3; i++)
            ph[i] = s * nd->d[nd->jeq[p] + i];
        rod_expm(ph, E);
        rod_mul(nd->F + 9 * p, E, T);
        memcpy(nd->F + 9 * p, T, sizeof T);
    }
}

/* Newton on the joint system from the current state (the dynamics' terms in while the
 * twins' dyn_active is set). */
static int joint_newton(bc_rod_network *net, int *iterations)
{
    rod_net_dyn *nd = net->dyn;
    double res = INFINITY;
    int s;
    for (int it = 0;; it++) {
        res = joint_assemble(net, 1, NULL);
        /* converged at the tolerance, or at the round-off floor of the stiff segments'
         * forces (32 eps EA x / h, rod.c), below which no iteration can go */
        if (res <= nd->tol || (it > 0 && res <= nd->floor)) {
            *iterations += it;
            nd->rod[0]->residual = res;
            return BC_OK;
        }
        if (it >= nd->max_it || !isfinite(res)) {
            *iterations += it;
            return bc_error(BC_ERR_NO_CONVERGENCE,
                            "rod network: Newton did not converge in %d iterations (residual "
                            "%.3g, tolerance %.3g)",
                            it, res, nd->tol);
        }
        int neg;
        if ((s = rod_ldl_factor(&nd->ldl, nd->Ap, nd->Ax, &neg)))
            return s;
        for (int i = 0; i < nd->neq; i++)
            nd->g[i] = -nd->g[i];
        rod_ldl_solve(&nd->ldl, nd->g, nd->d);
        /* the motion cap of the engine: nodes by L/2, rotations by 0.5 rad */
        double cap = 1.0, amax = 0;
        for (int i = 0; i < nd->neq; i++) {
            double a = fabs(nd->d[i]), lim = nd->rot[i] ? 0.5 : 0.5 * nd->L;
            if (!isfinite(a)) {
                *iterations += it;
                return bc_error(BC_ERR_SINGULAR, "rod network: the joint system is singular");
            }
            amax = fmax(amax, nd->rot[i] ? a : a / nd->L);
            if (a * cap > lim)
                cap = lim / a;
        }
        if (amax < 1e-11 && res <= fmax(100 * nd->tol, nd->floor)) {
            *iterations += it;
            nd->rod[0]->residual = res;
            return BC_OK;
        }
        joint_step(net, cap);
    }
}

/* ---------------------------------------------------------------- start, advance */

int bc_rod_network_dynamics_start(bc_rod_network *net, const bc_rod_dynamics *dyn)
{
    if (!net || !dyn)
        return bc_error(BC_ERR_INVALID, "rod network dynamics: NULL argument");
    int n = net->n, s;
    for (int k = 0; k < n; k++)
        if (net->rod[k]->def.planar)
            return bc_error(BC_ERR_INVALID,
                            "rod network dynamics: branch %d is planar: a network moves in 3D "
                            "(planar = 0)",
                            k);
    if (dyn->mass_profile)
        return bc_error(BC_ERR_INVALID, "rod network dynamics: mass_profile: the branches share "
                                        "one mass per length (NULL)");
    if (dyn->integrator != BC_ROD_BACKWARD_EULER)
        return bc_error(BC_ERR_INVALID,
                        "rod network dynamics: integrator = %d: networks are "
                        "stepped by backward Euler (0) (TR-BDF2 and the error control are "
                        "single rods')",
                        dyn->integrator);
    if (!isnan(dyn->tolerance))
        return bc_error(BC_ERR_INVALID,
                        "rod network dynamics: tolerance = %g: networks step by Newton's "
                        "iterations (NaN); the error control is single rods'",
                        dyn->tolerance);
    rod_network_dynamics_free(net);
    /* the static equilibrium first, at the current kappa_n */
    double kn = net->rod[0]->kappa_n, mis;
    int sweeps;
    if ((s = bc_rod_network_solve(net, kn, &mis, &sweeps)))
        return bc_error_context(s, "rod network dynamics: the starting equilibrium: ");
    rod_net_dyn *nd = bc_calloc(1, sizeof *nd);
    if (!nd)
        return bc_error(BC_ERR_NOMEM, "rod network dynamics: out of memory");
    net->dyn = nd;
    nd->rod = bc_calloc((size_t)n, sizeof *nd->rod);
    nd->gq = bc_calloc((size_t)n, sizeof *nd->gq);
    nd->pos = bc_calloc((size_t)n, sizeof *nd->pos);
    nd->jeq = bc_malloc(sizeof(int) * (size_t)n);
    nd->F = bc_calloc(9 * (size_t)n, sizeof(double));
    nd->F0 = bc_calloc(9 * (size_t)n, sizeof(double));
    if (!nd->rod || !nd->gq || !nd->pos || !nd->jeq || !nd->F || !nd->F0)
        goto nomem;
    int maxdof = 0;
    nd->fs = 0;
    nd->L = 0;
    nd->floor = 0;
    for (int k = 0; k < n; k++) {
        const bc_rod *st = net->rod[k];
        bc_rod_def d = st->def;
        memcpy(d.end_force, net->user_f + 3 * k, sizeof d.end_force);
        memcpy(d.end_moment, net->user_m + 3 * k, sizeof d.end_moment);
        if ((s = bc_rod_create(&d, &nd->rod[k])))
            goto fail;
        bc_rod *r = nd->rod[k];
        rod_param_set(r, BC_ROD_PARAM_CURVATURE, kn);
        if ((s = bc_rod_set_state(r, st->x, st->R)) || (k > 0 && (s = rod_release_start(r))))
            goto fail;
        r->chords = 1;
        if ((s = rod_dynamics_setup(r, dyn)))
            goto fail;
        nd->gq[k] = bc_malloc(sizeof(int) * (size_t)r->ndof);
        if (!nd->gq[k])
            goto nomem;
        maxdof = r->ndof > maxdof ? r->ndof : maxdof;
        nd->fs = fmax(nd->fs, r->fscale);
        nd->L = fmax(nd->L, r->def.length);
        nd->floor = fmax(nd->floor, r->tol_floor);
    }
    /* the joint numbering: a child's first node is its parent's last; a junction frame
     * after the branch that carries it */
    int m = 0;
    for (int k = 0; k < n; k++) {
        bc_rod *r = nd->rod[k];
        for (int I = 0; I < r->ndof; I++) {
            if (r->eq[I] < 0)
                nd->gq[k][I] = -1;
            else if (k > 0 && I < 3)
                nd->gq[k][I] = nd->gq[net->parent[k]][6 * nd->rod[net->parent[k]]->n + I];
            else
                nd->gq[k][I] = m++;
        }
        nd->jeq[k] = -1;
        for (int c = k + 1; c < n; c++)
            if (net->parent[c] == k) {
                nd->jeq[k] = m;
                m += 3;
                /* the frame from the child's clamp in the statics: F = R_c Q_c^T */
                const double *Rc = net->rod[c]->Rc, *Q = net->offset + 9 * c;
                for (int a = 0; a < 3; a++)
                    for (int b = 0; b < 3; b++)
                        nd->F[9 * k + 3 * a + b] = Rc[3 * a] * Q[3 * b] +
                                                   Rc[3 * a + 1] * Q[3 * b + 1] +
                                                   Rc[3 * a + 2] * Q[3 * b + 2];
                break;
            }
    }
    nd->neq = m;
    nd->g = bc_calloc((size_t)m + 1, sizeof(double));
    nd->d = bc_calloc((size_t)m + 1, sizeof(double));
    nd->rot = bc_calloc((size_t)m + 1, 1);
    nd->raw = bc_calloc((size_t)maxdof, sizeof(double));
    if (!nd->g || !nd->d || !nd->rot || !nd->raw)
        goto nomem;
    for (int k = 0; k < n; k++) {
        bc_rod *r = nd->rod[k];
        for (int I = 0; I < r->ndof; I++)
            if (nd->gq[k][I] >= 0)
                nd->rot[nd->gq[k][I]] = (I % 6) >= 3;
        if (nd->jeq[k] >= 0)
            nd->rot[nd->jeq[k]] = nd->rot[nd->jeq[k] + 1] = nd->rot[nd->jeq[k] + 2] = 1;
    }
    nd->tol = net->rod[0]->def.tolerance;
    nd->max_it = net->rod[0]->def.max_iterations;
    if ((s = build_pattern(net)))
        goto fail;
    /* the joint system's own equilibrium, from Gauss-Seidel's */
    int its = 0;
    if ((s = joint_newton(net, &its)))
        goto fail;
    nd->t = 0;
    nd->step = dyn->dt_initial;
    nd->dtmin = dyn->dt_min;
    nd->dtmax = dyn->dt_max;
    return BC_OK;
nomem:
    s = bc_error(BC_ERR_NOMEM, "rod network dynamics: out of memory");
fail:
    rod_network_dynamics_free(net);
    return bc_error_context(s, "rod network dynamics: ");
}

static void restore_start(bc_rod_network *net)
{
    rod_net_dyn *nd = net->dyn;
    for (int k = 0; k < net->n; k++) {
        bc_rod *r = nd->rod[k];
        rod_restore(r, r->dyn_x0, r->dyn_R0);
        rod_apply_held(r);
        r->dyn_active = 0;
    }
    memcpy(nd->F, nd->F0, sizeof(double) * 9 * (size_t)net->n);
}

int bc_rod_network_advance(bc_rod_network *net, double t_end, bc_rod_program program, void *ctx,
                           bc_rod_stats *stats)
{
    if (!net)
        return bc_error(BC_ERR_INVALID, "rod network advance: NULL network");
    rod_net_dyn *nd = net->dyn;
    if (!nd)
        return bc_error(BC_ERR_INVALID, "rod network advance: start the dynamics first "
                                        "(bc_rod_network_dynamics_start)");
    if (!(t_end > nd->t) || !isfinite(t_end))
        return bc_error(BC_ERR_INVALID,
                        "rod network advance: t_end = %g s: must be after the current time, "
                        "%g s",
                        t_end, nd->t);
    bc_rod_stats st;
    memset(&st, 0, sizeof st);
    double t0 = bc_wall_time(), p_accepted = nd->rod[0]->kappa_n;
    int s = BC_OK, n = net->n;
    while (nd->t < t_end) {
        double left = t_end - nd->t;
        if (left <= 1e-9 * nd->step) {
            nd->t = t_end;
            break;
        }
        double dt = left < 1.01 * nd->step ? left : nd->step;
        memcpy(nd->F0, nd->F, sizeof(double) * 9 * (size_t)n);
        double p = p_accepted;
        if (program) {
            p = program(nd->t + dt, ctx);
            if (!isfinite(p)) {
                s = bc_error(BC_ERR_INVALID,
                             "rod network advance: the program gives %g at t = %g s", p,
                             nd->t + dt);
                break;
            }
        }
        /* Newton starts from the inertial prediction, the velocities applied for dt as an
         * increment through the segments' chords (x + dt v itself would stretch the stiff
         * segments by their rotation at second order, and Newton would spend iterations
         * undoing it), a child placed at its parent's predicted tip */
        for (int k = 0; k < n; k++) {
            bc_rod *r = nd->rod[k];
            rod_dynamics_begin(r, dt);
            for (int j = 0; j <= r->n; j++)
                for (int i = 0; i < 3; i++)
                    nd->raw[6 * j + i] = r->dyn_v[3 * j + i];
            for (int q = 0; q < r->n; q++)
                for (int i = 0; i < 3; i++)
                    nd->raw[6 * q + 3 + i] = r->dyn_w[3 * q + i];
            rod_step(r, nd->raw, dt);
            if (k > 0)
                attach(net, k);
            rod_apply_held(r);
            rod_param_set(r, BC_ROD_PARAM_CURVATURE, p);
            r->dyn_dt = dt;
            r->dyn_active = 1;
        }
        int its = 0;
        s = joint_newton(net, &its);
        st.iterations += its;
        for (int k = 0; k < n; k++)
            nd->rod[k]->dyn_active = 0;
        if (s) {
            bc_clear_error();
            restore_start(net);
            st.rejected++;
            nd->step = 0.5 * dt;
            if (nd->step < nd->dtmin) {
                for (int k = 0; k < n; k++)
                    rod_param_set(nd->rod[k], BC_ROD_PARAM_CURVATURE, p_accepted);
                s = bc_error(BC_ERR_NO_CONVERGENCE,
                             "rod network advance: the time step fell below dt_min = %g s at t "
                             "= %g s",
                             nd->dtmin, nd->t);
                break;
            }
            s = BC_OK;
            continue;
        }
        for (int k = 0; k < n; k++)
            rod_dynamics_accept(nd->rod[k], dt);
        nd->t += dt;
        p_accepted = p;
        st.steps++;
        if (its <= 3)
            nd->step = fmin(1.5 * nd->step, nd->dtmax);
        else if (its >= 8)
            nd->step = fmax(0.7 * nd->step, nd->dtmin);
    }
    st.residual = nd->rod[0]->residual;
    st.time_s = bc_wall_time() - t0;
    st.status = s;
    if (stats)
        *stats = st;
    return s;
}

int bc_rod_network_dynamics_state(bc_rod_network *net, double *t, double *kinetic,
                                  double *potential, double *dt)
{
    if (!net)
        return bc_error(BC_ERR_INVALID, "rod network dynamics state: NULL network");
    rod_net_dyn *nd = net->dyn;
    if (!nd)
        return bc_error(BC_ERR_INVALID, "rod network dynamics state: the dynamics has not started");
    if (t)
        *t = nd->t;
    if (dt)
        *dt = nd->step;
    if (kinetic) {
        double K = 0;
        for (int k = 0; k < net->n; k++)
            K += rod_dynamics_kinetic(nd->rod[k]);
        *kinetic = K;
    }
    if (potential) {
        double V;
        joint_assemble(net, 0, &V);
        *potential = V;
    }
    return BC_OK;
}

bc_rod *rod_network_moving(const bc_rod_network *net, int k) { return net->dyn->rod[k]; }

int bc_rod_network_junction_frame(const bc_rod_network *net, int k, double F[9])
{
    if (!net || !F || k < 0 || k >= net->n)
        return bc_error(BC_ERR_INVALID, "rod network junction frame: bad argument");
    if (!net->dyn || net->dyn->jeq[k] < 0)
        return bc_error(BC_ERR_INVALID,
                        "rod network junction frame: branch %d carries no junction in motion", k);
    memcpy(F, net->dyn->F + 9 * k, sizeof(double) * 9);
    return BC_OK;
}
