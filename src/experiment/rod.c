/* The rod experiment (exp_rod.h): from a definition to the rod made of the design's
 * section, its natural curvature from the inflation model, and the scenario traced, moved in
 * time or, for a design's network, solved branch by branch. */
#include "bubblecast/exp_rod.h"

#include "bubblecast/mold.h"
#include "core/core.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.141592653589793

/* The default bend angle of a hanging rod in 3D [rad]: the imperfection that lets it leave
 * the plane where the planar branch becomes unstable (rod_scenarios.c). */
static const double k_hanging_imperfection = 0.01;

void bc_exp_rod_def_init(bc_exp_rod_def *def)
{
    memset(def, 0, sizeof *def);
    bc_section_setup_init(&def->section);
    def->scenario = -1;
    def->mode = -1;
    def->model = 0; /* the design's inflation model, else the scaling law */
    def->length = NAN;
    def->segments = 100;
    def->bending_stiffness = def->weight_per_length = def->mass = def->bend_angle = NAN;
    def->program = BC_PRESSURE_RAMP;
    def->surface_at = NAN;
}

static bool hanging(int scenario)
{
    return scenario == BC_SCENARIO_HANG || scenario == BC_SCENARIO_PULL ||
           scenario == BC_SCENARIO_LIFT;
}

/* A range of values: N in [0, 10000], and the ends finite within the bounds. */
static int check_range(const char *name, int n, double v0, double v1, double lo, double hi,
                       const char *unit, bool ordered)
{
    if (n < 0 || n > 10000)
        return bc_error(BC_ERR_INVALID, "%s: %d points: must be in [0, 10000] (0: the default)",
                        name, n);
    if (n == 0)
        return BC_OK;
    if (!(v0 >= lo && v0 <= hi && v1 >= lo && v1 <= hi) || (ordered && !(v0 <= v1)))
        return bc_error(BC_ERR_INVALID, "%s = %g to %g %s: need %s%g <= V0 %s V1 <= %g %s", name,
                        v0, v1, unit, "", lo, ordered ? "<=" : "and", hi, unit);
    if (n > 1 && v0 == v1)
        return bc_error(BC_ERR_INVALID, "%s = %g to %g %s: the range's ends are equal with N = %d "
                                        "> 1 points: give one value, or two different ends",
                        name, v0, v1, unit, n);
    return BC_OK;
}

/* The fields and the fields that do not go together, named as the definition names them. */
static int check(const bc_exp_rod_def *o)
{
    int s;
    if (o->scenario < BC_SCENARIO_FREE || o->scenario > BC_SCENARIO_LIFT)
        return bc_error(BC_ERR_INVALID, "scenario = %d: must be free (0), block (1), hang (2), "
                                        "pull (3) or lift (4)", o->scenario);
    const char *name = bc_scenario_name(o->scenario);
    if (o->mode < -1 || o->mode > BC_ROD_MODE_HYSTERESIS)
        return bc_error(BC_ERR_INVALID, "mode = %d: must be trace (0), sweep (1), hysteresis (2) "
                                        "or -1 (the scenario's default)", o->mode);
    if (o->model != 0 && o->model != BC_BEND_SCALING && o->model != BC_BEND_ENERGY &&
        o->model != BC_BEND_FEM && o->model != BC_INFLATION_TABLE)
        return bc_error(BC_ERR_INVALID, "model = %u: the rod takes one model: scaling (1), energy "
                                        "(2) or fem (4)", o->model);
    if ((s = check_range("pressure", o->pressure_points, o->pressure_from, o->pressure_to, 0, 1e8,
                         "Pa", true)) ||
        (s = check_range("natural_curvature", o->curvature_points, o->curvature_from,
                         o->curvature_to, -1e6, 1e6, "1/m", false)) ||
        (s = check_range("elongation", o->elongation_points, o->elongation_from,
                         o->elongation_to, 0, 100, "m", true)) ||
        (s = check_range("volume", o->volume_points, o->volume_from, o->volume_to, 1, 1e3, "",
                         true)))
        return s;
    if (o->control != BC_CONTROL_PRESSURE && o->control != BC_CONTROL_VOLUME)
        return bc_error(BC_ERR_INVALID, "control = %d: must be pressure (0) or volume (1)",
                        o->control);
    if (o->control == BC_CONTROL_VOLUME && (o->pressure_points > 0 || o->curvature_points > 0))
        return bc_error(BC_ERR_INVALID, "--control volume: the pump prescribes the volume "
                                        "(--volume V0:V1:N), not %s",
                        o->pressure_points > 0 ? "--pressure" : "--natural-curvature");
    if (o->control == BC_CONTROL_VOLUME && o->program == BC_PRESSURE_TABLE)
        return bc_error(BC_ERR_INVALID, "--program table is a table of pressures: under "
                                        "--control volume the program is ramp, step or sine "
                                        "over --volume V0:V1");
    if (o->control != BC_CONTROL_VOLUME && o->volume_points > 0)
        return bc_error(BC_ERR_INVALID, "--volume goes with --control volume (a syringe pump)");
    if (!isnan(o->length) && !(o->length > 0 && o->length <= 100))
        return bc_error(BC_ERR_INVALID, "length = %g m: must be in (0, 100] m", o->length);
    if (o->segments < 2 || o->segments > 10000000)
        return bc_error(BC_ERR_INVALID, "segments = %d: the number of segments must be in [2, "
                                        "10000000]", o->segments);
    if (!isnan(o->bending_stiffness) && !(o->bending_stiffness > 0 && o->bending_stiffness <= 1e3))
        return bc_error(BC_ERR_INVALID, "bending_stiffness = %g N m^2: must be in (0, 1000] N m^2",
                        o->bending_stiffness);
    if (!isnan(o->weight_per_length) && !(fabs(o->weight_per_length) <= 1e5))
        return bc_error(BC_ERR_INVALID, "weight_per_length = %g N/m: must be in [-1e+05, 1e+05] "
                                        "N/m", o->weight_per_length);
    if (!(o->liquid_density >= 0 && o->liquid_density <= 1e5))
        return bc_error(BC_ERR_INVALID, "liquid_density = %g kg/m^3: must be in [0, 1e+05] kg/m^3",
                        o->liquid_density);
    if (!isnan(o->mass) && !(o->mass >= 0 && o->mass <= 1e3))
        return bc_error(BC_ERR_INVALID, "mass = %g kg: must be in [0, 1000] kg", o->mass);
    if (!isnan(o->bend_angle) && !(fabs(o->bend_angle) <= PI))
        return bc_error(BC_ERR_INVALID, "bend_angle = %g rad: must be in [-pi, pi] rad",
                        o->bend_angle);
    if (o->shapes < 0 || o->shapes > 10000)
        return bc_error(BC_ERR_INVALID, "shapes = %d: must be in [0, 10000]", o->shapes);
    if (!(o->duration >= 0 && o->duration <= 1e5))
        return bc_error(BC_ERR_INVALID, "duration = %g s: must be in [0, 1e+05] s (0: statics)",
                        o->duration);
    if (!(o->viscosity >= 0 && o->viscosity <= 1e6))
        return bc_error(BC_ERR_INVALID, "viscosity = %g Pa s: must be in [0, 1e+06] Pa s",
                        o->viscosity);
    if (o->program < BC_PRESSURE_RAMP || o->program > BC_PRESSURE_TABLE)
        return bc_error(BC_ERR_INVALID, "program = %d: must be ramp (0), step (1), sine (2) or "
                                        "table (3)", o->program);
    if (o->period != 0 && !(o->period >= 1e-6 && o->period <= 1e5))
        return bc_error(BC_ERR_INVALID, "period = %g s: must be in [1e-06, 1e+05] s", o->period);
    if (!isnan(o->surface_at) && !(o->surface_at >= 0 && o->surface_at <= 1e5))
        return bc_error(BC_ERR_INVALID, "surface_at = %g s: must be in [0, 1e+05] s",
                        o->surface_at);
    if (o->pressure_points > 0 && o->curvature_points > 0)
        return bc_error(BC_ERR_INVALID, "pressure and natural_curvature: give one (the natural "
                                        "curvature replaces kappa(P))");
    if (o->elongation_points > 0 && o->scenario != BC_SCENARIO_PULL)
        return bc_error(BC_ERR_INVALID, "elongation goes with the pull scenario, not %s", name);
    if (o->scenario == BC_SCENARIO_PULL &&
        (o->pressure_points > 1 || o->curvature_points > 1))
        return bc_error(BC_ERR_INVALID, "%s: the pull scenario takes one pressure P (or one "
                                        "natural curvature K); it sweeps the elongation",
                        o->pressure_points > 1 ? "pressure" : "natural_curvature");
    if (!isnan(o->mass) && o->scenario != BC_SCENARIO_LIFT)
        return bc_error(BC_ERR_INVALID, "mass = %g kg: goes with the lift scenario (the mass "
                                        "lifted), not %s", o->mass, name);
    if (isnan(o->mass) && o->scenario == BC_SCENARIO_LIFT)
        return bc_error(BC_ERR_INVALID, "the lift scenario needs a mass (the mass lifted, e.g. "
                                        "2 g; >= 0 kg)");
    if (o->gravity && o->scenario != BC_SCENARIO_FREE && o->scenario != BC_SCENARIO_BLOCK)
        return bc_error(BC_ERR_INVALID, "gravity goes with the free or block scenario: %s always "
                                        "hangs under its weight", name);
    if (o->planar && !isnan(o->bend_angle) && o->bend_angle != 0)
        return bc_error(BC_ERR_INVALID, "bend_angle = %g rad: the planar rod bends in its plane "
                                        "(0 only)", o->bend_angle);
    if (!isnan(o->weight_per_length) && o->liquid_density != 0)
        return bc_error(BC_ERR_INVALID, "weight_per_length is the net weight: it does not go "
                                        "with liquid_density");
    if (o->duration == 0 && (o->program != BC_PRESSURE_RAMP || o->period > 0 ||
                             !isnan(o->surface_at)))
        return bc_error(BC_ERR_INVALID, "program, period and surface_at go with a motion (a "
                                        "duration > 0)");
    if (o->duration > 0 && (o->curvature_points > 0 || o->scenario == BC_SCENARIO_PULL ||
                            o->elongation_points > 0))
        return bc_error(BC_ERR_INVALID, "a motion follows a pressure program: not with "
                                        "natural_curvature, elongation or the pull scenario");
    if (o->period > 0 && o->program != BC_PRESSURE_SINE)
        return bc_error(BC_ERR_INVALID, "period goes with the sine program");
    if ((o->node_force || o->load) && o->design && o->design->has_network)
        return bc_error(BC_ERR_INVALID, "node_force, load: the caller's loads act on a single "
                                        "rod, not on a network's branches");
    if (o->program == BC_PRESSURE_TABLE) {
        if (o->program_points < 1 || !o->program_time || !o->program_pressure)
            return bc_error(BC_ERR_INVALID, "program: the table needs at least one row (time, "
                                            "pressure)");
        for (int i = 0; i < o->program_points; i++) {
            if (!(o->program_time[i] >= 0 && o->program_time[i] <= 1e5) ||
                !(o->program_pressure[i] >= 0 && o->program_pressure[i] <= 1e8))
                return bc_error(BC_ERR_INVALID, "program: row %d: (%g s, %g Pa): need 0 <= t <= "
                                                "1e+05 s and 0 <= P <= 1e+08 Pa",
                                i + 1, o->program_time[i], o->program_pressure[i]);
            if (i > 0 && !(o->program_time[i] > o->program_time[i - 1]))
                return bc_error(BC_ERR_INVALID, "program: row %d: the times must increase", i + 1);
        }
    }
    return bc_section_setup_check(&o->section);
}

