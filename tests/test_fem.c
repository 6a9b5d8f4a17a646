/* Cross-section finite elements: validation against closed-form finite and linear
 * elasticity, the patch test, the consistency of the tangent and of the energy, mesh
 * convergence with its observed order, the membrane limit point, and the paper's collapse.
 *
 * References computed here: Rivlin's finite inflation of a closed neo-Hookean thick tube
 * (GSL quadrature and root finding), Lame's incompressible thick cylinder, Saint-Venant
 * pure bending (M = 3 G I kappa), the thin closed tube's limit point, and the exact linear
 * result that a pressurised incompressible tube does not bend to first order in P
 * (src/inflate/fem.c). Slower, finer studies: tests/test_fem_slow.c (BC_SLOW_TESTS). */
#include "bubblecast/cast.h"
#include "bubblecast/fem.h"
#include "bubblecast/section.h"
#include "inflate/fem_internal.h"
#include "test.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_min.h>
#include <gsl/gsl_roots.h>

#define R_TUBE  1.6e-3
#define G_VPS16 1.72e5

static bc_profile g_prof, g_prof2;
static bc_cast_result g_cast;

/* ---- Rivlin: closed neo-Hookean thick tube, lengths scaled by the outer radius -------
 * Reference radii A < R_ref < 1, deformed a < r < b, uniform axial stretch lz:
 *   r^2 = a^2 + (R_ref^2 - A^2) / lz,  lambda = r / R_ref (hoop),  1/(lambda lz) (radial).
 * Radial equilibrium d sigma_rr / dr = (sigma_tt - sigma_rr) / r, sigma_rr(a) = -P,
 * sigma_rr(b) = 0:
 *   P / G = int_a^b (lambda^2 - lambda^-2 lz^-2) dr / r.
 * Axial force N = int sigma_zz 2 pi r dr with sigma_zz = sigma_rr + G (lz^2 -
 * lambda^-2 lz^-2); integrating sigma_rr by parts with the equilibrium equation,
 * N = P pi a^2 - pi G int (lambda^2 - lambda^-2 lz^-2) r dr + 2 pi G int (lz^2 -
 * lambda^-2 lz^-2) r dr, and the caps' N = P pi a^2 leave
 *   int_a^b (2 lz^2 - lambda^2 - lambda^-2 lz^-2) r dr = 0. */
typedef struct rivlin {
    double A;  /* inner reference radius / outer radius */
    double la; /* inner hoop stretch a / A */
    double lz;
    int axial;
    gsl_integration_workspace *ws;
} rivlin;

static double rivlin_integrand(double r, void *v)
{
    rivlin *q = v;
    double a = q->la * q->A, r2ref = q->A * q->A + q->lz * (r * r - a * a);
    double l2 = r * r / r2ref, inv = 1.0 / (l2 * q->lz * q->lz);
    return q->axial ? (2 * q->lz * q->lz - l2 - inv) * r : (l2 - inv) / r;
}

static double rivlin_integral(rivlin *q)
{
    double a = q->la * q->A, b = sqrt(a * a + (1 - q->A * q->A) / q->lz), v, e;
    gsl_function F = {rivlin_integrand, q};
    gsl_integration_qag(&F, a, b, 0, 1e-13, 1000, GSL_INTEG_GAUSS61, q->ws, &v, &e);
    return v;
}

static double rivlin_axial(double lz, void *v)
{
    rivlin *q = v;
    q->lz = lz;
    q->axial = 1;
    return rivlin_integral(q);
}

static double brent(double (*fn)(double, void *), void *p, double lo, double hi)
{
    gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    gsl_function F = {fn, p};
    double x = NAN;
    if (gsl_root_fsolver_set(s, &F, lo, hi) == GSL_SUCCESS)
        for (int i = 0; i < 200; i++) {
            gsl_root_fsolver_iterate(s);
            x = gsl_root_fsolver_root(s);
            if (gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s), 0,
                                       1e-15) == GSL_SUCCESS)
                break;
        }
    gsl_root_fsolver_free(s);
    return x;
}

/* P / G at inner stretch la (with the closed-end axial stretch, left in q->lz). */
static double rivlin_pressure(double la, void *v)
{
    rivlin *q = v;
    q->la = la;
    q->lz = brent(rivlin_axial, q, 0.2, 5.0);
    q->axial = 0;
    return rivlin_integral(q);
}

typedef struct rivlin_target {
    rivlin *q;
    double p;
} rivlin_target;

static double rivlin_residual(double la, void *v)
{
    rivlin_target *t = v;
    return rivlin_pressure(la, t->q) - t->p;
}

/* Inner stretch and axial stretch at P / G = p (loading branch, below the limit). */
static void rivlin_solve(rivlin *q, double p, double la_max, double *la, double *lz)
{
    rivlin_target t = {q, p};
    *la = brent(rivlin_residual, &t, 1.0, la_max);
    rivlin_pressure(*la, q);
    *lz = q->lz;
}

static double rivlin_minus_pressure(double la, void *v) { return -rivlin_pressure(la, v); }

/* The pressure maximum of the closed tube: P / G, inner stretch there into *la. */
static double rivlin_limit(rivlin *q, double *la)
{
    double best = 1.0, pbest = -1;
    for (double x = 1.02; x < 4.0; x += 0.02) {
        double p = rivlin_pressure(x, q);
        if (p > pbest)
            pbest = p, best = x;
    }
    gsl_min_fminimizer *m = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
    gsl_function F = {rivlin_minus_pressure, q};
    gsl_min_fminimizer_set(m, &F, best, best - 0.02, best + 0.02);
    for (int i = 0; i < 100; i++) {
        gsl_min_fminimizer_iterate(m);
        if (gsl_min_test_interval(gsl_min_fminimizer_x_lower(m), gsl_min_fminimizer_x_upper(m),
                                  1e-10, 0) == GSL_SUCCESS)
            break;
    }
    *la = gsl_min_fminimizer_x_minimum(m);
    gsl_min_fminimizer_free(m);
    return rivlin_pressure(*la, q);
}

/* ---- helpers on the FEM state -------------------------------------------------------- */

/* Mean distance of the nodes of layer k from the deformed centre of a concentric tube (the
 * midpoint of its top and bottom nodes on that layer), scaled by R. */
static double layer_radius(const bc_fem *f, int k)
{
    int top = k, bot = (f->ni - 1) * f->nk + k;
    double yc = 0.5 * (f->Y[top] + f->z[2 * top + 1] + f->Y[bot] + f->z[2 * bot + 1]);
    double s = 0;
    for (int i = 0; i < f->ni; i++) {
        int n = i * f->nk + k;
        double x = f->X[n] + f->z[2 * n], y = f->Y[n] + f->z[2 * n + 1] - yc;
        s += sqrt(x * x + y * y);
    }
    return s / f->ni;
}

static bc_fem *make(const bc_profile *p, int around, int through, double tol)
{
    bc_fem_def d = bc_fem_def_default();
    d.shear_modulus = G_VPS16;
    d.elements_around = around;
    d.elements_through = through;
    d.tolerance = tol;
    bc_fem *f = NULL;
    int s = bc_fem_create(&d, p, &f);
    if (s)
        T_FAIL("bc_fem_create: %s", bc_last_error());
    return f;
}

/* A VPS-16 actuator of R = 1.6 mm cast at Ca = 3 with the wait that drains the apex to
 * h_f; returns the cast's own h_f. */
static double cast_profile(double h_f, bc_profile *out)
{
    bc_cast_def d = bc_cast_def_default();
    bc_material_find("VPS-16", &d.material);
    d.radius = R_TUBE;
    d.drive = BC_DRIVE_CA;
    d.ca = 3.0;
    double hi = bc_cast_film_thickness(d.radius, d.ca, d.beta), w;
    CHECK_OK(bc_cast_wait_for_thickness(&d.material, d.radius, d.gravity, h_f, hi, &w));
    d.wait_time = w;
    CHECK_OK(bc_cast_run(&d, &g_cast));
    CHECK_OK(bc_cast_profile(&g_cast, 181, out));
    return g_cast.h_f;
}

/* Section properties of a profile from a fine polygon (independent of the mesh). */
static void profile_section(const bc_profile *p, bc_section *s)
{
    enum { M = 4000 };
    static double x[M], y[M];
    for (int i = 0; i < M; i++) {
        double psi = -BC_PI_TEST + 2 * BC_PI_TEST * i / M;
        double r = p->radius - bc_profile_thickness(p, psi);
        x[i] = r * sin(psi);
        y[i] = r * cos(psi);
    }
    CHECK_OK(bc_section_from_outline(p->radius, x, y, M, s));
}

/* ---- 1. The concentric annulus: no bending, Rivlin's inflation --------------------- */

/* The annulus's solution is symmetric about its deformed centre, which the gauge (bottom
 * node held) puts at a height c > 0: kappa = 0 there, but an unconverged iterate has
 * dPi/dkappa = c dPi/dlambda0 != 0, so kappa is zero to the Newton tolerance, and to
 * round-off with a tolerance at round-off. The mesh is exactly symmetric (fem_mesh.c). */
static void test_annulus_never_bends(void)
{
    CHECK_OK(bc_profile_uniform(R_TUBE, 3.85e-4, 181, &g_prof));
    bc_fem *f = make(&g_prof, 11, 2, 1e-13);
    bc_fem_point pts[8];
    int n = 0;
    CHECK_OK(bc_fem_sweep(f, 2.385e4, 8, pts, &n, NULL));
    CHECK(n == 8);
    for (int i = 0; i < n; i++) {
        CHECK(pts[i].converged);
        CHECK_ABS(pts[i].kappa * R_TUBE, 0.0, 1e-15);
    }
    CHECK(pts[n - 1].stretch_axial > 1.01);
    bc_fem_destroy(f);
}

