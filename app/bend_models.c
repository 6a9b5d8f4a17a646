/* The inflation models as the bend command runs them, and what it prints and writes. */
#include "bend_models.h"

#include "bubblecast/energy.h"
#include "bubblecast/fem.h"
#include "bubblecast/plot.h"
#include "io/json_print.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static double *array(int n)
{
    double *a = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
    for (int i = 0; a && i < n; i++)
        a[i] = NAN;
    return a;
}

static void run_scaling(const bend_input *in, bend_curve *c)
{
    c->kappa = array(in->np);
    for (int i = 0; i < in->np; i++) {
        if (bc_scaling_curvature(&in->law, in->pressure[i], in->radius, in->shear_modulus, in->h_f,
                                 &c->kappa[i], &c->flags)) {
            c->status = BC_ERR_INVALID;
            snprintf(c->message, sizeof c->message, "%s", bc_last_error());
            return;
        }
        c->points = i + 1;
    }
    c->coefficient = c->pressure_90 = NAN;
    if (!isnan(in->length) &&
        bc_scaling_bending_coefficient(&in->law, in->length, in->radius, in->shear_modulus, in->h_f,
                                       &c->coefficient, &c->pressure_90))
        snprintf(c->message, sizeof c->message, "%s", bc_last_error());
}

/* The FEM follows the branch from the reference state through the pressures in order, by
 * continuation; a pressure limit point ends the curve and is reported. The deformed
 * outlines at up to BEND_SHAPES pressures are kept for the pictures. */
static void run_fem(const bend_input *in, bend_curve *c)
{
    bc_fem_def def = bc_fem_def_default();
    def.shear_modulus = in->shear_modulus;
    def.c10 = 0.4 * in->shear_modulus;
    def.c01 = 0.1 * in->shear_modulus;
    bc_fem *fem = NULL;
    if ((c->status = bc_fem_create(&def, &in->profile, &fem)) != BC_OK) {
        snprintf(c->message, sizeof c->message, "%s", bc_last_error());
        return;
    }
    c->kappa = array(in->np);
    c->stretch_axial = array(in->np);
    c->stretch_max = array(in->np);
    c->volume = array(in->np);
    int want[BEND_SHAPES] = {in->np / 3, (2 * in->np) / 3, in->np - 1};
    for (int i = 0; i < in->np; i++) {
        bc_fem_point pt;
        bc_fem_stats st;
        int s = bc_fem_solve(fem, in->pressure[i], &pt, &st);
        c->iterations += st.iterations;
        if (s != BC_OK && s != BC_LIMIT_POINT) {
            c->status = s;
            snprintf(c->message, sizeof c->message, "at P = %g Pa: %s", in->pressure[i],
                     bc_last_error());
            break;
        }
        if (s == BC_LIMIT_POINT) {
            c->status = BC_LIMIT_POINT;
            c->has_limit = true;
            c->limit_pressure = pt.pressure;
            c->limit_kappa = pt.kappa;
            snprintf(c->message, sizeof c->message,
                     "the branch turns back at a pressure limit point, P = %.6g Pa: no "
                     "equilibrium on it beyond",
                     pt.pressure);
            want[BEND_SHAPES - 1] = -2;
        }
        if (s == BC_OK) {
            c->kappa[i] = pt.kappa;
            c->stretch_axial[i] = pt.stretch_axial;
            c->stretch_max[i] = pt.stretch_max;
            c->volume[i] = pt.volume_per_length;
            c->points = i + 1;
        }
        for (int k = 0; k < BEND_SHAPES; k++) {
            bool take = (want[k] == i && s == BC_OK) || (want[k] == -2 && k == BEND_SHAPES - 1);
            if (!take || c->shapes >= BEND_SHAPES)
                continue;
            bend_shape *sh = &c->shape[c->shapes];
            int n = 0;
            if (bc_fem_deformed_outline(fem, sh->x, sh->y, BEND_SHAPE_POINTS, &n) == BC_OK) {
                sh->n = n;
                sh->pressure = pt.pressure;
                c->shapes++;
            }
            want[k] = -1;
        }
        if (s == BC_LIMIT_POINT)
            break;
    }
    bc_fem_destroy(fem);
}

