/* Branched actuators (rod.h, "Networks"):
 *   - a stem with one branch continuing it straight is the single rod of their total
 *     length: the tips agree at third order in h (the junction's frame carries the tip's
 *     curvature), under gravity and with a natural curvature;
 *   - a fish tail (a stem with two branches turned by +-30 degrees at its tip) under its
 *     weight: the stem's clamp carries the whole tree's weight and its moment (force and
 *     moment balance of the tree, 1e-9), the two branches mirror each other, and every
 *     junction transmits its children's load (the mismatch below 1e-11);
 *   - bad input. */
#include "bubblecast/rod.h"
#include "network_fixture.h"
#include "test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI BC_PI_TEST

static void test_straight_continuation(void)
{
    double hs[3], err[3];
    for (int q = 0; q < 3; q++) {
        int m = 10 << q; /* 3m + 2m segments */
        bc_rod_branch b[2];
        straight_pair(m, b);
        bc_rod_network *net = NULL;
        CHECK_OK(bc_rod_network_create(b, 2, &net));
        if (!net)
            return;
        double mis;
        int its;
        CHECK_OK(bc_rod_network_solve(net, 1.5, &mis, &its));
        bc_rod_point pn, ps;
        CHECK_OK(bc_rod_current(bc_rod_network_branch(net, 1), &pn));
        bc_rod_def d = base(1.0, 5 * m);
        bc_rod *r = NULL;
        CHECK_OK(bc_rod_create(&d, &r));
        CHECK_OK(bc_rod_solve(r, 1.5, &ps, NULL));
        double e =
            hypot(hypot(pn.tip[0] - ps.tip[0], pn.tip[1] - ps.tip[1]), pn.tip[2] - ps.tip[2]);
        hs[q] = 1.0 / (5 * m);
        err[q] = e;
        fprintf(stderr,
                "  stem + straight branch, N = %d + %d: tip (%.6f, %.6f) against the single rod's "
                "(%.6f, %.6f): %.2e L; %d sweeps, mismatch %.1e\n",
                3 * m, 2 * m, pn.tip[0], pn.tip[1], ps.tip[0], ps.tip[1], e, its, mis);
        bc_rod_destroy(r);
        bc_rod_network_destroy(net);
    }
    /* (the single rod converges to the continuum at order 2; the two discretisations differ
     * only at the junction, where they agree to third order) */
    CHECK_ORDER(hs, err, 3, 3.0, 0.3);
    CHECK(err[2] < 1e-4);
}

static void test_fish_tail(void)
{
    bc_rod_branch b[3];
    fish_tail_branches(b, 40, 24);
    /* the stem horizontal along x, gravity -y; the branches fan out in the x-z plane */
    bc_rod_network *net = NULL;
    CHECK_OK(bc_rod_network_create(b, 3, &net));
    if (!net)
        return;
    double mis;
    int its;
    CHECK_OK(bc_rod_network_solve(net, 0.8, &mis, &its));
    bc_rod_point p0, p1, p2;
    CHECK_OK(bc_rod_current(bc_rod_network_branch(net, 0), &p0));
    CHECK_OK(bc_rod_current(bc_rod_network_branch(net, 1), &p1));
    CHECK_OK(bc_rod_current(bc_rod_network_branch(net, 2), &p2));
    /* the tree's weight and its moment about the stem's clamp (the origin) */
    double W = 3 * (0.5 + 2 * 0.3), Mz = 0;
    for (int k = 0; k < 3; k++) {
        bc_rod *r = bc_rod_network_branch(net, k);
        int n = k == 0 ? 40 : 24;
        double *xyz = malloc(sizeof(double) * 3 * (n + 1)), h = (k == 0 ? 0.5 : 0.3) / n;
        bc_rod_centerline(r, xyz, n + 1);
        for (int j = 0; j <= n; j++) {
            double wj = 3 * h * (j == 0 || j == n ? 0.5 : 1.0);
            Mz += xyz[3 * j] * (-wj); /* (x, y, z) x (0, -w, 0): z-component -x w */
        }
        free(xyz);
    }
    /* the clamp's reaction force and (from the branches' loads) the tree's balance */
    double fb = fabs(p0.reaction[1] - W) / W + fabs(p0.reaction[0]) / W + fabs(p0.reaction[2]) / W;
    fprintf(stderr,
            "  fish tail: %d sweeps, mismatch %.1e; the stem's clamp holds %.12f N against the "
            "tree's weight %.12f N (%.1e); moment of the weights about it %.6f N m; stem force "
            "balance %.1e, moment balance %.1e\n",
            its, mis, p0.reaction[1], W, fb, Mz, p0.force_balance, p0.moment_balance);
    CHECK(fb < 1e-9);
    CHECK(p0.force_balance < 1e-8 && p0.moment_balance < 1e-8);
    CHECK(p1.force_balance < 1e-8 && p2.force_balance < 1e-8);
    CHECK(mis < 1e-11);
    /* the two branches mirror each other across the x-y plane */
    fprintf(stderr, "  fish tail tips: (%.6f, %.6f, %.6f) and (%.6f, %.6f, %.6f)\n", p1.tip[0],
            p1.tip[1], p1.tip[2], p2.tip[0], p2.tip[1], p2.tip[2]);
    CHECK_ABS(p1.tip[0], p2.tip[0], 1e-12);
    CHECK_ABS(p1.tip[1], p2.tip[1], 1e-12);
    CHECK_ABS(p1.tip[2], -p2.tip[2], 1e-12);
    CHECK(fabs(p1.tip[2]) > 0.05);
    bc_rod_network_destroy(net);
}

static void test_bad_input(void)
{
    bc_rod_branch b[2];
    b[0].def = base(0.5, 10);
    b[0].parent = 0;
    identity(b[0].offset);
    b[1].def = base(0.5, 10);
    b[1].parent = 0;
    identity(b[1].offset);
    bc_rod_network *net = NULL;
    CHECK_STATUS(bc_rod_network_create(b, 2, &net), BC_ERR_INVALID);
    CHECK_MESSAGE("branch 0 is the stem");
    b[0].parent = -1;
    b[1].parent = 1;
    CHECK_STATUS(bc_rod_network_create(b, 2, &net), BC_ERR_INVALID);
    CHECK_MESSAGE("branch 1: parent = 1");
    b[1].parent = 0;
    b[1].offset[0] = 2;
    CHECK_STATUS(bc_rod_network_create(b, 2, &net), BC_ERR_INVALID);
    CHECK_MESSAGE("offset is not a rotation");
    identity(b[1].offset);
    b[0].def.end = BC_ROD_CLAMPED;
    CHECK_STATUS(bc_rod_network_create(b, 2, &net), BC_ERR_INVALID);
    CHECK_MESSAGE("its end must be free");
    b[0].def.end = BC_ROD_FREE;
    b[1].offset[8] = -1; /* a reflection */
    CHECK_STATUS(bc_rod_network_create(b, 2, &net), BC_ERR_INVALID);
    CHECK_MESSAGE("not a reflection");
    identity(b[1].offset);
    b[1].def.param = BC_ROD_PARAM_END_FORCE;
    CHECK_STATUS(bc_rod_network_create(b, 2, &net), BC_ERR_INVALID);
    CHECK_MESSAGE("share kappa_n");
}

int main(void)
{
    RUN(test_straight_continuation);
    RUN(test_fish_tail);
    RUN(test_bad_input);
    return test_summary();
}