static void test_annulus_rivlin(void)
{
    double H = 3.85e-4, A = 1 - H / R_TUBE;
    CHECK_OK(bc_profile_uniform(R_TUBE, H, 181, &g_prof));
    rivlin q = {A, 1, 1, 0, gsl_integration_workspace_alloc(1000)};
    double P = 1.87e4, la, lz;
    rivlin_solve(&q, P / G_VPS16, 1.5, &la, &lz);
    enum { L = 4 };
    double h[L], err_la[L], err_lz[L];
    for (int l = 0; l < L; l++) {
        int ns = l + 1;
        bc_fem *f = make(&g_prof, 4 * ns, ns, 1e-12);
        bc_fem_point pt;
        CHECK_OK(bc_fem_solve(f, P, &pt, NULL));
        double la_fem = layer_radius(f, f->nk - 1) / A;
        h[l] = 1.0 / ns;
        err_la[l] = fabs(la_fem - la);
        err_lz[l] = fabs(pt.stretch_axial - lz);
        CHECK_ABS(pt.kappa * R_TUBE, 0.0, 1e-11);
        if (l == L - 1) {
            /* the errors of the 16 x 4 mesh, from the fitted orders */
            CHECK_REL(la_fem, la, 4e-6);
            CHECK_REL(pt.stretch_axial, lz, 1e-8);
        }
        bc_fem_destroy(f);
    }
    fprintf(stderr,
            "  Rivlin at P = %g Pa: inner stretch %.9f, axial %.9f; FEM errors %.2e %.2e "
            "%.2e %.2e\n",
            P, la, lz, err_la[0], err_la[1], err_la[2], err_la[3]);
    /* Q2 isoparametric: nodal displacements converge at third order (the circle's
     * interpolation error, O(d^3)); the axial stretch, a global unknown fixed by integrals
     * of the stress, at fourth order. */
    CHECK_ORDER(h, err_la, L, 3.0, 0.5);
    CHECK_ORDER(h, err_lz, L, 4.0, 0.6);

    /* The curve, written for docs/. */
    FILE *csv = test_validation_csv("fem_annulus.csv",
                                    "pressure_Pa,inner_stretch_fem,inner_stretch_rivlin");
    bc_fem *f = make(&g_prof, 16, 4, 1e-11);
    for (int i = 1; i <= 12; i++) {
        double p = 2.1e4 * i / 12;
        bc_fem_point pt;
        CHECK_OK(bc_fem_solve(f, p, &pt, NULL));
        double la_fem = layer_radius(f, f->nk - 1) / A, la_r;
        rivlin_solve(&q, p / G_VPS16, 1.5, &la_r, &lz);
        CHECK_REL(la_fem, la_r, 5e-6);
        if (csv)
            fprintf(csv, "%.6g,%.12g,%.12g\n", p, la_fem, la_r);
    }
    if (csv)
        fclose(csv);
    bc_fem_destroy(f);
    gsl_integration_workspace_free(q.ws);
}

/* ---- 2. Small pressures: linear elasticity ------------------------------------------ */

/* Lame, incompressible, closed ends (nu = 1/2 makes the axial strain vanish):
 *   u_r = C / r, C = P a^2 b^2 / (2 G (b^2 - a^2)),
 *   sigma_rr = k (1 - b^2/r^2), sigma_tt = k (1 + b^2/r^2), sigma_zz = k, k = P a^2/(b^2 - a^2). */
static void test_lame_small_pressure(void)
{
    double H = 4.15e-4, b = R_TUBE, a = R_TUBE - H, P = 2.385;
    CHECK_OK(bc_profile_uniform(R_TUBE, H, 181, &g_prof));
    bc_fem *f = make(&g_prof, 16, 4, 3e-15);
    bc_fem_point pt;
    CHECK_OK(bc_fem_solve(f, P, &pt, NULL));
    double C = P * a * a * b * b / (2 * G_VPS16 * (b * b - a * a));
    double ua = layer_radius(f, f->nk - 1) * R_TUBE - a, ub = layer_radius(f, 0) * R_TUBE - b;
    /* the nonlinear terms are O(P / G) = 1.4e-5 relative, the mesh's smaller */
    CHECK_REL(ua, C / a, 1e-4);
    CHECK_REL(ub, C / b, 1e-4);
    /* No axial strain to first order: lambda0 - 1 = O(P^2). */
    CHECK_ABS(pt.stretch_axial - 1.0, 0.0, 1e-3 * P / G_VPS16);
    double k = P * a * a / (b * b - a * a), emax = 0;
    int top = 0, bot = (f->ni - 1) * f->nk;
    double yc = 0.5 * (f->z[2 * top + 1] + f->z[2 * bot + 1]); /* rigid shift, scaled */
    for (int e = 0; e < f->ne; e++)
        for (int g = 0; g < BC_FEM_GP; g++) {
            double F[4], lz, p, x = 0, y = 0;
            bc_fem__gauss_state(f, f->z, e, g, F, &lz, &p);
            for (int n = 0; n < 9; n++) {
                int node = f->conn[9 * e + n];
                x += f->nq[g][n] * (f->X[node] + f->z[2 * node]);
                y += f->nq[g][n] * (f->Y[node] + f->z[2 * node + 1]);
            }
            y -= yc;
            double r = sqrt(x * x + y * y), cx = x / r, cy = y / r;
            /* Cauchy stress G F F^T - p I */
            double bxx = F[0] * F[0] + F[1] * F[1], byy = F[2] * F[2] + F[3] * F[3];
            double bxy = F[0] * F[2] + F[1] * F[3];
            double srr = G_VPS16 * (cx * cx * bxx + 2 * cx * cy * bxy + cy * cy * byy) - p;
            double stt = G_VPS16 * (cy * cy * bxx - 2 * cx * cy * bxy + cx * cx * byy) - p;
            double szz = G_VPS16 * lz * lz - p;
            double rr = r * R_TUBE / b;
            emax = fmax(emax, fabs(srr - k * (1 - 1 / (rr * rr))) / P);
            emax = fmax(emax, fabs(stt - k * (1 + 1 / (rr * rr))) / P);
            emax = fmax(emax, fabs(szz - k) / P);
        }
    fprintf(stderr, "  Lame: u(a) %.6e m (exact %.6e), largest stress error %.2e P\n", ua, C / a,
            emax);
    /* The element pressure is linear and discontinuous: O(d^2) stress error at the Gauss
     * points, measured 1.2e-2, 3.7e-3, 1.0e-3 P on the 8x2, 16x4, 32x8 meshes. */
    CHECK(emax < 5e-3);
    bc_fem_destroy(f);
}

/* Saint-Venant pure bending: M = E I kappa, E = 3 G, I of the solid about its centroid. */
static void test_pure_bending_beam(void)
{
    double kap = 2.385e-4 / R_TUBE;
    for (int c = 0; c < 2; c++) {
        bc_section sec;
        if (c == 0) {
            CHECK_OK(bc_profile_uniform(R_TUBE, 3.85e-4, 181, &g_prof));
        } else {
            cast_profile(165e-6, &g_prof);
        }
        profile_section(&g_prof, &sec);
        bc_fem_def d = bc_fem_def_default();
        d.shear_modulus = G_VPS16;
        d.kappa_fixed = kap;
        d.tolerance = 1e-13;
        bc_fem *f = NULL;
        CHECK_OK(bc_fem_create(&d, &g_prof, &f));
        bc_fem_point pt;
        CHECK_OK(bc_fem_solve(f, 0.0, &pt, NULL));
        double m_beam = 3 * G_VPS16 * sec.second_moment * kap;
        fprintf(stderr, "  pure bending (%s): M = %.6e N m, beam %.6e N m\n",
                c ? "cast section" : "annulus", pt.moment, m_beam);
        /* linear theory to O(kappa R) = 2.4e-4; the mesh to below that */
        CHECK_REL(pt.moment, m_beam, 1e-3);
        CHECK_REL(pt.kappa, kap, 1e-14);
        CHECK_ABS(pt.axial_force, 0.0, 1e-9 * fabs(pt.moment) / R_TUBE);
        bc_fem_destroy(f);
    }
}

/* To first order in P an incompressible tube with closed ends neither bends nor
 * elongates, whatever its section (fem.c): the linearised FEM's dkappa/dP at P = 0 tends
 * to 0 under refinement, and the small-P curvature grows as P^2. The naive beam estimate
 * from the caps' moment alone, kappa = P A_v e / (3 G I), is the scale. */
static void test_linear_pressure_does_not_bend(void)
{
    cast_profile(165e-6, &g_prof);
    bc_section sec;
    profile_section(&g_prof, &sec);
    double naive = sec.void_area * sec.offset / (3 * G_VPS16 * sec.second_moment);
    double prev = INFINITY;
    for (int l = 0; l < 3; l++) {
        bc_fem *f = make(&g_prof, 8 << l, 1 << l, 1e-14);
        bc_fem_point p0, p1, p2;
        CHECK_OK(bc_fem_solve(f, 0.0, &p0, NULL));
        double dk = f->tangent[f->ik] / f->tangent[f->iP] / (R_TUBE * G_VPS16);
        CHECK_OK(bc_fem_solve(f, 23.85, &p1, NULL));
        CHECK_OK(bc_fem_solve(f, 47.7, &p2, NULL));
        fprintf(stderr,
                "  linear: %d x %d: dkappa/dP(0) = %.3e (naive %.3e) 1/(m Pa), "
                "kappa(2P)/kappa(P) = %.4f\n",
                8 << l, 1 << l, dk, naive, p2.kappa / p1.kappa);
        CHECK(fabs(dk) < 1e-3 * naive);
        CHECK(fabs(dk) < prev / 4);
        prev = fabs(dk);
        if (l == 2) {
            CHECK_ABS(p2.kappa / p1.kappa, 4.0, 0.05);
            CHECK_ABS((p2.stretch_axial - 1) / (p1.stretch_axial - 1), 4.0, 0.05);
        }
        bc_fem_destroy(f);
    }
}

/* ---- 3. Patch test, tangent, mesh convergence --------------------------------------- */

/* A homogeneous uniaxial stretch lambda of any section, all three materials: F_2D =
 * lambda^-1/2 I at every Gauss point, the pressure that frees the lateral surfaces,
 * p = 2 (W1 + I1 W2) / lambda - 2 W2 / lambda^2, and the end force S A0 with S = (sigma_zz)
 * / lambda, sigma_zz = 2 (W1 + I1 W2) lambda^2 - 2 W2 lambda^4 - p. */
