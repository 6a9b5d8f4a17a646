/* What the rod command prints and writes: JSON, CSV and a table of the traced branch, the
 * plots of its observable (stable and unstable parts and the folds told apart), pictures
 * of the rod's shapes, and the centerlines as VTK polylines with a ParaView series file. */
#include "rod_scenarios.h"

#include "bubblecast/plot.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- the observables ------------------------------------------------------------------- */

typedef double (*getter)(const rod_report *r, const bc_rod_point *p, double pressure);

static double get_pressure(const rod_report *r, const bc_rod_point *p, double pressure)
{
    (void)r;
    (void)p;
    return pressure;
}
static double get_kappa(const rod_report *r, const bc_rod_point *p, double pressure)
{
    (void)r;
    (void)pressure;
    return p->kappa_n;
}
static double get_elongation(const rod_report *r, const bc_rod_point *p, double pressure)
{
    (void)r;
    (void)pressure;
    return p->param;
}
static double get_tip_x(const rod_report *r, const bc_rod_point *p, double pressure)
{
    (void)r;
    (void)pressure;
    return p->tip[0];
}
static double get_tip_y(const rod_report *r, const bc_rod_point *p, double pressure)
{
    (void)r;
    (void)pressure;
    return p->tip[1];
}
static double get_tip_z(const rod_report *r, const bc_rod_point *p, double pressure)
{
    (void)r;
    (void)pressure;
    return p->tip[2];
}
static double get_tip_angle(const rod_report *r, const bc_rod_point *p, double pressure)
{
    (void)r;
    (void)pressure;
    return p->tip_angle;
}
static double get_force(const rod_report *r, const bc_rod_point *p, double pressure)
{
    (void)pressure;
    return r->setup->scenario == ROD_BLOCK ? p->plane_force : -p->end_reaction[1];
}
/* Linear beam theory of the blocked cantilever: F = 3 B kappa_n / (2 L). */
static double get_force_linear(const rod_report *r, const bc_rod_point *p, double pressure)
{
    (void)pressure;
    return 3 * r->setup->bending_stiffness * p->kappa_n / (2 * r->setup->length);
}
static double get_contraction(const rod_report *r, const bc_rod_point *p, double pressure)
{
    (void)pressure;
    return sqrt(p->tip[0] * p->tip[0] + p->tip[1] * p->tip[1] + p->tip[2] * p->tip[2]) /
           r->setup->length;
}
/* The paper's dimensionless pressure P R / (G h_f) (Fig. 4e). */
static double get_dimensionless(const rod_report *r, const bc_rod_point *p, double pressure)
{
    (void)p;
    if (!r->in)
        return NAN;
    return pressure * r->in->radius / (r->in->shear_modulus * r->in->h_f);
}
static double get_lift(const rod_report *r, const bc_rod_point *p, double pressure)
{
    (void)pressure;
    return p->tip[1] - r->run->reference_tip[1];
}

enum { IN_JSON = 1, IN_CSV = 2, IN_TABLE = 4 };

typedef struct column {
    const char *key;    ///< JSON key
    const char *csv;    ///< CSV header, with the unit
    const char *head;   ///< table header, with the unit
    double scale;       ///< table value = SI value * scale
    unsigned where;     ///< IN_* bits
    unsigned scenarios; ///< 1 << scenario bits
    getter get;
} column;

#define ALL  0x1fu
#define FREE (1u << ROD_FREE)
#define BLCK (1u << ROD_BLOCK)
#define HANG (1u << ROD_HANG)
#define PULL (1u << ROD_PULL)
#define LIFT (1u << ROD_LIFT)

static const column k_columns[] = {
    {"pressure", "pressure_Pa", "P [kPa]", 1e-3, IN_JSON | IN_CSV | IN_TABLE, ALL, get_pressure},
    {"kappa_n", "kappa_n_1_per_m", "kappa_n [1/m]", 1, IN_JSON | IN_CSV | IN_TABLE, ALL, get_kappa},
    {"elongation", "elongation_m", "D [mm]", 1e3, IN_JSON | IN_CSV | IN_TABLE, PULL,
     get_elongation},
    {"tip_x", "tip_x_m", "tip x [mm]", 1e3, IN_CSV | IN_TABLE, ALL, get_tip_x},
    {"tip_y", "tip_y_m", "tip y [mm]", 1e3, IN_CSV | IN_TABLE, ALL, get_tip_y},
    {"tip_z", "tip_z_m", "tip z [mm]", 1e3, IN_CSV | IN_TABLE, ALL, get_tip_z},
    {"tip_angle", "tip_angle_rad", "angle [deg]", 180 / 3.141592653589793,
     IN_JSON | IN_CSV | IN_TABLE, ALL, get_tip_angle},
    {"force", "force_N", "F [mN]", 1e3, IN_JSON | IN_CSV | IN_TABLE, BLCK | PULL, get_force},
    {"force_linear", "force_linear_N", "linear [mN]", 1e3, IN_JSON | IN_CSV | IN_TABLE, BLCK,
     get_force_linear},
    {"contraction", "contraction", "l/L", 1, IN_JSON | IN_CSV | IN_TABLE, HANG | LIFT | PULL,
     get_contraction},
    {"dimensionless_pressure", "dimensionless_pressure", "PR/(G h_f)", 1,
     IN_JSON | IN_CSV | IN_TABLE, HANG | LIFT, get_dimensionless},
    {"lift", "lift_m", "lift [mm]", 1e3, IN_JSON | IN_CSV | IN_TABLE, LIFT, get_lift},
};
#define NCOLUMNS ((int)(sizeof k_columns / sizeof k_columns[0]))

