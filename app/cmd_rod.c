/* bubblecast rod: the paper's rod experiments (free bend, blocking force, hanging muscle,
 * force-elongation, lifting a mass) on a Kirchhoff rod whose natural curvature comes from
 * the cast section and an inflation model. The physics is in the library (rod.h); the
 * scenarios' set-up in rod_scenarios.c, the outputs in rod_output.c. */
#include "cli.h"
#include "commands.h"
#include "rod_network.h"
#include "rod_scenarios.h"

#include "bubblecast/io.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char k_motion_help[] =
    "motion (backward Euler, adaptive steps; docs/models/rod.md section 12b):\n"
    "  --motion T          the rod's motion for a time T from rest at P(0), kappa_n\n"
    "                      following the pressure program; --pressure P0:P1:N gives\n"
    "                      its ends and N frames (P: 0 to P); prints and writes\n"
    "                      motion.csv/json, tip_motion, the frames' shapes and VTK\n"
    "                      centerlines in time\n"
    "  --program K         ramp (P0 to P1 over T, default), step (P1 from t = 0+),\n"
    "                      sine (P0 + (P1 - P0)(1 - cos(2 pi t / period))/2), or a\n"
    "                      CSV file: time_s or time_min, pressure_Pa or pressure_kPa\n"
    "  --period T          of the sine (default the duration)\n"
    "  --viscosity ETA     of the surrounding liquid: slender-body drag (default 0);\n"
    "                      its density (--liquid-density) adds its mass\n"
    "  --surface-at T      the surface (surface.stl, .obj) of the frame nearest to\n"
    "                      time T (default the last)\n"
    "  --progress M        the sweep's equilibria or the motion's frames on stderr:\n"
    "                      auto (a bar on a terminal, else a line a tenth), json (an\n"
    "                      object a step) or none\n";

static void usage(FILE *out)
{
    fprintf(out,
            "usage: bubblecast rod --scenario free|block|hang|pull|lift [design.json]\n"
            "                      [casting options] [section options] [--length LEN]\n"
            "                      [--pressure P0:P1:N | P] [--nodes N] [--model M]\n"
            "                      [--format table|json|csv] [--out DIR]\n\n"
            "The actuator as an elastic rod whose natural curvature kappa_n(P) grows with the\n"
            "pressure (paper, Figs. 3c-d and 4): B = 3 G I of the cast section, the weight\n"
            "of the solid (less the buoyancy of a liquid), kappa_n from an inflation model.\n"
            "Equilibria are followed in kappa_n by pseudo-arclength continuation from the\n"
            "straight rod, through folds; each point's stability is reported.\n\n"
            "scenarios:\n"
            "  free    clamped horizontally, bending up; no gravity unless --gravity\n"
            "          (the paper's floating test): tip position and angle; with a\n"
            "          design's \"mold\", clamped at its start, curved as cast\n"
            "  block   clamped horizontally, its tip held at its rest height by a plate\n"
            "          (Fig. 3c): force, beside the linear beam's 3 B kappa_n / (2 L)\n"
            "  hang    clamped at the top, hanging under its weight, with self-contact\n"
            "          (Fig. 4a, d, e): contraction l/L against P and P R / (G h_f)\n"
            "  pull    hanging at one pressure, its end pulled down (Fig. 4f): force\n"
            "          against elongation\n"
            "  lift    hanging with a mass at its end (Fig. 4b): lift height\n\n"
            "%s%s"
            "\nrod options:\n"
            "  --length LEN        length L (default 100mm; a mold sets it)\n"
            "  --pressure P        one pressure, or P0:P1:N for N pressures from P0 to P1\n"
            "                      (default 0 to where the scaling law gives kappa_n L =\n"
            "                      2 pi (free), 3.65 (block), 30 (hang, lift), at most\n"
            "                      kappa_n R = 1 (0.2 hanging); 41 points; pull: one\n"
            "                      pressure, kappa_n L = 10)\n"
            "  --model M           kappa_n(P) from scaling (default), energy or fem\n"
            "  --prefactor C, --exponent A   the scaling law's (default 0.52, 3.72)\n"
            "  --nodes N           N segments (default 100)\n"
            "  --mode M            trace (default for free, block): the equilibrium branch\n"
            "                      through its folds, stable and unstable parts; sweep\n"
            "                      (default for hang, pull, lift): quasi-static loading,\n"
            "                      jumping at a fold to the stable state an experiment\n"
            "                      reaches; hysteresis: a sweep up the values and back down\n"
            "  --bending-stiffness B   B [N m^2] instead of 3 G I of the section\n"
            "  --weight-per-length W   net weight per length [N/m] instead of the section's\n"
            "  --liquid-density RHO    density of a surrounding liquid (buoyancy; default 0)\n"
            "  --natural-curvature K   kappa_n [1/m] given, or K0:K1:N swept, instead of P\n"
            "  --planar            keep the rod in its bending plane (default: 3D)\n"
            "  --bend-angle A      the bend's direction, turned about the axis from the\n"
            "                      membrane's (default 0; 0.01 rad for hang, pull and lift\n"
            "                      in 3D: the imperfection that lets the rod coil out of\n"
            "                      the plane where the planar branch turns unstable)\n"
            "  --gravity           free, block: the rod's weight acts (along -y)\n"
            "  --mass M            lift: the mass at the end, e.g. 2g (required)\n"
            "  --elongation D0:D1:N  pull: the end's displacement (default 0 to 90%% of\n"
            "                      L - l, 21 points)\n\n"
            "output:\n"
            "  --format F          table (default), json, or csv. The points are those of\n"
            "                      the branch in the order met: a value crossed on several\n"
            "                      passes (an S-shaped branch) appears once per pass; JSON\n"
            "                      gives the folds apart (\"folds\"), CSV and the table as\n"
            "                      rows marked fold. In 3D the tip angle is unsigned (at\n"
            "                      most 180 deg); --planar gives the signed total turn\n"
            "  --out DIR           write rod.csv, rod.json, the observable's plot (svg, png;\n"
            "                      unstable parts dashed, folds marked), shapes.svg/png,\n"
            "                      centerlines/*.vtk with centerlines.vtk.series (ParaView),\n"
            "                      surface.stl/obj (the last shape) and run.json into DIR\n\n",
            bend_section_options_help, cli_cast_options_help);
    fputs(k_motion_help, out);
}

