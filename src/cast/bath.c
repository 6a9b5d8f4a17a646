/* The bath: the static free surface of the liquid collected at the bottom of the tube.
 *
 * Cross-section of the horizontal tube, origin on its axis, y up, psi the central angle
 * from the top. The upper wall carries the drained film (drainage.c, bc_film_thickness:
 * the exact solution by characteristics from the deposited h_i, which keeps the memory of
 * its start; its late-time limit is the similarity shape h_apex g(psi)), whose inner
 * surface is r_f(psi) = R - h(psi). The rest of the liquid sits at the bottom, below an air
 * void. Parametrised by its arc length s from its lowest point (0, y0), going right with
 * tangent angle theta, the free surface obeys Young-Laplace with hydrostatics:
 *
 *   dx/ds = cos theta,  dy/ds = sin theta,  dtheta/ds = k0 + (y - y0) / l_c^2,
 *
 * l_c = sqrt(gamma / (rho g)) the capillary length, k0 > 0 the curvature at the bottom
 * (the air pressure minus the liquid's at y0, over gamma). The surface meets the film
 * tangentially (zero contact angle, the film being the same liquid) at psi*:
 *
 *   (x, y)(S) = r_f(psi*) (sin psi*, cos psi*),
 *   theta(S)  = pi - psi* - delta(psi*),  tan delta = -r_f'(psi*) / r_f(psi*),
 *
 * delta being the tilt of the film's inner surface from the circle of radius r_f(psi*):
 * the junction is tangent to the film itself, not to that circle, so the matched profile
 * h(psi) has a continuous slope (delta is about 0.5 degree for h_apex = 0.06 R). The
 * liquid area is conserved: the void, bounded by the film for |psi| < psi* and by the
 * free surface below, has the area A the bubble left, pi (R - h_i)^2. By Green's theorem
 *
 *   A = 2 [ m(S) - y0 x(S) / 2 + (1/2) int_0^psi* r_f^2 dpsi ],
 *   m(s) = (1/2) int_0^s (x sin theta - (y - y0) cos theta) ds',
 *
 * and r_f^2 = R^2 - 2 R h + h^2, where int_0^psi h is in closed form (bc_film_integral,
 * the mass balance along the characteristic), so only int h^2 needs a quadrature:
 * 8-point Gauss-Legendre panels of at most 0.8 rad and 0.3 of their distance to pi
 * (where h may grow like (pi - psi)^(-1/3)), the whole panels computed once per solve,
 * exact to rounding up to psi* = PSI_MAX.
 *
 * Method. Lengths in units of R, b = (R / l_c)^2, K0 = k0 R, q = ln K0 (K0 is
 * exponentially small for a flat pool). For given (q, S) the shape (x, y - y0)(s) is fixed
 * and independent of y0: it is integrated with classical RK4 at a fixed number of steps
 * over [0, S], carrying (cos theta, sin theta) instead of theta (no trigonometric call in
 * the loop). Three unknowns (q, S, psi*), three conditions (tangent angle, contact
 * abscissa, area; the contact height then gives y0), solved by Newton's method with a
 * backtracking line search. The Jacobian comes from the sensitivities to q and S, the
 * variational equations integrated by RK4 alongside the state with fewer steps (see
 * jacobian()); the film's d2h/dpsi2 there is a central difference of its exact slope.
 * Because the step count is fixed, the discrete problem is smooth in the
 * unknowns and its solution converges at order 4 in the step count.
 *
 * The starting point comes from the exact first integral of the equations,
 * cos theta = 1 - k0 (y - y0) - (y - y0)^2 / (2 l_c^2), which gives the curvature along
 * the surface in closed form, kappa(theta) = sqrt(k0^2 + 4 sin^2(theta/2) / l_c^2), and
 * x, s as quadratures in theta. For a trial psi*, the contact abscissa fixes q (a monotone
 * one-dimensional problem); the void area then grows with psi*, which is found by
 * bracketed false position. (When the film thickens enough towards the bottom the area
 * reaches a maximum first; a larger void leaves no bath: BC_ERR_INFEASIBLE. On the exact
 * film from a uniform start that cannot happen: the film holds at most the deposited
 * liquid, less what has drained to the bottom, and the O(h^2/R^2) difference between the
 * lubrication film's mass, int h, and its area, int (R h - h^2/2), is on the bath's side.
 * A film that has hardly drained leaves a vanishing bath near the bottom, whose area grows
 * like (pi - psi*)^5: psi* up to pi - 1e-3 resolves baths down to ~1e-13 of the void
 * (below that, BC_ERR_INFEASIBLE with the limit: the deposited area still kept to that
 * level). There the problem is ill-conditioned (psi* hardly changes the area) and the
 * full Newton step stalls: a nested polish follows, (q, S) solved at fixed psi* and psi*
 * by Newton on the reduced area, see polish().) This nested
 * solve is robust from Bo = 1e-4 to 1e4 and lands within the RK4 truncation of the
 * discrete solution (1e-8 at 256 steps for Bo < 10, 1e-5 at Bo = 100), so that Newton
 * needs one to three steps.
 *
 * Assumptions: a static 2D section (no axial flow; the bath is long compared with R),
 * uniform surface tension, zero contact angle on the film, the film of the drainage model
 * (leading-order lubrication, no capillarity) up to psi*. Validated for Bond numbers a^2 / l_c^2
 * from 0.01 to 100 (a = r_f(psi*)); the solver also works outside that range. Limits: Bo -> 0, a
 * circular void of area A touching the apex (psi* and the spread of curvature are O(Bo)); Bo >> 1,
 * a flat pool whose menisci rise 2 l_c sin(theta_w / 2) over a width of a few l_c.
 *
 * References: Jones, Jambon-Puillet, Marthelot & Brun, Nature 599, 229 (2021) (bubble
 * casting); de Gennes, Brochard-Wyart & Quere, Capillarity and Wetting Phenomena (2004),
 * ch. 2 (menisci and the capillary length); docs/models/cast.md. */
