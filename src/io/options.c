/* Options' values as typed, into SI (options.h). */
#include "bubblecast/options.h"

#include "bubblecast/io.h"
#include "core/core.h"
#include "io/options_json.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int bc_option_quantity_c_locale(const char *option, const char *text,
                                       const char *dimension, double *out)
{
    if (bc_io_parse_quantity(text, dimension, out) == BC_OK)
        return BC_OK;
    char why[512];
    snprintf(why, sizeof why, "%s", bc_last_error());
    return bc_error(BC_ERR_INVALID, "%s %s", option, why);
}

int bc_option_quantity(const char *option, const char *text, const char *dimension, double *out)
{
    void *locale = bc_c_locale_enter();
    int s = bc_option_quantity_c_locale(option, text, dimension, out);
    bc_c_locale_leave(locale);
    return s;
}

int bc_option_bounded(const char *option, const char *text, const char *dimension,
                      const char *unit, double lo, bool open, double hi, double *out)
{
    void *locale = bc_c_locale_enter();
    int s = bc_option_quantity_c_locale(option, text, dimension, out);
    if (!s && ((open ? !(*out > lo) : !(*out >= lo)) || !(*out <= hi)))
        s = bc_error(BC_ERR_INVALID, "%s %s: must be in %s%g, %g] %s", option, text,
                     open ? "(" : "[", lo, hi, unit);
    bc_c_locale_leave(locale);
    return s;
}

static int range_c_locale(const char *option, const char *text, const char *dimension,
                          const char *symbol, double *v0, double *v1, int *n)
{
    char buf[128];
    snprintf(buf, sizeof buf, "%s", text);
    char *save = NULL;
    char *a = strtok_r(buf, ":", &save), *b = strtok_r(NULL, ":", &save),
         *c = strtok_r(NULL, ":", &save);
    if (!a)
        return bc_error(BC_ERR_INVALID, "%s needs a value", option);
    if (!b) {
        int s = bc_option_quantity_c_locale(option, a, dimension, v1);
        if (s)
            return s;
        *v0 = *v1;
        *n = 1;
        return BC_OK;
    }
    double count;
    if (!c || strtok_r(NULL, ":", &save))
        return bc_error(BC_ERR_INVALID, "%s '%s': expected %s or %s0:%s1:N", option, text,
                        symbol, symbol, symbol);
    int s;
    if ((s = bc_option_quantity_c_locale(option, a, dimension, v0)) ||
        (s = bc_option_quantity_c_locale(option, b, dimension, v1)) ||
        (s = bc_option_quantity_c_locale(option, c, "", &count)))
        return s;
    if (count != floor(count) || count < 1 || count > 10000)
        return bc_error(BC_ERR_INVALID, "%s '%s': N = %g must be a whole number in [1, 10000]",
                        option, text, count);
    *n = (int)count;
    return BC_OK;
}

int bc_option_range(const char *option, const char *text, const char *dimension,
                    const char *symbol, double *v0, double *v1, int *n)
{
    void *locale = bc_c_locale_enter();
    int s = range_c_locale(option, text, dimension, symbol, v0, v1, n);
    bc_c_locale_leave(locale);
    return s;
}

int bc_option_ordered_range(const char *option, const char *text, const char *dimension,
                            const char *symbol, const char *unit, double max, double *v0,
                            double *v1, int *n)
{
    void *locale = bc_c_locale_enter();
    int s = range_c_locale(option, text, dimension, symbol, v0, v1, n);
    if (!s && (*v0 < 0 || *v1 < *v0 || !(*v1 <= max)))
        s = bc_error(BC_ERR_INVALID, "%s '%s': need 0 <= %s0 <= %s1 <= %g %s (got %g %s, %g %s)",
                     option, text, symbol, symbol, max, unit, *v0, unit, *v1, unit);
    bc_c_locale_leave(locale);
    return s;
}

int bc_option_count(const char *option, const char *text, const char *what, long lo, long hi,
                    long *out)
{
    char *end = NULL;
    long n = text ? strtol(text, &end, 10) : 0;
    if (!text || end == text || *end != '\0' || n < lo || n > hi)
        return bc_error(BC_ERR_INVALID, "%s '%s': %s must be a whole number in [%ld, %ld]",
                        option, text ? text : "", what, lo, hi);
    *out = n;
    return BC_OK;
}

void bc_option_key(const char *option, char *key, size_t size)
{
    snprintf(key, size, "%s", option + (strncmp(option, "--", 2) == 0 ? 2 : 0));
    for (char *c = key; *c; c++)
        if (*c == '-')
            *c = '_';
}

void bc_option_spelled(const char *key, char *option, size_t size)
{
    snprintf(option, size, "--%s", key);
    for (char *c = option + 2; *c; c++)
        if (*c == '_')
            *c = '-';
}

const char *bc_option_json_text(const cJSON *v, char *buf, size_t size)
{
    if (cJSON_IsString(v))
        return v->valuestring;
    if (cJSON_IsNumber(v)) {
        snprintf(buf, size, "%.17g", v->valuedouble);
        return buf;
    }
    /* a range [V0, V1, N] in SI */
    const cJSON *a = cJSON_GetArrayItem(v, 0), *b = cJSON_GetArrayItem(v, 1),
                *c = cJSON_GetArrayItem(v, 2);
    if (cJSON_IsArray(v) && cJSON_GetArraySize(v) == 3 && cJSON_IsNumber(a) && cJSON_IsNumber(b) &&
        cJSON_IsNumber(c)) {
        snprintf(buf, size, "%.17g:%.17g:%.17g", a->valuedouble, b->valuedouble, c->valuedouble);
        return buf;
    }
    return NULL;
}