static void test_patch_homogeneous_stretch(void)
{
    cast_profile(165e-6, &g_prof);
    double lam = 1.0372;
    for (int model = 0; model < 3; model++) {
        bc_fem_def d = bc_fem_def_default();
        d.model = model;
        d.shear_modulus = G_VPS16;
        d.c10 = 6.8e4;
        d.c01 = 1.9e4;
        d.jm = 12.5;
        d.stretch_fixed = lam;
        d.kappa_fixed = 0.0;
        d.elements_around = 7;
        d.elements_through = 2;
        d.tolerance = 1e-13;
        bc_fem *f = NULL;
        CHECK_OK(bc_fem_create(&d, &g_prof, &f));
        bc_fem_point pt;
        CHECK_OK(bc_fem_solve(f, 0.0, &pt, NULL));
        double G = f->modulus, i1 = 2 / lam + lam * lam, w1, w2;
        if (model == BC_FEM_MOONEY_RIVLIN)
            w1 = d.c10, w2 = d.c01;
        else if (model == BC_FEM_GENT)
            w1 = 0.5 * G / (1 - (i1 - 3) / d.jm), w2 = 0;
        else
            w1 = 0.5 * G, w2 = 0;
        double p = 2 * (w1 + i1 * w2) / lam - 2 * w2 / (lam * lam);
        double szz = 2 * (w1 + i1 * w2) * lam * lam - 2 * w2 * pow(lam, 4) - p;
        bc_fem_info info;
        bc_fem_get_info(f, &info);
        double emax = 0, pmax = 0;
        for (int e = 0; e < f->ne; e++)
            for (int g = 0; g < BC_FEM_GP; g++) {
                double F[4], lz, pe;
                bc_fem__gauss_state(f, f->z, e, g, F, &lz, &pe);
                double c = 1 / sqrt(lam);
                emax = fmax(
                    emax, fmax(fmax(fabs(F[0] - c), fabs(F[3] - c)), fmax(fabs(F[1]), fabs(F[2]))));
                emax = fmax(emax, fabs(lz - lam));
                pmax = fmax(pmax, fabs(pe - p) / G);
            }
        CHECK(emax < 1e-12);
        CHECK(pmax < 1e-12);
        CHECK_REL(pt.axial_force, szz / lam * info.solid_area, 1e-11);
        bc_fem_destroy(f);
    }
}

/* The assembled tangent is the derivative of the residual: J v against central
 * differences, v a fixed pseudo-random direction over every unknown, P included. */
static void test_consistent_tangent(void)
{
    cast_profile(165e-6, &g_prof);
    for (int model = 0; model < 3; model++) {
        bc_fem_def d = bc_fem_def_default();
        d.model = model;
        d.jm = 9.5;
        d.elements_around = 5;
        d.elements_through = 1;
        bc_fem *f = NULL;
        CHECK_OK(bc_fem_create(&d, &g_prof, &f));
        bc_fem_point pt;
        CHECK_OK(bc_fem_solve(f, 2.1e4, &pt, NULL));
        int nb = f->nb, ns = f->ns;
        double *z0 = malloc(sizeof(double) * ns), *v = malloc(sizeof(double) * ns);
        double *rp = malloc(sizeof(double) * (nb + 2)), *rm = malloc(sizeof(double) * (nb + 2));
        double *jv = malloc(sizeof(double) * (nb + 2));
        memcpy(z0, f->z, sizeof(double) * ns);
        unsigned s = 12345u;
        for (int i = 0; i < ns; i++) {
            s = s * 1103515245u + 12345u;
            v[i] = ((s >> 8) & 0xffff) / 65535.0 - 0.5;
            if (i < f->il && f->eq[i] < 0)
                v[i] = 0;
        }
        CHECK_OK(bc_fem__evaluate(f, z0, BC_FEM_RESIDUAL | BC_FEM_JACOBIAN, NULL, NULL));
        for (int r = 0; r < nb + 2; r++) {
            double a = 0;
            if (r < nb) {
                for (int c = 0; c < nb; c++) {
                    int off = f->ku + r - c;
                    if (off >= 0 && off <= f->kl + f->ku)
                        a += f->ab[off + (size_t)c * f->ld_asm] * v[f->state_of[c]];
                }
                a += f->border[r] * v[f->il] + f->border[r + nb] * v[f->ik] +
                     f->border[r + 2 * nb] * v[f->iP];
            } else {
                int q = r - nb;
                for (int c = 0; c < nb; c++)
                    a += f->border[c + (size_t)q * nb] * v[f->state_of[c]];
                a += f->d[q][0] * v[f->il] + f->d[q][1] * v[f->ik] + f->d[q][2] * v[f->iP];
            }
            jv[r] = a;
        }
        double eps = 1e-6, num = 0, den = 0;
        for (int i = 0; i < ns; i++)
            f->z_try[i] = z0[i] + eps * v[i];
        CHECK_OK(bc_fem__evaluate(f, f->z_try, BC_FEM_RESIDUAL, NULL, NULL));
        memcpy(rp, f->res, sizeof(double) * (nb + 2));
        for (int i = 0; i < ns; i++)
            f->z_try[i] = z0[i] - eps * v[i];
        CHECK_OK(bc_fem__evaluate(f, f->z_try, BC_FEM_RESIDUAL, NULL, NULL));
        memcpy(rm, f->res, sizeof(double) * (nb + 2));
        for (int r = 0; r < nb + 2; r++) {
            double fd = (rp[r] - rm[r]) / (2 * eps);
            num = fmax(num, fabs(fd - jv[r]));
            den = fmax(den, fabs(jv[r]));
        }
        fprintf(stderr, "  tangent (model %d): |J v - FD| / |J v| = %.2e\n", model, num / den);
        CHECK(num / den < 1e-7);
        free(z0), free(v), free(rp), free(rm), free(jv);
        bc_fem_destroy(f);
    }
}

/* Curvature of a cast section (VPS-16, h_f = 165 um) at 22 kPa (kappa R ~ 0.07, near the
 * limit point where kappa is most sensitive) as both directions are refined together.
 * Q2 elements have an O(d^2) energy error, so a global unknown like kappa converges at
 * O(d^4) on a smooth section; the cast outline is only C1 (its curvature jumps where the
 * meniscus meets the film), interpolated with an O(d^3) local error by the quadratic
 * boundary: between 3 and 4. Successive differences of 6x1, 12x2, 24x4 (against a 48x8
 * reference in test_fem_slow.c). */
static void test_mesh_convergence_cast(void)
{
    cast_profile(165e-6, &g_prof);
    enum { L = 3 };
    double kap[L], el[L];
    for (int l = 0; l < L; l++) {
        bc_fem *f = make(&g_prof, 6 << l, 1 << l, 1e-11);
        bc_fem_point pt;
        CHECK_OK(bc_fem_solve(f, 2.2e4, &pt, NULL));
        kap[l] = pt.kappa;
        el[l] = f->ne;
        bc_fem_destroy(f);
    }
    double h[L - 1] = {1.0, 0.5}, diff[L - 1];
    for (int l = 0; l < L - 1; l++)
        diff[l] = fabs(kap[l + 1] - kap[l]) / kap[L - 1];
    CHECK_ORDER(h, diff, L - 1, 3.5, 0.75);
    /* The 12 x 2 mesh is well within 1% of the converged curvature: 0.03% from 24 x 4
     * (0.036% from 48 x 8). err_kappa of mesh l is its difference to mesh l + 1. */
    CHECK(fabs(kap[1] - kap[2]) / kap[2] < 1e-3);
    FILE *csv = test_validation_csv("fem_convergence.csv", "elements,err_kappa");
    if (csv) {
        for (int l = 0; l < L - 1; l++)
            fprintf(csv, "%.0f,%.6e\n", el[l], diff[l]);
        fclose(csv);
    }
}

/* ---- 4. The limit point of a thin closed tube -------------------------------------- */

/* Thin closed neo-Hookean tube (membrane, radius R_m, thickness H): hoop P R_m = sigma_t
 * h, axial sigma_z = sigma_t / 2 with sigma_t = G (l^2 - l^-2 lz^-2), sigma_z = G (lz^2 -
 * l^-2 lz^-2), h = H / (l lz):  P R_m / (G H) = (1 - l^-4 lz^-2) / lz with
 * 2 l^2 lz^4 - l^4 lz^2 - 1 = 0. Its maximum over l is 0.74987 at l = 1.5769,
 * lz = 1.1782 (computed below). The thick tube's own maximum (Rivlin) is the reference of
 * the FEM; the membrane value is its limit as H/R -> 0. */
static double membrane_pressure(double l, double *lz)
{
    double u = (pow(l, 4) + sqrt(pow(l, 8) + 8 * l * l)) / (4 * l * l);
    *lz = sqrt(u);
    return (1 - 1 / (pow(l, 4) * u)) / *lz;
}

