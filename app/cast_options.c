/* The casting options shared by every command that casts an actuator. */
#include "cli.h"

#include "bubblecast/cast.h"
#include "bubblecast/io.h"
#include "bubblecast/options.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

const char *const cli_cast_options_help =
    "casting options (override the design file; values take unit suffixes):\n"
    "  --material NAME     built-in elastomer: VPS-08, VPS-16, VPS-32 (default VPS-32)\n"
    "  --radius LEN        tube radius R, e.g. 2.4mm (default 2.4mm)\n"
    "  --ca X              capillary number of the bubble (default 3)\n"
    "  --speed VEL         bubble speed instead, e.g. 5mm/s\n"
    "  --flow-rate Q       syringe flow rate instead, e.g. 2mL/min\n"
    "  --film LEN          target deposited film h_i instead, e.g. 0.7mm\n"
    "  --inject-at TIME    bubble injection time from mixing (default: at --wait;\n"
    "                      earlier means the mold is flipped at --wait)\n"
    "  --wait TIME         tau_w: start of the final drainage from mixing, e.g. 5min\n"
    "  --beta X            Eq. 1 saturation coefficient (default 2.65)\n"
    "  --points N          samples of the profile h(psi) over [0, pi] (default 181)\n";

typedef struct quantity_option {
    const char *name;
    const char *dimension;
    size_t offset;
    int drive; /* -1: not a drive */
} quantity_option;

static const quantity_option k_options[] = {
    {"--radius", "length", offsetof(bc_cast_def, radius), -1},
    {"--ca", "", offsetof(bc_cast_def, ca), BC_DRIVE_CA},
    {"--speed", "speed", offsetof(bc_cast_def, speed), BC_DRIVE_SPEED},
    {"--flow-rate", "flow_rate", offsetof(bc_cast_def, flow_rate), BC_DRIVE_FLOW_RATE},
    {"--film", "length", offsetof(bc_cast_def, film), BC_DRIVE_FILM},
    {"--inject-at", "time", offsetof(bc_cast_def, inject_time), -1},
    {"--wait", "time", offsetof(bc_cast_def, wait_time), -1},
    {"--beta", "", offsetof(bc_cast_def, beta), -1},
};

/* The drive option already given on this command line (the tool parses one). */
static const char *g_drive_option;

int cli_cast_option(int argc, char **argv, int *i, bc_cast_def *def, bool *taken)
{
    const char *v;
    bool missing;
    *taken = false;
    if (cli_option(argc, argv, i, "--material", &v, &missing)) {
        *taken = true;
        if (missing)
            return cli_error(CLI_BAD_INPUT, "--material needs a name (VPS-08, VPS-16, VPS-32)");
        if (bc_material_find(v, &def->material))
            return cli_error(CLI_BAD_INPUT, "--material: %s", bc_last_error());
        return CLI_OK;
    }
    if (cli_option(argc, argv, i, "--points", &v, &missing)) {
        *taken = true;
        char *end = NULL;
        long n = missing ? 0 : strtol(v, &end, 10);
        if (missing || end == v || *end != '\0' || n < 2 || n > BC_PROFILE_MAX_POINTS)
            return cli_error(CLI_BAD_INPUT, "--points '%s': must be a whole number in [2, %d]",
                             missing ? "" : v, BC_PROFILE_MAX_POINTS);
        def->profile_points = (int)n;
        return CLI_OK;
    }
    for (size_t k = 0; k < sizeof k_options / sizeof k_options[0]; k++) {
        const quantity_option *o = &k_options[k];
        if (!cli_option(argc, argv, i, o->name, &v, &missing))
            continue;
        *taken = true;
        if (missing)
            return cli_error(CLI_BAD_INPUT, "%s needs a value%s%s", o->name,
                             o->dimension[0] ? " in " : "", bc_io_units(o->dimension));
        double x;
        if (cli_parse_quantity(o->name, v, o->dimension, &x))
            return CLI_BAD_INPUT;
        memcpy((char *)def + o->offset, &x, sizeof x);
        if (o->drive >= 0) {
            if (g_drive_option && strcmp(g_drive_option, o->name) != 0)
                return cli_error(CLI_BAD_INPUT,
                                 "%s and %s: give one of --ca, --speed, --flow-rate and --film",
                                 g_drive_option, o->name);
            g_drive_option = o->name;
            def->drive = o->drive;
        }
        return CLI_OK;
    }
    return CLI_OK;
}

int cli_law_option(int argc, char **argv, int *i, bc_design *design, bool *taken)
{
    const char *v;
    bool missing;
    bool pre = cli_option(argc, argv, i, "--prefactor", &v, &missing);
    *taken = pre || cli_option(argc, argv, i, "--exponent", &v, &missing);
    if (!*taken)
        return CLI_OK;
    const char *name = pre ? "--prefactor" : "--exponent";
    if (missing)
        return cli_error(CLI_BAD_INPUT, "%s needs a value (the scaling law's %s)", name,
                         pre ? "C, e.g. 0.52" : "alpha, e.g. 3.72");
    double x;
    if (bc_option_bounded(name, v, "", "", pre ? 0 : 1, true, pre ? 1e3 : 20, &x))
        return cli_error(CLI_BAD_INPUT, "%s", bc_last_error());
    if (!design->inflation.has_law)
        design->inflation.law = bc_design_law(design);
    if (pre)
        design->inflation.law.prefactor = x;
    else
        design->inflation.law.exponent = x;
    design->inflation.has_law = 1;
    design->has_inflation = 1;
    return CLI_OK;
}

int cli_load_design(const char *path, bc_design *design)
{
    bc_design_init(design);
    if (!path)
        return CLI_OK;
    /* "--radius 2.4 mm" leaves "mm" where a design file would stand. */
    static const char *const dims[] = {"length", "time", "speed", "flow_rate", "pressure"};
    for (size_t k = 0; k < sizeof dims / sizeof dims[0]; k++) {
        double v;
        char probe[64];
        snprintf(probe, sizeof probe, "1%s", path);
        if (!strchr(path, '.') && !strchr(path, '/') &&
            bc_io_parse_quantity(probe, dims[k], &v) == BC_OK)
            return cli_error(CLI_BAD_INPUT,
                             "'%s' looks like a unit, not a design file: write the number and "
                             "its unit together, e.g. --radius 2.4%s",
                             path, path);
    }
    int s = bc_design_load(path, design);
    if (s == BC_ERR_NOMEM)
        return cli_error(CLI_FAILED, "%s: out of memory", path);
    if (s)
        return cli_error(cli_exit_code(s), "%s", bc_last_error());
    return CLI_OK;
}
