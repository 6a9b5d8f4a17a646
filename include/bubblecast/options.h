/* An option's value as a person types it ("2.4mm", "0:30kPa:41"), read into SI: the one
 * place where the command line, the studio's query parameters, the binding's keyword
 * arguments and a sweep's "options" are read, so that a bad value gets one message
 * everywhere. Each names the option as given (the command line's spelling, "--length") and
 * the value as typed; BC_ERR_INVALID on bad input. */
#ifndef BUBBLECAST_OPTIONS_H
#define BUBBLECAST_OPTIONS_H

#include "bubblecast/base.h"

#include <stdbool.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* A quantity of the dimension ("length", "pressure", "" for a bare number; io.h's
 * bc_io_parse_quantity lists them) into *out [SI]. */
int bc_option_quantity(const char *option, const char *text, const char *dimension,
                       double *out);
/* The same, within lo < v (open) or lo <= v, and v <= hi, in unit (named in the message). */
int bc_option_bounded(const char *option, const char *text, const char *dimension,
                      const char *unit, double lo, bool open, double hi, double *out);
/* One value V (n = 1, v0 = v1 = V) or a range V0:V1:N (N in [1, 10000]); symbol names it
 * in the message ("P" for P or P0:P1:N). */
int bc_option_range(const char *option, const char *text, const char *dimension,
                    const char *symbol, double *v0, double *v1, int *n);
/* A range with 0 <= V0 <= V1 <= max [unit]. */
int bc_option_ordered_range(const char *option, const char *text, const char *dimension,
                            const char *symbol, const char *unit, double max, double *v0,
                            double *v1, int *n);
/* An option's key as the JSON of options names it, from its spelling on the command line
 * ("--bend-angle" or "bend-angle" -> "bend_angle"), and back ("bend_angle" -> "--bend-angle"). */
void bc_option_key(const char *option, char *key, size_t size);
void bc_option_spelled(const char *key, char *option, size_t size);
/* A whole number in [lo, hi]; what names it in the message ("the number of segments"). */
int bc_option_count(const char *option, const char *text, const char *what, long lo, long hi,
                    long *out);

#ifdef __cplusplus
}
#endif
#endif