/* The rod's properties: from the section, or as given. */
static int make_setup(const bc_exp_rod_def *o, const bc_design *d, const bc_bend_input *in,
                      const bc_section *sec, bc_rod_setup *rs)
{
    const bc_material *m = &d->cast.material;
    double G = in->shear_modulus;
    memset(rs, 0, sizeof *rs);
    rs->scenario = o->scenario;
    rs->length = o->length;
    rs->segments = o->segments;
    rs->tube_radius = in->radius;
    rs->mass = isnan(o->mass) ? 0 : o->mass;
    rs->gravity = d->cast.gravity;
    rs->planar = o->planar;
    rs->node_force = o->node_force;
    rs->load = o->load;
    rs->load_context = o->load_context;
    rs->gravity_on = o->gravity || hanging(o->scenario);
    rs->bend_angle = !isnan(o->bend_angle)                ? o->bend_angle
                     : hanging(o->scenario) && !o->planar ? k_hanging_imperfection
                                                          : 0;
    if (!isnan(o->bending_stiffness)) {
        rs->bending_stiffness = rs->bending_stiffness_out = o->bending_stiffness;
        rs->twist_stiffness = NAN;
    } else {
        rs->bending_stiffness = bc_section_bending_stiffness(sec, G);
        rs->bending_stiffness_out = 3 * G * sec->second_moment_y;
        rs->twist_stiffness = G * (sec->second_moment + sec->second_moment_y);
    }
    rs->stretch_stiffness = rs->shear_stiffness = NAN;
    switch (o->stretch) {
    case BC_STRETCH_ELASTOMER: /* incompressible: E = 3 G over the solid wall */
        rs->stretch_stiffness = 3 * G * sec->solid_area;
        rs->shear_stiffness = G * sec->solid_area;
        break;
    case BC_STRETCH_INEXTENSIBLE:
        rs->stretch_stiffness = 1e9 * rs->bending_stiffness_out / (o->length * o->length);
        break;
    case BC_STRETCH_GIVEN:
        rs->stretch_stiffness = o->stretch_stiffness;
        break;
    default:
        break;
    }
    if (!isnan(o->weight_per_length))
        rs->weight_per_length = o->weight_per_length;
    else
        rs->weight_per_length =
            rs->gravity *
            (m->density * sec->solid_area - o->liquid_density * (sec->solid_area + sec->void_area));
    if (!(rs->bending_stiffness > 0) || !(rs->bending_stiffness_out > 0) ||
        !isfinite(rs->weight_per_length))
        return bc_error(BC_ERR_INVALID,
                        "the section gives B = %g N m^2 (out of plane %g N m^2), w = %g N/m: "
                        "B must be > 0 and w finite",
                        rs->bending_stiffness, rs->bending_stiffness_out, rs->weight_per_length);
    if (hanging(o->scenario) && !(2 * PI * rs->tube_radius < o->length))
        return bc_error(BC_ERR_INVALID,
                        "length = %g mm: the hanging scenarios (self-contact of the tube of "
                        "radius %g mm) need L > 2 pi R = %g mm",
                        o->length * 1e3, rs->tube_radius * 1e3, 2 * PI * rs->tube_radius * 1e3);
    return BC_OK;
}

