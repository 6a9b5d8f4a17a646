/* The rod experiment's serialisation (exp_rod.h): rod.json and rod.csv of the traced branch,
 * motion.json and motion.csv of a motion's frames, network.json and network.csv of a
 * design's branched actuator; the observables' columns, which the command line's table and
 * plots read too. */
#include "io/result_rod.h"

#include "core/core.h"
#include "io/result_json.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- the observables ------------------------------------------------------------------- */

typedef double (*getter)(const bc_rod_report *r, const bc_rod_point *p, double pressure);

static double get_pressure(const bc_rod_report *r, const bc_rod_point *p, double pressure)
{
    (void)r;
    (void)p;
    return pressure;
}
static double get_kappa(const bc_rod_report *r, const bc_rod_point *p, double pressure)
{
    (void)r;
    (void)pressure;
    return p->kappa_n;
}
static double get_elongation(const bc_rod_report *r, const bc_rod_point *p, double pressure)
{
    (void)r;
    (void)pressure;
    return p->param;
}
static double get_tip_x(const bc_rod_report *r, const bc_rod_point *p, double pressure)
{
    (void)r;
    (void)pressure;
    return p->tip[0];
}
static double get_tip_y(const bc_rod_report *r, const bc_rod_point *p, double pressure)
{
    (void)r;
    (void)pressure;
    return p->tip[1];
}
static double get_tip_z(const bc_rod_report *r, const bc_rod_point *p, double pressure)
{
    (void)r;
    (void)pressure;
    return p->tip[2];
}
static double get_tip_angle(const bc_rod_report *r, const bc_rod_point *p, double pressure)
{
    (void)r;
    (void)pressure;
    return p->tip_angle;
}
static double get_force(const bc_rod_report *r, const bc_rod_point *p, double pressure)
{
    (void)pressure;
    return r->setup->scenario == BC_SCENARIO_BLOCK ? p->plane_force : -p->end_reaction[1];
}
/* Linear beam theory of the blocked cantilever: F = 3 B kappa_n / (2 L). */
static double get_force_linear(const bc_rod_report *r, const bc_rod_point *p, double pressure)
{
    (void)pressure;
    return 3 * r->setup->bending_stiffness * p->kappa_n / (2 * r->setup->length);
}
static double get_contraction(const bc_rod_report *r, const bc_rod_point *p, double pressure)
{
    (void)pressure;
    return sqrt(p->tip[0] * p->tip[0] + p->tip[1] * p->tip[1] + p->tip[2] * p->tip[2]) /
           r->setup->length;
}
/* The free-hang length: the lowest point's depth below the clamp over L (Fig. 4d's l/L). */
static double get_depth(const bc_rod_report *r, const bc_rod_point *p, double pressure)
{
    (void)pressure;
    return p->depth / r->setup->length;
}
/* The paper's dimensionless pressure P R / (G h_f) (Fig. 4e). */
static double get_dimensionless(const bc_rod_report *r, const bc_rod_point *p, double pressure)
{
    (void)p;
    if (!r->in)
        return NAN;
    return pressure * r->in->radius / (r->in->shear_modulus * r->in->h_f);
}
/* Under volume control, the pump's volume over the void's at rest. */
static double get_volume(const bc_rod_report *r, const bc_rod_point *p, double pressure)
{
    (void)pressure;
    return r->curvature ? bc_rod_curvature_volume(r->curvature, p->kappa_n) : NAN;
}
static double get_lift(const bc_rod_report *r, const bc_rod_point *p, double pressure)
{
    (void)pressure;
    return p->tip[1] - r->run->reference_tip[1];
}

#define ALL  0x1fu
#define FREE (1u << BC_SCENARIO_FREE)
#define BLCK (1u << BC_SCENARIO_BLOCK)
#define HANG (1u << BC_SCENARIO_HANG)
#define PULL (1u << BC_SCENARIO_PULL)
#define LIFT (1u << BC_SCENARIO_LIFT)

