/* bench_rod: the rod engine's figures of issue 4.
 *   static_*: one static solve of a 100-segment rod with gravity, from bc_rod_create to the
 *     converged state (create + solve; destroy not counted), target 1 ms: the cantilever
 *     under its own weight w L^3 / B = 10 (non-dimensional, planar and 3D), and the paper's
 *     VPS-16 muscle hanging from a clamp (L = 0.32 m, B = 1.5e-6 N m^2, w = 0.03 N/m:
 *     Gamma = w L^3 / B = 655) at kappa_n = 5 / L, 3D.
 *   hang_curve_*: the contraction curve of that muscle, 100 natural curvatures from 0 to
 *     40 / L (its extended branch folds near kappa_n L = 29), as the experiment loads it:
 *     quasi-static loading (bc_rod_sweep: continuation along the stable branch, the fold
 *     located, the jump to the coiled branch) with self-contact (tube radius 1.6 mm), planar
 *     and 3D, target 100 ms;
 *   trace_curve_*: the same range traced through every fold (bc_rod_trace), unstable
 *     branches included: the bifurcation diagram, no target.
 *   dynamics_step_100_3d: one backward-Euler step of the muscle (3D, kappa_n L = 5, drag),
 *     the mean over 200 steps of 1 ms from rest, target "well under" 1 ms: 1 ms;
 *   n100000: a 10^5-segment rod (the cantilever, 3D), create + solve, with the memory the
 *     rod holds (bc_rod_get_info: bytes + factor_bytes) and the process's peak resident set
 *     (getrusage ru_maxrss); target 1 s (the 1 ms of 100 segments, linear in N).
 * Prints CSV:
 *   case,segments,time_s,iterations,ratio_to_target,points,bytes,factor_bytes,max_rss_kb
 * best of several runs (argv[1], default 5; at most 2 for n100000); argv[2], if given, runs
 * only the cases whose name contains it (for counting one case's instructions with
 * valgrind --tool=callgrind ./bench_rod 1 hang_curve_100_3d). A curve whose trace
 * fails is reported as case_FAILED with the points it recorded. Timings are noisy on
 * shared machines: read the ratio, or count instructions with valgrind --tool=callgrind. */
#include "bubblecast/rod.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#define PI 3.14159265358979323846

static bc_rod_point g_pts[4096];
static const char *g_only; /* run only the cases whose name contains it (NULL: all) */

static int skip(const char *name) { return g_only && !strstr(name, g_only); }

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static long max_rss_kb(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_maxrss;
}

static bc_rod_def cantilever(int n, int planar)
{
    bc_rod_def d = bc_rod_def_default();
    d.length = 1;
    d.segments = n;
    d.bending_stiffness = 1;
    d.weight_per_length = 10;
    d.planar = planar;
    return d;
}

/* The VPS-16 muscle hanging from a clamp at the top, bending towards +x. */
static bc_rod_def muscle(int n, int planar, int contact)
{
    bc_rod_def d = bc_rod_def_default();
    d.length = 0.32;
    d.segments = n;
    d.bending_stiffness = 1.5e-6;
    d.weight_per_length = 0.03;
    d.tangent[0] = 0, d.tangent[1] = -1, d.tangent[2] = 0;
    d.normal[0] = 1, d.normal[1] = 0, d.normal[2] = 0;
    d.planar = planar;
    d.self_contact = contact;
    d.tube_radius = 1.6e-3;
    return d;
}

static void fail(const char *name, const char *what)
{
    fprintf(stderr, "%s: %s: %s\n", name, what, bc_last_error());
    exit(1);
}

/* create + solve at p (the definition's parameter), best of reps. */
static void bench_static(const char *name, const bc_rod_def *d, double p, double target, int reps)
{
    if (skip(name))
        return;
    double best = 1e30;
    int iterations = 0;
    bc_rod_info info = {0};
    for (int k = 0; k < reps; k++) {
        bc_rod *r = NULL;
        bc_rod_stats st;
        bc_rod_point pt;
        double t0 = now();
        if (bc_rod_create(d, &r) != BC_OK)
            fail(name, "create");
        int s = bc_rod_solve(r, p, &pt, &st);
        double t = now() - t0;
        if (s != BC_OK)
            fail(name, "solve");
        if (t < best)
            best = t;
        iterations = st.iterations;
        bc_rod_get_info(r, &info);
        if (k == 0)
            fprintf(stderr, "%s: tip (%.6f, %.6f, %.6f) / L, %d steps, residual %.2e\n", name,
                    pt.tip[0] / d->length, pt.tip[1] / d->length, pt.tip[2] / d->length, st.steps,
                    pt.residual);
        bc_rod_destroy(r);
    }
    printf("%s,%d,%.6f,%d,%.4f,1,%zu,%zu,%ld\n", name, d->segments, best, iterations, best / target,
           info.bytes, info.factor_bytes, max_rss_kb());
}

