/* bubblecast figures: the modelling side of the paper's Figs. 2b, 2c, 2d, 3b, 3d, 4d, 4e
 * and 4f (Jones et al. 2021) with its parameters, each as a plot (SVG, PNG) and its data
 * (CSV with units), and figures.json with the numbers docs/figures.md compares with the
 * paper. Every figure calls the library: the cast figures its closed forms and casts, the
 * inflation and rod figures the bend and rod experiments (exp_bend.h, exp_rod.h) defined as
 * the bend and rod commands define them from their options, so they show what those
 * commands give. */
#include "cli.h"
#include "commands.h"

#include "io/result_rod.h"

#include "bubblecast/cast.h"
#include "bubblecast/exp_bend.h"
#include "bubblecast/exp_rod.h"
#include "bubblecast/inflate.h"
#include "bubblecast/io.h"
#include "bubblecast/material.h"
#include "bubblecast/plot.h"

#include <cjson/cJSON.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

static void usage(FILE *out)
{
    fprintf(out, "usage: bubblecast figures [--out DIR] [--only LIST] [--progress MODE]\n\n"
                 "The modelling side of the paper's figures, with the paper's parameters: each\n"
                 "figure as DIR/figNN.svg and .png with its data DIR/figNN.csv (a unit suffix\n"
                 "on each column's name), and DIR/figures.json with the numbers that\n"
                 "docs/figures.md compares with the paper.\n\n"
                 "  2b  Bretherton's film h_i/R against Ca (Eq. 1, beta = 2.65)\n"
                 "  2c  the wall h(psi) of VPS-32 casts, tau_w = 300 s, R = 1.6, 2.4, 3.2 mm\n"
                 "  2d  the membrane h_f against the waiting time (Eq. 2), R = 2.4 mm, with the\n"
                 "      95%% band of the material's scatter; and along a meter-long sample\n"
                 "  3b  kappa R^2/h_f against P R/(G h_f): the scaling law (Eq. 3), the energy\n"
                 "      model and the FEM, VPS-16, R = 1.6 mm, h_f = 130, 165, 273 um\n"
                 "  3d  the blocking force F L^2/B against kappa_n L: linear and elastica\n"
                 "  4d  the hanging muscle's contraction l/L against P, VPS-16, R = 1.6 mm,\n"
                 "      L = 320 mm, h_f = 0.14, 0.17, 0.22 mm\n"
                 "  4e  the same against the scaling law's pressure group (P/G)(R/h_f)^((a-1)/a)\n"
                 "  4f  force against elongation of the 0.17 mm muscle at 20, 24, 28 kPa\n\n"
                 "  --out DIR        output directory (default out/figures)\n"
                 "  --only LIST      some of them, e.g. 2b,3d (default all)\n"
                 "  --progress MODE  auto (default), json or none: a line per figure on stderr\n");
}

/* ---- Tables: long-format CSV, a series name then the figure's columns -------------- */

#define TABLE_COLS 4

typedef struct table {
    const char *header; ///< "series,x_unit,y_unit" (units as the other tables name them)
    int cols;           ///< numeric columns
    int rows, cap;
    char (*series)[40];
    double *v;
} table;

static int table_add(table *t, const char *series, const double *row)
{
    if (t->rows == t->cap) {
        int cap = t->cap ? 2 * t->cap : 256;
        void *s = realloc(t->series, (size_t)cap * sizeof *t->series);
        if (!s)
            return cli_error(CLI_FAILED, "out of memory for a figure's table");
        t->series = s;
        double *v = realloc(t->v, (size_t)cap * TABLE_COLS * sizeof(double));
        if (!v)
            return cli_error(CLI_FAILED, "out of memory for a figure's table");
        t->v = v;
        t->cap = cap;
    }
    snprintf(t->series[t->rows], sizeof t->series[0], "%s", series);
    memcpy(t->v + (size_t)t->rows * TABLE_COLS, row, (size_t)t->cols * sizeof(double));
    t->rows++;
    return CLI_OK;
}

/* n rows of a series from columns x, y (and z when cols is 3). */
static int table_series(table *t, const char *series, const double *x, const double *y,
                        const double *z, int n)
{
    for (int i = 0; i < n; i++) {
        double row[TABLE_COLS] = {x[i], y[i], z ? z[i] : NAN, NAN};
        if (table_add(t, series, row) != CLI_OK)
            return CLI_FAILED;
    }
    return CLI_OK;
}

static void table_writer(FILE *f, const void *ctx)
{
    const table *t = ctx;
    fprintf(f, "%s\n", t->header);
    for (int r = 0; r < t->rows; r++) {
        fprintf(f, "%s", t->series[r]);
        for (int c = 0; c < t->cols; c++) {
            double v = t->v[(size_t)r * TABLE_COLS + c];
            if (isfinite(v))
                fprintf(f, ",%.17g", v);
            else
                fprintf(f, ",");
        }
        fprintf(f, "\n");
    }
}

static void table_free(table *t)
{
    free(t->series);
    free(t->v);
}

/* ---- Each figure: its plot, its table, its entry in figures.json ------------------- */

typedef struct figure {
    const char *dir;
    const char *id; ///< "2b"
    cJSON *entry;   ///< its object in figures.json
    cJSON *checks;  ///< the numbers to compare with the paper
    table t;
    bc_plot *plot;
} figure;

static int figure_begin(figure *g, const char *dir, const char *id, const char *what,
                        const char *header, int cols, const bc_plot_def *pd)
{
    memset(g, 0, sizeof *g);
    g->dir = dir;
    g->id = id;
    g->entry = cJSON_CreateObject();
    cJSON_AddStringToObject(g->entry, "figure", id);
    cJSON_AddStringToObject(g->entry, "shows", what);
    g->checks = cJSON_AddObjectToObject(g->entry, "checks");
    g->t.header = header;
    g->t.cols = cols;
    if (bc_plot_create(pd, &g->plot) != BC_OK)
        return cli_error(CLI_FAILED, "figure %s: %s", id, bc_last_error());
    return CLI_OK;
}

/* A curve on the plot and in the table. */
static int figure_curve(figure *g, const char *series, const char *label, const double *x,
                        const double *y, int n, bc_plot_style style, int color)
{
    if (bc_plot_add_colored(g->plot, x, y, n, label, style, color) != BC_OK)
        return cli_error(CLI_FAILED, "figure %s: %s", g->id, bc_last_error());
    return table_series(&g->t, series, x, y, NULL, n) == CLI_OK
               ? CLI_OK
               : cli_error(CLI_FAILED, "figure %s: out of memory", g->id);
}

