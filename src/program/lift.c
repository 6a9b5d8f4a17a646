/* A gripper and a muscle on one supply (program.h, Fig. 4c): the gripper's finger by
 * bc_program_fingers, the muscle's waiting time by a root of its lift at P_m.
 *
 * The muscle is the rod command's lift scenario in the engine's terms (app/rod_scenarios.c):
 * clamped at the origin pointing down (-y), d1 = +x, its bending stiffness about the bend
 * 3 G I_x (B2), out of it 3 G I_y (B1), the twist G (I_x + I_y), self-contact of the tube of
 * radius R, its net weight and the load's M g along -y; in 3D the membrane is turned by
 * 0.01 rad, the imperfection that puts the rod on the out-of-plane branch it takes. Its
 * lift at kappa_n is the tip's rise over its height at kappa_n = 0, inflated from rest by the
 * engine's quasi-static sweep (40 steps, through the folds). */
#include "program_internal.h"

#include "bubblecast/material.h"
#include "bubblecast/rod.h"
#include "core/core.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define SWEEP_STEPS  40
#define IMPERFECTION 0.01 /* the rod command's, app/cmd_rod.c */

bc_program_lift_def bc_program_lift_def_default(void)
{
    bc_program_lift_def d;
    d.gripper_length = 0.02;
    d.gripper_angle = 3.141592653589793 / 2;
    d.gripper_pressure = 3e4;
    d.muscle_length = 0.2;
    d.lift = 0.02;
    d.mass = 2e-3;
    d.muscle_pressure = 5e4;
    d.liquid_density = 0;
    d.nodes = 100;
    d.planar = 0;
    return d;
}

typedef struct muscle {
    const bc_cast_def *base;
    const bc_scaling_law *law;
    const bc_program_lift_def *def;
    double h_i;
    double B1, B2, C, w, h_f; /* of the last waiting time */
    int evals;
} muscle;

/* The muscle's rod for the waiting time tw: its section and membrane. */
static int muscle_def(muscle *m, double tw, bc_rod_def *rd)
{
    const bc_material *mat = &m->base->material;
    bc_section sec;
    int s = program_cast_section(m->base, tw, &sec);
    if (s)
        return s;
    double G = mat->shear_modulus, J = bc_material_fluidity_integral(mat, tw, mat->cure_time);
    m->h_f = bc_cast_apex_thickness(m->base->radius, mat->density, m->base->gravity, J, m->h_i);
    m->B2 = bc_section_bending_stiffness(&sec, G);
    m->B1 = 3 * G * sec.second_moment_y;
    m->C = G * (sec.second_moment + sec.second_moment_y);
    m->w = m->base->gravity * (mat->density * sec.solid_area -
                               m->def->liquid_density * (sec.solid_area + sec.void_area));
    *rd = bc_rod_def_default();
    rd->length = m->def->muscle_length;
    rd->segments = m->def->nodes;
    rd->bending_stiffness = m->B1;
    rd->bending_stiffness_2 = m->B2;
    rd->twist_stiffness = m->C;
    rd->bend_angle = m->def->planar ? 0 : IMPERFECTION;
    rd->planar = m->def->planar;
    rd->tube_radius = m->base->radius;
    rd->self_contact = 1;
    rd->param = BC_ROD_PARAM_CURVATURE;
    rd->weight_per_length = fabs(m->w);
    rd->gravity[0] = 0, rd->gravity[1] = m->w < 0 ? 1 : -1, rd->gravity[2] = 0;
    rd->tangent[0] = 0, rd->tangent[1] = -1, rd->tangent[2] = 0;
    rd->normal[0] = 1, rd->normal[1] = 0, rd->normal[2] = 0;
    rd->end_force[0] = 0, rd->end_force[1] = -m->def->mass * m->base->gravity, rd->end_force[2] = 0;
    return BC_OK;
}

/* The lifts at the natural curvatures k[0..n) (increasing from 0), inflated from rest. */
static int lifts(muscle *m, double tw, const double *k, int n, double *lift)
{
    bc_rod_def rd;
    int s = muscle_def(m, tw, &rd);
    if (s)
        return s;
    bc_rod *r = NULL;
    if ((s = bc_rod_create(&rd, &r)))
        return s;
    bc_rod_point p, p0;
    if (!(s = bc_rod_solve(r, 0.0, &p0, NULL)))
        for (int i = 0; i < n && !s; i++) {
            /* the sweep's steps up to k[i]: the branch reached by inflating */
            double from = i > 0 ? k[i - 1] : 0, v[SWEEP_STEPS];
            int steps = i > 0
                            ? (int)fmax(2, ceil(SWEEP_STEPS * (k[i] - from) / (k[n - 1] + 1e-300)))
                            : SWEEP_STEPS;
            steps = steps > SWEEP_STEPS ? SWEEP_STEPS : steps;
            for (int q = 0; q < steps; q++)
                v[q] = from + (k[i] - from) * (q + 1) / steps;
            bc_rod_point *pts = bc_malloc(sizeof *pts * 4 * SWEEP_STEPS);
            int count = 0;
            s = pts ? bc_rod_sweep(r, v, steps, 4 * SWEEP_STEPS, pts, &count, NULL)
                    : bc_error(BC_ERR_NOMEM, "lift: out of memory");
            bc_free(pts);
            if (s)
                break;
            bc_rod_current(r, &p);
            lift[i] = p.tip[1] - p0.tip[1];
        }
    bc_rod_destroy(r);
    m->evals++;
    return s;
}

