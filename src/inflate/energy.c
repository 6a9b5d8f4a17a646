/* The energy model of inflation: the curvature kappa(P) of a long bubble-cast actuator
 * under an internal pressure P, from its wall-thickness profile h(psi). The paper (Jones,
 * Jambon-Puillet, Marthelot & Brun, Nature 599, 229, 2021) calls its version "energy
 * minimisation" (its SI Eq. S28 is not available); this derivation is ours.
 *
 * Geometry. Outer radius R, origin on the tube axis, y up, psi the central angle from the
 * top. The membrane is the wall |psi| < psi_m (psi_m where h first reaches edge_ratio h(0),
 * or the cast's psi*, or given); the base is the rest of the solid, of area A_b, centroid
 * y_b and second moment I_b. Heights are measured from the base centroid: Y = y - y_b.
 *
 * Kinematics of a long tube in uniform bending: the fibre at height Y has the axial stretch
 * mu = 1 + eps + kappa Y. The base is a linear beam (E = 3 G). Being incompressible, the
 * section contracts laterally with that strain (Saint-Venant's field
 * u = -(eps/2) (x, Y) - (kappa/4) (0, Y^2 - x^2), of in-plane divergence -(mu - 1)), and the
 * membrane's inflation is superposed on the contraction. The membrane (mid-surface
 * r_m = R - h/2, cut into N segments of reference length dl_i, the pair of volume
 * V_i = 2 h dl_i) inflates to a circular arc of length L = sum lambda_i dl_i on the chord
 * between its edges (+-a, Y_c): half-angle theta with theta / sin(theta) = L / a, radius
 * r = a / sin(theta), centre at Y_0 = Y_c - a cot(theta). Segment i, at phi_i = s_i / r
 * from the apex (s_i its mid arc length), stands at Y_i = Y_0 + r cos(phi_i); its axial
 * stretch is mu_i = 1 + eps + kappa Y_i and, with the contraction, its hoop stretch
 * lambda_i / sqrt(mu_i).
 *
 * Energy per unit length, incompressible neo-Hookean membrane (the default),
 * W(l, mu) = (G/2) (l^2 + mu^2 + l^-2 mu^-2 - 3):
 *     Pi = (E/2) (A_b eps^2 + I_b kappa^2) + sum_i V_i W~(lambda_i, mu_i) - P V,
 *     W~(lambda, mu) = W(lambda mu^-1/2, mu) = (G/2) [(lambda - 1/lambda)^2 + b^2 (b + 3)] / mu,
 * b = mu - 1. The void volume per unit length with the end caps, int_void mu dA',
 * loses to the contraction what it gains by the stretch: to first order in the base's
 * strains V = A_D + A(L), A_D the void under the chord and A = a^2 (theta - sin cos)/sin^2
 * the segment between chord and arc. Variants: BULGE as above; BULGE_RIGID, the base and
 * the void without lateral contraction: W(lambda_i, mu_i) and
 * V = (A_D + A)(1 + eps) + kappa (S_D + S), S = (2/3) a^3 + A Y_0 the segment's first moment
 * and S_D that of A_D; ARC (the simplest reading of the paper's finite elements: base
 * undeformed, membrane stretched), on the rigid base, one segment of thickness h(0)
 * and one axial stretch mu = 1 + eps + kappa Y_m at the reference arc's centroid
 * Y_m = r_m sin(psi_m)/psi_m - y_b.
 *
 * The membrane's law. Any law of elastic.h at the membrane's stretches: hoop l (lambda, or
 * lambda mu^-1/2 on the contracting base), axial mu, thickness 1/(l mu), W(l, mu, 1/(l mu)):
 * Mooney-Rivlin, Gent (its domain I1 - 3 < Jm kept by the steps) and a two-term Ogden law,
 * their shape (C10/G, C01/G; Jm; mu_k/G, alpha_k) scaled by the G of each call (membrane_law
 * below has the derivatives). The base stays a linear beam, E = 3 G: its strains are small.
 * A stiffening law fights the thinning that makes the limit point: the limit point rises, or
 * P rises again after it, or there is none.
 *
 * Why the section must contract. For a linear incompressible solid a closed tube under
 * pressure has no axial strain (Lame's thick cylinder with nu = 1/2), and by Betti's
 * reciprocity an eccentric one does not bend to first order in P: a pure moment
 * (Saint-Venant) changes no void volume. A rigid base breaks this and gives kappa ~ P. With
 * the contraction, the only coupling of inflation and bending is the membrane's
 * W~_mu = -(G/2) (lambda - 1/lambda)^2 at mu = 1, an axial eigenforce quadratic in the hoop
 * strain (its axial force falls below the half of its hoop tension that small strains
 * give). Stationarity in eps and kappa reads
 *     E A_b eps = -sum_i V_i W~_mu(i),   E I_b kappa = -sum_i V_i W~_mu(i) Y_i,
 * and as h/R -> 0 (mu -> 1, a uniform plane-strain arc) in closed form
 *     E I_b kappa = (G/2) h (lambda - 1/lambda)^2 int_ref (y - y_b) dS
 *                 = tau Y_arc (lambda^2 - 1) / (2 (lambda^2 + 1)),
 *     tau = G h (lambda - lambda^-3) = P r,   Y_arc = int_arc (y - y_b) ds.
 * In p = P R/(G h), k = kappa R^2/h and lengths in units of R:
 *     k = p r Y_arc (lambda^2 - 1) / (6 I_b (lambda^2 + 1)),   p = (lambda - lambda^-3) / r,
 * k -> p^2 r^2 Y_arc / (24 I_b) as p -> 0: the collapse on p alone, exact as h/R -> 0. The
 * same balance of forces follows from the base's in-plane stress resultant
 * int tr(sigma) (y - y_b) dA, which its boundary tractions fix. The plane-strain arc on a
 * fixed chord has no pressure maximum (p rises to pi / (r_m psi_m)); at finite h/R the
 * axial stretch of the bent membrane thins it and lowers its hoop tension, which raises the
 * bulge and the bending: a limit point, near kappa R = 0.16 for the paper's actuators.
 *
 * Solver. Unknowns x = (lambda_i - 1, eps, kappa R), lengths in units of R and energies in
 * G R^2, so that results depend on P/G exactly. Exact gradient and Hessian: the arc's second
 * derivatives in closed form, the sums over segments gathered on a small basis so that an
 * evaluation costs O(n^2). Newton with a Cholesky factor (positive definite: a stable
 * equilibrium) and backtracking on Pi; continuation in P with an Euler predictor. Near the
 * limit point P stops being a parameter: the branch is followed in the membrane length L
 * (the bordered system [[H, -grad V], [grad L^T, 0]]) and the fold dP/dL = 0 is bracketed
 * and refined by regula falsi (Illinois). Volume control: the same bordered system with the
 * constraint V(x) = V ([[H, -grad V], [grad V^T, 0]]), P its Lagrange multiplier, continued
 * in V from the rest state through and past the pressure maximum; its tangent gives dP/dV
 * at every point (the sign says whether pressure control would hold the state).
 *
 * Assumptions and validity: a long actuator in uniform bending; the base a linear beam
 * (small strains, kappa R below about 0.3); a thin membrane (h_f/R below about 0.2) without
 * bending stiffness, circular (exact in plane strain), clamped at psi_m; the wall beyond
 * psi_m rigid in its plane apart from the lateral contraction. Beyond the limit point
 * (BC_LIMIT_POINT) pressure control snaps; volume control follows the uniform branch (a real
 * long tube may bulge locally there). Comparison with the paper's scaling law:
 * docs/models/inflate_energy.md.
 *
 * References: Timoshenko & Goodier, Theory of Elasticity, 3rd ed. (1970), Saint-Venant
 * bending and the thick cylinder; Ogden, Non-linear Elastic Deformations (1984),
 * neo-Hookean membranes and the Ogden and Mooney-Rivlin laws; Gent, Rubber Chem. Technol.
 * 69, 59 (1996), the limiting chain extensibility; Keller, Lectures on Numerical Methods in
 * Bifurcation Problems (1987), continuation past folds. */
#include "bubblecast/energy.h"

#include "core/core.h"

#include <math.h>
#include <stdbool.h>
#include <string.h>

#define NMAX             BC_ENERGY_MAX_UNKNOWNS
#define YOUNG_OVER_SHEAR 3.0

/* ---- Definition and validation ------------------------------------------------------- */

bc_energy_def bc_energy_def_default(void)
{
    bc_energy_def d;
    d.variant = BC_ENERGY_BULGE;
    d.edge = BC_ENERGY_EDGE_THICKNESS;
    d.edge_ratio = 3.0;
    d.edge_angle = NAN;
    d.segments = 12;
    d.tolerance = 1e-10;
    d.max_iterations = 50;
    d.elastic = bc_elastic_default();
    return d;
}

