/* A target shape from the waiting-time profile (program.h, "Target shape"): the rod engine
 * inside NLopt's BOBYQA.
 *
 * Each evaluation: the K waiting times give K membranes (closed form), natural curvatures
 * (the scaling law) and sections (stiffness and weight per length, interpolated by GSL's
 * Steffen spline, monotone, between 9 casts done once), laid on the rod's nodes as cell
 * means (as the rod command lays a mold's segments), and the rod solved at P from the last
 * evaluation's shape (a few Newton iterations; from the straight rod, by the engine's load
 * continuation, when that fails). The objective is the mean square distance between the
 * centerline (linear between nodes) and the target's points, over L^2. The variables are
 * the segments' natural turning angles at P (linear in the shape), mapped back to waiting
 * times by the closed-form inverses; under gravity the weightless optimum is the first guess. */
#include "program_internal.h"

#include "bubblecast/material.h"
#include "bubblecast/rod.h"
#include "bubblecast/section.h"
#include "core/core.h"

#include <gsl/gsl_interp.h>
#include <math.h>
#include <stdio.h>
#include <nlopt.h>
#include <string.h>

#define GRID 9

bc_program_shape_def bc_program_shape_def_default(void)
{
    bc_program_shape_def d;
    memset(&d, 0, sizeof d);
    d.length = 0.08;
    d.segments = 8;
    d.pressure = 3e4;
    d.nodes = 100;
    d.gravity = 0;
    d.liquid_density = 0;
    d.tolerance = 1e-8;
    d.max_evaluations = 4000;
    return d;
}

typedef struct shape_ctx {
    const bc_cast_def *base;
    const bc_scaling_law *law;
    const bc_program_shape_def *def;
    double h_i, t_lo, t_hi;
    double th_lo, th_hi; /* the bounds of each segment's turning angle kappa L / K [rad] */
    double tg[GRID], bg[GRID], wg[GRID]; /* waiting times, stiffness, weight per length */
    gsl_interp *ib, *iw;
    gsl_interp_accel *ab, *aw;
    double bref, wref;
    double *kprof, *sprof, *wprof; /* [N + 1] */
    double *xyz, *r9;              /* the last shape [3 (N + 1)], [9 N] */
    int warm;
    double *ts; /* the target's arc lengths [M] */
    int evals, failed;
    bc_observer observer; /* the caller's, for both stages */
    nlopt_opt opt;        /* the stage running, to stop it */
    int cancelled;        /* the observer asked to stop: no more evaluations */
    double best_f, best_u[BC_PROGRAM_MAX_FINGERS]; /* the best point evaluated */
    int budget;                                    /* the evaluations allowed in all */
    double kseg[BC_PROGRAM_MAX_FINGERS], hseg[BC_PROGRAM_MAX_FINGERS], bseg[BC_PROGRAM_MAX_FINGERS],
        wseg[BC_PROGRAM_MAX_FINGERS];
    double rms, maxerr;
} shape_ctx;

static void ctx_free(shape_ctx *c)
{
    if (c->ib)
        gsl_interp_free(c->ib);
    if (c->iw)
        gsl_interp_free(c->iw);
    if (c->ab)
        gsl_interp_accel_free(c->ab);
    if (c->aw)
        gsl_interp_accel_free(c->aw);
    bc_free(c->kprof);
    bc_free(c->sprof);
    bc_free(c->wprof);
    bc_free(c->xyz);
    bc_free(c->r9);
    bc_free(c->ts);
}

static int check_def(const bc_program_shape_def *d)
{
    int s;
    if ((s = bc_check_range("shape length", d->length, "m", 0, true, 10, false)) ||
        (s = bc_check_range("shape pressure", d->pressure, "Pa", 0, true, 1e8, false)) ||
        (s = bc_check_range("shape liquid_density", d->liquid_density, "kg/m^3", 0, false, 1e5,
                            false)) ||
        (s = bc_check_range("shape tolerance", d->tolerance, "", 0, true, 1, false)))
        return s;
    if (d->segments < 1 || d->segments > BC_PROGRAM_MAX_FINGERS)
        return bc_error(BC_ERR_INVALID, "shape segments = %d: must be 1 to %d", d->segments,
                        BC_PROGRAM_MAX_FINGERS);
    if (d->controls != 0 && (d->controls < 2 || d->controls > d->segments))
        return bc_error(BC_ERR_INVALID,
                        "shape controls = %d: must be 0 (piecewise constant) or 2 to the "
                        "segments, %d",
                        d->controls, d->segments);
    if (d->nodes < 4 || d->nodes > 10000)
        return bc_error(BC_ERR_INVALID, "shape nodes = %d: must be 4 to 10000", d->nodes);
    if (d->max_evaluations < 1 || d->max_evaluations > 1000000)
        return bc_error(BC_ERR_INVALID, "shape max_evaluations = %d: must be 1 to 10^6",
                        d->max_evaluations);
    return BC_OK;
}

