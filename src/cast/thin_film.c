/* Time-resolved drainage of the film on the inside of a horizontal tube while the melt
 * cures: the time history of the cross-section, and the check of the closed forms of
 * drainage.c (Eq. 2, the apex law and the similarity shape g(psi)).
 *
 * Equations. Lubrication flow in the film (thickness h << R), axial flow neglected, psi
 * the central angle from the apex [rad], R the tube radius [m]:
 *
 *   dh/dt + (1/R) dq/dpsi = 0,
 *   q = h^3/(3 mu(t)) [ rho g sin(psi) + (gamma/R^3) d/dpsi (h + h_psipsi) ]   [m^2/s].
 *
 * The capillary term is the gradient of the Laplace pressure -gamma (h + h_psipsi)/R^2 of
 * the free surface r = R - h; it is optional (default off, the leading-order model). Since
 * mu(t) multiplies the whole flux, the reduced time T = int_tau_w^t mu0/mu dt' [s] removes
 * it: dh/dT + (1/R) d/dpsi [q mu/mu0] = 0 with mu0 in place of mu(t). For the power law
 * mu = mu0 (1 - t/tau_c)^(-n) the map is closed-form,
 *
 *   T(t) = mu0 J(tau_w, t) = tau_c/(n+1) [(1 - tau_w/tau_c)^(n+1) - (1 - t/tau_c)^(n+1)],
 *
 * finite at t = tau_c, so a run to cure costs no more than one at constant viscosity.
 * Scaled by h_ref = max h(psi, 0), H = h/h_ref obeys
 *
 *   dH/dT + dQ/dpsi = 0,  Q = a_g sin(psi) H^3 + a_c H^3 d/dpsi (H + H_psipsi),
 *   a_g = rho g h_ref^2 / (3 mu0 R),  a_c = gamma h_ref^3 / (3 mu0 R^4)   [1/s].
 *
 * Gravity-only results the tests check: at the apex (sin psi ~ psi, H_psi = 0)
 * dH/dT = -a_g H^3, so 1/h^2 = 1/h_i^2 + 2 rho g J/(3R) exactly (bc_cast_apex_thickness);
 * along the characteristics dpsi/dT = 3 a_g sin(psi) H^2 the flux sin(psi) H^3 is
 * constant, which gives the exact solution from a uniform start and the late-time shape
 * h/h(0) -> g(psi) (bc_cast_film_shape), the memory of the start decaying like
 * F(psi)^3 (h(0)/h_i)^8 / 54 for the shape (the apex keeps it at order (h(0)/h_i)^2).
 *
 * Domain and boundaries: 0 <= psi <= psi_max < pi. At the apex, symmetry (zero flux,
 * mirrored ghost cells: h_psi = h_psipsipsi = 0). At psi_max, free outflow: the gravity
 * flux is upwinded (every characteristic leaves the domain there, no condition is
 * needed); the capillary operator gets h_psipsi = 0 (linear extrapolation) and zero
 * capillary flux. The real film meets the bath near psi* ~ 45..60 deg (bath solver): keep
 * psi_max beyond the region of interest, capillarity spreads the influence of the outlet
 * condition upstream by about (a_c/a_g)^(1/3) rad.
 *
 * Scheme. Finite volumes on n uniform cells, cell averages, fluxes at faces (LeVeque,
 * Finite Volume Methods for Hyperbolic Problems, CUP 2002, ch. 6 and 10):
 * - gravity flux: the characteristics go towards +psi, so the face value is the MUSCL
 *   reconstruction from the upwind (left) cell with the monotonized-central limiter,
 *   second order where the solution is smooth, TVD at a front (e.g. for psi_max near pi,
 *   where characteristics converge);
 * - gravity only: SSP-RK3 (Shu & Osher 1988) with an adaptive step from the Courant
 *   number, dT = cfl dpsi / max(3 a_g H^2 sin psi) (the wave speed; in physical variables
 *   sin(psi) h^2 rho g / (mu R));
 * - with capillarity the operator is fourth-order parabolic and stiff: the IMEX scheme
 *   SSP2(2,2,2) of Pareschi & Russo (J. Sci. Comput. 25, 129, 2005), explicit Heun for
 *   gravity, L-stable two-stage implicit for capillarity. Each implicit stage is linear in
 *   H once the face mobility H^3 is frozen; a few Picard passes update it. The stage
 *   matrix I - dT gamma L is pentadiagonal but not diagonally dominant (the +h term of
 *   the curvature is anti-diffusive), so it is solved by banded LU with partial pivoting
 *   (GSL's gsl_linalg_LU_band_*, already linked; LAPACKE is not needed). After the solve,
 *   the stage is recomputed from the flux divergence of the solution, so that the area
 *   changes only through the outflow, to round-off.
 * Both steppers are convex or fixed combinations of conservative updates: the outflow is
 * accumulated with the same weights, so area + outflow is constant to round-off. A step
 * that produces a non-positive or non-finite thickness is rejected and halved.
 *
 * Assumptions and validity: h << R (the flag BC_FLAG_THICK_FILM is raised above 0.1 R; at
 * h_i = 0.33 R the early drainage is only approximate), no axial flow (a long tube), the
 * Newtonian melt of the material's viscosity law, no evaporation. Films on cylinders:
 * Takagi & Huppert, J. Fluid Mech. 647, 221 (2010); the casting process: Jones et al.,
 * Nature 599, 229 (2021). */