static int validate_def(const bc_energy_def *d)
{
    int s;
    if (!d)
        return bc_error(BC_ERR_INVALID, "energy: definition is NULL");
    if (d->variant < BC_ENERGY_BULGE || d->variant > BC_ENERGY_BULGE_RIGID)
        return bc_error(BC_ERR_INVALID,
                        "energy.variant = %d: must be BC_ENERGY_BULGE (0), BC_ENERGY_ARC (1) or "
                        "BC_ENERGY_BULGE_RIGID (2)",
                        d->variant);
    if (d->edge < BC_ENERGY_EDGE_THICKNESS || d->edge > BC_ENERGY_EDGE_ANGLE)
        return bc_error(BC_ERR_INVALID,
                        "energy.edge = %d: must be BC_ENERGY_EDGE_THICKNESS (0), "
                        "BC_ENERGY_EDGE_CAST (1) or BC_ENERGY_EDGE_ANGLE (2)",
                        d->edge);
    if (d->edge == BC_ENERGY_EDGE_THICKNESS &&
        (s = bc_check_range("energy.edge_ratio", d->edge_ratio, "", 1.0, true, 1e6, false)))
        return s;
    if (d->edge == BC_ENERGY_EDGE_ANGLE &&
        (s = bc_check_range("energy.edge_angle", d->edge_angle, "rad", 0.0, true, 0.75 * BC_PI,
                            false)))
        return s;
    if (d->variant != BC_ENERGY_ARC && (d->segments < 1 || d->segments > BC_ENERGY_MAX_SEGMENTS))
        return bc_error(BC_ERR_INVALID, "energy.segments = %d: must be in [1, %d]", d->segments,
                        BC_ENERGY_MAX_SEGMENTS);
    if ((s = bc_check_range("energy.tolerance", d->tolerance, "", 0.0, true, 1e-2, false)))
        return s;
    if (d->max_iterations < 1 || d->max_iterations > 10000)
        return bc_error(BC_ERR_INVALID, "energy.max_iterations = %d: must be in [1, 10000]",
                        d->max_iterations);
    return BC_OK;
}

static int validate_profile(const bc_profile *p)
{
    int s;
    if (!p)
        return bc_error(BC_ERR_INVALID, "energy: profile is NULL");
    if ((s = bc_check_positive("profile.radius", p->radius, "m")))
        return s;
    if (p->n < 2 || p->n > BC_SECTION_PROFILE_MAX)
        return bc_error(BC_ERR_INVALID, "profile.n = %d: must be in [2, %d]", p->n,
                        BC_SECTION_PROFILE_MAX);
    if (fabs(p->psi[0]) > 1e-12 || fabs(p->psi[p->n - 1] - BC_PI) > 1e-9)
        return bc_error(BC_ERR_INVALID,
                        "profile: psi runs from %g to %g rad: must run from 0 to pi "
                        "(build it with bc_profile_from_samples)",
                        p->psi[0], p->psi[p->n - 1]);
    for (int i = 0; i < p->n; i++)
        if (!(p->h[i] > 0 && p->h[i] < p->radius))
            return bc_error(BC_ERR_INVALID,
                            "profile.h[%d] = %g m at psi = %g rad: must be in (0, %g) m", i,
                            p->h[i], p->psi[i], p->radius);
    return BC_OK;
}

/* The membrane's law in units of its own G (the G of each call scales it back): the law is
 * resolved (bc_elastic_resolve) for its checks, then C10, C01 and mu_k divided by its G. A law
 * that takes G from the material (neo-Hookean, Gent) needs none here: its shape does not
 * depend on it. */
static int law_shape(const bc_elastic *law, bc_elastic *shape)
{
    bool needs_g = law->model == BC_ELASTIC_NEO_HOOKEAN || law->model == BC_ELASTIC_GENT;
    if (law->model == BC_ELASTIC_MOONEY_RIVLIN && isnan(law->c10) && isnan(law->shear_modulus))
        return bc_error(BC_ERR_INVALID,
                        "elastic.c10 = nan Pa: the energy model needs the Mooney-Rivlin law's "
                        "C10 (> 0) or its shear modulus (resolve the law with the material's G "
                        "by bc_elastic_resolve)");
    bc_elastic r;
    if (bc_elastic_resolve(law, needs_g && isnan(law->shear_modulus) ? 1.0 : NAN, &r))
        return BC_ERR_INVALID;
    double g = r.shear_modulus;
    *shape = r;
    shape->shear_modulus = 1.0;
    if (r.model == BC_ELASTIC_MOONEY_RIVLIN) {
        shape->c10 = r.c10 / g;
        shape->c01 = r.c01 / g;
    }
    if (r.model == BC_ELASTIC_OGDEN)
        for (int k = 0; k < r.terms; k++)
            shape->mu[k] = r.mu[k] / g;
    return BC_OK;
}

/* ---- Quadrature of the profile --------------------------------------------------------- */

/* 5-point Gauss-Legendre on [-1, 1]. */
static const double gl_x[5] = {-0.90617984593866399, -0.53846931010568309, 0.0, 0.53846931010568309,
                               0.90617984593866399};
static const double gl_w[5] = {0.23692688505618909, 0.47862867049936647, 0.56888888888888889,
                               0.47862867049936647, 0.23692688505618909};

enum {
    Q_VOID_AREA,
    Q_VOID_MOMENT,
    Q_SOLID_AREA,
    Q_SOLID_MOMENT,
    Q_SOLID_INERTIA,
    Q_MID_LENGTH,
    Q_VOLUME,
    Q_COUNT
};

/* Integrals over lo <= psi <= hi of one half of the section, lengths in units of R, with
 * r = 1 - h the inner radius and r_m = 1 - h/2 the mid-surface:
 *   void:  r^2/2, r^3 cos/3;  solid: (1 - r^2)/2, (1 - r^3) cos/3, (1 - r^4) cos^2/4;
 *   mid-surface length r_m, wall volume h r_m.
 * Panels break at the profile's samples, where its interpolant is only C1. */
static void integrate(const bc_profile *p, double lo, double hi, double *q)
{
    for (int k = 0; k < Q_COUNT; k++)
        q[k] = 0.0;
    int i = 0;
    while (i < p->n && p->psi[i] <= lo)
        i++;
    double a = lo;
    while (a < hi) {
        double b = (i < p->n && p->psi[i] < hi) ? p->psi[i] : hi;
        double c = 0.5 * (a + b), d = 0.5 * (b - a);
        for (int k = 0; k < 5; k++) {
            double psi = c + d * gl_x[k], w = d * gl_w[k];
            double h = bc_profile_thickness(p, psi) / p->radius, r = 1.0 - h;
            double cs = cos(psi), r2 = r * r, r3 = r2 * r;
            q[Q_VOID_AREA] += w * 0.5 * r2;
            q[Q_VOID_MOMENT] += w * r3 * cs / 3.0;
            q[Q_SOLID_AREA] += w * 0.5 * (1.0 - r2);
            q[Q_SOLID_MOMENT] += w * (1.0 - r3) * cs / 3.0;
            q[Q_SOLID_INERTIA] += w * 0.25 * (1.0 - r3 * r) * cs * cs;
            q[Q_MID_LENGTH] += w * (1.0 - 0.5 * h);
            q[Q_VOLUME] += w * h * (1.0 - 0.5 * h);
        }
        a = b;
        i++;
    }
}

/* ---- The inflated arc ------------------------------------------------------------------ */

/* theta in (0, pi) with theta / sin(theta) = q > 1: Newton on
 * G(u) = ln(theta / sin theta) - ln q in u = theta^2, nearly linear for small theta
 * (G = u/6 + u^2/180 + ...) and convex, so that a warm start converges in two or three
 * steps. The root is known to about 1e-15 / theta^2 (the conditioning of G). */
static double arc_angle(double q, double guess)
{
    double lq = log(q);
    double t = guess;
    if (!(t > 0 && t < BC_PI))
        t = q < 1.2 ? sqrt(6.0 * (q - 1.0)) : BC_PI * (1.0 - 1.0 / q) + 0.3 / q;
    if (!(t > 0 && t < BC_PI))
        t = 0.5 * BC_PI;
    double u = t * t;
    for (int it = 0; it < 60; it++) {
        double s = sin(t), c = cos(t);
        double G = log(t / s) - lq;
        if (fabs(G) <= 1e-15)
            break;
        double dGdu = (1.0 / t - c / s) / (2.0 * t);
        double un = u - G / dGdu;
        if (!(un > 0))
            un = 0.25 * u;
        if (!(un < BC_PI * BC_PI))
            un = 0.5 * (u + BC_PI * BC_PI);
        double tn = sqrt(un);
        double dt = fabs(tn - t);
        t = tn;
        u = un;
        if (dt <= 1e-15 * t)
            break;
    }
    return t;
}

/* The arc of length L (half of it: L is edge to apex) on the fixed chord of half-width a
 * whose edges stand at Y_c: with q = L / a and theta / sin(theta) = q,
 *   r = a / sin(theta),  Y_0 = Y_c - a cot(theta),
 *   A = a^2 (theta - sin cos) / sin^2  (segment between chord and arc),
 *   S = (2/3) a^3 + A Y_0              (its first moment about the base centroid),
 * and their first and second derivatives in L, from theta'(q) = sin^2 / (sin - theta cos). */
typedef struct arc {
    double theta, r, y0, area, moment; ///< [rad], [R], [R], [R^2], [R^3]
    double r1, y01, area1, moment1;    ///< d/dL
    double r2, y02, area2, moment2;    ///< d^2/dL^2
} arc;

static int arc_eval(double L, double a, double yc, double guess, bool derivatives, arc *g)
{
    double q = L / a;
    if (!(q > 1.0 + 1e-12))
        return -1;
    double t = arc_angle(q, guess);
    double s = sin(t), c = cos(t), nn = t - s * c;
    g->theta = t;
    g->r = a / s;
    g->y0 = yc - a * c / s;
    g->area = a * a * nn / (s * s);
    g->moment = 2.0 / 3.0 * a * a * a + g->area * g->y0;
    if (!derivatives)
        return 0;
    double s2 = s * s, s3 = s2 * s, d = s - t * c;
    double tq = s2 / d;
    double tqq = tq * s * (2.0 * c * d - t * s2) / (d * d);
    /* 1/sin, cot, (theta - sin cos)/sin^2 and their theta-derivatives, then in q */
    double rho_t = -c / s2, rho_tt = (1.0 + c * c) / s3;
    double beta_t = -1.0 / s2, beta_tt = 2.0 * c / s3;
    double alpha_t = 2.0 - 2.0 * nn * c / s3;
    double alpha_tt = -2.0 * (2.0 * c * s3 - nn * (1.0 + 2.0 * c * c)) / (s2 * s2);
    double rho_q = rho_t * tq, rho_qq = rho_tt * tq * tq + rho_t * tqq;
    double beta_q = beta_t * tq, beta_qq = beta_tt * tq * tq + beta_t * tqq;
    double alpha_q = alpha_t * tq, alpha_qq = alpha_tt * tq * tq + alpha_t * tqq;
    g->r1 = rho_q;
    g->r2 = rho_qq / a;
    g->y01 = -beta_q;
    g->y02 = -beta_qq / a;
    g->area1 = a * alpha_q;
    g->area2 = alpha_qq;
    g->moment1 = g->area1 * g->y0 + g->area * g->y01;
    g->moment2 = g->area2 * g->y0 + 2.0 * g->area1 * g->y01 + g->area * g->y02;
    return 0;
}