typedef struct rod_options {
    bc_design design;
    bend_setup setup;
    int scenario;
    int mode;
    bool mode_given;
    double p0, p1;
    int np;
    bool pressure_given;
    double k0, k1;
    int nk;
    bool curvature_given;
    double d0, d1;
    int nd;
    bool elongation_given;
    unsigned model;
    bool model_given;
    double length;
    bool length_given;
    int segments;
    double bending_stiffness, weight_per_length, liquid_density, mass, bend_angle;
    bool planar, gravity;
    cli_format format;
    const char *out_dir;
    double motion;       ///< --motion: the duration [s], 0: statics
    const char *program; ///< --program: ramp, step, sine or a CSV file
    double period;       ///< --period [s] of the sine
    double viscosity;    ///< --viscosity of the liquid [Pa s], for the drag
    double surface_at;   ///< --surface-at [s]: the surface's frame (NaN: the last)
} rod_options;

static const char *const k_flags[] = {"--planar", "--gravity", NULL};

/* The default bend angle of a hanging rod in 3D [rad]: the imperfection that lets it leave
 * the plane where the planar branch becomes unstable (rod_scenarios.c). */
static const double k_hanging_imperfection = 0.01;

/* A quantity option with its check: lo < v (open) or lo <= v (closed), and v <= hi. */
static int quantity(const char *option, const char *v, const char *dimension, const char *unit,
                    double lo, bool open, double hi, double *out)
{
    if (cli_parse_quantity(option, v, dimension, out))
        return CLI_BAD_INPUT;
    if ((open ? !(*out > lo) : !(*out >= lo)) || !(*out <= hi))
        return cli_error(CLI_BAD_INPUT, "%s %s: must be in %s%g, %g] %s", option, v,
                         open ? "(" : "[", lo, hi, unit);
    return CLI_OK;
}

static int parse_option(int argc, char **argv, int *i, void *ctx)
{
    rod_options *o = ctx;
    const char *v;
    bool missing;
    int s = CLI_OK;
#define NEED(name, what)                                                                           \
    if (missing)                                                                                   \
        return cli_error(CLI_BAD_INPUT, "%s needs a value (%s)", name, what);
    if (cli_option(argc, argv, i, "--scenario", &v, &missing)) {
        NEED("--scenario", "free, block, hang, pull or lift");
        if ((o->scenario = rod_scenario_find(v)) < 0)
            return cli_error(CLI_BAD_INPUT,
                             "--scenario '%s': must be free, block, hang, pull or lift", v);
    } else if (cli_option(argc, argv, i, "--mode", &v, &missing)) {
        NEED("--mode", "trace, sweep or hysteresis");
        if ((o->mode = rod_mode_find(v)) < 0)
            return cli_error(CLI_BAD_INPUT, "--mode '%s': must be trace, sweep or hysteresis", v);
        o->mode_given = true;
    } else if (cli_option(argc, argv, i, "--pressure", &v, &missing)) {
        NEED("--pressure", "P or P0:P1:N, e.g. 0:30kPa:41");
        if (cli_parse_ordered_range("--pressure", v, "pressure", "P", "Pa", CLI_PRESSURE_MAX,
                                    &o->p0, &o->p1, &o->np))
            return CLI_BAD_INPUT;
        o->pressure_given = true;
    } else if (cli_option(argc, argv, i, "--natural-curvature", &v, &missing)) {
        NEED("--natural-curvature", "K or K0:K1:N in 1/m");
        if (cli_parse_range("--natural-curvature", v, "curvature", "K", &o->k0, &o->k1, &o->nk))
            return CLI_BAD_INPUT;
        if (!(fabs(o->k0) <= 1e6 && fabs(o->k1) <= 1e6))
            return cli_error(CLI_BAD_INPUT,
                             "--natural-curvature %s: must be in [-1e+06, 1e+06] 1/m (got %g, %g)",
                             v, o->k0, o->k1);
        o->curvature_given = true;
    } else if (cli_option(argc, argv, i, "--elongation", &v, &missing)) {
        NEED("--elongation", "D or D0:D1:N, e.g. 0:50mm:21");
        if (cli_parse_ordered_range("--elongation", v, "length", "D", "m", 100, &o->d0, &o->d1,
                                    &o->nd))
            return CLI_BAD_INPUT;
        o->elongation_given = true;
    } else if (cli_option(argc, argv, i, "--model", &v, &missing)) {
        NEED("--model", "scaling, energy or fem");
        unsigned m = 0;
        if ((s = bend_parse_models(v, &m)))
            return s;
        if (m != BEND_SCALING && m != BEND_ENERGY && m != BEND_FEM)
            return cli_error(CLI_BAD_INPUT,
                             "--model '%s': the rod takes one model: scaling, "
                             "energy or fem",
                             v);
        o->model = m;
        o->model_given = true;
    } else if (cli_option(argc, argv, i, "--length", &v, &missing)) {
        NEED("--length", "e.g. 320mm");
        s = quantity("--length", v, "length", "m", 0, true, 100, &o->length);
        o->length_given = true;
    } else if (cli_option(argc, argv, i, "--nodes", &v, &missing)) {
        NEED("--nodes", "the number of segments, 2 to 10000000");
        char *end = NULL;
        long n = strtol(v, &end, 10);
        if (end == v || *end != '\0' || n < 2 || n > 10000000)
            return cli_error(CLI_BAD_INPUT,
                             "--nodes '%s': the number of segments must be a whole number in "
                             "[2, 10000000]",
                             v);
        o->segments = (int)n;
    } else if (cli_option(argc, argv, i, "--bending-stiffness", &v, &missing)) {
        NEED("--bending-stiffness", "in N m^2");
        s = quantity("--bending-stiffness", v, "bending_stiffness", "N m^2", 0, true, 1e3,
                     &o->bending_stiffness);
    } else if (cli_option(argc, argv, i, "--weight-per-length", &v, &missing)) {
        NEED("--weight-per-length", "in N/m");
        s = quantity("--weight-per-length", v, "force_per_length", "N/m", -1e5, false, 1e5,
                     &o->weight_per_length);
    } else if (cli_option(argc, argv, i, "--liquid-density", &v, &missing)) {
        NEED("--liquid-density", "in kg/m^3");
        s = quantity("--liquid-density", v, "density", "kg/m^3", 0, false, 1e5, &o->liquid_density);
    } else if (cli_option(argc, argv, i, "--mass", &v, &missing)) {
        NEED("--mass", "in kg, g or mg");
        s = quantity("--mass", v, "mass", "kg", 0, false, 1e3, &o->mass);
    } else if (cli_option(argc, argv, i, "--bend-angle", &v, &missing)) {
        NEED("--bend-angle", "an angle, e.g. 0.5deg");
        if (cli_parse_quantity("--bend-angle", v, "angle", &o->bend_angle))
            return CLI_BAD_INPUT;
        if (!(fabs(o->bend_angle) <= 3.141592653589793))
            return cli_error(CLI_BAD_INPUT, "--bend-angle %s: must be in [-pi, pi] rad", v);
    } else if (cli_option(argc, argv, i, "--motion", &v, &missing)) {
        NEED("--motion", "a duration, e.g. 2s");
        s = quantity("--motion", v, "time", "s", 0, true, 1e5, &o->motion);
    } else if (cli_option(argc, argv, i, "--program", &v, &missing)) {
        NEED("--program", "ramp, step, sine or a CSV file of time, pressure");
        o->program = v;
    } else if (cli_option(argc, argv, i, "--period", &v, &missing)) {
        NEED("--period", "a time, e.g. 0.5s");
        s = quantity("--period", v, "time", "s", 1e-6, false, 1e5, &o->period);
    } else if (cli_option(argc, argv, i, "--surface-at", &v, &missing)) {
        NEED("--surface-at", "a time, e.g. 0.5s");
        s = quantity("--surface-at", v, "time", "s", 0, false, 1e5, &o->surface_at);
    } else if (cli_option(argc, argv, i, "--progress", &v, &missing)) {
        NEED("--progress", "auto, json or none");
        s = cli_progress_parse(v);
    } else if (cli_option(argc, argv, i, "--viscosity", &v, &missing)) {
        NEED("--viscosity", "of the liquid, e.g. 1mPa.s");
        s = quantity("--viscosity", v, "viscosity", "Pa s", 0, false, 1e6, &o->viscosity);
    } else if (strcmp(argv[*i], "--planar") == 0) {
        o->planar = true;
    } else if (strcmp(argv[*i], "--gravity") == 0) {
        o->gravity = true;
    } else if (cli_option(argc, argv, i, "--format", &v, &missing)) {
        NEED("--format", "table, json or csv");
        s = cli_parse_format(v, &o->format);
    } else if (cli_option(argc, argv, i, "--out", &v, &missing)) {
        if (missing || !v[0])
            return cli_error(CLI_BAD_INPUT, "--out needs a directory name");
        o->out_dir = v;
    } else {
        return cli_error(CLI_BAD_INPUT, "rod: unknown option '%s' (see bubblecast rod --help)",
                         argv[*i]);
    }
#undef NEED
    return s;
}

