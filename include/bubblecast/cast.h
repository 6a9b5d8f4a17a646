/* bubblecast: the casting process, from a recipe to the wall-thickness profile.
 *
 * Order of computation: capillary number Ca -> deposited film h_i (Bretherton, Eq. 1) ->
 * drained apex film h_f (Eq. 2, gravity drainage with a curing viscosity) -> the bath at
 * the bottom (Young-Laplace, liquid area conserved) -> the matched profile h(psi).
 * Geometry of the cross-section: origin on the tube axis, y up, psi the central angle from
 * the top (psi = 0 at the apex, pi at the bottom), symmetric about the vertical.
 * Equations, assumptions and references: docs/models/cast.md. */
#ifndef BUBBLECAST_CAST_H
#define BUBBLECAST_CAST_H

#include "bubblecast/base.h"
#include "bubblecast/material.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Deposition (Eq. 1; Bretherton 1961, Aussillous & Quere 2000) ------------------ */

#define BC_CAST_BETA_DEFAULT 2.65
#define BC_CAST_BRETHERTON   1.34

/* h_i [m] = R 1.34 Ca^(2/3) / (1 + 1.34 beta Ca^(2/3)). NaN on invalid input. */
double bc_cast_film_thickness(double radius, double ca, double beta);

/* The capillary number that deposits h_i; BC_ERR_INFEASIBLE if h_i >= R / beta. */
int bc_cast_capillary_for_film(double radius, double h_i, double beta, double *ca);

/* Syringe flow rate [m^3/s] that drives a bubble of speed U [m/s] leaving a film h_i:
 * the bubble's cross-section grows at Q = pi (R - h_i)^2 U. */
double bc_cast_flow_rate(double radius, double h_i, double speed);

/* The bubble speed [m/s] produced by a flow rate Q [m^3/s] (Q(U) is monotonic; solved by
 * bracketing). viscosity [Pa s] and surface_tension [N/m] set Ca = mu U / gamma. */
int bc_cast_speed_for_flow_rate(double radius, double flow_rate, double viscosity,
                                double surface_tension, double beta, double *speed);

/* ---- Drainage of the upper film (Eq. 2) --------------------------------------------- */

/* General form, any viscosity law: h_f = sqrt(3 R / (2 rho g J)), J = int dt/mu [1/Pa]. */
double bc_cast_drained_thickness(double radius, double density, double gravity,
                                 double fluidity_integral);

/* J = int_t0^t1 dt / mu(t) [1/Pa] for any viscosity law mu(t, user) [Pa s], by adaptive
 * quadrature (relative tolerance 1e-12); mu may diverge at t1. */
int bc_cast_fluidity_integral(double (*viscosity)(double t, void *user), void *user, double t0,
                              double t1, double *fluidity_integral);

/* The apex film with the memory of its start: 1/h^2 = 1/h_i^2 + 2 rho g J / (3 R). */
double bc_cast_apex_thickness(double radius, double density, double gravity,
                              double fluidity_integral, double h_i);

/* Eq. 2 of the paper for the power-law viscosity, drainage from tau_w to tau_c:
 * h_f^2 = 3 mu0 R (n+1) tau_c^n / (2 rho g (tau_c - tau_w)^(n+1)). */
int bc_cast_eq2(const bc_material *m, double radius, double wait_time, double gravity, double *h_f);

/* The waiting time tau_w [s] that drains the apex to h_f, with the memory of h_i
 * (h_i = +Inf for Eq. 2 itself). BC_ERR_INFEASIBLE if h_f >= h_i or if even tau_w = 0
 * leaves a film thicker than h_f (the message says what would make it feasible). */
int bc_cast_wait_for_thickness(const bc_material *m, double radius, double gravity, double h_f,
                               double h_i, double *wait_time);

/* Similarity shape of the drained film, g(psi) = h(psi)/h(0), 0 <= psi < pi:
 *   g^2 = (2/3) sin(psi)^(-2/3) int_0^psi sin(s)^(-1/3) ds,  g = 1 + psi^2/16 + ...
 * (separable long-time solution of the thin-film equation on the inside of a horizontal
 * cylinder; docs/models/cast.md). */
