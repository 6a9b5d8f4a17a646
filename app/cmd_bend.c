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

#include "bend_models.h"

static void usage(FILE *out)
{
    fprintf(out,
            "usage: bubblecast bend [design.json] [casting options] [section options]\n"
            "                       [--pressure P | --pressure P0:P1:N] [--model M]\n"
            "                       [--length L] [--format table|json|csv] [--out DIR]\n\n"
            "The curvature kappa(P) of a long actuator inflated by a pressure P, from the\n"
            "scaling law of the paper (Eq. 3), the energy model, and a finite-strain\n"
            "finite-element model of the cross-section.\n\n"
            "section options (default: the section cast by the casting options):\n"
            "  --hf LEN            cast the membrane h_f: the waiting time is chosen by\n"
            "                      inverting Eq. 2 (with the memory of h_i)\n"
            "  --section uniform --thickness LEN\n"
            "                      a concentric annulus of wall thickness LEN\n"
            "  --profile FILE.csv  a measured profile: columns psi_rad or psi_deg, and h_m,\n"
            "                      h_mm or h_um (psi from the top, 0 to 180 deg); the radius\n"
            "                      is --radius\n\n%s"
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
            cli_cast_options_help);
}

typedef enum section_kind { SECTION_CAST, SECTION_UNIFORM, SECTION_PROFILE } section_kind;

typedef struct bend_options {
    bc_design design;
    section_kind section;
    double thickness;
    const char *profile_path;
    double h_f_target;
    double p0, p1;
    int np;
    bool pressure_given;
    unsigned models;
    double length;
    bc_scaling_law law;
    cli_format format;
    const char *out_dir;
} bend_options;

static const cli_column_unit k_psi_units[] = {{"psi_rad", 1.0},
                                              {"psi_deg", 3.141592653589793 / 180}};
static const cli_column_unit k_h_units[] = {{"h_m", 1.0}, {"h_mm", 1e-3}, {"h_um", 1e-6}};
static const cli_column k_psi = {"angle", k_psi_units, 2, CLI_NONNEGATIVE};
static const cli_column k_h = {"thickness", k_h_units, 3, CLI_POSITIVE};

static int parse_models(const char *v, unsigned *models)
{
    *models = 0;
    char buf[128];
    snprintf(buf, sizeof buf, "%s", v);
    for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
        if (strcmp(tok, "scaling") == 0)
            *models |= BEND_SCALING;
        else if (strcmp(tok, "energy") == 0)
            *models |= BEND_ENERGY;
        else if (strcmp(tok, "fem") == 0)
            *models |= BEND_FEM;
        else if (strcmp(tok, "all") == 0)
            *models |= BEND_SCALING | BEND_ENERGY | BEND_FEM;
        else
            return cli_error(CLI_BAD_INPUT,
                             "--model '%s': must be scaling, energy, fem or all (or a list)", tok);
    }
    if (!*models)
        return cli_error(CLI_BAD_INPUT, "--model: empty list");
    return CLI_OK;
}

/* "20kPa" or "0:30kPa:40". */
static int parse_pressure(const char *v, bend_options *o)
{
    char buf[128];
    snprintf(buf, sizeof buf, "%s", v);
    char *a = strtok(buf, ":"), *b = strtok(NULL, ":"), *c = strtok(NULL, ":");
    if (!a)
        return cli_error(CLI_BAD_INPUT, "--pressure needs a value");
    if (!b) {
        if (cli_parse_quantity("--pressure", a, "pressure", &o->p1))
            return CLI_BAD_INPUT;
        o->p0 = o->p1;
        o->np = 1;
    } else {
        double n;
        if (!c || strtok(NULL, ":"))
            return cli_error(CLI_BAD_INPUT, "--pressure '%s': expected P or P0:P1:N", v);
        if (cli_parse_quantity("--pressure", a, "pressure", &o->p0) ||
            cli_parse_quantity("--pressure", b, "pressure", &o->p1) ||
            cli_parse_quantity("--pressure", c, "", &n))
            return CLI_BAD_INPUT;
        if (n != floor(n) || n < 1 || n > 10000)
            return cli_error(CLI_BAD_INPUT,
                             "--pressure '%s': N = %g must be a whole number in [1, 10000]", v, n);
        o->np = (int)n;
    }
    if (o->p0 < 0 || o->p1 < o->p0)
        return cli_error(CLI_BAD_INPUT, "--pressure '%s': need 0 <= P0 <= P1 (got %g Pa, %g Pa)", v,
                         o->p0, o->p1);
    o->pressure_given = true;
    return CLI_OK;
}

