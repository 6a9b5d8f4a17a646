/* Programming the fingers (program.h):
 *   - the round trip: four fingers of Fig. 1c's kind designed for 90 degrees at 35, 50, 65
 *     and 80 kPa; each finger's recipe cast forward (bc_cast_run: Eq. 1, the drainage with
 *     the deposited film's memory, the bath) and inflated by the scaling law gives back its
 *     angle at its pressure; the bubble the recipe reports is the one the cast deposits;
 *   - the sequence: at each activation pressure the fingers before have gone past their
 *     targets and the ones after have not reached theirs;
 *   - infeasible targets: too thin a membrane, too thick a membrane, a bubble too slow for
 *     the first turn; each suggestion, followed, makes the target feasible;
 *   - bad input. */
#include "bubblecast/material.h"
#include "bubblecast/program.h"
#include "test.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define PI BC_PI_TEST

static bc_cast_def base(void)
{
    bc_cast_def d = bc_cast_def_default();
    CHECK_OK(bc_material_find("VPS-32", &d.material));
    d.radius = 1.6e-3;
    d.drive = BC_DRIVE_CA;
    d.ca = 3;
    d.inject_time = 60;
    return d;
}

static const bc_program_finger k_fingers[4] = {
    {12e-3, PI / 2, 35e3}, {12e-3, PI / 2, 50e3}, {12e-3, PI / 2, 65e3}, {12e-3, PI / 2, 80e3}};

/* A progress report counted: reports[0] the calls, reports[1] the last done. */
static void count_reports(void *user, int done, int total)
{
    int *reports = user;
    (void)total;
    reports[0]++;
    reports[1] = done;
}

static void test_round_trip(void)
{
    bc_cast_def b = base();
    bc_scaling_law law = bc_scaling_law_default();
    static bc_program_fingers_result r;
    CHECK_OK(bc_program_fingers(&b, &law, k_fingers, 4, &r));
    CHECK(r.feasible);
    if (!r.feasible)
        fprintf(stderr, "  %s\n", r.message);
    static bc_cast_result c;
    double worst = 0;
    for (int k = 0; k < 4; k++) {
        const bc_program_finger_recipe *f = &r.finger[k];
        bc_cast_def d = b;
        d.wait_time = f->wait_time;
        CHECK_OK(bc_cast_run(&d, &c));
        double kap;
        CHECK_OK(bc_scaling_curvature(&law, k_fingers[k].pressure, b.radius,
                                      b.material.shear_modulus, c.h_f, &kap, NULL));
        double theta = kap * k_fingers[k].length;
        fprintf(stderr,
                "  finger %d: 90 deg at %.0f kPa: h_f = %.2f um, tau_w = %.2f s; cast forward "
                "h_f = %.6f um, angle %.12f deg\n",
                k, k_fingers[k].pressure / 1e3, f->h_f * 1e6, f->wait_time, c.h_f * 1e6,
                theta * 180 / PI);
        worst = fmax(worst, fabs(theta / k_fingers[k].angle - 1));
        CHECK_REL(c.h_i, r.h_i, 1e-14);
        CHECK_REL(c.speed, r.speed, 1e-14);
        CHECK_REL(c.flow_rate, r.flow_rate, 1e-14);
        CHECK(f->order == k);
        CHECK_REL(bc_program_finger_angle(&b, &law, f, k_fingers[k].pressure), PI / 2, 1e-12);
    }
    fprintf(stderr,
            "  round trip: the angles within %.1e; bubble %.3g mm/s (%.3g uL/s), h_i = %.1f um, "
            "injected at %g s, out at %.1f s, first turn at %.1f s, cure at %g s\n",
            worst, r.speed * 1e3, r.flow_rate * 1e9, r.h_i * 1e6, r.inject_time, r.injection_end,
            r.first_turn, r.cure_time);
    CHECK(worst < 1e-9);
    /* later fingers: thicker membranes, waited longer */
    for (int k = 1; k < 4; k++) {
        CHECK(r.finger[k].h_f > r.finger[k - 1].h_f);
        CHECK(r.finger[k].wait_time > r.finger[k - 1].wait_time);
    }
    /* the curves for docs/models/program.md: each finger's angle against pressure, the
     * targets, and the angle of each recipe cast forward */
    FILE *csv = test_validation_csv("program_sequence.csv", "finger,kind,pressure_kPa,angle_deg");
    for (int k = 0; csv && k < 4; k++) {
        for (int i = 1; i <= 120; i++) {
            double p = 100e3 * i / 120,
                   a = bc_program_finger_angle(&b, &law, &r.finger[k], p) * 180 / PI;
            if (a <= 200)
                fprintf(csv, "%d,curve,%.6g,%.9g\n", k, p / 1e3, a);
        }
        fprintf(csv, "%d,target,%.6g,90\n", k, k_fingers[k].pressure / 1e3);
    }
    if (csv)
        fclose(csv);
    /* the sequence: at P_k, fingers j < k past 90 degrees, fingers j > k short of it */
    for (int k = 0; k < 4; k++)
        for (int j = 0; j < 4; j++) {
            double a = bc_program_finger_angle(&b, &law, &r.finger[j], k_fingers[k].pressure);
            if (j < k)
                CHECK(a > PI / 2 * (1 + 1e-6));
            if (j > k)
                CHECK(a < PI / 2 * (1 - 1e-6));
        }
}