/* The options that do not go together. */
static int check(const rod_options *o)
{
    const char *name = rod_scenario_name(o->scenario);
    if (o->scenario < 0)
        return cli_error(CLI_BAD_INPUT,
                         "rod: --scenario is required: free, block, hang, pull or lift");
    if ((o->pressure_given && o->np > 1 && o->p0 == o->p1) ||
        (o->curvature_given && o->nk > 1 && o->k0 == o->k1) ||
        (o->elongation_given && o->nd > 1 && o->d0 == o->d1))
        return cli_error(CLI_BAD_INPUT,
                         "%s: the range's ends are equal with N > 1 points: give "
                         "one value, or two different ends",
                         o->pressure_given && o->np > 1 && o->p0 == o->p1    ? "--pressure"
                         : o->curvature_given && o->nk > 1 && o->k0 == o->k1 ? "--natural-curvature"
                                                                             : "--elongation");
    if (o->pressure_given && o->curvature_given)
        return cli_error(CLI_BAD_INPUT, "--pressure and --natural-curvature: give one (the "
                                        "natural curvature replaces kappa(P))");
    if (o->curvature_given && o->model_given)
        return cli_error(CLI_BAD_INPUT, "--model and --natural-curvature: the model gives "
                                        "kappa(P), which --natural-curvature replaces");
    if (o->elongation_given && o->scenario != ROD_PULL)
        return cli_error(CLI_BAD_INPUT, "--elongation goes with --scenario pull, not %s", name);
    if (o->scenario == ROD_PULL &&
        ((o->pressure_given && o->np != 1) || (o->curvature_given && o->nk != 1)))
        return cli_error(CLI_BAD_INPUT,
                         "%s: --scenario pull takes one pressure P (or one --natural-curvature "
                         "K); it sweeps --elongation D0:D1:N",
                         o->pressure_given ? "--pressure" : "--natural-curvature");
    if (!isnan(o->mass) && o->scenario != ROD_LIFT)
        return cli_error(CLI_BAD_INPUT, "--mass goes with --scenario lift, not %s", name);
    if (isnan(o->mass) && o->scenario == ROD_LIFT)
        return cli_error(CLI_BAD_INPUT, "--scenario lift needs --mass M (the mass lifted, "
                                        "e.g. 2g; >= 0 kg)");
    if (o->gravity && o->scenario != ROD_FREE && o->scenario != ROD_BLOCK)
        return cli_error(CLI_BAD_INPUT,
                         "--gravity goes with --scenario free or block: %s always hangs under "
                         "its weight",
                         name);
    if (o->planar && !isnan(o->bend_angle) && o->bend_angle != 0)
        return cli_error(CLI_BAD_INPUT,
                         "--bend-angle %g rad: the planar rod bends in its plane "
                         "(0 only)",
                         o->bend_angle);
    if (!isnan(o->weight_per_length) && o->liquid_density != 0)
        return cli_error(CLI_BAD_INPUT, "--weight-per-length is the net weight: it does not go "
                                        "with --liquid-density");
    return bend_setup_check(&o->setup);
}

