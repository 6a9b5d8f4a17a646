/* The motion of a network (rod.h, "Networks", src/rod/rod_network_dynamics.c):
 *   - a stem with one branch continuing it straight moves as the single rod of their total
 *     length: under a step of kappa_n, without drag, their tips' trajectories over most of
 *     a period agree, the difference (the junction's two half cells against one element)
 *     falling at third order in h, as in the statics;
 *   - a fish tail under a step of kappa_n in a viscous liquid comes to rest on the
 *     network's static equilibrium by Gauss-Seidel (a different treatment of the junction,
 *     the same continuum: agreement at third order in h, the junctions' frames differing
 *     at O(h^2) over a half cell); at rest the stem's clamp holds
 *     the tree's weight, so the junction passed it on; the total energy K + V never rises
 *     after the step; the two branches mirror each other all along;
 *   - the fish tail flaps under a sine of kappa_n, mirrored, the junction's equations met
 *     at every step; with fixed steps its tips converge at first order in dt (backward
 *     Euler);
 *   - bad input. */
#include "bubblecast/rod.h"
#include "network_fixture.h"
#include "test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI BC_PI_TEST

static double held(double t, void *ctx)
{
    (void)t;
    return *(const double *)ctx;
}

static bc_rod_dynamics motion(double dt, double drag)
{
    bc_rod_dynamics dy = bc_rod_dynamics_default();
    dy.mass_per_length = 1;
    dy.rotary_inertia = 1e-6;
    dy.drag_normal = drag;
    dy.drag_tangent = 0.5 * drag;
    dy.dt_initial = dy.dt_min = dy.dt_max = dt; /* fixed steps: the same times for both */
    return dy;
}

static void tip_of(bc_rod *r, double t[3])
{
    bc_rod_info in;
    bc_rod_get_info(r, &in);
    double *xyz = malloc(sizeof(double) * 3 * (size_t)in.nodes);
    bc_rod_centerline(r, xyz, in.nodes);
    memcpy(t, xyz + 3 * (in.nodes - 1), sizeof(double) * 3);
    free(xyz);
}

static void test_straight_continuation(void)
{
    double hs[3], err[3];
    for (int q = 0; q < 3; q++) {
        int m = 4 << q; /* 3m + 2m segments */
        bc_rod_branch b[2];
        straight_pair(m, b);
        bc_rod_network *net = NULL;
        bc_rod *r = NULL;
        bc_rod_def d = base(1.0, 5 * m);
        CHECK_OK(bc_rod_network_create(b, 2, &net));
        CHECK_OK(bc_rod_create(&d, &r));
        if (!net || !r)
            return;
        bc_rod_dynamics dy = motion(0.02, 0);
        CHECK_OK(bc_rod_solve(r, 0, NULL, NULL));
        CHECK_OK(bc_rod_dynamics_start(r, &dy));
        CHECK_OK(bc_rod_network_dynamics_start(net, &dy));
        if (t_checks_failed_in_test)
            return;
        /* the first mode's period: 2 pi / (1.875^2 sqrt(B / (mu L^4))) = 1.79 s */
        double k1 = 1.5, e = 0, amp = 0;
        for (int f = 1; f <= 60; f++) {
            double t = 0.025 * f, a[3], c[3];
            bc_rod_stats s1, s2;
            CHECK_OK(bc_rod_advance(r, t, held, &k1, &s1));
            CHECK_OK(bc_rod_network_advance(net, t, held, &k1, &s2));
            tip_of(r, a);
            tip_of(bc_rod_network_branch(net, 1), c);
            e = fmax(e, hypot(hypot(a[0] - c[0], a[1] - c[1]), a[2] - c[2]));
            amp = fmax(amp, fabs(a[1] - 0));
        }
        hs[q] = 1.0 / (5 * m);
        err[q] = e;
        fprintf(stderr,
                "  moving stem + straight branch, N = %d + %d: tips over 1.5 s (0.84 of a period, "
                "tip swinging up to %.3f L) within %.2e L of the single rod's\n",
                3 * m, 2 * m, amp, e);
        bc_rod_destroy(r);
        bc_rod_network_destroy(net);
    }
    /* (as in the statics, the junction's two half cells and the single rod's element agree
     * to third order) */
    CHECK_ORDER(hs, err, 3, 3.0, 0.4);
    CHECK(err[2] < 1e-3);
}

