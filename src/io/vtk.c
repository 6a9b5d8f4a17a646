/* Polylines as VTK legacy files (ASCII, DATASET POLYDATA), the format ParaView, VisIt and
 * the VTK readers all take without a plugin (VTK User's Guide, "VTK File Formats", legacy
 * format version 3.0), and as XML PolyData (.vtp) with a .pvd collection for a series in
 * time (the same guide, "XML File Formats"):
 *
 *   # vtk DataFile Version 3.0
 *   <title>
 *   ASCII
 *   DATASET POLYDATA
 *   POINTS <n> double          n points, x y z each
 *   LINES <lines> <lines + n>  per line: its point count, then its point indices
 *   POINT_DATA <n>             optional scalars, one per point ...
 *   CELL_DATA <lines>          ... and one per line
 *
 * Numbers are written with 17 significant digits, so a file read back gives the same
 * doubles. The file is written whole or removed: no half-written file is left behind. */
#include "bubblecast/io.h"

#include "core/core.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* A VTK array name: one token, no whitespace (the legacy reader splits on blanks). */
static int check_name(const char *field, const char *name)
{
    if (!name[0])
        return bc_error(BC_ERR_INVALID, "vtk %s: empty name", field);
    for (const char *c = name; *c; c++)
        if (isspace((unsigned char)*c) || !isprint((unsigned char)*c))
            return bc_error(BC_ERR_INVALID, "vtk %s '%s': must be one word of printable characters",
                            field, name);
    return BC_OK;
}

