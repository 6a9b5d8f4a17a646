/* The mold's centerline and the natural shape it gives the rod (include/bubblecast/mold.h):
 *   - the exact shapes of issue 5 with no gravity: a rod cast in a horizontal circular arc
 *     of curvature k_m and inflated to k_n becomes a circle of curvature sqrt(k_m^2 + k_n^2)
 *     in a plane tilted by atan(k_n / k_m); a rod cast in a helical mold (axis vertical)
 *     stays a helix, of curvature sqrt(kappa^2 + k_n^2) and torsion tau;
 *   - the natural strains of the closed forms (arc, helix, spiral) against their curvature
 *     and torsion, the spiral's at second order in h;
 *   - a spline through points of a circle against the circle, at fourth order in the
 *     spacing; a polyline's corner as one concentrated turn;
 *   - the rod's natural shape against the mold's positions (second order for a spiral);
 *   - the membrane's side: a mold cast lying flat folds out of its plane, downwards;
 *   - bad input named. */
#include "bubblecast/mold.h"
#include "bubblecast/rod.h"
#include "test.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI BC_PI_TEST

static double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross3(const double *a, const double *b, double *c)
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static bc_mold *make_mold(const bc_mold_def *d)
{
    bc_mold *m = NULL;
    int s = bc_mold_create(d, &m);
    if (s)
        T_FAIL("bc_mold_create: %d %s", s, bc_last_error());
    return m;
}

/* Solve the rod of the mold at kappa_n (no gravity, clamped at the mold's start, free end),
 * its centerline into xyz (3 (n + 1)); the spatial Darboux vector at the start into Om. */
static int solve_mold_rod(const bc_mold *m, int n, double kn, double *xyz, double Om[3],
                          double *iprof)
{
    bc_rod_def d = bc_rod_def_default();
    d.segments = n;
    d.bending_stiffness = 1e-4;
    d.weight_per_length = 0;
    if (bc_mold_rod(m, &d, iprof)) {
        T_FAIL("bc_mold_rod: %s", bc_last_error());
        return -1;
    }
    d.intrinsic_profile = iprof;
    d.kappa_n = 0;
    bc_rod *r = NULL;
    if (bc_rod_create(&d, &r)) {
        T_FAIL("bc_rod_create: %s", bc_last_error());
        return -1;
    }
    bc_rod_point p;
    int s = bc_rod_solve(r, kn, &p, NULL);
    if (s)
        T_FAIL("bc_rod_solve: %d %s", s, bc_last_error());
    CHECK_OK(bc_rod_centerline(r, xyz, n + 1));
    /* the material natural strain at the start, in space: d1 u1 + d2 u2 + d3 u3 */
    double d2[3];
    cross3(d.tangent, d.normal, d2);
    double u[3] = {iprof[0], iprof[1] + kn, iprof[2]};
    for (int i = 0; i < 3; i++)
        Om[i] = d.normal[i] * u[0] + d2[i] * u[1] + d.tangent[i] * u[2];
    bc_rod_destroy(r);
    return s;
}

/* A horizontal arc (up +z) inflated out of its plane: a circle of curvature
 * sqrt(km^2 + kn^2) tilted by atan(kn / km), every node on it. */
