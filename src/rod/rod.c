/* The rod engine: definition, natural shape, queries.
 *
 * Model (Kirchhoff rod, discretised on a staggered grid: positions at the nodes s_j = j h,
 * frames at the segment midpoints). Strains of the state (x_j, R_j):
 *   eps_j   = R_j^T (x_{j+1} - x_j) / h - e3                       (stretch and shear)
 *   kappa_j = axial(Q - Q^T) / (2 l),   Q = R_{j-1}^T R_j          (bending and twist)
 * with l = h at interior nodes, l = h/2 from the clamp's frame Rc to R_0 and from R_{N-1}
 * to a clamped end's frame. For a uniform strain u (a helix) Q = exp(l [u]) exactly and
 * kappa = u sin(l |u|) / (l |u|) = u + O(h^2). Energy
 *   E = sum_j (h/2) (eps_j - eps0_j) . S (eps_j - eps0_j)
 *     + sum_j (l/2) (kappa_j - kappa0_j) . K (kappa_j - kappa0_j)
 * where kappa0_j, eps0_j are the same measures taken on the exact helix of the natural
 * strain u0 (kappa0 = u0 sin(l|u0|)/(l|u0|); eps0 = v0/h - e3 with
 *   v0 = int_{-h/2}^{h/2} exp(s [u0]) e3 ds = h e3 + c (u0 u0_3 - |u0|^2 e3),
 *   c = (h - (2/|u0|) sin(|u0| h/2)) / |u0|^2,
 * the chord of the helix over a segment, in the segment's frame): the unloaded rod is then
 * exactly the natural helix (an arc for in-plane curvature), node for node, whatever h.
 * S = diag(GA, GA, EA), K = diag(B1, B2, C). The natural strain
 *   u0 = kappa_n f_j (-sin beta, cos beta, 0) + u_intrinsic,
 * f_j the optional curvature profile. Loads: the net weight w per length lumped at the
 * nodes (h, h/2 at the ends), dead end force and moment, a frictionless plane acting on
 * every node not held, self-contact between the tubes (radius a): node against the line
 * of each segment more than pi a away along the rod, weighted along the segment so that
 * the sum is smooth; both penalise an overlap d by (k/2) s(d)^2, s a softplus of d
 * (rod_energy.c). The clamp: x_0 held; the half-cell clamp keeps Rc at s = 0 and bends over h/2 to
 * R_0 (the Dirichlet condition of a cell-centred scheme: second order); the element
 * clamp holds R_0 = Rc and x_1 (first order; discrete elastic rods, Bergou et al. 2008, clamp so).
 *
 * Assumptions: quasi-static, elastic, linear constitutive law in the strains (small
 * strains, large rotations), dead loads; the natural curvature follows the pressure
 * instantly; the end moment's Hessian is left out in 3D (exact in planar mode, where
 * rotations commute). References: Antman, Nonlinear Problems of Elasticity (2005);
 * Audoly & Pomeau, Elasticity and Geometry (2010); Bergou et al., ACM TOG 27, 63 (2008);
 * Riks (1979) and Keller (1977) for the continuation. */
#include "rod_internal.h"

#include "core/core.h"
#include "core/vec3.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

bc_rod_def bc_rod_def_default(void)
{
    bc_rod_def d;
    memset(&d, 0, sizeof d);
    d.length = 0.32;
    d.segments = 100;
    d.bending_stiffness = 4.4e-4;
    d.bending_stiffness_2 = NAN;
    d.twist_stiffness = NAN;
    d.stretch_stiffness = NAN;
    d.shear_stiffness = NAN;
    d.weight_per_length = 0.0;
    d.gravity[1] = -1.0;
    d.tangent[0] = 1.0;
    d.normal[1] = 1.0;
    d.start = BC_ROD_CLAMPED;
    d.clamp = BC_ROD_CLAMP_HALF_CELL;
    d.end = BC_ROD_FREE;
    d.end_tangent[0] = 1.0;
    d.end_normal[1] = 1.0;
    d.plane_normal[1] = 1.0;
    d.plane_stiffness = NAN;
    d.friction_slip = NAN;
    for (int k = 0; k < BC_ROD_MAX_OBSTACLES; k++)
        d.obstacle[k].stiffness = NAN; /* the plane's */
    d.tube_radius = 0.0;
    d.contact_stiffness = NAN;
    d.param = BC_ROD_PARAM_CURVATURE;
    d.param_direction[1] = -1.0;
    d.tolerance = 1e-9;
    d.max_iterations = 40;
    d.step_initial = 0.05;
    d.step_min = 1e-8;
    d.step_max = 0.5;
    d.max_steps = 100000;
    d.node_force = NULL;
    d.load = NULL;
    d.load_context = NULL;
    return d;
}

/* ---------------------------------------------------------------- 3x3 helpers */

void rod_mul(const double A[9], const double B[9], double C[9])
{
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++)
            C[3 * i + k] = A[3 * i] * B[k] + A[3 * i + 1] * B[3 + k] + A[3 * i + 2] * B[6 + k];
}

void rod_mulT(const double A[9], const double B[9], double C[9])
{
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++)
            C[3 * i + k] = A[i] * B[k] + A[3 + i] * B[3 + k] + A[6 + i] * B[6 + k];
}

void rod_expm(const double p[3], double E[9])
{
    double t2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
    double t = sqrt(t2);
    double a, b; /* sin t / t, (1 - cos t) / t^2 */
    if (t < 1e-4) {
        a = 1.0 - t2 / 6.0 + t2 * t2 / 120.0;
        b = 0.5 - t2 / 24.0 + t2 * t2 / 720.0;
    } else {
        a = sin(t) / t;
        b = (1.0 - cos(t)) / t2;
    }
    /* E = I + a [p] + b [p]^2, [p]^2 = p p^T - t2 I */
    E[0] = 1.0 + b * (p[0] * p[0] - t2);
    E[4] = 1.0 + b * (p[1] * p[1] - t2);
    E[8] = 1.0 + b * (p[2] * p[2] - t2);
    E[1] = -a * p[2] + b * p[0] * p[1];
    E[3] = a * p[2] + b * p[0] * p[1];
    E[2] = a * p[1] + b * p[0] * p[2];
    E[6] = -a * p[1] + b * p[0] * p[2];
    E[5] = -a * p[0] + b * p[1] * p[2];
    E[7] = a * p[0] + b * p[1] * p[2];
}

