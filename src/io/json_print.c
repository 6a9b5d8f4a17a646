/* Numbers printed exactly (json_print.h): the tree is copied, its numbers turned into raw
 * texts of their shortest exact decimal, and the copy printed. */
#include "io/json_print.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int exact(cJSON *node)
{
    for (; node; node = node->next) {
        if (node->child && !exact(node->child))
            return 0;
        if ((node->type & 0xFF) != cJSON_Number || !isfinite(node->valuedouble))
            continue;
        double v = node->valuedouble;
        char buf[32];
        for (int digits = 15; digits <= 17; digits++) {
            snprintf(buf, sizeof buf, "%.*g", digits, v);
            if (strtod(buf, NULL) == v)
                break;
        }
        char *text = malloc(strlen(buf) + 1);
        if (!text)
            return 0;
        strcpy(text, buf);
        node->type = cJSON_Raw;
        node->valuestring = text;
    }
    return 1;
}

char *bc_json_print(const cJSON *item)
{
    cJSON *copy = cJSON_Duplicate(item, 1);
    if (!copy)
        return NULL;
    char *text = exact(copy) ? cJSON_Print(copy) : NULL;
    cJSON_Delete(copy);
    return text;
}
