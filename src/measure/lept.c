/* Leptonica opened at run time (lept.h). */
#include "measure/lept.h"

#include "core/core.h"

#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>

bc_lept_api bc_lept;

static pthread_once_t g_once = PTHREAD_ONCE_INIT;
static int g_status = BC_OK;
static char g_why[512];

static void no_print(const char *msg) { (void)msg; }

static void load(void)
{
    static const char *const names[] = {"liblept.so.5", "libleptonica.so.6", "liblept.so"};
    void *lib = NULL;
    for (size_t k = 0; !lib && k < sizeof names / sizeof names[0]; k++)
        lib = dlopen(names[k], RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        const char *e = dlerror();
        snprintf(g_why, sizeof g_why, "measure: the pictures are read by Leptonica, which is "
                 "not installed (Debian: apt install liblept5): %s", e ? e : "");
        g_status = BC_ERR_IO;
        return;
    }
    bc_lept_api api;
    memset(&api, 0, sizeof api);
    void *sym;
#define BC_LEPT_FIND(f)                                                                           \
    if (g_status == BC_OK) {                                                                      \
        sym = dlsym(lib, #f);                                                                     \
        if (!sym) {                                                                               \
            snprintf(g_why, sizeof g_why, "measure: Leptonica has no %s: %s", #f, dlerror());     \
            g_status = BC_ERR_IO;                                                                 \
        } else                                                                                    \
            memcpy(&api.p_##f, &sym, sizeof sym);                                                 \
    }
    BC_LEPT_FUNCTIONS(BC_LEPT_FIND)
#undef BC_LEPT_FIND
    if (g_status != BC_OK)
        return;
    bc_lept = api;
    /* quiet: its messages would reach the user's terminal; ours say what went wrong */
    setMsgSeverity(L_SEVERITY_NONE);
    leptSetStderrHandler(no_print);
}

int bc_lept_load(void)
{
    pthread_once(&g_once, load);
    return g_status == BC_OK ? BC_OK : bc_error(g_status, "%s", g_why);
}