void rod_logm(const double M[9], double p[3])
{
    double c = 0.5 * (M[0] + M[4] + M[8] - 1.0);
    c = c > 1.0 ? 1.0 : (c < -1.0 ? -1.0 : c);
    double t = acos(c);
    double s[3] = {0.5 * (M[7] - M[5]), 0.5 * (M[2] - M[6]), 0.5 * (M[3] - M[1])};
    if (t < 1e-6) {
        for (int i = 0; i < 3; i++)
            p[i] = s[i];
        return;
    }
    if (t < BC_PI - 1e-6) {
        double f = t / sin(t);
        for (int i = 0; i < 3; i++)
            p[i] = f * s[i];
        return;
    }
    /* Near pi: the axis from the symmetric part, M = -I + 2 n n^T. */
    int k = 0;
    for (int i = 1; i < 3; i++)
        if (M[4 * i] > M[4 * k])
            k = i;
    double n[3];
    double nk = sqrt(fmax(0.5 * (M[4 * k] + 1.0), 0.0));
    for (int i = 0; i < 3; i++)
        n[i] = i == k ? nk : 0.5 * (M[3 * i + k] + M[3 * k + i]) / (2.0 * nk);
    double dot = n[0] * s[0] + n[1] * s[1] + n[2] * s[2];
    if (dot < 0)
        t = -t;
    for (int i = 0; i < 3; i++)
        p[i] = t * n[i];
}

/* Frame from tangent and normal (orthogonalised): columns d1 = n, d2 = t x n, d3 = t. */
static int make_frame(const char *tname, const double t_in[3], const char *nname,
                      const double n_in[3], double F[9])
{
    double t[3], n[3];
    double lt = bc_norm3(t_in);
    if (!(lt > 0) || !isfinite(lt))
        return bc_error(BC_ERR_INVALID, "%s = (%g, %g, %g): must be a nonzero finite vector", tname,
                        t_in[0], t_in[1], t_in[2]);
    for (int i = 0; i < 3; i++)
        t[i] = t_in[i] / lt;
    double dn = n_in[0] * t[0] + n_in[1] * t[1] + n_in[2] * t[2];
    for (int i = 0; i < 3; i++)
        n[i] = n_in[i] - dn * t[i];
    double ln = bc_norm3(n);
    if (!(ln > 1e-9 * (bc_norm3(n_in) + 1e-300)) || !isfinite(ln))
        return bc_error(BC_ERR_INVALID, "%s = (%g, %g, %g): must be finite and not parallel to %s",
                        nname, n_in[0], n_in[1], n_in[2], tname);
    for (int i = 0; i < 3; i++)
        n[i] /= ln;
    double b[3] = {t[1] * n[2] - t[2] * n[1], t[2] * n[0] - t[0] * n[2], t[0] * n[1] - t[1] * n[0]};
    for (int i = 0; i < 3; i++) {
        F[3 * i + 0] = n[i];
        F[3 * i + 1] = b[i];
        F[3 * i + 2] = t[i];
    }
    return BC_OK;
}

/* ---------------------------------------------------------------- parameters */

double rod_node_weight(const bc_rod *r, int j)
{
    double f = r->wprof ? r->wprof[j] : 1.0;
    return r->def.weight_per_length * r->h * (j == 0 || j == r->n ? 0.5 : 1.0) * f;
}

double rod_param_scale(const bc_rod *r, int param)
{
    switch (param) {
    case BC_ROD_PARAM_CURVATURE:
        return 1.0 / r->def.length;
    case BC_ROD_PARAM_END_FORCE:
        return r->fscale;
    case BC_ROD_PARAM_END_POSITION:
        return r->def.length;
    default:
        return 1.0;
    }
}

double rod_param_get(const bc_rod *r, int param)
{
    switch (param) {
    case BC_ROD_PARAM_CURVATURE:
        return r->kappa_n;
    case BC_ROD_PARAM_END_FORCE:
        return r->force_add;
    case BC_ROD_PARAM_END_POSITION:
        return r->disp;
    default:
        return r->load;
    }
}

void rod_param_set(bc_rod *r, int param, double v)
{
    if (rod_param_get(r, param) != v)
        r->fresh = 0;
    switch (param) {
    case BC_ROD_PARAM_CURVATURE:
        r->kappa_n = v;
        break;
    case BC_ROD_PARAM_END_FORCE:
        r->force_add = v;
        break;
    case BC_ROD_PARAM_END_POSITION:
        r->disp = v;
        break;
    default:
        r->load = v;
        break;
    }
    rod_apply_held(r);
}

void rod_natural_u(const bc_rod *r, int node, double u[3])
{
    double k = r->def.curvature_of ? r->def.curvature_of(r->def.curvature_context, node, r->kappa_n)
                                   : r->kappa_n * (r->prof ? r->prof[node] : 1.0);
    const double *ic = r->iprof ? r->iprof + 3 * node : r->def.intrinsic_curvature;
    u[0] = -k * sin(r->def.bend_angle) + ic[0];
    u[1] = k * cos(r->def.bend_angle) + ic[1];
    u[2] = ic[2];
}

/* The chord of segment j on the natural helix, in the segment's frame, less h e3:
 *   v0 - h e3 = int_{-h/2}^{h/2} exp(s [u]) e3 ds - h e3 = c (u u_3 - |u|^2 e3),
 *   c = (h - (2/|u|) sin(|u| h/2)) / |u|^2,
 * with u the segment's natural strain, the mean of its two nodes'. */
void rod_natural_chord(const bc_rod *r, int j, double v[3])
{
    double u[3], u1[3], h = r->h;
    rod_natural_u(r, j, u);
    rod_natural_u(r, j + 1, u1);
    for (int i = 0; i < 3; i++)
        u[i] = 0.5 * (u[i] + u1[i]);
    double a2 = u[0] * u[0] + u[1] * u[1] + u[2] * u[2], a = sqrt(a2);
    double c = a < 1e-6 ? h * h * h / 24.0 * (1.0 - a2 * h * h / 80.0)
                        : (h - 2.0 / a * sin(0.5 * a * h)) / a2;
    v[0] = c * u[0] * u[2];
    v[1] = c * u[1] * u[2];
    v[2] = c * (u[2] * u[2] - a2);
}

/* The held DOFs at their held values. The end's held values move from the natural shape's
 * (load factor 0) to the targets (1). */