static void test_infeasible(void)
{
    bc_cast_def b = base();
    bc_scaling_law law = bc_scaling_law_default();
    static bc_program_fingers_result r;
    /* 180 degrees at 2 kPa: a membrane thinner than the melt can drain to */
    bc_program_finger f = {12e-3, PI, 2e3};
    CHECK_OK(bc_program_fingers(&b, &law, &f, 1, &r));
    CHECK(!r.feasible && !r.finger[0].feasible && isnan(r.finger[0].wait_time));
    fprintf(stderr, "  too thin: %s\n", r.message);
    CHECK(strstr(r.message, "raise the pressure") != NULL);
    CHECK(r.finger[0].h_f < r.finger[0].h_f_min);
    /* the suggestion: at its lowest pressure the target is met, the part turned as the
     * bubble leaves the sample */
    f.pressure = r.finger[0].p_min * (1 + 1e-9);
    CHECK_OK(bc_program_fingers(&b, &law, &f, 1, &r));
    CHECK(r.feasible && fabs(r.finger[0].wait_time - r.injection_end) < 1e-3);
    f.pressure = r.finger[0].p_min * (1 - 1e-6);
    CHECK_OK(bc_program_fingers(&b, &law, &f, 1, &r));
    CHECK(!r.feasible);
    /* 1 degree at 60 kPa: thicker than the deposited film */
    bc_program_finger g = {12e-3, PI / 180, 6e4};
    CHECK_OK(bc_program_fingers(&b, &law, &g, 1, &r));
    fprintf(stderr, "  too thick: %s\n", r.message);
    CHECK(!r.feasible && r.finger[0].h_f > r.h_i);
    CHECK(strstr(r.message, "the film the bubble deposits") != NULL);
    g.angle = r.finger[0].angle_min * (1 + 1e-6);
    CHECK_OK(bc_program_fingers(&b, &law, &g, 1, &r));
    CHECK(r.feasible);
    /* a slow bubble (0.2 mm/s over 80 mm: out at 460 s): the first finger's membrane needs
     * an earlier turn, which the melt would drain to from mixing */
    bc_program_finger h[2] = {{40e-3, PI / 2, 8e3}, {40e-3, PI / 2, 9e3}};
    b.drive = BC_DRIVE_SPEED;
    b.speed = 2e-4;
    CHECK_OK(bc_program_fingers(&b, &law, h, 2, &r));
    double h0 = bc_cast_apex_thickness(b.radius, b.material.density, b.gravity,
                                       bc_material_fluidity_integral(&b.material, 0, 900), r.h_i);
    double p0, G = b.material.shear_modulus;
    CHECK_OK(bc_scaling_pressure(&law, r.finger[0].kappa, b.radius, G, h0, &p0, NULL));
    h[0].pressure = 0.5 * (p0 + r.finger[0].p_min);
    h[1].pressure = sqrt(r.finger[1].p_min * r.finger[1].p_max);
    CHECK_OK(bc_program_fingers(&b, &law, h, 2, &r));
    fprintf(stderr, "  too slow: %s\n", r.message);
    CHECK(!r.feasible && !r.finger[0].feasible && r.finger[1].feasible);
    CHECK(strstr(r.message, "before the bubble has left the sample") != NULL);
    const char *q = strstr(r.message, "drive it at ");
    double need = q ? atof(q + 12) * 1e-3 : NAN;
    /* the speed changes the film, hence tau_w: the suggestion is checked at 1.2 times it */
    b.speed = 1.2 * need;
    CHECK_OK(bc_program_fingers(&b, &law, h, 2, &r));
    if (!r.feasible)
        fprintf(stderr, "  at 1.2 x the suggested speed: %s\n", r.message);
    CHECK(r.feasible);
}