/* The cast section of one waiting time: its stiffness and net weight per length. */
static int section_at(const shape_ctx *c, double tw, double *B, double *w)
{
    bc_section sec;
    int s = program_cast_section(c->base, tw, &sec);
    if (s)
        return s;
    const bc_material *m = &c->base->material;
    *B = bc_section_bending_stiffness(&sec, m->shear_modulus);
    *w = c->base->gravity *
         (m->density * sec.solid_area - c->def->liquid_density * (sec.solid_area + sec.void_area));
    return BC_OK;
}

static double membrane(const shape_ctx *c, double tw)
{
    const bc_material *m = &c->base->material;
    double J = bc_material_fluidity_integral(m, tw, m->cure_time);
    return bc_cast_apex_thickness(c->base->radius, m->density, c->base->gravity, J, c->h_i);
}

/* The rod at P for the waiting times tw: its centerline into c->xyz. */
static int forward(shape_ctx *c, const double *tw)
{
    const bc_program_shape_def *d = c->def;
    int K = d->segments, N = d->nodes, s;
    double L = d->length, h = L / N, seg = L / K;
    for (int k = 0; k < K; k++) {
        double hf = membrane(c, tw[k]), kap;
        if ((s = bc_scaling_curvature(c->law, d->pressure, c->base->radius,
                                      c->base->material.shear_modulus, hf, &kap, NULL)))
            return s;
        c->hseg[k] = hf;
        c->kseg[k] = kap;
        /* the optimiser keeps tw inside the tabulated waiting times: a status here is a
         * waiting time outside them (NaN from a failed step) */
        if (gsl_interp_eval_e(c->ib, c->tg, c->bg, tw[k], c->ab, &c->bseg[k]) ||
            gsl_interp_eval_e(c->iw, c->tg, c->wg, tw[k], c->aw, &c->wseg[k]))
            return bc_error(BC_ERR_NO_CONVERGENCE,
                            "shape: segment %d's waiting time %g s is outside the tabulated "
                            "%g to %g s",
                            k, tw[k], c->tg[0], c->tg[GRID - 1]);
    }
    /* cell means over [s - h/2, s + h/2] (the ends' halves) */
    for (int j = 0; j <= N; j++) {
        double a = fmax(0, (j - 0.5) * h), b = fmin(L, (j + 0.5) * h), kk = 0, bb = 0, ww = 0;
        for (int k = 0; k < K; k++) {
            double o = fmax(0, fmin(b, (k + 1) * seg) - fmax(a, k * seg)) / (b - a);
            kk += o * c->kseg[k];
            bb += o * c->bseg[k];
            ww += o * c->wseg[k];
        }
        c->kprof[j] = kk * L;
        c->sprof[j] = bb / c->bref;
        c->wprof[j] = c->wref != 0 ? ww / c->wref : 1;
    }
    bc_rod_def rd = bc_rod_def_default();
    rd.length = L;
    rd.segments = N;
    rd.bending_stiffness = c->bref;
    rd.weight_per_length = d->gravity ? c->wref : 0;
    rd.gravity[0] = 0, rd.gravity[1] = -1, rd.gravity[2] = 0;
    rd.kappa_n = 1 / L;
    rd.curvature_profile = c->kprof;
    rd.stiffness_profile = c->sprof;
    rd.weight_profile = c->wprof;
    rd.tangent[0] = 1, rd.tangent[1] = 0, rd.tangent[2] = 0;
    rd.normal[0] = 0, rd.normal[1] = 1, rd.normal[2] = 0;
    for (int attempt = 0; attempt < 2; attempt++) {
        bc_rod *r = NULL;
        if ((s = bc_rod_create(&rd, &r)))
            return s;
        if (attempt == 0 && c->warm)
            s = bc_rod_set_state(r, c->xyz, c->r9);
        if (!s)
            s = bc_rod_solve(r, rd.kappa_n, NULL, NULL);
        if (!s) {
            bc_rod_centerline(r, c->xyz, N + 1);
            bc_rod_frames(r, c->r9, N);
            c->warm = 1;
        }
        bc_rod_destroy(r);
        if (!s)
            return BC_OK;
        if (!c->warm)
            break;
        bc_clear_error();
        c->warm = 0;
    }
    return s;
}