static void test_arc_tilted_circle(void)
{
    const double km = 10, kn = 6, L = 0.4;
    bc_mold_piece pc = {0};
    pc.kind = BC_MOLD_ARC;
    pc.radius = 1 / km;
    pc.angle = km * L;
    bc_mold_def md = bc_mold_def_default();
    md.pieces = &pc;
    md.npieces = 1;
    bc_mold *m = make_mold(&md);
    if (!m)
        return;
    CHECK_REL(bc_mold_length(m), L, 1e-14);
    int n = 64;
    double xyz[3 * 65], Om[3], ip[3 * 65];
    if (solve_mold_rod(m, n, kn, xyz, Om, ip))
        goto out;
    /* the arc's strain in the membrane frame: bending about d1 (d1 = -z: down) */
    double worst_ip = 0;
    for (int j = 0; j <= n; j++)
        worst_ip = fmax(worst_ip, fabs(ip[3 * j] + km) + fabs(ip[3 * j + 1]) + fabs(ip[3 * j + 2]));
    fprintf(stderr, "  arc: natural strain (-k_m, 0, 0) to %.2e /m\n", worst_ip);
    CHECK(worst_ip < 1e-11 * km);
    double K = sqrt(dot3(Om, Om)), om[3] = {Om[0] / K, Om[1] / K, Om[2] / K};
    double t0[3] = {1, 0, 0}, nv[3];
    cross3(om, t0, nv); /* the principal normal at the start */
    double c[3] = {nv[0] / K, nv[1] / K, nv[2] / K}, worst_r = 0, worst_p = 0;
    for (int j = 0; j <= n; j++) {
        double r[3] = {xyz[3 * j] - c[0], xyz[3 * j + 1] - c[1], xyz[3 * j + 2] - c[2]};
        worst_r = fmax(worst_r, fabs(sqrt(dot3(r, r)) - 1 / K));
        worst_p = fmax(worst_p, fabs(dot3(r, om)));
    }
    double tilt = acos(fabs(om[2]));
    fprintf(stderr,
            "  arc k_m = %g, k_n = %g: circle of curvature %.12g (sqrt(k_m^2 + k_n^2) = %.12g), "
            "tilt %.12f rad (atan(k_n/k_m) = %.12f), nodes off it by %.2e, off its plane by "
            "%.2e (L = %g)\n",
            km, kn, K, sqrt(km * km + kn * kn), tilt, atan(kn / km), worst_r, worst_p, L);
    CHECK_REL(K, sqrt(km * km + kn * kn), 1e-12);
    CHECK_ABS(tilt, atan(kn / km), 1e-12);
    /* for docs/models/mold.md: the nodes and the predicted circle (its whole turn) */
    FILE *csv = test_validation_csv("mold_arc.csv", "kind,x,y,z");
    if (csv) {
        double e1[3] = {-c[0] * K, -c[1] * K, -c[2] * K}, e2[3];
        cross3(om, e1, e2);
        for (int q = 0; q <= 200; q++) {
            double ph = 2 * PI * q / 200, cs = cos(ph) / K, sn = sin(ph) / K;
            fprintf(csv, "circle,%.10g,%.10g,%.10g\n", c[0] + cs * e1[0] + sn * e2[0],
                    c[1] + cs * e1[1] + sn * e2[1], c[2] + cs * e1[2] + sn * e2[2]);
        }
        for (int q = 0; q <= 200; q++) {
            double sm = L * q / 200, th = km * sm;
            fprintf(csv, "mold,%.10g,%.10g,0\n", sin(th) / km, (1 - cos(th)) / km);
        }
        for (int j = 0; j <= n; j += 2)
            fprintf(csv, "rod,%.10g,%.10g,%.10g\n", xyz[3 * j], xyz[3 * j + 1], xyz[3 * j + 2]);
        fclose(csv);
    }
    CHECK(worst_r < 1e-10 * L && worst_p < 1e-10 * L);
    /* it folds out of the horizontal plane downwards, away from the membrane on top */
    double zmin = 0;
    for (int j = 0; j <= n; j++)
        zmin = fmin(zmin, xyz[3 * j + 2]);
    CHECK(zmin < -0.01 * L);
    for (int j = 0; j <= n; j++)
        CHECK(xyz[3 * j + 2] <= 1e-12);
out:
    bc_mold_destroy(m);
}

/* A helical mold with its axis vertical: the natural strain (-kappa, 0, tau) everywhere,
 * and inflated, a helix of curvature sqrt(kappa^2 + kn^2) and torsion tau. */
