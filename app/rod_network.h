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
} rod_network_run;

/* Solve the network (the free scenario's stem, rs's section) at each of the values. */
int rod_network_run_values(const rod_setup *rs, const bc_design *d, const double *kappa,
                           const double *pressure, int values, rod_network_run *nr);
void rod_network_run_free(rod_network_run *nr);
void rod_network_print(cli_format format, const rod_network_run *nr, const bc_design *d);
/* --out DIR: network.csv, network.json, shapes (x-y) and shapes_xz, centerlines (VTK) with
 * their series, surface.stl and .obj of the last value, run.json (input, options consumed). */
int rod_network_write(const char *dir, int argc, char **argv, cJSON *input, cJSON *options,
                      const rod_network_run *nr, const bc_design *d, double radius);

#endif