/* The distances to the target, from c->xyz. */
static void distances(shape_ctx *c)
{
    const bc_program_shape_def *d = c->def;
    int N = d->nodes;
    double L = d->length, h = L / N, sum = 0, mx = 0;
    for (int m = 0; m < d->target_points; m++) {
        double u = c->ts[m] / h;
        int j = (int)floor(u);
        j = j < 0 ? 0 : (j >= N ? N - 1 : j);
        double t = u - j, e2 = 0;
        for (int i = 0; i < 3; i++) {
            double x = (1 - t) * c->xyz[3 * j + i] + t * c->xyz[3 * (j + 1) + i];
            double e = x - d->target[3 * m + i];
            e2 += e * e;
        }
        sum += e2;
        mx = fmax(mx, e2);
    }
    c->rms = sqrt(sum / d->target_points) / L;
    c->maxerr = sqrt(mx) / L;
}

/* The optimisation's variables u_k in [0, 1]: each segment's natural turning angle at P,
 * linear between its bounds (the shape depends on the angles about linearly, where the
 * waiting times act through steep powers); back to the waiting times by the closed-form
 * inverses (Eq. 3, then Eq. 2 with h_i's memory). */
static int waits(const shape_ctx *c, const double *u, double *tw)
{
    const bc_program_shape_def *d = c->def;
    const bc_material *m = &c->base->material;
    int K = d->controls;
    for (int k = 0; k < d->segments; k++) {
        double v = K ? 0 : u[k];
        if (K) {
            /* the smooth profile: linear between the controls at s_i = i L / (K - 1) */
            double x = (k + 0.5) / d->segments * (K - 1);
            int i = (int)floor(x);
            i = i > K - 2 ? K - 2 : i;
            v = u[i] + (x - i) * (u[i + 1] - u[i]);
        }
        double th = c->th_lo + v * (c->th_hi - c->th_lo), hf;
        int s;
        if ((s = bc_scaling_membrane(c->law, th * d->segments / d->length, d->pressure,
                                     c->base->radius, m->shear_modulus, &hf, NULL)) ||
            (s = bc_cast_wait_for_thickness(m, c->base->radius, c->base->gravity, hf, c->h_i,
                                            &tw[k])))
            return s;
        tw[k] = fmin(c->t_hi, fmax(c->t_lo, tw[k]));
    }
    return BC_OK;
}

static double angle_of(const shape_ctx *c, double tw)
{
    double k = 0;
    if (bc_scaling_curvature(c->law, c->def->pressure, c->base->radius,
                             c->base->material.shear_modulus, membrane(c, tw), &k, NULL))
        bc_clear_error();
    return k * c->def->length / c->def->segments;
}

static double objective(unsigned n, const double *u, double *grad, void *data)
{
    (void)grad, (void)n;
    shape_ctx *c = data;
    double tw[BC_PROGRAM_MAX_FINGERS];
    if (c->cancelled)
        return HUGE_VAL;
    c->evals++;
    double f;
    if (waits(c, u, tw) || forward(c, tw)) {
        bc_clear_error();
        c->failed++;
        f = HUGE_VAL;
    } else {
        distances(c);
        f = c->rms * c->rms;
    }
    if (f < c->best_f) {
        c->best_f = f;
        memcpy(c->best_u, u, sizeof(double) * n);
    }
    bc_event e = bc_event_step("shape optimisation", BC_EVENT_SAMPLE, c->evals, c->budget);
    if (bc_observe(&c->observer, &e)) {
        c->cancelled = 1;
        if (c->opt)
            nlopt_force_stop(c->opt);
    }
    return f;
}