static int parse(int argc, char **argv, rod_options *o)
{
    int s = bend_parse(argc, argv, "rod", k_flags, usage, &o->design, &o->setup, parse_option, o);
    /* hanging muscles are loaded as an experiment loads them (a sweep, jumping where the
     * extended branch folds); free and blocked rods trace their branch */
    if (!s && !o->mode_given)
        o->mode = o->scenario == ROD_HANG || o->scenario == ROD_LIFT || o->scenario == ROD_PULL
                      ? ROD_MODE_SWEEP
                      : ROD_MODE_TRACE;
    return s ? s : check(o);
}

/* N values from v0 to v1. */
static double *linspace(double v0, double v1, int n)
{
    double *v = calloc((size_t)(n > 0 ? n : 1), sizeof(double));
    if (v)
        cli_linspace(v0, v1, n, v);
    return v;
}

/* The rod's properties: from the section, or as given. */
static int make_setup(const rod_options *o, const bend_input *in, const bc_section *sec,
                      rod_setup *rs)
{
    const bc_material *m = &o->design.cast.material;
    double G = in->shear_modulus;
    memset(rs, 0, sizeof *rs);
    rs->scenario = o->scenario;
    rs->length = o->length;
    rs->segments = o->segments;
    rs->tube_radius = in->radius;
    rs->mass = isnan(o->mass) ? 0 : o->mass;
    rs->gravity = o->design.cast.gravity;
    rs->planar = o->planar;
    bool hanging = o->scenario == ROD_HANG || o->scenario == ROD_PULL || o->scenario == ROD_LIFT;
    rs->gravity_on = o->gravity || hanging;
    rs->bend_angle = !isnan(o->bend_angle)   ? o->bend_angle
                     : hanging && !o->planar ? k_hanging_imperfection
                                             : 0;
    if (!isnan(o->bending_stiffness)) {
        rs->bending_stiffness = rs->bending_stiffness_out = o->bending_stiffness;
        rs->twist_stiffness = NAN;
    } else {
        rs->bending_stiffness = bc_section_bending_stiffness(sec, G);
        rs->bending_stiffness_out = 3 * G * sec->second_moment_y;
        rs->twist_stiffness = G * (sec->second_moment + sec->second_moment_y);
    }
    if (!isnan(o->weight_per_length))
        rs->weight_per_length = o->weight_per_length;
    else
        rs->weight_per_length =
            rs->gravity *
            (m->density * sec->solid_area - o->liquid_density * (sec->solid_area + sec->void_area));
    if (!(rs->bending_stiffness > 0) || !(rs->bending_stiffness_out > 0) ||
        !isfinite(rs->weight_per_length))
        return cli_error(CLI_BAD_INPUT,
                         "the section gives B = %g N m^2 (out of plane %g N m^2), w = %g N/m: "
                         "B must be > 0 and w finite",
                         rs->bending_stiffness, rs->bending_stiffness_out, rs->weight_per_length);
    if (hanging && !(2 * 3.141592653589793 * rs->tube_radius < o->length))
        return cli_error(CLI_BAD_INPUT,
                         "--length %g mm: the hanging scenarios (self-contact of the tube of "
                         "radius %g mm) need L > 2 pi R = %g mm",
                         o->length * 1e3, rs->tube_radius * 1e3,
                         2 * 3.141592653589793 * rs->tube_radius * 1e3);
    return CLI_OK;
}

/* A design's mold: the scenarios it runs with, and the rod's length from it; *mold is
 * kept for mold_setup (the caller destroys it). */
static int mold_length(rod_options *o, bc_mold **mold)
{
    if (o->scenario != ROD_FREE)
        return cli_error(CLI_BAD_INPUT,
                         "the design has a mold: a curved or turned actuator runs with "
                         "--scenario free (%s assumes a straight tube)",
                         rod_scenario_name(o->scenario));
    if (o->planar)
        return cli_error(CLI_BAD_INPUT, "--planar: the rod of a mold is three-dimensional");
    bc_mold_def md = bc_design_mold(&o->design);
    if (bc_mold_create(&md, mold))
        return cli_error(CLI_BAD_INPUT, "%s", bc_last_error());
    double L = bc_mold_length(*mold);
    if (o->length_given && fabs(o->length - L) > 1e-9 * L)
        return cli_error(CLI_BAD_INPUT,
                         "--length %g mm: the design's mold sets the length, %g mm (leave "
                         "--length out)",
                         o->length * 1e3, L * 1e3);
    o->length = L;
    return CLI_OK;
}

/* The rod's start frame, natural strain and the direction of its weight from the mold. */
static int mold_setup(const rod_options *o, const bc_mold *m, rod_setup *rs, double **strain)
{
    bc_mold_def md = bc_design_mold((bc_design *)&o->design);
    *strain = malloc(sizeof(double) * 3 * ((size_t)rs->segments + 1));
    if (!*strain)
        return cli_error(CLI_FAILED, "out of memory");
    bc_rod_def d = bc_rod_def_default();
    d.segments = rs->segments;
    if (bc_mold_rod(m, &d, *strain))
        return cli_error(CLI_BAD_INPUT, "%s", bc_last_error());
    rs->intrinsic = *strain;
    double un = sqrt(md.up[0] * md.up[0] + md.up[1] * md.up[1] + md.up[2] * md.up[2]);
    for (int i = 0; i < 3; i++) {
        rs->origin[i] = d.origin[i];
        rs->tangent[i] = d.tangent[i];
        rs->normal[i] = d.normal[i];
        rs->up[i] = md.up[i] / un;
    }
    return CLI_OK;
}

