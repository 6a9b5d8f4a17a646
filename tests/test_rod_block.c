/* The block scenario's start (Jones et al., Nature 599, 229, 2021, Fig. 3c-d: the blocking
 * force at the tip): traced from rest through a list of pressures, whatever the length's
 * last digits. The rest state once had every node of the straight rod at the onset of the
 * plate's contact at once, and for about a quarter of lengths (0.053655798401651938 m,
 * 0.052012 m among them) Newton's first steps cycled between which nodes touch until the
 * step fell below its minimum at kappa_n ~ 4e-5 1/m. Checked too: the force at small
 * kappa_n is the propped cantilever's, F = 3 B kappa_n / (2 L) (a clamped-free beam of
 * natural curvature kappa_n held at its tip's rest height), to the plate's offset and the
 * discretisation (6e-5 to 9e-5 seen; 3e-4 allowed). */
#include "bubblecast/bubblecast.h"
#include "test.h"

#include <math.h>
#include <stdio.h>

static bc_design g_design;

static void test_lengths_start(void)
{
    static const double lengths[] = {0.053655798401651938, 0.052012, 0.064903732290449823,
                                     0.023733806130396978, 0.02, 0.08};
    for (size_t i = 0; i < sizeof lengths / sizeof lengths[0]; i++) {
        bc_exp_rod_def def;
        bc_exp_rod_def_init(&def);
        def.design = &g_design;
        def.scenario = BC_SCENARIO_BLOCK;
        def.mode = BC_ROD_MODE_TRACE;
        def.section.h_f_target = 165e-6;
        def.length = lengths[i];
        def.pressure_points = 4;
        def.pressure_from = 0;
        def.pressure_to = 15e3;
        bc_exp_rod_result *r = NULL;
        int s = bc_exp_rod_run(&def, NULL, &r);
        if (s != BC_OK)
            fprintf(stderr, "  L = %.17g m: %s\n", lengths[i], bc_last_error());
        CHECK(s == BC_OK && r && r->run.count == 4);
        if (s == BC_OK && r && r->run.count == 4) {
            /* the first pressure above rest: kappa_n L ~ 0.04, the linear beam's range */
            const bc_rod_point *p = &r->run.point[1];
            double B = r->setup.bending_stiffness, L = lengths[i];
            CHECK_REL(p->plane_force, 1.5 * B * p->kappa_n / L, 3e-4);
            printf("  L = %.5g m: kappa_n L = %.3g, F / (3 B kappa_n / 2 L) - 1 = %.2e\n", L, p->kappa_n * L, p->plane_force / (1.5 * B * p->kappa_n / L) - 1);
        }
        bc_exp_rod_destroy(r);
    }
}

int main(void)
{
    if (bc_design_parse("{\"material\": \"VPS-16\", \"cast\": {\"radius\": \"1.6mm\", \"ca\": 3}}",
                        "test", &g_design) != BC_OK)
        return 1;
    RUN(test_lengths_start);
    return test_summary();
}
