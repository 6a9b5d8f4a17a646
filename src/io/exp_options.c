/* The rod's and the bend's definitions from a JSON object of options (bc_exp_rod_def_from_json,
 * bc_exp_bend_def_from_json): the keys are the command line's option names (underscores for
 * dashes), the values strings as typed on it ("320mm", "0:30kPa:31" for a range), numbers in
 * SI, or true for a flag. The command line itself reads its options through here, so a bad
 * value has one message whichever layer it came through, naming the option as the command
 * line spells it (--bend-angle) and the value as given. */
#include "bubblecast/exp_bend.h"
#include "bubblecast/exp_rod.h"
#include "bubblecast/options.h"

#include "core/core.h"
#include "io/options_json.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.141592653589793
#define PRESSURE_MAX 1e8 /* Pa */

/* ---- the section's options, shared ------------------------------------------------------ */

/* hf, section, thickness, prefactor, exponent: true if key is one of them. */
static bool section_option(const char *k, const char *opt, const char *t, bc_section_setup *sec,
                           int *s)
{
    if (strcmp(k, "hf") == 0)
        *s = bc_option_quantity(opt, t, "length", &sec->h_f_target);
    else if (strcmp(k, "section") == 0) {
        if (strcmp(t, "uniform") == 0)
            sec->kind = BC_SECTION_UNIFORM;
        else if (strcmp(t, "cast") == 0)
            sec->kind = BC_SECTION_CAST;
        else
            *s = bc_error(BC_ERR_INVALID, "--section '%s': must be cast or uniform", t);
    } else if (strcmp(k, "thickness") == 0)
        *s = bc_option_quantity(opt, t, "length", &sec->thickness);
    else if (strcmp(k, "prefactor") == 0)
        *s = bc_option_quantity(opt, t, "", &sec->law.prefactor);
    else if (strcmp(k, "exponent") == 0)
        *s = bc_option_quantity(opt, t, "", &sec->law.exponent);
    else
        return false;
    return true;
}

/* --control pressure|volume, and --volume V0:V1:N (the void's volume over its rest value):
 * the rod's and the bend's alike. */
static int control_option(const char *opt, const char *t, int *control)
{
    if (strcmp(t, "pressure") == 0)
        *control = BC_CONTROL_PRESSURE;
    else if (strcmp(t, "volume") == 0)
        *control = BC_CONTROL_VOLUME;
    else
        return bc_error(BC_ERR_INVALID, "%s '%s': must be pressure (a pressure source) or "
                                        "volume (a syringe pump)", opt, t);
    return BC_OK;
}

static int volume_option(const char *opt, const char *t, double *v0, double *v1, int *n)
{
    int s = bc_option_ordered_range(opt, t, "", "V", "", 1e3, v0, v1, n);
    if (!s && *v0 < 1)
        s = bc_error(BC_ERR_INVALID, "%s %s: the void's volume over its rest value, from 1 "
                                     "(at rest) up, at most 1000 (got %g)",
                     opt, t, *v0);
    return s;
}

int bc_section_options_check(const bc_section_setup *sec)
{
    if (sec->kind == BC_SECTION_UNIFORM && !(sec->thickness > 0))
        return bc_error(BC_ERR_INVALID, "--section uniform needs --thickness LEN (> 0)");
    if (sec->kind != BC_SECTION_UNIFORM && !isnan(sec->thickness))
        return bc_error(BC_ERR_INVALID, "--thickness goes with --section uniform");
    if (sec->kind != BC_SECTION_CAST && !isnan(sec->h_f_target))
        return bc_error(BC_ERR_INVALID, "--hf casts a section: it does not go with --section "
                                        "uniform or --profile");
    return BC_OK;
}

/* ---- the rod ---------------------------------------------------------------------------- */

/* What the options given set, for the checks of what goes together. */
typedef struct given {
    bool pressure, curvature, elongation, model, mode, program, period, surface_at, mass;
    bool integrator, tolerance; /* the motion's */
} given;

