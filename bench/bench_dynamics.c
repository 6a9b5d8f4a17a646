/* Accuracy against cost of the rod's integrators (rod.h, "Dynamics"; docs/models/rod.md
 * section 12b): the VPS-16 muscle of bench_rod (L = 0.32 m, B = 1.5e-6 N m^2, w = 0.03 N/m,
 * 100 segments, 3D, mu = 3e-3 kg/m, c_n = c_t = 1e-3 N s/m^2) hanging from its clamp at
 * rest, kappa_n raised to K = kappa_n L = 10, one simulated second:
 *   muscle_1s_step: stepped at t = 0;
 *   muscle_1s_ramp: raised over 10 ms, K (1 - cos(pi t / 0.01)) / 2 (a pressure does not
 *     rise faster than the tube fills);
 *   muscle_1s_ramp200ms: the same over 0.2 s (the fast bending modes hardly excited);
 * each integrator at fixed steps, at its default steps (Newton's iteration count) and at a
 * few tolerances. The error is the largest distance of a node from the reference (TR-BDF2
 * at fixed steps of 1e-4 s) over the 20 frames 0.05 s apart, over L; the reference's own
 * uncertainty is printed (its difference from steps of 2e-4 s, over 3). Target: within
 * 1e-3 L in at most 50 ms. The network's motion (the fish tail) takes backward Euler only:
 * bench_rod's fish_tail_10s.
 * Prints CSV: case,integrator,dt_s,tolerance,time_s,steps,rejected,iterations,error_L
 * (best time of argv[1] runs, default 1; argv[2], if given, runs only the cases whose name
 * contains it); a run refused or failed (the reason on stderr) is case_FAILED. Timings
 * are noisy on shared machines: read the ratios. */
#define _POSIX_C_SOURCE 200809L
#include "bubblecast/bubblecast.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define FRAMES 20
#define NODES  101

static const char *g_only;

static int skip(const char *name) { return g_only && !strstr(name, g_only); }

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static double g_ramp; /* the rise time of kappa_n [s] (0: a step) */

static double curl(double t, void *ctx)
{
    (void)ctx;
    const double K = 10 / 0.32;
    return g_ramp > 0 && t < g_ramp ? 0.5 * K * (1 - cos(3.14159265358979323846 * t / g_ramp)) : K;
}

static bc_rod_def muscle(void)
{
    bc_rod_def d = bc_rod_def_default();
    d.length = 0.32;
    d.segments = NODES - 1;
    d.bending_stiffness = 1.5e-6;
    d.weight_per_length = 0.03;
    d.tangent[0] = 0, d.tangent[1] = -1, d.tangent[2] = 0;
    d.normal[0] = 1, d.normal[1] = 0, d.normal[2] = 0;
    d.tube_radius = 1.6e-3;
    return d;
}

typedef struct run {
    double time_s;
    int steps, rejected, iterations, ok;
} run;

/* One second of the muscle: the frames' centerlines into xyz [FRAMES x 3 NODES]. dt > 0:
 * fixed steps; else tol (NaN: the iteration-count control). */
static run muscle_run(int integrator, double dt, double tol, double *xyz)
{
    run out = {0, 0, 0, 0, 0};
    bc_rod_def d = muscle();
    bc_rod *r = NULL;
    if (bc_rod_create(&d, &r) != BC_OK || bc_rod_solve(r, 0.0, NULL, NULL) != BC_OK) {
        fprintf(stderr, "muscle: create: %s\n", bc_last_error());
        bc_rod_destroy(r);
        return out;
    }
    bc_rod_dynamics dy = bc_rod_dynamics_default();
    dy.mass_per_length = 3e-3;
    dy.drag_normal = dy.drag_tangent = 1e-3;
    dy.integrator = integrator;
    dy.tolerance = tol;
    if (dt > 0)
        dy.dt_initial = dy.dt_min = dy.dt_max = dt;
    double t0 = now();
    if (bc_rod_dynamics_start(r, &dy) != BC_OK) {
        fprintf(stderr, "muscle: start: %s\n", bc_last_error());
        bc_rod_destroy(r);
        return out;
    }
    out.ok = 1;
    for (int f = 1; f <= FRAMES; f++) {
        bc_rod_stats st;
        if (bc_rod_advance(r, 1.0 * f / FRAMES, curl, NULL, &st) != BC_OK) {
            fprintf(stderr, "muscle: advance: %s\n", bc_last_error());
            out.ok = 0;
            break;
        }
        out.steps += st.steps;
        out.rejected += st.rejected;
        out.iterations += st.iterations;
        bc_rod_centerline(r, xyz + (size_t)(f - 1) * 3 * NODES, NODES);
    }
    out.time_s = now() - t0;
    bc_rod_destroy(r);
    return out;
}

