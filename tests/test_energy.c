/* The energy model of inflation (energy.h). Validation against closed forms: the section
 * integrals of an annulus; the exact gradient and Hessian against finite differences and
 * the stationarity of Pi at the solution; the small-pressure limits (linear for the rigid
 * arc, from its 3 x 3 linearisation; quadratic for the incompressible bulge, with no axial
 * strain to first order: Lame with nu = 1/2); the thin-membrane limit h/R -> 0 against the
 * closed-form leading order, at first order in h/R; the limit point against an independent
 * parametrisation of the branch, and below the plane-strain arc's bound pi R/(r_m psi_m)
 * (that arc has no maximum); exact independence of G and unit invariance; convergence in
 * the number of segments (second order). Then the paper's actuators (VPS-16, R = 1.6 mm,
 * h_f = 130, 165, 273 um): the fitted exponent and prefactor against the scaling law
 * (printed, and written to energy_vs_scaling.csv), with only what the physics guarantees
 * asserted. Every error path. */
#include "bubblecast/cast.h"
#include "bubblecast/energy.h"
#include "bubblecast/inflate.h"
#include "bubblecast/section.h"

#include "test.h"

static const double PI = BC_PI_TEST;
static const double G_VPS16 = 172e3;

static bc_cast_result g_cast;
static bc_profile g_paper[3];
static const double g_hf[3] = {130e-6, 165e-6, 273e-6};
static bc_energy_point g_pts[2048];
/* The variants with their natural membrane edges: the simple arc on the cast's psi*. */
static const int g_variants[3] = {BC_ENERGY_BULGE, BC_ENERGY_ARC, BC_ENERGY_BULGE_RIGID};
static const int g_edges[3] = {BC_ENERGY_EDGE_THICKNESS, BC_ENERGY_EDGE_CAST,
                               BC_ENERGY_EDGE_THICKNESS};

/* The wall h_f for psi <= psi_m, rising smoothly (cubic) to hb over 0.05 rad: a uniform
 * membrane on a thick base. */
static void step_profile(double R, double hf, double psi_m, double hb, bc_profile *p)
{
    static double psi[400], h[400];
    int n = 0;
    for (int i = 0; i <= 40; i++, n++) {
        psi[n] = psi_m * i / 40;
        h[n] = hf;
    }
    for (int i = 1; i <= 300; i++, n++) {
        double t = psi_m + (PI - psi_m) * i / 300.0, u = (t - psi_m) / 0.05;
        psi[n] = t;
        h[n] = u >= 1 ? hb : hf + (hb - hf) * u * u * (3 - 2 * u);
    }
    psi[n - 1] = PI;
    CHECK_OK(bc_profile_from_samples(R, psi, h, n, p));
}

/* The paper's actuators: VPS-16, R = 1.6 mm, the cast's default Ca (h_i = 0.33 R) and the
 * waiting time that drains the apex to h_f. */
static void paper_profile(double hf, bc_profile *p)
{
    bc_cast_def d = bc_cast_def_default();
    CHECK_OK(bc_material_find("VPS-16", &d.material));
    d.radius = 1.6e-3;
    double hi = bc_cast_film_thickness(d.radius, d.ca, d.beta), tw = 0;
    CHECK_OK(bc_cast_wait_for_thickness(&d.material, d.radius, BC_GRAVITY, hf, hi, &tw));
    d.wait_time = tw;
    d.inject_time = NAN;
    CHECK_OK(bc_cast_run(&d, &g_cast));
    CHECK_OK(bc_cast_profile(&g_cast, 721, p));
    CHECK_REL(p->h[0], hf, 1e-6);
}

/* theta / sin(theta) = q by bisection, independent of the library. */
static double theta_of(double q)
{
    double lo = 1e-9, hi = PI - 1e-12;
    for (int i = 0; i < 200; i++) {
        double t = 0.5 * (lo + hi);
        if (t / sin(t) < q)
            lo = t;
        else
            hi = t;
    }
    return 0.5 * (lo + hi);
}

/* Plane-strain neo-Hookean arc of mid-surface radius rm, half-angle psi, on a fixed chord:
 * P R / (G h) = (R / r) (lambda - lambda^-3), r = rm sin(psi) / sin(theta),
 * lambda = theta sin(psi) / (psi sin(theta)); it rises monotonically with theta. */
static double arc_p(double R, double rm, double psi, double theta)
{
    double lam = theta * sin(psi) / (psi * sin(theta));
    double r = rm * sin(psi) / sin(theta);
    return R / r * (lam - 1 / (lam * lam * lam));
}

/* lambda of that arc at the scaled pressure p, by bisection in theta. */
static double arc_lambda(double R, double rm, double psi, double p, double *theta)
{
    double lo = psi, hi = PI - 1e-9;
    for (int i = 0; i < 200; i++) {
        double t = 0.5 * (lo + hi);
        if (arc_p(R, rm, psi, t) < p)
            lo = t;
        else
            hi = t;
    }
    *theta = 0.5 * (lo + hi);
    return *theta * sin(psi) / (psi * sin(*theta));
}

static bc_energy_def def_of(int variant, int edge)
{
    bc_energy_def d = bc_energy_def_default();
    d.variant = variant;
    d.edge = edge;
    return d;
}

/* k = kappa R^2 / h_f at the scaled pressure p. */
static double k_at(const bc_energy_model *m, double G, double p, bc_energy_point *pt)
{
    bc_energy_point q;
    if (!pt)
        pt = &q;
    CHECK_OK(bc_energy_model_curvature(m, G, p * G * m->membrane_thickness / m->radius, pt));
    return pt->kappa * m->radius * m->radius / m->membrane_thickness;
}

static void test_defaults(void)
{
    bc_energy_def d = bc_energy_def_default();
    CHECK(d.variant == BC_ENERGY_BULGE);
    CHECK(d.edge == BC_ENERGY_EDGE_THICKNESS);
    CHECK(d.edge_ratio == 3.0);
    CHECK(d.segments == 12);
    CHECK(d.tolerance == 1e-10);
    CHECK(d.max_iterations == 50);
}

/* Annulus of wall t, membrane |psi| < psi_m: the base is an annular sector, in closed form.
 * And the void of a cast profile against the polygon of the section module (second order in
 * the sample spacing). */
