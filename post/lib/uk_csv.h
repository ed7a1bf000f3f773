/* uk_csv — column tables written as CSV (header line, one row per record).
 * Files are written to "<path>.tmp" and renamed, so a failure leaves no
 * half-written file. */
#ifndef UK_CSV_H
#define UK_CSV_H

#include <stddef.h>

/* Write n_rows rows of n_cols columns; column c of row r is columns[c][r].
 * Column c is headed "names[c] (units[c])", e.g. "right (m)", or names[c]
 * alone when units is NULL or units[c] is NULL or "" (docs/post.md).
 * Values are printed with %.10g (enough for m-scale elevations to 1e-10 m). */
int uk_csv_write(const char *path, size_t n_cols, const char *const *names, const char *const *units, size_t n_rows,
                 const double *const *columns);

#endif
