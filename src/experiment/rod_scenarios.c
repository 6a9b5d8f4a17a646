/* The rod's scenarios in the engine's terms (exp_rod.h).
 *
 * Frames (rod.h): the rod bends towards its first director d1 = def.normal, away from the
 * membrane, with the natural curvature about d2; its bending stiffness there is
 * B = 3 G I_x (I_x about the section's horizontal axis, the membrane on top), and about
 * d1 it is 3 G I_y.
 *   free   clamped at the origin along +x, d1 = +y: the bend rises towards +y; with
 *          --gravity the weight acts along -y.
 *   block  the same clamp, and a rigid frictionless plate y = R + 1e-7 L (normal -y): the
 *          centerline of the tube of radius R keeps y <= 1e-7 L, just above the straight
 *          rod's height, so the plate is the load cell at the tip's rest height; force = the
 *          plate's normal force. The offset (a thousand times the penalty's width, 1e-7 of
 *          the tip's rise at kappa_n L = 2) keeps every node off the plate at rest: with all
 *          of them at the onset of contact at once, Newton's first steps cycle between which
 *          nodes touch (a quarter of lengths failed at the start); the tip meets the plate
 *          at kappa_n = 2e-7 / L and the others stay off it.
 *   hang   clamped at the origin pointing down (-y), d1 = +x, under its weight (-y), with
 *          self-contact of the tube; contraction l / L with l = |tip - origin|, and the
 *          free-hang length depth / L, the lowest point's depth below the clamp (what the
 *          paper's Fig. 4d plots: the hanging muscle's vertical extent).
 *   pull   hang at the fixed pressure, then the end's height is held (a grip closing on
 *          it) and moved down by the elongation; force = the grip's pull, -reaction_y.
 *   lift   hang with a mass M at the end (a dead force -M g along y); lift = the tip's
 *          rise over its height at kappa_n = 0.
 * In 3D a hanging rod's planar branch loses its stability to out-of-plane modes (Miller et
 * al. 2014) without a fold, so continuation would stay on it; a small bend angle beta (the
 * membrane turned about the axis, --bend-angle) is the imperfection that puts the rod on
 * the branch it takes, coiling out of the plane.
 * Every run starts straight at kappa_n = 0 with the loads switched on there, then
 * follows the parameter by the engine's pseudo-arclength continuation, so that the
 * branch is the one reached by inflating from rest. */
#include "bubblecast/exp_rod.h"
#include "core/core.h"
#include "experiment/curve_cache.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *const k_names[] = {"free", "block", "hang", "pull", "lift"};

const char *bc_scenario_name(int scenario)
{
    return scenario >= 0 && scenario < 5 ? k_names[scenario] : "?";
}

int bc_scenario_find(const char *name)
{
    for (int k = 0; k < 5; k++)
        if (strcmp(name, k_names[k]) == 0)
            return k;
    return -1;
}

static const char *const k_modes[] = {"trace", "sweep", "hysteresis"};

const char *bc_rod_mode_name(int mode) { return mode >= 0 && mode < 3 ? k_modes[mode] : "?"; }

const char *bc_pressure_program_name(int kind)
{
    static const char *const names[] = {"ramp", "step", "sine", "table"};
    return kind >= 0 && kind <= BC_PRESSURE_TABLE ? names[kind] : "?";
}

int bc_rod_mode_find(const char *name)
{
    for (int k = 0; k < 3; k++)
        if (strcmp(name, k_modes[k]) == 0)
            return k;
    return -1;
}

/* ---- kappa_n(P) ------------------------------------------------------------------------ */

/* Every input the energy model's or the FEM's table is a function of (curve_cache.h). */
static void curve_key_of(curve_key *k, const bc_bend_input *in, unsigned model, double p_max,
                         const double *want, int n_want)
{
    static const char tag[] = "kappa_n table 1";
    const bc_elastic *e = &in->elastic;
    const bc_profile *f = &in->profile;
    size_t n = f->n > 0 && f->n <= BC_SECTION_PROFILE_MAX ? (size_t)f->n : 0;
    curve_key_add(k, tag, sizeof tag);
    curve_key_add(k, &model, sizeof model);
    curve_key_add(k, &in->control, sizeof in->control);
    curve_key_add(k, &in->kind, sizeof in->kind);
    curve_key_add(k, &in->radius, sizeof in->radius);
    curve_key_add(k, &in->shear_modulus, sizeof in->shear_modulus);
    curve_key_add(k, &in->h_f, sizeof in->h_f);
    curve_key_add(k, &e->model, sizeof e->model);
    curve_key_add(k, &e->shear_modulus, sizeof e->shear_modulus);
    curve_key_add(k, &e->jm, sizeof e->jm);
    curve_key_add(k, &e->c10, sizeof e->c10);
    curve_key_add(k, &e->c01, sizeof e->c01);
    curve_key_add(k, &e->terms, sizeof e->terms);
    curve_key_add(k, e->mu, sizeof e->mu);
    curve_key_add(k, e->alpha, sizeof e->alpha);
    curve_key_add(k, &f->radius, sizeof f->radius);
    curve_key_add(k, &f->n, sizeof f->n);
    curve_key_add(k, f->psi, sizeof(double) * n);
    curve_key_add(k, f->h, sizeof(double) * n);
    curve_key_add(k, f->dh, sizeof(double) * n);
    curve_key_add(k, &f->membrane_half_angle, sizeof f->membrane_half_angle);
    curve_key_add(k, &p_max, sizeof p_max);
    curve_key_add(k, &n_want, sizeof n_want);
    if (n_want > 0)
        curve_key_add(k, want, sizeof(double) * (size_t)n_want);
}

