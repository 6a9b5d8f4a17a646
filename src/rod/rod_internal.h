/* Internal interfaces of the rod engine (rod.c: definition, natural shape, queries;
 * rod_energy.c: strains, energy, gradient and Hessian, contact search; rod_solve.c: Newton,
 * continuation, folds, stability). Not installed.
 *
 * Degrees of freedom, "raw" numbering: node j owns 6 j + 0..2 (its position), segment j
 * owns 6 j + 3..5 (the increment phi of its frame, R = R_ref exp([phi]), material
 * components), node N owns 6 N + 0..2; 6 N + 3 in all. eq[] maps a raw DOF to its
 * equation, or BC_ROD_HELD. The interleaving keeps every element's DOFs within 9
 * consecutive raw indices, so the Hessian is banded unless self-contact couples distant
 * nodes. */
#ifndef BC_ROD_INTERNAL_H
#define BC_ROD_INTERNAL_H

#include "bubblecast/rod.h"

#include <cholmod.h>
#include <stdint.h>

#define BC_ROD_HELD (-1)

/* The internal load-factor parameter of the first solve (0: loads off, 1: on). */
#define BC_ROD_PARAM_LOAD 100

typedef struct rod_pair {
    int i, k; /* nodes, i < k */
} rod_pair;

/* The sparse L D L^T (rod_sparse.c): AMD's order, the permuted upper triangle C with the
 * map from A's entries, and LDL's factor. */
typedef struct rod_ldl {
    int n;
    int *perm, *pinv, *Cp, *Lp, *parent, *lnz, *flag, *pattern; /* [n + 1] */
    double *D, *Y;                                              /* [n + 1] */
    int *Ci, *map;                                              /* [nnz(A)] */
    double *Cx;
    int *Li; /* [nnz(L)] */
    double *Lx;
    size_t ncap, ccap, lcap;
} rod_ldl;

typedef struct rod_cell {
    int64_t key; /* the grid cell of a node */
    int node;
} rod_cell;

struct bc_rod {
    bc_rod_def def;
    int n;    /* segments */
    double h; /* segment length [m] */
    double B1, B2, C, EA, GA;
    double kplane, kcontact;
    double plane_d0, contact_d0; /* the penalties' cubic ranges [m] */
    /* lagged friction (bc_rod_friction_anchor), surface 0 the plane, 1 + k obstacle k: the
     * anchors [3 (n + 1)], the normal forces [(1 + K)(n + 1)] and the tangent projectors
     * [9 (1 + K)(n + 1)]; NULL without friction */
    double *fric_x0, *fric_lambda, *fric_P;
    double fric_eps; /* the regularisation [m] */
    int fric_anchored; /* the anchors set once */
    double fscale;               /* force scale: B/L^2 + w L + |end force| [N] */
    double *prof;                /* curvature factor at the nodes [n + 1], or NULL */
    double *iprof;               /* intrinsic strain at the nodes [3 (n + 1)], or NULL */
    double *kprof;               /* stiffness factor at the nodes [n + 1], or NULL */
    double *wprof;               /* weight factor at the nodes [n + 1], or NULL */
    double *rad;                 /* the tube's radius at the nodes [n + 1] [m], or NULL */
    double a_min, a_max;         /* its smallest and largest [m] */
    /* User loads: def.node_force (copied) plus the load callback's last forces, applied
     * at the load factor as the weight is [3 (n + 1)] [N], or NULL without either. */
    double *nf;   /* def.node_force, or NULL */
    double *fext; /* the forces applied: nf + fcb */
    double *fcb;  /* the callback's last forces */
    int load_due; /* dynamics: the callback is due at the next step's start */

    /* State. */
    double *x;      /* node positions [3 (n + 1)] */
    double *R;      /* segment frames, row-major 3x3, columns d1 d2 d3 [9 n] */
    double Rc[9];   /* the start's clamp frame */
    double Re[9];   /* the clamped end's target frame */
    double Re0[9];  /* the end frame of the natural shape (load factor 0) */
    double xe0[3];  /* the end of the natural shape */
    double hold[3]; /* held end values before the END_POSITION displacement */
    int fix_end[3]; /* end coordinates held */

    /* Parameters. */
    int param;
    double pdir[3];
    double kappa_n;
    double load;      /* load factor 0..1 */
    double force_add; /* END_FORCE value [N] */
    double disp;      /* END_POSITION value [m] */
    int loaded;       /* the load homotopy is done */

