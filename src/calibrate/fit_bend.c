/* The scaling law's fit to measured curvatures (exp_calibrate.h).
 *
 * Model (Jones et al., Nature 599, 229, 2021, Eq. 3): kappa R^2 / h_f = C (P R / (G h_f))^alpha.
 * With y = kappa R^2 / h_f and x = P R / (G h_f), ln y = ln C + alpha ln x: linear in
 * (ln C, alpha). The weighted least squares over the rows kept,
 *     min sum_i w_i (ln y_i - ln C - alpha ln x_i)^2,
 * is solved directly (gsl_fit_wlinear, the straight line's closed form). Weights: w_i = (kappa_i / se_i)^2 when the
 * standard errors of kappa are given (the variance of ln kappa is (se / kappa)^2 to first
 * order); 1 otherwise, and then the covariance is scaled by s^2 = chi^2 / (N - 2), the
 * residuals' own variance. se(C) = C se(ln C) (delta method); the correlation is that of
 * ln C and alpha's estimates.
 *
 * G alone at the law's C and alpha: z_i = ln C + alpha ln(P_i R_i / h_i) - ln y_i equals
 * alpha ln G + e_i, so alpha ln G is z's weighted mean; se(ln G) = se(mean) / alpha, from
 * the given weights or the scatter of z (N - 1 degrees of freedom). */
#include "bubblecast/exp_calibrate.h"
#include "bubblecast/material.h"
#include "bubblecast/options.h"
#include "bubblecast/table.h"

#include "core/core.h"
#include "io/options_json.h"

#include <cjson/cJSON.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_fit.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { ROWS_MAX = 1000000 };

static const char *const k_kinds[] = {"law", "shear_modulus"};

const char *bc_fit_bend_kind_name(int kind)
{
    return kind >= 0 && kind <= BC_FIT_BEND_SHEAR_MODULUS ? k_kinds[kind] : "unknown";
}

int bc_fit_bend_kind_find(const char *name)
{
    for (int k = 0; name && k <= BC_FIT_BEND_SHEAR_MODULUS; k++)
        if (strcmp(name, k_kinds[k]) == 0)
            return k;
    return -1;
}

void bc_exp_fit_bend_def_init(bc_exp_fit_bend_def *def)
{
    memset(def, 0, sizeof *def);
    def->fit = BC_FIT_BEND_LAW;
    def->h_f_all = def->radius_all = def->shear_modulus_all = NAN;
    def->law = bc_scaling_law_default();
}

/* A row's quantity: its own or the one for all; finite and > 0. */
static int quantity(const double *per_row, double all, int i, const char *name,
                    const char *unit, double scale, double *out)
{
    double v = per_row ? per_row[i] : all;
    if (!per_row && isnan(all))
        return bc_error(BC_ERR_INVALID, "%s: not given: a column for each row, or one value "
                                        "for all", name);
    if (!(isfinite(v) && v > 0))
        return bc_error(BC_ERR_INVALID, "row %d: %s = %g %s: must be finite and > 0", i + 1,
                        name, v * scale, unit);
    *out = v;
    return BC_OK;
}

static int check_def(const bc_exp_fit_bend_def *d)
{
    if (!d)
        return bc_error(BC_ERR_INVALID, "fit-bend: the definition is NULL");
    if (d->fit < BC_FIT_BEND_LAW || d->fit > BC_FIT_BEND_SHEAR_MODULUS)
        return bc_error(BC_ERR_INVALID, "fit = %d: must be law (0) or shear_modulus (1)", d->fit);
    if (d->count < 1 || d->count > ROWS_MAX)
        return bc_error(BC_ERR_INVALID, "%d rows: a fit takes 1 to %d", d->count, ROWS_MAX);
    if (!d->pressure || !d->kappa)
        return bc_error(BC_ERR_INVALID, "fit-bend: the pressures and the curvatures are needed");
    const bc_scaling_law *l = &d->law;
    if (!(l->prefactor > 0 && isfinite(l->prefactor)) || !(l->exponent > 1 && l->exponent < 20))
        return bc_error(BC_ERR_INVALID, "law: C = %g, alpha = %g: C must be > 0 and alpha in "
                                        "(1, 20)", l->prefactor, l->exponent);
    if (!(l->fit_kappa_r_min >= 0 && l->fit_kappa_r_min < l->fit_kappa_r_max &&
          isfinite(l->fit_kappa_r_max)))
        return bc_error(BC_ERR_INVALID, "law: the range of kappa R kept, %g to %g: must be "
                                        "0 <= min < max", l->fit_kappa_r_min, l->fit_kappa_r_max);
    return BC_OK;
}

