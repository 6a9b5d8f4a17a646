/* The rod's scenarios at the edges of the recipes that cast (Jones et al., Nature 599, 229,
 * 2021: the blocked tip of Fig. 3c, the hanging and pulled muscles of Fig. 4): each run
 * either converges or ends its branch at a physical limit, the points up to there kept, the
 * reason in the experiment's words, never a NaN. */
#include "bubblecast/bubblecast.h"
#include "bubblecast/exp_rod.h"
#include "test.h"

static bc_design g_mat[3];
static const char *const k_mat[3] = {"VPS-08", "VPS-16", "VPS-32"};

static int setup_materials(void)
{
    for (int m = 0; m < 3; m++) {
        bc_design_init(&g_mat[m]);
        if (bc_material_find(k_mat[m], &g_mat[m].cast.material) != BC_OK)
            return 1;
    }
    return 0;
}

typedef struct recipe {
    int material, scenario;
    double radius, length, h_f, p0, p1;
    int points;
} recipe;

static int run(const recipe *rc, bc_exp_rod_result **r)
{
    static bc_design d;
    d = g_mat[rc->material];
    d.cast.radius = rc->radius;
    bc_exp_rod_def def;
    bc_exp_rod_def_init(&def);
    def.design = &d;
    def.scenario = rc->scenario;
    def.length = rc->length;
    def.section.h_f_target = rc->h_f;
    def.pressure_points = rc->points;
    def.pressure_from = rc->p0;
    def.pressure_to = rc->p1;
    if (rc->scenario == BC_SCENARIO_BLOCK && rc->points > 1)
        def.mode = BC_ROD_MODE_SWEEP;
    return bc_exp_rod_run(&def, NULL, r);
}

static bool all_finite(const bc_exp_rod_result *r)
{
    for (int i = 0; i < r->run.count; i++) {
        const bc_rod_point *p = &r->run.point[i];
        double v[] = {p->param,     p->kappa_n,     p->tip[0], p->tip[1],  p->tip[2],
                      p->tip_angle, p->plane_force, p->energy, p->residual};
        for (size_t k = 0; k < sizeof v / sizeof v[0]; k++)
            if (!isfinite(v[k]))
                return false;
    }
    return true;
}

/* A blocked cantilever asked for kappa_n L ~ 20 (VPS-08 at 15 kPa): it used to fail in the
 * jump past the fold ("no converged state on the way"). Its tip holds the plate up to
 * kappa_n L ~ 2.5, where the planar branch loses its stability and the rod tips over onto
 * the plate: the run stops there, that last stable state kept, and its force is the linear
 * beam's 3 B kappa_n / (2 L) within the elastica's correction at that bend (a few %). */
static void test_block_tips_over(void)
{
    recipe rc = {0, BC_SCENARIO_BLOCK, 2.68e-3, 74.2e-3, 169e-6, 15e3, 15e3, 1};
    bc_exp_rod_result *r = NULL;
    CHECK_OK(run(&rc, &r));
    CHECK(r != NULL);
    if (!r)
        return;
    CHECK(r->run.physical_stop == 1);
    CHECK(r->run.count == 1);
    CHECK(all_finite(r));
    CHECK(strstr(r->run.message, "tips over sideways") != NULL);
    CHECK(strstr(r->run.message, "solver:") != NULL);
    CHECK(strstr(r->warning, "tips over sideways") != NULL); /* what the command line prints */
    if (r->run.count == 1) {
        const bc_rod_point *p = &r->run.point[0];
        double kl = p->kappa_n * r->setup.length;
        CHECK(kl > 2.0 && kl < 3.2);
        CHECK(p->stable == 1 && p->converged == 1);
        CHECK_REL(r->run.stop_value, p->kappa_n, 1e-12);
        double linear = 1.5 * r->setup.bending_stiffness * p->kappa_n / r->setup.length;
        CHECK_REL(p->plane_force, linear, 0.1);
        CHECK(p->tip[0] > 0.9 * r->setup.length); /* still on its tip, not slid */
    }
    bc_exp_rod_destroy(r);
}

/* The same blocked rod loaded through pressures: the branch up to the tip-over is kept, every
 * point stable, the force growing with the pressure. */
