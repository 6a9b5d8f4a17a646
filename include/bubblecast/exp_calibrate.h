/* bubblecast: a lab's measurements back into the model, as experiments (experiment.h's life
 * cycle).
 *
 * The bend law's fit (bc_exp_fit_bend_*): the paper's scaling law (Jones et al., Nature 599,
 * 229, 2021, Eq. 3),
 *
 *     kappa R^2 / h_f = C (P R / (G h_f))^alpha,
 *
 * fitted to measured curvatures kappa at pressures P of actuators of radius R, membrane h_f
 * and shear modulus G (each per row or one for all). In log space the law is a straight line,
 * ln y = ln C + alpha ln x with y = kappa R^2 / h_f and x = P R / (G h_f), so the weighted
 * least squares has one minimiser, found directly (GSL's gsl_fit_wlinear), with no
 * starting guess and no iteration. Every row weighs by its relative error: equal ones when
 * no standard errors are given (the residuals' scatter then sets the standard errors), or
 * w = (kappa / kappa_se)^2. Only the rows whose kappa R lies in the law's range (1e-2 to 1 by
 * default: where the paper fitted it) enter the fit; the others are reported, not used.
 *
 * Or G alone (fit = BC_FIT_BEND_SHEAR_MODULUS) at the law's C and alpha: ln G is then the
 * weighted mean of (ln C + alpha ln(P R / h_f) - ln y) / alpha.
 *
 *     bc_exp_fit_bend_def def;
 *     bc_exp_fit_bend_def_init(&def);
 *     def.count = n; def.pressure = p; def.kappa = k;
 *     def.h_f_all = 165e-6; def.radius_all = 1.6e-3; def.shear_modulus_all = 250e3;
 *     bc_exp_fit_bend_result *r = NULL;
 *     int s = bc_exp_fit_bend_run(&def, NULL, &r);   // r->prefactor, r->exponent, ...
 *     bc_exp_fit_bend_destroy(r);
 *
 * Bad input (a row's value not finite or not positive, a quantity given neither per row nor
 * for all, fewer rows in the law's range than the fit needs, pressures that do not vary)
 * leaves *out NULL, bc_last_error() naming the row, the field, its value and unit. */
#ifndef BUBBLECAST_EXP_CALIBRATE_H
#define BUBBLECAST_EXP_CALIBRATE_H

#include "bubblecast/base.h"
#include "bubblecast/experiment.h"
#include "bubblecast/inflate.h"

#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum bc_fit_bend_kind {
    BC_FIT_BEND_LAW = 0,           ///< C and alpha
    BC_FIT_BEND_SHEAR_MODULUS = 1, ///< G, at the law's C and alpha
} bc_fit_bend_kind;

/* The name of a kind ("law", "shear_modulus"), and the kind of a name (-1: none). */
const char *bc_fit_bend_kind_name(int kind);
int bc_fit_bend_kind_find(const char *name);

typedef struct bc_exp_fit_bend_def {
    int fit;                     ///< bc_fit_bend_kind (default the law)
    int count;                   ///< rows, 1 to 10^6
    const double *pressure;      ///< P per row [Pa] (borrowed)
    const double *kappa;         ///< kappa per row [1/m]
    const double *kappa_se;      ///< its standard error per row [1/m] (NULL: unknown)
    const double *h_f;           ///< membrane per row [m] (NULL: h_f_all for every row)
    const double *radius;        ///< R per row [m] (NULL: radius_all)
    const double *shear_modulus; ///< G per row [Pa] (NULL: shear_modulus_all)
    double h_f_all;              ///< [m] (NaN: the rows must give it)
    double radius_all;           ///< [m]
    double shear_modulus_all;    ///< [Pa]
    bc_scaling_law law;          ///< the G fit's C and alpha; the range of kappa R kept
} bc_exp_fit_bend_def;

typedef struct bc_exp_fit_bend_result {
    int status;
    int fit;                  ///< bc_fit_bend_kind
    double prefactor;         ///< C (fitted, or the law's for a G fit)
    double prefactor_se;      ///< its standard error (0 when not fitted)
    double exponent;          ///< alpha
    double exponent_se;
    double correlation;       ///< of C and alpha's estimates (0 when not both fitted)
    double shear_modulus;     ///< G [Pa] (fitted, or NaN for a law fit)
    double shear_modulus_se;  ///< [Pa]
    double rms_log_residual;  ///< of ln y over the rows used [-]
    double chi2_dof;          ///< the weighted residuals' chi^2 per degree of freedom
    bool weighted;            ///< standard errors of kappa were given
    int rows;                 ///< rows given
    int used;                 ///< rows in the law's range, fitted
    int dof;                  ///< used minus the parameters
    double kappa_r_min, kappa_r_max; ///< the range of kappa R of the rows used
    /* per row: */
    double *x;                ///< P R / (G h_f) [-]
    double *y;                ///< kappa R^2 / h_f [-]
    double *kappa_r;          ///< kappa R [-]
    bool *kept;               ///< in the law's range
    double *residual;         ///< ln y - ln(C x^alpha) (also for rows not kept)
    unsigned flags;           ///< BC_FLAG_OUTSIDE_FIT when rows were left out
    char message[256];        ///< rows left out, or why it failed
} bc_exp_fit_bend_result;

void bc_exp_fit_bend_def_init(bc_exp_fit_bend_def *def);
int bc_exp_fit_bend_run(const bc_exp_fit_bend_def *def, const bc_observer *obs,
                        bc_exp_fit_bend_result **out);
void bc_exp_fit_bend_destroy(bc_exp_fit_bend_result *r);
/* The result as `bubblecast fit-bend --format json` prints it; free with bc_io_free. */
char *bc_exp_fit_bend_json(const bc_exp_fit_bend_result *r);
/* The fit of a table as `bubblecast fit-bend` reads it: table is a CSV's text, or "@path"
 * of its file (label names it in messages; NULL: the path or "table"); its columns
 * pressure_kPa or pressure_Pa, kappa_1_per_m or kappa_1_per_mm, and optionally h_f_um,
 * h_f_mm or h_f_m, radius_mm or radius_m, shear_modulus_kPa, _MPa or _Pa, kappa_se_1_per_m
 * or kappa_se_1_per_mm (other columns ignored). options_json: the command's options without
 * their dashes ({"radius": "1.6mm", "material": "VPS-16", "hf": "165um", "shear_modulus",
 * "fit": "law" or "shear_modulus", "prefactor", "exponent", "range": "0.01:1"}), each a value
 * for every row where the table has no column. Bad input (the table, an option, a quantity
 * given neither way) leaves *out NULL with the command line's message. */
int bc_exp_fit_bend_table(const char *table, const char *label, const char *options_json,
                          bc_exp_fit_bend_result **out);
/* The law as a design file's "inflation" names it (law.json): {"model": "scaling",
 * "prefactor", "exponent", their standard errors, the range of kappa R fitted}. */
char *bc_exp_fit_bend_law_json(const bc_exp_fit_bend_result *r);

#ifdef __cplusplus
}
#endif
#endif