/* The energy model: the section's properties once, then a few-unknown Newton solve per
 * pressure; a pressure limit point ends the curve and is reported. */
static void run_energy(const bend_input *in, bend_curve *c)
{
    bc_energy_def def = bc_energy_def_default();
    static bc_energy_model model;
    if ((c->status = bc_energy_prepare(&def, &in->profile, &model)) != BC_OK) {
        snprintf(c->message, sizeof c->message, "%s", bc_last_error());
        return;
    }
    c->kappa = array(in->np);
    c->stretch_max = array(in->np);
    for (int i = 0; i < in->np; i++) {
        bc_energy_point pt;
        int s = bc_energy_model_curvature(&model, in->shear_modulus, in->pressure[i], &pt);
        c->iterations += pt.iterations;
        if (s == BC_LIMIT_POINT) {
            c->status = BC_LIMIT_POINT;
            c->has_limit = true;
            c->limit_pressure = pt.pressure;
            c->limit_kappa = pt.kappa;
            snprintf(c->message, sizeof c->message,
                     "the branch turns back at a pressure limit point, P = %.6g Pa", pt.pressure);
            break;
        }
        if (s != BC_OK) {
            c->status = s;
            snprintf(c->message, sizeof c->message, "at P = %g Pa: %s", in->pressure[i],
                     bc_last_error());
            break;
        }
        c->kappa[i] = pt.kappa;
        c->stretch_max[i] = pt.membrane_stretch_max;
        c->points = i + 1;
    }
}

static void not_available(bend_curve *c)
{
    c->status = BC_ERR_INVALID;
    snprintf(c->message, sizeof c->message, "the %s model is not available in this build", c->name);
}

/* The bending coefficient of a computed curve: the pressure at which kappa reaches
 * kappa_90 = pi / (2 L), by linear interpolation between the bracketing points (the
 * curve rises there), if the curve reaches it. */
static void bending_coefficient(const bend_input *in, bend_curve *c)
{
    if (isnan(in->length) || !c->kappa)
        return;
    double k90 = 3.141592653589793 / (2.0 * in->length);
    for (int i = 1; i < c->points; i++) {
        double k0 = c->kappa[i - 1], k1 = c->kappa[i];
        if (k0 <= k90 && k90 <= k1 && k1 > k0) {
            double t = (k90 - k0) / (k1 - k0);
            c->pressure_90 = in->pressure[i - 1] + t * (in->pressure[i] - in->pressure[i - 1]);
            c->coefficient = k90 / c->pressure_90;
            return;
        }
    }
}

int bend_run(const bend_input *in, unsigned models, bend_result *out)
{
    static const char *const names[BEND_MODELS] = {"scaling", "energy", "fem"};
    memset(out, 0, sizeof *out);
    int ok = 0, asked = 0;
    for (int m = 0; m < BEND_MODELS; m++) {
        bend_curve *c = &out->curve[m];
        c->name = names[m];
        c->coefficient = c->pressure_90 = NAN;
        if (!(models & (1u << m)))
            continue;
        c->ran = true;
        asked++;
        double t0 = now();
        if (m == 0)
            run_scaling(in, c);
        else if (m == 1)
            run_energy(in, c);
        else if (m == 2)
            run_fem(in, c);
        else
            not_available(c);
        if (m != 0)
            bending_coefficient(in, c);
        c->seconds = now() - t0;
        if (c->status == BC_OK || c->status == BC_LIMIT_POINT)
            ok++;
        else
            cli_warn("%s model: %s", c->name, c->message);
    }
    return ok || !asked ? CLI_OK : CLI_FAILED;
}

void bend_free(bend_result *r)
{
    for (int m = 0; m < BEND_MODELS; m++) {
        bend_curve *c = &r->curve[m];
        free(c->kappa);
        free(c->stretch_axial);
        free(c->stretch_max);
        free(c->volume);
    }
}