/* The bounds, the sections' grid and the arrays. */
static int setup(shape_ctx *c, const bc_cast_def *base, const bc_scaling_law *law,
                 const bc_program_shape_def *def)
{
    memset(c, 0, sizeof *c);
    c->base = base;
    c->law = law;
    c->def = def;
    int s;
    if (!base || !law || !def)
        return bc_error(BC_ERR_INVALID, "shape: NULL argument");
    if ((s = check_def(def)) || (s = program_check_base(base)))
        return s;
    if (!def->target || def->target_points < 1 || def->target_points > 10000)
        return bc_error(BC_ERR_INVALID,
                        "shape target_points = %d: must be 1 to 10000 (and the "
                        "target given)",
                        def->target_points);
    /* the bubble and its leaving the sample: bc_program_fingers with one finger */
    bc_program_finger one = {def->length, 1.0, def->pressure};
    bc_program_fingers_result fr;
    if ((s = bc_program_fingers(base, law, &one, 1, &fr)))
        return s;
    c->h_i = fr.h_i;
    c->t_lo = fr.injection_end;
    if ((s = bc_cast_wait_for_thickness(&base->material, base->radius, base->gravity, 0.9 * fr.h_i,
                                        fr.h_i, &c->t_hi)))
        return s;
    if (!(c->t_hi > c->t_lo))
        return bc_error(BC_ERR_INFEASIBLE,
                        "shape: no waiting time between the bubble's leaving (%g s) and %g s",
                        c->t_lo, c->t_hi);
    size_t n1 = (size_t)def->nodes + 1;
    c->kprof = bc_malloc(sizeof(double) * n1);
    c->sprof = bc_malloc(sizeof(double) * n1);
    c->wprof = bc_malloc(sizeof(double) * n1);
    c->xyz = bc_malloc(sizeof(double) * 3 * n1);
    c->r9 = bc_malloc(sizeof(double) * 9 * n1);
    c->ts = bc_malloc(sizeof(double) * (size_t)def->target_points);
    c->ib = gsl_interp_alloc(gsl_interp_steffen, GRID);
    c->iw = gsl_interp_alloc(gsl_interp_steffen, GRID);
    c->ab = gsl_interp_accel_alloc();
    c->aw = gsl_interp_accel_alloc();
    if (!c->kprof || !c->sprof || !c->wprof || !c->xyz || !c->r9 || !c->ts || !c->ib || !c->iw ||
        !c->ab || !c->aw)
        return bc_error(BC_ERR_NOMEM, "shape: out of memory");
    for (int m = 0; m < def->target_points; m++) {
        double sm = def->target_s ? def->target_s[m] : def->length * (m + 1) / def->target_points;
        char name[48];
        snprintf(name, sizeof name, "shape target_s[%d]", m);
        if ((s = bc_check_range(name, sm, "m", 0, false, def->length, false)))
            return s;
        for (int i = 0; i < 3; i++)
            if (!isfinite(def->target[3 * m + i]))
                return bc_error(BC_ERR_INVALID, "shape target[%d]: not finite", m);
        c->ts[m] = sm;
    }
    for (int q = 0; q < GRID; q++) {
        c->tg[q] = c->t_lo + (c->t_hi - c->t_lo) * q / (GRID - 1);
        if ((s = section_at(c, c->tg[q], &c->bg[q], &c->wg[q])))
            return bc_error_context(s, "shape: the section at a waiting time: ");
    }
    c->th_hi = angle_of(c, c->t_lo);
    c->th_lo = angle_of(c, c->t_hi);
    if (gsl_interp_init(c->ib, c->tg, c->bg, GRID) || gsl_interp_init(c->iw, c->tg, c->wg, GRID))
        return bc_error(BC_ERR_INVALID, "shape: the sections' stiffness or weight is not "
                                        "finite over the waiting times");
    c->bref = c->bg[GRID / 2];
    c->wref = c->wg[GRID / 2];
    return BC_OK;
}

int bc_program_shape_forward(const bc_cast_def *base, const bc_scaling_law *law,
                             const bc_program_shape_def *def, const double *wait_times, double *xyz)
{
    shape_ctx c;
    int s = setup(&c, base, law, def);
    if (!s && (!wait_times || !xyz))
        s = bc_error(BC_ERR_INVALID, "shape forward: NULL argument");
    for (int k = 0; !s && k < def->segments; k++) {
        char name[48];
        snprintf(name, sizeof name, "shape wait_times[%d]", k);
        s = bc_check_range(name, wait_times[k], "s", c.t_lo, false, c.t_hi, false);
    }
    if (!s && !(s = forward(&c, wait_times)))
        memcpy(xyz, c.xyz, sizeof(double) * 3 * ((size_t)def->nodes + 1));
    ctx_free(&c);
    return s;
}

