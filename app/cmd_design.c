/* bubblecast design: from a goal (fingers that close one after another) to a casting
 * recipe, the design file the forward commands read back, and a bench recipe. */
#include "cli.h"
#include "commands.h"

#include "bubblecast/io.h"
#include "bubblecast/plot.h"
#include "bubblecast/program.h"
#include "io/json_print.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.141592653589793

/* The library's progress, drawn by cli_progress under the label in user. */
static void report_progress(void *user, int done, int total)
{
    cli_progress((const char *)user, done, total);
}

static void usage(FILE *out)
{
    fprintf(out,
            "usage: bubblecast design [goal.json] [casting options] [--format table|json]\n"
            "                         [--out DIR]\n\n"
            "Programs an actuator by its recipe (docs/models/program.md): fingers laid end to\n"
            "end along one straight sample, each to reach its bend angle at its activation\n"
            "pressure on one pressure ramp (the paper's Fig. 1c). For each finger: its\n"
            "natural curvature, its membrane (Eq. 3 inverted), its waiting time (Eq. 2 with the\n"
            "deposited film's memory, inverted); for the sample: the bubble (the recipe's\n"
            "drive: capillary number, speed, flow rate or film), its injection, the turns of\n"
            "each finger's part of the mold, the cure. A target that cannot be met is\n"
            "reported with the pressures and angles this recipe can reach, and what to change\n"
            "(exit 1). The goal is the design file's \"goal\" section:\n"
            "  \"goal\": {\"fingers\": [{\"length\": \"12mm\", \"angle\": \"90deg\", "
            "\"pressure\": \"35kPa\"}, ...]}\n"
            "With no file, four 12 mm fingers of VPS-32 (R = 1.6 mm, Ca = 3) to 90 degrees at\n"
            "35, 40, 45 and 50 kPa (examples/fig1c_fingers.json).\n\n%s"
            "  --model M           the fingers' inflation model: scaling (Eq. 3, the default),\n"
            "                      energy (energy.h) or fem (fem.h); their limit point bounds\n"
            "                      the fingers\n"
            "uncertainty (a Monte Carlo of the designed recipe, the goal's \"uncertainty\"):\n"
            "  --samples N         draws (default the goal's, else 10000 when asked for)\n"
            "  --seed S            of the draws (default the goal's, else 1)\n"
            "  --threads T         OpenMP threads (default all; the results do not depend on\n"
            "                      it)\n"
            "output:\n"
            "  --progress M        the Monte Carlo's samples and the shape's optimisation on\n"
            "                      stderr: auto (a bar on a terminal, else a line a tenth),\n"
            "                      json (an object a step) or none\n"
            "  --format F          table (default) or json\n"
            "  --out DIR           design.json (the designed actuator: bubblecast rod\n"
            "                      --scenario free DIR/design.json simulates it), recipe.md\n"
            "                      (the bench recipe), program.json, sequence.csv,\n"
            "                      sequence.png and .svg (every finger's angle against\n"
            "                      pressure), membrane_band.png and .svg (the membranes along\n"
            "                      the sample with their 95%% band, with --samples), run.json\n",
            cli_cast_options_help);
}

/* The bundled goal: examples/fig1c_fingers.json. */
static void default_goal(bc_design *d)
{
    bc_material_find("VPS-32", &d->cast.material);
    d->cast.radius = 1.6e-3;
    d->cast.drive = BC_DRIVE_CA;
    d->cast.ca = 3;
    d->cast.inject_time = 60;
    d->has_cast = 1;
    d->has_goal = 1;
    d->goal.n = 4;
    for (int k = 0; k < 4; k++) {
        d->goal.finger[k].length = 12e-3;
        d->goal.finger[k].angle = PI / 2;
        d->goal.finger[k].pressure = 35e3 + 5e3 * k;
    }
}

static cJSON *finger_json(const bc_program_finger *t, const bc_program_finger_recipe *r)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "from", r->from);
    cJSON_AddNumberToObject(o, "to", r->to);
    cJSON_AddNumberToObject(o, "length", t->length);
    cJSON_AddNumberToObject(o, "angle", t->angle);
    cJSON_AddNumberToObject(o, "pressure", t->pressure);
    cJSON_AddNumberToObject(o, "kappa", r->kappa);
    cJSON_AddNumberToObject(o, "h_f", r->h_f);
    cJSON_AddBoolToObject(o, "feasible", r->feasible);
    if (r->feasible)
        cJSON_AddNumberToObject(o, "wait", r->wait_time);
    else
        cJSON_AddNullToObject(o, "wait");
    cJSON_AddNumberToObject(o, "order", r->order);
    cJSON_AddNumberToObject(o, "h_f_min", r->h_f_min);
    cJSON_AddNumberToObject(o, "h_f_max", r->h_f_max);
    cJSON_AddNumberToObject(o, "pressure_min", r->p_min);
    cJSON_AddNumberToObject(o, "pressure_max", r->p_max);
    cJSON_AddNumberToObject(o, "angle_min", r->angle_min);
    cJSON_AddNumberToObject(o, "angle_max", r->angle_max);
    cli_json_add(o, "flags", cli_flags_json(r->flags));
    return o;
}

typedef struct design_run {
    int energy; /* the inflation model: 0 the scaling law, else bc_program_model */
    bc_program_inflation edef;
    bc_program_finger target[BC_PROGRAM_MAX_FINGERS];
    bc_program_fingers_result res;
    bc_scaling_law law;
    int mc_on;
    /* a target shape (the goal's "shape"): its definition, result and the achieved rod */
    int shape_mode;
    bc_program_shape_def sdef;
    bc_program_shape_result sres;
    double achieved[3 * 10001];
    bc_program_scatter scatter;
    int samples, seed, threads;
    bc_program_mc_result mc;
    double angles[BC_PROGRAM_MAX_FINGERS][BC_PROGRAM_MAX_FINGERS]; ///< [finger][at P_j]
} design_run;

static cJSON *band_json(const bc_program_band *b)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "mean", b->mean);
    cJSON_AddNumberToObject(o, "sd", b->sd);
    cJSON_AddNumberToObject(o, "q025", b->q025);
    cJSON_AddNumberToObject(o, "median", b->q500);
    cJSON_AddNumberToObject(o, "q975", b->q975);
    return o;
}

/* The bubble of a design: its capillary number, speed, flow rate, film and times. */
static cJSON *bubble_json(const bc_program_fingers_result *r)
{
    cJSON *b = cJSON_CreateObject();
    cJSON_AddNumberToObject(b, "ca", r->ca);
    cJSON_AddNumberToObject(b, "speed", r->speed);
    cJSON_AddNumberToObject(b, "flow_rate", r->flow_rate);
    cJSON_AddNumberToObject(b, "h_i", r->h_i);
    cJSON_AddNumberToObject(b, "inject_at", r->inject_time);
    cJSON_AddNumberToObject(b, "leaves_at", r->injection_end);
    return b;
}