/* ---- The potential ----------------------------------------------------------------------- */

/* Incompressible neo-Hookean membrane with hoop stretch lambda = 1 + a and axial stretch
 * mu = 1 + b: W(a, b) / G and its derivatives, written in the strains so that nothing
 * cancels at small strain, and the largest principal stretch. */
typedef struct neo {
    double w, wa, wb, waa, wab, wbb, stretch_max;
} neo;

/* W = (lambda^2 + mu^2 + lambda^-2 mu^-2 - 3) / 2, on the rigid base. */
static void neo_hooke(double a, double b, neo *o)
{
    double l = 1.0 + a, mu = 1.0 + b;
    double u2 = a * (2.0 + a), u3 = a * (3.0 + a * (3.0 + a));
    double v2 = b * (2.0 + b), v3 = b * (3.0 + b * (3.0 + b));
    double d22 = u2 + v2 + u2 * v2, d32 = u3 + v2 + u3 * v2, d23 = u2 + v3 + u2 * v3;
    double inv = 1.0 / (1.0 + d22);
    o->w = 0.5 * (u2 + v2 - d22 * inv);
    o->wa = a + d32 / (1.0 + d32);
    o->wb = b + d23 / (1.0 + d23);
    o->waa = 1.0 + 3.0 * inv / (l * l);
    o->wbb = 1.0 + 3.0 * inv / (mu * mu);
    o->wab = 2.0 * inv / (l * mu);
    o->stretch_max = fmax(fmax(l, mu), 1.0 / (l * mu));
}

/* On the contracting base the membrane's hoop stretch is lambda / sqrt(mu) (it follows the
 * lateral contraction of an incompressible fibre stretched by mu), so that
 *   W~ = W(lambda mu^-1/2, mu) = [(lambda - 1/lambda)^2 + b^2 (b + 3)] / (2 mu):
 * at lambda = 1 the uniaxial energy, stress-free in the hoop direction. */
static void neo_contracting(double a, double b, neo *o)
{
    double l = 1.0 + a, mu = 1.0 + b;
    double d = a * (2.0 + a) / l, u3 = a * (3.0 + a * (3.0 + a));
    double v3 = b * (3.0 + b * (3.0 + b)), lm3 = 1.0 / (1.0 + u3);
    double t = a + u3 * lm3;
    o->w = 0.5 * (d * d + b * b * (b + 3.0)) / mu;
    o->wa = t / mu;
    o->wb = (2.0 * v3 - d * d) / (2.0 * mu * mu);
    o->waa = (1.0 + 3.0 * lm3 / l) / mu;
    o->wab = -t / (mu * mu);
    o->wbb = 1.0 + (2.0 + d * d) / (mu * mu * mu);
    double sq = sqrt(mu);
    o->stretch_max = fmax(fmax(l / sq, mu), 1.0 / (l * sq));
}

/* exp(z) - 1 - z without cancellation (its series below |z| = 1/2). */
static double expm1_minus(double z)
{
    if (fabs(z) >= 0.5)
        return expm1(z) - z;
    double term = 0.5 * z * z, sum = 0.0;
    for (int k = 3; k < 30 && fabs(term) > 1e-18 * fabs(sum); k++) {
        sum += term;
        term *= z / k;
    }
    return sum;
}

/* The membrane's law (its shape, in units of G) at the hoop strain a and the axial strain b,
 * on the rigid or the contracting base: W / G and its derivatives in (a, b). Nonzero outside
 * the law's domain (a Gent membrane at or past the lock).
 *   neo-Hookean:   W = (I1 - 3)/2 = n(a, b), the functions above;
 *   Gent:          W = -(Jm/2) ln(1 - 2 n / Jm), W' = f n', W'' = f n'' + (2/Jm) f^2 n' n'^T,
 *                  f = 1 / (1 - 2 n / Jm);
 *   Mooney-Rivlin: W = 2 c10 n(a, b) + 2 c01 n(a', b'), a' = 1/(1 + a) - 1, b' likewise:
 *                  with l3 = 1/(l1 l2), I2(l1, l2) = I1(1/l1, 1/l2), and the contracting
 *                  base's (lambda mu^-1/2, mu) maps to (lambda^-1 mu^1/2, mu^-1) the same way;
 *   Ogden:         the principal stretches are monomials l_j = lambda^p_j mu^q_j with
 *                  p = (1, 0, -1), q = (-c/2, 1, c/2 - 1) (c = 1 contracting, 0 rigid), so in
 *                  X = ln lambda, Y = ln mu, z_jk = alpha_k (p_j X + q_j Y) (sum_j z_jk = 0):
 *                  W = sum_k (mu_k / alpha_k) sum_j (e^z - 1 - z), W_X = sum mu_k p_j (e^z - 1),
 *                  W_XX = sum mu_k alpha_k p_j^2 e^z, ...; then W_a = W_X / lambda,
 *                  W_aa = (W_XX - W_X) / lambda^2, W_ab = W_XY / (lambda mu). */
static int membrane_law(const bc_elastic *law, bool rigid, double a, double b, neo *o)
{
    neo n1;
    if (rigid)
        neo_hooke(a, b, &n1);
    else
        neo_contracting(a, b, &n1);
    switch (law->model) {
    case BC_ELASTIC_GENT: {
        double jm = law->jm, x = 2.0 * n1.w / jm;
        if (!(x < 1.0))
            return -1;
        double f = 1.0 / (1.0 - x), f2 = 2.0 * f * f / jm;
        o->w = -0.5 * jm * log1p(-x);
        o->wa = f * n1.wa;
        o->wb = f * n1.wb;
        o->waa = f * n1.waa + f2 * n1.wa * n1.wa;
        o->wab = f * n1.wab + f2 * n1.wa * n1.wb;
        o->wbb = f * n1.wbb + f2 * n1.wb * n1.wb;
        break;
    }
    case BC_ELASTIC_MOONEY_RIVLIN: {
        double ia = 1.0 / (1.0 + a), ib = 1.0 / (1.0 + b);
        neo n2;
        if (rigid)
            neo_hooke(-a * ia, -b * ib, &n2);
        else
            neo_contracting(-a * ia, -b * ib, &n2);
        double ja = -ia * ia, jaa = 2.0 * ia * ia * ia, jb = -ib * ib, jbb = 2.0 * ib * ib * ib;
        double c1 = 2.0 * law->c10, c2 = 2.0 * law->c01;
        o->w = c1 * n1.w + c2 * n2.w;
        o->wa = c1 * n1.wa + c2 * n2.wa * ja;
        o->wb = c1 * n1.wb + c2 * n2.wb * jb;
        o->waa = c1 * n1.waa + c2 * (n2.waa * ja * ja + n2.wa * jaa);
        o->wab = c1 * n1.wab + c2 * n2.wab * ja * jb;
        o->wbb = c1 * n1.wbb + c2 * (n2.wbb * jb * jb + n2.wb * jbb);
        break;
    }
    case BC_ELASTIC_OGDEN: {
        double c = rigid ? 0.0 : 1.0, X = log1p(a), Y = log1p(b);
        const double p[3] = {1.0, 0.0, -1.0}, q[3] = {-0.5 * c, 1.0, 0.5 * c - 1.0};
        double w = 0, wx = 0, wy = 0, wxx = 0, wxy = 0, wyy = 0;
        for (int k = 0; k < law->terms; k++) {
            double mk = law->mu[k], ak = law->alpha[k];
            for (int j = 0; j < 3; j++) {
                double z = ak * (p[j] * X + q[j] * Y), e = exp(z), em = expm1(z);
                w += mk / ak * expm1_minus(z);
                wx += mk * p[j] * em;
                wy += mk * q[j] * em;
                wxx += mk * ak * p[j] * p[j] * e;
                wxy += mk * ak * p[j] * q[j] * e;
                wyy += mk * ak * q[j] * q[j] * e;
            }
        }
        double l = 1.0 + a, mu = 1.0 + b;
        o->w = w;
        o->wa = wx / l;
        o->wb = wy / mu;
        o->waa = (wxx - wx) / (l * l);
        o->wab = wxy / (l * mu);
        o->wbb = (wyy - wy) / (mu * mu);
        break;
    }
    default:
        *o = n1;
        return 0;
    }
    o->stretch_max = n1.stretch_max;
    return 0;
}

typedef struct work {
    double theta;    ///< last arc angle, the next guess
    double pi;       ///< Pi / (G R^2)
    double g[NMAX];  ///< gradient of Pi
    double gv[NMAX]; ///< gradient of the void volume change
    double h[NMAX * NMAX];
    double fac[(NMAX + 1) * (NMAX + 1)];
    int piv[NMAX + 1];
    bool factored;      ///< fac holds the Cholesky factor of h, and gv is valid
    double length;      ///< half-length of the membrane, as it stands [R]
    double dv;          ///< change of the void volume from the rest state [R^2]
    double stretch_max; ///< largest principal stretch
    int iterations;     ///< Newton iterations since the last reset
    double residual;    ///< last relative step
} work;