static void test_thin_tube_limit_point(void)
{
    double best = 0, lbest = 1, lzb = 1;
    for (double l = 1.0; l < 3.0; l += 1e-5) {
        double lz, p = membrane_pressure(l, &lz);
        if (p > best)
            best = p, lbest = l, lzb = lz;
    }
    CHECK_REL(best, 0.749868, 1e-5);
    double H = 6.1e-5, Rm = R_TUBE - H / 2;
    CHECK_OK(bc_profile_uniform(R_TUBE, H, 181, &g_prof));
    rivlin q = {1 - H / R_TUBE, 1, 1, 0, gsl_integration_workspace_alloc(1000)};
    double la_lim, p_riv = rivlin_limit(&q, &la_lim) * G_VPS16;
    double lz_riv = q.lz;
    bc_fem *f = make(&g_prof, 16, 1, 1e-11);
    bc_fem_point pts[20];
    int n = 0;
    bc_fem_stats st;
    double p_mem = best * G_VPS16 * H / Rm;
    CHECK_STATUS(bc_fem_sweep(f, 1.2 * p_mem, 20, pts, &n, &st), BC_LIMIT_POINT);
    CHECK(n >= 1 && n <= 20);
    if (n >= 1) {
        bc_fem_point *lp = &pts[n - 1];
        CHECK(lp->limit_point == 1);
        CHECK_REL(st.limit_pressure, lp->pressure, 0);
        fprintf(stderr,
                "  limit point: FEM %.6f kPa, Rivlin thick tube %.6f kPa, membrane "
                "%.6f kPa; axial stretch %.6f (Rivlin %.6f, membrane %.4f), inner "
                "stretch %.5f (membrane %.4f)\n",
                lp->pressure / 1e3, p_riv / 1e3, p_mem / 1e3, lp->stretch_axial, lz_riv, lzb,
                layer_radius(f, f->nk - 1) / q.A, lbest);
        /* mesh error of 16 x 1: 1e-6 (6e-5, 1.5e-5 on 4 x 1, 8 x 1) */
        CHECK_REL(lp->pressure, p_riv, 5e-6);
        CHECK_REL(lp->stretch_axial, lz_riv, 1e-4);
        /* thick-wall correction to the membrane, O((H/R)^2) = 1.5e-3 */
        CHECK_REL(lp->pressure, p_mem, 3e-3);
        for (int i = 0; i + 1 < n; i++)
            CHECK(pts[i].limit_point == 0 && pts[i].pressure < lp->pressure);
    }
    bc_fem_destroy(f);
    gsl_integration_workspace_free(q.ws);
}

/* ---- 5. Energy consistency and determinism ----------------------------------------- */

static void test_energy_stationary(void)
{
    cast_profile(165e-6, &g_prof);
    bc_fem *f = make(&g_prof, 12, 2, 1e-11);
    bc_fem_point pt;
    CHECK_OK(bc_fem_solve(f, 2.0e4, &pt, NULL));
    CHECK(pt.converged && pt.residual <= 1e-11);
    int ns = f->ns;
    double *z = malloc(sizeof(double) * ns);
    double e[2][2], v[2][2], del = 1e-5;
    int idx[2] = {f->il, f->ik};
    for (int q = 0; q < 2; q++)
        for (int sg = 0; sg < 2; sg++) {
            memcpy(z, f->z, sizeof(double) * ns);
            z[idx[q]] += sg ? del : -del;
            CHECK_OK(bc_fem__evaluate(f, z, BC_FEM_ENERGY, &e[q][sg], &v[q][sg]));
        }
    /* Scale: the caps' force P A_v (per G R^2 units and per half section). */
    double scale = pt.pressure / G_VPS16 * pt.void_area / (R_TUBE * R_TUBE) / 2;
    double dl = (e[0][1] - e[0][0]) / (2 * del), dk = (e[1][1] - e[1][0]) / (2 * del);
    fprintf(stderr, "  energy: dPi/dlambda0 = %.2e, dPi/d(kappa R) = %.2e (scale %.2e)\n", dl, dk,
            scale);
    CHECK(fabs(dl) < 1e-7 * scale);
    CHECK(fabs(dk) < 1e-7 * scale);
    /* The volume's derivatives are the caps' force and moment: dV/dlambda0 = A_v +
     * kappa S_v, dV/dkappa = lambda0 S_v, S_v the void's first moment about y = 0,
     * here integrated independently on the deformed outline (its nodes, taken three by
     * three as quadratic arcs: A_v = int x dy, S_v = int x y dy, 3 Gauss points). */
    static double x[4096], y[4096];
    int cnt;
    CHECK_OK(bc_fem_deformed_outline(f, x, y, 4096, &cnt));
    int n = cnt / 2;
    double ar = 0, sy = 0, gq[3] = {-sqrt(0.6), 0, sqrt(0.6)}, gw[3] = {5. / 9, 8. / 9, 5. / 9};
    for (int i = 0; i < n; i += 2)
        for (int g = 0; g < 3; g++) {
            double t = gq[g], l[3] = {0.5 * t * (t - 1), 1 - t * t, 0.5 * t * (t + 1)};
            double dq[3] = {t - 0.5, -2 * t, t + 0.5}, xx = 0, yy = 0, dy = 0;
            for (int c = 0; c < 3; c++) {
                int j = n + (i + c) % n;
                xx += l[c] * x[j];
                yy += l[c] * y[j];
                dy += dq[c] * y[j];
            }
            ar += gw[g] * xx * dy;
            sy += gw[g] * xx * yy * dy;
        }
    double lam = pt.stretch_axial, kap = pt.kappa;
    double dvl = (v[0][1] - v[0][0]) / (2 * del) * 2 * R_TUBE * R_TUBE;
    double dvk = (v[1][1] - v[1][0]) / (2 * del) * 2 * R_TUBE * R_TUBE * R_TUBE;
    CHECK_REL(ar, pt.void_area, 1e-12);
    CHECK_REL(dvl, pt.void_area + kap * sy, 1e-9);
    CHECK_REL(dvk, lam * sy, 1e-8);
    CHECK_REL(pt.volume_per_length, lam * (pt.void_area + kap * sy), 1e-12);
    free(z);
    bc_fem_destroy(f);
}

static void test_repeat_bitwise(void)
{
    cast_profile(165e-6, &g_prof);
    bc_fem_point a[12], b[12];
    int na = 0, nb = 0;
    memset(a, 0, sizeof a);
    memset(b, 0, sizeof b);
    for (int r = 0; r < 2; r++) {
        bc_fem *f = make(&g_prof, 10, 2, 1e-10);
        CHECK_STATUS(bc_fem_sweep(f, 2.6e4, 12, r ? b : a, r ? &nb : &na, NULL), BC_LIMIT_POINT);
        bc_fem_destroy(f);
    }
    CHECK(na == nb && na > 3);
    CHECK(memcmp(a, b, sizeof a) == 0);
}

/* ---- 6. The paper's collapse -------------------------------------------------------- */

static void test_collapse(void)
{
    const double hf[3] = {130e-6, 165e-6, 273e-6};
    FILE *csv = test_validation_csv("fem_collapse.csv",
                                    "h_f_m,pressure_Pa,kappa_1_per_m,p_scaled,k_scaled");
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int m = 0;
    double k_at[3];
    for (int c = 0; c < 3; c++) {
        double h = cast_profile(hf[c], &g_prof);
        CHECK_REL(h, hf[c], 1e-6);
        bc_fem *f = make(&g_prof, 16, 2, 1e-10);
        bc_fem_point pts[61];
        int n = 0;
        bc_fem_stats st;
        double pmax = 2.0 * G_VPS16 * h / R_TUBE;
        CHECK_STATUS(bc_fem_sweep(f, pmax, 60, pts, &n, &st), BC_LIMIT_POINT);
        k_at[c] = NAN;
        for (int i = 0; i < n; i++) {
            double p = pts[i].pressure * R_TUBE / (G_VPS16 * h);
            double k = pts[i].kappa * R_TUBE * R_TUBE / h, kr = pts[i].kappa * R_TUBE;
            if (csv)
                fprintf(csv, "%.6g,%.8g,%.8g,%.8g,%.8g\n", h, pts[i].pressure, pts[i].kappa, p, k);
            CHECK(pts[i].kappa > 0);
            if (i > 0)
                CHECK(pts[i].kappa > pts[i - 1].kappa);
            if (fabs(p - 0.8) < 1e-9)
                k_at[c] = k;
            if (kr >= 1e-2 && kr <= 1 && !pts[i].limit_point) {
                sx += log(p), sy += log(k), sxx += log(p) * log(p), sxy += log(p) * log(k);
                m++;
            }
        }
        fprintf(stderr,
                "  collapse h_f = %.0f um: limit at P = %.1f Pa, p = %.4f, kappa R = "
                "%.4f, stretch_max %.3f; %d Newton iterations, %.3f s\n",
                h * 1e6, st.limit_pressure, st.limit_pressure * R_TUBE / (G_VPS16 * h),
                pts[n - 1].kappa * R_TUBE, pts[n - 1].stretch_max, st.iterations, st.time_s);
        bc_fem_destroy(f);
    }
    if (csv)
        fclose(csv);
    double alpha = (m * sxy - sx * sy) / (m * sxx - sx * sx), pre = exp((sy - alpha * sx) / m);
    fprintf(stderr,
            "  FEM collapse, kappa R in [1e-2, limit point]: alpha = %.3f, prefactor "
            "%.3f (%d points); paper: alpha = 3.72 +- 0.07, prefactor 0.52\n",
            alpha, pre, m);
    /* The rescaling collapses the three curves to within the O(h_f / R) spread of the
     * leading-order argument (h_f / R = 0.08 .. 0.17): k at p = 0.8. */
    fprintf(stderr, "  k at p = 0.8: %.4f %.4f %.4f\n", k_at[0], k_at[1], k_at[2]);
    CHECK(fabs(k_at[0] / k_at[2] - 1) < 0.5 && fabs(k_at[1] / k_at[2] - 1) < 0.5);
    CHECK(m >= 20);
    /* The local slope d ln k / d ln p rises from 2 (kappa = O(P^2): no linear bending) to
     * infinity at the limit point, so any fit over the range exceeds 2. */
    CHECK(alpha > 2);
}

/* ---- 7. Beyond the limit point: volume control and the traced branch -------------- */

/* Below the limit point both controls have the same equilibria: the volume-controlled
 * solve at the volume of a pressure-controlled point returns its pressure (the Lagrange
 * multiplier) and its state, to the Newton tolerance. The reported slope dP/dV against
 * the difference quotient of two volume solves; back down from beyond the limit (the
 * continuation in V runs either way). */
