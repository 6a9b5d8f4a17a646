/* bubblecast fit-stiffness: the bending stiffness B of an actuator from a bench test (a
 * cantilever's sag, a hanging rod's contraction, a blocking-force curve), through the rod
 * engine, with its standard error. Parses the options (and the force table), calls
 * bc_exp_fit_stiffness_run, writes the outputs. */
#include "cli.h"
#include "commands.h"

#include "bubblecast/exp_calibrate.h"
#include "bubblecast/io.h"
#include "bubblecast/material.h"
#include "bubblecast/options.h"
#include "bubblecast/plot.h"
#include "bubblecast/table.h"
#include "io/result_json.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static void usage(FILE *out)
{
    fprintf(out,
            "usage: bubblecast fit-stiffness --test sag|hang|block --length L [options]\n"
            "                                [FORCE.csv] [design.json]\n\n"
            "The bending stiffness B [N m^2] of an actuator from a bench test (Jones et al.,\n"
            "Nature 599, 229, 2021, Methods, Figs. 3-4), through the rod engine, with its\n"
            "standard error from the measurement's (the delta method) or the residuals:\n"
            "  sag    a horizontal cantilever sagging under its weight: the tip's drop d\n"
            "         (linear beam: d = w L^4 / (8 B); the engine solves the elastica)\n"
            "  hang   the actuator hanging from a clamp at a natural curvature kappa_n: its\n"
            "         contraction l/L or depth below the clamp (shape set by w L^3 / B and\n"
            "         kappa_n L; refused where it does not depend on B)\n"
            "  block  a blocking-force curve FORCE.csv, the tip held at its rest height by a\n"
            "         plate (linear beam: F = 3 B kappa_n / (2 L)); columns kappa_1_per_m or\n"
            "         pressure_kPa (pressure_Pa), force_mN or force_N, optional force_se_mN\n"
            "         (force_se_N)\n"
            "The weight per length w: --weight-per-length, --mass (of the free length), or a\n"
            "design file's section (its weight in air).\n\n"
            "options:\n"
            "  --test T                  sag, hang or block\n"
            "  --length L                the free length (e.g. 60mm)\n"
            "  --deflection D            sag: the tip's drop below the clamp\n"
            "  --deflection-se S         sag: its standard error\n"
            "  --tip-x X                 sag: the tip's measured horizontal distance (checked\n"
            "                            against the model's)\n"
            "  --contraction C           hang: l / L, l the clamp-to-tip distance\n"
            "  --contraction-se S        hang: its standard error\n"
            "  --depth D                 hang: the tip's depth below the clamp (instead)\n"
            "  --depth-se S              hang: its standard error\n"
            "  --natural-curvature K     hang: kappa_n (e.g. 40 for 40 1/m)\n"
            "  --pressure P              hang: the pressure, kappa_n from the scaling law\n"
            "  --weight-per-length W     the net weight per length (e.g. 0.11N/m)\n"
            "  --mass M                  the mass of the free length (w = M g / L)\n"
            "  --gravity                 block: the weight acts (needs w)\n"
            "  --radius R                the tube's radius (contacts; the law's R)\n"
            "  --hf H                    the law's membrane h_f (pressures given)\n"
            "  --shear-modulus G         the law's G (or --material)\n"
            "  --material NAME           G of a built-in elastomer (VPS-08, VPS-16, VPS-32)\n"
            "  --nodes N                 the rod's segments (default 100)\n"
            "  --format F                table (default) or json\n"
            "  --out DIR                 write fit.json, fit.svg/png (the model against the\n"
            "                            data) and run.json into DIR\n\n"
            "exit status: 0 fitted, 1 no B found (the message says why), 2 bad input.\n");
}

enum { COL_K, COL_P, COL_F, COL_SE, NCOL };

static const bc_table_unit k_k[] = {{"kappa_1_per_m", 1}, {"kappa_1_per_mm", 1e3}};
static const bc_table_unit k_p[] = {{"pressure_kPa", 1e3}, {"pressure_Pa", 1}};
static const bc_table_unit k_f[] = {{"force_mN", 1e-3}, {"force_N", 1}};
static const bc_table_unit k_se[] = {{"force_se_mN", 1e-3}, {"force_se_N", 1}};
static const bc_table_column k_columns[NCOL] = {
    {"natural curvature", k_k, 2, BC_TABLE_NONNEGATIVE, "curvature", true},
    {"pressure", k_p, 2, BC_TABLE_NONNEGATIVE, "pressure", true},
    {"force", k_f, 2, BC_TABLE_NONNEGATIVE, "force", false},
    {"force's standard error", k_se, 2, BC_TABLE_POSITIVE, "force", true},
};

