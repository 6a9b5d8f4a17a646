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
#include "bubblecast/options.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char k_motion_help[] =
    "motion (implicit, adaptive steps; docs/models/rod.md section 12b):\n"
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
    "  --integrator I      backward-euler (default: first order, damps fast modes),\n"
    "                      tr-bdf2 (second order, L-stable) or energy-conserving\n"
    "                      (midpoint with a discrete gradient: no drag, no contact,\n"
    "                      no rotary inertia); networks: backward-euler\n"
    "  --tolerance X       the steps from an error estimate: each step's error of\n"
    "                      the positions below X L dt / T1 (T1 the first mode's\n"
    "                      period: about X L per period), 1e-12 to 0.1; default:\n"
    "                      the steps follow Newton's iterations\n"
    "  --surface-at T      the surface (surface.stl, .obj) of the frame nearest to\n"
    "                      time T (default the last)\n"
    "  --progress M        the sweep's equilibria or the motion's frames on stderr:\n"
    "                      auto (a bar on a terminal, else a line a tenth), json (an\n"
    "                      object a step) or none\n";

static const char k_output_help[] =
    "output:\n"
    "  --format F          table (default), json, or csv. The points are those of\n"
    "                      the branch in the order met: a value crossed on several\n"
    "                      passes (an S-shaped branch) appears once per pass; JSON\n"
    "                      gives the folds apart (\"folds\"), CSV and the table as\n"
    "                      rows marked fold. In 3D the tip angle is unsigned (at\n"
    "                      most 180 deg); --planar gives the signed total turn\n"
    "  --out DIR           write rod.csv, rod.json, the observable's plot (svg, png;\n"
    "                      unstable parts dashed, folds marked), shapes.svg/png,\n"
    "                      centerlines/*.vtk and *.vtu listed by centerlines.vtk.series\n"
    "                      and centerlines.pvd (ParaView, meshio: the tube's radius\n"
    "                      and natural curvature at each node), surface.stl/obj (the\n"
    "                      last shape), all in mm, and run.json into DIR\n"
    "  --shapes N          N centerlines along the loading path (or a motion's\n"
    "                      frames) in the JSON: \"shapes\", each its value,\n"
    "                      pressure (time) and N + 1 nodes [m]\n\n";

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
            "  --control C         pressure (a pressure source, default) or volume (a\n"
            "                      syringe pump: kappa_n and P at each volume, past the\n"
            "                      pressure maximum; energy or fem)\n"
            "  --volume V0:V1:N    under volume control the void's volume over its rest\n"
            "                      value, statics or a motion's program (default 1:3:41)\n"
            "  --model M           kappa_n(P) from scaling (default), energy or fem\n"
            "  --prefactor C, --exponent A   the scaling law's (default 0.52, 3.72)\n"
            "  --nodes N           N segments (default 100)\n"
            "  --mode M            trace (default for free, block): the equilibrium branch\n"
            "                      through its folds, stable and unstable parts; sweep\n"
            "                      (default for hang, pull, lift): quasi-static loading,\n"
            "                      jumping at a fold to the stable state an experiment\n"
            "                      reaches; hysteresis: a sweep up the values and back down\n"
            "  --bending-stiffness B   B [N m^2] instead of 3 G I of the section\n"
            "  --stretch-stiffness E   EA: default (1e7 B/L^2, nearly inextensible),\n"
            "                      elastomer (3 G A of the section's wall: the tube's own\n"
            "                      stretch), inextensible (1e9 B/L^2) or a force, e.g. 2.5N\n"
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
            "                      L - l, 21 points)\n\n",
            bend_section_options_help, cli_cast_options_help);
    fputs(k_output_help, out);
    fputs(k_motion_help, out);
}

typedef struct rod_options {
    bc_design design;
    bend_setup setup;
    cJSON *options;      ///< the experiment's options as typed, for the library to read
    cli_format format;
    const char *out_dir;
    const char *program; ///< --program: ramp, step, sine or a CSV file
    bool video_given;    ///< --video or --video-fps (the motion's video, cli.h)
} rod_options;

static const char *const k_flags[] = {"--planar", "--gravity", NULL};

/* The rod experiment's options, read by the library (bc_exp_rod_def_from_json): the command
 * line only collects them, with what each needs when its value is missing. */
static const struct {
    const char *name, *needs;
} k_rod_options[] = {
    {"--scenario", "free, block, hang, pull or lift"},
    {"--mode", "trace, sweep or hysteresis"},
    {"--pressure", "P or P0:P1:N, e.g. 0:30kPa:41"},
    {"--control", "pressure or volume"},
    {"--volume", "V or V0:V1:N, the void's volume over its rest value, e.g. 1:3:41"},
    {"--natural-curvature", "K or K0:K1:N in 1/m"},
    {"--elongation", "D or D0:D1:N, e.g. 0:50mm:21"},
    {"--model", "scaling, energy or fem"},
    {"--length", "e.g. 320mm"},
    {"--nodes", "the number of segments, 2 to 10000000"},
    {"--bending-stiffness", "in N m^2"},
    {"--stretch-stiffness", "default, elastomer, inextensible or a force in N"},
    {"--weight-per-length", "in N/m"},
    {"--liquid-density", "in kg/m^3"},
    {"--mass", "in kg, g or mg"},
    {"--bend-angle", "an angle, e.g. 0.5deg"},
    {"--motion", "a duration, e.g. 2s"},
    {"--period", "a time, e.g. 0.5s"},
    {"--surface-at", "a time, e.g. 0.5s"},
    {"--viscosity", "of the liquid, e.g. 1mPa.s"},
    {"--integrator", "backward-euler, tr-bdf2 or energy-conserving"},
    {"--tolerance", "the motion's error per period over L, e.g. 1e-4"},
    {"--shapes", "the number of centerlines in the JSON, 0 to 10000"},
};

