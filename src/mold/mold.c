/* The mold's centerline (include/bubblecast/mold.h): pieces in closed form (lines, arcs,
 * helices, spirals) or through points (natural cubic spline in chord length, reparametrised
 * by arc length; polyline), the material frame of the membrane at each point, and the
 * rod's pressure-free natural strain.
 *
 * Each analytic piece is a constant or planar rotation of a frame R = [n_r, t x n_r, t]
 * (n_r the side it turns towards): R' = R [w] with w = (0, kappa, tau) in material
 * components (kappa the curvature, tau the torsion: t' = kappa n_r), so that
 *   R(s) = R0 exp(s [w]),  x(s) = x0 + R0 c(s),  c(s) = int_0^s exp(r [w]) e3 dr
 *        = e3 sin(a s)/a + (u x e3) (1 - cos(a s))/a + u u3 (s - sin(a s)/a),  u = w / a,
 * for constant w (a = |w|; lines, arcs, helices of radius rho and pitch 2 pi c:
 * kappa = rho / (rho^2 + c^2), tau = c / (rho^2 + c^2)), and for the spiral, whose radius of
 * curvature R(theta) = r0 + g theta grows with the angle turned (s = r0 theta + g theta^2/2),
 * a rotation by theta about the binormal with
 *   c1 = r0 - (r0 + g theta) cos theta + g sin theta,  c3 = (r0 + g theta) sin theta + g cos theta
 * - g. The next piece starts from the end's frame turned back by its roll.
 *
 * The material frame at s: d3 = t, d1 = -(up - (up.t) t) / |...| (away from the membrane,
 * which forms on the upper side), d2 = d3 x d1. The rod's natural strain at node j is the
 * axial vector of log(F(s_{j-1/2})^T F(s_{j+1/2})) / h (over h/2 at the ends), the rotation
 * that carries one midpoint frame to the next (rod.c builds R_j = R_{j-1} exp(h [u_j])). */
#include "bubblecast/mold.h"

#include "mold/mold_internal.h"

#include "core/core.h"
#include "core/vec3.h"
#include "rod/rod_internal.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_spline.h>
#include <math.h>
#include <string.h>

#define MAX_PIECES 1000
#define MAX_POINTS 100000

typedef struct piece_state {
    bc_mold_piece p;
    double s0, len; /* arc length at its start, its length */
    double x0[3];   /* start position */
    double R0[9];   /* start frame, rolled: [n_r, t x n_r, t] */
    double w[3];    /* constant rotation rate (LINE, ARC, HELIX) */
    /* POINTS: the spline (or polyline) through the global points */
    double *px; /* 3 npoints global positions */
    double *uk; /* chord-length knots */
    double *sk; /* arc length at the knots (from the piece's start) */
    gsl_spline *sp[3];
    gsl_interp_accel *acc[3];
} piece_state;

struct bc_mold {
    bc_mold_def def;
    int n;
    piece_state *ps;
    double length;
    gsl_integration_glfixed_table *gl;
};

bc_mold_def bc_mold_def_default(void)
{
    bc_mold_def d;
    memset(&d, 0, sizeof d);
    d.tangent[0] = 1;
    d.normal[1] = 1;
    d.up[2] = 1;
    return d;
}

/* Frame columns d1, d2, d3 into row-major F. */
static void set_frame(double F[9], const double d1[3], const double d2[3], const double d3[3])
{
    for (int i = 0; i < 3; i++) {
        F[3 * i] = d1[i];
        F[3 * i + 1] = d2[i];
        F[3 * i + 2] = d3[i];
    }
}

/* R0 c for a local vector c, added to x0. */
static void place(const double R0[9], const double x0[3], const double c[3], double x[3])
{
    for (int i = 0; i < 3; i++)
        x[i] = x0[i] + R0[3 * i] * c[0] + R0[3 * i + 1] * c[1] + R0[3 * i + 2] * c[2];
}

