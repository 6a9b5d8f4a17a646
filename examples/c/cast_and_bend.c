/* cast_and_bend: the library from a program of one's own, through the installed public
 * headers only.
 *
 * Casts the default design (the paper's reference actuator: VPS-32 in a tube of radius
 * R = 2.4 mm, Ca = 3, drainage from tau_w = 300 s), prints the membrane h_f it leaves at the
 * apex (Eq. 2 with the memory of the deposited film), then the curvature the paper's scaling
 * law gives that actuator at a few pressures (Eq. 3):
 *     kappa R^2 / h_f = C (P R / (G h_f))^alpha,   C = 0.52, alpha = 3.72
 * (Jones, Jambon-Puillet, Marthelot & Brun, Nature 599, 229, 2021), flagging the pressures
 * where kappa R leaves the range the law was fitted on (1e-2..1).
 *
 * Exit status: 0, or 1 with the library's message if a call fails. */
#include <bubblecast/bubblecast.h>

#include <stdio.h>
#include <stdlib.h>

int main(void)
{
    /* both are large (a design about 240 kB): on the heap, never on the stack */
    bc_design *design = malloc(sizeof *design);
    bc_cast_result *cast = malloc(sizeof *cast);
    if (!design || !cast) {
        fprintf(stderr, "cast_and_bend: out of memory\n");
        free(design);
        free(cast);
        return 1;
    }
    int rc = 1;
    bc_design_init(design);
    const bc_cast_def *def = &design->cast;
    if (bc_cast_run(def, cast) != BC_OK) {
        fprintf(stderr, "cast_and_bend: cast: %s\n", bc_last_error());
        goto done;
    }
    const double G = def->material.shear_modulus;
    printf("bubblecast %s: the default design, %s, R = %.6g mm\n", BC_VERSION_STRING,
           def->material.name, cast->radius * 1e3);
    printf("radius_m %.17g\n", cast->radius);
    printf("shear_modulus_Pa %.17g\n", G);
    printf("h_f_m %.17g\n", cast->h_f);

    bc_scaling_law law = bc_scaling_law_default();
    static const double pressures[] = {20e3, 30e3, 40e3, 50e3, 60e3}; /* [Pa] */
    printf("pressure_Pa,kappa_1_per_m,kappa_R,outside_fit\n");
    for (size_t i = 0; i < sizeof pressures / sizeof pressures[0]; i++) {
        double kappa = 0;
        unsigned flags = 0;
        if (bc_scaling_curvature(&law, pressures[i], cast->radius, G, cast->h_f, &kappa, &flags) !=
            BC_OK) {
            fprintf(stderr, "cast_and_bend: scaling law at %g Pa: %s\n", pressures[i],
                    bc_last_error());
            goto done;
        }
        printf("%.17g,%.17g,%.6g,%d\n", pressures[i], kappa, kappa * cast->radius,
               (flags & BC_FLAG_OUTSIDE_FIT) != 0);
    }
    rc = 0;
done:
    free(cast);
    free(design);
    return rc;
}
