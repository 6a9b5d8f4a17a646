/* Options given as JSON (the library's readers of a JSON object of options). */
#ifndef BC_IO_OPTIONS_JSON_H
#define BC_IO_OPTIONS_JSON_H

#include <cjson/cJSON.h>
#include <stddef.h>

/* A value as typed: a string as it is, a number in SI as the shortest text that reads back
 * to it, a range [V0, V1, N] as "V0:V1:N"; NULL for anything else (the caller says what it
 * wanted). */
const char *bc_option_json_text(const cJSON *v, char *buf, size_t size);

#endif
