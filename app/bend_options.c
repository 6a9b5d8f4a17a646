/* The section and inflation options shared by bend and rod. */
#include "bend_options.h"

#include "bubblecast/io.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

const char *const bend_section_options_help =
    "section options (default: the section cast by the casting options):\n"
    "  --hf LEN            cast the membrane h_f: the waiting time is chosen by\n"
    "                      inverting Eq. 2 (with the memory of h_i)\n"
    "  --section uniform --thickness LEN\n"
    "                      a concentric annulus of wall thickness LEN\n"
    "  --profile FILE.csv  a measured profile: columns psi_rad or psi_deg, and h_m,\n"
    "                      h_mm or h_um (psi from the top, 0 to 180 deg); the radius\n"
    "                      is --radius\n\n";


void bend_setup_init(bend_setup *s)
{
    memset(s, 0, sizeof *s);
    s->section = SECTION_CAST;
    s->thickness = NAN;
    s->h_f_target = NAN;
    s->law = bc_scaling_law_default();
}

int bend_parse_models(const char *v, unsigned *models)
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

int bend_setup_option(int argc, char **argv, int *i, bend_setup *s, bool *taken)
{
    const char *v;
    bool missing;
    *taken = true;
#define NEED(name)                                                                                 \
    if (missing)                                                                                   \
        return cli_error(CLI_BAD_INPUT, "%s needs a value", name);
    if (cli_option(argc, argv, i, "--hf", &v, &missing)) {
        NEED("--hf");
        if (cli_parse_quantity("--hf", v, "length", &s->h_f_target))
            return CLI_BAD_INPUT;
    } else if (cli_option(argc, argv, i, "--section", &v, &missing)) {
        NEED("--section");
        if (strcmp(v, "uniform") == 0)
            s->section = SECTION_UNIFORM;
        else if (strcmp(v, "cast") == 0)
            s->section = SECTION_CAST;
        else
            return cli_error(CLI_BAD_INPUT, "--section '%s': must be cast or uniform", v);
    } else if (cli_option(argc, argv, i, "--thickness", &v, &missing)) {
        NEED("--thickness");
        if (cli_parse_quantity("--thickness", v, "length", &s->thickness))
            return CLI_BAD_INPUT;
    } else if (cli_option(argc, argv, i, "--profile", &v, &missing)) {
        NEED("--profile");
        s->profile_path = v;
        s->section = SECTION_PROFILE;
    } else if (cli_option(argc, argv, i, "--prefactor", &v, &missing)) {
        NEED("--prefactor");
        if (cli_parse_quantity("--prefactor", v, "", &s->law.prefactor))
            return CLI_BAD_INPUT;
    } else if (cli_option(argc, argv, i, "--exponent", &v, &missing)) {
        NEED("--exponent");
        if (cli_parse_quantity("--exponent", v, "", &s->law.exponent))
            return CLI_BAD_INPUT;
    } else {
        *taken = false;
    }
#undef NEED
    return CLI_OK;
}

int bend_parse(int argc, char **argv, const char *command, const char *const *flags,
               void (*usage)(FILE *), bc_design *design, bend_setup *setup, bend_option_fn option,
               void *ctx)
{
    if (cli_help_asked(argc, argv)) {
        usage(stdout);
        return -1;
    }
    const char *path = NULL;
    int s = cli_find_design(argc, argv, command, flags, &path);
    if (s || (s = cli_load_design(path, design)))
        return s;
    for (int i = 1; i < argc; i++) {
        bool taken;
        if (argv[i] == path)
            continue;
        if ((s = cli_cast_option(argc, argv, &i, &design->cast, &taken)))
            return s;
        if (!taken && (s = bend_setup_option(argc, argv, &i, setup, &taken)))
            return s;
        if (!taken && (s = option(argc, argv, &i, ctx)))
            return s;
    }
    return CLI_OK;
}

int bend_setup_check(const bend_setup *s)
{
    if (s->section == SECTION_UNIFORM && !(s->thickness > 0))
        return cli_error(CLI_BAD_INPUT, "--section uniform needs --thickness LEN (> 0)");
    if (s->section != SECTION_UNIFORM && !isnan(s->thickness))
        return cli_error(CLI_BAD_INPUT, "--thickness goes with --section uniform");
    if (s->section != SECTION_CAST && !isnan(s->h_f_target))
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

int bend_setup_build(const bend_setup *o, bc_cast_def *d, bend_input *in)
{
    in->shear_modulus = d->material.shear_modulus;
    in->radius = d->radius;
    in->law = o->law;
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
        int s = cli_read_table("--profile", o->profile_path, &cli_profile_psi, &cli_profile_h, &t);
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

#define OUTLINE_FILM_POINTS 400
#define OUTLINE_CAPACITY                                                                           \
    (2 * OUTLINE_FILM_POINTS + 2 * BC_BATH_MAX_POINTS + 2 * BC_SECTION_PROFILE_MAX)

int bend_cast_section(const bc_cast_def *d, double *h_f, bc_section *out)
{
    static bc_cast_result cast;
    static bc_profile prof;
    int s;
    if ((s = bc_cast_run(d, &cast)) || (s = bc_cast_profile(&cast, 1025, &prof)) ||
        (s = bc_section_from_cast(&cast, OUTLINE_FILM_POINTS, out)))
        return s;
    *h_f = prof.h[0];
    return BC_OK;
}

int bend_setup_section(const bend_setup *o, const bend_input *in, bc_section *out)
{
    if (o->section == SECTION_UNIFORM) {
        if (bc_section_annulus(in->radius, o->thickness, out))
            return cli_error(CLI_BAD_INPUT, "--thickness: %s", bc_last_error());
        return CLI_OK;
    }
    static double x[OUTLINE_CAPACITY], y[OUTLINE_CAPACITY];
    int n = 0, s;
    if (o->section == SECTION_CAST)
        s = bc_section_from_cast(in->cast, OUTLINE_FILM_POINTS, out);
    else if (!(s = bc_section_outline_from_profile(in->radius, in->profile.psi, in->profile.h,
                                                   in->profile.n, x, y, OUTLINE_CAPACITY, &n)))
        s = bc_section_from_outline(in->radius, x, y, n, out);
    if (s)
        return cli_error(o->section == SECTION_CAST ? CLI_FAILED : CLI_BAD_INPUT, "section: %s",
                         bc_last_error());
    return CLI_OK;
}
