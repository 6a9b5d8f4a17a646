/* The rod's motion (rod.h, "Dynamics": backward Euler as an incremental potential):
 *   - a released cantilever oscillates at its first bending mode, omega_1 = 1.8751^2
 *     sqrt(B / (mu L^4)) (Euler-Bernoulli), to 3e-3 at N = 50, and its amplitude decays as
 *     backward Euler's factor 1 / |1 - i omega dt| a step predicts, to 1%;
 *   - a hanging rod whose natural curvature ramps up settles, with drag, onto the static
 *     solution of the same loads (bc_rod_solve), its energy falling once the ramp is over;
 *   - the energy-conserving integrator (midpoint, discrete gradient) keeps K + V over 10^4
 *     steps of a free oscillation to round-off;
 *   - a cantilever released at rest under constant node forces settles onto their static
 *     equilibrium, the same from the array and from the load callback; a callback's stop;
 *   - bad input. */
#include "bubblecast/exp_rod.h"
#include "bubblecast/io.h"
#include "bubblecast/rod.h"
#include "test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI BC_PI_TEST

static bc_rod_def cantilever(int n)
{
    bc_rod_def d = bc_rod_def_default();
    d.length = 1;
    d.segments = n;
    d.bending_stiffness = 1;
    d.weight_per_length = 0;
    d.stretch_stiffness = 1e6;
    d.tolerance = 1e-11;
    d.param = BC_ROD_PARAM_END_FORCE;
    d.param_direction[0] = 0, d.param_direction[1] = -1, d.param_direction[2] = 0;
    return d;
}

static double zero(double t, void *ctx)
{
    (void)t, (void)ctx;
    return 0;
}

/* The period of the released cantilever with steps of dt: the mean of the intervals
 * between the tip's upward crossings of y = 0 over three periods. */
static double released_period(int n, double dt, const double *mass, double *decay)
{
    bc_rod_def d = cantilever(n);
    bc_rod *r = NULL;
    if (bc_rod_create(&d, &r)) {
        T_FAIL("create: %s", bc_last_error());
        return NAN;
    }
    bc_rod_point p;
    CHECK_OK(bc_rod_solve(r, 0.03, &p, NULL)); /* tip down by F L^3 / (3 B) = 0.01 */
    bc_rod_dynamics dy = bc_rod_dynamics_default();
    dy.mass_per_length = 1;
    dy.mass_profile = mass;
    dy.dt_initial = dy.dt_min = dy.dt_max = dt;
    CHECK_OK(bc_rod_dynamics_start(r, &dy));
    double xyz[3 * 201], yprev = p.tip[1], tprev = 0, crossings[8], amp[8];
    int nc = 0;
    double ymin = 0, ymin_first = p.tip[1];
    for (int k = 1; k < 100000 && nc < 4; k++) {
        double t = k * dt;
        if (bc_rod_advance(r, t, zero, NULL, NULL)) {
            T_FAIL("advance: %s", bc_last_error());
            break;
        }
        bc_rod_centerline(r, xyz, n + 1);
        double y = xyz[3 * n + 1];
        ymin = fmin(ymin, y);
        if (yprev < 0 && y >= 0) {
            crossings[nc] = tprev + (t - tprev) * (-yprev) / (y - yprev);
            amp[nc] = ymin;
            ymin = 0;
            nc++;
        }
        yprev = y;
        tprev = t;
    }
    bc_rod_destroy(r);
    if (nc < 4) {
        T_FAIL("fewer than 4 crossings");
        return NAN;
    }
    *decay = amp[3] / amp[1];
    (void)ymin_first;
    return (crossings[3] - crossings[0]) / 3;
}

static void test_first_mode(void)
{
    const double w1 = pow(1.8751040687, 2), T1 = 2 * PI / w1;
    for (int q = 0; q < 3; q++) {
        int per = 100 << q;
        double dt = T1 / per, dec;
        double T = released_period(50, dt, NULL, &dec);
        /* backward Euler multiplies a mode by 1 / (1 - i omega dt) a step: over the two
         * periods between the amplitudes compared, by (1 + (omega dt)^2)^(-T/dt) */
        double dec_be = pow(1 + w1 * w1 * dt * dt, -(double)per);
        fprintf(stderr,
                "  released cantilever, N = 50, dt = T1/%d: period %.6f (Euler-Bernoulli %.6f, "
                "rel %.2e); amplitude after two periods x%.4f (backward Euler's x%.4f)\n",
                per, T, T1, T / T1 - 1, dec, dec_be);
        CHECK(fabs(T / T1 - 1) < 3e-3);
        CHECK(fabs(dec / dec_be - 1) < 1e-2);
    }
}

