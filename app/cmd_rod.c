/* bubblecast rod: the paper's rod experiments (free bend, blocking force, hanging muscle,
 * force-elongation, lifting a mass) on a Kirchhoff rod whose natural curvature comes from
 * the cast section and an inflation model. The physics is in the library (rod.h); the
 * scenarios' set-up in rod_scenarios.c, the outputs in rod_output.c. */
#include "cli.h"

#include "io/result_json.h"
#include "commands.h"
#include "rod_output.h"

#include "io/result_rod.h"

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
    "                      centerlines in time, the frames as pictures\n"
    "                      (frames/frame_NNNN.png) and as a video (motion.webm)\n"
    "  --video F           the video's format: webm (VP9, default; plays in browsers),\n"
    "                      mp4 (H.264; MPEG-4 if FFmpeg lacks libx264), gif, apng\n"
    "                      (lossless), or none; the PNG frames are written either way\n"
    "  --video-fps F       its frames a second, 1 to 120 (default real time, (N - 1)/T,\n"
    "                      within 5 to 60: a motion of fewer frames a second plays\n"
    "                      faster than it ran, one of more slower)\n"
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
    bool video_given;    ///< --video or --video-fps (the motion's video, cli.h)
} rod_options;

static const char *const k_flags[] = {"--planar", "--gravity", NULL};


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
        if ((o->scenario = bc_scenario_find(v)) < 0)
            return cli_error(CLI_BAD_INPUT,
                             "--scenario '%s': must be free, block, hang, pull or lift", v);
    } else if (cli_option(argc, argv, i, "--mode", &v, &missing)) {
        NEED("--mode", "trace, sweep or hysteresis");
        if ((o->mode = bc_rod_mode_find(v)) < 0)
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
        if (m != BC_BEND_SCALING && m != BC_BEND_ENERGY && m != BC_BEND_FEM)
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
    } else if (cli_option(argc, argv, i, "--video", &v, &missing)) {
        NEED("--video", "webm, mp4, gif, apng or none");
        s = cli_video_parse(v);
        o->video_given = true;
    } else if (cli_option(argc, argv, i, "--video-fps", &v, &missing)) {
        NEED("--video-fps", "frames a second, e.g. 25");
        s = cli_video_fps_parse(v);
        o->video_given = true;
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
    const char *name = bc_scenario_name(o->scenario);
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
    if (o->elongation_given && o->scenario != BC_SCENARIO_PULL)
        return cli_error(CLI_BAD_INPUT, "--elongation goes with --scenario pull, not %s", name);
    if (o->scenario == BC_SCENARIO_PULL &&
        ((o->pressure_given && o->np != 1) || (o->curvature_given && o->nk != 1)))
        return cli_error(CLI_BAD_INPUT,
                         "%s: --scenario pull takes one pressure P (or one --natural-curvature "
                         "K); it sweeps --elongation D0:D1:N",
                         o->pressure_given ? "--pressure" : "--natural-curvature");
    if (!isnan(o->mass) && o->scenario != BC_SCENARIO_LIFT)
        return cli_error(CLI_BAD_INPUT, "--mass goes with --scenario lift, not %s", name);
    if (isnan(o->mass) && o->scenario == BC_SCENARIO_LIFT)
        return cli_error(CLI_BAD_INPUT, "--scenario lift needs --mass M (the mass lifted, "
                                        "e.g. 2g; >= 0 kg)");
    if (o->gravity && o->scenario != BC_SCENARIO_FREE && o->scenario != BC_SCENARIO_BLOCK)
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
        o->mode = o->scenario == BC_SCENARIO_HANG || o->scenario == BC_SCENARIO_LIFT || o->scenario == BC_SCENARIO_PULL
                      ? BC_ROD_MODE_SWEEP
                      : BC_ROD_MODE_TRACE;
    return s ? s : check(o);
}

/* The pressure program: a kind, or a CSV table of time and pressure (read here). */
static int program_of(const rod_options *o, bc_exp_rod_def *def, cli_table *t)
{
    const char *k = o->program ? o->program : "ramp";
    if (strcmp(k, "ramp") == 0)
        def->program = BC_PRESSURE_RAMP;
    else if (strcmp(k, "step") == 0)
        def->program = BC_PRESSURE_STEP;
    else if (strcmp(k, "sine") == 0)
        def->program = BC_PRESSURE_SINE;
    else {
        int s = cli_read_table("--program", k, &cli_program_time, &cli_program_pressure, t);
        if (s)
            return s;
        for (int i = 1; i < t->count; i++)
            if (!(t->x[i] > t->x[i - 1]))
                return cli_error(CLI_BAD_INPUT, "--program %s: row %d: the times must increase", k,
                                 i + 1);
        def->program = BC_PRESSURE_TABLE;
        def->program_points = t->count;
        def->program_time = t->x;
        def->program_pressure = t->y;
    }
    if (o->period > 0 && def->program != BC_PRESSURE_SINE)
        return cli_error(CLI_BAD_INPUT, "--period goes with --program sine");
    return CLI_OK;
}

