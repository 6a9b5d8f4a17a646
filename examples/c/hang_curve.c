/* A hanging muscle's contraction curve (Jones et al. 2021, Fig. 4d) from C, through the
 * library's rod experiment: the definition with its defaults, the fields set, the run with
 * an observer that counts the equilibria, the result's arrays, the library's JSON, destroy.
 * Prints "P_kPa contraction stable" a line per equilibrium, then the equilibria told. */
#include <bubblecast/bubblecast.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int count(const bc_event *e, void *user)
{
    (void)e;
    ++*(int *)user;
    return 0; /* nonzero would stop the sweep here, BC_CANCELLED, with what it has */
}

int main(void)
{
    bc_design design;
    bc_design_init(&design);
    int s = bc_design_parse("{\"material\": \"VPS-16\", \"cast\": {\"radius\": \"1.6mm\"}}",
                            "design", &design);
    if (s != BC_OK) {
        fprintf(stderr, "design: %s\n", bc_last_error());
        return 1;
    }
    bc_exp_rod_def def;
    bc_exp_rod_def_init(&def);
    def.design = &design;
    def.scenario = BC_SCENARIO_HANG;
    /* SI fields; quantities with units read as the command line reads "--hf 170um" */
    if (bc_io_parse_quantity("170um", "length", &def.section.h_f_target) != BC_OK ||
        bc_io_parse_quantity("320mm", "length", &def.length) != BC_OK ||
        bc_io_parse_quantity("30kPa", "pressure", &def.pressure_to) != BC_OK) {
        fprintf(stderr, "%s\n", bc_last_error());
        return 1;
    }
    def.pressure_points = 31;
    def.pressure_from = 0;
    int told = 0;
    bc_observer obs = {count, &told};
    bc_exp_rod_result *r = NULL;
    s = bc_exp_rod_run(&def, &obs, &r);
    if (!r) {
        fprintf(stderr, "rod: %s\n", bc_last_error());
        return 1;
    }
    if (s != BC_OK)
        fprintf(stderr, "rod: stopped: %s\n", r->run.message);
    const bc_scenario_run *run = &r->run;
    for (int i = 0; i < run->count; i++) {
        const bc_rod_point *p = &run->point[i];
        /* the contraction l / L: the clamp-to-tip distance over the length */
        double l = sqrt(p->tip[0] * p->tip[0] + p->tip[1] * p->tip[1] + p->tip[2] * p->tip[2]);
        printf("%.6f %.9f %d\n", run->point_pressure[i] / 1e3, l / r->def.length, p->stable);
    }
    char *json = bc_exp_rod_json(r);
    printf("equilibria told: %d; JSON: %zu bytes\n", told, json ? strlen(json) : 0);
    bc_io_free(json);
    bc_exp_rod_destroy(r);
    return s == BC_OK ? 0 : 1;
}