static double traj_error(const double *a, const double *b, double L)
{
    double e = 0;
    for (int k = 0; k < FRAMES * NODES; k++)
        e = fmax(e, sqrt(pow(a[3 * k] - b[3 * k], 2) + pow(a[3 * k + 1] - b[3 * k + 1], 2) +
                         pow(a[3 * k + 2] - b[3 * k + 2], 2)));
    return e / L;
}

static const char *name_of(int integ)
{
    return integ == BC_ROD_TR_BDF2             ? "tr-bdf2"
           : integ == BC_ROD_ENERGY_CONSERVING ? "energy-conserving"
                                               : "backward-euler";
}

static void bench_muscle(const char *name, double ramp, int reps)
{
    if (skip(name))
        return;
    g_ramp = ramp;
    static double ref[FRAMES * 3 * NODES], ref2[FRAMES * 3 * NODES], x[FRAMES * 3 * NODES];
    run rr = muscle_run(BC_ROD_TR_BDF2, 1e-4, NAN, ref);
    muscle_run(BC_ROD_TR_BDF2, 2e-4, NAN, ref2);
    double eref = traj_error(ref2, ref, 0.32);
    fprintf(stderr,
            "%s: reference TR-BDF2 dt = 1e-4 s, %d steps, %.1f s; dt = 2e-4 s differs by "
            "%.2e L (the reference's own error ~ %.1e L)\n",
            name, rr.steps, rr.time_s, eref, eref / 3);
    struct {
        int integ;
        double dt, tol;
    } cases[] = {{BC_ROD_BACKWARD_EULER, 0, NAN},    {BC_ROD_BACKWARD_EULER, 1e-3, NAN},
                 {BC_ROD_BACKWARD_EULER, 2e-4, NAN}, {BC_ROD_TR_BDF2, 0, NAN},
                 {BC_ROD_TR_BDF2, 2e-3, NAN},        {BC_ROD_TR_BDF2, 1e-3, NAN},
                 {BC_ROD_TR_BDF2, 5e-4, NAN},        {BC_ROD_TR_BDF2, 0, 3e-2},
                 {BC_ROD_TR_BDF2, 0, 1e-2},          {BC_ROD_TR_BDF2, 0, 3e-3},
                 {BC_ROD_TR_BDF2, 0, 1e-3},          {BC_ROD_ENERGY_CONSERVING, 0, NAN}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        run best = {1e30, 0, 0, 0, 0};
        for (int k = 0; k < reps; k++) {
            run q = muscle_run(cases[c].integ, cases[c].dt, cases[c].tol, x);
            if (!q.ok) {
                best = q;
                break;
            }
            if (q.time_s < best.time_s)
                best = q;
        }
        if (!best.ok) {
            printf("%s_FAILED,%s,%g,%g,0,0,0,0,0\n", name, name_of(cases[c].integ), cases[c].dt,
                   cases[c].tol);
            continue;
        }
        printf("%s,%s,%g,%g,%.6f,%d,%d,%d,%.3e\n", name, name_of(cases[c].integ), cases[c].dt,
               cases[c].tol, best.time_s, best.steps, best.rejected, best.iterations,
               traj_error(x, ref, 0.32));
        fflush(stdout);
    }
}

int main(int argc, char **argv)
{
    int reps = argc > 1 ? atoi(argv[1]) : 1;
    if (reps < 1)
        reps = 1;
    g_only = argc > 2 ? argv[2] : NULL;
    printf("case,integrator,dt_s,tolerance,time_s,steps,rejected,iterations,error_L\n");
    bench_muscle("muscle_1s_ramp200ms", 0.2, reps);
    bench_muscle("muscle_1s_ramp", 0.01, reps);
    bench_muscle("muscle_1s_step", 0, reps);
    return 0;
}