static void test_helix_stays_helix(void)
{
    const double rho = 0.02, pitch = 0.03, c = pitch / (2 * PI), dd = rho * rho + c * c;
    const double kap = rho / dd, tau = c / dd, kn = 30, L = 0.5;
    double sa = c / sqrt(dd), ca = rho / sqrt(dd);
    bc_mold_piece pc = {0};
    pc.kind = BC_MOLD_HELIX;
    pc.radius = rho;
    pc.pitch = pitch;
    pc.length = L;
    bc_mold_def md = bc_mold_def_default();
    md.tangent[0] = ca, md.tangent[1] = 0, md.tangent[2] = sa; /* the helix angle */
    md.normal[0] = 0, md.normal[1] = 1, md.normal[2] = 0;      /* towards the axis */
    md.pieces = &pc;
    md.npieces = 1;
    bc_mold *m = make_mold(&md);
    if (!m)
        return;
    int n = 200;
    double *xyz = malloc(sizeof(double) * 3 * (n + 1)), *ip = malloc(sizeof(double) * 3 * (n + 1));
    double Om[3];
    /* the mold's own shape: its axis vertical, radius rho, rise pitch per turn */
    double x[3], F[9], worst = 0;
    for (int j = 0; j <= 40; j++) {
        double s = L * j / 40;
        CHECK_OK(bc_mold_frame(m, s, x, F));
        /* the axis: through (0, rho, 0) along z */
        double rr = hypot(x[0], x[1] - rho);
        worst = fmax(worst, fabs(rr - rho) + fabs(x[2] - s * sa));
    }
    fprintf(stderr, "  helix mold: off the cylinder of radius %g by %.2e m\n", rho, worst);
    CHECK(worst < 1e-14);
    if (solve_mold_rod(m, n, kn, xyz, Om, ip))
        goto out;
    double worst_ip = 0;
    for (int j = 0; j <= n; j++)
        worst_ip =
            fmax(worst_ip, fabs(ip[3 * j] + kap) + fabs(ip[3 * j + 1]) + fabs(ip[3 * j + 2] - tau));
    fprintf(stderr, "  helix: natural strain (-kappa, 0, tau) = (%.6g, 0, %.6g) to %.2e /m\n", -kap,
            tau, worst_ip);
    CHECK(worst_ip < 1e-10 * kap);
    /* the inflated helix: axis along Om, radius K / (K^2 + T^2), rise T / |Om| per length */
    double K = sqrt(kap * kap + kn * kn), T = tau, W = sqrt(K * K + T * T);
    double om[3] = {Om[0] / W, Om[1] / W, Om[2] / W}, t0[3], nv[3];
    memcpy(t0, md.tangent, sizeof t0);
    cross3(om, t0, nv);
    double nl = sqrt(dot3(nv, nv)), rh = K / (W * W), A[3];
    for (int i = 0; i < 3; i++)
        A[i] = md.origin[i] + rh * nv[i] / nl;
    double worst_r = 0, worst_z = 0;
    for (int j = 0; j <= n; j++) {
        double r[3] = {xyz[3 * j] - A[0], xyz[3 * j + 1] - A[1], xyz[3 * j + 2] - A[2]};
        double z = dot3(r, om), rad2 = dot3(r, r) - z * z;
        worst_r = fmax(worst_r, fabs(sqrt(rad2 > 0 ? rad2 : 0) - rh));
        worst_z = fmax(worst_z, fabs(z - (L * j / n) * T / W));
    }
    fprintf(stderr,
            "  helix inflated to k_n = %g: curvature %.6g, torsion %.6g; nodes off the helix by "
            "%.2e radially, %.2e along its axis\n",
            kn, K, T, worst_r, worst_z);
    CHECK(worst_r < 1e-10 && worst_z < 1e-10);
out:
    free(xyz);
    free(ip);
    bc_mold_destroy(m);
}

/* The spiral: its natural strain against 1/sqrt(r0^2 + 2 g s) at the nodes, and the rod's
 * natural shape against the mold's positions, both at second order in h. */