#include "bubblecast/thin_film.h"

#include "core/core.h"

#include <gsl/gsl_linalg.h>
#include <math.h>
#include <string.h>

/* Pentadiagonal band in GSL's packed layout (lower and upper bandwidth 2, plus 2 columns of
 * fill-in for the pivoting): A(i, j) is stored at band[j * BAND_WIDTH + BAND_DIAG + i - j]. */
enum { BAND_LOWER = 2, BAND_UPPER = 2 };
#define BAND_WIDTH (2 * BAND_LOWER + BAND_UPPER + 1)
#define BAND_DIAG  (BAND_LOWER + BAND_UPPER)

struct bc_thin_film {
    bc_thin_film_def def; /* copy; def.initial_profile is not kept */
    int n;
    double dpsi;    /* cell width [rad] */
    double h_ref;   /* thickness scale [m] */
    double a_g;     /* gravity rate [1/s of reduced time] */
    double a_c;     /* capillary rate [1/s of reduced time] */
    double t;       /* time from mixing [s] */
    double T;       /* reduced time [s] */
    double T_cure;  /* reduced time at tau_c [s] (+Inf at constant viscosity) */
    double outflow; /* int Q(psi_max) dT, in units of h_ref [rad] */
    double dt_cap;  /* step limit after a rejection [s] */
    long steps;
    unsigned placeholder;

    double *h;        /* H now, n */
    double *s1, *s2;  /* stage values, n */
    double *k1, *k2;  /* explicit rates, n */
    double *c1, *c2;  /* implicit rates, n */
    double *rhs;      /* right-hand side of an implicit stage, n */
    double *flux;     /* face fluxes, n + 1 */
    double *sin_face; /* sin(psi) at the faces, n + 1 */
    double *mob;      /* frozen face mobility, n + 1 */
    double *pres;     /* capillary pressure H + H_psipsi, n */
    double *band;     /* n * BAND_WIDTH */
    unsigned *piv;    /* n */
};

bc_thin_film_def bc_thin_film_def_default(void)
{
    bc_thin_film_def d;
    memset(&d, 0, sizeof d);
    bc_material_find("VPS-32", &d.material);
    d.viscosity = BC_THIN_FILM_CURING;
    d.radius = 2.4e-3;
    d.gravity = BC_GRAVITY;
    d.h_initial = 0.8e-3;
    d.initial_profile = NULL;
    d.start_time = 300.0;
    d.psi_max = 2.0 * BC_PI / 3.0;
    d.cells = 256;
    d.capillarity = false;
    d.cfl = 0.4;
    d.max_step = INFINITY;
    d.capillary_iterations = 2;
    d.max_steps = 10000000L;
    return d;
}

/* ---- validation ------------------------------------------------------------------------ */

