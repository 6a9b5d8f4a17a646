/* Branched actuators (rod.h, "Networks"): a tree of rods, each branch after the stem
 * clamped rigidly at the tip of its parent (a junction shares the tip's position and
 * frame, turned by the branch's offset), all at one natural curvature (one pressure).
 *
 * Equilibrium by block Gauss-Seidel over the junctions: each branch solved by the rod
 * engine at fixed junction states, its parent then loaded at the tip by what the branch
 * hangs from it, the weight of the branch and of all it carries, as a dead force F and the
 * moment M of those weights about the junction; a child is then re-clamped at its
 * parent's new tip, carried there rigidly (every node and frame moved with the clamp) as
 * Newton's first guess. The tree's potential is convex near an equilibrium, where
 * Gauss-Seidel converges; the iteration stops when the tips' positions and frames and the
 * loads no longer change (relative 1e-11), and the junctions then transmit the force and
 * moment the children's equilibria need, exactly: the mismatch reported is the largest
 * change of the last sweep. */
#include "rod_internal.h"

#include "core/core.h"
#include "core/vec3.h"

#include <math.h>
#include <string.h>

void bc_rod_network_destroy(bc_rod_network *net)
{
    if (!net)
        return;
    rod_network_dynamics_free(net);
    for (int k = 0; k < net->n; k++)
        bc_rod_destroy(net->rod ? net->rod[k] : NULL);
    bc_free(net->rod);
    bc_free(net->parent);
    bc_free(net->offset);
    bc_free(net->force);
    bc_free(net->moment);
    bc_free(net->user_f);
    bc_free(net->user_m);
    bc_free(net);
}

/* The branch's clamp at its parent's tip: the tip's position, and the frame half a segment
 * past the parent's last midpoint turned by the tip's curvature, the natural one plus
 * K^-1 R^T M for the moment M the tip carries (so the junction's frame is second order in
 * h, as a clamp's), times the offset. */
static void junction(bc_rod_network *net, int k, double x[3], double Rc[9])
{
    bc_rod *p = net->rod[net->parent[k]];
    int n = p->n;
    const double *Rl = p->R + 9 * (n - 1), *M = p->def.end_moment;
    double u[3], ks = p->kprof ? p->kprof[n] : 1.0, K[3] = {ks * p->B1, ks * p->B2, ks * p->C};
    rod_natural_u(p, n, u);
    double t = p->loaded ? 1.0 : p->load, ph[3], E[9], F[9];
    for (int i = 0; i < 3; i++) {
        double m = Rl[i] * M[0] + Rl[3 + i] * M[1] + Rl[6 + i] * M[2]; /* R^T M */
        ph[i] = 0.5 * p->h * (u[i] + t * m / K[i]);
    }
    rod_expm(ph, E);
    rod_mul(Rl, E, F);
    memcpy(x, p->x + 3 * n, sizeof(double) * 3);
    rod_mul(F, net->offset + 9 * k, Rc);
}

/* Move branch k rigidly onto the clamp (x, Rc). */
static void reclamp(bc_rod *r, const double x[3], const double Rc[9])
{
    double T[9], Rt[9];
    /* T = Rc Rc_old^T */
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double s = 0;
            for (int m = 0; m < 3; m++)
                s += Rc[3 * i + m] * r->Rc[3 * j + m];
            T[3 * i + j] = s;
        }
    double x0[3];
    memcpy(x0, r->def.origin, sizeof x0);
    for (int j = 0; j <= r->n; j++) {
        double d[3] = {r->x[3 * j] - x0[0], r->x[3 * j + 1] - x0[1], r->x[3 * j + 2] - x0[2]};
        for (int i = 0; i < 3; i++)
            r->x[3 * j + i] = x[i] + T[3 * i] * d[0] + T[3 * i + 1] * d[1] + T[3 * i + 2] * d[2];
    }
    for (int s = 0; s < r->n; s++) {
        rod_mul(T, r->R + 9 * s, Rt);
        memcpy(r->R + 9 * s, Rt, sizeof Rt);
    }
    memcpy(r->Rc, Rc, sizeof r->Rc);
    for (int i = 0; i < 3; i++) {
        r->def.origin[i] = x[i];
        r->def.tangent[i] = Rc[3 * i + 2];
        r->def.normal[i] = Rc[3 * i];
    }
    r->fresh = 0;
    rod_apply_held(r);
}