#include "bubblecast/cast.h"

#include "core/core.h"

#include <math.h>
#include <stdbool.h>
#include <string.h>

#define BATH_MIN_STEPS 8
/* Largest contact angle psi* tried: the film may diverge at the bottom, and a bath this
 * close to it holds ~(2/45) Bo (1e-3)^5 of the void's area, below the tolerance. */
#define PSI_MAX (BC_PI - 1e-3)
/* Smallest film inner radius accepted at the contact, in units of R. */
#define R_FILM_MIN 0.05

bc_bath_def bc_bath_def_default(void)
{
    bc_bath_def d;
    d.steps = 256;
    d.tolerance = 1e-12;
    d.max_iterations = 100;
    return d;
}

/* ---- Gauss-Legendre rules (nodes on [-1, 1], positive half; roots of P_8, P_12) ------ */

static const double gl8_x[4] = {0.96028985649753629, 0.79666647741362684, 0.52553240991632899,
                                0.18343464249564981};
static const double gl8_w[4] = {0.10122853629037618, 0.22238103445337445, 0.31370664587788738,
                                0.36268378337836199};
static const double gl4_x[2] = {0.86113631159405258, 0.33998104358485626};
static const double gl4_w[2] = {0.34785484513745386, 0.65214515486254614};
static const double gl12_x[6] = {0.98156063424671924, 0.9041172563704748,  0.76990267419430469,
                                 0.58731795428661748, 0.36783149899818018, 0.12523340851146894};
static const double gl12_w[6] = {0.047175336386511835, 0.10693932599531857, 0.16007832854334633,
                                 0.20316742672306584,  0.23349253653835478, 0.24914704581340288};

/* ---- The film's inner surface ------------------------------------------------------- */

/* Panels of the quadrature of int H^2: at most 0.8 rad, and at most 0.3 of their distance
 * to pi, where the film may thicken without bound (tau > 3/2; h ~ (pi - psi)^(-1/3)). */
#define FILM_PANELS 64

typedef struct problem {
    bc_film film; /* the film in units of R (h_i / R, tau); h_i = 0: bare wall */
    double hh;    /* h_apex / R */
    double b;     /* (R / l_c)^2 */
    double A;     /* void area / R^2 */
    int steps;
    /* Last film area computed by quadrature: psi, area, r^2 and its derivative there. */
    double ref_psi, ref_area, ref_f, ref_df;
    /* int_0^a[k] H^2 over whole panels, filled as far as the solve has needed. */
    int panels;
    double panel_a[FILM_PANELS + 1], panel_sum[FILM_PANELS + 1];
} problem;

/* The film surface at psi, in units of R. */
typedef struct film_point {
    double psi;
    double H, dH;        /* film thickness h / R and its psi derivative */
    double r, dr;        /* r_f / R = 1 - H and its psi derivative */
    double tangent;      /* theta_w = pi - psi - delta: the surface's tangent, going up */
    double x, y, dx, dy; /* the point and its psi derivative */
} film_point;

static void film_point_at(const problem *p, double psi, film_point *f)
{
    double H = 0.0, dH = 0.0;
    if (p->hh > 0) {
        H = bc_film_thickness(&p->film, psi);
        dH = bc_film_slope(&p->film, psi);
    }
    double r = 1.0 - H, dr = -dH;
    double sn = sin(psi), cs = cos(psi);
    f->psi = psi;
    f->H = H;
    f->dH = dH;
    f->r = r;
    f->dr = dr;
    f->tangent = BC_PI - psi - atan(-dr / r);
    f->x = r * sn;
    f->y = r * cs;
    f->dx = dr * sn + r * cs;
    f->dy = dr * cs - r * sn;
}

/* d theta_w / d psi, for the Jacobian only. theta_w = pi - psi - atan(u), u = H' / (1 - H),
 * needs H'': a central difference of the exact slope (relative error about 1e-10, which
 * only slows Newton's convergence by that factor and leaves the solution unchanged). */
static double film_dtangent(const problem *p, const film_point *f)
{
    if (!(p->hh > 0))
        return -1.0;
    double d = 1e-5 * fmin(1.0, BC_PI - f->psi), lo = f->psi - d < 0 ? 0.0 : f->psi - d;
    double d2H =
        (bc_film_slope(&p->film, f->psi + d) - bc_film_slope(&p->film, lo)) / (f->psi + d - lo);
    double r = f->r, u = f->dH / r, du = (d2H * r + f->dH * f->dH) / (r * r);
    return -1.0 - du / (1.0 + u * u);
}

/* int_a^b H^2 dpsi, Gauss-Legendre with 4 or 8 points. */
static double film_h2_panel(const problem *p, double a, double b, bool exact)
{
    double mid = 0.5 * (a + b), half = 0.5 * (b - a), sum = 0.0;
    if (exact) {
        for (int i = 0; i < 4; i++) {
            double ha = bc_film_thickness(&p->film, mid - half * gl8_x[i]);
            double hb = bc_film_thickness(&p->film, mid + half * gl8_x[i]);
            sum += gl8_w[i] * (ha * ha + hb * hb);
        }
    } else {
        for (int i = 0; i < 2; i++) {
            double ha = bc_film_thickness(&p->film, mid - half * gl4_x[i]);
            double hb = bc_film_thickness(&p->film, mid + half * gl4_x[i]);
            sum += gl4_w[i] * (ha * ha + hb * hb);
        }
    }
    return half * sum;
}

/* int_0^psi H^2 dpsi: whole panels (8 points each, computed once per solve and kept),
 * then the part of the last panel, with 8 points (exact) or 4 (starting guesses). On
 * those panels the error is at rounding level up to PSI_MAX, for the exact film at any
 * tau as for its similarity limit (checked through the void area against independent
 * Simpson and outline integrations: test_bath, test_cast, to 1e-13). */
