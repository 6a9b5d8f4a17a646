/* Numbers printed exactly (json_print.h): the tree is copied, its numbers turned into raw
 * texts of their shortest exact decimal, and the copy printed. */
#include "io/json_print.h"

#include "core/core.h"

#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int exact(cJSON *node, locale_t c_locale)
{
    for (; node; node = node->next) {
        if (node->child && !exact(node->child, c_locale))
            return 0;
        if ((node->type & 0xFF) != cJSON_Number || !isfinite(node->valuedouble))
            continue;
        double v = node->valuedouble;
        char buf[32];
        /* in the C locale: JSON's decimal point whatever the caller's LC_NUMERIC */
        locale_t old = uselocale(c_locale);
        for (int digits = 15; digits <= 17; digits++) {
            snprintf(buf, sizeof buf, "%.*g", digits, v);
            if (strtod(buf, NULL) == v)
                break;
        }
        uselocale(old);
        char *text = cJSON_malloc(strlen(buf) + 1);
        if (!text)
            return 0;
        strcpy(text, buf);
        node->type = cJSON_Raw | (node->type & cJSON_StringIsConst);
        node->valuestring = text;
    }
    return 1;
}

static char *bc_json_print_c_locale(const cJSON *item)
{
    locale_t c_locale = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
    cJSON *copy = c_locale ? cJSON_Duplicate(item, 1) : NULL;
    char *text = copy && exact(copy, c_locale) ? cJSON_Print(copy) : NULL;
    cJSON_Delete(copy);
    if (c_locale)
        freelocale(c_locale);
    return text;
}

char *bc_json_print(const cJSON *item)
{
    void *locale = bc_c_locale_enter();
    char *result_ = bc_json_print_c_locale(item);
    bc_c_locale_leave(locale);
    return result_;
}