/* A band between lo and hi, shaded on the plot, its bounds in the table as the series
 * band_2.5 and band_97.5. */
static int figure_band(figure *g, const char *label, const double *x, const double *lo,
                       const double *hi, int n, int color)
{
    if (bc_plot_add_band(g->plot, x, lo, hi, n, label, color) != BC_OK)
        return cli_error(CLI_FAILED, "figure %s: %s", g->id, bc_last_error());
    return table_series(&g->t, "band_2.5", x, lo, NULL, n) == CLI_OK &&
                   table_series(&g->t, "band_97.5", x, hi, NULL, n) == CLI_OK
               ? CLI_OK
               : cli_error(CLI_FAILED, "figure %s: out of memory", g->id);
}

/* Write the plot and the table, and hand the entry to the summary. */
static int figure_end(figure *g, cJSON *summary, int status)
{
    char name[32];
    snprintf(name, sizeof name, "fig%s", g->id);
    if (status == CLI_OK)
        status = cli_save_plot(g->plot, g->dir, name);
    if (status == CLI_OK) {
        char csv[40];
        snprintf(csv, sizeof csv, "%s.csv", name);
        status = cli_write_text(g->dir, csv, table_writer, &g->t);
        cJSON *files = cJSON_AddArrayToObject(g->entry, "files");
        const char *ext[] = {"svg", "png", "csv"};
        for (int k = 0; k < 3; k++) {
            char f[48];
            snprintf(f, sizeof f, "%s.%s", name, ext[k]);
            cli_json_push(files, cJSON_CreateString(f));
        }
    }
    cJSON_AddStringToObject(g->entry, "status", status == CLI_OK ? "ok" : "failed");
    cli_json_push(summary, g->entry);
    bc_plot_destroy(g->plot);
    table_free(&g->t);
    return status;
}

static void check(figure *g, const char *key, double v)
{
    cli_json_add(g->checks, key, isfinite(v) ? cJSON_CreateNumber(v) : cJSON_CreateNull());
}

/* A plot's definition: its title and axes' labels. */
static bc_plot_def plot_def(const char *title, const char *xlabel, const char *ylabel)
{
    bc_plot_def d = bc_plot_def_default();
    d.title = title;
    d.xlabel = xlabel;
    d.ylabel = ylabel;
    return d;
}

/* ---- The bend and rod experiments, defined as the commands define them ------------- */

/* The paper's parameters in SI, written as the commands' options write them ("0.14mm" is
 * 0.14 * MM): each product is the double its option parses to. */
#define MM  1e-3
#define UM  1e-6
#define KPA 1e3

/* The design of the casting options --material NAME --radius R: the default recipe with
 * that material and radius (free it; NULL, the message printed, if it cannot be made). */
static bc_design *cast_design(const char *id, const char *material, double radius)
{
    bc_design *d = malloc(sizeof *d);
    if (!d) {
        cli_error(CLI_FAILED, "figure %s: out of memory", id);
        return NULL;
    }
    bc_design_init(d);
    if (bc_material_find(material, &d->cast.material) != BC_OK) {
        cli_error(CLI_FAILED, "figure %s: %s", id, bc_last_error());
        free(d);
        return NULL;
    }
    d->cast.radius = radius;
    return d;
}

/* The n values of src into v (up to cap), NaN where one is not finite, as the result's JSON
 * gives them (null); their count. */
static int finite_values(const double *src, int n, double *v, int cap)
{
    int m = 0;
    for (int i = 0; i < n && m < cap; i++)
        v[m++] = isfinite(src[i]) ? src[i] : NAN;
    return m;
}

/* The rod experiment run; NULL, the message printed, if it failed (as the rod command
 * fails: on any status but BC_OK). */
static bc_exp_rod_result *rod_run(const char *id, const char *what, const bc_exp_rod_def *def)
{
    bc_exp_rod_result *r = NULL;
    int st = bc_exp_rod_run(def, NULL, &r);
    if (st != BC_OK || !r) {
        cli_error(CLI_FAILED, "figure %s: %s: %s", id, what,
                  r && r->run.message[0] ? r->run.message : bc_last_error());
        bc_exp_rod_destroy(r);
        return NULL;
    }
    return r;
}

/* The observable key of rod.json ("pressure", "kappa_n", "force", "contraction", ...) at
 * each point of the branch but its folds, as rod.json lists it (NaN where it is not
 * finite), into v up to cap; their count (0 if the scenario has no such observable). */
static int rod_values(const bc_exp_rod_result *r, const char *key, double *v, int cap)
{
    const bc_rod_report *rep = &r->report;
    const bc_rod_column *c = NULL;
    for (int k = 0; k < bc_rod_column_count; k++)
        if (strcmp(bc_rod_columns[k].key, key) == 0)
            c = &bc_rod_columns[k];
    if (!c || !bc_rod_column_has(rep, c, IN_JSON))
        return 0;
    int n = 0;
    for (int i = 0; i < rep->run->count && n < cap; i++) {
        if (rep->run->point[i].fold)
            continue;
        double x = bc_rod_column_value(rep, c, i);
        v[n++] = isfinite(x) ? x : NAN;
    }
    return n;
}

/* The first x where y crosses level, by linear interpolation; NaN if it does not. */
static double crossing(const double *x, const double *y, int n, double level)
{
    for (int i = 1; i < n; i++)
        if ((y[i - 1] - level) * (y[i] - level) <= 0 && y[i] != y[i - 1])
            return x[i - 1] + (x[i] - x[i - 1]) * (level - y[i - 1]) / (y[i] - y[i - 1]);
    return NAN;
}

/* The log-log slope of y against x by least squares over the points with y in [lo, hi]. */
static double loglog_slope(const double *x, const double *y, int n, double lo, double hi)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int m = 0;
    for (int i = 0; i < n; i++)
        if (x[i] > 0 && y[i] >= lo && y[i] <= hi) {
            double a = log(x[i]), b = log(y[i]);
            sx += a, sy += b, sxx += a * a, sxy += a * b;
            m++;
        }
    return m >= 3 ? (m * sxy - sx * sy) / (m * sxx - sx * sx) : NAN;
}

/* ---- Fig. 2b: Eq. 1 --------------------------------------------------------------- */