static int unknowns(const bc_energy_model *m)
{
    return m->variant == BC_ENERGY_ARC ? 3 : m->segments + 2;
}

/* The control length: the half-length of the arc on its chord. */
static double half_length(const bc_energy_model *m, const double *x)
{
    double L = m->half_length;
    if (m->variant == BC_ENERGY_ARC)
        return L * (1.0 + x[0]);
    for (int i = 0; i < m->segments; i++)
        L += x[i] * m->seg_length[i];
    return L;
}

static void length_gradient(const bc_energy_model *m, double *v)
{
    int n = unknowns(m);
    for (int j = 0; j < n; j++)
        v[j] = 0.0;
    if (m->variant == BC_ENERGY_ARC)
        v[0] = m->half_length;
    else
        for (int i = 0; i < m->segments; i++)
            v[i] = m->seg_length[i];
}

/* Pi / (G R^2) at x and pressure ph = P / G (lengths in units of R). level 0: value;
 * 1: and the gradients w->g, w->gv; 2: and the Hessian w->h. Nonzero if x is outside the
 * domain. The terms are those of the module comment. */
static int evaluate(const bc_energy_model *m, const double *x, double ph, int level, work *w)
{
    const bool arc_model = m->variant == BC_ENERGY_ARC;
    const bool rigid = m->variant != BC_ENERGY_BULGE;
    const int N = m->segments, n = unknowns(m), ie = n - 2, ik = n - 1;
    const double E = YOUNG_OVER_SHEAR, sr = rigid ? 1.0 : 0.0;
    double eps = x[ie], kap = x[ik];
    for (int i = 0; i < (arc_model ? 1 : N); i++)
        if (!(1.0 + x[i] > 0.05) || !isfinite(x[i]))
            return -1;
    if (!isfinite(eps) || !isfinite(kap) || !(eps > -0.5) || !(fabs(kap) < 10.0))
        return -1;

    double L = half_length(m, x);
    arc g;
    if (arc_eval(L, m->a, m->yc, w->theta, level >= 1, &g))
        return -1;
    w->theta = g.theta;

    /* Change of the void volume per unit length. Rigid base: the void (A_D + A, moment
     * S_D + S) carries the axial stretch; contracting base: the lateral contraction cancels
     * it, to first order in the base's strains. */
    double dA = g.area - m->area0;
    double dv =
        sr * (m->region_area * eps + m->region_moment * kap + m->area0 * eps + kap * g.moment) +
        dA * (1.0 + sr * eps);
    double u = 0.5 * E * (m->ab * eps * eps + m->ib * kap * kap);

    const bool grad = level >= 1, hess = level >= 2;
    double JL[NMAX];
    length_gradient(m, JL);
    double *gr = w->g, *gv = w->gv, *H = w->h;
    if (grad) {
        double cL = (1.0 + sr * eps) * g.area1 + sr * kap * g.moment1;
        for (int j = 0; j < n; j++)
            gv[j] = cL * JL[j];
        gv[ie] += sr * (m->region_area + g.area);
        gv[ik] += sr * (m->region_moment + g.moment);
        for (int j = 0; j < n; j++)
            gr[j] = -ph * gv[j];
        gr[ie] += E * m->ab * eps;
        gr[ik] += E * m->ib * kap;
    }
    if (hess) {
        memset(H, 0, sizeof(double) * (size_t)n * (size_t)n);
        H[ie * n + ie] += E * m->ab;
        H[ik * n + ik] += E * m->ib;
        for (int j = 0; j < n; j++) {
            double ve = -ph * sr * g.area1 * JL[j], vk = -ph * sr * g.moment1 * JL[j];
            H[ie * n + j] += ve;
            H[j * n + ie] += ve;
            H[ik * n + j] += vk;
            H[j * n + ik] += vk;
        }
    }

    /* The membrane, segment by segment. grad b_i = e_eps + Y_i e_kap + cL_i grad L
     * + d_i grad s_i with cL_i = kappa (y0' + Y_r r'), d_i = kappa Y_s, grad s_i = (dl_j for
     * j < i, dl_i / 2 for j = i). The Hessian's sums over segments are gathered on the
     * basis (e_eps, e_kap, grad L): K (3 x 3), the coefficients up of B_p grad s_i^T, the
     * weights ws of grad s_i grad s_i^T; so an evaluation costs O(N n). */
    double K[9] = {0}, eL = 0, LL = 0;
    double up[3][BC_ENERGY_MAX_SEGMENTS] = {{0}}, ws[BC_ENERGY_MAX_SEGMENTS] = {0};
    double es[BC_ENERGY_MAX_SEGMENTS] = {0};
    double cum = 0.0, true_length = 0.0, stretch_max = 1.0;
    const int unit[2] = {ie, ik};
    double b_x[NMAX];
    for (int i = 0; i < N; i++) {
        int ia = arc_model ? 0 : i;
        double ai = x[ia], lam = 1.0 + ai, vol = m->seg_volume[i];
        double Y, Yr = 0, Ys = 0, Yrr = 0, Yrs = 0, Yss = 0;
        if (arc_model) {
            Y = m->arc_height;
        } else {
            double dl = lam * m->seg_length[i];
            double s = cum + 0.5 * dl;
            cum += dl;
            double phi = s / g.r, cp = cos(phi), sp = sin(phi);
            Y = g.y0 + g.r * cp;
            Yr = cp + phi * sp;
            Ys = -sp;
            Yrr = -phi * phi * cp / g.r;
            Yrs = phi * cp / g.r;
            Yss = -cp / g.r;
        }
        double b = eps + kap * Y;
        if (!(1.0 + b > 0.05))
            return -1;
        neo o;
        if (membrane_law(&m->law, rigid, ai, b, &o))
            return -1;
        u += vol * o.w;
        stretch_max = fmax(stretch_max, o.stretch_max);
        true_length += lam * m->seg_length[i] / (rigid ? 1.0 : sqrt(1.0 + b));
        if (!grad)
            continue;

        double c[3] = {1.0, Y, arc_model ? 0.0 : kap * (g.y01 + Yr * g.r1)};
        double d = arc_model ? 0.0 : kap * Ys;
        for (int j = 0; j < n; j++)
            b_x[j] = c[2] * JL[j];
        b_x[ie] += c[0];
        b_x[ik] += c[1];
        if (!arc_model) {
            for (int j = 0; j < i; j++)
                b_x[j] += d * m->seg_length[j];
            b_x[i] += 0.5 * d * m->seg_length[i];
        }
        gr[ia] += vol * o.wa;
        for (int j = 0; j < n; j++)
            gr[j] += vol * o.wb * b_x[j];
        if (!hess)
            continue;

        H[ia * n + ia] += vol * o.waa;
        for (int j = 0; j < n; j++) {
            double v = vol * o.wab * b_x[j];
            H[ia * n + j] += v;
            H[j * n + ia] += v;
        }
        double wbb = vol * o.wbb;
        for (int p = 0; p < 3; p++) {
            for (int q = 0; q < 3; q++)
                K[3 * p + q] += wbb * c[p] * c[q];
            up[p][i] += wbb * c[p] * d;
        }
        ws[i] += wbb * d * d;
        if (!arc_model) {
            /* V_i W_b grad^2 b_i = V_i W_b [e_kap grad Y_i^T + grad Y_i e_kap^T
             * + kappa grad^2 Y_i], grad Y_i = (y0' + Y_r r') grad L + Y_s grad s_i */
            double wb = vol * o.wb, cc = wb * kap;
            eL += wb * (g.y01 + Yr * g.r1);
            es[i] += wb * Ys;
            LL += cc * (g.y02 + Yr * g.r2 + Yrr * g.r1 * g.r1);
            up[2][i] += cc * Yrs * g.r1;
            ws[i] += cc * Yss;
        }
    }
    if (hess) {
        const double *dl = m->seg_length;
        /* z_p = sum_i up_pi grad s_i and z_s = sum_i es_i grad s_i: suffix sums */
        double zp[3][NMAX] = {{0}}, zs[NMAX] = {0};
        if (!arc_model) {
            for (int p = 0; p < 3; p++) {
                double suffix = 0.0;
                for (int j = N - 1; j >= 0; j--) {
                    zp[p][j] = dl[j] * (suffix + 0.5 * up[p][j]);
                    suffix += up[p][j];
                }
            }
            double suffix = 0.0;
            for (int j = N - 1; j >= 0; j--) {
                zs[j] = dl[j] * (suffix + 0.5 * es[j]);
                suffix += es[j];
            }
        }
        /* sum_pq K_pq B_p B_q^T: the unit vectors e_eps, e_kap as rows and columns */
        for (int p = 0; p < 2; p++) {
            for (int q = 0; q < 2; q++)
                H[unit[p] * n + unit[q]] += K[3 * p + q];
            for (int j = 0; j < n; j++) {
                double v = K[3 * p + 2] * JL[j] + zp[p][j];
                H[unit[p] * n + j] += v;
                H[j * n + unit[p]] += v;
            }
        }
        for (int j = 0; j < n; j++) {
            double v = eL * JL[j] + zs[j];
            H[ik * n + j] += v;
            H[j * n + ik] += v;
        }
        /* the a-block: coefficient of grad L grad L^T, grad L z_2^T + z_2 grad L^T, and
         * sum_i ws_i grad s_i grad s_i^T */
        double cLL = K[8] + LL - ph * ((1.0 + sr * eps) * g.area2 + sr * kap * g.moment2);
        int na = arc_model ? 1 : N;
        for (int i = 0; i < na; i++)
            for (int j = 0; j < na; j++)
                H[i * n + j] += cLL * JL[i] * JL[j] + JL[i] * zp[2][j] + zp[2][i] * JL[j];
        double tail = 0.0;
        for (int k = N - 1; k >= 0 && !arc_model; k--) {
            H[k * n + k] += dl[k] * dl[k] * (tail + 0.25 * ws[k]);
            double coef = tail + 0.5 * ws[k];
            for (int j = 0; j < k; j++) {
                double v = dl[j] * dl[k] * coef;
                H[j * n + k] += v;
                H[k * n + j] += v;
            }
            tail += ws[k];
        }
    }
    w->pi = u - ph * dv;
    w->dv = dv;
    w->stretch_max = stretch_max;
    w->length = arc_model ? L : true_length;
    return 0;
}

