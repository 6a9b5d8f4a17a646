/* The cast figures (exp_figures.h) of Jones et al. (Nature 599, 229, 2021):
 *
 *   2b  Eq. 1, h_i/R = 1.34 Ca^(2/3) / (1 + beta 1.34 Ca^(2/3)), beta = 2.65, for
 *       Ca in [1e-3, 1e2] (121 points, log-spaced), against Bretherton's 1.34 Ca^(2/3) and
 *       the saturation 1/beta; checked against Eq. 1 evaluated to three digits
 *       (tests/data/film_thickness_eq1.csv);
 *   2c  three casts (bc_cast_run), VPS-32, Ca = 3, tau_w = 300 s, R = 1.6, 2.4, 3.2 mm, 361
 *       points of h(psi), with the angle psi* where the drained film meets the bath
 *       (an independent nested shooting of the bath's meniscus: 43, 52, 58 deg,
 *       tests/data/bath_contact_angle.csv); Eq. 2's h_f ~ sqrt(R);
 *   2d  the membrane against the waiting time tau_w in [0, 600 s] (41 points), R = 2.4 mm:
 *       Eq. 2, and the drainage with the memory of the deposited h_i (Ca = 3), with the
 *       95 % band of the material's scatter (BC_FIGURES_SD_*; the paper gives none):
 *       BC_FIGURES_BAND_SAMPLES draws of (mu0, tau_c, n, rho, R), the 2.5 % and 97.5 %
 *       quantiles of the finite h_f (NaN with fewer than 40); Eq. 2 predicts the ratio
 *       h_f(tau_w)/h_f(0) = (tau_c / (tau_c - tau_w))^((n + 1)/2);
 *   2d_sample  h_f along a 1 m sample (51 points): the bubble blown at 60 s at Ca = 3 and
 *       pushed at that speed U deposits at t = 60 s + x/U, where the melt is thicker (a
 *       larger Ca, a thicker h_i); drainage starts at tau_w = 300 s or at the deposit if
 *       later, and ends at the cure. */
#include "experiment/figures_internal.h"

#include "bubblecast/cast.h"
#include "bubblecast/material.h"
#include "bubblecast/plot.h"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define PI 3.14159265358979323846

/* ---- Fig. 2b: Eq. 1 --------------------------------------------------------------- */

void bc_fig_2b(bc_exp_figures_result *r)
{
    bc_figure *g = bc_fig_begin(
        r, "2b", BC_FIGURES_2B, "deposited film h_i/R against Ca, Eq. 1 with beta = 2.65",
        "series,ca,h_i_over_R", 2, "Fig. 2b: the film a bubble leaves (Eq. 1)",
        "capillary number Ca = mu U / gamma", "h_i / R");
    if (!g)
        return;
    g->xlog = g->ylog = 1;
    g->ymin = 1e-2;
    g->ymax = 1;
    enum { N = 121 };
    double ca[N], eq1[N], bre[N], sat[N];
    const double beta = BC_CAST_BETA_DEFAULT, R = 1; /* h_i/R does not depend on R */
    for (int i = 0; i < N; i++) {
        ca[i] = pow(10, -3 + 5.0 * i / (N - 1));
        eq1[i] = bc_cast_film_thickness(R, ca[i], beta);
        bre[i] = BC_CAST_BRETHERTON * pow(ca[i], 2.0 / 3.0);
        sat[i] = 1 / beta;
    }
    /* Eq. 1 evaluated to three digits (tests/data/film_thickness_eq1.csv) */
    const double ca_ref[6] = {1e-3, 1e-2, 0.1, 1, 3, 10};
    const double h_ref[6] = {0.0129, 0.0534, 0.164, 0.294, 0.332, 0.356};
    double worst = 0;
    for (int k = 0; k < 6; k++)
        worst = fmax(worst, fabs(bc_cast_film_thickness(R, ca_ref[k], beta) - h_ref[k]) / h_ref[k]);
    int s = bc_fig_curve(g, "eq1", "Eq. 1, beta = 2.65", ca, eq1, N, BC_PLOT_LINE, 0);
    if (s == BC_OK)
        s = bc_fig_curve(g, "bretherton", "Bretherton, 1.34 Ca^(2/3)", ca, bre, N - 40,
                         BC_PLOT_DASHED, 1);
    if (s == BC_OK)
        s = bc_fig_curve(g, "saturation", "saturation, 1/beta", ca, sat, N, BC_PLOT_DASHED, 2);
    if (s == BC_OK)
        bc_fig_curve(g, "table", "Eq. 1, table to 3 digits", ca_ref, h_ref, 6, BC_PLOT_MARKERS, 3);
    bc_fig_check(g, "h_i_over_R_at_ca_3", bc_cast_film_thickness(R, 3, beta));
    bc_fig_check(g, "saturation", 1 / beta);
    bc_fig_check(g, "largest_relative_difference_from_table", worst);
}