static int parse(int argc, char **argv, bend_options *o)
{
    const char *design_path = NULL;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return -1;
        }
        if (argv[i][0] != '-' && !(i > 1 && argv[i - 1][0] == '-' && !strchr(argv[i - 1], '='))) {
            if (design_path)
                return cli_error(CLI_BAD_INPUT, "bend: two design files ('%s', '%s')", design_path,
                                 argv[i]);
            design_path = argv[i];
        }
    }
    int s = cli_load_design(design_path, &o->design);
    if (s)
        return s;
    for (int i = 1; i < argc; i++) {
        const char *v;
        bool missing, taken;
        if (argv[i] == design_path)
            continue;
        if ((s = cli_cast_option(argc, argv, &i, &o->design.cast, &taken)))
            return s;
        if (taken)
            continue;
#define NEED(name)                                                                                 \
    if (missing)                                                                                   \
        return cli_error(CLI_BAD_INPUT, "%s needs a value", name);
        if (cli_option(argc, argv, &i, "--hf", &v, &missing)) {
            NEED("--hf");
            if (cli_parse_quantity("--hf", v, "length", &o->h_f_target))
                return CLI_BAD_INPUT;
        } else if (cli_option(argc, argv, &i, "--section", &v, &missing)) {
            NEED("--section");
            if (strcmp(v, "uniform") == 0)
                o->section = SECTION_UNIFORM;
            else if (strcmp(v, "cast") == 0)
                o->section = SECTION_CAST;
            else
                return cli_error(CLI_BAD_INPUT, "--section '%s': must be cast or uniform", v);
        } else if (cli_option(argc, argv, &i, "--thickness", &v, &missing)) {
            NEED("--thickness");
            if (cli_parse_quantity("--thickness", v, "length", &o->thickness))
                return CLI_BAD_INPUT;
        } else if (cli_option(argc, argv, &i, "--profile", &v, &missing)) {
            NEED("--profile");
            o->profile_path = v;
            o->section = SECTION_PROFILE;
        } else if (cli_option(argc, argv, &i, "--pressure", &v, &missing)) {
            NEED("--pressure");
            if ((s = parse_pressure(v, o)))
                return s;
        } else if (cli_option(argc, argv, &i, "--model", &v, &missing)) {
            NEED("--model");
            if ((s = parse_models(v, &o->models)))
                return s;
        } else if (cli_option(argc, argv, &i, "--length", &v, &missing)) {
            NEED("--length");
            if (cli_parse_quantity("--length", v, "length", &o->length))
                return CLI_BAD_INPUT;
            if (!(o->length > 0))
                return cli_error(CLI_BAD_INPUT, "--length %s: must be > 0", v);
        } else if (cli_option(argc, argv, &i, "--prefactor", &v, &missing)) {
            NEED("--prefactor");
            if (cli_parse_quantity("--prefactor", v, "", &o->law.prefactor))
                return CLI_BAD_INPUT;
        } else if (cli_option(argc, argv, &i, "--exponent", &v, &missing)) {
            NEED("--exponent");
            if (cli_parse_quantity("--exponent", v, "", &o->law.exponent))
                return CLI_BAD_INPUT;
        } else if (cli_option(argc, argv, &i, "--format", &v, &missing)) {
            NEED("--format");
            if ((s = cli_parse_format(v, &o->format)))
                return s;
        } else if (cli_option(argc, argv, &i, "--out", &v, &missing)) {
            NEED("--out");
            if (!v[0])
                return cli_error(CLI_BAD_INPUT, "--out needs a directory name");
            o->out_dir = v;
        } else {
            return cli_error(CLI_BAD_INPUT,
                             "bend: unknown option '%s' (see bubblecast bend --help)", argv[i]);
        }
#undef NEED
    }
    if (o->section == SECTION_UNIFORM && !(o->thickness > 0))
        return cli_error(CLI_BAD_INPUT, "--section uniform needs --thickness LEN (> 0)");
    if (o->section != SECTION_UNIFORM && !isnan(o->thickness))
        return cli_error(CLI_BAD_INPUT, "--thickness goes with --section uniform");
    if (o->section != SECTION_CAST && !isnan(o->h_f_target))
        return cli_error(CLI_BAD_INPUT, "--hf casts a section: it does not go with --section "
                                        "uniform or --profile");
    return CLI_OK;
}

