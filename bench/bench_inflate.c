/* bench_inflate: the cost of one curvature point of the closed-form models (issue 3: "the
 * scaling law and the energy model take microseconds per point"). Prints CSV:
 *   case,points,time_per_point_us,ratio_to_1us */
#include "bubblecast/inflate.h"

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

int main(int argc, char **argv)
{
    int n = argc > 1 ? atoi(argv[1]) : 1000000;
    bc_scaling_law law = bc_scaling_law_default();
    printf("case,points,time_per_point_us,ratio_to_1us\n");
    double best = 1e30, sink = 0;
    for (int round = 0; round < 5; round++) {
        double t0 = now();
        for (int i = 0; i < n; i++) {
            double k;
            unsigned flags = 0;
            bc_scaling_curvature(&law, 1e3 + 40.0 * (i % 1000), 1.6e-3, 1.72e5, 1.65e-4, &k,
                                 &flags);
            sink += k;
        }
        double per = (now() - t0) / n;
        if (per < best)
            best = per;
    }
    printf("scaling_curvature,%d,%.4f,%.4f\n", n, best * 1e6, best * 1e6);
    fprintf(stderr, "(checksum %g)\n", sink);
    return 0;
}
