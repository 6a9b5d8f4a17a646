/* Files the library writes: opened with a message naming the format and path, closed with
 * the stream's error checked, and removed when anything failed so that nothing half-written
 * remains. */
#include "core.h"

#include <errno.h>
#include <string.h>

FILE *bc_file_open(const char *what, const char *path, const char *mode)
{
    FILE *f = fopen(path, mode);
    if (!f)
        bc_error(BC_ERR_IO, "%s path '%s': cannot open: %s", what, path, strerror(errno));
    return f;
}

int bc_file_close(FILE *f, const char *what, const char *path)
{
    int bad = ferror(f);
    if (fclose(f) != 0 || bad) {
        remove(path);
        return bc_error(BC_ERR_IO, "%s path '%s': cannot write: %s", what, path, strerror(errno));
    }
    return BC_OK;
}