typedef struct options {
    const char *table, *design, *out, *material;
    cli_format format;
    bool help;
    double mass;
    bc_exp_fit_stiffness_def d;
    bool test_given;
} options;

static int quantity(const char *option, const char *v, bool missing, const char *dimension,
                    const char *unit, double hi, double *out)
{
    if (missing)
        return cli_error(CLI_BAD_INPUT, "%s needs a value", option);
    if (bc_option_bounded(option, v, dimension, unit, 0, true, hi, out))
        return cli_error(CLI_BAD_INPUT, "%s", bc_last_error());
    return CLI_OK;
}

/* The options of one test only: name, and the tests it belongs to (bits). */
typedef struct test_option {
    const char *name;
    unsigned tests;
    bool seen;
} test_option;

static int parse_options(int argc, char **argv, options *o)
{
    bc_exp_fit_stiffness_def *d = &o->d;
    test_option only[] = {{"--deflection", 1, 0},     {"--deflection-se", 1, 0},
                          {"--tip-x", 1, 0},          {"--contraction", 2, 0},
                          {"--contraction-se", 2, 0}, {"--depth", 2, 0},
                          {"--depth-se", 2, 0},       {"--natural-curvature", 2, 0},
                          {"--pressure", 2, 0},       {"--gravity", 4, 0}};
    const int nonly = (int)(sizeof only / sizeof only[0]);
    for (int i = 1; i < argc; i++) {
        const char *v;
        bool missing = false;
        int s = CLI_OK;
        for (int k = 0; k < nonly; k++) {
            size_t n = strlen(only[k].name);
            if (strncmp(argv[i], only[k].name, n) == 0 && (argv[i][n] == 0 || argv[i][n] == '='))
                only[k].seen = true;
        }
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            o->help = true;
            return CLI_OK;
        } else if (cli_option(argc, argv, &i, "--format", &v, &missing)) {
            if (missing)
                return cli_error(CLI_BAD_INPUT, "--format needs a value (table, json)");
            s = cli_parse_format(v, &o->format);
            if (s == CLI_OK && o->format == CLI_CSV)
                return cli_error(CLI_BAD_INPUT, "--format '%s': must be table or json", v);
        } else if (cli_option(argc, argv, &i, "--out", &v, &missing)) {
            if (missing || !v[0])
                return cli_error(CLI_BAD_INPUT, "--out needs a directory");
            o->out = v;
        } else if (cli_option(argc, argv, &i, "--test", &v, &missing)) {
            if (missing || (d->test = bc_fit_stiffness_test_find(v)) < 0)
                return cli_error(CLI_BAD_INPUT, "--test '%s': must be sag, hang or block",
                                 missing ? "" : v);
            o->test_given = true;
        } else if (cli_option(argc, argv, &i, "--length", &v, &missing)) {
            s = quantity("--length", v, missing, "length", "m", 100, &d->length);
        } else if (cli_option(argc, argv, &i, "--deflection", &v, &missing)) {
            s = quantity("--deflection", v, missing, "length", "m", 100, &d->deflection);
        } else if (cli_option(argc, argv, &i, "--deflection-se", &v, &missing)) {
            s = quantity("--deflection-se", v, missing, "length", "m", 100, &d->deflection_se);
        } else if (cli_option(argc, argv, &i, "--tip-x", &v, &missing)) {
            s = quantity("--tip-x", v, missing, "length", "m", 100, &d->tip_x);
        } else if (cli_option(argc, argv, &i, "--contraction", &v, &missing)) {
            s = quantity("--contraction", v, missing, "", "", 1, &d->contraction);
        } else if (cli_option(argc, argv, &i, "--contraction-se", &v, &missing)) {
            s = quantity("--contraction-se", v, missing, "", "", 1, &d->contraction_se);
        } else if (cli_option(argc, argv, &i, "--depth", &v, &missing)) {
            s = quantity("--depth", v, missing, "length", "m", 100, &d->depth);
        } else if (cli_option(argc, argv, &i, "--depth-se", &v, &missing)) {
            s = quantity("--depth-se", v, missing, "length", "m", 100, &d->depth_se);
        } else if (cli_option(argc, argv, &i, "--natural-curvature", &v, &missing)) {
            s = quantity("--natural-curvature", v, missing, "curvature", "1/m", 1e5,
                         &d->natural_curvature);
        } else if (cli_option(argc, argv, &i, "--pressure", &v, &missing)) {
            s = quantity("--pressure", v, missing, "pressure", "Pa", CLI_PRESSURE_MAX,
                         &d->pressure);
        } else if (cli_option(argc, argv, &i, "--weight-per-length", &v, &missing)) {
            s = quantity("--weight-per-length", v, missing, "force_per_length", "N/m", 1e5,
                         &d->weight_per_length);
        } else if (cli_option(argc, argv, &i, "--mass", &v, &missing)) {
            s = quantity("--mass", v, missing, "mass", "kg", 1e3, &o->mass);
        } else if (strcmp(argv[i], "--gravity") == 0) {
            d->gravity = true;
        } else if (cli_option(argc, argv, &i, "--radius", &v, &missing)) {
            s = quantity("--radius", v, missing, "length", "m", 1, &d->radius);
        } else if (cli_option(argc, argv, &i, "--hf", &v, &missing)) {
            s = quantity("--hf", v, missing, "length", "m", 0.1, &d->h_f);
        } else if (cli_option(argc, argv, &i, "--shear-modulus", &v, &missing)) {
            s = quantity("--shear-modulus", v, missing, "pressure", "Pa", 1e10, &d->shear_modulus);
        } else if (cli_option(argc, argv, &i, "--material", &v, &missing)) {
            bc_material m;
            if (missing)
                return cli_error(CLI_BAD_INPUT, "--material needs a name (VPS-08, VPS-16, "
                                                "VPS-32)");
            if (bc_material_find(v, &m) != BC_OK)
                return cli_error(CLI_BAD_INPUT, "--material: %s", bc_last_error());
            o->material = v;
            d->shear_modulus = m.shear_modulus;
        } else if (cli_option(argc, argv, &i, "--nodes", &v, &missing)) {
            char *end = NULL;
            long n = missing ? 0 : strtol(v, &end, 10);
            if (missing || end == v || *end || n < 10 || n > 100000)
                return cli_error(CLI_BAD_INPUT,
                                 "--nodes '%s': must be a whole number in [10, "
                                 "100000]",
                                 missing ? "" : v);
            d->segments = (int)n;
        } else if (argv[i][0] == '-' && argv[i][1] != '\0') {
            return cli_error(CLI_BAD_INPUT, "fit-stiffness: unknown option '%s' (see --help)",
                             argv[i]);
        } else {
            size_t n = strlen(argv[i]);
            bool json = n > 5 && strcmp(argv[i] + n - 5, ".json") == 0;
            const char **slot = json ? &o->design : &o->table;
            if (*slot)
                return cli_error(CLI_BAD_INPUT, "fit-stiffness: one %s only ('%s' and '%s')",
                                 json ? "design file" : "table", *slot, argv[i]);
            *slot = argv[i];
        }
        if (s)
            return s;
    }
    if (!o->test_given)
        return cli_error(CLI_BAD_INPUT, "fit-stiffness: --test is needed (sag, hang or block)");
    if (isnan(d->length))
        return cli_error(CLI_BAD_INPUT, "fit-stiffness: --length is needed (the free length, "
                                        "e.g. 60mm)");
    const char *name = bc_fit_stiffness_test_name(d->test);
    for (int k = 0; k < nonly; k++)
        if (only[k].seen && !(only[k].tests & (1u << d->test)))
            return cli_error(CLI_BAD_INPUT, "%s does not go with --test %s", only[k].name, name);
    if (o->table && d->test != BC_FIT_STIFFNESS_BLOCK)
        return cli_error(CLI_BAD_INPUT, "%s: a table goes with --test block only", o->table);
    if (!isnan(o->mass) && !isnan(d->weight_per_length))
        return cli_error(CLI_BAD_INPUT, "--mass and --weight-per-length: give one");
    if (!isnan(o->mass))
        d->weight_per_length = o->mass * 9.81 / d->length;
    if (d->test == BC_FIT_STIFFNESS_SAG && isnan(d->deflection))
        return cli_error(CLI_BAD_INPUT, "--test sag: --deflection is needed (the tip's drop)");
    if (d->test == BC_FIT_STIFFNESS_SAG && !(d->deflection < d->length))
        return cli_error(CLI_BAD_INPUT, "--deflection %g mm: must be less than --length, %g mm",
                         d->deflection * 1e3, d->length * 1e3);
    if (d->test == BC_FIT_STIFFNESS_HANG && isnan(d->contraction) == isnan(d->depth))
        return cli_error(CLI_BAD_INPUT, "--test hang: give --contraction or --depth (one)");
    if (d->test == BC_FIT_STIFFNESS_HANG && isnan(d->natural_curvature) == isnan(d->pressure))
        return cli_error(CLI_BAD_INPUT, "--test hang: give --natural-curvature or --pressure "
                                        "(one)");
    if (!isnan(d->contraction_se) && isnan(d->contraction))
        return cli_error(CLI_BAD_INPUT, "--contraction-se goes with --contraction");
    if (!isnan(d->depth_se) && isnan(d->depth))
        return cli_error(CLI_BAD_INPUT, "--depth-se goes with --depth");
    if (d->test == BC_FIT_STIFFNESS_HANG && !isnan(d->depth) && !(d->depth <= d->length))
        return cli_error(CLI_BAD_INPUT, "--depth %g mm: must be at most --length, %g mm",
                         d->depth * 1e3, d->length * 1e3);
    if (d->test == BC_FIT_STIFFNESS_SAG && !isnan(d->tip_x) && !(d->tip_x <= d->length))
        return cli_error(CLI_BAD_INPUT, "--tip-x %g mm: must be at most --length, %g mm",
                         d->tip_x * 1e3, d->length * 1e3);
    return CLI_OK;
}

