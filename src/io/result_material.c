/* The built-in materials as `bubblecast materials --format json` prints them: each
 * material's design-file JSON with where its values come from. */
#include "bubblecast/io.h"
#include "bubblecast/material.h"
#include "core/core.h"
#include "io/result_json.h"

#include <cjson/cJSON.h>

char *bc_materials_json(void)
{
    void *locale = bc_c_locale_enter();
    unsigned long mark = bc_alloc_refused();
    cJSON *arr = cJSON_CreateArray();
    for (int i = 0; i < bc_material_builtin_count(); i++) {
        const bc_material *m = bc_material_builtin(i);
        char *text = bc_material_to_json(m);
        cJSON *o = text ? cJSON_Parse(text) : NULL;
        bc_io_free(text);
        if (o)
            cJSON_AddStringToObject(o, "source", bc_material_source(m->name));
        bc_json_push(arr, o);
    }
    char *out = bc_json_finish(arr, mark);
    bc_c_locale_leave(locale);
    return out;
}