double bc_cast_film_shape(double psi);

/* ---- The drained film, exactly ------------------------------------------------------
 *
 * The same leading-order drainage from a uniform film h_i, solved exactly by
 * characteristics: w = h^3 sin(psi) is constant along dpsi/dT = (rho g / (mu0 R))
 * sin(psi) h^2 (T the reduced time), so with the reduced drainage tau = rho g h_i^2 J / R,
 *     F(psi) - F(psi0) = tau sin(psi0)^(2/3),   h(psi) = h_i (sin(psi0) / sin(psi))^(1/3),
 * F as in bc_cast_film_shape. The apex is h_i (1 + 2 tau / 3)^(-1/2), and
 * int_0^psi h dpsi' = h_i (psi0 + (2/3) tau sin(psi0)) (mass balance along the
 * characteristic). As tau -> infinity, h -> h_apex g(psi); the difference is the memory of
 * the start, of relative size (h_apex / h_i)^8 / 54. Valid where the characteristics have
 * not crossed (psi0 <= pi/2: the film above the bath). */
typedef struct bc_film {
    double h_i; ///< deposited film [m]; 0 for no film (a bare wall)
    double tau; ///< reduced drainage rho g h_i^2 J / R [-]
} bc_film;

/* The film of deposited thickness h_i [m] drained to the apex h_apex [m] (h_apex < h_i):
 * tau = (3/2) ((h_i / h_apex)^2 - 1). */
bc_film bc_film_from_apex(double h_i, double h_apex);
/* Apex thickness h(0) [m]. */
double bc_film_apex(const bc_film *f);
/* h(psi) [m], dh/dpsi [m/rad] and int_0^psi h dpsi' [m rad] for 0 <= psi <= pi/2 and beyond
 * while the characteristics have not crossed; NaN outside. */
double bc_film_thickness(const bc_film *f, double psi);
double bc_film_slope(const bc_film *f, double psi);
double bc_film_integral(const bc_film *f, double psi);

/* ---- The bath (Young-Laplace) -------------------------------------------------------- */

#define BC_BATH_MAX_POINTS 4097

typedef struct bc_bath_def {
    int steps;          ///< integration steps along the meniscus, typ. 256 (<= 4096)
    double tolerance;   ///< relative tolerance on the two conditions, typ. 1e-12
    int max_iterations; ///< iteration limit of the shooting, typ. 100
} bc_bath_def;

bc_bath_def bc_bath_def_default(void);

typedef struct bc_bath {
    double contact_psi;           ///< psi* where the meniscus meets the film [rad]
    double curvature_bottom;      ///< curvature of the free surface at its lowest point [1/m]
    double y_bottom;              ///< height of the lowest point of the free surface [m]
    double wall_radius;           ///< radius of the film's inner surface at psi* [m]
    double bond;                  ///< rho g a^2 / gamma with a = wall_radius [-]
    double void_area;             ///< area enclosed by film and meniscus, as solved [m^2]
    double arc_length;            ///< arc length of the meniscus from the bottom to the contact [m]
    int n;                        ///< points of the meniscus polyline (steps + 1)
    double x[BC_BATH_MAX_POINTS]; ///< meniscus from the bottom (x = 0) to the contact [m]
    double y[BC_BATH_MAX_POINTS]; ///< [m]
    double theta[BC_BATH_MAX_POINTS]; ///< tangent angle along it [rad]
    int iterations;                   ///< shooting iterations
    double residual;                  ///< largest relative residual of the conditions at the end
    int status;                       ///< BC_OK or the failure
} bc_bath;

/* Solve the static free surface at the bottom of a tube of outer radius R whose upper wall
 * carries the drained film r_film(psi) = R - h(psi), h from bc_film_thickness (film NULL or
 * h_i = 0: a bare circular wall); zero contact angle (the surface meets the film
 * tangentially), liquid area conserved: the void has area void_area.
 * capillary_length = sqrt(gamma / (rho g)) [m]. BC_ERR_INFEASIBLE if void_area exceeds the
 * largest void the film admits (the film alone holds more liquid); the bath of that largest
 * void is then left in *out. Always fills *out (last state and statistics on failure). */