static void print_table(const bc_exp_fit_stiffness_result *r)
{
    printf("bending stiffness from the %s test (L = %.4g mm, w = %.4g N/m)\n",
           bc_fit_stiffness_test_name(r->test), r->length * 1e3, r->weight_per_length);
    if (isfinite(r->bending_stiffness_se))
        printf("  B            = %.6g +- %.3g N m^2\n", r->bending_stiffness,
               r->bending_stiffness_se);
    else
        printf("  B            = %.6g N m^2 (no standard error: give the measurement's)\n",
               r->bending_stiffness);
    if (isfinite(r->linear_stiffness))
        printf("  linear beam  = %.6g N m^2 (%.3g%% off%s)\n", r->linear_stiffness,
               100 * r->linear_error, r->nonlinear ? ": the engine was needed" : "");
    if (isfinite(r->design_stiffness))
        printf("  the design's section predicts B = %.6g N m^2\n", r->design_stiffness);
    printf("  w L^3 / B    = %.4g\n", r->load_number);
    if (r->test != BC_FIT_STIFFNESS_SAG)
        printf("  kappa_n L    = %.4g%s\n", r->curvature_number,
               r->test == BC_FIT_STIFFNESS_BLOCK ? " (the largest row's)" : "");
    if (r->test == BC_FIT_STIFFNESS_SAG) {
        printf("  drop         = %.5g mm measured, %.5g mm model; tip at x = %.5g mm\n",
               r->measured * 1e3, r->model * 1e3, r->tip[0] * 1e3);
        if (isfinite(r->tip_x_residual))
            printf("  tip x        = measured minus model %.3g mm\n", r->tip_x_residual * 1e3);
    } else if (r->test == BC_FIT_STIFFNESS_HANG) {
        printf("  w/(B kappa_n^3) = %.4g\n", r->gravity_number);
        printf("  measured %.5g, model %.5g; over the B scanned %.4f (limp) to %.4f (stiff)\n",
               r->measured, r->model, r->limp_limit, r->stiff_limit);
    } else {
        printf("  rows %d, rms residual %.4g mN", r->rows, r->rms_residual * 1e3);
        if (isfinite(r->chi2_dof))
            printf(", chi^2 per degree of freedom %.3g", r->chi2_dof);
        printf("\n");
    }
    printf("  engine: %d solves, %d Newton iterations, %d steps, %.3g s\n", r->evaluations,
           r->stats.iterations, r->stats.steps, r->stats.time_s);
    if (r->message[0])
        printf("  %s\n", r->message);
}