static bc_exp_fit_bend_result *new_result(int rows)
{
    bc_exp_fit_bend_result *r = bc_calloc(1, sizeof *r);
    if (!r)
        return NULL;
    r->x = bc_calloc((size_t)rows, sizeof *r->x);
    r->y = bc_calloc((size_t)rows, sizeof *r->y);
    r->kappa_r = bc_calloc((size_t)rows, sizeof *r->kappa_r);
    r->residual = bc_calloc((size_t)rows, sizeof *r->residual);
    r->kept = bc_calloc((size_t)rows, sizeof *r->kept);
    if (!r->x || !r->y || !r->kappa_r || !r->residual || !r->kept) {
        bc_exp_fit_bend_destroy(r);
        return NULL;
    }
    r->rows = rows;
    return r;
}

/* The rows: x, y, kappa R and whether kept, and each row's weight into w (NULL: none). */
static int rows_of(const bc_exp_fit_bend_def *d, bc_exp_fit_bend_result *r, double *w)
{
    int s;
    for (int i = 0; i < d->count; i++) {
        double p = d->pressure[i], k = d->kappa[i], h = NAN, R = NAN, G = 1;
        if (!(isfinite(p) && p > 0))
            return bc_error(BC_ERR_INVALID, "row %d: pressure = %g kPa: must be finite and > 0",
                            i + 1, p / 1e3);
        if (!(isfinite(k) && k > 0))
            return bc_error(BC_ERR_INVALID, "row %d: kappa = %g 1/m: must be finite and > 0 (a "
                                            "measured bend)", i + 1, k);
        if ((s = quantity(d->h_f, d->h_f_all, i, "h_f", "\u00b5m", 1e6, &h)) ||
            (s = quantity(d->radius, d->radius_all, i, "radius", "mm", 1e3, &R)))
            return s;
        if (d->fit == BC_FIT_BEND_LAW &&
            (s = quantity(d->shear_modulus, d->shear_modulus_all, i, "shear_modulus", "kPa", 1e-3,
                          &G)))
            return s;
        if (d->fit == BC_FIT_BEND_SHEAR_MODULUS)
            G = 1; /* x without G: the fit finds it */
        double wi = 1;
        if (d->kappa_se) {
            double se = d->kappa_se[i];
            if (!(isfinite(se) && se > 0))
                return bc_error(BC_ERR_INVALID, "row %d: kappa_se = %g 1/m: must be finite and "
                                                "> 0", i + 1, se);
            wi = (k / se) * (k / se);
        }
        r->x[i] = p * R / (G * h);
        r->y[i] = k * R * R / h;
        r->kappa_r[i] = k * R;
        r->kept[i] = r->kappa_r[i] >= d->law.fit_kappa_r_min &&
                     r->kappa_r[i] <= d->law.fit_kappa_r_max;
        if (w)
            w[i] = wi;
    }
    return BC_OK;
}

/* The law's fit: ln C and alpha by weighted linear least squares over the rows kept
 * (gsl_fit_wlinear: the straight line's closed form, its own sums, no BLAS, so that every
 * build gives the same bits). */
static int fit_law(bc_exp_fit_bend_result *r, const double *w)
{
    int n = r->used;
    double *lx = bc_malloc(sizeof(double) * (size_t)n), *ly = bc_malloc(sizeof(double) * (size_t)n);
    double *wk = bc_malloc(sizeof(double) * (size_t)n);
    int s = BC_OK;
    if (!lx || !ly || !wk) {
        s = bc_error(BC_ERR_NOMEM, "fit-bend: out of memory");
        goto done;
    }
    for (int i = 0, j = 0; i < r->rows; i++) {
        if (!r->kept[i])
            continue;
        lx[j] = log(r->x[i]);
        ly[j] = log(r->y[i]);
        wk[j] = w[i];
        j++;
    }
    double c0, c1, v0, v01, v1, chi2;
    if (gsl_fit_wlinear(lx, 1, wk, 1, ly, 1, (size_t)n, &c0, &c1, &v0, &v01, &v1, &chi2) !=
        GSL_SUCCESS) {
        s = bc_error(BC_ERR_SINGULAR, "fit-bend: the least squares failed");
        goto done;
    }
    r->dof = n - 2;
    r->chi2_dof = chi2 / r->dof;
    double scale = r->weighted ? 1.0 : r->chi2_dof; /* unknown errors: the residuals' own */
    v0 *= scale, v1 *= scale, v01 *= scale;
    r->prefactor = exp(c0);
    r->exponent = c1;
    r->prefactor_se = r->prefactor * sqrt(fmax(v0, 0));
    r->exponent_se = sqrt(fmax(v1, 0));
    r->correlation = v0 > 0 && v1 > 0 ? v01 / sqrt(v0 * v1) : 0;
    if (!(isfinite(r->prefactor) && isfinite(r->exponent)))
        s = bc_error(BC_ERR_NO_CONVERGENCE, "fit-bend: the fitted law is not finite (C = %g, "
                                            "alpha = %g)", r->prefactor, r->exponent);
done:
    bc_free(lx);
    bc_free(ly);
    bc_free(wk);
    return s;
}

