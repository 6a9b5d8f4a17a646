/* Slower rod studies, run when BC_SLOW_TESTS is set (skipped otherwise): the convergence
 * of the fold of the hanging rod (Gamma = 100) with N against the shooting family
 * K(theta'(0)), second order; the paper's sharp transition for a long muscle, Gamma = 1000,
 * planar and 3D with self-contact, traced in kappa_n to 40 / L (no interpenetration at any
 * recorded point's final state; the coil stops contracting); a 10^5-segment rod. The
 * shooting reference is in tests/test_rod.c, included here without its main. */
#define TEST_ROD_NO_MAIN
#pragma GCC diagnostic ignored "-Wunused-function"
#include "test_rod.c"

/* The fold of the extended branch, N = 50 .. 400: order 2 against the shooting. */
static void test_fold_convergence(void)
{
    enum { M = 4 };
    const double Gamma = 100;
    ref_rod q = ref_nd();
    q.theta0 = -PI / 2;
    q.w = Gamma;
    double af, y[4], Kf = ref_hang_fold(&q, 1e-4, 10, &af, y), h[M], err[M];
    for (int k = 0; k < M; k++) {
        bc_rod_def d = hang_def(50 << k, 1);
        d.weight_per_length = Gamma;
        bc_rod *r = make(&d);
        if (!r)
            return;
        double vals[2] = {0, 12};
        bc_rod_point pts[64];
        int count = 0;
        CHECK_OK(bc_rod_trace(r, vals, 2, 64, pts, &count, NULL));
        h[k] = 1.0 / d.segments;
        err[k] = NAN;
        for (int i = 0; i < count; i++)
            if (pts[i].fold) {
                err[k] = fabs(pts[i].kappa_n - Kf) / Kf;
                fprintf(stderr, "  N = %3d: fold at kappa_n L = %.7f (shooting %.7f): %.2e\n",
                        d.segments, pts[i].kappa_n, Kf, err[k]);
                break;
            }
        bc_rod_destroy(r);
    }
    CHECK_ORDER(h, err, M, 2.0, 0.2);
}

/* Gamma = 1000: the extended branch folds near kappa_n L = 23.19 (shooting); with
 * self-contact the coil stacks its turns. */
static void test_long_muscle(void)
{
    const double Gamma = 1000, a = 1.0 / 200;
    ref_rod q = ref_nd();
    q.theta0 = -PI / 2;
    q.w = Gamma;
    double af, y[4], Kf = ref_hang_fold(&q, 1e-9, 1e-5, &af, y);
    for (int planar = 1; planar >= 0; planar--) {
        bc_rod_def d = hang_def(200, planar);
        d.weight_per_length = Gamma;
        d.self_contact = 1;
        d.tube_radius = a;
        bc_rod *r = make(&d);
        if (!r)
            return;
        double vals[161];
        for (int i = 0; i < 161; i++)
            vals[i] = 0.25 * i;
        static bc_rod_point pts[4096];
        int count = 0;
        bc_rod_stats st;
        /* quasi-static loading (the full trace of the coiled branch, with its contact folds,
         * is the bifurcation diagram, not the experiment) */
        int s = bc_rod_sweep(r, vals, 161, 4096, pts, &count, &st);
        if (s)
            T_FAIL("Gamma = 1000, %s: sweep: %d %s", planar ? "planar" : "3D", s, bc_last_error());
        double first = NAN, lmin = 1, zmax = 0;
        for (int i = 0; i < count; i++) {
            check_point(&pts[i], "long muscle");
            if (pts[i].fold && isnan(first))
                first = pts[i].kappa_n;
            if (-pts[i].tip[1] < lmin)
                lmin = -pts[i].tip[1];
            zmax = fmax(zmax, fabs(pts[i].tip[2]));
        }
        fprintf(stderr,
                "  Gamma = 1000, %s: %d points, %d folds (first at %.4f, shooting without "
                "contact %.4f), l/L down to %.3f, out of plane up to %.3f L, %.0f ms\n",
                planar ? "planar" : "3D", count, st.folds, first, Kf, lmin, zmax, 1e3 * st.time_s);
        /* in the plane the extended branch folds near the shooting fold (23.19); in 3D the
         * planar branch turns unstable out of its plane first and the rod coils as a helix
         * without a fold */
        if (planar) {
            CHECK(st.folds >= 1);
            CHECK_REL(first, Kf, 5e-3);
        } else {
            CHECK(zmax > 1e-2);
        }
        CHECK(lmin > 0.05);
        int n = d.segments;
        double xyz[3 * 201], worst = 1e30;
        CHECK_OK(bc_rod_centerline(r, xyz, n + 1));
        for (int i = 0; i <= n; i++)
            for (int k = i + 1; k <= n; k++)
                if ((k - i) * (1.0 / n) > PI * a) {
                    double dd = dist3(xyz + 3 * i, xyz + 3 * k) / (2 * a);
                    if (dd < worst)
                        worst = dd;
                }
        fprintf(stderr, "  closest distant pair at kappa_n L = 40: %.4f (2 a)\n", worst);
        CHECK(worst >= 1 - 1e-2);
        bc_rod_destroy(r);
    }
}

/* A 10^5-segment cantilever under its own weight: the tip as at N = 400. */
static void test_huge(void)
{
    bc_rod_def d = nd_def(100000, 0);
    d.weight_per_length = 10;
    bc_rod_point p, p4;
    bc_rod_stats st;
    bc_rod *r = make(&d);
    if (!r)
        return;
    CHECK_OK(bc_rod_solve(r, 0.0, &p, &st));
    bc_rod_info info;
    CHECK_OK(bc_rod_get_info(r, &info));
    fprintf(stderr, "  N = 1e5: %d iterations, %.3f s, %zu + %zu bytes\n", st.iterations, st.time_s,
            info.bytes, info.factor_bytes);
    /* converged to the residual's round-off floor, which grows with N (rod.c): the balance
     * and the tip are the checks */
    CHECK(p.converged);
    CHECK(p.force_balance < 1e-6);
    CHECK(p.residual < 1e-3);
    bc_rod_destroy(r);
    d.segments = 400;
    if (solve_def(&d, &p4))
        return;
    CHECK_ABS(p.tip[0], p4.tip[0], 1e-4);
    CHECK_ABS(p.tip[1], p4.tip[1], 1e-4);
}

int main(void)
{
    if (!getenv("BC_SLOW_TESTS")) {
        fprintf(stderr, "test_rod_slow: skipped (set BC_SLOW_TESTS=1 to run)\n");
        return test_summary();
    }
    gsl_set_error_handler_off();
    RUN(test_fold_convergence);
    RUN(test_long_muscle);
    RUN(test_huge);
    return test_summary();
}
