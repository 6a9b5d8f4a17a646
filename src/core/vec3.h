/* Small 3-vector helpers shared by the geometry of the rod, the mold and the meshes. */
#ifndef BC_CORE_VEC3_H
#define BC_CORE_VEC3_H

#include <math.h>

static inline double bc_dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* c = a x b (c may not alias a or b). */
static inline void bc_cross3(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static inline double bc_norm3(const double a[3]) { return sqrt(bc_dot3(a, a)); }

#endif