const bc_rod_column bc_rod_columns[] = {
    {"volume_ratio", "volume_ratio", "V/V0", 1, IN_JSON | IN_CSV | IN_TABLE, ALL, get_volume},
    {"pressure", "pressure_Pa", "P [kPa]", 1e-3, IN_JSON | IN_CSV | IN_TABLE, ALL, get_pressure},
    {"kappa_n", "kappa_n_1_per_m", "kappa_n [1/m]", 1, IN_JSON | IN_CSV | IN_TABLE, ALL, get_kappa},
    {"elongation", "elongation_m", "D [mm]", 1e3, IN_JSON | IN_CSV | IN_TABLE, PULL,
     get_elongation},
    {"tip_x", "tip_x_m", "tip x [mm]", 1e3, IN_CSV | IN_TABLE, ALL, get_tip_x},
    {"tip_y", "tip_y_m", "tip y [mm]", 1e3, IN_CSV | IN_TABLE, ALL, get_tip_y},
    {"tip_z", "tip_z_m", "tip z [mm]", 1e3, IN_CSV | IN_TABLE, ALL, get_tip_z},
    {"tip_angle", "tip_angle_rad", "angle [deg]", 180 / 3.141592653589793,
     IN_JSON | IN_CSV | IN_TABLE, ALL, get_tip_angle},
    {"force", "force_N", "F [mN]", 1e3, IN_JSON | IN_CSV | IN_TABLE, BLCK | PULL, get_force},
    {"force_linear", "force_linear_N", "linear [mN]", 1e3, IN_JSON | IN_CSV | IN_TABLE, BLCK,
     get_force_linear},
    {"contraction", "contraction", "l/L", 1, IN_JSON | IN_CSV | IN_TABLE, HANG | LIFT | PULL,
     get_contraction},
    {"depth", "depth", "depth/L", 1, IN_JSON | IN_CSV | IN_TABLE, HANG | LIFT | PULL, get_depth},
    {"dimensionless_pressure", "dimensionless_pressure", "PR/(G h_f)", 1,
     IN_JSON | IN_CSV | IN_TABLE, HANG | LIFT, get_dimensionless},
    {"lift", "lift_m", "lift [mm]", 1e3, IN_JSON | IN_CSV | IN_TABLE, LIFT, get_lift},
};
const int bc_rod_column_count = (int)(sizeof bc_rod_columns / sizeof bc_rod_columns[0]);
#define NCOLUMNS bc_rod_column_count
#define k_columns bc_rod_columns

bool bc_rod_column_has(const bc_rod_report *r, const bc_rod_column *c, unsigned where)
{
    if (c->get == get_volume && !(r->curvature && r->curvature->v))
        return false; /* only under volume control */
    return (c->where & where) && (c->scenarios & (1u << r->setup->scenario));
}

double bc_rod_column_value(const bc_rod_report *r, const bc_rod_column *c, int i)
{
    return c->get(r, &r->run->point[i], r->run->point_pressure[i]);
}

/* ---- JSON -------------------------------------------------------------------------------- */

static cJSON *number_or_null(double v)
{
    return isfinite(v) ? cJSON_CreateNumber(v) : cJSON_CreateNull();
}

static cJSON *triple(const double v[3])
{
    cJSON *a = cJSON_CreateArray();
    for (int k = 0; k < 3; k++)
        bc_json_push(a, number_or_null(v[k]));
    return a;
}

static cJSON *contacts(const bc_rod_point *p)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "plane", p->plane_contacts);
    cJSON_AddNumberToObject(o, "self", p->self_contacts);
    return o;
}

static cJSON *fold_json(const bc_rod_report *r, int i)
{
    const bc_rod_point *p = &r->run->point[i];
    cJSON *o = cJSON_CreateObject();
    for (int c = 0; c < NCOLUMNS; c++)
        if (bc_rod_column_has(r, &k_columns[c], IN_JSON))
            bc_json_add(o, k_columns[c].key, number_or_null(bc_rod_column_value(r, &k_columns[c], i)));
    bc_json_add(o, "tip", triple(p->tip));
    bc_json_add(o, "contacts", contacts(p));
    cJSON_AddBoolToObject(o, "stable", p->stable);
    cJSON_AddNumberToObject(o, "negative_modes", p->negative_modes);
    return o;
}

