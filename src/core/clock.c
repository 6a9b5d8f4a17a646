/* The wall clock of the solvers' statistics (core.h). */
#include "core/core.h"

#include <time.h>

double bc_wall_time(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