/* The first frequency of a cantilever (B = 1, L = 1) whose mass per length is mu1 over its
 * first half and mu2 over its second (Euler-Bernoulli): y'''' = beta_i^4 y, beta_i^4 =
 * omega^2 mu_i, the state (y, y', y'', y''') carried across each half by Krylov's functions,
 * clamped at 0 and free at 1: the first zero of the 2 x 2 determinant in omega. */
static void krylov(double b, double l, const double s[4], double out[4])
{
    double x = b * l, b4 = b * b * b * b;
    double K1 = (cosh(x) + cos(x)) / 2, K2 = (sinh(x) + sin(x)) / (2 * b),
           K3 = (cosh(x) - cos(x)) / (2 * b * b), K4 = (sinh(x) - sin(x)) / (2 * b * b * b);
    out[0] = s[0] * K1 + s[1] * K2 + s[2] * K3 + s[3] * K4;
    out[1] = s[0] * b4 * K4 + s[1] * K1 + s[2] * K2 + s[3] * K3;
    out[2] = s[0] * b4 * K3 + s[1] * b4 * K4 + s[2] * K1 + s[3] * K2;
    out[3] = s[0] * b4 * K2 + s[1] * b4 * K3 + s[2] * b4 * K4 + s[3] * K1;
}

static double two_mass_det(double w, double mu1, double mu2)
{
    double b1 = sqrt(sqrt(w * w * mu1)), b2 = sqrt(sqrt(w * w * mu2)), M[2][2];
    for (int c = 0; c < 2; c++) {
        double s[4] = {0, 0, c == 0, c == 1}, m[4], e[4];
        krylov(b1, 0.5, s, m);
        krylov(b2, 0.5, m, e);
        M[0][c] = e[2];
        M[1][c] = e[3];
    }
    return M[0][0] * M[1][1] - M[0][1] * M[1][0];
}

static double two_mass_omega(double mu1, double mu2)
{
    double lo = 0.1, f = two_mass_det(lo, mu1, mu2);
    for (double w = lo + 0.01; w < 10; w += 0.01) {
        double g = two_mass_det(w, mu1, mu2);
        if ((f < 0) != (g < 0)) {
            double a = w - 0.01, b = w;
            for (int k = 0; k < 100; k++) {
                double c = 0.5 * (a + b), h = two_mass_det(c, mu1, mu2);
                if ((h < 0) == (f < 0))
                    a = c;
                else
                    b = c;
            }
            return 0.5 * (a + b);
        }
        f = g;
    }
    return NAN;
}

/* A mass per length varying along the rod (bc_rod_dynamics.mass_profile): the released
 * cantilever whose outer half is three times as heavy oscillates at the first frequency of
 * the two-mass Euler-Bernoulli beam (the same check as the uniform rod's, same tolerance). */
static void test_mass_profile(void)
{
    double wu = two_mass_omega(1, 1), w = two_mass_omega(1, 3), mass[51];
    for (int j = 0; j <= 50; j++)
        mass[j] = j < 25 ? 1 : (j == 25 ? 2 : 3); /* the cell averages */
    double T1 = 2 * PI / w, dec, T = released_period(50, T1 / 400, mass, &dec);
    fprintf(stderr,
            "  cantilever with its outer half 3x heavier, N = 50, dt = T1/400: period %.6f "
            "(two-mass Euler-Bernoulli %.6f, rel %.2e; the uniform beam's omega %.9f, "
            "1.8751040687^2 = %.9f)\n",
            T, T1, T / T1 - 1, wu, pow(1.8751040687, 2));
    CHECK(fabs(wu / pow(1.8751040687, 2) - 1) < 1e-9);
    CHECK(fabs(T / T1 - 1) < 1e-3);
    mass[7] = 0;
    bc_rod_def d = cantilever(50);
    bc_rod *r = NULL;
    CHECK_OK(bc_rod_create(&d, &r));
    bc_rod_dynamics dy = bc_rod_dynamics_default();
    dy.mass_per_length = 1;
    dy.mass_profile = mass;
    CHECK_STATUS(bc_rod_dynamics_start(r, &dy), BC_ERR_INVALID);
    CHECK_MESSAGE("mass_profile[7] = 0");
    bc_rod_destroy(r);
}

/* The hanging rod: kappa_n L ramps from 0 to 5 over t in [0, 1], then holds; with drag it
 * comes to rest on the static solution. */
static double ramp(double t, void *ctx)
{
    (void)ctx;
    return 5.0 * fmin(t, 1.0);
}

