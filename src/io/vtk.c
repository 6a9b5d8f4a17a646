/* Polylines (rod centerlines) as VTK unstructured grids, in two encodings that ParaView,
 * VisIt, meshio and the VTK readers all take without a plugin (VTK User's Guide, "VTK File
 * Formats": the legacy format version 3.0, and the XML UnstructuredGrid, .vtu), with a .pvd
 * collection for a series in time (the same guide, "XML File Formats"):
 *
 *   # vtk DataFile Version 3.0
 *   <title>; lengths in mm
 *   ASCII
 *   DATASET UNSTRUCTURED_GRID
 *   POINTS <n> double          n points, x y z each [mm]
 *   CELLS <c> <3 c>            c = n - lines segments: "2 i i+1" along each line
 *   CELL_TYPES <c>             3 (VTK_LINE) for every segment
 *   POINT_DATA <n>             the per-point arrays, the first one the active scalars ...
 *   CELL_DATA <c>              ... and the per-line arrays, on each of the line's segments
 *
 * Why segments (VTK_LINE, type 3) and not one VTK_POLY_LINE (type 4) per line: meshio
 * (versions 5 to 7) has no poly-line cell and refuses a file holding one; ParaView's Tube
 * filter takes the segments as they are.
 *
 * One length unit in every 3D file the tool writes: the millimetre, the unit slicers and
 * CAD programs assume for STL (mesh.c writes the surfaces in it). The points are given in
 * m and written times 1000; the arrays are written as given (the caller names their units).
 * The title line (legacy) and the XML comment say so.
 *
 * Numbers are written with 17 significant digits, so a file read back gives the same
 * doubles. The file is written whole or removed: no half-written file is left behind. */
#include "bubblecast/io.h"

#include "core/core.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* The coordinates' factor from m to the files' millimetres. */
#define MM_PER_M 1e3

/* A VTK array name: one token, no whitespace (the legacy reader splits on blanks), nothing
 * XML escapes (it goes in an attribute). */