/* A fish tail: a 0.5 stem along x, two 0.3 branches turned by +-30 degrees about d1 (y);
 * gravity -y, the bend towards +y; the branches fan out in z. */
static bc_rod_network *fish_tail(int m)
{
    bc_rod_branch b[3];
    fish_tail_branches(b, 5 * m, 3 * m);
    bc_rod_network *net = NULL;
    CHECK_OK(bc_rod_network_create(b, 3, &net));
    return net;
}

static void test_settles_on_static(void)
{
    double err[2];
    for (int q = 0; q < 2; q++) {
        int m = 4 << q;
        bc_rod_network *net = fish_tail(m), *ref = fish_tail(m);
        if (!net || !ref)
            return;
        double k1 = 2.0, mis;
        int its;
        CHECK_OK(bc_rod_network_solve(ref, k1, &mis, &its));
        bc_rod_dynamics dy = motion(0.05, 20);
        dy.dt_min = 1e-6;
        dy.dt_max = 0.5;
        CHECK_OK(bc_rod_network_dynamics_start(net, &dy));
        if (t_checks_failed_in_test)
            return;
        double E0 = 0, rise = 0, Eprev = INFINITY, mirror = 0;
        int steps = 0;
        for (int f = 1; f <= 300; f++) {
            bc_rod_stats st;
            CHECK_OK(bc_rod_network_advance(net, 0.1 * f, held, &k1, &st));
            steps += st.steps;
            double K, V;
            bc_rod_network_dynamics_state(net, NULL, &K, &V, NULL);
            if (f == 1)
                E0 = K + V;
            else
                rise = fmax(rise, (K + V - Eprev) / fabs(E0));
            Eprev = K + V;
            double a[3], c[3];
            tip_of(bc_rod_network_branch(net, 1), a);
            tip_of(bc_rod_network_branch(net, 2), c);
            mirror = fmax(mirror, fabs(a[0] - c[0]) + fabs(a[1] - c[1]) + fabs(a[2] + c[2]));
        }
        double K;
        bc_rod_network_dynamics_state(net, NULL, &K, NULL, NULL);
        double e = 0;
        for (int k = 0; k < 3; k++) {
            double a[3], c[3];
            tip_of(bc_rod_network_branch(net, k), a);
            tip_of(bc_rod_network_branch(ref, k), c);
            e = fmax(e, hypot(hypot(a[0] - c[0], a[1] - c[1]), a[2] - c[2]));
        }
        /* at rest the stem's clamp holds the whole tree's weight: the junction passed on
         * the branches' */
        bc_rod_point p0;
        CHECK_OK(bc_rod_current(bc_rod_network_branch(net, 0), &p0));
        double W = 3 * (0.5 + 2 * 0.3);
        double fb = (fabs(p0.reaction[0]) + fabs(p0.reaction[1] - W) + fabs(p0.reaction[2])) / W;
        fprintf(stderr,
                "  fish tail, N = %d + 2 x %d, kappa_n stepped to 2/m in a viscous liquid: after "
                "30 s (%d steps) kinetic %.1e J, tips within %.2e of the static (Gauss-Seidel) "
                "equilibrium; the clamp holds the tree's weight to %.1e; K + V rose by at most "
                "%.1e of E0; branches mirrored to %.1e\n",
                5 * m, 3 * m, steps, K, e, fb, rise, mirror);
        err[q] = e;
        CHECK(K < 1e-14);
        CHECK(fb < 1e-8);
        CHECK(rise < 1e-10);
        CHECK(mirror < 1e-10);
        bc_rod_network_destroy(net);
        bc_rod_network_destroy(ref);
    }
    double order = log(err[0] / err[1]) / log(2.0);
    fprintf(stderr, "  the two junctions' difference falls at order %.2f\n", order);
    CHECK(order > 2.6);
    CHECK(err[1] < 1e-3);
}

static double sine(double t, void *ctx)
{
    (void)ctx;
    return 3.0 * (1 - cos(2 * PI * t / 1.0)) / 2;
}