static void test_settles_on_static(void)
{
    bc_rod_def d = bc_rod_def_default();
    d.length = 1;
    d.segments = 40;
    d.bending_stiffness = 1;
    d.weight_per_length = 10;
    d.stretch_stiffness = 1e6;
    d.tolerance = 1e-11;
    d.tangent[0] = 0, d.tangent[1] = -1, d.tangent[2] = 0;
    d.normal[0] = 1, d.normal[1] = 0, d.normal[2] = 0;
    d.planar = 1;
    bc_rod *r = NULL, *s = NULL;
    CHECK_OK(bc_rod_create(&d, &r));
    CHECK_OK(bc_rod_create(&d, &s));
    if (!r || !s)
        return;
    bc_rod_point ps;
    CHECK_OK(bc_rod_solve(s, 5.0, &ps, NULL));
    bc_rod_dynamics dy = bc_rod_dynamics_default();
    dy.mass_per_length = 1;
    dy.drag_normal = dy.drag_tangent = 3;
    dy.dt_initial = 1e-3;
    CHECK_OK(bc_rod_dynamics_start(r, &dy));
    double E_prev = INFINITY, rise = 0, t = 0, K, V, dt;
    int steps = 0;
    bc_rod_stats st;
    while (t < 40) {
        double tn = t < 1 ? t + 0.05 : t + 0.5;
        CHECK_OK(bc_rod_advance(r, tn, ramp, NULL, &st));
        steps += st.steps;
        CHECK_OK(bc_rod_dynamics_state(r, &t, &K, &V, &dt));
        if (t > 1.0 + 1e-9) {
            rise = fmax(rise, (K + V) - E_prev);
            E_prev = K + V;
        }
    }
    bc_rod_point pd;
    CHECK_OK(bc_rod_current(r, &pd));
    double e = hypot(pd.tip[0] - ps.tip[0], pd.tip[1] - ps.tip[1]);
    fprintf(stderr,
            "  hanging rod, kappa_n L ramped to 5 with drag: at t = %g the tip is %.2e L from "
            "the static solution (kinetic %.2e), %d steps, last dt %.3g; energy rose by at most "
            "%.2e after the ramp\n",
            t, e, K, steps, dt, rise);
    CHECK(e < 1e-6);
    CHECK(rise <= 1e-12 * fabs(V));
    bc_rod_destroy(r);
    bc_rod_destroy(s);
}

/* The energy-conserving integrator: the released cantilever (N = 20) over 10^4 steps of
 * T1/100 (100 periods) keeps K + V to the solver's tolerance, and oscillates without decay
 * at the first mode's period. */
static void test_energy_conserved(void)
{
    const double w1 = pow(1.8751040687, 2), T1 = 2 * PI / w1;
    int n = 20;
    bc_rod_def d = cantilever(n);
    /* a softer stretching (EA = 1e4 B/L^2, strains of 1e-6 here): the residual's round-off
     * floor, EA eps |x| / h, is what the energy drifts by */
    d.stretch_stiffness = 1e4;
    bc_rod *r = NULL;
    CHECK_OK(bc_rod_create(&d, &r));
    if (!r)
        return;
    bc_rod_point p;
    CHECK_OK(bc_rod_solve(r, 0.03, &p, NULL));
    bc_rod_dynamics dy = bc_rod_dynamics_default();
    dy.mass_per_length = 1;
    dy.integrator = BC_ROD_ENERGY_CONSERVING;
    dy.dt_initial = dy.dt_min = dy.dt_max = T1 / 100;
    CHECK_OK(bc_rod_dynamics_start(r, &dy));
    double K, V, E0 = 0, worst = 0, t, xyz[3 * 21], ymin_first = 0, ymin_last = 0;
    int its = 0;
    for (int k = 0; k <= 10000; k++) {
        if (k > 0) {
            bc_rod_stats st;
            if (bc_rod_advance(r, k * T1 / 100, zero, NULL, &st)) {
                T_FAIL("advance at step %d: %s", k, bc_last_error());
                break;
            }
            its += st.iterations;
        }
        CHECK_OK(bc_rod_dynamics_state(r, &t, &K, &V, NULL));
        /* (from the first step on: at t = 0 the load that held it is still on) */
        if (k == 1)
            E0 = K + V;
        if (k >= 1)
            worst = fmax(worst, fabs(K + V - E0));
        bc_rod_centerline(r, xyz, n + 1);
        if (k < 200)
            ymin_first = fmin(ymin_first, xyz[3 * n + 1]);
        if (k >= 9800)
            ymin_last = fmin(ymin_last, xyz[3 * n + 1]);
    }
    fprintf(stderr,
            "  energy-conserving, 10^4 steps of T1/100: |K + V - E0| <= %.2e of E0 = %.4e (%d "
            "Newton iterations); the swing's amplitude %.6f at the start, %.6f after 100 periods\n",
            worst / E0, E0, its, -ymin_first, -ymin_last);
    CHECK(worst <= 1e-8 * E0);
    CHECK_REL(ymin_last, ymin_first, 2e-2);
    bc_rod_destroy(r);
}

