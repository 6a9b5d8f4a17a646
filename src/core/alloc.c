/* Allocation through user hooks, with a byte counter. Each block carries a header with its
 * size so that bc_free can keep the count without help from the hooks. The counters are
 * atomic: samples may be computed on several threads. A refused allocation records a
 * message beginning "out of memory", which the callers pass on (tests/test_alloc_fail.c
 * refuses every allocation of the main flows in turn). */
#include "core.h"

#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

typedef union header {
    size_t size;
    max_align_t align;
} header;

static void *default_alloc(size_t size, void *user)
{
    (void)user;
    return malloc(size);
}

static void default_free(void *ptr, void *user)
{
    (void)user;
    free(ptr);
}

static bc_alloc_fn g_alloc = default_alloc;
static bc_free_fn g_free = default_free;
static void *g_user;
static atomic_size_t g_in_use;
static atomic_size_t g_peak;
static _Thread_local unsigned long g_refused;

void bc_set_allocator(bc_alloc_fn alloc, bc_free_fn release, void *user)
{
    g_alloc = alloc ? alloc : default_alloc;
    g_free = release ? release : default_free;
    g_user = user;
}

unsigned long bc_alloc_refused(void) { return g_refused; }

size_t bc_bytes_in_use(void) { return atomic_load(&g_in_use); }
size_t bc_bytes_peak(void) { return atomic_load(&g_peak); }
void bc_reset_peak(void) { atomic_store(&g_peak, atomic_load(&g_in_use)); }

void *bc_malloc(size_t size)
{
    if (size > SIZE_MAX - sizeof(header)) {
        g_refused++;
        bc_error(BC_ERR_NOMEM, "out of memory: an allocation of %zu bytes is too large", size);
        return NULL;
    }
    header *h = g_alloc(size + sizeof(header), g_user);
    if (!h) {
        g_refused++;
        bc_error(BC_ERR_NOMEM, "out of memory: an allocation of %zu bytes failed", size);
        return NULL;
    }
    h->size = size;
    size_t now = atomic_fetch_add(&g_in_use, size) + size;
    size_t peak = atomic_load(&g_peak);
    while (now > peak && !atomic_compare_exchange_weak(&g_peak, &peak, now)) {
    }
    return h + 1;
}

void *bc_calloc(size_t count, size_t size)
{
    if (size && count > SIZE_MAX / size) {
        g_refused++;
        bc_error(BC_ERR_NOMEM, "out of memory: an allocation of %zu x %zu bytes is too large",
                 count, size);
        return NULL;
    }
    void *p = bc_malloc(count * size);
    if (p)
        memset(p, 0, count * size);
    return p;
}

void bc_free(void *ptr)
{
    if (!ptr)
        return;
    header *h = (header *)ptr - 1;
    atomic_fetch_sub(&g_in_use, h->size);
    g_free(h, g_user);
}

char *bc_strdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *p = bc_malloc(n);
    if (p)
        memcpy(p, s, n);
    return p;
}
