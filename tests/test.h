/* A small test harness (after Box2D's test_macros.h): tolerance-aware checks, a check of
 * a fitted order of convergence, validation data written as CSV for docs/, and a final
 * "N passed, N failed" line. Each tests/test_*.c is one executable and one CTest case.
 *
 *   static void test_something(void) { CHECK_REL(f(2.385), 1.2345, 1e-12); }
 *   int main(void) { RUN(test_something); return test_summary(); }
 */
#ifndef BC_TEST_H
#define BC_TEST_H

#define BC_PI_TEST 3.14159265358979323846

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int t_checks_failed_in_test;
static int t_tests_passed, t_tests_failed;

#define T_FAIL(...)                                                                                \
    do {                                                                                           \
        fprintf(stderr, "  FAIL %s:%d: ", __FILE__, __LINE__);                                     \
        fprintf(stderr, __VA_ARGS__);                                                              \
        fprintf(stderr, "\n");                                                                     \
        t_checks_failed_in_test++;                                                                 \
    } while (0)

#define CHECK(cond)                                                                                \
    do {                                                                                           \
        if (!(cond))                                                                               \
            T_FAIL("%s", #cond);                                                                   \
    } while (0)

/* Status checks: the message recorded by the library is printed on failure. */
#define CHECK_OK(expr)                                                                             \
    do {                                                                                           \
        int t_s_ = (expr);                                                                         \
        if (t_s_ != 0)                                                                             \
            T_FAIL("%s returned %d: %s", #expr, t_s_, bc_last_error());                            \
    } while (0)

#define CHECK_STATUS(expr, expected)                                                               \
    do {                                                                                           \
        int t_s_ = (expr);                                                                         \
        if (t_s_ != (expected))                                                                    \
            T_FAIL("%s returned %d, expected %d (%s)", #expr, t_s_, (int)(expected),               \
                   bc_last_error());                                                               \
    } while (0)

/* |a - b| <= tol |b| */
#define CHECK_REL(a, b, tol)                                                                       \
    do {                                                                                           \
        double t_a_ = (a), t_b_ = (b), t_t_ = (tol);                                               \
        if (!(fabs(t_a_ - t_b_) <= t_t_ * fabs(t_b_)))                                             \
            T_FAIL("%s = %.15g, expected %.15g (rel err %.3g > %.3g)", #a, t_a_, t_b_,             \
                   fabs(t_a_ - t_b_) / fabs(t_b_), t_t_);                                          \
    } while (0)

/* |a - b| <= tol */
#define CHECK_ABS(a, b, tol)                                                                       \
    do {                                                                                           \
        double t_a_ = (a), t_b_ = (b), t_t_ = (tol);                                               \
        if (!(fabs(t_a_ - t_b_) <= t_t_))                                                          \
            T_FAIL("%s = %.15g, expected %.15g (abs err %.3g > %.3g)", #a, t_a_, t_b_,             \
                   fabs(t_a_ - t_b_), t_t_);                                                       \
    } while (0)

/* Message recorded by the library contains the given text. */
#define CHECK_MESSAGE(text)                                                                        \
    do {                                                                                           \
        if (!strstr(bc_last_error(), (text)))                                                      \
            T_FAIL("message '%s' does not contain '%s'", bc_last_error(), (text));                 \
    } while (0)

/* Least-squares slope of log(err) against log(h): the observed order of convergence. */
static inline double test_fit_order(const double *h, const double *err, int n)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int i = 0; i < n; i++) {
        double x = log(h[i]), y = log(err[i]);
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

/* The observed order, fitted over n refinements, lies within tol of the expected one. */
#define CHECK_ORDER(h, err, n, expected, tol)                                                      \
    do {                                                                                           \
        double t_p_ = test_fit_order((h), (err), (n));                                             \
        fprintf(stderr, "  order of %s: %.3f (expected %.3f)\n", #err, t_p_, (double)(expected));  \
        if (!(fabs(t_p_ - (expected)) <= (tol)))                                                   \
            T_FAIL("observed order %.3f, expected %.3f +- %.3f", t_p_, (double)(expected),         \
                   (double)(tol));                                                                 \
    } while (0)

#define RUN(fn)                                                                                    \
    do {                                                                                           \
        t_checks_failed_in_test = 0;                                                               \
        fn();                                                                                      \
        if (t_checks_failed_in_test) {                                                             \
            t_tests_failed++;                                                                      \
            fprintf(stderr, "FAIL %s\n", #fn);                                                     \
        } else {                                                                                   \
            t_tests_passed++;                                                                      \
            fprintf(stderr, "ok   %s\n", #fn);                                                     \
        }                                                                                          \
    } while (0)

static inline int test_summary(void)
{
    printf("%d passed, %d failed\n", t_tests_passed, t_tests_failed);
    return t_tests_failed ? 1 : 0;
}

/* Open a validation CSV in $BC_VALIDATION_DIR (or ./validation); NULL if impossible, in
 * which case the test still runs its checks. */
static inline FILE *test_validation_csv(const char *name, const char *header)
{
    const char *dir = getenv("BC_VALIDATION_DIR");
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir ? dir : ".", name);
    FILE *f = fopen(path, "w");
    if (f && header)
        fprintf(f, "%s\n", header);
    return f;
}

#endif