static void test_bad_input(void)
{
    bc_rod_def d = cantilever(10);
    bc_rod *r = NULL;
    CHECK_OK(bc_rod_create(&d, &r));
    if (!r)
        return;
    CHECK_STATUS(bc_rod_advance(r, 1.0, NULL, NULL, NULL), BC_ERR_INVALID);
    CHECK_MESSAGE("start the dynamics first");
    bc_rod_dynamics dy = bc_rod_dynamics_default();
    CHECK_STATUS(bc_rod_dynamics_start(r, &dy), BC_ERR_INVALID);
    CHECK_MESSAGE("mass_per_length");
    dy.mass_per_length = 1;
    dy.dt_initial = 1;
    CHECK_STATUS(bc_rod_dynamics_start(r, &dy), BC_ERR_INVALID);
    CHECK_MESSAGE("dt_initial");
    dy.dt_initial = 1e-3;
    dy.drag_normal = -1;
    CHECK_STATUS(bc_rod_dynamics_start(r, &dy), BC_ERR_INVALID);
    CHECK_MESSAGE("drag_normal");
    dy.drag_normal = 0;
    CHECK_OK(bc_rod_dynamics_start(r, &dy));
    CHECK_STATUS(bc_rod_advance(r, -1.0, NULL, NULL, NULL), BC_ERR_INVALID);
    CHECK_MESSAGE("must be after the current time");
    bc_rod_destroy(r);
}

/* ---- user loads in the motion ---------------------------------------------------------- */

typedef struct dyn_load {
    const double *f; /* the forces to return [3 (N + 1)] */
    int nodes, calls, fail_at;
    double t_first, t_last; /* the times of the first and the last call */
} dyn_load;

static int const_load(double t, int nodes, const double *xyz, double *force, void *user)
{
    dyn_load *c = user;
    (void)xyz;
    if (c->calls == 0)
        c->t_first = t;
    c->calls++;
    c->t_last = t;
    if (c->fail_at && c->calls == c->fail_at)
        return 7;
    memcpy(force, c->f, sizeof(double) * 3 * (size_t)nodes);
    return 0;
}

/* Released from its natural (straight) shape at rest under a constant uniform load q L^3 / B
 * = 3 at the nodes (node_force; bc_rod_set_state so that the motion starts unloaded in shape
 * but loaded in force), with drag the cantilever settles onto the static equilibrium of the
 * same node forces (bc_rod_solve), within 1e-6 L. The callback returning the same forces
 * (evaluated at each step's start, once per accepted step) gives the same trajectory, to the
 * Newton tolerance (the array's forces also set the tolerance's force scale). */
static void test_node_force_motion(void)
{
    const int n = 40;
    double f[3 * (n + 1)];
    for (int j = 0; j <= n; j++) {
        f[3 * j] = f[3 * j + 2] = 0;
        f[3 * j + 1] = -3.0 / n * (j == 0 || j == n ? 0.5 : 1.0);
    }
    bc_rod_def d = cantilever(n);
    d.param = BC_ROD_PARAM_CURVATURE;
    d.planar = 1;
    bc_rod_def da = d, dc = d;
    da.node_force = f;
    dyn_load c = {f, n + 1, 0, 0, NAN, NAN};
    dc.load = const_load;
    dc.load_context = &c;
    bc_rod *s = NULL, *ra = NULL, *rc = NULL;
    CHECK_OK(bc_rod_create(&da, &s));
    CHECK_OK(bc_rod_create(&da, &ra));
    CHECK_OK(bc_rod_create(&dc, &rc));
    if (!s || !ra || !rc) {
        bc_rod_destroy(s);
        bc_rod_destroy(ra);
        bc_rod_destroy(rc);
        return;
    }
    bc_rod_point ps;
    CHECK_OK(bc_rod_solve(s, 0, &ps, NULL));
    double x0[3 * (n + 1)], R0[9 * n];
    CHECK_OK(bc_rod_centerline(ra, x0, n + 1));
    CHECK_OK(bc_rod_frames(ra, R0, n));
    CHECK_OK(bc_rod_set_state(ra, x0, R0));
    CHECK_OK(bc_rod_set_state(rc, x0, R0));
    bc_rod_dynamics dy = bc_rod_dynamics_default();
    dy.mass_per_length = 1;
    dy.drag_normal = dy.drag_tangent = 3;
    dy.dt_initial = 1e-3;
    CHECK_OK(bc_rod_dynamics_start(ra, &dy));
    CHECK_OK(bc_rod_dynamics_start(rc, &dy));
    double t = 0, ymin = 0, dmax = 0, K = 0, V = 0, Kc, Vc;
    int steps = 0;
    while (t < 40) {
        double tn = t < 2 ? t + 0.05 : t + 1;
        bc_rod_stats sa, sc;
        CHECK_OK(bc_rod_advance(ra, tn, NULL, NULL, &sa));
        CHECK_OK(bc_rod_advance(rc, tn, NULL, NULL, &sc));
        steps += sc.steps;
        double xa[3 * (n + 1)], xc[3 * (n + 1)];
        bc_rod_centerline(ra, xa, n + 1);
        bc_rod_centerline(rc, xc, n + 1);
        for (int q = 0; q < 3 * (n + 1); q++)
            dmax = fmax(dmax, fabs(xa[q] - xc[q]));
        ymin = fmin(ymin, xa[3 * n + 1]);
        CHECK_OK(bc_rod_dynamics_state(ra, &t, &K, &V, NULL));
        CHECK_OK(bc_rod_dynamics_state(rc, NULL, &Kc, &Vc, NULL));
    }
    bc_rod_point pa;
    CHECK_OK(bc_rod_current(ra, &pa));
    double e = hypot(pa.tip[0] - ps.tip[0], pa.tip[1] - ps.tip[1]);
    fprintf(stderr,
            "  uniform node load q L^3/B = 3 from rest: at t = %g the tip is %.2e L from the "
            "static solution (kinetic %.2e; lowest tip y %.4f, static %.4f); callback vs array: "
            "max |dx| %.2e L over the motion; %d callback calls, %d steps\n",
            t, e, K, ymin, ps.tip[1], dmax, c.calls, steps);
    CHECK(e < 1e-6);
    CHECK(ymin < ps.tip[1]); /* it overshot: a motion, not a static solve */
    CHECK(dmax < 1e-8);
    CHECK(fabs(V - Vc) <= 1e-9 * fabs(V));
    CHECK(fabs(V - ps.potential) <= 1e-6 * fabs(ps.potential));
    CHECK(c.calls == steps);
    CHECK(c.t_first == 0);
    bc_rod_destroy(s);
    bc_rod_destroy(ra);
    bc_rod_destroy(rc);
}