static bool has(const rod_report *r, const column *c, unsigned where)
{
    return (c->where & where) && (c->scenarios & (1u << r->setup->scenario));
}

static double value(const rod_report *r, const column *c, int i)
{
    return c->get(r, &r->run->point[i], r->run->point_pressure[i]);
}

/* ---- JSON -------------------------------------------------------------------------------- */

static cJSON *number_or_null(double v)
{
    return isfinite(v) ? cJSON_CreateNumber(v) : cJSON_CreateNull();
}

static cJSON *triple(const double v[3])
{
    cJSON *a = cJSON_CreateArray();
    for (int k = 0; k < 3; k++)
        cli_json_push(a, number_or_null(v[k]));
    return a;
}

static cJSON *contacts(const bc_rod_point *p)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "plane", p->plane_contacts);
    cJSON_AddNumberToObject(o, "self", p->self_contacts);
    return o;
}

static cJSON *fold_json(const rod_report *r, int i)
{
    const bc_rod_point *p = &r->run->point[i];
    cJSON *o = cJSON_CreateObject();
    for (int c = 0; c < NCOLUMNS; c++)
        if (has(r, &k_columns[c], IN_JSON))
            cli_json_add(o, k_columns[c].key, number_or_null(value(r, &k_columns[c], i)));
    cli_json_add(o, "tip", triple(p->tip));
    cli_json_add(o, "contacts", contacts(p));
    cJSON_AddBoolToObject(o, "stable", p->stable);
    cJSON_AddNumberToObject(o, "negative_modes", p->negative_modes);
    return o;
}

static cJSON *rod_json(const rod_report *r)
{
    const rod_setup *s = r->setup;
    const bc_rod_def d = rod_setup_def(s);
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "length", s->length);
    cJSON_AddNumberToObject(o, "segments", s->segments);
    cJSON_AddNumberToObject(o, "bending_stiffness", s->bending_stiffness);
    cJSON_AddNumberToObject(o, "bending_stiffness_out_of_plane", s->bending_stiffness_out);
    cli_json_add(o, "twist_stiffness", number_or_null(s->twist_stiffness));
    cJSON_AddNumberToObject(o, "weight_per_length", s->weight_per_length);
    cJSON_AddNumberToObject(o, "tube_radius", s->tube_radius);
    cJSON_AddNumberToObject(o, "bend_angle", s->bend_angle);
    cJSON_AddNumberToObject(o, "liquid_density", r->liquid_density);
    if (s->scenario == ROD_LIFT)
        cJSON_AddNumberToObject(o, "mass", s->mass);
    cJSON_AddBoolToObject(o, "gravity", s->gravity_on);
    cJSON_AddBoolToObject(o, "planar", s->planar);
    cJSON_AddBoolToObject(o, "self_contact", d.self_contact);
    cJSON_AddBoolToObject(o, "plane_contact", d.plane_contact);
    if (s->nsegments > 0) {
        cJSON *sa = cJSON_AddArrayToObject(o, "recipe_segments");
        for (int k = 0; k < s->nsegments; k++) {
            cJSON *so = cJSON_CreateObject();
            cJSON_AddNumberToObject(so, "from", s->seg_from[k]);
            cJSON_AddNumberToObject(so, "to", s->seg_to[k]);
            cJSON_AddNumberToObject(so, "h_f", s->seg_h_f[k]);
            cJSON_AddNumberToObject(so, "bending_stiffness", s->seg_B[k]);
            cJSON_AddNumberToObject(so, "weight_per_length", s->seg_w[k]);
            cJSON_AddNumberToObject(so, "kappa_factor", s->seg_kappa_factor[k]);
            cJSON_AddNumberToObject(so, "radius", s->seg_radius[k]);
            cli_json_push(sa, so);
        }
    }
    cJSON *given = cJSON_AddObjectToObject(o, "given");
    cJSON_AddBoolToObject(given, "bending_stiffness", r->stiffness_given);
    cJSON_AddBoolToObject(given, "weight_per_length", r->weight_given);
    cJSON_AddBoolToObject(given, "natural_curvature", r->curvature_given);
    return o;
}