static void test_spiral(void)
{
    bc_mold_piece pc = {0};
    pc.kind = BC_MOLD_SPIRAL;
    pc.radius = 0.02;
    pc.growth = 0.002;
    pc.angle = 4 * PI;
    bc_mold_def md = bc_mold_def_default();
    md.pieces = &pc;
    md.npieces = 1;
    bc_mold *m = make_mold(&md);
    if (!m)
        return;
    double L = bc_mold_length(m);
    CHECK_REL(L, 0.02 * 4 * PI + 0.5 * 0.002 * 16 * PI * PI, 1e-14);
    double hs[4], ek[4], ex[4];
    FILE *csv = test_validation_csv("mold_spiral.csv", "segments,h_over_L,curvature_err,shape_err");
    for (int q = 0; q < 4; q++) {
        int n = 50 << q;
        bc_rod_def d = bc_rod_def_default();
        d.segments = n;
        double *ip = malloc(sizeof(double) * 3 * (n + 1)),
               *xyz = malloc(sizeof(double) * 3 * (n + 1));
        CHECK_OK(bc_mold_rod(m, &d, ip));
        double h = L / n, e = 0;
        for (int j = 1; j < n; j++) {
            double s = j * h, k = 1 / sqrt(0.02 * 0.02 + 2 * 0.002 * s);
            e = fmax(e, fabs(-ip[3 * j] - k) / k);
        }
        d.intrinsic_profile = ip;
        d.weight_per_length = 0;
        bc_rod *r = NULL;
        CHECK_OK(bc_rod_create(&d, &r));
        CHECK_OK(bc_rod_centerline(r, xyz, n + 1));
        double e2 = 0, x[3], F[9];
        for (int j = 0; j <= n; j++) {
            CHECK_OK(bc_mold_frame(m, j * h, x, F));
            double dx[3] = {xyz[3 * j] - x[0], xyz[3 * j + 1] - x[1], xyz[3 * j + 2] - x[2]};
            e2 = fmax(e2, sqrt(dot3(dx, dx)) / L);
        }
        bc_rod_destroy(r);
        hs[q] = h;
        ek[q] = e;
        ex[q] = e2;
        if (csv)
            fprintf(csv, "%d,%.10g,%.6e,%.6e\n", n, h / L, e, e2);
        fprintf(stderr,
                "  spiral N = %4d: curvature rel err %.3e, rod's natural shape off the mold by "
                "%.3e L\n",
                n, e, e2);
        free(ip);
        free(xyz);
    }
    if (csv)
        fclose(csv);
    CHECK_ORDER(hs, ek, 4, 2.0, 0.1);
    CHECK_ORDER(hs, ex, 4, 2.0, 0.15);
    CHECK(ex[3] < 1e-4);
    bc_mold_destroy(m);
}

/* A spline through points of a circle of radius R: its length converges to the circle's
 * at third order in the spacing (a natural spline's ends, straight where the circle is not,
 * cost it the fourth), its positions at second; a polyline's corner turns the rod by its
 * angle, concentrated at one node. */