static cJSON *rod_json(const bc_rod_report *r)
{
    const bc_rod_setup *s = r->setup;
    const bc_rod_def d = bc_rod_setup_def(s);
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "length", s->length);
    cJSON_AddNumberToObject(o, "segments", s->segments);
    cJSON_AddNumberToObject(o, "bending_stiffness", s->bending_stiffness);
    cJSON_AddNumberToObject(o, "bending_stiffness_out_of_plane", s->bending_stiffness_out);
    bc_json_add(o, "twist_stiffness", number_or_null(s->twist_stiffness));
    /* EA and GA as the engine takes them (rod.h: NaN, 1e7 B1 / L^2 and EA / 3) */
    double ea = isnan(d.stretch_stiffness)
                    ? 1e7 * d.bending_stiffness / (s->length * s->length)
                    : d.stretch_stiffness;
    cJSON_AddNumberToObject(o, "stretch_stiffness", ea);
    cJSON_AddNumberToObject(o, "shear_stiffness",
                            isnan(d.shear_stiffness) ? ea / 3 : d.shear_stiffness);
    cJSON_AddNumberToObject(o, "weight_per_length", s->weight_per_length);
    cJSON_AddNumberToObject(o, "tube_radius", s->tube_radius);
    cJSON_AddNumberToObject(o, "bend_angle", s->bend_angle);
    cJSON_AddNumberToObject(o, "liquid_density", r->liquid_density);
    if (s->scenario == BC_SCENARIO_LIFT)
        cJSON_AddNumberToObject(o, "mass", s->mass);
    cJSON_AddBoolToObject(o, "gravity", s->gravity_on);
    cJSON_AddBoolToObject(o, "planar", s->planar);
    cJSON_AddBoolToObject(o, "self_contact", d.self_contact);
    cJSON_AddBoolToObject(o, "plane_contact", d.plane_contact);
    if (s->nsegments > 0) {
        cJSON *sa = cJSON_AddArrayToObject(o, "recipe_segments");
        for (int k = 0; k < s->nsegments; k++) {
            cJSON *so = cJSON_CreateObject();
            cJSON_AddNumberToObject(so, "from", s->seg_from[k]);
            cJSON_AddNumberToObject(so, "to", s->seg_to[k]);
            cJSON_AddNumberToObject(so, "h_f", s->seg_h_f[k]);
            cJSON_AddNumberToObject(so, "bending_stiffness", s->seg_B[k]);
            cJSON_AddNumberToObject(so, "weight_per_length", s->seg_w[k]);
            cJSON_AddNumberToObject(so, "kappa_factor", s->seg_kappa_factor[k]);
            cJSON_AddNumberToObject(so, "radius", s->seg_radius[k]);
            bc_json_push(sa, so);
        }
    }
    cJSON *given = cJSON_AddObjectToObject(o, "given");
    cJSON_AddBoolToObject(given, "bending_stiffness", r->stiffness_given);
    cJSON_AddBoolToObject(given, "weight_per_length", r->weight_given);
    cJSON_AddBoolToObject(given, "natural_curvature", r->curvature_given);
    return o;
}

static cJSON *section_json(const bc_rod_report *r)
{
    cJSON *o = cJSON_CreateObject();
    const bc_bend_input *in = r->in;
    const bc_section *sec = r->section;
    cJSON_AddStringToObject(o, "kind", in->kind == BC_SECTION_UNIFORM ? "uniform"
                                       : in->has_cast                ? "cast"
                                                                     : "profile");
    cJSON_AddNumberToObject(o, "radius", in->radius);
    cJSON_AddNumberToObject(o, "h_f", in->h_f);
    cJSON_AddNumberToObject(o, "shear_modulus", in->shear_modulus);
    if (in->has_cast)
        cJSON_AddNumberToObject(o, "h_i", in->cast->h_i);
    if (sec) {
        cJSON_AddNumberToObject(o, "solid_area", sec->solid_area);
        cJSON_AddNumberToObject(o, "void_area", sec->void_area);
        cJSON_AddNumberToObject(o, "second_moment", sec->second_moment);
        cJSON_AddNumberToObject(o, "second_moment_y", sec->second_moment_y);
    }
    return o;
}

/* The point's natural curvature within its model's validity: the scaling law's where
 * kappa_n R lies in its fitted range (or is 0, exact at P = 0); the energy model's, the FEM's
 * and a measured table's wherever they gave one (the rod is never driven past their curves'
 * ends); a curvature given directly always. */