/* A design's mold: the scenarios it runs with, and the rod's length from it; *mold is kept
 * for mold_setup (the caller destroys it). */
static int mold_length(bc_exp_rod_def *o, const bc_design *d, bc_mold **mold)
{
    if (o->scenario != BC_SCENARIO_FREE)
        return bc_error(BC_ERR_INVALID,
                        "the design has a mold: a curved or turned actuator runs with the free "
                        "scenario (%s assumes a straight tube)",
                        bc_scenario_name(o->scenario));
    if (o->planar)
        return bc_error(BC_ERR_INVALID, "planar: the rod of a mold is three-dimensional");
    bc_mold_def md = bc_design_mold((bc_design *)d);
    int s = bc_mold_create(&md, mold);
    if (s)
        return s;
    double L = bc_mold_length(*mold);
    if (!isnan(o->length) && fabs(o->length - L) > 1e-9 * L)
        return bc_error(BC_ERR_INVALID,
                        "length = %g mm: the design's mold sets the length, %g mm (leave the "
                        "length out)",
                        o->length * 1e3, L * 1e3);
    o->length = L;
    return BC_OK;
}

/* The rod's start frame, natural strain and the direction of its weight from the mold. */
static int mold_setup(const bc_design *dsg, const bc_mold *m, bc_rod_setup *rs, double **strain)
{
    bc_mold_def md = bc_design_mold((bc_design *)dsg);
    *strain = bc_malloc(sizeof(double) * 3 * ((size_t)rs->segments + 1));
    if (!*strain)
        return bc_error(BC_ERR_NOMEM, "out of memory for the mold's natural strain");
    bc_rod_def d = bc_rod_def_default();
    d.segments = rs->segments;
    int s = bc_mold_rod(m, &d, *strain);
    if (s)
        return s;
    rs->intrinsic = *strain;
    double un = sqrt(md.up[0] * md.up[0] + md.up[1] * md.up[1] + md.up[2] * md.up[2]);
    for (int i = 0; i < 3; i++) {
        rs->origin[i] = d.origin[i];
        rs->tangent[i] = d.tangent[i];
        rs->normal[i] = d.normal[i];
        rs->up[i] = md.up[i] / un;
    }
    return BC_OK;
}

/* Whether a mold's segments follow their own sections' curves (the energy model, the FEM):
 * else the scaling law's ratio, which does not depend on the pressure. */
static bool segments_own_curves(const bc_exp_rod_def *o)
{
    return (o->model == BC_BEND_ENERGY || o->model == BC_BEND_FEM) && o->curvature_points == 0;
}

/* The mold's segments with recipes of their own: each segment's cast section gives its
 * bending stiffness, its weight and its natural curvature relative to the design's own
 * recipe, as factors at the nodes (rod.h's profiles; the stiffness factor, the bend's, on
 * all three). The curvature's factor is the scaling law's ratio (exact for the law, whose
 * ratio does not depend on the pressure); under the energy model or the FEM each segment's
 * share of the nodes' cells is kept (*share) for its own curve (segment_curves). */
static int mold_segments(const bc_exp_rod_def *o, const bc_design *dsg, const bc_bend_input *in,
                         const bc_section *base, bc_rod_setup *rs, double **factors,
                         double **share)
{
    const bc_mold_design *dm = &dsg->mold;
    if (dm->nsegments == 0)
        return BC_OK;
    if (o->section.kind != BC_SECTION_CAST || !isnan(o->section.h_f_target))
        return bc_error(BC_ERR_INVALID, "the mold's segments have recipes of their own: they go "
                                        "with the cast section only (not hf, a uniform or a "
                                        "measured section)");
    int n1 = rs->segments + 1;
    *factors = bc_malloc(sizeof(double) * 5 * (size_t)n1);
    if (!*factors)
        return bc_error(BC_ERR_NOMEM, "out of memory for the mold's segments");
    double *kf = *factors, *wf = kf + n1, *cf = wf + n1, *rf = cf + n1, *mf = rf + n1;
    for (int j = 0; j < 5 * n1; j++)
        kf[j] = 1;
    if (segments_own_curves(o)) {
        *share = bc_calloc((size_t)dm->nsegments * (size_t)n1, sizeof(double));
        if (!*share)
            return bc_error(BC_ERR_NOMEM, "out of memory for the mold's segments");
    }
    const bc_material *m = &dsg->cast.material;
    /* the mass per length with the liquid's added mass, as make_dynamics takes it */
    double m0 =
        m->density * base->solid_area + o->liquid_density * (base->solid_area + base->void_area);
    double G = in->shear_modulus, pref = 1e4, k0;
    int s;
    if ((s = bc_scaling_curvature(&o->section.law, pref, in->radius, G, in->h_f, &k0, NULL)))
        return s;
    for (int q = 0; q < dm->nsegments; q++) {
        const bc_design_segment *sg = &dm->segments[q];
        bc_cast_def cd;
        bc_design_segment_cast(sg, &dsg->cast, &cd);
        bc_section sec;
        double hf, kq;
        if ((s = bc_cast_section_of(&cd, &hf, &sec))) {
            char where[48];
            snprintf(where, sizeof where, "mold.segments[%d]: ", q);
            return bc_error_context(s, where);
        }
        double B = isnan(o->bending_stiffness) ? bc_section_bending_stiffness(&sec, G)
                                               : rs->bending_stiffness;
        double w = !isnan(o->weight_per_length)
                       ? rs->weight_per_length
                       : rs->gravity * (m->density * sec.solid_area -
                                        o->liquid_density * (sec.solid_area + sec.void_area));
        if ((s = bc_scaling_curvature(&o->section.law, pref, cd.radius, G, hf, &kq, NULL)))
            return s;
        double fk = kq / k0, fb = B / rs->bending_stiffness, fr = cd.radius / in->radius;
        double fm =
            (m->density * sec.solid_area + o->liquid_density * (sec.solid_area + sec.void_area)) /
            m0;
        double fw = rs->weight_per_length != 0 ? w / rs->weight_per_length : 1;
        /* each node takes the mean over its cell [s - h/2, s + h/2] (the ends' halves): a
         * segment boundary on a node splits it, so the rod's integral of each factor is exact */
        double h = rs->length / rs->segments;
        for (int j = 0; j < n1; j++) {
            double a = fmax(0, (j - 0.5) * h), b = fmin(rs->length, (j + 0.5) * h);
            double in_seg = fmax(0, fmin(b, sg->to) - fmax(a, sg->from)) / (b - a);
            kf[j] += in_seg * (fb - 1);
            wf[j] += in_seg * (fw - 1);
            cf[j] += in_seg * (fk - 1);
            rf[j] += in_seg * (fr - 1);
            mf[j] += in_seg * (fm - 1);
            if (*share)
                (*share)[q * n1 + j] = in_seg;
        }
        rs->seg_from[q] = sg->from;
        rs->seg_to[q] = sg->to;
        rs->seg_h_f[q] = hf;
        rs->seg_B[q] = B;
        rs->seg_w[q] = w;
        rs->seg_radius[q] = cd.radius;
        rs->seg_kappa_factor[q] = fk;
    }
    rs->nsegments = dm->nsegments;
    rs->stiffness_factor = kf;
    rs->weight_factor = wf;
    rs->curvature_factor = cf;
    rs->radius_factor = rf;
    rs->mass_factor = mf;
    return BC_OK;
}