static cJSON *shape_json(const bc_design *d, const design_run *dr)
{
    const bc_program_shape_result *s = &dr->sres;
    const bc_program_fingers_result *r = &dr->res;
    cJSON *j = cJSON_CreateObject();
    cJSON_AddStringToObject(j, "goal", "shape");
    cJSON_AddStringToObject(j, "model", "scaling, rod");
    cJSON_AddStringToObject(j, "material", d->cast.material.name);
    cJSON_AddNumberToObject(j, "radius", d->cast.radius);
    cJSON_AddNumberToObject(j, "length", dr->sdef.length);
    cJSON_AddNumberToObject(j, "pressure", dr->sdef.pressure);
    cJSON_AddBoolToObject(j, "gravity", dr->sdef.gravity);
    cJSON *sa = cJSON_AddArrayToObject(j, "segments");
    for (int k = 0; k < s->segments; k++) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddNumberToObject(o, "from", r->finger[k].from);
        cJSON_AddNumberToObject(o, "to", r->finger[k].to);
        cJSON_AddNumberToObject(o, "wait", s->wait_time[k]);
        cJSON_AddNumberToObject(o, "h_f", s->h_f[k]);
        cJSON_AddNumberToObject(o, "kappa", s->kappa[k]);
        cJSON_AddNumberToObject(o, "bending_stiffness", s->bending_stiffness[k]);
        cli_json_push(sa, o);
    }
    if (s->controls) {
        cJSON_AddNumberToObject(j, "controls", s->controls);
        cli_json_add(j, "control_kappa", cJSON_CreateDoubleArray(s->control_kappa, s->controls));
    }
    cJSON_AddNumberToObject(j, "wait_min", s->wait_min);
    cJSON_AddNumberToObject(j, "wait_max", s->wait_max);
    cJSON_AddNumberToObject(j, "rms", s->rms);
    /* the best the waiting times' range allows; "reached" when within 1e-3 L */
    cJSON_AddBoolToObject(j, "reached", s->rms <= 1e-3);
    cJSON_AddNumberToObject(j, "max_error", s->max_error);
    cJSON_AddNumberToObject(j, "evaluations", s->evaluations);
    cJSON_AddNumberToObject(j, "nlopt_status", s->nlopt_status);
    cli_json_add(j, "bubble", bubble_json(r));
    cJSON_AddNumberToObject(j, "cure_time", r->cure_time);
    int n1 = dr->sdef.nodes + 1;
    cJSON *cl = cJSON_AddArrayToObject(j, "centerline");
    for (int i = 0; i < n1; i++)
        cli_json_push(cl, cJSON_CreateDoubleArray(dr->achieved + 3 * i, 3));
    return j;
}

static void print_shape(const bc_design *d, const design_run *dr)
{
    const bc_program_shape_result *s = &dr->sres;
    printf("design (target shape, scaling law and rod): %s, R = %.4g mm, L = %.4g mm, %d "
           "segments at %.4g kPa%s\n",
           d->cast.material.name, d->cast.radius * 1e3, dr->sdef.length * 1e3, s->segments,
           dr->sdef.pressure / 1e3, dr->sdef.gravity ? ", with gravity" : "");
    printf("%8s %10s %10s %10s %10s %11s %12s\n", "segment", "from [mm]", "to [mm]", "tau_w [s]",
           "h_f [um]", "kappa [1/m]", "B [N m^2]");
    for (int k = 0; k < s->segments; k++)
        printf("%8d %10.4g %10.4g %10.2f %10.4g %11.5g %12.4g\n", k, dr->res.finger[k].from * 1e3,
               dr->res.finger[k].to * 1e3, s->wait_time[k], s->h_f[k] * 1e6, s->kappa[k],
               s->bending_stiffness[k]);
    printf("shape error: rms %.3g mm (%.2g L), largest %.3g mm; %d rod solves, NLopt status %d, "
           "%.3g s; waiting times within %.4g to %.4g s\n",
           s->rms * dr->sdef.length * 1e3, s->rms, s->max_error * dr->sdef.length * 1e3,
           s->evaluations, s->nlopt_status, s->time_s, s->wait_min, s->wait_max);
    if (s->rms > 1e-3)
        printf("note: the target is not reached (rms above 1e-3 L): this is the closest shape "
               "the waiting times' range allows; segments at a bound of the range: the target "
               "needs a bend this recipe cannot give there\n");
}

static cJSON *result_json(const bc_design *d, const design_run *dr)
{
    if (dr->shape_mode)
        return shape_json(d, dr);
    const bc_program_fingers_result *r = &dr->res;
    cJSON *j = cJSON_CreateObject();
    cJSON_AddStringToObject(j, "goal", "fingers");
    cJSON_AddStringToObject(j, "model",
                            dr->energy == BC_PROGRAM_FEM      ? "fem"
                            : dr->energy == BC_PROGRAM_ENERGY ? "energy"
                                                              : "scaling");
    cJSON_AddBoolToObject(j, "feasible", r->feasible);
    if (!r->feasible)
        cJSON_AddStringToObject(j, "message", r->message);
    cJSON_AddStringToObject(j, "material", d->cast.material.name);
    cJSON_AddNumberToObject(j, "radius", d->cast.radius);
    cJSON_AddNumberToObject(j, "length", r->length);
    cJSON *fa = cJSON_AddArrayToObject(j, "fingers");
    for (int k = 0; k < r->n; k++)
        cli_json_push(fa, finger_json(&dr->target[k], &r->finger[k]));
    cli_json_add(j, "bubble", bubble_json(r));
    cJSON_AddNumberToObject(j, "first_turn", r->first_turn);
    cJSON_AddNumberToObject(j, "cure_time", r->cure_time);
    if (dr->mc_on) {
        const bc_program_mc_result *m = &dr->mc;
        cJSON *u = cJSON_AddObjectToObject(j, "uncertainty");
        const bc_program_scatter *sc = &dr->scatter;
        cJSON *so = cJSON_AddObjectToObject(u, "scatter");
        cJSON_AddNumberToObject(so, "mu0", sc->mu0);
        cJSON_AddNumberToObject(so, "cure_time", sc->cure_time);
        cJSON_AddNumberToObject(so, "exponent", sc->exponent);
        cJSON_AddNumberToObject(so, "shear_modulus", sc->shear_modulus);
        cJSON_AddNumberToObject(so, "radius", sc->radius);
        cJSON_AddNumberToObject(so, "timing", sc->timing);
        cJSON_AddNumberToObject(so, "speed", sc->speed);
        cJSON_AddStringToObject(so, "distribution", sc->uniform ? "uniform" : "normal");
        cJSON_AddNumberToObject(u, "samples", m->samples);
        cJSON_AddNumberToObject(u, "seed", dr->seed);
        cJSON_AddNumberToObject(u, "castable", m->castable);
        cJSON_AddNumberToObject(u, "in_order", m->in_order);
        cli_json_add(u, "h_i", band_json(&m->h_i));
        cJSON *ua = cJSON_AddArrayToObject(u, "fingers");
        for (int k = 0; k < r->n; k++) {
            cJSON *fo = cJSON_CreateObject();
            cli_json_add(fo, "h_f", band_json(&m->h_f[k]));
            cli_json_add(fo, "pressure", band_json(&m->pressure[k]));
            cJSON *ka = cJSON_AddArrayToObject(fo, "kappa");
            for (int q = 0; q < BC_PROGRAM_MC_PRESSURES; q++)
                cli_json_push(ka, band_json(&m->kappa[k][q]));
            cli_json_push(ua, fo);
        }
        cli_json_add(u, "kappa_pressure",
                     cJSON_CreateDoubleArray(m->kappa_pressure, BC_PROGRAM_MC_PRESSURES));
    }
    /* the predicted angle of every finger at every activation pressure */
    cJSON *sq = cJSON_AddArrayToObject(j, "sequence");
    for (int q = 0; q < r->n; q++) {
        cJSON *row = cJSON_CreateObject();
        cJSON_AddNumberToObject(row, "pressure", dr->target[q].pressure);
        double a[BC_PROGRAM_MAX_FINGERS];
        for (int k = 0; k < r->n; k++)
            a[k] = dr->angles[k][q];
        cli_json_add(row, "angles", cJSON_CreateDoubleArray(a, r->n));
        cli_json_push(sq, row);
    }
    return j;
}