static void test_section_properties(void)
{
    const double R = 2.385e-3, t = 0.41e-3, psi_m = 0.9, r = R - t;
    bc_profile p;
    CHECK_OK(bc_profile_uniform(R, t, 181, &p));
    bc_energy_def d = def_of(BC_ENERGY_BULGE, BC_ENERGY_EDGE_ANGLE);
    d.edge_angle = psi_m;
    bc_energy_model m;
    CHECK_OK(bc_energy_prepare(&d, &p, &m));
    double ab = (PI - psi_m) * (R * R - r * r);
    double yb = -2.0 / 3.0 * (R * R * R - r * r * r) * sin(psi_m) / ab;
    double ib0 =
        0.5 * (R * R * R * R - r * r * r * r) * (0.5 * (PI - psi_m) - 0.25 * sin(2 * psi_m));
    CHECK_REL(m.base_area, ab, 1e-13);
    CHECK_REL(m.base_centroid_y, yb, 1e-12);
    CHECK_REL(m.base_second_moment, ib0 - ab * yb * yb, 1e-12);
    CHECK_REL(m.void_area, PI * r * r, 1e-13);
    CHECK_REL(m.void_first_moment, -PI * r * r * yb, 1e-12);
    double rm = R - 0.5 * t;
    CHECK_REL(m.membrane_length, 2 * rm * psi_m, 1e-13);
    CHECK_REL(m.chord_half_width, rm * sin(psi_m), 1e-13);
    CHECK_REL(m.chord_height, rm * cos(psi_m) - yb, 1e-12);
    CHECK(m.membrane_half_angle == psi_m);
    CHECK_REL(m.membrane_thickness, t, 1e-15);

    paper_profile(165e-6, &p);
    d = bc_energy_def_default();
    CHECK_OK(bc_energy_prepare(&d, &p, &m));
    static double x[2 * BC_SECTION_PROFILE_MAX], y[2 * BC_SECTION_PROFILE_MAX];
    int count = 0;
    CHECK_OK(bc_section_outline_from_profile(p.radius, p.psi, p.h, p.n, x, y,
                                             2 * BC_SECTION_PROFILE_MAX, &count));
    bc_section s;
    CHECK_OK(bc_section_from_outline(p.radius, x, y, count, &s));
    double spacing = PI / (p.n - 1);
    CHECK_REL(m.void_area, s.void_area, 2 * spacing * spacing);
    CHECK_REL(m.void_first_moment, s.void_area * (s.void_centroid_y - m.base_centroid_y),
              4 * spacing * spacing);
    /* the edge rule: h(psi_m) = 3 h(0) */
    CHECK_REL(bc_profile_thickness(&p, m.membrane_half_angle), 3 * p.h[0], 1e-12);
}

/* The exact gradient and Hessian against central differences of Pi and of the gradient,
 * at a state away from equilibrium, for the three variants. */
static void test_derivatives(void)
{
    bc_profile p;
    paper_profile(165e-6, &p);
    for (int v = 0; v < 3; v++) {
        bc_energy_def d = def_of(g_variants[v], g_edges[v]);
        bc_energy_model m;
        CHECK_OK(bc_energy_prepare(&d, &p, &m));
        int n = bc_energy_model_unknowns(&m);
        double P = 1.1 * G_VPS16 * m.membrane_thickness / m.radius;
        double x[BC_ENERGY_MAX_UNKNOWNS], g[BC_ENERGY_MAX_UNKNOWNS];
        double gp[BC_ENERGY_MAX_UNKNOWNS], gm[BC_ENERGY_MAX_UNKNOWNS];
        static double H[BC_ENERGY_MAX_UNKNOWNS * BC_ENERGY_MAX_UNKNOWNS];
        bc_energy_point pt;
        CHECK_OK(bc_energy_model_state(&m, G_VPS16, P, x, &pt));
        for (int j = 0; j < n; j++)
            x[j] *= 1.0 + 0.1 * (j % 3) - 0.07;
        double pi;
        CHECK_OK(bc_energy_model_potential(&m, G_VPS16, P, x, &pi, g, H));
        double gerr = 0, gscale = 0, herr = 0, hscale = 0;
        for (int j = 0; j < n; j++) {
            double h = j == n - 2 ? 1e-8 : 1e-6;
            double xp[BC_ENERGY_MAX_UNKNOWNS], xm[BC_ENERGY_MAX_UNKNOWNS], pp, pm;
            memcpy(xp, x, sizeof xp);
            memcpy(xm, x, sizeof xm);
            xp[j] += h;
            xm[j] -= h;
            CHECK_OK(bc_energy_model_potential(&m, G_VPS16, P, xp, &pp, gp, NULL));
            CHECK_OK(bc_energy_model_potential(&m, G_VPS16, P, xm, &pm, gm, NULL));
            gerr = fmax(gerr, fabs((pp - pm) / (2 * h) - g[j]));
            gscale = fmax(gscale, fabs(g[j]));
            for (int i = 0; i < n; i++) {
                herr = fmax(herr, fabs((gp[i] - gm[i]) / (2 * h) - H[i * n + j]));
                hscale = fmax(hscale, fabs(H[i * n + j]));
            }
        }
        fprintf(stderr, "  variant %d: gradient error %.1e of %.1e, Hessian %.1e of %.1e\n",
                g_variants[v], gerr, gscale, herr, hscale);
        CHECK(gerr <= 1e-6 * gscale);
        CHECK(herr <= 1e-6 * hscale);
    }
}

/* Pi is stationary at the solution (central differences of Pi vanish to the differencing
 * error, relative to the forces at the undeformed state), and a minimum along each axis. */
static void test_stationarity(void)
{
    bc_profile p;
    paper_profile(130e-6, &p);
    for (int v = 0; v < 3; v++) {
        bc_energy_model m;
        bc_energy_def d = def_of(g_variants[v], g_edges[v]);
        CHECK_OK(bc_energy_prepare(&d, &p, &m));
        int n = bc_energy_model_unknowns(&m);
        double P = 1.2385 * G_VPS16 * m.membrane_thickness / m.radius;
        double x[BC_ENERGY_MAX_UNKNOWNS], zero[BC_ENERGY_MAX_UNKNOWNS] = {0};
        bc_energy_point pt;
        CHECK_OK(bc_energy_model_state(&m, G_VPS16, P, x, &pt));
        CHECK(pt.converged == 1);
        CHECK(pt.residual <= 1e-7);
        double g0[BC_ENERGY_MAX_UNKNOWNS];
        CHECK_OK(bc_energy_model_potential(&m, G_VPS16, P, zero, NULL, g0, NULL));
        double scale = 0, worst = 0, pi0;
        for (int j = 0; j < n; j++)
            scale = fmax(scale, fabs(g0[j]));
        CHECK_OK(bc_energy_model_potential(&m, G_VPS16, P, x, &pi0, NULL, NULL));
        for (int j = 0; j < n; j++) {
            double h = 1e-5 * fmax(fabs(x[j]), 1e-3), pp, pm;
            double xp[BC_ENERGY_MAX_UNKNOWNS], xm[BC_ENERGY_MAX_UNKNOWNS];
            memcpy(xp, x, sizeof xp);
            memcpy(xm, x, sizeof xm);
            xp[j] += h;
            xm[j] -= h;
            CHECK_OK(bc_energy_model_potential(&m, G_VPS16, P, xp, &pp, NULL, NULL));
            CHECK_OK(bc_energy_model_potential(&m, G_VPS16, P, xm, &pm, NULL, NULL));
            worst = fmax(worst, fabs(pp - pm) / (2 * h));
            CHECK(pp > pi0 && pm > pi0);
        }
        fprintf(stderr, "  variant %d: |dPi/dx| at the solution %.1e, at x = 0 %.1e\n",
                g_variants[v], worst, scale);
        CHECK(worst <= 1e-6 * scale);
    }
}

