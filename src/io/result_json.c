/* The serialisation's helpers (result_json.h). */
#include "io/result_json.h"

#include "bubblecast/base.h"
#include "core/core.h"
#include "io/json_print.h"

#include <math.h>

void bc_json_add(cJSON *object, const char *key, cJSON *item)
{
    if (!cJSON_AddItemToObject(object, key, item))
        cJSON_Delete(item);
}

void bc_json_push(cJSON *array, cJSON *item)
{
    if (!cJSON_AddItemToArray(array, item))
        cJSON_Delete(item);
}

cJSON *bc_json_values(const double *v, int n)
{
    cJSON *a = cJSON_CreateArray();
    for (int i = 0; i < n; i++)
        bc_json_push(a, isfinite(v[i]) ? cJSON_CreateNumber(v[i]) : cJSON_CreateNull());
    return a;
}

cJSON *bc_json_flags(unsigned flags)
{
    cJSON *arr = cJSON_CreateArray();
    for (int b = 0; b < bc_flag_count(); b++)
        if (flags & (1u << b))
            bc_json_push(arr, cJSON_CreateString(bc_flag_key(b)));
    return arr;
}

cJSON *bc_json_number(double v) { return isfinite(v) ? cJSON_CreateNumber(v) : cJSON_CreateNull(); }

char *bc_json_finish(cJSON *tree, unsigned long mark)
{
    char *text = tree ? bc_json_print(tree) : NULL;
    cJSON_Delete(tree);
    if (text && bc_alloc_refused() != mark) {
        cJSON_free(text);
        text = NULL;
    }
    if (!text)
        bc_error(BC_ERR_NOMEM, "out of memory while making the JSON output");
    return text;
}
