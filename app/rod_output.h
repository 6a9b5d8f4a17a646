/* What the rod command prints and writes of a rod experiment (exp_rod.h): its table, the
 * library's JSON and CSV, the plots, the shapes, the VTK centerlines and the surfaces. */
#ifndef BC_APP_ROD_OUTPUT_H
#define BC_APP_ROD_OUTPUT_H

#include "bend_options.h"
#include "cli.h"

#include "bubblecast/exp_rod.h"

/* A motion's table, JSON or CSV; and --out DIR: motion.csv, motion.json, tip_motion.png
 * and .svg, the frames' shapes, centerlines (VTK, a series in time) and the last frame's
 * surface, run.json (input and options consumed). */
void rod_motion_print(cli_format format, const bc_scenario_motion *mo, const bc_rod_report *r);
int rod_motion_write(const char *dir, int argc, char **argv, cJSON *input, cJSON *options,
                     const bc_scenario_motion *mo, const bc_rod_report *r);
void rod_report_print(cli_format format, const bc_rod_report *r);
/* --out DIR: rod.csv, rod.json, the plots, the shapes, the VTK centerlines, and run.json
 * with input (the design, taken) as its resolved input and the resolved rod options
 * (taken) among its results. */
int rod_report_write(const char *dir, int argc, char **argv, cJSON *input, cJSON *options,
                     const bc_rod_report *r);

/* The result on stdout: the library's JSON (bc_exp_rod_json) or CSV, or the table. */
void rod_print(cli_format format, const bc_exp_rod_result *r);
/* A design's branched actuator (app/rod_network.c): its table, and --out DIR: network.csv,
 * network.json, shapes (x-y) and shapes_xz, centerlines (VTK) with their series, surface.stl
 * and .obj of the last value, run.json (input, options consumed). */
void rod_network_print(cli_format format, const bc_network_run *nr, const bc_design *d);
int rod_network_write(const char *dir, int argc, char **argv, cJSON *input, cJSON *options,
                      const bc_network_run *nr, const bc_design *d, double radius);

#endif