static cJSON *section_json(const rod_report *r)
{
    cJSON *o = cJSON_CreateObject();
    const bend_input *in = r->in;
    const bc_section *sec = r->section;
    cJSON_AddStringToObject(o, "kind", in->has_cast ? "cast" : "profile");
    cJSON_AddNumberToObject(o, "radius", in->radius);
    cJSON_AddNumberToObject(o, "h_f", in->h_f);
    cJSON_AddNumberToObject(o, "shear_modulus", in->shear_modulus);
    if (in->has_cast)
        cJSON_AddNumberToObject(o, "h_i", in->cast->h_i);
    if (sec) {
        cJSON_AddNumberToObject(o, "solid_area", sec->solid_area);
        cJSON_AddNumberToObject(o, "void_area", sec->void_area);
        cJSON_AddNumberToObject(o, "second_moment", sec->second_moment);
        cJSON_AddNumberToObject(o, "second_moment_y", sec->second_moment_y);
    }
    return o;
}

cJSON *rod_report_json(const rod_report *r)
{
    const rod_run *run = r->run;
    cJSON *j = cJSON_CreateObject();
    cJSON_AddStringToObject(j, "scenario", rod_scenario_name(r->setup->scenario));
    cJSON_AddStringToObject(j, "model", r->model);
    cJSON_AddStringToObject(j, "mode", rod_mode_name(run->mode));
    cli_json_add(j, "rod", rod_json(r));
    if (r->in)
        cli_json_add(j, "section", section_json(r));
    cJSON *arrays[NCOLUMNS];
    for (int c = 0; c < NCOLUMNS; c++)
        arrays[c] =
            has(r, &k_columns[c], IN_JSON) ? cJSON_AddArrayToObject(j, k_columns[c].key) : NULL;
    cJSON *tip = cJSON_AddArrayToObject(j, "tip");
    cJSON *cont = cJSON_AddArrayToObject(j, "contacts");
    cJSON *stable = cJSON_AddArrayToObject(j, "stable");
    cJSON *modes = cJSON_AddArrayToObject(j, "negative_modes");
    cJSON *folds = cJSON_AddArrayToObject(j, "folds");
    for (int i = 0; i < run->count; i++) {
        const bc_rod_point *p = &run->point[i];
        if (p->fold) {
            cli_json_push(folds, fold_json(r, i));
            continue;
        }
        for (int c = 0; c < NCOLUMNS; c++)
            if (arrays[c])
                cli_json_push(arrays[c], number_or_null(value(r, &k_columns[c], i)));
        cli_json_push(tip, triple(p->tip));
        cli_json_push(cont, contacts(p));
        cli_json_push(stable, cJSON_CreateBool(p->stable));
        cli_json_push(modes, cJSON_CreateNumber(p->negative_modes));
    }
    if (r->setup->scenario == ROD_LIFT)
        cli_json_add(j, "reference_tip", triple(run->reference_tip));
    if (r->setup->scenario == ROD_PULL)
        cli_json_add(j, "hang_tip", triple(run->hang_tip));
    cJSON *st = cJSON_AddObjectToObject(j, "stats");
    cJSON_AddNumberToObject(st, "points", run->count);
    cJSON_AddNumberToObject(st, "iterations", run->stats.iterations);
    cJSON_AddNumberToObject(st, "steps", run->stats.steps);
    cJSON_AddNumberToObject(st, "rejected", run->stats.rejected);
    cJSON_AddNumberToObject(st, "folds", run->stats.folds);
    cli_json_add(st, "residual", number_or_null(run->stats.residual));
    cJSON_AddNumberToObject(st, "seconds", run->stats.time_s);
    cJSON_AddNumberToObject(st, "max_force_balance", run->max_force_balance);
    cJSON_AddNumberToObject(st, "max_moment_balance", run->max_moment_balance);
    cJSON_AddNumberToObject(st, "unknowns", run->info.unknowns);
    cJSON_AddNumberToObject(st, "bytes", (double)(run->info.bytes + run->info.factor_bytes));
    cli_json_add(j, "flags", cli_flags_json(r->flags));
    return j;
}

/* ---- CSV and table ----------------------------------------------------------------------- */

static void write_csv(FILE *f, const void *ctx)
{
    const rod_report *r = ctx;
    for (int c = 0; c < NCOLUMNS; c++)
        if (has(r, &k_columns[c], IN_CSV))
            fprintf(f, "%s,", k_columns[c].csv);
    fprintf(f, "plane_contacts,self_contacts,stable,negative_modes,fold\n");
    for (int i = 0; i < r->run->count; i++) {
        const bc_rod_point *p = &r->run->point[i];
        for (int c = 0; c < NCOLUMNS; c++) {
            if (!has(r, &k_columns[c], IN_CSV))
                continue;
            double v = value(r, &k_columns[c], i);
            if (isfinite(v))
                fprintf(f, "%.10g,", v);
            else
                fprintf(f, ",");
        }
        fprintf(f, "%d,%d,%d,%d,%d\n", p->plane_contacts, p->self_contacts, p->stable,
                p->negative_modes, p->fold);
    }
}

