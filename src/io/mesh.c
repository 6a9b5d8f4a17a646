/* The actuator's surface as a closed triangle mesh (io.h: bc_tube_mesh), and its STL and
 * OBJ files.
 *
 * Rings: at point j the tangent t_j (central difference, one-sided at the ends), and a
 * normal n_j carried from n_{j-1} by the smallest rotation taking t_{j-1} to t_j (a
 * discrete rotation-minimising frame, Wang et al. 2008's simplest form), b_j = t_j x n_j;
 * vertex k at x_j + a (cos(2 pi k / M) n_j + sin(2 pi k / M) b_j). Between rings j and
 * j + 1 each quad (j, k), (j, k+1), (j+1, k+1), (j+1, k) is two triangles, counter-clockwise
 * seen from outside since (n, b, t) is right-handed; the caps are fans around a centre
 * vertex, the start's facing -t_0, the end's +t_{n-1}. The divergence theorem,
 * V = sum over triangles of (v0 . (v1 x v2)) / 6, checks closure and orientation.
 *
 * STL (binary): 80-byte header, uint32 triangle count, per triangle the unit normal and
 * three vertices as little-endian float32 and a zero uint16. OBJ: "v x y z" and
 * "f i j k" (1-based). The coordinates are in m times unit_scale: 1e3 gives millimetres, the
 * unit slicers and CAD programs assume for STL and the unit of the VTK centerlines (vtk.c);
 * the STL's header ("solid name") and the OBJ's first comment name the unit. */
#include "bubblecast/io.h"

#include "core/core.h"
#include "core/vec3.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

static int unit(double v[3])
{
    double l = sqrt(bc_dot3(v, v));
    if (!(l > 0))
        return -1;
    for (int i = 0; i < 3; i++)
        v[i] /= l;
    return 0;
}

/* v rotated by the smallest rotation taking unit a to unit b (Rodrigues). */
static void rotate_min(const double a[3], const double b[3], const double v[3], double out[3])
{
    double k[3], c = bc_dot3(a, b);
    bc_cross3(a, b, k);
    double s2 = bc_dot3(k, k);
    if (s2 < 1e-30 || c < -1 + 1e-12) {
        memcpy(out, v, sizeof(double) * 3);
        return;
    }
    /* R v = c v + k x v + (k . v) k / (1 + c) */
    double kv[3];
    bc_cross3(k, v, kv);
    double f = bc_dot3(k, v) / (1 + c);
    for (int i = 0; i < 3; i++)
        out[i] = c * v[i] + kv[i] + f * k[i];
}

void bc_tube_mesh_free(bc_tube_mesh *m)
{
    if (!m)
        return;
    bc_free(m->xyz);
    bc_free(m->tri);
    memset(m, 0, sizeof *m);
}

