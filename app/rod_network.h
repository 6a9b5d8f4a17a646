/* A design's branched actuator on the rod command (app/rod_network.c): the branches of the
 * design's "network" section, solved at each kappa_n, printed and written. */
#ifndef BC_APP_ROD_NETWORK_H
#define BC_APP_ROD_NETWORK_H

#include "cli.h"
#include "rod_scenarios.h"

#include "bubblecast/io.h"

void rod_network_print(cli_format format, const bc_network_run *nr, const bc_design *d);
/* --out DIR: network.csv, network.json, shapes (x-y) and shapes_xz, centerlines (VTK) with
 * their series, surface.stl and .obj of the last value, run.json (input, options consumed). */
int rod_network_write(const char *dir, int argc, char **argv, cJSON *input, cJSON *options,
                      const bc_network_run *nr, const bc_design *d, double radius);

#endif