static double film_h2_integral(problem *p, double psi, bool exact)
{
    if (p->panels == 0) {
        p->panel_a[0] = 0.0;
        p->panel_sum[0] = 0.0;
    }
    int k = 0;
    while (k < FILM_PANELS) {
        if (k == p->panels) {
            double a = p->panel_a[k], w = 0.3 * (BC_PI - a);
            w = w < 0.8 ? w : 0.8;
            p->panel_a[k + 1] = a + w;
            p->panel_sum[k + 1] = p->panel_sum[k] + film_h2_panel(p, a, a + w, true);
            p->panels++;
        }
        if (p->panel_a[k + 1] > psi)
            break;
        k++;
    }
    return p->panel_sum[k] + film_h2_panel(p, p->panel_a[k], psi, exact);
}

/* (1/2) int_0^psi r_f^2 dpsi in units of R^2: r_f^2 = 1 - 2 H + H^2, int H in closed form
 * (bc_film_integral), int H^2 by quadrature. */
static double film_area(problem *p, const film_point *f, bool exact)
{
    double psi = f->psi;
    if (!(p->hh > 0))
        return 0.5 * psi;
    double h1 = bc_film_integral(&p->film, psi);
    return 0.5 * (psi - 2.0 * h1 + film_h2_integral(p, psi, exact));
}

/* ---- RK4 shooting with sensitivities -------------------------------------------------- */

/* State (x, z, c, s, m) with z = y - y0, (c, s) = (cos, sin) theta, m the swept area;
 * then its derivatives with respect to q = ln K0 and to S. Independent variable
 * tau = s / S in [0, 1]. */
#define NSTATE 5
#define NFULL  15

static inline void state_rhs(const double *Y, double K0, double S, double b, double *F)
{
    double x = Y[0], z = Y[1], c = Y[2], s = Y[3];
    double kappa = K0 + b * z;
    double fc = -kappa * s, fs = kappa * c, fm = 0.5 * (x * s - z * c);
    F[0] = S * c;
    F[1] = S * s;
    F[2] = S * fc;
    F[3] = S * fs;
    F[4] = S * fm;
}

static inline void full_rhs(const double *Y, double K0, double S, double b, double *F)
{
    double x = Y[0], z = Y[1], c = Y[2], s = Y[3];
    double kappa = K0 + b * z;
    double fc = -kappa * s, fs = kappa * c, fm = 0.5 * (x * s - z * c);
    F[0] = S * c;
    F[1] = S * s;
    F[2] = S * fc;
    F[3] = S * fs;
    F[4] = S * fm;
    const double *v = Y + 5;
    F[5] = S * v[2];
    F[6] = S * v[3];
    F[7] = -S * (b * v[1] * s + kappa * v[3] + K0 * s);
    F[8] = S * (b * v[1] * c + kappa * v[2] + K0 * c);
    F[9] = 0.5 * S * (v[0] * s + x * v[3] - v[1] * c - z * v[2]);
    v = Y + 10;
    F[10] = S * v[2] + c;
    F[11] = S * v[3] + s;
    F[12] = -S * (b * v[1] * s + kappa * v[3]) + fc;
    F[13] = S * (b * v[1] * c + kappa * v[2]) + fs;
    F[14] = 0.5 * S * (v[0] * s + x * v[3] - v[1] * c - z * v[2]) + fm;
}

/* Integrate the state from the bottom point over [0, S], classical RK4 with a fixed step
 * count; the points (x, z, c, s) after each step go to px..ps (index 0 the bottom). */
static void shoot_state(double K0, double S, double b, int steps, double *Y, double *px, double *pz,
                        double *pc, double *ps)
{
    double k1[NSTATE], k2[NSTATE], k3[NSTATE], k4[NSTATE], t[NSTATE];
    for (int j = 0; j < NSTATE; j++)
        Y[j] = 0.0;
    Y[2] = 1.0;
    double h = 1.0 / steps;
    px[0] = 0.0;
    pz[0] = 0.0;
    pc[0] = 1.0;
    ps[0] = 0.0;
    for (int i = 1; i <= steps; i++) {
        state_rhs(Y, K0, S, b, k1);
        for (int j = 0; j < NSTATE; j++)
            t[j] = Y[j] + 0.5 * h * k1[j];
        state_rhs(t, K0, S, b, k2);
        for (int j = 0; j < NSTATE; j++)
            t[j] = Y[j] + 0.5 * h * k2[j];
        state_rhs(t, K0, S, b, k3);
        for (int j = 0; j < NSTATE; j++)
            t[j] = Y[j] + h * k3[j];
        state_rhs(t, K0, S, b, k4);
        for (int j = 0; j < NSTATE; j++)
            Y[j] += h / 6.0 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]);
        px[i] = Y[0];
        pz[i] = Y[1];
        pc[i] = Y[2];
        ps[i] = Y[3];
    }
}

/* The same integration with the sensitivities to q and S: the variational equations
 * integrated by the same RK4 give the exact derivatives of the discrete solution. The
 * state part is computed by the same operations as in shoot_state. */
static void shoot_full(double K0, double S, double b, int steps, double *Y)
{
    double k1[NFULL], k2[NFULL], k3[NFULL], k4[NFULL], t[NFULL];
    for (int j = 0; j < NFULL; j++)
        Y[j] = 0.0;
    Y[2] = 1.0;
    double h = 1.0 / steps;
    for (int i = 1; i <= steps; i++) {
        full_rhs(Y, K0, S, b, k1);
        for (int j = 0; j < NFULL; j++)
            t[j] = Y[j] + 0.5 * h * k1[j];
        full_rhs(t, K0, S, b, k2);
        for (int j = 0; j < NFULL; j++)
            t[j] = Y[j] + 0.5 * h * k2[j];
        full_rhs(t, K0, S, b, k3);
        for (int j = 0; j < NFULL; j++)
            t[j] = Y[j] + h * k3[j];
        full_rhs(t, K0, S, b, k4);
        for (int j = 0; j < NFULL; j++)
            Y[j] += h / 6.0 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]);
    }
}