static void test_points(void)
{
    const double R = 0.05, arc = PI / 2;
    double hs[3], el[3], ep[3];
    for (int q = 0; q < 3; q++) {
        int np = 5 << q;
        double *P = malloc(sizeof(double) * 3 * np);
        for (int j = 0; j < np; j++) {
            double th = arc * j / (np - 1);
            /* in (t, n, b): along t, towards n */
            P[3 * j] = R * sin(th);
            P[3 * j + 1] = R * (1 - cos(th));
            P[3 * j + 2] = 0;
        }
        bc_mold_piece pc = {0};
        pc.kind = BC_MOLD_POINTS;
        pc.points = P;
        pc.npoints = np;
        pc.smooth = 1;
        bc_mold_def md = bc_mold_def_default();
        md.pieces = &pc;
        md.npieces = 1;
        bc_mold *m = make_mold(&md);
        if (!m) {
            free(P);
            return;
        }
        double L = bc_mold_length(m), worst = 0, x[3], F[9];
        for (int j = 0; j <= 50; j++) {
            double s = L * j / 50;
            CHECK_OK(bc_mold_frame(m, s, x, F));
            /* the circle's centre (0, R, 0) */
            worst = fmax(worst, fabs(hypot(x[0], x[1] - R) - R));
        }
        hs[q] = arc / (np - 1);
        el[q] = fabs(L - R * arc) / (R * arc);
        ep[q] = worst / R;
        fprintf(stderr,
                "  spline through %3d points of a circle: length rel err %.3e, off the circle by "
                "%.3e R\n",
                np, el[q], worst / R);
        bc_mold_destroy(m);
        free(P);
    }
    CHECK_ORDER(hs, el, 3, 3.0, 0.3);
    CHECK_ORDER(hs, ep, 3, 2.0, 0.4);
    CHECK(el[2] < 2e-5);
    /* a polyline with a right-angle corner in the horizontal plane */
    double P[9] = {0, 0, 0, 0.1, 0, 0, 0.1, 0.1, 0};
    bc_mold_piece pc = {0};
    pc.kind = BC_MOLD_POINTS;
    pc.points = P;
    pc.npoints = 3;
    pc.smooth = 0;
    bc_mold_def md = bc_mold_def_default();
    md.pieces = &pc;
    md.npieces = 1;
    bc_mold *m = make_mold(&md);
    if (!m)
        return;
    CHECK_REL(bc_mold_length(m), 0.2, 1e-14);
    bc_rod_def d = bc_rod_def_default();
    d.segments = 21; /* the corner at s = 0.1 inside the 11th segment: between two midpoints */
    double ip[3 * 22], turn = 0;
    CHECK_OK(bc_mold_rod(m, &d, ip));
    int nonzero = 0;
    for (int j = 0; j <= 21; j++) {
        double h = 0.2 / 21, l = (j == 0 || j == 21) ? 0.5 * h : h;
        double a = sqrt(dot3(ip + 3 * j, ip + 3 * j)) * l;
        turn += a;
        nonzero += a > 1e-12;
    }
    fprintf(stderr, "  polyline corner: turned %.15f rad at %d node(s)\n", turn, nonzero);
    CHECK_REL(turn, PI / 2, 1e-12);
    CHECK(nonzero == 1);
    bc_mold_destroy(m);
}

/* Pieces continue one from the other: an arc, a line and a rolled arc, continuous in
 * position and tangent, the roll turning the second arc about the tangent. */
static void test_chain(void)
{
    bc_mold_piece pc[3] = {{0}, {0}, {0}};
    pc[0].kind = BC_MOLD_ARC, pc[0].radius = 0.1, pc[0].angle = PI / 2;
    pc[1].kind = BC_MOLD_LINE, pc[1].length = 0.05;
    pc[2].kind = BC_MOLD_ARC, pc[2].radius = 0.05, pc[2].angle = PI / 4, pc[2].roll = PI / 2;
    bc_mold_def md = bc_mold_def_default();
    md.pieces = pc;
    md.npieces = 3;
    bc_mold *m = make_mold(&md);
    if (!m)
        return;
    double L = bc_mold_length(m), x[3], F[9], xa[3], Fa[9];
    CHECK_REL(L, 0.1 * PI / 2 + 0.05 + 0.05 * PI / 4, 1e-14);
    /* after the first arc (turning towards +y in the plane): at (0.1, 0.1, 0) along +y */
    double s1 = 0.1 * PI / 2;
    CHECK_OK(bc_mold_frame(m, s1, x, F));
    CHECK_ABS(x[0], 0.1, 1e-15);
    CHECK_ABS(x[1], 0.1, 1e-15);
    CHECK_ABS(F[5], 1, 1e-15); /* d3 = +y */
    CHECK_OK(bc_mold_frame(m, s1 * (1 - 1e-12), xa, Fa));
    CHECK(fabs(xa[1] - x[1]) < 1e-12 && fabs(Fa[5] - F[5]) < 1e-12);
    CHECK_OK(bc_mold_frame(m, L, x, F));
    /* carried frame at the line's end: t = +y, n = -x (the arc's normal), b = t x n = +z;
     * rolled by pi/2 it turns towards +z, by pi/4 over radius 0.05 from (0.1, 0.15, 0) */
    CHECK_ABS(x[0], 0.1, 1e-14);
    CHECK_ABS(x[1], 0.15 + 0.05 * sin(PI / 4), 1e-14);
    CHECK_ABS(x[2], 0.05 * (1 - cos(PI / 4)), 1e-14);
    CHECK_ABS(F[8], sin(PI / 4), 1e-14); /* d3 at 45 degrees upwards */
    bc_mold_destroy(m);
}