/* The mold's segments with recipes of their own: each segment's cast section gives its
 * bending stiffness, its weight and (by the scaling law, whose ratio does not depend on
 * the pressure) its natural curvature relative to the design's own recipe, as factors at
 * the nodes (rod.h's profiles; the stiffness factor, the bend's, on all three). */
static int mold_segments(const rod_options *o, const bend_input *in, const bc_section *base,
                         rod_setup *rs, double **factors)
{
    const bc_mold_design *dm = &o->design.mold;
    if (dm->nsegments == 0)
        return CLI_OK;
    if (o->setup.section != SECTION_CAST || !isnan(o->setup.h_f_target))
        return cli_error(CLI_BAD_INPUT, "the mold's segments have recipes of their own: they "
                                        "go with the cast section only (not --hf, --section "
                                        "or --profile)");
    int n1 = rs->segments + 1;
    *factors = malloc(sizeof(double) * 5 * (size_t)n1);
    if (!*factors)
        return cli_error(CLI_FAILED, "out of memory");
    double *kf = *factors, *wf = kf + n1, *cf = wf + n1, *rf = cf + n1, *mf = rf + n1;
    for (int j = 0; j < 5 * n1; j++)
        kf[j] = 1;
    const bc_material *m = &o->design.cast.material;
    /* the mass per length with the liquid's added mass, as make_dynamics takes it */
    double m0 =
        m->density * base->solid_area + o->liquid_density * (base->solid_area + base->void_area);
    double G = in->shear_modulus, pref = 1e4, k0;
    if (bc_scaling_curvature(&o->setup.law, pref, in->radius, G, in->h_f, &k0, NULL))
        return cli_error(CLI_FAILED, "%s", bc_last_error());
    for (int q = 0; q < dm->nsegments; q++) {
        const bc_design_segment *sg = &dm->segments[q];
        bc_cast_def cd;
        bc_design_segment_cast(sg, &o->design.cast, &cd);
        static bc_section sec;
        double hf, kq;
        if (bend_cast_section(&cd, &hf, &sec))
            return cli_error(CLI_BAD_INPUT, "mold.segments[%d]: %s", q, bc_last_error());
        double B = isnan(o->bending_stiffness) ? bc_section_bending_stiffness(&sec, G)
                                               : rs->bending_stiffness;
        double w = !isnan(o->weight_per_length)
                       ? rs->weight_per_length
                       : rs->gravity * (m->density * sec.solid_area -
                                        o->liquid_density * (sec.solid_area + sec.void_area));
        if (bc_scaling_curvature(&o->setup.law, pref, cd.radius, G, hf, &kq, NULL))
            return cli_error(CLI_FAILED, "%s", bc_last_error());
        double fk = kq / k0, fb = B / rs->bending_stiffness, fr = cd.radius / in->radius;
        double fm =
            (m->density * sec.solid_area + o->liquid_density * (sec.solid_area + sec.void_area)) /
            m0;
        double fw = rs->weight_per_length != 0 ? w / rs->weight_per_length : 1;
        /* each node takes the mean over its cell [s - h/2, s + h/2] (the ends' halves): a
         * segment boundary on a node splits it, so the rod's integral of each factor is
         * exact */
        double h = rs->length / rs->segments;
        for (int j = 0; j < n1; j++) {
            double a = fmax(0, (j - 0.5) * h), b = fmin(rs->length, (j + 0.5) * h);
            double in_seg = fmax(0, fmin(b, sg->to) - fmax(a, sg->from)) / (b - a);
            kf[j] += in_seg * (fb - 1);
            wf[j] += in_seg * (fw - 1);
            cf[j] += in_seg * (fk - 1);
            rf[j] += in_seg * (fr - 1);
            mf[j] += in_seg * (fm - 1);
        }
        rs->seg_from[q] = sg->from;
        rs->seg_to[q] = sg->to;
        rs->seg_h_f[q] = hf;
        rs->seg_B[q] = B;
        rs->seg_w[q] = w;
        rs->seg_radius[q] = cd.radius;
        rs->seg_kappa_factor[q] = fk;
    }
    rs->nsegments = dm->nsegments;
    rs->stiffness_factor = kf;
    rs->weight_factor = wf;
    rs->curvature_factor = cf;
    rs->radius_factor = rf;
    rs->mass_factor = mf;
    return CLI_OK;
}

/* --program: the pressure in time, its ends from --pressure P0:P1 (P: 0 to P). */
static int make_program(const rod_options *o, rod_program *g)
{
    memset(g, 0, sizeof *g);
    g->duration = o->motion;
    g->p0 = o->p0;
    g->p1 = o->p1;
    g->period = o->period > 0 ? o->period : o->motion;
    const char *k = o->program ? o->program : "ramp";
    if (strcmp(k, "ramp") == 0)
        g->kind = PROG_RAMP;
    else if (strcmp(k, "step") == 0)
        g->kind = PROG_STEP;
    else if (strcmp(k, "sine") == 0)
        g->kind = PROG_SINE;
    else {
        cli_table t;
        int s = cli_read_table("--program", k, &cli_program_time, &cli_program_pressure, &t);
        if (s)
            return s;
        for (int i = 1; i < t.count; i++)
            if (!(t.x[i] > t.x[i - 1])) {
                cli_table_free(&t);
                return cli_error(CLI_BAD_INPUT, "--program %s: row %d: the times must increase", k,
                                 i + 1);
            }
        g->kind = PROG_TABLE;
        g->n = t.count;
        g->t = t.x;
        g->p = t.y;
        g->p0 = g->p1 = t.y[0];
        for (int i = 0; i < t.count; i++)
            g->p1 = fmax(g->p1, t.y[i]);
    }
    if (o->period > 0 && g->kind != PROG_SINE)
        return cli_error(CLI_BAD_INPUT, "--period goes with --program sine");
    return CLI_OK;
}

