/* The rod's stretching stiffness through the experiment (exp_rod.h's stretch): a rod hanging
 * straight under its weight w stretches by the closed form of a bar under its own weight,
 * l = L + w L^2 / (2 EA) (the tension at s is w (L - s)), for each choice: the engine's
 * default 1e7 B1/L^2 (l/L - 1 = 4.1e-5 for the paper's muscle, Jones et al., Nature 599,
 * 229, 2021, Fig. 4d: VPS-16, R = 1.6 mm, h_f = 170 um, L = 320 mm), inextensible (1e9
 * B1/L^2, a hundred times less), the elastomer's own 3 G A (the cured tube's real stretch,
 * 3.5e-3) and a given EA; and the option's refusals. */
#include "bubblecast/bubblecast.h"
#include "test.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static bc_design g_design;

static bc_exp_rod_result *hang_straight(const char *stretch)
{
    bc_exp_rod_def def;
    bc_exp_rod_def_init(&def);
    def.design = &g_design;
    char opt[256];
    snprintf(opt, sizeof opt,
             "{\"scenario\": \"hang\", \"natural_curvature\": \"0\", \"length\": \"320mm\", "
             "\"hf\": \"170um\", \"stretch_stiffness\": \"%s\"}",
             stretch);
    if (bc_exp_rod_def_from_json(opt, &def)) {
        fprintf(stderr, "options: %s\n", bc_last_error());
        return NULL;
    }
    bc_exp_rod_result *r = NULL;
    if (bc_exp_rod_run(&def, NULL, &r) != BC_OK) {
        fprintf(stderr, "rod: %s\n", bc_last_error());
        bc_exp_rod_destroy(r);
        return NULL;
    }
    return r;
}

static void test_bar_under_its_weight(void)
{
    static const char *const kinds[] = {"default", "inextensible", "elastomer", "2.5N"};
    double stretch[4];
    for (int k = 0; k < 4; k++) {
        bc_exp_rod_result *r = hang_straight(kinds[k]);
        CHECK(r != NULL);
        if (!r)
            return;
        const bc_rod_setup *s = &r->setup;
        double B1 = s->bending_stiffness_out, L = s->length, w = s->weight_per_length;
        double EA = k == 0   ? 1e7 * B1 / (L * L)
                    : k == 1 ? 1e9 * B1 / (L * L)
                    : k == 2 ? 3 * r->input.shear_modulus * r->section.solid_area
                             : 2.5;
        const double *tip = r->run.point[r->run.count - 1].tip;
        double l = sqrt(tip[0] * tip[0] + tip[1] * tip[1] + tip[2] * tip[2]);
        stretch[k] = l / L - 1;
        printf("  %-12s EA = %.6g N: l/L - 1 = %.6e, w L / (2 EA) = %.6e\n", kinds[k], EA,
               stretch[k], w * L / (2 * EA));
        /* the discrete bar is exact for this load (the tension piecewise linear, lumped at the
         * nodes: its integral by the midpoint rule), to the Newton tolerance */
        CHECK_REL(stretch[k], w * L / (2 * EA), k == 1 ? 1e-6 : 1e-9);
        bc_exp_rod_destroy(r);
    }
    CHECK_REL(stretch[0] / stretch[1], 100, 1e-6);
    CHECK(stretch[2] > 1e-3); /* the elastomer's real stretch: 3.5e-3 */
}

static void test_refusals(void)
{
    bc_exp_rod_def def;
    bc_exp_rod_def_init(&def);
    CHECK_STATUS(bc_exp_rod_def_from_json("{\"stretch_stiffness\": \"soft\"}", &def),
                 BC_ERR_INVALID);
    CHECK_MESSAGE("elastomer");
    CHECK_STATUS(bc_exp_rod_def_from_json("{\"stretch_stiffness\": \"-3N\"}", &def),
                 BC_ERR_INVALID);
    CHECK_STATUS(bc_exp_rod_def_from_json("{\"stretch_stiffness\": \"3m\"}", &def),
                 BC_ERR_INVALID);
}

int main(void)
{
    if (bc_design_parse("{\"material\": \"VPS-16\", \"cast\": {\"radius\": \"1.6mm\"}}", "test",
                        &g_design) != BC_OK)
        return 1;
    RUN(test_bar_under_its_weight);
    RUN(test_refusals);
    return test_summary();
}
