/* bubblecast bend: the curvature of an actuator against pressure, from the scaling law,
 * the energy model and the cross-section FEM, side by side. */
#include "cli.h"
#include "commands.h"

#include "bubblecast/cast.h"
#include "bubblecast/inflate.h"
#include "bubblecast/io.h"
#include "bubblecast/plot.h"
#include "bubblecast/section.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bend_options.h"

static void usage(FILE *out)
{
    fprintf(out,
            "usage: bubblecast bend [design.json] [casting options] [section options]\n"
            "                       [--pressure P | --pressure P0:P1:N] [--model M]\n"
            "                       [--length L] [--format table|json|csv] [--out DIR]\n\n"
            "The curvature kappa(P) of a long actuator inflated by a pressure P, from the\n"
            "scaling law of the paper (Eq. 3), the energy model, and a finite-strain\n"
            "finite-element model of the cross-section.\n\n"
            "%s%s"
            "inflation options:\n"
            "  --pressure P        one pressure, or P0:P1:N for N pressures from P0 to P1\n"
            "                      (default 0 to the pressure where the scaling law gives\n"
            "                      kappa R = 1, 40 points)\n"
            "  --model M           scaling, energy, fem, or all (default scaling,energy;\n"
            "                      a comma-separated list is accepted)\n"
            "  --length L          actuator length for the bending coefficient (kappa/P at\n"
            "                      a 90 degree bend)\n"
            "  --prefactor C, --exponent A   the scaling law's (default 0.52, 3.72)\n\n"
            "output:\n"
            "  --format F          table (default), json, or csv\n"
            "  --out DIR           write bend.csv, kappa.svg/png, rescaled.svg/png, the\n"
            "                      deformed sections (fem), and run.json into DIR\n",
            bend_section_options_help, cli_cast_options_help);
}

typedef struct bend_options {
    bc_design design;
    bend_setup setup;
    double p0, p1;
    int np;
    bool pressure_given;
    unsigned models;
    double length;
    cli_format format;
    const char *out_dir;
} bend_options;

static int parse_option(int argc, char **argv, int *i, void *ctx)
{
    bend_options *o = ctx;
    const char *v;
    bool missing;
    int s = CLI_OK;
#define NEED(name)                                                                                 \
    if (missing)                                                                                   \
        return cli_error(CLI_BAD_INPUT, "%s needs a value", name);
    if (cli_option(argc, argv, i, "--pressure", &v, &missing)) {
        NEED("--pressure");
        if (cli_parse_ordered_range("--pressure", v, "pressure", "P", "Pa", CLI_PRESSURE_MAX,
                                    &o->p0, &o->p1, &o->np))
            return CLI_BAD_INPUT;
        o->pressure_given = true;
    } else if (cli_option(argc, argv, i, "--model", &v, &missing)) {
        NEED("--model");
        s = bend_parse_models(v, &o->models);
    } else if (cli_option(argc, argv, i, "--length", &v, &missing)) {
        NEED("--length");
        if (cli_parse_quantity("--length", v, "length", &o->length))
            return CLI_BAD_INPUT;
        if (!(o->length > 0 && o->length <= 100))
            return cli_error(CLI_BAD_INPUT, "--length %s: must be in (0, 100] m", v);
    } else if (cli_option(argc, argv, i, "--format", &v, &missing)) {
        NEED("--format");
        s = cli_parse_format(v, &o->format);
    } else if (cli_option(argc, argv, i, "--out", &v, &missing)) {
        NEED("--out");
        if (!v[0])
            return cli_error(CLI_BAD_INPUT, "--out needs a directory name");
        o->out_dir = v;
    } else {
        return cli_error(CLI_BAD_INPUT, "bend: unknown option '%s' (see bubblecast bend --help)",
                         argv[*i]);
    }
#undef NEED
    return s;
}

static int parse(int argc, char **argv, bend_options *o)
{
    int s = bend_parse(argc, argv, "bend", NULL, usage, &o->design, &o->setup, parse_option, o);
    return s ? s : bend_setup_check(&o->setup);
}

int bc_cmd_bend(int argc, char **argv)
{
    static bend_options o;
    memset(&o, 0, sizeof o);
    bend_setup_init(&o.setup);
    o.length = NAN;
    o.models = BC_BEND_SCALING | BC_BEND_ENERGY;
    int s = parse(argc, argv, &o);
    if (s < 0)
        return CLI_OK;
    if (s)
        return s;
    if (o.out_dir && (s = cli_out_dir_ready(o.out_dir)))
        return s;
    if ((s = bend_setup_load(&o.setup))) {
        bend_setup_free(&o.setup);
        return s;
    }
    bc_exp_bend_def def;
    bc_exp_bend_def_init(&def);
    def.design = &o.design;
    def.section = o.setup.sec;
    def.models = o.models;
    def.length = o.length;
    if (o.pressure_given) {
        def.pressure_points = o.np;
        def.pressure_from = o.p0;
        def.pressure_to = o.p1;
    }
    bc_exp_bend_result *res = NULL;
    int st = bc_exp_bend_run(&def, NULL, &res);
    bend_setup_free(&o.setup);
    if (!res)
        return cli_error(cli_exit_code(st), "%s", bc_last_error());
    bend_warn(&res->bend);
    s = st == BC_OK                  ? CLI_OK
        : st == BC_ERR_NO_CONVERGENCE ? CLI_FAILED /* each model said why */
                                      : cli_error(cli_exit_code(st), "%s", bc_last_error());
    if (s == CLI_OK && o.out_dir)
        s = bend_write(o.out_dir, argc, argv, &o.design, res);
    if (s == CLI_OK)
        bend_print(o.format, res);
    bc_exp_bend_destroy(res);
    return s;
}