/* One option into def. */
static int rod_option(const char *k, const cJSON *v, bc_exp_rod_def *def, given *g)
{
    char opt[80], num[96];
    bc_option_spelled(k, opt, sizeof opt);
    if (strcmp(k, "planar") == 0 || strcmp(k, "gravity") == 0) {
        if (!cJSON_IsBool(v))
            return bc_error(BC_ERR_INVALID, "%s: a flag: true or false", opt);
        *(k[0] == 'p' ? &def->planar : &def->gravity) = cJSON_IsTrue(v);
        return BC_OK;
    }
    const char *t = bc_option_json_text(v, num, sizeof num);
    if (!t)
        return bc_error(BC_ERR_INVALID, "%s: must be a string as typed on the command line "
                                        "(\"20kPa\") or a number in SI", opt);
    double x = NAN;
    long n = 0;
    int s = BC_OK;
    if (strcmp(k, "scenario") == 0) {
        if ((def->scenario = bc_scenario_find(t)) < 0)
            s = bc_error(BC_ERR_INVALID,
                         "--scenario '%s': must be free, block, hang, pull or lift", t);
    } else if (strcmp(k, "mode") == 0) {
        if ((def->mode = bc_rod_mode_find(t)) < 0)
            s = bc_error(BC_ERR_INVALID, "--mode '%s': must be trace, sweep or hysteresis", t);
        g->mode = true;
    } else if (strcmp(k, "pressure") == 0) {
        s = bc_option_ordered_range(opt, t, "pressure", "P", "Pa", PRESSURE_MAX,
                                    &def->pressure_from, &def->pressure_to,
                                    &def->pressure_points);
        g->pressure = true;
    } else if (strcmp(k, "control") == 0) {
        def->control_given = true;
        s = control_option(opt, t, &def->control);
    } else if (strcmp(k, "volume") == 0) {
        s = volume_option(opt, t, &def->volume_from, &def->volume_to, &def->volume_points);
    } else if (strcmp(k, "natural_curvature") == 0) {
        s = bc_option_range(opt, t, "curvature", "K", &def->curvature_from, &def->curvature_to,
                            &def->curvature_points);
        if (!s && !(fabs(def->curvature_from) <= 1e6 && fabs(def->curvature_to) <= 1e6))
            s = bc_error(BC_ERR_INVALID,
                         "--natural-curvature %s: must be in [-1e+06, 1e+06] 1/m (got %g, %g)", t,
                         def->curvature_from, def->curvature_to);
        g->curvature = true;
    } else if (strcmp(k, "elongation") == 0) {
        s = bc_option_ordered_range(opt, t, "length", "D", "m", 100, &def->elongation_from,
                                    &def->elongation_to, &def->elongation_points);
        g->elongation = true;
    } else if (strcmp(k, "model") == 0) {
        unsigned m = 0;
        if (!(s = bc_bend_models_parse(t, &m))) {
            if (m != BC_BEND_SCALING && m != BC_BEND_ENERGY && m != BC_BEND_FEM)
                s = bc_error(BC_ERR_INVALID, "--model '%s': the rod takes one model: scaling, "
                                             "energy or fem", t);
            else
                def->model = m;
        }
        g->model = true;
    } else if (strcmp(k, "length") == 0)
        s = bc_option_bounded(opt, t, "length", "m", 0, true, 100, &def->length);
    else if (strcmp(k, "nodes") == 0 || strcmp(k, "segments") == 0) {
        if (!(s = bc_option_count(opt, t, "the number of segments", 2, 10000000, &n)))
            def->segments = (int)n;
    } else if (strcmp(k, "bending_stiffness") == 0)
        s = bc_option_bounded(opt, t, "bending_stiffness", "N m^2", 0, true, 1e3,
                              &def->bending_stiffness);
    else if (strcmp(k, "stretch_stiffness") == 0) {
        if (strcmp(t, "default") == 0) {
            def->stretch = BC_STRETCH_DEFAULT;
        } else if (strcmp(t, "elastomer") == 0) {
            def->stretch = BC_STRETCH_ELASTOMER;
        } else if (strcmp(t, "inextensible") == 0) {
            def->stretch = BC_STRETCH_INEXTENSIBLE;
        } else {
            s = bc_option_bounded(opt, t, "force", "N", 0, true, 1e12, &def->stretch_stiffness);
            if (s)
                s = bc_error(BC_ERR_INVALID,
                             "%s '%s': EA, a force in (0, 1e+12] N (e.g. 2.5N), or elastomer "
                             "(3 G A of the section), inextensible (1e9 B/L^2), default "
                             "(1e7 B/L^2)",
                             opt, t);
            else
                def->stretch = BC_STRETCH_GIVEN;
        }
    } else if (strcmp(k, "weight_per_length") == 0)
        s = bc_option_bounded(opt, t, "force_per_length", "N/m", -1e5, false, 1e5,
                              &def->weight_per_length);
    else if (strcmp(k, "liquid_density") == 0)
        s = bc_option_bounded(opt, t, "density", "kg/m^3", 0, false, 1e5, &def->liquid_density);
    else if (strcmp(k, "mass") == 0) {
        s = bc_option_bounded(opt, t, "mass", "kg", 0, false, 1e3, &def->mass);
        g->mass = true;
    } else if (strcmp(k, "bend_angle") == 0) {
        if (!(s = bc_option_quantity(opt, t, "angle", &x))) {
            if (!(fabs(x) <= PI))
                s = bc_error(BC_ERR_INVALID, "--bend-angle %s: must be in [-pi, pi] rad", t);
            else
                def->bend_angle = x;
        }
    } else if (strcmp(k, "shapes") == 0) {
        if (!(s = bc_option_count(opt, t, "the number of centerlines", 0, 10000, &n))) {
            def->shapes = (int)n;
            def->shapes_in_json = n > 0;
        }
    } else if (strcmp(k, "motion") == 0 || strcmp(k, "duration") == 0)
        s = bc_option_bounded("--motion", t, "time", "s", 0, true, 1e5, &def->duration);
    else if (strcmp(k, "program") == 0) {
        /* "table": the caller sets program_time and program_pressure (the command line reads
         * them from its CSV file) */
        static const char *const words[] = {"ramp", "step", "sine", "table"};
        int w = 0;
        while (w < 4 && strcmp(t, words[w]) != 0)
            w++;
        if (w == 4)
            s = bc_error(BC_ERR_INVALID, "--program '%s': must be ramp, step, sine or a CSV "
                                         "file of time, pressure", t);
        else
            def->program = w;
        g->program = true;
    } else if (strcmp(k, "period") == 0) {
        s = bc_option_bounded(opt, t, "time", "s", 1e-6, false, 1e5, &def->period);
        g->period = true;
    } else if (strcmp(k, "surface_at") == 0) {
        s = bc_option_bounded(opt, t, "time", "s", 0, false, 1e5, &def->surface_at);
        g->surface_at = true;
    } else if (strcmp(k, "viscosity") == 0)
        s = bc_option_bounded(opt, t, "viscosity", "Pa s", 0, false, 1e6, &def->viscosity);
    else if (strcmp(k, "integrator") == 0) {
        static const char *const words[] = {"backward-euler", "energy-conserving", "tr-bdf2"};
        int w = 0;
        while (w < 3 && strcmp(t, words[w]) != 0)
            w++;
        if (w == 3)
            s = bc_error(BC_ERR_INVALID, "--integrator '%s': must be backward-euler, tr-bdf2 or "
                                         "energy-conserving (no drag, no contact)", t);
        else
            def->integrator = w; /* (rod.h's numbering: 0, 1, 2) */
        g->integrator = true;
    } else if (strcmp(k, "tolerance") == 0) {
        s = bc_option_bounded(opt, t, "", "(a fraction of the length)", 1e-12, false,
                              0.1, &def->tolerance);
        g->tolerance = true;
    }
    else if (!section_option(k, opt, t, &def->section, &s))
        s = bc_error(BC_ERR_INVALID, "rod: unknown option '%s' (see bubblecast rod --help)", opt);
    return s;
}