static int compare_doubles(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int curve_table(bc_rod_curvature *c, const bc_bend_input *in, unsigned model,
                       double p_max, const double *want, int n_want);

int bc_rod_curvature_build(bc_rod_curvature *c, const bc_bend_input *in, unsigned model, double p_max,
                        const double *want, int n_want)
{
    memset(c, 0, sizeof *c);
    c->model = model;
    c->law = in->law;
    c->radius = in->radius;
    c->shear_modulus = in->shear_modulus;
    c->h_f = in->h_f;
    c->monotone = true;
    c->limit_pressure = c->limit_volume_ratio = c->limit_kappa = NAN;
    c->control = in->control;
    if (in->control == BC_CONTROL_VOLUME && model != BC_BEND_ENERGY && model != BC_BEND_FEM)
        return bc_error(BC_ERR_INVALID, "--control volume: the %s model gives kappa(P) and no "
                                        "volume: drive the energy model or the FEM",
                        model == BC_INFLATION_TABLE ? "measured table's" : "scaling law's");
    if (model == BC_INFLATION_TABLE) {
        /* the measured curve as given, interpolated linearly (bc_rod_curvature_at) */
        if (in->table_points < 2 || !in->table_pressure || !in->table_kappa)
            return bc_error(BC_ERR_INVALID, "model table: the design's inflation has no "
                                            "measured kappa(P) table");
        c->n = in->table_points;
        c->p = bc_malloc(sizeof(double) * (size_t)c->n);
        c->k = bc_malloc(sizeof(double) * (size_t)c->n);
        if (!c->p || !c->k) {
            bc_rod_curvature_free(c);
            return bc_error(BC_ERR_NOMEM, "out of memory");
        }
        memcpy(c->p, in->table_pressure, sizeof(double) * (size_t)c->n);
        memcpy(c->k, in->table_kappa, sizeof(double) * (size_t)c->n);
        for (int i = 1; i < c->n; i++)
            if (!(c->k[i] > c->k[i - 1]))
                c->monotone = false;
        return BC_OK;
    }
    if (model == BC_BEND_SCALING) {
        for (int i = 0; i < n_want; i++) {
            double k;
            /* P = 0 is no use of the law outside its fit: kappa_n = 0 there by definition. */
            if (bc_scaling_curvature(&c->law, want[i], c->radius, c->shear_modulus, c->h_f, &k,
                                     want[i] > 0 ? &c->flags : NULL))
                return bc_error_context(BC_ERR_INVALID, "scaling law: ");
        }
        return BC_OK;
    }
    /* The model on a uniform grid to p_max, which the wanted pressures join (exact there). */
    /* The wanted values are solved exactly; the grid between serves the folds' pressures and
     * a motion's program, interpolated linearly: 61 FEM points (241 of the energy model's,
     * a hundred times cheaper), or 16 between at least 8 wanted ones (the FEM's cost is its
     * points, ~1 ms each). */
    /* once per section and range in the process (curve_cache.h) */
    curve_key key = {0};
    curve_key_of(&key, in, model, p_max, want, n_want);
    if (curve_cache_find(&key, c)) {
        c->law = in->law; /* the law's constants are no input of the table */
        curve_key_free(&key);
        return BC_OK;
    }
    int s = curve_table(c, in, model, p_max, want, n_want);
    if (s == BC_OK)
        curve_cache_store(&key, c);
    curve_key_free(&key);
    return s;
}

/* The energy model's or the FEM's table (bc_rod_curvature_build), computed. */
static int curve_table(bc_rod_curvature *c, const bc_bend_input *in, unsigned model,
                       double p_max, const double *want, int n_want)
{
    int grid = model == BC_BEND_FEM ? (n_want >= 8 ? 16 : 61) : 241, n = grid + n_want;
    bc_bend_input *lp = bc_malloc(sizeof *lp);
    bc_bend_result *res = bc_malloc(sizeof *res);
    if (!lp || !res) {
        bc_free(lp);
        bc_free(res);
        return bc_error(BC_ERR_NOMEM, "out of memory");
    }
    *lp = *in;
    lp->cast = NULL; /* borrowed: not freed here */
    lp->pressure = bc_malloc(sizeof(double) * (size_t)n);
    if (!lp->pressure) {
        bc_free(lp);
        bc_free(res);
        return bc_error(BC_ERR_NOMEM, "out of memory");
    }
    /* under volume control the grid is of volume ratios, from 1 (at rest) */
    bool vol = in->control == BC_CONTROL_VOLUME;
    double x0 = vol ? 1.0 : 0.0, *x = lp->pressure;
    /* a grid point within a quarter of the grid's spacing of a wanted one adds nothing (the
     * wanted are solved exactly, and are as near): left out, its FEM solve saved */
    double gap = 0.25 * (p_max - x0) / (grid - 1);
    int g = 0;
    for (int i = 0; i < grid; i++) {
        double xi = x0 + (p_max - x0) * i / (grid - 1);
        bool near = false;
        for (int j = 0; j < n_want && !near; j++)
            near = fabs(want[j] - xi) < gap;
        if (!near)
            x[g++] = xi;
    }
    memcpy(x + g, want, sizeof(double) * (size_t)n_want);
    n = g + n_want;
    qsort(x, (size_t)n, sizeof(double), compare_doubles);
    int m = 0;
    for (int i = 0; i < n; i++)
        if (m == 0 || x[i] > x[m - 1])
            x[m++] = x[i];
    lp->np = m;
    if (vol) {
        lp->volume_ratio = x;
        lp->pressure = NULL;
    }
    lp->length = NAN;
    int s = bc_bend_run(lp, model, NULL, res);
    int index = model == BC_BEND_ENERGY ? 1 : 2;
    bc_bend_curve *curve = &res->curve[index];
    if (s == BC_OK && curve->points > 0) {
        c->n = curve->points;
        c->p = bc_malloc(sizeof(double) * (size_t)c->n);
        c->k = bc_malloc(sizeof(double) * (size_t)c->n);
        c->v = vol ? bc_malloc(sizeof(double) * (size_t)c->n) : NULL;
        if (c->p && c->k && (!vol || c->v)) {
            memcpy(c->p, curve->pressure, sizeof(double) * (size_t)c->n);
            memcpy(c->k, curve->kappa, sizeof(double) * (size_t)c->n);
            if (vol)
                memcpy(c->v, x, sizeof(double) * (size_t)c->n);
        } else {
            s = bc_error(BC_ERR_NOMEM, "out of memory");
        }
        c->flags = curve->flags;
        c->has_limit = curve->has_limit;
        c->limit_pressure = curve->limit_pressure;
        c->limit_volume_ratio = curve->has_limit ? curve->limit_volume_ratio : NAN;
        c->limit_kappa = curve->has_limit ? curve->limit_kappa : NAN;
        c->snaps = !vol && curve->jump_found;
        for (int i = 1; i < c->n && c->k; i++)
            if (!(c->k[i] > c->k[i - 1]))
                c->monotone = false;
    } else if (s == BC_OK) {
        s = bc_error(BC_ERR_NO_CONVERGENCE, "%s model: no equilibrium computed (%s)", curve->name,
                      curve->message);
    }
    bc_bend_free(res);
    bc_free(x);
    bc_free(lp);
    bc_free(res);
    return s;
}

void bc_rod_curvature_free(bc_rod_curvature *c)
{
    bc_free(c->p);
    bc_free(c->k);
    bc_free(c->v);
    c->p = c->k = c->v = NULL;
    c->n = 0;
}

/* y at x of the table (xs increasing), linear between rows; NaN beyond. */
static double table_at(const double *xs, const double *ys, int n, double x)
{
    for (int i = 0; i < n; i++) {
        if (x == xs[i])
            return ys[i];
        if (i > 0 && x < xs[i]) {
            double t = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
            return ys[i - 1] + t * (ys[i] - ys[i - 1]);
        }
    }
    return NAN;
}

int bc_rod_curvature_at(const bc_rod_curvature *c, double p, double *kappa)
{
    if (c->model == BC_BEND_SCALING) {
        if (bc_scaling_curvature(&c->law, p, c->radius, c->shear_modulus, c->h_f, kappa, NULL))
            return bc_error_context(BC_ERR_INVALID, "scaling law: ");
        return BC_OK;
    }
    double k = table_at(c->v ? c->v : c->p, c->k, c->n, p);
    if (isnan(k))
        return BC_ERR_NO_CONVERGENCE;
    *kappa = k;
    return BC_OK;
}

double bc_rod_curvature_program_pressure(const bc_rod_curvature *c, double x)
{
    return c->v ? table_at(c->v, c->p, c->n, x) : x;
}

/* ys (the table's pressures or volumes) at kappa_n, linear between the rows that bracket it:
 * the table inverted where kappa_n rises along it (NaN otherwise, or beyond). */
static double inverse_at(const bc_rod_curvature *c, double kappa, const double *ys)
{
    if (!c->monotone)
        return NAN;
    for (int i = 1; i < c->n; i++)
        if (kappa >= c->k[i - 1] && kappa <= c->k[i]) {
            double t = (kappa - c->k[i - 1]) / (c->k[i] - c->k[i - 1]);
            return ys[i - 1] + t * (ys[i] - ys[i - 1]);
        }
    return NAN;
}

unsigned bc_rod_curvature_point_flags(const bc_rod_curvature *c, double kappa)
{
    if (!c || !isfinite(kappa))
        return 0;
    if (c->model == BC_BEND_SCALING) {
        double kr = fabs(kappa) * c->radius;
        return kr == 0 || (kr >= c->law.fit_kappa_r_min && kr <= c->law.fit_kappa_r_max)
                   ? 0u
                   : (unsigned)BC_FLAG_OUTSIDE_FIT;
    }
    /* past the limit point's curvature: held by a pump, or on the far branch a pressure
     * source snapped to (kappa grows along the branch with the volume) */
    if (!c->has_limit || !(kappa > c->limit_kappa))
        return 0;
    return c->v ? (unsigned)BC_FLAG_PAST_LIMIT : (unsigned)BC_FLAG_SNAP_THROUGH;
}

double bc_rod_curvature_volume(const bc_rod_curvature *c, double kappa)
{
    if (!c || !c->v || !isfinite(kappa))
        return NAN;
    return inverse_at(c, kappa, c->v);
}

double bc_rod_curvature_pressure(const bc_rod_curvature *c, double kappa)
{
    if (!c || !isfinite(kappa))
        return NAN;
    if (c->model == BC_BEND_SCALING) {
        double p;
        if (kappa == 0)
            return 0;
        if (kappa < 0 ||
            bc_scaling_pressure(&c->law, kappa, c->radius, c->shear_modulus, c->h_f, &p, NULL))
            return NAN;
        return p;
    }
    return inverse_at(c, kappa, c->p);
}

/* ---- the engine's definition ----------------------------------------------------------- */

static void set3(double v[3], double x, double y, double z)
{
    v[0] = x;
    v[1] = y;
    v[2] = z;
}

bc_rod_def bc_rod_setup_def(const bc_rod_setup *s)
{
    bc_rod_def d = bc_rod_def_default();
    d.length = s->length;
    d.segments = s->segments;
    d.bending_stiffness = s->bending_stiffness_out;
    d.bending_stiffness_2 = s->bending_stiffness;
    d.twist_stiffness = s->twist_stiffness;
    /* a setup zeroed by its maker (no stretch chosen) takes the engine's defaults */
    d.stretch_stiffness = s->stretch_stiffness > 0 ? s->stretch_stiffness : NAN;
    d.shear_stiffness = s->shear_stiffness > 0 ? s->shear_stiffness : NAN;
    d.kappa_n = 0;
    d.bend_angle = s->bend_angle;
    d.planar = s->planar ? 1 : 0;
    d.tube_radius = s->tube_radius;
    d.start = BC_ROD_CLAMPED;
    d.end = BC_ROD_FREE;
    d.param = BC_ROD_PARAM_CURVATURE;
    set3(d.origin, 0, 0, 0);
    /* A liquid denser than the rod makes it float: the net weight then points up. */
    double w = s->gravity_on ? s->weight_per_length : 0;
    d.weight_per_length = fabs(w);
    set3(d.gravity, 0, w < 0 ? 1 : -1, 0);
    bool hanging = s->scenario == BC_SCENARIO_HANG || s->scenario == BC_SCENARIO_PULL || s->scenario == BC_SCENARIO_LIFT;
    if (hanging) {
        set3(d.tangent, 0, -1, 0);
        set3(d.normal, 1, 0, 0);
        d.self_contact = 1;
    } else {
        set3(d.tangent, 1, 0, 0);
        set3(d.normal, 0, 1, 0);
    }
    if (s->scenario == BC_SCENARIO_BLOCK) {
        d.plane_contact = 1;
        set3(d.plane_point, 0, s->tube_radius + 1e-7 * s->length, 0); /* above: the header */
        set3(d.plane_normal, 0, -1, 0);
    }
    if (s->scenario == BC_SCENARIO_LIFT)
        set3(d.end_force, 0, -s->mass * s->gravity, 0);
    d.stiffness_profile = s->stiffness_factor;
    d.weight_profile = s->weight_factor;
    d.radius_profile = s->radius_factor;
    d.curvature_profile = s->curvature_factor;
    d.curvature_of = s->curvature_of;
    d.curvature_context = s->curvature_context;
    d.node_force = s->node_force;
    d.load = s->load;
    d.load_context = s->load_context;
    if (s->intrinsic) {
        d.intrinsic_profile = s->intrinsic;
        for (int i = 0; i < 3; i++) {
            d.origin[i] = s->origin[i];
            d.tangent[i] = s->tangent[i];
            d.normal[i] = s->normal[i];
            d.gravity[i] = w < 0 ? s->up[i] : -s->up[i];
        }
    }
    return d;
}

/* ---- the runs ---------------------------------------------------------------------------- */

static void add_stats(bc_rod_stats *sum, const bc_rod_stats *st)
{
    sum->iterations += st->iterations;
    sum->steps += st->steps;
    sum->rejected += st->rejected;
    sum->folds += st->folds;
    sum->residual = st->residual;
    sum->time_s += st->time_s;
    sum->status = st->status;
}

static bool point_finite(const bc_rod_point *p)
{
    double v[] = {p->param,     p->kappa_n,         p->tip[0],      p->tip[1], p->tip[2],
                  p->tip_angle, p->end_reaction[1], p->plane_force, p->energy, p->residual};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
        if (!isfinite(v[i]))
            return false;
    return true;
}

static const char *param_unit(int scenario)
{
    return scenario == BC_SCENARIO_PULL ? "m (elongation)" : "1/m (kappa_n)";
}

/* A failed call: what it aimed at, the last converged state (last, if known) and the
 * statistics. */
static int failure_at(bc_scenario_run *run, const bc_rod_setup *s, const bc_rod_point *last,
                      int status, double target, const char *what, const char *unit);

static int failure(bc_scenario_run *run, const bc_rod_setup *s, const bc_rod_point *last, int status,
                   double target, const char *what)
{
    return failure_at(run, s, last, status, target, what, param_unit(s->scenario));
}

/* The same, the target's unit given (a pull's inflation aims at a kappa_n). */
static int failure_at(bc_scenario_run *run, const bc_rod_setup *s, const bc_rod_point *last,
                      int status, double target, const char *what, const char *unit)
{
    char state[256] = "no converged state on the way";
    if (last && last->converged && point_finite(last))
        snprintf(state, sizeof state,
                 "the last converged state is at %g %s: kappa_n = %g 1/m, tip (%.6g, %.6g, "
                 "%.6g) mm, residual %.3g",
                 last->param, param_unit(s->scenario), last->kappa_n, last->tip[0] * 1e3,
                 last->tip[1] * 1e3, last->tip[2] * 1e3, last->residual);
    const bc_rod_stats *st = &run->stats;
    if (status == BC_CANCELLED) { /* the caller's choice, not a failure */
        snprintf(run->message, sizeof run->message,
                 "%s scenario: %s towards %g %s was stopped by the observer after %d "
                 "equilibria; %s",
                 bc_scenario_name(s->scenario), what, target, unit, run->observed, state);
        return bc_error(BC_CANCELLED, "%s", run->message);
    }
    /* a coil whose turns span few segments: the discretisation, not the rod, gives out */
    double kh = fabs(strcmp(unit, "1/m (kappa_n)") == 0 ? target
                     : last                             ? last->kappa_n
                                                        : 0) *
                s->length / s->segments;
    char coarse[256] = "";
    if (kh > 0.5 && status != BC_ERR_INVALID && status != BC_ERR_NOMEM)
        snprintf(coarse, sizeof coarse,
                 "; the coils' radius there, 1/kappa_n = %.3g mm, is %.2g of a segment (h = "
                 "L/N = %.3g mm): the rod is too coarse for its coils, N >= %.0f segments "
                 "(--nodes) give them 4 a radian",
                 1e3 * (s->length / s->segments) / kh, 1 / kh, 1e3 * s->length / s->segments,
                 ceil(4 * kh * s->segments));
    snprintf(run->message, sizeof run->message,
             "%s scenario: %s towards %g %s failed (%s: %s)%s; %s; solver: %d iterations, %d "
             "steps, %d rejected, %d folds, last residual %.3g, %.3g s",
             bc_scenario_name(s->scenario), what, target, unit, bc_status_name(status),
             bc_last_error(), coarse, state, st->iterations, st->steps, st->rejected, st->folds,
             st->residual, st->time_s);
    return bc_error(status == BC_ERR_INVALID ? BC_ERR_INVALID
                    : status == BC_CANCELLED ? BC_CANCELLED
                    : status == BC_ERR_NOMEM ? BC_ERR_NOMEM
                                             : BC_ERR_NO_CONVERGENCE,
                    "%s", run->message);
}

/* Switch the loads on at kappa_n = 0; for pull, inflate and close the grip. */
static int prepare(bc_rod *rod, const bc_rod_setup *s, bc_scenario_run *run, bool record)
{
    bc_rod_point pt;
    bc_rod_stats st;
    memset(&pt, 0, sizeof pt);
    memset(&st, 0, sizeof st);
    int status = bc_rod_solve(rod, 0, &pt, &st);
    add_stats(&run->stats, &st);
    if (status != BC_OK)
        return failure(run, s, &pt, status, 0, "switching the loads on");
    if (record)
        memcpy(run->reference_tip, pt.tip, sizeof pt.tip);
    if (s->scenario != BC_SCENARIO_PULL)
        return BC_OK;
    status = bc_rod_solve(rod, run->pull_kappa, &pt, &st);
    add_stats(&run->stats, &st);
    if (status != BC_OK)
        return failure_at(run, s, &pt, status, run->pull_kappa, "inflating the hanging rod",
                          "1/m (kappa_n)");
    if (record)
        memcpy(run->hang_tip, pt.tip, sizeof pt.tip);
    static const int fix[3] = {0, 1, 0};
    static const double down[3] = {0, -1, 0};
    if ((status = bc_rod_set_end_fix(rod, fix)) != BC_OK ||
        (status = bc_rod_set_param(rod, BC_ROD_PARAM_END_POSITION, down)) != BC_OK)
        return failure(run, s, &pt, status, 0, "closing the grip");
    return BC_OK;
}

/* The grid's pressure where the parameter is one of the values, else NaN. */
static double grid_pressure(const bc_scenario_run *run, double param)
{
    for (int j = 0; run->pressure && j < run->n; j++)
        if (fabs(param - run->value[j]) <= 1e-12 * fabs(run->value[j]) + 1e-300)
            return run->pressure[j];
    return NAN;
}

static double value_pressure(const bc_rod_setup *s, const bc_scenario_run *run, const bc_rod_curvature *c,
                             double param)
{
    if (s->scenario == BC_SCENARIO_PULL)
        return run->pull_pressure;
    if (!run->pressure)
        return NAN;
    double p = grid_pressure(run, param);
    return isnan(p) ? bc_rod_curvature_pressure(c, param) : p;
}

static int record(bc_scenario_run *run, const bc_rod_setup *s, const bc_rod_curvature *c)
{
    for (int i = 0; i < run->count; i++) {
        const bc_rod_point *p = &run->point[i];
        if (!point_finite(p))
            return failure(run, s, i > 0 ? &run->point[i - 1] : NULL, BC_ERR_NO_CONVERGENCE,
                           p->param, "the engine returned a non-finite state; tracing");
        run->point_pressure[i] = value_pressure(s, run, c, p->param);
        if (isfinite(p->force_balance) && p->force_balance > run->max_force_balance)
            run->max_force_balance = p->force_balance;
        if (isfinite(p->moment_balance) && p->moment_balance > run->max_moment_balance)
            run->max_moment_balance = p->moment_balance;
    }
    return BC_OK;
}

/* pull without --elongation: from 0 to 90% of the slack L - l of the hanging rod. */
static int default_elongation(const bc_rod_setup *s, bc_scenario_run *run)
{
    double l = fabs(run->hang_tip[1]), slack = s->length - l;
    if (!(slack > 1e-3 * s->length)) {
        snprintf(run->message, sizeof run->message,
                 "pull scenario: the rod hangs nearly straight at kappa_n = %g 1/m (l/L = %.6f): "
                 "give the elongation, --elongation D0:D1:N",
                 run->pull_kappa, l / s->length);
        return bc_error(BC_ERR_INVALID, "%s", run->message);
    }
    run->n = 21;
    run->value = bc_malloc(sizeof(double) * (size_t)run->n);
    if (!run->value)
        return bc_error(BC_ERR_NOMEM, "out of memory");
    for (int i = 0; i < run->n; i++)
        run->value[i] = 0.9 * slack * i / (run->n - 1);
    return BC_OK;
}

/* The value index of shape k of m (evenly spaced over the values). */
static int shape_index(const bc_scenario_run *run, int k, int m)
{
    return m == 1 ? run->n - 1 : (int)((long)k * (run->n - 1) / (m - 1));
}

static int shape_storage(const bc_rod_setup *s, bc_scenario_run *run, int m)
{
    run->shape_points = s->segments + 1;
    size_t per = (size_t)run->shape_points * 3;
    bc_free(run->shape_xyz);
    bc_free(run->shape_value);
    bc_free(run->shape_pressure);
    bc_free(run->shape_stable);
    run->shape_xyz = bc_malloc(sizeof(double) * per * (size_t)m);
    run->shape_value = bc_malloc(sizeof(double) * (size_t)m);
    run->shape_pressure = bc_malloc(sizeof(double) * (size_t)m);
    run->shape_stable = bc_calloc((size_t)m, sizeof(int));
    if (!run->shape_xyz || !run->shape_value || !run->shape_pressure || !run->shape_stable)
        return bc_error(BC_ERR_NOMEM, "out of memory for %d shapes of %d points", m,
                         run->shape_points);
    for (int k = 0; k < m; k++)
        run->shape_value[k] = NAN;
    return BC_OK;
}

/* The pressure of an equilibrium the observer is told of: the grid's where the parameter
 * is one of the values (a fold's or a jump's between them: NaN), the pull's fixed one. */
static double event_pressure(const bc_scenario_run *run, double param)
{
    return run->pressure ? grid_pressure(run, param) : run->pull_pressure;
}

/* The branch ended at a physical limit (the engine's BC_LIMIT_POINT under
 * stop_at_instability): the points so far recorded, and the reason in the experiment's
 * terms, then the solver's statistics. */
static int branch_end(bc_scenario_run *run, const bc_rod_setup *s, const bc_rod_curvature *c,
                      double target)
{
    int status = record(run, s, c);
    if (status)
        return status;
    if (run->count == 0)
        return failure(run, s, NULL, BC_ERR_NO_CONVERGENCE, target, "the loading");
    const bc_rod_point *p = &run->point[run->count - 1];
    double L = s->length, kl = p->kappa_n * L, P = value_pressure(s, run, c, p->kappa_n);
    char at[96] = "";
    if (isfinite(P))
        snprintf(at, sizeof at, ", P = %.4g kPa", P / 1e3);
    const char *why;
    if (s->scenario == BC_SCENARIO_BLOCK)
        why = p->fold     ? "the blocked tip slides along the plate and the rod snaps off it (the "
                            "force's branch turns back, a fold)"
              : s->planar ? "the blocked rod buckles: the tip slides along the plate and the "
                            "rod snaps into a loop under it (the branch loses its stability)"
                          : "the blocked rod tips over sideways: it rolls off its tip onto the "
                            "plate and coils on it (the planar branch loses its stability)";
    else
        why = p->fold ? "the rod snaps (the branch turns back, a fold)"
                      : "the rod loses its stability and snaps";
    char force[128] = "";
    if (s->scenario == BC_SCENARIO_BLOCK)
        snprintf(force, sizeof force,
                 "; the plate's force there, %.6g mN, is the largest the blocked tip takes",
                 p->plane_force * 1e3);
    const bc_rod_stats *st = &run->stats;
    snprintf(run->message, sizeof run->message,
             "%s scenario: at kappa_n L = %.4g (kappa_n = %.6g 1/m%s) %s%s; the values beyond, "
             "to kappa_n L = %.4g, are not reached; the branch is kept to there (%d point%s, the "
             "last: tip (%.6g, %.6g, %.6g) mm); solver: %d iterations, %d steps, %d rejected, "
             "%d folds, last residual %.3g, %.3g s",
             bc_scenario_name(s->scenario), kl, p->kappa_n, at, why, force, target * L, run->count,
             run->count > 1 ? "s" : "", p->tip[0] * 1e3, p->tip[1] * 1e3, p->tip[2] * 1e3,
             st->iterations, st->steps, st->rejected, st->folds, st->residual, st->time_s);
    run->physical_stop = 1;
    run->stop_value = p->param;
    return bc_error(BC_LIMIT_POINT, "%s", run->message);
}

/* A blocked rod's trace (through the unstable part of its branch) that stops past where a
 * real rod leaves the branch: the first unstable state recorded, else the last converged
 * one (rod) if it is unstable, is past the tip-over or the slip; NULL: the trace did not get
 * past it. */
static const bc_rod_point *past_tip_over(const bc_rod *rod, bc_scenario_run *run,
                                         bc_rod_point *last)
{
    for (int i = 0; i < run->count; i++)
        if (!run->point[i].stable && point_finite(&run->point[i]))
            return &run->point[i];
    memset(last, 0, sizeof *last);
    if (bc_rod_current(rod, last) == BC_OK && !last->stable && point_finite(last))
        return last;
    return NULL; /* (the trace's error stands) */
}

/* The trace of a blocked rod ended on the unstable part of its branch, past where a real
 * rod tips over onto the plate or slips off it (first, the first unstable state): the points
 * traced kept, the reason in the experiment's terms, the solver's after it. */
static int trace_end_unstable(bc_scenario_run *run, const bc_rod_setup *s,
                              const bc_rod_curvature *c, const bc_rod_point *first, double target)
{
    double L = s->length, k_first = first->kappa_n;
    int status = record(run, s, c);
    if (status)
        return status;
    const bc_rod_point *p = run->count > 0 ? &run->point[run->count - 1] : first;
    double kl_last = -INFINITY; /* the last stable state before the first unstable one */
    for (int i = 0; i < run->count && run->point[i].stable; i++)
        kl_last = run->point[i].kappa_n * L;
    char from[96] = "";
    if (isfinite(kl_last))
        snprintf(from, sizeof from, " (the last stable state traced at kappa_n L = %.4g)", kl_last);
    double P = value_pressure(s, run, c, k_first);
    char at[96] = "";
    if (isfinite(P))
        snprintf(at, sizeof at, ", P = %.4g kPa", P / 1e3);
    const char *why =
        s->planar ? "the blocked rod buckles: the tip slides along the plate and the rod snaps "
                    "into a loop under it"
                  : "the blocked rod tips over sideways: it rolls off its tip onto the plate and "
                    "coils on it";
    const bc_rod_stats *st = &run->stats;
    snprintf(run->message, sizeof run->message,
             "%s scenario: by kappa_n L = %.4g (kappa_n = %.6g 1/m%s)%s the branch is unstable: "
             "%s, and the states beyond are those of no real rod; the unstable branch was "
             "traced on to kappa_n L = %.4g (the tip at %.4g mm of L = %.4g mm along the plate), "
             "where it ends short of kappa_n L = %.4g; the branch is kept to there (%d point%s); "
             "solver: %d iterations, %d steps, %d rejected, %d folds, last residual %.3g, %.3g "
             "s (%s)",
             bc_scenario_name(s->scenario), k_first * L, k_first, at, from, why, p->kappa_n * L,
             p->tip[0] * 1e3, L * 1e3, target * L, run->count, run->count == 1 ? "" : "s",
             st->iterations, st->steps, st->rejected, st->folds, st->residual, st->time_s,
             bc_last_error());
    run->physical_stop = 1;
    run->stop_value = p->param;
    return bc_error(BC_LIMIT_POINT, "%s", run->message);
}

/* Observer: the centerline of each recorded point at a wanted shape's value (the first
 * time it is met, folds aside), so the shapes need no second pass. */
static void capture_shape(const bc_rod *rod, const bc_rod_point *p, void *ctx)
{
    bc_scenario_run *run = ctx;
    int m = run->shapes_wanted;
    if (p->fold)
        return;
    /* An equilibrium a value is expected (up and back down: 2n - 1), but a trace through
     * folds meets a value again on each branch that crosses it: every equilibrium is told
     * (the observer sees each state and may stop at any), the total no longer known (0)
     * once they outnumber the values. */
    int total = run->mode == BC_ROD_MODE_HYSTERESIS ? 2 * run->n - 1 : run->n;
    if (run->n > 1) {
        run->observed++;
        bc_event e = bc_event_step("rod sweep", BC_EVENT_EQUILIBRIUM, run->observed,
                                   run->observed <= total ? total : 0);
        e.value = p->param;
        e.stable = p->stable;
        if (run->observer && run->observer->fn) { /* the search and the copy for a listener */
            e.pressure = event_pressure(run, p->param);
            if (run->event_xyz &&
                bc_rod_centerline(rod, run->event_xyz, run->shape_points_all) == BC_OK) {
                e.nodes = run->shape_points_all;
                e.xyz = run->event_xyz;
            }
        }
        if (bc_observe(run->observer, &e))
            run->stopped = 1;
    }
    if (!run->shape_xyz)
        return;
    for (int k = 0; k < m; k++) {
        double v = run->value[shape_index(run, k, m)];
        if (!isnan(run->shape_value[k]) || fabs(p->param - v) > 1e-9 * (fabs(v) + 1e-300))
            continue;
        size_t per = (size_t)run->shape_points * 3;
        if (bc_rod_centerline(rod, run->shape_xyz + per * (size_t)k, run->shape_points) != BC_OK)
            return;
        run->shape_value[k] = v;
        run->shape_stable[k] = p->stable;
        run->shapes_filled++;
    }
}

static int trace(bc_rod *rod, const bc_rod_setup *s, const bc_rod_curvature *c, bc_scenario_run *run)
{
    int status = prepare(rod, s, run, true);
    if (status)
        return status;
    if (run->n == 0 && (status = default_elongation(s, run)))
        return status;
    run->capacity = 4 * run->n + 200;
    run->shapes_filled = 0;
    if (run->shapes_wanted > 0 && run->n > 1) {
        int m = run->shapes_wanted < run->n ? run->shapes_wanted : run->n;
        run->shapes_wanted = m;
        if ((status = shape_storage(s, run, m)))
            return status;
    }
    /* the shapes, and the progress */
    run->observed = 0;
    run->shape_points_all = s->segments + 1;
    if (run->observer && run->observer->fn && !run->event_xyz &&
        !(run->event_xyz = bc_malloc(sizeof(double) * 3 * (size_t)run->shape_points_all)))
        return bc_error(BC_ERR_NOMEM, "out of memory for the observer's state");
    bc_rod_set_observer(rod, capture_shape, run);
    bc_rod_set_stop(rod, &run->stopped);
    run->point = bc_calloc((size_t)run->capacity, sizeof *run->point);
    run->point_pressure = bc_calloc((size_t)run->capacity, sizeof(double));
    if (!run->point || !run->point_pressure)
        return bc_error(BC_ERR_NOMEM, "out of memory for %d points", run->capacity);
    bc_rod_point pt;
    bc_rod_stats st;
    memset(&pt, 0, sizeof pt);
    memset(&st, 0, sizeof st);
    /* From the start (0) to the first value, unrecorded, unless it is there already. */
    if (run->value[0] != 0) {
        status = bc_rod_solve(rod, run->value[0], &pt, &st);
        add_stats(&run->stats, &st);
        if (status == BC_LIMIT_POINT) {
            run->point[0] = pt;
            run->count = 1;
            bc_rod_get_info(rod, &run->info);
            return branch_end(run, s, c, run->value[0]);
        }
        if (status != BC_OK)
            return failure(run, s, &pt, status, run->value[0], "the solve");
    }
    if (run->n == 1) {
        if ((status = bc_rod_current(rod, &run->point[0])) != BC_OK)
            return failure(run, s, NULL, status, run->value[0], "reading the state");
        run->count = 1;
    } else if (run->mode == BC_ROD_MODE_TRACE) {
        memset(&st, 0, sizeof st);
        status = bc_rod_trace(rod, run->value, run->n, run->capacity, run->point, &run->count, &st);
        add_stats(&run->stats, &st);
        bc_rod_point last;
        const bc_rod_point *first = NULL;
        if (status == BC_ERR_NO_CONVERGENCE && s->scenario == BC_SCENARIO_BLOCK &&
            (first = past_tip_over(rod, run, &last)) != NULL) {
            bc_rod_get_info(rod, &run->info);
            return trace_end_unstable(run, s, c, first, run->value[run->n - 1]);
        }
        if (status != BC_OK)
            return failure(run, s, run->count > 0 ? &run->point[run->count - 1] : NULL, status,
                           run->value[run->n - 1], "the trace");
    } else {
        /* Quasi-static loading up the values, and for hysteresis back down them. */
        int passes = run->mode == BC_ROD_MODE_HYSTERESIS ? 2 : 1;
        double *down = bc_malloc(sizeof(double) * (size_t)run->n);
        if (!down)
            return bc_error(BC_ERR_NOMEM, "out of memory");
        for (int i = 0; i < run->n - 1; i++)
            down[i] = run->value[run->n - 2 - i];
        for (int pass = 0; pass < passes && status == BC_OK; pass++) {
            const double *v = pass == 0 ? run->value : down;
            int nv = pass == 0 ? run->n : run->n - 1, more = 0;
            memset(&st, 0, sizeof st);
            status = bc_rod_sweep(rod, v, nv, run->capacity - run->count, run->point + run->count,
                                  &more, &st);
            run->count += more;
            add_stats(&run->stats, &st);
            if (status == BC_LIMIT_POINT) {
                bc_free(down);
                bc_rod_get_info(rod, &run->info);
                return branch_end(run, s, c, v[nv - 1]);
            }
            if (status != BC_OK)
                status = failure(run, s, run->count > 0 ? &run->point[run->count - 1] : NULL,
                                 status, v[nv - 1], pass == 0 ? "the sweep" : "the sweep back");
        }
        bc_free(down);
        if (status)
            return status;
    }
    /* a blocked rod's trace goes on past where a real one tips over or slips off */
    for (int i = 0; s->scenario == BC_SCENARIO_BLOCK && run->mode == BC_ROD_MODE_TRACE &&
                    i < run->count && !run->warning[0];
         i++)
        if (!run->point[i].stable)
            snprintf(run->warning, sizeof run->warning,
                     "from kappa_n L = %.3g the traced states are unstable: a real blocked rod "
                     "tips over onto the plate or slips off it there (--mode sweep stops at "
                     "that point)",
                     run->point[i].kappa_n * s->length);
    if (run->count >= run->capacity)
        snprintf(run->warning, sizeof run->warning,
                 "%d points recorded, the most kept: the curve may stop short of %g %s", run->count,
                 run->value[run->n - 1], param_unit(s->scenario));
    bc_rod_get_info(rod, &run->info);
    return record(run, s, c);
}

/* Shapes along the loading path: each chosen value solved in turn from the last. */
static int shape_pass(bc_rod *rod, const bc_rod_setup *s, const bc_rod_curvature *c, bc_scenario_run *run,
                      int wanted)
{
    int status = prepare(rod, s, run, false);
    if (status)
        return status;
    int m = wanted < run->n ? wanted : run->n;
    if ((status = shape_storage(s, run, m)))
        return status;
    size_t per = (size_t)run->shape_points * 3;
    for (int k = 0; k < m; k++) {
        int j = shape_index(run, k, m);
        bc_rod_point pt;
        bc_rod_stats st;
        memset(&pt, 0, sizeof pt);
        memset(&st, 0, sizeof st);
        status = bc_rod_solve(rod, run->value[j], &pt, &st);
        add_stats(&run->stats, &st);
        if (status != BC_OK)
            return failure(run, s, &pt, status, run->value[j], "the solve for the shapes");
        double *xyz = run->shape_xyz + per * (size_t)k;
        if ((status = bc_rod_centerline(rod, xyz, run->shape_points)) != BC_OK)
            return failure(run, s, &pt, status, run->value[j], "reading the centerline");
        for (size_t q = 0; q < per; q++)
            if (!isfinite(xyz[q]))
                return failure(run, s, &pt, BC_ERR_NO_CONVERGENCE, run->value[j],
                               "the engine returned a non-finite centerline; the solve");
        run->shape_value[k] = run->value[j];
        run->shape_pressure[k] = value_pressure(s, run, c, run->value[j]);
        run->shape_stable[k] = pt.stable;
        run->shapes = k + 1;
    }
    return BC_OK;
}

int bc_scenario_trace(const bc_rod_setup *s, const bc_rod_curvature *c, int shapes, bc_scenario_run *run)
{
    memset(&run->stats, 0, sizeof run->stats);
    bc_rod_def def = bc_rod_setup_def(s);

    bc_rod *rod = NULL;
    /* The blocked rod's loading ends where its stable branch does (the tip slips, or the rod
     * tips over onto the plate): past there it lies on the plate and coils through itself
     * (the plate scenario has no self-contact), no blocking force left to measure. A trace
     * follows the branch on, through its unstable part. */
    bc_rod_def loading = def;
    loading.stop_at_instability =
        s->scenario == BC_SCENARIO_BLOCK && (run->mode != BC_ROD_MODE_TRACE || run->n == 1);
    int status = bc_rod_create(&loading, &rod);
    if (status != BC_OK)
        return bc_error_context(status, "rod: ");
    run->shapes_wanted = shapes;
    run->physical_stop = 0;
    run->stop_value = NAN;
    status = trace(rod, s, c, run);
    if (status == BC_CANCELLED) {
        int keep = status;
        char msg[sizeof run->message];
        snprintf(msg, sizeof msg, "%s", run->message);
        record(run, s, c);
        snprintf(run->message, sizeof run->message, "%s", msg);
        status = keep;
    }
    bc_rod_destroy(rod);
    rod = NULL;
    if (status == BC_OK && shapes > 0 && run->shapes_filled == run->shapes_wanted) {
        /* every shape was captured on the way: their pressures */
        for (int k = 0; k < run->shapes_wanted; k++)
            run->shape_pressure[k] = value_pressure(s, run, c, run->shape_value[k]);
        run->shapes = run->shapes_wanted;
    } else if (status == BC_OK && shapes > 0) {
        if ((status = bc_rod_create(&def, &rod)) != BC_OK)
            return bc_error_context(BC_ERR_NO_CONVERGENCE, "rod: ");
        status = shape_pass(rod, s, c, run, shapes);
        bc_rod_destroy(rod);
    }
    return status;
}

double bc_pressure_program_at(const bc_pressure_program *g, double t)
{
    switch (g->kind) {
    case BC_PRESSURE_RAMP:
        return g->p0 + (g->p1 - g->p0) * fmin(1.0, fmax(0.0, t / g->duration));
    case BC_PRESSURE_STEP:
        return t > 0 ? g->p1 : g->p0;
    case BC_PRESSURE_SINE:
        return g->p0 + 0.5 * (g->p1 - g->p0) * (1 - cos(2 * 3.141592653589793 * t / g->period));
    default: {
        if (t <= g->t[0])
            return g->p[0];
        for (int i = 1; i < g->n; i++)
            if (t <= g->t[i])
                return g->p[i - 1] +
                       (g->p[i] - g->p[i - 1]) * (t - g->t[i - 1]) / (g->t[i] - g->t[i - 1]);
        return g->p[g->n - 1];
    }
    }
}

void bc_rod_stats_add(bc_rod_stats *sum, const bc_rod_stats *s)
{
    sum->steps += s->steps;
    sum->rejected += s->rejected;
    sum->iterations += s->iterations;
    sum->time_s += s->time_s;
}

double bc_motion_kappa(double t, void *ctx)
{
    bc_motion_ctx *m = ctx;
    double p = bc_pressure_program_at(m->g, t), k = NAN;
    if (bc_rod_curvature_at(m->c, p, &k) != BC_OK) {
        m->failed = 1;
        m->failed_p = p;
        return NAN;
    }
    return k;
}

void bc_scenario_motion_free(bc_scenario_motion *mo)
{
    bc_free(mo->time);
    bc_free(mo->pressure);
    bc_free(mo->kappa);
    bc_free(mo->tip);
    bc_free(mo->kinetic);
    bc_free(mo->potential);
    memset(mo, 0, sizeof *mo);
}

int bc_scenario_motion_run(const bc_rod_setup *s, const bc_rod_curvature *c, const bc_pressure_program *g,
                   const bc_rod_dynamics *dyn, int frames, bc_scenario_motion *mo, bc_scenario_run *run)
{
    memset(mo, 0, sizeof *mo);
    bc_rod_def def = bc_rod_setup_def(s);
    def.param = BC_ROD_PARAM_CURVATURE;
    int n1 = s->segments + 1;
    mo->frames = frames;
    mo->time = bc_malloc(sizeof(double) * (size_t)frames);
    mo->pressure = bc_malloc(sizeof(double) * (size_t)frames);
    mo->kappa = bc_malloc(sizeof(double) * (size_t)frames);
    mo->tip = bc_malloc(sizeof(double) * 3 * (size_t)frames);
    mo->kinetic = bc_malloc(sizeof(double) * (size_t)frames);
    mo->potential = bc_malloc(sizeof(double) * (size_t)frames);
    run->shape_points = n1;
    run->shape_xyz = bc_malloc(sizeof(double) * 3 * (size_t)n1 * (size_t)frames);
    run->shape_value = bc_malloc(sizeof(double) * (size_t)frames);
    run->shape_pressure = bc_malloc(sizeof(double) * (size_t)frames);
    run->shape_stable = bc_malloc(sizeof(int) * (size_t)frames);
    run->shape_time = bc_malloc(sizeof(double) * (size_t)frames);
    if (!mo->time || !mo->pressure || !mo->kappa || !mo->tip || !mo->kinetic || !mo->potential ||
        !run->shape_xyz || !run->shape_value || !run->shape_pressure || !run->shape_stable ||
        !run->shape_time)
        return bc_error(BC_ERR_NOMEM, "out of memory for %d frames", frames);
    bc_motion_ctx ctx = {g, c, 0, 0};
    double k0 = bc_motion_kappa(0, &ctx);
    if (ctx.failed)
        return bc_error(BC_ERR_NO_CONVERGENCE, "the curvature model has no equilibrium at P = %g kPa",
                         ctx.failed_p / 1e3);
    def.kappa_n = k0;
    bc_rod *rod = NULL;
    int st = bc_rod_create(&def, &rod);
    if (st != BC_OK)
        return bc_error_context(st, "rod: ");
    int out = BC_OK;
    if (bc_rod_solve(rod, k0, NULL, NULL) != BC_OK || bc_rod_dynamics_start(rod, dyn) != BC_OK) {
        out = bc_error_context(BC_ERR_NO_CONVERGENCE, "rod: the rest state: ");
        goto done;
    }
    mo->mass_per_length = dyn->mass_per_length;
    mo->integrator = dyn->integrator;
    mo->tolerance = dyn->tolerance > 0 ? dyn->tolerance : 0;
    mo->drag_normal = dyn->drag_normal;
    mo->drag_tangent = dyn->drag_tangent;
    for (int f = 0; f < frames; f++) {
        double t = g->duration * f / (frames - 1);
        if (f > 0) {
            bc_rod_stats rs;
            int a = bc_rod_advance(rod, t, bc_motion_kappa, &ctx, &rs);
            bc_rod_stats_add(&mo->stats, &rs);
            if (ctx.failed) {
                out = bc_error(BC_ERR_NO_CONVERGENCE,
                                "the curvature model has no equilibrium at P = %g kPa (t = %g s): "
                                "the rod cannot be inflated there",
                                ctx.failed_p / 1e3, t);
                goto done;
            }
            if (a != BC_OK) {
                char at[96];
                snprintf(at, sizeof at, "the motion stopped before t = %g s: ", t);
                out = bc_error_context(BC_ERR_NO_CONVERGENCE, at);
                goto done;
            }
        }
        bc_rod_point p;
        double tt, K, V;
        bc_rod_current(rod, &p);
        bc_rod_dynamics_state(rod, &tt, &K, &V, NULL);
        mo->time[f] = t;
        mo->pressure[f] = bc_rod_curvature_program_pressure(c, bc_pressure_program_at(g, t));
        mo->kappa[f] = p.kappa_n;
        memcpy(mo->tip + 3 * f, p.tip, sizeof p.tip);
        mo->kinetic[f] = K;
        mo->potential[f] = V;
        bc_rod_centerline(rod, run->shape_xyz + (size_t)f * (size_t)n1 * 3, n1);
        run->shape_value[f] = p.kappa_n;
        run->shape_pressure[f] = mo->pressure[f];
        run->shape_stable[f] = 1;
        run->shape_time[f] = t;
        run->shapes = f + 1;
        mo->done = f + 1;
        bc_event e = bc_event_step("rod motion", BC_EVENT_FRAME, f + 1, frames);
        e.value = t;
        e.pressure = mo->pressure[f];
        e.nodes = n1;
        e.xyz = run->shape_xyz + (size_t)f * (size_t)n1 * 3;
        e.stable = 1;
        if (bc_observe(run->observer, &e) && f + 1 < frames) {
            out = bc_error(BC_CANCELLED, "the motion was stopped by the observer at t = %g s", t);
            goto done;
        }
    }
done:
    bc_rod_destroy(rod);
    return out;
}

void bc_scenario_run_free(bc_scenario_run *run)
{
    bc_free(run->event_xyz);
    run->event_xyz = NULL;
    bc_free(run->shape_time);
    run->shape_time = NULL;
    bc_free(run->value);
    bc_free(run->pressure);
    bc_free(run->point);
    bc_free(run->point_pressure);
    bc_free(run->shape_xyz);
    bc_free(run->shape_value);
    bc_free(run->shape_pressure);
    bc_free(run->shape_stable);
    run->point = NULL;
    run->value = run->pressure = NULL;
    run->point_pressure = run->shape_xyz = run->shape_value = run->shape_pressure = NULL;
    run->shape_stable = NULL;
}