static void test_block_branch_kept(void)
{
    recipe rc = {0, BC_SCENARIO_BLOCK, 2.68e-3, 74.2e-3, 169e-6, 0, 9e3, 13};
    bc_exp_rod_result *r = NULL;
    CHECK_OK(run(&rc, &r));
    if (!r)
        return;
    CHECK(r->run.physical_stop == 1);
    CHECK(r->run.count >= 3);
    CHECK(all_finite(r));
    for (int i = 1; i < r->run.count; i++) {
        CHECK(r->run.point[i].stable == 1);
        CHECK(r->run.point[i].plane_force >= r->run.point[i - 1].plane_force);
    }
    bc_exp_rod_destroy(r);
}

/* The same blocked rod traced (the mode through folds and unstable parts) to 15 kPa: past
 * the tip-over the unstable branch slides the tip along the plate, folds, and the trace gave
 * out there with the solver's words alone. It now ends as a physical stop: the branch kept
 * to there, stable up to the tip-over at kappa_n L ~ 3 (as the sweep finds it, between 2.5
 * and 3.2 above), unstable after it, and the reason in the warning. */
static void test_block_trace_past_tip_over(void)
{
    static bc_design d;
    d = g_mat[0];
    d.cast.radius = 2.68e-3;
    bc_exp_rod_def def;
    bc_exp_rod_def_init(&def);
    def.design = &d;
    def.scenario = BC_SCENARIO_BLOCK;
    def.length = 74.2e-3;
    def.section.h_f_target = 169e-6;
    def.pressure_points = 41;
    def.pressure_from = 0;
    def.pressure_to = 15e3;
    def.mode = BC_ROD_MODE_TRACE;
    bc_exp_rod_result *r = NULL;
    CHECK_OK(bc_exp_rod_run(&def, NULL, &r));
    if (!r)
        return;
    CHECK(r->run.physical_stop == 1);
    CHECK(all_finite(r));
    CHECK(r->run.count >= 20);
    CHECK(strstr(r->run.message, "tips over sideways") != NULL);
    CHECK(strstr(r->run.message, "no real rod") != NULL);
    CHECK(strstr(r->warning, "tips over sideways") != NULL);
    int first = -1;
    for (int i = 0; i < r->run.count && first < 0; i++)
        if (!r->run.point[i].stable)
            first = i;
    CHECK(first > 0);
    if (first > 0) {
        double kl = r->run.point[first].kappa_n * r->setup.length;
        double kl_stable = r->run.point[first - 1].kappa_n * r->setup.length;
        CHECK(kl_stable > 2.0 && kl_stable < 3.2);
        CHECK(kl > 2.5 && kl < 4.0);
        CHECK(r->run.point[r->run.count - 1].stable == 0);
        CHECK_REL(r->run.stop_value, r->run.point[r->run.count - 1].param, 1e-12);
    }
    bc_exp_rod_destroy(r);
}

/* A short blocked cantilever (VPS-16, R = 1.83 mm, L = 20.4 mm) traced over 21 pressures
 * from 0 to 13 kPa: the first ones bend it by kappa_n L of 1e-6 to 1e-4, its tip pressing
 * the plate with micronewtons, its nodes near the clamp and the tip at the onset of the
 * plate's contact (within a few of its softplus widths, 1e-10 L), where Newton crawls from
 * any predictor: the trace stalled there at the start ("the continuation step fell below
 * step_min"). The stall now descends to the next value, and the trace goes through: every
 * point stable, the force the linear beam's 3 B kappa_n / (2 L) at kappa_n L = 0.17 (the
 * elastica's correction there is below 1%). */
static void test_block_trace_small_forces(void)
{
    static bc_design d;
    d = g_mat[1];
    d.cast.radius = 1.8263853615783587e-3;
    bc_exp_rod_def def;
    bc_exp_rod_def_init(&def);
    def.design = &d;
    def.scenario = BC_SCENARIO_BLOCK;
    def.length = 20.394389133226724e-3;
    def.section.h_f_target = 197.37156880930775e-6;
    def.pressure_points = 21;
    def.pressure_from = 0;
    def.pressure_to = 13.014801879216098e3;
    def.mode = BC_ROD_MODE_TRACE;
    bc_exp_rod_result *r = NULL;
    CHECK_OK(bc_exp_rod_run(&def, NULL, &r));
    if (!r)
        return;
    CHECK(all_finite(r));
    CHECK(r->run.physical_stop == 0);
    CHECK(r->run.count == 21);
    for (int i = 0; i < r->run.count; i++)
        CHECK(r->run.point[i].stable == 1);
    if (r->run.count == 21) {
        const bc_rod_point *p = &r->run.point[20];
        CHECK_REL(p->plane_force, 1.5 * r->setup.bending_stiffness * p->kappa_n / r->setup.length,
                  0.01);
        CHECK(r->run.point[20].plane_force > r->run.point[10].plane_force);
    }
    bc_exp_rod_destroy(r);
}

