/* A rod experiment's definition from a JSON object of options (exp_rod.h's
 * bc_exp_rod_def_from_json): the keys are the command line's option names (underscores for
 * dashes), the values numbers in SI or strings with units ("320mm", "0:30kPa:31" for a
 * range), so that a binding or a sweep names an experiment as a person types it. */
#include "bubblecast/exp_bend.h"
#include "bubblecast/exp_rod.h"

#include "core/core.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* An option's name as the command line spells it ("hf" -> "--hf", "bend_angle" ->
 * "--bend-angle"): every layer names an option so, since each is the command's option. */
static const char *spelled(const char *key)
{
    static _Thread_local char buf[80];
    snprintf(buf, sizeof buf, "--%s", key);
    for (char *c = buf + 2; *c; c++)
        if (*c == '_')
            *c = '-';
    return buf;
}

/* A value that does not parse (an unknown unit, a wrong dimension): bad input, named as
 * the option, the parser's sentence (the value, the units allowed) after it. */
static int bad_value(int status, const char *key)
{
    if (status == BC_OK)
        return BC_OK;
    char why[512];
    snprintf(why, sizeof why, "%s", bc_last_error());
    return bc_error(status == BC_ERR_NOMEM ? BC_ERR_NOMEM : BC_ERR_INVALID, "%s: %s",
                    spelled(key), why);
}

/* A quantity: a number in SI, or a string with its unit. */
static int quantity(const cJSON *v, const char *key, const char *dimension, double *out)
{
    if (cJSON_IsNumber(v)) {
        *out = v->valuedouble;
        return BC_OK;
    }
    if (cJSON_IsString(v))
        return bad_value(bc_io_parse_quantity(v->valuestring, dimension, out), key);
    return bc_error(BC_ERR_INVALID, "%s: must be a number (SI) or a string with its unit",
                    spelled(key));
}

/* A range: [v0, v1, n], a single value (n = 1), or the string "V0:V1:N" / "V". */
static int range(const cJSON *v, const char *key, const char *dimension, double *v0, double *v1,
                 int *n)
{
    if (cJSON_IsArray(v) && cJSON_GetArraySize(v) == 3) {
        int s;
        if ((s = quantity(cJSON_GetArrayItem(v, 0), key, dimension, v0)) ||
            (s = quantity(cJSON_GetArrayItem(v, 1), key, dimension, v1)))
            return s;
        const cJSON *c = cJSON_GetArrayItem(v, 2);
        if (!cJSON_IsNumber(c) || c->valuedouble != floor(c->valuedouble) || c->valuedouble < 1 ||
            c->valuedouble > 10000)
            return bc_error(BC_ERR_INVALID, "%s[2]: the number of points must be a whole "
                                            "number in [1, 10000]", spelled(key));
        *n = (int)c->valuedouble;
        return BC_OK;
    }
    if (cJSON_IsString(v) && strchr(v->valuestring, ':')) {
        char buf[256];
        snprintf(buf, sizeof buf, "%s", v->valuestring);
        char *a = buf, *b = strchr(a, ':'), *c = b ? strchr(b + 1, ':') : NULL;
        if (!b || !c)
            return bc_error(BC_ERR_INVALID, "%s '%s': expected V0:V1:N", spelled(key),
                            v->valuestring);
        *b = *c = '\0';
        char *end = NULL;
        long nn = strtol(c + 1, &end, 10);
        if (end == c + 1 || *end || nn < 1 || nn > 10000)
            return bc_error(BC_ERR_INVALID, "%s '%s': N must be a whole number in [1, "
                                            "10000]", spelled(key), v->valuestring);
        /* each end with its own unit (a bare number is SI), as on the command line */
        int s = bc_io_parse_quantity(a, dimension, v0);
        if (!s)
            s = bc_io_parse_quantity(b + 1, dimension, v1);
        if (s)
            return bad_value(s, key);
        *n = (int)nn;
        return BC_OK;
    }
    int s = quantity(v, key, dimension, v0);
    *v1 = *v0;
    *n = 1;
    return s;
}

/* The inflation model of index i (0 scaling, 1 energy, 2 fem), and the section kinds the
 * options name (the measured profile is a table: not an option). */
static const char *model_word(int i) { return bc_bend_model_name(1u << i); }
static const char *section_word(int i) { return i == BC_SECTION_UNIFORM ? "uniform" : "cast"; }