/* The circumradius of three points and the direction of the curvature there (towards
 * the centre, unnormalised: the second difference). */
static double circumradius(const double *a, const double *b, const double *c, double kdir[3])
{
    double ab[3], bc[3], ca[3], x[3];
    for (int i = 0; i < 3; i++) {
        ab[i] = b[i] - a[i], bc[i] = c[i] - b[i], ca[i] = a[i] - c[i];
        kdir[i] = c[i] - 2 * b[i] + a[i];
    }
    cross3(ab, bc, x);
    return sqrt(dot3(ab, ab) * dot3(bc, bc) * dot3(ca, ca)) / (2 * sqrt(dot3(x, x)));
}

/* Fig. 1g: a straight mold turned by pi about its axis at the gel point halfway: the
 * membrane of the second half on the other side. The natural strain is a twist of pi over
 * the transition and nothing else; inflated, both halves bend with the same curvature k_n,
 * the first downwards, the second the other way. */
static void test_turn(void)
{
    const double L = 0.2, kn = 12, over = L / 20;
    bc_mold_piece pc = {0};
    pc.kind = BC_MOLD_LINE;
    pc.length = L;
    bc_mold_turn tu = {L / 2, PI, over};
    bc_mold_def md = bc_mold_def_default();
    md.pieces = &pc;
    md.npieces = 1;
    md.turns = &tu;
    md.nturns = 1;
    bc_mold *m = make_mold(&md);
    if (!m)
        return;
    int n = 200;
    double *xyz = malloc(sizeof(double) * 3 * (n + 1)), *ip = malloc(sizeof(double) * 3 * (n + 1));
    double Om[3], twist = 0, bend = 0, h = L / n;
    if (solve_mold_rod(m, n, kn, xyz, Om, ip))
        goto out;
    for (int j = 0; j <= n; j++) {
        double l = (j == 0 || j == n) ? 0.5 * h : h;
        twist += ip[3 * j + 2] * l;
        bend = fmax(bend, fabs(ip[3 * j]) + fabs(ip[3 * j + 1]));
    }
    fprintf(stderr, "  turn of pi: natural twist %.15f rad in all, bending %.2e /m\n", twist, bend);
    CHECK_REL(twist, PI, 1e-12);
    CHECK(bend < 1e-12);
    double k1[3], k2[3], worst = 0, kd[3];
    int j1 = n / 4, j2 = 3 * n / 4;
    circumradius(xyz + 3 * (j1 - 1), xyz + 3 * j1, xyz + 3 * (j1 + 1), k1);
    circumradius(xyz + 3 * (j2 - 1), xyz + 3 * j2, xyz + 3 * (j2 + 1), k2);
    for (int j = 1; j < n; j++) {
        double s = j * h;
        if (fabs(s - L / 2) < over)
            continue;
        double rr = circumradius(xyz + 3 * (j - 1), xyz + 3 * j, xyz + 3 * (j + 1), kd);
        worst = fmax(worst, fabs(rr * kn - 1));
    }
    double c12 = dot3(k1, k2) / sqrt(dot3(k1, k1) * dot3(k2, k2));
    fprintf(stderr,
            "  turn of pi, k_n = %g: both halves of curvature k_n to %.2e, the first bending "
            "down (%.3f), the second against it (cosine %.3f)\n",
            kn, worst, k1[2] / sqrt(dot3(k1, k1)), c12);
    CHECK(worst < 1e-9); /* nodes on the natural arcs: the circumradius exact */
    FILE *csv = test_validation_csv("mold_turn.csv", "x,y,z");
    if (csv) {
        for (int j = 0; j <= n; j++)
            fprintf(csv, "%.10g,%.10g,%.10g\n", xyz[3 * j], xyz[3 * j + 1], xyz[3 * j + 2]);
        fclose(csv);
    }
    CHECK(k1[2] < 0);
    CHECK(c12 < -0.5);
out:
    free(xyz);
    free(ip);
    bc_mold_destroy(m);
}

