/* The models' kappa_n curves memoised per process (curve_cache.h). */
#include "experiment/curve_cache.h"

#include "core/core.h"

#include <pthread.h>
#include <stdlib.h>
#include <string.h>

enum { CAPACITY_MAX = 64 };

typedef struct entry {
    unsigned char *key;
    size_t size;
    unsigned long used; ///< the clock at the last use (0: empty)
    bc_rod_curvature curve;
} entry;

static pthread_mutex_t g_lock = PTHREAD_MUTEX_INITIALIZER;
static entry g_entries[CAPACITY_MAX];
static int g_capacity = 32;
static unsigned long g_clock, g_hits, g_misses;

void curve_key_add(curve_key *k, const void *data, size_t size)
{
    if (k->failed || size == 0)
        return;
    if (k->size + size > k->capacity) {
        size_t cap = k->capacity ? k->capacity : 256;
        while (cap < k->size + size)
            cap *= 2;
        unsigned char *b = bc_malloc(cap);
        if (!b) {
            k->failed = 1;
            return;
        }
        if (k->size)
            memcpy(b, k->bytes, k->size);
        bc_free(k->bytes);
        k->bytes = b;
        k->capacity = cap;
    }
    memcpy(k->bytes + k->size, data, size);
    k->size += size;
}

void curve_key_free(curve_key *k)
{
    bc_free(k->bytes);
    memset(k, 0, sizeof *k);
}

/* A deep copy of the curve's tables (the scalars copied with it). */
static int copy_curve(const bc_rod_curvature *from, bc_rod_curvature *to)
{
    *to = *from;
    to->p = to->k = to->v = NULL;
    size_t bytes = sizeof(double) * (size_t)from->n;
    if (from->n > 0) {
        to->p = bc_malloc(bytes);
        to->k = bc_malloc(bytes);
        to->v = from->v ? bc_malloc(bytes) : NULL;
        if (!to->p || !to->k || (from->v && !to->v)) {
            bc_rod_curvature_free(to);
            return 0;
        }
        memcpy(to->p, from->p, bytes);
        memcpy(to->k, from->k, bytes);
        if (from->v)
            memcpy(to->v, from->v, bytes);
    }
    return 1;
}

static entry *lookup(const curve_key *k)
{
    for (int i = 0; i < g_capacity; i++)
        if (g_entries[i].used && g_entries[i].size == k->size &&
            memcmp(g_entries[i].key, k->bytes, k->size) == 0)
            return &g_entries[i];
    return NULL;
}

int curve_cache_find(const curve_key *k, bc_rod_curvature *out)
{
    if (k->failed || k->size == 0)
        return 0;
    pthread_mutex_lock(&g_lock);
    entry *e = g_capacity > 0 ? lookup(k) : NULL;
    int found = e && copy_curve(&e->curve, out);
    if (found) {
        e->used = ++g_clock;
        g_hits++;
    } else {
        g_misses++;
    }
    pthread_mutex_unlock(&g_lock);
    return found;
}

static void drop(entry *e)
{
    bc_free(e->key);
    bc_rod_curvature_free(&e->curve);
    memset(e, 0, sizeof *e);
}

void curve_cache_store(const curve_key *k, const bc_rod_curvature *c)
{
    if (k->failed || k->size == 0)
        return;
    pthread_mutex_lock(&g_lock);
    if (g_capacity > 0 && !lookup(k)) {
        entry *e = &g_entries[0];
        for (int i = 1; i < g_capacity && e->used; i++)
            if (!g_entries[i].used || g_entries[i].used < e->used)
                e = &g_entries[i];
        drop(e);
        e->key = bc_malloc(k->size);
        if (e->key && copy_curve(c, &e->curve)) {
            memcpy(e->key, k->bytes, k->size);
            e->size = k->size;
            e->used = ++g_clock;
        } else {
            bc_free(e->key);
            memset(e, 0, sizeof *e);
        }
    }
    pthread_mutex_unlock(&g_lock);
}

int bc_rod_curvature_cache_set(int entries)
{
    if (entries < 0 || entries > CAPACITY_MAX)
        return bc_error(BC_ERR_INVALID, "curve cache: entries = %d: need 0 to %d", entries,
                        CAPACITY_MAX);
    pthread_mutex_lock(&g_lock);
    for (int i = 0; i < CAPACITY_MAX; i++)
        if (g_entries[i].used)
            drop(&g_entries[i]);
    g_capacity = entries;
    g_hits = g_misses = 0;
    pthread_mutex_unlock(&g_lock);
    return BC_OK;
}

void bc_rod_curvature_cache_stats(unsigned long *hits, unsigned long *misses)
{
    pthread_mutex_lock(&g_lock);
    if (hits)
        *hits = g_hits;
    if (misses)
        *misses = g_misses;
    pthread_mutex_unlock(&g_lock);
}