static cJSON *result_json(const bend_input *in, const bend_result *r)
{
    cJSON *j = cJSON_CreateObject();
    cJSON *sec = cJSON_AddObjectToObject(j, "section");
    cJSON_AddStringToObject(sec, "kind", in->has_cast ? "cast" : "profile");
    cJSON_AddNumberToObject(sec, "radius", in->radius);
    cJSON_AddNumberToObject(sec, "h_f", in->h_f);
    cJSON_AddNumberToObject(sec, "shear_modulus", in->shear_modulus);
    if (in->has_cast) {
        cJSON_AddNumberToObject(sec, "h_i", in->cast->h_i);
        cJSON_AddNumberToObject(sec, "contact_psi", in->cast->bath.contact_psi);
    }
    cli_json_add(j, "pressure", cli_json_values(in->pressure, in->np));
    unsigned all = in->flags;
    for (int m = 0; m < BEND_MODELS; m++) {
        const bend_curve *c = &r->curve[m];
        if (!c->ran)
            continue;
        cJSON *o = cJSON_AddObjectToObject(j, c->name);
        cJSON_AddStringToObject(o, "status", bc_status_name(c->status));
        if (c->message[0])
            cJSON_AddStringToObject(o, "message", c->message);
        if (c->kappa)
            cli_json_add(o, "kappa", cli_json_values(c->kappa, c->points));
        if (c->stretch_axial)
            cli_json_add(o, "stretch_axial", cli_json_values(c->stretch_axial, c->points));
        if (c->stretch_max)
            cli_json_add(o, "stretch_max", cli_json_values(c->stretch_max, c->points));
        if (c->volume)
            cli_json_add(o, "volume_per_length", cli_json_values(c->volume, c->points));
        if (c->has_limit) {
            cJSON *lp = cJSON_AddObjectToObject(o, "limit_point");
            cJSON_AddNumberToObject(lp, "pressure", c->limit_pressure);
            cJSON_AddNumberToObject(lp, "kappa", c->limit_kappa);
        }
        if (isfinite(c->coefficient)) {
            cJSON_AddNumberToObject(o, "bending_coefficient", c->coefficient);
            cJSON_AddNumberToObject(o, "pressure_90", c->pressure_90);
            cJSON_AddNumberToObject(o, "length", in->length);
        }
        cJSON *st = cJSON_AddObjectToObject(o, "stats");
        cJSON_AddNumberToObject(st, "points", c->points);
        cJSON_AddNumberToObject(st, "iterations", c->iterations);
        cJSON_AddNumberToObject(st, "seconds", c->seconds);
        cli_json_add(o, "flags", cli_flags_json(c->flags));
        all |= c->flags;
    }
    cli_json_add(j, "flags", cli_flags_json(all));
    return j;
}

static void write_csv(FILE *f, const bend_input *in, const bend_result *r)
{
    fprintf(f, "pressure_Pa");
    for (int m = 0; m < BEND_MODELS; m++) {
        const bend_curve *c = &r->curve[m];
        if (!c->kappa)
            continue;
        fprintf(f, ",kappa_%s_1_per_m", c->name);
        if (c->stretch_axial)
            fprintf(f, ",stretch_axial_%s", c->name);
        if (c->stretch_max)
            fprintf(f, ",stretch_max_%s", c->name);
        if (c->volume)
            fprintf(f, ",volume_per_length_%s_m2", c->name);
    }
    fprintf(f, "\n");
    for (int i = 0; i < in->np; i++) {
        fprintf(f, "%.10g", in->pressure[i]);
        for (int m = 0; m < BEND_MODELS; m++) {
            const bend_curve *c = &r->curve[m];
            if (!c->kappa)
                continue;
            const double *cols[4] = {c->kappa, c->stretch_axial, c->stretch_max, c->volume};
            for (int k = 0; k < 4; k++) {
                if (!cols[k])
                    continue;
                if (i < c->points && isfinite(cols[k][i]))
                    fprintf(f, ",%.10g", cols[k][i]);
                else
                    fprintf(f, ",");
            }
        }
        fprintf(f, "\n");
    }
}