/* The pressure in time, its ends from the pressure range (one value P: 0 to P). */
static void make_program(const bc_exp_rod_def *o, bc_pressure_program *g)
{
    memset(g, 0, sizeof *g);
    g->kind = o->program;
    g->duration = o->duration;
    /* the program's variable: the pressure, or the pump's volume ratio */
    bool vol = o->control == BC_CONTROL_VOLUME;
    g->p0 = vol ? o->volume_from : o->pressure_from;
    g->p1 = vol ? o->volume_to : o->pressure_to;
    g->period = o->period > 0 ? o->period : o->duration;
    if (g->kind == BC_PRESSURE_TABLE) {
        g->n = o->program_points;
        g->t = (double *)o->program_time;
        g->p = (double *)o->program_pressure;
        g->p0 = g->p1 = g->p[0];
        for (int i = 0; i < g->n; i++)
            g->p1 = fmax(g->p1, g->p[i]);
    }
}

/* Inertia and drag: the solid's mass and the liquid's added mass (the displaced liquid, a
 * cylinder's in normal motion) per length; slender-body drag (Gray & Hancock 1955) from the
 * liquid's viscosity. */
static bc_rod_dynamics make_dynamics(const bc_exp_rod_def *o, const bc_design *dsg,
                                     const bc_section *sec, const bc_rod_setup *rs, int frames)
{
    bc_rod_dynamics d = bc_rod_dynamics_default();
    double rho = dsg->cast.material.density;
    d.mass_per_length =
        rho * sec->solid_area + o->liquid_density * (sec->solid_area + sec->void_area);
    double lr = log(rs->length / rs->tube_radius);
    d.drag_normal = 4 * PI * o->viscosity / (lr + 0.5);
    d.drag_tangent = lr > 0.5 ? 2 * PI * o->viscosity / (lr - 0.5) : d.drag_normal;
    d.dt_max = o->duration / (frames - 1);
    d.dt_initial = fmin(1e-3 * o->duration, d.dt_max);
    d.dt_min = 1e-9 * o->duration;
    d.mass_profile = rs->mass_factor;
    d.integrator = o->integrator;
    d.tolerance = o->tolerance > 0 ? o->tolerance : NAN;
    return d;
}

/* The default pressures: up to where the scaling law gives the scenario's kappa_n L, at
 * most kappa_n R = 1 (the law's fitted range), and kappa_n R = 0.2 for the hanging rods,
 * whose coils (radius 1 / kappa_n) must hold the tube of radius R. */
static int default_pressures(const bc_exp_rod_def *o, const bc_bend_input *in, double *p1)
{
    static const double kl[] = {2 * PI, 3.65, 30, 10, 30};
    double k = kl[o->scenario] / o->length;
    double kr = o->scenario == BC_SCENARIO_FREE || o->scenario == BC_SCENARIO_BLOCK ? 1.0 : 0.2;
    if (k > kr / in->radius)
        k = kr / in->radius;
    if (o->model == BC_INFLATION_TABLE && in->table_points >= 2) {
        /* a measured curve: to that curvature, or to its last row */
        int n = in->table_points;
        *p1 = in->table_pressure[n - 1];
        for (int i = 1; i < n; i++)
            if (in->table_kappa[i] >= k) {
                double t = (k - in->table_kappa[i - 1]) /
                           (in->table_kappa[i] - in->table_kappa[i - 1]);
                *p1 = in->table_pressure[i - 1] +
                      t * (in->table_pressure[i] - in->table_pressure[i - 1]);
                break;
            }
        return BC_OK;
    }
    return bc_scaling_pressure(&o->section.law, k, in->radius, in->shear_modulus, in->h_f, p1,
                               NULL);
}

static double *linspace(double v0, double v1, int n)
{
    double *v = bc_calloc((size_t)(n > 0 ? n : 1), sizeof(double));
    if (v)
        bc_linspace(v0, v1, n, v);
    return v;
}

/* The scaling law's pressures past its fitted range (kappa_n R above fit_kappa_r_max, 1 by
 * default: the tube would bend tighter than its own radius, where the membrane balloons
 * instead) are left out; the range's end, kappa_n R = fit_kappa_r_max, takes the first one's
 * place, so the branch ends there. The values kept. */
static int within_fit(bc_exp_rod_result *r, double *p, double *k, int n)
{
    const bc_rod_curvature *c = &r->curvature;
    double kmax = c->law.fit_kappa_r_max / c->radius, pe = NAN;
    int in = 0;
    while (in < n && k[in] <= kmax * (1 + 1e-9))
        in++;
    if (in == n || !isfinite(kmax) ||
        bc_scaling_pressure(&c->law, kmax, c->radius, c->shear_modulus, c->h_f, &pe, NULL) ||
        !isfinite(pe)) {
        bc_clear_error();
        return n;
    }
    r->fit_dropped = n - in;
    r->fit_pressure_asked = p[n - 1];
    r->fit_kappa_asked = k[n - 1];
    if (in > 0 && k[in - 1] >= kmax * (1 - 1e-9))
        return in;
    k[in] = kmax;
    p[in] = pe;
    return in + 1;
}

/* The branch ended at the end of the scaling law's fitted range: the reason, then the run's
 * statistics. */
static int past_fit(bc_exp_rod_result *r)
{
    bc_scenario_run *run = &r->run;
    const bc_rod_curvature *c = &r->curvature;
    if (run->count == 0)
        return BC_OK;
    const bc_rod_point *last = &run->point[run->count - 1];
    double P = run->point_pressure ? run->point_pressure[run->count - 1] : NAN;
    const bc_rod_stats *st = &run->stats;
    snprintf(run->message, sizeof run->message,
             "%s scenario: at kappa_n R = %.4g (kappa_n = %.6g 1/m, P = %.4g kPa) the tube "
             "bends as tightly as the scaling law's fitted range goes (kappa R up to %g): past "
             "it the actuator would bend tighter than its own radius, and balloons instead; the "
             "%d pressure%s beyond, to P = %.4g kPa (kappa_n R = %.3g by the law), %s not "
             "traced; the branch is kept to there (%d point%s, the last: tip (%.6g, %.6g, %.6g) "
             "mm); solver: %d iterations, %d steps, %d rejected, %d folds, last residual %.3g, "
             "%.3g s",
             bc_scenario_name(r->def.scenario), last->kappa_n * c->radius, last->kappa_n, P / 1e3,
             c->law.fit_kappa_r_max, r->fit_dropped, r->fit_dropped > 1 ? "s" : "",
             r->fit_pressure_asked / 1e3, r->fit_kappa_asked * c->radius,
             r->fit_dropped > 1 ? "are" : "is", run->count, run->count > 1 ? "s" : "",
             last->tip[0] * 1e3, last->tip[1] * 1e3, last->tip[2] * 1e3, st->iterations, st->steps,
             st->rejected, st->folds, st->residual, st->time_s);
    run->physical_stop = 1;
    run->stop_value = last->param;
    return bc_error(BC_LIMIT_POINT, "%s", run->message);
}