/* c(s) = int_0^s exp(r [w]) e3 dr. */
static void chord_const(const double w[3], double s, double c[3])
{
    double a = bc_norm3(w);
    if (a * s < 1e-4) {
        /* e3 s + (w x e3) s^2/2 + (w x (w x e3)) s^3/6 */
        double we[3] = {w[1], -w[0], 0}, wwe[3];
        bc_cross3(w, we, wwe);
        for (int i = 0; i < 3; i++)
            c[i] = we[i] * s * s / 2 + wwe[i] * s * s * s / 6;
        c[2] += s;
        return;
    }
    double u[3] = {w[0] / a, w[1] / a, w[2] / a}, sn = sin(a * s), cs = cos(a * s);
    double ue[3] = {u[1], -u[0], 0};
    for (int i = 0; i < 3; i++)
        c[i] = ue[i] * (1 - cs) / a + u[i] * u[2] * (s - sn / a);
    c[2] += sn / a;
}

/* The spiral's angle turned at s from its start. */
static double spiral_theta(const bc_mold_piece *p, double s)
{
    double r0 = p->radius, g = p->growth;
    /* (sqrt(r0^2 + 2 g s) - r0) / g, written without the cancellation at small g */
    return 2 * s / (sqrt(r0 * r0 + 2 * g * s) + r0);
}

/* |dp/du| of a spline piece. */
static double speed(const piece_state *q, double u)
{
    double d[3];
    for (int i = 0; i < 3; i++)
        d[i] = gsl_spline_eval_deriv(q->sp[i], u, q->acc[i]);
    return bc_norm3(d);
}

static double speed_f(double u, void *ctx) { return speed(ctx, u); }

/* Arc length of a spline piece from knot k to u (Gauss-Legendre, 20 points: the speed is
 * smooth inside an interval). */
static double arc_from_knot(const bc_mold *m, const piece_state *q, int k, double u)
{
    gsl_function f = {speed_f, (void *)q};
    return gsl_integration_glfixed(&f, q->uk[k], u, m->gl);
}

/* Position and unit tangent of piece q at local arc length t in [0, len]. */
static void piece_eval(const bc_mold *m, const piece_state *q, double t, double x[3], double tan[3],
                       double R[9])
{
    const bc_mold_piece *p = &q->p;
    double c[3], E[9];
    switch (p->kind) {
    case BC_MOLD_SPIRAL: {
        double th = spiral_theta(p, t), r0 = p->radius, g = p->growth;
        c[0] = r0 - (r0 + g * th) * cos(th) + g * sin(th);
        c[1] = 0;
        c[2] = (r0 + g * th) * sin(th) + g * cos(th) - g;
        place(q->R0, q->x0, c, x);
        double ph[3] = {0, th, 0};
        rod_expm(ph, E);
        rod_mul(q->R0, E, R);
        break;
    }
    case BC_MOLD_POINTS: {
        int np = p->npoints, k = 0;
        if (!p->smooth) {
            while (k < np - 2 && q->sk[k + 1] <= t)
                k++;
            double seg = q->sk[k + 1] - q->sk[k], f = seg > 0 ? (t - q->sk[k]) / seg : 0;
            double d[3];
            for (int i = 0; i < 3; i++) {
                d[i] = q->px[3 * (k + 1) + i] - q->px[3 * k + i];
                x[i] = q->px[3 * k + i] + f * d[i];
            }
            double nd = bc_norm3(d);
            for (int i = 0; i < 3; i++)
                tan[i] = d[i] / nd;
            return;
        }
        while (k < np - 2 && q->sk[k + 1] <= t)
            k++;
        /* Newton on the arc length from knot k */
        double u0 = q->uk[k], u1 = q->uk[k + 1], sa = q->sk[k], sb = q->sk[k + 1];
        double u = sb > sa ? u0 + (u1 - u0) * (t - sa) / (sb - sa) : u0;
        /* the guess may round past the knots (GSL evaluates to NaN out there) */
        u = fmin(fmax(u, u0), u1);
        for (int it = 0; it < 50; it++) {
            double f = sa + arc_from_knot(m, q, k, u) - t, v = speed(q, u);
            if (!(v > 0) || !isfinite(f)) /* build_points refuses a spline that stops */
                break;
            double du = f / v;
            u -= du;
            if (u < u0)
                u = u0;
            if (u > u1)
                u = u1;
            if (fabs(du) < 1e-15 * (1 + fabs(u1)))
                break;
        }
        double d[3];
        for (int i = 0; i < 3; i++) {
            x[i] = gsl_spline_eval(q->sp[i], u, q->acc[i]);
            d[i] = gsl_spline_eval_deriv(q->sp[i], u, q->acc[i]);
        }
        double nd = bc_norm3(d);
        for (int i = 0; i < 3; i++)
            tan[i] = d[i] / nd;
        return;
    }
    default: {
        chord_const(q->w, t, c);
        place(q->R0, q->x0, c, x);
        double ph[3] = {t * q->w[0], t * q->w[1], t * q->w[2]};
        rod_expm(ph, E);
        rod_mul(q->R0, E, R);
    }
    }
    for (int i = 0; i < 3; i++)
        tan[i] = R[3 * i + 2];
}