void bend_print(cli_format format, const bend_input *in, const bend_result *r)
{
    if (format == CLI_JSON) {
        cJSON *j = result_json(in, r);
        cli_print_json(j);
        cJSON_Delete(j);
        return;
    }
    if (format == CLI_CSV) {
        write_csv(stdout, in, r);
        return;
    }
    printf("bend of a %s section, R = %.4g mm, h_f = %.4g um, G = %.4g kPa\n",
           in->has_cast ? "cast" : "given", in->radius * 1e3, in->h_f * 1e6,
           in->shear_modulus / 1e3);
    printf("%12s", "P [kPa]");
    for (int m = 0; m < BEND_MODELS; m++)
        if (r->curve[m].kappa)
            printf(" %16s", r->curve[m].name);
    printf("   (kappa [1/m])\n");
    for (int i = 0; i < in->np; i++) {
        printf("%12.5g", in->pressure[i] / 1e3);
        for (int m = 0; m < BEND_MODELS; m++) {
            const bend_curve *c = &r->curve[m];
            if (!c->kappa)
                continue;
            if (i < c->points && isfinite(c->kappa[i]))
                printf(" %16.6g", c->kappa[i]);
            else
                printf(" %16s", "-");
        }
        printf("\n");
    }
    unsigned all = in->flags;
    for (int m = 0; m < BEND_MODELS; m++) {
        const bend_curve *c = &r->curve[m];
        if (!c->ran)
            continue;
        all |= c->flags;
        if (c->has_limit)
            printf("%s: pressure limit point at P = %.5g kPa, kappa = %.5g 1/m\n", c->name,
                   c->limit_pressure / 1e3, c->limit_kappa);
        if (isfinite(c->coefficient))
            printf("%s: bending coefficient %.5g 1/(m kPa) (90 deg bend of L = %.4g mm at "
                   "P = %.5g kPa)\n",
                   c->name, c->coefficient * 1e3, in->length * 1e3, c->pressure_90 / 1e3);
        if (c->status != BC_OK && c->status != BC_LIMIT_POINT)
            printf("%s: failed: %s\n", c->name, c->message);
    }
    printf("flags:%s\n", all ? "" : " none");
    for (int b = 0; b < bc_flag_count(); b++)
        if (all & (1u << b))
            printf("  %s: %s\n", bc_flag_key(b), bc_flag_text(b));
}

static int write_plots(const char *dir, const bend_input *in, const bend_result *r)
{
    bc_plot_def d = bc_plot_def_default();
    d.title = "Curvature against pressure";
    d.xlabel = "pressure P [kPa]";
    d.ylabel = "curvature kappa [1/m]";
    bc_plot *p = NULL;
    if (bc_plot_create(&d, &p))
        return cli_error(CLI_FAILED, "%s", bc_last_error());
    double *x = array(in->np), *y = array(in->np);
    for (int i = 0; i < in->np; i++)
        x[i] = in->pressure[i] / 1e3;
    static const bc_plot_style styles[BEND_MODELS] = {BC_PLOT_DASHED, BC_PLOT_LINE,
                                                      BC_PLOT_LINE_MARKERS};
    for (int m = 0; m < BEND_MODELS; m++)
        if (r->curve[m].kappa && r->curve[m].points > 0)
            bc_plot_add(p, x, r->curve[m].kappa, r->curve[m].points, r->curve[m].name, styles[m]);
    int s = cli_save_plot(p, dir, "kappa");
    bc_plot_destroy(p);

    /* The paper's rescaled plot (Fig. 3b): kappa R^2/h_f against P R/(G h_f), log-log. */
    d.title = "Rescaled (paper, Fig. 3b)";
    d.xlabel = "P R / (G h_{f})";
    d.ylabel = "kappa R^{2} / h_{f}";
    d.xlog = d.ylog = 1;
    if (s == CLI_OK && bc_plot_create(&d, &p) == BC_OK) {
        double sx = in->radius / (in->shear_modulus * in->h_f);
        double sy = in->radius * in->radius / in->h_f;
        for (int i = 0; i < in->np; i++)
            x[i] = in->pressure[i] * sx;
        for (int m = 0; m < BEND_MODELS; m++) {
            const bend_curve *c = &r->curve[m];
            if (!c->kappa || c->points == 0)
                continue;
            for (int i = 0; i < c->points; i++)
                y[i] = c->kappa[i] * sy;
            bc_plot_add(p, x, y, c->points, c->name, styles[m]);
        }
        s = cli_save_plot(p, dir, "rescaled");
        bc_plot_destroy(p);
    }
    free(x);
    free(y);
    return s;
}

