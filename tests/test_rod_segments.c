/* A mold's segments cast by other recipes, under the energy model and the FEM: each
 * segment bends on its own section's curve at the pressure the sections share (one air
 * channel), not on the base section's curve scaled by the scaling law's ratio.
 *
 * The check is closed-form: a free rod without gravity takes its natural shape, so its tip
 * angle is the integral of the natural curvature, kappa_b(P) L_b + kappa_s(P) L_s over the
 * base's and the segment's lengths, with kappa_b and kappa_s each section's own curvature
 * at P, here computed apart by the same model for a straight rod cast by each recipe. The
 * example is the two-recipe actuator (VPS-32, R = 2.4 mm, its second half waiting 600 s
 * instead of 300 s before the bubble: a thicker membrane that bends less). */
#include "bubblecast/bubblecast.h"
#include "test.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const char *const k_two_recipes =
    "{\"material\": \"VPS-32\", \"cast\": {\"radius\": \"2.4mm\", \"ca\": 3, \"wait\": \"%s\"},"
    " \"mold\": {\"up\": [0, 0, 1], \"pieces\": [{\"type\": \"line\", \"length\": \"80mm\"}],"
    " \"segments\": [{\"from\": \"40mm\", \"to\": \"80mm\", \"cast\": {\"wait\": \"%s\"}}]}}";

static const char *const k_straight =
    "{\"material\": \"VPS-32\", \"cast\": {\"radius\": \"2.4mm\", \"ca\": 3, \"wait\": \"%s\"}}";

/* The free rod of the design (80 mm without a mold) at n pressures from 0 to p1. */
static bc_exp_rod_result *run(const bc_design *d, unsigned model, double p1, int n)
{
    bc_exp_rod_def def;
    bc_exp_rod_def_init(&def);
    def.design = d;
    def.scenario = BC_SCENARIO_FREE;
    def.model = model;
    def.length = 0.08;
    def.pressure_points = n;
    def.pressure_from = 0;
    def.pressure_to = p1;
    bc_exp_rod_result *r = NULL;
    int s = bc_exp_rod_run(&def, NULL, &r);
    if (s != BC_OK)
        fprintf(stderr, "rod: %d %s\n", s, bc_last_error());
    return s == BC_OK ? r : (bc_exp_rod_destroy(r), NULL);
}

static int parse(const char *format, const char *w0, const char *w1, bc_design *d)
{
    char text[1024];
    snprintf(text, sizeof text, format, w0, w1);
    return bc_design_parse(text, "test", d);
}

/* The tip angle is kappa_b L / 2 + kappa_s L / 2 at each pressure, to the solver's tolerance
 * (the segment's boundary falls on a node: the nodes' cells integrate the curvature
 * exactly); the factor reported is kappa_s / kappa_b at the last pressure. */
static void test_own_curves(unsigned model)
{
    static bc_design mold, base, seg;
    CHECK_OK(parse(k_two_recipes, "300s", "600s", &mold));
    CHECK_OK(parse(k_straight, "300s", "", &base));
    CHECK_OK(parse(k_straight, "600s", "", &seg));
    bc_exp_rod_result *rm = run(&mold, model, 20e3, 5), *rb = run(&base, model, 20e3, 5),
                      *rs = run(&seg, model, 20e3, 5);
    CHECK(rm && rb && rs);
    if (rm && rb && rs) {
        CHECK(rm->run.count == 5 && rb->run.count == 5 && rs->run.count == 5);
        double L = 0.08;
        for (int i = 1; i < rm->run.count; i++) {
            double kb = rb->run.point[i].kappa_n, ks = rs->run.point[i].kappa_n;
            double want = 0.5 * L * (kb + ks), got = rm->run.point[i].tip_angle;
            CHECK_ABS(got, want, 1e-6 * want);
        }
        CHECK(strstr(rm->warning, "scaling law's ratio") == NULL);
        double kb = rb->run.point[4].kappa_n, ks = rs->run.point[4].kappa_n;
        CHECK_ABS(rm->setup.seg_kappa_factor[0], ks / kb, 1e-9);
        /* the scaling law's ratio at the same recipes, which does not depend on P */
        bc_exp_rod_result *rl = run(&mold, BC_BEND_SCALING, 20e3, 5);
        CHECK(rl != NULL);
        if (rl) {
            printf("  %s: kappa_s / kappa_b = %.4f at 20 kPa; the scaling law's ratio %.4f\n",
                   bc_bend_model_name(model), ks / kb, rl->setup.seg_kappa_factor[0]);
            CHECK(fabs(ks / kb - rl->setup.seg_kappa_factor[0]) > 0.02);
        }
        bc_exp_rod_destroy(rl);
    }
    bc_exp_rod_destroy(rm);
    bc_exp_rod_destroy(rb);
    bc_exp_rod_destroy(rs);
}

/* A thinner segment (60 s of waiting: h_f ~ 96 um against 393 um) reaches its pressure
 * limit point (about 21.6 kPa under the FEM) long before the base section: the pressures
 * past it are not traced, and the warning names the segment and the pressure. */
static void test_segment_limit(void)
{
    static bc_design mold;
    CHECK_OK(parse(k_two_recipes, "600s", "60s", &mold));
    bc_exp_rod_result *r = run(&mold, BC_BEND_FEM, 30e3, 7);
    CHECK(r != NULL);
    if (r) {
        printf("  %s\n", r->warning);
        CHECK(r->run.count == 5); /* 0, 5, 10, 15, 20 kPa */
        CHECK(strstr(r->warning, "segment 1") && strstr(r->warning, "limit point"));
        CHECK(r->segment_curvature[0].has_limit);
        CHECK(r->segment_curvature[0].limit_pressure > 20e3 &&
              r->segment_curvature[0].limit_pressure < 25e3);
    }
    bc_exp_rod_destroy(r);
}

/* A motion's program past the thin segment's limit point is refused before any frame,
 * naming the segment and its limit; one below it runs. */
static void test_motion_limit(void)
{
    static bc_design mold;
    CHECK_OK(parse(k_two_recipes, "600s", "60s", &mold));
    for (int k = 0; k < 2; k++) {
        bc_exp_rod_def def;
        bc_exp_rod_def_init(&def);
        def.design = &mold;
        def.scenario = BC_SCENARIO_FREE;
        def.model = BC_BEND_FEM;
        def.duration = 0.1;
        def.pressure_points = 1;
        def.pressure_from = def.pressure_to = k == 0 ? 30e3 : 15e3;
        bc_exp_rod_result *r = NULL;
        int s = bc_exp_rod_run(&def, NULL, &r);
        if (k == 0) {
            CHECK(s == BC_ERR_INVALID && r == NULL);
            CHECK_MESSAGE("segment 1 (from 40 to 80 mm)");
            CHECK_MESSAGE("limit point at 21.6");
        } else {
            CHECK(s == BC_OK && r && r->setup.curvature_of != NULL);
        }
        bc_exp_rod_destroy(r);
    }
}

static void test_own_curves_fem(void) { test_own_curves(BC_BEND_FEM); }
static void test_own_curves_energy(void) { test_own_curves(BC_BEND_ENERGY); }

int main(void)
{
    RUN(test_own_curves_fem);
    RUN(test_own_curves_energy);
    RUN(test_segment_limit);
    RUN(test_motion_limit);
    return test_summary();
}