/* The model against the data: the fitted shape and the measured tip (sag, hang), or the
 * forces against kappa_n (block). */
static int write_plot(const char *dir, const bc_exp_fit_stiffness_result *r)
{
    bc_plot *p = NULL;
    bc_plot_def def;
    int s, n = r->test == BC_FIT_STIFFNESS_BLOCK ? r->rows : r->shape_points;
    double *x = malloc(sizeof(double) * (size_t)(n + 1)),
           *y = malloc(sizeof(double) * (size_t)(n + 1));
    double *y2 = malloc(sizeof(double) * (size_t)(n + 1));
    if (!x || !y || !y2) {
        free(x), free(y), free(y2);
        return cli_error(CLI_FAILED, "out of memory drawing the fit");
    }
    char label[160];
    snprintf(label, sizeof label, "engine, B = %.4g N m\u00b2", r->bending_stiffness);
    if (r->test == BC_FIT_STIFFNESS_BLOCK) {
        def = bc_plot_def_default();
        def.title = "blocking force: the engine at the fitted B against the data";
        def.xlabel = "\u03ba_{n} [1/m]";
        def.ylabel = "F [mN]";
        s = bc_plot_create(&def, &p);
        for (int i = 0; i < n; i++) {
            x[i] = r->kappa[i];
            y[i] = r->force[i] * 1e3;
        }
        if (s == BC_OK)
            s = bc_plot_add(p, x, y, n, "measured", BC_PLOT_MARKERS);
        for (int i = 0; i < n; i++)
            y[i] = r->model_force[i] * 1e3, y2[i] = r->linear_force[i] * 1e3;
        if (s == BC_OK)
            s = bc_plot_add(p, x, y, n, label, BC_PLOT_LINE_MARKERS);
        if (s == BC_OK)
            s = bc_plot_add(p, x, y2, n, "linear beam 3 B \u03ba_{n} / (2 L)", BC_PLOT_DASHED);
    } else {
        def = cli_shape_plot_def(r->test == BC_FIT_STIFFNESS_SAG
                                     ? "sagging cantilever: the engine's elastica at the fitted B"
                                     : "hanging rod at the fitted B");
        s = bc_plot_create(&def, &p);
        for (int i = 0; i < n; i++) {
            x[i] = r->shape_x[i] * 1e3;
            y[i] = r->shape_y[i] * 1e3;
        }
        if (s == BC_OK)
            s = bc_plot_add(p, x, y, n, label, BC_PLOT_LINE);
        if (s == BC_OK && r->linear_y) {
            for (int i = 0; i < n; i++) {
                x[i] = r->length * 1e3 * i / (n - 1);
                y2[i] = r->linear_y[i] * 1e3;
            }
            snprintf(label, sizeof label, "linear beam of the same drop, B = %.4g N m\u00b2",
                     r->linear_stiffness);
            s = bc_plot_add(p, x, y2, n, label, BC_PLOT_DASHED);
        }
        if (s == BC_OK && r->test == BC_FIT_STIFFNESS_SAG) {
            double tx = r->tip[0] * 1e3, ty = -r->measured * 1e3;
            s = bc_plot_add(p, &tx, &ty, 1, "measured drop", BC_PLOT_MARKERS);
        }
    }
    free(x), free(y), free(y2);
    if (s != BC_OK) {
        bc_plot_destroy(p);
        return cli_error(CLI_FAILED, "plot: %s", bc_last_error());
    }
    s = cli_save_plot(p, dir, "fit");
    bc_plot_destroy(p);
    return s;
}