/* The rigid arc responds linearly: x = (P/G) K^-1 f with, in units of R and G,
 * K = [[4v, 2v, 2v Ym], [2v, 3 A_b + 4v, 4v Ym], [2v Ym, 4v Ym, 3 I_b + 4v Ym^2]]
 * (W's Hessian at rest is 4, 2, 4; v = 2 h rm psi_m) and f = dV/dx = (L dA/dL, A_v, S_v),
 * so k/p -> (K^-1 f)_kappa. */
static void test_small_pressure_arc(void)
{
    bc_profile p;
    paper_profile(165e-6, &p);
    bc_energy_model m;
    bc_energy_def d = def_of(BC_ENERGY_ARC, BC_ENERGY_EDGE_CAST);
    CHECK_OK(bc_energy_prepare(&d, &p, &m));
    double R = m.radius, h = m.membrane_thickness / R, psi = m.membrane_half_angle;
    double rm = 1 - 0.5 * h, yb = m.base_centroid_y / R;
    double ab = m.base_area / (R * R), ib = m.base_second_moment / (R * R * R * R);
    double v = 2 * h * rm * psi, ym = rm * sin(psi) / psi - yb, L = rm * psi;
    double a = rm * sin(psi), dq = 1e-6;
    double th1 = theta_of((L + dq) / a), th0 = theta_of((L - dq) / a);
    double A1 = a * a * (th1 - sin(th1) * cos(th1)) / (sin(th1) * sin(th1));
    double A0 = a * a * (th0 - sin(th0) * cos(th0)) / (sin(th0) * sin(th0));
    double f[3] = {L * (A1 - A0) / (2 * dq), m.void_area / (R * R),
                   m.void_first_moment / (R * R * R)};
    double K[3][3] = {{4 * v, 2 * v, 2 * v * ym},
                      {2 * v, 3 * ab + 4 * v, 4 * v * ym},
                      {2 * v * ym, 4 * v * ym, 3 * ib + 4 * v * ym * ym}};
    /* Cramer's rule for the kappa component */
    double det = K[0][0] * (K[1][1] * K[2][2] - K[1][2] * K[2][1]) -
                 K[0][1] * (K[1][0] * K[2][2] - K[1][2] * K[2][0]) +
                 K[0][2] * (K[1][0] * K[2][1] - K[1][1] * K[2][0]);
    double detk = K[0][0] * (K[1][1] * f[2] - f[1] * K[2][1]) -
                  K[0][1] * (K[1][0] * f[2] - f[1] * K[2][0]) +
                  f[0] * (K[1][0] * K[2][1] - K[1][1] * K[2][0]);
    double c1 = detk / det;
    /* k/p = c1 + O(p): Richardson's extrapolation from p and 2p removes the O(p) term */
    double p1 = 1e-5, e1[3], ps[3] = {1e-4, 2e-4, 4e-4};
    double r1 = k_at(&m, G_VPS16, p1, NULL) / p1, r2 = k_at(&m, G_VPS16, 2 * p1, NULL) / (2 * p1);
    fprintf(stderr, "  arc: k/p -> %.8f (linearisation %.8f)\n", 2 * r1 - r2, c1);
    CHECK_REL(2 * r1 - r2, c1, 1e-6);
    for (int i = 0; i < 3; i++)
        e1[i] = fabs(k_at(&m, G_VPS16, ps[i], NULL) / ps[i] - c1);
    CHECK_ORDER(ps, e1, 3, 1.0, 0.05);
}

/* The incompressible bulge: no first-order bending and no first-order axial strain (Lame,
 * nu = 1/2); k ~ c2 p^2 with c2 = rm^2 Y0 / (24 I_b) as h/R -> 0, Y0 = 2 rm psi_m Ym. */
static void test_small_pressure_bulge(void)
{
    bc_profile p;
    paper_profile(165e-6, &p);
    bc_energy_model m;
    bc_energy_def d = bc_energy_def_default();
    CHECK_OK(bc_energy_prepare(&d, &p, &m));
    double ps[3] = {1e-3, 2e-3, 4e-3}, k[3], e[3];
    for (int i = 0; i < 3; i++) {
        bc_energy_point pt;
        k[i] = k_at(&m, G_VPS16, ps[i], &pt);
        e[i] = pt.axial_strain;
        CHECK(k[i] > 0 && e[i] > 0);
    }
    CHECK_ORDER(ps, k, 3, 2.0, 0.02);
    CHECK_ORDER(ps, e, 3, 2.0, 0.02);

    const double R = 2.385e-3, psi_m = 1.2;
    double hf = 1e-4 * R;
    step_profile(R, hf, psi_m, 0.45 * R, &p);
    d.edge = BC_ENERGY_EDGE_ANGLE;
    d.edge_angle = psi_m;
    CHECK_OK(bc_energy_prepare(&d, &p, &m));
    double rm = 1 - 0.5 * hf / R, yb = m.base_centroid_y / R;
    double ib = m.base_second_moment / (R * R * R * R);
    double y0 = 2 * rm * psi_m * (rm * sin(psi_m) / psi_m - yb);
    double c2 = rm * rm * y0 / (24 * ib), pp = 1e-3;
    double kk = k_at(&m, G_VPS16, pp, NULL);
    fprintf(stderr, "  bulge: k/p^2 = %.6f at h/R = 1e-4, leading order %.6f\n", kk / (pp * pp),
            c2);
    CHECK_REL(kk / (pp * pp), c2, 5e-3);
}

