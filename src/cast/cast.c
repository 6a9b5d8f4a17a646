/* The whole cast: recipe -> capillary number -> deposited film -> drained apex -> bath ->
 * matched profile. Each stage is its own file (deposition.c, drainage.c, bath.c,
 * profile.c); this one validates the recipe, chains them and raises the flags. */
#include "bubblecast/cast.h"
#include "bubblecast/section.h"

#include "cast/cast_internal.h"
#include "core/core.h"

#include <math.h>
#include <string.h>

bc_cast_def bc_cast_def_default(void)
{
    bc_cast_def d;
    memset(&d, 0, sizeof d);
    bc_material_find("VPS-32", &d.material);
    d.radius = 2.4e-3;
    d.drive = BC_DRIVE_CA;
    d.ca = 3.0;
    d.speed = NAN;
    d.flow_rate = NAN;
    d.film = NAN;
    d.inject_time = NAN;
    d.wait_time = 300.0;
    d.beta = BC_CAST_BETA_DEFAULT;
    d.gravity = BC_GRAVITY;
    d.profile_points = 181;
    d.bath = bc_bath_def_default();
    return d;
}

int cast_check_drive(const bc_cast_def *d)
{
    /* Tubes 10 um to 10 cm across, bubbles blown at 1 nm/s to 10 m/s (the paper's at about
     * mm/s, Ca 1e-3 to 10): Ca = mu U / gamma stays finite for every material that
     * bc_material_validate accepts. */
    switch (d->drive) {
    case BC_DRIVE_CA:
        return bc_check_range("ca", d->ca, "", 1e-12, false, 1e4, false);
    case BC_DRIVE_SPEED:
        return bc_check_range("speed", d->speed, "m/s", 1e-9, false, 10, false);
    case BC_DRIVE_FLOW_RATE:
        return bc_check_range("flow_rate", d->flow_rate, "m^3/s", 1e-20, false, 1e-2, false);
    case BC_DRIVE_FILM:
        return bc_check_range("film", d->film, "m", 1e-9, false, 0.1, false);
    default:
        return bc_error(BC_ERR_INVALID, "drive = %d: must be one of ca, speed, flow_rate, film",
                        d->drive);
    }
}

int cast_check_radius(double radius)
{
    return bc_check_range("radius", radius, "m", 1e-5, false, 0.1, false);
}

int bc_cast_validate(const bc_cast_def *d)
{
    if (!d)
        return bc_error(BC_ERR_INVALID, "cast: NULL definition");
    int s;
    if ((s = bc_material_validate(&d->material)) || (s = cast_check_radius(d->radius)) ||
        (s = bc_check_range("beta", d->beta, "", 1, true, 10, false)) ||
        (s = bc_check_range("gravity", d->gravity, "m/s^2", 1e-3, false, 1e3, false)))
        return s;
    if (!(d->wait_time >= 0 && d->wait_time < d->material.cure_time))
        return bc_error(BC_ERR_INVALID,
                        "wait_time = %g s: must be in [0, %g) s (tau_w, --wait or \"wait\" in "
                        "the design's cast section, counted from mixing, must come before the "
                        "curing time of %s)",
                        d->wait_time, d->material.cure_time, d->material.name);
    if (!isnan(d->inject_time) && !(d->inject_time >= 0 && d->inject_time <= d->wait_time))
        return bc_error(BC_ERR_INVALID,
                        "inject_time = %g s: must be in [0, %g] s (--inject-at or "
                        "\"inject_at\": the bubble is blown before the final drainage starts "
                        "at the waiting time)",
                        d->inject_time, d->wait_time);
    if (d->profile_points < 2 || d->profile_points > BC_PROFILE_MAX_POINTS)
        return bc_error(BC_ERR_INVALID, "profile_points = %d: must be in [2, %d]",
                        d->profile_points, BC_PROFILE_MAX_POINTS);
    switch (d->drive) {
    case BC_DRIVE_CA:
    case BC_DRIVE_SPEED:
    case BC_DRIVE_FLOW_RATE:
    case BC_DRIVE_FILM:
        return cast_check_drive(d);
    default:
        return bc_error(BC_ERR_INVALID, "drive = %d: must be one of ca, speed, flow_rate, film",
                        d->drive);
    }
}

/* Ca, U, Q and h_i from whichever of them the recipe gives. */
static int deposit(const bc_cast_def *d, bc_cast_result *r)
{
    const bc_material *m = &d->material;
    double gamma = m->surface_tension, mu = r->viscosity, R = d->radius;
    int s = BC_OK;
    switch (d->drive) {
    case BC_DRIVE_CA:
        r->ca = d->ca;
        break;
    case BC_DRIVE_SPEED:
        r->ca = mu * d->speed / gamma;
        break;
    case BC_DRIVE_FLOW_RATE: {
        double u = NAN;
        s = bc_cast_speed_for_flow_rate(R, d->flow_rate, mu, gamma, d->beta, &u);
        r->ca = mu * u / gamma;
        break;
    }
    case BC_DRIVE_FILM:
        s = bc_cast_capillary_for_film(R, d->film, d->beta, &r->ca);
        break;
    }
    if (s)
        return s;
    r->speed = r->ca * gamma / mu;
    r->h_i = bc_cast_film_thickness(R, r->ca, d->beta);
    r->flow_rate = bc_cast_flow_rate(R, r->h_i, r->speed);
    return BC_OK;
}

