/* The rod's motion (rod.h, "Dynamics"): implicit integrators written as the minimisation of
 * an incremental potential, so that each step (each stage) is a statics solve (rod_solve.c's
 * Newton, the exact Hessian of the rod's potential) with three more terms (Kane, Marsden,
 * Ortiz & West 2000, the variational view of implicit integrators; the form used by
 * incremental potential contact solvers).
 *
 * Backward Euler, the terms over a step dt:
 *   inertia    m_j |x_j - x_j^p|^2 / (2 dt^2),   x^p = x^n + dt v^n,
 *   rotation   J |log(R_s^{pT} R_s)|^2 / (2 dt^2), R^p = R^n exp(dt [w^n]),
 *   drag       (x_j - x_j^n)^T C_j (x_j - x_j^n) / (2 dt).
 * Stationarity gives m (x - x^n - dt v^n) / dt^2 + C (x - x^n)/dt + grad V = 0, backward
 * Euler for m a = -grad V - C v. The rotation term's gradient with respect to a material
 * increment psi of R_s is J phi / dt^2 exactly for an isotropic J (the right Jacobian of
 * log maps phi to itself), its Hessian taken as J / dt^2 (exact at phi = 0; the rotary
 * inertia of a slender tube is small beside its bending stiffness over a step, so Newton's
 * rate is kept). The drag's tangent is the step's start's, so the drag term is quadratic.
 *
 * TR-BDF2 (Bank, Coughran, Fichtner, Grosse, Rose & Smith 1985; Hosea & Shampine 1996),
 * gamma = 2 - sqrt 2, for y' = f(y) with y = (x, v): a trapezoidal stage
 *   y_g = y_n + (gamma dt / 2) (f_n + f_g),
 * then BDF2 through y_n, y_g:
 *   y_1 = a y_g + b y_n + c dt f_1,  a = 1 / (gamma (2 - gamma)),
 *   b = -(1 - gamma)^2 / (gamma (2 - gamma)),  c = (1 - gamma) / (2 - gamma) = gamma / 2.
 * With f = (v, M^-1 F), F = -grad V - C v, eliminating the velocity leaves for each stage
 * the stationarity of an incremental potential like backward Euler's, with the step
 * h = gamma dt / 2 (the same in both stages: one Newton matrix, M / h^2 + H + C / h):
 *   m_j |x_j - x~_j|^2 / (2 h^2) + (x_j - x^d_j)^T C_j (x_j - x^d_j) / (2 h),
 *   TR:   x^d = x^n,             x~ = x^n + 2 h v^n + h^2 M^-1 (F^n + C v^n),
 *   BDF2: x^d = a x_g + b x^n,   x~ = x^d + h (a v_g + b v^n),
 * and the velocities v_g = (x_g - x^n)/h - v^n, v_1 = (x_1 - x^d)/h. F^n is the force at
 * the step's start (one more gradient, at the parameter's value at t_n), C in a stage's
 * terms the drag at the tangents of the stage's predicted state (second order; F^n keeps
 * the start's own).
 * The rotations live in the chart R = R^n exp([psi]) of the step's start (a vector space
 * within the step; its kinetic metric J |Jr(psi) psi'|^2 is J |psi'|^2 to O(psi^2), which
 * keeps second order), psi' = w^n at the start, the same two stages with J for m and the
 * torque -grad_psi V for F; the term J |psi - psi~|^2 / (2 h^2) has the gradient
 * Jr(psi)^-T J (psi - psi~) / h^2 in a material increment, its Hessian taken as J / h^2;
 * w^{n+1} = Jr(psi_1) psi'_1. Error estimate (Hosea & Shampine): the local error is
 * C3 dt^3 y''' + O(dt^4), C3 = (-3 gamma^2 + 4 gamma - 2) / (12 (2 - gamma)), y''' from the
 * divided difference of f over t_n, t_n + gamma dt, t_n + dt:
 *   eps = 2 C3 dt (f_n / gamma - f_g / (gamma (1 - gamma)) + f_1 / (1 - gamma)),
 * filtered, for stiff modes, by (I - c dt J_f)^-1, which for (x, v) is
 *   e_x = (M / h^2 + H + C / h)^-1 (M eps_x / h^2 + C eps_x / h + M eps_v / h),
 * the stage's factored Newton matrix: a stiff mode's estimate falls as its error does.
 * Backward Euler's estimate is the same filter of eps_x = dt (v^{n+1} - v^n) / 2 (its
 * difference from the trapezoidal rule), eps_v left out. The norm: max_j |e_x,j| / L. */
#include "rod_internal.h"

#include "core/core.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define TRB_G  (2.0 - 1.41421356237309504880)
#define TRB_A  (1.0 / (TRB_G * (2.0 - TRB_G)))
#define TRB_B  (-(1.0 - TRB_G) * (1.0 - TRB_G) / (TRB_G * (2.0 - TRB_G)))
#define TRB_C3 ((-3.0 * TRB_G * TRB_G + 4.0 * TRB_G - 2.0) / (12.0 * (2.0 - TRB_G)))

bc_rod_dynamics bc_rod_dynamics_default(void)
{
    bc_rod_dynamics d;
    d.mass_per_length = NAN;
    d.mass_profile = NULL;
    d.rotary_inertia = NAN;
    d.drag_normal = 0;
    d.drag_tangent = 0;
    d.integrator = BC_ROD_BACKWARD_EULER;
    d.dt_initial = 1e-3;
    d.dt_min = 1e-9;
    d.dt_max = 1e-1;
    d.tolerance = NAN;
    return d;
}