/* G at the law's C and alpha: the weighted mean of z = ln C + alpha ln(P R / h) - ln y. */
static int fit_shear_modulus(const bc_exp_fit_bend_def *d, bc_exp_fit_bend_result *r,
                             const double *w)
{
    double C = d->law.prefactor, a = d->law.exponent, sw = 0, swz = 0;
    for (int i = 0; i < r->rows; i++)
        if (r->kept[i]) {
            double z = log(C) + a * log(r->x[i]) - log(r->y[i]);
            sw += w[i];
            swz += w[i] * z;
        }
    double mean = swz / sw, chi2 = 0;
    for (int i = 0; i < r->rows; i++)
        if (r->kept[i]) {
            double z = log(C) + a * log(r->x[i]) - log(r->y[i]);
            chi2 += w[i] * (z - mean) * (z - mean);
        }
    r->dof = r->used - 1;
    r->chi2_dof = chi2 / r->dof;
    double var = (r->weighted ? 1.0 : r->chi2_dof) / sw;
    r->prefactor = C;
    r->exponent = a;
    r->shear_modulus = exp(mean / a);
    r->shear_modulus_se = r->shear_modulus * sqrt(var) / a;
    /* x now with G */
    for (int i = 0; i < r->rows; i++)
        r->x[i] /= r->shear_modulus;
    return isfinite(r->shear_modulus) && r->shear_modulus > 0
               ? BC_OK
               : bc_error(BC_ERR_NO_CONVERGENCE, "fit-bend: the fitted G is not finite");
}

int bc_exp_fit_bend_run(const bc_exp_fit_bend_def *d, const bc_observer *obs,
                        bc_exp_fit_bend_result **out)
{
    (void)obs; /* one direct solve: nothing to tell, nothing to stop */
    if (!out)
        return bc_error(BC_ERR_INVALID, "fit-bend: the result pointer is NULL");
    *out = NULL;
    int s = check_def(d);
    if (s)
        return s;
    bc_exp_fit_bend_result *r = new_result(d->count);
    double *w = bc_calloc((size_t)d->count, sizeof *w);
    if (!r || !w) {
        bc_exp_fit_bend_destroy(r);
        bc_free(w);
        return bc_error(BC_ERR_NOMEM, "fit-bend: out of memory");
    }
    r->fit = d->fit;
    r->weighted = d->kappa_se != NULL;
    r->shear_modulus = r->shear_modulus_se = NAN;
    if ((s = rows_of(d, r, w))) {
        bc_exp_fit_bend_destroy(r);
        bc_free(w);
        return s;
    }
    r->kappa_r_min = INFINITY;
    r->kappa_r_max = -INFINITY;
    double lx_min = INFINITY, lx_max = -INFINITY;
    for (int i = 0; i < r->rows; i++)
        if (r->kept[i]) {
            r->used++;
            r->kappa_r_min = fmin(r->kappa_r_min, r->kappa_r[i]);
            r->kappa_r_max = fmax(r->kappa_r_max, r->kappa_r[i]);
            lx_min = fmin(lx_min, log(r->x[i]));
            lx_max = fmax(lx_max, log(r->x[i]));
        }
    int need = d->fit == BC_FIT_BEND_LAW ? 3 : 2;
    if (r->used < need) {
        s = bc_error(BC_ERR_INVALID, "%d of %d rows have kappa R in the law's range [%g, %g]: "
                                     "the fit of %s needs at least %d",
                     r->used, r->rows, d->law.fit_kappa_r_min, d->law.fit_kappa_r_max,
                     d->fit == BC_FIT_BEND_LAW ? "C and alpha" : "G", need);
        bc_exp_fit_bend_destroy(r);
        bc_free(w);
        return s;
    }
    if (d->fit == BC_FIT_BEND_LAW && !(lx_max - lx_min > 1e-3)) {
        s = bc_error(BC_ERR_INVALID, "the rows kept all have the same P R / (G h_f) = %g: the "
                                     "exponent cannot be fitted (give pressures or membranes "
                                     "that differ, or fit G alone)",
                     exp(lx_min));
        bc_exp_fit_bend_destroy(r);
        bc_free(w);
        return s;
    }
    s = d->fit == BC_FIT_BEND_LAW ? fit_law(r, w) : fit_shear_modulus(d, r, w);
    bc_free(w);
    double ss = 0;
    for (int i = 0; i < r->rows; i++) {
        r->residual[i] = log(r->y[i]) - log(r->prefactor) - r->exponent * log(r->x[i]);
        if (r->kept[i])
            ss += r->residual[i] * r->residual[i];
    }
    r->rms_log_residual = sqrt(ss / r->used);
    if (r->used < r->rows) {
        r->flags |= BC_FLAG_OUTSIDE_FIT;
        snprintf(r->message, sizeof r->message,
                 "%d of %d rows left out: kappa R outside the law's range [%g, %g]",
                 r->rows - r->used, r->rows, d->law.fit_kappa_r_min, d->law.fit_kappa_r_max);
    }
    if (s && !r->message[0])
        snprintf(r->message, sizeof r->message, "%s", bc_last_error());
    r->status = s;
    *out = r;
    return s;
}

