/* bubblecast fit-bend: the scaling law's C and alpha (or G) from measured curvatures against
 * pressure, with standard errors, the collapse plot and a law.json a design file can name.
 * Reads the table, calls bc_exp_fit_bend_run, writes the outputs. */
#include "cli.h"
#include "commands.h"

#include "bubblecast/exp_calibrate.h"
#include "bubblecast/io.h"
#include "bubblecast/material.h"
#include "bubblecast/options.h"
#include "bubblecast/plot.h"
#include "bubblecast/table.h"
#include "io/json_print.h"
#include "io/result_json.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static void usage(FILE *out)
{
    fprintf(out,
            "usage: bubblecast fit-bend DATA.csv [--hf H] [--radius R] [--shear-modulus G |\n"
            "                           --material NAME] [--fit law|shear_modulus]\n"
            "                           [--prefactor C] [--exponent A] [--range K0:K1]\n"
            "                           [--format table|json|csv] [--out DIR]\n\n"
            "Fits the paper's scaling law (Eq. 3), kappa R^2 / h_f = C (P R / (G h_f))^alpha,\n"
            "to measured curvatures against pressure, for one or more actuators: C and alpha\n"
            "by least squares on ln(kappa R^2 / h_f) (a straight line in log space: every\n"
            "row weighted by its relative error), with their standard errors and correlation;\n"
            "or G alone at the law's C and alpha (--fit shear_modulus). Only the rows whose\n"
            "kappa R is in the law's range (1e-2 to 1) are fitted; the others are listed.\n\n"
            "table (CSV; the first line after # comments names the columns):\n"
            "  pressure_kPa or pressure_Pa          the pressure\n"
            "  kappa_1_per_m or kappa_1_per_mm      the measured curvature\n"
            "  h_f_um, h_f_mm or h_f_m              the membrane (or --hf for all rows)\n"
            "  radius_mm or radius_m                the tube's radius (or --radius)\n"
            "  shear_modulus_kPa, _MPa or _Pa       G (or --shear-modulus, --material)\n"
            "  kappa_se_1_per_m (optional)          the curvature's standard error: weighs\n"
            "                                       the rows (without it, equal relative\n"
            "                                       errors, their size from the scatter)\n"
            "  other columns are ignored\n\n"
            "options:\n"
            "  --hf H              the membrane of every row (no h_f column)\n"
            "  --radius R          the radius of every row\n"
            "  --shear-modulus G   G of every row\n"
            "  --material NAME     G of a built-in elastomer (VPS-08, VPS-16, VPS-32)\n"
            "  --fit F             law (default: C and alpha) or shear_modulus\n"
            "  --prefactor C       the law's C, for --fit shear_modulus (default 0.52)\n"
            "  --exponent A        the law's alpha, for --fit shear_modulus (default 3.72)\n"
            "  --range K0:K1       the range of kappa R fitted (default 0.01:1)\n"
            "  --format F          table (default), json, or csv (the rows)\n"
            "  --out DIR           write law.json (a design file's \"inflation\": \"@law.json\"),\n"
            "                      fit.csv, collapse.svg/png and run.json into DIR\n\n"
            "exit status: 0 fitted, 1 the fit failed, 2 bad input.\n");
}

enum { COL_P, COL_K, COL_H, COL_R, COL_G, COL_SE, NCOL };

static const bc_table_unit k_p[] = {{"pressure_kPa", 1e3}, {"pressure_Pa", 1}};
static const bc_table_unit k_k[] = {{"kappa_1_per_m", 1}, {"kappa_1_per_mm", 1e3}};
static const bc_table_unit k_h[] = {{"h_f_um", 1e-6}, {"h_f_mm", 1e-3}, {"h_f_m", 1}};
static const bc_table_unit k_r[] = {{"radius_mm", 1e-3}, {"radius_m", 1}};
static const bc_table_unit k_g[] = {
    {"shear_modulus_kPa", 1e3}, {"shear_modulus_MPa", 1e6}, {"shear_modulus_Pa", 1}};