void rod_apply_held(bc_rod *r)
{
    r->fresh = 0;
    const bc_rod_def *d = &r->def;
    if (d->start != BC_ROD_FREE)
        for (int i = 0; i < 3; i++)
            r->x[i] = d->origin[i];
    if (d->start == BC_ROD_CLAMPED && d->clamp == BC_ROD_CLAMP_ELEMENT) {
        memcpy(r->R, r->Rc, sizeof r->Rc);
        /* x_1 = x_0 + Rc v0: the natural chord of the first segment. */
        double v[3];
        rod_natural_chord(r, 0, v);
        v[2] += r->h;
        for (int i = 0; i < 3; i++)
            r->x[3 + i] =
                r->x[i] + r->Rc[3 * i] * v[0] + r->Rc[3 * i + 1] * v[1] + r->Rc[3 * i + 2] * v[2];
    }
    double t = r->loaded ? 1.0 : r->load;
    double *xe = r->x + 3 * r->n;
    for (int i = 0; i < 3; i++) {
        if (!r->fix_end[i])
            continue;
        double target = r->hold[i] + r->disp * r->pdir[i];
        xe[i] = (1.0 - t) * r->xe0[i] + t * target;
    }
}

/* ---------------------------------------------------------------- natural shape */

/* The exact natural shape from the start's frame: R_0 = Rc exp(l0 [u0]), R_j = R_{j-1}
 * exp(h [u0_j]), x_{j+1} = x_j + R_j v0_j. */
static void natural_shape(bc_rod *r)
{
    const bc_rod_def *d = &r->def;
    double h = r->h;
    for (int i = 0; i < 3; i++)
        r->x[i] = d->origin[i];
    double Rprev[9];
    memcpy(Rprev, r->Rc, sizeof Rprev);
    for (int j = 0; j < r->n; j++) {
        double u[3], p[3], E[9];
        double l =
            j == 0
                ? (d->start == BC_ROD_CLAMPED && d->clamp == BC_ROD_CLAMP_ELEMENT ? 0.0 : 0.5 * h)
                : h;
        rod_natural_u(r, j, u);
        for (int i = 0; i < 3; i++)
            p[i] = l * u[i];
        rod_expm(p, E);
        rod_mul(Rprev, E, r->R + 9 * j);
        memcpy(Rprev, r->R + 9 * j, sizeof Rprev);
        double v[3];
        rod_natural_chord(r, j, v);
        v[2] += h;
        const double *Rj = r->R + 9 * j;
        for (int i = 0; i < 3; i++)
            r->x[3 * (j + 1) + i] =
                r->x[3 * j + i] + Rj[3 * i] * v[0] + Rj[3 * i + 1] * v[1] + Rj[3 * i + 2] * v[2];
    }
    for (int i = 0; i < 3; i++)
        r->xe0[i] = r->x[3 * r->n + i];
    /* the end frame of the natural shape, half a segment past the last midpoint */
    double u[3], p[3], E[9];
    rod_natural_u(r, r->n, u);
    for (int i = 0; i < 3; i++)
        p[i] = 0.5 * h * u[i];
    rod_expm(p, E);
    rod_mul(Rprev, E, r->Re0);
}

/* Whether anything loads the rod beyond its natural shape (then the loads are switched on
 * by the first solve). */
static int has_loads(const bc_rod *r)
{
    const bc_rod_def *d = &r->def;
    return d->weight_per_length != 0 || bc_norm3(d->end_force) > 0 ||
           bc_norm3(d->end_moment) > 0 || r->fix_end[0] || r->fix_end[1] || r->fix_end[2] ||
           d->end == BC_ROD_CLAMPED || r->fext;
}

int bc_rod_set_natural(bc_rod *r, double kappa_n)
{
    if (!r)
        return bc_error(BC_ERR_INVALID, "rod: the rod is NULL");
    int s = bc_check_finite("kappa_n", kappa_n, "1/m");
    if (s)
        return s;
    if (r->def.param != BC_ROD_PARAM_CURVATURE)
        return bc_error(BC_ERR_INVALID, "rod: set natural: the rod's parameter is not kappa_n");
    if (r->dyn_active)
        return bc_error(BC_ERR_INVALID, "rod: set natural: the rod is in motion");
    r->kappa_n = kappa_n;
    natural_shape(r);
    r->load = 0.0;
    r->loaded = !has_loads(r);
    if (r->loaded)
        r->load = 1.0;
    r->ds_last = 0;
    rod_apply_held(r);
    return BC_OK;
}

/* ---------------------------------------------------------------- validation */

static int check_vec(const char *name, const double v[3], const char *unit)
{
    char buf[64];
    for (int i = 0; i < 3; i++) {
        snprintf(buf, sizeof buf, "%s[%d]", name, i);
        int s = bc_check_finite(buf, v[i], unit);
        if (s)
            return s;
    }
    return BC_OK;
}

static int check_int(const char *name, int v, int lo, int hi)
{
    if (v < lo || v > hi)
        return bc_error(BC_ERR_INVALID, "%s = %d: must be in [%d, %d]", name, v, lo, hi);
    return BC_OK;
}

static int check_optional_positive(const char *name, double v, const char *unit, double hi)
{
    if (isnan(v))
        return BC_OK;
    return bc_check_range(name, v, unit, 0, true, hi, false);
}

/* Each component within [-bound, bound]. */
static int check_vec_within(const char *name, const double v[3], const char *unit, double bound)
{
    char buf[64];
    for (int i = 0; i < 3; i++) {
        snprintf(buf, sizeof buf, "%s[%d]", name, i);
        int s = bc_check_range(buf, v[i], unit, -bound, false, bound, false);
        if (s)
            return s;
    }
    return BC_OK;
}

