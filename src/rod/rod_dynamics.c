/* The rod's motion (rod.h, "Dynamics"): backward Euler written as the minimisation of an
 * incremental potential, so that each step is a statics solve (rod_solve.c's Newton, the
 * exact Hessian of the rod's potential) with three more terms (Kane, Marsden, Ortiz & West
 * 2000, the variational view of implicit integrators; the form used by incremental
 * potential contact solvers):
 *   inertia    m_j |x_j - x_j^p|^2 / (2 dt^2),   x^p = x^n + dt v^n,
 *   rotation   J |log(R_s^{pT} R_s)|^2 / (2 dt^2), R^p = R^n exp(dt [w^n]),
 *   drag       (x_j - x_j^n)^T C_j (x_j - x_j^n) / (2 dt).
 * Stationarity gives m (x - x^n - dt v^n) / dt^2 + C (x - x^n)/dt + grad V = 0, backward
 * Euler for m a = -grad V - C v. The rotation term's gradient with respect to a material
 * increment psi of R_s is J phi / dt^2 exactly for an isotropic J (the right Jacobian of
 * log maps phi to itself), its Hessian taken as J / dt^2 (exact at phi = 0; the rotary
 * inertia of a slender tube is small beside its bending stiffness over a step, so Newton's
 * rate is kept). The drag's tangent is the step's start's, so the drag term is quadratic. */
#include "rod_internal.h"

#include "core/core.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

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
    return d;
}

/* The lumped length of node j: h, h/2 at the ends. */
static double node_length(const bc_rod *r, int j)
{
    return (j == 0 || j == r->n) ? 0.5 * r->h : r->h;
}

double rod_dynamics_terms(bc_rod *r, double *g, int want_hess)
{
    double dt = r->dyn_dt, E = 0;
    int n = r->n;
    for (int j = 0; j <= n; j++) {
        double lj = node_length(r, j), m = r->dyn_m[j];
        const double *x = r->x + 3 * j, *xp = r->dyn_xp + 3 * j, *x0 = r->dyn_x0 + 3 * j;
        const double *t = r->dyn_T + 3 * j;
        double d[3], e[3], C[9];
        for (int i = 0; i < 3; i++) {
            d[i] = x[i] - xp[i];
            e[i] = x[i] - x0[i];
        }
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++)
                C[3 * a + b] =
                    lj * (r->dyn_ct * t[a] * t[b] + r->dyn_cn * ((a == b) - t[a] * t[b]));
        double Ce[3];
        for (int a = 0; a < 3; a++)
            Ce[a] = C[3 * a] * e[0] + C[3 * a + 1] * e[1] + C[3 * a + 2] * e[2];
        for (int i = 0; i < 3; i++) {
            E += 0.5 * m * d[i] * d[i] / (dt * dt) + 0.5 * e[i] * Ce[i] / dt;
            g[6 * j + i] += m * d[i] / (dt * dt) + Ce[i] / dt;
        }
        if (want_hess) {
            double H[9];
            for (int q = 0; q < 9; q++)
                H[q] = C[q] / dt + (q % 4 == 0 ? m / (dt * dt) : 0.0);
            rod_add_block(r, 6 * j, 6 * j, H);
        }
    }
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
                            false)))
        return s;
    for (int j = 0; d->mass_profile && j <= r->n; j++) {
        char name[48];
        snprintf(name, sizeof name, "dynamics mass_profile[%d]", j);
        if ((s = bc_check_range(name, d->mass_profile[j], "", 0, true, 1e6, false)))
            return s;
    }
    if (d->integrator != BC_ROD_BACKWARD_EULER && d->integrator != BC_ROD_ENERGY_CONSERVING)
        return bc_error(BC_ERR_INVALID,
                        "dynamics integrator = %d: must be 0 (backward Euler) or 1 (energy "
                        "conserving)",
                        d->integrator);
    if (d->integrator == BC_ROD_ENERGY_CONSERVING && (d->drag_normal != 0 || d->drag_tangent != 0 ||
                                                      r->def.self_contact || r->def.plane_contact))
        return bc_error(BC_ERR_INVALID, "dynamics: the energy-conserving integrator takes no "
                                        "drag and no contact (use backward Euler)");
    return BC_OK;
}