static int fig_2b(const char *dir, cJSON *summary)
{
    bc_plot_def pd = plot_def("Fig. 2b: the film a bubble leaves (Eq. 1)",
                              "capillary number Ca = mu U / gamma", "h_i / R");
    pd.xlog = pd.ylog = 1;
    pd.ymin = 1e-2;
    pd.ymax = 1;
    figure g;
    int s = figure_begin(&g, dir, "2b", "deposited film h_i/R against Ca, Eq. 1 with beta = 2.65",
                         "series,ca,h_i_over_R", 2, &pd);
    enum { N = 121 };
    double ca[N], eq1[N], bre[N], sat[N];
    const double beta = BC_CAST_BETA_DEFAULT, R = 1; /* h_i/R does not depend on R */
    for (int i = 0; i < N; i++) {
        ca[i] = pow(10, -3 + 5.0 * i / (N - 1));
        eq1[i] = bc_cast_film_thickness(R, ca[i], beta);
        bre[i] = BC_CAST_BRETHERTON * pow(ca[i], 2.0 / 3.0);
        sat[i] = 1 / beta;
    }
    /* PHYSICS.md's values of Eq. 1, three digits */
    const double ca_ref[6] = {1e-3, 1e-2, 0.1, 1, 3, 10};
    const double h_ref[6] = {0.0129, 0.0534, 0.164, 0.294, 0.332, 0.356};
    double worst = 0;
    for (int k = 0; k < 6; k++)
        worst = fmax(worst, fabs(bc_cast_film_thickness(R, ca_ref[k], beta) - h_ref[k]) / h_ref[k]);
    if (s == CLI_OK)
        s = figure_curve(&g, "eq1", "Eq. 1, beta = 2.65", ca, eq1, N, BC_PLOT_LINE, 0);
    if (s == CLI_OK)
        s = figure_curve(&g, "bretherton", "Bretherton, 1.34 Ca^(2/3)", ca, bre, N - 40,
                         BC_PLOT_DASHED, 1);
    if (s == CLI_OK)
        s = figure_curve(&g, "saturation", "saturation, 1/beta", ca, sat, N, BC_PLOT_DASHED, 2);
    if (s == CLI_OK)
        s = figure_curve(&g, "physics_md", "PHYSICS.md values", ca_ref, h_ref, 6, BC_PLOT_MARKERS,
                         3);
    check(&g, "h_i_over_R_at_ca_3", bc_cast_film_thickness(R, 3, beta));
    check(&g, "saturation", 1 / beta);
    check(&g, "largest_relative_difference_from_physics_md", worst);
    return figure_end(&g, summary, s);
}

/* ---- Fig. 2c: the wall of three casts ---------------------------------------------- */

static int fig_2c(const char *dir, cJSON *summary)
{
    bc_plot_def pd = plot_def("Fig. 2c: the wall of VPS-32 casts, tau_w = 300 s",
                              "central angle psi [deg] (0 at the top)", "wall thickness h [mm]");
    figure g;
    int s = figure_begin(&g, dir, "2c",
                         "wall thickness h(psi) of VPS-32 casts, tau_w = 300 s, Ca = 3, "
                         "R = 1.6, 2.4, 3.2 mm: drained film matched to the bath",
                         "series,psi_deg,h_mm", 2, &pd);
    const double radii[3] = {1.6e-3, 2.4e-3, 3.2e-3}, psi_ref[3] = {43, 52, 58};
    bc_cast_result *r = malloc(sizeof *r);
    if (!r)
        s = cli_error(CLI_FAILED, "figure 2c: out of memory");
    double h_f_eq2[3] = {NAN, NAN, NAN};
    cJSON *casts = cJSON_AddArrayToObject(g.checks, "casts");
    for (int k = 0; s == CLI_OK && k < 3; k++) {
        bc_cast_def def = bc_cast_def_default();
        def.radius = radii[k];
        def.wait_time = 300;
        def.profile_points = 361;
        if (bc_cast_run(&def, r) != BC_OK) {
            s = cli_error(CLI_FAILED, "figure 2c: R = %g mm: %s", radii[k] * 1e3, bc_last_error());
            break;
        }
        static double x[BC_PROFILE_MAX_POINTS], y[BC_PROFILE_MAX_POINTS];
        for (int i = 0; i < r->n; i++) {
            x[i] = r->psi[i] * 180 / PI;
            y[i] = r->h[i] * 1e3;
        }
        char series[16], label[48];
        snprintf(series, sizeof series, "R_%.1fmm", radii[k] * 1e3);
        snprintf(label, sizeof label, "R = %.1f mm", radii[k] * 1e3);
        s = figure_curve(&g, series, label, x, y, r->n, BC_PLOT_LINE, k);
        double cx = r->bath.contact_psi * 180 / PI,
               cy = bc_cast_thickness_at(r, r->bath.contact_psi) * 1e3;
        snprintf(series, sizeof series, "contact_%.1fmm", radii[k] * 1e3);
        if (s == CLI_OK)
            s = figure_curve(&g, series, k == 0 ? "film meets bath, psi*" : NULL, &cx, &cy, 1,
                             BC_PLOT_MARKERS, k);
        cJSON *c = cJSON_CreateObject();
        cJSON_AddNumberToObject(c, "radius", radii[k]);
        cJSON_AddNumberToObject(c, "h_i", r->h_i);
        cJSON_AddNumberToObject(c, "h_f", r->h_f);
        cJSON_AddNumberToObject(c, "h_f_eq2", r->h_f_eq2);
        cJSON_AddNumberToObject(c, "contact_psi_deg", cx);
        cJSON_AddNumberToObject(c, "contact_psi_deg_physics_md", psi_ref[k]);
        double hmax = 0;
        for (int i = 0; i < r->n; i++)
            hmax = fmax(hmax, r->h[i]);
        cJSON_AddNumberToObject(c, "max_thickness", hmax);
        cli_json_add(c, "flags", cli_flags_json(r->flags));
        cli_json_push(casts, c);
        h_f_eq2[k] = r->h_f_eq2;
    }
    free(r);
    /* Eq. 2: h_f grows as sqrt(R), whatever the material's values */
    check(&g, "h_f_eq2_ratio_3.2mm_over_1.6mm", h_f_eq2[2] / h_f_eq2[0]);
    return figure_end(&g, summary, s);
}

/* ---- Fig. 2d: the membrane against the waiting time, and along a sample ------------ */

/* The scatter assumed for the band (the paper does not give its own): standard deviations
 * of mu0 (relative), tau_c [s], n, rho (relative) and R [m]. */
static const double k_sd_mu0 = 0.1, k_sd_cure = 20, k_sd_n = 0.1, k_sd_rho = 0.02,
                    k_sd_radius = 0.02e-3;