static int validate(const bc_thin_film_def *d)
{
    int s;
    const bc_material *m = &d->material;
    if (d->viscosity != BC_THIN_FILM_CURING && d->viscosity != BC_THIN_FILM_CONSTANT)
        return bc_error(BC_ERR_INVALID,
                        "viscosity = %d: must be BC_THIN_FILM_CURING (0) or "
                        "BC_THIN_FILM_CONSTANT (1)",
                        d->viscosity);
    bool curing = d->viscosity == BC_THIN_FILM_CURING;
    if ((s = bc_check_positive("material.density", m->density, "kg/m^3")) ||
        (s = bc_check_positive("material.mu0", m->mu0, "Pa s")))
        return s;
    if (curing && ((s = bc_check_positive("material.cure_time", m->cure_time, "s")) ||
                   (s = bc_check_range("material.exponent", m->exponent, "", 0, true, 20, false))))
        return s;
    if (d->capillarity &&
        (s = bc_check_positive("material.surface_tension", m->surface_tension, "N/m")))
        return s;
    if ((s = bc_check_range("radius", d->radius, "m", 0, true, 1.0, false)) ||
        (s = bc_check_range("gravity", d->gravity, "m/s^2", 0, false, 1e3, false)) ||
        (s = bc_check_range("psi_max", d->psi_max, "rad", 0, true, BC_PI, true)) ||
        (s = bc_check_range("cfl", d->cfl, "", 0, true, 1, false)))
        return s;
    if (curing) {
        if ((s = bc_check_range("start_time", d->start_time, "s", 0, false, m->cure_time, true)))
            return bc_error_context(s, "start_time must precede material.cure_time");
    } else if ((s = bc_check_nonnegative("start_time", d->start_time, "s"))) {
        return s;
    }
    if (d->cells < 8 || d->cells > 1000000)
        return bc_error(BC_ERR_INVALID, "cells = %d: must be in [8, 1000000]", d->cells);
    if (!(d->max_step > 0))
        return bc_error(BC_ERR_INVALID, "max_step = %g s: must be > 0 (+Inf for no limit)",
                        d->max_step);
    if (d->capillary_iterations < 1 || d->capillary_iterations > 20)
        return bc_error(BC_ERR_INVALID, "capillary_iterations = %d: must be in [1, 20]",
                        d->capillary_iterations);
    if (d->max_steps < 1)
        return bc_error(BC_ERR_INVALID, "max_steps = %ld: must be >= 1", d->max_steps);
    if (!d->initial_profile)
        return bc_check_range("h_initial", d->h_initial, "m", 0, true, d->radius, true);
    for (int j = 0; j < d->cells; j++) {
        double v = d->initial_profile[j];
        if (!(isfinite(v) && v > 0 && v < d->radius))
            return bc_error(BC_ERR_INVALID,
                            "initial_profile[%d] = %g m: must be in (0, %g) m (0 < h < radius)", j,
                            v, d->radius);
    }
    return BC_OK;
}

/* ---- reduced time ---------------------------------------------------------------------- */

static double reduced_of_time(const bc_thin_film *tf, double t)
{
    const bc_thin_film_def *d = &tf->def;
    if (d->viscosity == BC_THIN_FILM_CONSTANT)
        return t >= d->start_time && isfinite(t) ? t - d->start_time : NAN;
    if (!(t >= d->start_time && t <= d->material.cure_time))
        return NAN;
    return d->material.mu0 * bc_material_fluidity_integral(&d->material, d->start_time, t);
}

static double time_of_reduced(const bc_thin_film *tf, double T)
{
    const bc_thin_film_def *d = &tf->def;
    if (!(T >= 0 && T <= tf->T_cure))
        return NAN;
    if (d->viscosity == BC_THIN_FILM_CONSTANT)
        return d->start_time + T;
    double tc = d->material.cure_time, n1 = d->material.exponent + 1.0;
    double base = pow(1.0 - d->start_time / tc, n1) - T * n1 / tc;
    if (T >= tf->T_cure || base <= 0)
        return tc;
    return tc * (1.0 - pow(base, 1.0 / n1));
}

double bc_thin_film_reduced_time(const bc_thin_film *tf, double time)
{
    return tf ? reduced_of_time(tf, time) : NAN;
}

double bc_thin_film_time(const bc_thin_film *tf, double reduced_time)
{
    return tf ? time_of_reduced(tf, reduced_time) : NAN;
}

/* ---- creation -------------------------------------------------------------------------- */