    /* Equations. */
    int ndof; /* 6 n + 3 */
    int *eq;  /* [ndof] */
    int neq;
    double *wt; /* arc-length weight of each raw DOF (1 / L^2 for positions) [ndof] */

    /* Sparse Hessian (upper triangle, CSC) and its factor. */
    cholmod_common cm;
    cholmod_sparse *A;
    rod_ldl ldl;
    cholmod_dense *rhs, *sol, *corr;
    int analysed; /* ldl matches A's pattern */
    /* Without self-contact the Hessian is banded in the natural order: factored then in a
     * band of half-width kd ((kd + 1) x neq, LAPACK's upper storage), cheaper than the
     * general sparse factor for these narrow bands. */
    int use_band, kd;
    double *band, *band_dinv; /* the factor (U = L^T, D on its diagonal), 1 / D [neq] */
    size_t band_cap;
    int negative; /* negative pivots of the last factorization */

    /* Self-contact candidates (within 2 a + margin), and the search's scratch. */
    rod_pair *pairs;
    int *pair_near; /* a candidate within reach of the penalty (in the pattern) [cap_pairs] */
    int npairs, cap_pairs;
    rod_cell *cells;       /* [n + 1] */
    rod_cell *cells_swept; /* the swept test's [n + 1] */
    double *xsearch;       /* the positions of the last search [3 (n + 1)] */
    int search_valid;      /* xsearch holds them */
    int search_changed;    /* that search's result, 0 once the pattern was rebuilt */
    int pattern_pairs;     /* pairs in the pattern (pattern_list) */
    int self_contact_on;   /* def.self_contact */
    rod_pair *pattern_list;
    rod_pair *blocks; /* node blocks of the Hessian from the candidates [4 cap_pairs] */
    int nblocks;
    int *smap;           /* positions in A of each segment's 9 x 9 block [81 n] */
    int *bmap;           /* of each interior node's 6 x 6 bending block [36 (n + 1)] */
    int pattern_misses;  /* Hessian entries outside the pattern (a bug if ever > 0) */
    int active_contacts; /* penalty terms with an overlap, at the last assembly */
    double contact_min;  /* smallest centerline distance / (2a) among them */

    /* Work vectors [ndof]. */
    double *g, *gp, *gm, *dq, *a, *b, *acc, *tan, *tan_prev;
    /* Saved states. */
    double *xs, *Rs;  /* start of a continuation step */
    double *xb, *Rb;  /* scratch save */
    double *xl, *Rl;  /* the line search's base */
    double tol_floor; /* round-off floor of the scaled residual */
    int branch_end;   /* where the last stopping trace ended: 1 a fold, 2 a loss of stability */
    int chords;       /* increments rebuild the chords (rod_increment_chords) */
    /* Natural strains cached for the kappa_n they were computed at. */
    double *k0;                    /* bending measure at the nodes over h [3 (n + 1)] */
    double k0_end[6];              /* over h/2 at the start and the end */
    double *e0;                    /* stretch of the segments [3 n] */
    double *dk0, dk0_end[6], *de0; /* their derivatives in kappa_n */
    double cached_kappa;           /* NaN: none yet */
    /* dg/dp, assembled alongside the gradient when gpar_mode is a parameter (-1: not):
     * explicit terms, and the Hessian's coupling to held DOFs moving at the rates hrate. */
    int gpar_mode;
    int gpar_hold;  /* hrate has a nonzero entry: the Hessian goes through scatter() */
    double *gpar;   /* [ndof] */
    int gpar_param; /* gpar holds dg/dp for this parameter at the (fresh) state, -1: not */
    double *hrate;  /* [ndof], nonzero on held end DOFs that move with the parameter */
    /* Dynamics (rod_dynamics.c): the incremental potential's data, its terms in the
     * assembly while dyn_active. */
    int dyn_on, dyn_active;
    double dyn_t, dyn_dt, dyn_step; /* time, the step being taken, the next step */
    double dyn_mu, dyn_j, dyn_cn, dyn_ct, dyn_dtmin, dyn_dtmax;
    int dyn_integrator;
    int dyn_mode;   /* the terms: 0 backward Euler's, 1 a TR-BDF2 stage's (in the chart) */
    double dyn_tol; /* the error control's tolerance on the positions / L (NaN: none) */
    double dyn_err; /* the last step's error estimate / L (NaN: none) */
    double dyn_tau; /* the error control's time scale: the first bending period [s] */
    double *dyn_m;           /* the nodes' masses [n + 1] */
    double *dyn_v, *dyn_w;   /* velocities [3 (n + 1)], angular velocities [3 n] */
    double *dyn_x0, *dyn_R0; /* the step's start */
    double *dyn_xp, *dyn_Rp; /* the predicted (inertial) state */
    double *dyn_T;           /* tangents at the step's start [3 (n + 1)] */
    /* TR-BDF2 (rod_dynamics.c): a stage's inertial target and drag anchor, its rotations'
     * target psi in the chart R = R^n exp([psi]) [3 (n + 1)], [3 n]; the start's forces
     * (-grad V - C v, torques -grad_psi V) [ndof]; the TR stage's end state, velocities
     * and chart rates; the step's end velocities; the estimate's vectors [ndof] */
    double *dyn_xt, *dyn_xd, *dyn_pt, *dyn_F0;
    double *dyn_xg, *dyn_Rg, *dyn_vg, *dyn_pg, *dyn_qg;
    double *dyn_v1, *dyn_w1, *dyn_eb, *dyn_ex;
    double *tan_b;           /* tangent at the end of a step */
    double *tan_fold;        /* the forward tangent at the last fold a sweep stopped at */
    double tan_fold_p;
    int has_fold_tan; /* tan_fold holds it */
    double tan_p, tan_p_b;
    double ds_last; /* the last arclength step of a trace (0: none yet) */
    int fresh;      /* the state is converged and factored, untouched since */
    bc_rod_observer observer;
    void *observer_ctx;
    const int *stop_flag; /* the caller's: nonzero ends a trace or sweep (bc_rod_set_stop) */