static void print_table(const bc_design *d, const design_run *dr)
{
    const bc_program_fingers_result *r = &dr->res;
    printf("design (fingers, %s): %s, R = %.4g mm, %d fingers over %.4g mm\n",
           dr->energy == BC_PROGRAM_FEM      ? "the FEM"
           : dr->energy == BC_PROGRAM_ENERGY ? "energy model"
                                             : "scaling law",
           d->cast.material.name, d->cast.radius * 1e3, r->n, r->length * 1e3);
    printf("%7s %9s %9s %9s %11s %10s %10s %6s\n", "finger", "L [mm]", "angle", "P [kPa]",
           "kappa [1/m]", "h_f [um]", "tau_w [s]", "order");
    for (int k = 0; k < r->n; k++) {
        const bc_program_finger_recipe *f = &r->finger[k];
        char w[32];
        if (f->feasible)
            snprintf(w, sizeof w, "%.2f", f->wait_time);
        else
            snprintf(w, sizeof w, "-");
        printf("%7d %9.4g %9.4g %9.4g %11.5g %10.4g %10s %6d\n", k, dr->target[k].length * 1e3,
               dr->target[k].angle * 180 / PI, dr->target[k].pressure / 1e3, f->kappa, f->h_f * 1e6,
               w, f->order);
    }
    printf("bubble: Ca = %.4g, %.4g mm/s (syringe pump %.4g uL/s), film h_i = %.4g um; injected "
           "at %.4g s, out of the sample at %.4g s; cure at %.4g s\n",
           r->ca, r->speed * 1e3, r->flow_rate * 1e9, r->h_i * 1e6, r->inject_time,
           r->injection_end, r->cure_time);
    if (!r->feasible)
        return;
    if (dr->mc_on) {
        const bc_program_mc_result *m = &dr->mc;
        printf("scatter (%d samples, seed %d, %s): %d castable; the fingers close in order in "
               "%.2f%% of them\n",
               m->samples, dr->seed, dr->scatter.uniform ? "uniform" : "normal", m->castable,
               100 * m->in_order);
        for (int k = 0; k < r->n; k++)
            printf("  finger %d: h_f %.4g um [%.4g, %.4g], activates at %.4g kPa [%.4g, %.4g] "
                   "(median [95%%])\n",
                   k, m->h_f[k].q500 * 1e6, m->h_f[k].q025 * 1e6, m->h_f[k].q975 * 1e6,
                   m->pressure[k].q500 / 1e3, m->pressure[k].q025 / 1e3, m->pressure[k].q975 / 1e3);
    }
    printf("predicted angles [deg] at each activation pressure%s:\n%9s",
           dr->energy ? " (nan: past the finger's limit point)" : "", "P [kPa]");
    for (int k = 0; k < r->n; k++)
        printf(" %9s%d", "finger ", k);
    printf("\n");
    for (int q = 0; q < r->n; q++) {
        printf("%9.4g", dr->target[q].pressure / 1e3);
        for (int k = 0; k < r->n; k++)
            printf(" %10.4g", dr->angles[k][q] * 180 / PI);
        printf("\n");
    }
}

/* The bench recipe, in Markdown. */
static void write_recipe(FILE *f, const bc_design *d, const design_run *dr)
{
    const bc_program_fingers_result *r = &dr->res;
    const bc_material *m = &d->cast.material;
    if (dr->shape_mode)
        fprintf(f, "# Bench recipe: %d segments that bend into the target shape at %.4g kPa\n\n",
                r->n, dr->sdef.pressure / 1e3);
    else
        fprintf(f, "# Bench recipe: %d fingers that close one after another\n\n", r->n);
    fprintf(f,
            "Material %s (G = %.4g kPa, mu0 = %.4g Pa s, tau_c = %.4g s, n = %.4g). A straight "
            "tube of radius %.4g mm and length %.4g mm, cut into %d parts that can each be "
            "turned about the tube's axis:\n\n",
            m->name, m->shear_modulus / 1e3, m->mu0, m->cure_time, m->exponent,
            d->cast.radius * 1e3, r->length * 1e3, r->n);
    fprintf(f, "| %s | from [mm] | to [mm] | %s | membrane h_f [um] | turn at [s] |\n",
            dr->shape_mode ? "segment" : "finger", dr->shape_mode ? "natural bend at P" : "target");
    fprintf(f, "|---|---|---|---|---|---|\n");
    for (int k = 0; k < r->n; k++) {
        const bc_program_finger_recipe *q = &r->finger[k];
        fprintf(f, "| %d | %.4g | %.4g | %.4g deg at %.4g kPa | %.4g | %.2f |\n", k, q->from * 1e3,
                q->to * 1e3, dr->target[k].angle * 180 / PI, dr->target[k].pressure / 1e3,
                q->h_f * 1e6, q->wait_time);
    }
    fprintf(f, "\nSteps (times from mixing):\n\n");
    int step = 1;
    fprintf(f, "%d. t = 0 s: mix the elastomer. It cures at t = %.4g s.\n", step++, m->cure_time);
    fprintf(f, "%d. Fill the tube with the melt, all parts aligned, the sample horizontal.\n",
            step++);
    fprintf(f,
            "%d. t = %.4g s: blow the bubble through at %.4g mm/s (syringe pump %.4g uL/s, "
            "capillary number %.4g): it deposits a film of %.4g um and leaves the far end at "
            "t = %.4g s.\n",
            step++, r->inject_time, r->speed * 1e3, r->flow_rate * 1e9, r->ca, r->h_i * 1e6,
            r->injection_end);
    int idx[BC_PROGRAM_MAX_FINGERS];
    for (int k = 0; k < r->n; k++)
        idx[k] = k;
    for (int a = 1; a < r->n; a++) /* by time */
        for (int b = a; b > 0 && r->finger[idx[b]].wait_time < r->finger[idx[b - 1]].wait_time;
             b--) {
            int t = idx[b];
            idx[b] = idx[b - 1];
            idx[b - 1] = t;
        }
    for (int q = 0; q < r->n; q++) {
        int k = idx[q];
        fprintf(f,
                "%d. t = %.2f s: turn finger %d's part by a full turn (360 deg) about the tube's "
                "axis (its film restarts its final drainage then: membrane %.4g um).\n",
                step++, r->finger[k].wait_time, k, r->finger[k].h_f * 1e6);
    }
    fprintf(f, "%d. t = %.4g s: cured; demold.\n\n", step++, m->cure_time);
    fprintf(f,
            "Check: every turn comes after the bubble has left the sample (%.4g s) and before "
            "the cure (%.4g s): the first at %.2f s, the last at %.2f s.\n\n",
            r->injection_end, m->cure_time, r->finger[idx[0]].wait_time,
            r->finger[idx[r->n - 1]].wait_time);
    if (dr->mc_on) {
        const bc_program_mc_result *mc = &dr->mc;
        const bc_program_scatter *sc = &dr->scatter;
        fprintf(f,
                "Scatter (%s: mu0 %.3g%%, tau_c %.3g s, n %.3g, G %.3g%%, R %.3g um, each turn "
                "%.3g s, the bubble's speed %.3g%%), %d samples: the fingers close in the "
                "designed order in %.2f%% of the %d castable ones.\n\n",
                sc->uniform ? "uniform draws, half-ranges" : "normal draws, standard deviations",
                100 * sc->mu0, sc->cure_time, sc->exponent, 100 * sc->shear_modulus,
                sc->radius * 1e6, sc->timing, 100 * sc->speed, mc->samples, 100 * mc->in_order,
                mc->castable);
        fprintf(f, "| finger | h_f [um], median [95%%] | activates at [kPa], median [95%%] |\n"
                   "|---|---|---|\n");
        for (int k = 0; k < r->n; k++)
            fprintf(f, "| %d | %.4g [%.4g, %.4g] | %.4g [%.4g, %.4g] |\n", k, mc->h_f[k].q500 * 1e6,
                    mc->h_f[k].q025 * 1e6, mc->h_f[k].q975 * 1e6, mc->pressure[k].q500 / 1e3,
                    mc->pressure[k].q025 / 1e3, mc->pressure[k].q975 / 1e3);
        fprintf(f, "\n");
    }
    if (dr->shape_mode) {
        fprintf(f,
                "Predicted at %.4g kPa (the scaling law and the rod%s): the centerline within "
                "%.3g mm of the target's points (root mean square; the largest %.3g mm).\n",
                dr->sdef.pressure / 1e3, dr->sdef.gravity ? ", with its weight" : "",
                dr->sres.rms * dr->sdef.length * 1e3, dr->sres.max_error * dr->sdef.length * 1e3);
        return;
    }
    fprintf(f, "Predicted, on one pressure ramp (%s):\n\n| P [kPa] |",
            dr->energy ? "the energy model or the FEM; nan past a limit point"
                       : "the scaling law, Eq. 3");
    for (int k = 0; k < r->n; k++)
        fprintf(f, " finger %d [deg] |", k);
    fprintf(f, "\n|---|");
    for (int k = 0; k < r->n; k++)
        fprintf(f, "---|");
    fprintf(f, "\n");
    for (int q = 0; q < r->n; q++) {
        fprintf(f, "| %.4g |", dr->target[q].pressure / 1e3);
        for (int k = 0; k < r->n; k++)
            fprintf(f, " %.4g |", dr->angles[k][q] * 180 / PI);
        fprintf(f, "\n");
    }
}