static const bc_table_unit k_se[] = {{"kappa_se_1_per_m", 1}, {"kappa_se_1_per_mm", 1e3}};
static const bc_table_column k_columns[NCOL] = {
    {"pressure", k_p, 2, BC_TABLE_POSITIVE, "pressure", false},
    {"curvature", k_k, 2, BC_TABLE_ANY, "curvature", false},
    {"membrane", k_h, 3, BC_TABLE_POSITIVE, "length", true},
    {"radius", k_r, 2, BC_TABLE_POSITIVE, "length", true},
    {"shear modulus", k_g, 3, BC_TABLE_POSITIVE, "pressure", true},
    {"curvature's standard error", k_se, 2, BC_TABLE_POSITIVE, "curvature", true},
};

typedef struct options {
    const char *path, *out;
    cli_format format;
    double h_f, radius, shear_modulus;
    const char *material;
    int fit;
    bc_scaling_law law;
    bool help;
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

static int parse_options(int argc, char **argv, options *o)
{
    for (int i = 1; i < argc; i++) {
        const char *v;
        bool missing = false;
        int s = CLI_OK;
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            o->help = true;
            return CLI_OK;
        } else if (cli_option(argc, argv, &i, "--format", &v, &missing)) {
            if (missing)
                return cli_error(CLI_BAD_INPUT, "--format needs a value (table, json, csv)");
            s = cli_parse_format(v, &o->format);
        } else if (cli_option(argc, argv, &i, "--out", &v, &missing)) {
            if (missing || !v[0])
                return cli_error(CLI_BAD_INPUT, "--out needs a directory");
            o->out = v;
        } else if (cli_option(argc, argv, &i, "--hf", &v, &missing)) {
            s = quantity("--hf", v, missing, "length", "m", 0.1, &o->h_f);
        } else if (cli_option(argc, argv, &i, "--radius", &v, &missing)) {
            s = quantity("--radius", v, missing, "length", "m", 1, &o->radius);
        } else if (cli_option(argc, argv, &i, "--shear-modulus", &v, &missing)) {
            s = quantity("--shear-modulus", v, missing, "pressure", "Pa", 1e10, &o->shear_modulus);
        } else if (cli_option(argc, argv, &i, "--material", &v, &missing)) {
            bc_material m;
            if (missing)
                return cli_error(CLI_BAD_INPUT, "--material needs a name (VPS-08, VPS-16, "
                                                "VPS-32)");
            if (bc_material_find(v, &m) != BC_OK)
                return cli_error(CLI_BAD_INPUT, "--material: %s", bc_last_error());
            o->material = v;
        } else if (cli_option(argc, argv, &i, "--fit", &v, &missing)) {
            if (missing || (o->fit = bc_fit_bend_kind_find(v)) < 0)
                return cli_error(CLI_BAD_INPUT, "--fit '%s': must be law or shear_modulus",
                                 missing ? "" : v);
        } else if (cli_option(argc, argv, &i, "--prefactor", &v, &missing)) {
            s = quantity("--prefactor", v, missing, "", "", 1e3, &o->law.prefactor);
        } else if (cli_option(argc, argv, &i, "--exponent", &v, &missing)) {
            s = quantity("--exponent", v, missing, "", "", 20, &o->law.exponent);
        } else if (cli_option(argc, argv, &i, "--range", &v, &missing)) {
            if (missing)
                return cli_error(CLI_BAD_INPUT, "--range needs K0:K1 (of kappa R)");
            double a = NAN, b = NAN;
            char *end = NULL;
            a = strtod(v, &end);
            if (end == v || *end != ':' || (b = strtod(end + 1, &end), *end) || !(a >= 0) ||
                !(b > a) || !isfinite(b))
                return cli_error(CLI_BAD_INPUT, "--range '%s': must be K0:K1 with 0 <= K0 < K1 "
                                                "(of kappa R, e.g. 0.01:1)", v);
            o->law.fit_kappa_r_min = a;
            o->law.fit_kappa_r_max = b;
        } else if (argv[i][0] == '-' && argv[i][1] != '\0') {
            return cli_error(CLI_BAD_INPUT, "fit-bend: unknown option '%s' (see --help)", argv[i]);
        } else if (o->path) {
            return cli_error(CLI_BAD_INPUT, "fit-bend: one table only ('%s' and '%s')", o->path,
                             argv[i]);
        } else {
            o->path = argv[i];
        }
        if (s)
            return s;
    }
    if (!o->path)
        return cli_error(CLI_BAD_INPUT, "fit-bend: no table given (see --help)");
    if (o->material && !isnan(o->shear_modulus))
        return cli_error(CLI_BAD_INPUT, "--material and --shear-modulus: give one (the "
                                        "material's G, or G)");
    if (o->fit == BC_FIT_BEND_SHEAR_MODULUS && (o->material || !isnan(o->shear_modulus)))
        return cli_error(CLI_BAD_INPUT, "--fit shear_modulus finds G: it does not go with "
                                        "--material or --shear-modulus");
    return CLI_OK;
}