/* A point within its model's validity: the scaling law in its fitted range; the energy model
 * and the FEM at an equilibrium the control holds (below the limit point, past it under a
 * pump, or on the branch a pressure source snaps to: flagged, still valid). */
static unsigned point_flags(const bc_rod_report *r, const bc_rod_point *p)
{
    return r->curvature ? bc_rod_curvature_point_flags(r->curvature, p->kappa_n) : 0u;
}

static bool point_valid(const bc_rod_report *r, const bc_rod_point *p)
{
    return !(point_flags(r, p) & BC_FLAG_OUTSIDE_FIT);
}

cJSON *bc_rod_report_tree(const bc_rod_report *r)
{
    const bc_scenario_run *run = r->run;
    cJSON *j = cJSON_CreateObject();
    cJSON_AddStringToObject(j, "scenario", bc_scenario_name(r->setup->scenario));
    cJSON_AddStringToObject(j, "model", r->model);
    if (r->curvature)
        cJSON_AddStringToObject(j, "control",
                                r->curvature->v ? "volume" : "pressure");
    cJSON_AddStringToObject(j, "mode", bc_rod_mode_name(run->mode));
    bc_json_add(j, "rod", rod_json(r));
    if (r->in)
        bc_json_add(j, "section", section_json(r));
    cJSON *arrays[NCOLUMNS];
    for (int c = 0; c < NCOLUMNS; c++)
        arrays[c] =
            bc_rod_column_has(r, &k_columns[c], IN_JSON) ? cJSON_AddArrayToObject(j, k_columns[c].key) : NULL;
    cJSON *tip = cJSON_AddArrayToObject(j, "tip");
    cJSON *cont = cJSON_AddArrayToObject(j, "contacts");
    cJSON *stable = cJSON_AddArrayToObject(j, "stable");
    cJSON *valid = cJSON_AddArrayToObject(j, "valid");
    cJSON *pflags = cJSON_AddArrayToObject(j, "point_flags");
    cJSON *modes = cJSON_AddArrayToObject(j, "negative_modes");
    cJSON *folds = cJSON_AddArrayToObject(j, "folds");
    for (int i = 0; i < run->count; i++) {
        const bc_rod_point *p = &run->point[i];
        if (p->fold) {
            bc_json_push(folds, fold_json(r, i));
            continue;
        }
        for (int c = 0; c < NCOLUMNS; c++)
            if (arrays[c])
                bc_json_push(arrays[c], number_or_null(bc_rod_column_value(r, &k_columns[c], i)));
        bc_json_push(tip, triple(p->tip));
        bc_json_push(cont, contacts(p));
        bc_json_push(stable, cJSON_CreateBool(p->stable));
        bc_json_push(valid, cJSON_CreateBool(point_valid(r, p)));
        bc_json_push(pflags, bc_json_flags(point_flags(r, p)));
        bc_json_push(modes, cJSON_CreateNumber(p->negative_modes));
    }
    if (r->setup->scenario == BC_SCENARIO_LIFT)
        bc_json_add(j, "reference_tip", triple(run->reference_tip));
    if (r->setup->scenario == BC_SCENARIO_PULL)
        bc_json_add(j, "hang_tip", triple(run->hang_tip));
    cJSON *st = cJSON_AddObjectToObject(j, "stats");
    cJSON_AddNumberToObject(st, "points", run->count);
    cJSON_AddNumberToObject(st, "iterations", run->stats.iterations);
    cJSON_AddNumberToObject(st, "steps", run->stats.steps);
    cJSON_AddNumberToObject(st, "rejected", run->stats.rejected);
    cJSON_AddNumberToObject(st, "folds", run->stats.folds);
    bc_json_add(st, "residual", number_or_null(run->stats.residual));
    cJSON_AddNumberToObject(st, "seconds", run->stats.time_s);
    cJSON_AddNumberToObject(st, "max_force_balance", run->max_force_balance);
    cJSON_AddNumberToObject(st, "max_moment_balance", run->max_moment_balance);
    cJSON_AddNumberToObject(st, "unknowns", run->info.unknowns);
    cJSON_AddNumberToObject(st, "bytes", (double)(run->info.bytes + run->info.factor_bytes));
    bc_json_add(j, "flags", bc_json_flags(r->flags));
    return j;
}

