/* bubblecast: time-resolved drainage of the film on the inside of a horizontal tube.
 *
 * Lubrication flow of the deposited film while the melt cures, psi the angle from the apex,
 * R the tube radius, h(psi, t) the film thickness:
 *
 *   dh/dt + (1/R) d/dpsi q = 0,
 *   q = h^3 / (3 mu(t)) [ rho g sin(psi) + (gamma / R^3) d/dpsi (h + h_psipsi) ],
 *
 * the capillary term optional (off by default: the leading-order model that Eq. 2 and the
 * similarity shape bc_cast_film_shape solve). The solver integrates in the reduced time
 * T = int_tau_w^t mu0/mu(t') dt' [s], in which the viscosity drops out, so a run to the
 * curing time costs no more than a run at constant viscosity. The domain is
 * 0 <= psi <= psi_max < pi: symmetry at the apex, free outflow at psi_max (towards the bath).
 *
 * Use: fill a definition, create the solver, advance it to the times you want, read the
 * profile h(psi) at each (the time history of the cross-section), destroy it:
 *
 *   bc_thin_film_def d = bc_thin_film_def_default();
 *   d.radius = 2.4e-3; d.h_initial = 0.8e-3; d.start_time = 300;
 *   bc_thin_film *tf; bc_thin_film_create(&d, &tf);
 *   for (k...) { bc_thin_film_advance(tf, t[k], &stats); bc_thin_film_profile(tf, ...); }
 *   bc_thin_film_destroy(tf);
 *
 * Equations, scheme, assumptions and references: src/cast/thin_film.c. */
#ifndef BUBBLECAST_THIN_FILM_H
#define BUBBLECAST_THIN_FILM_H

#include "bubblecast/base.h"
#include "bubblecast/material.h"

#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Which viscosity law drives the drainage. */
typedef enum bc_thin_film_viscosity {
    BC_THIN_FILM_CURING = 0,   ///< the material's law mu0 (1 - t/tau_c)^(-n)
    BC_THIN_FILM_CONSTANT = 1, ///< mu = mu0 at all times (T = t - tau_w)
} bc_thin_film_viscosity;

typedef struct bc_thin_film_def {
    bc_material material;          ///< density, mu0, cure_time, exponent [SI]; surface_tension
                                   ///< with capillarity. Default: the built-in VPS-32
    int viscosity;                 ///< bc_thin_film_viscosity, default BC_THIN_FILM_CURING
    double radius;                 ///< tube radius R [m], typ. 2.4e-3
    double gravity;                ///< [m/s^2], typ. 9.80665 (>= 0)
    double h_initial;              ///< uniform deposited film h_i [m], typ. 0.8e-3 (0 < h_i < R)
    const double *initial_profile; ///< optional: cell averages of h at the start [m],
                                   ///< `cells` values (bc_thin_film_cell_centre gives the
                                   ///< centres); copied at creation. NULL: uniform h_initial
    double start_time;             ///< tau_w, start of the drainage from mixing [s], typ. 300
                                   ///< (0 <= tau_w < tau_c)
    double psi_max;                ///< end of the domain [rad], typ. 2 pi/3 (0 < psi_max < pi)
    int cells;                     ///< finite volumes over [0, psi_max], typ. 256 (8..1000000)
    bool capillarity;              ///< include the capillary flux (stiff; implicit), default false
    double cfl;                    ///< Courant number of the gravity flux, typ. 0.4 (0 < cfl <= 1)
    double max_step;               ///< largest reduced-time step [s], typ. +Inf; set it when the
                                   ///< capillary flux dominates (gravity ~ 0): the implicit step is
                                   ///< stable at any size but accurate only for rate * step << 1
    int capillary_iterations;      ///< Picard passes per implicit stage (mobility update),
                                   ///< typ. 2 (1..20)
    long max_steps;                ///< step limit of one driver call, typ. 10000000
} bc_thin_film_def;

bc_thin_film_def bc_thin_film_def_default(void);

/* The solver: opaque, scratch allocated once at creation. */
typedef struct bc_thin_film bc_thin_film;

/* Statistics of one driver call; always filled, even on failure. */
typedef struct bc_thin_film_stats {
    long steps;          ///< accepted steps
    long rejected;       ///< rejected (halved) steps: negative or non-finite thickness
    long solves;         ///< banded linear solves (capillarity only)
    double time;         ///< time from mixing reached [s]
    double reduced_time; ///< reduced time T reached [s]
    double last_step;    ///< last accepted reduced-time step [s]
    int status;          ///< BC_OK or the failure
} bc_thin_film_stats;

/* The state of the film now. */
typedef struct bc_thin_film_state {
    double time;         ///< t from mixing [s]
    double reduced_time; ///< T = int_tau_w^t mu0/mu dt' [s]
    double viscosity;    ///< mu(t) [Pa s] (+Inf at the curing time)
    double apex;         ///< h(0) extrapolated from the first two cells [m]
    double h_min;        ///< thinnest cell [m]
    double h_max;        ///< thickest cell [m]
    double area;         ///< film area on one side, R int_0^psi_max h dpsi [m^2]
    double outflow;      ///< area that has left through psi_max since the start [m^2]
    long steps;          ///< accepted steps since creation
    unsigned flags;      ///< BC_FLAG_* bits (placeholder material, thick film > 0.1 R)
} bc_thin_film_state;

/* Validate the definition (messages name the field, value, unit and range) and create the
 * solver at t = tau_w, T = 0. *out is NULL on failure. */
int bc_thin_film_create(const bc_thin_film_def *def, bc_thin_film **out);

/* Free the solver; NULL does nothing. */
void bc_thin_film_destroy(bc_thin_film *tf);

/* Advance to the time `time` from mixing [s] (now <= time; <= tau_c for a curing melt, and
 * tau_c itself is allowed: the reduced time stays finite there). stats may be NULL. */
int bc_thin_film_advance(bc_thin_film *tf, double time, bc_thin_film_stats *stats);

/* Advance to the reduced time `reduced_time` [s] (now <= T <= T(tau_c)). */
int bc_thin_film_advance_reduced(bc_thin_film *tf, double reduced_time, bc_thin_film_stats *stats);

/* The map between time from mixing and reduced time, in closed form [s]. Outside
 * [tau_w, tau_c] (resp. [0, T(tau_c)]) they return NaN. */
double bc_thin_film_reduced_time(const bc_thin_film *tf, double time);
double bc_thin_film_time(const bc_thin_film *tf, double reduced_time);

void bc_thin_film_get_state(const bc_thin_film *tf, bc_thin_film_state *out);

/* Number of cells, and the centre of cell j [rad]. */
int bc_thin_film_cells(const bc_thin_film *tf);
double bc_thin_film_cell_centre(const bc_thin_film *tf, int j);

/* A snapshot: cell centres psi [rad] and cell averages h [m], at most capacity values;
 * *count gets the number of cells. Either array may be NULL. */
int bc_thin_film_profile(const bc_thin_film *tf, double *psi, double *h, int capacity, int *count);

/* h at any psi in [0, psi_max] [m]: the apex value below the first centre, linear between
 * centres, linear extrapolation beyond the last. NaN outside [0, psi_max]. */
double bc_thin_film_thickness_at(const bc_thin_film *tf, double psi);

#ifdef __cplusplus
}
#endif
#endif
