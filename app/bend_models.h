/* The inflation models as the bend command runs them, and its outputs. */
#ifndef BC_APP_BEND_MODELS_H
#define BC_APP_BEND_MODELS_H

#include "cli.h"

#include "bubblecast/cast.h"
#include "bubblecast/inflate.h"
#include "bubblecast/io.h"
#include "bubblecast/section.h"

enum { BEND_SCALING = 1u << 0, BEND_ENERGY = 1u << 1, BEND_FEM = 1u << 2 };
#define BEND_MODELS 3

typedef struct bend_input {
    bc_profile profile;         ///< the wall
    double radius;              ///< [m]
    double shear_modulus;       ///< [Pa]
    double h_f;                 ///< membrane thickness h(0) [m]
    bool has_cast;              ///< the section was cast (cast is valid)
    const bc_cast_result *cast; ///< the cast, if any
    unsigned flags;             ///< flags raised while building the section
    bc_scaling_law law;         ///< the scaling law's constants
    int np;                     ///< pressures
    double *pressure;           ///< [Pa]
    double length;              ///< actuator length for the bending coefficient [m], or NaN
} bend_input;

#define BEND_SHAPES       3
#define BEND_SHAPE_POINTS 16384

/* A deformed cross-section: the outer boundary in [0, n/2), the void in [n/2, n). */
typedef struct bend_shape {
    double pressure; ///< [Pa]
    int n;
    double x[BEND_SHAPE_POINTS], y[BEND_SHAPE_POINTS]; ///< [m]
} bend_shape;

typedef struct bend_curve {
    const char *name;      ///< "scaling", "energy", "fem"
    bool ran;              ///< the model was asked for
    int status;            ///< BC_OK, BC_LIMIT_POINT, or the failure
    int points;            ///< points computed (fewer than np past a limit point)
    double *kappa;         ///< [1/m]
    double *stretch_axial; ///< fem: axial stretch [-], else NULL
    double *stretch_max;   ///< fem, energy: largest principal stretch [-], else NULL
    double *volume;        ///< fem: void volume per length [m^2], else NULL
    unsigned flags;        ///< BC_FLAG_* raised by the model
    bool has_limit;        ///< a pressure limit point was found
    double limit_pressure; ///< [Pa]
    double limit_kappa;    ///< [1/m]
    double coefficient;    ///< bending coefficient kappa_90 / P_90 [1/(m Pa)], or NaN
    double pressure_90;    ///< [Pa], or NaN
    int iterations;        ///< solver iterations in all
    double seconds;        ///< wall time of the model
    char message[512];     ///< why it stopped, if it did
    int shapes;            ///< deformed sections kept (fem)
    bend_shape shape[BEND_SHAPES];
} bend_curve;

typedef struct bend_result {
    bend_curve curve[BEND_MODELS];
} bend_result;

/* Run the models of the mask. Returns CLI_OK, or CLI_FAILED when every model asked for
 * failed (each curve says why). */
int bend_run(const bend_input *in, unsigned models, bend_result *out);
void bend_free(bend_result *r);
void bend_print(cli_format format, const bend_input *in, const bend_result *r);
int bend_write(const char *dir, int argc, char **argv, const bc_design *design,
               const bend_input *in, const bend_result *r);

#endif