/* ---- CSV and table ----------------------------------------------------------------------- */

void bc_rod_report_csv(FILE *f, const bc_rod_report *r)
{
    for (int c = 0; c < NCOLUMNS; c++)
        if (bc_rod_column_has(r, &k_columns[c], IN_CSV))
            fprintf(f, "%s,", k_columns[c].csv);
    fprintf(f, "plane_contacts,self_contacts,stable,negative_modes,fold\n");
    for (int i = 0; i < r->run->count; i++) {
        const bc_rod_point *p = &r->run->point[i];
        for (int c = 0; c < NCOLUMNS; c++) {
            if (!bc_rod_column_has(r, &k_columns[c], IN_CSV))
                continue;
            double v = bc_rod_column_value(r, &k_columns[c], i);
            if (isfinite(v))
                fprintf(f, "%.10g,", v);
            else
                fprintf(f, ",");
        }
        fprintf(f, "%d,%d,%d,%d,%d\n", p->plane_contacts, p->self_contacts, p->stable,
                p->negative_modes, p->fold);
    }
}

/* The integrator's name as the motion's outputs give it (rod.h's BC_ROD_*). */
static const char *integrator_name(int integrator, double tolerance)
{
    bool tol = tolerance > 0;
    switch (integrator) {
    case BC_ROD_TR_BDF2:
        return tol ? "TR-BDF2, steps from the error estimate" : "TR-BDF2, adaptive step";
    case BC_ROD_ENERGY_CONSERVING:
        return "energy-conserving midpoint (discrete gradient), adaptive step";
    default:
        return tol ? "backward Euler, steps from the error estimate" : "backward Euler, adaptive step";
    }
}

/* K + V over the frames at the end where the pressure no longer changes (the loads
 * constant): its change there is the integrator's drift plus the drag's dissipation (none
 * without viscosity). Nothing when fewer than two frames share the last pressure. */
static void energy_drift(cJSON *j, const bc_scenario_motion *mo)
{
    int n = mo->done, f0 = n - 1;
    if (n < 2)
        return;
    double pl = mo->pressure[n - 1];
    while (f0 > 0 && fabs(mo->pressure[f0 - 1] - pl) <= 1e-12 * fmax(fabs(pl), 1.0))
        f0--;
    if (f0 >= n - 1)
        return;
    double e0 = mo->kinetic[f0] + mo->potential[f0], e1 = mo->kinetic[n - 1] + mo->potential[n - 1];
    double scale = fabs(e0);
    for (int f = f0; f < n; f++)
        scale = fmax(scale, mo->kinetic[f]);
    if (!isfinite(e0) || !isfinite(e1))
        return;
    cJSON *d = cJSON_AddObjectToObject(j, "energy_drift");
    cJSON_AddNumberToObject(d, "from_time", mo->time[f0]);
    cJSON_AddNumberToObject(d, "to_time", mo->time[n - 1]);
    cJSON_AddNumberToObject(d, "start_J", e0);
    cJSON_AddNumberToObject(d, "end_J", e1);
    cJSON_AddNumberToObject(d, "relative_change", scale > 0 ? (e1 - e0) / scale : 0.0);
    cJSON_AddStringToObject(d, "note", "K + V while the pressure is constant: the integrator's "
                                       "drift plus the drag's dissipation");
}

