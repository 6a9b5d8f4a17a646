/* The bend law's fit, serialised: what `bubblecast fit-bend --format json` prints, and the
 * law.json a design file's "inflation" can name. */
#include "bubblecast/exp_calibrate.h"
#include "bubblecast/io.h"
#include "core/core.h"
#include "io/result_json.h"

#include <math.h>

static cJSON *pair(double a, double b)
{
    cJSON *j = cJSON_CreateArray();
    bc_json_push(j, bc_json_number(a));
    bc_json_push(j, bc_json_number(b));
    return j;
}

static cJSON *law_tree(const bc_exp_fit_bend_result *r)
{
    cJSON *j = cJSON_CreateObject();
    cJSON_AddStringToObject(j, "model", "scaling");
    bc_json_add(j, "prefactor", bc_json_number(r->prefactor));
    bc_json_add(j, "exponent", bc_json_number(r->exponent));
    if (r->fit == BC_FIT_BEND_LAW) {
        bc_json_add(j, "prefactor_se", bc_json_number(r->prefactor_se));
        bc_json_add(j, "exponent_se", bc_json_number(r->exponent_se));
        bc_json_add(j, "correlation", bc_json_number(r->correlation));
    }
    bc_json_add(j, "fit_kappa_r", pair(r->kappa_r_min, r->kappa_r_max));
    cJSON_AddNumberToObject(j, "rows", r->used);
    return j;
}

static cJSON *tree(const bc_exp_fit_bend_result *r)
{
    cJSON *j = cJSON_CreateObject();
    cJSON_AddStringToObject(j, "fit", bc_fit_bend_kind_name(r->fit));
    bc_json_add(j, "prefactor", bc_json_number(r->prefactor));
    bc_json_add(j, "prefactor_se", bc_json_number(r->prefactor_se));
    bc_json_add(j, "exponent", bc_json_number(r->exponent));
    bc_json_add(j, "exponent_se", bc_json_number(r->exponent_se));
    bc_json_add(j, "correlation", bc_json_number(r->correlation));
    bc_json_add(j, "shear_modulus", bc_json_number(r->shear_modulus));
    bc_json_add(j, "shear_modulus_se", bc_json_number(r->shear_modulus_se));
    cJSON_AddBoolToObject(j, "weighted", r->weighted);
    cJSON_AddNumberToObject(j, "rows", r->rows);
    cJSON_AddNumberToObject(j, "used", r->used);
    cJSON_AddNumberToObject(j, "dof", r->dof);
    bc_json_add(j, "chi2_dof", bc_json_number(r->chi2_dof));
    bc_json_add(j, "rms_log_residual", bc_json_number(r->rms_log_residual));
    bc_json_add(j, "kappa_r_range", pair(r->kappa_r_min, r->kappa_r_max));
    cJSON *p = cJSON_AddObjectToObject(j, "points");
    bc_json_add(p, "x", bc_json_values(r->x, r->rows));
    bc_json_add(p, "y", bc_json_values(r->y, r->rows));
    bc_json_add(p, "kappa_r", bc_json_values(r->kappa_r, r->rows));
    bc_json_add(p, "residual", bc_json_values(r->residual, r->rows));
    cJSON *kept = cJSON_AddArrayToObject(p, "kept");
    for (int i = 0; i < r->rows; i++)
        bc_json_push(kept, cJSON_CreateBool(r->kept[i]));
    bc_json_add(j, "law", law_tree(r));
    bc_json_add(j, "flags", bc_json_flags(r->flags));
    cJSON_AddStringToObject(j, "message", r->message);
    return j;
}

static char *finish(cJSON *(*build)(const bc_exp_fit_bend_result *), const bc_exp_fit_bend_result *r)
{
    if (!r) {
        bc_error(BC_ERR_INVALID, "fit-bend: the result is NULL");
        return NULL;
    }
    void *locale = bc_c_locale_enter();
    unsigned long mark = bc_alloc_refused();
    char *text = bc_json_finish(build(r), mark);
    bc_c_locale_leave(locale);
    return text;
}

char *bc_exp_fit_bend_json(const bc_exp_fit_bend_result *r) { return finish(tree, r); }

char *bc_exp_fit_bend_law_json(const bc_exp_fit_bend_result *r) { return finish(law_tree, r); }
