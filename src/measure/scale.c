/* A picture's scale as typed, and the names of the measurements' options (exp_measure.h).
 *
 * "N px/UNIT" (pixels per length) or "N UNIT/px" (length per pixel), spaces allowed around
 * the slash, UNIT one of m, cm, mm, um (or µm), nm, in. Into pixels per metre. */
#include "bubblecast/exp_measure.h"

#include "core/core.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const struct {
    const char *name;
    double metres;
} k_lengths[] = {{"m", 1},          {"cm", 1e-2}, {"mm", 1e-3},  {"um", 1e-6},
                 {"\u00b5m", 1e-6}, {"nm", 1e-9}, {"in", 0.0254}};

/* The length unit at *p (advanced past it), or NaN. */
static double length_unit(const char **p)
{
    for (size_t k = 0; k < sizeof k_lengths / sizeof k_lengths[0]; k++) {
        size_t n = strlen(k_lengths[k].name);
        if (strncmp(*p, k_lengths[k].name, n) == 0 && !isalpha((unsigned char)(*p)[n])) {
            *p += n;
            return k_lengths[k].metres;
        }
    }
    return NAN;
}

static const char *skip(const char *p)
{
    while (*p == ' ' || *p == '\t')
        p++;
    return p;
}

int bc_measure_scale_parse(const char *text, double *pixels_per_metre)
{
    static const char *const hint = "expected pixels per length or length per pixel, "
                                    "e.g. 200px/mm, 2e5px/m or 5um/px (units m, cm, mm, um, "
                                    "nm, in)";
    if (!text || !text[0])
        return bc_error(BC_ERR_INVALID, "scale: empty: %s", hint);
    if (!pixels_per_metre)
        return bc_error(BC_ERR_INVALID, "scale: the output is NULL");
    char *end = NULL;
    double v = strtod(text, &end);
    if (end == text || !isfinite(v))
        return bc_error(BC_ERR_INVALID, "scale '%s': no number: %s", text, hint);
    if (!(v > 0))
        return bc_error(BC_ERR_INVALID, "scale '%s': %g: must be > 0", text, v);
    const char *p = skip(end);
    double ppm;
    if (strncmp(p, "px", 2) == 0) {
        p = skip(p + 2);
        if (*p != '/')
            return bc_error(BC_ERR_INVALID, "scale '%s': no '/' after px: %s", text, hint);
        p = skip(p + 1);
        double m = length_unit(&p);
        if (isnan(m))
            return bc_error(BC_ERR_INVALID, "scale '%s': unknown length unit after 'px/': %s", text,
                            hint);
        ppm = v / m;
    } else {
        double m = length_unit(&p);
        if (isnan(m))
            return bc_error(BC_ERR_INVALID, "scale '%s': no unit: %s", text, hint);
        p = skip(p);
        if (*p != '/')
            return bc_error(BC_ERR_INVALID, "scale '%s': no '/px' after the length: %s", text,
                            hint);
        p = skip(p + 1);
        if (strncmp(p, "px", 2) != 0)
            return bc_error(BC_ERR_INVALID, "scale '%s': a length per pixel ends in '/px': %s",
                            text, hint);
        p += 2;
        ppm = 1 / (v * m);
    }
    p = skip(p);
    if (*p)
        return bc_error(BC_ERR_INVALID, "scale '%s': '%s' after the unit: %s", text, p, hint);
    if (!(ppm >= 1 && ppm <= 1e10))
        return bc_error(BC_ERR_INVALID,
                        "scale '%s' = %g px/m: must be 1 to 1e10 px/m (1 px/m "
                        "to 10 px/nm)",
                        text, ppm);
    *pixels_per_metre = ppm;
    return BC_OK;
}

static const char *const k_tops[] = {"thinnest", "up"};
static const char *const k_sides[] = {"left", "right", "top", "bottom"};

const char *bc_measure_top_name(int top)
{
    return top >= 0 && top <= BC_MEASURE_TOP_UP ? k_tops[top] : "unknown";
}

int bc_measure_top_find(const char *name)
{
    for (int k = 0; name && k <= BC_MEASURE_TOP_UP; k++)
        if (strcmp(name, k_tops[k]) == 0)
            return k;
    return -1;
}

const char *bc_measure_side_name(int side)
{
    return side >= 0 && side <= BC_MEASURE_BOTTOM ? k_sides[side] : "unknown";
}

int bc_measure_side_find(const char *name)
{
    for (int k = 0; name && k <= BC_MEASURE_BOTTOM; k++)
        if (strcmp(name, k_sides[k]) == 0)
            return k;
    return -1;
}