static void free_piece(piece_state *q)
{
    for (int i = 0; i < 3; i++) {
        if (q->sp[i])
            gsl_spline_free(q->sp[i]);
        if (q->acc[i])
            gsl_interp_accel_free(q->acc[i]);
    }
    bc_free(q->px);
    bc_free(q->uk);
    bc_free(q->sk);
}

void bc_mold_destroy(bc_mold *m)
{
    if (!m)
        return;
    for (int k = 0; k < m->n; k++)
        free_piece(&m->ps[k]);
    bc_free(m->ps);
    bc_free((void *)m->def.turns);
    if (m->gl)
        gsl_integration_glfixed_table_free(m->gl);
    bc_free(m);
}

int mold_points_fault(const bc_mold_piece *p, char *why, size_t n)
{
    int np = p->npoints;
    double total = 0;
    for (int j = 1; j < np; j++) {
        const double *a = p->points + 3 * (j - 1), *b = p->points + 3 * j;
        double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        total += bc_norm3(d);
    }
    const char *curve = p->smooth ? "spline" : "polyline";
    for (int j = 1; j < np; j++) {
        const double *a = p->points + 3 * (j - 1), *b = p->points + 3 * j;
        double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, l = bc_norm3(d);
        if (!(l >= MOLD_MIN_CHORD * total)) {
            snprintf(why, n,
                     "%.3g m from the point before it: successive points of a %s must be at "
                     "least %g of its chord length (%g m) apart",
                     l, curve, MOLD_MIN_CHORD, total);
            return j;
        }
        if (j + 1 < np) {
            const double *c = p->points + 3 * (j + 1);
            double e[3] = {c[0] - b[0], c[1] - b[1], c[2] - b[2]}, x[3];
            bc_cross3(d, e, x);
            double turn = atan2(bc_norm3(x), bc_dot3(d, e));
            if (turn > MOLD_MAX_CORNER) {
                snprintf(why, n,
                         "the %s doubles back on itself here: it turns by %.4g deg between the "
                         "chords before and after this point (at most %.4g deg)",
                         curve, turn * 180 / BC_PI, MOLD_MAX_CORNER * 180 / BC_PI);
                return j;
            }
        }
    }
    return -1;
}

/* Ranges: lengths 1 um to 1 km, radii of curvature from 10 um (the thinnest tube a cast
 * takes, cast.h) to 1 km, points within 1 km of the piece's start: far around the paper's
 * molds (centimetres), and every product of them finite. */