static void print_table(const options *o, const bc_exp_fit_bend_result *r)
{
    printf("fit of kappa R^2 / h_f = C (P R / (G h_f))^alpha to %s (%d of %d rows, kappa R "
           "%.3g to %.3g)\n", o->path, r->used, r->rows, r->kappa_r_min, r->kappa_r_max);
    if (r->fit == BC_FIT_BEND_LAW) {
        printf("  %-8s = %10.5g +- %-9.3g\n", "C", r->prefactor, r->prefactor_se);
        printf("  %-8s = %10.5g +- %-9.3g\n", "alpha", r->exponent, r->exponent_se);
        printf("  correlation of C and alpha: %.3f\n", r->correlation);
    } else {
        printf("  %-8s = %10.5g +- %-9.3g kPa (at C = %.4g, alpha = %.4g)\n", "G",
               r->shear_modulus / 1e3, r->shear_modulus_se / 1e3, r->prefactor, r->exponent);
    }
    printf("  rms of the ln residuals: %.3g (about %.2g%% in kappa)%s\n", r->rms_log_residual,
           100 * r->rms_log_residual, r->weighted ? "" : "");
    if (r->weighted)
        printf("  chi^2 per degree of freedom: %.3g (1 if the given errors are right)\n",
               r->chi2_dof);
    if (r->message[0])
        printf("  %s\n", r->message);
}

static void print_csv(FILE *f, const bc_exp_fit_bend_result *r)
{
    fprintf(f, "row,x_PR_over_Ghf,y_kappaR2_over_hf,kappa_R,kept,log_residual\n");
    for (int i = 0; i < r->rows; i++)
        fprintf(f, "%d,%.10g,%.10g,%.10g,%d,%.6e\n", i + 1, r->x[i], r->y[i], r->kappa_r[i],
                r->kept[i], r->residual[i]);
}

static int write_csv(const char *dir, const bc_exp_fit_bend_result *r)
{
    char tmp[4096];
    FILE *f = cli_file_open(dir, "fit.csv", tmp, sizeof tmp);
    if (!f)
        return CLI_FAILED;
    print_csv(f, r);
    return cli_file_commit(f, dir, "fit.csv", tmp);
}

enum { LINE_POINTS = 121 };

/* The collapse: y = kappa R^2 / h_f against x = P R / (G h_f), log-log, the rows fitted and
 * those left out apart, the fitted law and the paper's (C = 0.52, alpha = 3.72). */
static int write_plot(const char *dir, const bc_exp_fit_bend_result *r)
{
    int n = r->rows, nk = 0, no = 0;
    double *kx = malloc(sizeof(double) * (size_t)n), *ky = malloc(sizeof(double) * (size_t)n);
    double *ox = malloc(sizeof(double) * (size_t)n), *oy = malloc(sizeof(double) * (size_t)n);
    if (!kx || !ky || !ox || !oy) {
        free(kx), free(ky), free(ox), free(oy);
        return cli_error(CLI_FAILED, "out of memory drawing the collapse");
    }
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < n; i++) {
        lo = fmin(lo, r->x[i]);
        hi = fmax(hi, r->x[i]);
        if (r->kept[i])
            kx[nk] = r->x[i], ky[nk++] = r->y[i];
        else
            ox[no] = r->x[i], oy[no++] = r->y[i];
    }
    double lx[LINE_POINTS], ly[LINE_POINTS], py[LINE_POINTS];
    for (int k = 0; k < LINE_POINTS; k++) {
        lx[k] = lo * pow(hi / lo, k / (LINE_POINTS - 1.0));
        ly[k] = r->prefactor * pow(lx[k], r->exponent);
        py[k] = 0.52 * pow(lx[k], 3.72);
    }
    char label[200];
    if (r->fit == BC_FIT_BEND_LAW)
        snprintf(label, sizeof label, "fit: C = %.3g \u00b1 %.2g, \u03b1 = %.3g \u00b1 %.2g",
                 r->prefactor, r->prefactor_se, r->exponent, r->exponent_se);
    else
        snprintf(label, sizeof label, "fit: G = %.4g \u00b1 %.2g kPa", r->shear_modulus / 1e3,
                 r->shear_modulus_se / 1e3);
    bc_plot_def def = bc_plot_def_default();
    def.title = "the scaling law's collapse (paper, Eq. 3)";
    def.xlabel = "P R / (G h_{f})";
    def.ylabel = "\u03ba R\u00b2 / h_{f}";
    def.xlog = 1;
    def.ylog = 1;
    bc_plot *p = NULL;
    int s = bc_plot_create(&def, &p);
    if (s == BC_OK && nk)
        s = bc_plot_add(p, kx, ky, nk, "measured, fitted", BC_PLOT_MARKERS);
    if (s == BC_OK && no)
        s = bc_plot_add(p, ox, oy, no, "measured, outside the law's range", BC_PLOT_MARKERS);
    if (s == BC_OK && hi > lo)
        s = bc_plot_add(p, lx, ly, LINE_POINTS, label, BC_PLOT_LINE);
    if (s == BC_OK && hi > lo)
        s = bc_plot_add(p, lx, py, LINE_POINTS, "paper: C = 0.52, \u03b1 = 3.72", BC_PLOT_DASHED);
    free(kx), free(ky), free(ox), free(oy);
    if (s != BC_OK) {
        bc_plot_destroy(p);
        return cli_error(CLI_FAILED, "plot: %s", bc_last_error());
    }
    s = cli_save_plot(p, dir, "collapse");
    bc_plot_destroy(p);
    return s;
}

