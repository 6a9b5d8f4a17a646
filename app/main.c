/* bubblecast: the command-line tool. Dispatches to one subcommand per app/cmd_*.c. */
#include "cli.h"
#include "commands.h"

#include "bubblecast/base.h"

#include <errno.h>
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
    fprintf(out,
            "\noptions:\n"
            "  %-14s %s\n"
            "  %-14s %s\n",
            "--help, -h", "print this help and exit", "--version",
            "print the version (bubblecast " BC_VERSION_STRING ") and exit");
    fprintf(out, "\n'bubblecast <command> --help' describes a command.\n"
                 "With no command, 'bubblecast' alone prints this help.\n");
}

/* Data go to stdout: a full disk or a closed pipe is a failure, not a success. Every path
 * out of main goes through here, so that nothing printed is lost silently. */
static int finish(int code)
{
    errno = 0;
    int flushed = fflush(stdout) == 0;
    int e = errno;
    if (flushed && ferror(stdout) && !e) {
        /* an earlier write failed and its errno is gone: one more byte says why */
        clearerr(stdout);
        fputc('\n', stdout);
        errno = 0;
        fflush(stdout);
        e = errno;
        flushed = 0;
    }
    if (!flushed || ferror(stdout)) {
        if (e)
            fprintf(stderr, "bubblecast: error: writing to standard output failed: %s\n",
                    strerror(e));
        else
            fprintf(stderr, "bubblecast: error: writing to standard output failed\n");
        return code ? code : CLI_FAILED;
    }
    return code;
}

int main(int argc, char **argv)
{
    cli_signals_install();
    if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 ||
        strcmp(argv[1], "help") == 0) {
        usage(stdout);
        return finish(0);
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("bubblecast %s\n", BC_VERSION_STRING);
        return finish(0);
    }
    const bc_command *c = bc_command_find(argv[1]);
    if (c) {
        unsigned long outer = cli_command_begin();
        return finish(cli_command_end(outer, c->run(argc - 1, argv + 1)));
    }
    fprintf(stderr, "bubblecast: error: unknown command '%s'\n\n", argv[1]);
    usage(stderr);
    return 2;
}