/* The cast whose apex is h_f: the waiting time inverts Eq. 2 with the memory of h_i. When
 * the bubble is blown at tau_w its viscosity, hence h_i, depends on tau_w: a fixed point,
 * which converges in a few steps because h_f depends on h_i only through a small term. */
static int cast_for_membrane(bc_cast_def *d, double h_f, bc_cast_result *r)
{
    for (int it = 0; it < 50; it++) {
        if (bc_cast_run(d, r))
            return cli_error(CLI_BAD_INPUT, "%s", bc_last_error());
        double wait = 0;
        if (bc_cast_wait_for_thickness(&d->material, d->radius, d->gravity, h_f, r->h_i, &wait))
            return cli_error(CLI_BAD_INPUT, "--hf: %s", bc_last_error());
        if (fabs(wait - d->wait_time) <= 1e-9 * d->material.cure_time) {
            d->wait_time = wait;
            return bc_cast_run(d, r) ? cli_error(CLI_FAILED, "%s", bc_last_error()) : CLI_OK;
        }
        d->wait_time = wait;
    }
    return cli_error(CLI_FAILED, "--hf: the waiting time did not settle in 50 steps");
}

static int build_section(bend_options *o, bend_input *in)
{
    bc_cast_def *d = &o->design.cast;
    in->shear_modulus = d->material.shear_modulus;
    in->radius = d->radius;
    in->has_cast = false;
    static bc_cast_result cast;
    if (o->section == SECTION_CAST) {
        int s = !isnan(o->h_f_target)
                    ? cast_for_membrane(d, o->h_f_target, &cast)
                    : (bc_cast_run(d, &cast) ? cli_error(CLI_BAD_INPUT, "%s", bc_last_error())
                                             : CLI_OK);
        if (s)
            return s;
        if (bc_cast_profile(&cast, 1025, &in->profile))
            return cli_error(CLI_FAILED, "%s", bc_last_error());
        in->cast = &cast;
        in->has_cast = true;
        in->flags |= cast.flags;
    } else if (o->section == SECTION_UNIFORM) {
        if (bc_profile_uniform(d->radius, o->thickness, 2, &in->profile))
            return cli_error(CLI_BAD_INPUT, "--thickness: %s", bc_last_error());
    } else {
        cli_table t;
        int s = cli_read_table(o->profile_path, &k_psi, &k_h, &t);
        if (s)
            return s;
        if (t.count > BC_SECTION_PROFILE_MAX) {
            cli_table_free(&t);
            return cli_error(CLI_BAD_INPUT, "%s: %d rows, at most %d", o->profile_path, t.count,
                             BC_SECTION_PROFILE_MAX);
        }
        s = bc_profile_from_samples(d->radius, t.x, t.y, t.count, &in->profile);
        cli_table_free(&t);
        if (s)
            return cli_error(CLI_BAD_INPUT, "%s: %s", o->profile_path, bc_last_error());
    }
    in->h_f = in->profile.h[0];
    return CLI_OK;
}

int bc_cmd_bend(int argc, char **argv)
{
    static bend_options o;
    memset(&o, 0, sizeof o);
    o.thickness = NAN;
    o.h_f_target = NAN;
    o.length = NAN;
    o.models = BEND_SCALING | BEND_ENERGY;
    o.law = bc_scaling_law_default();
    int s = parse(argc, argv, &o);
    if (s < 0)
        return CLI_OK;
    if (s)
        return s;
    static bend_input in;
    memset(&in, 0, sizeof in);
    if ((s = build_section(&o, &in)))
        return s;
    in.law = o.law;
    if (!o.pressure_given) {
        double p1;
        if (bc_scaling_pressure(&o.law, 1.0 / in.radius, in.radius, in.shear_modulus, in.h_f, &p1,
                                NULL))
            return cli_error(CLI_BAD_INPUT, "%s", bc_last_error());
        o.p0 = 0;
        o.p1 = p1;
        o.np = 40;
    }
    in.np = o.np;
    in.pressure = calloc((size_t)o.np, sizeof(double));
    for (int i = 0; i < o.np; i++)
        in.pressure[i] = o.np == 1 ? o.p1 : o.p0 + (o.p1 - o.p0) * i / (o.np - 1);
    in.length = o.length;
    static bend_result res;
    s = bend_run(&in, o.models, &res);
    if (s == CLI_OK && o.out_dir)
        s = bend_write(o.out_dir, argc, argv, &o.design, &in, &res);
    if (s == CLI_OK)
        bend_print(o.format, &in, &res);
    bend_free(&res);
    free(in.pressure);
    return s;
}