/* The rod's segments resolve a coil while each turns by less than RESOLVED_TURN [rad]: the
 * bending measure of two frames (rod.h) is sin(theta) / h, which stops growing at theta =
 * pi / 2, past where a segment's turn theta and its supplement pi - theta cost the same. */
#define RESOLVED_TURN 1.5

/* Values of |kappa_n| h above RESOLVED_TURN are traced, but their coils are not resolved:
 * counted (r->unresolved, the largest in r->unresolved_kappa) and told in r->warning. */
static void check_resolution(bc_exp_rod_result *r, const double *k, int n)
{
    double kmax = RESOLVED_TURN * r->setup.segments / r->setup.length, worst = 0;
    for (int i = 0; i < n; i++)
        if (fabs(k[i]) > kmax * (1 + 1e-9)) {
            r->unresolved++;
            worst = fmax(worst, fabs(k[i]));
        }
    if (r->unresolved == 0)
        return;
    r->unresolved_kappa = worst;
    size_t used = strlen(r->warning);
    double L = r->setup.length, h = L / r->setup.segments;
    snprintf(r->warning + used, sizeof r->warning - used,
             "%s%d value%s of kappa_n, to %.4g 1/m, turn%s a segment (h = %.3g mm) by more than "
             "%.2g rad (%.2g): the %d segments do not resolve those coils; N >= %.0f segments "
             "(--nodes) would",
             used ? "; " : "", r->unresolved, r->unresolved > 1 ? "s" : "", worst,
             r->unresolved > 1 ? "" : "s", 1e3 * h, RESOLVED_TURN, worst * h, r->setup.segments,
             ceil(4 * worst * L));
}

/* The values to trace: kappa_n of the pressures (or as given), or the elongations. */
/* kappa_n(x) tabulated up to x_max with the n values x among its rows, then kappa_n at each
 * (k) and, under volume control, the pump's pressure there (p, may be NULL): *kept the values
 * before the first the model's curve does not reach. */
static int tabulate(bc_rod_curvature *curv, const bc_bend_input *in, unsigned model,
                    const double *x, int n, double x_max, double *k, double *p, int *kept)
{
    int s = bc_rod_curvature_build(curv, in, model, x_max, x, n);
    *kept = 0;
    for (int i = 0; s == BC_OK && i < n; i++) {
        if (bc_rod_curvature_at(curv, x[i], &k[i]) != BC_OK)
            break;
        if (p)
            p[i] = bc_rod_curvature_program_pressure(curv, x[i]);
        ++*kept;
    }
    return s;
}

/* ---- a mold's segments on their own curves ---------------------------------------------- */

/* y at x along the table's rows (xs increasing), continued past its ends by its end
 * intervals: the continuation's predictor and differences may step a little beyond. */
static double table_continued(const double *xs, const double *ys, int n, double x)
{
    if (n < 2)
        return n == 1 ? ys[0] : 0;
    int i = 1;
    while (i < n - 1 && x > xs[i])
        i++;
    if (!(xs[i] > xs[i - 1]))
        return ys[i];
    double t = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
    return ys[i - 1] + t * (ys[i] - ys[i - 1]);
}

/* Node j's natural curvature at the base section's kappa_n: the base's curve gives the
 * pressure the sections share (one air channel), each segment's own curve its kappa_n
 * there, weighted by the segment's share of the node's cell. */
static double segment_curvature_of(void *context, int node, double kappa_n)
{
    const bc_exp_rod_result *r = context;
    const bc_rod_curvature *b = &r->curvature;
    int n1 = r->setup.segments + 1;
    double p = NAN, k = kappa_n;
    for (int q = 0; q < r->setup.nsegments; q++) {
        double w = r->segment_share[q * n1 + node];
        if (w == 0)
            continue;
        if (isnan(p))
            p = table_continued(b->k, b->p, b->n, kappa_n);
        const bc_rod_curvature *c = &r->segment_curvature[q];
        k += w * (table_continued(c->p, c->k, c->n, p) - kappa_n);
    }
    return k;
}

/* Each segment's kappa_n(P) by the run's model up to p_max, exact at the pressures p (n, the
 * values traced): the values past the first pressure a segment does not reach under
 * pressure control (its limit point, where it would balloon or snap) are cut, *n lowered
 * and the warning told; setup.curvature_of set. */
static int segment_curves(bc_exp_rod_result *r, const double *p, int *n, double p_max)
{
    const bc_exp_rod_def *o = &r->def;
    const bc_design *d = r->design;
    const bc_mold_design *dm = &d->mold;
    if (!r->curvature.monotone || r->curvature.n < 2)
        return bc_error(BC_ERR_NO_CONVERGENCE,
                        "the %s model's kappa_n of the base section does not rise with the "
                        "pressure: the mold's segments cannot share its pressure",
                        bc_bend_model_name(o->model));
    int s = BC_OK, cut = *n, cut_q = -1;
    for (int q = 0; q < dm->nsegments && s == BC_OK; q++) {
        bc_cast_def cd;
        bc_design_segment_cast(&dm->segments[q], &d->cast, &cd);
        bc_bend_input in;
        if ((s = bc_bend_input_build(&o->section, &cd, &in)) == BC_OK) {
            in.control = BC_CONTROL_PRESSURE;
            s = bc_rod_curvature_build(&r->segment_curvature[q], &in, o->model, p_max, p, *n);
        }
        bc_bend_input_free(&in);
        if (s) {
            char where[48];
            snprintf(where, sizeof where, "mold.segments[%d]: ", q);
            return bc_error_context(s, where);
        }
        const bc_rod_curvature *c = &r->segment_curvature[q];
        /* the pressures the segment's own branch reaches before its limit point */
        double reach = c->has_limit ? c->limit_pressure : c->p[c->n - 1];
        for (int i = 0; i < cut; i++)
            if (p[i] > reach) {
                cut = i;
                cut_q = q;
                break;
            }
    }
    if (cut_q >= 0) {
        const bc_rod_curvature *c = &r->segment_curvature[cut_q];
        size_t used = strlen(r->warning);
        snprintf(r->warning + used, sizeof r->warning - used,
                 "%sthe mold's segment %d (from %.6g to %.6g mm) %s at P = %.6g kPa under the %s "
                 "model: %d of the %d values are traced",
                 used ? "; " : "", cut_q + 1, dm->segments[cut_q].from * 1e3,
                 dm->segments[cut_q].to * 1e3,
                 c->has_limit ? "reaches its pressure limit point" : "ends its curve",
                 (c->has_limit ? c->limit_pressure : c->p[c->n - 1]) / 1e3,
                 bc_bend_model_name(o->model), cut, *n);
        *n = cut;
    }
    r->setup.curvature_of = segment_curvature_of;
    r->setup.curvature_context = r;
    /* what each segment gives at the last value traced, as its factor on kappa_n */
    if (*n > 0)
        for (int q = 0; q < dm->nsegments; q++) {
            double kb = table_continued(r->curvature.p, r->curvature.k, r->curvature.n, p[*n - 1]);
            double kq = table_continued(r->segment_curvature[q].p, r->segment_curvature[q].k,
                                        r->segment_curvature[q].n, p[*n - 1]);
            if (kb != 0)
                r->setup.seg_kappa_factor[q] = kq / kb;
        }
    return BC_OK;
}

