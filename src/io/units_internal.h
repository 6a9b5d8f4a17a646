/* The input layer's magnitude check (units.c), for numbers written without a unit. */
#ifndef BC_IO_UNITS_INTERNAL_H
#define BC_IO_UNITS_INTERNAL_H

/* BC_OK if |value| (SI) is within the dimension's magnitude (the table in io.h), else
 * BC_ERR_INVALID "1e+308 m/s: out of range for a speed: must be within 1000 m/s ...". */
int io_check_magnitude(double value, const char *dimension);

#endif