static int validate(const bc_rod_def *d)
{
    int s;
    /* Ranges far around the actuators (centimetres to metres long, bending stiffness
     * 1e-6 to 1e-2 N m^2) and the rod's own tests (unit lengths and stiffnesses), narrow
     * enough that energies and Newton residuals stay finite. */
    if ((s = bc_check_range("length", d->length, "m", 1e-6, false, 1e3, false)) ||
        (s = check_int("segments", d->segments, 2, 10000000)) ||
        (s = bc_check_range("bending_stiffness", d->bending_stiffness, "N m^2", 1e-15, false, 1e6,
                            false)) ||
        (s = check_optional_positive("bending_stiffness_2", d->bending_stiffness_2, "N m^2",
                                     1e6)) ||
        (s = check_optional_positive("twist_stiffness", d->twist_stiffness, "N m^2", 1e6)) ||
        (s = check_optional_positive("stretch_stiffness", d->stretch_stiffness, "N", 1e12)) ||
        (s = check_optional_positive("shear_stiffness", d->shear_stiffness, "N", 1e12)) ||
        (s = bc_check_range("weight_per_length", d->weight_per_length, "N/m", -1e6, false, 1e6,
                            false)) ||
        (s = check_vec("gravity", d->gravity, "")) ||
        (s = bc_check_range("kappa_n", d->kappa_n, "1/m", -1e7, false, 1e7, false)) ||
        (s = bc_check_range("bend_angle", d->bend_angle, "rad", -1e4, false, 1e4, false)) ||
        (s = check_vec_within("intrinsic_curvature", d->intrinsic_curvature, "1/m", 1e7)) ||
        (s = check_vec_within("origin", d->origin, "m", 1e3)) ||
        (s = check_int("start", d->start, BC_ROD_FREE, BC_ROD_CLAMPED)) ||
        (s = check_int("clamp", d->clamp, BC_ROD_CLAMP_HALF_CELL, BC_ROD_CLAMP_ELEMENT)) ||
        (s = check_int("end", d->end, BC_ROD_FREE, BC_ROD_CLAMPED)) ||
        (s = check_vec_within("end_position", d->end_position, "m", 1e3)) ||
        (s = check_vec_within("end_force", d->end_force, "N", 1e9)) ||
        (s = check_vec_within("end_moment", d->end_moment, "N m", 1e9)) ||
        (s = check_int("planar", d->planar, 0, 1)) ||
        (s = check_int("plane_contact", d->plane_contact, 0, 1)) ||
        (s = check_int("self_contact", d->self_contact, 0, 1)) ||
        (s = bc_check_range("tube_radius", d->tube_radius, "m", 0, false, 1, false)) ||
        (s = check_optional_positive("plane_stiffness", d->plane_stiffness, "N/m", 1e15)) ||
        (s = check_optional_positive("contact_stiffness", d->contact_stiffness, "N/m", 1e15)) ||
        (s = check_int("param", d->param, BC_ROD_PARAM_CURVATURE, BC_ROD_PARAM_END_POSITION)) ||
        (s = bc_check_range("tolerance", d->tolerance, "", 0, true, 1e-2, false)) ||
        (s = check_int("max_iterations", d->max_iterations, 1, 10000)) ||
        (s = bc_check_range("step_min", d->step_min, "", 0, true, 1, false)) ||
        (s = bc_check_range("step_max", d->step_max, "", d->step_min, false, 10, false)) ||
        (s = bc_check_range("step_initial", d->step_initial, "", d->step_min, false, d->step_max,
                            false)) ||
        (s = check_int("max_steps", d->max_steps, 1, 100000000)) ||
        (s = check_int("stop_at_instability", d->stop_at_instability, 0, 1)))
        return s;
    for (int i = 0; i < 3; i++)
        if ((s = check_int("end_fix", d->end_fix[i], 0, 1)))
            return s;
    if (d->weight_per_length != 0 && !(bc_norm3(d->gravity) > 0))
        return bc_error(BC_ERR_INVALID, "gravity = (0, 0, 0): must be a unit direction when "
                                        "weight_per_length is not 0");
    if (d->self_contact && !(d->tube_radius > 0))
        return bc_error(BC_ERR_INVALID, "tube_radius = %g m: must be > 0 with self_contact",
                        d->tube_radius);
    if (d->self_contact && d->tube_radius * BC_PI >= 0.5 * d->length)
        return bc_error(BC_ERR_INVALID,
                        "tube_radius = %g m: must be < length / (2 pi) = %g m for self-contact",
                        d->tube_radius, d->length / (2 * BC_PI));
    int end_held = d->end != BC_ROD_FREE || d->end_fix[0] || d->end_fix[1] || d->end_fix[2];
    if (d->start == BC_ROD_FREE && !end_held)
        return bc_error(BC_ERR_INVALID, "start = free and end = free: the rod has no support");
    if (d->start == BC_ROD_FREE && d->end != BC_ROD_CLAMPED)
        return bc_error(BC_ERR_INVALID,
                        "start = free: needs end = clamped (a free start with a pinned end "
                        "leaves the rod free to turn)");
    if (d->plane_contact && (s = check_vec("plane_point", d->plane_point, "m")))
        return s;
    if (d->plane_contact && !(bc_norm3(d->plane_normal) > 0))
        return bc_error(BC_ERR_INVALID, "plane_normal = (0, 0, 0): must be nonzero");
    if ((s = check_int("obstacles", d->obstacles, 0, BC_ROD_MAX_OBSTACLES)) ||
        (s = bc_check_range("plane_friction", d->plane_friction, "", 0, false, 10, false)) ||
        (s = check_optional_positive("friction_slip", d->friction_slip, "m", 1e3)))
        return s;
    for (int k = 0; k < d->obstacles; k++) {
        const bc_rod_obstacle *o = &d->obstacle[k];
        char name[64];
        snprintf(name, sizeof name, "obstacle[%d].kind", k);
        if ((s = check_int(name, o->kind, BC_ROD_SPHERE, BC_ROD_CYLINDER_INSIDE)))
            return s;
        snprintf(name, sizeof name, "obstacle[%d].center", k);
        if ((s = check_vec(name, o->center, "m")))
            return s;
        snprintf(name, sizeof name, "obstacle[%d].radius", k);
        if ((s = bc_check_range(name, o->radius, "m", 0, true, 1e6, false)))
            return s;
        snprintf(name, sizeof name, "obstacle[%d].stiffness", k);
        if ((s = check_optional_positive(name, o->stiffness, "N/m", 1e15)))
            return s;
        snprintf(name, sizeof name, "obstacle[%d].friction", k);
        if ((s = bc_check_range(name, o->friction, "", 0, false, 10, false)))
            return s;
        if (o->kind != BC_ROD_SPHERE) {
            snprintf(name, sizeof name, "obstacle[%d].axis", k);
            if ((s = check_vec(name, o->axis, "")))
                return s;
            if (!(bc_norm3(o->axis) > 0))
                return bc_error(BC_ERR_INVALID, "obstacle[%d].axis = (0, 0, 0): a cylinder "
                                                "needs its axis' direction",
                                k);
        }
        if (o->kind == BC_ROD_CYLINDER_INSIDE && !(o->radius > d->tube_radius))
            return bc_error(BC_ERR_INVALID,
                            "obstacle[%d].radius = %g m: inside a cylinder the tube (radius "
                            "%g m) needs a cylinder wider than itself",
                            k, o->radius, d->tube_radius);
    }
    if (d->param != BC_ROD_PARAM_CURVATURE && !(bc_norm3(d->param_direction) > 0))
        return bc_error(BC_ERR_INVALID, "param_direction = (0, 0, 0): must be nonzero");
    if (d->param == BC_ROD_PARAM_END_POSITION && !end_held)
        return bc_error(BC_ERR_INVALID, "param = end position: the end must be pinned, "
                                        "clamped or held (end_fix)");
    if (d->planar) {
        const double *t = d->tangent, *nn = d->normal;
        if (fabs(t[2]) > 1e-12 * bc_norm3(t) || fabs(nn[2]) > 1e-12 * (bc_norm3(nn) + 1e-300))
            return bc_error(BC_ERR_INVALID,
                            "tangent, normal: must lie in the x-y plane in planar mode");
        double ib = fabs(sin(d->bend_angle));
        const double *ic = d->intrinsic_curvature;
        if (ib > 1e-12 && d->kappa_n != 0)
            return bc_error(BC_ERR_INVALID,
                            "bend_angle = %g rad: must be 0 or pi in planar mode (the bend "
                            "in the plane)",
                            d->bend_angle);
        if (ic[0] != 0 || ic[2] != 0)
            return bc_error(BC_ERR_INVALID,
                            "intrinsic_curvature = (%g, %g, %g) 1/m: only the in-plane "
                            "component [1] may be nonzero in planar mode",
                            ic[0], ic[1], ic[2]);
        if (fabs(d->gravity[2]) > 0 && d->weight_per_length != 0)
            return bc_error(BC_ERR_INVALID, "gravity[2] = %g: must be 0 in planar mode",
                            d->gravity[2]);
        if (d->end_force[2] != 0 || d->end_moment[0] != 0 || d->end_moment[1] != 0)
            return bc_error(BC_ERR_INVALID,
                            "end_force, end_moment: must act in the x-y plane in planar mode");
    }
    if (d->node_force)
        for (int q = 0; q < 3 * (d->segments + 1); q++) {
            char name[48];
            snprintf(name, sizeof name, "node_force[%d]", q);
            double v = d->node_force[q];
            if ((s = bc_check_range(name, v, "N", -1e9, false, 1e9, false)))
                return s;
            if (d->planar && q % 3 == 2 && v != 0)
                return bc_error(BC_ERR_INVALID,
                                "node_force[%d] = %g N (z of node %d): must be 0 in planar mode", q,
                                v, q / 3);
        }
    return BC_OK;
}

