/* Unit suffixes, parsed at the input layer only: everything inside the library is SI. */
#include "bubblecast/io.h"

#include "core/core.h"
#include "io/units_internal.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

typedef struct unit {
    const char *symbol;
    double factor; /* SI value of one unit */
} unit;

typedef struct dimension {
    const char *name;
    const char *noun; /* "a length" */
    const unit *units;
    double max; /* the largest magnitude accepted, in SI (the table in io.h) */
} dimension;

/* The micro prefix three ways: "u" (ASCII), U+00B5 MICRO SIGN "µ" (what keyboards and the
 * tool's own output write) and U+03BC GREEK SMALL LETTER MU "μ" (what Unicode's
 * normalisation NFKC turns the micro sign into, and some input methods give). */
static const unit k_length[] = {{"m", 1},          {"mm", 1e-3}, {"um", 1e-6}, {"\u00b5m", 1e-6},
                                {"\u03bcm", 1e-6}, {"cm", 1e-2}, {"nm", 1e-9}, {NULL, 0}};
static const unit k_time[] = {{"s", 1}, {"ms", 1e-3}, {"min", 60}, {"h", 3600}, {NULL, 0}};
static const unit k_pressure[] = {{"Pa", 1},    {"kPa", 1e3},  {"MPa", 1e6},
                                  {"bar", 1e5}, {"mbar", 1e2}, {"psi", 6894.757293168},
                                  {NULL, 0}};
static const unit k_speed[] = {
    {"m/s", 1},          {"mm/s", 1e-3},      {"cm/s", 1e-2},        {"um/s", 1e-6},
    {"\u00b5m/s", 1e-6}, {"\u03bcm/s", 1e-6}, {"mm/min", 1e-3 / 60}, {NULL, 0}};
static const unit k_flow[] = {{"m^3/s", 1},          {"m3/s", 1},
                              {"mL/s", 1e-6},        {"ml/s", 1e-6},
                              {"mL/min", 1e-6 / 60}, {"ml/min", 1e-6 / 60},
                              {"uL/min", 1e-9 / 60}, {"ul/min", 1e-9 / 60},
                              {"uL/s", 1e-9},        {"ul/s", 1e-9},
                              {"mL/h", 1e-6 / 3600}, {"ml/h", 1e-6 / 3600},
                              {"\u00b5L/s", 1e-9},   {"\u00b5L/min", 1e-9 / 60},
                              {"\u03bcL/s", 1e-9},   {"\u03bcL/min", 1e-9 / 60},
                              {"L/min", 1e-3 / 60},  {NULL, 0}};
static const unit k_viscosity[] = {{"Pa s", 1},     {"Pa.s", 1},  {"Pas", 1}, {"mPa s", 1e-3},
                                   {"mPa.s", 1e-3}, {"cP", 1e-3}, {"P", 0.1}, {NULL, 0}};
static const unit k_tension[] = {{"N/m", 1}, {"mN/m", 1e-3}, {NULL, 0}};
static const unit k_density[] = {{"kg/m^3", 1},  {"kg/m3", 1},  {"g/cm^3", 1e3},
                                 {"g/cm3", 1e3}, {"g/mL", 1e3}, {NULL, 0}};
static const unit k_angle[] = {{"rad", 1}, {"deg", BC_PI / 180}, {NULL, 0}};
static const unit k_curvature[] = {{"1/m", 1},  {"1/mm", 1e3},  {"1/cm", 1e2},
                                   {"/m", 1},   {"/mm", 1e3},   {"/cm", 1e2},
                                   {"m^-1", 1}, {"mm^-1", 1e3}, {NULL, 0}};
static const unit k_force[] = {{"N", 1},          {"mN", 1e-3},      {"uN", 1e-6},
                               {"\u00b5N", 1e-6}, {"\u03bcN", 1e-6}, {NULL, 0}};
static const unit k_mass[] = {{"kg", 1}, {"g", 1e-3}, {"mg", 1e-6}, {NULL, 0}};
static const unit k_force_per_length[] = {{"N/m", 1}, {"mN/m", 1e-3}, {"N/mm", 1e3}, {NULL, 0}};
static const unit k_bending_stiffness[] = {{"N m^2", 1},     {"N m2", 1},     {"N.m^2", 1},
                                           {"N mm^2", 1e-6}, {"N mm2", 1e-6}, {"mN m^2", 1e-3},
                                           {"mN m2", 1e-3},  {NULL, 0}};
static const unit k_none[] = {{NULL, 0}};

/* The magnitudes accepted at input, in SI: far beyond any soft actuator (the paper's tubes
 * are millimetres across, tens of centimetres long, inflated to tens of kPa), and small
 * enough that products of them (Ca = mu U / gamma, pressures times areas) stay finite. The
 * library's own checks of each field then narrow these to the model's range. The same table
 * is in io.h. */
