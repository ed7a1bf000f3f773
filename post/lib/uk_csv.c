#include "uk_csv.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"
#include "uk_fs.h"

int uk_csv_write(const char *path, size_t n_cols, const char *const *names, const char *const *units, size_t n_rows,
                 const double *const *columns)
{
    FILE *f = NULL;
    char *tmp = NULL;
    UK_CALL(uk_fs_tmp_open(path, &f, &tmp));
    for (size_t c = 0; c < n_cols; c++) {
        const char *u = units ? units[c] : NULL;
        fprintf(f, "%s%s", c ? "," : "", names[c]);
        if (u && *u) fprintf(f, " (%s)", u);
    }
    fputc('\n', f);
    for (size_t r = 0; r < n_rows; r++) {
        for (size_t c = 0; c < n_cols; c++) fprintf(f, "%s%.10g", c ? "," : "", columns[c][r]);
        fputc('\n', f);
    }
    return uk_fs_tmp_commit(path, f, tmp);
}