static void test_volume_control_matches_pressure(void)
{
    cast_profile(165e-6, &g_prof);
    bc_fem *fp = make(&g_prof, 12, 2, 1e-11), *fv = make(&g_prof, 12, 2, 1e-11);
    const double P[3] = {1.2385e4, 1.9e4, 2.3e4}; /* the limit is at 23.35 kPa */
    bc_fem_point a, b;
    bc_fem_stats st;
    for (int i = 0; i < 3; i++) {
        CHECK_OK(bc_fem_solve(fp, P[i], &a, NULL));
        CHECK_OK(bc_fem_solve_volume(fv, a.volume_per_length, &b, &st));
        CHECK(st.status == BC_OK && st.iterations > 0 && st.steps > 0);
        CHECK(b.converged);
        CHECK_REL(b.volume_per_length, a.volume_per_length, 1e-10);
        /* P is the multiplier: its error is the residual's over the stiffness dP/dV */
        CHECK_REL(b.pressure, a.pressure, 1e-8);
        CHECK_REL(b.kappa, a.kappa, 1e-8);
        CHECK_REL(b.stretch_axial, a.stretch_axial, 1e-10);
        CHECK_REL(b.energy, a.energy, 1e-8);
        CHECK(a.stable_pressure == 1 && a.stable_volume == 1);
        CHECK(b.stable_pressure == 1 && b.stable_volume == 1);
        CHECK_REL(b.dp_dv, a.dp_dv, 1e-6);
    }
    fprintf(stderr, "  volume control at V = %.6e m^2: P = %.6f Pa (pressure control %.6f Pa)\n",
            b.volume_per_length, b.pressure, a.pressure);
    double v0 = b.volume_per_length, dv = 1e-4 * v0, p1 = b.pressure, s1 = b.dp_dv;
    CHECK_OK(bc_fem_solve_volume(fv, v0 + dv, &b, NULL));
    double fd = (b.pressure - p1) / dv, mid = 0.5 * (s1 + b.dp_dv);
    fprintf(stderr, "  dP/dV: reported %.6e Pa/m^2, difference quotient %.6e\n", mid, fd);
    CHECK_REL(fd, mid, 1e-5);
    /* Past the limit and back. */
    CHECK_OK(bc_fem_solve_volume(fv, 2.385 * v0, &b, NULL));
    CHECK(b.pressure < p1 && b.dp_dv < 0 && b.stable_pressure == 0 && b.stable_volume == 1);
    CHECK_OK(bc_fem_solve_volume(fv, a.volume_per_length, &b, NULL));
    CHECK_REL(b.pressure, a.pressure, 1e-8);
    CHECK_REL(b.kappa, a.kappa, 1e-8);
    bc_fem_destroy(fp);
    bc_fem_destroy(fv);
}

/* The traced branch of a cast section passes its pressure maximum continuously: one
 * limit point, at the pressure bc_fem_sweep locates; P rises before it and falls after,
 * while V and kappa keep increasing; dP/dV changes sign there; the branch is stable under
 * volume control throughout and under pressure control only before the maximum. */
static void test_trace_through_limit(void)
{
    cast_profile(165e-6, &g_prof);
    bc_fem_def d = bc_fem_def_default();
    d.shear_modulus = G_VPS16;
    d.elements_around = 12;
    d.tolerance = 1e-11;
    d.step_max = 0.05;
    bc_fem *f = NULL;
    CHECK_OK(bc_fem_create(&d, &g_prof, &f));
    static bc_fem_point pts[400];
    int n = 0;
    bc_fem_stats st;
    double kr_end = 0.3;
    CHECK_OK(bc_fem_trace(f, kr_end / R_TUBE, NAN, 400, pts, &n, &st));
    CHECK(st.stop == BC_FEM_STOP_KAPPA && st.limit_points == 1 && st.status == BC_OK);
    CHECK(n > 10 && n < 400);
    CHECK_REL(pts[n - 1].kappa * R_TUBE, kr_end, 1e-12);
    CHECK(pts[n - 1].converged);
    CHECK(pts[0].pressure == 0 && pts[0].kappa == 0 && pts[0].stable_pressure == 1);
    int il = -1;
    for (int i = 0; i < n; i++)
        if (pts[i].limit_point)
            il = il < 0 ? i : -2;
    CHECK(il > 2 && il < n - 2);
    if (il > 0) {
        CHECK_REL(st.limit_pressure, pts[il].pressure, 0);
        double h_min = f->h_min * R_TUBE, ds_max = 1.5 * d.step_max;
        for (int i = 1; i < n; i++) {
            const bc_fem_point *p = pts + i, *q = pts + i - 1;
            CHECK(p->converged);
            CHECK(p->volume_per_length > q->volume_per_length);
            CHECK(p->kappa > q->kappa);
            CHECK(i <= il ? p->pressure > q->pressure : p->pressure < q->pressure);
            /* continuity: no component of the W-norm jumps by more than a step */
            CHECK(fabs(p->pressure - q->pressure) * R_TUBE / (G_VPS16 * h_min) < ds_max);
            CHECK(fabs(p->kappa - q->kappa) * R_TUBE < ds_max);
            CHECK(fabs(p->stretch_axial - q->stretch_axial) < ds_max);
            CHECK(i < il ? p->dp_dv > 0 : (i > il ? p->dp_dv < 0 : 1));
            CHECK(p->stable_pressure == (i < il));
            CHECK(p->stable_volume == 1);
        }
        /* |dP/dV| at the limit point is that of the located dP/ds = 0, relative to the
         * slopes around it */
        CHECK(fabs(pts[il].dp_dv) < 1e-6 * pts[1].dp_dv);
        /* The sweep locates the same limit point (to def.limit_tolerance of a step). */
        bc_fem_point sw[40];
        int m = 0;
        bc_fem_stats s2;
        CHECK_STATUS(bc_fem_sweep(f, 3e4, 40, sw, &m, &s2), BC_LIMIT_POINT);
        CHECK_REL(pts[il].pressure, s2.limit_pressure, 1e-9);
        CHECK_REL(pts[il].kappa, sw[m - 1].kappa, 1e-5);
        fprintf(stderr,
                "  trace: %d points, limit %d at P = %.3f Pa (sweep %.3f Pa), kappa R = %.5f; "
                "end kappa R = %.3f at P = %.1f Pa, V / V_0 = %.3f; %d iterations, %.3f s\n",
                n, il, pts[il].pressure, s2.limit_pressure, pts[il].kappa * R_TUBE,
                pts[n - 1].kappa * R_TUBE, pts[n - 1].pressure,
                pts[n - 1].volume_per_length / pts[0].volume_per_length, st.iterations, st.time_s);
    }
    /* Along any equilibrium branch dPi/dP = -V (Pi is stationary in the state), so the
     * strain energy W = Pi + P V grows by P dV: the recorded energies against the
     * integral of P over V (monotone along the branch) by the corrected trapezoidal rule
     * with the recorded slopes dP/dV, O(dV^5) per step, and by the plain one, O(dV^3). */
    double err = 0, err_trap = 0, total = 0;
    for (int i = 1; i < n; i++) {
        const bc_fem_point *p = pts + i, *q = pts + i - 1;
        double dw = (p->energy + p->pressure * p->volume_per_length) -
                    (q->energy + q->pressure * q->volume_per_length);
        double dv = p->volume_per_length - q->volume_per_length;
        double trap = 0.5 * dv * (p->pressure + q->pressure);
        err += fabs(dw - trap - dv * dv / 12 * (q->dp_dv - p->dp_dv));
        err_trap += fabs(dw - trap);
        total += dw;
    }
    fprintf(stderr,
            "  strain energy dW = P dV over the branch (W = %.4e J/m): error %.2e with the "
            "slopes, %.2e without\n",
            total, err, err_trap);
    CHECK(err < 1e-5 * total);
    CHECK(err < err_trap / 50);
    bc_fem_destroy(f);
}

/* The thin closed tube of test_thin_tube_limit_point traced to a hoop stretch of 3,
 * against Rivlin's closed-form P(lambda) on both sides of its maximum: at each point the
 * FEM's inner stretch (from its void area, ~ a^2) gives Rivlin's pressure and axial
 * stretch. Stable under pressure control exactly while dP/dlambda > 0, under volume
 * control throughout (the uniform state: localised bulging is outside the kinematics). */
static void test_thin_tube_branch_rivlin(void)
{
    double H = 6.1e-5, A = 1 - H / R_TUBE;
    CHECK_OK(bc_profile_uniform(R_TUBE, H, 181, &g_prof));
    rivlin q = {A, 1, 1, 0, gsl_integration_workspace_alloc(1000)};
    bc_fem_def d = bc_fem_def_default();
    d.shear_modulus = G_VPS16;
    d.elements_around = 16;
    d.elements_through = 1;
    bc_fem_info info;
    d.tolerance = 1e-11;
    d.step_max = 0.1;
    bc_fem *f = NULL;
    CHECK_OK(bc_fem_create(&d, &g_prof, &f));
    static bc_fem_point pts[200];
    int n = 0;
    bc_fem_stats st;
    CHECK_OK(bc_fem_trace(f, NAN, 3.0, 200, pts, &n, &st));
    CHECK_OK(bc_fem_get_info(f, &info));
    CHECK(st.stop == BC_FEM_STOP_STRETCH && st.limit_points == 1);
    CHECK_ABS(pts[n - 1].stretch_max, 3.0, 1e-6);
    double err_p[2] = {0, 0}, err_lz[2] = {0, 0}, la_end = 0;
    int side = 0, count[2] = {0, 0};
    for (int i = 1; i < n; i++) {
        const bc_fem_point *p = pts + i;
        /* the discrete void's area scales with the square of the inner stretch */
        double la = sqrt(p->void_area / info.void_area);
        double pr = rivlin_pressure(la, &q) * G_VPS16;
        CHECK_ABS(p->kappa * R_TUBE, 0.0, 1e-9);
        if (p->limit_point) {
            side = 1;
            continue;
        }
        err_p[side] = fmax(err_p[side], fabs(p->pressure - pr) / pr);
        err_lz[side] = fmax(err_lz[side], fabs(p->stretch_axial - q.lz) / q.lz);
        count[side]++;
        CHECK(p->stable_pressure == (side == 0) && p->stable_volume == 1);
        la_end = la;
    }
    fprintf(stderr,
            "  thin tube to hoop stretch %.3f: %d points before the limit, %d after; largest "
            "relative errors against Rivlin: P %.2e / %.2e, axial stretch %.2e / %.2e "
            "(before / after)\n",
            la_end, count[0], count[1], err_p[0], err_p[1], err_lz[0], err_lz[1]);
    CHECK(count[0] >= 5 && count[1] >= 5);
    /* 16 x 1 mesh: 1e-6 at the limit point (test_thin_tube_limit_point), as much at a
     * hoop stretch of 3 */
    CHECK(err_p[0] < 5e-6 && err_p[1] < 5e-6);
    CHECK(err_lz[0] < 5e-6 && err_lz[1] < 5e-6);
    bc_fem_destroy(f);
    gsl_integration_workspace_free(q.ws);
}

