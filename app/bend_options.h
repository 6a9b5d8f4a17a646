/* The options that say which cross-section bends and by which law, shared by the commands
 * that inflate an actuator (bend, rod): the section cast by the casting options, cast to a
 * target membrane (--hf), a concentric annulus (--section uniform --thickness) or a
 * measured profile (--profile), the scaling law's constants, and the inflation models. */
#ifndef BC_APP_BEND_OPTIONS_H
#define BC_APP_BEND_OPTIONS_H

#include "bend_models.h"
#include "cli.h"

#include "bubblecast/cast.h"
#include "bubblecast/inflate.h"
#include "bubblecast/io.h"
#include "bubblecast/section.h"

/* The section options: the library's section setup, and the measured profile's file that
 * the command line reads into it. */
typedef struct bend_setup {
    bc_section_setup sec;
    const char *profile_path; ///< --profile
    cli_table profile;        ///< its table, read by bend_setup_load
} bend_setup;

extern const char *const bend_section_options_help;

void bend_setup_init(bend_setup *s);

/* If argv[*i] is one of --hf, --section, --thickness, --profile, --prefactor, --exponent,
 * apply it, advance *i and set *taken; a bad value prints its message (CLI_BAD_INPUT). */
int bend_setup_option(int argc, char **argv, int *i, bend_setup *s, bool *taken);

/* The options that do not go together, once all are parsed. */
int bend_setup_check(const bend_setup *s);

/* Read --profile's table into the section setup (nothing without --profile). */
int bend_setup_load(bend_setup *s);
void bend_setup_free(bend_setup *s);

/* The command line of a command that casts and inflates: --help prints usage and returns
 * -1; the positional design file (flags: the options that take no value, as for
 * cli_find_design) is loaded into *design first, so that options override it; then each
 * casting option or bend_setup_option is applied, and any other is handed to option(argc,
 * argv, &i, ctx), which applies it (advancing i past its value) or returns its error. */
typedef int (*bend_option_fn)(int argc, char **argv, int *i, void *ctx);
int bend_parse(int argc, char **argv, const char *command, const char *const *flags,
               void (*usage)(FILE *), bc_design *design, bend_setup *setup, bend_option_fn option,
               void *ctx);

/* --model: scaling, energy, fem, all, or a comma-separated list, as BEND_* bits. */
int bend_parse_models(const char *v, unsigned *models);

#endif