static double kappa_of(const muscle *m, double tw, double pressure)
{
    const bc_material *mat = &m->base->material;
    double J = bc_material_fluidity_integral(mat, tw, mat->cure_time), k = NAN;
    double h = bc_cast_apex_thickness(m->base->radius, mat->density, m->base->gravity, J, m->h_i);
    if (bc_scaling_curvature(m->law, pressure, m->base->radius, mat->shear_modulus, h, &k, NULL))
        bc_clear_error();
    return k;
}

typedef struct root_ctx {
    muscle *m;
    double target;
    int failed;
} root_ctx;

static double lift_error(double tw, void *data)
{
    root_ctx *c = data;
    double k = kappa_of(c->m, tw, c->m->def->muscle_pressure), l = NAN;
    if (!isfinite(k) || lifts(c->m, tw, &k, 1, &l)) {
        bc_clear_error();
        c->failed = 1;
        return NAN;
    }
    return l - c->target;
}

static int check(const bc_program_lift_def *d)
{
    int s;
    if ((s = bc_check_range("lift gripper_length", d->gripper_length, "m", 0, true, 10, false)) ||
        (s = bc_check_range("lift gripper_angle", d->gripper_angle, "rad", 0, true, 12.6, false)) ||
        (s = bc_check_range("lift gripper_pressure", d->gripper_pressure, "Pa", 0, true, 1e8,
                            false)) ||
        (s = bc_check_range("lift muscle_length", d->muscle_length, "m", 0, true, 10, false)) ||
        (s = bc_check_range("lift lift", d->lift, "m", 0, true, d->muscle_length, false)) ||
        (s = bc_check_range("lift mass", d->mass, "kg", 0, false, 100, false)) ||
        (s = bc_check_range("lift muscle_pressure", d->muscle_pressure, "Pa", d->gripper_pressure,
                            true, 1e8, false)) ||
        (s = bc_check_range("lift liquid_density", d->liquid_density, "kg/m^3", 0, false, 1e5,
                            false)))
        return s;
    if (d->nodes < 10 || d->nodes > 10000)
        return bc_error(BC_ERR_INVALID, "lift nodes = %d: must be 10 to 10000", d->nodes);
    return BC_OK;
}

