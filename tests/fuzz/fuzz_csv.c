/* libFuzzer harness: the command line's two-column tables (cli_read_table,
 * app/csv_columns.c), which take what rheometers, spreadsheets and microscopes write. The
 * input is written to an in-memory file (memfd) and read through its /proc path, as the
 * tool reads a file, with the columns of each command that reads a table:
 *   fit-rheology   time_s|time_min|time_h, viscosity_Pa_s|viscosity_mPa_s
 *   bend --profile psi_rad|psi_deg, h_m|h_mm|h_um
 *   rod --program  time_s|time_min, pressure_Pa|pressure_kPa
 * (the column lists are the commands' own, app/cmd_fit_rheology.c, app/bend_options.c and
 * app/cmd_rod.c, repeated here because the commands keep them static). A table that reads
 * then goes where the command sends it: the rheology fit (bc_rheology_fit, up to 256 rows),
 * and the measured profile's section (bc_profile_from_samples, the void's outline and
 * bc_section_from_outline, as bend --profile builds it, radius 2.4 mm). Properties: no
 * crash, no undefined behaviour, no leak; every value read is finite in SI and passes its
 * column's check; a fit or a section that succeeds has finite values. The commands then run
 * on the same file in-process (tests/in_process.h: fit-rheology --format json, and bend --profile
 * with the scaling law at 20 kPa), with their own column lists: they exit 0, 1 or 2 and
 * print no NaN or infinity. */
#define _GNU_SOURCE
#include "fuzz_common.h"

#include "cli.h"
#include "in_process.h"

#include "bubblecast/material.h"
#include "bubblecast/section.h"

#include <ctype.h>
#include <math.h>
#include <strings.h>
#include <sys/mman.h>
#include <unistd.h>


#define FIT_MAX_ROWS     256
#define RADIUS           2.4e-3
#define OUTLINE_CAPACITY (2 * BC_SECTION_PROFILE_MAX)

static int g_fd = -1;
static char g_path[64];
static bc_profile g_profile;
static double g_x[OUTLINE_CAPACITY], g_y[OUTLINE_CAPACITY];

static void check_value(const cli_column *c, double v, const char *which, int row)
{
    FUZZ_CHECK(isfinite(v), "%s column %s, row %d: %g is not finite in SI", c->what, which, row, v);
    if (c->check == CLI_NONNEGATIVE)
        FUZZ_CHECK(v >= 0, "%s row %d: %g < 0 passed the check", c->what, row, v);
    if (c->check == CLI_POSITIVE)
        FUZZ_CHECK(v > 0, "%s row %d: %g <= 0 passed the check", c->what, row, v);
}

/* Read the file with columns x and y; 1 with the table in *t when it reads. */
static int read_table(const cli_column *x, const cli_column *y, cli_table *t)
{
    int s = cli_read_table("--table", g_path, x, y, t);
    if (s != CLI_OK) {
        FUZZ_CHECK(s == CLI_BAD_INPUT || s == CLI_FAILED, "cli_read_table returned %d", s);
        FUZZ_CHECK(t->x == NULL && t->y == NULL && t->count == 0, "a failed read left rows");
        return 0;
    }
    FUZZ_CHECK(t->count >= 0 && t->count <= t->capacity, "count %d, capacity %d", t->count,
               t->capacity);
    for (int i = 0; i < t->count; i++) {
        check_value(x, t->x[i], t->x_column, i);
        check_value(y, t->y[i], t->y_column, i);
    }
    return 1;
}

static void fit(const cli_table *t)
{
    if (t->count > FIT_MAX_ROWS)
        return;
    bc_rheology_fit_def def = bc_rheology_fit_def_default();
    bc_rheology_fit_result r;
    bc_clear_error();
    int s = bc_rheology_fit(t->x, t->y, t->count, &def, &r);
    if (s != BC_OK) {
        FUZZ_CHECK_MESSAGE(s);
        return;
    }
    const double v[7] = {r.mu0, r.tau_c, r.n, r.mu0_se, r.tau_c_se, r.n_se, r.rms_log_residual};
    for (int k = 0; k < 7; k++)
        FUZZ_CHECK(isfinite(v[k]), "fit of %d rows: value %d is %g (mu0, tau_c, n, se..., rms)",
                   t->count, k, v[k]);
    FUZZ_CHECK(r.mu0 > 0 && r.tau_c > 0, "fit: mu0 = %g, tau_c = %g", r.mu0, r.tau_c);
}