int bc_thin_film_create(const bc_thin_film_def *def, bc_thin_film **out)
{
    int s;
    if (!out)
        return bc_error(BC_ERR_INVALID, "thin film: missing output pointer");
    *out = NULL;
    if (!def)
        return bc_error(BC_ERR_INVALID, "thin film: missing definition");
    if ((s = validate(def)))
        return s;

    bc_thin_film *tf = bc_calloc(1, sizeof *tf);
    if (!tf)
        return BC_ERR_NOMEM;
    int n = def->cells;
    tf->def = *def;
    tf->def.initial_profile = NULL;
    tf->n = n;
    tf->dpsi = def->psi_max / n;

    size_t per_cell = 8 + (def->capillarity ? BAND_WIDTH + 1 : 0);
    size_t doubles = per_cell * (size_t)n + 3 * (size_t)(n + 1);
    double *block = bc_calloc(doubles, sizeof(double));
    tf->piv = def->capillarity ? bc_calloc((size_t)n, sizeof(unsigned)) : NULL;
    if (!block || (def->capillarity && !tf->piv)) {
        bc_free(block);
        bc_free(tf->piv);
        bc_free(tf);
        return BC_ERR_NOMEM;
    }
    double *p = block;
    tf->h = p, p += n;
    tf->s1 = p, p += n;
    tf->s2 = p, p += n;
    tf->k1 = p, p += n;
    tf->k2 = p, p += n;
    tf->c1 = p, p += n;
    tf->c2 = p, p += n;
    tf->rhs = p, p += n;
    tf->flux = p, p += n + 1;
    tf->sin_face = p, p += n + 1;
    tf->mob = p, p += n + 1;
    if (def->capillarity) {
        tf->band = p, p += (size_t)BAND_WIDTH * n;
        tf->pres = p;
    }

    double h_ref = 0;
    for (int j = 0; j < n; j++) {
        double v = def->initial_profile ? def->initial_profile[j] : def->h_initial;
        tf->h[j] = v;
        if (v > h_ref)
            h_ref = v;
    }
    for (int j = 0; j < n; j++)
        tf->h[j] /= h_ref;
    for (int f = 0; f <= n; f++)
        tf->sin_face[f] = sin(f * tf->dpsi);

    const bc_material *m = &def->material;
    double R = def->radius;
    tf->h_ref = h_ref;
    tf->a_g = m->density * def->gravity * h_ref * h_ref / (3.0 * m->mu0 * R);
    tf->a_c = def->capillarity
                  ? m->surface_tension * h_ref * h_ref * h_ref / (3.0 * m->mu0 * R * R * R * R)
                  : 0.0;
    tf->t = def->start_time;
    tf->T = 0.0;
    tf->T_cure = INFINITY;
    if (def->viscosity == BC_THIN_FILM_CURING) {
        double tc = m->cure_time, n1 = m->exponent + 1.0;
        tf->T_cure = tc / n1 * pow(1.0 - def->start_time / tc, n1);
    }
    tf->dt_cap = INFINITY;

    unsigned used = BC_MAT_DENSITY | BC_MAT_MU0;
    if (def->viscosity == BC_THIN_FILM_CURING)
        used |= BC_MAT_CURE_TIME | BC_MAT_EXPONENT;
    if (def->capillarity)
        used |= BC_MAT_SURFACE_TENSION;
    tf->placeholder = m->placeholder & used;
    *out = tf;
    return BC_OK;
}

void bc_thin_film_destroy(bc_thin_film *tf)
{
    if (!tf)
        return;
    bc_free(tf->h); /* the start of the block */
    bc_free(tf->piv);
    bc_free(tf);
}

/* ---- spatial operators ----------------------------------------------------------------- */

/* Monotonized-central limited slope from the backward and forward differences. */
static double mc_slope(double back, double fwd)
{
    if (back * fwd <= 0)
        return 0.0;
    double a = fabs(back), b = fabs(fwd), c = 0.5 * fabs(back + fwd);
    double m = fmin(c, 2.0 * fmin(a, b));
    return back > 0 ? m : -m;
}

/* Rate dH/dT of the gravity flux into rate[]; returns the flux through psi_max. Ghosts:
 * mirrored at the apex, linearly extrapolated at psi_max. */
