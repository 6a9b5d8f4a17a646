/* bubblecast fit-rheology: mu0, tau_c and n of mu(t) = mu0 (1 - t/tau_c)^(-n) from a
 * rheometer's viscosity-time table, with standard errors, a plot and a material entry
 * ready for a design file. Reads the table, calls bc_rheology_fit, writes the outputs. */
#include "cli.h"
#include "commands.h"

#include "bubblecast/io.h"
#include "bubblecast/material.h"
#include "bubblecast/plot.h"
#include "io/json_print.h"
#include "io/result_json.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static void usage(FILE *out)
{
    fprintf(out,
            "usage: bubblecast fit-rheology table.csv [--name NAME] [--base MATERIAL]\n"
            "                               [--format table|json|csv] [--out DIR]\n\n"
            "Fits mu(t) = mu0 (1 - t/tau_c)^(-n) to a viscosity-time table by nonlinear\n"
            "least squares on ln mu (every point weighted by its relative error), and prints\n"
            "mu0, the curing time tau_c and the exponent n with their standard errors.\n\n"
            "table:\n"
            "  a CSV file whose first line (after lines starting with #) names the columns:\n"
            "  time_s, time_min or time_h (time from mixing), and viscosity_Pa_s or\n"
            "  viscosity_mPa_s. Other columns are ignored. At least 4 rows.\n\n"
            "options:\n"
            "  --name NAME         name of the fitted material (default: the file's name)\n"
            "  --base MATERIAL     built-in material whose other values (G, rho, gamma) the\n"
            "                      entry keeps: adds \"base\" to the material object\n"
            "  --format F          table (default), json, or csv\n"
            "  --out DIR           write fit.csv, fit.svg, fit.png, material.json and run.json\n"
            "                      into DIR\n"
            "  --help              this text\n\n"
            "exit status: 0 fitted, 1 the fit failed, 2 bad input.\n");
}


/* The table: x is the time from mixing [s], y the viscosity [Pa s]. */
typedef cli_table table;

/* The file's name without its directory and extension, cut to fit a material name. */
static void default_name(const char *path, char *name, size_t size)
{
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    snprintf(name, size, "%s", base);
    char *dot = strrchr(name, '.');
    if (dot && dot != name)
        *dot = '\0';
}

static void print_table(const char *path, const char *name, const char *base,
                        const bc_rheology_fit_result *r)
{
    printf("fit of mu(t) = mu0 (1 - t/tau_c)^(-n) to %s (%d points, %d iterations)\n", path,
           r->points, r->iterations);
    printf("  %-6s = %12.6g +- %-10.3g %s\n", "mu0", r->mu0, r->mu0_se, "Pa s");
    printf("  %-6s = %12.6g +- %-10.3g %s (%.4g min)\n", "tau_c", r->tau_c, r->tau_c_se, "s",
           r->tau_c / 60);
    printf("  %-6s = %12.6g +- %.3g\n", "n", r->n, r->n_se);
    printf("  rms of the ln mu residuals: %.3g (about %.2g%% in mu)\n", r->rms_log_residual,
           100 * r->rms_log_residual);
    printf("material entry for a design file:\n  \"material\": {\"name\": \"%s\", ", name);
    if (base)
        printf("\"base\": \"%s\", ", base);
    printf("\"mu0\": %.6g, \"cure_time\": %.6g, \"exponent\": %.6g}\n", r->mu0, r->tau_c, r->n);
    if (!base)
        printf("  (complete it with \"base\": \"VPS-32\" or the like, or with shear_modulus, "
               "density and surface_tension; --base does the first)\n");
}

static double fitted(const bc_rheology_fit_result *r, double t)
{
    return r->mu0 * pow(1 - t / r->tau_c, -r->n);
}

static int write_csv(const char *dir, const table *tb, const bc_rheology_fit_result *r)
{
    char tmp[4096];
    FILE *f = cli_file_open(dir, "fit.csv", tmp, sizeof tmp);
    if (!f)
        return CLI_FAILED;
    fprintf(f, "time_s,viscosity_Pa_s,fitted_viscosity_Pa_s,log_residual\n");
    for (int i = 0; i < tb->count; i++) {
        double m = fitted(r, tb->x[i]);
        fprintf(f, "%.10g,%.10g,%.10g,%.6e\n", tb->x[i], tb->y[i], m, log(tb->y[i] / m));
    }
    return cli_file_commit(f, dir, "fit.csv", tmp);
}

enum { CURVE_POINTS = 241 };

/* Data as markers, the fit as a line running past the data towards its divergence, and a
 * dashed line at tau_c; logarithmic viscosity axis. */