/* The collapse: as h/R -> 0 at fixed p, k tends to the closed-form leading order, at first
 * order in h/R. Bulge: k0 = p r Y (lambda^2 - 1) / (6 I_b (lambda^2 + 1)); rigid arc:
 * k0 = [p S_v(lambda) - L_m Ym (1 - lambda^-2)] / (3 I_b), lengths in R, with the
 * plane-strain arc p = (lambda - lambda^-3) / r. */
static void test_leading_order(void)
{
    const double R = 2.385e-3, psi_m = 1.2;
    const int variants[2] = {BC_ENERGY_BULGE, BC_ENERGY_ARC};
    for (int v = 0; v < 2; v++)
        for (int ip = 0; ip < 2; ip++) {
            double pp = ip == 0 ? 0.5 : 1.0, eta[3] = {1e-2, 1e-3, 1e-4}, err[3];
            for (int i = 0; i < 3; i++) {
                double hf = eta[i] * R;
                bc_profile p;
                step_profile(R, hf, psi_m, 0.45 * R, &p);
                bc_energy_def d = def_of(variants[v], BC_ENERGY_EDGE_ANGLE);
                d.edge_angle = psi_m;
                bc_energy_model m;
                CHECK_OK(bc_energy_prepare(&d, &p, &m));
                double rm = 1 - 0.5 * eta[i], yb = m.base_centroid_y / R;
                double ib = m.base_second_moment / (R * R * R * R);
                double th, lam = arc_lambda(1.0, rm, psi_m, pp, &th);
                double r = rm * sin(psi_m) / sin(th), a = rm * sin(psi_m);
                double yc = rm * cos(psi_m) - yb, y0 = yc - r * cos(th);
                double k0;
                if (variants[v] == BC_ENERGY_BULGE) {
                    double Y = 2 * r * th * (y0 + r * sin(th) / th);
                    k0 = pp * r * Y * (lam * lam - 1) / (6 * ib * (lam * lam + 1));
                } else {
                    double A = r * r * (th - sin(th) * cos(th));
                    double A0 = rm * rm * (psi_m - sin(psi_m) * cos(psi_m));
                    double S = 2.0 / 3 * a * a * a + A * y0;
                    double S0 = 2.0 / 3 * a * a * a + A0 * (yc - rm * cos(psi_m));
                    double sv = m.void_first_moment / (R * R * R) + S - S0;
                    double ym = rm * sin(psi_m) / psi_m - yb;
                    k0 = (pp * sv - 2 * rm * psi_m * ym * (1 - 1 / (lam * lam))) / (3 * ib);
                }
                double k = k_at(&m, G_VPS16, pp, NULL);
                err[i] = fabs(k - k0) / k0;
                if (i == 2)
                    fprintf(stderr, "  variant %d, p = %.1f: k0 = %.6f, k = %.6f at h/R = 1e-4\n",
                            variants[v], pp, k0, k);
            }
            CHECK_ORDER(eta, err, 3, 1.0, 0.3);
            CHECK(err[2] < 1e-2);
        }
}

/* k(p) does not depend on G, exactly; a consistent change of units leaves kappa R, the
 * stretches and the strain unchanged. */
static void test_invariance(void)
{
    bc_profile p, q;
    paper_profile(165e-6, &p);
    bc_energy_model m, mq;
    bc_energy_def d = bc_energy_def_default();
    CHECK_OK(bc_energy_prepare(&d, &p, &m));
    bc_energy_point a, b;
    double P = 1.1 * G_VPS16 * m.membrane_thickness / m.radius;
    CHECK_OK(bc_energy_model_curvature(&m, G_VPS16, P, &a));
    double G2 = 2.385e6;
    CHECK_OK(bc_energy_model_curvature(&m, G2, P * G2 / G_VPS16, &b));
    CHECK_REL(b.kappa, a.kappa, 1e-12);
    CHECK_REL(b.hoop_stretch, a.hoop_stretch, 1e-13);

    const double s = 2.385, t = 0.0413;
    static double psi[BC_SECTION_PROFILE_MAX], h[BC_SECTION_PROFILE_MAX];
    for (int i = 0; i < p.n; i++) {
        psi[i] = p.psi[i];
        h[i] = p.h[i] * s;
    }
    CHECK_OK(bc_profile_from_samples(p.radius * s, psi, h, p.n, &q));
    CHECK_OK(bc_energy_prepare(&d, &q, &mq));
    CHECK_OK(bc_energy_model_curvature(&mq, G_VPS16 * t, P * t, &b));
    CHECK_REL(b.kappa * mq.radius, a.kappa * m.radius, 1e-11);
    CHECK_REL(b.hoop_stretch, a.hoop_stretch, 1e-12);
    CHECK_REL(b.axial_strain, a.axial_strain, 1e-10);
    CHECK_REL(b.membrane_stretch_max, a.membrane_stretch_max, 1e-12);
    CHECK_REL(mq.base_second_moment, m.base_second_moment * s * s * s * s, 1e-13);

    bc_energy_point lim_a, lim_b;
    CHECK_OK(bc_energy_model_limit(&m, G_VPS16, &lim_a));
    CHECK_OK(bc_energy_model_limit(&mq, G_VPS16 * t, &lim_b));
    CHECK_REL(lim_b.pressure, lim_a.pressure * t, 1e-9);
}

/* The rigid arc's branch parametrised by its hoop strain a: for fixed a, the gradient is
 * affine in P, so the a-equation gives P and Newton on (eps, kappa) the rest (central
 * differences of the library's gradient). The maximum of P(a) by golden section is the
 * limit point, found independently of the library's continuation. */
static double branch_pressure(const bc_energy_model *m, double a, double *ek)
{
    double x[3] = {a, ek[0], ek[1]}, P = 0;
    for (int it = 0; it < 60; it++) {
        double r[2], J[2][2];
        for (int c = -1; c < 2; c++) {
            double xx[3] = {x[0], x[1], x[2]}, g0[3], g1[3];
            int j = c < 0 ? 0 : c;
            double h = c < 0 ? 0 : 1e-7 * fmax(fabs(x[j + 1]), 1e-4);
            xx[j + 1] += h;
            CHECK_OK(bc_energy_model_potential(m, G_VPS16, 0, xx, NULL, g0, NULL));
            CHECK_OK(bc_energy_model_potential(m, G_VPS16, 1, xx, NULL, g1, NULL));
            double Pc = -g0[0] / (g1[0] - g0[0]);
            double rc[2] = {g0[1] + Pc * (g1[1] - g0[1]), g0[2] + Pc * (g1[2] - g0[2])};
            if (c < 0) {
                r[0] = rc[0];
                r[1] = rc[1];
                P = Pc;
            } else {
                J[0][j] = (rc[0] - r[0]) / h;
                J[1][j] = (rc[1] - r[1]) / h;
            }
        }
        double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
        double de = -(r[0] * J[1][1] - r[1] * J[0][1]) / det;
        double dk = -(J[0][0] * r[1] - J[1][0] * r[0]) / det;
        x[1] += de;
        x[2] += dk;
        if (fabs(de) <= 1e-14 * fabs(x[1]) && fabs(dk) <= 1e-14 * fabs(x[2]))
            break;
    }
    ek[0] = x[1];
    ek[1] = x[2];
    return P;
}

