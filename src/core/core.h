/* Internal helpers shared by every module: error reporting, validation of floats crossing
 * the API, allocation through the user's hooks. Not installed. */
#ifndef BC_CORE_H
#define BC_CORE_H

#include "bubblecast/base.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#if defined(__GNUC__)
#define BC_PRINTF(a, b) __attribute__((format(printf, a, b)))
/* Run before main, when the library is loaded (status.c, io/json_alloc.c). */
#define BC_CONSTRUCTOR __attribute__((constructor))
#else
#define BC_PRINTF(a, b)
#define BC_CONSTRUCTOR
#endif

/* Record a message for bc_last_error() and return status. Every error of the library is
 * reported through this one function: a breakpoint here catches them all. */
int bc_error(int status, const char *fmt, ...) BC_PRINTF(2, 3);

/* Prefix the current message with context ("material.mu0: ..."), returning status. */
int bc_error_context(int status, const char *prefix);

/* Validation of a float crossing the API. name is the field as the user knows it, unit its
 * unit ("m", "Pa s", "" for dimensionless). Each returns BC_OK or records
 *   "radius = -0.002 m: must be > 0"
 * and returns BC_ERR_INVALID. NaN and Inf are always rejected. */
int bc_check_finite(const char *name, double v, const char *unit);
int bc_check_positive(const char *name, double v, const char *unit);
int bc_check_nonnegative(const char *name, double v, const char *unit);
/* lo < v < hi when the bounds are open, lo <= v <= hi when closed. */
int bc_check_range(const char *name, double v, const char *unit, double lo, bool lo_open, double hi,
                   bool hi_open);

/* A file the library writes: bc_file_open records "WHAT path 'PATH': cannot open: ..." on
 * failure and returns NULL; bc_file_close checks the stream, and on any error removes the
 * file and records "... cannot write: ...". */
FILE *bc_file_open(const char *what, const char *path, const char *mode);
int bc_file_close(FILE *f, const char *what, const char *path);

void *bc_malloc(size_t size);
void *bc_calloc(size_t count, size_t size);
void bc_free(void *ptr);
char *bc_strdup(const char *s);
/* Allocations refused on this thread so far: a builder that goes on past failed steps (cJSON
 * trees, whose allocations come here) compares it before and after, and gives
 * BC_ERR_NOMEM rather than a tree with parts missing. */
unsigned long bc_alloc_refused(void);

/* Wall-clock time [s] from an arbitrary origin (CLOCK_MONOTONIC): the solvers' statistics. */
double bc_wall_time(void);

#define BC_PI 3.14159265358979323846

/* The calling thread in the "C" locale until bc_c_locale_leave(the value returned): text
 * the library reads or writes is the same whatever locale the host has set (locale.c). */
void *bc_c_locale_enter(void);
void bc_c_locale_leave(void *previous);

#endif