enum { BAND_SAMPLES = 2000, BAND_ROWS = 64 }; /* rows: abscissae of a band, at most */

/* The 2.5% and 97.5% quantiles of BAND_SAMPLES draws, over the finite ones (sorted in
 * place); NaN when fewer than 40 are finite. */
static void quantiles(double *v, double *lo, double *hi)
{
    int m = 0;
    for (int k = 0; k < BAND_SAMPLES; k++)
        if (isfinite(v[k]))
            v[m++] = v[k];
    *lo = *hi = NAN;
    if (m < 40)
        return;
    gsl_sort(v, 1, (size_t)m);
    *lo = gsl_stats_quantile_from_sorted_data(v, 1, (size_t)m, 0.025);
    *hi = gsl_stats_quantile_from_sorted_data(v, 1, (size_t)m, 0.975);
}

/* A material and a radius drawn from the assumed scatter about m and radius. */
static bc_material draw_material(gsl_rng *rng, const bc_material *m, double radius, double *R)
{
    bc_material q = *m;
    q.mu0 *= 1 + gsl_ran_gaussian(rng, k_sd_mu0);
    q.cure_time += gsl_ran_gaussian(rng, k_sd_cure);
    q.exponent += gsl_ran_gaussian(rng, k_sd_n);
    q.density *= 1 + gsl_ran_gaussian(rng, k_sd_rho);
    *R = radius + gsl_ran_gaussian(rng, k_sd_radius);
    return q;
}

/* The membrane [um] at x [m] along a sample of material q and radius R: the bubble blown at
 * t_inj at the recipe's Ca and pushed at that speed deposits h_i there at t_inj + x/U (the
 * melt's Ca then), and the film drains from tau_w, or from the deposit if later, to the
 * cure (NaN if the bubble arrives after it). */
static double membrane_along(const bc_material *q, double R, const bc_cast_def *def, double t_inj,
                             double tau_w, double x)
{
    double U = def->ca * q->surface_tension / bc_material_viscosity(q, t_inj);
    double td = t_inj + x / U, t0 = fmax(tau_w, td);
    double ca = bc_material_viscosity(q, td) * U / q->surface_tension;
    double h_i = bc_cast_film_thickness(R, ca, def->beta);
    double J = td < q->cure_time ? bc_material_fluidity_integral(q, t0, q->cure_time) : NAN;
    return bc_cast_apex_thickness(R, q->density, def->gravity, J, h_i) * 1e6;
}

static int fig_2d(const char *dir, cJSON *summary)
{
    bc_plot_def pd = plot_def("Fig. 2d: the membrane against the waiting time (Eq. 2), R = 2.4 mm",
                              "waiting time tau_w [s]", "membrane h_f [um]");
    figure g;
    int s = figure_begin(&g, dir, "2d",
                         "membrane h_f against the waiting time, VPS-32, R = 2.4 mm: Eq. 2, the "
                         "drainage with the memory of h_i (Ca = 3), and the 95% band of the "
                         "material's scatter",
                         "series,tau_w_s,h_f_um", 2, &pd);
    bc_cast_def def = bc_cast_def_default();
    def.radius = 2.4e-3;
    const bc_material m = def.material;
    enum { N = 41 };
    double w[N], eq2[N], mem[N], lo[N], hi[N];
    for (int i = 0; i < N; i++)
        w[i] = eq2[i] = mem[i] = lo[i] = hi[i] = NAN;
    double *samples = malloc(sizeof(double) * BAND_SAMPLES * BAND_ROWS);
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    if (!samples || !rng)
        s = cli_error(CLI_FAILED, "figure 2d: out of memory");
    /* the deposited film at Ca = 3 remembered (bubble blown at tau_w) */
    const double h_i = bc_cast_film_thickness(def.radius, def.ca, def.beta);
    for (int i = 0; s == CLI_OK && i < N; i++) {
        w[i] = 600.0 * i / (N - 1);
        if (bc_cast_eq2(&m, def.radius, w[i], def.gravity, &eq2[i]) != BC_OK)
            s = cli_error(CLI_FAILED, "figure 2d: %s", bc_last_error());
        double J = bc_material_fluidity_integral(&m, w[i], m.cure_time);
        mem[i] = bc_cast_apex_thickness(def.radius, m.density, def.gravity, J, h_i) * 1e6;
        eq2[i] *= 1e6;
    }
    if (s == CLI_OK) {
        gsl_rng_set(rng, 1);
        for (int k = 0; k < BAND_SAMPLES; k++) {
            double R, h;
            bc_material q = draw_material(rng, &m, def.radius, &R);
            for (int i = 0; i < N; i++)
                samples[(size_t)i * BAND_SAMPLES + k] =
                    bc_cast_eq2(&q, R, w[i], def.gravity, &h) == BC_OK ? h * 1e6 : NAN;
        }
        for (int i = 0; i < N; i++)
            quantiles(samples + (size_t)i * BAND_SAMPLES, &lo[i], &hi[i]);
    }
    if (s == CLI_OK)
        s = figure_curve(&g, "eq2", "Eq. 2", w, eq2, N, BC_PLOT_LINE, 0);
    if (s == CLI_OK)
        s = figure_curve(&g, "with_memory", "with the memory of h_i (Ca = 3)", w, mem, N,
                         BC_PLOT_LINE, 1);
    if (s == CLI_OK)
        s = figure_band(&g, "95% band of the scatter", w, lo, hi, N, 2);
    check(&g, "h_f_eq2_at_300s", eq2[N / 2]);
    check(&g, "h_f_memory_at_300s", mem[N / 2]);
    check(&g, "band_at_300s_low", lo[N / 2]);
    check(&g, "band_at_300s_high", hi[N / 2]);
    /* h_f ~ (tau_c / (tau_c - tau_w))^((n + 1)/2): the ratio between 0 and 300 s */
    check(&g, "ratio_300s_over_0s", eq2[N / 2] / eq2[0]);
    check(&g, "ratio_predicted", pow(m.cure_time / (m.cure_time - 300), (m.exponent + 1) / 2));
    cJSON *sd = cJSON_AddObjectToObject(g.entry, "scatter");
    cJSON_AddNumberToObject(sd, "mu0_relative", k_sd_mu0);
    cJSON_AddNumberToObject(sd, "cure_time", k_sd_cure);
    cJSON_AddNumberToObject(sd, "exponent", k_sd_n);
    cJSON_AddNumberToObject(sd, "density_relative", k_sd_rho);
    cJSON_AddNumberToObject(sd, "radius", k_sd_radius);
    cJSON_AddNumberToObject(sd, "samples", BAND_SAMPLES);
    s = figure_end(&g, summary, s);

    /* The second reading: h_f along a meter-long sample. The bubble, blown at 60 s at Ca = 3
     * and pushed at that speed, deposits later down the tube, where the melt is thicker (a
     * larger Ca, a thicker h_i); drainage starts at tau_w = 300 s, or at the deposit if later. */
    pd = plot_def("Fig. 2d: the membrane along a meter-long sample, R = 2.4 mm",
                  "position along the sample [m]", "membrane h_f [um]");
    figure g2;
    int s2 = figure_begin(&g2, dir, "2d_sample",
                          "membrane h_f along a 1 m sample, VPS-32, R = 2.4 mm, bubble at 60 s "
                          "and Ca = 3, tau_w = 300 s, with the 95% band",
                          "series,x_m,h_f_um", 2, &pd);
    enum { NX = 51 };
    const double t_inj = 60, tau_w = 300;
    const double U = def.ca * m.surface_tension / bc_material_viscosity(&m, t_inj);
    double x[NX], hx[NX], e2[NX], xlo[NX], xhi[NX];
    double mean = 0, hmin = INFINITY, hmax = 0;
    for (int i = 0; i < NX; i++) {
        x[i] = (double)i / (NX - 1);
        hx[i] = membrane_along(&m, def.radius, &def, t_inj, tau_w, x[i]);
        e2[i] = eq2[N / 2];
        mean += hx[i] / NX;
        hmin = fmin(hmin, hx[i]);
        hmax = fmax(hmax, hx[i]);
    }
    if (s2 == CLI_OK && samples && rng) {
        gsl_rng_set(rng, 2);
        for (int k = 0; k < BAND_SAMPLES; k++) {
            double R;
            bc_material q = draw_material(rng, &m, def.radius, &R);
            for (int i = 0; i < NX; i++)
                samples[(size_t)i * BAND_SAMPLES + k] =
                    membrane_along(&q, R, &def, t_inj, tau_w, x[i]);
        }
        for (int i = 0; i < NX; i++)
            quantiles(samples + (size_t)i * BAND_SAMPLES, &xlo[i], &xhi[i]);
    }
    if (s2 == CLI_OK)
        s2 = figure_curve(&g2, "with_memory", "drainage with the memory of h_i", x, hx, NX,
                          BC_PLOT_LINE, 1);
    if (s2 == CLI_OK)
        s2 = figure_curve(&g2, "eq2", "Eq. 2 (uniform)", x, e2, NX, BC_PLOT_DASHED, 0);
    if (s2 == CLI_OK)
        s2 = figure_band(&g2, "95% band of the scatter", x, xlo, xhi, NX, 2);
    check(&g2, "bubble_speed", U);
    check(&g2, "deposit_time_at_1m", t_inj + 1 / U);
    check(&g2, "mean_h_f", mean);
    check(&g2, "variation_along_the_sample", (hmax - hmin) / mean);
    gsl_rng_free(rng);
    free(samples);
    s2 = figure_end(&g2, summary, s2);
    return s != CLI_OK ? s : s2;
}