static int check_values(const char *field, const double *v, long n)
{
    for (long i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return bc_error(BC_ERR_INVALID, "vtk %s[%ld] = %g: must be finite", field, i, v[i]);
    return BC_OK;
}

static int validate(const char *path, const bc_vtk_polylines *p, long *points)
{
    if (!path || !path[0])
        return bc_error(BC_ERR_INVALID, "vtk path: empty");
    if (!p || !p->counts || !p->xyz)
        return bc_error(BC_ERR_INVALID, "vtk polylines: counts and xyz are required");
    if (p->lines < 1)
        return bc_error(BC_ERR_INVALID, "vtk lines = %d: must be >= 1", p->lines);
    long n = 0;
    for (int k = 0; k < p->lines; k++) {
        if (p->counts[k] < 1)
            return bc_error(BC_ERR_INVALID, "vtk counts[%d] = %d: must be >= 1", k, p->counts[k]);
        n += p->counts[k];
        if (n > 1000000000L)
            return bc_error(BC_ERR_INVALID, "vtk polylines: more than 1e9 points");
    }
    if (p->title && (strchr(p->title, '\n') || strchr(p->title, '\r') || strlen(p->title) > 255))
        return bc_error(BC_ERR_INVALID, "vtk title: must be one line of at most 255 characters");
    int s = check_values("xyz", p->xyz, 3 * n);
    if (!s && p->point_scalar_name) {
        if (!p->point_scalars)
            return bc_error(BC_ERR_INVALID, "vtk point scalars '%s': values missing",
                            p->point_scalar_name);
        s = check_name("point scalar name", p->point_scalar_name);
        if (!s)
            s = check_values(p->point_scalar_name, p->point_scalars, n);
    }
    if (!s && p->line_scalar_name) {
        if (!p->line_scalars)
            return bc_error(BC_ERR_INVALID, "vtk line scalars '%s': values missing",
                            p->line_scalar_name);
        s = check_name("line scalar name", p->line_scalar_name);
        if (!s)
            s = check_values(p->line_scalar_name, p->line_scalars, p->lines);
    }
    *points = n;
    return s;
}

static void write_body(FILE *f, const bc_vtk_polylines *p, long n)
{
    fprintf(f, "# vtk DataFile Version 3.0\n%s\nASCII\nDATASET POLYDATA\n",
            p->title && p->title[0] ? p->title : "bubblecast polylines");
    fprintf(f, "POINTS %ld double\n", n);
    for (long i = 0; i < n; i++)
        fprintf(f, "%.17g %.17g %.17g\n", p->xyz[3 * i], p->xyz[3 * i + 1], p->xyz[3 * i + 2]);
    fprintf(f, "LINES %d %ld\n", p->lines, (long)p->lines + n);
    long first = 0;
    for (int k = 0; k < p->lines; k++) {
        fprintf(f, "%d", p->counts[k]);
        for (int j = 0; j < p->counts[k]; j++)
            fprintf(f, " %ld", first + j);
        fprintf(f, "\n");
        first += p->counts[k];
    }
    if (p->point_scalar_name) {
        fprintf(f, "POINT_DATA %ld\nSCALARS %s double 1\nLOOKUP_TABLE default\n", n,
                p->point_scalar_name);
        for (long i = 0; i < n; i++)
            fprintf(f, "%.17g\n", p->point_scalars[i]);
    }
    if (p->line_scalar_name) {
        fprintf(f, "CELL_DATA %d\nSCALARS %s double 1\nLOOKUP_TABLE default\n", p->lines,
                p->line_scalar_name);
        for (int k = 0; k < p->lines; k++)
            fprintf(f, "%.17g\n", p->line_scalars[k]);
    }
}

/* XML PolyData: Points, Lines (connectivity, offsets), PointData, CellData, ASCII. */
static void write_vtp_body(FILE *f, const bc_vtk_polylines *p, long n)
{
    fprintf(f, "<?xml version=\"1.0\"?>\n<!-- %s -->\n",
            p->title && p->title[0] ? p->title : "bubblecast polylines");
    fprintf(f,
            "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
            "  <PolyData>\n    <Piece NumberOfPoints=\"%ld\" NumberOfLines=\"%d\">\n",
            n, p->lines);
    if (p->point_scalar_name) {
        fprintf(f,
                "      <PointData Scalars=\"%s\">\n        <DataArray type=\"Float64\" "
                "Name=\"%s\" format=\"ascii\">\n",
                p->point_scalar_name, p->point_scalar_name);
        for (long i = 0; i < n; i++)
            fprintf(f, "%.17g\n", p->point_scalars[i]);
        fprintf(f, "        </DataArray>\n      </PointData>\n");
    }
    if (p->line_scalar_name) {
        fprintf(f,
                "      <CellData Scalars=\"%s\">\n        <DataArray type=\"Float64\" "
                "Name=\"%s\" format=\"ascii\">\n",
                p->line_scalar_name, p->line_scalar_name);
        for (int k = 0; k < p->lines; k++)
            fprintf(f, "%.17g\n", p->line_scalars[k]);
        fprintf(f, "        </DataArray>\n      </CellData>\n");
    }
    fprintf(f, "      <Points>\n        <DataArray type=\"Float64\" NumberOfComponents=\"3\" "
               "format=\"ascii\">\n");
    for (long i = 0; i < n; i++)
        fprintf(f, "%.17g %.17g %.17g\n", p->xyz[3 * i], p->xyz[3 * i + 1], p->xyz[3 * i + 2]);
    fprintf(f, "        </DataArray>\n      </Points>\n      <Lines>\n"
               "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
    for (long i = 0; i < n; i++)
        fprintf(f, "%ld\n", i);
    fprintf(f, "        </DataArray>\n"
               "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
    long off = 0;
    for (int k = 0; k < p->lines; k++) {
        off += p->counts[k];
        fprintf(f, "%ld\n", off);
    }
    fprintf(f, "        </DataArray>\n      </Lines>\n    </Piece>\n  </PolyData>\n</VTKFile>\n");
}

/* Open, write with body, close; removed if anything failed. */
static int write_file(const char *path, const char *what,
                      void (*body)(FILE *, const bc_vtk_polylines *, long),
                      const bc_vtk_polylines *p, long n)
{
    FILE *f = bc_file_open(what, path, "w");
    if (!f)
        return BC_ERR_IO;
    body(f, p, n);
    return bc_file_close(f, what, path);
}

static int bc_io_write_vtp_polylines_c_locale(const char *path, const bc_vtk_polylines *p)
{
    long n = 0;
    int s = validate(path, p, &n);
    if (s)
        return s;
    if (p->title && (strstr(p->title, "--") || strchr(p->title, '<') || strchr(p->title, '>')))
        return bc_error(BC_ERR_INVALID, "vtp title: no '--', '<' or '>' (it goes in an XML "
                                        "comment)");
    return write_file(path, "vtp", write_vtp_body, p, n);
}

int bc_io_write_vtp_polylines(const char *path, const bc_vtk_polylines *p)
{
    void *locale = bc_c_locale_enter();
    int result_ = bc_io_write_vtp_polylines_c_locale(path, p);
    bc_c_locale_leave(locale);
    return result_;
}

static int bc_io_write_pvd_c_locale(const char *path, int n, const char *const *files, const double *times)
{
    if (!path || !path[0])
        return bc_error(BC_ERR_INVALID, "pvd path: empty");
    if (n < 1 || !files || !times)
        return bc_error(BC_ERR_INVALID, "pvd: %d files: must be >= 1 with their times", n);
    for (int k = 0; k < n; k++) {
        if (!files[k] || !files[k][0] || strpbrk(files[k], "\"<>&"))
            return bc_error(BC_ERR_INVALID, "pvd file %d: empty or with a character XML escapes",
                            k);
        if (!isfinite(times[k]))
            return bc_error(BC_ERR_INVALID, "pvd time %d = %g: must be finite", k, times[k]);
    }
    FILE *f = bc_file_open("pvd", path, "w");
    if (!f)
        return BC_ERR_IO;
    fprintf(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n"
               "  <Collection>\n");
    for (int k = 0; k < n; k++)
        fprintf(f, "    <DataSet timestep=\"%.17g\" part=\"0\" file=\"%s\"/>\n", times[k],
                files[k]);
    fprintf(f, "  </Collection>\n</VTKFile>\n");
    return bc_file_close(f, "pvd", path);
}

int bc_io_write_pvd(const char *path, int n, const char *const *files, const double *times)
{
    void *locale = bc_c_locale_enter();
    int result_ = bc_io_write_pvd_c_locale(path, n, files, times);
    bc_c_locale_leave(locale);
    return result_;
}

static int bc_io_write_vtk_polylines_c_locale(const char *path, const bc_vtk_polylines *p)
{
    long n = 0;
    int s = validate(path, p, &n);
    if (s)
        return s;
    return write_file(path, "vtk", write_body, p, n);
}

int bc_io_write_vtk_polylines(const char *path, const bc_vtk_polylines *p)
{
    void *locale = bc_c_locale_enter();
    int result_ = bc_io_write_vtk_polylines_c_locale(path, p);
    bc_c_locale_leave(locale);
    return result_;
}
