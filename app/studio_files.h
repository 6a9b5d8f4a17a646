/* The studio's page and scripts, built into the tool (the build's studio_files_data.c, made
 * by cmake/embed.cmake from web/studio/ and the pinned three.js of web/node_modules). */
#ifndef BC_APP_STUDIO_FILES_H
#define BC_APP_STUDIO_FILES_H

#include <stddef.h>

typedef struct studio_file {
    const char *dir;            ///< "studio" (the page's own) or "vendor" (three.js)
    const char *name;           ///< as served: /studio/NAME, /vendor/NAME
    const char *source;         ///< its path under web/ (for serve --web)
    const unsigned char *data;
    size_t size;
} studio_file;

extern const studio_file studio_files[];
extern const int studio_file_count;

/* The file served as /DIR/NAME, or NULL. */
const studio_file *studio_file_find(const char *dir, const char *name);

#endif