static int parameter_values(bc_exp_rod_result *r)
{
    bc_exp_rod_def *o = &r->def;
    const bc_bend_input *in = &r->input;
    bc_rod_curvature *curv = &r->curvature;
    bc_scenario_run *run = &r->run;
    run->pull_pressure = NAN;
    run->pull_kappa = NAN;
    double *k = NULL, *p = NULL;
    int n = 0, s;
    if (o->curvature_points > 0) {
        n = o->curvature_points;
        k = linspace(o->curvature_from, o->curvature_to, n);
    } else if (o->control == BC_CONTROL_VOLUME) {
        /* the pump's volumes: kappa_n and the pump's pressure at each */
        if (o->volume_points == 0) {
            o->volume_from = o->scenario == BC_SCENARIO_PULL ? 2 : 1;
            o->volume_to = o->scenario == BC_SCENARIO_PULL ? 2 : 3;
            o->volume_points = o->scenario == BC_SCENARIO_PULL ? 1 : 41;
        }
        n = o->volume_points;
        double *v = linspace(o->volume_from, o->volume_to, n);
        k = bc_malloc(sizeof(double) * (size_t)n);
        p = bc_malloc(sizeof(double) * (size_t)n);
        if (!v || !k || !p) {
            bc_free(v);
            bc_free(k);
            bc_free(p);
            return bc_error(BC_ERR_NOMEM, "out of memory for %d volumes", n);
        }
        int kept = 0;
        s = tabulate(curv, in, o->model, v, n, o->volume_to, k, p, &kept);
        if (s == BC_OK && kept == 0)
            s = bc_error(BC_ERR_NO_CONVERGENCE, "the %s model has no equilibrium at V/V0 = %g",
                         bc_bend_model_name(o->model), v[0]);
        else if (s == BC_OK && kept < n)
            snprintf(r->warning, sizeof r->warning,
                     "the %s model's branch ends at V/V0 = %g: %d of the %d volumes are traced",
                     bc_bend_model_name(o->model), v[kept - 1], kept, n);
        bc_free(v);
        if (s) {
            bc_free(p);
            bc_free(k);
            return s;
        }
        n = kept;
    } else {
        if (o->pressure_points == 0) {
            if ((s = default_pressures(o, in, &o->pressure_to)))
                return s;
            o->pressure_from = o->scenario == BC_SCENARIO_PULL ? o->pressure_to : 0;
            o->pressure_points = o->scenario == BC_SCENARIO_PULL ? 1 : 41;
        }
        n = o->pressure_points;
        p = linspace(o->pressure_from, o->pressure_to, n);
        k = bc_malloc(sizeof(double) * (size_t)n);
        if (!p || !k) {
            bc_free(p);
            bc_free(k);
            return bc_error(BC_ERR_NOMEM, "out of memory for %d pressures", n);
        }
        int kept = 0;
        s = tabulate(curv, in, o->model, p, n, o->pressure_to, k, NULL, &kept);
        const char *mn = bc_bend_model_name(o->model);
        if (s == BC_OK && kept < n) {
            if (kept == 0)
                s = bc_error(BC_ERR_NO_CONVERGENCE,
                             "the %s model has no equilibrium at P = %g kPa%s%.6g kPa): the rod "
                             "cannot be inflated there",
                             mn, p[0] / 1e3,
                             curv->has_limit ? " (its pressure limit point is at P = "
                                             : " (its curve stops at P = ",
                             (curv->has_limit ? curv->limit_pressure
                              : curv->n       ? curv->p[curv->n - 1]
                                              : 0) /
                                 1e3);
            else if (curv->has_limit)
                snprintf(r->warning, sizeof r->warning,
                         "the %s model reaches a pressure limit point at P = %.6g kPa: %d of the "
                         "%d pressures are traced (to P = %.6g kPa)",
                         mn, curv->limit_pressure / 1e3, kept, n, p[kept - 1] / 1e3);
            else
                snprintf(r->warning, sizeof r->warning,
                         "the %s model's curve ends at P = %.6g kPa: %d of the %d pressures are "
                         "traced",
                         mn, curv->p[curv->n - 1] / 1e3, kept, n);
        }
        if (s) {
            bc_free(p);
            bc_free(k);
            return s;
        }
        n = kept;
        if (o->model == BC_BEND_SCALING && o->control == BC_CONTROL_PRESSURE &&
            !r->design->has_network)
            n = within_fit(r, p, k, n);
    }
    if (!k)
        return bc_error(BC_ERR_NOMEM, "out of memory for %d values", n);
    if (r->segment_share && p) {
        /* the pressures they share reach up to the base's (the pump's, past its maximum) */
        double p_max = 0;
        for (int i = 0; i < curv->n; i++)
            p_max = fmax(p_max, curv->p[i]);
        if ((s = segment_curves(r, p, &n, fmin(p_max, o->control == BC_CONTROL_VOLUME
                                                            ? p_max
                                                            : o->pressure_to)))) {
            bc_free(p);
            bc_free(k);
            return s;
        }
        if (n == 0) {
            bc_free(p);
            bc_free(k);
            return bc_error(BC_ERR_NO_CONVERGENCE, "%s", r->warning);
        }
    }
    if (!r->design->has_network)
        check_resolution(r, k, n);
    if (o->scenario == BC_SCENARIO_PULL) {
        run->pull_kappa = k[0];
        run->pull_pressure = p ? p[0] : NAN;
        bc_free(k);
        bc_free(p);
        run->n = o->elongation_points; /* 0: the default, set once it hangs */
        run->value = o->elongation_points
                         ? linspace(o->elongation_from, o->elongation_to, o->elongation_points)
                         : NULL;
        if (o->elongation_points && !run->value)
            return bc_error(BC_ERR_NOMEM, "out of memory for the elongations");
        run->pressure = NULL;
        return BC_OK;
    }
    /* a model's kappa_n that turns back (on the far branch past a snap-through, the
     * ballooning membrane can straighten the tube): traced up to there */
    if (o->curvature_points == 0)
        for (int i = 1; i < n; i++)
            if (!(k[i] > k[i - 1])) {
                snprintf(r->warning, sizeof r->warning,
                         "kappa_n of the %s model turns back at %s = %.6g%s (%.6g then %.6g "
                         "1/m): %d of the %d values are traced",
                         bc_bend_model_name(o->model),
                         o->control == BC_CONTROL_VOLUME ? "V/V0" : "P",
                         o->control == BC_CONTROL_VOLUME
                             ? bc_rod_curvature_volume(curv, k[i - 1])
                             : p[i] / 1e3,
                         o->control == BC_CONTROL_VOLUME ? "" : " kPa", k[i - 1], k[i], i, n);
                n = i;
                break;
            }
    run->n = n;
    run->value = k;
    run->pressure = p;
    for (int i = 1; i < n; i++)
        if (!((k[i] - k[i - 1]) * (k[n - 1] - k[0]) > 0))
            return bc_error(o->curvature_points > 0 ? BC_ERR_INVALID : BC_ERR_NO_CONVERGENCE,
                            "kappa_n is not strictly monotone over the sweep (%g then %g 1/m at "
                            "points %d and %d): the continuation follows a monotone parameter",
                            k[i - 1], k[i], i, i + 1);
    return BC_OK;
}