static void print_flags(unsigned flags)
{
    printf("flags:%s\n", flags ? "" : " none");
    for (int b = 0; b < bc_flag_count(); b++)
        if (flags & (1u << b))
            printf("  %s: %s\n", bc_flag_key(b), bc_flag_text(b));
}

static void print_table(const rod_report *r)
{
    const rod_setup *s = r->setup;
    const rod_run *run = r->run;
    printf("rod %s (%s): L = %.4g mm, %d segments, B = %.4g N m^2, w = %.4g N/m, R = %.4g mm, "
           "kappa_n from %s%s\n",
           rod_scenario_name(s->scenario), rod_mode_name(run->mode), s->length * 1e3, s->segments,
           s->bending_stiffness, s->gravity_on ? s->weight_per_length : 0.0, s->tube_radius * 1e3,
           strcmp(r->model, "given") == 0 ? "--natural-curvature" : r->model,
           strcmp(r->model, "given") == 0 ? "" : " model");
    if (s->scenario == ROD_PULL)
        printf("pulled at kappa_n = %.6g 1/m", run->pull_kappa);
    if (s->scenario == ROD_PULL && isfinite(run->pull_pressure))
        printf(" (P = %.6g kPa)", run->pull_pressure / 1e3);
    if (s->scenario == ROD_PULL)
        printf(", from the hanging tip (%.5g, %.5g) mm\n", run->hang_tip[0] * 1e3,
               run->hang_tip[1] * 1e3);
    for (int c = 0; c < NCOLUMNS; c++)
        if (has(r, &k_columns[c], IN_TABLE))
            printf(" %12s", k_columns[c].head);
    printf(" %8s %6s\n", "contacts", "stable");
    for (int i = 0; i < run->count; i++) {
        const bc_rod_point *p = &run->point[i];
        for (int c = 0; c < NCOLUMNS; c++) {
            if (!has(r, &k_columns[c], IN_TABLE))
                continue;
            double v = value(r, &k_columns[c], i) * k_columns[c].scale;
            if (isfinite(v))
                printf(" %12.6g", v);
            else
                printf(" %12s", "-");
        }
        printf(" %8d %6s%s\n", p->plane_contacts + p->self_contacts, p->stable ? "yes" : "no",
               p->fold ? "  fold" : "");
    }
    printf("folds: %d\n", run->stats.folds);
    printf("solver: %d iterations, %d steps (%d rejected), %.3g s; largest force balance "
           "error %.3g, moment %.3g\n",
           run->stats.iterations, run->stats.steps, run->stats.rejected, run->stats.time_s,
           run->max_force_balance, run->max_moment_balance);
    print_flags(r->flags);
}

void rod_report_print(cli_format format, const rod_report *r)
{
    if (format == CLI_JSON) {
        cJSON *j = rod_report_json(r);
        cli_print_json(j);
        cJSON_Delete(j);
    } else if (format == CLI_CSV) {
        write_csv(stdout, r);
    } else {
        print_table(r);
    }
}

/* ---- plots ------------------------------------------------------------------------------- */

/* The horizontal axis: elongation (pull), pressure, or kappa_n when it was given. */
static const char *x_label(const rod_report *r)
{
    if (r->setup->scenario == ROD_PULL)
        return "elongation D [mm]";
    return r->curvature_given ? "natural curvature kappa_{n} [1/m]" : "pressure P [kPa]";
}

static double x_of(const rod_report *r, int i)
{
    const bc_rod_point *p = &r->run->point[i];
    if (r->setup->scenario == ROD_PULL)
        return p->param * 1e3;
    return r->curvature_given ? p->kappa_n : r->run->point_pressure[i] / 1e3;
}

/* The branch in the order met: stable runs solid, unstable runs dashed with their points
 * marked, the folds as markers. Neighbouring runs share their boundary point. */
static void add_branch(bc_plot *p, const double *x, const double *y, const bc_rod_point *pt, int n)
{
    double *fx = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
    double *fy = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
    bool labelled[2] = {false, false};
    int start = 0, folds = 0;
    while (start < n) {
        int stable = pt[start].stable, end = start + 1;
        while (end < n && pt[end].stable == stable)
            end++;
        int last = end < n ? end : n - 1; /* through the first point of the next run */
        int count = last - start + 1;
        const char *label = labelled[stable] ? NULL : (stable ? "stable" : "unstable");
        labelled[stable] = true;
        bc_plot_add_colored(p, x + start, y + start, count, label,
                            stable ? BC_PLOT_LINE_MARKERS : BC_PLOT_DASHED, stable ? 0 : 1);
        if (!stable)
            bc_plot_add_colored(p, x + start, y + start, end - start, NULL, BC_PLOT_MARKERS, 1);
        start = end;
    }
    for (int i = 0; i < n && fx && fy; i++)
        if (pt[i].fold) {
            fx[folds] = x[i];
            fy[folds++] = y[i];
        }
    if (folds)
        bc_plot_add_colored(p, fx, fy, folds, "fold", BC_PLOT_MARKERS, 2);
    free(fx);
    free(fy);
}