static int write_text(const char *dir, const char *file, char *text)
{
    if (!text)
        return cli_error(CLI_FAILED, "%s: %s", file, bc_last_error());
    char tmp[4096];
    FILE *f = cli_file_open(dir, file, tmp, sizeof tmp);
    if (!f) {
        bc_io_free(text);
        return CLI_FAILED;
    }
    fputs(text, f);
    bc_io_free(text);
    return cli_file_commit(f, dir, file, tmp);
}

static cJSON *input_json(const options *o, const bc_table *t)
{
    cJSON *in = cJSON_CreateObject();
    cJSON_AddStringToObject(in, "table", o->path);
    cJSON *cols = cJSON_AddObjectToObject(in, "columns");
    for (int c = 0; c < NCOL; c++)
        if (t->present[c])
            cJSON_AddStringToObject(cols, k_columns[c].what, t->name[c]);
    bc_json_add(in, "h_f", bc_json_number(o->h_f));
    bc_json_add(in, "radius", bc_json_number(o->radius));
    bc_json_add(in, "shear_modulus", bc_json_number(o->shear_modulus));
    if (o->material)
        cJSON_AddStringToObject(in, "material", o->material);
    cJSON_AddStringToObject(in, "fit", bc_fit_bend_kind_name(o->fit));
    bc_json_add(in, "range", cJSON_CreateDoubleArray(&o->law.fit_kappa_r_min, 2));
    return in;
}

static int write_outputs(const options *o, int argc, char **argv, const bc_table *t,
                         const bc_exp_fit_bend_result *r)
{
    int s = cli_make_dir(o->out);
    if (s || (s = write_csv(o->out, r)) || (s = write_plot(o->out, r)) ||
        (s = write_text(o->out, "law.json", bc_exp_fit_bend_law_json(r))))
        return s;
    char *text = bc_exp_fit_bend_json(r);
    cJSON *result = text ? cJSON_Parse(text) : NULL;
    bc_io_free(text);
    if (!result)
        return cli_error(CLI_FAILED, "out of memory: the fit's JSON");
    return cli_write_run_json(o->out, argc, argv, input_json(o, t), result);
}