/* The tube of radius a, or radii[j] at point j when radii is not NULL. */
static int build(const double *xyz, int n, double a, const double *radii, int M, bc_tube_mesh *m)
{
    if (!m)
        return bc_error(BC_ERR_INVALID, "tube mesh: NULL argument");
    memset(m, 0, sizeof *m);
    if (!xyz || n < 2 || n > 10000000)
        return bc_error(BC_ERR_INVALID, "tube mesh: points = %d: must be 2 to 10000000", n);
    int s;
    if (!radii && (s = bc_check_range("tube mesh radius", a, "m", 0, true, 1e3, false)))
        return s;
    for (int j = 0; radii && j < n; j++) {
        char name[48];
        snprintf(name, sizeof name, "tube mesh radius[%d]", j);
        if ((s = bc_check_range(name, radii[j], "m", 0, true, 1e3, false)))
            return s;
    }
    if (M < 3 || M > 1024)
        return bc_error(BC_ERR_INVALID, "tube mesh sides = %d: must be 3 to 1024", M);
    if ((double)M * (double)n > 2e8)
        return bc_error(BC_ERR_INVALID,
                        "tube mesh: %d points x %d sides: more than 2e8 vertices (use fewer "
                        "sides or points)",
                        n, M);
    for (int i = 0; i < 3 * n; i++)
        if (!isfinite(xyz[i]))
            return bc_error(BC_ERR_INVALID, "tube mesh point %d: not finite", i / 3);
    m->vertices = M * n + 2;
    m->triangles = 2 * M * (n - 1) + 2 * M;
    m->xyz = bc_malloc(sizeof(double) * 3 * (size_t)m->vertices);
    m->tri = bc_malloc(sizeof(int) * 3 * (size_t)m->triangles);
    if (!m->xyz || !m->tri) {
        bc_tube_mesh_free(m);
        return bc_error(BC_ERR_NOMEM, "tube mesh: out of memory for %d points", n);
    }
    double tp[3] = {0, 0, 0}, nv[3] = {0, 0, 0};
    for (int j = 0; j < n; j++) {
        int ja = j > 0 ? j - 1 : 0, jb = j < n - 1 ? j + 1 : n - 1;
        double t[3];
        for (int i = 0; i < 3; i++)
            t[i] = xyz[3 * jb + i] - xyz[3 * ja + i];
        if (unit(t)) {
            bc_tube_mesh_free(m);
            return bc_error(BC_ERR_INVALID, "tube mesh: points %d and %d coincide", ja, jb);
        }
        if (j == 0) {
            /* any normal to the first tangent: along the axis least aligned with it */
            int ax = fabs(t[0]) <= fabs(t[1]) && fabs(t[0]) <= fabs(t[2]) ? 0
                     : fabs(t[1]) <= fabs(t[2])                           ? 1
                                                                          : 2;
            double e[3] = {0, 0, 0};
            e[ax] = 1;
            double d = bc_dot3(e, t);
            for (int i = 0; i < 3; i++)
                nv[i] = e[i] - d * t[i];
            unit(nv);
        } else {
            double r[3];
            rotate_min(tp, t, nv, r);
            double d = bc_dot3(r, t);
            for (int i = 0; i < 3; i++)
                nv[i] = r[i] - d * t[i];
            unit(nv);
        }
        double b[3];
        bc_cross3(t, nv, b);
        if (radii)
            a = radii[j];
        for (int k = 0; k < M; k++) {
            double th = 2 * BC_PI * k / M, c = cos(th), sn = sin(th);
            for (int i = 0; i < 3; i++)
                m->xyz[3 * (M * j + k) + i] = xyz[3 * j + i] + a * (c * nv[i] + sn * b[i]);
        }
        memcpy(tp, t, sizeof tp);
    }
    int c0 = M * n, c1 = M * n + 1;
    memcpy(m->xyz + 3 * c0, xyz, sizeof(double) * 3);
    memcpy(m->xyz + 3 * c1, xyz + 3 * (n - 1), sizeof(double) * 3);
    int q = 0;
    for (int j = 0; j < n - 1; j++)
        for (int k = 0; k < M; k++) {
            int k1 = (k + 1) % M;
            int v00 = M * j + k, v01 = M * j + k1, v10 = M * (j + 1) + k, v11 = M * (j + 1) + k1;
            /* outward: (n, b, t) right-handed, so (v00, v01, v11) turns counter-clockwise
             * seen from outside */
            int *T = m->tri + 3 * q;
            T[0] = v00, T[1] = v01, T[2] = v11;
            T[3] = v00, T[4] = v11, T[5] = v10;
            q += 2;
        }
    for (int k = 0; k < M; k++) {
        int k1 = (k + 1) % M, *T = m->tri + 3 * q;
        /* the start cap faces -t: clockwise in (n, b) */
        T[0] = c0, T[1] = k1, T[2] = k;
        T[3] = c1, T[4] = M * (n - 1) + k, T[5] = M * (n - 1) + k1;
        q += 2;
    }
    return BC_OK;
}

int bc_tube_mesh_build(const double *xyz, int n, double radius, int sides, bc_tube_mesh *m)
{
    return build(xyz, n, radius, NULL, sides, m);
}

int bc_tube_mesh_build_radii(const double *xyz, int n, const double *radii, int sides,
                             bc_tube_mesh *m)
{
    if (!radii)
        return bc_error(BC_ERR_INVALID, "tube mesh: NULL radii");
    return build(xyz, n, 0, radii, sides, m);
}

double bc_tube_mesh_volume(const bc_tube_mesh *m)
{
    double v = 0;
    for (int q = 0; q < m->triangles; q++) {
        const int *T = m->tri + 3 * q;
        double c[3];
        bc_cross3(m->xyz + 3 * T[1], m->xyz + 3 * T[2], c);
        v += bc_dot3(m->xyz + 3 * T[0], c);
    }
    return v / 6;
}

