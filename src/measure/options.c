/* A measurement's options from a JSON object, as the command line names them (exp_measure.h):
 * the one reading of them, for the command line, the flat interface and the binding. */
#include "bubblecast/exp_measure.h"
#include "bubblecast/options.h"

#include "core/core.h"
#include "io/options_json.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* One option of either measurement: true if key is one of section's (section) or
 * centerline's; *s its status. */
static bool option(const char *k, const cJSON *v, bool section, double *scale, int *top,
                   int *points, int *clamp, bool *hanging, double *window, int *s)
{
    char num[96];
    if (!section && strcmp(k, "hanging") == 0) {
        if (!cJSON_IsBool(v))
            *s = bc_error(BC_ERR_INVALID, "--hanging: a flag: true or false");
        else
            *hanging = cJSON_IsTrue(v);
        return true;
    }
    const char *t = bc_option_json_text(v, num, sizeof num);
    if (!t) {
        *s = bc_error(BC_ERR_INVALID, "--%s: must be a string as typed on the command line or a "
                                      "number in SI", k);
        return true;
    }
    if (strcmp(k, "scale") == 0) {
        if (bc_measure_scale_parse(t, scale)) {
            char why[400];
            snprintf(why, sizeof why, "%s", bc_last_error());
            *s = bc_error(BC_ERR_INVALID, "--scale: %s", why);
        }
    } else if (section && strcmp(k, "top") == 0) {
        if ((*top = bc_measure_top_find(t)) < 0)
            *s = bc_error(BC_ERR_INVALID, "--top '%s': must be thinnest or up", t);
    } else if (section && strcmp(k, "points") == 0) {
        char *end = NULL;
        long n = strtol(t, &end, 10);
        if (end == t || *end || n < 3 || n > BC_MEASURE_PROFILE_MAX)
            *s = bc_error(BC_ERR_INVALID, "--points '%s': must be a whole number from 3 to %d", t,
                          BC_MEASURE_PROFILE_MAX);
        else
            *points = (int)n;
    } else if (!section && strcmp(k, "clamp") == 0) {
        if ((*clamp = bc_measure_side_find(t)) < 0)
            *s = bc_error(BC_ERR_INVALID, "--clamp '%s': must be left, right, top or bottom", t);
    } else if (!section && strcmp(k, "window") == 0) {
        if (!(*s = bc_option_quantity("--window", t, "length", window)) &&
            !(*window > 0 && *window <= 1))
            *s = bc_error(BC_ERR_INVALID, "--window = %g mm: must be > 0 and at most 1000 mm",
                          *window * 1e3);
    } else {
        return false;
    }
    return true;
}

static int read_json(const char *json, const char *what, bool section, double *scale, int *top,
                     int *points, int *clamp, bool *hanging, double *window)
{
    cJSON *j = json && json[0] ? cJSON_Parse(json) : cJSON_CreateObject();
    if (!j || !cJSON_IsObject(j)) {
        cJSON_Delete(j);
        return bc_error(BC_ERR_PARSE, "measure %s: the options are not a JSON object", what);
    }
    int s = BC_OK;
    const cJSON *v;
    cJSON_ArrayForEach(v, j)
    {
        if (!option(v->string, v, section, scale, top, points, clamp, hanging, window, &s))
            s = bc_error(BC_ERR_INVALID, "measure %s: unknown option '--%s' (see bubblecast "
                                         "measure --help)", what, v->string);
        if (s)
            break;
    }
    cJSON_Delete(j);
    if (!s && isnan(*scale))
        s = bc_error(BC_ERR_INVALID, "measure %s: --scale is needed: the picture's pixels per "
                                     "length (e.g. 200px/mm or 5um/px)", what);
    return s;
}

int bc_exp_measure_section_def_from_json(const char *options_json,
                                         bc_exp_measure_section_def *def)
{
    int clamp = 0;
    bool hanging = false;
    double window = NAN;
    void *locale = bc_c_locale_enter();
    int s = read_json(options_json, "section", true, &def->scale, &def->top, &def->profile_points,
                      &clamp, &hanging, &window);
    bc_c_locale_leave(locale);
    return s;
}

int bc_exp_measure_centerline_def_from_json(const char *options_json,
                                            bc_exp_measure_centerline_def *def)
{
    int top = 0, points = 0;
    void *locale = bc_c_locale_enter();
    int s = read_json(options_json, "centerline", false, &def->scale, &top, &points, &def->clamp,
                      &def->hanging, &def->window);
    bc_c_locale_leave(locale);
    return s;
}