static int observable_plot(const char *dir, const rod_report *r, const char *name,
                           const char *title, const char *ylabel, const column *col, double scale,
                           bool rescaled)
{
    const rod_run *run = r->run;
    int n = run->count;
    double *x = malloc(sizeof(double) * (size_t)(n + 1)),
           *y = malloc(sizeof(double) * (size_t)(n + 1));
    double *lin = malloc(sizeof(double) * (size_t)(n + 1));
    if (!x || !y || !lin) {
        free(x);
        free(y);
        free(lin);
        return cli_error(CLI_FAILED, "out of memory for the plots");
    }
    bc_plot_def d = bc_plot_def_default();
    d.title = title;
    d.xlabel = rescaled ? "P R / (G h_{f})" : x_label(r);
    d.ylabel = ylabel;
    for (int i = 0; i < n; i++) {
        x[i] = rescaled ? get_dimensionless(r, &run->point[i], run->point_pressure[i]) : x_of(r, i);
        y[i] = value(r, col, i) * scale;
        lin[i] = get_force_linear(r, &run->point[i], 0) * scale;
    }
    bc_plot *p = NULL;
    int s = CLI_OK;
    if (bc_plot_create(&d, &p) != BC_OK)
        s = cli_error(CLI_FAILED, "%s", bc_last_error());
    if (s == CLI_OK) {
        add_branch(p, x, y, run->point, n);
        if (r->setup->scenario == ROD_BLOCK)
            bc_plot_add_colored(p, x, lin, n, "linear beam 3 B kappa_{n} / (2 L)", BC_PLOT_LINE, 3);
        s = cli_save_plot(p, dir, name);
    }
    bc_plot_destroy(p);
    free(x);
    free(y);
    free(lin);
    return s;
}

static const column *find_column(const char *key)
{
    for (int c = 0; c < NCOLUMNS; c++)
        if (strcmp(k_columns[c].key, key) == 0)
            return &k_columns[c];
    return NULL;
}

static int write_plots(const char *dir, const rod_report *r)
{
    switch (r->setup->scenario) {
    case ROD_FREE:
        return observable_plot(dir, r, "tip_angle", "Tip angle of the free actuator",
                               "tip angle [deg]", find_column("tip_angle"), 180 / 3.141592653589793,
                               false);
    case ROD_BLOCK:
        return observable_plot(dir, r, "force", "Blocking force (paper, Fig. 3c-d)", "force F [N]",
                               find_column("force"), 1, false);
    case ROD_PULL:
        return observable_plot(dir, r, "force", "Force against elongation (paper, Fig. 4f)",
                               "force F [N]", find_column("force"), 1, false);
    case ROD_LIFT:
        return observable_plot(dir, r, "lift", "Lift height of the hanging mass (paper, Fig. 4b)",
                               "lift [mm]", find_column("lift"), 1e3, false);
    default: {
        int s = observable_plot(dir, r, "contraction",
                                "Contraction of the hanging muscle "
                                "(paper, Fig. 4d)",
                                "contraction l / L", find_column("contraction"), 1, false);
        if (s == CLI_OK && !r->curvature_given)
            s = observable_plot(dir, r, "contraction_rescaled",
                                "Contraction against the dimensionless pressure (Fig. 4e)",
                                "contraction l / L", find_column("contraction"), 1, true);
        return s;
    }
    }
}

static void shape_label(const rod_report *r, int k, char *buf, size_t size)
{
    const rod_run *run = r->run;
    if (run->shape_time)
        snprintf(buf, size, "t = %.3g s, P = %.3g kPa", run->shape_time[k],
                 run->shape_pressure[k] / 1e3);
    else if (r->setup->scenario == ROD_PULL)
        snprintf(buf, size, "D = %.3g mm", run->shape_value[k] * 1e3);
    else if (isfinite(run->shape_pressure[k]))
        snprintf(buf, size, "P = %.3g kPa", run->shape_pressure[k] / 1e3);
    else
        snprintf(buf, size, "kappa_{n} = %.3g 1/m", run->shape_value[k]);
}

/* Up to 6 shapes along the loading path, to scale, projected on the plane of coordinates
 * ax, ay (0 x, 1 y, 2 z): name.png and .svg. */