/* A pressure past the scaling law's fitted range (kappa_n R = 6.4 at 15 kPa): the free rod is
 * bent to the range's end, kappa_n R = 1, and the branch stops there with that reason. */
static void test_past_fit_balloons(void)
{
    recipe rc = {0, BC_SCENARIO_FREE, 2.58e-3, 56.5e-3, 119e-6, 0, 15e3, 6};
    bc_exp_rod_result *r = NULL;
    CHECK_OK(run(&rc, &r));
    if (!r)
        return;
    CHECK(r->run.physical_stop == 1);
    CHECK(r->fit_dropped == 2);
    CHECK(strstr(r->run.message, "balloons") != NULL);
    CHECK(strstr(r->warning, "balloons") != NULL);
    CHECK(strstr(r->run.message, "kappa_n R = 1 ") != NULL);
    CHECK(all_finite(r));
    CHECK(r->run.count == 5);
    if (r->run.count > 0) {
        const bc_rod_point *p = &r->run.point[r->run.count - 1];
        CHECK_REL(p->kappa_n * r->setup.tube_radius, 1.0, 1e-9);
        CHECK(isfinite(r->run.point_pressure[r->run.count - 1]));
        CHECK(r->run.point_pressure[r->run.count - 1] < 15e3);
    }
    bc_exp_rod_destroy(r);
}

/* A short, thick hanging muscle (L / R = 12) coiled to kappa_n R = 0.76: its coils touch
 * each other far more than 16 pairs a node, which used to be taken for a collapse. */
static void test_short_thick_hang(void)
{
    recipe rc = {2, BC_SCENARIO_HANG, 0.838e-3, 10.1e-3, 118e-6, 97.11e3, 97.11e3, 1};
    bc_exp_rod_result *r = NULL;
    CHECK_OK(run(&rc, &r));
    if (!r)
        return;
    CHECK(all_finite(r));
    CHECK(r->run.count == 1);
    if (r->run.count == 1) {
        CHECK(r->run.point[0].self_contacts > 0);
        CHECK(r->run.point[0].stable == 1);
    }
    bc_exp_rod_destroy(r);
}

/* A pulled muscle whose coil snaps open under the grip: the descent past each fold used to
 * stop after 800 iterations; the whole pull now goes through (21 elongations). */
static void test_pull_snaps_open(void)
{
    recipe rc = {2, BC_SCENARIO_PULL, 5.18e-3, 112e-3, 301e-6, 44.53e3, 44.53e3, 1};
    bc_exp_rod_result *r = NULL;
    CHECK_OK(run(&rc, &r));
    if (!r)
        return;
    CHECK(all_finite(r));
    CHECK(r->run.n == 21);
    CHECK(r->run.count >= 21);
    bc_exp_rod_destroy(r);
}

/* A long, thin free rod asked for kappa_n L = 304 on 100 segments: the jump past its fold
 * used to fail; it now converges, and says that its segments (3 rad each) do not resolve
 * the coils. */
static void test_free_unresolved(void)
{
    recipe rc = {0, BC_SCENARIO_FREE, 0.802e-3, 261e-3, 62.3e-6, 13.08e3, 13.08e3, 1};
    bc_exp_rod_result *r = NULL;
    CHECK_OK(run(&rc, &r));
    if (!r)
        return;
    CHECK(all_finite(r));
    CHECK(r->unresolved == 1);
    CHECK(r->unresolved_kappa * r->setup.length / r->setup.segments > 1.5);
    CHECK(strstr(r->warning, "do not resolve those coils") != NULL);
    bc_exp_rod_destroy(r);
    /* within the segments' reach, no such warning */
    recipe ok = {0, BC_SCENARIO_FREE, 0.802e-3, 61e-3, 62.3e-6, 0, 6e3, 3};
    CHECK_OK(run(&ok, &r));
    if (r) {
        CHECK(r->unresolved == 0);
        CHECK(strstr(r->warning, "resolve") == NULL);
    }
    bc_exp_rod_destroy(r);
}

/* A long pulled muscle (L = 226 mm) whose coil opens at the first pull through an S-shaped
 * branch: no descent from the fold lands, the branch followed on through its unstable part
 * reaches its next stable part. */