/* ---------------------------------------------------------------- create */

void bc_rod_destroy(bc_rod *r)
{
    if (!r)
        return;
    rod_sparse_free(r);
    rod_dynamics_free(r);
    if (r->A)
        cholmod_free_sparse(&r->A, &r->cm);
    if (r->rhs)
        cholmod_free_dense(&r->rhs, &r->cm);
    if (r->sol)
        cholmod_free_dense(&r->sol, &r->cm);
    if (r->corr)
        cholmod_free_dense(&r->corr, &r->cm);
    cholmod_finish(&r->cm);
    bc_free(r->iprof);
    bc_free(r->fric_x0);
    bc_free(r->fric_lambda);
    bc_free(r->fric_P);
    bc_free(r->band);
    bc_free(r->band_dinv);
    bc_free(r->kprof);
    bc_free(r->wprof);
    bc_free(r->rad);
    bc_free(r->nf);
    bc_free(r->fext);
    bc_free(r->fcb);
    double *arrays[] = {r->prof,     r->x,  r->R,   r->wt,  r->g,    r->gp,       r->gm,
                        r->dq,       r->a,  r->b,   r->acc, r->tan,  r->tan_prev, r->tan_b,
                        r->tan_fold, r->xs, r->Rs,  r->xb,  r->Rb,   r->xl,       r->Rl,
                        r->k0,       r->e0, r->dk0, r->de0, r->gpar, r->hrate};
    for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; i++)
        bc_free(arrays[i]);
    bc_free(r->eq);
    bc_free(r->smap);
    bc_free(r->bmap);
    bc_free(r->pairs);
    bc_free(r->pattern_list);
    bc_free(r->pair_near);
    bc_free(r->blocks);
    bc_free(r->cells);
    bc_free(r->cells_swept);
    bc_free(r->xsearch);
    bc_free(r);
}

/* Which raw DOFs are held, and the equations of the others. */
static void number_equations(bc_rod *r)
{
    const bc_rod_def *d = &r->def;
    int n = r->n;
    for (int i = 0; i < r->ndof; i++)
        r->eq[i] = 0;
    if (d->planar) {
        for (int j = 0; j <= n; j++)
            r->eq[6 * j + 2] = BC_ROD_HELD;
        for (int j = 0; j < n; j++)
            r->eq[6 * j + 3] = r->eq[6 * j + 5] = BC_ROD_HELD;
    }
    if (d->start != BC_ROD_FREE)
        for (int i = 0; i < 3; i++)
            r->eq[i] = BC_ROD_HELD;
    if (d->start == BC_ROD_PINNED)
        r->eq[3] = r->eq[5] = BC_ROD_HELD; /* a hinge about d2 */
    if (d->start == BC_ROD_CLAMPED && d->clamp == BC_ROD_CLAMP_ELEMENT)
        for (int i = 3; i < 9; i++)
            r->eq[i] = BC_ROD_HELD;
    for (int i = 0; i < 3; i++)
        if (r->fix_end[i])
            r->eq[6 * n + i] = BC_ROD_HELD;
    int k = 0;
    for (int i = 0; i < r->ndof; i++)
        if (r->eq[i] != BC_ROD_HELD)
            r->eq[i] = k++;
    r->neq = k;
}