/* The lumped length of node j: h, h/2 at the ends. */
static double node_length(const bc_rod *r, int j)
{
    return (j == 0 || j == r->n) ? 0.5 * r->h : r->h;
}

/* Node j's drag matrix C_j from its tangent t. */
static void drag_matrix(const bc_rod *r, int j, const double *t, double C[9])
{
    double lj = node_length(r, j);
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++)
            C[3 * a + b] = lj * (r->dyn_ct * t[a] * t[b] + r->dyn_cn * ((a == b) - t[a] * t[b]));
}

static void mat3_vec(const double M[9], const double *v, double *out)
{
    for (int a = 0; a < 3; a++)
        out[a] = M[3 * a] * v[0] + M[3 * a + 1] * v[1] + M[3 * a + 2] * v[2];
}

static void cross3(const double *a, const double *b, double *c)
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* Jr(p)^-T d (transposed: -1/2) or Jr(p) d (the right Jacobian, for the rates) of SO(3):
 * Jr^-1 = I + [p]/2 + beta [p]^2, Jr = I - alpha [p] + delta [p]^2. */
static void jr_inv_t(const double *p, const double *d, double *out)
{
    double th2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2], th = sqrt(th2), beta;
    beta = th < 1e-4 ? 1.0 / 12 + th2 / 720 : 1 / th2 - (1 + cos(th)) / (2 * th * sin(th));
    double c1[3], c2[3];
    cross3(p, d, c1);
    cross3(p, c1, c2);
    for (int i = 0; i < 3; i++)
        out[i] = d[i] - 0.5 * c1[i] + beta * c2[i];
}

static void jr(const double *p, const double *d, double *out)
{
    double th2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2], th = sqrt(th2), al, de;
    if (th < 1e-4) {
        al = 0.5 - th2 / 24;
        de = 1.0 / 6 - th2 / 120;
    } else {
        al = (1 - cos(th)) / th2;
        de = (th - sin(th)) / (th2 * th);
    }
    double c1[3], c2[3];
    cross3(p, d, c1);
    cross3(p, c1, c2);
    for (int i = 0; i < 3; i++)
        out[i] = d[i] - al * c1[i] + de * c2[i];
}

/* psi = log(R0^T R) of segment s. */
static void chart(const bc_rod *r, int s, const double *R, double psi[3])
{
    double Q[9];
    rod_mulT(r->dyn_R0 + 9 * s, R + 9 * s, Q);
    rod_logm(Q, psi);
}

/* Node j's inertia m |x - xt|^2 / (2 h^2) about its target xt and drag (x - xd)^T C
 * (x - xd) / (2 h) from xd, C the drag's matrix at the step's tangent: the energy, the
 * gradient into g and the Hessian's block (backward Euler and each TR-BDF2 stage). */
static double node_terms(bc_rod *r, int j, const double *xt, const double *xd, double h,
                         double *g, int want_hess)
{
    double m = r->dyn_m[j], C[9], Ce[3], d[3], e[3], E = 0;
    const double *x = r->x + 3 * j;
    drag_matrix(r, j, r->dyn_T + 3 * j, C);
    for (int i = 0; i < 3; i++) {
        d[i] = x[i] - xt[i];
        e[i] = x[i] - xd[i];
    }
    mat3_vec(C, e, Ce);
    for (int i = 0; i < 3; i++) {
        E += 0.5 * m * d[i] * d[i] / (h * h) + 0.5 * e[i] * Ce[i] / h;
        g[6 * j + i] += m * d[i] / (h * h) + Ce[i] / h;
    }
    if (want_hess) {
        double H[9];
        for (int q = 0; q < 9; q++)
            H[q] = C[q] / h + (q % 4 == 0 ? m / (h * h) : 0.0);
        rod_add_block(r, 6 * j, 6 * j, H);
    }
    return E;
}

/* The TR-BDF2 stage's terms (dyn_mode 1). */
static double stage_terms(bc_rod *r, double *g, int want_hess)
{
    double h = r->dyn_dt, E = 0;
    int n = r->n;
    for (int j = 0; j <= n; j++)
        E += node_terms(r, j, r->dyn_xt + 3 * j, r->dyn_xd + 3 * j, h, g, want_hess);
    for (int s = 0; s < n; s++) {
        double J = r->dyn_j * r->h, psi[3], d[3], gd[3];
        chart(r, s, r->R, psi);
        for (int i = 0; i < 3; i++)
            d[i] = J * (psi[i] - r->dyn_pt[3 * s + i]) / (h * h);
        jr_inv_t(psi, d, gd);
        for (int i = 0; i < 3; i++) {
            E += 0.5 * d[i] * (psi[i] - r->dyn_pt[3 * s + i]);
            g[6 * s + 3 + i] += gd[i];
        }
        if (want_hess) {
            double H[9] = {0};
            H[0] = H[4] = H[8] = J / (h * h);
            rod_add_block(r, 6 * s + 3, 6 * s + 3, H);
        }
    }
    return E;
}

