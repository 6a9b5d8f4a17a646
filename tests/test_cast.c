/* The whole cast: the reference actuator, the drives, the flags, area conservation, unit
 * invariance and the Bond range. */
#include "bubblecast/cast.h"
#include "bubblecast/section.h"
#include "test.h"

static bc_cast_result g_r, g_s;

static void test_reference_actuator(void)
{
    bc_cast_def d = bc_cast_def_default();
    CHECK_OK(bc_cast_run(&d, &g_r));
    CHECK_REL(g_r.h_i / g_r.radius, 0.332, 0.002);
    double j = bc_material_fluidity_integral(&d.material, 300, d.material.cure_time);
    CHECK_REL(g_r.h_f, bc_cast_apex_thickness(2.4e-3, 1150, BC_GRAVITY, j, g_r.h_i), 1e-15);
    double eq2;
    CHECK_OK(bc_cast_eq2(&d.material, 2.4e-3, 300, BC_GRAVITY, &eq2));
    CHECK_REL(g_r.h_f_eq2, eq2, 1e-13);
    CHECK(g_r.flags & BC_FLAG_PLACEHOLDER_MATERIAL);
    CHECK(!(g_r.flags & BC_FLAG_DRAINAGE_MEMORY));
    CHECK(g_r.n == 181);
    CHECK_REL(g_r.h[0], g_r.h_f, 1e-14);
    CHECK_REL(bc_cast_thickness_at(&g_r, 0.0), g_r.h_f, 1e-14);
    /* A thin film on top, a thick bath below (paper, Fig. 2c). */
    CHECK(g_r.h[180] > 5 * g_r.h[0]);
    CHECK(g_r.bath.contact_psi > 0.3 && g_r.bath.contact_psi < 1.5);
    for (int i = 0; i < g_r.n; i++)
        CHECK(g_r.h[i] > 0 && g_r.h[i] <= g_r.radius);
    fprintf(stderr, "  reference: h_i/R = %.4f, h_f = %.2f um, Bo = %.3f, psi* = %.2f deg\n",
            g_r.h_i / g_r.radius, g_r.h_f * 1e6, g_r.bond, g_r.bath.contact_psi * 180 / BC_PI_TEST);
}

/* The void keeps the bubble's area pi (R - h_i)^2, checked independently of the solver's
 * own bookkeeping: Green's theorem with composite Simpson's rule over the meniscus nodes
 * (uniform in arc length) and over the film's inner surface, 4th-order accurate. */
static double simpson(const double *f, int n, double h)
{
    double sum = f[0] + f[n];
    for (int i = 1; i < n; i++)
        sum += (i % 2 ? 4.0 : 2.0) * f[i];
    return sum * h / 3.0;
}

static double void_area_simpson(const bc_cast_result *r)
{
    static double f[BC_PROFILE_MAX_POINTS + BC_BATH_MAX_POINTS];
    const bc_bath *b = &r->bath;
    int n = b->n - 1;
    for (int i = 0; i <= n; i++)
        f[i] = 0.5 * (b->x[i] * sin(b->theta[i]) - b->y[i] * cos(b->theta[i]));
    double meniscus = simpson(f, n, b->arc_length / n);
    int m = 4000;
    for (int i = 0; i <= m; i++) {
        double psi = b->contact_psi * i / m;
        double rr = r->radius - bc_film_thickness(&r->film, psi);
        f[i] = 0.5 * rr * rr;
    }
    return 2.0 * (meniscus + simpson(f, m, b->contact_psi / m));
}

static void test_area_conservation(void)
{
    double radii[] = {0.5e-3, 1.6e-3, 2.385e-3, 6.4e-3};
    for (int k = 0; k < 4; k++) {
        bc_cast_def d = bc_cast_def_default();
        d.radius = radii[k];
        d.bath.steps = 1024;
        CHECK_OK(bc_cast_run(&d, &g_r));
        double target = BC_PI_TEST * (d.radius - g_r.h_i) * (d.radius - g_r.h_i);
        double err = fabs(void_area_simpson(&g_r) - target) / target;
        fprintf(stderr, "  R = %.3g mm: void area error %.2e (Simpson, 1024 steps)\n",
                d.radius * 1e3, err);
        CHECK(err < 1e-9);
        CHECK_REL(g_r.bath.void_area, target, 1e-11);
    }
}