static void test_flapping(void)
{
    bc_rod_network *net = fish_tail(8);
    if (!net)
        return;
    bc_rod_dynamics dy = motion(0.01, 2);
    dy.dt_min = 1e-6;
    dy.dt_max = 0.02;
    CHECK_OK(bc_rod_network_dynamics_start(net, &dy));
    if (t_checks_failed_in_test)
        return;
    double lo = INFINITY, hi = -INFINITY, mirror = 0, worst = 0;
    int steps = 0;
    for (int f = 1; f <= 100; f++) {
        bc_rod_stats st;
        CHECK_OK(bc_rod_network_advance(net, 0.03 * f, sine, NULL, &st));
        steps += st.steps;
        worst = fmax(worst, st.residual);
        double a[3], c[3];
        tip_of(bc_rod_network_branch(net, 1), a);
        tip_of(bc_rod_network_branch(net, 2), c);
        mirror = fmax(mirror, fabs(a[0] - c[0]) + fabs(a[1] - c[1]) + fabs(a[2] + c[2]));
        if (f > 66) {
            lo = fmin(lo, a[1]);
            hi = fmax(hi, a[1]);
        }
    }
    fprintf(stderr,
            "  fish tail flapping, kappa_n = 1.5 (1 - cos 2 pi t) /m for 3 s: %d steps, the "
            "branch tips swing %.4f m peak to peak in the last second, mirrored to %.1e, "
            "residual at most %.1e\n",
            steps, hi - lo, mirror, worst);
    CHECK(hi - lo > 0.05);
    CHECK(mirror < 1e-10);
    /* (the tolerance 1e-11, or the round-off floor of the stiff segments) */
    CHECK(worst < 1e-8);
    double F[9];
    CHECK_OK(bc_rod_network_junction_frame(net, 0, F));
    CHECK_STATUS(bc_rod_network_junction_frame(net, 1, F), BC_ERR_INVALID);
    bc_rod_network_destroy(net);
}

/* Backward Euler is first order in time: the tips at t = 1.5 s under the sine, with fixed
 * steps dt to dt/8, differ by amounts that halve. */
static void test_time_order(void)
{
    double tip[4][3];
    int steps[4];
    for (int q = 0; q < 4; q++) {
        bc_rod_network *net = fish_tail(4);
        if (!net)
            return;
        bc_rod_dynamics dy = motion(0.01 / (1 << q), 2);
        CHECK_OK(bc_rod_network_dynamics_start(net, &dy));
        bc_rod_stats st;
        CHECK_OK(bc_rod_network_advance(net, 1.5, sine, NULL, &st));
        steps[q] = st.steps;
        tip_of(bc_rod_network_branch(net, 1), tip[q]);
        bc_rod_network_destroy(net);
    }
    double e[3];
    for (int q = 0; q < 3; q++)
        e[q] = hypot(hypot(tip[q][0] - tip[q + 1][0], tip[q][1] - tip[q + 1][1]),
                     tip[q][2] - tip[q + 1][2]);
    double e1 = e[1], e2 = e[2];
    double order = log(e1 / e2) / log(2.0);
    fprintf(stderr,
            "  fish tail under the sine, branch tip at t = 1.5 s with %d to %d fixed steps: "
            "successive differences %.3e, %.3e, %.3e m: order %.2f in time (backward Euler: 1)\n",
            steps[0], steps[3], e[0], e1, e2, order);
    CHECK(fabs(order - 1) < 0.25);
}

static void test_bad_input(void)
{
    bc_rod_network *net = fish_tail(2);
    if (!net)
        return;
    CHECK_STATUS(bc_rod_network_advance(net, 1, NULL, NULL, NULL), BC_ERR_INVALID);
    CHECK_MESSAGE("start the dynamics first");
    bc_rod_dynamics dy = motion(0.01, 0);
    dy.integrator = BC_ROD_ENERGY_CONSERVING;
    CHECK_STATUS(bc_rod_network_dynamics_start(net, &dy), BC_ERR_INVALID);
    CHECK_MESSAGE("backward Euler");
    dy = motion(0.01, 0);
    dy.mass_per_length = -1;
    CHECK_STATUS(bc_rod_network_dynamics_start(net, &dy), BC_ERR_INVALID);
    CHECK_MESSAGE("mass_per_length");
    dy = motion(0.01, 0);
    CHECK_OK(bc_rod_network_dynamics_start(net, &dy));
    CHECK_STATUS(bc_rod_network_advance(net, -1, NULL, NULL, NULL), BC_ERR_INVALID);
    CHECK_MESSAGE("must be after the current time");
    bc_rod_network_destroy(net);
}

int main(void)
{
    RUN(test_straight_continuation);
    RUN(test_settles_on_static);
    RUN(test_flapping);
    RUN(test_time_order);
    RUN(test_bad_input);
    return test_summary();
}