/* ---- Dense linear algebra (n <= 35) -------------------------------------------------- */

/* In-place Cholesky factor (lower) of the symmetric n x n matrix A; false if A is not
 * positive definite. */
static bool cholesky(double *A, int n)
{
    for (int j = 0; j < n; j++) {
        double d = A[j * n + j];
        for (int k = 0; k < j; k++)
            d -= A[j * n + k] * A[j * n + k];
        if (!(d > 0))
            return false;
        d = sqrt(d);
        A[j * n + j] = d;
        for (int i = j + 1; i < n; i++) {
            double s = A[i * n + j];
            for (int k = 0; k < j; k++)
                s -= A[i * n + k] * A[j * n + k];
            A[i * n + j] = s / d;
        }
    }
    return true;
}

static void cholesky_solve(const double *L, int n, const double *b, double *x)
{
    for (int i = 0; i < n; i++) {
        double s = b[i];
        for (int k = 0; k < i; k++)
            s -= L[i * n + k] * x[k];
        x[i] = s / L[i * n + i];
    }
    for (int i = n - 1; i >= 0; i--) {
        double s = x[i];
        for (int k = i + 1; k < n; k++)
            s -= L[k * n + i] * x[k];
        x[i] = s / L[i * n + i];
    }
}

/* LU with partial pivoting in place; false if singular. */
static bool lu_factor(double *A, int n, int *piv)
{
    for (int k = 0; k < n; k++) {
        int p = k;
        double best = fabs(A[k * n + k]);
        for (int i = k + 1; i < n; i++)
            if (fabs(A[i * n + k]) > best) {
                best = fabs(A[i * n + k]);
                p = i;
            }
        if (!(best > 0))
            return false;
        piv[k] = p;
        if (p != k)
            for (int j = 0; j < n; j++) {
                double t = A[k * n + j];
                A[k * n + j] = A[p * n + j];
                A[p * n + j] = t;
            }
        for (int i = k + 1; i < n; i++) {
            double f = A[i * n + k] / A[k * n + k];
            A[i * n + k] = f;
            for (int j = k + 1; j < n; j++)
                A[i * n + j] -= f * A[k * n + j];
        }
    }
    return true;
}

/* Solve with the factor of lu_factor: the row interchanges first (they also moved the
 * stored multipliers), then the two triangles. */
static void lu_solve(const double *A, int n, const int *piv, double *b)
{
    for (int k = 0; k < n; k++)
        if (piv[k] != k) {
            double t = b[k];
            b[k] = b[piv[k]];
            b[piv[k]] = t;
        }
    for (int k = 0; k < n; k++)
        for (int i = k + 1; i < n; i++)
            b[i] -= A[i * n + k] * b[k];
    for (int i = n - 1; i >= 0; i--) {
        double s = b[i];
        for (int j = i + 1; j < n; j++)
            s -= A[i * n + j] * b[j];
        b[i] = s / A[i * n + i];
    }
}

/* ---- Newton's method -------------------------------------------------------------------- */

/* Largest relative change of the blocks (hoop strains, eps, kappa) for the step dx. */
static double relative_step(const bc_energy_model *m, const double *x, const double *dx)
{
    int n = unknowns(m), na = n - 2;
    double xa = 0, da = 0;
    for (int i = 0; i < na; i++) {
        xa = fmax(xa, fabs(x[i]));
        da = fmax(da, fabs(dx[i]));
    }
    double r = da / fmax(xa, 1e-300);
    r = fmax(r, fabs(dx[na]) / fmax(fabs(x[na]), 1e-300));
    r = fmax(r, fabs(dx[na + 1]) / fmax(fabs(x[na + 1]), 1e-300));
    return r;
}

enum { SOLVE_OK = 0, SOLVE_FAILED = 1, SOLVE_UNSTABLE = 2 };

/* Minimise Pi at fixed pressure from x. The Hessian must stay positive definite (a stable
 * equilibrium); steps are damped by backtracking on Pi. */
static int newton(const bc_energy_model *m, double ph, double *x, work *w)
{
    int n = unknowns(m);
    double dx[NMAX], xt[NMAX], rhs[NMAX];
    double previous = INFINITY;
    for (int it = 0; it < m->max_iterations; it++) {
        if (evaluate(m, x, ph, 2, w))
            return SOLVE_FAILED;
        memcpy(w->fac, w->h, sizeof(double) * (size_t)n * (size_t)n);
        w->factored = cholesky(w->fac, n);
        if (!w->factored)
            return SOLVE_UNSTABLE;
        for (int j = 0; j < n; j++)
            rhs[j] = -w->g[j];
        cholesky_solve(w->fac, n, rhs, dx);
        double step_max = 0;
        for (int j = 0; j < n - 2; j++)
            step_max = fmax(step_max, fabs(dx[j]));
        double t = step_max > 0.2 ? 0.2 / step_max : 1.0;
        for (int j = 0; j < n; j++)
            xt[j] = x[j] + t * dx[j];
        double rel = relative_step(m, xt, dx);
        double pi0 = w->pi, slope = 0;
        for (int j = 0; j < n; j++)
            slope += w->g[j] * dx[j];
        /* Close to the solution the full step is taken without testing Pi. */
        while (rel * t > 1e-3) {
            for (int j = 0; j < n; j++)
                xt[j] = x[j] + t * dx[j];
            if (evaluate(m, xt, ph, 0, w) == 0 && w->pi <= pi0 + 1e-4 * t * slope)
                break;
            t *= 0.5;
            if (t < 1e-6)
                return SOLVE_FAILED;
        }
        for (int j = 0; j < n; j++)
            xt[j] = x[j] + t * dx[j];
        memcpy(x, xt, sizeof(double) * (size_t)n);
        w->iterations++;
        w->residual = rel * t;
        if (t == 1.0 && rel <= m->tolerance)
            return SOLVE_OK;
        if (t == 1.0 && it >= 3 && rel < 1e-7 && rel >= previous)
            return SOLVE_OK;
        previous = t == 1.0 ? rel : INFINITY;
    }
    return SOLVE_FAILED;
}

/* The branch is parametrised by the membrane's half-length L (finding the limit point) or
 * by the void volume V (volume control). */
enum { BY_LENGTH = 0, BY_VOLUME = 1 };

/* The bordered system of the branch at fixed membrane length or void volume: unknowns
 * (x, ph), equations grad Pi = 0 and L(x) (or V(x)) = target; matrix
 * [[H, -gv], [grad L^T (or gv^T), 0]], factored in w->fac. Needs w->h and w->gv at the
 * current point. */
static bool bordered_factor(const bc_energy_model *m, int by, work *w)
{
    int n = unknowns(m), nb = n + 1;
    double JL[NMAX];
    if (by == BY_VOLUME)
        memcpy(JL, w->gv, sizeof(double) * (size_t)n);
    else
        length_gradient(m, JL);
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++)
            w->fac[i * nb + j] = w->h[i * n + j];
        w->fac[i * nb + n] = -w->gv[i];
        w->fac[n * nb + i] = JL[i];
    }
    w->fac[n * nb + n] = 0.0;
    return lu_factor(w->fac, nb, w->piv);
}

/* Tangent of the branch, (dx/dL, dph/dL) (or d/dV), at (x, ph). */
static int branch_tangent(const bc_energy_model *m, int by, const double *x, double ph, double *t,
                          work *w)
{
    int n = unknowns(m);
    if (evaluate(m, x, ph, 2, w) || !bordered_factor(m, by, w))
        return -1;
    for (int j = 0; j < n; j++)
        t[j] = 0.0;
    t[n] = 1.0;
    lu_solve(w->fac, n + 1, w->piv, t);
    return 0;
}

/* Newton on the bordered system at half-length (or void volume change) target, from
 * (x, *ph). */
static int bordered_newton(const bc_energy_model *m, int by, double target, double *x, double *ph,
                           work *w)
{
    int n = unknowns(m);
    double d[NMAX + 1];
    for (int it = 0; it < m->max_iterations; it++) {
        if (evaluate(m, x, *ph, 2, w) || !bordered_factor(m, by, w))
            return SOLVE_FAILED;
        for (int j = 0; j < n; j++)
            d[j] = -w->g[j];
        d[n] = target - (by == BY_VOLUME ? w->dv : half_length(m, x));
        lu_solve(w->fac, n + 1, w->piv, d);
        double step_max = 0;
        for (int j = 0; j < n - 2; j++)
            step_max = fmax(step_max, fabs(d[j]));
        double t = step_max > 0.1 ? 0.1 / step_max : 1.0;
        double rel = relative_step(m, x, d);
        rel = fmax(rel, fabs(d[n]) / fmax(fabs(*ph), 1e-300));
        for (int j = 0; j < n; j++)
            x[j] += t * d[j];
        *ph += t * d[n];
        w->iterations++;
        w->residual = rel * t;
        if (t == 1.0 && rel <= m->tolerance)
            return SOLVE_OK;
        if (t == 1.0 && it >= 3 && rel < 1e-7)
            return SOLVE_OK;
    }
    return SOLVE_FAILED;
}

/* A point of the branch at half-length (or volume change) Lt, predicted from (x, ph) at L
 * with its tangent. */
