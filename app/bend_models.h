/* What the bend command prints and writes of a bend experiment (exp_bend.h): the table,
 * the library's JSON and CSV, the plots and run.json. */
#ifndef BC_APP_BEND_MODELS_H
#define BC_APP_BEND_MODELS_H

#include "cli.h"

#include "bubblecast/exp_bend.h"

/* The result on stdout: the library's JSON or CSV, or a table. */
void bend_print(cli_format format, const bc_exp_bend_result *r);
/* --out DIR: bend.csv, bend.json, kappa and rescaled plots, the deformed sections (fem),
 * run.json with the design as its input. */
int bend_write(const char *dir, int argc, char **argv, const bc_design *design,
               const bc_exp_bend_result *r);
/* The models' warnings (a model that failed, and why) on stderr. */
void bend_warn(const bc_bend_result *r);

#endif