static double gravity_rate(bc_thin_film *tf, const double *H, double *rate)
{
    int n = tf->n;
    double *F = tf->flux, a = tf->a_g;
    F[0] = 0.0;
    for (int f = 1; f <= n; f++) {
        int j = f - 1;
        double left = j > 0 ? H[j - 1] : H[0];
        double right = j < n - 1 ? H[j + 1] : 2.0 * H[j] - H[j - 1];
        double hf = H[j] + 0.5 * mc_slope(H[j] - left, right - H[j]);
        F[f] = a * tf->sin_face[f] * hf * hf * hf;
    }
    double inv = 1.0 / tf->dpsi;
    for (int j = 0; j < n; j++)
        rate[j] = -(F[j + 1] - F[j]) * inv;
    return F[n];
}

/* The largest stable step of the explicit gravity update [s of reduced time]. */
static double gravity_step(const bc_thin_film *tf, const double *H)
{
    double c = 0.0;
    for (int j = 0; j < tf->n; j++) {
        double sn = fmax(tf->sin_face[j], tf->sin_face[j + 1]);
        double w = 3.0 * tf->a_g * H[j] * H[j] * sn;
        if (w > c)
            c = w;
    }
    return c > 0 ? tf->def.cfl * tf->dpsi / c : INFINITY;
}

/* Face mobility H^3 (mean of the two cells), frozen for an implicit stage. */
static void face_mobility(bc_thin_film *tf, const double *H)
{
    int n = tf->n;
    tf->mob[0] = tf->mob[n] = 0.0;
    for (int f = 1; f < n; f++) {
        double a = H[f - 1], b = H[f];
        tf->mob[f] = 0.5 * (a * a * a + b * b * b);
    }
}

/* Rate dH/dT of the capillary flux with the frozen mobility: rate = L H. Ghosts mirrored
 * at the apex; h_psipsi = 0 at the last cell; zero capillary flux at both ends. */
static void capillary_rate(bc_thin_film *tf, const double *H, double *rate)
{
    int n = tf->n;
    double id2 = 1.0 / (tf->dpsi * tf->dpsi), *P = tf->pres, *C = tf->flux;
    P[0] = H[0] + (H[1] - H[0]) * id2;
    for (int j = 1; j < n - 1; j++)
        P[j] = H[j] + (H[j + 1] - 2.0 * H[j] + H[j - 1]) * id2;
    P[n - 1] = H[n - 1];
    double k = tf->a_c / tf->dpsi;
    C[0] = C[n] = 0.0;
    for (int f = 1; f < n; f++)
        C[f] = k * tf->mob[f] * (P[f] - P[f - 1]);
    double inv = 1.0 / tf->dpsi;
    for (int j = 0; j < n; j++)
        rate[j] = -(C[j + 1] - C[j]) * inv;
}

static void band_add(double *band, int i, int j, double v)
{
    band[j * BAND_WIDTH + BAND_DIAG + i - j] += v;
}

/* Row k of the pressure operator P = I + D2 (with the ghosts folded in) times v, added to
 * row `row` of the band. */
static void add_pressure_row(const bc_thin_film *tf, int row, int k, double v)
{
    int n = tf->n;
    double id2 = 1.0 / (tf->dpsi * tf->dpsi);
    if (k == 0) {
        band_add(tf->band, row, 0, v * (1.0 - id2));
        band_add(tf->band, row, 1, v * id2);
    } else if (k == n - 1) {
        band_add(tf->band, row, n - 1, v);
    } else {
        band_add(tf->band, row, k - 1, v * id2);
        band_add(tf->band, row, k, v * (1.0 - 2.0 * id2));
        band_add(tf->band, row, k + 1, v * id2);
    }
}

/* Solve x = b + coef L(x) with the mobility updated from the latest iterate (Picard,
 * starting from guess), then make x conservative: rate = L x, x = b + coef rate. */
