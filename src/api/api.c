/* The flat interface (api.h): designs as JSON text in, arrays of doubles out, nothing
 * else crossing. Each call reads the design as bc_design_parse does for the command line
 * and then calls the library's own functions, so that a caller through a foreign-function
 * interface computes what the tool computes, bit for bit. */
#include "bubblecast/api.h"

#include "bubblecast/cast.h"
#include "bubblecast/inflate.h"
#include "bubblecast/io.h"
#include "bubblecast/material.h"
#include "api/api_internal.h"
#include "core/core.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

const char *bc_api_version(void) { return BC_VERSION_STRING; }

void bc_api_free(void *p) { bc_io_free(p); }

static int check_array(int n, const void *in, const void *out)
{
    if (n < 0)
        return bc_error(BC_ERR_INVALID, "n = %d: the number of elements must be >= 0", n);
    if (n > 0 && (!in || !out))
        return bc_error(BC_ERR_INVALID, "arrays: NULL with n = %d elements", n);
    return BC_OK;
}

int bc_api_design_resolve(const char *design_json, char **resolved_json)
{
    if (!resolved_json)
        return bc_error(BC_ERR_INVALID, "resolved_json: NULL");
    *resolved_json = NULL;
    int s;
    bc_design *d = bc_api_design_of(design_json, &s);
    if (!d)
        return s;
    *resolved_json = bc_design_to_json(d);
    bc_free(d);
    return *resolved_json ? BC_OK : bc_error(BC_ERR_NOMEM, "design: out of memory");
}

int bc_api_film_thickness(double radius, double beta, int n, const double *ca, double *h_i)
{
    int s = check_array(n, ca, h_i);
    if (s != BC_OK)
        return s;
    if (!(radius > 0) || !isfinite(radius))
        return bc_error(BC_ERR_INVALID, "radius = %g m: must be finite and > 0", radius);
    if (!(beta > 0) || !isfinite(beta))
        return bc_error(BC_ERR_INVALID, "beta = %g: must be finite and > 0", beta);
    for (int k = 0; k < n; k++) {
        if (!(ca[k] >= 0) || !isfinite(ca[k]))
            return bc_error(BC_ERR_INVALID,
                            "ca[%d] = %g: the capillary number must be finite and >= 0", k, ca[k]);
        h_i[k] = bc_cast_film_thickness(radius, ca[k], beta);
    }
    return BC_OK;
}

/* out[k] = fn(design, in[k]) for each element, on the design of a JSON text; the first
 * failure stops it, its message prefixed with the element ("wait[3]: ..."). */
typedef int (*element_fn)(const bc_design *d, void *extra, double in, double *out);

static int elementwise(const char *design_json, const char *name, int n, const double *in,
                       double *out, element_fn fn, void *extra)
{
    int s = check_array(n, in, out);
    if (s != BC_OK)
        return s;
    bc_design *d = bc_api_design_of(design_json, &s);
    if (!d)
        return s;
    for (int k = 0; k < n && s == BC_OK; k++)
        if ((s = fn(d, extra, in[k], &out[k])) != BC_OK) {
            char where[48];
            snprintf(where, sizeof where, "%s[%d]: ", name, k);
            bc_error_context(s, where);
        }
    bc_free(d);
    return s;
}

static int viscosity_at(const bc_design *d, void *extra, double t, double *mu)
{
    (void)extra;
    const bc_material *m = &d->cast.material;
    if (!(t >= 0 && t < m->cure_time))
        return bc_error(BC_ERR_INVALID, "t = %g s: must be in [0, %g) s (the cure time)", t,
                        m->cure_time);
    *mu = bc_material_viscosity(m, t);
    return BC_OK;
}

int bc_api_viscosity(const char *design_json, int n, const double *t, double *mu)
{
    return elementwise(design_json, "t", n, t, mu, viscosity_at, NULL);
}

static int eq2_at(const bc_design *d, void *extra, double wait, double *h_f)
{
    (void)extra;
    int s = bc_cast_eq2(&d->cast.material, d->cast.radius, wait, d->cast.gravity, h_f);
    if (s == BC_OK && !(*h_f < d->cast.radius))
        return bc_error(BC_ERR_INFEASIBLE,
                        "wait = %g s: Eq. 2 gives a membrane h_f = %g m, not thinner than the "
                        "tube's radius R = %g m (too little drainage before the cure at %g s)",
                        wait, *h_f, d->cast.radius, d->cast.material.cure_time);
    return s;
}