static int write_projection(const char *dir, const rod_report *r, int ax, int ay, const char *title,
                            const char *ylabel, const char *name)
{
    const rod_run *run = r->run;
    bc_plot_def d = cli_shape_plot_def(title);
    d.ylabel = ylabel;
    bc_plot *p = NULL;
    if (bc_plot_create(&d, &p) != BC_OK)
        return cli_error(CLI_FAILED, "%s", bc_last_error());
    int n = run->shape_points, m = run->shapes < 6 ? run->shapes : 6;
    double *x = malloc(sizeof(double) * (size_t)n), *y = malloc(sizeof(double) * (size_t)n);
    int s = x && y ? CLI_OK : cli_error(CLI_FAILED, "out of memory for the shapes");
    for (int q = 0; q < m && s == CLI_OK; q++) {
        int k = m == 1 ? run->shapes - 1 : q * (run->shapes - 1) / (m - 1);
        const double *xyz = run->shape_xyz + (size_t)k * (size_t)n * 3;
        for (int i = 0; i < n; i++) {
            x[i] = xyz[3 * i + ax] * 1e3;
            y[i] = xyz[3 * i + ay] * 1e3;
        }
        char label[64];
        shape_label(r, k, label, sizeof label);
        bc_plot_add_colored(p, x, y, n, label, run->shape_stable[k] ? BC_PLOT_LINE : BC_PLOT_DASHED,
                            q);
    }
    if (s == CLI_OK && r->setup->scenario == ROD_BLOCK && ay == 1) {
        double px[2] = {-0.1 * r->setup->length * 1e3, 1.1 * r->setup->length * 1e3};
        double py[2] = {r->setup->tube_radius * 1e3, r->setup->tube_radius * 1e3};
        bc_plot_add_colored(p, px, py, 2, "plate", BC_PLOT_DASHED, 7);
    }
    if (s == CLI_OK)
        s = cli_save_plot(p, dir, name);
    bc_plot_destroy(p);
    free(x);
    free(y);
    return s;
}

/* The shapes in the x-y plane, and in the x-z plane too when they leave the first (3D
 * folding: a mold cast flat, a rod leaving its plane). */
static int write_shapes(const char *dir, const rod_report *r)
{
    const rod_run *run = r->run;
    if (run->shapes == 0)
        return CLI_OK;
    int s = write_projection(dir, r, 0, 1, "Rod shapes (x-y plane, to scale)", "y [mm]", "shapes");
    double zmax = 0;
    size_t all = (size_t)run->shapes * (size_t)run->shape_points;
    for (size_t i = 0; i < all; i++)
        zmax = fmax(zmax, fabs(run->shape_xyz[3 * i + 2]));
    if (s == CLI_OK && zmax > 1e-6 * r->setup->length)
        s = write_projection(dir, r, 0, 2, "Rod shapes (x-z plane, to scale)", "z [mm]",
                             "shapes_xz");
    return s;
}

/* ---- surface ------------------------------------------------------------------------------ */

/* The last shape's surface, the tube of its outer radius: surface.stl (binary) and
 * surface.obj, in millimetres (what slicers and mesh viewers assume). */
static int write_surface(const char *dir, const rod_report *r)
{
    const rod_run *run = r->run;
    if (run->shapes == 0)
        return CLI_OK;
    int n = run->shape_points;
    int k = run->surface_chosen && run->surface_frame < run->shapes ? run->surface_frame
                                                                    : run->shapes - 1;
    const double *xyz = run->shape_xyz + (size_t)k * (size_t)n * 3;
    const rod_setup *s = r->setup;
    if (!s->radius_factor)
        return cli_write_surface(dir, xyz, 1, &n, NULL, s->tube_radius);
    /* the mold's segments of their own radius */
    double *radii = malloc(sizeof(double) * (size_t)n);
    if (!radii)
        return cli_error(CLI_FAILED, "out of memory");
    for (int j = 0; j < n; j++)
        radii[j] = s->tube_radius * s->radius_factor[j];
    int st = cli_write_surface(dir, xyz, 1, &n, radii, s->tube_radius);
    free(radii);
    return st;
}

/* ---- VTK ----------------------------------------------------------------------------------- */

typedef struct centerline_ctx {
    const rod_report *r;
    const double *arc;
    const char *pname;
    int count; ///< points on the centerline
} centerline_ctx;

/* Frame k of the loading path: its centerline with the arc length along it and the
 * parameter on the line. */