/* Inertia and drag: the solid's mass and the liquid's added mass (the displaced liquid, a
 * cylinder's in normal motion) per length; slender-body drag (Gray & Hancock 1955) from
 * the liquid's viscosity. */
static bc_rod_dynamics make_dynamics(const rod_options *o, const bc_section *sec,
                                     const rod_setup *rs, int frames)
{
    bc_rod_dynamics d = bc_rod_dynamics_default();
    double rho = o->design.cast.material.density;
    d.mass_per_length =
        rho * sec->solid_area + o->liquid_density * (sec->solid_area + sec->void_area);
    double lr = log(rs->length / rs->tube_radius);
    d.drag_normal = 4 * 3.141592653589793 * o->viscosity / (lr + 0.5);
    d.drag_tangent = lr > 0.5 ? 2 * 3.141592653589793 * o->viscosity / (lr - 0.5) : d.drag_normal;
    d.dt_max = o->motion / (frames - 1);
    d.dt_initial = fmin(1e-3 * o->motion, d.dt_max);
    d.dt_min = 1e-9 * o->motion;
    d.mass_profile = rs->mass_factor;
    return d;
}

/* The default pressures: up to where the scaling law gives the scenario's kappa_n L, at
 * most kappa_n R = 1 (the law's fitted range), and kappa_n R = 0.2 for the hanging rods,
 * whose coils (radius 1 / kappa_n) must hold the tube of radius R. */
static int default_pressures(const rod_options *o, const bend_input *in, double *p1)
{
    static const double kl[] = {2 * 3.141592653589793, 3.65, 30, 10, 30};
    double k = kl[o->scenario] / o->length;
    double kr = o->scenario == ROD_FREE || o->scenario == ROD_BLOCK ? 1.0 : 0.2;
    if (k > kr / in->radius)
        k = kr / in->radius;
    if (bc_scaling_pressure(&o->setup.law, k, in->radius, in->shear_modulus, in->h_f, p1, NULL))
        return cli_error(CLI_BAD_INPUT, "%s", bc_last_error());
    return CLI_OK;
}

static const char *model_name(unsigned m)
{
    return m == BEND_ENERGY ? "energy" : m == BEND_FEM ? "fem" : "scaling";
}

/* The values to trace: kappa_n of the pressures (or as given), or the elongations. */
static int parameter_values(rod_options *o, const bend_input *in, rod_curvature *curv, rod_run *run)
{
    run->pull_pressure = NAN;
    run->pull_kappa = NAN;
    double *k = NULL, *p = NULL;
    int n = 0;
    if (o->curvature_given) {
        n = o->nk;
        k = linspace(o->k0, o->k1, n);
    } else {
        if (!o->pressure_given) {
            if (default_pressures(o, in, &o->p1))
                return CLI_BAD_INPUT;
            o->p0 = o->scenario == ROD_PULL ? o->p1 : 0;
            o->np = o->scenario == ROD_PULL ? 1 : 41;
        }
        n = o->np;
        p = linspace(o->p0, o->p1, n);
        k = malloc(sizeof(double) * (size_t)n);
        if (!p || !k) {
            free(p);
            free(k);
            return cli_error(CLI_FAILED, "out of memory");
        }
        int s = rod_curvature_build(curv, in, o->model, o->p1, p, n);
        int kept = 0;
        for (int i = 0; s == CLI_OK && i < n; i++)
            if (rod_curvature_at(curv, p[i], &k[i]) == CLI_OK)
                kept++;
            else
                break;
        if (s == CLI_OK && kept < n) {
            if (kept == 0)
                s = cli_error(CLI_FAILED,
                              "the %s model has no equilibrium at P = %g kPa%s%.6g kPa): the rod "
                              "cannot be inflated there",
                              model_name(o->model), p[0] / 1e3,
                              curv->has_limit ? " (its pressure limit point is at P = "
                                              : " (its curve stops at P = ",
                              (curv->has_limit ? curv->limit_pressure
                               : curv->n       ? curv->p[curv->n - 1]
                                               : 0) /
                                  1e3);
            else if (curv->has_limit)
                cli_warn("the %s model reaches a pressure limit point at P = %.6g kPa: %d of "
                         "the %d pressures are traced (to P = %.6g kPa)",
                         model_name(o->model), curv->limit_pressure / 1e3, kept, n,
                         p[kept - 1] / 1e3);
            else
                cli_warn("the %s model's curve ends at P = %.6g kPa: %d of the %d pressures "
                         "are traced",
                         model_name(o->model), curv->p[curv->n - 1] / 1e3, kept, n);
        }
        if (s) {
            free(p);
            free(k);
            return s;
        }
        n = kept;
    }
    if (!k)
        return cli_error(CLI_FAILED, "out of memory");
    if (o->scenario == ROD_PULL) {
        run->pull_kappa = k[0];
        run->pull_pressure = p ? p[0] : NAN;
        free(k);
        free(p);
        run->n = o->elongation_given ? o->nd : 0; /* 0: the default, set once it hangs */
        run->value = o->elongation_given ? linspace(o->d0, o->d1, o->nd) : NULL;
        run->pressure = NULL;
        return CLI_OK;
    }
    run->n = n;
    run->value = k;
    run->pressure = p;
    for (int i = 1; i < n; i++)
        if (!((k[i] - k[i - 1]) * (k[n - 1] - k[0]) > 0))
            return cli_error(o->curvature_given ? CLI_BAD_INPUT : CLI_FAILED,
                             "kappa_n is not strictly monotone over the sweep (%g then %g 1/m "
                             "at points %d and %d): the continuation follows a monotone "
                             "parameter",
                             k[i - 1], k[i], i, i + 1);
    return CLI_OK;
}