void bc_exp_fit_bend_destroy(bc_exp_fit_bend_result *r)
{
    if (!r)
        return;
    bc_free(r->x);
    bc_free(r->y);
    bc_free(r->kappa_r);
    bc_free(r->residual);
    bc_free(r->kept);
    bc_free(r);
}

/* ---- a table as the command reads it -------------------------------------------------- */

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

typedef struct table_options {
    double h_f, radius, shear_modulus;
    const char *material;
    int fit;
    bc_scaling_law law;
} table_options;

static int read_options(const char *json, table_options *o)
{
    o->h_f = o->radius = o->shear_modulus = NAN;
    o->material = NULL;
    o->fit = BC_FIT_BEND_LAW;
    o->law = bc_scaling_law_default();
    if (!json || !json[0])
        return BC_OK;
    cJSON *j = cJSON_Parse(json);
    if (!j || !cJSON_IsObject(j)) {
        cJSON_Delete(j);
        return bc_error(BC_ERR_PARSE, "fit-bend options: not a JSON object");
    }
    int s = BC_OK;
    static _Thread_local char material[64];
    const cJSON *v;
    cJSON_ArrayForEach(v, j)
    {
        const char *k = v->string;
        char opt[80], num[96];
        bc_option_spelled(k, opt, sizeof opt);
        const char *t = bc_option_json_text(v, num, sizeof num);
        if (!t) {
            s = bc_error(BC_ERR_INVALID, "%s: must be a string as typed on the command line "
                                         "(\"1.6mm\") or a number in SI", opt);
            break;
        }
        if (strcmp(k, "hf") == 0)
            s = bc_option_bounded(opt, t, "length", "m", 0, true, 0.1, &o->h_f);
        else if (strcmp(k, "radius") == 0)
            s = bc_option_bounded(opt, t, "length", "m", 0, true, 1, &o->radius);
        else if (strcmp(k, "shear_modulus") == 0)
            s = bc_option_bounded(opt, t, "pressure", "Pa", 0, true, 1e10, &o->shear_modulus);
        else if (strcmp(k, "prefactor") == 0)
            s = bc_option_bounded(opt, t, "", "", 0, true, 1e3, &o->law.prefactor);
        else if (strcmp(k, "exponent") == 0)
            s = bc_option_bounded(opt, t, "", "", 0, true, 20, &o->law.exponent);
        else if (strcmp(k, "material") == 0) {
            bc_material m;
            if (bc_material_find(t, &m) != BC_OK) {
                char why[400];
                snprintf(why, sizeof why, "%s", bc_last_error());
                s = bc_error(BC_ERR_INVALID, "--material: %s", why);
            } else {
                snprintf(material, sizeof material, "%s", t);
                o->material = material;
            }
        } else if (strcmp(k, "fit") == 0) {
            if ((o->fit = bc_fit_bend_kind_find(t)) < 0)
                s = bc_error(BC_ERR_INVALID, "--fit '%s': must be law or shear_modulus", t);
        } else if (strcmp(k, "range") == 0) {
            char *end = NULL;
            double a = strtod(t, &end), b = NAN;
            if (end == t || *end != ':' || (b = strtod(end + 1, &end), *end) || !(a >= 0) ||
                !(b > a) || !isfinite(b))
                s = bc_error(BC_ERR_INVALID, "--range '%s': must be K0:K1 with 0 <= K0 < K1 (of "
                                             "kappa R, e.g. 0.01:1)", t);
            else
                o->law.fit_kappa_r_min = a, o->law.fit_kappa_r_max = b;
        } else
            s = bc_error(BC_ERR_INVALID, "fit-bend: unknown option '%s' (see bubblecast "
                                         "fit-bend --help)", opt);
        if (s)
            break;
    }
    cJSON_Delete(j);
    if (s)
        return s;
    if (o->material && !isnan(o->shear_modulus))
        return bc_error(BC_ERR_INVALID, "--material and --shear-modulus: give one (the "
                                        "material's G, or G)");
    if (o->fit == BC_FIT_BEND_SHEAR_MODULUS && (o->material || !isnan(o->shear_modulus)))
        return bc_error(BC_ERR_INVALID, "--fit shear_modulus finds G: it does not go with "
                                        "--material or --shear-modulus");
    return BC_OK;
}