int bc_program_lift(const bc_cast_def *base, const bc_scaling_law *law,
                    const bc_program_lift_def *def, bc_program_lift_result *out)
{
    if (!base || !law || !def || !out)
        return bc_error(BC_ERR_INVALID, "lift: NULL argument");
    memset(out, 0, sizeof *out);
    int s;
    if ((s = check(def)) || (s = program_check_base(base)))
        return s;
    if (2 * BC_PI * base->radius >= def->muscle_length)
        return bc_error(BC_ERR_INVALID,
                        "lift muscle_length = %g m: a hanging muscle (self-contact of the tube "
                        "of radius %g m) needs L > 2 pi R = %g m",
                        def->muscle_length, base->radius, 2 * BC_PI * base->radius);
    bc_program_finger g = {def->gripper_length, def->gripper_angle, def->gripper_pressure};
    if ((s = bc_program_fingers(base, law, &g, 1, &out->gripper)))
        return s;
    out->feasible = out->gripper.feasible;
    if (!out->feasible)
        snprintf(out->message, sizeof out->message, "the gripper: %s", out->gripper.message);
    /* the muscle's range: a sample of its own (one finger of its length for the bubble) */
    bc_program_finger mf = {def->muscle_length, 1.0, def->muscle_pressure};
    bc_program_fingers_result fr;
    if ((s = bc_program_fingers(base, law, &mf, 1, &fr)))
        return s;
    muscle m = {base, law, def, fr.h_i, 0, 0, 0, 0, 0, 0};
    double t_lo = fr.injection_end, t_hi;
    if ((s = bc_cast_wait_for_thickness(&base->material, base->radius, base->gravity, 0.9 * fr.h_i,
                                        fr.h_i, &t_hi)))
        return s;
    root_ctx rc = {&m, def->lift, 0};
    double f_lo = lift_error(t_lo, &rc), f_hi = lift_error(t_hi, &rc);
    if (rc.failed)
        return bc_error(BC_ERR_NO_CONVERGENCE,
                        "lift: the muscle's rod could not be solved at the ends of the range");
    out->lift_max = f_lo + def->lift;
    out->lift_min = f_hi + def->lift;
    if (!(f_lo >= 0 && f_hi <= 0)) {
        out->feasible = 0;
        size_t used = strlen(out->message);
        snprintf(out->message + used, sizeof out->message - used,
                 "%sthe muscle lifts the %.4g g load by %.4g to %.4g mm at %.4g kPa over its "
                 "membranes (tau_w %.4g to %.4g s), not %.4g mm: %s",
                 used ? "; " : "", def->mass * 1e3, out->lift_min * 1e3, out->lift_max * 1e3,
                 def->muscle_pressure / 1e3, t_lo, t_hi, def->lift * 1e3,
                 f_lo < 0 ? "raise its pressure, lighten the load or lengthen the muscle"
                          : "lower its pressure or shorten the muscle");
        return BC_OK;
    }
    gsl_function fn = {NULL, &rc};
    fn.function = lift_error;
    gsl_root_fsolver *sv = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    if (!sv)
        return bc_error(BC_ERR_NOMEM, "lift: out of memory for the root");
    int st = gsl_root_fsolver_set(sv, &fn, t_lo, t_hi), gs = st;
    double tw = 0.5 * (t_lo + t_hi);
    int it = 0;
    if (st == GSL_SUCCESS)
        st = GSL_CONTINUE;
    for (; it < 100 && st == GSL_CONTINUE && !rc.failed; it++) {
        if ((gs = gsl_root_fsolver_iterate(sv)) != GSL_SUCCESS) {
            st = gs;
            break;
        }
        tw = gsl_root_fsolver_root(sv);
        st = gsl_root_test_interval(gsl_root_fsolver_x_lower(sv), gsl_root_fsolver_x_upper(sv),
                                    1e-9, 1e-12);
    }
    gsl_root_fsolver_free(sv);
    if (rc.failed || st != GSL_SUCCESS)
        return bc_error(BC_ERR_NO_CONVERGENCE,
                        "lift: the muscle's waiting time did not converge in %d iterations%s%s", it,
                        gs != GSL_SUCCESS ? ": " : "", gs != GSL_SUCCESS ? gsl_strerror(gs) : "");
    /* the result's own state */
    double k = kappa_of(&m, tw, def->muscle_pressure), l,
           kg = kappa_of(&m, tw, def->gripper_pressure);
    double ks[2] = {kg, k}, ls[2];
    if ((s = lifts(&m, tw, ks, 2, ls)))
        return s;
    l = ls[1];
    out->muscle_wait = tw;
    out->muscle_h_f = m.h_f;
    out->muscle_kappa = k;
    out->muscle_stiffness = m.B2;
    out->muscle_weight = m.w;
    out->lift_achieved = l;
    out->lift_at_grip = ls[0];
    out->iterations = it;
    return BC_OK;
}

int bc_program_lift_states(const bc_cast_def *base, const bc_scaling_law *law,
                           const bc_program_lift_def *def, const bc_program_lift_result *res,
                           const double *pressures, int n, double *gripper_angle, double *lift)
{
    if (!base || !law || !def || !res || !pressures || !gripper_angle || !lift || n < 1)
        return bc_error(BC_ERR_INVALID, "lift states: bad argument");
    muscle m = {base, law, def, res->gripper.h_i, 0, 0, 0, 0, 0, 0};
    double *k = bc_malloc(sizeof(double) * (size_t)n);
    if (!k)
        return bc_error(BC_ERR_NOMEM, "lift states: out of memory");
    for (int i = 0; i < n; i++) {
        if (!(pressures[i] >= 0) || (i > 0 && !(pressures[i] >= pressures[i - 1]))) {
            bc_free(k);
            return bc_error(BC_ERR_INVALID,
                            "lift states: pressures[%d] = %g Pa: must increase from 0", i,
                            pressures[i]);
        }
        k[i] = pressures[i] > 0 ? kappa_of(&m, res->muscle_wait, pressures[i]) : 0;
        gripper_angle[i] =
            pressures[i] > 0
                ? bc_program_finger_angle(base, law, &res->gripper.finger[0], pressures[i])
                : 0;
    }
    int s = lifts(&m, res->muscle_wait, k, n, lift);
    bc_free(k);
    return s;
}