/* The design, as run.json's input (it reloads as a design file). */
static cJSON *design_json(const bc_design *d)
{
    char *text = bc_design_to_json(d);
    cJSON *j = cJSON_Parse(text);
    bc_io_free(text);
    return j ? j : cJSON_CreateObject();
}

/* The ranges asked for, resolved (the rod's properties are in the results). */
static cJSON *options_json(const rod_options *o)
{
    cJSON *r = cJSON_CreateObject();
    cJSON_AddStringToObject(r, "scenario", rod_scenario_name(o->scenario));
    cJSON_AddStringToObject(r, "mode", rod_mode_name(o->mode));
    cJSON_AddNumberToObject(r, "length", o->length);
    cJSON_AddNumberToObject(r, "segments", o->segments);
    if (o->curvature_given) {
        double v[3] = {o->k0, o->k1, o->nk};
        cli_json_add(r, "natural_curvature", cJSON_CreateDoubleArray(v, 3));
    } else {
        double v[3] = {o->p0, o->p1, o->np};
        cJSON_AddStringToObject(r, "model", model_name(o->model));
        cli_json_add(r, "pressure", cJSON_CreateDoubleArray(v, 3));
        cJSON_AddNumberToObject(r, "prefactor", o->setup.law.prefactor);
        cJSON_AddNumberToObject(r, "exponent", o->setup.law.exponent);
    }
    if (o->elongation_given) {
        double v[3] = {o->d0, o->d1, o->nd};
        cli_json_add(r, "elongation", cJSON_CreateDoubleArray(v, 3));
    }
    if (o->motion > 0) {
        cJSON_AddNumberToObject(r, "motion", o->motion);
        cJSON_AddStringToObject(r, "program", o->program ? o->program : "ramp");
        if (o->period > 0)
            cJSON_AddNumberToObject(r, "period", o->period);
        cJSON_AddNumberToObject(r, "viscosity", o->viscosity);
        if (!isnan(o->surface_at))
            cJSON_AddNumberToObject(r, "surface_at", o->surface_at);
    }
    return r;
}

static int motion_program(rod_options *o, const bend_input *in, rod_program *g, int *frames);

/* A design's network in motion: all branches under the pressure program. */
static int run_network_motion(rod_options *o, int argc, char **argv, const bend_input *in,
                              const bc_section *sec, const rod_setup *rs)
{
    static rod_program g;
    int frames, s = motion_program(o, in, &g, &frames);
    if (s)
        return s;
    static rod_curvature curv;
    static rod_network_run nr;
    memset(&curv, 0, sizeof curv);
    double want[2] = {fmin(g.p0, g.p1), fmax(g.p0, g.p1)};
    s = rod_curvature_build(&curv, in, o->model, want[1], want, want[0] < want[1] ? 2 : 1);
    bc_rod_dynamics dy = make_dynamics(o, sec, rs, frames);
    /* the amplitude over the last period of a sine, else over the whole motion */
    double window = g.kind == PROG_SINE ? fmin(g.period, o->motion) : o->motion;
    if (s == CLI_OK)
        s = rod_network_run_motion(rs, &o->design, &curv, &g, &dy, frames, window, &nr);
    if (!isnan(o->surface_at)) {
        nr.surface_chosen = 1;
        nr.surface_frame = (int)lround(o->surface_at / o->motion * (frames - 1));
    }
    nr.flags = in->flags | curv.flags;
    if (s == CLI_OK && o->out_dir)
        s = rod_network_write(o->out_dir, argc, argv, design_json(&o->design), options_json(o), &nr,
                              &o->design, rs->tube_radius);
    if (s == CLI_OK)
        rod_network_print(o->format, &nr, &o->design);
    if (g.kind == PROG_TABLE) {
        free(g.t);
        free(g.p);
    }
    rod_network_run_free(&nr);
    rod_curvature_free(&curv);
    return s;
}

/* A design's network: the branches at each value of kappa_n. */
static int run_network(rod_options *o, int argc, char **argv, const bend_input *in,
                       const bc_section *sec, const rod_setup *rs)
{
    if (o->scenario != ROD_FREE || o->design.has_mold || o->planar)
        return cli_error(CLI_BAD_INPUT, "the design has a network: branched actuators run with "
                                        "--scenario free, in 3D, without a mold");
    if (o->motion > 0) {
        if (o->curvature_given || o->elongation_given)
            return cli_error(CLI_BAD_INPUT, "--motion follows a pressure program: not with "
                                            "--natural-curvature or --elongation");
        return run_network_motion(o, argc, argv, in, sec, rs);
    }
    static rod_curvature curv;
    static rod_run run;
    static rod_network_run nr;
    memset(&curv, 0, sizeof curv);
    memset(&run, 0, sizeof run);
    int s = parameter_values(o, in, &curv, &run);
    if (s == CLI_OK)
        s = rod_network_run_values(rs, &o->design, run.value,
                                   o->curvature_given ? NULL : run.pressure, run.n, &nr);
    nr.flags = in->flags | (o->curvature_given ? 0u : curv.flags);
    if (s == CLI_OK && o->out_dir)
        s = rod_network_write(o->out_dir, argc, argv, design_json(&o->design), options_json(o), &nr,
                              &o->design, rs->tube_radius);
    if (s == CLI_OK)
        rod_network_print(o->format, &nr, &o->design);
    rod_network_run_free(&nr);
    rod_run_free(&run);
    rod_curvature_free(&curv);
    return s;
}

/* A motion's pressures, --pressure P0:P1[:frames] (one value P: 0 to P), by default up to
 * the scenario's; 41 frames unless given; and its program (--program, --period). */