/* Ca, speed, flow rate and target film are four doors to the same deposition. */
static void test_drives_agree(void)
{
    bc_cast_def d = bc_cast_def_default();
    d.ca = 0.7385;
    CHECK_OK(bc_cast_run(&d, &g_r));
    bc_cast_def e = d;
    e.drive = BC_DRIVE_SPEED;
    e.speed = g_r.speed;
    CHECK_OK(bc_cast_run(&e, &g_s));
    CHECK_REL(g_s.h_i, g_r.h_i, 1e-13);
    e.drive = BC_DRIVE_FLOW_RATE;
    e.flow_rate = g_r.flow_rate;
    CHECK_OK(bc_cast_run(&e, &g_s));
    CHECK_REL(g_s.h_i, g_r.h_i, 1e-9);
    CHECK_REL(g_s.ca, d.ca, 1e-9);
    e.drive = BC_DRIVE_FILM;
    e.film = g_r.h_i;
    CHECK_OK(bc_cast_run(&e, &g_s));
    CHECK_REL(g_s.ca, d.ca, 1e-11);
    CHECK_REL(g_s.speed, g_r.speed, 1e-11);
    e.film = 1.1 * d.radius / d.beta;
    CHECK_STATUS(bc_cast_run(&e, &g_s), BC_ERR_INFEASIBLE);
}

/* Blowing the bubble earlier (mold flipped at tau_w) changes the viscosity that turns a
 * speed into Ca, but not the drained membrane once it has forgotten its start. */
static void test_injection_time(void)
{
    bc_cast_def d = bc_cast_def_default();
    d.drive = BC_DRIVE_SPEED;
    d.speed = 2.385e-3;
    CHECK_OK(bc_cast_run(&d, &g_r));
    d.inject_time = 60;
    CHECK_OK(bc_cast_run(&d, &g_s));
    CHECK_REL(g_s.viscosity, bc_material_viscosity(&d.material, 60), 1e-15);
    CHECK(g_s.ca < g_r.ca);
    CHECK_REL(g_s.h_f_eq2, g_r.h_f_eq2, 1e-15);
    CHECK_REL(g_s.h_f, g_r.h_f, 0.02);
}

/* The casts whose film has hardly drained (h_f > 0.67 h_i), where the similarity film
 * held more than the deposited liquid and the bath failed: on the exact film the drained
 * liquid forms a bath near the bottom, and the deposited area is conserved. */