static void test_limit_point_branch(void)
{
    bc_energy_model m;
    bc_energy_def d = def_of(BC_ENERGY_ARC, BC_ENERGY_EDGE_CAST);
    CHECK_OK(bc_energy_prepare(&d, &g_paper[1], &m));
    bc_energy_point lp;
    CHECK_OK(bc_energy_model_limit(&m, G_VPS16, &lp));
    double ek[2] = {0, 0}, best = 0, a_best = 0;
    for (double a = 0.05; a < 1.5; a += 0.05) {
        double P = branch_pressure(&m, a, ek);
        if (P > best) {
            best = P;
            a_best = a;
        }
    }
    double lo = a_best - 0.05, hi = a_best + 0.05, gr = 0.5 * (sqrt(5.0) - 1);
    for (int i = 0; i < 60; i++) {
        double c = hi - gr * (hi - lo), e = lo + gr * (hi - lo);
        double ec[2] = {ek[0], ek[1]}, ee[2] = {ek[0], ek[1]};
        if (branch_pressure(&m, c, ec) > branch_pressure(&m, e, ee))
            hi = e;
        else
            lo = c;
    }
    double a_max = 0.5 * (lo + hi), P_max = branch_pressure(&m, a_max, ek);
    fprintf(stderr, "  arc: limit %.8f Pa at lambda %.6f (by hoop stretch: %.8f Pa at %.6f)\n",
            lp.pressure, lp.hoop_stretch, P_max, 1 + a_max);
    CHECK_REL(lp.pressure, P_max, 1e-9);
    CHECK_REL(lp.hoop_stretch, 1 + a_max, 1e-4);
}

/* The plane-strain neo-Hookean arc on a fixed chord has no pressure maximum: P R/(G h)
 * rises monotonically to pi R / (r_m psi_m) as lambda -> infinity (a closed form). The
 * limit point is the coupling of bending and membrane thinning, an effect of finite h/R: it
 * stays below that bound and moves up towards it as h/R -> 0. */
static void test_limit_point_thin(void)
{
    const double R = 2.385e-3;
    for (int v = 0; v < 2; v++)
        for (int ia = 0; ia < 2; ia++) {
            double psi_m = ia == 0 ? 0.7 : 1.0, previous = 0;
            for (double eta = 1e-1; eta > 0.9e-4; eta /= 10) {
                double hf = eta * R, rm = R - 0.5 * hf;
                bc_profile p;
                step_profile(R, hf, psi_m, 0.45 * R, &p);
                bc_energy_def d =
                    def_of(v == 0 ? BC_ENERGY_BULGE : BC_ENERGY_ARC, BC_ENERGY_EDGE_ANGLE);
                d.edge_angle = psi_m;
                bc_energy_model m;
                CHECK_OK(bc_energy_prepare(&d, &p, &m));
                bc_energy_point lp;
                CHECK_OK(bc_energy_model_limit(&m, G_VPS16, &lp));
                double pl = lp.pressure * R / (G_VPS16 * hf), bound = PI * R / (rm * psi_m);
                double th = theta_of(lp.hoop_stretch * psi_m / sin(psi_m));
                CHECK(pl < bound);
                CHECK(pl > previous);
                CHECK(arc_p(R, rm, psi_m, th) < bound);
                previous = pl;
                if (eta < 2e-4)
                    fprintf(stderr,
                            "  variant %d, psi_m = %.1f, h/R = 1e-4: limit p = %.4f, bound %.4f\n",
                            v == 0 ? BC_ENERGY_BULGE : BC_ENERGY_ARC, psi_m, pl, bound);
            }
            CHECK(previous > 0.8 * PI / psi_m);
        }
}

/* The limit point is reported cleanly: by the sweep (BC_LIMIT_POINT, the last point flagged
 * and equal to bc_energy_model_limit's) and by a single solve above it. */
static void test_limit_point_reporting(void)
{
    bc_profile p;
    paper_profile(130e-6, &p);
    bc_energy_model m;
    bc_energy_def d = bc_energy_def_default();
    CHECK_OK(bc_energy_prepare(&d, &p, &m));
    bc_energy_point lp, pt;
    CHECK_OK(bc_energy_model_limit(&m, G_VPS16, &lp));
    int count = 0;
    CHECK_STATUS(bc_energy_model_sweep(&m, G_VPS16, 1.7 * lp.pressure, 100, g_pts, &count),
                 BC_LIMIT_POINT);
    CHECK_MESSAGE("limit point");
    CHECK(count > 55 && count <= 60);
    bc_energy_point *last = &g_pts[count - 1];
    CHECK(last->limit_point == 1 && last->converged == 1);
    CHECK_REL(last->pressure, lp.pressure, 1e-9);
    CHECK_REL(last->kappa, lp.kappa, 1e-4);
    for (int i = 1; i < count; i++) {
        CHECK(g_pts[i].pressure > g_pts[i - 1].pressure);
        CHECK(g_pts[i].kappa > g_pts[i - 1].kappa);
        CHECK(g_pts[i].hoop_stretch > g_pts[i - 1].hoop_stretch);
        CHECK(g_pts[i].limit_point == (i == count - 1));
    }
    CHECK_STATUS(bc_energy_model_curvature(&m, G_VPS16, 1.5 * lp.pressure, &pt), BC_LIMIT_POINT);
    CHECK_MESSAGE("above the limit pressure");
    CHECK(pt.limit_point == 1);
    CHECK_REL(pt.pressure, lp.pressure, 1e-9);
    CHECK_OK(bc_energy_model_curvature(&m, G_VPS16, 0.999 * lp.pressure, &pt));
    CHECK(pt.limit_point == 0 && pt.converged == 1);
    CHECK(pt.hoop_stretch < lp.hoop_stretch && pt.kappa < lp.kappa);
    CHECK_OK(bc_energy_model_curvature(&m, G_VPS16, 0.0, &pt));
    CHECK(pt.kappa == 0 && pt.hoop_stretch == 1 && pt.membrane_stretch_max == 1);
}