double rod_dynamics_terms(bc_rod *r, double *g, int want_hess)
{
    if (r->dyn_mode == 1)
        return stage_terms(r, g, want_hess);
    double dt = r->dyn_dt, E = 0;
    int n = r->n;
    for (int j = 0; j <= n; j++)
        E += node_terms(r, j, r->dyn_xp + 3 * j, r->dyn_x0 + 3 * j, dt, g, want_hess);
    for (int s = 0; s < n; s++) {
        double J = r->dyn_j * r->h, Q[9], phi[3];
        rod_mulT(r->dyn_Rp + 9 * s, r->R + 9 * s, Q);
        rod_logm(Q, phi);
        for (int i = 0; i < 3; i++) {
            E += 0.5 * J * phi[i] * phi[i] / (dt * dt);
            g[6 * s + 3 + i] += J * phi[i] / (dt * dt);
        }
        if (want_hess) {
            double H[9] = {0};
            H[0] = H[4] = H[8] = J / (dt * dt);
            rod_add_block(r, 6 * s + 3, 6 * s + 3, H);
        }
    }
    return E;
}

static int check_dyn(const bc_rod *r, const bc_rod_dynamics *d)
{
    int s;
    if ((s = bc_check_range("dynamics mass_per_length", d->mass_per_length, "kg/m", 0, true, 1e6,
                            false)) ||
        (!isnan(d->rotary_inertia) &&
         (s = bc_check_range("dynamics rotary_inertia", d->rotary_inertia, "kg m", 0, false, 1e6,
                             false))) ||
        (s = bc_check_range("dynamics drag_normal", d->drag_normal, "N s/m^2", 0, false, 1e9,
                            false)) ||
        (s = bc_check_range("dynamics drag_tangent", d->drag_tangent, "N s/m^2", 0, false, 1e9,
                            false)) ||
        (s = bc_check_range("dynamics dt_min", d->dt_min, "s", 0, true, 1e6, false)) ||
        (s = bc_check_range("dynamics dt_max", d->dt_max, "s", d->dt_min, false, 1e6, false)) ||
        (s = bc_check_range("dynamics dt_initial", d->dt_initial, "s", d->dt_min, false, d->dt_max,
                            false)) ||
        (!isnan(d->tolerance) && (s = bc_check_range("dynamics tolerance", d->tolerance,
                                                     "(of the length)", 1e-12, false, 0.1, false))))
        return s;
    for (int j = 0; d->mass_profile && j <= r->n; j++) {
        char name[48];
        snprintf(name, sizeof name, "dynamics mass_profile[%d]", j);
        if ((s = bc_check_range(name, d->mass_profile[j], "", 0, true, 1e6, false)))
            return s;
    }
    if (d->integrator != BC_ROD_BACKWARD_EULER && d->integrator != BC_ROD_ENERGY_CONSERVING &&
        d->integrator != BC_ROD_TR_BDF2)
        return bc_error(BC_ERR_INVALID,
                        "dynamics integrator = %d: must be 0 (backward Euler), 1 (energy "
                        "conserving) or 2 (TR-BDF2)",
                        d->integrator);
    if (d->integrator == BC_ROD_ENERGY_CONSERVING && (d->drag_normal != 0 || d->drag_tangent != 0 ||
                                                      r->def.self_contact || r->def.plane_contact))
        return bc_error(BC_ERR_INVALID, "dynamics: the energy-conserving integrator takes no "
                                        "drag and no contact (use TR-BDF2 or backward Euler)");
    if (d->integrator == BC_ROD_ENERGY_CONSERVING && !isnan(d->tolerance))
        return bc_error(BC_ERR_INVALID,
                        "dynamics tolerance = %g: the error control goes with TR-BDF2 and "
                        "backward Euler, not the energy-conserving integrator (leave it NaN)",
                        d->tolerance);
    return BC_OK;
}