static int implicit_stage(bc_thin_film *tf, const double *b, double coef, const double *guess,
                          double *x, double *rate, long *solves)
{
    int n = tf->n;
    gsl_matrix_view lu = gsl_matrix_view_array(tf->band, (size_t)n, BAND_WIDTH);
    gsl_vector_uint_view piv = gsl_vector_uint_view_array(tf->piv, (size_t)n);
    gsl_vector_view xv = gsl_vector_view_array(x, (size_t)n);
    const double *from = guess;
    for (int it = 0; it < tf->def.capillary_iterations; it++) {
        face_mobility(tf, from);
        memset(tf->band, 0, sizeof(double) * (size_t)n * BAND_WIDTH);
        for (int j = 0; j < n; j++)
            band_add(tf->band, j, j, 1.0);
        /* rate_{f-1} -= w (P_f - P_{f-1}), rate_f += w (P_f - P_{f-1}); A = I - coef L */
        double id2 = 1.0 / (tf->dpsi * tf->dpsi);
        for (int f = 1; f < n; f++) {
            double w = coef * tf->a_c * tf->mob[f] * id2;
            add_pressure_row(tf, f - 1, f, w);
            add_pressure_row(tf, f - 1, f - 1, -w);
            add_pressure_row(tf, f, f, -w);
            add_pressure_row(tf, f, f - 1, w);
        }
        /* GSL's decomposition does not report a zero pivot: check U's diagonal. */
        int gs =
            gsl_linalg_LU_band_decomp((size_t)n, BAND_LOWER, BAND_UPPER, &lu.matrix, &piv.vector);
        for (int j = 0; j < n && gs == 0; j++) {
            double u = tf->band[j * BAND_WIDTH + BAND_DIAG];
            if (!(fabs(u) > 0) || !isfinite(u))
                return bc_error(BC_ERR_SINGULAR,
                                "thin film: capillary stage matrix singular at cell %d "
                                "(T = %g s)",
                                j, tf->T);
        }
        memcpy(x, b, sizeof(double) * (size_t)n);
        if (gs == 0)
            gs =
                gsl_linalg_LU_band_svx(BAND_LOWER, BAND_UPPER, &lu.matrix, &piv.vector, &xv.vector);
        if (gs != 0)
            return bc_error(BC_ERR_SINGULAR,
                            "thin film: banded solve failed (GSL status %d) "
                            "at T = %g s",
                            gs, tf->T);
        (*solves)++;
        from = x;
    }
    capillary_rate(tf, x, rate);
    for (int j = 0; j < n; j++)
        x[j] = b[j] + coef * rate[j];
    return BC_OK;
}

static bool all_positive(const double *H, int n)
{
    for (int j = 0; j < n; j++)
        if (!(H[j] > 0 && isfinite(H[j])))
            return false;
    return true;
}

/* ---- time steps ------------------------------------------------------------------------ */

/* SSP-RK3 of the gravity flux: result in s2, outflow increment in *dq. false if the step
 * must be rejected. */
static bool step_gravity(bc_thin_film *tf, double dt, double *dq)
{
    int n = tf->n;
    const double *H = tf->h;
    double *u1 = tf->s1, *u2 = tf->s2, *k = tf->k1;
    double q0 = gravity_rate(tf, H, k);
    for (int j = 0; j < n; j++)
        u1[j] = H[j] + dt * k[j];
    if (!all_positive(u1, n))
        return false;
    double q1 = gravity_rate(tf, u1, k);
    for (int j = 0; j < n; j++)
        u2[j] = 0.75 * H[j] + 0.25 * (u1[j] + dt * k[j]);
    if (!all_positive(u2, n))
        return false;
    double q2 = gravity_rate(tf, u2, k);
    for (int j = 0; j < n; j++)
        u2[j] = H[j] / 3.0 + 2.0 / 3.0 * (u2[j] + dt * k[j]);
    *dq = dt * (q0 / 6.0 + q1 / 6.0 + 2.0 * q2 / 3.0);
    return all_positive(u2, n);
}

/* IMEX SSP2(2,2,2): explicit Heun for gravity, L-stable implicit for capillarity. Result
 * in s2. Returns BC_OK, BC_ERR_SINGULAR, or 1 for a rejected step. */
