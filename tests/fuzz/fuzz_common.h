/* Shared by the libFuzzer harnesses: the input as a C string, and the properties a harness
 * checks beyond "no crash" (an output that breaks the product's rules aborts, so that the
 * fuzzer keeps the input as a crash). */
#ifndef BC_FUZZ_COMMON_H
#define BC_FUZZ_COMMON_H

#include "bubblecast/base.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The fuzz input as a NUL-terminated string (an inner NUL ends it, as in a C caller); free
 * it. NULL when out of memory. */
static inline char *fuzz_string(const uint8_t *data, size_t size)
{
    char *s = malloc(size + 1);
    if (s) {
        memcpy(s, data, size);
        s[size] = '\0';
    }
    return s;
}

/* A broken property: say which, and abort (libFuzzer saves the input as a crash). */
#define FUZZ_CHECK(cond, ...)                                                                      \
    do {                                                                                           \
        if (!(cond)) {                                                                             \
            fprintf(stderr, "fuzz: %s:%d: property broken: %s: ", __FILE__, __LINE__, #cond);      \
            fprintf(stderr, __VA_ARGS__);                                                          \
            fputc('\n', stderr);                                                                   \
            abort();                                                                               \
        }                                                                                          \
    } while (0)

/* A failing call must say why (bc_last_error names the field, its value and range). */
#define FUZZ_CHECK_MESSAGE(status)                                                                 \
    FUZZ_CHECK(bc_last_error() && bc_last_error()[0], "status %d without a message", (status))

#endif