int bc_rod_create(const bc_rod_def *def, bc_rod **out)
{
    if (!out)
        return bc_error(BC_ERR_INVALID, "rod: the output pointer is NULL");
    *out = NULL;
    if (!def)
        return bc_error(BC_ERR_INVALID, "rod: the definition is NULL");
    int s = validate(def);
    if (s)
        return s;
    bc_rod *r = bc_calloc(1, sizeof *r);
    if (!r)
        return bc_error(BC_ERR_NOMEM, "rod: out of memory");
    r->def = *def;
    r->cached_kappa = NAN; /* no natural strains cached yet */
    r->def.curvature_profile = NULL;
    r->def.intrinsic_profile = NULL;
    r->def.stiffness_profile = NULL;
    r->def.weight_profile = NULL;
    r->def.radius_profile = NULL;
    r->def.node_force = NULL;
    int n = r->n = def->segments;
    double Lr = def->length;
    r->h = Lr / n;
    r->B1 = def->bending_stiffness;
    r->B2 = isnan(def->bending_stiffness_2) ? r->B1 : def->bending_stiffness_2;
    r->C = isnan(def->twist_stiffness) ? 2.0 * r->B1 / 3.0 : def->twist_stiffness;
    r->fscale = r->B1 / (Lr * Lr) + fabs(def->weight_per_length) * Lr + bc_norm3(def->end_force);
    if (def->node_force) /* the node forces count as end forces do (validated above) */
        for (int j = 0; j <= n; j++)
            r->fscale += bc_norm3(def->node_force + 3 * j);
    r->EA = isnan(def->stretch_stiffness) ? 1e7 * r->B1 / (Lr * Lr) : def->stretch_stiffness;
    r->GA = isnan(def->shear_stiffness) ? r->EA / 3.0 : def->shear_stiffness;
    r->kplane = isnan(def->plane_stiffness) ? 1e6 * r->B1 / (Lr * Lr * Lr) : def->plane_stiffness;
    /* the smallest radius of a varying tube sets the penalty's defaults */
    double fmin_r = 1.0;
    if (def->radius_profile) {
        fmin_r = INFINITY;
        for (int j = 0; j <= n; j++)
            if (def->radius_profile[j] > 0)
                fmin_r = fmin(fmin_r, def->radius_profile[j]);
        if (!isfinite(fmin_r))
            fmin_r = 1.0;
    }
    {
        double a = def->tube_radius > 0 ? fmin_r * def->tube_radius : Lr / 100.0;
        /* a contact force of the order of the load scale overlaps the tubes by 1% of a */
        r->kcontact =
            isnan(def->contact_stiffness) ? 100.0 * r->fscale / a : def->contact_stiffness;
    }
    r->plane_d0 = 1e-10 * Lr; /* the softplus width: far below the overlaps, F / k ~ 1e-6 L */
    r->contact_d0 = 1e-2 * (def->tube_radius > 0 ? fmin_r * def->tube_radius : Lr / 100.0);
    /* Positions are stored absolutely, so a segment's strain carries a round-off of
     * eps_mach |x| / h, and its force EA times that: the floor of the scaled residual. */
    {
        double xm = Lr + bc_norm3(def->origin) + bc_norm3(def->end_position);
        r->tol_floor = 32.0 * 2.2e-16 * xm / r->h * fmax(r->EA, r->GA) / r->fscale;
    }
    r->ndof = 6 * n + 3;
    size_t nd = (size_t)r->ndof;
    int ok = 1;
#define ALLOC(p, cnt)                                                                              \
    do {                                                                                           \
        (p) = bc_calloc((cnt), sizeof *(p));                                                       \
        ok = ok && (p);                                                                            \
    } while (0)
    ALLOC(r->x, 3 * (size_t)(n + 1));
    ALLOC(r->R, 9 * (size_t)n);
    ALLOC(r->xs, 3 * (size_t)(n + 1));
    ALLOC(r->Rs, 9 * (size_t)n);
    ALLOC(r->xb, 3 * (size_t)(n + 1));
    ALLOC(r->Rb, 9 * (size_t)n);
    ALLOC(r->xl, 3 * (size_t)(n + 1));
    ALLOC(r->Rl, 9 * (size_t)n);
    ALLOC(r->eq, nd);
    ALLOC(r->smap, 81 * (size_t)n);
    ALLOC(r->bmap, 36 * (size_t)(n + 1));
    ALLOC(r->wt, nd);
    ALLOC(r->g, nd);
    ALLOC(r->gp, nd);
    ALLOC(r->gm, nd);
    ALLOC(r->dq, nd);
    ALLOC(r->a, nd);
    ALLOC(r->b, nd);
    ALLOC(r->acc, nd);
    ALLOC(r->tan, nd);
    ALLOC(r->tan_prev, nd);
    ALLOC(r->tan_b, nd);
    ALLOC(r->tan_fold, nd);
    ALLOC(r->k0, 3 * (size_t)(n + 1));
    ALLOC(r->e0, 3 * (size_t)n);
    ALLOC(r->dk0, 3 * (size_t)(n + 1));
    ALLOC(r->de0, 3 * (size_t)n);
    ALLOC(r->gpar, nd);
    ALLOC(r->hrate, nd);
    if (def->curvature_profile)
        ALLOC(r->prof, (size_t)n + 1);
    if (def->intrinsic_profile)
        ALLOC(r->iprof, 3 * ((size_t)n + 1));
    if (def->stiffness_profile)
        ALLOC(r->kprof, (size_t)n + 1);
    if (def->weight_profile)
        ALLOC(r->wprof, (size_t)n + 1);
    if (def->radius_profile)
        ALLOC(r->rad, (size_t)n + 1);
    if (def->node_force)
        ALLOC(r->nf, 3 * ((size_t)n + 1));
    if (def->node_force || def->load)
        ALLOC(r->fext, 3 * ((size_t)n + 1));
    if (def->load)
        ALLOC(r->fcb, 3 * ((size_t)n + 1));
    if (def->self_contact) {
        /* Candidate pairs: 16 a node, or as many as a tight coil packs within reach
         * (3a + h) of a node: about (4/3) (3a)^3 / (a^2 h) = 36 a / h nodes, half of them
         * counted per pair; all pairs at most. A short, thick rod coils tighter than 16 a
         * node allow without being collapsed. */
        double amax = def->tube_radius;
        for (int j = 0; def->radius_profile && j <= n; j++)
            amax = fmax(amax, def->tube_radius * def->radius_profile[j]);
        double per = fmax(16.0, ceil(20.0 * amax / (def->length / n) + 8.0));
        double cap = fmin((double)(n + 1) * per, 0.5 * (double)(n + 1) * (double)(n + 2) + 16);
        r->cap_pairs = (int)fmax(16.0 * (n + 1), fmin(cap, 4e6)); /* 4e6: ~200 MB at most */
        ALLOC(r->pairs, (size_t)r->cap_pairs);
        ALLOC(r->pattern_list, (size_t)r->cap_pairs);
        ALLOC(r->pair_near, (size_t)r->cap_pairs);
        ALLOC(r->blocks, 4 * (size_t)r->cap_pairs);
        ALLOC(r->cells, (size_t)n + 1);
        ALLOC(r->cells_swept, (size_t)n + 1);
        ALLOC(r->xsearch, 3 * ((size_t)n + 1));
    }
#undef ALLOC
    if (!ok) {
        bc_rod_destroy(r);
        return bc_error(BC_ERR_NOMEM, "rod: out of memory for %d segments", n);
    }
    if (r->cells) /* the searches keep the order of the last one: start from the rod's */
        for (int q = 0; q <= n; q++)
            r->cells[q].node = r->cells_swept[q].node = q;
    if (def->curvature_profile)
        for (int j = 0; j <= n; j++) {
            char name[48];
            snprintf(name, sizeof name, "curvature_profile[%d]", j);
            if ((s = bc_check_finite(name, def->curvature_profile[j], ""))) {
                bc_rod_destroy(r);
                return s;
            }
            r->prof[j] = def->curvature_profile[j];
        }
    struct {
        const char *name;
        const double *src;
        double *dst;
        int count, positive;
    } prf[4] = {{"intrinsic_profile", def->intrinsic_profile, r->iprof, 3 * (n + 1), 0},
                {"stiffness_profile", def->stiffness_profile, r->kprof, n + 1, 1},
                {"weight_profile", def->weight_profile, r->wprof, n + 1, 0},
                {"radius_profile", def->radius_profile, r->rad, n + 1, 1}};
    for (int q = 0; q < 4; q++) {
        if (!prf[q].src)
            continue;
        for (int j = 0; j < prf[q].count; j++) {
            char name[48];
            snprintf(name, sizeof name, "%s[%d]", prf[q].name, j);
            if ((s = prf[q].positive ? bc_check_positive(name, prf[q].src[j], "")
                                     : bc_check_finite(name, prf[q].src[j], q == 0 ? "1/m" : ""))) {
                bc_rod_destroy(r);
                return s;
            }
            prf[q].dst[j] = prf[q].src[j];
        }
    }
    if (r->nf) {
        memcpy(r->nf, def->node_force, sizeof(double) * 3 * ((size_t)n + 1));
        memcpy(r->fext, r->nf, sizeof(double) * 3 * ((size_t)n + 1));
    }
    r->load_due = 1;
    r->a_min = r->a_max = def->tube_radius;
    if (r->rad) {
        r->a_min = INFINITY;
        r->a_max = 0;
        for (int j = 0; j <= n; j++) {
            r->rad[j] *= def->tube_radius;
            r->a_min = fmin(r->a_min, r->rad[j]);
            r->a_max = fmax(r->a_max, r->rad[j]);
        }
        if (def->self_contact && r->a_max * BC_PI >= 0.5 * def->length) {
            bc_rod_destroy(r);
            return bc_error(BC_ERR_INVALID,
                            "radius_profile: the largest radius, %g m, must be < length / (2 "
                            "pi) = %g m for self-contact",
                            r->a_max, def->length / (2 * BC_PI));
        }
    }
    if (r->iprof && def->planar)
        for (int j = 0; j <= n; j++)
            if (r->iprof[3 * j] != 0 || r->iprof[3 * j + 2] != 0) {
                bc_rod_destroy(r);
                return bc_error(BC_ERR_INVALID,
                                "intrinsic_profile[%d] = (%g, %g, %g) 1/m: only the in-plane "
                                "component [1] may be nonzero in planar mode",
                                j, r->iprof[3 * j], r->iprof[3 * j + 1], r->iprof[3 * j + 2]);
            }
    if ((s = make_frame("tangent", def->tangent, "normal", def->normal, r->Rc)) ||
        (def->end == BC_ROD_CLAMPED &&
         (s = make_frame("end_tangent", def->end_tangent, "end_normal", def->end_normal, r->Re)))) {
        bc_rod_destroy(r);
        return s;
    }
    double gl = bc_norm3(def->gravity);
    if (gl > 0)
        for (int i = 0; i < 3; i++)
            r->def.gravity[i] = def->gravity[i] / gl;
    if (def->plane_contact) {
        double pl = bc_norm3(def->plane_normal);
        for (int i = 0; i < 3; i++)
            r->def.plane_normal[i] = def->plane_normal[i] / pl;
    }
    r->fric_eps = isnan(def->friction_slip) ? 1e-6 * Lr : def->friction_slip;
    bool friction = def->plane_contact && def->plane_friction > 0;
    for (int k = 0; k < def->obstacles; k++)
        friction = friction || def->obstacle[k].friction > 0;
    if (friction) {
        size_t ns = (size_t)(1 + def->obstacles) * (size_t)(n + 1);
        r->fric_x0 = bc_calloc(3 * (size_t)(n + 1), sizeof(double));
        r->fric_lambda = bc_calloc(ns, sizeof(double)); /* none until anchored */
        r->fric_P = bc_calloc(9 * ns, sizeof(double));
        if (!r->fric_x0 || !r->fric_lambda || !r->fric_P) {
            bc_rod_destroy(r);
            return bc_error(BC_ERR_NOMEM, "rod: out of memory for the friction");
        }
    }
    for (int k = 0; k < def->obstacles; k++) {
        bc_rod_obstacle *o = &r->def.obstacle[k];
        double al = bc_norm3(o->axis);
        for (int i = 0; i < 3; i++)
            o->axis[i] = o->kind == BC_ROD_SPHERE || !(al > 0) ? 0.0 : o->axis[i] / al;
    }
    double dl = bc_norm3(def->param_direction);
    for (int i = 0; i < 3; i++)
        r->pdir[i] = dl > 0 ? def->param_direction[i] / dl : 0.0;
    r->param = def->param;
    r->kappa_n = def->kappa_n;
    for (int i = 0; i < 3; i++) {
        r->fix_end[i] = def->end != BC_ROD_FREE || def->end_fix[i];
        r->hold[i] = def->end_position[i];
    }
    for (int j = 0; j <= n; j++)
        for (int i = 0; i < 3; i++)
            r->wt[6 * j + i] = 1.0 / (Lr * Lr);
    for (int j = 0; j < n; j++)
        for (int i = 3; i < 6; i++)
            r->wt[6 * j + i] = 1.0;
    natural_shape(r);
    r->load = 0.0;
    r->loaded = !has_loads(r);
    if (r->loaded)
        r->load = 1.0;
    number_equations(r);
    r->gpar_mode = -1;
    r->gpar_param = -1;
    r->self_contact_on = def->self_contact;
    r->chords = def->start != BC_ROD_FREE && !r->fix_end[0] && !r->fix_end[1] && !r->fix_end[2];

    cholmod_start(&r->cm);
    r->cm.supernodal = CHOLMOD_SIMPLICIAL; /* (CHOLMOD holds A and the solves' vectors) */
    r->cm.final_ll = 0;
    r->cm.nmethods = 1;
    r->cm.method[0].ordering = CHOLMOD_NATURAL;
    r->cm.postorder = 0;
    r->cm.print = 0;
    r->cm.error_handler = NULL;
    rod_apply_held(r);
    if ((s = rod_build_pattern(r))) {
        bc_rod_destroy(r);
        return s;
    }
    *out = r;
    return BC_OK;
}

