/* The networks' tests' common rods (test_rod_network.c, test_rod_network_dynamics.c): a
 * branch of length L and n segments, B = 1, w = 3 (along -y), EA = 1e6, tolerance 1e-11;
 * the identity offset; a straight pair; the fish tail. */
#ifndef BC_TEST_NETWORK_FIXTURE_H
#define BC_TEST_NETWORK_FIXTURE_H

#include "bubblecast/rod.h"

#include <math.h>
#include <string.h>

static bc_rod_def base(double L, int n)
{
    bc_rod_def d = bc_rod_def_default();
    d.length = L;
    d.segments = n;
    d.bending_stiffness = 1;
    d.weight_per_length = 3;
    d.stretch_stiffness = 1e6;
    d.tolerance = 1e-11;
    return d;
}

static void identity(double Q[9])
{
    memset(Q, 0, sizeof(double) * 9);
    Q[0] = Q[4] = Q[8] = 1;
}

/* A stem of 0.6 (3m segments) and a branch of 0.4 (2m) continuing it straight: the single
 * rod of length 1 and 5m segments. */
static void straight_pair(int m, bc_rod_branch b[2])
{
    b[0].def = base(0.6, 3 * m);
    b[0].parent = -1;
    identity(b[0].offset);
    b[1].def = base(0.4, 2 * m);
    b[1].parent = 0;
    identity(b[1].offset);
}

/* A fish tail: a 0.5 stem of n0 segments along x, two 0.3 branches of n1 segments turned by
 * +-30 degrees about d1 (the bend's normal: in the plane of the tail). */
static void fish_tail_branches(bc_rod_branch b[3], int n0, int n1)
{
    b[0].def = base(0.5, n0);
    b[0].parent = -1;
    identity(b[0].offset);
    for (int k = 1; k <= 2; k++) {
        b[k].def = base(0.3, n1);
        b[k].parent = 0;
        double a = (k == 1 ? 1 : -1) * 3.14159265358979323846 / 6, *Q = b[k].offset;
        identity(Q);
        Q[4] = cos(a), Q[5] = -sin(a), Q[7] = sin(a), Q[8] = cos(a);
    }
}

#endif
