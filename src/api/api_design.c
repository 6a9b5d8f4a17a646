/* The flat interface's designs (api_internal.h). */
#include "api/api_internal.h"

#include "core/core.h"

bc_design *bc_api_design_of(const char *json, int *status)
{
    bc_design *d = bc_malloc(sizeof *d);
    if (!d) {
        *status = bc_error(BC_ERR_NOMEM, "design: out of memory");
        return NULL;
    }
    bc_design_init(d);
    if (json && json[0] == '@')
        *status = bc_design_load(json + 1, d); /* a file: its messages name it */
    else
        *status = json && json[0] ? bc_design_parse(json, "design", d) : BC_OK;
    if (*status != BC_OK) {
        bc_free(d);
        return NULL;
    }
    return d;
}