/* Monte Carlo: no scatter gives the design back in every sample; one seed gives the same
 * bits on one thread and on two; a small scatter of the turns' times alone gives each
 * membrane the standard deviation of the linearised drainage, dh_f/dtau_w sigma with
 * dh_f/dtau_w = h_f^3 rho g / (3 R mu(tau_w)) (from 1/h^2 = 1/h_i^2 + 2 rho g J / (3 R),
 * dJ/dtau_w = -1/mu); and two fingers of one shape close in order exactly when their drawn
 * turns keep their order, with probability Phi(dtau / (sigma sqrt 2)). */
static void test_monte_carlo(void)
{
    bc_cast_def b = base();
    bc_scaling_law law = bc_scaling_law_default();
    static bc_program_fingers_result r;
    static const bc_program_finger f4[4] = {
        {12e-3, PI / 2, 35e3}, {12e-3, PI / 2, 40e3}, {12e-3, PI / 2, 45e3}, {12e-3, PI / 2, 50e3}};
    CHECK_OK(bc_program_fingers(&b, &law, f4, 4, &r));
    bc_program_scatter none;
    memset(&none, 0, sizeof none);
    static bc_program_mc_result m, m1, m2;
    CHECK_OK(bc_program_fingers_mc(&b, &law, f4, &r, &none, 1000, 7, 2, &m, NULL, NULL));
    CHECK(m.castable == 1000 && m.in_order == 1);
    for (int k = 0; k < 4; k++) {
        CHECK_REL(m.h_f[k].q025, r.finger[k].h_f, 1e-12);
        CHECK_REL(m.h_f[k].q975, r.finger[k].h_f, 1e-12);
        CHECK_REL(m.pressure[k].q500, f4[k].pressure, 1e-12);
        for (int q = 0; q < BC_PROGRAM_MC_PRESSURES; q++)
            CHECK_REL(m.kappa[k][q].q500 * f4[k].length,
                      bc_program_finger_angle(&b, &law, &r.finger[k], m.kappa_pressure[q]), 1e-12);
    }
    /* the modulus alone, 1%: kappa ~ G^-alpha, so kappa(P) scatters by alpha 1% at every
     * pressure and for every finger (to the sampling error, 0.2%, and the second order) */
    bc_program_scatter sg = none;
    sg.shear_modulus = 0.01;
    CHECK_OK(bc_program_fingers_mc(&b, &law, f4, &r, &sg, 100000, 5, 0, &m, NULL, NULL));
    double wsd = 0;
    for (int k = 0; k < 4; k++)
        for (int q = 0; q < BC_PROGRAM_MC_PRESSURES; q++)
            wsd =
                fmax(wsd, fabs(m.kappa[k][q].sd / m.kappa[k][q].mean / (law.exponent * 0.01) - 1));
    fprintf(stderr,
            "  G scattered by 1%%: kappa(P) scatters by alpha 1%% = %.4f%% at every pressure and "
            "finger, to %.1e\n",
            law.exponent, wsd);
    CHECK(wsd < 1e-2);
    /* the same bits on one thread and on two */
    bc_program_scatter sc = bc_program_scatter_default();
    static double s1[4 * 20000], s2[4 * 20000];
    CHECK_OK(bc_program_fingers_mc(&b, &law, f4, &r, &sc, 20000, 42, 1, &m1, s1, NULL));
    CHECK_OK(bc_program_fingers_mc(&b, &law, f4, &r, &sc, 20000, 42, 2, &m2, s2, NULL));
    CHECK(memcmp(s1, s2, sizeof s1) == 0);
    /* and with progress told, in 20 blocks of samples: the same bits, 20 reports */
    static double s3[4 * 20000];
    int reports[2] = {0, 0};
    bc_program_progress pr = {count_reports, reports};
    CHECK_OK(bc_program_fingers_mc(&b, &law, f4, &r, &sc, 20000, 42, 2, &m2, s3, &pr));
    CHECK(memcmp(s1, s3, sizeof s1) == 0 && reports[0] == 20 && reports[1] == 20000);
    CHECK(memcmp(m1.h_f, m2.h_f, sizeof m1.h_f) == 0 &&
          memcmp(m1.pressure, m2.pressure, sizeof m1.pressure) == 0 && m1.in_order == m2.in_order &&
          m1.castable == m2.castable);
    fprintf(stderr,
            "  the default scatter, 20000 samples: %d castable, in order %.4f; finger 0 "
            "activates at %.2f [%.2f, %.2f] kPa, finger 3 at %.2f [%.2f, %.2f] kPa; identical "
            "bits on 1 and 2 threads\n",
            m1.castable, m1.in_order, m1.pressure[0].q500 / 1e3, m1.pressure[0].q025 / 1e3,
            m1.pressure[0].q975 / 1e3, m1.pressure[3].q500 / 1e3, m1.pressure[3].q025 / 1e3,
            m1.pressure[3].q975 / 1e3);
    /* the turns' times alone, sigma = 0.5 s: the linearised drainage */
    bc_program_scatter st = none;
    st.timing = 0.5;
    CHECK_OK(bc_program_fingers_mc(&b, &law, f4, &r, &st, 100000, 3, 0, &m, NULL, NULL));
    for (int k = 0; k < 4; k++) {
        double h = r.finger[k].h_f, mu = bc_material_viscosity(&b.material, r.finger[k].wait_time);
        double lin = h * h * h * b.material.density * b.gravity / (3 * b.radius * mu) * 0.5;
        fprintf(stderr,
                "  turns scattered by 0.5 s: finger %d's membrane sd %.5f um, linearised "
                "drainage %.5f um (rel %.1e)\n",
                k, m.h_f[k].sd * 1e6, lin * 1e6, m.h_f[k].sd / lin - 1);
        CHECK_REL(m.h_f[k].sd, lin, 1e-2);
    }
    /* two fingers of one shape: in order iff e0 - e1 < dtau */
    bc_program_finger f2[2] = {{12e-3, PI / 2, 45e3}, {12e-3, PI / 2, 50e3}};
    CHECK_OK(bc_program_fingers(&b, &law, f2, 2, &r));
    double dtau = r.finger[1].wait_time - r.finger[0].wait_time;
    st.timing = dtau / (sqrt(2.0) * 1.5);
    CHECK_OK(bc_program_fingers_mc(&b, &law, f2, &r, &st, 100000, 11, 0, &m, NULL, NULL));
    double phi = 0.5 * erfc(-1.5 / sqrt(2.0)), se = sqrt(phi * (1 - phi) / m.castable);
    fprintf(stderr,
            "  two fingers, turns %.2f s apart, scattered by %.2f s: in order %.4f, "
            "Phi(1.5) = %.4f (binomial sd %.4f), %d of %d castable\n",
            dtau, st.timing, m.in_order, phi, se, m.castable, m.samples);
    CHECK(m.castable == m.samples);
    CHECK(fabs(m.in_order - phi) < 4 * se);
    /* uniform draws within +-100 s: e0 - e1 is triangular on [-200, 200] s */
    bc_program_scatter su = none;
    su.timing = 100;
    su.uniform = 1;
    CHECK_OK(bc_program_fingers_mc(&b, &law, f2, &r, &su, 100000, 13, 0, &m, NULL, NULL));
    double x = 1 - dtau / 200, pu = 1 - 0.5 * x * x, seu = sqrt(pu * (1 - pu) / m.castable);
    fprintf(stderr,
            "  two fingers, turns %.2f s apart, uniform within +-100 s: in order %.4f, "
            "triangular %.4f (binomial sd %.4f)\n",
            dtau, m.in_order, pu, seu);
    CHECK(fabs(m.in_order - pu) < 4 * seu);
    CHECK_STATUS(bc_program_fingers_mc(&b, &law, f2, &r, &st, 0, 1, 0, &m, NULL, NULL),
                 BC_ERR_INVALID);
    CHECK_MESSAGE("samples = 0");
    st.timing = -1;
    CHECK_STATUS(bc_program_fingers_mc(&b, &law, f2, &r, &st, 10, 1, 0, &m, NULL, NULL),
                 BC_ERR_INVALID);
    CHECK_MESSAGE("scatter timing = -1 s");
}