/* A motion's pressures, from_from:to[:frames] (one value P: 0 to P), by default up to the
 * scenario's; 41 frames unless given. */
static int motion_frames(bc_exp_rod_result *r, int *frames)
{
    bc_exp_rod_def *o = &r->def;
    if (!isnan(o->surface_at) && !(o->surface_at <= o->duration))
        return bc_error(BC_ERR_INVALID, "surface_at = %g s: must be within the motion, 0 to %g s",
                        o->surface_at, o->duration);
    int s;
    if (o->control == BC_CONTROL_VOLUME) {
        if (o->volume_points == 0) {
            o->volume_from = 1;
            o->volume_to = 3;
            o->volume_points = 41;
        } else if (o->volume_points == 1) { /* one volume: from rest to it */
            o->volume_to = o->volume_from;
            o->volume_from = 1;
            o->volume_points = 41;
        }
        *frames = o->volume_points;
        return BC_OK;
    }
    if (o->pressure_points == 0) {
        if ((s = default_pressures(o, &r->input, &o->pressure_to)))
            return s;
        o->pressure_from = 0;
        o->pressure_points = 41;
    } else if (o->pressure_points == 1) { /* one pressure: from 0 to it */
        o->pressure_to = o->pressure_from;
        o->pressure_from = 0;
        o->pressure_points = 41;
    }
    *frames = o->pressure_points;
    return BC_OK;
}

static void fill_report(bc_exp_rod_result *r)
{
    const bc_exp_rod_def *o = &r->def;
    bool given = o->curvature_points > 0;
    r->model = given && r->kind == BC_EXP_ROD_STATICS ? "given" : bc_bend_model_name(o->model);
    r->flags = r->input.flags | (given ? 0u : r->curvature.flags);
    bc_rod_report rep = {&r->setup,
                         &r->run,
                         &r->input,
                         &r->section,
                         r->model,
                         !isnan(o->bending_stiffness),
                         !isnan(o->weight_per_length),
                         given && r->kind == BC_EXP_ROD_STATICS,
                         o->liquid_density,
                         r->flags,
                         given ? NULL : &r->curvature};
    r->report = rep;
    r->network.flags = r->flags;
}

/* A motion's frames, its pressure program, kappa_n(P) tabulated over the program's range and
 * the inertia and drag: what a rod's and a network's motion share. */
static int motion_prepare(bc_exp_rod_result *r, const bc_design *d, bc_pressure_program *g,
                          bc_rod_dynamics *dy, int *frames)
{
    const bc_exp_rod_def *o = &r->def;
    int s = motion_frames(r, frames);
    if (s)
        return s;
    make_program(o, g);
    double want[2] = {fmin(g->p0, g->p1), fmax(g->p0, g->p1)};
    s = bc_rod_curvature_build(&r->curvature, &r->input, o->model, want[1], want,
                               want[0] < want[1] ? 2 : 1);
    *dy = make_dynamics(o, d, &r->section, &r->setup, *frames);
    if (s == BC_OK && r->segment_share) {
        /* the segments over the pressures the program reaches (the pump's, by volume) */
        double pr[2] = {INFINITY, 0};
        for (int i = 0; i < r->curvature.n; i++) {
            pr[0] = fmin(pr[0], r->curvature.p[i]);
            pr[1] = fmax(pr[1], r->curvature.p[i]);
        }
        if (o->control != BC_CONTROL_VOLUME) {
            pr[0] = want[0];
            pr[1] = want[1];
        }
        int n = pr[0] < pr[1] ? 2 : 1, asked = n;
        if (n == 1)
            pr[0] = pr[1];
        size_t used = strlen(r->warning);
        if ((s = segment_curves(r, pr, &n, pr[1])) == BC_OK && n < asked) {
            const bc_mold_design *dm = &d->mold;
            int q = 0;
            while (q < dm->nsegments - 1 && !(r->segment_curvature[q].has_limit &&
                                               r->segment_curvature[q].limit_pressure < pr[1]))
                q++;
            const bc_rod_curvature *c = &r->segment_curvature[q];
            s = bc_error(BC_ERR_INVALID,
                         "the program's pressures reach %.6g kPa, past where the mold's segment "
                         "%d (from %.6g to %.6g mm) can be inflated under the %s model (%s at "
                         "%.6g kPa): lower the program's pressure",
                         pr[1] / 1e3, q + 1, dm->segments[q].from * 1e3, dm->segments[q].to * 1e3,
                         bc_bend_model_name(o->model),
                         c->has_limit ? "its pressure limit point" : "the end of its curve",
                         (c->has_limit ? c->limit_pressure : c->p[c->n - 1]) / 1e3);
            r->warning[used] = '\0';
        }
    }
    return s;
}

/* The frame whose surface is drawn, when surface_at chooses one. */
static void surface_frame(const bc_exp_rod_def *o, int frames, int *chosen, int *frame)
{
    if (isnan(o->surface_at))
        return;
    *chosen = 1;
    *frame = (int)lround(o->surface_at / o->duration * (frames - 1));
}

/* The network's values, or its motion. */
static int run_network(bc_exp_rod_result *r, const bc_design *d, const bc_observer *obs)
{
    bc_exp_rod_def *o = &r->def;
    if (o->scenario != BC_SCENARIO_FREE || d->has_mold || o->planar)
        return bc_error(BC_ERR_INVALID, "the design has a network: branched actuators run with "
                                        "the free scenario, in 3D, without a mold");
    int s;
    if (o->duration > 0) {
        r->kind = BC_EXP_ROD_NETWORK_MOTION;
        int frames = 0;
        bc_pressure_program g;
        bc_rod_dynamics dy;
        if ((s = motion_prepare(r, d, &g, &dy, &frames)) && frames == 0)
            return s;
        /* the amplitude over the last period of a sine, else over the whole motion */
        double window = g.kind == BC_PRESSURE_SINE ? fmin(g.period, o->duration) : o->duration;
        if (s == BC_OK)
            s = bc_network_run_motion(&r->setup, d, &r->curvature, &g, &dy, frames, window, obs,
                                      &r->network);
        surface_frame(o, frames, &r->network.surface_chosen, &r->network.surface_frame);
        return s;
    }
    r->kind = BC_EXP_ROD_NETWORK;
    if ((s = parameter_values(r)))
        return s;
    return bc_network_run_values(&r->setup, d, r->run.value,
                                 o->curvature_points > 0 ? NULL : r->run.pressure, r->run.n, obs,
                                 &r->network);
}

/* The rod's motion under the pressure program (the observer is the run's). */
static int run_motion(bc_exp_rod_result *r, const bc_design *d)
{
    r->kind = BC_EXP_ROD_MOTION;
    int frames = 0;
    bc_pressure_program g;
    bc_rod_dynamics dy;
    int s = motion_prepare(r, d, &g, &dy, &frames);
    if (s && frames == 0)
        return s;
    if (s == BC_OK)
        s = bc_scenario_motion_run(&r->setup, &r->curvature, &g, &dy, frames, &r->motion, &r->run);
    surface_frame(&r->def, frames, &r->run.surface_chosen, &r->run.surface_frame);
    return s;
}

