/* Shared by the flat interface's files (api.c, api_experiment.c). */
#ifndef BC_API_INTERNAL_H
#define BC_API_INTERNAL_H

#include "bubblecast/io.h"

/* The design of a JSON text, or "@path" to read that file (its messages naming it), on the
 * heap (a bc_design is large; free with bc_free), or NULL with the error recorded in
 * *status. NULL or "" is the default design. */
bc_design *bc_api_design_of(const char *json, int *status);

#endif