/* A polyline that ends turned right back, then a line: the line goes on the way the
 * polyline ended (the carried frame turned by half a turn), not back over it. */
static void test_reversal(void)
{
    double P[12] = {0, 0, 0, 0.1, 0, 0, 0.1, 0.1, 0, 0, 0.1, 0};
    bc_mold_piece pc[2] = {{0}, {0}};
    pc[0].kind = BC_MOLD_POINTS, pc[0].points = P, pc[0].npoints = 4, pc[0].smooth = 0;
    pc[1].kind = BC_MOLD_LINE, pc[1].length = 0.05;
    bc_mold_def md = bc_mold_def_default();
    md.pieces = pc;
    md.npieces = 2;
    bc_mold *m = make_mold(&md);
    if (!m)
        return;
    double x[3], F[9], xa[3], Fa[9];
    CHECK_OK(bc_mold_frame(m, 0.3 - 1e-9, xa, Fa));
    CHECK_OK(bc_mold_frame(m, 0.35, x, F));
    fprintf(stderr, "  reversed polyline: its last tangent (%g, %g, %g), the line's (%g, %g, %g)\n",
            Fa[2], Fa[5], Fa[8], F[2], F[5], F[8]);
    CHECK_ABS(Fa[2], -1, 1e-12);
    CHECK_ABS(F[2], -1, 1e-12);
    CHECK_ABS(x[0], -0.05, 1e-12);
    bc_mold_destroy(m);
}

static void test_bad_input(void)
{
    bc_mold *m = NULL;
    bc_mold_piece pc = {0};
    bc_mold_def md = bc_mold_def_default();
    md.pieces = &pc;
    md.npieces = 1;
    pc.kind = BC_MOLD_ARC, pc.radius = -1, pc.angle = 1;
    CHECK_STATUS(bc_mold_create(&md, &m), BC_ERR_INVALID);
    CHECK_MESSAGE("mold piece 0: radius");
    pc.kind = 9;
    CHECK_STATUS(bc_mold_create(&md, &m), BC_ERR_INVALID);
    CHECK_MESSAGE("kind = 9");
    pc.kind = BC_MOLD_LINE, pc.length = 0.1;
    md.npieces = 0;
    CHECK_STATUS(bc_mold_create(&md, &m), BC_ERR_INVALID);
    CHECK_MESSAGE("npieces = 0");
    md.npieces = 1;
    bc_mold_turn tu = {0.09, 1, 0.05};
    md.turns = &tu, md.nturns = 1;
    CHECK_STATUS(bc_mold_create(&md, &m), BC_ERR_INVALID);
    CHECK_MESSAGE("mold turn 0: at = 0.09 m, over = 0.05 m: the transition must lie inside");
    tu.over = 0;
    CHECK_STATUS(bc_mold_create(&md, &m), BC_ERR_INVALID);
    CHECK_MESSAGE("mold turn 0: over");
    md.turns = NULL, md.nturns = 0;
    md.normal[0] = 1, md.normal[1] = 0;
    CHECK_STATUS(bc_mold_create(&md, &m), BC_ERR_INVALID);
    CHECK_MESSAGE("parallel to the tangent");
    md = bc_mold_def_default();
    md.pieces = &pc;
    md.npieces = 1;
    double P[6] = {0, 0, 0, 0, 0, 0};
    pc.kind = BC_MOLD_POINTS, pc.points = P, pc.npoints = 2, pc.smooth = 0;
    CHECK_STATUS(bc_mold_create(&md, &m), BC_ERR_INVALID);
    CHECK_MESSAGE("coincide");
    pc.smooth = 1;
    CHECK_STATUS(bc_mold_create(&md, &m), BC_ERR_INVALID);
    CHECK_MESSAGE("npoints = 2");
    /* a vertical mold: the membrane has no side */
    pc.kind = BC_MOLD_LINE, pc.length = 0.1;
    md.tangent[0] = 0, md.tangent[2] = 1;
    CHECK_OK(bc_mold_create(&md, &m));
    bc_rod_def d = bc_rod_def_default();
    d.segments = 10;
    double ip[33];
    CHECK_STATUS(bc_mold_rod(m, &d, ip), BC_ERR_INVALID);
    CHECK_MESSAGE("vertical");
    bc_mold_destroy(m);
}