int bc_cast_bath_solve(double radius, const bc_film *film, double capillary_length,
                       double void_area, const bc_bath_def *def, bc_bath *out);

/* ---- The whole cast ------------------------------------------------------------------ */

typedef enum bc_cast_drive {
    BC_DRIVE_CA = 0,        ///< capillary number given
    BC_DRIVE_SPEED = 1,     ///< bubble speed given
    BC_DRIVE_FLOW_RATE = 2, ///< syringe flow rate given
    BC_DRIVE_FILM = 3,      ///< target deposited film h_i given
} bc_cast_drive;

#define BC_PROFILE_MAX_POINTS 4097

typedef struct bc_cast_def {
    bc_material material; ///< the elastomer (bc_material_find for built-ins)
    double radius;        ///< tube (outer) radius R [m], typ. 2.4e-3
    int drive;            ///< bc_cast_drive: which of the next four is given
    double ca;            ///< capillary number [-], typ. 3
    double speed;         ///< bubble speed U [m/s]
    double flow_rate;     ///< syringe flow rate Q [m^3/s]
    double film;          ///< target deposited film h_i [m]
    double inject_time;   ///< bubble injection time from mixing [s]; NaN: at wait_time
    double wait_time;     ///< tau_w, start of the final drainage from mixing [s], typ. 300
    double beta;          ///< Eq. 1 coefficient [-], typ. 2.65
    double gravity;       ///< [m/s^2], typ. 9.80665
    int profile_points;   ///< samples of h(psi) over [0, pi], typ. 181 (2..4097)
    bc_bath_def bath;     ///< bath solver settings
} bc_cast_def;

bc_cast_def bc_cast_def_default(void);

typedef struct bc_cast_result {
    double radius;           ///< tube radius R [m]
    double ca;               ///< capillary number at injection [-]
    double speed;            ///< bubble speed [m/s]
    double flow_rate;        ///< syringe flow rate [m^3/s]
    double viscosity;        ///< melt viscosity at injection [Pa s]
    double h_i;              ///< deposited film [m]
    double h_f;              ///< drained apex film, with the memory of h_i [m]
    bc_film film;            ///< the drained film on the upper wall
    double h_f_eq2;          ///< Eq. 2 of the paper (h_i -> infinity) [m]
    double bond;             ///< rho g R^2 / gamma [-]
    double capillary_length; ///< sqrt(gamma / (rho g)) [m]
    double deposited_area;   ///< liquid area after injection, pi (R^2 - (R - h_i)^2) [m^2]
    bc_bath bath;            ///< the bath, solved on the film
    int n;                   ///< profile samples
    double psi[BC_PROFILE_MAX_POINTS]; ///< central angle [rad], 0..pi
    double h[BC_PROFILE_MAX_POINTS];   ///< wall thickness along the ray at psi [m]
    unsigned flags;                    ///< BC_FLAG_* bits
} bc_cast_result;

/* Check a recipe as bc_cast_run does, without casting: BC_OK, or BC_ERR_INVALID naming the
 * field, its value, its unit and its range (the programs check their base recipe so). */
int bc_cast_validate(const bc_cast_def *def);

/* Run the whole cast. Always fills what it computed; the flags say where a model was used
 * outside its range. */
int bc_cast_run(const bc_cast_def *def, bc_cast_result *out);

/* Thickness h(psi) of the matched profile of a solved cast at any psi in [-pi, pi],
 * h(-psi) = h(psi) [m]; NaN outside. */
double bc_cast_thickness_at(const bc_cast_result *r, double psi);

/* The cast's wall as a profile of n samples (uniform in psi) with psi* recorded. Needs
 * section.h; BC_ERR_INVALID if the void does not contain the axis (not star-shaped). */
struct bc_profile;
int bc_cast_profile(const bc_cast_result *r, int n, struct bc_profile *out);

/* The void's outline as a closed counterclockwise polygon (first point not repeated):
 * the film's inner surface sampled with film_points per side, then the meniscus. Writes
 * at most capacity points; *count gets the number needed. */
int bc_cast_void_outline(const bc_cast_result *r, int film_points, double *x, double *y,
                         int capacity, int *count);

#ifdef __cplusplus
}
#endif
#endif
