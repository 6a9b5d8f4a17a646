/* The tool's commands called in-process (libbubblecast_cli, for the Python binding): argv
 * as on the command line, the standard output and error captured into strings. The same
 * code as the bubblecast executable runs, so a caller gets what the tool prints, bit for
 * bit. The standard streams are redirected for the call: one call at a time per process. */
#include "cli_call.h"

#include "cli.h"
#include "commands.h"

#include <fcntl.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Everything written to a temporary file, as a string (NULL if it cannot be read). */
static char *slurp(FILE *f) { return fflush(f) == 0 ? cli_read_stream(f) : NULL; }

/* The standard streams are the process's: one call at a time. */
static pthread_mutex_t g_lock = PTHREAD_MUTEX_INITIALIZER;

static int call_locked(const bc_command *c, int argc, char **argv, char **out, char **err);

int bc_cli_call(int argc, char **argv, char **out, char **err)
{
    if (out)
        *out = NULL;
    if (err)
        *err = NULL;
    if (argc < 1 || !argv || !argv[0])
        return 2;
    const bc_command *c = bc_command_find(argv[0]);
    /* a command may call others (figures runs bend and rod): the thread holding the lock
     * goes on without taking it again */
    static _Thread_local int depth = 0;
    if (depth++ == 0)
        pthread_mutex_lock(&g_lock);
    int code = call_locked(c, argc, argv, out, err);
    if (--depth == 0)
        pthread_mutex_unlock(&g_lock);
    return code;
}

static int call_locked(const bc_command *c, int argc, char **argv, char **out, char **err)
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
        *err = slurp(fe);
        fclose(fe);
    }
    if (out)
        *out = slurp(fo);
    fclose(fo);
    return code;
}

void bc_cli_free(char *s) { free(s); }