/* ---- The three conditions ------------------------------------------------------------ */

/* The film area at f, by quadrature or, within 0.004 rad of the last quadrature, by the
 * end-corrected trapezoidal rule on r^2 (error below d^5 max|d^4 r^2/dpsi^4| / 1440, under
 * 1e-16 there): once near the solution the Newton iterates move by less than that, and
 * each quadrature costs 8 to 32 evaluations of g. */
static double film_area_cached(problem *p, const film_point *f)
{
    double fb = f->r * f->r, dfb = 2.0 * f->r * f->dr, d = f->psi - p->ref_psi;
    if (p->hh > 0 && fabs(d) <= 0.004)
        return p->ref_area + 0.5 * (0.5 * d * (p->ref_f + fb) + d * d / 12.0 * (p->ref_df - dfb));
    p->ref_psi = f->psi;
    p->ref_area = film_area(p, f, true);
    p->ref_f = fb;
    p->ref_df = dfb;
    return p->ref_area;
}

typedef struct evaluation {
    double u[3];     /* q, S, psi */
    double F[3];     /* tangent angle [rad], contact abscissa [R], area [R^2] */
    double J[3][3];  /* dF_i / du_j */
    double phi;      /* sum of squared scaled residuals */
    double residual; /* largest scaled residual */
    double y0;       /* bottom height [R] */
    double area;     /* void area [R^2] */
    film_point f;
} evaluation;

/* Where the points of the surface go when evaluate() stores them. */
typedef struct trajectory {
    double *x, *z, *c, *s;
} trajectory;

/* The residuals at u, storing the surface's points in *path. False if u is outside the
 * domain of the model. */
static bool evaluate(problem *p, const double *u, const trajectory *path, evaluation *e)
{
    double q = u[0], S = u[1], psi = u[2];
    if (!(isfinite(q) && q < 700 && S > 0 && isfinite(S) && psi > 0 && psi < PSI_MAX))
        return false;
    film_point_at(p, psi, &e->f);
    const film_point *f = &e->f;
    if (!(f->r > R_FILM_MIN))
        return false;
    double Y[NSTATE];
    shoot_state(exp(q), S, p->b, p->steps, Y, path->x, path->z, path->c, path->s);
    double X = Y[0], Z = Y[1], c = Y[2], s = Y[3], m = Y[4];
    double theta = atan2(s, c);
    if (!(isfinite(X) && isfinite(theta) && theta > 0))
        return false;
    double y0 = f->y - Z;
    e->y0 = y0;
    e->area = 2.0 * m - y0 * X + 2.0 * film_area_cached(p, f);
    e->F[0] = theta - f->tangent;
    e->F[1] = X - f->x;
    e->F[2] = e->area - p->A;
    double sc[3] = {e->F[0], e->F[1] / f->r, e->F[2] / p->A};
    e->phi = 0.0;
    e->residual = 0.0;
    for (int i = 0; i < 3; i++) {
        e->phi += sc[i] * sc[i];
        if (fabs(sc[i]) > e->residual)
            e->residual = fabs(sc[i]);
    }
    memcpy(e->u, u, sizeof e->u);
    return isfinite(e->phi);
}

/* The Jacobian of the residuals at e->u. The sensitivities are integrated with fewer
 * steps than the residuals (at least 64, and at least 2 per capillary length): the
 * relative error of about 1e-7 this leaves turns Newton's quadratic convergence into a
 * linear one of that rate, and it saves most of the work of an iteration. */
static bool jacobian(const problem *p, evaluation *e, bool full)
{
    double q = e->u[0], S = e->u[1];
    const film_point *f = &e->f;
    int n = (int)ceil(2.0 * S * sqrt(p->b));
    n = n < 64 ? 64 : n;
    n = n > p->steps || full ? p->steps : n;
    double Y[NFULL];
    shoot_full(exp(q), S, p->b, n, Y);
    double X = Y[0], c = Y[2], s = Y[3], n2 = c * c + s * s;
    double y0 = f->y - Y[1];
    for (int j = 0; j < 2; j++) {
        const double *d = Y + 5 + 5 * j;
        e->J[0][j] = (c * d[3] - s * d[2]) / n2;
        e->J[1][j] = d[0];
        e->J[2][j] = 2.0 * d[4] + X * d[1] - y0 * d[0];
    }
    e->J[0][2] = -film_dtangent(p, f);
    e->J[1][2] = -f->dx;
    e->J[2][2] = -X * f->dy + f->r * f->r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            if (!isfinite(e->J[i][j]))
                return false;
    return true;
}

/* Solve J x = r (3x3, partial pivoting); false if singular. */
static bool solve3(double J[3][3], double *r)
{
    double a[3][4];
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++)
            a[i][j] = J[i][j];
        a[i][3] = r[i];
    }
    for (int k = 0; k < 3; k++) {
        int piv = k;
        for (int i = k + 1; i < 3; i++)
            if (fabs(a[i][k]) > fabs(a[piv][k]))
                piv = i;
        if (!(fabs(a[piv][k]) > 0))
            return false;
        for (int j = 0; j < 4; j++) {
            double t = a[k][j];
            a[k][j] = a[piv][j];
            a[piv][j] = t;
        }
        for (int i = k + 1; i < 3; i++) {
            double l = a[i][k] / a[k][k];
            for (int j = k; j < 4; j++)
                a[i][j] -= l * a[k][j];
        }
    }
    for (int i = 2; i >= 0; i--) {
        double t = a[i][3];
        for (int j = i + 1; j < 3; j++)
            t -= a[i][j] * r[j];
        r[i] = t / a[i][i];
    }
    return isfinite(r[0]) && isfinite(r[1]) && isfinite(r[2]);
}

