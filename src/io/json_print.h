/* JSON printed so that every number reads back as the same double. */
#ifndef BC_IO_JSON_PRINT_H
#define BC_IO_JSON_PRINT_H

#include <cjson/cJSON.h>

/* cJSON_Print, with each finite number in the fewest digits (15, 16 or 17) that strtod
 * reads back to the same double: cJSON's own printer keeps 15 digits whenever they come
 * back within an epsilon, which loses the last bit. Free with cJSON_free. */
char *bc_json_print(const cJSON *item);

#endif