/* ---------------------------------------------------------------- queries */

int bc_rod_centerline(const bc_rod *r, double *xyz, int capacity)
{
    if (!r || !xyz)
        return bc_error(BC_ERR_INVALID, "rod centerline: NULL argument");
    if (capacity < r->n + 1)
        return bc_error(BC_ERR_INVALID, "capacity = %d: must be >= %d (the nodes)", capacity,
                        r->n + 1);
    memcpy(xyz, r->x, sizeof(double) * 3 * (size_t)(r->n + 1));
    return BC_OK;
}

int bc_rod_frames(const bc_rod *r, double *r9, int capacity)
{
    if (!r || !r9)
        return bc_error(BC_ERR_INVALID, "rod frames: NULL argument");
    if (capacity < r->n)
        return bc_error(BC_ERR_INVALID, "capacity = %d: must be >= %d (the segments)", capacity,
                        r->n);
    memcpy(r9, r->R, sizeof(double) * 9 * (size_t)r->n);
    return BC_OK;
}

int bc_rod_set_state(bc_rod *r, const double *xyz, const double *r9)
{
    if (r)
        r->fresh = 0;
    if (!r || !xyz || !r9)
        return bc_error(BC_ERR_INVALID, "rod set_state: NULL argument");
    for (int i = 0; i < 3 * (r->n + 1); i++)
        if (!isfinite(xyz[i]))
            return bc_error(BC_ERR_INVALID, "xyz[%d] = %g m: must be finite", i, xyz[i]);
    for (int j = 0; j < r->n; j++) {
        const double *M = r9 + 9 * j;
        double P[9];
        rod_mulT(M, M, P);
        double e = 0;
        for (int i = 0; i < 9; i++)
            e = fmax(e, fabs(P[i] - (i % 4 == 0 ? 1.0 : 0.0)));
        if (!(e < 1e-9))
            return bc_error(BC_ERR_INVALID,
                            "frame %d: must be a rotation (|R^T R - I| = %g > 1e-9)", j, e);
    }
    memcpy(r->x, xyz, sizeof(double) * 3 * (size_t)(r->n + 1));
    memcpy(r->R, r9, sizeof(double) * 9 * (size_t)r->n);
    r->loaded = 1;
    r->load = 1.0;
    rod_apply_held(r);
    return BC_OK;
}