/* The target shape's round trip: a waiting-time profile over 8 segments (a ramp) bends the
 * rod at 30 kPa into a centerline; taken as the target, BOBYQA from the middle of the range
 * finds the profile again, without and with gravity. */
static void test_shape_round_trip(void)
{
    bc_cast_def b = base();
    bc_scaling_law law = bc_scaling_law_default();
    for (int grav = 0; grav <= 1; grav++) {
        bc_program_shape_def d = bc_program_shape_def_default();
        d.length = 0.08;
        d.segments = 8;
        d.pressure = 3e4;
        d.nodes = 80;
        d.gravity = grav;
        static bc_program_shape_result r;
        /* the bounds, from a first call on any target */
        static double target[3 * 81], ts[81], xyz[3 * 81];
        for (int j = 0; j < 80; j++) {
            ts[j] = d.length * (j + 1) / 80;
            target[3 * j] = ts[j];
            target[3 * j + 1] = target[3 * j + 2] = 0;
        }
        d.target = target;
        d.target_s = ts;
        d.target_points = 80;
        /* (one evaluation stops before the tolerance: BC_ERR_NO_CONVERGENCE, the bounds
         * filled) */
        d.max_evaluations = 1;
        CHECK_STATUS(bc_program_shape(&b, &law, &d, &r), BC_ERR_NO_CONVERGENCE);
        CHECK_MESSAGE("before its tolerance");
        double tw[8];
        for (int k = 0; k < 8; k++)
            tw[k] = r.wait_min + (0.2 + 0.6 * k / 7.0) * (r.wait_max - r.wait_min);
        CHECK_OK(bc_program_shape_forward(&b, &law, &d, tw, xyz));
        memcpy(target, xyz + 3, sizeof(double) * 3 * 80); /* nodes 1..80 at s = j h */
        d.max_evaluations = 4000;
        d.tolerance = 1e-10;
        CHECK_OK(bc_program_shape(&b, &law, &d, &r));
        double worst = 0;
        for (int k = 0; k < 8; k++)
            worst = fmax(worst, fabs(r.wait_time[k] - tw[k]) / (r.wait_max - r.wait_min));
        fprintf(stderr,
                "  target shape, 8 segments, %s: the waiting times found again to %.1e of their "
                "range (%.1f to %.1f s); rms distance %.1e L, largest %.1e L; %d rod solves, "
                "NLopt status %d\n",
                grav ? "with gravity" : "no gravity", worst, r.wait_min, r.wait_max, r.rms,
                r.max_error, r.evaluations, r.nlopt_status);
        CHECK(worst < 1e-5);
        CHECK(r.rms < 1e-8);
        CHECK(r.nlopt_status > 0);
        if (grav) {
            /* docs/models/program.md: the true and found waiting times, the target's points */
            FILE *csv =
                test_validation_csv("program_shape.csv", "kind,segment,s_mm,wait_s,x_mm,y_mm");
            for (int k = 0; csv && k < 8; k++) {
                fprintf(csv, "true,%d,%.6g,%.9g,,\n", k, 10.0 * k + 5, tw[k]);
                fprintf(csv, "found,%d,%.6g,%.9g,,\n", k, 10.0 * k + 5, r.wait_time[k]);
            }
            for (int j = 0; csv && j < 80; j++)
                fprintf(csv, "target,,%.6g,,%.9g,%.9g\n", ts[j] * 1e3, target[3 * j] * 1e3,
                        target[3 * j + 1] * 1e3);
            if (csv)
                fclose(csv);
        }
    }
}