static int motion_program(rod_options *o, const bend_input *in, rod_program *g, int *frames)
{
    if (!isnan(o->surface_at) && !(o->surface_at <= o->motion))
        return cli_error(CLI_BAD_INPUT, "--surface-at %g s: must be within the motion, 0 to %g s",
                         o->surface_at, o->motion);
    if (!o->pressure_given) {
        if (default_pressures(o, in, &o->p1))
            return CLI_BAD_INPUT;
        o->p0 = 0;
        o->np = 41;
    } else if (o->np == 1) { /* one pressure: from 0 to it */
        o->p1 = o->p0;
        o->p0 = 0;
        o->np = 41;
    }
    *frames = o->np;
    return make_program(o, g);
}

/* --motion: the rod's motion under the pressure program. */
static int run_motion(rod_options *o, int argc, char **argv, const bend_input *in,
                      const bc_section *sec, const rod_setup *rs)
{
    if (o->curvature_given || o->scenario == ROD_PULL || o->elongation_given)
        return cli_error(CLI_BAD_INPUT, "--motion follows a pressure program: not with "
                                        "--natural-curvature, --elongation or --scenario pull");
    static rod_program g;
    int frames, s = motion_program(o, in, &g, &frames);
    if (s)
        return s;
    static rod_curvature curv;
    static rod_run run;
    static rod_motion mo;
    memset(&curv, 0, sizeof curv);
    memset(&run, 0, sizeof run);
    double want[2] = {fmin(g.p0, g.p1), fmax(g.p0, g.p1)};
    s = rod_curvature_build(&curv, in, o->model, want[1], want, want[0] < want[1] ? 2 : 1);
    bc_rod_dynamics dy = make_dynamics(o, sec, rs, frames);
    if (s == CLI_OK)
        s = rod_run_motion(rs, &curv, &g, &dy, frames, &mo, &run);
    if (!isnan(o->surface_at)) {
        run.surface_chosen = 1;
        run.surface_frame = (int)lround(o->surface_at / o->motion * (frames - 1));
    }
    if (s == CLI_OK) {
        rod_report rep = {rs,
                          &run,
                          in,
                          sec,
                          model_name(o->model),
                          !isnan(o->bending_stiffness),
                          !isnan(o->weight_per_length),
                          false,
                          o->liquid_density,
                          in->flags | curv.flags};
        if (o->out_dir)
            s = rod_motion_write(o->out_dir, argc, argv, design_json(&o->design), options_json(o),
                                 &mo, &rep);
        if (s == CLI_OK)
            rod_motion_print(o->format, &mo, &rep);
    }
    if (g.kind == PROG_TABLE) {
        free(g.t);
        free(g.p);
    }
    rod_motion_free(&mo);
    rod_run_free(&run);
    rod_curvature_free(&curv);
    return s;
}

int bc_cmd_rod(int argc, char **argv)
{
    static rod_options o;
    memset(&o, 0, sizeof o);
    bend_setup_init(&o.setup);
    o.scenario = -1;
    o.model = BEND_SCALING;
    o.surface_at = NAN;
    o.length = 0.1;
    o.segments = 100;
    o.bending_stiffness = o.weight_per_length = o.mass = o.bend_angle = NAN;
    int s = parse(argc, argv, &o);
    if (s < 0)
        return CLI_OK;
    if (s)
        return s;
    if (o.motion == 0 && (o.program || o.period > 0 || !isnan(o.surface_at)))
        return cli_error(CLI_BAD_INPUT, "--program, --period and --surface-at go with --motion T");
    if (o.out_dir && (s = cli_out_dir_ready(o.out_dir)))
        return s;
    static bend_input in;
    memset(&in, 0, sizeof in);
    static bc_section sec;
    if ((s = bend_setup_build(&o.setup, &o.design.cast, &in)) ||
        (s = bend_setup_section(&o.setup, &in, &sec)))
        return s;
    static double *mold_strain;
    bc_mold *mold = NULL;
    if (o.design.has_mold && (s = mold_length(&o, &mold))) {
        bc_mold_destroy(mold);
        return s;
    }
    rod_setup rs;
    s = make_setup(&o, &in, &sec, &rs);
    if (s == CLI_OK && mold)
        s = mold_setup(&o, mold, &rs, &mold_strain);
    bc_mold_destroy(mold);
    static double *seg_factors;
    if (s || (o.design.has_mold && (s = mold_segments(&o, &in, &sec, &rs, &seg_factors))))
        return s;
    if (o.design.has_network) {
        s = run_network(&o, argc, argv, &in, &sec, &rs);
        free(mold_strain);
        free(seg_factors);
        return s;
    }
    if (o.motion > 0) {
        s = run_motion(&o, argc, argv, &in, &sec, &rs);
        free(mold_strain);
        free(seg_factors);
        return s;
    }
    static rod_curvature curv;
    static rod_run run;
    memset(&curv, 0, sizeof curv);
    memset(&run, 0, sizeof run);
    run.mode = o.mode;
    s = parameter_values(&o, &in, &curv, &run);
    if (s == CLI_OK) {
        /* Shapes along the loading path for the pictures and ParaView, when written. */
        int shapes = o.out_dir ? (int)fmin(41, fmax(2, 4e6 / (3.0 * (o.segments + 1)))) : 0;
        s = rod_run_trace(&rs, o.curvature_given ? NULL : &curv, shapes, &run);
    }
    if (s == CLI_OK) {
        rod_report rep = {&rs,
                          &run,
                          &in,
                          &sec,
                          o.curvature_given ? "given" : model_name(o.model),
                          !isnan(o.bending_stiffness),
                          !isnan(o.weight_per_length),
                          o.curvature_given,
                          o.liquid_density,
                          in.flags | (o.curvature_given ? 0u : curv.flags)};
        if (o.out_dir)
            s = rod_report_write(o.out_dir, argc, argv, design_json(&o.design), options_json(&o),
                                 &rep);
        if (s == CLI_OK)
            rod_report_print(o.format, &rep);
    }
    rod_run_free(&run);
    rod_curvature_free(&curv);
    free(mold_strain);
    free(seg_factors);
    return s;
}