/* A callback that returns nonzero stops the motion with BC_CANCELLED at the step's start:
 * the time and state those of the last accepted step; the motion goes on from there. */
static void test_load_callback_stop(void)
{
    const int n = 20;
    double f[3 * (n + 1)];
    memset(f, 0, sizeof f);
    f[3 * n + 1] = -0.02;
    bc_rod_def d = cantilever(n);
    d.param = BC_ROD_PARAM_CURVATURE;
    dyn_load c = {f, n + 1, 0, 5, NAN, NAN};
    d.load = const_load;
    d.load_context = &c;
    bc_rod *r = NULL;
    CHECK_OK(bc_rod_create(&d, &r));
    if (!r)
        return;
    bc_rod_dynamics dy = bc_rod_dynamics_default();
    dy.mass_per_length = 1;
    dy.dt_initial = dy.dt_min = dy.dt_max = 1e-3;
    CHECK_OK(bc_rod_dynamics_start(r, &dy)); /* call 1, at t = 0 */
    bc_rod_stats st;
    CHECK_STATUS(bc_rod_advance(r, 1.0, NULL, NULL, &st), BC_CANCELLED);
    CHECK_MESSAGE("load callback returned 7");
    double t = NAN;
    CHECK_OK(bc_rod_dynamics_state(r, &t, NULL, NULL, NULL));
    CHECK(st.steps == 4);
    CHECK(st.status == BC_CANCELLED);
    CHECK(fabs(t - 4e-3) < 1e-15);
    CHECK(fabs(c.t_last - t) < 1e-15);
    c.fail_at = 0;
    CHECK_OK(bc_rod_advance(r, 0.01, NULL, NULL, &st));
    CHECK_OK(bc_rod_dynamics_state(r, &t, NULL, NULL, NULL));
    CHECK(fabs(t - 0.01) < 1e-12);
    bc_rod_destroy(r);
    /* a stop at the start itself */
    c.calls = 0;
    c.fail_at = 1;
    r = NULL;
    CHECK_OK(bc_rod_create(&d, &r));
    if (r) {
        CHECK_STATUS(bc_rod_dynamics_start(r, &dy), BC_CANCELLED);
        CHECK_STATUS(bc_rod_advance(r, 1.0, NULL, NULL, NULL), BC_ERR_INVALID);
        CHECK_MESSAGE("start the dynamics first");
    }
    bc_rod_destroy(r);
}

/* ---- second order and the error control ------------------------------------------------ */

static double kappa_ramp(double t, void *ctx)
{
    (void)ctx;
    double s = sin(PI * fmin(t, 0.6) / 1.2);
    return 0.5 * s * s;
}