typedef struct recipe_text {
    const bc_design *d;
    const design_run *dr;
} recipe_text;

static void recipe_writer(FILE *f, const void *ctx)
{
    const recipe_text *t = ctx;
    write_recipe(f, t->d, t->dr);
}

/* The designed actuator as a design file: the input's material and cast (tau_w the first
 * finger's, the injection time resolved), a straight mold whose segments take the other
 * fingers' waiting times, the goal kept. Read back by bc_design_parse as a check. */
static cJSON *designed(const bc_design *d, const design_run *dr)
{
    const bc_program_fingers_result *r = &dr->res;
    char *text = bc_design_to_json(d);
    cJSON *j = text ? cJSON_Parse(text) : NULL;
    bc_io_free(text);
    if (!j)
        return NULL;
    cJSON_DeleteItemFromObject(j, "description");
    char desc[256];
    snprintf(desc, sizeof desc,
             "%d fingers designed by bubblecast design: %s, R = %.4g mm, %.4g mm in all", r->n,
             d->cast.material.name, d->cast.radius * 1e3, r->length * 1e3);
    cJSON_AddStringToObject(j, "description", desc);
    cJSON *c = cJSON_GetObjectItemCaseSensitive(j, "cast");
    cJSON_DeleteItemFromObject(c, "wait");
    cJSON_AddNumberToObject(c, "wait", r->finger[0].wait_time);
    cJSON_DeleteItemFromObject(c, "inject_at");
    cJSON_AddNumberToObject(c, "inject_at", r->inject_time);
    cJSON_DeleteItemFromObject(j, "mold");
    cJSON *mo = cJSON_AddObjectToObject(j, "mold");
    double up[3] = {0, 0, 1};
    cli_json_add(mo, "up", cJSON_CreateDoubleArray(up, 3));
    cJSON *pa = cJSON_AddArrayToObject(mo, "pieces");
    cJSON *line = cJSON_CreateObject();
    cJSON_AddStringToObject(line, "type", "line");
    cJSON_AddNumberToObject(line, "length", r->length);
    cli_json_push(pa, line);
    if (r->n > 1) {
        cJSON *sa = cJSON_AddArrayToObject(mo, "segments");
        for (int k = 1; k < r->n; k++) {
            cJSON *so = cJSON_CreateObject();
            cJSON_AddNumberToObject(so, "from", r->finger[k].from);
            cJSON_AddNumberToObject(so, "to", r->finger[k].to);
            cJSON *sc = cJSON_AddObjectToObject(so, "cast");
            cJSON_AddNumberToObject(sc, "wait", r->finger[k].wait_time);
            cli_json_push(sa, so);
        }
    }
    return j;
}

static int write_sequence(const char *dir, const bc_design *d, const design_run *dr)
{
    const bc_program_fingers_result *r = &dr->res;
    double pmax = 0;
    for (int k = 0; k < r->n; k++)
        pmax = fmax(pmax, dr->target[k].pressure);
    enum { NP = 201 };
    static double p[NP], a[BC_PROGRAM_MAX_FINGERS][NP];
    for (int i = 0; i < NP; i++) {
        p[i] = 1.25 * pmax * i / (NP - 1);
        for (int k = 0; k < r->n && !dr->energy; k++)
            a[k][i] = i == 0 ? 0
                             : bc_program_finger_angle(&d->cast, &dr->law, &r->finger[k], p[i]) *
                                   180 / PI;
    }
    for (int k = 0; k < r->n && dr->energy; k++) {
        /* one cast and one continuation per finger; NaN past its limit point */
        a[k][0] = 0;
        if (bc_program_finger_sweep_model(&d->cast, &dr->edef, &r->finger[k], p[NP - 1], NP - 1,
                                          a[k] + 1))
            return cli_error(CLI_FAILED, "the %s's sweep: %s",
                             dr->energy == BC_PROGRAM_FEM ? "FEM" : "energy model",
                             bc_last_error());
        for (int i = 1; i < NP; i++)
            a[k][i] *= 180 / PI;
    }
    char tmp[4096];
    FILE *f = cli_file_open(dir, "sequence.csv", tmp, sizeof tmp);
    if (!f)
        return CLI_FAILED;
    fprintf(f, "pressure_Pa");
    for (int k = 0; k < r->n; k++)
        fprintf(f, ",finger_%d_angle_deg", k);
    fprintf(f, "\n");
    for (int i = 0; i < NP; i++) {
        fprintf(f, "%.10g", p[i]);
        for (int k = 0; k < r->n; k++)
            fprintf(f, ",%.10g", a[k][i]);
        fprintf(f, "\n");
    }
    if (cli_file_commit(f, dir, "sequence.csv", tmp))
        return CLI_FAILED;
    bc_plot_def pd = bc_plot_def_default();
    pd.title = "Fingers closing one after another on one pressure ramp";
    pd.xlabel = "pressure P [kPa]";
    pd.ylabel = "bend angle [deg]";
    pd.ymin = 0;
    pd.ymax = 1.2 * 180;
    bc_plot *pl = NULL;
    if (bc_plot_create(&pd, &pl) != BC_OK)
        return cli_error(CLI_FAILED, "%s", bc_last_error());
    static double pk[NP];
    for (int i = 0; i < NP; i++)
        pk[i] = p[i] / 1e3;
    for (int k = 0; k < r->n; k++) {
        char label[48];
        snprintf(label, sizeof label, "finger %d", k);
        int m = 0;
        while (m < NP && a[k][m] <= pd.ymax)
            m++;
        bc_plot_add_colored(pl, pk, a[k], m, label, BC_PLOT_LINE, k);
        double tx = dr->target[k].pressure / 1e3, ty = dr->target[k].angle * 180 / PI;
        bc_plot_add_colored(pl, &tx, &ty, 1, NULL, BC_PLOT_MARKERS, k);
    }
    int s = cli_save_plot(pl, dir, "sequence");
    bc_plot_destroy(pl);
    return s;
}

/* The membranes along the sample, as the paper's Fig. 2d shows h_f along a cast sample:
 * each finger's designed value, the Monte Carlo's median and its 95% band. */
static int write_band(const char *dir, const design_run *dr)
{
    const bc_program_fingers_result *r = &dr->res;
    int n = r->n, np = 2 * n;
    double x[2 * BC_PROGRAM_MAX_FINGERS], y[4][2 * BC_PROGRAM_MAX_FINGERS];
    for (int k = 0; k < n; k++) {
        x[2 * k] = r->finger[k].from * 1e3;
        x[2 * k + 1] = r->finger[k].to * 1e3;
        double v[4] = {r->finger[k].h_f, dr->mc.h_f[k].q500, dr->mc.h_f[k].q025,
                       dr->mc.h_f[k].q975};
        for (int c = 0; c < 4; c++)
            y[c][2 * k] = y[c][2 * k + 1] = v[c] * 1e6;
    }
    bc_plot_def pd = bc_plot_def_default();
    pd.title = "Membrane along the sample: design, median and 95% band";
    pd.xlabel = "position along the sample [mm]";
    pd.ylabel = "membrane h_{f} [um]";
    bc_plot *pl = NULL;
    if (bc_plot_create(&pd, &pl) != BC_OK)
        return cli_error(CLI_FAILED, "%s", bc_last_error());
    bc_plot_add_band(pl, x, y[2], y[3], np, "95% band", 1);
    bc_plot_add_colored(pl, x, y[1], np, "median", BC_PLOT_LINE, 1);
    bc_plot_add_colored(pl, x, y[0], np, "designed", BC_PLOT_LINE, 0);
    int s = cli_save_plot(pl, dir, "membrane_band");
    bc_plot_destroy(pl);
    if (s)
        return s;
    /* each finger's bend against pressure: the median and the 95% band */
    pd.title = "Bend angle against pressure: median and 95% band of the scatter";
    pd.xlabel = "pressure P [kPa]";
    pd.ylabel = "bend angle [deg]";
    pd.ymin = 0;
    pd.ymax = 216;
    if (bc_plot_create(&pd, &pl) != BC_OK)
        return cli_error(CLI_FAILED, "%s", bc_last_error());
    /* the bands (drawn under the medians; the plot clips them at its axes) */
    double px[BC_PROGRAM_MC_PRESSURES + 1], a[3][BC_PROGRAM_MC_PRESSURES + 1];
    double band[2][BC_PROGRAM_MC_PRESSURES + 1];
    for (int pass = 0; pass < 2; pass++)
        for (int k = 0; k < n; k++) {
            double L = r->finger[k].to - r->finger[k].from;
            px[0] = 0;
            a[0][0] = a[1][0] = a[2][0] = band[0][0] = band[1][0] = 0;
            int m = 1;
            for (int q = 0; q < BC_PROGRAM_MC_PRESSURES; q++) {
                const bc_program_band *bd = &dr->mc.kappa[k][q];
                if (bd->q025 * L * 180 / PI > pd.ymax)
                    break;
                px[m] = dr->mc.kappa_pressure[q] / 1e3;
                /* beyond the axes a curve stops (NaN: a break) */
                double v[3] = {bd->q500, bd->q025, bd->q975};
                for (int c = 0; c < 3; c++)
                    a[c][m] = v[c] * L * 180 / PI <= pd.ymax ? v[c] * L * 180 / PI : NAN;
                band[0][m] = v[1] * L * 180 / PI;
                band[1][m] = v[2] * L * 180 / PI;
                m++;
            }
            char label[48];
            snprintf(label, sizeof label, "finger %d", k);
            if (pass == 1) {
                bc_plot_add_colored(pl, px, a[0], m, label, BC_PLOT_LINE, k);
            } else if (m >= 2) {
                bc_plot_add_band(pl, px, band[0], band[1], m, NULL, k);
            }
        }
    s = cli_save_plot(pl, dir, "sequence_band");
    bc_plot_destroy(pl);
    return s;
}

