/* The networks' tests' common rods (test_rod_network.c, test_rod_network_dynamics.c): a
 * branch of length L and n segments, B = 1, w = 3 (along -y), EA = 1e6, tolerance 1e-11;
 * the identity offset. */
#ifndef BC_TEST_NETWORK_FIXTURE_H
#define BC_TEST_NETWORK_FIXTURE_H

#include "bubblecast/rod.h"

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

#endif