int bc_rod_get_info(const bc_rod *r, bc_rod_info *info)
{
    if (!r || !info)
        return bc_error(BC_ERR_INVALID, "rod info: NULL argument");
    size_t n = (size_t)r->n, nd = (size_t)r->ndof;
    info->nodes = r->n + 1;
    info->unknowns = r->neq;
    info->bytes =
        sizeof *r + sizeof(double) * (3 * (n + 1) * 3 + 9 * n * 3 + nd * 12) +
        sizeof(int) * (nd + 81 * n + 36 * (n + 1)) + (r->prof ? sizeof(double) * (n + 1) : 0) +
        ((r->nf != NULL) + (r->fext != NULL) + (r->fcb != NULL)) * sizeof(double) * 3 * (n + 1) +
        (size_t)r->cap_pairs * 6 * sizeof(rod_pair) +
        (r->cells ? (n + 1) * (2 * sizeof(rod_cell) + 3 * sizeof(double)) : 0);
    size_t fb = 0;
    if (r->A)
        fb += (size_t)r->A->nzmax * (sizeof(double) + sizeof(int)) +
              ((size_t)r->neq + 1) * sizeof(int);
    fb += rod_sparse_bytes(r);
    fb += (r->band_cap + (r->band_cap ? (size_t)r->neq : 0)) * sizeof(double);
    fb += (size_t)r->neq * 4 * sizeof(double);
    info->factor_bytes = fb;
    return BC_OK;
}

int bc_rod_set_param(bc_rod *r, int param, const double direction[3])
{
    if (r)
        r->fresh = 0;
    if (!r)
        return bc_error(BC_ERR_INVALID, "rod set_param: NULL rod");
    if (param < BC_ROD_PARAM_CURVATURE || param > BC_ROD_PARAM_END_POSITION)
        return bc_error(BC_ERR_INVALID, "param = %d: must be in [0, 2]", param);
    if (param != BC_ROD_PARAM_CURVATURE) {
        if (!direction)
            return bc_error(BC_ERR_INVALID, "param_direction: NULL");
        int s = check_vec("param_direction", direction, "");
        if (s)
            return s;
        double l = bc_norm3(direction);
        if (!(l > 0))
            return bc_error(BC_ERR_INVALID, "param_direction = (0, 0, 0): must be nonzero");
        if (param == BC_ROD_PARAM_END_POSITION &&
            !(r->fix_end[0] || r->fix_end[1] || r->fix_end[2]))
            return bc_error(BC_ERR_INVALID, "param = end position: the end must be held "
                                            "(bc_rod_set_end_fix)");
        /* fold the running value into the base */
        for (int i = 0; i < 3; i++) {
            r->hold[i] += r->disp * r->pdir[i];
            r->def.end_force[i] += r->force_add * r->pdir[i];
        }
        r->disp = r->force_add = 0.0;
        for (int i = 0; i < 3; i++)
            r->pdir[i] = direction[i] / l;
    }
    r->param = param;
    return BC_OK;
}

int rod_release_start(bc_rod *r)
{
    r->fresh = 0;
    r->def.start = BC_ROD_FREE;
    number_equations(r);
    r->chords = 1;
    return rod_build_pattern(r);
}

int bc_rod_set_end_fix(bc_rod *r, const int fix[3])
{
    if (r)
        r->fresh = 0;
    if (!r || !fix)
        return bc_error(BC_ERR_INVALID, "rod set_end_fix: NULL argument");
    if (r->def.end != BC_ROD_FREE)
        return bc_error(BC_ERR_INVALID, "end = %s: set_end_fix needs a free end",
                        r->def.end == BC_ROD_PINNED ? "pinned" : "clamped");
    for (int i = 0; i < 3; i++)
        if (fix[i] != 0 && fix[i] != 1)
            return bc_error(BC_ERR_INVALID, "fix[%d] = %d: must be 0 or 1", i, fix[i]);
    if (r->def.start == BC_ROD_FREE && !(fix[0] || fix[1] || fix[2]))
        return bc_error(BC_ERR_INVALID, "start = free: the end cannot be released");
    if (r->param == BC_ROD_PARAM_END_POSITION && !(fix[0] || fix[1] || fix[2]))
        return bc_error(BC_ERR_INVALID, "param = end position: the end cannot be released");
    for (int i = 0; i < 3; i++) {
        r->fix_end[i] = fix[i];
        r->hold[i] = r->x[3 * r->n + i] - r->disp * r->pdir[i];
        r->xe0[i] = r->x[3 * r->n + i];
    }
    number_equations(r);
    r->chords = r->def.start != BC_ROD_FREE && !fix[0] && !fix[1] && !fix[2];
    return rod_build_pattern(r);
}