static void centerline_frame(const void *ctx, int k, bc_vtk_polylines *pl, char *title, size_t size,
                             double *time)
{
    const centerline_ctx *c = ctx;
    const rod_report *r = c->r;
    const rod_run *run = r->run;
    int w = snprintf(title, size, "bubblecast rod %s: %s = %.10g",
                     rod_scenario_name(r->setup->scenario), c->pname, run->shape_value[k]);
    if (isfinite(run->shape_pressure[k]) && w > 0 && (size_t)w < size)
        snprintf(title + w, size - (size_t)w, ", pressure = %.10g Pa", run->shape_pressure[k]);
    bc_vtk_polylines v = {
        title, 1,      &c->count, run->shape_xyz + (size_t)k * (size_t)c->count * 3,
        "s_m", c->arc, c->pname,  &run->shape_value[k]};
    *pl = v;
    /* ParaView's time: a motion's time; else the pressure where it is known, else the
     * parameter. */
    *time = run->shape_time ? run->shape_time[k]
            : isfinite(run->shape_pressure[k]) && r->setup->scenario != ROD_PULL
                ? run->shape_pressure[k]
                : run->shape_value[k];
}

static int write_vtk(const char *dir, const rod_report *r)
{
    const rod_run *run = r->run;
    if (run->shapes == 0)
        return CLI_OK;
    int n = run->shape_points;
    double *arc = malloc(sizeof(double) * (size_t)n);
    if (!arc)
        return cli_error(CLI_FAILED, "out of memory for the centerlines");
    for (int i = 0; i < n; i++)
        arc[i] = r->setup->length * i / (n - 1);
    centerline_ctx c = {r, arc, r->setup->scenario == ROD_PULL ? "elongation_m" : "kappa_n_1_per_m",
                        n};
    int s = cli_write_centerlines(dir, "centerline", run->shapes, centerline_frame, &c);
    free(arc);
    return s;
}

/* ---- motion ------------------------------------------------------------------------------ */

static cJSON *motion_json(const rod_motion *mo, const rod_report *r)
{
    cJSON *j = cJSON_CreateObject();
    cJSON_AddStringToObject(j, "scenario", rod_scenario_name(r->setup->scenario));
    cJSON_AddStringToObject(j, "model", r->model);
    cJSON_AddStringToObject(j, "mode", "motion");
    cli_json_add(j, "rod", rod_json(r));
    cli_json_add(j, "section", section_json(r));
    cJSON *d = cJSON_AddObjectToObject(j, "dynamics");
    cJSON_AddNumberToObject(d, "mass_per_length", mo->mass_per_length);
    cJSON_AddNumberToObject(d, "drag_normal", mo->drag_normal);
    cJSON_AddNumberToObject(d, "drag_tangent", mo->drag_tangent);
    cJSON_AddStringToObject(d, "integrator", "backward Euler, adaptive step");
    int n = mo->frames;
    cli_json_add(j, "time", cJSON_CreateDoubleArray(mo->time, n));
    cli_json_add(j, "pressure", cJSON_CreateDoubleArray(mo->pressure, n));
    cli_json_add(j, "kappa_n", cJSON_CreateDoubleArray(mo->kappa, n));
    cJSON *tip = cJSON_AddArrayToObject(j, "tip");
    for (int f = 0; f < n; f++)
        cli_json_push(tip, cJSON_CreateDoubleArray(mo->tip + 3 * f, 3));
    cli_json_add(j, "kinetic_energy", cJSON_CreateDoubleArray(mo->kinetic, n));
    cli_json_add(j, "potential_energy", cJSON_CreateDoubleArray(mo->potential, n));
    cJSON *st = cJSON_AddObjectToObject(j, "stats");
    cJSON_AddNumberToObject(st, "steps", mo->stats.steps);
    cJSON_AddNumberToObject(st, "rejected", mo->stats.rejected);
    cJSON_AddNumberToObject(st, "iterations", mo->stats.iterations);
    cJSON_AddNumberToObject(st, "time_s", mo->stats.time_s);
    cli_json_add(j, "flags", cli_flags_json(r->flags));
    return j;
}

static void motion_csv(FILE *f, const void *ctx)
{
    const rod_motion *mo = ctx;
    fprintf(f,
            "time_s,pressure_Pa,kappa_n_1_per_m,tip_x_m,tip_y_m,tip_z_m,kinetic_J,potential_J\n");
    for (int k = 0; k < mo->frames; k++)
        fprintf(f, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", mo->time[k],
                mo->pressure[k], mo->kappa[k], mo->tip[3 * k], mo->tip[3 * k + 1],
                mo->tip[3 * k + 2], mo->kinetic[k], mo->potential[k]);
}