static const dimension k_dimensions[] = {
    {"length", "a length", k_length, 1e3},
    {"time", "a time", k_time, 1e7},
    {"pressure", "a pressure", k_pressure, 1e9},
    {"modulus", "a modulus", k_pressure, 1e10},
    {"speed", "a speed", k_speed, 1e3},
    {"flow_rate", "a flow rate", k_flow, 1e1},
    {"viscosity", "a viscosity", k_viscosity, 1e9},
    {"surface_tension", "a surface tension", k_tension, 1e2},
    {"density", "a density", k_density, 1e6},
    {"angle", "an angle", k_angle, 1e4},
    {"curvature", "a curvature", k_curvature, 1e7},
    {"force", "a force", k_force, 1e6},
    {"mass", "a mass", k_mass, 1e4},
    {"force_per_length", "a force per length", k_force_per_length, 1e8},
    {"bending_stiffness", "a bending stiffness", k_bending_stiffness, 1e4},
    {"", "a dimensionless number", k_none, 1e15},
};

static const dimension *find_dimension(const char *name)
{
    for (size_t i = 0; i < sizeof k_dimensions / sizeof k_dimensions[0]; i++)
        if (strcmp(k_dimensions[i].name, name ? name : "") == 0)
            return &k_dimensions[i];
    return NULL;
}

const char *bc_io_units(const char *name)
{
    static _Thread_local char list[256];
    const dimension *d = find_dimension(name);
    list[0] = '\0';
    if (!d)
        return list;
    for (const unit *u = d->units; u->symbol; u++) {
        if (u != d->units)
            strncat(list, ", ", sizeof list - strlen(list) - 1);
        strncat(list, u->symbol, sizeof list - strlen(list) - 1);
    }
    return list;
}

static int bc_io_parse_quantity_c_locale(const char *text, const char *name, double *value)
{
    const dimension *d = find_dimension(name);
    if (!d)
        return bc_error(BC_ERR_INVALID, "unknown dimension '%s'", name ? name : "(null)");
    if (!text)
        return bc_error(BC_ERR_PARSE, "missing value: expected %s", d->noun);
    /* A decimal number only: strtod would also take hexadecimal ("0x10"), "inf", "nan". */
    const char *q = text;
    while (isspace((unsigned char)*q))
        q++;
    if (*q == '+' || *q == '-')
        q++;
    if (!(isdigit((unsigned char)*q) || (*q == '.' && isdigit((unsigned char)q[1])))) {
        if (strncasecmp(q, "nan", 3) == 0 || strncasecmp(q, "inf", 3) == 0)
            return bc_error(BC_ERR_PARSE, "'%s': not a finite number", text);
        return bc_error(BC_ERR_PARSE, "'%s': not a number (expected %s)", text, d->noun);
    }
    if (q[0] == '0' && (q[1] == 'x' || q[1] == 'X'))
        return bc_error(BC_ERR_PARSE, "'%s': write the number in decimal", text);
    char *end = NULL;
    errno = 0;
    double v = strtod(text, &end);
    if (end == text)
        return bc_error(BC_ERR_PARSE, "'%s': not a number (expected %s)", text, d->noun);
    /* strtod's ERANGE is an overflow (HUGE_VAL) or an underflow (a subnormal or 0): the first
     * is out of range below, the second the tiny number it is, which the field's own range
     * then judges. */
    bool overflow = errno == ERANGE && !(fabs(v) < 1);
    while (isspace((unsigned char)*end))
        end++;
    size_t len = strlen(end);
    while (len && isspace((unsigned char)end[len - 1]))
        len--;
    const unit *found = NULL;
    for (const unit *u = d->units; len && u->symbol; u++)
        if (strlen(u->symbol) == len && strncmp(u->symbol, end, len) == 0)
            found = u;
    if (len && !found) {
        if (d->units[0].symbol == NULL)
            return bc_error(BC_ERR_PARSE, "'%s': expected %s, without a unit", text, d->noun);
        return bc_error(BC_ERR_PARSE,
                        "'%s': unknown unit '%.*s' for %s (use %s, or a bare number in %s)", text,
                        (int)len, end, d->noun, bc_io_units(name), d->units[0].symbol);
    }
    double si = found ? v * found->factor : v;
    const char *sym = d->units[0].symbol ? d->units[0].symbol : "";
    if (overflow || !isfinite(si) || fabs(si) > d->max)
        return bc_error(BC_ERR_INVALID,
                        "'%s': out of range for %s: must be within %g%s%s in magnitude", text,
                        d->noun, d->max, sym[0] ? " " : "", sym);
    *value = si;
    return BC_OK;
}

int bc_io_parse_quantity(const char *text, const char *name, double *value)
{
    void *locale = bc_c_locale_enter();
    int result_ = bc_io_parse_quantity_c_locale(text, name, value);
    bc_c_locale_leave(locale);
    return result_;
}

int io_check_magnitude(double value, const char *name)
{
    const dimension *d = find_dimension(name);
    if (!d)
        return bc_error(BC_ERR_INVALID, "unknown dimension '%s'", name ? name : "(null)");
    const char *sym = d->units[0].symbol ? d->units[0].symbol : "";
    if (!isfinite(value)) /* a JSON number past 1.8e308 reads as inf: not what was written */
        return bc_error(BC_ERR_INVALID,
                        "a number too large to represent: out of range for %s: must be within "
                        "%g%s%s in magnitude",
                        d->noun, d->max, sym[0] ? " " : "", sym);
    if (fabs(value) > d->max)
        return bc_error(BC_ERR_INVALID,
                        "%g%s%s: out of range for %s: must be within %g%s%s in "
                        "magnitude",
                        value, sym[0] ? " " : "", sym, d->noun, d->max, sym[0] ? " " : "", sym);
    return BC_OK;
}