static int step_imex(bc_thin_film *tf, double dt, double *dq, long *solves)
{
    const double g = 1.0 - 1.0 / sqrt(2.0);
    int n = tf->n, s;
    const double *H = tf->h;
    double *u1 = tf->s1, *u2 = tf->s2;
    if ((s = implicit_stage(tf, H, g * dt, H, u1, tf->c1, solves)))
        return s;
    if (!all_positive(u1, n))
        return 1;
    double q1 = gravity_rate(tf, u1, tf->k1);
    for (int j = 0; j < n; j++)
        tf->rhs[j] = H[j] + dt * tf->k1[j] + (1.0 - 2.0 * g) * dt * tf->c1[j];
    if ((s = implicit_stage(tf, tf->rhs, g * dt, u1, u2, tf->c2, solves)))
        return s;
    if (!all_positive(u2, n))
        return 1;
    double q2 = gravity_rate(tf, u2, tf->k2);
    for (int j = 0; j < n; j++)
        u2[j] = H[j] + 0.5 * dt * (tf->k1[j] + tf->k2[j]) + 0.5 * dt * (tf->c1[j] + tf->c2[j]);
    *dq = 0.5 * dt * (q1 + q2);
    return all_positive(u2, n) ? BC_OK : 1;
}

static void fill_stats(const bc_thin_film *tf, bc_thin_film_stats *st, long steps, long rejected,
                       long solves, double last, int status)
{
    if (!st)
        return;
    st->steps = steps;
    st->rejected = rejected;
    st->solves = solves;
    st->time = tf->t;
    st->reduced_time = tf->T;
    st->last_step = last;
    st->status = status;
}

/* March to the reduced time T_end (validated by the callers). */
static int march(bc_thin_film *tf, double T_end, bc_thin_film_stats *st)
{
    long steps = 0, rejected = 0, solves = 0;
    double last = 0.0;
    int n = tf->n;
    while (tf->T < T_end) {
        if (steps >= tf->def.max_steps) {
            tf->t = time_of_reduced(tf, tf->T);
            fill_stats(tf, st, steps, rejected, solves, last, BC_ERR_NO_CONVERGENCE);
            return bc_error(BC_ERR_NO_CONVERGENCE,
                            "thin film: max_steps = %ld reached at T = %g s of %g s (raise "
                            "max_steps or cfl, or use fewer cells)",
                            tf->def.max_steps, tf->T, T_end);
        }
        double dt = fmin(fmin(gravity_step(tf, tf->h), tf->def.max_step), tf->dt_cap);
        double left = T_end - tf->T;
        bool last_step = false;
        if (dt >= left) {
            dt = left;
            last_step = true;
        } else if (dt > 0.5 * left) {
            dt = 0.5 * left; /* two even steps rather than a sliver at the end */
        }
        double dq = 0.0;
        int s = BC_OK;
        bool ok;
        if (tf->def.capillarity) {
            s = step_imex(tf, dt, &dq, &solves);
            if (s < 0) {
                tf->t = time_of_reduced(tf, tf->T);
                fill_stats(tf, st, steps, rejected, solves, last, s);
                return s;
            }
            ok = s == BC_OK;
        } else {
            ok = step_gravity(tf, dt, &dq);
        }
        if (!ok) {
            rejected++;
            tf->dt_cap = 0.5 * dt;
            if (!(tf->dt_cap > 1e-14 * fmax(tf->T, dt))) {
                tf->t = time_of_reduced(tf, tf->T);
                fill_stats(tf, st, steps, rejected, solves, last, BC_ERR_NO_CONVERGENCE);
                return bc_error(BC_ERR_NO_CONVERGENCE,
                                "thin film: step size underflow at T = %g s (the thickness "
                                "turns negative at any step)",
                                tf->T);
            }
            continue;
        }
        memcpy(tf->h, tf->s2, sizeof(double) * (size_t)n);
        tf->outflow += dq;
        tf->T = last_step ? T_end : tf->T + dt;
        tf->dt_cap = isfinite(tf->dt_cap) ? 2.0 * tf->dt_cap : INFINITY;
        last = dt;
        steps++;
        tf->steps++;
    }
    fill_stats(tf, st, steps, rejected, solves, last, BC_OK);
    return BC_OK;
}

int bc_thin_film_advance_reduced(bc_thin_film *tf, double reduced_time, bc_thin_film_stats *stats)
{
    if (!tf)
        return bc_error(BC_ERR_INVALID, "thin film: missing solver");
    fill_stats(tf, stats, 0, 0, 0, 0.0, BC_ERR_INVALID);
    if (!(reduced_time >= tf->T && reduced_time <= tf->T_cure))
        return bc_error(BC_ERR_INVALID,
                        "reduced_time = %g s: must be in [%g, %g] s (from now to "
                        "the curing time)",
                        reduced_time, tf->T, tf->T_cure);
    int s = march(tf, reduced_time, stats);
    if (s == BC_OK) {
        tf->t = time_of_reduced(tf, tf->T);
        if (stats)
            stats->time = tf->t;
    }
    return s;
}

