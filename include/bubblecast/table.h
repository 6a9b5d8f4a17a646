/* Tables with units in their headers (pressure_kPa,kappa_1_per_m,h_f_um), as a lab's
 * instruments and spreadsheets give them: CSV, lines starting with # skipped, the first
 * other line the header; each column found by one of its accepted names, each name with its
 * factor to SI. Messages name the file (or the label given), the line, the column and the
 * value. */
#ifndef BUBBLECAST_TABLE_H
#define BUBBLECAST_TABLE_H

#include "bubblecast/base.h"

#include <stdbool.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define BC_TABLE_MAX_COLUMNS 16
#define BC_TABLE_MAX_BYTES   (1 << 24)
#define BC_TABLE_MAX_LINE    4096
#define BC_TABLE_MAX_LINES   1000000

typedef struct bc_table_unit {
    const char *name; ///< the header's name, e.g. "pressure_kPa"
    double factor;    ///< to SI
} bc_table_unit;

typedef enum bc_table_check {
    BC_TABLE_ANY = 0,
    BC_TABLE_NONNEGATIVE = 1,
    BC_TABLE_POSITIVE = 2,
} bc_table_check;

typedef struct bc_table_column {
    const char *what;            ///< "pressure", for messages
    const bc_table_unit *units;  ///< the names accepted, one per unit
    int nunits;
    int check;                   ///< bc_table_check
    const char *dimension;       ///< the SI value's magnitude check (io.h's names), or NULL
    bool optional;               ///< may be absent (its values NaN)
} bc_table_column;

typedef struct bc_table {
    int columns;                             ///< as asked
    int rows, capacity;
    double *values;                          ///< rows x columns, SI; NaN where absent
    bool present[BC_TABLE_MAX_COLUMNS];      ///< the column is in the header
    char name[BC_TABLE_MAX_COLUMNS][32];     ///< the header name found
} bc_table;

/* Read the CSV file at path (a regular file of at most BC_TABLE_MAX_BYTES). label names it
 * in messages (NULL: the path). *t is empty on error. */
int bc_table_read(const char *path, const char *label, const bc_table_column *columns,
                  int ncolumns, bc_table *t);
/* The same from text in memory (n bytes); label names it in messages. */
int bc_table_parse(const char *text, size_t n, const char *label,
                   const bc_table_column *columns, int ncolumns, bc_table *t);
/* The value of row i, column c. */
static inline double bc_table_at(const bc_table *t, int i, int c)
{
    return t->values[(size_t)i * (size_t)t->columns + (size_t)c];
}
void bc_table_free(bc_table *t);

#ifdef __cplusplus
}
#endif
#endif