/* The options that do not go together, named as the command line names them. */
static int rod_combinations(const bc_exp_rod_def *o, const given *g)
{
    const char *name = bc_scenario_name(o->scenario);
    if (o->scenario < 0)
        return bc_error(BC_ERR_INVALID,
                        "rod: --scenario is required: free, block, hang, pull or lift");
    if ((o->pressure_points > 1 && o->pressure_from == o->pressure_to) ||
        (o->curvature_points > 1 && o->curvature_from == o->curvature_to) ||
        (o->elongation_points > 1 && o->elongation_from == o->elongation_to))
        return bc_error(BC_ERR_INVALID,
                        "%s: the range's ends are equal with N > 1 points: give one value, or "
                        "two different ends",
                        o->pressure_points > 1 && o->pressure_from == o->pressure_to
                            ? "--pressure"
                        : o->curvature_points > 1 && o->curvature_from == o->curvature_to
                            ? "--natural-curvature"
                            : "--elongation");
    if (o->pressure_points > 0 && o->curvature_points > 0)
        return bc_error(BC_ERR_INVALID, "--pressure and --natural-curvature: give one (the "
                                        "natural curvature replaces kappa(P))");
    if (o->curvature_points > 0 && g->model)
        return bc_error(BC_ERR_INVALID, "--model and --natural-curvature: the model gives "
                                        "kappa(P), which --natural-curvature replaces");
    if (o->elongation_points > 0 && o->scenario != BC_SCENARIO_PULL)
        return bc_error(BC_ERR_INVALID, "--elongation goes with --scenario pull, not %s", name);
    if (o->scenario == BC_SCENARIO_PULL && (o->pressure_points > 1 || o->curvature_points > 1))
        return bc_error(BC_ERR_INVALID,
                        "%s: --scenario pull takes one pressure P (or one --natural-curvature "
                        "K); it sweeps --elongation D0:D1:N",
                        o->pressure_points > 1 ? "--pressure" : "--natural-curvature");
    if (!isnan(o->mass) && o->scenario != BC_SCENARIO_LIFT)
        return bc_error(BC_ERR_INVALID, "--mass goes with --scenario lift, not %s", name);
    if (isnan(o->mass) && o->scenario == BC_SCENARIO_LIFT)
        return bc_error(BC_ERR_INVALID, "--scenario lift needs --mass M (the mass lifted, e.g. "
                                        "2g; >= 0 kg)");
    if (o->gravity && o->scenario != BC_SCENARIO_FREE && o->scenario != BC_SCENARIO_BLOCK)
        return bc_error(BC_ERR_INVALID,
                        "--gravity goes with --scenario free or block: %s always hangs under "
                        "its weight",
                        name);
    if (o->planar && !isnan(o->bend_angle) && o->bend_angle != 0)
        return bc_error(BC_ERR_INVALID,
                        "--bend-angle %g rad: the planar rod bends in its plane (0 only)",
                        o->bend_angle);
    if (!isnan(o->weight_per_length) && o->liquid_density != 0)
        return bc_error(BC_ERR_INVALID, "--weight-per-length is the net weight: it does not go "
                                        "with --liquid-density");
    if (o->duration == 0 && (g->program || g->period || g->surface_at))
        return bc_error(BC_ERR_INVALID, "--program, --period and --surface-at go with --motion T");
    if (o->duration == 0 && (g->integrator || g->tolerance))
        return bc_error(BC_ERR_INVALID, "--integrator and --tolerance go with --motion T");
    if (o->integrator == BC_ROD_ENERGY_CONSERVING && o->viscosity > 0)
        return bc_error(BC_ERR_INVALID, "--integrator energy-conserving: takes no drag "
                                        "(--viscosity %g Pa s: must be 0)",
                        o->viscosity);
    if (g->tolerance && o->integrator == BC_ROD_ENERGY_CONSERVING)
        return bc_error(BC_ERR_INVALID, "--tolerance %g: the error control goes with tr-bdf2 and "
                                        "backward-euler, not energy-conserving",
                        o->tolerance);
    if (o->duration > 0 && (o->curvature_points > 0 || o->scenario == BC_SCENARIO_PULL ||
                            o->elongation_points > 0))
        return bc_error(BC_ERR_INVALID, "--motion follows a pressure program: not with "
                                        "--natural-curvature, --elongation or --scenario pull");
    if (o->period > 0 && o->program != BC_PRESSURE_SINE)
        return bc_error(BC_ERR_INVALID, "--period goes with --program sine");
    return bc_section_options_check(&o->section);
}

