/* The energy model's and the FEM's kappa_n tables, kept per process: a rod of a section
 * whose curve is known does not compute it again, and its results are the same, bit for
 * bit, whether the curve was found or computed (the table is a function of the inputs in
 * its key alone); another section, elastomer or range computes its own. */
#include "bubblecast/bubblecast.h"
#include "test.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static bc_design g_design;

static bc_exp_rod_result *run(double length, double hf, double p1)
{
    bc_exp_rod_def def;
    bc_exp_rod_def_init(&def);
    def.design = &g_design;
    def.scenario = BC_SCENARIO_FREE;
    def.model = BC_BEND_FEM;
    def.section.h_f_target = hf;
    def.length = length;
    def.pressure_points = 5;
    def.pressure_from = 0;
    def.pressure_to = p1;
    def.gravity = 1;
    bc_exp_rod_result *r = NULL;
    if (bc_exp_rod_run(&def, NULL, &r) != BC_OK) {
        fprintf(stderr, "rod: %s\n", bc_last_error());
        bc_exp_rod_destroy(r);
        return NULL;
    }
    return r;
}

static bool same_points(const bc_exp_rod_result *a, const bc_exp_rod_result *b)
{
    if (a->run.count != b->run.count || a->curvature.n != b->curvature.n)
        return false;
    for (int i = 0; i < a->run.count; i++)
        if (memcmp(a->run.point[i].tip, b->run.point[i].tip, sizeof a->run.point[i].tip) ||
            a->run.point[i].kappa_n != b->run.point[i].kappa_n)
            return false;
    return memcmp(a->curvature.k, b->curvature.k, sizeof(double) * (size_t)a->curvature.n) == 0 &&
           memcmp(a->curvature.p, b->curvature.p, sizeof(double) * (size_t)a->curvature.n) == 0;
}

static void test_found_equals_computed(void)
{
    unsigned long hits, misses;
    CHECK_OK(bc_rod_curvature_cache_set(32));
    bc_exp_rod_result *a = run(0.06, 0.2e-3, 10e3);
    bc_rod_curvature_cache_stats(&hits, &misses);
    CHECK(hits == 0 && misses == 1);
    /* another length of the same section: its curve is found */
    bc_exp_rod_result *b = run(0.08, 0.2e-3, 10e3);
    bc_rod_curvature_cache_stats(&hits, &misses);
    CHECK(hits == 1 && misses == 1);
    /* the same rod again, with the curve computed anew (nothing kept) */
    CHECK_OK(bc_rod_curvature_cache_set(0));
    bc_exp_rod_result *c = run(0.08, 0.2e-3, 10e3);
    bc_rod_curvature_cache_stats(&hits, &misses);
    CHECK(hits == 0 && misses == 1);
    CHECK(a && b && c);
    if (b && c)
        CHECK(same_points(b, c));
    if (a && b)
        CHECK(a->run.point[4].tip[0] != b->run.point[4].tip[0]);
    bc_exp_rod_destroy(a);
    bc_exp_rod_destroy(b);
    bc_exp_rod_destroy(c);
}

static void test_other_inputs_miss(void)
{
    unsigned long hits, misses;
    CHECK_OK(bc_rod_curvature_cache_set(32));
    bc_exp_rod_result *a = run(0.06, 0.2e-3, 10e3);
    bc_exp_rod_result *b = run(0.06, 0.25e-3, 10e3); /* another membrane */
    bc_exp_rod_result *c = run(0.06, 0.2e-3, 12e3);  /* another range */
    bc_rod_curvature_cache_stats(&hits, &misses);
    CHECK(hits == 0 && misses == 3);
    CHECK(a && b && c);
    if (a && b)
        CHECK(a->curvature.k[a->curvature.n - 1] != b->curvature.k[b->curvature.n - 1]);
    bc_exp_rod_destroy(a);
    bc_exp_rod_destroy(b);
    bc_exp_rod_destroy(c);
    CHECK_STATUS(bc_rod_curvature_cache_set(65), BC_ERR_INVALID);
    CHECK_MESSAGE("entries = 65");
}

int main(void)
{
    if (bc_design_parse("{\"material\": \"VPS-32\"}", "test", &g_design) != BC_OK)
        return 1;
    RUN(test_found_equals_computed);
    RUN(test_other_inputs_miss);
    return test_summary();
}