static int write_plots(const char *dir, const char *name, const table *tb,
                       const bc_rheology_fit_result *r)
{
    double t_max = 0, mu_min = INFINITY;
    for (int i = 0; i < tb->count; i++) {
        t_max = fmax(t_max, tb->x[i]);
        mu_min = fmin(mu_min, tb->y[i]);
    }
    double t_end = t_max + 0.5 * (r->tau_c - t_max);
    double ct[CURVE_POINTS], cm[CURVE_POINTS];
    for (int k = 0; k < CURVE_POINTS; k++) {
        ct[k] = t_end * k / (CURVE_POINTS - 1);
        cm[k] = fitted(r, ct[k]);
    }
    double vt[2] = {r->tau_c, r->tau_c}, vm[2] = {fmin(mu_min, r->mu0), cm[CURVE_POINTS - 1]};

    char title[128], label[160];
    snprintf(title, sizeof title, "curing rheology of %s", name);
    snprintf(label, sizeof label, "fit: mu0 = %.4g Pa s, tau_c = %.4g s, n = %.4g", r->mu0,
             r->tau_c, r->n);
    bc_plot_def def = bc_plot_def_default();
    def.title = title;
    def.xlabel = "time from mixing t [s]";
    def.ylabel = "viscosity mu [Pa s]";
    def.ylog = 1;
    def.xmin = 0;
    def.xmax = r->tau_c * 1.04;
    bc_plot *p = NULL;
    int s = bc_plot_create(&def, &p);
    if (s == BC_OK)
        s = bc_plot_add(p, tb->x, tb->y, tb->count, "data", BC_PLOT_MARKERS);
    if (s == BC_OK)
        s = bc_plot_add(p, ct, cm, CURVE_POINTS, label, BC_PLOT_LINE);
    if (s == BC_OK)
        s = bc_plot_add(p, vt, vm, 2, "curing time tau_c", BC_PLOT_DASHED);
    const char *names[2] = {"fit.svg", "fit.png"};
    for (int k = 0; k < 2 && s == BC_OK; k++) {
        char tmp[4096], path[4096];
        snprintf(tmp, sizeof tmp, "%s/.%s", dir, names[k]);
        snprintf(path, sizeof path, "%s/%s", dir, names[k]);
        cli_temp_track(tmp);
        if (cli_temp_finish(tmp, path, bc_plot_save(p, tmp)) != CLI_OK) {
            bc_plot_destroy(p);
            return CLI_FAILED;
        }
    }
    bc_plot_destroy(p);
    if (s != BC_OK)
        return cli_error(CLI_FAILED, "plot: %s", bc_last_error());
    return CLI_OK;
}

static int write_json_file(const char *dir, const char *file, const cJSON *obj)
{
    char tmp[4096];
    FILE *f = cli_file_open(dir, file, tmp, sizeof tmp);
    if (!f)
        return CLI_FAILED;
    char *text = bc_json_print(obj);
    fprintf(f, "%s\n", text ? text : "null");
    cJSON_free(text);
    return cli_file_commit(f, dir, file, tmp);
}

static cJSON *input_json(const char *path, const char *name, const char *base, const table *tb,
                         const bc_rheology_fit_def *def)
{
    cJSON *in = cJSON_CreateObject();
    cJSON_AddStringToObject(in, "table", path);
    cJSON_AddStringToObject(in, "name", name);
    if (base)
        cJSON_AddStringToObject(in, "base", base);
    cJSON_AddStringToObject(in, "time_column", tb->x_column);
    cJSON_AddStringToObject(in, "viscosity_column", tb->y_column);
    bc_json_add(in, "time_s", cJSON_CreateDoubleArray(tb->x, tb->count));
    bc_json_add(in, "viscosity_Pa_s", cJSON_CreateDoubleArray(tb->y, tb->count));
    cJSON *fit = cJSON_AddObjectToObject(in, "fit");
    cJSON_AddNumberToObject(fit, "tau_c_guess", def->tau_c_guess);
    cJSON_AddNumberToObject(fit, "n_guess", def->n_guess);
    cJSON_AddNumberToObject(fit, "max_iterations", def->max_iterations);
    cJSON_AddNumberToObject(fit, "tolerance", def->tolerance);
    return in;
}

static int write_outputs(const char *dir, int argc, char **argv, const char *path, const char *name,
                         const char *base, const table *tb, const bc_rheology_fit_def *def,
                         const bc_rheology_fit_result *r, const cJSON *result)
{
    int s = cli_make_dir(dir);
    if (s)
        return s;
    if ((s = write_csv(dir, tb, r)) || (s = write_plots(dir, name, tb, r)))
        return s;
    cJSON *mat = cJSON_GetObjectItemCaseSensitive(result, "material");
    if ((s = write_json_file(dir, "material.json", mat)))
        return s;
    return cli_write_run_json(dir, argc, argv, input_json(path, name, base, tb, def),
                              cJSON_Duplicate(result, 1));
}