static int bc_exp_rod_def_from_json_c_locale(const char *options_json, bc_exp_rod_def *def)
{
    if (!def)
        return bc_error(BC_ERR_INVALID, "rod options: the definition is NULL");
    cJSON *j = options_json && options_json[0] ? cJSON_Parse(options_json) : cJSON_CreateObject();
    if (!j || !cJSON_IsObject(j)) {
        cJSON_Delete(j);
        return bc_error(BC_ERR_PARSE, "rod options: not a JSON object");
    }
    int s = BC_OK;
    given g = {0};
    const cJSON *v;
    cJSON_ArrayForEach(v, j)
    {
        if ((s = rod_option(v->string, v, def, &g)))
            break;
    }
    cJSON_Delete(j);
    if (!s && !g.mode)
        /* hanging muscles are loaded as an experiment loads them (a sweep, jumping where the
         * extended branch folds); free and blocked rods trace their branch */
        def->mode = def->scenario == BC_SCENARIO_HANG || def->scenario == BC_SCENARIO_LIFT ||
                            def->scenario == BC_SCENARIO_PULL
                        ? BC_ROD_MODE_SWEEP
                        : BC_ROD_MODE_TRACE;
    return s ? s : rod_combinations(def, &g);
}

int bc_exp_rod_def_from_json(const char *options_json, bc_exp_rod_def *def)
{
    void *locale = bc_c_locale_enter();
    int result_ = bc_exp_rod_def_from_json_c_locale(options_json, def);
    bc_c_locale_leave(locale);
    return result_;
}