static int check_piece(const bc_mold_piece *p, int k)
{
    char f[64];
    int s = 0;
#define FIELD(name) (snprintf(f, sizeof f, "mold piece %d: %s", k, name), f)
    switch (p->kind) {
    case BC_MOLD_LINE:
        s = bc_check_range(FIELD("length"), p->length, "m", 1e-6, false, 1e3, false);
        break;
    case BC_MOLD_ARC:
        if ((s = bc_check_range(FIELD("radius"), p->radius, "m", 1e-5, false, 1e3, false)) ||
            (s = bc_check_range(FIELD("angle"), p->angle, "rad", 0, true, 1e4, false)))
            break;
        s = bc_check_range(FIELD("roll"), p->roll, "rad", -1e3, false, 1e3, false);
        break;
    case BC_MOLD_HELIX:
        if ((s = bc_check_range(FIELD("length"), p->length, "m", 1e-6, false, 1e3, false)) ||
            (s = bc_check_range(FIELD("radius"), p->radius, "m", 1e-5, false, 1e3, false)) ||
            (s = bc_check_range(FIELD("pitch"), p->pitch, "m", -1e3, false, 1e3, false)))
            break;
        s = bc_check_range(FIELD("roll"), p->roll, "rad", -1e3, false, 1e3, false);
        break;
    case BC_MOLD_SPIRAL:
        if ((s = bc_check_range(FIELD("radius"), p->radius, "m", 1e-5, false, 1e3, false)) ||
            (s = bc_check_range(FIELD("angle"), p->angle, "rad", 0, true, 1e4, false)) ||
            (s = bc_check_range(FIELD("growth"), p->growth, "m", 0, false, 1e3, false)))
            break;
        s = bc_check_range(FIELD("roll"), p->roll, "rad", -1e3, false, 1e3, false);
        break;
    case BC_MOLD_POINTS: {
        int lo = p->smooth ? 3 : 2;
        if (!p->points || p->npoints < lo || p->npoints > MAX_POINTS)
            return bc_error(BC_ERR_INVALID,
                            "mold piece %d: npoints = %d: must be %d to %d (a %s) with the "
                            "points given",
                            k, p->npoints, lo, MAX_POINTS, p->smooth ? "spline" : "polyline");
        for (int i = 0; i < 3 * p->npoints; i++)
            if ((s = bc_check_range(FIELD("points"), p->points[i], "m", -1e3, false, 1e3, false)))
                return s;
        if (fabs(p->points[0]) + fabs(p->points[1]) + fabs(p->points[2]) != 0)
            return bc_error(BC_ERR_INVALID,
                            "mold piece %d: points[0] = (%g, %g, %g) m: the first point is "
                            "the piece's start, (0, 0, 0)",
                            k, p->points[0], p->points[1], p->points[2]);
        for (int j = 1; j < p->npoints; j++) {
            const double *a = p->points + 3 * (j - 1), *b = p->points + 3 * j;
            double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
            if (!(bc_norm3(d) > 0))
                return bc_error(BC_ERR_INVALID,
                                "mold piece %d: points %d and %d coincide at (%g, %g, %g) m", k,
                                j - 1, j, b[0], b[1], b[2]);
        }
        char why[160];
        int j = mold_points_fault(p, why, sizeof why);
        if (j >= 0) {
            const double *b = p->points + 3 * j;
            return bc_error(BC_ERR_INVALID, "mold piece %d: points[%d] = (%g, %g, %g) m: %s", k, j,
                            b[0], b[1], b[2], why);
        }
        break;
    }
    default:
        return bc_error(BC_ERR_INVALID,
                        "mold piece %d: kind = %d: must be 0 (line), 1 (arc), 2 (helix), 3 "
                        "(spiral) or 4 (points)",
                        k, p->kind);
    }
#undef FIELD
    return s;
}

/* The rolled start frame of a piece from the carried frame R (columns n, b, t). */
static void roll_frame(const double R[9], double roll, double out[9])
{
    double ph[3] = {0, 0, roll}, E[9];
    rod_expm(ph, E);
    rod_mul(R, E, out);
}