int bc_program_shape(const bc_cast_def *base, const bc_scaling_law *law,
                     const bc_program_shape_def *def, bc_program_shape_result *out)
{
    if (!out)
        return bc_error(BC_ERR_INVALID, "shape: NULL result");
    memset(out, 0, sizeof *out);
    double t0 = bc_wall_time();
    shape_ctx c;
    int s = setup(&c, base, law, def);
    if (s) {
        ctx_free(&c);
        return s;
    }
    int K = def->controls ? def->controls : def->segments;
    double u[BC_PROGRAM_MAX_FINGERS], lo[BC_PROGRAM_MAX_FINGERS], hi[BC_PROGRAM_MAX_FINGERS];
    for (int k = 0; k < K; k++) {
        lo[k] = 0;
        hi[k] = 1;
        u[k] = def->initial && !def->controls
                   ? (angle_of(&c, fmin(c.t_hi, fmax(c.t_lo, def->initial[k]))) - c.th_lo) /
                         (c.th_hi - c.th_lo)
                   : 0.5;
        u[k] = fmin(1, fmax(0, u[k]));
    }
    /* Under gravity the landscape has folds (a heavy curled rod has several equilibria) and
     * far from the target the descent can stall in another valley: the weightless problem,
     * where the shape follows the angles about linearly, gives the first guess. */
    bc_program_shape_def light = *def;
    light.gravity = 0;
    light.tolerance = fmax(def->tolerance, 1e-6);
    nlopt_result nr = NLOPT_SUCCESS;
    const int first_stage = def->gravity && !def->initial ? 0 : 1;
    c.observer = def->observer;
    c.budget = (2 - first_stage) * def->max_evaluations;
    for (int stage = first_stage; stage < 2 && !c.cancelled; stage++) {
        c.def = stage == 0 ? &light : def;
        c.warm = 0;
        c.best_f = HUGE_VAL; /* the stages' objectives differ */
        memcpy(c.best_u, u, sizeof u);
        nlopt_opt opt = nlopt_create(NLOPT_LN_BOBYQA, (unsigned)K);
        if (!opt) {
            ctx_free(&c);
            return bc_error(BC_ERR_NOMEM, "shape: NLopt could not start");
        }
        nlopt_set_lower_bounds(opt, lo);
        nlopt_set_upper_bounds(opt, hi);
        nlopt_set_min_objective(opt, objective, &c);
        nlopt_set_xtol_rel(opt, c.def->tolerance);
        nlopt_set_maxeval(opt, def->max_evaluations);
        double f = HUGE_VAL;
        c.opt = opt;
        nr = nlopt_optimize(opt, u, &f);
        c.opt = NULL;
        nlopt_destroy(opt);
    }
    c.def = def;
    /* stopped: the best point the observer let the optimiser evaluate */
    if (c.cancelled)
        memcpy(u, c.best_u, sizeof u);
    /* the result's own evaluation, from the straight rod as bc_program_shape_forward does:
     * its shape, distances and sections */
    c.warm = 0;
    double tw[BC_PROGRAM_MAX_FINGERS] = {0};
    int fs = waits(&c, u, tw);
    if (!fs)
        fs = forward(&c, tw);
    if (!fs)
        distances(&c);
    out->segments = def->segments;
    out->controls = def->controls;
    for (int k = 0; k < def->controls; k++)
        out->control_kappa[k] =
            (c.th_lo + u[k] * (c.th_hi - c.th_lo)) * def->segments / def->length;
    for (int k = 0; k < def->segments; k++) {
        out->wait_time[k] = tw[k];
        out->h_f[k] = c.hseg[k];
        out->kappa[k] = c.kseg[k];
        out->bending_stiffness[k] = c.bseg[k];
    }
    out->wait_min = c.t_lo;
    out->wait_max = c.t_hi;
    out->rms = c.rms;
    out->max_error = c.maxerr;
    out->evaluations = c.evals;
    out->nlopt_status = (int)nr;
    out->time_s = bc_wall_time() - t0;
    ctx_free(&c);
    if (fs)
        return bc_error_context(fs, "shape: the result's rod: ");
    if (c.cancelled)
        return bc_error(BC_CANCELLED,
                        "shape: stopped by the observer after %d rod solves (rms %.3g L so far)",
                        out->evaluations, out->rms);
    if (nr < 0 || nr == NLOPT_MAXEVAL_REACHED || nr == NLOPT_MAXTIME_REACHED)
        return bc_error(BC_ERR_NO_CONVERGENCE,
                        "shape: NLopt stopped with code %d after %d rod solves, before its "
                        "tolerance (rms %.3g L so far)",
                        (int)nr, out->evaluations, out->rms);
    return BC_OK;
}
