/* A design's branched actuator on the rod command (app/rod_network.c): the branches of the
 * design's "network" section, solved at each kappa_n, printed and written. */
#ifndef BC_APP_ROD_NETWORK_H
#define BC_APP_ROD_NETWORK_H

#include "cli.h"
#include "rod_scenarios.h"

#include "bubblecast/io.h"

typedef struct rod_network_run {
    int branches, values, done, points;
    int segments[BC_DESIGN_MAX_SEGMENTS];
    double *pressure, *kappa; ///< [Pa] (NaN: kappa_n given), [1/m]
    double *tip;              ///< values x branches x 3 [m]
    int *sweeps;
    double *mismatch;
    double *xyz; ///< values x points x 3, the branches one after another [m]
    unsigned flags;
    /* A motion (time != NULL): the values are frames evenly spaced in time. */
    double *time;                             ///< [s]
    double *kinetic, *potential;              ///< [J]
    double window;                            ///< the amplitude's window, the last period [s]
    double amplitude[BC_DESIGN_MAX_SEGMENTS]; ///< half the largest distance between two
                                              ///< positions of each tip in the window [m]
    bc_rod_stats stats;                       ///< summed over the frames
    double mass_per_length, drag_normal, drag_tangent;
    int surface_chosen; ///< 1: the surface is surface_frame's, else the last value's
    int surface_frame;
} rod_network_run;

/* Solve the network (the free scenario's stem, rs's section) at each of the values. */
int rod_network_run_values(const rod_setup *rs, const bc_design *d, const double *kappa,
                           const double *pressure, int values, rod_network_run *nr);
/* The network's motion from rest at P(0) for g->duration (rod.h, the networks' motion),
 * kappa_n following the program through the curvature model; frames >= 2 evenly spaced;
 * window: the amplitude's, ending with the motion (the program's period for a sine). */
int rod_network_run_motion(const rod_setup *rs, const bc_design *d, const rod_curvature *c,
                           const rod_program *g, const bc_rod_dynamics *dyn, int frames,
                           double window, rod_network_run *nr);
void rod_network_run_free(rod_network_run *nr);
void rod_network_print(cli_format format, const rod_network_run *nr, const bc_design *d);
/* --out DIR: network.csv, network.json, shapes (x-y) and shapes_xz, centerlines (VTK) with
 * their series, surface.stl and .obj of the last value, run.json (input, options consumed). */
int rod_network_write(const char *dir, int argc, char **argv, cJSON *input, cJSON *options,
                      const rod_network_run *nr, const bc_design *d, double radius);

#endif
