/* Shared by the flat interface's files (api.c, api_experiment.c, api_sweep.c). */
#ifndef BC_API_INTERNAL_H
#define BC_API_INTERNAL_H

#include "bubblecast/api.h"
#include "bubblecast/experiment.h"
#include "bubblecast/io.h"

/* The design of a JSON text, or "@path" to read that file (its messages naming it), on the
 * heap (a bc_design is large; free with bc_free), or NULL with the error recorded in
 * *status. NULL or "" is the default design. */
bc_design *bc_api_design_of(const char *json, int *status);

/* The caller's observer behind the library's: bc_observer obs = {fn ? bc_api_relay : NULL,
 * &relay}. */
typedef struct bc_api_relay_ctx {
    bc_api_observer fn;
    void *user;
} bc_api_relay_ctx;
int bc_api_relay(const bc_event *e, void *user);

#endif
