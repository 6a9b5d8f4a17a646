/* bubblecast materials: the built-in elastomers, as a table or JSON. */
#include "cli.h"
#include "commands.h"

#include "bubblecast/io.h"
#include "bubblecast/material.h"

#include <stdlib.h>
#include <string.h>

static void usage(FILE *out)
{
    fprintf(out, "usage: bubblecast materials [--format table|json|csv]\n\n"
                 "Lists the built-in elastomers with their shear modulus G, density rho,\n"
                 "surface tension gamma and rheology mu(t) = mu0 (1 - t/tau_c)^(-n).\n"
                 "Values marked * are placeholders, not measurements: results computed from\n"
                 "them carry the flag placeholder_material. Override them in a design file.\n");
}

static const char *mark(const bc_material *m, unsigned bit)
{
    return (m->placeholder & bit) ? "*" : " ";
}

int bc_cmd_materials(int argc, char **argv)
{
    cli_format format = CLI_TABLE;
    for (int i = 1; i < argc; i++) {
        const char *v;
        bool missing;
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return CLI_OK;
        } else if (cli_option(argc, argv, &i, "--format", &v, &missing)) {
            if (missing)
                return cli_error(CLI_BAD_INPUT, "--format needs a value (table, json)");
            int s = cli_parse_format(v, &format);
            if (s)
                return s;
        } else {
            return cli_error(CLI_BAD_INPUT, "materials: unknown option '%s' (see --help)", argv[i]);
        }
    }
    int n = bc_material_builtin_count();
    if (format == CLI_JSON) {
        char *text = bc_materials_json();
        if (!text)
            return cli_error(CLI_FAILED, "%s", bc_last_error());
        printf("%s\n", text);
        bc_io_free(text);
        return CLI_OK;
    }
    if (format == CLI_CSV) {
        printf("name,shear_modulus_Pa,density_kg_per_m3,surface_tension_N_per_m,mu0_Pa_s,"
               "cure_time_s,exponent,placeholders\n");
        for (int i = 0; i < n; i++) {
            const bc_material *m = bc_material_builtin(i);
            static const char *const keys[] = {"shear_modulus", "density",   "surface_tension",
                                               "mu0",           "cure_time", "exponent"};
            char ph[128] = "";
            for (int k = 0; k < 6; k++)
                if (m->placeholder & (1u << k)) {
                    if (ph[0])
                        strcat(ph, ";");
                    strcat(ph, keys[k]);
                }
            printf("%s,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%s\n", m->name, m->shear_modulus,
                   m->density, m->surface_tension, m->mu0, m->cure_time, m->exponent, ph);
        }
        return CLI_OK;
    }
    printf("%-8s %10s %12s %12s %10s %10s %6s\n", "name", "G [kPa]", "rho [kg/m3]", "gamma [N/m]",
           "mu0 [Pa s]", "tau_c [s]", "n");
    for (int i = 0; i < n; i++) {
        const bc_material *m = bc_material_builtin(i);
        printf("%-8s %9.1f%s %11.0f%s %11.3f%s %9.2f%s %9.0f%s %5.2f%s\n", m->name,
               m->shear_modulus / 1e3, mark(m, BC_MAT_SHEAR_MODULUS), m->density,
               mark(m, BC_MAT_DENSITY), m->surface_tension, mark(m, BC_MAT_SURFACE_TENSION), m->mu0,
               mark(m, BC_MAT_MU0), m->cure_time, mark(m, BC_MAT_CURE_TIME), m->exponent,
               mark(m, BC_MAT_EXPONENT));
    }
    printf("\n* placeholder, not a measurement (the paper's Table S1 is not public).\n");
    for (int i = 0; i < n; i++) {
        const bc_material *m = bc_material_builtin(i);
        printf("%s: %s\n", m->name, bc_material_source(m->name));
    }
    return CLI_OK;
}