/* One of the words name(0) .. name(nwords - 1), the library's own names, into *out. */
static int word(const cJSON *v, const char *key, const char *(*name)(int), int nwords, int *out)
{
    if (cJSON_IsString(v))
        for (int i = 0; i < nwords; i++)
            if (strcmp(v->valuestring, name(i)) == 0) {
                *out = i;
                return BC_OK;
            }
    char list[256] = "";
    for (int i = 0; i < nwords; i++)
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", i ? ", " : "", name(i));
    return bc_error(BC_ERR_INVALID, "%s '%s': must be one of %s", spelled(key),
                    cJSON_IsString(v) ? v->valuestring : "(not a string)", list);
}

static bool section_option(const cJSON *v, const char *k, bc_section_setup *sec, int *s);

static int bc_exp_rod_def_from_json_c_locale(const char *options_json, bc_exp_rod_def *def)
{
    if (!def)
        return bc_error(BC_ERR_INVALID, "rod options: the definition is NULL");
    if (!options_json || !options_json[0])
        return BC_OK;
    cJSON *j = cJSON_Parse(options_json);
    if (!j || !cJSON_IsObject(j)) {
        cJSON_Delete(j);
        return bc_error(BC_ERR_PARSE, "rod options: not a JSON object");
    }
    int s = BC_OK;
    const cJSON *v;
    cJSON_ArrayForEach(v, j)
    {
        const char *k = v->string;
        double x = NAN;
        int w = 0;
        if (strcmp(k, "scenario") == 0)
            s = word(v, k, bc_scenario_name, BC_SCENARIO_LIFT + 1, &def->scenario);
        else if (strcmp(k, "mode") == 0)
            s = word(v, k, bc_rod_mode_name, BC_ROD_MODE_HYSTERESIS + 1, &def->mode);
        else if (strcmp(k, "model") == 0) {
            if (!(s = word(v, k, model_word, BC_BEND_MODELS, &w)))
                def->model = 1u << w;
        } else if (strcmp(k, "pressure") == 0)
            s = range(v, k, "pressure", &def->pressure_from, &def->pressure_to,
                      &def->pressure_points);
        else if (strcmp(k, "natural_curvature") == 0)
            s = range(v, k, "curvature", &def->curvature_from, &def->curvature_to,
                      &def->curvature_points);
        else if (strcmp(k, "elongation") == 0)
            s = range(v, k, "length", &def->elongation_from, &def->elongation_to,
                      &def->elongation_points);
        else if (strcmp(k, "length") == 0)
            s = quantity(v, k, "length", &def->length);
        else if (strcmp(k, "nodes") == 0 || strcmp(k, "segments") == 0) {
            if (!(s = quantity(v, k, "", &x))) {
                if (!(x == floor(x) && x >= 2 && x <= 1e7))
                    s = bc_error(BC_ERR_INVALID, "%s %g: the number of segments must "
                                                 "be a whole number in [2, 10000000]", spelled(k), x);
                else
                    def->segments = (int)x;
            }
        } else if (strcmp(k, "bending_stiffness") == 0)
            s = quantity(v, k, "bending_stiffness", &def->bending_stiffness);
        else if (strcmp(k, "weight_per_length") == 0)
            s = quantity(v, k, "force_per_length", &def->weight_per_length);
        else if (strcmp(k, "liquid_density") == 0)
            s = quantity(v, k, "density", &def->liquid_density);
        else if (strcmp(k, "mass") == 0)
            s = quantity(v, k, "mass", &def->mass);
        else if (strcmp(k, "bend_angle") == 0)
            s = quantity(v, k, "angle", &def->bend_angle);
        else if (strcmp(k, "planar") == 0 || strcmp(k, "gravity") == 0) {
            if (!cJSON_IsBool(v))
                s = bc_error(BC_ERR_INVALID, "%s: must be true or false", spelled(k));
            else if (k[0] == 'p')
                def->planar = cJSON_IsTrue(v);
            else
                def->gravity = cJSON_IsTrue(v);
        } else if (strcmp(k, "shapes") == 0) {
            if (!(s = quantity(v, k, "", &x))) {
                if (!(x == floor(x) && x >= 0 && x <= 10000))
                    s = bc_error(BC_ERR_INVALID, "--shapes %g: must be a whole number in "
                                                 "[0, 10000]", x);
                else {
                    def->shapes = (int)x;
                    def->shapes_in_json = x > 0;
                }
            }
        } else if (strcmp(k, "motion") == 0 || strcmp(k, "duration") == 0)
            s = quantity(v, k, "time", &def->duration);
        else if (strcmp(k, "program") == 0)
            s = word(v, k, bc_pressure_program_name, BC_PRESSURE_TABLE, &def->program);
        else if (strcmp(k, "period") == 0)
            s = quantity(v, k, "time", &def->period);
        else if (strcmp(k, "viscosity") == 0)
            s = quantity(v, k, "viscosity", &def->viscosity);
        else if (strcmp(k, "surface_at") == 0)
            s = quantity(v, k, "time", &def->surface_at);
        else if (section_option(v, k, &def->section, &s))
            ;
        else
            s = bc_error(BC_ERR_INVALID, "%s: not an option of the rod experiment", spelled(k));
        if (s)
            break;
    }
    cJSON_Delete(j);
    return s;
}