/* The polish for an ill-conditioned problem: a vanishing bath near the bottom, where the
 * void area grows like (pi - psi*)^5 and hardly depends on psi*. There the full Newton
 * step moves psi* far for a tiny change of the area, and the curvature of the other two
 * conditions stops the line search. Nested instead: for each psi*, (q, S) solve the
 * tangent and abscissa conditions (2x2 Newton), then psi* follows the area by Newton on
 * the reduced function, d area / d psi* = J22 - J2,(q,S) J(q,S)^-1 J(q,S),2 (implicit
 * differentiation), safeguarded by a bracket once the sign has changed. */
static bool solve_at_psi(problem *p, double *u, const trajectory *path, evaluation *e, double tol)
{
    if (!evaluate(p, u, path, e))
        return false;
    for (int it = 0; it < 40; it++) {
        double r0 = fabs(e->F[0]), r1 = fabs(e->F[1] / e->f.r);
        if (fmax(r0, r1) <= tol)
            return true;
        if (!jacobian(p, e, true))
            return false;
        double det = e->J[0][0] * e->J[1][1] - e->J[0][1] * e->J[1][0];
        double dq = (-e->F[0] * e->J[1][1] + e->F[1] * e->J[0][1]) / det;
        double dS = (-e->F[1] * e->J[0][0] + e->F[0] * e->J[1][0]) / det;
        double lambda = 1.0;
        if (fabs(dq) > 1.0)
            lambda = 1.0 / fabs(dq);
        if (fabs(dS) * lambda > 0.3 * u[1])
            lambda = 0.3 * u[1] / fabs(dS);
        double base = r0 * r0 + r1 * r1;
        bool accepted = false;
        evaluation t;
        for (int k = 0; k < 40 && !accepted; k++, lambda *= 0.5) {
            double v[3] = {u[0] + lambda * dq, u[1] + lambda * dS, u[2]};
            if (evaluate(p, v, path, &t)) {
                double a0 = t.F[0], a1 = t.F[1] / t.f.r;
                accepted = a0 * a0 + a1 * a1 < base;
            }
        }
        if (!accepted)
            return false;
        *e = t;
        memcpy(u, t.u, sizeof t.u);
    }
    return false;
}

static bool polish(problem *p, evaluation *cur, const trajectory *path, double tol, int max_it,
                   int *iterations)
{
    double u[3];
    memcpy(u, cur->u, sizeof u);
    evaluation e;
    double lo = 0.0, hi = PSI_MAX;
    bool have_lo = false, have_hi = false;
    for (int it = 0; it < max_it; it++, (*iterations)++) {
        if (!solve_at_psi(p, u, path, &e, 0.1 * tol))
            return false;
        double g = e.F[2];
        if (fabs(g) <= tol * p->A) {
            *cur = e;
            return true;
        }
        if (g > 0) {
            hi = u[2];
            have_hi = true;
        } else {
            lo = u[2];
            have_lo = true;
        }
        if (!jacobian(p, &e, true))
            return false;
        double(*J)[3] = e.J;
        double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
        double dq = -(J[0][2] * J[1][1] - J[1][2] * J[0][1]) / det;
        double dS = -(J[1][2] * J[0][0] - J[0][2] * J[1][0]) / det;
        double slope = J[2][2] + J[2][0] * dq + J[2][1] * dS;
        double step = -g / slope;
        if (!isfinite(step) || fabs(step) > 0.3)
            step = step > 0 ? 0.3 : -0.3;
        double next = u[2] + step;
        if (have_lo && have_hi && !(next > lo && next < hi))
            next = 0.5 * (lo + hi);
        if (next >= PSI_MAX)
            next = 0.5 * (u[2] + PSI_MAX);
        if (next <= 0)
            next = 0.5 * u[2];
        /* (q, S) follow psi* to first order */
        u[0] += dq * (next - u[2]);
        u[1] += dS * (next - u[2]);
        if (!(u[1] > 0))
            u[1] = e.u[1];
        u[2] = next;
    }
    return false;
}

/* ---- Starting point: the first integral ---------------------------------------------- */

/* The free surface from theta = 0 to thw in closed form (units of R, K0 = e^q):
 * X = int cos/kappa, S = int 1/kappa, Z = (kappa(thw) - K0) / b, dX/dq, and the area
 * between the surface and the horizontal through its end, cap = 2 (X Z - E) with
 * E = int cos (kappa - K0) / (b kappa) dtheta (integration by parts of 2 int x dy). */
typedef struct meniscus {
    double X, dXdq, S, Z, cap;
} meniscus;