int bc_cast_run(const bc_cast_def *d, bc_cast_result *r)
{
    if (!d || !r)
        return bc_error(BC_ERR_INVALID, "cast: missing definition or result");
    memset(r, 0, offsetof(bc_cast_result, bath));
    r->n = 0;
    r->flags = 0;
    int s = bc_cast_validate(d);
    if (s)
        return s;
    const bc_material *m = &d->material;
    double R = d->radius, g = d->gravity;
    r->radius = R;
    double t_inject = isnan(d->inject_time) ? d->wait_time : d->inject_time;
    r->viscosity = bc_material_viscosity(m, t_inject);
    /* close enough to the curing time, mu0 (1 - t/tau_c)^-n overflows */
    if (!isfinite(r->viscosity))
        return bc_error(BC_ERR_INVALID,
                        "%s = %.15g s: the viscosity there, %g Pa s, is not finite: the liquid "
                        "has gelled (tau_c = %g s)",
                        isnan(d->inject_time) ? "wait_time" : "inject_time", t_inject, r->viscosity,
                        m->cure_time);
    if ((s = deposit(d, r)))
        return s;
    if (!isfinite(r->ca) || !isfinite(r->h_i) || !isfinite(r->speed))
        return bc_error(BC_ERR_INVALID,
                        "cast: Ca = %g, U = %g m/s, h_i = %g m: not finite for this recipe", r->ca,
                        r->speed, r->h_i);
    r->deposited_area = BC_PI * (R * R - (R - r->h_i) * (R - r->h_i));

    double j = bc_material_fluidity_integral(m, d->wait_time, m->cure_time);
    r->h_f = bc_cast_apex_thickness(R, m->density, g, j, r->h_i);
    r->h_f_eq2 = bc_cast_drained_thickness(R, m->density, g, j);
    r->capillary_length = sqrt(m->surface_tension / (m->density * g));
    r->bond = R * R / (r->capillary_length * r->capillary_length);

    if (m->placeholder)
        r->flags |= BC_FLAG_PLACEHOLDER_MATERIAL;
    if (r->h_f_eq2 >= r->h_i)
        r->flags |= BC_FLAG_DRAINAGE_MEMORY;
    if (r->h_f > 0.1 * R)
        r->flags |= BC_FLAG_THICK_FILM;
    if (r->ca < 1e-3 || r->ca > 10)
        r->flags |= BC_FLAG_CA_OUTSIDE_DATA;

    /* With the exact film the bath nearly always forms; when it would hold less than the
     * solver resolves (about 1e-13 of the void), the largest-void limit is kept, flagged. */
    double void_area = BC_PI * (R - r->h_i) * (R - r->h_i);
    r->film.h_i = r->h_i;
    r->film.tau = m->density * g * r->h_i * r->h_i * j / R;
    s = bc_cast_bath_solve(R, &r->film, r->capillary_length, void_area, &d->bath, &r->bath);
    if (s == BC_ERR_INFEASIBLE && r->bath.n > 1) {
        r->flags |= BC_FLAG_NO_BATH;
        bc_clear_error();
    } else if (s) {
        return bc_error_context(s, "bath: ");
    }
    if (r->bath.bond < 0.01 || r->bath.bond > 100)
        r->flags |= BC_FLAG_BOND_OUTSIDE_RANGE;
    return bc_cast_profile_fill(r, d->profile_points);
}

int bc_cast_profile(const bc_cast_result *r, int n, bc_profile *out)
{
    if (!r || !out)
        return bc_error(BC_ERR_INVALID, "cast profile: missing cast or profile");
    if (r->flags & BC_FLAG_VOID_OFF_CENTRE)
        return bc_error(BC_ERR_INVALID,
                        "cast profile: the void does not contain the tube axis (Bond number "
                        "%g): its wall is not a profile h(psi) along rays",
                        r->bond);
    if (n < 2 || n > BC_SECTION_PROFILE_MAX)
        return bc_error(BC_ERR_INVALID, "cast profile: %d samples: must be in [2, %d]", n,
                        BC_SECTION_PROFILE_MAX);
    static _Thread_local double psi[BC_SECTION_PROFILE_MAX], h[BC_SECTION_PROFILE_MAX];
    for (int i = 0; i < n; i++) {
        psi[i] = BC_PI * i / (n - 1);
        h[i] = bc_cast_thickness_at(r, psi[i]);
    }
    int s = bc_profile_from_samples(r->radius, psi, h, n, out);
    if (s == BC_OK)
        out->membrane_half_angle = r->bath.contact_psi;
    return s;
}