cJSON *bc_rod_motion_tree(const bc_scenario_motion *mo, const bc_rod_report *r)
{
    cJSON *j = cJSON_CreateObject();
    cJSON_AddStringToObject(j, "scenario", bc_scenario_name(r->setup->scenario));
    cJSON_AddStringToObject(j, "model", r->model);
    cJSON_AddStringToObject(j, "mode", "motion");
    bc_json_add(j, "rod", rod_json(r));
    bc_json_add(j, "section", section_json(r));
    cJSON *d = cJSON_AddObjectToObject(j, "dynamics");
    cJSON_AddNumberToObject(d, "mass_per_length", mo->mass_per_length);
    cJSON_AddNumberToObject(d, "drag_normal", mo->drag_normal);
    cJSON_AddNumberToObject(d, "drag_tangent", mo->drag_tangent);
    cJSON_AddStringToObject(d, "integrator", integrator_name(mo->integrator, mo->tolerance));
    if (mo->tolerance > 0)
        cJSON_AddNumberToObject(d, "tolerance", mo->tolerance);
    int n = mo->done;
    bc_json_add(j, "time", cJSON_CreateDoubleArray(mo->time, n));
    bc_json_add(j, "pressure", cJSON_CreateDoubleArray(mo->pressure, n));
    bc_json_add(j, "kappa_n", cJSON_CreateDoubleArray(mo->kappa, n));
    cJSON *tip = cJSON_AddArrayToObject(j, "tip");
    for (int f = 0; f < n; f++)
        bc_json_push(tip, cJSON_CreateDoubleArray(mo->tip + 3 * f, 3));
    bc_json_add(j, "kinetic_energy", cJSON_CreateDoubleArray(mo->kinetic, n));
    bc_json_add(j, "potential_energy", cJSON_CreateDoubleArray(mo->potential, n));
    cJSON *st = cJSON_AddObjectToObject(j, "stats");
    cJSON_AddNumberToObject(st, "steps", mo->stats.steps);
    cJSON_AddNumberToObject(st, "rejected", mo->stats.rejected);
    cJSON_AddNumberToObject(st, "iterations", mo->stats.iterations);
    cJSON_AddNumberToObject(st, "time_s", mo->stats.time_s);
    energy_drift(j, mo);
    bc_json_add(j, "flags", bc_json_flags(r->flags));
    return j;
}

void bc_rod_motion_csv(FILE *f, const bc_scenario_motion *mo)
{
    fprintf(f,
            "time_s,pressure_Pa,kappa_n_1_per_m,tip_x_m,tip_y_m,tip_z_m,kinetic_J,potential_J\n");
    for (int k = 0; k < mo->done; k++)
        fprintf(f, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", mo->time[k],
                mo->pressure[k], mo->kappa[k], mo->tip[3 * k], mo->tip[3 * k + 1],
                mo->tip[3 * k + 2], mo->kinetic[k], mo->potential[k]);
}

cJSON *bc_network_tree(const bc_network_run *nr, const bc_design *d)
{
    cJSON *j = cJSON_CreateObject();
    cJSON_AddStringToObject(j, "scenario", "free");
    cJSON_AddStringToObject(j, "mode", "network");
    cJSON *no = cJSON_AddObjectToObject(j, "network");
    cJSON *ba = cJSON_AddArrayToObject(no, "branches");
    for (int k = 0; k < nr->branches; k++) {
        cJSON *bo = cJSON_CreateObject();
        cJSON_AddNumberToObject(bo, "length", d->network.branch[k].length);
        cJSON_AddNumberToObject(bo, "parent", d->network.branch[k].parent);
        cJSON_AddNumberToObject(bo, "turn", d->network.branch[k].turn);
        cJSON_AddNumberToObject(bo, "roll", d->network.branch[k].roll);
        cJSON_AddNumberToObject(bo, "curvature", d->network.branch[k].curvature);
        cJSON_AddNumberToObject(bo, "segments", nr->segments[k]);
        cJSON *tip = cJSON_AddArrayToObject(bo, "tip");
        for (int v = 0; v < nr->done; v++)
            bc_json_push(tip, cJSON_CreateDoubleArray(nr->tip + 3 * (v * nr->branches + k), 3));
        bc_json_push(ba, bo);
    }
    if (nr->time) {
        cJSON_AddStringToObject(j, "integrator", "backward Euler, one Newton over all branches");
        bc_json_add(j, "time", cJSON_CreateDoubleArray(nr->time, nr->done));
        bc_json_add(j, "kinetic", cJSON_CreateDoubleArray(nr->kinetic, nr->done));
        bc_json_add(j, "potential", cJSON_CreateDoubleArray(nr->potential, nr->done));
        cJSON_AddNumberToObject(j, "amplitude_window", nr->window);
        /* a motion stopped before the frame asked for: its last frame, as the outputs draw */
        cJSON_AddNumberToObject(j, "surface_frame",
                                nr->surface_chosen && nr->surface_frame < nr->done
                                    ? nr->surface_frame
                                    : nr->done - 1);
        bc_json_add(j, "amplitude", cJSON_CreateDoubleArray(nr->amplitude, nr->branches));
        cJSON_AddNumberToObject(j, "mass_per_length", nr->mass_per_length);
        cJSON_AddNumberToObject(j, "drag_normal", nr->drag_normal);
        cJSON_AddNumberToObject(j, "drag_tangent", nr->drag_tangent);
        cJSON *st = cJSON_AddObjectToObject(j, "stats");
        cJSON_AddNumberToObject(st, "steps", nr->stats.steps);
        cJSON_AddNumberToObject(st, "rejected", nr->stats.rejected);
        cJSON_AddNumberToObject(st, "iterations", nr->stats.iterations);
        cJSON_AddNumberToObject(st, "residual", nr->stats.residual);
        cJSON_AddNumberToObject(st, "time_s", nr->stats.time_s);
    }
    bc_json_add(j, "pressure", cJSON_CreateDoubleArray(nr->pressure, nr->done));
    bc_json_add(j, "kappa_n", cJSON_CreateDoubleArray(nr->kappa, nr->done));
    bc_json_add(j, "sweeps", cJSON_CreateIntArray(nr->sweeps, nr->done));
    bc_json_add(j, "mismatch", cJSON_CreateDoubleArray(nr->mismatch, nr->done));
    bc_json_add(j, "flags", bc_json_flags(nr->flags));
    return j;
}

