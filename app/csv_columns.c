/* Two-column tables with units in their headers (time_s,viscosity_Pa_s; psi_deg,h_um),
 * as rheometers and microscope measurements give them. */
#include "cli.h"

#include "bubblecast/base.h"
#include "io/units_internal.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define MAX_COLUMNS 64

static char *trim(char *s)
{
    while (isspace((unsigned char)*s))
        s++;
    char *end = s + strlen(s);
    while (end > s && isspace((unsigned char)end[-1]))
        *--end = '\0';
    return s;
}

/* Split a line at commas in place; returns the number of fields (at most MAX_COLUMNS). */
static int split(char *line, char **fields)
{
    int n = 0;
    char *p = line;
    while (n < MAX_COLUMNS) {
        char *comma = strchr(p, ',');
        if (comma)
            *comma = '\0';
        fields[n++] = trim(p);
        if (!comma)
            break;
        p = comma + 1;
    }
    return n;
}

static int find_column(char **fields, int n, const cli_column *c, int *index, int *unit)
{
    int found = 0;
    for (int i = 0; i < n; i++)
        for (int k = 0; k < c->nunits; k++)
            if (strcmp(fields[i], c->units[k].name) == 0) {
                *index = i;
                *unit = k;
                found++;
            }
    return found;
}

static void names(const cli_column *c, char *buf, size_t size)
{
    buf[0] = '\0';
    for (int k = 0; k < c->nunits; k++) {
        if (k)
            strncat(buf, k + 1 == c->nunits ? " or " : ", ", size - strlen(buf) - 1);
        strncat(buf, c->units[k].name, size - strlen(buf) - 1);
    }
}

static int parse_value(const char *path, long line, const char *column, const char *text,
                       double *out)
{
    char *end;
    errno = 0;
    double v = strtod(text, &end);
    if (end == text || *end != '\0' || errno == ERANGE || !isfinite(v))
        return cli_error(CLI_BAD_INPUT, "%s:%ld: %s = '%s': not a finite number", path, line,
                         column, text);
    *out = v;
    return CLI_OK;
}

static const cli_column_unit k_time_units[] = {
    {"time_s", 1.0}, {"time_min", 60.0}, {"time_h", 3600.0}};
static const cli_column_unit k_viscosity_units[] = {{"viscosity_Pa_s", 1.0},
                                                    {"viscosity_mPa_s", 1e-3}};
const cli_column cli_rheology_time = {"time", k_time_units, 3, CLI_NONNEGATIVE, "time"};
const cli_column cli_rheology_viscosity = {"viscosity", k_viscosity_units, 2, CLI_POSITIVE,
                                           "viscosity"};

static const cli_column_unit k_psi_units[] = {{"psi_rad", 1.0},
                                              {"psi_deg", 3.141592653589793 / 180}};
static const cli_column_unit k_h_units[] = {{"h_m", 1.0}, {"h_mm", 1e-3}, {"h_um", 1e-6}};
const cli_column cli_profile_psi = {"angle", k_psi_units, 2, CLI_NONNEGATIVE, "angle"};
const cli_column cli_profile_h = {"thickness", k_h_units, 3, CLI_POSITIVE, "length"};

static const cli_column_unit k_program_time_units[] = {{"time_s", 1.0}, {"time_min", 60.0}};
static const cli_column_unit k_pressure_units[] = {{"pressure_Pa", 1.0}, {"pressure_kPa", 1e3}};
const cli_column cli_program_time = {"time", k_program_time_units, 2, CLI_NONNEGATIVE, "time"};
const cli_column cli_program_pressure = {"pressure", k_pressure_units, 2, CLI_NONNEGATIVE,
                                         "pressure"};

static int check_value(const char *path, long line, const cli_column *c, int unit, double v)
{
    const char *name = c->units[unit].name;
    if (c->check == CLI_NONNEGATIVE && v < 0)
        return cli_error(CLI_BAD_INPUT, "%s:%ld: %s = %g: must be >= 0", path, line, name, v);
    if (c->check == CLI_POSITIVE && !(v > 0))
        return cli_error(CLI_BAD_INPUT, "%s:%ld: %s = %g: must be > 0", path, line, name, v);
    /* the value in SI within its dimension's magnitude, so no overflow goes on as inf */
    if (c->dimension && io_check_magnitude(v * c->units[unit].factor, c->dimension) != BC_OK) {
        const char *why = strstr(bc_last_error(), ": "); /* past the SI value */
        return cli_error(CLI_BAD_INPUT, "%s:%ld: %s = %g: %s", path, line, name, v,
                         why ? why + 2 : bc_last_error());
    }
    return CLI_OK;
}

static int push(cli_table *t, double x, double y)
{
    if (t->count == t->capacity) {
        int cap = t->capacity ? 2 * t->capacity : 64;
        double *nx = realloc(t->x, (size_t)cap * sizeof *nx);
        if (!nx)
            return cli_error(CLI_FAILED, "out of memory reading the table");
        t->x = nx;
        double *ny = realloc(t->y, (size_t)cap * sizeof *ny);
        if (!ny)
            return cli_error(CLI_FAILED, "out of memory reading the table");
        t->y = ny;
        t->capacity = cap;
    }
    t->x[t->count] = x;
    t->y[t->count] = y;
    t->count++;
    return CLI_OK;
}