/* ---- the bend --------------------------------------------------------------------------- */

static int bc_bend_models_parse_c_locale(const char *text, unsigned *models)
{
    static const char *const names[] = {"scaling", "energy", "fem", "all"};
    static const unsigned bits[] = {BC_BEND_SCALING, BC_BEND_ENERGY, BC_BEND_FEM,
                                    BC_BEND_SCALING | BC_BEND_ENERGY | BC_BEND_FEM};
    if (!text || !text[0])
        return bc_error(BC_ERR_INVALID, "--model '': must be scaling, energy, fem or all (or a "
                                        "list of them separated by commas)");
    unsigned m = 0;
    for (const char *a = text;;) {
        const char *b = strchr(a, ',');
        size_t n = b ? (size_t)(b - a) : strlen(a);
        int k = 0;
        while (k < 4 && !(strlen(names[k]) == n && strncmp(a, names[k], n) == 0))
            k++;
        if (k == 4)
            return bc_error(BC_ERR_INVALID, "--model '%s': '%.*s' is not a model: must be "
                                            "scaling, energy, fem or all (or a list of them "
                                            "separated by commas)",
                            text, (int)(n > 64 ? 64 : n), a);
        m |= bits[k];
        if (!b)
            break;
        a = b + 1;
    }
    *models = m;
    return BC_OK;
}