static int branch_point(const bc_energy_model *m, int by, double Lt, const double *x, double ph,
                        const double *tangent, double L, double *xo, double *po, work *w)
{
    int n = unknowns(m);
    for (int j = 0; j < n; j++)
        xo[j] = x[j] + (Lt - L) * tangent[j];
    *po = ph + (Lt - L) * tangent[n];
    return bordered_newton(m, by, Lt, xo, po, w);
}

/* Follow the branch in membrane length from (x, *ph) until the pressure reaches target
 * (then x is the equilibrium at target: BC_OK) or passes its maximum (then x is the limit
 * point and *ph its pressure: BC_LIMIT_POINT). Bracketed roots by the Illinois variant of
 * regula falsi, each trial point a bordered Newton solve. */
static int march(const bc_energy_model *m, double *x, double *ph, double target, work *w)
{
    int n = unknowns(m);
    w->factored = false;
    double ta[NMAX + 1], tb[NMAX + 1], xb[NMAX], pb;
    double La = half_length(m, x);
    double scale = m->half_length;
    if (branch_tangent(m, BY_LENGTH, x, *ph, ta, w))
        return bc_error(BC_ERR_SINGULAR, "energy: singular branch at P/G = %g", *ph);
    if (!(ta[n] > 0))
        return BC_LIMIT_POINT;
    double dL = 0.02 * scale;
    for (int step = 0; step < 100000; step++) {
        /* No pressure maximum below P = 100 G, far past the model's validity: a stiffening
         * law's branch that rises without one. */
        if (isinf(target) && *ph > 100.0)
            return bc_error(BC_ERR_INFEASIBLE,
                            "energy: no limit point: the pressure rises along the whole branch, "
                            "past P = 100 G at a mean hoop stretch of %g%s",
                            La / scale,
                            m->law.model == BC_ELASTIC_GENT
                                ? " (the Gent membrane stiffens as its chains near their lock)"
                                : " (a stiffening membrane)");
        if (La > 12.0 * scale)
            return bc_error(isinf(target) ? BC_ERR_INFEASIBLE : BC_ERR_NO_CONVERGENCE,
                            "energy: no limit point below a mean hoop stretch of 12 (the "
                            "pressure still rises there, P/G = %g)",
                            *ph);
        double Lb = La + dL;
        if (branch_point(m, BY_LENGTH, Lb, x, *ph, ta, La, xb, &pb, w) != SOLVE_OK ||
            branch_tangent(m, BY_LENGTH, xb, pb, tb, w)) {
            dL *= 0.5;
            /* A Gent membrane's pressure rises without bound as its chains lock: the
             * branch ends there without a maximum. */
            if (dL < 1e-12 * scale && m->law.model == BC_ELASTIC_GENT && isinf(target))
                return bc_error(BC_ERR_INFEASIBLE,
                                "energy: no limit point: the pressure rises along the whole "
                                "branch, to P/G = %g at a hoop stretch of %g, where the "
                                "membrane's chains lock (Gent, Jm = %g)",
                                *ph, La / scale, m->law.jm);
            if (dL < 1e-12 * scale)
                return bc_error(BC_ERR_NO_CONVERGENCE,
                                "energy: the branch cannot be followed past a hoop stretch of "
                                "%g (P/G = %g)",
                                La / scale, *ph);
            continue;
        }
        bool passed = pb >= target;
        bool folded = !(tb[n] > 0);
        if (!passed && !folded) {
            memcpy(x, xb, sizeof(double) * (size_t)n);
            memcpy(ta, tb, sizeof(double) * (size_t)(n + 1));
            *ph = pb;
            La = Lb;
            dL = fmin(1.5 * dL, 0.1 * scale);
            continue;
        }
        /* Bracket [La, Lb] of f = p - target (passed) or f = dp/dL (folded). */
        double fa = passed ? *ph - target : ta[n];
        double fb = passed ? pb - target : tb[n];
        double xa[NMAX], pa = *ph;
        memcpy(xa, x, sizeof(double) * (size_t)n);
        int side = 0;
        double xc[NMAX], pc = pa, tc[NMAX + 1];
        for (int it = 0; it < 200; it++) {
            double Lc = (fa * Lb - fb * La) / (fa - fb);
            if (!(Lc > La && Lc < Lb))
                Lc = 0.5 * (La + Lb);
            const double *x0 = (Lc - La < Lb - Lc) ? xa : xb;
            const double *t0 = (Lc - La < Lb - Lc) ? ta : tb;
            double p0 = (Lc - La < Lb - Lc) ? pa : pb, L0 = (Lc - La < Lb - Lc) ? La : Lb;
            if (branch_point(m, BY_LENGTH, Lc, x0, p0, t0, L0, xc, &pc, w) != SOLVE_OK ||
                branch_tangent(m, BY_LENGTH, xc, pc, tc, w))
                return bc_error(BC_ERR_NO_CONVERGENCE,
                                "energy: bordered Newton failed near P/G = %g", pc);
            double fc = passed ? pc - target : tc[n];
            if ((fc > 0) == (fa > 0)) {
                La = Lc;
                fa = fc;
                pa = pc;
                memcpy(xa, xc, sizeof(double) * (size_t)n);
                memcpy(ta, tc, sizeof(double) * (size_t)(n + 1));
                if (side == -1)
                    fb *= 0.5;
                side = -1;
            } else {
                Lb = Lc;
                fb = fc;
                pb = pc;
                memcpy(xb, xc, sizeof(double) * (size_t)n);
                memcpy(tb, tc, sizeof(double) * (size_t)(n + 1));
                if (side == 1)
                    fa *= 0.5;
                side = 1;
            }
            bool done = passed ? fabs(pc - target) <= 1e-14 * target
                               : fabs(Lb - La) <= 1e-12 * scale || fc == 0;
            if (done || Lb - La <= 1e-15 * scale)
                break;
        }
        memcpy(x, xc, sizeof(double) * (size_t)n);
        *ph = pc;
        if (!passed)
            return BC_LIMIT_POINT;
        if (newton(m, target, x, w) != SOLVE_OK)
            return bc_error(BC_ERR_NO_CONVERGENCE,
                            "energy: no stable equilibrium at P/G = %g next to the branch", target);
        *ph = target;
        return BC_OK;
    }
    return bc_error(BC_ERR_NO_CONVERGENCE, "energy: branch following did not end");
}

/* Follow the stable branch from (x, *ph) to the pressure target by continuation in P
 * (Euler predictor dx/dP = H^-1 grad V, Newton corrector); near the limit point, where P
 * stops being a good parameter, by the membrane's length (march). */
static int advance(const bc_energy_model *m, double *x, double *ph, double target, work *w)
{
    int n = unknowns(m);
    double dx[NMAX], xt[NMAX];
    double dp = target - *ph;
    int failures = 0;
    while (*ph < target) {
        if (dp > target - *ph)
            dp = target - *ph;
        /* The factor left by the last corrector (one tiny step away) serves the
         * predictor. */
        if (!w->factored) {
            if (evaluate(m, x, *ph, 2, w))
                return bc_error(BC_ERR_NO_CONVERGENCE, "energy: left the domain at P/G = %g", *ph);
            memcpy(w->fac, w->h, sizeof(double) * (size_t)n * (size_t)n);
            w->factored = cholesky(w->fac, n);
            if (!w->factored)
                return march(m, x, ph, target, w);
        }
        cholesky_solve(w->fac, n, w->gv, dx);
        for (int j = 0; j < n; j++)
            xt[j] = x[j] + dp * dx[j];
        double L0 = half_length(m, x);
        int before = w->iterations;
        int s = newton(m, *ph + dp, xt, w);
        if (s == SOLVE_OK && fabs(half_length(m, xt) - L0) <= 0.5 * m->half_length) {
            memcpy(x, xt, sizeof(double) * (size_t)n);
            *ph += dp;
            if (w->iterations - before <= 4)
                dp *= 2.0;
            failures = 0;
        } else {
            w->factored = false;
            dp *= 0.5;
            if (++failures >= 3)
                return march(m, x, ph, target, w);
        }
    }
    return BC_OK;
}

/* ---- Public functions ----------------------------------------------------------------- */

static int membrane_edge(const bc_energy_def *d, const bc_profile *p, double *psi_m)
{
    switch (d->edge) {
    case BC_ENERGY_EDGE_CAST:
        if (!(p->membrane_half_angle > 0 && p->membrane_half_angle <= 0.75 * BC_PI))
            return bc_error(BC_ERR_INVALID,
                            "profile.membrane_half_angle = %g rad with energy.edge = "
                            "BC_ENERGY_EDGE_CAST: must be known and in (0, 3 pi/4] (use "
                            "BC_ENERGY_EDGE_THICKNESS for a measured profile)",
                            p->membrane_half_angle);
        *psi_m = p->membrane_half_angle;
        return BC_OK;
    case BC_ENERGY_EDGE_ANGLE:
        *psi_m = d->edge_angle;
        return BC_OK;
    default: {
        double target = d->edge_ratio * p->h[0];
        for (int i = 1; i < p->n; i++) {
            if (p->h[i] < target)
                continue;
            double lo = p->psi[i - 1], hi = p->psi[i];
            for (int it = 0; it < 200 && hi - lo > 1e-15; it++) {
                double mid = 0.5 * (lo + hi);
                if (bc_profile_thickness(p, mid) < target)
                    lo = mid;
                else
                    hi = mid;
            }
            *psi_m = 0.5 * (lo + hi);
            if (*psi_m > 0.75 * BC_PI)
                return bc_error(BC_ERR_INVALID,
                                "energy: the wall reaches edge_ratio h(0) = %g m only at psi = "
                                "%g rad: the membrane's half-angle must be <= 3 pi/4 (lower "
                                "energy.edge_ratio = %g)",
                                target, *psi_m, d->edge_ratio);
            return BC_OK;
        }
        return bc_error(BC_ERR_INVALID,
                        "energy: the wall never reaches edge_ratio h(0) = %g x %g m = %g m "
                        "(the profile is thinner everywhere): lower energy.edge_ratio or use "
                        "BC_ENERGY_EDGE_ANGLE",
                        d->edge_ratio, p->h[0], target);
    }
    }
}