/* ---- Fig. 3b: the rescaled curvature ----------------------------------------------- */

static int fig_3b(const char *dir, cJSON *summary)
{
    bc_plot_def pd =
        plot_def("Fig. 3b: rescaled curvature, VPS-16, R = 1.6 mm",
                 "rescaled pressure P R / (G h_f)", "rescaled curvature kappa R^2 / h_f");
    pd.xlog = pd.ylog = 1;
    pd.xmin = 0.1;
    pd.xmax = 3;
    pd.ymin = 1e-4;
    pd.ymax = 10;
    figure g;
    int s = figure_begin(&g, dir, "3b",
                         "kappa R^2/h_f against P R/(G h_f): the scaling law (Eq. 3, C = 0.52, "
                         "alpha = 3.72), the energy model and the cross-section FEM, VPS-16, "
                         "R = 1.6 mm, h_f = 130, 165, 273 um",
                         "series,rescaled_pressure,rescaled_curvature,pressure_Pa", 3, &pd);
    const char *hf[3] = {"130um", "165um", "273um"};
    const double h_f[3] = {130 * UM, 165 * UM, 273 * UM};
    cJSON *runs = cJSON_AddArrayToObject(g.checks, "models");
    double law_x[2] = {NAN, NAN}, law_y[2];
    bc_design *d = s == CLI_OK ? cast_design("3b", "VPS-16", 1.6 * MM) : NULL;
    if (!d)
        s = CLI_FAILED;
    for (int k = 0; s == CLI_OK && k < 3; k++) {
        /* bubblecast bend --material VPS-16 --radius 1.6mm --hf H --model all
         *                 --pressure 0:60kPa:121 */
        bc_exp_bend_def def;
        bc_exp_bend_def_init(&def);
        def.design = d;
        def.section.h_f_target = h_f[k];
        def.models = BC_BEND_SCALING | BC_BEND_ENERGY | BC_BEND_FEM;
        def.pressure_points = 121;
        def.pressure_from = 0;
        def.pressure_to = 60 * KPA;
        bc_exp_bend_result *res = NULL;
        int st = bc_exp_bend_run(&def, NULL, &res);
        if (!res || cli_exit_code(st) != CLI_OK) {
            s = cli_error(CLI_FAILED, "figure 3b: h_f = %s: %s", hf[k], bc_last_error());
            bc_exp_bend_destroy(res);
            break;
        }
        const bc_bend_input *in = &res->input;
        double R = in->radius, G = in->shear_modulus, h = in->h_f;
        static double p[256], x[256], kap[256], y[256];
        int np = finite_values(in->pressure, in->np, p, 256);
        if (np < 2) {
            s = cli_error(CLI_FAILED, "figure 3b: bend gave %d pressures", np);
            bc_exp_bend_destroy(res);
            break;
        }
        for (int i = 0; i < np; i++)
            x[i] = p[i] * R / (G * h);
        const char *model[3] = {"scaling", "energy", "fem"};
        for (int mdl = 0; s == CLI_OK && mdl < 3; mdl++) {
            const bc_bend_curve *c = &res->bend.curve[mdl]; /* scaling, energy, fem */
            int n = c->ran && c->kappa ? finite_values(c->kappa, c->points, kap, 256) : 0;
            if (n > np)
                n = np; /* a curve has at most the pressures' points */
            for (int i = 0; i < n; i++)
                y[i] = kap[i] * R * R / h;
            char series[32], label[64];
            snprintf(series, sizeof series, "%s_%s", model[mdl], hf[k]);
            if (mdl == 0) {
                /* the law is one line in these axes: drawn once, tabulated for each h_f */
                if (k == 0) {
                    law_x[0] = x[1], law_x[1] = x[np - 1];
                    law_y[0] = y[1], law_y[1] = y[np - 1];
                }
                s = table_series(&g.t, series, x, y, p, n) == CLI_OK ? CLI_OK : CLI_FAILED;
                continue;
            }
            snprintf(label, sizeof label, "%s, h_f = %s", mdl == 1 ? "energy" : "FEM", hf[k]);
            if (bc_plot_add_colored(g.plot, x, y, n, label,
                                    mdl == 1 ? BC_PLOT_LINE : BC_PLOT_MARKERS, k) != BC_OK ||
                table_series(&g.t, series, x, y, p, n) != CLI_OK)
                s = cli_error(CLI_FAILED, "figure 3b: %s", bc_last_error());
            cJSON *e = cJSON_CreateObject();
            cJSON_AddStringToObject(e, "h_f", hf[k]);
            cJSON_AddStringToObject(e, "model", model[mdl]);
            double plim = c->has_limit ? c->limit_pressure : NAN,
                   klim = c->has_limit ? c->limit_kappa : NAN;
            cJSON_AddNumberToObject(e, "limit_pressure", plim);
            cJSON_AddNumberToObject(e, "limit_kappa_R", klim * R);
            cJSON_AddNumberToObject(e, "limit_rescaled_pressure", plim * R / (G * h));
            /* the exponent over the fitted range's start, kappa R in [1e-2, 0.1] */
            static double kr[256];
            for (int i = 0; i < n; i++)
                kr[i] = kap[i] * R;
            cJSON_AddNumberToObject(e, "exponent", loglog_slope(x, kr, n, 1e-2, 0.1));
            /* the prefactor C of kappa R^2/h_f = C p^3.72 at p = 1, by interpolation */
            double at1 = NAN;
            for (int i = 1; i < n; i++)
                if (x[i - 1] <= 1 && x[i] >= 1)
                    at1 = y[i - 1] + (y[i] - y[i - 1]) * (1 - x[i - 1]) / (x[i] - x[i - 1]);
            cJSON_AddNumberToObject(e, "rescaled_curvature_at_p_1", at1);
            cli_json_push(runs, e);
        }
        bc_exp_bend_destroy(res);
    }
    free(d);
    if (s == CLI_OK &&
        bc_plot_add_colored(g.plot, law_x, law_y, 2, "Eq. 3, C = 0.52", BC_PLOT_DASHED, 4) != BC_OK)
        s = cli_error(CLI_FAILED, "figure 3b: %s", bc_last_error());
    check(&g, "law_exponent", 3.72);
    check(&g, "law_prefactor", 0.52);
    return figure_end(&g, summary, s);
}