static int parse_option(int argc, char **argv, int *i, void *ctx)
{
    rod_options *o = ctx;
    const char *v;
    bool missing;
    char key[64];
    for (size_t k = 0; k < sizeof k_rod_options / sizeof k_rod_options[0]; k++) {
        if (!cli_option(argc, argv, i, k_rod_options[k].name, &v, &missing))
            continue;
        if (missing)
            return cli_error(CLI_BAD_INPUT, "%s needs a value (%s)", k_rod_options[k].name,
                             k_rod_options[k].needs);
        bc_option_key(k_rod_options[k].name, key, sizeof key);
        cJSON_AddItemToObject(o->options, key, cJSON_CreateString(v));
        return CLI_OK;
    }
    if (strcmp(argv[*i], "--planar") == 0 || strcmp(argv[*i], "--gravity") == 0) {
        bc_option_key(argv[*i], key, sizeof key);
        cJSON_AddItemToObject(o->options, key, cJSON_CreateTrue());
    } else if (cli_option(argc, argv, i, "--program", &v, &missing)) {
        if (missing)
            return cli_error(CLI_BAD_INPUT, "--program needs a value (ramp, step, sine or a CSV "
                                            "file of time, pressure)");
        o->program = v;
        bool word = strcmp(v, "ramp") == 0 || strcmp(v, "step") == 0 || strcmp(v, "sine") == 0;
        cJSON_AddItemToObject(o->options, "program", cJSON_CreateString(word ? v : "table"));
    } else if (cli_option(argc, argv, i, "--video", &v, &missing)) {
        if (missing)
            return cli_error(CLI_BAD_INPUT, "--video needs a value (webm, mp4, gif, apng or "
                                            "none)");
        o->video_given = true;
        return cli_video_parse(v);
    } else if (cli_option(argc, argv, i, "--video-fps", &v, &missing)) {
        if (missing)
            return cli_error(CLI_BAD_INPUT, "--video-fps needs a value (frames a second, e.g. "
                                            "25)");
        o->video_given = true;
        return cli_video_fps_parse(v);
    } else if (cli_option(argc, argv, i, "--progress", &v, &missing)) {
        if (missing)
            return cli_error(CLI_BAD_INPUT, "--progress needs a value (auto, json or none)");
        return cli_progress_parse(v);
    } else if (cli_option(argc, argv, i, "--format", &v, &missing)) {
        if (missing)
            return cli_error(CLI_BAD_INPUT, "--format needs a value (table, json or csv)");
        return cli_parse_format(v, &o->format);
    } else if (cli_option(argc, argv, i, "--out", &v, &missing)) {
        if (missing || !v[0])
            return cli_error(CLI_BAD_INPUT, "--out needs a directory name");
        o->out_dir = v;
    } else {
        return cli_error(CLI_BAD_INPUT, "rod: unknown option '%s' (see bubblecast rod --help)",
                         argv[*i]);
    }
    return CLI_OK;
}

/* The command line's options as the experiment's definition: the library reads them (and
 * refuses what does not go together), the command line adds what it alone has (the
 * section's measured profile, the program's table, the pictures' shapes). */
static int definition(rod_options *o, bc_exp_rod_def *def)
{
    bc_exp_rod_def_init(def);
    def->design = &o->design;
    def->section = o->setup.sec;
    char *text = cJSON_PrintUnformatted(o->options);
    if (!text)
        return cli_error(CLI_FAILED, "out of memory");
    int s = bc_exp_rod_def_from_json(text, def);
    cJSON_free(text);
    if (s)
        return cli_error(cli_exit_code(s), "%s", bc_last_error());
    /* Shapes along the loading path for the pictures and ParaView, when written. */
    if (!def->shapes_in_json)
        def->shapes = o->out_dir ? (int)fmin(41, fmax(2, 4e6 / (3.0 * (def->segments + 1)))) : 0;
    return CLI_OK;
}

/* The pressure program's table, from its CSV file (--program FILE). */
static int program_table(const rod_options *o, bc_exp_rod_def *def, cli_table *t)
{
    if (def->program != BC_PRESSURE_TABLE || !o->program)
        return CLI_OK;
    const char *k = o->program;
    int s = cli_read_table("--program", k, &cli_program_time, &cli_program_pressure, t);
    if (s)
        return s;
    for (int i = 1; i < t->count; i++)
        if (!(t->x[i] > t->x[i - 1]))
            return cli_error(CLI_BAD_INPUT, "--program %s: row %d: the times must increase", k,
                             i + 1);
    def->program_points = t->count;
    def->program_time = t->x;
    def->program_pressure = t->y;
    return CLI_OK;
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
    o.options = cJSON_CreateObject();
    if (!o.options)
        return cli_error(CLI_FAILED, "out of memory");
    cli_video_reset();
    int s = bend_parse(argc, argv, "rod", k_flags, usage, &o.design, &o.setup, parse_option, &o);
    bc_exp_rod_def def;
    if (s == 0)
        s = definition(&o, &def);
    cJSON_Delete(o.options);
    o.options = NULL;
    if (s < 0)
        return CLI_OK;
    if (s)
        return s;
    if (o.video_given && (def.duration == 0 || !o.out_dir))
        return cli_error(CLI_BAD_INPUT, "--video and --video-fps go with --motion T and --out DIR "
                                        "(the motion's video is written into DIR)");
    if (o.out_dir && (s = cli_out_dir_ready(o.out_dir)))
        return s;
    cli_table program;
    memset(&program, 0, sizeof program);
    if ((s = program_table(&o, &def, &program))) {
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
