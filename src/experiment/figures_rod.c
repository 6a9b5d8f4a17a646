/* The inflation and rod figures (exp_figures.h) of Jones et al. (Nature 599, 229, 2021),
 * each the bend or rod experiment defined as `bubblecast bend` and `bubblecast rod` define
 * it from the options quoted above each run:
 *
 *   3b  kappa R^2/h_f against P R/(G h_f) for VPS-16, R = 1.6 mm, h_f = 130, 165, 273 um,
 *       P in [0, 60 kPa] (121 points): the scaling law (Eq. 3, kappa R^2/h_f = C p^alpha,
 *       C = 0.52, alpha = 3.72) is one line in these axes; the energy model and the FEM end
 *       at their limit points. Their exponent is the log-log slope of kappa R against p over
 *       kappa R in [1e-2, 0.1], their prefactor the rescaled curvature at p = 1;
 *   3d  the blocking force F L^2/B of a planar cantilever (L = 1 m, B = 1 N m^2) whose tip
 *       rests on a plate at its height, kappa_n L in [0, 3.65] (74 points): the linear beam
 *       3/2 kappa_n L and the elastica, against the propped elastica solved by
 *       shooting (tests/data/blocking_force_elastica.csv);
 *   4d  the free-hang length l/L of a muscle hanging under its weight (the depth of its
 *       lowest point below the clamp over L: what the paper's photographs measure, Fig. 4a;
 *       not the clamp-to-tip distance, which a coil's tip tucked up inside it shortens)
 *       (VPS-16, R = 1.6 mm,
 *       L = 320 mm, h_f = 0.14, 0.17, 0.22 mm), P in [0, 34 kPa] (69 points, a sweep with
 *       self-contact); the pressure of half contraction and the least l/L (the paper: about
 *       0.2 at the self-contact limit);
 *   4e  the same against the scaling law's group (P/G)(R/h_f)^((alpha - 1)/alpha), in which
 *       the half-contraction points collapse (their spread, against that in P R/(G h_f));
 *   4f  the force pulling the 0.17 mm muscle down from its hanging state against the
 *       elongation, at 20, 24, 28 kPa, and its initial stiffness. */
#include "experiment/figures_internal.h"

#include "bubblecast/exp_bend.h"
#include "bubblecast/exp_rod.h"
#include "bubblecast/material.h"
#include "bubblecast/plot.h"
#include "io/result_rod.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define MM  BC_FIG_MM
#define UM  BC_FIG_UM
#define KPA BC_FIG_KPA

/* The design of the casting options --material NAME --radius R: the default recipe with
 * that material and radius (bc_free it); NULL, the figure failed, if it cannot be made. */
