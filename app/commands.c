/* The table of the tool's commands, shared by main.c and cli_call.c. */
#include "commands.h"

#include <string.h>

const bc_command bc_commands[] = {
    {"run", bc_cmd_run, "the whole chain of a design file, with an HTML report"},
    {"cast", bc_cmd_cast, "cast an actuator: from a recipe to its cross-section"},
    {"bend", bc_cmd_bend, "inflate an actuator: curvature against pressure"},
    {"rod", bc_cmd_rod, "the actuator as a rod: free bend, blocking force, hanging muscle"},
    {"design", bc_cmd_design, "program an actuator: from target motions to a casting recipe"},
    {"figures", bc_cmd_figures, "the modelling side of the paper's figures, with their data"},
    {"validate", bc_cmd_validate, "check a design file and say what it holds"},
    {"init", bc_cmd_init, "write a commented starting design"},
    {"materials", bc_cmd_materials, "list the built-in elastomers"},
    {"fit-rheology", bc_cmd_fit_rheology, "fit mu0, tau_c, n to a viscosity-time table"},
};

const int bc_command_count = (int)(sizeof bc_commands / sizeof bc_commands[0]);

const bc_command *bc_command_find(const char *name)
{
    for (int i = 0; i < bc_command_count; i++)
        if (strcmp(name, bc_commands[i].name) == 0)
            return &bc_commands[i];
    return NULL;
}