void rod_motion_print(cli_format format, const rod_motion *mo, const rod_report *r)
{
    if (format == CLI_JSON) {
        cJSON *j = motion_json(mo, r);
        cli_print_json(j);
        cJSON_Delete(j);
        return;
    }
    if (format == CLI_CSV) {
        motion_csv(stdout, mo);
        return;
    }
    const rod_setup *s = r->setup;
    printf("rod %s (motion): L = %.4g mm, %d segments, mu = %.4g kg/m, drag c_n = %.3g, c_t = "
           "%.3g N s/m^2, kappa_n from %s model\n",
           rod_scenario_name(s->scenario), s->length * 1e3, s->segments, mo->mass_per_length,
           mo->drag_normal, mo->drag_tangent, r->model);
    printf("%10s %10s %13s %12s %12s %12s %12s %12s\n", "t [s]", "P [kPa]", "kappa_n [1/m]",
           "tip x [mm]", "tip y [mm]", "tip z [mm]", "kinetic [J]", "potential [J]");
    for (int k = 0; k < mo->frames; k++)
        printf("%10.4g %10.4g %13.6g %12.6g %12.6g %12.6g %12.4g %12.4g\n", mo->time[k],
               mo->pressure[k] / 1e3, mo->kappa[k], mo->tip[3 * k] * 1e3, mo->tip[3 * k + 1] * 1e3,
               mo->tip[3 * k + 2] * 1e3, mo->kinetic[k], mo->potential[k]);
    printf("solver: %d steps (%d rejected), %d Newton iterations, %.3f s\n", mo->stats.steps,
           mo->stats.rejected, mo->stats.iterations, mo->stats.time_s);
    print_flags(r->flags);
}

/* The animation as a sequence of pictures (cli_write_frames): the centerline to scale in
 * the x-z plane, x-y if the motion stays in it. */
static void frame_label(const void *ctx, int k, char *buf, size_t size)
{
    shape_label(ctx, k, buf, size);
}

static int write_frames(const char *dir, const rod_report *r)
{
    const rod_run *run = r->run;
    if (run->shapes == 0 || !run->shape_time)
        return CLI_OK;
    int n = run->shape_points;
    size_t all = (size_t)run->shapes * (size_t)n;
    double zmax = 0;
    for (size_t i = 0; i < all; i++)
        zmax = fmax(zmax, fabs(run->shape_xyz[3 * i + 2]));
    int ay = zmax > 1e-6 * r->setup->length ? 2 : 1;
    return cli_write_frames(dir, run->shapes, run->shape_xyz, 1, &n, ay, frame_label, r);
}

/* The tip's coordinates against time. */
static int motion_plot(const char *dir, const rod_motion *mo)
{
    bc_plot_def d = bc_plot_def_default();
    d.title = "Tip of the actuator against time (backward Euler)";
    d.xlabel = "time t [s]";
    d.ylabel = "tip position [mm]";
    bc_plot *p = NULL;
    if (bc_plot_create(&d, &p) != BC_OK)
        return cli_error(CLI_FAILED, "%s", bc_last_error());
    double *y = malloc(sizeof(double) * (size_t)mo->frames);
    if (!y) {
        bc_plot_destroy(p);
        return cli_error(CLI_FAILED, "out of memory");
    }
    const char *names[3] = {"x", "y", "z"};
    for (int c = 0; c < 3; c++) {
        for (int k = 0; k < mo->frames; k++)
            y[k] = mo->tip[3 * k + c] * 1e3;
        bc_plot_add_colored(p, mo->time, y, mo->frames, names[c], BC_PLOT_LINE, c);
    }
    int s = cli_save_plot(p, dir, "tip_motion");
    bc_plot_destroy(p);
    free(y);
    return s;
}

/* What every rod --out shows of the shapes: the pictures, the centerlines for ParaView and
 * the last shape's surface. */
static int write_views(const char *dir, const rod_report *r)
{
    int s = write_shapes(dir, r);
    if (s == CLI_OK)
        s = write_vtk(dir, r);
    if (s == CLI_OK)
        s = write_surface(dir, r);
    return s;
}

int rod_motion_write(const char *dir, int argc, char **argv, cJSON *input, cJSON *options,
                     const rod_motion *mo, const rod_report *r)
{
    cJSON *result = motion_json(mo, r);
    int s = cli_make_dir(dir) ? CLI_FAILED : CLI_OK;
    if (s == CLI_OK)
        s = cli_write_text(dir, "motion.csv", motion_csv, mo);
    if (s == CLI_OK)
        s = cli_write_json(dir, "motion.json", result);
    if (s == CLI_OK)
        s = motion_plot(dir, mo);
    if (s == CLI_OK)
        s = write_frames(dir, r);
    if (s == CLI_OK)
        s = write_views(dir, r);
    return cli_finish_run(dir, argc, argv, s, input, options, result);
}

int rod_report_write(const char *dir, int argc, char **argv, cJSON *input, cJSON *options,
                     const rod_report *r)
{
    cJSON *result = rod_report_json(r);
    int s = cli_make_dir(dir) ? CLI_FAILED : CLI_OK;
    if (s == CLI_OK)
        s = cli_write_text(dir, "rod.csv", write_csv, r);
    if (s == CLI_OK)
        s = cli_write_json(dir, "rod.json", result);
    if (s == CLI_OK)
        s = write_plots(dir, r);
    if (s == CLI_OK)
        s = write_views(dir, r);
    return cli_finish_run(dir, argc, argv, s, input, options, result);
}