/* The command line's options as the experiment's definition. */
static void definition(const rod_options *o, bc_exp_rod_def *def)
{
    bc_exp_rod_def_init(def);
    def->design = &o->design;
    def->section = o->setup.sec;
    def->scenario = o->scenario;
    def->mode = o->mode;
    def->model = o->model;
    if (o->pressure_given) {
        def->pressure_points = o->np;
        def->pressure_from = o->p0;
        def->pressure_to = o->p1;
    }
    if (o->curvature_given) {
        def->curvature_points = o->nk;
        def->curvature_from = o->k0;
        def->curvature_to = o->k1;
    }
    if (o->elongation_given) {
        def->elongation_points = o->nd;
        def->elongation_from = o->d0;
        def->elongation_to = o->d1;
    }
    def->length = o->length_given ? o->length : NAN;
    def->segments = o->segments;
    def->bending_stiffness = o->bending_stiffness;
    def->weight_per_length = o->weight_per_length;
    def->liquid_density = o->liquid_density;
    def->mass = o->mass;
    def->bend_angle = o->bend_angle;
    def->planar = o->planar;
    def->gravity = o->gravity;
    /* Shapes along the loading path for the pictures and ParaView, when written. */
    def->shapes = o->out_dir ? (int)fmin(41, fmax(2, 4e6 / (3.0 * (o->segments + 1)))) : 0;
    def->duration = o->motion;
    def->period = o->period;
    def->viscosity = o->viscosity;
    def->surface_at = o->surface_at;
}

/* The design, as run.json's input (it reloads as a design file). */
static cJSON *design_json(const bc_design *d)
{
    cJSON *j = bc_design_tree(d);
    return j ? j : cJSON_CreateObject();
}

/* The resolved options, with --program as given (a kind or the table's file). */
static cJSON *options_json(const rod_options *o, const bc_exp_rod_result *r)
{
    cJSON *j = bc_exp_rod_options_tree(r);
    if (j && o->program && cJSON_GetObjectItemCaseSensitive(j, "program"))
        cJSON_ReplaceItemInObjectCaseSensitive(j, "program", cJSON_CreateString(o->program));
    return j;
}

int bc_cmd_rod(int argc, char **argv)
{
    static rod_options o;
    memset(&o, 0, sizeof o);
    bend_setup_init(&o.setup);
    o.scenario = -1;
    o.model = BC_BEND_SCALING;
    o.surface_at = NAN;
    o.length = 0.1;
    o.segments = 100;
    o.bending_stiffness = o.weight_per_length = o.mass = o.bend_angle = NAN;
    cli_video_reset();
    int s = parse(argc, argv, &o);
    if (s < 0)
        return CLI_OK;
    if (s)
        return s;
    if (o.motion == 0 && (o.program || o.period > 0 || !isnan(o.surface_at)))
        return cli_error(CLI_BAD_INPUT, "--program, --period and --surface-at go with --motion T");
    if (o.video_given && (o.motion == 0 || !o.out_dir))
        return cli_error(CLI_BAD_INPUT, "--video and --video-fps go with --motion T and --out DIR "
                                        "(the motion's video is written into DIR)");
    if (o.motion > 0 && (o.curvature_given || o.scenario == BC_SCENARIO_PULL || o.elongation_given))
        return cli_error(CLI_BAD_INPUT, "--motion follows a pressure program: not with "
                                        "--natural-curvature, --elongation or --scenario pull");
    if (o.out_dir && (s = cli_out_dir_ready(o.out_dir)))
        return s;
    bc_exp_rod_def def;
    definition(&o, &def);
    cli_table program;
    memset(&program, 0, sizeof program);
    if (o.motion > 0 && (s = program_of(&o, &def, &program))) {
        if (program.x)
            cli_table_free(&program);
        return s;
    }
    if ((s = bend_setup_load(&o.setup))) {
        bend_setup_free(&o.setup);
        if (program.x)
            cli_table_free(&program);
        return s;
    }
    def.section = o.setup.sec;
    bc_observer obs = cli_progress_observer();
    bc_exp_rod_result *r = NULL;
    int st = bc_exp_rod_run(&def, &obs, &r);
    bend_setup_free(&o.setup);
    if (program.x)
        cli_table_free(&program);
    if (st != BC_OK || !r) {
        s = cli_error(cli_exit_code(st), "%s", r && r->run.message[0] ? r->run.message
                                                                      : bc_last_error());
        bc_exp_rod_destroy(r);
        return s;
    }
    if (r->warning[0])
        cli_warn("%s", r->warning);
    if (r->run.warning[0])
        cli_warn("%s", r->run.warning);
    if (o.out_dir) {
        cJSON *in = design_json(&o.design), *opt = options_json(&o, r);
        if (r->kind == BC_EXP_ROD_NETWORK || r->kind == BC_EXP_ROD_NETWORK_MOTION)
            s = rod_network_write(o.out_dir, argc, argv, in, opt, &r->network, r->design,
                                  r->setup.tube_radius);
        else if (r->kind == BC_EXP_ROD_MOTION)
            s = rod_motion_write(o.out_dir, argc, argv, in, opt, &r->motion, &r->report);
        else
            s = rod_report_write(o.out_dir, argc, argv, in, opt, &r->report);
    }
    if (s == CLI_OK)
        rod_print(o.format, r);
    bc_exp_rod_destroy(r);
    return s;
}
