/* bubblecast: the command-line tool. Dispatches to one subcommand per app/cmd_*.c. */
#include "commands.h"

#include "bubblecast/base.h"

#include <stdio.h>
#include <string.h>

typedef struct command {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
} command;

static const command k_commands[] = {
    {"run", bc_cmd_run, "the whole chain of a design file, with an HTML report"},
    {"cast", bc_cmd_cast, "cast an actuator: from a recipe to its cross-section"},
    {"bend", bc_cmd_bend, "inflate an actuator: curvature against pressure"},
    {"rod", bc_cmd_rod, "the actuator as a rod: free bend, blocking force, hanging muscle"},
    {"design", bc_cmd_design, "program an actuator: from target motions to a casting recipe"},
    {"validate", bc_cmd_validate, "check a design file and say what it holds"},
    {"init", bc_cmd_init, "write a commented starting design"},
    {"materials", bc_cmd_materials, "list the built-in elastomers"},
    {"fit-rheology", bc_cmd_fit_rheology, "fit mu0, tau_c, n to a viscosity-time table"},
};

static void usage(FILE *out)
{
    fprintf(out, "usage: bubblecast <command> [options] [design.json]\n\n"
                 "Design, simulate and program bubble-cast soft actuators\n"
                 "(Jones, Jambon-Puillet, Marthelot & Brun, Nature 599, 229, 2021).\n\n"
                 "commands:\n");
    for (size_t i = 0; i < sizeof k_commands / sizeof k_commands[0]; i++)
        fprintf(out, "  %-14s %s\n", k_commands[i].name, k_commands[i].summary);
    fprintf(out, "\n'bubblecast <command> --help' describes a command.\n"
                 "With no command, 'bubblecast' alone prints this help.\n");
}

int main(int argc, char **argv)
{
    if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 ||
        strcmp(argv[1], "help") == 0) {
        usage(stdout);
        return 0;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("bubblecast %s\n", BC_VERSION_STRING);
        return 0;
    }
    for (size_t i = 0; i < sizeof k_commands / sizeof k_commands[0]; i++)
        if (strcmp(argv[1], k_commands[i].name) == 0) {
            int code = k_commands[i].run(argc - 1, argv + 1);
            /* Data go to stdout: a full disk or a closed pipe is a failure, not a success. */
            if (fflush(stdout) != 0 || ferror(stdout)) {
                fprintf(stderr, "bubblecast: error: writing the output failed\n");
                return code ? code : 1;
            }
            return code;
        }
    fprintf(stderr, "bubblecast: error: unknown command '%s'\n\n", argv[1]);
    usage(stderr);
    return 2;
}
