/* The one serialisation of the experiments' results (JSON trees and text, CSV tables): the
 * command line, run.json and every binding print these, so that their numbers agree bit for
 * bit. Internal helpers here; the public entry points are bc_exp_*_json and _csv. */
#ifndef BC_IO_RESULT_JSON_H
#define BC_IO_RESULT_JSON_H

#include <cjson/cJSON.h>

/* cJSON_AddItemToObject and cJSON_AddItemToArray that delete the item when it cannot be
 * added (out of memory), rather than leave it unowned. */
void bc_json_add(cJSON *object, const char *key, cJSON *item);
void bc_json_push(cJSON *array, cJSON *item);
/* A JSON array of the first n values, with null where a value is not finite. */
cJSON *bc_json_values(const double *v, int n);
/* The flag keys of the BC_FLAG_* bits set in flags, as a JSON array. */
cJSON *bc_json_flags(unsigned flags);
/* A number, or null when it is not finite. */
cJSON *bc_json_number(double v);

/* The text of a tree built since mark (bc_alloc_refused() before building it), with every
 * number read back to the same double (json_print.h), as the command line prints it (with
 * a newline after it); NULL when an allocation was refused while building or printing (the tree
 * would have parts missing). The tree is deleted. Free the text with bc_io_free. */
char *bc_json_finish(cJSON *tree, unsigned long mark);

/* A design as a design file holds it (every field, SI numbers): the tree bc_design_to_json
 * prints, for run.json's input and the designed design files (the caller deletes it). */
struct bc_design;
cJSON *bc_design_tree(const struct bc_design *d);

/* The trees behind bc_exp_*_json, for the command line's run.json and reports (the caller
 * deletes them). */
struct bc_exp_bend_result;
cJSON *bc_exp_bend_tree(const struct bc_exp_bend_result *r);
struct bc_exp_cast_result;
cJSON *bc_exp_cast_tree(const struct bc_exp_cast_result *r);
struct bc_exp_program_result;
cJSON *bc_exp_program_tree(const struct bc_exp_program_result *r);
struct bc_rheology_fit_result;
cJSON *bc_rheology_fit_tree(const char *name, const char *base, const double *t, int n,
                            const struct bc_rheology_fit_result *r);
struct bc_exp_chain_result;
cJSON *bc_exp_chain_tree(const struct bc_exp_chain_result *r);

struct bc_exp_figures_result;
cJSON *bc_exp_figures_tree(const struct bc_exp_figures_result *r);

#endif