/* A cantilever (B = L = 1, mu = 1, N = 20, 3D, EA = 1e6 B/L^2) hanging at rest under its
 * weight w = 3 (gravity -y), kappa_n raised smoothly from 0 to 0.5 / L over
 * 0 < t < 0.6 (0.5 sin^2(pi t / 1.2)), with drag c_n = 0.3,
 * c_t = 0.15 and rotary inertia j = 1e-5 (a solid tube's mu (a/2)^2 for a = 6.3e-3 L; so
 * that the weight, the drag, the rotations' inertia and the program all enter the steps;
 * with j = 1e-3 the rotations' stiff modes, omega dt ~ 1 to 10 over these steps, bring the
 * observed order of TR-BDF2 down to 1.9, the order reduction of stiff modes in transition),
 * advanced to t = 1.2 (about 2/3 of the first period) with steps fixed at dt (tol NaN) or adapting
 * to tol: the centerline at the end into xyz [3 x 21]. Returns the steps taken. */
static int kicked(int integrator, double dt, double tol, double *xyz, double *max_est)
{
    bc_rod_def d = cantilever(20);
    d.weight_per_length = 3;
    d.param = BC_ROD_PARAM_CURVATURE;
    bc_rod *r = NULL;
    if (bc_rod_create(&d, &r)) {
        T_FAIL("create: %s", bc_last_error());
        return 0;
    }
    bc_rod_dynamics dy = bc_rod_dynamics_default();
    dy.mass_per_length = 1;
    dy.drag_normal = 0.3;
    dy.drag_tangent = 0.15;
    dy.rotary_inertia = 1e-5;
    dy.integrator = integrator;
    dy.tolerance = tol;
    if (isnan(tol))
        dy.dt_initial = dy.dt_min = dy.dt_max = dt;
    else
        dy.dt_initial = 1e-3, dy.dt_max = 0.2;
    int steps = 0;
    double emax = 0;
    CHECK_OK(bc_rod_dynamics_start(r, &dy));
    /* twelve frames, 0.1 apart: each one's centerline, the largest step estimate seen */
    for (int k = 1; k <= 12; k++) {
        bc_rod_stats st;
        if (bc_rod_advance(r, 0.1 * k, kappa_ramp, NULL, &st)) {
            T_FAIL("advance: %s", bc_last_error());
            break;
        }
        steps += st.steps;
        emax = fmax(emax, bc_rod_dynamics_error(r));
        bc_rod_centerline(r, xyz + 63 * (k - 1), 21);
    }
    if (max_est)
        *max_est = emax;
    bc_rod_destroy(r);
    return steps;
}

/* The largest distance between two runs' nodes over their frames [L]. */
static double max_dist(const double *a, const double *b)
{
    double e = 0;
    for (int j = 0; j < 12 * 21; j++)
        e = fmax(e, sqrt(pow(a[3 * j] - b[3 * j], 2) + pow(a[3 * j + 1] - b[3 * j + 1], 2) +
                         pow(a[3 * j + 2] - b[3 * j + 2], 2)));
    return e;
}

/* Self-convergence in time against a tiny-step TR-BDF2 run (dt = 1.2 / 9600: its own
 * error ~ 1e-9 L): TR-BDF2 second order, backward Euler first. */
static void test_time_order(void)
{
    static double ref[12 * 63], x[12 * 63];
    double h[4], e_tr[4], e_be[4];
    kicked(BC_ROD_TR_BDF2, 1.2 / 9600, NAN, ref, NULL);
    for (int q = 0; q < 4; q++) {
        h[q] = 1.2 / (60 << q);
        kicked(BC_ROD_TR_BDF2, h[q], NAN, x, NULL);
        e_tr[q] = max_dist(x, ref);
        kicked(BC_ROD_BACKWARD_EULER, h[q], NAN, x, NULL);
        e_be[q] = max_dist(x, ref);
        fprintf(stderr, "  ramped cantilever, dt = 1.2/%d: TR-BDF2 %.3e L, backward Euler %.3e L\n",
                60 << q, e_tr[q], e_be[q]);
    }
    CHECK_ORDER(h, e_tr, 4, 2.0, 0.15);
    CHECK_ORDER(h, e_be, 4, 1.0, 0.15);
}

/* The error control: at each tolerance the trajectory within a few times tol of the
 * reference (the control keeps each step's error below tol dt / T1, T1 the first bending
 * period: about tol per period), and each accepted step's estimate below tol. */
static void test_error_control(void)
{
    static double ref[12 * 63], x[12 * 63];
    kicked(BC_ROD_TR_BDF2, 1.2 / 9600, NAN, ref, NULL);
    const double tols[3] = {1e-3, 1e-4, 1e-5};
    for (int q = 0; q < 3; q++) {
        /* (backward Euler, first order, needs more than the 1000 steps a period that the
         * target's floor allows below 1e-3: 4.6 tol at 1e-4) */
        for (int k = 0; k < (q < 1 ? 2 : 1); k++) {
            int integ = k ? BC_ROD_BACKWARD_EULER : BC_ROD_TR_BDF2;
            double emax;
            int steps = kicked(integ, 0, tols[q], x, &emax);
            double e = max_dist(x, ref);
            fprintf(stderr,
                    "  ramped cantilever, %s, tol %.0e: %d steps, error %.3e L (%.2f tol), "
                    "largest estimate %.3e\n",
                    k ? "backward Euler" : "TR-BDF2", tols[q], steps, e, e / tols[q], emax);
            CHECK(e < 3 * tols[q]);
            CHECK(emax <= tols[q]);
        }
    }
}