/* Points that double back on themselves, stall or repeat are refused, naming the point,
 * before any spline is fitted through them: a cubic spline through collinear points that
 * reverse has a zero tangent at the turn (GSL was then handed a NaN parameter). */
static void test_doubling_back(void)
{
    bc_mold *m = NULL;
    /* (70, 40, 8, 99) mm along t after the start: back at 70 mm, forward again at 8 mm */
    double P[15] = {0, 0, 0, 0.070, 0, 0, 0.040, 0, 0, 0.008, 0, 0, 0.099, 0, 0};
    bc_mold_piece pc = {0};
    pc.kind = BC_MOLD_POINTS, pc.points = P, pc.npoints = 5, pc.smooth = 1;
    bc_mold_def md = bc_mold_def_default();
    md.pieces = &pc;
    md.npieces = 1;
    CHECK_STATUS(bc_mold_create(&md, &m), BC_ERR_INVALID);
    CHECK_MESSAGE("mold piece 0: points[1] = (0.07, 0, 0) m: the spline doubles back on itself "
                  "here: it turns by 180 deg");
    CHECK(m == NULL);
    pc.smooth = 0;
    CHECK_STATUS(bc_mold_create(&md, &m), BC_ERR_INVALID);
    CHECK_MESSAGE("points[1] = (0.07, 0, 0) m: the polyline doubles back");
    /* a corner of 135 deg in the plane: refused; of 90 deg (test_points): accepted */
    double Q[9] = {0, 0, 0, 0.05, 0, 0, 0.05 - 0.03 * cos(PI / 4), 0.03 * sin(PI / 4), 0};
    pc.points = Q, pc.npoints = 3, pc.smooth = 1;
    CHECK_STATUS(bc_mold_create(&md, &m), BC_ERR_INVALID);
    CHECK_MESSAGE("points[1] = (0.05, 0, 0) m: the spline doubles back on itself here: it turns "
                  "by 135 deg");
    /* a repeated point, 1e-12 m from the one before it on a 0.1 m spline */
    double R[12] = {0, 0, 0, 0.05, 0.01, 0, 0.05 + 1e-12, 0.01, 0, 0.1, 0, 0};
    pc.points = R, pc.npoints = 4;
    CHECK_STATUS(bc_mold_create(&md, &m), BC_ERR_INVALID);
    CHECK_MESSAGE("points[2] = (0.05, 0.01, 0) m: 1e-12 m from the point before it: successive "
                  "points of a spline must be at least 1e-06 of its chord length");
    /* the same points spaced out: a smooth S, accepted */
    R[6] = 0.07;
    CHECK_OK(bc_mold_create(&md, &m));
    bc_mold_destroy(m);
}

/* The library turns GSL's aborting error handler off when it is loaded, before any of its
 * calls: GSL's default handler is NULL until someone sets one. */
static void test_gsl_handler_off(void)
{
    gsl_error_handler_t *h = gsl_set_error_handler(NULL);
    CHECK(h != NULL);
    gsl_set_error_handler(h);
}

int main(void)
{
    RUN(test_gsl_handler_off);
    RUN(test_arc_tilted_circle);
    RUN(test_helix_stays_helix);
    RUN(test_spiral);
    RUN(test_points);
    RUN(test_chain);
    RUN(test_turn);
    RUN(test_reversal);
    RUN(test_bad_input);
    RUN(test_doubling_back);
    return test_summary();
}