/* The unit the coordinates are in: "mm", "m", or "m x SCALE". */
static void unit_name(double sc, char *buf, size_t size)
{
    if (sc == 1e3)
        snprintf(buf, size, "mm");
    else if (sc == 1)
        snprintf(buf, size, "m");
    else
        snprintf(buf, size, "m x %.6g", sc);
}

static int check_out(const char *what, const char *path, const bc_tube_mesh *m, double sc)
{
    if (!path || !path[0])
        return bc_error(BC_ERR_INVALID, "%s path: empty", what);
    if (!m || !m->xyz || !m->tri || m->triangles < 1)
        return bc_error(BC_ERR_INVALID, "%s: no mesh", what);
    return bc_check_range("unit_scale", sc, "", 0, true, 1e9, false);
}

static void put_u32(FILE *f, uint32_t u)
{
    unsigned char b[4] = {(unsigned char)u, (unsigned char)(u >> 8), (unsigned char)(u >> 16),
                          (unsigned char)(u >> 24)};
    fwrite(b, 1, 4, f);
}

static void put_f32(FILE *f, double v)
{
    float x = (float)v;
    uint32_t u;
    memcpy(&u, &x, 4);
    put_u32(f, u);
}

static int bc_io_write_stl_c_locale(const char *path, const bc_tube_mesh *m, double sc)
{
    int s = check_out("stl", path, m, sc);
    if (s)
        return s;
    FILE *f = bc_file_open("stl", path, "wb");
    if (!f)
        return BC_ERR_IO;
    char head[81], u[32];
    memset(head, 0, sizeof head);
    unit_name(sc, u, sizeof u);
    /* not "solid ...": readers take a header starting so for an ASCII STL */
    snprintf(head, sizeof head, "bubblecast actuator surface; unit: %s", u);
    fwrite(head, 1, 80, f);
    put_u32(f, (uint32_t)m->triangles);
    for (int q = 0; q < m->triangles; q++) {
        const int *T = m->tri + 3 * q;
        const double *a = m->xyz + 3 * T[0], *b = m->xyz + 3 * T[1], *d = m->xyz + 3 * T[2];
        double e1[3], e2[3], nrm[3];
        for (int i = 0; i < 3; i++)
            e1[i] = b[i] - a[i], e2[i] = d[i] - a[i];
        bc_cross3(e1, e2, nrm);
        if (unit(nrm))
            nrm[0] = nrm[1] = nrm[2] = 0;
        for (int i = 0; i < 3; i++)
            put_f32(f, nrm[i]);
        for (int v = 0; v < 3; v++)
            for (int i = 0; i < 3; i++)
                put_f32(f, sc * m->xyz[3 * T[v] + i]);
        unsigned char z[2] = {0, 0};
        fwrite(z, 1, 2, f);
    }
    return bc_file_close(f, "stl", path);
}

int bc_io_write_stl(const char *path, const bc_tube_mesh *m, double sc)
{
    void *locale = bc_c_locale_enter();
    int result_ = bc_io_write_stl_c_locale(path, m, sc);
    bc_c_locale_leave(locale);
    return result_;
}

static int bc_io_write_obj_c_locale(const char *path, const bc_tube_mesh *m, double sc)
{
    int s = check_out("obj", path, m, sc);
    if (s)
        return s;
    FILE *f = bc_file_open("obj", path, "w");
    if (!f)
        return BC_ERR_IO;
    char u[32];
    unit_name(sc, u, sizeof u);
    fprintf(f, "# bubblecast actuator surface: %d vertices, %d triangles; unit: %s\n", m->vertices,
            m->triangles, u);
    for (int v = 0; v < m->vertices; v++)
        fprintf(f, "v %.17g %.17g %.17g\n", sc * m->xyz[3 * v], sc * m->xyz[3 * v + 1],
                sc * m->xyz[3 * v + 2]);
    for (int q = 0; q < m->triangles; q++)
        fprintf(f, "f %d %d %d\n", m->tri[3 * q] + 1, m->tri[3 * q + 1] + 1, m->tri[3 * q + 2] + 1);
    return bc_file_close(f, "obj", path);
}

int bc_io_write_obj(const char *path, const bc_tube_mesh *m, double sc)
{
    void *locale = bc_c_locale_enter();
    int result_ = bc_io_write_obj_c_locale(path, m, sc);
    bc_c_locale_leave(locale);
    return result_;
}
