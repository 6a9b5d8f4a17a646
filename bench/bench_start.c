/* bench_start: the wall time of a whole `bubblecast` process, from fork and exec to exit,
 * against /bin/true as the floor (what fork, exec and wait cost on this machine at all).
 *
 *   bench_start [path/to/bubblecast] [runs]      (default: $BC_CLI, 200 runs)
 *
 * Cases, each run `runs` times with its standard output sent to /dev/null:
 *   true        /bin/true: the floor
 *   version     bubblecast --version: loading the tool and its libraries, then exit
 *   cast_json   bubblecast cast --format json: the reference cast, its section and the
 *               JSON document, as a script calling the tool per design would see it
 *   in_process  the same cast and section in this process (no exec): the computing share
 * Prints CSV:
 *   case,runs,median_us,p90_us,ratio_to_floor,ratio_to_target
 * with the target 6 ms from exec to exit for `bubblecast cast`. Timings are noisy on shared
 * machines: read the ratios, and docs/install.md for where the time goes. */
#include "bubblecast/cast.h"
#include "bubblecast/section.h"

#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define TARGET_US 6000.0

static double now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return 1e6 * ts.tv_sec + 1e-3 * ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The q-quantile (0..1) of n sorted samples, nearest rank. */
static double quantile(const double *sorted, int n, double q)
{
    int k = (int)(q * n + 0.5) - 1;
    if (k < 0)
        k = 0;
    if (k > n - 1)
        k = n - 1;
    return sorted[k];
}

/* One process: fork, exec argv with stdout on /dev/null, wait. The time in microseconds,
 * or a negative number if it could not run or did not exit 0. */
static double run_once(char *const argv[])
{
    double t0 = now_us();
    pid_t pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0) {
        int fd = open("/dev/null", O_WRONLY);
        if (fd >= 0) {
            dup2(fd, STDOUT_FILENO);
            close(fd);
        }
        execv(argv[0], argv);
        _exit(127);
    }
    int status = 0;
    if (waitpid(pid, &status, 0) != pid)
        return -1;
    double t1 = now_us();
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        return -1;
    return t1 - t0;
}

typedef struct stats {
    double median, p90;
} stats;

static int summarise(double *t, int runs, stats *s)
{
    qsort(t, (size_t)runs, sizeof *t, cmp_double);
    s->median = quantile(t, runs, 0.5);
    s->p90 = quantile(t, runs, 0.9);
    return 0;
}

static int measure(char *const argv[], int runs, double *t, stats *s)
{
    /* a few runs first, so that the page cache holds the tool and its libraries */
    for (int i = 0; i < 5; i++)
        if (run_once(argv) < 0) {
            fprintf(stderr, "bench_start: '%s' did not run or did not exit 0\n", argv[0]);
            return -1;
        }
    for (int i = 0; i < runs; i++) {
        t[i] = run_once(argv);
        if (t[i] < 0) {
            fprintf(stderr, "bench_start: '%s' failed on run %d\n", argv[0], i + 1);
            return -1;
        }
    }
    return summarise(t, runs, s);
}

static bc_cast_result g_cast;
static bc_section g_section;

/* What `bubblecast cast` computes, without the process around it. */
static int measure_in_process(int runs, double *t, stats *s)
{
    bc_cast_def def = bc_cast_def_default();
    for (int i = 0; i < runs; i++) {
        double t0 = now_us();
        if (bc_cast_run(&def, &g_cast) != BC_OK ||
            bc_section_from_cast(&g_cast, 400, &g_section) != BC_OK) {
            fprintf(stderr, "bench_start: the reference cast failed: %s\n", bc_last_error());
            return -1;
        }
        t[i] = now_us() - t0;
    }
    return summarise(t, runs, s);
}

static void row(const char *name, int runs, const stats *s, double floor_us)
{
    printf("%s,%d,%.1f,%.1f,%.2f,%.3f\n", name, runs, s->median, s->p90, s->median / floor_us,
           s->median / TARGET_US);
}

int main(int argc, char **argv)
{
    const char *cli = argc > 1 ? argv[1] : getenv("BC_CLI");
    int runs = argc > 2 ? atoi(argv[2]) : 200;
    if (!cli || !*cli) {
        fprintf(stderr, "usage: bench_start path/to/bubblecast [runs]  (or set BC_CLI)\n");
        return 2;
    }
    if (runs < 1 || runs > 1000000) {
        fprintf(stderr, "bench_start: runs = %s: must be an integer in [1, 1000000]\n", argv[2]);
        return 2;
    }
    double *t = malloc((size_t)runs * sizeof *t);
    if (!t) {
        fprintf(stderr, "bench_start: out of memory\n");
        return 1;
    }
    char *tool = (char *)cli;
    char *true_argv[] = {"/bin/true", NULL};
    char *version_argv[] = {tool, "--version", NULL};
    char *cast_argv[] = {tool, "cast", "--format", "json", NULL};
    stats floor_s, version_s, cast_s, inproc_s;
    int rc = 1;
    if (measure(true_argv, runs, t, &floor_s) || measure(version_argv, runs, t, &version_s) ||
        measure(cast_argv, runs, t, &cast_s) || measure_in_process(runs, t, &inproc_s))
        goto done;
    printf("case,runs,median_us,p90_us,ratio_to_floor,ratio_to_target\n");
    row("true", runs, &floor_s, floor_s.median);
    row("version", runs, &version_s, floor_s.median);
    row("cast_json", runs, &cast_s, floor_s.median);
    row("in_process", runs, &inproc_s, floor_s.median);
    rc = 0;
done:
    free(t);
    return rc;
}