/* The table's columns, or the options' values for all rows, into d (cols owned). */
static int table_definition(const table_options *o, const bc_table *t, const char *label,
                            double *cols[NCOL], bc_exp_fit_bend_def *d)
{
    bc_exp_fit_bend_def_init(d);
    d->fit = o->fit;
    d->law = o->law;
    d->count = t->rows;
    for (int c = 0; c < NCOL; c++) {
        cols[c] = NULL;
        if (!t->present[c])
            continue;
        cols[c] = bc_malloc(sizeof(double) * (size_t)(t->rows ? t->rows : 1));
        if (!cols[c])
            return bc_error(BC_ERR_NOMEM, "fit-bend: out of memory");
        for (int i = 0; i < t->rows; i++)
            cols[c][i] = bc_table_at(t, i, c);
    }
    static const char *const given[] = {NULL, NULL, "--hf", "--radius", "--shear-modulus"};
    const double values[] = {0, 0, o->h_f, o->radius, o->shear_modulus};
    for (int c = COL_H; c <= COL_G; c++)
        if (t->present[c] && !isnan(values[c]))
            return bc_error(BC_ERR_INVALID, "%s: the table has a %s column (%s): give one",
                            given[c], k_columns[c].what, t->name[c]);
    if (o->fit == BC_FIT_BEND_SHEAR_MODULUS && t->present[COL_G])
        return bc_error(BC_ERR_INVALID, "--fit shear_modulus finds G: the table's %s column "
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
        if (bc_material_find(o->material, &m) == BC_OK)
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
            return bc_error(BC_ERR_INVALID, "%s: no %s: a column (%s) or %s", label,
                            k_columns[c].what, list, hint[c]);
        }
    }
    return BC_OK;
}

int bc_exp_fit_bend_table(const char *table, const char *label, const char *options_json,
                          bc_exp_fit_bend_result **out)
{
    if (!out)
        return bc_error(BC_ERR_INVALID, "fit-bend: the result pointer is NULL");
    *out = NULL;
    if (!table)
        return bc_error(BC_ERR_INVALID, "fit-bend: no table given");
    table_options o;
    int s = read_options(options_json, &o);
    if (s)
        return s;
    bool file = table[0] == '@';
    const char *name = label ? label : file ? table + 1 : "table";
    bc_table t;
    s = file ? bc_table_read(table + 1, name, k_columns, NCOL, &t)
             : bc_table_parse(table, strlen(table), name, k_columns, NCOL, &t);
    if (s)
        return s;
    double *cols[NCOL] = {0};
    bc_exp_fit_bend_def d;
    s = table_definition(&o, &t, name, cols, &d);
    if (!s) {
        s = bc_exp_fit_bend_run(&d, NULL, out);
        if (s && s != BC_ERR_INVALID && *out == NULL) {
            /* a failed solve has said why */
        } else if (s == BC_ERR_INVALID) {
            char why[512];
            snprintf(why, sizeof why, "%s", bc_last_error());
            s = bc_error(BC_ERR_INVALID, "%s: %s", name, why);
        }
    }
    for (int c = 0; c < NCOL; c++)
        bc_free(cols[c]);
    bc_table_free(&t);
    return s;
}