/* ---- Fig. 3d: the blocking force --------------------------------------------------- */

static int fig_3d(const char *dir, cJSON *summary)
{
    bc_plot_def pd = plot_def("Fig. 3d: blocking force", "natural curvature kappa_n L",
                              "blocking force F L^2 / B");
    figure g;
    int s = figure_begin(&g, dir, "3d",
                         "blocking force F L^2/B against kappa_n L of a cantilever whose tip "
                         "rests on a plate at its height: linear beam 3/2 kappa_n L and the "
                         "elastica (the rod engine, planar)",
                         "series,kappa_n_L,F_L2_over_B", 2, &pd);
    /* bubblecast rod --scenario block --length 1m --bending-stiffness 1
     *                --natural-curvature 0:3.65:74 --planar */
    bc_exp_rod_def def;
    bc_exp_rod_def_init(&def);
    def.scenario = BC_SCENARIO_BLOCK;
    def.length = 1;
    def.bending_stiffness = 1;
    def.curvature_points = 74;
    def.curvature_from = 0;
    def.curvature_to = 3.65;
    def.planar = true;
    bc_exp_rod_result *res = s == CLI_OK ? rod_run("3d", "the blocked cantilever", &def) : NULL;
    if (!res)
        s = CLI_FAILED;
    static double k[128], f[128], lin[128];
    int n = res ? rod_values(res, "kappa_n", k, 128) : 0;
    if (res &&
        (rod_values(res, "force", f, 128) != n || rod_values(res, "force_linear", lin, 128) != n)) {
        s = cli_error(CLI_FAILED, "figure 3d: the forces do not match the curvatures");
        n = 0;
    }
    /* PHYSICS.md's elastica */
    const double k_ref[5] = {0.45, 1.25, 2.05, 2.85, 3.65};
    const double f_ref[5] = {0.676, 1.890, 3.143, 4.467, 5.906};
    double worst = 0;
    for (int r = 0; r < 5; r++) {
        double fi = NAN;
        for (int i = 0; i < n; i++)
            if (fabs(k[i] - k_ref[r]) < 1e-9)
                fi = f[i];
        worst = isfinite(fi) && isfinite(worst) ? fmax(worst, fabs(fi - f_ref[r])) : NAN;
    }
    if (s == CLI_OK)
        s = figure_curve(&g, "linear", "linear beam, 3/2 kappa_n L", k, lin, n, BC_PLOT_LINE, 5);
    if (s == CLI_OK)
        s = figure_curve(&g, "elastica", "elastica (rod)", k, f, n, BC_PLOT_DASHED, 1);
    if (s == CLI_OK)
        s = figure_curve(&g, "physics_md", "PHYSICS.md elastica", k_ref, f_ref, 5, BC_PLOT_MARKERS,
                         0);
    check(&g, "force_at_3.65", n ? f[n - 1] : NAN);
    check(&g, "linear_at_3.65", n ? lin[n - 1] : NAN);
    check(&g, "largest_difference_from_physics_md", worst);
    bc_exp_rod_destroy(res);
    return figure_end(&g, summary, s);
}

/* ---- Figs. 4d, 4e: the hanging muscles; 4f: pulling one ------------------------------ */

#define HANG_POINTS 512

typedef struct hang_curve {
    double h_f, R, G;
    int n;
    double p[HANG_POINTS], c[HANG_POINTS];
} hang_curve;