/* The contraction curve: create, then a sweep (or trace) over n_values curvatures. */
static void bench_curve(const char *name, const bc_rod_def *d, double k_max, int n_values,
                        double target, int reps, int trace)
{
    if (skip(name))
        return;
    double vals[100], best = 1e30;
    int iterations = 0, count = 0, folds = 0, failed = 0;
    for (int i = 0; i < n_values; i++)
        vals[i] = k_max * i / (n_values - 1);
    bc_rod_info info = {0};
    for (int k = 0; k < reps; k++) {
        bc_rod *r = NULL;
        bc_rod_stats st;
        double t0 = now();
        if (bc_rod_create(d, &r) != BC_OK)
            fail(name, "create");
        int s = trace ? bc_rod_trace(r, vals, n_values, 4096, g_pts, &count, &st)
                      : bc_rod_sweep(r, vals, n_values, 4096, g_pts, &count, &st);
        double t = now() - t0;
        if (s != BC_OK) {
            /* reported, not fatal: the row says how far the curve got */
            fprintf(stderr, "%s: trace failed after %d points: %s\n", name, count, bc_last_error());
            failed = 1;
        }
        if (t < best)
            best = t;
        iterations = st.iterations;
        folds = st.folds;
        bc_rod_get_info(r, &info);
        bc_rod_destroy(r);
    }
    double lmin = 1;
    int contacts = 0;
    for (int i = 0; i < count; i++) {
        double l = -g_pts[i].tip[1] / d->length;
        if (l < lmin)
            lmin = l;
        if (g_pts[i].self_contacts > contacts)
            contacts = g_pts[i].self_contacts;
    }
    fprintf(stderr, "%s: %d points, %d folds, l/L down to %.3f, up to %d self-contacts\n", name,
            count, folds, lmin, contacts);
    printf("%s%s,%d,%.6f,%d,%.4f,%d,%zu,%zu,%ld\n", name, failed ? "_FAILED" : "", d->segments,
           best, iterations, best / target, count, info.bytes, info.factor_bytes, max_rss_kb());
}

static double curl(double t, void *ctx)
{
    (void)t, (void)ctx;
    return 5 / 0.32;
}

/* Steps of the muscle's motion from rest after the natural curvature is switched on. */
static void bench_dynamics(const char *name, int reps)
{
    if (skip(name))
        return;
    bc_rod_def d = muscle(100, 0, 0);
    double best = 1e30;
    int its = 0, steps = 0;
    for (int k = 0; k < reps; k++) {
        bc_rod *r = NULL;
        if (bc_rod_create(&d, &r) != BC_OK || bc_rod_solve(r, 0.0, NULL, NULL) != BC_OK)
            fail(name, "create");
        bc_rod_dynamics dy = bc_rod_dynamics_default();
        dy.mass_per_length = 3e-3; /* the VPS-16 tube, kg/m */
        dy.drag_normal = dy.drag_tangent = 1e-3;
        dy.dt_initial = dy.dt_min = dy.dt_max = 1e-3;
        if (bc_rod_dynamics_start(r, &dy) != BC_OK)
            fail(name, "start");
        bc_rod_stats st;
        double t0 = now();
        if (bc_rod_advance(r, 0.2, curl, NULL, &st) != BC_OK)
            fail(name, "advance");
        double t = (now() - t0) / st.steps;
        if (t < best)
            best = t;
        its = st.iterations;
        steps = st.steps;
        bc_rod_destroy(r);
    }
    printf("%s,%d,%.6f,%d,%.4f,%d,0,0,%ld\n", name, d.segments, best, its, best / 1e-3, steps,
           max_rss_kb());
}

/* The fish tail of examples/fig1f_fish_tail.json flapping in water for 10 s: a 50 mm stem
 * of 100 segments and two 30 mm branches of 60 at +-30 degrees, the example's VPS-32 tube
 * (B1 = 1.256e-5, B2 = 2.072e-5, C = 1.109e-5 N m^2, 0.01153 kg/m with the added mass,
 * water's slender-body drag c_n = 0.002971, c_t = 0.001945 N s/m^2, density matched: no
 * weight), kappa_n = 62.83 (1 - cos 2 pi t) / 2 1/m (the CLI's sine of 1 s up to the
 * pressure of kappa_n L = pi for the stem), the steps adapting from 1 ms up to 25 ms. */