int bc_exp_rod_def_from_json(const char *options_json, bc_exp_rod_def *def)
{
    void *locale = bc_c_locale_enter();
    int result_ = bc_exp_rod_def_from_json_c_locale(options_json, def);
    bc_c_locale_leave(locale);
    return result_;
}

/* ---- the bend experiment ----------------------------------------------------------------- */

static int bc_bend_models_parse_c_locale(const char *text, unsigned *models)
{
    static const char *const names[] = {"scaling", "energy", "fem", "all"};
    static const unsigned bits[] = {BC_BEND_SCALING, BC_BEND_ENERGY, BC_BEND_FEM,
                                    BC_BEND_SCALING | BC_BEND_ENERGY | BC_BEND_FEM};
    if (!text || !text[0])
        return bc_error(BC_ERR_INVALID, "--model '': must be scaling, energy, fem or all (or a "
                                        "list of them separated by commas)");
    unsigned m = 0;
    for (const char *a = text;;) {
        const char *b = strchr(a, ',');
        size_t n = b ? (size_t)(b - a) : strlen(a);
        int k = 0;
        while (k < 4 && !(strlen(names[k]) == n && strncmp(a, names[k], n) == 0))
            k++;
        if (k == 4)
            return bc_error(BC_ERR_INVALID, "--model '%s': '%.*s' is not a model: must be "
                                            "scaling, energy, fem or all (or a list of them "
                                            "separated by commas)",
                            text, (int)(n > 64 ? 64 : n), a);
        m |= bits[k];
        if (!b)
            break;
        a = b + 1;
    }
    *models = m;
    return BC_OK;
}

int bc_bend_models_parse(const char *text, unsigned *models)
{
    void *locale = bc_c_locale_enter();
    int s = bc_bend_models_parse_c_locale(text, models);
    bc_c_locale_leave(locale);
    return s;
}

/* The section's options, shared by the bend and the rod: true if key is one of them. */
static bool section_option(const cJSON *v, const char *k, bc_section_setup *sec, int *s)
{
    if (strcmp(k, "hf") == 0)
        *s = quantity(v, k, "length", &sec->h_f_target);
    else if (strcmp(k, "section") == 0)
        *s = word(v, k, section_word, BC_SECTION_UNIFORM + 1, &sec->kind);
    else if (strcmp(k, "thickness") == 0)
        *s = quantity(v, k, "length", &sec->thickness);
    else if (strcmp(k, "prefactor") == 0)
        *s = quantity(v, k, "", &sec->law.prefactor);
    else if (strcmp(k, "exponent") == 0)
        *s = quantity(v, k, "", &sec->law.exponent);
    else
        return false;
    return true;
}

static int bc_exp_bend_def_from_json_c_locale(const char *options_json, bc_exp_bend_def *def)
{
    if (!def)
        return bc_error(BC_ERR_INVALID, "bend options: the definition is NULL");
    if (!options_json || !options_json[0])
        return BC_OK;
    cJSON *j = cJSON_Parse(options_json);
    if (!j || !cJSON_IsObject(j)) {
        cJSON_Delete(j);
        return bc_error(BC_ERR_PARSE, "bend options: not a JSON object");
    }
    int s = BC_OK;
    const cJSON *v;
    cJSON_ArrayForEach(v, j)
    {
        const char *k = v->string;
        if (strcmp(k, "model") == 0) {
            if (!cJSON_IsString(v))
                s = bc_error(BC_ERR_INVALID, "--model: must be a string: scaling, energy, fem "
                                             "or all (or a list of them separated by commas)");
            else
                s = bc_bend_models_parse_c_locale(v->valuestring, &def->models);
        } else if (strcmp(k, "pressure") == 0)
            s = range(v, k, "pressure", &def->pressure_from, &def->pressure_to,
                      &def->pressure_points);
        else if (strcmp(k, "length") == 0)
            s = quantity(v, k, "length", &def->length);
        else if (!section_option(v, k, &def->section, &s))
            s = bc_error(BC_ERR_INVALID, "%s: not an option of the bend experiment", spelled(k));
        if (s)
            break;
    }
    cJSON_Delete(j);
    return s;
}

int bc_exp_bend_def_from_json(const char *options_json, bc_exp_bend_def *def)
{
    void *locale = bc_c_locale_enter();
    int s = bc_exp_bend_def_from_json_c_locale(options_json, def);
    bc_c_locale_leave(locale);
    return s;
}