static int hang_runs(hang_curve *hc)
{
    const char *what[3] = {"h_f = 0.14mm", "h_f = 0.17mm", "h_f = 0.22mm"};
    const double h_f[3] = {0.14 * MM, 0.17 * MM, 0.22 * MM};
    bc_design *d = cast_design("4d", "VPS-16", 1.6 * MM);
    if (!d)
        return CLI_FAILED;
    int s = CLI_OK;
    for (int k = 0; s == CLI_OK && k < 3; k++) {
        /* bubblecast rod --scenario hang --material VPS-16 --radius 1.6mm --hf H
         *                --length 320mm --mode sweep --pressure 0:34kPa:69 */
        bc_exp_rod_def def;
        bc_exp_rod_def_init(&def);
        def.design = d;
        def.section.h_f_target = h_f[k];
        def.scenario = BC_SCENARIO_HANG;
        def.mode = BC_ROD_MODE_SWEEP;
        def.length = 320 * MM;
        def.pressure_points = 69;
        def.pressure_from = 0;
        def.pressure_to = 34 * KPA;
        bc_exp_rod_result *r = rod_run("4d", what[k], &def);
        if (!r) {
            s = CLI_FAILED;
            break;
        }
        hc[k].h_f = r->input.h_f;
        hc[k].R = r->input.radius;
        hc[k].G = r->input.shear_modulus;
        hc[k].n = rod_values(r, "pressure", hc[k].p, HANG_POINTS);
        rod_values(r, "contraction", hc[k].c, HANG_POINTS);
        bc_exp_rod_destroy(r);
    }
    free(d);
    return s;
}

static int fig_4de(const char *dir, cJSON *summary, int want_d, int want_e)
{
    static hang_curve hc[3];
    int s = hang_runs(hc);
    int result = s;
    for (int which = 0; which < 2; which++) {
        if (!(which == 0 ? want_d : want_e))
            continue;
        bc_plot_def pd = bc_plot_def_default();
        pd.title = which == 0 ? "Fig. 4d: hanging muscles, VPS-16, R = 1.6 mm, L = 320 mm"
                              : "Fig. 4e: the same against the scaling law's pressure group";
        pd.xlabel = which == 0 ? "pressure P [kPa]" : "(P / G) (R / h_f)^((alpha - 1) / alpha)";
        pd.ylabel = "contraction l / L";
        pd.ymin = 0;
        pd.ymax = 1.05;
        figure g;
        int sf = figure_begin(
            &g, dir, which == 0 ? "4d" : "4e",
            which == 0 ? "contraction l/L (clamp to tip over L) of a muscle hanging under its "
                         "weight against P, quasi-static loading with self-contact, VPS-16, "
                         "R = 1.6 mm, L = 320 mm, h_f = 0.14, 0.17, 0.22 mm"
                       : "the same against the scaling law's group (P/G)(R/h_f)^((alpha-1)/"
                         "alpha), alpha = 3.72, in which kappa_n R is one function for every h_f",
            which == 0 ? "series,pressure_kPa,l_over_L" : "series,law_pressure_group,l_over_L", 2,
            &pd);
        if (s != CLI_OK)
            sf = s;
        double cross[3] = {NAN, NAN, NAN}, cross_pr[3] = {NAN, NAN, NAN}, least[3];
        cJSON *per = cJSON_AddArrayToObject(g.checks, "muscles");
        for (int k = 0; sf == CLI_OK && k < 3; k++) {
            static double x[HANG_POINTS], xr[HANG_POINTS];
            const double a = 3.72;
            least[k] = INFINITY;
            for (int i = 0; i < hc[k].n; i++) {
                x[i] = which == 0 ? hc[k].p[i] * 1e-3
                                  : hc[k].p[i] / hc[k].G * pow(hc[k].R / hc[k].h_f, (a - 1) / a);
                xr[i] = hc[k].p[i] * hc[k].R / (hc[k].G * hc[k].h_f);
                least[k] = fmin(least[k], hc[k].c[i]);
            }
            char series[24], label[32];
            snprintf(series, sizeof series, "h_f_%.2fmm", hc[k].h_f * 1e3);
            snprintf(label, sizeof label, "h_f = %.2f mm", hc[k].h_f * 1e3);
            sf = figure_curve(&g, series, label, x, hc[k].c, hc[k].n, BC_PLOT_LINE_MARKERS, k);
            cross[k] = crossing(x, hc[k].c, hc[k].n, 0.5);
            cross_pr[k] = crossing(xr, hc[k].c, hc[k].n, 0.5);
            cJSON *e = cJSON_CreateObject();
            cJSON_AddNumberToObject(e, "h_f", hc[k].h_f);
            cJSON_AddNumberToObject(
                e, which == 0 ? "half_contraction_pressure_kPa" : "half_contraction_group",
                cross[k]);
            cJSON_AddNumberToObject(e, "half_contraction_PR_over_Gh_f", cross_pr[k]);
            cJSON_AddNumberToObject(e, "least_l_over_L", least[k]);
            cJSON_AddItemToArray(per, e);
        }
        if (which == 1) {
            /* the collapse: the spread of the half-contraction point in either group */
            double lo = fmin(cross[0], fmin(cross[1], cross[2]));
            double hi = fmax(cross[0], fmax(cross[1], cross[2]));
            double lo2 = fmin(cross_pr[0], fmin(cross_pr[1], cross_pr[2]));
            double hi2 = fmax(cross_pr[0], fmax(cross_pr[1], cross_pr[2]));
            check(&g, "spread_in_the_law_group", (hi - lo) / (0.5 * (hi + lo)));
            check(&g, "spread_in_PR_over_Gh_f", (hi2 - lo2) / (0.5 * (hi2 + lo2)));
        }
        check(&g, "least_l_over_L_paper", 0.2);
        int e = figure_end(&g, summary, sf);
        if (result == CLI_OK)
            result = e;
    }
    return result;
}