    /* Last converged point's data. */
    double residual;
};

/* Networks (rod_network.c: the tree and its equilibrium by Gauss-Seidel over the
 * junctions; rod_network_dynamics.c: its motion, all branches in one system). */
typedef struct rod_net_dyn rod_net_dyn;

struct bc_rod_network {
    int n;
    bc_rod **rod;
    int *parent;
    double *offset;          /* 9 per branch */
    double *force, *moment;  /* the load each branch puts on its parent's tip [3 n] */
    double *user_f, *user_m; /* the branches' own end loads [3 n] */
    rod_net_dyn *dyn;        /* the motion's joint system, once started */
};

void rod_network_dynamics_free(bc_rod_network *net);
/* Branch k's rod in the motion (its start free). */
bc_rod *rod_network_moving(const bc_rod_network *net, int k);

/* Arc-length scale of the parameter. */
double rod_param_scale(const bc_rod *r, int param);
double rod_param_get(const bc_rod *r, int param);
void rod_param_set(bc_rod *r, int param, double v);

/* Natural strains at node j (bending) and segment j (stretch), for the current kappa_n. */
void rod_natural_u(const bc_rod *r, int node, double u[3]);

/* The natural chord of segment j in its frame, less h e3 (rod.c). */
void rod_natural_chord(const bc_rod *r, int j, double v[3]);

/* Set the start free (a network's branch in motion, held by its parent's tip through the
 * joint system): its equations renumbered, the pattern rebuilt; the increments keep the
 * chords from the start (rod_increment_chords). */
int rod_release_start(bc_rod *r);

/* Put the held DOFs at their held values. */
void rod_apply_held(bc_rod *r);

/* Energy, gradient over all raw DOFs (g), and if want_hess the Hessian into r->A's values
 * (free-free entries). Returns the total potential [J]; strain energy in *strain. */
double rod_assemble(bc_rod *r, double *g, int want_hess, double *strain);

/* The sparse factor (rod_sparse.c): analyse A's pattern, factor A (r->negative), solve. */
int rod_sparse_analyse(bc_rod *r);
int rod_sparse_factor(bc_rod *r);
void rod_sparse_solve(bc_rod *r, const double *b, double *x);
void rod_sparse_free(bc_rod *r);
size_t rod_sparse_bytes(const bc_rod *r);
/* The same on any upper triangle in CSC (n equations): the networks' joint system. */
int rod_ldl_analyse(rod_ldl *f, int n, const int *Ap, const int *Ai);
int rod_ldl_factor(rod_ldl *f, const int *Ap, const double *Ax, int *negative);
void rod_ldl_solve(rod_ldl *f, const double *b, double *x);
void rod_ldl_free(rod_ldl *f);
size_t rod_ldl_bytes(const rod_ldl *f);

/* The dynamics' terms of the current state (rod_dynamics.c), added by rod_assemble while
 * r->dyn_active: energy returned, gradient into g, Hessian into A. */
double rod_dynamics_terms(bc_rod *r, double *g, int want_hess);
void rod_dynamics_free(bc_rod *r);
/* The dynamics' data from the current state, at rest, without loading it first (a network's
 * branch, whose support is its parent). */
