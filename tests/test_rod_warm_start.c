/* The warm start (rod.h's bc_rod_set_natural): a naturally curved cantilever (kappa_n L = 3,
 * a little short of a half circle) under its weight (w L^3 / B = 2), solved from its natural
 * arc, takes a few Newton iterations where following kappa_n from the straight rod takes
 * tens, and reaches the same equilibrium (the tip to 1e-9 L); 3D and planar. And the refusals. */
#include "bubblecast/rod.h"
#include "test.h"

#include <math.h>
#include <stdio.h>

static bc_rod_def cantilever(int planar)
{
    bc_rod_def d = bc_rod_def_default();
    d.length = 1;
    d.segments = 100;
    d.bending_stiffness = 1;
    d.weight_per_length = 2;
    d.gravity[0] = 0, d.gravity[1] = -1, d.gravity[2] = 0;
    d.tangent[0] = 1, d.tangent[1] = 0, d.tangent[2] = 0;
    d.normal[0] = 0, d.normal[1] = 1, d.normal[2] = 0;
    d.planar = planar;
    d.tolerance = 1e-10;
    return d;
}

static void test_curved_cantilever(void)
{
    for (int planar = 0; planar < 2; planar++) {
        bc_rod_def d = cantilever(planar);
        bc_rod *cold = NULL, *warm = NULL;
        CHECK_OK(bc_rod_create(&d, &cold));
        CHECK_OK(bc_rod_create(&d, &warm));
        bc_rod_point pc, pw;
        bc_rod_stats sc, sw;
        CHECK_OK(bc_rod_solve(cold, 3.0, &pc, &sc));
        CHECK_OK(bc_rod_set_natural(warm, 3.0));
        CHECK_OK(bc_rod_solve(warm, 3.0, &pw, &sw));
        printf("  %s: from the straight rod %d Newton iterations (%d steps), from the arc %d; "
               "the tips %.3e L apart\n",
               planar ? "planar" : "3D", sc.iterations, sc.steps, sw.iterations,
               hypot(pc.tip[0] - pw.tip[0], pc.tip[1] - pw.tip[1]));
        CHECK(sw.iterations <= 6);
        CHECK(sc.iterations > 3 * sw.iterations);
        for (int i = 0; i < 3; i++)
            CHECK_ABS(pw.tip[i], pc.tip[i], 1e-9);
        CHECK(pw.stable && pw.converged);
        bc_rod_destroy(cold);
        bc_rod_destroy(warm);
    }
}

static void test_refusals(void)
{
    bc_rod_def d = cantilever(0);
    d.param = BC_ROD_PARAM_END_FORCE;
    d.param_direction[1] = 1;
    bc_rod *r = NULL;
    CHECK_OK(bc_rod_create(&d, &r));
    CHECK_STATUS(bc_rod_set_natural(r, 1.0), BC_ERR_INVALID);
    CHECK_MESSAGE("not kappa_n");
    bc_rod_destroy(r);
    CHECK_STATUS(bc_rod_set_natural(NULL, 1.0), BC_ERR_INVALID);
    d = cantilever(0);
    CHECK_OK(bc_rod_create(&d, &r));
    CHECK_STATUS(bc_rod_set_natural(r, NAN), BC_ERR_INVALID);
    CHECK_MESSAGE("kappa_n");
    bc_rod_destroy(r);
}

int main(void)
{
    RUN(test_curved_cantilever);
    RUN(test_refusals);
    return test_summary();
}