/* ---- Fig. 2c: the wall of three casts ---------------------------------------------- */

void bc_fig_2c(bc_exp_figures_result *r)
{
    bc_figure *g =
        bc_fig_begin(r, "2c", BC_FIGURES_2C,
                     "wall thickness h(psi) of VPS-32 casts, tau_w = 300 s, Ca = 3, "
                     "R = 1.6, 2.4, 3.2 mm: drained film matched to the bath",
                     "series,psi_deg,h_mm", 2, "Fig. 2c: the wall of VPS-32 casts, tau_w = 300 s",
                     "central angle psi [deg] (0 at the top)", "wall thickness h [mm]");
    if (!g)
        return;
    g->entries_key = "casts";
    const double radii[3] = {1.6e-3, 2.4e-3, 3.2e-3}, psi_ref[3] = {43, 52, 58};
    bc_cast_result *c = bc_malloc(sizeof *c);
    double *x = bc_malloc(sizeof(double) * BC_PROFILE_MAX_POINTS);
    double *y = bc_malloc(sizeof(double) * BC_PROFILE_MAX_POINTS);
    int s = c && x && y ? BC_OK : bc_fig_fail(g, BC_ERR_NOMEM, "out of memory");
    double h_f_eq2[3] = {NAN, NAN, NAN};
    for (int k = 0; s == BC_OK && k < 3; k++) {
        bc_cast_def def = bc_cast_def_default();
        def.radius = radii[k];
        def.wait_time = 300;
        def.profile_points = 361;
        int st = bc_cast_run(&def, c);
        if (st != BC_OK) {
            s = bc_fig_fail(g, st, "R = %g mm: %s", radii[k] * 1e3, bc_last_error());
            break;
        }
        for (int i = 0; i < c->n; i++) {
            x[i] = c->psi[i] * 180 / PI;
            y[i] = c->h[i] * 1e3;
        }
        char series[16], label[48];
        snprintf(series, sizeof series, "R_%.1fmm", radii[k] * 1e3);
        snprintf(label, sizeof label, "R = %.1f mm", radii[k] * 1e3);
        s = bc_fig_curve(g, series, label, x, y, c->n, BC_PLOT_LINE, k);
        double cx = c->bath.contact_psi * 180 / PI,
               cy = bc_cast_thickness_at(c, c->bath.contact_psi) * 1e3;
        snprintf(series, sizeof series, "contact_%.1fmm", radii[k] * 1e3);
        if (s == BC_OK)
            s = bc_fig_curve(g, series, k == 0 ? "film meets bath, psi*" : NULL, &cx, &cy, 1,
                             BC_PLOT_MARKERS, k);
        bc_figure_record *e = bc_fig_entry(g);
        bc_fig_number(e, "radius", radii[k]);
        bc_fig_number(e, "h_i", c->h_i);
        bc_fig_number(e, "h_f", c->h_f);
        bc_fig_number(e, "h_f_eq2", c->h_f_eq2);
        bc_fig_number(e, "contact_psi_deg", cx);
        bc_fig_number(e, "contact_psi_deg_shooting", psi_ref[k]);
        double hmax = 0;
        for (int i = 0; i < c->n; i++)
            hmax = fmax(hmax, c->h[i]);
        bc_fig_number(e, "max_thickness", hmax);
        bc_fig_flags(e, "flags", c->flags);
        h_f_eq2[k] = c->h_f_eq2;
    }
    bc_free(c);
    bc_free(x);
    bc_free(y);
    /* Eq. 2: h_f grows as sqrt(R), whatever the material's values */
    bc_fig_check(g, "h_f_eq2_ratio_3.2mm_over_1.6mm", h_f_eq2[2] / h_f_eq2[0]);
}