void bc_exp_rod_destroy(bc_exp_rod_result *r)
{
    if (!r)
        return;
    bc_network_run_free(&r->network);
    bc_scenario_motion_free(&r->motion);
    bc_scenario_run_free(&r->run);
    bc_rod_curvature_free(&r->curvature);
    bc_bend_input_free(&r->input);
    bc_free(r->mold_strain);
    bc_free(r->segment_factors);
    bc_free(r->segment_share);
    for (int q = 0; q < BC_DESIGN_MAX_SEGMENTS; q++)
        bc_rod_curvature_free(&r->segment_curvature[q]);
    bc_free(r->design);
    bc_free(r);
}

/* Whether a status leaves a result worth returning: the run went through, or stopped on
 * the way with what it had computed. */
static bool keeps_result(int s)
{
    return s == BC_OK || s == BC_LIMIT_POINT || s == BC_CANCELLED || s == BC_ERR_NO_CONVERGENCE ||
           s == BC_ERR_SINGULAR;
}

int bc_exp_rod_run(const bc_exp_rod_def *def, const bc_observer *obs, bc_exp_rod_result **out)
{
    if (!out)
        return bc_error(BC_ERR_INVALID, "rod: the result's address is NULL");
    *out = NULL;
    if (!def)
        return bc_error(BC_ERR_INVALID, "rod: the definition is NULL");
    int s = check(def);
    if (s)
        return s;
    bc_exp_rod_result *r = bc_calloc(1, sizeof *r);
    bc_design *copy = bc_malloc(sizeof *copy);
    if (!r || !copy) {
        bc_free(r);
        bc_free(copy);
        return bc_error(BC_ERR_NOMEM, "rod: out of memory");
    }
    if (def->design)
        *copy = *def->design;
    else
        bc_design_init(copy);
    const bc_design *d = copy;
    r->design = copy;
    r->def = *def;
    r->def.design = copy;
    bc_exp_rod_def *o = &r->def;
    /* the design's fitted law and model where the definition keeps the defaults */
    bc_section_setup_from_design(&o->section, &o->model, d);
    /* the design's pump, where the definition chose no control and asks no pressure */
    if (!o->control_given && o->control == BC_CONTROL_PRESSURE && d->has_inflation &&
        d->inflation.control && o->pressure_points == 0 && o->curvature_points == 0) {
        o->control = BC_CONTROL_VOLUME;
        if (o->volume_points == 0 && isfinite(d->inflation.volume_from)) {
            o->volume_from = d->inflation.volume_from;
            o->volume_to = d->inflation.volume_to;
            o->volume_points = o->scenario == BC_SCENARIO_PULL ? 1 : 41;
            if (o->scenario == BC_SCENARIO_PULL)
                o->volume_from = o->volume_to;
        }
    }
    if (o->mode < 0)
        o->mode = hanging(o->scenario) ? BC_ROD_MODE_SWEEP : BC_ROD_MODE_TRACE;
    bc_mold *mold = NULL;
    s = bc_bend_input_build(&o->section, &d->cast, &r->input);
    r->input.control = o->control;
    if (!s && o->control == BC_CONTROL_VOLUME && o->model != BC_BEND_ENERGY &&
        o->model != BC_BEND_FEM)
        s = bc_error(BC_ERR_INVALID, "--control volume: the %s gives kappa(P) and no volume: "
                                     "drive the energy model or the FEM (--model fem)",
                     o->model == BC_INFLATION_TABLE ? "measured table" : "scaling law (Eq. 3)");
    if (!s && o->model == BC_INFLATION_TABLE) {
        if (d->inflation.table_points < 2)
            s = bc_error(BC_ERR_INVALID, "model table: the design's \"inflation\" has no "
                                         "measured kappa(P) table (\"table\": \"@kappa.csv\")");
        r->input.table_points = d->inflation.table_points;
        r->input.table_pressure = d->inflation.table_pressure;
        r->input.table_kappa = d->inflation.table_kappa;
    }
    if (!s)
        s = bc_bend_input_section(&o->section, &r->input, &r->section);
    if (!s && d->has_mold)
        s = mold_length(o, d, &mold);
    if (!s && isnan(o->length))
        o->length = 0.1;
    if (!s)
        s = make_setup(o, d, &r->input, &r->section, &r->setup);
    if (!s && mold)
        s = mold_setup(d, mold, &r->setup, &r->mold_strain);
    bc_mold_destroy(mold);
    if (!s && d->has_mold)
        s = mold_segments(o, d, &r->input, &r->section, &r->setup, &r->segment_factors,
                          &r->segment_share);
    if (s) {
        bc_exp_rod_destroy(r);
        return s;
    }
    r->run.mode = o->mode;
    r->run.observer = obs;
    if (d->has_network) {
        s = run_network(r, d, obs);
    } else if (o->duration > 0) {
        s = run_motion(r, d);
    } else {
        r->kind = BC_EXP_ROD_STATICS;
        s = parameter_values(r);
        if (s == BC_OK)
            s = bc_scenario_trace(&r->setup, o->curvature_points > 0 ? NULL : &r->curvature,
                                  o->shapes, &r->run);
        if (s == BC_OK && r->fit_dropped > 0)
            s = past_fit(r);
        /* a stop asked at the last equilibrium leaves nothing undone: BC_OK, as a motion */
    }
    /* A branch that ended at a physical limit is a result, as a model's curve cut at its
     * limit point is: BC_OK, the reason in the warning (the solver's statistics in
     * run.message after it, and in run.stats), run.physical_stop set. */
    if (s == BC_LIMIT_POINT && r->run.physical_stop) {
        const char *m = r->run.message, *cut = strstr(m, "; solver:");
        int len = cut ? (int)(cut - m) : (int)strlen(m);
        size_t used = strlen(r->warning);
        snprintf(r->warning + used, sizeof r->warning - used, "%s%.*s", used ? "; " : "", len, m);
        bc_clear_error();
        s = BC_OK;
    }
    /* a mold's segments of other recipes under a measured table (the base section's) take
     * kappa_n in the scaling law's ratio to the base section's; the energy model and the FEM
     * give each segment its own curve (segment_curves). Under volume control the pump's
     * V / V0 is the base section's, the segments at the pressure it gives. */
    if (s == BC_OK && r->segment_share && o->control == BC_CONTROL_VOLUME) {
        size_t used = strlen(r->warning);
        snprintf(r->warning + used, sizeof r->warning - used,
                 "%sthe volume program's V/V0 is the base section's: the mold's segments of "
                 "other recipes are inflated at the pressure it gives",
                 used ? "; " : "");
    }
    if (s == BC_OK && r->setup.nsegments > 0 && o->model != BC_BEND_SCALING &&
        !r->segment_share) {
        size_t used = strlen(r->warning);
        snprintf(r->warning + used, sizeof r->warning - used,
                 "%sthe mold's segments of other recipes take kappa_n in the scaling law's ratio "
                 "to the base section's: the %s model's own curve drives the base section only",
                 used ? "; " : "", bc_bend_model_name(o->model));
    }
    fill_report(r);
    r->status = s;
    if (!keeps_result(s)) {
        bc_exp_rod_destroy(r);
        return s;
    }
    if (s && !r->run.message[0])
        snprintf(r->run.message, sizeof r->run.message, "%s", bc_last_error());
    *out = r;
    return s;
}