static int read_rows(FILE *f, const char *path, const cli_column *cx, const cli_column *cy,
                     cli_table *t)
{
    char *buf = NULL;
    size_t size = 0;
    long line = 0;
    bool have_header = false;
    int ix = -1, iy = -1, ux = 0, uy = 0, status = CLI_OK;
    char *fields[MAX_COLUMNS];
    ssize_t got;
    errno = 0;
    while (status == CLI_OK && (got = getline(&buf, &size, f)) != -1) {
        line++;
        if (line > CLI_TABLE_MAX_LINES) {
            status = cli_error(CLI_BAD_INPUT, "%s: more than %d lines, a table has at most %d",
                               path, CLI_TABLE_MAX_LINES, CLI_TABLE_MAX_LINES);
            break;
        }
        if (got > CLI_TABLE_MAX_LINE) {
            status = cli_error(CLI_BAD_INPUT, "%s:%ld: %zd characters, a line has at most %d", path,
                               line, (ssize_t)got, CLI_TABLE_MAX_LINE);
            break;
        }
        if (memchr(buf, '\0', (size_t)got)) {
            status = cli_error(CLI_BAD_INPUT, "%s:%ld: a NUL byte: not a text table", path, line);
            break;
        }
        char *s = trim(buf);
        if (line == 1 && (unsigned char)s[0] == 0xEF && (unsigned char)s[1] == 0xBB &&
            (unsigned char)s[2] == 0xBF)
            s += 3; /* the byte-order mark spreadsheets write */
        if (*s == '\0' || *s == '#')
            continue;
        char header[256];
        snprintf(header, sizeof header, "%s", s);
        int n = split(s, fields);
        if (!have_header) {
            int nx = find_column(fields, n, cx, &ix, &ux);
            int ny = find_column(fields, n, cy, &iy, &uy);
            if (nx != 1 || ny != 1) {
                char a[160], b[160];
                names(cx, a, sizeof a);
                names(cy, b, sizeof b);
                status = cli_error(CLI_BAD_INPUT,
                                   "%s:%ld: header '%s': must name one %s column (%s) and one "
                                   "%s column (%s); found %d and %d",
                                   path, line, header, cx->what, a, cy->what, b, nx, ny);
            }
            snprintf(t->x_column, sizeof t->x_column, "%s", cx->units[ux].name);
            snprintf(t->y_column, sizeof t->y_column, "%s", cy->units[uy].name);
            have_header = true;
            continue;
        }
        int need = (ix > iy ? ix : iy) + 1;
        if (n < need) {
            status = cli_error(CLI_BAD_INPUT, "%s:%ld: %d fields, the header has at least %d", path,
                               line, n, need);
            break;
        }
        double x = 0, y = 0;
        if ((status = parse_value(path, line, t->x_column, fields[ix], &x)) ||
            (status = parse_value(path, line, t->y_column, fields[iy], &y)) ||
            (status = check_value(path, line, cx, ux, x)) ||
            (status = check_value(path, line, cy, uy, y)))
            break;
        status = push(t, x * cx->units[ux].factor, y * cy->units[uy].factor);
    }
    if (status == CLI_OK && ferror(f))
        status = errno == ENOMEM ? cli_error(CLI_FAILED, "%s: out of memory", path)
                                 : cli_error(CLI_BAD_INPUT, "%s: cannot read: %s", path,
                                             strerror(errno ? errno : EIO));
    free(buf);
    if (status == CLI_OK && !have_header)
        status = cli_error(CLI_BAD_INPUT, "%s: no header line (expected e.g. %s,%s)", path,
                           cx->units[0].name, cy->units[0].name);
    return status;
}

int cli_read_table(const char *option, const char *file, const cli_column *x, const cli_column *y,
                   cli_table *t)
{
    memset(t, 0, sizeof *t);
    /* messages name the option with the file: "--profile p.csv:3: ..." */
    char path[4200];
    snprintf(path, sizeof path, "%s%s%s", option ? option : "", option ? " " : "", file);
    /* as for design files: a regular file of bounded size (a device, a FIFO or a directory
     * would be read without end, or block); O_NONBLOCK so that opening a FIFO does not wait */
    int fd = open(file, O_RDONLY | O_NONBLOCK);
    if (fd < 0)
        return cli_error(CLI_BAD_INPUT, "cannot open %s: %s", path, strerror(errno));
    struct stat st;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        close(fd);
        return cli_error(CLI_BAD_INPUT, "%s: not a regular file (a table is a CSV file)", path);
    }
    if (st.st_size > CLI_TABLE_MAX_BYTES) {
        close(fd);
        return cli_error(CLI_BAD_INPUT, "%s: %lld bytes, a table has at most %d", path,
                         (long long)st.st_size, CLI_TABLE_MAX_BYTES);
    }
    int flags = fcntl(fd, F_GETFL);
    if (flags >= 0)
        fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
    FILE *f = fdopen(fd, "r");
    if (!f) {
        close(fd);
        return cli_error(CLI_FAILED, "%s: out of memory", path);
    }
    int status = read_rows(f, path, x, y, t);
    fclose(f);
    if (status)
        cli_table_free(t);
    return status;
}

void cli_table_free(cli_table *t)
{
    free(t->x);
    free(t->y);
    t->x = t->y = NULL;
    t->count = t->capacity = 0;
}
