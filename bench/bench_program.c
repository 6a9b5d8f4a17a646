/* bench_program: the inverse problems of issue 6. Prints CSV
 *   case,size,time_s,ratio_to_target
 * - fingers_4: the four fingers of examples/fig1c_fingers.json designed (their membranes,
 *   waiting times, the bubble, the feasibility bounds), per call; target 1 ms;
 * - monte_carlo_1e5_2threads: 10^5 Monte Carlo samples of the casting and scaling-law chain
 *   of those fingers under the default scatter, on two threads; target 1 s; and the same on
 *   one thread (the ratio is the parallel speed-up).
 * - shape_8_segments[_gravity]: the waiting times of 8 segments that bend an 80 mm actuator
 *   (80 rod segments) into the centerline of a ramp of waiting times at 30 kPa, found by
 *   BOBYQA through the rod engine from the middle of the range; target a few seconds, 3 s.
 * Usage: bench_program [reps]. Timings are noisy on shared machines: read the ratios, or
 * count instructions with valgrind --tool=callgrind ./bench_program 1. */
#include "bubblecast/material.h"
#include "bubblecast/program.h"

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
    int reps = argc > 1 ? atoi(argv[1]) : 5;
    if (reps < 1)
        reps = 1;
    bc_cast_def b = bc_cast_def_default();
    if (bc_material_find("VPS-32", &b.material) != BC_OK)
        return 1;
    b.radius = 1.6e-3;
    b.drive = BC_DRIVE_CA;
    b.ca = 3;
    b.inject_time = 60;
    bc_scaling_law law = bc_scaling_law_default();
    const double pi = 3.141592653589793;
    bc_program_finger f[4];
    for (int k = 0; k < 4; k++) {
        f[k].length = 12e-3;
        f[k].angle = pi / 2;
        f[k].pressure = 35e3 + 5e3 * k;
    }
    static bc_program_fingers_result r;
    printf("case,size,time_s,ratio_to_target\n");
    int calls = 2000;
    double best = 1e30;
    for (int q = 0; q < reps; q++) {
        double t0 = now();
        for (int i = 0; i < calls; i++)
            if (bc_program_fingers(&b, &law, f, 4, &r) != BC_OK || !r.feasible)
                return 1;
        double t = (now() - t0) / calls;
        best = t < best ? t : best;
    }
    printf("fingers_4,4,%.9f,%.6f\n", best, best / 1e-3);
    bc_program_scatter sc = bc_program_scatter_default();
    static bc_program_mc_result m;
    for (int threads = 2; threads >= 1; threads--) {
        best = 1e30;
        for (int q = 0; q < (reps < 3 ? reps : 3); q++) {
            double t0 = now();
            if (bc_program_fingers_mc(&b, &law, f, &r, &sc, 100000, 1, threads, &m, NULL, NULL) !=
                BC_OK)
                return 1;
            double t = now() - t0;
            best = t < best ? t : best;
        }
        printf("monte_carlo_1e5_%dthreads,100000,%.6f,%.4f\n", threads, best, best / 1.0);
    }
    fprintf(stderr, "monte carlo: %d of %d castable, in order %.4f\n", m.castable, m.samples,
            m.in_order);
    for (int grav = 0; grav <= 1; grav++) {
        bc_program_shape_def d = bc_program_shape_def_default();
        d.nodes = 80;
        d.gravity = grav;
        static double target[3 * 81], ts[81], xyz[3 * 81];
        for (int j = 0; j < 80; j++) {
            ts[j] = d.length * (j + 1) / 80;
            target[3 * j] = ts[j];
            target[3 * j + 1] = target[3 * j + 2] = 0;
        }
        d.target = target;
        d.target_s = ts;
        d.target_points = 80;
        d.max_evaluations = 1;
        static bc_program_shape_result sr;
        if (bc_program_shape(&b, &law, &d, &sr) != BC_ERR_NO_CONVERGENCE) /* the bounds */
            return 1;
        double tw[8];
        for (int k = 0; k < 8; k++)
            tw[k] = sr.wait_min + (0.2 + 0.6 * k / 7.0) * (sr.wait_max - sr.wait_min);
        if (bc_program_shape_forward(&b, &law, &d, tw, xyz) != BC_OK)
            return 1;
        for (int j = 0; j < 80; j++)
            for (int i = 0; i < 3; i++)
                target[3 * j + i] = xyz[3 * (j + 1) + i];
        d.max_evaluations = 4000;
        best = 1e30;
        for (int q = 0; q < (reps < 2 ? reps : 2); q++) {
            double t0 = now();
            if (bc_program_shape(&b, &law, &d, &sr) != BC_OK)
                return 1;
            double t = now() - t0;
            best = t < best ? t : best;
        }
        printf("shape_8_segments%s,8,%.6f,%.4f\n", grav ? "_gravity" : "", best, best / 3.0);
        fprintf(stderr, "shape%s: %d rod solves, rms %.2g L\n", grav ? " (gravity)" : "",
                sr.evaluations, sr.rms);
    }
    return 0;
}