/* Volume control (a syringe pump): P is the multiplier of the void volume. Below the limit
 * point the state at a given V is the state at the P that gives that V, on each variant (the
 * rigid ones' V depends on eps and kappa too); dP/dV matches the difference of neighbouring
 * points; past the limit point, which only volume control reaches, the neo-Hookean membrane's
 * P falls as V grows (the balloon's instability: the thinning membrane holds less) while
 * kappa keeps rising, and those states are unstable under pressure control. */
static void test_volume_control(void)
{
    bc_profile p;
    paper_profile(130e-6, &p);
    for (int v = 0; v < 3; v++) {
        bc_energy_def d = def_of(g_variants[v], g_edges[v]);
        bc_energy_model m;
        CHECK_OK(bc_energy_prepare(&d, &p, &m));
        bc_energy_point lp, pt, q;
        CHECK_OK(bc_energy_model_limit(&m, G_VPS16, &lp));
        CHECK(lp.volume_ratio > 1 && lp.dp_dv == 0 && lp.stable_pressure == 0);
        CHECK_OK(bc_energy_model_curvature(&m, G_VPS16, 0.0, &pt));
        CHECK(pt.volume == m.void_area && pt.volume_ratio == 1 && pt.dp_dv > 0);
        CHECK_OK(bc_energy_model_at_volume(&m, G_VPS16, 1.0, &q));
        CHECK(q.pressure == 0 && q.kappa == 0 && q.converged == 1);
        CHECK_REL(q.dp_dv, pt.dp_dv, 1e-12);
        const double f[3] = {0.2385, 0.8, 0.99};
        double worst = 0;
        for (int i = 0; i < 3; i++) {
            CHECK_OK(bc_energy_model_curvature(&m, G_VPS16, f[i] * lp.pressure, &pt));
            CHECK_OK(bc_energy_model_at_volume(&m, G_VPS16, pt.volume_ratio, &q));
            CHECK_REL(q.pressure, pt.pressure, 1e-9);
            CHECK_REL(q.kappa, pt.kappa, 1e-9);
            CHECK_REL(q.hoop_stretch, pt.hoop_stretch, 1e-9);
            CHECK_REL(q.volume, pt.volume, 1e-12);
            CHECK_REL(q.dp_dv, pt.dp_dv, 1e-6);
            CHECK(q.stable_pressure == 1 && pt.stable_pressure == 1 && q.dp_dv > 0);
            worst =
                fmax(worst, fmax(fabs(q.pressure / pt.pressure - 1), fabs(q.kappa / pt.kappa - 1)));
            bc_energy_point up, dn;
            double dP = 1e-5 * pt.pressure;
            CHECK_OK(bc_energy_model_curvature(&m, G_VPS16, pt.pressure + dP, &up));
            CHECK_OK(bc_energy_model_curvature(&m, G_VPS16, pt.pressure - dP, &dn));
            CHECK_REL(2 * dP / (up.volume - dn.volume), pt.dp_dv, 1e-4);
        }
        bc_energy_point past[3];
        const double g[3] = {1.05, 1.2, 1.5};
        for (int i = 0; i < 3; i++) {
            CHECK_OK(bc_energy_model_at_volume(&m, G_VPS16, g[i] * lp.volume_ratio, &past[i]));
            CHECK(past[i].pressure < (i ? past[i - 1].pressure : lp.pressure));
            CHECK(past[i].kappa > (i ? past[i - 1].kappa : lp.kappa));
            CHECK(past[i].dp_dv < 0 && past[i].stable_pressure == 0 && past[i].limit_point == 0);
            CHECK_REL(past[i].volume_ratio, g[i] * lp.volume_ratio, 1e-9);
        }
        fprintf(stderr,
                "  variant %d: volume against pressure control within %.1e; limit at V/V0 = "
                "%.4f, then P / P_limit = %.4f, %.4f, %.4f at 1.05, 1.2, 1.5 times its volume\n",
                g_variants[v], worst, lp.volume_ratio, past[0].pressure / lp.pressure,
                past[1].pressure / lp.pressure, past[2].pressure / lp.pressure);
    }
}

/* Midpoint segments: the curvature converges at second order in 1/N. */
static void test_segments(void)
{
    bc_profile p;
    paper_profile(165e-6, &p);
    bc_energy_def d = bc_energy_def_default();
    d.segments = 32;
    bc_energy_model m;
    CHECK_OK(bc_energy_prepare(&d, &p, &m));
    double ref = k_at(&m, G_VPS16, 1.0, NULL);
    double hs[3], err[3];
    for (int i = 0; i < 3; i++) {
        d.segments = 4 << i;
        CHECK_OK(bc_energy_prepare(&d, &p, &m));
        hs[i] = 1.0 / d.segments;
        err[i] = fabs(k_at(&m, G_VPS16, 1.0, NULL) - ref);
    }
    CHECK_ORDER(hs, err, 3, 2.0, 0.3);
    CHECK(err[2] / ref < 3e-3);
}

/* Least squares of ln k on ln p over the points with 1e-2 <= kappa R <= 1. */
static int fit_power(const bc_energy_point *pts, int count, double R, double hf, double *alpha,
                     double *prefactor)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    for (int i = 0; i < count; i++) {
        double kr = pts[i].kappa * R;
        if (!(kr >= 1e-2 && kr <= 1))
            continue;
        double x = log(pts[i].pressure * R / (G_VPS16 * hf)), y = log(kr * R / hf);
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
        n++;
    }
    *alpha = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    *prefactor = exp((sy - *alpha * sx) / n);
    return n;
}

/* The paper's actuators against its scaling law (Eq. 3, C = 0.52, alpha = 3.72 for
 * 1e-2 < kappa R < 1). The fitted alpha and C are printed, not asserted: the model's curve
 * ends at its limit point. Asserted: the curvature grows with the pressure on the stable
 * branch; the bulge's curvature is positive with a local exponent never below its onset
 * exponent 2; the arc's k(p = 1) lies between 0.2 and 0.6, a band around Eq. 3's 0.52 that
 * holds the arc's 0.53, 0.44, 0.24 (docs/models/inflate_energy.md, section 9). */
