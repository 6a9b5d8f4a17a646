/* Tables with units in their headers (table.h). */
#include "bubblecast/table.h"

#include "core/core.h"
#include "io/units_internal.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define MAX_FIELDS 64

static char *trim(char *s)
{
    while (isspace((unsigned char)*s))
        s++;
    char *end = s + strlen(s);
    while (end > s && isspace((unsigned char)end[-1]))
        *--end = '\0';
    return s;
}

/* Split a line at commas in place; the number of fields (at most MAX_FIELDS). */
static int split(char *line, char **fields)
{
    int n = 0;
    char *p = line;
    while (n < MAX_FIELDS) {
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

/* The fields naming column c: how many, the last one's index and unit. */
static int find_column(char **fields, int n, const bc_table_column *c, int *index, int *unit)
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

static void names(const bc_table_column *c, char *buf, size_t size)
{
    buf[0] = '\0';
    for (int k = 0; k < c->nunits; k++) {
        if (k)
            strncat(buf, k + 1 == c->nunits ? " or " : ", ", size - strlen(buf) - 1);
        strncat(buf, c->units[k].name, size - strlen(buf) - 1);
    }
}

static int parse_value(const char *label, long line, const char *column, const char *text,
                       double *out)
{
    char *end;
    errno = 0;
    double v = strtod(text, &end);
    if (end == text || *end != '\0' || errno == ERANGE || !isfinite(v))
        return bc_error(BC_ERR_INVALID, "%s:%ld: %s = '%s': not a finite number", label, line,
                        column, text);
    *out = v;
    return BC_OK;
}

static int check_value(const char *label, long line, const bc_table_column *c, int unit,
                       double v)
{
    const char *name = c->units[unit].name;
    if (c->check == BC_TABLE_NONNEGATIVE && v < 0)
        return bc_error(BC_ERR_INVALID, "%s:%ld: %s = %g: must be >= 0", label, line, name, v);
    if (c->check == BC_TABLE_POSITIVE && !(v > 0))
        return bc_error(BC_ERR_INVALID, "%s:%ld: %s = %g: must be > 0", label, line, name, v);
    /* the value in SI within its dimension's magnitude, so no overflow goes on as inf */
    if (c->dimension && io_check_magnitude(v * c->units[unit].factor, c->dimension) != BC_OK) {
        char why[512];
        const char *past = strstr(bc_last_error(), ": "); /* past the SI value */
        snprintf(why, sizeof why, "%s", past ? past + 2 : bc_last_error());
        return bc_error(BC_ERR_INVALID, "%s:%ld: %s = %g: %s", label, line, name, v, why);
    }
    return BC_OK;
}

static int push_row(bc_table *t, const double *row)
{
    if (t->rows == t->capacity) {
        int cap = t->capacity ? 2 * t->capacity : 64;
        double *v = bc_malloc((size_t)cap * (size_t)t->columns * sizeof *v);
        if (!v)
            return bc_error(BC_ERR_NOMEM, "out of memory reading the table");
        if (t->rows)
            memcpy(v, t->values, (size_t)t->rows * (size_t)t->columns * sizeof *v);
        bc_free(t->values);
        t->values = v;
        t->capacity = cap;
    }
    memcpy(t->values + (size_t)t->rows * (size_t)t->columns, row,
           (size_t)t->columns * sizeof *row);
    t->rows++;
    return BC_OK;
}

/* The header: each column found once (an optional one at most once). */
static int read_header(const char *label, long line, char **fields, int n, const char *header,
                       const bc_table_column *cols, int ncols, bc_table *t, int *index, int *unit)
{
    for (int c = 0; c < ncols; c++) {
        int found = find_column(fields, n, &cols[c], &index[c], &unit[c]);
        if (found == 1 || (found == 0 && cols[c].optional)) {
            t->present[c] = found == 1;
            if (found)
                snprintf(t->name[c], sizeof t->name[c], "%s", cols[c].units[unit[c]].name);
            continue;
        }
        char list[256];
        names(&cols[c], list, sizeof list);
        return bc_error(BC_ERR_INVALID, "%s:%ld: header '%s': must name %s %s column (%s); "
                                        "found %d",
                        label, line, header, cols[c].optional ? "at most one" : "one",
                        cols[c].what, list, found);
    }
    return BC_OK;
}

static int read_rows(FILE *f, const char *label, const bc_table_column *cols, int ncols,
                     bc_table *t)
{
    char *buf = NULL;
    size_t size = 0;
    long line = 0;
    bool have_header = false;
    int index[BC_TABLE_MAX_COLUMNS], unit[BC_TABLE_MAX_COLUMNS], need = 0, status = BC_OK;
    char *fields[MAX_FIELDS];
    double row[BC_TABLE_MAX_COLUMNS];
    ssize_t got;
    errno = 0;
    while (status == BC_OK && (got = getline(&buf, &size, f)) != -1) {
        line++;
        if (line > BC_TABLE_MAX_LINES) {
            status = bc_error(BC_ERR_INVALID, "%s: more than %d lines, a table has at most %d",
                              label, BC_TABLE_MAX_LINES, BC_TABLE_MAX_LINES);
            break;
        }
        if (got > BC_TABLE_MAX_LINE) {
            status = bc_error(BC_ERR_INVALID, "%s:%ld: %zd characters, a line has at most %d",
                              label, line, (ssize_t)got, BC_TABLE_MAX_LINE);
            break;
        }
        if (memchr(buf, '\0', (size_t)got)) {
            status = bc_error(BC_ERR_INVALID, "%s:%ld: a NUL byte: not a text table", label,
                              line);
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
            status = read_header(label, line, fields, n, header, cols, ncols, t, index, unit);
            for (int c = 0; c < ncols; c++)
                if (t->present[c] && index[c] + 1 > need)
                    need = index[c] + 1;
            have_header = true;
            continue;
        }
        if (n < need) {
            status = bc_error(BC_ERR_INVALID, "%s:%ld: %d fields, the header has at least %d",
                              label, line, n, need);
            break;
        }
        for (int c = 0; c < ncols && status == BC_OK; c++) {
            row[c] = NAN;
            if (!t->present[c])
                continue;
            double v = 0;
            if (!(status = parse_value(label, line, t->name[c], fields[index[c]], &v)) &&
                !(status = check_value(label, line, &cols[c], unit[c], v)))
                row[c] = v * cols[c].units[unit[c]].factor;
        }
        if (status == BC_OK)
            status = push_row(t, row);
    }
    if (status == BC_OK && ferror(f))
        status = errno == ENOMEM ? bc_error(BC_ERR_NOMEM, "%s: out of memory", label)
                                 : bc_error(BC_ERR_IO, "%s: cannot read: %s", label,
                                            strerror(errno ? errno : EIO));
    free(buf);
    if (status == BC_OK && !have_header) {
        char list[512] = "";
        for (int c = 0; c < ncols; c++)
            if (!cols[c].optional)
                snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s",
                         list[0] ? "," : "", cols[c].units[0].name);
        status = bc_error(BC_ERR_INVALID, "%s: no header line (expected e.g. %s)", label, list);
    }
    return status;
}

static int begin(const bc_table_column *cols, int ncols, bc_table *t)
{
    if (!t)
        return bc_error(BC_ERR_INVALID, "table: the result is NULL");
    memset(t, 0, sizeof *t);
    if (!cols || ncols < 1 || ncols > BC_TABLE_MAX_COLUMNS)
        return bc_error(BC_ERR_INVALID, "table: %d columns asked: must be 1 to %d", ncols,
                        BC_TABLE_MAX_COLUMNS);
    t->columns = ncols;
    return BC_OK;
}

int bc_table_read(const char *path, const char *label, const bc_table_column *cols, int ncols,
                  bc_table *t)
{
    int s = begin(cols, ncols, t);
    if (s)
        return s;
    if (!path)
        return bc_error(BC_ERR_INVALID, "table: the path is NULL");
    if (!label)
        label = path;
    /* a regular file of bounded size (a device, a FIFO or a directory would be read without
     * end, or block); O_NONBLOCK so that opening a FIFO does not wait */
    int fd = open(path, O_RDONLY | O_NONBLOCK);
    if (fd < 0)
        return bc_error(BC_ERR_INVALID, "cannot open %s: %s", label, strerror(errno));
    struct stat st;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        close(fd);
        return bc_error(BC_ERR_INVALID, "%s: not a regular file (a table is a CSV file)", label);
    }
    if (st.st_size > BC_TABLE_MAX_BYTES) {
        close(fd);
        return bc_error(BC_ERR_INVALID, "%s: %lld bytes, a table has at most %d", label,
                        (long long)st.st_size, BC_TABLE_MAX_BYTES);
    }
    int flags = fcntl(fd, F_GETFL);
    if (flags >= 0)
        fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
    FILE *f = fdopen(fd, "r");
    if (!f) {
        close(fd);
        return bc_error(BC_ERR_NOMEM, "%s: out of memory", label);
    }
    s = read_rows(f, label, cols, ncols, t);
    fclose(f);
    if (s)
        bc_table_free(t);
    return s;
}

int bc_table_parse(const char *text, size_t n, const char *label, const bc_table_column *cols,
                   int ncols, bc_table *t)
{
    int s = begin(cols, ncols, t);
    if (s)
        return s;
    if (!label)
        label = "table";
    if (!text || n == 0)
        return bc_error(BC_ERR_INVALID, "%s: empty: no header line", label);
    if (n > BC_TABLE_MAX_BYTES)
        return bc_error(BC_ERR_INVALID, "%s: %zu bytes, a table has at most %d", label, n,
                        BC_TABLE_MAX_BYTES);
    FILE *f = fmemopen((void *)text, n, "r");
    if (!f)
        return bc_error(BC_ERR_NOMEM, "%s: out of memory", label);
    s = read_rows(f, label, cols, ncols, t);
    fclose(f);
    if (s)
        bc_table_free(t);
    return s;
}

void bc_table_free(bc_table *t)
{
    if (!t)
        return;
    bc_free(t->values);
    t->values = NULL;
    t->rows = t->capacity = 0;
}