/* TR-BDF2 with the plane's contact, the weight, drag and the error control: a cantilever
 * (B = L = 1, N = 30, planar, w = 10) hanging at rest with its tip on a plane 0.4 L below
 * the clamp; kappa_n stepped to -2 / L bends it along the plane; with drag it comes to rest
 * on the static equilibrium of the same loads (bc_rod_solve), the plane pressing. */
static double curl_down(double t, void *ctx)
{
    (void)t, (void)ctx;
    return -2.0;
}

static void test_tr_bdf2_contact(void)
{
    bc_rod_def d = bc_rod_def_default();
    d.length = 1;
    d.segments = 30;
    d.bending_stiffness = 1;
    d.weight_per_length = 10;
    d.stretch_stiffness = 1e6;
    d.tolerance = 1e-10;
    d.planar = 1;
    d.plane_contact = 1;
    d.tube_radius = 0.01;
    d.plane_point[0] = 0, d.plane_point[1] = -0.4, d.plane_point[2] = 0;
    d.plane_normal[0] = 0, d.plane_normal[1] = 1, d.plane_normal[2] = 0;
    bc_rod *r = NULL, *s = NULL;
    CHECK_OK(bc_rod_create(&d, &r));
    CHECK_OK(bc_rod_create(&d, &s));
    if (!r || !s)
        return;
    bc_rod_point ps, p0;
    CHECK_OK(bc_rod_solve(s, -2.0, &ps, NULL));
    CHECK_OK(bc_rod_solve(r, 0.0, &p0, NULL));
    bc_rod_dynamics dy = bc_rod_dynamics_default();
    dy.mass_per_length = 1;
    dy.drag_normal = dy.drag_tangent = 3;
    dy.integrator = BC_ROD_TR_BDF2;
    dy.tolerance = 1e-4;
    CHECK_OK(bc_rod_dynamics_start(r, &dy));
    int steps = 0, rejected = 0, touched = 0;
    for (int k = 1; k <= 60; k++) {
        bc_rod_stats st;
        if (bc_rod_advance(r, 0.5 * k, curl_down, NULL, &st)) {
            T_FAIL("advance: %s", bc_last_error());
            break;
        }
        steps += st.steps;
        rejected += st.rejected;
        bc_rod_point pk;
        bc_rod_current(r, &pk);
        touched = touched || pk.plane_contacts > 0;
    }
    bc_rod_point pd;
    CHECK_OK(bc_rod_current(r, &pd));
    double K;
    CHECK_OK(bc_rod_dynamics_state(r, NULL, &K, NULL, NULL));
    double e = hypot(pd.tip[0] - ps.tip[0], pd.tip[1] - ps.tip[1]);
    fprintf(stderr,
            "  TR-BDF2 onto a plane: start tip y %.4f, static tip y %.4f with %d nodes on the "
            "plane (force %.4f); at t = 30 the tip is %.2e L from it (kinetic %.2e), %d steps, "
            "%d rejected\n",
            p0.tip[1], ps.tip[1], ps.plane_contacts, ps.plane_force, e, K, steps, rejected);
    CHECK(ps.plane_contacts > 0);
    CHECK(touched);
    CHECK(e < 1e-6);
    bc_rod_destroy(r);
    bc_rod_destroy(s);
}

