/* The rod experiment's serialisation, inside the project: the trees behind bc_exp_rod_json
 * (for run.json and the reports) and the observables' columns (the command line's table and
 * plots read them, so that a column's name, unit and value are defined once). */
#ifndef BC_IO_RESULT_ROD_H
#define BC_IO_RESULT_ROD_H

#include "bubblecast/exp_rod.h"

#include <cjson/cJSON.h>
#include <stdio.h>

enum { IN_JSON = 1, IN_CSV = 2, IN_TABLE = 4 };

typedef struct bc_rod_column {
    const char *key;    ///< JSON key
    const char *csv;    ///< CSV header, with the unit
    const char *head;   ///< table header, with the unit
    double scale;       ///< table value = SI value * scale
    unsigned where;     ///< IN_* bits
    unsigned scenarios; ///< 1 << scenario bits
    double (*get)(const bc_rod_report *r, const bc_rod_point *p, double pressure);
} bc_rod_column;

extern const bc_rod_column bc_rod_columns[];
extern const int bc_rod_column_count;
/* Whether the column is shown in a place (IN_* bits) for the report's scenario. */
bool bc_rod_column_has(const bc_rod_report *r, const bc_rod_column *c, unsigned where);
/* The column's SI value at the run's point i. */
double bc_rod_column_value(const bc_rod_report *r, const bc_rod_column *c, int i);

cJSON *bc_rod_report_tree(const bc_rod_report *r);
void bc_rod_report_csv(FILE *f, const bc_rod_report *r);
cJSON *bc_rod_motion_tree(const bc_scenario_motion *mo, const bc_rod_report *r);
void bc_rod_motion_csv(FILE *f, const bc_scenario_motion *mo);
cJSON *bc_network_tree(const bc_network_run *nr, const bc_design *d);
void bc_network_csv(FILE *f, const bc_network_run *nr);
cJSON *bc_exp_rod_tree(const bc_exp_rod_result *r);
cJSON *bc_exp_rod_options_tree(const bc_exp_rod_result *r);

#endif