static void section(const cli_table *t)
{
    if (t->count > BC_SECTION_PROFILE_MAX)
        return; /* bend refuses it before the library */
    bc_clear_error();
    int s = bc_profile_from_samples(RADIUS, t->x, t->y, t->count, &g_profile);
    if (s != BC_OK) {
        FUZZ_CHECK_MESSAGE(s);
        return;
    }
    int n = 0;
    s = bc_section_outline_from_profile(RADIUS, g_profile.psi, g_profile.h, g_profile.n, g_x, g_y,
                                        OUTLINE_CAPACITY, &n);
    if (s != BC_OK) {
        FUZZ_CHECK_MESSAGE(s);
        return;
    }
    bc_section sec;
    s = bc_section_from_outline(RADIUS, g_x, g_y, n, &sec);
    if (s != BC_OK) {
        FUZZ_CHECK_MESSAGE(s);
        return;
    }
    const double v[6] = {sec.solid_area,    sec.void_area,          sec.offset,
                         sec.second_moment, sec.membrane_thickness, sec.max_thickness};
    for (int k = 0; k < 6; k++)
        FUZZ_CHECK(isfinite(v[k]), "section of %d samples: value %d is %g", t->count, k, v[k]);
    FUZZ_CHECK(sec.solid_area > 0, "section: solid area %g", sec.solid_area);
}

/* A number the tool printed as "nan" or "inf" (a word of its own, not "inflation"). */
static const char *nonfinite(const char *text)
{
    for (const char *p = text; *p; p++) {
        if (p > text && isalpha((unsigned char)p[-1]))
            continue;
        if ((strncasecmp(p, "nan", 3) == 0 || strncasecmp(p, "inf", 3) == 0) &&
            !isalpha((unsigned char)p[3]))
            return p;
        if (strncasecmp(p, "infinity", 8) == 0)
            return p;
    }
    return NULL;
}

/* The command itself on the table (tests/in_process.h, as `bubblecast argv...`; its messages go to
 * the standard error): exit 0, 1 or 2, and never a NaN or infinity in what it prints. */
static void command(int argc, const char **args)
{
    char *argv[16];
    for (int i = 0; i < argc; i++)
        argv[i] = (char *)args[i];
    char *out = NULL;
    int code = in_process(argc, argv, &out, NULL);
    FUZZ_CHECK(code >= 0 && code <= 2, "bubblecast %s exits %d", args[0], code);
    const char *bad = out ? nonfinite(out) : NULL;
    FUZZ_CHECK(bad == NULL, "bubblecast %s prints a non-finite number at '%.20s' (exit %d):\n%s",
               args[0], bad, code, out);
    free(out);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 256 * 1024)
        return 0;
    if (g_fd < 0) {
        g_fd = memfd_create("fuzz_table.csv", MFD_CLOEXEC);
        FUZZ_CHECK(g_fd >= 0, "memfd_create failed");
        snprintf(g_path, sizeof g_path, "/proc/self/fd/%d", g_fd);
    }
    FUZZ_CHECK(ftruncate(g_fd, 0) == 0, "ftruncate failed");
    FUZZ_CHECK(pwrite(g_fd, data, size, 0) == (ssize_t)size, "pwrite failed");

    cli_table t;
    if (read_table(&cli_rheology_time, &cli_rheology_viscosity, &t)) {
        fit(&t);
        int rows = t.count;
        cli_table_free(&t);
        if (rows <= FIT_MAX_ROWS) {
            const char *args[] = {"fit-rheology", g_path, "--format", "json"};
            command(4, args);
        }
    }
    if (read_table(&cli_profile_psi, &cli_profile_h, &t)) {
        section(&t);
        cli_table_free(&t);
        const char *args[] = {"bend",       "--profile", g_path,     "--model", "scaling",
                              "--pressure", "20kPa",     "--format", "json"};
        command(9, args);
    }
    if (read_table(&cli_program_time, &cli_program_pressure, &t))
        cli_table_free(&t);
    return 0;
}