int rod_dynamics_setup(bc_rod *r, const bc_rod_dynamics *d)
{
    int s = check_dyn(r, d);
    if (s)
        return s;
    size_t n1 = (size_t)r->n + 1, n = (size_t)r->n, nd = (size_t)r->ndof;
    if (!r->dyn_v) {
        r->dyn_v = bc_calloc(3 * n1, sizeof(double));
        r->dyn_w = bc_calloc(3 * n, sizeof(double));
        r->dyn_x0 = bc_calloc(3 * n1, sizeof(double));
        r->dyn_R0 = bc_calloc(9 * n, sizeof(double));
        r->dyn_xp = bc_calloc(3 * n1, sizeof(double));
        r->dyn_Rp = bc_calloc(9 * n, sizeof(double));
        r->dyn_T = bc_calloc(3 * n1, sizeof(double));
        r->dyn_m = bc_calloc(n1, sizeof(double));
        r->dyn_xt = bc_calloc(3 * n1, sizeof(double));
        r->dyn_xd = bc_calloc(3 * n1, sizeof(double));
        r->dyn_pt = bc_calloc(3 * n, sizeof(double));
        r->dyn_F0 = bc_calloc(nd, sizeof(double));
        r->dyn_xg = bc_calloc(3 * n1, sizeof(double));
        r->dyn_Rg = bc_calloc(9 * n, sizeof(double));
        r->dyn_vg = bc_calloc(3 * n1, sizeof(double));
        r->dyn_pg = bc_calloc(3 * n, sizeof(double));
        r->dyn_qg = bc_calloc(3 * n, sizeof(double));
        r->dyn_v1 = bc_calloc(3 * n1, sizeof(double));
        r->dyn_w1 = bc_calloc(3 * n, sizeof(double));
        r->dyn_eb = bc_calloc(nd, sizeof(double));
        r->dyn_ex = bc_calloc(nd, sizeof(double));
        if (!r->dyn_v || !r->dyn_w || !r->dyn_x0 || !r->dyn_R0 || !r->dyn_xp || !r->dyn_Rp ||
            !r->dyn_T || !r->dyn_m || !r->dyn_xt || !r->dyn_xd || !r->dyn_pt || !r->dyn_F0 ||
            !r->dyn_xg || !r->dyn_Rg || !r->dyn_vg || !r->dyn_pg || !r->dyn_qg || !r->dyn_v1 ||
            !r->dyn_w1 || !r->dyn_eb || !r->dyn_ex) {
            rod_dynamics_free(r);
            return bc_error(BC_ERR_NOMEM, "rod dynamics: out of memory for %zu nodes", n1);
        }
    }
    memset(r->dyn_v, 0, sizeof(double) * 3 * n1);
    memset(r->dyn_w, 0, sizeof(double) * 3 * n);
    double a = r->def.self_contact || r->def.plane_contact ? r->def.tube_radius : 0;
    r->dyn_mu = d->mass_per_length;
    r->dyn_j = !isnan(d->rotary_inertia) ? d->rotary_inertia
               : a > 0                   ? d->mass_per_length * 0.25 * a * a
                       : d->mass_per_length * 1e-6 * r->def.length * r->def.length;
    r->dyn_cn = d->drag_normal;
    r->dyn_ct = d->drag_tangent;
    r->dyn_dtmin = d->dt_min;
    r->dyn_dtmax = d->dt_max;
    r->dyn_step = d->dt_initial;
    r->dyn_integrator = d->integrator;
    r->dyn_tol = d->tolerance;
    r->dyn_err = NAN;
    r->dyn_mode = 0;
    if (d->integrator == BC_ROD_ENERGY_CONSERVING)
        r->dyn_j = 0; /* (the frames follow the positions) */
    for (size_t j = 0; j < n1; j++)
        r->dyn_m[j] =
            r->dyn_mu * node_length(r, (int)j) * (d->mass_profile ? d->mass_profile[j] : 1);
    /* the time scale of the error control: the period of the first mode, of bending
     * (the cantilever's 1.8751^2 sqrt(B / (mu L^4))) and of the weight (the hanging
     * chain's 1.2024 sqrt(g / L), g = w / mu), added in omega^2, the mass the mean */
    double mtot = 0, L = r->def.length;
    for (size_t j = 0; j < n1; j++)
        mtot += r->dyn_m[j];
    double mu = mtot / L, wB = 1.8751040687 * 1.8751040687 * sqrt(r->B1 / (mu * L * L * L * L)),
           wg = 1.2024 * sqrt(fabs(r->def.weight_per_length) / (mu * L));
    r->dyn_tau = 2 * 3.14159265358979323846 / sqrt(wB * wB + wg * wg);
    r->dyn_t = 0;
    r->dyn_on = 1;
    return BC_OK;
}

int bc_rod_dynamics_start(bc_rod *r, const bc_rod_dynamics *d)
{
    if (!r || !d)
        return bc_error(BC_ERR_INVALID, "rod dynamics: NULL argument");
    int s = check_dyn(r, d);
    if (s)
        return s;
    bc_rod_stats st;
    memset(&st, 0, sizeof st);
    /* the user's load at t = 0 from the current state: also the first step's */
    if ((s = rod_user_load(r, 0.0)) || (s = rod_loaded(r, &st)))
        return s;
    s = rod_dynamics_setup(r, d);
    r->load_due = 0;
    return s;
}

void rod_dynamics_free(bc_rod *r)
{
    double **a[] = {&r->dyn_v,  &r->dyn_w,  &r->dyn_x0, &r->dyn_R0, &r->dyn_xp, &r->dyn_Rp,
                    &r->dyn_T,  &r->dyn_m,  &r->dyn_xt, &r->dyn_xd, &r->dyn_pt, &r->dyn_F0,
                    &r->dyn_xg, &r->dyn_Rg, &r->dyn_vg, &r->dyn_pg, &r->dyn_qg, &r->dyn_v1,
                    &r->dyn_w1, &r->dyn_eb, &r->dyn_ex};
    for (size_t i = 0; i < sizeof a / sizeof a[0]; i++) {
        bc_free(*a[i]);
        *a[i] = NULL;
    }
}

/* The unit tangents of the positions x (central differences, one-sided at the ends). */
static void tangents(bc_rod *r, const double *x)
{
    int n = r->n;
    for (int j = 0; j <= n; j++) {
        int ja = j > 0 ? j - 1 : 0, jb = j < n ? j + 1 : n;
        double t[3], l = 0;
        for (int i = 0; i < 3; i++) {
            t[i] = x[3 * jb + i] - x[3 * ja + i];
            l += t[i] * t[i];
        }
        l = sqrt(l);
        for (int i = 0; i < 3; i++)
            r->dyn_T[3 * j + i] = l > 0 ? t[i] / l : 0;
    }
}