static cJSON *input_json(const options *o)
{
    const bc_exp_fit_stiffness_def *d = &o->d;
    cJSON *in = cJSON_CreateObject();
    cJSON_AddStringToObject(in, "test", bc_fit_stiffness_test_name(d->test));
    if (o->table)
        cJSON_AddStringToObject(in, "table", o->table);
    if (o->design)
        cJSON_AddStringToObject(in, "design", o->design);
    if (o->material)
        cJSON_AddStringToObject(in, "material", o->material);
    bc_json_add(in, "length", bc_json_number(d->length));
    bc_json_add(in, "weight_per_length", bc_json_number(d->weight_per_length));
    bc_json_add(in, "mass", bc_json_number(o->mass));
    bc_json_add(in, "deflection", bc_json_number(d->deflection));
    bc_json_add(in, "deflection_se", bc_json_number(d->deflection_se));
    bc_json_add(in, "tip_x", bc_json_number(d->tip_x));
    bc_json_add(in, "contraction", bc_json_number(d->contraction));
    bc_json_add(in, "contraction_se", bc_json_number(d->contraction_se));
    bc_json_add(in, "depth", bc_json_number(d->depth));
    bc_json_add(in, "depth_se", bc_json_number(d->depth_se));
    bc_json_add(in, "natural_curvature", bc_json_number(d->natural_curvature));
    bc_json_add(in, "pressure", bc_json_number(d->pressure));
    cJSON_AddBoolToObject(in, "gravity", d->gravity);
    bc_json_add(in, "radius", bc_json_number(d->radius));
    bc_json_add(in, "h_f", bc_json_number(d->h_f));
    bc_json_add(in, "shear_modulus", bc_json_number(d->shear_modulus));
    cJSON_AddNumberToObject(in, "segments", d->segments);
    return in;
}

