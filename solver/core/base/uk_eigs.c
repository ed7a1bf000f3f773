/* uk_eigs — the ARPACK adapter (uk_eigs.h). */
#include "uk_eigs.h"

#include <stdlib.h>
#include <string.h>

#include <arpack/arpack.h>

#include "uk_error.h"

int uk_eigs_lowest(const uk_sparse *a, uk_sparse_factor *given, double sigma, size_t nev, double tol, double *values,
                   double *vectors)
{
    const size_t n = uk_sparse_size(a);
    UK_CHECK(nev > 0 && nev < n, UK_ERR_INPUT, "eigs: %zu eigenpairs of a %zu x %zu matrix (need 0 < count < size)",
             nev, n, n);
    int status = UK_OK;
    uk_sparse_factor *f = NULL;
    size_t ncv = 2 * nev + 1 > nev + 24 ? 2 * nev + 1 : nev + 24;
    if (ncv > n) ncv = n;
    const size_t lworkl = ncv * (ncv + 8);
    double *resid = malloc(n * sizeof *resid), *v = malloc(n * ncv * sizeof *v);
    double *workd = malloc(3 * n * sizeof *workd), *workl = malloc(lworkl * sizeof *workl);
    a_int *select = calloc(ncv, sizeof *select);
    UK_CHECK_GOTO(resid && v && workd && workl && select, UK_ERR_NOMEM,
                  "eigs: out of memory for %zu Lanczos vectors of length %zu", ncv, n);
    if (!given) UK_CALL_GOTO(uk_sparse_factor_create(a, -sigma, &f));
    uk_sparse_factor *op = given ? given : f;
    /* a deterministic start vector (ARPACK's own is random) */
    for (size_t i = 0; i < n; i++) resid[i] = 1.0 + 0.5 * (double)((i * 2654435761u) % 1000) / 1000.0;
    a_int iparam[11] = {0}, ipntr[14] = {0}, ido = 0, info = 1;
    iparam[0] = 1;      /* exact shifts */
    iparam[2] = 10000;  /* restarts at most */
    iparam[6] = 3;      /* shift-invert */
    for (;;) {
        dsaupd_c(&ido, "I", (a_int)n, "LM", (a_int)nev, tol, resid, (a_int)ncv, v, (a_int)n, iparam, ipntr, workd,
                 workl, (a_int)lworkl, &info);
        if (ido != -1 && ido != 1) break;
        UK_CALL_GOTO(uk_sparse_solve(op, &workd[ipntr[0] - 1], &workd[ipntr[1] - 1]));
    }
    UK_CHECK_GOTO(info >= 0, UK_ERR_LIB, "eigs: ARPACK dsaupd failed (info %d)", (int)info);
    UK_CHECK_GOTO(iparam[4] >= (a_int)nev, UK_ERR_NUMERIC,
                  "eigs: only %d of %zu eigenpairs converged (ARPACK info %d)", (int)iparam[4], nev, (int)info);
    double *d = malloc(nev * sizeof *d);
    UK_CHECK_GOTO(d, UK_ERR_NOMEM, "eigs: out of memory");
    dseupd_c(1, "A", select, d, vectors, (a_int)n, sigma, "I", (a_int)n, "LM", (a_int)nev, tol, resid, (a_int)ncv, v,
             (a_int)n, iparam, ipntr, workd, workl, (a_int)lworkl, &info);
    if (info != 0) {
        free(d);
        UK_CHECK_GOTO(0, UK_ERR_LIB, "eigs: ARPACK dseupd failed (info %d)", (int)info);
    }
    /* ascending with their vectors (dseupd returns them ascending already;
     * sort anyway, a stable insertion sort on the few values) */
    for (size_t k = 1; k < nev; k++)
        for (size_t m = k; m > 0 && d[m - 1] > d[m]; m--) {
            const double t = d[m];
            d[m] = d[m - 1];
            d[m - 1] = t;
            for (size_t i = 0; i < n; i++) {
                const double s = vectors[(m - 1) * n + i];
                vectors[(m - 1) * n + i] = vectors[m * n + i];
                vectors[m * n + i] = s;
            }
        }
    memcpy(values, d, nev * sizeof *d);
    free(d);
cleanup:
    uk_sparse_factor_destroy(&f);
    free(resid);
    free(v);
    free(workd);
    free(workl);
    free(select);
    return status;
}
