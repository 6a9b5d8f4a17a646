/* Numbers read and written as C reads and writes them, whatever locale the host process has
 * set (a German desktop's "1,5"): the library's text (JSON, CSV, VTK, design files, plot
 * labels) is made under the "C" locale of the calling thread (uselocale, POSIX 2008), which
 * leaves the process's locale and the other threads alone. */
#include "core.h"

#include <locale.h>
#include <pthread.h>

static locale_t g_c_locale = (locale_t)0;
static pthread_once_t g_once = PTHREAD_ONCE_INIT;

static void make_c_locale(void) { g_c_locale = newlocale(LC_ALL_MASK, "C", (locale_t)0); }

void *bc_c_locale_enter(void)
{
    pthread_once(&g_once, make_c_locale);
    if (g_c_locale == (locale_t)0)
        return NULL;
    return (void *)uselocale(g_c_locale);
}

void bc_c_locale_leave(void *previous)
{
    if (previous)
        uselocale((locale_t)previous);
}