/* Equilibrium beyond the limit point: the potential Pi at the fixed pressure of a
 * post-limit state (the end of a trace at kappa R = 0.3, solved with the curvature row)
 * is stationary in lambda0, kappa and a pseudo-random direction over every unknown. */
static void test_energy_stationary_post_limit(void)
{
    cast_profile(165e-6, &g_prof);
    bc_fem_def d = bc_fem_def_default();
    d.shear_modulus = G_VPS16;
    d.elements_around = 12;
    d.tolerance = 1e-11;
    bc_fem *f = NULL;
    CHECK_OK(bc_fem_create(&d, &g_prof, &f));
    static bc_fem_point pts[200];
    int n = 0;
    CHECK_OK(bc_fem_trace(f, 0.3 / R_TUBE, NAN, 200, pts, &n, NULL));
    const bc_fem_point *pt = pts + n - 1;
    CHECK(pt->dp_dv < 0 && pt->stable_pressure == 0 && pt->stable_volume == 1);
    int ns = f->ns;
    double *z = malloc(sizeof(double) * ns), *v = malloc(sizeof(double) * ns);
    unsigned s = 2385u;
    for (int i = 0; i < ns; i++) {
        s = s * 1103515245u + 12345u;
        v[i] = (i < f->il && f->eq[i] < 0) || i == f->iP ? 0 : ((s >> 8) & 0xffff) / 65535.0 - 0.5;
    }
    double scale = pt->pressure / G_VPS16 * pt->void_area / (R_TUBE * R_TUBE) / 2, del = 1e-5;
    double grad[3];
    for (int q = 0; q < 3; q++) {
        double e[2];
        for (int sg = 0; sg < 2; sg++) {
            memcpy(z, f->z, sizeof(double) * ns);
            double h = sg ? del : -del;
            if (q == 0)
                z[f->il] += h;
            else if (q == 1)
                z[f->ik] += h;
            else
                for (int i = 0; i < ns; i++)
                    z[i] += h * v[i];
            CHECK_OK(bc_fem__evaluate(f, z, BC_FEM_ENERGY, &e[sg], NULL));
        }
        grad[q] = (e[1] - e[0]) / (2 * del);
    }
    fprintf(stderr,
            "  post-limit (P = %.1f Pa, kappa R = %.3f): dPi/dlambda0 = %.1e, dPi/d(kappa R) "
            "= %.1e, dPi/dv = %.1e (scale %.1e)\n",
            pt->pressure, pt->kappa * R_TUBE, grad[0], grad[1], grad[2], scale);
    for (int q = 0; q < 3; q++)
        CHECK(fabs(grad[q]) < 1e-7 * scale);
    free(z);
    free(v);
    bc_fem_destroy(f);
}

/* ---- 8. The paper's collapse on the traced branch, three materials -------------------- */

typedef struct summary {
    int limits, fit_points;
    double p_lim, kr_lim;    /* the first limit point (NaN if none) */
    double alpha, prefactor; /* k = C p^alpha on the rising part, kappa R in [1e-2, 1] */
    double kr_peak, p_peak;  /* the largest kappa R of the trace, and p there */
    double slope[3];         /* d ln k / d ln p at kappa R = 0.01, 0.03, 0.1 (rising) */
    double kr_end, p_end, s_end;
} summary;

/* Samples of the rising part (up to the first limit point or the curvature's maximum),
 * log p interpolated linearly in log kappa at kappa R = 10^(-2 + j / 20) <= 1, so that a
 * fit does not depend on the continuation's spacing: (log p, log k) into lp, lk. */
enum { SAMPLES = 41 };
static int rising_samples(const bc_fem_point *pts, int n, double h, double *lp, double *lk)
{
    int m = 0, i = 1;
    for (int j = 0; j < SAMPLES; j++) {
        double kr = pow(10.0, -2.0 + j / 20.0);
        while (i < n && !pts[i].limit_point && pts[i].kappa >= pts[i - 1].kappa &&
               pts[i].kappa * R_TUBE < kr)
            i++;
        if (i >= n || pts[i].limit_point || pts[i].kappa < pts[i - 1].kappa ||
            pts[i - 1].kappa <= 0)
            break;
        double k0 = log(pts[i - 1].kappa * R_TUBE), k1 = log(pts[i].kappa * R_TUBE);
        double p0 = log(pts[i - 1].pressure), p1 = log(pts[i].pressure);
        double t = (log(kr) - k0) / (k1 - k0);
        lp[m] = p0 + t * (p1 - p0) + log(R_TUBE / (G_VPS16 * h));
        lk[m] = log(kr * R_TUBE / h);
        m++;
    }
    return m;
}

static void fit_power(const double *x, const double *y, int m, double *alpha, double *pre)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int i = 0; i < m; i++)
        sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i];
    *alpha = m > 1 ? (m * sxy - sx * sy) / (m * sxx - sx * sx) : NAN;
    *pre = m > 1 ? exp((sy - *alpha * sx) / m) : NAN;
}

static void summarise(const bc_fem_point *pts, int n, double h, summary *b)
{
    memset(b, 0, sizeof *b);
    b->p_lim = b->kr_lim = NAN;
    double lv[3] = {0.01, 0.03, 0.1};
    int rising = 1;
    for (int c = 0; c < 3; c++)
        b->slope[c] = NAN;
    for (int i = 1; i < n; i++) {
        double p = pts[i].pressure * R_TUBE / (G_VPS16 * h), kr = pts[i].kappa * R_TUBE;
        if (pts[i].limit_point && b->limits++ == 0)
            b->p_lim = p, b->kr_lim = kr;
        if (kr > b->kr_peak)
            b->kr_peak = kr, b->p_peak = p;
        if (pts[i].limit_point || pts[i].kappa < pts[i - 1].kappa)
            rising = 0;
        if (!rising)
            continue;
        double p0 = pts[i - 1].pressure * R_TUBE / (G_VPS16 * h), k0 = pts[i - 1].kappa * R_TUBE;
        for (int c = 0; c < 3; c++)
            if (k0 < lv[c] && kr >= lv[c] && k0 > 0)
                b->slope[c] = log(kr / k0) / log(p / p0);
    }
    double lp[SAMPLES], lk[SAMPLES];
    b->fit_points = rising_samples(pts, n, h, lp, lk);
    fit_power(lp, lk, b->fit_points, &b->alpha, &b->prefactor);
    b->kr_end = pts[n - 1].kappa * R_TUBE;
    b->p_end = pts[n - 1].pressure * R_TUBE / (G_VPS16 * h);
    b->s_end = pts[n - 1].stretch_max;
}

static void write_branch(FILE *csv, const char *model, const bc_fem_point *pts, int n, double h)
{
    if (!csv)
        return;
    for (int i = 0; i < n; i++) {
        const bc_fem_point *p = pts + i;
        if (model)
            fprintf(csv, "%s,", model);
        fprintf(csv, "%.6g,%.8g,%.8g,%.8g,%.8g,%.8g,%.6g,%.6g\n", h, p->pressure, p->kappa,
                p->volume_per_length, p->pressure * R_TUBE / (G_VPS16 * h),
                p->kappa * R_TUBE * R_TUBE / h, p->stretch_max, p->dp_dv);
    }
}

/* The three cast sections of Fig. 3 under volume control, neo-Hookean, traced towards
 * kappa R = 1 with a rupture stretch of 6 (VPS's elongation at break is not in the
 * material data: 6 is beyond any silicone's, so the ends found are not cut short). The
 * findings asserted: the rising branch is steeper than P^2 and ends at a pressure maximum
 * (p = 1.18..1.38, kappa R ~ 0.14); beyond it P falls while kappa keeps growing, stable
 * under volume control, and kappa R saturates far below 1 (bounded by the kinematics:
 * lambda_z of the bottom fibre, lambda0 (1 - kappa R), must stay positive). */
static void test_branch_collapse(void)
{
    const double hf[3] = {130e-6, 165e-6, 273e-6};
    FILE *csv = test_validation_csv("fem_branch.csv",
                                    "h_f_m,pressure_Pa,kappa_1_per_m,volume_m2,p_scaled,k_scaled,"
                                    "stretch_max,dP_dV");
    static bc_fem_point pts[600];
    double lp[3 * SAMPLES], lk[3 * SAMPLES];
    int m = 0;
    for (int c = 0; c < 3; c++) {
        double h = cast_profile(hf[c], &g_prof);
        bc_fem_def d = bc_fem_def_default();
        d.shear_modulus = G_VPS16;
        d.step_max = 0.05;
        bc_fem *f = NULL;
        CHECK_OK(bc_fem_create(&d, &g_prof, &f));
        int n = 0;
        bc_fem_stats st;
        CHECK_OK(bc_fem_trace(f, 1.0 / R_TUBE, 6.0, 600, pts, &n, &st));
        CHECK(st.stop == BC_FEM_STOP_STRETCH && st.limit_points == 1);
        write_branch(csv, NULL, pts, n, h);
        summary b;
        summarise(pts, n, h, &b);
        m += rising_samples(pts, n, h, lp + m, lk + m);
        for (int i = 1; i < n; i++) {
            CHECK(pts[i].kappa > pts[i - 1].kappa);
            CHECK(pts[i].volume_per_length > pts[i - 1].volume_per_length);
            CHECK(pts[i].stable_volume == 1);
        }
        double k_end = b.kr_end * R_TUBE / h;
        fprintf(stderr,
                "  branch h_f = %.0f um: limit p = %.4f, kappa R = %.4f (paper's law there: "
                "kappa R = %.4f); rising fit alpha = %.3f, C = %.3f (%d points); local slopes "
                "at kappa R = 0.01, 0.03, 0.1: %.2f %.2f %.2f; end at stretch %.1f: p = %.3f, "
                "kappa R = %.3f (paper: p = %.3f for this kappa); %d points, %d iterations, "
                "%.3f s\n",
                h * 1e6, b.p_lim, b.kr_lim, 0.52 * pow(b.p_lim, 3.72) * h / R_TUBE, b.alpha,
                b.prefactor, b.fit_points, b.slope[0], b.slope[1], b.slope[2], b.s_end, b.p_end,
                b.kr_end, pow(k_end / 0.52, 1 / 3.72), n, st.iterations, st.time_s);
        CHECK(b.p_lim > 1.1 && b.p_lim < 1.45 && b.kr_lim > 0.12 && b.kr_lim < 0.16);
        CHECK(b.slope[0] > 2 && b.slope[1] > b.slope[0] && b.slope[2] > b.slope[1]);
        CHECK(b.kr_end > 0.4 && b.kr_end < 0.8 && b.p_end < 0.7 * b.p_lim);
        bc_fem_destroy(f);
    }
    if (csv)
        fclose(csv);
    double alpha, pre;
    fit_power(lp, lk, m, &alpha, &pre);
    fprintf(stderr,
            "  traced collapse, rising branch (kappa R in [1e-2, limit]): alpha = %.3f, "
            "prefactor %.3f (%d points); paper: 3.72 +- 0.07, 0.52\n",
            alpha, pre, m);
    CHECK(alpha > 2.5 && m >= 3 * 20);
}

