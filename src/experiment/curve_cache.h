/* A process-wide memo of the inflation models' tabulated kappa_n curves (exp_rod.h's
 * bc_rod_curvature), keyed by every input the table is a function of: the section's wall
 * (profile, radius), its elastomer (G, the law), the model, the control, the range and the
 * values asked. A rod driven by the FEM then pays for its section's curve once per process:
 * the sweep's rows that share a section (lengths, scenarios, loads), the studio's and the
 * Python binding's repeated runs. The table found is the one the same inputs compute, so the
 * results are the same, bit for bit, whether it was found or computed. Thread-safe. */
#ifndef BC_CURVE_CACHE_H
#define BC_CURVE_CACHE_H

#include "bubblecast/exp_rod.h"

#include <stddef.h>

/* The key's bytes, appended field by field (no padding): */
typedef struct curve_key {
    unsigned char *bytes;
    size_t size, capacity;
    int failed; ///< out of memory while appending: the key is not used
} curve_key;

void curve_key_add(curve_key *k, const void *data, size_t size);
void curve_key_free(curve_key *k);

/* The curve stored under the key, deep-copied into *out: 1 found, 0 not (or out of memory). */
int curve_cache_find(const curve_key *k, bc_rod_curvature *out);
/* Keep a copy of the curve under the key (the least recently used one dropped past the
 * cache's capacity); nothing if memory is short. */
void curve_cache_store(const curve_key *k, const bc_rod_curvature *c);

#endif