static int write_outputs(const options *o, int argc, char **argv,
                         const bc_exp_fit_stiffness_result *r)
{
    int s = cli_make_dir(o->out);
    char *text = s ? NULL : bc_exp_fit_stiffness_json(r);
    cJSON *result = text ? cJSON_Parse(text) : NULL;
    bc_io_free(text);
    if (s)
        return s;
    if (!result)
        return cli_error(CLI_FAILED, "out of memory: the fit's JSON");
    if ((s = cli_write_json(o->out, "fit.json", result)) || (s = write_plot(o->out, r))) {
        cJSON_Delete(result);
        return s;
    }
    return cli_write_run_json(o->out, argc, argv, input_json(o), result);
}

/* The force table into the definition (columns owned by cols). */
static int read_table(options *o, bc_table *t, double *cols[NCOL])
{
    int ts = bc_table_read(o->table, NULL, k_columns, NCOL, t);
    if (ts)
        return cli_error(ts == BC_ERR_NOMEM || ts == BC_ERR_IO ? CLI_FAILED : CLI_BAD_INPUT, "%s",
                         bc_last_error());
    if (t->present[COL_K] == t->present[COL_P])
        return cli_error(CLI_BAD_INPUT,
                         "%s: give a kappa_1_per_m or a pressure_kPa (pressure_Pa) "
                         "column, one of them",
                         o->table);
    if (t->rows < 1)
        return cli_error(CLI_BAD_INPUT, "%s: no rows", o->table);
    for (int c = 0; c < NCOL; c++) {
        if (!t->present[c])
            continue;
        cols[c] = malloc(sizeof(double) * (size_t)t->rows);
        if (!cols[c])
            return cli_error(CLI_FAILED, "out of memory");
        for (int i = 0; i < t->rows; i++)
            cols[c][i] = bc_table_at(t, i, c);
    }
    o->d.count = t->rows;
    o->d.kappa = cols[COL_K];
    o->d.pressure_rows = cols[COL_P];
    o->d.force = cols[COL_F];
    o->d.force_se = cols[COL_SE];
    return CLI_OK;
}

int bc_cmd_fit_stiffness(int argc, char **argv)
{
    options o;
    memset(&o, 0, sizeof o);
    o.format = CLI_TABLE;
    o.mass = NAN;
    bc_exp_fit_stiffness_def_init(&o.d);
    int s = parse_options(argc, argv, &o);
    if (s)
        return s;
    if (o.help) {
        usage(stdout);
        return CLI_OK;
    }
    bc_design design;
    if ((s = cli_load_design(o.design, &design)))
        return s;
    if (o.design)
        o.d.design = &design;
    if (!o.table && o.d.test == BC_FIT_STIFFNESS_BLOCK)
        return cli_error(CLI_BAD_INPUT, "--test block: no force table given (FORCE.csv)");
    if (o.out && (s = cli_out_dir_ready(o.out)))
        return s;
    bc_table t;
    memset(&t, 0, sizeof t);
    double *cols[NCOL] = {0};
    if (o.table)
        s = read_table(&o, &t, cols);
    bc_exp_fit_stiffness_result *r = NULL;
    if (s == CLI_OK) {
        int fs = bc_exp_fit_stiffness_run(&o.d, NULL, &r);
        if (fs != BC_OK)
            s = cli_error(fs == BC_ERR_INVALID ? CLI_BAD_INPUT : CLI_FAILED, "fit-stiffness: %s",
                          bc_last_error());
    }
    if (s == CLI_OK) {
        if (o.format == CLI_JSON) {
            char *text = bc_exp_fit_stiffness_json(r);
            if (text)
                printf("%s\n", text);
            else
                s = cli_error(CLI_FAILED, "%s", bc_last_error());
            bc_io_free(text);
        } else {
            print_table(r);
        }
        if (s == CLI_OK && o.out)
            s = write_outputs(&o, argc, argv, r);
    }
    bc_exp_fit_stiffness_destroy(r);
    for (int c = 0; c < NCOL; c++)
        free(cols[c]);
    if (o.table)
        bc_table_free(&t);
    return s;
}