static int build_points(bc_mold *m, piece_state *q, int k)
{
    const bc_mold_piece *p = &q->p;
    int np = p->npoints;
    q->px = bc_malloc(sizeof(double) * 3 * (size_t)np);
    q->uk = bc_malloc(sizeof(double) * (size_t)np);
    q->sk = bc_malloc(sizeof(double) * (size_t)np);
    if (!q->px || !q->uk || !q->sk)
        return bc_error(BC_ERR_NOMEM, "mold piece %d: out of memory for %d points", k, np);
    /* global positions: x0 + t P0 + n P1 + b P2 with the unrolled frame (columns n, b, t) */
    for (int j = 0; j < np; j++) {
        const double *P = p->points + 3 * j;
        for (int i = 0; i < 3; i++)
            q->px[3 * j + i] =
                q->x0[i] + q->R0[3 * i + 2] * P[0] + q->R0[3 * i] * P[1] + q->R0[3 * i + 1] * P[2];
    }
    q->uk[0] = 0;
    for (int j = 1; j < np; j++) {
        double d[3];
        for (int i = 0; i < 3; i++)
            d[i] = q->px[3 * j + i] - q->px[3 * (j - 1) + i];
        q->uk[j] = q->uk[j - 1] + bc_norm3(d);
    }
    if (!p->smooth) {
        memcpy(q->sk, q->uk, sizeof(double) * (size_t)np);
        q->len = q->uk[np - 1];
        return BC_OK;
    }
    double *col = bc_malloc(sizeof(double) * (size_t)np);
    if (!col)
        return bc_error(BC_ERR_NOMEM, "mold piece %d: out of memory", k);
    for (int i = 0; i < 3; i++) {
        q->sp[i] = gsl_spline_alloc(gsl_interp_cspline, (size_t)np);
        q->acc[i] = gsl_interp_accel_alloc();
        if (!q->sp[i] || !q->acc[i]) {
            bc_free(col);
            return bc_error(BC_ERR_NOMEM, "mold piece %d: out of memory for the spline", k);
        }
        for (int j = 0; j < np; j++)
            col[j] = q->px[3 * j + i];
        int gs = gsl_spline_init(q->sp[i], q->uk, col, (size_t)np);
        if (gs) {
            bc_free(col);
            return bc_error(BC_ERR_INVALID,
                            "mold piece %d: the spline through its %d points cannot be built (%s)",
                            k, np, gsl_strerror(gs));
        }
    }
    bc_free(col);
    /* The chord-length parameter makes the speed |dp/du| about 1; a spline that stops
     * (speed near 0 somewhere between knots) has no tangent there. Sampled at 8 points per
     * interval, with the knots. */
    for (int j = 0; j + 1 < np; j++)
        for (int r = 0; r <= 8; r++) {
            double u = q->uk[j] + (q->uk[j + 1] - q->uk[j]) * r / 8.0, v = speed(q, u);
            if (!(v > 1e-3) || !isfinite(v))
                return bc_error(BC_ERR_INVALID,
                                "mold piece %d: the spline stops between points[%d] and "
                                "points[%d] (|dp/du| = %g, about 1 for a curve that runs on): "
                                "space the points more evenly",
                                k, j, j + 1, v);
        }
    q->sk[0] = 0;
    for (int j = 1; j < np; j++) {
        q->sk[j] = q->sk[j - 1] + arc_from_knot(m, q, j - 1, q->uk[j]);
        if (!(q->sk[j] > q->sk[j - 1]) || !isfinite(q->sk[j]))
            return bc_error(BC_ERR_INVALID,
                            "mold piece %d: the spline's arc length from points[%d] to "
                            "points[%d] is %g m: not a curve that runs on",
                            k, j - 1, j, q->sk[j] - q->sk[j - 1]);
    }
    q->len = q->sk[np - 1];
    return BC_OK;
}