static int fig_4f(const char *dir, cJSON *summary)
{
    bc_plot_def pd = plot_def("Fig. 4f: pulling the hanging muscle, h_f = 0.17 mm",
                              "elongation from the hanging state [mm]", "force [mN]");
    figure g;
    int s = figure_begin(&g, dir, "4f",
                         "force against elongation of the hanging 0.17 mm muscle pulled down at "
                         "its end at fixed pressures 20, 24, 28 kPa (from its hanging state to "
                         "90% of the slack)",
                         "series,elongation_mm,force_mN", 2, &pd);
    const char *pressures[3] = {"20kPa", "24kPa", "28kPa"};
    const double pressure[3] = {20 * KPA, 24 * KPA, 28 * KPA};
    cJSON *per = cJSON_AddArrayToObject(g.checks, "pressures");
    bc_design *d = s == CLI_OK ? cast_design("4f", "VPS-16", 1.6 * MM) : NULL;
    if (!d)
        s = CLI_FAILED;
    for (int k = 0; s == CLI_OK && k < 3; k++) {
        /* bubblecast rod --scenario pull --material VPS-16 --radius 1.6mm --hf 0.17mm
         *                --length 320mm --pressure P */
        bc_exp_rod_def def;
        bc_exp_rod_def_init(&def);
        def.design = d;
        def.section.h_f_target = 0.17 * MM;
        def.scenario = BC_SCENARIO_PULL;
        def.length = 320 * MM;
        def.pressure_points = 1;
        def.pressure_from = def.pressure_to = pressure[k];
        bc_exp_rod_result *r = rod_run("4f", pressures[k], &def);
        if (!r) {
            s = CLI_FAILED;
            break;
        }
        static double e[128], f[128];
        int n = rod_values(r, "elongation", e, 128);
        if (rod_values(r, "force", f, 128) != n || n < 2) {
            s = cli_error(CLI_FAILED, "figure 4f: %s: the forces do not match the elongations",
                          pressures[k]);
            bc_exp_rod_destroy(r);
            break;
        }
        for (int i = 0; i < n; i++) {
            e[i] *= 1e3;
            f[i] *= 1e3;
        }
        char series[16], label[24];
        snprintf(series, sizeof series, "P_%s", pressures[k]);
        snprintf(label, sizeof label, "P = %s", pressures[k]);
        s = figure_curve(&g, series, label, e, f, n, BC_PLOT_LINE, k);
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "pressure", pressures[k]);
        cJSON_AddNumberToObject(o, "initial_stiffness_N_per_m", n > 1 ? f[1] / e[1] : NAN);
        cJSON_AddNumberToObject(o, "largest_elongation_mm", n ? e[n - 1] : NAN);
        cJSON_AddNumberToObject(o, "largest_force_mN", n ? f[n - 1] : NAN);
        cli_json_push(per, o);
        bc_exp_rod_destroy(r);
    }
    free(d);
    return figure_end(&g, summary, s);
}

/* ---- The command ------------------------------------------------------------------- */

static const char *const k_ids[] = {"2b", "2c", "2d", "3b", "3d", "4d", "4e", "4f"};
enum { FIGS = 8 };

int bc_cmd_figures(int argc, char **argv)
{
    const char *out = "out/figures", *only = NULL;
    if (cli_help_asked(argc, argv)) {
        usage(stdout);
        return CLI_OK;
    }
    for (int i = 1; i < argc; i++) {
        const char *v;
        bool missing;
        if (cli_option(argc, argv, &i, "--out", &v, &missing)) {
            if (missing || !v[0])
                return cli_error(CLI_BAD_INPUT, "--out needs a directory name");
            out = v;
        } else if (cli_option(argc, argv, &i, "--only", &v, &missing)) {
            if (missing)
                return cli_error(CLI_BAD_INPUT, "--only: a value is needed (2b, 2c, 2d, 3b, 3d, "
                                                "4d, 4e, 4f, comma-separated)");
            only = v;
        } else if (cli_option(argc, argv, &i, "--progress", &v, &missing)) {
            if (missing)
                return cli_error(CLI_BAD_INPUT,
                                 "--progress: a value is needed (auto, json or none)");
            if (cli_progress_parse(v) != CLI_OK)
                return CLI_BAD_INPUT;
        } else {
            return cli_error(CLI_BAD_INPUT, "figures: unknown option '%s' (see --help)", argv[i]);
        }
    }
    int want[FIGS], count = 0;
    for (int k = 0; k < FIGS; k++)
        want[k] = only == NULL;
    if (only) {
        char buf[256];
        snprintf(buf, sizeof buf, "%s", only);
        size_t len = strlen(buf);
        if (len == 0 || buf[0] == ',' || buf[len - 1] == ',' || strstr(buf, ",,"))
            return cli_error(CLI_BAD_INPUT,
                             "--only '%s': an empty name in the list (names separated by "
                             "commas: 2b, 2c, 2d, 3b, 3d, 4d, 4e, 4f)",
                             only);
        for (char *t = strtok(buf, ","); t; t = strtok(NULL, ",")) {
            int found = -1;
            for (int k = 0; k < FIGS; k++)
                if (strcmp(t, k_ids[k]) == 0)
                    found = k;
            if (found < 0)
                return cli_error(CLI_BAD_INPUT,
                                 "--only %s: unknown figure '%s' (2b, 2c, 2d, 3b, 3d, 4d, 4e, 4f)",
                                 only, t);
            if (want[found])
                return cli_error(CLI_BAD_INPUT, "--only %s: figure '%s' named twice", only, t);
            want[found] = 1;
        }
    }
    for (int k = 0; k < FIGS; k++)
        count += want[k];
    int ready = cli_out_dir_ready(out);
    if (ready)
        return ready;
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "tool", "bubblecast figures");
    cJSON_AddStringToObject(root, "version", BC_VERSION_STRING);
    cJSON_AddStringToObject(root, "paper",
                            "Jones, Jambon-Puillet, Marthelot & Brun, Bubble casting soft "
                            "robotics, Nature 599, 229-233 (2021)");
    cJSON *figs = cJSON_AddArrayToObject(root, "figures");
    int status = CLI_OK, done = 0;
    for (int k = 0; k < FIGS; k++) {
        if (!want[k] || (k == 6 && want[5]))
            continue; /* 4e comes with 4d when both are asked for */
        cli_progress("figures", done, count);
        int s;
        switch (k) {
        case 0:
            s = fig_2b(out, figs);
            break;
        case 1:
            s = fig_2c(out, figs);
            break;
        case 2:
            s = fig_2d(out, figs);
            break;
        case 3:
            s = fig_3b(out, figs);
            break;
        case 4:
            s = fig_3d(out, figs);
            break;
        case 5:
            s = fig_4de(out, figs, 1, want[6]);
            break;
        case 6:
            s = fig_4de(out, figs, 0, 1);
            break;
        default:
            s = fig_4f(out, figs);
            break;
        }
        done += (k == 5 && want[6]) ? 2 : 1;
        if (s != CLI_OK)
            status = CLI_FAILED;
    }
    cli_progress("figures", count, count);
    if (cli_write_json(out, "figures.json", root) != CLI_OK)
        status = CLI_FAILED;
    cJSON_Delete(root);
    if (status == CLI_OK)
        printf("bubblecast figures: %d figures -> %s (figures.json, figNN.svg/png/csv)\n", count,
               out);
    else
        fprintf(stderr, "bubblecast figures: some figures failed (figures.json says which)\n");
    return status;
}