/* The target's points and the achieved centerline, from the side (x-y), and as CSV. */
static int write_shape(const char *dir, const bc_design *d, const design_run *dr)
{
    const bc_design_shape *g = &d->goal.shape;
    int n1 = dr->sdef.nodes + 1;
    char tmp[4096];
    FILE *f = cli_file_open(dir, "shape.csv", tmp, sizeof tmp);
    if (!f)
        return CLI_FAILED;
    fprintf(f, "s_m,x_m,y_m,z_m\n");
    for (int i = 0; i < n1; i++)
        fprintf(f, "%.10g,%.10g,%.10g,%.10g\n", dr->sdef.length * i / (n1 - 1), dr->achieved[3 * i],
                dr->achieved[3 * i + 1], dr->achieved[3 * i + 2]);
    if (cli_file_commit(f, dir, "shape.csv", tmp))
        return CLI_FAILED;
    bc_plot_def pd = cli_shape_plot_def("Target shape (markers) and the designed actuator (line)");
    bc_plot *pl = NULL;
    if (bc_plot_create(&pd, &pl) != BC_OK)
        return cli_error(CLI_FAILED, "%s", bc_last_error());
    static double x[10001], y[10001];
    for (int i = 0; i < n1; i++) {
        x[i] = dr->achieved[3 * i] * 1e3;
        y[i] = dr->achieved[3 * i + 1] * 1e3;
    }
    bc_plot_add_colored(pl, x, y, n1, "designed", BC_PLOT_LINE, 0);
    static double tx[BC_DESIGN_MAX_POINTS], ty[BC_DESIGN_MAX_POINTS];
    for (int i = 0; i < g->npoints; i++) {
        tx[i] = g->points[3 * i] * 1e3;
        ty[i] = g->points[3 * i + 1] * 1e3;
    }
    bc_plot_add_colored(pl, tx, ty, g->npoints, "target", BC_PLOT_MARKERS, 1);
    int s = cli_save_plot(pl, dir, "shape");
    bc_plot_destroy(pl);
    return s;
}

/* The target shape: the optimisation, the achieved rod, the segments as a fingers' result
 * (for the design file and the recipe). */
static int run_shape(bc_design *design, design_run *dr)
{
    const bc_design_shape *g = &design->goal.shape;
    dr->shape_mode = 1;
    bc_program_shape_def sd = bc_program_shape_def_default();
    sd.length = g->length;
    sd.segments = g->segments;
    sd.controls = g->controls;
    sd.pressure = g->pressure;
    sd.nodes = g->nodes;
    sd.gravity = g->gravity;
    sd.target = g->points;
    sd.target_s = g->has_arc ? g->arc : NULL;
    sd.target_points = g->npoints;
    sd.progress = (bc_program_progress){report_progress, (void *)"shape optimisation"};
    dr->sdef = sd;
    int s = bc_program_shape(&design->cast, &dr->law, &dr->sdef, &dr->sres);
    /* the bar closed at the evaluations it took (the budget is seldom used up) */
    cli_progress("shape optimisation", dr->sres.evaluations, dr->sres.evaluations);
    if (s != BC_OK)
        return cli_error(cli_exit_code(s), "design: %s", bc_last_error());
    if ((s = bc_program_shape_forward(&design->cast, &dr->law, &dr->sdef, dr->sres.wait_time,
                                      dr->achieved)))
        return cli_error(cli_exit_code(s), "design: %s", bc_last_error());
    /* the bubble, as for one finger of the whole length */
    bc_program_finger one = {g->length, 1.0, g->pressure};
    if ((s = bc_program_fingers(&design->cast, &dr->law, &one, 1, &dr->res)))
        return cli_error(cli_exit_code(s), "design: %s", bc_last_error());
    dr->res.n = g->segments;
    dr->res.feasible = 1;
    dr->res.message[0] = '\0';
    for (int k = 0; k < g->segments; k++) {
        bc_program_finger_recipe *q = &dr->res.finger[k];
        memset(q, 0, sizeof *q);
        q->from = g->length * k / g->segments;
        q->to = g->length * (k + 1) / g->segments;
        q->kappa = dr->sres.kappa[k];
        q->h_f = dr->sres.h_f[k];
        q->wait_time = dr->sres.wait_time[k];
        q->feasible = 1;
        q->order = k;
        dr->target[k].length = q->to - q->from;
        dr->target[k].angle = q->kappa * (q->to - q->from);
        dr->target[k].pressure = g->pressure;
    }
    dr->res.first_turn = dr->sres.wait_time[0];
    for (int k = 1; k < g->segments; k++)
        dr->res.first_turn = fmin(dr->res.first_turn, dr->sres.wait_time[k]);
    return CLI_OK;
}

static int write_outputs(const char *dir, int argc, char **argv, const bc_design *d,
                         const design_run *dr, cJSON *result)
{
    int s = cli_make_dir(dir) ? CLI_FAILED : CLI_OK;
    cJSON *des = s == CLI_OK ? designed(d, dr) : NULL;
    if (s == CLI_OK && !des)
        s = cli_error(CLI_FAILED, "the designed design file: out of memory");
    if (s == CLI_OK) {
        /* the design file must read back */
        char *text = bc_json_print(des);
        static bc_design back;
        if (cli_out_of_memory())
            s = cli_error(CLI_FAILED, "the designed design file: out of memory");
        else if (!text || bc_design_parse(text, "design.json", &back) != BC_OK)
            s = cli_error(CLI_FAILED, "the designed design file does not read back: %s",
                          bc_last_error());
        cJSON_free(text);
    }
    if (s == CLI_OK)
        s = cli_write_json(dir, "design.json", des);
    cJSON_Delete(des);
    if (s == CLI_OK)
        s = cli_write_json(dir, "program.json", result);
    recipe_text rt = {d, dr};
    if (s == CLI_OK)
        s = cli_write_text(dir, "recipe.md", recipe_writer, &rt);
    if (s == CLI_OK && !dr->shape_mode)
        s = write_sequence(dir, d, dr);
    if (s == CLI_OK && dr->shape_mode)
        s = write_shape(dir, d, dr);
    if (s == CLI_OK && dr->mc_on)
        s = write_band(dir, dr);
    char *input = bc_design_to_json(d);
    cJSON *in = input ? cJSON_Parse(input) : NULL;
    bc_io_free(input);
    return cli_finish_run(dir, argc, argv, s, in, cJSON_CreateObject(), cJSON_Duplicate(result, 1));
}