static void meniscus_closed(double q, double b, double thw, meniscus *m)
{
    double K0 = exp(q), sb = sqrt(b), c = K0 / (2.0 * sb);
    double t1 = thw < 0.5 * BC_PI ? thw : 0.5 * BC_PI;
    double u1 = sin(0.5 * t1);
    /* theta in [0, t1] with u = sin(theta/2): kappa = 2 sqrt(b) sqrt(c^2 + u^2), so
     * dtheta / kappa = du / (sqrt(b) sqrt(1 - u^2) sqrt(c^2 + u^2)); the log-singular
     * part int du / sqrt(c^2 + u^2) = asinh(u1 / c) is taken out analytically. */
    double V = asinh(u1 / c), X = V, S = V, E = 0.0, D = 0.0;
    double half = 0.5 * u1, Xr = 0.0, Sr = 0.0;
    for (int i = 0; i < 6; i++)
        for (int sgn = -1; sgn <= 1; sgn += 2) {
            double u = half + sgn * half * gl12_x[i], w = half * gl12_w[i];
            double ru = sqrt(c * c + u * u), cu = sqrt(1.0 - u * u), ct = 1.0 - 2.0 * u * u;
            Xr += w * (ct / cu - 1.0) / ru;
            Sr += w * (1.0 / cu - 1.0) / ru;
            E += w * 2.0 * ct * u * u / ((ru + c) * ru * cu);
        }
    X = (X + Xr) / sb;
    S = (S + Sr) / sb;
    /* E over [0, t1] is (sin t1 - K0 X) / b, which cancels for a small Bond number; the
     * quadrature loses accuracy for a flat pool (c << 1), where the direct form is safe. */
    if (c > 0.5)
        E /= b;
    else
        E = (sin(t1) - K0 * X) / b;
    /* dX/dq = -int cos K0^2 / kappa^3 dtheta = -(1/sqrt b) int cos / cos(theta/2) dw,
     * w = tanh v, u = c sinh v. */
    double W = u1 / sqrt(c * c + u1 * u1), hw = 0.5 * W;
    for (int i = 0; i < 6; i++)
        for (int sgn = -1; sgn <= 1; sgn += 2) {
            double w = hw + sgn * hw * gl12_x[i];
            double u = c * w / sqrt((1.0 - w) * (1.0 + w));
            if (u > u1)
                u = u1;
            D -= hw * gl12_w[i] * (1.0 - 2.0 * u * u) / sqrt(1.0 - u * u);
        }
    D /= sb;
    if (thw > t1) {
        double mid = 0.5 * (t1 + thw), ht = 0.5 * (thw - t1);
        for (int i = 0; i < 6; i++)
            for (int sgn = -1; sgn <= 1; sgn += 2) {
                double t = mid + sgn * ht * gl12_x[i], w = ht * gl12_w[i];
                double ct = cos(t), one = 1.0 - ct;
                double k = sqrt(K0 * K0 + 2.0 * b * one);
                X += w * ct / k;
                S += w / k;
                E += w * ct * 2.0 * one / ((k + K0) * k);
                D -= w * ct * K0 * K0 / (k * k * k);
            }
    }
    double sw = sin(0.5 * thw), kw = sqrt(K0 * K0 + 4.0 * b * sw * sw);
    m->X = X;
    m->S = S;
    m->dXdq = D;
    m->Z = 4.0 * sw * sw / (kw + K0);
    m->cap = 2.0 * (X * m->Z - E);
}

/* The q that puts the end of the surface at abscissa xc (X decreases with q). */
static bool guess_curvature(double b, double thw, double xc, double *q, meniscus *m)
{
    double lo = -INFINITY, hi = INFINITY;
    for (int it = 0; it < 100; it++) {
        meniscus_closed(*q, b, thw, m);
        double f = log(m->X / xc);
        if (!isfinite(f))
            return false;
        if (fabs(f) < 1e-12)
            return true;
        if (f > 0)
            lo = *q;
        else
            hi = *q;
        double step = -f * m->X / m->dXdq;
        if (!isfinite(step))
            step = f > 0 ? 1.0 : -1.0;
        if (step > 4.0)
            step = 4.0;
        if (step < -4.0)
            step = -4.0;
        double next = *q + step;
        if (!(next > lo && next < hi))
            next = 0.5 * (lo + hi);
        if (hi - lo < 1e-14 * (1.0 + fabs(*q)))
            return true;
        *q = next;
    }
    return false;
}

typedef struct guess_point {
    double psi, q, S, area;
} guess_point;

/* The void area of the closed-form surface that touches the film at psi. */
static bool guess_at(problem *p, double psi, double *q, guess_point *gp)
{
    film_point f;
    film_point_at(p, psi, &f);
    if (!(f.r > R_FILM_MIN && f.tangent > 0 && f.tangent < BC_PI && f.x > 0))
        return false;
    meniscus m;
    if (!guess_curvature(p->b, f.tangent, f.x, q, &m))
        return false;
    gp->psi = psi;
    gp->q = *q;
    gp->S = m.S;
    gp->area = m.cap + 2.0 * film_area(p, &f, false) - f.x * f.y;
    return isfinite(gp->area);
}

/* The largest void area on [a, b] (golden section; the area has one maximum there when
 * the film thickens enough towards the bottom to make it non-monotone). */
static bool guess_max_area(problem *p, double a, double b, double *q, guess_point *best)
{
    const double r = 0.5 * (sqrt(5.0) - 1.0);
    guess_point gc, gd;
    double c = b - r * (b - a), d = a + r * (b - a);
    if (!guess_at(p, c, q, &gc) || !guess_at(p, d, q, &gd))
        return false;
    for (int it = 0; it < 60 && b - a > 1e-10; it++) {
        if (gc.area > gd.area) {
            b = d;
            d = c;
            gd = gc;
            c = b - r * (b - a);
            if (!guess_at(p, c, q, &gc))
                return false;
        } else {
            a = c;
            c = d;
            gc = gd;
            d = a + r * (b - a);
            if (!guess_at(p, d, q, &gd))
                return false;
        }
    }
    *best = gc.area > gd.area ? gc : gd;
    return true;
}

/* psi* of the closed-form surface that encloses the area A: a bracket, then false
 * position (Illinois) in ln psi. BC_OK, BC_ERR_INFEASIBLE (A above the largest void,
 * returned in *area_max) or BC_ERR_NO_CONVERGENCE. */