static void test_pull_s_branch(void)
{
    recipe rc = {0, BC_SCENARIO_PULL, 4.63e-3, 226e-3, 336e-6, 10.65e3, 10.65e3, 1};
    bc_exp_rod_result *r = NULL;
    CHECK_OK(run(&rc, &r));
    if (!r)
        return;
    CHECK(all_finite(r));
    CHECK(r->run.count >= 21);
    for (int i = 0; i < r->run.count; i++)
        if (!r->run.point[i].fold)
            CHECK(r->run.point[i].stable == 1);
    bc_exp_rod_destroy(r);
}

/* Long, thin hanging muscles (R = 0.52-0.54 mm, L = 292-294 mm, VPS-32 at 84 kPa, kappa_n R
 * = 0.94) on the default 100 segments, each 2.9 mm, 5.6 tube radii: they coil by 5.3 rad a
 * segment into a tight coil whose nodes have more contact candidates within reach (3a + h)
 * than the 16 a node a resolved coil needs, which used to be taken for a collapse
 * ("more than 1616 node pairs"). They converge now: stable, the coil pressed turn on turn,
 * shorter than the straight rod, with the warning that the segments do not resolve it. */
static void test_hang_coarse_coil(void)
{
    const recipe rcs[2] = {
        {2, BC_SCENARIO_HANG, 0.517996e-3, 291.827e-3, 55.6268e-6, 84.3371e3, 84.3371e3, 1},
        {2, BC_SCENARIO_HANG, 0.541417e-3, 293.503e-3, 57.4338e-6, 84.4796e3, 84.4796e3, 1}};
    for (int k = 0; k < 2; k++) {
        bc_exp_rod_result *r = NULL;
        CHECK_OK(run(&rcs[k], &r));
        if (!r)
            continue;
        CHECK(all_finite(r));
        CHECK(r->run.count == 1);
        CHECK(r->unresolved == 1);
        CHECK(strstr(r->warning, "do not resolve those coils") != NULL);
        if (r->run.count == 1) {
            const bc_rod_point *p = &r->run.point[0];
            CHECK(p->stable == 1 && p->converged == 1);
            CHECK(p->self_contacts > 100); /* turn on turn along the coil */
            /* the coil hangs shorter than a tenth of the rod, several turns stacked tube
             * on tube (2R a turn) */
            double l = fabs(p->tip[1]);
            CHECK(l < 0.1 * r->setup.length);
            CHECK(l > 5 * 2 * r->setup.tube_radius);
        }
        bc_exp_rod_destroy(r);
    }
}

/* A long, thin pulled muscle (VPS-16, R = 0.87 mm, L = 274 mm, kappa_n L = 111 at 47 kPa):
 * inflating it from rest folds its coil 11 times, and one of the descents past those folds
 * used to go on for some 760 searches of its line after it was stuck (no step lowering the
 * potential, the shift growing tenfold each time), half of the pull's time; it now gives up
 * at once, and the next, shorter jump lands as before. The curve is the one computed before
 * (the stored hanging tip and the grip's pull at two elongations, within 1e-6: the solver's
 * tolerance is 1e-9 of the force scale). */
static void test_pull_stuck_descent(void)
{
    recipe rc = {1,
                 BC_SCENARIO_PULL,
                 0.87145406273510384e-3,
                 274.36593909800303e-3,
                 172.75544872118439e-6,
                 47.409672909894056e3,
                 47.409672909894056e3,
                 1};
    bc_exp_rod_result *r = NULL;
    CHECK_OK(run(&rc, &r));
    if (!r)
        return;
    CHECK(all_finite(r));
    CHECK(r->run.count == 23);
    if (r->run.count == 23) {
        CHECK_REL(r->run.point[0].tip[1], -74.16978447e-3, 1e-6);
        CHECK_REL(-r->run.point[11].end_reaction[1], 0.006480503315, 1e-6);
        CHECK_REL(-r->run.point[22].end_reaction[1], 0.03855690812, 1e-6);
        CHECK_REL(r->run.point[22].param, 0.1801765392, 1e-6); /* 90% of L - l: with the tip */
    }
    bc_exp_rod_destroy(r);
}

/* The engine's stop where the stable branch ends: refused outside 0, 1, naming the field;
 * on, a sweep of the blocked cantilever ends with BC_LIMIT_POINT at a stable state, the
 * points before it kept. */