/* Strain stiffening (Gent, Jm = 10, 20, 50) and Mooney-Rivlin (C10 = 0.4 G, C01 = 0.1 G)
 * on the h_f = 165 um section, traced to kappa R = 1, a stretch of 6 or p = P R / (G h_f)
 * = 3, whichever comes first (the paper's law reaches kappa R = 1 at p = 2.2 here). */
static void test_branch_models(void)
{
    double h = cast_profile(165e-6, &g_prof);
    FILE *csv = test_validation_csv("fem_branch_models.csv",
                                    "model,h_f_m,pressure_Pa,kappa_1_per_m,volume_m2,p_scaled,"
                                    "k_scaled,stretch_max,dP_dV");
    static bc_fem_point pts[800];
    const char *name[4] = {"gent_jm10", "gent_jm20", "gent_jm50", "mooney_rivlin_c01_0.1G"};
    const double jm[4] = {10, 20, 50, 0};
    summary b[4];
    for (int c = 0; c < 4; c++) {
        bc_fem_def d = bc_fem_def_default();
        d.shear_modulus = G_VPS16;
        d.model = c < 3 ? BC_FEM_GENT : BC_FEM_MOONEY_RIVLIN;
        d.jm = c < 3 ? jm[c] : 30;
        d.c10 = 0.4 * G_VPS16;
        d.c01 = 0.1 * G_VPS16;
        d.step_max = 0.05;
        d.trace_pressure_max = 3.0 * G_VPS16 * h / R_TUBE;
        bc_fem *f = NULL;
        CHECK_OK(bc_fem_create(&d, &g_prof, &f));
        int n = 0;
        bc_fem_stats st;
        CHECK_OK(bc_fem_trace(f, 1.0 / R_TUBE, 6.0, 800, pts, &n, &st));
        write_branch(csv, name[c], pts, n, h);
        summarise(pts, n, h, b + c);
        const summary *s = b + c;
        fprintf(stderr,
                "  %s: %d limit point(s), the first at p = %.3f; kappa R peaks at %.3f (p = %.3f); "
                "rising fit "
                "alpha = %.3f, C = %.3f (%d points); slopes at kappa R = 0.01, 0.03, 0.1: %.2f "
                "%.2f %.2f; end (%s) p = %.3f, kappa R = %.3f, stretch %.2f; %.3f s\n",
                name[c], s->limits, s->p_lim, s->kr_peak, s->p_peak, s->alpha, s->prefactor,
                s->fit_points, s->slope[0], s->slope[1], s->slope[2],
                st.stop == BC_FEM_STOP_PRESSURE  ? "p = 3"
                : st.stop == BC_FEM_STOP_STRETCH ? "stretch 6"
                                                 : "other",
                s->p_end, s->kr_end, s->s_end, st.time_s);
        /* none of them reaches kappa R = 1 */
        CHECK(st.stop == BC_FEM_STOP_PRESSURE || st.stop == BC_FEM_STOP_STRETCH);
        CHECK(s->kr_peak < 0.6);
        bc_fem_destroy(f);
    }
    if (csv)
        fclose(csv);
    /* Gent with Jm = 10, 20 and this Mooney-Rivlin keep P rising (no limit point) but
     * their curvature peaks at kappa R ~ 0.2-0.35 and then falls as the locked membrane
     * stops lengthening; Jm = 50 has a maximum and a minimum of P. */
    CHECK(b[0].limits == 0 && b[1].limits == 0 && b[3].limits == 0);
    CHECK(b[2].limits == 2);
    CHECK(b[0].kr_peak < b[1].kr_peak && b[1].kr_peak < b[2].kr_peak);
}

/* ---- 9. Materials, outline and errors ---------------------------------------------- */

static void test_models_agree(void)
{
    cast_profile(165e-6, &g_prof);
    double kap[3];
    for (int c = 0; c < 3; c++) {
        bc_fem_def d = bc_fem_def_default();
        d.shear_modulus = G_VPS16;
        d.elements_around = 8;
        d.model = c;
        d.c10 = G_VPS16 / 2;
        d.c01 = 0;
        d.jm = 1e9;
        bc_fem *f = NULL;
        CHECK_OK(bc_fem_create(&d, &g_prof, &f));
        bc_fem_point pt;
        CHECK_OK(bc_fem_solve(f, 1.9e4, &pt, NULL));
        kap[c] = pt.kappa;
        bc_fem_destroy(f);
    }
    CHECK_REL(kap[1], kap[0], 1e-12);
    CHECK_REL(kap[2], kap[0], 1e-7); /* Gent differs by O((I1 - 3) / Jm) */
}

/* Scaling R and G together leaves kappa R, lambda0 and stretch_max at P R / (G h_f)
 * unchanged: the solver works in scaled variables, so only the rounding of the inputs
 * differs. */
static void test_unit_invariance(void)
{
    cast_profile(165e-6, &g_prof);
    double sl = 2.385, sg = 3.17;
    g_prof2 = g_prof;
    g_prof2.radius *= sl;
    for (int i = 0; i < g_prof2.n; i++)
        g_prof2.h[i] *= sl, g_prof2.dh[i] *= sl;
    bc_fem_point a, b;
    for (int c = 0; c < 2; c++) {
        bc_fem_def d = bc_fem_def_default();
        d.shear_modulus = G_VPS16 * (c ? sg : 1);
        d.tolerance = 1e-12;
        bc_fem *f = NULL;
        CHECK_OK(bc_fem_create(&d, c ? &g_prof2 : &g_prof, &f));
        CHECK_OK(bc_fem_solve(f, 2.05e4 * (c ? sg : 1), c ? &b : &a, NULL));
        bc_fem_destroy(f);
    }
    CHECK_REL(b.kappa * g_prof2.radius, a.kappa * g_prof.radius, 1e-9);
    CHECK_REL(b.stretch_axial, a.stretch_axial, 1e-12);
    CHECK_REL(b.stretch_max, a.stretch_max, 1e-11);
    CHECK_REL(b.volume_per_length, a.volume_per_length * sl * sl, 1e-10);
    CHECK_REL(b.energy, a.energy * sg * sl * sl, 1e-9);
}

static void test_outline(void)
{
    cast_profile(165e-6, &g_prof);
    bc_fem *f = make(&g_prof, 6, 1, 1e-10);
    double x[64], y[64];
    int cnt = 0;
    CHECK_STATUS(bc_fem_deformed_outline(f, x, y, 10, &cnt), BC_ERR_INVALID);
    CHECK(cnt == 48);
    CHECK_MESSAGE("capacity = 10");
    CHECK_OK(bc_fem_deformed_outline(f, x, y, 64, &cnt));
    CHECK_ABS(x[0], 0.0, 0.0);
    CHECK_REL(y[0], R_TUBE, 1e-14);
    CHECK_ABS(x[24], 0.0, 0.0);
    CHECK_REL(y[24], R_TUBE - g_prof.h[0], 1e-12);
    double a = 0;
    for (int i = 0; i < 24; i++) {
        int j = (i + 1) % 24;
        a += 0.5 * (x[i] * y[j] - x[j] * y[i]);
    }
    CHECK(a > 0);
    CHECK_REL(a, BC_PI_TEST * R_TUBE * R_TUBE, 0.02);
    bc_fem_destroy(f);
}