/* The step's start: the state, its tangents, the predicted state. */
void rod_dynamics_begin(bc_rod *r, double dt)
{
    int n = r->n;
    rod_save(r, r->dyn_x0, r->dyn_R0);
    tangents(r, r->x);
    for (int j = 0; j <= n; j++)
        for (int i = 0; i < 3; i++)
            r->dyn_xp[3 * j + i] = r->x[3 * j + i] + dt * r->dyn_v[3 * j + i];
    for (int s = 0; s < n; s++) {
        double p[3] = {dt * r->dyn_w[3 * s], dt * r->dyn_w[3 * s + 1], dt * r->dyn_w[3 * s + 2]},
               E[9];
        rod_expm(p, E);
        rod_mul(r->R + 9 * s, E, r->dyn_Rp + 9 * s);
    }
}

void rod_dynamics_accept(bc_rod *r, double dt)
{
    int n = r->n;
    if (r->dyn_integrator == BC_ROD_BACKWARD_EULER)
        for (int j = 0; j <= n; j++)
            for (int i = 0; i < 3; i++)
                r->dyn_v[3 * j + i] = (r->x[3 * j + i] - r->dyn_x0[3 * j + i]) / dt;
    for (int q = 0; q < n; q++) {
        double Q[9], phi[3];
        rod_mulT(r->dyn_R0 + 9 * q, r->R + 9 * q, Q);
        rod_logm(Q, phi);
        for (int i = 0; i < 3; i++)
            r->dyn_w[3 * q + i] = phi[i] / dt;
    }
    r->dyn_t += dt;
}

double rod_dynamics_kinetic(const bc_rod *r)
{
    double K = 0;
    for (int j = 0; j <= r->n; j++) {
        double m = r->dyn_m[j];
        for (int i = 0; i < 3; i++)
            K += 0.5 * m * r->dyn_v[3 * j + i] * r->dyn_v[3 * j + i];
    }
    for (int q = 0; q < r->n; q++)
        for (int i = 0; i < 3; i++)
            K += 0.5 * r->dyn_j * r->h * r->dyn_w[3 * q + i] * r->dyn_w[3 * q + i];
    return K;
}

/* x = A^-1 b with the factor Newton left (the last stage's matrix, at or next to its
 * solution), b and x indexed by equation. */
static void factor_solve(bc_rod *r, const double *b, double *x) { rod_factor_solve(r, b, x); }

/* The filtered estimate: e = A^-1 rhs (rhs raw-indexed in dyn_eb), max |e_x| / L over the
 * nodes clear of the plane (within 1e-3 L of it the penalty's onset, a kink in the force
 * over a softplus of 1e-10 L, has no third derivative to estimate: the control would halve
 * the steps to dt_min there; the nodes' neighbours still carry the contact's effect). */
static double filtered_error(bc_rod *r)
{
    int nd = r->ndof;
    double *b = r->dyn_ex, *x = r->gm;
    for (int I = 0; I < nd; I++)
        if (r->eq[I] >= 0)
            b[r->eq[I]] = r->dyn_eb[I];
    factor_solve(r, b, x);
    double e = 0;
    const double *pp = r->def.plane_point, *pn = r->def.plane_normal;
    double nn = sqrt(pn[0] * pn[0] + pn[1] * pn[1] + pn[2] * pn[2]);
    for (int I = 0; I < nd; I++) {
        if (r->eq[I] < 0 || I % 6 >= 3)
            continue;
        if (r->def.plane_contact && nn > 0) {
            const double *xj = r->x + 3 * (I / 6);
            double gap =
                ((xj[0] - pp[0]) * pn[0] + (xj[1] - pp[1]) * pn[1] + (xj[2] - pp[2]) * pn[2]) / nn -
                rod_radius(r, I / 6);
            if (gap < 1e-3 * r->def.length)
                continue;
        }
        e = fmax(e, fabs(x[r->eq[I]]));
    }
    e /= r->def.length;
    return isfinite(e) ? e : INFINITY;
}

/* Backward Euler's estimate: eps_x = dt (v^{n+1} - v^n) / 2, filtered. */
static double be_error(bc_rod *r, double dt)
{
    int n = r->n;
    memset(r->dyn_eb, 0, sizeof(double) * (size_t)r->ndof);
    for (int j = 0; j <= n; j++) {
        double e[3], C[9], Ce[3];
        for (int i = 0; i < 3; i++) {
            double v1 = (r->x[3 * j + i] - r->dyn_x0[3 * j + i]) / dt;
            e[i] = 0.5 * dt * (v1 - r->dyn_v[3 * j + i]);
        }
        drag_matrix(r, j, r->dyn_T + 3 * j, C);
        mat3_vec(C, e, Ce);
        for (int i = 0; i < 3; i++)
            r->dyn_eb[6 * j + i] = r->dyn_m[j] * e[i] / (dt * dt) + Ce[i] / dt;
    }
    for (int s = 0; s < n; s++) {
        double psi[3], J = r->dyn_j * r->h;
        chart(r, s, r->R, psi);
        for (int i = 0; i < 3; i++)
            r->dyn_eb[6 * s + 3 + i] = J * 0.5 * (psi[i] / dt - r->dyn_w[3 * s + i]) / dt;
    }
    return filtered_error(r);
}