int bc_rod_network_create(const bc_rod_branch *b, int n, bc_rod_network **out)
{
    if (!b || !out)
        return bc_error(BC_ERR_INVALID, "rod network: NULL argument");
    *out = NULL;
    if (n < 1 || n > 1000)
        return bc_error(BC_ERR_INVALID, "rod network: %d branches: must be 1 to 1000", n);
    if (b[0].def.param != BC_ROD_PARAM_CURVATURE)
        return bc_error(BC_ERR_INVALID,
                        "rod network: branch 0: param = %d: the branches share "
                        "kappa_n (BC_ROD_PARAM_CURVATURE)",
                        b[0].def.param);
    if (b[0].parent != -1)
        return bc_error(BC_ERR_INVALID,
                        "rod network: branch 0 is the stem: parent must be -1, "
                        "not %d",
                        b[0].parent);
    for (int k = 1; k < n; k++) {
        if (b[k].parent < 0 || b[k].parent >= k)
            return bc_error(BC_ERR_INVALID,
                            "rod network: branch %d: parent = %d: must be a branch before it "
                            "(0 to %d)",
                            k, b[k].parent, k - 1);
        if (b[k].def.param != BC_ROD_PARAM_CURVATURE)
            return bc_error(BC_ERR_INVALID,
                            "rod network: branch %d: param = %d: the branches share kappa_n "
                            "(BC_ROD_PARAM_CURVATURE)",
                            k, b[k].def.param);
        if (b[k].def.start != BC_ROD_CLAMPED || b[k].def.self_contact || b[k].def.plane_contact)
            return bc_error(BC_ERR_INVALID,
                            "rod network: branch %d: its start is clamped at the "
                            "junction, and a branch takes no contact",
                            k);
        const double *Q = b[k].offset;
        double det = Q[0] * (Q[4] * Q[8] - Q[5] * Q[7]) - Q[1] * (Q[3] * Q[8] - Q[5] * Q[6]) +
                     Q[2] * (Q[3] * Q[7] - Q[4] * Q[6]);
        if (!(det > 0))
            return bc_error(BC_ERR_INVALID,
                            "rod network: branch %d: offset has determinant %g: must be a "
                            "rotation (not a reflection)",
                            k, det);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                double s = 0;
                for (int m = 0; m < 3; m++)
                    s += Q[3 * m + i] * Q[3 * m + j];
                if (!(fabs(s - (i == j)) < 1e-9))
                    return bc_error(BC_ERR_INVALID,
                                    "rod network: branch %d: offset is not a rotation "
                                    "(Q^T Q - I = %g at %d, %d)",
                                    k, s - (i == j), i, j);
            }
    }
    /* the junctions carry a branch's weight and end load to its parent (rod_network.c,
     * rod_network_dynamics.c), not node forces */
    for (int k = 0; k < n; k++)
        if (b[k].def.node_force || b[k].def.load)
            return bc_error(BC_ERR_INVALID,
                            "rod network: branch %d: %s: user node loads are not supported in "
                            "networks (NULL only)",
                            k, b[k].def.node_force ? "node_force" : "load");
    for (int k = 0; k < n; k++)
        for (int c = k + 1; c < n; c++)
            if (b[c].parent == k && b[k].def.end != BC_ROD_FREE)
                return bc_error(BC_ERR_INVALID,
                                "rod network: branch %d carries branches at its "
                                "tip: its end must be free",
                                k);
    bc_rod_network *net = bc_calloc(1, sizeof *net);
    if (!net)
        return bc_error(BC_ERR_NOMEM, "rod network: out of memory");
    net->n = n;
    net->rod = bc_calloc((size_t)n, sizeof *net->rod);
    net->parent = bc_calloc((size_t)n, sizeof *net->parent);
    net->offset = bc_calloc(9 * (size_t)n, sizeof *net->offset);
    net->force = bc_calloc(3 * (size_t)n, sizeof(double));
    net->moment = bc_calloc(3 * (size_t)n, sizeof(double));
    net->user_f = bc_calloc(3 * (size_t)n, sizeof(double));
    net->user_m = bc_calloc(3 * (size_t)n, sizeof(double));
    if (!net->rod || !net->parent || !net->offset || !net->force || !net->moment || !net->user_f ||
        !net->user_m) {
        bc_rod_network_destroy(net);
        return bc_error(BC_ERR_NOMEM, "rod network: out of memory");
    }
    int s;
    for (int k = 0; k < n; k++) {
        net->parent[k] = b[k].parent;
        memcpy(net->offset + 9 * k, b[k].offset, sizeof(double) * 9);
        memcpy(net->user_f + 3 * k, b[k].def.end_force, sizeof(double) * 3);
        memcpy(net->user_m + 3 * k, b[k].def.end_moment, sizeof(double) * 3);
        bc_rod_def d = b[k].def;
        if (k > 0) {
            /* the natural shape from the parent's natural tip */
            double x[3], Rc[9];
            junction(net, k, x, Rc);
            for (int i = 0; i < 3; i++) {
                d.origin[i] = x[i];
                d.tangent[i] = Rc[3 * i + 2];
                d.normal[i] = Rc[3 * i];
            }
        }
        if ((s = bc_rod_create(&d, &net->rod[k]))) {
            bc_rod_network_destroy(net);
            return bc_error_context(s, "rod network branch: ");
        }
    }
    *out = net;
    return BC_OK;
}