static void test_paper_actuators(void)
{
    FILE *csv = test_validation_csv("energy_vs_scaling.csv",
                                    "variant,h_f_m,pressure_Pa,kappa_1_per_m,p_scaled,k_scaled,"
                                    "k_scaling_law");
    bc_scaling_law law = bc_scaling_law_default();
    const char *names[2] = {"bulge", "arc"};
    const int variants[2] = {BC_ENERGY_BULGE, BC_ENERGY_ARC};
    const int edges[2] = {BC_ENERGY_EDGE_THICKNESS, BC_ENERGY_EDGE_CAST};
    for (int v = 0; v < 2; v++) {
        double k1[3];
        for (int j = 0; j < 3; j++) {
            bc_energy_model m;
            bc_energy_def d = def_of(variants[v], edges[v]);
            CHECK_OK(bc_energy_prepare(&d, &g_paper[j], &m));
            double R = m.radius, hf = m.membrane_thickness;
            bc_energy_point lp;
            CHECK_OK(bc_energy_model_limit(&m, G_VPS16, &lp));
            int count = 0;
            int s = bc_energy_model_sweep(&m, G_VPS16, lp.pressure, 400, g_pts, &count);
            CHECK(s == BC_OK || s == BC_LIMIT_POINT);
            CHECK(count >= 399);
            double alpha, C;
            int n = fit_power(g_pts, count, R, hf, &alpha, &C);
            k1[j] = k_at(&m, G_VPS16, 1.0, NULL);
            fprintf(stderr,
                    "  %-5s h_f = %3.0f um, psi_m = %5.1f deg: alpha = %.2f, C = %.3f (%d points, "
                    "kappa R <= %.3f); limit p = %.3f; k(p = 1) = %.3f (law 0.52)\n",
                    names[v], hf * 1e6, m.membrane_half_angle * 180 / PI, alpha, C, n, lp.kappa * R,
                    lp.pressure * R / (G_VPS16 * hf), k1[j]);
            double low = 1e9;
            for (int i = 0; i < count; i++) {
                double ps = g_pts[i].pressure * R / (G_VPS16 * hf);
                double ks = g_pts[i].kappa * R * R / hf, kl = NAN;
                bc_scaling_curvature(&law, g_pts[i].pressure, R, G_VPS16, hf, &kl, NULL);
                if (csv)
                    fprintf(csv, "%s,%.6e,%.10e,%.10e,%.10e,%.10e,%.10e\n", names[v], hf,
                            g_pts[i].pressure, g_pts[i].kappa, ps, ks, kl * R * R / hf);
                if (i > 0 && variants[v] == BC_ENERGY_BULGE)
                    CHECK(g_pts[i].kappa > g_pts[i - 1].kappa);
                if (i > 0 && i < count - 1 && variants[v] == BC_ENERGY_BULGE) {
                    double le = log(g_pts[i + 1].kappa / g_pts[i - 1].kappa) /
                                log(g_pts[i + 1].pressure / g_pts[i - 1].pressure);
                    low = fmin(low, le);
                }
            }
            if (variants[v] == BC_ENERGY_BULGE) {
                CHECK(g_pts[0].kappa > 0);
                CHECK(low >= 1.99);
                CHECK(alpha > 2);
            }
        }
        fprintf(stderr, "  %-5s k(p = 1) over the three h_f: %.3f, %.3f, %.3f\n", names[v], k1[0],
                k1[1], k1[2]);
        if (variants[v] == BC_ENERGY_ARC)
            for (int j = 0; j < 3; j++)
                CHECK(k1[j] > 0.2 && k1[j] < 0.6);
    }
    if (csv)
        fclose(csv);
}