/* Set the parameter from the program at t. */
static int program_at(bc_rod *r, bc_rod_program program, void *ctx, int param, double t)
{
    if (!program)
        return BC_OK;
    double p = program(t, ctx);
    if (!isfinite(p))
        return bc_error(BC_ERR_INVALID, "rod advance: the program gives %g at t = %g s", p, t);
    rod_param_set(r, param, p);
    return BC_OK;
}

/* The round-off floor of the scaled residual with the inertia of a step h: positions
 * stored absolutely carry eps |x|, which the inertia term's gradient m (x - x~) / h^2
 * multiplies by m / h^2 (at small steps far above the stiff segments' floor, rod.c). */
static double inertia_floor(const bc_rod *r, double h)
{
    double mmax = 0, xm = r->def.length;
    for (int j = 0; j <= r->n; j++) {
        mmax = fmax(mmax, r->dyn_m[j]);
        for (int i = 0; i < 3; i++)
            xm = fmax(xm, fabs(r->x[3 * j + i]));
    }
    return 4096.0 * 2.2e-16 * xm * mmax / (h * h) / r->fscale;
}

/* Newton on the step's incremental potential (mode 0: backward Euler's, 1: a TR-BDF2
 * stage's; step h) from the current state, the floor raised to the inertia's. */
static int step_newton(bc_rod *r, int mode, double h, int *its)
{
    r->fresh = 0;
    rod_apply_held(r);
    r->dyn_dt = h;
    r->dyn_mode = mode;
    r->dyn_active = 1;
    double floor0 = r->tol_floor;
    r->tol_floor = fmax(floor0, inertia_floor(r, h));
    int s = rod_newton(r, its);
    r->tol_floor = floor0;
    r->dyn_active = 0;
    r->dyn_mode = 0;
    return s;
}

/* Positions x0 + f v (f scalar) into out. */
static void advect(const bc_rod *r, const double *x0, const double *v, double f, double *out)
{
    for (int k = 0; k < 3 * (r->n + 1); k++)
        out[k] = x0[k] + f * v[k];
}

/* The frames R^n exp([psi]) for psi = p + f q (chart values of the segments). */
static void chart_frames(bc_rod *r, const double *p, const double *q, double f)
{
    for (int s = 0; s < r->n; s++) {
        double ps[3], E[9];
        for (int i = 0; i < 3; i++)
            ps[i] = (p ? p[3 * s + i] : 0) + f * q[3 * s + i];
        rod_expm(ps, E);
        rod_mul(r->dyn_R0 + 9 * s, E, r->R + 9 * s);
    }
}

/* One TR-BDF2 step of dt from dyn_x0, dyn_R0 with dyn_v, dyn_w (the parameter at t_n set):
 * the state at its end, the velocities into dyn_v1, dyn_w1, the error estimate into *err
 * when asked. */