/* The table's columns, or the options' values for all rows. */
static int definition(const options *o, const bc_table *t, double *cols[NCOL],
                      bc_exp_fit_bend_def *d)
{
    bc_exp_fit_bend_def_init(d);
    d->fit = o->fit;
    d->law.prefactor = o->law.prefactor;
    d->law.exponent = o->law.exponent;
    d->law.fit_kappa_r_min = o->law.fit_kappa_r_min;
    d->law.fit_kappa_r_max = o->law.fit_kappa_r_max;
    d->count = t->rows;
    for (int c = 0; c < NCOL; c++) {
        cols[c] = NULL;
        if (!t->present[c])
            continue;
        cols[c] = malloc(sizeof(double) * (size_t)(t->rows ? t->rows : 1));
        if (!cols[c])
            return cli_error(CLI_FAILED, "out of memory");
        for (int i = 0; i < t->rows; i++)
            cols[c][i] = bc_table_at(t, i, c);
    }
    static const char *const given[] = {NULL, NULL, "--hf", "--radius", "--shear-modulus"};
    const double values[] = {0, 0, o->h_f, o->radius, o->shear_modulus};
    for (int c = COL_H; c <= COL_G; c++)
        if (t->present[c] && !isnan(values[c]))
            return cli_error(CLI_BAD_INPUT, "%s: the table has a %s column (%s): give one", 
                             given[c], k_columns[c].what, t->name[c]);
    if (o->fit == BC_FIT_BEND_SHEAR_MODULUS && t->present[COL_G])
        return cli_error(CLI_BAD_INPUT, "--fit shear_modulus finds G: the table's %s column "
                                        "would give it", t->name[COL_G]);
    d->pressure = cols[COL_P];
    d->kappa = cols[COL_K];
    d->h_f = cols[COL_H];
    d->radius = cols[COL_R];
    d->shear_modulus = cols[COL_G];
    d->kappa_se = cols[COL_SE];
    d->h_f_all = o->h_f;
    d->radius_all = o->radius;
    d->shear_modulus_all = o->shear_modulus;
    if (o->material) {
        bc_material m;
        bc_material_find(o->material, &m);
        d->shear_modulus_all = m.shear_modulus;
    }
    static const char *const hint[] = {NULL, NULL, "--hf", "--radius",
                                       "--shear-modulus or --material"};
    for (int c = COL_H; c <= COL_G; c++) {
        if (c == COL_G && o->fit == BC_FIT_BEND_SHEAR_MODULUS)
            continue;
        double all = c == COL_H ? d->h_f_all : c == COL_R ? d->radius_all : d->shear_modulus_all;
        if (!t->present[c] && isnan(all)) {
            char list[128] = "";
            for (int k = 0; k < k_columns[c].nunits; k++)
                snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", k ? ", " : "",
                         k_columns[c].units[k].name);
            return cli_error(CLI_BAD_INPUT, "%s: no %s: a column (%s) or %s", o->path,
                             k_columns[c].what, list, hint[c]);
        }
    }
    return CLI_OK;
}

int bc_cmd_fit_bend(int argc, char **argv)
{
    options o = {0};
    o.format = CLI_TABLE;
    o.h_f = o.radius = o.shear_modulus = NAN;
    o.law = bc_scaling_law_default();
    int s = parse_options(argc, argv, &o);
    if (s)
        return s;
    if (o.help) {
        usage(stdout);
        return CLI_OK;
    }
    if (o.out && (s = cli_out_dir_ready(o.out)))
        return s;
    bc_table t;
    int ts = bc_table_read(o.path, NULL, k_columns, NCOL, &t);
    if (ts)
        return cli_error(ts == BC_ERR_NOMEM || ts == BC_ERR_IO ? CLI_FAILED : CLI_BAD_INPUT, "%s",
                         bc_last_error());
    double *cols[NCOL] = {0};
    bc_exp_fit_bend_def d;
    s = definition(&o, &t, cols, &d);
    bc_exp_fit_bend_result *r = NULL;
    if (s == CLI_OK) {
        int fs = bc_exp_fit_bend_run(&d, NULL, &r);
        if (fs != BC_OK)
            s = cli_error(fs == BC_ERR_INVALID ? CLI_BAD_INPUT : CLI_FAILED, "%s: %s", o.path,
                          bc_last_error());
    }
    if (s == CLI_OK) {
        if (o.format == CLI_JSON) {
            char *text = bc_exp_fit_bend_json(r);
            if (text)
                printf("%s\n", text);
            else
                s = cli_error(CLI_FAILED, "%s", bc_last_error());
            bc_io_free(text);
        } else if (o.format == CLI_CSV) {
            print_csv(stdout, r);
        } else {
            print_table(&o, r);
        }
        if (s == CLI_OK && o.out)
            s = write_outputs(&o, argc, argv, &t, r);
    }
    bc_exp_fit_bend_destroy(r);
    for (int c = 0; c < NCOL; c++)
        free(cols[c]);
    bc_table_free(&t);
    return s;
}
