/* bench_cast: the time of one whole cast (deposition, drainage, bath, profile), then of the
 * same plus the void outline and the section's properties (what `bubblecast cast` computes,
 * "+section" rows), for the reference actuator and across tube radii. Prints CSV:
 *   case,size,time_us,iterations,ratio_to_target
 * where the target is 1 ms per cast (issue 2: "well under a millisecond"). Timings are
 * noisy on shared machines: read the ratio, or count instructions with
 *   valgrind --tool=callgrind ./bench_cast 200 */
#include "bubblecast/cast.h"
#include "bubblecast/section.h"

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static bc_cast_result g_result;

#define FILM_POINTS 400
static double g_x[2 * FILM_POINTS + 2 * BC_BATH_MAX_POINTS],
    g_y[2 * FILM_POINTS + 2 * BC_BATH_MAX_POINTS];

/* One design from the recipe to the section's properties: what `bubblecast cast` computes. */
static int whole_cast(const bc_cast_def *def, bc_section *sec)
{
    int n = 0;
    if (bc_cast_run(def, &g_result) != 0 ||
        bc_cast_void_outline(&g_result, FILM_POINTS, g_x, g_y, (int)(sizeof g_x / sizeof g_x[0]),
                             &n) != 0 ||
        bc_section_from_outline(def->radius, g_x, g_y, n, sec) != 0)
        return -1;
    return 0;
}

static void bench_cast(const char *name, bc_cast_def def, int reps)
{
    double best = 1e30, best_chain = 1e30;
    int iterations = 0;
    bc_section sec;
    for (int round = 0; round < 5; round++) {
        double t0 = now();
        for (int i = 0; i < reps; i++)
            if (bc_cast_run(&def, &g_result) != 0) {
                fprintf(stderr, "%s: cast failed\n", name);
                exit(1);
            }
        double t1 = now();
        for (int i = 0; i < reps; i++)
            if (whole_cast(&def, &sec) != 0) {
                fprintf(stderr, "%s: section failed\n", name);
                exit(1);
            }
        double t2 = now();
        if ((t1 - t0) / reps < best)
            best = (t1 - t0) / reps;
        if ((t2 - t1) / reps < best_chain)
            best_chain = (t2 - t1) / reps;
        iterations = g_result.bath.iterations;
    }
    printf("%s,%d,%.2f,%d,%.4f\n", name, def.profile_points, best * 1e6, iterations, best / 1e-3);
    printf("%s+section,%d,%.2f,%d,%.4f\n", name, def.profile_points, best_chain * 1e6, iterations,
           best_chain / 1e-3);
}

static void bench_bath(int steps, int reps)
{
    bc_bath_def d = bc_bath_def_default();
    d.steps = steps;
    static bc_bath bath;
    double R = 2.4e-3, hi = 0.332 * R, lc = 0.001363;
    bc_film film = bc_film_from_apex(hi, 1.4e-4);
    double best = 1e30;
    for (int round = 0; round < 5; round++) {
        double t0 = now();
        for (int i = 0; i < reps; i++)
            bc_cast_bath_solve(R, &film, lc, 3.141592653589793 * (R - hi) * (R - hi), &d, &bath);
        double per = (now() - t0) / reps;
        if (per < best)
            best = per;
    }
    printf("bath_steps,%d,%.2f,%d,%.4f\n", steps, best * 1e6, bath.iterations, best / 1e-3);
}

int main(int argc, char **argv)
{
    int reps = argc > 1 ? atoi(argv[1]) : 2000;
    printf("case,size,time_us,iterations,ratio_to_target\n");
    bc_cast_def def = bc_cast_def_default();
    bench_cast("cast_reference", def, reps);
    double radii[] = {0.5e-3, 1.6e-3, 3.2e-3, 6.4e-3};
    const char *names[] = {"cast_R0.5mm", "cast_R1.6mm", "cast_R3.2mm", "cast_R6.4mm"};
    for (int k = 0; k < 4; k++) {
        bc_cast_def d = def;
        d.radius = radii[k];
        bench_cast(names[k], d, reps);
    }
    bc_cast_def fine = def;
    fine.profile_points = 721;
    bench_cast("cast_721_points", fine, reps / 4 + 1);
    int steps[] = {64, 128, 256, 512, 1024};
    for (int k = 0; k < 5; k++)
        bench_bath(steps[k], reps);
    return 0;
}