/* A closed polygon as a plot curve (the first point repeated at the end). */
static void add_polygon(bc_plot *p, const double *x, const double *y, int n, double scale,
                        const char *label, bc_plot_style style, int color)
{
    double *px = array(n + 1), *py = array(n + 1);
    for (int i = 0; i <= n; i++) {
        px[i] = x[i % n] * scale;
        py[i] = y[i % n] * scale;
    }
    bc_plot_add_colored(p, px, py, n + 1, label, style, color);
    free(px);
    free(py);
}

/* The cross-section at rest and deformed by the FEM at a few pressures, to scale. */
static int write_sections(const char *dir, const bend_input *in, const bend_curve *c)
{
    if (c->shapes == 0)
        return CLI_OK;
    bc_plot_def d = cli_shape_plot_def("Deformed cross-section (FEM)");
    bc_plot *p = NULL;
    if (bc_plot_create(&d, &p))
        return cli_error(CLI_FAILED, "%s", bc_last_error());
    int m = in->profile.n, n = 2 * m - 2;
    double *vx = array(n), *vy = array(n), *ox = array(361), *oy = array(361);
    int count = 0;
    for (int i = 0; i < 361; i++) {
        ox[i] = in->radius * sin(i * 3.141592653589793 / 180);
        oy[i] = in->radius * cos(i * 3.141592653589793 / 180);
    }
    add_polygon(p, ox, oy, 360, 1e3, "at rest", BC_PLOT_DASHED, 0);
    if (bc_section_outline_from_profile(in->radius, in->profile.psi, in->profile.h, m, vx, vy, n,
                                        &count) == BC_OK)
        add_polygon(p, vx, vy, count, 1e3, NULL, BC_PLOT_DASHED, 0);
    for (int k = 0; k < c->shapes; k++) {
        const bend_shape *sh = &c->shape[k];
        char label[64];
        snprintf(label, sizeof label, "P = %.3g kPa", sh->pressure / 1e3);
        int half = sh->n / 2;
        add_polygon(p, sh->x, sh->y, half, 1e3, label, BC_PLOT_LINE, k + 1);
        add_polygon(p, sh->x + half, sh->y + half, half, 1e3, NULL, BC_PLOT_LINE, k + 1);
    }
    int s = cli_save_plot(p, dir, "sections");
    bc_plot_destroy(p);
    free(vx);
    free(vy);
    free(ox);
    free(oy);
    return s;
}

int bend_write(const char *dir, int argc, char **argv, const bc_design *design,
               const bend_input *in, const bend_result *r)
{
    if (cli_make_dir(dir))
        return CLI_FAILED;
    char tmp[4096];
    FILE *f = cli_file_open(dir, "bend.csv", tmp, sizeof tmp);
    if (!f)
        return CLI_FAILED;
    write_csv(f, in, r);
    if (cli_file_commit(f, dir, "bend.csv", tmp))
        return CLI_FAILED;
    cJSON *result = result_json(in, r);
    if (cli_write_json(dir, "bend.json", result)) {
        cJSON_Delete(result);
        return CLI_FAILED;
    }
    int s = write_plots(dir, in, r);
    if (s == CLI_OK)
        s = write_sections(dir, in, &r->curve[2]);
    if (s) {
        cJSON_Delete(result);
        return s;
    }
    char *input = bc_design_to_json(design);
    cJSON *jin = cJSON_Parse(input);
    bc_io_free(input);
    return cli_write_run_json(dir, argc, argv, jin, result);
}