static int trbdf2_step(bc_rod *r, double dt, bc_rod_program program, void *ctx, int param, int *its,
                       double *err)
{
    int n = r->n, s, nd = r->ndof;
    const double g = TRB_G, a = TRB_A, b = TRB_B, h = 0.5 * TRB_G * dt;
    const double *x0 = r->dyn_x0, *v0 = r->dyn_v, *w0 = r->dyn_w;
    double *F0 = r->dyn_F0;
    /* the start's forces and torques at t_n: -grad V - C v, -grad_psi V */
    rod_assemble(r, F0, 0, NULL);
    for (int I = 0; I < nd; I++)
        F0[I] = -F0[I];
    for (int j = 0; j <= n; j++) {
        double C[9], Cv[3];
        drag_matrix(r, j, r->dyn_T + 3 * j, C);
        mat3_vec(C, v0 + 3 * j, Cv);
        for (int i = 0; i < 3; i++)
            F0[6 * j + i] -= Cv[i];
    }
    /* TR stage to t + gamma dt: predicted state, its tangents, the target */
    double *xg = r->dyn_xg, *vg = r->dyn_vg, *pg = r->dyn_pg, *qg = r->dyn_qg;
    advect(r, x0, v0, g * dt, r->x);
    tangents(r, r->x);
    for (int j = 0; j <= n; j++) {
        double C[9], Cv[3];
        drag_matrix(r, j, r->dyn_T + 3 * j, C);
        mat3_vec(C, v0 + 3 * j, Cv);
        for (int i = 0; i < 3; i++) {
            int k = 3 * j + i;
            r->dyn_xd[k] = x0[k];
            r->dyn_xt[k] = x0[k] + 2 * h * v0[k] + h * h * (F0[6 * j + i] + Cv[i]) / r->dyn_m[j];
        }
    }
    double J = r->dyn_j * r->h;
    for (int q = 0; q < n; q++)
        for (int i = 0; i < 3; i++)
            r->dyn_pt[3 * q + i] =
                2 * h * w0[3 * q + i] + (J > 0 ? h * h * F0[6 * q + 3 + i] / J : 0);
    chart_frames(r, NULL, w0, g * dt);
    if ((s = program_at(r, program, ctx, param, r->dyn_t + g * dt)) ||
        (s = step_newton(r, 1, h, its)))
        return s;
    rod_save(r, xg, r->dyn_Rg);
    for (int k = 0; k < 3 * (n + 1); k++)
        vg[k] = (xg[k] - x0[k]) / h - v0[k];
    for (int q = 0; q < n; q++) {
        chart(r, q, r->R, pg + 3 * q);
        for (int i = 0; i < 3; i++)
            qg[3 * q + i] = pg[3 * q + i] / h - w0[3 * q + i];
    }
    /* BDF2 stage to t + dt */
    advect(r, xg, vg, (1 - g) * dt, r->x);
    tangents(r, r->x);
    for (int k = 0; k < 3 * (n + 1); k++) {
        r->dyn_xd[k] = a * xg[k] + b * x0[k];
        r->dyn_xt[k] = r->dyn_xd[k] + h * (a * vg[k] + b * v0[k]);
    }
    for (int k = 0; k < 3 * n; k++)
        r->dyn_pt[k] = a * pg[k] + h * (a * qg[k] + b * w0[k]);
    chart_frames(r, pg, qg, (1 - g) * dt);
    if ((s = program_at(r, program, ctx, param, r->dyn_t + dt)) || (s = step_newton(r, 1, h, its)))
        return s;
    double *v1 = r->dyn_v1, *w1 = r->dyn_w1;
    for (int k = 0; k < 3 * (n + 1); k++)
        v1[k] = (r->x[k] - r->dyn_xd[k]) / h;
    double *q1 = r->dyn_ex; /* (scratch: the chart's rates at the end) */
    for (int q = 0; q < n; q++) {
        double p1[3];
        chart(r, q, r->R, p1);
        for (int i = 0; i < 3; i++)
            q1[3 * q + i] = (p1[i] - a * pg[3 * q + i]) / h;
        jr(p1, q1 + 3 * q, w1 + 3 * q);
    }
    if (!err)
        return BC_OK;
    /* the embedded estimate, in M-weighted form for the filter */
    const double k3 = 2 * TRB_C3 * dt, c0 = 1 / g, cg = -1 / (g * (1 - g)), c1 = 1 / (1 - g);
    memset(r->dyn_eb, 0, sizeof(double) * (size_t)nd);
    for (int j = 0; j <= n; j++) {
        double m = r->dyn_m[j], ex[3], C[9], Ce[3];
        for (int i = 0; i < 3; i++) {
            int k = 3 * j + i;
            ex[i] = k3 * (c0 * v0[k] + cg * vg[k] + c1 * v1[k]);
        }
        drag_matrix(r, j, r->dyn_T + 3 * j, C);
        mat3_vec(C, ex, Ce);
        for (int i = 0; i < 3; i++) {
            int k = 3 * j + i;
            double f0 = F0[6 * j + i], fg = m * (vg[k] - v0[k]) / h - f0,
                   f1 = m * (v1[k] - a * vg[k] - b * v0[k]) / h;
            double mev = k3 * (c0 * f0 + cg * fg + c1 * f1);
            r->dyn_eb[6 * j + i] = m * ex[i] / (h * h) + Ce[i] / h + mev / h;
        }
    }
    for (int q = 0; q < n; q++)
        for (int i = 0; i < 3; i++) {
            int k = 3 * q + i;
            double e = k3 * (c0 * w0[k] + cg * qg[k] + c1 * q1[k]);
            double f0 = F0[6 * q + 3 + i], fg = J * (qg[k] - w0[k]) / h - f0,
                   f1 = J * (q1[k] - a * qg[k] - b * w0[k]) / h;
            double mev = k3 * (c0 * f0 + cg * fg + c1 * f1);
            r->dyn_eb[6 * q + 3 + i] = J * e / (h * h) + mev / h;
        }
    *err = filtered_error(r);
    return BC_OK;
}