int bc_mold_create(const bc_mold_def *def, bc_mold **out)
{
    if (!def || !out)
        return bc_error(BC_ERR_INVALID, "mold: NULL argument");
    *out = NULL;
    if (!def->pieces || def->npieces < 1 || def->npieces > MAX_PIECES)
        return bc_error(BC_ERR_INVALID, "mold: npieces = %d: must be 1 to %d with the pieces given",
                        def->npieces, MAX_PIECES);
    int s;
    const char *vn[3] = {"mold origin", "mold tangent", "mold up"};
    const double *vv[3] = {def->origin, def->tangent, def->up};
    for (int v = 0; v < 3; v++)
        for (int i = 0; i < 3; i++)
            if ((s = v == 0 ? bc_check_range(vn[v], vv[v][i], "m", -1e3, false, 1e3, false)
                            : bc_check_finite(vn[v], vv[v][i], "")))
                return s;
    double t[3], nrm[3], b[3], up[3];
    double nt = bc_norm3(def->tangent), nu = bc_norm3(def->up);
    if (!(nt > 0) || !(nu > 0))
        return bc_error(BC_ERR_INVALID, "mold: tangent and up must be nonzero vectors");
    for (int i = 0; i < 3; i++) {
        t[i] = def->tangent[i] / nt;
        up[i] = def->up[i] / nu;
    }
    double nn = bc_dot3(def->normal, t);
    for (int i = 0; i < 3; i++)
        nrm[i] = def->normal[i] - nn * t[i];
    double nl = bc_norm3(nrm);
    if (!(nl > 1e-12))
        return bc_error(BC_ERR_INVALID,
                        "mold normal = (%g, %g, %g): must not be parallel to the tangent",
                        def->normal[0], def->normal[1], def->normal[2]);
    for (int i = 0; i < 3; i++)
        nrm[i] /= nl;
    bc_cross3(t, nrm, b);
    for (int k = 0; k < def->npieces; k++)
        if ((s = check_piece(&def->pieces[k], k)))
            return s;
    if (def->nturns < 0 || def->nturns > MAX_PIECES || (def->nturns > 0 && !def->turns))
        return bc_error(BC_ERR_INVALID, "mold: nturns = %d: must be 0 to %d with the turns given",
                        def->nturns, MAX_PIECES);
    for (int k = 0; k < def->nturns; k++) {
        const bc_mold_turn *u = &def->turns[k];
        char f[64];
        snprintf(f, sizeof f, "mold turn %d: angle", k);
        if ((s = bc_check_range(f, u->angle, "rad", -1e3, false, 1e3, false)))
            return s;
        snprintf(f, sizeof f, "mold turn %d: over", k);
        if ((s = bc_check_range(f, u->over, "m", 0, true, 1e3, false)))
            return s;
        snprintf(f, sizeof f, "mold turn %d: at", k);
        if ((s = bc_check_range(f, u->at, "m", -1e3, false, 1e3, false)))
            return s;
        if (k > 0 && !(u->at > def->turns[k - 1].at))
            return bc_error(BC_ERR_INVALID,
                            "mold turn %d: at = %g m: must be beyond the previous turn's %g m", k,
                            u->at, def->turns[k - 1].at);
    }
    bc_mold *m = bc_calloc(1, sizeof *m);
    if (!m)
        return bc_error(BC_ERR_NOMEM, "mold: out of memory");
    m->def = *def;
    memcpy(m->def.up, up, sizeof up);
    /* the mold keeps its own copies: the pieces in ps (points only for the build), turns */
    m->def.pieces = NULL;
    m->def.turns = NULL;
    if (def->nturns > 0) {
        bc_mold_turn *tc = bc_malloc(sizeof *tc * (size_t)def->nturns);
        if (!tc) {
            bc_free(m);
            return bc_error(BC_ERR_NOMEM, "mold: out of memory");
        }
        memcpy(tc, def->turns, sizeof *tc * (size_t)def->nturns);
        m->def.turns = tc;
    }
    m->ps = bc_calloc((size_t)def->npieces, sizeof *m->ps);
    m->gl = gsl_integration_glfixed_table_alloc(20);
    if (!m->ps || !m->gl) {
        bc_mold_destroy(m);
        return bc_error(BC_ERR_NOMEM, "mold: out of memory");
    }
    m->n = def->npieces;
    /* the carried frame, columns (n, b, t), and the current point */
    double R[9], x[3];
    set_frame(R, nrm, b, t);
    memcpy(x, def->origin, sizeof x);
    double s0 = 0;
    for (int k = 0; k < m->n; k++) {
        piece_state *q = &m->ps[k];
        q->p = def->pieces[k];
        q->s0 = s0;
        memcpy(q->x0, x, sizeof x);
        double roll = q->p.kind == BC_MOLD_LINE || q->p.kind == BC_MOLD_POINTS ? 0 : q->p.roll;
        roll_frame(R, roll, q->R0);
        switch (q->p.kind) {
        case BC_MOLD_LINE:
            q->len = q->p.length;
            break;
        case BC_MOLD_ARC:
            q->w[1] = 1.0 / q->p.radius;
            q->len = q->p.radius * q->p.angle;
            break;
        case BC_MOLD_HELIX: {
            double rho = q->p.radius, c = q->p.pitch / (2 * BC_PI), d = rho * rho + c * c;
            q->w[1] = rho / d;
            q->w[2] = c / d;
            q->len = q->p.length;
            break;
        }
        case BC_MOLD_SPIRAL:
            q->len = q->p.radius * q->p.angle + 0.5 * q->p.growth * q->p.angle * q->p.angle;
            break;
        case BC_MOLD_POINTS:
            if ((s = build_points(m, q, k))) {
                bc_mold_destroy(m);
                return s;
            }
            break;
        }
        /* the end: position, and the carried frame for the next piece */
        double tan[3], Re[9];
        piece_eval(m, q, q->len, x, tan, Re);
        if (!(isfinite(x[0]) && isfinite(x[1]) && isfinite(x[2]) && isfinite(tan[0]) &&
              isfinite(tan[1]) && isfinite(tan[2]))) {
            bc_mold_destroy(m);
            return bc_error(BC_ERR_INVALID,
                            "mold piece %d: its end is not a finite point (a curve no mold "
                            "can hold)",
                            k);
        }
        if (q->p.kind == BC_MOLD_POINTS || q->p.kind == BC_MOLD_LINE) {
            /* carried by the rotation taking the first tangent to the last (for a line,
             * none) */
            double t0[3] = {q->R0[2], q->R0[5], q->R0[8]}, ax[3];
            bc_cross3(t0, tan, ax);
            double sn = bc_norm3(ax), cs = bc_dot3(t0, tan);
            double ang = atan2(sn, cs), ph[3] = {0, 0, 0}, E[9], Rn[9];
            if (sn > 1e-12)
                for (int i = 0; i < 3; i++)
                    ph[i] = ax[i] / sn * ang;
            else if (cs < 0) /* turned right back: half a turn about the carried normal */
                for (int i = 0; i < 3; i++)
                    ph[i] = BC_PI * R[3 * i];
            rod_expm(ph, E); /* spatial rotation */
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++)
                    Rn[3 * i + j] =
                        E[3 * i] * R[j] + E[3 * i + 1] * R[3 + j] + E[3 * i + 2] * R[6 + j];
            memcpy(R, Rn, sizeof R);
        } else {
            roll_frame(Re, -roll, R);
        }
        s0 += q->len;
    }
    m->length = s0;
    for (int k = 0; k < def->nturns; k++) {
        const bc_mold_turn *u = &def->turns[k];
        if (!(u->at - 0.5 * u->over >= 0 && u->at + 0.5 * u->over <= s0)) {
            bc_mold_destroy(m);
            return bc_error(BC_ERR_INVALID,
                            "mold turn %d: at = %g m, over = %g m: the transition must lie inside "
                            "the mold, 0 to %g m",
                            k, u->at, u->over, s0);
        }
    }
    *out = m;
    return BC_OK;
}