int bc_api_eq2(const char *design_json, int n, const double *wait, double *h_f)
{
    return elementwise(design_json, "wait", n, wait, h_f, eq2_at, NULL);
}

static int wait_at(const bc_design *d, void *extra, double h_f, double *wait)
{
    (void)extra;
    if (!(h_f > 0 && h_f < d->cast.radius))
        return bc_error(BC_ERR_INVALID,
                        "h_f = %g m: the membrane must be in (0, %g) m (the "
                        "tube's radius)",
                        h_f, d->cast.radius);
    int s = bc_cast_wait_for_thickness(&d->cast.material, d->cast.radius, d->cast.gravity, h_f,
                                       INFINITY, wait);
    if (s == BC_OK && !(*wait < d->cast.material.cure_time))
        return bc_error(BC_ERR_INFEASIBLE,
                        "h_f = %g m: its waiting time rounds to the cure time %g s (a membrane "
                        "that thick does not drain)",
                        h_f, d->cast.material.cure_time);
    return s;
}

int bc_api_wait_for_membrane(const char *design_json, int n, const double *h_f, double *wait)
{
    return elementwise(design_json, "h_f", n, h_f, wait, wait_at, NULL);
}

typedef struct scaling_extra {
    bc_scaling_law law;
    double h_f;
    unsigned flags;
} scaling_extra;

static int scaling_at(const bc_design *d, void *extra, double pressure, double *kappa)
{
    scaling_extra *e = (scaling_extra *)extra;
    e->law = bc_design_law(d); /* the design's fitted law, or the paper's */
    int s = bc_scaling_curvature(&e->law, pressure, d->cast.radius, d->cast.material.shear_modulus,
                                 e->h_f, kappa, &e->flags);
    if (s == BC_OK && !isfinite(*kappa))
        return bc_error(BC_ERR_INVALID, "pressure = %g Pa: the curvature overflows", pressure);
    if (d->cast.material.placeholder & BC_MAT_SHEAR_MODULUS)
        e->flags |= BC_FLAG_PLACEHOLDER_MATERIAL;
    return s;
}

int bc_api_scaling_curvature(const char *design_json, double h_f, int n, const double *pressure,
                             double *kappa, unsigned *flags)
{
    scaling_extra e = {bc_scaling_law_default(), h_f, 0};
    if (!(h_f > 0) || !isfinite(h_f))
        return bc_error(BC_ERR_INVALID, "h_f = %g m: the membrane must be finite and > 0", h_f);
    int s = elementwise(design_json, "pressure", n, pressure, kappa, scaling_at, &e);
    if (flags)
        *flags = e.flags;
    return s;
}

static const char *const k_cast_values[BC_API_CAST_VALUES] = {
    "radius", "ca",      "speed", "flow_rate",        "viscosity",     "h_i",
    "h_f",    "h_f_eq2", "bond",  "capillary_length", "deposited_area"};

const char *bc_api_cast_value_name(int k)
{
    return k >= 0 && k < BC_API_CAST_VALUES ? k_cast_values[k] : NULL;
}

int bc_api_cast(const char *design_json, double *values, int capacity, double *psi, double *h,
                int *count, unsigned *flags)
{
    if (!values || !count)
        return bc_error(BC_ERR_INVALID, "values, count: NULL");
    *count = 0;
    int s;
    bc_design *d = bc_api_design_of(design_json, &s);
    if (!d)
        return s;
    bc_cast_result *r = malloc(sizeof *r);
    if (!r) {
        bc_free(d);
        return bc_error(BC_ERR_NOMEM, "cast: out of memory");
    }
    s = bc_cast_run(&d->cast, r);
    if (s == BC_OK) {
        const double v[BC_API_CAST_VALUES] = {
            r->radius, r->ca,      r->speed, r->flow_rate,        r->viscosity,     r->h_i,
            r->h_f,    r->h_f_eq2, r->bond,  r->capillary_length, r->deposited_area};
        for (int k = 0; k < BC_API_CAST_VALUES; k++)
            values[k] = v[k];
        *count = r->n;
        if (r->n > capacity || (r->n > 0 && (!psi || !h)))
            s = bc_error(BC_ERR_INVALID,
                         "capacity = %d: the profile has %d points (cast.profile_points)", capacity,
                         r->n);
        else
            for (int k = 0; k < r->n; k++) {
                psi[k] = r->psi[k];
                h[k] = r->h[k];
            }
        if (flags)
            *flags = r->flags;
    }
    free(r);
    bc_free(d);
    return s;
}