static void test_errors(void)
{
    cast_profile(165e-6, &g_prof);
    bc_fem *f = NULL;
    bc_fem_def d = bc_fem_def_default();
    d.elements_around = 3;
    CHECK_STATUS(bc_fem_create(&d, &g_prof, &f), BC_ERR_INVALID);
    CHECK_MESSAGE("fem.elements_around = 3: must be in [4, 2048]");
    CHECK(f == NULL);
    d = bc_fem_def_default();
    d.shear_modulus = -2.385e5;
    CHECK_STATUS(bc_fem_create(&d, &g_prof, &f), BC_ERR_INVALID);
    CHECK_MESSAGE("fem.shear_modulus = -238500 Pa: must be finite and > 0");
    d = bc_fem_def_default();
    d.model = BC_FEM_MOONEY_RIVLIN;
    d.c10 = NAN;
    CHECK_STATUS(bc_fem_create(&d, &g_prof, &f), BC_ERR_INVALID);
    CHECK_MESSAGE("fem.c10 = nan Pa");
    d = bc_fem_def_default();
    d.model = BC_FEM_GENT;
    d.jm = 0;
    CHECK_STATUS(bc_fem_create(&d, &g_prof, &f), BC_ERR_INVALID);
    CHECK_MESSAGE("fem.jm = 0");
    d = bc_fem_def_default();
    d.model = 7;
    CHECK_STATUS(bc_fem_create(&d, &g_prof, &f), BC_ERR_INVALID);
    CHECK_MESSAGE("fem.model = 7");
    d = bc_fem_def_default();
    d.grading = NAN;
    CHECK_STATUS(bc_fem_create(&d, &g_prof, &f), BC_ERR_INVALID);
    CHECK_MESSAGE("fem.grading = nan: must be in [0, 3]");
    d = bc_fem_def_default();
    d.tolerance = 0;
    CHECK_STATUS(bc_fem_create(&d, &g_prof, &f), BC_ERR_INVALID);
    CHECK_MESSAGE("fem.tolerance = 0");
    d = bc_fem_def_default();
    d.kappa_fixed = 2.385 / R_TUBE;
    CHECK_STATUS(bc_fem_create(&d, &g_prof, &f), BC_ERR_INVALID);
    CHECK_MESSAGE("|kappa R| must be < 1");
    d = bc_fem_def_default();
    d.stretch_fixed = -1.1;
    CHECK_STATUS(bc_fem_create(&d, &g_prof, &f), BC_ERR_INVALID);
    CHECK_MESSAGE("fem.stretch_fixed = -1.1");

    /* A void that does not contain the axis: h >= R on some rays. */
    g_prof2 = g_prof;
    g_prof2.h[g_prof2.n - 1] = 1.02 * R_TUBE;
    d = bc_fem_def_default();
    CHECK_STATUS(bc_fem_create(&d, &g_prof2, &f), BC_ERR_INVALID);
    CHECK_MESSAGE("must contain the tube's axis");
    CHECK_STATUS(bc_fem_create(NULL, &g_prof, &f), BC_ERR_INVALID);
    CHECK_STATUS(bc_fem_create(&d, &g_prof, NULL), BC_ERR_INVALID);

    CHECK_OK(bc_fem_create(&d, &g_prof, &f));
    bc_fem_point pt;
    bc_fem_stats st;
    CHECK_STATUS(bc_fem_solve(f, NAN, &pt, &st), BC_ERR_INVALID);
    CHECK_MESSAGE("pressure = nan Pa: must be in [-1e+09, 1e+09] Pa");
    CHECK(st.status == BC_ERR_INVALID && isnan(st.limit_pressure));
    /* finite, but beyond what any elastomer holds */
    CHECK_STATUS(bc_fem_solve(f, 1e300, &pt, &st), BC_ERR_INVALID);
    CHECK_MESSAGE("pressure = 1e+300 Pa: must be in [-1e+09, 1e+09] Pa");
    int n = 0;
    CHECK_STATUS(bc_fem_sweep(f, -2.385e4, 10, &pt, &n, &st), BC_ERR_INVALID);
    CHECK_MESSAGE("p_max = -23850 Pa");
    CHECK_STATUS(bc_fem_sweep(f, 2.385e4, 0, &pt, &n, &st), BC_ERR_INVALID);
    CHECK_MESSAGE("points = 0");

    /* No convergence: too few iterations allowed; the last state and statistics come back. */
    bc_fem_destroy(f);
    d.max_steps = 3;
    CHECK_OK(bc_fem_create(&d, &g_prof, &f));
    CHECK_STATUS(bc_fem_solve(f, 2.2e4, &pt, &st), BC_ERR_NO_CONVERGENCE);
    CHECK_MESSAGE("fem: no convergence on the way to P = 22000 Pa: max_steps reached");
    CHECK(st.status == BC_ERR_NO_CONVERGENCE && st.iterations > 0 && st.time_s >= 0);
    CHECK(pt.pressure < 2.2e4 && pt.converged);
    bc_fem_destroy(f);
    bc_fem_destroy(NULL);
    bc_fem_reset(NULL);
}

static void test_branch_errors(void)
{
    cast_profile(165e-6, &g_prof);
    bc_fem_def d = bc_fem_def_default();
    bc_fem *f = NULL;
    d.natural_threshold = 1.5;
    CHECK_STATUS(bc_fem_create(&d, &g_prof, &f), BC_ERR_INVALID);
    CHECK_MESSAGE("fem.natural_threshold = 1.5: must be in (0, 1)");
    d.natural_threshold = NAN;
    CHECK_STATUS(bc_fem_create(&d, &g_prof, &f), BC_ERR_INVALID);
    CHECK_MESSAGE("fem.natural_threshold = nan");
    d = bc_fem_def_default();
    d.trace_pressure_max = -2.385e4;
    CHECK_STATUS(bc_fem_create(&d, &g_prof, &f), BC_ERR_INVALID);
    CHECK_MESSAGE("fem.trace_pressure_max = -23850 Pa: must be finite and > 0");
    CHECK(f == NULL);

    d = bc_fem_def_default();
    d.elements_around = 8;
    CHECK_OK(bc_fem_create(&d, &g_prof, &f));
    bc_fem_point pt, pts[8];
    bc_fem_stats st;
    int n = 7;
    CHECK_STATUS(bc_fem_solve_volume(NULL, 1e-5, &pt, &st), BC_ERR_INVALID);
    CHECK(st.status == BC_ERR_INVALID && st.iterations == 0 && isnan(st.residual));
    CHECK_STATUS(bc_fem_solve_volume(f, NAN, &pt, &st), BC_ERR_INVALID);
    CHECK_MESSAGE("volume_per_length = nan m^2: must be finite and > 0");
    CHECK_STATUS(bc_fem_solve_volume(f, -2.385e-6, &pt, NULL), BC_ERR_INVALID);
    CHECK_MESSAGE("volume_per_length = -2.385e-06 m^2");
    CHECK_STATUS(bc_fem_trace(f, 1e3, NAN, 8, NULL, &n, &st), BC_ERR_INVALID);
    CHECK(st.status == BC_ERR_INVALID && st.stop == BC_FEM_STOP_NONE);
    CHECK_STATUS(bc_fem_trace(f, 1e3, NAN, 8, pts, NULL, &st), BC_ERR_INVALID);
    CHECK_STATUS(bc_fem_trace(f, 1e3, NAN, 1, pts, &n, &st), BC_ERR_INVALID);
    CHECK_MESSAGE("max_points = 1: must be in [2, 1000000]");
    CHECK(n == 0);
    CHECK_STATUS(bc_fem_trace(f, -2.385, NAN, 8, pts, &n, &st), BC_ERR_INVALID);
    CHECK_MESSAGE("kappa_max = -2.385 1/m: must be finite and > 0");
    CHECK_STATUS(bc_fem_trace(f, 1e3, 0.95, 8, pts, &n, &st), BC_ERR_INVALID);
    CHECK_MESSAGE("stretch_limit = 0.95: must be > 1, or NaN for none");
    CHECK_STATUS(bc_fem_trace(f, 1e3, -INFINITY, 8, pts, &n, &st), BC_ERR_INVALID);

    /* max_points ends a trace: the reference state and one step */
    CHECK_OK(bc_fem_trace(f, NAN, NAN, 2, pts, &n, &st));
    CHECK(n == 2 && st.stop == BC_FEM_STOP_POINTS && st.steps == 1 && isnan(st.limit_pressure));
    CHECK(pts[1].pressure > 0 && pts[1].converged);
    bc_fem_current(f, &pt);
    CHECK(pt.pressure == pts[1].pressure && pt.kappa == pts[1].kappa);
    bc_fem_destroy(f);

    /* A prescribed curvature: kappa_max is meaningless. */
    d.kappa_fixed = 0.0;
    CHECK_OK(bc_fem_create(&d, &g_prof, &f));
    CHECK_STATUS(bc_fem_trace(f, 1e3, NAN, 8, pts, &n, &st), BC_ERR_INVALID);
    CHECK_MESSAGE("must be NaN when the curvature is prescribed");
    bc_fem_destroy(f);

    /* No convergence: too few steps; the points so far and the statistics come back. */
    d = bc_fem_def_default();
    d.elements_around = 8;
    d.max_steps = 3;
    CHECK_OK(bc_fem_create(&d, &g_prof, &f));
    CHECK_STATUS(bc_fem_trace(f, 1.0 / R_TUBE, NAN, 8, pts, &n, &st), BC_ERR_NO_CONVERGENCE);
    CHECK_MESSAGE("fem trace: max_steps reached");
    CHECK(n == 4 && st.status == BC_ERR_NO_CONVERGENCE && st.stop == BC_FEM_STOP_NONE &&
          st.iterations > 0 && st.steps == 3);
    bc_fem_reset(f);
    CHECK_STATUS(bc_fem_solve_volume(f, 1e-4, &pt, &st), BC_ERR_NO_CONVERGENCE);
    CHECK_MESSAGE("fem: no convergence on the way to V = 0.0001 m^2: max_steps reached");
    CHECK(st.status == BC_ERR_NO_CONVERGENCE && st.steps == 3 && pt.converged);
    CHECK(pt.volume_per_length < 1e-4 && pt.pressure > 0);
    bc_fem_destroy(f);
}

int main(void)
{
    gsl_set_error_handler_off();
    RUN(test_annulus_never_bends);
    RUN(test_annulus_rivlin);
    RUN(test_lame_small_pressure);
    RUN(test_pure_bending_beam);
    RUN(test_linear_pressure_does_not_bend);
    RUN(test_patch_homogeneous_stretch);
    RUN(test_consistent_tangent);
    RUN(test_mesh_convergence_cast);
    RUN(test_thin_tube_limit_point);
    RUN(test_energy_stationary);
    RUN(test_repeat_bitwise);
    RUN(test_collapse);
    RUN(test_volume_control_matches_pressure);
    RUN(test_trace_through_limit);
    RUN(test_thin_tube_branch_rivlin);
    RUN(test_energy_stationary_post_limit);
    RUN(test_branch_collapse);
    RUN(test_branch_models);
    RUN(test_models_agree);
    RUN(test_unit_invariance);
    RUN(test_outline);
    RUN(test_errors);
    RUN(test_branch_errors);
    return test_summary();
}