/* Bad integrator options, from the library and from the experiment's options. */
static void test_bad_integrator(void)
{
    bc_rod_def d = cantilever(10);
    bc_rod *r = NULL;
    CHECK_OK(bc_rod_create(&d, &r));
    if (!r)
        return;
    bc_rod_dynamics dy = bc_rod_dynamics_default();
    dy.mass_per_length = 1;
    dy.integrator = 7;
    CHECK_STATUS(bc_rod_dynamics_start(r, &dy), BC_ERR_INVALID);
    CHECK_MESSAGE("integrator = 7");
    dy.integrator = BC_ROD_TR_BDF2;
    dy.tolerance = 0.5;
    CHECK_STATUS(bc_rod_dynamics_start(r, &dy), BC_ERR_INVALID);
    CHECK_MESSAGE("dynamics tolerance = 0.5");
    dy.tolerance = -1e-3;
    CHECK_STATUS(bc_rod_dynamics_start(r, &dy), BC_ERR_INVALID);
    CHECK_MESSAGE("tolerance");
    dy.integrator = BC_ROD_ENERGY_CONSERVING;
    dy.tolerance = 1e-4;
    CHECK_STATUS(bc_rod_dynamics_start(r, &dy), BC_ERR_INVALID);
    CHECK_MESSAGE("not the energy-conserving");
    dy.tolerance = NAN;
    dy.drag_normal = 1;
    CHECK_STATUS(bc_rod_dynamics_start(r, &dy), BC_ERR_INVALID);
    CHECK_MESSAGE("no drag");
    CHECK(isnan(bc_rod_dynamics_error(NULL)));
    bc_rod_destroy(r);
    /* the command line's options */
    bc_exp_rod_def o;
    bc_exp_rod_def_init(&o);
    CHECK_STATUS(bc_exp_rod_def_from_json("{\"scenario\": \"hang\", \"motion\": \"1s\", "
                                          "\"integrator\": \"rk4\"}",
                                          &o),
                 BC_ERR_INVALID);
    CHECK_MESSAGE("--integrator 'rk4': must be backward-euler, tr-bdf2 or energy-conserving");
    bc_exp_rod_def_init(&o);
    CHECK_STATUS(bc_exp_rod_def_from_json("{\"scenario\": \"hang\", \"motion\": \"1s\", "
                                          "\"tolerance\": \"0.3\"}",
                                          &o),
                 BC_ERR_INVALID);
    CHECK_MESSAGE("--tolerance 0.3: must be in [1e-12, 0.1]");
    bc_exp_rod_def_init(&o);
    CHECK_STATUS(bc_exp_rod_def_from_json("{\"scenario\": \"hang\", \"tolerance\": \"1e-4\"}", &o),
                 BC_ERR_INVALID);
    CHECK_MESSAGE("go with --motion T");
    bc_exp_rod_def_init(&o);
    CHECK_STATUS(bc_exp_rod_def_from_json("{\"scenario\": \"hang\", \"motion\": \"1s\", "
                                          "\"integrator\": \"energy-conserving\", "
                                          "\"viscosity\": \"1mPa.s\"}",
                                          &o),
                 BC_ERR_INVALID);
    CHECK_MESSAGE("takes no drag");
    bc_exp_rod_def_init(&o);
    CHECK_OK(bc_exp_rod_def_from_json("{\"scenario\": \"hang\", \"motion\": \"1s\", "
                                      "\"integrator\": \"tr-bdf2\", \"tolerance\": \"1e-4\"}",
                                      &o));
    CHECK(o.integrator == BC_ROD_TR_BDF2 && o.tolerance == 1e-4);
}

/* The experiment's motion result names the integrator and the tolerance run, and gives
 * K + V's change while the pressure is constant (a step, no drag: TR-BDF2's drift). */
static void test_motion_result_names_integrator(void)
{
    bc_exp_rod_def o;
    bc_exp_rod_def_init(&o);
    CHECK_OK(
        bc_exp_rod_def_from_json("{\"scenario\": \"free\", \"motion\": \"0.05s\", \"program\": "
                                 "\"step\", \"pressure\": \"0:20kPa:6\", \"nodes\": 30, "
                                 "\"integrator\": \"tr-bdf2\", \"tolerance\": \"1e-3\"}",
                                 &o));
    bc_exp_rod_result *res = NULL;
    int s = bc_exp_rod_run(&o, NULL, &res);
    CHECK_OK(s);
    if (s || !res) {
        bc_exp_rod_destroy(res);
        return;
    }
    char *j = bc_exp_rod_json(res);
    CHECK(j && strstr(j, "\"integrator\":\t\"TR-BDF2, steps from the error estimate\""));
    CHECK(j && strstr(j, "\"tolerance\":\t0.001"));
    CHECK(j && strstr(j, "\"energy_drift\""));
    const char *e = j ? strstr(j, "\"relative_change\":") : NULL;
    double rel = e ? atof(e + strlen("\"relative_change\":")) : NAN;
    fprintf(stderr,
            "  the free rod's motion, TR-BDF2 at 1e-3, no drag: K + V changes by %.2e "
            "(relative) while the pressure is held\n",
            rel);
    CHECK(fabs(rel) < 0.05);
    bc_io_free(j);
    bc_exp_rod_destroy(res);
}

int main(void)
{
    RUN(test_first_mode);
    RUN(test_mass_profile);
    RUN(test_settles_on_static);
    RUN(test_energy_conserved);
    RUN(test_node_force_motion);
    RUN(test_load_callback_stop);
    RUN(test_time_order);
    RUN(test_error_control);
    RUN(test_tr_bdf2_contact);
    RUN(test_bad_input);
    RUN(test_bad_integrator);
    RUN(test_motion_result_names_integrator);
    return test_summary();
}