void bc_network_csv(FILE *f, const bc_network_run *nr)
{
    fprintf(f, "%spressure_Pa,kappa_n_1_per_m,branch,tip_x_m,tip_y_m,tip_z_m\n",
            nr->time ? "time_s," : "");
    for (int v = 0; v < nr->done; v++)
        for (int k = 0; k < nr->branches; k++) {
            const double *t = nr->tip + 3 * (v * nr->branches + k);
            if (nr->time)
                fprintf(f, "%.10g,", nr->time[v]);
            fprintf(f, "%.10g,%.10g,%d,%.10g,%.10g,%.10g\n", nr->pressure[v], nr->kappa[v], k, t[0],
                    t[1], t[2]);
        }
}


/* ---- the experiment ---------------------------------------------------------------------- */

/* The shapes kept, when the definition asked for them in the result: each its parameter
 * (kappa_n, or the elongation of a pull), its pressure, its time in a motion, and its N + 1
 * nodes. */
static cJSON *shapes_json(const bc_scenario_run *run)
{
    cJSON *a = cJSON_CreateArray();
    for (int k = 0; a && k < run->shapes; k++) {
        cJSON *o = cJSON_CreateObject();
        bc_json_add(o, "value", number_or_null(run->shape_value[k]));
        bc_json_add(o, "pressure",
                    number_or_null(run->shape_pressure ? run->shape_pressure[k] : NAN));
        if (run->shape_time)
            bc_json_add(o, "time", number_or_null(run->shape_time[k]));
        cJSON *c = cJSON_AddArrayToObject(o, "centerline");
        const double *x = run->shape_xyz + (size_t)3 * run->shape_points * k;
        for (int i = 0; c && i < run->shape_points; i++)
            bc_json_push(c, triple(x + 3 * i));
        bc_json_push(a, o);
    }
    return a;
}

static cJSON *tree(const bc_exp_rod_result *r)
{
    cJSON *j;
    switch (r->kind) {
    case BC_EXP_ROD_MOTION:
        j = bc_rod_motion_tree(&r->motion, &r->report);
        break;
    case BC_EXP_ROD_NETWORK:
    case BC_EXP_ROD_NETWORK_MOTION:
        return bc_network_tree(&r->network, r->design);
    default:
        j = bc_rod_report_tree(&r->report);
        break;
    }
    if (j && r->def.shapes_in_json && r->run.shapes > 0 && r->run.shape_xyz)
        bc_json_add(j, "shapes", shapes_json(&r->run));
    /* what was cut short and why, in the user's terms */
    if (j && r->warning[0])
        cJSON_AddStringToObject(j, "warning", r->warning);
    if (j && r->run.physical_stop) {
        cJSON *st = cJSON_AddObjectToObject(j, "stop");
        cJSON_AddBoolToObject(st, "physical", true);
        if (isfinite(r->run.stop_value))
            cJSON_AddNumberToObject(st, "value", r->run.stop_value);
        cJSON_AddStringToObject(st, "reason", r->run.message);
    }
    return j;
}