static int check_name(const char *field, const char *name)
{
    if (!name || !name[0])
        return bc_error(BC_ERR_INVALID, "vtk %s: empty name", field);
    for (const char *c = name; *c; c++)
        if (isspace((unsigned char)*c) || !isprint((unsigned char)*c) || strchr("\"<>&", *c))
            return bc_error(BC_ERR_INVALID,
                            "vtk %s '%s': must be one word of printable characters without "
                            "\", <, > or &",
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

static int check_arrays(const char *what, int count, const bc_vtk_array *a, long n)
{
    if (count < 0 || count > BC_VTK_MAX_ARRAYS)
        return bc_error(BC_ERR_INVALID, "vtk %s arrays = %d: must be 0 to %d", what, count,
                        BC_VTK_MAX_ARRAYS);
    char field[64];
    snprintf(field, sizeof field, "%s array name", what);
    for (int k = 0; k < count; k++) {
        int s = check_name(field, a[k].name);
        if (s)
            return s;
        for (int m = 0; m < k; m++)
            if (strcmp(a[m].name, a[k].name) == 0)
                return bc_error(BC_ERR_INVALID, "vtk %s array '%s': named twice", what, a[k].name);
        if (!a[k].values)
            return bc_error(BC_ERR_INVALID, "vtk %s array '%s': values missing", what, a[k].name);
        if ((s = check_values(a[k].name, a[k].values, n)))
            return s;
    }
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
        if (p->counts[k] < 2)
            return bc_error(BC_ERR_INVALID,
                            "vtk counts[%d] = %d: must be >= 2 (a line has two "
                            "points)",
                            k, p->counts[k]);
        n += p->counts[k];
        if (n > 1000000000L)
            return bc_error(BC_ERR_INVALID, "vtk polylines: more than 1e9 points");
    }
    if (p->title && (strchr(p->title, '\n') || strchr(p->title, '\r') || strlen(p->title) > 200))
        return bc_error(BC_ERR_INVALID, "vtk title: must be one line of at most 200 characters");
    int s = check_values("xyz", p->xyz, 3 * n);
    if (!s)
        s = check_arrays("point", p->point_arrays, p->point, n);
    if (!s)
        s = check_arrays("line", p->line_arrays, p->line, p->lines);
    for (int a = 0; !s && a < p->point_arrays; a++)
        for (int b = 0; b < p->line_arrays; b++)
            if (strcmp(p->point[a].name, p->line[b].name) == 0)
                return bc_error(BC_ERR_INVALID, "vtk array '%s': both a point and a line array",
                                p->point[a].name);
    *points = n;
    return s;
}

static const char *title_of(const bc_vtk_polylines *p)
{
    return p->title && p->title[0] ? p->title : "bubblecast polylines";
}

static void write_points(FILE *f, const bc_vtk_polylines *p, long n)
{
    for (long i = 0; i < n; i++)
        fprintf(f, "%.17g %.17g %.17g\n", MM_PER_M * p->xyz[3 * i], MM_PER_M * p->xyz[3 * i + 1],
                MM_PER_M * p->xyz[3 * i + 2]);
}

/* Line k's value on each of its segments. */
static void write_line_values(FILE *f, const bc_vtk_polylines *p, const double *v)
{
    for (int k = 0; k < p->lines; k++)
        for (int j = 0; j < p->counts[k] - 1; j++)
            fprintf(f, "%.17g\n", v[k]);
}

static void write_body(FILE *f, const bc_vtk_polylines *p, long n)
{
    long cells = n - p->lines;
    fprintf(f, "# vtk DataFile Version 3.0\n%s; lengths in mm\nASCII\nDATASET UNSTRUCTURED_GRID\n",
            title_of(p));
    fprintf(f, "POINTS %ld double\n", n);
    write_points(f, p, n);
    fprintf(f, "CELLS %ld %ld\n", cells, 3 * cells);
    long first = 0;
    for (int k = 0; k < p->lines; k++) {
        for (int j = 0; j < p->counts[k] - 1; j++)
            fprintf(f, "2 %ld %ld\n", first + j, first + j + 1);
        first += p->counts[k];
    }
    fprintf(f, "CELL_TYPES %ld\n", cells);
    for (long c = 0; c < cells; c++)
        fprintf(f, "3\n");
    if (p->point_arrays > 0)
        fprintf(f, "POINT_DATA %ld\n", n);
    for (int a = 0; a < p->point_arrays; a++) {
        fprintf(f, "SCALARS %s double 1\nLOOKUP_TABLE default\n", p->point[a].name);
        for (long i = 0; i < n; i++)
            fprintf(f, "%.17g\n", p->point[a].values[i]);
    }
    if (p->line_arrays > 0)
        fprintf(f, "CELL_DATA %ld\n", cells);
    for (int a = 0; a < p->line_arrays; a++) {
        fprintf(f, "SCALARS %s double 1\nLOOKUP_TABLE default\n", p->line[a].name);
        write_line_values(f, p, p->line[a].values);
    }
}

static void xml_array_open(FILE *f, const char *name)
{
    fprintf(f, "        <DataArray type=\"Float64\" Name=\"%s\" format=\"ascii\">\n", name);
}

/* XML UnstructuredGrid: Points, Cells (connectivity, offsets, types), PointData, CellData,
 * ASCII. */
static void write_vtu_body(FILE *f, const bc_vtk_polylines *p, long n)
{
    long cells = n - p->lines;
    fprintf(f, "<?xml version=\"1.0\"?>\n<!-- %s; lengths in mm -->\n", title_of(p));
    fprintf(f,
            "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
            "  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"%ld\" NumberOfCells=\"%ld\">\n",
            n, cells);
    if (p->point_arrays > 0) {
        fprintf(f, "      <PointData Scalars=\"%s\">\n", p->point[0].name);
        for (int a = 0; a < p->point_arrays; a++) {
            xml_array_open(f, p->point[a].name);
            for (long i = 0; i < n; i++)
                fprintf(f, "%.17g\n", p->point[a].values[i]);
            fprintf(f, "        </DataArray>\n");
        }
        fprintf(f, "      </PointData>\n");
    }
    if (p->line_arrays > 0) {
        fprintf(f, "      <CellData Scalars=\"%s\">\n", p->line[0].name);
        for (int a = 0; a < p->line_arrays; a++) {
            xml_array_open(f, p->line[a].name);
            write_line_values(f, p, p->line[a].values);
            fprintf(f, "        </DataArray>\n");
        }
        fprintf(f, "      </CellData>\n");
    }
    fprintf(f, "      <Points>\n        <DataArray type=\"Float64\" NumberOfComponents=\"3\" "
               "format=\"ascii\">\n");
    write_points(f, p, n);
    fprintf(f, "        </DataArray>\n      </Points>\n      <Cells>\n"
               "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
    long first = 0;
    for (int k = 0; k < p->lines; k++) {
        for (int j = 0; j < p->counts[k] - 1; j++)
            fprintf(f, "%ld %ld\n", first + j, first + j + 1);
        first += p->counts[k];
    }
    fprintf(f, "        </DataArray>\n"
               "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
    for (long c = 1; c <= cells; c++)
        fprintf(f, "%ld\n", 2 * c);
    fprintf(f, "        </DataArray>\n"
               "        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
    for (long c = 0; c < cells; c++)
        fprintf(f, "3\n");
    fprintf(f, "        </DataArray>\n      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n"
               "</VTKFile>\n");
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

static int bc_io_write_vtu_polylines_c_locale(const char *path, const bc_vtk_polylines *p)
{
    long n = 0;
    int s = validate(path, p, &n);
    if (s)
        return s;
    if (p->title && (strstr(p->title, "--") || strchr(p->title, '<') || strchr(p->title, '>')))
        return bc_error(BC_ERR_INVALID, "vtu title: no '--', '<' or '>' (it goes in an XML "
                                        "comment)");
    return write_file(path, "vtu", write_vtu_body, p, n);
}

int bc_io_write_vtu_polylines(const char *path, const bc_vtk_polylines *p)
{
    void *locale = bc_c_locale_enter();
    int result_ = bc_io_write_vtu_polylines_c_locale(path, p);
    bc_c_locale_leave(locale);
    return result_;
}

static int bc_io_write_pvd_c_locale(const char *path, int n, const char *const *files,
                                    const double *times)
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
