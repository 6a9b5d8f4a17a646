/* The tool's commands as a function (libbubblecast_cli): see cli_call.c. */
#ifndef BC_APP_CLI_CALL_H
#define BC_APP_CLI_CALL_H

/* Run the command argv[0] ("cast", "bend", "rod", "design", "run", ...) with its options,
 * as `bubblecast argv...` would: returns its exit code (0, 1 a computation failed, 2 bad
 * input), and in *out and *err (may be NULL) what it printed on the standard output and
 * error (err NULL: the standard error is not captured, it goes where it went); free them
 * with bc_cli_free. The process's standard output and error are redirected
 * for the call, so calls are serialised (a lock) and what another thread prints meanwhile
 * goes into the capture. Exit code 1, nothing run, if the streams cannot be redirected. */
int bc_cli_call(int argc, char **argv, char **out, char **err);
void bc_cli_free(char *s);

#endif
