/* bubblecast: the command-line tool. Dispatches to one subcommand per app/cmd_*.c. */
#include "cli.h"
#include "commands.h"

#include "bubblecast/base.h"

#include <stdio.h>
#include <string.h>

static void usage(FILE *out)
{
    fprintf(out, "usage: bubblecast <command> [options] [design.json]\n\n"
                 "Design, simulate and program bubble-cast soft actuators\n"
                 "(Jones, Jambon-Puillet, Marthelot & Brun, Nature 599, 229, 2021).\n\n"
                 "commands:\n");
    for (int i = 0; i < bc_command_count; i++)
        fprintf(out, "  %-14s %s\n", bc_commands[i].name, bc_commands[i].summary);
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
    const bc_command *c = bc_command_find(argv[1]);
    if (c) {
        unsigned long outer = cli_command_begin();
        int code = cli_command_end(outer, c->run(argc - 1, argv + 1));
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