/* ---- a gripper and a muscle on one supply ---- */

#define LIFT_STATES 25

typedef struct lift_run {
    bc_program_lift_def def;
    bc_program_lift_result res;
    double p[LIFT_STATES], angle[LIFT_STATES], lift[LIFT_STATES];
} lift_run;

static cJSON *lift_json(const bc_design *d, const lift_run *lr)
{
    const bc_program_lift_result *r = &lr->res;
    const bc_program_finger_recipe *g = &r->gripper.finger[0];
    cJSON *j = cJSON_CreateObject();
    cJSON_AddStringToObject(j, "goal", "lift");
    cJSON_AddStringToObject(j, "model", "scaling, rod (lift scenario)");
    cJSON_AddStringToObject(j, "material", d->cast.material.name);
    cJSON_AddNumberToObject(j, "radius", d->cast.radius);
    cJSON *go = cJSON_AddObjectToObject(j, "gripper");
    cJSON_AddNumberToObject(go, "length", lr->def.gripper_length);
    cJSON_AddNumberToObject(go, "angle", lr->def.gripper_angle);
    cJSON_AddNumberToObject(go, "pressure", lr->def.gripper_pressure);
    cJSON_AddNumberToObject(go, "wait", g->wait_time);
    cJSON_AddNumberToObject(go, "h_f", g->h_f);
    cJSON_AddNumberToObject(go, "kappa", g->kappa);
    cJSON *mo = cJSON_AddObjectToObject(j, "muscle");
    cJSON_AddNumberToObject(mo, "length", lr->def.muscle_length);
    cJSON_AddNumberToObject(mo, "lift", lr->def.lift);
    cJSON_AddNumberToObject(mo, "mass", lr->def.mass);
    cJSON_AddNumberToObject(mo, "pressure", lr->def.muscle_pressure);
    cJSON_AddNumberToObject(mo, "wait", r->muscle_wait);
    cJSON_AddNumberToObject(mo, "h_f", r->muscle_h_f);
    cJSON_AddNumberToObject(mo, "kappa", r->muscle_kappa);
    cJSON_AddNumberToObject(mo, "bending_stiffness", r->muscle_stiffness);
    cJSON_AddNumberToObject(mo, "weight_per_length", r->muscle_weight);
    cJSON_AddNumberToObject(mo, "lift_achieved", r->lift_achieved);
    cJSON_AddNumberToObject(mo, "lift_at_grip", r->lift_at_grip);
    cJSON_AddNumberToObject(mo, "iterations", r->iterations);
    cJSON_AddBoolToObject(j, "planar", lr->def.planar);
    cJSON *b = cJSON_AddObjectToObject(j, "bubble");
    cJSON_AddNumberToObject(b, "ca", r->gripper.ca);
    cJSON_AddNumberToObject(b, "speed", r->gripper.speed);
    cJSON_AddNumberToObject(b, "flow_rate", r->gripper.flow_rate);
    cJSON_AddNumberToObject(b, "h_i", r->gripper.h_i);
    cJSON_AddNumberToObject(b, "inject_at", r->gripper.inject_time);
    cJSON *st = cJSON_AddArrayToObject(j, "states");
    for (int i = 0; i < LIFT_STATES; i++) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddNumberToObject(o, "pressure", lr->p[i]);
        cJSON_AddNumberToObject(o, "gripper_angle", lr->angle[i]);
        cJSON_AddBoolToObject(o, "gripped", lr->angle[i] >= lr->def.gripper_angle * (1 - 1e-12));
        cJSON_AddNumberToObject(o, "lift", lr->lift[i]);
        cli_json_push(st, o);
    }
    return j;
}

static void print_lift(const bc_design *d, const lift_run *lr)
{
    const bc_program_lift_result *r = &lr->res;
    const bc_program_finger_recipe *g = &r->gripper.finger[0];
    printf(
        "design (a gripper and a muscle on one supply, scaling law and rod%s): %s, R = %.4g mm\n",
        lr->def.planar ? ", planar" : "", d->cast.material.name, d->cast.radius * 1e3);
    printf("gripper: %.4g mm fingers to %.4g deg at %.4g kPa: tau_w = %.2f s, h_f = %.4g um\n",
           lr->def.gripper_length * 1e3, lr->def.gripper_angle * 180 / PI,
           lr->def.gripper_pressure / 1e3, g->wait_time, g->h_f * 1e6);
    printf("muscle: %.4g mm lifting %.4g g by %.4g mm at %.4g kPa: tau_w = %.2f s, h_f = %.4g "
           "um (kappa_n %.4g 1/m, B %.4g N m^2, w %.4g N/m); lift %.6g mm (at the gripper's "
           "pressure %.4g mm)\n",
           lr->def.muscle_length * 1e3, lr->def.mass * 1e3, lr->def.lift * 1e3,
           lr->def.muscle_pressure / 1e3, r->muscle_wait, r->muscle_h_f * 1e6, r->muscle_kappa,
           r->muscle_stiffness, r->muscle_weight, r->lift_achieved * 1e3, r->lift_at_grip * 1e3);
    printf("bubble: Ca = %.4g, %.4g mm/s, film h_i = %.4g um, injected at %.4g s\n", r->gripper.ca,
           r->gripper.speed * 1e3, r->gripper.h_i * 1e6, r->gripper.inject_time);
    printf("%10s %14s %8s %10s\n", "P [kPa]", "gripper [deg]", "gripped", "lift [mm]");
    for (int i = 0; i < LIFT_STATES; i++)
        printf("%10.4g %14.4g %8s %10.4g\n", lr->p[i] / 1e3, lr->angle[i] * 180 / PI,
               lr->angle[i] >= lr->def.gripper_angle * (1 - 1e-12) ? "yes" : "no",
               lr->lift[i] * 1e3);
}

/* One of the pair's design files: the input's material and cast, with this tau_w. */
static cJSON *one_recipe(const bc_design *d, double wait, double inject, const char *what)
{
    char *text = bc_design_to_json(d);
    cJSON *j = text ? cJSON_Parse(text) : NULL;
    bc_io_free(text);
    if (!j)
        return NULL;
    cJSON_DeleteItemFromObject(j, "goal");
    cJSON_DeleteItemFromObject(j, "mold");
    cJSON_DeleteItemFromObject(j, "description");
    cJSON_AddStringToObject(j, "description", what);
    cJSON *c = cJSON_GetObjectItemCaseSensitive(j, "cast");
    cJSON_DeleteItemFromObject(c, "wait");
    cJSON_AddNumberToObject(c, "wait", wait);
    cJSON_DeleteItemFromObject(c, "inject_at");
    cJSON_AddNumberToObject(c, "inject_at", inject);
    return j;
}

typedef struct lift_text {
    const bc_design *d;
    const lift_run *lr;
} lift_text;

static void lift_states_csv(FILE *f, const void *ctx)
{
    const lift_run *lr = ((const lift_text *)ctx)->lr;
    fprintf(f, "pressure_Pa,gripper_angle_rad,lift_m\n");
    for (int i = 0; i < LIFT_STATES; i++)
        fprintf(f, "%.10g,%.10g,%.10g\n", lr->p[i], lr->angle[i], lr->lift[i]);
}