/* A smooth profile: 16 segments whose natural curvatures at P lie on a line between 3
 * control values (20, 45, 30 1/m); their waiting times by the closed-form inverses; the
 * rod's centerline as the target. From the middle, BOBYQA over the 3 controls finds them
 * again. */
static void test_shape_smooth(void)
{
    bc_cast_def b = base();
    bc_scaling_law law = bc_scaling_law_default();
    bc_program_shape_def d = bc_program_shape_def_default();
    d.segments = 16;
    d.nodes = 80;
    static bc_program_fingers_result fr;
    bc_program_finger one = {d.length, 1.0, d.pressure};
    CHECK_OK(bc_program_fingers(&b, &law, &one, 1, &fr));
    const double c[3] = {20, 45, 30};
    double tw[16];
    for (int k = 0; k < 16; k++) {
        double x = (k + 0.5) / 16 * 2, kap, hf;
        int i = x < 1 ? 0 : 1;
        kap = c[i] + (x - i) * (c[i + 1] - c[i]);
        CHECK_OK(bc_scaling_membrane(&law, kap, d.pressure, b.radius, b.material.shear_modulus, &hf,
                                     NULL));
        CHECK_OK(bc_cast_wait_for_thickness(&b.material, b.radius, b.gravity, hf, fr.h_i, &tw[k]));
    }
    static double xyz[3 * 81], target[3 * 80], ts[80];
    for (int j = 0; j < 80; j++)
        ts[j] = d.length * (j + 1) / 80;
    d.target = target;
    d.target_s = ts;
    d.target_points = 80;
    CHECK_OK(bc_program_shape_forward(&b, &law, &d, tw, xyz));
    memcpy(target, xyz + 3, sizeof target);
    d.controls = 3;
    d.tolerance = 1e-10;
    static bc_program_shape_result r;
    CHECK_OK(bc_program_shape(&b, &law, &d, &r));
    double worst = 0;
    for (int i = 0; i < 3; i++)
        worst = fmax(worst, fabs(r.control_kappa[i] / c[i] - 1));
    fprintf(stderr,
            "  smooth profile, 3 controls over 16 segments: the controls found again to %.1e "
            "(%.6f, %.6f, %.6f 1/m), rms %.1e L, %d rod solves\n",
            worst, r.control_kappa[0], r.control_kappa[1], r.control_kappa[2], r.rms,
            r.evaluations);
    CHECK(worst < 1e-6);
    CHECK(r.rms < 1e-9);
    CHECK(r.segments == 16 && r.controls == 3);
    d.controls = 1;
    CHECK_STATUS(bc_program_shape(&b, &law, &d, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("shape controls = 1");
}

/* A gripper and a muscle on one supply (Fig. 4c): the gripper's finger closes at 30 kPa,
 * the muscle (200 mm) lifts 2 g by 20 mm at 50 kPa; its recipe inflated from rest gives back
 * the lift; at the gripper's pressure it has barely moved; the states along the ramp. */
static void test_lift(void)
{
    bc_cast_def b = base();
    bc_scaling_law law = bc_scaling_law_default();
    for (int planar = 1; planar >= 0; planar--) {
        bc_program_lift_def d = bc_program_lift_def_default();
        d.planar = planar;
        static bc_program_lift_result r;
        CHECK_OK(bc_program_lift(&b, &law, &d, &r));
        if (!r.feasible)
            fprintf(stderr, "  %s\n", r.message);
        CHECK(r.feasible);
        fprintf(stderr,
                "  gripper and muscle (%s): the gripper's tau_w %.2f s (h_f %.2f um); the "
                "muscle's %.2f s (h_f %.2f um, kappa_n %.4g 1/m at 50 kPa, B %.3g N m^2, w %.3g "
                "N/m): lift %.9f mm (target 20), %.4f mm at the gripper's 30 kPa; %d "
                "iterations; lifts over the range %.3g to %.3g mm\n",
                planar ? "planar" : "3D", r.gripper.finger[0].wait_time,
                r.gripper.finger[0].h_f * 1e6, r.muscle_wait, r.muscle_h_f * 1e6, r.muscle_kappa,
                r.muscle_stiffness, r.muscle_weight, r.lift_achieved * 1e3, r.lift_at_grip * 1e3,
                r.iterations, r.lift_min * 1e3, r.lift_max * 1e3);
        /* (the root's sweep and the states' reach P_m by other steps: the same equilibrium
         * to the engine's tolerance) */
        CHECK_REL(r.lift_achieved, d.lift, 1e-5);
        CHECK(fabs(r.lift_at_grip) < 0.25 * d.lift);
        double P[6] = {0, 15e3, 30e3, 40e3, 50e3, 55e3}, ga[6], li[6];
        CHECK_OK(bc_program_lift_states(&b, &law, &d, &r, P, 6, ga, li));
        CHECK_REL(ga[2], d.gripper_angle, 1e-12);
        CHECK_REL(li[4], d.lift, 1e-5);
        CHECK(li[5] > li[4] && li[0] == 0);
    }
    /* a lift out of reach */
    bc_program_lift_def d = bc_program_lift_def_default();
    d.lift = 0.15;
    static bc_program_lift_result r;
    CHECK_OK(bc_program_lift(&b, &law, &d, &r));
    fprintf(stderr, "  out of reach: %s\n", r.message);
    CHECK(!r.feasible && strstr(r.message, "raise its pressure") != NULL);
    d = bc_program_lift_def_default();
    d.muscle_pressure = 2e4;
    CHECK_STATUS(bc_program_lift(&b, &law, &d, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("lift muscle_pressure = 20000 Pa");
}

/* The fingers through the energy model: each recipe cast forward and inflated by the model
 * gives back its angle; the waiting times differ from the scaling law's (the two models
 * differ, docs/models/inflate_energy.md); a target past the membranes' limit point is
 * infeasible, and the message says so. */
static void test_energy_model(void)
{
    bc_cast_def b = base();
    bc_program_inflation e = bc_program_inflation_default(BC_PROGRAM_ENERGY);
    bc_scaling_law law = bc_scaling_law_default();
    static bc_program_fingers_result r, rs;
    static const bc_program_finger f2[2] = {{12e-3, PI / 4, 35e3}, {12e-3, PI / 4, 45e3}};
    CHECK_OK(bc_program_fingers_model(&b, &e, f2, 2, &r));
    CHECK_OK(bc_program_fingers(&b, &law, f2, 2, &rs));
    if (!r.feasible)
        fprintf(stderr, "  %s\n", r.message);
    CHECK(r.feasible);
    for (int k = 0; k < 2 && r.feasible; k++) {
        double th = bc_program_finger_angle_model(&b, &e, &r.finger[k], f2[k].pressure);
        fprintf(stderr,
                "  energy model: finger %d to 45 deg at %.0f kPa: tau_w %.3f s (scaling law "
                "%.3f s), h_f %.2f um (%.2f um); cast forward and inflated: %.12f deg\n",
                k, f2[k].pressure / 1e3, r.finger[k].wait_time, rs.finger[k].wait_time,
                r.finger[k].h_f * 1e6, rs.finger[k].h_f * 1e6, th * 180 / PI);
        CHECK_REL(th, PI / 4, 1e-9);
    }
    /* 90 degrees at 35 kPa over 12 mm: the membranes thin enough balloon first */
    bc_program_finger big = {12e-3, PI / 2, 35e3};
    CHECK_OK(bc_program_fingers_model(&b, &e, &big, 1, &r));
    fprintf(stderr, "  energy model, a big bend: %s\n", r.message);
    CHECK(!r.feasible && strstr(r.message, "limit point") != NULL);
    /* the reported largest angle is reachable, a little more is not */
    big.angle = r.finger[0].angle_max * (1 - 1e-6);
    CHECK_OK(bc_program_fingers_model(&b, &e, &big, 1, &r));
    CHECK(r.feasible);
}

static void test_bad_input(void)
{
    bc_cast_def b = base();
    bc_scaling_law law = bc_scaling_law_default();
    static bc_program_fingers_result r;
    bc_program_finger f[2] = {{12e-3, PI / 2, 8e3}, {12e-3, -1, 8e3}};
    CHECK_STATUS(bc_program_fingers(&b, &law, f, 2, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("fingers[1].angle = -1 rad");
    CHECK_STATUS(bc_program_fingers(&b, &law, f, 0, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("0 fingers: must be 1 to 16");
    b.inject_time = 2000;
    CHECK_STATUS(bc_program_fingers(&b, &law, f, 1, &r), BC_ERR_INVALID);
    CHECK_MESSAGE("inject_at) = 2000 s");
}

int main(void)
{
    RUN(test_round_trip);
    RUN(test_infeasible);
    RUN(test_monte_carlo);
    RUN(test_shape_round_trip);
    RUN(test_shape_smooth);
    RUN(test_lift);
    RUN(test_energy_model);
    RUN(test_bad_input);
    return test_summary();
}
