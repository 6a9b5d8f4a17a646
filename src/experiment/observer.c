/* The experiments' observer (experiment.h). */
#include "bubblecast/experiment.h"

#include <math.h>

int bc_observe(const bc_observer *observer, const bc_event *event)
{
    if (!observer || !observer->fn || !event)
        return 0;
    return observer->fn(event, observer->user) != 0;
}

bc_event bc_event_step(const char *stage, int kind, int done, int total)
{
    bc_event e = {stage, kind, done, total, NAN, NAN, 0, NULL, -1};
    return e;
}

void bc_linspace(double v0, double v1, int n, double *v)
{
    for (int i = 0; i < n; i++)
        v[i] = i == n - 1 ? v1 : v0 + (v1 - v0) * i / (n - 1);
}