/* The membrane's turn at s: the sum of each turn's angle times a quintic smoothstep over
 * its transition. */
static double turn_angle(const bc_mold *m, double s)
{
    double phi = 0;
    for (int k = 0; k < m->def.nturns; k++) {
        const bc_mold_turn *u = &m->def.turns[k];
        double t = (s - u->at) / u->over + 0.5;
        if (t <= 0)
            continue;
        double w = t >= 1 ? 1.0 : t * t * t * (t * (6 * t - 15) + 10);
        phi += u->angle * w;
    }
    return phi;
}

double bc_mold_length(const bc_mold *m) { return m ? m->length : 0.0; }

int bc_mold_frame(const bc_mold *m, double s, double x[3], double F[9])
{
    if (!m || !x || !F)
        return bc_error(BC_ERR_INVALID, "mold frame: NULL argument");
    if (!(s >= -1e-12 * m->length && s <= m->length * (1 + 1e-12)))
        return bc_error(BC_ERR_INVALID, "mold frame: s = %g m: must be 0 to %g m (the length)", s,
                        m->length);
    int k = 0;
    while (k < m->n - 1 && m->ps[k + 1].s0 <= s)
        k++;
    const piece_state *q = &m->ps[k];
    double t = s - q->s0, tan[3], R[9];
    if (t < 0)
        t = 0;
    if (t > q->len)
        t = q->len;
    piece_eval(m, q, t, x, tan, R);
    const double *up = m->def.up;
    double ut = bc_dot3(up, tan), mm[3], d1[3], d2[3];
    for (int i = 0; i < 3; i++)
        mm[i] = up[i] - ut * tan[i];
    double ml = bc_norm3(mm);
    if (!(ml > 1e-6))
        return bc_error(BC_ERR_INVALID,
                        "mold: the tangent is vertical at s = %g m (piece %d): the membrane's "
                        "side is undefined there (tilt the mold or its up direction)",
                        s, k);
    for (int i = 0; i < 3; i++)
        d1[i] = -mm[i] / ml;
    bc_cross3(tan, d1, d2);
    double phi = turn_angle(m, s);
    if (phi != 0) {
        double c = cos(phi), sn = sin(phi), e1[3], e2[3];
        for (int i = 0; i < 3; i++) {
            e1[i] = c * d1[i] + sn * d2[i];
            e2[i] = -sn * d1[i] + c * d2[i];
        }
        memcpy(d1, e1, sizeof d1);
        memcpy(d2, e2, sizeof d2);
    }
    set_frame(F, d1, d2, tan);
    return BC_OK;
}