static void test_undrained_films(void)
{
    struct {
        const char *name;
        double ca, wait, speed;
    } cases[] = {{"--ca 0.001", 1e-3, 300, NAN},         {"--ca 1e-8", 1e-8, 300, NAN},
                 {"--wait 800s", 3, 800, NAN},           {"--wait 899s", 3, 899, NAN},
                 {"--speed 5um/s", NAN, 300, 5e-6},      {"--ca 1e-4 --wait 0", 1e-4, 0, NAN},
                 {"--wait 899.9999s", 3, 899.9999, NAN}, {"--ca 1e-10", 1e-10, 300, NAN}};
    for (int k = 0; k < 8; k++) {
        bc_cast_def d = bc_cast_def_default();
        d.wait_time = cases[k].wait;
        if (isnan(cases[k].speed)) {
            d.ca = cases[k].ca;
        } else {
            d.drive = BC_DRIVE_SPEED;
            d.speed = cases[k].speed;
        }
        d.bath.steps = 1024;
        CHECK_OK(bc_cast_run(&d, &g_r));
        double target = BC_PI_TEST * (d.radius - g_r.h_i) * (d.radius - g_r.h_i);
        double err = fabs(void_area_simpson(&g_r) - target) / target;
        fprintf(stderr, "  %-19s h_f/h_i = %.6f, psi* = %.4f rad, void area error %.1e%s\n",
                cases[k].name, g_r.h_f / g_r.h_i, g_r.bath.contact_psi, err,
                g_r.flags & BC_FLAG_NO_BATH ? " (no bath)" : "");
        CHECK(err < 1e-9);
        CHECK(!(g_r.flags & BC_FLAG_NO_BATH));
        CHECK(g_r.flags & BC_FLAG_DRAINAGE_MEMORY);
        CHECK(g_r.bath.contact_psi > 0.5 * BC_PI_TEST);
        for (int i = 0; i < g_r.n; i++)
            CHECK(isfinite(g_r.h[i]) && g_r.h[i] > 0 && g_r.h[i] < d.radius);
    }
    /* What is left: a film that has drained less than the bath can resolve (here 1e-19 of
     * the void) against a flat pool (Bo = 22): no bath, flagged, the area still kept. */
    bc_cast_def d = bc_cast_def_default();
    d.radius = 6.4e-3;
    d.ca = 1e-6;
    d.wait_time = 899;
    d.bath.steps = 1024;
    CHECK_OK(bc_cast_run(&d, &g_r));
    CHECK(g_r.flags & BC_FLAG_NO_BATH);
    double target = BC_PI_TEST * (d.radius - g_r.h_i) * (d.radius - g_r.h_i);
    double err = fabs(void_area_simpson(&g_r) - target) / target;
    fprintf(stderr, "  no bath (R = 6.4 mm, ca 1e-6, 899 s): void area error %.1e\n", err);
    CHECK(err < 1e-9);
}

static void test_flags(void)
{
    bc_cast_def d = bc_cast_def_default();
    d.ca = 1e-4;
    d.wait_time = 0;
    CHECK_OK(bc_cast_run(&d, &g_r));
    CHECK(g_r.flags & BC_FLAG_DRAINAGE_MEMORY);
    CHECK(g_r.flags & BC_FLAG_CA_OUTSIDE_DATA);
    CHECK(!(g_r.flags & BC_FLAG_NO_BATH));
    CHECK(g_r.h_f < g_r.h_i);
    for (int i = 0; i < g_r.n; i++)
        CHECK(isfinite(g_r.h[i]) && g_r.h[i] > 0);
    d = bc_cast_def_default();
    d.material.placeholder = 0;
    CHECK_OK(bc_cast_run(&d, &g_r));
    CHECK(!(g_r.flags & BC_FLAG_PLACEHOLDER_MATERIAL));
}

/* Express every input in other units of length, time and mass: the dimensionless results
 * must not move (to round-off), the dimensional ones must scale. The units (half a metre,
 * three seconds, 0.4 kg) keep every scaled input inside its physical range (cast.h,
 * material.h): a recipe in cm, min and g would read as a surface tension of 7.6e4 N/m. */
static void test_unit_invariance(void)
{
    bc_cast_def d = bc_cast_def_default();
    d.radius = 2.385e-3;
    d.wait_time = 287.0;
    CHECK_OK(bc_cast_run(&d, &g_r));
    double L = 0.5, T = 3.0, M = 0.4;
    bc_cast_def e = d;
    e.radius = d.radius / L;
    e.material.density = d.material.density * L * L * L / M;
    e.material.surface_tension = d.material.surface_tension * T * T / M;
    e.material.mu0 = d.material.mu0 * L * T / M;
    e.material.shear_modulus = d.material.shear_modulus * L * T * T / M;
    e.material.cure_time = d.material.cure_time / T;
    e.wait_time = d.wait_time / T;
    e.gravity = d.gravity * T * T / L;
    CHECK_OK(bc_cast_run(&e, &g_s));
    CHECK_REL(g_s.h_i / e.radius, g_r.h_i / d.radius, 1e-13);
    CHECK_REL(g_s.h_f / e.radius, g_r.h_f / d.radius, 1e-12);
    CHECK_REL(g_s.bond, g_r.bond, 1e-12);
    CHECK_REL(g_s.bath.contact_psi, g_r.bath.contact_psi, 1e-9);
    for (int i = 0; i < g_r.n; i += 9)
        CHECK_REL(g_s.h[i] / e.radius, g_r.h[i] / d.radius, 1e-9);
}