static void test_errors(void)
{
    bc_profile p, u;
    paper_profile(165e-6, &p);
    CHECK_OK(bc_profile_uniform(2.385e-3, 0.3e-3, 91, &u));
    bc_energy_model m;
    bc_energy_def d = bc_energy_def_default();
    bc_energy_point pt;
    int count = 7;

    CHECK_STATUS(bc_energy_prepare(NULL, &p, &m), BC_ERR_INVALID);
    CHECK_MESSAGE("definition is NULL");
    CHECK_STATUS(bc_energy_prepare(&d, &p, NULL), BC_ERR_INVALID);
    CHECK_MESSAGE("output model is NULL");
    CHECK_STATUS(bc_energy_prepare(&d, NULL, &m), BC_ERR_INVALID);
    CHECK_MESSAGE("profile is NULL");
    d.variant = 7;
    CHECK_STATUS(bc_energy_prepare(&d, &p, &m), BC_ERR_INVALID);
    CHECK_MESSAGE("energy.variant = 7");
    d = bc_energy_def_default();
    d.edge = 9;
    CHECK_STATUS(bc_energy_prepare(&d, &p, &m), BC_ERR_INVALID);
    CHECK_MESSAGE("energy.edge = 9");
    d = bc_energy_def_default();
    d.edge_ratio = 0.5;
    CHECK_STATUS(bc_energy_prepare(&d, &p, &m), BC_ERR_INVALID);
    CHECK_MESSAGE("energy.edge_ratio = 0.5");
    d = bc_energy_def_default();
    d.edge = BC_ENERGY_EDGE_ANGLE;
    CHECK_STATUS(bc_energy_prepare(&d, &p, &m), BC_ERR_INVALID);
    CHECK_MESSAGE("energy.edge_angle = nan rad");
    d.edge_angle = 2.385;
    CHECK_STATUS(bc_energy_prepare(&d, &p, &m), BC_ERR_INVALID);
    CHECK_MESSAGE("energy.edge_angle = 2.385 rad: must be in (0, 2.35619");
    d = bc_energy_def_default();
    d.segments = 33;
    CHECK_STATUS(bc_energy_prepare(&d, &p, &m), BC_ERR_INVALID);
    CHECK_MESSAGE("energy.segments = 33");
    d = bc_energy_def_default();
    d.tolerance = 0;
    CHECK_STATUS(bc_energy_prepare(&d, &p, &m), BC_ERR_INVALID);
    CHECK_MESSAGE("energy.tolerance = 0");
    d = bc_energy_def_default();
    d.max_iterations = 0;
    CHECK_STATUS(bc_energy_prepare(&d, &p, &m), BC_ERR_INVALID);
    CHECK_MESSAGE("energy.max_iterations = 0");
    d = bc_energy_def_default();
    bc_profile bad = p;
    bad.radius = -2.385e-3;
    CHECK_STATUS(bc_energy_prepare(&d, &bad, &m), BC_ERR_INVALID);
    CHECK_MESSAGE("profile.radius = -0.002385 m");
    CHECK_STATUS(bc_energy_prepare(&d, &u, &m), BC_ERR_INVALID);
    CHECK_MESSAGE("never reaches edge_ratio h(0)");
    d.edge = BC_ENERGY_EDGE_CAST;
    CHECK_STATUS(bc_energy_prepare(&d, &u, &m), BC_ERR_INVALID);
    CHECK_MESSAGE("profile.membrane_half_angle = nan rad");
    d = bc_energy_def_default();
    d.edge_ratio = 1.5;
    step_profile(2.385e-3, 0.1e-3, 2.5, 0.2e-3, &bad);
    CHECK_STATUS(bc_energy_prepare(&d, &bad, &m), BC_ERR_INVALID);
    CHECK_MESSAGE("must be <= 3 pi/4");

    d = bc_energy_def_default();
    CHECK_OK(bc_energy_prepare(&d, &p, &m));
    CHECK_STATUS(bc_energy_model_curvature(NULL, G_VPS16, 1e4, &pt), BC_ERR_INVALID);
    CHECK_MESSAGE("model is NULL");
    CHECK(pt.converged == 0 && isnan(pt.kappa));
    bc_energy_model blank;
    memset(&blank, 0, sizeof blank);
    CHECK_STATUS(bc_energy_model_curvature(&blank, G_VPS16, 1e4, &pt), BC_ERR_INVALID);
    CHECK_MESSAGE("not prepared");
    CHECK_STATUS(bc_energy_model_curvature(&m, -2.385, 1e4, &pt), BC_ERR_INVALID);
    CHECK_MESSAGE("shear_modulus = -2.385 Pa");
    CHECK_STATUS(bc_energy_model_curvature(&m, NAN, 1e4, &pt), BC_ERR_INVALID);
    CHECK_MESSAGE("shear_modulus = nan Pa");
    CHECK_STATUS(bc_energy_model_curvature(&m, G_VPS16, -2.385, &pt), BC_ERR_INVALID);
    CHECK_MESSAGE("pressure = -2.385 Pa");
    CHECK_STATUS(bc_energy_model_curvature(&m, G_VPS16, INFINITY, &pt), BC_ERR_INVALID);
    CHECK_MESSAGE("pressure = inf Pa");
    CHECK_STATUS(bc_energy_model_curvature(&m, G_VPS16, 1e300, &pt), BC_ERR_INVALID);
    CHECK_MESSAGE("pressure = 1e+300 Pa: must be in [0, 1e+09] Pa");
    CHECK_STATUS(bc_energy_model_curvature(&m, G_VPS16, 1e4, NULL), BC_ERR_INVALID);
    CHECK_MESSAGE("output point is NULL");
    CHECK_STATUS(bc_energy_model_sweep(&m, G_VPS16, 0, 10, g_pts, &count), BC_ERR_INVALID);
    CHECK_MESSAGE("p_max = 0 Pa");
    CHECK(count == 0);
    CHECK_STATUS(bc_energy_model_sweep(&m, G_VPS16, 1e4, 0, g_pts, &count), BC_ERR_INVALID);
    CHECK_MESSAGE("n = 0 points");
    CHECK_STATUS(bc_energy_model_sweep(&m, G_VPS16, 1e4, 10, NULL, &count), BC_ERR_INVALID);
    CHECK_MESSAGE("sweep output");
    CHECK_STATUS(bc_energy_model_limit(&m, 0, &pt), BC_ERR_INVALID);
    CHECK_MESSAGE("shear_modulus = 0 Pa");
    CHECK_STATUS(bc_energy_model_at_volume(&m, G_VPS16, 0.95, &pt), BC_ERR_INVALID);
    CHECK_MESSAGE("volume_ratio = 0.95: must be in [1, 1000]");
    CHECK(isnan(pt.pressure) && isnan(pt.volume) && isnan(pt.dp_dv) && pt.stable_pressure == 0);
    CHECK_STATUS(bc_energy_model_at_volume(&m, G_VPS16, NAN, &pt), BC_ERR_INVALID);
    CHECK_MESSAGE("volume_ratio = nan");
    CHECK_STATUS(bc_energy_model_at_volume(&m, -2.385, 1.1, &pt), BC_ERR_INVALID);
    CHECK_MESSAGE("shear_modulus = -2.385 Pa");
    CHECK_STATUS(bc_energy_model_at_volume(&m, G_VPS16, 1.1, NULL), BC_ERR_INVALID);
    CHECK_MESSAGE("output point is NULL");
    CHECK_STATUS(bc_energy_model_at_volume(NULL, G_VPS16, 1.1, &pt), BC_ERR_INVALID);
    CHECK_MESSAGE("model is NULL");
    CHECK(bc_energy_model_unknowns(NULL) == 0);
    CHECK(bc_energy_model_unknowns(&m) == d.segments + 2);
    double x[BC_ENERGY_MAX_UNKNOWNS] = {0}, pi;
    x[0] = -0.99;
    CHECK_STATUS(bc_energy_model_potential(&m, G_VPS16, 1e4, x, &pi, NULL, NULL), BC_ERR_INVALID);
    CHECK_MESSAGE("outside the model's domain");
    CHECK_STATUS(bc_energy_model_potential(&m, G_VPS16, 1e4, NULL, &pi, NULL, NULL),
                 BC_ERR_INVALID);
    CHECK_MESSAGE("unknowns x is NULL");
    CHECK_STATUS(bc_energy_curvature(&d, NULL, G_VPS16, 1e4, &pt), BC_ERR_INVALID);
    CHECK_MESSAGE("profile is NULL");
    CHECK(pt.converged == 0);
    CHECK_STATUS(bc_energy_sweep(&d, &u, G_VPS16, 1e4, 10, g_pts, &count), BC_ERR_INVALID);
    CHECK(count == 0);

    /* the conveniences agree with the prepared path */
    bc_energy_point a, b;
    CHECK_OK(bc_energy_curvature(&d, &p, G_VPS16, 1.9e4, &a));
    CHECK_OK(bc_energy_model_curvature(&m, G_VPS16, 1.9e4, &b));
    CHECK(a.kappa == b.kappa);
    CHECK_OK(bc_energy_sweep(&d, &p, G_VPS16, 1.9e4, 5, g_pts, &count));
    CHECK(count == 5);
    CHECK_REL(g_pts[4].kappa, b.kappa, 1e-9);
}

int main(void)
{
    for (int j = 0; j < 3; j++)
        paper_profile(g_hf[j], &g_paper[j]);
    RUN(test_defaults);
    RUN(test_section_properties);
    RUN(test_derivatives);
    RUN(test_stationarity);
    RUN(test_small_pressure_arc);
    RUN(test_small_pressure_bulge);
    RUN(test_leading_order);
    RUN(test_invariance);
    RUN(test_limit_point_branch);
    RUN(test_limit_point_thin);
    RUN(test_limit_point_reporting);
    RUN(test_volume_control);
    RUN(test_segments);
    RUN(test_paper_actuators);
    RUN(test_errors);
    return test_summary();
}