/* ---- Fig. 2d: the membrane against the waiting time, and along a sample ------------ */

/* The 2.5% and 97.5% quantiles of BC_FIGURES_BAND_SAMPLES draws, over the finite ones
 * (sorted in place); NaN when fewer than 40 are finite. */
static void quantiles(double *v, double *lo, double *hi)
{
    int m = 0;
    for (int k = 0; k < BC_FIGURES_BAND_SAMPLES; k++)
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
    q.mu0 *= 1 + gsl_ran_gaussian(rng, BC_FIGURES_SD_MU0);
    q.cure_time += gsl_ran_gaussian(rng, BC_FIGURES_SD_CURE_TIME);
    q.exponent += gsl_ran_gaussian(rng, BC_FIGURES_SD_EXPONENT);
    q.density *= 1 + gsl_ran_gaussian(rng, BC_FIGURES_SD_DENSITY);
    *R = radius + gsl_ran_gaussian(rng, BC_FIGURES_SD_RADIUS);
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

void bc_fig_2d(bc_exp_figures_result *r)
{
    bc_figure *g = bc_fig_begin(r, "2d", BC_FIGURES_2D,
                                "membrane h_f against the waiting time, VPS-32, R = 2.4 mm: Eq. 2, "
                                "the drainage with the memory of h_i (Ca = 3), and the 95% band "
                                "of the material's scatter",
                                "series,tau_w_s,h_f_um", 2,
                                "Fig. 2d: the membrane against the waiting time (Eq. 2), "
                                "R = 2.4 mm",
                                "waiting time tau_w [s]", "membrane h_f [\u00b5m]");
    if (!g)
        return;
    bc_cast_def def = bc_cast_def_default();
    def.radius = 2.4e-3;
    const bc_material m = def.material;
    enum { N = 41, NX = 51, ROWS = 64 }; /* rows: abscissae of a band, at most */
    double w[N], eq2[N], mem[N], lo[N], hi[N];
    for (int i = 0; i < N; i++)
        w[i] = eq2[i] = mem[i] = lo[i] = hi[i] = NAN;
    double *samples = bc_malloc(sizeof(double) * BC_FIGURES_BAND_SAMPLES * ROWS);
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    int s = samples && rng ? BC_OK : bc_fig_fail(g, BC_ERR_NOMEM, "out of memory");
    /* the deposited film at Ca = 3 remembered (bubble blown at tau_w) */
    const double h_i = bc_cast_film_thickness(def.radius, def.ca, def.beta);
    for (int i = 0; s == BC_OK && i < N; i++) {
        w[i] = 600.0 * i / (N - 1);
        int st = bc_cast_eq2(&m, def.radius, w[i], def.gravity, &eq2[i]);
        if (st != BC_OK)
            s = bc_fig_fail(g, st, "%s", bc_last_error());
        double J = bc_material_fluidity_integral(&m, w[i], m.cure_time);
        mem[i] = bc_cast_apex_thickness(def.radius, m.density, def.gravity, J, h_i) * 1e6;
        eq2[i] *= 1e6;
    }
    if (s == BC_OK) {
        gsl_rng_set(rng, 1);
        for (int k = 0; k < BC_FIGURES_BAND_SAMPLES; k++) {
            double R, h;
            bc_material q = draw_material(rng, &m, def.radius, &R);
            for (int i = 0; i < N; i++)
                samples[(size_t)i * BC_FIGURES_BAND_SAMPLES + k] =
                    bc_cast_eq2(&q, R, w[i], def.gravity, &h) == BC_OK ? h * 1e6 : NAN;
        }
        for (int i = 0; i < N; i++)
            quantiles(samples + (size_t)i * BC_FIGURES_BAND_SAMPLES, &lo[i], &hi[i]);
    }
    if (s == BC_OK)
        s = bc_fig_curve(g, "eq2", "Eq. 2", w, eq2, N, BC_PLOT_LINE, 0);
    if (s == BC_OK)
        s = bc_fig_curve(g, "with_memory", "with the memory of h_i (Ca = 3)", w, mem, N,
                         BC_PLOT_LINE, 1);
    if (s == BC_OK)
        bc_fig_band(g, "95% band of the scatter", w, lo, hi, N, 2);
    bc_fig_check(g, "h_f_eq2_at_300s", eq2[N / 2]);
    bc_fig_check(g, "h_f_memory_at_300s", mem[N / 2]);
    bc_fig_check(g, "band_at_300s_low", lo[N / 2]);
    bc_fig_check(g, "band_at_300s_high", hi[N / 2]);
    /* h_f ~ (tau_c / (tau_c - tau_w))^((n + 1)/2): the ratio between 0 and 300 s */
    bc_fig_check(g, "ratio_300s_over_0s", eq2[N / 2] / eq2[0]);
    bc_fig_check(g, "ratio_predicted",
                 pow(m.cure_time / (m.cure_time - 300), (m.exponent + 1) / 2));
    g->extra_key = "scatter";
    bc_fig_number(&g->extra, "mu0_relative", BC_FIGURES_SD_MU0);
    bc_fig_number(&g->extra, "cure_time", BC_FIGURES_SD_CURE_TIME);
    bc_fig_number(&g->extra, "exponent", BC_FIGURES_SD_EXPONENT);
    bc_fig_number(&g->extra, "density_relative", BC_FIGURES_SD_DENSITY);
    bc_fig_number(&g->extra, "radius", BC_FIGURES_SD_RADIUS);
    bc_fig_number(&g->extra, "samples", BC_FIGURES_BAND_SAMPLES);

    /* The second reading: h_f along a meter-long sample. */
    bc_figure *g2 = bc_fig_begin(r, "2d_sample", BC_FIGURES_2D,
                                 "membrane h_f along a 1 m sample, VPS-32, R = 2.4 mm, bubble at "
                                 "60 s and Ca = 3, tau_w = 300 s, with the 95% band",
                                 "series,x_m,h_f_um", 2,
                                 "Fig. 2d: the membrane along a meter-long sample, R = 2.4 mm",
                                 "position along the sample [m]", "membrane h_f [\u00b5m]");
    if (!g2) {
        gsl_rng_free(rng);
        bc_free(samples);
        return;
    }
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
        xlo[i] = xhi[i] = NAN;
    }
    int s2 = samples && rng ? BC_OK : bc_fig_fail(g2, BC_ERR_NOMEM, "out of memory");
    if (s2 == BC_OK) {
        gsl_rng_set(rng, 2);
        for (int k = 0; k < BC_FIGURES_BAND_SAMPLES; k++) {
            double R;
            bc_material q = draw_material(rng, &m, def.radius, &R);
            for (int i = 0; i < NX; i++)
                samples[(size_t)i * BC_FIGURES_BAND_SAMPLES + k] =
                    membrane_along(&q, R, &def, t_inj, tau_w, x[i]);
        }
        for (int i = 0; i < NX; i++)
            quantiles(samples + (size_t)i * BC_FIGURES_BAND_SAMPLES, &xlo[i], &xhi[i]);
    }
    if (s2 == BC_OK)
        s2 = bc_fig_curve(g2, "with_memory", "drainage with the memory of h_i", x, hx, NX,
                          BC_PLOT_LINE, 1);
    if (s2 == BC_OK)
        s2 = bc_fig_curve(g2, "eq2", "Eq. 2 (uniform)", x, e2, NX, BC_PLOT_DASHED, 0);
    if (s2 == BC_OK)
        bc_fig_band(g2, "95% band of the scatter", x, xlo, xhi, NX, 2);
    bc_fig_check(g2, "bubble_speed", U);
    bc_fig_check(g2, "deposit_time_at_1m", t_inj + 1 / U);
    bc_fig_check(g2, "mean_h_f", mean);
    bc_fig_check(g2, "variation_along_the_sample", (hmax - hmin) / mean);
    gsl_rng_free(rng);
    bc_free(samples);
}