static double flap(double t, void *ctx)
{
    (void)ctx;
    return 62.83 * (1 - cos(2 * PI * t)) / 2;
}

static void bench_fish_tail(const char *name, int reps)
{
    if (skip(name))
        return;
    bc_rod_branch b[3];
    for (int k = 0; k < 3; k++) {
        bc_rod_def d = bc_rod_def_default();
        d.length = k == 0 ? 0.05 : 0.03;
        d.segments = k == 0 ? 100 : 60;
        d.bending_stiffness = 1.256e-5;
        d.bending_stiffness_2 = 2.072e-5;
        d.twist_stiffness = 1.109e-5;
        d.weight_per_length = 0;
        b[k].def = d;
        b[k].parent = k == 0 ? -1 : 0;
        double a = k == 0 ? 0 : (k == 1 ? 1 : -1) * PI / 6, *Q = b[k].offset;
        double c = cos(a), sn = sin(a), R[9] = {1, 0, 0, 0, c, -sn, 0, sn, c};
        memcpy(Q, R, sizeof R);
    }
    double best = 1e30, amp = 0;
    int its = 0, steps = 0;
    for (int k = 0; k < reps; k++) {
        bc_rod_network *net = NULL;
        if (bc_rod_network_create(b, 3, &net) != BC_OK)
            fail(name, "create");
        bc_rod_dynamics dy = bc_rod_dynamics_default();
        dy.mass_per_length = 0.01153;
        dy.drag_normal = 0.002971;
        dy.drag_tangent = 0.001945;
        dy.dt_initial = 1e-3;
        dy.dt_max = 0.025;
        if (bc_rod_network_dynamics_start(net, &dy) != BC_OK)
            fail(name, "start");
        double t0 = now(), lo = 1e30, hi = -1e30;
        its = steps = 0;
        for (int f = 1; f <= 400; f++) {
            bc_rod_stats st;
            if (bc_rod_network_advance(net, 0.025 * f, flap, NULL, &st) != BC_OK)
                fail(name, "advance");
            its += st.iterations;
            steps += st.steps;
            if (f > 360) {
                double xyz[3 * 61];
                bc_rod_centerline(bc_rod_network_branch(net, 1), xyz, 61);
                lo = fmin(lo, xyz[3 * 60 + 2]);
                hi = fmax(hi, xyz[3 * 60 + 2]);
            }
        }
        double t = now() - t0;
        best = fmin(best, t);
        amp = 0.5 * (hi - lo);
        bc_rod_network_destroy(net);
    }
    fprintf(stderr,
            "%s: 10 s in %d steps, %d Newton iterations; a branch tip's z swings by +-%.2f mm in "
            "the last second\n",
            name, steps, its, amp * 1e3);
    /* the target: "a few seconds", taken as 3 s */
    printf("%s,220,%.6f,%d,%.4f,%d,0,0,%ld\n", name, best, its, best / 3.0, steps, max_rss_kb());
}

int main(int argc, char **argv)
{
    int reps = argc > 1 ? atoi(argv[1]) : 5;
    g_only = argc > 2 ? argv[2] : NULL;
    if (reps < 1)
        reps = 1;
    printf("case,segments,time_s,iterations,ratio_to_target,points,bytes,factor_bytes,"
           "max_rss_kb\n");
    bc_rod_def d = cantilever(100, 1);
    bench_static("static_cantilever_w10_planar", &d, 0.0, 1e-3, reps);
    d = cantilever(100, 0);
    bench_static("static_cantilever_w10_3d", &d, 0.0, 1e-3, reps);
    d = muscle(100, 0, 0);
    d.kappa_n = 5 / d.length;
    bench_static("static_muscle_hang_k5_3d", &d, d.kappa_n, 1e-3, reps);
    d = muscle(100, 1, 1);
    bench_curve("hang_curve_100_planar", &d, 40 / d.length, 100, 0.1, reps, 0);
    d = muscle(100, 0, 1);
    bench_curve("hang_curve_100_3d", &d, 40 / d.length, 100, 0.1, reps, 0);
    d = muscle(100, 1, 1);
    bench_curve("trace_curve_100_planar", &d, 40 / d.length, 100, 0.1, 1, 1);
    bench_dynamics("dynamics_step_100_3d", reps);
    bench_fish_tail("fish_tail_10s", reps > 2 ? 2 : 1);
    d = cantilever(100000, 0);
    bench_static("n100000_cantilever_w10_3d", &d, 0.0, 1.0, reps > 2 ? 2 : 1);
    (void)PI;
    return 0;
}