typedef struct options {
    const char *path;
    const char *out;
    const char *name;
    const char *base;
    cli_format format;
    bool help;
} options;

static int parse_options(int argc, char **argv, options *o)
{
    for (int i = 1; i < argc; i++) {
        const char *v;
        bool missing = false;
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            o->help = true;
            return CLI_OK;
        } else if (cli_option(argc, argv, &i, "--format", &v, &missing)) {
            if (missing)
                return cli_error(CLI_BAD_INPUT, "--format needs a value (table, json, csv)");
            int s = cli_parse_format(v, &o->format);
            if (s)
                return s;
        } else if (cli_option(argc, argv, &i, "--out", &v, &missing)) {
            if (missing || !v[0])
                return cli_error(CLI_BAD_INPUT, "--out needs a directory");
            o->out = v;
        } else if (cli_option(argc, argv, &i, "--name", &v, &missing)) {
            if (missing || !v[0])
                return cli_error(CLI_BAD_INPUT, "--name needs a material name");
            if (strlen(v) >= BC_MATERIAL_NAME_SIZE)
                return cli_error(CLI_BAD_INPUT, "--name '%s': %zu characters, at most %d", v,
                                 strlen(v), BC_MATERIAL_NAME_SIZE - 1);
            o->name = v;
        } else if (cli_option(argc, argv, &i, "--base", &v, &missing)) {
            if (missing)
                return cli_error(CLI_BAD_INPUT, "--base needs a built-in material name");
            bc_material m;
            if (bc_material_find(v, &m) != BC_OK)
                return cli_error(CLI_BAD_INPUT, "--base: %s", bc_last_error());
            o->base = v;
        } else {
            int s = cli_table_argument("fit-rheology", argv[i], &o->path);
            if (s)
                return s;
        }
    }
    if (!o->path)
        return cli_error(CLI_BAD_INPUT, "fit-rheology: no table given (see --help)");
    return CLI_OK;
}

int bc_cmd_fit_rheology(int argc, char **argv)
{
    options o = {0};
    o.format = CLI_TABLE;
    int s = parse_options(argc, argv, &o);
    if (s)
        return s;
    if (o.help) {
        usage(stdout);
        return CLI_OK;
    }

    if (o.out && (s = cli_out_dir_ready(o.out)))
        return s;
    table tb = {0};
    s = cli_read_table(NULL, o.path, &cli_rheology_time, &cli_rheology_viscosity, &tb);
    char name[BC_MATERIAL_NAME_SIZE];
    if (o.name)
        snprintf(name, sizeof name, "%s", o.name);
    else
        default_name(o.path, name, sizeof name);

    bc_rheology_fit_def def = bc_rheology_fit_def_default();
    bc_rheology_fit_result r;
    if (s == CLI_OK) {
        int fs = bc_rheology_fit(tb.x, tb.y, tb.count, &def, &r);
        if (fs != BC_OK)
            s = cli_error(fs == BC_ERR_INVALID ? CLI_BAD_INPUT : CLI_FAILED, "%s: %s", o.path,
                          bc_last_error());
    }
    if (s != CLI_OK) {
        cli_table_free(&tb);
        return s;
    }

    cJSON *result = bc_rheology_fit_tree(name, o.base, tb.x, tb.count, &r);
    if (o.format == CLI_JSON) {
        char *text = bc_rheology_fit_json(name, o.base, tb.x, tb.count, &r);
        if (text)
            printf("%s\n", text);
        else
            s = cli_error(CLI_FAILED, "%s", bc_last_error());
        bc_io_free(text);
    } else if (o.format == CLI_CSV) {
        printf("mu0_Pa_s,mu0_se_Pa_s,tau_c_s,tau_c_se_s,n,n_se,rms_log_residual,points,"
               "iterations\n");
        printf("%.10g,%.6g,%.10g,%.6g,%.10g,%.6g,%.6g,%d,%d\n", r.mu0, r.mu0_se, r.tau_c,
               r.tau_c_se, r.n, r.n_se, r.rms_log_residual, r.points, r.iterations);
    } else {
        print_table(o.path, name, o.base, &r);
    }
    if (o.out)
        s = write_outputs(o.out, argc, argv, o.path, name, o.base, &tb, &def, &r, result);
    cJSON_Delete(result);
    cli_table_free(&tb);
    return s;
}