int rod_dynamics_setup(bc_rod *r, const bc_rod_dynamics *d)
{
    int s = check_dyn(r, d);
    if (s)
        return s;
    size_t n1 = (size_t)r->n + 1, n = (size_t)r->n;
    if (!r->dyn_v) {
        r->dyn_v = bc_calloc(3 * n1, sizeof(double));
        r->dyn_w = bc_calloc(3 * n, sizeof(double));
        r->dyn_x0 = bc_calloc(3 * n1, sizeof(double));
        r->dyn_R0 = bc_calloc(9 * n, sizeof(double));
        r->dyn_xp = bc_calloc(3 * n1, sizeof(double));
        r->dyn_Rp = bc_calloc(9 * n, sizeof(double));
        r->dyn_T = bc_calloc(3 * n1, sizeof(double));
        r->dyn_m = bc_calloc(n1, sizeof(double));
        if (!r->dyn_v || !r->dyn_w || !r->dyn_x0 || !r->dyn_R0 || !r->dyn_xp || !r->dyn_Rp ||
            !r->dyn_T || !r->dyn_m) {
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
    if (d->integrator == BC_ROD_ENERGY_CONSERVING)
        r->dyn_j = 0; /* (the frames follow the positions) */
    for (size_t j = 0; j < n1; j++)
        r->dyn_m[j] =
            r->dyn_mu * node_length(r, (int)j) * (d->mass_profile ? d->mass_profile[j] : 1);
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
    double **a[] = {&r->dyn_v,  &r->dyn_w,  &r->dyn_x0, &r->dyn_R0,
                    &r->dyn_xp, &r->dyn_Rp, &r->dyn_T,  &r->dyn_m};
    for (size_t i = 0; i < sizeof a / sizeof a[0]; i++) {
        bc_free(*a[i]);
        *a[i] = NULL;
    }
}

/* The step's start: the state, its tangents, the predicted state. */
void rod_dynamics_begin(bc_rod *r, double dt)
{
    int n = r->n;
    rod_save(r, r->dyn_x0, r->dyn_R0);
    for (int j = 0; j <= n; j++) {
        int ja = j > 0 ? j - 1 : 0, jb = j < n ? j + 1 : n;
        double t[3], l = 0;
        for (int i = 0; i < 3; i++) {
            t[i] = r->x[3 * jb + i] - r->x[3 * ja + i];
            l += t[i] * t[i];
        }
        l = sqrt(l);
        for (int i = 0; i < 3; i++)
            r->dyn_T[3 * j + i] = l > 0 ? t[i] / l : 0;
        for (int i = 0; i < 3; i++)
            r->dyn_xp[3 * j + i] = r->x[3 * j + i] + dt * r->dyn_v[3 * j + i];
    }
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
    int s = BC_OK, param = r->def.param;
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
        if (program) {
            double p = program(r->dyn_t + dt, ctx);
            if (!isfinite(p)) {
                s = bc_error(BC_ERR_INVALID, "rod advance: the program gives %g at t = %g s", p,
                             r->dyn_t + dt);
                break;
            }
            rod_param_set(r, param, p);
        }
        int its = 0;
        if (r->dyn_integrator == BC_ROD_ENERGY_CONSERVING) {
            double *v0 = r->dyn_xp; /* the velocities at the start, kept for a retry */
            memcpy(v0, r->dyn_v, sizeof(double) * 3 * ((size_t)r->n + 1));
            s = rod_dg_step(r, dt, r->dyn_m, &its);
            if (s)
                memcpy(r->dyn_v, v0, sizeof(double) * 3 * ((size_t)r->n + 1));
        } else {
            /* start Newton from the predicted state */
            rod_restore(r, r->dyn_xp, r->dyn_Rp);
            rod_apply_held(r);
            r->dyn_dt = dt;
            r->dyn_active = 1;
            s = rod_newton(r, &its);
            r->dyn_active = 0;
        }
        st.iterations += its;
        if (s) {
            /* back to the step's start, a shorter step */
            bc_clear_error();
            rod_restore(r, r->dyn_x0, r->dyn_R0);
            st.rejected++;
            r->dyn_step = 0.5 * dt;
            if (r->dyn_step < r->dyn_dtmin) {
                /* the last accepted state, with its parameter */
                rod_param_set(r, param, p_accepted);
                rod_restore(r, r->dyn_x0, r->dyn_R0);
                rod_apply_held(r);
                s = bc_error(BC_ERR_NO_CONVERGENCE,
                             "rod advance: the time step fell below dt_min = %g s at t = %g s",
                             r->dyn_dtmin, r->dyn_t);
                break;
            }
            s = BC_OK;
            continue;
        }
        rod_dynamics_accept(r, dt);
        r->load_due = 1;
        p_accepted = rod_param_get(r, param);
        st.steps++;
        /* (the discrete gradient's Newton takes two iterations more: it confirms its
         * round-off floor) */
        int easy = r->dyn_integrator == BC_ROD_ENERGY_CONSERVING ? 5 : 3;
        if (its <= easy)
            r->dyn_step = fmin(1.5 * r->dyn_step, r->dyn_dtmax);
        else if (its >= easy + 5)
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