int bc_rod_advance(bc_rod *r, double t_end, bc_rod_program program, void *ctx, bc_rod_stats *stats)
{
    if (!r)
        return bc_error(BC_ERR_INVALID, "rod advance: NULL rod");
    if (!r->dyn_on)
        return bc_error(BC_ERR_INVALID, "rod advance: start the dynamics first "
                                        "(bc_rod_dynamics_start)");
    if (!(t_end > r->dyn_t) || !isfinite(t_end))
        return bc_error(BC_ERR_INVALID,
                        "rod advance: t_end = %g s: must be after the current "
                        "time, %g s",
                        t_end, r->dyn_t);
    bc_rod_stats st;
    memset(&st, 0, sizeof st);
    double t0 = bc_wall_time();
    int s = BC_OK, param = r->def.param, integ = r->dyn_integrator;
    int control = !isnan(r->dyn_tol) && integ != BC_ROD_ENERGY_CONSERVING;
    int after_reject = 0;
    double p_accepted = rod_param_get(r, param);
    while (r->dyn_t < t_end) {
        /* the last step lands on t_end; a sliver of round-off left is no step at all (a
         * step of 1e-13 s would make the inertia 1e26 times the stiffness) */
        double left = t_end - r->dyn_t;
        if (left <= 1e-9 * r->dyn_step) {
            r->dyn_t = t_end;
            break;
        }
        double dt = left < 1.01 * r->dyn_step ? left : r->dyn_step;
        /* the user's load at the step's start t_n from x^n, held through the step (and its
         * retries, which start from there again) */
        if (r->load_due) {
            if ((s = rod_user_load(r, r->dyn_t)))
                break;
            r->load_due = 0;
        }
        rod_dynamics_begin(r, dt);
        int its = 0;
        double err = NAN;
        if (integ == BC_ROD_TR_BDF2) {
            /* (the start's forces at the program's value at t_n) */
            if ((s = program_at(r, program, ctx, param, r->dyn_t)))
                break;
            s = trbdf2_step(r, dt, program, ctx, param, &its, control ? &err : NULL);
            if (s == BC_ERR_INVALID) {
                /* (the program's value, not the step: the last accepted state) */
                rod_restore(r, r->dyn_x0, r->dyn_R0);
                rod_param_set(r, param, p_accepted);
                rod_apply_held(r);
                break;
            }
        } else {
            if ((s = program_at(r, program, ctx, param, r->dyn_t + dt)))
                break;
            if (integ == BC_ROD_ENERGY_CONSERVING) {
                double *v0 = r->dyn_xp; /* the velocities at the start, kept for a retry */
                memcpy(v0, r->dyn_v, sizeof(double) * 3 * ((size_t)r->n + 1));
                s = rod_dg_step(r, dt, r->dyn_m, &its);
                if (s)
                    memcpy(r->dyn_v, v0, sizeof(double) * 3 * ((size_t)r->n + 1));
            } else {
                /* start Newton from the predicted state */
                rod_restore(r, r->dyn_xp, r->dyn_Rp);
                s = step_newton(r, 0, dt, &its);
                if (!s && control)
                    err = be_error(r, dt);
            }
        }
        st.iterations += its;
        /* the error control's factor for the next step: (tol / err)^(1 / (order + 1)) */
        /* the target: tol per period T1 (an error per unit time), a step shorter than
         * T1 / 1000 counted as that long (at tiny steps a stiff mode the load excites, the
         * stiff segments' ringing, would otherwise hold the steps at its period: its error
         * does not fall with the step while the target did) */
        double fac = 1, target = control ? r->dyn_tol * fmin(1, fmax(dt / r->dyn_tau, 1e-3)) : 0;
        if (!s && control) {
            double ex = integ == BC_ROD_TR_BDF2 ? 1.0 / 3 : 0.5;
            fac = err > 0 ? 0.9 * pow(target / err, ex) : 4;
            fac = fmin(fmax(fac, 0.2), after_reject ? 1 : 4);
        }
        if (s || (control && err > target)) {
            /* back to the step's start, a shorter step */
            bc_clear_error();
            rod_restore(r, r->dyn_x0, r->dyn_R0);
            rod_param_set(r, param, p_accepted);
            st.rejected++;
            r->dyn_step = s ? 0.5 * dt : fac * dt;
            after_reject = 1;
            if (r->dyn_step < r->dyn_dtmin) {
                /* the last accepted state, with its parameter */
                rod_apply_held(r);
                s = bc_error(BC_ERR_NO_CONVERGENCE,
                             "rod advance: the time step fell below dt_min = %g s at t = %g s",
                             r->dyn_dtmin, r->dyn_t);
                break;
            }
            s = BC_OK;
            continue;
        }
        if (integ == BC_ROD_TR_BDF2) {
            memcpy(r->dyn_v, r->dyn_v1, sizeof(double) * 3 * ((size_t)r->n + 1));
            memcpy(r->dyn_w, r->dyn_w1, sizeof(double) * 3 * (size_t)r->n);
            r->dyn_t += dt;
        } else
            rod_dynamics_accept(r, dt);
        r->dyn_err = err;
        r->load_due = 1;
        p_accepted = rod_param_get(r, param);
        st.steps++;
        if (control) {
            /* (a step cut short to land on t_end does not shrink the next) */
            double next = fac * dt;
            if (dt < r->dyn_step && next < r->dyn_step)
                next = r->dyn_step;
            r->dyn_step = fmin(fmax(next, r->dyn_dtmin), r->dyn_dtmax);
            after_reject = 0;
            continue;
        }
        /* (the discrete gradient's Newton takes two iterations more: it confirms its
         * round-off floor; TR-BDF2's counts two stages) */
        int easy = integ == BC_ROD_ENERGY_CONSERVING ? 5 : integ == BC_ROD_TR_BDF2 ? 6 : 3;
        int hard = integ == BC_ROD_TR_BDF2 ? easy + 8 : easy + 5;
        if (its <= easy)
            r->dyn_step = fmin(1.5 * r->dyn_step, r->dyn_dtmax);
        else if (its >= hard)
            r->dyn_step = fmax(0.7 * r->dyn_step, r->dyn_dtmin);
    }
    st.residual = r->residual;
    st.time_s = bc_wall_time() - t0;
    st.status = s;
    if (stats)
        *stats = st;
    return s;
}

int bc_rod_dynamics_state(bc_rod *r, double *t, double *kinetic, double *potential, double *dt)
{
    if (!r)
        return bc_error(BC_ERR_INVALID, "rod dynamics state: NULL rod");
    if (!r->dyn_on)
        return bc_error(BC_ERR_INVALID, "rod dynamics state: the dynamics has not started");
    if (t)
        *t = r->dyn_t;
    if (dt)
        *dt = r->dyn_step;
    if (kinetic)
        *kinetic = rod_dynamics_kinetic(r);
    if (potential) {
        int act = r->dyn_active;
        r->dyn_active = 0;
        *potential = rod_assemble(r, r->gm, 0, NULL);
        r->dyn_active = act;
    }
    return BC_OK;
}

double bc_rod_dynamics_error(const bc_rod *r) { return r && r->dyn_on ? r->dyn_err : NAN; }