int bc_mold_rod(const bc_mold *m, bc_rod_def *def, double *intrinsic)
{
    if (!m || !def || !intrinsic)
        return bc_error(BC_ERR_INVALID, "mold rod: NULL argument");
    int n = def->segments, s;
    if (n < 2 || n > 10000000)
        return bc_error(BC_ERR_INVALID, "segments = %d: must be 2 to 10000000", n);
    double L = m->length, h = L / n, x[3], Fa[9], Fb[9], Q[9], phi[3];
    if ((s = bc_mold_frame(m, 0, x, Fa)))
        return s;
    def->length = L;
    for (int i = 0; i < 3; i++) {
        def->origin[i] = x[i];
        def->tangent[i] = Fa[3 * i + 2];
        def->normal[i] = Fa[3 * i];
    }
    for (int j = 0; j <= n; j++) {
        double sa = j == 0 ? 0 : (j - 0.5) * h, sb = j == n ? L : (j + 0.5) * h;
        if ((s = bc_mold_frame(m, sa, x, Fa)) || (s = bc_mold_frame(m, sb, x, Fb)))
            return s;
        rod_mulT(Fa, Fb, Q);
        rod_logm(Q, phi);
        if (sqrt(phi[0] * phi[0] + phi[1] * phi[1] + phi[2] * phi[2]) > 2.0)
            return bc_error(BC_ERR_INVALID,
                            "mold rod: the mold turns by more than 2 rad between s = %g and %g "
                            "m: more segments than %d",
                            sa, sb, n);
        for (int i = 0; i < 3; i++)
            intrinsic[3 * j + i] = phi[i] / (sb - sa);
    }
    return BC_OK;
}