int bc_bend_models_parse(const char *text, unsigned *models)
{
    void *locale = bc_c_locale_enter();
    int s = bc_bend_models_parse_c_locale(text, models);
    bc_c_locale_leave(locale);
    return s;
}

static int bend_option(const char *k, const cJSON *v, bc_exp_bend_def *def)
{
    char opt[80], num[96];
    bc_option_spelled(k, opt, sizeof opt);
    const char *t = bc_option_json_text(v, num, sizeof num);
    if (!t)
        return bc_error(BC_ERR_INVALID, "%s: must be a string as typed on the command line "
                                        "(\"20kPa\") or a number in SI", opt);
    int s = BC_OK;
    if (strcmp(k, "model") == 0)
        s = bc_bend_models_parse_c_locale(t, &def->models);
    else if (strcmp(k, "pressure") == 0)
        s = bc_option_ordered_range(opt, t, "pressure", "P", "Pa", PRESSURE_MAX,
                                    &def->pressure_from, &def->pressure_to,
                                    &def->pressure_points);
    else if (strcmp(k, "length") == 0)
        s = bc_option_bounded(opt, t, "length", "m", 0, true, 100, &def->length);
    else if (strcmp(k, "control") == 0)
        s = control_option(opt, t, &def->control);
    else if (strcmp(k, "volume") == 0)
        s = volume_option(opt, t, &def->volume_from, &def->volume_to, &def->volume_points);
    else if (!section_option(k, opt, t, &def->section, &s))
        s = bc_error(BC_ERR_INVALID, "bend: unknown option '%s' (see bubblecast bend --help)",
                     opt);
    return s;
}

static int bc_exp_bend_def_from_json_c_locale(const char *options_json, bc_exp_bend_def *def)
{
    if (!def)
        return bc_error(BC_ERR_INVALID, "bend options: the definition is NULL");
    cJSON *j = options_json && options_json[0] ? cJSON_Parse(options_json) : cJSON_CreateObject();
    if (!j || !cJSON_IsObject(j)) {
        cJSON_Delete(j);
        return bc_error(BC_ERR_PARSE, "bend options: not a JSON object");
    }
    int s = BC_OK;
    const cJSON *v;
    bool model_given = false, volume_given = false, pressure_given = false;
    cJSON_ArrayForEach(v, j)
    {
        if ((s = bend_option(v->string, v, def)))
            break;
        model_given = model_given || strcmp(v->string, "model") == 0;
        volume_given = volume_given || strcmp(v->string, "volume") == 0;
        pressure_given = pressure_given || strcmp(v->string, "pressure") == 0;
    }
    cJSON_Delete(j);
    if (!s && volume_given && def->control != BC_CONTROL_VOLUME)
        s = bc_error(BC_ERR_INVALID, "--volume goes with --control volume (a syringe pump)");
    if (!s && pressure_given && def->control == BC_CONTROL_VOLUME)
        s = bc_error(BC_ERR_INVALID, "--pressure goes with pressure control: under --control "
                                     "volume the pump sets the volume (--volume V0:V1:N)");
    if (!s && def->control == BC_CONTROL_VOLUME) {
        if (!model_given)
            def->models = BC_BEND_ENERGY | BC_BEND_FEM;
        else if (def->models & BC_BEND_SCALING)
            s = bc_error(BC_ERR_INVALID, "--control volume: the scaling law (Eq. 3) gives "
                                         "kappa(P) and no volume: use --model fem");
    }
    return s ? s : bc_section_options_check(&def->section);
}

int bc_exp_bend_def_from_json(const char *options_json, bc_exp_bend_def *def)
{
    void *locale = bc_c_locale_enter();
    int s = bc_exp_bend_def_from_json_c_locale(options_json, def);
    bc_c_locale_leave(locale);
    return s;
}