cJSON *bc_exp_rod_tree(const bc_exp_rod_result *r) { return tree(r); }

static char *bc_exp_rod_json_c_locale(const bc_exp_rod_result *r)
{
    if (!r) {
        bc_error(BC_ERR_INVALID, "rod: the result is NULL");
        return NULL;
    }
    unsigned long mark = bc_alloc_refused();
    return bc_json_finish(tree(r), mark);
}

char *bc_exp_rod_json(const bc_exp_rod_result *r)
{
    void *locale = bc_c_locale_enter();
    char *result_ = bc_exp_rod_json_c_locale(r);
    bc_c_locale_leave(locale);
    return result_;
}

static int bc_exp_rod_csv_c_locale(const bc_exp_rod_result *r, FILE *f)
{
    if (!r || !f)
        return bc_error(BC_ERR_INVALID, "rod: the result or the file is NULL");
    switch (r->kind) {
    case BC_EXP_ROD_MOTION:
        bc_rod_motion_csv(f, &r->motion);
        break;
    case BC_EXP_ROD_NETWORK:
    case BC_EXP_ROD_NETWORK_MOTION:
        bc_network_csv(f, &r->network);
        break;
    default:
        bc_rod_report_csv(f, &r->report);
    }
    return ferror(f) ? bc_error(BC_ERR_IO, "rod: write error") : BC_OK;
}

int bc_exp_rod_csv(const bc_exp_rod_result *r, FILE *f)
{
    void *locale = bc_c_locale_enter();
    int result_ = bc_exp_rod_csv_c_locale(r, f);
    bc_c_locale_leave(locale);
    return result_;
}

/* The ranges asked for, resolved (the rod's properties are in the results). */
cJSON *bc_exp_rod_options_tree(const bc_exp_rod_result *r)
{
    const bc_exp_rod_def *o = &r->def;
    cJSON *j = cJSON_CreateObject();
    cJSON_AddStringToObject(j, "scenario", bc_scenario_name(o->scenario));
    cJSON_AddStringToObject(j, "mode", bc_rod_mode_name(o->mode));
    cJSON_AddNumberToObject(j, "length", o->length);
    cJSON_AddNumberToObject(j, "segments", o->segments);
    if (o->curvature_points > 0) {
        double v[3] = {o->curvature_from, o->curvature_to, o->curvature_points};
        bc_json_add(j, "natural_curvature", cJSON_CreateDoubleArray(v, 3));
    } else {
        double v[3] = {o->pressure_from, o->pressure_to, o->pressure_points};
        cJSON_AddStringToObject(j, "model", bc_bend_model_name(o->model));
        bc_json_add(j, "pressure", cJSON_CreateDoubleArray(v, 3));
        cJSON_AddNumberToObject(j, "prefactor", o->section.law.prefactor);
        cJSON_AddNumberToObject(j, "exponent", o->section.law.exponent);
    }
    if (o->elongation_points > 0) {
        double v[3] = {o->elongation_from, o->elongation_to, o->elongation_points};
        bc_json_add(j, "elongation", cJSON_CreateDoubleArray(v, 3));
    }
    if (o->duration > 0) {
        cJSON_AddNumberToObject(j, "motion", o->duration);
        cJSON_AddStringToObject(j, "program", bc_pressure_program_name(o->program));
        if (o->period > 0)
            cJSON_AddNumberToObject(j, "period", o->period);
        cJSON_AddNumberToObject(j, "viscosity", o->viscosity);
        if (!isnan(o->surface_at))
            cJSON_AddNumberToObject(j, "surface_at", o->surface_at);
    }
    return j;
}

static char *bc_exp_rod_options_json_c_locale(const bc_exp_rod_result *r)
{
    if (!r) {
        bc_error(BC_ERR_INVALID, "rod: the result is NULL");
        return NULL;
    }
    unsigned long mark = bc_alloc_refused();
    return bc_json_finish(bc_exp_rod_options_tree(r), mark);
}

char *bc_exp_rod_options_json(const bc_exp_rod_result *r)
{
    void *locale = bc_c_locale_enter();
    char *result_ = bc_exp_rod_options_json_c_locale(r);
    bc_c_locale_leave(locale);
    return result_;
}