int bc_energy_prepare(const bc_energy_def *def, const bc_profile *profile, bc_energy_model *out)
{
    int s;
    if (!out)
        return bc_error(BC_ERR_INVALID, "energy: output model is NULL");
    memset(out, 0, sizeof *out);
    if ((s = validate_def(def)) || (s = validate_profile(profile)))
        return s;
    bc_elastic shape;
    if ((s = law_shape(&def->elastic, &shape)))
        return s;
    double psi_m = NAN;
    if ((s = membrane_edge(def, profile, &psi_m)))
        return s;
    const bc_profile *p = profile;
    double R = p->radius, hf = p->h[0] / R;

    double qv[Q_COUNT], qb[Q_COUNT];
    integrate(p, 0.0, BC_PI, qv);
    integrate(p, psi_m, BC_PI, qb);
    double av = 2.0 * qv[Q_VOID_AREA], mv = 2.0 * qv[Q_VOID_MOMENT];
    double ab = 2.0 * qb[Q_SOLID_AREA], mb = 2.0 * qb[Q_SOLID_MOMENT];
    double ib0 = 2.0 * qb[Q_SOLID_INERTIA];
    double yb = mb / ab, ib = ib0 - ab * yb * yb;

    bc_energy_model *m = out;
    m->variant = def->variant;
    m->tolerance = def->tolerance;
    m->max_iterations = def->max_iterations;
    m->law = shape;
    m->ab = ab;
    m->ib = ib;
    double re;
    if (def->variant == BC_ENERGY_ARC) {
        double rm = 1.0 - 0.5 * hf;
        m->segments = 1;
        m->seg_length[0] = rm * psi_m;
        m->seg_volume[0] = 2.0 * hf * rm * psi_m;
        re = rm;
        m->arc_height = rm * sin(psi_m) / psi_m - yb;
    } else {
        int N = def->segments;
        m->segments = N;
        for (int i = 0; i < N; i++) {
            double q[Q_COUNT];
            integrate(p, psi_m * i / N, psi_m * (i + 1) / N, q);
            m->seg_length[i] = q[Q_MID_LENGTH];
            m->seg_volume[i] = 2.0 * q[Q_VOLUME];
        }
        re = 1.0 - 0.5 * bc_profile_thickness(p, psi_m) / R;
        m->arc_height = NAN;
    }
    m->half_length = 0;
    for (int i = 0; i < m->segments; i++)
        m->half_length += m->seg_length[i];
    m->a = re * sin(psi_m);
    m->yc = re * cos(psi_m) - yb;
    arc g;
    if (arc_eval(m->half_length, m->a, m->yc, NAN, false, &g))
        return bc_error(BC_ERR_INVALID,
                        "energy: the membrane (half-angle %g rad) is no longer than its chord",
                        psi_m);
    m->theta0 = g.theta;
    m->area0 = g.area;
    double sv = mv - yb * av;
    m->region_area = av - g.area;
    m->region_moment = sv - g.moment;

    m->radius = R;
    m->membrane_thickness = p->h[0];
    m->membrane_half_angle = psi_m;
    m->base_area = ab * R * R;
    m->base_centroid_y = yb * R;
    m->base_second_moment = ib * R * R * R * R;
    m->void_area = av * R * R;
    m->void_first_moment = sv * R * R * R;
    m->membrane_length = 2.0 * m->half_length * R;
    m->chord_half_width = m->a * R;
    m->chord_height = m->yc * R;
    return BC_OK;
}

static int check_model(const bc_energy_model *m)
{
    if (!m)
        return bc_error(BC_ERR_INVALID, "energy: model is NULL");
    if (!(m->radius > 0) || m->segments < 1 || m->segments > BC_ENERGY_MAX_SEGMENTS ||
        m->variant < BC_ENERGY_BULGE || m->variant > BC_ENERGY_BULGE_RIGID ||
        !(m->half_length > 0) || m->max_iterations < 1 || !(m->tolerance > 0) || m->law.model < 0 ||
        m->law.model >= BC_ELASTIC_MODELS ||
        (m->law.model != BC_ELASTIC_NEO_HOOKEAN && m->law.shear_modulus != 1.0))
        return bc_error(BC_ERR_INVALID, "energy: model is not prepared (use bc_energy_prepare)");
    return BC_OK;
}

static void fill_failed(bc_energy_point *pt, const work *w)
{
    pt->pressure = NAN;
    pt->kappa = NAN;
    pt->hoop_stretch = NAN;
    pt->axial_strain = NAN;
    pt->membrane_stretch_max = NAN;
    pt->volume = NAN;
    pt->volume_ratio = NAN;
    pt->dp_dv = NAN;
    pt->stable_pressure = 0;
    pt->limit_point = 0;
    pt->converged = 0;
    pt->iterations = w ? w->iterations : 0;
    pt->residual = w ? w->residual : NAN;
}

/* The rest void area [R^2]. */
static double rest_volume(const bc_energy_model *m) { return m->region_area + m->area0; }

/* dph/dV along the branch at (x, ph), from the bordered system in V (finite at the limit
 * point, where dP/dV = 0), and whether the Hessian of Pi is positive definite. A scratch
 * copy of the work: the caller's factor serves its next predictor. */
static int branch_slope(const bc_energy_model *m, const double *x, double ph, const work *w,
                        double *slope, bool *definite)
{
    work t = *w;
    int n = unknowns(m);
    double tan[NMAX + 1];
    if (branch_tangent(m, BY_VOLUME, x, ph, tan, &t))
        return -1;
    *slope = tan[n];
    memcpy(t.fac, t.h, sizeof(double) * (size_t)n * (size_t)n);
    *definite = cholesky(t.fac, n);
    return 0;
}

static void fill_point(const bc_energy_model *m, const double *x, double ph, double G, work *w,
                       bool limit, bc_energy_point *pt)
{
    int n = unknowns(m);
    double slope = NAN, R2 = m->radius * m->radius;
    bool definite = false;
    if (w->factored) {
        /* After a Newton solve at fixed P: dV/dP = grad V^T H^-1 grad V from the factor and
         * grad V of its last iterate, one converged step (below the tolerance) away. */
        double u[NMAX], s = 0.0;
        cholesky_solve(w->fac, n, w->gv, u);
        for (int j = 0; j < n; j++)
            s += w->gv[j] * u[j];
        slope = 1.0 / s;
        definite = true;
    } else if (branch_slope(m, x, ph, w, &slope, &definite)) {
        slope = NAN;
    }
    evaluate(m, x, ph, 0, w);
    pt->pressure = ph * G;
    pt->kappa = x[n - 1] / m->radius;
    pt->hoop_stretch = w->length / m->half_length;
    pt->axial_strain = x[n - 2];
    pt->membrane_stretch_max = w->stretch_max;
    double v0 = rest_volume(m);
    pt->volume = (v0 + w->dv) * R2;
    pt->volume_ratio = 1.0 + w->dv / v0;
    /* At the limit point dP/dV vanishes to the bracketing's accuracy: reported as 0. */
    pt->dp_dv = limit ? 0.0 : isfinite(slope) ? slope * G / R2 : 0.0;
    pt->stable_pressure = !limit && slope > 0 && definite;
    pt->limit_point = limit ? 1 : 0;
    pt->converged = 1;
    pt->iterations = w->iterations;
    pt->residual = w->residual;
}

static void work_init(const bc_energy_model *m, work *w)
{
    w->theta = m->theta0;
    w->iterations = 0;
    w->residual = 0.0;
    w->factored = false;
}

int bc_energy_model_unknowns(const bc_energy_model *m)
{
    if (check_model(m))
        return 0;
    return unknowns(m);
}

int bc_energy_model_state(const bc_energy_model *m, double shear_modulus, double pressure,
                          double *x, bc_energy_point *point)
{
    int s;
    if (!point)
        return bc_error(BC_ERR_INVALID, "energy: output point is NULL");
    fill_failed(point, NULL);
    if ((s = check_model(m)) || (s = bc_check_positive("shear_modulus", shear_modulus, "Pa")) ||
        (s = bc_check_range("pressure", pressure, "Pa", 0, false, 1e9, false)))
        return s;
    work w;
    work_init(m, &w);
    double xs[NMAX] = {0};
    double ph = 0.0;
    s = advance(m, xs, &ph, pressure / shear_modulus, &w);
    if (s < 0) {
        fill_failed(point, &w);
        return s;
    }
    fill_point(m, xs, ph, shear_modulus, &w, s == BC_LIMIT_POINT, point);
    if (s == BC_LIMIT_POINT)
        bc_error(BC_LIMIT_POINT,
                 "pressure = %g Pa: above the limit pressure %g Pa of the membrane (P R / (G h_f) "
                 "= %g)",
                 pressure, point->pressure,
                 point->pressure * m->radius / (shear_modulus * m->membrane_thickness));
    if (x)
        memcpy(x, xs, sizeof(double) * (size_t)unknowns(m));
    return s;
}

int bc_energy_model_curvature(const bc_energy_model *m, double shear_modulus, double pressure,
                              bc_energy_point *point)
{
    return bc_energy_model_state(m, shear_modulus, pressure, NULL, point);
}