static int initial_guess(problem *p, guess_point *best, double *area_max)
{
    /* Flat-pool limit: the void is the part of the disc of radius a above a chord. */
    double a = 1.0 - p->hh, target = p->A / (a * a), psi_flat = 0.5 * BC_PI;
    for (int i = 0; i < 50; i++) {
        double f = psi_flat - sin(psi_flat) * cos(psi_flat) - target;
        double d = 2.0 * sin(psi_flat) * sin(psi_flat);
        double next = psi_flat - f / (d > 1e-3 ? d : 1e-3);
        psi_flat = next < 1e-6 ? 1e-6 : (next > PSI_MAX ? PSI_MAX : next);
    }
    /* psi* ~ 2 Bo for a small Bond number, psi_flat for a large one. */
    double bo = p->b * a * a, x = 1.25 * bo;
    double psi = psi_flat * x / (1.0 + x + 0.5 * sqrt(x));
    if (psi > 0.9 * PSI_MAX)
        psi = 0.9 * PSI_MAX;
    if (psi < 1e-9)
        psi = 1e-9;
    double q = log(sqrt(BC_PI / p->A));
    guess_point lo, hi, g, prev;
    int it = 0;
    while (!guess_at(p, psi, &q, &g)) {
        psi *= 0.5;
        if (++it > 60)
            return BC_ERR_NO_CONVERGENCE;
    }
    if (g.area >= p->A) {
        hi = g;
        do {
            psi *= 0.25;
            if (psi < 1e-14 || !guess_at(p, psi, &q, &g))
                return BC_ERR_NO_CONVERGENCE;
        } while (g.area >= p->A);
        lo = g;
    } else {
        lo = prev = g;
        double limit = PSI_MAX;
        for (it = 0;; it++) {
            if (it > 80 || lo.psi > limit - 1e-6) {
                *area_max = lo.area;
                *best = lo;
                return BC_ERR_INFEASIBLE;
            }
            psi = 2.0 * lo.psi < limit ? 2.0 * lo.psi : 0.5 * (lo.psi + limit);
            if (!guess_at(p, psi, &q, &g)) {
                limit = psi;
                q = lo.q;
                continue;
            }
            if (g.area >= p->A) {
                hi = g;
                break;
            }
            if (g.area < lo.area) {
                guess_point top;
                if (!guess_max_area(p, prev.psi, g.psi, &q, &top))
                    return BC_ERR_NO_CONVERGENCE;
                if (top.area < p->A) {
                    *area_max = top.area;
                    *best = top;
                    return BC_ERR_INFEASIBLE;
                }
                lo = prev;
                hi = top;
                break;
            }
            prev = lo;
            lo = g;
        }
    }
    double za = log(lo.psi), fa = lo.area - p->A, zb = log(hi.psi), fb = hi.area - p->A;
    *best = -fa < fb ? lo : hi;
    q = best->q;
    int side = 0;
    for (it = 0; it < 100; it++) {
        if (fabs(best->area - p->A) <= 1e-10 * p->A || fabs(zb - za) < 1e-13)
            return BC_OK;
        double z = zb - fb * (zb - za) / (fb - fa);
        if (!(z > fmin(za, zb) && z < fmax(za, zb)))
            z = 0.5 * (za + zb);
        if (!guess_at(p, exp(z), &q, &g))
            return BC_ERR_NO_CONVERGENCE;
        double f = g.area - p->A;
        if (fabs(f) < fabs(best->area - p->A))
            *best = g;
        if ((f > 0) == (fb > 0)) {
            zb = z;
            fb = f;
            if (side == 1)
                fa *= 0.5;
            side = 1;
        } else {
            za = z;
            fa = f;
            if (side == -1)
                fb *= 0.5;
            side = -1;
        }
    }
    return BC_OK;
}

/* ---- Driver ---------------------------------------------------------------------------- */

static void fill_nan(bc_bath *out, int status)
{
    out->contact_psi = NAN;
    out->curvature_bottom = NAN;
    out->y_bottom = NAN;
    out->wall_radius = NAN;
    out->bond = NAN;
    out->void_area = NAN;
    out->arc_length = NAN;
    out->n = 0;
    out->iterations = 0;
    out->residual = NAN;
    out->status = status;
}

static int validate(double radius, const bc_film *film, double capillary_length, double void_area,
                    const bc_bath_def *def)
{
    int s;
    if ((s = bc_check_positive("radius", radius, "m")) ||
        (s = bc_check_positive("capillary_length", capillary_length, "m")))
        return s;
    double h_apex = 0.0;
    if (film) {
        if ((s = bc_check_nonnegative("film.h_i", film->h_i, "m")) ||
            (s = bc_check_nonnegative("film.tau", film->tau, "")))
            return s;
        h_apex = bc_film_apex(film);
        if (!(h_apex < radius))
            return bc_error(BC_ERR_INVALID,
                            "film apex h_apex = %g m (h_i = %g m, tau = %g): must be < radius = "
                            "%g m",
                            h_apex, film->h_i, film->tau, radius);
    }
    /* The void lies inside the film, whose thinnest part is the apex: at most the disc of
     * radius R - h_apex, reached by a film that has not drained at all. */
    double disc = BC_PI * (radius - h_apex) * (radius - h_apex);
    if (!(isfinite(void_area) && void_area > 0 && void_area <= disc))
        return bc_error(BC_ERR_INVALID,
                        "void_area = %g m^2: must be in (0, %g] m^2, the disc inside the apex "
                        "film, pi (radius - h_apex)^2",
                        void_area, disc);
    if (def->steps < BATH_MIN_STEPS || def->steps > BC_BATH_MAX_POINTS - 1)
        return bc_error(BC_ERR_INVALID, "steps = %d: must be in [%d, %d]", def->steps,
                        BATH_MIN_STEPS, BC_BATH_MAX_POINTS - 1);
    if ((s = bc_check_range("tolerance", def->tolerance, "", 0.0, true, 1e-2, false)))
        return s;
    if (def->max_iterations < 1)
        return bc_error(BC_ERR_INVALID, "max_iterations = %d: must be >= 1", def->max_iterations);
    return BC_OK;
}

/* Store the solved surface in SI units; path holds its points in units of R. */
static void fill_result(const problem *p, const evaluation *e, const trajectory *path,
                        double radius, double capillary_length, bc_bath *out)
{
    for (int i = 0; i <= p->steps; i++) {
        double th = atan2(path->s[i], path->c[i]);
        out->x[i] = radius * path->x[i];
        out->y[i] = radius * (path->z[i] + e->y0);
        out->theta[i] = th;
    }
    double a = radius * e->f.r;
    out->n = p->steps + 1;
    out->contact_psi = e->u[2];
    out->curvature_bottom = exp(e->u[0]) / radius;
    out->y_bottom = radius * e->y0;
    out->wall_radius = a;
    out->bond = (a / capillary_length) * (a / capillary_length);
    out->void_area = e->area * radius * radius;
    out->arc_length = e->u[1] * radius;
    out->residual = e->residual;
}