/* The load branch k puts on its parent's tip: the weight of its nodes (and its own tip
 * load) as a force, their moment about the junction. */
static void hang_load(bc_rod_network *net, int k, double F[3], double M[3])
{
    bc_rod *r = net->rod[k];
    const double *x0 = r->def.origin, *gd = r->def.gravity;
    double w = r->loaded ? 1.0 : r->load;
    F[0] = F[1] = F[2] = M[0] = M[1] = M[2] = 0;
    for (int j = 0; j <= r->n; j++) {
        double wj = w * rod_node_weight(r, j), f[3] = {wj * gd[0], wj * gd[1], wj * gd[2]};
        double d[3] = {r->x[3 * j] - x0[0], r->x[3 * j + 1] - x0[1], r->x[3 * j + 2] - x0[2]}, m[3];
        bc_cross3(d, f, m);
        for (int i = 0; i < 3; i++)
            F[i] += f[i], M[i] += m[i];
    }
    /* its tip load (its own children's and the user's) */
    const double *xe = r->x + 3 * r->n;
    double d[3] = {xe[0] - x0[0], xe[1] - x0[1], xe[2] - x0[2]}, m[3];
    bc_cross3(d, r->def.end_force, m);
    for (int i = 0; i < 3; i++) {
        F[i] += r->def.end_force[i];
        M[i] += m[i] + r->def.end_moment[i];
    }
}

int bc_rod_network_solve(bc_rod_network *net, double kappa_n, double *mismatch, int *iterations)
{
    if (!net)
        return bc_error(BC_ERR_INVALID, "rod network solve: NULL network");
    int n = net->n, s = BC_OK, it;
    double change = INFINITY, Ls = 0;
    for (int k = 0; k < n; k++)
        Ls = fmax(Ls, net->rod[k]->def.length);
    for (it = 0; it < 500; it++) {
        change = 0;
        /* the tip loads from the children of the last sweep, then each branch in order: a
         * child re-clamped at its parent's fresh tip */
        for (int k = 0; k < n; k++) {
            bc_rod *r = net->rod[k];
            double F[3], M[3];
            memcpy(F, net->user_f + 3 * k, sizeof F);
            memcpy(M, net->user_m + 3 * k, sizeof M);
            for (int c = k + 1; c < n; c++)
                if (net->parent[c] == k)
                    for (int i = 0; i < 3; i++) {
                        F[i] += net->force[3 * c + i];
                        M[i] += net->moment[3 * c + i];
                    }
            memcpy(r->def.end_force, F, sizeof F);
            memcpy(r->def.end_moment, M, sizeof M);
            r->fresh = 0;
            if (k > 0) {
                double x[3], Rc[9];
                junction(net, k, x, Rc);
                double dx = 0, dR = 0;
                for (int i = 0; i < 3; i++)
                    dx = fmax(dx, fabs(x[i] - r->def.origin[i]));
                for (int i = 0; i < 9; i++)
                    dR = fmax(dR, fabs(Rc[i] - r->Rc[i]));
                change = fmax(change, fmax(dx / Ls, dR));
                reclamp(r, x, Rc);
            }
            if ((s = bc_rod_solve(r, kappa_n, NULL, NULL)))
                return bc_error_context(s, "rod network: a branch: ");
        }
        /* the loads the branches now put on their parents */
        for (int k = n - 1; k >= 1; k--) {
            double F[3], M[3];
            hang_load(net, k, F, M);
            double scale = 0, d = 0;
            for (int i = 0; i < 3; i++) {
                d = fmax(d, fabs(F[i] - net->force[3 * k + i]) +
                                fabs(M[i] - net->moment[3 * k + i]) / Ls);
                scale = fmax(scale, fabs(F[i]) + fabs(M[i]) / Ls);
            }
            change = fmax(change, scale > 0 ? d / scale : d);
            memcpy(net->force + 3 * k, F, sizeof F);
            memcpy(net->moment + 3 * k, M, sizeof M);
        }
        if (change < 1e-11)
            break;
    }
    if (mismatch)
        *mismatch = change;
    if (iterations)
        *iterations = it < 500 ? it + 1 : it;
    if (!(change < 1e-11))
        return bc_error(BC_ERR_NO_CONVERGENCE,
                        "rod network: the junctions did not settle in %d sweeps (change %.3g)", it,
                        change);
    return BC_OK;
}

bc_rod *bc_rod_network_branch(bc_rod_network *net, int k)
{
    if (!net || k < 0 || k >= net->n)
        return NULL;
    return net->dyn ? rod_network_moving(net, k) : net->rod[k];
}
