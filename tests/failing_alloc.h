/* The allocator of the out-of-memory tests (test_alloc_fail.c, test_alloc_fail_cli.c): once
 * installed with bc_set_allocator, it refuses the k-th allocation after arm(k, 0), or the
 * k-th and every later one after arm(k, 1) (memory exhausted), counting both atomically (the
 * Monte Carlo allocates on several threads). BC_ALLOC_TRACE=k (g_trace) prints the call
 * stack of the k-th refusal. */
#ifndef BC_TESTS_FAILING_ALLOC_H
#define BC_TESTS_FAILING_ALLOC_H

#include <execinfo.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>

static atomic_long g_calls;  /* allocations asked for since the last arm() */
static atomic_long g_failed; /* of them, refused */
static long g_fail_at;       /* the first refused, 0: none */
static int g_from_on;        /* 1: every one from g_fail_at on is refused */
static long g_trace;         /* BC_ALLOC_TRACE=k: the call stack of the k-th refusal */

static void *failing_alloc(size_t size, void *user)
{
    (void)user;
    long c = atomic_fetch_add(&g_calls, 1) + 1;
    if (g_fail_at > 0 && (c == g_fail_at || (g_from_on && c > g_fail_at))) {
        atomic_fetch_add(&g_failed, 1);
        if (g_trace == g_fail_at && c == g_fail_at) {
            void *frames[32];
            fprintf(stderr, "  allocation %ld of %zu bytes refused at:\n", c, size);
            backtrace_symbols_fd(frames, backtrace(frames, 32), 2);
        }
        return NULL;
    }
    return malloc(size);
}

static void failing_free(void *ptr, void *user)
{
    (void)user;
    free(ptr);
}

static void arm(long fail_at, int from_on)
{
    atomic_store(&g_calls, 0);
    atomic_store(&g_failed, 0);
    g_fail_at = fail_at;
    g_from_on = from_on;
}

#endif