int bc_cast_bath_solve(double radius, const bc_film *film, double capillary_length,
                       double void_area, const bc_bath_def *def, bc_bath *out)
{
    if (!out)
        return bc_error(BC_ERR_INVALID, "bath: missing result");
    bc_bath_def d = def ? *def : bc_bath_def_default();
    if (film && film->h_i == 0)
        film = NULL;
    int s = validate(radius, film, capillary_length, void_area, &d);
    if (s) {
        fill_nan(out, s);
        return s;
    }
    fill_nan(out, BC_ERR_NO_CONVERGENCE);
    double h_apex = film ? bc_film_apex(film) : 0.0;
    problem p;
    p.film.h_i = film ? film->h_i / radius : 0.0;
    p.film.tau = film ? film->tau : 0.0;
    p.panels = 0;
    p.hh = h_apex / radius;
    p.b = (radius / capillary_length) * (radius / capillary_length);
    p.A = void_area / (radius * radius);
    p.steps = d.steps;

    /* The points of the last surface evaluated: x, z into out->x, out->y, cos theta into
     * out->theta, sin theta here; converted in fill_result. */
    double sin_theta[BC_BATH_MAX_POINTS];
    trajectory path = {out->x, out->y, out->theta, sin_theta};
    p.ref_psi = -1.0;

    guess_point g;
    double area_max = 0.0;
    s = initial_guess(&p, &g, &area_max);
    if (s == BC_ERR_INFEASIBLE) {
        /* Leave the bath of the largest void (to the starting point's accuracy) in *out. */
        evaluation lim;
        double v[3] = {g.q, g.S, g.psi};
        if (evaluate(&p, v, &path, &lim))
            fill_result(&p, &lim, &path, radius, capillary_length, out);
        out->status = s;
        return bc_error(s,
                        "void_area = %g m^2: larger than the largest void the drained film "
                        "admits, %g m^2 (radius %g m, h_apex %g m): the film alone would hold "
                        "more liquid than the tube retains",
                        void_area, area_max * radius * radius, radius, h_apex);
    }
    if (s) {
        out->status = s;
        return bc_error(s,
                        "bath: no starting point found for radius %g m, h_apex %g m, "
                        "capillary_length %g m, void_area %g m^2",
                        radius, h_apex, capillary_length, void_area);
    }

    evaluation cur, trial;
    double u[3] = {g.q, g.S, g.psi};
    if (!evaluate(&p, u, &path, &cur)) {
        out->status = BC_ERR_NO_CONVERGENCE;
        return bc_error(BC_ERR_NO_CONVERGENCE,
                        "bath: the starting point (psi* = %g rad) is outside the model", g.psi);
    }
    bool stored = true;
    int it = 0;
    bool converged = cur.residual <= d.tolerance;
    /* The cheaper Jacobian (fewer steps) is 1e-7 off; when the problem is ill-conditioned
     * (a vanishing bath near the bottom, where the void area hardly depends on psi*) that
     * error stalls Newton: then the sensitivities use the full step count. */
    bool full = false;
    int stalls = 0;
    while (!converged && it < d.max_iterations) {
        double du[3] = {-cur.F[0], -cur.F[1], -cur.F[2]};
        if (!jacobian(&p, &cur, full) || !solve3(cur.J, du))
            break;
        /* Keep each step in the region where the linearisation can be trusted. */
        double scale = 1.0;
        if (fabs(du[0]) * scale > 1.0)
            scale = 1.0 / fabs(du[0]);
        if (fabs(du[1]) * scale > 0.3 * cur.u[1])
            scale = 0.3 * cur.u[1] / fabs(du[1]);
        if (fabs(du[2]) * scale > 0.3)
            scale = 0.3 / fabs(du[2]);
        double lambda = scale;
        bool accepted = false;
        for (int k = 0; k < 40 && !accepted; k++, lambda *= 0.5) {
            double v[3];
            for (int i = 0; i < 3; i++)
                v[i] = cur.u[i] + lambda * du[i];
            if (evaluate(&p, v, &path, &trial) && trial.phi <= (1.0 - 1e-4 * lambda) * cur.phi)
                accepted = true;
        }
        it++;
        stored = accepted;
        if (!accepted && full)
            break;
        if (!accepted || trial.phi > 1e-2 * cur.phi)
            full = true;
        if (!accepted)
            continue;
        /* Accepted, but the residual hardly falls (a short step): the ill-conditioned
         * case, for the polish below. */
        bool slow = trial.phi > 0.25 * cur.phi;
        cur = trial;
        converged = cur.residual <= d.tolerance;
        if (!converged && slow && ++stalls >= 3)
            break;
    }
    if (!converged && it < d.max_iterations) {
        evaluation pol = cur;
        if (polish(&p, &pol, &path, d.tolerance, d.max_iterations - it, &it)) {
            cur = pol;
            converged = cur.residual <= d.tolerance;
        }
        stored = false;
    }
    if (!stored)
        evaluate(&p, cur.u, &path, &cur);
    fill_result(&p, &cur, &path, radius, capillary_length, out);
    out->iterations = it;
    if (!converged) {
        out->status = BC_ERR_NO_CONVERGENCE;
        return bc_error(BC_ERR_NO_CONVERGENCE,
                        "bath: shooting did not converge after %d iterations (residual %g > "
                        "tolerance %g) for radius %g m, h_apex %g m, capillary_length %g m, "
                        "void_area %g m^2",
                        it, cur.residual, d.tolerance, radius, h_apex, capillary_length, void_area);
    }
    out->status = BC_OK;
    return BC_OK;
}