int bc_energy_model_sweep(const bc_energy_model *m, double shear_modulus, double p_max, int n,
                          bc_energy_point *points, int *count)
{
    int s;
    if (count)
        *count = 0;
    if (!points || !count)
        return bc_error(BC_ERR_INVALID, "energy: sweep output (points, count) is NULL");
    if ((s = check_model(m)) || (s = bc_check_positive("shear_modulus", shear_modulus, "Pa")) ||
        (s = bc_check_positive("p_max", p_max, "Pa")))
        return s;
    if (n < 1)
        return bc_error(BC_ERR_INVALID, "energy: sweep of n = %d points: must be >= 1", n);
    work w;
    work_init(m, &w);
    double x[NMAX] = {0};
    double ph = 0.0;
    for (int i = 0; i < n; i++) {
        w.iterations = 0;
        double target = p_max * (i + 1) / n / shear_modulus;
        s = advance(m, x, &ph, target, &w);
        if (s < 0) {
            fill_failed(&points[i], &w);
            *count = i + 1;
            return s;
        }
        fill_point(m, x, ph, shear_modulus, &w, s == BC_LIMIT_POINT, &points[i]);
        *count = i + 1;
        if (s == BC_LIMIT_POINT)
            return bc_error(
                BC_LIMIT_POINT,
                "energy: limit point at %g Pa (P R / (G h_f) = %g), below p_max = "
                "%g Pa",
                points[i].pressure,
                points[i].pressure * m->radius / (shear_modulus * m->membrane_thickness), p_max);
    }
    return BC_OK;
}

int bc_energy_model_limit(const bc_energy_model *m, double shear_modulus, bc_energy_point *point)
{
    int s;
    if (!point)
        return bc_error(BC_ERR_INVALID, "energy: output point is NULL");
    fill_failed(point, NULL);
    if ((s = check_model(m)) || (s = bc_check_positive("shear_modulus", shear_modulus, "Pa")))
        return s;
    work w;
    work_init(m, &w);
    double x[NMAX] = {0};
    double ph = 0.0;
    s = march(m, x, &ph, INFINITY, &w);
    if (s != BC_LIMIT_POINT) {
        fill_failed(point, &w);
        return s < 0 ? s : bc_error(BC_ERR_NO_CONVERGENCE, "energy: no limit point found");
    }
    fill_point(m, x, ph, shear_modulus, &w, true, point);
    return BC_OK;
}

/* Continuation in the void volume from (x, *ph) to the volume change target [R^2]: Euler
 * predictor on the branch's tangent (dx/dV, dph/dV), bordered Newton corrector, the step
 * halved on failure or when the membrane's length jumps (another branch), grown after an
 * easy corrector. On return x, *ph hold the last point reached. */
static int follow_volume(const bc_energy_model *m, double target, double *x, double *ph, work *w)
{
    int n = unknowns(m);
    double ta[NMAX + 1], xb[NMAX], pb;
    double v0 = rest_volume(m), scale = m->half_length;
    if (branch_tangent(m, BY_VOLUME, x, *ph, ta, w))
        return bc_error(BC_ERR_SINGULAR, "energy: singular branch at P/G = %g", *ph);
    double v = w->dv, dv = 0.01 * v0;
    while (v < target) {
        double step = fmin(dv, target - v);
        double L0 = half_length(m, x);
        int before = w->iterations;
        bool ok = branch_point(m, BY_VOLUME, v + step, x, *ph, ta, v, xb, &pb, w) == SOLVE_OK &&
                  fabs(half_length(m, xb) - L0) <= 0.1 * scale;
        double tb[NMAX + 1];
        if (ok && branch_tangent(m, BY_VOLUME, xb, pb, tb, w) == 0) {
            memcpy(x, xb, sizeof(double) * (size_t)n);
            memcpy(ta, tb, sizeof(double) * (size_t)(n + 1));
            *ph = pb;
            v = step < target - v ? v + step : target;
            if (w->iterations - before <= 4)
                dv = fmin(1.5 * dv, 0.05 * v0);
            continue;
        }
        dv *= 0.5;
        if (dv < 1e-12 * v0) {
            if (m->law.model == BC_ELASTIC_GENT)
                return bc_error(BC_ERR_NO_CONVERGENCE,
                                "energy: the branch cannot be followed past a void volume "
                                "ratio of %.9g (P/G = %g): the membrane's chains lock there "
                                "(Gent, Jm = %g)",
                                1.0 + v / v0, *ph, m->law.jm);
            return bc_error(BC_ERR_NO_CONVERGENCE,
                            "energy: the branch cannot be followed past a void volume ratio "
                            "of %.9g (P/G = %g)",
                            1.0 + v / v0, *ph);
        }
    }
    return BC_OK;
}

int bc_energy_model_at_volume(const bc_energy_model *m, double shear_modulus, double volume_ratio,
                              bc_energy_point *point)
{
    int s;
    if (!point)
        return bc_error(BC_ERR_INVALID, "energy: output point is NULL");
    fill_failed(point, NULL);
    if ((s = check_model(m)) || (s = bc_check_positive("shear_modulus", shear_modulus, "Pa")) ||
        (s = bc_check_range("volume_ratio", volume_ratio, "", 1.0, false, 1e3, false)))
        return s;
    work w;
    work_init(m, &w);
    double x[NMAX] = {0};
    double ph = 0.0;
    s = follow_volume(m, (volume_ratio - 1.0) * rest_volume(m), x, &ph, &w);
    if (s < 0) {
        fill_failed(point, &w);
        return s;
    }
    fill_point(m, x, ph, shear_modulus, &w, false, point);
    return BC_OK;
}

/* ---- the pump: a volume-controlled branch followed from state to state ---------------- */

struct bc_energy_pump {
    const bc_energy_model *m;
    double shear_modulus;
    double x[NMAX];
    double ph;
    double ratio; /* the volume ratio reached */
    work w;
};

int bc_energy_pump_create(const bc_energy_model *m, double shear_modulus, bc_energy_pump **out)
{
    int s;
    if (!out)
        return bc_error(BC_ERR_INVALID, "energy pump: the output is NULL");
    *out = NULL;
    if ((s = check_model(m)) || (s = bc_check_positive("shear_modulus", shear_modulus, "Pa")))
        return s;
    bc_energy_pump *p = bc_calloc(1, sizeof *p);
    if (!p)
        return bc_error(BC_ERR_NOMEM, "energy pump: out of memory");
    p->m = m;
    p->shear_modulus = shear_modulus;
    p->ratio = 1.0;
    work_init(m, &p->w);
    p->w.dv = 0.0;
    *out = p;
    return BC_OK;
}

int bc_energy_pump_copy(const bc_energy_pump *p, bc_energy_pump **out)
{
    if (!p || !out)
        return bc_error(BC_ERR_INVALID, "energy pump: NULL");
    *out = bc_malloc(sizeof **out);
    if (!*out)
        return bc_error(BC_ERR_NOMEM, "energy pump: out of memory");
    **out = *p;
    return BC_OK;
}

void bc_energy_pump_destroy(bc_energy_pump *p) { bc_free(p); }

int bc_energy_pump_advance(bc_energy_pump *p, double volume_ratio, bc_energy_point *point)
{
    int s;
    if (!p || !point)
        return bc_error(BC_ERR_INVALID, "energy pump: NULL");
    fill_failed(point, NULL);
    if ((s = bc_check_range("volume_ratio", volume_ratio, "", p->ratio, false, 1e3, false)))
        return s;
    const bc_energy_model *m = p->m;
    double v0 = rest_volume(m);
    s = volume_ratio > p->ratio
            ? follow_volume(m, (volume_ratio - 1.0) * v0, p->x, &p->ph, &p->w)
            : BC_OK;
    if (s < 0) {
        evaluate(m, p->x, p->ph, 0, &p->w); /* back to the last converged state */
        fill_failed(point, &p->w);
        return s;
    }
    p->ratio = volume_ratio;
    fill_point(m, p->x, p->ph, p->shear_modulus, &p->w, false, point);
    return BC_OK;
}

int bc_energy_model_potential(const bc_energy_model *m, double shear_modulus, double pressure,
                              const double *x, double *pi, double *gradient, double *hessian)
{
    int s;
    if ((s = check_model(m)) || (s = bc_check_positive("shear_modulus", shear_modulus, "Pa")) ||
        (s = bc_check_range("pressure", pressure, "Pa", -1e9, false, 1e9, false)))
        return s;
    if (!x)
        return bc_error(BC_ERR_INVALID, "energy: unknowns x is NULL");
    work w;
    work_init(m, &w);
    int level = hessian ? 2 : gradient ? 1 : 0;
    if (evaluate(m, x, pressure / shear_modulus, level, &w))
        return bc_error(BC_ERR_INVALID,
                        "energy: the unknowns are outside the model's domain (a stretch <= 0, "
                        "a membrane shorter than its chord, or a Gent membrane's chains at "
                        "or past their lock)");
    double scale = shear_modulus * m->radius * m->radius;
    int n = unknowns(m);
    if (pi)
        *pi = w.pi * scale;
    if (gradient)
        for (int j = 0; j < n; j++)
            gradient[j] = w.g[j] * scale;
    if (hessian)
        for (int j = 0; j < n * n; j++)
            hessian[j] = w.h[j] * scale;
    return BC_OK;
}

int bc_energy_curvature(const bc_energy_def *def, const bc_profile *profile, double shear_modulus,
                        double pressure, bc_energy_point *point)
{
    if (point)
        fill_failed(point, NULL);
    bc_energy_model m;
    int s = bc_energy_prepare(def, profile, &m);
    if (s)
        return s;
    return bc_energy_model_curvature(&m, shear_modulus, pressure, point);
}

int bc_energy_sweep(const bc_energy_def *def, const bc_profile *profile, double shear_modulus,
                    double p_max, int n, bc_energy_point *points, int *count)
{
    if (count)
        *count = 0;
    bc_energy_model m;
    int s = bc_energy_prepare(def, profile, &m);
    if (s)
        return s;
    return bc_energy_model_sweep(&m, shear_modulus, p_max, n, points, count);
}