int bc_thin_film_advance(bc_thin_film *tf, double time, bc_thin_film_stats *stats)
{
    if (!tf)
        return bc_error(BC_ERR_INVALID, "thin film: missing solver");
    fill_stats(tf, stats, 0, 0, 0, 0.0, BC_ERR_INVALID);
    double hi = tf->def.viscosity == BC_THIN_FILM_CURING ? tf->def.material.cure_time : INFINITY;
    if (!(time >= tf->t && time <= hi))
        return bc_error(BC_ERR_INVALID,
                        "time = %g s: must be in [%g, %g] s (from now to the curing time)", time,
                        tf->t, hi);
    double T_end = fmax(reduced_of_time(tf, time), tf->T);
    int s = march(tf, T_end, stats);
    if (s == BC_OK) {
        tf->t = time;
        if (stats)
            stats->time = time;
    }
    return s;
}

/* ---- output ---------------------------------------------------------------------------- */

static double apex_scaled(const bc_thin_film *tf)
{
    /* Cell averages of h = a + b psi^2 over the first two cells give a exactly. */
    return (7.0 * tf->h[0] - tf->h[1]) / 6.0;
}

void bc_thin_film_get_state(const bc_thin_film *tf, bc_thin_film_state *out)
{
    if (!tf || !out)
        return;
    memset(out, 0, sizeof *out);
    const bc_thin_film_def *d = &tf->def;
    double lo = INFINITY, hi = 0.0, sum = 0.0;
    for (int j = 0; j < tf->n; j++) {
        lo = fmin(lo, tf->h[j]);
        hi = fmax(hi, tf->h[j]);
        sum += tf->h[j];
    }
    double scale = d->radius * tf->h_ref;
    out->time = tf->t;
    out->reduced_time = tf->T;
    out->viscosity = d->viscosity == BC_THIN_FILM_CURING
                         ? bc_material_viscosity(&d->material, tf->t)
                         : d->material.mu0;
    out->apex = tf->h_ref * apex_scaled(tf);
    out->h_min = tf->h_ref * lo;
    out->h_max = tf->h_ref * hi;
    out->area = scale * sum * tf->dpsi;
    out->outflow = scale * tf->outflow;
    out->steps = tf->steps;
    out->flags = (tf->placeholder ? BC_FLAG_PLACEHOLDER_MATERIAL : 0u) |
                 (out->h_max > 0.1 * d->radius ? BC_FLAG_THICK_FILM : 0u);
}

int bc_thin_film_cells(const bc_thin_film *tf) { return tf ? tf->n : 0; }

double bc_thin_film_cell_centre(const bc_thin_film *tf, int j)
{
    if (!tf || j < 0 || j >= tf->n)
        return NAN;
    return (j + 0.5) * tf->dpsi;
}

int bc_thin_film_profile(const bc_thin_film *tf, double *psi, double *h, int capacity, int *count)
{
    if (!tf)
        return bc_error(BC_ERR_INVALID, "thin film: missing solver");
    if (count)
        *count = tf->n;
    if (capacity < 0)
        return bc_error(BC_ERR_INVALID, "capacity = %d: must be >= 0", capacity);
    int m = capacity < tf->n ? capacity : tf->n;
    for (int j = 0; j < m; j++) {
        if (psi)
            psi[j] = (j + 0.5) * tf->dpsi;
        if (h)
            h[j] = tf->h_ref * tf->h[j];
    }
    return BC_OK;
}

double bc_thin_film_thickness_at(const bc_thin_film *tf, double psi)
{
    if (!tf || !(psi >= 0 && psi <= tf->def.psi_max))
        return NAN;
    double x = psi / tf->dpsi - 0.5;
    int n = tf->n;
    if (x <= 0) {
        double a = apex_scaled(tf);
        return tf->h_ref * (a + (tf->h[0] - a) * (x + 0.5) / 0.5);
    }
    int j = (int)x;
    if (j > n - 2)
        j = n - 2;
    double w = x - j;
    return tf->h_ref * ((1.0 - w) * tf->h[j] + w * tf->h[j + 1]);
}
