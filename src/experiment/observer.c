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
