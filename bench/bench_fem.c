/* bench_fem: the time of a whole curvature curve of the cross-section FEM, 40 pressures
 * from 0 to 23 kPa (98.5% of the limit pressure) for a VPS-16 cast section (R = 1.6 mm,
 * h_f = 165 um, Ca = 3), on the meshes of the convergence study (tests/test_fem_slow.c),
 * whose largest curvature errors along the curve (kappa R >= 1e-3, against 48 x 8) are
 * 6 x 1: 0.99% (at the edge of 1%), 12 x 2: 0.075% (within 1% with margin), 24 x 4:
 * 0.011%; also the default mesh and the sweep that locates the limit point; and the
 * traced branch under volume control (bc_fem_trace) from the reference state towards
 * kappa R = 1, through the pressure maximum, on the default 16 x 2 mesh and on 12 x 2,
 * with the spacing of the tests (step_max 0.05) and the default one (0.25): neo-Hookean
 * never reaches kappa R = 1 (kappa R ~ 0.54 at a stretch of 6), so these end at a
 * stretch of 6 (stretch_max), within 0.3% of 32 x 4 in kappa there (test_fem_slow.c).
 * Prints CSV:
 *   case,elements,dofs,pressures,time_s,newton_iterations,ratio_to_target
 * with the target 2 s per curve (the issue); for a trace, "pressures" is the number of
 * points recorded. Best of several runs; timings are noisy on shared machines: read the
 * ratio, or count instructions with
 *   valgrind --tool=callgrind ./bench_fem 1 */
#include "bubblecast/cast.h"
#include "bubblecast/fem.h"

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static bc_cast_result g_cast;
static bc_profile g_prof;
static bc_fem_point g_pts[1024];

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static void bench(const char *name, int around, int through, double p_max, int points, int reps)
{
    bc_fem_def d = bc_fem_def_default();
    d.shear_modulus = 1.72e5;
    d.elements_around = around;
    d.elements_through = through;
    bc_fem *f = NULL;
    if (bc_fem_create(&d, &g_prof, &f) != BC_OK) {
        fprintf(stderr, "%s: %s\n", name, bc_last_error());
        exit(1);
    }
    bc_fem_info info;
    bc_fem_get_info(f, &info);
    double best = 1e30;
    int iterations = 0, count = 0;
    for (int r = 0; r < reps; r++) {
        bc_fem_stats st;
        double t0 = now();
        int s = bc_fem_sweep(f, p_max, points, g_pts, &count, &st);
        double t = now() - t0;
        if (s < 0) {
            fprintf(stderr, "%s: %s\n", name, bc_last_error());
            exit(1);
        }
        if (t < best)
            best = t;
        iterations = st.iterations;
    }
    printf("%s,%d,%d,%d,%.4f,%d,%.4f\n", name, info.elements, info.dofs, count, best, iterations,
           best / 2.0);
    bc_fem_destroy(f);
}

static void bench_trace(const char *name, int around, int through, double step_max, int reps)
{
    bc_fem_def d = bc_fem_def_default();
    d.shear_modulus = 1.72e5;
    d.elements_around = around;
    d.elements_through = through;
    d.step_max = step_max;
    bc_fem *f = NULL;
    if (bc_fem_create(&d, &g_prof, &f) != BC_OK) {
        fprintf(stderr, "%s: %s\n", name, bc_last_error());
        exit(1);
    }
    bc_fem_info info;
    bc_fem_get_info(f, &info);
    double best = 1e30;
    int iterations = 0, count = 0;
    for (int r = 0; r < reps; r++) {
        bc_fem_stats st;
        double t0 = now();
        int s = bc_fem_trace(f, 1.0 / 1.6e-3, 6.0, 1024, g_pts, &count, &st);
        double t = now() - t0;
        if (s < 0 || st.limit_points != 1) {
            fprintf(stderr, "%s: %s\n", name, s < 0 ? bc_last_error() : "no limit point");
            exit(1);
        }
        if (t < best)
            best = t;
        iterations = st.iterations;
    }
    printf("%s,%d,%d,%d,%.4f,%d,%.4f\n", name, info.elements, info.dofs, count, best, iterations,
           best / 2.0);
    bc_fem_destroy(f);
}

int main(int argc, char **argv)
{
    int reps = argc > 1 ? atoi(argv[1]) : 5;
    if (reps < 1)
        reps = 1;
    bc_cast_def d = bc_cast_def_default();
    bc_material_find("VPS-16", &d.material);
    d.radius = 1.6e-3;
    d.drive = BC_DRIVE_CA;
    d.ca = 3.0;
    double hi = bc_cast_film_thickness(d.radius, d.ca, d.beta), w;
    if (bc_cast_wait_for_thickness(&d.material, d.radius, d.gravity, 165e-6, hi, &w) ||
        (d.wait_time = w, bc_cast_run(&d, &g_cast)) || bc_cast_profile(&g_cast, 181, &g_prof)) {
        fprintf(stderr, "cast: %s\n", bc_last_error());
        return 1;
    }
    printf("case,elements,dofs,pressures,time_s,newton_iterations,ratio_to_target\n");
    bench("curve_6x1", 6, 1, 2.3e4, 40, reps);
    bench("curve_12x2", 12, 2, 2.3e4, 40, reps);
    bench("curve_24x4", 24, 4, 2.3e4, 40, reps);
    bench("curve_default_16x2", 16, 2, 2.3e4, 40, reps);
    bench("to_limit_point_12x2", 12, 2, 3.0e4, 40, reps);
    bench_trace("trace_volume_12x2_step0.25", 12, 2, 0.25, reps);
    bench_trace("trace_volume_16x2_step0.25", 16, 2, 0.25, reps);
    bench_trace("trace_volume_16x2_step0.05", 16, 2, 0.05, reps);
    return 0;
}