/* Bo = rho g R^2 / gamma from 0.01 to 100, by the radius: every cast succeeds. */
static void test_bond_range(void)
{
    bc_cast_def d = bc_cast_def_default();
    double lc = sqrt(d.material.surface_tension / (d.material.density * d.gravity));
    FILE *csv = test_validation_csv("cast_bond_sweep.csv", "bond,radius_m,h_f_m,psi_star_rad");
    int failures = 0;
    for (int k = 0; k <= 40; k++) {
        double bo = pow(10, -2 + k * 0.1);
        d.radius = lc * sqrt(bo);
        if (bc_cast_run(&d, &g_r) != BC_OK) {
            failures++;
            fprintf(stderr, "  Bo = %g: %s\n", bo, bc_last_error());
            continue;
        }
        CHECK_REL(g_r.bond, bo, 1e-12);
        if (csv)
            fprintf(csv, "%.6g,%.6g,%.6g,%.8g\n", bo, d.radius, g_r.h_f, g_r.bath.contact_psi);
    }
    if (csv)
        fclose(csv);
    CHECK(failures == 0);
}

/* The paper's Fig. 2a,c: VPS-32, tau_w = 300 s, R = 1.6, 2.4, 3.2 mm. */
static void test_paper_profiles(void)
{
    FILE *csv = test_validation_csv("cast_profiles.csv", "radius_m,psi_rad,h_m");
    double radii[] = {1.6e-3, 2.4e-3, 3.2e-3}, prev = 0;
    for (int k = 0; k < 3; k++) {
        bc_cast_def d = bc_cast_def_default();
        d.radius = radii[k];
        CHECK_OK(bc_cast_run(&d, &g_r));
        for (int i = 0; csv && i < g_r.n; i++)
            fprintf(csv, "%.4g,%.8g,%.8g\n", radii[k], g_r.psi[i], g_r.h[i]);
        /* Wider tubes: flatter, deeper baths, the junction further down. */
        CHECK(g_r.bath.contact_psi > prev);
        prev = g_r.bath.contact_psi;
        fprintf(stderr, "  R = %.1f mm: h_f = %.1f um, psi* = %.1f deg\n", radii[k] * 1e3,
                g_r.h_f * 1e6, g_r.bath.contact_psi * 180 / BC_PI_TEST);
    }
    if (csv)
        fclose(csv);
}

/* The bath part of the profile is read off the meniscus polyline: h(psi) at a ray through
 * the bath converges at the chords' order, 2, in the number of bath steps (rms over the rays) (the
 * RK4 error of the nodes themselves is of order 4). */
static void test_profile_convergence(void)
{
    bc_cast_def d = bc_cast_def_default();
    d.bath.steps = 4096;
    CHECK_OK(bc_cast_run(&d, &g_s));
    double hs[5], errs[5];
    FILE *csv = test_validation_csv("profile_convergence.csv", "steps,err_h");
    for (int k = 0; k < 5; k++) {
        d.bath.steps = 32 << k;
        CHECK_OK(bc_cast_run(&d, &g_r));
        /* The rms over many rays averages over where each falls within its chord. */
        double e = 0, lo = g_s.bath.contact_psi + 0.05;
        for (int j = 0; j < 400; j++) {
            double p = lo + (BC_PI_TEST - lo) * (j + 0.5) / 400;
            double dh = bc_cast_thickness_at(&g_r, p) - bc_cast_thickness_at(&g_s, p);
            e += dh * dh / 400;
        }
        e = sqrt(e);
        hs[k] = 1.0 / d.bath.steps;
        errs[k] = e / d.radius;
        if (csv)
            fprintf(csv, "%d,%.6e\n", d.bath.steps, errs[k]);
    }
    if (csv)
        fclose(csv);
    CHECK_ORDER(hs, errs, 5, 2.0, 0.2);
}