static void lift_recipe(FILE *f, const void *ctx)
{
    const bc_design *d = ((const lift_text *)ctx)->d;
    const lift_run *lr = ((const lift_text *)ctx)->lr;
    const bc_program_lift_result *r = &lr->res;
    const bc_material *m = &d->cast.material;
    fprintf(f, "# Bench recipe: a gripper and a muscle on one supply\n\n");
    fprintf(f,
            "Two casts of %s (G = %.4g kPa, mu0 = %.4g Pa s, tau_c = %.4g s) in straight "
            "tubes of radius %.4g mm, each: mix at t = 0 s, fill, blow the bubble at t = "
            "%.4g s at %.4g mm/s (syringe pump %.4g uL/s, capillary number %.4g: a film of "
            "%.4g um), turn the tube a full turn (360 deg) about its axis at its tau_w, cure "
            "until t = %.4g s.\n\n",
            m->name, m->shear_modulus / 1e3, m->mu0, m->cure_time, d->cast.radius * 1e3,
            r->gripper.inject_time, r->gripper.speed * 1e3, r->gripper.flow_rate * 1e9,
            r->gripper.ca, r->gripper.h_i * 1e6, m->cure_time);
    fprintf(f, "| part | length [mm] | turn at tau_w [s] | membrane h_f [um] | does |\n"
               "|---|---|---|---|---|\n");
    fprintf(f, "| gripper fingers | %.4g | %.2f | %.4g | close to %.4g deg at %.4g kPa |\n",
            lr->def.gripper_length * 1e3, r->gripper.finger[0].wait_time,
            r->gripper.finger[0].h_f * 1e6, lr->def.gripper_angle * 180 / PI,
            lr->def.gripper_pressure / 1e3);
    fprintf(f, "| muscle | %.4g | %.2f | %.4g | lifts %.4g g by %.4g mm at %.4g kPa |\n\n",
            lr->def.muscle_length * 1e3, r->muscle_wait, r->muscle_h_f * 1e6, lr->def.mass * 1e3,
            lr->def.lift * 1e3, lr->def.muscle_pressure / 1e3);
    fprintf(f, "Predicted on one supply, the pressure ramped from 0:\n\n"
               "| P [kPa] | gripper [deg] | gripped | lift [mm] |\n|---|---|---|---|\n");
    for (int i = 0; i < LIFT_STATES; i++)
        fprintf(f, "| %.4g | %.4g | %s | %.4g |\n", lr->p[i] / 1e3, lr->angle[i] * 180 / PI,
                lr->angle[i] >= lr->def.gripper_angle * (1 - 1e-12) ? "yes" : "no",
                lr->lift[i] * 1e3);
}

static int write_lift(const char *dir, int argc, char **argv, const bc_design *d,
                      const lift_run *lr, cJSON *result)
{
    const bc_program_lift_result *r = &lr->res;
    int s = cli_make_dir(dir) ? CLI_FAILED : CLI_OK;
    char what[256];
    const char *names[2] = {"gripper.json", "muscle.json"};
    for (int q = 0; q < 2 && s == CLI_OK; q++) {
        if (q == 0)
            snprintf(what, sizeof what,
                     "the gripper designed by bubblecast design: %.4g mm fingers to %.4g deg at "
                     "%.4g kPa (bubblecast rod --scenario free --length %.4gmm)",
                     lr->def.gripper_length * 1e3, lr->def.gripper_angle * 180 / PI,
                     lr->def.gripper_pressure / 1e3, lr->def.gripper_length * 1e3);
        else
            snprintf(what, sizeof what,
                     "the muscle designed by bubblecast design: %.4g mm lifting %.4g g by %.4g "
                     "mm at %.4g kPa (bubblecast rod --scenario lift --length %.4gmm --mass "
                     "%.4gg)",
                     lr->def.muscle_length * 1e3, lr->def.mass * 1e3, lr->def.lift * 1e3,
                     lr->def.muscle_pressure / 1e3, lr->def.muscle_length * 1e3,
                     lr->def.mass * 1e3);
        cJSON *o = one_recipe(d, q == 0 ? r->gripper.finger[0].wait_time : r->muscle_wait,
                              r->gripper.inject_time, what);
        if (!o) {
            s = cli_error(CLI_FAILED, "out of memory");
            break;
        }
        char *text = bc_json_print(o);
        static bc_design back;
        if (cli_out_of_memory())
            s = cli_error(CLI_FAILED, "the designed %s: out of memory", names[q]);
        else if (!text || bc_design_parse(text, names[q], &back) != BC_OK)
            s = cli_error(CLI_FAILED, "the designed %s does not read back: %s", names[q],
                          bc_last_error());
        cJSON_free(text);
        if (s == CLI_OK)
            s = cli_write_json(dir, names[q], o);
        cJSON_Delete(o);
    }
    if (s == CLI_OK)
        s = cli_write_json(dir, "program.json", result);
    lift_text lt = {d, lr};
    if (s == CLI_OK)
        s = cli_write_text(dir, "states.csv", lift_states_csv, &lt);
    if (s == CLI_OK)
        s = cli_write_text(dir, "recipe.md", lift_recipe, &lt);
    if (s == CLI_OK) {
        bc_plot_def pd = bc_plot_def_default();
        pd.title = "One supply: the gripper closes, then the muscle lifts";
        pd.xlabel = "pressure P [kPa]";
        pd.ylabel = "lift [mm]; gripper angle / 10 [deg]";
        bc_plot *pl = NULL;
        if (bc_plot_create(&pd, &pl) != BC_OK)
            s = cli_error(CLI_FAILED, "%s", bc_last_error());
        double x[LIFT_STATES], y1[LIFT_STATES], y2[LIFT_STATES];
        for (int i = 0; i < LIFT_STATES && pl; i++) {
            x[i] = lr->p[i] / 1e3;
            y1[i] = lr->lift[i] * 1e3;
            y2[i] = fmin(lr->angle[i] * 180 / PI / 10, 2 * lr->def.gripper_angle * 18 / PI);
        }
        if (pl) {
            bc_plot_add_colored(pl, x, y1, LIFT_STATES, "muscle's lift [mm]", BC_PLOT_LINE_MARKERS,
                                0);
            bc_plot_add_colored(pl, x, y2, LIFT_STATES, "gripper's angle / 10 [deg]",
                                BC_PLOT_DASHED, 1);
            s = cli_save_plot(pl, dir, "states");
            bc_plot_destroy(pl);
        }
    }
    char *input = bc_design_to_json(d);
    cJSON *in = input ? cJSON_Parse(input) : NULL;
    bc_io_free(input);
    return cli_finish_run(dir, argc, argv, s, in, cJSON_CreateObject(), cJSON_Duplicate(result, 1));
}

static int run_lift(bc_design *design, const char *out_dir, cli_format format, int argc,
                    char **argv)
{
    static lift_run lr;
    memset(&lr, 0, sizeof lr);
    bc_program_lift_def *ld = &lr.def;
    *ld = bc_program_lift_def_default();
    ld->gripper_length = design->goal.lift.gripper_length;
    ld->gripper_angle = design->goal.lift.gripper_angle;
    ld->gripper_pressure = design->goal.lift.gripper_pressure;
    ld->muscle_length = design->goal.lift.muscle_length;
    ld->lift = design->goal.lift.lift;
    ld->mass = design->goal.lift.mass;
    ld->muscle_pressure = design->goal.lift.muscle_pressure;
    ld->planar = design->goal.lift.planar;
    ld->nodes = design->goal.lift.nodes;
    bc_scaling_law law = bc_scaling_law_default();
    int s = bc_program_lift(&design->cast, &law, ld, &lr.res);
    if (s != BC_OK)
        return cli_error(cli_exit_code(s), "design: %s", bc_last_error());
    if (!lr.res.feasible)
        return cli_error(CLI_FAILED, "design: infeasible: %s", lr.res.message);
    for (int i = 0; i < LIFT_STATES; i++)
        lr.p[i] = 1.2 * ld->muscle_pressure * i / (LIFT_STATES - 1);
    if ((s = bc_program_lift_states(&design->cast, &law, ld, &lr.res, lr.p, LIFT_STATES, lr.angle,
                                    lr.lift)))
        return cli_error(cli_exit_code(s), "design: the states: %s", bc_last_error());
    cJSON *res = lift_json(design, &lr);
    if (out_dir && (s = write_lift(out_dir, argc, argv, design, &lr, res))) {
        cJSON_Delete(res);
        return s;
    }
    if (format == CLI_JSON)
        cli_print_json(res);
    else
        print_lift(design, &lr);
    cJSON_Delete(res);
    return CLI_OK;
}

/* A feasible design's end: --out's files, then the table or the JSON. */
static int finish(const bc_design *design, const design_run *dr, const char *out_dir,
                  cli_format format, int argc, char **argv)
{
    cJSON *result = result_json(design, dr);
    int s = out_dir ? write_outputs(out_dir, argc, argv, design, dr, result) : CLI_OK;
    if (s == CLI_OK && format == CLI_JSON)
        cli_print_json(result);
    else if (s == CLI_OK && dr->shape_mode)
        print_shape(design, dr);
    else if (s == CLI_OK)
        print_table(design, dr);
    cJSON_Delete(result);
    return s;
}

