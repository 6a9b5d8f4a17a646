/* The tool's commands run inside a test (test_alloc_fail_cli, the csv fuzzer), as
 * `bubblecast argv...` would run them: the command's function called with its exit-code
 * bookkeeping, its standard output and error captured into strings for the test to read.
 * Test scaffolding only: the product's bindings call the library, never the commands. */
#ifndef BC_TESTS_IN_PROCESS_H
#define BC_TESTS_IN_PROCESS_H

#include "cli.h"
#include "commands.h"

#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

/* Everything written to a temporary file, as a string (NULL if it cannot be read). */
static char *in_process_slurp(FILE *f) { return fflush(f) == 0 ? cli_read_stream(f) : NULL; }

static int in_process_run(const bc_command *c, int argc, char **argv, char **out, char **err)
{
    /* err NULL: the standard error left as it is (a caller that shows it as it comes) */
    const int capture_err = err != NULL;
    FILE *fo = tmpfile(), *fe = capture_err ? tmpfile() : NULL;
    if (!fo || (capture_err && !fe)) {
        if (fo)
            fclose(fo);
        if (fe)
            fclose(fe);
        return 1;
    }
    fflush(stdout);
    fflush(stderr);
    int saved_out = dup(STDOUT_FILENO), saved_err = capture_err ? dup(STDERR_FILENO) : -1;
    int redirected_out = saved_out >= 0 && dup2(fileno(fo), STDOUT_FILENO) >= 0;
    int redirected_err = redirected_out &&
                         (!capture_err || (saved_err >= 0 && dup2(fileno(fe), STDERR_FILENO) >= 0));
    if (!redirected_err) {
        /* the streams cannot be captured: leave them as they were, run nothing */
        if (redirected_out)
            dup2(saved_out, STDOUT_FILENO);
        if (saved_out >= 0)
            close(saved_out);
        if (saved_err >= 0)
            close(saved_err);
        fclose(fo);
        if (fe)
            fclose(fe);
        return 1;
    }
    int code;
    if (c) {
        /* each call as in a fresh process, and the caller's mode kept */
        cli_progress_mode mode = cli_progress_get_mode();
        cli_progress_set_mode(CLI_PROGRESS_AUTO);
        unsigned long outer = cli_command_begin();
        code = cli_command_end(outer, c->run(argc, argv));
        cli_progress_set_mode(mode);
    } else {
        fprintf(stderr, "bubblecast: error: unknown command '%s'\n", argv[0]);
        code = 2;
    }
    if (fflush(stdout) != 0 && code == 0)
        code = 1;
    fflush(stderr);
    dup2(saved_out, STDOUT_FILENO);
    close(saved_out);
    if (capture_err) {
        dup2(saved_err, STDERR_FILENO);
        close(saved_err);
        *err = in_process_slurp(fe);
        fclose(fe);
    }
    if (out)
        *out = in_process_slurp(fo);
    fclose(fo);
    return code;
}


/* Run the command argv[0] with its options: its exit code, and in *out and *err (NULL: not
 * captured, err left to the test's stderr) what it printed; free them with free(). */
static int in_process(int argc, char **argv, char **out, char **err)
{
    if (out)
        *out = NULL;
    if (err)
        *err = NULL;
    if (argc < 1 || !argv || !argv[0])
        return 2;
    return in_process_run(bc_command_find(argv[0]), argc, argv, out, err);
}

#endif
