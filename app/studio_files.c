/* The studio's files built into the tool: looked up by their served name. */
#include "studio_files.h"

#include <string.h>

const studio_file *studio_file_find(const char *dir, const char *name)
{
    for (int k = 0; k < studio_file_count; k++)
        if (strcmp(studio_files[k].dir, dir) == 0 && strcmp(studio_files[k].name, name) == 0)
            return &studio_files[k];
    return NULL;
}