/* A whole-number option in [lo, hi]. */
static int whole(const char *opt, const char *v, long lo, long hi, int *out)
{
    char *end = NULL;
    long val = v ? strtol(v, &end, 10) : 0;
    if (!v || !v[0] || !end || *end || val < lo || val > hi)
        return cli_error(CLI_BAD_INPUT, "%s '%s': must be a whole number in [%ld, %ld]", opt,
                         v ? v : "", lo, hi);
    *out = (int)val;
    return CLI_OK;
}

int bc_cmd_design(int argc, char **argv)
{
    const char *design_path = NULL, *out_dir = NULL;
    cli_format format = CLI_TABLE;
    int samples_opt = -1, seed_opt = -1, threads_opt = 0, model_energy = 0;
    if (cli_help_asked(argc, argv)) {
        usage(stdout);
        return CLI_OK;
    }
    int s = cli_find_design(argc, argv, "design", NULL, &design_path);
    if (s)
        return s;
    static bc_design design;
    if ((s = cli_load_design(design_path, &design)))
        return s;
    if (!design_path)
        default_goal(&design);
    else if (!design.has_goal)
        return cli_error(CLI_BAD_INPUT,
                         "design: %s has no \"goal\" section (\"goal\": {\"fingers\": "
                         "[{\"length\": \"12mm\", \"angle\": \"90deg\", \"pressure\": "
                         "\"35kPa\"}, ...]})",
                         design_path);
    for (int i = 1; i < argc; i++) {
        const char *v;
        bool missing, taken;
        if (argv[i] == design_path)
            continue;
        if ((s = cli_cast_option(argc, argv, &i, &design.cast, &taken)))
            return s;
        if (taken)
            continue;
        if ((s = cli_output_option(argc, argv, &i, &format, &out_dir, &taken)))
            return s;
        if (taken) {
            if (format == CLI_CSV)
                return cli_error(CLI_BAD_INPUT, "--format csv: design writes table or json "
                                                "(sequence.csv with --out)");
        } else if (cli_option(argc, argv, &i, "--model", &v, &missing)) {
            if (missing ||
                (strcmp(v, "scaling") != 0 && strcmp(v, "energy") != 0 && strcmp(v, "fem") != 0))
                return cli_error(CLI_BAD_INPUT,
                                 "--model '%s': must be scaling (Eq. 3, default), energy or fem",
                                 missing ? "" : v);
            model_energy = strcmp(v, "energy") == 0 ? BC_PROGRAM_ENERGY
                           : strcmp(v, "fem") == 0  ? BC_PROGRAM_FEM
                                                    : BC_PROGRAM_SCALING;
        } else if (cli_option(argc, argv, &i, "--samples", &v, &missing)) {
            if ((s = whole("--samples", missing ? NULL : v, 1, 10000000, &samples_opt)))
                return s;
        } else if (cli_option(argc, argv, &i, "--seed", &v, &missing)) {
            if ((s = whole("--seed", missing ? NULL : v, 0, 2147483647, &seed_opt)))
                return s;
        } else if (cli_option(argc, argv, &i, "--threads", &v, &missing)) {
            if ((s = whole("--threads", missing ? NULL : v, 0, 1024, &threads_opt)))
                return s;
        } else if (cli_option(argc, argv, &i, "--progress", &v, &missing)) {
            if (missing)
                return cli_error(CLI_BAD_INPUT,
                                 "--progress: a value is needed (auto, json or none)");
            if ((s = cli_progress_parse(v)))
                return s;
        } else {
            return cli_error(CLI_BAD_INPUT,
                             "design: unknown option '%s' (see bubblecast design --help)", argv[i]);
        }
    }
    if (out_dir && (s = cli_out_dir_ready(out_dir)))
        return s;
    static design_run dr;
    memset(&dr, 0, sizeof dr);
    dr.law = bc_scaling_law_default();
    if (model_energy && (design.goal.has_lift || design.goal.has_shape))
        return cli_error(CLI_BAD_INPUT, "--model: the energy model and the FEM go with a fingers' "
                                        "goal (a shape or a lift uses the scaling law)");
    if (design.goal.has_lift) {
        if (samples_opt > 0)
            return cli_error(CLI_BAD_INPUT, "--samples: the Monte Carlo goes with a fingers' "
                                            "goal (not yet with a lift)");
        return run_lift(&design, out_dir, format, argc, argv);
    }
    if (design.goal.has_shape) {
        if (samples_opt > 0)
            return cli_error(CLI_BAD_INPUT, "--samples: the Monte Carlo goes with a fingers' "
                                            "goal (not yet with a target shape)");
        if ((s = run_shape(&design, &dr)))
            return s;
        return finish(&design, &dr, out_dir, format, argc, argv);
    }
    for (int k = 0; k < design.goal.n; k++) {
        dr.target[k].length = design.goal.finger[k].length;
        dr.target[k].angle = design.goal.finger[k].angle;
        dr.target[k].pressure = design.goal.finger[k].pressure;
    }
    dr.energy = model_energy;
    dr.edef = bc_program_inflation_default(model_energy);
    if (dr.energy && (design.goal.has_uncertainty || samples_opt > 0))
        return cli_error(CLI_BAD_INPUT, "--model: the Monte Carlo (the goal's "
                                        "\"uncertainty\", --samples) runs on the scaling law "
                                        "only");
    s = dr.energy
            ? bc_program_fingers_model(&design.cast, &dr.edef, dr.target, design.goal.n, &dr.res)
            : bc_program_fingers(&design.cast, &dr.law, dr.target, design.goal.n, &dr.res);
    if (s != BC_OK)
        return cli_error(cli_exit_code(s), "design: %s", bc_last_error());
    for (int k = 0; k < dr.res.n; k++)
        for (int q = 0; q < dr.res.n; q++)
            dr.angles[k][q] =
                !dr.res.finger[k].feasible ? NAN
                : dr.energy                ? bc_program_finger_angle_model(
                                                 &design.cast, &dr.edef, &dr.res.finger[k], dr.target[q].pressure)
                            : bc_program_finger_angle(&design.cast, &dr.law, &dr.res.finger[k],
                                                      dr.target[q].pressure);
    dr.mc_on = dr.res.feasible && (design.goal.has_uncertainty || samples_opt > 0);
    if (dr.mc_on) {
        if (design.goal.has_uncertainty) {
            bc_program_scatter sc = {
                design.goal.uncertainty.mu0,      design.goal.uncertainty.cure_time,
                design.goal.uncertainty.exponent, design.goal.uncertainty.shear_modulus,
                design.goal.uncertainty.radius,   design.goal.uncertainty.timing,
                design.goal.uncertainty.speed,    design.goal.uncertainty.uniform};
            dr.scatter = sc;
        } else {
            dr.scatter = bc_program_scatter_default();
        }
        dr.samples = samples_opt > 0               ? samples_opt
                     : design.goal.has_uncertainty ? design.goal.uncertainty.samples
                                                   : 10000;
        dr.seed = seed_opt >= 0                 ? seed_opt
                  : design.goal.has_uncertainty ? design.goal.uncertainty.seed
                                                : 1;
        dr.threads = threads_opt;
        s = bc_program_fingers_mc(&design.cast, &dr.law, dr.target, &dr.res, &dr.scatter,
                                  dr.samples, (unsigned long)dr.seed, dr.threads, &dr.mc, NULL,
                                  &(bc_program_progress){report_progress, (void *)"Monte Carlo"});
        if (s != BC_OK)
            return cli_error(cli_exit_code(s), "design: %s", bc_last_error());
    }
    if (!dr.res.feasible) {
        /* the table with the bounds, nothing written, and what to change */
        cJSON *result = result_json(&design, &dr);
        if (format == CLI_JSON)
            cli_print_json(result);
        else
            print_table(&design, &dr);
        cJSON_Delete(result);
        return cli_error(CLI_FAILED, "design: infeasible: %s", dr.res.message);
    }
    return finish(&design, &dr, out_dir, format, argc, argv);
}