int rod_dynamics_setup(bc_rod *r, const bc_rod_dynamics *d);
/* A step's start (its state saved, the tangents of the drag, the predicted state), and
 * its acceptance (the velocities from the state reached, the time advanced by dt). */
void rod_dynamics_begin(bc_rod *r, double dt);
void rod_dynamics_accept(bc_rod *r, double dt);
double rod_dynamics_kinetic(const bc_rod *r);
/* Newton at the current parameter from the current state, with the contact pattern kept
 * up to date (rod_solve.c); the loads switched on first (rod_loaded). */
int rod_newton(bc_rod *r, int *iterations);
/* One energy-conserving step of dt from dyn_x0, dyn_R0 with velocities dyn_v (rod_solve.c):
 * the state and dyn_v at its end. mass: the nodes' masses [kg]. */
int rod_dg_step(bc_rod *r, double dt, const double *mass, int *iterations);
int rod_loaded(bc_rod *r, bc_rod_stats *st);
/* A bending element between the frames Ra and Rb (3D) over l, natural measure k0,
 * stiffness factor ks: its energy, gradient in (phi_a, phi_b) and 6 x 6 Hessian. */
double rod_bend_element(const bc_rod *r, const double *Ra, const double *Rb, double l,
                        const double k0[3], double ks, double grad[6], double H[36]);
/* Add a 3 x 3 block M (row-major) at raw rows I0.., columns J0.. of the Hessian. */
void rod_add_block(bc_rod *r, int I0, int J0, const double M[9]);

/* Self-contact candidates of the current state. Returns 1 if the set changed. */
int rod_contact_search(bc_rod *r);
/* 1 if distant parts passed through each other between the positions x0 and now. */
int rod_contact_crossed(bc_rod *r, const double *x0);
/* The sparse pattern for the current candidates (allocates A; outside Newton). */
int rod_build_pattern(bc_rod *r);

/* The frame at s = L (see bc_rod_point.tip_tangent). */
void rod_end_frame_at_tip(bc_rod *r, double F[9]);

/* Moments of the held frames on the rod (spatial) [N m]. */
void rod_support_moments(bc_rod *r, double m_start[3], double m_end[3]);

/* The plane's normal force on a node at this gap (< 0: overlap) [N]. */
/* The obstacles' push and the friction's force on node j [N] (f), their magnitudes added to
 * *scale (the force balance's). */
void rod_surface_forces(const bc_rod *r, int j, double f[3], double *scale);
/* x = A^-1 b with the factor the last Newton iteration left (band or sparse), b and x
 * indexed by equation. */
void rod_factor_solve(bc_rod *r, const double *b, double *x);
double rod_plane_force(const bc_rod *r, double gap);

/* The weight of node j (lumped: h, h/2 at the ends, times its factor) at full load [N]. */
double rod_node_weight(const bc_rod *r, int j);

/* The tube's radius at node j [m]. */
static inline double rod_radius(const bc_rod *r, int j)
{
    return r->rad ? r->rad[j] : r->def.tube_radius;
}

/* Evaluate the user's load callback (def.load) at p (a parameter value or a time) with
 * the current positions: fext = node_force + its forces, the state no longer fresh. A
 * nonzero return gives BC_CANCELLED, fext unchanged; a non-finite force BC_ERR_INVALID.
 * Without a callback, nothing (BC_OK). */
int rod_user_load(bc_rod *r, double p);

/* Scaled max-norm of g over the free equations. */
double rod_residual(const bc_rod *r, const double *g);

/* Apply a raw increment (free DOFs only) scaled by s: x += s dx, R = R exp(s [dphi]). */
void rod_increment(bc_rod *r, const double *d, double s);
void rod_increment_chords(bc_rod *r, const double *d, double s);
/* The increment the solvers take: rod_increment_chords where it applies (r->chords), else
 * rod_increment. */
void rod_step(bc_rod *r, const double *d, double s);
void rod_save(const bc_rod *r, double *xs, double *Rs);
void rod_restore(bc_rod *r, const double *xs, const double *Rs);

/* 3x3 helpers (row-major). */
void rod_expm(const double phi[3], double E[9]);
void rod_logm(const double M[9], double phi[3]);
void rod_mul(const double A[9], const double B[9], double C[9]);
void rod_mulT(const double A[9], const double B[9], double C[9]); /* A^T B */

/* Fill a point from the current state (after a converged solve). */
void rod_fill_point(bc_rod *r, bc_rod_point *p);

#endif
