/* The rheology fit's serialisation: what `bubblecast fit-rheology --format json` prints, and
 * the material.json a design file can hold. */
#include "bubblecast/io.h"
#include "bubblecast/material.h"
#include "core/core.h"
#include "io/result_json.h"

#include <math.h>

static cJSON *material_json(const char *name, const char *base, const bc_rheology_fit_result *r)
{
    cJSON *m = cJSON_CreateObject();
    cJSON_AddStringToObject(m, "name", name);
    if (base)
        cJSON_AddStringToObject(m, "base", base);
    cJSON_AddNumberToObject(m, "mu0", r->mu0);
    cJSON_AddNumberToObject(m, "cure_time", r->tau_c);
    cJSON_AddNumberToObject(m, "exponent", r->n);
    return m;
}

cJSON *bc_rheology_fit_tree(const char *name, const char *base, const double *t, int n,
                            const bc_rheology_fit_result *r)
{
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < n; i++) {
        lo = fmin(lo, t[i]);
        hi = fmax(hi, t[i]);
    }
    cJSON *j = cJSON_CreateObject();
    cJSON_AddNumberToObject(j, "mu0", r->mu0);
    cJSON_AddNumberToObject(j, "tau_c", r->tau_c);
    cJSON_AddNumberToObject(j, "n", r->n);
    cJSON_AddNumberToObject(j, "mu0_se", r->mu0_se);
    cJSON_AddNumberToObject(j, "tau_c_se", r->tau_c_se);
    cJSON_AddNumberToObject(j, "n_se", r->n_se);
    cJSON_AddNumberToObject(j, "rms_log_residual", r->rms_log_residual);
    cJSON_AddNumberToObject(j, "points", r->points);
    cJSON_AddNumberToObject(j, "iterations", r->iterations);
    double range[2] = {lo, hi};
    bc_json_add(j, "time_range", cJSON_CreateDoubleArray(range, 2));
    cJSON *units = cJSON_AddObjectToObject(j, "units");
    cJSON_AddStringToObject(units, "mu0", "Pa s");
    cJSON_AddStringToObject(units, "tau_c", "s");
    cJSON_AddStringToObject(units, "n", "");
    cJSON_AddStringToObject(units, "time_range", "s");
    bc_json_add(j, "material", material_json(name, base, r));
    return j;
}

char *bc_rheology_fit_json(const char *name, const char *base, const double *t, int n,
                           const bc_rheology_fit_result *r)
{
    if (!name || !r || (n > 0 && !t)) {
        bc_error(BC_ERR_INVALID, "rheology fit: NULL argument");
        return NULL;
    }
    void *locale = bc_c_locale_enter();
    unsigned long mark = bc_alloc_refused();
    char *text = bc_json_finish(bc_rheology_fit_tree(name, base, t, n, r), mark);
    bc_c_locale_leave(locale);
    return text;
}