static bc_design *cast_design(bc_figure *g, const char *material, double radius)
{
    bc_design *d = bc_malloc(sizeof *d);
    if (!d) {
        bc_fig_fail(g, BC_ERR_NOMEM, "out of memory");
        return NULL;
    }
    bc_design_init(d);
    int st = bc_material_find(material, &d->cast.material);
    if (st != BC_OK) {
        bc_fig_fail(g, st, "%s", bc_last_error());
        bc_free(d);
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

/* The rod experiment run; NULL, the figure failed, if it failed (as the rod command fails:
 * on any status but BC_OK). */
static bc_exp_rod_result *rod_run(bc_figure *g, const char *what, const bc_exp_rod_def *def)
{
    bc_exp_rod_result *r = NULL;
    int st = bc_exp_rod_run(def, NULL, &r);
    if (st != BC_OK || !r) {
        bc_fig_fail(g, st != BC_OK ? st : BC_ERR_NOMEM, "%s: %s", what,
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

/* ---- Fig. 3b: the rescaled curvature ----------------------------------------------- */

enum { BEND_CAP = 256 };

void bc_fig_3b(bc_exp_figures_result *r)
{
    bc_figure *g = bc_fig_begin(
        r, "3b", BC_FIGURES_3B,
        "kappa R^2/h_f against P R/(G h_f): the scaling law (Eq. 3, C = 0.52, alpha = 3.72), "
        "the energy model and the cross-section FEM, VPS-16, R = 1.6 mm, h_f = 130, 165, "
        "273 \u00b5m",
        "series,rescaled_pressure,rescaled_curvature,pressure_Pa", 3,
        "Fig. 3b: rescaled curvature, VPS-16, R = 1.6 mm", "rescaled pressure P R / (G h_f)",
        "rescaled curvature kappa R^2 / h_f");
    if (!g)
        return;
    g->xlog = g->ylog = 1;
    g->xmin = 0.1;
    g->xmax = 3;
    g->ymin = 1e-4;
    g->ymax = 10;
    g->entries_key = "models";
    const char *hf[3] = {"130um", "165um", "273um"}; /* the series' names, ASCII */
    const char *hf_text[3] = {"130 \u00b5m", "165 \u00b5m", "273 \u00b5m"};
    const double h_f[3] = {130 * UM, 165 * UM, 273 * UM};
    double law_x[2] = {NAN, NAN}, law_y[2] = {NAN, NAN};
    double *buf = bc_malloc(sizeof(double) * 5 * BEND_CAP);
    bc_design *d = buf ? cast_design(g, "VPS-16", 1.6 * MM) : NULL;
    int s = d ? BC_OK : bc_fig_fail(g, BC_ERR_NOMEM, "out of memory");
    double *p = buf, *x = buf + BEND_CAP, *kap = buf + 2 * BEND_CAP, *y = buf + 3 * BEND_CAP,
           *kr = buf + 4 * BEND_CAP;
    for (int k = 0; s == BC_OK && k < 3; k++) {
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
        if (!res || (st != BC_OK && st != BC_LIMIT_POINT)) {
            s = bc_fig_fail(g, st != BC_OK && st != BC_LIMIT_POINT ? st : BC_ERR_NOMEM,
                            "h_f = %s: %s", hf_text[k], bc_last_error());
            bc_exp_bend_destroy(res);
            break;
        }
        const bc_bend_input *in = &res->input;
        double R = in->radius, G = in->shear_modulus, h = in->h_f;
        int np = finite_values(in->pressure, in->np, p, BEND_CAP);
        if (np < 2) {
            s = bc_fig_fail(g, BC_ERR_NO_CONVERGENCE, "bend gave %d pressures", np);
            bc_exp_bend_destroy(res);
            break;
        }
        for (int i = 0; i < np; i++)
            x[i] = p[i] * R / (G * h);
        const char *model[3] = {"scaling", "energy", "fem"};
        for (int mdl = 0; s == BC_OK && mdl < 3; mdl++) {
            const bc_bend_curve *c = &res->bend.curve[mdl]; /* scaling, energy, fem */
            int n = c->ran && c->kappa ? finite_values(c->kappa, c->points, kap, BEND_CAP) : 0;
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
                s = bc_fig_series(g, series, NULL, x, y, p, n, BC_PLOT_LINE, k, false, true);
                continue;
            }
            snprintf(label, sizeof label, "%s, h_f = %s", mdl == 1 ? "energy" : "FEM", hf_text[k]);
            s = bc_fig_series(g, series, label, x, y, p, n,
                              mdl == 1 ? BC_PLOT_LINE : BC_PLOT_MARKERS, k, true, true);
            bc_figure_record *e = bc_fig_entry(g);
            bc_fig_text(e, "h_f", hf[k]);
            bc_fig_text(e, "model", model[mdl]);
            double plim = c->has_limit ? c->limit_pressure : NAN,
                   klim = c->has_limit ? c->limit_kappa : NAN;
            bc_fig_number(e, "limit_pressure", plim);
            bc_fig_number(e, "limit_kappa_R", klim * R);
            bc_fig_number(e, "limit_rescaled_pressure", plim * R / (G * h));
            /* the exponent over the fitted range's start, kappa R in [1e-2, 0.1] */
            for (int i = 0; i < n; i++)
                kr[i] = kap[i] * R;
            bc_fig_number(e, "exponent", bc_fig_loglog_slope(x, kr, n, 1e-2, 0.1));
            /* the prefactor C of kappa R^2/h_f = C p^3.72 at p = 1, by interpolation */
            double at1 = NAN;
            for (int i = 1; i < n; i++)
                if (x[i - 1] <= 1 && x[i] >= 1)
                    at1 = y[i - 1] + (y[i] - y[i - 1]) * (1 - x[i - 1]) / (x[i] - x[i - 1]);
            bc_fig_number(e, "rescaled_curvature_at_p_1", at1);
        }
        bc_exp_bend_destroy(res);
    }
    bc_free(d);
    bc_free(buf);
    if (s == BC_OK)
        bc_fig_series(g, "law", "Eq. 3, C = 0.52", law_x, law_y, NULL, 2, BC_PLOT_DASHED, 4, true,
                      false);
    bc_fig_check(g, "law_exponent", 3.72);
    bc_fig_check(g, "law_prefactor", 0.52);
}

/* ---- Fig. 3d: the blocking force --------------------------------------------------- */

enum { ROD_CAP = 128 };

void bc_fig_3d(bc_exp_figures_result *r)
{
    bc_figure *g = bc_fig_begin(r, "3d", BC_FIGURES_3D,
                                "blocking force F L^2/B against kappa_n L of a cantilever whose "
                                "tip rests on a plate at its height: linear beam 3/2 kappa_n L "
                                "and the elastica (the rod engine, planar)",
                                "series,kappa_n_L,F_L2_over_B", 2, "Fig. 3d: blocking force",
                                "natural curvature kappa_n L", "blocking force F L^2 / B");
    if (!g)
        return;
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
    double *buf = bc_malloc(sizeof(double) * 3 * ROD_CAP);
    if (!buf) {
        bc_fig_fail(g, BC_ERR_NOMEM, "out of memory");
        return;
    }
    double *k = buf, *f = buf + ROD_CAP, *lin = buf + 2 * ROD_CAP;
    bc_exp_rod_result *res = rod_run(g, "the blocked cantilever", &def);
    int n = res ? rod_values(res, "kappa_n", k, ROD_CAP) : 0;
    if (res && (rod_values(res, "force", f, ROD_CAP) != n ||
                rod_values(res, "force_linear", lin, ROD_CAP) != n)) {
        bc_fig_fail(g, BC_ERR_NO_CONVERGENCE, "the forces do not match the curvatures");
        n = 0;
    }
    /* the propped elastica by shooting, 4 digits (tests/data/blocking_force_elastica.csv) */
    const double k_ref[5] = {0.45, 1.25, 2.05, 2.85, 3.65};
    const double f_ref[5] = {0.6757, 1.8901, 3.1434, 4.4672, 5.9064};
    double worst = 0;
    for (int i_ref = 0; i_ref < 5; i_ref++) {
        double fi = NAN;
        for (int i = 0; i < n; i++)
            if (fabs(k[i] - k_ref[i_ref]) < 1e-9)
                fi = f[i];
        worst = isfinite(fi) && isfinite(worst) ? fmax(worst, fabs(fi - f_ref[i_ref])) : NAN;
    }
    int s = g->status;
    if (s == BC_OK)
        s = bc_fig_curve(g, "linear", "linear beam, 3/2 kappa_n L", k, lin, n, BC_PLOT_LINE, 5);
    if (s == BC_OK)
        s = bc_fig_curve(g, "elastica", "elastica (rod)", k, f, n, BC_PLOT_DASHED, 1);
    if (s == BC_OK)
        bc_fig_curve(g, "shooting", "elastica by shooting", k_ref, f_ref, 5, BC_PLOT_MARKERS, 0);
    bc_fig_check(g, "force_at_3.65", n ? f[n - 1] : NAN);
    bc_fig_check(g, "linear_at_3.65", n ? lin[n - 1] : NAN);
    bc_fig_check(g, "largest_difference_from_shooting", worst);
    bc_exp_rod_destroy(res);
    bc_free(buf);
}

/* ---- Figs. 4d, 4e: the hanging muscles; 4f: pulling one ------------------------------ */

enum { HANG_POINTS = 512 };

typedef struct hang_curve {
    double h_f, R, G;
    int n;
    double p[HANG_POINTS], c[HANG_POINTS];
} hang_curve;

/* The three hanging muscles; BC_OK, or the status with the message in *why. */
static int hang_runs(hang_curve *hc, bc_figure *why)
{
    const char *what[3] = {"h_f = 0.14mm", "h_f = 0.17mm", "h_f = 0.22mm"};
    const double h_f[3] = {0.14 * MM, 0.17 * MM, 0.22 * MM};
    bc_design *d = cast_design(why, "VPS-16", 1.6 * MM);
    if (!d)
        return why->status;
    int s = BC_OK;
    for (int k = 0; s == BC_OK && k < 3; k++) {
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
        bc_exp_rod_result *r = rod_run(why, what[k], &def);
        if (!r) {
            s = why->status;
            break;
        }
        hc[k].h_f = r->input.h_f;
        hc[k].R = r->input.radius;
        hc[k].G = r->input.shear_modulus;
        hc[k].n = rod_values(r, "pressure", hc[k].p, HANG_POINTS);
        rod_values(r, "depth", hc[k].c, HANG_POINTS);
        bc_exp_rod_destroy(r);
    }
    bc_free(d);
    return s;
}

void bc_fig_4de(bc_exp_figures_result *r, bool want_d, bool want_e)
{
    hang_curve *hc = bc_calloc(3, sizeof *hc);
    double *x = bc_malloc(sizeof(double) * 2 * HANG_POINTS), *xr = x ? x + HANG_POINTS : NULL;
    bc_figure why; /* the runs' failure, for both figures */
    memset(&why, 0, sizeof why);
    snprintf(why.name, sizeof why.name, "%s", want_d ? "4d" : "4e");
    int s = hc && x ? hang_runs(hc, &why) : bc_fig_fail(&why, BC_ERR_NOMEM, "out of memory");
    for (int which = 0; which < 2; which++) {
        if (!(which == 0 ? want_d : want_e))
            continue;
        bc_figure *g = bc_fig_begin(
            r, which == 0 ? "4d" : "4e", which == 0 ? BC_FIGURES_4D : BC_FIGURES_4E,
            which == 0 ? "free-hang length l/L (the lowest point's depth below the clamp over L) "
                         "of a muscle hanging under its "
                         "weight against P, quasi-static loading with self-contact, VPS-16, "
                         "R = 1.6 mm, L = 320 mm, h_f = 0.14, 0.17, 0.22 mm"
                       : "the same against the scaling law's group (P/G)(R/h_f)^((alpha-1)/"
                         "alpha), alpha = 3.72, in which kappa_n R is one function for every h_f",
            which == 0 ? "series,pressure_kPa,l_over_L" : "series,law_pressure_group,l_over_L", 2,
            which == 0 ? "Fig. 4d: hanging muscles, VPS-16, R = 1.6 mm, L = 320 mm"
                       : "Fig. 4e: the same against the scaling law's pressure group",
            which == 0 ? "pressure P [kPa]" : "(P / G) (R / h_f)^((alpha - 1) / alpha)",
            "free-hang length l / L");
        if (!g)
            break;
        g->ymin = 0;
        g->ymax = 1.05;
        g->entries_key = "muscles";
        int sf = s;
        if (s != BC_OK) {
            g->status = why.status;
            snprintf(g->message, sizeof g->message, "%s", why.message);
        }
        double cross[3] = {NAN, NAN, NAN}, cross_pr[3] = {NAN, NAN, NAN}, least[3];
        for (int k = 0; sf == BC_OK && k < 3; k++) {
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
            sf = bc_fig_curve(g, series, label, x, hc[k].c, hc[k].n, BC_PLOT_LINE_MARKERS, k);
            cross[k] = bc_fig_crossing(x, hc[k].c, hc[k].n, 0.5);
            cross_pr[k] = bc_fig_crossing(xr, hc[k].c, hc[k].n, 0.5);
            bc_figure_record *e = bc_fig_entry(g);
            bc_fig_number(e, "h_f", hc[k].h_f);
            bc_fig_number(e,
                          which == 0 ? "half_contraction_pressure_kPa" : "half_contraction_group",
                          cross[k]);
            bc_fig_number(e, "half_contraction_PR_over_Gh_f", cross_pr[k]);
            bc_fig_number(e, "least_l_over_L", least[k]);
        }
        if (which == 1) {
            /* the collapse: the spread of the half-contraction point in either group */
            double lo = fmin(cross[0], fmin(cross[1], cross[2]));
            double hi = fmax(cross[0], fmax(cross[1], cross[2]));
            double lo2 = fmin(cross_pr[0], fmin(cross_pr[1], cross_pr[2]));
            double hi2 = fmax(cross_pr[0], fmax(cross_pr[1], cross_pr[2]));
            bc_fig_check(g, "spread_in_the_law_group", (hi - lo) / (0.5 * (hi + lo)));
            bc_fig_check(g, "spread_in_PR_over_Gh_f", (hi2 - lo2) / (0.5 * (hi2 + lo2)));
        }
        bc_fig_check(g, "least_l_over_L_paper", 0.2);
    }
    bc_free(hc);
    bc_free(x);
}

void bc_fig_4f(bc_exp_figures_result *r)
{
    bc_figure *g = bc_fig_begin(r, "4f", BC_FIGURES_4F,
                                "force against elongation of the hanging 0.17 mm muscle pulled "
                                "down at its end at fixed pressures 20, 24, 28 kPa (from its "
                                "hanging state to 90% of the slack)",
                                "series,elongation_mm,force_mN", 2,
                                "Fig. 4f: pulling the hanging muscle, h_f = 0.17 mm",
                                "elongation from the hanging state [mm]", "force [mN]");
    if (!g)
        return;
    g->entries_key = "pressures";
    const char *pressures[3] = {"20kPa", "24kPa", "28kPa"};
    const double pressure[3] = {20 * KPA, 24 * KPA, 28 * KPA};
    double *buf = bc_malloc(sizeof(double) * 2 * ROD_CAP);
    bc_design *d = buf ? cast_design(g, "VPS-16", 1.6 * MM) : NULL;
    int s = d ? BC_OK : bc_fig_fail(g, BC_ERR_NOMEM, "out of memory");
    double *e = buf, *f = buf ? buf + ROD_CAP : NULL;
    for (int k = 0; s == BC_OK && k < 3; k++) {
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
        bc_exp_rod_result *res = rod_run(g, pressures[k], &def);
        if (!res) {
            s = g->status;
            break;
        }
        int n = rod_values(res, "elongation", e, ROD_CAP);
        if (rod_values(res, "force", f, ROD_CAP) != n || n < 2) {
            s = bc_fig_fail(g, BC_ERR_NO_CONVERGENCE, "%s: the forces do not match the elongations",
                            pressures[k]);
            bc_exp_rod_destroy(res);
            break;
        }
        for (int i = 0; i < n; i++) {
            e[i] *= 1e3;
            f[i] *= 1e3;
        }
        char series[16], label[24];
        snprintf(series, sizeof series, "P_%s", pressures[k]);
        snprintf(label, sizeof label, "P = %s", pressures[k]);
        s = bc_fig_curve(g, series, label, e, f, n, BC_PLOT_LINE, k);
        bc_figure_record *o = bc_fig_entry(g);
        bc_fig_text(o, "pressure", pressures[k]);
        bc_fig_number(o, "initial_stiffness_N_per_m", n > 1 ? f[1] / e[1] : NAN);
        bc_fig_number(o, "largest_elongation_mm", n ? e[n - 1] : NAN);
        bc_fig_number(o, "largest_force_mN", n ? f[n - 1] : NAN);
        bc_exp_rod_destroy(res);
    }
    bc_free(d);
    bc_free(buf);
}
