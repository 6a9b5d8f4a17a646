/* Validation of floats crossing the API, with messages that name the field, the value,
 * the unit and the allowed range. */
#include "core.h"

#include <math.h>

static const char *space(const char *unit) { return (unit && unit[0]) ? " " : ""; }
static const char *safe(const char *unit) { return unit ? unit : ""; }

int bc_check_finite(const char *name, double v, const char *unit)
{
    if (isfinite(v))
        return BC_OK;
    return bc_error(BC_ERR_INVALID, "%s = %g%s%s: must be a finite number", name, v, space(unit),
                    safe(unit));
}

int bc_check_positive(const char *name, double v, const char *unit)
{
    if (isfinite(v) && v > 0)
        return BC_OK;
    return bc_error(BC_ERR_INVALID, "%s = %g%s%s: must be finite and > 0", name, v, space(unit),
                    safe(unit));
}

int bc_check_nonnegative(const char *name, double v, const char *unit)
{
    if (isfinite(v) && v >= 0)
        return BC_OK;
    return bc_error(BC_ERR_INVALID, "%s = %g%s%s: must be finite and >= 0", name, v, space(unit),
                    safe(unit));
}

int bc_check_range(const char *name, double v, const char *unit, double lo, bool lo_open, double hi,
                   bool hi_open)
{
    bool ok = isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
    if (ok)
        return BC_OK;
    return bc_error(BC_ERR_INVALID, "%s = %g%s%s: must be in %s%g, %g%s%s%s", name, v, space(unit),
                    safe(unit), lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]", space(unit),
                    safe(unit));
}