static void test_invalid(void)
{
    bc_cast_def d = bc_cast_def_default();
    d.radius = -2e-3;
    CHECK_STATUS(bc_cast_run(&d, &g_r), BC_ERR_INVALID);
    CHECK_MESSAGE("radius = -0.002 m");
    d = bc_cast_def_default();
    d.wait_time = 900;
    CHECK_STATUS(bc_cast_run(&d, &g_r), BC_ERR_INVALID);
    CHECK_MESSAGE("wait_time = 900 s");
    d = bc_cast_def_default();
    d.ca = NAN;
    CHECK_STATUS(bc_cast_run(&d, &g_r), BC_ERR_INVALID);
    CHECK_MESSAGE("ca = nan");
    d = bc_cast_def_default();
    d.inject_time = 400;
    CHECK_STATUS(bc_cast_run(&d, &g_r), BC_ERR_INVALID);
    CHECK_MESSAGE("inject_time = 400 s");
    d = bc_cast_def_default();
    d.profile_points = 1;
    CHECK_STATUS(bc_cast_run(&d, &g_r), BC_ERR_INVALID);
    CHECK_MESSAGE("profile_points = 1");
}

/* Every input of the recipe in a range (cast.h): values that are finite and positive but
 * no tube holds were computed before, up to a capillary number of inf. */
static void test_input_ranges(void)
{
    const struct {
        double radius, speed, ca, film, gravity;
        int drive;
        const char *message;
    } bad[] = {
        {1e-15, 1e-3, NAN, NAN, 9.81, BC_DRIVE_SPEED,
         "radius = 1e-15 m: must be in [1e-05, 0.1] m"},
        {2, 1e-3, NAN, NAN, 9.81, BC_DRIVE_SPEED, "radius = 2 m: must be in [1e-05, 0.1] m"},
        {2.4e-3, 1e27, NAN, NAN, 9.81, BC_DRIVE_SPEED,
         "speed = 1e+27 m/s: must be in [1e-09, 10] m/s"},
        {2.4e-3, NAN, 1e300, NAN, 9.81, BC_DRIVE_CA, "ca = 1e+300: must be in [1e-12, 10000]"},
        {2.4e-3, NAN, NAN, 1e-300, 9.81, BC_DRIVE_FILM,
         "film = 1e-300 m: must be in [1e-09, 0.1] m"},
        {2.4e-3, NAN, 3, NAN, 1e300, BC_DRIVE_CA,
         "gravity = 1e+300 m/s^2: must be in [0.001, 1000]"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        bc_cast_def d = bc_cast_def_default();
        d.radius = bad[k].radius, d.speed = bad[k].speed, d.ca = bad[k].ca;
        d.film = bad[k].film, d.gravity = bad[k].gravity, d.drive = bad[k].drive;
        CHECK_STATUS(bc_cast_run(&d, &g_r), BC_ERR_INVALID);
        CHECK_MESSAGE(bad[k].message);
    }
    /* the extremes of the ranges give finite results */
    bc_cast_def d = bc_cast_def_default();
    d.drive = BC_DRIVE_SPEED, d.speed = 10, d.radius = 0.1;
    d.material.mu0 = 1e6, d.material.surface_tension = 1e-3;
    CHECK_OK(bc_cast_run(&d, &g_r));
    CHECK(isfinite(g_r.ca) && isfinite(g_r.h_i) && isfinite(g_r.h_f));
    CHECK_REL(g_r.ca, g_r.viscosity * 10 / 1e-3, 1e-15);
}

int main(void)
{
    RUN(test_input_ranges);
    RUN(test_reference_actuator);
    RUN(test_area_conservation);
    RUN(test_drives_agree);
    RUN(test_injection_time);
    RUN(test_undrained_films);
    RUN(test_flags);
    RUN(test_unit_invariance);
    RUN(test_bond_range);
    RUN(test_paper_profiles);
    RUN(test_profile_convergence);
    RUN(test_invalid);
    return test_summary();
}
