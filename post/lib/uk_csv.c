#include "uk_csv.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"

int uk_csv_write(const char *path, size_t n_cols, const char *const *names, size_t n_rows,
                 const double *const *columns)
{
    size_t n = strlen(path) + 5;
    char *tmp = malloc(n);
    UK_CHECK(tmp, UK_ERR_NOMEM, "out of memory");
    snprintf(tmp, n, "%s.tmp", path);
    FILE *f = fopen(tmp, "w");
    if (!f) {
        int e = errno;
        free(tmp);
        return UK_ERROR(UK_ERR_IO, "%s: cannot write: %s", path, strerror(e));
    }
    for (size_t c = 0; c < n_cols; c++) fprintf(f, "%s%s", c ? "," : "", names[c]);
    fputc('\n', f);
    for (size_t r = 0; r < n_rows; r++) {
        for (size_t c = 0; c < n_cols; c++) fprintf(f, "%s%.10g", c ? "," : "", columns[c][r]);
        fputc('\n', f);
    }
    int failed = ferror(f);
    failed |= fclose(f) != 0;
    if (failed || rename(tmp, path) != 0) {
        int e = errno;
        remove(tmp);
        free(tmp);
        return UK_ERROR(UK_ERR_IO, "%s: cannot write: %s", path, strerror(e));
    }
    free(tmp);
    return UK_OK;
}