static void test_engine_stop(void)
{
    bc_rod_def d = bc_rod_def_default();
    d.length = 0.0742;
    d.segments = 60;
    d.bending_stiffness = 2.385e-6;
    d.planar = 1;
    d.plane_contact = 1;
    d.plane_point[1] = 2.68e-3;
    d.plane_normal[1] = -1;
    d.tube_radius = 2.68e-3;
    d.stop_at_instability = 2;
    bc_rod *rod = NULL;
    CHECK_STATUS(bc_rod_create(&d, &rod), BC_ERR_INVALID);
    CHECK(strstr(bc_last_error(), "stop_at_instability") != NULL);
    d.stop_at_instability = 1;
    CHECK_OK(bc_rod_create(&d, &rod));
    if (!rod)
        return;
    double k[40];
    for (int i = 0; i < 40; i++)
        k[i] = 10.0 / d.length * i / 39; /* kappa_n L to 10 */
    bc_rod_point pt[80];
    int count = 0;
    bc_rod_stats st;
    CHECK_STATUS(bc_rod_sweep(rod, k, 40, 80, pt, &count, &st), BC_LIMIT_POINT);
    CHECK(count >= 2 && count < 40);
    if (count >= 2) {
        const bc_rod_point *last = &pt[count - 1];
        CHECK(last->stable == 1 && last->converged == 1);
        CHECK(last->kappa_n * d.length > 1.0 && last->kappa_n * d.length < 10.0);
        CHECK(last->kappa_n > pt[count - 2].kappa_n);
        CHECK(isfinite(last->plane_force) && last->plane_force > 0);
    }
    bc_rod_destroy(rod);
}

/* The paper's muscle (VPS-16, R = 1.6 mm, h_f = 0.17 mm, L = 320 mm) traced through every
 * fold of its contraction curve, kappa_n L from 0 to 40 in 41 values, with self-contact, at
 * N = 50, 100, 200 and 400 segments, in the plane (34 to 80 folds) and in 3D: every
 * resolution goes through.
 * At N = 200 in the plane the trace once stopped on the unstable branch at kappa_n L = 23.5,
 * where a pair of nodes sat at the self-contact's cutoff and the force dropped there (6e-6 k
 * d0) switched on and off between Newton's iterates; the penalty now tapers to zero. */
static void test_hang_trace_every_resolution(void)
{
    static const int nodes[4] = {50, 100, 200, 400};
    for (int planar = 1; planar >= 0; planar--)
        for (int q = 0; q < 4; q++) {
            static bc_design d;
            d = g_mat[1];
            d.cast.radius = 1.6e-3;
            bc_exp_rod_def def;
            bc_exp_rod_def_init(&def);
            def.design = &d;
            def.scenario = BC_SCENARIO_HANG;
            def.mode = BC_ROD_MODE_TRACE;
            def.planar = planar;
            def.segments = nodes[q];
            def.length = 0.32;
            def.section.h_f_target = 0.17e-3;
            def.curvature_points = 41;
            def.curvature_from = 0;
            def.curvature_to = 40 / 0.32;
            bc_exp_rod_result *r = NULL;
            int s = bc_exp_rod_run(&def, NULL, &r);
            if (s)
                fprintf(stderr, "  N = %d %s: %s\n", nodes[q], planar ? "planar" : "3D",
                        bc_last_error());
            CHECK(s == BC_OK && r && all_finite(r));
            if (r) {
                int folds = 0;
                for (int i = 0; i < r->run.count; i++)
                    folds += r->run.point[i].fold;
                printf("  N = %d, %s: %d points, %d folds\n", nodes[q], planar ? "planar" : "3D",
                       r->run.count, folds);
                /* the plane's branch folds; in 3D the rod coils out of the plane without a
                 * fold (its imperfection, the bend angle) */
                CHECK(r->run.count >= 41 && (!planar || folds >= 2));
            }
            bc_exp_rod_destroy(r);
        }
}

int main(void)
{
    if (setup_materials()) {
        fprintf(stderr, "materials: %s\n", bc_last_error());
        return 1;
    }
    RUN(test_block_tips_over);
    RUN(test_block_branch_kept);
    RUN(test_block_trace_past_tip_over);
    RUN(test_block_trace_small_forces);
    RUN(test_past_fit_balloons);
    RUN(test_short_thick_hang);
    RUN(test_pull_snaps_open);
    RUN(test_pull_s_branch);
    RUN(test_pull_stuck_descent);
    RUN(test_free_unresolved);
    RUN(test_hang_coarse_coil);
    RUN(test_engine_stop);
    RUN(test_hang_trace_every_resolution);
    return test_summary();
}
